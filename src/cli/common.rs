//! What several commands share: the plan file input, the kernel choice, writing output files
//! and stdout, the progress display and the `--verbose` logs.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

use indicatif::{ProgressBar, ProgressStyle};
use twopalm::algebra::KernelChoice;
use twopalm::plan::PlanFile;
use twopalm::task::TaskError;

/// A plan file to read, re-checked against the task it echoes unless asked otherwise: every
/// stage that executes or compiles a plan file reads it through this.
#[derive(Debug, clap::Args)]
pub(crate) struct PlanInput {
    /// The plan file (from `twopalm plan`).
    pub(crate) plan: PathBuf,
    /// Use the plan without first re-checking it against its task (re-certifying every step
    /// from the file's exact data and comparing its trajectory with the one the steps give):
    /// for hand-made trajectories that no planner certified.
    #[arg(long)]
    pub(crate) unchecked: bool,
}

impl PlanInput {
    /// The plan file, validated, and re-checked unless `--unchecked`.
    /// A funnel plan (`twopalm funnel`) is checked by building it again.
    pub(crate) fn load(&self) -> Result<PlanFile, TaskError> {
        let file = PlanFile::load(&self.plan)?;
        if !self.unchecked {
            match file.funnel {
                Some(_) => drop(twopalm::funnel::check_file(&file)?),
                None => drop(file.check()?),
            }
        }
        Ok(file)
    }
}

/// Which kernel decides the predicates, on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub(crate) enum KernelArg {
    /// Exact: certified f64 filters with exact rational fallback.
    Exact,
    /// Plain f64, as a numeric planner would.
    F64,
}

impl From<KernelArg> for KernelChoice {
    fn from(k: KernelArg) -> KernelChoice {
        match k {
            KernelArg::Exact => KernelChoice::Exact,
            KernelArg::F64 => KernelChoice::F64,
        }
    }
}

/// An output file that could not be written.
#[derive(Debug, thiserror::Error)]
#[error("cannot write {}: {source}", .path.display())]
pub(crate) struct WriteError {
    /// Where.
    path: PathBuf,
    /// Why.
    source: std::io::Error,
}

/// Writes an output file, creating its folder if needed.
pub(crate) fn write_output(path: &Path, text: &str) -> Result<(), WriteError> {
    let fail = |source| WriteError {
        path: path.to_path_buf(),
        source,
    };
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(fail)?;
    }
    std::fs::write(path, text).map_err(fail)
}

/// The path beside `file` with the same name and another suffix: `figure3.plan.json` gives
/// `figure3.SUFFIX`.
pub(crate) fn beside(file: &Path, suffix: &str) -> PathBuf {
    let stem = file
        .file_name()
        .and_then(|n| n.to_str())
        .map(|n| n.trim_end_matches(".json").trim_end_matches(".plan"))
        .unwrap_or("plan");
    file.with_file_name(format!("{stem}.{suffix}"))
}

/// Writes command output to stdout. A closed pipe (`twopalm … | head`) ends the output quietly
/// instead of panicking the way `print!` does.
pub(crate) fn emit(text: &str) {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    if let Err(e) = out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        if e.kind() != std::io::ErrorKind::BrokenPipe {
            eprintln!("error: cannot write the output: {e}");
            std::process::exit(1);
        }
    }
}

/// Whether `--verbose` logs go to stderr, where a progress bar would garble them.
static LOGGING: AtomicBool = AtomicBool::new(false);

/// Turns on the `tracing` logs of the library's modules at the level `-v` asks for.
pub(crate) fn start_logging(verbose: u8) {
    use tracing_subscriber::prelude::*;
    let level = match verbose {
        0 => return,
        1 => tracing::Level::DEBUG,
        _ => tracing::Level::TRACE,
    };
    LOGGING.store(true, Ordering::Relaxed);
    tracing_subscriber::registry()
        .with(
            tracing_subscriber::fmt::layer()
                .with_writer(std::io::stderr)
                .with_ansi(std::io::stderr().is_terminal()),
        )
        .with(tracing_subscriber::filter::Targets::new().with_target("twopalm", level))
        .init();
}

/// A progress indicator on stderr for long work, `len` steps long (or a spinner without
/// one): drawn only when stderr is a terminal (quiet when piped or redirected) and not under
/// `--verbose`, whose logs it would garble. `template` is indicatif's.
pub(crate) fn progress(len: Option<u64>, template: &str) -> ProgressBar {
    if LOGGING.load(Ordering::Relaxed) || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = match len {
        Some(n) => ProgressBar::new(n),
        None => ProgressBar::new_spinner(),
    };
    bar.set_style(
        ProgressStyle::with_template(template).unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    if len.is_none() {
        bar.enable_steady_tick(std::time::Duration::from_millis(120));
    }
    bar
}

/// A command's error, and the exit code it ends the process with.
pub(crate) trait CommandError: std::fmt::Display {
    /// 1 by default: the input is bad or the work failed. An error that is an answer of "no"
    /// says 3, since the work was done and the input was good; `plan` says 4 for a plan of the
    /// f64 kernel that the exact checker refuses.
    fn exit_code(&self) -> u8 {
        1
    }
}

/// A bad task, scene or plan file: exit 1.
impl CommandError for twopalm::task::TaskError {}

/// Any failure of the commands that report errors of many kinds: all exit 1.
impl CommandError for Box<dyn std::error::Error> {}
