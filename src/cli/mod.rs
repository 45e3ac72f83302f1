//! Command-line front end. Each subcommand lives in its own file; this file parses arguments
//! and turns errors into messages and exit codes.

mod check;
mod classify;
mod decompose;
mod events;
mod plan;
mod verify;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use twopalm::search::PlanOptions;
use twopalm::sim::{ExecuteOptions, PerturbationModel};
use twopalm::task::MAX_ANGLE_DEG;

/// Certified nonprehensile two-palm manipulation.
///
/// twopalm reads a task (a convex part, the friction at each palm, a start and a goal resting
/// edge) and decides everything about it in exact arithmetic. Lengths are millimetres and angles
/// degrees.
#[derive(Debug, Parser)]
#[command(name = "twopalm", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Validate a task file and describe its part: area, centroid, and which edges it can rest
    /// on, with each edge's tipping margin.
    Check {
        /// The task file (JSON), e.g. fixtures/figure4.json.
        task: PathBuf,
        /// Print the report as JSON instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Classify one configuration: the contacts, the label (the paper's one-letter code) and its
    /// meaning, where each friction-cone edge crosses the centre-of-mass vertical, the sliding
    /// key points (the paper's Figures 12, 14, 16), and, without equilibrium, how the part starts
    /// to move.
    ///
    /// FILE is a task file, with the part orientation and palm angles given by --theta, --phi1
    /// and --phi2, or a scene file (see fixtures/figure8.json) that gives its own angles and
    /// surfaces. Angles are degrees; each becomes the nearest angle with a rational
    /// tan-half-angle (denominator at most 10⁶), and the report says how far that is.
    Classify {
        /// A task file or a scene file.
        file: PathBuf,
        /// Part orientation θ, degrees (task files only).
        #[arg(long, allow_hyphen_values = true, value_parser = degrees)]
        theta: Option<f64>,
        /// Palm 1's contact-normal angle φ₁, degrees; 90 is horizontal under the part.
        #[arg(long, allow_hyphen_values = true, value_parser = degrees)]
        phi1: Option<f64>,
        /// Palm 2's contact-normal angle φ₂, degrees.
        #[arg(long, allow_hyphen_values = true, value_parser = degrees)]
        phi2: Option<f64>,
        /// Which kernel decides the statics.
        #[arg(long, value_enum, default_value = "exact")]
        kernel: classify::KernelChoice,
        /// Print the classification as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Decompose the (φ₁, φ₂) torus at one part orientation θ into cells of constant static
    /// label (the paper's section 6.1 and Figure 20), certified with exact arithmetic. Prints
    /// the counts and the regions; optionally writes a Figure 20 style SVG, the JSON form and
    /// the canonical text dump.
    Decompose {
        /// The task file.
        task: PathBuf,
        /// Part orientation θ, degrees.
        #[arg(long, allow_hyphen_values = true, value_parser = degrees)]
        theta: f64,
        /// Write the diagram here (SVG).
        #[arg(long)]
        svg: Option<PathBuf>,
        /// Write the decomposition here (JSON).
        #[arg(long)]
        json: Option<PathBuf>,
        /// Write the canonical text dump here.
        #[arg(long)]
        dump: Option<PathBuf>,
    },
    /// Plan a task: TILT, then certified REGRIP, ROTATE and SLIDE steps, then RELEASE, from the
    /// start edge to the goal edge. The plan is checked step by step from its exact data before
    /// it is written, as a plan file (JSON, see schemas/plan.schema.json) and a filmstrip (SVG).
    ///
    /// Without TASK it plans the paper's Figure 3 task. Exit codes: 0 a plan was written, 1 bad
    /// input, 2 usage error, 3 no plan: none within the search bounds (--max-expansions,
    /// --time-budget-s, --memory-budget-mb), or none at all (the message says which, and what
    /// was explored).
    Plan {
        /// The task file; the paper's Figure 3 task when absent.
        task: Option<PathBuf>,
        /// Where to write the plan file [default: NAME.plan.json].
        #[arg(short, long)]
        out: Option<PathBuf>,
        /// Where to write the filmstrip [default: NAME.filmstrip.svg].
        #[arg(long)]
        svg: Option<PathBuf>,
        /// The most configurations the search expands before it answers "no plan".
        #[arg(long, default_value_t = PlanOptions::default().max_expansions)]
        max_expansions: usize,
        /// The search's wall-clock budget, seconds; past it the answer is "no plan" (exit 3).
        #[arg(long, allow_hyphen_values = true, default_value_t = PlanOptions::default().time_budget_s, value_parser = positive)]
        time_budget_s: f64,
        /// The search's memory budget, MB of resident memory (read from /proc/self/status on
        /// Linux, not enforced elsewhere); past it the answer is "no plan" (exit 3).
        #[arg(long, default_value_t = PlanOptions::default().memory_budget_mb, value_parser = clap::value_parser!(u64).range(1..))]
        memory_budget_mb: u64,
        /// How far the part slides down palm 1 before palm 2 catches it, mm (0: palm 2 touches
        /// first, then palm 1 tilts).
        #[arg(long, allow_hyphen_values = true, default_value_t = PlanOptions::default().catch_gap_mm, value_parser = non_negative)]
        catch_gap_mm: f64,
        /// Extra slices every this many degrees of part orientation (0: only the critical-event
        /// slices).
        #[arg(long, allow_hyphen_values = true, default_value_t = PlanOptions::default().slice_spacing_deg, value_parser = non_negative)]
        slice_spacing_deg: f64,
        /// How greedily the search heads for the goal orientation (0: fewest primitives first).
        #[arg(long, allow_hyphen_values = true, default_value_t = PlanOptions::default().heuristic_weight, value_parser = non_negative)]
        heuristic_weight: f64,
        /// Keep palm 1 facing up and palm 2 facing left, as in the paper's figures (by default
        /// the palms may take any angle).
        #[arg(long)]
        paper_workspace: bool,
        /// Robustness: every configuration on vertex contacts keeps its label and contacts for
        /// this many degrees either way along θ, φ₁ and φ₂ (overrides the task's
        /// margins.boundary_deg; 0 ≤ X < 10).
        #[arg(long)]
        margin_deg: Option<String>,
        /// Robustness: equilibria are certified with μ/F and the TILT must slide the part with
        /// μ₁·F (overrides the task's margins.friction_factor; 1 ≤ F ≤ 2; above 1 the plan has
        /// no SLIDEs).
        #[arg(long)]
        friction_factor: Option<String>,
        /// Which candidate steps also run in the physics engine (rapier2d-f64), from rest at
        /// their planned start: the planner builds only on steps the part really follows
        /// (within 1 mm and 1°; dynamic steps at their settled end).
        #[arg(long, value_enum, default_value = "dynamic")]
        simulate: plan::Simulate,
        /// Build only on configurations where the part, at rest, can only stay put (an exact
        /// contact-mode analysis at each configuration): statics alone allows grasps where
        /// the part could also slide or roll, and the engine then often does.
        #[arg(long)]
        unambiguous: bool,
    },
    /// Execute a plan file in the rapier2d-f64 physics engine: once in the nominal world, then
    /// TRIALS times with the palms' positions and angles, the friction and the centre of mass
    /// perturbed from a seeded generator. Prints whether the nominal run ends on the goal
    /// edge, where it first left the plan, the Monte Carlo success rate with its 95% confidence
    /// interval and the failure modes, and writes a JSON report.
    ///
    /// The plan is first re-checked against the task it echoes: every step certified again from
    /// the file's exact data, and the trajectory compared with the one the steps give; a
    /// broken or edited plan, or one for another task, is refused.
    ///
    /// Exit codes: 0 the nominal run succeeded (and the rate meets --min-success), 1 bad input
    /// (a plan file that does not hold included), 2 usage error, 3 the plan fails in the
    /// nominal world or below --min-success.
    Verify {
        /// The plan file (from `twopalm plan`).
        plan: PathBuf,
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
        #[arg(long, allow_hyphen_values = true, default_value_t = PerturbationModel::default().palm_position_sigma_mm, value_parser = non_negative)]
        palm_position_sigma_mm: f64,
        /// Standard deviation of each palm's angle error, degrees.
        #[arg(long, allow_hyphen_values = true, default_value_t = PerturbationModel::default().palm_angle_sigma_deg, value_parser = non_negative)]
        palm_angle_sigma_deg: f64,
        /// Each palm's friction is scaled by a factor uniform in 1 ± this.
        #[arg(long, allow_hyphen_values = true, default_value_t = PerturbationModel::default().friction_spread, value_parser = non_negative)]
        friction_spread: f64,
        /// Standard deviation of the centre of mass's displacement, per axis, mm.
        #[arg(long, allow_hyphen_values = true, default_value_t = PerturbationModel::default().com_sigma_mm, value_parser = non_negative)]
        com_sigma_mm: f64,
        /// While both palms grip, palm 2 presses this far into the part, mm (0 to 2).
        #[arg(long, allow_hyphen_values = true, default_value_t = ExecuteOptions::default().squeeze_mm, value_parser = non_negative)]
        squeeze_mm: f64,
        /// Exit 3 when the success rate is below this fraction (0 to 1).
        #[arg(long, allow_hyphen_values = true, value_parser = non_negative)]
        min_success: Option<f64>,
        /// Execute the trajectory without first re-checking the plan against its task
        /// (re-certifying every step from the file's exact data): for hand-made trajectories
        /// that no planner certified.
        #[arg(long)]
        unchecked: bool,
    },
    /// List the critical part orientations θ, where a slice's structure changes, and the slice
    /// stack built between them (exact tan-halves, with degrees for reading).
    Events {
        /// The task file.
        task: PathBuf,
    },
}

/// Parses a finite number (`nan` and `inf` parse as f64 but name no number).
fn finite(s: &str) -> Result<f64, String> {
    let x: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("`{s}` is not a number"))?;
    if x.is_finite() {
        Ok(x)
    } else {
        Err(format!("`{s}` is not a finite number"))
    }
}

