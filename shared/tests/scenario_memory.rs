//! A scenario's text is bounded before it is parsed (issue 27): the TOML
//! parser holds the whole document at once, so `limits::SCENARIO_BYTES`
//! and `limits::SCENARIO_TOKENS` are what keep `scenario check` within
//! 200 MB. Each shape below — the costliest per token found — is grown to
//! just under the token bound and parsed under a counting allocator: the
//! heap's peak stays under 180 MB (the process adds its text and ≈ 10 MB);
//! one chunk more is refused before parsing. And a scenario at both count
//! bounds (10 000 walls each with its own thickness, 10 000 boxes, 17-digit
//! coordinates) is within both size bounds.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering::SeqCst};
use std::sync::Mutex;
use swarm_ppl_shared::limits::{self, SCENARIO_BYTES, SCENARIO_TOKENS};
use swarm_ppl_shared::scenario::{parse, tokens, TWO_ROBOT_TOML};

struct Counting;
static NOW: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let now = NOW.fetch_add(layout.size(), SeqCst) + layout.size();
        PEAK.fetch_max(now, SeqCst);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        NOW.fetch_sub(layout.size(), SeqCst);
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// One measurement at a time: the counter is the process's.
static ONE: Mutex<()> = Mutex::new(());

/// Heap bytes at most while one scenario text is parsed.
const PEAK_BOUND: usize = 180 << 20;

/// The heap's peak above its level before, while `text` is parsed, and
/// the parse's error message (None when accepted).
fn peak_of_parse(text: &str) -> (usize, Option<String>) {
    let base = NOW.load(SeqCst);
    PEAK.store(base, SeqCst);
    let result = parse(text, "t.toml");
    let peak = PEAK.load(SeqCst) - base;
    (peak, result.err().map(|e| e.message().to_string()))
}

/// `head`, then `item` repeated (with `{i}` replaced by the repetition's
/// number, so keys differ) as often as [`tokens`] stays within the bound;
/// and the same with one item more.
fn grown(head: &str, item: &str) -> (String, String) {
    let one = |i: usize| item.replace("{i}", &i.to_string());
    // An item's tokens do not depend on its number's digits.
    let per_item = tokens(&format!("{head}{}", one(0))) - tokens(head);
    let mut n = (SCENARIO_TOKENS - tokens(head)) / per_item;
    let mut text: String = head.to_string() + &(0..n).map(one).collect::<String>();
    while tokens(&text) + per_item <= SCENARIO_TOKENS {
        text.push_str(&one(n));
        n += 1;
    }
    let past = format!("{text}{}", one(n));
    (text, past)
}

#[test]
fn the_costliest_shapes_under_the_token_bound_parse_within_the_memory_bound() {
    let _one = ONE.lock().unwrap();
    let head = format!("{TWO_ROBOT_TOML}\n");
    // (name, what precedes the items, one item)
    let shapes = [
        ("escaped strings", "x = [", "\"\\n\","),
        ("integers", "x = [", "1,"),
        ("nested arrays", "x = [", "[[[[[[1]]]]]],"),
        ("one-key inline tables", "x = [", "{a=1},"),
        ("dotted keys in inline tables", "x = [", "{a.b.c.d.e.f=1},"),
        ("one-key array tables", "", "[[x]]\na=1\n"),
        ("dotted headers", "", "[x{i}.a.b.c]\na=1\n"),
        ("dotted keys", "[x]\n", "a{i}.b.c=1\n"),
        ("repeated equals", "", "a{i}.b.c.d = = 1\n"),
        ("newlines", "", "\n"),
    ];
    for (name, open, item) in shapes {
        let (text, past) = grown(&format!("{head}{open}"), item);
        assert!(text.len() <= SCENARIO_BYTES, "{name}: {} bytes", text.len());
        let (peak, err) = peak_of_parse(&text);
        eprintln!("{name}: {} bytes, peak {} MB", text.len(), peak >> 20);
        let err = err.unwrap_or_default();
        assert!(
            !err.contains("SCENARIO_TOKENS"),
            "{name}: within the bound, refused: {err}"
        );
        assert!(
            peak <= PEAK_BOUND,
            "{name}: {} tokens, {} bytes: the parse's peak was {} MB",
            tokens(&text),
            text.len(),
            peak >> 20
        );
        let (peak, err) = peak_of_parse(&past);
        let err = err.unwrap_or_default();
        assert!(
            err.starts_with("t.toml: more than 1200000 TOML tokens")
                && err.contains("limits::SCENARIO_TOKENS"),
            "{name}: {err}"
        );
        assert!(peak < 1 << 20, "{name}: refused after {peak} bytes");
    }
}

#[test]
fn a_scenario_at_both_count_bounds_is_within_the_size_bounds() {
    let _one = ONE.lock().unwrap();
    let mut text = TWO_ROBOT_TOML.to_string();
    // two-robot.toml has 2 walls and 3 boxes of its own.
    let digits =
        |i: usize, k: usize| 10.0 + ((i * 7919 + k * 104_729) % 9973) as f64 / 9973.0 * 200.0;
    for i in 0..limits::arena::WALLS.max - 2 {
        let c: Vec<f64> = (0..4).map(|k| digits(i, k) + 1e-12 * k as f64).collect();
        text.push_str(&format!(
            "\n[[arena.walls]]\nfrom = [{:?}, {:?}]\nto = [{:?}, {:?}]\nthickness = {:?}\n",
            c[0],
            c[1],
            c[2] + 1.234_567_890_123,
            c[3],
            1.0 + c[0] / 1000.0
        ));
    }
    for i in 0..limits::arena::BOXES.max - 3 {
        let (x, y) = (digits(i, 5), digits(i, 6));
        text.push_str(&format!(
            "\n[[arena.boxes]]\nmin = [{x:?}, {y:?}]\nmax = [{:?}, {:?}]\n",
            x + 10.123_456_789_012_34,
            y + 10.987_654_321_098_76
        ));
    }
    assert!(text.len() <= SCENARIO_BYTES, "{} bytes", text.len());
    assert!(tokens(&text) <= SCENARIO_TOKENS, "{} tokens", tokens(&text));
    let (peak, err) = peak_of_parse(&text);
    assert_eq!(err, None);
    assert!(peak <= PEAK_BOUND, "{} MB", peak >> 20);
}
