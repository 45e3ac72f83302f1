//! The paper's Figure 6 (section 4.6) in the physics engine: one palm, 20 mm long, μ = 10,
//! g = 10 m/s², accelerations peaking near 10 G, flips a block upright. The paper's three
//! observations are three assertions: the trajectory turns the block upright; significantly
//! smaller accelerations do not turn it; significantly larger ones slip the palm out from
//! under it. `cargo run --release --example figure6` prints where each outcome changes.

use twopalm::sim::{run_flip, FlipOptions, FlipOutcome, FlipTrajectory};

fn outcome(scale: f64) -> FlipOutcome {
    let run = run_flip(
        &FlipTrajectory::figure6().scaled(scale),
        &FlipOptions::default(),
    )
    .unwrap();
    run.outcome
}

#[test]
fn the_figure6_data_are_the_papers() {
    let options = FlipOptions::default();
    assert_eq!(options.palm_length_mm, 20.0);
    assert_eq!(options.mu, 10.0);
    assert_eq!(options.engine.gravity_m_s2, 10.0);
    let peak = FlipTrajectory::figure6().peak_accel_g(options.engine.gravity_m_s2);
    assert!((9.0..=11.0).contains(&peak), "peak {peak} G");
}

#[test]
fn the_block_ends_upright() {
    let run = run_flip(&FlipTrajectory::figure6(), &FlipOptions::default()).unwrap();
    assert_eq!(run.outcome, FlipOutcome::Upright, "{run:?}");
    assert!((run.final_theta_deg - 90.0).abs() < 3.0);
}

#[test]
fn significantly_smaller_accelerations_do_not_turn_it() {
    assert_eq!(outcome(0.5), FlipOutcome::NotTurned);
}

#[test]
fn significantly_larger_accelerations_slip_the_palm_out_from_under_it() {
    assert_eq!(outcome(2.0), FlipOutcome::PalmSlipped);
}

#[test]
fn a_bad_world_is_an_error_naming_the_option() {
    let options = FlipOptions {
        block_mm: [8.0, -1.0],
        ..FlipOptions::default()
    };
    let err = run_flip(&FlipTrajectory::figure6(), &options).unwrap_err();
    assert!(err.to_string().contains("block height"), "{err}");
}
