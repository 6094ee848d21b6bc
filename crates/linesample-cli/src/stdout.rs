//! Standard output that ends well when it cannot be written: `linesample scene random | head
//! -1` closes the pipe early, `> /dev/full` fails every write. `println!` panics on both
//! (exit status 101 and a panic message); here a closed pipe ends the program quietly, as
//! the reader asked for no more, and any other error ends it with one line on stderr and
//! status 1. Output is flushed at each call, so a failure shows where it happens rather than
//! at exit, where the standard library would drop it silently.

use std::io::{ErrorKind, Write};

/// Writes `args` (and a newline when `line`) to standard output, or ends the program as the
/// module docs say. Only called where no temporary file is open (they would be left behind by
/// the exit).
pub fn write(args: std::fmt::Arguments<'_>, line: bool) {
    let mut out = std::io::stdout().lock();
    let result = out
        .write_fmt(args)
        .and_then(|()| if line { out.write_all(b"\n") } else { Ok(()) })
        .and_then(|()| out.flush());
    match result {
        Ok(()) => {}
        Err(e) if e.kind() == ErrorKind::BrokenPipe => std::process::exit(0),
        Err(e) => {
            eprintln!("error: cannot write to standard output: {e}");
            std::process::exit(1);
        }
    }
}
