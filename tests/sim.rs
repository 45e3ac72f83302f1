//! Engine sanity tests: they guard both engines' settings, rapier's and Box2D's
//! (docs/MECHANICS.md §7), against the analytic incline and tilting-palm results.
//!
//! Each bound is the figure docs/RESULTS.md §10 states, and the two must agree. Both engines are
//! deterministic on one machine, so what these tests measure does not change from run to run;
//! the headroom between the measurement (printed by each test, and noted beside its bound) and
//! the bound is only the rounding of the documented figure. A change that moves a measurement
//! past its documented figure fails here: then either the change is wrong or the figure in the
//! docs must be corrected to the new measurement.

use twopalm::sim::{
    Box2dEngine, Box2dSettings, Engine, EngineSettings, PartShape, PhysicsEngine, Pose2,
};

const G: f64 = 9.81;

/// What docs/RESULTS.md §10 states for one engine, and these tests assert.
struct Bounds {
    /// The engine, for messages.
    name: &'static str,
    /// The incline slide's relative error against the analytic value.
    slide: f64,
    /// How far the tilting palm's slip onset lies from the friction angle, degrees.
    onset_deg: f64,
    /// How far a block carried on a turning palm sinks into it, mm.
    sink_mm: f64,
    /// How far it lags behind the palm, degrees.
    lag_deg: f64,
}

/// rapier, as the executor sets it up. Measured: slides off by 0.070%, 0.108% and 0.133%;
/// slips 0.113°, 0.109° and 0.105° late; sinks 0.237 µm and lags 0.00068°.
const RAPIER: Bounds = Bounds {
    name: "rapier",
    slide: 0.002,
    onset_deg: 0.12,
    sink_mm: 0.25e-3,
    lag_deg: 0.001,
};

/// Box2D v3, as the executor sets it up (f32 inside). Measured: slides off by 0.159%, 0.152%
/// and 0.177%; slips 0.111°, 0.107° and 0.103° late; sinks 1.90 µm and lags 0.00059°.
const BOX2D: Bounds = Bounds {
    name: "box2d",
    slide: 0.002,
    onset_deg: 0.12,
    sink_mm: 2e-3,
    lag_deg: 0.001,
};

fn rapier() -> Engine {
    Engine::new(&EngineSettings::default())
}

fn box2d() -> Box2dEngine {
    Box2dEngine::new(&Box2dSettings::default()).unwrap()
}

/// A 40 × 10 mm block, centre of mass at its centre.
fn block() -> PartShape {
    PartShape {
        vertices_mm: vec![[-20.0, -5.0], [20.0, -5.0], [20.0, 5.0], [-20.0, 5.0]],
        center_of_mass_mm: [0.0, 0.0],
    }
}

/// The block resting on a flat through the origin whose surface is tilted clockwise by
/// `alpha_deg` (normal angle 90° − α): its centre, 5 mm along the normal.
fn block_on(alpha_deg: f64) -> Pose2 {
    let phi = (90.0 - alpha_deg).to_radians();
    Pose2::new(5.0 * phi.cos(), 5.0 * phi.sin(), -alpha_deg)
}

/// Distance the block travels down a fixed incline of `alpha_deg` in `t_s`, mm, measured along
/// the incline (the contact's settling into the surface is normal to it).
fn incline_slide_mm<E: PhysicsEngine>(mut e: E, mu: f64, alpha_deg: f64, t_s: f64) -> f64 {
    e.add_fixed(400.0, mu, Pose2::new(0.0, 0.0, 90.0 - alpha_deg));
    let start = block_on(alpha_deg);
    let part = e.add_part(&block(), start).unwrap();
    let steps = (t_s / e.dt_s()).round() as usize;
    for _ in 0..steps {
        e.step();
    }
    let end = e.pose(part);
    let a = alpha_deg.to_radians();
    (end.x_mm - start.x_mm) * a.cos() - (end.y_mm - start.y_mm) * a.sin()
}

