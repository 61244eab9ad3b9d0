//! Ctrl-C and SIGTERM for streamed outputs, and the progress bar of long runs: both stay in
//! the CLI (the library only reads a stop flag and never prints).
//!
//! The first SIGINT or SIGTERM sets a flag: the run stops starting work, writes what is
//! finished and exits with 128 + the signal's number (130 for SIGINT, 143 for SIGTERM, the
//! shell's convention). A second one ends the process at once with the same code.

use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// Set by the first SIGINT/SIGTERM after [`catch`].
static STOP: AtomicBool = AtomicBool::new(false);
/// The number of the signal that set [`STOP`].
static SIGNAL: AtomicUsize = AtomicUsize::new(0);
/// A flag nothing sets (runs that do not catch signals).
static NEVER: AtomicBool = AtomicBool::new(false);

/// Catch SIGINT and SIGTERM from now on, and return the flag they set. When the handlers
/// cannot be installed the flag is never set (the signals keep their default action).
pub fn catch() -> &'static AtomicBool {
    #[cfg(unix)]
    {
        use signal_hook::consts::{SIGINT, SIGTERM};
        use signal_hook::flag;
        for sig in [SIGINT, SIGTERM] {
            // Order matters: the shutdown only fires when an earlier signal set STOP.
            let installed = flag::register_conditional_shutdown(sig, 128 + sig, &STOP)
                .and_then(|_| flag::register_usize(sig, &SIGNAL, sig as usize))
                .and_then(|_| flag::register(sig, &STOP));
            if installed.is_err() {
                return &NEVER;
            }
        }
        &STOP
    }
    #[cfg(not(unix))]
    {
        &NEVER
    }
}

/// The signal that stopped the run, if one did: its name and the exit code (128 + number).
pub fn caught() -> Option<(&'static str, i32)> {
    if !STOP.load(Ordering::SeqCst) {
        return None;
    }
    let n = SIGNAL.load(Ordering::SeqCst) as i32;
    let name = match n {
        2 => "SIGINT",
        15 => "SIGTERM",
        _ => "a signal",
    };
    Some((name, 128 + n))
}

/// A progress bar on stderr (rows done, rate, ETA) when stderr is a terminal; nothing
/// otherwise, so that pipes, logs and tests see no change.
pub struct Progress(Option<indicatif::ProgressBar>);

impl Progress {
    /// A bar for `rows` rows.
    pub fn new(rows: u64) -> Progress {
        if rows == 0 || !std::io::stderr().is_terminal() {
            return Progress(None);
        }
        let bar = indicatif::ProgressBar::with_draw_target(
            Some(rows),
            indicatif::ProgressDrawTarget::stderr(),
        );
        if let Ok(style) = indicatif::ProgressStyle::with_template(
            "{bar:40} {pos}/{len} rows  {rate} rows/s  elapsed {elapsed}  ETA {eta}",
        ) {
            bar.set_style(style.with_key(
                "rate",
                |s: &indicatif::ProgressState, w: &mut dyn std::fmt::Write| {
                    let _ = write!(w, "{:.0}", s.per_sec());
                },
            ));
        }
        Progress(Some(bar))
    }

    /// `n` more rows done.
    pub fn inc(&self, n: u64) {
        if let Some(b) = &self.0 {
            b.inc(n);
        }
    }

    /// Remove the bar (before the closing notes).
    pub fn clear(&self) {
        if let Some(b) = &self.0 {
            b.finish_and_clear();
        }
    }
}
