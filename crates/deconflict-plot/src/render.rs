//! From a figure to bytes and files: the embedded font, rendering to SVG text and to an RGB
//! buffer, PNG encoding, and whole-file writes (temporary file in the same directory, then
//! rename).

use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::OnceLock;

use plotters::prelude::*;
use plotters::style::{register_font, FontStyle};

use crate::error::PlotError;
use crate::scene::Scene;
use crate::style::{FONT, HEIGHT, WIDTH};

/// DejaVu Sans, embedded so that text renders identically on any machine, with no system fonts
/// (see `assets/LICENSE-DejaVuSans.txt`).
static DEJAVU_SANS: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

/// Registers the embedded font under the family name the figures use, once per process.
fn ensure_font() -> bool {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    *REGISTERED.get_or_init(|| register_font(FONT, FontStyle::Normal, DEJAVU_SANS).is_ok())
}

/// A figure rendered in memory: the bytes a `draw_*` function writes to `stem.svg` and
/// `stem.png`, returned by the `render_*` functions (e.g.
/// [`render_trajectories`](crate::render_trajectories)) without touching the file system.
#[derive(Clone, PartialEq, Eq)]
#[non_exhaustive]
pub struct Rendered {
    /// The SVG document (1000 x 800 user units), UTF-8 text.
    pub svg: String,
    /// The PNG file (1000 x 800 pixels, 8-bit RGB).
    pub png: Vec<u8>,
}

impl std::fmt::Debug for Rendered {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Rendered")
            .field("svg", &format_args!("<{} bytes>", self.svg.len()))
            .field("png", &format_args!("<{} bytes>", self.png.len()))
            .finish()
    }
}

/// `stem` with `.ext` appended (not replacing an extension: `fig.5` becomes `fig.5.svg`).
fn with_suffix(stem: &Path, ext: &str) -> PathBuf {
    let mut s: OsString = stem.as_os_str().to_owned();
    s.push(".");
    s.push(ext);
    PathBuf::from(s)
}

/// Validates `scene` and renders it to memory. Errors name `stem` (input errors) or the file
/// being rendered (`stem.svg`, `stem.png`); without a stem their paths are empty. A drawing
/// failure leaves nothing half-made: either both renderings are returned or an error.
pub(crate) fn to_memory(scene: &impl Scene, stem: Option<&Path>) -> Result<Rendered, PlotError> {
    scene.validate().map_err(|e| e.at(stem))?;
    let file = |ext: &str| stem.map(|s| with_suffix(s, ext)).unwrap_or_default();
    let (svg_path, png_path) = (file("svg"), file("png"));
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
        path: png_path,
        message: e.to_string(),
    })?;
    Ok(Rendered { svg, png })
}

/// Renders `scene` to `stem.svg` and `stem.png`. Both are rendered in memory first
/// ([`to_memory`]), so a drawing failure leaves no file behind; each file is then written whole.
pub(crate) fn to_files(scene: &impl Scene, stem: &Path) -> Result<(), PlotError> {
    let Rendered { svg, png } = to_memory(scene, Some(stem))?;
    write_whole(&with_suffix(stem, "svg"), svg.as_bytes())?;
    write_whole(&with_suffix(stem, "png"), &png)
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
