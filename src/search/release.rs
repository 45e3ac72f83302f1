//! The end of every plan: the RELEASE onto the goal edge, careful (palm 1 flush on it holds
//! the part alone) or by gravity (palm 1 at one end of it, the part pivoting down), and the
//! TILT BACK to horizontal; with the palm 1 angles that land the part there.

use num_rational::BigRational;

use super::no_plan::PlanError;
use crate::algebra::to_f64 as f;
use crate::algebra::{Angle, KernelChoice};
use crate::mechanics::{edge_rest_by, gravity_release_by, ContactKind, EdgeRest, ReleaseFailure};
use crate::plan::pessimistic;
use crate::plan::{horizontal, resting_orientation, tilted_back, ANGLE_TOLERANCE_DEG};
use crate::plan::{Config, Motion, MotionCache, MotionKind, Rejection};
use crate::plan::{ReleaseMode, Step};
use crate::task::Task;

/// The planner's closing steps from a configuration (RELEASE, and TILT BACK), when a careful
/// or gravity release works there, decided exactly, as [`plan`](super::plan) decides them with the exact
/// kernel.
pub fn closing_steps(task: &Task, c: &Config) -> Result<Option<Vec<Step>>, PlanError> {
    let task = &pessimistic(task);
    release(task, &MotionCache::new(task), c)
}

/// Palm-1 angles at which the part would rest on its goal edge, most robust first: the middle
/// of the band of whole degrees where it rests (each decided by `kernel`), and its quartiles.
pub fn landing_angles(task: &Task, kernel: KernelChoice) -> Vec<Angle> {
    let band: Vec<Angle> = (-60..=60)
        .map(|k| Angle::dyadic_near_degrees(90.0 + f64::from(k), ANGLE_TOLERANCE_DEG))
        .filter(|phi| {
            let rest = edge_rest_by(kernel, &task.part, task.goal_edge, phi, &task.friction[0]);
            rest == Some(EdgeRest::Rests)
        })
        .collect();
    let n = band.len();
    let mut out: Vec<Angle> = Vec::new();
    for i in [n / 2, n / 4, 3 * n / 4] {
        if let Some(a) = band.get(i).filter(|a| !out.contains(a)) {
            out.push(a.clone());
        }
    }
    out
}

/// Part orientations a few degrees either side of the balance over vertex `v` (the centre
/// of mass straight above it), where the release test is worth trying.
pub(super) fn past_balance(task: &Task, v: usize) -> Vec<Angle> {
    let p = task.part.vertex(v);
    let (x, y) = (-f(&p[0]), -f(&p[1]));
    let balance = 90.0 - y.atan2(x).to_degrees();
    [3.0, -3.0]
        .map(|d| Angle::dyadic_near_degrees(balance + d, ANGLE_TOLERANCE_DEG))
        .to_vec()
}

/// The palm-1 angle that lays edge `edge` flush on palm 1 at orientation `theta` (an exact
/// scene input whenever θ is one).
pub(super) fn flush_phi(task: &Task, theta: &Angle, edge: usize) -> Option<Angle> {
    crate::mechanics::flush_angle(task.part.vertices(), theta, edge)
}

/// The motions the planner tries from `c` towards a release, not yet certified: onto the goal
/// edge (palm 1 turns about its contact to lie flush on it, or the part turns until it does),
/// and, with palm 1 on an end of the goal edge (`palm1` is palm 1's contact), towards a
/// gravity release (palm 1 turns to an angle of `landing`, from [`landing_angles`], at which
/// the part would rest on the goal edge, or the part turns just past its balance over that
/// end).
pub fn release_moves(
    task: &Task,
    c: &Config,
    palm1: Option<&ContactKind>,
    landing: &[Angle],
) -> Vec<Motion> {
    let mut out = Vec::new();
    let goal = task.goal_edge;
    if let Some(phi) = flush_phi(task, &c.theta, goal).filter(|p| p != &c.phi[0]) {
        out.extend([true, false].map(|ccw| Motion {
            kind: MotionKind::Regrip { palm: 0 },
            start: c.clone(),
            to: phi.clone(),
            ccw,
        }));
    }
    let goal_theta = resting_orientation(&task.part, goal);
    let tilt = c.phi[0].checked_add(&Angle::from_tan_half(BigRational::from_integer(
        (-1).into(),
    )));
    if let Some(theta) = tilt.and_then(|t| goal_theta.checked_add(&t)) {
        if theta != c.theta {
            out.extend([true, false].map(|ccw| Motion {
                kind: MotionKind::Rotate,
                start: c.clone(),
                to: theta.clone(),
                ccw,
            }));
        }
    }
    let n = task.part.len();
    let ends = [goal, (goal + 1) % n];
    let on_palm1 = palm1.map(|k| k.vertices(n)).unwrap_or_default();
    for v in on_palm1.into_iter().filter(|v| ends.contains(v)) {
        for to in past_balance(task, v) {
            out.extend([true, false].map(|ccw| Motion {
                kind: MotionKind::Rotate,
                start: c.clone(),
                to: to.clone(),
                ccw,
            }));
        }
        for to in landing {
            out.extend([true, false].map(|ccw| Motion {
                kind: MotionKind::Regrip { palm: 0 },
                start: c.clone(),
                to: to.clone(),
                ccw,
            }));
        }
    }
    out
}

/// The closing steps from a configuration, when a release works there, decided by the
/// cache's kernel.
pub(super) fn release(
    task: &Task,
    memo: &MotionCache,
    c: &Config,
) -> Result<Option<Vec<Step>>, PlanError> {
    let (_, cs) = memo.outcome(c)?;
    let goal = task.goal_edge;
    let (part, mu1, kernel) = (&task.part, &task.friction[0], memo.kernel());
    let mode = if cs.first() == Some(&ContactKind::Edge(goal)) {
        match edge_rest_by(kernel, part, goal, &c.phi[0], mu1) {
            Some(EdgeRest::Rests) => ReleaseMode::Careful,
            _ => return Ok(None),
        }
    } else {
        match gravity_release_by(kernel, part, &c.theta, &c.phi[0], mu1, goal) {
            Ok(pivot) => ReleaseMode::Gravity { pivot },
            Err(ReleaseFailure::Scene(e)) => return Err(Rejection::Malformed(e.to_string()).into()),
            Err(_) => return Ok(None),
        }
    };
    if c.phi[0] == horizontal() {
        return Ok(Some(vec![Step::Release {
            at: c.clone(),
            mode,
        }]));
    }
    let tilt_back = Step::TiltBack {
        from: c.phi[0].clone(),
    };
    // A careful release lets go on a horizontal palm 1: palm 2 rides along during the tilt
    // back, so the part keeps its full tipping margin when it is left alone. A gravity
    // release must let go where the fall was planned.
    Ok(Some(match (mode, tilted_back(c)) {
        (ReleaseMode::Careful, Some(level)) => vec![tilt_back, Step::Release { at: level, mode }],
        _ => vec![
            Step::Release {
                at: c.clone(),
                mode,
            },
            tilt_back,
        ],
    }))
}
