//! Turntable camera (Blender's default): yaw about the world up axis (+Y), pitch clamped short
//! of the poles, so the horizon never rolls. Left drag orbits, right drag pans, the wheel zooms
//! toward the point under the cursor.
//!
//! ```
//! use cagelab_render::Camera;
//! use glam::Vec3;
//! let mut c = Camera::default();
//! c.frame(Vec3::splat(-1.0), Vec3::splat(1.0), 1.5);
//! let text = c.to_text();
//! assert_eq!(Camera::from_text(&text).unwrap().to_text(), text);
//! ```

use glam::{Mat4, Vec3, Vec4};

#[derive(Clone, Debug, PartialEq)]
pub struct Camera {
    /// Point the camera orbits about.
    pub target: Vec3,
    /// Eye-to-target distance.
    pub distance: f32,
    /// Rotation about +Y, radians (0 = looking down -Z).
    pub yaw: f32,
    /// Elevation, radians, in (-π/2, π/2).
    pub pitch: f32,
    /// Vertical field of view, radians.
    pub fov_y: f32,
    /// Radius of the framed scene, sets near/far planes.
    pub scene_radius: f32,
}

const PITCH_LIMIT: f32 = 1.55;
/// Radians per pixel of drag.
const ORBIT_SPEED: f32 = 0.008;

impl Default for Camera {
    fn default() -> Self {
        Camera { target: Vec3::ZERO, distance: 3.0, yaw: 0.0, pitch: 0.0, fov_y: 40f32.to_radians(), scene_radius: 1.0 }
    }
}

impl Camera {
    /// Unit vector from the target toward the eye.
    pub fn back(&self) -> Vec3 {
        Vec3::new(self.pitch.cos() * self.yaw.sin(), self.pitch.sin(), self.pitch.cos() * self.yaw.cos())
    }
    pub fn eye(&self) -> Vec3 {
        self.target + self.back() * self.distance
    }
    /// Camera right and up axes in world space.
    pub fn axes(&self) -> (Vec3, Vec3) {
        let back = self.back();
        let right = Vec3::Y.cross(back).normalize_or(Vec3::X);
        let up = back.cross(right);
        (right, up)
    }

    /// Orbit by a mouse drag of (dx, dy) pixels.
    pub fn orbit(&mut self, dx: f32, dy: f32) {
        self.yaw -= dx * ORBIT_SPEED;
        self.pitch = (self.pitch + dy * ORBIT_SPEED).clamp(-PITCH_LIMIT, PITCH_LIMIT);
    }

    /// Half extents (width, height) of the view at the target's depth.
    fn half_extent(&self, aspect: f32) -> (f32, f32) {
        let hh = self.distance * (self.fov_y * 0.5).tan();
        (hh * aspect, hh)
    }

    /// Pan by a drag of (dx, dy) pixels in a viewport `height_px` tall: the point under the
    /// cursor at the target's depth follows the cursor.
    pub fn pan(&mut self, dx: f32, dy: f32, height_px: f32) {
        let (right, up) = self.axes();
        let (_, hh) = self.half_extent(1.0);
        let per_px = 2.0 * hh / height_px.max(1.0);
        self.target += (-dx * right + dy * up) * per_px;
    }

    /// Zoom by `steps` wheel notches (positive = closer) toward the cursor at normalised device
    /// coordinates (ndc_x, ndc_y) ∈ [-1, 1]²: the point under the cursor on the focal plane stays put.
    pub fn zoom_at(&mut self, steps: f32, ndc_x: f32, ndc_y: f32, aspect: f32) {
        let factor = 0.9f32.powf(steps).clamp(0.05, 20.0);
        let (right, up) = self.axes();
        let (hw, hh) = self.half_extent(aspect);
        let p = self.target + right * ndc_x * hw + up * ndc_y * hh;
        self.target = p + (self.target - p) * factor;
        self.distance = (self.distance * factor).max(1e-6 * self.scene_radius.max(1e-12));
    }

    /// Frame the box [lo, hi] in a view of the given aspect (width / height): centre it and fit
    /// its bounding sphere within both the vertical and the horizontal field of view.
    pub fn frame(&mut self, lo: Vec3, hi: Vec3, aspect: f32) {
        let r = ((hi - lo).length() * 0.5).max(1e-9);
        self.target = (lo + hi) * 0.5;
        self.scene_radius = r;
        let half_x = ((self.fov_y * 0.5).tan() * aspect.max(1e-3)).atan();
        let half = (self.fov_y * 0.5).min(half_x);
        self.distance = r / half.sin() * 1.05;
    }

