//! `twopalm check`: validate a task and describe its part, or check a plan file with the
//! independent checker ([`twopalm::check`]).

use std::path::PathBuf;

use num_rational::BigRational;
use serde_json::json;

use twopalm::algebra::to_f64 as f;
use twopalm::plan::{PlanFile, PLAN_FORMAT};
use twopalm::task::{Task, TaskError};

use super::common::emit;

/// The flags of `twopalm check`.
#[derive(Debug, clap::Args)]
pub(crate) struct CheckArgs {
    /// The task file (JSON), e.g. fixtures/figure4.json, or a plan file (its `"format"` is
    /// `"twopalm-plan/1"`), which the independent checker decides step by step.
    task: PathBuf,
    /// Print the report as JSON instead of text (for a plan file: one object per step).
    #[arg(long)]
    json: bool,
}

/// Friction angle atan μ in degrees.
fn friction_angle_deg(mu: &BigRational) -> f64 {
    f(mu).atan().to_degrees()
}

impl CheckArgs {
    /// Validates the task and prints its report.
    pub(crate) fn run(&self) -> Result<(), TaskError> {
        let text = twopalm::task::read_file(&self.task)?;
        if is_plan(&text) {
            return check_plan_file(&text, self.json);
        }
        let task = Task::load(&self.task)?;
        if self.json {
            emit(&(serde_json::to_string_pretty(&report_json(&task)).unwrap_or_default() + "\n"));
        } else {
            emit(&report_text(&task));
        }
        Ok(())
    }
}

/// Whether a file's text is a plan file: a JSON object whose `format` is the plan format.
fn is_plan(text: &str) -> bool {
    serde_json::from_str::<serde_json::Value>(text)
        .ok()
        .and_then(|v| v.get("format").and_then(|f| f.as_str()).map(str::to_owned))
        .is_some_and(|f| f == PLAN_FORMAT)
}

/// Runs the independent checker on a plan file: one line per step (or, with `json`, one object
/// per step), and the first failing step as the error.
fn check_plan_file(text: &str, json: bool) -> Result<(), TaskError> {
    let file = PlanFile::from_json(text)?;
    if file.funnel.is_some() {
        return check_funnel_file(&file, json);
    }
    match twopalm::check::check_file(&file) {
        Ok(report) if json => {
            let steps: Vec<_> = report
                .steps
                .iter()
                .map(|s| json!({ "step": s.step, "kind": s.kind, "checked": s.checked }))
                .collect();
            let out = json!({ "plan": file.task.name, "steps": steps, "samples": report.samples });
            emit(&(serde_json::to_string_pretty(&out).unwrap_or_default() + "\n"));
            Ok(())
        }
        Ok(report) => {
            use std::fmt::Write;
            let mut s = String::new();
            for step in &report.steps {
                let _ = writeln!(s, "{step}");
            }
            let _ = writeln!(
                s,
                "plan {}: {} steps checked, trajectory: {} samples checked",
                file.task.name,
                report.steps.len(),
                report.samples
            );
            emit(&s);
            Ok(())
        }
        Err(e) => Err(TaskError::Invalid {
            field: format!("steps[{}]", e.step),
            reason: format!("the independent checker refuses {e}"),
        }),
    }
}

/// Checks a funnel plan the only way one can be: built again from its task and corner, the
/// tumble run again in the nominal world and the cradle confirmed exactly, and compared with
/// the file. The independent checker decides certified steps, and a tumble is not one.
fn check_funnel_file(file: &PlanFile, json: bool) -> Result<(), TaskError> {
    let funnel = twopalm::funnel::check_file(file)?;
    if json {
        let out = json!({
            "plan": file.task.name,
            "funnel": true,
            "steps": file.steps.len(),
            "cradle": funnel.cradle.is_some(),
        });
        emit(&(serde_json::to_string_pretty(&out).unwrap_or_default() + "\n"));
    } else {
        emit(&format!(
            "plan {}: a funnel plan of {} steps, built again from its task and corner and equal \
             to the file: the tumble run again in the nominal world{}. Its tumble is dynamic, \
             which no certificate decides: `twopalm verify` runs it in both engines\n",
            file.task.name,
            file.steps.len(),
            if funnel.cradle.is_some() {
                ", the cradle's statics confirmed exactly and its TURNs certified to hold \
                 the part, with both palms driven by position"
            } else {
                ""
            }
        ));
    }
    Ok(())
}

/// The role of edge `k` in the task, as the text report marks it.
fn role(task: &Task, k: usize) -> &'static str {
    if k == task.start_edge {
        "  <- start"
    } else if k == task.goal_edge {
        "  <- goal"
    } else {
        ""
    }
}

