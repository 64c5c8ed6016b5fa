//! From a figure to bytes: the embedded font, rendering to SVG text, rasterising that SVG to an
//! RGB buffer, and PNG encoding. Nothing here touches the file system.
//!
//! The PNG is the SVG rasterised by `resvg` (anti-aliased, with the SVG's own geometry), so the
//! two files show the same picture; plotters draws the SVG only.

use std::sync::OnceLock;

use plotters::prelude::*;
use plotters::style::{register_font, FontStyle};

use resvg::tiny_skia;
use resvg::usvg::{self, fontdb, FontdbResolver};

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

/// A font database holding only the embedded DejaVu Sans, which is also what the generic
/// `sans-serif` (the family the SVGs name) and `serif` (usvg's fallback) resolve to: no system
/// fonts are read. Built once per process.
fn font_resolver() -> &'static FontdbResolver {
    static RESOLVER: OnceLock<FontdbResolver> = OnceLock::new();
    RESOLVER.get_or_init(|| {
        FontdbResolver::new(|| {
            let mut db = fontdb::Database::new();
            db.load_font_data(DEJAVU_SANS.to_vec());
            db.set_sans_serif_family("DejaVu Sans");
            db.set_serif_family("DejaVu Sans");
            db
        })
    })
}

/// Rasterises a `WIDTH` x `HEIGHT` SVG document on white, anti-aliased, to 8-bit RGB.
fn rasterise(svg: &str) -> Result<Vec<u8>, PlotError> {
    let err = |message: String| PlotError::Draw {
        format: "PNG",
        message,
    };
    let options = usvg::Options {
        font_family: "DejaVu Sans".to_owned(),
        ..usvg::Options::default()
    };
    let resolvers = usvg::Resolvers {
        font: font_resolver(),
        ..usvg::Resolvers::default()
    };
    let tree = usvg::Tree::from_str(svg, &options, &resolvers)
        .map_err(|e| err(format!("the SVG could not be parsed: {e}")))?;
    let mut pixmap = tiny_skia::Pixmap::new(WIDTH, HEIGHT)
        .ok_or_else(|| err(format!("no {WIDTH} x {HEIGHT} pixel buffer")))?;
    pixmap.fill(tiny_skia::Color::WHITE);
    resvg::render(
        &tree,
        tiny_skia::Transform::identity(),
        &mut pixmap.as_mut(),
    );
    // Opaque (white underneath everything), so premultiplied RGBA is plain RGBA: drop alpha.
    Ok(pixmap
        .data()
        .chunks_exact(4)
        .flat_map(|px| [px[0], px[1], px[2]])
        .collect())
}

/// A figure rendered in memory, as returned by the `render_*` functions (e.g.
/// [`render_trajectories`](crate::render_trajectories)): the SVG document and the PNG file, for
/// the caller to write wherever it likes (e.g. `stem.svg` and `stem.png`).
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

/// Validates `scene` and renders it to memory. A drawing failure leaves nothing half-made:
/// either both renderings are returned or an error.
pub(crate) fn to_memory(scene: &impl Scene) -> Result<Rendered, PlotError> {
    scene.validate()?;
    if !ensure_font() {
        // The SVG is rendered first, so it is the first rendering that needs the font.
        return Err(PlotError::Draw {
            format: "SVG",
            message: "the embedded font could not be loaded".into(),
        });
    }
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (WIDTH, HEIGHT)).into_drawing_area();
        scene.draw(&root).map_err(draw_err("SVG"))?;
        root.present().map_err(draw_err("SVG"))?;
    }

    let rgb = rasterise(&svg)?;
    let png = encode_png(&rgb, WIDTH, HEIGHT).map_err(|e| PlotError::Encode {
        message: e.to_string(),
    })?;
    Ok(Rendered { svg, png })
}

/// Maps a drawing error while rendering `format` (`"SVG"` or `"PNG"`) to [`PlotError::Draw`].
fn draw_err<E: std::error::Error + Send + Sync>(
    format: &'static str,
) -> impl FnOnce(DrawingAreaErrorKind<E>) -> PlotError {
    move |e| PlotError::Draw {
        format,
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
