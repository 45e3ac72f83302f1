//! `twopalm batch`: many tasks planned in parallel, resumably and sharded.

use std::collections::BTreeSet;
use std::io::Write;
use std::path::{Path, PathBuf};

use twopalm::batch::{resume, run_batch, Executed, NoPlan, Planned, Shard, TaskPlanner};
use twopalm::plan::PlanFile;
use twopalm::search::plan_judged;
use twopalm::sim::{monte_carlo, ExecuteOptions, PerturbationModel};
use twopalm::task::{read_file, Margins, Task, TaskError};

use super::common::progress;
use super::parse;
use super::planner::PlannerArgs;
use super::strategy::{find_funnel, StrategyArgs};
use super::verify::EngineArg;

/// The seed of `--verify`'s trials, as `twopalm verify`'s default: the same plan gets the
/// same trials in a batch as there.
const VERIFY_SEED: u64 = 1;

/// The flags of `twopalm batch`.
#[derive(Debug, clap::Args)]
pub(crate) struct BatchArgs {
    /// The tasks, one JSON task per line (see `twopalm generate`); `-` or none: standard
    /// input, so `twopalm generate | twopalm batch` plans what it generates.
    tasks: Option<PathBuf>,
    /// The results file (JSON Lines); appended to, and read to resume (with --shard K/N,
    /// `.K-of-N` goes before its extension). Without it the result lines go to standard
    /// output, and a batch cut short starts again from its first task.
    #[arg(short, long)]
    out: Option<PathBuf>,
    /// Which shard to run, K/N with 1 ≤ K ≤ N.
    #[arg(long, default_value = "1/1")]
    shard: Shard,
    /// Worker threads [default: one per core].
    #[arg(long, value_parser = parse::threads())]
    threads: Option<usize>,
    #[command(flatten)]
    strategy: StrategyArgs,
    #[command(flatten)]
    planner: PlannerArgs,
    /// Execute each checked plan in N perturbed worlds in each engine of --engine, as
    /// `twopalm verify --seed 1 --trials N` does with its default perturbations, and write
    /// the success counts in its result line: `successes` is the engine where fewest
    /// succeeded, `engine_successes` each engine's (0: do not execute).
    #[arg(long, default_value_t = 0, value_name = "N")]
    verify: usize,
    /// The physics engines that --verify runs.
    #[arg(long, value_enum, default_value = "both")]
    engine: EngineArg,
}

/// The command line's planner: the flags' options, margins and judges, and `--verify`.
struct CliPlanner<'a> {
    args: &'a BatchArgs,
}

impl TaskPlanner for CliPlanner<'_> {
    fn prepare(&self, mut task: Task) -> Result<Task, TaskError> {
        self.args.planner.apply_margins(&mut task)?;
        Ok(task)
    }

    /// As `twopalm plan` plans with the same flags: a funnel that executes first where
    /// `--strategy` tries one, else the certified search.
    fn plan(&self, task: &Task) -> Result<Planned, NoPlan> {
        let (strategy, planner) = (&self.args.strategy, &self.args.planner);
        if strategy.funnel_first(planner, task) {
            match find_funnel(task, planner, &mut || {}) {
                Ok(judged) => return Ok(Planned::Funnel(Box::new(judged.funnel.plan))),
                Err(why) if strategy.funnel_only() => return Err(NoPlan::NoFunnel(why)),
                Err(_) => {}
            }
        }
        let options = planner.options();
        let found = planner.with_judge(task, |judge| plan_judged(task, &options, judge))?;
        Ok(Planned::Search(found))
    }

    fn execute(&self, _task: &Task, file: &PlanFile) -> Option<Result<Executed, String>> {
        if self.args.verify == 0 {
            return None;
        }
        let mut successes = std::collections::BTreeMap::new();
        for &engine_kind in self.args.engine.kinds() {
            let options = ExecuteOptions {
                engine_kind,
                ..ExecuteOptions::default()
            };
            let study = monte_carlo(
                file,
                &PerturbationModel::default(),
                self.args.verify,
                VERIFY_SEED,
                &options,
                &|| {},
            );
            match study {
                Ok(s) => successes.insert(engine_kind.name().to_string(), s.successes),
                Err(e) => return Some(Err(e.to_string())),
            };
        }
        Some(Ok(Executed {
            trials: self.args.verify,
            successes,
        }))
    }
}

