//! PNG figures with `plotters` (bitmap backend, embedded font).
//!
//! * [`line_plot`]: x–y curves (convergence histories, pressure/aperture
//!   profiles, ...), linear or logarithmic axes, one distinct colour per
//!   series, legend box placed in the emptiest corner.
//! * [`segment_plot`]: fracture geometry as coloured line segments with an
//!   **equal aspect ratio** (one metre in x is as many pixels as one metre
//!   in y).
//! * [`segment_grid`]: several geometries (a parameter sweep) in a grid of
//!   equal-aspect panels sharing one bounding box, with one legend strip.
//!
//! # Data handling
//!
//! Axis ranges come from the data plus a 5 % margin (in log space for log
//! axes). Non-finite points are skipped, as are non-positive values on a log
//! axis; a line is broken (not bridged) where points were skipped. Only when
//! nothing at all is plottable is an [`OutputError::Plot`] returned — never a
//! panic.
//!
//! # Fonts
//!
//! Text is rendered with DejaVu Sans embedded from
//! `assets/DejaVuSans.ttf` (via `include_bytes!`) and registered with
//! plotters' `ab_glyph` backend once per process, so no fontconfig or system
//! fonts are needed. When copying this module into another crate, copy the
//! `assets/` folder next to that crate's `Cargo.toml` too.
//!
//! Files are rendered to a temporary sibling and renamed into place, and the
//! path must end in `.png`.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::coord::ranged1d::{AsRangedCoord, Ranged, ValueFormatter};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::vtu::{temp_sibling, OutputError};

/// Drawing style of a [`Series`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SeriesStyle {
    #[default]
    Line,
    Markers,
    LineMarkers,
    Dashed,
}

/// One curve of a [`PlotSpec`]. An empty `label` keeps it out of the legend.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub style: SeriesStyle,
}

impl Series {
    pub fn new(label: impl Into<String>, points: Vec<(f64, f64)>, style: SeriesStyle) -> Self {
        Series {
            label: label.into(),
            points,
            style,
        }
    }
}

/// Everything [`line_plot`] needs.
#[derive(Debug, Clone, PartialEq)]
pub struct PlotSpec {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub log_x: bool,
    pub log_y: bool,
    pub series: Vec<Series>,
    /// Image size in pixels (each within 100..=10000).
    pub width: u32,
    pub height: u32,
}

impl PlotSpec {
    /// Linear axes, no series, 900 x 600 pixels.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        PlotSpec {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            log_x: false,
            log_y: false,
            series: Vec::new(),
            width: 900,
            height: 600,
        }
    }
}

/// A line segment of a fracture geometry plot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    pub a: [f64; 2],
    pub b: [f64; 2],
    pub color: [u8; 3],
    /// Stroke width in pixels (0 is drawn as 1).
    pub width: u32,
}

/// Colour `i` of the palette used for series (Tableau 10, then golden-ratio
/// hues). Handy for giving segments matching colours.
pub fn palette(i: usize) -> [u8; 3] {
    const TAB10: [[u8; 3]; 10] = [
        [31, 119, 180],
        [255, 127, 14],
        [44, 160, 44],
        [214, 39, 40],
        [148, 103, 189],
        [140, 86, 75],
        [227, 119, 194],
        [127, 127, 127],
        [188, 189, 34],
        [23, 190, 207],
    ];
    if i < TAB10.len() {
        return TAB10[i];
    }
    let h = ((i - TAB10.len()) as f64 * 0.618_033_988_75 + 0.1).fract();
    hsv_to_rgb(h, 0.75, 0.8)
}

fn hsv_to_rgb(h: f64, s: f64, v: f64) -> [u8; 3] {
    let h6 = h * 6.0;
    let c = v * s;
    let x = c * (1.0 - ((h6 % 2.0) - 1.0).abs());
    let (r, g, b) = match h6 as u32 {
        0 => (c, x, 0.0),
        1 => (x, c, 0.0),
        2 => (0.0, c, x),
        3 => (0.0, x, c),
        4 => (x, 0.0, c),
        _ => (c, 0.0, x),
    };
    let m = v - c;
    let to = |f: f64| ((f + m) * 255.0).round().clamp(0.0, 255.0) as u8;
    [to(r), to(g), to(b)]
}

// ---------------------------------------------------------------------------
// Font and file plumbing

const FONT: &str = "sans-serif";
static FONT_BYTES: &[u8] = include_bytes!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/assets/DejaVuSans.ttf"
));

fn ensure_font(path: &Path) -> Result<(), OutputError> {
    static OK: OnceLock<bool> = OnceLock::new();
    let ok = *OK.get_or_init(|| {
        // Work around plotters 0.3.7's ab_glyph renderer, which places each
        // glyph's ink at the pen position, dropping the left side bearing
        // ("1 0" instead of "10"): give every glyph an invisible point at x = 0.
        let bytes: &'static [u8] = match pad_left_bearings(FONT_BYTES) {
            Some(v) => Box::leak(v.into_boxed_slice()),
            None => FONT_BYTES,
        };
        [
            FontStyle::Normal,
            FontStyle::Bold,
            FontStyle::Italic,
            FontStyle::Oblique,
        ]
        .into_iter()
        .all(|st| plotters::style::register_font(FONT, st, bytes).is_ok())
    });
    if ok {
        Ok(())
    } else {
        Err(plot_err(
            path,
            "embedded font DejaVuSans.ttf could not be loaded",
        ))
    }
}

fn be16(b: &[u8], at: usize) -> Option<u16> {
    Some(u16::from_be_bytes(b.get(at..at + 2)?.try_into().ok()?))
}

fn be32(b: &[u8], at: usize) -> Option<u32> {
    Some(u32::from_be_bytes(b.get(at..at + 4)?.try_into().ok()?))
}

