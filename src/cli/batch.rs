//! `twopalm batch`: many tasks planned in parallel, resumably and sharded.

use std::path::PathBuf;

use twopalm::batch::{run_batch, Shard};
use twopalm::search::PlanOptions;
use twopalm::task::read_file;

use super::common::progress;
use super::parse;

/// The flags of `twopalm batch`.
#[derive(Debug, clap::Args)]
pub(crate) struct BatchArgs {
    /// The tasks, one JSON task per line (see `twopalm generate`).
    tasks: PathBuf,
    /// The results file (JSON Lines); appended to, and read to resume.
    #[arg(short, long)]
    out: PathBuf,
    /// Which shard to run, K/N with 1 ≤ K ≤ N.
    #[arg(long, default_value = "1/1")]
    shard: Shard,
    /// Worker threads [default: one per core].
    #[arg(long, value_parser = parse::threads())]
    threads: Option<usize>,
    /// The planner's budget per task, in configurations expanded.
    #[arg(long, default_value_t = PlanOptions::default().max_expansions)]
    max_expansions: usize,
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
        let options = PlanOptions {
            max_expansions: self.max_expansions,
            ..PlanOptions::default()
        };
        let input = read_file(&self.tasks)?;
        let out = self.shard.output_path(&self.out);
        let io = |source| BatchError::Output {
            path: out.clone(),
            source,
        };
        if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(io)?;
        }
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
            .install(|| run_batch(&input, &out, self.shard, &options, &|_| bar.inc(1)))
            .map_err(io)?;
        bar.finish_and_clear();
        eprintln!(
            "{}: {} tasks in shard {}/{}, {} already done; this run: {} plans ({} failed the \
             checker), {} without a plan, {} unsupported, {} invalid lines, in {:.1} s \
             ({:.1} tasks/s on {} threads)",
            out.display(),
            summary.in_shard,
            self.shard.index,
            self.shard.count,
            summary.skipped,
            summary.plans,
            summary.unchecked,
            summary.no_plans,
            summary.unsupported,
            summary.invalid,
            summary.seconds,
            summary.tasks_per_second(),
            pool.current_num_threads(),
        );
        Ok(())
    }
}
