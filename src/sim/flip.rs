//! The paper's Figure 6 (section 4.6): one palm, accelerating hard, flips a block upright.
//!
//! The paper planned this example by hand with its configuration-space simulator: the palm
//! tilts slightly downward, accelerates sharply to the right so that inertia tips the block
//! up about its trailing corner, then accelerates upward, with a short leftward push, to
//! stop the block standing. Its data: a palm 20 mm long, μ = 10, g = 10 m/s², accelerations
//! peaking at 10 G. It observes that significantly smaller accelerations do not turn the
//! block, and significantly larger ones slip the palm out from under it.
//!
//! Here the same kind of trajectory is hand-parameterised ([`FlipTrajectory::figure6`]) as
//! phases of constant palm acceleration, run in the engine, and judged ([`FlipOutcome`]).
//! [`FlipTrajectory::scaled`] multiplies every acceleration, which is how the tests and
//! `examples/figure6.rs` probe the paper's three observations. This is dynamics, outside
//! the planner's quasi-static world: nothing here is certified, the engine's outcome is a
//! measurement.

use super::engine::{BodyId, Engine, EngineSettings};
use super::physics::{PartShape, Pose2};

/// One phase of the palm's motion: constant acceleration of its contact-surface centre and
/// a constant turning rate.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Phase {
    /// How long the phase lasts, s.
    pub duration_s: f64,
    /// The palm's acceleration, m/s², world frame (x right, y up).
    pub accel_m_s2: [f64; 2],
    /// How far the palm turns during the phase, degrees (counter-clockwise positive), at a
    /// constant rate.
    pub turn_deg: f64,
}

/// A palm trajectory made of [`Phase`]s, from rest at a horizontal pose. After the last
/// phase the palm keeps its velocity (an inertial frame, so the block can settle).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct FlipTrajectory {
    /// The phases, in order.
    pub phases: Vec<Phase>,
}

/// The palm's state along a trajectory: position mm, velocity mm/s, and its tilt, degrees.
#[derive(Clone, Copy, Debug, PartialEq)]
struct PalmState {
    position_mm: [f64; 2],
    velocity_mm_s: [f64; 2],
    tilt_deg: f64,
}

impl FlipTrajectory {
    /// The hand-parameterised Figure 6 trajectory, in the paper's order: a slight downward
    /// tilt of the palm's trailing (left) side, a sharp push to the right that tips the block
    /// up about its trailing corner, a coast, then a short leftward and upward push that
    /// brakes its turn so it comes to rest standing. Tuned in the engine, by a grid search
    /// over the phases' accelerations and durations, for the 8 × 4 mm block of
    /// [`FlipOptions::default`]; its peak is 10 G.
    pub fn figure6() -> FlipTrajectory {
        let g = 10.0;
        FlipTrajectory {
            phases: vec![
                // Tilt the trailing side down, slowly: the block stays put (μ = 10).
                Phase {
                    duration_s: 0.02,
                    accel_m_s2: [0.0, 0.0],
                    turn_deg: 5.0,
                },
                // The sharp push: inertia tips the block up about its trailing corner.
                Phase {
                    duration_s: 0.008,
                    accel_m_s2: [10.0 * g, 0.0],
                    turn_deg: 0.0,
                },
                // Coast while it turns.
                Phase {
                    duration_s: 0.025,
                    accel_m_s2: [0.0, 0.0],
                    turn_deg: 0.0,
                },
                // A short leftward and upward push brakes the turn as the block comes
                // upright, and the palm levels again.
                Phase {
                    duration_s: 0.005,
                    accel_m_s2: [-3.0 * g, 5.0 * g],
                    turn_deg: -5.0,
                },
            ],
        }
    }

    /// The same trajectory with every acceleration multiplied by `k` (the tilts and the
    /// timing unchanged).
    pub fn scaled(&self, k: f64) -> FlipTrajectory {
        FlipTrajectory {
            phases: self
                .phases
                .iter()
                .map(|p| Phase {
                    accel_m_s2: [k * p.accel_m_s2[0], k * p.accel_m_s2[1]],
                    ..*p
                })
                .collect(),
        }
    }

    /// The largest acceleration magnitude of any phase, in units of `g_m_s2`.
    pub fn peak_accel_g(&self, g_m_s2: f64) -> f64 {
        self.phases
            .iter()
            .map(|p| p.accel_m_s2[0].hypot(p.accel_m_s2[1]) / g_m_s2)
            .fold(0.0, f64::max)
    }

