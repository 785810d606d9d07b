//! One file per keyframe (thesis §5.3.5, "Export Cage / Export Character"): the deformed character
//! as `<prefix><time>.<ext>` and the posed cage, polygons kept, as `<prefix>cage_<time>.<ext>`.

use crate::AnimError;
use cagelab_coords::Cage;
use cagelab_mesh::io::{obj, ply};
use cagelab_mesh::TriMesh;
use glam::DVec3;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FrameFormat {
    Obj,
    /// ASCII PLY (doubles, exact).
    Ply,
}

impl FrameFormat {
    pub fn parse(s: &str) -> Option<FrameFormat> {
        match s.to_ascii_lowercase().as_str() {
            "obj" => Some(FrameFormat::Obj),
            "ply" => Some(FrameFormat::Ply),
            _ => None,
        }
    }
    pub fn ext(self) -> &'static str {
        match self {
            FrameFormat::Obj => "obj",
            FrameFormat::Ply => "ply",
        }
    }
}

/// A time for a file name: at most 3 decimals, trailing zeros trimmed ("0", "0.5", "1.25").
pub fn time_label(t: f64) -> String {
    let s = format!("{:.3}", t);
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s.is_empty() || s == "-0" {
        "0".into()
    } else {
        s.to_string()
    }
}

/// The frame files. `times`: K; `mesh`: the rest character (its triangles are kept);
/// `character`: K × #V deformed positions (empty → no character files); `cage`: the rest cage (its
/// polygons are kept); `cage_poses`: K × #C (empty → no cage files). Returns (file name, bytes),
/// character files first. Two times with the same 3-decimal label get their full time in the name.
pub fn frame_files(
    prefix: &str,
    times: &[f64],
    mesh: &TriMesh,
    character: &[Vec<DVec3>],
    cage: &Cage,
    cage_poses: &[Vec<DVec3>],
    format: FrameFormat,
) -> Result<Vec<(String, Vec<u8>)>, AnimError> {
    if times.is_empty() {
        return Err(AnimError::invalid("the animation has no keyframes"));
    }
    for (what, n) in [("character", character.len()), ("cage", cage_poses.len())] {
        if n != 0 && n != times.len() {
            return Err(AnimError::invalid(format!("{n} {what} frames for {} keyframes", times.len())));
        }
    }
    let mut labels: Vec<String> = times.iter().map(|&t| time_label(t)).collect();
    let clash: Vec<bool> = labels.iter().map(|l| labels.iter().filter(|m| *m == l).count() > 1).collect();
    for (l, (&t, c)) in labels.iter_mut().zip(times.iter().zip(clash)) {
        if c {
            *l = format!("{t}");
        }
    }
    let ext = format.ext();
    let mut out = Vec::new();
    for (k, frame) in character.iter().enumerate() {
        if frame.len() != mesh.num_vertices() {
            return Err(AnimError::invalid(format!(
                "character frame {k} has {} vertices but the character has {}",
                frame.len(),
                mesh.num_vertices()
            )));
        }
        let m = TriMesh::new(frame.clone(), mesh.triangles.clone());
        let bytes = match format {
            FrameFormat::Obj => obj::write(&m).into_bytes(),
            FrameFormat::Ply => ply::write(&m, ply::Encoding::Ascii),
        };
        out.push((format!("{prefix}{}.{ext}", labels[k]), bytes));
    }
    for (k, pose) in cage_poses.iter().enumerate() {
        let posed = cage.with_positions(pose.clone())?;
        let bytes = match format {
            FrameFormat::Obj => posed.to_obj().into_bytes(),
            FrameFormat::Ply => posed.to_ply().into_bytes(),
        };
        out.push((format!("{prefix}cage_{}.{ext}", labels[k]), bytes));
    }
    Ok(out)
}


#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels() {
        assert_eq!(time_label(0.0), "0");
        assert_eq!(time_label(0.5), "0.5");
        assert_eq!(time_label(1.25), "1.25");
        assert_eq!(time_label(2.0), "2");
        assert_eq!(time_label(1.0 / 3.0), "0.333");
        assert_eq!(time_label(10.0), "10");
        assert_eq!(time_label(0.0004), "0");
    }

    #[test]
    fn files_read_back_as_the_frames() {
        let cage = Cage::new(
            vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z],
            vec![vec![0, 2, 1], vec![0, 1, 3], vec![1, 2, 3], vec![0, 3, 2]],
        )
        .unwrap();
        let mesh = TriMesh::new(vec![DVec3::splat(0.1), DVec3::splat(0.2), DVec3::new(0.1, 0.2, 0.3)], vec![[0, 1, 2]]);
        let times = [0.0, 0.5, 1.25];
        let character: Vec<Vec<DVec3>> = (0..3).map(|k| mesh.positions.iter().map(|p| *p + DVec3::X * k as f64 / 3.0).collect()).collect();
        let poses: Vec<Vec<DVec3>> = (0..3).map(|k| cage.positions.iter().map(|p| *p * (1.0 + k as f64 * 0.1)).collect()).collect();
        for format in [FrameFormat::Obj, FrameFormat::Ply] {
            let files = frame_files("walk_", &times, &mesh, &character, &cage, &poses, format).unwrap();
            let names: Vec<&str> = files.iter().map(|f| f.0.as_str()).collect();
            let e = format.ext();
            assert_eq!(
                names,
                [
                    format!("walk_0.{e}"),
                    format!("walk_0.5.{e}"),
                    format!("walk_1.25.{e}"),
                    format!("walk_cage_0.{e}"),
                    format!("walk_cage_0.5.{e}"),
                    format!("walk_cage_1.25.{e}")
                ]
            );
            for k in 0..3 {
                let m = cagelab_mesh::io::read_bytes(&files[k].1, &files[k].0).unwrap();
                assert_eq!(m.positions, character[k]);
                assert_eq!(m.triangles, mesh.triangles);
                let c = Cage::read_bytes(&files[3 + k].1, &files[3 + k].0).unwrap();
                assert_eq!(c.positions, poses[k]);
                assert_eq!(c.polygons, cage.polygons);
            }
        }
        let clash = frame_files("p", &[1.0, 1.0001], &mesh, &character[..2], &cage, &[], FrameFormat::Obj).unwrap();
        assert_eq!(clash[0].0, "p1.obj");
        assert_eq!(clash[1].0, "p1.0001.obj");
        assert!(frame_files("p", &times, &mesh, &character[..2], &cage, &[], FrameFormat::Obj).is_err());
    }
}
