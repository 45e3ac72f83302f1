//! The paper's frictionless high-level planner (its section 7.1: "This planner assumes zero
//! friction. With zero friction one can very quickly compute a plan to reorient a part. The plan
//! is not practically executable, but the contacts that appear in this plan focus the
//! frictional planner.").
//!
//! Its states are a slice of the [`SliceStack`](super::SliceStack) and a vertex pair: palm 1 on
//! vertex `a`, palm 2 on vertex `b ≠ a`. A state is *frictionless-feasible* when some palm
//! angles with those contacts hold the part without friction: the two contact normals and the
//! weight are concurrent on the centre-of-mass vertical, and the weight lies in the cone of the
//! two normals. Its moves are a rotation to a neighbouring slice with the same contacts (costing
//! the turn in units of 30°, the planner's heuristic unit) and a palm rolling onto a
//! neighbouring vertex in the same slice (costing one primitive). Its goal states hold palm 1 on
//! an end of the goal edge within [`GOAL_WINDOW_DEG`] of the goal orientation.
//!
//! The planner uses the distance from each state to the goal as its estimate of what is still
//! to do ([`super::PlanOptions::frictionless_preplan`]). That estimate only orders the search:
//! it decides no label, boundary or certificate, so it is computed in f64, like the turn the
//! default heuristic measures.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use crate::algebra::{to_f64, Angle};
use crate::task::Task;

/// How close to the goal orientation, degrees, the frictionless plan must bring palm 1 onto an
/// end of the goal edge: a release then needs only palm 1's tilt, which any band of landing
/// angles of this width holds.
pub const GOAL_WINDOW_DEG: f64 = 30.0;

/// Palm-1 angles tried per state, spread over its vertex's range of contact normals: the
/// frictionless equilibria of a vertex pair form a curve, found by solving for palm 2's angle
/// at each.
const SAMPLES: usize = 64;

/// The frictionless plans to the goal from every state of a slice stack.
pub struct Frictionless {
    /// The number of vertices.
    n: usize,
    /// The distance to the goal of state `(k, a, b)` at `(k·n + a)·n + b`; infinite when no
    /// frictionless plan reaches the goal from there.
    dist: Vec<f64>,
}

/// A point or direction in the plane, mm.
type P = [f64; 2];

fn rotate(v: P, by: f64) -> P {
    let (s, c) = by.sin_cos();
    [c * v[0] - s * v[1], s * v[0] + c * v[1]]
}

/// The angle of a direction, radians in (−π, π].
fn angle(v: P) -> f64 {
    v[1].atan2(v[0])
}

/// Whether `x` lies strictly inside the counter-clockwise arc from `lo` to `hi`, radians.
fn inside_arc(x: f64, lo: f64, hi: f64) -> bool {
    let tau = std::f64::consts::TAU;
    let (w, d) = ((hi - lo).rem_euclid(tau), (x - lo).rem_euclid(tau));
    d > 0.0 && d < w
}

/// The part's vertices about its centre of mass at orientation `theta`, and the open range of
/// contact normals at which a palm touches each vertex alone (the normal turned from the
/// inward normal of the edge before it to that of the edge after it).
fn placed(vertices: &[P], theta: f64) -> (Vec<P>, Vec<(f64, f64)>) {
    let n = vertices.len();
    let world: Vec<P> = vertices.iter().map(|v| rotate(*v, theta)).collect();
    let inward = |k: usize| {
        let (a, b) = (world[k % n], world[(k + 1) % n]);
        angle([-(b[1] - a[1]), b[0] - a[0]])
    };
    let ranges = (0..n).map(|j| (inward(j + n - 1), inward(j))).collect();
    (world, ranges)
}

/// Whether palm 1 on `pa` with its normal in `ra` and palm 2 on `pb` with its normal in `rb`
/// can hold the part without friction.
fn holds(pa: P, ra: (f64, f64), pb: P, rb: (f64, f64)) -> bool {
    let width = (ra.1 - ra.0).rem_euclid(std::f64::consts::TAU);
    (1..=SAMPLES).any(|i| {
        let phi1 = ra.0 + width * i as f64 / (SAMPLES + 1) as f64;
        let n1 = [phi1.cos(), phi1.sin()];
        // Palm 1's normal line meets the centre-of-mass vertical x = 0 at height y.
        if n1[0].abs() < 1e-12 {
            return false;
        }
        let y = pa[1] - pa[0] * n1[1] / n1[0];
        let towards = [-pb[0], y - pb[1]];
        [1.0, -1.0].into_iter().any(|sign| {
            let n2 = [sign * towards[0], sign * towards[1]];
            let len = n2[0].hypot(n2[1]);
            if len < 1e-9 || !inside_arc(angle(n2), rb.0, rb.1) {
                return false;
            }
            // The weight balanced by non-negative normal forces: f₁n₁ + f₂n₂ = (0, 1).
            let n2 = [n2[0] / len, n2[1] / len];
            let det = n1[0] * n2[1] - n1[1] * n2[0];
            det.abs() > 1e-12 && -n2[0] / det > 0.0 && n1[0] / det > 0.0
        })
    })
}

/// A state's distance in the queue of the backward search.
#[derive(PartialEq)]
struct Queued(f64, usize);

impl Eq for Queued {}

impl Ord for Queued {
    fn cmp(&self, other: &Self) -> Ordering {
        // Nearest first; ties by state, for determinism.
        other.0.total_cmp(&self.0).then(other.1.cmp(&self.1))
    }
}

