//! A command's product on stdout. `println!` panics when stdout is a pipe whose reader has
//! gone (`froth bench --json | head -1`); a command-line tool stops quietly instead, as
//! ripgrep does: the reader took what it wanted, so the exit code is 0. The commands that
//! print this way write no files, so stopping leaves nothing half-written.

use std::fmt;
use std::io::{ErrorKind, Write};

/// `println!` for a command's product: see [`line`].
macro_rules! outln {
    ($($arg:tt)*) => {
        $crate::cli::stdout::line(format_args!($($arg)*))
    };
}
pub(crate) use outln;

/// Writes `text` and a newline to stdout; exits 0 if the reader has gone, 1 (with one line on
/// stderr) on any other failure to write.
pub fn line(text: fmt::Arguments) {
    if let Err(e) = write(text, true) {
        stop(e)
    }
}

/// Writes `text` to stdout as it is (no newline added), as [`line`] does.
pub fn text(text: &str) {
    if let Err(e) = write(format_args!("{text}"), false) {
        stop(e)
    }
}

/// Writes `text` to stdout where nothing depends on its being read (the viewer's address,
/// printed for whoever launched it): a failure is ignored and the command goes on.
pub fn notice(text: fmt::Arguments) {
    let _ = write(text, true);
}

fn write(text: fmt::Arguments, newline: bool) -> std::io::Result<()> {
    let mut out = std::io::stdout().lock();
    out.write_fmt(text)?;
    if newline {
        out.write_all(b"\n")?;
    }
    out.flush()
}

fn stop(e: std::io::Error) -> ! {
    if e.kind() == ErrorKind::BrokenPipe {
        std::process::exit(0)
    }
    eprintln!("error: cannot write to stdout: {e}");
    std::process::exit(1)
}
