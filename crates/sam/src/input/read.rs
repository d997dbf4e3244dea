//! A TOML file read into its raw structures, every complaint in the words of the file.
//!
//! [`read_text`] reads a file's text, refusing one over [`MAX_FILE_BYTES`] in little
//! memory (a regular file by its size, before reading; a device or a pipe after
//! [`MAX_FILE_BYTES`] + 1 bytes). Then three stages, each with its own kind of message:
//!
//! 1. **Length**: a line longer than [`MAX_LINE_CHARS`] is refused before the TOML parser
//!    sees it (docs/input.md, "Limits"), naming the field written on it, so an absurd
//!    value costs one scan of the text, not gigabytes of parsing.
//! 2. **Syntax**: text that is not TOML gets the parser's message, with its line and the
//!    line quoted ([`SamError::Syntax`]).
//! 3. **Layout**: TOML that does not have the documented layout (a wrong kind of value, a
//!    missing or unknown field, `[[integration]]` for `[integration]`) is a
//!    [`SamError::Input`] naming the field by its 1-based path (`bodies[2] (P).mass`) with
//!    a [`Layout`] reason: what was expected and what was found, in the file's terms
//!    ("text in quotes", "a list [...]", "a table"), never serde's or Rust's.

use crate::error::{Layout, LayoutProblem, Reason, SamError};
use crate::expr::one_line;
use serde::de::DeserializeOwned;
use serde_path_to_error::Segment;
use toml::Value;

/// Longest line of an input file sam reads, in characters (docs/input.md, "Limits").
pub const MAX_LINE_CHARS: usize = 1_000_000;

/// Largest input file sam reads (system, sweep), in bytes (docs/input.md, "Limits").
pub const MAX_FILE_BYTES: u64 = 20_000_000;

/// The text of the input file at `path` (`file` names it in messages): at most
/// [`MAX_FILE_BYTES`] bytes of UTF-8. A larger regular file is refused by its size before
/// a byte is read; a device, pipe or other stream is read through a limit of
/// [`MAX_FILE_BYTES`] + 1 bytes and refused when it reaches it ([`SamError::TooLarge`]).
/// Text that is not UTF-8 is a [`SamError::Read`] of kind `InvalidData`.
pub fn read_text(path: &std::path::Path, file: &str) -> Result<String, SamError> {
    use std::io::Read;
    let read_err = |io| SamError::read(file, io);
    let opened = std::fs::File::open(path).map_err(read_err)?;
    let meta = opened.metadata().map_err(read_err)?;
    let too_large = |bytes| SamError::TooLarge {
        file: file.to_string(),
        bytes,
        max_bytes: MAX_FILE_BYTES,
    };
    if meta.is_file() && meta.len() > MAX_FILE_BYTES {
        return Err(too_large(Some(meta.len())));
    }
    let expected = if meta.is_file() { meta.len() } else { 0 };
    let mut bytes = Vec::with_capacity(usize::try_from(expected + 1).unwrap_or(0));
    opened
        .take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(read_err)?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        // A regular file that grew while it was read is a stream of its own kind.
        return Err(too_large(None));
    }
    String::from_utf8(bytes).map_err(|_| {
        read_err(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            "not UTF-8",
        ))
    })
}

/// Characters of the file's line quoted in a message.
const QUOTED_CHARS: usize = 60;

/// Reads `text` (the file `file`) as `T`; see the module's stages.
pub fn parse<T: DeserializeOwned>(text: &str, file: &str) -> Result<T, SamError> {
    check_line_lengths(text, file)?;
    let de = toml::de::Deserializer::parse(text).map_err(|e| SamError::syntax(file, &e))?;
    serde_path_to_error::deserialize(de).map_err(|e| layout_error(text, file, e))
}

