//! Posing a cage (thesis §5.3): edits of the selected handles (translate, rotate about the
//! selection's barycentre, scale about it) as pure functions of a pose, and picking handles on
//! screen. Plain data and math, tested natively. The pose and its undo history are the app's
//! (web/src/app/pose.ts): it asks [`edited`] for the next pose and gives it to the viewer.

use cagelab_render::Camera;
use glam::{DQuat, DVec3, Vec3};

/// One edit of the selected handles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PoseEdit {
    /// Move by this vector.
    Translate(DVec3),
    /// Rotate by `angle` radians about `axis` through the selection's barycentre.
    Rotate { axis: DVec3, angle: f64 },
    /// Scale about the selection's barycentre (factor > 0).
    Scale(f64),
}

/// Barycentre of the handles flagged in `selected` (#C) of `pose` (#C×3); None when none is.
pub fn barycentre(pose: &[DVec3], selected: &[bool]) -> Option<DVec3> {
    let (sum, n) = pose.iter().zip(selected).filter(|(_, s)| **s).fold((DVec3::ZERO, 0usize), |(a, n), (p, _)| (a + *p, n + 1));
    (n > 0).then(|| sum / n as f64)
}

/// The pose (#C×3) after `edit` of the handles flagged in `selected` (#C); the others keep their
/// positions. A degenerate edit (no selection, zero axis, non-positive or non-finite factor)
/// returns the pose unchanged.
pub fn edited(pose: &[DVec3], selected: &[bool], edit: PoseEdit) -> Vec<DVec3> {
    let f: Box<dyn Fn(DVec3) -> DVec3> = match (edit, barycentre(pose, selected)) {
        (_, None) => return pose.to_vec(),
        (PoseEdit::Translate(d), _) => Box::new(move |p| p + d),
        (PoseEdit::Rotate { axis, angle }, Some(c)) => match axis.try_normalize() {
            Some(ax) => {
                let q = DQuat::from_axis_angle(ax, angle);
                Box::new(move |p| c + q * (p - c))
            }
            None => return pose.to_vec(),
        },
        (PoseEdit::Scale(k), Some(c)) if k.is_finite() && k > 0.0 => Box::new(move |p| c + (p - c) * k),
        (PoseEdit::Scale(_), _) => return pose.to_vec(),
    };
    pose.iter().zip(selected.iter().chain(std::iter::repeat(&false))).map(|(p, s)| if *s { f(*p) } else { *p }).collect()
}

/// The cage's pose as drawn and the handle selection (both given by the app).
///
/// * `rest`: #C×3 rest positions (what coordinates were bound to).
/// * `current`: #C×3 posed positions.
/// * `selected`: #C flags.
#[derive(Clone, Debug, Default)]
pub struct Pose {
    pub rest: Vec<DVec3>,
    pub current: Vec<DVec3>,
    pub selected: Vec<bool>,
}

/// How a rubber band or click changes the selection.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SelectOp {
    Add,
    Remove,
}

impl Pose {
    pub fn new(rest: Vec<DVec3>) -> Pose {
        let n = rest.len();
        Pose { current: rest.clone(), rest, selected: vec![false; n] }
    }

    pub fn selected_indices(&self) -> Vec<usize> {
        (0..self.selected.len()).filter(|&i| self.selected[i]).collect()
    }

    /// Barycentre of the selected handles (None when nothing is selected).
    pub fn barycentre(&self) -> Option<DVec3> {
        barycentre(&self.current, &self.selected)
    }

    /// Apply `edit` to the selection ([`edited`]).
    pub fn edit(&mut self, edit: PoseEdit) {
        self.current = edited(&self.current, &self.selected, edit);
    }

    /// Make the current pose the new rest pose (for "Rebind" after editing with no coordinates).
    pub fn rebase(&mut self) {
        self.rest = self.current.clone();
    }

