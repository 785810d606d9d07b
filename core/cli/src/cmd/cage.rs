//! `cagelab cage MESH [--skeleton FILE.{tgf,skel,cg}] [--bending FILE.txt|auto|none] [--sides N]
//! [--symmetry auto|off] [--stage base|pre|final] [--proxy-faces N] [--loose-above R --max-vertices N] -o CAGE.{obj,off,ply}
//! [--report REPORT.json]`: skeleton-driven cage (thesis ch. 4). Without `--skeleton` the
//! automatic skeleton is computed; `--bending auto` (default) uses the §4.2 suggestion. Stage
//! `base` is the base complex (§4.1.3–§4.1.4), `pre` adds the pre-inflation (§4.1.5), `final`
//! (default) is *Auto cage*'s pipeline with its fallback ladder (inflation; bending nodes added and
//! the cage regenerated when it is not VALID; else INVALID), the report saying which path was
//! taken; for `pre` and `final` the exit status is 0 only when the cage is VALID. Meshes with more than `--proxy-faces` faces (default 50000,
//! 0 = never) get their skeleton, field and base complex from a decimated proxy; inflation and
//! validity use the full mesh. The report lists per-stage times (ms), counts, the symmetry plane
//! and error, and (pre/final) every validity figure.

use crate::args::Args;
use crate::cmd::trace::field_options;
use cagelab_cage::{base_complex, BaseComplex, BaseOptions, SymmetryMode};
use cagelab_field::Field;
use cagelab_mesh::query::MeshQuery;
use cagelab_mesh::TriMesh;
use cagelab_skeleton::bending::{self, BendingNode};
use cagelab_skeleton::{io, radius, Skeleton};
use std::time::Instant;

/// Everything the stages start from, with the time each input took (ms).
pub struct Inputs {
    /// The mesh the skeleton, field and base complex use (the proxy when one is used).
    pub mesh: TriMesh,
    /// The full mesh when `mesh` is a proxy.
    pub full: Option<TriMesh>,
    pub skeleton: Skeleton,
    pub bending: Vec<BendingNode>,
    pub field: Field,
    pub times: Vec<(String, f64)>,
}

fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

/// Mesh, skeleton (file or automatic), bending nodes (file, auto or none) and field.
pub fn inputs(a: &Args) -> Result<Inputs, String> {
    let mesh_path = a.pos(0, "MESH")?;
    let t = Instant::now();
    let mesh = cagelab_mesh::io::read_path(mesh_path).map_err(|e| e.to_string())?;
    let mut times = vec![("read".to_string(), ms(t))];
    let proxy_faces: usize = a.num("--proxy-faces", cagelab_cage::proxy::DEFAULT_PROXY_FACES)?;
    let (mesh, full) = if proxy_faces > 0 && mesh.num_faces() > proxy_faces {
        let t = Instant::now();
        let p = cagelab_cage::proxy::decimate(&mesh, proxy_faces);
        times.push(("proxy".into(), ms(t)));
        (p, Some(mesh))
    } else {
        (mesh, None)
    };
    let q = MeshQuery::new(&mesh);
    let t = Instant::now();
    let skeleton = match a.flag("--skeleton") {
        Some(p) => skeleton_file(p, &mesh, &q)?,
        None => {
            cagelab_cage::pipeline::auto_skeleton(&mesh, &q, &cagelab_cage::pipeline::AutoOptions::default()).map_err(|e| e.to_string())?
        }
    };
    times.push(("skeleton".into(), ms(t)));
    let t = Instant::now();
    let bending = match bending_flag(a)? {
        Some(b) => b,
        None => bending::suggest_inside(&skeleton, &q, &bending::SuggestOptions::default()).map_err(|e| e.to_string())?,
    };
    times.push(("bending".into(), ms(t)));
    let t = Instant::now();
    let field = Field::build(&mesh, &skeleton, &field_options(a)?, &mut |_| {}).map_err(|e| e.to_string())?;
    for w in field.warnings() {
        eprintln!("field warning: {w}");
    }
    times.push(("field".into(), ms(t)));
    Ok(Inputs { mesh, full, skeleton, bending, field, times })
}

