//! How an executor is asked about candidate steps while a planner searches: a [`StepJudge`]
//! (the physics engine, a device's reach) accepts or refuses each step with the steps that
//! led to it, so the planner builds only on steps it can execute.

use super::step::Step;
use super::world::Sample;

/// An outside judge of candidate steps. The planner certifies the statics and geometry of
/// every step itself; a judge adds what only simulation can say: whether the part, starting
/// at rest where the plan has it, really follows the planned trajectory. The physics engine
/// implements it (`sim::SimJudge`); the planner asks it lazily, once per configuration it
/// is about to expand and once per release it is about to accept.
pub trait StepJudge {
    /// Whether `steps` keep the part on its planned trajectory. `samples` are their samples
    /// in order (the first is the start, at rest), and `ends[k]` is the index of step `k`'s
    /// last sample.
    fn accepts(&self, steps: &[Step], samples: &[Sample], ends: &[usize]) -> bool;

    /// Whether it judges these steps at all. For the steps it would accept unseen, it says
    /// no, and the planner skips building their samples.
    fn wants(&self, steps: &[Step]) -> bool {
        let _ = steps;
        true
    }

    /// [`accepts`](StepJudge::accepts), told where the steps sit in the search, which is how
    /// the planner asks. A judge whose verdict depends on the steps before them (a device
    /// that must keep one placement for the whole plan) remembers what it found for the node
    /// `at.to` and builds on what it found for `at.from`: the planner judges a node's steps
    /// only after it accepted those of the node they lead from. By default, `accepts`.
    fn accepts_at(&self, at: Lineage, steps: &[Step], samples: &[Sample], ends: &[usize]) -> bool {
        let _ = at;
        self.accepts(steps, samples, ends)
    }
}

/// Where candidate steps sit in a search, for a [`StepJudge`]: the planner's numbers for the
/// node they lead from and the node they lead to, unique within one search.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Lineage {
    /// The node the steps start from; `None` for a TILT, which starts the plan.
    pub from: Option<usize>,
    /// The node they lead to; `None` for the closing steps, which lead nowhere further.
    pub to: Option<usize>,
}

/// The judge that accepts every step: planning by statics and geometry alone.
#[derive(Clone, Copy, Debug, Default)]
pub struct AcceptAll;

impl StepJudge for AcceptAll {
    fn accepts(&self, _: &[Step], _: &[Sample], _: &[usize]) -> bool {
        true
    }

    fn wants(&self, _: &[Step]) -> bool {
        false
    }
}
