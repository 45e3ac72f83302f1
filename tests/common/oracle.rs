//! An independent check of the two-palm static labels, shared by tests/mechanics_oracle.rs and
//! the `classify` fuzz target (fuzz/fuzz_targets/classify.rs includes this file by path).
//!
//! It shares no code with the library's mechanics: it finds contacts from exact normalised
//! geometry, builds the wrench generators itself, and decides cone membership by basis
//! enumeration — for every subset of at most three generators it solves `Σ λᵢ wᵢ = g` by exact
//! Gaussian elimination and looks for a solution with `λ ≥ 0`.

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, Zero};
use twopalm::algebra::{Angle, ExactKernel};
use twopalm::mechanics::{ContactKind, Scene, SlidingModes};
use twopalm::task::Task;

/// Exact rationals.
pub(crate) type Q = BigRational;

/// The rational `n/d`.
pub(crate) fn q(n: i64, d: i64) -> Q {
    Q::new(BigInt::from(n), BigInt::from(d))
}

/// Exact unit direction of tan-half `t`.
fn unit(t: &Q) -> [Q; 2] {
    let one = Q::one();
    let den = &one + t * t;
    [
        (&one - t * t) / &den,
        (Q::from_integer(2.into()) * t) / &den,
    ]
}

/// Solves `Σ λᵢ wᵢ = g` for the given columns, returning the unique solution if the columns are
/// independent and the system is consistent.
fn solve(cols: &[[Q; 3]], g: &[Q; 3]) -> Option<Vec<Q>> {
    let k = cols.len();
    // Augmented 3 × (k + 1) matrix.
    let mut m: Vec<Vec<Q>> = (0..3)
        .map(|r| {
            let mut row: Vec<Q> = cols.iter().map(|c| c[r].clone()).collect();
            row.push(g[r].clone());
            row
        })
        .collect();
    let mut pivot_row = 0;
    let mut pivots = Vec::new();
    for c in 0..k {
        let Some(r) = (pivot_row..3).find(|&r| !m[r][c].is_zero()) else {
            return None; // dependent columns: a smaller subset covers this case
        };
        m.swap(pivot_row, r);
        let p = m[pivot_row][c].clone();
        for v in m[pivot_row].iter_mut() {
            *v /= &p;
        }
        for r2 in 0..3 {
            if r2 != pivot_row && !m[r2][c].is_zero() {
                let f = m[r2][c].clone();
                let src = m[pivot_row].clone();
                for (v, s) in m[r2].iter_mut().zip(&src) {
                    *v -= &f * s;
                }
            }
        }
        pivots.push(c);
        pivot_row += 1;
    }
    // Consistency: rows below the pivots must have a zero right-hand side.
    if (pivot_row..3).any(|r| !m[r][k].is_zero()) {
        return None;
    }
    Some((0..k).map(|i| m[i][k].clone()).collect())
}

fn in_cone(gens: &[[Q; 3]], g: &[Q; 3]) -> bool {
    let n = gens.len();
    for mask in 1u32..(1 << n) {
        if mask.count_ones() > 3 {
            continue;
        }
        let cols: Vec<[Q; 3]> = (0..n)
            .filter(|i| mask >> i & 1 == 1)
            .map(|i| gens[i].clone())
            .collect();
        if let Some(l) = solve(&cols, g) {
            if l.iter().all(|x| !x.is_negative()) {
                return true;
            }
        }
    }
    false
}

/// What the oracle finds at one configuration.
pub(crate) struct Oracle {
    /// What each palm touches.
    pub(crate) contacts: Vec<ContactKind>,
    /// Whether the contact forces can balance the weight.
    pub(crate) equilibrium: bool,
    /// The sliding bits: bit `2i` slipping +t on palm i, bit `2i + 1` slipping −t.
    pub(crate) sliding: u8,
}

