//! The executor: runs a plan file's dense trajectory in the engine and judges the outcome.
//!
//! The palms follow the trajectory (linearly interpolated between its samples, which are at
//! most a few tenths of a degree apart), perturbed by a trial's [`Perturbation`]; the part is
//! a dynamic body placed at the plan's start pose and left to the engine. The executor knows the
//! plan only through the file: any other simulator could do the same from it.

use std::str::FromStr;

use num_rational::BigRational;

use crate::algebra::to_f64;
use crate::plan::{
    table_edge, ControllerJson, PlanFile, PoseJson, Sample, Step, StepJudge, TABLE_LENGTH_MM,
};
use crate::task::Task;

use super::box2d::{Box2dEngine, Box2dSettings};
use super::engine::{Engine, EngineSettings};
use super::error::ExecutionError;
use super::palm2::{grips, Palm2Drive, Palm2Plan, SQUEEZE_RAMP_S};
use super::physics::{EngineKind, PhysicsEngine};
use super::physics::{PartShape, Pose2};

/// What differs in one trial from the world the plan assumed. Every error is constant over the
/// trial, as a calibration error would be.
#[derive(Clone, Debug, PartialEq)]
pub struct Perturbation {
    /// Each palm's position error, mm (world x and y).
    pub palm_offset_mm: [[f64; 2]; 2],
    /// Each palm's angle error, degrees (about the centre of its contact surface).
    pub palm_angle_deg: [f64; 2],
    /// Each palm's true friction coefficient over the planned one.
    pub friction_scale: [f64; 2],
    /// Where the part's true centre of mass is, relative to the planned one, mm (part frame).
    pub com_offset_mm: [f64; 2],
    /// The table's true friction coefficient over the planned one (when the part starts on a
    /// table).
    pub table_friction_scale: f64,
}

impl Default for Perturbation {
    /// The nominal world.
    fn default() -> Self {
        Perturbation {
            palm_offset_mm: [[0.0; 2]; 2],
            palm_angle_deg: [0.0; 2],
            friction_scale: [1.0; 2],
            com_offset_mm: [0.0; 2],
            table_friction_scale: 1.0,
        }
    }
}

/// How a plan is executed and judged.
#[derive(Clone, Debug, PartialEq)]
pub struct ExecuteOptions {
    /// Which engine runs the plan: rapier unless asked.
    pub engine_kind: EngineKind,
    /// The rapier engine's settings.
    pub engine: EngineSettings,
    /// The Box2D engine's settings.
    pub box2d: Box2dSettings,
    /// How long the palms hold still after the trajectory before the outcome is judged, s.
    pub settle_s: f64,
    /// During quasi-static steps, the part's pose must stay this close to the plan's, mm.
    pub track_mm: f64,
    /// See `track_mm`, degrees.
    pub track_deg: f64,
    /// At the end, the goal edge must lie flat on palm 1 within this angle, degrees.
    pub goal_deg: f64,
    /// The deliberate squeeze: palm 2 is driven this far along its normal, into the part,
    /// mm, while both palms grip. Statics leaves the internal force between two palms
    /// undetermined, and exact contact between two position-driven palms gives none. Default
    /// 0: with stiff contacts (see [`EngineSettings::contact_natural_frequency_hz`]) a few
    /// micrometres already press with many times the part's weight, and no squeeze we tried
    /// (1 µm to 0.3 mm) made the paper plans execute further.
    pub squeeze_mm: f64,
    /// How palm 2 is driven along its normal: by default as the plan file's controllers say.
    pub palm2: Palm2Drive,
}

impl Default for ExecuteOptions {
    fn default() -> Self {
        ExecuteOptions {
            engine_kind: EngineKind::Rapier,
            engine: EngineSettings::default(),
            box2d: Box2dSettings::default(),
            settle_s: 1.0,
            track_mm: 1.0,
            track_deg: 1.0,
            goal_deg: 2.0,
            squeeze_mm: 0.0,
            palm2: Palm2Drive::Plan,
        }
    }
}