impl PartialOrd for Queued {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Frictionless {
    /// The frictionless plans of `task` over slices at orientations `thetas` (in order around
    /// the circle, as a [`SliceStack`](super::SliceStack) holds them): which states hold the
    /// part, and a backward shortest-path search from the goal states.
    pub fn new(task: &Task, thetas: &[Angle]) -> Frictionless {
        let vertices: Vec<P> = task
            .part
            .vertices()
            .iter()
            .map(|v| [to_f64(&v[0]), to_f64(&v[1])])
            .collect();
        let n = vertices.len();
        let m = thetas.len();
        let rad: Vec<f64> = thetas.iter().map(Angle::to_radians).collect();
        let goal = crate::plan::resting_orientation(&task.part, task.goal_edge).to_radians();
        let goal_ends = [task.goal_edge, (task.goal_edge + 1) % n];
        let index = |k: usize, a: usize, b: usize| (k * n + a) * n + b;
        let mut feasible = vec![false; m * n * n];
        let mut queue = BinaryHeap::new();
        let mut dist = vec![f64::INFINITY; m * n * n];
        for (k, &theta) in rad.iter().enumerate() {
            let (world, ranges) = placed(&vertices, theta);
            let off_goal = (theta - goal + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                - std::f64::consts::PI;
            for a in 0..n {
                for b in (0..n).filter(|&b| b != a) {
                    let i = index(k, a, b);
                    feasible[i] = holds(world[a], ranges[a], world[b], ranges[b]);
                    if feasible[i]
                        && goal_ends.contains(&a)
                        && off_goal.abs().to_degrees() <= GOAL_WINDOW_DEG
                    {
                        dist[i] = 0.0;
                        queue.push(Queued(0.0, i));
                    }
                }
            }
        }
        // The moves are symmetric, so the distance to the goal is a forward search from it.
        while let Some(Queued(d, i)) = queue.pop() {
            if d > dist[i] {
                continue;
            }
            let (k, a, b) = (i / (n * n), (i / n) % n, i % n);
            let mut next: Vec<(usize, f64)> = Vec::new();
            if m > 1 {
                for j in [(k + 1) % m, (k + m - 1) % m] {
                    let turn = (rad[j] - rad[k] + std::f64::consts::PI)
                        .rem_euclid(std::f64::consts::TAU)
                        - std::f64::consts::PI;
                    next.push((index(j, a, b), turn.abs().to_degrees() / 30.0));
                }
            }
            for step in [1, n - 1] {
                let (a2, b2) = ((a + step) % n, (b + step) % n);
                if a2 != b {
                    next.push((index(k, a2, b), 1.0));
                }
                if b2 != a {
                    next.push((index(k, a, b2), 1.0));
                }
            }
            for (j, cost) in next {
                if feasible[j] && d + cost < dist[j] {
                    dist[j] = d + cost;
                    queue.push(Queued(d + cost, j));
                }
            }
        }
        Frictionless { n, dist }
    }

    /// What is still to do from slice `slice` with palm 1 on vertex `a` and palm 2 on `b`: the
    /// frictionless plan's length in primitives (rotations counted by their turn in units of
    /// 30°), or `None` when no frictionless plan reaches the goal from there.
    pub fn remaining(&self, slice: usize, a: usize, b: usize) -> Option<f64> {
        let n = self.n;
        let d = *self.dist.get((slice * n + a % n) * n + b % n)?;
        d.is_finite().then_some(d)
    }

    /// The number of states from which a frictionless plan reaches the goal.
    pub fn reaching(&self) -> usize {
        self.dist.iter().filter(|d| d.is_finite()).count()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A block held by two palms on its two lower corners, normals tilted inwards, holds
    /// without friction; with both normals tilted the same way it does not.
    #[test]
    fn a_block_on_its_lower_corners_holds_without_friction() {
        let (pa, pb) = ([-40.0, -9.0], [40.0, -9.0]);
        let deg = f64::to_radians;
        // Palm 1 under the left corner, normal between 0° and 90°; palm 2 under the right
        // one, normal between 90° and 180°: normals meet above on the vertical.
        assert!(holds(
            pa,
            (deg(1.0), deg(89.0)),
            pb,
            (deg(91.0), deg(179.0))
        ));
        // Both normals pointing up and to the right cannot balance the weight's torque and
        // force together with positive forces.
        assert!(!holds(pa, (deg(1.0), deg(30.0)), pb, (deg(1.0), deg(30.0))));
    }

    /// On the paper's Figure 3 block, frictionless plans reach the goal from states at the
    /// goal (distance 0) and from states farther away, but not from every state.
    #[test]
    fn the_figure3_block_has_frictionless_plans() {
        let task = Task::load("fixtures/figure3.json".as_ref()).unwrap();
        let stack = crate::search::SliceStack::new(&task);
        let pre = Frictionless::new(&task, &stack.thetas);
        let n = task.part.len();
        let all: Vec<Option<f64>> = (0..stack.len())
            .flat_map(|k| (0..n).flat_map(move |a| (0..n).map(move |b| (k, a, b))))
            .filter(|(_, a, b)| a != b)
            .map(|(k, a, b)| pre.remaining(k, a, b))
            .collect();
        assert!(all.contains(&Some(0.0)));
        assert!(all.iter().any(|d| d.is_some_and(|d| d > 0.0)));
        assert!(all.contains(&None));
        assert_eq!(pre.reaching(), all.iter().flatten().count());
    }
}
