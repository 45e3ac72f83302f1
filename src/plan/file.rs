//! The plan file (docs/MECHANICS.md §9): the task echoed, the steps with their exact data and
//! certificates, a frame per step for drawing, and the dense palm trajectory at quasi-static
//! speeds with the expected part pose. Its JSON Schema is `schemas/plan.schema.json`.
//!
//! Exact values are written as text: a rational tan-half `p/q` (or `inf` for 180°), with the
//! angle in degrees beside it for reading; algebraic cuts as their canonical text. The same
//! task and options give a byte-identical file: everything is computed deterministically and
//! floats are rounded to fixed decimals.

use serde::{Deserialize, Serialize};

use crate::algebra::{Angle, KernelChoice};
use crate::arrangement::angle_text;
use crate::mechanics::{ContactKind, StaticLabel};
use crate::task::{Decimal, Margins, PartFile, PerPalm, Task, TaskError, TaskFile, XY};
use num_rational::BigRational;
use num_traits::Signed;

use super::controller::ControllerJson;
use super::motion::{Certificate, Config, MotionKind};
use super::step::{Plan, ReleaseMode, Step};
use super::world::{Frame, Kinematics, Sample, Violation};

/// The format name and version written into every plan file.
pub const PLAN_FORMAT: &str = "twopalm-plan/1";

/// An exact angle in a plan file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AngleJson {
    /// The exact tan-half: `p/q`, `inf` (180°), or `root k of P(t) (…°)` for an algebraic one
    /// (a configuration's is then a flush angle, a root of `a·t² + b·t − a`).
    pub tan_half: String,
    /// Degrees, rounded to 6 decimals, for reading.
    pub deg: f64,
}

fn round(x: f64, places: i32) -> f64 {
    let k = 10f64.powi(places);
    let r = (x * k).round() / k;
    // No negative zero in the file.
    if r == 0.0 {
        0.0
    } else {
        r
    }
}

impl From<&Angle> for AngleJson {
    fn from(a: &Angle) -> Self {
        let tan_half = match a {
            Angle::HalfTurn => "inf".to_string(),
            Angle::TanHalf(t) => match t.as_rational() {
                Some(r) => r.to_string(),
                None => angle_text(a),
            },
        };
        AngleJson {
            tan_half,
            deg: round(a.to_degrees(), 6),
        }
    }
}

/// A configuration `(θ, φ₁, φ₂)` in a plan file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConfigJson {
    /// The part's orientation.
    #[serde(deserialize_with = "crate::task::object")]
    pub theta: AngleJson,
    /// Palm 1's normal angle.
    #[serde(deserialize_with = "crate::task::object")]
    pub phi1: AngleJson,
    /// Palm 2's normal angle.
    #[serde(deserialize_with = "crate::task::object")]
    pub phi2: AngleJson,
}

impl From<&Config> for ConfigJson {
    fn from(c: &Config) -> Self {
        ConfigJson {
            theta: (&c.theta).into(),
            phi1: (&c.phi[0]).into(),
            phi2: (&c.phi[1]).into(),
        }
    }
}

/// One piece of a certificate.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PieceJson {
    /// The rational sample of the moving coordinate inside the piece.
    #[serde(deserialize_with = "crate::task::object")]
    pub sample: AngleJson,
    /// The contacts there.
    pub contacts: Vec<ContactKind>,
    /// The label there (hexadecimal digit, or `-` without equilibrium).
    pub label: String,
}

/// A motion's certificate in a plan file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CertificateJson {
    /// Where boundary polynomials vanish along the motion, in order.
    #[serde(deserialize_with = "crate::task::objects")]
    pub cuts: Vec<AngleJson>,
    /// The pieces between cuts.
    #[serde(deserialize_with = "crate::task::objects")]
    pub pieces: Vec<PieceJson>,
    /// The labels at the start and the end.
    pub ends: [String; 2],
}

fn label(l: &StaticLabel) -> String {
    l.letter().to_string()
}

impl From<&Certificate> for CertificateJson {
    fn from(c: &Certificate) -> Self {
        CertificateJson {
            cuts: c.cuts.iter().map(AngleJson::from).collect(),
            pieces: c
                .pieces
                .iter()
                .map(|p| PieceJson {
                    sample: (&p.sample).into(),
                    contacts: p.contacts.clone(),
                    label: label(&p.label),
                })
                .collect(),
            ends: c.ends.each_ref().map(label),
        }
    }
}

