//! Funnel plans: the two palms held as a corner that tumbles the part onto a new edge, then,
//! when that edge is next to the goal, a cradle that pivots palm 1 onto the goal edge
//! (`docs/ROBUSTNESS.md`, "Funnels"). [`funnel_plan`] builds one for a given corner,
//! [`search_funnel`] tries corners, and [`check_file`] checks a funnel plan file by building
//! it again (`twopalm funnel`, `twopalm verify`).
//!
//! The corner's tumble is not certified: it is dynamic, only the engine says where the part
//! ends, and the plan's expected poses for it are the nominal run's. The cradle is a
//! frictionless one: gravity is balanced by normal forces alone, all strictly positive, so
//! every motion of the part raises its centre of mass and the part can only stay, whatever
//! the friction. The search ranks cradles in f64 ([`cradle_margin`]); every end of the
//! cradle's steps is then confirmed in exact rationals
//! ([`crate::mechanics::frictionless_holds`]) before the plan is built. The exact checker of
//! planned files ([`PlanFile::check`]) refuses a funnel plan: its steps carry no
//! certificates of that kind.
//!
//! The cradle's steps, after the corner has turned back and palm 2 has backed away:
//! 1. palm 2 moves round to the part's side and comes in flush on a third edge `X`;
//! 2. the part and both palms TURN together until gravity lies where the cradle below holds
//!    it best;
//! 3. palm 1 REGRIPs about the vertex `w` that the resting edge and the goal edge share, from
//!    flush on the one to flush on the other, while palm 2 stays flush on `X`;
//! 4. all TURN on, until palm 1 is a few degrees from horizontal;
//! 5. palm 2 leaves, and palm 1 TILTs BACK, carrying the part, to horizontal.
//!
//! Each of steps 2 to 4 keeps its contacts, and the set of gravity directions (step 2 and 4)
//! or palm 1 normals (step 3) that a fixed set of frictionless contacts balances is one arc,
//! since both enter the balance linearly; so steps checked at both ends hold all along.

use nalgebra::{Matrix3, Vector3};
use num_rational::BigRational;
use num_traits::ToPrimitive;

use super::{execute, ExecuteError, ExecuteOptions, Failure, Perturbation};
use crate::plan::{
    FrameJson, FunnelJson, PartJson, PlanFile, PoseJson, SampleJson, StepJson, TaskJson,
    PLAN_FORMAT,
};
use crate::task::Task;
use crate::task::TaskError;

/// Samples are this far apart, s.
const DT_S: f64 = 0.04;
/// How fast the corner and the cradle turn, °/s.
const TURN_RATE_DEG_S: f64 = 10.0;
/// How fast palm 1 tilts back alone, °/s.
const TILT_BACK_RATE_DEG_S: f64 = 5.0;
/// How long each turn waits at its end, s.
const HOLD_S: f64 = 0.5;
/// How far palm 2 backs away from the part, mm.
const BACK_AWAY_MM: f64 = 60.0;
/// Where palm 2 starts its approach, mm along its normal.
const APPROACH_FROM_MM: f64 = 15.0;
/// How far palm 2's end stays from a vertex it shares with palm 1's edges, mm (rounded up
/// to a thousandth of the edge, so that its end is a rational point of the edge).
const SHARED_VERTEX_GAP_MM: f64 = 8.0;
/// How far apart the two palms' bodies must stay whenever both are there, mm.
const PALM_CLEARANCE_MM: f64 = 0.5;
/// How far palm 1 must reach beyond the goal edge's far vertex after the pivot, mm.
const REACH_MARGIN_MM: f64 = 2.0;
/// How far inside palm 2's wall every vertex of the part must start, mm.
const WALL_CLEARANCE_MM: f64 = 1.0;
/// The smallest normal force, in part weights, the search accepts for a cradle: a grasp
/// that barely balances is no funnel (and rounding could decide it).
const MIN_CRADLE_MARGIN: f64 = 0.05;
/// The release tilt keeps friction this many times what holds the part on tilted palm 1.
const RELEASE_FRICTION_FACTOR: f64 = 2.0;

/// Which end of palm 1 the corner's wall (palm 2) stands at.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    /// At palm 1's right end; the corner turns clockwise.
    Right,
    /// At palm 1's left end; the corner turns counter-clockwise.
    Left,
}

impl Side {
    /// `right` or `left`, as the plan file and the command line write it.
    pub fn name(self) -> &'static str {
        match self {
            Side::Right => "right",
            Side::Left => "left",
        }
    }
}

/// The corner that tumbles the part.
#[derive(Clone, Debug, PartialEq)]
pub struct FunnelOptions {
    /// Where the wall stands.
    pub side: Side,
    /// The corner's inside angle between palm 1 (the floor) and palm 2 (the wall), degrees.
    pub corner_deg: f64,
    /// How far the corner turns about its crease before turning back, degrees.
    pub turn_deg: f64,
    /// How far the start edge's end nearer the wall lies from the crease at the start, mm.
    pub from_crease_mm: f64,
    /// How far palm 1 runs on past the crease, under the wall's foot, mm.
    pub palm1_past_crease_mm: f64,
    /// How far up the wall from the crease palm 2's end lies, mm: palm 2 clears palm 1 by
    /// this much times the sine of the corner angle.
    pub wall_gap_mm: f64,
}

impl Default for FunnelOptions {
    /// The corner that tumbles the Figure 4 block from edge 0 to edge 1.
    fn default() -> FunnelOptions {
        FunnelOptions {
            side: Side::Right,
            corner_deg: 60.0,
            turn_deg: 120.0,
            from_crease_mm: 20.0,
            palm1_past_crease_mm: 15.0,
            wall_gap_mm: 6.0,
        }
    }
}

impl FunnelOptions {
    /// Checks every option's range; the error names the option.
    pub fn validate(&self) -> Result<(), FunnelError> {
        let o = self;
        let bad =
            |field: &'static str, reason: String| Err(FunnelError::BadOption { field, reason });
        if !(o.corner_deg > 0.0 && o.corner_deg < 180.0) {
            return bad(
                "corner_deg",
                format!("{} is not between 0 and 180", o.corner_deg),
            );
        }
        if !(0.0..=180.0).contains(&o.turn_deg) {
            return bad(
                "turn_deg",
                format!("{} is not between 0 and 180", o.turn_deg),
            );
        }
        for (field, x) in [
            ("from_crease_mm", o.from_crease_mm),
            ("palm1_past_crease_mm", o.palm1_past_crease_mm),
            ("wall_gap_mm", o.wall_gap_mm),
        ] {
            if !(0.0..=100.0).contains(&x) {
                return bad(field, format!("{x} is not a distance from 0 to 100 mm"));
            }
        }
        Ok(())
    }
}

