//! A bounded fuzz run over mutated system files: no input may panic, overflow the stack or
//! hang sam's checks; every refusal must be a short message naming the file.
//!
//! Seeds: every shipped example (`examples/*.toml`) and the committed corpus
//! `tests/fuzz_corpus/*.toml` (inputs that once broke sam). Each case applies one to three
//! mutations drawn from a fixed pseudo-random sequence (so a failure reproduces: the
//! message gives the case number), then loads the text with [`System::from_toml_str`]; an
//! accepted system is also built into both engines and its right-hand side evaluated.
//! The run stops after [`BUDGET`] or [`MAX_CASES`], whichever comes first; set
//! `SAM_FUZZ_CASES` to run longer by hand.

use sam::engine::Engine;
use sam::exact::ExactModel;
use sam::linear::LinearModel;
use sam::model::System;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// Wall-clock budget of the run in the test suite.
const BUDGET: Duration = Duration::from_secs(4);
/// Case limit of the run in the test suite.
const MAX_CASES: u64 = 20_000;
/// Cases always run, whatever the budget: on a slow or loaded machine the run takes longer
/// instead of failing (at load 8, 155 cases fitted in the budget).
const MIN_CASES: u64 = 200;

/// xorshift64*: a small, fixed pseudo-random sequence (no dependency, reproducible).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
    fn pick<'a>(&mut self, items: &'a [&'a str]) -> &'a str {
        items[self.below(items.len())]
    }
}

/// Values that have broken parsers and checks before.
const NUMBERS: &[&str] = &[
    "0",
    "-0.0",
    "-1",
    "1e308",
    "-1e308",
    "1e-320",
    "nan",
    "inf",
    "-inf",
    "5e16",
    "-10000",
    "1e-20",
    "1e12",
    "99999999999999999999",
    "2.5",
    "3",
    "\"1/0\"",
    "\"-0\"",
    "[]",
    "{}",
    "true",
    "\"\"",
];

const EXPRESSIONS: &[&str] = &[
    "x/0",
    "ln(x)",
    "sqrt(abs(x))",
    "sigma/x",
    "1e400",
    "x^x",
    "x^-1",
    "atan2(x)",
    "atan2(x, 0)",
    "(((x)))",
    "-(-(-x))",
    "x +",
    "pi(",
    "sin",
    "a b",
    "x_dot",
    "x*x_dot",
    "2^1e9",
    "exp(1e3*x)",
    "acos(2)",
    "0/0",
    "m_W*x",
    "undefined_name",
    "x,",
    ")",
    "",
    "1e-400*x",
    "x^0.5",
    "tan(pi/2 + x)",
];

const FRAGMENTS: &[&str] = &[
    "[",
    "]",
    "{",
    "}",
    "=",
    "\"",
    ",",
    ".",
    "#",
    "-",
    "+",
    "*",
    "(",
    ")",
    "^",
    "\n",
    " ",
    "0",
    "x",
    "[[bodies]]\n",
    "[[coordinates]]\nname = \"x\"\n",
    "[parameters]\n",
    "é",
];

fn mutate(text: &str, rng: &mut Rng) -> String {
    let mut s = text.to_string();
    for _ in 0..1 + rng.below(3) {
        s = mutate_once(&s, rng);
    }
    s
}

/// Char boundaries of `s` (including its end).
fn boundaries(s: &str) -> Vec<usize> {
    s.char_indices().map(|(i, _)| i).chain([s.len()]).collect()
}

fn mutate_once(s: &str, rng: &mut Rng) -> String {
    let lines: Vec<&str> = s.lines().collect();
    match rng.below(9) {
        0 | 1 => {
            // A number replaced by a hostile value.
            let spans = spans_of(s, |c| {
                c.is_ascii_digit() || c == '.' || c == 'e' || c == '-'
            });
            replace_span(s, &spans, rng.pick(NUMBERS), rng)
        }
        2 | 3 => {
            // A quoted string replaced by a hostile expression.
            let spans = quoted_spans(s);
            let e = rng.pick(EXPRESSIONS);
            replace_span(s, &spans, &format!("\"{e}\""), rng)
        }
        4 if !lines.is_empty() => {
            let k = rng.below(lines.len());
            let mut l = lines.clone();
            l.remove(k);
            l.join("\n")
        }
        5 if !lines.is_empty() => {
            let k = rng.below(lines.len());
            let mut l = lines.clone();
            l.insert(k, lines[k]);
            l.join("\n")
        }
        6 if lines.len() > 1 => {
            let (a, b) = (rng.below(lines.len()), rng.below(lines.len()));
            let mut l = lines.clone();
            l.swap(a, b);
            l.join("\n")
        }
        7 => {
            let b = boundaries(s);
            let at = b[rng.below(b.len())];
            format!("{}{}{}", &s[..at], rng.pick(FRAGMENTS), &s[at..])
        }
        _ => {
            let b = boundaries(s);
            let i = rng.below(b.len());
            let j = (i + 1 + rng.below(8)).min(b.len() - 1);
            format!("{}{}", &s[..b[i]], &s[b[j]..])
        }
    }
}

