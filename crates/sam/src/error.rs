//! Typed errors of the library. Each names the input at fault: file, field and reason.

use std::path::PathBuf;

/// Everything that can go wrong between a system file and a written table.
#[derive(Debug, thiserror::Error)]
pub enum SamError {
    /// The file could not be read.
    #[error("{file}: cannot read the file: {io}")]
    Read {
        /// The file.
        file: String,
        /// The operating system's reason.
        io: std::io::Error,
    },
    /// The file is not valid TOML, or does not have the documented layout.
    #[error("{file}: {message}")]
    Syntax {
        /// The file.
        file: String,
        /// The parser's message (with line and column).
        message: String,
    },
    /// A field has a wrong value.
    #[error("{file}: field `{field}`: {reason}")]
    Input {
        /// The file.
        file: String,
        /// The field, as a path such as `bodies[1].position[0]`.
        field: String,
        /// What is wrong.
        reason: String,
    },
    /// The request cannot be met for this system (e.g. the exact model of a constants file).
    #[error("{file}: {reason}")]
    Unsupported {
        /// The file.
        file: String,
        /// Why.
        reason: String,
    },
    /// The integrator gave up.
    #[error("integration stopped at t = {t_s} s: {reason}")]
    Integration {
        /// Time reached, s.
        t_s: f64,
        /// The integrator's reason.
        reason: String,
    },
    /// An output could not be written.
    #[error("{}: cannot write: {io}", path.display())]
    Write {
        /// The output path.
        path: PathBuf,
        /// The operating system's reason.
        io: std::io::Error,
    },
}

/// Result with [`SamError`].
pub type Result<T, E = SamError> = std::result::Result<T, E>;
