//! A search node: a configuration, where everything is, and the steps that reached it.

use crate::plan::{Config, State, Step};

/// A search node: a configuration, where everything is, and how it was reached.
pub(super) struct Node {
    /// Its key in the search's `seen` set.
    pub(super) key: String,
    /// The cost of the steps from the start: one per primitive, [`PlanOptions::slide_cost`]
    /// per SLIDE.
    pub(super) cost: f64,
    pub(super) config: Config,
    pub(super) state: State,
    pub(super) parent: Option<usize>,
    pub(super) steps: Vec<Step>,
}
