//! The grid-sampling baseline: the planner a numeric roboticist would write.
//!
//! Each slice of the exact planner's stack (the same orientations θ) is sampled on an N×N grid
//! of palm angles (φ₁, φ₂), each grid point labelled once, lazily, by the plain f64 kernel
//! ([`F64Kernel`]). A grid point is *allowed* when f64 says the palms hold the part there on two
//! distinct vertices (a flush edge counts too). Grid neighbours are joined by the motions the
//! exact planner makes: a REGRIP of palm 1 or palm 2 by one grid step, and a ROTATE at fixed
//! palm angles to the next or previous slice. A numeric planner trusts an edge when both ends
//! are allowed (and, for a ROTATE, touch the same vertices at both ends, since a rotation pivots
//! on its contacts); nothing is checked in between. That is the bet this baseline makes and the
//! exact checker judges.
//!
//! It starts and ends as the exact planner does, through the planner's public entry points: the
//! TILT's catches that the exact planner accepts ([`planner_start`]; f64 refuses them, since it
//! misses palm 1's flush contact, and [`GridStats`] counts that), joined to the nearest grid
//! points by a REGRIP of palm 1 and then of palm 2; at every expanded grid point, the exact
//! planner's release test ([`closing_steps`]), there and at the end of each of the exact
//! planner's moves towards a release ([`release_moves`]), each move trusted on its ends. The contacts' places on the palms are
//! replayed with the planner's [`Kinematics`], so a grid plan keeps its contacts on the palms.
//!
//! The search is best-first on palm and part travel (degrees) plus a weight times the part's
//! remaining turn to the goal orientation. The plan's runs of equal grid steps (one palm turning
//! the same way, or the part rotating the same way) are merged into single motions, as a numeric
//! planner would execute them; [`judge`] then hands every motion to the exact certifier and the
//! whole plan to [`check_plan`].

use std::cell::RefCell;
use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashMap, HashSet};

use serde::Serialize;

use crate::algebra::{Angle, F64Kernel, KernelChoice};
use crate::compare::CheckFailure;
use crate::mechanics::{ContactKind, Scene, StaticLabel};
use crate::plan::{
    certify, check_plan, resting_orientation, Certificate, Config, Kinematics, Motion, MotionKind,
    Piece, Plan, Rejection, SearchStats, State, Step,
};
use crate::search::{
    closing_steps, landing_angles, planner_start, release_moves, slides, PlanError, PlanOptions,
    SliceStack,
};
use crate::task::Task;

/// Grid planner settings.
#[derive(Clone, Debug, PartialEq)]
pub struct GridOptions {
    /// Grid points per palm axis: each slice is sampled at N×N palm angles, every 360°/N.
    pub n: usize,
    /// The most grid configurations the search expands before it answers "no plan".
    pub max_expansions: usize,
    /// How greedily the search heads for the goal orientation: a configuration's priority is
    /// its travel so far (degrees) plus this weight times its remaining turn (degrees).
    pub heuristic_weight: f64,
    /// The exact planner's options: the grid shares its slices (`slice_spacing_deg`) and its
    /// TILT (`catch_gap_mm`).
    pub plan: PlanOptions,
}

impl GridOptions {
    /// The baseline at `n` grid points per axis, with the exact planner's default slices.
    pub fn new(n: usize) -> GridOptions {
        GridOptions {
            n,
            max_expansions: 20_000,
            heuristic_weight: 2.0,
            plan: PlanOptions::default(),
        }
    }
}

/// What a grid search explored.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct GridStats {
    /// Grid points labelled (by the f64 kernel).
    pub labelled: usize,
    /// Grid configurations expanded.
    pub expanded: usize,
    /// Slices of the stack.
    pub slices: usize,
    /// The exact planner's catches the search started from.
    pub catches: usize,
    /// Those of them where f64 finds no equilibrium (or both palms on one vertex): it misses
    /// palm 1's flush contact with the start edge, so a grid planner judging its own catch
    /// would never start.
    pub catches_f64_refuses: usize,
}