/// Refuses a line over [`MAX_LINE_CHARS`], naming the field written on it when the line
/// has the form `key = …` (with the table it is in), else the line alone.
fn check_line_lengths(text: &str, file: &str) -> Result<(), SamError> {
    let mut table = String::new();
    let mut counts: Vec<(String, usize)> = Vec::new();
    for (k, line) in text.lines().enumerate() {
        if line.len() > MAX_LINE_CHARS {
            let chars = line.chars().count();
            if chars > MAX_LINE_CHARS {
                let reason = Reason::LineTooLong {
                    line: k + 1,
                    chars,
                    max: MAX_LINE_CHARS,
                };
                return Err(match key_of(line) {
                    Some(key) if table.is_empty() => input(file, key.to_string(), reason),
                    Some(key) => input(file, format!("{table}.{key}"), reason),
                    None => SamError::Syntax {
                        file: file.to_string(),
                        message: reason.to_string(),
                    },
                });
            }
        }
        if let Some(header) = header_of(line) {
            table = match header {
                Header::Table(name) => name.to_string(),
                Header::ArrayItem(name) => {
                    let count = match counts.iter_mut().find(|(n, _)| n == name) {
                        Some((_, c)) => {
                            *c += 1;
                            *c
                        }
                        None => {
                            counts.push((name.to_string(), 1));
                            1
                        }
                    };
                    format!("{name}[{count}]")
                }
            };
        }
    }
    Ok(())
}

/// A table header line.
enum Header<'a> {
    /// `[name]`.
    Table(&'a str),
    /// `[[name]]`.
    ArrayItem(&'a str),
}

fn header_of(line: &str) -> Option<Header<'_>> {
    let line = line.split('#').next().unwrap_or("").trim();
    if let Some(name) = line.strip_prefix("[[").and_then(|l| l.strip_suffix("]]")) {
        return Some(Header::ArrayItem(name.trim()));
    }
    let name = line.strip_prefix('[').and_then(|l| l.strip_suffix(']'))?;
    Some(Header::Table(name.trim()))
}

/// The key of a line `key = value` (a bare or dotted key), if the line has one.
fn key_of(line: &str) -> Option<&str> {
    let (key, _) = line.split_once('=')?;
    let key = key.trim();
    let bare = |c: char| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.');
    (!key.is_empty() && key.len() <= 100 && key.chars().all(bare)).then_some(key)
}

fn input(file: &str, field: String, reason: Reason) -> SamError {
    SamError::Input {
        file: file.to_string(),
        field,
        reason,
    }
}

/// The 1-based line of byte `at` of `text`, and that line cut for quoting.
fn line_at(text: &str, at: usize) -> (usize, String) {
    let mut at = at.min(text.len());
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    let number = text[..at].matches('\n').count() + 1;
    let start = text[..at].rfind('\n').map_or(0, |k| k + 1);
    let line = text[start..].lines().next().unwrap_or("");
    let line = line.split(" #").next().unwrap_or(line).trim();
    (
        number,
        crate::error::escape_controls(&one_line(line, QUOTED_CHARS)),
    )
}

