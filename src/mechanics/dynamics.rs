//! How the part starts to move when it cannot be held: exact contact-mode enumeration.
//!
//! The part starts at rest (or with some contacts already sliding, when a surface moves along
//! itself at constant speed). Each contact point separates, sticks, or slips one way. For every
//! combination, Newton–Euler with the chosen forces and the kinematic constraints form a small
//! linear system, and the mode is *consistent* when it has a solution with non-negative force
//! magnitudes and strictly the motion the mode claims (a separating contact accelerates away, a
//! slipping one slips the way its friction assumes). Consistency is decided by an exact linear
//! program. Mass is 1 and gravity is 1, so accelerations are in units of g.

use num_rational::BigRational;
use num_traits::{One, Signed, Zero};
use serde::Serialize;

use crate::algebra::lp::{maximize, Constraint, LpOutcome, Relation};
use crate::task::Point;

use super::cone::{ConeEdge, SlipDir};
use super::contact::ContactKind;
use super::scene::Scene;

/// What one contact point does as the motion starts.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PointMode {
    /// The contact breaks: no force, the point accelerates away from the surface.
    Separates,
    /// The point stays fixed on the surface; the force lies anywhere in the friction cone.
    Sticks,
    /// The point slips along the surface; the force lies on the opposing cone edge.
    Slips(SlipDir),
}

/// "sticks", "separates", "slides +t", "slides −t".
impl std::fmt::Display for PointMode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            PointMode::Sticks => "sticks",
            PointMode::Separates => "separates",
            PointMode::Slips(SlipDir::Plus) => "slides +t",
            PointMode::Slips(SlipDir::Minus) => "slides −t",
        })
    }
}

/// The relative motion at a surface's contact when the motion starts.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum InitialMotion {
    /// The part is at rest relative to the surface.
    #[default]
    AtRest,
    /// The part is already sliding relative to the surface (the surface moves along itself).
    Sliding(SlipDir),
}

/// One contact point of the contact-mode analyses (this one and the caused-motion
/// certificates), in exact geometry: `t` is `n` turned a quarter left and the cone edges are
/// `n ∓ μt`. The squeeze of [`certify_hold`](super::certify_hold) needs `|n| = |t| = 1`, so
/// that `n · e = 1` for both cone edges; the mode enumeration here only needs `|n| = |t|`.
#[derive(Clone, Debug)]
pub(crate) struct ContactPoint {
    /// The surface (0 or 1).
    pub(crate) surface: usize,
    /// The part vertex.
    pub(crate) vertex: usize,
    /// The vertex's offset from the centre of mass in the world.
    pub(crate) p: [BigRational; 2],
    /// The surface's unit contact normal.
    pub(crate) n: [BigRational; 2],
    /// The surface's unit tangent.
    pub(crate) t: [BigRational; 2],
    /// The cone edges `[e⁻, e⁺]`.
    pub(crate) e: [[BigRational; 2]; 2],
}

/// What one contact point does in a [`MotionStart`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct ContactMode {
    /// The surface (0 or 1).
    pub surface: usize,
    /// The part vertex.
    pub vertex: usize,
    /// What it does.
    pub mode: PointMode,
}

/// A consistent start of motion: how the part starts to move when it cannot be held, every
/// contact point's mode with the accelerations they give.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MotionStart {
    /// Every contact point's mode.
    pub modes: Vec<ContactMode>,
    /// Acceleration of the centre of mass, in units of g. Exact.
    #[serde(serialize_with = "ser_q2")]
    pub accel: [BigRational; 2],
    /// Angular acceleration times 1 mm, in units of g (positive counter-clockwise). Exact; at
    /// an orientation whose tan-half is irrational, divided by the scale `s` of
    /// [`Scene::world_offset`] (whose square is rational).
    #[serde(serialize_with = "ser_q")]
    pub alpha: BigRational,
}

fn ser_q<S: serde::Serializer>(x: &BigRational, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(&x.to_string())
}

