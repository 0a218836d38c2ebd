//! The RiverSwim problems (SPEC §7, §8).
