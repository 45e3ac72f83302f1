//! The paper's figures, regenerated from twopalm's own objects (`twopalm figures`).
//!
//! - Figures 3, 4 and 5: plan filmstrips. Figures 3 and 4 are the plans `twopalm plan` makes
//!   for the paper's two tasks; Figure 5 is a second plan for the five-sided block, found with
//!   SLIDEs costing the search less ([`figure5_options`]), as the paper's Figure 5 has three.
//! - Figure 6: one palm accelerating at up to 10 G flips a block upright, run in the engine
//!   ([`crate::sim::flip`]), one panel per moment.
//! - Figures 8, 10, 12, 14 and 16: the section 5 scenes with their two-sided friction cones,
//!   the centre-of-mass vertical and the key points; Figures 9, 11, 13, 15 and 17: the same
//!   scenes run in the physics engine, a few moments overlaid.
//! - Figure 18: the block held exactly on a critical curve ([`figure18_configuration`]).
//! - Figure 19: the notation. Figure 20: the decomposition of the slice at θ = 20°.
//!
//! Each figure's caption states its data and what the mechanics or the engine says about it.
//! The words of a claim are chosen from the computed objects (the label, the key point's side,
//! the engine's outcome), never written in by hand; the tests check the claims against the
//! paper.

use std::path::{Path, PathBuf};

use num_rational::BigRational;
use rayon::prelude::*;

use crate::algebra::{to_f64, Angle, ExactKernel};
use crate::arrangement::{DecompositionError, Slice};
use crate::mechanics::{
    scene_from_json, BoundaryKind, Classification, ConeEdge, ContactKind, InitialMotion, Label,
    LoadedScene, Scene, SceneError, SlipDir, Support,
};
use crate::plan::{check_plan, Plan, PlanFile, ReleaseMode, Step};
use crate::render::{
    captioned_filmstrip_svg, captioned_slice_svg, cones_svg, flip_svg, notation_svg, snapshots_svg,
    FigureText, FlipFrame, Snapshot,
};
use crate::search::{plan_judged, PlanError, PlanOptions};
use crate::sim::section5::{run, Outcome, Section5Error, Section5Options, Section5Run};
use crate::sim::{
    run_flip, ExecuteOptions, FlipError, FlipOptions, FlipRun, FlipTrajectory, SimJudge,
};
use crate::task::{Part, Task, TaskError};

/// The paper's task and scene files, built in so the figures need no files around them.
const FIXTURES: [(&str, &str); 8] = [
    ("figure3", include_str!("../fixtures/figure3.json")),
    ("figure4", include_str!("../fixtures/figure4.json")),
    ("figure8", include_str!("../fixtures/figure8.json")),
    ("figure10", include_str!("../fixtures/figure10.json")),
    ("figure12", include_str!("../fixtures/figure12.json")),
    ("figure14", include_str!("../fixtures/figure14.json")),
    ("figure16", include_str!("../fixtures/figure16.json")),
    ("figure18", include_str!("../fixtures/figure18.json")),
];

/// The section 5 scenes: each cone figure and the simulation figure after it.
pub const SECTION5: [(u32, u32); 5] = [(8, 9), (10, 11), (12, 13), (14, 15), (16, 17)];

/// The figures `twopalm figures` writes, in order.
pub const NUMBERS: [u32; 17] = [3, 4, 5, 6, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20];

/// The moments of a simulated run drawn overlaid, s.
pub const SNAPSHOT_TIMES_S: [f64; 4] = [0.0, 0.1, 0.3, 0.6];

/// The moments of Figure 6 drawn, s: the start, the tilt done, the push done, the turn,
/// the brake, and at rest.
pub const FLIP_TIMES_S: [f64; 8] = [0.001, 0.02, 0.028, 0.036, 0.044, 0.053, 0.07, 0.15];

/// One regenerated figure.
#[derive(Clone, Debug)]
pub struct Figure {
    /// The paper's figure number.
    pub number: u32,
    /// Its file name, `figureN.svg`.
    pub file_name: String,
    /// Its title line.
    pub title: String,
    /// Its caption, one paragraph per string.
    pub caption: Vec<String>,
    /// The SVG.
    pub svg: String,
}

