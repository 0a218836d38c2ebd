//! Ctrl-C and SIGTERM for the orchestrator: a flag that waits check, so
//! the agents are stopped and the shared memory removed before exiting.
//!
//! ```no_run
//! use orchestrator::transport::process::{signals, ProcessOptions};
//! let options = ProcessOptions {
//!     shutdown: Some(signals::install_shutdown_flag()),
//!     ..ProcessOptions::default()
//! };
//! ```

use std::sync::atomic::{AtomicBool, Ordering};

static SHUTDOWN: AtomicBool = AtomicBool::new(false);

extern "C" fn on_signal(_: libc::c_int) {
    SHUTDOWN.store(true, Ordering::SeqCst);
}

/// Route SIGINT and SIGTERM to a flag (instead of killing the process) and
/// return it. Idempotent.
pub fn install_shutdown_flag() -> &'static AtomicBool {
    for sig in [libc::SIGINT, libc::SIGTERM] {
        // SAFETY: the handler only stores to an atomic, which is
        // async-signal-safe; sigaction is given a zeroed, filled struct.
        unsafe {
            let mut action: libc::sigaction = std::mem::zeroed();
            action.sa_sigaction = on_signal as extern "C" fn(libc::c_int) as usize;
            libc::sigemptyset(&mut action.sa_mask);
            libc::sigaction(sig, &action, std::ptr::null_mut());
        }
    }
    &SHUTDOWN
}

/// Whether a shutdown was requested through [`install_shutdown_flag`].
pub fn shutdown_requested() -> bool {
    SHUTDOWN.load(Ordering::SeqCst)
}
