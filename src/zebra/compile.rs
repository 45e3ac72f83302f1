//! Compiling a plan's palm trajectory to joint motions: placement in the cell, closed-form
//! inverse kinematics with one elbow branch per arm, and time scaling.

use std::f64::consts::TAU;

use crate::plan::{ControllerJson, PlanFile, PoseJson, Sample, Step};

use super::kinematics::{Elbow, OutOfReach};
use super::model::{Arm, Device, FourDof, Joint, ZebraCell};
use super::placement::{placement_box, placement_grid, PLACEMENT_GRID_MM};
use super::timing::{check_limits, time_scale, Peaks};

/// How far the device may put a palm from the plan's pose, mm; and see [`TRACK_DEG`]. Closed-form
/// inverse kinematics is exact to rounding, so this bounds only the four-DOF device's palm 1,
/// whose centre cannot move at all.
pub const TRACK_MM: f64 = 0.1;
/// See [`TRACK_MM`], degrees.
pub const TRACK_DEG: f64 = 0.1;

/// One sample of a plan's palm trajectory: the poses both palms must take.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PalmSample {
    /// The plan's time since the previous sample, s (the quasi-static speeds the mechanics
    /// assumed; the device may be slower, never faster).
    pub dt_s: f64,
    /// Each palm's pose `(x_mm, y_mm, φ_deg)` in the plan's world, `None` while it is away.
    pub palms: [Option<[f64; 3]>; 2],
}

/// A plan's palm trajectory, as the executor in `sim` reads it: the samples, and the steps they
/// belong to.
#[derive(Clone, Debug, PartialEq)]
pub struct PalmPath {
    /// The samples; the first is the start.
    pub samples: Vec<PalmSample>,
    /// Each step's kind (`TILT`, `REGRIP`, …).
    pub kinds: Vec<String>,
    /// The index of each step's last sample.
    pub ends: Vec<usize>,
    /// Each step's palm controller, as the plan file states it (`None` in files written
    /// before plans recorded one).
    pub controllers: Vec<Option<ControllerJson>>,
}

fn pose(p: &PoseJson) -> [f64; 3] {
    [p.x_mm, p.y_mm, p.phi_deg]
}

impl PalmPath {
    /// The trajectory of a plan file.
    pub fn from_plan_file(plan: &PlanFile) -> PalmPath {
        let mut last = 0.0;
        PalmPath {
            samples: plan
                .trajectory
                .iter()
                .map(|s| {
                    let dt_s = s.t_s - last;
                    last = s.t_s;
                    PalmSample {
                        dt_s,
                        palms: [s.palm1.as_ref().map(pose), s.palm2.as_ref().map(pose)],
                    }
                })
                .collect(),
            kinds: plan.steps.iter().map(|s| s.kind.clone()).collect(),
            ends: plan.steps.iter().map(|s| s.trajectory_end).collect(),
            controllers: plan.steps.iter().map(|s| s.controller.clone()).collect(),
        }
    }

    /// The trajectory of candidate steps, as the planner hands them to a
    /// [`StepJudge`](crate::plan::StepJudge).
    pub fn from_samples(steps: &[Step], samples: &[Sample], ends: &[usize]) -> PalmPath {
        PalmPath {
            samples: samples
                .iter()
                .map(|s| PalmSample {
                    dt_s: s.dt_s,
                    palms: s
                        .frame
                        .palms
                        .map(|p| p.map(|p| [p.x_mm, p.y_mm, p.phi_deg])),
                })
                .collect(),
            kinds: steps.iter().map(|s| s.name().to_string()).collect(),
            ends: ends.to_vec(),
            controllers: vec![Some(ControllerJson::position()); steps.len()],
        }
    }

    /// The step sample `i` belongs to.
    pub fn step_of(&self, i: usize) -> usize {
        self.ends
            .partition_point(|&e| e < i)
            .min(self.ends.len().saturating_sub(1))
    }

    /// Palm `palm`'s pose at every sample: while it is away, the arm holds the last pose it
    /// had (or, before it first appears, the first), so it never moves unplanned. `None` if
    /// the palm never appears.
    fn held(&self, palm: usize) -> Option<Vec<[f64; 3]>> {
        let first = self.samples.iter().find_map(|s| s.palms[palm])?;
        let mut at = first;
        Some(
            self.samples
                .iter()
                .map(|s| {
                    if let Some(p) = s.palms[palm] {
                        at = p;
                    }
                    at
                })
                .collect(),
        )
    }

