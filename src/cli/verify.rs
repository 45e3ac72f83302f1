//! `twopalm verify`: execute a plan file in the physics engine, once in the nominal world and
//! then in many perturbed ones, and report how often the part ends on its goal edge.

use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use serde::Serialize;
use twopalm::plan::PlanFile;
use twopalm::sim::{
    execute, monte_carlo, Box2dSettings, Compliance, Deviation, EngineKind, EngineSettings,
    ExecuteOptions, Execution, ExecutionError, Palm2Drive, Perturbation, PerturbationModel, Study,
};
use twopalm::task::TaskError;

use super::common::{beside, emit, progress, write_output, PlanInput, WriteError};
use super::parse;

/// The format name and version of a verification report.
const REPORT_FORMAT: &str = "twopalm-verify/1";

/// Which engines `verify` runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub(crate) enum EngineArg {
    /// rapier2d-f64 only.
    Rapier,
    /// Box2D v3 only.
    Box2d,
    /// Both, each with the nominal run and the same seeded trials.
    Both,
}

impl EngineArg {
    /// The engines, rapier first.
    pub(crate) fn kinds(self) -> &'static [EngineKind] {
        match self {
            EngineArg::Rapier => &[EngineKind::Rapier],
            EngineArg::Box2d => &[EngineKind::Box2d],
            EngineArg::Both => &EngineKind::ALL,
        }
    }
}

/// The flags of `twopalm verify`.
#[derive(Debug, clap::Args)]
pub(crate) struct VerifyArgs {
    #[command(flatten)]
    input: PlanInput,
    /// How many perturbed trials to run (in parallel over the cores).
    #[arg(long, default_value_t = 100)]
    trials: usize,
    /// The seed: the same seed gives the same trials.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Where to write the report [default: NAME.verify.json beside the plan].
    #[arg(long)]
    report: Option<PathBuf>,
    /// Standard deviation of each palm's position error, per axis, mm.
    #[arg(long, allow_hyphen_values = true, default_value_t = PerturbationModel::default().palm_position_sigma_mm, value_parser = parse::non_negative)]
    palm_position_sigma_mm: f64,
    /// Standard deviation of each palm's angle error, degrees.
    #[arg(long, allow_hyphen_values = true, default_value_t = PerturbationModel::default().palm_angle_sigma_deg, value_parser = parse::non_negative)]
    palm_angle_sigma_deg: f64,
    /// Each palm's friction, and the table's, is scaled by a factor uniform in 1 ± this.
    #[arg(long, allow_hyphen_values = true, default_value_t = PerturbationModel::default().friction_spread, value_parser = parse::non_negative)]
    friction_spread: f64,
    /// Standard deviation of the centre of mass's displacement, per axis, mm.
    #[arg(long, allow_hyphen_values = true, default_value_t = PerturbationModel::default().com_sigma_mm, value_parser = parse::non_negative)]
    com_sigma_mm: f64,
    /// While both palms grip, palm 2 presses this far into the part, mm (0 to 2).
    #[arg(long, allow_hyphen_values = true, default_value_t = ExecuteOptions::default().squeeze_mm, value_parser = parse::non_negative)]
    squeeze_mm: f64,
    /// Instead of the plan's controller, make palm 2 compliant along its normal in every
    /// step: it gives this far under the part's weight, mm (above 0, at most 10). By default
    /// palm 2 is driven as each step's controller in the plan file says (rigid where a file
    /// records none).
    #[arg(long, allow_hyphen_values = true, value_parser = parse::non_negative, conflicts_with = "palm2_rigid")]
    palm2_compliance_mm_per_weight: Option<f64>,
    /// Instead of the plan's controller, drive palm 2 rigidly by position in every step.
    #[arg(long)]
    palm2_rigid: bool,
    /// With --palm2-compliance-mm-per-weight: how hard the compliant palm 2 presses while
    /// both palms grip, in part weights (0 to 10).
    #[arg(long, allow_hyphen_values = true, default_value_t = 1.0, value_parser = parse::non_negative)]
    palm2_preload_weights: f64,
    /// Exit 3 when the success rate is below this fraction (0 to 1) in any engine that ran.
    #[arg(long, allow_hyphen_values = true, value_parser = parse::non_negative)]
    min_success: Option<f64>,
    /// The physics engines that execute the plan.
    #[arg(long, value_enum, default_value_t = EngineArg::Both)]
    engine: EngineArg,
}

