//! `twopalm batch` and `twopalm generate`: many tasks planned in parallel, resumably and
//! sharded, and reproducible random tasks to feed them.

use std::path::{Path, PathBuf};

use twopalm::batch::{generate_tasks, run_batch, Shard};
use twopalm::search::PlanOptions;
use twopalm::task::read_file;

/// What `batch` was asked for.
pub(crate) struct Request {
    pub(crate) tasks: PathBuf,
    pub(crate) out: PathBuf,
    pub(crate) shard: Shard,
    pub(crate) threads: Option<usize>,
    pub(crate) options: PlanOptions,
}

/// Why `batch` failed.
#[derive(Debug, thiserror::Error)]
pub(crate) enum Failure {
    /// The input could not be read.
    #[error("{0}")]
    Input(#[from] twopalm::task::TaskError),
    /// The output could not be read or written.
    #[error("{}: {source}", .path.display())]
    Output {
        path: PathBuf,
        source: std::io::Error,
    },
    /// The thread pool could not start.
    #[error("cannot start {0} threads: {1}")]
    Threads(usize, rayon::ThreadPoolBuildError),
}

pub(crate) fn run(req: &Request) -> Result<(), Failure> {
    let input = read_file(&req.tasks)?;
    let out = req.shard.output_path(&req.out);
    let io = |source| Failure::Output {
        path: out.clone(),
        source,
    };
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(io)?;
    }
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(n) = req.threads {
        pool = pool.num_threads(n);
    }
    let pool = pool
        .build()
        .map_err(|e| Failure::Threads(req.threads.unwrap_or(0), e))?;
    let total = input
        .lines()
        .enumerate()
        .filter(|(i, t)| req.shard.takes(i + 1) && !t.trim().is_empty())
        .count();
    let bar = super::progress(
        Some(total as u64),
        "{bar:40} {pos}/{len} tasks, {per_sec}, eta {eta}",
    );
    let summary = pool
        .install(|| run_batch(&input, &out, req.shard, &req.options, &|_| bar.inc(1)))
        .map_err(io)?;
    bar.finish_and_clear();
    eprintln!(
        "{}: {} tasks in shard {}/{}, {} already done; this run: {} plans ({} failed the \
         checker), {} without a plan, {} unsupported, {} invalid lines, in {:.1} s \
         ({:.1} tasks/s on {} threads)",
        out.display(),
        summary.in_shard,
        req.shard.index,
        req.shard.count,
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

/// `twopalm generate`: writes `count` tasks from `seed`, to `out` or stdout.
pub(crate) fn generate(
    count: usize,
    seed: u64,
    out: Option<&Path>,
) -> Result<(), super::WriteError> {
    let mut text = generate_tasks(count, seed).join("\n");
    text.push('\n');
    match out {
        Some(path) => super::write_output(path, &text),
        None => {
            super::emit(&text);
            Ok(())
        }
    }
}
