//! The best-first search over exact configurations: primitives so far plus a weighted guess
//! of those still needed, one entry per region, each step judged before it is built on, and
//! the plan checked from its exact data before it is returned ([`plan_judged`]).

use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashSet};

use super::catch::{catch_angles, caught, planner_stack, steps_to, tilt_start};
use super::events::SliceStack;
use super::margin::{
    friction_scaled, inside_samples, slide_corner_tasks, slide_keeps_margin, Scale, TurnCheck,
};
use super::no_plan::{CatchMisses, PlanError};
use super::node::Node;
use super::options::{over_budget, PlanOptions, Workspace};
use super::pickup::pushes;
use super::preplan::Frictionless;
use super::release::{landing_angles, release};
use super::slide::{slide_to, slides};
use super::successors::{turns, Here, MotionsFrom};
use crate::algebra::to_f64 as f;
use crate::algebra::Angle;
use crate::mechanics::Scene;
use crate::plan::{keeps_margin, pessimistic};
use crate::plan::{resting_orientation, ANGLE_TOLERANCE_DEG};
use crate::plan::{AcceptAll, Lineage, StepJudge};
use crate::plan::{Config, MotionCache, Rejection};
use crate::plan::{Kinematics, Sample, State, Violation};
use crate::plan::{Plan, SearchStats, Step};
use crate::task::Task;

/// Replays steps from a state, one after another.
pub(super) fn replay_all(
    kin: &Kinematics,
    from: &State,
    steps: &[Step],
) -> Result<State, Violation> {
    let mut s = *from;
    for step in steps {
        s = kin.replay_end(&s, step)?;
    }
    Ok(s)
}

/// Replays a motion from a node; when a contact would run off its palm, tries sliding that
/// palm back under its contact first.
pub(super) fn placed(
    task: &Task,
    memo: &MotionCache,
    kin: &Kinematics,
    node: &Node,
    step: Step,
) -> Option<(Vec<Step>, State)> {
    match kin.replay_end(&node.state, &step) {
        Ok(end) => Some((vec![step], end)),
        Err(Violation::OffPalm { palm, .. }) => {
            let Some(slide) = slide_to(task, memo, kin, node, palm, 0.0, false) else {
                tracing::trace!(%step, "candidate refused: a contact leaves palm {} and no SLIDE brings it back", palm + 1);
                return None;
            };
            let steps = vec![slide, step];
            match replay_all(kin, &node.state, &steps) {
                Ok(end) => Some((steps, end)),
                Err(e) => {
                    tracing::trace!(step = %steps[1], "candidate refused after a SLIDE back onto palm {}: {e}", palm + 1);
                    None
                }
            }
        }
        Err(e) => {
            tracing::trace!(%step, "candidate refused: {e}");
            None
        }
    }
}

/// The samples of `steps` from `from` (the TILT from the start when `from` is `None`), with
/// each step's last sample index.
pub(super) fn samples_of(
    kin: &Kinematics,
    from: Option<&State>,
    steps: &[Step],
    gap_mm: f64,
) -> Option<(Vec<Sample>, Vec<usize>)> {
    kin.replay_steps(from, steps, gap_mm).ok()
}

/// Plans a task by statics and geometry alone: [`plan_judged`] with [`AcceptAll`].
pub fn plan(task: &Task, options: &PlanOptions) -> Result<Plan, PlanError> {
    plan_judged(task, options, &AcceptAll)
}

