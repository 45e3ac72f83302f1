//! Batch planning: many tasks, in parallel, resumable and sharded.
//!
//! A batch input is a JSON Lines file: one task (the task file format, on one line) per line.
//! [`run_batch`] plans every task of its shard on all threads and appends one
//! [`BatchResult`] line per task to the output as soon as that task is done, so an output
//! is valid however the run ends. Run again, it skips the tasks its output already holds:
//! a killed batch resumes where it stopped.
//!
//! A [`Shard`] `K/N` takes every N-th line, starting at line K, and writes its own output
//! file ([`Shard::output_path`]). So the same command runs as a cluster array job, one shard
//! per job, with nothing of ours to distribute the work:
//!
//! ```sh
//! twopalm batch tasks.jsonl -o results.jsonl --shard "$SLURM_ARRAY_TASK_ID/100"
//! ```
//!
//! What planning a task means is the caller's [`TaskPlanner`]: [`PlanOptions`] alone plans
//! with the certified search and no step judge, and the command line brings the funnel
//! planner, its simulation and device judges and, with `--verify`, a perturbed execution of
//! each checked plan in each engine, whose success counts the result line records. A search
//! plan is checked by the certificate checker, a funnel plan by building it again from its
//! file ([`crate::funnel::check_file`]). [`NoPlanClass`] sorts the answers of no plan for coverage tables.
//!
//! [`generate_tasks`] makes reproducible random tasks to feed it.

use std::collections::{BTreeMap, BTreeSet};
use std::fs::{File, OpenOptions};
use std::io::{self, BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::str::FromStr;
use std::sync::Mutex;
use std::time::Instant;

use num_bigint::BigInt;
use num_rational::BigRational;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::plan::{check_plan, Plan, PlanFile};
use crate::search::{plan, Limit, PlanError, PlanOptions};
use crate::task::{Part, Task, TaskError};

/// One shard of a batch: lines `K, K + N, K + 2N, …` (counting lines from 1), `K` in `1..=N`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// K, from 1.
    pub index: usize,
    /// N, at least 1.
    pub count: usize,
}

impl Shard {
    /// The whole batch, as one shard.
    pub const ALL: Shard = Shard { index: 1, count: 1 };

    /// Whether this shard takes input line `line` (counting from 1).
    pub fn takes(&self, line: usize) -> bool {
        (line - 1) % self.count == self.index - 1
    }

    /// Where this shard writes: `base` itself for the whole batch, else `base` with
    /// `.K-of-N` before its extension (`results.jsonl` becomes `results.3-of-10.jsonl`).
    ///
    /// ```
    /// use std::path::Path;
    /// use twopalm::batch::Shard;
    /// let shard: Shard = "3/10".parse().unwrap();
    /// assert_eq!(shard.output_path(Path::new("out/results.jsonl")), Path::new("out/results.3-of-10.jsonl"));
    /// ```
    pub fn output_path(&self, base: &Path) -> PathBuf {
        if self.count == 1 {
            return base.to_path_buf();
        }
        let stem = base.file_stem().unwrap_or_default().to_string_lossy();
        let name = match base.extension() {
            Some(ext) => format!(
                "{stem}.{}-of-{}.{}",
                self.index,
                self.count,
                ext.to_string_lossy()
            ),
            None => format!("{stem}.{}-of-{}", self.index, self.count),
        };
        base.with_file_name(name)
    }
}

impl FromStr for Shard {
    type Err = String;

    /// Reads `K/N`, with `1 <= K <= N`.
    fn from_str(s: &str) -> Result<Shard, String> {
        let (k, n) = s
            .split_once('/')
            .ok_or_else(|| format!("a shard is K/N, for example 3/10, got {s:?}"))?;
        let parse = |t: &str, what: &str| {
            t.trim()
                .parse::<usize>()
                .map_err(|_| format!("the shard's {what} must be a whole number, got {t:?}"))
        };
        let (index, count) = (parse(k, "K")?, parse(n, "N")?);
        if count == 0 || index == 0 || index > count {
            return Err(format!(
                "a shard K/N needs 1 <= K <= N, got {index}/{count}"
            ));
        }
        Ok(Shard { index, count })
    }
}

