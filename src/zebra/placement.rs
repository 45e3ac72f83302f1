//! Where a plan's origin can go in the cell: a box between the arms' bases and within their
//! reach, and the grid over it that the planner's judge tries and that the compiler falls back
//! on when its own coarse search misses a narrow fit. Both the compiler and the judge read it,
//! so it depends on the cell's model alone.

use super::model::ZebraCell;

/// How far apart, mm, the placements [`ZebraJudge`](super::ZebraJudge) tries are. A plan
/// that fits only a region narrower than this may fall between them. A grid half as fine
/// costs the judge about four times the work; for the paper's Figure 4 task on the default cell, 5 mm found
/// the same plan as 10 mm in 1.8 times the planning time (docs/ZEBRA.md).
pub const PLACEMENT_GRID_MM: f64 = 10.0;

/// Where the plan's origin can go in the cell, mm: the lower left and upper right corners of
/// a box.
pub(super) fn placement_box(cell: &ZebraCell) -> ([f64; 2], [f64; 2]) {
    // The plan's origin is near both palms, so within the reach of both shoulders.
    let reach = cell
        .arms
        .iter()
        .map(|a| a.reach_mm()[1])
        .fold(0.0, f64::max)
        + cell
            .arms
            .iter()
            .map(|a| a.palm_offset_mm[0].hypot(a.palm_offset_mm[1]))
            .fold(0.0, f64::max);
    let xs = cell.arms.each_ref().map(|a| a.base_mm[0]);
    let ys = cell.arms.each_ref().map(|a| a.base_mm[1]);
    (
        [xs[0].min(xs[1]), ys[0].min(ys[1]) - reach],
        [xs[0].max(xs[1]), ys[0].max(ys[1]) + reach],
    )
}

/// The placements of the plan's origin a planner judge tries, mm: a grid `spacing_mm` apart
/// over the box where the origin can go.
pub fn placement_grid(cell: &ZebraCell, spacing_mm: f64) -> Vec<[f64; 2]> {
    let (lo, hi) = placement_box(cell);
    let count = |k: usize| ((hi[k] - lo[k]) / spacing_mm).floor() as usize;
    let (nx, ny) = (count(0), count(1));
    (0..=nx)
        .flat_map(|a| {
            (0..=ny).map(move |b| [lo[0] + spacing_mm * a as f64, lo[1] + spacing_mm * b as f64])
        })
        .collect()
}
