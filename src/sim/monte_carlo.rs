//! Monte Carlo robustness: a plan executed many times in worlds perturbed from a seeded
//! generator, the success rate with its 95% confidence interval, and the failure modes.
//!
//! Each trial draws its world from its own ChaCha8 stream (the seed, stream = trial index), so
//! a report is the same whatever the number of threads and in whatever order trials finish.

use std::collections::BTreeMap;

use rand::{Rng, RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use rayon::prelude::*;
use serde::Serialize;

use crate::plan::PlanFile;

use super::error::ExecutionError;
use super::execute::{execute, ExecuteOptions, Execution, ExecutionFailure, Perturbation};

/// How far the world may differ from the plan's, trial to trial.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PerturbationModel {
    /// Standard deviation of each palm's position error, per axis, mm.
    pub palm_position_sigma_mm: f64,
    /// Standard deviation of each palm's angle error, degrees.
    pub palm_angle_sigma_deg: f64,
    /// Each palm's friction coefficient, and the table's, is scaled by a factor uniform in
    /// `1 ± this`.
    pub friction_spread: f64,
    /// Standard deviation of the centre of mass's displacement, per axis, mm.
    pub com_sigma_mm: f64,
}

impl Default for PerturbationModel {
    /// The robustness issue's defaults: 0.5 mm, 0.5°, ±5%, 0.3 mm.
    fn default() -> Self {
        PerturbationModel {
            palm_position_sigma_mm: 0.5,
            palm_angle_sigma_deg: 0.5,
            friction_spread: 0.05,
            com_sigma_mm: 0.3,
        }
    }
}

impl PerturbationModel {
    /// No perturbation at all.
    pub fn none() -> PerturbationModel {
        PerturbationModel {
            palm_position_sigma_mm: 0.0,
            palm_angle_sigma_deg: 0.0,
            friction_spread: 0.0,
            com_sigma_mm: 0.0,
        }
    }

    /// Every deviation multiplied by `k`: the one-parameter family a robustness study sweeps,
    /// from the nominal world (`k = 0`) through the defaults (`k = 1`).
    ///
    /// ```
    /// use twopalm::sim::PerturbationModel;
    /// let half = PerturbationModel::default().scaled(0.5);
    /// assert_eq!(half.palm_angle_sigma_deg, 0.25);
    /// assert_eq!(PerturbationModel::default().scaled(0.0), PerturbationModel::none());
    /// ```
    pub fn scaled(&self, k: f64) -> PerturbationModel {
        PerturbationModel {
            palm_position_sigma_mm: k * self.palm_position_sigma_mm,
            palm_angle_sigma_deg: k * self.palm_angle_sigma_deg,
            friction_spread: k * self.friction_spread,
            com_sigma_mm: k * self.com_sigma_mm,
        }
    }

    /// Checks that every parameter is finite and not negative, and the spread below 1.
    pub fn validate(&self) -> Result<(), String> {
        let fields = [
            ("palm_position_sigma_mm", self.palm_position_sigma_mm),
            ("palm_angle_sigma_deg", self.palm_angle_sigma_deg),
            ("friction_spread", self.friction_spread),
            ("com_sigma_mm", self.com_sigma_mm),
        ];
        for (name, x) in fields {
            if !(x.is_finite() && x >= 0.0) {
                return Err(format!("{name}: {x} is not a finite, non-negative number"));
            }
        }
        if self.friction_spread >= 1.0 {
            return Err(format!(
                "friction_spread: {} would make friction vanish; it must be below 1",
                self.friction_spread
            ));
        }
        Ok(())
    }

    /// The world of trial `index` of a study seeded `seed`: drawn from the seed's ChaCha8
    /// stream `index`, so a trial's world does not depend on which others run.
    pub fn world(&self, seed: u64, index: u64) -> Perturbation {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(index);
        self.sample(&mut rng)
    }

    /// Draws one world.
    pub fn sample(&self, rng: &mut impl Rng) -> Perturbation {
        // Zero deviations give the exact nominal value, never NaN.
        let mut normal = |sigma: f64| {
            Normal::new(0.0, sigma)
                .map(|d| d.sample(&mut *rng))
                .unwrap_or(0.0)
        };
        let palm_offset_mm = [
            [
                normal(self.palm_position_sigma_mm),
                normal(self.palm_position_sigma_mm),
            ],
            [
                normal(self.palm_position_sigma_mm),
                normal(self.palm_position_sigma_mm),
            ],
        ];
        let palm_angle_deg = [
            normal(self.palm_angle_sigma_deg),
            normal(self.palm_angle_sigma_deg),
        ];
        let com_offset_mm = [normal(self.com_sigma_mm), normal(self.com_sigma_mm)];
        let spread = self.friction_spread;
        let friction_scale = [
            1.0 + spread * (2.0 * rng.random::<f64>() - 1.0),
            1.0 + spread * (2.0 * rng.random::<f64>() - 1.0),
        ];
        // Drawn last, so that every other draw of a trial is what it was before tables.
        let table_friction_scale = 1.0 + spread * (2.0 * rng.random::<f64>() - 1.0);
        Perturbation {
            palm_offset_mm,
            palm_angle_deg,
            friction_scale,
            com_offset_mm,
            table_friction_scale,
        }
    }
}

/// One trial's result.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Trial {
    /// Its index: with the seed, it reproduces the trial.
    pub index: u64,
    /// Whether the part ended on its goal edge.
    pub success: bool,
    /// Why not.
    pub failure: Option<String>,
    /// The failure mode ([`failure_mode`]).
    pub mode: Option<String>,
    /// Where the part first left the plan beyond the tracking tolerances: step, kind and why.
    pub departure: Option<String>,
    /// The largest tracking error during quasi-static steps: mm and degrees.
    pub max_error: (f64, f64),
    /// The world it ran in.
    pub perturbation: PerturbationJson,
}

