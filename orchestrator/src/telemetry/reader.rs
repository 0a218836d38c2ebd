//! The subscribing side: open a run's telemetry services and take what
//! arrived (for `watch` and the tests; Python does the same with ctypes).

use iceoryx2::port::subscriber::Subscriber;
use iceoryx2::prelude::*;
use swarm_ppl_shared::telemetry::{CallSample, PoseSample, RunEvent, TelemetryInfo};
use swarm_ppl_shared::wire::ipc as names;
use swarm_ppl_shared::Result;

type Ipc = ipc::Service;

/// Subscribers to the three services of one run.
pub struct Reader {
    calls: Subscriber<Ipc, CallSample, ()>,
    poses: Subscriber<Ipc, PoseSample, ()>,
    events: Subscriber<Ipc, RunEvent, ()>,
    _node: Node<Ipc>,
}

/// What [`Reader::drain`] took.
#[derive(Debug, Default)]
pub struct Drained {
    /// Call samples, in the order published.
    pub calls: Vec<CallSample>,
    /// The newest pose sample, if any arrived.
    pub latest_poses: Option<Box<PoseSample>>,
    /// (sequence number, call) of every pose sample taken.
    pub pose_calls: Vec<(u64, u32)>,
    /// Events, in the order published.
    pub events: Vec<RunEvent>,
}

/// The reader's iceoryx2 errors are input-kind (a run to watch that is
/// not there or not readable), said as the telemetry's.
macro_rules! iox {
    ($e:expr, $what:expr) => {
        crate::iox::iox!(input, "telemetry", $e, $what)
    };
}

impl Reader {
    /// Open the services `info` names. Errs (kind Input) when they do not
    /// exist, e.g. the run has not started them yet or is over.
    pub fn open(info: &TelemetryInfo) -> Result<Self> {
        let config = info.config()?;
        let node = iox!(
            NodeBuilder::new()
                .config(&config)
                .signal_handling_mode(SignalHandlingMode::Disabled)
                .create::<Ipc>(),
            "create a node in the run's domain"
        )?;
        let calls = subscriber::<CallSample>(&node, &info.calls_service)?;
        let poses = subscriber::<PoseSample>(&node, &info.poses_service)?;
        let events = subscriber::<RunEvent>(&node, &info.events_service)?;
        Ok(Reader {
            calls,
            poses,
            events,
            _node: node,
        })
    }

    /// Take every sample that arrived since the last call.
    pub fn drain(&self) -> Result<Drained> {
        let mut out = Drained::default();
        // Events first: every call published before an event read here is
        // in the call buffer already.
        while let Some(s) = iox!(self.events.receive(), "receive an event")? {
            out.events.push(*s.payload());
        }
        while let Some(s) = iox!(self.calls.receive(), "receive a call sample")? {
            out.calls.push(*s.payload());
        }
        while let Some(s) = iox!(self.poses.receive(), "receive a pose sample")? {
            let p = s.payload();
            out.pose_calls.push((p.seq, p.call));
            match &mut out.latest_poses {
                Some(b) => **b = *p,
                None => out.latest_poses = Some(Box::new(*p)),
            }
        }
        Ok(out)
    }
}

fn subscriber<T: std::fmt::Debug + ZeroCopySend + 'static>(
    node: &Node<Ipc>,
    name: &str,
) -> Result<Subscriber<Ipc, T, ()>> {
    let service = iox!(
        node.service_builder(&names::service_name(name)?)
            .publish_subscribe::<T>()
            .open(),
        format!("open the service {name}")
    )?;
    iox!(
        service.subscriber_builder().create(),
        format!("subscribe to {name}")
    )
}