/// Plans a task, asking `judge` about every step before it builds on it.
///
/// The task's margins make the plan robust. With friction factor F, every equilibrium is
/// certified with friction μ/F (what holds with less friction holds with more), the TILT must
/// slide the part even with μ₁·F, and there are no SLIDEs (a slip would need certifying at
/// the highest friction too). With a boundary margin X > 0, every configuration the search
/// reaches on vertex contacts keeps its label and contacts for X degrees either way along each
/// of θ, φ₁ and φ₂ ([`keeps_margin`]).
///
/// It searches twice at most. The first search turns a palm only while the other touches one
/// vertex; when it explores everything its motions reach without a plan, a second search also
/// turns palm 2 (or palm 1) while the other lies flush on an edge. Such a turn holds the part
/// at three points, a grip whose forces the commanded motion leaves more indeterminate than a
/// two-point one, and in the physics engine the plans built on it execute worse (the Figure 3
/// task's plan of the first search runs nominally; one with these turns is lost at its third
/// step). So they are used only where nothing else plans. Both searches share the budgets, and
/// the answer's statistics count both.
pub fn plan_judged(
    task: &Task,
    options: &PlanOptions,
    judge: &dyn StepJudge,
) -> Result<Plan, PlanError> {
    let _span = tracing::info_span!("plan", task = %task.name).entered();
    let started = std::time::Instant::now();
    let first = match search(task, options, judge, started, false) {
        Err(PlanError::NotFound {
            stats,
            exhausted: true,
        }) => stats,
        other => return other,
    };
    tracing::info!(
        "no plan with two-point grips alone: searching again with REGRIPs beside a flush palm"
    );
    // What the answer reports is both searches' work.
    match search(task, options, judge, started, true) {
        Ok(mut plan) => {
            plan.stats = first.then(&plan.stats);
            Ok(plan)
        }
        Err(PlanError::NotFound { stats, exhausted }) => Err(PlanError::NotFound {
            stats: first.then(&stats),
            exhausted,
        }),
        Err(PlanError::OverBudget { stats, limit }) => Err(PlanError::OverBudget {
            stats: first.then(&stats),
            limit,
        }),
        Err(other) => Err(other),
    }
}