/// What became of one task.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// A plan was found; see [`BatchResult::checked`].
    Plan,
    /// The planner answered that there is no plan, with a reason.
    NoPlan,
    /// The line is not a valid task.
    Invalid,
}

/// Why a [`TaskPlanner`] found no plan.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum NoPlan {
    /// The certified search's answer.
    #[error(transparent)]
    Search(#[from] PlanError),
    /// Asked for a funnel plan alone, there is none; why.
    #[error("no funnel plan: {0}")]
    NoFunnel(String),
}

/// Why a task has no plan, in classes a coverage table counts: the variants of
/// [`PlanError`] with the search's end split by what stopped it, and no funnel.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NoPlanClass {
    /// The search explored every configuration its motions reach and none leads to a release.
    SearchExhausted,
    /// The search used up its expansion budget (`--max-expansions`).
    ExpansionBudget,
    /// The search stopped at its wall-clock budget (`--time-budget-s`).
    TimeBudget,
    /// The search stopped at its memory budget (`--memory-budget-mb`).
    MemoryBudget,
    /// No palm 2 angle catches the part after the TILT.
    NoCatch,
    /// Tilting palm 1 tips the part instead of sliding it.
    TiltDoesNotSlide,
    /// The start edge is longer than palm 1 can hold flush.
    StartEdgeTooLong,
    /// The part does not rest on its start edge.
    StartUnstable,
    /// No PUSH gets the part off the table.
    NoPush,
    /// A planner option is out of range.
    BadOption,
    /// A motion could not be examined at all.
    Motion,
    /// Asked for a funnel plan alone, none executes.
    NoFunnel,
}

impl NoPlanClass {
    /// The class of a planner's answer of no plan.
    pub fn of(error: &NoPlan) -> NoPlanClass {
        let error = match error {
            NoPlan::Search(e) => e,
            NoPlan::NoFunnel(_) => return NoPlanClass::NoFunnel,
        };
        match error {
            PlanError::NotFound {
                exhausted: true, ..
            } => NoPlanClass::SearchExhausted,
            PlanError::NotFound { .. } => NoPlanClass::ExpansionBudget,
            PlanError::OverBudget {
                limit: Limit::Time { .. },
                ..
            } => NoPlanClass::TimeBudget,
            PlanError::OverBudget { .. } => NoPlanClass::MemoryBudget,
            PlanError::NoCatch(_) => NoPlanClass::NoCatch,
            PlanError::TiltDoesNotSlide { .. } => NoPlanClass::TiltDoesNotSlide,
            PlanError::StartEdgeTooLong { .. } => NoPlanClass::StartEdgeTooLong,
            PlanError::StartUnstable(_) => NoPlanClass::StartUnstable,
            PlanError::NoPush(_) => NoPlanClass::NoPush,
            PlanError::BadOption { .. } => NoPlanClass::BadOption,
            PlanError::Motion(_) => NoPlanClass::Motion,
        }
    }
}

/// Which planner made a plan.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PlanKind {
    /// The certified search: every step carries its certificate.
    Search,
    /// The funnel planner: a tumble judged in the engines, then an exactly confirmed cradle.
    Funnel,
}

/// A plan a [`TaskPlanner`] found.
#[derive(Clone, Debug)]
pub enum Planned {
    /// The certified search's plan.
    Search(Plan),
    /// A funnel plan, whose steps carry no certificates (boxed: a plan file is large).
    Funnel(Box<PlanFile>),
}

impl Planned {
    /// Which planner made it.
    pub fn kind(&self) -> PlanKind {
        match self {
            Planned::Search(_) => PlanKind::Search,
            Planned::Funnel(_) => PlanKind::Funnel,
        }
    }

    /// The primitives in order (`TILT REGRIP … RELEASE`, or `TUMBLE … RELEASE`).
    pub fn step_names(&self) -> Vec<String> {
        match self {
            Planned::Search(p) => p.steps.iter().map(|s| s.name().to_string()).collect(),
            Planned::Funnel(f) => f.steps.iter().map(|s| s.kind.clone()).collect(),
        }
    }

