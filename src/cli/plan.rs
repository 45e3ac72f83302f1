//! `twopalm plan`: plan a task (a funnel that executes, or the certified search), check the
//! plan, and write the plan file, its filmstrip and its viewer.

use std::path::PathBuf;
use std::time::Instant;

use twopalm::algebra::KernelChoice;
use twopalm::funnel::JudgedFunnel;
use twopalm::plan::{check_plan, Lineage, PlanFile, Sample, Step, StepJudge};
use twopalm::render::{filmstrip_svg, viewer_html};
use twopalm::search::{plan_judged, PlanError};
use twopalm::sim::{execute, EngineKind, ExecuteOptions, Perturbation};
use twopalm::task::{Task, TaskError};

use super::common::{beside, emit, progress, write_output, WriteError};
use super::planner::{PlannerArgs, Simulate};
use super::strategy::{corner_count, find_funnel, StrategyArgs};

/// The paper's Figure 3 task, planned when no task file is given.
const FIGURE3: &str = include_str!("../../fixtures/figure3.json");

/// The flags of `twopalm plan`.
#[derive(Debug, clap::Args)]
pub(crate) struct PlanArgs {
    /// The task file; the paper's Figure 3 task when absent.
    task: Option<PathBuf>,
    /// Where to write the plan file [default: NAME.plan.json].
    #[arg(short, long)]
    out: Option<PathBuf>,
    /// Where to write the filmstrip [default: NAME.filmstrip.svg].
    #[arg(long)]
    svg: Option<PathBuf>,
    /// Where to write the animated viewer (HTML, as `twopalm animate` writes it)
    /// [default: NAME.html beside the plan file].
    #[arg(long)]
    html: Option<PathBuf>,
    #[command(flatten)]
    strategy: StrategyArgs,
    #[command(flatten)]
    planner: PlannerArgs,
}

/// Why `plan` failed.
#[derive(Debug, thiserror::Error)]
pub(crate) enum PlanCommandError {
    /// The task is bad.
    #[error("{0}")]
    Task(#[from] TaskError),
    /// There is no plan.
    #[error("{0}")]
    NoPlan(#[from] PlanError),
    /// There is no funnel plan that executes (with `--strategy funnel`).
    #[error("no plan: {0}")]
    NoFunnel(String),
    /// A plan was found but failed its own check: a bug, never an uncertified plan.
    #[error("the plan failed its check, so it is not written: {0}")]
    Check(String),
    /// The planner with a non-exact kernel found a plan that the exact checker refuses: the
    /// numeric twin was wrong somewhere, and an uncertified plan is never written.
    #[error(
        "the {kernel} kernel's plan ({steps} steps) fails the exact checker, so it is not \
         written: {reason}"
    )]
    Uncertified {
        /// The kernel that planned.
        kernel: KernelChoice,
        /// The plan's length.
        steps: usize,
        /// The checker's refusal.
        reason: String,
    },
    /// An output could not be written.
    #[error(transparent)]
    Write(#[from] WriteError),
}

/// No plan is an answer of "no" (exit 3), and a plan of the f64 kernel that the exact checker
/// refuses exits 4; any other failure exits 1.
impl super::common::CommandError for PlanCommandError {
    fn exit_code(&self) -> u8 {
        match self {
            PlanCommandError::NoPlan(_) | PlanCommandError::NoFunnel(_) => 3,
            PlanCommandError::Uncertified { .. } => 4,
            _ => 1,
        }
    }
}

/// A judge that counts, for the progress display, what the planner asks it about: the
/// planner asks once per configuration it is about to expand or release from
/// ([`StepJudge`]'s contract), so the count is the search's progress.
struct Watched<'a> {
    judge: &'a dyn StepJudge,
    bar: &'a indicatif::ProgressBar,
}

