//! `cagelab trace MESH SKELETON POINTS.txt -o HITS.txt [--spacing H --max-unknowns N --tol T]`:
//! builds the harmonic guiding field and traces each point (`x y z` per line) to the skin.
//! Output: one line per input point, `x y z` of the hit or `nan nan nan <status>`.

use crate::args::Args;
use cagelab_field::{Field, FieldOptions, Trace, TraceStatus};
use glam::DVec3;

/// Field options from the shared flags.
pub fn field_options(a: &Args) -> Result<FieldOptions, String> {
    let mut o = FieldOptions::default();
    if let Some(h) = a.flag("--spacing") {
        o.spacing = Some(h.parse().map_err(|_| format!("--spacing: `{h}` is not a number"))?);
    }
    o.max_unknowns = a.num("--max-unknowns", o.max_unknowns)?;
    o.tol = a.num("--tol", o.tol)?;
    Ok(o)
}

/// Read MESH and SKELETON (.tgf/.skel/.cg by extension), build the field, report on stderr.
pub fn build(a: &Args) -> Result<Field, String> {
    let mesh_path = a.pos(0, "MESH")?;
    let skel_path = a.pos(1, "SKELETON")?;
    let mesh = cagelab_mesh::io::read_path(mesh_path).map_err(|e| e.to_string())?;
    let skel = cagelab_skeleton::io::read_path(skel_path).map_err(|e| e.to_string())?;
    let opts = field_options(a)?;
    let t0 = std::time::Instant::now();
    let field = Field::build(&mesh, &skel, &opts, &mut |_| {}).map_err(|e| e.to_string())?;
    let s = field.stats();
    eprintln!(
        "field: grid {}x{}x{}, h {:.5}, {} unknowns, CG {} iterations (residual {:.1e}), {:.2} s",
        s.dims[0],
        s.dims[1],
        s.dims[2],
        s.h,
        s.unknowns,
        s.cg_iterations,
        s.residual,
        t0.elapsed().as_secs_f64()
    );
    for w in field.warnings() {
        eprintln!("warning: {w}");
    }
    Ok(field)
}

/// `x y z` of a reached hit, else `nan nan nan <status>`.
fn hit_line(t: &Trace) -> String {
    if t.status == TraceStatus::Reached {
        format!("{:?} {:?} {:?}", t.hit.x, t.hit.y, t.hit.z)
    } else {
        format!("nan nan nan {}", t.status.as_str())
    }
}

/// Write one [`hit_line`] per trace to `out`; returns how many reached the skin.
pub fn write_hits(out: &str, traces: &[Trace]) -> Result<usize, String> {
    let mut s = String::new();
    for t in traces {
        s.push_str(&hit_line(t));
        s.push('\n');
    }
    std::fs::write(out, s).map_err(|e| format!("cannot write {out}: {e}"))?;
    Ok(traces.iter().filter(|t| t.status == TraceStatus::Reached).count())
}

pub fn run(a: Args) -> Result<(), String> {
    let pts_path = a.pos(2, "POINTS.txt")?;
    let out = a.out()?;
    let text = std::fs::read_to_string(pts_path).map_err(|e| format!("cannot read {pts_path}: {e}"))?;
    let mut pts = Vec::new();
    for (ln, line) in text.lines().enumerate() {
        let l = line.trim();
        if l.is_empty() || l.starts_with('#') {
            continue;
        }
        let v: Vec<f64> = l
            .split_whitespace()
            .map(|t| t.parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|_| format!("{pts_path}, line {}: expected `x y z`", ln + 1))?;
        if v.len() != 3 || !v.iter().all(|x| x.is_finite()) {
            return Err(format!("{pts_path}, line {}: expected three finite numbers `x y z`", ln + 1));
        }
        pts.push(DVec3::new(v[0], v[1], v[2]));
    }
    let field = build(&a)?;
    let t0 = std::time::Instant::now();
    let traces = field.trace_all(&pts);
    let ms = t0.elapsed().as_secs_f64() * 1e3;
    let reached = write_hits(out, &traces)?;
    println!("{} points traced in {ms:.1} ms: {reached} reached the skin; wrote {out}", traces.len());
    Ok(())
}
