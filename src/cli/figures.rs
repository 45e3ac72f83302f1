//! `twopalm figures`: regenerate the paper's figures as SVG.

use std::path::Path;
use std::time::Instant;

use twopalm::figures::{paper_data, paper_figures, write_figures, FigureError};

pub(crate) fn run(out: &Path) -> Result<(), FigureError> {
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
    super::emit(&text);
    Ok(())
}
