//! Building a funnel plan: the corner tumble run in the engine, then the cradle's steps,
//! sampled into the plan file's trajectory with the palms kept apart throughout
//! ([`funnel_plan`]).

use num_traits::ToPrimitive;

use crate::check::check_clearance;
use crate::plan::{PartJson, PoseJson};
use crate::sim::{execute, ExecuteOptions, ExecutionFailure, Perturbation};
use crate::task::Task;

use super::cradle::cradle;
use super::geometry::{
    add, angle, dot, palm_body, quad_distance, scale, sub, turned, unit, Outline, V2,
};
use super::trajectory::{count, Builder};
use super::{
    Funnel, FunnelError, FunnelOptions, Pivot, BACK_AWAY_MM, DT_S, HOLD_S, PALM_CLEARANCE_MM,
    WALL_CLEARANCE_MM,
};

/// Where the corner forms, from the crease: palm 1's centre and the part's centre of mass,
/// with the part's orientation, before the corner turns.
struct Placement {
    palm1: V2,
    com: V2,
    theta: f64,
}

/// The part on its start edge on horizontal palm 1, the start edge's end nearer the wall
/// `from_crease_mm` from the crease, and palm 1 running on `palm1_past_crease_mm` past it.
fn placement(task: &Task, part: &Outline, o: &FunnelOptions) -> Placement {
    let s = o.side.sign();
    let (a, e) = part.ends(task.start_edge);
    let theta = -angle(sub(e, a));
    // The start edge's end nearer the wall, from the crease.
    let near = turned(if s > 0.0 { e } else { a }, theta);
    Placement {
        palm1: [s * (o.palm1_past_crease_mm - half(task, 0)), 0.0],
        com: [-s * o.from_crease_mm - near[0], -near[1]],
        theta,
    }
}

/// Palm 2 as the corner's wall, from the crease: its centre and its normal's angle. The wall
/// rises from the crease at the corner angle from the floor.
fn wall(task: &Task, o: &FunnelOptions) -> (V2, f64) {
    let s = o.side.sign();
    let wall_deg = if s > 0.0 {
        180.0 - o.corner_deg
    } else {
        o.corner_deg
    };
    (
        scale(unit(wall_deg), o.wall_gap_mm + half(task, 1)),
        wall_deg + s * 90.0,
    )
}

/// Half palm `i`'s length, mm.
fn half(task: &Task, i: usize) -> f64 {
    task.palm_length_mm[i].to_f64().unwrap_or(0.0) / 2.0
}

/// The least `from_crease_mm` at which the corner of `o` starts every vertex of the part at
/// least [`WALL_CLEARANCE_MM`] inside its wall: each vertex's depth inside the wall grows
/// with the part's distance from the crease, at the sine of the corner angle.
pub(super) fn least_from_crease(task: &Task, o: &FunnelOptions) -> f64 {
    let part = Outline::new(task);
    let at = placement(
        task,
        &part,
        &FunnelOptions {
            from_crease_mm: 0.0,
            ..o.clone()
        },
    );
    let n2 = unit(wall(task, o).1);
    let per_mm = -o.side.sign() * n2[0];
    part.v
        .iter()
        .map(|&v| (WALL_CLEARANCE_MM - dot(add(at.com, turned(v, at.theta)), n2)) / per_mm)
        .fold(0.0, f64::max)
}

/// The corner's tumble: the part on its start edge on horizontal palm 1, the wall at one
/// end; the corner turns by `turn_deg` about its crease and back; palm 2 backs away.
pub(super) fn tumble(
    task: &Task,
    part: &Outline,
    o: &FunnelOptions,
    b: &mut Builder,
) -> Result<(), FunnelError> {
    let Placement {
        palm1,
        com: com0,
        theta: theta0,
    } = placement(task, part, o);
    let (palm2, phi2) = wall(task, o);
    // The wall must start clear of the part: every vertex on its inner side.
    let n2 = unit(phi2);
    for (k, &v) in part.v.iter().enumerate() {
        let depth = dot(add(com0, turned(v, theta0)), n2);
        if depth < WALL_CLEARANCE_MM {
            return Err(FunnelError::BadOption {
                field: "from_crease_mm",
                reason: format!(
                    "{} leaves vertex {k} {:.1} mm from palm 2's wall at the start (at least \
                     {WALL_CLEARANCE_MM} mm): start the part farther from the crease",
                    o.from_crease_mm, depth
                ),
            });
        }
    }
    // About the crease; the builder shifts it to turn about palm 1's centre (`Pivot`).
    let at = |alpha: f64, away: f64, present: bool| {
        let p1 = turned(palm1, alpha);
        let p2 = sub(turned(palm2, alpha), scale(unit(phi2 + alpha), away));
        let c = turned(com0, alpha);
        (
            Some(PoseJson {
                x_mm: p1[0],
                y_mm: p1[1],
                phi_deg: 90.0 + alpha,
            }),
            present.then_some(PoseJson {
                x_mm: p2[0],
                y_mm: p2[1],
                phi_deg: phi2 + alpha,
            }),
            PartJson {
                x_mm: c[0],
                y_mm: c[1],
                theta_deg: theta0 + alpha,
            },
        )
    };
    let turn = -o.side.sign() * o.turn_deg;
    let n = count(turn, o.turn_rate_deg_s * DT_S);
    let hold = (HOLD_S / DT_S) as usize;
    for (k, (from, to)) in [(0.0, turn), (turn, 0.0)].into_iter().enumerate() {
        for i in usize::from(k > 0)..=n {
            let (p1, p2, c) = at(from + (to - from) * i as f64 / n as f64, 0.0, true);
            b.push(p1, p2, c);
        }
        for _ in 0..hold {
            let (p1, p2, c) = at(to, 0.0, true);
            b.push(p1, p2, c);
        }
        let what = if k == 0 {
            format!(
                "TUMBLE: the corner of palms 1 and 2 turns {:.0}° about {}",
                o.turn_deg,
                o.pivot.point()
            )
        } else {
            "TUMBLE: the corner turns back until palm 1 is horizontal".to_string()
        };
        b.end_step("TUMBLE", what, true);
    }
    let n = count(BACK_AWAY_MM, 1.2);
    for i in 1..=n {
        let (p1, p2, c) = at(0.0, BACK_AWAY_MM * i as f64 / n as f64, true);
        b.push(p1, p2, c);
    }
    b.end_step("RELEASE", "palm 2 backs away from the corner".into(), false);
    Ok(())
}

