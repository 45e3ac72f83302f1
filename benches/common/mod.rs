//! What every bench shares: the allocator the command line uses (Cargo.toml's `mimalloc`
//! feature, on by default), so that the benches time what a user runs.

#[cfg(feature = "mimalloc")]
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;