/// One best-first search of [`plan_judged`], its budgets counted from `started`;
/// `beside_flush` lets a palm turn while the other lies flush on an edge.
fn search(
    task: &Task,
    options: &PlanOptions,
    judge: &dyn StepJudge,
    started: std::time::Instant,
    beside_flush: bool,
) -> Result<Plan, PlanError> {
    options.validate()?;
    let (theta_c, phi1_t) = tilt_start(task, options.kernel)?;
    let pushes = pushes(task, options.kernel)?;
    let task = &pessimistic(task);
    let part = &task.part;
    let stack = planner_stack(task, &theta_c, options);
    let kin = Kinematics::new(task);
    let mut stats = SearchStats {
        searches: 1,
        slices: stack.len(),
        closest_deg: 180.0,
        ..SearchStats::default()
    };
    let mut nodes: Vec<Node> = Vec::new();
    let mut seen: HashSet<String> = HashSet::new();
    // The search's configurations, and the lines its motions run along, recur: every exact
    // answer about them is found once.
    let memo = MotionCache::with_kernel(task, options.kernel);
    let turn_task = friction_scaled(task, options.turn_margin.friction_factor, [Scale::Over; 2]);
    let corner_tasks = slide_corner_tasks(task, options.slide_friction_factor);
    let corners = corner_tasks
        .each_ref()
        .map(|t| MotionCache::with_kernel(t, options.kernel));
    let turn_memo = MotionCache::with_kernel(&turn_task, options.kernel);
    let turn_check = (!options.turn_margin.is_none()).then(|| TurnCheck {
        widen: (options.turn_margin.deg > 0.0)
            .then(|| Angle::dyadic_near_degrees(options.turn_margin.deg, ANGLE_TOLERANCE_DEG)),
        memo: &turn_memo,
    });
    let landing = landing_angles(task, options.kernel);
    let margin = f(&task.margins.boundary_deg);
    // Best first: primitives so far plus a guess of those still needed , ties
    // in order of discovery.
    let mut queue: BinaryHeap<Reverse<(u64, usize)>> = BinaryHeap::new();
    let goal_deg = resting_orientation(part, task.goal_edge).to_degrees();
    let left = |c: &Config| {
        let turn = (c.theta.to_degrees() - goal_deg).rem_euclid(360.0);
        turn.min(360.0 - turn)
    };
    let pre = options.frictionless_preplan.then(|| {
        let pre = Frictionless::new(task, &stack.thetas);
        tracing::debug!(
            states = pre.reaching(),
            "the frictionless pre-planner reaches the goal from these (slice, contacts) states"
        );
        pre
    });
    let priority = |cost: f64, c: &Config| -> Result<u64, PlanError> {
        let guess = match &pre {
            None => options.heuristic_weight * 1000.0 * left(c) / 30.0,
            Some(pre) => {
                let still = frictionless_estimate(pre, &stack, &memo, c)?;
                let still = still.unwrap_or(left(c) / 30.0 + NO_FRICTIONLESS_PLAN);
                options.heuristic_weight * 1000.0 * still
            }
        };
        Ok((cost * 1000.0 + guess) as u64)
    };
    let cost_of = |steps: &[Step]| -> f64 {
        steps
            .iter()
            .map(|s| match s {
                Step::Slide { .. } => options.slide_cost,
                _ => 1.0,
            })
            .sum()
    };

    let space = Workspace::new(options);
    let mut motions_from = MotionsFrom::default();
    let mut misses = CatchMisses::new(task, options.catch_gap_mm);
    for phi2 in catch_angles(&phi1_t) {
        misses.tried += 1;
        if !space.contains(0, &phi1_t) || !space.contains(1, &phi2) {
            misses.outside_window += 1;
            continue;
        }
        let catch = Config {
            theta: theta_c.clone(),
            phi: [phi1_t.clone(), phi2],
        };
        let state = match caught(task, &memo, &kin, &catch, options.catch_gap_mm)? {
            Ok(state) => state,
            Err(miss) => {
                misses.note(miss);
                continue;
            }
        };
        let Some(steps) = steps_to(&kin, pushes.as_deref(), &catch, options.catch_gap_mm) else {
            misses.no_pickup += 1;
            continue;
        };
        stats.catches += 1;
        let key = node_key(&stack, &memo, &kin, options, &catch, &state)?;
        if !seen.insert(key.clone()) {
            continue;
        }
        queue.push(Reverse((priority(1.0, &catch)?, nodes.len())));
        nodes.push(Node {
            key,
            cost: 1.0,
            config: catch.clone(),
            state,
            parent: None,
            steps,
        });
    }
    tracing::debug!(
        slices = stats.slices,
        catches = stats.catches,
        "the TILT's catches are the search's roots"
    );
    if nodes.is_empty() {
        return Err(PlanError::NoCatch(misses));
    }

    // Asks the judge about steps from a state (or the start), lazily: only for what the search
    // is about to build on.
    let judged = |stats: &mut SearchStats, at: Lineage, from: Option<&State>, steps: &[Step]| {
        if !judge.wants(steps) {
            return true;
        }
        let Some((samples, ends)) = samples_of(&kin, from, steps, options.catch_gap_mm) else {
            return false;
        };
        stats.judged += steps.len();
        let ok = judge.accepts_at(at, steps, &samples, &ends);
        if !ok {
            stats.rejected += steps.len();
            tracing::debug!(
                steps = steps.len(),
                first = steps.first().map(Step::name),
                "the judge rejected candidate steps"
            );
        }
        ok
    };
    while let Some(Reverse((_, at))) = queue.pop() {
        if options.unambiguous && nodes[at].parent.is_some() {
            let inside = nodes[at]
                .steps
                .iter()
                .flat_map(|s| inside_samples(s, options.unambiguous_samples));
            let mut ambiguous = false;
            for c in std::iter::once(nodes[at].config.clone()).chain(inside) {
                let scene =
                    Scene::two_palms(task, c.theta.clone(), c.phi[0].clone(), c.phi[1].clone())
                        .map_err(|e| Rejection::Malformed(e.to_string()))?;
                if !scene.stays_unambiguously_by(options.kernel) {
                    ambiguous = true;
                    break;
                }
            }
            if ambiguous {
                stats.ambiguous += 1;
                seen.remove(&nodes[at].key);
                continue;
            }
        }
        let parent = nodes[at].parent.map(|p| nodes[p].state);
        let lineage = Lineage {
            from: nodes[at].parent,
            to: Some(at),
        };
        if !judged(&mut stats, lineage, parent.as_ref(), &nodes[at].steps) {
            // Another way into the same region may still work.
            seen.remove(&nodes[at].key);
            continue;
        }
        if let Some(end) = release(task, &memo, &nodes[at].config)? {
            if replay_all(&kin, &nodes[at].state, &end).is_ok()
                && judged(
                    &mut stats,
                    Lineage {
                        from: Some(at),
                        to: None,
                    },
                    Some(&nodes[at].state),
                    &end,
                )
            {
                let mut chain = vec![end];
                let mut i = Some(at);
                while let Some(k) = i {
                    chain.push(nodes[k].steps.clone());
                    i = nodes[k].parent;
                }
                stats.reached = nodes.len();
                tracing::info!(
                    expanded = stats.expanded,
                    reached = stats.reached,
                    certified = stats.certified,
                    "a plan reaches the goal edge"
                );
                return Ok(Plan {
                    steps: chain.into_iter().rev().flatten().collect(),
                    catch_gap_mm: options.catch_gap_mm,
                    kernel: options.kernel,
                    stats,
                });
            }
        }
        if stats.expanded >= options.max_expansions {
            stats.reached = nodes.len();
            return Err(PlanError::NotFound {
                stats,
                exhausted: false,
            });
        }
        if let Some(limit) = over_budget(options, started, stats.expanded) {
            stats.reached = nodes.len();
            return Err(PlanError::OverBudget { stats, limit });
        }
        stats.expanded += 1;
        let config = nodes[at].config.clone();
        stats.closest_deg = stats.closest_deg.min(left(&config));
        tracing::trace!(
            expanded = stats.expanded,
            cost = nodes[at].cost,
            theta_deg = config.theta.to_degrees(),
            turn_left_deg = left(&config),
            queued = queue.len(),
            "expanding a configuration"
        );
        let mut next: Vec<(Config, Vec<Step>, State)> = Vec::new();
        let here = Here {
            stack: &stack,
            space: &space,
            memo: &memo,
            landing: &landing,
            beside_flush,
        };
        for (motion, certificate) in motions_from.get(task, &here, &config, &mut stats)? {
            let end = motion.end();
            let step = Step::Move {
                motion,
                certificate: Box::new(certificate),
            };
            if let Some((steps, state)) = placed(task, &memo, &kin, &nodes[at], step) {
                next.push((end, steps, state));
            }
        }
        if let Ok((label, _)) = memo.outcome(&config) {
            let node = &nodes[at];
            for step in slides(task, &kin, &node.state, &config, label) {
                if options.slide_friction_factor != 1.0 && !slide_keeps_margin(&corners, &step)? {
                    continue;
                }
                if let Ok(state) = replay_all(&kin, &node.state, std::slice::from_ref(&step)) {
                    next.push((config.clone(), vec![step], state));
                }
            }
        }
        if options.turns {
            let node = &nodes[at];
            for (end, step) in turns(&memo, turn_check.as_ref(), &stack, &space, &config)? {
                if let Ok(state) = replay_all(&kin, &node.state, std::slice::from_ref(&step)) {
                    next.push((end, vec![step], state));
                }
            }
        }
        for (end, steps, state) in next {
            let key = node_key(&stack, &memo, &kin, options, &end, &state)?;
            if seen.contains(&key) {
                continue;
            }
            if !keeps_margin(task, &end, margin, options.kernel)? {
                tracing::trace!(
                    theta_deg = end.theta.to_degrees(),
                    "candidate refused: its end is within {margin}° of a label boundary"
                );
                continue;
            }
            seen.insert(key.clone());
            let cost = nodes[at].cost + cost_of(&steps);
            queue.push(Reverse((priority(cost, &end)?, nodes.len())));
            nodes.push(Node {
                key,
                cost,
                config: end,
                state,
                parent: Some(at),
                steps,
            });
        }
    }
    stats.reached = nodes.len();
    tracing::info!(
        expanded = stats.expanded,
        closest_deg = stats.closest_deg,
        "the search space is exhausted"
    );
    Err(PlanError::NotFound {
        stats,
        exhausted: true,
    })
}