/// One step in a plan file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StepJson {
    /// `TILT`, `REGRIP`, `ROTATE`, `TURN`, `SLIDE`, `RELEASE` or `TILT BACK`.
    pub kind: String,
    /// The palm that acts (1 or 2), when one does.
    pub palm: Option<usize>,
    /// The step in words.
    pub description: String,
    /// Whether only simulation can confirm it (the TILT's slide, a gravity release's fall).
    pub needs_simulation: bool,
    /// The configuration before (absent before the TILT and after the release).
    #[serde(default, deserialize_with = "crate::task::optional_object")]
    pub start: Option<ConfigJson>,
    /// The configuration after.
    #[serde(default, deserialize_with = "crate::task::optional_object")]
    pub end: Option<ConfigJson>,
    /// For REGRIP, ROTATE and TURN: the direction (`true` counter-clockwise).
    pub ccw: Option<bool>,
    /// For SLIDE: the slip along the palm, mm, and whether the other palm drags the part.
    pub slide_mm: Option<f64>,
    /// See `slide_mm`.
    pub drag: Option<bool>,
    /// For a gravity release: the vertex the part pivots on.
    pub pivot: Option<usize>,
    /// For REGRIP and ROTATE: the certificate. Other steps are certified by exact tests the
    /// checker repeats from `start` and `end` alone.
    #[serde(default, deserialize_with = "crate::task::optional_object")]
    pub certificate: Option<CertificateJson>,
    /// The index in `trajectory` of the step's last sample.
    pub trajectory_end: usize,
    /// How the palms are driven through the step; absent in files written before plans
    /// recorded it, which executors run with both palms rigid.
    #[serde(default, deserialize_with = "crate::task::optional_object")]
    pub controller: Option<ControllerJson>,
}

impl StepJson {
    /// A step of kind `kind` that ends at trajectory sample `trajectory_end`, with no palm,
    /// configurations or certificate.
    pub fn bare(
        kind: &str,
        description: String,
        needs_simulation: bool,
        trajectory_end: usize,
    ) -> StepJson {
        StepJson {
            kind: kind.into(),
            palm: None,
            description,
            needs_simulation,
            start: None,
            end: None,
            ccw: None,
            slide_mm: None,
            drag: None,
            pivot: None,
            certificate: None,
            trajectory_end,
            controller: None,
        }
    }
}

/// A trajectory sample.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SampleJson {
    /// Time from the start, s (3 decimals).
    pub t_s: f64,
    /// Palm 1's pose, or `null` while it is away.
    #[serde(default, deserialize_with = "crate::task::optional_object")]
    pub palm1: Option<PoseJson>,
    /// Palm 2's pose, or `null` while it is away.
    #[serde(default, deserialize_with = "crate::task::optional_object")]
    pub palm2: Option<PoseJson>,
    /// The expected part pose.
    #[serde(deserialize_with = "crate::task::object")]
    pub part: PartJson,
}

/// A palm pose: centre of its contact surface and normal angle.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PoseJson {
    /// mm (3 decimals).
    pub x_mm: f64,
    /// mm (3 decimals).
    pub y_mm: f64,
    /// Degrees (4 decimals).
    pub phi_deg: f64,
}

/// A part pose: centre of mass and orientation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PartJson {
    /// mm (3 decimals).
    pub x_mm: f64,
    /// mm (3 decimals).
    pub y_mm: f64,
    /// Degrees (4 decimals).
    pub theta_deg: f64,
}

/// The task as the plan file echoes it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TaskJson {
    /// Its name.
    pub name: String,
    /// The vertices as given, mm (exact decimals as text).
    pub vertices_mm: Vec<[String; 2]>,
    /// The centre of mass, mm (exact).
    pub center_of_mass_mm: [String; 2],
    /// μ₁ and μ₂ (exact).
    pub friction: [String; 2],
    /// Usable palm lengths, mm (exact).
    pub palm_length_mm: [String; 2],
    /// The start edge.
    pub start_edge: usize,
    /// The goal edge.
    pub goal_edge: usize,
    /// The planning margins, when they are not the defaults (exact). The checker needs them:
    /// the certificates are decided with friction divided by the friction factor.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "crate::task::optional_object"
    )]
    pub margins: Option<MarginsJson>,
    /// The table the part starts on, when it starts on one (exact).
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "crate::task::optional_object"
    )]
    pub table: Option<TableJson>,
}

/// The table as the plan file echoes it (exact decimals as text).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TableJson {
    /// Friction between the part and the table.
    pub mu: String,
    /// The gap between the table's edge and the part at the start, mm.
    pub x_mm: String,
}

/// The planning margins as the plan file echoes them (exact decimals as text).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MarginsJson {
    /// How far past palm 1's friction angle the TILT goes, degrees.
    pub tilt_deg: String,
    /// Angular distance every planned configuration keeps from a label boundary, degrees.
    pub boundary_deg: String,
    /// Equilibria are certified with friction divided by this.
    pub friction_factor: String,
}

