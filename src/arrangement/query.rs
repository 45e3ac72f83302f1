//! Queries on a decomposed slice: point location, and how far a palm can rotate before the
//! label changes (what the planner's REGRIP needs).

use std::cmp::Ordering;

use crate::algebra::Angle;
use crate::mechanics::StaticLabel;

use super::curves::{cmp_along, cross, pair_direction, pair_of};
use super::{Bound, DecompositionError, Slice};

/// Where a point of the torus lies in a slice.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Location {
    /// Inside this 2-D cell.
    Cell(usize),
    /// Both palms on the same vertex: the paper's white squares.
    Invalid {
        /// The vertex.
        vertex: usize,
    },
    /// Exactly on a side of a vertex-pair rectangle (a palm flush with an edge).
    RectangleSide,
    /// Exactly on the fibre over an event of rectangle `rect`.
    Event {
        /// The rectangle.
        rect: usize,
    },
    /// Exactly on a curve of a strip.
    Curve {
        /// The rectangle.
        rect: usize,
        /// The curve.
        curve: usize,
    },
}

/// Which palm rotates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Axis {
    /// Palm 1: φ₁ varies, φ₂ stays.
    Phi1,
    /// Palm 2: φ₂ varies, φ₁ stays.
    Phi2,
}

fn arc_of(arcs: &[(Angle, Angle)], phi: &Angle) -> Option<usize> {
    arcs.iter()
        .position(|(lo, hi)| phi.is_strictly_between_ccw(lo, hi))
}

impl Slice {
    /// Which cell holds `(φ₁, φ₂)`, or which boundary it lies on.
    pub fn locate(&self, phi1: &Angle, phi2: &Angle) -> Result<Location, DecompositionError> {
        let (Some(a), Some(b)) = (arc_of(&self.arcs, phi1), arc_of(&self.arcs, phi2)) else {
            return Ok(Location::RectangleSide);
        };
        if a == b {
            return Ok(Location::Invalid { vertex: a });
        }
        let ri = self
            .rectangles
            .iter()
            .position(|r| r.pair == (a, b))
            .ok_or(DecompositionError::Inconsistent { a, b })?;
        let r = &self.rectangles[ri];
        if r.events.contains(phi1) {
            return Ok(Location::Event { rect: ri });
        }
        let strip = r
            .strips
            .iter()
            .find(|s| phi1.is_strictly_between_ccw(&s.x_range.0, &s.x_range.1))
            .ok_or(DecompositionError::Inconsistent { a, b })?;
        // Where φ₂ lies against curve k over this φ₁: over a rational φ₁ the curves are exact
        // directions (compare by cross products), otherwise exact angles.
        let exact = match (pair_of(phi1), pair_of(phi2)) {
            (Some(h), Some(hy)) => Some((h, pair_direction(&hy))),
            _ => None,
        };
        let against = |k: usize| -> Result<Ordering, DecompositionError> {
            let missing = DecompositionError::Inconsistent { a, b };
            Ok(match &exact {
                Some((h, dy)) => {
                    let d = r
                        .curves
                        .direction_over(k, h, &self.arc_dirs[b])
                        .ok_or(missing)?;
                    cross(&d, dy).cmp(&crate::algebra::Sign::Zero)
                }
                None => {
                    let y = r.curves.point_over(k, phi1, &r.y_arc)?.ok_or(missing)?;
                    cmp_along(&r.y_arc.0, phi2, &y)
                }
            })
        };
        // Walk up the strip's curves.
        for (i, bound) in strip.bounds.iter().enumerate().skip(1) {
            let k = match bound {
                Bound::Upper => return Ok(Location::Cell(strip.cells[i - 1])),
                Bound::Lower => continue,
                Bound::Curve(k) => *k,
            };
            match against(k)? {
                Ordering::Less => return Ok(Location::Cell(strip.cells[i - 1])),
                Ordering::Equal => return Ok(Location::Curve { rect: ri, curve: k }),
                Ordering::Greater => {}
            }
        }
        Err(DecompositionError::Inconsistent { a, b })
    }

