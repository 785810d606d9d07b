//! Camera moves as pure functions: (camera, input, view size) → the new camera. The app keeps the
//! camera as a plain value in its state and asks here for the next one; the renderer only draws
//! with the camera it is given.
//!
//! ```
//! use cagelab_render::{camera_move::{moved, CameraMove}, Camera};
//! use glam::Vec3;
//! let c = moved(&Camera::default(), &CameraMove::Frame { lo: Vec3::splat(-1.0), hi: Vec3::ONE }, 800.0, 600.0);
//! let d = moved(&c, &CameraMove::Orbit { dx: 30.0, dy: 10.0 }, 800.0, 600.0);
//! assert_eq!(c.target, d.target);
//! ```

use crate::Camera;
use glam::Vec3;

/// One input to the camera. Pixel amounts are CSS px of the view the input came from.
#[derive(Clone, Debug, PartialEq)]
pub enum CameraMove {
    /// Left drag by (dx, dy) px: turntable orbit about the target.
    Orbit { dx: f32, dy: f32 },
    /// Right drag by (dx, dy) px: the point under the cursor at the target's depth follows it.
    Pan { dx: f32, dy: f32 },
    /// `steps` wheel notches (positive = closer) toward the cursor at (x, y) px.
    Zoom { steps: f32, x: f32, y: f32 },
    /// Centre and fit the box [lo, hi], viewing direction kept.
    Frame { lo: Vec3, hi: Vec3 },
    /// Front view (yaw 0, pitch 0) of the box [lo, hi], framed.
    FrontView { lo: Vec3, hi: Vec3 },
    /// Move back (target and angles kept) until the box [lo, hi] fits; never closer.
    KeepInView { lo: Vec3, hi: Vec3 },
    /// Frame the part [lo, hi] of the scene [scene_lo, scene_hi] (near / far hold the scene).
    FramePart { lo: Vec3, hi: Vec3, scene_lo: Vec3, scene_hi: Vec3 },
}

