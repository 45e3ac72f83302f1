//! `twopalm funnel`: build a funnel plan (`sim::funnel`) and write its plan file.

use std::path::{Path, PathBuf};

use twopalm::sim::funnel::{funnel_plan, FunnelOptions};
use twopalm::task::Task;

pub(crate) fn run(
    task_path: &Path,
    options: &FunnelOptions,
    out: Option<&Path>,
) -> Result<(), Box<dyn std::error::Error>> {
    let task = Task::load(task_path)?;
    eprintln!(
        "building a funnel plan for {}: the nominal tumble runs in the engine …",
        task.name
    );
    let funnel = funnel_plan(&task, options)?;
    let mut text = format!(
        "the corner tumbles the part from edge {} onto edge {}\n",
        task.start_edge, funnel.tumbled_onto
    );
    if let Some(c) = &funnel.cradle {
        text += &format!(
            "cradle: palm 2 flush on edge {}; palm 1 turns about vertex {} onto edge {} with \
             gravity at {}° in the part (smallest normal force {:.3} part weights, frictionless, \
             confirmed exactly); palm 2 leaves with palm 1 {}° from horizontal\n",
            c.palm2_edge, c.pivot, task.goal_edge, c.gravity_deg, c.margin, c.release_tilt_deg
        );
    }
    for (k, s) in funnel.plan.steps.iter().enumerate() {
        text += &format!("{:3}. {}\n", k + 1, s.description);
    }
    let path = out.map_or_else(
        || PathBuf::from(format!("{}.funnel.plan.json", task.name)),
        Path::to_path_buf,
    );
    let json = serde_json::to_string_pretty(&funnel.plan)? + "\n";
    super::write_output(&path, &json)?;
    let seconds = funnel.plan.trajectory.last().map_or(0.0, |s| s.t_s);
    text += &format!(
        "wrote {} ({} trajectory samples, {seconds:.1} s); `twopalm verify {}` runs it\n",
        path.display(),
        funnel.plan.trajectory.len(),
        path.display()
    );
    super::emit(&text);
    Ok(())
}
