//! Typed errors of the library. Each names the input at fault: file, field and reason.
//!
//! A wrong value in a system file is a [`SamError::Input`]: the file, the field's path
//! (1-based and naming the item, like the paper's q_1…q_n: `coordinates[1] (x).dissipation`,
//! `bodies[2] (P).position[2]`) and a [`Reason`] that carries the values at fault, so a
//! program (or a test) can match on what is wrong rather than on the text.

use std::fmt;
use std::path::PathBuf;

/// Everything that can go wrong between a system file and a written table.
#[derive(Debug, thiserror::Error)]
pub enum SamError {
    /// The file could not be read.
    #[error("{file}: cannot read the file: {}", plain_io(io))]
    Read {
        /// The file.
        file: String,
        /// The operating system's reason.
        io: std::io::Error,
    },
    /// An input file longer than sam reads ([`crate::input::read::MAX_FILE_BYTES`]),
    /// refused before (a regular file, by its size) or while (a device, a pipe) reading it.
    #[error("{file}: cannot read the file: {}", too_large(*bytes, *max_bytes))]
    TooLarge {
        /// The file.
        file: String,
        /// Its size in bytes, if it is a regular file (a stream's is not known).
        bytes: Option<u64>,
        /// The most sam reads.
        max_bytes: u64,
    },
    /// The file is not valid TOML, or does not have the documented layout. Control
    /// characters of the message (echoed from the file) are shown escaped.
    #[error("{file}: {}", escape_controls(message))]
    Syntax {
        /// The file.
        file: String,
        /// The parser's message (with line and column).
        message: String,
    },
    /// A field has a wrong value. Control characters of the field's path or of the reason
    /// (a value echoed from the file: an expression, a method's name) are shown escaped,
    /// never written raw to a terminal or a file (docs/input.md).
    #[error(
        "{file}: field `{}`: {}",
        escape_controls(field),
        escape_controls(&reason.to_string())
    )]
    Input {
        /// The file.
        file: String,
        /// The field, as a 1-based path such as `bodies[2] (P).position[1]`.
        field: String,
        /// What is wrong.
        reason: Reason,
    },
    /// A table read back (`sam plot`) is not one of sam's, or a row of it is damaged.
    #[error("{file}{}: {problem}", at_line(*line))]
    Table {
        /// The file.
        file: String,
        /// The line at fault (1: the header), if one is.
        line: Option<u64>,
        /// What is wrong.
        problem: crate::table_read::TableProblem,
    },
    /// The request cannot be met for this system.
    #[error("{file}: {reason}")]
    Unsupported {
        /// The file.
        file: String,
        /// Why.
        reason: Unsupported,
    },
    /// The integrator gave up.
    #[error(
        "{}integration stopped at t = {} s: {reason}{}",
        file_prefix(&context.file),
        crate::units::num(*t_s, 7),
        context.advice
    )]
    Integration {
        /// Time reached, s.
        t_s: f64,
        /// The integrator's reason.
        reason: IntegrationFailure,
        /// The input file and more on the cause (boxed: the error stays small).
        context: Box<IntegrationContext>,
    },
    /// An output could not be written.
    #[error("{}: cannot write: {}", path.display(), plain_io(io))]
    Write {
        /// The output path.
        path: PathBuf,
        /// The operating system's reason.
        io: std::io::Error,
    },
    /// A streamed table could not be written on (a full disk, say): `kept` says which
    /// whole rows are kept, and where ([`SamError::with_advice`] of a [`SamError::Write`]).
    #[error("{}: cannot write: {}.\n{kept}", path.display(), plain_io(io))]
    WriteKept {
        /// The output path.
        path: PathBuf,
        /// The operating system's reason.
        io: std::io::Error,
        /// The sentence that says what was kept.
        kept: String,
    },
    /// Integration settings given on the command line do not fit (named by their option).
    #[error(transparent)]
    Settings(Box<crate::overrides::SettingsOverrideError>),
    /// The caller's stop flag ([`crate::integrate::Control::stop`], set by SIGINT or
    /// SIGTERM in the CLI) ended a run before its outputs were complete; nothing was written.
    #[error("stopped on request at t = {} s of the {model} model's run", crate::units::num(*t_s, 7))]
    Stopped {
        /// The model being integrated when the stop came.
        model: crate::engine::Model,
        /// Time of its last whole row, s.
        t_s: f64,
    },
    /// A plot was asked for in a format sam cannot draw (by the file's extension).
    #[error("{}: a plot file must end in .png or .svg", path.display())]
    PlotFormat {
        /// The requested output path.
        path: PathBuf,
    },
}

