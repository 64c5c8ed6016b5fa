//! `run --mcap` in a build without the `mcap` feature: the flag is refused, saying how to get it.

use std::path::{Path, PathBuf};

use anyhow::Result;
use deconflict_sim::{SimError, World};

/// Stands in for the MCAP writer of a build with the `mcap` feature; never constructed.
pub enum McapExport {}

/// A written file's summary (as with the feature).
pub struct McapWritten {
    /// Where it is.
    pub path: PathBuf,
    /// Messages written, over all topics.
    pub messages: u64,
}

impl McapExport {
    /// Refuses: this build has no MCAP writer.
    pub fn create(path: &Path, _every: usize) -> Result<Self> {
        anyhow::bail!(
            "--mcap {}: this deconflict was built without the `mcap` feature; rebuild with \
             `cargo build --release -p deconflict-cli --features mcap`",
            path.display()
        )
    }

    /// Never called.
    pub fn observe(&mut self, _world: &World) -> Result<(), SimError> {
        match *self {}
    }

    /// Never called.
    pub fn finish(self) -> Result<McapWritten> {
        match self {}
    }
}
