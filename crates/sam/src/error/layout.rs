//! [`Layout`]: TOML that parses but does not have the documented layout, said in the
//! file's terms (see [`crate::input::read`]), and the guard against implementation words
//! in any message ([`has_rust_words`]).

use std::fmt;

/// A field whose TOML value is not of the documented kind, with where it is written.
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    /// What is wrong.
    pub problem: LayoutProblem,
    /// The 1-based line of the file where the parser found it.
    pub line: Option<usize>,
    /// That line, cut to one short line, control characters escaped.
    pub source_line: String,
}

/// What is wrong with a field's TOML value.
#[derive(Debug, Clone, PartialEq)]
pub enum LayoutProblem {
    /// A value of the wrong kind.
    WrongType {
        /// What the field takes, e.g. "text in quotes", "a list [...]".
        expected: String,
        /// What the file gives, e.g. "the whole number 3".
        found: String,
    },
    /// A whole number beyond the range the field holds.
    OutOfRange {
        /// The number as written.
        found: String,
        /// The range, e.g. "0 to 255".
        range: String,
    },
    /// `[[name]]` (a list of tables) where one table `[name]` belongs.
    ListOfTables {
        /// The table's name.
        name: String,
    },
    /// A required field is absent.
    Missing {
        /// The field's name.
        name: String,
    },
    /// A field sam does not know.
    UnknownField {
        /// The fields the table takes.
        allowed: Vec<String>,
        /// The file looks like a sweep file (top-level `system` and `[vary]`).
        sweep_file: bool,
    },
    /// Anything else the reader reported, in plain words.
    Other {
        /// The message.
        message: String,
    },
}

impl fmt::Display for Layout {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.problem {
            LayoutProblem::WrongType { expected, found } => {
                write!(f, "must be {expected}, found {found}")?
            }
            LayoutProblem::OutOfRange { found, range } => write!(
                f,
                "the whole number {found} is out of range: this field takes a whole number \
                 from {range}"
            )?,
            LayoutProblem::ListOfTables { name } => write!(
                f,
                "must be one table, written [{name}], but the file gives a list of tables, \
                 written [[{name}]]"
            )?,
            LayoutProblem::Missing { .. } => write!(f, "is required but missing")?,
            LayoutProblem::UnknownField {
                allowed,
                sweep_file,
            } => {
                write!(f, "is not a field sam knows here")?;
                if !allowed.is_empty() && !sweep_file {
                    write!(f, " (the fields here are: {})", allowed.join(", "))?;
                }
                if *sweep_file {
                    write!(
                        f,
                        "; this looks like a sweep file (it has `system` and [vary]): run it \
                         with `sam sweep FILE` (docs/sweep.md)"
                    )?;
                }
            }
            LayoutProblem::Other { message } => write!(f, "{message}")?,
        }
        match self.line {
            Some(n) if !self.source_line.is_empty() => {
                write!(f, " (line {n}: `{}`)", self.source_line)
            }
            Some(n) => write!(f, " (line {n})"),
            None => Ok(()),
        }
    }
}

/// Words of serde and Rust that no message may show a user (a test runs a corpus of bad
/// files against this list).
pub const RUST_WORDS: &[&str] = &[
    "invalid type",
    "invalid value",
    "expected struct",
    "struct Raw",
    "wanted string",
    "i128",
    "u128",
    "i64",
    "u64",
    "f64",
    "usize",
    "sequence",
    "variant",
    "Some(",
    "None",
];

/// Whether `text` shows a word of [`RUST_WORDS`].
pub fn has_rust_words(text: &str) -> bool {
    RUST_WORDS.iter().any(|w| text.contains(w))
}

/// `text` with control characters other than newlines shown by their code point in a
/// person's notation (`<U+001B>`), so a message never writes raw bytes of the input to a
/// terminal.
pub fn escape_controls(text: &str) -> String {
    if !text.chars().any(|c| c.is_control() && c != '\n') {
        return text.to_string();
    }
    text.chars()
        .map(|c| {
            if c.is_control() && c != '\n' {
                format!("<U+{:04X}>", u32::from(c))
            } else {
                c.to_string()
            }
        })
        .collect()
}
