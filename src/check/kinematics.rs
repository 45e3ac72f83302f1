//! The trajectory checked from the plan file's numbers alone, in f64: the file's poses are a
//! drawing-level trajectory rounded to 0.001 mm and 0.0001°, so these checks decide with a
//! stated tolerance ([`TOLERANCE_MM`]) rather than exactly.
//!
//! At every sample, every palm that is present must not cut into the part (no vertex within
//! the palm's length behind its surface, no point of its surface inside the part), and the two
//! palms' surfaces keep the plan's clearance apart. While a palm holds the part (both palms
//! through REGRIP, ROTATE, TURN and SLIDE, and at the end of the TILT; palm 1 through the TILT
//! BACK), it touches the part, and every vertex it touches lies on its length.

use crate::plan::{PlanFile, PoseJson, SampleJson, CLEARANCE_MM};
use crate::task::Task;

/// How far the file's rounded poses may put a contact off the palm's surface, mm.
pub(crate) const TOLERANCE_MM: f64 = 0.01;

/// How deep behind its surface a palm's body reaches, mm (the engines' palms are 4 mm thick).
const PALM_DEPTH_MM: f64 = 4.0;

pub(super) type P2 = [f64; 2];

pub(super) fn dot(a: P2, b: P2) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

pub(super) fn sub(a: P2, b: P2) -> P2 {
    [a[0] - b[0], a[1] - b[1]]
}

/// The part's vertices in the world at a sample.
pub(super) fn part_at(part: &[P2], s: &SampleJson) -> Vec<P2> {
    let (c, sn) = {
        let r = s.part.theta_deg.to_radians();
        (r.cos(), r.sin())
    };
    part.iter()
        .map(|v| {
            [
                c * v[0] - sn * v[1] + s.part.x_mm,
                sn * v[0] + c * v[1] + s.part.y_mm,
            ]
        })
        .collect()
}

/// A palm's surface: its centre, normal and tangent.
pub(super) struct Surface {
    pub(super) centre: P2,
    pub(super) normal: P2,
    pub(super) tangent: P2,
    pub(super) half: f64,
}

impl Surface {
    pub(super) fn of(p: &PoseJson, length: f64) -> Surface {
        let r = p.phi_deg.to_radians();
        Surface {
            centre: [p.x_mm, p.y_mm],
            normal: [r.cos(), r.sin()],
            tangent: [-r.sin(), r.cos()],
            half: length / 2.0,
        }
    }

    pub(super) fn end(&self, s: f64) -> P2 {
        [
            self.centre[0] + s * self.tangent[0],
            self.centre[1] + s * self.tangent[1],
        ]
    }
}

/// The part's vertices about its centre of mass and the palms' lengths, in f64.
pub(super) fn outline(task: &Task) -> (Vec<P2>, [f64; 2]) {
    let f = crate::algebra::to_f64;
    let part = task
        .part
        .vertices()
        .iter()
        .map(|v| [f(&v[0]), f(&v[1])])
        .collect();
    (part, task.palm_length_mm.each_ref().map(f))
}

/// Each palm's surface at a sample, `None` while it is away.
pub(super) fn surfaces(s: &SampleJson, lengths: [f64; 2]) -> Vec<Option<Surface>> {
    [&s.palm1, &s.palm2]
        .iter()
        .zip(lengths)
        .map(|(p, l)| p.as_ref().map(|p| Surface::of(p, l)))
        .collect()
}

/// How deep `p` lies inside the convex counter-clockwise polygon `poly` (negative outside).
pub(super) fn depth(poly: &[P2], p: P2) -> f64 {
    (0..poly.len())
        .map(|k| {
            let (a, b) = (poly[k], poly[(k + 1) % poly.len()]);
            let e = sub(b, a);
            let len = dot(e, e).sqrt();
            (e[0] * (p[1] - a[1]) - e[1] * (p[0] - a[0])) / len
        })
        .fold(f64::INFINITY, f64::min)
}

pub(super) fn point_segment(p: P2, a: P2, b: P2) -> f64 {
    let e = sub(b, a);
    let t = (dot(sub(p, a), e) / dot(e, e)).clamp(0.0, 1.0);
    let q = [a[0] + t * e[0], a[1] + t * e[1]];
    dot(sub(p, q), sub(p, q)).sqrt()
}

/// The distance between two palm surfaces (segments that do not cross: crossing palms cut
/// into one another, and the distance is then 0).
pub(super) fn apart(a: &Surface, b: &Surface) -> f64 {
    let (a0, a1, b0, b1) = (a.end(-a.half), a.end(a.half), b.end(-b.half), b.end(b.half));
    let cross = |o: P2, p: P2, q: P2| (p[0] - o[0]) * (q[1] - o[1]) - (p[1] - o[1]) * (q[0] - o[0]);
    let crossing =
        cross(a0, a1, b0) * cross(a0, a1, b1) < 0.0 && cross(b0, b1, a0) * cross(b0, b1, a1) < 0.0;
    if crossing {
        return 0.0;
    }
    [
        point_segment(a0, b0, b1),
        point_segment(a1, b0, b1),
        point_segment(b0, a0, a1),
        point_segment(b1, a0, a1),
    ]
    .into_iter()
    .fold(f64::INFINITY, f64::min)
}