/// A whole plan file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanFile {
    /// [`PLAN_FORMAT`].
    pub format: String,
    /// The task.
    #[serde(deserialize_with = "crate::task::object")]
    pub task: TaskJson,
    /// How far the part slides down palm 1 in the TILT, mm.
    pub catch_gap_mm: f64,
    /// The kernel that planned it ([`Plan::kernel`]). Written only when it is not the exact
    /// kernel, so that exact plan files stay as they were; absent means exact. Either way the
    /// file's plan passed the exact checker when it was written, and is checked again when it
    /// is loaded ([`PlanFile::load_checked`]).
    #[serde(default, skip_serializing_if = "KernelChoice::is_exact")]
    pub kernel: KernelChoice,
    /// The steps.
    #[serde(deserialize_with = "crate::task::objects")]
    pub steps: Vec<StepJson>,
    /// One frame before the first step and one after each: for drawing.
    #[serde(deserialize_with = "crate::task::objects")]
    pub frames: Vec<FrameJson>,
    /// The dense trajectory.
    #[serde(deserialize_with = "crate::task::objects")]
    pub trajectory: Vec<SampleJson>,
    /// Present when the plan is a funnel plan (`funnel`): the corner that made it. Its
    /// steps carry no certificates; `funnel::check_file` rebuilds it from the task and
    /// these options and compares, and [`PlanFile::check`] refuses it.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "crate::task::optional_object"
    )]
    pub funnel: Option<FunnelJson>,
}

/// The corner of a funnel plan, as the plan file records it (`funnel::FunnelOptions`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FunnelJson {
    /// `right` or `left`: where palm 2's wall stands.
    pub side: String,
    /// `palm1_centre` when the corner turns about palm 1's centre; absent when it turns
    /// about its crease.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pivot: Option<String>,
    /// The corner's inside angle, degrees.
    pub corner_deg: f64,
    /// How far it turns before turning back, degrees.
    pub turn_deg: f64,
    /// The start edge's nearer end from the crease, mm.
    pub from_crease_mm: f64,
    /// How far palm 1 runs on past the crease, mm.
    pub palm1_past_crease_mm: f64,
    /// How far up the wall palm 2's end lies, mm.
    pub wall_gap_mm: f64,
    /// How fast the corner and the cradle turn, °/s; absent at the default, 10.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub turn_rate_deg_s: Option<f64>,
}

impl TaskJson {
    /// The echo of `task` that a plan file carries: its numbers exactly, as text.
    pub fn of(task: &Task) -> TaskJson {
        let part = &task.part;
        TaskJson {
            name: task.name.clone(),
            vertices_mm: part
                .input_vertices()
                .iter()
                .map(|v| [text(&v[0]), text(&v[1])])
                .collect(),
            center_of_mass_mm: part.input_center_of_mass().each_ref().map(text),
            friction: task.friction.each_ref().map(text),
            palm_length_mm: task.palm_length_mm.each_ref().map(text),
            start_edge: task.start_edge,
            goal_edge: task.goal_edge,
            margins: (task.margins != Margins::default()).then(|| MarginsJson {
                tilt_deg: text(&task.margins.tilt_deg),
                boundary_deg: text(&task.margins.boundary_deg),
                friction_factor: text(&task.margins.friction_factor),
            }),
            table: task.table.as_ref().map(|t| TableJson {
                mu: text(&t.mu),
                x_mm: text(&t.x_mm),
            }),
        }
    }
}

/// A frame for drawing: the poses, and the palm contacts' vertices.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrameJson {
    /// The step that ends here (`null` for the start).
    pub after_step: Option<usize>,
    /// The poses.
    #[serde(deserialize_with = "crate::task::object")]
    pub sample: SampleJson,
}

fn pose_json(f: &Frame, t_s: f64) -> SampleJson {
    let palm = |i: usize| {
        f.palms[i].map(|p| PoseJson {
            x_mm: round(p.x_mm, 3),
            y_mm: round(p.y_mm, 3),
            phi_deg: round(p.phi_deg, 4),
        })
    };
    SampleJson {
        t_s: round(t_s, 3),
        palm1: palm(0),
        palm2: palm(1),
        part: PartJson {
            x_mm: round(f.part.x_mm, 3),
            y_mm: round(f.part.y_mm, 3),
            theta_deg: round(f.part.theta_deg, 4),
        },
    }
}

/// The trajectory of a plan: every sample of every step, with the index of each step's last
/// sample.
pub fn trajectory(task: &Task, plan: &Plan) -> Result<(Vec<Sample>, Vec<usize>), Violation> {
    Kinematics::new(task).replay_steps(None, &plan.steps, plan.catch_gap_mm)
}

fn text(x: &num_rational::BigRational) -> String {
    x.to_string()
}

