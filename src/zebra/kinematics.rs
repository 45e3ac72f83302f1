//! Closed-form kinematics of one planar three-joint arm, in f64 (docs/MECHANICS.md §8; nalgebra-style
//! f64 geometry, never a predicate).
//!
//! Poses here are in the cell: `(x_mm, y_mm, φ)` with φ the palm's contact-normal angle in
//! radians, unwrapped (a plan's φ accumulates whole turns, and so does the wrist).

use std::f64::consts::{PI, TAU};

use super::model::Arm;

/// Which way the elbow bends: the sign of the elbow angle. The two branches of the closed-form
/// solution meet only where the arm is straight or folded, so a motion keeps its branch.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Elbow {
    /// Elbow angle ≥ 0.
    Positive,
    /// Elbow angle ≤ 0.
    Negative,
}

impl std::fmt::Display for Elbow {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Elbow::Positive => "elbow angle ≥ 0",
            Elbow::Negative => "elbow angle ≤ 0",
        })
    }
}

impl Elbow {
    fn sign(self) -> f64 {
        match self {
            Elbow::Positive => 1.0,
            Elbow::Negative => -1.0,
        }
    }
}

/// Why inverse kinematics has no solution: the wrist would have to be where the arm cannot
/// put it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OutOfReach {
    /// The wrist's distance from the shoulder it would need, mm.
    pub wrist_mm: f64,
    /// The nearest and farthest the wrist can be from the shoulder, mm.
    pub reach_mm: [f64; 2],
}

/// An angle in (−π, π].
fn principal(a: f64) -> f64 {
    let r = (a + PI).rem_euclid(TAU) - PI;
    if r <= -PI {
        r + TAU
    } else {
        r
    }
}

impl Arm {
    /// From the cell to the arm's frame: a point, and a normal angle.
    fn to_arm(&self, x: f64, y: f64, phi: f64) -> (f64, f64, f64) {
        let s = self.faces.sign();
        let local_phi = if s > 0.0 { phi } else { PI - phi };
        (s * (x - self.base_mm[0]), y - self.base_mm[1], local_phi)
    }

    /// From the arm's frame to the cell (its own inverse: the mirror is an involution).
    fn to_cell(&self, x: f64, y: f64, phi: f64) -> (f64, f64, f64) {
        let s = self.faces.sign();
        let cell_phi = if s > 0.0 { phi } else { PI - phi };
        (s * x + self.base_mm[0], y + self.base_mm[1], cell_phi)
    }

    /// The palm's pose in the cell for joint angles `q` (shoulder, elbow, wrist; rad).
    pub fn forward(&self, q: [f64; 3]) -> [f64; 3] {
        let (l1, l2) = (self.upper_arm_mm, self.forearm_mm);
        let (a1, a12, hand) = (q[0], q[0] + q[1], q[0] + q[1] + q[2]);
        let [ox, oy] = self.palm_offset_mm;
        let (s, c) = hand.sin_cos();
        let x = l1 * a1.cos() + l2 * a12.cos() + c * ox - s * oy;
        let y = l1 * a1.sin() + l2 * a12.sin() + s * ox + c * oy;
        let (x, y, phi) = self.to_cell(x, y, hand + self.palm_normal_deg.to_radians());
        [x, y, phi]
    }

