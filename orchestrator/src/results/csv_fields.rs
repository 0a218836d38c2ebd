//! How the CSV result files spell their fields, and their reader.
//!
//! The `csv` crate writes floats with `ryu` (`1.0`, `1e20`); the files have
//! always held Rust's `Display` (`1`, `100000000000000000000`), which is
//! also the shortest text that parses back to the same f64. The
//! `serialize_with` helpers keep `Display`, so `calls.csv` stays
//! byte-identical; `None` is an empty cell either way. Flags are 0/1.

use anyhow::{Context, Result};
use serde::de::DeserializeOwned;
use serde::{Deserialize, Deserializer, Serializer};
use std::path::Path;

/// An f64 as `Display` writes it.
pub(super) fn display_f64<S: Serializer>(x: &f64, s: S) -> Result<S::Ok, S::Error> {
    s.collect_str(x)
}

/// An optional f64 as `Display` writes it; `None` is an empty cell.
pub(super) fn display_opt_f64<S: Serializer>(x: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
    match x {
        Some(x) => s.collect_str(x),
        None => s.serialize_none(),
    }
}

/// A flag as 0 or 1.
pub(super) fn flag01<S: Serializer>(b: &bool, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_u8(u8::from(*b))
}

/// A flag read from 0 or 1.
pub(super) fn read_flag01<'de, D: Deserializer<'de>>(d: D) -> Result<bool, D::Error> {
    match u8::deserialize(d)? {
        0 => Ok(false),
        1 => Ok(true),
        n => Err(serde::de::Error::custom(format!(
            "{n} is not a flag: accepted 0 or 1"
        ))),
    }
}

/// A CSV writer into `w` that writes no header of its own (the caller
/// writes it once, so a file with no rows still has one).
pub(super) fn writer<W: std::io::Write>(w: W) -> csv::Writer<W> {
    csv::WriterBuilder::new().has_headers(false).from_writer(w)
}

/// Every row of the CSV file `path`, by its header's column names; an
/// error names the file and line.
pub(super) fn read_rows<T: DeserializeOwned>(path: &Path) -> Result<Vec<T>> {
    let file = std::fs::File::open(path).map_err(|e| swarm_ppl_shared::Error::io(path, e))?;
    let mut reader = csv::Reader::from_reader(std::io::BufReader::new(file));
    reader
        .deserialize()
        .enumerate()
        .map(|(k, row)| row.with_context(|| format!("{}: row {}", path.display(), k + 2)))
        .collect()
}

/// The header serde writes for `row` (tests check each file's `HEADER`
/// against it).
#[cfg(test)]
pub(super) fn serde_header<T: serde::Serialize>(row: &T) -> Vec<String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.serialize(row).expect("a row");
    let bytes = w.into_inner().expect("flushed");
    let text = String::from_utf8(bytes).expect("utf-8");
    let first = text.lines().next().expect("a header line");
    first.split(',').map(str::to_string).collect()
}

/// A per-call CSV record: the learning-curve columns every run file starts
/// with (`call,true_return,best_so_far,alpha`), declared once, then the
/// file's own columns. Field order is column order.
macro_rules! curve_record {
    (
        $(#[$meta:meta])*
        pub struct $name:ident {
            $($(#[$field_meta:meta])* pub $field:ident: $ty:ty,)*
        }
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
        pub struct $name {
            /// Expert call number (1-based).
            pub call: usize,
            /// True return of the policy (robots) or BvR (RiverSwim) shown at
            /// this call.
            #[serde(serialize_with = "super::csv_fields::display_f64")]
            pub true_return: f64,
            /// Best true return shown so far.
            #[serde(serialize_with = "super::csv_fields::display_f64")]
            pub best_so_far: f64,
            /// α_t after this call (empty for algorithms without α).
            #[serde(serialize_with = "super::csv_fields::display_opt_f64")]
            pub alpha: Option<f64>,
            $($(#[$field_meta])* pub $field: $ty,)*
        }
    };
}
pub(super) use curve_record;