/// Copy of a TrueType font in which every simple glyph whose outline starts
/// right of the origin (`xMin > 0`) gets one extra single-point contour at
/// `(0, y_last)`. Such a contour has no area, so nothing changes visually,
/// but the outline's bounding box then starts at x = 0 and a renderer that
/// places the bounding box at the pen position draws the glyph where it
/// belongs. The new `glyf` and (long-format) `loca` tables are appended and
/// the table directory and `head.indexToLocFormat` patched; returns None if
/// the font is not a plain TrueType font this code understands.
fn pad_left_bearings(font: &[u8]) -> Option<Vec<u8>> {
    let num_tables = be16(font, 4)? as usize;
    let mut dir = std::collections::HashMap::new();
    for i in 0..num_tables {
        let rec = 12 + 16 * i;
        let tag = font.get(rec..rec + 4)?;
        dir.insert(
            tag,
            (
                rec,
                be32(font, rec + 8)? as usize,
                be32(font, rec + 12)? as usize,
            ),
        );
    }
    let &(_, head, _) = dir.get(&b"head"[..])?;
    let &(_, maxp, _) = dir.get(&b"maxp"[..])?;
    let &(loca_rec, loca, _) = dir.get(&b"loca"[..])?;
    let &(glyf_rec, glyf, glyf_len) = dir.get(&b"glyf"[..])?;
    let long_loca = be16(font, head + 50)? == 1;
    let num_glyphs = be16(font, maxp + 4)? as usize;
    let offset = |g: usize| -> Option<usize> {
        if long_loca {
            Some(be32(font, loca + 4 * g)? as usize)
        } else {
            Some(2 * be16(font, loca + 2 * g)? as usize)
        }
    };
    let mut new_glyf: Vec<u8> = Vec::with_capacity(glyf_len + 8 * num_glyphs);
    let mut new_loca: Vec<u8> = Vec::with_capacity(4 * (num_glyphs + 1));
    for g in 0..num_glyphs {
        let (a, b) = (offset(g)?, offset(g + 1)?);
        let data = font.get(glyf + a..glyf + b.max(a))?;
        new_loca.extend_from_slice(&(new_glyf.len() as u32).to_be_bytes());
        match pad_glyph(data) {
            Some(patched) => new_glyf.extend_from_slice(&patched),
            None => new_glyf.extend_from_slice(data),
        }
        new_glyf.resize(new_glyf.len().div_ceil(4) * 4, 0);
    }
    new_loca.extend_from_slice(&(new_glyf.len() as u32).to_be_bytes());

    let mut out = font.to_vec();
    out.resize(out.len().div_ceil(4) * 4, 0);
    let glyf_at = out.len();
    out.extend_from_slice(&new_glyf);
    let loca_at = out.len();
    out.extend_from_slice(&new_loca);
    let put32 = |out: &mut Vec<u8>, at: usize, v: usize| {
        out[at..at + 4].copy_from_slice(&(v as u32).to_be_bytes());
    };
    put32(&mut out, glyf_rec + 8, glyf_at);
    put32(&mut out, glyf_rec + 12, new_glyf.len());
    put32(&mut out, loca_rec + 8, loca_at);
    put32(&mut out, loca_rec + 12, new_loca.len());
    out[head + 50..head + 52].copy_from_slice(&1u16.to_be_bytes());
    Some(out)
}

/// One simple glyph with an extra point at x = 0 (None: leave unchanged).
fn pad_glyph(d: &[u8]) -> Option<Vec<u8>> {
    let nc = be16(d, 0)? as i16;
    let x_min = be16(d, 2)? as i16;
    if nc <= 0 || x_min <= 0 {
        return None;
    }
    let nc = nc as usize;
    let npts = be16(d, 10 + 2 * (nc - 1))? as usize + 1;
    if npts >= u16::MAX as usize {
        return None;
    }
    let ilen = be16(d, 10 + 2 * nc)? as usize;
    let flags_at = 12 + 2 * nc + ilen;
    let mut flags = Vec::with_capacity(npts);
    let mut p = flags_at;
    while flags.len() < npts {
        let f = *d.get(p)?;
        p += 1;
        let mut rep = 1;
        if f & 0x08 != 0 {
            rep += *d.get(p)? as usize;
            p += 1;
        }
        flags.extend(std::iter::repeat_n(f, rep));
    }
    flags.truncate(npts);
    let flags_end = p;
    // Walk one coordinate array; returns (end offset, last absolute value).
    let walk = |mut p: usize, short: u8, same: u8| -> Option<(usize, i32)> {
        let mut v = 0i32;
        for &f in &flags {
            if f & short != 0 {
                let dv = *d.get(p)? as i32;
                p += 1;
                v += if f & same != 0 { dv } else { -dv };
            } else if f & same == 0 {
                v += be16(d, p)? as i16 as i32;
                p += 2;
            }
        }
        Some((p, v))
    };
    let (x_end, x_last) = walk(flags_end, 0x02, 0x10)?;
    let (y_end, _) = walk(x_end, 0x04, 0x20)?;
    if y_end > d.len() {
        return None;
    }
    let dx = i16::try_from(-x_last).ok()?;
    let mut out = Vec::with_capacity(d.len() + 8);
    out.extend_from_slice(&((nc + 1) as u16).to_be_bytes());
    out.extend_from_slice(&0i16.to_be_bytes()); // xMin
    out.extend_from_slice(&d[4..10]); // yMin, xMax, yMax
    out.extend_from_slice(&d[10..10 + 2 * nc]);
    out.extend_from_slice(&(npts as u16).to_be_bytes()); // new contour: 1 point
    out.extend_from_slice(&d[10 + 2 * nc..flags_end]); // instructions + flags
    out.push(0x01 | 0x20); // on curve, 2-byte x delta, y unchanged
    out.extend_from_slice(&d[flags_end..x_end]);
    out.extend_from_slice(&dx.to_be_bytes());
    out.extend_from_slice(&d[x_end..y_end]);
    Some(out)
}

fn plot_err(path: &Path, what: impl Into<String>) -> OutputError {
    OutputError::Plot {
        path: path.to_path_buf(),
        what: what.into(),
    }
}

