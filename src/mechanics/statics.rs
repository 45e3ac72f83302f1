//! Friction cones, contact wrenches, and the exact equilibrium and sliding tests.
//!
//! Equilibrium is possible exactly when the upward wrench `(0, 1, 0)` (the reaction that
//! balances the part's weight, which acts through the centre of mass) lies in the convex cone
//! spanned by the wrenches of the friction-cone edges at every contact point. This single test is
//! the paper's force-focus test and positive-span test together. A sliding mode restricts the
//! slipping contact to the one edge that opposes the slip.

use serde::Serialize;
use smallvec::SmallVec;

use crate::algebra::linalg::det3;
use crate::algebra::{Predicate, Scalar, Sign};

use super::cone::{ConeEdge, SlipDir};
use super::contact::{ContactFrame, ContactKind};
use super::scene::Inputs;

/// The wrench `(dₓ, d_y, p × d)` of a force along `d` applied at `p` (relative to the centre of
/// mass).
pub(crate) fn wrench<S: Scalar>(p: &[S; 2], d: &[S; 2]) -> [S; 3] {
    [
        d[0].clone(),
        d[1].clone(),
        p[0].clone() * d[1].clone() - p[1].clone() * d[0].clone(),
    ]
}

/// The cone edge direction `n ∓ μ·t` of surface `i`.
pub(crate) fn edge_dir<S: Scalar>(f: &ContactFrame<S>, i: usize, e: ConeEdge) -> [S; 2] {
    let (n, t, mu) = (&f.n[i], &f.t[i], &f.mu[i]);
    let m = |k: usize| mu.clone() * t[k].clone();
    match e {
        ConeEdge::Minus => [n[0].clone() - m(0), n[1].clone() - m(1)],
        ConeEdge::Plus => [n[0].clone() + m(0), n[1].clone() + m(1)],
    }
}

/// The quasi-static sliding modes possible in equilibrium, as the paper's hexadecimal digit:
/// bit 0 = the part slips `+t₁` on surface 1 (palm 1), bit 1 = slips `−t₁`, bit 2 = slips `+t₂`
/// on surface 2, bit 3 = slips `−t₂`. Slipping on a surface while the other contact sticks
/// covers both "the palm slides out from under the part" and "the other palm drags the part
/// along this palm": only the relative slip matters.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub struct SlidingModes(pub u8);

impl SlidingModes {
    /// The bit of slipping `dir` on surface `surface` (0 or 1).
    pub fn bit(surface: usize, dir: SlipDir) -> u8 {
        1 << (2 * surface + usize::from(dir == SlipDir::Minus))
    }

    /// Whether the part can slip `dir` on `surface` quasi-statically.
    pub fn allows(self, surface: usize, dir: SlipDir) -> bool {
        self.0 & Self::bit(surface, dir) != 0
    }

    /// The hexadecimal digit.
    pub fn digit(self) -> char {
        char::from_digit(u32::from(self.0), 16).unwrap_or('?')
    }
}

/// The upward weight-balancing wrench `g = (0, 1, 0)`.
fn weight<S: Scalar>() -> [S; 3] {
    [S::from_i64(0), S::from_i64(1), S::from_i64(0)]
}

/// `det(g, a, b)` for `g = (0, 1, 0)`: `−(a₀b₂ − a₂b₀)`.
fn det_g<S: Scalar>(a: &[S; 3], b: &[S; 3]) -> S {
    a[2].clone() * b[0].clone() - a[0].clone() * b[2].clone()
}

