//! A plan as an animated viewer: one self-contained HTML file (inline SVG and inline script,
//! no external scripts, styles or fonts) that plays a plan file's trajectory, with play and
//! pause, a time slider, the label of the step under way, and optionally the simulated part
//! beside the planned one.
//!
//! The palms and the part are drawn once, by the filmstrip's own drawing code, in their own
//! frames; each trajectory sample becomes a rigid placement (a translation and a rotation, in
//! picture units) that the script applies. So the script does no geometry, and the viewer
//! and the filmstrip show the same picture.

use std::fmt::Write;

use serde::Serialize;

use super::escape;
use super::filmstrip::{
    contact_vertex, heading, palm_svg, part_svg, table_svg, Outline, EMPTY_BOX, PALM_COLOURS,
    PART_COLOURS,
};
use crate::plan::{PartJson, PlanFile, PoseJson};
use crate::task::TaskError;

const WIDTH: f64 = 760.0;
const HEIGHT: f64 = 520.0;
const PAD: f64 = 24.0;
/// The simulated part's outline.
const SIM_COLOUR: &str = "#2a8c3a";
/// The page, with `@MARKER@`s where the plan goes.
const TEMPLATE: &str = include_str!("viewer.html");

/// A rigid placement in picture units: translate by `(x, y)`, then rotate by `a` degrees
/// (clockwise on the screen, as SVG turns).
type Placement = [f64; 3];

/// What the script reads, one entry per trajectory sample.
#[derive(Serialize)]
struct Data<'a> {
    /// Sample times, s.
    t: Vec<f64>,
    /// The planned part's placement.
    part: Vec<Placement>,
    /// Each palm's placement, `null` while it is away.
    palms: [Vec<Option<Placement>>; 2],
    /// The part vertex each palm touches, `-1` for none.
    contact: Vec<[i64; 2]>,
    /// The simulated part's placement, when there is a simulation.
    sim: Option<Vec<Placement>>,
    /// The steps: kind, description, the index of their last sample.
    steps: Vec<StepData<'a>>,
}

#[derive(Serialize)]
struct StepData<'a> {
    kind: &'a str,
    description: &'a str,
    end: usize,
}

/// A number rounded to 2 decimals for the picture (0.01 picture units is far below a pixel).
fn r2(x: f64) -> f64 {
    let r = (x * 100.0).round() / 100.0;
    if r == 0.0 {
        0.0
    } else {
        r
    }
}

