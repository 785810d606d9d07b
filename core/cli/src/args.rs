#![allow(dead_code)] // some helpers are used only by later subcommands
//! Minimal argument parsing shared by every subcommand: positionals, `--flag value`,
//! `-o value`, and bare `--switch`es.

use std::collections::HashMap;

pub struct Args {
    pub positional: Vec<String>,
    flags: HashMap<String, Option<String>>,
}

impl Args {
    /// Flags whose value is the next argument. Everything else starting with `--` is a switch.
    const VALUED: &'static [&'static str] = &[
        "-o", "--out", "--coords", "--node", "--radius-frac", "--seeds", "--resolution", "--prune", "--smooth",
        "--threshold", "--spacing", "--tol", "--max-unknowns", "--interp", "--format", "--prefix",
        "--skeleton", "--bending", "--sides", "--symmetry", "--stage", "--report", "--flatness",
        "--clearance", "--genus", "--proxy-faces", "--jobs", "--loose-above", "--max-vertices",
    ];

    pub fn parse(argv: Vec<String>) -> Result<Args, String> {
        let mut positional = Vec::new();
        let mut flags = HashMap::new();
        let mut it = argv.into_iter();
        while let Some(a) = it.next() {
            if Self::VALUED.contains(&a.as_str()) {
                let v = it.next().ok_or_else(|| format!("{a} needs a value"))?;
                let key = if a == "-o" { "--out".to_string() } else { a };
                flags.insert(key, Some(v));
            } else if let Some((k, v)) = a.split_once('=').filter(|_| a.starts_with("--")) {
                flags.insert(k.to_string(), Some(v.to_string()));
            } else if a.starts_with("--") {
                flags.insert(a, None);
            } else {
                positional.push(a);
            }
        }
        Ok(Args { positional, flags })
    }

    /// The i-th positional argument, or an error naming it.
    pub fn pos(&self, i: usize, what: &str) -> Result<&str, String> {
        self.positional.get(i).map(|s| s.as_str()).ok_or_else(|| format!("missing {what}"))
    }

    pub fn flag(&self, name: &str) -> Option<&str> {
        self.flags.get(name).and_then(|v| v.as_deref())
    }

    pub fn switch(&self, name: &str) -> bool {
        self.flags.contains_key(name)
    }

    /// A numeric flag with a default; a value that does not parse is an error.
    pub fn num<T: std::str::FromStr>(&self, name: &str, default: T) -> Result<T, String> {
        match self.flag(name) {
            None => Ok(default),
            Some(v) => v.parse().map_err(|_| format!("{name}: `{v}` is not a valid number")),
        }
    }

    /// The output path given with -o / --out.
    pub fn out(&self) -> Result<&str, String> {
        self.flag("--out").ok_or_else(|| "missing -o OUT".to_string())
    }
}
