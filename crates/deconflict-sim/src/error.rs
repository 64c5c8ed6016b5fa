//! The simulator's error type.

use std::path::PathBuf;

/// Everything that can go wrong building or running a simulation.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// A value failed validation; `field` says where.
    #[error("invalid {field}: {message}")]
    Invalid {
        /// The field or object, e.g. "dt" or "vehicle 3".
        field: String,
        /// What is wrong, with the value.
        message: String,
    },
    /// The control law refused a value (a vehicle's state, the parameters); `context` says
    /// whose.
    #[error("invalid {context}: {source}")]
    Law {
        /// The vehicle or object, e.g. "vehicle 3" or "params".
        context: String,
        /// The law's error, naming the field.
        source: deconflict::Error,
    },
    /// A scenario or snapshot file could not be read or parsed.
    #[error("{}: {message}", path.display())]
    File {
        /// The file.
        path: PathBuf,
        /// What is wrong (with line and field where known).
        message: String,
    },
    /// Writing output failed.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
}

impl SimError {
    /// A value failed validation: `field` and what is wrong with it.
    pub fn invalid(field: impl Into<String>, message: impl Into<String>) -> Self {
        SimError::Invalid {
            field: field.into(),
            message: message.into(),
        }
    }

    /// The law refused a value of `context` (a vehicle, the parameters).
    pub fn law(context: impl Into<String>, source: deconflict::Error) -> Self {
        SimError::Law {
            context: context.into(),
            source,
        }
    }

    /// A file could not be read or parsed.
    pub fn file(path: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        SimError::File {
            path: path.into(),
            message: message.into(),
        }
    }
}

/// A library message on one line, as the `deconflict` command and the Python package print
/// it. Multi-line parser reports — a position line, a source excerpt with carets, the
/// message — become "position (`excerpt`): message".
pub fn one_line(message: &str) -> String {
    let mut text = Vec::new();
    let mut excerpt = None;
    for line in message.lines().map(str::trim).filter(|l| !l.is_empty()) {
        if line.starts_with('|') {
            continue; // gutter or caret line of an excerpt
        }
        match line.split_once(" | ") {
            Some((number, code)) if number.chars().all(|c| c.is_ascii_digit()) => {
                excerpt.get_or_insert(code.trim());
            }
            _ => text.push(line),
        }
    }
    match (text.as_slice(), excerpt) {
        ([], _) => message.trim().to_string(),
        ([one], None) => one.to_string(),
        ([one], Some(code)) => format!("{one} (`{code}`)"),
        ([first, rest @ ..], None) => format!("{first}: {}", rest.join(" ")),
        ([first, rest @ ..], Some(code)) => format!("{first} (`{code}`): {}", rest.join(" ")),
    }
}
