//! The caused-motion certificate of a static hold (docs/MECHANICS.md §10): under the
//! [`PalmController`], for every squeeze in its range, every contact sticking with the part at
//! rest is the only contact mode rigid-body quasi-static Coulomb mechanics allows.
//!
//! Each contact point (an edge contact counts as its two end vertices) sticks, slides one way,
//! or separates. For one such mode the unknowns are the part's twist, palm 2's speed along its
//! normal (palm 1 and palm 2's motion along its surface are fixed at zero), the force magnitudes
//! along the cone edges the mode allows, and the squeeze f. Every condition is linear in them:
//! the mode's velocity conditions, force balance with the weight, and palm 2's normal force
//! equal to f. A mode is consistent somewhere in the range exactly when that one linear program
//! with `f_lo ≤ f ≤ f_hi` is feasible, decided exactly by [`maximize`]. The planned mode's own
//! feasible squeezes are the projection of a polyhedron onto f, an interval, whose two ends are
//! two more linear programs.

use std::fmt;

use num_rational::BigRational;
use num_traits::Zero;

use crate::algebra::lp::{maximize, Constraint, LpOutcome, Relation};
use crate::algebra::ExactKernel;

use super::cone::SlipDir;
use super::contact::ContactKind;
use super::controller::PalmController;
use super::dynamics::{ContactMode, ContactPoint, PointMode};
use super::scene::{Scene, Support};

/// The squeezes (palm 2's normal force, part weights) at which every contact sticking balances
/// the weight: `[min, max]`, or `[min, ∞)`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SqueezeInterval {
    /// The least squeeze that holds.
    pub min: BigRational,
    /// The greatest, `None` when every squeeze above `min` holds.
    pub max: Option<BigRational>,
}

impl SqueezeInterval {
    /// `max − min`, part weights; `None` when unbounded. It is how much squeeze error the
    /// grip tolerates.
    pub fn width(&self) -> Option<BigRational> {
        self.max.as_ref().map(|m| m - &self.min)
    }

    /// Whether the squeeze `f` holds.
    pub fn contains(&self, f: &BigRational) -> bool {
        self.min <= *f && self.max.as_ref().is_none_or(|m| f <= m)
    }
}

impl fmt::Display for SqueezeInterval {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.max {
            Some(m) => write!(f, "[{}, {}]", self.min, m),
            None => write!(f, "[{}, ∞)", self.min),
        }
    }
}

/// The proof that a two-palm hold stays put under a [`PalmController`]: for every squeeze in
/// the controller's range the sticking mode is consistent, and every other mode is not.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct HoldCertificate {
    /// What each palm touches.
    pub contacts: Vec<ContactKind>,
    /// Every squeeze at which the sticking mode balances the weight; it contains the
    /// controller's range.
    pub interval: SqueezeInterval,
    /// How many other contact modes were shown inconsistent over the range.
    pub modes_refuted: usize,
}

impl HoldCertificate {
    /// The squeeze interval's width as palm 2's set-point travel, mm: how far the set-point
    /// may wander, through the controller's stiffness, while the sticking mode still balances
    /// the weight. `None` when unbounded.
    pub fn tolerance_mm(&self, controller: &PalmController) -> Option<BigRational> {
        self.interval.width().map(|w| w / controller.stiffness())
    }
}

/// A contact mode other than the planned one that is consistent at some squeeze of the range.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CompetingMode {
    /// Every contact point's mode. All of them sticking means the part still moves: it turns
    /// about palm 1's contact, palm 2 giving way along its normal.
    pub modes: Vec<ContactMode>,
    /// A squeeze in the range at which the mode is consistent.
    pub squeeze: BigRational,
}

impl fmt::Display for CompetingMode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.modes.iter().all(|m| m.mode == PointMode::Sticks) {
            return write!(
                f,
                "every contact sticks while the part turns about palm 1's contact and palm 2 \
                 gives way along its normal"
            );
        }
        let parts: Vec<String> = self.modes.iter().map(describe).collect();
        write!(f, "{}", parts.join(", "))
    }
}

/// "palm 2's vertex 1 slides −t".
fn describe(m: &ContactMode) -> String {
    let palm = if m.surface == 0 { "palm 1" } else { "palm 2" };
    format!("{palm}'s vertex {} {}", m.vertex, m.mode)
}

