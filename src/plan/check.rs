//! The check of a whole plan: every step replayed from its exact data alone, its mechanics
//! (rest, slide, catch, certified motions, TURNs, release) and then its geometry (where
//! everything is), in order, naming the first step that fails.

use num_rational::BigRational;

use super::config::{horizontal, resting_orientation, tilted_back};
use super::margin::{keeps_margin, pessimistic};
use super::motion::{check, Config, MotionCache, Rejection};
use super::pickup::push_holds;
use super::step::{Plan, ReleaseMode, Step};
use super::turn::turn_end;
use super::world::{Kinematics, State};
use crate::algebra::to_f64 as f;
use crate::algebra::{Angle, KernelChoice};
use crate::mechanics::{edge_rest, gravity_release, ContactKind, EdgeRest, SlipDir, StaticLabel};
use crate::task::Task;

/// The contacts at a two-palm configuration.
pub(crate) fn contacts(
    task: &Task,
    c: &Config,
) -> Result<(StaticLabel, Vec<ContactKind>), Rejection> {
    MotionCache::new(task).outcome(c)
}

/// The direction of a slip of `by_mm` along a palm's tangent.
pub(crate) fn slip_of(by_mm: f64) -> SlipDir {
    if by_mm > 0.0 {
        SlipDir::Plus
    } else {
        SlipDir::Minus
    }
}

/// Why a plan fails the check.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("step {step} ({name}): {reason}")]
pub struct PlanRejection {
    /// The failing step (0-based).
    pub step: usize,
    /// Its name.
    pub name: &'static str,
    /// Why.
    pub reason: String,
}

