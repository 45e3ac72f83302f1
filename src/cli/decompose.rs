//! `twopalm decompose`: the certified decomposition of one θ slice.

use std::fmt::Write as _;
use std::path::PathBuf;

use twopalm::algebra::{filter_stats, reset_filter_stats, Angle};
use twopalm::arrangement::{DecompositionError, Slice};
use twopalm::render::slice_svg;
use twopalm::task::{Task, TaskError};

use super::common::{emit, write_output, WriteError};
use super::parse;

/// The flags of `twopalm decompose`.
#[derive(Debug, clap::Args)]
pub(crate) struct DecomposeArgs {
    /// The task file.
    task: PathBuf,
    /// Part orientation θ, degrees.
    #[arg(long, allow_hyphen_values = true, value_parser = parse::degrees)]
    theta: f64,
    /// Write the diagram here (SVG).
    #[arg(long)]
    svg: Option<PathBuf>,
    /// Write the decomposition here (JSON).
    #[arg(long)]
    json: Option<PathBuf>,
    /// Write the canonical text dump here.
    #[arg(long)]
    dump: Option<PathBuf>,
}

/// Why `decompose` failed.
#[derive(Debug, thiserror::Error)]
pub(crate) enum DecomposeError {
    /// The task is bad.
    #[error(transparent)]
    Task(#[from] TaskError),
    /// The slice could not be decomposed.
    #[error("decomposition: {0}")]
    Decomposition(#[from] DecompositionError),
    /// An output could not be written.
    #[error(transparent)]
    Write(#[from] WriteError),
}

/// Every failure of `decompose` exits 1.
impl super::common::CommandError for DecomposeError {}

impl DecomposeArgs {
    /// Decomposes the slice, prints its counts and regions, and writes the files asked for.
    pub(crate) fn run(&self) -> Result<(), DecomposeError> {
        let task = Task::load(&self.task)?;
        let theta = Angle::from_degrees(self.theta);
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
        if let Some(p) = &self.svg {
            let title = format!(
                "{}: θ = {}°, μ₁ = {}, μ₂ = {} — cells by static label, letters at region samples",
                task.name, theta.requested_deg, task.friction[0], task.friction[1]
            );
            write_output(p, &slice_svg(&slice, &title))?;
            let _ = writeln!(s, "  wrote {}", p.display());
        }
        if let Some(p) = &self.json {
            write_output(
                p,
                &serde_json::to_string_pretty(&slice.to_json()).unwrap_or_default(),
            )?;
            let _ = writeln!(s, "  wrote {}", p.display());
        }
        if let Some(p) = &self.dump {
            write_output(p, &slice.canonical_dump())?;
            let _ = writeln!(s, "  wrote {}", p.display());
        }
        emit(&s);
        Ok(())
    }
}
