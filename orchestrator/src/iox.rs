//! `iox!`: an iceoryx2 call's error turned into a
//! [`swarm_ppl_shared::Error`] of the caller's kind, saying which subsystem
//! could not do what (the transport's links and the telemetry's feed and
//! reader all report them this way).

/// `iox!(kind, "subsystem", call, what)` maps `call`'s error to
/// `Error::kind("subsystem: cannot WHAT: {error:?}")`; `iox!(call, what)`
/// is the transport's `agent`-kind "iceoryx2" form.
macro_rules! iox {
    ($e:expr, $what:expr) => {
        $crate::iox::iox!(agent, "iceoryx2", $e, $what)
    };
    ($kind:ident, $subsystem:literal, $e:expr, $what:expr) => {
        $e.map_err(|e| {
            swarm_ppl_shared::Error::$kind(format!(
                concat!($subsystem, ": cannot {}: {:?}"),
                $what, e
            ))
        })
    };
}
pub(crate) use iox;
