//! The machine parts the icons are drawn from, as SVG elements on the
//! 256 × 256 canvas of [`super::SIZE`].

use std::f64::consts::PI;
use std::fmt::Write;

pub const DARK: &str = "#2c3e50";
pub const STEEL: &str = "#9aa9b5";
pub const OIL: &str = "#f0b429";
pub const AIR: &str = "#b3dcf5";
pub const GENERATOR: &str = "#2f7fc1";
pub const MASS: &str = "#c9d6df";

/// A rectangle with an outline.
pub fn rect(x: f64, y: f64, w: f64, h: f64, fill: &str) -> String {
    format!(r#"<rect x="{x}" y="{y}" width="{w}" height="{h}" fill="{fill}" stroke="{DARK}" stroke-width="4"/>"#)
}

/// A circle with an outline.
pub fn circle(cx: f64, cy: f64, r: f64, fill: &str) -> String {
    format!(r#"<circle cx="{cx}" cy="{cy}" r="{r}" fill="{fill}" stroke="{DARK}" stroke-width="4"/>"#)
}

/// A line (a pipe, a shaft, a cable) of `width`.
pub fn line(points: &[(f64, f64)], width: f64) -> String {
    let d: Vec<String> = points.iter().map(|(x, y)| format!("{x},{y}")).collect();
    format!(r#"<polyline points="{}" fill="none" stroke="{DARK}" stroke-width="{width}" stroke-linejoin="round"/>"#, d.join(" "))
}

/// The generator: the circle of a rotating machine with the alternating
/// wave of its output.
pub fn generator(cx: f64, cy: f64, r: f64) -> String {
    let a = 0.55 * r;
    circle(cx, cy, r, GENERATOR)
        + &format!(
            r#"<path d="M{},{cy} Q{},{} {cx},{cy} T{},{cy}" fill="none" stroke="white" stroke-width="5" stroke-linecap="round"/>"#,
            cx - a,
            cx - a / 2.0,
            cy - a,
            cx + a
        )
}

/// A motor of ISO 1219: its circle with the triangle of the flow pointing
/// in, filled for a hydraulic motor, open for an air motor.
pub fn motor(cx: f64, cy: f64, r: f64, filled: bool) -> String {
    let (t, fill) = (0.45 * r, if filled { DARK } else { "white" });
    circle(cx, cy, r, "white")
        + &format!(
            r#"<polygon points="{cx},{} {},{} {},{}" fill="{fill}" stroke="{DARK}" stroke-width="3" stroke-linejoin="round"/>"#,
            cy - r + 2.0 + t,
            cx - t * 0.8,
            cy - r + 2.0,
            cx + t * 0.8,
            cy - r + 2.0
        )
}

/// A check valve of ISO 1219 on a pipe in direction `angle` [degrees]: the
/// ball and the seat it closes against.
pub fn check_valve(cx: f64, cy: f64, angle: f64) -> String {
    format!(
        r#"<g transform="rotate({angle} {cx} {cy})"><circle cx="{}" cy="{cy}" r="9" fill="white" stroke="{DARK}" stroke-width="3"/><polyline points="{},{} {},{cy} {},{}" fill="none" stroke="{DARK}" stroke-width="4" stroke-linejoin="round"/></g>"#,
        cx - 4.0,
        cx + 14.0,
        cy - 15.0,
        cx + 5.0,
        cx + 14.0,
        cy + 15.0
    )
}

/// A spur gear of `teeth` teeth between radii `root` and `tip`, with its hub.
pub fn gear(cx: f64, cy: f64, root: f64, tip: f64, teeth: usize) -> String {
    let mut points = String::new();
    for k in 0..4 * teeth {
        // Each tooth: root, flank up, tip, flank down, over a quarter pitch each.
        let phi = 2.0 * PI * k as f64 / (4 * teeth) as f64;
        let r = if k % 4 == 1 || k % 4 == 2 { tip } else { root };
        let _ = write!(points, "{:.1},{:.1} ", cx + r * libm::cos(phi), cy + r * libm::sin(phi));
    }
    format!(r#"<polygon points="{}" fill="{STEEL}" stroke="{DARK}" stroke-width="3" stroke-linejoin="round"/>"#, points.trim_end())
        + &circle(cx, cy, 0.3 * root, "white")
}

/// A helical spring from (x, y0) to (x, y1) drawn as a zigzag of `turns`.
pub fn spring(x: f64, y0: f64, y1: f64, width: f64, turns: usize) -> String {
    let pitch = (y1 - y0) / (2 * turns + 2) as f64;
    let mut points = vec![(x, y0), (x, y0 + pitch)];
    for k in 0..2 * turns {
        let side = if k % 2 == 0 { -width / 2.0 } else { width / 2.0 };
        points.push((x + side, y0 + pitch * (k as f64 + 1.5)));
    }
    points.extend([(x, y1 - pitch), (x, y1)]);
    line(&points, 4.0)
}

/// A damper (dashpot) from (x, y0) to (x, y1): its cylinder and its rod.
pub fn dashpot(x: f64, y0: f64, y1: f64, width: f64) -> String {
    let h = y1 - y0;
    line(&[(x, y0), (x, y0 + 0.55 * h)], 4.0)
        + &line(&[(x - width / 2.0 + 6.0, y0 + 0.55 * h), (x + width / 2.0 - 6.0, y0 + 0.55 * h)], 6.0)
        + &format!(
            r#"<polyline points="{},{} {},{} {},{} {},{}" fill="none" stroke="{DARK}" stroke-width="4"/>"#,
            x - width / 2.0,
            y0 + 0.3 * h,
            x - width / 2.0,
            y0 + 0.8 * h,
            x + width / 2.0,
            y0 + 0.8 * h,
            x + width / 2.0,
            y0 + 0.3 * h
        )
        + &line(&[(x, y0 + 0.8 * h), (x, y1)], 4.0)
}

/// A mounting eye.
pub fn eye(cx: f64, cy: f64) -> String {
    circle(cx, cy, 9.0, "white")
}

/// A cylinder with its piston at `piston` and the rod out of its top:
/// (x, y) its top left corner, `fill` the fluid.
pub fn cylinder(x: f64, y: f64, w: f64, h: f64, piston: f64, fill: &str) -> String {
    let rod = 0.28 * w;
    rect(x, y, w, h, fill)
        + &rect(x + 2.0, piston, w - 4.0, 12.0, DARK)
        + &rect(x + (w - rod) / 2.0, y - 0.3 * h, rod, piston - y + 0.3 * h, STEEL)
}
