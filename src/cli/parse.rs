//! The value parsers of the command line's flags: each flag's validation, written once. A
//! parser's error becomes clap's usage error (exit 2), which names the flag and the value.

use clap::builder::RangedU64ValueParser;
use twopalm::task::MAX_ANGLE_DEG;

/// Parses a finite number (`nan` and `inf` parse as f64 but name no number).
pub(crate) fn finite(s: &str) -> Result<f64, String> {
    let x: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("`{s}` is not a number"))?;
    if x.is_finite() {
        Ok(x)
    } else {
        Err(format!("`{s}` is not a finite number"))
    }
}

/// Parses an angle in degrees: a finite number within ±[`MAX_ANGLE_DEG`].
pub(crate) fn degrees(s: &str) -> Result<f64, String> {
    let deg = finite(s).map_err(|_| format!("`{s}` is not a finite number of degrees"))?;
    if deg.abs() <= MAX_ANGLE_DEG as f64 {
        Ok(deg)
    } else {
        Err(format!("`{s}` is beyond ±{MAX_ANGLE_DEG}°"))
    }
}

/// Parses a near-boundary offset: radians above 0 and below 0.01.
pub(crate) fn offset(s: &str) -> Result<f64, String> {
    let x = positive(s)?;
    if x < 0.01 {
        Ok(x)
    } else {
        Err(format!("`{s}` is not below 0.01 rad: not near a boundary"))
    }
}

/// Parses a finite number that is not negative.
pub(crate) fn non_negative(s: &str) -> Result<f64, String> {
    let x = finite(s)?;
    if x >= 0.0 {
        Ok(x)
    } else {
        Err(format!("`{s}` is negative"))
    }
}

/// Parses a TURN's margin: degrees, at least 0 and below 45.
pub(crate) fn turn_margin_deg(s: &str) -> Result<f64, String> {
    let x = non_negative(s)?;
    if x < 45.0 {
        Ok(x)
    } else {
        Err(format!("`{s}` is not below 45°"))
    }
}

/// Parses a friction margin's factor: from 1 to 2.
pub(crate) fn friction_margin(s: &str) -> Result<f64, String> {
    let x = finite(s)?;
    if (1.0..=2.0).contains(&x) {
        Ok(x)
    } else {
        Err(format!("`{s}` is not between 1 and 2"))
    }
}

/// Parses both palms' angle windows, `LO1,HI1,LO2,HI2` in degrees.
pub(crate) fn phi_ranges(s: &str) -> Result<[(f64, f64); 2], String> {
    let v = s
        .split(',')
        .map(finite)
        .collect::<Result<Vec<f64>, String>>()?;
    match v.as_slice() {
        &[a, b, c, d] => Ok([(a, b), (c, d)]),
        _ => Err(format!("`{s}` is not four angles LO1,HI1,LO2,HI2")),
    }
}

/// Parses a finite number above zero.
pub(crate) fn positive(s: &str) -> Result<f64, String> {
    let x = non_negative(s)?;
    if x > 0.0 {
        Ok(x)
    } else {
        Err(format!("`{s}` is not above zero"))
    }
}

/// Parses a number of worker threads, from 1 to 1024.
pub(crate) fn threads() -> RangedU64ValueParser<usize> {
    RangedU64ValueParser::new().range(1..=1024)
}
