//! How the character is drawn: plain data the UI sets.

/// Surface shading mode.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shading {
    /// Per-vertex normals interpolated across faces.
    Smooth,
    /// One normal per face (from screen-space derivatives, so no extra vertex data).
    Flat,
    /// No lighting: the base colour only (silhouette view).
    Unlit,
}

impl Shading {
    pub fn from_name(s: &str) -> Option<Shading> {
        match s {
            "smooth" => Some(Shading::Smooth),
            "flat" => Some(Shading::Flat),
            "unlit" | "none" => Some(Shading::Unlit),
            _ => None,
        }
    }
    pub fn code(self) -> f32 {
        match self {
            Shading::Smooth => 0.0,
            Shading::Flat => 1.0,
            Shading::Unlit => 2.0,
        }
    }
}

/// Drawing options. Colours are sRGB in 0..1 (what a colour picker gives).
#[derive(Clone, Debug, PartialEq)]
pub struct Style {
    pub shading: Shading,
    pub show_mesh: bool,
    pub wireframe: bool,
    pub color: [f32; 3],
    pub wire_color: [f32; 3],
    pub background: [f32; 3],
    /// Character opacity (1 = opaque); below 1 the character is drawn see-through.
    pub opacity: f32,
    /// Weight view: 0 = off; otherwise the character is coloured by its per-vertex scalar
    /// times this factor (1 / max |weight|) on a diverging map.
    pub weight_scale: f32,
    /// Clipping plane (n, d): the character is cut where n·p > d (the Field view).
    pub clip: Option<[f32; 4]>,
}

impl Default for Style {
    fn default() -> Self {
        Style {
            shading: Shading::Smooth,
            show_mesh: true,
            wireframe: false,
            color: [0.80, 0.76, 0.70],
            wire_color: [0.10, 0.10, 0.12],
            background: [0.22, 0.23, 0.25],
            opacity: 1.0,
            weight_scale: 0.0,
            clip: None,
        }
    }
}

/// sRGB (0..1) to linear.
pub fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// Parse `#rrggbb` into sRGB 0..1.
pub fn parse_hex_color(s: &str) -> Option<[f32; 3]> {
    let h = s.strip_prefix('#')?;
    if h.len() != 6 {
        return None;
    }
    let v = u32::from_str_radix(h, 16).ok()?;
    Some([((v >> 16) & 255) as f32 / 255.0, ((v >> 8) & 255) as f32 / 255.0, (v & 255) as f32 / 255.0])
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn hex_colors_parse() {
        assert_eq!(parse_hex_color("#ff0080"), Some([1.0, 0.0, 128.0 / 255.0]));
        assert_eq!(parse_hex_color("ff0080"), None);
        assert_eq!(parse_hex_color("#ff00"), None);
    }
    #[test]
    fn srgb_endpoints() {
        assert_eq!(srgb_to_linear(0.0), 0.0);
        assert!((srgb_to_linear(1.0) - 1.0).abs() < 1e-6);
        assert!((srgb_to_linear(0.5) - 0.214).abs() < 1e-3);
    }
}
