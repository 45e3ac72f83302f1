//! `twopalm animate`: write the HTML viewer of a plan file, optionally with the part's pose in
//! a nominal execution in the physics engine beside the planned one.

use std::path::PathBuf;

use twopalm::plan::{PartJson, PlanFile};
use twopalm::render::viewer_html;
use twopalm::sim::{execute, ExecuteError, ExecuteOptions, Perturbation};

/// What `animate` was asked for.
pub(crate) struct Request {
    pub(crate) input: super::PlanInput,
    pub(crate) out: Option<PathBuf>,
    pub(crate) simulate: bool,
}

/// The part's poses in the plan's nominal execution, one per trajectory sample, and a line
/// saying how the execution ended.
pub(crate) fn simulated(plan: &PlanFile) -> Result<(Vec<PartJson>, String), ExecuteError> {
    let run = execute(plan, &Perturbation::default(), &ExecuteOptions::default())?;
    let poses = run
        .samples
        .iter()
        .map(|s| PartJson {
            x_mm: s.part.x_mm,
            y_mm: s.part.y_mm,
            theta_deg: s.part.angle_deg,
        })
        .collect();
    let outcome = match &run.failure {
        None => "the part ends on its goal edge".to_string(),
        Some(f) => format!("the part fails: {f}"),
    };
    Ok((poses, outcome))
}

/// Writes the viewer. Every failure is bad input or an unwritable output (exit 1): the plan
/// file's errors name the field, as `verify`'s do.
pub(crate) fn run(req: &Request) -> Result<(), Box<dyn std::error::Error>> {
    let plan = req.input.load()?;
    let out = req
        .out
        .clone()
        .unwrap_or_else(|| super::beside(&req.input.plan, "html"));
    let (poses, outcome) = if req.simulate {
        let (poses, outcome) = simulated(&plan)?;
        (
            poses,
            format!("; simulated in rapier2d-f64, nominal world: {outcome}"),
        )
    } else {
        (Vec::new(), String::new())
    };
    super::write_output(&out, &viewer_html(&plan, &poses)?)?;
    super::emit(&format!(
        "wrote {} ({}: {} steps, {} samples{outcome})\n",
        out.display(),
        plan.task.name,
        plan.steps.len(),
        plan.trajectory.len(),
    ));
    Ok(())
}
