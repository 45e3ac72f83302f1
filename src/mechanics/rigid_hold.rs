//! The caused-motion certificate of a hold under position control (docs/MECHANICS.md §10, "Both palms under position control"):
//! both palms driven by position, the part at rest between them, and gravity turning through
//! an arc of the part's frame, as it does while the part and both palms TURN together.
//!
//! Staying put is the planned motion. The certificate shows, for every direction of gravity
//! in the arc, that the part can stay (the contact forces can balance its weight) and that no
//! other start of motion from rest is consistent: no contact point breaking away, none
//! slipping either way, in any combination. It is the exact contact-mode enumeration of
//! [`Scene::consistent_motions`](super::Scene::consistent_motions), with gravity's direction
//! an unknown of each mode's linear program: a mode is consistent somewhere in the arc
//! exactly when that one program is feasible. Staying is possible all along the arc when it
//! is at both ends, since the directions of gravity a fixed set of contacts balances form
//! one convex cone.
//!
//! It works in the part's frame, where each palm's normal is a rational vector of any length
//! (an edge's inward normal for a flush palm), so palms flush on edges of irrational length
//! need no irrational number: mode consistency does not depend on the normals' lengths.

use std::fmt;

use num_rational::BigRational;
use num_traits::{One, Zero};

use crate::task::{Point, Task};

use super::dynamics::{can_stay, first_motion_from_rest, ContactPoint, PointMode};
use super::scene::ExactDirections;

/// Where on the part a palm touches it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum HoldPoint {
    /// At a vertex.
    Vertex(usize),
    /// Inside an edge, the fraction `at` of the way from its first vertex to the next: where
    /// a palm's end lies on the edge it is flush on.
    OnEdge {
        /// The edge.
        edge: usize,
        /// How far along it, from 0 to 1.
        at: BigRational,
    },
}

impl fmt::Display for HoldPoint {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            HoldPoint::Vertex(j) => write!(f, "vertex {j}"),
            HoldPoint::OnEdge { edge, at } => write!(f, "the point {at} along edge {edge}"),
        }
    }
}

/// One contact of a hold, in the part's frame.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct HoldContact {
    /// The palm: 0 for palm 1, 1 for palm 2.
    pub palm: usize,
    /// Where it touches the part.
    pub at: HoldPoint,
    /// The palm's normal, pointing into the part, of any length.
    pub normal: Point,
}

/// The proof that a hold under position control can only stay along an arc of gravity.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RigidHoldCertificate {
    /// How many contact modes other than every point sticking were shown inconsistent at
    /// every direction of the arc: all of them, `4ⁿ − 1` for `n` contact points.
    pub modes_refuted: usize,
}

/// Why a hold under position control has no certificate.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum RigidHoldFailure {
    /// The arc's two directions are opposite, which names no arc.
    #[error("gravity's arc must be less than a half turn")]
    ArcTooWide,
    /// A contact names a palm other than 0 or 1, a vertex or an edge the part lacks, or a
    /// point outside its edge.
    #[error("contact {index}: {reason}")]
    BadContact {
        /// Its place in the list.
        index: usize,
        /// What is wrong with it.
        reason: String,
    },
    /// The weight cannot be balanced at one end of the arc.
    #[error("the part cannot stay at the {} end of gravity's arc: no contact forces balance its weight", if *.end == 0 { "first" } else { "last" })]
    CannotStay {
        /// Which end: 0 or 1.
        end: usize,
    },
    /// Another start of motion is consistent somewhere in the arc.
    #[error("the part may also start to move: {0}")]
    Competing(String),
}