fn ser_q2<S: serde::Serializer>(x: &[BigRational; 2], s: S) -> Result<S::Ok, S::Error> {
    use serde::ser::SerializeSeq;
    let mut seq = s.serialize_seq(Some(2))?;
    for v in x {
        seq.serialize_element(&v.to_string())?;
    }
    seq.end()
}

/// How a surface's contact behaves in a [`MotionStart`], all its points taken together.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum SurfaceMode {
    Separates,
    Sticks,
    Slips,
}

/// The one-letter name of how a part starts to move. Letters avoid the hexadecimal digits,
/// which name equilibrium labels.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum MotionCode {
    /// `v`: every contact separates; the part falls without rotating.
    FreeFall,
    /// `r`: the part rotates about a sticking contact and leaves the other surface.
    Pivots,
    /// `s`: the part slides along one surface and leaves the other.
    SlidesOff,
    /// `w`: the part slides along both surfaces at once.
    SlidesBoth,
    /// `k`: the part pivots on one contact while slipping on the other.
    PivotsAndSlides,
    /// `t`: the part tracks the surfaces with zero acceleration (a quasi-static slide).
    Tracks,
    /// `m`: several different motions are consistent; the rigid-body model does not decide.
    Ambiguous,
    /// `n`: no motion is consistent (a Painlevé-type inconsistency).
    Inconsistent,
}

impl MotionCode {
    /// The letter.
    pub fn letter(self) -> char {
        match self {
            MotionCode::FreeFall => 'v',
            MotionCode::Pivots => 'r',
            MotionCode::SlidesOff => 's',
            MotionCode::SlidesBoth => 'w',
            MotionCode::PivotsAndSlides => 'k',
            MotionCode::Tracks => 't',
            MotionCode::Ambiguous => 'm',
            MotionCode::Inconsistent => 'n',
        }
    }

    /// A sentence for reports.
    pub fn meaning(self) -> &'static str {
        match self {
            MotionCode::FreeFall => "falls without rotating: every contact separates",
            MotionCode::Pivots => "rotates about a sticking contact and leaves the other surface",
            MotionCode::SlidesOff => "slides along one surface and leaves the other",
            MotionCode::SlidesBoth => "slides along both surfaces",
            MotionCode::PivotsAndSlides => "pivots on one contact while slipping on the other",
            MotionCode::Tracks => "tracks the surfaces without accelerating (quasi-static slide)",
            MotionCode::Ambiguous => "ambiguous: several motions are consistent",
            MotionCode::Inconsistent => "no consistent motion (Painlevé-type inconsistency)",
        }
    }

    /// The code of one motion.
    fn of(m: &MotionStart, surfaces: usize) -> MotionCode {
        if m.accel.iter().all(Zero::is_zero) && m.alpha.is_zero() {
            return MotionCode::Tracks;
        }
        let per: Vec<SurfaceMode> = (0..surfaces)
            .map(|i| {
                let modes: Vec<PointMode> = m
                    .modes
                    .iter()
                    .filter(|x| x.surface == i)
                    .map(|x| x.mode)
                    .collect();
                if modes.iter().any(|x| matches!(x, PointMode::Slips(_))) {
                    SurfaceMode::Slips
                } else if modes.contains(&PointMode::Sticks) {
                    SurfaceMode::Sticks
                } else {
                    SurfaceMode::Separates
                }
            })
            .collect();
        let has = |s: SurfaceMode| per.contains(&s);
        match (
            has(SurfaceMode::Sticks),
            has(SurfaceMode::Slips),
            has(SurfaceMode::Separates),
        ) {
            (false, false, _) => MotionCode::FreeFall,
            (true, false, _) => MotionCode::Pivots,
            (false, true, true) => MotionCode::SlidesOff,
            (false, true, false) => MotionCode::SlidesBoth,
            (true, true, _) => MotionCode::PivotsAndSlides,
        }
    }

    /// The code of a set of consistent motions.
    pub fn of_all(motions: &[MotionStart], surfaces: usize) -> MotionCode {
        let mut codes: Vec<MotionCode> = motions.iter().map(|m| Self::of(m, surfaces)).collect();
        codes.sort();
        codes.dedup();
        match codes.as_slice() {
            [] => MotionCode::Inconsistent,
            [c] => *c,
            _ => MotionCode::Ambiguous,
        }
    }
}