impl SamError {
    /// An integration error with `advice` (a sentence) added after its reason; a failed
    /// write of a streamed table becomes [`SamError::WriteKept`] with `advice` saying what
    /// was kept; other errors unchanged.
    pub fn with_advice(self, advice: &str) -> SamError {
        match self {
            SamError::Write { path, io } => SamError::WriteKept {
                path,
                io,
                kept: advice.to_string(),
            },
            SamError::Integration {
                t_s,
                reason,
                mut context,
            } => {
                context.advice = format!("{}.\n{advice}", context.advice);
                SamError::Integration {
                    t_s,
                    reason,
                    context,
                }
            }
            other => other,
        }
    }

    /// An integration failure of the run of input `file` names it.
    pub fn in_file(self, file: &str) -> SamError {
        match self {
            SamError::Integration {
                t_s,
                reason,
                mut context,
            } => {
                context.file = file.to_string();
                SamError::Integration {
                    t_s,
                    reason,
                    context,
                }
            }
            other => other,
        }
    }
}

/// Where a failed integration came from, and what its caller adds.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct IntegrationContext {
    /// The input file whose run stopped ("" until the caller that knows it tells,
    /// [`SamError::in_file`]).
    pub file: String,
    /// More on the cause, from the caller that knows the model (its time scales), as text
    /// that follows the reason ("" or ".\n…"); see [`SamError::with_advice`].
    pub advice: String,
}

impl SamError {
    /// A file that could not be read.
    pub fn read(file: &str, io: std::io::Error) -> SamError {
        SamError::Read {
            file: file.to_string(),
            io,
        }
    }

    /// A TOML file (system, sweep, sidecar) that does not parse or does not have the
    /// documented layout, in the words of the input file.
    pub fn syntax(file: &str, e: &toml::de::Error) -> SamError {
        SamError::Syntax {
            file: file.to_string(),
            message: plain_syntax_message(&e.to_string()),
        }
    }
}

/// The TOML parser's message in the words of the input file: no Rust type names (`f64`,
/// `struct RawIntegration`, `as i128`), no raw control characters (escaped), and each
/// line (the parser quotes the offending line of the file) cut to a readable length.
pub(crate) fn plain_syntax_message(message: &str) -> String {
    let mut m = escape_controls(message.trim_end())
        .replace(" as i128", "")
        .replace(" as u128", "");
    for (rust, plain) in [
        ("expected f64", "expected a number"),
        ("expected i64", "expected an integer"),
        ("expected u64", "expected an integer"),
        ("expected a sequence", "expected a list [...]"),
        ("invalid type: sequence", "invalid type: list"),
        ("expected a map", "expected a table"),
        ("invalid type: map", "invalid type: table"),
    ] {
        m = m.replace(rust, plain);
    }
    while let Some(at) = m.find("struct Raw") {
        let end = m[at + 7..]
            .find(|c: char| !c.is_ascii_alphanumeric())
            .map_or(m.len(), |k| at + 7 + k);
        m.replace_range(at..end, "a table");
    }
    m.lines()
        .map(|l| crate::expr::one_line(l, 160))
        .collect::<Vec<_>>()
        .join("\n")
}

/// Result with [`SamError`].
pub type Result<T, E = SamError> = std::result::Result<T, E>;

/// A request a system cannot meet.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Unsupported {
    /// The exact model of a constants-form file.
    ExactNeedsFunctions,
    /// The exact model of an appendage too finely meshed for it: each mass point's
    /// foreshortening couples all of its beam's coordinates, so one evaluation costs
    /// `entries` (Σ over points of k², k the coordinates a point depends on).
    ExactTooLarge {
        /// The appendage's name.
        appendage: String,
        /// Its elements.
        elements: usize,
        /// Its coordinates.
        coordinates: usize,
        /// Σ k² over its mass points.
        entries: usize,
        /// The documented limit ([`crate::exact::MAX_JET_ENTRIES`]).
        limit: usize,
    },
}

