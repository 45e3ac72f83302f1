//! Equilibrium decided as a linear program over the contact forces: nonnegative weights on the
//! friction-cone edges whose wrenches sum to the weight's opposite. No determinant, no
//! positive-span test: the exact rational simplex of [`crate::algebra::lp`] answers
//! feasibility.

use num_rational::BigRational as Q;
use num_traits::Zero;

use crate::algebra::lp::{maximize, Constraint, LpOutcome, Relation};

/// A planar wrench `(fₓ, f_y, τ)`, the torque about the centre of mass.
pub(crate) type Wrench = [Q; 3];

/// The wrench of a force along `d` applied at `p` (relative to the centre of mass).
pub(crate) fn wrench(d: &[Q; 2], p: &[Q; 2]) -> Wrench {
    [d[0].clone(), d[1].clone(), &p[0] * &d[1] - &p[1] * &d[0]]
}

/// Whether nonnegative weights on `generators` sum to `target`. An empty set balances only
/// the zero wrench.
pub(crate) fn balances(generators: &[Wrench], target: &Wrench) -> bool {
    if generators.is_empty() {
        return target.iter().all(Zero::is_zero);
    }
    let rows: Vec<Constraint> = (0..3)
        .map(|r| Constraint {
            coeffs: generators.iter().map(|g| g[r].clone()).collect(),
            relation: Relation::Eq,
            rhs: target[r].clone(),
        })
        .collect();
    let zero = vec![Q::zero(); generators.len()];
    !matches!(maximize(&zero, &rows), LpOutcome::Infeasible)
}

/// The two edges of the friction cone at a contact of normal `n` (unnormalised) and
/// coefficient `mu`: `[n − μt, n + μt]` with the tangent `t = (−n_y, n_x)`, of the same length
/// as `n`, so that the edges stay rational.
pub(crate) fn cone_edges(n: &[Q; 2], mu: &Q) -> [[Q; 2]; 2] {
    let t = [-n[1].clone(), n[0].clone()];
    [
        [&n[0] - mu * &t[0], &n[1] - mu * &t[1]],
        [&n[0] + mu * &t[0], &n[1] + mu * &t[1]],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(n: i64) -> Q {
        Q::from_integer(n.into())
    }

    #[test]
    fn a_flat_block_on_a_floor_balances_and_a_lone_corner_off_the_vertical_does_not() {
        let up = [q(0), q(1), q(0)];
        let n = [q(0), q(1)];
        let edges = cone_edges(&n, &q(1));
        let on = |p: [Q; 2]| edges.iter().map(|e| wrench(e, &p)).collect::<Vec<_>>();
        let mut both = on([q(-1), q(-1)]);
        both.extend(on([q(1), q(-1)]));
        assert!(balances(&both, &up));
        assert!(!balances(&on([q(1), q(-1)]), &up));
        assert!(balances(&on([q(0), q(-1)]), &up));
    }
}