/// The report as text.
fn report_text(task: &Task) -> String {
    use std::fmt::Write;
    let part = &task.part;
    let mut s = String::new();
    let _ = writeln!(s, "task {}: valid", task.name);
    if let Some(d) = &task.description {
        let _ = writeln!(s, "  {d}");
    }
    let [c, g] = [part.input_center_of_mass(), part.centroid()];
    let _ = writeln!(
        s,
        "part: {} vertices, area {:.3} mm² (exact {})",
        part.len(),
        f(part.area()),
        part.area()
    );
    let _ = writeln!(
        s,
        "  centroid ({:.3}, {:.3}) mm (exact ({}, {}))",
        f(&g[0]),
        f(&g[1]),
        g[0],
        g[1]
    );
    if c == g {
        let _ = writeln!(s, "  centre of mass = centroid (uniform density)");
    } else {
        let _ = writeln!(
            s,
            "  centre of mass ({:.3}, {:.3}) mm (exact ({}, {}))",
            f(&c[0]),
            f(&c[1]),
            c[0],
            c[1]
        );
    }
    let _ = writeln!(
        s,
        "  inertia about the centre of mass, per unit mass: {:.3} mm² ({})",
        f(part.inertia()),
        if part.inertia_given() {
            "given"
        } else {
            "uniform density"
        }
    );
    for (i, mu) in task.friction.iter().enumerate() {
        let _ = writeln!(
            s,
            "friction at palm {}: μ = {} (exact {}), friction angle {:.3}°",
            i + 1,
            f(mu),
            mu,
            friction_angle_deg(mu)
        );
    }
    let _ = writeln!(
        s,
        "usable palm lengths: {} mm and {} mm",
        f(&task.palm_length_mm[0]),
        f(&task.palm_length_mm[1])
    );
    if let Some(t) = &task.table {
        let _ = writeln!(
            s,
            "the part starts on a table: μ = {} (exact {}), friction angle {:.3}°, {} mm from its edge; the plan starts with a PUSH onto palm 1",
            f(&t.mu),
            t.mu,
            friction_angle_deg(&t.mu),
            f(&t.x_mm)
        );
    }
    let _ = writeln!(s, "edges (resting on a horizontal palm):");
    let verts = part.input_vertices();
    for st in part.stabilities() {
        let k = st.edge;
        let (a, b) = (&verts[k], &verts[(k + 1) % verts.len()]);
        let detail = if st.stable {
            format!(
                "tipping margin {:.2}° (the centre of mass is {:.3} mm inside the nearer end, {:.3} mm up)",
                st.margin_deg, st.margin_mm, st.height_mm
            )
        } else {
            format!(
                "the centre of mass projects {:.3} mm beyond the edge",
                -st.margin_mm
            )
        };
        let _ = writeln!(
            s,
            "  edge {k}: ({}, {}) -> ({}, {}), {:.3} mm, {}: {}{}",
            f(&a[0]),
            f(&a[1]),
            f(&b[0]),
            f(&b[1]),
            st.length_mm,
            st.class(),
            detail,
            role(task, k)
        );
    }
    let m = &task.margins;
    let _ = writeln!(
        s,
        "margins: tilt {}° past the friction angle, boundary {}°, friction factor {}",
        f(&m.tilt_deg),
        f(&m.boundary_deg),
        f(&m.friction_factor)
    );
    s
}

/// The report as JSON.
fn report_json(task: &Task) -> serde_json::Value {
    let part = &task.part;
    let pt = |p: &[BigRational; 2]| json!({"x": f(&p[0]), "y": f(&p[1]), "exact": [p[0].to_string(), p[1].to_string()]});
    let edges: Vec<_> = part
        .stabilities()
        .into_iter()
        .map(|st| {
            json!({
                "edge": st.edge,
                "class": st.class(),
                "stable": st.stable,
                "foot": {"fraction": f(&st.foot), "exact": st.foot.to_string()},
                "length_mm": st.length_mm,
                "height_mm": st.height_mm,
                "margin_mm": st.margin_mm,
                "margin_deg": st.margin_deg,
            })
        })
        .collect();
    let mut report = json!({
        "name": task.name,
        "vertices": part.len(),
        "area_mm2": {"value": f(part.area()), "exact": part.area().to_string()},
        "centroid_mm": pt(part.centroid()),
        "center_of_mass_mm": pt(part.input_center_of_mass()),
        "inertia_mm2": {"value": f(part.inertia()), "exact": part.inertia().to_string(), "given": part.inertia_given()},
        "friction": task.friction.iter().map(|mu| json!({"mu": mu.to_string(), "angle_deg": friction_angle_deg(mu)})).collect::<Vec<_>>(),
        "palm_length_mm": task.palm_length_mm.iter().map(f).collect::<Vec<_>>(),
        "start_edge": task.start_edge,
        "goal_edge": task.goal_edge,
        "edges": edges,
    });
    // Only a task on a table has one, so the reports of other tasks are as they were.
    if let Some(t) = &task.table {
        report["table"] = json!({"mu": t.mu.to_string(), "angle_deg": friction_angle_deg(&t.mu), "x_mm": f(&t.x_mm)});
    }
    report
}