    /// The handle nearest to pixel (x, y) within `radius_px`, in a w×h view.
    pub fn pick(&self, cam: &Camera, w: f32, h: f32, x: f32, y: f32, radius_px: f32) -> Option<usize> {
        let mut best: Option<(usize, f32, f32)> = None;
        for (i, p) in self.current.iter().enumerate() {
            if let Some((px, py, z)) = cam.project(p.as_vec3(), w, h) {
                let d = ((px - x).powi(2) + (py - y).powi(2)).sqrt();
                if d <= radius_px && best.is_none_or(|(_, bd, bz)| d < bd - 0.5 || (d < bd + 0.5 && z < bz)) {
                    best = Some((i, d, z));
                }
            }
        }
        best.map(|b| b.0)
    }

    /// Handles whose projection lies in the pixel rectangle (x0,y0)–(x1,y1) and for which
    /// `visible(i)` holds, in index order (the selection is not changed).
    pub fn in_rect(&self, cam: &Camera, w: f32, h: f32, rect: [f32; 4], visible: impl Fn(usize) -> bool) -> Vec<usize> {
        let (x0, x1) = (rect[0].min(rect[2]), rect[0].max(rect[2]));
        let (y0, y1) = (rect[1].min(rect[3]), rect[1].max(rect[3]));
        (0..self.current.len())
            .filter(|&i| {
                cam.project(self.current[i].as_vec3(), w, h)
                    .is_some_and(|(px, py, _)| px >= x0 && px <= x1 && py >= y0 && py <= y1 && visible(i))
            })
            .collect()
    }

    /// Apply `op` to every handle of [`Pose::in_rect`]. Returns how many handles changed.
    pub fn select_rect(
        &mut self,
        cam: &Camera,
        w: f32,
        h: f32,
        rect: [f32; 4],
        op: SelectOp,
        visible: impl Fn(usize) -> bool,
    ) -> usize {
        let v = op == SelectOp::Add;
        let mut n = 0;
        for i in self.in_rect(cam, w, h, rect, visible) {
            if self.selected[i] != v {
                self.selected[i] = v;
                n += 1;
            }
        }
        n
    }
}

/// World-space translation for a drag of (dx, dy) pixels at the depth of `at`, optionally
/// constrained to one camera-frame axis (0 = x/right, 1 = y/up, 2 = z/toward the viewer).
pub fn drag_translation(cam: &Camera, h_px: f32, at: DVec3, dx: f32, dy: f32, axis: Option<usize>) -> DVec3 {
    let (right, up) = cam.axes();
    let back = cam.back();
    let depth = (at.as_vec3() - cam.eye()).dot(-back).max(1e-6);
    let per_px = 2.0 * depth * (cam.fov_y * 0.5).tan() / h_px.max(1.0);
    let free: Vec3 = (right * dx - up * dy) * per_px;
    let v = match axis {
        None => free,
        Some(0) => right * (dx * per_px),
        Some(1) => up * (-dy * per_px),
        Some(_) => back * (-dy * per_px),
    };
    v.as_dvec3()
}

