//! What the independent checker says: per step, what it decided and how, or the first step it
//! refuses, by index and kind.

use std::fmt;

/// One step's check: what was decided, in words.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct StepCheck {
    /// The step's index in the plan (0-based).
    pub step: usize,
    /// Its kind as the file writes it (`REGRIP`).
    pub kind: String,
    /// What was checked and found.
    pub checked: String,
}

impl fmt::Display for StepCheck {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "step {} ({}): ok: {}",
            self.step, self.kind, self.checked
        )
    }
}

/// A plan file the checker accepts: every step's check, and how many trajectory samples the
/// geometry was checked at.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CheckReport {
    /// The steps, in order.
    pub steps: Vec<StepCheck>,
    /// Trajectory samples checked.
    pub samples: usize,
}

/// Why the checker refuses a plan file: the step (0-based; the number of steps for the plan's
/// end), its kind and the reason.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("step {step} ({kind}): {reason}")]
pub struct CheckError {
    /// The failing step (0-based).
    pub step: usize,
    /// Its kind (`END` for the plan's end, `FILE` for the file as a whole).
    pub kind: String,
    /// Why.
    pub reason: String,
}
