//! Time scaling: when each joint-space sample is reached, so that no joint exceeds its velocity
//! or acceleration limit.
//!
//! The exported trajectory means what a ROS `joint_trajectory_controller` makes of positions
//! and velocities: a cubic Hermite spline per joint between consecutive points. Its
//! acceleration is linear on each segment, so its extremes are at the segment ends, and its
//! velocity is quadratic, so its extreme is at an end or at the one vertex. Both are checked
//! exactly here ([`check_limits`]).
//!
//! Point velocities are the Fritsch–Butland harmonic mean of the neighbouring slopes, and 0
//! where the slopes change sign or a step starts or ends. That keeps each segment monotone, so
//! between samples a joint never leaves the range of its two end samples, and so never its
//! limits. Every step starts and ends at rest, as the plan's quasi-static steps do.

use super::model::Joint;

/// Limits are met with this factor to spare, so that rounding the times to nanoseconds in
/// the export cannot break them.
const SPARE: f64 = 0.999;

/// No segment is shorter than this, s: the exported times strictly increase.
const MIN_SEGMENT_S: f64 = 1e-3;

/// The peak of each quantity over a trajectory, as a fraction of its limit (1 is on it).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Peaks {
    /// The largest |velocity| / limit over every joint and segment.
    pub velocity: f64,
    /// The largest |acceleration| / limit.
    pub acceleration: f64,
}

/// A limit the spline breaks.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error(
    "joint {joint} reaches {what} {value:.4} on segment {segment}, beyond its limit {limit:.4}"
)]
pub struct LimitBreak {
    /// The joint's name.
    pub joint: String,
    /// The segment (from point `segment` to `segment + 1`).
    pub segment: usize,
    /// `position`, `velocity` or `acceleration`.
    pub what: &'static str,
    /// The value.
    pub value: f64,
    /// The limit it breaks.
    pub limit: f64,
}

/// One joint on one segment of length `h` from `p0` to `p1` with end velocities `v0`, `v1`: the
/// largest |velocity| and |acceleration| of the cubic Hermite piece.
fn segment_peaks(h: f64, p0: f64, p1: f64, v0: f64, v1: f64) -> (f64, f64) {
    let m = (p1 - p0) / h;
    let a0 = (6.0 * m - 4.0 * v0 - 2.0 * v1) / h;
    let a1 = (-6.0 * m + 2.0 * v0 + 4.0 * v1) / h;
    let mut v = v0.abs().max(v1.abs());
    // v(τ) = v0 + a0 τ + (a1 − a0) τ² / 2h has its vertex where the acceleration is 0.
    if (a0 > 0.0) != (a1 > 0.0) && a0 != a1 {
        let tau = a0 * h / (a0 - a1);
        v = v.max((v0 + a0 * tau / 2.0).abs());
    }
    (v, a0.abs().max(a1.abs()))
}

/// The velocities at every point for segment durations `h`: 0 at rest points.
fn velocities(positions: &[Vec<f64>], h: &[f64], rest: &[bool]) -> Vec<Vec<f64>> {
    let n = positions.len();
    let joints = positions.first().map_or(0, Vec::len);
    (0..n)
        .map(|k| {
            (0..joints)
                .map(|j| {
                    if rest[k] || k == 0 || k + 1 == n {
                        return 0.0;
                    }
                    let a = (positions[k][j] - positions[k - 1][j]) / h[k - 1];
                    let b = (positions[k + 1][j] - positions[k][j]) / h[k];
                    if a * b <= 0.0 {
                        0.0
                    } else {
                        2.0 * a * b / (a + b)
                    }
                })
                .collect()
        })
        .collect()
}

/// How far over its limits segment `k` is: the largest of |v|/v_max and √(|a|/a_max) over the
/// joints. Scaling the segment's time (and its neighbours') by this brings it within.
fn over(positions: &[Vec<f64>], v: &[Vec<f64>], h: &[f64], k: usize, limits: &[&Joint]) -> f64 {
    limits
        .iter()
        .enumerate()
        .map(|(j, l)| {
            let (pv, pa) = segment_peaks(
                h[k],
                positions[k][j],
                positions[k + 1][j],
                v[k][j],
                v[k + 1][j],
            );
            (pv / (SPARE * l.velocity)).max((pa / (SPARE * l.acceleration)).sqrt())
        })
        .fold(0.0, f64::max)
}