/// The layout error `e` as a field and a reason.
fn layout_error(
    text: &str,
    file: &str,
    e: serde_path_to_error::Error<toml::de::Error>,
) -> SamError {
    let path = e.path().clone();
    let inner = e.into_inner();
    let message = inner.message().trim().to_string();
    // The file as plain TOML values, to name list items and describe what was found.
    let doc: Option<Value> = text.parse::<toml::Table>().ok().map(Value::Table);
    let mut field = String::new();
    let mut at = doc.as_ref();
    let mut list_of_tables = None;
    for segment in path.iter() {
        match segment {
            // The wrapper of a value read with its place in the file (`toml::Spanned`,
            // a sweep's `[vary]` entries): not a field of the file.
            Segment::Map { key } if key.starts_with("$__serde_spanned") => {}
            Segment::Map { key } => {
                // A field inside a list item (`bodies[1].mass`): the item is a table, as
                // it should be; a wrong value there is that field's, not the list's.
                list_of_tables = None;
                if !field.is_empty() {
                    field.push('.');
                }
                field.push_str(&one_line(key, 40));
                at = at.and_then(|v| v.get(key.as_str()));
            }
            Segment::Seq { index } => {
                if list_of_tables.is_none() && is_array_of_tables(at) {
                    list_of_tables = Some(field.clone());
                }
                at = at.and_then(|v| v.get(*index));
                field.push_str(&format!("[{}]", index + 1));
                if let Some(name) = at.and_then(|v| v.get("name")).and_then(Value::as_str) {
                    let name = crate::error::escape_controls(&one_line(name, 40));
                    field.push_str(&format!(" ({name})"));
                }
            }
            Segment::Enum { variant } => field.push_str(&format!(" ({variant})")),
            Segment::Unknown => {}
        }
    }
    let line = inner.span().map(|s| line_at(text, s.start));
    let mut problem = classify(&message, at);
    if let (Some(list), LayoutProblem::WrongType { .. }) = (&list_of_tables, &problem) {
        if message.starts_with("invalid type: map") {
            let name = list.rsplit('.').next().unwrap_or(list).to_string();
            field = list.clone();
            problem = LayoutProblem::ListOfTables { name };
        }
    }
    if let (LayoutProblem::UnknownField { sweep_file, .. }, Some(Value::Table(top))) =
        (&mut problem, &doc)
    {
        *sweep_file =
            !field.contains('.') && top.contains_key("system") && top.contains_key("vary");
    }
    if let LayoutProblem::Missing { name } = &problem {
        if !field.is_empty() {
            field.push('.');
        }
        field.push_str(name);
    }
    if field.is_empty() {
        field = "(top level)".to_string();
    }
    input(
        file,
        field,
        Reason::Layout(Box::new(Layout {
            problem,
            line: line.as_ref().map(|(n, _)| *n),
            source_line: line.map(|(_, l)| l).unwrap_or_default(),
        })),
    )
}

fn is_array_of_tables(v: Option<&Value>) -> bool {
    matches!(v, Some(Value::Array(a)) if !a.is_empty() && a.iter().all(Value::is_table))
}

/// serde's message (the standard forms of `serde::de::Error`, and toml's own) as a
/// [`LayoutProblem`]; `at` is the value found, when it could be looked up.
fn classify(message: &str, at: Option<&Value>) -> LayoutProblem {
    let ticked = |s: &str| -> Vec<String> {
        s.split('`')
            .skip(1)
            .step_by(2)
            .map(|w| one_line(w, 40))
            .collect()
    };
    if let Some(rest) = message.strip_prefix("missing field `") {
        let name = rest.split('`').next().unwrap_or(rest);
        return LayoutProblem::Missing {
            name: one_line(name, 40),
        };
    }
    if let Some(rest) = message.strip_prefix("unknown field `") {
        let allowed = rest.split_once('`').map_or(Vec::new(), |(_, r)| ticked(r));
        return LayoutProblem::UnknownField {
            allowed,
            sweep_file: false,
        };
    }
    if let Some(rest) = message.strip_prefix("unknown variant `") {
        let (found, allowed) = rest.split_once('`').unwrap_or((rest, ""));
        let allowed: Vec<String> = ticked(allowed).iter().map(|w| format!("\"{w}\"")).collect();
        return LayoutProblem::WrongType {
            expected: either(&allowed),
            found: format!("\"{}\"", one_line(found, 40)),
        };
    }
    for prefix in ["invalid type: ", "invalid value: "] {
        if let Some(rest) = message.strip_prefix(prefix) {
            let (unexpected, expected) = rest.rsplit_once(", expected ").unwrap_or((rest, ""));
            if let (Some(range), Some(number)) = (
                whole_number_range(expected),
                unexpected.strip_prefix("integer `"),
            ) {
                let number = number.split('`').next().unwrap_or(number);
                return LayoutProblem::OutOfRange {
                    found: one_line(number, 60),
                    range: range.to_string(),
                };
            }
            return LayoutProblem::WrongType {
                expected: plain_expected(expected),
                found: match at {
                    Some(Value::Datetime(d)) if !expected.contains("string") => format!(
                        "the TOML date/time {} (a date or time, not {})",
                        one_line(&d.to_string(), 40),
                        plain_expected(expected)
                    ),
                    Some(v) => describe(v),
                    None => plain_found(unexpected),
                },
            };
        }
    }
    if message == "wanted string or table" {
        return LayoutProblem::WrongType {
            expected: "a name in quotes".to_string(),
            found: at.map_or_else(|| "another kind of value".to_string(), describe),
        };
    }
    LayoutProblem::Other {
        message: crate::error::plain_syntax_message(message),
    }
}