impl ExecuteOptions {
    /// The defaults, run in `engine`.
    pub fn in_engine(engine: EngineKind) -> ExecuteOptions {
        ExecuteOptions {
            engine_kind: engine,
            ..ExecuteOptions::default()
        }
    }
}

/// The simulated state at one trajectory sample.
#[derive(Clone, Debug, PartialEq)]
pub struct SimSample {
    /// Time, s.
    pub t_s: f64,
    /// The part's simulated pose (its nominal centre of mass and θ).
    pub part: Pose2,
    /// Whether each palm touches the part.
    pub touching: [bool; 2],
}

/// Where the simulated part first left the plan.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Deviation {
    /// The step (index into the plan's steps).
    pub step: usize,
    /// Its kind, as in the plan file.
    pub kind: String,
    /// Time, s.
    pub t_s: f64,
    /// Distance of the simulated centre of mass from the planned one, mm.
    pub error_mm: f64,
    /// Difference of the orientations, degrees.
    pub error_deg: f64,
    /// Why, in words: which contacts were lost.
    pub why: String,
}

/// The result of executing a plan once.
#[derive(Clone, Debug, PartialEq)]
pub struct Execution {
    /// One simulated sample per trajectory sample.
    pub samples: Vec<SimSample>,
    /// The largest tracking error over the quasi-static steps: mm and degrees.
    pub max_error: (f64, f64),
    /// The first quasi-static sample where the part was farther from the plan than the
    /// tolerances, if any.
    pub first_deviation: Option<Deviation>,
    /// How far the part was from the plan's pose at each step's end, mm and degrees: `None`
    /// for the steps after the part was lost.
    pub step_end_errors: Vec<Option<(f64, f64)>>,
    /// The part's pose after settling.
    pub final_pose: Pose2,
    /// `None` on success; otherwise why the part did not end on its goal edge.
    pub failure: Option<ExecutionFailure>,
}

impl Execution {
    /// Whether the part ended resting on palm 1 on the goal edge, palm 1 horizontal.
    pub fn succeeded(&self) -> bool {
        self.failure.is_none()
    }

    /// The largest distance and the largest angle of the part from the plan at a step's end,
    /// each with its step; `None` if no step ended.
    pub fn worst_step_end(&self) -> Option<((f64, usize), (f64, usize))> {
        let ends = self
            .step_end_errors
            .iter()
            .enumerate()
            .filter_map(|(k, e)| e.map(|e| (k, e)));
        ends.fold(None, |worst, (k, (mm, deg))| {
            let ((wmm, kmm), (wdeg, kdeg)) = worst.unwrap_or(((mm, k), (deg, k)));
            Some((
                if mm > wmm { (mm, k) } else { (wmm, kmm) },
                if deg > wdeg { (deg, k) } else { (wdeg, kdeg) },
            ))
        })
    }
}

/// A part this far from its planned position, mm, has fallen away from the palms.
const LOST_MM: f64 = 100.0;

fn number(field: &str, text: &str) -> Result<f64, ExecutionError> {
    let x = BigRational::from_str(text).map_err(|e| ExecutionError {
        field: field.to_string(),
        reason: format!("{text:?} is not an exact number ({e})"),
    })?;
    Ok(to_f64(&x))
}

/// The plan's world in f64: the part relative to its centre of mass, friction, palm lengths.
#[derive(Clone, Debug, PartialEq)]
struct World {
    part: PartShape,
    friction: [f64; 2],
    palm_length_mm: [f64; 2],
    /// The table's friction, when the part starts on a table.
    table_mu: Option<f64>,
}

