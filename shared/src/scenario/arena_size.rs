//! The arena's extent (DESIGN §1): `[0, width] × [0, height]` cm. A
//! scenario file gives a number for a square (`size = 253.0`) or a pair
//! for a rectangle (`size = [380.0, 172.0]`, DESIGN §12's medium maze).
//!
//! A square is written back as a number: run.json's `parameters`,
//! sweep.json's scenario and `scenario check` read exactly as they did
//! before rectangles existed, and a record an older binary made (a number)
//! parses to the same value a pair of equal sides does, so comparing parsed
//! scenarios never sees a difference between the two spellings.

use serde::de::{self, SeqAccess, Visitor};
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::fmt;

/// Width (along x) and height (along y) of the arena, cm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArenaSize {
    /// Extent along x, cm.
    pub width: f64,
    /// Extent along y, cm.
    pub height: f64,
}

impl ArenaSize {
    /// A square arena of side `side`.
    pub const fn square(side: f64) -> ArenaSize {
        ArenaSize {
            width: side,
            height: side,
        }
    }

    /// A `width` × `height` arena.
    pub const fn new(width: f64, height: f64) -> ArenaSize {
        ArenaSize { width, height }
    }

    /// Whether both sides are equal (written as one number). A side read
    /// as one number is a square even when it is NaN (which the validator
    /// then refuses as `arena.size`).
    pub fn is_square(&self) -> bool {
        self.width == self.height || self.width.to_bits() == self.height.to_bits()
    }

    /// The shorter side.
    pub fn shorter(&self) -> f64 {
        self.width.min(self.height)
    }

    /// The longer side.
    pub fn longer(&self) -> f64 {
        self.width.max(self.height)
    }

    /// Whether `p` lies strictly inside `(0, width) × (0, height)`.
    pub fn strictly_contains(&self, p: (f64, f64)) -> bool {
        p.0 > 0.0 && p.1 > 0.0 && p.0 < self.width && p.1 < self.height
    }
}

impl fmt::Display for ArenaSize {
    /// `253` for a square, `380 × 172` for a rectangle (cm).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.is_square() {
            write!(f, "{}", self.width)
        } else {
            write!(f, "{} × {}", self.width, self.height)
        }
    }
}

impl Serialize for ArenaSize {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        if self.is_square() {
            s.serialize_f64(self.width)
        } else {
            [self.width, self.height].serialize(s)
        }
    }
}

impl<'de> Deserialize<'de> for ArenaSize {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<ArenaSize, D::Error> {
        d.deserialize_any(SizeVisitor)
    }
}

/// A number (a square's side) or a sequence of exactly two numbers.
struct SizeVisitor;

impl<'de> Visitor<'de> for SizeVisitor {
    type Value = ArenaSize;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a side in cm (a square) or [width, height] in cm (a rectangle)")
    }

    fn visit_f64<E: de::Error>(self, v: f64) -> Result<ArenaSize, E> {
        Ok(ArenaSize::square(v))
    }

    fn visit_i64<E: de::Error>(self, v: i64) -> Result<ArenaSize, E> {
        Ok(ArenaSize::square(v as f64))
    }

    fn visit_u64<E: de::Error>(self, v: u64) -> Result<ArenaSize, E> {
        Ok(ArenaSize::square(v as f64))
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<ArenaSize, A::Error> {
        let width: f64 = seq
            .next_element()?
            .ok_or_else(|| de::Error::invalid_length(0, &self))?;
        let height: f64 = seq
            .next_element()?
            .ok_or_else(|| de::Error::invalid_length(1, &self))?;
        let mut extra = 2;
        while seq.next_element::<de::IgnoredAny>()?.is_some() {
            extra += 1;
        }
        if extra > 2 {
            return Err(de::Error::invalid_length(extra, &self));
        }
        Ok(ArenaSize::new(width, height))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, Deserialize, Serialize, PartialEq)]
    struct T {
        size: ArenaSize,
    }

    fn toml(text: &str) -> Result<ArenaSize, String> {
        toml::from_str::<T>(text)
            .map(|t| t.size)
            .map_err(|e| e.message().to_string())
    }

    #[test]
    fn a_number_is_a_square_and_a_pair_a_rectangle() {
        assert_eq!(toml("size = 253.0"), Ok(ArenaSize::square(253.0)));
        assert_eq!(toml("size = 253"), Ok(ArenaSize::square(253.0)));
        assert_eq!(
            toml("size = [380.0, 172.0]"),
            Ok(ArenaSize::new(380.0, 172.0))
        );
        assert_eq!(toml("size = [380, 172]"), Ok(ArenaSize::new(380.0, 172.0)));
        // Both spellings of a square are one value.
        assert_eq!(toml("size = 253.0"), toml("size = [253.0, 253.0]"));
    }

    #[test]
    fn a_square_is_written_as_a_number() {
        let json = |s: ArenaSize| serde_json::to_string(&T { size: s }).unwrap();
        assert_eq!(json(ArenaSize::square(253.0)), r#"{"size":253.0}"#);
        assert_eq!(
            json(ArenaSize::new(380.0, 172.0)),
            r#"{"size":[380.0,172.0]}"#
        );
        // What an older binary wrote reads back as the same square.
        let old: T = serde_json::from_str(r#"{"size":253.0}"#).unwrap();
        let pair: T = serde_json::from_str(r#"{"size":[253.0,253.0]}"#).unwrap();
        assert_eq!(old, pair);
        assert_eq!(json(pair.size), r#"{"size":253.0}"#);
    }

    #[test]
    fn other_shapes_are_refused_saying_what_is_accepted() {
        for bad in [
            "size = [380.0]",
            "size = [1.0, 2.0, 3.0]",
            "size = \"big\"",
            "size = []",
        ] {
            let m = toml(bad).unwrap_err();
            assert!(m.contains("[width, height]"), "{bad}: {m}");
        }
    }
}
