//! Engine sanity tests: they guard the rapier engine settings (docs/MECHANICS.md §7) against the
//! analytic incline and tilting-palm results.
//!
//! Each bound is the figure docs/RESULTS.md §10 states, and the two must agree. rapier is
//! deterministic on one machine, so what these tests measure does not change from run to run;
//! the headroom between the measurement (printed by each test, and noted beside its bound) and
//! the bound is only the rounding of the documented figure. A change that moves a measurement
//! past its documented figure fails here: then either the change is wrong or the figure in the
//! docs must be corrected to the new measurement.

use twopalm::sim::{Engine, EngineSettings, PartShape, Pose2};

const G: f64 = 9.81;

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
fn incline_slide_mm(mu: f64, alpha_deg: f64, t_s: f64) -> f64 {
    let settings = EngineSettings::default();
    let mut e = Engine::new(&settings);
    e.add_fixed(400.0, mu, Pose2::new(0.0, 0.0, 90.0 - alpha_deg));
    let start = block_on(alpha_deg);
    let part = e.add_part(&block(), start).unwrap();
    let steps = (t_s / settings.dt_s).round() as usize;
    for _ in 0..steps {
        e.step();
    }
    let end = e.pose(part);
    let a = alpha_deg.to_radians();
    (end.x_mm - start.x_mm) * a.cos() - (end.y_mm - start.y_mm) * a.sin()
}

#[test]
fn incline_sticks_below_and_slides_above_the_friction_angle() {
    for mu in [0.287, 0.5, 0.81] {
        let friction_deg = f64::atan(mu).to_degrees();
        let stuck = incline_slide_mm(mu, friction_deg - 0.5, 1.0);
        let alpha = (friction_deg + 0.5).to_radians();
        let t = 1.0;
        let analytic = 0.5 * G * (alpha.sin() - mu * alpha.cos()) * t * t * 1000.0;
        let slid = incline_slide_mm(mu, friction_deg + 0.5, t);
        let error = (slid - analytic).abs() / analytic;
        eprintln!(
            "μ = {mu}: stuck {stuck:.6} mm; slid {slid:.3} mm, analytic {analytic:.3} mm, off by {:.4}%",
            100.0 * error
        );
        assert!(
            stuck.abs() < 0.05,
            "μ = {mu}: moved {stuck} mm 0.5° below the friction angle"
        );
        // docs/RESULTS.md §10: within 0.2% (measured: 0.070%, 0.108% and 0.133%).
        assert!(
            error < 0.002,
            "μ = {mu}: slid {slid} mm, analytic {analytic} mm: off by {}%, more than 0.2%",
            100.0 * error
        );
    }
}

/// The palm angle (degrees of tilt) at which a block on a palm tilting from flat at 2°/s
/// starts slipping: the block's position along the palm has moved 0.01 mm.
fn slip_onset_deg(mu: f64) -> f64 {
    let settings = EngineSettings::default();
    let mut e = Engine::new(&settings);
    let palm = e.add_palm(200.0, mu, Pose2::new(0.0, 0.0, 90.0));
    let part = e.add_part(&block(), block_on(0.0)).unwrap();
    let rate = 2.0; // °/s
    let mut t = 0.0;
    loop {
        t += settings.dt_s;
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

#[test]
fn tilting_palm_starts_the_part_slipping_at_the_friction_angle() {
    for mu in [0.287, 0.5, 0.81] {
        let friction_deg = f64::atan(mu).to_degrees();
        let onset = slip_onset_deg(mu);
        eprintln!(
            "μ = {mu}: slips at {onset:.4}°, friction angle {friction_deg:.4}°, {:.4}° apart",
            onset - friction_deg
        );
        // docs/RESULTS.md §10: within 0.12° (measured: 0.113°, 0.109° and 0.105° late).
        assert!(
            (onset - friction_deg).abs() < 0.12,
            "μ = {mu}: slipped at {onset}°, friction angle {friction_deg}°: more than 0.12° apart"
        );
    }
}

/// A block carried on a palm turning at the planner's 10°/s must stay flush on it: with
/// rapier's default soft contacts it sinks about 0.5 mm into the palm and lags 0.3° behind it,
/// more than the tracking tolerances allow.
#[test]
fn a_part_carried_on_a_turning_palm_stays_flush() {
    let settings = EngineSettings::default();
    let mut e = Engine::new(&settings);
    let mu = 0.81; // far above the 10° reached, so the block sticks
    let palm = e.add_palm(200.0, mu, Pose2::new(0.0, 0.0, 90.0));
    let part = e.add_part(&block(), block_on(0.0)).unwrap();
    let (mut worst_sink, mut worst_lag) = (0.0f64, 0.0f64);
    for k in 1..=1000 {
        let alpha = 10.0 * k as f64 * settings.dt_s;
        e.drive_palm(palm, Pose2::new(0.0, 0.0, 90.0 - alpha));
        e.step();
        let p = e.pose(part);
        let a = alpha.to_radians();
        // Height of the centre above the palm surface: 5 mm when flush and not sunk.
        let height = p.x_mm * a.sin() + p.y_mm * a.cos();
        worst_sink = worst_sink.max(5.0 - height);
        worst_lag = worst_lag.max((p.angle_deg + alpha).abs());
    }
    eprintln!("sank {:.4} µm, lagged {worst_lag:.6}°", 1000.0 * worst_sink);
    // docs/RESULTS.md §10: flush within 0.25 µm and 0.001° (measured: 0.237 µm and 0.00068°).
    assert!(
        worst_sink < 0.25e-3,
        "the block sank {} µm into the palm, more than 0.25 µm",
        1000.0 * worst_sink
    );
    assert!(
        worst_lag < 0.001,
        "the block lagged {worst_lag}° behind the palm, more than 0.001°"
    );
}
