//! A backend adapter that fixes two gaps in plotters' stock backends for
//! these plots: raster blits on vector and canvas backends, and text on a
//! bitmap without a font rasteriser.
//!
//! Why: the heatmap draws its cells with one `blit_bitmap`. `SVGBackend`
//! without plotters' `image` feature and `CanvasBackend` fall back to one
//! `draw_pixel` per pixel (a 600×500 plot is 300 000 `<rect>`s or canvas
//! calls). And `BitMapBackend` on native without the `ttf` feature panics
//! on any text ("The font implementation is unable to draw text").

use plotters::prelude::DrawingBackend;
use plotters_backend::{BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingErrorKind};

/// A custom blit: draws an RGB image (`size.0 × size.1`, row-major, 3 bytes
/// a pixel) with its upper-left corner at `pos`; returns `false` to let the
/// inner backend draw it instead.
pub type BlitHook<'h> = Box<dyn FnMut(BackendCoord, (u32, u32), &[u8]) -> bool + 'h>;

/// A text measurer: (text, CSS font such as `normal 12px sans-serif`) →
/// (width, height) in pixels, or `None` to fall back to the inner backend.
type TextMeasure<'h> = Box<dyn Fn(&str, &str) -> Option<(u32, u32)> + 'h>;

/// A text as a 2D canvas draws it, for a [`PlotBackend::text_hook`]: the
/// CSS font, the canvas's `textBaseline` (`top`, `middle`, `bottom`) and
/// `textAlign` (`start`, `end`, `center`), its colour, its quarter turns
/// clockwise (0 to 3) about `pos`.
#[derive(Clone, Copy)]
pub struct CanvasText<'a> {
    /// The text.
    pub text: &'a str,
    /// The CSS font, as `normal 12px sans-serif`.
    pub font: &'a str,
    /// The canvas `textBaseline` of the style's vertical anchor.
    pub baseline: &'static str,
    /// The canvas `textAlign` of the style's horizontal anchor.
    pub align: &'static str,
    /// The colour.
    pub color: BackendColor,
    /// Quarter turns clockwise about `pos`.
    pub quarter_turns: u8,
    /// Where the anchor is.
    pub pos: BackendCoord,
}

/// A custom text drawer: returns `false` to let the inner backend draw it.
type TextHook<'h> = Box<dyn FnMut(&CanvasText<'_>) -> bool + 'h>;

/// The CSS font of a text style: `style size px family`.
fn css_font<S: BackendTextStyle>(style: &S) -> String {
    format!("{} {}px {}", style.style().as_str(), style.size(), style.family().as_str())
}

enum Blit<'h> {
    Native,
    Rects,
    Hook(BlitHook<'h>),
}

/// Wraps any [`DrawingBackend`]; every call goes to the inner backend
/// except `blit_bitmap` (and `draw_text` after [`PlotBackend::skip_text`]
/// or with a [`PlotBackend::text_hook`]).
///
/// Use [`PlotBackend::vector`] around `SVGBackend`,
/// [`PlotBackend::without_text`] around `BitMapBackend` on native, and
/// [`PlotBackend::blit_hook`] around a canvas (the wasm module blits with
/// `putImageData`).
///
/// ```
/// use plotters::prelude::*;
/// let mut svg = String::new();
/// {
///     let root = psp3::PlotBackend::vector(SVGBackend::with_string(&mut svg, (320, 240)))
///         .into_drawing_area();
///     root.fill(&WHITE).unwrap();
/// }
/// assert!(svg.starts_with("<svg"));
/// ```
pub struct PlotBackend<'h, DB> {
    inner: DB,
    text: bool,
    blit: Blit<'h>,
    measure: Option<TextMeasure<'h>>,
    draw_text: Option<TextHook<'h>>,
}

impl<'h, DB: DrawingBackend> PlotBackend<'h, DB> {
    /// Passes everything through unchanged.
    pub fn new(inner: DB) -> Self {
        PlotBackend { inner, text: true, blit: Blit::Native, measure: None, draw_text: None }
    }

    /// For vector backends (SVG): `PlotBackend::new(inner).rects_for_bitmaps()`.
    pub fn vector(inner: DB) -> Self {
        PlotBackend::new(inner).rects_for_bitmaps()
    }

    /// For `BitMapBackend` on native: `PlotBackend::new(inner).skip_text()`.
    pub fn without_text(inner: DB) -> Self {
        PlotBackend::new(inner).skip_text()
    }

    /// A bitmap becomes one filled rectangle per run of equal pixels in a
    /// band of identical rows, so a heatmap costs about one rectangle per
    /// cell instead of one per pixel. Rectangles span `[x0, x1) × [y0, y1)`
    /// as SVG and canvas draw them.
    pub fn rects_for_bitmaps(mut self) -> Self {
        self.blit = Blit::Rects;
        self
    }

    /// Text is measured (so the layout matches the other backends) but not
    /// drawn. Needed for backends without a font rasteriser: plotters'
    /// built-in font on native (no `ttf` feature) panics when it draws.
    pub fn skip_text(mut self) -> Self {
        self.text = false;
        self
    }

    /// A custom blit (see [`BlitHook`]); the wasm module blits to the
    /// canvas with `putImageData`.
    pub fn blit_hook(mut self, hook: impl FnMut(BackendCoord, (u32, u32), &[u8]) -> bool + 'h) -> Self {
        self.blit = Blit::Hook(Box::new(hook));
        self
    }