    /// The total duration of the phases, s.
    pub fn duration_s(&self) -> f64 {
        self.phases.iter().map(|p| p.duration_s).sum()
    }

    /// The palm's state at time `t_s`, relative to its start (at rest, horizontal).
    fn state(&self, t_s: f64) -> PalmState {
        let mut s = PalmState {
            position_mm: [0.0; 2],
            velocity_mm_s: [0.0; 2],
            tilt_deg: 0.0,
        };
        let mut left = t_s;
        for p in &self.phases {
            let dt = left.min(p.duration_s);
            if dt <= 0.0 {
                break;
            }
            for i in 0..2 {
                let a = p.accel_m_s2[i] * 1e3;
                s.position_mm[i] += s.velocity_mm_s[i] * dt + 0.5 * a * dt * dt;
                s.velocity_mm_s[i] += a * dt;
            }
            s.tilt_deg += p.turn_deg * dt / p.duration_s;
            left -= dt;
        }
        for i in 0..2 {
            s.position_mm[i] += s.velocity_mm_s[i] * left.max(0.0);
        }
        s
    }
}

/// The Figure 6 world: the block, the palm, and how long to watch.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct FlipOptions {
    /// The engine. The default has g = 10 m/s² (the paper's) and 0.1 ms steps, since the
    /// block turns at up to about 100 rad/s.
    pub engine: EngineSettings,
    /// The block's width (the edge it lies on) and height, mm.
    pub block_mm: [f64; 2],
    /// The palm's length, mm (the paper's 20).
    pub palm_length_mm: f64,
    /// The palm's friction coefficient (the paper's 10).
    pub mu: f64,
    /// Where the block's trailing (left) bottom corner starts, mm along the palm from its
    /// centre.
    pub corner_mm: f64,
    /// How long to let the block settle after the last phase, s.
    pub settle_s: f64,
}

impl Default for FlipOptions {
    fn default() -> Self {
        FlipOptions {
            engine: EngineSettings {
                dt_s: 1e-4,
                gravity_m_s2: 10.0,
                ..EngineSettings::default()
            },
            block_mm: [8.0, 4.0],
            palm_length_mm: 20.0,
            mu: 10.0,
            corner_mm: 2.0,
            settle_s: 0.3,
        }
    }
}

/// How a flip ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum FlipOutcome {
    /// The block rests standing on its trailing short edge, on the palm: turned upright.
    Upright,
    /// The block rests lying on the edge it started on: not turned.
    NotTurned,
    /// The palm slipped out from under the block: at the end the block no longer touches
    /// the palm (it slid off the palm's trailing end, or was thrown off).
    PalmSlipped,
    /// Anything else, for example turned past upright onto its far side.
    Other,
}

/// One sample of a flip: time, the palm's pose and the block's.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct FlipSample {
    /// s.
    pub t_s: f64,
    /// The palm: the centre of its contact surface, and φ.
    pub palm: Pose2,
    /// The block: its centre of mass, and θ.
    pub part: Pose2,
}

/// A flip run and its judgement.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct FlipRun {
    /// How it ended.
    pub outcome: FlipOutcome,
    /// The block's final θ, degrees (0 lying as it started, 90 standing upright).
    pub final_theta_deg: f64,
    /// The largest θ reached, degrees.
    pub peak_theta_deg: f64,
    /// How far the trailing corner moved along the palm at most, mm: the palm slipping under
    /// it. Even a successful flip slips some millimetres in the engine.
    pub slip_mm: f64,
    /// Whether the block still touches the palm at the end.
    pub on_palm: bool,
    /// The peak palm acceleration, in g.
    pub peak_accel_g: f64,
    /// Samples every millisecond.
    pub samples: Vec<FlipSample>,
}

/// How close to 90° (or 0°) the block must end to count as upright (or not turned).
const REST_DEG: f64 = 3.0;

fn palm_pose(s: &PalmState) -> Pose2 {
    Pose2::new(s.position_mm[0], s.position_mm[1], 90.0 + s.tilt_deg)
}

