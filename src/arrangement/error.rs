//! Why a slice cannot be decomposed: the one error type every stage of the decomposition
//! returns, from the rectangle's curves up to the slice.

/// Why a slice cannot be decomposed.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum DecompositionError {
    /// The part orientation must have a rational tan-half angle.
    #[error("θ must have a rational tan-half-angle")]
    IrrationalTheta,
    /// An exact computation met a case it does not handle.
    #[error("exact algebra: {0}")]
    Algebra(&'static str),
    /// The cell structure on the two sides of an event does not match.
    #[error("inconsistent cells across an event in rectangle ({a}, {b})")]
    Inconsistent {
        /// Palm 1's vertex.
        a: usize,
        /// Palm 2's vertex.
        b: usize,
    },
}