    /// Measures text with `measure` instead of the inner backend. On wasm,
    /// plotters measures text through a styled DOM `<span>`, which a strict
    /// Content-Security-Policy (`style-src 'self'`) blocks; the wasm module
    /// measures with the canvas' `measureText` instead.
    pub fn measure_text(mut self, measure: impl Fn(&str, &str) -> Option<(u32, u32)> + 'h) -> Self {
        self.measure = Some(Box::new(measure));
        self
    }

    /// Draws texts with `hook` (the wasm module's canvas text, which sets
    /// the canvas's font, baseline and alignment only when they change);
    /// a text it returns `false` for goes to the inner backend.
    pub fn text_hook(mut self, hook: impl FnMut(&CanvasText<'_>) -> bool + 'h) -> Self {
        self.draw_text = Some(Box::new(hook));
        self
    }

    /// The inner backend.
    pub fn into_inner(self) -> DB {
        self.inner
    }
}

impl<DB: DrawingBackend> DrawingBackend for PlotBackend<'_, DB> {
    type ErrorType = DB::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.inner.get_size()
    }

    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.ensure_prepared()
    }

    fn present(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.present()
    }

    fn draw_pixel(
        &mut self,
        point: BackendCoord,
        color: BackendColor,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_pixel(point, color)
    }

    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_line(from, to, style)
    }

    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_rect(upper_left, bottom_right, style, fill)
    }

    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_path(path, style)
    }

    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.draw_circle(center, radius, style, fill)
    }

    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        self.inner.fill_polygon(vert, style)
    }

    fn draw_text<TStyle: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &TStyle,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        if !self.text {
            return Ok(());
        }
        if let Some(hook) = &mut self.draw_text {
            use plotters_backend::text_anchor::{HPos, VPos};
            use plotters_backend::FontTransform;
            let anchor = style.anchor();
            let font = css_font(style);
            let t = CanvasText {
                text,
                font: &font,
                baseline: match anchor.v_pos {
                    VPos::Top => "top",
                    VPos::Center => "middle",
                    VPos::Bottom => "bottom",
                },
                align: match anchor.h_pos {
                    HPos::Left => "start",
                    HPos::Right => "end",
                    HPos::Center => "center",
                },
                color: style.color(),
                quarter_turns: match style.transform() {
                    FontTransform::None => 0,
                    FontTransform::Rotate90 => 1,
                    FontTransform::Rotate180 => 2,
                    FontTransform::Rotate270 => 3,
                },
                pos,
            };
            if hook(&t) {
                return Ok(());
            }
        }
        self.inner.draw_text(text, style, pos)
    }

    fn estimate_text_size<TStyle: BackendTextStyle>(
        &self,
        text: &str,
        style: &TStyle,
    ) -> Result<(u32, u32), DrawingErrorKind<Self::ErrorType>> {
        if let Some(measure) = &self.measure {
            if let Some(size) = measure(text, &css_font(style)) {
                return Ok(size);
            }
        }
        self.inner.estimate_text_size(text, style)
    }

    fn blit_bitmap(
        &mut self,
        pos: BackendCoord,
        size: (u32, u32),
        src: &[u8],
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        match &mut self.blit {
            Blit::Native => self.inner.blit_bitmap(pos, size, src),
            Blit::Hook(hook) => {
                if hook(pos, size, src) {
                    Ok(())
                } else {
                    self.inner.blit_bitmap(pos, size, src)
                }
            }
            Blit::Rects => blit_as_rects(&mut self.inner, pos, size, src),
        }
    }
}

/// The size of a CSS font such as `bold 19.5px sans-serif` in px, rounded
/// up; read by hand, as `str::parse::<f64>` would ship a float parser for
/// this alone.
#[cfg_attr(not(target_arch = "wasm32"), allow(dead_code))]
pub(crate) fn font_px(font: &str) -> Option<u32> {
    let size = font.split_whitespace().find_map(|w| w.strip_suffix("px"))?;
    let (whole, fraction) = size.split_once('.').unwrap_or((size, ""));
    let whole: u32 = whole.parse().ok()?;
    if !fraction.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    Some(whole + u32::from(fraction.bytes().any(|b| b != b'0')))
}

/// Draws an RGB image as filled rectangles: rows that are identical are
/// merged into one band, and each band into runs of equal colour.
fn blit_as_rects<DB: DrawingBackend>(
    db: &mut DB,
    (x0, y0): BackendCoord,
    (w, h): (u32, u32),
    src: &[u8],
) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
    let (w, h) = (w as usize, h as usize);
    let stride = 3 * w;
    if w == 0 || h == 0 || src.len() < stride * h {
        return Ok(());
    }
    let row = |j: usize| &src[j * stride..(j + 1) * stride];
    let mut j = 0;
    while j < h {
        let mut j_end = j + 1;
        while j_end < h && row(j_end) == row(j) {
            j_end += 1;
        }
        let band = row(j);
        let mut i = 0;
        while i < w {
            let px = &band[3 * i..3 * i + 3];
            let mut i_end = i + 1;
            while i_end < w && &band[3 * i_end..3 * i_end + 3] == px {
                i_end += 1;
            }
            let colour = BackendColor { alpha: 1.0, rgb: (px[0], px[1], px[2]) };
            db.draw_rect((x0 + i as i32, y0 + j as i32), (x0 + i_end as i32, y0 + j_end as i32), &colour, true)?;
            i = i_end;
        }
        j = j_end;
    }
    Ok(())
}