    /// The joint angles that put the palm at `pose` (cell, φ unwrapped) on the given elbow
    /// branch. The shoulder and elbow angles are in (−π, π]; the wrist takes up the rest of φ,
    /// so it carries the palm's whole turns.
    pub fn inverse(&self, pose: [f64; 3], elbow: Elbow) -> Result<[f64; 3], OutOfReach> {
        let (l1, l2) = (self.upper_arm_mm, self.forearm_mm);
        let (x, y, phi) = self.to_arm(pose[0], pose[1], pose[2]);
        let hand = phi - self.palm_normal_deg.to_radians();
        let [ox, oy] = self.palm_offset_mm;
        let (s, c) = hand.sin_cos();
        let (wx, wy) = (x - (c * ox - s * oy), y - (s * ox + c * oy));
        let r2 = wx * wx + wy * wy;
        let cos_elbow = (r2 - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
        if !(-1.0..=1.0).contains(&cos_elbow) {
            return Err(OutOfReach {
                wrist_mm: r2.sqrt(),
                reach_mm: [(l1 - l2).abs(), l1 + l2],
            });
        }
        let q2 = elbow.sign() * cos_elbow.acos();
        let q1 = principal(wy.atan2(wx) - (l2 * q2.sin()).atan2(l1 + l2 * q2.cos()));
        Ok([q1, q2, hand - q1 - q2])
    }

    /// The shoulder-to-wrist distances the arm can reach within its elbow limits, mm: the
    /// nearest and the farthest.
    pub fn reach_mm(&self) -> [f64; 2] {
        let (l1, l2) = (self.upper_arm_mm, self.forearm_mm);
        let at = |q2: f64| (l1 * l1 + l2 * l2 + 2.0 * l1 * l2 * q2.cos()).sqrt();
        let (lo, hi) = (self.elbow.lower, self.elbow.upper);
        // The distance falls as |q2| grows; within [lo, hi] it peaks at 0 when 0 is inside.
        let far = if lo <= 0.0 && hi >= 0.0 {
            l1 + l2
        } else {
            at(lo).max(at(hi))
        };
        [at(lo).min(at(hi)), far]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::zebra::ZebraCell;

    #[test]
    fn inverse_then_forward_gives_the_pose_back_on_both_branches_and_both_arms() {
        let cell = ZebraCell::default_cell();
        for arm in &cell.arms {
            for q in [[0.9, -1.2, 0.3], [1.5, 0.2, -2.0], [0.1, -0.7, 2.9]] {
                let pose = arm.forward(q);
                let elbow = if q[1] >= 0.0 {
                    Elbow::Positive
                } else {
                    Elbow::Negative
                };
                let back = arm.inverse(pose, elbow).unwrap();
                for k in 0..3 {
                    assert!((back[k] - q[k]).abs() < 1e-9, "{q:?} -> {back:?}");
                }
                // The other branch reaches the same pose another way.
                let other = match elbow {
                    Elbow::Positive => Elbow::Negative,
                    Elbow::Negative => Elbow::Positive,
                };
                let alt = arm.forward(arm.inverse(pose, other).unwrap());
                for k in 0..3 {
                    assert!((alt[k] - pose[k]).abs() < 1e-9);
                }
            }
        }
    }

    #[test]
    fn the_mirrored_arm_faces_the_other_way() {
        let cell = ZebraCell::default_cell();
        let [left, right] = &cell.arms;
        // Shoulder up 90°, elbow straight: the wrist is straight above the shoulder, and a
        // straight wrist points the hand up too.
        let q = [PI / 2.0, 0.0, 0.0];
        let l = left.forward(q);
        let r = right.forward(q);
        assert!((l[0] - left.base_mm[0]).abs() < 1e-9);
        assert!((r[0] - right.base_mm[0]).abs() < 1e-9);
        // Turning the shoulder down leans each arm towards the other.
        let l = left.forward([1.0, 0.0, 0.0]);
        let r = right.forward([1.0, 0.0, 0.0]);
        assert!(l[0] > left.base_mm[0] && r[0] < right.base_mm[0]);
    }

    #[test]
    fn a_far_pose_is_out_of_reach_with_the_distances() {
        let arm = &ZebraCell::default_cell().arms[0];
        let e = arm
            .inverse([3000.0, 0.0, PI / 2.0], Elbow::Negative)
            .unwrap_err();
        assert!(e.wrist_mm > 3000.0 && e.reach_mm == [110.0, 490.0], "{e:?}");
    }
}