    /// Checks the plan as `twopalm check` would: a search plan's every step by the
    /// certificate checker, a funnel plan by building it again from its file's task and
    /// corner (which checks the clearance its steps' controllers promise at every sample).
    /// On success, the plan file to execute.
    pub fn check(self, task: &Task) -> Result<PlanFile, String> {
        match self {
            Planned::Search(p) => {
                check_plan(task, &p).map_err(|e| e.to_string())?;
                PlanFile::new(task, &p).map_err(|e| e.to_string())
            }
            Planned::Funnel(f) => {
                crate::funnel::check_file(&f).map_err(|e| e.to_string())?;
                Ok(*f)
            }
        }
    }
}

/// One output line: a task's result.
///
/// The fields a batch run adds beside the plan (`planner`, `no_plan_class`, `trials`,
/// `successes`, `engine_successes`, `execution_error`) are absent from the JSON when empty,
/// and read as empty from older outputs, so a batch resumes on a file written before they
/// existed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BatchResult {
    /// The input line, counting from 1: the key a resumed batch skips by.
    pub line: usize,
    /// The task's name, when the line is a task.
    pub name: Option<String>,
    /// What became of it.
    pub outcome: Outcome,
    /// Which planner made the plan, for a plan.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub planner: Option<PlanKind>,
    /// The plan's primitives in order (`TILT REGRIP … RELEASE`), for a plan.
    pub steps: Option<Vec<String>>,
    /// Whether the plan passed its check ([`Planned::check`]).
    pub checked: Option<bool>,
    /// Why there is no plan, why the line is invalid, or why the check failed.
    pub reason: Option<String>,
    /// For `no_plan`: the class of the reason.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub no_plan_class: Option<NoPlanClass>,
    /// For a checked plan the batch executed ([`TaskPlanner::execute`]): how many perturbed
    /// trials ran in each engine.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trials: Option<usize>,
    /// Of `trials`, how many ended with the part on its goal edge in the engine where
    /// fewest did: a plan executes well only if it does in every engine.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub successes: Option<usize>,
    /// The successes in each engine, by the engine's name.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub engine_successes: Option<BTreeMap<String, usize>>,
    /// Why a plan the batch meant to execute could not be executed at all.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub execution_error: Option<String>,
    /// Wall time to read, plan, check and execute the task, ms.
    pub millis: f64,
}

/// A perturbed execution study of one plan in one or more engines: how many trials ran in
/// each and how many succeeded.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Executed {
    /// Trials run in each engine.
    pub trials: usize,
    /// Trials that ended with the part on its goal edge, by engine name.
    pub successes: BTreeMap<String, usize>,
}

impl Executed {
    /// The successes in the engine where fewest trials succeeded (0 with no engine).
    pub fn fewest(&self) -> usize {
        self.successes.values().copied().min().unwrap_or(0)
    }
}

/// How a batch plans each task and what it does with the plans: the caller chooses the
/// planner's options, its step judge and any executor, so that this module needs neither a
/// simulator nor a device.
pub trait TaskPlanner: Sync {
    /// The task as it is to be planned (for example with the command line's margins), or
    /// why it cannot be: the line is then `invalid`.
    fn prepare(&self, task: Task) -> Result<Task, TaskError> {
        Ok(task)
    }

    /// Plans the task.
    fn plan(&self, task: &Task) -> Result<Planned, NoPlan>;

    /// Executes a plan that passed its check: `None` when this batch does not execute plans,
    /// else the study or why the plan could not run.
    fn execute(&self, _task: &Task, _plan: &PlanFile) -> Option<Result<Executed, String>> {
        None
    }
}

/// The certified search alone, with these options, no step judge and no execution.
impl TaskPlanner for PlanOptions {
    fn plan(&self, task: &Task) -> Result<Planned, NoPlan> {
        Ok(Planned::Search(plan(task, self)?))
    }
}

