//! Text to standard output. A reader that goes away early (`ascent demo |
//! head`) ends the program quietly with success, as Unix tools do, instead
//! of Rust's panic on a broken pipe; any other write error is reported.

use std::io::{ErrorKind, Write};

/// Writes `text` to stdout and flushes it.
pub fn text(text: &str) {
    let mut out = std::io::stdout().lock();
    if let Err(e) = out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        end_on_write_error(&e);
    }
}

/// What to do when stdout cannot be written: a closed pipe is the reader's
/// choice (exit 0); anything else is an error (exit 1).
pub fn end_on_write_error(e: &std::io::Error) -> ! {
    if e.kind() == ErrorKind::BrokenPipe {
        std::process::exit(0);
    }
    eprintln!("error: cannot write to standard output: {e}");
    std::process::exit(1);
}

/// A writer that ends the program quietly when its reader has gone (see
/// [`end_on_write_error`]); other errors are passed on.
pub struct QuietPipe<W: Write>(pub W);

impl<W: Write> Write for QuietPipe<W> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.0.write(buf).map_err(quiet_on_broken_pipe)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.0.flush().map_err(quiet_on_broken_pipe)
    }
}

fn quiet_on_broken_pipe(e: std::io::Error) -> std::io::Error {
    if e.kind() == ErrorKind::BrokenPipe {
        std::process::exit(0);
    }
    e
}

/// `println!` that ends quietly on a closed pipe.
macro_rules! say {
    ($($arg:tt)*) => {
        $crate::say::text(&format!("{}\n", format_args!($($arg)*)))
    };
}
pub(crate) use say;