/// Why the figures could not be made.
#[derive(Debug, thiserror::Error)]
pub enum FigureError {
    /// A built-in fixture did not load.
    #[error("fixture {name}: {source}")]
    Fixture {
        /// Which.
        name: String,
        /// Why.
        source: TaskError,
    },
    /// A paper task found no plan.
    #[error("figure {figure}: {source}")]
    Plan {
        /// Which figure.
        figure: u32,
        /// Why.
        source: PlanError,
    },
    /// A plan failed its own check: a bug, never a figure of an uncertified plan.
    #[error("figure {figure}: the plan failed its check: {reason}")]
    Check {
        /// Which figure.
        figure: u32,
        /// Why.
        reason: String,
    },
    /// A section 5 scene did not run.
    #[error("figure {figure}: {source}")]
    Section5 {
        /// Which figure.
        figure: u32,
        /// Why.
        source: Section5Error,
    },
    /// The Figure 6 world could not be built.
    #[error("figure 6: {0}")]
    Flip(#[from] FlipError),
    /// A scene could not be built.
    #[error("figure {figure}: {source}")]
    Scene {
        /// Which figure.
        figure: u32,
        /// Why.
        source: SceneError,
    },
    /// The Figure 20 slice did not decompose.
    #[error("figure 20: {0}")]
    Decomposition(#[from] DecompositionError),
    /// A figure could not be written.
    #[error("cannot write {}: {source}", .path.display())]
    Write {
        /// Where.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
}

/// The text of a built-in fixture.
fn fixture_text(name: &str) -> &'static str {
    FIXTURES
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, t)| *t)
        .expect("the fixture is built in")
}

/// A built-in paper task: `figure3`, `figure4` or `figure18`.
pub fn paper_task(name: &str) -> Result<Task, FigureError> {
    Task::from_json(fixture_text(name), name).map_err(|source| FigureError::Fixture {
        name: name.into(),
        source,
    })
}

/// A built-in section 5 scene: `figure8`, `figure10`, `figure12`, `figure14` or `figure16`.
pub fn paper_scene(name: &str) -> Result<LoadedScene, FigureError> {
    scene_from_json(fixture_text(name), name).map_err(|source| FigureError::Fixture {
        name: name.into(),
        source,
    })
}

/// The planner's options for Figure 5: a SLIDE costs the search half a primitive, so it
/// prefers plans that slide the part over plans that regrip and rotate instead.
pub fn figure5_options() -> PlanOptions {
    PlanOptions {
        slide_cost: 0.5,
        ..PlanOptions::default()
    }
}

/// A paper plan as `twopalm plan` makes it: the dynamic steps (the TILT's slide and catch, a
/// gravity release) confirmed in the physics engine, and the whole plan checked from its exact
/// data.
pub fn paper_plan(figure: u32, task: &Task, options: &PlanOptions) -> Result<Plan, FigureError> {
    let judge = SimJudge::new(task, &ExecuteOptions::default()).dynamic_only();
    let p = plan_judged(task, options, &judge)
        .map_err(|source| FigureError::Plan { figure, source })?;
    check_plan(task, &p).map_err(|e| FigureError::Check {
        figure,
        reason: e.to_string(),
    })?;
    Ok(p)
}

/// The paper's Figure 18: the block of `fixtures/figure18.json` at θ = 20°, palm 1 at φ₁ = 70°
/// on vertex 0 and palm 2 at φ₂ = 120° on vertex 1, held exactly on a critical curve: palm 1's
/// right cone edge e₁⁻ and palm 2's left cone edge e₂⁺ meet on the centre-of-mass vertical.
///
/// With rational angles the curve's points are generally irrational, so the angles stay
/// rational (the nearest rational tan-half-angles to the round degrees) and the centre of mass
/// moves along the world horizontal onto the meeting point of the two edge lines, which is
/// rational.
#[derive(Clone, Debug)]
pub struct Figure18 {
    /// The task, with the centre of mass moved.
    pub task: Task,
    /// θ.
    pub theta: Angle,
    /// φ₁ and φ₂.
    pub phi: [Angle; 2],
}