/// The oracle's labels for the part `vertices` (relative to its centre of mass) at
/// tan-halves `s` (θ) and `t` (φ₁, φ₂), with friction `mu`.
pub(crate) fn oracle(vertices: &[[Q; 2]], s: &Q, t: [&Q; 2], mu: [&Q; 2]) -> Oracle {
    let r = unit(s);
    let p: Vec<[Q; 2]> = vertices
        .iter()
        .map(|v| [&r[0] * &v[0] - &r[1] * &v[1], &r[1] * &v[0] + &r[0] * &v[1]])
        .collect();
    let m = p.len();
    let mut contacts = Vec::new();
    // Per palm: contact points with their two edge wrenches [e⁻, e⁺].
    let mut wr: Vec<Vec<[[Q; 3]; 2]>> = Vec::new();
    for i in 0..2 {
        let n = unit(t[i]);
        let tan = [-n[1].clone(), n[0].clone()];
        let h: Vec<Q> = p.iter().map(|x| &n[0] * &x[0] + &n[1] * &x[1]).collect();
        let min = h.iter().min().unwrap().clone();
        let at: Vec<usize> = (0..m).filter(|&j| h[j] == min).collect();
        let kind = match at.as_slice() {
            [j] => ContactKind::Vertex(*j),
            [a, b] if *b == a + 1 => ContactKind::Edge(*a),
            [0, b] if *b == m - 1 => ContactKind::Edge(m - 1),
            other => panic!("unexpected contact set {other:?}"),
        };
        contacts.push(kind);
        let edge = |sign: i64| {
            let k = Q::from_integer(sign.into()) * mu[i];
            [&n[0] + &k * &tan[0], &n[1] + &k * &tan[1]]
        };
        let (em, ep) = (edge(-1), edge(1));
        let w =
            |pt: &[Q; 2], d: &[Q; 2]| [d[0].clone(), d[1].clone(), &pt[0] * &d[1] - &pt[1] * &d[0]];
        wr.push(at.iter().map(|&j| [w(&p[j], &em), w(&p[j], &ep)]).collect());
    }
    let g = [Q::zero(), Q::one(), Q::zero()];
    let all: Vec<[Q; 3]> = wr.iter().flatten().flat_map(|pair| pair.clone()).collect();
    let equilibrium = in_cone(&all, &g);
    let mut sliding = 0;
    if equilibrium {
        for i in 0..2 {
            for (bit, edge) in [(0, 0usize), (1, 1usize)] {
                // Slipping +t puts the force on e⁻ (index 0); slipping −t on e⁺ (index 1).
                let mut gens: Vec<[Q; 3]> = wr[i].iter().map(|pair| pair[edge].clone()).collect();
                gens.extend(wr[1 - i].iter().flat_map(|pair| pair.clone()));
                if in_cone(&gens, &g) {
                    sliding |= 1 << (2 * i + bit);
                }
            }
        }
    }
    Oracle {
        contacts,
        equilibrium,
        sliding,
    }
}

/// Labels one configuration with the library and with the oracle, asserts they agree, and
/// returns the oracle's answer.
pub(crate) fn check_case(task: &Task, s: &Q, t1: &Q, t2: &Q, ctx: &str) -> Oracle {
    let scene = Scene::two_palms(
        task,
        Angle::from_tan_half(s.clone()),
        Angle::from_tan_half(t1.clone()),
        Angle::from_tan_half(t2.clone()),
    )
    .unwrap();
    let lib = scene.static_outcome::<ExactKernel>();
    let want = oracle(
        task.part.vertices(),
        s,
        [t1, t2],
        [&task.friction[0], &task.friction[1]],
    );
    let ctx = format!("{ctx}: s = {s}, t1 = {t1}, t2 = {t2}");
    assert_eq!(lib.contacts, want.contacts, "contacts, {ctx}");
    assert_eq!(lib.equilibrium, want.equilibrium, "equilibrium, {ctx}");
    assert_eq!(lib.sliding, SlidingModes(want.sliding), "sliding, {ctx}");
    want
}
