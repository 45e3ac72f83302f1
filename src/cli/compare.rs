//! `twopalm compare`: the exact planner against its f64 twin and the grid baseline.

use std::fmt::Write;
use std::path::{Path, PathBuf};

use rayon::prelude::*;
use twopalm::baseline::{compare_task, CompareOptions};
use twopalm::compare::{
    check_margins, summarize, Agreement, MethodReport, MethodSummary, TaskReport, Verdict,
};
use twopalm::search::PlanOptions;
use twopalm::task::{read_file, Task, TaskError};

use super::common::{emit, progress, write_output, WriteError};
use super::parse;

/// The flags of `twopalm compare`.
#[derive(Debug, clap::Args)]
pub(crate) struct CompareArgs {
    /// Task files and `.jsonl` task lists.
    #[arg(required = true)]
    tasks: Vec<PathBuf>,
    /// The grid baseline's sizes N (N×N palm angles per slice), comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "16,32,64,128", value_parser = clap::value_parser!(u64).range(4..=4096))]
    grid: Vec<u64>,
    /// How many of the planner's slices the label comparison decomposes, evenly spread.
    #[arg(long, default_value_t = CompareOptions::default().label_slices)]
    label_slices: usize,
    /// How far the near-boundary points lie off the exact boundaries, radians,
    /// comma-separated (each above 0, below 0.01).
    #[arg(long, value_delimiter = ',', default_value = "1e-9,1e-12", value_parser = parse::offset)]
    offset_rad: Vec<f64>,
    /// The exact planner's budget per task, in configurations expanded.
    #[arg(long, default_value_t = PlanOptions::default().max_expansions)]
    max_expansions: usize,
    /// The grid baseline's budget per task and N, in grid configurations expanded.
    #[arg(long, default_value_t = CompareOptions::default().grid_max_expansions)]
    grid_max_expansions: usize,
    /// Tasks compared at once (1 keeps the timings free of each other's load).
    #[arg(long, default_value_t = 1, value_parser = parse::threads())]
    threads: usize,
    /// Print the report as JSON instead of tables.
    #[arg(long)]
    json: bool,
    /// Also write the JSON report to this file (with the tables on stdout).
    #[arg(long)]
    json_out: Option<PathBuf>,
}

/// Why `compare` failed.
#[derive(Debug, thiserror::Error)]
pub(crate) enum CompareError {
    /// A task could not be read, or is not one compare runs.
    #[error("{}: {source}", .path)]
    Input {
        /// The file, with the line for JSON Lines.
        path: String,
        /// Why.
        source: TaskError,
    },
    /// The thread pool could not start.
    #[error("cannot start {0} threads: {1}")]
    Threads(usize, rayon::ThreadPoolBuildError),
    /// The JSON report could not be written.
    #[error("{0}")]
    Write(#[from] WriteError),
}

/// Every failure of `compare` exits 1.
impl super::common::CommandError for CompareError {}

/// The tasks of one argument: a task file, or JSON Lines (`.jsonl`, one task per line, as
/// `twopalm generate` writes them).
fn load(path: &Path) -> Result<Vec<Task>, CompareError> {
    let fail = |at: String| move |source| CompareError::Input { path: at, source };
    let shown = path.display().to_string();
    let tasks = if path.extension().is_some_and(|e| e == "jsonl") {
        let text = read_file(path).map_err(fail(shown.clone()))?;
        let mut tasks = Vec::new();
        for (i, line) in text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty())
        {
            let at = format!("{shown} line {}", i + 1);
            tasks.push(Task::from_json(line, &format!("line {}", i + 1)).map_err(fail(at))?);
        }
        tasks
    } else {
        vec![Task::load(path).map_err(fail(shown.clone()))?]
    };
    for t in &tasks {
        check_margins(t).map_err(fail(format!("{shown} ({})", t.name)))?;
    }
    Ok(tasks)
}

impl CompareArgs {
    /// The comparison's options, from the flags.
    fn options(&self) -> CompareOptions {
        CompareOptions {
            grids: self.grid.iter().map(|&n| n as usize).collect(),
            label_slices: self.label_slices,
            offsets_rad: self.offset_rad.clone(),
            plan: PlanOptions {
                max_expansions: self.max_expansions,
                ..PlanOptions::default()
            },
            grid_max_expansions: self.grid_max_expansions,
        }
    }

