//! PNG charts for people: titles, axis labels with units, legends and a
//! readable font.
//!
//! Text is drawn with DejaVu Sans, embedded in the binary
//! (`assets/fonts/DejaVuSans.ttf`, Bitstream Vera licence in
//! `assets/fonts/LICENSE-DejaVu`) and registered with plotters' `ab_glyph`
//! backend, so no system font or fontconfig is needed.

use std::path::Path;
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::{register_font, FontStyle};

/// The embedded font.
static DEJAVU_SANS: &[u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");

/// The family name the charts use.
pub const FONT: &str = "sans-serif";

/// Registers the embedded font as [`FONT`] (once; every drawing calls it first).
pub fn ensure_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        for style in [FontStyle::Normal, FontStyle::Bold, FontStyle::Italic, FontStyle::Oblique] {
            if register_font(FONT, style, DEJAVU_SANS).is_err() {
                // The embedded file is a valid TTF; this cannot happen.
                eprintln!("rotorbed: the embedded font could not be registered");
            }
        }
    });
}

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Style {
    /// A solid line through the points (a non-finite point breaks it).
    Line,
    /// A dot at each point.
    Points,
    /// A small dot at each point (many points: bifurcation diagrams).
    Dots,
    /// A dashed line through the points.
    Dashed,
    /// A thin grey line, out of the legend and the palette (a polar
    /// plot's circles).
    Grid,
}

/// One named set of points.
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend entry (an empty name keeps the series out of the legend).
    pub name: String,
    /// `(x, y)` in the chart's units; non-finite points are skipped.
    pub points: Vec<(f64, f64)>,
    /// How to draw it.
    pub style: Style,
}

impl Series {
    /// A series from its parts.
    pub fn new(name: impl Into<String>, points: Vec<(f64, f64)>, style: Style) -> Self {
        Series { name: name.into(), points, style }
    }
}

/// An x–y chart.
#[derive(Clone, Debug)]
pub struct Chart<'a> {
    /// Title above the plot.
    pub title: &'a str,
    /// x-axis label, with its unit, e.g. `"time (s)"`.
    pub x_label: &'a str,
    /// y-axis label, with its unit.
    pub y_label: &'a str,
    /// The series, drawn in order, coloured from a fixed palette.
    pub series: Vec<Series>,
    /// x range; `None` fits the data (with a small margin).
    pub x_range: Option<(f64, f64)>,
    /// y range; `None` fits the data (with a small margin).
    pub y_range: Option<(f64, f64)>,
    /// One unit on x is as long as one unit on y (orbits): a square
    /// picture whose ranges are widened to match.
    pub equal_aspect: bool,
}

/// Tableau-10 colours, readable on white.
const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// The colour of series `i`.
pub fn series_colour(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

const WIDTH: u32 = 1200;
const HEIGHT: u32 = 800;
const SQUARE: u32 = 1000;
const MARGIN: u32 = 20;
const X_LABEL_AREA: u32 = 70;
const Y_LABEL_AREA: u32 = 110;
const TITLE_SIZE: u32 = 30;
const LABEL_SIZE: u32 = 22;
const TICK_SIZE: u32 = 18;
/// Height the title takes (text plus padding).
const TITLE_AREA: u32 = 50;

fn err<E: std::fmt::Display>(path: &Path) -> impl Fn(E) -> String + '_ {
    move |e| format!("cannot draw {}: {e}", path.display())
}

/// Bounds of the finite values, or `None`.
fn bounds(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    (lo <= hi).then_some((lo, hi))
}

/// A range with a margin of `pad` of its span on each side, never empty.
fn padded(range: Option<(f64, f64)>, pad: f64) -> (f64, f64) {
    let (lo, hi) = range.unwrap_or((0.0, 1.0));
    let span = hi - lo;
    if span > 0.0 && span.is_finite() {
        (lo - pad * span, hi + pad * span)
    } else {
        let half = if lo.abs() > 0.0 { 0.05 * lo.abs() } else { 1.0 };
        (lo - half, hi + half)
    }
}