/// One sample's check: which palms must hold the part there.
fn sample(
    part: &[P2],
    lengths: [f64; 2],
    s: &SampleJson,
    holding: [bool; 2],
) -> Result<(), String> {
    let world = part_at(part, s);
    let surfaces = surfaces(s, lengths);
    for (i, surface) in surfaces.iter().enumerate() {
        let Some(surface) = surface else {
            if holding[i] {
                return Err(format!("palm {} is away while it holds the part", i + 1));
            }
            continue;
        };
        let heights: Vec<f64> = world
            .iter()
            .map(|v| dot(surface.normal, sub(*v, surface.centre)))
            .collect();
        let along = |v: &P2| dot(surface.tangent, sub(*v, surface.centre));
        for (v, h) in world.iter().zip(&heights) {
            let on = along(v).abs() <= surface.half;
            if on && *h < -TOLERANCE_MM && *h > -PALM_DEPTH_MM {
                return Err(format!("palm {} cuts {:.3} mm into the part", i + 1, -h));
            }
        }
        let steps = (2.0 * surface.half / 0.25).ceil().max(1.0);
        for k in 0..=steps as usize {
            let p = surface.end(-surface.half + 2.0 * surface.half * k as f64 / steps);
            let d = depth(&world, p);
            if d > TOLERANCE_MM {
                return Err(format!(
                    "palm {}'s surface lies {d:.3} mm inside the part",
                    i + 1
                ));
            }
        }
        if holding[i] {
            let low = heights.iter().copied().fold(f64::INFINITY, f64::min);
            if low.abs() > TOLERANCE_MM {
                return Err(format!(
                    "palm {}'s surface is {low:.3} mm from the part it holds",
                    i + 1
                ));
            }
            for (v, h) in world.iter().zip(&heights) {
                let off = along(v);
                if *h <= low + TOLERANCE_MM && off.abs() > surface.half + TOLERANCE_MM {
                    return Err(format!(
                        "palm {}'s contact is {off:.3} mm from its centre, beyond its \
                         half-length {:.3} mm",
                        i + 1,
                        surface.half
                    ));
                }
            }
        }
    }
    if let [Some(a), Some(b)] = &surfaces[..] {
        let d = apart(a, b);
        if d < CLEARANCE_MM - TOLERANCE_MM {
            return Err(format!(
                "the palms come {d:.3} mm apart (clearance {CLEARANCE_MM} mm)"
            ));
        }
    }
    Ok(())
}

/// Which palms hold the part through a step of kind `kind`, and at its last sample.
fn holding(kind: &str) -> ([bool; 2], [bool; 2]) {
    match kind {
        "REGRIP" | "ROTATE" | "TURN" | "SLIDE" => ([true, true], [true, true]),
        "TILT" => ([false, false], [true, true]),
        "TILT BACK" => ([true, false], [true, false]),
        _ => ([false, false], [false, false]),
    }
}

/// Checks every sample of the trajectory; on a failure, the step it belongs to (0-based) and
/// why. Returns the number of samples checked.
pub(crate) fn check_trajectory(file: &PlanFile, task: &Task) -> Result<usize, (usize, String)> {
    let (part, lengths) = outline(task);
    let mut first = 0;
    for (k, step) in file.steps.iter().enumerate() {
        let (during, last) = holding(&step.kind);
        for i in first..=step.trajectory_end {
            let hold = if i == step.trajectory_end {
                last
            } else {
                during
            };
            sample(&part, lengths, &file.trajectory[i], hold)
                .map_err(|e| (k, format!("trajectory[{i}]: {e}")))?;
        }
        first = step.trajectory_end + 1;
    }
    Ok(file.trajectory.len())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn palm(x: f64, y: f64, phi_deg: f64) -> PoseJson {
        PoseJson {
            x_mm: x,
            y_mm: y,
            phi_deg,
        }
    }

    #[test]
    fn depth_and_palm_distance_are_measured_as_drawn() {
        let square = [[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]];
        assert!((depth(&square, [5.0, 2.0]) - 2.0).abs() < 1e-12);
        assert!(depth(&square, [5.0, -1.0]) < 0.0);
        // Two horizontal palms 100 mm long, 3 mm apart, and a crossing pair.
        let (a, b) = (palm(0.0, 0.0, 90.0), palm(0.0, 3.0, -90.0));
        let d = apart(&Surface::of(&a, 100.0), &Surface::of(&b, 100.0));
        assert!((d - 3.0).abs() < 1e-9);
        let c = palm(0.0, 0.0, 0.0);
        assert_eq!(apart(&Surface::of(&a, 100.0), &Surface::of(&c, 100.0)), 0.0);
    }
}