/// Whether `g = (0, 1, 0)` lies in the closed convex cone spanned by `gens`: whether these
/// contact forces can balance the weight. `None` when a sign is undecided in `S`.
///
/// By Carathéodory's theorem `g` is in the cone exactly when it is a non-negative combination of
/// some linearly independent subset. If the generators span ℝ³, every independent subset extends
/// to an independent triple (with zero weight on the extra generator), so triples decide by
/// Cramer's rule, with the determinants against `g` written out (this is the hot path). Only a
/// cone of rank ≤ 2 needs pairs and single rays.
pub(crate) fn holds_weight<S: Scalar>(gens: &[[S; 3]]) -> Option<bool> {
    let k = gens.len();
    let mut rank3 = false;
    for a in 0..k {
        for b in a + 1..k {
            for c in b + 1..k {
                let (wa, wb, wc) = (&gens[a], &gens[b], &gens[c]);
                let d = det3(&[wa.clone(), wb.clone(), wc.clone()]).sign()?;
                if d.is_zero() {
                    continue;
                }
                rank3 = true;
                // Cramer: λa ∝ det(g, b, c), λb ∝ det(a, g, c) = −det(g, a, c),
                // λc ∝ det(a, b, g) = det(g, a, b), each with the sign of d or zero.
                let ok = |s: Sign| s.is_zero() || s == d;
                if ok(det_g(wb, wc).sign()?)
                    && ok((-det_g(wa, wc)).sign()?)
                    && ok(det_g(wa, wb).sign()?)
                {
                    return Some(true);
                }
            }
        }
    }
    if rank3 {
        return Some(false);
    }
    cone_contains_low_rank(&weight(), gens)
}

/// Cone membership of `g` for generators spanning a plane or a line.
fn cone_contains_low_rank<S: Scalar>(g: &[S; 3], gens: &[[S; 3]]) -> Option<bool> {
    let k = gens.len();
    let cross = |a: &[S; 3], b: &[S; 3]| {
        [
            a[1].clone() * b[2].clone() - a[2].clone() * b[1].clone(),
            a[2].clone() * b[0].clone() - a[0].clone() * b[2].clone(),
            a[0].clone() * b[1].clone() - a[1].clone() * b[0].clone(),
        ]
    };
    let dot3 = |a: &[S; 3], b: &[S; 3]| {
        a[0].clone() * b[0].clone() + a[1].clone() * b[1].clone() + a[2].clone() * b[2].clone()
    };
    let is_zero3 = |v: &[S; 3]| -> Option<bool> {
        Some(v[0].sign()?.is_zero() && v[1].sign()?.is_zero() && v[2].sign()?.is_zero())
    };
    let mut rank2 = false;
    for a in 0..k {
        for b in a + 1..k {
            let n = cross(&gens[a], &gens[b]);
            if is_zero3(&n)? {
                continue;
            }
            rank2 = true;
            // g in the plane of a and b, with non-negative weights
            // λa ∝ (g × b)·(a × b) and λb ∝ (a × g)·(a × b).
            if !dot3(g, &n).sign()?.is_zero() {
                continue;
            }
            let la = dot3(&cross(g, &gens[b]), &n).sign()?;
            let lb = dot3(&cross(&gens[a], g), &n).sign()?;
            if la != Sign::Negative && lb != Sign::Negative {
                return Some(true);
            }
        }
    }
    if rank2 {
        return Some(false);
    }
    for w in gens {
        if is_zero3(&cross(g, w))? && dot3(g, w).sign()? == Sign::Positive {
            return Some(true);
        }
    }
    is_zero3(g)
}

/// The static part of a label: the contacts, whether equilibrium is possible, and the sliding
/// modes.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct StaticOutcome {
    /// What each surface touches, in surface order.
    pub contacts: Vec<ContactKind>,
    /// Whether the contact forces can balance the weight.
    pub equilibrium: bool,
    /// Which surfaces the part can slip on quasi-statically (empty without equilibrium).
    pub sliding: SlidingModes,
}

/// Appends the force generators of surface `i`'s contact to `out`: `(vertex, direction)` for
/// the given edges at each contact point. Lists built from several contacts are filled in
/// place, where returning and extending would copy each inline list.
fn push_contact_forces<S: Scalar>(
    out: &mut Generators<S>,
    f: &ContactFrame<S>,
    i: usize,
    contact: ContactKind,
    edges: &[ConeEdge],
) {
    let m = f.p.len();
    let (vertices, count) = match contact {
        ContactKind::Vertex(j) => ([j, j], 1),
        ContactKind::Edge(k) => ([k, (k + 1) % m], 2),
    };
    for &j in &vertices[..count] {
        for &e in edges {
            out.push((j, edge_dir(f, i, e)));
        }
    }
}

/// Force generators `(vertex, direction)`: two palms' contacts give at most eight, kept inline
/// (a slice labels hundreds of cells, each with a few such lists).
pub(crate) type Generators<S> = SmallVec<[(usize, [S; 2]); 8]>;

