//! One palm alone under the part: resting on an edge of a tilted palm, and the paper's gravity
//! release (section 2: the part is pushed past its balance point over a palm-1 vertex and falls
//! onto its goal edge).
//!
//! Both are exact, and both work in the part's own frame, so they need no orientation θ: the
//! part lying on edge `k` of a palm at angle φ sits at an orientation that is often irrational
//! (an edge of irrational length makes it so), but the weight seen from the part is rational.
//! Their signs are kernel predicates, so the numeric twin can decide them in plain f64
//! ([`edge_rest_by`], [`gravity_release_by`]).

use num_rational::BigRational;
use num_traits::{One, Zero};
use serde::Serialize;

use crate::algebra::{sign_plus_sqrt, Angle, KernelChoice, Predicate, Rat, Scalar, Sign};
use crate::task::Part;

use super::contact::{direction, dot};
use super::dynamics::MotionCode;
use super::label::Label;
use super::scene::{direction_of, Scene, SceneError};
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

/// What the part does, as a message's verb phrase: "the part tips over".
impl std::fmt::Display for EdgeRest {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            EdgeRest::Rests => "rests",
            EdgeRest::NotUnder => "is not pressed onto the palm by its weight",
            EdgeRest::Tips => "tips over",
            EdgeRest::Slides => "slides",
        })
    }
}

fn cross<S: Scalar>(a: &[S; 2], b: &[S; 2]) -> S {
    a[0].clone() * b[1].clone() - a[1].clone() * b[0].clone()
}

/// An exact point as kernel inputs.
fn rat_point(p: &[BigRational; 2]) -> [Rat; 2] {
    p.clone().map(Rat::new)
}

/// How the part fares lying flush on edge `edge` of a single palm whose contact normal is at
/// `phi` (90° is a horizontal palm under the part), with friction `mu`. `None` when `phi` has no
/// rational tangent ([`Angle::direction`]).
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
    edge_rest_by(KernelChoice::Exact, part, edge, phi, mu)
}

/// [`edge_rest`] with its signs decided by `kernel`.
pub fn edge_rest_by(
    kernel: KernelChoice,
    part: &Part,
    edge: usize,
    phi: &Angle,
    mu: &BigRational,
) -> Option<EdgeRest> {
    let dir = direction_of(phi, "φ").ok()?;
    let n = part.len();
    Some(kernel.decide(&RestPredicate {
        dir: dir.map(Rat::new),
        ends: [edge, (edge + 1) % n].map(|j| rat_point(part.vertex(j))),
        mu: Rat::new(mu.clone()),
    }))
}

/// [`edge_rest`]'s signs: the palm's direction (a positive multiple of its contact normal),
/// the edge's ends in the part's frame and μ.
struct RestPredicate {
    dir: [Rat; 2],
    ends: [[Rat; 2]; 2],
    mu: Rat,
}

impl Predicate for RestPredicate {
    type Output = EdgeRest;
    fn eval<S: Scalar>(&self) -> Option<EdgeRest> {
        let [cos, sin] = self.dir.each_ref().map(S::from_rat);
        if sin.sign()? != Sign::Positive {
            return Some(EdgeRest::NotUnder);
        }
        let [a, b] = self.ends.each_ref().map(|p| p.each_ref().map(S::from_rat));
        let e = [b[0].clone() - a[0].clone(), b[1].clone() - a[1].clone()];
        let m = [-e[1].clone(), e[0].clone()];
        let g = [
            cos.clone() * e[0].clone() - sin.clone() * m[0].clone(),
            cos.clone() * e[1].clone() - sin.clone() * m[1].clone(),
        ];
        // The weight's line through the centre of mass (the origin) separates the edge's ends.
        let (sa, sb) = (cross(&g, &a).sign()?, cross(&g, &b).sign()?);
        if sa == Sign::Zero || sa != -sb {
            return Some(EdgeRest::Tips);
        }
        let abs_cos = match cos.sign()? {
            Sign::Negative => -cos,
            _ => cos,
        };
        if (abs_cos - S::from_rat(&self.mu) * sin).sign()? != Sign::Negative {
            return Some(EdgeRest::Slides);
        }
        Some(EdgeRest::Rests)
    }
}

/// Why a gravity release is refused.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ReleaseFailure {
    /// The angles are not exact scene inputs.
    #[error("{0}")]
    Scene(#[from] SceneError),
    /// Palm 1's angle has an irrational tan-half (it is flush on an edge of irrational
    /// length): the energy test weighs its cosine against lengths, and is decided only for
    /// rational tan-halves.
    #[error(
        "palm 1's angle has an irrational tan-half: the potential-energy test is not decided there"
    )]
    IrrationalPalm,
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
/// The tests, all exact ([`gravity_release_by`] decides all but the pivot's motion by its kernel):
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
    gravity_release_by(KernelChoice::Exact, part, theta, phi1, mu1, goal)
}

