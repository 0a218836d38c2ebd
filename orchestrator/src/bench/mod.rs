//! What `swarm-ppl bench` measures, above the parts it measures: each
//! transport through the production step loop ([`transports`]). It drives
//! the demonstrator over the transports, so it sits above both rather than
//! inside `transport/`, which the demonstrator imports.

pub mod transports;
