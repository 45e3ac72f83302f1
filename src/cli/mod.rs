//! Command-line front end. Each subcommand lives in its own file; this file parses arguments
//! and turns errors into messages and exit codes.

mod animate;
mod batch;
mod check;
mod classify;
mod compare;
mod decompose;
mod events;
mod figures;
mod funnel;
mod plan;
mod verify;
mod zebra;

use std::path::PathBuf;
use std::process::ExitCode;

use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, Ordering};

use clap::{Parser, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};
use twopalm::algebra::KernelChoice;
use twopalm::compare::CompareOptions;
use twopalm::plan::PlanFile;
use twopalm::search::PlanOptions;
use twopalm::sim::funnel::{FunnelOptions, Side};
use twopalm::sim::{ExecuteOptions, PerturbationModel};
use twopalm::task::TaskError;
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
    /// Log what the planner and the executor do, on stderr: -v for the main events, -vv for
    /// every configuration expanded and every step executed.
    #[arg(short, long, action = clap::ArgAction::Count, global = true)]
    verbose: u8,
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
        kernel: KernelArg,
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
    /// start edge to the goal edge. A task whose part starts lying on a table (its `table`
    /// field) starts with a PUSH: palm 2 pushes the part off the table onto palm 1, which
    /// lifts it for the TILT. The plan is checked step by step from its exact data before
    /// it is written, as a plan file (JSON, see schemas/plan.schema.json), a filmstrip (SVG)
    /// and the animated viewer (HTML, see `twopalm animate`).
    ///
    /// Without TASK it plans the paper's Figure 3 task. Exit codes: 0 a plan was written, 1 bad
    /// input, 2 usage error, 3 no plan: none within the search bounds (--max-expansions,
    /// --time-budget-s, --memory-budget-mb), or none at all (the message says which, and what
    /// was explored), 4 with --kernel f64: the f64 planner found a plan, but the exact checker
    /// refuses it (the message names the first failing step; nothing is written).
    Plan {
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
        /// Keep each palm's normal angle in a window, degrees counter-clockwise from each
        /// first to each second value: LO1,HI1,LO2,HI2 (overrides --paper-workspace). A window
        /// short of a whole turn keeps a palm from turning round, which an arm holding it at
        /// a fixed placement cannot follow.
        #[arg(long, allow_hyphen_values = true, value_parser = phi_ranges)]
        phi_range_deg: Option<[(f64, f64); 2]>,
        /// Also tell configurations of one region apart by their palms' angles, rounded to
        /// this many degrees (0: not at all). Finds plans the default pruning hides, such as
        /// ones that keep the palms in a window, at many times the expansions.
        #[arg(long, allow_hyphen_values = true, default_value_t = PlanOptions::default().angle_grain_deg, value_parser = non_negative)]
        angle_grain_deg: f64,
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
        /// With --unambiguous: also check N configurations inside every REGRIP, ROTATE and
        /// TURN, evenly spaced, and build only on motions where the part can only stay at each
        /// (a sampled check, not a certificate; 0 checks only the configurations reached).
        #[arg(long, default_value_t = 0, value_parser = clap::value_parser!(u16).range(0..=64))]
        unambiguous_samples: u16,
        /// Also try TURNs: the part and both palms turning together as one body, so the grasp
        /// stays as it is and only gravity turns in it (certified by equilibrium at both ends
        /// with the same contacts, a turn of under a half turn).
        #[arg(long)]
        turns: bool,
        /// Robustness of TURNs (with --turns): gravity may turn this many degrees beyond each
        /// end of every TURN and the part is still held there with the same contacts
        /// (0 ≤ X < 45).
        #[arg(long, allow_hyphen_values = true, default_value_t = 0.0, value_parser = turn_margin_deg)]
        turn_margin_deg: f64,
        /// Robustness of TURNs (with --turns): the part is held all along every TURN, widened
        /// by --turn-margin-deg, with each palm's friction coefficient divided by F (1 ≤ F ≤ 2).
        #[arg(long, allow_hyphen_values = true, default_value_t = 1.0, value_parser = friction_margin)]
        turn_friction_factor: f64,
        /// Robustness of SLIDEs: every SLIDE's slip stays possible with the slipping palm's
        /// friction coefficient multiplied or divided by F and the other palm's divided by F
        /// (1 ≤ F ≤ 2).
        #[arg(long, allow_hyphen_values = true, default_value_t = 1.0, value_parser = friction_margin)]
        slide_friction_factor: f64,
        /// Prefer plans a device can execute: the planner builds only on steps the device can
        /// make. zebra: the two-arm cell of fixtures/zebra.json reaches every palm pose with
        /// the plan's origin at one placement for the whole plan. 4dof: the paper's four-degree-of-freedom
        /// device, palm 1 turning about its starting centre and palm 2 within the limits of
        /// fixtures/four_dof.json. Compile the plan with `twopalm zebra PLAN --device ...`.
        #[arg(long, value_enum, default_value = "any")]
        device: plan::PlanDevice,
        /// What a SLIDE costs the search, in primitives (below 1 the search prefers slides,
        /// as in the paper's Figure 5).
        #[arg(long, allow_hyphen_values = true, default_value_t = PlanOptions::default().slide_cost, value_parser = non_negative)]
        slide_cost: f64,
        /// Rank configurations by the paper's frictionless pre-planner: the length of a
        /// zero-friction plan from a configuration's slice and contacts replaces its remaining
        /// turn as the guess of what is still to do.
        #[arg(long)]
        frictionless_preplan: bool,
        /// What decides the planner's predicates (labels, contacts, equilibrium, rest and
        /// release tests). exact: certified f64 filters with an exact fallback. f64: plain
        /// f64, the numeric twin that the exact planner is measured against (events and the
        /// roots that cut each motion stay exact). Either way the plan is written only if the
        /// exact checker accepts it; the plan file records "kernel": "f64".
        #[arg(long, value_enum, default_value = "exact")]
        kernel: KernelArg,
    },
    /// Build a funnel plan: palm 1 as a floor and palm 2 as a wall form a fixed corner that
    /// turns about its crease and back, tumbling the part onto another edge; when that edge is
    /// next to the goal edge, palm 2 comes in flush on a third edge and, with gravity balanced
    /// by normal forces alone (a frictionless cradle, confirmed exactly), palm 1 turns about
    /// their shared vertex onto the goal edge, and palm 1 tilts back to horizontal. The
    /// tumble is dynamic: the engine's nominal run says where it leaves the part, and its
    /// poses are the plan's expected ones. Writes a plan file for `twopalm verify`, which
    /// checks it by building it again.
    ///
    /// Without --side, --corner-deg and --turn-deg it tries corners (both sides; 60, 90, 45,
    /// 75, 105 and 120°; turns of 120, 90 and 150°) and keeps the first whose plan ends on
    /// the goal edge in the nominal world and in all --trials-per-corner perturbed runs (seed
    /// 1001, not verify's), or else the best.
    Funnel {
        /// The task file.
        task: PathBuf,
        /// Where palm 2's wall stands: at palm 1's right end (the corner turns clockwise) or
        /// its left end (counter-clockwise) [default: right, or searched].
        #[arg(long, value_enum)]
        side: Option<SideArg>,
        /// The corner's inside angle between palm 1 and palm 2, degrees [default: 60, or
        /// searched].
        #[arg(long, allow_hyphen_values = true)]
        corner_deg: Option<f64>,
        /// How far the corner turns before it turns back, degrees, 0 to 180 [default: 120,
        /// or searched].
        #[arg(long, allow_hyphen_values = true)]
        turn_deg: Option<f64>,
        /// How far the start edge's end nearer the wall lies from the crease, mm.
        #[arg(long, allow_hyphen_values = true, default_value_t = FunnelOptions::default().from_crease_mm)]
        from_crease_mm: f64,
        /// How far palm 1 runs on past the crease, under the wall's foot, mm.
        #[arg(long, allow_hyphen_values = true, default_value_t = FunnelOptions::default().palm1_past_crease_mm)]
        past_crease_mm: f64,
        /// How far up the wall from the crease palm 2's end lies, mm.
        #[arg(long, allow_hyphen_values = true, default_value_t = FunnelOptions::default().wall_gap_mm)]
        wall_gap_mm: f64,
        /// When searching: the perturbed runs that judge each corner.
        #[arg(long, default_value_t = 10)]
        trials_per_corner: usize,
        /// Where to write the plan [default: NAME.funnel.plan.json].
        #[arg(short, long)]
        out: Option<PathBuf>,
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
        #[arg(long, allow_hyphen_values = true, default_value_t = PerturbationModel::default().palm_position_sigma_mm, value_parser = non_negative)]
        palm_position_sigma_mm: f64,
        /// Standard deviation of each palm's angle error, degrees.
        #[arg(long, allow_hyphen_values = true, default_value_t = PerturbationModel::default().palm_angle_sigma_deg, value_parser = non_negative)]
        palm_angle_sigma_deg: f64,
        /// Each palm's friction, and the table's, is scaled by a factor uniform in 1 ± this.
        #[arg(long, allow_hyphen_values = true, default_value_t = PerturbationModel::default().friction_spread, value_parser = non_negative)]
        friction_spread: f64,
        /// Standard deviation of the centre of mass's displacement, per axis, mm.
        #[arg(long, allow_hyphen_values = true, default_value_t = PerturbationModel::default().com_sigma_mm, value_parser = non_negative)]
        com_sigma_mm: f64,
        /// While both palms grip, palm 2 presses this far into the part, mm (0 to 2).
        #[arg(long, allow_hyphen_values = true, default_value_t = ExecuteOptions::default().squeeze_mm, value_parser = non_negative)]
        squeeze_mm: f64,
        /// Make palm 2 compliant along its normal: it gives this far under the part's weight,
        /// mm (above 0, at most 10). Without it palm 2 is rigid and follows its trajectory
        /// exactly.
        #[arg(long, allow_hyphen_values = true, value_parser = non_negative)]
        palm2_compliance_mm_per_weight: Option<f64>,
        /// With --palm2-compliance-mm-per-weight: how hard the compliant palm 2 presses while
        /// both palms grip, in part weights (0 to 10).
        #[arg(long, allow_hyphen_values = true, default_value_t = 1.0, value_parser = non_negative)]
        palm2_preload_weights: f64,
        /// Exit 3 when the success rate is below this fraction (0 to 1).
        #[arg(long, allow_hyphen_values = true, value_parser = non_negative)]
        min_success: Option<f64>,
    },
    /// Plan many tasks in parallel, one per line of a JSON Lines file (each line a task
    /// file's JSON), appending one result line per task to the output as it finishes: its
    /// outcome (plan, no_plan, unsupported or invalid), the plan's primitives, whether the
    /// plan passed the certificate checker, the reason, and the time.
    ///
    /// Resumable: tasks already in the output are skipped, so a killed batch continues where
    /// it stopped. Sharded: --shard K/N takes lines K, K+N, K+2N, … and writes
    /// OUT with `.K-of-N` before its extension, so one command runs as a cluster array job
    /// (e.g. `--shard $SLURM_ARRAY_TASK_ID/100`).
    Batch {
        /// The tasks, one JSON task per line (see `twopalm generate`).
        tasks: PathBuf,
        /// The results file (JSON Lines); appended to, and read to resume.
        #[arg(short, long)]
        out: PathBuf,
        /// Which shard to run, K/N with 1 ≤ K ≤ N.
        #[arg(long, default_value = "1/1")]
        shard: twopalm::batch::Shard,
        /// Worker threads [default: one per core].
        #[arg(long, value_parser = clap::value_parser!(u64).range(1..=1024))]
        threads: Option<u64>,
        /// The planner's budget per task, in configurations expanded.
        #[arg(long, default_value_t = PlanOptions::default().max_expansions)]
        max_expansions: usize,
    },
    /// Write reproducible random tasks as JSON Lines, for `twopalm batch`: convex polygons of
    /// 3 to 8 integer vertices, friction 0.20 to 0.95 at each palm, and a random pair of
    /// stable edges. The same seed gives the same tasks.
    Generate {
        /// How many tasks.
        #[arg(long, default_value_t = 100)]
        count: usize,
        /// The seed.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Where to write them [default: standard output].
        #[arg(short, long)]
        out: Option<PathBuf>,
    },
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
    Compare {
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
        #[arg(long, value_delimiter = ',', default_value = "1e-9,1e-12", value_parser = offset)]
        offset_rad: Vec<f64>,
        /// The exact planner's budget per task, in configurations expanded.
        #[arg(long, default_value_t = PlanOptions::default().max_expansions)]
        max_expansions: usize,
        /// The grid baseline's budget per task and N, in grid configurations expanded.
        #[arg(long, default_value_t = CompareOptions::default().grid_max_expansions)]
        grid_max_expansions: usize,
        /// Tasks compared at once (1 keeps the timings free of each other's load).
        #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..=1024))]
        threads: u64,
        /// Print the report as JSON instead of tables.
        #[arg(long)]
        json: bool,
        /// Also write the JSON report to this file (with the tables on stdout).
        #[arg(long)]
        json_out: Option<PathBuf>,
    },
    /// Compile a plan file to joint motions of two Zebra ZERO arms (or of the paper's
    /// four-degree-of-freedom device) and export them.
    ///
    /// The arms are planar three-joint arms (shoulder, elbow, wrist pitch) facing each other,
    /// from a model file (default: the design's approximate Zebra ZERO figures,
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
    Zebra(zebra::Request),
    /// Regenerate, as SVG, every figure of the paper twopalm can produce: the plan filmstrips
    /// (Figures 3, 4 and 5), the section 5 friction cones (8, 10, 12, 14, 16) and their runs in
    /// the physics engine (9, 11, 13, 15, 17), the critical configuration (18), the notation
    /// (19) and the decomposition (20), and the dynamic flip of Figure 6 in the engine. Each
    /// caption states its data.
    Figures {
        /// The folder to write figureN.svg into (made if missing).
        #[arg(long)]
        out: PathBuf,
    },
    /// Write the animated viewer of a plan file: one self-contained HTML file (inline SVG and
    /// script, no external files, works offline) that plays the plan, with play and pause, a
    /// time slider and the label of the step under way.
    Animate {
        #[command(flatten)]
        input: PlanInput,
        /// Where to write the viewer [default: NAME.html beside the plan].
        #[arg(short, long)]
        out: Option<PathBuf>,
        /// Also execute the plan once in the physics engine (rapier2d-f64, nominal world) and
        /// show the simulated part, as an outline, beside the planned one.
        #[arg(long)]
        simulate: bool,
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

/// Parses a near-boundary offset: radians above 0 and below 0.01.
fn offset(s: &str) -> Result<f64, String> {
    let x = positive(s)?;
    if x < 0.01 {
        Ok(x)
    } else {
        Err(format!("`{s}` is not below 0.01 rad: not near a boundary"))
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

/// Parses a TURN's margin: degrees, at least 0 and below 45.
fn turn_margin_deg(s: &str) -> Result<f64, String> {
    let x = non_negative(s)?;
    if x < 45.0 {
        Ok(x)
    } else {
        Err(format!("`{s}` is not below 45°"))
    }
}

/// Parses a friction margin's factor: from 1 to 2.
fn friction_margin(s: &str) -> Result<f64, String> {
    let x = finite(s)?;
    if (1.0..=2.0).contains(&x) {
        Ok(x)
    } else {
        Err(format!("`{s}` is not between 1 and 2"))
    }
}

/// Parses both palms' angle windows, `LO1,HI1,LO2,HI2` in degrees.
fn phi_ranges(s: &str) -> Result<[(f64, f64); 2], String> {
    let v = s
        .split(',')
        .map(finite)
        .collect::<Result<Vec<f64>, String>>()?;
    match v.as_slice() {
        &[a, b, c, d] => Ok([(a, b), (c, d)]),
        _ => Err(format!("`{s}` is not four angles LO1,HI1,LO2,HI2")),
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
                Some(_) => drop(twopalm::sim::funnel::check_file(&file)?),
                None => drop(file.check()?),
            }
        }
        Ok(file)
    }
}

/// The path beside `file` with the same name and another suffix: `figure3.plan.json` gives
/// `figure3.SUFFIX`.
pub(crate) fn beside(file: &std::path::Path, suffix: &str) -> PathBuf {
    let stem = file
        .file_name()
        .and_then(|n| n.to_str())
        .map(|n| n.trim_end_matches(".json").trim_end_matches(".plan"))
        .unwrap_or("plan");
    file.with_file_name(format!("{stem}.{suffix}"))
}

/// Whether `--verbose` logs go to stderr, where a progress bar would garble them.
static LOGGING: AtomicBool = AtomicBool::new(false);

/// Turns on the `tracing` logs of the library's modules at the level `-v` asks for.
fn start_logging(verbose: u8) {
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

/// Which kernel decides the predicates, on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum KernelArg {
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

/// Where a funnel's wall stands, on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum SideArg {
    /// At palm 1's right end.
    Right,
    /// At palm 1's left end.
    Left,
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
    start_logging(cli.verbose);
    let result: Result<(), Box<dyn std::error::Error>> = match cli.command {
        Command::Check { task, json } => check::run(&task, json).map_err(Into::into),
        Command::Classify {
            file,
            theta,
            phi1,
            phi2,
            kernel,
            json,
        } => classify::run(
            &file,
            &classify::Angles { theta, phi1, phi2 },
            kernel.into(),
            json,
        )
        .map_err(Into::into),
        Command::Decompose {
            task,
            theta,
            svg,
            json,
            dump,
        } => decompose::run(&task, theta, &decompose::Outputs { svg, json, dump })
            .map_err(Into::into),
        Command::Animate {
            input,
            out,
            simulate,
        } => animate::run(&animate::Request {
            input,
            out,
            simulate,
        }),
        Command::Events { task } => events::run(&task).map_err(Into::into),
        Command::Batch {
            tasks,
            out,
            shard,
            threads,
            max_expansions,
        } => batch::run(&batch::Request {
            tasks,
            out,
            shard,
            threads: threads.map(|n| n as usize),
            options: PlanOptions {
                max_expansions,
                ..PlanOptions::default()
            },
        })
        .map_err(Into::into),
        Command::Generate { count, seed, out } => {
            batch::generate(count, seed, out.as_deref()).map_err(Into::into)
        }
        Command::Zebra(req) => match zebra::run(&req) {
            Err(e @ zebra::Failure::Compile(_)) => return answer_no(e),
            other => other.map_err(Into::into),
        },
        Command::Compare {
            tasks,
            grid,
            label_slices,
            offset_rad,
            max_expansions,
            grid_max_expansions,
            threads,
            json,
            json_out,
        } => compare::run(&compare::Request {
            tasks,
            options: CompareOptions {
                grids: grid.into_iter().map(|n| n as usize).collect(),
                label_slices,
                offsets_rad: offset_rad,
                plan: PlanOptions {
                    max_expansions,
                    ..PlanOptions::default()
                },
                grid_max_expansions,
            },
            threads: threads as usize,
            json,
            json_out,
        })
        .map_err(Into::into),
        Command::Figures { out } => figures::run(&out).map_err(Into::into),
        Command::Funnel {
            task,
            side,
            corner_deg,
            turn_deg,
            from_crease_mm,
            past_crease_mm,
            wall_gap_mm,
            trials_per_corner,
            out,
        } => {
            let searched = side.is_none() && corner_deg.is_none() && turn_deg.is_none();
            let d = FunnelOptions::default();
            let options = FunnelOptions {
                side: match side {
                    Some(SideArg::Left) => Side::Left,
                    _ => Side::Right,
                },
                corner_deg: corner_deg.unwrap_or(d.corner_deg),
                turn_deg: turn_deg.unwrap_or(d.turn_deg),
                from_crease_mm,
                palm1_past_crease_mm: past_crease_mm,
                wall_gap_mm,
            };
            let how = if searched {
                funnel::How::Search {
                    base: options,
                    trials: trials_per_corner,
                }
            } else {
                funnel::How::Corner(options)
            };
            funnel::run(&task, &how, out.as_deref())
        }
        Command::Verify {
            input,
            trials,
            seed,
            report,
            palm_position_sigma_mm,
            palm_angle_sigma_deg,
            friction_spread,
            com_sigma_mm,
            squeeze_mm,
            palm2_compliance_mm_per_weight,
            palm2_preload_weights,
            min_success,
        } => {
            let req = verify::Request {
                input,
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
                palm2_compliance: palm2_compliance_mm_per_weight.map(|mm_per_weight| {
                    twopalm::sim::Compliance {
                        mm_per_weight,
                        preload_weights: palm2_preload_weights,
                    }
                }),
                min_success,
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
            html,
            max_expansions,
            time_budget_s,
            memory_budget_mb,
            catch_gap_mm,
            slice_spacing_deg,
            heuristic_weight,
            paper_workspace,
            phi_range_deg,
            angle_grain_deg,
            margin_deg,
            friction_factor,
            simulate,
            unambiguous,
            unambiguous_samples,
            turns,
            turn_margin_deg,
            turn_friction_factor,
            slide_friction_factor,
            device,
            slide_cost,
            frictionless_preplan,
            kernel,
        } => {
            let mut options = PlanOptions {
                kernel: kernel.into(),
                unambiguous,
                unambiguous_samples: usize::from(unambiguous_samples),
                turns,
                turn_margin: twopalm::search::TurnMargin {
                    deg: turn_margin_deg,
                    friction_factor: turn_friction_factor,
                },
                slide_friction_factor,
                slide_cost,
                frictionless_preplan,
                max_expansions,
                time_budget_s,
                memory_budget_mb,
                catch_gap_mm,
                slice_spacing_deg,
                heuristic_weight,
                angle_grain_deg,
                ..PlanOptions::default()
            };
            if paper_workspace {
                options.phi_range_deg = [(0.0, 180.0), (90.0, 270.0)];
            }
            if let Some(ranges) = phi_range_deg {
                options.phi_range_deg = ranges;
            }
            let req = plan::Request {
                task,
                out,
                svg,
                html,
                options,
                margin_deg,
                friction_factor,
                simulate,
                device,
            };
            match plan::run(&req) {
                Err(e @ plan::Failure::NoPlan(_)) => return answer_no(e),
                Err(e @ plan::Failure::Uncertified { .. }) => {
                    eprintln!("error: {e}");
                    return ExitCode::from(4);
                }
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
