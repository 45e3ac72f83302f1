//! The search's robustness checks beyond a single certificate: configurations sampled inside
//! each motion, the friction corners a SLIDE's slip must survive, and the widened, lower
//! friction arc a TURN must hold on.

use num_rational::BigRational;
use num_traits::Signed;

use crate::algebra::Angle;
use crate::mechanics::StaticLabel;
use crate::plan::held_alike;
use crate::plan::slip_of;
use crate::plan::Step;
use crate::plan::{turned, ANGLE_TOLERANCE_DEG};
use crate::plan::{Config, MotionCache, Rejection};
use crate::task::Task;

/// `count` configurations inside a REGRIP, ROTATE or TURN, evenly spaced along its sweep,
/// each at the angle with the shortest dyadic tan-half within 0.01° of its place (none for
/// other steps). A turn of exactly a half turn, which no motion makes, has none.
pub(super) fn inside_samples(step: &Step, count: usize) -> Vec<Config> {
    let sweep = |from: f64, to: f64, ccw: bool| {
        let d = if ccw {
            (to - from).rem_euclid(360.0)
        } else {
            -(from - to).rem_euclid(360.0)
        };
        (1..=count).map(move |i| {
            let deg = from + d * i as f64 / (count + 1) as f64;
            Angle::dyadic_near_degrees(deg, ANGLE_TOLERANCE_DEG)
        })
    };
    match step {
        Step::Move { motion, .. } => sweep(
            motion.from().to_degrees(),
            motion.to.to_degrees(),
            motion.ccw,
        )
        .map(|x| motion.at(&x))
        .collect(),
        Step::Turn { from, to, ccw } => sweep(from.theta.to_degrees(), to.to_degrees(), *ccw)
            .filter_map(|x| turned(from, &x, *ccw))
            .collect(),
        _ => Vec::new(),
    }
}

/// How a friction margin scales one palm's friction coefficient.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Scale {
    /// Multiplied by the factor.
    Times,
    /// Divided by the factor.
    Over,
}

/// The task with palm `i`'s friction coefficient multiplied or divided, as `scales[i]` says, by
/// `factor`: the exact value of the f64 option, and the product or quotient exact, so that no
/// reciprocal is rounded. A factor that is not finite or not positive leaves the task as it is
/// (the options' validation refuses it before any search).
pub(super) fn friction_scaled(task: &Task, factor: f64, scales: [Scale; 2]) -> Task {
    let mut t = task.clone();
    let Some(f) = BigRational::from_float(factor).filter(|f| f.is_positive()) else {
        return t;
    };
    for (mu, scale) in t.friction.iter_mut().zip(scales) {
        *mu = match scale {
            Scale::Times => &*mu * &f,
            Scale::Over => &*mu / &f,
        };
    }
    t
}

/// The tasks at the corners of a SLIDE's friction margin `f`, for a slip on palm 0 and for
/// one on palm 1: the slipping palm's friction times `f` and divided by it, the other's
/// divided by it (the second corner is the same for both palms).
pub(super) fn slide_corner_tasks(task: &Task, f: f64) -> [Task; 3] {
    use Scale::{Over, Times};
    [
        friction_scaled(task, f, [Times, Over]),
        friction_scaled(task, f, [Over, Over]),
        friction_scaled(task, f, [Over, Times]),
    ]
}

/// Whether a SLIDE's slip stays possible at the corners of its friction margin: `corners`
/// decide at [`slide_corner_tasks`].
pub(super) fn slide_keeps_margin(
    corners: &[MotionCache; 3],
    step: &Step,
) -> Result<bool, Rejection> {
    let Step::Slide {
        palm, at, by_mm, ..
    } = step
    else {
        return Ok(true);
    };
    let slip = slip_of(*by_mm);
    for memo in [&corners[2 * palm], &corners[1]] {
        match memo.outcome(at)?.0 {
            StaticLabel::Equilibrium(bits) if bits.allows(*palm, slip) => {}
            _ => return Ok(false),
        }
    }
    Ok(true)
}

/// The check of a [`TurnMargin`]: the widening angle and a cache deciding outcomes at the
/// margin's lowered friction.
pub(super) struct TurnCheck<'a> {
    /// The margin as an exact angle (a dyadic tan-half near it), or `None` for no widening.
    pub(super) widen: Option<Angle>,
    /// Decides at the lowered friction.
    pub(super) memo: &'a MotionCache<'a>,
}