/// Rotation (axis, angle) for a drag of (dx, dy) pixels: free = trackball-like about the axis
/// perpendicular to the drag in the view plane; constrained = about one camera-frame axis.
pub fn drag_rotation(cam: &Camera, dx: f32, dy: f32, axis: Option<usize>) -> (DVec3, f64) {
    let (right, up) = cam.axes();
    let back = cam.back();
    let speed = 0.01f64;
    match axis {
        None => {
            let a = up * dx + right * dy;
            let len = (dx * dx + dy * dy).sqrt() as f64;
            (a.as_dvec3(), len * speed)
        }
        Some(0) => (right.as_dvec3(), dy as f64 * speed),
        Some(1) => (up.as_dvec3(), dx as f64 * speed),
        Some(_) => (back.as_dvec3(), -dx as f64 * speed),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> Pose {
        Pose::new(vec![DVec3::ZERO, DVec3::X, DVec3::new(1.0, 1.0, 0.0), DVec3::Y])
    }

    #[test]
    fn rotate_about_barycentre_keeps_it_and_distances() {
        let mut p = square();
        p.selected = vec![true, true, true, false];
        let c = p.barycentre().unwrap();
        p.edit(PoseEdit::Rotate { axis: DVec3::Z, angle: 0.7 });
        assert!((p.barycentre().unwrap() - c).length() < 1e-12);
        assert!(((p.current[0] - p.current[1]).length() - 1.0).abs() < 1e-12);
        assert_eq!(p.current[3], DVec3::Y, "unselected handle untouched");
    }

    #[test]
    fn edits_move_only_the_selection_and_leave_their_input_alone() {
        let rest = square().current;
        let sel = [false, true, true, false];
        let scaled = edited(&rest, &sel, PoseEdit::Scale(2.0));
        assert!(((scaled[1] - scaled[2]).length() - 2.0).abs() < 1e-12);
        assert_eq!(barycentre(&scaled, &sel), barycentre(&rest, &sel), "scaled about the barycentre");
        let moved = edited(&scaled, &sel, PoseEdit::Translate(DVec3::Z));
        for i in 0..4 {
            let want = if sel[i] { scaled[i] + DVec3::Z } else { rest[i] };
            assert_eq!(moved[i], want);
        }
        assert_eq!(rest, square().current);
        // Degenerate edits change nothing.
        assert_eq!(edited(&rest, &[false; 4], PoseEdit::Translate(DVec3::X)), rest);
        assert_eq!(edited(&rest, &sel, PoseEdit::Scale(0.0)), rest);
        assert_eq!(edited(&rest, &sel, PoseEdit::Scale(f64::NAN)), rest);
        assert_eq!(edited(&rest, &sel, PoseEdit::Rotate { axis: DVec3::ZERO, angle: 1.0 }), rest);
        // A short selection counts as unselected past its end.
        assert_eq!(edited(&rest, &[true], PoseEdit::Translate(DVec3::X))[1], rest[1]);
    }

    #[test]
    fn pick_and_rubber_band_use_the_camera_projection() {
        let mut p = square();
        let mut cam = Camera::default();
        cam.frame(Vec3::new(0.0, 0.0, 0.0), Vec3::new(1.0, 1.0, 0.0), 1.0);
        let (w, h) = (400.0, 400.0);
        let (x, y, _) = cam.project(Vec3::new(1.0, 1.0, 0.0), w, h).unwrap();
        assert_eq!(p.pick(&cam, w, h, x + 2.0, y - 1.0, 8.0), Some(2));
        assert_eq!(p.pick(&cam, w, h, x + 50.0, y, 8.0), None);
        // A band around the right half holds handles 1 and 2 (the selection untouched).
        assert_eq!(p.in_rect(&cam, w, h, [400.0, 400.0, 200.0, 0.0], |_| true), vec![1, 2]);
        assert_eq!(p.in_rect(&cam, w, h, [200.0, 0.0, 400.0, 400.0], |i| i != 1), vec![2]);
        assert!(p.selected_indices().is_empty());
        let n = p.select_rect(&cam, w, h, [200.0, 0.0, 400.0, 400.0], SelectOp::Add, |_| true);
        assert_eq!(n, 2);
        assert_eq!(p.selected_indices(), vec![1, 2]);
        let n = p.select_rect(&cam, w, h, [0.0, 0.0, 400.0, 400.0], SelectOp::Remove, |i| i == 1);
        assert_eq!(n, 1);
        assert_eq!(p.selected_indices(), vec![2]);
    }

    #[test]
    fn drag_translation_follows_the_cursor_at_handle_depth() {
        let mut cam = Camera::default();
        cam.frame(Vec3::splat(-1.0), Vec3::splat(1.0), 800.0 / 600.0);
        let at = DVec3::new(0.2, 0.1, 0.3);
        let (w, h) = (800.0, 600.0);
        let (x0, y0, _) = cam.project(at.as_vec3(), w, h).unwrap();
        let d = drag_translation(&cam, h, at, 40.0, -25.0, None);
        let (x1, y1, _) = cam.project((at + d).as_vec3(), w, h).unwrap();
        assert!((x1 - x0 - 40.0).abs() < 0.2 && (y1 - y0 + 25.0).abs() < 0.2, "{x1} {y1}");
        let dx = drag_translation(&cam, h, at, 40.0, -25.0, Some(0));
        let (right, _) = cam.axes();
        assert!((dx.normalize() - right.as_dvec3()).length() < 1e-6);
    }
}
