//! The two-palm planner (the paper's sections 2 and 6): TILT, then certified REGRIP and ROTATE
//! motions, then RELEASE, from the start edge to the goal edge.
//!
//! # The plan's shape
//!
//! 1. **TILT.** The part rests on horizontal palm 1 on the start edge. Palm 1 tilts clockwise
//!    to its friction angle plus the task's tilt margin, so the part slides down towards palm 2,
//!    which waits at a chosen angle and catches it. The catch must end in a two-palm
//!    equilibrium, decided exactly; the slide itself is dynamic and is marked for simulation.
//! 2. **Middle.** A breadth-first search (fewest primitives first) over exact configurations.
//!    From each it tries every REGRIP (each palm, each way, into each region the turn reaches)
//!    and the ROTATEs to the neighbouring slices of the [`SliceStack`], each certified by
//!    [`certify_with`]. A configuration in a slice's equilibrium region stands for the region:
//!    the search enters each region once.
//! 3. **RELEASE.** Either careful (palm 1 lies flush on the goal edge and holds the part alone:
//!    [`edge_rest`]; a REGRIP or ROTATE onto the goal edge gets there) or by gravity (palm 1
//!    touches one end of the goal edge and the part falls onto it: [`gravity_release`]). Then
//!    palm 1 tilts back to horizontal.
//!
//! Every step is replayed from its exact data by [`check_plan`], which shares nothing with the
//! search but the motion checker [`check`](super::check).

use std::collections::{HashMap, VecDeque};
use std::fmt;

use num_rational::BigRational;
use serde::Serialize;

use crate::algebra::{Angle, ExactKernel};
use crate::arrangement::Location;
use crate::mechanics::{
    edge_rest, gravity_release, ContactKind, EdgeRest, ReleaseFailure, Scene, StaticLabel,
};
use crate::task::Task;

use super::events::{resting_orientation, SliceStack};
use super::motion::{
    certify_with, check, walk_with, Certificate, Config, Motion, MotionKind, Rejection,
};

/// Planner settings.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanOptions {
    /// The most configurations the search expands before it answers "no plan".
    pub max_expansions: usize,
    /// Extra slices every this many degrees of θ, besides the critical-event slices (0 for
    /// none). Rotations end on slices, so denser slices give finer rotations.
    pub slice_spacing_deg: f64,
}

/// The denominator bound of the evenly spaced slice orientations: small, to keep their
/// arithmetic cheap.
const SLICE_DENOMINATOR: u64 = 1000;

impl Default for PlanOptions {
    fn default() -> Self {
        PlanOptions {
            max_expansions: 4000,
            slice_spacing_deg: 10.0,
        }
    }
}

/// How palm 2 lets go at the end.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ReleaseMode {
    /// The part already rests on palm 1 on the goal edge; palm 2 moves away.
    Careful,
    /// Palm 1 touches vertex `pivot`, an end of the goal edge; palm 2 moves away and the part
    /// pivots onto the goal edge under gravity. Dynamic.
    Gravity {
        /// The pivot vertex.
        pivot: usize,
    },
}

/// One step of a plan.
#[derive(Clone, Debug, PartialEq)]
pub enum Step {
    /// Palm 1 tilts from horizontal (φ₁ = 90°, the part at its start orientation) to
    /// `catch.phi[0]`, turning the part with it until it slides onto palm 2, which waits at
    /// `catch.phi[1]`; the part ends at `catch`, flush on palm 1. The slide is dynamic.
    Tilt {
        /// The configuration after the catch.
        catch: Config,
    },
    /// A certified REGRIP or ROTATE.
    Move {
        /// The motion.
        motion: Motion,
        /// Its certificate.
        certificate: Certificate,
    },
    /// Palm 2 leaves the part at `at`.
    Release {
        /// Where.
        at: Config,
        /// How.
        mode: ReleaseMode,
    },
    /// Palm 1, carrying the part on the goal edge, tilts from `from` back to horizontal.
    TiltBack {
        /// Palm 1's angle at the start.
        from: Angle,
    },
}

