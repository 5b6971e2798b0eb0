//! Colours: a sequential map for pressures, a diverging map for errors (white at zero), and
//! fixed colours for methods and particle kinds.

use plotters::style::RGBColor;

/// The colour `0xRRGGBB`.
fn rgb(hex: u32) -> RGBColor {
    let [_, r, g, b] = hex.to_be_bytes();
    RGBColor(r, g, b)
}

/// Piecewise-linear interpolation through evenly spaced anchors (`0xRRGGBB`), `t` clamped to
/// [0, 1].
fn through(anchors: &[u32], t: f64) -> RGBColor {
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let h = t * (anchors.len() - 1) as f64;
    let k = (h.floor() as usize).min(anchors.len() - 2);
    let f = h - k as f64;
    let mix = |a: u8, b: u8| (a as f64 + f * (b as f64 - a as f64)).round() as u8;
    let (a, b) = (rgb(anchors[k]), rgb(anchors[k + 1]));
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// A perceptually ordered dark-blue → green → yellow map (after matplotlib's viridis).
pub fn sequential(t: f64) -> RGBColor {
    const ANCHORS: [u32; 9] = [
        0x440154, 0x472c7a, 0x3b518b, 0x2c718e, 0x21908d, 0x27ad81, 0x5cc863, 0xaadc32, 0xfde725,
    ];
    through(&ANCHORS, t)
}

/// Blue (t = 0) → white (t = ½) → red (t = 1).
pub fn diverging(t: f64) -> RGBColor {
    const ANCHORS: [u32; 5] = [0x313695, 0x74add1, 0xf7f7f7, 0xf46d43, 0xa50026];
    through(&ANCHORS, t)
}

/// The i-th of ten distinguishable line colours.
pub fn series(i: usize) -> RGBColor {
    const PALETTE: [u32; 10] = [
        0x1f77b4, 0xff7f0e, 0x2ca02c, 0xd62728, 0x9467bd, 0x8c564b, 0xe377c2, 0x7f7f7f, 0xbcbd22,
        0x17becf,
    ];
    rgb(PALETTE[i % PALETTE.len()])
}

/// The colour of a point kind: fluid blue, boundary points orange, background grey/black,
/// ghosts green/red; unknown kinds take palette colours in order of appearance.
pub fn kind(name: &str, fallback: usize) -> RGBColor {
    match name {
        "fluid" => RGBColor(31, 119, 180),
        "band" => RGBColor(130, 190, 230),
        "G" | "wall" => RGBColor(255, 160, 0),
        "D" => RGBColor(90, 90, 90),
        "M" => RGBColor(0, 0, 0),
        "dummy" => RGBColor(44, 160, 44),
        "mirror" => RGBColor(214, 39, 40),
        "mirror-vertex" => RGBColor(148, 103, 189),
        _ => series(fallback + 4),
    }
}

/// What a kind is, for legends.
pub fn kind_label(name: &str) -> String {
    match name {
        "fluid" => "fluid particle".into(),
        "band" => "band: fluid particle interpolated from the background".into(),
        "G" => "G: background, on or just outside the wall".into(),
        "D" => "D: background, inside near the wall".into(),
        "M" => "M: background, overlapping the fluid".into(),
        "wall" => "wall particle".into(),
        "dummy" => "dummy particle".into(),
        "mirror" => "mirror particle".into(),
        "mirror-vertex" => "mirror particle of a corner".into(),
        other => other.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn maps_hit_their_anchors_and_clamp() {
        assert_eq!(sequential(0.0), RGBColor(68, 1, 84));
        assert_eq!(sequential(1.0), RGBColor(253, 231, 37));
        assert_eq!(sequential(2.0), sequential(1.0));
        assert_eq!(diverging(0.5), RGBColor(247, 247, 247));
        assert_eq!(diverging(f64::NAN), diverging(0.0));
    }
}