impl From<&FunnelOptions> for FunnelJson {
    fn from(o: &FunnelOptions) -> FunnelJson {
        FunnelJson {
            side: o.side.name().into(),
            corner_deg: o.corner_deg,
            turn_deg: o.turn_deg,
            from_crease_mm: o.from_crease_mm,
            palm1_past_crease_mm: o.palm1_past_crease_mm,
            wall_gap_mm: o.wall_gap_mm,
        }
    }
}

impl TryFrom<&FunnelJson> for FunnelOptions {
    type Error = TaskError;
    fn try_from(j: &FunnelJson) -> Result<FunnelOptions, TaskError> {
        let side = match j.side.as_str() {
            "right" => Side::Right,
            "left" => Side::Left,
            other => {
                return Err(TaskError::Invalid {
                    field: "funnel.side".into(),
                    reason: format!("{other:?} is not \"right\" or \"left\""),
                })
            }
        };
        Ok(FunnelOptions {
            side,
            corner_deg: j.corner_deg,
            turn_deg: j.turn_deg,
            from_crease_mm: j.from_crease_mm,
            palm1_past_crease_mm: j.palm1_past_crease_mm,
            wall_gap_mm: j.wall_gap_mm,
        })
    }
}

/// Checks a funnel plan file before it is executed, as [`PlanFile::check`] checks a planned
/// one: it rebuilds the plan from the task the file echoes and the corner it records (the
/// nominal tumble run again, the cradle confirmed exactly again) and requires the file's
/// steps and trajectory to be those (poses within 10⁻⁶ mm and degrees). Errors name the
/// field at fault.
pub fn check_file(file: &PlanFile) -> Result<Funnel, TaskError> {
    let invalid = |field: String, reason: String| TaskError::Invalid { field, reason };
    let o: FunnelOptions = file
        .funnel
        .as_ref()
        .ok_or_else(|| invalid("funnel".into(), "is missing: not a funnel plan".into()))?
        .try_into()?;
    let task = file.task()?;
    let again = funnel_plan(&task, &o)
        .map_err(|e| invalid("funnel".into(), format!("gives no funnel plan: {e}")))?;
    let (a, b) = (&file.steps, &again.plan.steps);
    if a.len() != b.len() {
        return Err(invalid(
            "steps".into(),
            format!("has {} steps; the funnel has {}", a.len(), b.len()),
        ));
    }
    for (k, (x, y)) in a.iter().zip(b).enumerate() {
        if x.kind != y.kind || x.trajectory_end != y.trajectory_end {
            return Err(invalid(
                format!("steps[{k}]"),
                "is not the funnel's step".into(),
            ));
        }
    }
    let (a, b) = (&file.trajectory, &again.plan.trajectory);
    if a.len() != b.len() {
        return Err(invalid(
            "trajectory".into(),
            format!("has {} samples; the funnel has {}", a.len(), b.len()),
        ));
    }
    let close = |x: f64, y: f64| (x - y).abs() <= 1e-6;
    let pose = |p: &Option<PoseJson>, q: &Option<PoseJson>| match (p, q) {
        (Some(p), Some(q)) => {
            close(p.x_mm, q.x_mm) && close(p.y_mm, q.y_mm) && close(p.phi_deg, q.phi_deg)
        }
        (None, None) => true,
        _ => false,
    };
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        let part = close(x.part.x_mm, y.part.x_mm)
            && close(x.part.y_mm, y.part.y_mm)
            && close(x.part.theta_deg, y.part.theta_deg);
        if !(close(x.t_s, y.t_s) && pose(&x.palm1, &y.palm1) && pose(&x.palm2, &y.palm2) && part) {
            return Err(invalid(
                format!("trajectory[{i}]"),
                "is not the funnel's sample".into(),
            ));
        }
    }
    Ok(again)
}

/// The cradle that pivots palm 1 onto the goal edge.
#[derive(Clone, Debug, PartialEq)]
pub struct Cradle {
    /// The edge palm 2 lies flush on.
    pub palm2_edge: usize,
    /// The stretch of that edge palm 2 touches, as fractions (thousandths) of the way from
    /// its first vertex: palm 2 ends short of a vertex the resting or goal edge shares.
    pub palm2_span: [f64; 2],
    /// The vertex palm 1 turns about.
    pub pivot: usize,
    /// The direction of gravity in the part's frame during the pivot, degrees.
    pub gravity_deg: f64,
    /// The smallest normal force at either end of the pivot, in part weights.
    pub margin: f64,
    /// Palm 1's angle from horizontal when palm 2 leaves, degrees.
    pub release_tilt_deg: f64,
    /// The direction of gravity in the part's frame then, degrees.
    pub release_gravity_deg: f64,
}

/// A funnel plan and what its design found.
#[derive(Clone, Debug)]
pub struct Funnel {
    /// The plan, ready for [`execute()`] and [`super::monte_carlo()`].
    pub plan: PlanFile,
    /// The edge the nominal tumble leaves the part on.
    pub tumbled_onto: usize,
    /// The cradle, when the tumble does not already end on the goal edge.
    pub cradle: Option<Cradle>,
}