/// Check the path, render into a temporary `.png` next to it, rename.
fn render_png(
    path: &Path,
    size: (u32, u32),
    draw: impl FnOnce(&DrawingArea<BitMapBackend, Shift>) -> Result<(), String>,
) -> Result<(), OutputError> {
    let is_png = path
        .extension()
        .map(|e| e.eq_ignore_ascii_case("png"))
        .unwrap_or(false);
    if !is_png {
        return Err(OutputError::invalid(
            path,
            "plot file name must end in .png",
        ));
    }
    for (what, v) in [("width", size.0), ("height", size.1)] {
        if !(100..=10_000).contains(&v) {
            return Err(OutputError::invalid(
                path,
                format!("image {what} {v} px is outside 100..=10000"),
            ));
        }
    }
    ensure_font(path)?;
    let tmp: PathBuf = temp_sibling(path, Some("png"));
    let result = (|| -> Result<(), String> {
        let root = BitMapBackend::new(&tmp, size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        draw(&root)?;
        root.present().map_err(|e| e.to_string())?;
        Ok(())
    })();
    match result {
        Ok(()) => std::fs::rename(&tmp, path).map_err(|e| {
            let _ = std::fs::remove_file(&tmp);
            OutputError::io(path, e)
        }),
        Err(what) => {
            let _ = std::fs::remove_file(&tmp);
            Err(plot_err(path, what.replace('\n', " ")))
        }
    }
}

fn rgb(c: [u8; 3]) -> RGBColor {
    RGBColor(c[0], c[1], c[2])
}

/// Font size scale for an image of this size (1.0 at 900 x 600).
fn font_scale(w: u32, h: u32) -> f64 {
    ((w.min(h * 3 / 2) as f64) / 900.0).clamp(0.55, 3.0)
}

// ---------------------------------------------------------------------------
// Tick labels

fn trim_fixed(s: String) -> String {
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    if s == "-0" {
        "0".to_string()
    } else {
        s
    }
}

fn trim_sci(s: String) -> String {
    match s.split_once('e') {
        Some((m, e)) => format!("{}e{e}", trim_fixed(m.to_string())),
        None => s,
    }
}

/// Label for a linear-axis tick `v`, given the approximate tick spacing and
/// the largest magnitude on the axis.
fn fmt_tick_lin(v: f64, step: f64, mag: f64) -> String {
    if !v.is_finite() {
        return String::new();
    }
    if v.abs() <= step * 1e-9 {
        return "0".to_string();
    }
    let step_exp = step.log10().floor();
    if !(1e-3..1e5).contains(&mag) {
        let d = ((mag.log10().floor() - step_exp) as i64 + 1).clamp(0, 8) as usize;
        trim_sci(format!("{v:.d$e}"))
    } else {
        let d = (1 - step_exp as i64).clamp(0, 12) as usize;
        trim_fixed(format!("{v:.d$}"))
    }
}

/// Label for a log-axis tick.
fn fmt_tick_log(v: f64) -> String {
    if !v.is_finite() || v <= 0.0 {
        return String::new();
    }
    if (1e-3..1e5).contains(&v) {
        trim_fixed(format!("{v:.6}"))
    } else {
        trim_sci(format!("{v:.2e}"))
    }
}

/// Axis description used to build coordinates and tick labels.
#[derive(Debug, Clone, Copy)]
struct Axis {
    lo: f64,
    hi: f64,
    log: bool,
}

impl Axis {
    /// From finite (and, for log, positive) data values with a 5 % margin.
    fn from_data(min: f64, max: f64, log: bool) -> Axis {
        if log {
            let (a, b) = (min.log10(), max.log10());
            let (a, b) = if b - a < 1e-12 {
                (a - 0.5, b + 0.5)
            } else {
                (a, b)
            };
            let m = 0.05 * (b - a);
            // plotters labels a log axis at powers of ten (and multiples of the one below the
            // range): a range inside one decade (wall times of 1 200–2 200 s) would get no tick
            // label at all, so it starts at the power of ten below it
            let lo = a - m;
            let lo = if (b + m).floor() == lo.floor() {
                lo.floor()
            } else {
                lo
            };
            Axis {
                lo: 10f64.powf(lo),
                hi: 10f64.powf(b + m),
                log,
            }
        } else {
            let (a, b) = if max - min <= 1e-12 * max.abs().max(min.abs()) {
                let d = if max == 0.0 { 1.0 } else { 0.1 * max.abs() };
                (min - d, max + d)
            } else {
                (min, max)
            };
            let m = 0.05 * (b - a);
            Axis {
                lo: a - m,
                hi: b + m,
                log,
            }
        }
    }
    /// Position in [0, 1] along the axis.
    fn norm(&self, v: f64) -> f64 {
        if self.log {
            (v.log10() - self.lo.log10()) / (self.hi.log10() - self.lo.log10())
        } else {
            (v - self.lo) / (self.hi - self.lo)
        }
    }
    fn label(&self, v: f64) -> String {
        if self.log {
            fmt_tick_log(v)
        } else {
            let mag = self.lo.abs().max(self.hi.abs());
            fmt_tick_lin(v, (self.hi - self.lo) / 10.0, mag)
        }
    }
    /// Some labels typical for this axis, to size the label area.
    fn sample_labels(&self) -> Vec<String> {
        let mut out = Vec::new();
        for k in 0..=10 {
            let t = k as f64 / 10.0;
            let v = if self.log {
                10f64.powf(self.lo.log10() + t * (self.hi.log10() - self.lo.log10()))
            } else {
                self.lo + t * (self.hi - self.lo)
            };
            let v = if self.log {
                10f64.powf(v.log10().round())
            } else {
                v
            };
            out.push(self.label(v));
        }
        out
    }
}

// ---------------------------------------------------------------------------
// Line plots

/// Write an x–y line/marker plot to `path` (PNG).
pub fn line_plot(path: &Path, spec: &PlotSpec) -> Result<(), OutputError> {
    if spec.series.is_empty() {
        return Err(plot_err(path, "no series to plot"));
    }
    let ok = |x: f64, y: f64| {
        x.is_finite() && y.is_finite() && (!spec.log_x || x > 0.0) && (!spec.log_y || y > 0.0)
    };
    // Runs of consecutive plottable points, per series.
    let runs: Vec<Vec<Vec<(f64, f64)>>> = spec
        .series
        .iter()
        .map(|s| {
            let mut runs = vec![Vec::new()];
            for &(x, y) in &s.points {
                if ok(x, y) {
                    runs.last_mut().expect("non-empty").push((x, y));
                } else if !runs.last().expect("non-empty").is_empty() {
                    runs.push(Vec::new());
                }
            }
            runs.retain(|r| !r.is_empty());
            runs
        })
        .collect();
    let all = || runs.iter().flatten().flatten();
    if all().next().is_none() {
        let why = if spec.log_x || spec.log_y {
            "no finite (and, on log axes, positive) data points"
        } else {
            "no finite data points"
        };
        return Err(plot_err(path, why));
    }
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for &(x, y) in all() {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    let xa = Axis::from_data(x0, x1, spec.log_x);
    let ya = Axis::from_data(y0, y1, spec.log_y);
    let legend_pos = emptiest_corner(&runs, &xa, &ya);

    render_png(path, (spec.width, spec.height), |root| {
        // Four coordinate combinations, one generic drawing routine.
        match (spec.log_x, spec.log_y) {
            (false, false) => {
                draw_lines(root, spec, &runs, &xa, &ya, lin(&xa), lin(&ya), legend_pos)
            }
            (true, false) => {
                draw_lines(root, spec, &runs, &xa, &ya, log(&xa), lin(&ya), legend_pos)
            }
            (false, true) => {
                draw_lines(root, spec, &runs, &xa, &ya, lin(&xa), log(&ya), legend_pos)
            }
            (true, true) => draw_lines(root, spec, &runs, &xa, &ya, log(&xa), log(&ya), legend_pos),
        }
    })
}

fn lin(a: &Axis) -> RangedCoordf64 {
    (a.lo..a.hi).into()
}

fn log(a: &Axis) -> LogCoord<f64> {
    (a.lo..a.hi).log_scale().into()
}

/// The legend corner whose 35 % x 35 % box contains the fewest curve samples
/// (ties: upper right, upper left, lower right, lower left).
fn emptiest_corner(runs: &[Vec<Vec<(f64, f64)>>], xa: &Axis, ya: &Axis) -> SeriesLabelPosition {
    // (x range, y range) in normalised coordinates, in preference order.
    let corners = [
        (0.65, 1.0, 0.65, 1.0), // upper right
        (0.0, 0.35, 0.65, 1.0), // upper left
        (0.65, 1.0, 0.0, 0.35), // lower right
        (0.0, 0.35, 0.0, 0.35), // lower left
    ];
    let mut counts = [0usize; 4];
    let mut count = |u: f64, v: f64| {
        for (k, c) in corners.iter().enumerate() {
            if (c.0..=c.1).contains(&u) && (c.2..=c.3).contains(&v) {
                counts[k] += 1;
            }
        }
    };
    for run in runs.iter().flatten() {
        let pts: Vec<(f64, f64)> = run.iter().map(|&(x, y)| (xa.norm(x), ya.norm(y))).collect();
        for w in pts.windows(2) {
            for k in 0..8 {
                let t = k as f64 / 8.0;
                count(
                    w[0].0 + t * (w[1].0 - w[0].0),
                    w[0].1 + t * (w[1].1 - w[0].1),
                );
            }
        }
        if let Some(&(u, v)) = pts.last() {
            count(u, v);
        }
    }
    let best = (0..4).min_by_key(|&k| (counts[k], k)).unwrap_or(0);
    match best {
        0 => SeriesLabelPosition::UpperRight,
        1 => SeriesLabelPosition::UpperLeft,
        2 => SeriesLabelPosition::LowerRight,
        _ => SeriesLabelPosition::LowerLeft,
    }
}

#[allow(clippy::too_many_arguments)]
fn draw_lines<X, Y>(
    root: &DrawingArea<BitMapBackend, Shift>,
    spec: &PlotSpec,
    runs: &[Vec<Vec<(f64, f64)>>],
    xa: &Axis,
    ya: &Axis,
    xc: X,
    yc: Y,
    legend_pos: SeriesLabelPosition,
) -> Result<(), String>
where
    X: AsRangedCoord<Value = f64> + Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: AsRangedCoord<Value = f64> + Ranged<ValueType = f64> + ValueFormatter<f64>,
    X::CoordDescType: ValueFormatter<f64>,
    Y::CoordDescType: ValueFormatter<f64>,
{
    let e = |e: DrawingAreaErrorKind<_>| e.to_string();
    let sc = font_scale(spec.width, spec.height);
    let tick_font = (FONT, 15.0 * sc).into_font();
    let desc_font = (FONT, 19.0 * sc).into_font();
    let title_font = (FONT, 24.0 * sc).into_font();

    // Size the y label area from the widest tick label actually likely.
    let tick_style: TextStyle = tick_font.clone().into();
    let mut widest = 0u32;
    for l in ya.sample_labels() {
        widest = widest.max(root.estimate_text_size(&l, &tick_style).map_err(e)?.0);
    }
    let desc_h = (19.0 * sc * 1.3) as u32;
    let y_area = widest + desc_h + (16.0 * sc) as u32;
    let x_area = (15.0 * sc * 1.4) as u32 + desc_h + (14.0 * sc) as u32;

    let mut chart = ChartBuilder::on(root)
        .caption(&spec.title, title_font)
        .margin((14.0 * sc) as u32)
        .margin_right((28.0 * sc) as u32)
        .x_label_area_size(x_area)
        .y_label_area_size(y_area)
        .build_cartesian_2d(xc, yc)
        .map_err(e)?;
    let (xl, yl) = (*xa, *ya);
    let x_fmt = move |v: &f64| xl.label(*v);
    let y_fmt = move |v: &f64| yl.label(*v);
    chart
        .configure_mesh()
        .x_desc(spec.x_label.as_str())
        .y_desc(spec.y_label.as_str())
        .axis_desc_style(desc_font)
        .label_style(tick_font)
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .x_labels(10)
        .y_labels(10)
        .light_line_style(RGBColor(0, 0, 0).mix(0.05))
        .bold_line_style(RGBColor(0, 0, 0).mix(0.15))
        .draw()
        .map_err(e)?;

    let lw = (2.0 * sc).round().max(1.0) as u32;
    let ms = (3.5 * sc).round().max(2.0) as i32;
    let mut any_label = false;
    for (i, (s, sruns)) in spec.series.iter().zip(runs).enumerate() {
        let color = rgb(palette(i));
        let line = color.stroke_width(lw);
        let fill = color.filled();
        let has_marks = matches!(s.style, SeriesStyle::Markers | SeriesStyle::LineMarkers);
        for run in sruns {
            match s.style {
                SeriesStyle::Dashed => {
                    chart
                        .draw_series(DashedLineSeries::new(
                            run.iter().copied(),
                            (9.0 * sc) as i32,
                            (6.0 * sc) as i32,
                            line,
                        ))
                        .map_err(e)?;
                }
                SeriesStyle::Line | SeriesStyle::LineMarkers => {
                    chart
                        .draw_series(LineSeries::new(run.iter().copied(), line))
                        .map_err(e)?;
                }
                SeriesStyle::Markers => {}
            }
            if has_marks {
                chart
                    .draw_series(run.iter().map(|&p| Circle::new(p, ms, fill)))
                    .map_err(e)?;
            }
        }
        if s.label.is_empty() {
            continue;
        }
        any_label = true;
        // Legend anchor: an empty series carrying the label.
        let anno = chart
            .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
            .map_err(e)?;
        anno.label(s.label.as_str());
        let l = (24.0 * sc) as i32;
        match s.style {
            SeriesStyle::Line => {
                anno.legend(move |(x, y)| PathElement::new(vec![(x, y), (x + l, y)], line));
            }
            SeriesStyle::Dashed => {
                let d = l / 3;
                anno.legend(move |(x, y)| {
                    EmptyElement::at((x, y))
                        + PathElement::new(vec![(0, 0), (d, 0)], line)
                        + PathElement::new(vec![(2 * d, 0), (l, 0)], line)
                });
            }
            SeriesStyle::Markers => {
                anno.legend(move |(x, y)| Circle::new((x + l / 2, y), ms, fill));
            }
            SeriesStyle::LineMarkers => {
                anno.legend(move |(x, y)| {
                    EmptyElement::at((x, y))
                        + PathElement::new(vec![(0, 0), (l, 0)], line)
                        + Circle::new((l / 2, 0), ms, fill)
                });
            }
        }
    }
    if any_label {
        chart
            .configure_series_labels()
            .position(legend_pos)
            .margin((10.0 * sc) as i32)
            .legend_area_size((30.0 * sc) as i32)
            .label_font((FONT, 15.0 * sc))
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK.mix(0.6))
            .draw()
            .map_err(e)?;
    }
    Ok(())
}

// ---------------------------------------------------------------------------
// Segment (geometry) plots

/// `[xmin, ymin, xmax, ymax]` of the finite segments, or None.
fn segments_bbox(segments: &[Segment]) -> Option<[f64; 4]> {
    let mut bb: Option<[f64; 4]> = None;
    for s in segments.iter().filter(|s| seg_finite(s)) {
        for p in [s.a, s.b] {
            let b = bb.get_or_insert([p[0], p[1], p[0], p[1]]);
            b[0] = b[0].min(p[0]);
            b[1] = b[1].min(p[1]);
            b[2] = b[2].max(p[0]);
            b[3] = b[3].max(p[1]);
        }
    }
    bb
}

fn seg_finite(s: &Segment) -> bool {
    s.a.iter().chain(&s.b).all(|v| v.is_finite())
}

fn union_bbox(a: Option<[f64; 4]>, b: Option<[f64; 4]>) -> Option<[f64; 4]> {
    match (a, b) {
        (Some(a), Some(b)) => Some([
            a[0].min(b[0]),
            a[1].min(b[1]),
            a[2].max(b[2]),
            a[3].max(b[3]),
        ]),
        (a, None) => a,
        (None, b) => b,
    }
}

/// Add a uniform 5 % margin (of the larger extent); give degenerate boxes a size.
fn pad_bbox(b: [f64; 4]) -> [f64; 4] {
    let ext = (b[2] - b[0]).max(b[3] - b[1]);
    let m = if ext > 0.0 {
        0.05 * ext
    } else {
        let mag = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if mag > 0.0 {
            0.1 * mag
        } else {
            1.0
        }
    };
    [b[0] - m, b[1] - m, b[2] + m, b[3] + m]
}

fn check_bbox(path: &Path, bbox: Option<[f64; 4]>) -> Result<(), OutputError> {
    if let Some(b) = bbox {
        if !(b.iter().all(|v| v.is_finite()) && b[0] < b[2] && b[1] < b[3]) {
            return Err(OutputError::invalid(
                path,
                format!("bbox {b:?} must be finite [xmin, ymin, xmax, ymax] with xmin < xmax, ymin < ymax"),
            ));
        }
    }
    Ok(())
}

/// Grow `b` in one direction so that x and y have the same scale on a
/// `pw` x `ph` pixel plotting area.
fn equal_aspect(b: [f64; 4], pw: u32, ph: u32) -> [f64; 4] {
    let (pw, ph) = (pw.max(1) as f64, ph.max(1) as f64);
    let s = ((b[2] - b[0]) / pw).max((b[3] - b[1]) / ph);
    let (cx, cy) = (0.5 * (b[0] + b[2]), 0.5 * (b[1] + b[3]));
    let (hx, hy) = (0.5 * s * pw, 0.5 * s * ph);
    [cx - hx, cy - hy, cx + hx, cy + hy]
}

struct PanelStyle {
    sc: f64,
}

/// Draw one equal-aspect geometry panel into `area`.
fn draw_segment_panel(
    area: &DrawingArea<BitMapBackend, Shift>,
    title: &str,
    segments: &[Segment],
    bbox: [f64; 4],
    legend: &[(String, [u8; 3])],
    st: &PanelStyle,
) -> Result<(), String> {
    let e = |e: DrawingAreaErrorKind<_>| e.to_string();
    let sc = st.sc;
    let tick_font = (FONT, 14.0 * sc).into_font();
    let ax = |lo: f64, hi: f64| Axis { lo, hi, log: false };
    // y label width estimate from the (unexpanded) box, plus slack.
    let tick_style: TextStyle = tick_font.clone().into();
    let mut widest = 0u32;
    for l in ax(bbox[1], bbox[3]).sample_labels() {
        widest = widest.max(area.estimate_text_size(&l, &tick_style).map_err(e)?.0);
    }
    let desc_h = (17.0 * sc * 1.3) as u32;
    let y_area = widest + desc_h + (22.0 * sc) as u32;
    let x_area = (14.0 * sc * 1.4) as u32 + desc_h + (12.0 * sc) as u32;
    let margin = (12.0 * sc) as u32;
    let area = if title.is_empty() {
        area.clone()
    } else {
        let top = (8.0 * sc) as i32;
        area.margin(top, 0, 0, 0)
            .titled(title, (FONT, 20.0 * sc))
            .map_err(e)?
    };
    let build = |b: [f64; 4]| {
        ChartBuilder::on(&area)
            .margin(margin)
            .margin_right(margin * 2)
            .x_label_area_size(x_area)
            .y_label_area_size(y_area)
            .build_cartesian_2d(b[0]..b[2], b[1]..b[3])
    };
    // Build once to learn the exact plotting-area size, then fix the aspect.
    let (pw, ph) = build(bbox).map_err(e)?.plotting_area().dim_in_pixel();
    let b = equal_aspect(bbox, pw, ph);
    let mut chart = build(b).map_err(e)?;
    let (xl, yl) = (ax(b[0], b[2]), ax(b[1], b[3]));
    let x_fmt = move |v: &f64| xl.label(*v);
    let y_fmt = move |v: &f64| yl.label(*v);
    chart
        .configure_mesh()
        .x_desc("x (m)")
        .y_desc("y (m)")
        .axis_desc_style((FONT, 17.0 * sc))
        .label_style(tick_font)
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .light_line_style(RGBColor(0, 0, 0).mix(0.04))
        .bold_line_style(RGBColor(0, 0, 0).mix(0.12))
        .draw()
        .map_err(e)?;
    chart
        .draw_series(segments.iter().filter(|s| seg_finite(s)).map(|s| {
            PathElement::new(
                vec![(s.a[0], s.a[1]), (s.b[0], s.b[1])],
                rgb(s.color).stroke_width(s.width.max(1)),
            )
        }))
        .map_err(e)?;
    if !legend.is_empty() {
        let l = (24.0 * sc) as i32;
        let w = (3.0 * sc).round().max(1.0) as u32;
        for (name, c) in legend {
            let style = rgb(*c).stroke_width(w);
            chart
                .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())
                .map_err(e)?
                .label(name.as_str())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + l, y)], style));
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .margin((8.0 * sc) as i32)
            .legend_area_size((30.0 * sc) as i32)
            .label_font((FONT, 14.0 * sc))
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK.mix(0.6))
            .draw()
            .map_err(e)?;
    }
    Ok(())
}

