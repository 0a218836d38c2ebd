use super::*;
use crate::telemetry::{record_layouts, FieldLayout, RecordLayout};
use std::mem::{align_of, offset_of, size_of};

// layouts.json states these layouts for readers in other languages (every
// run's telemetry.json carries it; examples/python/watch.py builds its
// ctypes from it). Change a record only with that file, docs/TELEMETRY.md
// and a new `/vN` type name.

/// A field's layout as Rust lays it out; its type read off `_get`'s.
fn field<R, T>(name: &str, offset: usize, _get: fn(&R) -> &T) -> FieldLayout {
    // `u64`, `…::Pose` or `[…::Pose; 2048]`: the last path segment, and the
    // length of an array.
    let full = std::any::type_name::<T>();
    let (element, count) = match full.strip_prefix('[').and_then(|s| s.strip_suffix(']')) {
        Some(array) => {
            let (element, n) = array
                .rsplit_once("; ")
                .expect("an array type names its length");
            (element, Some(n.parse().expect("an array length")))
        }
        None => (full, None),
    };
    FieldLayout {
        name: name.to_string(),
        ty: element.rsplit("::").next().unwrap().to_string(),
        count,
        offset,
    }
}

/// The [`RecordLayout`] of record type `$t` with fields `$f…` in memory order.
macro_rules! rust_layout {
    ($t:ident: $($f:ident),+ $(,)?) => {
        RecordLayout {
            name: stringify!($t).to_string(),
            // SAFETY: type_name only returns the attribute's string.
            type_name: unsafe { $t::type_name() }.to_string(),
            size: size_of::<$t>(),
            align: align_of::<$t>(),
            fields: vec![$(field(stringify!($f), offset_of!($t, $f), |r: &$t| &r.$f)),+],
        }
    };
}

#[test]
fn layouts_json_states_the_rust_layouts() {
    let rust = [
        rust_layout!(CallSample: call, true_return, best_so_far, alpha, sigma, bvr_states, pairs,
            fit_objective, robot_steps, wall_seconds, queries, fit_at_pass_limit),
        rust_layout!(Pose: x, y, heading),
        rust_layout!(PoseSample: seq, call, step, robots, lanes, count, reserved, poses),
        rust_layout!(RunEvent: kind, robots, calls, queries, wall_seconds, best_so_far,
            arena_width, lanes, reserved, arena_height),
    ];
    assert_eq!(record_layouts(), rust);
    assert_eq!(rust[2].fields[7].count, Some(MAX_POSES));
}

#[test]
fn layouts_have_no_hidden_gap() {
    // Every byte belongs to a named field (padding is explicit), so a field
    // left out of both the Rust list above and layouts.json shows here.
    let size_of_ty = |ty: &str| match ty {
        "u32" | "f32" => 4,
        "u64" | "f64" => 8,
        record => {
            record_layouts()
                .iter()
                .find(|r| r.name == record)
                .unwrap()
                .size
        }
    };
    for record in record_layouts() {
        let mut end = 0;
        for f in &record.fields {
            assert_eq!(
                f.offset, end,
                "{}.{} does not follow the field before",
                record.name, f.name
            );
            end = f.offset + size_of_ty(&f.ty) * f.count.unwrap_or(1);
        }
        assert_eq!(
            end, record.size,
            "{} has bytes after its last field",
            record.name
        );
    }
}

#[test]
fn type_names_carry_a_version() {
    for record in record_layouts() {
        let (path, version) = record.type_name.rsplit_once("/v").unwrap();
        assert_eq!(path, format!("swarm_ppl::telemetry::{}", record.name));
        assert!(version.parse::<u32>().is_ok(), "{}", record.type_name);
    }
}

#[test]
fn kinds_round_trip() {
    for (k, kind) in (1..).zip(EventKind::ALL) {
        assert_eq!(EventKind::from_u32(k), Some(kind));
    }
    assert_eq!(EventKind::Failed as u32, 5);
    assert_eq!(EventKind::from_u32(0), None);
    assert!(EventKind::Failed.is_final() && !EventKind::CallShown.is_final());
}
