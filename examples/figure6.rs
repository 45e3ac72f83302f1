//! The paper's Figure 6 in the engine: the outcome of the hand-parameterised flip against
//! a scale on all its accelerations. `cargo run --release --example figure6`.

use twopalm::sim::{run_flip, FlipOptions, FlipTrajectory};

fn main() {
    let options = FlipOptions::default();
    let base = FlipTrajectory::figure6();
    println!("scale  peak(G)  outcome       final θ°  peak θ°  slip mm");
    for i in 4..=50 {
        let k = i as f64 * 0.05;
        let run = run_flip(&base.scaled(k), &options).expect("the default world is valid");
        println!(
            "{k:5.2}  {:7.2}  {:12}  {:8.2}  {:7.2}  {:7.3}",
            run.peak_accel_g,
            format!("{:?}", run.outcome),
            run.final_theta_deg,
            run.peak_theta_deg,
            run.slip_mm
        );
    }
}