    fn name(&self, step: usize) -> String {
        self.kinds.get(step).cloned().unwrap_or_default()
    }
}

/// Why a plan cannot be compiled to a device.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum CompileError {
    /// The plan has no samples or no steps.
    #[error("the plan has no trajectory to compile")]
    Empty,
    /// At the best placement found, a palm pose is out of reach or breaks a joint limit.
    #[error("{0}")]
    Unreachable(Box<Unreachable>),
    /// The timed trajectory breaks a limit: a bug in the time scaling, reported rather than
    /// exported.
    #[error("the timed trajectory breaks a limit, so it is not written: {0}")]
    Timing(#[from] super::timing::LimitBreak),
    /// The four-DOF device's palm 1 only turns about its fixed point; these steps move it
    /// otherwise.
    #[error(
        "the four-DOF device's palm 1 only turns about its fixed point, so {} of the plan's \
         steps need more freedom: {}",
        .0.len(),
        .0.iter().map(|s| s.to_string()).collect::<Vec<_>>().join("; ")
    )]
    NeedsFreedom(Vec<FreedomStep>),
}

/// Where a plan leaves the device's reach: the first failing sample at the best placement.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error(
    "step {step} ({kind}), t = {t_s:.2} s: palm {palm}: {reason} (at the best placement, \
     the plan's origin at ({:.0}, {:.0}) mm in the cell; {failing} of {samples} samples fail)",
    .placement_mm[0], .placement_mm[1]
    )]
pub struct Unreachable {
    /// The step (index into the plan's steps).
    pub step: usize,
    /// Its kind.
    pub kind: String,
    /// The plan's time at the failing sample, s.
    pub t_s: f64,
    /// The palm (1 or 2).
    pub palm: usize,
    /// The joint at fault.
    pub joint: String,
    /// What fails, in words, naming the joint.
    pub reason: String,
    /// Where the plan's origin was put in the cell, mm.
    pub placement_mm: [f64; 2],
    /// How many samples fail there.
    pub failing: usize,
    /// How many samples there are.
    pub samples: usize,
}

/// A step the four-DOF device cannot execute: palm 1's centre moves.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct FreedomStep {
    /// The step.
    pub step: usize,
    /// Its kind.
    pub kind: String,
    /// How far palm 1's surface centre moves during the step, mm.
    pub moves_mm: f64,
}

impl std::fmt::Display for FreedomStep {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "step {} ({}) moves palm 1's centre {:.1} mm",
            self.step, self.kind, self.moves_mm
        )
    }
}

/// A plan compiled to a device: joint positions and velocities at every plan sample, timed
/// within the limits.
#[derive(Clone, Debug, PartialEq)]
pub struct Compiled {
    /// The device's joints, in trajectory order.
    pub joints: Vec<Joint>,
    /// Which joints are prismatic (mm in here, metres in the ROS exports).
    pub prismatic: Vec<bool>,
    /// Where the plan's world origin (palm 1's surface centre at the start) sits in the cell, mm.
    pub placement_mm: [f64; 2],
    /// For the Zebra cell, each arm's elbow branch.
    pub elbows: Option<[Elbow; 2]>,
    /// The time of each point, s.
    pub times_s: Vec<f64>,
    /// The joint positions at each point (rad or mm).
    pub positions: Vec<Vec<f64>>,
    /// The joint velocities at each point (rad/s or mm/s).
    pub velocities: Vec<Vec<f64>>,
    /// The step of each point.
    pub step_of: Vec<usize>,
    /// Each step's kind.
    pub kinds: Vec<String>,
    /// Each step's palm controller, as the plan states it.
    pub controllers: Vec<Option<ControllerJson>>,
    /// Palm 2's angle (its outward normal's, degrees, in the plan's world and the cell's) at
    /// each point, `None` while it is away.
    pub palm2_phi_deg: Vec<Option<f64>>,
    /// The smallest distance of any joint from its limits over the trajectory, as a fraction
    /// of its range.
    pub min_margin: f64,
    /// The peak velocity and acceleration as fractions of their limits.
    pub peaks: Peaks,
}

