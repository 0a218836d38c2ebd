//! Lists of a scenario bounded while they are deserialised: a list keeps
//! at most its bound's worth of items; past it the rest are only counted
//! (`IgnoredAny`, nothing allocated) and the list is refused with the count
//! and the bound, as the validator would say it, after the list's dotted
//! path, which `parse` finds in the text as it does for the validator's
//! errors (`maze.toml:23:1: arena.walls: 10001 is out of range: accepted
//! 0..=10000 walls`).
//!
//! What the TOML parser itself holds is bounded by the file's size
//! ([`crate::limits::SCENARIO_BYTES`], checked before parsing).

use crate::limits::{self, Count};
use crate::policy::SENSORS;
use serde::de::{Deserialize, Deserializer, Error, IgnoredAny, SeqAccess, Visitor};
use std::fmt;
use std::marker::PhantomData;

/// The lists bounded here, by their dotted paths: a refusal's message
/// starts with its list's path and ": " ([`split`]).
const LISTS: [&str; 4] = [WALLS, BOXES, HEADINGS, POSES];
const WALLS: &str = "arena.walls";
const BOXES: &str = "arena.boxes";
const HEADINGS: &str = "robot.ir.headings_deg";
const POSES: &str = "starts.poses";

/// A refusal of this module (from serde's error `message`), as the list's
/// path and what is wrong.
pub(super) fn split(message: &str) -> Option<(&'static str, &str)> {
    LISTS.iter().find_map(|&path| {
        let rest = message.strip_prefix(path)?.strip_prefix(": ")?;
        Some((path, rest))
    })
}

/// A list at `path` of at most `max` items; `refuse(n)` says why `n` are
/// too many.
struct Bounded<T> {
    path: &'static str,
    max: usize,
    refuse: fn(usize) -> String,
    item: PhantomData<T>,
}

impl<'de, T: Deserialize<'de>> Visitor<'de> for Bounded<T> {
    type Value = Vec<T>;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "an array of at most {} items", self.max)
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Vec<T>, A::Error> {
        let hint = seq.size_hint().unwrap_or(0).min(self.max);
        let mut items = Vec::with_capacity(hint);
        while items.len() < self.max {
            match seq.next_element()? {
                Some(item) => items.push(item),
                None => return Ok(items),
            }
        }
        let mut n = items.len();
        while seq.next_element::<IgnoredAny>()?.is_some() {
            n += 1;
        }
        if n > self.max {
            return Err(A::Error::custom(format!(
                "{}: {}",
                self.path,
                (self.refuse)(n)
            )));
        }
        Ok(items)
    }
}

fn bounded<'de, D: Deserializer<'de>, T: Deserialize<'de>>(
    d: D,
    path: &'static str,
    max: usize,
    refuse: fn(usize) -> String,
) -> Result<Vec<T>, D::Error> {
    d.deserialize_seq(Bounded {
        path,
        max,
        refuse,
        item: PhantomData,
    })
}

/// The validator's message for a count past `bound`.
fn past(bound: Count, n: usize) -> String {
    bound.check(n).expect_err("called past the bound")
}

/// `arena.walls`, at most [`limits::arena::WALLS`].
pub(super) fn walls<'de, D, T>(d: D) -> Result<Vec<T>, D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de>,
{
    bounded(d, WALLS, limits::arena::WALLS.max, |n| {
        past(limits::arena::WALLS, n)
    })
}

/// `arena.boxes`, at most [`limits::arena::BOXES`].
pub(super) fn boxes<'de, D, T>(d: D) -> Result<Vec<T>, D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de>,
{
    bounded(d, BOXES, limits::arena::BOXES.max, |n| {
        past(limits::arena::BOXES, n)
    })
}

/// The message for `n` IR headings where the policy has [`SENSORS`] inputs
/// (the validator's too).
pub(super) fn headings_message(n: usize) -> String {
    format!("has {n} headings: accepted exactly {SENSORS} (the policy has {SENSORS} inputs)")
}

/// `robot.ir.headings_deg`, at most [`SENSORS`] (exactly as many is the
/// validator's check).
pub(super) fn headings<'de, D, T>(d: D) -> Result<Vec<T>, D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de>,
{
    bounded(d, HEADINGS, SENSORS, headings_message)
}

/// `starts.poses`, at most one per robot of the largest swarm,
/// [`limits::ROBOTS`] (one per robot of this scenario is the validator's
/// check).
pub(super) fn poses<'de, D, T>(d: D) -> Result<Vec<T>, D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de>,
{
    bounded(d, POSES, limits::ROBOTS.max, |n| {
        format!(
            "has {n} poses: accepted at most {} (one (x, y, heading) per robot)",
            limits::ROBOTS.max
        )
    })
}
