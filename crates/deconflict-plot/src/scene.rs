//! The contract between a figure and the renderer: a figure checks its input and draws itself
//! on any plotters backend (SVG text or RGB bitmap). Backend-generic types only; no drawing.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::InputError;

/// A pixel-addressed drawing area.
pub(crate) type Area<DB> = DrawingArea<DB, Shift>;
/// The error of a drawing-area operation on backend `DB`.
pub(crate) type AreaError<DB> = DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>;
/// The result of a drawing-area operation on backend `DB`.
pub(crate) type AreaResult<DB> = Result<(), AreaError<DB>>;

/// A figure that can check its input and draw itself on any backend.
pub(crate) trait Scene {
    /// Checks the input; [`draw`](Scene::draw) is only called on input that passed.
    fn validate(&self) -> Result<(), InputError>;

    /// Draws the whole figure on `root`, a `WIDTH` x `HEIGHT` area.
    fn draw<DB: DrawingBackend>(&self, root: &Area<DB>) -> AreaResult<DB>;
}
