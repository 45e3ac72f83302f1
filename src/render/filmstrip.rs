//! A plan as a filmstrip, in the style of the paper's Figures 3 to 5: one panel per frame,
//! every panel at the same scale, the palms drawn to scale as thick segments (their backs
//! shaded), the part, a dot at each palm's contact vertex, and the action that leads to the
//! next frame written under each panel.
//!
//! The pieces that draw a palm and the part are shared with the animated viewer
//! ([`super::viewer`]), so both show the same picture.

use std::fmt::Write;
use std::str::FromStr;

use num_rational::BigRational;

use crate::algebra::to_f64 as f;
use crate::plan::{PartJson, PlanFile, PoseJson};
use crate::task::{Task, TaskError};

use super::{caption_height, caption_lines, escape, wrap, write_caption, FigureText};

const PANEL: f64 = 220.0;
const CAPTION: f64 = 46.0;
const PER_ROW: usize = 4;
const PAD: f64 = 10.0;

/// Palm 1's colour and palm 2's.
pub(super) const PALM_COLOURS: [&str; 2] = ["#1f5fa8", "#b23a3a"];
/// The planned part's fill and outline.
pub(super) const PART_COLOURS: (&str, &str) = ("#f4d58d", "#6b4f1d");

/// What drawing needs of a task, in f64: the part's vertices about its centre of mass and
/// each palm's half length, mm.
pub(super) struct Outline {
    vertices: Vec<(f64, f64)>,
    half: [f64; 2],
}

impl Outline {
    fn of_task(task: &Task) -> Outline {
        Outline {
            vertices: task
                .part
                .vertices()
                .iter()
                .map(|v| (f(&v[0]), f(&v[1])))
                .collect(),
            half: task.palm_length_mm.each_ref().map(|l| f(l) / 2.0),
        }
    }

    /// The outline of the task a plan file echoes, read from its exact text (errors name
    /// the field).
    pub(super) fn of_plan(plan: &PlanFile) -> Result<Outline, TaskError> {
        let t = &plan.task;
        let exact = |field: String, text: &str| {
            BigRational::from_str(text)
                .map(|x| f(&x))
                .map_err(|e| TaskError::Invalid {
                    field,
                    reason: format!("{text:?} is not an exact number ({e})"),
                })
        };
        let cx = exact("task.center_of_mass_mm[0]".into(), &t.center_of_mass_mm[0])?;
        let cy = exact("task.center_of_mass_mm[1]".into(), &t.center_of_mass_mm[1])?;
        let vertices = t
            .vertices_mm
            .iter()
            .enumerate()
            .map(|(k, v)| {
                Ok((
                    exact(format!("task.vertices_mm[{k}][0]"), &v[0])? - cx,
                    exact(format!("task.vertices_mm[{k}][1]"), &v[1])? - cy,
                ))
            })
            .collect::<Result<Vec<_>, TaskError>>()?;
        let half = |i: usize| {
            exact(format!("task.palm_length_mm[{i}]"), &t.palm_length_mm[i]).map(|l| l / 2.0)
        };
        Ok(Outline {
            vertices,
            half: [half(0)?, half(1)?],
        })
    }

    /// The part's vertices in the world at a pose.
    pub(super) fn part_world(&self, p: &PartJson) -> Vec<(f64, f64)> {
        let (s, c) = p.theta_deg.to_radians().sin_cos();
        self.vertices
            .iter()
            .map(|(vx, vy)| (p.x_mm + c * vx - s * vy, p.y_mm + s * vx + c * vy))
            .collect()
    }

    /// The part's vertices in its own frame, about the centre of mass.
    pub(super) fn vertices(&self) -> &[(f64, f64)] {
        &self.vertices
    }

    /// Palm `i`'s half length, mm.
    pub(super) fn half(&self, i: usize) -> f64 {
        self.half[i]
    }

