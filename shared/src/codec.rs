//! The one encode/decode seam for variable-size messages (bincode 2).