impl PlanFile {
    /// The file of a plan.
    pub fn new(task: &Task, plan: &Plan) -> Result<PlanFile, Violation> {
        let (samples, ends) = trajectory(task, plan)?;
        let mut t = 0.0;
        let trajectory: Vec<SampleJson> = samples
            .iter()
            .map(|s| {
                t += s.dt_s;
                pose_json(&s.frame, t)
            })
            .collect();
        let mut frames = vec![FrameJson {
            after_step: None,
            sample: trajectory[0].clone(),
        }];
        frames.extend(ends.iter().enumerate().map(|(k, &i)| FrameJson {
            after_step: Some(k),
            sample: trajectory[i].clone(),
        }));
        let mut at: Option<Config> = None;
        let steps = plan
            .steps
            .iter()
            .zip(&ends)
            .map(|(step, &end_index)| {
                let mut s = StepJson {
                    start: at.as_ref().map(ConfigJson::from),
                    // The certified search's steps drive both palms by position: their
                    // certificates are of equilibrium, not of a squeeze.
                    controller: Some(ControllerJson::position()),
                    ..StepJson::bare(
                        step.name(),
                        step.to_string(),
                        step.needs_simulation(),
                        end_index,
                    )
                };
                match step {
                    Step::Push { at: push } => {
                        s.palm = Some(2);
                        s.start = Some(push.into());
                    }
                    Step::Tilt { catch } => {
                        s.palm = Some(1);
                        at = Some(catch.clone());
                    }
                    Step::Move {
                        motion,
                        certificate,
                    } => {
                        if let MotionKind::Regrip { palm } = motion.kind {
                            s.palm = Some(palm + 1);
                        }
                        s.ccw = Some(motion.ccw);
                        s.certificate = Some(certificate.as_ref().into());
                        at = Some(motion.end());
                    }
                    Step::Turn { from, to, ccw } => {
                        s.ccw = Some(*ccw);
                        at = super::config::turned(from, to, *ccw);
                    }
                    Step::Slide {
                        palm, by_mm, drag, ..
                    } => {
                        s.palm = Some(if *drag { 2 - palm } else { palm + 1 });
                        s.slide_mm = Some(*by_mm);
                        s.drag = Some(*drag);
                    }
                    Step::Release { mode, .. } => {
                        s.palm = Some(2);
                        if let ReleaseMode::Gravity { pivot } = mode {
                            s.pivot = Some(*pivot);
                        }
                        at = None;
                    }
                    Step::TiltBack { .. } => {
                        s.palm = Some(1);
                        // With palm 2 still holding, the whole configuration turns.
                        at = at.as_ref().and_then(super::config::tilted_back);
                    }
                }
                s.end = at.as_ref().map(ConfigJson::from);
                s
            })
            .collect();
        Ok(PlanFile {
            format: PLAN_FORMAT.to_string(),
            task: TaskJson::of(task),
            catch_gap_mm: plan.catch_gap_mm,
            kernel: plan.kernel,
            steps,
            frames,
            trajectory,
            funnel: None,
        })
    }

    /// Reads a plan file from JSON and checks that it is complete and consistent enough to
    /// execute: the format, the task's numbers, the steps' trajectory indices, and a
    /// trajectory whose times start at 0 and never decrease and whose poses are finite. Errors
    /// name the field, as task errors do.
    ///
    /// It does not re-certify the steps: [`PlanFile::check`] does, and
    /// [`PlanFile::load_checked`] loads and checks.
    pub fn from_json(text: &str) -> Result<PlanFile, TaskError> {
        let crate::task::Object(plan): crate::task::Object<PlanFile> =
            crate::task::parse_json(text)?;
        plan.validate()?;
        Ok(plan)
    }

    /// [`PlanFile::from_json`] from a file.
    pub fn load(path: &std::path::Path) -> Result<PlanFile, TaskError> {
        PlanFile::from_json(&crate::task::read_file(path)?)
    }

    /// [`PlanFile::load`], then [`PlanFile::check`]: what `verify` (and every later stage
    /// that executes a plan file) loads, so that a broken or mismatched plan is refused
    /// before it runs.
    pub fn load_checked(path: &std::path::Path) -> Result<PlanFile, TaskError> {
        let file = PlanFile::load(path)?;
        file.check()?;
        Ok(file)
    }

