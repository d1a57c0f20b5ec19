//! The crate's error type: every failure names the file, the field or row, and
//! the value that is wrong, so that a user can fix the input without reading code.

use std::path::PathBuf;

/// Everything that can go wrong in the library.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file could not be read or written.
    #[error("{path}: {reason}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's reason (shown in the message itself; not
        /// named `source`, which would make it the error's source too and
        /// print it twice).
        reason: std::io::Error,
    },
    /// A file does not parse (syntax, types or unknown fields); `location` is
    /// `line:col` where the parser knows it.
    #[error("{path}:{location}: {message}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// `line:col` of the error.
        location: String,
        /// What the parser expected.
        message: String,
    },
    /// A value parsed but is not acceptable: `field` is the dotted path of the
    /// value (`dsp.accumulator_bits`, `layers[1].weights[3][7]`, `row 12, column x`).
    #[error("{source_name}: {field}: {message}")]
    Invalid {
        /// The file or input the value came from.
        source_name: String,
        /// Dotted path, or row and column, of the value.
        field: String,
        /// What is wrong and what would be right.
        message: String,
    },
    /// The request cannot be carried out with these parts (a network that does
    /// not fit, a program too large for memory).
    #[error("{0}")]
    Unsupported(String),
}

impl Error {
    /// An [`Error::Invalid`] for `field` of `source_name`.
    pub fn invalid(
        source_name: impl Into<String>,
        field: impl Into<String>,
        message: impl Into<String>,
    ) -> Self {
        Error::Invalid {
            source_name: source_name.into(),
            field: field.into(),
            message: message.into(),
        }
    }

    /// An [`Error::Io`] for `path`.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            reason: source,
        }
    }
}

/// The crate's result type.
pub type Result<T, E = Error> = std::result::Result<T, E>;
