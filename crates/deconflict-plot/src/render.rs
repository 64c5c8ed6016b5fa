//! From a figure to files: the embedded font, rendering to SVG text and to an RGB buffer, PNG
//! encoding, and whole-file writes (temporary file in the same directory, then rename).

use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::{register_font, FontStyle};

use crate::error::PlotError;
use crate::style::{FONT, HEIGHT, WIDTH};

/// DejaVu Sans, embedded so that text renders identically on any machine, with no system fonts
/// (see `assets/LICENSE-DejaVuSans.txt`).
static DEJAVU_SANS: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

/// Registers the embedded font under the family name the figures use, once per process.
fn ensure_font() -> bool {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    *REGISTERED.get_or_init(|| register_font(FONT, FontStyle::Normal, DEJAVU_SANS).is_ok())
}

/// The error type of a drawing-area operation on backend `DB`.
pub(crate) type AreaResult<DB> =
    Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// A figure that can draw itself on any backend (SVG text or RGB bitmap).
pub(crate) trait Scene {
    /// Draws the whole figure on `root`, a `WIDTH` x `HEIGHT` area.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> AreaResult<DB>;
}

/// `stem` with `.ext` appended (not replacing an extension: `fig.5` becomes `fig.5.svg`).
fn with_suffix(stem: &Path, ext: &str) -> PathBuf {
    let mut s: OsString = stem.as_os_str().to_owned();
    s.push(".");
    s.push(ext);
    PathBuf::from(s)
}

/// Renders `scene` to `stem.svg` and `stem.png`. Both are rendered in memory first, so a drawing
/// failure leaves no file behind; each file is then written whole.
pub(crate) fn render(scene: &impl Scene, stem: &Path) -> Result<(), PlotError> {
    let svg_path = with_suffix(stem, "svg");
    let png_path = with_suffix(stem, "png");
    if !ensure_font() {
        return Err(PlotError::Draw {
            path: png_path,
            message: "the embedded font could not be loaded".into(),
        });
    }
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (WIDTH, HEIGHT)).into_drawing_area();
        scene.draw(&root).map_err(draw_err(&svg_path))?;
        root.present().map_err(draw_err(&svg_path))?;
    }

    let mut rgb = vec![0_u8; WIDTH as usize * HEIGHT as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (WIDTH, HEIGHT)).into_drawing_area();
        scene.draw(&root).map_err(draw_err(&png_path))?;
        root.present().map_err(draw_err(&png_path))?;
    }
    let png = encode_png(&rgb, WIDTH, HEIGHT).map_err(|e| PlotError::Encode {
        path: png_path.clone(),
        message: e.to_string(),
    })?;

    write_whole(&svg_path, svg.as_bytes())?;
    write_whole(&png_path, &png)
}

/// Maps a drawing error on `path` to [`PlotError::Draw`].
fn draw_err<E: std::error::Error + Send + Sync>(
    path: &Path,
) -> impl FnOnce(DrawingAreaErrorKind<E>) -> PlotError + '_ {
    move |e| PlotError::Draw {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

/// An 8-bit RGB buffer as PNG bytes.
fn encode_png(rgb: &[u8], w: u32, h: u32) -> Result<Vec<u8>, png::EncodingError> {
    let mut out = Vec::with_capacity(rgb.len() / 8);
    {
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut writer = enc.write_header()?;
        writer.write_image_data(rgb)?;
        writer.finish()?;
    }
    Ok(out)
}

/// Writes `bytes` to a temporary file next to `path`, then renames it over `path`, so a reader
/// never sees a half-written figure. The temporary file is removed on failure.
fn write_whole(path: &Path, bytes: &[u8]) -> Result<(), PlotError> {
    static SEQ: AtomicU64 = AtomicU64::new(0);
    let io_err = |source| PlotError::Io {
        path: path.to_path_buf(),
        source,
    };
    let name = path
        .file_name()
        .ok_or_else(|| io_err(std::io::Error::other("the path has no file name")))?;
    let mut tmp_name = OsString::from(".");
    tmp_name.push(name);
    tmp_name.push(format!(
        ".{}-{}.tmp",
        std::process::id(),
        SEQ.fetch_add(1, Ordering::Relaxed)
    ));
    let tmp = path.with_file_name(tmp_name);
    if let Err(e) = std::fs::write(&tmp, bytes).and_then(|()| std::fs::rename(&tmp, path)) {
        let _ = std::fs::remove_file(&tmp);
        return Err(io_err(e));
    }
    Ok(())
}