impl Step {
    /// The step's name, as the paper writes it.
    pub fn name(&self) -> &'static str {
        match self {
            Step::Tilt { .. } => "TILT",
            Step::Move { motion, .. } => match motion.kind {
                MotionKind::Regrip { .. } => "REGRIP",
                MotionKind::Rotate => "ROTATE",
            },
            Step::Release { .. } => "RELEASE",
            Step::TiltBack { .. } => "TILT BACK",
        }
    }

    /// Whether the step is dynamic, so that only simulation can confirm it.
    pub fn needs_simulation(&self) -> bool {
        matches!(
            self,
            Step::Tilt { .. }
                | Step::Release {
                    mode: ReleaseMode::Gravity { .. },
                    ..
                }
        )
    }
}

impl fmt::Display for Step {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let deg = |a: &Angle| a.to_degrees();
        match self {
            Step::Tilt { catch } => write!(
                f,
                "TILT palm 1 to φ₁ = {:.6}°; the part slides onto palm 2 at φ₂ = {:.6}° (θ = {:.6}°)",
                deg(&catch.phi[0]),
                deg(&catch.phi[1]),
                deg(&catch.theta)
            ),
            Step::Move { motion, .. } => write!(f, "{motion}"),
            Step::Release { mode, .. } => match mode {
                ReleaseMode::Careful => write!(f, "RELEASE: palm 2 leaves; the part rests on palm 1"),
                ReleaseMode::Gravity { pivot } => write!(
                    f,
                    "RELEASE: palm 2 leaves; the part pivots on vertex {pivot} onto the goal edge"
                ),
            },
            Step::TiltBack { from } => write!(
                f,
                "TILT BACK palm 1 from φ₁ = {:.6}° to 90°, carrying the part",
                deg(from)
            ),
        }
    }
}

/// A plan: its steps, each certified, and what the search did.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// The steps in order.
    pub steps: Vec<Step>,
    /// What the search explored.
    pub stats: SearchStats,
}

/// What a search explored.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct SearchStats {
    /// Catch configurations tried (palm 2 angles giving a two-palm equilibrium).
    pub catches: usize,
    /// Configurations expanded.
    pub expanded: usize,
    /// Configurations reached (regions entered, or configurations off any region).
    pub reached: usize,
    /// Motions certified.
    pub certified: usize,
    /// Slices of the stack.
    pub slices: usize,
}

/// Why there is no plan.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// The start edge does not hold the part on a horizontal palm.
    #[error("the part does not rest on the start edge: {0:?}")]
    StartUnstable(EdgeRest),
    /// Tilting palm 1 past its friction angle tips the part instead of sliding it.
    #[error("tilted past its friction angle, palm 1 lets the part {0:?}, not slide")]
    TiltDoesNotSlide(EdgeRest),
    /// No palm 2 angle catches the sliding part in a two-palm equilibrium.
    #[error(
        "no palm 2 angle catches the part in a two-palm equilibrium after the tilt \
         (friction too low to hold it between the palms)"
    )]
    NoCatch,
    /// The search ran out of configurations or of budget without reaching a release.
    #[error(
        "no plan: the search expanded {} configurations ({} reached, {} motions certified, \
         {} slices, {} catches){}",
        .stats.expanded, .stats.reached, .stats.certified, .stats.slices, .stats.catches,
        if *.exhausted { "; every reachable equilibrium region was explored, so no sequence of \
         these primitives turns the part: friction is likely too low to hold it while it turns" }
        else { "; the expansion budget ran out" }
    )]
    NotFound {
        /// What was explored.
        stats: SearchStats,
        /// Whether every reachable region was explored (rather than the budget running out).
        exhausted: bool,
    },
    /// A motion could not be examined at all.
    #[error("motion: {0}")]
    Motion(#[from] Rejection),
    /// A slice failed to decompose.
    #[error("slice: {0}")]
    Slice(String),
}

/// The palm 2 angles tried for the catch, in order: the wall square to palm 1 first, then a
/// fan from shallow to steep. The angles are rational (from degrees, exactly as reported).
fn catch_angles(phi1: &Angle) -> Vec<Angle> {
    let mut out = vec![phi1
        .checked_add(&Angle::from_tan_half(BigRational::from_integer(1.into())))
        .expect("rational angles add")];
    for deg in (105..=255).step_by(15) {
        let a = Angle::from_degrees(deg as f64).angle;
        if !out.contains(&a) {
            out.push(a);
        }
    }
    out
}

