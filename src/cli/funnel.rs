//! `twopalm funnel`: build a funnel plan (`funnel`), with a given corner or by trying
//! corners, and write its plan file.

use std::path::{Path, PathBuf};

use twopalm::funnel::{
    describe_deg, funnel_plan, search_funnel, Funnel, FunnelOptions, Pivot, Side, DEFAULT_TRIALS,
    SEARCH_SEED,
};
use twopalm::sim::EngineKind;
use twopalm::task::Task;

use super::common::{emit, write_output};

/// The flags of `twopalm funnel`.
#[derive(Debug, clap::Args)]
pub(crate) struct FunnelArgs {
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
    /// What the corner turns about: its crease, or palm 1's centre (the same turn, shifted so
    /// that palm 1 only turns in place, as the four-degree-of-freedom device's palm 1 does).
    #[arg(long, value_enum, default_value = "crease")]
    pivot: PivotArg,
    /// How far the start edge's end nearer the wall lies from the crease, mm.
    #[arg(long, allow_hyphen_values = true, default_value_t = FunnelOptions::default().from_crease_mm)]
    from_crease_mm: f64,
    /// How far palm 1 runs on past the crease, under the wall's foot, mm.
    #[arg(long, allow_hyphen_values = true, default_value_t = FunnelOptions::default().palm1_past_crease_mm)]
    past_crease_mm: f64,
    /// How far up the wall from the crease palm 2's end lies, mm.
    #[arg(long, allow_hyphen_values = true, default_value_t = FunnelOptions::default().wall_gap_mm)]
    wall_gap_mm: f64,
    /// How fast the corner and the cradle turn, °/s, above 0 and at most 90; palm 1 tilts
    /// back at half of it [default: 10, or searched: 30, then 10, for each corner and turn].
    #[arg(long, allow_hyphen_values = true)]
    turn_rate_deg_s: Option<f64>,
    /// When searching: the perturbed runs in each engine (rapier2d-f64 and Box2D v3) that
    /// judge each corner.
    #[arg(long, default_value_t = DEFAULT_TRIALS)]
    trials_per_corner: usize,
    /// Where to write the plan [default: NAME.funnel.plan.json].
    #[arg(short, long)]
    out: Option<PathBuf>,
}

/// Where a funnel's wall stands, on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum SideArg {
    /// At palm 1's right end.
    Right,
    /// At palm 1's left end.
    Left,
}

impl From<SideArg> for Side {
    fn from(side: SideArg) -> Side {
        match side {
            SideArg::Right => Side::Right,
            SideArg::Left => Side::Left,
        }
    }
}

/// What the corner turns about, on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum PivotArg {
    /// The crease, where the wall meets palm 1.
    Crease,
    /// Palm 1's centre.
    Palm1Centre,
}

impl From<PivotArg> for Pivot {
    fn from(pivot: PivotArg) -> Pivot {
        match pivot {
            PivotArg::Crease => Pivot::Crease,
            PivotArg::Palm1Centre => Pivot::Palm1Centre,
        }
    }
}

/// Which corner.
enum How {
    /// This one.
    Corner(FunnelOptions),
    /// Try corners with these distances, each judged by this many perturbed runs.
    Search {
        /// The distances (the side, corner, turn and rate are tried).
        base: FunnelOptions,
        /// Perturbed runs per corner.
        trials: usize,
    },
}

impl FunnelArgs {
    /// The corner the flags give, or corners to try when they give none of side, corner,
    /// turn and turn rate.
    fn how(&self) -> How {
        let d = FunnelOptions::default();
        let options = FunnelOptions {
            side: self.side.map_or(Side::Right, Side::from),
            pivot: self.pivot.into(),
            corner_deg: self.corner_deg.unwrap_or(d.corner_deg),
            turn_deg: self.turn_deg.unwrap_or(d.turn_deg),
            from_crease_mm: self.from_crease_mm,
            palm1_past_crease_mm: self.past_crease_mm,
            wall_gap_mm: self.wall_gap_mm,
            turn_rate_deg_s: self.turn_rate_deg_s.unwrap_or(d.turn_rate_deg_s),
        };
        if self.side.is_none()
            && self.corner_deg.is_none()
            && self.turn_deg.is_none()
            && self.turn_rate_deg_s.is_none()
        {
            How::Search {
                base: options,
                trials: self.trials_per_corner,
            }
        } else {
            How::Corner(options)
        }
    }

