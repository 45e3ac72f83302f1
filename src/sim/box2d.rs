//! The second physics engine: Box2D v3 through `boxdd`, set up for a part between palms.
//!
//! Box2D works in f32 and in its own length unit. Here one unit is a centimetre, so a part of
//! a few centimetres is a few units (Box2D likes moving objects of 0.1 to 10 units) and f32
//! resolves 2·10⁻⁵ mm at the 20 units of our largest coordinates. Box2D's tolerances are
//! fixed multiples of its "length units per metre", left at 1: its linear slop is 0.005 units
//! (0.05 mm) and its speculative distance 0.2 mm. Scaling the units per metre to 100, as a
//! centimetre world would, would make the slop 5 mm, five times the tracking tolerance, and
//! let a part sink that far into its palms. Gravity is 981 units/s², so the mechanics are
//! those of the real part; only Box2D's tolerances are finer than a game would set them. The
//! settings that matter are guarded by `tests/sim.rs` against the analytic incline and
//! tilting-palm results (docs/MECHANICS.md §7).

use boxdd::prelude::*;

use super::physics::{PartShape, PhysicsEngine, Pose2};

/// Box2D settings: fixed for every plan, and reported with every result.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Box2dSettings {
    /// The time step, s: 1 ms, as rapier's, so that both engines sample the plan alike.
    pub dt_s: f64,
    /// Box2D's substeps per step. Its soft contacts are at most an eighth of the substep
    /// rate (twice that against kinematic and fixed bodies), so 4 substeps of 0.25 ms allow
    /// the 500 Hz below.
    pub substeps: i32,
    /// How many millimetres one Box2D length unit is (see the module's documentation).
    pub mm_per_unit: f64,
    /// Gravity, m/s².
    pub gravity_m_s2: f64,
    /// The natural frequency of Box2D's soft contacts between dynamic bodies, Hz; against a
    /// kinematic palm or a fixed flat Box2D doubles it. Box2D's default (30 Hz, damping ratio
    /// 10) is as soft as rapier's default, which lets a carried part sink and lag (tests/sim.rs).
    pub contact_hertz: f64,
    /// The damping ratio of the soft contacts (1: critically damped).
    pub contact_damping_ratio: f64,
    /// The fastest a contact pushes overlapping bodies apart, mm/s (Box2D's
    /// `contactPushMaxVelocity`, its default of 3 units/s).
    pub contact_push_mm_s: f64,
    /// How thick a palm is, mm, as in rapier.
    pub palm_thickness_mm: f64,
    /// The natural frequency of the joint that holds a compliant palm's flat along its
    /// surface and in angle, Hz. Box2D's joints are soft, 60 Hz by default, and at that a
    /// flat of a fifth of the part's mass tilts 0.29° under a part resting 12 mm off its
    /// centre (`tests/sim.rs`), where the controller it models holds its angle; Box2D caps a
    /// joint at a quarter of the substep rate, 1000 Hz here, and this is that cap.
    pub palm_joint_hertz: f64,
}

impl Default for Box2dSettings {
    fn default() -> Self {
        Box2dSettings {
            dt_s: 1e-3,
            substeps: 4,
            mm_per_unit: 10.0,
            gravity_m_s2: 9.81,
            contact_hertz: 500.0,
            contact_damping_ratio: 1.0,
            contact_push_mm_s: 30.0,
            palm_thickness_mm: 4.0,
            palm_joint_hertz: 1000.0,
        }
    }
}

/// The part's areal density, kg per square unit: rapier's 1000 kg/m² (only ratios matter).
fn areal_density(mm_per_unit: f64) -> f64 {
    1000.0 * (mm_per_unit * 1e-3).powi(2)
}

/// A handle to a body in a [`Box2dEngine`]: the body that is driven and posed, and the shape
/// that touches (for a compliant palm, the flat's; its body is `flat`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Box2dBody {
    body: BodyId,
    shape: ShapeId,
    flat: Option<(BodyId, JointId)>,
}

/// A Box2D world for one part and its palms.
pub struct Box2dEngine {
    world: World,
    settings: Box2dSettings,
    /// The kinematic bodies driven for the coming step. Box2D moves a kinematic body at its
    /// velocity until told otherwise; rapier's palms stop where their last target was, and
    /// so do these: each step ends with their velocities zeroed.
    driven: Vec<BodyId>,
}