/// Whether forces along `gens` (each applied at a part vertex) can balance the weight.
///
/// Forces that all act at one point (both palms on one vertex, or one palm on one vertex) are
/// decided directly: their torque about the centre of mass is zero exactly when the point is on
/// the centre-of-mass vertical, and their sum must point straight up. This keeps the filters from
/// meeting the structurally zero determinants of such rank-deficient cones.
pub(crate) fn forces_hold_weight<S: Scalar>(
    f: &ContactFrame<S>,
    gens: &[(usize, [S; 2])],
) -> Option<bool> {
    let Some(&(j, _)) = gens.first() else {
        return Some(false);
    };
    if gens.iter().all(|(k, _)| *k == j) {
        if !f.p[j][0].sign()?.is_zero() {
            return Some(false);
        }
        let dirs: SmallVec<[[S; 2]; 8]> = gens.iter().map(|(_, d)| d.clone()).collect();
        return points_up(&dirs);
    }
    let wrenches: SmallVec<[[S; 3]; 8]> = gens.iter().map(|(k, d)| wrench(&f.p[*k], d)).collect();
    holds_weight(&wrenches)
}

/// Whether `(0, 1)` lies in the planar cone of `dirs`.
fn points_up<S: Scalar>(dirs: &[[S; 2]]) -> Option<bool> {
    // cross(a, up) = aₓ and cross(up, b) = −bₓ for up = (0, 1).
    for (a, da) in dirs.iter().enumerate() {
        if da[0].sign()?.is_zero() && da[1].sign()? == Sign::Positive {
            return Some(true);
        }
        for db in &dirs[a + 1..] {
            let c = (da[0].clone() * db[1].clone() - da[1].clone() * db[0].clone()).sign()?;
            let (first, second) = match c {
                Sign::Positive => (da, db),
                Sign::Negative => (db, da),
                Sign::Zero => continue,
            };
            // up lies between first and second (counter-clockwise, less than a half turn).
            if first[0].sign()? != Sign::Negative && second[0].sign()? != Sign::Positive {
                return Some(true);
            }
        }
    }
    Some(false)
}

/// The predicate that finds what each surface touches. It is decided on its own, before
/// [`StaticPredicate`]: at a flush contact its tie is a zero no filter can decide, and exact
/// arithmetic on a few dot products is far cheaper than on the whole statics.
pub(crate) struct ContactPredicate<'a> {
    pub(crate) inputs: &'a Inputs,
}

impl Predicate for ContactPredicate<'_> {
    type Output = Vec<ContactKind>;

    fn eval<S: Scalar>(&self) -> Option<Vec<ContactKind>> {
        let f = ContactFrame::<S>::new(self.inputs);
        (0..f.n.len()).map(|i| f.contact(i)).collect()
    }
}

/// The predicate that computes a [`StaticOutcome`], given the contacts.
pub(crate) struct StaticPredicate<'a> {
    pub(crate) inputs: &'a Inputs,
    /// What each surface touches, as [`ContactPredicate`] decided.
    pub(crate) contacts: &'a [ContactKind],
}

impl Predicate for StaticPredicate<'_> {
    type Output = StaticOutcome;

    fn eval<S: Scalar>(&self) -> Option<StaticOutcome> {
        let f = ContactFrame::<S>::new(self.inputs);
        let contacts = self.contacts.to_vec();
        let mut all = Generators::new();
        for (i, &contact) in contacts.iter().enumerate() {
            push_contact_forces(&mut all, &f, i, contact, &ConeEdge::BOTH);
        }
        let equilibrium = forces_hold_weight(&f, &all)?;
        let mut sliding = 0u8;
        if equilibrium {
            for (i, &slipping) in contacts.iter().enumerate() {
                for dir in SlipDir::BOTH {
                    let mut gens = Generators::new();
                    push_contact_forces(&mut gens, &f, i, slipping, &[dir.opposing_edge()]);
                    for (j, &other) in contacts.iter().enumerate() {
                        if j != i {
                            push_contact_forces(&mut gens, &f, j, other, &ConeEdge::BOTH);
                        }
                    }
                    if forces_hold_weight(&f, &gens)? {
                        sliding |= SlidingModes::bit(i, dir);
                    }
                }
            }
        }
        Some(StaticOutcome {
            contacts,
            equilibrium,
            sliding: SlidingModes(sliding),
        })
    }
}