/// Plot fracture geometry (line segments) with equal aspect ratio.
///
/// `bbox` is `[xmin, ymin, xmax, ymax]`; when `None` it is the segments'
/// bounding box plus a 5 % margin. The range is only ever *grown* to make the
/// aspect ratio equal. `legend` lists (label, colour) entries to explain the
/// segment colours. Non-finite segments are skipped. It is an error when no
/// finite segment remains, except that an empty `segments` with a `bbox`
/// draws an empty frame.
pub fn segment_plot(
    path: &Path,
    title: &str,
    segments: &[Segment],
    bbox: Option<[f64; 4]>,
    legend: &[(String, [u8; 3])],
) -> Result<(), OutputError> {
    check_bbox(path, bbox)?;
    let data = segments_bbox(segments);
    if data.is_none() && (bbox.is_none() || segments.iter().any(|s| !seg_finite(s))) {
        return Err(plot_err(path, "no finite segments to plot"));
    }
    let b = match bbox {
        Some(b) => b,
        None => pad_bbox(data.expect("checked above")),
    };
    // Image size follows the geometry's aspect ratio (clamped).
    let aspect = ((b[3] - b[1]) / (b[2] - b[0])).clamp(0.4, 1.6);
    let (w, h) = if aspect <= 1.0 {
        (1000, (880.0 * aspect) as u32 + 150)
    } else {
        ((880.0 / aspect) as u32 + 120, 1030)
    };
    render_png(path, (w, h), |root| {
        draw_segment_panel(root, title, segments, b, legend, &PanelStyle { sc: 1.0 })
    })
}