/// Replays a plan from its exact data alone: the start rests, the TILT slides the part and
/// the catch holds it, every motion's certificate is valid and each motion starts where the
/// last ended, the release works, and the part ends on the goal edge on a horizontal palm 1.
pub fn check_plan(task: &Task, plan: &Plan) -> Result<(), PlanRejection> {
    let given = task;
    let mu1_high = &task.friction[0] * &task.margins.friction_factor;
    let margin = f(&task.margins.boundary_deg);
    let task = &pessimistic(task);
    let part = &task.part;
    let mu1 = &task.friction[0];
    let mut at: Option<Config> = None;
    let mut released_on: Option<Angle> = None;
    let mut done = false;
    let kin = Kinematics::new(task);
    let mut state: Option<State> = None;
    for (k, step) in plan.steps.iter().enumerate() {
        let fail = |reason: String| PlanRejection {
            step: k,
            name: step.name(),
            reason,
        };
        if done {
            return Err(fail(
                "the plan goes on after palm 1 is back to horizontal".into(),
            ));
        }
        if k == 0 && task.table.is_some() && !matches!(step, Step::Push { .. }) {
            return Err(fail(
                "the part starts on the table: a PUSH must come first".into(),
            ));
        }
        match step {
            Step::Push { at } => {
                if k != 0 {
                    return Err(fail("a PUSH must come first".into()));
                }
                push_holds(given, at, KernelChoice::Exact).map_err(fail)?;
            }
            Step::Tilt { catch } => {
                if k != usize::from(task.table.is_some()) {
                    return Err(fail(
                        "a TILT must come first, or right after the PUSH off a table".into(),
                    ));
                }
                if edge_rest(part, task.start_edge, &horizontal(), mu1) != Some(EdgeRest::Rests) {
                    return Err(fail("the part does not rest on the start edge".into()));
                }
                let tilt = catch.phi[0].checked_add(&Angle::from_tan_half(
                    BigRational::from_integer((-1).into()),
                ));
                let start = resting_orientation(part, task.start_edge);
                if tilt.and_then(|t| start.checked_add(&t)).as_ref() != Some(&catch.theta) {
                    return Err(fail("the part does not turn with palm 1".into()));
                }
                let rest = edge_rest(part, task.start_edge, &catch.phi[0], &mu1_high);
                if rest != Some(EdgeRest::Slides) {
                    return Err(fail(format!("tilted, the part does not slide: {rest:?}")));
                }
                let (label, cs) = contacts(task, catch).map_err(|e| fail(e.to_string()))?;
                if cs.first() != Some(&ContactKind::Edge(task.start_edge)) {
                    return Err(fail(format!("palm 1 touches {cs:?} after the catch")));
                }
                if !matches!(label, StaticLabel::Equilibrium(_)) {
                    return Err(fail("the catch does not hold the part".into()));
                }
                at = Some(catch.clone());
            }
            Step::Move {
                motion,
                certificate,
            } => {
                if at.as_ref() != Some(&motion.start) {
                    return Err(fail(
                        "the motion does not start where the last step ended".into(),
                    ));
                }
                check(task, motion, certificate).map_err(|e| fail(e.to_string()))?;
                let keeps = keeps_margin(task, &motion.end(), margin, KernelChoice::Exact);
                if !keeps.map_err(|e| fail(e.to_string()))? {
                    return Err(fail(format!(
                        "the end is closer than {margin}° to a label boundary"
                    )));
                }
                at = Some(motion.end());
            }
            Step::Turn { from, to, ccw } => {
                if at.as_ref() != Some(from) {
                    return Err(fail(
                        "the turn does not start where the last step ended".into(),
                    ));
                }
                let end = turn_end(&MotionCache::new(task), from, to, *ccw)
                    .map_err(|e| fail(e.to_string()))?
                    .ok_or_else(|| {
                        fail(
                            "the turn is not less than a half turn the stated way, or the part \
                             is not held at both ends with the same contacts"
                                .into(),
                        )
                    })?;
                let keeps = keeps_margin(task, &end, margin, KernelChoice::Exact);
                if !keeps.map_err(|e| fail(e.to_string()))? {
                    return Err(fail(format!(
                        "the end is closer than {margin}° to a label boundary"
                    )));
                }
                at = Some(end);
            }
            Step::Slide {
                palm,
                at: here,
                by_mm,
                ..
            } => {
                if at.as_ref() != Some(here) {
                    return Err(fail("the slide is not where the last step ended".into()));
                }
                let (label, _) = contacts(task, here).map_err(|e| fail(e.to_string()))?;
                let dir = slip_of(*by_mm);
                match label {
                    StaticLabel::Equilibrium(bits) if *palm < 2 && bits.allows(*palm, dir) => {}
                    _ => {
                        return Err(fail(format!(
                            "the label {} does not let the part slip {} on palm {}",
                            label.letter(),
                            dir.symbol(),
                            palm + 1
                        )))
                    }
                }
            }
            Step::Release { at: here, mode } => {
                if at.as_ref() != Some(here) {
                    return Err(fail("the release is not where the last step ended".into()));
                }
                let goal = task.goal_edge;
                match mode {
                    ReleaseMode::Careful => {
                        let (_, cs) = contacts(task, here).map_err(|e| fail(e.to_string()))?;
                        if cs.first() != Some(&ContactKind::Edge(goal)) {
                            return Err(fail(format!("palm 1 touches {cs:?}, not the goal edge")));
                        }
                        let rest = edge_rest(part, goal, &here.phi[0], mu1);
                        if rest != Some(EdgeRest::Rests) {
                            return Err(fail(format!("alone on palm 1 the part {rest:?}")));
                        }
                    }
                    ReleaseMode::Gravity { pivot } => {
                        let got = gravity_release(part, &here.theta, &here.phi[0], mu1, goal)
                            .map_err(|e| fail(e.to_string()))?;
                        if got != *pivot {
                            return Err(fail(format!("the pivot is vertex {got}, not {pivot}")));
                        }
                    }
                }
                released_on = Some(here.phi[0].clone());
                done = here.phi[0] == horizontal();
                at = None;
            }
            Step::TiltBack { from } => {
                // With palm 2 still holding, it rides along; otherwise palm 1 carries the part
                // alone from where it let go.
                let riding = at.as_ref().map(|c| (c, &c.phi[0]));
                let start = riding.map(|(_, phi)| phi).or(released_on.as_ref());
                if start != Some(from) {
                    return Err(fail(
                        "palm 1 does not tilt back from where the last step ended".into(),
                    ));
                }
                if let Some((c, _)) = riding {
                    let (_, cs) = contacts(task, c).map_err(|e| fail(e.to_string()))?;
                    if cs.first() != Some(&ContactKind::Edge(task.goal_edge)) {
                        return Err(fail(format!("palm 1 touches {cs:?}, not the goal edge")));
                    }
                }
                // Resting at both ends suffices: between them the weight turns monotonically in
                // the part's frame, so its line sweeps the edge monotonically and the friction
                // demand stays below the larger end's.
                for phi in [from.clone(), horizontal()] {
                    let rest = edge_rest(part, task.goal_edge, &phi, mu1);
                    if rest != Some(EdgeRest::Rests) {
                        return Err(fail(format!(
                            "at φ₁ = {:.3}° the part {rest:?}",
                            phi.to_degrees()
                        )));
                    }
                }
                match riding {
                    Some((c, _)) => {
                        at = Some(tilted_back(c).ok_or_else(|| {
                            fail("the tilt back has no rational tan-half".into())
                        })?);
                    }
                    None => done = true,
                }
            }
        }
        // Where everything is: the geometric checks of every step, after its mechanics.
        state = Some(
            kin.replay_nth(state.as_ref(), &plan.steps, k, plan.catch_gap_mm)
                .map_err(|e| fail(e.to_string()))?
                .1,
        );
    }
    if !done {
        return Err(PlanRejection {
            step: plan.steps.len(),
            name: "END",
            reason: "the plan does not end with the part on the goal edge on a horizontal palm 1"
                .into(),
        });
    }
    Ok(())
}
