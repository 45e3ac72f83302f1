//! The start of every plan: the TILT to palm 1's friction angle plus the task's margin, the
//! palm 2 angles that catch the sliding part in a two-palm equilibrium, and the slices the
//! search then works in ([`planner_start`]).

use num_rational::BigRational;
use num_traits::Signed;

use super::events::SliceStack;
use super::no_plan::{CatchMiss, PlanError};
use super::options::PlanOptions;
use super::pickup::pushes;
use crate::algebra::to_f64 as f;
use crate::algebra::{Angle, KernelChoice};
use crate::mechanics::{edge_rest_by, ContactKind, EdgeRest, StaticLabel};
use crate::plan::pessimistic;
use crate::plan::Step;
use crate::plan::{horizontal, resting_orientation, ANGLE_TOLERANCE_DEG};
use crate::plan::{Config, MotionCache};
use crate::plan::{Kinematics, State, CLEARANCE_MM};
use crate::task::Task;

/// The palm 2 angles tried for the catch, in order: the wall square to palm 1 first, then a
/// fan from shallow to steep. The angles are rational (from degrees, exactly as reported).
pub(super) fn catch_angles(phi1: &Angle) -> Vec<Angle> {
    let mut out = vec![phi1
        .checked_add(&Angle::from_tan_half(BigRational::from_integer(1.into())))
        .expect("rational angles add")];
    for deg in (105..=255).step_by(15) {
        let a = Angle::dyadic_near_degrees(deg as f64, ANGLE_TOLERANCE_DEG);
        if !out.contains(&a) {
            out.push(a);
        }
    }
    out
}

/// The configuration after the TILT: palm 1 at its friction angle plus the task's margin,
/// the part turned with it, palm 2 not chosen yet.
pub(super) fn tilted(task: &Task, mu1: &BigRational) -> Result<(Angle, Angle), PlanError> {
    let friction_deg = f(mu1).atan().to_degrees();
    let margin = f(&task.margins.tilt_deg);
    let start = resting_orientation(&task.part, task.start_edge);
    let target = -(friction_deg + margin);
    let minus_90 = Angle::from_tan_half(BigRational::from_integer((-1).into()));
    let after = |phi1: &Angle| {
        let tilt = phi1.checked_add(&minus_90).expect("rational angles add");
        start.checked_add(&tilt).expect("rational angles add")
    };
    // Every configuration until palm 1 regrips has the catch's θ and φ₁, so both should be
    // exact in f64, where the kernel's fastest filter decides: the palm angle nearest the
    // target (within TILT_SLACK_DEG, never below it) whose tan-half and the part's are both
    // dyadic, with the shortest denominators.
    let dyadic = |a: &Angle| match a.projective_rational_tan_half() {
        Some(Some(t)) => t.denom().trailing_zeros() == Some(t.denom().bits() - 1),
        Some(None) => true,
        None => false,
    };
    let lo = target - TILT_SLACK_DEG;
    let tan_half = |deg: f64| ((90.0 + deg).to_radians() / 2.0).tan();
    // An edge of irrational length rests at an orientation whose tan-half is irrational (its
    // tangent is rational), and so is θ after any rational TILT: no pair is dyadic.
    let rational_start = start.projective_rational_tan_half().is_some();
    if rational_start {
        for k in 2..=16u32 {
            let scale = f64::from(1u32 << k);
            let (a, b) = (tan_half(lo) * scale, tan_half(target) * scale);
            let mut best: Option<(f64, Angle)> = None;
            for n in (a.ceil() as i64)..=(b.floor() as i64) {
                let phi1 = Angle::from_tan_half(BigRational::new(n.into(), (1i64 << k).into()));
                let theta = after(&phi1);
                let miss = (phi1.to_degrees() - 90.0 - target).abs();
                if dyadic(&theta) && best.as_ref().is_none_or(|(m, _)| miss < *m) {
                    best = Some((miss, phi1));
                }
            }
            if let Some((_, phi1)) = best {
                return Ok((after(&phi1), phi1));
            }
        }
    }
    // Without such a pair, the shortest dyadic palm angle within ANGLE_TOLERANCE_DEG of the
    // target, which may fall that little short of it: the TILT's slide is still decided
    // exactly, at μ₁ times the friction factor.
    let phi1 = horizontal().checked_add(&Angle::dyadic_near_degrees(target, ANGLE_TOLERANCE_DEG));
    let phi1 = phi1.expect("rational angles add");
    Ok((after(&phi1), phi1))
}