/// Number of decimals that show ticks over `span` distinctly.
fn decimals(span: f64) -> usize {
    if span.is_nan() || span <= 0.0 || !span.is_finite() {
        return 2;
    }
    let step = span / 10.0;
    (-step.log10().floor()).clamp(0.0, 12.0) as usize
}

/// A tick label: fixed point with enough decimals, or scientific for
/// very large or very small numbers.
fn tick_label(v: f64, span: f64) -> String {
    let scale = v.abs().max(span);
    if scale != 0.0 && !(1e-3..1e6).contains(&scale) {
        format!("{v:.1e}")
    } else {
        let s = format!("{:.*}", decimals(span), v);
        if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
            s[1..].to_string()
        } else {
            s
        }
    }
}

/// Splits points at non-finite entries into runs of finite points.
fn finite_runs(points: &[(f64, f64)]) -> Vec<Vec<(f64, f64)>> {
    let mut runs = vec![Vec::new()];
    for &(x, y) in points {
        if x.is_finite() && y.is_finite() {
            runs.last_mut().expect("non-empty").push((x, y));
        } else if !runs.last().expect("non-empty").is_empty() {
            runs.push(Vec::new());
        }
    }
    runs.retain(|r| !r.is_empty());
    runs
}

/// Draws `title` centred in `area` (`w` pixels wide), shrinking the font
/// until it fits.
fn draw_title(
    area: &DrawingArea<BitMapBackend<'_>, Shift>,
    title: &str,
    w: u32,
) -> Result<(), DrawingAreaErrorKind<<BitMapBackend<'static> as DrawingBackend>::ErrorType>> {
    let mut size = TITLE_SIZE;
    while size > 12 {
        let (tw, _) = area.estimate_text_size(title, &(FONT, size).into_text_style(area))?;
        if tw + 40 <= w {
            break;
        }
        size -= 1;
    }
    let centre = plotters::style::text_anchor::Pos::new(
        plotters::style::text_anchor::HPos::Center,
        plotters::style::text_anchor::VPos::Center,
    );
    area.draw(&Text::new(
        title.to_string(),
        ((w / 2) as i32, (TITLE_AREA / 2) as i32),
        (FONT, size).into_font().color(&BLACK).pos(centre),
    ))
}

/// Pixels per unit of x and of y in a plot area of `dim` pixels.
fn pixel_scale(dim: (u32, u32), x: (f64, f64), y: (f64, f64)) -> (f64, f64) {
    (dim.0 as f64 / (x.1 - x.0), dim.1 as f64 / (y.1 - y.0))
}

/// Cuts a polyline into dashes `on` pixels long with gaps of `off` pixels
/// (lengths measured on screen through `scale`, pixels per unit), in data
/// coordinates so that the chart clips them.
fn dash(points: &[(f64, f64)], scale: (f64, f64), on: f64, off: f64) -> Vec<Vec<(f64, f64)>> {
    let mut out = Vec::new();
    let mut current: Vec<(f64, f64)> = Vec::new();
    let mut solid = true;
    let mut left = on;
    if let Some(&p) = points.first() {
        current.push(p);
    }
    for w in points.windows(2) {
        let (mut a, b) = (w[0], w[1]);
        loop {
            let d = ((b.0 - a.0) * scale.0).hypot((b.1 - a.1) * scale.1);
            if d.is_nan() || d <= 0.0 || !d.is_finite() {
                break;
            }
            if left >= d {
                left -= d;
                if solid {
                    current.push(b);
                }
                break;
            }
            let t = left / d;
            a = (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
            if solid {
                current.push(a);
                out.push(std::mem::take(&mut current));
                left = off;
            } else {
                current.push(a);
                left = on;
            }
            solid = !solid;
        }
    }
    if solid && current.len() > 1 {
        out.push(current);
    }
    out
}

/// A text drawn at a point of a chart, in its units (a speed by a point
/// of a locus, a circle's radius).
#[derive(Clone, Debug)]
pub struct Note {
    /// Where, in the chart's units.
    pub at: (f64, f64),
    /// What.
    pub text: String,
}

/// One panel of a picture of several: a chart and its notes.
#[derive(Clone, Debug)]
pub struct Panel<'a> {
    /// The chart (its title is the panel's).
    pub chart: Chart<'a>,
    /// Texts on it.
    pub notes: Vec<Note>,
}