    /// Grows the box `(lo, hi)` around the part and the palms of one sample.
    pub(super) fn grow(
        &self,
        s: &crate::plan::SampleJson,
        lo: &mut (f64, f64),
        hi: &mut (f64, f64),
    ) {
        let mut grow = |(x, y): (f64, f64)| {
            *lo = (lo.0.min(x), lo.1.min(y));
            *hi = (hi.0.max(x), hi.1.max(y));
        };
        self.part_world(&s.part).into_iter().for_each(&mut grow);
        for (i, p) in [&s.palm1, &s.palm2].into_iter().enumerate() {
            if let Some(p) = p {
                palm_ends(p, self.half[i]).into_iter().for_each(&mut grow);
            }
        }
    }
}

/// The empty box, to grow with [`Outline::grow`].
pub(super) const EMPTY_BOX: ((f64, f64), (f64, f64)) = (
    (f64::INFINITY, f64::INFINITY),
    (f64::NEG_INFINITY, f64::NEG_INFINITY),
);

/// The table a part starts on, for a palm 1 of half length `half1` mm: a grey slab 6 mm
/// deep under its top, from its edge out to the picture's `(right, bottom)` corner, drawn
/// through `px` (world mm to picture) at `scale`; nothing when it is out of the picture.
pub(super) fn table_svg(
    half1: f64,
    px: impl Fn((f64, f64)) -> (f64, f64),
    (right, bottom): (f64, f64),
    scale: f64,
) -> String {
    let (edge, top) = crate::plan::table_edge(2.0 * half1);
    let (x, y) = px((edge, top));
    if x >= right || y >= bottom {
        return String::new();
    }
    format!(
        r##"<rect class="table" x="{x:.1}" y="{y:.1}" width="{:.1}" height="{:.1}" fill="#c8c8c8" stroke="#888"/>"##,
        right - x,
        (6.0 * scale).min(bottom - y)
    ) + "\n"
}

/// A palm's surface ends, world mm.
fn palm_ends(p: &PoseJson, half: f64) -> [(f64, f64); 2] {
    let phi = p.phi_deg.to_radians();
    let (tx, ty) = (-phi.sin(), phi.cos());
    [
        (p.x_mm - tx * half, p.y_mm - ty * half),
        (p.x_mm + tx * half, p.y_mm + ty * half),
    ]
}

fn points_text(points: impl IntoIterator<Item = (f64, f64)>) -> String {
    points
        .into_iter()
        .map(|(x, y)| format!("{x:.2},{y:.2}"))
        .collect::<Vec<_>>()
        .join(" ")
}

/// The part as an SVG polygon through `points` (already in picture coordinates), with its
/// centre of mass `com` as a dot.
pub(super) fn part_svg(
    points: &[(f64, f64)],
    com: (f64, f64),
    (fill, stroke): (&str, &str),
    extra: &str,
) -> String {
    let (mx, my) = com;
    format!(
        "<polygon points=\"{}\" fill=\"{fill}\" stroke=\"{stroke}\" stroke-width=\"1.2\"{extra}/>\n\
         <circle cx=\"{mx:.2}\" cy=\"{my:.2}\" r=\"1.8\" fill=\"{stroke}\"/>\n",
        points_text(points.iter().copied())
    )
}

/// Palm `i` at pose `p` as SVG: its contact surface as a thick line and its back as a shaded
/// band, drawn through `px` (world mm to picture) at `scale` picture units per mm.
pub(super) fn palm_svg(
    p: &PoseJson,
    i: usize,
    half: f64,
    scale: f64,
    px: impl Fn((f64, f64)) -> (f64, f64),
) -> String {
    let [a, b] = palm_ends(p, half);
    let phi = p.phi_deg.to_radians();
    // The palm's back: a thin band behind the contact surface.
    let back = 2.5 / scale;
    let (nx, ny) = (phi.cos() * back, phi.sin() * back);
    let quad = points_text([a, b, (b.0 - nx, b.1 - ny), (a.0 - nx, a.1 - ny)].map(&px));
    let colour = PALM_COLOURS[i];
    let palm = i + 1;
    let ((x1, y1), (x2, y2)) = (px(a), px(b));
    format!(
        "<polygon class=\"palm palm{palm}\" points=\"{quad}\" fill=\"{colour}\" fill-opacity=\"0.35\" stroke=\"{colour}\" stroke-width=\"1\"/>\n\
         <line x1=\"{x1:.2}\" y1=\"{y1:.2}\" x2=\"{x2:.2}\" y2=\"{y2:.2}\" stroke=\"{colour}\" stroke-width=\"2.2\"/>\n"
    )
}

