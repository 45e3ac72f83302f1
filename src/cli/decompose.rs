//! `twopalm decompose`: the certified decomposition of one θ slice.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use twopalm::algebra::{filter_stats, reset_filter_stats, Angle};
use twopalm::arrangement::{DecompositionError, Slice};
use twopalm::render::slice_svg;
use twopalm::task::{Task, TaskError};

/// Why `decompose` failed.
#[derive(Debug, thiserror::Error)]
pub(crate) enum DecomposeError {
    #[error(transparent)]
    Task(#[from] TaskError),
    #[error("decomposition: {0}")]
    Decomposition(#[from] DecompositionError),
    #[error(transparent)]
    Write(#[from] super::WriteError),
}

pub(crate) struct Outputs {
    pub(crate) svg: Option<PathBuf>,
    pub(crate) json: Option<PathBuf>,
    pub(crate) dump: Option<PathBuf>,
}

pub(crate) fn run(task_path: &Path, theta_deg: f64, out: &Outputs) -> Result<(), DecomposeError> {
    let task = Task::load(task_path)?;
    let theta = Angle::from_degrees(theta_deg);
    reset_filter_stats();
    let start = std::time::Instant::now();
    let slice = Slice::new(&task, theta.angle.clone())?;
    let elapsed = start.elapsed();
    let stats = filter_stats();
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{}: slice at θ = {}° (exact: tan-half {}, {:+.1e}° from the request)",
        task.name,
        theta.requested_deg,
        theta.tan_half_text(),
        theta.error_deg
    );
    let _ = writeln!(
        s,
        "  {} valid rectangles, {} cells, {} curve pieces, {} adjacencies, {} regions; {:.1} ms, {:.1}% of signs decided by the f64 filters",
        slice.rectangles.len(),
        slice.cells.len(),
        slice.pieces.len(),
        slice.graph.edge_count(),
        slice.regions.len(),
        elapsed.as_secs_f64() * 1e3,
        100.0 * stats.filter_rate()
    );
    let _ = writeln!(
        s,
        "  regions (label: the paper's code at the region's sample point):"
    );
    for (i, r) in slice.regions.iter().enumerate() {
        let c = &slice.cells[r.cells[0]];
        let rect = &slice.rectangles[c.rect];
        let _ = writeln!(
        s,
            "    region {i}: {} ({}), palm 1 on vertex {}, palm 2 on vertex {}, {} cells, sample φ₁ = {:.3}°, φ₂ = {:.3}°",
            slice.region_letter(i).letter(),
            r.label.letter(),
            rect.pair.0,
            rect.pair.1,
            r.cells.len(),
            c.sample.0.to_degrees_from_zero(),
            c.sample.1.to_degrees_from_zero()
        );
    }
    if let Some(p) = &out.svg {
        let title = format!(
            "{}: θ = {}°, μ₁ = {}, μ₂ = {} — cells by static label, letters at region samples",
            task.name, theta.requested_deg, task.friction[0], task.friction[1]
        );
        super::write_output(p, &slice_svg(&slice, &title))?;
        let _ = writeln!(s, "  wrote {}", p.display());
    }
    if let Some(p) = &out.json {
        super::write_output(
            p,
            &serde_json::to_string_pretty(&slice.to_json()).unwrap_or_default(),
        )?;
        let _ = writeln!(s, "  wrote {}", p.display());
    }
    if let Some(p) = &out.dump {
        super::write_output(p, &slice.canonical_dump())?;
        let _ = writeln!(s, "  wrote {}", p.display());
    }
    super::emit(&s);
    Ok(())
}