/// Draws `chart` as a PNG at `path` (1200 × 800, or 1000 × 1000 with
/// `equal_aspect`).
pub fn line_chart(path: &Path, chart: &Chart) -> Result<(), String> {
    ensure_font();
    let (w, h) = if chart.equal_aspect { (SQUARE, SQUARE) } else { (WIDTH, HEIGHT) };
    let root = BitMapBackend::new(path, (w, h)).into_drawing_area();
    root.fill(&WHITE).map_err(err(path))?;
    draw_chart(&root, chart, &[]).map_err(err(path))?;
    root.present().map_err(err(path))?;
    Ok(())
}

/// Draws `panels` as a PNG at `path`: a grid of `columns` panels each
/// `size` pixels, under the picture's `title`.
pub fn panels(path: &Path, title: &str, columns: usize, size: (u32, u32), panels: &[Panel]) -> Result<(), String> {
    ensure_font();
    let columns = columns.max(1);
    let rows = panels.len().div_ceil(columns).max(1);
    let (w, h) = (size.0 * columns as u32, size.1 * rows as u32 + TITLE_AREA);
    let root = BitMapBackend::new(path, (w, h)).into_drawing_area();
    root.fill(&WHITE).map_err(err(path))?;
    let (title_area, body) = root.split_vertically(TITLE_AREA);
    draw_title(&title_area, title, w).map_err(err(path))?;
    for (area, panel) in body.split_evenly((rows, columns)).iter().zip(panels) {
        draw_chart(area, &panel.chart, &panel.notes).map_err(err(path))?;
    }
    root.present().map_err(err(path))?;
    Ok(())
}