    /// Builds the funnel plan, prints how it goes, and writes its plan file.
    pub(crate) fn run(&self) -> Result<(), Box<dyn std::error::Error>> {
        let how = &self.how();
        let out = self.out.as_deref();
        let task = Task::load(&self.task)?;
        let (funnel, judged): (Funnel, Option<(usize, usize)>) = match how {
            How::Corner(o) => {
                eprintln!(
                "building a funnel plan for {} with {}: the nominal tumble runs in the engine …",
                task.name,
                o.describe()
            );
                (funnel_plan(&task, o)?, None)
            }
            How::Search { base, trials } => {
                eprintln!(
                    "trying corners for {}, each judged by {trials} perturbed runs in each engine …",
                    task.name
                );
                let mut report = |o: &FunnelOptions, k: Option<(usize, usize)>| match k {
                    None => eprintln!(
                        "  {}: no plan that works in both engines' nominal worlds",
                        o.describe()
                    ),
                    Some((k, runs)) if runs < EngineKind::ALL.len() * trials => eprintln!(
                        "  {}: {k} of the first {runs} perturbed runs succeed; it is tried \
                         slower",
                        o.describe()
                    ),
                    Some((k, runs)) => {
                        eprintln!("  {}: {k} of {runs} perturbed runs succeed", o.describe())
                    }
                };
                let judged = search_funnel(&task, base, *trials, &|_| true, &mut report)?;
                (judged.funnel, Some((judged.successes, judged.runs)))
            }
        };
        let mut text = report(&task, &funnel, judged)?;
        let path = out.map_or_else(
            || PathBuf::from(format!("{}.funnel.plan.json", task.name)),
            Path::to_path_buf,
        );
        let json = serde_json::to_string_pretty(&funnel.plan)? + "\n";
        write_output(&path, &json)?;
        let seconds = funnel.plan.trajectory.last().map_or(0.0, |s| s.t_s);
        text += &format!(
            "wrote {} ({} trajectory samples, {seconds:.1} s); `twopalm verify {}` runs it\n",
            path.display(),
            funnel.plan.trajectory.len(),
            path.display()
        );
        emit(&text);
        Ok(())
    }
}

/// What a funnel plan does, in words: its corner and what the tumble does, the perturbed runs
/// that chose it (`judged`: successes of runs), the cradle, and the steps, numbered from 0
/// as `verify` and the viewer number them.
pub(crate) fn report(
    task: &Task,
    funnel: &Funnel,
    judged: Option<(usize, usize)>,
) -> Result<String, Box<dyn std::error::Error>> {
    let o: FunnelOptions = funnel
        .plan
        .funnel
        .as_ref()
        .ok_or("a funnel plan records its corner")?
        .try_into()?;
    let mut text = format!(
        "{} tumbles the part from edge {} onto edge {}",
        o.describe(),
        task.start_edge,
        funnel.tumbled_onto
    );
    if let Some((k, n)) = judged {
        text += &format!(
            " ({k} of {n} perturbed runs, seed {SEARCH_SEED}, half in each engine, end on the goal edge)"
        );
    }
    text += "\n";
    if let Some(c) = &funnel.cradle {
        text += &format!(
            "cradle: palm 2 flush on edge {}; palm 1 turns about vertex {} onto edge {} with \
             gravity at {}° in the part (smallest normal force {:.3} part weights, frictionless, \
             confirmed exactly); palm 2 leaves with palm 1 {}° from horizontal\n",
            c.palm2_edge,
            c.pivot,
            task.goal_edge,
            describe_deg(c.gravity.degrees()),
            c.margin,
            c.release_tilt_deg
        );
    }
    for (k, s) in funnel.plan.steps.iter().enumerate() {
        text += &format!("  {k:2}. {}\n", s.description);
    }
    Ok(text)
}
