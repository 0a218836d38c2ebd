//! The orchestrator's iceoryx2 node, services and ports. The orchestrator
//! creates every service, with limits set from N (DESIGN §10); agents only
//! open them.

use iceoryx2::port::listener::Listener;
use iceoryx2::port::notifier::Notifier;
use iceoryx2::port::publisher::Publisher;
use iceoryx2::port::subscriber::Subscriber;
use iceoryx2::prelude::*;
use iceoryx2::service::builder::publish_subscribe as ps_builder;
use iceoryx2::service::port_factory::{event, publish_subscribe};
use swarm_ppl_shared::wire::hot::{MotorBatch, SensorBatch};
use swarm_ppl_shared::wire::ipc as names;
use swarm_ppl_shared::wire::to_agent::ToAgent;
use swarm_ppl_shared::wire::{encode_frame, Envelope};
use swarm_ppl_shared::Result;

pub use crate::world::groups::MAX_LANE_GROUPS;

/// The iceoryx2 service flavour: inter-process, single-threaded ports.
pub type Ipc = ipc::Service;

/// Buffer of a hot-path subscriber: DESIGN §10 "subscriber_max_buffer_size
/// ≥ groups + 1 on both sides (the default 2 silently overwrote in-flight
/// samples in the prototype)".
pub const HOT_BUFFER: usize = MAX_LANE_GROUPS + 1;

/// Buffer of the orchestrator's control subscriber, per agent: one reply
/// plus the notes (parked, heartbeats) an idle agent sends meanwhile.
pub const REPLY_BUFFER: usize = 64;

/// Buffer of an agent's request subscriber (one request at a time).
pub const REQUEST_BUFFER: usize = 8;

/// Ports a killed agent may still hold until its node is cleaned up; the
/// limits leave room for them so its successor can connect at once.
pub const SPARE_PORTS: usize = 2;

/// First size of a control message buffer; it grows by powers of two.
const INITIAL_CONTROL_BYTES: usize = 4096;

/// One agent's downstream ports.
#[derive(Debug)]
pub struct Downstream {
    sensors: Publisher<Ipc, SensorBatch, ()>,
    requests: Publisher<Ipc, [u8], ()>,
    wake: Notifier<Ipc>,
    sensors_service: publish_subscribe::PortFactory<Ipc, SensorBatch, ()>,
    requests_service: publish_subscribe::PortFactory<Ipc, [u8], ()>,
    wake_service: event::PortFactory<Ipc>,
}

/// Everything the orchestrator holds in iceoryx2.
#[derive(Debug)]
pub struct Link {
    /// Motor batches of all agents.
    pub motors: Subscriber<Ipc, MotorBatch, ()>,
    /// Control replies and notes of all agents.
    pub replies: Subscriber<Ipc, [u8], ()>,
    /// The orchestrator's wake-up event.
    pub wake: Listener<Ipc>,
    down: Vec<Downstream>,
    motors_service: publish_subscribe::PortFactory<Ipc, MotorBatch, ()>,
    _replies_service: publish_subscribe::PortFactory<Ipc, [u8], ()>,
    _wake_service: event::PortFactory<Ipc>,
    scratch: Vec<u8>,
    _node: Node<Ipc>,
}

pub(crate) use crate::iox::iox;

impl Link {
    /// Create the node and every service of a run of `agents` agents.
    pub fn create(config: &Config, agents: usize) -> Result<Self> {
        let node = iox!(
            NodeBuilder::new()
                .name(&iox!(NodeName::new("swarm-ppl"), "name the node")?)
                .config(config)
                .signal_handling_mode(SignalHandlingMode::Disabled)
                .create::<Ipc>(),
            "create the orchestrator's node"
        )?;
        let publishers = agents + SPARE_PORTS;
        let nodes = agents + 1 + SPARE_PORTS;
        let motors_service = iox!(
            pub_sub(
                node.service_builder(&names::service_name(names::MOTORS_SERVICE)?)
                    .publish_subscribe::<MotorBatch>(),
                (publishers, nodes),
                HOT_BUFFER
            )
            .create(),
            "create the motors service"
        )?;
        let replies_service = iox!(
            pub_sub(
                node.service_builder(&names::service_name(names::REPLIES_SERVICE)?)
                    .publish_subscribe::<[u8]>(),
                (publishers, nodes),
                REPLY_BUFFER
            )
            .create(),
            "create the replies service"
        )?;
        let wake_service = iox!(
            node.service_builder(&names::service_name(names::ORCHESTRATOR_WAKE_SERVICE)?)
                .event()
                .max_notifiers(publishers)
                .max_listeners(1 + SPARE_PORTS)
                .max_nodes(nodes)
                .create(),
            "create the orchestrator's wake-up event"
        )?;
        let motors = motors_service.subscriber_builder().create();
        let replies = replies_service.subscriber_builder().create();
        let wake = wake_service.listener_builder().create();
        let (motors, replies, wake) = (
            iox!(motors, "subscribe to motors")?,
            iox!(replies, "subscribe to replies")?,
            iox!(wake, "listen to wake-ups")?,
        );
        let down = (0..agents)
            .map(|a| Downstream::create(&node, a))
            .collect::<Result<Vec<_>>>()?;
        Ok(Link {
            motors,
            replies,
            wake,
            down,
            motors_service,
            _replies_service: replies_service,
            _wake_service: wake_service,
            scratch: Vec::with_capacity(INITIAL_CONTROL_BYTES),
            _node: node,
        })
    }

