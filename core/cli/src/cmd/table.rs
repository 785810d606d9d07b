//! `cagelab table DIR [--jobs N] [--proxy-faces N] -o TABLE.{md,csv}`: *Auto cage* on every mesh
//! in DIR (OBJ/OFF/PLY/STL/glTF, by extension), one row each: the thesis's Table 4.1 columns
//! (M_v, M_f, BN, C_v, C_f, stage times, total) plus VALID, volume ratio, mean / max
//! cage-vertex distance (/ diagonal), clearance, symmetry error and the fallback path. Meshes run in
//! parallel (rayon, `--jobs` threads; default all cores); each row's times are its own wall times.

use crate::args::Args;
use cagelab_cage::pipeline::{auto_cage, AutoOptions, AutoCage};
use rayon::prelude::*;

const COLUMNS: [&str; 19] = [
    "model", "M_v", "M_f", "BN", "C_v", "C_f", "T_skel", "T_field", "T_bc", "T_pre", "T_inf", "T_tot", "VALID", "vol_ratio",
    "mean_d", "max_d", "clearance", "sym_err", "path",
];

pub fn run(a: Args) -> Result<(), String> {
    let dir = a.pos(0, "DIR")?;
    let out = a.out()?;
    let csv = out.to_ascii_lowercase().ends_with(".csv");
    let jobs: usize = a.num("--jobs", 0)?;
    let proxy_faces: usize = a.num("--proxy-faces", cagelab_cage::proxy::DEFAULT_PROXY_FACES)?;
    let exts = ["obj", "off", "ply", "stl", "gltf", "glb"];
    let mut files: Vec<std::path::PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| format!("{dir}: {e}"))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().and_then(|e| e.to_str()).is_some_and(|e| exts.contains(&e.to_ascii_lowercase().as_str())))
        .collect();
    files.sort();
    if files.is_empty() {
        return Err(format!("{dir}: no mesh files ({})", exts.join(", ")));
    }
    let pool = rayon::ThreadPoolBuilder::new().num_threads(jobs).build().map_err(|e| e.to_string())?;
    let t0 = std::time::Instant::now();
    let opts = AutoOptions { proxy_faces, ..Default::default() };
    let rows: Vec<Vec<String>> = pool.install(|| {
        files
            .par_iter()
            .map(|p| {
                let name = p.file_stem().map(|s| s.to_string_lossy().to_string()).unwrap_or_default();
                let t = std::time::Instant::now();
                let row = match cagelab_mesh::io::read_path(p) {
                    Err(e) => error_row(&name, &e.to_string()),
                    Ok(mesh) => match auto_cage(&mesh, &opts, &mut |_, _| {}, &|| false) {
                        Ok(r) => row(&name, &mesh, &r, t.elapsed().as_secs_f64()),
                        Err(e) => error_row(&name, &e.to_string()),
                    },
                };
                eprintln!("{name}: {}", row[12]);
                row
            })
            .collect()
    });
    let wall = t0.elapsed().as_secs_f64();
    let text = if csv { to_csv(&rows) } else { to_markdown(&rows) };
    std::fs::write(out, text).map_err(|e| format!("cannot write `{out}`: {e}"))?;
    let valid = rows.iter().filter(|r| r[12] == "VALID").count();
    println!("{} meshes, {valid} VALID, wall time {wall:.1} s ({} threads); wrote {out}", rows.len(), pool.current_num_threads());
    Ok(())
}

fn stage_sum(r: &AutoCage, name: &str) -> f64 {
    r.stage_ms.iter().filter(|(s, _)| s == name).map(|(_, t)| t).sum::<f64>() / 1e3
}

fn row(name: &str, mesh: &cagelab_mesh::TriMesh, r: &AutoCage, secs: f64) -> Vec<String> {
    let v = &r.report;
    vec![
        name.to_string(),
        mesh.num_vertices().to_string(),
        mesh.num_faces().to_string(),
        r.bending.len().to_string(),
        r.cage.num_vertices().to_string(),
        r.cage.polygons.len().to_string(),
        format!("{:.2}", stage_sum(r, "skeleton") + stage_sum(r, "proxy") + stage_sum(r, "bending")),
        format!("{:.2}", stage_sum(r, "field")),
        format!("{:.2}", stage_sum(r, "base")),
        format!("{:.2}", stage_sum(r, "pre_inflate")),
        format!("{:.2}", stage_sum(r, "inflate")),
        format!("{secs:.2}"),
        if v.valid { "VALID".into() } else { "INVALID".into() },
        format!("{:.3}", v.volume_ratio),
        format!("{:.4}", v.mean_distance),
        format!("{:.4}", v.max_distance),
        format!("{:.1e}", v.min_clearance / v.mesh_diagonal),
        v.symmetry_error.map_or("-".into(), |e| format!("{e:.1e}")),
        r.path_text(),
    ]
}

fn error_row(name: &str, msg: &str) -> Vec<String> {
    let mut r = vec![name.to_string()];
    r.extend((1..COLUMNS.len() - 1).map(|i| if i == 12 { "ERROR".to_string() } else { "-".to_string() }));
    r.push(msg.replace('|', "/"));
    r
}

fn to_markdown(rows: &[Vec<String>]) -> String {
    let mut s = format!("| {} |\n|{}|\n", COLUMNS.join(" | "), COLUMNS.iter().map(|_| "---").collect::<Vec<_>>().join("|"));
    for r in rows {
        s += &format!("| {} |\n", r.join(" | "));
    }
    s
}

fn to_csv(rows: &[Vec<String>]) -> String {
    let q = |x: &String| if x.contains([',', '"']) { format!("\"{}\"", x.replace('"', "\"\"")) } else { x.clone() };
    let mut s = COLUMNS.join(",") + "\n";
    for r in rows {
        s += &(r.iter().map(q).collect::<Vec<_>>().join(",") + "\n");
    }
    s
}
