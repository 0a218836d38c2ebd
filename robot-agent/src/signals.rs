//! SIGTERM and SIGINT set a flag the agent's loop checks, so it leaves
//! cleanly (its iceoryx2 node removes its resources) instead of dying.

use std::sync::atomic::{AtomicBool, Ordering};

static SHUTDOWN: AtomicBool = AtomicBool::new(false);

extern "C" fn on_signal(_: libc::c_int) {
    SHUTDOWN.store(true, Ordering::SeqCst);
}

/// Route SIGTERM and SIGINT to a flag and return it.
pub fn install_shutdown_flag() -> &'static AtomicBool {
    // SAFETY: the handler only stores to an atomic (async-signal-safe).
    unsafe { route_sigint_sigterm(on_signal) };
    &SHUTDOWN
}

/// Install `handler` for SIGINT and SIGTERM (instead of the default, which
/// kills the process). The one `sigaction` setup of the workspace: the
/// orchestrator's test support routes its own flag through it too.
///
/// # Safety
/// `handler` runs in signal context: it must do only async-signal-safe
/// things (atomic loads and stores, no allocation, no locks).
pub unsafe fn route_sigint_sigterm(handler: extern "C" fn(libc::c_int)) {
    for sig in [libc::SIGINT, libc::SIGTERM] {
        // SAFETY: the sigaction struct is zeroed and then filled; the
        // caller vouches for the handler.
        unsafe {
            let mut action: libc::sigaction = std::mem::zeroed();
            action.sa_sigaction = handler as usize;
            libc::sigemptyset(&mut action.sa_mask);
            libc::sigaction(sig, &action, std::ptr::null_mut());
        }
    }
}
