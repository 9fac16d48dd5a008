//! The `varmass` command line; everything is in the `varmass_cli` library.

/// mimalloc for the command line's many small allocations (a Monte Carlo
/// sample's reading of its document, its outputs).
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() -> std::process::ExitCode {
    varmass_cli::main_with_args(std::env::args_os())
}
