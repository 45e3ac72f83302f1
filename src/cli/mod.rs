//! Command-line front end. Each subcommand lives in its own file, with its flags and the code
//! that turns them into the library's options; this file parses arguments and turns errors
//! into messages and exit codes.

mod animate;
mod batch;
mod check;
mod classify;
mod common;
mod compare;
mod decompose;
mod events;
mod figures;
mod funnel;
mod generate;
mod parse;
mod plan;
mod planner;
mod strategy;
mod verify;
mod zebra;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Certified nonprehensile two-palm manipulation.
///
/// twopalm reads a task (a convex part, the friction at each palm, a start and a goal resting
/// edge) and decides everything about it in exact arithmetic. Lengths are millimetres and angles
/// degrees.
#[derive(Debug, Parser)]
#[command(name = "twopalm", version, about, long_about = None)]
struct Cli {
    /// What to do.
    #[command(subcommand)]
    command: Command,
    /// Log what the planner and the executor do, on stderr: -v for the main events, -vv for
    /// every configuration expanded and every step executed.
    #[arg(short, long, action = clap::ArgAction::Count, global = true)]
    verbose: u8,
}

/// The subcommands, each with its flags in its own file.
#[derive(Debug, Subcommand)]
enum Command {
    /// Validate a task file and describe its part: area, centroid, and which edges it can rest
    /// on, with each edge's tipping margin.
    Check(check::CheckArgs),
    /// Classify one configuration: the contacts, the label (the paper's one-letter code) and its
    /// meaning, where each friction-cone edge crosses the centre-of-mass vertical, the sliding
    /// key points (the paper's Figures 12, 14, 16), and, without equilibrium, how the part starts
    /// to move.
    ///
    /// FILE is a task file, with the part orientation and palm angles given by --theta, --phi1
    /// and --phi2, or a scene file (see fixtures/figure8.json) that gives its own angles and
    /// surfaces. Angles are degrees; each becomes the nearest angle with a rational
    /// tan-half-angle (denominator at most 10⁶), and the report says how far that is.
    Classify(classify::ClassifyArgs),
    /// Decompose the (φ₁, φ₂) torus at one part orientation θ into cells of constant static
    /// label (the paper's section 6.1 and Figure 20), certified with exact arithmetic. Prints
    /// the counts and the regions; optionally writes a Figure 20 style SVG, the JSON form and
    /// the canonical text dump.
    Decompose(decompose::DecomposeArgs),
    /// Plan a task, and write the plan file (JSON, see schemas/plan.schema.json), a filmstrip
    /// (SVG) and the animated viewer (HTML, see `twopalm animate`).
    ///
    /// By default (--strategy auto) it first tries a funnel plan, as `twopalm funnel` builds:
    /// a corner of the palms tumbles the part, and a frictionless cradle pivots it onto the
    /// goal edge. A funnel is kept only when its nominal run ends on the goal edge in both
    /// physics engines (rapier2d-f64 and Box2D v3) and so do all of its perturbed runs in
    /// each. Otherwise it plans with the certified search: TILT, then REGRIP, ROTATE, SLIDE
    /// (and with --turns TURN) steps, each certified in exact arithmetic, then RELEASE; the
    /// plan is checked step by step from its exact data before it is written. A task whose
    /// part starts lying on a table (its `table` field) starts with a PUSH: palm 2 pushes the
    /// part off the table onto palm 1, which lifts it for the TILT.
    ///
    /// Without TASK it plans the paper's Figure 3 task. Exit codes: 0 a plan was written, 1 bad
    /// input, 2 usage error, 3 no plan: none within the search bounds (--max-expansions,
    /// --time-budget-s, --memory-budget-mb), or none at all (the message says which, and what
    /// was explored), 4 with --kernel f64: the f64 planner found a plan, but the exact checker
    /// refuses it (the message names the first failing step; nothing is written).
    Plan(plan::PlanArgs),
    /// Build a funnel plan: palm 1 as a floor and palm 2 as a wall form a fixed corner that
    /// turns about its crease and back, tumbling the part onto another edge; when that edge is
    /// next to the goal edge, palm 2 comes in flush on a third edge and, with gravity balanced
    /// by normal forces alone (a frictionless cradle, confirmed exactly), palm 1 turns about
    /// their shared vertex onto the goal edge, and palm 1 tilts back to horizontal. The
    /// tumble is dynamic: the engine's nominal run says where it leaves the part, and its
    /// poses are the plan's expected ones. Writes a plan file for `twopalm verify`, which
    /// checks it by building it again.
    ///
    /// Without --side, --corner-deg and --turn-deg it tries corners (both sides, first the
    /// one that tips the part towards the goal edge the shorter way round; 60, 90, 45, 75,
    /// 105 and 120°; turns of 120, 90 and 150°) and keeps the first whose plan ends on
    /// the goal edge in both engines' nominal worlds and in all --trials-per-corner perturbed
    /// runs in each engine (seed 1001, not verify's), or else the best.
    Funnel(funnel::FunnelArgs),
    /// Execute a plan file in the physics engines (rapier2d-f64 and Box2D v3 unless --engine
    /// names one): in each, once in the nominal world, then TRIALS times with the palms'
    /// positions and angles, the friction and the centre of mass perturbed from a seeded
    /// generator. Prints whether the nominal run ends on the goal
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
    Verify(verify::VerifyArgs),
    /// Plan many tasks in parallel, one per line of a JSON Lines file (each line a task
    /// file's JSON), appending one result line per task to the output as it finishes: its
    /// outcome (plan, no_plan or invalid), the plan's primitives, whether the
    /// plan passed the certificate checker, the reason and its class (no_plan_class), with
    /// --verify N the trials and successes of the plan's perturbed execution, and the time.
    /// A result line holds line, name, outcome, steps (the primitives), checked (the exact
    /// checker accepted the plan), reason and millis, and when they apply: no_plan_class
    /// (search_exhausted, expansion_budget, time_budget, memory_budget, no_catch,
    /// tilt_does_not_slide, start_edge_too_long, start_unstable, no_push, bad_option, motion),
    /// trials and successes (with --verify), and execution_error (a plan that could not be
    /// executed at all).
    ///
    /// The planner's flags are `twopalm plan`'s. It plans with the certified search alone, as
    /// `twopalm plan --strategy search` does: it measures that planner, and a funnel's
    /// judging runs would cost seconds per task.
    ///
    /// Piped: `twopalm generate | twopalm batch > results.jsonl` reads the tasks from standard
    /// input and writes the result lines to standard output. Resumable with --out: tasks
    /// already in that file are skipped, so a killed batch continues where it stopped.
    /// Sharded: --shard K/N takes lines K, K+N, K+2N, … and writes OUT with `.K-of-N` before
    /// its extension, so one command runs as a cluster array job (e.g. `--shard
    /// $SLURM_ARRAY_TASK_ID/100`).
    Batch(batch::BatchArgs),
    /// Write reproducible random tasks as JSON Lines, for `twopalm batch`: convex polygons of
    /// 3 to 8 integer vertices, friction 0.20 to 0.95 at each palm, and a random pair of
    /// stable edges. The same seed gives the same tasks.
    Generate(generate::GenerateArgs),
    /// Compare the exact planner with numeric ones on the same tasks: the exact planner and
    /// kernel; its numeric twin, the same planner with every predicate in plain f64 (as
    /// `plan --kernel f64`); and a grid-sampling baseline at
    /// each --grid N, which labels N×N palm angles (φ₁, φ₂) on each of the planner's slices in
    /// f64 and plans on the grid graph (neighbours joined when f64 allows both ends), from the
    /// exact planner's catches, with its release moves and slides.
    ///
    /// Per task and method it reports: the planning time; whether a plan was found; whether
    /// the plan passes the exact certificate checker (a grid plan's motions are certified
    /// exactly first, and the first that crosses a label boundary is named); and how many
    /// labels disagree with the exact decomposition, at its cells' sample points, at points
    /// --offset-rad off its boundaries on either side, and exactly on the sides where a palm
    /// lies flush on an edge (a grid's label at a point is its nearest grid point's). Prints Markdown tables (per task, the checker's reasons, the
    /// summary per method), or JSON with --json.
    ///
    /// TASK is a task file, or JSON Lines (a `.jsonl` file, one task per line, as
    /// `twopalm generate` writes). Tasks with a boundary margin or a friction factor are
    /// refused: the grid baseline has neither.
    Compare(compare::CompareArgs),
    /// Compile a plan file to joint motions of two Zebra ZERO arms (or of the paper's
    /// four-degree-of-freedom device) and export them.
    ///
    /// The arms are planar three-joint arms (shoulder, elbow, wrist pitch) facing each other,
    /// from a model file (default: approximate Zebra ZERO figures,
    /// fixtures/zebra.json; the four-DOF device's is fixtures/four_dof.json). The command
    /// places the plan in the cell where the joints keep farthest from their limits, solves
    /// closed-form inverse kinematics at every trajectory sample with one elbow branch per arm
    /// for the whole plan, and times the motion within each joint's velocity and acceleration
    /// limits (cubic splines through positions and velocities, stopping at the end of every
    /// step). It writes the trajectory as JSON shaped like ROS 2
    /// trajectory_msgs/msg/JointTrajectory (radians, metres), and optionally as YAML and CSV,
    /// and the device's URDF, whose joint names match the trajectory's.
    ///
    /// Exit codes: 0 compiled, 1 bad input, 2 usage error, 3 the device cannot execute the
    /// plan: the message names the step, the palm and the joint (for the four-DOF device, the
    /// steps that need more freedom).
    Zebra(zebra::ZebraArgs),
    /// Regenerate, as SVG, every figure of the paper twopalm can produce: the plan filmstrips
    /// (Figures 3, 4 and 5), the section 5 friction cones (8, 10, 12, 14, 16) and their runs in
    /// the physics engine (9, 11, 13, 15, 17), the critical configuration (18), the notation
    /// (19) and the decomposition (20), and the dynamic flip of Figure 6 in the engine. Each
    /// caption states its data.
    Figures(figures::FiguresArgs),
    /// Write the animated viewer of a plan file: one self-contained HTML file (inline SVG and
    /// script, no external files, works offline) that plays the plan, with play and pause, a
    /// time slider and the label of the step under way.
    Animate(animate::AnimateArgs),
    /// List the critical part orientations θ, where a slice's structure changes, and the slice
    /// stack built between them (exact tan-halves, with degrees for reading).
    Events(events::EventsArgs),
}

/// Runs the command line and returns the process exit code: 0 on success, 1 when the input is
/// bad or the work fails, 2 on a usage error (clap's), 3 when the answer is no, 4 for a plan
/// the exact checker refuses ([`CommandError::exit_code`](common::CommandError::exit_code)).
pub(crate) fn main() -> ExitCode {
    let cli = Cli::parse();
    common::start_logging(cli.verbose);
    match &cli.command {
        Command::Check(args) => finish(args.run()),
        Command::Classify(args) => finish(args.run()),
        Command::Decompose(args) => finish(args.run()),
        Command::Plan(args) => finish(args.run()),
        Command::Funnel(args) => finish(args.run()),
        Command::Verify(args) => finish(args.run()),
        Command::Batch(args) => finish(args.run()),
        Command::Generate(args) => finish(args.run()),
        Command::Compare(args) => finish(args.run()),
        Command::Zebra(args) => finish(args.run()),
        Command::Figures(args) => finish(args.run()),
        Command::Animate(args) => finish(args.run()),
        Command::Events(args) => finish(args.run()),
    }
}

/// The exit code of a command's result, with the error's message on stderr.
fn finish(result: Result<(), impl common::CommandError>) -> ExitCode {
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
