//! The `froth` binary: parses arguments, runs, turns the result into an exit code.

mod cli;

use clap::Parser;

fn main() {
    large_allocations_return_to_the_system();
    let parsed = cli::Cli::parse();
    let code = cli::execute(parsed).unwrap_or_else(|e| {
        cli::console::message(format_args!("error: {e}"));
        cli::exit_code(&e)
    });
    std::process::exit(code);
}

/// glibc serves an allocation from its heap once one of that size was freed (its mmap
/// threshold follows the largest freed block, up to 32 MiB), and a heap seldom shrinks: a
/// 16 MiB start-up temporary of a 2048² lattice then stayed resident for the whole run. A
/// fixed threshold keeps every allocation of 8 MiB or more its own mapping, returned when
/// freed.
fn large_allocations_return_to_the_system() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: mallopt only changes a tuning parameter of the allocator; it is called before
    // any other thread exists and before anything this process allocates depends on it.
    unsafe {
        libc::mallopt(libc::M_MMAP_THRESHOLD, 8 << 20);
        // Fixing the threshold also fixes the heap's trim threshold (at 128 KiB, a trim after
        // nearly every measurement); twice the threshold is what glibc itself would pick.
        libc::mallopt(libc::M_TRIM_THRESHOLD, 16 << 20);
    }
}