    /// The task the file echoes, validated as a task file is. Errors name the plan file's
    /// fields (`task.friction[0]`).
    pub fn task(&self) -> Result<Task, TaskError> {
        let t = &self.task;
        let exact = |field: String, text: &str| exact_number(&field, text).map(Decimal);
        let pair = |field: &str, p: &[String; 2]| -> Result<XY, TaskError> {
            Ok(XY([
                exact(format!("{field}[0]"), &p[0])?,
                exact(format!("{field}[1]"), &p[1])?,
            ]))
        };
        let per_palm = |field: &str, p: &[String; 2]| -> Result<PerPalm, TaskError> {
            let XY([palm1, palm2]) = pair(field, p)?;
            Ok(PerPalm { palm1, palm2 })
        };
        let margins = match &t.margins {
            None => None,
            Some(m) => Some(crate::task::MarginsFile {
                tilt_deg: Some(exact("task.margins.tilt_deg".into(), &m.tilt_deg)?),
                boundary_deg: Some(exact("task.margins.boundary_deg".into(), &m.boundary_deg)?),
                friction_factor: Some(exact(
                    "task.margins.friction_factor".into(),
                    &m.friction_factor,
                )?),
            }),
        };
        let file = TaskFile {
            name: Some(t.name.clone()),
            description: None,
            part: PartFile {
                vertices_mm: t
                    .vertices_mm
                    .iter()
                    .enumerate()
                    .map(|(k, v)| pair(&format!("task.vertices_mm[{k}]"), v))
                    .collect::<Result<_, _>>()?,
                center_of_mass_mm: Some(pair("task.center_of_mass_mm", &t.center_of_mass_mm)?),
                inertia_mm2: None,
            },
            friction: per_palm("task.friction", &t.friction)?,
            palm_length_mm: Some(per_palm("task.palm_length_mm", &t.palm_length_mm)?),
            start_edge: t.start_edge,
            goal_edge: t.goal_edge,
            margins,
            table: match &t.table {
                None => None,
                Some(table) => Some(crate::task::TableFile {
                    mu: exact("task.table.mu".into(), &table.mu)?,
                    x_mm: Some(exact("task.table.x_mm".into(), &table.x_mm)?),
                }),
            },
        };
        Task::from_file(file, &t.name).map_err(|e| match e {
            TaskError::Invalid { field, reason } => TaskError::Invalid {
                field: task_field(&field),
                reason,
            },
            other => other,
        })
    }

    /// Re-checks the plan against the task it echoes, from the file alone, and returns both in
    /// exact form. It rebuilds the task ([`PlanFile::task`]) and the exact steps, certifies
    /// every REGRIP and ROTATE again and requires the file's certificate to be that one, runs
    /// the independent checker [`check_plan`](super::check_plan) on the whole plan, and
    /// requires the file's trajectory and frames to be those the plan gives (within the
    /// file's rounding). So an edited certificate, configuration or trajectory, or a plan
    /// file for another task, is refused with the field at fault.
    pub fn check(&self) -> Result<(Task, Plan), TaskError> {
        if self.funnel.is_some() {
            return Err(invalid(
                "funnel".into(),
                "marks a funnel plan, whose steps carry no certificates; \
                 funnel::check_file checks it"
                    .into(),
            ));
        }
        let task = self.task()?;
        let plan = self.exact_plan(&task)?;
        super::check::check_plan(&task, &plan).map_err(|e| {
            invalid(
                format!("steps[{}]", e.step),
                format!("the plan does not hold for its task: {e}"),
            )
        })?;
        let again = PlanFile::new(&task, &plan).map_err(|e| {
            invalid(
                "trajectory".into(),
                format!("the plan cannot be replayed: {e}"),
            )
        })?;
        self.matches(&again)?;
        Ok((task, plan))
    }