/// An affine function `c₀ + c·λ` of the force magnitudes.
#[derive(Clone)]
struct Affine {
    c0: BigRational,
    c: Vec<BigRational>,
}

impl Scene {
    /// The contact points of this scene, in exact normalised geometry.
    pub(crate) fn points(&self, contacts: &[ContactKind]) -> Vec<ContactPoint> {
        let m = self.part().len();
        let mut out = Vec::new();
        for (i, (c, s)) in contacts.iter().zip(self.surfaces()).enumerate() {
            let d = s.directions();
            for j in c.vertices(m) {
                out.push(ContactPoint {
                    surface: i,
                    vertex: j,
                    p: self.world_offset(j),
                    n: d.n.clone(),
                    t: d.t.clone(),
                    e: d.e.clone(),
                });
            }
        }
        out
    }

    /// Every consistent start of motion from rest (or from the given initial sliding, one entry
    /// per surface), with the surfaces held still (or moving along themselves at constant
    /// speed, which is the same in their frame).
    pub fn consistent_motions(
        &self,
        contacts: &[ContactKind],
        initial: &[InitialMotion],
    ) -> Vec<MotionStart> {
        self.consistent_motions_up_to(contacts, initial, usize::MAX)
    }

    /// [`Scene::consistent_motions`], stopping once `limit` are found: whether there is more
    /// than one needs only two.
    pub(crate) fn consistent_motions_up_to(
        &self,
        contacts: &[ContactKind],
        initial: &[InitialMotion],
        limit: usize,
    ) -> Vec<MotionStart> {
        let points = self.points(contacts);
        // The offsets are s times the true ones (Scene::world_offset): so, in effect, is the
        // part, whose inertia about its centre of mass is then s² times its own.
        let inertia = self.part().inertia() * self.offset_scale_sq();
        let down = [BigRational::zero(), -BigRational::one()];
        enumerate_modes(
            &points,
            initial,
            &inertia,
            std::slice::from_ref(&down),
            limit,
        )
    }
}

/// The modes a contact point at rest may start in, in the order they are tried.
const FROM_REST: [PointMode; 4] = [
    PointMode::Separates,
    PointMode::Sticks,
    PointMode::Slips(SlipDir::Plus),
    PointMode::Slips(SlipDir::Minus),
];

/// Every consistent start of motion of a part (unit mass, inertia `inertia` about its centre
/// of mass, in the units of the points' offsets) at the contact points, each surface still or
/// sliding as `initial` says, under gravity along one of `gravity`'s directions or, for two,
/// along some direction of the arc between them (less than a half turn), stopping once
/// `limit` are found. Gravity's length scales every force and acceleration alike, so it may
/// be any.
pub(crate) fn enumerate_modes(
    points: &[ContactPoint],
    initial: &[InitialMotion],
    inertia: &BigRational,
    gravity: &[Point],
    limit: usize,
) -> Vec<MotionStart> {
    let options: Vec<Vec<PointMode>> = points
        .iter()
        .map(
            |pt| match initial.get(pt.surface).copied().unwrap_or_default() {
                InitialMotion::AtRest => FROM_REST.to_vec(),
                InitialMotion::Sliding(d) => vec![PointMode::Separates, PointMode::Slips(d)],
            },
        )
        .collect();
    let sliding_start: Vec<bool> = points
        .iter()
        .map(|pt| matches!(initial.get(pt.surface), Some(InitialMotion::Sliding(_))))
        .collect();
    let mut out = Vec::new();
    let mut choice = vec![0usize; points.len()];
    loop {
        let modes: Vec<PointMode> = choice.iter().zip(&options).map(|(&c, o)| o[c]).collect();
        if let Some(m) = solve_mode(points, &modes, &sliding_start, inertia, gravity) {
            out.push(m);
            if out.len() >= limit {
                return out;
            }
        }
        // Next combination, odometer style.
        let mut k = 0;
        loop {
            if k == choice.len() {
                return out;
            }
            choice[k] += 1;
            if choice[k] < options[k].len() {
                break;
            }
            choice[k] = 0;
            k += 1;
        }
    }
}

