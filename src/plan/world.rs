//! Where the part and the palms are in the world: the kinematic replay of a plan's steps.
//!
//! The certificates decide the mechanics from the angles alone; positions are a separate,
//! geometric matter. This module places the palms and the part in the world (millimetres,
//! f64, for drawing and for the trajectory), replays each step in small sub-steps, and checks
//! the geometry every certificate also needs (docs/MECHANICS.md §6): every contact lies on its
//! palm's usable length, the two palms stay apart, and a palm that is not holding the part
//! does not cut into it.
//!
//! # Why f64 suffices here
//!
//! The geometric checks keep a *clearance*: each contact stays at least [`CLEARANCE_MM`] inside
//! its palm's ends and the palms stay at least that far apart, at every sub-step. A sub-step
//! turns by at most [`SUB_STEP_DEG`] and slides by at most [`SUB_STEP_MM`], so no point of a
//! palm or the part within 300 mm of the pivot moves more than 1.4 mm between sub-steps, less
//! than the clearance; f64 rounding (around 10⁻¹² mm here) is far below both. A sub-step that
//! passes therefore cannot hide a violation between samples.
//!
//! # Conventions
//!
//! Palm 1's surface centre starts at the origin. A palm pose `(x, y, φ)` is the centre of its
//! contact surface and its normal's angle; its surface runs `L/2` each way along the tangent
//! `t = (−sin φ, cos φ)`. A contact's *palm coordinate* is its offset from the centre along `t`.
//! During a ROTATE the part pivots about palm 1's contact and palm 2 translates with its own
//! contact, so neither contact slips.

use nalgebra::{Rotation2, Vector2};
use serde::Serialize;

use crate::algebra::to_f64 as f;
use crate::algebra::Angle;
use crate::mechanics::ContactKind;
use crate::task::Task;

use super::config::resting_orientation;
use super::motion::{Config, MotionKind};
use super::step::{ReleaseMode, Step};

/// How far every contact stays inside its palm's ends, and the palms from each other, mm.
pub const CLEARANCE_MM: f64 = 2.0;
/// The largest turn of one replay sub-step, degrees.
pub const SUB_STEP_DEG: f64 = 0.25;
/// The largest slide of one replay sub-step, mm.
pub const SUB_STEP_MM: f64 = 0.5;
/// How close to a holding palm's surface a vertex counts as touching it, mm.
const TOUCH_MM: f64 = 1e-3;
/// More than the rounding error of a distance found in f64 between points of the scene, mm
/// (its coordinates are at most a few hundred millimetres, so that error is near 10⁻¹³ mm):
/// a distance found otherwise that exceeds the clearance by this much leaves
/// [`segment_distance`] above the clearance too.
const ROUNDING_MM: f64 = 1e-6;
/// How far a released palm backs away along its normal before it counts as gone, mm.
pub const RETREAT_MM: f64 = 20.0;
/// Quasi-static speed limits of the trajectory: palm travel, mm/s, and palm turning, °/s.
pub const MAX_SPEED_MM_S: f64 = 20.0;
/// See [`MAX_SPEED_MM_S`].
pub const MAX_TURN_DEG_S: f64 = 10.0;
/// After a dynamic step (the TILT's slide and catch, a release), the palms hold still this
/// long, s, so the part comes to rest before the next step starts.
pub const SETTLE_S: f64 = 0.5;
/// How far below the table top palm 1's surface waits beside the table for a PUSH, mm: the
/// part steps down onto it, so that small errors in the palm's height cannot leave a ledge
/// for the part to catch on.
pub const STEP_DOWN_MM: f64 = 2.0;
/// How far palm 1 lifts the part after a PUSH, before the TILT, mm.
pub const LIFT_MM: f64 = 150.0;
/// The gap between palm 1's end and the table's edge during a PUSH, mm.
pub const TABLE_GAP_MM: f64 = 1.0;
/// The length of the table, mm (drawn and simulated; the replay treats it as endless).
pub const TABLE_LENGTH_MM: f64 = 400.0;

/// Where the table is, for a palm 1 of usable length `palm1_mm`: the x of its edge (the end
/// next to palm 1) and the y of its top, mm. Palm 1's surface centre is at the origin at the
/// TILT's start, so the table lies [`LIFT_MM`] below, less the [`STEP_DOWN_MM`] step, and
/// extends away from palm 1 to the right.
pub fn table_edge(palm1_mm: f64) -> (f64, f64) {
    (palm1_mm / 2.0 + TABLE_GAP_MM, STEP_DOWN_MM - LIFT_MM)
}

/// A palm's pose.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PalmPose {
    /// Centre of the contact surface, mm.
    pub x_mm: f64,
    /// See `x_mm`.
    pub y_mm: f64,
    /// The contact normal's angle, degrees.
    pub phi_deg: f64,
}

/// The part's pose: its centre of mass and orientation.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PartPose {
    /// Centre of mass, mm.
    pub x_mm: f64,
    /// See `x_mm`.
    pub y_mm: f64,
    /// Orientation θ, degrees.
    pub theta_deg: f64,
}

/// Everything's pose at one instant; a palm that is away is `None`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Frame {
    /// The part.
    pub part: PartPose,
    /// Palm 1 and palm 2.
    pub palms: [Option<PalmPose>; 2],
}

/// A frame reached after `dt_s` seconds of motion at the quasi-static speed limits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// The time since the previous sample, s.
    pub dt_s: f64,
    /// The poses.
    pub frame: Frame,
}

