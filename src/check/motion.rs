//! A REGRIP or ROTATE decided along its own parametrisation. The moving angle is
//! `from + δ`, and `u = tan(δ/2)` runs over a rational interval from 0 to the motion's
//! tan-half `U` (the motion must turn less than a half turn). In `u` every vertex (for a
//! ROTATE) or the moving palm's normal (for a REGRIP) is a polynomial vector of degree 2,
//! scaled by the positive `1 + u²`.
//!
//! The critical polynomials are built afresh from that geometry: the contact changes
//! `nᵢ · (q_j − q_k)` (two vertices equidistant along a palm normal), and, with the contacts of
//! each interval between those roots, every 3×3 determinant among the weight's wrench and the
//! cone-edge wrenches (the chirotope of the generators with the weight: while none of these
//! signs changes, whether the weight lies in the cone of any subset of the generators does not
//! change, so neither does the equilibrium nor any slip bit). Their real roots are isolated in
//! the interval exactly, and at one rational sample strictly between consecutive roots the
//! linear program's verdict (contacts and label) must be the certificate's on the piece of the
//! certificate that sample lies in. So a certificate missing a cut where something changes is
//! refused, and so is a wrong label or contact set on any piece.

use num_rational::BigRational as Q;
use num_traits::Zero;

use super::exact::{angle, Pose};
use super::geometry::{direction, placed, up, verdict, verdict_at, Verdict, V};
use super::labels::contacts_match;
use crate::algebra::{isolate_roots_in, Algebraic, Angle, RootInterval, ZPoly};
use crate::plan::CertificateJson;

/// A polynomial in `u` with rational coefficients, lowest degree first.
type P = Vec<Q>;

fn padd(a: &P, b: &P) -> P {
    let mut out = vec![Q::zero(); a.len().max(b.len())];
    for (i, x) in a.iter().enumerate() {
        out[i] += x;
    }
    for (i, x) in b.iter().enumerate() {
        out[i] += x;
    }
    out
}

fn pneg(a: &P) -> P {
    a.iter().map(|x| -x).collect()
}

fn pmul(a: &P, b: &P) -> P {
    if a.is_empty() || b.is_empty() {
        return Vec::new();
    }
    let mut out = vec![Q::zero(); a.len() + b.len() - 1];
    for (i, x) in a.iter().enumerate() {
        if x.is_zero() {
            continue;
        }
        for (j, y) in b.iter().enumerate() {
            out[i + j] += x * y;
        }
    }
    out
}

fn eval(p: &P, u: &Q) -> Q {
    p.iter().rev().fold(Q::zero(), |acc, c| acc * u + c)
}

/// A vector of polynomials.
type PV = [P; 2];

fn constant(v: &V) -> PV {
    [vec![v[0].clone()], vec![v[1].clone()]]
}

/// `v` turned by `δ` with `tan(δ/2) = u`, times `1 + u²`: `((1 − u²)x − 2u y, 2u x + (1 − u²)y)`.
fn turning(v: &V) -> PV {
    let two = Q::from_integer(2.into());
    [
        vec![v[0].clone(), -&two * &v[1], -v[0].clone()],
        vec![v[1].clone(), &two * &v[0], -v[1].clone()],
    ]
}

fn pdot(a: &PV, b: &PV) -> P {
    padd(&pmul(&a[0], &b[0]), &pmul(&a[1], &b[1]))
}

fn at(v: &PV, u: &Q) -> V {
    [eval(&v[0], u), eval(&v[1], u)]
}

/// The motion's geometry in `u`.
struct Line {
    points: Vec<PV>,
    normals: [PV; 2],
    mu: [Q; 2],
}

impl Line {
    fn verdict(&self, u: &Q) -> Verdict {
        let points: Vec<V> = self.points.iter().map(|p| at(p, u)).collect();
        let normals = [at(&self.normals[0], u), at(&self.normals[1], u)];
        verdict(&points, &normals, &self.mu, &up())
    }

    /// Every contact-change polynomial: two vertices at the same height along a palm's normal.
    fn contact_changes(&self) -> Vec<P> {
        let mut out = Vec::new();
        for n in &self.normals {
            for j in 0..self.points.len() {
                for k in j + 1..self.points.len() {
                    let d = [
                        padd(&self.points[j][0], &pneg(&self.points[k][0])),
                        padd(&self.points[j][1], &pneg(&self.points[k][1])),
                    ];
                    out.push(pdot(n, &d));
                }
            }
        }
        out
    }