/// Why no funnel plan was built.
#[derive(Debug, thiserror::Error)]
pub enum FunnelError {
    /// An option is out of range.
    #[error("{field}: {reason}")]
    BadOption {
        /// The option.
        field: &'static str,
        /// Why.
        reason: String,
    },
    /// The engine could not run the tumble.
    #[error(transparent)]
    Execute(#[from] ExecuteError),
    /// The nominal tumble does not leave the part resting on palm 1.
    #[error("the nominal tumble does not leave the part resting on palm 1: {0}")]
    Tumble(String),
    /// The tumble's edge is not next to the goal edge.
    #[error("the tumble leaves the part on edge {edge}, which is not next to goal edge {goal}")]
    NotNextToGoal {
        /// The edge.
        edge: usize,
        /// The goal edge.
        goal: usize,
    },
    /// No cradle holds the part all through the pivot.
    #[error("no frictionless cradle holds the part while palm 1 turns about vertex {pivot}")]
    NoCradle {
        /// The vertex.
        pivot: usize,
    },
    /// The exact statics does not confirm the cradle the floating-point search chose.
    #[error("the exact statics does not confirm the cradle: {0}")]
    NotCertified(String),
    /// The palms' bodies would come closer than [`PALM_CLEARANCE_MM`] (or cross).
    #[error("the palms would come within {PALM_CLEARANCE_MM} mm of each other in step {step} ({kind}), at t = {t_s:.2} s")]
    PalmsMeet {
        /// The step.
        step: usize,
        /// Its kind.
        kind: String,
        /// When.
        t_s: f64,
    },
    /// The task's part starts on a table; a funnel plan starts with it on palm 1.
    #[error(
        "the part starts on a table (task.table); a funnel plan starts with it lying on palm 1"
    )]
    StartsOnTable,
    /// No corner tried gives a plan that works in the nominal world.
    #[error("no corner tried gives a funnel plan that works in the nominal world")]
    NoCorner,
    /// Palm 1 is too short for the pivot.
    #[error(
        "after the pivot palm 1 would not reach past vertex {vertex}: lengthen \
         palm1_past_crease_mm"
    )]
    TooShort {
        /// The vertex it must reach past.
        vertex: usize,
    },
}

type V2 = [f64; 2];

fn turned(p: V2, deg: f64) -> V2 {
    let (s, c) = deg.to_radians().sin_cos();
    [c * p[0] - s * p[1], s * p[0] + c * p[1]]
}
fn add(a: V2, b: V2) -> V2 {
    [a[0] + b[0], a[1] + b[1]]
}
fn sub(a: V2, b: V2) -> V2 {
    [a[0] - b[0], a[1] - b[1]]
}
fn scale(a: V2, k: f64) -> V2 {
    [a[0] * k, a[1] * k]
}
fn dot(a: V2, b: V2) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}
fn unit(deg: f64) -> V2 {
    let (s, c) = deg.to_radians().sin_cos();
    [c, s]
}
fn angle(v: V2) -> f64 {
    v[1].atan2(v[0]).to_degrees()
}
/// `a − b` in (−180, 180].
fn diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(360.0);
    if d > 180.0 {
        d - 360.0
    } else {
        d
    }
}

/// The smallest of the normal forces, in part weights, that balance gravity pointing along
/// `gravity_deg` in the part's frame with three frictionless contacts: points relative to the
/// centre of mass, each with the inward normal's angle. `None` when the three do not
/// determine the forces (parallel normals, or lines through one point).
///
/// ```
/// use twopalm::sim::funnel::cradle_margin;
/// // A square of side 2 about its centre, held in a V: palm A flush under its bottom edge
/// // (two contacts), palm B against its right side at the bottom corner.
/// let v = [(-1.0, -1.0), (1.0, -1.0)];
/// let contacts = [([v[0].0, v[0].1], 90.0), ([v[1].0, v[1].1], 90.0), ([1.0, -1.0], 180.0)];
/// // Gravity straight down: palm B carries nothing, each corner half the weight.
/// let m = cradle_margin(&contacts, -90.0).unwrap();
/// assert!(m.abs() < 1e-12);
/// // Gravity tilted towards palm B: all three push.
/// assert!(cradle_margin(&contacts, -80.0).unwrap() > 0.0);
/// ```
pub fn cradle_margin(contacts: &[(V2, f64); 3], gravity_deg: f64) -> Option<f64> {
    let col = |(p, m): &(V2, f64)| {
        let n = unit(*m);
        Vector3::new(n[0], n[1], p[0] * n[1] - p[1] * n[0])
    };
    let a = Matrix3::from_columns(&[col(&contacts[0]), col(&contacts[1]), col(&contacts[2])]);
    // Parallel normals, or normals through one point, leave the forces undetermined; in f64
    // that shows as a determinant lost in rounding, not as exactly zero.
    let scale: f64 = a.column_iter().map(|c| c.norm()).product();
    if a.determinant().abs() <= 1e-9 * scale {
        return None;
    }
    let g = unit(gravity_deg);
    let lambda = a.lu().solve(&Vector3::new(-g[0], -g[1], 0.0))?;
    Some(lambda.min())
}

/// The smallest normal force of a set of frictionless contacts holding the part with gravity
/// along `gravity_deg`: the best of their three-contact subsets (a subset's balance is one
/// of the set's). `None` when no subset balances it.
fn best_margin(contacts: &[(V2, f64)], gravity_deg: f64) -> Option<f64> {
    let n = contacts.len();
    let mut best: Option<f64> = None;
    for i in 0..n {
        for j in i + 1..n {
            for k in j + 1..n {
                let three = [contacts[i], contacts[j], contacts[k]];
                if let Some(m) = cradle_margin(&three, gravity_deg) {
                    best = Some(best.map_or(m, |b| b.max(m)));
                }
            }
        }
    }
    best
}

/// The stretch of edge `x` palm 2 touches: all of it, but [`SHARED_VERTEX_GAP_MM`] short
/// (rounded up to a thousandth) of an end vertex palm 1's edges share.
fn palm2_span(part: &Part, x: usize, short_at_start: bool, short_at_end: bool) -> [f64; 2] {
    let (a, b) = part.ends(x);
    let len = dot(sub(b, a), sub(b, a)).sqrt();
    let t = (SHARED_VERTEX_GAP_MM / len * 1000.0).ceil() / 1000.0;
    [
        if short_at_start { t } else { 0.0 },
        if short_at_end { 1.0 - t } else { 1.0 },
    ]
}

/// The part's geometry in f64, relative to its centre of mass.
struct Part {
    v: Vec<V2>,
}