    /// Frame and publish a control request to its agent, then wake it.
    pub fn send_request(&mut self, envelope: &Envelope<ToAgent>) -> Result<()> {
        let agent = envelope.agent as usize;
        encode_frame(envelope, &mut self.scratch)?;
        let d = &self.down[agent];
        let what = || format!("send {} to agent {agent}", envelope.body.name());
        let sample = iox!(d.requests.loan_slice_uninit(self.scratch.len()), what())?;
        iox!(sample.write_from_slice(&self.scratch).send(), what())?;
        self.notify(agent)
    }

    /// Publish a sensor batch to `batch.agent`.
    pub fn send_sensors(&self, batch: &SensorBatch) -> Result<()> {
        let agent = batch.agent as usize;
        let d = &self.down[agent];
        let what = || format!("send sensors to agent {agent}");
        let sample = iox!(d.sensors.loan_uninit(), what())?;
        iox!(sample.write_payload(*batch).send(), what())?;
        Ok(())
    }

    /// Wake agent `agent` if it is parked on its event.
    pub fn notify(&self, agent: usize) -> Result<()> {
        iox!(
            self.down[agent].wake.notify(),
            format!("wake agent {agent}")
        )?;
        Ok(())
    }

    /// Whether agent `agent`'s ports are connected (the handshake of DESIGN
    /// §10: a sample published before its subscriber exists is lost).
    pub fn agent_connected(&self, agent: usize) -> bool {
        let d = &self.down[agent];
        d.sensors_service.dynamic_config().number_of_subscribers() >= 1
            && d.requests_service.dynamic_config().number_of_subscribers() >= 1
            && d.wake_service.dynamic_config().number_of_listeners() >= 1
            && self.motors_service.dynamic_config().number_of_publishers() >= 1
    }
}

/// The settings every publish-subscribe service of a run has: `publishers`
/// publishers, one subscriber plus spares (a restarted agent's), `nodes`
/// nodes, buffers of `buffer` samples, no history.
fn pub_sub<P: std::fmt::Debug + IceoryxSend + ?Sized>(
    builder: ps_builder::Builder<P, (), Ipc>,
    (publishers, nodes): (usize, usize),
    buffer: usize,
) -> ps_builder::Builder<P, (), Ipc> {
    builder
        .max_publishers(publishers)
        .max_subscribers(1 + SPARE_PORTS)
        .max_nodes(nodes)
        .subscriber_max_buffer_size(buffer)
        .history_size(0)
}

/// Publishers and nodes of a service from the orchestrator to one agent.
const TO_ONE_AGENT: (usize, usize) = (1, 2 + SPARE_PORTS);

impl Downstream {
    fn create(node: &Node<Ipc>, agent: usize) -> Result<Self> {
        let sensors_service = iox!(
            pub_sub(
                node.service_builder(&names::service_name(&names::sensors_service(agent))?)
                    .publish_subscribe::<SensorBatch>(),
                TO_ONE_AGENT,
                HOT_BUFFER
            )
            .create(),
            format!("create the sensors service of agent {agent}")
        )?;
        let requests_service = iox!(
            pub_sub(
                node.service_builder(&names::service_name(&names::requests_service(agent))?)
                    .publish_subscribe::<[u8]>(),
                TO_ONE_AGENT,
                REQUEST_BUFFER
            )
            .create(),
            format!("create the requests service of agent {agent}")
        )?;
        let wake_service = iox!(
            node.service_builder(&names::service_name(&names::agent_wake_service(agent))?)
                .event()
                .max_notifiers(1 + SPARE_PORTS)
                .max_listeners(1 + SPARE_PORTS)
                .max_nodes(2 + SPARE_PORTS)
                .create(),
            format!("create the wake-up event of agent {agent}")
        )?;
        let sensors = sensors_service.publisher_builder().create();
        let requests = requests_service
            .publisher_builder()
            .initial_max_slice_len(INITIAL_CONTROL_BYTES)
            .allocation_strategy(AllocationStrategy::PowerOfTwo)
            .create();
        let wake = wake_service.notifier_builder().create();
        Ok(Downstream {
            sensors: iox!(sensors, format!("publish sensors to agent {agent}"))?,
            requests: iox!(requests, format!("publish requests to agent {agent}"))?,
            wake: iox!(wake, format!("notify agent {agent}"))?,
            sensors_service,
            requests_service,
            wake_service,
        })
    }
}