/// Builds the funnel plan for `task`: the tumble, and the cradle when the tumble's edge is
/// next to the goal edge. The nominal world decides where the tumble leaves the part.
pub fn funnel_plan(task: &Task, o: &FunnelOptions) -> Result<Funnel, FunnelError> {
    o.validate()?;
    if task.table.is_some() {
        return Err(FunnelError::StartsOnTable);
    }
    let part = Outline::new(task);
    let mut b = Builder {
        samples: vec![],
        steps: vec![],
        pin_palm1: o.pivot == Pivot::Palm1Centre,
        turn_rate_deg_s: o.turn_rate_deg_s,
    };
    tumble(task, &part, o, &mut b)?;
    // Where the nominal tumble leaves the part: run it with palm 2 gone at the end.
    let mut probe = b.file(task, o);
    let mut gone = b.last().clone();
    gone.t_s += DT_S;
    gone.palm2 = None;
    probe.trajectory.push(gone);
    probe
        .steps
        .last_mut()
        .expect("the tumble has steps")
        .trajectory_end += 1;
    let nominal = execute(&probe, &Perturbation::default(), &ExecuteOptions::default())?;
    // The tumble's expected poses are the nominal run's.
    for (s, sim) in b.samples.iter_mut().zip(&nominal.samples) {
        s.part = PartJson {
            x_mm: sim.part.x_mm,
            y_mm: sim.part.y_mm,
            theta_deg: sim.part.angle_deg,
        };
    }
    let rest = nominal.final_pose;
    let edge = match &nominal.failure {
        None => task.goal_edge,
        Some(ExecutionFailure::WrongEdge { edge }) => *edge,
        Some(f) => return Err(FunnelError::Tumble(f.to_string())),
    };
    let cradle = if edge == task.goal_edge {
        leave(&mut b);
        None
    } else {
        // The resting orientation exactly, and the centre of mass above palm 1's surface.
        let theta = Outline::theta_for(part.normal_deg(edge));
        let lowest = part
            .v
            .iter()
            .map(|&v| turned(v, theta)[1])
            .fold(f64::INFINITY, f64::min);
        let floor = b.last().palm1.as_ref().map_or(0.0, |p| p.y_mm);
        let com = [rest.x_mm, floor - lowest];
        Some(cradle(task, &part, edge, com, theta, &mut b)?)
    };
    palms_apart(task, &b)?;
    let plan = b.file(task, o);
    // A plan never commands interference: not even the engine's own contact depth, in the
    // tumble whose expected poses are its nominal run's.
    check_clearance(&plan, task).map_err(|e| FunnelError::Clearance(e.to_string()))?;
    Ok(Funnel {
        plan,
        tumbled_onto: edge,
        cradle,
    })
}

/// Palm 2 goes for good: a second without it.
pub(super) fn leave(b: &mut Builder) {
    let last = b.last().clone();
    for _ in 0..25 {
        b.push(last.palm1.clone(), None, last.part.clone());
    }
    b.end_step("RELEASE", "palm 2 is away".into(), false);
}

/// Whether the palms' bodies stay [`PALM_CLEARANCE_MM`] apart wherever both are there: the
/// engine lets kinematic palms pass through each other, real palms do not.
pub(super) fn palms_apart(task: &Task, b: &Builder) -> Result<(), FunnelError> {
    let thickness = crate::sim::EngineSettings::default().palm_thickness_mm;
    let length = |i: usize| task.palm_length_mm[i].to_f64().unwrap_or(0.0);
    let mut step = 0;
    for (i, s) in b.samples.iter().enumerate() {
        while b.steps[step].trajectory_end < i {
            step += 1;
        }
        if let (Some(p1), Some(p2)) = (&s.palm1, &s.palm2) {
            let d = quad_distance(
                &palm_body(p1, length(0), thickness),
                &palm_body(p2, length(1), thickness),
            );
            if d < PALM_CLEARANCE_MM {
                return Err(FunnelError::PalmsMeet {
                    step,
                    kind: b.steps[step].kind.clone(),
                    t_s: s.t_s,
                });
            }
        }
    }
    Ok(())
}