impl Part {
    fn new(task: &Task) -> Part {
        let f = |x: &num_rational::BigRational| x.to_f64().unwrap_or(0.0);
        Part {
            v: task
                .part
                .vertices()
                .iter()
                .map(|p| [f(&p[0]), f(&p[1])])
                .collect(),
        }
    }
    fn n(&self) -> usize {
        self.v.len()
    }
    fn ends(&self, e: usize) -> (V2, V2) {
        (self.v[e], self.v[(e + 1) % self.n()])
    }
    /// The outward normal's angle of edge `e`.
    fn normal_deg(&self, e: usize) -> f64 {
        let (a, b) = self.ends(e);
        let d = sub(b, a);
        angle([d[1], -d[0]])
    }
    /// The two contacts of a palm flush on edge `e`.
    fn flush(&self, e: usize) -> [(V2, f64); 2] {
        let (a, b) = self.ends(e);
        let m = self.normal_deg(e) + 180.0;
        [(a, m), (b, m)]
    }
    /// The two contacts of a palm flush on edge `e` over the stretch `span` (fractions of
    /// the way from its first vertex).
    fn flush_span(&self, e: usize, span: [f64; 2]) -> [(V2, f64); 2] {
        let (a, b) = self.ends(e);
        let m = self.normal_deg(e) + 180.0;
        let at = |t: f64| add(a, scale(sub(b, a), t));
        [(at(span[0]), m), (at(span[1]), m)]
    }
    /// The orientation θ at which gravity points along `gravity_deg` in the part's frame.
    fn theta_for(gravity_deg: f64) -> f64 {
        -90.0 - gravity_deg
    }
}

/// The trajectory being built, with its steps.
struct Builder {
    samples: Vec<SampleJson>,
    steps: Vec<StepJson>,
}

/// The world pose of a palm given in the part's frame (its surface centre and outward
/// normal's angle) when the part's centre of mass is at `com` with orientation `theta`.
fn palm_pose(com: V2, theta: f64, centre: V2, normal_deg: f64) -> PoseJson {
    let c = add(com, turned(centre, theta));
    PoseJson {
        x_mm: c[0],
        y_mm: c[1],
        phi_deg: theta + normal_deg + 180.0,
    }
}

impl Builder {
    fn push(&mut self, palm1: Option<PoseJson>, palm2: Option<PoseJson>, part: PartJson) {
        let t_s = self.samples.len() as f64 * DT_S;
        self.samples.push(SampleJson {
            t_s,
            palm1,
            palm2,
            part,
        });
    }
    fn end_step(&mut self, kind: &str, description: String, dynamic: bool) {
        let end = self.samples.len() - 1;
        self.steps
            .push(StepJson::bare(kind, description, dynamic, end));
    }
    fn last(&self) -> &SampleJson {
        self.samples.last().expect("a funnel starts with a sample")
    }
    fn file(&self, task: &Task, o: &FunnelOptions) -> PlanFile {
        PlanFile {
            format: PLAN_FORMAT.to_string(),
            task: TaskJson::of(task),
            catch_gap_mm: 0.0,
            kernel: Default::default(),
            steps: self.steps.clone(),
            // One frame before the first step and one after each, as a planned file has.
            frames: std::iter::once((None, 0))
                .chain(
                    self.steps
                        .iter()
                        .enumerate()
                        .map(|(k, s)| (Some(k), s.trajectory_end)),
                )
                .map(|(after_step, i)| FrameJson {
                    after_step,
                    sample: self.samples[i].clone(),
                })
                .collect(),
            trajectory: self.samples.clone(),
            funnel: Some(o.into()),
        }
    }
}

/// How many sub-steps a move of `amount` takes at `per_sample` per sample (at least one).
fn count(amount: f64, per_sample: f64) -> usize {
    ((amount.abs() / per_sample).ceil() as usize).max(1)
}

/// The corner's tumble: the part on its start edge on horizontal palm 1, the wall at one
/// end; the corner turns by `turn_deg` about its crease and back; palm 2 backs away.
fn tumble(task: &Task, part: &Part, o: &FunnelOptions, b: &mut Builder) -> Result<(), FunnelError> {
    let s = match o.side {
        Side::Right => 1.0,
        Side::Left => -1.0,
    };
    let (a, e) = part.ends(task.start_edge);
    let theta0 = -angle(sub(e, a));
    // The start edge's end nearer the wall, from the crease.
    let near = turned(if s > 0.0 { e } else { a }, theta0);
    let com0 = [-s * o.from_crease_mm - near[0], -near[1]];
    let half = |i: usize| task.palm_length_mm[i].to_f64().unwrap_or(0.0) / 2.0;
    let palm1 = [s * (o.palm1_past_crease_mm - half(0)), 0.0];
    // The wall rises from the crease at the corner angle from the floor.
    let wall_deg = if s > 0.0 {
        180.0 - o.corner_deg
    } else {
        o.corner_deg
    };
    let palm2 = scale(unit(wall_deg), o.wall_gap_mm + half(1));
    let phi2 = wall_deg + s * 90.0;
    // The wall must start clear of the part: every vertex on its inner side.
    let n2 = unit(phi2);
    for (k, &v) in part.v.iter().enumerate() {
        let depth = dot(add(com0, turned(v, theta0)), n2);
        if depth < WALL_CLEARANCE_MM {
            return Err(FunnelError::BadOption {
                field: "from_crease_mm",
                reason: format!(
                    "{} leaves vertex {k} {:.1} mm from palm 2's wall at the start (at least \
                     {WALL_CLEARANCE_MM} mm): start the part farther from the crease",
                    o.from_crease_mm, depth
                ),
            });
        }
    }
    let at = |alpha: f64, away: f64, present: bool| {
        let p1 = turned(palm1, alpha);
        let p2 = sub(turned(palm2, alpha), scale(unit(phi2 + alpha), away));
        let c = turned(com0, alpha);
        (
            Some(PoseJson {
                x_mm: p1[0],
                y_mm: p1[1],
                phi_deg: 90.0 + alpha,
            }),
            present.then_some(PoseJson {
                x_mm: p2[0],
                y_mm: p2[1],
                phi_deg: phi2 + alpha,
            }),
            PartJson {
                x_mm: c[0],
                y_mm: c[1],
                theta_deg: theta0 + alpha,
            },
        )
    };
    let turn = -s * o.turn_deg;
    let n = count(turn, TURN_RATE_DEG_S * DT_S);
    let hold = (HOLD_S / DT_S) as usize;
    for (k, (from, to)) in [(0.0, turn), (turn, 0.0)].into_iter().enumerate() {
        for i in usize::from(k > 0)..=n {
            let (p1, p2, c) = at(from + (to - from) * i as f64 / n as f64, 0.0, true);
            b.push(p1, p2, c);
        }
        for _ in 0..hold {
            let (p1, p2, c) = at(to, 0.0, true);
            b.push(p1, p2, c);
        }
        let what = if k == 0 {
            format!(
                "TUMBLE: the corner of palms 1 and 2 turns {:.0}° about its crease",
                o.turn_deg
            )
        } else {
            "TUMBLE: the corner turns back until palm 1 is horizontal".to_string()
        };
        b.end_step("TUMBLE", what, true);
    }
    let n = count(BACK_AWAY_MM, 1.2);
    for i in 1..=n {
        let (p1, p2, c) = at(0.0, BACK_AWAY_MM * i as f64 / n as f64, true);
        b.push(p1, p2, c);
    }
    b.end_step("RELEASE", "palm 2 backs away from the corner".into(), false);
    Ok(())
}