/// Plans one input line.
///
/// ```
/// use twopalm::batch::{plan_line, NoPlanClass, Outcome};
/// use twopalm::search::PlanOptions;
/// // Resting on its hypotenuse, of irrational length, the triangle lies at an orientation of
/// // irrational tan-half; the search explores all it reaches from there.
/// let line = r#"{"name": "wedge", "part": {"vertices_mm": [[0, 0], [50, 0], [0, 20]]},
///     "friction": {"palm1": 0.5, "palm2": 0.5}, "start_edge": 1, "goal_edge": 0}"#;
/// let r = plan_line(1, line, &PlanOptions::default());
/// assert_eq!(r.name.as_deref(), Some("wedge"));
/// assert_eq!((r.outcome, r.no_plan_class), (Outcome::NoPlan, Some(NoPlanClass::SearchExhausted)));
/// assert_eq!(r.trials, None);
/// ```
pub fn plan_line(line: usize, text: &str, planner: &dyn TaskPlanner) -> BatchResult {
    let start = Instant::now();
    let mut result = BatchResult {
        line,
        name: None,
        outcome: Outcome::Invalid,
        planner: None,
        steps: None,
        checked: None,
        reason: None,
        no_plan_class: None,
        trials: None,
        successes: None,
        engine_successes: None,
        execution_error: None,
        millis: 0.0,
    };
    match Task::from_json(text, &format!("line {line}")).and_then(|t| {
        result.name = Some(t.name.clone());
        planner.prepare(t)
    }) {
        Err(e) => result.reason = Some(e.to_string()),
        Ok(task) => match planner.plan(&task) {
            Ok(p) => {
                result.outcome = Outcome::Plan;
                result.planner = Some(p.kind());
                result.steps = Some(p.step_names());
                let check = p.check(&task);
                result.checked = Some(check.is_ok());
                match check {
                    Err(e) => result.reason = Some(e),
                    // Only a checked plan is worth executing.
                    Ok(file) => match planner.execute(&task, &file) {
                        None => {}
                        Some(Ok(study)) => {
                            result.trials = Some(study.trials);
                            result.successes = Some(study.fewest());
                            result.engine_successes = Some(study.successes);
                        }
                        Some(Err(e)) => result.execution_error = Some(e),
                    },
                }
            }
            Err(e) => {
                result.outcome = Outcome::NoPlan;
                result.no_plan_class = Some(NoPlanClass::of(&e));
                result.reason = Some(e.to_string());
            }
        },
    }
    result.millis = start.elapsed().as_secs_f64() * 1e3;
    result
}

/// Opens `output` to resume a batch: the input lines a previous run already wrote there, and
/// the file, open for appending. A last line cut short (the run was killed while writing it)
/// is removed from the file, so that task runs again.
pub fn resume(output: &Path) -> io::Result<(BTreeSet<usize>, File)> {
    let done = done_lines(output)?;
    let file = OpenOptions::new().create(true).append(true).open(output)?;
    Ok((done, file))
}

/// The input lines a previous run already wrote to `output`, the last line cut short removed
/// ([`resume`]).
fn done_lines(output: &Path) -> io::Result<BTreeSet<usize>> {
    let mut done = BTreeSet::new();
    let file = match File::open(output) {
        Ok(f) => f,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(done),
        Err(e) => return Err(e),
    };
    let mut kept = 0u64;
    let mut cut = false;
    for line in BufReader::new(file).split(b'\n') {
        let line = line?;
        match serde_json::from_slice::<BatchResult>(&line) {
            Ok(r) => {
                done.insert(r.line);
                kept += line.len() as u64 + 1;
            }
            Err(_) => {
                cut = true;
                break;
            }
        }
    }
    if cut {
        OpenOptions::new().write(true).open(output)?.set_len(kept)?;
    }
    Ok(done)
}

/// What a batch run did.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct BatchSummary {
    /// Lines in this shard.
    pub in_shard: usize,
    /// Of those, already in the output and skipped.
    pub skipped: usize,
    /// Planned in this run, by outcome.
    pub plans: usize,
    /// See `plans`.
    pub no_plans: usize,
    /// See `plans`.
    pub invalid: usize,
    /// Plans that failed the certificate checker (a bug if ever non-zero).
    pub unchecked: usize,
    /// Plans executed in perturbed trials ([`TaskPlanner::execute`]).
    pub executed: usize,
    /// Their trials, in all engines.
    pub trials: usize,
    /// Of those, the trials that succeeded.
    pub successes: usize,
    /// Wall time of this run, s.
    pub seconds: f64,
}

