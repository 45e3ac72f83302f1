//! The physics engine: a thin, documented setup of `rapier2d-f64` for a part between palms.
//!
//! Everything at this interface is in millimetres, degrees and seconds, in the world frame of
//! the crate's conventions; inside, rapier works in metres. The settings that matter are the
//! ones measured for docs/MECHANICS.md §7, and the sanity tests in `tests/sim.rs` guard them.

use rapier2d_f64::prelude::*;

use super::physics::{PartShape, Pose2, AREAL_DENSITY_KG_M2, MM};

/// Engine settings: fixed for every plan, and reported with every result.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct EngineSettings {
    /// The time step, s. 1 ms: a sticking contact on a palm turning at 10°/s moves 0.17 mrad
    /// a step, far below the angles we judge.
    pub dt_s: f64,
    /// Solver iterations per step. Fewer let a part resting on a turning palm creep.
    pub solver_iterations: usize,
    /// rapier's length unit, in metres: the size of a typical object, which scales its
    /// tolerances. 0.01 suits parts of a few centimetres.
    pub length_unit_m: f64,
    /// Gravity, m/s².
    pub gravity_m_s2: f64,
    /// The natural frequency of rapier's soft contact constraint, Hz. rapier's default
    /// (30 Hz, 60 Hz against fixed or kinematic bodies, damping ratio 10) resolves a
    /// penetration over about 50 ms, so a palm turning at 10°/s sinks 0.5 mm into the part it
    /// carries and tilts it 0.3° against the palm. At 1000 Hz the penetration is below 1 µm.
    pub contact_natural_frequency_hz: f64,
    /// The damping ratio of the soft contact constraint (1: critically damped).
    pub contact_damping_ratio: f64,
    /// How thick a palm is, mm. Only its contact surface matters; the thickness keeps a part
    /// from tunnelling through it.
    pub palm_thickness_mm: f64,
}

impl Default for EngineSettings {
    fn default() -> Self {
        EngineSettings {
            dt_s: 1e-3,
            solver_iterations: 12,
            length_unit_m: 0.01,
            gravity_m_s2: 9.81,
            contact_natural_frequency_hz: 1000.0,
            contact_damping_ratio: 1.0,
            palm_thickness_mm: 4.0,
        }
    }
}

fn vector_mm(x_mm: f64, y_mm: f64) -> Vector {
    Vector::new(x_mm * MM, y_mm * MM)
}

/// A palm (or a fixed incline or table): a thin box whose top face is the contact surface.
/// Its pose is the centre of that face and the normal angle φ.
fn palm_box_pose(pose: Pose2, thickness_mm: f64) -> Pose {
    let phi = pose.angle_deg.to_radians();
    let (s, c) = phi.sin_cos();
    let centre = vector_mm(
        pose.x_mm - c * thickness_mm / 2.0,
        pose.y_mm - s * thickness_mm / 2.0,
    );
    // The box's local +y is the contact normal.
    Pose::new(centre, phi - std::f64::consts::FRAC_PI_2)
}

/// A collider with friction coefficient `mu`, combined by product (so a part of μ 1 on it
/// gets exactly `mu`), and no restitution.
fn surface(builder: ColliderBuilder, mu: f64) -> Collider {
    builder
        .friction(mu)
        .friction_combine_rule(CoefficientCombineRule::Multiply)
        .restitution(0.0)
        .restitution_combine_rule(CoefficientCombineRule::Min)
        .build()
}

/// A handle to a body in an [`Engine`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BodyId {
    body: RigidBodyHandle,
    collider: ColliderHandle,
}

/// A rapier world for one part and its palms.
pub struct Engine {
    world: PhysicsWorld,
    settings: EngineSettings,
    /// Each compliant palm's anchor, the joint to its flat, and the spring's stiffness (N/m)
    /// and damping.
    springs: Vec<(RigidBodyHandle, ImpulseJointHandle, f64, f64)>,
}

impl std::fmt::Debug for Engine {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Engine")
            .field("settings", &self.settings)
            .finish_non_exhaustive()
    }
}

impl Engine {
    /// An empty world with the given settings.
    pub fn new(settings: &EngineSettings) -> Engine {
        let mut world = PhysicsWorld::new();
        // Rapier's pipeline times every stage of every step by default; nothing here reads
        // those timings, and reading the clock that often costs a few percent of a run.
        world.physics_pipeline.counters.disable();
        world.gravity = Vector::new(0.0, -settings.gravity_m_s2);
        let p = &mut world.integration_parameters;
        p.dt = settings.dt_s;
        p.num_solver_iterations = settings.solver_iterations;
        p.length_unit = settings.length_unit_m;
        // With recycling, a contact that barely moves keeps its old points, and a part
        // sticking to a rotating palm starts slipping about 7° late.
        p.contact_recycling = false;
        for soft in [&mut p.contact_softness, &mut p.static_contact_softness] {
            soft.natural_frequency = settings.contact_natural_frequency_hz;
            soft.damping_ratio = settings.contact_damping_ratio;
        }
        Engine {
            world,
            settings: settings.clone(),
            springs: Vec::new(),
        }
    }

