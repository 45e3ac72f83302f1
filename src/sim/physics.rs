//! The physics engine as the executor sees it: one part, its palms, fixed flats, and a clock,
//! at a millimetre and degree interface. Two engines implement it, rapier2d-f64
//! ([`super::engine::Engine`]) and Box2D v3 ([`super::box2d::Box2dEngine`]), and
//! [`EngineKind`] names which one a run uses.

/// Which physics engine executes a plan.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum EngineKind {
    /// rapier2d-f64, in f64 ([`super::engine::Engine`]): the default everywhere.
    #[default]
    Rapier,
    /// Box2D v3 through `boxdd`, in f32 ([`super::box2d::Box2dEngine`]).
    Box2d,
}

impl EngineKind {
    /// Both engines, rapier first.
    pub const ALL: [EngineKind; 2] = [EngineKind::Rapier, EngineKind::Box2d];

    /// The engine's name in reports and on the command line: `rapier` or `box2d`.
    pub fn name(self) -> &'static str {
        match self {
            EngineKind::Rapier => "rapier",
            EngineKind::Box2d => "box2d",
        }
    }

    /// The engine library, for the human report.
    pub fn library(self) -> &'static str {
        match self {
            EngineKind::Rapier => "rapier2d-f64",
            EngineKind::Box2d => "Box2D v3 (boxdd)",
        }
    }
}

/// A world of one part between palms, in millimetres, degrees and seconds, in the world frame
/// of the crate's conventions. Palms and fixed flats are thin boxes whose top face is the
/// contact surface, posed by the centre of that face and the angle φ of its normal.
pub trait PhysicsEngine {
    /// A handle to a body.
    type Body: Copy;

    /// The time step, s.
    fn dt_s(&self) -> f64;

    /// Gravity, m/s².
    fn gravity_m_s2(&self) -> f64;

    /// Adds the part as a dynamic body at `pose` (its frame origin and θ), so that each of
    /// its contacts has exactly the coefficient of the flat it touches. `None` if the
    /// vertices are not a convex polygon the engine accepts.
    fn add_part(&mut self, part: &PartShape, pose: Pose2) -> Option<Self::Body>;

    /// Adds a rigid, kinematic palm of usable length `length_mm` and friction coefficient
    /// `mu` at `pose`.
    fn add_palm(&mut self, length_mm: f64, mu: f64, pose: Pose2) -> Self::Body;

    /// Adds a compliant palm: a dynamic flat of `mass_kg`, free of gravity, held to a
    /// kinematic anchor at the commanded pose rigidly along the palm and in angle, and by a
    /// critically damped spring of `stiffness_n_per_mm` along its normal. The handle drives
    /// the anchor and touches with the flat.
    fn add_compliant_palm(
        &mut self,
        length_mm: f64,
        mu: f64,
        pose: Pose2,
        mass_kg: f64,
        stiffness_n_per_mm: f64,
    ) -> Self::Body;

    /// Sets a compliant palm's preload: the spring's rest position beyond the anchor, along
    /// the palm's normal, mm. No effect on a rigid palm.
    fn set_preload(&mut self, palm: Self::Body, preload_mm: f64);

    /// Adds a fixed flat (an incline or a table), posed like a palm.
    fn add_fixed(&mut self, length_mm: f64, mu: f64, pose: Pose2) -> Self::Body;

    /// Where a palm should be at the end of the next step.
    fn drive_palm(&mut self, palm: Self::Body, pose: Pose2);

    /// Teleports a palm (no velocity): for placing it before it touches anything.
    fn place_palm(&mut self, palm: Self::Body, pose: Pose2);

    /// Takes a palm out of the world (it is away) or puts it back.
    fn set_present(&mut self, palm: Self::Body, present: bool);

    /// Advances one step.
    fn step(&mut self);

    /// A body's pose: for the part, its frame origin (the nominal centre of mass) and θ.
    fn pose(&mut self, id: Self::Body) -> Pose2;

    /// A body's velocity: mm/s of its frame origin, and °/s.
    fn velocity(&mut self, id: Self::Body) -> Pose2;

    /// Whether two bodies are touching.
    fn touching(&mut self, a: Self::Body, b: Self::Body) -> bool;
}

/// A pose at the interface: position in mm and an angle in degrees.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Pose2 {
    /// mm.
    pub x_mm: f64,
    /// mm.
    pub y_mm: f64,
    /// Degrees. For a palm: φ, the angle of its contact normal. For the part: θ.
    pub angle_deg: f64,
}

impl Pose2 {
    /// A pose from its parts.
    pub fn new(x_mm: f64, y_mm: f64, angle_deg: f64) -> Pose2 {
        Pose2 {
            x_mm,
            y_mm,
            angle_deg,
        }
    }
}

/// The part as the engine sees it: a convex polygon and its mass distribution.
#[derive(Clone, Debug, PartialEq)]
pub struct PartShape {
    /// Vertices, mm, counter-clockwise, relative to the body's frame origin (the nominal centre
    /// of mass).
    pub vertices_mm: Vec<[f64; 2]>,
    /// The true centre of mass in the same frame, mm: `[0, 0]` unless it is perturbed.
    pub center_of_mass_mm: [f64; 2],
}

pub(super) const MM: f64 = 1e-3;

/// The part's areal density, kg/m² (a 1 m thick plate of water). Only ratios matter, since
/// the palms are kinematic (or, compliant, scaled to the part).
pub(super) const AREAL_DENSITY_KG_M2: f64 = 1000.0;

impl PartShape {
    /// The part's mass in the engine, kg.
    pub fn mass_kg(&self) -> f64 {
        let v = &self.vertices_mm;
        let twice_area_mm2: f64 = (0..v.len())
            .map(|k| {
                let (a, b) = (v[k], v[(k + 1) % v.len()]);
                a[0] * b[1] - a[1] * b[0]
            })
            .sum();
        AREAL_DENSITY_KG_M2 * twice_area_mm2.abs() / 2.0 * MM * MM
    }
}
