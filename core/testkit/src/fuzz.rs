//! Deterministic mutation fuzzing shared by the crates' fuzz tests and the long fuzz run
//! (`cargo run --release -p cagelab-cli --example fuzz`): a seedable RNG, byte/number mutations of
//! valid files, and [`Probe`], which runs one input through a reader and the steps after it under
//! catch_unwind with a per-input time and memory budget, collecting what went wrong.

use crate::budget::measure;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::time::Duration;

/// splitmix64: deterministic, seedable.
pub struct Rng(pub u64);

impl Rng {
    #[allow(clippy::should_implement_trait)] // an endless stream, not an Iterator
    pub fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E3779B97F4A7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58476D1CE4E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D049BB133111EB);
        z ^ (z >> 31)
    }
    /// Uniform in 0..n (0 when n is 0).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// Numbers that stress counts, indices and coordinates when they replace a digit run.
const NUMBERS: [&[u8]; 10] = [
    b"4294967296",
    b"99999999999999999999",
    b"18446744073709551615",
    b"-1",
    b"nan",
    b"1e999",
    b"0",
    b"1e6",
    b"4e-42",
    b"65536",
];

/// Largest input line repetition makes (so mutants stay small enough to run by the thousand).
const MAX_GROWN: usize = 128 << 10;

/// 1–4 random edits of `src`: truncation, byte set / flip, insertion, deletion, a 4-byte word
/// overwritten (binary counts and offsets), a digit replaced by a hostile number (text counts),
/// or a line duplicated many times (repeated faces, nodes, keys).
pub fn mutate(rng: &mut Rng, src: &[u8]) -> Vec<u8> {
    let mut v = src.to_vec();
    for _ in 0..1 + rng.below(4) {
        let n = v.len();
        match rng.below(8) {
            0 => v.truncate(rng.below(n + 1)),
            1 if n > 0 => {
                let i = rng.below(n);
                v[i] = rng.next() as u8;
            }
            2 if n > 0 => {
                let i = rng.below(n);
                v[i] ^= 1 << rng.below(8);
            }
            3 => {
                let i = rng.below(n + 1);
                let ins: Vec<u8> = (0..1 + rng.below(8)).map(|_| rng.next() as u8).collect();
                v.splice(i..i, ins);
            }
            4 if n > 0 => {
                let i = rng.below(n);
                let j = (i + 1 + rng.below(16)).min(n);
                v.drain(i..j);
            }
            5 if n >= 4 => {
                let i = rng.below(n - 3);
                let w = match rng.below(4) {
                    0 => 0u32,
                    1 => u32::MAX,
                    2 => rng.next() as u32 % 1000,
                    _ => rng.next() as u32,
                };
                v[i..i + 4].copy_from_slice(&w.to_le_bytes());
            }
            6 if n > 0 => {
                // Repeat one line up to 2000 times (high valence, many instances).
                let i = rng.below(n);
                let s = v[..i].iter().rposition(|&b| b == b'\n').map_or(0, |p| p + 1);
                let e = v[i..].iter().position(|&b| b == b'\n').map_or(n, |p| i + p + 1);
                let line = v[s..e].to_vec();
                // At most 2000 copies, and the file stays under MAX_GROWN bytes.
                let room = MAX_GROWN.saturating_sub(n) / line.len().max(1);
                let reps = (1 + rng.below(2000)).min(room);
                let ins: Vec<u8> = line.iter().copied().cycle().take(line.len() * reps).collect();
                v.splice(e..e, ins);
            }
            _ => {
                let digits: Vec<usize> = (0..n).filter(|&i| v[i].is_ascii_digit()).collect();
                if !digits.is_empty() {
                    let i = digits[rng.below(digits.len())];
                    let rep = NUMBERS[rng.below(NUMBERS.len())];
                    v.splice(i..i + 1, rep.iter().copied());
                }
            }
        }
    }
    v
}

#[allow(dead_code)] // each includer uses its own subset
/// Runs inputs under catch_unwind and a per-input budget; keeps the first problems found.
pub struct Probe {
    pub max_time: Duration,
    /// Peak bytes allowed per input: `fixed + per_byte × input length`.
    pub fixed_bytes: usize,
    pub per_byte: usize,
    pub inputs: u64,
    pub accepted: u64,
    pub slowest: Duration,
    pub peak: usize,
    pub problems: Vec<String>,
}

impl Probe {
    pub fn new(max_time: Duration, fixed_bytes: usize, per_byte: usize) -> Probe {
        Probe { max_time, fixed_bytes, per_byte, inputs: 0, accepted: 0, slowest: Duration::ZERO, peak: 0, problems: Vec::new() }
    }

    /// Run `f` on `input` (`what` names it in reports); `f` returns whether the input was accepted.
    pub fn run(&mut self, what: &str, input: &[u8], f: impl FnOnce(&[u8]) -> bool) {
        self.inputs += 1;
        let (r, c) = measure(|| catch_unwind(AssertUnwindSafe(|| f(input))));
        self.slowest = self.slowest.max(c.time);
        self.peak = self.peak.max(c.peak_bytes);
        let show = || format!("{} bytes, starts {:?}", input.len(), String::from_utf8_lossy(&input[..input.len().min(160)]));
        let problem = match r {
            Err(_) => Some(format!("{what}: panic on {}", show())),
            Ok(ok) => {
                self.accepted += ok as u64;
                let budget = self.fixed_bytes + self.per_byte * input.len();
                if c.time > self.max_time || c.peak_bytes > budget {
                    Some(format!("{what}: {c} (budget {:?}, {:.1} MB) on {}", self.max_time, budget as f64 / 1e6, show()))
                } else {
                    None
                }
            }
        };
        if let Some(p) = problem {
            if self.problems.len() < 20 {
                self.problems.push(p);
            }
        }
    }

    /// One line of figures.
    pub fn summary(&self) -> String {
        format!(
            "{} inputs ({} accepted), slowest {:.1} ms, peak {:.1} MB, {} problems",
            self.inputs,
            self.accepted,
            self.slowest.as_secs_f64() * 1e3,
            self.peak as f64 / 1e6,
            self.problems.len()
        )
    }
}