/// The corners [`search_funnel`] tries, in order: both sides, then corner angles, then turns.
pub const SEARCH_CORNERS_DEG: [f64; 6] = [60.0, 90.0, 45.0, 75.0, 105.0, 120.0];
/// The turns [`search_funnel`] tries for each corner.
pub const SEARCH_TURNS_DEG: [f64; 3] = [120.0, 90.0, 150.0];
/// The seed of the trials that judge a candidate: not `verify`'s default, so that the
/// trials that choose a funnel are not the ones that measure it.
pub const SEARCH_SEED: u64 = 1001;

/// A funnel plan found by trying corners: each side, corner angle and turn of
/// [`SEARCH_CORNERS_DEG`] and [`SEARCH_TURNS_DEG`] (the distances of `base`), each built with [`funnel_plan`], kept when its nominal run
/// ends on the goal edge and judged by `trials` perturbed runs at `verify`'s default
/// perturbations ([`SEARCH_SEED`]). It returns the first that succeeds in all of them, or
/// else the best, with how many succeeded; `progress` hears of every candidate.
/// [`FunnelError::NoCorner`] when no corner gives a plan that works in the nominal world.
pub fn search_funnel(
    task: &Task,
    base: &FunnelOptions,
    trials: usize,
    progress: &mut dyn FnMut(&FunnelOptions, Option<usize>),
) -> Result<(Funnel, usize), FunnelError> {
    base.validate()?;
    if task.table.is_some() {
        return Err(FunnelError::StartsOnTable);
    }
    let mut best: Option<(Funnel, usize)> = None;
    for side in [Side::Right, Side::Left] {
        for corner_deg in SEARCH_CORNERS_DEG {
            for turn_deg in SEARCH_TURNS_DEG {
                let o = FunnelOptions {
                    side,
                    corner_deg,
                    turn_deg,
                    ..base.clone()
                };
                let works = funnel_plan(task, &o).ok().filter(|f| {
                    execute(
                        &f.plan,
                        &Perturbation::default(),
                        &ExecuteOptions::default(),
                    )
                    .is_ok_and(|e| e.succeeded())
                });
                let Some(f) = works else {
                    progress(&o, None);
                    continue;
                };
                let model = super::PerturbationModel::default();
                let options = ExecuteOptions::default();
                let k = super::monte_carlo(&f.plan, &model, trials, SEARCH_SEED, &options, &|| {})
                    .map_or(0, |s| s.successes);
                progress(&o, Some(k));
                if k == trials {
                    return Ok((f, k));
                }
                if best.as_ref().is_none_or(|(_, b)| k > *b) {
                    best = Some((f, k));
                }
            }
        }
    }
    best.ok_or(FunnelError::NoCorner)
}

/// Builds the funnel plan for `task`: the tumble, and the cradle when the tumble's edge is
/// next to the goal edge. The nominal world decides where the tumble leaves the part.
pub fn funnel_plan(task: &Task, o: &FunnelOptions) -> Result<Funnel, FunnelError> {
    o.validate()?;
    if task.table.is_some() {
        return Err(FunnelError::StartsOnTable);
    }
    let part = Part::new(task);
    let mut b = Builder {
        samples: vec![],
        steps: vec![],
    };
    tumble(task, &part, o, &mut b)?;
    // Where the nominal tumble leaves the part: run it with palm 2 gone at the end.
    let mut probe = b.file(task, o);
    let mut gone = b.last().clone();
    gone.t_s += DT_S;
    gone.palm2 = None;
    probe.trajectory.push(gone);
    probe
        .steps
        .last_mut()
        .expect("the tumble has steps")
        .trajectory_end += 1;
    let nominal = execute(&probe, &Perturbation::default(), &ExecuteOptions::default())?;
    // The tumble's expected poses are the nominal run's.
    for (s, sim) in b.samples.iter_mut().zip(&nominal.samples) {
        s.part = PartJson {
            x_mm: sim.part.x_mm,
            y_mm: sim.part.y_mm,
            theta_deg: sim.part.angle_deg,
        };
    }
    let rest = nominal.final_pose;
    let edge = match &nominal.failure {
        None => task.goal_edge,
        Some(Failure::WrongEdge { edge }) => *edge,
        Some(f) => return Err(FunnelError::Tumble(f.to_string())),
    };
    let cradle = if edge == task.goal_edge {
        leave(&mut b);
        None
    } else {
        // The resting orientation exactly, and the centre of mass above palm 1's surface.
        let theta = Part::theta_for(part.normal_deg(edge));
        let lowest = part
            .v
            .iter()
            .map(|&v| turned(v, theta)[1])
            .fold(f64::INFINITY, f64::min);
        let floor = b.last().palm1.as_ref().map_or(0.0, |p| p.y_mm);
        let com = [rest.x_mm, floor - lowest];
        Some(cradle(task, &part, edge, com, theta, &mut b)?)
    };
    palms_apart(task, &b)?;
    Ok(Funnel {
        plan: b.file(task, o),
        tumbled_onto: edge,
        cradle,
    })
}

/// Palm 2 goes for good: a second without it.
fn leave(b: &mut Builder) {
    let last = b.last().clone();
    for _ in 0..25 {
        b.push(last.palm1.clone(), None, last.part.clone());
    }
    b.end_step("RELEASE", "palm 2 is away".into(), false);
}