/// A skeleton file measured against `mesh` (`q` its query): a skeleton with radii is checked to lie
/// near the mesh; a rig is resampled by radius, as `cagelab bending` does, so its bending files apply.
fn skeleton_file(path: &str, mesh: &TriMesh, q: &MeshQuery) -> Result<Skeleton, String> {
    let s = io::read_path(path).map_err(|e| e.to_string())?;
    if s.radii.is_some() {
        let (lo, hi) = mesh.bbox();
        cagelab_skeleton::bounds::check_near_box(&s, lo, hi).map_err(|e| e.to_string())?;
        Ok(radius::with_radii(&s, q))
    } else {
        radius::resample_by_radius(&s, q, 0.5, mesh.bbox_diagonal() / 400.0).map_err(|e| e.to_string())
    }
}

/// `--bending`: a file's nodes, none (an empty list), or `auto` (None: the §4.2 suggestion).
fn bending_flag(a: &Args) -> Result<Option<Vec<BendingNode>>, String> {
    match a.flag("--bending").unwrap_or("auto") {
        "auto" => Ok(None),
        "none" => Ok(Some(Vec::new())),
        path => {
            let txt = std::fs::read_to_string(path).map_err(|e| format!("cannot read `{path}`: {e}"))?;
            bending::read_txt(&txt).map(Some).map_err(|e| e.to_string())
        }
    }
}

/// Base-complex options from `--sides`, `--symmetry`, `--seeds`, `--radius-frac`, `--flatness`.
pub fn base_options(a: &Args) -> Result<BaseOptions, String> {
    let d = BaseOptions::default();
    let symmetry = match a.flag("--symmetry").unwrap_or("auto") {
        "auto" => SymmetryMode::Auto,
        "off" => SymmetryMode::Off,
        s => return Err(format!("--symmetry: `{s}` is not auto or off")),
    };
    Ok(BaseOptions {
        sides: a.num("--sides", d.sides)?,
        seeds: a.num("--seeds", d.seeds)?,
        radius_frac: a.num("--radius-frac", d.radius_frac)?,
        flatness: a.num("--flatness", d.flatness)?,
        symmetry,
        ..d
    })
}

/// The base complex stage; its per-stage times are appended to `times`.
pub fn base(inp: &Inputs, opts: &BaseOptions, times: &mut Vec<(String, f64)>) -> Result<BaseComplex, String> {
    let t = Instant::now();
    let bc = base_complex(&inp.mesh, &inp.skeleton, &inp.field, &inp.bending, opts, &mut |_, _| {})
        .map_err(|e| e.to_string())?;
    times.push(("base_complex".into(), ms(t)));
    Ok(bc)
}

/// The cage file by extension: .obj, .off, .ply (polygons kept).
pub fn write_cage(cage: &cagelab_cage::Cage, out: &str) -> Result<(), String> {
    let lower = out.to_ascii_lowercase();
    let text = if lower.ends_with(".off") {
        cage.to_off()
    } else if lower.ends_with(".ply") {
        cage.to_ply()
    } else {
        cage.to_obj()
    };
    std::fs::write(out, text).map_err(|e| format!("cannot write `{out}`: {e}"))
}

/// Report JSON: the stage report with the CLI's input and stage times added.
pub fn report_json(bc: &BaseComplex, times: &[(String, f64)]) -> String {
    let mut r = bc.report.clone();
    let mut all: Vec<(String, f64)> = times.to_vec();
    all.extend(r.stage_ms.iter().map(|(s, t)| (format!("base.{s}"), *t)));
    r.stage_ms = all;
    r.to_json()
}

