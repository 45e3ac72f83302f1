//! Polynomial arithmetic modulo a 61-bit prime: a certified shortcut for "these polynomials are
//! coprime", which is the common case and costs big-integer gcds otherwise.

use num_bigint::BigInt;

/// The exponents k of the Mersenne primes 2ᵏ − 1 used: a second one is tried if the first
/// divides a leading coefficient. Mersenne moduli reduce with shifts instead of division.
const EXPONENTS: [u32; 2] = [61, 31];

/// Arithmetic modulo the Mersenne prime `2^k − 1`.
#[derive(Clone, Copy)]
struct Field {
    k: u32,
    p: u64,
}

impl Field {
    fn new(k: u32) -> Self {
        Field { k, p: (1 << k) - 1 }
    }

    /// Reduces a value below 2^(2k) (or any u128 below p²).
    fn fold(&self, z: u128) -> u64 {
        let p = self.p as u128;
        let r = (z & p) + (z >> self.k);
        let r = (r & p) + (r >> self.k);
        (if r >= p { r - p } else { r }) as u64
    }

    fn mul(&self, a: u64, b: u64) -> u64 {
        self.fold(a as u128 * b as u128)
    }

    fn sub(&self, a: u64, b: u64) -> u64 {
        if a >= b {
            a - b
        } else {
            a + self.p - b
        }
    }

    fn inv(&self, a: u64) -> u64 {
        let (mut r, mut base, mut e) = (1, a, self.p - 2);
        while e > 0 {
            if e & 1 == 1 {
                r = self.mul(r, base);
            }
            base = self.mul(base, base);
            e >>= 1;
        }
        r
    }

    /// `c mod p`, read from the 64-bit digits, most significant first.
    fn reduce(&self, c: &BigInt) -> u64 {
        let two64 = self.fold(1u128 << 64);
        // The digits are read in place, without copying them out.
        let m = c.magnitude().iter_u64_digits().rev().fold(0u64, |acc, d| {
            self.fold(self.mul(acc, two64) as u128 + self.fold(d as u128) as u128)
        });
        if c.sign() == num_bigint::Sign::Minus {
            self.sub(0, m)
        } else {
            m
        }
    }
}

fn trim(v: &mut Vec<u64>) {
    while v.last() == Some(&0) {
        v.pop();
    }
}

/// `a mod b` over 𝔽ₚ, `b` nonzero with no trailing zeros.
fn rem(f: Field, mut a: Vec<u64>, b: &[u64]) -> Vec<u64> {
    let db = b.len() - 1;
    let lead_inv = f.inv(b[db]);
    while a.len() > db {
        let top = a.len() - 1;
        let q = f.mul(a[top], lead_inv);
        let shift = top - db;
        for (j, &bj) in b.iter().enumerate() {
            a[shift + j] = f.sub(a[shift + j], f.mul(q, bj));
        }
        trim(&mut a);
    }
    a
}

/// True only if the polynomials with coefficients `a` and `b` (low degree first, no trailing
/// zeros, as [`ZPoly::coeffs`](super::ZPoly::coeffs) gives them) are certainly coprime over ℚ
/// (see [`ZPoly::coprime_modular`](super::ZPoly::coprime_modular)).
pub(super) fn coprime(a: &[BigInt], b: &[BigInt]) -> bool {
    let (Some(lead), false) = (a.last(), b.is_empty()) else {
        return false;
    };
    for f in EXPONENTS.map(Field::new) {
        if f.reduce(lead) == 0 {
            continue;
        }
        let mut x: Vec<u64> = a.iter().map(|c| f.reduce(c)).collect();
        let mut y: Vec<u64> = b.iter().map(|c| f.reduce(c)).collect();
        trim(&mut x);
        trim(&mut y);
        while !y.is_empty() {
            let r = rem(f, x, &y);
            x = y;
            y = r;
        }
        return x.len() == 1;
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_integer::Integer;
    use num_traits::ToPrimitive;

    #[test]
    fn reduction_matches_big_integers() {
        let f = Field::new(61);
        for c in [
            "-1",
            "0",
            "123456789012345678901234567890",
            "-98765432109876543210987654321",
        ] {
            let c: BigInt = c.parse().unwrap();
            let expect = c.mod_floor(&BigInt::from(f.p)).to_u64().unwrap();
            assert_eq!(f.reduce(&c), expect, "{c}");
        }
        assert_eq!(f.mul(f.inv(12345), 12345), 1);
    }
}