    /// Frame the part [lo, hi] of a scene [scene_lo, scene_hi] (e.g. one offending cage face):
    /// like [`Camera::frame`] for the part (viewing direction kept), but the near / far planes
    /// still hold the whole scene, so nothing around the part is clipped away.
    pub fn frame_part(&mut self, lo: Vec3, hi: Vec3, aspect: f32, scene_lo: Vec3, scene_hi: Vec3) {
        self.frame(lo, hi, aspect);
        let scene = (scene_hi - scene_lo).length() * 0.5 + ((scene_lo + scene_hi) * 0.5 - self.target).length();
        self.scene_radius = self.scene_radius.max(scene);
    }

    /// Move back along the view direction (target and angles kept) until the box [lo, hi] fits a
    /// view of `aspect`: e.g. a camera shared from a wide screen, opened on a phone. Never moves
    /// closer. The sphere around the target through the box's far side must fit the narrower of
    /// the two fields of view (the same margin as `frame`).
    pub fn keep_in_view(&mut self, lo: Vec3, hi: Vec3, aspect: f32) {
        let r = (hi - lo).length() * 0.5 + ((lo + hi) * 0.5 - self.target).length();
        let half_x = ((self.fov_y * 0.5).tan() * aspect.max(1e-3)).atan();
        let half = (self.fov_y * 0.5).min(half_x);
        self.distance = self.distance.max(r.max(1e-9) / half.sin() * 1.05);
    }

    /// Front view of the box (yaw 0, pitch 0), then frame.
    pub fn reset_view(&mut self, lo: Vec3, hi: Vec3, aspect: f32) {
        self.yaw = 0.0;
        self.pitch = 0.0;
        self.frame(lo, hi, aspect);
    }

    pub fn view(&self) -> Mat4 {
        Mat4::look_at_rh(self.eye(), self.target, Vec3::Y)
    }

    /// Perspective projection with depth in [0, 1] (wgpu convention).
    pub fn proj(&self, aspect: f32) -> Mat4 {
        let near = (self.distance - 2.0 * self.scene_radius).max(self.distance * 0.002);
        let far = self.distance + 4.0 * self.scene_radius;
        Mat4::perspective_rh(self.fov_y, aspect.max(1e-6), near, far)
    }

    pub fn view_proj(&self, aspect: f32) -> Mat4 {
        self.proj(aspect) * self.view()
    }

    /// Project a world point to pixel coordinates (x right, y down) in a w×h viewport,
    /// with its depth in [0, 1]; None when behind the eye.
    pub fn project(&self, p: Vec3, w: f32, h: f32) -> Option<(f32, f32, f32)> {
        let c = self.view_proj(w / h) * Vec4::new(p.x, p.y, p.z, 1.0);
        if c.w <= 0.0 {
            return None;
        }
        let n = c.truncate() / c.w;
        Some(((n.x + 1.0) * 0.5 * w, (1.0 - n.y) * 0.5 * h, n.z))
    }

    /// The ray (origin = eye, unit direction) through pixel (x, y) of a w×h view.
    pub fn ray(&self, x: f32, y: f32, w: f32, h: f32) -> (Vec3, Vec3) {
        let ndc_x = 2.0 * x / w.max(1.0) - 1.0;
        let ndc_y = 1.0 - 2.0 * y / h.max(1.0);
        let (right, up) = self.axes();
        let hh = (self.fov_y * 0.5).tan();
        let dir = (-self.back() + right * ndc_x * hh * (w / h.max(1.0)) + up * ndc_y * hh).normalize();
        (self.eye(), dir)
    }

    /// Text form for copy / paste: `cagelab-camera 1 tx ty tz distance yaw° pitch° fov° radius`.
    pub fn to_text(&self) -> String {
        format!(
            "cagelab-camera 1 {} {} {} {} {} {} {} {}",
            self.target.x,
            self.target.y,
            self.target.z,
            self.distance,
            self.yaw.to_degrees(),
            self.pitch.to_degrees(),
            self.fov_y.to_degrees(),
            self.scene_radius
        )
    }