/// How much further than its friction angle plus the task's margin the TILT may go, degrees,
/// to find exact-in-f64 angles for the catch.
pub(super) const TILT_SLACK_DEG: f64 = 0.5;

/// Where the TILT leaves the part, `(θ, φ₁)`, after checking that the part rests on the start
/// edge and that tilting palm 1 slides it (with the friction factor's higher μ₁).
pub(super) fn tilt_start(task: &Task, kernel: KernelChoice) -> Result<(Angle, Angle), PlanError> {
    let mu1_high = &task.friction[0] * &task.margins.friction_factor;
    let task = &pessimistic(task);
    let part = &task.part;
    match edge_rest_by(
        kernel,
        part,
        task.start_edge,
        &horizontal(),
        &task.friction[0],
    ) {
        Some(EdgeRest::Rests) => {}
        other => {
            return Err(PlanError::StartUnstable(
                other.unwrap_or(EdgeRest::NotUnder),
            ))
        }
    }
    fits_palm_1(task)?;
    let (theta_c, phi1_t) = tilted(task, &mu1_high)?;
    match edge_rest_by(kernel, part, task.start_edge, &phi1_t, &mu1_high) {
        Some(EdgeRest::Slides) => {}
        other => {
            let rest = other.unwrap_or(EdgeRest::NotUnder);
            let tilt_deg = 90.0 - phi1_t.to_degrees();
            return Err(PlanError::TiltDoesNotSlide {
                rest,
                tips_deg: (rest == EdgeRest::Tips)
                    .then(|| tipping_deg(task, kernel, tilt_deg, &mu1_high)),
                tilt_deg,
                friction_deg: f(&mu1_high).atan().to_degrees(),
            });
        }
    }
    Ok((theta_c, phi1_t))
}

/// The tilt from horizontal, degrees, at which the part starts to tip off its start edge as
/// palm 1 turns towards `tilt_deg`, where it tips: the exact rest test bisected to 0.01°. For
/// the answer of no plan only; the TILT itself is decided at its own angle.
fn tipping_deg(task: &Task, kernel: KernelChoice, tilt_deg: f64, mu1: &BigRational) -> f64 {
    let tips = |deg: f64| {
        let phi = Angle::dyadic_near_degrees(90.0 - deg, ANGLE_TOLERANCE_DEG);
        edge_rest_by(kernel, &task.part, task.start_edge, &phi, mu1) == Some(EdgeRest::Tips)
    };
    let (mut holds, mut tipped) = (0.0, tilt_deg);
    while (tipped - holds).abs() > 0.01 {
        let mid = (holds + tipped) / 2.0;
        if tips(mid) {
            tipped = mid;
        } else {
            holds = mid;
        }
    }
    tipped
}

/// Refuses a start edge longer than palm 1 can hold flush: every contact keeps
/// [`CLEARANCE_MM`] from the palm's ends, so a flush edge covers at most the palm's length less
/// twice that. Decided exactly, on the squared lengths.
fn fits_palm_1(task: &Task) -> Result<(), PlanError> {
    // The clearance is a whole number of millimetres: the rational is exactly it.
    let clearance = BigRational::from_float(CLEARANCE_MM).expect("a finite clearance");
    let usable = &task.palm_length_mm[0] - clearance * BigRational::from_integer(2.into());
    let [dx, dy] = task.part.edge_vector(task.start_edge);
    let edge2 = &dx * &dx + &dy * &dy;
    if usable.is_positive() && edge2 <= &usable * &usable {
        return Ok(());
    }
    Err(PlanError::StartEdgeTooLong {
        edge_mm: f(&edge2).sqrt(),
        palm_mm: f(&task.palm_length_mm[0]),
        usable_mm: f(&usable),
    })
}

