//! The paper's section 5 book-placing figures (Figures 8, 10, 12, 14 and 16) in the engine.
//!
//! A scene file ([`load_scene`]) puts a block at orientation θ between a table and a palm. Here
//! that scene becomes an engine world: the table is a long fixed flat, the palm a kinematic
//! flat, and the block a dynamic body placed so that it touches both at the vertices the exact
//! mechanics finds. The palm then moves as the file says (or holds still), and the block's
//! motion, measured against the table and against the palm, is sorted into an [`Outcome`] that
//! can be compared with the exact prediction.
//!
//! The palm's motion comes from the file's `sliding` field ([`palm_motion`]):
//!
//! - no surface sliding: the palm holds still;
//! - the part sliding along the table (`sliding` on the table): the palm carries it that way,
//!   so the palm moves along the table's tangent in that direction (Figures 12 and 14: `-t` on
//!   the table, `t = (−1, 0)`, so the palm moves right);
//! - the part sliding relative to the palm (`sliding` on the palm) while it rests on the fixed
//!   table: the palm moves along its own tangent the opposite way (Figure 16: `+t` on the palm
//!   at 135°, so the palm slides out to the upper right).
//!
//! The speed is not in the file; [`Section5Options::speed_mm_s`] sets it (a slow, quasi-static
//! 20 mm/s by default), reached by a gentle ramp after a short settling pause.

use std::path::Path;

use crate::algebra::{to_f64, ExactKernel};
use crate::mechanics::{load_scene, InitialMotion, LoadedScene, SlipDir, Support};
use crate::task::TaskError;

use super::engine::{BodyId, Engine, EngineSettings};
use super::physics::{PartShape, Pose2};

/// How a section 5 scene is built, run and judged.
#[derive(Clone, Debug, PartialEq)]
pub struct Section5Options {
    /// The engine.
    pub engine: EngineSettings,
    /// How long the whole run lasts, s (the paper shows its simulations after 0.08 s).
    pub duration_s: f64,
    /// How long the palm holds still before it moves, s: the contacts settle first.
    pub settle_s: f64,
    /// How long the palm takes to reach its speed, s (a constant acceleration): starting at
    /// full speed would jolt the block.
    pub ramp_s: f64,
    /// The palm's speed once it moves, mm/s.
    pub speed_mm_s: f64,
    /// The table's length, mm (centred under the block).
    pub table_length_mm: f64,
    /// How far the palm reaches past its contact point in each direction along itself, mm.
    pub palm_reach_mm: f64,
    /// The least gap between the palm's lower end and the table, mm: the palm's lower reach is
    /// cut short so that the two flats never overlap.
    pub palm_clearance_mm: f64,
    /// How often the run is sampled, s.
    pub sample_s: f64,
    /// The thresholds of the outcome.
    pub thresholds: Thresholds,
}

impl Default for Section5Options {
    fn default() -> Self {
        Section5Options {
            engine: EngineSettings::default(),
            duration_s: 0.6,
            settle_s: 0.05,
            ramp_s: 0.1,
            speed_mm_s: 20.0,
            table_length_mm: 400.0,
            palm_reach_mm: 30.0,
            palm_clearance_mm: 2.0,
            sample_s: 0.01,
            thresholds: Thresholds::default(),
        }
    }
}

/// The tolerances that sort a run into an [`Outcome`].
///
/// The defaults sit well above the engine's contact compliance and well below what a fall
/// shows. With rapier's default soft contacts (before [`EngineSettings`] stiffened them), a
/// block wedged at rest between the table and the palm (Figure 10) sinks about 0.3 mm into
/// the palm and creeps 0.14 mm down it, turning 0.27° in 0.6 s; with the engine's stiff
/// contacts it moves less than 0.001 mm. A block that falls (Figures 8 and 12) drops 2.5 mm
/// or more and turns 5° or more within the default run.
#[derive(Clone, Debug, PartialEq)]
pub struct Thresholds {
    /// The block stays: its centre of mass moved less than this in the world, mm.
    pub stay_mm: f64,
    /// The block stays: it turned less than this, degrees.
    pub stay_deg: f64,
    /// The block tracks the palm: its centre of mass moved less than this relative to the
    /// palm, mm.
    pub track_mm: f64,
    /// The block tracks the palm: it turned less than this, degrees (the palm only translates).
    pub track_deg: f64,
    /// The block falls: its centre of mass dropped at least this far, mm.
    pub fall_mm: f64,
    /// The palm moved: it travelled at least this far, mm. Below [`Thresholds::stay_mm`] it
    /// held still; in between, the run is [`Outcome::Other`].
    pub palm_moved_mm: f64,
}