/// A geometric check that failed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum Violation {
    /// A contact would leave a palm's usable length.
    #[error("palm {}'s contact would be {offset_mm:.1} mm from its centre (usable ±{half_mm:.1} mm less {CLEARANCE_MM} mm)", .palm + 1)]
    OffPalm {
        /// The palm (0 or 1).
        palm: usize,
        /// The contact's palm coordinate, mm.
        offset_mm: f64,
        /// Half the palm's usable length, mm.
        half_mm: f64,
    },
    /// The replay lost a holding palm's contact (a bug, never a plan's fault).
    #[error("palm {}'s surface is {gap_mm:.4} mm from the part it holds", .palm + 1)]
    LostContact {
        /// The palm (0 or 1).
        palm: usize,
        /// The gap, mm (negative: into the part).
        gap_mm: f64,
    },
    /// A palm that is not holding the part would cut into it.
    #[error("palm {} would cut {depth_mm:.2} mm into the part", .palm + 1)]
    CutsPart {
        /// The palm (0 or 1).
        palm: usize,
        /// How deep, mm.
        depth_mm: f64,
    },
    /// The palms would come closer than the clearance.
    #[error("the palms would come {distance_mm:.2} mm apart (clearance {CLEARANCE_MM} mm)")]
    PalmsMeet {
        /// Their distance, mm.
        distance_mm: f64,
    },
    /// The steps are not in an order that can be placed: a plan starts with its TILT, or
    /// with a PUSH and then its TILT.
    #[error("{0}")]
    Unordered(&'static str),
    /// The part or a palm would come down to the table after the pick-up, or the part would
    /// not fit on palm 1 at the end of the PUSH.
    #[error(
        "{what} would come {depth_mm:.2} mm too close to the table (clearance {CLEARANCE_MM} mm)"
    )]
    HitsTable {
        /// The part, or which palm.
        what: &'static str,
        /// How far inside the clearance, mm.
        depth_mm: f64,
    },
}

type V = Vector2<f64>;

use palm::Palm;

/// A palm's pose, in a module of its own so that its angle and the axes found from it change
/// together: nothing else can set the angle.
mod palm {
    use super::V;

    #[derive(Clone, Copy, Debug, PartialEq)]
    pub(super) struct Palm {
        pub(super) centre: V,
        phi: f64,
        /// The normal and the tangent at `phi`, found whenever `phi` changes: every sub-step
        /// checks both palms, and most sub-steps turn one palm or none.
        axes: (V, V),
    }

    impl Palm {
        pub(super) fn new(centre: V, phi: f64) -> Palm {
            let (sin, cos) = phi.sin_cos();
            Palm {
                centre,
                phi,
                axes: (V::new(cos, sin), V::new(-sin, cos)),
            }
        }
        /// The palm turned by `by` radians about its own centre.
        pub(super) fn turned(self, by: f64) -> Palm {
            Palm::new(self.centre, self.phi + by)
        }
        /// The palm's angle, radians.
        pub(super) fn phi(&self) -> f64 {
            self.phi
        }
        /// The normal and the tangent.
        pub(super) fn axes(&self) -> (V, V) {
            self.axes
        }
        pub(super) fn normal(&self) -> V {
            self.axes.0
        }
        pub(super) fn tangent(&self) -> V {
            self.axes.1
        }
    }
}

/// The state the replay carries.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct State {
    com: V,
    theta: f64,
    /// The rotation by `theta`, found once per orientation: every sub-step places the part's
    /// vertices several times.
    rot: Rotation2<f64>,
    palms: [Option<Palm>; 2],
    /// Which palms hold the part (touch it), as opposed to waiting or backing away.
    holding: [bool; 2],
    /// Whether the part has been picked up off the table, so that nothing may come down to
    /// it again (always false without a table).
    lifted: bool,
}

impl State {
    fn new(com: V, theta: f64, palms: [Option<Palm>; 2], holding: [bool; 2]) -> State {
        State {
            com,
            theta,
            rot: Rotation2::new(theta),
            palms,
            holding,
            lifted: false,
        }
    }

    /// Sets the part's orientation.
    fn set_theta(&mut self, theta: f64) {
        self.theta = theta;
        self.rot = Rotation2::new(theta);
    }

    /// The state with the part turned by `by` radians about the world point `pivot`.
    fn part_turned(mut self, pivot: V, by: f64) -> State {
        self.com = rotate_about(self.com, pivot, by);
        self.set_theta(self.theta + by);
        self
    }

    /// Palm `palm`'s contact coordinate: the offset of the vertex it touches from its centre
    /// along its tangent, mm; `None` when the palm is away.
    pub fn contact_offset(&self, kin: &Kinematics, palm: usize) -> Option<f64> {
        let p = self.palms[palm]?;
        let j = kin.contact_vertex(self, &p);
        Some(p.tangent().dot(&(kin.world(self, j) - p.centre)))
    }

    /// The poses, for output.
    pub fn frame(&self) -> Frame {
        Frame {
            part: PartPose {
                x_mm: self.com.x,
                y_mm: self.com.y,
                theta_deg: self.theta.to_degrees(),
            },
            palms: self.palms.map(|p| {
                p.map(|p| PalmPose {
                    x_mm: p.centre.x,
                    y_mm: p.centre.y,
                    phi_deg: p.phi().to_degrees(),
                })
            }),
        }
    }
}

/// The replay's view of a task: the part's vertices and the palms' lengths in f64.
pub struct Kinematics {
    vertices: Vec<V>,
    half: [f64; 2],
    /// The part's distance from the table's edge at the start, mm, when it starts on a table.
    table_x_mm: Option<f64>,
    start_edge: usize,
    start_theta: f64,
    goal_theta: f64,
}

fn rad(a: &Angle) -> f64 {
    a.to_radians()
}

/// The signed turn from `a` to `b` the long or short way, as the direction says.
fn turn(a: f64, b: f64, ccw: bool) -> f64 {
    let tau = std::f64::consts::TAU;
    let d = (b - a).rem_euclid(tau);
    if ccw {
        d
    } else {
        d - tau
    }
}

