//! What the commands write to the terminal. `println!` and `eprintln!` panic when their
//! stream is a pipe whose reader has gone (`froth bench --json | head -1`, `froth sweep … 2>&1
//! | head`) or a full disk. A command's product on stdout ([`outln!`]) then ends the command
//! quietly, as ripgrep does: the reader took what it wanted, so the exit code is 0 (the
//! commands that print this way write no files, so stopping leaves nothing half-written).
//! Messages and progress on stderr ([`errln!`]) are dropped instead and the command goes on:
//! a run's product is its files.

use std::fmt;
use std::io::{ErrorKind, Write};

/// `println!` for a command's product: see [`line`].
macro_rules! outln {
    ($($arg:tt)*) => {
        $crate::cli::console::line(format_args!($($arg)*))
    };
}
pub(crate) use outln;

/// `eprintln!` that never panics: see [`message`].
macro_rules! errln {
    ($($arg:tt)*) => {
        $crate::cli::console::message(format_args!($($arg)*))
    };
}
pub(crate) use errln;

/// Writes `text` and a newline to stderr; a failure to write is ignored.
pub fn message(text: fmt::Arguments) {
    let mut err = std::io::stderr().lock();
    let _ = err.write_fmt(text).and_then(|()| err.write_all(b"\n"));
}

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
    message(format_args!("error: cannot write to stdout: {e}"));
    std::process::exit(1)
}