impl Default for Thresholds {
    fn default() -> Self {
        Thresholds {
            stay_mm: 0.25,
            stay_deg: 0.5,
            track_mm: 0.25,
            track_deg: 0.5,
            fall_mm: 1.0,
            palm_moved_mm: 2.0,
        }
    }
}

/// What the block did, as the paper's section 5 names it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Outcome {
    /// The block's centre of mass dropped: it slips and rotates down. In Figure 8 it falls
    /// freely; in Figure 12 it is lowered as fast as the receding palm lets it.
    Falls,
    /// The palm held still and so did the block (Figure 10).
    Stays,
    /// The palm moved and the block moved with it, without turning (Figure 14).
    Tracks,
    /// The palm slid out along the block while the block stayed put in the world (Figure 16).
    SlipsOut,
    /// None of the above: the block moved, but neither fell nor followed the palm.
    Other,
}

impl Outcome {
    /// The outcome of measured motions, by the [`Thresholds`]: falling first (a drop of the
    /// centre of mass), then staying (nothing moved), staying while the palm moved (slips
    /// out), and moving with the palm (tracks).
    pub fn of(m: &Measured, th: &Thresholds) -> Outcome {
        let norm = |v: [f64; 2]| v[0].hypot(v[1]);
        let palm = norm(m.palm_displacement_mm);
        if m.drop_mm >= th.fall_mm {
            Outcome::Falls
        } else if norm(m.part_displacement_mm) < th.stay_mm && m.rotation_deg.abs() < th.stay_deg {
            if palm < th.stay_mm {
                Outcome::Stays
            } else if palm >= th.palm_moved_mm {
                Outcome::SlipsOut
            } else {
                Outcome::Other
            }
        } else if palm >= th.palm_moved_mm
            && norm(m.relative_displacement_mm) < th.track_mm
            && m.rotation_deg.abs() < th.track_deg
        {
            Outcome::Tracks
        } else {
            Outcome::Other
        }
    }
}

/// How the palm moves in a run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PalmMotion {
    /// The palm holds still.
    Still,
    /// The palm translates along this unit world direction.
    Along([f64; 2]),
}

/// What a run measured, from the block's first placement to the end.
#[derive(Clone, Debug, PartialEq)]
pub struct Measured {
    /// How far the palm moved, mm (world x and y).
    pub palm_displacement_mm: [f64; 2],
    /// How far the block's centre of mass moved in the world, mm.
    pub part_displacement_mm: [f64; 2],
    /// How far the block's centre of mass moved relative to the palm, mm: the part's
    /// displacement less the palm's (the palm only translates).
    pub relative_displacement_mm: [f64; 2],
    /// How far the block turned, degrees (counter-clockwise positive).
    pub rotation_deg: f64,
    /// The largest turn over the run, degrees (signed, of the largest magnitude).
    pub peak_rotation_deg: f64,
    /// How far the centre of mass dropped, mm (negative if it rose).
    pub drop_mm: f64,
    /// How far the part vertex that touched the table at the start moved along the table's
    /// tangent `t`, mm: the slip at the table contact (`+t` is to the left).
    pub table_slip_mm: f64,
    /// How far the part vertex that touched the palm at the start moved along the palm's
    /// tangent `t`, relative to the palm, mm: the slip at the palm contact.
    pub palm_slip_mm: f64,
    /// Whether the block touches the table at the end.
    pub touching_table: bool,
    /// Whether the block touches the palm at the end.
    pub touching_palm: bool,
}

/// The block and the palm at one moment of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct Section5Sample {
    /// Time, s.
    pub t_s: f64,
    /// The block's pose (its centre of mass and θ).
    pub part: Pose2,
    /// How far the palm has moved, mm.
    pub palm_displacement_mm: [f64; 2],
}