impl Compiled {
    /// The device's palm poses (cell, mm and degrees) at point `k`, by forward kinematics.
    pub fn palm_poses(&self, device: &Device, k: usize) -> [[f64; 3]; 2] {
        let q = &self.positions[k];
        match device {
            Device::Zebra(cell) => std::array::from_fn(|i| {
                let p = cell.arms[i].forward([q[3 * i], q[3 * i + 1], q[3 * i + 2]]);
                [p[0], p[1], p[2].to_degrees()]
            }),
            Device::FourDof(d) => [
                [d.pivot_mm[0], d.pivot_mm[1], q[0].to_degrees()],
                [q[1], q[2], q[3].to_degrees()],
            ],
        }
    }

    /// How far forward kinematics of the compiled joints puts each palm from the plan's pose,
    /// over every sample where the palm is present: the largest distance, mm, and the largest
    /// angle, degrees.
    pub fn tracking_error(&self, device: &Device, path: &PalmPath) -> (f64, f64) {
        let mut worst = (0.0f64, 0.0f64);
        for (k, s) in path.samples.iter().enumerate() {
            let got = self.palm_poses(device, k);
            for (i, want) in s.palms.iter().enumerate() {
                let Some(want) = want else { continue };
                let mm = (got[i][0] - want[0] - self.placement_mm[0])
                    .hypot(got[i][1] - want[1] - self.placement_mm[1]);
                let d = (got[i][2] - want[2]).rem_euclid(360.0);
                worst = (worst.0.max(mm), worst.1.max(d.min(360.0 - d)));
            }
        }
        worst
    }
}

/// One arm's joint path at a placement, or where it first fails.
struct ArmPath {
    q: Vec<[f64; 3]>,
    elbow: Elbow,
    /// The smallest joint margin (negative when a limit is broken).
    margin: f64,
    /// The first failing sample: its index, the joint and the reason.
    failure: Option<(usize, String, String)>,
    failing: usize,
}

/// The margin an out-of-reach sample counts as: worse than any joint limit broken by less
/// than a whole range.
fn reach_margin(e: &OutOfReach) -> f64 {
    let [lo, hi] = e.reach_mm;
    -1.0 - (lo - e.wrist_mm).max(e.wrist_mm - hi) / (hi - lo).max(1.0)
}

fn arm_path(arm: &Arm, poses: &[[f64; 3]], offset: [f64; 2], elbow: Elbow) -> ArmPath {
    let joints = arm.joints();
    let mut q = Vec::with_capacity(poses.len());
    let mut margin = f64::INFINITY;
    let mut failure = None;
    let mut failing = 0;
    let mut reach = vec![None; poses.len()];
    for (i, p) in poses.iter().enumerate() {
        let cell = [p[0] + offset[0], p[1] + offset[1], p[2].to_radians()];
        match arm.inverse(cell, elbow) {
            Ok(angles) => q.push(angles),
            Err(e) => {
                reach[i] = Some(e);
                q.push([f64::NAN; 3]);
            }
        }
    }
    // The wrist's whole turns are free at the start: centre its path in its range.
    let (lo, hi) = q
        .iter()
        .filter(|a| a[2].is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), a| {
            (l.min(a[2]), h.max(a[2]))
        });
    if lo.is_finite() {
        let w = &arm.wrist;
        let turns = (((w.lower + w.upper) - (lo + hi)) / 2.0 / TAU).round();
        for a in &mut q {
            a[2] += turns * TAU;
        }
    }
    for (i, a) in q.iter().enumerate() {
        let (m, why) = match &reach[i] {
            Some(e) => (
                reach_margin(e),
                Some((
                    arm.elbow.name.clone(),
                    format!(
                        "{} cannot reach: its wrist would be {:.0} mm from the shoulder, and \
                         the arm reaches {:.0} to {:.0} mm",
                        arm.elbow.name,
                        e.wrist_mm,
                        arm.reach_mm()[0],
                        arm.reach_mm()[1]
                    ),
                )),
            ),
            None => {
                let (k, m) = (0..3)
                    .map(|k| (k, joints[k].margin(a[k])))
                    .min_by(|x, y| x.1.total_cmp(&y.1))
                    .expect("three joints");
                let j = joints[k];
                let why = (m < 0.0).then(|| {
                    let (side, limit) = if a[k] < j.lower {
                        ("lower", j.lower)
                    } else {
                        ("upper", j.upper)
                    };
                    (
                        j.name.clone(),
                        format!(
                            "{} would be at {:.3} rad, beyond its {side} limit {limit:.3} rad",
                            j.name, a[k]
                        ),
                    )
                });
                (m, why)
            }
        };
        margin = margin.min(m);
        if let Some((joint, reason)) = why {
            failing += 1;
            if failure.is_none() {
                failure = Some((i, joint, reason));
            }
        }
    }
    ArmPath {
        q,
        elbow,
        margin,
        failure,
        failing,
    }
}