/// The configuration after the TILT: palm 1 at its friction angle plus the task's margin,
/// the part turned with it, palm 2 not chosen yet.
fn tilted(task: &Task) -> Result<(Angle, Angle), PlanError> {
    let mu = task.friction[0].clone();
    let friction_deg = num_traits::ToPrimitive::to_f64(&mu)
        .expect("validated friction is finite")
        .atan()
        .to_degrees();
    let margin = num_traits::ToPrimitive::to_f64(&task.margins.tilt_deg)
        .expect("validated margin is finite");
    let tilt = Angle::from_degrees(-(friction_deg + margin)).angle;
    let phi1 = Angle::from_tan_half(BigRational::from_integer(1.into()))
        .checked_add(&tilt)
        .expect("rational angles add");
    let start = resting_orientation(&task.part, task.start_edge);
    let theta = start
        .checked_add(&tilt)
        .ok_or_else(|| PlanError::Slice("the start orientation is irrational".into()))?;
    Ok((theta, phi1))
}

fn horizontal() -> Angle {
    Angle::from_tan_half(BigRational::from_integer(1.into()))
}

/// The contacts at a two-palm configuration.
fn contacts(task: &Task, c: &Config) -> Result<(StaticLabel, Vec<ContactKind>), Rejection> {
    let scene = Scene::two_palms(task, c.theta.clone(), c.phi[0].clone(), c.phi[1].clone())
        .map_err(|e| Rejection::Malformed(e.to_string()))?;
    let out = scene.static_outcome::<ExactKernel>();
    Ok((out.label(), out.contacts))
}

/// A search node: a configuration, and how it was reached.
struct Node {
    config: Config,
    parent: Option<usize>,
    step: Step,
}

/// Plans a task.
pub fn plan(task: &Task, options: &PlanOptions) -> Result<Plan, PlanError> {
    let part = &task.part;
    match edge_rest(part, task.start_edge, &horizontal(), &task.friction[0]) {
        Some(EdgeRest::Rests) => {}
        other => {
            return Err(PlanError::StartUnstable(
                other.unwrap_or(EdgeRest::NotUnder),
            ))
        }
    }
    let (theta_c, phi1_t) = tilted(task)?;
    match edge_rest(part, task.start_edge, &phi1_t, &task.friction[0]) {
        Some(EdgeRest::Slides) => {}
        other => {
            return Err(PlanError::TiltDoesNotSlide(
                other.unwrap_or(EdgeRest::NotUnder),
            ))
        }
    }
    let mut extra = vec![theta_c.clone()];
    let spacing = options.slice_spacing_deg;
    if spacing > 0.0 {
        let count = (360.0 / spacing).ceil() as usize;
        extra.extend((0..count).map(|k| {
            Angle::from_degrees_bounded(-180.0 + spacing * k as f64, SLICE_DENOMINATOR).angle
        }));
    }
    let stack = SliceStack::with_orientations(task, &extra);
    let mut stats = SearchStats {
        slices: stack.len(),
        ..SearchStats::default()
    };
    let mut nodes: Vec<Node> = Vec::new();
    let mut seen: HashMap<String, usize> = HashMap::new();
    let mut queue: VecDeque<usize> = VecDeque::new();

    let key_of = |stack: &SliceStack, c: &Config| -> Result<String, PlanError> {
        if let Some(i) = stack.index_of(&c.theta) {
            let slice = stack
                .slice(i)
                .map_err(|e| PlanError::Slice(e.to_string()))?;
            if let Ok(Location::Cell(cell)) = slice.locate(&c.phi[0], &c.phi[1]) {
                return Ok(format!("{i}/{}", slice.cells[cell].region));
            }
        }
        Ok(format!("{} {} {}", c.theta, c.phi[0], c.phi[1]))
    };

    for phi2 in catch_angles(&phi1_t) {
        let catch = Config {
            theta: theta_c.clone(),
            phi: [phi1_t.clone(), phi2],
        };
        let (label, cs) = contacts(task, &catch)?;
        if !matches!(label, StaticLabel::Equilibrium(_))
            || cs.first() != Some(&ContactKind::Edge(task.start_edge))
        {
            continue;
        }
        stats.catches += 1;
        let key = key_of(&stack, &catch)?;
        if seen.contains_key(&key) {
            continue;
        }
        seen.insert(key, nodes.len());
        queue.push_back(nodes.len());
        nodes.push(Node {
            config: catch.clone(),
            parent: None,
            step: Step::Tilt { catch },
        });
    }
    if nodes.is_empty() {
        return Err(PlanError::NoCatch);
    }

    while let Some(at) = queue.pop_front() {
        if let Some(end) = release(task, &nodes[at].config)? {
            let mut steps = end;
            let mut i = Some(at);
            while let Some(k) = i {
                steps.insert(0, nodes[k].step.clone());
                i = nodes[k].parent;
            }
            stats.reached = nodes.len();
            return Ok(Plan { steps, stats });
        }
        if stats.expanded >= options.max_expansions {
            stats.reached = nodes.len();
            return Err(PlanError::NotFound {
                stats,
                exhausted: false,
            });
        }
        stats.expanded += 1;
        let config = nodes[at].config.clone();
        if std::env::var("DBG").is_ok() {
            eprintln!(
                "expand θ={:.2} φ=({:.2},{:.2}) via {}",
                config.theta.to_degrees(),
                config.phi[0].to_degrees(),
                config.phi[1].to_degrees(),
                nodes[at].step.name()
            );
        }
        for (motion, certificate) in successors(task, &stack, &config, &mut stats)? {
            let end = motion.end();
            let key = key_of(&stack, &end)?;
            if seen.contains_key(&key) {
                continue;
            }
            seen.insert(key, nodes.len());
            queue.push_back(nodes.len());
            nodes.push(Node {
                config: end,
                parent: Some(at),
                step: Step::Move {
                    motion,
                    certificate,
                },
            });
        }
    }
    stats.reached = nodes.len();
    Err(PlanError::NotFound {
        stats,
        exhausted: true,
    })
}

