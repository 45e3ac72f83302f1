//! Benchmarks of the exact algebra kernel: root isolation and algebraic comparison.
//!
//! Run with `cargo bench --bench algebra`. Targets (issue "Exact algebra kernel"): each below
//! 20 µs median.

mod common;

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use num_bigint::BigInt;
use twopalm::algebra::{isolate_real_roots, Algebraic, ZPoly};

/// A small deterministic generator (xorshift64*), so every run benches the same polynomials.
struct XorShift(u64);

impl XorShift {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
}

/// `count` random polynomials of degree `deg` with coefficients uniform in the signed 64-bit range.
fn random_polys(deg: usize, count: usize, seed: u64) -> Vec<ZPoly> {
    let mut rng = XorShift(seed);
    (0..count)
        .map(|_| ZPoly::new((0..=deg).map(|_| BigInt::from(rng.next() as i64)).collect()))
        .collect()
}

fn isolation(c: &mut Criterion) {
    for deg in [4usize, 8] {
        let polys = random_polys(deg, 64, 0x9E37_79B9_7F4A_7C15 ^ deg as u64);
        let mut i = 0;
        c.bench_function(
            &format!("isolate_real_roots/degree {deg}, 64-bit coefficients"),
            |b| {
                b.iter(|| {
                    i = (i + 1) % polys.len();
                    isolate_real_roots(&polys[i])
                })
            },
        );
    }
}

fn comparison(c: &mut Criterion) {
    // 2^(1/4) against the fourth root of 2 + 10⁻¹²: about 1.5·10⁻¹³ apart.
    let a = Algebraic::real_roots(&ZPoly::from_i64s(&[-2, 0, 0, 0, 1]))[1].clone();
    let b = Algebraic::real_roots(&ZPoly::from_i64s(&[
        -2_000_000_000_001,
        0,
        0,
        0,
        1_000_000_000_000,
    ]))[1]
        .clone();
    assert!(a < b);
    c.bench_function(
        "compare/two degree-4 algebraic numbers 1.5e-13 apart",
        |bench| {
            bench.iter_batched(
                || (a.clone(), b.clone()),
                |(a, b)| a.cmp(&b),
                BatchSize::SmallInput,
            )
        },
    );
    // Closer than f64 can tell (about 1.5·10⁻²¹ apart): the comparison must refine exactly.
    let ten20 = num_bigint::BigInt::from(10).pow(20);
    let close = ZPoly::new(vec![
        -(num_bigint::BigInt::from(2) * &ten20 + num_bigint::BigInt::from(1)),
        0.into(),
        0.into(),
        0.into(),
        ten20,
    ]);
    let d = Algebraic::real_roots(&close)[1].clone();
    assert!(a < d);
    c.bench_function(
        "compare/two degree-4 algebraic numbers 1.5e-21 apart",
        |bench| {
            bench.iter_batched(
                || (a.clone(), d.clone()),
                |(a, d)| a.cmp(&d),
                BatchSize::SmallInput,
            )
        },
    );
    // With isolation included: make both 1.5e-13-apart numbers, then compare.
    let (pa, pb) = (
        ZPoly::from_i64s(&[-2, 0, 0, 0, 1]),
        ZPoly::from_i64s(&[-2_000_000_000_001, 0, 0, 0, 1_000_000_000_000]),
    );
    c.bench_function(
        "compare/isolate two degree-4 numbers 1.5e-13 apart, then compare",
        |bench| bench.iter(|| Algebraic::real_roots(&pa)[1].cmp(&Algebraic::real_roots(&pb)[1])),
    );
}

criterion_group!(benches, isolation, comparison);
criterion_main!(benches);
