//! The PPL loop.
