//! The TOML scenario schema.
