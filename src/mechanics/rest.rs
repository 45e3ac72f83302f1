//! One palm alone under the part: resting on an edge of a tilted palm, and the paper's gravity
//! release (section 2: the part is pushed past its balance point over a palm-1 vertex and falls
//! onto its goal edge).
//!
//! Both are exact, and both work in the part's own frame, so they need no orientation θ: the
//! part lying on edge `k` of a palm at angle φ sits at an orientation that is often irrational
//! (an edge of irrational length makes it so), but the weight seen from the part is rational.

use num_rational::BigRational;
use num_traits::Signed;
use serde::Serialize;

use crate::algebra::{sign_plus_sqrt, Angle, ExactKernel, Sign};
use crate::task::{Part, Point};

use super::contact::{direction, dot};
use super::dynamics::MotionCode;
use super::label::Label;
use super::scene::{tan_half_pair, Scene, SceneError};
use super::ContactKind;

/// How the part fares lying on one edge of a single palm.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum EdgeRest {
    /// It rests: the weight lies strictly inside the friction cone and its line passes strictly
    /// inside the edge.
    Rests,
    /// The palm is not below the part: the weight does not press the edge onto it.
    NotUnder,
    /// The weight's line misses the edge (or passes through an end): the part tips over.
    Tips,
    /// The weight's line passes inside the edge, but the palm is steeper than its friction
    /// angle (or exactly at it): the part slides without tipping.
    Slides,
}

fn cross(a: &Point, b: &Point) -> BigRational {
    &a[0] * &b[1] - &a[1] * &b[0]
}

fn sign(x: &BigRational) -> Sign {
    Sign::from(x)
}

/// How the part fares lying flush on edge `edge` of a single palm whose contact normal is at
/// `phi` (90° is a horizontal palm under the part), with friction `mu`. `None` when `phi` has no
/// rational tan-half.
///
/// In the part's frame the palm's normal is the edge's inward normal `m` and its tangent `−e`
/// (for the edge vector `e`), so the weight is `−sin φ·m + cos φ·e` up to a positive factor:
/// rational whatever the orientation.
///
/// ```
/// use twopalm::algebra::Angle;
/// use twopalm::mechanics::{edge_rest, EdgeRest};
/// use twopalm::task::Task;
/// let task = Task::load("fixtures/figure3.json".as_ref()).unwrap();
/// let tilt = |deg| Angle::from_degrees(90.0 - deg).angle;
/// let mu = &task.friction[0]; // 0.287: a friction angle of 16.0°
/// assert_eq!(edge_rest(&task.part, 0, &tilt(10.0), mu), Some(EdgeRest::Rests));
/// assert_eq!(edge_rest(&task.part, 0, &tilt(20.0), mu), Some(EdgeRest::Slides));
/// ```
pub fn edge_rest(part: &Part, edge: usize, phi: &Angle, mu: &BigRational) -> Option<EdgeRest> {
    let pair = tan_half_pair(phi, "φ").ok()?;
    let [cos, sin] = direction(&pair);
    if !sin.is_positive() {
        return Some(EdgeRest::NotUnder);
    }
    let n = part.len();
    let (a, b) = (part.vertex(edge), part.vertex((edge + 1) % n));
    let e = [&b[0] - &a[0], &b[1] - &a[1]];
    let m = [-e[1].clone(), e[0].clone()];
    let g = [&cos * &e[0] - &sin * &m[0], &cos * &e[1] - &sin * &m[1]];
    // The weight's line through the centre of mass (the origin) separates the edge's ends.
    let (sa, sb) = (sign(&cross(&g, a)), sign(&cross(&g, b)));
    if sa == Sign::Zero || sa != -sb {
        return Some(EdgeRest::Tips);
    }
    if cos.abs() >= mu * &sin {
        return Some(EdgeRest::Slides);
    }
    Some(EdgeRest::Rests)
}

/// Why a gravity release is refused.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ReleaseFailure {
    /// The angles are not rational.
    #[error("{0}")]
    Scene(#[from] SceneError),
    /// Palm 1 does not touch an end of the goal edge alone.
    #[error("palm 1 touches {0:?}, not an end of the goal edge")]
    NotOnGoalEdge(ContactKind),
    /// The centre of mass is not past the pivot towards the goal edge: gravity would not turn
    /// the part onto it.
    #[error("the centre of mass is not past vertex {pivot} towards the goal edge")]
    NotPastBalance {
        /// The pivot vertex.
        pivot: usize,
    },
    /// Released from palm 2, the part does not start pivoting on palm 1 without slipping.
    #[error("released, the part does not pivot on palm 1 ({0:?})")]
    DoesNotPivot(Label),
    /// Landed on the goal edge, the part does not rest there.
    #[error("landed on the goal edge, the part {0:?}")]
    DoesNotRest(EdgeRest),
    /// The energy of the fall could carry the part over the goal edge's far end.
    #[error("the fall could carry the part over vertex {far} (potential-energy test)")]
    RollsPast {
        /// The goal edge's other end.
        far: usize,
    },
}

