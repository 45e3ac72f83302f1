//! The check of a funnel plan file: the plan is built again from its task and the corner it
//! records, and must match the file ([`check_file`]).

use crate::plan::{PlanFile, PoseJson};
use crate::task::TaskError;

use super::build::funnel_plan;
use super::{Funnel, FunnelOptions};

/// Checks a funnel plan file before it is executed, as [`PlanFile::check`] checks a planned
/// one: it rebuilds the plan from the task the file echoes and the corner it records (the
/// nominal tumble run again, the cradle confirmed exactly again) and requires the file's
/// steps and trajectory to be those (poses within 10⁻⁶ mm and degrees). Errors name the
/// field at fault.
pub fn check_file(file: &PlanFile) -> Result<Funnel, TaskError> {
    let invalid = |field: String, reason: String| TaskError::Invalid { field, reason };
    let o: FunnelOptions = file
        .funnel
        .as_ref()
        .ok_or_else(|| invalid("funnel".into(), "is missing: not a funnel plan".into()))?
        .try_into()?;
    let task = file.task()?;
    let again = funnel_plan(&task, &o)
        .map_err(|e| invalid("funnel".into(), format!("gives no funnel plan: {e}")))?;
    let (a, b) = (&file.steps, &again.plan.steps);
    if a.len() != b.len() {
        return Err(invalid(
            "steps".into(),
            format!("has {} steps; the funnel has {}", a.len(), b.len()),
        ));
    }
    for (k, (x, y)) in a.iter().zip(b).enumerate() {
        if x.kind != y.kind || x.trajectory_end != y.trajectory_end {
            return Err(invalid(
                format!("steps[{k}]"),
                "is not the funnel's step".into(),
            ));
        }
    }
    let (a, b) = (&file.trajectory, &again.plan.trajectory);
    if a.len() != b.len() {
        return Err(invalid(
            "trajectory".into(),
            format!("has {} samples; the funnel has {}", a.len(), b.len()),
        ));
    }
    let close = |x: f64, y: f64| (x - y).abs() <= 1e-6;
    let pose = |p: &Option<PoseJson>, q: &Option<PoseJson>| match (p, q) {
        (Some(p), Some(q)) => {
            close(p.x_mm, q.x_mm) && close(p.y_mm, q.y_mm) && close(p.phi_deg, q.phi_deg)
        }
        (None, None) => true,
        _ => false,
    };
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        let part = close(x.part.x_mm, y.part.x_mm)
            && close(x.part.y_mm, y.part.y_mm)
            && close(x.part.theta_deg, y.part.theta_deg);
        if !(close(x.t_s, y.t_s) && pose(&x.palm1, &y.palm1) && pose(&x.palm2, &y.palm2) && part) {
            return Err(invalid(
                format!("trajectory[{i}]"),
                "is not the funnel's sample".into(),
            ));
        }
    }
    Ok(again)
}
