use std::path::PathBuf;

/// Everything that can go wrong while drawing a figure.
///
/// Every message starts with the output path (the stem for input errors, the file being written
/// for I/O errors), so a caller can print it as is.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PlotError {
    /// The figure's data is unusable: an empty series, series of different lengths, a non-finite
    /// value, a time axis that goes backwards, a non-positive scale.
    ///
    /// `field` names the offending field the way it is spelt in Rust, with indices, e.g.
    /// `tracks[2].x` or `bands[17][0]`; `reason` says what is wrong with it.
    #[error("{}: invalid figure input: {field}: {reason}", .path.display())]
    InvalidInput {
        /// The output stem the figure was meant for.
        path: PathBuf,
        /// The offending field, e.g. `tracks[2].x`.
        field: String,
        /// What is wrong with it.
        reason: String,
    },
    /// The drawing library failed while rendering (this should not happen with validated input).
    #[error("{}: drawing failed: {message}", .path.display())]
    Draw {
        /// The file being rendered.
        path: PathBuf,
        /// The drawing library's message.
        message: String,
    },
    /// The rendered bitmap could not be encoded as PNG.
    #[error("{}: PNG encoding failed: {message}", .path.display())]
    Encode {
        /// The PNG file being encoded.
        path: PathBuf,
        /// The encoder's message.
        message: String,
    },
    /// Writing an output file (its temporary file, or the rename over the final name) failed.
    #[error("{}: cannot write: {source}", .path.display())]
    Io {
        /// The final path of the file that could not be written.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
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

    pub(crate) fn at(self, stem: &std::path::Path) -> PlotError {
        PlotError::InvalidInput {
            path: stem.to_path_buf(),
            field: self.field,
            reason: self.reason,
        }
    }
}