impl std::fmt::Debug for Box2dEngine {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Box2dEngine")
            .field("settings", &self.settings)
            .finish_non_exhaustive()
    }
}

/// Box2D refuses only non-finite values and dead handles, and every value and handle here is
/// finite and alive: a failure is a bug in this file.
const LIVE: &str = "Box2D accepts finite values for bodies this engine created";

impl Box2dEngine {
    /// An empty world with the given settings, or Box2D's reason why not.
    pub fn new(settings: &Box2dSettings) -> std::result::Result<Box2dEngine, String> {
        let foundation = Foundation::initialize_default().map_err(|e| e.to_string())?;
        let units_per_m = 1e3 / settings.mm_per_unit;
        let def = foundation
            .world_builder()
            .gravity(Vec2::new(
                0.0,
                -(settings.gravity_m_s2 * units_per_m) as f32,
            ))
            .contact_hertz(settings.contact_hertz as f32)
            .contact_damping_ratio(settings.contact_damping_ratio as f32)
            .contact_speed((settings.contact_push_mm_s / settings.mm_per_unit) as f32)
            .enable_sleep(false)
            .enable_continuous(true)
            .build()
            .map_err(|e| e.to_string())?;
        let world = foundation.create_world(def).map_err(|e| e.to_string())?;
        Ok(Box2dEngine {
            world,
            settings: settings.clone(),
            driven: Vec::new(),
        })
    }

    /// The settings.
    pub fn settings(&self) -> &Box2dSettings {
        &self.settings
    }

    fn units(&self, mm: f64) -> f32 {
        (mm / self.settings.mm_per_unit) as f32
    }

    fn position(&self, x_mm: f64, y_mm: f64) -> Position {
        Position::new(self.units(x_mm), self.units(y_mm))
    }

    /// A flat's body pose: the centre of the box whose top face is the contact surface, and
    /// the box's angle (its local +y is the contact normal).
    fn flat_pose(&self, pose: Pose2) -> (Position, f32) {
        let phi = pose.angle_deg.to_radians();
        let (s, c) = phi.sin_cos();
        let t = self.settings.palm_thickness_mm;
        (
            self.position(pose.x_mm - c * t / 2.0, pose.y_mm - s * t / 2.0),
            (phi - std::f64::consts::FRAC_PI_2) as f32,
        )
    }

    /// A surface of friction coefficient `friction` and no restitution. Box2D mixes two
    /// coefficients by the square root of their product, so a part of coefficient 1 on a
    /// flat of μ² gets exactly μ.
    fn surface(friction: f64, density: f64) -> ShapeDef {
        let material = SurfaceMaterial::new()
            .with_friction(friction as f32)
            .and_then(|m| m.with_restitution(0.0))
            .expect(LIVE);
        ShapeDef::builder()
            .material(material)
            .density(density as f32)
            .build()
            .expect(LIVE)
    }

    fn body_def(&self, kind: BodyType, at: (Position, f32)) -> BodyDef {
        BodyBuilder::from(self.world.body_def())
            .body_type(kind)
            .position(at.0)
            .angle(at.1)
            .enable_sleep(false)
            // As in rapier: a contact that barely moves keeps its old points otherwise.
            .enable_contact_recycling(false)
            .build()
            .expect(LIVE)
    }

    /// A flat body of `kind` at `pose` with its box of usable length `length_mm`.
    fn add_flat(&mut self, kind: BodyType, length_mm: f64, mu: f64, pose: Pose2) -> Box2dBody {
        let def = self.body_def(kind, self.flat_pose(pose));
        let body = self.world.create_body(def).expect(LIVE);
        let shape = self.flat_shape(body, length_mm, mu, 0.0);
        Box2dBody {
            body,
            shape,
            flat: None,
        }
    }

