//! A plan as a filmstrip, in the style of the paper's Figures 3 to 5: one panel per frame,
//! every panel at the same scale, the palms drawn to scale as thick segments (their backs
//! shaded), the part, a dot at each palm's contact vertex, and the action that leads to the
//! next frame written under each panel.

use std::fmt::Write;

use crate::algebra::to_f64 as f;
use crate::search::{PlanFile, PoseJson};
use crate::task::Task;

use super::{caption_height, caption_lines, escape, wrap, write_caption, FigureText};

const PANEL: f64 = 220.0;
const CAPTION: f64 = 46.0;
const PER_ROW: usize = 4;
const PAD: f64 = 10.0;

/// A palm's surface ends, world mm.
fn palm_ends(p: &PoseJson, half: f64) -> [(f64, f64); 2] {
    let phi = p.phi_deg.to_radians();
    let (tx, ty) = (-phi.sin(), phi.cos());
    [
        (p.x_mm - tx * half, p.y_mm - ty * half),
        (p.x_mm + tx * half, p.y_mm + ty * half),
    ]
}

/// The filmstrip SVG of a plan file.
pub fn filmstrip_svg(task: &Task, plan: &PlanFile) -> String {
    captioned_filmstrip_svg(
        task,
        plan,
        FigureText {
            title: "",
            caption: &[],
        },
    )
}

