//! The plan file's exact numbers read back: a tan-half `p/q`, `inf` for 180°, or an algebraic
//! cut written as `root k of P(t) (…°)`, the k-th real root (from 0, smallest first) of the
//! integer polynomial P. Only the text is read; the degrees beside it are ignored.

use num_bigint::BigInt;
use num_rational::BigRational as Q;

use crate::algebra::{Algebraic, Angle, ZPoly};
use crate::plan::{AngleJson, ConfigJson};

/// A configuration `(θ, φ₁, φ₂)` with rational tan-halves (or 180°).
pub(crate) type Pose = [Angle; 3];

/// The exact angle a plan file writes, or why it cannot be read.
pub(crate) fn angle(a: &AngleJson) -> Result<Angle, String> {
    let text = a.tan_half.trim();
    if text == "inf" {
        return Ok(Angle::HalfTurn);
    }
    if let Some(rest) = text.strip_prefix("root ") {
        return root(rest).ok_or_else(|| format!("{text:?} is not an algebraic angle"));
    }
    text.parse::<Q>()
        .map(Angle::from_tan_half)
        .map_err(|e| format!("{text:?} is not an exact tan-half ({e})"))
}

/// A configuration whose three angles are rational tan-halves, as every configuration a plan
/// rests at is.
pub(crate) fn pose(c: &ConfigJson) -> Result<Pose, String> {
    let p = [angle(&c.theta)?, angle(&c.phi1)?, angle(&c.phi2)?];
    if p.iter().any(|a| a.projective_rational_tan_half().is_none()) {
        return Err("a configuration has an irrational angle".into());
    }
    Ok(p)
}

/// `k of P (…°)`.
fn root(rest: &str) -> Option<Angle> {
    let (k, rest) = rest.split_once(" of ")?;
    let k: usize = k.trim().parse().ok()?;
    let poly = rest.rsplit_once(" (").map_or(rest, |(p, _)| p);
    let p = polynomial(poly.trim())?;
    let roots = Algebraic::real_roots(&p.square_free_part());
    roots.into_iter().nth(k).map(Angle::TanHalf)
}

/// An integer polynomial in `t` as `ZPoly`'s display writes it: `3t^2 + 8t - 3`.
fn polynomial(text: &str) -> Option<ZPoly> {
    let mut coeffs: Vec<BigInt> = Vec::new();
    let spaced = text.replace(" - ", " + -");
    for term in spaced.split(" + ") {
        let term = term.trim();
        let (negative, term) = match term.strip_prefix('-') {
            Some(t) => (true, t),
            None => (false, term),
        };
        let (c, power) = match term.split_once('t') {
            None => (term, 0),
            Some((c, p)) => {
                let power = match p.strip_prefix('^') {
                    Some(e) => e.parse().ok()?,
                    None if p.is_empty() => 1,
                    None => return None,
                };
                (c, power)
            }
        };
        let mut c: BigInt = if c.is_empty() {
            1.into()
        } else {
            c.parse().ok()?
        };
        if negative {
            c = -c;
        }
        if coeffs.len() <= power {
            coeffs.resize(power + 1, 0.into());
        }
        coeffs[power] += c;
    }
    Some(ZPoly::new(coeffs))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cut_is_read_back_as_the_root_its_text_names() {
        let a = AngleJson {
            tan_half: "root 1 of t^2 - 2 (109.47°)".into(),
            deg: 0.0,
        };
        let r = angle(&a).unwrap();
        let x = Q::new(141.into(), 100.into());
        assert!(Angle::from_tan_half(x) < r);
        assert!(r < Angle::from_tan_half(Q::new(142.into(), 100.into())));
        assert_eq!(
            polynomial("3t^2 + 8t - 3"),
            Some(ZPoly::from_i64s(&[-3, 8, 3]))
        );
    }
}