/// A [`Perturbation`] in a report.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PerturbationJson {
    /// Each palm's position error, mm.
    pub palm_offset_mm: [[f64; 2]; 2],
    /// Each palm's angle error, degrees.
    pub palm_angle_deg: [f64; 2],
    /// Each palm's friction scale.
    pub friction_scale: [f64; 2],
    /// The centre of mass's offset, mm.
    pub com_offset_mm: [f64; 2],
    /// The table's friction scale.
    pub table_friction_scale: f64,
}

impl From<&Perturbation> for PerturbationJson {
    fn from(p: &Perturbation) -> Self {
        PerturbationJson {
            palm_offset_mm: p.palm_offset_mm,
            palm_angle_deg: p.palm_angle_deg,
            friction_scale: p.friction_scale,
            com_offset_mm: p.com_offset_mm,
            table_friction_scale: p.table_friction_scale,
        }
    }
}

/// The failure mode of an execution of `plan`, for counting: the step where the part fell
/// away from the palms, or how it ended. `None` on success.
///
/// Where the part first left the plan is counted apart ([`Study::departures`]): under
/// perturbation a palm's position error alone can move the part past the tracking tolerance
/// without any harm.
pub fn failure_mode(plan: &PlanFile, e: &Execution) -> Option<String> {
    let f = e.failure.as_ref()?;
    Some(match f {
        ExecutionFailure::Lost { step, .. } => {
            let kind = plan.steps.get(*step).map_or("?", |s| s.kind.as_str());
            format!("fell away in step {step} {kind}")
        }
        other => format!("ended: {}", other.kind()),
    })
}

/// Counts of labels, most frequent first (ties alphabetically).
fn tally<'a>(labels: impl Iterator<Item = &'a str>) -> Vec<(String, usize)> {
    let mut counts: BTreeMap<&str, usize> = BTreeMap::new();
    for m in labels {
        *counts.entry(m).or_default() += 1;
    }
    let mut out: Vec<(String, usize)> = counts
        .into_iter()
        .map(|(m, c)| (m.to_string(), c))
        .collect();
    out.sort_by(|a, b| b.1.cmp(&a.1).then_with(|| a.0.cmp(&b.0)));
    out
}

/// A Monte Carlo study of one plan.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Study {
    /// The seed.
    pub seed: u64,
    /// The perturbations.
    pub model: PerturbationModel,
    /// The deliberate squeeze, mm.
    pub squeeze_mm: f64,
    /// How many trials succeeded.
    pub successes: usize,
    /// How many ran.
    pub trials: usize,
    /// The 95% Wilson score interval of the success rate.
    pub ci95: (f64, f64),
    /// ExecutionFailure modes and how often each happened, most frequent first.
    pub modes: Vec<(String, usize)>,
    /// Where trials first left the plan (failed or not), most frequent first.
    pub departures: Vec<(String, usize)>,
    /// Every trial.
    pub results: Vec<Trial>,
}

impl Study {
    /// The success rate.
    pub fn rate(&self) -> f64 {
        if self.trials == 0 {
            0.0
        } else {
            self.successes as f64 / self.trials as f64
        }
    }
}

/// The 95% Wilson score interval for `k` successes in `n` trials (`(0, 1)` when `n = 0`).
///
/// ```
/// let (lo, hi) = twopalm::sim::wilson95(46, 50);
/// assert!((lo - 0.812).abs() < 1e-3 && (hi - 0.969).abs() < 1e-3);
/// ```
pub fn wilson95(k: usize, n: usize) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let z = 1.959_963_984_540_054;
    let (k, n) = (k as f64, n as f64);
    let p = k / n;
    let centre = (p + z * z / (2.0 * n)) / (1.0 + z * z / n);
    let half = z / (1.0 + z * z / n) * (p * (1.0 - p) / n + z * z / (4.0 * n * n)).sqrt();
    ((centre - half).max(0.0), (centre + half).min(1.0))
}

/// Runs `trials` perturbed executions of `plan` in parallel (rayon's pool), calling `progress`
/// after each one finishes.
pub fn monte_carlo(
    plan: &PlanFile,
    model: &PerturbationModel,
    trials: usize,
    seed: u64,
    options: &ExecuteOptions,
    progress: &(dyn Fn() + Sync),
) -> Result<Study, ExecutionError> {
    let results = (0..trials as u64)
        .into_par_iter()
        .map(|index| {
            let w = model.world(seed, index);
            let _span = tracing::debug_span!("trial", index).entered();
            let e = execute(plan, &w, options)?;
            progress();
            Ok(Trial {
                index,
                success: e.succeeded(),
                mode: failure_mode(plan, &e),
                departure: e
                    .first_deviation
                    .as_ref()
                    .map(|d| format!("step {} {}: {}", d.step, d.kind, d.why)),
                failure: e.failure.as_ref().map(ToString::to_string),
                max_error: e.max_error,
                perturbation: (&w).into(),
            })
        })
        .collect::<Result<Vec<Trial>, ExecutionError>>()?;
    let successes = results.iter().filter(|t| t.success).count();
    let modes = tally(results.iter().filter_map(|t| t.mode.as_deref()));
    let departures = tally(results.iter().filter_map(|t| t.departure.as_deref()));
    Ok(Study {
        seed,
        model: model.clone(),
        squeeze_mm: options.squeeze_mm,
        successes,
        trials,
        ci95: wilson95(successes, trials),
        modes,
        departures,
        results,
    })
}