impl World {
    fn new(plan: &PlanFile) -> Result<World, ExecutionError> {
        let t = &plan.task;
        let com = [
            number("task.center_of_mass_mm[0]", &t.center_of_mass_mm[0])?,
            number("task.center_of_mass_mm[1]", &t.center_of_mass_mm[1])?,
        ];
        let vertices_mm = t
            .vertices_mm
            .iter()
            .enumerate()
            .map(|(k, v)| {
                Ok([
                    number(&format!("task.vertices_mm[{k}][0]"), &v[0])? - com[0],
                    number(&format!("task.vertices_mm[{k}][1]"), &v[1])? - com[1],
                ])
            })
            .collect::<Result<Vec<_>, ExecutionError>>()?;
        if t.goal_edge >= vertices_mm.len() {
            return Err(ExecutionError {
                field: "task.goal_edge".into(),
                reason: format!("the part has only {} edges", vertices_mm.len()),
            });
        }
        let per_palm = |name: &str, v: &[String; 2]| -> Result<[f64; 2], ExecutionError> {
            Ok([
                number(&format!("task.{name}[0]"), &v[0])?,
                number(&format!("task.{name}[1]"), &v[1])?,
            ])
        };
        Ok(World {
            part: PartShape {
                vertices_mm,
                center_of_mass_mm: [0.0; 2],
            },
            friction: per_palm("friction", &t.friction)?,
            palm_length_mm: per_palm("palm_length_mm", &t.palm_length_mm)?,
            table_mu: t
                .table
                .as_ref()
                .map(|table| number("task.table.mu", &table.mu))
                .transpose()?,
        })
    }
}

fn pose(p: &PoseJson) -> Pose2 {
    Pose2::new(p.x_mm, p.y_mm, p.phi_deg)
}

/// The difference of two angles in degrees, in (−180, 180].
fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(360.0);
    if d > 180.0 {
        d - 360.0
    } else {
        d
    }
}

fn lerp(a: Pose2, b: Pose2, s: f64) -> Pose2 {
    Pose2::new(
        a.x_mm + s * (b.x_mm - a.x_mm),
        a.y_mm + s * (b.y_mm - a.y_mm),
        a.angle_deg + s * angle_diff(b.angle_deg, a.angle_deg),
    )
}

/// Where palm `palm` really goes when the plan says `p`: pressed `press_mm` along its normal,
/// then off by the trial's errors.
fn perturbed(p: Pose2, palm: usize, w: &Perturbation, press_mm: f64) -> Pose2 {
    let press = press_mm;
    let (s, c) = p.angle_deg.to_radians().sin_cos();
    Pose2::new(
        p.x_mm + press * c + w.palm_offset_mm[palm][0],
        p.y_mm + press * s + w.palm_offset_mm[palm][1],
        p.angle_deg + w.palm_angle_deg[palm],
    )
}

/// A trajectory sample as the executor runs it.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Point {
    t_s: f64,
    palms: [Option<Pose2>; 2],
    part: Pose2,
}

/// A step's stretch of the trajectory.
#[derive(Clone, Debug, PartialEq)]
struct Span {
    kind: String,
    /// Only its end is compared with the plan (the TILT's slide, a release's fall).
    dynamic: bool,
    /// The index of its last sample.
    end: usize,
}

/// One palm's flat in the engine: palm 1's, or one of palm 2's two (rigid and compliant).
struct Flat<B> {
    /// 0 for palm 1, 1 for palm 2.
    palm: usize,
    body: B,
    /// For palm 2's flats: whether this is the compliant one.
    soft: Option<bool>,
    /// Whether it follows the trajectory (else it is placed when its palm comes back).
    driven: bool,
    /// Whether it can touch the part.
    enabled: bool,
}

impl<B> Flat<B> {
    /// Whether this flat touches the part in a step whose palm 2 is compliant or not.
    fn serves(&self, compliant: bool) -> bool {
        self.soft.is_none_or(|soft| soft == compliant)
    }
}

