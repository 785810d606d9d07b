//! Posing a cage (thesis §5.3): selection of handles, rigid-ish edits of the selection
//! (translate, rotate about the selection's barycentre, scale about it), lock, undo / redo,
//! reset to rest. Plain data and math, tested natively; the viewer calls it on input.

use cagelab_render::Camera;
use glam::{DQuat, DVec3, Vec3};

use crate::history::History;

/// The cage's pose and the handle selection.
///
/// * `rest`: #C×3 rest positions (what coordinates were bound to).
/// * `current`: #C×3 posed positions.
/// * `selected`: #C flags.
#[derive(Clone, Debug, Default)]
pub struct Pose {
    pub rest: Vec<DVec3>,
    pub current: Vec<DVec3>,
    pub selected: Vec<bool>,
    pub locked: bool,
    history: History<Vec<DVec3>>,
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
        Pose { current: rest.clone(), rest, selected: vec![false; n], ..Default::default() }
    }

    pub fn selected_indices(&self) -> Vec<usize> {
        (0..self.selected.len()).filter(|&i| self.selected[i]).collect()
    }

    /// Barycentre of the selected handles (None when nothing is selected).
    pub fn barycentre(&self) -> Option<DVec3> {
        let s = self.selected_indices();
        (!s.is_empty()).then(|| s.iter().map(|&i| self.current[i]).sum::<DVec3>() / s.len() as f64)
    }

    /// Start an edit: remember the pose for undo. Call once per drag / nudge, not per event.
    /// Returns false (and records nothing) when the cage is locked or nothing is selected.
    pub fn begin_edit(&mut self) -> bool {
        if self.locked || !self.selected.iter().any(|s| *s) {
            return false;
        }
        self.history.push(self.current.clone());
        true
    }

    fn apply(&mut self, f: impl Fn(DVec3) -> DVec3) {
        if self.locked {
            return;
        }
        for i in 0..self.current.len() {
            if self.selected[i] {
                self.current[i] = f(self.current[i]);
            }
        }
    }

    /// Move the selection by `d`.
    pub fn translate(&mut self, d: DVec3) {
        self.apply(|p| p + d);
    }

    /// Rotate the selection by `angle` radians about `axis` through its barycentre.
    pub fn rotate(&mut self, axis: DVec3, angle: f64) {
        let (Some(c), Some(axis)) = (self.barycentre(), axis.try_normalize()) else { return };
        let q = DQuat::from_axis_angle(axis, angle);
        self.apply(|p| c + q * (p - c));
    }

    /// Scale the selection by `s` about its barycentre.
    pub fn scale(&mut self, s: f64) {
        let Some(c) = self.barycentre() else { return };
        if !(s.is_finite() && s > 0.0) {
            return;
        }
        self.apply(|p| c + (p - c) * s);
    }

    pub fn undo(&mut self) -> bool {
        self.step(true)
    }

    pub fn redo(&mut self) -> bool {
        self.step(false)
    }

    /// Undo (or redo): swap the current pose with the stored one; false when there is none.
    fn step(&mut self, undo: bool) -> bool {
        let cur = std::mem::take(&mut self.current);
        let r = if undo { self.history.undo(cur) } else { self.history.redo(cur) };
        let done = r.is_ok();
        self.current = r.unwrap_or_else(|p| p);
        done
    }

    /// Back to the rest pose (undoable).
    pub fn reset(&mut self) {
        if self.current != self.rest {
            self.history.push(std::mem::replace(&mut self.current, self.rest.clone()));
        }
    }

    /// Make the current pose the new rest pose (for "Rebind" after editing with no coordinates).
    pub fn rebase(&mut self) {
        self.rest = self.current.clone();
    }

    pub fn can_undo(&self) -> bool {
        self.history.can_undo()
    }
    pub fn can_redo(&self) -> bool {
        self.history.can_redo()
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
        assert!(p.begin_edit());
        p.rotate(DVec3::Z, 0.7);
        assert!((p.barycentre().unwrap() - c).length() < 1e-12);
        assert!(((p.current[0] - p.current[1]).length() - 1.0).abs() < 1e-12);
        assert_eq!(p.current[3], DVec3::Y, "unselected handle untouched");
    }

    #[test]
    fn scale_and_translate_then_undo_redo_reset() {
        let mut p = square();
        p.selected[2] = true;
        p.selected[1] = true;
        assert!(p.begin_edit());
        p.scale(2.0);
        assert!(((p.current[1] - p.current[2]).length() - 2.0).abs() < 1e-12);
        let scaled = p.current.clone();
        assert!(p.begin_edit());
        p.translate(DVec3::Z);
        assert!(p.undo());
        assert_eq!(p.current, scaled);
        assert!(p.undo());
        assert_eq!(p.current, p.rest);
        assert!(!p.undo());
        assert!(p.redo());
        assert_eq!(p.current, scaled);
        p.reset();
        assert_eq!(p.current, p.rest);
        assert!(p.undo());
        assert_eq!(p.current, scaled);
    }

    #[test]
    fn lock_prevents_edits() {
        let mut p = square();
        p.selected[0] = true;
        p.locked = true;
        assert!(!p.begin_edit());
        p.translate(DVec3::X);
        assert_eq!(p.current, p.rest);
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