/// One run of a section 5 scene.
#[derive(Clone, Debug, PartialEq)]
pub struct Section5Run {
    /// The scene's name.
    pub name: String,
    /// How the palm moved.
    pub motion: PalmMotion,
    /// What was measured.
    pub measured: Measured,
    /// What the measurements say the block did.
    pub outcome: Outcome,
    /// The run every [`Section5Options::sample_s`], from the placement (t = 0) to the end.
    pub samples: Vec<Section5Sample>,
}

/// Why a scene cannot be run.
#[derive(Debug, thiserror::Error)]
pub enum Section5Error {
    /// The scene file could not be loaded.
    #[error(transparent)]
    Load(#[from] TaskError),
    /// The scene is not one table and one palm.
    #[error("a section 5 scene is one table and one palm")]
    NotTableAndPalm,
    /// Both contacts start out sliding: the file does not say how the palm moves.
    #[error("both surfaces are sliding: the palm's motion is not determined")]
    BothSliding,
    /// The exact mechanics found no contact for some surface.
    #[error("the mechanics found no contact for the {0}")]
    NoContact(&'static str),
    /// The engine refused the part's polygon.
    #[error("the part is not a convex polygon for the engine")]
    BadShape,
}

/// The engine world of a section 5 scene, placed but not yet run.
#[derive(Debug)]
pub struct Section5World {
    /// The engine.
    pub engine: Engine,
    /// The block.
    pub part: BodyId,
    /// The table (fixed).
    pub table: BodyId,
    /// The palm (kinematic).
    pub palm: BodyId,
    /// Where the block was placed: its centre of mass and θ.
    pub part_start: Pose2,
    /// Where the palm was placed: the centre of its contact surface and φ.
    pub palm_start: Pose2,
    /// The palm's length, mm.
    pub palm_length_mm: f64,
    /// The part vertex touching the table at the start, in the part frame, mm.
    pub table_vertex_mm: [f64; 2],
    /// The part vertex touching the palm at the start, in the part frame, mm.
    pub palm_vertex_mm: [f64; 2],
    /// The table's unit tangent `t = (−sin φ, cos φ) = (−1, 0)`.
    pub table_tangent: [f64; 2],
    /// The palm's unit tangent `t = (−sin φ, cos φ)`.
    pub palm_tangent: [f64; 2],
}

impl Section5World {
    /// Where a part-frame point is in the world when the part is at `pose`, mm.
    pub fn world_point(pose: Pose2, v: [f64; 2]) -> [f64; 2] {
        let (s, c) = pose.angle_deg.to_radians().sin_cos();
        [
            pose.x_mm + c * v[0] - s * v[1],
            pose.y_mm + s * v[0] + c * v[1],
        ]
    }
}

/// The indices of the table and the palm among the scene's surfaces.
fn table_and_palm(loaded: &LoadedScene) -> Result<(usize, usize), Section5Error> {
    let s = loaded.scene.surfaces();
    match (s.len(), s.iter().position(|x| x.support == Support::Table)) {
        (2, Some(t)) if s[1 - t].support != Support::Table => Ok((t, 1 - t)),
        _ => Err(Section5Error::NotTableAndPalm),
    }
}

/// The unit tangent `t = (−sin φ, cos φ)` of a surface at `phi_rad`.
fn tangent(phi_rad: f64) -> [f64; 2] {
    let (s, c) = phi_rad.sin_cos();
    [-s, c]
}

fn sign(d: SlipDir) -> f64 {
    match d {
        SlipDir::Plus => 1.0,
        SlipDir::Minus => -1.0,
    }
}

/// How the scene file says the palm moves (see the module documentation): the part sliding on
/// the table means the palm carries it along the table; the part sliding on the palm means the
/// palm slides out along itself the other way.
pub fn palm_motion(loaded: &LoadedScene) -> Result<PalmMotion, Section5Error> {
    let (ti, pi) = table_and_palm(loaded)?;
    let surfaces = loaded.scene.surfaces();
    let at = |i: usize| {
        loaded
            .initial
            .get(i)
            .copied()
            .unwrap_or(InitialMotion::AtRest)
    };
    match (at(ti), at(pi)) {
        (InitialMotion::AtRest, InitialMotion::AtRest) => Ok(PalmMotion::Still),
        (InitialMotion::Sliding(d), InitialMotion::AtRest) => {
            let t = tangent(surfaces[ti].phi.to_radians());
            Ok(PalmMotion::Along([sign(d) * t[0], sign(d) * t[1]]))
        }
        (InitialMotion::AtRest, InitialMotion::Sliding(d)) => {
            let t = tangent(surfaces[pi].phi.to_radians());
            Ok(PalmMotion::Along([-sign(d) * t[0], -sign(d) * t[1]]))
        }
        (InitialMotion::Sliding(_), InitialMotion::Sliding(_)) => Err(Section5Error::BothSliding),
    }
}

/// Builds the engine world of a table-and-palm scene: the table's surface is the line y = 0,
/// the block sits at θ with the table's contact vertex on it and its centre of mass at x = 0,
/// and the palm's surface passes through the palm's contact vertex at φ. The contacts are the
/// ones the exact mechanics finds; the placement is computed from the exact vertex offsets,
/// rounded to f64.
pub fn build_world(
    loaded: &LoadedScene,
    options: &Section5Options,
) -> Result<Section5World, Section5Error> {
    let (ti, pi) = table_and_palm(loaded)?;
    let scene = &loaded.scene;
    let n = scene.part().len();
    let contacts = scene.static_outcome::<ExactKernel>().contacts;
    let vertex = |i: usize, what: &'static str| {
        contacts
            .get(i)
            .and_then(|c| c.vertices(n).first().copied())
            .ok_or(Section5Error::NoContact(what))
    };
    let offset = |j: usize| scene.world_offset_f64(j);
    let (table_vertex, palm_vertex) = (vertex(ti, "table")?, vertex(pi, "palm")?);
    let table_offset = offset(table_vertex);
    let palm_offset = offset(palm_vertex);
    let part_vertex = |j: usize| {
        let v = scene.part().vertex(j);
        [to_f64(&v[0]), to_f64(&v[1])]
    };

    let com = [0.0, -table_offset[1]];
    let theta_deg = scene.theta().to_degrees();
    let part_start = Pose2::new(com[0], com[1], theta_deg);

    // The palm: along its tangent pointing up (or along +t if it is horizontal), reaching
    // `palm_reach_mm` past the contact upwards and as far downwards as the table allows.
    let phi = scene.surfaces()[pi].phi.to_radians();
    let t = tangent(phi);
    let up = if t[1] < 0.0 { [-t[0], -t[1]] } else { t };
    let contact = [com[0] + palm_offset[0], com[1] + palm_offset[1]];
    let reach = options.palm_reach_mm;
    let down = if up[1] > 1e-9 {
        reach.min(((contact[1] - options.palm_clearance_mm) / up[1]).max(0.0))
    } else {
        reach
    };
    let mid = (reach - down) / 2.0;
    let palm_start = Pose2::new(
        contact[0] + up[0] * mid,
        contact[1] + up[1] * mid,
        phi.to_degrees(),
    );
    let palm_length_mm = reach + down;

    let mut engine = Engine::new(&options.engine);
    let table = engine.add_fixed(
        options.table_length_mm,
        to_f64(&scene.surfaces()[ti].mu),
        Pose2::new(0.0, 0.0, 90.0),
    );
    let palm = engine.add_palm(palm_length_mm, to_f64(&scene.surfaces()[pi].mu), palm_start);
    let shape = PartShape {
        vertices_mm: scene
            .part()
            .vertices()
            .iter()
            .map(|v| [to_f64(&v[0]), to_f64(&v[1])])
            .collect(),
        center_of_mass_mm: [0.0, 0.0],
    };
    let part = engine
        .add_part(&shape, part_start)
        .ok_or(Section5Error::BadShape)?;
    Ok(Section5World {
        engine,
        part,
        table,
        palm,
        part_start,
        palm_start,
        palm_length_mm,
        table_vertex_mm: part_vertex(table_vertex),
        palm_vertex_mm: part_vertex(palm_vertex),
        table_tangent: tangent(scene.surfaces()[ti].phi.to_radians()),
        palm_tangent: t,
    })
}

/// How far the palm has travelled at time `t_s`: still for `settle_s`, then a constant
/// acceleration to `speed` over `ramp_s`, then constant speed.
fn travel_mm(t_s: f64, o: &Section5Options) -> f64 {
    let t = (t_s - o.settle_s).max(0.0);
    if o.ramp_s <= 0.0 {
        o.speed_mm_s * t
    } else if t < o.ramp_s {
        o.speed_mm_s * t * t / (2.0 * o.ramp_s)
    } else {
        o.speed_mm_s * (t - o.ramp_s / 2.0)
    }
}

/// Runs a loaded scene: builds its world ([`build_world`]), moves the palm as the file says
/// ([`palm_motion`]) for `duration_s`, and measures and judges what the block did.
pub fn run(loaded: &LoadedScene, options: &Section5Options) -> Result<Section5Run, Section5Error> {
    let motion = palm_motion(loaded)?;
    let mut w = build_world(loaded, options)?;
    let dt = options.engine.dt_s;
    let steps = (options.duration_s / dt).round() as usize;
    let start = w.part_start;
    let mut peak_rotation_deg: f64 = 0.0;
    let mut palm_displacement_mm = [0.0, 0.0];
    let every = ((options.sample_s / dt).round() as usize).max(1);
    let mut samples = vec![Section5Sample {
        t_s: 0.0,
        part: start,
        palm_displacement_mm,
    }];
    for k in 1..=steps {
        if let PalmMotion::Along(d) = motion {
            let s = travel_mm(k as f64 * dt, options);
            palm_displacement_mm = [d[0] * s, d[1] * s];
            let p = w.palm_start;
            w.engine.drive_palm(
                w.palm,
                Pose2::new(
                    p.x_mm + palm_displacement_mm[0],
                    p.y_mm + palm_displacement_mm[1],
                    p.angle_deg,
                ),
            );
        }
        w.engine.step();
        let pose = w.engine.pose(w.part);
        let r = pose.angle_deg - start.angle_deg;
        if r.abs() > peak_rotation_deg.abs() {
            peak_rotation_deg = r;
        }
        if k % every == 0 || k == steps {
            samples.push(Section5Sample {
                t_s: k as f64 * dt,
                part: pose,
                palm_displacement_mm,
            });
        }
    }
    let end = w.engine.pose(w.part);
    let part_displacement_mm = [end.x_mm - start.x_mm, end.y_mm - start.y_mm];
    let moved = |v: [f64; 2]| {
        let (a, b) = (
            Section5World::world_point(start, v),
            Section5World::world_point(end, v),
        );
        [b[0] - a[0], b[1] - a[1]]
    };
    let dot = |a: [f64; 2], b: [f64; 2]| a[0] * b[0] + a[1] * b[1];
    let table_slip_mm = dot(moved(w.table_vertex_mm), w.table_tangent);
    let palm_vertex = moved(w.palm_vertex_mm);
    let palm_slip_mm = dot(
        [
            palm_vertex[0] - palm_displacement_mm[0],
            palm_vertex[1] - palm_displacement_mm[1],
        ],
        w.palm_tangent,
    );
    let measured = Measured {
        palm_displacement_mm,
        part_displacement_mm,
        relative_displacement_mm: [
            part_displacement_mm[0] - palm_displacement_mm[0],
            part_displacement_mm[1] - palm_displacement_mm[1],
        ],
        rotation_deg: end.angle_deg - start.angle_deg,
        peak_rotation_deg,
        drop_mm: start.y_mm - end.y_mm,
        table_slip_mm,
        palm_slip_mm,
        touching_table: w.engine.touching(w.part, w.table),
        touching_palm: w.engine.touching(w.part, w.palm),
    };
    Ok(Section5Run {
        name: loaded.name.clone(),
        motion,
        outcome: Outcome::of(&measured, &options.thresholds),
        measured,
        samples,
    })
}

/// Loads a scene file ([`load_scene`]) and [`run`]s it.
pub fn run_fixture(path: &Path, options: &Section5Options) -> Result<Section5Run, Section5Error> {
    run(&load_scene(path)?, options)
}