/// Executes a plan file once in the world `w`.
pub fn execute(
    plan: &PlanFile,
    w: &Perturbation,
    options: &ExecuteOptions,
) -> Result<Execution, ExecutionError> {
    if let Palm2Drive::Compliant(c) = &options.palm2 {
        c.validate().map_err(|e| {
            let (field, reason) = e.split_once(": ").unwrap_or(("palm2_compliance", &e));
            ExecutionError {
                field: field.into(),
                reason: reason.into(),
            }
        })?;
    }
    let world = World::new(plan)?;
    if plan.trajectory.is_empty() {
        return Err(ExecutionError {
            field: "trajectory".into(),
            reason: "is empty".into(),
        });
    }
    let palm2 = Palm2Plan::new(
        &options.palm2,
        plan.steps
            .iter()
            .map(|s| (s.kind.as_str(), s.controller.as_ref())),
    )?;
    let points: Vec<Point> = plan
        .trajectory
        .iter()
        .map(|s| Point {
            t_s: s.t_s,
            palms: [s.palm1.as_ref().map(pose), s.palm2.as_ref().map(pose)],
            part: Pose2::new(s.part.x_mm, s.part.y_mm, s.part.theta_deg),
        })
        .collect();
    let spans: Vec<Span> = plan
        .steps
        .iter()
        .map(|s| Span {
            kind: s.kind.clone(),
            dynamic: s.needs_simulation,
            end: s.trajectory_end,
        })
        .collect();
    run(
        &world,
        &points,
        &spans,
        &palm2,
        w,
        options,
        Some(plan.task.goal_edge),
    )
}

/// Runs a trajectory in the engine `options` name (see [`run_in`]); `Err` if the engine cannot
/// be set up or the part is not a convex polygon it accepts.
fn run(
    world: &World,
    points: &[Point],
    spans: &[Span],
    palm2: &Palm2Plan,
    w: &Perturbation,
    options: &ExecuteOptions,
    goal: Option<usize>,
) -> Result<Execution, ExecutionError> {
    let execution = match options.engine_kind {
        EngineKind::Rapier => run_in(
            Engine::new(&options.engine),
            world,
            points,
            spans,
            palm2,
            w,
            options,
            goal,
        ),
        EngineKind::Box2d => {
            let engine = Box2dEngine::new(&options.box2d).map_err(|reason| ExecutionError {
                field: "engine".into(),
                reason: format!("Box2D cannot start: {reason}"),
            })?;
            run_in(engine, world, points, spans, palm2, w, options, goal)
        }
    };
    execution.ok_or_else(|| ExecutionError {
        field: "task.vertices_mm".into(),
        reason: "is not a convex polygon".into(),
    })
}

