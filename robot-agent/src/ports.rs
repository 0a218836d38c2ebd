//! The agent's iceoryx2 ports. The orchestrator created every service; the
//! agent only opens them. Control ports come first (their payload, bytes,
//! never changes), so an agent of another version can still register and
//! be told so; the hot-path ports are opened once configured.

use anyhow::{anyhow, Context, Result};
use iceoryx2::port::listener::Listener;
use iceoryx2::port::notifier::Notifier;
use iceoryx2::port::publisher::Publisher;
use iceoryx2::port::subscriber::Subscriber;
use iceoryx2::prelude::*;
use iceoryx2::service::port_factory::{event, publish_subscribe};
use swarm_ppl_shared::wire::hot::{MotorBatch, SensorBatch};
use swarm_ppl_shared::wire::ipc as names;

/// Inter-process, single-threaded ports.
pub type Ipc = ipc::Service;

/// First size of a reply buffer; it grows by powers of two.
const INITIAL_REPLY_BYTES: usize = 4096;

/// An iceoryx2 error as "cannot WHAT: {error:?}".
fn cannot<E: std::fmt::Debug>(what: &'static str) -> impl FnOnce(E) -> anyhow::Error {
    move |e| anyhow!("cannot {what}: {e:?}")
}

fn name(s: &str) -> Result<ServiceName> {
    names::service_name(s).map_err(|e| anyhow!("{e}"))
}

/// Requests in, replies and notes out, and the two wake-up events.
#[derive(Debug)]
pub struct ControlPorts {
    /// Requests from the orchestrator.
    pub requests: Subscriber<Ipc, [u8], ()>,
    /// Replies and notes to the orchestrator.
    pub replies: Publisher<Ipc, [u8], ()>,
    /// This agent's wake-up event.
    pub wake: Listener<Ipc>,
    /// The orchestrator's wake-up event.
    pub orchestrator: Notifier<Ipc>,
    _requests: publish_subscribe::PortFactory<Ipc, [u8], ()>,
    _replies: publish_subscribe::PortFactory<Ipc, [u8], ()>,
    _wake: event::PortFactory<Ipc>,
    _orchestrator: event::PortFactory<Ipc>,
}

/// Sensor batches in, motor batches out.
#[derive(Debug)]
pub struct HotPorts {
    /// Sensor batches for this agent.
    pub sensors: Subscriber<Ipc, SensorBatch, ()>,
    /// Motor batches of all agents.
    pub motors: Publisher<Ipc, MotorBatch, ()>,
    _sensors: publish_subscribe::PortFactory<Ipc, SensorBatch, ()>,
    _motors: publish_subscribe::PortFactory<Ipc, MotorBatch, ()>,
}

/// The agent's node in the run's domain.
pub fn node(config: &Config, agent: u32) -> Result<Node<Ipc>> {
    let node_name = NodeName::new(&format!("agent-{agent}")).map_err(|e| anyhow!("{e:?}"))?;
    NodeBuilder::new()
        .name(&node_name)
        .config(config)
        .signal_handling_mode(SignalHandlingMode::Disabled)
        .create::<Ipc>()
        .map_err(cannot("create the agent's iceoryx2 node"))
}

impl ControlPorts {
    /// Open the control services of `agent`.
    pub fn open(node: &Node<Ipc>, agent: usize) -> Result<Self> {
        let open_err =
            |what: &str| format!("cannot open the {what} service (is the orchestrator running?)");
        let requests_svc = node
            .service_builder(&name(&names::requests_service(agent))?)
            .publish_subscribe::<[u8]>()
            .open()
            .map_err(|e| anyhow!("{e:?}"))
            .with_context(|| open_err("requests"))?;
        let replies_svc = node
            .service_builder(&name(names::REPLIES_SERVICE)?)
            .publish_subscribe::<[u8]>()
            .open()
            .map_err(|e| anyhow!("{e:?}"))
            .with_context(|| open_err("replies"))?;
        let wake_svc = node
            .service_builder(&name(&names::agent_wake_service(agent))?)
            .event()
            .open()
            .map_err(|e| anyhow!("{e:?}"))
            .with_context(|| open_err("wake-up"))?;
        let orch_svc = node
            .service_builder(&name(names::ORCHESTRATOR_WAKE_SERVICE)?)
            .event()
            .open()
            .map_err(|e| anyhow!("{e:?}"))
            .with_context(|| open_err("orchestrator wake-up"))?;
        Ok(ControlPorts {
            requests: requests_svc
                .subscriber_builder()
                .create()
                .map_err(cannot("subscribe to requests"))?,
            replies: replies_svc
                .publisher_builder()
                .initial_max_slice_len(INITIAL_REPLY_BYTES)
                .allocation_strategy(AllocationStrategy::PowerOfTwo)
                .create()
                .map_err(cannot("publish replies"))?,
            wake: wake_svc
                .listener_builder()
                .create()
                .map_err(cannot("listen to wake-ups"))?,
            orchestrator: orch_svc
                .notifier_builder()
                .create()
                .map_err(cannot("notify the orchestrator"))?,
            _requests: requests_svc,
            _replies: replies_svc,
            _wake: wake_svc,
            _orchestrator: orch_svc,
        })
    }

    /// Publish one control frame.
    pub fn send(&self, frame: &[u8]) -> Result<()> {
        let sample = self
            .replies
            .loan_slice_uninit(frame.len())
            .map_err(cannot("loan a reply buffer"))?;
        sample
            .write_from_slice(frame)
            .send()
            .map_err(cannot("send a reply"))?;
        Ok(())
    }

    /// Wake the orchestrator if it parked.
    pub fn notify(&self) -> Result<()> {
        self.orchestrator
            .notify()
            .map_err(cannot("notify the orchestrator"))?;
        Ok(())
    }
}

impl HotPorts {
    /// Open the hot-path services of `agent`.
    pub fn open(node: &Node<Ipc>, agent: usize) -> Result<Self> {
        let sensors_svc = node
            .service_builder(&name(&names::sensors_service(agent))?)
            .publish_subscribe::<SensorBatch>()
            .open()
            .map_err(cannot("open the sensors service"))?;
        let motors_svc = node
            .service_builder(&name(names::MOTORS_SERVICE)?)
            .publish_subscribe::<MotorBatch>()
            .open()
            .map_err(cannot("open the motors service"))?;
        let sensors = sensors_svc.subscriber_builder().create();
        let motors = motors_svc.publisher_builder().create();
        Ok(HotPorts {
            sensors: sensors.map_err(cannot("subscribe to sensors"))?,
            motors: motors.map_err(cannot("publish motors"))?,
            _sensors: sensors_svc,
            _motors: motors_svc,
        })
    }
}
