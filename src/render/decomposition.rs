//! The slice decomposition as an SVG in the style of the paper's Figure 20: φ₁ across and φ₂
//! up, both from 0° to 360°, cells coloured by static label, each region's letter at its sample
//! point, the critical curves and lines drawn, and the same-vertex squares left white.

use std::fmt::Write;

use crate::algebra::Angle;
use crate::arrangement::{Bound, Rectangle, Slice};
use crate::mechanics::StaticLabel;

use super::{caption_height, caption_lines, escape, write_caption};

const MARGIN: f64 = 60.0;
const SCALE: f64 = 2.0;
const SIZE: f64 = 360.0 * SCALE;

fn px(deg: f64) -> f64 {
    MARGIN + deg * SCALE
}

fn py(deg: f64) -> f64 {
    MARGIN + (360.0 - deg) * SCALE
}

/// A fill colour per static label: equilibrium digits get hues, no equilibrium a light grey.
fn colour(label: StaticLabel) -> String {
    match label {
        StaticLabel::NoEquilibrium => "#d9d9d9".to_string(),
        StaticLabel::Equilibrium(s) => {
            let hue = (u32::from(s.0) * 137) % 360;
            format!("hsl({hue},60%,72%)")
        }
    }
}

/// Homogeneous f64 value of a polynomial in `t = tan(x/2)` of formal degree `deg`, at `x`
/// degrees: `Σ aⱼ sin(x/2)ʲ cos(x/2)^(deg−j)`, finite at 180°.
fn hom(p: &crate::algebra::ZPoly, deg: usize, x_deg: f64) -> f64 {
    let (s, c) = (x_deg.to_radians() / 2.0).sin_cos();
    p.coeffs()
        .iter()
        .enumerate()
        .map(|(j, a)| {
            num_traits::ToPrimitive::to_f64(a).unwrap_or(0.0)
                * s.powi(j as i32)
                * c.powi((deg - j.min(deg)) as i32)
        })
        .sum()
}

/// φ₂ (degrees, unwrapped to start at `y0`) of curve `k` of `r` over φ₁ = `x` degrees: the
/// point of its antipodal pair `±(c₁, 2c₂)` nearest the middle of the rectangle's φ₂ range.
fn curve_y(r: &Rectangle, k: usize, x: f64, y0: f64, y1: f64) -> f64 {
    let c = &r.curves()[k];
    let dx = c.degrees.0;
    let (c1, c2) = (
        hom(&c.poly.coeff_y(1), dx, x),
        hom(&c.poly.coeff_y(2), dx, x),
    );
    let base = (2.0 * c2).atan2(c1).to_degrees();
    let mid = 0.5 * (y0 + y1);
    let unwrap = |y: f64| y0 + (y - y0).rem_euclid(360.0);
    let cands = [unwrap(base), unwrap(base + 180.0)];
    let near = |y: f64| (y - mid).abs().min((y - 360.0 - mid).abs());
    if near(cands[0]) <= near(cands[1]) {
        cands[0]
    } else {
        cands[1]
    }
}

/// An arc's ends in degrees, unwrapped so that the end is after the start.
fn arc_deg(a: &(Angle, Angle)) -> (f64, f64) {
    let (lo, mut hi) = (a.0.to_degrees_from_zero(), a.1.to_degrees_from_zero());
    if hi <= lo {
        hi += 360.0;
    }
    (lo, hi)
}

fn bound_y(r: &Rectangle, b: Bound, x: f64, y: (f64, f64)) -> f64 {
    match b {
        Bound::Lower => y.0,
        Bound::Upper => y.1,
        Bound::Curve(k) => curve_y(r, k, x, y.0, y.1).clamp(y.0, y.1),
    }
}

/// The decomposition drawn as SVG. `title` is printed above the plot.
pub fn slice_svg(slice: &Slice, title: &str) -> String {
    captioned_slice_svg(slice, title, &[])
}