/// Times `positions` (one joint vector per sample): returns each segment's duration and each
/// point's velocities. No segment is faster than `min_dt` (the plan's own timing, at its
/// quasi-static palm speeds); `rest[k]` makes point `k` a stop.
pub fn time_scale(
    positions: &[Vec<f64>],
    min_dt: &[f64],
    rest: &[bool],
    limits: &[&Joint],
) -> (Vec<f64>, Vec<Vec<f64>>) {
    let n = positions.len();
    let mut h: Vec<f64> = (0..n.saturating_sub(1))
        .map(|k| min_dt[k].max(MIN_SEGMENT_S))
        .collect();
    // Local passes: stretch each segment over its limits, and its neighbours (whose slopes
    // set its end velocities) by less.
    for _ in 0..200 {
        let v = velocities(positions, &h, rest);
        let ratios: Vec<f64> = (0..h.len())
            .map(|k| over(positions, &v, &h, k, limits))
            .collect();
        if ratios.iter().all(|&r| r <= 1.0) {
            return (h, v);
        }
        for (k, &r) in ratios.iter().enumerate() {
            if r > 1.0 {
                let r = r.min(4.0) * 1.01;
                h[k] *= r;
                for neighbour in [k.wrapping_sub(1), k + 1] {
                    if let Some(x) = h.get_mut(neighbour) {
                        *x *= r.sqrt();
                    }
                }
            }
        }
    }
    // Scaling every duration by c scales every velocity by 1/c and every acceleration by
    // 1/c², so one uniform stretch by the worst ratio always ends it.
    let v = velocities(positions, &h, rest);
    let worst = (0..h.len())
        .map(|k| over(positions, &v, &h, k, limits))
        .fold(1.0, f64::max);
    for x in &mut h {
        *x *= worst * 1.001;
    }
    let v = velocities(positions, &h, rest);
    (h, v)
}

/// Checks a timed trajectory against the limits, on the whole cubic Hermite spline, and
/// returns the peaks as fractions of the limits.
pub fn check_limits(
    times: &[f64],
    positions: &[Vec<f64>],
    velocities: &[Vec<f64>],
    limits: &[&Joint],
) -> Result<Peaks, LimitBreak> {
    let mut peaks = Peaks {
        velocity: 0.0,
        acceleration: 0.0,
    };
    for (k, p) in positions.iter().enumerate() {
        for (j, l) in limits.iter().enumerate() {
            if p[j] < l.lower || p[j] > l.upper {
                return Err(LimitBreak {
                    joint: l.name.clone(),
                    segment: k,
                    what: "position",
                    value: p[j],
                    limit: if p[j] < l.lower { l.lower } else { l.upper },
                });
            }
        }
    }
    for k in 0..positions.len().saturating_sub(1) {
        let h = times[k + 1] - times[k];
        for (j, l) in limits.iter().enumerate() {
            let (pv, pa) = segment_peaks(
                h,
                positions[k][j],
                positions[k + 1][j],
                velocities[k][j],
                velocities[k + 1][j],
            );
            for (what, value, limit) in [
                ("velocity", pv, l.velocity),
                ("acceleration", pa, l.acceleration),
            ] {
                if value > limit || value.is_nan() {
                    return Err(LimitBreak {
                        joint: l.name.clone(),
                        segment: k,
                        what,
                        value,
                        limit,
                    });
                }
            }
            peaks.velocity = peaks.velocity.max(pv / l.velocity);
            peaks.acceleration = peaks.acceleration.max(pa / l.acceleration);
        }
    }
    Ok(peaks)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn joint(velocity: f64, acceleration: f64) -> Joint {
        Joint {
            name: "j".into(),
            lower: -10.0,
            upper: 10.0,
            velocity,
            acceleration,
        }
    }

    #[test]
    fn a_fast_ramp_is_slowed_to_its_limits_and_stops_at_rest_points() {
        // One joint sweeping 2 rad in 40 samples that the plan would do in 0.4 s.
        let positions: Vec<Vec<f64>> = (0..=40).map(|k| vec![k as f64 * 0.05]).collect();
        let min_dt = vec![0.01; 40];
        let mut rest = vec![false; 41];
        rest[20] = true;
        let l = joint(1.0, 2.0);
        let (h, v) = time_scale(&positions, &min_dt, &rest, &[&l]);
        let mut times = vec![0.0];
        for d in &h {
            times.push(times.last().unwrap() + d);
        }
        let peaks = check_limits(&times, &positions, &v, &[&l]).unwrap();
        assert!(
            peaks.velocity <= 1.0 && peaks.acceleration <= 1.0,
            "{peaks:?}"
        );
        // At 1 rad/s it could not take less than 2 s.
        assert!(times[40] >= 2.0, "{}", times[40]);
        assert_eq!(v[20], vec![0.0]);
        assert_eq!(v[0], vec![0.0]);
        // Between rest points it does move: a stop at every sample would be far slower.
        assert!(v[10][0] > 0.1, "{:?}", v[10]);
    }

    #[test]
    fn a_break_is_named() {
        let l = joint(1.0, 2.0);
        let e = check_limits(
            &[0.0, 0.1],
            &[vec![0.0], vec![1.0]],
            &[vec![0.0], vec![0.0]],
            &[&l],
        )
        .unwrap_err();
        assert_eq!(e.joint, "j");
        assert_eq!(e.what, "velocity");
    }
}
