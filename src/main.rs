//! The `twopalm` command line.

mod cli;

// Exact arithmetic allocates big integers by the million; mimalloc serves them faster than the
// system allocator (Cargo.toml's `mimalloc` feature, on by default).
#[cfg(feature = "mimalloc")]
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() -> std::process::ExitCode {
    cli::main()
}