/// The first consistent start of motion from rest, in [`enumerate_modes`]' order, that
/// `wanted` takes: the modes, 4ⁿ for n points, are solved in parallel.
pub(crate) fn first_motion_from_rest(
    points: &[ContactPoint],
    inertia: &BigRational,
    gravity: &[Point],
    wanted: impl Fn(&MotionStart) -> bool + Sync,
) -> Option<MotionStart> {
    use rayon::prelude::*;
    let sliding = vec![false; points.len()];
    (0..FROM_REST.len().pow(points.len() as u32))
        .into_par_iter()
        .find_map_first(|k| {
            // Point 0's mode is k's last base-4 digit: it changes fastest, as in the odometer.
            let modes: Vec<PointMode> = (0..points.len())
                .map(|i| FROM_REST[k / FROM_REST.len().pow(i as u32) % FROM_REST.len()])
                .collect();
            solve_mode(points, &modes, &sliding, inertia, gravity).filter(&wanted)
        })
}

/// Whether the part at the contact points can stay, every point sticking, with gravity along
/// `gravity`: whether the weight can be balanced.
pub(crate) fn can_stay(points: &[ContactPoint], inertia: &BigRational, gravity: &Point) -> bool {
    let modes = vec![PointMode::Sticks; points.len()];
    let sliding = vec![false; points.len()];
    solve_mode(
        points,
        &modes,
        &sliding,
        inertia,
        std::slice::from_ref(gravity),
    )
    .is_some()
}