/// Byte ranges of maximal runs of chars satisfying `f`.
fn spans_of(s: &str, f: impl Fn(char) -> bool) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut start = None;
    for (i, c) in s.char_indices().chain([(s.len(), ' ')]) {
        match (f(c) && i < s.len(), start) {
            (true, None) => start = Some(i),
            (false, Some(a)) => {
                out.push((a, i));
                start = None;
            }
            _ => {}
        }
    }
    out
}

/// Byte ranges of `"…"` strings on one line (quotes included).
fn quoted_spans(s: &str) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut open = None;
    for (i, c) in s.char_indices() {
        match (c, open) {
            ('"', None) => open = Some(i),
            ('"', Some(a)) => {
                out.push((a, i + 1));
                open = None;
            }
            ('\n', _) => open = None,
            _ => {}
        }
    }
    out
}

fn replace_span(s: &str, spans: &[(usize, usize)], with: &str, rng: &mut Rng) -> String {
    if spans.is_empty() {
        return s.to_string();
    }
    let (a, b) = spans[rng.below(spans.len())];
    format!("{}{}{}", &s[..a], with, &s[b..])
}

/// Loads `text` and, if accepted, exercises both engines once. Returns the error message.
fn exercise(text: &str) -> Option<String> {
    match System::from_toml_str(text, "fuzz.toml") {
        Err(e) => Some(e.to_string()),
        Ok(system) => {
            let linear = LinearModel::new(&system);
            let y = linear.initial_state();
            let mut dy = vec![0.0; y.len()];
            linear.rhs(&y, &mut dy);
            linear.observe(0.0, &y);
            if let Ok(exact) = ExactModel::new(&system) {
                let y = exact.initial_state();
                let mut dy = vec![0.0; y.len()];
                exact.rhs(&y, &mut dy);
                exact.observe(0.0, &y);
            }
            None
        }
    }
}

fn seeds() -> Vec<(String, String)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut out = Vec::new();
    for dir in [root.join("../../examples"), root.join("tests/fuzz_corpus")] {
        let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
            .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "toml"))
            // large_boom (n = 1000) is spinning_booms' structure at 50 times the size:
            // every valid mutation would build a 1000-coordinate model and evaluate its
            // exact model (O(n³) per evaluation), without reaching any new input path.
            .filter(|p| !p.ends_with("large_boom.toml"))
            .collect();
        files.sort();
        for f in files {
            let text = std::fs::read_to_string(&f).expect("seed readable");
            out.push((f.display().to_string(), text));
        }
    }
    assert!(out.len() >= 5, "seeds missing");
    out
}

fn check_message(msg: &str, case: &str) {
    assert!(
        msg.starts_with("fuzz.toml"),
        "{case}: message does not name the file: {msg}"
    );
    assert!(
        msg.len() < 2000,
        "{case}: message of {} bytes: {}…",
        msg.len(),
        msg.chars().take(300).collect::<String>()
    );
}

#[test]
fn err_mutated_inputs_never_crash() {
    let seeds = seeds();
    let cases: u64 = std::env::var("SAM_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(MAX_CASES);
    let by_hand = std::env::var("SAM_FUZZ_CASES").is_ok();
    let started = Instant::now();
    let mut rng = Rng(0x5eed_1976_0708_0001);
    let (mut accepted, mut run) = (0u64, 0u64);
    for case in 0..cases {
        if !by_hand && run >= MIN_CASES && started.elapsed() > BUDGET {
            break;
        }
        let (name, seed) = &seeds[rng.below(seeds.len())];
        let text = mutate(seed, &mut rng);
        let label = format!("case {case} (from {name})");
        let outcome = catch_unwind(AssertUnwindSafe(|| exercise(&text)));
        match outcome {
            Ok(Some(msg)) => check_message(&msg, &label),
            Ok(None) => accepted += 1,
            Err(_) => panic!("{label} panicked on:\n{}", preview(&text)),
        }
        run += 1;
    }
    assert!(run >= MIN_CASES.min(cases), "only {run} cases ran");
    eprintln!("{run} mutated inputs, {accepted} accepted, none crashed");
}

fn preview(text: &str) -> String {
    text.chars().take(4000).collect()
}
