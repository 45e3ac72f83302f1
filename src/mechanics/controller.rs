//! The palm controller a hold is certified for (docs/MECHANICS.md §10): palm 1 rigid under
//! position control, palm 2 rigid along its surface and in angle but pressing along its normal
//! with a commanded force, the squeeze.
//!
//! Two rigid, position-controlled palms leave the squeeze on a rigid part to whatever the
//! position errors make it, so no statics can say whether the part stays. Stating that palm 2
//! follows a force along its normal, known to lie in a range, makes the grip's contact forces
//! a function of that force, which the caused-motion certificate can then decide over the
//! whole range.

use num_rational::BigRational;
use num_traits::Signed;

/// Why a controller cannot be built.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ControllerError {
    /// The squeeze range is empty or reaches below zero: a palm can only push.
    #[error("palm 2's squeeze range must satisfy 0 ≤ low ≤ high, got [{lo}, {hi}]")]
    BadRange {
        /// The low end given, exact.
        lo: String,
        /// The high end given, exact.
        hi: String,
    },
    /// The stiffness must be positive.
    #[error("palm 2's normal stiffness must be positive, got {0}")]
    BadStiffness(String),
}

/// Palm 1 position-controlled; palm 2 holding its pose along its surface and its angle, and
/// following along its normal a commanded force that lies in `[squeeze_lo, squeeze_hi]` (part
/// weights) through a spring of the stated stiffness (part weights per mm of set-point error).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PalmController {
    squeeze_lo: BigRational,
    squeeze_hi: BigRational,
    stiffness: BigRational,
}

impl PalmController {
    /// A controller whose squeeze lies in `[lo, hi]` part weights, with palm 2's normal
    /// stiffness `stiffness` (part weights per mm).
    ///
    /// ```
    /// use num_rational::BigRational;
    /// use twopalm::mechanics::PalmController;
    /// let q = |n: i64, d: i64| BigRational::new(n.into(), d.into());
    /// assert!(PalmController::new(q(1, 2), q(2, 1), q(1, 10)).is_ok());
    /// assert!(PalmController::new(q(2, 1), q(1, 2), q(1, 10)).is_err());
    /// ```
    pub fn new(
        lo: BigRational,
        hi: BigRational,
        stiffness: BigRational,
    ) -> Result<PalmController, ControllerError> {
        if lo.is_negative() || lo > hi {
            return Err(ControllerError::BadRange {
                lo: lo.to_string(),
                hi: hi.to_string(),
            });
        }
        if !stiffness.is_positive() {
            return Err(ControllerError::BadStiffness(stiffness.to_string()));
        }
        Ok(PalmController {
            squeeze_lo: lo,
            squeeze_hi: hi,
            stiffness,
        })
    }

    /// The least squeeze palm 2 may press with, part weights.
    pub fn squeeze_lo(&self) -> &BigRational {
        &self.squeeze_lo
    }

    /// The greatest squeeze palm 2 may press with, part weights.
    pub fn squeeze_hi(&self) -> &BigRational {
        &self.squeeze_hi
    }

    /// Palm 2's stiffness along its normal: part weights per mm its surface sits from its
    /// set-point.
    pub fn stiffness(&self) -> &BigRational {
        &self.stiffness
    }
}