/// A grid of geometry panels (parameter sweeps), `ncols` per row, all with the
/// same bounding box (`bbox`, or the union of all panels' segments plus 5 %),
/// so they can be compared directly. A legend strip is drawn once at the
/// bottom when `legend` is not empty.
pub fn segment_grid(
    path: &Path,
    panels: &[(String, Vec<Segment>)],
    ncols: usize,
    bbox: Option<[f64; 4]>,
    legend: &[(String, [u8; 3])],
) -> Result<(), OutputError> {
    check_bbox(path, bbox)?;
    if panels.is_empty() {
        return Err(plot_err(path, "no panels to plot"));
    }
    if ncols == 0 {
        return Err(OutputError::invalid(path, "ncols must be at least 1"));
    }
    let data = panels
        .iter()
        .fold(None, |acc, (_, segs)| union_bbox(acc, segments_bbox(segs)));
    let b = match (bbox, data) {
        (Some(b), _) => b,
        (None, Some(d)) => pad_bbox(d),
        (None, None) => return Err(plot_err(path, "no finite segments in any panel")),
    };
    let ncols = ncols.min(panels.len());
    let nrows = panels.len().div_ceil(ncols);
    let aspect = ((b[3] - b[1]) / (b[2] - b[0])).clamp(0.5, 1.5);
    let pw = 460u32;
    let ph = (360.0 * aspect) as u32 + 110;
    let strip = if legend.is_empty() { 0 } else { 50 };
    let (w, h) = (pw * ncols as u32, ph * nrows as u32 + strip);
    let (w, h) = (w.clamp(100, 10_000), h.clamp(100, 10_000));
    render_png(path, (w, h), |root| {
        let e = |e: DrawingAreaErrorKind<_>| e.to_string();
        let (main, bottom) = root.split_vertically(h - strip);
        let areas = main.split_evenly((nrows, ncols));
        let st = PanelStyle { sc: 0.8 };
        for ((title, segs), area) in panels.iter().zip(&areas) {
            draw_segment_panel(area, title, segs, b, &[], &st)?;
        }
        if !legend.is_empty() {
            let font: TextStyle = (FONT, 17.0).into_font().into();
            let mut widths = Vec::new();
            for (name, _) in legend {
                widths.push(bottom.estimate_text_size(name, &font).map_err(e)?.0 as i32);
            }
            let item = |k: usize| 30 + 8 + widths[k] + 28;
            let total: i32 = (0..legend.len()).map(item).sum();
            let mut x = ((w as i32 - total) / 2).max(10);
            let y = strip as i32 / 2;
            for (k, (name, c)) in legend.iter().enumerate() {
                bottom
                    .draw(&PathElement::new(
                        vec![(x, y), (x + 30, y)],
                        rgb(*c).stroke_width(3),
                    ))
                    .map_err(e)?;
                bottom
                    .draw(&Text::new(
                        name.clone(),
                        (x + 38, y),
                        font.clone().pos(plotters::style::text_anchor::Pos::new(
                            plotters::style::text_anchor::HPos::Left,
                            plotters::style::text_anchor::VPos::Center,
                        )),
                    ))
                    .map_err(e)?;
                x += item(k);
            }
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tmpdir(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("mf_output_plot_{tag}_{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    fn assert_png(p: &Path) {
        let bytes = std::fs::read(p).unwrap();
        assert!(
            bytes.len() > 1000,
            "{} is only {} bytes",
            p.display(),
            bytes.len()
        );
        assert_eq!(
            &bytes[..8],
            b"\x89PNG\r\n\x1a\n",
            "{} is not a PNG",
            p.display()
        );
    }

    fn frac_segments() -> Vec<Segment> {
        let mut v = Vec::new();
        for k in 0..20 {
            let t0 = k as f64 / 20.0;
            let t1 = (k + 1) as f64 / 20.0;
            v.push(Segment {
                a: [-5.0 + 10.0 * t0, 0.3 * (t0 * 6.0).sin()],
                b: [-5.0 + 10.0 * t1, 0.3 * (t1 * 6.0).sin()],
                color: palette(3),
                width: 3,
            });
        }
        v.push(Segment {
            a: [2.0, -2.0],
            b: [3.0, 2.5],
            color: palette(0),
            width: 2,
        });
        v
    }

    fn example_line_spec() -> PlotSpec {
        let mut spec = PlotSpec::new("Newton convergence", "iteration", "residual norm");
        spec.log_y = true;
        spec.series = vec![
            Series::new(
                "step 1",
                (0..8)
                    .map(|i| (i as f64, 10f64.powf(-(i as f64) * 1.5)))
                    .collect(),
                SeriesStyle::LineMarkers,
            ),
            Series::new(
                "step 2",
                (0..6)
                    .map(|i| (i as f64, 3.0 * 10f64.powf(-(i as f64) * 2.0)))
                    .collect(),
                SeriesStyle::Dashed,
            ),
            Series::new(
                "tolerance",
                vec![(0.0, 1e-10), (7.0, 1e-10)],
                SeriesStyle::Line,
            ),
            Series::new(
                "line search",
                vec![(1.0, 0.5), (2.0, 0.02), (3.0, f64::NAN), (4.0, 1e-5)],
                SeriesStyle::Markers,
            ),
        ];
        spec
    }

    #[test]
    fn line_plot_linear_and_log() {
        let d = tmpdir("line");
        let p = d.join("conv.png");
        line_plot(&p, &example_line_spec()).unwrap();
        assert_png(&p);

        let mut spec = PlotSpec::new("Profile", "x [m]", "p [Pa]");
        spec.series = vec![Series::new(
            "p",
            (0..50)
                .map(|i| (i as f64 * 0.1, 1e6 * (i as f64 * 0.2).cos()))
                .collect(),
            SeriesStyle::Line,
        )];
        let p2 = d.join("lin.png");
        line_plot(&p2, &spec).unwrap();
        assert_png(&p2);
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn log_log_with_zeros_and_nan_does_not_panic() {
        let d = tmpdir("loglog");
        let mut spec = PlotSpec::new("log-log", "h", "error");
        spec.log_x = true;
        spec.log_y = true;
        spec.series = vec![
            Series::new(
                "with zeros",
                vec![
                    (0.0, 1.0),
                    (0.1, 0.0),
                    (0.2, 0.04),
                    (0.4, 0.16),
                    (-1.0, 3.0),
                    (0.8, f64::NAN),
                ],
                SeriesStyle::LineMarkers,
            ),
            Series::new("all zero", vec![(0.0, 0.0), (1.0, 0.0)], SeriesStyle::Line),
        ];
        let p = d.join("loglog.png");
        line_plot(&p, &spec).unwrap();
        assert_png(&p);

        // Single positive point: degenerate ranges are widened, no panic.
        spec.series = vec![Series::new("one", vec![(1.0, 1.0)], SeriesStyle::Markers)];
        line_plot(&p, &spec).unwrap();
        assert_png(&p);
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn empty_or_all_nan_is_an_error() {
        let d = tmpdir("empty");
        let p = d.join("e.png");
        let mut spec = PlotSpec::new("t", "x", "y");
        let err = line_plot(&p, &spec).unwrap_err();
        assert!(matches!(err, OutputError::Plot { .. }));
        assert!(err.to_string().contains("e.png"));
        spec.series = vec![Series::new(
            "nan",
            vec![(f64::NAN, 1.0), (1.0, f64::INFINITY)],
            SeriesStyle::Line,
        )];
        assert!(line_plot(&p, &spec).is_err());
        spec.series = vec![Series::new("empty", vec![], SeriesStyle::Line)];
        assert!(line_plot(&p, &spec).is_err());
        spec.log_y = true;
        spec.series = vec![Series::new(
            "neg",
            vec![(1.0, -1.0), (2.0, 0.0)],
            SeriesStyle::Line,
        )];
        assert!(line_plot(&p, &spec)
            .unwrap_err()
            .to_string()
            .contains("positive"));
        assert!(!p.exists());

        let bad = Segment {
            a: [f64::NAN, 0.0],
            b: [1.0, 1.0],
            color: [0, 0, 0],
            width: 1,
        };
        assert!(segment_plot(&p, "t", &[], None, &[]).is_err());
        assert!(segment_plot(&p, "t", &[bad], None, &[]).is_err());
        assert!(segment_grid(&p, &[], 2, None, &[]).is_err());
        assert!(segment_grid(&p, &[("a".into(), vec![])], 2, None, &[]).is_err());
        assert!(segment_grid(&p, &[("a".into(), vec![bad])], 0, None, &[]).is_err());
        assert!(segment_plot(&p, "t", &[bad], Some([0.0, 0.0, 0.0, 1.0]), &[]).is_err());
        // Wrong extension / absurd size.
        let q = d.join("x.jpg");
        assert!(matches!(
            segment_plot(&q, "t", &frac_segments(), None, &[]),
            Err(OutputError::Invalid { .. })
        ));
        spec.width = 10;
        spec.series = vec![Series::new("ok", vec![(1.0, 1.0)], SeriesStyle::Line)];
        assert!(matches!(
            line_plot(&p, &spec),
            Err(OutputError::Invalid { .. })
        ));
        assert!(
            std::fs::read_dir(&d).unwrap().next().is_none(),
            "no files, no temp files left"
        );
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn segment_plots() {
        let d = tmpdir("seg");
        let legend = vec![
            ("hydraulic fracture".to_string(), palette(3)),
            ("natural fracture".to_string(), palette(0)),
        ];
        let p = d.join("geom.png");
        segment_plot(&p, "Fracture geometry", &frac_segments(), None, &legend).unwrap();
        assert_png(&p);
        // Horizontal-only geometry (zero y extent) and a fixed bbox.
        let flat = vec![Segment {
            a: [0.0, 0.0],
            b: [1.0, 0.0],
            color: [0, 0, 0],
            width: 0,
        }];
        segment_plot(&p, "flat", &flat, None, &[]).unwrap();
        segment_plot(&p, "", &flat, Some([-1.0, -1.0, 2.0, 1.0]), &[]).unwrap();
        assert_png(&p);

        let panels: Vec<(String, Vec<Segment>)> = (0..5)
            .map(|k| {
                let segs = frac_segments()
                    .into_iter()
                    .map(|mut s| {
                        s.a[1] *= k as f64;
                        s.b[1] *= k as f64;
                        s
                    })
                    .collect();
                (format!("amplitude x{k}"), segs)
            })
            .chain(std::iter::once(("empty case".to_string(), vec![])))
            .collect();
        let g = d.join("grid.png");
        segment_grid(&g, &panels, 3, None, &legend).unwrap();
        assert_png(&g);
        let _ = std::fs::remove_dir_all(&d);
    }

    /// A triangle glyph (100,0) (200,0) (150,100), 2-byte coordinates.
    fn triangle_glyph() -> Vec<u8> {
        let mut g = Vec::new();
        for v in [1i16, 100, 0, 200, 100] {
            g.extend_from_slice(&v.to_be_bytes()); // contours, bbox
        }
        g.extend_from_slice(&2u16.to_be_bytes()); // endPts
        g.extend_from_slice(&0u16.to_be_bytes()); // no instructions
        g.extend_from_slice(&[0x01, 0x01, 0x01]); // on-curve, long x and y
        for dx in [100i16, 100, -50] {
            g.extend_from_slice(&dx.to_be_bytes());
        }
        for dy in [0i16, 0, 100] {
            g.extend_from_slice(&dy.to_be_bytes());
        }
        g
    }

    #[test]
    fn glyph_padding_adds_point_at_origin() {
        let g = triangle_glyph();
        let p = pad_glyph(&g).expect("simple glyph with xMin > 0");
        assert_eq!(be16(&p, 0), Some(2)); // one more contour
        assert_eq!(be16(&p, 2), Some(0)); // xMin = 0
        assert_eq!(&p[4..10], &g[4..10]);
        assert_eq!((be16(&p, 10), be16(&p, 12)), (Some(2), Some(3))); // endPts 2, 3
        assert_eq!(be16(&p, 14), Some(0));
        assert_eq!(&p[16..20], &[0x01, 0x01, 0x01, 0x21]);
        let xs: Vec<i16> = (0..4)
            .map(|k| be16(&p, 20 + 2 * k).unwrap() as i16)
            .collect();
        assert_eq!(xs, [100, 100, -50, -150]); // last point back to x = 0
        let ys: Vec<i16> = (0..3)
            .map(|k| be16(&p, 28 + 2 * k).unwrap() as i16)
            .collect();
        assert_eq!(ys, [0, 0, 100]); // y unchanged ("same" flag, no bytes)
        assert_eq!(p.len(), 34);
        // Glyphs already touching x <= 0, composites and empty data are left alone.
        let mut at0 = g.clone();
        at0[2..4].copy_from_slice(&0i16.to_be_bytes());
        assert!(pad_glyph(&at0).is_none());
        let mut composite = g.clone();
        composite[0..2].copy_from_slice(&(-1i16).to_be_bytes());
        assert!(pad_glyph(&composite).is_none());
        assert!(pad_glyph(&[]).is_none());
        assert!(pad_glyph(&g[..15]).is_none());
    }

    #[test]
    fn embedded_font_is_patched_and_registers() {
        let patched = pad_left_bearings(FONT_BYTES).expect("DejaVuSans is plain TrueType");
        assert!(patched.len() > FONT_BYTES.len());
        ensure_font(Path::new("x.png")).unwrap();
    }

    #[test]
    fn helpers() {
        assert_eq!(fmt_tick_lin(0.30000000000000004, 0.1, 1.0), "0.3");
        assert_eq!(fmt_tick_lin(-2.0e-17, 0.1, 1.0), "0");
        assert_eq!(fmt_tick_lin(2_500_000.0, 500_000.0, 5e6), "2.5e6");
        assert_eq!(fmt_tick_lin(1.0002, 0.0001, 1.0), "1.0002");
        assert_eq!(fmt_tick_log(1e-10), "1e-10");
        assert_eq!(fmt_tick_log(0.01), "0.01");
        assert_eq!(fmt_tick_log(100.0), "100");
        let b = equal_aspect([0.0, 0.0, 10.0, 1.0], 500, 500);
        assert!((b[3] - b[1] - 10.0).abs() < 1e-12 && (b[2] - b[0] - 10.0).abs() < 1e-12);
        let b = equal_aspect([0.0, 0.0, 1.0, 1.0], 800, 400);
        assert!(((b[2] - b[0]) / (b[3] - b[1]) - 2.0).abs() < 1e-12);
        assert_ne!(palette(10), palette(11));
        let a = Axis::from_data(1e-10, 1.0, true);
        assert!(a.lo < 1e-10 && a.hi > 1.0);
        // a log range inside one decade reaches down to the power of ten below it, so that
        // plotters has a key point (a label) on it; one that spans a power keeps its margin
        let a = Axis::from_data(1217.0, 2196.0, true);
        assert!(a.lo == 1000.0 && a.hi > 2196.0 && a.hi < 2500.0, "{a:?}");
        let coord: LogCoord<f64> = (a.lo..a.hi).log_scale().into();
        assert!(
            coord.key_points(10).len() >= 2,
            "{:?}",
            coord.key_points(10)
        );
        let a = Axis::from_data(800.0, 2196.0, true);
        assert!(a.lo < 800.0 && a.lo > 700.0, "{a:?}");
    }
}