/// A turn of `by` radians taken the short way: the same direction modulo a whole turn, in
/// [−π, π).
fn short_way(by: f64) -> f64 {
    (by + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI
}

fn rotate_about(p: V, pivot: V, by: f64) -> V {
    pivot + Rotation2::new(by) * (p - pivot)
}

/// The distance between two palms' surfaces, each its ends and its normal, when it is under
/// [`CLEARANCE_MM`]: [`segment_distance`], found only when needed. Mostly each palm lies
/// wholly to one side of the other's surface line, farther than the clearance plus
/// [`ROUNDING_MM`]; then the segments are farther apart than that, and the distance
/// `segment_distance` would find (to f64's rounding) is above the clearance.
fn closer_than_clearance(((a0, a1), na): ((V, V), V), ((b0, b1), nb): ((V, V), V)) -> Option<f64> {
    // How far segment `q0q1` lies beyond the line through `p` with normal `n` (0 or less
    // when it reaches the line).
    let beyond = |p: V, n: V, q0: V, q1: V| {
        let (h0, h1) = (n.dot(&(q0 - p)), n.dot(&(q1 - p)));
        h0.min(h1).max(-h0.max(h1))
    };
    if beyond(a0, na, b0, b1).max(beyond(b0, nb, a0, a1)) >= CLEARANCE_MM + ROUNDING_MM {
        return None;
    }
    Some(segment_distance(a0, a1, b0, b1)).filter(|&d| d < CLEARANCE_MM)
}

/// The distance between segments `a0a1` and `b0b1`.
fn segment_distance(a0: V, a1: V, b0: V, b1: V) -> f64 {
    let cross = |u: V, v: V| u.x * v.y - u.y * v.x;
    let (da, db) = (a1 - a0, b1 - b0);
    let s1 = cross(da, b0 - a0);
    let s2 = cross(da, b1 - a0);
    let s3 = cross(db, a0 - b0);
    let s4 = cross(db, a1 - b0);
    if s1 * s2 < 0.0 && s3 * s4 < 0.0 {
        return 0.0;
    }
    // The squared distance from `p` to segment `q0q1`. Where the nearest point is an end,
    // `t` is what clamping the quotient would give, without dividing; and the square root of
    // the least of the four is the least of their square roots.
    let point_seg = |p: V, q0: V, q1: V| {
        let d = q1 - q0;
        let (along, length2) = ((p - q0).dot(&d), d.norm_squared());
        let t = if along <= 0.0 {
            0.0
        } else if along >= length2 {
            1.0
        } else {
            along / length2
        };
        (q0 + d * t - p).norm_squared()
    };
    point_seg(a0, b0, b1)
        .min(point_seg(a1, b0, b1))
        .min(point_seg(b0, a0, a1))
        .min(point_seg(b1, a0, a1))
        .sqrt()
}

impl Kinematics {
    /// The replay for a task.
    pub fn new(task: &Task) -> Kinematics {
        Kinematics {
            vertices: task
                .part
                .vertices()
                .iter()
                .map(|v| V::new(f(&v[0]), f(&v[1])))
                .collect(),
            half: task.palm_length_mm.each_ref().map(|l| f(l) / 2.0),
            table_x_mm: task.table.as_ref().map(|t| f(&t.x_mm)),
            start_edge: task.start_edge,
            start_theta: rad(&resting_orientation(&task.part, task.start_edge)),
            goal_theta: rad(&resting_orientation(&task.part, task.goal_edge)),
        }
    }

    /// Half of palm `palm`'s usable length, mm.
    pub fn half(&self, palm: usize) -> f64 {
        self.half[palm]
    }

    /// Which half of each palm its contact lies in: how the search tells apart placements of
    /// one configuration, so that a SLIDE leads somewhere new (thirds cost 40% more
    /// expansions on the paper's tasks and found plans of the same length).
    pub fn placement(&self, s: &State) -> String {
        (0..2)
            .map(|i| match s.contact_offset(self, i) {
                Some(u) => ((u / self.half[i] + 1.0).floor() as i64).to_string(),
                None => "-".into(),
            })
            .collect::<Vec<_>>()
            .join(",")
    }

    fn world(&self, s: &State, j: usize) -> V {
        self.placed(s)(j)
    }

    /// Vertex `j`'s world position at a state, as a function of `j`: the part's rotation is
    /// found once for all its vertices.
    fn placed(&self, s: &State) -> impl Fn(usize) -> V + '_ {
        let (com, rot) = (s.com, s.rot);
        move |j| com + rot * self.vertices[j % self.vertices.len()]
    }

    /// Every vertex's world position at a state, in order. The checks walk these rather than
    /// index [`Kinematics::placed`], which would place a vertex again at every use.
    fn all_placed(&self, s: &State) -> impl Iterator<Item = V> + Clone + '_ {
        let (com, rot) = (s.com, s.rot);
        self.vertices.iter().map(move |v| com + rot * v)
    }

    /// The vertex a palm touches: the one extreme against its normal.
    fn contact_vertex(&self, s: &State, palm: &Palm) -> usize {
        Self::extreme(self.all_placed(s), palm.normal())
    }

    /// [`Kinematics::contact_vertex`] for the placed vertices `world` and a palm normal `n`:
    /// the first of the lowest.
    fn extreme(world: impl Iterator<Item = V>, n: V) -> usize {
        world
            .map(|w| n.dot(&w))
            .enumerate()
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .expect("a part has vertices")
            .0
    }

    /// Palm `i`'s ends, for its centre and tangent.
    fn ends(&self, i: usize, centre: V, tangent: V) -> (V, V) {
        let t = tangent * self.half[i];
        (centre - t, centre + t)
    }

    /// The height of the part's lowest vertex (of the placed vertices `world`) above a palm
    /// surface line through `centre` with normal `n`, mm.
    fn lowest(world: impl Iterator<Item = V>, n: V, centre: V) -> f64 {
        world
            .map(|w| n.dot(&(w - centre)))
            .fold(f64::INFINITY, f64::min)
    }

    /// The geometric checks at one state. Each sub-step of every replayed step comes here, so
    /// the part's rotation and each palm's axes are found once. `passed`, a holding palm whose
    /// contact checks already passed with the part and that palm exactly where they are now,
    /// is not checked again: the same f64 operations on the same values decide the same way.
    fn check(&self, s: &State, passed: Option<usize>) -> Result<(), Violation> {
        self.check_placed(s, self.all_placed(s), passed)
    }

    /// [`Kinematics::check`] with the part's vertices already placed at `world`.
    fn check_placed(
        &self,
        s: &State,
        world: impl Iterator<Item = V> + Clone,
        passed: Option<usize>,
    ) -> Result<(), Violation> {
        let axes = s.palms.map(|p| p.map(|p| p.axes()));
        for (i, palm) in s.palms.iter().enumerate() {
            let (Some(p), Some((n, t))) = (palm.filter(|_| s.holding[i]), axes[i]) else {
                continue;
            };
            if passed == Some(i) {
                continue;
            }
            let lowest = Self::lowest(world.clone(), n, p.centre);
            // The replay keeps a holding palm on the part to rounding error; anything more is a
            // bug in the replay, reported rather than drawn.
            if lowest.abs() > TOUCH_MM {
                return Err(Violation::LostContact {
                    palm: i,
                    gap_mm: lowest,
                });
            }
            for w in world.clone() {
                let w = w - p.centre;
                if n.dot(&w) - lowest < TOUCH_MM {
                    let offset_mm = t.dot(&w);
                    if offset_mm.abs() > self.half[i] - CLEARANCE_MM {
                        return Err(Violation::OffPalm {
                            palm: i,
                            offset_mm,
                            half_mm: self.half[i],
                        });
                    }
                }
            }
        }
        if let ([Some(a), Some(b)], [Some((na, ta)), Some((nb, tb))]) = (&s.palms, axes) {
            let a = (self.ends(0, a.centre, ta), na);
            let b = (self.ends(1, b.centre, tb), nb);
            if let Some(distance_mm) = closer_than_clearance(a, b) {
                return Err(Violation::PalmsMeet { distance_mm });
            }
        }
        if s.lifted {
            self.check_table(s)?;
        }
        // A palm that is not holding the part (waiting for the catch, backing away) must not
        // cut into it. It may touch it: the catch ends in contact and the retreat starts there.
        for (i, palm) in s.palms.iter().enumerate() {
            let (Some(p), Some((n, t))) = (palm.filter(|_| !s.holding[i]), axes[i]) else {
                continue;
            };
            // The usual case, and a cheap one: the whole part lies on the palm's side of its
            // surface line, so no point of the palm is inside it.
            if Self::lowest(world.clone(), n, p.centre) >= 0.0 {
                continue;
            }
            let (a, b) = self.ends(i, p.centre, t);
            let depth_mm = self.penetration(s, a, b);
            if depth_mm > TOUCH_MM {
                return Err(Violation::CutsPart { palm: i, depth_mm });
            }
        }
        Ok(())
    }

    /// After the pick-up, the part and both palms must keep [`CLEARANCE_MM`] above the table's
    /// top wherever they are over it.
    fn check_table(&self, s: &State) -> Result<(), Violation> {
        let (edge, top) = table_edge(2.0 * self.half[0]);
        let x0 = edge - CLEARANCE_MM;
        // The lowest point of segment `pq` over the table, if any of it is.
        let lowest = |p: V, q: V| -> Option<f64> {
            let (p, q) = if p.x <= q.x { (p, q) } else { (q, p) };
            if q.x < x0 {
                return None;
            }
            let p = if p.x < x0 {
                p + (q - p) * ((x0 - p.x) / (q.x - p.x))
            } else {
                p
            };
            Some(p.y.min(q.y))
        };
        let too_low = |what: &'static str, a: V, b: V| match lowest(a, b) {
            Some(y) if y < top + CLEARANCE_MM => Err(Violation::HitsTable {
                what,
                depth_mm: top + CLEARANCE_MM - y,
            }),
            _ => Ok(()),
        };
        let n = self.vertices.len();
        let world = self.placed(s);
        for j in 0..n {
            too_low("the part", world(j), world(j + 1))?;
        }
        for (i, p) in s.palms.iter().enumerate() {
            if let Some(p) = p {
                let (a, b) = self.ends(i, p.centre, p.tangent());
                too_low(["palm 1", "palm 2"][i], a, b)?;
            }
        }
        Ok(())
    }

    /// How deep the segment `ab` reaches into the part, mm (0 or less when it stays outside):
    /// the largest distance inside the part of a point of the segment. The distance inside a
    /// convex polygon is the least over its edges of the distance to the edge's line, so along
    /// the segment it is concave, and a ternary search finds its maximum.
    fn penetration(&self, s: &State, a: V, b: V) -> f64 {
        let m = self.vertices.len();
        let poly: Vec<V> = (0..m).map(self.placed(s)).collect();
        let inside = |q: V| {
            (0..m)
                .map(|j| {
                    let e = poly[(j + 1) % m] - poly[j];
                    // Counter-clockwise: the interior is to the left of each edge.
                    (e.x * (q.y - poly[j].y) - e.y * (q.x - poly[j].x)) / e.norm()
                })
                .fold(f64::INFINITY, f64::min)
        };
        let at = |t: f64| inside(a + (b - a) * t);
        let (mut lo, mut hi) = (0.0, 1.0);
        for _ in 0..100 {
            let (m1, m2) = (lo + (hi - lo) / 3.0, hi - (hi - lo) / 3.0);
            if at(m1) < at(m2) {
                lo = m1;
            } else {
                hi = m2;
            }
        }
        at(0.5 * (lo + hi)).max(at(0.0)).max(at(1.0))
    }

    /// Splits a change into sub-steps and records them, checking each.
    fn steps(
        &self,
        from: &State,
        count: usize,
        dt_s: f64,
        mut next: impl FnMut(&State, usize) -> State,
        out: &mut Record,
    ) -> Result<State, Violation> {
        let mut s = *from;
        for k in 0..count {
            s = next(&s, k);
            self.check(&s, None)?;
            out.push(dt_s, &s);
        }
        Ok(s)
    }

    /// [`Kinematics::steps`] for a change that moves neither the part nor palm `still`, a
    /// holding palm (a REGRIP turns one palm under a part that stays put). The part's vertices
    /// are placed once, and `next` gets them with each state. The still palm's contact checks
    /// pass or fail at the first sub-step as at every other, so only the first makes them.
    fn steps_holding(
        &self,
        from: &State,
        count: usize,
        dt_s: f64,
        mut next: impl FnMut(&State, &[V]) -> State,
        out: &mut Record,
        still: usize,
    ) -> Result<State, Violation> {
        let world: Vec<V> = self.all_placed(from).collect();
        let mut s = *from;
        for k in 0..count {
            s = next(&s, &world);
            let passed = (k > 0).then_some(still);
            self.check_placed(&s, world.iter().copied(), passed)?;
            out.push(dt_s, &s);
        }
        Ok(s)
    }

    /// How many sub-steps a turn by `angle` radians takes, and the time of each at the turning
    /// speed limit, for points up to `radius` mm from the pivot (whose speed is limited too).
    fn turning(angle: f64, radius: f64) -> (usize, f64) {
        let count = (angle.abs().to_degrees() / SUB_STEP_DEG).ceil().max(1.0) as usize;
        let per = angle.abs() / count as f64;
        let dt = (per.to_degrees() / MAX_TURN_DEG_S).max(per * radius / MAX_SPEED_MM_S);
        (count, dt)
    }

    /// A turn by `by` radians in sub-steps (points up to `radius` mm from the pivot), each
    /// sub-step applying `next` with its share of the turn.
    fn turn_steps(
        &self,
        from: &State,
        by: f64,
        radius: f64,
        mut next: impl FnMut(&State, f64) -> State,
        out: &mut Record,
    ) -> Result<State, Violation> {
        let (count, dt) = Self::turning(by, radius);
        let per = by / count as f64;
        self.steps(from, count, dt, |s, _| next(s, per), out)
    }

    fn sliding(distance: f64) -> (usize, f64) {
        let count = (distance.abs() / SUB_STEP_MM).ceil().max(1.0) as usize;
        (count, distance.abs() / count as f64 / MAX_SPEED_MM_S)
    }

    fn radius(&self) -> f64 {
        self.vertices.iter().map(|v| v.norm()).fold(0.0, f64::max) * 2.0
            + self.half[0].max(self.half[1]) * 2.0
    }

    /// The TILT: the start (the part on horizontal palm 1), palm 1 tilting about its centre
    /// with the part and with palm 2, and the slide of `gap_mm` down palm 1 onto palm 2,
    /// which waits at its catch pose. The part's lower corner on the start edge comes to rest near palm 1's lower
    /// end, and palm 2 touches it near palm 2's end nearer palm 1. Returns the samples, the
    /// first being the start.
    pub fn tilt(&self, catch: &Config, gap_mm: f64) -> Result<(Vec<Sample>, State), Violation> {
        let (start, catch_state) = self.tilt_ends(catch, gap_mm);
        let p1 = catch_state.palms[0].expect("palm 1 carries the part");
        let t1 = p1.tangent();
        let tilt = std::f64::consts::FRAC_PI_2 - p1.phi();
        let mut out = Record::keeping();
        out.push(0.0, &start);
        self.check(&start, None)?;
        let tilted = self.turn_steps(
            &start,
            -tilt,
            self.radius(),
            |s, per| {
                let mut s = s.part_turned(V::zeros(), per);
                s.palms = s.palms.map(|p| {
                    p.map(|p| Palm::new(rotate_about(p.centre, V::zeros(), per), p.phi() + per))
                });
                s
            },
            &mut out,
        )?;
        let (count, dt) = Self::sliding(gap_mm);
        let end = self.steps(
            &tilted,
            count,
            dt,
            |s, k| {
                let mut s = *s;
                s.com = catch_state.com + t1 * (gap_mm * (1.0 - (k + 1) as f64 / count as f64));
                // Palm 2 holds the part from the moment it catches it.
                s.holding[1] = k + 1 == count;
                s
            },
            &mut out,
        )?;
        out.push(SETTLE_S, &end);
        Ok((out.samples(), end))
    }

    /// The TILT's start (the part on horizontal palm 1, palm 2 waiting) and its catch (the
    /// part held by both palms), as [`Kinematics::tilt`] describes them.
    fn tilt_ends(&self, catch: &Config, gap_mm: f64) -> (State, State) {
        let p1 = Palm::new(V::zeros(), rad(&catch.phi[0]));
        let theta = rad(&catch.theta);
        let mut s = State::new(V::zeros(), theta, [Some(p1), None], [true, false]);
        // A part picked up off a table starts the TILT lifted clear of it.
        s.lifted = self.table_x_mm.is_some();
        // Lay the start edge on palm 1 with its lower (down-slope) end CLEARANCE + 3 mm from
        // palm 1's lower end.
        let (n1, t1) = (p1.normal(), p1.tangent());
        let m = self.vertices.len();
        let (a, b) = (self.start_edge, (self.start_edge + 1) % m);
        let q = |j: usize| Rotation2::new(theta) * self.vertices[j];
        let lower = if q(a).dot(&t1) < q(b).dot(&t1) { a } else { b };
        let target = -(self.half[0] - CLEARANCE_MM - 3.0);
        s.com = -n1 * q(lower).dot(&n1) + t1 * (target - q(lower).dot(&t1));
        // Palm 2 touches its contact vertex with that vertex near its end nearer palm 1.
        s.palms[1] = Some(self.palm2_touching(&s, rad(&catch.phi[1]), -n1));
        let catch_state = State {
            holding: [true, true],
            ..s
        };
        // Back up the slide and the tilt to the start.
        let tilt = std::f64::consts::FRAC_PI_2 - p1.phi();
        let mut start = State {
            holding: [true, false],
            ..catch_state
        };
        start.com += t1 * gap_mm;
        start.com = rotate_about(start.com, V::zeros(), tilt);
        start.set_theta(self.start_theta);
        // Palm 2 turns with palm 1 about palm 1's centre (the two palms move as one V), so
        // it waits at its catch pose relative to palm 1 and the part slides into it.
        start.palms = start.palms.map(|p| {
            p.map(|p| Palm::new(rotate_about(p.centre, V::zeros(), tilt), p.phi() + tilt))
        });
        (start, catch_state)
    }

    /// The pick-up before the TILT: palm 2 at `push.phi[1]` pushes the part, lying on the
    /// table on the start edge, along the table and onto palm 1, which waits horizontal
    /// beside the table's edge, [`STEP_DOWN_MM`] below its top ([`table_edge`]); the part
    /// comes to lie where the TILT starts, [`LIFT_MM`] lower. Palm 2 backs away along its
    /// normal, palm 1 lifts the part by [`LIFT_MM`] (palm 2 rising beside it), and palm 2
    /// moves to where it waits for the TILT (`catch`, with the TILT's slide of `gap_mm`). Returns the samples,
    /// the first being the part on the table with palm 2 touching it, and the TILT's start.
    ///
    /// The part's step down from the table onto palm 1 is dynamic: the samples put its
    /// height between the two surfaces in proportion to how much of it is over palm 1.
    pub fn pickup(
        &self,
        push: &Config,
        catch: &Config,
        gap_mm: f64,
    ) -> Result<(Vec<Sample>, State), Violation> {
        let x_mm = self
            .table_x_mm
            .expect("a pick-up is planned only for a task with a table");
        let (ready, _) = self.tilt_ends(catch, gap_mm);
        let (edge, top) = table_edge(2.0 * self.half[0]);
        let down = V::new(0.0, -LIFT_MM);
        let p1 = ready.palms[0].expect("palm 1 carries the part");
        let mut on_palm = State {
            palms: [Some(Palm::new(p1.centre + down, p1.phi())), None],
            holding: [false, true],
            lifted: false,
            ..ready
        };
        on_palm.com += down;
        // Palm 2 touches the vertex it pushes near its end nearer the table.
        let p2 = self.palm2_touching(&on_palm, rad(&push.phi[1]), V::new(0.0, -1.0));
        on_palm.palms[1] = Some(p2);
        let extent = |s: &State| {
            self.all_placed(s)
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), w| {
                    (lo.min(w.x), hi.max(w.x))
                })
        };
        let (left, right) = extent(&on_palm);
        if right > edge - CLEARANCE_MM {
            return Err(Violation::HitsTable {
                what: "the part",
                depth_mm: right - (edge - CLEARANCE_MM),
            });
        }
        let by = edge + x_mm - left;
        // Everything that moves with the part during the push: the part and palm 2.
        let placed_at = |x: f64| {
            let mut s = on_palm;
            let shift = V::new(x, 0.0);
            s.com += shift;
            let (lo, hi) = extent(&s);
            let over_palm = ((edge - lo) / (hi - lo)).clamp(0.0, 1.0);
            let lift = V::new(0.0, STEP_DOWN_MM * (1.0 - over_palm));
            s.com += lift;
            if let Some(p) = &mut s.palms[1] {
                p.centre += shift + lift;
            }
            s
        };
        let start = placed_at(by);
        let lowest_palm2 = {
            let p = start.palms[1].expect("palm 2 pushes");
            let (a, b) = self.ends(1, p.centre, p.tangent());
            a.y.min(b.y)
        };
        if lowest_palm2 < top + CLEARANCE_MM {
            return Err(Violation::HitsTable {
                what: "palm 2",
                depth_mm: top + CLEARANCE_MM - lowest_palm2,
            });
        }
        let mut out = Record::keeping();
        out.push(0.0, &start);
        self.check(&start, None)?;
        let (count, dt) = Self::sliding(by);
        let pushed = self.steps(
            &start,
            count,
            dt,
            |_, k| {
                let mut s = placed_at(by * (1.0 - (k + 1) as f64 / count as f64));
                // Palm 1 holds the part once it lies wholly on it, at the end.
                s.holding[0] = k + 1 == count;
                s
            },
            &mut out,
        )?;
        out.push(SETTLE_S, &pushed);
        let backed = self.palm2_backs_away(&pushed, &mut out)?;
        // Palm 1 lifts the part.
        let (count, dt) = Self::sliding(LIFT_MM);
        let up = -down / count as f64;
        let lifted = self.steps(
            &backed,
            count,
            dt,
            |s, _| {
                let mut s = *s;
                s.com += up;
                for p in s.palms.iter_mut().flatten() {
                    p.centre += up;
                }
                s
            },
            &mut out,
        )?;
        // Palm 2 moves to where it waits for the TILT, clear of the table from now on: to
        // RETREAT_MM short of that pose along its normal, then in along the normal.
        let to = ready.palms[1].expect("palm 2 waits for the TILT");
        let short = Palm::new(to.centre - to.normal() * RETREAT_MM, to.phi());
        let mut moving = lifted;
        moving.lifted = true;
        let moved = self.palm2_travel(&moving, short, &mut out)?;
        self.palm2_travel(&moved, to, &mut out)?;
        Ok((out.samples(), ready))
    }

    /// Palm 2 at angle `phi` (radians) touching the part's vertex extreme against its normal,
    /// that vertex CLEARANCE_MM + 3 mm from the palm's end that lies towards `towards`.
    fn palm2_touching(&self, s: &State, phi: f64, towards: V) -> Palm {
        let mut p2 = Palm::new(V::zeros(), phi);
        let contact = self.world(s, self.contact_vertex(s, &p2));
        let t2 = p2.tangent();
        let toward = if t2.dot(&towards) > 0.0 { 1.0 } else { -1.0 };
        p2.centre = contact - t2 * (toward * (self.half[1] - CLEARANCE_MM - 3.0));
        p2
    }

    /// Palm 2 lets go of the part and backs [`RETREAT_MM`] away along its normal.
    fn palm2_backs_away(&self, from: &State, out: &mut Record) -> Result<State, Violation> {
        let p2 = from.palms[1].expect("palm 2 holds the part until it lets go");
        let (count, dt) = Self::sliding(RETREAT_MM);
        let away = -p2.normal() * (RETREAT_MM / count as f64);
        let letting_go = State {
            holding: [from.holding[0], false],
            ..*from
        };
        self.steps(
            &letting_go,
            count,
            dt,
            |s, _| {
                let mut s = *s;
                if let Some(p) = &mut s.palms[1] {
                    p.centre += away;
                }
                s
            },
            out,
        )
    }

    /// Palm 2, not holding the part, moves straight from where it is to `to`, turning the
    /// short way, at the speed limits.
    fn palm2_travel(&self, from: &State, to: Palm, out: &mut Record) -> Result<State, Violation> {
        let start = from.palms[1].expect("palm 2 is in the world");
        let by_phi = short_way(to.phi() - start.phi());
        let travel = to.centre - start.centre;
        let (moves, _) = Self::sliding(travel.norm());
        let (turns, _) = Self::turning(by_phi, 0.0);
        let count = moves.max(turns);
        let dt = (travel.norm() / MAX_SPEED_MM_S).max(by_phi.abs().to_degrees() / MAX_TURN_DEG_S)
            / count as f64;
        self.steps(
            from,
            count,
            dt,
            |s, k| {
                let mut s = *s;
                let u = (k + 1) as f64 / count as f64;
                s.palms[1] = Some(Palm::new(
                    start.centre + travel * u,
                    start.phi() + by_phi * u,
                ));
                s
            },
            out,
        )
    }

    /// Replays `steps` from `from` (from nothing when they start with the TILT or a PUSH):
    /// every sample, and the index of each step's last sample.
    pub fn replay_steps(
        &self,
        from: Option<&State>,
        steps: &[Step],
        gap_mm: f64,
    ) -> Result<(Vec<Sample>, Vec<usize>), Violation> {
        let mut samples = Vec::new();
        let mut ends = Vec::new();
        let mut state = from.copied();
        for k in 0..steps.len() {
            let (more, end) = self.replay_nth(state.as_ref(), steps, k, gap_mm)?;
            samples.extend(more);
            ends.push(samples.len() - 1);
            state = Some(end);
        }
        Ok((samples, ends))
    }

    /// Replays `steps[k]` from `from`, the state the steps before it left (`None` before the
    /// first): the TILT from the start, a PUSH up to the start of the TILT that follows it,
    /// any other step from `from`.
    pub fn replay_nth(
        &self,
        from: Option<&State>,
        steps: &[Step],
        k: usize,
        gap_mm: f64,
    ) -> Result<(Vec<Sample>, State), Violation> {
        match (&steps[k], from) {
            (Step::Push { at }, _) => match steps.get(k + 1) {
                Some(Step::Tilt { catch }) => self.pickup(at, catch, gap_mm),
                _ => Err(Violation::Unordered("a PUSH must be followed by its TILT")),
            },
            (Step::Tilt { catch }, _) => self.tilt(catch, gap_mm),
            (step, Some(s)) => self.replay(s, step),
            (_, None) => Err(Violation::Unordered(
                "a plan starts with its TILT, or with a PUSH and then its TILT",
            )),
        }
    }

    /// Replays one step after the TILT from `from`: its samples and the state at its end.
    pub fn replay(&self, from: &State, step: &Step) -> Result<(Vec<Sample>, State), Violation> {
        let mut out = Record::keeping();
        let end = self.replay_into(from, step, &mut out)?;
        Ok((out.samples(), end))
    }

    /// [`Kinematics::replay`] without its samples: the same sub-steps and checks, and the state
    /// at the end. The search replays every motion it certifies and keeps only where it ends.
    pub fn replay_end(&self, from: &State, step: &Step) -> Result<State, Violation> {
        self.replay_into(from, step, &mut Record(None))
    }

    fn replay_into(&self, from: &State, step: &Step, out: &mut Record) -> Result<State, Violation> {
        let end = match step {
            Step::Tilt { .. } => unreachable!("the TILT is replayed by Kinematics::tilt"),
            Step::Push { .. } => unreachable!("the PUSH is replayed by Kinematics::pickup"),
            Step::Move {
                motion,
                certificate,
            } => match motion.kind {
                MotionKind::Regrip { palm } => {
                    let p = from.palms[palm].expect("a regripping palm touches the part");
                    let by = turn(p.phi(), rad(&motion.to), motion.ccw);
                    let (count, dt) = Self::turning(by, 2.0 * self.half[palm]);
                    let per = by / count as f64;
                    // Each sub-step turns the palm by the same rotation.
                    let turn = Rotation2::new(per);
                    self.steps_holding(
                        from,
                        count,
                        dt,
                        |s, world| {
                            let mut s = *s;
                            let mut p = s.palms[palm].expect("the palm stays");
                            // The pivot: the vertex the palm touches half-way through the sub-step.
                            let mid = p.turned(per / 2.0);
                            let pivot = world[Self::extreme(world.iter().copied(), mid.normal())];
                            p.centre = pivot + turn * (p.centre - pivot);
                            p = p.turned(per);
                            // Rolling past an edge mid-sub-step leaves a gap of order the
                            // sub-step squared; close it so the palm stays on the part.
                            let n = p.normal();
                            p.centre += n * Self::lowest(world.iter().copied(), n, p.centre);
                            s.palms[palm] = Some(p);
                            s
                        },
                        out,
                        1 - palm,
                    )?
                }
                MotionKind::Rotate => {
                    let vertex = |i: usize| match certificate.pieces[0].contacts[i] {
                        ContactKind::Vertex(j) => j,
                        ContactKind::Edge(k) => k,
                    };
                    let (a, b) = (vertex(0), vertex(1));
                    let by = turn(from.theta, rad(&motion.to), motion.ccw);
                    self.turn_steps(
                        from,
                        by,
                        self.radius(),
                        |s, per| {
                            let before = self.world(s, b);
                            let mut s = s.part_turned(self.world(s, a), per);
                            let after = self.world(&s, b);
                            if let Some(p) = &mut s.palms[1] {
                                p.centre += after - before;
                            }
                            s
                        },
                        out,
                    )?
                }
            },
            Step::Slide {
                palm, by_mm, drag, ..
            } => {
                let p = from.palms[*palm].expect("the part slips on a palm that touches it");
                let (count, dt) = Self::sliding(*by_mm);
                let per = p.tangent() * (by_mm / count as f64);
                if *drag {
                    // The part and the dragging palm move together along the palm.
                    self.steps(
                        from,
                        count,
                        dt,
                        |s, _| {
                            let mut s = *s;
                            s.com += per;
                            if let Some(q) = &mut s.palms[1 - palm] {
                                q.centre += per;
                            }
                            s
                        },
                        out,
                    )?
                } else {
                    // The palm slides out from under the part, which stays put with the other
                    // palm.
                    self.steps_holding(
                        from,
                        count,
                        dt,
                        |s, _| {
                            let mut s = *s;
                            if let Some(q) = &mut s.palms[*palm] {
                                q.centre -= per;
                            }
                            s
                        },
                        out,
                        1 - palm,
                    )?
                }
            }
            Step::Turn { to, ccw, .. } => {
                let by = turn(from.theta, rad(to), *ccw);
                self.turn_steps(
                    from,
                    by,
                    self.radius(),
                    |s, per| {
                        // Everything turns about the part's centre of mass, which stays put.
                        let centre = s.com;
                        let mut s = s.part_turned(centre, per);
                        for p in s.palms.iter_mut().flatten() {
                            p.centre = rotate_about(p.centre, centre, per);
                            *p = p.turned(per);
                        }
                        s
                    },
                    out,
                )?
            }
            Step::Release { mode, .. } => {
                let mut s = self.palm2_backs_away(from, out)?;
                s.palms[1] = None;
                if let ReleaseMode::Gravity { pivot } = mode {
                    // The part pivots about palm 1's contact until the goal edge lies on it.
                    let phi1 = from.palms[0].expect("palm 1 holds the part").phi();
                    let landed = self.goal_theta + phi1 - std::f64::consts::FRAC_PI_2;
                    let by = short_way(landed - s.theta);
                    s = self.turn_steps(
                        &s,
                        by,
                        self.radius(),
                        |s, per| s.part_turned(self.world(s, *pivot), per),
                        out,
                    )?;
                }
                out.push(SETTLE_S, &s);
                s
            }
            Step::TiltBack { .. } => {
                let p1 = from.palms[0].expect("palm 1 carries the part");
                // The short way back: φ₁ accumulates whole turns over a plan.
                let by = short_way(std::f64::consts::FRAC_PI_2 - p1.phi());
                self.turn_steps(
                    from,
                    by,
                    self.radius(),
                    |s, per| {
                        let mut s = s.part_turned(p1.centre, per);
                        if let Some(p) = &mut s.palms[0] {
                            *p = p.turned(per);
                        }
                        // Palm 2, when it has not let go, rides along.
                        if let Some(p) = &mut s.palms[1] {
                            p.centre = rotate_about(p.centre, p1.centre, per);
                            *p = p.turned(per);
                        }
                        s
                    },
                    out,
                )?
            }
        };
        Ok(end)
    }
}