/// [`gravity_release`] with its signs decided by `kernel`: the contact, the balance, the rest
/// on the goal edge, the potential-energy test and the statics of the pivot test. Whether the
/// released part pivots without slipping is the mechanics' motion classification, which is
/// exact whatever the kernel.
pub fn gravity_release_by(
    kernel: KernelChoice,
    part: &Part,
    theta: &Angle,
    phi1: &Angle,
    mu1: &BigRational,
    goal: usize,
) -> Result<usize, ReleaseFailure> {
    let scene = Scene::one_palm(part.clone(), theta.clone(), phi1.clone(), mu1.clone())?;
    let n = part.len();
    let statics = scene.static_outcome_by(kernel);
    let (v, w) = match statics.contacts[0] {
        ContactKind::Vertex(v) if v == goal => (v, (goal + 1) % n),
        ContactKind::Vertex(v) if v == (goal + 1) % n => (v, goal),
        other => return Err(ReleaseFailure::NotOnGoalEdge(other)),
    };
    let [w_part, v_part] = [w, v].map(|j| part.vertex(j));
    let l2 = (&w_part[0] - &v_part[0]).pow(2) + (&w_part[1] - &v_part[1]).pow(2);
    // The energy test weighs palm 1's cosine against lengths, so it needs the palm's
    // tan-half pair itself, and lengths at the world offsets' scale.
    let pair = match phi1.projective_rational_tan_half() {
        Some(Some(t)) => [BigRational::one(), t.clone()],
        Some(None) => [BigRational::zero(), BigRational::one()],
        None => return Err(ReleaseFailure::IrrationalPalm),
    };
    let s2 = scene.offset_scale_sq();
    let fall = kernel.decide(&FallPredicate {
        offsets: [v, w].map(|j| rat_point(&scene.world_offset(j))),
        pair: pair.map(Rat::new),
        l2: Rat::new(l2 * &s2),
        d2: Rat::new(dot(w_part, w_part) * &s2),
    });
    if !fall.past_balance {
        return Err(ReleaseFailure::NotPastBalance { pivot: v });
    }
    match edge_rest_by(kernel, part, goal, phi1, mu1) {
        Some(EdgeRest::Rests) => {}
        other => {
            return Err(ReleaseFailure::DoesNotRest(
                other.unwrap_or(EdgeRest::NotUnder),
            ))
        }
    }
    match fall.landing {
        None => return Err(ReleaseFailure::NotPastBalance { pivot: v }),
        Some(false) => return Err(ReleaseFailure::RollsPast { far: w }),
        Some(true) => {}
    }
    // The dynamic test last: it is the dearest.
    let label = scene.label_of(&statics);
    if label != Label::NoEquilibrium(MotionCode::Pivots) {
        return Err(ReleaseFailure::DoesNotPivot(label));
    }
    Ok(v)
}

/// The gravity release's geometry: the pivot `v` and the goal edge's other end `w` as world
/// offsets from the centre of mass ([`Scene::world_offset`], at its scale `s`), palm 1's tan-half
/// pair, and `L² = |w − v|²` and `D² = |w|²` in the part's frame, times `s²`.
struct FallPredicate {
    offsets: [[Rat; 2]; 2],
    pair: [Rat; 2],
    l2: Rat,
    d2: Rat,
}

/// What [`FallPredicate`] decides.
struct Fall {
    /// The centre of mass lies strictly beyond the pivot, horizontally, on the side of `w`.
    past_balance: bool,
    /// `None` when `w` lies on palm 1's normal through the pivot (the part would not turn
    /// onto the palm); otherwise whether the energy test keeps the part from rolling on.
    landing: Option<bool>,
}

impl Predicate for FallPredicate {
    type Output = Fall;
    fn eval<S: Scalar>(&self) -> Option<Fall> {
        let [pv, pw] = self
            .offsets
            .each_ref()
            .map(|p| p.each_ref().map(S::from_rat));
        let com_side = (-pv[0].clone()).sign()?;
        let past_balance =
            com_side != Sign::Zero && com_side == (pw[0].clone() - pv[0].clone()).sign()?;
        // Heights above the pivot. Now: the centre of mass at −pv_y. Landed, `w` lies on the
        // palm at distance L = |w − v| from the pivot, along the palm's tangent ±t (the side
        // `w` is on now), at height ±L·cos φ; tipping over `w` lifts the centre of mass to
        // D = |w| above it. With (c, s) = k·(cos φ, sin φ) for k = |pair|² > 0, every test is
        // multiplied through by a power of k, which no sign can see.
        let pair = self.pair.each_ref().map(S::from_rat);
        let k = dot(&pair, &pair);
        let [c, s] = direction(&pair);
        let d = [pw[0].clone() - pv[0].clone(), pw[1].clone() - pv[1].clone()];
        let side = match dot(&d, &[-s, c.clone()]).sign()? {
            Sign::Zero => {
                return Some(Fall {
                    past_balance,
                    landing: None,
                })
            }
            Sign::Positive => S::from_i64(1),
            Sign::Negative => S::from_i64(-1),
        };
        let (l2, d2) = (S::from_rat(&self.l2), S::from_rat(&self.d2));
        // Need D > x with x = a + b·√L², a = −pv_y, b = −side·cos φ;
        // times k: a·k − side·c·√L².
        let a = -pv[1].clone();
        let below = match sign_plus_sqrt(
            &(a.clone() * k.clone()),
            &(-(side.clone() * c.clone())),
            &l2,
        )? {
            Sign::Negative => true,
            // D² − x² = (D² − a² − b²L²) − 2ab·√L² must be positive; times k².
            _ => {
                let kk = k.clone() * k.clone();
                let r = d2 * kk.clone()
                    - a.clone() * a.clone() * kk
                    - c.clone() * c.clone() * l2.clone();
                let twice = S::from_i64(2) * a * side * c * k;
                sign_plus_sqrt(&r, &twice, &l2)? == Sign::Positive
            }
        };
        Some(Fall {
            past_balance,
            landing: Some(below),
        })
    }
}