impl Figure18 {
    /// The scene of the configuration.
    pub fn scene(&self) -> Result<Scene, SceneError> {
        Scene::two_palms(
            &self.task,
            self.theta.clone(),
            self.phi[0].clone(),
            self.phi[1].clone(),
        )
    }
}

/// Builds [`Figure18`].
pub fn figure18_configuration() -> Result<Figure18, FigureError> {
    type Q = BigRational;
    let mut task = paper_task("figure18")?;
    let rational = |deg: f64| Angle::from_degrees(deg).angle;
    let (theta, phi1, phi2) = (rational(20.0), rational(70.0), rational(120.0));
    let unit = |a: &Angle| {
        let r = a.rotation().expect("a rational tan-half angle");
        [r.cos, r.sin]
    };
    let r = unit(&theta);
    let input = task.part.input_vertices();
    let centre = [Q::new(83.into(), 2.into()), Q::from_integer(9.into())];
    // World offsets from the block's centre.
    let world = |v: &[Q; 2]| {
        let (x, y) = (&v[0] - &centre[0], &v[1] - &centre[1]);
        [&r[0] * &x - &r[1] * &y, &r[1] * &x + &r[0] * &y]
    };
    let (p1, p2) = (world(&input[0]), world(&input[1]));
    let edge = |a: &Angle, mu: &Q, sign: i64| {
        let n = unit(a);
        let k = Q::from_integer(sign.into()) * mu;
        [&n[0] - &k * &n[1], &n[1] + &k * &n[0]]
    };
    let d1 = edge(&phi1, &task.friction[0], -1);
    let d2 = edge(&phi2, &task.friction[1], 1);
    // p1 + a·d1 = p2 + b·d2: Cramer on a·d1 − b·d2 = p2 − p1.
    let rhs = [&p2[0] - &p1[0], &p2[1] - &p1[1]];
    let det = -(&d1[0] * &d2[1]) + &d1[1] * &d2[0];
    let a = (-(&rhs[0] * &d2[1]) + &rhs[1] * &d2[0]) / &det;
    let zx = &p1[0] + &a * &d1[0];
    // The centre of mass moves horizontally in the world to x = zx: in the part frame that is
    // R(−θ)·(zx, 0) from the centre.
    let com = [&centre[0] + &r[0] * &zx, &centre[1] - &r[1] * &zx];
    task.part =
        Part::from_vertices(input, Some(com), None).map_err(|source| FigureError::Fixture {
            name: "figure18 (centre of mass on the critical curve)".into(),
            source,
        })?;
    Ok(Figure18 {
        task,
        theta,
        phi: [phi1, phi2],
    })
}

/// A number as the task file writes it.
fn decimal(q: &BigRational) -> String {
    format!("{}", to_f64(q))
}

fn degrees(a: &Angle) -> String {
    format!("{:.0}°", a.to_degrees())
}

fn figure(number: u32, title: String, caption: Vec<String>, svg: String) -> Figure {
    Figure {
        number,
        file_name: format!("figure{number}.svg"),
        title,
        caption,
        svg,
    }
}

fn count(p: &Plan, name: &str) -> usize {
    p.steps.iter().filter(|s| s.name() == name).count()
}