/// How palm 2 is driven, in words.
fn palm2_words(drive: &Palm2Drive, plan: &PlanFile) -> String {
    match drive {
        Palm2Drive::Rigid => "rigid (--palm2-rigid)".into(),
        Palm2Drive::Compliant(c) => format!(
            "compliant ({} mm per weight, preload {} weights; --palm2-compliance-mm-per-weight)",
            c.mm_per_weight, c.preload_weights
        ),
        Palm2Drive::Plan => {
            let forces: Vec<(f64, f64)> = plan
                .steps
                .iter()
                .filter_map(|s| s.controller.as_ref()?.palm2_force())
                .collect();
            if plan.steps.iter().all(|s| s.controller.is_none()) {
                "rigid (the plan records no controller)".into()
            } else if forces.is_empty() {
                "rigid (the plan's controller)".into()
            } else {
                let (lo, hi) = forces
                    .iter()
                    .fold((f64::INFINITY, 0.0f64), |(lo, hi), &(_, f)| {
                        (lo.min(f), hi.max(f))
                    });
                format!(
                    "as the plan's controller says: force-controlled in {} of {} steps ({} part \
                     weights per mm, commanded {lo} to {hi} weights), rigid in the others",
                    forces.len(),
                    plan.steps.len(),
                    forces[0].0
                )
            }
        }
    }
}

/// Why `verify` failed.
#[derive(Debug, thiserror::Error)]
pub(crate) enum VerifyError {
    /// The plan file is bad.
    #[error("{0}")]
    Plan(#[from] TaskError),
    /// The plan file cannot be executed.
    #[error("{0}")]
    Execute(#[from] ExecutionError),
    /// A parameter is out of range.
    #[error("{0}")]
    Parameter(String),
    /// The plan did not execute well enough: the nominal run failed, or the success rate is
    /// below `--min-success`.
    #[error("{0}")]
    Falls(String),
    /// The report could not be written.
    #[error(transparent)]
    Write(#[from] WriteError),
}

/// A plan that falls is an answer of "no" (exit 3); any other failure exits 1.
impl super::common::CommandError for VerifyError {
    fn exit_code(&self) -> u8 {
        match self {
            VerifyError::Falls(_) => 3,
            _ => 1,
        }
    }
}

/// The nominal execution in a report.
#[derive(Serialize)]
struct Nominal {
    success: bool,
    failure: Option<String>,
    max_error_mm: f64,
    max_error_deg: f64,
    first_deviation: Option<Deviation>,
    /// Per step, how far the part was from the plan's pose at its end: `[mm, degrees]`, or
    /// `null` after the part was lost.
    step_end_errors: Vec<Option<[f64; 2]>>,
}

impl Nominal {
    fn new(e: &Execution) -> Nominal {
        Nominal {
            success: e.succeeded(),
            failure: e.failure.as_ref().map(ToString::to_string),
            max_error_mm: e.max_error.0,
            max_error_deg: e.max_error.1,
            first_deviation: e.first_deviation.clone(),
            step_end_errors: e
                .step_end_errors
                .iter()
                .map(|e| e.map(|(a, b)| [a, b]))
                .collect(),
        }
    }
}

/// The Box2D engine's part of a report: its settings, nominal run and trials.
#[derive(Serialize)]
struct Box2dSection<'a> {
    engine: &'a Box2dSettings,
    nominal: Nominal,
    monte_carlo: &'a Study,
}

/// One engine's outcome where the engines disagree on the nominal run.
#[derive(Serialize)]
struct Outcome {
    engine: EngineKind,
    /// `null` on success.
    failure: Option<String>,
    /// Where it first left the plan, if it did.
    first_deviation: Option<Deviation>,
}

/// The report file.
///
/// The top-level `engine`, `nominal` and `monte_carlo` are rapier's, as they were before there
/// were two engines, and are absent when rapier did not run (`--engine box2d`); `box2d` holds
/// Box2D's settings, nominal run and trials (the same seeded perturbations), absent when it
/// did not run. `engines` lists the engines that ran; `disagreement` is present when both ran
/// and one succeeded in the nominal world where the other failed, with each one's outcome and
/// where it first left the plan.
#[derive(Serialize)]
struct Report<'a> {
    format: &'static str,
    plan: String,
    task: &'a str,
    engines: Vec<EngineKind>,
    #[serde(skip_serializing_if = "Option::is_none")]
    engine: Option<&'a EngineSettings>,
    settle_s: f64,
    track_mm: f64,
    track_deg: f64,
    goal_deg: f64,
    /// How palm 2 was driven: `"plan"` (as the plan's controllers say), `"rigid"`, or
    /// `{"compliant": …}`.
    palm2: Palm2Drive,
    #[serde(skip_serializing_if = "Option::is_none")]
    nominal: Option<Nominal>,
    #[serde(skip_serializing_if = "Option::is_none")]
    monte_carlo: Option<&'a Study>,
    #[serde(skip_serializing_if = "Option::is_none")]
    box2d: Option<Box2dSection<'a>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    disagreement: Option<[Outcome; 2]>,
}

/// One engine's nominal run and trials.
struct EngineRun {
    kind: EngineKind,
    nominal: Execution,
    study: Study,
}

/// A fraction as a percentage.
fn percent(x: f64) -> String {
    format!("{:.1}%", 100.0 * x)
}

impl VerifyArgs {
    /// Where the report goes.
    fn report_path(&self) -> PathBuf {
        self.report
            .clone()
            .unwrap_or_else(|| beside(&self.input.plan, "verify.json"))
    }

