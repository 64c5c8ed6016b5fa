/// Everything that can go wrong while rendering a figure.
///
/// The crate writes no files, so no error names a path: the caller, who chose where the figure
/// goes, adds that (e.g. as an error context). Each message says what went wrong, e.g.
/// `invalid figure input: tracks[1].y: has 20 samples but t has 21 (track "vehicle 2")`.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PlotError {
    /// The figure's data is unusable: an empty series, series of different lengths, a non-finite
    /// value, a time axis that goes backwards, a non-positive scale.
    ///
    /// `field` names the offending field the way it is spelt in Rust, with indices, e.g.
    /// `tracks[2].x` or `bands[17][0]`; `reason` says what is wrong with it.
    #[error("invalid figure input: {field}: {reason}")]
    InvalidInput {
        /// The offending field, e.g. `tracks[2].x`.
        field: String,
        /// What is wrong with it.
        reason: String,
    },
    /// The drawing library failed while rendering (this should not happen with validated input).
    #[error("drawing the {format} failed: {message}")]
    Draw {
        /// The rendering that failed: `"SVG"` or `"PNG"`.
        format: &'static str,
        /// The drawing library's message.
        message: String,
    },
    /// The rendered bitmap could not be encoded as PNG.
    #[error("PNG encoding failed: {message}")]
    Encode {
        /// The encoder's message.
        message: String,
    },
}

/// A validation failure, before it becomes a [`PlotError::InvalidInput`].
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
}

impl From<InputError> for PlotError {
    fn from(e: InputError) -> Self {
        PlotError::InvalidInput {
            field: e.field,
            reason: e.reason,
        }
    }
}