/// The planner's slices: the critical-event slices, the start and goal orientations, the
/// catch orientation `theta_c`, and one every [`PlanOptions::slice_spacing_deg`].
pub(super) fn planner_stack(task: &Task, theta_c: &Angle, options: &PlanOptions) -> SliceStack {
    let mut extra = vec![theta_c.clone()];
    let spacing = options.slice_spacing_deg;
    if spacing > 0.0 {
        let count = (360.0 / spacing).ceil() as usize;
        extra.extend(
            (0..count).map(|k| {
                Angle::dyadic_near_degrees(-180.0 + spacing * k as f64, ANGLE_TOLERANCE_DEG)
            }),
        );
    }
    SliceStack::with_orientations(task, &extra, options.kernel)
}

/// The state after the TILT when palm 2, waiting at `catch`, catches the part: palm 1 flush
/// on the start edge and palm 2 on a vertex off it (at one of the edge's ends the palms would
/// meet in the corner), in a two-palm equilibrium decided exactly, the replayed TILT keeping
/// to the palms. Otherwise why not.
pub(super) fn caught(
    task: &Task,
    memo: &MotionCache,
    kin: &Kinematics,
    catch: &Config,
    gap_mm: f64,
) -> Result<Result<State, CatchMiss>, PlanError> {
    let (label, cs) = memo.outcome(catch)?;
    let off_edge = match cs.as_slice() {
        [ContactKind::Edge(e), ContactKind::Vertex(v)] => {
            *e == task.start_edge && !ContactKind::Edge(*e).vertices(task.part.len()).contains(v)
        }
        _ => false,
    };
    if !off_edge || !matches!(label, StaticLabel::Equilibrium(_)) {
        return Ok(Err(CatchMiss::NoEquilibrium));
    }
    Ok(kin
        .tilt(catch, gap_mm)
        .map(|(_, state)| state)
        .map_err(CatchMiss::Unplaceable))
}

/// A start of the search, as [`planner_start`] gives it: the TILT's catch, the steps that
/// reach it, and the state after them.
pub type Start = (Config, Vec<Step>, State);

/// The steps that bring the part from its start to `catch`: the TILT, after the first of
/// `pushes` whose pick-up reaches the TILT's start when the part starts on a table. `None`
/// when none does.
pub(super) fn steps_to(
    kin: &Kinematics,
    pushes: Option<&[Config]>,
    catch: &Config,
    gap_mm: f64,
) -> Option<Vec<Step>> {
    let tilt = Step::Tilt {
        catch: catch.clone(),
    };
    let Some(pushes) = pushes else {
        return Some(vec![tilt]);
    };
    let at = pushes
        .iter()
        .find(|at| kin.pickup(at, catch, gap_mm).is_ok())?;
    Some(vec![Step::Push { at: at.clone() }, tilt])
}

/// Where the planner starts, for other planners to start from the same place (the grid
/// baseline of `compare`): the TILT's catches the planner accepts, in the order it tries
/// them (palm 1 at its friction angle plus the tilt margin, the part turned with it, palm 2
/// at each waiting angle that catches the part), each with the steps that reach it (the
/// TILT, after the PUSH off the table when the part starts on one) and the replayed state
/// after the TILT, and the planner's slice stack (nothing decomposed yet), all decided by
/// `options.kernel`. Fails as [`plan`](super::plan) does when the start does not rest, the TILT does not
/// slide the part, or no PUSH gets it off its table.
pub fn planner_start(
    task: &Task,
    options: &PlanOptions,
) -> Result<(Vec<Start>, SliceStack), PlanError> {
    options.validate()?;
    let (theta_c, phi1_t) = tilt_start(task, options.kernel)?;
    let pushes = pushes(task, options.kernel)?;
    let task = &pessimistic(task);
    let stack = planner_stack(task, &theta_c, options);
    let (memo, kin) = (
        MotionCache::with_kernel(task, options.kernel),
        Kinematics::new(task),
    );
    let mut catches = Vec::new();
    for phi2 in catch_angles(&phi1_t) {
        let catch = Config {
            theta: theta_c.clone(),
            phi: [phi1_t.clone(), phi2],
        };
        let Ok(state) = caught(task, &memo, &kin, &catch, options.catch_gap_mm)? else {
            continue;
        };
        if let Some(steps) = steps_to(&kin, pushes.as_deref(), &catch, options.catch_gap_mm) {
            catches.push((catch, steps, state));
        }
    }
    Ok((catches, stack))
}
