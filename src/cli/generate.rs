//! `twopalm generate`: reproducible random tasks to feed `twopalm batch`.

use std::path::PathBuf;

use twopalm::batch::generate_tasks;

use super::common::{emit, write_output, WriteError};

/// The flags of `twopalm generate`.
#[derive(Debug, clap::Args)]
pub(crate) struct GenerateArgs {
    /// How many tasks.
    #[arg(long, default_value_t = 100)]
    count: usize,
    /// The seed.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Where to write them [default: standard output].
    #[arg(short, long)]
    out: Option<PathBuf>,
}

/// An unwritable output exits 1.
impl super::common::CommandError for WriteError {}

impl GenerateArgs {
    /// Writes `--count` tasks from `--seed`, to `--out` or stdout.
    pub(crate) fn run(&self) -> Result<(), WriteError> {
        let mut text = generate_tasks(self.count, self.seed).join("\n");
        text.push('\n');
        match &self.out {
            Some(path) => write_output(path, &text),
            None => {
                emit(&text);
                Ok(())
            }
        }
    }
}