/// The better branch of one arm at a placement: the larger smallest margin.
fn best_arm(arm: &Arm, poses: &[[f64; 3]], offset: [f64; 2]) -> ArmPath {
    let a = arm_path(arm, poses, offset, Elbow::Negative);
    let b = arm_path(arm, poses, offset, Elbow::Positive);
    if b.margin > a.margin {
        b
    } else {
        a
    }
}

/// Whether the cell reaches every palm pose of `path` with the plan's origin at `placement`,
/// each arm on the elbow-negative branch (the one the default elbow range favours).
///
/// A planner judge asks this of each step on its own, and each step's wrist turns are chosen
/// for that step. With a wrist range of at most one turn (the default's), a reachable pose
/// has only one winding, so the steps agree; with a wider wrist, `compile` checks the whole
/// plan again.
pub fn zebra_reaches(cell: &ZebraCell, path: &PalmPath, placement: [f64; 2]) -> bool {
    (0..2).all(|i| {
        path.held(i).is_none_or(|poses| {
            arm_path(&cell.arms[i], &poses, placement, Elbow::Negative)
                .failure
                .is_none()
        })
    })
}

/// Every `stride`-th pose, and the last.
fn thinned(poses: &[[f64; 3]], stride: usize) -> Vec<[f64; 3]> {
    let mut out: Vec<[f64; 3]> = poses.iter().step_by(stride).copied().collect();
    if let Some(last) = poses.last() {
        out.push(*last);
    }
    out
}

/// Which of `candidates`, placements of the plan's origin, let the cell reach every palm pose
/// of `path` ([`zebra_reaches`]): their indices, in order.
pub fn reaching_placements(
    cell: &ZebraCell,
    path: &PalmPath,
    candidates: &[[f64; 2]],
) -> Vec<usize> {
    // Most candidates miss the first pose already, and that is one inverse kinematics per
    // arm to find out.
    let first = PalmPath {
        samples: path.samples.iter().take(1).copied().collect(),
        kinds: path.kinds.iter().take(1).cloned().collect(),
        ends: vec![0],
        controllers: path.controllers.iter().take(1).cloned().collect(),
    };
    (0..candidates.len())
        .filter(|&k| {
            zebra_reaches(cell, &first, candidates[k]) && zebra_reaches(cell, path, candidates[k])
        })
        .collect()
}

/// Chooses where the plan's origin goes in the cell: the placement whose worst joint margin
/// (over both arms and every sample) is largest, found on a coarse grid over a thinned
/// trajectory and refined on the whole one.
fn place(cell: &ZebraCell, poses: &[Vec<[f64; 3]>; 2]) -> [f64; 2] {
    let score = |offset: [f64; 2], poses: &[Vec<[f64; 3]>; 2]| {
        (0..2)
            .map(|i| best_arm(&cell.arms[i], &poses[i], offset).margin)
            .fold(f64::INFINITY, f64::min)
    };
    let coarse: [Vec<[f64; 3]>; 2] = std::array::from_fn(|i| thinned(&poses[i], 16));
    let ([x0, y0], [x1, y1]) = placement_box(cell);
    let grid = 24usize;
    let mut best = ([0.5 * (x0 + x1), 0.5 * (y0 + y1)], f64::NEG_INFINITY);
    for a in 0..=grid {
        for b in 0..=grid {
            let offset = [
                x0 + (x1 - x0) * a as f64 / grid as f64,
                y0 + (y1 - y0) * b as f64 / grid as f64,
            ];
            let s = score(offset, &coarse);
            if s > best.1 {
                best = (offset, s);
            }
        }
    }
    // Refine by pattern search on the whole trajectory, from half a grid cell down to 1 mm.
    let refine = |from: [f64; 2]| {
        let mut step = 0.5 * ((x1 - x0) / grid as f64).max((y1 - y0) / grid as f64);
        let mut at = (from, score(from, poses));
        while step >= 1.0 {
            let mut moved = false;
            for d in [[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]] {
                let offset = [at.0[0] + d[0] * step, at.0[1] + d[1] * step];
                let s = score(offset, poses);
                if s > at.1 {
                    at = (offset, s);
                    moved = true;
                }
            }
            if !moved {
                step /= 2.0;
            }
        }
        at
    };
    let mut at = refine(best.0);
    if at.1 < 0.0 {
        // The coarse grid can miss a narrow region where the plan fits. The planner's judge
        // tries the finer grid of `placement_grid`, so a plan it accepted fits at one of its
        // points: start from the best of those whose first poses the arms reach.
        let first: [Vec<[f64; 3]>; 2] = std::array::from_fn(|i| poses[i][..1].to_vec());
        let fine = placement_grid(cell, PLACEMENT_GRID_MM)
            .into_iter()
            .filter(|&o| score(o, &first) >= 0.0)
            .map(|o| (o, score(o, poses)))
            .max_by(|a, b| a.1.total_cmp(&b.1));
        if let Some((o, _)) = fine.filter(|f| f.1 > at.1) {
            at = refine(o);
        }
    }
    // A whole millimetre reads better, unless it costs margin the plan needs.
    let rounded = at.0.map(f64::round);
    if score(rounded, poses) >= at.1.min(0.0) {
        rounded
    } else {
        at.0
    }
}