fn plan_figure(number: u32, task: &Task, p: &Plan, lead: &str) -> Result<Figure, FigureError> {
    let file = PlanFile::new(task, p).map_err(|e| FigureError::Check {
        figure: number,
        reason: e.to_string(),
    })?;
    let kinds = ["TILT", "REGRIP", "ROTATE", "SLIDE", "RELEASE", "TILT BACK"]
        .map(|k| format!("{} {k}", count(p, k)))
        .join(", ");
    let release = p.steps.iter().find_map(|s| match s {
        Step::Release { mode, .. } => Some(*mode),
        _ => None,
    });
    let release = match release {
        Some(ReleaseMode::Careful) => {
            "Palm 2 releases the part carefully: it already rests on palm 1 on its goal edge."
                .to_string()
        }
        Some(ReleaseMode::Gravity { pivot }) => format!(
            "Palm 2 lets go and the part pivots under gravity over vertex {pivot} onto its goal edge."
        ),
        None => String::new(),
    };
    let slides: Vec<String> = p
        .steps
        .iter()
        .enumerate()
        .filter(|(_, s)| s.name() == "SLIDE")
        .map(|(k, _)| format!("{k}→{}", k + 1))
        .collect();
    let caption = vec![
        format!(
            "Figure {number}: {lead} Friction is {} at the left palm (palm 1) and {} at the right palm (palm 2); the palms are {} and {} mm long, drawn to scale. Start: resting on edge {}; goal: resting on edge {}.",
            decimal(&task.friction[0]),
            decimal(&task.friction[1]),
            decimal(&task.palm_length_mm[0]),
            decimal(&task.palm_length_mm[1]),
            task.start_edge,
            task.goal_edge
        ),
        format!(
            "{} steps: {kinds}. SLIDEs between frames {}. {release} Every step is certified in exact arithmetic and the plan passes the independent checker; the TILT's catch and any gravity release also executed in the physics engine while planning. Small dots mark each palm's contact vertex.",
            p.steps.len(),
            if slides.is_empty() { "none".to_string() } else { slides.join(", ") }
        ),
    ];
    let title = format!("Figure {number}: plan filmstrip");
    let svg = captioned_filmstrip_svg(
        task,
        &file,
        FigureText {
            title: &title,
            caption: &caption,
        },
    );
    Ok(figure(number, title, caption, svg))
}

/// Which sliding mode a scene's key point belongs to: the surface the part already slides on
/// and the direction.
pub fn key_mode(l: &LoadedScene) -> Option<(usize, SlipDir)> {
    l.initial.iter().enumerate().find_map(|(i, m)| match m {
        InitialMotion::Sliding(d) => Some((i, *d)),
        InitialMotion::AtRest => None,
    })
}

/// The exact classification of a section 5 scene.
pub fn classify_scene(l: &LoadedScene) -> Classification {
    l.scene.classify::<ExactKernel>(&l.initial)
}

fn surface_words(l: &LoadedScene) -> String {
    let s = l.scene.surfaces();
    format!(
        "Friction is {} at the table contact and {} at the palm contact; the block (60 × 20 mm) is at θ = {}, the palm's contact normal at φ = {}.",
        decimal(&s[0].mu),
        decimal(&s[1].mu),
        degrees(l.scene.theta()),
        degrees(&s[1].phi)
    )
}

/// A surface's name in a sentence: "the table", "palm 2".
fn the(s: Support) -> String {
    match s {
        Support::Table => "the table".into(),
        palm => palm.name().into(),
    }
}

fn cones_figure(number: u32, l: &LoadedScene) -> Figure {
    let title = format!("Figure {number}: friction cones and the centre-of-mass vertical");
    let c = classify_scene(l);
    let key = key_mode(l);
    let mut caption = vec![format!(
        "Figure {number}: the block between the table and the palm, with the two-sided friction cones at the contacts and the centre-of-mass vertical (dashed); dots on it mark where each cone edge crosses it. {}",
        surface_words(l)
    )];
    let motion = c
        .motion
        .map(|m| {
            format!(
                " As the palm moves, the exact contact-mode analysis says the part {}.",
                m.meaning()
            )
        })
        .unwrap_or_default();
    match key.and_then(|(i, d)| c.key_points.iter().find(|k| k.surface == i && k.dir == d)) {
        Some(k) => {
            let slipping = &l.scene.surfaces()[k.surface];
            let other = the(l.scene.surfaces()[1 - k.surface].support);
            let edge = match k.dir.opposing_edge() {
                ConeEdge::Minus => "right",
                ConeEdge::Plus => "left",
            };
            let side = match k.inside_other_cone {
                Some(true) => "inside",
                _ => "outside",
            };
            caption.push(format!(
                "The part is about to slip {} on {} (the palm moves {}). The key point, where {}'s {edge} cone edge crosses the vertical{}, lies {side} {other}'s cone: the slip is {}.{motion}",
                k.dir.symbol(),
                the(slipping.support),
                if k.surface == 0 { "along the table" } else { "along itself" },
                the(slipping.support),
                k.y_mm.map(|y| format!(" ({y:.1} mm above the centre of mass)")).unwrap_or_default(),
                if k.possible { "possible" } else { "impossible" }
            ));
        }
        None => caption.push(format!(
            "The cones {} along the centre-of-mass vertical: equilibrium is {} (label {}).",
            if c.statics.equilibrium {
                "do intersect"
            } else {
                "do not intersect anywhere"
            },
            if c.statics.equilibrium {
                "possible"
            } else {
                "impossible"
            },
            c.letter
        )),
    }
    let svg = cones_svg(
        &l.scene,
        &c,
        key,
        FigureText {
            title: &title,
            caption: &caption,
        },
    );
    figure(number, title, caption, svg)
}

