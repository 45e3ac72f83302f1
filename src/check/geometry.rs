//! The contact geometry of a configuration, rebuilt from exact numbers alone: the part's
//! vertices in the world turned by its orientation's rational direction, each palm's normal
//! as such a direction (`(1 − t², 2t)` for a rational tan-half `t`), the
//! vertices each palm touches (those minimising the dot product with its normal: the palm's
//! line is the part's supporting line along it), and the static verdict there by linear
//! programming ([`super::forces`]).

use num_rational::BigRational as Q;
use num_traits::{One, Zero};

use super::forces::{balances, cone_edges, wrench, Wrench};
use crate::algebra::Angle;

/// A point or a direction with exact coordinates.
pub(crate) type V = [Q; 2];

/// A rational positive multiple of `(cos, sin)` of an angle: `(1 − t², 2t)` for a rational
/// tan-half `t`, `(−1, 0)` at 180°, the direction itself for a flush angle on an edge of
/// irrational length ([`Angle::direction`]). `None` for an angle of irrational tangent.
pub(crate) fn direction(a: &Angle) -> Option<V> {
    a.direction().map(|(x, y)| [x, y])
}

/// `v` turned by the angle of direction `d` and scaled by `|d|` (positive): their product as
/// complex numbers.
pub(crate) fn turned(v: &V, d: &V) -> V {
    [&d[0] * &v[0] - &d[1] * &v[1], &d[1] * &v[0] + &d[0] * &v[1]]
}

/// The dot product.
pub(crate) fn dot(a: &V, b: &V) -> Q {
    &a[0] * &b[0] + &a[1] * &b[1]
}

/// The vertices minimising `n · v`, in increasing index order.
pub(crate) fn touching(points: &[V], n: &V) -> Vec<usize> {
    let d: Vec<Q> = points.iter().map(|p| dot(n, p)).collect();
    let Some(min) = d.iter().min() else {
        return Vec::new();
    };
    (0..d.len()).filter(|&k| &d[k] == min).collect()
}

/// The static verdict at a configuration: the vertices each palm touches, and `None` when no
/// contact forces in the cones balance the weight, or the slip bits (bit 0 the part slips `+t₁`
/// on palm 1, bit 1 `−t₁`, bit 2 `+t₂`, bit 3 `−t₂`) as the plan file's labels write them.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct Verdict {
    /// The vertices touching palm 1 and palm 2.
    pub(crate) contacts: [Vec<usize>; 2],
    /// The slip bits when the part can be held.
    pub(crate) bits: Option<u8>,
}

impl Verdict {
    /// The label as the plan file writes a held one: a hexadecimal digit; `-` otherwise.
    pub(crate) fn letter(&self) -> char {
        match self.bits {
            Some(b) => char::from_digit(u32::from(b), 16).unwrap_or('?'),
            None => '-',
        }
    }
}

/// What a palm contributes: its normal, friction, and the points touching it.
pub(crate) struct Touch<'a> {
    /// The normal, unnormalised.
    pub(crate) normal: &'a V,
    /// Its friction coefficient.
    pub(crate) mu: &'a Q,
    /// The contact points, relative to the centre of mass.
    pub(crate) points: Vec<&'a V>,
}

/// The generators of palm `touch`'s forces: both cone edges at every point, or only the edge
/// `which` (0 the `n − μt` edge, 1 the `n + μt` edge) when the part slips on it.
pub(crate) fn generators(touch: &Touch<'_>, which: Option<usize>) -> Vec<Wrench> {
    let edges = cone_edges(touch.normal, touch.mu);
    let mut out = Vec::new();
    for p in &touch.points {
        for (k, e) in edges.iter().enumerate() {
            if which.is_none_or(|w| w == k) {
                out.push(wrench(e, p));
            }
        }
    }
    out
}

/// The upward unit wrench, the weight's opposite, with no torque about the centre of mass.
pub(crate) fn up() -> Wrench {
    [Q::zero(), Q::one(), Q::zero()]
}