    /// Every 3×3 determinant among the weight's wrench and the cone-edge wrenches of the
    /// contacts `contacts` (vertex indices per palm), or `None` when every determinant among
    /// the edge wrenches alone vanishes identically: then the wrenches span a plane all along,
    /// and these signs no longer decide which cones hold the weight.
    fn force_changes(&self, contacts: &[Vec<usize>; 2]) -> Option<Vec<P>> {
        let mut w: Vec<[P; 3]> = Vec::new();
        for (i, cs) in contacts.iter().enumerate() {
            // The edges n ∓ μt, t = (−n_y, n_x), as polynomials: linear in n.
            let n = &self.normals[i];
            let mu = vec![self.mu[i].clone()];
            let t = [pneg(&n[1]), n[0].clone()];
            for sign in [-1, 1] {
                let m = if sign < 0 { pneg(&mu) } else { mu.clone() };
                let e = [padd(&n[0], &pmul(&m, &t[0])), padd(&n[1], &pmul(&m, &t[1]))];
                for &k in cs {
                    let p = &self.points[k];
                    let torque = padd(&pmul(&p[0], &e[1]), &pneg(&pmul(&p[1], &e[0])));
                    w.push([e[0].clone(), e[1].clone(), torque]);
                }
            }
        }
        let det2 = |a: &[P; 3], b: &[P; 3]| padd(&pmul(&a[0], &b[2]), &pneg(&pmul(&a[2], &b[0])));
        let mut out = Vec::new();
        let mut spanning = false;
        for a in 0..w.len() {
            for b in a + 1..w.len() {
                // det((0, 1, 0), w_a, w_b), up to sign.
                out.push(det2(&w[a], &w[b]));
                for c in b + 1..w.len() {
                    let minor = |x: &[P; 3], y: &[P; 3], r: usize, s: usize| {
                        padd(&pmul(&x[r], &y[s]), &pneg(&pmul(&x[s], &y[r])))
                    };
                    let d = padd(
                        &padd(
                            &pmul(&w[a][0], &minor(&w[b], &w[c], 1, 2)),
                            &pneg(&pmul(&w[a][1], &minor(&w[b], &w[c], 0, 2))),
                        ),
                        &pmul(&w[a][2], &minor(&w[b], &w[c], 0, 1)),
                    );
                    spanning |= d.iter().any(|c| !c.is_zero());
                    out.push(d);
                }
            }
        }
        spanning.then_some(out)
    }
}

/// The real roots of the polynomials `ps` strictly inside `(lo, hi)`, sorted, without repeats.
/// Identically zero polynomials keep their sign and have none.
fn roots_between(ps: &[P], lo: &Q, hi: &Q) -> Vec<Algebraic> {
    let mut out: Vec<Algebraic> = Vec::new();
    for p in ps {
        let z = ZPoly::from_rational_coeffs(p);
        if z.degree().unwrap_or(0) == 0 {
            continue;
        }
        let sf = z.square_free_part();
        for r in isolate_roots_in(&sf, lo, hi) {
            let a = match r {
                RootInterval::Exact(x) => Some(Algebraic::from_rational(x)),
                RootInterval::Open(a, b) => Algebraic::root_in(&sf, &a, &b),
            };
            out.extend(a);
        }
    }
    out.sort();
    out.dedup();
    out
}

/// A rational strictly between `a` and `b` (`a < b`).
fn between(a: &Algebraic, b: &Algebraic) -> Q {
    let s = Angle::TanHalf(a.clone()).rational_between(&Angle::TanHalf(b.clone()));
    s.rational_tan_half()
        .cloned()
        .unwrap_or_else(|| (a.bounds().1 + b.bounds().0) / Q::from_integer(2.into()))
}

/// A REGRIP of palm `palm` (0 or 1), or a ROTATE (`None`).
pub(crate) type Kind = Option<usize>;

/// What a motion's check found: how many intervals of constant contacts and of constant
/// verdict the critical polynomials cut it into.
pub(crate) struct Decided {
    /// Intervals of constant contacts.
    pub(crate) contact_intervals: usize,
    /// Intervals of constant verdict (each sampled and compared with the certificate).
    pub(crate) samples: usize,
}

/// The tan-half of `b − a`, or `None` when that is 180° (or either angle has an irrational
/// tangent).
fn difference(a: &Angle, b: &Angle) -> Option<Algebraic> {
    b.checked_add(&a.checked_neg()?)?.tan_half().cloned()
}

