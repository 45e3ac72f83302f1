//! Exact linear programming over ℚ: a dense two-phase simplex with Bland's rule.
//!
//! The problems here are tiny (the contact-mode systems of the mechanics have at most a dozen
//! unknowns), so a dense tableau in exact rationals is both simple and fast enough. Bland's rule
//! makes the method terminate on degenerate problems, which exact arithmetic meets often.

use num_rational::BigRational;
use num_traits::{Signed, Zero};

/// How a constraint row relates its left side to its right side.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Relation {
    /// `a·x ≤ b`
    Le,
    /// `a·x = b`
    Eq,
    /// `a·x ≥ b`
    Ge,
}

/// One constraint `a·x (≤ | = | ≥) b`.
#[derive(Clone, Debug)]
pub struct Constraint {
    /// Coefficients `a`, one per variable.
    pub coeffs: Vec<BigRational>,
    /// The relation.
    pub relation: Relation,
    /// The right side `b`.
    pub rhs: BigRational,
}

/// The outcome of [`maximize`].
#[derive(Clone, Debug, PartialEq)]
pub enum LpOutcome {
    /// No `x ≥ 0` satisfies the constraints.
    Infeasible,
    /// The objective grows without bound.
    Unbounded,
    /// An optimal vertex.
    Optimal {
        /// The optimal objective value.
        value: BigRational,
        /// An optimal point.
        x: Vec<BigRational>,
    },
}

struct Tableau {
    /// Rows of `[coefficients…, rhs]`.
    rows: Vec<Vec<BigRational>>,
    /// The basic variable of each row.
    basis: Vec<usize>,
    /// Number of columns before the rhs.
    cols: usize,
}

impl Tableau {
    fn pivot(&mut self, r: usize, c: usize) {
        let p = self.rows[r][c].clone();
        for v in self.rows[r].iter_mut() {
            *v /= &p;
        }
        let pivot_row = self.rows[r].clone();
        for (i, row) in self.rows.iter_mut().enumerate() {
            if i == r || row[c].is_zero() {
                continue;
            }
            let f = row[c].clone();
            for (v, pv) in row.iter_mut().zip(&pivot_row) {
                *v -= &f * pv;
            }
        }
        self.basis[r] = c;
    }

    /// Reduced costs of `obj` (a cost per column) with respect to the current basis.
    fn reduced(&self, obj: &[BigRational]) -> Vec<BigRational> {
        let mut red: Vec<BigRational> = obj.to_vec();
        for (row, &b) in self.rows.iter().zip(&self.basis) {
            let cb = &obj[b];
            if cb.is_zero() {
                continue;
            }
            for (j, v) in red.iter_mut().enumerate() {
                *v -= cb * &row[j];
            }
        }
        red
    }

    /// Maximises `obj` over the columns `allowed`; returns false when unbounded.
    fn optimise(&mut self, obj: &[BigRational], allowed: &dyn Fn(usize) -> bool) -> bool {
        loop {
            let red = self.reduced(obj);
            // Bland: the lowest-index column that improves the objective enters.
            let Some(c) = (0..self.cols).find(|&j| allowed(j) && red[j].is_positive()) else {
                return true;
            };
            let mut best: Option<(usize, BigRational)> = None;
            for (i, row) in self.rows.iter().enumerate() {
                if row[c].is_positive() {
                    let ratio = &row[self.cols] / &row[c];
                    let better = match &best {
                        None => true,
                        Some((bi, br)) => {
                            ratio < *br || ratio == *br && self.basis[i] < self.basis[*bi]
                        }
                    };
                    if better {
                        best = Some((i, ratio));
                    }
                }
            }
            match best {
                Some((r, _)) => self.pivot(r, c),
                None => return false,
            }
        }
    }
}