/// Draws `chart` with its `notes` in `area`.
fn draw_chart(area: &DrawingArea<BitMapBackend<'_>, Shift>, chart: &Chart, notes: &[Note]) -> Result<(), String> {
    let fail = |e: &dyn std::fmt::Display| e.to_string();
    let (w, h) = area.dim_in_pixel();
    let all =
        || chart.series.iter().flat_map(|s| s.points.iter().copied()).filter(|p| p.0.is_finite() && p.1.is_finite());
    let mut x_range = chart.x_range.unwrap_or_else(|| padded(bounds(all().map(|p| p.0)), 0.02));
    let mut y_range = chart.y_range.unwrap_or_else(|| padded(bounds(all().map(|p| p.1)), 0.05));
    for r in [&mut x_range, &mut y_range] {
        if r.1.partial_cmp(&r.0) != Some(std::cmp::Ordering::Greater) {
            *r = padded(Some((r.0.min(r.1), r.0.max(r.1))), 0.05);
        }
    }
    if chart.equal_aspect {
        // Plot area in pixels (see the margins below); widen the range
        // whose units per pixel are smaller.
        let pw = (w - 2 * MARGIN - Y_LABEL_AREA) as f64;
        let ph = (h - 2 * MARGIN - X_LABEL_AREA - TITLE_AREA) as f64;
        let upp = ((x_range.1 - x_range.0) / pw).max((y_range.1 - y_range.0) / ph);
        let widen = |r: (f64, f64), px: f64| {
            let c = 0.5 * (r.0 + r.1);
            (c - 0.5 * upp * px, c + 0.5 * upp * px)
        };
        x_range = widen(x_range, pw);
        y_range = widen(y_range, ph);
    }

    let (title_area, body) = area.split_vertically(TITLE_AREA);
    draw_title(&title_area, chart.title, w).map_err(|e| fail(&e))?;

    let mut ctx = ChartBuilder::on(&body)
        .margin(MARGIN)
        .x_label_area_size(X_LABEL_AREA)
        .y_label_area_size(Y_LABEL_AREA)
        .build_cartesian_2d(x_range.0..x_range.1, y_range.0..y_range.1)
        .map_err(|e| fail(&e))?;
    let (xs, ys) = (x_range.1 - x_range.0, y_range.1 - y_range.0);
    let x_fmt = move |v: &f64| tick_label(*v, xs);
    let y_fmt = move |v: &f64| tick_label(*v, ys);
    ctx.configure_mesh()
        .x_desc(chart.x_label)
        .y_desc(chart.y_label)
        .axis_desc_style((FONT, LABEL_SIZE))
        .label_style((FONT, TICK_SIZE))
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .x_labels(10)
        .y_labels(10)
        .light_line_style(RGBColor(235, 235, 235))
        .bold_line_style(RGBColor(210, 210, 210))
        .draw()
        .map_err(|e| fail(&e))?;

    let mut any_legend = false;
    let mut coloured = 0;
    for s in &chart.series {
        let colour = if s.style == Style::Grid { RGBColor(170, 170, 170) } else { series_colour(coloured) };
        coloured += usize::from(s.style != Style::Grid);
        let legend_style = match s.style {
            Style::Points | Style::Dots => colour.filled(),
            _ => colour.stroke_width(3),
        };
        // Each style draws its runs; the first draw of a series carries
        // the legend entry.
        let mut labelled = false;
        let mut label = |anno: &mut plotters::chart::SeriesAnno<'_, BitMapBackend<'_>>| {
            if !labelled && !s.name.is_empty() && s.style != Style::Grid {
                labelled = true;
                any_legend = true;
                let st = legend_style;
                match s.style {
                    Style::Points | Style::Dots => {
                        anno.label(s.name.clone()).legend(move |(x, y)| Circle::new((x + 10, y), 4, st));
                    }
                    _ => {
                        anno.label(s.name.clone())
                            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 22, y)], st));
                    }
                }
            }
        };
        match s.style {
            Style::Points | Style::Dots => {
                let radius = if s.style == Style::Dots { 2 } else { 3 };
                let pts: Vec<_> = s.points.iter().copied().filter(|p| p.0.is_finite() && p.1.is_finite()).collect();
                let anno = ctx
                    .draw_series(pts.into_iter().map(|p| Circle::new(p, radius, colour.filled())))
                    .map_err(|e| fail(&e))?;
                label(anno);
            }
            Style::Line | Style::Grid => {
                // Segment by segment: plotters joins a thick polyline with
                // mitres, which spike where the line turns back sharply.
                for run in finite_runs(&s.points) {
                    let style = colour.stroke_width(if s.style == Style::Grid { 1 } else { 2 });
                    let segments: Vec<_> = if run.len() == 1 {
                        vec![vec![run[0], run[0]]]
                    } else {
                        run.windows(2).map(|w| w.to_vec()).collect()
                    };
                    let anno = ctx
                        .draw_series(segments.into_iter().map(|seg| PathElement::new(seg, style)))
                        .map_err(|e| fail(&e))?;
                    label(anno);
                }
            }
            Style::Dashed => {
                let scale = pixel_scale(ctx.plotting_area().dim_in_pixel(), x_range, y_range);
                for run in finite_runs(&s.points) {
                    let dashes = dash(&run, scale, 12.0, 7.0);
                    let anno = ctx
                        .draw_series(dashes.into_iter().map(|d| PathElement::new(d, colour.stroke_width(2))))
                        .map_err(|e| fail(&e))?;
                    label(anno);
                }
            }
        }
    }
    if any_legend {
        ctx.configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font((FONT, TICK_SIZE))
            .draw()
            .map_err(|e| fail(&e))?;
    }
    let style = (FONT, TICK_SIZE).into_font().color(&BLACK);
    ctx.draw_series(notes.iter().map(|n| Text::new(n.text.clone(), n.at, style.clone()))).map_err(|e| fail(&e))?;
    Ok(())
}