    /// The settings.
    pub fn settings(&self) -> &EngineSettings {
        &self.settings
    }

    /// Adds the part as a dynamic body at `pose` (its frame origin and θ), with friction
    /// coefficient 1 so that each contact's coefficient is the palm's (the coefficients
    /// multiply). Returns `None` if the vertices are not a convex polygon.
    pub fn add_part(&mut self, part: &PartShape, pose: Pose2) -> Option<BodyId> {
        let points: Vec<Vector> = part
            .vertices_mm
            .iter()
            .map(|v| vector_mm(v[0], v[1]))
            .collect();
        let shape = SharedShape::convex_polyline(points)?;
        let props = shape.mass_properties(AREAL_DENSITY_KG_M2);
        let com = vector_mm(part.center_of_mass_mm[0], part.center_of_mass_mm[1]);
        let shifted = MassProperties::new(com, props.mass(), props.principal_inertia());
        let body = RigidBodyBuilder::dynamic()
            .pose(Pose::new(
                vector_mm(pose.x_mm, pose.y_mm),
                pose.angle_deg.to_radians(),
            ))
            .additional_mass_properties(shifted)
            .can_sleep(false)
            .build();
        let collider = surface(ColliderBuilder::new(shape).density(0.0), 1.0);
        let body = self.world.insert_body(body);
        let collider = self.world.insert_collider(collider, Some(body));
        Some(BodyId { body, collider })
    }

    fn add_flat(
        &mut self,
        builder: RigidBodyBuilder,
        length_mm: f64,
        mu: f64,
        pose: Pose2,
    ) -> BodyId {
        let t = self.settings.palm_thickness_mm;
        let body = builder.pose(palm_box_pose(pose, t)).build();
        let collider = surface(
            ColliderBuilder::cuboid(length_mm * MM / 2.0, t * MM / 2.0),
            mu,
        );
        let body = self.world.insert_body(body);
        let collider = self.world.insert_collider(collider, Some(body));
        BodyId { body, collider }
    }

    /// Adds a palm: a kinematic, position-based flat of usable length `length_mm` and friction
    /// coefficient `mu`, at `pose` (the centre of its contact surface, and φ).
    pub fn add_palm(&mut self, length_mm: f64, mu: f64, pose: Pose2) -> BodyId {
        self.add_flat(
            RigidBodyBuilder::kinematic_position_based(),
            length_mm,
            mu,
            pose,
        )
    }

    /// Adds a compliant palm: its flat is a dynamic body (of `mass_kg`, unaffected by
    /// gravity) joined to a kinematic anchor at the commanded pose, rigidly along the palm and
    /// in angle, and by a critically damped spring of `stiffness_n_per_mm` along its normal,
    /// at rest with the flat on the anchor ([`Engine::set_preload`] moves that rest position).
    /// The handle drives the anchor and touches with the flat.
    pub fn add_compliant_palm(
        &mut self,
        length_mm: f64,
        mu: f64,
        pose: Pose2,
        mass_kg: f64,
        stiffness_n_per_mm: f64,
    ) -> BodyId {
        let t = self.settings.palm_thickness_mm;
        let at = palm_box_pose(pose, t);
        let anchor = self.world.insert_body(
            RigidBodyBuilder::kinematic_position_based()
                .pose(at)
                .build(),
        );
        let flat = RigidBodyBuilder::dynamic()
            .pose(at)
            .gravity_scale(0.0)
            .additional_mass_properties(MassProperties::new(
                Vector::ZERO,
                mass_kg,
                mass_kg * (length_mm * MM).powi(2) / 12.0,
            ))
            .can_sleep(false)
            .build();
        let flat = self.world.insert_body(flat);
        let collider = surface(
            ColliderBuilder::cuboid(length_mm * MM / 2.0, t * MM / 2.0).density(0.0),
            mu,
        );
        let collider = self.world.insert_collider(collider, Some(flat));
        let k = stiffness_n_per_mm / MM;
        let c = 2.0 * (k * mass_kg).sqrt();
        let joint = GenericJointBuilder::new(JointAxesMask::LIN_X | JointAxesMask::ANG_X)
            .motor_model(JointAxis::LinY, MotorModel::ForceBased)
            .motor_position(JointAxis::LinY, 0.0, k, c);
        let joint = self.world.insert_impulse_joint(anchor, flat, joint);
        self.springs.push((anchor, joint, k, c));
        BodyId {
            body: anchor,
            collider,
        }
    }