/// The cradle from the part resting on `edge` (centre of mass at `com`, orientation `theta`)
/// onto the goal edge.
fn cradle(
    task: &Task,
    part: &Part,
    edge: usize,
    com: V2,
    theta: f64,
    b: &mut Builder,
) -> Result<Cradle, FunnelError> {
    let n = part.n();
    let goal = task.goal_edge;
    // The vertex the two edges share, and the pivot's sense.
    let pivot = if goal == (edge + 1) % n {
        goal
    } else if edge == (goal + 1) % n {
        edge
    } else {
        return Err(FunnelError::NotNextToGoal { edge, goal });
    };
    let w = part.v[pivot];
    let (from_deg, to_deg) = (part.normal_deg(edge), part.normal_deg(goal));
    let swing = diff(to_deg, from_deg);
    // Palm 2's edge and gravity's direction: the cradle that holds the part best at both
    // ends of the pivot, on a 1° grid.
    let mut best: Option<Cradle> = None;
    let touches = |k: usize| [edge, goal].iter().any(|&e| e == k || (e + 1) % n == k);
    for x in (0..n).filter(|&x| x != edge && x != goal && x != pivot && (x + 1) % n != pivot) {
        let span = palm2_span(part, x, touches(x), touches((x + 1) % n));
        let [c0, c1] = part.flush_span(x, span);
        for g in -180..180 {
            let g = f64::from(g);
            let at = |m: f64| cradle_margin(&[c0, c1, (w, m + 180.0)], g).unwrap_or(-1.0);
            let margin = at(from_deg).min(at(to_deg));
            // The TURN into the cradle: gravity from the resting edge's normal to g inside
            // the wedge of the two flush palms.
            let into = best_margin(&[part.flush(edge)[0], part.flush(edge)[1], c0, c1], g);
            if margin >= MIN_CRADLE_MARGIN
                && into.is_some_and(|m| m >= 0.0)
                && best.as_ref().is_none_or(|c| margin > c.margin)
            {
                best = Some(Cradle {
                    palm2_edge: x,
                    palm2_span: span,
                    pivot,
                    gravity_deg: g,
                    margin,
                    release_tilt_deg: 0.0,
                    release_gravity_deg: 0.0,
                });
            }
        }
    }
    let mut c = best.ok_or(FunnelError::NoCradle { pivot })?;
    let x = c.palm2_edge;
    let g_rest = part.normal_deg(goal);
    let mu1 = task.friction[0].to_f64().unwrap_or(0.0);
    // The release: gravity a few degrees short of the goal edge's normal, on the side the
    // last TURN comes from, where the part rests best on palm 1 alone.
    let from_side = diff(c.gravity_deg, g_rest).signum();
    let (ga, gb) = part.ends(goal);
    let len = dot(sub(gb, ga), sub(gb, ga)).sqrt();
    let along = scale(sub(gb, ga), 1.0 / len);
    let rests = |tilt: f64| {
        // Where the vertical through the centre of mass meets the goal edge.
        let g = unit(g_rest + from_side * tilt);
        let t = -dot(ga, [g[1], -g[0]]) / dot(along, [g[1], -g[0]]);
        t.min(len - t)
    };
    let max_tilt = (mu1 / RELEASE_FRICTION_FACTOR).atan().to_degrees();
    let [x0, x1] = part.flush_span(x, c.palm2_span);
    let wedge_end = [part.flush(goal)[0], part.flush(goal)[1], x0, x1];
    c.release_tilt_deg = (0..=max_tilt.floor() as i32)
        .map(f64::from)
        .filter(|&t| best_margin(&wedge_end, g_rest + from_side * t).is_some_and(|m| m >= 0.0))
        .max_by(|a, b| rests(*a).total_cmp(&rests(*b)))
        .unwrap_or(0.0);
    c.release_gravity_deg = g_rest + from_side * c.release_tilt_deg;
    certify(task, edge, &c)?;
    // Palm 1 in the part's frame, from where the tumble left it; after the pivot it must
    // reach past the goal edge's far vertex.
    let p1 = b.last().palm1.clone().expect("palm 1 holds the part");
    let p1_centre = turned(sub([p1.x_mm, p1.y_mm], com), -theta);
    let p1_after = add(w, turned(sub(p1_centre, w), swing));
    let far = if pivot == goal { (goal + 1) % n } else { goal };
    let half1 = task.palm_length_mm[0].to_f64().unwrap_or(0.0) / 2.0;
    if dot(sub(part.v[far], p1_after), along).abs() > half1 - REACH_MARGIN_MM {
        return Err(FunnelError::TooShort { vertex: far });
    }
    // Palm 2 flush on X, its end at its span's end by a vertex it shares with the resting or
    // goal edge.
    let (xa, xb) = part.ends(x);
    let x_len = dot(sub(xb, xa), sub(xb, xa)).sqrt();
    let x_dir = scale(sub(xb, xa), 1.0 / x_len);
    let half2 = task.palm_length_mm[1].to_f64().unwrap_or(0.0) / 2.0;
    let p2_centre = if touches(x) {
        add(x0.0, scale(x_dir, half2))
    } else if touches((x + 1) % n) {
        sub(x1.0, scale(x_dir, half2))
    } else {
        scale(add(xa, xb), 0.5)
    };
    let x_normal = part.normal_deg(x);
    let p2_at = |away: f64| (add(p2_centre, scale(unit(x_normal), away)), x_normal);
    let part_at = |th: f64| PartJson {
        x_mm: com[0],
        y_mm: com[1],
        theta_deg: th,
    };
    let pose = |th: f64, (centre, normal): (V2, f64)| Some(palm_pose(com, th, centre, normal));
    let p1_flush = (p1_centre, from_deg);
    // 1. Palm 2 round to its approach, high above the part, then in.
    let start = b.last().palm2.clone().expect("palm 2 backed away");
    let target = palm_pose(com, theta, p2_at(APPROACH_FROM_MM).0, x_normal);
    let high = com[1] + 150.0;
    let turn_by = diff(target.phi_deg, start.phi_deg);
    let waypoints = [
        (start.x_mm, high, start.phi_deg),
        (target.x_mm, high, start.phi_deg + turn_by),
        (target.x_mm, target.y_mm, start.phi_deg + turn_by),
    ];
    let mut cur = (start.x_mm, start.y_mm, start.phi_deg);
    for wp in waypoints {
        let k = count((wp.0 - cur.0).abs().max((wp.1 - cur.1).abs()), 20.0 * DT_S)
            .max(count(wp.2 - cur.2, TURN_RATE_DEG_S * DT_S));
        for i in 1..=k {
            let f = i as f64 / k as f64;
            let p2 = PoseJson {
                x_mm: cur.0 + f * (wp.0 - cur.0),
                y_mm: cur.1 + f * (wp.1 - cur.1),
                phi_deg: cur.2 + f * (wp.2 - cur.2),
            };
            b.push(pose(theta, p1_flush), Some(p2), part_at(theta));
        }
        cur = wp;
    }
    b.end_step("MOVE", "palm 2 moves round the part".into(), false);
    let k = count(APPROACH_FROM_MM, 1.6);
    for i in 1..=k {
        let away = APPROACH_FROM_MM * (1.0 - i as f64 / k as f64);
        b.push(
            pose(theta, p1_flush),
            pose(theta, p2_at(away)),
            part_at(theta),
        );
    }
    b.end_step(
        "APPROACH",
        format!("palm 2 comes in flush on edge {x}"),
        false,
    );
    // 2. TURN into the cradle.
    let turn = |b: &mut Builder, from: f64, to: f64, p1: (V2, f64), what: String| {
        let d = diff(to, from);
        let k = count(d, TURN_RATE_DEG_S * DT_S);
        for i in 1..=k {
            let th = from + d * i as f64 / k as f64;
            b.push(pose(th, p1), pose(th, p2_at(0.0)), part_at(th));
        }
        for _ in 0..(HOLD_S / DT_S) as usize {
            let th = from + d;
            b.push(pose(th, p1), pose(th, p2_at(0.0)), part_at(th));
        }
        b.end_step("TURN", what, false);
        from + d
    };
    let th2 = turn(
        b,
        theta,
        Part::theta_for(c.gravity_deg),
        p1_flush,
        format!(
            "TURN the part and both palms until gravity is at {}° in the part",
            c.gravity_deg
        ),
    );
    // 3. Palm 1 pivots about w.
    let k = count(swing, TURN_RATE_DEG_S * DT_S);
    for i in 1..=k {
        let a = swing * i as f64 / k as f64;
        let centre = add(w, turned(sub(p1_centre, w), a));
        b.push(
            pose(th2, (centre, from_deg + a)),
            pose(th2, p2_at(0.0)),
            part_at(th2),
        );
    }
    let p1_goal = (p1_after, from_deg + swing);
    for _ in 0..(HOLD_S / DT_S) as usize {
        b.push(pose(th2, p1_goal), pose(th2, p2_at(0.0)), part_at(th2));
    }
    b.end_step(
        "REGRIP",
        format!("REGRIP palm 1 about vertex {pivot} from flush on edge {edge} to edge {goal}"),
        false,
    );
    // 4. TURN on to the release.
    let release = c.release_gravity_deg;
    let th3 = turn(
        b,
        th2,
        Part::theta_for(release),
        p1_goal,
        format!(
            "TURN until palm 1 is {}° from horizontal",
            c.release_tilt_deg
        ),
    );
    // 5. Palm 2 leaves; palm 1 tilts back.
    let k = count(BACK_AWAY_MM, 1.2);
    for i in 1..=k {
        let away = BACK_AWAY_MM * i as f64 / k as f64;
        b.push(pose(th3, p1_goal), pose(th3, p2_at(away)), part_at(th3));
    }
    for _ in 0..25 {
        b.push(pose(th3, p1_goal), None, part_at(th3));
    }
    b.end_step("RELEASE", "palm 2 leaves".into(), false);
    let end = Part::theta_for(g_rest);
    let d = diff(end, th3);
    let k = count(d, TILT_BACK_RATE_DEG_S * DT_S);
    for i in 1..=k {
        let th = th3 + d * i as f64 / k as f64;
        b.push(pose(th, p1_goal), None, part_at(th));
    }
    b.end_step(
        "TILT BACK",
        "palm 1 tilts back to horizontal, carrying the part".into(),
        false,
    );
    Ok(c)
}