/// The palm-1 angle that lays edge `edge` flush on palm 1 at orientation `theta`.
fn flush_phi(task: &Task, theta: &Angle, edge: usize) -> Option<Angle> {
    let n = task.part.len();
    crate::mechanics::vertex_phi_range(task.part.vertices(), theta, (edge + 1) % n)
        .map(|(flush, _)| flush)
        .filter(|a| a.projective_rational_tan_half().is_some())
}

/// The certified motions out of a configuration: every REGRIP into each region it reaches,
/// the ROTATEs to the neighbouring slices, and the moves that lay the goal edge on palm 1.
fn successors(
    task: &Task,
    stack: &SliceStack,
    c: &Config,
    stats: &mut SearchStats,
) -> Result<Vec<(Motion, Certificate)>, PlanError> {
    let scene = Scene::two_palms(task, c.theta.clone(), c.phi[0].clone(), c.phi[1].clone())
        .map_err(|e| Rejection::Malformed(e.to_string()))?;
    let mut out = Vec::new();
    let mut attempt = |m: Motion, out: &mut Vec<(Motion, Certificate)>| -> Result<(), PlanError> {
        match certify_with(task, &scene, &m) {
            Ok(cert) => {
                stats.certified += 1;
                out.push((m, cert));
                Ok(())
            }
            Err(
                Rejection::LeavesEquilibrium { .. }
                | Rejection::SameVertex { .. }
                | Rejection::ContactChanges { .. }
                | Rejection::StillPalmFlush { .. },
            ) => Ok(()),
            Err(e) => Err(e.into()),
        }
    };
    // Onto the goal edge: palm 1 turns about its contact to lie flush, or the part turns.
    let goal = task.goal_edge;
    if let Some(phi) = flush_phi(task, &c.theta, goal).filter(|p| p != &c.phi[0]) {
        for ccw in [true, false] {
            let m = Motion {
                kind: MotionKind::Regrip { palm: 0 },
                start: c.clone(),
                to: phi.clone(),
                ccw,
            };
            attempt(m, &mut out)?;
        }
    }
    let goal_theta = resting_orientation(&task.part, goal);
    let tilt = c.phi[0].checked_add(&Angle::from_tan_half(BigRational::from_integer(
        (-1).into(),
    )));
    if let Some(theta) = tilt.and_then(|t| goal_theta.checked_add(&t)) {
        if theta != c.theta {
            for ccw in [true, false] {
                let m = Motion {
                    kind: MotionKind::Rotate,
                    start: c.clone(),
                    to: theta.clone(),
                    ccw,
                };
                attempt(m, &mut out)?;
            }
        }
    }
    let Some(i) = stack.index_of(&c.theta) else {
        return Ok(out);
    };
    let slice = stack
        .slice(i)
        .map_err(|e| PlanError::Slice(e.to_string()))?;
    // ROTATE: as far as the part can turn each way, to the nearest and the farthest slice
    // before that, and to the stop itself when a contact changes there at a rational angle
    // (a palm comes to lie flush on an edge).
    for ccw in [true, false] {
        let walked = walk_with(task, slice.scene(), MotionKind::Rotate, c, ccw)?;
        let reachable = |t: &Angle| match &walked.stop {
            None => t != &c.theta,
            Some(stop) if ccw => t.is_strictly_between_ccw(&c.theta, stop),
            Some(stop) => t.is_strictly_between_ccw(stop, &c.theta),
        };
        let mut inside: Vec<Angle> = stack
            .thetas
            .iter()
            .filter(|t| reachable(t))
            .cloned()
            .collect();
        crate::arrangement::sort_along(&mut inside, &c.theta);
        if !ccw {
            inside.reverse();
        }
        let mut targets: Vec<Angle> = inside
            .first()
            .into_iter()
            .chain(inside.last())
            .cloned()
            .collect();
        if let (Some(stop), Some(Rejection::ContactChanges { .. })) = (&walked.stop, &walked.why) {
            if stop.projective_rational_tan_half().is_some() {
                targets.push(stop.clone());
            }
        }
        targets.dedup();
        for to in targets {
            let m = Motion {
                kind: MotionKind::Rotate,
                start: c.clone(),
                to,
                ccw,
            };
            attempt(m, &mut out)?;
        }
    }
    for palm in 0..2 {
        for ccw in [true, false] {
            let walked = match walk_with(task, slice.scene(), MotionKind::Regrip { palm }, c, ccw) {
                Err(Rejection::StillPalmFlush { .. }) => continue,
                other => other?,
            };
            let Some((_, cert)) = walked.farthest else {
                continue;
            };
            let mut regions = Vec::new();
            for (k, piece) in cert.pieces.iter().enumerate() {
                let region = match slice.locate(
                    &if palm == 0 {
                        piece.sample.clone()
                    } else {
                        c.phi[0].clone()
                    },
                    &if palm == 1 {
                        piece.sample.clone()
                    } else {
                        c.phi[1].clone()
                    },
                ) {
                    Ok(Location::Cell(cell)) => slice.cells[cell].region,
                    _ => continue,
                };
                if regions.contains(&region) {
                    continue;
                }
                regions.push(region);
                stats.certified += 1;
                out.push((
                    Motion {
                        kind: MotionKind::Regrip { palm },
                        start: c.clone(),
                        to: piece.sample.clone(),
                        ccw,
                    },
                    // The motion's certificate is the first k + 1 pieces of the walk's.
                    Certificate {
                        cuts: cert.cuts[..k].to_vec(),
                        pieces: cert.pieces[..=k].to_vec(),
                        ends: [cert.ends[0], piece.label],
                    },
                ));
            }
        }
    }
    Ok(out)
}