/// Why a hold has no caused-motion certificate.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum HoldFailure {
    /// The certificate is for palm 1 then palm 2, the controller's palm.
    #[error("the caused-motion certificate needs palm 1 and palm 2, in that order")]
    NotTwoPalms,
    /// A palm's angle has an irrational tan-half (it lies flush on an edge of irrational
    /// length): its unit normal is irrational, and the squeeze, a normal force in part
    /// weights, is not measured exactly yet.
    #[error(
        "the caused-motion certificate needs palm angles with rational tan-halves: a palm \
         flush on an edge of irrational length has an irrational unit normal"
    )]
    IrrationalNormal,
    /// Another mode is consistent somewhere in the range: the controller does not cause the
    /// hold.
    #[error("another contact mode is consistent at squeeze {}: {}", .0.squeeze, .0)]
    Competing(CompetingMode),
    /// The sticking mode does not balance the weight at some squeeze of the range.
    #[error("every contact sticking holds only for squeezes in {}", match .interval {
        Some(i) => i.to_string(),
        None => "no interval".to_string(),
    })]
    PlannedFails {
        /// The squeezes at which it does hold, `None` when none (boxed: two exact numbers).
        interval: Option<Box<SqueezeInterval>>,
    },
}

/// Certifies the hold of `scene` (palm 1 then palm 2, both still) under `controller`: the
/// squeeze interval of the sticking mode, or the first competing mode, or the planned mode's
/// failure. Competing modes are looked for first, since they say what else may happen.
///
/// ```
/// use num_rational::BigRational;
/// use twopalm::algebra::Angle;
/// use twopalm::mechanics::{certify_hold, PalmController, Scene};
/// use twopalm::task::Task;
/// let task = Task::load("fixtures/figure3.json".as_ref()).unwrap();
/// // The block lying on a horizontal palm 1, pressed from above by a horizontal palm 2.
/// let scene = Scene::two_palms(
///     &task,
///     Angle::zero(),
///     Angle::from_degrees(90.0).angle,
///     Angle::from_degrees(-90.0).angle,
/// )
/// .unwrap();
/// let q = |n: i64| BigRational::from_integer(n.into());
/// let controller = PalmController::new(q(1), q(2), q(1)).unwrap();
/// let certificate = certify_hold(&scene, &controller).unwrap();
/// assert_eq!(certificate.interval.max, None);
/// ```
pub fn certify_hold(
    scene: &Scene,
    controller: &PalmController,
) -> Result<HoldCertificate, HoldFailure> {
    let (contacts, points) = grip(scene)?;
    let mut refuted = 0;
    if let Some(c) = competitors(&points, controller, Some(1), &mut refuted)
        .into_iter()
        .next()
    {
        return Err(HoldFailure::Competing(c));
    }
    let interval = sticking_interval(&points);
    match interval {
        Some(i) if i.contains(controller.squeeze_lo()) && i.contains(controller.squeeze_hi()) => {
            Ok(HoldCertificate {
                contacts,
                interval: i,
                modes_refuted: refuted,
            })
        }
        interval => Err(HoldFailure::PlannedFails {
            interval: interval.map(Box::new),
        }),
    }
}

/// Every contact mode other than the planned one that is consistent at some squeeze of the
/// controller's range, in the order [`certify_hold`] tries them.
pub fn competing_modes(
    scene: &Scene,
    controller: &PalmController,
) -> Result<Vec<CompetingMode>, HoldFailure> {
    let (_, points) = grip(scene)?;
    Ok(competitors(&points, controller, None, &mut 0))
}

/// The squeezes at which every contact of `scene` sticking balances the weight, `None` when
/// none does.
pub fn squeeze_interval(scene: &Scene) -> Result<Option<SqueezeInterval>, HoldFailure> {
    let (_, points) = grip(scene)?;
    Ok(sticking_interval(&points))
}

/// The contacts and contact points of a palm 1, palm 2 scene.
fn grip(scene: &Scene) -> Result<(Vec<ContactKind>, Vec<ContactPoint>), HoldFailure> {
    let supports: Vec<Support> = scene.surfaces().iter().map(|s| s.support).collect();
    if supports != [Support::Palm1, Support::Palm2] {
        return Err(HoldFailure::NotTwoPalms);
    }
    if scene
        .surfaces()
        .iter()
        .any(|s| s.phi.projective_rational_tan_half().is_none())
    {
        return Err(HoldFailure::IrrationalNormal);
    }
    let contacts = scene.static_outcome::<ExactKernel>().contacts;
    let points = scene.points(&contacts);
    Ok((contacts, points))
}