/// The engine's outcome in the paper's words.
pub fn outcome_words(o: Outcome) -> &'static str {
    match o {
        Outcome::Falls => "the block falls: it slips and rotates down",
        Outcome::Stays => "the block remains stationary",
        Outcome::Tracks => "the block tracks the palm without rotating",
        Outcome::SlipsOut => {
            "the palm slides out along the block and the block remains undisturbed"
        }
        Outcome::Other => "the block does something else",
    }
}

/// The moments of a run drawn in its figure: the samples nearest [`SNAPSHOT_TIMES_S`], in the
/// scene's frame (the centre of mass starts at the origin).
pub fn snapshots(r: &Section5Run) -> Vec<Snapshot> {
    let Some(start) = r.samples.first() else {
        return Vec::new();
    };
    nearest(&r.samples, &SNAPSHOT_TIMES_S, |s| s.t_s)
        .map(|s| Snapshot {
            t_s: s.t_s,
            com_mm: [s.part.x_mm - start.part.x_mm, s.part.y_mm - start.part.y_mm],
            theta_deg: s.part.angle_deg,
            palm_offset_mm: s.palm_displacement_mm,
        })
        .collect()
}

fn simulation_figure(number: u32, of: u32, l: &LoadedScene, r: &Section5Run) -> Figure {
    let title = format!("Figure {number}: the Figure {of} scene in the engine");
    let shots = snapshots(r);
    let m = &r.measured;
    let times = shots
        .iter()
        .map(|s| format!("{:.2}", s.t_s))
        .collect::<Vec<_>>()
        .join(", ");
    let caption = vec![
        format!(
            "Figure {number}: the configuration of Figure {of} run in the rapier2d-f64 physics engine (1 ms steps), the block drawn at t = {times} s, fainter when earlier. {}",
            surface_words(l)
        ),
        format!(
            "In the engine {}. Its centre of mass dropped {:.1} mm and it turned {:.1}°; the palm moved {:.1} mm.",
            outcome_words(r.outcome),
            m.drop_mm,
            m.rotation_deg,
            m.palm_displacement_mm[0].hypot(m.palm_displacement_mm[1])
        ),
    ];
    let svg = snapshots_svg(
        &l.scene,
        &shots,
        FigureText {
            title: &title,
            caption: &caption,
        },
    );
    figure(number, title, caption, svg)
}

fn figure18(f: &Figure18) -> Result<Figure, FigureError> {
    let scene = f
        .scene()
        .map_err(|source| FigureError::Scene { figure: 18, source })?;
    let c = scene.classify::<ExactKernel>(&[]);
    let on_curve = c
        .on_boundaries
        .iter()
        .any(|b| matches!(b, BoundaryKind::CriticalCurve { .. }));
    let caption = vec![
        format!(
            "Figure 18: two palms holding the 83 × 18 mm block at θ = {}, palm 1 at φ₁ = {} and palm 2 at φ₂ = {}. Friction at the left contact (palm 1) is {}; at the right contact (palm 2) it is {}.",
            degrees(&f.theta),
            degrees(&f.phi[0]),
            degrees(&f.phi[1]),
            decimal(&f.task.friction[0]),
            decimal(&f.task.friction[1])
        ),
        format!(
            "The centre of mass is moved along the horizontal onto the point where palm 1's right cone edge meets palm 2's left cone edge (ringed), so the configuration {} a critical curve: {}. Label {}.",
            if on_curve { "lies exactly on" } else { "misses" },
            if on_curve { "the critical-curve polynomial vanishes here, decided exactly" } else { "no critical-curve polynomial vanishes here" },
            c.letter
        ),
    ];
    let svg = cones_svg(
        &scene,
        &c,
        None,
        FigureText {
            title: "Figure 18: a singular configuration on a critical curve",
            caption: &caption,
        },
    );
    Ok(figure(
        18,
        "Figure 18: a singular configuration on a critical curve".into(),
        caption,
        svg,
    ))
}