/// The decomposition drawn as SVG with a caption under it, one paragraph per string.
pub fn captioned_slice_svg(slice: &Slice, title: &str, caption: &[String]) -> String {
    let mut s = String::new();
    let total = SIZE + 2.0 * MARGIN;
    let lines = caption_lines(caption, total);
    let height = total + 20.0 + caption_height(&lines);
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{total}" height="{height}" viewBox="0 0 {total} {height}" font-family="sans-serif">"#
    );
    let _ = writeln!(
        s,
        r#"<defs><clipPath id="plot"><rect x="{MARGIN}" y="{MARGIN}" width="{SIZE}" height="{SIZE}"/></clipPath></defs>"#
    );
    let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(
        s,
        r#"<text id="title" x="{MARGIN}" y="30" font-size="14">{}</text>"#,
        escape(title)
    );
    let _ = writeln!(s, r#"<g clip-path="url(#plot)">"#);
    let steps = 24;
    let mut strokes = String::new();
    for r in &slice.rectangles {
        let y = arc_deg(&r.y_arc);
        for st in &r.strips {
            let (x0, x1) = arc_deg(&st.x_range);
            let xs: Vec<f64> = (0..=steps)
                .map(|i| x0 + (x1 - x0) * i as f64 / steps as f64)
                .collect();
            for (i, &c) in st.cells.iter().enumerate() {
                let mut pts: Vec<(f64, f64)> = xs
                    .iter()
                    .map(|&x| (x, bound_y(r, st.bounds[i], x, y)))
                    .collect();
                pts.extend(
                    xs.iter()
                        .rev()
                        .map(|&x| (x, bound_y(r, st.bounds[i + 1], x, y))),
                );
                let path = pts
                    .iter()
                    .map(|(x, y)| format!("{:.2},{:.2}", px(*x), py(*y)))
                    .collect::<Vec<_>>()
                    .join(" ");
                let fill = colour(slice.cells[c].label);
                for (ox, oy) in offsets(x1, y.1) {
                    let _ = writeln!(
                        s,
                        r#"<polygon class="cell" points="{path}" fill="{fill}" stroke="{fill}" stroke-width="0.4" transform="translate({:.2},{:.2})"/>"#,
                        ox * SCALE,
                        -oy * SCALE
                    );
                }
            }
            for b in &st.bounds {
                if let Bound::Curve(_) = b {
                    let line = xs
                        .iter()
                        .map(|&x| format!("{:.2},{:.2}", px(x), py(bound_y(r, *b, x, y))))
                        .collect::<Vec<_>>()
                        .join(" ");
                    for (ox, oy) in offsets(x1, y.1) {
                        let _ = writeln!(
                            strokes,
                            r##"<polyline points="{line}" fill="none" stroke="#333" stroke-width="0.8" transform="translate({:.2},{:.2})"/>"##,
                            ox * SCALE,
                            -oy * SCALE
                        );
                    }
                }
            }
        }
    }
    s.push_str(&strokes);
    // The rectangle sides, where a palm lies flush on an edge.
    for (lo, _) in &slice.arcs {
        let d = lo.to_degrees_from_zero();
        let _ = writeln!(
            s,
            r##"<line x1="{:.2}" y1="{MARGIN}" x2="{:.2}" y2="{}" stroke="#777" stroke-width="0.6" stroke-dasharray="3,3"/>"##,
            px(d),
            px(d),
            MARGIN + SIZE
        );
        let _ = writeln!(
            s,
            r##"<line x1="{MARGIN}" y1="{:.2}" x2="{}" y2="{:.2}" stroke="#777" stroke-width="0.6" stroke-dasharray="3,3"/>"##,
            py(d),
            MARGIN + SIZE,
            py(d)
        );
    }
    for (i, reg) in slice.regions.iter().enumerate() {
        let c = &slice.cells[reg.cells[0]];
        let (x, y) = (
            c.sample.0.to_degrees_from_zero(),
            c.sample.1.to_degrees_from_zero(),
        );
        let _ = writeln!(
            s,
            r#"<circle cx="{:.2}" cy="{:.2}" r="1.6" fill="black"/><text class="label region" x="{:.2}" y="{:.2}" font-size="11">{}</text>"#,
            px(x),
            py(y),
            px(x) + 2.5,
            py(y) - 2.5,
            slice.region_letter(i).letter()
        );
    }
    let _ = writeln!(s, "</g>");
    let _ = writeln!(
        s,
        r#"<rect x="{MARGIN}" y="{MARGIN}" width="{SIZE}" height="{SIZE}" fill="none" stroke="black"/>"#
    );
    for k in 0..=8 {
        let d = 45.0 * f64::from(k);
        let _ = writeln!(
            s,
            r#"<text x="{:.2}" y="{:.2}" font-size="11" text-anchor="middle">{d}</text>"#,
            px(d),
            MARGIN + SIZE + 16.0
        );
        let _ = writeln!(
            s,
            r#"<text x="{:.2}" y="{:.2}" font-size="11" text-anchor="end">{d}</text>"#,
            MARGIN - 6.0,
            py(d) + 4.0
        );
    }
    let _ = writeln!(
        s,
        r#"<text x="{:.2}" y="{:.2}" font-size="13" text-anchor="middle">φ₁ (degrees)</text>"#,
        px(180.0),
        MARGIN + SIZE + 34.0
    );
    let _ = writeln!(
        s,
        r#"<text x="16" y="{:.2}" font-size="13" transform="rotate(-90 16 {:.2})" text-anchor="middle">φ₂ (degrees)</text>"#,
        py(180.0),
        py(180.0)
    );
    write_caption(&mut s, &lines, total + 20.0);
    let _ = writeln!(s, "</svg>");
    s
}

/// The translations (in degrees) that bring a shape whose right end is at `x1` and top at `y1`
/// (both possibly past 360°) back onto the plot, wrapping round the torus.
fn offsets(x1: f64, y1: f64) -> Vec<(f64, f64)> {
    let xs: &[f64] = if x1 > 360.0 { &[0.0, -360.0] } else { &[0.0] };
    let ys: &[f64] = if y1 > 360.0 { &[0.0, -360.0] } else { &[0.0] };
    xs.iter()
        .flat_map(|&x| ys.iter().map(move |&y| (x, y)))
        .collect()
}
