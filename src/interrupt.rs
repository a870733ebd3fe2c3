//! A graceful stop on SIGINT (Ctrl-C) and SIGTERM (a batch scheduler's time limit, `kill`).
//!
//! `monofrac run`, `verify`, `converge` and `sweep` install the handlers ([`install`]); the first
//! signal only sets a flag. Newton checks it at every iteration and abandons the step it is in,
//! so the state is the last converged step: the run writes what a failure writes (history.csv up
//! to that step, the fields at it, a checkpoint when `--checkpoint-every` is set, figures) and a
//! `summary.json` with status `"interrupted"`, then exits with 128 + the signal number (130,
//! 143), as a shell reports a process the signal killed. A second signal ends the process at
//! once, for a stop that hangs. A sweep starts no new point after the signal, and an interrupted
//! point is run again when the sweep is resumed. MPI runs with several ranks keep the default
//! action ([`install`]).
//!
//! Written with `signal-hook` (async-signal-safe registration of several actions per signal);
//! the handlers only store to atomics.

use std::sync::atomic::{AtomicBool, AtomicI32, Ordering};

/// The signal received (0: none).
static SIGNAL: AtomicI32 = AtomicI32::new(0);
/// Set by the first signal: the next one exits at once.
static ARMED: AtomicBool = AtomicBool::new(false);

/// Installs the handlers of SIGINT and SIGTERM. A failure to install is not fatal: the process
/// then keeps the default action (killed by the signal). Not under an MPI launcher with more
/// than one rank: the ranks run the same Newton iterations into collective solves, and a flag
/// each one reads at its own moment could stop one rank an iteration before the others and
/// leave them waiting; there the signal ends the run as before.
pub fn install() {
    let ranks = ["OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "MPI_LOCALNRANKS"]
        .iter()
        .find_map(|v| std::env::var(v).ok())
        .and_then(|n| n.trim().parse::<u64>().ok())
        .unwrap_or(1);
    if ranks > 1 {
        return;
    }
    #[cfg(unix)]
    {
        use signal_hook::consts::{SIGINT, SIGTERM};
        use signal_hook::flag;
        for sig in [SIGINT, SIGTERM] {
            // order matters: the exit checks the flag the first signal sets after it
            let _ = flag::register_conditional_shutdown(sig, 128 + sig, &ARMED);
            // SAFETY: the action is one atomic store, which is async-signal-safe.
            let _ = unsafe {
                signal_hook::low_level::register(sig, move || SIGNAL.store(sig, Ordering::SeqCst))
            };
            let _ = flag::register(sig, &ARMED);
        }
    }
}

/// The signal that asked the process to stop, if one did.
pub fn requested() -> Option<i32> {
    match SIGNAL.load(Ordering::SeqCst) {
        0 => None,
        s => Some(s),
    }
}

/// Name of a stop signal: `SIGINT`, `SIGTERM`, else `signal N`.
pub fn name(signal: i32) -> String {
    match signal {
        2 => "SIGINT".into(),
        15 => "SIGTERM".into(),
        s => format!("signal {s}"),
    }
}

/// Exit code of a process stopped by `signal`: 128 + its number, as the shell reports.
pub fn exit_code(signal: i32) -> i32 {
    128 + signal
}