impl fmt::Display for Unsupported {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Unsupported::ExactNeedsFunctions => write!(
                f,
                "the exact model needs the functions form: a constants-form file holds the \
                 geometry only at q = 0 (values and derivatives there), not at the \
                 configurations the exact equations visit"
            ),
            Unsupported::ExactTooLarge {
                appendage,
                elements,
                coordinates,
                entries,
                limit,
            } => write!(
                f,
                "the exact model cannot take appendage `{appendage}` with {elements} elements: \
                 each of its mass points moves with up to all of its {coordinates} coordinates at second \
                 order (foreshortening), so one evaluation would handle {entries} \
                 second-derivative entries (at most {limit}); use the linear model (`sam run`), \
                 or compare on a coarser mesh (fewer `elements`, or `modes`)"
            ),
        }
    }
}

pub use crate::integrate::failure::{IntegrationFailure, Quantity};

mod layout;
mod reason;
pub use layout::{escape_controls, has_rust_words, Layout, LayoutProblem, RUST_WORDS};
pub use reason::{
    is_usable_body_name, unusable_name, MasslessCombination, Reason, BODY_NAME_RULE,
    MAX_BODY_NAME_CHARS, MAX_LABEL_CHARS, MAX_NAME_CHARS, NAME_RULE,
};

/// Why a file of `bytes` (None: a stream) is not read, `max_bytes` the most sam reads.
fn too_large(bytes: Option<u64>, max_bytes: u64) -> String {
    let size = match bytes {
        Some(b) => format!("it is {b} bytes long"),
        None => format!(
            "it gives more than {max_bytes} bytes (it is not a regular file but a device, a \
             pipe or another stream)"
        ),
    };
    format!(
        "{size}; sam reads input files of at most {max_bytes} bytes (docs/input.md, \"Limits\")"
    )
}

/// ", line 6" (or nothing).
fn at_line(line: Option<u64>) -> String {
    line.map_or_else(String::new, |l| format!(", line {l}"))
}

/// "FILE: " before a message, or nothing if the file is not known.
fn file_prefix(file: &str) -> String {
    if file.is_empty() {
        String::new()
    } else {
        format!("{file}: ")
    }
}

/// The operating system's reason in plain words, without its error number: "permission
/// denied", not "Permission denied (os error 13)".
pub fn plain_io(io: &std::io::Error) -> String {
    use std::io::ErrorKind::*;
    let words = match io.kind() {
        PermissionDenied => "permission denied",
        NotFound => "no such file or folder",
        AlreadyExists => "it already exists",
        IsADirectory => "it is a folder",
        NotADirectory => "a part of the path is not a folder",
        ReadOnlyFilesystem => "the file system is read-only",
        StorageFull => "no space left on the device",
        DirectoryNotEmpty => "the folder is not empty",
        InvalidFilename => "the name is not a valid file name",
        // What reading a file as text says of bytes that are not UTF-8.
        InvalidData => "it is not a text file (sam reads TOML, which is UTF-8 text)",
        _ => "",
    };
    if !words.is_empty() {
        return words.to_string();
    }
    // Another reason: the system's text without " (os error N)", starting lower-case.
    let text = io.to_string();
    let text = match text.rfind(" (os error ") {
        Some(k) if text.ends_with(')') => text[..k].to_string(),
        _ => text,
    };
    let mut chars = text.chars();
    match chars.next() {
        Some(c) if chars.clone().next().is_some_and(|d| d.is_lowercase()) => {
            c.to_lowercase().chain(chars).collect()
        }
        _ => text,
    }
}

#[cfg(test)]
mod tests {
    use super::plain_io;
    use std::io::Error;

    #[test]
    fn regress_system_reasons_read_in_plain_words() {
        assert_eq!(plain_io(&Error::from_raw_os_error(13)), "permission denied");
        assert_eq!(
            plain_io(&Error::from_raw_os_error(2)),
            "no such file or folder"
        );
        assert_eq!(
            plain_io(&Error::from_raw_os_error(28)),
            "no space left on the device"
        );
        let other = plain_io(&Error::from_raw_os_error(5)); // EIO
        assert!(!other.contains("os error"), "{other}");
        assert_eq!(plain_io(&Error::other("Drawing failed")), "drawing failed");
    }
}