/// `a`, `a or b`, `a, b or c`.
fn either(words: &[String]) -> String {
    match words {
        [] => "another value".to_string(),
        [one] => one.clone(),
        [init @ .., last] => format!("{} or {last}", init.join(", ")),
    }
}

/// The whole numbers a field of serde's integer type `expected` holds, in words.
fn whole_number_range(expected: &str) -> Option<&'static str> {
    Some(match expected {
        // A whole number read as any TOML value: TOML's whole numbers are 64-bit.
        "i64" | "any valid TOML value" => "-9223372036854775808 to 9223372036854775807",
        "u64" | "usize" => "0 to 18446744073709551615",
        "i32" => "-2147483648 to 2147483647",
        "u32" => "0 to 4294967295",
        "i16" => "-32768 to 32767",
        "u16" => "0 to 65535",
        "i8" => "-128 to 127",
        "u8" => "0 to 255",
        _ => return None,
    })
}

/// What serde says a field expects, in the file's terms.
fn plain_expected(expected: &str) -> String {
    match expected {
        "f64" | "f32" | "a number" => "a number".to_string(),
        "i64" | "u64" | "i32" | "u32" | "usize" | "u8" | "u16" | "i8" | "i16" | "an integer" => {
            "a whole number".to_string()
        }
        "a string" | "a borrowed string" => "text in quotes".to_string(),
        "a boolean" => "true or false".to_string(),
        "a sequence" => "a list [...]".to_string(),
        e if e.starts_with("struct ") || e.starts_with("a map") || e == "a table" => {
            "a table".to_string()
        }
        e if crate::error::has_rust_words(e) => "another kind of value".to_string(),
        e => e.to_string(),
    }
}

/// serde's description of what it found, when the value itself could not be looked up.
fn plain_found(unexpected: &str) -> String {
    let unexpected = unexpected
        .trim_end_matches(" as i128")
        .trim_end_matches(" as u128");
    let quoted = || unexpected.split('`').nth(1).unwrap_or("").to_string();
    if unexpected.starts_with("integer `") {
        format!("the whole number {}", quoted())
    } else if unexpected.starts_with("floating point `") {
        format!("the number {}", quoted())
    } else if unexpected.starts_with("boolean `") {
        quoted()
    } else if let Some(s) = unexpected.strip_prefix("string ") {
        format!("the text {}", one_line(s, 40))
    } else if unexpected == "map" {
        "a table".to_string()
    } else if unexpected == "sequence" {
        "a list".to_string()
    } else {
        "another kind of value".to_string()
    }
}

/// A TOML float as the file writes it: `3.0`, not `3` (a whole number is another kind of
/// value there), powers of ten for large and small magnitudes (`1e300`).
fn toml_float(x: f64) -> String {
    let text = crate::units::written(x);
    if x.is_finite() && !text.contains(['.', 'e']) {
        format!("{text}.0")
    } else {
        text
    }
}

/// The TOML value `v` as a user wrote it, briefly.
pub(crate) fn describe(v: &Value) -> String {
    match v {
        Value::String(s) => format!("the text \"{}\"", one_line(s, 40)),
        Value::Integer(i) => format!("the whole number {i}"),
        Value::Float(x) => format!("the number {}", toml_float(*x)),
        Value::Boolean(b) => b.to_string(),
        Value::Datetime(d) => format!(
            "the TOML date {} (a date without quotes; write it in quotes)",
            one_line(&d.to_string(), 40)
        ),
        v @ Value::Array(_) if is_array_of_tables(Some(v)) => "a list of tables".to_string(),
        Value::Array(_) => "a list".to_string(),
        Value::Table(_) => "a table".to_string(),
    }
}
