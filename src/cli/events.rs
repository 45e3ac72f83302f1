//! `twopalm events`: the critical part orientations and the slice stack.

use std::path::Path;

use twopalm::search::SliceStack;
use twopalm::task::{Task, TaskError};

pub(crate) fn run(path: &Path) -> Result<(), TaskError> {
    let task = Task::load(path)?;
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
    super::emit(&s);
    Ok(())
}
