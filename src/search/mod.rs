//! Across part orientations: certified motions, and (to come) critical θ events, the slice
//! stack, the region graph and the plan search (DESIGN section 6).
//!
//! Built so far: [`Motion`]s (REGRIP and ROTATE) with exact [`Certificate`]s, the independent
//! checker [`check`], and [`limit`], how far a motion can go.

mod motion;

pub use motion::{
    certify, check, limit, Certificate, Config, Motion, MotionKind, Piece, Rejection,
};