fn incline<E: PhysicsEngine>(make: fn() -> E, b: &Bounds) {
    for mu in [0.287, 0.5, 0.81] {
        let friction_deg = f64::atan(mu).to_degrees();
        let stuck = incline_slide_mm(make(), mu, friction_deg - 0.5, 1.0);
        let alpha = (friction_deg + 0.5).to_radians();
        let t = 1.0;
        let analytic = 0.5 * G * (alpha.sin() - mu * alpha.cos()) * t * t * 1000.0;
        let slid = incline_slide_mm(make(), mu, friction_deg + 0.5, t);
        let error = (slid - analytic).abs() / analytic;
        eprintln!(
            "{}, μ = {mu}: stuck {stuck:.6} mm; slid {slid:.3} mm, analytic {analytic:.3} mm, off by {:.4}%",
            b.name,
            100.0 * error
        );
        assert!(
            stuck.abs() < 0.05,
            "{}, μ = {mu}: moved {stuck} mm 0.5° below the friction angle",
            b.name
        );
        assert!(
            error < b.slide,
            "{}, μ = {mu}: slid {slid} mm, analytic {analytic} mm: off by {}%, more than {}%",
            b.name,
            100.0 * error,
            100.0 * b.slide
        );
    }
}

#[test]
fn incline_sticks_below_and_slides_above_the_friction_angle() {
    incline(rapier, &RAPIER);
    incline(box2d, &BOX2D);
}

/// The palm angle (degrees of tilt) at which a block on a palm tilting from flat at 2°/s
/// starts slipping: the block's position along the palm has moved 0.01 mm.
fn slip_onset_deg<E: PhysicsEngine>(mut e: E, mu: f64) -> f64 {
    let palm = e.add_palm(200.0, mu, Pose2::new(0.0, 0.0, 90.0));
    let part = e.add_part(&block(), block_on(0.0)).unwrap();
    let rate = 2.0; // °/s
    let mut t = 0.0;
    loop {
        t += e.dt_s();
        let alpha = rate * t;
        e.drive_palm(palm, Pose2::new(0.0, 0.0, 90.0 - alpha));
        e.step();
        let p = e.pose(part);
        // Position along the palm's surface (the palm turns about the origin).
        let a = alpha.to_radians();
        let along = p.x_mm * a.cos() - p.y_mm * a.sin();
        if along.abs() > 0.01 {
            return alpha;
        }
        assert!(alpha < 60.0, "the block never slipped");
    }
}

fn slip_onset<E: PhysicsEngine>(make: fn() -> E, b: &Bounds) {
    for mu in [0.287, 0.5, 0.81] {
        let friction_deg = f64::atan(mu).to_degrees();
        let onset = slip_onset_deg(make(), mu);
        eprintln!(
            "{}, μ = {mu}: slips at {onset:.4}°, friction angle {friction_deg:.4}°, {:.4}° apart",
            b.name,
            onset - friction_deg
        );
        assert!(
            (onset - friction_deg).abs() < b.onset_deg,
            "{}, μ = {mu}: slipped at {onset}°, friction angle {friction_deg}°: more than {}° apart",
            b.name,
            b.onset_deg
        );
    }
}

#[test]
fn tilting_palm_starts_the_part_slipping_at_the_friction_angle() {
    slip_onset(rapier, &RAPIER);
    slip_onset(box2d, &BOX2D);
}

/// A block carried on a palm turning at the planner's 10°/s must stay flush on it: with
/// rapier's default soft contacts it sinks about 0.5 mm into the palm and lags 0.3° behind it,
/// more than the tracking tolerances allow.
fn carried<E: PhysicsEngine>(mut e: E, b: &Bounds) {
    let mu = 0.81; // far above the 10° reached, so the block sticks
    let palm = e.add_palm(200.0, mu, Pose2::new(0.0, 0.0, 90.0));
    let part = e.add_part(&block(), block_on(0.0)).unwrap();
    let (mut worst_sink, mut worst_lag) = (0.0f64, 0.0f64);
    for k in 1..=1000 {
        let alpha = 10.0 * k as f64 * e.dt_s();
        e.drive_palm(palm, Pose2::new(0.0, 0.0, 90.0 - alpha));
        e.step();
        let p = e.pose(part);
        let a = alpha.to_radians();
        // Height of the centre above the palm surface: 5 mm when flush and not sunk.
        let height = p.x_mm * a.sin() + p.y_mm * a.cos();
        worst_sink = worst_sink.max(5.0 - height);
        worst_lag = worst_lag.max((p.angle_deg + alpha).abs());
    }
    eprintln!(
        "{}: sank {:.4} µm, lagged {worst_lag:.6}°",
        b.name,
        1000.0 * worst_sink
    );
    assert!(
        worst_sink < b.sink_mm,
        "{}: the block sank {} µm into the palm, more than {} µm",
        b.name,
        1000.0 * worst_sink,
        1000.0 * b.sink_mm
    );
    assert!(
        worst_lag < b.lag_deg,
        "{}: the block lagged {worst_lag}° behind the palm, more than {}°",
        b.name,
        b.lag_deg
    );
}