/// The free velocity unknowns, each split into a positive and a negative part since the
/// simplex wants `x ≥ 0`: the part's twist `(vₓ, v_y, ω)` and palm 2's speed `u` along its
/// normal.
const TWIST: usize = 4;

/// What a mode's linear program asks beyond the mode itself.
struct Ask<'a> {
    /// With every contact sticking, the part must still turn: `ω ≥ 1` (`true`) or `ω ≤ −1`.
    spin: Option<bool>,
    /// The squeeze range, or none for the planned mode's own interval.
    range: Option<&'a PalmController>,
}

/// The constraints of one mode over `[twist±…, λ…, f]`, and the number of variables.
fn mode_rows(
    points: &[ContactPoint],
    modes: &[PointMode],
    ask: &Ask<'_>,
) -> (Vec<Constraint>, usize) {
    let q = |n: i64| BigRational::from_integer(n.into());
    // The cone edges each mode allows force along, by contact point.
    let mut gens: Vec<(usize, usize)> = Vec::new();
    for (k, mode) in modes.iter().enumerate() {
        match mode {
            PointMode::Separates => {}
            PointMode::Sticks => gens.extend([(k, 0), (k, 1)]),
            // Slipping +t, friction pushes along −t: the force lies on e⁻.
            PointMode::Slips(SlipDir::Plus) => gens.push((k, 0)),
            PointMode::Slips(SlipDir::Minus) => gens.push((k, 1)),
        }
    }
    let nv = 2 * TWIST + gens.len() + 1;
    let f_col = nv - 1;
    // A velocity row: `c · (vₓ, v_y, ω, u) relation rhs`, each unknown as its two parts.
    let vel = |c: [BigRational; TWIST], relation: Relation, rhs: i64| {
        let mut coeffs = vec![BigRational::zero(); nv];
        for (i, ci) in c.into_iter().enumerate() {
            coeffs[2 * i + 1] = -ci.clone();
            coeffs[2 * i] = ci;
        }
        Constraint {
            coeffs,
            relation,
            rhs: q(rhs),
        }
    };
    // `d · (vₚ − v_palm)`: the part's point velocity `v + ω × p` against a still palm 1, or
    // against palm 2 moving at `u·n₂` (so `d · n₂` of it).
    let relative = |pt: &ContactPoint, d: &[BigRational; 2]| {
        let (p, n) = (&pt.p, &pt.n);
        let palm = if pt.surface == 1 {
            -(&d[0] * &n[0] + &d[1] * &n[1])
        } else {
            BigRational::zero()
        };
        [
            d[0].clone(),
            d[1].clone(),
            &d[1] * &p[0] - &d[0] * &p[1],
            palm,
        ]
    };
    let mut rows = Vec::new();
    for (pt, mode) in points.iter().zip(modes) {
        let (rn, rt) = (relative(pt, &pt.n), relative(pt, &pt.t));
        // Velocities are homogeneous, so a strict inequality may ask for at least 1.
        match mode {
            PointMode::Separates => rows.push(vel(rn, Relation::Ge, 1)),
            PointMode::Sticks => {
                rows.push(vel(rn, Relation::Eq, 0));
                rows.push(vel(rt, Relation::Eq, 0));
            }
            PointMode::Slips(d) => {
                rows.push(vel(rn, Relation::Eq, 0));
                rows.push(match d {
                    SlipDir::Plus => vel(rt, Relation::Ge, 1),
                    SlipDir::Minus => vel(rt, Relation::Le, -1),
                });
            }
        }
    }
    if let Some(ccw) = ask.spin {
        let omega = [q(0), q(0), q(1), q(0)];
        rows.push(if ccw {
            vel(omega, Relation::Ge, 1)
        } else {
            vel(omega, Relation::Le, -1)
        });
    }
    // Force balance: the edge wrenches sum to the upward (0, 1, 0); palm 2's normal forces sum
    // to f, and since n · e = 1 that is the sum of its magnitudes.
    let mut balance: [Vec<BigRational>; 3] = std::array::from_fn(|_| vec![BigRational::zero(); nv]);
    let mut squeeze = vec![BigRational::zero(); nv];
    for (g, &(k, e)) in gens.iter().enumerate() {
        let (p, d) = (&points[k].p, &points[k].e[e]);
        let col = 2 * TWIST + g;
        balance[0][col] = d[0].clone();
        balance[1][col] = d[1].clone();
        balance[2][col] = &p[0] * &d[1] - &p[1] * &d[0];
        if points[k].surface == 1 {
            squeeze[col] = q(1);
        }
    }
    squeeze[f_col] = q(-1);
    for (r, coeffs) in balance.into_iter().enumerate() {
        rows.push(Constraint {
            coeffs,
            relation: Relation::Eq,
            rhs: q(i64::from(r == 1)),
        });
    }
    rows.push(Constraint {
        coeffs: squeeze,
        relation: Relation::Eq,
        rhs: q(0),
    });
    if let Some(c) = ask.range {
        for (relation, rhs) in [
            (Relation::Ge, c.squeeze_lo()),
            (Relation::Le, c.squeeze_hi()),
        ] {
            let mut coeffs = vec![BigRational::zero(); nv];
            coeffs[f_col] = q(1);
            rows.push(Constraint {
                coeffs,
                relation,
                rhs: rhs.clone(),
            });
        }
    }
    (rows, nv)
}