/// Solves one contact mode under gravity along `gravity`'s one direction, or along some
/// direction of the arc between its two; `Some` when it is consistent.
fn solve_mode(
    points: &[ContactPoint],
    modes: &[PointMode],
    sliding_start: &[bool],
    inertia: &BigRational,
    gravity: &[Point],
) -> Option<MotionStart> {
    // One force magnitude per generator the mode allows.
    let mut gens: Vec<(usize, [BigRational; 2])> = Vec::new();
    for (k, (pt, mode)) in points.iter().zip(modes).enumerate() {
        match mode {
            PointMode::Separates => {}
            PointMode::Sticks => {
                gens.push((k, pt.e[0].clone()));
                gens.push((k, pt.e[1].clone()));
            }
            PointMode::Slips(d) => {
                let e = match d.opposing_edge() {
                    ConeEdge::Minus => &pt.e[0],
                    ConeEdge::Plus => &pt.e[1],
                };
                gens.push((k, e.clone()));
            }
        }
    }
    let nv = gens.len();
    // One gravity direction is a constant; an arc's two are unknowns γ₀, γ₁ ≥ 0 after the λ,
    // with γ₀ + γ₁ = 1: every direction strictly between them is such a sum's, up to length.
    let (g0, arc) = match gravity {
        [g] => (g.clone(), &[][..]),
        _ => ([BigRational::zero(), BigRational::zero()], gravity),
    };
    let nc = nv + arc.len();
    let zero = || vec![BigRational::zero(); nc];
    // a = g + Σ λ d;  α = Σ λ (p × d) / I.
    let mut ax = Affine {
        c0: g0[0].clone(),
        c: zero(),
    };
    let mut ay = Affine {
        c0: g0[1].clone(),
        c: zero(),
    };
    let mut al = Affine {
        c0: BigRational::zero(),
        c: zero(),
    };
    for (v, (k, d)) in gens.iter().enumerate() {
        let p = &points[*k].p;
        ax.c[v] = d[0].clone();
        ay.c[v] = d[1].clone();
        al.c[v] = (&p[0] * &d[1] - &p[1] * &d[0]) / inertia;
    }
    for (i, g) in arc.iter().enumerate() {
        ax.c[nv + i] = g[0].clone();
        ay.c[nv + i] = g[1].clone();
    }
    // The acceleration of point p along direction u: u·a + α·u·(−p_y, pₓ).
    let along = |p: &[BigRational; 2], u: &[BigRational; 2]| {
        let w = &u[1] * &p[0] - &u[0] * &p[1];
        Affine {
            c0: &u[0] * &ax.c0 + &u[1] * &ay.c0 + &w * &al.c0,
            c: (0..nc)
                .map(|v| &u[0] * &ax.c[v] + &u[1] * &ay.c[v] + &w * &al.c[v])
                .collect(),
        }
    };
    let mut eqs: Vec<Affine> = Vec::new();
    let mut strict: Vec<Affine> = Vec::new();
    for ((pt, mode), &sliding) in points.iter().zip(modes).zip(sliding_start) {
        let an = along(&pt.p, &pt.n);
        let at = along(&pt.p, &pt.t);
        match mode {
            PointMode::Separates => strict.push(an),
            PointMode::Sticks => {
                eqs.push(an);
                eqs.push(at);
            }
            PointMode::Slips(d) => {
                eqs.push(an);
                // Starting from rest, the slip must really happen in the assumed direction.
                if !sliding {
                    strict.push(match d {
                        SlipDir::Plus => at,
                        SlipDir::Minus => neg(&at),
                    });
                }
            }
        }
    }
    // Variables: λ (nv of them), the arc's γ, then ε. Maximise ε with every strict row ≥ ε
    // and ε ≤ 1.
    let row = |a: &Affine, eps: i64, rel: Relation| {
        let mut coeffs = a.c.clone();
        coeffs.push(BigRational::from_integer(eps.into()));
        Constraint {
            coeffs,
            relation: rel,
            rhs: -a.c0.clone(),
        }
    };
    let mut rows: Vec<Constraint> = eqs.iter().map(|a| row(a, 0, Relation::Eq)).collect();
    rows.extend(strict.iter().map(|a| row(a, -1, Relation::Ge)));
    if !arc.is_empty() {
        let mut sum = vec![BigRational::zero(); nc + 1];
        for c in &mut sum[nv..nc] {
            *c = BigRational::one();
        }
        rows.push(Constraint {
            coeffs: sum,
            relation: Relation::Eq,
            rhs: BigRational::one(),
        });
    }
    let mut cap = vec![BigRational::zero(); nc];
    cap.push(BigRational::one());
    rows.push(Constraint {
        coeffs: cap,
        relation: Relation::Le,
        rhs: BigRational::one(),
    });
    let mut obj = vec![BigRational::zero(); nc];
    obj.push(BigRational::one());
    let x = match maximize(&obj, &rows) {
        LpOutcome::Optimal { value, x } if strict.is_empty() || value.is_positive() => x,
        LpOutcome::Unbounded => return None,
        _ => return None,
    };
    let eval = |a: &Affine| &a.c0 + a.c.iter().zip(&x).map(|(c, v)| c * v).sum::<BigRational>();
    Some(MotionStart {
        modes: points
            .iter()
            .zip(modes)
            .map(|(pt, &mode)| ContactMode {
                surface: pt.surface,
                vertex: pt.vertex,
                mode,
            })
            .collect(),
        accel: [eval(&ax), eval(&ay)],
        alpha: eval(&al),
    })
}

fn neg(a: &Affine) -> Affine {
    Affine {
        c0: -a.c0.clone(),
        c: a.c.iter().map(|v| -v.clone()).collect(),
    }
}