/// What the frictionless pre-planner guesses is still to do from a configuration on a slice:
/// the shortest of its plans from the slice with the configuration's contacts (a palm flush on
/// an edge stands for either end of it). `None` when it has none.
pub(super) fn frictionless_estimate(
    pre: &Frictionless,
    stack: &SliceStack,
    memo: &MotionCache,
    c: &Config,
) -> Result<Option<f64>, PlanError> {
    let Some(k) = stack.index_of(&c.theta) else {
        return Ok(None);
    };
    let (_, cs) = memo.outcome(c)?;
    let n = stack.task().part.len();
    let [on1, on2] = match cs.as_slice() {
        [p1, p2] => [p1, p2].map(|contact| contact.vertices(n)),
        _ => return Ok(None),
    };
    Ok(on1
        .iter()
        .flat_map(|&a| on2.iter().filter_map(move |&b| pre.remaining(k, a, b)))
        .min_by(f64::total_cmp))
}

/// What the frictionless pre-planner's guess adds, in primitives, for a configuration from
/// which it has no plan, on top of its remaining turn: friction holds the part in many more
/// places than no friction does, so such a configuration is not hopeless, only less promising.
pub(super) const NO_FRICTIONLESS_PLAN: f64 = 2.0;

/// The search's name for what a configuration stands for: its slice's region (with the
/// contacts, since one region may span several vertex pairs), or the exact configuration when
/// it lies in no region of a slice.
pub(super) fn key_of(
    stack: &SliceStack,
    memo: &MotionCache,
    c: &Config,
) -> Result<String, PlanError> {
    // A slice that fails to decompose only costs the pruning: its configurations stand for
    // themselves.
    if let Some(i) = stack.index_of(&c.theta) {
        if let Some(region) = stack.region_at(i, &c.phi) {
            let (_, cs) = memo.outcome(c)?;
            return Ok(format!("{i}/{region}/{cs:?}"));
        }
    }
    Ok(format!("{} {} {}", c.theta, c.phi[0], c.phi[1]))
}