/// A plan of the grid baseline: the exact planner's step format, each REGRIP and ROTATE
/// carrying the certificate the grid *believes* (no cuts, one piece with the label and contacts
/// f64 found at its start). [`judge`] replaces those beliefs with exact certificates, or finds
/// the motion where they fail.
#[derive(Clone, Debug, PartialEq)]
pub struct GridPlan {
    /// The steps: TILT, the motions between exact rational configurations, RELEASE, TILT BACK.
    pub steps: Vec<Step>,
    /// How far the part slides down palm 1 in the TILT, mm.
    pub catch_gap_mm: f64,
    /// What the search explored.
    pub stats: GridStats,
}

/// Why the grid baseline has no plan.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum GridError {
    /// The start fails before any grid is involved, as the exact planner's does.
    #[error("{0}")]
    Start(#[from] PlanError),
    /// No catch f64 accepts reaches an allowed grid point.
    #[error("no plan: no catch reaches an allowed grid point")]
    NoCatch {
        /// What was explored.
        stats: GridStats,
    },
    /// The search ran out of grid configurations or of budget.
    #[error(
        "no plan: the grid search expanded {} configurations ({} grid points labelled){}",
        .stats.expanded, .stats.labelled,
        if *.exhausted { "; every reachable grid configuration was explored" }
        else { "; the expansion budget ran out" }
    )]
    NotFound {
        /// What was explored.
        stats: GridStats,
        /// Whether every reachable grid configuration was explored.
        exhausted: bool,
    },
}

/// What f64 says at one configuration.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct F64Outcome {
    /// The static label.
    pub(crate) label: StaticLabel,
    /// The contacts.
    pub(crate) contacts: Vec<ContactKind>,
}

impl F64Outcome {
    /// Whether a numeric planner would hold the part here: equilibrium, not both palms on one
    /// vertex.
    fn allowed(&self) -> bool {
        let same_vertex = matches!(
            self.contacts.as_slice(),
            [ContactKind::Vertex(a), ContactKind::Vertex(b)] if a == b
        );
        matches!(self.label, StaticLabel::Equilibrium(_)) && !same_vertex
    }
}

/// The f64 outcome at a configuration.
fn f64_outcome(task: &Task, c: &Config) -> Option<F64Outcome> {
    let scene = Scene::two_palms(task, c.theta.clone(), c.phi[0].clone(), c.phi[1].clone()).ok()?;
    let out = scene.static_outcome::<F64Kernel>();
    Some(F64Outcome {
        label: out.label(),
        contacts: out.contacts,
    })
}

/// A grid point: slice `k`, palm 1 at grid angle `i`, palm 2 at grid angle `j`.
type Point = (usize, usize, usize);

/// The sampled slices: the grid angles, one scene per slice, and the f64 outcome at every
/// grid point labelled so far.
pub(crate) struct Grid<'a> {
    task: &'a Task,
    /// The slices' orientations, in order counter-clockwise from θ = 0.
    pub(crate) thetas: Vec<Angle>,
    /// The grid angles along each palm axis, every 360°/N from −180°: dyadic tan-halves,
    /// within 0.01° of the round value, so exact in f64.
    axis: Vec<Angle>,
    scenes: RefCell<HashMap<usize, Option<Scene>>>,
    labels: RefCell<HashMap<Point, Option<F64Outcome>>>,
}