    /// Parse [`Camera::to_text`] output; a clear message when it is not a camera.
    pub fn from_text(s: &str) -> Result<Camera, String> {
        let t: Vec<&str> = s.split_whitespace().collect();
        if t.len() != 10 || t[0] != "cagelab-camera" || t[1] != "1" {
            return Err("not a CageLab camera (expected `cagelab-camera 1` followed by 8 numbers)".into());
        }
        let mut v = [0f32; 8];
        for (i, x) in t[2..].iter().enumerate() {
            v[i] = x.parse::<f32>().map_err(|_| format!("camera value `{x}` is not a number"))?;
            if !v[i].is_finite() {
                return Err("camera values must be finite numbers".into());
            }
        }
        if v[3] <= 0.0 || v[7] <= 0.0 || !(1.0..=179.0).contains(&v[6]) {
            return Err("camera distance, radius and field of view must be positive".into());
        }
        Ok(Camera {
            target: Vec3::new(v[0], v[1], v[2]),
            distance: v[3],
            yaw: v[4].to_radians(),
            pitch: v[5].to_radians().clamp(-PITCH_LIMIT, PITCH_LIMIT),
            fov_y: v[6].to_radians(),
            scene_radius: v[7],
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn approx(a: Vec3, b: Vec3, eps: f32) -> bool {
        (a - b).length() <= eps
    }

    #[test]
    fn frame_part_centres_the_part_keeps_the_direction_and_clips_nothing_of_the_scene() {
        let mut c = Camera::default();
        c.orbit(40.0, -25.0);
        let (yaw, pitch) = (c.yaw, c.pitch);
        let (slo, shi) = (Vec3::new(-1.0, -2.0, -1.0), Vec3::new(1.0, 2.0, 1.0));
        let (lo, hi) = (Vec3::new(0.8, 1.5, 0.2), Vec3::new(0.9, 1.6, 0.3));
        let (w, h) = (800.0, 600.0);
        c.frame_part(lo, hi, w / h, slo, shi);
        assert!(approx(c.target, (lo + hi) * 0.5, 1e-6));
        assert_eq!((c.yaw, c.pitch), (yaw, pitch));
        let corners = |a: Vec3, b: Vec3| (0..8).map(move |k| Vec3::new([a.x, b.x][k & 1], [a.y, b.y][(k >> 1) & 1], [a.z, b.z][k >> 2]));
        for p in corners(lo, hi) {
            let (x, y, z) = c.project(p, w, h).unwrap();
            assert!((0.0..=w).contains(&x) && (0.0..=h).contains(&y) && (0.0..1.0).contains(&z), "{p} → {x} {y} {z}");
        }
        // The part fills a good share of the view (it is framed, not just centred).
        let xs: Vec<f32> = corners(lo, hi).map(|p| c.project(p, w, h).unwrap().1).collect();
        let span = xs.iter().copied().fold(f32::MIN, f32::max) - xs.iter().copied().fold(f32::MAX, f32::min);
        assert!(span > 0.2 * h, "{span}");
        // Every scene corner in front of the eye beyond the near plane is before the far plane.
        let near = (c.distance - 2.0 * c.scene_radius).max(c.distance * 0.002);
        for p in corners(slo, shi) {
            if (p - c.eye()).dot(-c.back()) > near {
                assert!(c.project(p, w, h).unwrap().2 <= 1.0, "{p} clipped by the far plane");
            }
        }
        assert!(c.scene_radius >= (shi - slo).length() * 0.5);
    }

    #[test]
    fn framing_puts_box_centre_at_screen_centre_and_box_inside_view() {
        let mut c = Camera::default();
        let (lo, hi) = (Vec3::new(1.0, 2.0, 3.0), Vec3::new(3.0, 5.0, 4.0));
        c.frame(lo, hi, 800.0 / 600.0);
        let (x, y, z) = c.project((lo + hi) * 0.5, 800.0, 600.0).unwrap();
        assert!((x - 400.0).abs() < 1e-2 && (y - 300.0).abs() < 1e-2 && (0.0..1.0).contains(&z));
        for i in 0..8 {
            let p = Vec3::new(
                if i & 1 == 0 { lo.x } else { hi.x },
                if i & 2 == 0 { lo.y } else { hi.y },
                if i & 4 == 0 { lo.z } else { hi.z },
            );
            let (x, y, z) = c.project(p, 800.0, 600.0).unwrap();
            assert!((0.0..=800.0).contains(&x) && (0.0..=600.0).contains(&y), "corner off screen");
            assert!((0.0..=1.0).contains(&z), "corner clipped by near/far");
        }
        // A tall, narrow view fits the box horizontally too.
        c.frame(lo, hi, 0.4);
        for i in 0..8 {
            let p = Vec3::new(
                if i & 1 == 0 { lo.x } else { hi.x },
                if i & 2 == 0 { lo.y } else { hi.y },
                if i & 4 == 0 { lo.z } else { hi.z },
            );
            let (x, _, _) = c.project(p, 200.0, 500.0).unwrap();
            assert!((0.0..=200.0).contains(&x), "corner off a narrow screen: {x}");
        }
    }

    #[test]
    fn keep_in_view_fits_a_wide_screen_camera_on_a_narrow_screen() {
        let (lo, hi) = (Vec3::new(-2.0, 0.0, -0.5), Vec3::new(2.0, 1.5, 0.5));
        let corners = |c: &Camera, w: f32, h: f32| {
            (0..8).all(|i| {
                let p = Vec3::new([lo.x, hi.x][i & 1], [lo.y, hi.y][(i >> 1) & 1], [lo.z, hi.z][(i >> 2) & 1]);
                c.project(p, w, h).is_some_and(|(x, y, _)| (0.0..=w).contains(&x) && (0.0..=h).contains(&y))
            })
        };
        let mut c = Camera::default();
        c.frame(lo, hi, 820.0 / 690.0);
        c.orbit(60.0, -20.0);
        c.pan(30.0, 10.0, 690.0);
        // On the screen it was made for, keep_in_view never moves closer.
        let d0 = c.distance;
        c.keep_in_view(lo, hi, 820.0 / 690.0);
        assert!(c.distance >= d0);
        // A phone in portrait: the wide box was cut on the sides; after keep_in_view it is whole,
        // seen from the same direction about the same target.
        let (w, h) = (412.0, 600.0);
        let before = c.clone();
        assert!(!corners(&c, w, h), "the test needs a camera that cuts the box");
        c.keep_in_view(lo, hi, w / h);
        assert!(corners(&c, w, h), "box still cut at distance {}", c.distance);
        assert_eq!((c.target, c.yaw, c.pitch, c.fov_y), (before.target, before.yaw, before.pitch, before.fov_y));
        // Idempotent once it fits.
        let d1 = c.distance;
        c.keep_in_view(lo, hi, w / h);
        assert_eq!(c.distance, d1);
    }

    #[test]
    fn zoom_keeps_point_under_cursor() {
        let mut c = Camera::default();
        c.frame(Vec3::splat(-1.0), Vec3::splat(1.0), 1.0);
        c.orbit(40.0, -25.0);
        let (w, h) = (800.0, 600.0);
        let (ndc_x, ndc_y) = (0.5, -0.3);
        let (right, up) = c.axes();
        let hh = c.distance * (c.fov_y * 0.5).tan();
        let p = c.target + right * ndc_x * hh * (w / h) + up * ndc_y * hh;
        let before = c.project(p, w, h).unwrap();
        let d0 = c.distance;
        c.zoom_at(3.0, ndc_x, ndc_y, w / h);
        let after = c.project(p, w, h).unwrap();
        assert!((before.0 - after.0).abs() < 0.05 && (before.1 - after.1).abs() < 0.05);
        assert!((c.distance - d0 * 0.9f32.powi(3)).abs() < 1e-4);
    }

    #[test]
    fn pan_moves_target_point_with_cursor() {
        let mut c = Camera::default();
        c.frame(Vec3::splat(-1.0), Vec3::splat(1.0), 1.0);
        let t0 = c.target;
        let (x0, y0, _) = c.project(t0, 800.0, 600.0).unwrap();
        c.pan(50.0, 20.0, 600.0);
        let (x1, y1, _) = c.project(t0, 800.0, 600.0).unwrap();
        // The old target moves on screen by the drag amount.
        assert!((x1 - x0 - 50.0).abs() < 0.1, "{x0} {x1}");
        assert!((y1 - y0 - 20.0).abs() < 0.1, "{y0} {y1}");
    }

    #[test]
    fn ray_through_a_projected_point_passes_through_it() {
        let mut c = Camera::default();
        c.frame(Vec3::splat(-1.0), Vec3::splat(1.0), 1.5);
        c.orbit(30.0, 12.0);
        let p = Vec3::new(0.3, -0.2, 0.5);
        let (x, y, _) = c.project(p, 900.0, 600.0).unwrap();
        let (o, d) = c.ray(x, y, 900.0, 600.0);
        let closest = o + d * (p - o).dot(d);
        assert!((closest - p).length() < 1e-4);
    }

    #[test]
    fn orbit_keeps_distance_and_pitch_is_clamped() {
        let mut c = Camera::default();
        let e0 = (c.eye() - c.target).length();
        c.orbit(123.0, 10000.0);
        assert!(((c.eye() - c.target).length() - e0).abs() < 1e-4);
        assert!(c.pitch <= PITCH_LIMIT);
        let (_, up) = c.axes();
        assert!(up.y > 0.0, "turntable never flips upside down");
    }

    #[test]
    fn text_round_trip_and_errors() {
        let mut c = Camera::default();
        c.frame(Vec3::new(-0.3, 0.1, 2.0), Vec3::new(5.0, 7.0, 9.5), 1.0);
        c.orbit(17.0, -33.0);
        let d = Camera::from_text(&c.to_text()).unwrap();
        assert!(approx(d.eye(), c.eye(), 1e-4) && approx(d.target, c.target, 1e-6));
        assert!(Camera::from_text("hello").is_err());
        assert!(Camera::from_text("cagelab-camera 1 0 0 0 nan 0 0 40 1").is_err());
        assert!(Camera::from_text("cagelab-camera 1 0 0 0 -1 0 0 40 1").is_err());
    }
}