/// Confirms a cradle with exact arithmetic (the search above only chose it): the pivot's two
/// ends, the TURN into the cradle from the part resting on `edge`, the TURN out to the
/// release, the part resting on palm 1 alone there, and at the end of the TILT BACK. By the
/// arcs of [`crate::mechanics::frictionless_holds`], and since the resting point and the
/// friction needed move monotonically as palm 1 tilts back, the ends decide each step.
fn certify(task: &Task, edge: usize, c: &Cradle) -> Result<(), FunnelError> {
    use crate::mechanics::{frictionless_holds, rational_direction};
    use num_traits::{Signed, Zero};
    let v = task.part.vertices();
    let n = v.len();
    let end = |e: usize| (&v[e], &v[(e + 1) % n]);
    let inward = |e: usize| {
        let (a, b) = end(e);
        [&a[1] - &b[1], &b[0] - &a[0]]
    };
    let outward = |e: usize| {
        let [x, y] = inward(e);
        [-x, -y]
    };
    let contact = |p: &crate::task::Point, e: usize| (p.clone(), inward(e));
    let (x, goal) = (c.palm2_edge, task.goal_edge);
    // Palm 2's contacts: the ends of its span of X, exact rational points of the edge.
    let (xa, xb) = {
        let (a, b) = end(x);
        let at = |t: f64| {
            let t = BigRational::new(
                num_bigint::BigInt::from((t * 1000.0).round() as i64),
                num_bigint::BigInt::from(1000),
            );
            [&a[0] + &t * (&b[0] - &a[0]), &a[1] + &t * (&b[1] - &a[1])]
        };
        (at(c.palm2_span[0]), at(c.palm2_span[1]))
    };
    let (xa, xb) = (&xa, &xb);
    let w = &v[c.pivot];
    let g = rational_direction(c.gravity_deg);
    let fail = |what: String| Err(FunnelError::NotCertified(what));
    for (e, at) in [(edge, "start"), (goal, "end")] {
        let three = [contact(xa, x), contact(xb, x), contact(w, e)];
        if !frictionless_holds(&three, &g, true) {
            return fail(format!("the pivot's {at}"));
        }
    }
    let (ka, kb) = end(edge);
    if !frictionless_holds(
        &[contact(ka, edge), contact(kb, edge), contact(xa, x)],
        &outward(edge),
        false,
    ) {
        return fail(format!("the part resting on edge {edge}"));
    }
    let release = rational_direction(c.release_gravity_deg);
    let (ga, gb) = end(goal);
    let wedge = [
        contact(ga, goal),
        contact(gb, goal),
        contact(xa, x),
        contact(xb, x),
    ];
    let held = (0..4).any(|skip| {
        let mut three = wedge
            .iter()
            .enumerate()
            .filter(|(i, _)| *i != skip)
            .map(|(_, k)| k.clone());
        let three = [
            three.next().unwrap(),
            three.next().unwrap(),
            three.next().unwrap(),
        ];
        frictionless_holds(&three, &release, false)
    });
    if !held {
        return fail("the TURN's end at the release".into());
    }
    // Resting on the goal edge alone: the vertical through the centre of mass meets the edge
    // strictly inside it, and friction holds the tilt.
    let e = [&gb[0] - &ga[0], &gb[1] - &ga[1]];
    let rests = |d: &crate::task::Point| {
        let cross = |a: &[BigRational; 2], b: &[BigRational; 2]| &a[0] * &b[1] - &a[1] * &b[0];
        let ga = [ga[0].clone(), ga[1].clone()];
        let denom = cross(&e, d);
        if denom.is_zero() {
            return false;
        }
        let u = -cross(&ga, d) / denom;
        let out = outward(goal);
        let normal = &d[0] * &out[0] + &d[1] * &out[1];
        let tangent = &d[0] * &e[0] + &d[1] * &e[1];
        let mu = &task.friction[0];
        let len2 = &e[0] * &e[0] + &e[1] * &e[1];
        let out2 = &out[0] * &out[0] + &out[1] * &out[1];
        u.is_positive()
            && u < BigRational::from_integer(1.into())
            && normal.is_positive()
            && &tangent * &tangent * &out2 < mu * mu * &normal * &normal * &len2
    };
    if !rests(&release) {
        return fail("the part resting on palm 1 alone at the release".into());
    }
    if !rests(&outward(goal)) {
        return fail("the part resting on the goal edge at the end".into());
    }
    Ok(())
}