    /// Sets a compliant palm's preload: the spring's rest position beyond the anchor, along
    /// the palm's normal, mm. No effect on a rigid palm.
    pub fn set_preload(&mut self, palm: BodyId, preload_mm: f64) {
        for &(anchor, joint, k, c) in &self.springs {
            if anchor == palm.body {
                if let Some(j) = self.world.impulse_joints.get_mut(joint, true) {
                    j.data
                        .set_motor_position(JointAxis::LinY, preload_mm * MM, k, c);
                }
            }
        }
    }

    /// Adds a fixed flat (an incline or a table), posed like a palm.
    pub fn add_fixed(&mut self, length_mm: f64, mu: f64, pose: Pose2) -> BodyId {
        self.add_flat(RigidBodyBuilder::fixed(), length_mm, mu, pose)
    }

    /// Where a palm should be at the end of the next step.
    pub fn drive_palm(&mut self, palm: BodyId, pose: Pose2) {
        let t = self.settings.palm_thickness_mm;
        if let Some(b) = self.world.bodies.get_mut(palm.body) {
            b.set_next_kinematic_position(palm_box_pose(pose, t));
        }
    }

    /// Teleports a palm (no velocity): for placing it before it touches anything.
    pub fn place_palm(&mut self, palm: BodyId, pose: Pose2) {
        let t = self.settings.palm_thickness_mm;
        if let Some(b) = self.world.bodies.get_mut(palm.body) {
            b.set_position(palm_box_pose(pose, t), true);
        }
    }

    /// Takes a palm out of the world (it is away) or puts it back.
    pub fn set_present(&mut self, palm: BodyId, present: bool) {
        if let Some(c) = self.world.colliders.get_mut(palm.collider) {
            c.set_enabled(present);
        }
    }

    /// Advances one step.
    pub fn step(&mut self) {
        self.world.step();
    }

    /// A body's pose: for the part, its frame origin (the nominal centre of mass) and θ.
    pub fn pose(&self, id: BodyId) -> Pose2 {
        let p = self.world.bodies[id.body].position();
        Pose2::new(
            p.translation.x / MM,
            p.translation.y / MM,
            p.rotation.angle().to_degrees(),
        )
    }

    /// A body's velocity: mm/s of its frame origin, and °/s.
    pub fn velocity(&self, id: BodyId) -> Pose2 {
        let b = &self.world.bodies[id.body];
        let v = b.velocity_at_point(b.position().translation);
        Pose2::new(v.x / MM, v.y / MM, b.angvel().to_degrees())
    }

    /// Whether two bodies are touching (an active contact between their colliders).
    pub fn touching(&self, a: BodyId, b: BodyId) -> bool {
        self.world
            .contact_pair(a.collider, b.collider)
            .is_some_and(|p| p.has_any_active_contact())
    }
}

/// The executor's interface, each method the inherent one of the same name.
impl super::physics::PhysicsEngine for Engine {
    type Body = BodyId;

    fn dt_s(&self) -> f64 {
        self.settings.dt_s
    }

    fn gravity_m_s2(&self) -> f64 {
        self.settings.gravity_m_s2
    }

    fn add_part(&mut self, part: &PartShape, pose: Pose2) -> Option<BodyId> {
        Engine::add_part(self, part, pose)
    }

    fn add_palm(&mut self, length_mm: f64, mu: f64, pose: Pose2) -> BodyId {
        Engine::add_palm(self, length_mm, mu, pose)
    }

    fn add_compliant_palm(
        &mut self,
        length_mm: f64,
        mu: f64,
        pose: Pose2,
        mass_kg: f64,
        stiffness_n_per_mm: f64,
    ) -> BodyId {
        Engine::add_compliant_palm(self, length_mm, mu, pose, mass_kg, stiffness_n_per_mm)
    }

    fn set_preload(&mut self, palm: BodyId, preload_mm: f64) {
        Engine::set_preload(self, palm, preload_mm);
    }

    fn add_fixed(&mut self, length_mm: f64, mu: f64, pose: Pose2) -> BodyId {
        Engine::add_fixed(self, length_mm, mu, pose)
    }

    fn drive_palm(&mut self, palm: BodyId, pose: Pose2) {
        Engine::drive_palm(self, palm, pose);
    }

    fn place_palm(&mut self, palm: BodyId, pose: Pose2) {
        Engine::place_palm(self, palm, pose);
    }

    fn set_present(&mut self, palm: BodyId, present: bool) {
        Engine::set_present(self, palm, present);
    }

    fn step(&mut self) {
        Engine::step(self);
    }

    fn pose(&mut self, id: BodyId) -> Pose2 {
        Engine::pose(self, id)
    }

    fn velocity(&mut self, id: BodyId) -> Pose2 {
        Engine::velocity(self, id)
    }

    fn touching(&mut self, a: BodyId, b: BodyId) -> bool {
        Engine::touching(self, a, b)
    }
}
