//! Why a plan file cannot be executed: the one error the executor and palm 2's drive share,
//! kept apart so that neither imports the other for it.

/// Why a plan file cannot be executed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{field}: {reason}")]
pub struct ExecutionError {
    /// The plan-file field at fault.
    pub field: String,
    /// What is wrong.
    pub reason: String,
}