/// The verdict for two palms of normals `normals` touching the part whose vertices (relative
/// to the centre of mass, in the world) are `points`. The part is held when some forces in
/// both cones balance `target`; it can slip `±tᵢ` on palm i when forces on the one edge of
/// cone i that opposes the slip (`n − μt` for `+t`) and anywhere in the other cone do.
pub(crate) fn verdict(points: &[V], normals: &[V; 2], mu: &[Q; 2], target: &Wrench) -> Verdict {
    let contacts = [touching(points, &normals[0]), touching(points, &normals[1])];
    let touch = |i: usize| Touch {
        normal: &normals[i],
        mu: &mu[i],
        points: contacts[i].iter().map(|&k| &points[k]).collect(),
    };
    let (t1, t2) = (touch(0), touch(1));
    let held = |a: Option<usize>, b: Option<usize>| {
        let mut g = generators(&t1, a);
        g.extend(generators(&t2, b));
        balances(&g, target)
    };
    let bits = held(None, None).then(|| {
        let slips = [
            (Some(0), None),
            (Some(1), None),
            (None, Some(0)),
            (None, Some(1)),
        ];
        slips
            .iter()
            .enumerate()
            .filter(|(_, &(a, b))| held(a, b))
            .fold(0u8, |acc, (bit, _)| acc | (1 << bit))
    });
    Verdict { contacts, bits }
}

/// The part's vertices relative to its centre of mass in the world at orientation `theta`,
/// scaled by `|d|` for θ's [`direction`] `d` (a positive factor no verdict sees: every contact
/// normal, the target's torque and the contact order are unchanged by it). `None` for an
/// orientation of irrational tangent.
pub(crate) fn placed(part: &[V], theta: &Angle) -> Option<Vec<V>> {
    let d = direction(theta)?;
    Some(part.iter().map(|v| turned(v, &d)).collect())
}

/// The static verdict at a two-palm configuration `(θ, φ₁, φ₂)`.
pub(crate) fn verdict_at(part: &[V], mu: &[Q; 2], c: &[Angle; 3]) -> Result<Verdict, String> {
    let points = placed(part, &c[0]).ok_or("θ has an irrational tangent")?;
    let n = |a: &Angle| direction(a).ok_or("a palm angle has an irrational tangent");
    Ok(verdict(&points, &[n(&c[1])?, n(&c[2])?], mu, &up()))
}

/// Whether the part rests on edge `edge` of `part` (vertices relative to the centre of mass, in
/// the part's frame) lying flush on palm 1 alone at `phi` with friction `mu`: forces in the
/// cones at the edge's two ends balance the weight. Decided in the part's frame, where the
/// palm's normal is the edge's inward normal `(−e_y, e_x)` and "up" is that normal turned by
/// 90° − φ, so no orientation of the part is needed (it may be irrational).
pub(crate) fn rests_alone(part: &[V], edge: usize, phi: &Angle, mu: &Q) -> Option<bool> {
    let (a, b) = (&part[edge], &part[(edge + 1) % part.len()]);
    let e = [&b[0] - &a[0], &b[1] - &a[1]];
    let n = [-e[1].clone(), e[0].clone()];
    let quarter = Angle::from_tan_half(Q::one());
    let by = quarter.checked_add(&phi.checked_neg()?)?;
    let lift = turned(&n, &direction(&by)?);
    let touch = Touch {
        normal: &n,
        mu,
        points: vec![a, b],
    };
    Some(balances(
        &generators(&touch, None),
        &[lift[0].clone(), lift[1].clone(), Q::zero()],
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(n: i64) -> Q {
        Q::from_integer(n.into())
    }

    #[test]
    fn a_square_between_a_floor_and_a_wall_is_held_and_touches_its_bottom_edge() {
        let square = [[q(-1), q(-1)], [q(1), q(-1)], [q(1), q(1)], [q(-1), q(1)]];
        let normals = [[q(0), q(1)], [q(-1), q(0)]];
        let v = verdict(&square, &normals, &[q(1), q(1)], &up());
        assert_eq!(v.contacts, [vec![0, 1], vec![1, 2]]);
        assert!(v.bits.is_some());
        assert_eq!(direction(&Angle::from_tan_half(q(1))), Some([q(0), q(2)]));
        // On its bottom edge: held on a floor, sliding off a palm tilted past 45° at μ = 1/2.
        let flat = Angle::from_tan_half(q(1));
        assert_eq!(rests_alone(&square, 0, &flat, &q(1)), Some(true));
        let steep = Angle::from_tan_half(Q::new(1.into(), 3.into()));
        assert_eq!(
            rests_alone(&square, 0, &steep, &Q::new(1.into(), 2.into())),
            Some(false)
        );
    }
}