    /// The perturbations of the Monte Carlo trials.
    fn model(&self) -> PerturbationModel {
        PerturbationModel {
            palm_position_sigma_mm: self.palm_position_sigma_mm,
            palm_angle_sigma_deg: self.palm_angle_sigma_deg,
            friction_spread: self.friction_spread,
            com_sigma_mm: self.com_sigma_mm,
        }
    }

    /// How palm 2 is driven: as the plan says unless a flag overrides it.
    fn palm2(&self) -> Palm2Drive {
        match self.palm2_compliance_mm_per_weight {
            Some(mm_per_weight) => Palm2Drive::Compliant(Compliance {
                mm_per_weight,
                preload_weights: self.palm2_preload_weights,
            }),
            None if self.palm2_rigid => Palm2Drive::Rigid,
            None => Palm2Drive::Plan,
        }
    }

    /// Executes the plan, nominally and in the trials, prints the results and writes the
    /// report.
    pub(crate) fn run(&self) -> Result<(), VerifyError> {
        let model = self.model();
        let palm2 = self.palm2();
        model.validate().map_err(VerifyError::Parameter)?;
        if !(self.squeeze_mm.is_finite() && (0.0..=2.0).contains(&self.squeeze_mm)) {
            return Err(VerifyError::Parameter(format!(
                "--squeeze-mm: {} is not between 0 and 2 mm",
                self.squeeze_mm
            )));
        }
        if let Palm2Drive::Compliant(c) = &palm2 {
            c.validate().map_err(|e| {
                VerifyError::Parameter(
                    e.replace(
                        "palm2_compliance.mm_per_weight",
                        "--palm2-compliance-mm-per-weight",
                    )
                    .replace(
                        "palm2_compliance.preload_weights",
                        "--palm2-preload-weights",
                    ),
                )
            })?;
        }
        let plan = self.input.load()?;
        let options = ExecuteOptions {
            squeeze_mm: self.squeeze_mm,
            palm2,
            ..ExecuteOptions::default()
        };
        let duration = plan.trajectory.last().map_or(0.0, |s| s.t_s);
        let kinds = self.engine.kinds();
        let names: Vec<&str> = kinds.iter().map(|k| k.library()).collect();
        let mut text = format!(
            "verifying {} ({}: {} steps, {duration:.1} s of trajectory) in {}: squeeze {} mm, \
             palm 2 {}\n",
            self.input.plan.display(),
            plan.task.name,
            plan.steps.len(),
            names.join(" and "),
            options.squeeze_mm,
            palm2_words(&options.palm2, &plan),
        );
        text.push_str(if self.input.unchecked {
            "  not re-checked against its task (--unchecked)\n"
        } else if plan.funnel.is_some() {
            "  re-checked: a funnel plan, built again from its task and corner (the tumble run \
             again in the nominal world, the cradle confirmed exactly) and compared\n"
        } else {
            "  re-checked: every step holds for its task, certified again from the file's exact data\n"
        });
        let started = Instant::now();
        let mut runs = Vec::with_capacity(kinds.len());
        for &kind in kinds {
            let options = ExecuteOptions {
                engine_kind: kind,
                ..options.clone()
            };
            text.push_str(&self.run_engine(&plan, &model, &options, &mut runs)?);
        }
        let disagreement = match runs.as_slice() {
            [a, b] if a.nominal.succeeded() != b.nominal.succeeded() => {
                text.push_str("the engines disagree on the nominal outcome:\n");
                for r in [a, b] {
                    let outcome = r
                        .nominal
                        .failure
                        .as_ref()
                        .map_or("the part ends on its goal edge".to_string(), |f| {
                            format!("FAILS: {f}")
                        });
                    let left = r
                        .nominal
                        .first_deviation
                        .as_ref()
                        .map_or("never left the plan".to_string(), |d| {
                            format!("first left the plan in step {} {}", d.step, d.kind)
                        });
                    text.push_str(&format!("  {}: {outcome}; {left}\n", r.kind.name()));
                }
                Some([a, b].map(|r| Outcome {
                    engine: r.kind,
                    failure: r.nominal.failure.as_ref().map(ToString::to_string),
                    first_deviation: r.nominal.first_deviation.clone(),
                }))
            }
            _ => None,
        };
        let of = |kind: EngineKind| runs.iter().find(|r| r.kind == kind);
        let rapier = of(EngineKind::Rapier);
        let path = self.report_path();
        let report = Report {
            format: REPORT_FORMAT,
            plan: self.input.plan.display().to_string(),
            task: &plan.task.name,
            engines: kinds.to_vec(),
            engine: rapier.map(|_| &options.engine),
            settle_s: options.settle_s,
            track_mm: options.track_mm,
            track_deg: options.track_deg,
            goal_deg: options.goal_deg,
            palm2: options.palm2,
            nominal: rapier.map(|r| Nominal::new(&r.nominal)),
            monte_carlo: rapier.map(|r| &r.study),
            box2d: of(EngineKind::Box2d).map(|r| Box2dSection {
                engine: &options.box2d,
                nominal: Nominal::new(&r.nominal),
                monte_carlo: &r.study,
            }),
            disagreement,
        };
        let mut json = serde_json::to_string_pretty(&report).expect("a report always serialises");
        json.push('\n');
        write_output(&path, &json)?;
        text.push_str(&format!(
            "wrote {} ({} executions in {:.1} s on {} threads)\n",
            path.display(),
            runs.iter().map(|r| r.study.trials + 1).sum::<usize>(),
            started.elapsed().as_secs_f64(),
            rayon::current_num_threads()
        ));
        emit(&text);
        let mut falls = Vec::new();
        for r in &runs {
            if let Some(f) = &r.nominal.failure {
                let left = r
                    .nominal
                    .first_deviation
                    .as_ref()
                    .map_or(String::new(), |d| {
                        format!(" (it first left the plan in step {} {})", d.step, d.kind)
                    });
                falls.push(format!(
                    "the plan fails in the nominal world in {}: {f}{left}",
                    r.kind.library()
                ));
            }
            if let Some(min) = self.min_success {
                if r.study.rate() < min {
                    falls.push(format!(
                        "the success rate {} in {} is below --min-success {}",
                        percent(r.study.rate()),
                        r.kind.library(),
                        percent(min)
                    ));
                }
            }
        }
        if falls.is_empty() {
            Ok(())
        } else {
            Err(VerifyError::Falls(falls.join("; ")))
        }
    }