/// The camera after `m` in a view `w`×`h` CSS px; `cam` is not changed.
pub fn moved(cam: &Camera, m: &CameraMove, w: f32, h: f32) -> Camera {
    let mut c = cam.clone();
    let aspect = w.max(1.0) / h.max(1.0);
    match *m {
        CameraMove::Orbit { dx, dy } => c.orbit(dx, dy),
        CameraMove::Pan { dx, dy } => c.pan(dx, dy, h),
        CameraMove::Zoom { steps, x, y } => {
            let ndc_x = 2.0 * x / w.max(1.0) - 1.0;
            let ndc_y = 1.0 - 2.0 * y / h.max(1.0);
            c.zoom_at(steps, ndc_x, ndc_y, aspect);
        }
        CameraMove::Frame { lo, hi } => c.frame(lo, hi, aspect),
        CameraMove::FrontView { lo, hi } => c.reset_view(lo, hi, aspect),
        CameraMove::KeepInView { lo, hi } => c.keep_in_view(lo, hi, aspect),
        CameraMove::FramePart { lo, hi, scene_lo, scene_hi } => c.frame_part(lo, hi, aspect, scene_lo, scene_hi),
    }
    c
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small deterministic generator (no test depends on a seed's luck: many cases, every one checked).
    struct Lcg(u64);
    impl Lcg {
        fn next(&mut self) -> f32 {
            self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((self.0 >> 40) as f32) / (1u64 << 24) as f32
        }
        fn range(&mut self, a: f32, b: f32) -> f32 {
            a + (b - a) * self.next()
        }
        fn vec(&mut self, a: f32, b: f32) -> Vec3 {
            Vec3::new(self.range(a, b), self.range(a, b), self.range(a, b))
        }
    }

    fn corners(lo: Vec3, hi: Vec3) -> impl Iterator<Item = Vec3> {
        (0..8).map(move |k| Vec3::new([lo.x, hi.x][k & 1], [lo.y, hi.y][(k >> 1) & 1], [lo.z, hi.z][k >> 2]))
    }

    /// A random box (lower corner in at.0..at.1 per axis, sides in size.0..size.1) and viewport w×h.
    fn random_box(r: &mut Lcg, at: (f32, f32), size: (f32, f32)) -> (Vec3, Vec3, f32, f32) {
        let lo = r.vec(at.0, at.1);
        let hi = lo + r.vec(size.0, size.1);
        (lo, hi, r.range(200.0, 1600.0), r.range(200.0, 1200.0))
    }

    /// Every corner of lo..hi projects into the w×h viewport (to within `slack` pixels) and, with
    /// `depth`, between the near and far planes.
    fn assert_box_in_view(d: &Camera, lo: Vec3, hi: Vec3, (w, h): (f32, f32), slack: f32, depth: bool, what: &str) {
        for p in corners(lo, hi) {
            let (x, y, z) = d.project(p, w, h).expect("corner behind the eye");
            assert!((-slack..=w + slack).contains(&x) && (-slack..=h + slack).contains(&y), "{what} {w}×{h}: {p} at {x}, {y}");
            assert!(!depth || (0.0..=1.0).contains(&z), "{what}: {p} clipped (depth {z})");
        }
    }

    fn random_camera(r: &mut Lcg) -> Camera {
        Camera {
            target: r.vec(-5.0, 5.0),
            distance: r.range(0.5, 20.0),
            yaw: r.range(-3.0, 3.0),
            pitch: r.range(-1.5, 1.5),
            fov_y: r.range(20.0, 80.0).to_radians(),
            scene_radius: r.range(0.5, 5.0),
        }
    }

    #[test]
    fn orbit_keeps_target_and_distance_and_never_rolls() {
        let mut r = Lcg(1);
        for _ in 0..200 {
            let c = random_camera(&mut r);
            let d = moved(&c, &CameraMove::Orbit { dx: r.range(-500.0, 500.0), dy: r.range(-500.0, 500.0) }, 800.0, 600.0);
            assert_eq!(d.target, c.target);
            assert!(((d.eye() - d.target).length() - (c.eye() - c.target).length()).abs() < 1e-3 * c.distance);
            assert!(d.axes().1.y >= 0.0, "up axis flipped");
        }
    }

    #[test]
    fn zoom_is_monotone_in_steps_and_keeps_the_viewing_direction() {
        let mut r = Lcg(2);
        for _ in 0..100 {
            let c = random_camera(&mut r);
            let (x, y) = (r.range(0.0, 800.0), r.range(0.0, 600.0));
            let mut last = f32::INFINITY;
            for s in -4..=4 {
                let d = moved(&c, &CameraMove::Zoom { steps: s as f32, x, y }, 800.0, 600.0);
                assert!(d.distance < last, "zoom {s}: {} not closer than {last}", d.distance);
                assert_eq!((d.yaw, d.pitch), (c.yaw, c.pitch));
                last = d.distance;
            }
            assert_eq!(moved(&c, &CameraMove::Zoom { steps: 0.0, x, y }, 800.0, 600.0).distance, c.distance);
        }
    }

    #[test]
    fn pan_keeps_distance_and_angles() {
        let mut r = Lcg(3);
        for _ in 0..100 {
            let c = random_camera(&mut r);
            let d = moved(&c, &CameraMove::Pan { dx: r.range(-300.0, 300.0), dy: r.range(-300.0, 300.0) }, 800.0, 600.0);
            assert_eq!((d.distance, d.yaw, d.pitch), (c.distance, c.yaw, c.pitch));
            // The target moves in the camera's image plane only.
            assert!((d.target - c.target).dot(c.back()).abs() < 1e-4 * (1.0 + c.target.length()));
        }
    }

    #[test]
    fn frame_and_front_view_put_the_whole_box_in_the_frustum() {
        let mut r = Lcg(4);
        for i in 0..200 {
            let c = random_camera(&mut r);
            let (lo, hi, w, h) = random_box(&mut r, (-10.0, 10.0), (0.01, 8.0));
            let m = if i % 2 == 0 { CameraMove::Frame { lo, hi } } else { CameraMove::FrontView { lo, hi } };
            let d = moved(&c, &m, w, h);
            assert_box_in_view(&d, lo, hi, (w, h), 0.0, true, &format!("{m:?}"));
            if i % 2 == 1 {
                assert_eq!((d.yaw, d.pitch), (0.0, 0.0));
            } else {
                assert_eq!((d.yaw, d.pitch), (c.yaw, c.pitch));
            }
        }
    }

    #[test]
    fn keep_in_view_never_moves_closer_and_then_holds_the_box() {
        let mut r = Lcg(5);
        for _ in 0..200 {
            let c = random_camera(&mut r);
            let (lo, hi, w, h) = random_box(&mut r, (-3.0, 3.0), (0.1, 3.0));
            let d = moved(&c, &CameraMove::KeepInView { lo, hi }, w, h);
            assert!(d.distance >= c.distance);
            assert_eq!((d.target, d.yaw, d.pitch), (c.target, c.yaw, c.pitch));
            assert_box_in_view(&d, lo, hi, (w, h), 0.5, false, "keep in view");
        }
    }

    #[test]
    fn frame_part_holds_the_part_and_keeps_the_scene_before_the_far_plane() {
        let mut r = Lcg(6);
        for _ in 0..100 {
            let c = random_camera(&mut r);
            let (slo, shi) = (r.vec(-4.0, -1.0), r.vec(1.0, 4.0));
            let lo = slo + (shi - slo) * r.next();
            let hi = lo + Vec3::splat(0.05);
            let d = moved(&c, &CameraMove::FramePart { lo, hi, scene_lo: slo, scene_hi: shi }, 800.0, 600.0);
            assert!((d.target - (lo + hi) * 0.5).length() < 1e-4);
            assert_box_in_view(&d, lo, hi, (800.0, 600.0), 0.0, true, "frame part");
            for p in corners(slo, shi) {
                if let Some((_, _, z)) = d.project(p, 800.0, 600.0) {
                    assert!(z <= 1.0, "scene corner {p} beyond the far plane");
                }
            }
        }
    }

    #[test]
    fn moved_does_not_change_its_input() {
        let c = Camera::default();
        let before = c.clone();
        let _ = moved(&c, &CameraMove::Orbit { dx: 10.0, dy: 5.0 }, 100.0, 100.0);
        assert_eq!(c, before);
    }
}