/// Where a replay's sub-steps go: kept as samples, or dropped when only the end matters.
struct Record(Option<Vec<Sample>>);

impl Record {
    fn keeping() -> Record {
        Record(Some(Vec::new()))
    }

    /// Records the state reached after `dt_s` seconds.
    fn push(&mut self, dt_s: f64, s: &State) {
        if let Some(v) = &mut self.0 {
            v.push(Sample {
                dt_s,
                frame: s.frame(),
            });
        }
    }

    fn samples(self) -> Vec<Sample> {
        self.0.unwrap_or_default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A few thousand pairs of 100 mm palms, at random poses within 300 mm and some very near
    /// each other, from a fixed seed.
    fn palm_pairs() -> Vec<[((V, V), V); 2]> {
        let mut seed: u64 = 0x2545_f491_4f6c_dd1d;
        let mut unit = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let palm = |centre: V, phi: f64| {
            let (n, t) = (V::new(phi.cos(), phi.sin()), V::new(-phi.sin(), phi.cos()));
            ((centre - t * 50.0, centre + t * 50.0), n)
        };
        (0..4000)
            .map(|k| {
                let a = palm(V::zeros(), unit() * std::f64::consts::TAU);
                // Every other pair has palm 2's centre within a few millimetres of a point of
                // palm 1, so that many pairs come closer than the clearance.
                let ((a0, a1), _) = a;
                let (along, dx, dy) = (unit(), unit() - 0.5, unit() - 0.5);
                let centre = if k % 2 == 0 {
                    V::new(dx, dy) * 300.0
                } else {
                    a0 + (a1 - a0) * along + V::new(dx, dy) * 6.0
                };
                [a, palm(centre, unit() * std::f64::consts::TAU)]
            })
            .collect()
    }

    /// `segment_distance` as first written: each point-to-segment distance with its own
    /// division and square root.
    fn segment_distance_as_written(a0: V, a1: V, b0: V, b1: V) -> f64 {
        let cross = |u: V, v: V| u.x * v.y - u.y * v.x;
        let (da, db) = (a1 - a0, b1 - b0);
        let (s1, s2) = (cross(da, b0 - a0), cross(da, b1 - a0));
        let (s3, s4) = (cross(db, a0 - b0), cross(db, a1 - b0));
        if s1 * s2 < 0.0 && s3 * s4 < 0.0 {
            return 0.0;
        }
        let point_seg = |p: V, q0: V, q1: V| {
            let d = q1 - q0;
            let t = ((p - q0).dot(&d) / d.norm_squared()).clamp(0.0, 1.0);
            (q0 + d * t - p).norm()
        };
        point_seg(a0, b0, b1)
            .min(point_seg(a1, b0, b1))
            .min(point_seg(b0, a0, a1))
            .min(point_seg(b1, a0, a1))
    }

    #[test]
    fn the_palms_distance_is_the_one_first_written_and_found_whenever_under_the_clearance() {
        let (mut close, mut crossing) = (0, 0);
        let pairs = palm_pairs();
        for &[a, b] in &pairs {
            let ((a0, a1), (b0, b1)) = (a.0, b.0);
            let d = segment_distance_as_written(a0, a1, b0, b1);
            assert_eq!(segment_distance(a0, a1, b0, b1).to_bits(), d.to_bits());
            assert_eq!(closer_than_clearance(a, b), (d < CLEARANCE_MM).then_some(d));
            close += usize::from(d < CLEARANCE_MM);
            crossing += usize::from(d == 0.0);
        }
        println!(
            "{} pairs: {close} closer than the clearance, {crossing} crossing",
            pairs.len()
        );
        // The pairs try both answers, and crossing palms too.
        assert!(
            close > 100 && crossing > 50,
            "{close} close, {crossing} crossing"
        );
    }

    fn block() -> Kinematics {
        let task = Task::load("fixtures/figure3.json".as_ref()).unwrap();
        Kinematics::new(&task)
    }

    /// The block (83 × 18 mm, centre of mass at the origin) on palm 1, and palm 2 standing
    /// upright (normal pointing left) at `x` mm, not holding.
    fn with_palm2_at(x: f64) -> State {
        State::new(
            V::new(0.0, 9.0),
            0.0,
            [
                Some(Palm::new(V::zeros(), std::f64::consts::FRAC_PI_2)),
                Some(Palm::new(V::new(x, 60.0), std::f64::consts::PI)),
            ],
            [true, false],
        )
    }

    #[test]
    fn a_waiting_palm_may_touch_the_part_but_not_cut_into_it() {
        let kin = block();
        assert_eq!(kin.check(&with_palm2_at(50.0), None), Ok(()));
        // Touching the block's right side exactly is allowed: the catch ends there.
        assert_eq!(kin.check(&with_palm2_at(41.5), None), Ok(()));
        match kin.check(&with_palm2_at(30.0), None) {
            // The palm's lower end, at (30, 10), lies 8 mm below the block's top: its deepest.
            Err(Violation::CutsPart { palm: 1, depth_mm }) => {
                assert!((depth_mm - 8.0).abs() < 1e-6, "{depth_mm}")
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn a_holding_palm_must_touch_and_keep_its_contact_on_its_length() {
        let kin = block();
        let mut s = with_palm2_at(50.0);
        // Palm 1 a millimetre below the part it holds: the replay would have lost contact.
        s.palms[0] = Some(Palm::new(V::new(0.0, -1.0), std::f64::consts::FRAC_PI_2));
        assert!(matches!(
            kin.check(&s, None),
            Err(Violation::LostContact { palm: 0, .. })
        ));
        // Told that palm 1's checks already passed at this pose, the check leaves them out.
        assert_eq!(kin.check(&s, Some(0)), Ok(()));
        // Palm 1 under the block but shifted 20 mm: the far corner is 61.5 mm out, past the
        // 48 mm a 100 mm palm allows.
        s.palms[0] = Some(Palm::new(V::new(20.0, 0.0), std::f64::consts::FRAC_PI_2));
        assert!(matches!(
            kin.check(&s, None),
            Err(Violation::OffPalm { palm: 0, .. })
        ));
    }
}
