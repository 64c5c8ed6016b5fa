use std::fmt;
use std::path::{Path, PathBuf};

/// Everything that can go wrong while drawing a figure.
///
/// Every message from a `draw_*` function starts with the output path (the stem for input
/// errors, the file being written for I/O errors), so a caller can print it as is. The
/// `render_*` functions have no output path: their errors carry an empty `path` and the message
/// starts with what went wrong. Otherwise both give the same errors for the same figure.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PlotError {
    /// The figure's data is unusable: an empty series, series of different lengths, a non-finite
    /// value, a time axis that goes backwards, a non-positive scale.
    ///
    /// `field` names the offending field the way it is spelt in Rust, with indices, e.g.
    /// `tracks[2].x` or `bands[17][0]`; `reason` says what is wrong with it.
    #[error("{}invalid figure input: {field}: {reason}", at(.path))]
    InvalidInput {
        /// The output stem the figure was meant for (empty for a `render_*` function).
        path: PathBuf,
        /// The offending field, e.g. `tracks[2].x`.
        field: String,
        /// What is wrong with it.
        reason: String,
    },
    /// The drawing library failed while rendering (this should not happen with validated input).
    #[error("{}drawing failed: {message}", at(.path))]
    Draw {
        /// The file being rendered (empty for a `render_*` function).
        path: PathBuf,
        /// The drawing library's message.
        message: String,
    },
    /// The rendered bitmap could not be encoded as PNG.
    #[error("{}PNG encoding failed: {message}", at(.path))]
    Encode {
        /// The PNG file being encoded (empty for a `render_*` function).
        path: PathBuf,
        /// The encoder's message.
        message: String,
    },
    /// Writing an output file (its temporary file, or the rename over the final name) failed.
    #[error("{}cannot write: {source}", at(.path))]
    Io {
        /// The final path of the file that could not be written.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
}

/// The start of a message about `path`: `"path: "`, or nothing for an empty path (rendering to
/// memory).
fn at(path: &Path) -> impl fmt::Display + '_ {
    struct At<'a>(&'a Path);
    impl fmt::Display for At<'_> {
        fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            if self.0.as_os_str().is_empty() {
                Ok(())
            } else {
                write!(f, "{}: ", self.0.display())
            }
        }
    }
    At(path)
}

/// A validation failure before the output path is attached.
#[derive(Debug)]
pub(crate) struct InputError {
    pub(crate) field: String,
    pub(crate) reason: String,
}

impl InputError {
    pub(crate) fn new(field: impl Into<String>, reason: impl Into<String>) -> Self {
        Self {
            field: field.into(),
            reason: reason.into(),
        }
    }

    /// The public error for output `stem`, or for rendering to memory (`None`, empty path).
    pub(crate) fn at(self, stem: Option<&Path>) -> PlotError {
        PlotError::InvalidInput {
            path: stem.map(Path::to_path_buf).unwrap_or_default(),
            field: self.field,
            reason: self.reason,
        }
    }
}