/// A palm's body as the engine builds it: its contact surface and, behind it, its thickness.
fn palm_body(p: &PoseJson, length_mm: f64, thickness_mm: f64) -> [V2; 4] {
    let n = unit(p.phi_deg);
    let t = [-n[1], n[0]];
    let c = [p.x_mm, p.y_mm];
    let (a, b) = (
        sub(c, scale(t, length_mm / 2.0)),
        add(c, scale(t, length_mm / 2.0)),
    );
    let back = scale(n, -thickness_mm);
    [a, b, add(b, back), add(a, back)]
}

/// The distance between two convex quadrilaterals, 0 when they overlap.
fn quad_distance(p: &[V2; 4], q: &[V2; 4]) -> f64 {
    let edges = |r: &[V2; 4]| {
        (0..4)
            .map(move |i| (r[i], r[(i + 1) % 4]))
            .collect::<Vec<_>>()
    };
    // Separating axes: the edge normals of both.
    let separated = edges(p).iter().chain(&edges(q)).any(|(a, b)| {
        let axis = [b[1] - a[1], a[0] - b[0]];
        let span = |r: &[V2; 4]| {
            r.iter()
                .map(|&v| dot(v, axis))
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
                    (lo.min(x), hi.max(x))
                })
        };
        let ((p0, p1), (q0, q1)) = (span(p), span(q));
        p1 < q0 || q1 < p0
    });
    if !separated {
        return 0.0;
    }
    let point_segment = |x: V2, (a, b): (V2, V2)| {
        let d = sub(b, a);
        let t = (dot(sub(x, a), d) / dot(d, d)).clamp(0.0, 1.0);
        let e = sub(x, add(a, scale(d, t)));
        dot(e, e).sqrt()
    };
    let mut best = f64::INFINITY;
    for e in edges(q) {
        for &v in p {
            best = best.min(point_segment(v, e));
        }
    }
    for e in edges(p) {
        for &v in q {
            best = best.min(point_segment(v, e));
        }
    }
    best
}

/// Whether the palms' bodies stay [`PALM_CLEARANCE_MM`] apart wherever both are there: the
/// engine lets kinematic palms pass through each other, real palms do not.
fn palms_apart(task: &Task, b: &Builder) -> Result<(), FunnelError> {
    let thickness = super::EngineSettings::default().palm_thickness_mm;
    let length = |i: usize| task.palm_length_mm[i].to_f64().unwrap_or(0.0);
    let mut step = 0;
    for (i, s) in b.samples.iter().enumerate() {
        while b.steps[step].trajectory_end < i {
            step += 1;
        }
        if let (Some(p1), Some(p2)) = (&s.palm1, &s.palm2) {
            let d = quad_distance(
                &palm_body(p1, length(0), thickness),
                &palm_body(p2, length(1), thickness),
            );
            if d < PALM_CLEARANCE_MM {
                return Err(FunnelError::PalmsMeet {
                    step,
                    kind: b.steps[step].kind.clone(),
                    t_s: s.t_s,
                });
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn palm_bodies_that_cross_are_at_distance_zero_and_apart_ones_at_their_gap() {
        let pose = |x_mm: f64, y_mm: f64, phi_deg: f64| PoseJson {
            x_mm,
            y_mm,
            phi_deg,
        };
        // Palm 1 horizontal, its body 4 mm below y = 0; palm 2 vertical through it, and then
        // 10 mm above it facing down (its body above its surface).
        let p1 = palm_body(&pose(0.0, 0.0, 90.0), 100.0, 4.0);
        let crossing = palm_body(&pose(0.0, 0.0, 180.0), 100.0, 4.0);
        let above = palm_body(&pose(0.0, 10.0, -90.0), 100.0, 4.0);
        assert_eq!(quad_distance(&p1, &crossing), 0.0);
        assert!((quad_distance(&p1, &above) - 10.0).abs() < 1e-9);
    }
}