impl<'a> Grid<'a> {
    /// An N×N grid on each of the stack's slices; nothing labelled yet.
    pub(crate) fn new(task: &'a Task, stack: &SliceStack, n: usize) -> Grid<'a> {
        let step = 360.0 / n as f64;
        Grid {
            task,
            thetas: stack.thetas.clone(),
            axis: (0..n)
                .map(|i| Angle::dyadic_near_degrees(-180.0 + step * i as f64, 0.01))
                .collect(),
            scenes: RefCell::default(),
            labels: RefCell::default(),
        }
    }

    fn n(&self) -> usize {
        self.axis.len()
    }

    /// How many grid points have been labelled.
    pub(crate) fn labelled(&self) -> usize {
        self.labels.borrow().len()
    }

    /// The configuration at a grid point.
    fn config(&self, (k, i, j): Point) -> Config {
        Config {
            theta: self.thetas[k].clone(),
            phi: [self.axis[i].clone(), self.axis[j].clone()],
        }
    }

    /// The f64 outcome at a grid point, labelled on first use.
    pub(crate) fn outcome(&self, p: Point) -> Option<F64Outcome> {
        if let Some(hit) = self.labels.borrow().get(&p) {
            return hit.clone();
        }
        let (k, i, j) = p;
        let scene = self
            .scenes
            .borrow_mut()
            .entry(k)
            .or_insert_with(|| {
                let phi = self.axis[0].clone();
                Scene::two_palms(self.task, self.thetas[k].clone(), phi.clone(), phi).ok()
            })
            .clone();
        let out = scene
            .and_then(|s| {
                s.with_phis(&[self.axis[i].clone(), self.axis[j].clone()])
                    .ok()
            })
            .map(|s| {
                let out = s.static_outcome::<F64Kernel>();
                F64Outcome {
                    label: out.label(),
                    contacts: out.contacts,
                }
            });
        self.labels.borrow_mut().insert(p, out.clone());
        out
    }

    /// The grid index at or just clockwise of `phi`, and the one after it.
    fn around(&self, phi: &Angle) -> [usize; 2] {
        let n = self.n();
        let at = (phi.to_degrees() + 180.0) / (360.0 / n as f64);
        let below = (at.floor() as i64).rem_euclid(n as i64) as usize;
        [below, (below + 1) % n]
    }

    /// The grid index nearest `phi`.
    pub(crate) fn nearest(&self, phi: &Angle) -> usize {
        let n = self.n();
        let at = (phi.to_degrees() + 180.0) / (360.0 / n as f64);
        (at.round() as i64).rem_euclid(n as i64) as usize
    }
}

/// The certificate a numeric planner believes for a motion it checked only at its ends: no
/// cuts, one piece with the start's label and contacts.
fn belief(m: &Motion, from: &F64Outcome, to: &F64Outcome) -> Certificate {
    let sample = if m.ccw {
        m.from().rational_between(&m.to)
    } else {
        m.to.rational_between(m.from())
    };
    Certificate {
        cuts: Vec::new(),
        pieces: vec![Piece {
            sample,
            contacts: from.contacts.clone(),
            label: from.label,
        }],
        ends: [from.label, to.label],
    }
}

/// A search node.
struct Node {
    key: (Point, String),
    /// Palm and part travel from the catch, degrees.
    cost: f64,
    at: Point,
    state: State,
    parent: Option<usize>,
    steps: Vec<Step>,
}

/// What a SLIDE costs the search, in degrees of travel: as much as a 10° turn.
const SLIDE_COST_DEG: f64 = 10.0;

/// The signed turn from `a` to `b` (degrees), counter-clockwise when `ccw`.
fn travel_deg(a: &Angle, b: &Angle, ccw: bool) -> f64 {
    let d = (b.to_degrees() - a.to_degrees()).rem_euclid(360.0);
    if ccw {
        d
    } else {
        360.0 - d
    }
}

/// Plans a task on the grid: see the module documentation.
pub fn grid_plan(task: &Task, options: &GridOptions) -> Result<GridPlan, GridError> {
    let (catches, stack) = planner_start(task, &options.plan)?;
    let grid = Grid::new(task, &stack, options.n);
    let kin = Kinematics::new(task);
    let goal_deg = resting_orientation(&task.part, task.goal_edge).to_degrees();
    let left = |theta: &Angle| {
        let turn = (theta.to_degrees() - goal_deg).rem_euclid(360.0);
        turn.min(360.0 - turn)
    };
    let priority = |cost: f64, p: Point| -> u64 {
        ((cost + options.heuristic_weight * left(&grid.thetas[p.0])) * 1000.0) as u64
    };
    let mut stats = GridStats {
        slices: stack.len(),
        ..GridStats::default()
    };
    let mut nodes: Vec<Node> = Vec::new();
    let mut seen: HashSet<(Point, String)> = HashSet::new();
    let mut queue: BinaryHeap<Reverse<(u64, usize)>> = BinaryHeap::new();
    // A motion between two configurations f64 allows, with the certificate it believes, placed
    // in the world from `state`; `None` when the replay leaves a palm or the motion is empty.
    let step_to = |state: &State, m: Motion, from: &F64Outcome, to: &F64Outcome| {
        if m.from() == &m.to {
            return None;
        }
        let certificate = Box::new(belief(&m, from, to));
        let step = Step::Move {
            motion: m,
            certificate,
        };
        kin.replay(state, &step).ok().map(|(_, end)| (step, end))
    };
    let mut push = |nodes: &mut Vec<Node>, queue: &mut BinaryHeap<_>, node: Node| {
        if seen.insert(node.key.clone()) {
            queue.push(Reverse((priority(node.cost, node.at), nodes.len())));
            nodes.push(node);
        }
    };

    // The roots: each catch f64 accepts, joined to the grid points around it by turning palm
    // 1 off the start edge, then palm 2.
    for (catch, start, caught) in catches {
        let Some(k) = stack.index_of(&catch.theta) else {
            continue;
        };
        // The catch itself is the exact planner's: palm 1 lies flush on the start edge there,
        // a tie f64 does not see.
        let Some(held) = f64_outcome(task, &catch) else {
            continue;
        };
        stats.catches += 1;
        if !held.allowed() {
            stats.catches_f64_refuses += 1;
        }
        for (i, ccw1) in grid.around(&catch.phi[0]).into_iter().zip([false, true]) {
            let mid = Config {
                theta: catch.theta.clone(),
                phi: [grid.axis[i].clone(), catch.phi[1].clone()],
            };
            let Some(mid_out) = f64_outcome(task, &mid).filter(F64Outcome::allowed) else {
                continue;
            };
            let turn1 = Motion {
                kind: MotionKind::Regrip { palm: 0 },
                start: catch.clone(),
                to: grid.axis[i].clone(),
                ccw: ccw1,
            };
            let Some((first, after1)) = step_to(&caught, turn1, &held, &mid_out) else {
                continue;
            };
            for (j, ccw2) in grid.around(&catch.phi[1]).into_iter().zip([false, true]) {
                let Some(end) = grid.outcome((k, i, j)).filter(F64Outcome::allowed) else {
                    continue;
                };
                let turn2 = Motion {
                    kind: MotionKind::Regrip { palm: 1 },
                    start: mid.clone(),
                    to: grid.axis[j].clone(),
                    ccw: ccw2,
                };
                let Some((second, after2)) = step_to(&after1, turn2, &mid_out, &end) else {
                    continue;
                };
                let cost = travel_deg(&catch.phi[0], &grid.axis[i], ccw1)
                    + travel_deg(&catch.phi[1], &grid.axis[j], ccw2);
                let node = Node {
                    key: ((k, i, j), kin.placement(&after2)),
                    cost,
                    at: (k, i, j),
                    state: after2,
                    parent: None,
                    steps: start
                        .iter()
                        .cloned()
                        .chain([first.clone(), second])
                        .collect(),
                };
                push(&mut nodes, &mut queue, node);
            }
        }
    }
    if nodes.is_empty() {
        stats.labelled = grid.labelled();
        return Err(GridError::NoCatch { stats });
    }

    let landing = landing_angles(task, KernelChoice::Exact);
    let mut releases: HashMap<String, Option<Vec<Step>>> = HashMap::new();
    let mut closing = |c: &Config| {
        releases
            .entry(format!("{} {} {}", c.theta, c.phi[0], c.phi[1]))
            .or_insert_with(|| closing_steps(task, c).ok().flatten())
            .clone()
    };
    let (n, slices) = (grid.n(), grid.thetas.len());
    while let Some(Reverse((_, at))) = queue.pop() {
        let p = nodes[at].at;
        let config = grid.config(p);
        let Some(here) = grid.outcome(p) else {
            continue;
        };
        // The goal: a release right here, or after one of the exact planner's moves towards a
        // release, trusted (as every grid edge is) on its ends alone.
        let mut ends: Vec<Vec<Step>> = closing(&config).into_iter().collect();
        for m in release_moves(task, &config, here.contacts.first(), &landing) {
            let (Some(close), Some(there)) = (closing(&m.end()), f64_outcome(task, &m.end()))
            else {
                continue;
            };
            let certificate = Box::new(belief(&m, &here, &there));
            let mut steps = vec![Step::Move {
                motion: m,
                certificate,
            }];
            steps.extend(close);
            ends.push(steps);
        }
        for end in ends {
            let mut state = Some(nodes[at].state);
            for step in &end {
                state = state.and_then(|s| kin.replay(&s, step).ok().map(|r| r.1));
            }
            if state.is_some() {
                let mut chain = vec![end];
                let mut i = Some(at);
                while let Some(k) = i {
                    chain.push(nodes[k].steps.clone());
                    i = nodes[k].parent;
                }
                stats.labelled = grid.labelled();
                let steps: Vec<Step> = chain.into_iter().rev().flatten().collect();
                return Ok(GridPlan {
                    steps: merge_runs(steps, n, slices),
                    catch_gap_mm: options.plan.catch_gap_mm,
                    stats,
                });
            }
        }
        if stats.expanded >= options.max_expansions {
            stats.labelled = grid.labelled();
            return Err(GridError::NotFound {
                stats,
                exhausted: false,
            });
        }
        stats.expanded += 1;
        let (k, i, j) = p;
        let moves = [
            (MotionKind::Regrip { palm: 0 }, (k, (i + 1) % n, j), true),
            (
                MotionKind::Regrip { palm: 0 },
                (k, (i + n - 1) % n, j),
                false,
            ),
            (MotionKind::Regrip { palm: 1 }, (k, i, (j + 1) % n), true),
            (
                MotionKind::Regrip { palm: 1 },
                (k, i, (j + n - 1) % n),
                false,
            ),
            (MotionKind::Rotate, ((k + 1) % slices, i, j), true),
            (MotionKind::Rotate, ((k + slices - 1) % slices, i, j), false),
        ];
        let mut children: Vec<(Point, f64, Step, State)> = Vec::new();
        for (kind, q, ccw) in moves {
            let Some(there) = grid.outcome(q).filter(F64Outcome::allowed) else {
                continue;
            };
            if kind == MotionKind::Rotate && there.contacts != here.contacts {
                continue;
            }
            let target = grid.config(q);
            let to = match kind {
                MotionKind::Regrip { palm } => target.phi[palm].clone(),
                MotionKind::Rotate => target.theta.clone(),
            };
            let m = Motion {
                kind,
                start: config.clone(),
                to,
                ccw,
            };
            let travel = travel_deg(m.from(), &m.to, ccw);
            if let Some((step, state)) = step_to(&nodes[at].state, m, &here, &there) {
                children.push((q, travel, step, state));
            }
        }
        // SLIDEs where f64's sliding modes allow them, to keep the contacts on the palms.
        for step in slides(task, &kin, &nodes[at].state, &config, here.label) {
            if let Ok((_, state)) = kin.replay(&nodes[at].state, &step) {
                children.push((p, SLIDE_COST_DEG, step, state));
            }
        }
        for (q, travel, step, state) in children {
            let node = Node {
                key: (q, kin.placement(&state)),
                cost: nodes[at].cost + travel,
                at: q,
                state,
                parent: Some(at),
                steps: vec![step],
            };
            push(&mut nodes, &mut queue, node);
        }
    }
    stats.labelled = grid.labelled();
    Err(GridError::NotFound {
        stats,
        exhausted: true,
    })
}

/// Merges each run of grid steps of one kind and direction into one motion, as long as the
/// run stays short of a whole turn (`n` grid steps of a palm, `slices` of the part).
fn merge_runs(steps: Vec<Step>, n: usize, slices: usize) -> Vec<Step> {
    let mut out: Vec<Step> = Vec::new();
    let mut run = 0;
    for step in steps {
        if let (
            Some(Step::Move {
                motion: last,
                certificate: belief,
            }),
            Step::Move {
                motion: next,
                certificate: next_belief,
            },
        ) = (out.last_mut(), &step)
        {
            let limit = match next.kind {
                MotionKind::Regrip { .. } => n,
                MotionKind::Rotate => slices,
            };
            if last.kind == next.kind && last.ccw == next.ccw && run + 1 < limit {
                last.to = next.to.clone();
                belief.ends[1] = next_belief.ends[1];
                run += 1;
                continue;
            }
        }
        run = 1;
        out.push(step);
    }
    out
}

/// Hands a grid plan to the exact checker: every motion certified exactly (replacing the
/// grid's belief with the certificate), then the whole plan checked by [`check_plan`]. Returns
/// the certified plan, or the first motion or step that fails and why.
pub fn judge(task: &Task, grid: &GridPlan) -> Result<Plan, CheckFailure> {
    let mut steps = Vec::with_capacity(grid.steps.len());
    for (k, step) in grid.steps.iter().enumerate() {
        let Step::Move { motion, .. } = step else {
            steps.push(step.clone());
            continue;
        };
        match certify(task, motion) {
            Ok(cert) => steps.push(Step::Move {
                motion: motion.clone(),
                certificate: Box::new(cert),
            }),
            Err(why) => {
                return Err(CheckFailure {
                    step: k,
                    motion: motion.to_string(),
                    class: match why {
                        Rejection::LeavesEquilibrium { .. } => "leaves_equilibrium",
                        Rejection::SameVertex { .. } => "same_vertex",
                        Rejection::ContactChanges { .. } => "contact_changes",
                        Rejection::StillPalmFlush { .. } => "still_palm_flush",
                        Rejection::Malformed(_) | Rejection::Mismatch(_) => "malformed",
                    },
                    reason: why.to_string(),
                })
            }
        }
    }
    let plan = Plan {
        steps,
        catch_gap_mm: grid.catch_gap_mm,
        // Its motions were chosen on f64 labels; the certificates above are exact.
        kernel: KernelChoice::F64,
        stats: SearchStats::default(),
    };
    check_plan(task, &plan).map_err(CheckFailure::from)?;
    Ok(plan)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mechanics::SlidingModes;

    /// A grid step of `kind` from `from` to `to` degrees (REGRIP palm 1, or ROTATE).
    fn step(kind: MotionKind, from: f64, to: f64, ccw: bool) -> Step {
        let a = |d: f64| Angle::dyadic_near_degrees(d, 0.01);
        let mut start = Config {
            theta: a(0.0),
            phi: [a(90.0), a(180.0)],
        };
        match kind {
            MotionKind::Regrip { palm } => start.phi[palm] = a(from),
            MotionKind::Rotate => start.theta = a(from),
        }
        let held = StaticLabel::Equilibrium(SlidingModes(0));
        Step::Move {
            motion: Motion {
                kind,
                start,
                to: a(to),
                ccw,
            },
            certificate: Box::new(Certificate {
                cuts: Vec::new(),
                pieces: Vec::new(),
                ends: [held, held],
            }),
        }
    }

    fn ends(steps: &[Step]) -> Vec<(f64, f64, bool)> {
        steps
            .iter()
            .map(|s| match s {
                Step::Move { motion, .. } => (
                    motion.from().to_degrees().round(),
                    motion.to.to_degrees().round(),
                    motion.ccw,
                ),
                other => panic!("{other}"),
            })
            .collect()
    }

    #[test]
    fn runs_of_one_kind_and_direction_merge_short_of_a_whole_turn() {
        let palm1 = MotionKind::Regrip { palm: 0 };
        let steps = vec![
            step(palm1, 0.0, 10.0, true),
            step(palm1, 10.0, 20.0, true),
            step(palm1, 20.0, 30.0, true),
            step(palm1, 30.0, 20.0, false),
            step(MotionKind::Rotate, 0.0, 5.0, true),
            step(MotionKind::Rotate, 5.0, 10.0, true),
        ];
        let merged = merge_runs(steps.clone(), 36, 72);
        assert_eq!(
            ends(&merged),
            [(0.0, 30.0, true), (30.0, 20.0, false), (0.0, 10.0, true)]
        );
        // With 3 grid steps to the whole turn, a run stops at 2 steps.
        let merged = merge_runs(steps, 3, 72);
        assert_eq!(ends(&merged)[..2], [(0.0, 20.0, true), (20.0, 30.0, true)]);
    }
}