    /// The exact steps the file stands for, with each motion certified afresh and compared
    /// with the file's certificate.
    fn exact_plan(&self, task: &Task) -> Result<Plan, TaskError> {
        let judged = super::margin::pessimistic(task);
        let mut steps = Vec::with_capacity(self.steps.len());
        // Palm 1's angle where the last configuration had it: a TILT BACK after a gravity
        // release starts there.
        let mut last_phi1: Option<Angle> = None;
        for (k, s) in self.steps.iter().enumerate() {
            let field = |f: &str| format!("steps[{k}].{f}");
            let need = |c: &Option<ConfigJson>, f: &str| -> Result<Config, TaskError> {
                match c {
                    Some(c) => exact_config(&field(f), c),
                    None => Err(invalid(field(f), format!("a {} step needs it", s.kind))),
                }
            };
            let palm = |range: std::ops::RangeInclusive<usize>| -> Result<usize, TaskError> {
                s.palm.filter(|p| range.contains(p)).ok_or_else(|| {
                    invalid(
                        field("palm"),
                        format!("{:?} is not a palm a {} step can have", s.palm, s.kind),
                    )
                })
            };
            let step = match s.kind.as_str() {
                "PUSH" => Step::Push {
                    at: need(&s.start, "start")?,
                },
                "TILT" => Step::Tilt {
                    catch: need(&s.end, "end")?,
                },
                kind @ ("REGRIP" | "ROTATE") => {
                    let start = need(&s.start, "start")?;
                    let end = need(&s.end, "end")?;
                    let (motion_kind, to) = if kind == "ROTATE" {
                        (MotionKind::Rotate, end.theta.clone())
                    } else {
                        let p = palm(1..=2)? - 1;
                        (MotionKind::Regrip { palm: p }, end.phi[p].clone())
                    };
                    let ccw = s
                        .ccw
                        .ok_or_else(|| invalid(field("ccw"), format!("a {kind} needs it")))?;
                    let motion = super::motion::Motion {
                        kind: motion_kind,
                        start,
                        to,
                        ccw,
                    };
                    if motion.end() != end {
                        return Err(invalid(
                            field("end"),
                            format!("is not where the {kind} from `start` ends"),
                        ));
                    }
                    let mut certificate =
                        super::motion::certify(&judged, &motion).map_err(|e| {
                            invalid(field("start"), format!("the {kind} cannot be certified: {e}"))
                        })?;
                    // The file's certificate must be this one: the same cuts, and the same
                    // contacts and label on each piece. Its samples are its own witnesses,
                    // which `check_plan` then checks lie in their pieces.
                    let written = s.certificate.as_ref().filter(|c| {
                        essentials(c) == essentials(&CertificateJson::from(&certificate))
                    });
                    let Some(written) = written else {
                        return Err(invalid(
                            field("certificate"),
                            format!(
                                "is not the {kind}'s certificate: the motion certified again has \
                                 other cuts, contacts or labels"
                            ),
                        ));
                    };
                    for (i, (piece, p)) in
                        certificate.pieces.iter_mut().zip(&written.pieces).enumerate()
                    {
                        piece.sample = exact_angle(
                            &field(&format!("certificate.pieces[{i}].sample")),
                            &p.sample,
                        )?;
                    }
                    Step::Move {
                        motion,
                        certificate: Box::new(certificate),
                    }
                }
                "TURN" => {
                    let from = need(&s.start, "start")?;
                    let end = need(&s.end, "end")?;
                    let ccw = s.ccw.ok_or_else(|| invalid(field("ccw"), "a TURN needs it".into()))?;
                    if super::config::turned(&from, &end.theta, ccw).as_ref() != Some(&end) {
                        return Err(invalid(
                            field("end"),
                            "is not where a TURN from `start` ends: every angle turned by the \
                             same amount, less than a half turn the way `ccw` says"
                                .into(),
                        ));
                    }
                    Step::Turn {
                        from,
                        to: end.theta,
                        ccw,
                    }
                }
                "SLIDE" => {
                    let drag = s.drag.ok_or_else(|| invalid(field("drag"), "a SLIDE needs it".into()))?;
                    let by_mm = s
                        .slide_mm
                        .filter(|x| x.is_finite())
                        .ok_or_else(|| invalid(field("slide_mm"), "a SLIDE needs a finite slip".into()))?;
                    let acting = palm(1..=2)?;
                    Step::Slide {
                        palm: if drag { 2 - acting } else { acting - 1 },
                        at: need(&s.start, "start")?,
                        by_mm,
                        drag,
                    }
                }
                "RELEASE" => Step::Release {
                    at: need(&s.start, "start")?,
                    mode: match s.pivot {
                        Some(pivot) => ReleaseMode::Gravity { pivot },
                        None => ReleaseMode::Careful,
                    },
                },
                "TILT BACK" => Step::TiltBack {
                    from: match &s.start {
                        Some(c) => exact_config(&field("start"), c)?.phi[0].clone(),
                        None => last_phi1.clone().ok_or_else(|| {
                            invalid(field("start"), "palm 1's angle before the TILT BACK is unknown".into())
                        })?,
                    },
                },
                other => {
                    return Err(invalid(
                        field("kind"),
                        format!("{other:?} is not a step kind (PUSH, TILT, REGRIP, ROTATE, TURN, SLIDE, RELEASE or TILT BACK)"),
                    ))
                }
            };
            if let Some(c) = &s.end {
                last_phi1 = Some(exact_config(&field("end"), c)?.phi[0].clone());
            }
            steps.push(step);
        }
        Ok(Plan {
            steps,
            catch_gap_mm: self.catch_gap_mm,
            kernel: self.kernel,
            stats: super::step::SearchStats::default(),
        })
    }

    /// Whether this file is `again`, the file its own exact plan gives: the same steps exactly,
    /// and the same trajectory and frames within the file's rounding.
    fn matches(&self, again: &PlanFile) -> Result<(), TaskError> {
        if self.task != again.task {
            return Err(invalid(
                "task".into(),
                "is not written as the checked task is".into(),
            ));
        }
        for (k, (a, b)) in self.steps.iter().zip(&again.steps).enumerate() {
            let exact = |s: &StepJson| {
                (
                    s.kind.clone(),
                    s.palm,
                    s.needs_simulation,
                    [&s.start, &s.end].map(|c| c.as_ref().map(config_text)),
                    s.ccw,
                    s.drag,
                    s.pivot,
                    s.trajectory_end,
                )
            };
            if exact(a) != exact(b) || a.slide_mm != b.slide_mm {
                return Err(invalid(
                    format!("steps[{k}]"),
                    format!("is not the step its exact data gives ({})", b.description),
                ));
            }
        }
        if self.trajectory.len() != again.trajectory.len() {
            return Err(invalid(
                "trajectory".into(),
                format!(
                    "has {} samples, but the plan gives {}",
                    self.trajectory.len(),
                    again.trajectory.len()
                ),
            ));
        }
        let samples = self.trajectory.iter().zip(&again.trajectory);
        for (i, (a, b)) in samples.enumerate() {
            if !close(a, b) {
                return Err(invalid(
                    format!("trajectory[{i}]"),
                    "is not where the plan puts the palms and the part".into(),
                ));
            }
        }
        let frames = self.frames.len() == again.frames.len()
            && self
                .frames
                .iter()
                .zip(&again.frames)
                .all(|(a, b)| a.after_step == b.after_step && close(&a.sample, &b.sample));
        if !frames {
            return Err(invalid("frames".into(), "are not the plan's frames".into()));
        }
        Ok(())
    }