pub fn run(a: Args) -> Result<(), String> {
    let out = a.out()?;
    let stage = a.flag("--stage").unwrap_or("final");
    if !["base", "pre", "final"].contains(&stage) {
        return Err(format!("--stage {stage}: use base, pre or final"));
    }
    let opts = base_options(&a)?;
    if stage == "final" {
        return run_final(&a, out, opts);
    }
    let inp = inputs(&a)?;
    let mut times = inp.times.clone();
    let bc = base(&inp, &opts, &mut times)?;
    let pre = (stage == "pre").then(|| pre_stage(&inp, &bc, &mut times));
    write_cage(pre.as_ref().map_or(&bc.cage, |v| &v.0), out)?;
    print_base(inp.skeleton.nodes.len(), inp.bending.len(), &bc, &times);
    let extra = pre.as_ref().map(|(_, v, inflation)| {
        crate::cmd::validate::print_report(v);
        println!("inflation       {inflation}");
        let proxy = inp.full.as_ref().map(|_| inp.mesh.num_faces());
        (v, serde_json::json!({ "stage": stage, "inflation": inflation, "proxy_faces": proxy }))
    });
    write_report(&a, &bc, &times, extra)?;
    println!("wrote           {out}");
    match &pre {
        Some((_, v, _)) if !v.valid => Err(format!("the {stage} cage is INVALID: {}", v.problems.join("; "))),
        _ => Ok(()),
    }
}

/// `--stage final`: the one-click pipeline (`pipeline::auto_cage`) with this command's settings,
/// so the CLI goes down the same fallback ladder as *Auto cage* and `cagelab table` (inflation;
/// if not VALID, bending nodes added near the persistent violations and the cage regenerated;
/// else INVALID). A `--skeleton` file is measured against the full mesh. Exit 0 only when VALID.
fn run_final(a: &Args, out: &str, base: BaseOptions) -> Result<(), String> {
    use cagelab_cage::pipeline::{auto_cage, AutoOptions};
    let mesh_path = a.pos(0, "MESH")?;
    let t = Instant::now();
    let mesh = cagelab_mesh::io::read_path(mesh_path).map_err(|e| e.to_string())?;
    let mut times = vec![("read".to_string(), ms(t))];
    let given_skeleton = match a.flag("--skeleton") {
        Some(p) => Some(skeleton_file(p, &mesh, &MeshQuery::new(&mesh))?),
        None => None,
    };
    let given_bending = bending_flag(a)?;
    let given_nodes = given_bending.as_ref().map(|b| b.len());
    // The loose refinement: refine while the volume ratio is above R (0: off), up to N vertices.
    let mut loose = cagelab_cage::tighten::LooseOptions::default();
    loose.above = a.num("--loose-above", loose.above)?;
    loose.max_vertices = a.num("--max-vertices", loose.max_vertices)?;
    if !(loose.above >= 0.0) {
        return Err(format!("--loose-above: {} is not a volume ratio (0 turns it off)", loose.above));
    }
    let opts = AutoOptions {
        loose: (loose.above > 0.0).then_some(loose),
        base,
        field: field_options(a)?,
        proxy_faces: a.num("--proxy-faces", cagelab_cage::proxy::DEFAULT_PROXY_FACES)?,
        given_skeleton,
        given_bending,
        ..Default::default()
    };
    let r = auto_cage(&mesh, &opts, &mut |_, _| {}, &|| false).map_err(|e| e.to_string())?;
    times.extend(r.stage_ms.iter().cloned());
    write_cage(&r.cage, out)?;
    let start_nodes = given_nodes.unwrap_or(r.bending.len() - r.added_bending.len());
    print_base(r.skeleton.nodes.len(), start_nodes, &r.base, &times);
    crate::cmd::validate::print_report(&r.report);
    let path = r.path_text();
    println!("path            {path} ({} inflation iterations, {} blocked moves)", r.inflate_iterations, r.blocked_moves);
    let extra = serde_json::json!({
        "stage": "final",
        "path": path,
        "bending_added": r.added_bending.len(),
        "vertices_added": r.refined_vertices,
        "loose_vertices_added": r.loose_vertices,
        "inflation": { "iterations": r.inflate_iterations, "blocked_moves": r.blocked_moves, "path": path },
        "proxy_faces": r.proxy_faces,
    });
    write_report(a, &r.base, &times, Some((&r.report, extra)))?;
    println!("wrote           {out}");
    if r.report.valid {
        Ok(())
    } else {
        Err(format!("the final cage is INVALID ({path}): {}", r.report.problems.join("; ")))
    }
}