/// The closing steps from a configuration, when a release works there.
fn release(task: &Task, c: &Config) -> Result<Option<Vec<Step>>, PlanError> {
    let (_, cs) = contacts(task, c)?;
    let goal = task.goal_edge;
    let mode = if cs.first() == Some(&ContactKind::Edge(goal)) {
        match edge_rest(&task.part, goal, &c.phi[0], &task.friction[0]) {
            Some(EdgeRest::Rests) => ReleaseMode::Careful,
            _ => return Ok(None),
        }
    } else {
        match gravity_release(&task.part, &c.theta, &c.phi[0], &task.friction[0], goal) {
            Ok(pivot) => ReleaseMode::Gravity { pivot },
            Err(ReleaseFailure::Scene(e)) => return Err(Rejection::Malformed(e.to_string()).into()),
            Err(_) => return Ok(None),
        }
    };
    let mut steps = vec![Step::Release {
        at: c.clone(),
        mode,
    }];
    if c.phi[0] != horizontal() {
        steps.push(Step::TiltBack {
            from: c.phi[0].clone(),
        });
    }
    Ok(Some(steps))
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
    let part = &task.part;
    let mu1 = &task.friction[0];
    let mut at: Option<Config> = None;
    let mut released_on: Option<Angle> = None;
    let mut done = false;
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
        match step {
            Step::Tilt { catch } => {
                if k != 0 {
                    return Err(fail("a TILT must come first".into()));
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
                let rest = edge_rest(part, task.start_edge, &catch.phi[0], mu1);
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
                at = Some(motion.end());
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
                if released_on.as_ref() != Some(from) {
                    return Err(fail(
                        "palm 1 does not tilt back from where it released".into(),
                    ));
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
                done = true;
            }
        }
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
