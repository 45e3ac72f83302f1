//! `twopalm figures`: regenerate the paper's figures as SVG.

use std::path::PathBuf;
use std::time::Instant;

use twopalm::figures::{paper_data, paper_figures, write_figures, FigureError};

use super::common::emit;

/// The flags of `twopalm figures`.
#[derive(Debug, clap::Args)]
pub(crate) struct FiguresArgs {
    /// The folder to write figureN.svg into (made if missing).
    #[arg(long)]
    out: PathBuf,
}

/// A figure that could not be made or written: exit 1.
impl super::common::CommandError for FigureError {}

impl FiguresArgs {
    /// Makes every figure and writes it into `--out`.
    pub(crate) fn run(&self) -> Result<(), FigureError> {
        let out = &self.out;
        // The folder first: a bad one fails before minutes of planning.
        write_figures(out, &[])?;
        eprintln!("making the paper's figures (three plans and five simulations) …");
        let started = Instant::now();
        let figures = paper_figures(&paper_data()?)?;
        let paths = write_figures(out, &figures)?;
        let mut text = format!(
            "{} figures in {:.1} s:\n",
            figures.len(),
            started.elapsed().as_secs_f64()
        );
        for (f, p) in figures.iter().zip(&paths) {
            text.push_str(&format!("  {}: {}\n", p.display(), f.title));
        }
        emit(&text);
        Ok(())
    }
}
