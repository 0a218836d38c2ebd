//! A shutdown request passed into `run` (mini-redis style): main sets it on
//! Ctrl-C / SIGTERM, long loops check it (between expert calls, between
//! the RankSVM solver's passes).
//!
//! Three ways a signal ends a command:
//! - **Finish, then stop** (the default: `run`, `sweep`, `bench`, `teach`,
//!   `rank fit`): the first signal sets the flag; the command keeps what is
//!   finished and exits 130 (main exits 130 whenever a signal asked for the
//!   stop, [`Shutdown::signalled`], whatever the command returned).
//! - **At once** ([`Shutdown::stop_at_once`]: `scenario check`, `plot`,
//!   `render`, `enumerate`): commands with nothing to finish or keep — no
//!   agents, no results being written — exit 130 on the first signal.
//! - **A second signal** always ends the process at once: the live runs'
//!   agent processes are killed and their iceoryx2 domains removed
//!   ([`crate::transport::process::domain::force_teardown`]; the agents it
//!   kills are not reported as deaths nor respawned), the output locks
//!   released and their files removed
//!   ([`crate::results::lock::release_all`]) before it exits 130, instead
//!   of waiting ~50 s for a 64-robot expert call to finish.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Once};

/// SIGINT and SIGTERM deliveries so far, counted in the signal handler
/// itself. tokio's signal streams may fold the deliveries made before the
/// stream is polled again into one notification (its documentation says
/// so): with the signals thread kept off a core by a loaded machine, a
/// second Ctrl-C could then read as the first, and the run would finish
/// its call instead of stopping at once.
static DELIVERED: AtomicUsize = AtomicUsize::new(0);

/// [`DELIVERED`]'s handlers are registered once per process.
static COUNTING: Once = Once::new();

/// Count every SIGINT and SIGTERM in [`DELIVERED`], beside tokio's
/// handlers (the same registry, `signal-hook-registry`, runs both).
fn count_deliveries() -> std::io::Result<()> {
    let mut result = Ok(());
    COUNTING.call_once(|| {
        for sig in [libc::SIGINT, libc::SIGTERM] {
            // SAFETY: the action is async-signal-safe (one atomic add).
            let r = unsafe {
                signal_hook_registry::register(sig, || {
                    DELIVERED.fetch_add(1, Ordering::SeqCst);
                })
            };
            if let Err(e) = r {
                result = Err(e);
            }
        }
    });
    result
}

#[derive(Debug, Default)]
struct Flags {
    requested: AtomicBool,
    at_once: AtomicBool,
    signalled: AtomicBool,
}

/// Shared flag: has shutdown been requested?
#[derive(Debug, Clone, Default)]
pub struct Shutdown(Arc<Flags>);

impl Shutdown {
    /// Not requested yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// Ask everything to stop.
    pub fn request(&self) {
        self.0.requested.store(true, Ordering::SeqCst);
    }

    /// Has shutdown been requested?
    pub fn is_requested(&self) -> bool {
        self.0.requested.load(Ordering::SeqCst)
    }

    /// Did a signal (Ctrl-C, SIGTERM) ask for the shutdown? Unlike
    /// [`Shutdown::is_requested`], not set by a command stopping its own
    /// work (a sweep whose run failed): main exits 130 when it is set,
    /// whatever the command returned.
    pub fn signalled(&self) -> bool {
        self.0.signalled.load(Ordering::SeqCst)
    }

    /// Record a signal and ask everything to stop.
    fn signal(&self) {
        self.0.signalled.store(true, Ordering::SeqCst);
        self.request();
    }

    /// The running command has nothing to finish or keep: the first signal
    /// ends the process at once (exit 130).
    pub fn stop_at_once(&self) {
        self.0.at_once.store(true, Ordering::SeqCst);
    }

    /// Does the first signal end the process at once?
    pub fn stops_at_once(&self) -> bool {
        self.0.at_once.load(Ordering::SeqCst)
    }

    /// Set the flag on Ctrl-C or SIGTERM, from a control-plane thread
    /// running a small tokio runtime (tokio stays off the step loop); on a
    /// second signal (or the first, after [`Shutdown::stop_at_once`]) tear
    /// down the live runs' agents and shared memory and exit 130.
    pub fn install_signal_handlers(&self) -> std::io::Result<()> {
        use tokio::signal::unix::{signal, SignalKind};
        let flag = self.clone();
        let rt = tokio::runtime::Builder::new_current_thread()
            .enable_all()
            .build()?;
        // Registered here, before the thread starts, so no signal sent once
        // this returns is missed (or kills the process by default).
        let (mut int, mut term) = rt.block_on(async {
            Ok::<_, std::io::Error>((
                signal(SignalKind::interrupt())?,
                signal(SignalKind::terminate())?,
            ))
        })?;
        count_deliveries()?;
        std::thread::Builder::new()
            .name("signals".into())
            .spawn(move || {
                rt.block_on(async move {
                    loop {
                        tokio::select! {
                            _ = int.recv() => {}
                            _ = term.recv() => {}
                        }
                        // A second delivery, even one tokio folded into
                        // the first: stop at once.
                        let second = DELIVERED.load(Ordering::SeqCst) >= 2;
                        if flag.is_requested() || flag.stops_at_once() || second {
                            flag.signal();
                            force_exit();
                        }
                        tracing::warn!(
                            "shutdown requested: finishing the current step of work \
                             (send the signal again to stop at once)"
                        );
                        flag.signal();
                    }
                })
            })?;
        Ok(())
    }
}

/// End the process now, exit 130, leaving no agent or shared memory behind.
fn force_exit() -> ! {
    let killed = crate::transport::process::domain::force_teardown();
    // exit runs no destructors: the output locks are released here, their
    // files removed (a process killed harder leaves them, unlocked: the
    // next command takes them over, `results/lock.rs`).
    let locks = crate::results::lock::release_all();
    tracing::warn!(
        agents_killed = killed,
        locks_released = locks,
        "stopping at once"
    );
    std::process::exit(i32::from(crate::EXIT_INTERRUPTED))
}