/// The search's `seen` key of a node: what its configuration stands for ([`key_of`]), where
/// the contacts lie on the palms, and with [`PlanOptions::angle_grain_deg`] the palms' angles
/// in the world, whole turns included, rounded to the grain.
pub(super) fn node_key(
    stack: &SliceStack,
    memo: &MotionCache,
    kin: &Kinematics,
    options: &PlanOptions,
    c: &Config,
    state: &State,
) -> Result<String, PlanError> {
    let mut key = format!("{} @{}", key_of(stack, memo, c)?, kin.placement(state));
    let grain = options.angle_grain_deg;
    if grain > 0.0 {
        for palm in state.frame().palms.iter().flatten() {
            key += &format!(" {}", (palm.phi_deg / grain).round() as i64);
        }
    }
    Ok(key)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::search::TurnMargin;
    use crate::task::Task;

    #[test]
    fn every_option_out_of_range_is_refused_naming_its_field() {
        let d = PlanOptions::default;
        let cases: Vec<(PlanOptions, &str)> = vec![
            (
                PlanOptions {
                    time_budget_s: 0.0,
                    ..d()
                },
                "time_budget_s",
            ),
            (
                PlanOptions {
                    time_budget_s: f64::NAN,
                    ..d()
                },
                "time_budget_s",
            ),
            (
                PlanOptions {
                    catch_gap_mm: -1.0,
                    ..d()
                },
                "catch_gap_mm",
            ),
            (
                PlanOptions {
                    slice_spacing_deg: f64::INFINITY,
                    ..d()
                },
                "slice_spacing_deg",
            ),
            (
                PlanOptions {
                    heuristic_weight: -0.5,
                    ..d()
                },
                "heuristic_weight",
            ),
            (
                PlanOptions {
                    angle_grain_deg: f64::NAN,
                    ..d()
                },
                "angle_grain_deg",
            ),
            (
                PlanOptions {
                    slide_cost: -1.0,
                    ..d()
                },
                "slide_cost",
            ),
            (
                PlanOptions {
                    phi_range_deg: [(0.0, f64::NAN), (0.0, 360.0)],
                    ..d()
                },
                "phi_range_deg",
            ),
            (
                PlanOptions {
                    turn_margin: TurnMargin {
                        deg: 45.0,
                        friction_factor: 1.0,
                    },
                    ..d()
                },
                "turn_margin.deg",
            ),
            (
                PlanOptions {
                    turn_margin: TurnMargin {
                        deg: 0.0,
                        friction_factor: 0.9,
                    },
                    ..d()
                },
                "turn_margin.friction_factor",
            ),
            (
                PlanOptions {
                    slide_friction_factor: 2.5,
                    ..d()
                },
                "slide_friction_factor",
            ),
        ];
        let task = Task::load("fixtures/figure3.json".as_ref()).unwrap();
        for (options, field) in cases {
            match options.validate() {
                Err(PlanError::BadOption { field: f, .. }) => assert_eq!(f, field),
                other => panic!("{field}: {other:?}"),
            }
            // The planner refuses them before it starts.
            assert!(matches!(
                plan(&task, &options),
                Err(PlanError::BadOption { .. })
            ));
        }
        assert!(d().validate().is_ok());
    }
}