    /// Runs the plan in one engine, nominally and in the trials; returns its part of the
    /// human report and keeps the run.
    fn run_engine(
        &self,
        plan: &PlanFile,
        model: &PerturbationModel,
        options: &ExecuteOptions,
        runs: &mut Vec<EngineRun>,
    ) -> Result<String, VerifyError> {
        let mut text = match options.engine_kind {
            EngineKind::Rapier => {
                let e = &options.engine;
                format!(
                    "{}: dt {} ms, {} solver iterations\n",
                    options.engine_kind.library(),
                    e.dt_s * 1e3,
                    e.solver_iterations
                )
            }
            EngineKind::Box2d => {
                let e = &options.box2d;
                format!(
                    "{}: dt {} ms, {} substeps, contacts {} Hz\n",
                    options.engine_kind.library(),
                    e.dt_s * 1e3,
                    e.substeps,
                    e.contact_hertz
                )
            }
        };
        let nominal = execute(plan, &Perturbation::default(), options)?;
        match &nominal.failure {
            None => text.push_str("  nominal world: the part ends on its goal edge\n"),
            Some(f) => text.push_str(&format!("  nominal world: FAILS: {f}\n")),
        }
        text.push_str(&format!(
            "    largest tracking error in quasi-static steps: {:.2} mm, {:.2}°\n",
            nominal.max_error.0, nominal.max_error.1
        ));
        if let Some(((mm, kmm), (deg, kdeg))) = nominal.worst_step_end() {
            let kind = |k: usize| plan.steps.get(k).map_or("", |s| s.kind.as_str());
            text.push_str(&format!(
                "    largest error at a step's end: {mm:.2} mm (step {kmm} {}), {deg:.2}° (step \
                 {kdeg} {})\n",
                kind(kmm),
                kind(kdeg)
            ));
        }
        if let Some(d) = &nominal.first_deviation {
            text.push_str(&format!(
                "    first left the plan (beyond {} mm or {}°) in step {} {} at t = {:.2} s: \
                 {:.2} mm, {:.2}°; {}\n",
                options.track_mm,
                options.track_deg,
                d.step,
                d.kind,
                d.t_s,
                d.error_mm,
                d.error_deg,
                d.why
            ));
        }
        let bar = progress(
            Some(self.trials as u64),
            "{bar:40} {pos}/{len} trials, {elapsed} (eta {eta})",
        );
        let done = AtomicUsize::new(0);
        let study = monte_carlo(plan, model, self.trials, self.seed, options, &|| {
            done.fetch_add(1, Ordering::Relaxed);
            bar.inc(1);
        })?;
        bar.finish_and_clear();
        let m = model;
        text.push_str(&format!(
            "  {} trials (seed {}; palm position σ {} mm, palm angle σ {}°, friction ±{}, centre \
             of mass σ {} mm): {} succeeded, {} (95% CI {}–{})\n",
            study.trials,
            study.seed,
            m.palm_position_sigma_mm,
            m.palm_angle_sigma_deg,
            percent(m.friction_spread),
            m.com_sigma_mm,
            study.successes,
            percent(study.rate()),
            percent(study.ci95.0),
            percent(study.ci95.1),
        ));
        for (title, counts) in [
            (
                "failure modes (where the part fell, or how it ended)",
                &study.modes,
            ),
            (
                "where trials first left the plan (a palm's position error alone can do it)",
                &study.departures,
            ),
        ] {
            if !counts.is_empty() {
                text.push_str(&format!("  {title}:\n"));
                for (what, count) in counts {
                    text.push_str(&format!("    {count:>5}  {what}\n"));
                }
            }
        }
        runs.push(EngineRun {
            kind: options.engine_kind,
            nominal,
            study,
        });
        Ok(text)
    }
}