/// Certifies that the part held by `contacts` (both palms driven by position and still, the
/// friction coefficients `task.friction`) can only stay, for gravity along every direction
/// from `gravity[0]` to `gravity[1]` the shorter way round (one direction when they agree;
/// any lengths).
///
/// ```
/// use num_rational::BigRational;
/// use twopalm::mechanics::{certify_rigid_hold, HoldContact, HoldPoint};
/// use twopalm::task::Task;
/// let task = Task::load("fixtures/figure4.json".as_ref()).unwrap();
/// let q = |n: i64| BigRational::from_integer(n.into());
/// // The block on edge 0 (which runs along +x), palm 1 flush under it, gravity turning from
/// // straight down to 10° off it, with palm 2 nowhere: it stays, sticking.
/// let up = [q(0), q(51)];
/// let flush = [0, 1].map(|j| HoldContact { palm: 0, at: HoldPoint::Vertex(j), normal: up.clone() });
/// let tilted = [q(-176), q(-1000)]; // about 10° off straight down
/// assert!(certify_rigid_hold(&task, &flush, [&[q(0), q(-1)], &tilted]).is_ok());
/// ```
pub fn certify_rigid_hold(
    task: &Task,
    contacts: &[HoldContact],
    gravity: [&Point; 2],
) -> Result<RigidHoldCertificate, RigidHoldFailure> {
    let points = contact_points(task, contacts)?;
    let cross = &gravity[0][0] * &gravity[1][1] - &gravity[0][1] * &gravity[1][0];
    let dot = &gravity[0][0] * &gravity[1][0] + &gravity[0][1] * &gravity[1][1];
    let arc: Vec<Point> = if cross.is_zero() {
        if dot <= BigRational::zero() {
            return Err(RigidHoldFailure::ArcTooWide);
        }
        vec![gravity[0].clone()]
    } else {
        gravity.iter().map(|g| (*g).clone()).collect()
    };
    let inertia = task.part.inertia();
    for (end, g) in gravity.iter().enumerate() {
        if !can_stay(&points, inertia, g) {
            return Err(RigidHoldFailure::CannotStay { end });
        }
    }
    // Every point sticking is staying; any other consistent mode competes with it.
    let other = first_motion_from_rest(&points, inertia, &arc, |m| {
        m.modes.iter().any(|c| c.mode != PointMode::Sticks)
    });
    if let Some(m) = other {
        let what: Vec<String> = m
            .modes
            .iter()
            .zip(contacts)
            .map(|(c, h)| format!("palm {}'s contact at {} {}", h.palm + 1, h.at, c.mode))
            .collect();
        return Err(RigidHoldFailure::Competing(what.join(", ")));
    }
    Ok(RigidHoldCertificate {
        modes_refuted: 4usize.pow(points.len() as u32) - 1,
    })
}

/// The contacts as the mode enumeration takes them: each point relative to the centre of
/// mass, its normal, the tangent a quarter turn left of it (as long), and the cone edges
/// `n ∓ μt` of its palm's friction.
fn contact_points(
    task: &Task,
    contacts: &[HoldContact],
) -> Result<Vec<ContactPoint>, RigidHoldFailure> {
    let v = task.part.vertices();
    let n = v.len();
    contacts
        .iter()
        .enumerate()
        .map(|(index, c)| {
            let bad = |reason: String| RigidHoldFailure::BadContact { index, reason };
            if c.palm > 1 {
                return Err(bad(format!("palm {} (0 or 1)", c.palm)));
            }
            if c.normal.iter().all(Zero::is_zero) {
                return Err(bad("a zero normal".into()));
            }
            let (vertex, p) = match &c.at {
                HoldPoint::Vertex(j) if *j < n => (*j, v[*j].clone()),
                HoldPoint::OnEdge { edge, at }
                    if *edge < n && at >= &BigRational::zero() && at <= &BigRational::one() =>
                {
                    let (a, b) = (&v[*edge], &v[(edge + 1) % n]);
                    (
                        *edge,
                        [&a[0] + at * (&b[0] - &a[0]), &a[1] + at * (&b[1] - &a[1])],
                    )
                }
                other => return Err(bad(format!("{other} is not on the part's {n} edges"))),
            };
            let d = ExactDirections::of_normal(c.normal.clone(), &task.friction[c.palm]);
            Ok(ContactPoint {
                surface: c.palm,
                vertex,
                p,
                n: d.n,
                t: d.t,
                e: d.e,
            })
        })
        .collect()
}