/// The viridis colour map at `t` in `[0, 1]` (dark blue → yellow).
pub fn viridis(t: f64) -> RGBColor {
    const STOPS: [(u8, u8, u8); 9] = [
        (68, 1, 84),
        (71, 44, 122),
        (59, 81, 139),
        (44, 113, 142),
        (33, 144, 141),
        (39, 173, 129),
        (92, 200, 99),
        (170, 220, 50),
        (253, 231, 37),
    ];
    let t = if t.is_finite() { t.clamp(0.0, 1.0) } else { 0.0 };
    let x = t * (STOPS.len() - 1) as f64;
    let i = (x.floor() as usize).min(STOPS.len() - 2);
    let f = x - i as f64;
    let lerp = |a: u8, b: u8| (a as f64 + f * (b as f64 - a as f64)).round() as u8;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    RGBColor(lerp(a.0, b.0), lerp(a.1, b.1), lerp(a.2, b.2))
}

/// Cell edges around sorted centres: midpoints, the ends extended by half
/// a neighbouring gap.
fn edges(centres: &[f64]) -> Vec<f64> {
    let n = centres.len();
    let mut e = Vec::with_capacity(n + 1);
    if n == 1 {
        let half = if centres[0] != 0.0 { 0.05 * centres[0].abs() } else { 0.5 };
        return vec![centres[0] - half, centres[0] + half];
    }
    e.push(centres[0] - 0.5 * (centres[1] - centres[0]));
    for i in 0..n - 1 {
        e.push(0.5 * (centres[i] + centres[i + 1]));
    }
    e.push(centres[n - 1] + 0.5 * (centres[n - 1] - centres[n - 2]));
    e
}

/// Decades of amplitude the waterfall's colour scale spans below its peak.
const WATERFALL_DECADES: f64 = 3.0;

/// A spectrum waterfall as a colour map: frequency (Hz) on x, speed (rpm)
/// on y, colour = amplitude on a logarithmic scale (µm, from the largest
/// peak down three decades), with a colour bar and the ½X, 1X and 2X order lines.
/// `amplitudes_m[i][j]` is the amplitude (m) at `speeds_rpm[i]` and
/// `freqs_hz[j]` (a bin at 0 Hz is drawn but does not set the colour
/// scale: pass 0 there to leave the static position out). The frequency axis ends at 2.5× the highest running
/// frequency (or at the last bin).
pub fn waterfall(
    path: &Path,
    title: &str,
    speeds_rpm: &[f64],
    freqs_hz: &[f64],
    amplitudes_m: &[Vec<f64>],
) -> Result<(), String> {
    ensure_font();
    let root = BitMapBackend::new(path, (WIDTH, 900)).into_drawing_area();
    root.fill(&WHITE).map_err(err(path))?;
    draw_waterfall(&root, title, speeds_rpm, freqs_hz, amplitudes_m, false).map_err(err(path))?;
    root.present().map_err(err(path))
}

/// One waterfall of a picture of several.
pub struct WaterfallPanel<'a> {
    /// Its title.
    pub title: String,
    /// Each row's speed, rpm.
    pub speeds_rpm: &'a [f64],
    /// Each column's frequency, Hz.
    pub freqs_hz: &'a [f64],
    /// Amplitude at each speed and frequency, m.
    pub amplitudes_m: &'a [Vec<f64>],
}

/// Full-spectrum waterfalls ([`waterfall`]'s, over negative frequencies as
/// well, `−2.5×` to `2.5×` the highest running frequency, the backward
/// order lines drawn too) one above the other under `title`.
pub fn full_waterfalls(path: &Path, title: &str, panels: &[WaterfallPanel]) -> Result<(), String> {
    ensure_font();
    let h = 700 * panels.len().max(1) as u32 + TITLE_AREA;
    let root = BitMapBackend::new(path, (WIDTH, h)).into_drawing_area();
    root.fill(&WHITE).map_err(err(path))?;
    let (title_area, body) = root.split_vertically(TITLE_AREA);
    draw_title(&title_area, title, WIDTH).map_err(err(path))?;
    for (area, p) in body.split_evenly((panels.len().max(1), 1)).iter().zip(panels) {
        draw_waterfall(area, &p.title, p.speeds_rpm, p.freqs_hz, p.amplitudes_m, true).map_err(err(path))?;
    }
    root.present().map_err(err(path))
}

