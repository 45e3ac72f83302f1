//! Where the label comparison looks: the exact decomposition's sample points, and points very
//! close to its boundaries, with the label the decomposition certifies at each.

use std::collections::HashSet;

use num_rational::BigRational;

use crate::algebra::{f64_to_rational, Angle};
use crate::arrangement::{Location, Slice};
use crate::mechanics::StaticLabel;

/// Which kind of point a probe is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum ProbeKind {
    /// A cell's exact sample point.
    Sample,
    /// Offset by `offsets_rad[k]` from an exact boundary point, on one side.
    Near(usize),
    /// Exactly on a side of a vertex-pair rectangle, at a rational angle: a palm lies flush on
    /// an edge there, a tie of two vertices. The decomposition labels 2-D cells only, so the
    /// truth here is the exact kernel's label at the point.
    Flush,
}

/// A point of a slice where a method's label is compared with the decomposition's.
#[derive(Clone, Debug)]
pub(crate) struct Probe {
    /// The palm angles, exact rationals.
    pub(crate) phi: [Angle; 2],
    /// The label of the decomposition's cell holding the point (for [`ProbeKind::Flush`], the
    /// exact kernel's label there).
    pub(crate) truth: StaticLabel,
    /// What kind of point it is.
    pub(crate) kind: ProbeKind,
}

/// The angle whose tan-half is the f64 nearest `tan(rad/2)`, exactly; `None` at and near
/// 180°, where the tan-half is not finite.
fn angle_at(rad: f64) -> Option<Angle> {
    let t = (rad / 2.0).tan();
    t.is_finite()
        .then(|| f64_to_rational(t))
        .flatten()
        .map(Angle::from_tan_half)
}

/// The probes of one slice: every cell's sample point; for each offset δ (radians) the
/// points δ to either side of the exact boundaries crossing each strip: across every curve
/// over the strip's sample φ₁ (φ₂ moved by ±δ), and across both events that bound the strip
/// (φ₁ moved by ±δ, at each of the strip's cells' sample φ₂), each with the label of the cell
/// the decomposition locates it in (points it locates on no cell, an invalid square or a
/// side, are left out, as are repeats); and the points on the rectangles' sides where those
/// are rational angles (the ends of the first and last strip at its cells' sample φ₂, and
/// the lower and upper side at each strip's sample φ₁).
pub(crate) fn probes(slice: &Slice, offsets_rad: &[f64]) -> Vec<Probe> {
    let mut out: Vec<Probe> = slice
        .cells
        .iter()
        .map(|c| Probe {
            phi: [c.sample.0.clone(), c.sample.1.clone()],
            truth: c.label,
            kind: ProbeKind::Sample,
        })
        .collect();
    let mut seen: HashSet<String> = HashSet::new();
    let mut add = |phi1: Option<Angle>, phi2: Option<Angle>, k: usize| {
        let (Some(phi1), Some(phi2)) = (phi1, phi2) else {
            return;
        };
        if !seen.insert(format!("{phi1} {phi2}")) {
            return;
        }
        if let Ok(Location::Cell(c)) = slice.locate(&phi1, &phi2) {
            out.push(Probe {
                phi: [phi1, phi2],
                truth: slice.cells[c].label,
                kind: ProbeKind::Near(k),
            });
        }
    };
    let mut flush: Vec<Probe> = Vec::new();
    let mut on_side = |phi1: &Angle, phi2: &Angle| {
        let rational = |a: &Angle| a.projective_rational_tan_half().is_some();
        if !rational(phi1) || !rational(phi2) {
            return;
        }
        if let Some((truth, _)) = slice.label_at(phi1, phi2) {
            flush.push(Probe {
                phi: [phi1.clone(), phi2.clone()],
                truth,
                kind: ProbeKind::Flush,
            });
        }
    };
    for rect in &slice.rectangles {
        let last = rect.strips.len().saturating_sub(1);
        for (s, strip) in rect.strips.iter().enumerate() {
            for side in [&rect.y_arc.0, &rect.y_arc.1] {
                on_side(&strip.sample, side);
            }
            let sides = [(0, &rect.x_arc.0), (last, &rect.x_arc.1)];
            for (_, side) in sides.into_iter().filter(|(at, _)| *at == s) {
                for &c in &strip.cells {
                    on_side(side, &slice.cells[c].sample.1);
                }
            }
        }
    }
    for rect in &slice.rectangles {
        for strip in &rect.strips {
            let ends = [&strip.x_range.0, &strip.x_range.1].map(Angle::to_radians);
            for (k, &d) in offsets_rad.iter().enumerate() {
                for side in [-d, d] {
                    for pos in &strip.positions {
                        let y = Angle::from_direction(
                            &BigRational::from_integer(pos[0].clone()),
                            &BigRational::from_integer(pos[1].clone()),
                        )
                        .to_radians();
                        add(Some(strip.sample.clone()), angle_at(y + side), k);
                    }
                    for end in ends {
                        for &c in &strip.cells {
                            add(
                                angle_at(end + side),
                                Some(slice.cells[c].sample.1.clone()),
                                k,
                            );
                        }
                    }
                }
            }
        }
    }
    out.extend(flush);
    out
}