/// The part vertex a palm touches, if it touches: the vertex lowest against the palm's
/// normal, when it lies on the palm's line.
pub(super) fn contact_vertex(part: &[(f64, f64)], p: &PoseJson) -> Option<usize> {
    let phi = p.phi_deg.to_radians();
    let (n0, n1) = (phi.cos(), phi.sin());
    let height = |q: &(f64, f64)| (q.0 - p.x_mm) * n0 + (q.1 - p.y_mm) * n1;
    part.iter()
        .enumerate()
        .min_by(|a, b| height(a.1).total_cmp(&height(b.1)))
        .filter(|(_, q)| height(q).abs() < 1e-3)
        .map(|(k, _)| k)
}

/// The line that heads a plan's picture: the task and the number of steps.
pub(super) fn heading(plan: &PlanFile) -> String {
    let t = &plan.task;
    format!(
        "{}: edge {} to edge {}, μ₁ = {}, μ₂ = {}, palms {} and {} mm, {} steps",
        t.name,
        t.start_edge,
        t.goal_edge,
        t.friction[0],
        t.friction[1],
        t.palm_length_mm[0],
        t.palm_length_mm[1],
        plan.steps.len()
    )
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
    let outline = Outline::of_task(task);
    // One scale for every panel: the box around everything drawn in any frame.
    let (mut lo, mut hi) = EMPTY_BOX;
    for fr in &plan.frames {
        outline.grow(&fr.sample, &mut lo, &mut hi);
    }
    let span = (hi.0 - lo.0).max(hi.1 - lo.1).max(1.0);
    let scale = (PANEL - 2.0 * PAD) / span;
    let rows = plan.frames.len().div_ceil(PER_ROW);
    let width = PER_ROW as f64 * PANEL;
    let strip_height = rows as f64 * (PANEL + CAPTION) + 40.0;
    let caption_lines = caption_lines(text.caption, width);
    let height = strip_height + caption_height(&caption_lines);
    let mut svg = String::new();
    let _ = writeln!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{height:.0}" viewBox="0 0 {width:.0} {height:.0}" font-family="sans-serif">"#
    );
    let _ = writeln!(svg, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(
        svg,
        r#"<text id="title" x="8" y="22" font-size="14">{}{}</text>"#,
        if text.title.is_empty() {
            String::new()
        } else {
            format!("{} — ", escape(text.title))
        },
        escape(&heading(plan))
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
        if task.table.is_some() {
            svg.push_str(&table_svg(
                outline.half(0),
                px,
                (ox + PANEL - 4.0, oy + PANEL),
                scale,
            ));
        }
        let s = &fr.sample;
        let part = outline.part_world(&s.part);
        let drawn: Vec<(f64, f64)> = part.iter().map(|&p| px(p)).collect();
        svg.push_str(&part_svg(
            &drawn,
            px((s.part.x_mm, s.part.y_mm)),
            PART_COLOURS,
            r#" class="part""#,
        ));
        for (i, p) in [&s.palm1, &s.palm2].into_iter().enumerate() {
            let Some(p) = p else { continue };
            svg.push_str(&palm_svg(p, i, outline.half(i), scale, px));
            if let Some(q) = contact_vertex(&part, p) {
                let (x, y) = drawn[q];
                let _ = writeln!(
                    svg,
                    r#"<circle cx="{x:.2}" cy="{y:.2}" r="3" fill="{}"/>"#,
                    PALM_COLOURS[i]
                );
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