    /// The open arc of the rotating palm's angle, around its value at `(φ₁, φ₂)`, over which the
    /// static label stays the one at the point: the palm can rotate anywhere inside it. Returns
    /// `None` when the point is not inside a valid rectangle.
    ///
    /// The arc's ends are exact: the first places, either way, where a boundary of the label
    /// crosses the line of motion and the label beyond it differs (or the palms would share a
    /// vertex). Between them the label is constant; at boundary points inside, the closed
    /// equilibrium and sliding conditions still hold.
    pub fn rotation_arc(
        &self,
        phi1: &Angle,
        phi2: &Angle,
        axis: Axis,
    ) -> Result<Option<(Angle, Angle)>, DecompositionError> {
        let Some((start_label, _)) = self.label_at(phi1, phi2) else {
            return Ok(None);
        };
        let (moving, fixed) = match axis {
            Axis::Phi1 => (phi1, phi2),
            Axis::Phi2 => (phi2, phi1),
        };
        let fixed_t = fixed
            .projective_rational_tan_half()
            .ok_or(DecompositionError::Algebra(
                "a fixed angle must be rational or 180°",
            ))?;
        let Some(fixed_vertex) = arc_of(&self.arcs, fixed) else {
            return Ok(None);
        };
        // Every place a boundary of any rectangle in this row (or column) meets the line.
        let mut cuts: Vec<Angle> = self.arcs.iter().map(|(lo, _)| lo.clone()).collect();
        for r in &self.rectangles {
            let other = match axis {
                Axis::Phi1 => r.pair.1,
                Axis::Phi2 => r.pair.0,
            };
            if other != fixed_vertex {
                continue;
            }
            for c in r.curves() {
                let free = match axis {
                    Axis::Phi1 => 0,
                    Axis::Phi2 => 1,
                };
                let (p, formal) = c.poly.on_line(c.degrees, free, fixed_t);
                if p.is_zero() {
                    continue;
                }
                cuts.extend(Angle::roots_of(&p, formal));
            }
            if axis == Axis::Phi1 {
                for v in r.verticals() {
                    cuts.extend(Angle::roots_of(&v.poly, 2));
                }
            }
        }
        cuts.retain(|c| c != moving);
        let start = moving.clone();
        crate::arrangement::curves::sort_along(&mut cuts, &start);
        cuts.dedup();
        if cuts.is_empty() {
            return Ok(Some((start.clone(), start)));
        }
        let label_at = |m: &Angle| -> Option<StaticLabel> {
            let (p1, p2) = match axis {
                Axis::Phi1 => (m, fixed),
                Axis::Phi2 => (fixed, m),
            };
            let v = arc_of(&self.arcs, m)?;
            if v == fixed_vertex {
                return None;
            }
            self.label_at(p1, p2).map(|l| l.0)
        };
        // Counter-clockwise: the label holds up to the first cut beyond which it changes.
        let mut hi = cuts[0].clone();
        for w in 0..cuts.len() {
            let next = cuts.get(w + 1).unwrap_or(&start);
            let beyond = cuts[w].rational_between(next);
            if label_at(&beyond) != Some(start_label) {
                hi = cuts[w].clone();
                break;
            }
            hi = next.clone();
        }
        // Clockwise, through the cuts in reverse.
        let mut lo = cuts[cuts.len() - 1].clone();
        for w in (0..cuts.len()).rev() {
            let prev = if w == 0 { &start } else { &cuts[w - 1] };
            let before = prev.rational_between(&cuts[w]);
            if label_at(&before) != Some(start_label) {
                lo = cuts[w].clone();
                break;
            }
            lo = prev.clone();
        }
        Ok(Some((lo, hi)))
    }
}