    fn flat_shape(&mut self, body: BodyId, length_mm: f64, mu: f64, density: f64) -> ShapeId {
        let polygon = shapes::box_polygon(
            self.units(length_mm / 2.0),
            self.units(self.settings.palm_thickness_mm / 2.0),
        )
        .expect(LIVE);
        self.world
            .body(body)
            .and_then(|mut b| b.create_polygon(&Self::surface(mu * mu, density), &polygon))
            .expect(LIVE)
    }
}

impl PhysicsEngine for Box2dEngine {
    type Body = Box2dBody;

    fn dt_s(&self) -> f64 {
        self.settings.dt_s
    }

    fn gravity_m_s2(&self) -> f64 {
        self.settings.gravity_m_s2
    }

    fn add_part(&mut self, part: &PartShape, pose: Pose2) -> Option<Box2dBody> {
        let points: Vec<Vec2> = part
            .vertices_mm
            .iter()
            .map(|v| Vec2::new(self.units(v[0]), self.units(v[1])))
            .collect();
        let polygon = shapes::polygon_from_points(points, 0.0).ok()?;
        let density = areal_density(self.settings.mm_per_unit);
        let def = self.body_def(
            BodyType::Dynamic,
            (
                self.position(pose.x_mm, pose.y_mm),
                pose.angle_deg.to_radians() as f32,
            ),
        );
        let body = self.world.create_body(def).ok()?;
        let com = Vec2::new(
            self.units(part.center_of_mass_mm[0]),
            self.units(part.center_of_mass_mm[1]),
        );
        let mut b = self.world.body(body).ok()?;
        let shape = b
            .create_polygon(&Self::surface(1.0, density), &polygon)
            .ok()?;
        // The true centre of mass, with the inertia about the polygon's centroid moved there
        // unchanged, as rapier's part has it.
        let props = polygon.mass_data(density as f32).ok()?;
        let shifted = MassData::new(props.mass(), com, props.rotational_inertia()).ok()?;
        b.set_mass_data(shifted).ok()?;
        Some(Box2dBody {
            body,
            shape,
            flat: None,
        })
    }

    fn add_palm(&mut self, length_mm: f64, mu: f64, pose: Pose2) -> Box2dBody {
        self.add_flat(BodyType::Kinematic, length_mm, mu, pose)
    }

    fn add_compliant_palm(
        &mut self,
        length_mm: f64,
        mu: f64,
        pose: Pose2,
        mass_kg: f64,
        stiffness_n_per_mm: f64,
    ) -> Box2dBody {
        let at = self.flat_pose(pose);
        let anchor = self
            .world
            .create_body(self.body_def(BodyType::Kinematic, at))
            .expect(LIVE);
        let mut def = self.body_def(BodyType::Dynamic, at);
        def = BodyBuilder::from(def)
            .gravity_scale(0.0)
            .build()
            .expect(LIVE);
        let flat = self.world.create_body(def).expect(LIVE);
        let shape = self.flat_shape(flat, length_mm, mu, 0.0);
        let length = f64::from(self.units(length_mm));
        let inertia = mass_kg * length * length / 12.0;
        self.world
            .body(flat)
            .and_then(|mut b| {
                b.set_mass_data(MassData::new(
                    mass_kg as f32,
                    Vec2::new(0.0, 0.0),
                    inertia as f32,
                )?)
            })
            .expect(LIVE);
        // A spring's frequency is unit-free: N/m and kg give rad/s in any length unit.
        let k = stiffness_n_per_mm * 1e3;
        let hertz = (k / mass_kg).sqrt() / std::f64::consts::TAU;
        let phi = pose.angle_deg.to_radians();
        let normal = Vec2::new(phi.cos() as f32, phi.sin() as f32);
        let joint = self
            .world
            .prismatic(anchor, flat)
            .anchors_world(at.0, at.0)
            .axis_world(normal)
            .spring(hertz as f32, 1.0)
            .build()
            .expect(LIVE);
        self.world
            .joint(joint)
            .and_then(|mut j| {
                let damping = j.constraint_tuning()?.damping_ratio();
                j.set_constraint_tuning(ConstraintTuning::new(
                    self.settings.palm_joint_hertz as f32,
                    damping,
                )?)
            })
            .expect(LIVE);
        Box2dBody {
            body: anchor,
            shape,
            flat: Some((flat, joint)),
        }
    }