    fn validate(&self) -> Result<(), TaskError> {
        let bad = |field: String, reason: String| Err(TaskError::Invalid { field, reason });
        if self.format != PLAN_FORMAT {
            return bad(
                "format".into(),
                format!("is {:?}; this program reads {PLAN_FORMAT:?}", self.format),
            );
        }
        let t = &self.task;
        let exact = |field: String, text: &str| exact_number(&field, text);
        if t.vertices_mm.len() < 3 {
            return bad(
                "task.vertices_mm".into(),
                "needs at least 3 vertices".into(),
            );
        }
        for (k, v) in t.vertices_mm.iter().enumerate() {
            for (c, x) in v.iter().enumerate() {
                exact(format!("task.vertices_mm[{k}][{c}]"), x)?;
            }
        }
        for (c, x) in t.center_of_mass_mm.iter().enumerate() {
            exact(format!("task.center_of_mass_mm[{c}]"), x)?;
        }
        for (name, v) in [
            ("friction", &t.friction),
            ("palm_length_mm", &t.palm_length_mm),
        ] {
            for (i, x) in v.iter().enumerate() {
                if !exact(format!("task.{name}[{i}]"), x)?.is_positive() {
                    return bad(format!("task.{name}[{i}]"), format!("{x} is not positive"));
                }
            }
        }
        let n = t.vertices_mm.len();
        for (name, k) in [("start_edge", t.start_edge), ("goal_edge", t.goal_edge)] {
            if k >= n {
                return bad(
                    format!("task.{name}"),
                    format!("{k}, but the part has {n} edges"),
                );
            }
        }
        if !(self.catch_gap_mm.is_finite() && (0.0..=1e3).contains(&self.catch_gap_mm)) {
            return bad(
                "catch_gap_mm".into(),
                format!("{} is not a distance from 0 to 1000 mm", self.catch_gap_mm),
            );
        }
        if self.steps.is_empty() {
            return bad("steps".into(), "is empty".into());
        }
        let len = self.trajectory.len();
        let mut before = None;
        for (k, s) in self.steps.iter().enumerate() {
            let end = s.trajectory_end;
            if end >= len || before.is_some_and(|b| end <= b) {
                return bad(
                    format!("steps[{k}].trajectory_end"),
                    format!(
                        "{end} is not after the previous step's end and inside the \
                         {len}-sample trajectory"
                    ),
                );
            }
            before = Some(end);
        }
        if before != Some(len - 1) {
            return bad(
                "trajectory".into(),
                format!("has {len} samples but the last step ends at sample {before:?}"),
            );
        }
        let mut last_t = 0.0;
        for (i, s) in self.trajectory.iter().enumerate() {
            let field = |f: &str| format!("trajectory[{i}].{f}");
            if !s.t_s.is_finite() || s.t_s < last_t || (i == 0 && s.t_s != 0.0) {
                return bad(
                    field("t_s"),
                    format!(
                        "{} breaks a clock that starts at 0 and never goes back",
                        s.t_s
                    ),
                );
            }
            last_t = s.t_s;
            let poses = [
                (
                    "palm1",
                    s.palm1.as_ref().map(|p| [p.x_mm, p.y_mm, p.phi_deg]),
                ),
                (
                    "palm2",
                    s.palm2.as_ref().map(|p| [p.x_mm, p.y_mm, p.phi_deg]),
                ),
                ("part", Some([s.part.x_mm, s.part.y_mm, s.part.theta_deg])),
            ];
            for (name, p) in poses {
                if p.is_some_and(|p| p.iter().any(|x| !x.is_finite() || x.abs() > 1e6)) {
                    return bad(field(name), "has a pose beyond 1 km or 10⁶°".into());
                }
            }
        }
        Ok(())
    }

    /// Pretty JSON with a final newline.
    pub fn to_json(&self) -> String {
        let mut s = serde_json::to_string_pretty(self).expect("a plan file always serialises");
        s.push('\n');
        s
    }
}

/// How much a rounded f64 in a plan file (mm, degrees, seconds) may differ from the value the
/// plan gives again: a few units of its last decimal, for libm differences between machines.
const ROUNDING_TOLERANCE: f64 = 0.002;