/// Draws a waterfall in `area` (`full`: over negative frequencies too).
fn draw_waterfall(
    area: &DrawingArea<BitMapBackend<'_>, Shift>,
    title: &str,
    speeds_rpm: &[f64],
    freqs_hz: &[f64],
    amplitudes_m: &[Vec<f64>],
    full: bool,
) -> Result<(), String> {
    let fail = |e: &dyn std::fmt::Display| e.to_string();
    if speeds_rpm.is_empty() || freqs_hz.is_empty() {
        return Err("no data".into());
    }
    if amplitudes_m.len() != speeds_rpm.len() || amplitudes_m.iter().any(|a| a.len() != freqs_hz.len()) {
        return Err("amplitudes do not match speeds × frequencies".into());
    }
    // Rows sorted by speed.
    let mut order: Vec<usize> = (0..speeds_rpm.len()).collect();
    order.sort_by(|&a, &b| speeds_rpm[a].total_cmp(&speeds_rpm[b]));
    let speeds: Vec<f64> = order.iter().map(|&i| speeds_rpm[i]).collect();
    let s_edges = edges(&speeds);
    let f_edges = edges(freqs_hz);

    let max_run_hz = speeds.iter().fold(0.0f64, |m, s| m.max(s.abs() / 60.0));
    let f_max_data = *f_edges.last().expect("non-empty");
    let f_hi = if max_run_hz > 0.0 { (2.5 * max_run_hz).min(f_max_data) } else { f_max_data };
    let f_lo = if full { -f_hi } else { f_edges[0].max(0.0).min(f_hi) };
    let (s_lo, s_hi) = (s_edges[0], *s_edges.last().expect("non-empty"));

    // Colour scale in µm, log10.
    let peak_um = amplitudes_m
        .iter()
        .flat_map(|row| {
            row.iter().zip(freqs_hz).filter(|(_, &f)| f != 0.0 && f >= f_lo && f <= f_hi).map(|(a, _)| a * 1e6)
        })
        .filter(|a| a.is_finite())
        .fold(0.0f64, f64::max);
    let top = if peak_um > 0.0 { peak_um.log10() } else { 0.0 };
    let bottom = top - WATERFALL_DECADES;
    let colour_of = |a_m: f64| {
        let a = a_m * 1e6;
        let t = if a > 0.0 { (a.log10() - bottom) / WATERFALL_DECADES } else { 0.0 };
        viridis(t)
    };

    let (w, _) = area.dim_in_pixel();
    let (title_area, body) = area.split_vertically(TITLE_AREA);
    draw_title(&title_area, title, w).map_err(|e| fail(&e))?;
    let (main, bar) = body.split_horizontally(w - 170);

    let mut ctx = ChartBuilder::on(&main)
        .margin(MARGIN)
        .x_label_area_size(X_LABEL_AREA)
        .y_label_area_size(Y_LABEL_AREA)
        .build_cartesian_2d(f_lo..f_hi, s_lo..s_hi)
        .map_err(|e| fail(&e))?;
    ctx.plotting_area().fill(&viridis(0.0)).map_err(|e| fail(&e))?;

    let mut cells = Vec::new();
    for (row, &i) in order.iter().enumerate() {
        let (y0, y1) = (s_edges[row], s_edges[row + 1]);
        for j in 0..freqs_hz.len() {
            let (x0, x1) = (f_edges[j].max(f_lo), f_edges[j + 1].min(f_hi));
            if x1 <= x0 {
                continue;
            }
            cells.push(Rectangle::new([(x0, y0), (x1, y1)], colour_of(amplitudes_m[i][j]).filled()));
        }
    }
    ctx.draw_series(cells).map_err(|e| fail(&e))?;

    let fs = (f_hi - f_lo, s_hi - s_lo);
    let x_fmt = move |v: &f64| tick_label(*v, fs.0);
    let y_fmt = move |v: &f64| tick_label(*v, fs.1);
    ctx.configure_mesh()
        .x_desc("frequency (Hz)")
        .y_desc("rotor speed (rpm)")
        .axis_desc_style((FONT, LABEL_SIZE))
        .label_style((FONT, TICK_SIZE))
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .disable_mesh()
        .draw()
        .map_err(|e| fail(&e))?;

    // Order lines, f = k · speed / 60, each labelled at its top end (the
    // full spectrum's backward ones too, at negative frequencies).
    let forward = [(0.5, "½X"), (1.0, "1X"), (2.0, "2X")];
    let backward = [(-0.5, "−½X"), (-1.0, "−1X"), (-2.0, "−2X")];
    for &(k, name) in forward.iter().chain(if full { &backward[..] } else { &[] }) {
        let line: Vec<(f64, f64)> = [s_lo, s_hi].iter().map(|&s| (k * s.abs() / 60.0, s)).collect();
        let scale = pixel_scale(ctx.plotting_area().dim_in_pixel(), (f_lo, f_hi), (s_lo, s_hi));
        ctx.draw_series(
            dash(&line, scale, 12.0, 7.0).into_iter().map(|d| PathElement::new(d, WHITE.mix(0.75).stroke_width(1))),
        )
        .map_err(|e| fail(&e))?;
        // Label where the line leaves the plot (top edge or a side).
        let (mut lx, mut ly) = (k * s_hi.abs() / 60.0, s_hi);
        let side = if k > 0.0 { f_hi } else { f_lo };
        if lx.abs() > side.abs() {
            lx = side;
            ly = side * 60.0 / k;
        }
        if lx >= f_lo && lx <= f_hi && ly >= s_lo {
            // Outside the line's end, where the line is not; inside it at
            // the edge.
            // (the chart's coordinates are the picture's, the text's the area's)
            let base = main.get_base_pixel();
            let to_area = |p: (i32, i32)| (p.0 - base.0, p.1 - base.1);
            let pos = to_area(ctx.backend_coord(&(lx, ly)));
            let (left_edge, right_edge) =
                (to_area(ctx.backend_coord(&(f_lo, ly))).0, to_area(ctx.backend_coord(&(f_hi, ly))).0);
            let x = if k > 0.0 {
                if pos.0 + 40 < right_edge {
                    pos.0 + 8
                } else {
                    pos.0 - 36
                }
            } else if pos.0 - 48 > left_edge {
                pos.0 - 48
            } else {
                pos.0 + 8
            };
            main.draw(&Text::new(name.to_string(), (x, pos.1 + 6), (FONT, LABEL_SIZE).into_font().color(&WHITE)))
                .map_err(|e| fail(&e))?;
        }
    }

    // Colour bar: log-scaled amplitude, µm.
    let lo_um = 10f64.powf(bottom);
    let hi_um = 10f64.powf(top);
    let mut bar_ctx = ChartBuilder::on(&bar)
        .margin_top(MARGIN)
        .margin_bottom(MARGIN + X_LABEL_AREA)
        .margin_left(10)
        .margin_right(10)
        .y_label_area_size(100)
        .build_cartesian_2d(0.0..1.0, (lo_um..hi_um).log_scale())
        .map_err(|e| fail(&e))?;
    let steps = 200;
    let mut strip = Vec::with_capacity(steps);
    for k in 0..steps {
        let a0 = bottom + WATERFALL_DECADES * k as f64 / steps as f64;
        let a1 = bottom + WATERFALL_DECADES * (k + 1) as f64 / steps as f64;
        strip.push(Rectangle::new(
            [(0.0, 10f64.powf(a0)), (1.0, 10f64.powf(a1))],
            viridis((k as f64 + 0.5) / steps as f64).filled(),
        ));
    }
    bar_ctx.draw_series(strip).map_err(|e| fail(&e))?;
    let bar_fmt = |v: &f64| {
        if *v >= 1.0 {
            format!("{v:.0}")
        } else {
            let d = (-v.log10().floor()).max(0.0) as usize;
            format!("{v:.d$}")
        }
    };
    bar_ctx
        .configure_mesh()
        .disable_x_axis()
        .disable_mesh()
        .y_desc("amplitude (µm)")
        .axis_desc_style((FONT, LABEL_SIZE))
        .label_style((FONT, TICK_SIZE))
        .y_label_formatter(&bar_fmt)
        .draw()
        .map_err(|e| fail(&e))?;
    Ok(())
}