    /// Compares the methods on every task and prints the report.
    pub(crate) fn run(&self) -> Result<(), CompareError> {
        let options = self.options();
        let mut tasks = Vec::new();
        for p in &self.tasks {
            tasks.extend(load(p)?);
        }
        let bar = progress(
            Some(tasks.len() as u64),
            "{bar:30} {pos}/{len} tasks, {elapsed} {msg}",
        );
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(self.threads)
            .build()
            .map_err(|e| CompareError::Threads(self.threads, e))?;
        let reports: Vec<TaskReport> = pool.install(|| {
            tasks
                .par_iter()
                .map(|t| {
                    let r = compare_task(t, &options, &|what| {
                        bar.set_message(format!("{}: {what}", t.name))
                    });
                    bar.inc(1);
                    r
                })
                .collect()
        });
        bar.finish_and_clear();
        let summary = summarize(&reports);
        let value = serde_json::json!({
            "grids": options.grids,
            "label_slices": options.label_slices,
            "offsets_rad": options.offsets_rad,
            "tasks": reports,
            "summary": summary,
        });
        let json = serde_json::to_string_pretty(&value).unwrap_or_default() + "\n";
        if let Some(path) = &self.json_out {
            write_output(path, &json)?;
        }
        if self.json {
            emit(&json);
        } else {
            emit(&table(&reports, &summary, &options.offsets_rad));
        }
        Ok(())
    }
}

/// A label agreement as "wrong/points".
fn agreement(a: &Agreement) -> String {
    format!("{}/{}", a.wrong, a.points)
}

/// The near-boundary columns of a row.
fn near_cells(near: &[Agreement]) -> String {
    near.iter()
        .map(|a| format!(" {} |", agreement(a)))
        .collect()
}

/// The checker column: pass, or the failure's class and step.
fn verdict(m: &MethodReport) -> String {
    match (&m.checker, m.found) {
        (Some(Verdict::Passes), _) => "pass".into(),
        (Some(Verdict::Fails(f)), _) => format!("FAIL step {} {}", f.step, f.class),
        (None, Some(false)) => "–".into(),
        (None, _) => "".into(),
    }
}

/// Milliseconds, or a dash for none.
fn ms(x: Option<f64>) -> String {
    x.map_or("–".into(), |t| format!("{t:.0}"))
}

/// The Markdown tables: one row per task and method, the reasons of the checker's failures,
/// and the summary per method.
fn table(reports: &[TaskReport], summary: &[MethodSummary], offsets: &[f64]) -> String {
    let mut s = String::new();
    let near: String = offsets
        .iter()
        .map(|d| format!(" wrong near {d:e} rad |"))
        .collect();
    let rule: String = offsets.iter().map(|_| "---|").collect();
    let _ = writeln!(
        s,
        "| task | method | plan ms | plan | checker | wrong at samples |{near} wrong on flush sides | label ms |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|{rule}---|---|");
    let mut reasons = Vec::new();
    for r in reports {
        for m in &r.methods {
            let plan = match (m.found, m.steps) {
                (Some(true), Some(n)) => format!("{n} steps"),
                (Some(false), _) => "no plan".into(),
                _ => "".into(),
            };
            let near = near_cells(&m.labels.near);
            let _ = writeln!(
                s,
                "| {} | {} | {} | {plan} | {} | {} |{near} {} | {} |",
                r.task,
                m.method,
                ms(m.plan_millis),
                verdict(m),
                agreement(&m.labels.samples),
                agreement(&m.labels.flush),
                ms(Some(m.labels.millis))
            );
            if let Some(Verdict::Fails(f)) = &m.checker {
                reasons.push(format!(
                    "- {} {}: step {} ({}): {}",
                    r.task, m.method, f.step, f.motion, f.reason
                ));
            }
        }
    }
    if !reasons.is_empty() {
        let _ = writeln!(s, "\nWhy the checker refused plans:\n");
        for line in reasons {
            let _ = writeln!(s, "{line}");
        }
    }
    let _ = writeln!(
        s,
        "\n| method | tasks | plans | pass checker | fail checker | median plan ms | wrong at samples |{near} wrong on flush sides | label ms, total |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|{rule}---|---|");
    for m in summary {
        let failed: usize = m.failed.values().sum();
        let classes: Vec<String> = m.failed.iter().map(|(k, v)| format!("{v} {k}")).collect();
        let failed = if classes.is_empty() {
            failed.to_string()
        } else {
            format!("{failed} ({})", classes.join(", "))
        };
        let plans = (m.found.to_string(), m.passed.to_string(), failed);
        let near = near_cells(&m.labels.near);
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} |{near} {} | {} |",
            m.method,
            m.tasks,
            plans.0,
            plans.1,
            plans.2,
            ms(m.median_plan_millis),
            agreement(&m.labels.samples),
            agreement(&m.labels.flush),
            ms(Some(m.labels.millis))
        );
    }
    s
}