/// Runs a trajectory in `engine` from rest at its first sample; judges the goal after settling
/// when `goal` names the goal edge. `None` if the trajectory is empty or the part is not a
/// convex polygon.
#[allow(clippy::too_many_arguments)]
fn run_in<E: PhysicsEngine>(
    mut engine: E,
    world: &World,
    points: &[Point],
    spans: &[Span],
    palm2: &Palm2Plan,
    w: &Perturbation,
    options: &ExecuteOptions,
    goal: Option<usize>,
) -> Option<Execution> {
    let first = points.first()?;
    let _span =
        tracing::debug_span!("execute", samples = points.len(), steps = spans.len()).entered();
    let mut part_shape = world.part.clone();
    part_shape.center_of_mass_mm = w.com_offset_mm;
    let part = engine.add_part(&part_shape, first.part)?;
    if let Some(mu) = world.table_mu {
        // Where the plan put it: the trials' errors move the palms, not the table.
        let (edge, top) = table_edge(world.palm_length_mm[0]);
        engine.add_fixed(
            TABLE_LENGTH_MM,
            mu * w.table_friction_scale,
            Pose2::new(edge + TABLE_LENGTH_MM / 2.0, top, 90.0),
        );
    }
    // Palm 1's flat; palm 2's rigid flat for the steps that drive it by position, and its
    // compliant one for the steps that drive it by force.
    let place = |i: usize| {
        perturbed(
            first.palms[i].unwrap_or(Pose2::new(0.0, -1e4, 90.0)),
            i,
            w,
            0.0,
        )
    };
    let mu = |i: usize| world.friction[i] * w.friction_scale[i];
    let mut flats = vec![Flat {
        palm: 0,
        body: engine.add_palm(world.palm_length_mm[0], mu(0), place(0)),
        soft: None,
        driven: false,
        enabled: false,
    }];
    if spans.is_empty() || (0..spans.len()).any(|k| !palm2.compliant(k)) {
        let body = engine.add_palm(world.palm_length_mm[1], mu(1), place(1));
        flats.push(Flat {
            palm: 1,
            body,
            soft: Some(false),
            driven: false,
            enabled: false,
        });
    }
    let give_mm_per_weight = palm2.give_mm_per_weight.unwrap_or(1.0);
    if (0..spans.len()).any(|k| palm2.compliant(k)) {
        let mass = part_shape.mass_kg();
        let stiffness = mass * engine.gravity_m_s2() / give_mm_per_weight;
        let body = engine.add_compliant_palm(
            world.palm_length_mm[1],
            mu(1),
            place(1),
            mass / 5.0,
            stiffness,
        );
        flats.push(Flat {
            palm: 1,
            body,
            soft: Some(true),
            driven: false,
            enabled: false,
        });
    }
    for f in &mut flats {
        f.driven = first.palms[f.palm].is_some();
        f.enabled = f.driven && f.serves(palm2.compliant(0));
        engine.set_present(f.body, f.enabled);
    }
    // The step each sample belongs to, and when each step starts and ends.
    let mut step_of = vec![0; points.len()];
    let mut k = 0;
    for (i, s) in step_of.iter_mut().enumerate() {
        while k + 1 < spans.len() && spans[k].end < i {
            k += 1;
        }
        *s = k;
    }
    let start_of = |k: usize| {
        if k == 0 {
            0.0
        } else {
            points[spans[k - 1].end].t_s
        }
    };
    let end_of = |k: usize| points[spans[k].end.min(points.len() - 1)].t_s;
    // The squeeze holds while both palms grip, ramped in and out over SQUEEZE_RAMP_S so
    // the palm does not jump.
    let gripping: Vec<usize> = (0..spans.len())
        .filter(|&k| grips(&spans[k].kind))
        .collect();
    let (grip_start, grip_end) = match (gripping.first(), gripping.last()) {
        (Some(&a), Some(&b)) => (start_of(a), end_of(b)),
        _ => (f64::INFINITY, f64::NEG_INFINITY),
    };
    let grip = |t: f64| {
        ((t - grip_start) / SQUEEZE_RAMP_S)
            .min((grip_end - t) / SQUEEZE_RAMP_S)
            .clamp(0.0, 1.0)
    };
    let dt = engine.dt_s();
    let mut samples = Vec::with_capacity(points.len());
    let mut max_error = (0.0f64, 0.0f64);
    let mut first_deviation = None;
    let mut step_end_errors = vec![None; spans.len()];
    let mut t = 0.0;
    let mut step_count: u64 = 0;
    let record = |engine: &mut E, flats: &[Flat<E::Body>], t_s: f64| SimSample {
        t_s,
        part: engine.pose(part),
        touching: [0, 1].map(|j| {
            flats
                .iter()
                .any(|f| f.palm == j && f.enabled && engine.touching(part, f.body))
        }),
    };
    samples.push(record(&mut engine, &flats, first.t_s));
    for i in 1..points.len() {
        let (a, b) = (&points[i - 1], &points[i]);
        let span = b.t_s - a.t_s;
        while t < b.t_s - first.t_s - dt / 2.0 {
            step_count += 1;
            t = step_count as f64 * dt;
            let now = first.t_s + t;
            let s = if span > 0.0 {
                ((now - a.t_s) / span).clamp(0.0, 1.0)
            } else {
                1.0
            };
            let k = step_of[i];
            for f in &mut flats {
                let j = f.palm;
                match (a.palms[j], b.palms[j]) {
                    (Some(pa), Some(pb)) => {
                        let press = if j == 1 {
                            options.squeeze_mm * grip(now)
                        } else {
                            0.0
                        };
                        if f.soft == Some(true) {
                            let force = palm2.force_at(k, now, start_of(k), end_of(k));
                            engine.set_preload(f.body, force * give_mm_per_weight);
                        }
                        let target = perturbed(lerp(pa, pb, s), j, w, press);
                        let on = f.serves(palm2.compliant(k));
                        // A flat that comes into play is placed where the palm is (an engine
                        // may not have moved it while it was out), then driven.
                        if f.driven && (f.enabled || !on) {
                            engine.drive_palm(f.body, target);
                        } else {
                            engine.place_palm(f.body, target);
                            f.driven = true;
                        }
                        if on != f.enabled {
                            engine.set_present(f.body, on);
                            f.enabled = on;
                        }
                    }
                    _ => {
                        if f.driven || f.enabled {
                            engine.set_present(f.body, false);
                            f.driven = false;
                            f.enabled = false;
                        }
                    }
                }
            }
            engine.step();
        }
        let sim = record(&mut engine, &flats, b.t_s);
        let step = step_of[i];
        let s = &spans[step];
        if step != step_of[i - 1] {
            tracing::trace!(step, kind = %s.kind, t_s = a.t_s, "step begins");
        }
        let error_mm = (sim.part.x_mm - b.part.x_mm).hypot(sim.part.y_mm - b.part.y_mm);
        if i == s.end {
            step_end_errors[step] = Some((
                error_mm,
                angle_diff(sim.part.angle_deg, b.part.angle_deg).abs(),
            ));
        }
        // A dynamic step is compared with the plan only once it has settled, at its end.
        if !s.dynamic || i == s.end {
            let error_deg = angle_diff(sim.part.angle_deg, b.part.angle_deg).abs();
            max_error = (max_error.0.max(error_mm), max_error.1.max(error_deg));
            if first_deviation.is_none()
                && (error_mm > options.track_mm || error_deg > options.track_deg)
            {
                let d = Deviation {
                    step,
                    kind: s.kind.clone(),
                    t_s: b.t_s,
                    error_mm,
                    error_deg,
                    why: why(&sim, b.palms),
                };
                tracing::debug!(
                    step,
                    kind = %d.kind,
                    t_s = d.t_s,
                    error_mm,
                    error_deg,
                    why = %d.why,
                    "the part left the plan"
                );
                first_deviation = Some(d);
            }
        }
        samples.push(sim);
        if error_mm > LOST_MM {
            // Nothing the palms do can bring it back: stop simulating a free fall.
            tracing::debug!(step, kind = %s.kind, t_s = b.t_s, error_mm, "the part is lost");
            return Some(Execution {
                final_pose: engine.pose(part),
                samples,
                max_error,
                first_deviation,
                step_end_errors,
                failure: Some(ExecutionFailure::Lost { step, t_s: b.t_s }),
            });
        }
    }
    let failure = match goal {
        Some(goal_edge) => {
            // Hold still and let the part settle.
            for _ in 0..(options.settle_s / dt).round() as usize {
                engine.step();
            }
            let last = points.last().unwrap_or(first);
            judge(
                &mut engine,
                part,
                flats[0].body,
                world,
                goal_edge,
                last,
                options,
            )
        }
        None => None,
    };
    tracing::debug!(
        max_error_mm = max_error.0,
        max_error_deg = max_error.1,
        outcome = failure.as_ref().map_or("success", |f| f.kind()),
        "executed"
    );
    Some(Execution {
        final_pose: engine.pose(part),
        samples,
        max_error,
        first_deviation,
        step_end_errors,
        failure,
    })
}

