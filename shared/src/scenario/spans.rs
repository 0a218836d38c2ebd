//! Source spans of a scenario's TOML: the dotted path of the field at a
//! byte offset (for serde's errors, which give an offset) and the span of a
//! dotted path (for the validator's errors, which give a path).

use std::ops::Range;
use toml::de::{DeTable, DeValue};
use toml::Spanned;

/// 1-based line and column (in characters) of byte `offset` in `text`.
pub(super) fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = &text[..floor_char_boundary(text, offset)];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

fn floor_char_boundary(text: &str, mut i: usize) -> usize {
    while !text.is_char_boundary(i) {
        i -= 1;
    }
    i
}

pub(super) fn join(path: &str, key: &str) -> String {
    if path.is_empty() {
        key.to_string()
    } else {
        format!("{path}.{key}")
    }
}

fn contains(span: &Range<usize>, pos: usize) -> bool {
    span.start <= pos && pos < span.end.max(span.start + 1)
}

/// The dotted path of the innermost key or value whose span holds `pos`.
pub(super) fn path_at(table: &DeTable<'_>, pos: usize) -> String {
    let mut path = String::new();
    descend_table(table, pos, &mut path);
    path
}

fn descend_table(table: &DeTable<'_>, pos: usize, path: &mut String) -> bool {
    for (key, value) in table.iter() {
        if contains(&key.span(), pos) {
            *path = join(path, key.get_ref());
            return true;
        }
        if contains(&value.span(), pos) || spans_inside(value, pos) {
            *path = join(path, key.get_ref());
            descend_value(value, pos, path);
            return true;
        }
    }
    false
}

fn descend_value(value: &Spanned<DeValue<'_>>, pos: usize, path: &mut String) {
    match value.get_ref() {
        DeValue::Table(t) => {
            descend_table(t, pos, path);
        }
        DeValue::Array(items) => {
            for (i, item) in items.iter().enumerate() {
                if contains(&item.span(), pos) || spans_inside(item, pos) {
                    path.push_str(&format!("[{i}]"));
                    descend_value(item, pos, path);
                    return;
                }
            }
        }
        _ => {}
    }
}

/// True when some key or value nested in `value` holds `pos` (a `[table]`'s
/// own span is its header, not its body).
fn spans_inside(value: &Spanned<DeValue<'_>>, pos: usize) -> bool {
    match value.get_ref() {
        DeValue::Table(t) => t.iter().any(|(k, v)| {
            contains(&k.span(), pos) || contains(&v.span(), pos) || spans_inside(v, pos)
        }),
        DeValue::Array(items) => items
            .iter()
            .any(|v| contains(&v.span(), pos) || spans_inside(v, pos)),
        _ => false,
    }
}

pub(super) fn lookup<'a, 'i>(
    table: &'a DeTable<'i>,
    keys: &[&str],
) -> Option<&'a Spanned<DeValue<'i>>> {
    let (first, rest) = keys.split_first()?;
    let (_, value) = table.iter().find(|(k, _)| k.get_ref() == first)?;
    if rest.is_empty() {
        return Some(value);
    }
    match value.get_ref() {
        DeValue::Table(t) => lookup(t, rest),
        _ => None,
    }
}

/// The span of the value at dotted `path` (`a.b[2].c`, `a[1][2]`), or of its
/// nearest existing ancestor.
pub(super) fn locate(table: &DeTable<'_>, path: &str) -> Option<Range<usize>> {
    let mut current: Option<&Spanned<DeValue<'_>>> = None;
    let mut best = None;
    for part in path.split('.') {
        let (key, indices) = match part.find('[') {
            Some(i) => (&part[..i], &part[i..]),
            None => (part, ""),
        };
        let t = match current.map(|v| v.get_ref()) {
            None => table,
            Some(DeValue::Table(t)) => t,
            _ => return best,
        };
        let (k, v) = t.iter().find(|(k, _)| k.get_ref() == key)?;
        best = Some(if v.span().is_empty() {
            k.span()
        } else {
            v.span()
        });
        current = Some(v);
        for idx in indices
            .split(['[', ']'])
            .filter(|s| !s.is_empty())
            .filter_map(|s| s.parse::<usize>().ok())
        {
            match current.map(|v| v.get_ref()) {
                Some(DeValue::Array(items)) if idx < items.len() => {
                    current = Some(&items[idx]);
                    best = Some(items[idx].span());
                }
                _ => return best,
            }
        }
    }
    best
}