/// The angle the motion's parameter counts from: `from` itself when its tan-half is rational,
/// else a rational-tan-half angle less than a degree behind it (against the motion), so that
/// the geometry there, the samples and the polynomials in the parameter are rational.
fn reference(from: &Angle, ccw: bool) -> Option<Angle> {
    if from.projective_rational_tan_half().is_some() {
        return Some(from.clone());
    }
    let back = from.checked_add(&Angle::from_degrees(if ccw { -1.0 } else { 1.0 }).angle)?;
    Some(if ccw {
        back.rational_between(from)
    } else {
        from.rational_between(&back)
    })
}

/// Checks a motion from `start` to `end` against its certificate as the file writes it.
pub(crate) fn check_motion(
    part: &[V],
    mu: &[Q; 2],
    kind: Kind,
    start: &Pose,
    end: &Pose,
    ccw: bool,
    cert: &CertificateJson,
) -> Result<Decided, String> {
    let moving = kind.map_or(0, |p| p + 1);
    for c in 0..3 {
        if c != moving && start[c] != end[c] {
            return Err(format!(
                "the end changes an angle the motion keeps (coordinate {c} of θ, φ₁, φ₂)"
            ));
        }
    }
    let (from, to) = (&start[moving], &end[moving]);
    let turn = difference(from, to)
        .ok_or("the motion turns a half turn (not checked: tan-half infinite)")?;
    if turn.sign().is_zero() || turn.sign().is_positive() != ccw {
        return Err(
            "the motion does not turn less than a half turn the way `ccw` says \
                    (the checker covers only those)"
                .into(),
        );
    }
    // u = tan((x − r)/2) along the motion, for the reference r: rational at r's rational
    // samples, algebraic (of degree 2) at an end of irrational tan-half.
    let r = reference(from, ccw).ok_or("an angle has an irrational tangent")?;
    let u_of =
        |x: &Angle| difference(&r, x).ok_or("the motion passes a half turn from its reference");
    let (u_from, u_to) = (u_of(from)?, u_of(to)?);
    if (u_from < u_to) != ccw {
        return Err("the motion turns too close to a half turn (the checker covers less)".into());
    }
    let (lo, hi) = if ccw {
        (u_from, u_to.clone())
    } else {
        (u_to.clone(), u_from)
    };
    let mut at_r = start.clone();
    at_r[moving] = r.clone();
    let base = placed(part, &at_r[0]).ok_or("θ has an irrational tangent")?;
    let n = |i: usize| direction(&at_r[i + 1]).ok_or("a palm angle has an irrational tangent");
    let normals = [n(0)?, n(1)?];
    let line = Line {
        points: base
            .iter()
            .map(|p| {
                if kind.is_none() {
                    turning(p)
                } else {
                    constant(p)
                }
            })
            .collect(),
        normals: [0, 1].map(|i| {
            if kind == Some(i) {
                turning(&normals[i])
            } else {
                constant(&normals[i])
            }
        }),
        mu: mu.clone(),
    };
    // The certificate as written: cuts in order strictly inside the motion, a piece between
    // each two, each piece's sample inside its piece.
    let cuts: Vec<Angle> = cert.cuts.iter().map(angle).collect::<Result<_, _>>()?;
    if cert.pieces.len() != cuts.len() + 1 {
        return Err(format!(
            "the certificate has {} cuts but {} pieces",
            cuts.len(),
            cert.pieces.len()
        ));
    }
    let passes = |a: &Angle, x: &Angle, b: &Angle| {
        if ccw {
            x.is_strictly_between_ccw(a, b)
        } else {
            x.is_strictly_between_ccw(b, a)
        }
    };
    let mut marks: Vec<&Angle> = vec![from];
    marks.extend(cuts.iter());
    marks.push(to);
    for (i, w) in marks.windows(3).enumerate() {
        if !passes(w[0], w[1], w[2]) {
            return Err(format!("cut {i} is not in order inside the motion"));
        }
    }
    let at_u = |u: &Q| r.checked_add(&Angle::from_tan_half(u.clone()));
    // The piece a sample at `x` lies in: the number of cuts the motion passes before it.
    let piece_of = |x: &Angle| cuts.iter().filter(|c| passes(from, c, x)).count();
    let compare = |v: &Verdict, piece: usize, what: &str| -> Result<(), String> {
        let p = &cert.pieces[piece];
        if !contacts_match(&v.contacts, &p.contacts, part.len()) {
            return Err(format!(
                "{what}: the palms touch vertices {:?}, but piece {piece} says {:?}",
                v.contacts, p.contacts
            ));
        }
        if !agrees(&p.label, v) {
            return Err(format!(
                "{what}: the forces give label {}, but piece {piece} says {}",
                v.letter(),
                p.label
            ));
        }
        Ok(())
    };
    for (i, p) in cert.pieces.iter().enumerate() {
        let s = angle(&p.sample)?;
        let (a, b) = (marks[i], marks[i + 1]);
        // A motion may end at its last piece's sample (a walk cut short there).
        let last = i + 1 == cert.pieces.len();
        if !(passes(a, &s, b) || last && &s == to) {
            return Err(format!("piece {i}'s sample is not inside its piece"));
        }
        let u = difference(&r, &s)
            .and_then(|u| u.to_rational())
            .ok_or("a piece's sample has an irrational tan-half")?;
        compare(&line.verdict(&u), i, &format!("at piece {i}'s sample"))?;
    }
    for (k, (pose, written)) in [(start, &cert.ends[0]), (end, &cert.ends[1])]
        .into_iter()
        .enumerate()
    {
        let v = verdict_at(part, mu, pose)?;
        if !agrees(written, &v) {
            return Err(format!(
                "at the motion's {}: the forces give label {}, the certificate {written}",
                ["start", "end"][k],
                v.letter()
            ));
        }
    }
    // The strong check: every interval between consecutive critical roots, sampled.
    let mut stops = vec![lo.clone()];
    stops.extend(
        roots_between(&line.contact_changes(), &lo.bounds().0, &hi.bounds().1)
            .into_iter()
            .filter(|x| x > &lo && x < &hi),
    );
    stops.push(hi);
    let mut decided = Decided {
        contact_intervals: stops.len() - 1,
        samples: 0,
    };
    for w in stops.windows(2) {
        let s = between(&w[0], &w[1]);
        let contacts = line.verdict(&s).contacts;
        // Force changes within this contact interval: the roots in a rational hull of it, then
        // those strictly inside it.
        let changes = line
            .force_changes(&contacts)
            .ok_or("the cone-edge wrenches span only a plane along the motion (not decided)")?;
        let (a, b) = (w[0].bounds().0, w[1].bounds().1);
        let inner: Vec<Algebraic> = roots_between(&changes, &a, &b)
            .into_iter()
            .filter(|r| r > &w[0] && r < &w[1])
            .collect();
        let mut sub = vec![w[0].clone()];
        sub.extend(inner);
        sub.push(w[1].clone());
        for x in sub.windows(2) {
            let mut u = between(&x[0], &x[1]);
            let mut here = at_u(&u).ok_or("a sample has no rational tan-half")?;
            // A sample on a rational cut says nothing about the pieces: move it off.
            while cuts.contains(&here) {
                u = between(&x[0], &Algebraic::from_rational(u));
                here = at_u(&u).ok_or("a sample has no rational tan-half")?;
            }
            let v = line.verdict(&u);
            compare(
                &v,
                piece_of(&here),
                &format!("at {:.6}°", here.to_degrees()),
            )?;
            decided.samples += 1;
        }
    }
    Ok(decided)
}

/// Whether a label as the file writes it says the part is held: a hexadecimal digit.
fn is_held(label: &str) -> bool {
    label.len() == 1 && label.chars().all(|c| c.is_ascii_hexdigit())
}

/// Whether the file's label agrees with the verdict: the same hexadecimal digit when the part
/// is held, and any letter of no equilibrium when it is not (those letters name the planner's
/// contact-mode analysis, which this checker does not redo).
fn agrees(label: &str, v: &Verdict) -> bool {
    match v.bits {
        Some(_) => label.len() == 1 && label.starts_with(v.letter()),
        None => !is_held(label),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polynomials_multiply_and_turn_as_rotations_do() {
        let q = |n: i64| Q::from_integer(n.into());
        assert_eq!(
            pmul(&vec![q(1), q(1)], &vec![q(-1), q(1)]),
            vec![q(-1), q(0), q(1)]
        );
        // A quarter turn (u = 1) of (1, 0), scaled by 2: (0, 2).
        assert_eq!(at(&turning(&[q(1), q(0)]), &q(1)), [q(0), q(2)]);
    }
}