/// The block's trailing bottom corner in palm coordinates (along the palm from its centre,
/// and above its surface), mm.
fn corner_on_palm(part: Pose2, palm: Pose2, block_mm: [f64; 2]) -> [f64; 2] {
    let (s, c) = part.angle_deg.to_radians().sin_cos();
    let local = [-block_mm[0] / 2.0, -block_mm[1] / 2.0];
    let world = [
        part.x_mm + c * local[0] - s * local[1],
        part.y_mm + s * local[0] + c * local[1],
    ];
    let tilt = (palm.angle_deg - 90.0).to_radians();
    let (ts, tc) = tilt.sin_cos();
    let d = [world[0] - palm.x_mm, world[1] - palm.y_mm];
    [tc * d[0] + ts * d[1], -ts * d[0] + tc * d[1]]
}

/// Why a Figure 6 world cannot be built.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum FlipError {
    /// A size, time or coefficient that must be a positive finite number is not.
    #[error("{field} must be a positive finite number, got {value}")]
    NotPositive {
        /// Which option.
        field: &'static str,
        /// Its value.
        value: f64,
    },
}

fn positive(field: &'static str, value: f64) -> Result<f64, FlipError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(FlipError::NotPositive { field, value })
    }
}

/// Runs `trajectory` on the Figure 6 world and judges it.
///
/// ```
/// use twopalm::sim::{run_flip, FlipOptions, FlipOutcome, FlipTrajectory};
/// let run = run_flip(&FlipTrajectory::figure6(), &FlipOptions::default()).unwrap();
/// assert_eq!(run.outcome, FlipOutcome::Upright);
/// ```
pub fn run_flip(trajectory: &FlipTrajectory, options: &FlipOptions) -> Result<FlipRun, FlipError> {
    let w = positive("block width", options.block_mm[0])?;
    let h = positive("block height", options.block_mm[1])?;
    positive("palm length", options.palm_length_mm)?;
    positive("mu", options.mu)?;
    let dt = positive("engine time step", options.engine.dt_s)?;
    for p in &trajectory.phases {
        positive("phase duration", p.duration_s)?;
    }
    let mut engine = Engine::new(&options.engine);
    let block = PartShape {
        vertices_mm: vec![
            [-w / 2.0, -h / 2.0],
            [w / 2.0, -h / 2.0],
            [w / 2.0, h / 2.0],
            [-w / 2.0, h / 2.0],
        ],
        center_of_mass_mm: [0.0, 0.0],
    };
    let start = trajectory.state(0.0);
    let palm: BodyId = engine.add_palm(options.palm_length_mm, options.mu, palm_pose(&start));
    let part = engine
        .add_part(
            &block,
            Pose2::new(options.corner_mm + w / 2.0, h / 2.0, 0.0),
        )
        .expect("a rectangle of positive sides is a convex polygon");
    let corner0 = corner_on_palm(engine.pose(part), palm_pose(&start), options.block_mm);

    let total = trajectory.duration_s() + options.settle_s;
    let steps = (total / dt).ceil() as usize;
    let every = ((1e-3 / dt).round() as usize).max(1);
    let mut samples = Vec::with_capacity(steps / every + 1);
    let mut peak_theta: f64 = 0.0;
    let mut slip: f64 = 0.0;
    for i in 1..=steps {
        let t = i as f64 * dt;
        let q = palm_pose(&trajectory.state(t));
        engine.drive_palm(palm, q);
        engine.step();
        let p = engine.pose(part);
        peak_theta = peak_theta.max(p.angle_deg);
        slip = slip.max((corner_on_palm(p, q, options.block_mm)[0] - corner0[0]).abs());
        if i % every == 0 {
            samples.push(FlipSample {
                t_s: t,
                palm: q,
                part: p,
            });
        }
    }
    let final_theta = engine.pose(part).angle_deg;
    let on_palm = engine.touching(part, palm);
    let outcome = if !on_palm {
        FlipOutcome::PalmSlipped
    } else if (final_theta - 90.0).abs() < REST_DEG {
        FlipOutcome::Upright
    } else if final_theta.abs() < REST_DEG {
        FlipOutcome::NotTurned
    } else {
        FlipOutcome::Other
    };
    Ok(FlipRun {
        outcome,
        final_theta_deg: final_theta,
        peak_theta_deg: peak_theta,
        slip_mm: slip,
        on_palm,
        peak_accel_g: trajectory.peak_accel_g(options.engine.gravity_m_s2),
        samples,
    })
}
