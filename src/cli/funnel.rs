//! `twopalm funnel`: build a funnel plan (`sim::funnel`), with a given corner or by trying
//! corners, and write its plan file.

use std::path::{Path, PathBuf};

use twopalm::sim::funnel::{funnel_plan, search_funnel, Funnel, FunnelOptions};
use twopalm::task::Task;

/// Which corner.
pub(crate) enum How {
    /// This one.
    Corner(FunnelOptions),
    /// Try corners with these distances, each judged by this many perturbed runs.
    Search {
        /// The distances (the side, corner and turn are tried).
        base: FunnelOptions,
        /// Perturbed runs per corner.
        trials: usize,
    },
}

fn describe(o: &FunnelOptions) -> String {
    format!(
        "the {} corner of {}°, turned {}°",
        o.side.name(),
        o.corner_deg,
        o.turn_deg
    )
}

pub(crate) fn run(
    task_path: &Path,
    how: &How,
    out: Option<&Path>,
) -> Result<(), Box<dyn std::error::Error>> {
    let task = Task::load(task_path)?;
    let (funnel, judged): (Funnel, Option<(usize, usize)>) = match how {
        How::Corner(o) => {
            eprintln!(
                "building a funnel plan for {} with {}: the nominal tumble runs in the engine …",
                task.name,
                describe(o)
            );
            (funnel_plan(&task, o)?, None)
        }
        How::Search { base, trials } => {
            eprintln!(
                "trying corners for {}, each judged by {trials} perturbed runs …",
                task.name
            );
            let mut report = |o: &FunnelOptions, k: Option<usize>| match k {
                None => eprintln!("  {}: no plan that works in the nominal world", describe(o)),
                Some(k) => eprintln!("  {}: {k} of {trials} perturbed runs succeed", describe(o)),
            };
            let (f, k) = search_funnel(&task, base, *trials, &mut report)?;
            (f, Some((k, *trials)))
        }
    };
    let o: FunnelOptions = funnel
        .plan
        .funnel
        .as_ref()
        .ok_or("a funnel plan records its corner")?
        .try_into()?;
    let mut text = format!(
        "{} tumbles the part from edge {} onto edge {}",
        describe(&o),
        task.start_edge,
        funnel.tumbled_onto
    );
    if let Some((k, n)) = judged {
        text += &format!(" ({k} of {n} perturbed runs, seed 1001, end on the goal edge)");
    }
    text += "\n";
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