impl TurnCheck<'_> {
    /// Whether the TURN from `from` to `end` (the `ccw` way) keeps the margin: gravity's arc,
    /// widened at both ends and still less than a half turn, holds the part at the lowered
    /// friction with `from`'s contacts.
    pub(super) fn keeps(&self, from: &Config, end: &Config, ccw: bool) -> Result<bool, Rejection> {
        let (back, ahead) = match &self.widen {
            None => (Some(from.clone()), Some(end.clone())),
            Some(m) => {
                let minus = m.checked_neg().expect("a rational angle negates");
                let (b, a) = if ccw { (&minus, m) } else { (m, &minus) };
                let back = from
                    .theta
                    .checked_add(b)
                    .and_then(|to| turned(from, &to, !ccw));
                let ahead = end
                    .theta
                    .checked_add(a)
                    .and_then(|to| turned(end, &to, ccw));
                (back, ahead)
            }
        };
        let (Some(back), Some(ahead)) = (back, ahead) else {
            return Ok(false);
        };
        if self.widen.is_some() && turned(&back, &ahead.theta, ccw).is_none() {
            return Ok(false);
        }
        Ok(held_alike(self.memo, &back, &ahead)?
            && self.memo.outcome(&back)?.1 == self.memo.outcome(from)?.1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::{turned, MotionKind, Plan, PlanFile};

    /// A committed plan (`tests/plans/NAME`) and its task.
    fn committed(name: &str) -> (Task, Plan) {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("tests/plans")
            .join(name);
        PlanFile::load(&path).unwrap().check().unwrap()
    }

    #[test]
    fn friction_margins_scale_exactly() {
        // μ·F then μ/F is μ again, exactly: the factor is never rounded through 1/F in f64.
        let (task, _) = committed("figure3_robust.plan.json");
        for f in [1.1, 1.2, 1.5, 2.0] {
            let up = friction_scaled(&task, f, [Scale::Times, Scale::Over]);
            let back = friction_scaled(&up, f, [Scale::Over, Scale::Times]);
            assert_eq!(back.friction, task.friction, "F = {f}");
            let exact = BigRational::from_float(f).unwrap();
            assert_eq!(up.friction[0], &task.friction[0] * &exact);
            assert_eq!(up.friction[1], &task.friction[1] / &exact);
        }
    }

    /// Whether each TURN of `plan` keeps the margin of `deg` degrees at friction / `factor`.
    fn turns_keep(task: &Task, plan: &Plan, deg: f64, factor: f64) -> Vec<bool> {
        let lowered = friction_scaled(task, factor, [Scale::Over; 2]);
        let memo = MotionCache::new(&lowered);
        let check = TurnCheck {
            widen: (deg > 0.0).then(|| Angle::dyadic_near_degrees(deg, ANGLE_TOLERANCE_DEG)),
            memo: &memo,
        };
        plan.steps
            .iter()
            .filter_map(|s| match s {
                Step::Turn { from, to, ccw } => {
                    let end = turned(from, to, *ccw).unwrap();
                    Some(check.keeps(from, &end, *ccw).unwrap())
                }
                _ => None,
            })
            .collect()
    }

    /// Whether each SLIDE of `plan` keeps the friction margin `factor`.
    fn slides_keep(task: &Task, plan: &Plan, factor: f64) -> Vec<bool> {
        let tasks = slide_corner_tasks(task, factor);
        let corners = tasks.each_ref().map(MotionCache::new);
        plan.steps
            .iter()
            .filter(|s| matches!(s, Step::Slide { .. }))
            .map(|s| slide_keeps_margin(&corners, s).unwrap())
            .collect()
    }

    #[test]
    fn a_turn_margin_widens_gravitys_arc_and_lowers_friction() {
        // The plan of `--turns --unambiguous` without margins: its third TURN, −30° to 70°
        // on the block's diagonal corners, ends within 5° of where the grasp lets go, and the
        // engine drops the part there in 14 of 100 perturbed trials.
        let (task, plan) = committed("figure3_turns.plan.json");
        assert_eq!(turns_keep(&task, &plan, 0.0, 1.0), [true; 4]);
        assert_eq!(turns_keep(&task, &plan, 2.0, 1.05), [true; 4]);
        assert_eq!(
            turns_keep(&task, &plan, 5.0, 1.0),
            [true, true, false, true]
        );
        assert_eq!(
            turns_keep(&task, &plan, 0.0, 1.2),
            [true, true, false, true]
        );
        // The plan found with margins 5° and 1.1 keeps more than it was asked for.
        let (task, plan) = committed("figure3_robust.plan.json");
        assert_eq!(turns_keep(&task, &plan, 10.0, 1.1), [true; 6]);
        assert_eq!(turns_keep(&task, &plan, 5.0, 1.2), [true; 6]);
        assert!(!turns_keep(&task, &plan, 20.0, 1.0)[3]);
    }

    #[test]
    fn inside_samples_lie_strictly_inside_each_motion() {
        let (_, plan) = committed("figure3_robust.plan.json");
        let mut seen = (0, 0);
        for step in &plan.steps {
            let inside = inside_samples(step, 3);
            match step {
                Step::Move { motion, .. } => {
                    seen.0 += 1;
                    assert_eq!(inside.len(), 3);
                    for c in &inside {
                        // Only the moving coordinate moves, and it lies strictly between.
                        let x = match motion.kind {
                            MotionKind::Regrip { palm } => &c.phi[palm],
                            MotionKind::Rotate => &c.theta,
                        };
                        assert_eq!(&motion.at(x), c);
                        let (a, b) = (motion.from(), &motion.to);
                        let between = if motion.ccw {
                            x.is_strictly_between_ccw(a, b)
                        } else {
                            x.is_strictly_between_ccw(b, a)
                        };
                        assert!(between, "{x:?} outside {a:?}..{b:?}");
                    }
                }
                Step::Turn { from, to, ccw } => {
                    seen.1 += 1;
                    assert_eq!(inside.len(), 3);
                    for c in &inside {
                        assert_eq!(turned(from, &c.theta, *ccw).as_ref(), Some(c));
                        assert_eq!(turned(c, to, *ccw), turned(from, to, *ccw));
                    }
                }
                _ => assert!(inside.is_empty()),
            }
            assert!(inside_samples(step, 0).is_empty());
        }
        assert!(seen.0 >= 2 && seen.1 >= 4, "{seen:?}");
    }

    #[test]
    fn a_slide_margin_asks_for_the_slip_at_the_friction_corners() {
        let (task, plan) = committed("figure3_robust.plan.json");
        assert_eq!(slides_keep(&task, &plan, 1.0), [true]);
        assert_eq!(slides_keep(&task, &plan, 1.2), [true]);
        assert_eq!(slides_keep(&task, &plan, 1.5), [true]);
        assert_eq!(slides_keep(&task, &plan, 1.8), [false]);
    }
}