/// The base complex's lines of the printed report, then the stage times and warnings.
/// `skeleton_nodes`, `given_bending`: counts of the skeleton's nodes and of the bending nodes given.
fn print_base(skeleton_nodes: usize, given_bending: usize, bc: &BaseComplex, times: &[(String, f64)]) {
    let r = &bc.report;
    println!(
        "skeleton        {} nodes, {} branches, {} branching nodes, {} cycles",
        skeleton_nodes, r.branches, r.branching_nodes, r.skeleton_cycles
    );
    println!(
        "control nodes   {} ({} bending of {} given, {} leaves, {} middles)",
        r.control_nodes, r.bending_nodes, given_bending, r.leaves, r.middle_sections
    );
    println!(
        "sections        {} × {} sides; {}/{} traces reached the skin",
        r.sections, r.sides, r.traces_reached, r.traces
    );
    println!("steiner         {} added, {} removed", r.steiner_added, r.steiner_removed);
    println!(
        "cage            {} vertices, {} faces ({} triangles, {} quads, {} larger), genus {}",
        r.vertices, r.faces, r.triangles, r.quads, r.ngons, r.genus
    );
    match (&r.symmetry_plane, r.symmetry_error) {
        (Some(p), e) => println!(
            "symmetry        plane n ({:.4}, {:.4}, {:.4}) d {:.4}, error {}, {}",
            p.normal.x,
            p.normal.y,
            p.normal.z,
            p.offset,
            e.map_or("given".into(), |e| format!("{e:.4}")),
            if r.symmetry_used {
                format!("used ({} paired, {} self-symmetric sections)", r.sections_paired, r.sections_self_symmetric)
            } else {
                "not used (above the threshold)".into()
            }
        ),
        _ => println!("symmetry        off"),
    }
    for (s, t) in times {
        println!("time {s:<11} {t:.1} ms");
    }
    for w in &r.warnings {
        println!("warning         {w}");
    }
}

/// `--report R.json`: the base complex's report with the stage times; with a validity report,
/// its figures under "validity" and the keys of `extra` (an object) at the top level.
fn write_report(
    a: &Args,
    bc: &BaseComplex,
    times: &[(String, f64)],
    extra: Option<(&cagelab_cage::validity::ValidityReport, serde_json::Value)>,
) -> Result<(), String> {
    let Some(rp) = a.flag("--report") else { return Ok(()) };
    let mut text = report_json(bc, times);
    if let Some((v, serde_json::Value::Object(extra))) = extra {
        let mut j: serde_json::Value = serde_json::from_str(&text).unwrap_or_default();
        j["validity"] = v.to_json();
        for (k, x) in extra {
            j[k] = x;
        }
        text = serde_json::to_string_pretty(&j).unwrap_or(text);
    }
    std::fs::write(rp, text).map_err(|e| format!("cannot write `{rp}`: {e}"))?;
    println!("wrote           {rp}");
    Ok(())
}

/// Pre-inflation on the full mesh: the cage, its validity report and what the step did (JSON).
fn pre_stage(
    inp: &Inputs,
    bc: &BaseComplex,
    times: &mut Vec<(String, f64)>,
) -> (cagelab_cage::Cage, cagelab_cage::validity::ValidityReport, serde_json::Value) {
    use cagelab_cage::{pipeline, pre_inflate, validity};
    let full = inp.full.as_ref().unwrap_or(&inp.mesh);
    let q = MeshQuery::new(full);
    let mirror = pipeline::mirror_of(bc);
    let t = Instant::now();
    let pre = pre_inflate::pre_inflate(&bc.cage, &inp.field, mirror.as_ref(), &Default::default());
    times.push(("pre_inflate".into(), ms(t)));
    let vopts = validity::ValidityOptions { expected_genus: Some(bc.report.genus), mirror, ..Default::default() };
    let t = Instant::now();
    let r = validity::check(&pre.cage, &q, &vopts);
    times.push(("validity".into(), ms(t)));
    let extra = serde_json::json!({ "intersection_rounds": pre.rounds, "traced": pre.traced, "reached": pre.reached });
    (pre.cage, r, extra)
}