/// The most bits the numerator or the denominator of an exact number in a plan file may
/// have. The planner's own numbers are far shorter (task inputs have denominators at most
/// 10³⁰, about 100 bits; its angles are short dyadics); the bound keeps a hostile file from
/// making the exact arithmetic crawl.
pub const MAX_EXACT_BITS: u64 = 512;

fn invalid(field: String, reason: String) -> TaskError {
    TaskError::Invalid { field, reason }
}

/// A plan file's exact number (`p/q` or an integer), bounded by [`MAX_EXACT_BITS`].
fn exact_number(field: &str, text: &str) -> Result<BigRational, TaskError> {
    let x = text.parse::<BigRational>().map_err(|e| {
        invalid(
            field.to_string(),
            format!("{text:?} is not an exact number ({e})"),
        )
    })?;
    if x.numer().bits().max(x.denom().bits()) > MAX_EXACT_BITS {
        return Err(invalid(
            field.to_string(),
            format!("has more than {MAX_EXACT_BITS} bits in its numerator or denominator"),
        ));
    }
    Ok(x)
}

/// A plan file's exact angle: a rational tan-half, `inf` for 180°, or the root text of a flush
/// angle on an edge of irrational length ([`Angle::from_exact_text`]). Configurations in plans
/// always have rational tangents.
fn exact_angle(field: &str, a: &AngleJson) -> Result<Angle, TaskError> {
    let field = format!("{field}.tan_half");
    if a.tan_half == "inf" {
        return Ok(Angle::HalfTurn);
    }
    if !a.tan_half.trim_start().starts_with("root ") {
        return exact_number(&field, &a.tan_half).map(Angle::from_tan_half);
    }
    if a.tan_half.len() as u64 > MAX_EXACT_BITS {
        return Err(invalid(
            field,
            format!("is longer than {MAX_EXACT_BITS} characters"),
        ));
    }
    let angle = Angle::from_exact_text(&a.tan_half).map_err(|e| invalid(field.clone(), e))?;
    if angle.direction().is_none() {
        return Err(invalid(
            field,
            "names an angle of irrational tangent: a configuration's angles are rational \
             tan-halves or flush angles (roots of a·t² + b·t − a)"
                .to_string(),
        ));
    }
    Ok(angle)
}

fn exact_config(field: &str, c: &ConfigJson) -> Result<Config, TaskError> {
    Ok(Config {
        theta: exact_angle(&format!("{field}.theta"), &c.theta)?,
        phi: [
            exact_angle(&format!("{field}.phi1"), &c.phi1)?,
            exact_angle(&format!("{field}.phi2"), &c.phi2)?,
        ],
    })
}

/// What a certificate states, without the samples that witness it: the cuts' exact text, each
/// piece's contacts and label, and the labels at the ends.
#[derive(PartialEq)]
struct Statement<'a> {
    cuts: Vec<&'a str>,
    pieces: Vec<(&'a [ContactKind], &'a str)>,
    ends: &'a [String; 2],
}

fn essentials(c: &CertificateJson) -> Statement<'_> {
    Statement {
        cuts: c.cuts.iter().map(|a| a.tan_half.as_str()).collect(),
        pieces: c
            .pieces
            .iter()
            .map(|p| (p.contacts.as_slice(), p.label.as_str()))
            .collect(),
        ends: &c.ends,
    }
}

/// A configuration's exact text: its three tan-halves (the degrees beside them are only for
/// reading).
fn config_text(c: &ConfigJson) -> [String; 3] {
    [&c.theta, &c.phi1, &c.phi2].map(|a| a.tan_half.clone())
}

/// Whether two samples agree within [`ROUNDING_TOLERANCE`].
fn close(a: &SampleJson, b: &SampleJson) -> bool {
    let near = |x: f64, y: f64| (x - y).abs() <= ROUNDING_TOLERANCE;
    let pose = |p: &Option<PoseJson>, q: &Option<PoseJson>| match (p, q) {
        (None, None) => true,
        (Some(p), Some(q)) => {
            near(p.x_mm, q.x_mm) && near(p.y_mm, q.y_mm) && near(p.phi_deg, q.phi_deg)
        }
        _ => false,
    };
    near(a.t_s, b.t_s)
        && pose(&a.palm1, &b.palm1)
        && pose(&a.palm2, &b.palm2)
        && near(a.part.x_mm, b.part.x_mm)
        && near(a.part.y_mm, b.part.y_mm)
        && near(a.part.theta_deg, b.part.theta_deg)
}

/// A task file's field name as the plan file's task echo spells it: `part.vertices_mm[2]` is
/// `task.vertices_mm[2]`, `friction.palm1` is `task.friction[0]`.
fn task_field(field: &str) -> String {
    let f = field.strip_prefix("part.").unwrap_or(field);
    let f = f.replace(".palm1", "[0]").replace(".palm2", "[1]");
    if f.starts_with("task.") {
        f
    } else {
        format!("task.{f}")
    }
}