/// The physics engine as the planner's [`StepJudge`]: each candidate step runs from rest at
/// its planned start in the nominal world, and is accepted when the part stays within the
/// tracking tolerances of the plan (quasi-static steps throughout, dynamic ones at their
/// settled end).
#[derive(Debug)]
pub struct SimJudge {
    world: World,
    options: ExecuteOptions,
    dynamic_only: bool,
}

impl SimJudge {
    /// A judge for `task` (with its true friction, not the planner's pessimistic one).
    pub fn new(task: &Task, options: &ExecuteOptions) -> SimJudge {
        let part = &task.part;
        let vertices_mm = part
            .vertices()
            .iter()
            .map(|v| [to_f64(&v[0]), to_f64(&v[1])])
            .collect();
        SimJudge {
            world: World {
                part: PartShape {
                    vertices_mm,
                    center_of_mass_mm: [0.0; 2],
                },
                friction: task.friction.each_ref().map(to_f64),
                palm_length_mm: task.palm_length_mm.each_ref().map(to_f64),
                table_mu: task.table.as_ref().map(|t| to_f64(&t.mu)),
            },
            options: options.clone(),
            dynamic_only: false,
        }
    }

    /// The same judge, but it wants only step sequences with a dynamic step in them (the
    /// TILT's slide and catch, a gravity release): the planner accepts the quasi-static rest
    /// unsimulated.
    pub fn dynamic_only(self) -> SimJudge {
        SimJudge {
            dynamic_only: true,
            ..self
        }
    }
}

