//! Helpers shared by the fuzz targets: a reader that turns the fuzzer's bytes into small exact
//! numbers, and a Sturm-sequence root count that shares no code with the library's root
//! isolation.

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{Signed, Zero};

/// Reads the fuzzer's bytes front to back; past the end every read is 0, so every input is
/// usable.
pub struct Bytes<'a>(pub &'a [u8]);

impl Bytes<'_> {
    /// The next byte.
    pub fn u8(&mut self) -> u8 {
        match self.0.split_first() {
            Some((&b, rest)) => {
                self.0 = rest;
                b
            }
            None => 0,
        }
    }

    /// The next two bytes, little-endian.
    pub fn u16(&mut self) -> u16 {
        u16::from(self.u8()) | u16::from(self.u8()) << 8
    }

    /// The next eight bytes, little-endian.
    pub fn u64(&mut self) -> u64 {
        (0..8).fold(0, |acc, k| acc | u64::from(self.u8()) << (8 * k))
    }

    /// Whether bytes remain.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// A small integer in `[-range, range]`.
    pub fn small(&mut self, range: i64) -> i64 {
        (self.u16() as i64) % (2 * range + 1) - range
    }

    /// A rational `p/q` with `|p| ≤ range·q` and `1 ≤ q ≤ max_den`.
    pub fn rational(&mut self, range: i64, max_den: u16) -> BigRational {
        let q = i64::from(self.u16() % max_den) + 1;
        let p = (self.u64() % (2 * range as u64 * q as u64 + 1)) as i64 - range * q;
        BigRational::new(p.into(), q.into())
    }

    /// A rational chosen to stress an f64 filter: small fractions, integers near 2⁵³ and 2⁶³
    /// (not exact in f64), tiny and huge powers of two, and their negatives.
    pub fn hostile_rational(&mut self) -> BigRational {
        let sign = if self.u8() & 1 == 1 { -1 } else { 1 };
        let r = match self.u8() % 6 {
            0 => self.rational(1000, 1000),
            1 => BigRational::from_integer(BigInt::from((1u64 << 53) + self.u16() as u64)),
            2 => BigRational::from_integer(BigInt::from(u64::MAX - self.u16() as u64)),
            3 => BigRational::new(
                BigInt::from(1),
                BigInt::from(1) << (self.u8() % 200) as usize,
            ),
            4 => BigRational::from_integer(BigInt::from(1) << (self.u8() % 200) as usize),
            _ => BigRational::new(BigInt::from(self.u64() | 1), BigInt::from(self.u64() | 1)),
        };
        r * BigInt::from(sign)
    }
}

/// A polynomial with rational coefficients, lowest degree first, without trailing zeros.
type QPoly = Vec<BigRational>;

fn trim(mut p: QPoly) -> QPoly {
    while p.last().is_some_and(Zero::is_zero) {
        p.pop();
    }
    p
}

fn derivative(p: &[BigRational]) -> QPoly {
    trim(
        p.iter()
            .enumerate()
            .skip(1)
            .map(|(i, c)| c * BigInt::from(i))
            .collect(),
    )
}

/// The quotient and remainder of `a` divided by `b` (nonzero).
fn divide(a: &[BigRational], b: &[BigRational]) -> (QPoly, QPoly) {
    let mut r = trim(a.to_vec());
    let lead = b.last().expect("nonzero divisor");
    let mut q = vec![BigRational::zero(); a.len().saturating_sub(b.len()) + 1];
    while r.len() >= b.len() {
        let k = r.len() - b.len();
        let f = r.last().unwrap() / lead;
        for (i, c) in b.iter().enumerate() {
            r[k + i] -= &f * c;
        }
        q[k] = f;
        r = trim(r);
    }
    (trim(q), r)
}

/// The Sturm sequence of `p` (not constant).
fn sturm_sequence(p: QPoly) -> Vec<QPoly> {
    let mut seq = vec![p.clone(), derivative(&p)];
    loop {
        let n = seq.len();
        let (_, r) = divide(&seq[n - 2], &seq[n - 1]);
        if r.is_empty() {
            return seq;
        }
        seq.push(r.into_iter().map(|c| -c).collect());
    }
}

fn eval(p: &[BigRational], x: &BigRational) -> BigRational {
    p.iter()
        .rev()
        .fold(BigRational::zero(), |acc, c| acc * x + c)
}

/// The signs of a Sturm sequence at `x`, or at +∞ / −∞ when `x` is `None` with `plus`.
fn variations(seq: &[QPoly], x: Option<&BigRational>, plus: bool) -> usize {
    let signs: Vec<i8> = seq
        .iter()
        .map(|p| {
            let v = match x {
                Some(x) => eval(p, x),
                None => {
                    let lead = p.last().unwrap().clone();
                    if !plus && (p.len() - 1) % 2 == 1 {
                        -lead
                    } else {
                        lead
                    }
                }
            };
            if v.is_positive() {
                1
            } else if v.is_negative() {
                -1
            } else {
                0
            }
        })
        .filter(|&s| s != 0)
        .collect();
    signs.windows(2).filter(|w| w[0] != w[1]).count()
}

/// The number of distinct real roots of `p` (integer coefficients, lowest degree first, not
/// zero) in `(lo, hi]`, or on the whole line when the ends are `None`, by Sturm's theorem.
///
/// The sequence is that of the square-free part `p / gcd(p, p')`, so that an end at a root
/// (even a multiple one) counts as just right of it: without that, every term vanishes at a
/// multiple root.
pub fn sturm_count(p: &[BigInt], lo: Option<&BigRational>, hi: Option<&BigRational>) -> usize {
    let p = trim(p.iter().cloned().map(BigRational::from_integer).collect());
    if p.len() <= 1 {
        return 0;
    }
    let gcd = sturm_sequence(p.clone()).pop().expect("a sequence");
    let (square_free, rest) = divide(&p, &gcd);
    debug_assert!(rest.is_empty());
    if square_free.len() <= 1 {
        return 0;
    }
    let seq = sturm_sequence(square_free);
    variations(&seq, lo, false) - variations(&seq, hi, true)
}