/// Why `batch` failed.
#[derive(Debug, thiserror::Error)]
pub(crate) enum BatchError {
    /// The input could not be read.
    #[error("{0}")]
    Input(#[from] twopalm::task::TaskError),
    /// The output could not be read or written.
    #[error("{}: {source}", .path.display())]
    Output {
        /// Which file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A planner option is out of range.
    #[error("{0}")]
    Option(String),
    /// The thread pool could not start.
    #[error("cannot start {0} threads: {1}")]
    Threads(usize, rayon::ThreadPoolBuildError),
}

/// Every failure of `batch` exits 1: a task without a plan is a result line, not a failure.
impl super::common::CommandError for BatchError {}

impl BatchArgs {
    /// Plans the shard's tasks not yet in the output, appending their results, and prints a
    /// summary on stderr.
    pub(crate) fn run(&self) -> Result<(), BatchError> {
        // A flag out of range is refused before any task runs, naming the flag, rather
        // than making every line invalid.
        self.planner.margins(&Margins::default())?;
        self.planner
            .options()
            .validate()
            .map_err(|e| BatchError::Option(e.to_string()))?;
        let input = match self.tasks.as_deref() {
            Some(path) if path != Path::new("-") => read_file(path)?,
            _ => std::io::read_to_string(std::io::stdin()).map_err(|source| TaskError::Io {
                path: "standard input".into(),
                source,
            })?,
        };
        let out = self.out.as_deref().map(|base| self.shard.output_path(base));
        let io = |source| BatchError::Output {
            path: out.clone().unwrap_or_else(|| "standard output".into()),
            source,
        };
        let (done, mut sink): (_, Box<dyn Write + Send>) = match &out {
            Some(out) => {
                if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
                    std::fs::create_dir_all(dir).map_err(io)?;
                }
                let (done, file) = resume(out).map_err(io)?;
                (done, Box::new(file))
            }
            None => (BTreeSet::new(), Box::new(std::io::stdout())),
        };
        let mut pool = rayon::ThreadPoolBuilder::new();
        if let Some(n) = self.threads {
            pool = pool.num_threads(n);
        }
        let pool = pool
            .build()
            .map_err(|e| BatchError::Threads(self.threads.unwrap_or(0), e))?;
        let total = input
            .lines()
            .enumerate()
            .filter(|(i, t)| self.shard.takes(i + 1) && !t.trim().is_empty())
            .count();
        let bar = progress(
            Some(total as u64),
            "{bar:40} {pos}/{len} tasks, {per_sec}, eta {eta}",
        );
        let summary = pool
            .install(|| {
                run_batch(
                    &input,
                    &done,
                    &mut *sink,
                    self.shard,
                    &CliPlanner { args: self },
                    &|_| bar.inc(1),
                )
            })
            .map_err(io)?;
        bar.finish_and_clear();
        eprintln!(
            "{}: {} tasks in shard {}/{}, {} already done; this run: {} plans ({} failed the \
             checker), {} without a plan, {} invalid lines, in {:.1} s \
             ({:.1} tasks/s on {} threads){}",
            out.as_deref()
                .map_or("standard output".into(), |p| p.display().to_string()),
            summary.in_shard,
            self.shard.index,
            self.shard.count,
            summary.skipped,
            summary.plans,
            summary.unchecked,
            summary.no_plans,
            summary.invalid,
            summary.seconds,
            summary.tasks_per_second(),
            pool.current_num_threads(),
            if self.verify > 0 {
                format!(
                    "; {} plans executed, {} of {} trials succeeded",
                    summary.executed, summary.successes, summary.trials
                )
            } else {
                String::new()
            }
        );
        Ok(())
    }
}