/// The Figure 19 scene: the block of `fixtures/figure18.json` at θ = 20° between palm 1 at
/// φ₁ = 70° and palm 2 at φ₂ = 120°.
pub fn figure19_scene() -> Result<Scene, FigureError> {
    let task = paper_task("figure18")?;
    let a = |deg: f64| Angle::from_degrees(deg).angle;
    Scene::two_palms(&task, a(20.0), a(70.0), a(120.0))
        .map_err(|source| FigureError::Scene { figure: 19, source })
}

fn figure19(scene: &Scene) -> Figure {
    let contacts = scene.static_outcome::<ExactKernel>().contacts;
    let on = |i: usize| match contacts.get(i) {
        Some(ContactKind::Vertex(j)) => format!("vertex {j}"),
        Some(ContactKind::Edge(e)) => format!("edge {e}"),
        None => "nothing".into(),
    };
    let s = scene.surfaces();
    let caption = vec![
        format!(
            "Figure 19: two palms hold the block in the presence of gravity and contact friction. θ = {} is the orientation of the block (its edge 0 against the horizontal); φ₁ = {} and φ₂ = {} are the orientations of the contact normals n₁ and n₂ of palm 1 (left) and palm 2 (right), measured counter-clockwise from the horizontal. A horizontal palm under the part has φ = 90°.",
            degrees(scene.theta()),
            degrees(&s[0].phi),
            degrees(&s[1].phi)
        ),
        format!(
            "Palm 1 touches {} and palm 2 touches {} (contacts 1 and 2); gravity g acts through the centre of mass. Friction {} at palm 1 and {} at palm 2.",
            on(0),
            on(1),
            decimal(&s[0].mu),
            decimal(&s[1].mu)
        ),
    ];
    let svg = notation_svg(
        scene,
        FigureText {
            title: "Figure 19: notation",
            caption: &caption,
        },
    );
    figure(19, "Figure 19: notation".into(), caption, svg)
}

/// The Figure 20 slice: the block of `fixtures/figure18.json` decomposed at θ = 20°.
pub fn figure20_slice() -> Result<Slice, FigureError> {
    let task = paper_task("figure18")?;
    Ok(Slice::new(&task, Angle::from_degrees(20.0).angle)?)
}