/// The HTML viewer of a plan file. `simulated`, when not empty, is the part's pose in an
/// execution of the plan, one per trajectory sample, drawn as an outline beside the planned
/// part. Errors name the plan file's field at fault.
pub fn viewer_html(plan: &PlanFile, simulated: &[PartJson]) -> Result<String, TaskError> {
    let outline = Outline::of_plan(plan)?;
    let n = plan.trajectory.len();
    for (field, empty) in [("trajectory", n == 0), ("steps", plan.steps.is_empty())] {
        if empty {
            return Err(TaskError::Invalid {
                field: field.into(),
                reason: "is empty: there is nothing to play".into(),
            });
        }
    }
    if !simulated.is_empty() && simulated.len() != n {
        return Err(TaskError::Invalid {
            field: "simulated".into(),
            reason: format!(
                "has {} poses but the trajectory {n} samples",
                simulated.len()
            ),
        });
    }
    // One scale for the whole play: the box around everything planned in any sample.
    let (mut lo, mut hi) = EMPTY_BOX;
    for s in &plan.trajectory {
        outline.grow(s, &mut lo, &mut hi);
    }
    let scale = ((WIDTH - 2.0 * PAD) / (hi.0 - lo.0).max(1.0))
        .min((HEIGHT - 2.0 * PAD) / (hi.1 - lo.1).max(1.0));
    let (cx, cy) = (0.5 * (lo.0 + hi.0), 0.5 * (lo.1 + hi.1));
    // World mm to picture: x right, y up, centred.
    let place = |x: f64, y: f64, angle_deg: f64| -> Placement {
        [
            r2(WIDTH / 2.0 + (x - cx) * scale),
            r2(HEIGHT / 2.0 - (y - cy) * scale),
            r2(-angle_deg),
        ]
    };
    let part_place = |p: &PartJson| place(p.x_mm, p.y_mm, p.theta_deg);
    let palm_place = |p: &PoseJson| place(p.x_mm, p.y_mm, p.phi_deg);
    // In its own frame a shape is drawn at scale, y up, with its reference point at the
    // origin: the part about its centre of mass, a palm at φ = 0 about its centre.
    let local = |(x, y): (f64, f64)| (x * scale, -y * scale);
    let data = Data {
        t: plan.trajectory.iter().map(|s| s.t_s).collect(),
        part: plan
            .trajectory
            .iter()
            .map(|s| part_place(&s.part))
            .collect(),
        palms: [0, 1].map(|i| {
            plan.trajectory
                .iter()
                .map(|s| [&s.palm1, &s.palm2][i].as_ref().map(palm_place))
                .collect()
        }),
        contact: plan
            .trajectory
            .iter()
            .map(|s| {
                let part = outline.part_world(&s.part);
                [&s.palm1, &s.palm2].map(|p| {
                    p.as_ref()
                        .and_then(|p| contact_vertex(&part, p))
                        .map_or(-1, |k| k as i64)
                })
            })
            .collect(),
        sim: (!simulated.is_empty()).then(|| simulated.iter().map(part_place).collect()),
        steps: plan
            .steps
            .iter()
            .map(|s| StepData {
                kind: &s.kind,
                description: &s.description,
                end: s.trajectory_end,
            })
            .collect(),
    };
    let transform = |p: &Placement| format!("translate({} {}) rotate({})", p[0], p[1], p[2]);
    let at_origin = PoseJson {
        x_mm: 0.0,
        y_mm: 0.0,
        phi_deg: 0.0,
    };
    let first = &plan.trajectory[0];
    let vertices: Vec<(f64, f64)> = outline.vertices().iter().map(|&v| local(v)).collect();

    let mut svg = String::new();
    let _ = writeln!(
        svg,
        r#"<svg id="stage" xmlns="http://www.w3.org/2000/svg" width="{WIDTH:.0}" height="{HEIGHT:.0}" viewBox="0 0 {WIDTH:.0} {HEIGHT:.0}">"#
    );
    let _ = writeln!(
        svg,
        r##"<rect width="100%" height="100%" fill="white" stroke="#bbb"/>"##
    );
    if plan.task.table.is_some() {
        let px = |(x, y): (f64, f64)| {
            let [x, y, _] = place(x, y, 0.0);
            (x, y)
        };
        svg.push_str(&table_svg(outline.half(0), px, (WIDTH, HEIGHT), scale));
    }
    for (i, pose) in [&first.palm1, &first.palm2].into_iter().enumerate() {
        let shown = pose.as_ref().map(palm_place);
        let _ = writeln!(
            svg,
            r#"<g id="palm{}" transform="{}"{}>"#,
            i + 1,
            transform(&shown.unwrap_or([0.0; 3])),
            if shown.is_some() {
                ""
            } else {
                r#" visibility="hidden""#
            }
        );
        svg.push_str(&palm_svg(&at_origin, i, outline.half(i), scale, local));
        svg.push_str("</g>\n");
    }
    if let Some(sim) = &data.sim {
        let _ = writeln!(svg, r#"<g id="sim" transform="{}">"#, transform(&sim[0]));
        svg.push_str(&part_svg(
            &vertices,
            (0.0, 0.0),
            ("none", SIM_COLOUR),
            r#" stroke-dasharray="5 3""#,
        ));
        svg.push_str("</g>\n");
    }
    let _ = writeln!(
        svg,
        r#"<g id="part" transform="{}">"#,
        transform(&data.part[0])
    );
    svg.push_str(&part_svg(&vertices, (0.0, 0.0), PART_COLOURS, ""));
    // A contact dot per palm and vertex; the script shows the one each palm touches.
    for (i, colour) in PALM_COLOURS.iter().enumerate() {
        for (k, (x, y)) in vertices.iter().enumerate() {
            let shown = data.contact[0][i] == k as i64;
            let _ = writeln!(
                svg,
                r#"<circle class="contact{}" cx="{x:.2}" cy="{y:.2}" r="3" fill="{colour}"{}/>"#,
                i + 1,
                if shown { "" } else { r#" visibility="hidden""# }
            );
        }
    }
    svg.push_str("</g>\n</svg>\n");

    let mut steps = String::new();
    for (k, s) in plan.steps.iter().enumerate() {
        let _ = writeln!(
            steps,
            r#"<li data-step="{k}" data-kind="{}">{}</li>"#,
            escape(&s.kind),
            escape(&s.description)
        );
    }
    let legend = if data.sim.is_some() {
        format!(
            r#"<p class="legend"><span style="color:{}">■</span> planned part · <span style="color:{SIM_COLOUR}">⬚</span> simulated part (rapier2d-f64, nominal world) · <span style="color:{}">■</span> palm 1 · <span style="color:{}">■</span> palm 2</p>"#,
            PART_COLOURS.0, PALM_COLOURS[0], PALM_COLOURS[1]
        )
    } else {
        format!(
            r#"<p class="legend"><span style="color:{}">■</span> planned part · <span style="color:{}">■</span> palm 1 · <span style="color:{}">■</span> palm 2</p>"#,
            PART_COLOURS.0, PALM_COLOURS[0], PALM_COLOURS[1]
        )
    };
    let duration = data.t[n - 1];
    // `</` would end the script element early; `<\/` is the same JSON.
    let json = serde_json::to_string(&data)
        .expect("viewer data always serialises")
        .replace("</", "<\\/");
    let title = escape(&heading(plan));
    let max_ms = (duration * 1000.0).round() as u64;
    let name = escape(&plan.task.name);
    let max_ms = max_ms.to_string();
    Ok(fill(TEMPLATE, |marker| match marker {
        "NAME" => Some(&name),
        "TITLE" => Some(&title),
        "SVG" => Some(&svg),
        "MAX_MS" => Some(&max_ms),
        "LEGEND" => Some(&legend),
        "STEPS" => Some(&steps),
        "DATA" => Some(&json),
        _ => None,
    }))
}

/// The template with each `@MARKER@` replaced by its value, in one pass, so no inserted text
/// is read as a marker. An `@` that starts no known marker stays.
fn fill<'a>(template: &str, value: impl Fn(&str) -> Option<&'a String>) -> String {
    let mut out = String::with_capacity(template.len());
    let mut rest = template;
    while let Some(at) = rest.find('@') {
        out.push_str(&rest[..at]);
        let after = &rest[at + 1..];
        match after
            .find('@')
            .and_then(|len| Some((len, value(&after[..len])?)))
        {
            Some((len, v)) => {
                out.push_str(v);
                rest = &after[len + 1..];
            }
            None => {
                out.push('@');
                rest = after;
            }
        }
    }
    out.push_str(rest);
    out
}

#[cfg(test)]
mod tests {
    use super::fill;

    #[test]
    fn fill_replaces_known_markers_once_and_keeps_other_at_signs() {
        let data = "@B@ inside".to_string();
        let b = "b".to_string();
        let value = |m: &str| match m {
            "A" => Some(&data),
            "B" => Some(&b),
            _ => None,
        };
        assert_eq!(
            fill("x@A@y @B@ a@b.c @ end", value),
            "x@B@ insidey b a@b.c @ end"
        );
    }

    #[test]
    fn the_page_has_each_marker_the_writer_fills() {
        for marker in ["NAME", "TITLE", "SVG", "MAX_MS", "LEGEND", "STEPS", "DATA"] {
            assert_eq!(
                super::TEMPLATE.matches(&format!("@{marker}@")).count(),
                1,
                "{marker}"
            );
        }
    }
}