/// The filmstrip SVG of a plan file as a figure: its title before the plan's summary line,
/// its caption under the panels.
pub fn captioned_filmstrip_svg(task: &Task, plan: &PlanFile, text: FigureText) -> String {
    let caption = text.caption;
    let vertices: Vec<(f64, f64)> = task
        .part
        .vertices()
        .iter()
        .map(|v| (f(&v[0]), f(&v[1])))
        .collect();
    let half = task.palm_length_mm.each_ref().map(|l| f(l) / 2.0);
    let world = |theta_deg: f64, x: f64, y: f64| -> Vec<(f64, f64)> {
        let (s, c) = theta_deg.to_radians().sin_cos();
        vertices
            .iter()
            .map(|(vx, vy)| (x + c * vx - s * vy, y + s * vx + c * vy))
            .collect()
    };
    // One scale for every panel: the box around everything drawn in any frame.
    let (mut lo, mut hi) = (
        (f64::INFINITY, f64::INFINITY),
        (f64::NEG_INFINITY, f64::NEG_INFINITY),
    );
    let mut grow = |(x, y): (f64, f64)| {
        lo = (lo.0.min(x), lo.1.min(y));
        hi = (hi.0.max(x), hi.1.max(y));
    };
    for fr in &plan.frames {
        let s = &fr.sample;
        world(s.part.theta_deg, s.part.x_mm, s.part.y_mm)
            .into_iter()
            .for_each(&mut grow);
        for (i, p) in [&s.palm1, &s.palm2].into_iter().enumerate() {
            if let Some(p) = p {
                palm_ends(p, half[i]).into_iter().for_each(&mut grow);
            }
        }
    }
    let span = (hi.0 - lo.0).max(hi.1 - lo.1).max(1.0);
    let scale = (PANEL - 2.0 * PAD) / span;
    let rows = plan.frames.len().div_ceil(PER_ROW);
    let width = PER_ROW as f64 * PANEL;
    let strip_height = rows as f64 * (PANEL + CAPTION) + 40.0;
    let caption_lines = caption_lines(caption, width);
    let height = strip_height + caption_height(&caption_lines);
    let mut svg = String::new();
    let _ = writeln!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{height:.0}" viewBox="0 0 {width:.0} {height:.0}" font-family="sans-serif">"#
    );
    let _ = writeln!(svg, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let t = &plan.task;
    let _ = writeln!(
        svg,
        r#"<text id="title" x="8" y="22" font-size="14">{}{}: edge {} to edge {}, μ₁ = {}, μ₂ = {}, palms {} and {} mm, {} steps</text>"#,
        if text.title.is_empty() {
            String::new()
        } else {
            format!("{} — ", escape(text.title))
        },
        escape(&t.name),
        t.start_edge,
        t.goal_edge,
        t.friction[0],
        t.friction[1],
        t.palm_length_mm[0],
        t.palm_length_mm[1],
        plan.steps.len()
    );
    for (k, fr) in plan.frames.iter().enumerate() {
        let (ox, oy) = (
            (k % PER_ROW) as f64 * PANEL,
            40.0 + (k / PER_ROW) as f64 * (PANEL + CAPTION),
        );
        // World to panel: x right, y up, centred in the common box.
        let cx = 0.5 * (lo.0 + hi.0);
        let cy = 0.5 * (lo.1 + hi.1);
        let px = |(x, y): (f64, f64)| {
            (
                ox + PANEL / 2.0 + (x - cx) * scale,
                oy + PANEL / 2.0 - (y - cy) * scale,
            )
        };
        let _ = writeln!(
            svg,
            r##"<rect x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}" fill="none" stroke="#bbb"/>"##,
            ox + 2.0,
            oy,
            PANEL - 4.0,
            PANEL
        );
        let s = &fr.sample;
        let part = world(s.part.theta_deg, s.part.x_mm, s.part.y_mm);
        let points: Vec<String> = part
            .iter()
            .map(|&p| {
                let (x, y) = px(p);
                format!("{x:.2},{y:.2}")
            })
            .collect();
        let _ = writeln!(
            svg,
            r##"<polygon class="part" points="{}" fill="#f4d58d" stroke="#6b4f1d" stroke-width="1.2"/>"##,
            points.join(" ")
        );
        let (mx, my) = px((s.part.x_mm, s.part.y_mm));
        let _ = writeln!(
            svg,
            r##"<circle cx="{mx:.2}" cy="{my:.2}" r="1.8" fill="#6b4f1d"/>"##
        );
        for (i, p) in [&s.palm1, &s.palm2].into_iter().enumerate() {
            let Some(p) = p else { continue };
            let [a, b] = palm_ends(p, half[i]);
            let phi = p.phi_deg.to_radians();
            // The palm's back: a thin band behind the contact surface.
            let back = 2.5 / scale;
            let (nx, ny) = (phi.cos() * back, phi.sin() * back);
            let quad = [a, b, (b.0 - nx, b.1 - ny), (a.0 - nx, a.1 - ny)]
                .map(|q| {
                    let (x, y) = px(q);
                    format!("{x:.2},{y:.2}")
                })
                .join(" ");
            let colour = if i == 0 { "#1f5fa8" } else { "#b23a3a" };
            let _ = writeln!(
                svg,
                r#"<polygon class="palm palm{}" points="{quad}" fill="{colour}" fill-opacity="0.35" stroke="{colour}" stroke-width="1"/>"#,
                i + 1
            );
            let ((x1, y1), (x2, y2)) = (px(a), px(b));
            let _ = writeln!(
                svg,
                r#"<line x1="{x1:.2}" y1="{y1:.2}" x2="{x2:.2}" y2="{y2:.2}" stroke="{colour}" stroke-width="2.2"/>"#
            );
            // The contact dot: the part vertex lowest against the palm's normal, if touching.
            let (n0, n1) = (phi.cos(), phi.sin());
            let height = |q: &(f64, f64)| (q.0 - p.x_mm) * n0 + (q.1 - p.y_mm) * n1;
            if let Some(q) = part.iter().min_by(|a, b| height(a).total_cmp(&height(b))) {
                if height(q).abs() < 1e-3 {
                    let (x, y) = px(*q);
                    let _ = writeln!(
                        svg,
                        r#"<circle cx="{x:.2}" cy="{y:.2}" r="3" fill="{colour}"/>"#
                    );
                }
            }
        }
        let _ = writeln!(
            svg,
            r#"<text class="label frame" x="{:.1}" y="{:.1}" font-size="12" font-weight="bold">{k}</text>"#,
            ox + 8.0,
            oy + 16.0
        );
        if let Some(step) = plan.steps.get(k) {
            let text = format!("→ {}", step.description);
            let _ = writeln!(svg, r#"<g class="step" data-step="{k}">"#);
            for (line_no, line) in wrap(&text, 40).iter().take(3).enumerate() {
                let _ = writeln!(
                    svg,
                    r#"<text class="label" x="{:.1}" y="{:.1}" font-size="9.5">{}</text>"#,
                    ox + 6.0,
                    oy + PANEL + 12.0 + 11.0 * line_no as f64,
                    escape(line)
                );
            }
            let _ = writeln!(svg, "</g>");
        }
    }
    write_caption(&mut svg, &caption_lines, strip_height);
    svg.push_str("</svg>\n");
    svg
}
