//! The robustness study of `docs/ROBUSTNESS.md`: for each plan file, the Monte Carlo success
//! rate against a scale `k` on all the default perturbations (`k = 1` is `twopalm verify`'s
//! defaults: palms 0.5 mm and 0.5°, friction ±5%, centre of mass 0.3 mm), and then each
//! perturbation alone at its default size. It prints Markdown tables.
//!
//! ```text
//! cargo run --release --example robustness -- PLAN... [--trials N] [--seed S] [--scales a,b,..]
//!     [--no-alone]
//! ```
//!
//! `--no-alone` skips the runs with one perturbation at a time.
//!
//! A plan that fails in the nominal world is below 95% at every perturbation, so its sweep is
//! skipped. The sweep stops after two scales in a row fall below 95%: larger ones only cost time.

use std::path::PathBuf;
use std::time::Instant;

use twopalm::plan::PlanFile;
use twopalm::sim::{execute, monte_carlo, ExecuteOptions, Perturbation, PerturbationModel, Study};

struct Args {
    plans: Vec<PathBuf>,
    trials: usize,
    seed: u64,
    scales: Vec<f64>,
    alone: bool,
}

fn parse_args() -> Result<Args, String> {
    let mut args = Args {
        plans: Vec::new(),
        trials: 50,
        seed: 1,
        scales: vec![0.0625, 0.125, 0.25, 0.5, 1.0],
        alone: true,
    };
    let mut it = std::env::args().skip(1);
    while let Some(a) = it.next() {
        let mut value = |name: &str| it.next().ok_or(format!("{name} needs a value"));
        match a.as_str() {
            "--trials" => {
                let v = value("--trials")?;
                args.trials = v
                    .parse()
                    .map_err(|_| format!("--trials: {v:?} is not a count"))?;
            }
            "--seed" => {
                let v = value("--seed")?;
                args.seed = v
                    .parse()
                    .map_err(|_| format!("--seed: {v:?} is not a seed"))?;
            }
            "--scales" => {
                let v = value("--scales")?;
                args.scales = v
                    .split(',')
                    .map(|x| {
                        x.parse::<f64>()
                            .ok()
                            .filter(|k| k.is_finite() && *k > 0.0)
                            .ok_or(format!("--scales: {x:?} is not a positive number"))
                    })
                    .collect::<Result<_, _>>()?;
            }
            "--no-alone" => args.alone = false,
            _ if a.starts_with('-') => return Err(format!("unknown option {a}")),
            _ => args.plans.push(a.into()),
        }
    }
    if args.plans.is_empty() {
        return Err("give at least one plan file".into());
    }
    Ok(args)
}

/// One Markdown row: what was perturbed, the count, the rate with its interval, the main
/// failure modes, and the wall time.
fn row(what: &str, study: &Study, seconds: f64) -> String {
    let modes: Vec<String> = study
        .modes
        .iter()
        .take(3)
        .map(|(m, n)| format!("{n}× {m}"))
        .collect();
    format!(
        "| {what} | {}/{} | {:.0}% ({:.0}–{:.0}%) | {} | {seconds:.0} |",
        study.successes,
        study.trials,
        100.0 * study.rate(),
        100.0 * study.ci95.0,
        100.0 * study.ci95.1,
        if modes.is_empty() {
            "–".to_string()
        } else {
            modes.join("; ")
        }
    )
}

fn main() {
    let args = parse_args().unwrap_or_else(|e| {
        eprintln!("error: {e}");
        std::process::exit(2)
    });
    let options = ExecuteOptions::default();
    let defaults = PerturbationModel::default();
    let header = "| perturbation | successes | rate (95% CI) | where the failures fell | s |\n|---|---|---|---|---|";
    for path in &args.plans {
        let plan = PlanFile::load_checked(path).unwrap_or_else(|e| {
            eprintln!("error: {}: {e}", path.display());
            std::process::exit(1)
        });
        println!("\n### {}\n", path.display());
        let nominal = execute(&plan, &Perturbation::default(), &options).expect("the plan runs");
        if let Some(f) = &nominal.failure {
            println!("Fails in the nominal world: {f}. Below 95% at every perturbation.");
            continue;
        }
        println!("Succeeds in the nominal world.\n\n{header}");
        let run = |what: String, model: &PerturbationModel| {
            eprintln!("{}: {what} ({} trials)…", path.display(), args.trials);
            let started = Instant::now();
            let study = monte_carlo(&plan, model, args.trials, args.seed, &options, &|| {})
                .expect("the plan runs");
            println!("{}", row(&what, &study, started.elapsed().as_secs_f64()));
            study.rate()
        };
        let mut below = 0;
        for &k in &args.scales {
            let rate = run(format!("all × {k}"), &defaults.scaled(k));
            below = if rate < 0.95 { below + 1 } else { 0 };
            if below == 2 {
                break;
            }
        }
        if !args.alone {
            continue;
        }
        let none = PerturbationModel::none();
        let alone = [
            (
                "palm positions alone, σ 0.5 mm",
                PerturbationModel {
                    palm_position_sigma_mm: defaults.palm_position_sigma_mm,
                    ..none.clone()
                },
            ),
            (
                "palm angles alone, σ 0.5°",
                PerturbationModel {
                    palm_angle_sigma_deg: defaults.palm_angle_sigma_deg,
                    ..none.clone()
                },
            ),
            (
                "friction alone, ±5%",
                PerturbationModel {
                    friction_spread: defaults.friction_spread,
                    ..none.clone()
                },
            ),
            (
                "centre of mass alone, σ 0.3 mm",
                PerturbationModel {
                    com_sigma_mm: defaults.com_sigma_mm,
                    ..none.clone()
                },
            ),
        ];
        for (name, model) in &alone {
            run(name.to_string(), model);
        }
    }
}
