//! Exact algebra: the arithmetic every label, region boundary and certificate is decided in.
//!
//! - [`ZPoly`]: univariate integer polynomials (gcd, square-free part, exact evaluation).
//! - [`isolate_real_roots`]: Descartes/VCA bisection with dyadic interval ends, filtered by f64
//!   interval arithmetic.
//! - [`Algebraic`]: real algebraic numbers with exact sign, comparison and equality.
//! - [`BiPoly`]: bivariate integer polynomials, with evaluation and resultants.
//! - [`Kernel`]: predicates written once over a [`Scalar`] and decided by the filtered
//!   [`ExactKernel`] or the plain [`F64Kernel`], or by either chosen at run time
//!   ([`KernelChoice`]); [`filter_stats`] counts how often the f64 filter alone decided.
//! - [`Angle`]: exact angles as tan-half-angles, including 180° (`t = ∞`).
//!
//! f64 appears here only inside certified interval enclosures, and in conversions for drawing.

mod algebraic;
mod angle;
mod bivariate;
mod bounded;
mod integer;
mod interval;
mod kernel;
pub mod linalg;
pub mod lp;
mod modular;
mod outcome;
mod poly;
mod rational;
mod roots;
mod sign;
mod sqrt_sign;

pub use algebraic::Algebraic;
pub use angle::{shortest_dyadic_between, Angle, ApproxAngle, Rotation, DEFAULT_MAX_DENOMINATOR};
pub use bivariate::BiPoly;
pub use bounded::Bounded;
pub use interval::Interval;
pub use kernel::{ExactKernel, F64Kernel, Kernel, KernelChoice, Predicate, Rat, Scalar};
pub use outcome::{filter_stats, reset_filter_stats, FilterStats};
pub use poly::ZPoly;
pub use rational::{
    ceil_f64, f64_to_rational, floor_f64, limit_denominator, parse_decimal, to_f64,
};
pub(crate) use rational::{integer_difference, lcm};
pub use roots::{count_roots_in, isolate_real_roots, isolate_roots_in, RootInterval};
pub use sign::Sign;
pub use sqrt_sign::sign_plus_sqrt;