impl StepJudge for Watched<'_> {
    fn accepts(&self, steps: &[Step], samples: &[Sample], ends: &[usize]) -> bool {
        self.judge.accepts(steps, samples, ends)
    }

    fn accepts_at(&self, at: Lineage, steps: &[Step], samples: &[Sample], ends: &[usize]) -> bool {
        self.judge.accepts_at(at, steps, samples, ends)
    }

    fn wants(&self, steps: &[Step]) -> bool {
        self.bar.inc(1);
        self.judge.wants(steps)
    }
}

impl PlanArgs {
    /// Plans the task, checks the plan, writes its files and prints the steps.
    pub(crate) fn run(&self) -> Result<(), PlanCommandError> {
        let mut task = match &self.task {
            Some(path) => Task::load(path)?,
            None => Task::from_json(FIGURE3, "figure3")?,
        };
        self.planner.apply_margins(&mut task)?;
        eprintln!(
            "planning {}: edge {} to edge {}, μ₁ = {}, μ₂ = {} …",
            task.name, task.start_edge, task.goal_edge, task.friction[0], task.friction[1]
        );
        if self.strategy.funnel_first(&self.planner, &task) {
            let started = Instant::now();
            match self.funnel(&task) {
                Ok(judged) => return self.write_funnel(&task, &judged, started.elapsed()),
                Err(why) if self.strategy.funnel_only() => {
                    return Err(PlanCommandError::NoFunnel(why))
                }
                Err(why) => {
                    eprintln!("no funnel plan: {why}; planning with the certified search …")
                }
            }
        }
        self.search(&task)
    }

    /// A funnel plan that executes ([`find_funnel`]), with a progress bar.
    fn funnel(&self, task: &Task) -> Result<JudgedFunnel, String> {
        let bar = progress(
            Some(corner_count() as u64),
            "{spinner} trying funnel corners: {pos} of up to {len}, {elapsed}",
        );
        let found = find_funnel(task, &self.planner, &mut || bar.inc(1));
        bar.finish_and_clear();
        found
    }

    /// Writes the funnel plan's files and prints what it does.
    fn write_funnel(
        &self,
        task: &Task,
        judged: &JudgedFunnel,
        planned: std::time::Duration,
    ) -> Result<(), PlanCommandError> {
        let file = &judged.funnel.plan;
        let wrote = self.write_files(task, file, "")?;
        let mut text = format!(
            "{}: a funnel plan of {} steps, found in {:.2} s\n",
            task.name,
            file.steps.len(),
            planned.as_secs_f64()
        );
        text += &super::funnel::report(task, &judged.funnel, Some((judged.successes, judged.runs)))
            .map_err(|e| PlanCommandError::Check(e.to_string()))?;
        if judged.funnel.cradle.is_some() {
            text += "checked: the cradle's statics, confirmed exactly at every end of its steps; \
                     with both palms driven by position, staying is the only motion the contact \
                     modes allow all along its TURNs\n";
        }
        text += "executed: the tumble is dynamic, its poses are the nominal run's, and the plan \
                 ends on the goal edge in both engines' nominal worlds\n";
        text += &wrote;
        emit(&text);
        Ok(())
    }

    /// Writes the plan file, its filmstrip and its viewer; the line that says so, with
    /// `speeds` after the trajectory's duration.
    fn write_files(
        &self,
        task: &Task,
        file: &PlanFile,
        speeds: &str,
    ) -> Result<String, PlanCommandError> {
        let (out, svg, html) = self.outputs(task);
        write_output(&out, &file.to_json())?;
        write_output(&svg, &filmstrip_svg(task, file))?;
        let viewer = viewer_html(file, &[]).map_err(|e| PlanCommandError::Check(e.to_string()))?;
        write_output(&html, &viewer)?;
        let duration = file.trajectory.last().map_or(0.0, |s| s.t_s);
        Ok(format!(
            "wrote {} ({} trajectory samples, {duration:.1} s{speeds}), {} and the viewer {}\n",
            out.display(),
            file.trajectory.len(),
            svg.display(),
            html.display()
        ))
    }

