//! Ctrl-C and SIGTERM for an orchestrator that wants agent waits to stop
//! at once: a flag the waits check, so the agents are stopped and the
//! shared memory removed before exiting. (Agents run in process groups of
//! their own, so a terminal's Ctrl-C reaches only the orchestrator.)
//!
//! ```no_run
//! use orchestrator::test_support::signals;
//! use orchestrator::transport::ProcessOptions;
//! let options = ProcessOptions {
//!     shutdown: Some(signals::install_shutdown_flag()),
//!     ..ProcessOptions::default()
//! };
//! ```

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, OnceLock};

static FLAG: OnceLock<Arc<AtomicBool>> = OnceLock::new();

extern "C" fn on_signal(_: libc::c_int) {
    // OnceLock::get is an atomic load: async-signal-safe.
    if let Some(flag) = FLAG.get() {
        flag.store(true, Ordering::SeqCst);
    }
}

/// Route SIGINT and SIGTERM to a flag (instead of killing the process) and
/// return it. Idempotent.
pub fn install_shutdown_flag() -> Arc<AtomicBool> {
    let flag = FLAG
        .get_or_init(|| Arc::new(AtomicBool::new(false)))
        .clone();
    // SAFETY: the handler only loads a OnceLock and stores to an atomic,
    // both async-signal-safe.
    unsafe { robot_agent::signals::route_sigint_sigterm(on_signal) };
    flag
}

/// Whether a shutdown was requested through [`install_shutdown_flag`].
pub fn shutdown_requested() -> bool {
    FLAG.get().is_some_and(|f| f.load(Ordering::SeqCst))
}