impl StepJudge for SimJudge {
    fn wants(&self, steps: &[Step]) -> bool {
        !self.dynamic_only || steps.iter().any(Step::needs_simulation)
    }

    fn accepts(&self, steps: &[Step], samples: &[Sample], ends: &[usize]) -> bool {
        let mut t = 0.0;
        let points: Vec<Point> = samples
            .iter()
            .map(|s| {
                t += s.dt_s;
                let f = &s.frame;
                Point {
                    t_s: t,
                    palms: f
                        .palms
                        .map(|p| p.map(|p| Pose2::new(p.x_mm, p.y_mm, p.phi_deg))),
                    part: Pose2::new(f.part.x_mm, f.part.y_mm, f.part.theta_deg),
                }
            })
            .collect();
        let spans: Vec<Span> = steps
            .iter()
            .zip(ends)
            .map(|(s, &end)| Span {
                kind: s.name().to_string(),
                dynamic: s.needs_simulation(),
                end,
            })
            .collect();
        // The controller the plan file will record for the certified search's steps.
        let position = ControllerJson::position();
        let Ok(palm2) = Palm2Plan::new(
            &self.options.palm2,
            spans.iter().map(|s| (s.kind.as_str(), Some(&position))),
        ) else {
            return false;
        };
        run(
            &self.world,
            &points,
            &spans,
            &palm2,
            &Perturbation::default(),
            &self.options,
            None,
        )
        .is_ok_and(|e| e.first_deviation.is_none() && e.failure.is_none())
    }
}

/// The contacts at a deviation, in words.
fn why(sim: &SimSample, palms: [Option<Pose2>; 2]) -> String {
    let lost: Vec<String> = (0..2)
        .filter(|&i| palms[i].is_some() && !sim.touching[i])
        .map(|i| format!("palm {}", i + 1))
        .collect();
    if lost.is_empty() {
        "the part slipped or turned while touching its palms".into()
    } else {
        format!("the part lost contact with {}", lost.join(" and "))
    }
}

/// Why the part did not end resting on palm 1 on its goal edge.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ExecutionFailure {
    /// The part fell away from the palms during the trajectory.
    #[error("the part fell away from the palms in step {step} (t = {t_s:.2} s)")]
    Lost {
        /// The step.
        step: usize,
        /// When it was first 100 mm from its planned position, s.
        t_s: f64,
    },
    /// The trajectory ends with palm 1 away.
    #[error("palm 1 is away at the end of the trajectory")]
    PalmOneAway,
    /// The trajectory ends with palm 1 not horizontal.
    #[error("palm 1 ends at φ₁ = {phi_deg:.2}°, not horizontal")]
    PalmOneTilted {
        /// φ₁ at the end, degrees.
        phi_deg: f64,
    },
    /// The trajectory ends with palm 2 still there.
    #[error("palm 2 has not left at the end of the trajectory")]
    PalmTwoStays,
    /// The part had not come to rest after settling.
    #[error("the part is still moving after settling ({speed_mm_s:.1} mm/s, {turn_deg_s:.1}°/s)")]
    StillMoving {
        /// mm/s.
        speed_mm_s: f64,
        /// °/s.
        turn_deg_s: f64,
    },
    /// The part does not touch palm 1.
    #[error("the part fell off palm 1 (it ends at ({x_mm:.1}, {y_mm:.1}) mm)")]
    FellOff {
        /// Where it ended, mm.
        x_mm: f64,
        /// See `x_mm`.
        y_mm: f64,
    },
    /// The part rests on another edge.
    #[error("the part rests on edge {edge}, not the goal edge")]
    WrongEdge {
        /// The edge it rests on.
        edge: usize,
    },
    /// The goal edge is down but not flat on palm 1.
    #[error("the goal edge is {deg:.1}° from flat on palm 1")]
    GoalTilted {
        /// Degrees.
        deg: f64,
    },
}