/// Checks the paper's gravity release: at orientation `theta`, with palm 1 at `phi1` (friction
/// `mu1`) alone under the part, the part pivots on palm 1's contact vertex onto edge `goal` and
/// stays there. Returns the pivot vertex.
///
/// The tests, all exact:
/// - palm 1 touches one end `v` of the goal edge, and the centre of mass lies strictly beyond
///   `v` horizontally on the side of the edge's other end `w`, so gravity turns `w` down;
/// - released, the part starts to pivot about `v` without slipping (the mechanics' motion
///   label is `r`): the friction test;
/// - landed, it rests on the goal edge ([`edge_rest`]);
/// - the potential-energy test: the centre of mass starts lower than the highest point it
///   would reach tipping over `w` once landed, so even a fall that loses no energy at impact
///   cannot carry it past the goal edge.
///
/// The fall itself is dynamic: execution checks it in simulation.
pub fn gravity_release(
    part: &Part,
    theta: &Angle,
    phi1: &Angle,
    mu1: &BigRational,
    goal: usize,
) -> Result<usize, ReleaseFailure> {
    let scene = Scene::one_palm(part.clone(), theta.clone(), phi1.clone(), mu1.clone())?;
    let n = part.len();
    let contact = scene.static_outcome::<ExactKernel>().contacts[0];
    let (v, w) = match contact {
        ContactKind::Vertex(v) if v == goal => (v, (goal + 1) % n),
        ContactKind::Vertex(v) if v == (goal + 1) % n => (v, goal),
        other => return Err(ReleaseFailure::NotOnGoalEdge(other)),
    };
    // World offsets from the centre of mass.
    let (pv, pw) = (scene.world_offset(v), scene.world_offset(w));
    let com_side = sign(&-pv[0].clone());
    if com_side == Sign::Zero || com_side != sign(&(&pw[0] - &pv[0])) {
        return Err(ReleaseFailure::NotPastBalance { pivot: v });
    }
    match edge_rest(part, goal, phi1, mu1) {
        Some(EdgeRest::Rests) => {}
        other => {
            return Err(ReleaseFailure::DoesNotRest(
                other.unwrap_or(EdgeRest::NotUnder),
            ))
        }
    }
    // Heights above the pivot. Now: the centre of mass at −pv_y. Landed, `w` lies on the palm at
    // distance L = |w − v| from the pivot, along the palm's tangent ±t (the side `w` is on now),
    // at height ±L·cos φ; tipping over `w` lifts the centre of mass to D = |w| above it.
    let pair = tan_half_pair(phi1, "φ of palm 1")?;
    let scale = dot(&pair, &pair);
    let [cos, sin] = direction(&pair).map(|x| x / &scale);
    let tangent = [-sin.clone(), cos.clone()];
    let d = [&pw[0] - &pv[0], &pw[1] - &pv[1]];
    let side = sign(&dot(&d, &tangent));
    if side == Sign::Zero {
        return Err(ReleaseFailure::NotPastBalance { pivot: v });
    }
    let side = BigRational::from_integer(side.to_i32().into());
    let w_part = part.vertex(w);
    let v_part = part.vertex(v);
    let l2 = (&w_part[0] - &v_part[0]).pow(2) + (&w_part[1] - &v_part[1]).pow(2);
    let d2 = dot(w_part, w_part);
    // Need D > x with x = a + b·√L², a = −pv_y, b = −side·cos φ.
    let a = -pv[1].clone();
    let b = -(side * &cos);
    let below = match sign_plus_sqrt(&a, &b, &l2) {
        Sign::Negative => true,
        // D² − x² = (D² − a² − b²L²) − 2ab·√L² must be positive.
        _ => {
            let r = &d2 - &a * &a - &b * &b * &l2;
            let k = -(BigRational::from_integer(2.into()) * &a * &b);
            sign_plus_sqrt(&r, &k, &l2) == Sign::Positive
        }
    };
    if !below {
        return Err(ReleaseFailure::RollsPast { far: w });
    }
    // The dynamic test last: it is the dearest.
    let label = scene.label::<ExactKernel>();
    if label != Label::NoEquilibrium(MotionCode::Pivots) {
        return Err(ReleaseFailure::DoesNotPivot(label));
    }
    Ok(v)
}