    fn set_preload(&mut self, palm: Box2dBody, preload_mm: f64) {
        if let Some((_, joint)) = palm.flat {
            let target = self.units(preload_mm);
            self.world
                .joint(joint)
                .and_then(|j| j.into_prismatic())
                .and_then(|mut j| j.set_target_translation(target))
                .expect(LIVE);
        }
    }

    fn add_fixed(&mut self, length_mm: f64, mu: f64, pose: Pose2) -> Box2dBody {
        self.add_flat(BodyType::Static, length_mm, mu, pose)
    }

    fn drive_palm(&mut self, palm: Box2dBody, pose: Pose2) {
        let (p, angle) = self.flat_pose(pose);
        let dt = self.settings.dt_s as f32;
        let target = Rot::from_radians(angle).and_then(|q| WorldTransform::new(p, q));
        self.world
            .body(palm.body)
            .and_then(|mut b| b.set_target_transform(target?, dt, true))
            .expect(LIVE);
        self.driven.push(palm.body);
    }

    fn place_palm(&mut self, palm: Box2dBody, pose: Pose2) {
        let (p, angle) = self.flat_pose(pose);
        let mut bodies = vec![palm.body];
        bodies.extend(palm.flat.map(|(flat, _)| flat));
        for body in bodies {
            self.world
                .body(body)
                .and_then(|mut b| {
                    b.set_position_and_rotation(p, angle)?;
                    b.set_linear_velocity(Vec2::new(0.0, 0.0))?;
                    b.set_angular_velocity(0.0)
                })
                .expect(LIVE);
        }
    }

    fn set_present(&mut self, palm: Box2dBody, present: bool) {
        let mut bodies = vec![palm.body];
        bodies.extend(palm.flat.map(|(flat, _)| flat));
        for body in bodies {
            self.world
                .body(body)
                .and_then(|mut b| {
                    if b.is_enabled()? == present {
                        Ok(())
                    } else if present {
                        b.enable()
                    } else {
                        b.disable()
                    }
                })
                .expect(LIVE);
        }
    }

    fn step(&mut self) {
        // The step's events are not needed: contacts are read from the bodies.
        drop(
            self.world
                .step(self.settings.dt_s as f32, self.settings.substeps)
                .expect(LIVE),
        );
        for body in std::mem::take(&mut self.driven) {
            self.world
                .body(body)
                .and_then(|mut b| {
                    b.set_linear_velocity(Vec2::new(0.0, 0.0))?;
                    b.set_angular_velocity(0.0)
                })
                .expect(LIVE);
        }
    }

    fn pose(&mut self, id: Box2dBody) -> Pose2 {
        let u = self.settings.mm_per_unit;
        let (p, angle) = self
            .world
            .body(id.body)
            .and_then(|b| Ok((b.position()?, b.rotation()?.angle())))
            .expect(LIVE);
        Pose2::new(
            f64::from(p.x) * u,
            f64::from(p.y) * u,
            f64::from(angle).to_degrees(),
        )
    }

    fn velocity(&mut self, id: Box2dBody) -> Pose2 {
        let u = self.settings.mm_per_unit;
        let (v, w) = self
            .world
            .body(id.body)
            .and_then(|b| {
                let origin = b.position()?;
                Ok((b.world_point_velocity(origin)?, b.angular_velocity()?))
            })
            .expect(LIVE);
        Pose2::new(
            f64::from(v.x) * u,
            f64::from(v.y) * u,
            f64::from(w).to_degrees(),
        )
    }

    fn touching(&mut self, a: Box2dBody, b: Box2dBody) -> bool {
        let body = a.flat.map_or(a.body, |(flat, _)| flat);
        let enabled = self
            .world
            .body(body)
            .and_then(|x| x.is_enabled())
            .expect(LIVE);
        if !enabled {
            return false;
        }
        let contacts = self
            .world
            .body(body)
            .and_then(|x| x.contact_data())
            .expect(LIVE);
        contacts.iter().any(|c| {
            let pair = (c.shape_id_a, c.shape_id_b);
            (pair == (a.shape, b.shape) || pair == (b.shape, a.shape))
                && c.manifold.point_count() > 0
        })
    }
}