impl ExecutionFailure {
    /// A short name of the kind of failure, for counting failure modes.
    pub fn kind(&self) -> &'static str {
        match self {
            ExecutionFailure::Lost { .. } => "fell away",
            ExecutionFailure::PalmOneAway => "palm 1 away",
            ExecutionFailure::PalmOneTilted { .. } => "palm 1 not horizontal",
            ExecutionFailure::PalmTwoStays => "palm 2 stays",
            ExecutionFailure::StillMoving { .. } => "still moving",
            ExecutionFailure::FellOff { .. } => "fell off palm 1",
            ExecutionFailure::WrongEdge { .. } => "wrong edge",
            ExecutionFailure::GoalTilted { .. } => "goal edge not flat",
        }
    }
}

/// `None` if the part rests on palm 1 on the goal edge with palm 1 horizontal; otherwise why
/// not.
fn judge<E: PhysicsEngine>(
    engine: &mut E,
    part: E::Body,
    palm1: E::Body,
    world: &World,
    goal_edge: usize,
    last: &Point,
    options: &ExecuteOptions,
) -> Option<ExecutionFailure> {
    let Some(p1) = &last.palms[0] else {
        return Some(ExecutionFailure::PalmOneAway);
    };
    if angle_diff(p1.angle_deg, 90.0).abs() > 0.5 {
        return Some(ExecutionFailure::PalmOneTilted {
            phi_deg: p1.angle_deg,
        });
    }
    if last.palms[1].is_some() {
        return Some(ExecutionFailure::PalmTwoStays);
    }
    let p = engine.pose(part);
    let v = engine.velocity(part);
    if v.x_mm.hypot(v.y_mm) > 1.0 || v.angle_deg.abs() > 1.0 {
        return Some(ExecutionFailure::StillMoving {
            speed_mm_s: v.x_mm.hypot(v.y_mm),
            turn_deg_s: v.angle_deg,
        });
    }
    if !engine.touching(part, palm1) {
        return Some(ExecutionFailure::FellOff {
            x_mm: p.x_mm,
            y_mm: p.y_mm,
        });
    }
    // The edge whose outward normal points most nearly down is the one it rests on.
    let n = world.part.vertices_mm.len();
    let down = |k: usize| {
        let (a, b) = (
            world.part.vertices_mm[k],
            world.part.vertices_mm[(k + 1) % n],
        );
        // Counter-clockwise vertices: an edge's outward normal points down exactly when the
        // edge runs along +x.
        let edge_deg = (b[1] - a[1]).atan2(b[0] - a[0]).to_degrees() + p.angle_deg;
        angle_diff(edge_deg, 0.0).abs()
    };
    let rests_on = (0..n)
        .min_by(|&a, &b| down(a).total_cmp(&down(b)))
        .unwrap_or(0);
    if rests_on != goal_edge {
        return Some(ExecutionFailure::WrongEdge { edge: rests_on });
    }
    let tilt = down(goal_edge);
    (tilt > options.goal_deg).then_some(ExecutionFailure::GoalTilted { deg: tilt })
}