/// Whether `bytes` start with the PNG signature.
pub fn is_png(bytes: &[u8]) -> bool {
    bytes.starts_with(&[0x89, b'P', b'N', b'G', 0x0D, 0x0A, 0x1A, 0x0A])
}

/// A picture with a title and a message instead of a chart (for a chart
/// without data, e.g. the Poincaré map of a run shorter than a turn).
pub fn message_picture(path: &Path, title: &str, message: &str) -> Result<(), String> {
    ensure_font();
    let root: DrawingArea<BitMapBackend, Shift> = BitMapBackend::new(path, (WIDTH, HEIGHT)).into_drawing_area();
    root.fill(&WHITE).map_err(err(path))?;
    let centre = plotters::style::text_anchor::Pos::new(
        plotters::style::text_anchor::HPos::Center,
        plotters::style::text_anchor::VPos::Center,
    );
    root.draw(&Text::new(
        title.to_string(),
        ((WIDTH / 2) as i32, 40),
        (FONT, TITLE_SIZE).into_font().color(&BLACK).pos(centre),
    ))
    .map_err(err(path))?;
    root.draw(&Text::new(
        message.to_string(),
        ((WIDTH / 2) as i32, (HEIGHT / 2) as i32),
        (FONT, LABEL_SIZE).into_font().color(&BLACK).pos(centre),
    ))
    .map_err(err(path))?;
    root.present().map_err(err(path))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tmp(name: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("rotorbed-plot-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir.join(name)
    }

    #[test]
    fn line_chart_writes_a_png() {
        let path = tmp("line.png");
        let sine: Vec<_> = (0..200).map(|i| (i as f64 * 0.01, (i as f64 * 0.1).sin() * 1e-5)).collect();
        let chart = Chart {
            title: "test",
            x_label: "time (s)",
            y_label: "x (m)",
            series: vec![
                Series::new("sine", sine.clone(), Style::Line),
                Series::new("dots", sine.iter().step_by(10).copied().collect(), Style::Points),
                Series::new("dashed", vec![(0.0, 0.0), (f64::NAN, 1.0), (1.0, 1e-5), (2.0, 0.0)], Style::Dashed),
            ],
            x_range: None,
            y_range: None,
            equal_aspect: false,
        };
        line_chart(&path, &chart).unwrap();
        assert!(is_png(&std::fs::read(&path).unwrap()));
        let path = tmp("square.png");
        let circle: Vec<_> = (0..=100)
            .map(|i| (i as f64 * 0.0628).cos() * 2.0)
            .zip((0..=100).map(|i| (i as f64 * 0.0628).sin()))
            .collect();
        let square =
            Chart { equal_aspect: true, series: vec![Series::new("ellipse 2:1", circle, Style::Line)], ..chart };
        line_chart(&path, &square).unwrap();
        assert!(is_png(&std::fs::read(&path).unwrap()));
    }

    #[test]
    fn waterfall_writes_a_png() {
        let path = tmp("waterfall.png");
        let speeds = [1000.0, 2000.0, 3000.0];
        let freqs: Vec<f64> = (0..200).map(|i| i as f64).collect();
        let amps: Vec<Vec<f64>> = speeds
            .iter()
            .map(|s| freqs.iter().map(|f| if (f - s / 60.0).abs() < 1.0 { 1e-5 } else { 1e-9 }).collect())
            .collect();
        waterfall(&path, "test", &speeds, &freqs, &amps).unwrap();
        assert!(is_png(&std::fs::read(&path).unwrap()));
        assert!(waterfall(&path, "bad", &speeds, &freqs, &amps[..2]).is_err());
    }

    #[test]
    fn tick_labels_are_short() {
        assert_eq!(tick_label(12.0, 100.0), "12");
        assert_eq!(tick_label(-0.0, 1.0), "0.0");
        assert_eq!(tick_label(0.2, 1.0), "0.2");
        assert_eq!(tick_label(-1e-9, 1.0), "0.0");
        assert!(tick_label(1e-7, 1e-6).contains('e'));
    }
}