    /// Where the plan file, the filmstrip and the viewer go.
    fn outputs(&self, task: &Task) -> (PathBuf, PathBuf, PathBuf) {
        let out = self
            .out
            .clone()
            .unwrap_or_else(|| PathBuf::from(format!("{}.plan.json", task.name)));
        let svg = self
            .svg
            .clone()
            .unwrap_or_else(|| PathBuf::from(format!("{}.filmstrip.svg", task.name)));
        let html = self.html.clone().unwrap_or_else(|| beside(&out, "html"));
        (out, svg, html)
    }

    /// Plans the task with the certified search, checks the plan, writes its files and
    /// prints the steps.
    fn search(&self, task: &Task) -> Result<(), PlanCommandError> {
        let started = Instant::now();
        let found = self.planner.with_judge(task, |judge| {
            let bar = progress(
                None,
                "{spinner} planning: {pos} configurations taken up, {elapsed}",
            );
            let watched = Watched { judge, bar: &bar };
            let found = plan_judged(task, &self.planner.options(), &watched);
            bar.finish_and_clear();
            found
        });
        let found = found?;
        let planned = started.elapsed();
        check_plan(task, &found).map_err(|e| match found.kernel {
            KernelChoice::Exact => PlanCommandError::Check(e.to_string()),
            kernel => PlanCommandError::Uncertified {
                kernel,
                steps: found.steps.len(),
                reason: e.to_string(),
            },
        })?;
        let file =
            PlanFile::new(task, &found).map_err(|e| PlanCommandError::Check(e.to_string()))?;
        let wrote = self.write_files(task, &file, " at ≤ 20 mm/s and ≤ 10°/s")?;
        let s = &found.stats;
        let mut text = format!(
            "{}: a plan of {} steps, found with the {} kernel in {:.2} s ({} configurations expanded, {} reached, {} motions certified, {} slices{})\n",
            task.name,
            found.steps.len(),
            found.kernel,
            planned.as_secs_f64(),
            s.expanded,
            s.reached,
            s.certified,
            s.slices,
            if s.judged > 0 {
                format!("; {} steps simulated, {} rejected", s.judged, s.rejected)
            } else {
                String::new()
            }
        );
        for (k, step) in found.steps.iter().enumerate() {
            let dynamic = if step.needs_simulation() && self.planner.simulate != Simulate::None {
                "  [dynamic: confirmed in simulation]"
            } else if step.needs_simulation() {
                "  [dynamic: to be confirmed in simulation]"
            } else {
                ""
            };
            text.push_str(&format!("  {k:2}. {step}{dynamic}\n"));
        }
        text += "checked: every step holds, replayed from its exact data by the exact checker\n";
        if self.planner.simulate != Simulate::None {
            text += &nominal_replay(&file);
        }
        text += &wrote;
        emit(&text);
        Ok(())
    }
}

/// What the search's plan does when each engine replays it in the nominal world, as a line
/// of the report. The certificates prove that each step's equilibrium is possible; they do
/// not prove that palms driven by position cause it, so a certified plan may still fail,
/// and the user is told so before running it anywhere.
fn nominal_replay(file: &PlanFile) -> String {
    let failures: Vec<String> = EngineKind::ALL
        .iter()
        .filter_map(|&engine| {
            let why = match execute(
                file,
                &Perturbation::default(),
                &ExecuteOptions::in_engine(engine),
            ) {
                Ok(e) => e.failure?.to_string(),
                Err(e) => format!("it cannot run: {e}"),
            };
            Some(format!("in {}: {why}", engine.library()))
        })
        .collect();
    if failures.is_empty() {
        return "executed: the plan ends on the goal edge in both engines' nominal worlds \
                (`twopalm verify` measures it under perturbations)\n"
            .into();
    }
    format!(
        "executed: the plan FAILS in the nominal world {}. Its certificates prove every step's \
         equilibrium possible, not that palms driven by position cause it; `twopalm verify` \
         shows where it leaves the plan\n",
        failures.join("; ")
    )
}