/// Compiles a palm trajectory to `device`.
pub fn compile(path: &PalmPath, device: &Device) -> Result<Compiled, CompileError> {
    if path.samples.is_empty() || path.ends.is_empty() {
        return Err(CompileError::Empty);
    }
    let n = path.samples.len();
    let (positions, placement_mm, elbows, min_margin) = match device {
        Device::Zebra(cell) => zebra_positions(path, cell)?,
        Device::FourDof(d) => four_dof_positions(path, d)?,
    };
    let joints: Vec<&Joint> = device.joints();
    // Every step starts and ends at rest, as the plan's quasi-static steps do.
    let mut rest = vec![false; n];
    for &e in &path.ends {
        rest[e.min(n - 1)] = true;
    }
    rest[0] = true;
    let min_dt: Vec<f64> = path.samples[1..].iter().map(|s| s.dt_s).collect();
    let (h, velocities) = time_scale(&positions, &min_dt, &rest, &joints);
    let mut times_s = vec![0.0];
    for d in &h {
        times_s.push(times_s[times_s.len() - 1] + d);
    }
    let peaks = check_limits(&times_s, &positions, &velocities, &joints)?;
    Ok(Compiled {
        joints: joints.into_iter().cloned().collect(),
        prismatic: (0..device.joints().len())
            .map(|k| device.is_prismatic(k))
            .collect(),
        placement_mm,
        elbows,
        times_s,
        positions,
        velocities,
        step_of: (0..n).map(|i| path.step_of(i)).collect(),
        kinds: path.kinds.clone(),
        controllers: path.controllers.clone(),
        palm2_phi_deg: path
            .samples
            .iter()
            .map(|s| s.palms[1].map(|p| p[2]))
            .collect(),
        min_margin,
        peaks,
    })
}

type Positions = (Vec<Vec<f64>>, [f64; 2], Option<[Elbow; 2]>, f64);

fn unreachable(
    path: &PalmPath,
    palm: usize,
    sample: usize,
    joint: String,
    reason: String,
    placement_mm: [f64; 2],
    failing: usize,
) -> CompileError {
    let step = path.step_of(sample);
    CompileError::Unreachable(Box::new(Unreachable {
        step,
        kind: path.name(step),
        t_s: path.samples[..=sample].iter().map(|s| s.dt_s).sum(),
        palm,
        joint,
        reason,
        placement_mm,
        failing,
        samples: path.samples.len(),
    }))
}

/// Where [`compile`] puts the plan's origin in the cell for `path`, mm.
pub fn placement(cell: &ZebraCell, path: &PalmPath) -> [f64; 2] {
    place(cell, &held_poses(cell, path))
}

/// Both palms' poses at every sample, held while away; a palm that never appears is held in
/// the middle of its arm's ranges.
fn held_poses(cell: &ZebraCell, path: &PalmPath) -> [Vec<[f64; 3]>; 2] {
    std::array::from_fn(|i| {
        path.held(i).unwrap_or_else(|| {
            // A palm that never appears: its arm holds a pose in the middle of its ranges.
            let arm = &cell.arms[i];
            let mid = arm.joints().map(|j| 0.5 * (j.lower + j.upper));
            let p = arm.forward(mid);
            vec![[p[0], p[1], p[2].to_degrees()]; path.samples.len()]
        })
    })
}