/// Parses an angle in degrees: a finite number within ±[`MAX_ANGLE_DEG`].
fn degrees(s: &str) -> Result<f64, String> {
    let deg = finite(s).map_err(|_| format!("`{s}` is not a finite number of degrees"))?;
    if deg.abs() <= MAX_ANGLE_DEG as f64 {
        Ok(deg)
    } else {
        Err(format!("`{s}` is beyond ±{MAX_ANGLE_DEG}°"))
    }
}

/// Parses a finite number that is not negative.
fn non_negative(s: &str) -> Result<f64, String> {
    let x = finite(s)?;
    if x >= 0.0 {
        Ok(x)
    } else {
        Err(format!("`{s}` is negative"))
    }
}

/// Parses a finite number above zero.
fn positive(s: &str) -> Result<f64, String> {
    let x = non_negative(s)?;
    if x > 0.0 {
        Ok(x)
    } else {
        Err(format!("`{s}` is not above zero"))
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
pub(crate) fn write_output(path: &std::path::Path, text: &str) -> Result<(), WriteError> {
    let fail = |source| WriteError {
        path: path.to_path_buf(),
        source,
    };
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(fail)?;
    }
    std::fs::write(path, text).map_err(fail)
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

/// Reports an answer of "no" (no plan, or a plan that fails in the engine): the work was done
/// and the input was good, so the exit code is 3, not 1.
fn answer_no(e: impl std::fmt::Display) -> ExitCode {
    eprintln!("error: {e}");
    ExitCode::from(3)
}

/// Runs the command line and returns the process exit code: 0 on success, 1 when the input is
/// bad or the work fails, 2 on a usage error, 3 when the answer is no ([`answer_no`]).
pub(crate) fn main() -> ExitCode {
    let cli = Cli::parse();
    let result: Result<(), Box<dyn std::error::Error>> = match cli.command {
        Command::Check { task, json } => check::run(&task, json).map_err(Into::into),
        Command::Classify {
            file,
            theta,
            phi1,
            phi2,
            kernel,
            json,
        } => classify::run(&file, &classify::Angles { theta, phi1, phi2 }, kernel, json)
            .map_err(Into::into),
        Command::Decompose {
            task,
            theta,
            svg,
            json,
            dump,
        } => decompose::run(&task, theta, &decompose::Outputs { svg, json, dump })
            .map_err(Into::into),
        Command::Events { task } => events::run(&task).map_err(Into::into),
        Command::Verify {
            plan,
            trials,
            seed,
            report,
            palm_position_sigma_mm,
            palm_angle_sigma_deg,
            friction_spread,
            com_sigma_mm,
            squeeze_mm,
            min_success,
            unchecked,
        } => {
            let req = verify::Request {
                plan,
                trials,
                seed,
                report,
                model: PerturbationModel {
                    palm_position_sigma_mm,
                    palm_angle_sigma_deg,
                    friction_spread,
                    com_sigma_mm,
                },
                squeeze_mm,
                min_success,
                unchecked,
            };
            match verify::run(&req) {
                Err(e @ verify::Failure::Falls(_)) => return answer_no(e),
                other => other.map_err(Into::into),
            }
        }
        Command::Plan {
            task,
            out,
            svg,
            max_expansions,
            time_budget_s,
            memory_budget_mb,
            catch_gap_mm,
            slice_spacing_deg,
            heuristic_weight,
            paper_workspace,
            margin_deg,
            friction_factor,
            simulate,
            unambiguous,
        } => {
            let mut options = PlanOptions {
                unambiguous,
                max_expansions,
                time_budget_s,
                memory_budget_mb,
                catch_gap_mm,
                slice_spacing_deg,
                heuristic_weight,
                ..PlanOptions::default()
            };
            if paper_workspace {
                options.phi_range_deg = [(0.0, 180.0), (90.0, 270.0)];
            }
            let req = plan::Request {
                task,
                out,
                svg,
                options,
                margin_deg,
                friction_factor,
                simulate,
            };
            match plan::run(&req) {
                Err(e @ plan::Failure::NoPlan(_)) => return answer_no(e),
                other => other.map_err(Into::into),
            }
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(1)
        }
    }
}
