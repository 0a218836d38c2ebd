//! The baselines of the paper (§4.1).
