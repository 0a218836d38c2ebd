//! The records' C layouts as data, for readers in other languages.
//!
//! `layouts.json` beside this file is the one machine-readable statement of
//! every record's type name, size, alignment and field offsets; the Rust
//! types are checked against it (`records/tests.rs`), and every run's
//! `telemetry.json` carries it, so a reader in Python or C builds its
//! structures from the run it reads instead of mirroring them by hand
//! (examples/python/watch.py does).

use serde::{Deserialize, Serialize};
use std::sync::OnceLock;

/// One record's layout.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct RecordLayout {
    /// The Rust type's name, e.g. `CallSample`.
    pub name: String,
    /// Its iceoryx2 type name (with its `/vN` version).
    pub type_name: String,
    /// Size in bytes.
    pub size: usize,
    /// Alignment in bytes.
    pub align: usize,
    /// The fields in memory order.
    pub fields: Vec<FieldLayout>,
}

/// One field of a [`RecordLayout`].
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct FieldLayout {
    /// The field's name.
    pub name: String,
    /// `u32`, `u64`, `f32`, `f64`, or the name of a record listed before.
    #[serde(rename = "type")]
    pub ty: String,
    /// Elements when the field is an array of `ty` (absent: one).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub count: Option<usize>,
    /// Offset from the record's start, in bytes.
    pub offset: usize,
}

#[derive(Deserialize)]
struct LayoutsFile {
    records: Vec<RecordLayout>,
}

/// Every telemetry record's layout, a record listed before any record that
/// holds it.
pub fn record_layouts() -> &'static [RecordLayout] {
    static LAYOUTS: OnceLock<Vec<RecordLayout>> = OnceLock::new();
    LAYOUTS.get_or_init(|| {
        // Compiled in and checked by the layout tests: it cannot fail at
        // run time unless those tests fail first.
        let file: LayoutsFile = serde_json::from_str(include_str!("layouts.json"))
            .expect("layouts.json is valid (checked by records/tests.rs)");
        file.records
    })
}
