//! A scenario's text bounded before it is parsed. The TOML parser holds
//! the whole document at once — its tokens, its events and its tree, up to
//! ≈ 220 bytes per token (measured: an array of one-key inline tables) —
//! before any field can be checked, so the text is refused first when it
//! has more bytes than [`SCENARIO_BYTES`] (a file: before it is read
//! whole) or more tokens than [`SCENARIO_TOKENS`] (counted by the TOML
//! lexer, which allocates nothing).

use super::spans::line_col;
use crate::limits::{SCENARIO_BYTES, SCENARIO_TOKENS};
use crate::{Error, Result};
use std::io::Read;
use std::path::Path;

/// The text of the scenario file at `path`. Refused, naming the file, when
/// it is larger than [`SCENARIO_BYTES`] (at most that many bytes and one
/// more are read) or is not UTF-8 (naming the byte offset, line and column
/// of the first invalid byte).
pub fn read(path: impl AsRef<Path>) -> Result<String> {
    let path = path.as_ref();
    let origin = path.display().to_string();
    let file = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
    let size = file
        .metadata()
        .ok()
        .filter(|m| m.is_file())
        .map(|m| m.len());
    if let Some(size) = size.filter(|&n| n > SCENARIO_BYTES as u64) {
        return Err(too_large(&origin, &format!("{size} bytes")));
    }
    let mut bytes = Vec::with_capacity(size.unwrap_or(0) as usize);
    file.take(SCENARIO_BYTES as u64 + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| Error::io(path, e))?;
    if bytes.len() > SCENARIO_BYTES {
        // It grew while read, or is no regular file (a pipe).
        return Err(too_large(
            &origin,
            &format!("more than {SCENARIO_BYTES} bytes"),
        ));
    }
    String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        let bytes = e.as_bytes();
        let valid = std::str::from_utf8(&bytes[..at]).expect("valid up to `at`");
        let (line, col) = line_col(valid, at);
        Error::input(format!(
            "{origin}:{line}:{col}: not UTF-8 text: the byte at offset {at} (0x{:02x}) is not \
             valid UTF-8",
            bytes[at]
        ))
        .with_hint("a scenario is a TOML file in UTF-8; see docs/SCENARIOS.md")
    })
}

/// `Ok` when scenario `text` (from `origin`) is within [`SCENARIO_BYTES`]
/// and [`SCENARIO_TOKENS`].
pub(super) fn check(text: &str, origin: &str) -> Result<()> {
    if text.len() > SCENARIO_BYTES {
        return Err(too_large(origin, &format!("{} bytes", text.len())));
    }
    if tokens_up_to(text, SCENARIO_TOKENS) > SCENARIO_TOKENS {
        return Err(Error::input(format!(
            "{origin}: more than {SCENARIO_TOKENS} TOML tokens are too many for a scenario: \
             accepted at most {SCENARIO_TOKENS} (limits::SCENARIO_TOKENS; a token that may \
             open a table counts {TABLE_TOKENS})"
        ))
        .with_hint(HINT));
    }
    Ok(())
}

/// What a token that may open a table (`{`, a `.` in a dotted key) counts
/// towards [`SCENARIO_TOKENS`]: a table holding a key costs the parser
/// ≈ 1.5 KB, about eight times the most another token does.
pub(super) const TABLE_TOKENS: usize = 8;

/// What a header's `[` counts: it opens one table (its key's dots count
/// as [`TABLE_TOKENS`]), with at least 4 more tokens before its first key.
const HEADER_TOKENS: usize = 4;

/// What an array's `[` counts: it allocates the array.
const ARRAY_TOKENS: usize = 2;

/// What scenario `text` counts towards [`SCENARIO_TOKENS`]: its TOML
/// tokens (keys, values, punctuation, runs of blanks, comments), each
/// `{` and `.` of a dotted key counted `TABLE_TOKENS` times, a header's
/// `[` `HEADER_TOKENS` times and an array's `ARRAY_TOKENS` times. The
/// lexer allocates nothing.
pub fn tokens(text: &str) -> usize {
    tokens_up_to(text, usize::MAX)
}

/// [`tokens`], counted only up to just past `limit`. Which tokens open
/// tables is judged by a key's position, never less often than the parser
/// opens them.
fn tokens_up_to(text: &str, limit: usize) -> usize {
    use toml_parser::lexer::TokenKind as K;
    // What is open: `[` an array, `{` an inline table, `h` a header.
    let mut open: Vec<u8> = Vec::new();
    // (At most one byte per byte of text.)
    let (mut key, mut prev, mut cost) = (true, K::Newline, 0usize);
    for token in toml_parser::Source::new(text).lex() {
        let kind = token.kind();
        let mut weight = 1;
        match kind {
            K::Newline if open.is_empty() => key = true,
            K::LeftSquareBracket if open.is_empty() && key => {
                weight = HEADER_TOKENS;
                open.push(b'h');
            }
            K::LeftSquareBracket if open.last() == Some(&b'h') && prev == K::LeftSquareBracket => {
                open.push(b'h')
            }
            K::LeftSquareBracket => {
                weight = ARRAY_TOKENS;
                open.push(b'[');
                key = false;
            }
            K::RightSquareBracket | K::RightCurlyBracket => {
                if open.pop() == Some(b'h') && open.last() != Some(&b'h') {
                    key = false;
                }
                if kind == K::RightCurlyBracket {
                    key = false;
                }
            }
            K::LeftCurlyBracket => {
                weight = TABLE_TOKENS;
                open.push(b'{');
                key = true;
            }
            K::Comma if open.last() == Some(&b'{') => key = true,
            K::Equals => key = false,
            K::Dot if key => weight = TABLE_TOKENS,
            _ => {}
        }
        if !matches!(kind, K::Whitespace | K::Comment) {
            prev = kind;
        }
        cost += weight;
        if cost > limit {
            break;
        }
    }
    cost
}

const HINT: &str = "a scenario with as many walls and boxes as the limits accept is a few MB \
                    and well within both bounds; is this the scenario file?";

/// A scenario of `size` from `origin`, past [`SCENARIO_BYTES`].
fn too_large(origin: &str, size: &str) -> Error {
    Error::input(format!(
        "{origin}: {size} is too large for a scenario: accepted at most {SCENARIO_BYTES} bytes \
         ({} MiB, limits::SCENARIO_BYTES)",
        SCENARIO_BYTES >> 20
    ))
    .with_hint(HINT)
}