/// A squeeze at which the mode is consistent, `None` when it is at none.
fn consistent(points: &[ContactPoint], modes: &[PointMode], ask: &Ask<'_>) -> Option<BigRational> {
    let (rows, nv) = mode_rows(points, modes, ask);
    match maximize(&vec![BigRational::zero(); nv], &rows) {
        LpOutcome::Optimal { x, .. } => Some(x[nv - 1].clone()),
        // A zero objective is never unbounded.
        LpOutcome::Infeasible | LpOutcome::Unbounded => None,
    }
}

/// The competing modes, up to `limit`, counting in `refuted` those shown inconsistent. The
/// order: each contact point in turn sticks, slides +t, slides −t, separates, the first point
/// changing fastest; the all-sticking combination is asked whether the part can turn.
fn competitors(
    points: &[ContactPoint],
    controller: &PalmController,
    limit: Option<usize>,
    refuted: &mut usize,
) -> Vec<CompetingMode> {
    const OPTIONS: [PointMode; 4] = [
        PointMode::Sticks,
        PointMode::Slips(SlipDir::Plus),
        PointMode::Slips(SlipDir::Minus),
        PointMode::Separates,
    ];
    let mut out = Vec::new();
    let mut choice = vec![0usize; points.len()];
    loop {
        let modes: Vec<PointMode> = choice.iter().map(|&c| OPTIONS[c]).collect();
        let spins: &[Option<bool>] = if choice.iter().all(|&c| c == 0) {
            &[Some(true), Some(false)]
        } else {
            &[None]
        };
        for &spin in spins {
            let ask = Ask {
                spin,
                range: Some(controller),
            };
            match consistent(points, &modes, &ask) {
                Some(squeeze) => {
                    out.push(CompetingMode {
                        modes: points
                            .iter()
                            .zip(&modes)
                            .map(|(pt, &mode)| ContactMode {
                                surface: pt.surface,
                                vertex: pt.vertex,
                                mode,
                            })
                            .collect(),
                        squeeze,
                    });
                    if limit.is_some_and(|l| out.len() >= l) {
                        return out;
                    }
                }
                None => *refuted += 1,
            }
        }
        // Next combination, odometer style.
        let mut k = 0;
        loop {
            if k == choice.len() {
                return out;
            }
            choice[k] += 1;
            if choice[k] < OPTIONS.len() {
                break;
            }
            choice[k] = 0;
            k += 1;
        }
    }
}

/// The squeezes at which every contact sticking balances the weight: the least and the
/// greatest f of its linear program.
fn sticking_interval(points: &[ContactPoint]) -> Option<SqueezeInterval> {
    let modes = vec![PointMode::Sticks; points.len()];
    let ask = Ask {
        spin: None,
        range: None,
    };
    let (rows, nv) = mode_rows(points, &modes, &ask);
    let objective = |sign: i64| {
        let mut c = vec![BigRational::zero(); nv];
        c[nv - 1] = BigRational::from_integer(sign.into());
        c
    };
    let min = match maximize(&objective(-1), &rows) {
        LpOutcome::Optimal { value, .. } => -value,
        // f ≥ 0 bounds −f above, so only an infeasible program lands here.
        LpOutcome::Infeasible | LpOutcome::Unbounded => return None,
    };
    let max = match maximize(&objective(1), &rows) {
        LpOutcome::Optimal { value, .. } => Some(value),
        LpOutcome::Infeasible | LpOutcome::Unbounded => None,
    };
    debug_assert!(max.as_ref().is_none_or(|m| *m >= min));
    Some(SqueezeInterval { min, max })
}