#[test]
fn a_part_carried_on_a_turning_palm_stays_flush() {
    carried(rapier(), &RAPIER);
    carried(box2d(), &BOX2D);
}

/// What a compliant palm 2 does with the block resting on it 12 mm off its centre: how far
/// its give lies from the part's weight over its stiffness, relative, and how far the block
/// tilts. The controller it models holds palm 2's angle; only its normal gives.
struct Compliant {
    /// How far the give lies from the spring's, relative.
    give: f64,
    /// How far the block tilts, degrees.
    tilt_deg: f64,
}

/// rapier. Measured: the give is off by 0.060%, the block tilts 0.0010°.
const RAPIER_COMPLIANT: Compliant = Compliant {
    give: 0.001,
    tilt_deg: 0.002,
};

/// Box2D. Measured: the give is off by 0.249%, the block tilts 0.0051°, with the flat's
/// joint at 1000 Hz (`Box2dSettings::palm_joint_hertz`). At Box2D's default 60 Hz the give
/// is off by 2.6% and the block tilts 0.29°, which the test below checks too: the setting is
/// what holds the angle.
const BOX2D_COMPLIANT: Compliant = Compliant {
    give: 0.003,
    tilt_deg: 0.006,
};

/// The give's relative error and the block's tilt, degrees, after 2 s on a compliant palm.
fn compliant<E: PhysicsEngine>(mut e: E, name: &str) -> (f64, f64) {
    let part = block();
    let mass = part.mass_kg();
    // The executor's palm 2: a flat of a fifth of the part's mass, giving 2.5 mm under the
    // part's weight.
    let give_mm = 2.5;
    let stiffness = mass * G / give_mm;
    let pose = Pose2::new(0.0, 0.0, 90.0);
    let palm = e.add_compliant_palm(100.0, 0.81, pose, mass / 5.0, stiffness);
    let start = Pose2::new(12.0, 5.0, 0.0);
    let block = e.add_part(&part, start).unwrap();
    for _ in 0..(2.0 / e.dt_s()).round() as usize {
        e.drive_palm(palm, pose);
        e.step();
    }
    let p = e.pose(block);
    let sank = start.y_mm - p.y_mm;
    let error = (sank - give_mm).abs() / give_mm;
    eprintln!(
        "{name}: gave {sank:.4} mm against {give_mm} mm (off by {:.3}%), tilted {:.4}°",
        100.0 * error,
        p.angle_deg
    );
    (error, p.angle_deg.abs())
}

fn holds(measured: (f64, f64), b: &Compliant, name: &str) {
    let (error, tilt) = measured;
    assert!(
        error < b.give,
        "{name}: the compliant palm's give is off by {:.3}%",
        100.0 * error
    );
    assert!(
        tilt < b.tilt_deg,
        "{name}: the compliant palm let the block tilt {tilt}°"
    );
}

#[test]
fn a_compliant_palm_gives_along_its_normal_and_holds_its_angle() {
    holds(compliant(rapier(), "rapier"), &RAPIER_COMPLIANT, "rapier");
    holds(compliant(box2d(), "box2d"), &BOX2D_COMPLIANT, "box2d");
    let soft = Box2dSettings {
        palm_joint_hertz: 60.0,
        ..Box2dSettings::default()
    };
    let (error, tilt) = compliant(Box2dEngine::new(&soft).unwrap(), "box2d at 60 Hz");
    assert!(
        error > 0.02 && tilt > 0.25,
        "Box2D's default joint stiffness no longer lets the block tilt ({tilt}°): \
         is palm_joint_hertz still needed?"
    );
}