impl BatchSummary {
    /// Tasks planned per second of wall time in this run.
    pub fn tasks_per_second(&self) -> f64 {
        let n = self.plans + self.no_plans + self.invalid;
        n as f64 / self.seconds.max(1e-9)
    }
}

/// Plans every task of `shard` in `input` (JSON Lines; blank lines are skipped) whose line is
/// not in `done` with `planner`, in parallel on the current rayon pool, writing each result
/// to `sink` as one line, flushed, as soon as it is done: to resume, `done` and `sink` come
/// from [`resume`]. `on_done` is called after each (for progress). Returns what it did;
/// errors only when the sink cannot be written.
pub fn run_batch(
    input: &str,
    done: &BTreeSet<usize>,
    sink: &mut (dyn Write + Send),
    shard: Shard,
    planner: &dyn TaskPlanner,
    on_done: &(dyn Fn(&BatchResult) + Sync),
) -> io::Result<BatchSummary> {
    let start = Instant::now();
    let mine: Vec<(usize, &str)> = input
        .lines()
        .enumerate()
        .map(|(i, t)| (i + 1, t))
        .filter(|&(n, t)| shard.takes(n) && !t.trim().is_empty())
        .collect();
    let pending: Vec<(usize, &str)> = mine
        .iter()
        .copied()
        .filter(|(n, _)| !done.contains(n))
        .collect();
    let sink = Mutex::new((sink, BatchSummary::default()));
    pending.par_iter().try_for_each(|&(n, text)| {
        let result = plan_line(n, text, planner);
        let mut json = serde_json::to_string(&result).expect("a result serialises");
        json.push('\n');
        let mut guard = sink.lock().unwrap_or_else(|e| e.into_inner());
        let (out, summary) = &mut *guard;
        // One write per line, flushed: a kill leaves whole lines, or one cut short.
        out.write_all(json.as_bytes())?;
        out.flush()?;
        match result.outcome {
            Outcome::Plan => {
                summary.plans += 1;
                summary.unchecked += usize::from(result.checked != Some(true));
                if let (Some(trials), Some(by_engine)) = (result.trials, &result.engine_successes) {
                    summary.executed += 1;
                    summary.trials += trials * by_engine.len();
                    summary.successes += by_engine.values().sum::<usize>();
                }
            }
            Outcome::NoPlan => summary.no_plans += 1,
            Outcome::Invalid => summary.invalid += 1,
        }
        drop(guard);
        on_done(&result);
        Ok::<(), io::Error>(())
    })?;
    let (_, mut summary) = sink.into_inner().unwrap_or_else(|e| e.into_inner());
    summary.in_shard = mine.len();
    summary.skipped = mine.len() - pending.len();
    summary.seconds = start.elapsed().as_secs_f64();
    Ok(summary)
}

/// A random convex polygon of `n` vertices (n ≥ 3), in units of `1/unit_per_mm` mm, and
/// the index of its horizontal base edge: the base from `(-rx, 0)` to `(rx, 0)` (rx 10 to
/// 45 mm) under `n − 2` vertices on a half-ellipse of height 5 to 45 mm, counter-clockwise
/// from a random vertex. Rounding can leave it non-convex; [`Part::from_vertices`] tells.
pub fn random_polygon(rng: &mut ChaCha8Rng, n: usize, unit_per_mm: i64) -> (Vec<[i64; 2]>, usize) {
    let rx = rng.random_range(10..=45i64) * unit_per_mm;
    let ry = rng.random_range(5..=45i64) as f64 * unit_per_mm as f64;
    let mut angles: Vec<f64> = (2..n)
        .map(|_| rng.random_range(0.05..std::f64::consts::PI - 0.05))
        .collect();
    angles.sort_by(f64::total_cmp);
    let mut vertices = vec![[-rx, 0], [rx, 0]];
    vertices.extend(angles.iter().map(|a| {
        [
            (rx as f64 * a.cos()).round() as i64,
            (ry * a.sin()).round() as i64,
        ]
    }));
    let first = rng.random_range(0..n);
    vertices.rotate_left(first);
    (vertices, (n - first) % n)
}