fn figure20(slice: &Slice) -> Result<Figure, FigureError> {
    let task = paper_task("figure18")?;
    // The letters of the regions without equilibrium, with how many regions have each.
    let mut falling: Vec<(char, &'static str, usize)> = Vec::new();
    for i in 0..slice.regions.len() {
        if let Label::NoEquilibrium(m) = slice.region_letter(i) {
            match falling.iter_mut().find(|(l, _, _)| *l == m.letter()) {
                Some(entry) => entry.2 += 1,
                None => falling.push((m.letter(), m.meaning(), 1)),
            }
        }
    }
    let falling = falling
        .iter()
        .map(|(l, meaning, k)| format!("'{l}' means the part {meaning} ({k} regions)"))
        .collect::<Vec<_>>()
        .join("; ");
    let n = task.part.len();
    let caption = vec![
        format!(
            "Figure 20: the (φ₁, φ₂) space of palm orientations for the 83 × 18 mm block (its centre of mass at its centre) fixed at θ = 20° (μ₁ = {}, μ₂ = {}), as in Figure 18, cut by a certified cylindrical decomposition into {} cells and {} regions of invariant static label. Each region's representative state is a dot with its letter: a hexadecimal digit encodes the sliding modes possible in equilibrium; without equilibrium, {}.",
            decimal(&task.friction[0]),
            decimal(&task.friction[1]),
            slice.cells.len(),
            slice.regions.len(),
            if falling.is_empty() { "no region".to_string() } else { falling }
        ),
        format!(
            "Curves: where an edge of one friction cone meets an edge of the other on the centre-of-mass vertical; the axis-parallel lines are where the positive-span test can change. Dashed lines: a palm flush on an edge. White: the {} of {} vertex-pair squares where both palms would touch the same vertex.",
            n * n - slice.rectangles.len(),
            n * n
        ),
    ];
    let svg = captioned_slice_svg(
        slice,
        &format!(
            "Figure 20: {} at θ = 20°, cells by static label, letters at region samples",
            task.name
        ),
        &caption,
    );
    Ok(figure(
        20,
        "Figure 20: the decomposition at θ = 20°".into(),
        caption,
        svg,
    ))
}

/// A plan drawn as a filmstrip.
#[derive(Clone, Debug)]
pub struct PaperPlan {
    /// The figure.
    pub figure: u32,
    /// The task.
    pub task: Task,
    /// The plan, checked.
    pub plan: Plan,
}

/// A section 5 scene and its run in the engine.
#[derive(Clone, Debug)]
pub struct PaperRun {
    /// The friction-cone figure.
    pub cones_figure: u32,
    /// The simulation figure.
    pub simulation_figure: u32,
    /// The scene.
    pub scene: LoadedScene,
    /// Its run.
    pub run: Section5Run,
}

/// What the figures are drawn from: the plans, the engine's runs and the exact objects.
#[derive(Clone, Debug)]
pub struct PaperData {
    /// Figures 3, 4 and 5.
    pub plans: Vec<PaperPlan>,
    /// Figure 6: the flip's world and its run.
    pub figure6: (FlipOptions, FlipRun),
    /// Figures 8 to 17.
    pub runs: Vec<PaperRun>,
    /// Figure 18.
    pub figure18: Figure18,
    /// Figure 19.
    pub figure19: Scene,
    /// Figure 20.
    pub figure20: Slice,
}

/// Plans the three plans, runs the five scenes and builds the exact objects of every figure.
/// Planning is the slow part: seconds each in a release build.
pub fn paper_data() -> Result<PaperData, FigureError> {
    let fig3 = paper_task("figure3")?;
    let fig4 = paper_task("figure4")?;
    // The three searches are independent: one per core.
    let plans = [
        (3, fig3, PlanOptions::default()),
        (4, fig4.clone(), PlanOptions::default()),
        (5, fig4, figure5_options()),
    ]
    .into_par_iter()
    .map(|(figure, task, options)| {
        let plan = paper_plan(figure, &task, &options)?;
        Ok(PaperPlan { figure, task, plan })
    })
    .collect::<Result<Vec<_>, FigureError>>()?;
    let options = Section5Options::default();
    let mut runs = Vec::new();
    for (cones_figure, simulation_figure) in SECTION5 {
        let scene = paper_scene(&format!("figure{cones_figure}"))?;
        let run = run(&scene, &options).map_err(|source| FigureError::Section5 {
            figure: simulation_figure,
            source,
        })?;
        runs.push(PaperRun {
            cones_figure,
            simulation_figure,
            scene,
            run,
        });
    }
    let flip = FlipOptions::default();
    let flipped = run_flip(&FlipTrajectory::figure6(), &flip)?;
    Ok(PaperData {
        plans,
        figure6: (flip, flipped),
        runs,
        figure18: figure18_configuration()?,
        figure19: figure19_scene()?,
        figure20: figure20_slice()?,
    })
}

/// For each of `times`, the sample nearest it (none if there are no samples).
fn nearest<'a, S>(
    samples: &'a [S],
    times: &'a [f64],
    t_s: impl Fn(&S) -> f64 + 'a,
) -> impl Iterator<Item = &'a S> + 'a {
    times.iter().filter_map(move |&t| {
        samples
            .iter()
            .min_by(|a, b| (t_s(a) - t).abs().total_cmp(&(t_s(b) - t).abs()))
    })
}

