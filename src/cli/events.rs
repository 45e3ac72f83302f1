//! `twopalm events`: the critical part orientations and the slice stack.

use std::path::PathBuf;

use twopalm::search::SliceStack;
use twopalm::task::{Task, TaskError};

use super::common::emit;

/// The flags of `twopalm events`.
#[derive(Debug, clap::Args)]
pub(crate) struct EventsArgs {
    /// The task file.
    task: PathBuf,
}

impl EventsArgs {
    /// Prints the critical orientations and the slices.
    pub(crate) fn run(&self) -> Result<(), TaskError> {
        let task = Task::load(&self.task)?;
        let stack = SliceStack::new(&task);
        let mut s = format!(
            "{}: {} critical orientations (classes covered: a vertex on the centre-of-mass vertical, an edge horizontal)\n",
            task.name,
            stack.events.len()
        );
        s.push_str(&stack.events_text());
        s.push_str(&format!("{} slices at:\n", stack.len()));
        for t in &stack.thetas {
            s.push_str(&format!("  θ = {}\n", twopalm::arrangement::angle_text(t)));
        }
        emit(&s);
        Ok(())
    }
}