fn zebra_positions(path: &PalmPath, cell: &ZebraCell) -> Result<Positions, CompileError> {
    let poses = held_poses(cell, path);
    let placement = place(cell, &poses);
    let arms: [ArmPath; 2] = std::array::from_fn(|i| best_arm(&cell.arms[i], &poses[i], placement));
    for (i, a) in arms.iter().enumerate() {
        if let Some((sample, joint, reason)) = &a.failure {
            return Err(unreachable(
                path,
                i + 1,
                *sample,
                joint.clone(),
                reason.clone(),
                placement,
                a.failing,
            ));
        }
    }
    let positions = (0..path.samples.len())
        .map(|k| arms.iter().flat_map(|a| a.q[k]).collect())
        .collect();
    Ok((
        positions,
        placement,
        Some([arms[0].elbow, arms[1].elbow]),
        arms[0].margin.min(arms[1].margin),
    ))
}

/// The steps in which palm 1's surface centre moves by more than [`TRACK_MM`] from where it
/// was when the step started: the steps the four-DOF device, whose palm 1 only turns about a
/// fixed point, cannot execute.
pub fn steps_needing_freedom(path: &PalmPath) -> Vec<FreedomStep> {
    let held = match path.held(0) {
        Some(h) => h,
        None => return Vec::new(),
    };
    let mut out: Vec<FreedomStep> = Vec::new();
    for (step, &end) in path.ends.iter().enumerate() {
        let start = if step == 0 { 0 } else { path.ends[step - 1] };
        let from = held[start.min(held.len() - 1)];
        let moves_mm = held[start..=end.min(held.len() - 1)]
            .iter()
            .map(|p| (p[0] - from[0]).hypot(p[1] - from[1]))
            .fold(0.0, f64::max);
        if moves_mm > TRACK_MM {
            out.push(FreedomStep {
                step,
                kind: path.name(step),
                moves_mm,
            });
        }
    }
    out
}

fn four_dof_positions(path: &PalmPath, d: &FourDof) -> Result<Positions, CompileError> {
    let needs = steps_needing_freedom(path);
    if !needs.is_empty() {
        return Err(CompileError::NeedsFreedom(needs));
    }
    let n = path.samples.len();
    let palm1 = path.held(0).unwrap_or_else(|| vec![[0.0, 0.0, 90.0]; n]);
    // Palm 1's centre is the pivot: that fixes the placement.
    let placement = [d.pivot_mm[0] - palm1[0][0], d.pivot_mm[1] - palm1[0][1]];
    let palm2 = path.held(1).unwrap_or_else(|| {
        let mid = |j: &Joint| 0.5 * (j.lower + j.upper);
        vec![
            [
                mid(&d.palm2_x) - placement[0],
                mid(&d.palm2_y) - placement[1],
                mid(&d.palm2_phi).to_degrees(),
            ];
            n
        ]
    });
    let joints = d.joints();
    let mut margin = f64::INFINITY;
    let mut positions = Vec::with_capacity(n);
    let mut first: Option<(usize, usize, usize, f64)> = None;
    let mut failing = 0;
    for k in 0..n {
        let q = vec![
            palm1[k][2].to_radians(),
            palm2[k][0] + placement[0],
            palm2[k][1] + placement[1],
            palm2[k][2].to_radians(),
        ];
        let mut fails = false;
        for (j, joint) in joints.iter().enumerate() {
            let m = joint.margin(q[j]);
            margin = margin.min(m);
            if m < 0.0 {
                fails = true;
                if first.is_none() {
                    first = Some((k, j, if j == 0 { 1 } else { 2 }, q[j]));
                }
            }
        }
        failing += usize::from(fails);
        positions.push(q);
    }
    if let Some((k, j, palm, value)) = first {
        let joint = joints[j];
        let unit = if j == 1 || j == 2 { "mm" } else { "rad" };
        let (side, limit) = if value < joint.lower {
            ("lower", joint.lower)
        } else {
            ("upper", joint.upper)
        };
        return Err(unreachable(
            path,
            palm,
            k,
            joint.name.clone(),
            format!(
                "{} would be at {value:.3} {unit}, beyond its {side} limit {limit:.3} {unit}",
                joint.name
            ),
            placement,
            failing,
        ));
    }
    Ok((positions, placement, None, margin))
}