/// Maximises `objective·x` subject to `constraints` and `x ≥ 0`.
///
/// ```
/// use num_rational::BigRational;
/// use twopalm::algebra::lp::{maximize, Constraint, LpOutcome, Relation};
/// let q = |n: i64| BigRational::from_integer(n.into());
/// // max x + y with x + 2y ≤ 4, 3x + y ≤ 6: the optimum 14/5 is at (8/5, 6/5).
/// let rows = vec![
///     Constraint { coeffs: vec![q(1), q(2)], relation: Relation::Le, rhs: q(4) },
///     Constraint { coeffs: vec![q(3), q(1)], relation: Relation::Le, rhs: q(6) },
/// ];
/// match maximize(&[q(1), q(1)], &rows) {
///     LpOutcome::Optimal { value, .. } => assert_eq!(value, BigRational::new(14.into(), 5.into())),
///     other => panic!("{other:?}"),
/// }
/// ```
pub fn maximize(objective: &[BigRational], constraints: &[Constraint]) -> LpOutcome {
    let n = objective.len();
    let m = constraints.len();
    // Columns: the n variables, one slack or surplus per inequality, one artificial per ≥ or =.
    let n_slack = constraints
        .iter()
        .filter(|c| c.relation != Relation::Eq)
        .count();
    let n_art = constraints
        .iter()
        .filter(|c| {
            let flip = c.rhs.is_negative();
            matches!(
                (c.relation, flip),
                (Relation::Ge, false) | (Relation::Le, true) | (Relation::Eq, _)
            )
        })
        .count();
    let cols = n + n_slack + n_art;
    let mut rows = Vec::with_capacity(m);
    let mut basis = Vec::with_capacity(m);
    let (mut next_slack, mut next_art) = (n, n + n_slack);
    for c in constraints {
        let flip = c.rhs.is_negative();
        let sign = |x: &BigRational| if flip { -x.clone() } else { x.clone() };
        let mut row = vec![BigRational::zero(); cols + 1];
        for (j, a) in c.coeffs.iter().enumerate().take(n) {
            row[j] = sign(a);
        }
        row[cols] = sign(&c.rhs);
        let relation = match (c.relation, flip) {
            (Relation::Le, true) => Relation::Ge,
            (Relation::Ge, true) => Relation::Le,
            (r, _) => r,
        };
        match relation {
            Relation::Le => {
                row[next_slack] = BigRational::from_integer(1.into());
                basis.push(next_slack);
                next_slack += 1;
            }
            Relation::Ge => {
                row[next_slack] = BigRational::from_integer((-1).into());
                next_slack += 1;
                row[next_art] = BigRational::from_integer(1.into());
                basis.push(next_art);
                next_art += 1;
            }
            Relation::Eq => {
                row[next_art] = BigRational::from_integer(1.into());
                basis.push(next_art);
                next_art += 1;
            }
        }
        rows.push(row);
    }
    let mut t = Tableau { rows, basis, cols };
    let is_art = |j: usize| j >= n + n_slack;
    if n_art > 0 {
        // Phase I: maximise −Σ artificials.
        let phase1: Vec<BigRational> = (0..cols)
            .map(|j| BigRational::from_integer(if is_art(j) { -1 } else { 0 }.into()))
            .collect();
        t.optimise(&phase1, &|_| true);
        let infeasible = t
            .rows
            .iter()
            .zip(&t.basis)
            .any(|(row, &b)| is_art(b) && !row[cols].is_zero());
        if infeasible {
            return LpOutcome::Infeasible;
        }
        // Drive zero-valued artificials out of the basis; drop rows that are redundant.
        let mut r = 0;
        while r < t.rows.len() {
            if is_art(t.basis[r]) {
                match (0..n + n_slack).find(|&j| !t.rows[r][j].is_zero()) {
                    Some(c) => t.pivot(r, c),
                    None => {
                        t.rows.remove(r);
                        t.basis.remove(r);
                        continue;
                    }
                }
            }
            r += 1;
        }
    }
    let mut obj = vec![BigRational::zero(); cols];
    obj[..n].clone_from_slice(objective);
    if !t.optimise(&obj, &|j| !is_art(j)) {
        return LpOutcome::Unbounded;
    }
    let mut x = vec![BigRational::zero(); n];
    for (row, &b) in t.rows.iter().zip(&t.basis) {
        if b < n {
            x[b] = row[cols].clone();
        }
    }
    let value = objective.iter().zip(&x).map(|(c, v)| c * v).sum();
    LpOutcome::Optimal { value, x }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(n: i64) -> BigRational {
        BigRational::from_integer(n.into())
    }

    fn row(c: &[i64], relation: Relation, rhs: i64) -> Constraint {
        Constraint {
            coeffs: c.iter().map(|&v| q(v)).collect(),
            relation,
            rhs: q(rhs),
        }
    }

    #[test]
    fn infeasible_unbounded_and_equalities() {
        // x ≥ 2 and x ≤ 1.
        let rows = [row(&[1], Relation::Ge, 2), row(&[1], Relation::Le, 1)];
        assert_eq!(maximize(&[q(1)], &rows), LpOutcome::Infeasible);
        // max x with x − y = 1: unbounded.
        assert_eq!(
            maximize(&[q(1), q(0)], &[row(&[1, -1], Relation::Eq, 1)]),
            LpOutcome::Unbounded
        );
        // max −x − y with x + y = 3, x − y ≥ −1 (rhs negative flips the row).
        let rows = [
            row(&[1, 1], Relation::Eq, 3),
            row(&[1, -1], Relation::Ge, -1),
        ];
        match maximize(&[q(-1), q(-1)], &rows) {
            LpOutcome::Optimal { value, x } => {
                assert_eq!(value, q(-3));
                assert_eq!(&x[0] + &x[1], q(3));
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn degenerate_redundant_equalities() {
        // The same equality twice, plus a degenerate vertex at the origin.
        let rows = [
            row(&[1, 1, 1], Relation::Eq, 1),
            row(&[2, 2, 2], Relation::Eq, 2),
            row(&[1, -1, 0], Relation::Le, 0),
            row(&[-1, 1, 0], Relation::Le, 0),
        ];
        match maximize(&[q(0), q(0), q(1)], &rows) {
            LpOutcome::Optimal { value, .. } => assert_eq!(value, q(1)),
            other => panic!("{other:?}"),
        }
    }
}