/// The frames of a flip run drawn at [`FLIP_TIMES_S`]: the samples nearest those times.
pub fn flip_frames(run: &FlipRun) -> Vec<FlipFrame> {
    nearest(&run.samples, &FLIP_TIMES_S, |s| s.t_s)
        .map(|s| FlipFrame {
            t_s: s.t_s,
            palm: [s.palm.x_mm, s.palm.y_mm, s.palm.angle_deg],
            block: [s.part.x_mm, s.part.y_mm, s.part.angle_deg],
        })
        .collect()
}

fn figure6(options: &FlipOptions, run: &FlipRun) -> Figure {
    let [w, h] = options.block_mm;
    let ends = match run.outcome {
        crate::sim::FlipOutcome::Upright => "ends standing upright on the palm",
        crate::sim::FlipOutcome::NotTurned => "falls back: it is not turned",
        crate::sim::FlipOutcome::PalmSlipped => "is left behind: the palm slips out from under it",
        crate::sim::FlipOutcome::Other => "ends neither upright nor lying",
    };
    let caption = vec![
        format!(
            "Figure 6: an accelerating palm reorients a block. The palm tilts its trailing side              down 5°, accelerates sharply to the right so that inertia tips the block up about              its trailing corner, coasts, then accelerates left and up to brake the turn. In              the physics engine the {w} × {h} mm block {ends} (θ = {:.1}°; its corner slid              {:.1} mm along the palm).",
            run.final_theta_deg, run.slip_mm
        ),
        format!(
            "Scale: the palm is {} mm long. Time is in hundredths of a second. Gravity acts              down at {} m/s². Friction μ = {}. The accelerations peak at {:.0} G.",
            options.palm_length_mm, options.engine.gravity_m_s2, options.mu, run.peak_accel_g
        ),
    ];
    let title = "Figure 6: one palm flips a block upright".to_string();
    let svg = flip_svg(
        options.block_mm,
        options.palm_length_mm,
        &flip_frames(run),
        FigureText {
            title: &title,
            caption: &caption,
        },
    );
    figure(6, title, caption, svg)
}

/// The lead sentence of each plan figure's caption.
fn plan_lead(figure: u32) -> &'static str {
    match figure {
        3 => "a plan for reorienting the 83 × 18 mm rectangular block with two palms, generated automatically from the block's geometry and the friction.",
        4 => "a plan for reorienting the five-sided block with two palms.",
        _ => "a different plan for the same block as in Figure 4, found with a SLIDE costing the search half a primitive (twopalm plan --slide-cost 0.5).",
    }
}

/// Every figure twopalm regenerates ([`NUMBERS`]), in order, drawn from `data`.
pub fn paper_figures(data: &PaperData) -> Result<Vec<Figure>, FigureError> {
    let mut out = Vec::new();
    for p in &data.plans {
        out.push(plan_figure(
            p.figure,
            &p.task,
            &p.plan,
            plan_lead(p.figure),
        )?);
    }
    out.push(figure6(&data.figure6.0, &data.figure6.1));
    for r in &data.runs {
        out.push(cones_figure(r.cones_figure, &r.scene));
        out.push(simulation_figure(
            r.simulation_figure,
            r.cones_figure,
            &r.scene,
            &r.run,
        ));
    }
    out.push(figure18(&data.figure18)?);
    out.push(figure19(&data.figure19));
    out.push(figure20(&data.figure20)?);
    Ok(out)
}

/// Writes figures into `dir` (made if missing) and returns the paths written.
pub fn write_figures(dir: &Path, figures: &[Figure]) -> Result<Vec<PathBuf>, FigureError> {
    let fail = |path: &Path| {
        let path = path.to_path_buf();
        move |source| FigureError::Write { path, source }
    };
    std::fs::create_dir_all(dir).map_err(fail(dir))?;
    figures
        .iter()
        .map(|f| {
            let path = dir.join(&f.file_name);
            std::fs::write(&path, &f.svg).map_err(fail(&path))?;
            Ok(path)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_fixture_is_built_in() {
        for (name, _) in FIXTURES {
            let loaded = if ["figure3", "figure4", "figure18"].contains(&name) {
                paper_task(name).map(|_| ())
            } else {
                paper_scene(name).map(|_| ())
            };
            assert!(loaded.is_ok(), "{name}: {loaded:?}");
        }
    }
}