/// A regular `n`-gon of circumradius `radius_mm` (n ≥ 3), in units of `1/unit_per_mm` mm,
/// rounded symmetrically so that edge 0, at the bottom, is exactly horizontal.
pub fn regular_polygon(n: usize, radius_mm: f64, unit_per_mm: i64) -> Vec<[i64; 2]> {
    let r = radius_mm * unit_per_mm as f64;
    (0..n)
        .map(|k| {
            // Vertex k at angle t − 90°: vertices 0 and 1, at t = ∓180°/n, round to mirror
            // images, since f64 cos is even and sin odd.
            let t = std::f64::consts::PI * (2.0 * k as f64 - 1.0) / n as f64;
            [(r * t.sin()).round() as i64, (-r * t.cos()).round() as i64]
        })
        .collect()
}

/// The exact vertices of a polygon given in units of `1/unit_per_mm` mm.
pub fn exact_vertices(vertices: &[[i64; 2]], unit_per_mm: i64) -> Vec<crate::task::Point> {
    vertices
        .iter()
        .map(|v| v.map(|c| BigRational::new(BigInt::from(c), BigInt::from(unit_per_mm))))
        .collect()
}

/// A task as one line of JSON, from vertices in units of `1/unit_per_mm` mm.
pub fn task_line(
    name: &str,
    vertices: &[[i64; 2]],
    unit_per_mm: i64,
    mu: [&str; 2],
    start: usize,
    goal: usize,
) -> String {
    let exact = exact_vertices(vertices, unit_per_mm);
    let decimal = |c: &BigRational| {
        // Units are powers of ten, so every coordinate is a finite decimal.
        let digits = unit_per_mm.to_string().len() - 1;
        let scaled = c * BigRational::from_integer(BigInt::from(unit_per_mm));
        let v = scaled.to_integer();
        let sign = if v < BigInt::from(0) { "-" } else { "" };
        let v = num_traits::Signed::abs(&v);
        let unit = BigInt::from(unit_per_mm);
        if digits == 0 {
            format!("{sign}{v}")
        } else {
            format!(
                "{sign}{}.{:0>digits$}",
                &v / &unit,
                (&v % &unit).to_string()
            )
        }
    };
    let points: Vec<String> = exact
        .iter()
        .map(|[x, y]| format!("[{}, {}]", decimal(x), decimal(y)))
        .collect();
    format!(
        r#"{{"name": "{name}", "part": {{"vertices_mm": [{}]}}, "friction": {{"palm1": {}, "palm2": {}}}, "start_edge": {start}, "goal_edge": {goal}}}"#,
        points.join(", "),
        mu[0],
        mu[1]
    )
}

/// `count` reproducible random tasks (the same `seed`, the same tasks), one JSON line each.
///
/// Each part is a [`random_polygon`] of 3 to 8 integer vertices; its horizontal base is the
/// start edge (so the part rests on it at a rational orientation, which the TILT's catch
/// needs). Its centre of mass is the centroid; the friction coefficients are between 0.20
/// and 0.95 at each palm; the goal is a random other stable edge.
pub fn generate_tasks(count: usize, seed: u64) -> Vec<String> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut tasks = Vec::with_capacity(count);
    while tasks.len() < count {
        let n = rng.random_range(3..=8usize);
        let (vertices, start) = random_polygon(&mut rng, n, 1);
        // Rounding can make a polygon non-convex or degenerate: draw again.
        let Ok(part) = Part::from_vertices(exact_vertices(&vertices, 1), None, None) else {
            continue;
        };
        let stable: Vec<usize> = part
            .stabilities()
            .iter()
            .filter(|s| s.stable && s.edge != start)
            .map(|s| s.edge)
            .collect();
        if stable.is_empty() || !part.edge_stability(start).stable {
            continue;
        }
        let goal = stable[rng.random_range(0..stable.len())];
        let mu = |rng: &mut ChaCha8Rng| format!("0.{:02}", rng.random_range(20..=95u32));
        let (mu1, mu2) = (mu(&mut rng), mu(&mut rng));
        let name = format!("gen-{seed}-{}", tasks.len() + 1);
        tasks.push(task_line(&name, &vertices, 1, [&mu1, &mu2], start, goal));
    }
    tasks
}
