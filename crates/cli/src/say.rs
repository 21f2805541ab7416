//! Lines to stdout that survive a reader going away: with `| head`, a
//! closed pipe turns `println!` into a panic, yet a run's results are in
//! its files, so a broken pipe is not an error of the command.

use std::io::{ErrorKind, Write};

/// Writes `bytes` to stdout; a closed pipe is ignored, other errors warned.
pub fn say_bytes(bytes: &[u8]) {
    let mut out = std::io::stdout().lock();
    if let Err(e) = out.write_all(bytes).and_then(|()| out.flush())
        && e.kind() != ErrorKind::BrokenPipe
    {
        eprintln!("warning: writing to stdout: {e}");
    }
}

/// Writes `line` and a newline to stdout, as [`say_bytes`].
pub fn say(line: &str) {
    say_bytes(format!("{line}\n").as_bytes());
}
