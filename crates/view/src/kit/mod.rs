//! The drawing kit every figure uses: the style (scale, log axis, cursor, time window),
//! colours, axes, legends that shrink to fit, the label placer, decimation, axes that a
//! transient of a few samples does not set, notes in an empty plot, and the
//! schematics' sketching primitives.
//!
//! Long series are decimated per pixel column (the minimum and maximum of the samples
//! that fall into each column, in the order they occur), so that a 28 000-sample record
//! costs two points per pixel and its envelope is drawn exactly.

mod bulk;
pub mod labels;
mod legend;
pub mod path;
#[cfg(test)]
pub(crate) mod record;
pub mod sketch;
pub mod table;
pub mod ticks;

pub(crate) use bulk::*;
pub(crate) use legend::*;

use plotters::chart::DualCoordChartContext;
use plotters::coord::ranged1d::ValueFormatter;
use plotters::coord::{CoordTranslate, Shift};
use plotters::prelude::*;
pub(crate) use plotters::style::text_anchor::{HPos, Pos, VPos};

pub use crate::zoom::{TimeFrame, TimeWindow};
use study::results::Results;

// What every figure draws with, beside plotters' prelude.
pub(crate) use physics::contact::{BlockColumn, CoupledColumn};
pub(crate) use physics::modal::ModeKind;
pub(crate) use study::scenario::Choice;

/// Drawing failed (the backend's message).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("plot: {0}")]
pub struct PlotError(pub String);

pub(crate) fn err<E: std::fmt::Debug>(e: E) -> PlotError {
    PlotError(format!("{e:?}"))
}

/// Scale of fonts and strokes (the device-pixel ratio in the page).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Style {
    /// Multiplier for font sizes, strokes and margins.
    pub scale: f64,
    /// Logarithmic amplitude axis in the spectrum.
    pub log_amplitude: bool,
    /// The animation's time [s]: a cursor on the time plots, the schematic's instant.
    pub cursor_s: Option<f64>,
    /// The time window every time plot shows (`None`: the whole record).
    pub time_window: Option<TimeWindow>,
}

/// What a drawn plot tells its caller: where its time axis lies, for a plot that has
/// one (so that a drag on it can be read back as a time window), and where its x–y
/// panels lie (so that a test can map samples to pixels as plotters does).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Drawn {
    /// The time axis of a time plot.
    pub time: Option<TimeFrame>,
    /// The x–y panels of a plot of one column against another (the phase portraits).
    pub xy: [Option<XyFrame>; 2],
}

/// An x–y panel: its plotting area [px] and the values its axes span.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct XyFrame {
    /// The plotting area's pixels: x from `.0` to `.1`, y from `.2` (top) to `.3`
    /// (bottom), ends exclusive, as plotters' `get_pixel_range`.
    pub px: (i32, i32, i32, i32),
    /// The x axis's span, left to right.
    pub x: (f64, f64),
    /// The y axis's span, bottom to top.
    pub y: (f64, f64),
}

/// Font size [px at scale 1] of the tick labels.
pub const TICK_PT: f64 = 11.0;
/// Font size [px at scale 1] of the axis titles (no other text has it: a test tells
/// the titles by it).
pub const AXIS_TITLE_PT: f64 = 12.0;

impl Default for Style {
    fn default() -> Self {
        Style {
            scale: 1.0,
            log_amplitude: true,
            cursor_s: None,
            time_window: None,
        }
    }
}

impl Style {
    pub(crate) fn px(&self, v: f64) -> u32 {
        (v * self.scale).round().max(1.0) as u32
    }
    pub(crate) fn font(&self, size: f64) -> TextStyle<'static> {
        ("sans-serif", size * self.scale).into_font().color(&INK)
    }
    pub(crate) fn line(&self, c: RGBColor, w: f64) -> ShapeStyle {
        c.stroke_width(self.px(w))
    }
    /// The span [s] a time plot of a record over [`t0`, `t1`] shows: the window clipped
    /// to the record, or the whole record.
    pub(crate) fn span(&self, t0: f64, t1: f64) -> (f64, f64) {
        self.time_window
            .and_then(|w| w.clip(t0, t1))
            .unwrap_or((t0, t1))
    }
}

/// The samples of an ascending time column `t` that lie in [`a`, `b`].
pub(crate) fn in_span(t: &[f64], (a, b): (f64, f64)) -> std::ops::Range<usize> {
    t.partition_point(|&x| x < a)..t.partition_point(|&x| x <= b)
}

/// Presents a time plot and says where its time axis lies.
pub(crate) fn done_time<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    px: std::ops::Range<i32>,
    (a, b): (f64, f64),
) -> Result<Drawn, PlotError> {
    root.present().map_err(err)?;
    Ok(Drawn {
        time: Some(TimeFrame {
            px: (px.start, px.end),
            t_s: (a, b),
        }),
        ..Drawn::default()
    })
}

/// Why a stage's output is not in the results, as a figure's note says it.
pub(crate) fn why_not<T>(staged: &study::results::Staged<T>, what: &str) -> String {
    match staged {
        study::results::Staged::Failed(e) => format!("{what} could not be computed: {e}"),
        _ => format!("{what} is not computed for this view."),
    }
}

/// Presents a plot without a time axis.
pub(crate) fn done<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>) -> Result<Drawn, PlotError> {
    root.present().map_err(err)?;
    Ok(Drawn::default())
}

/// Ink of axes and text.
pub const INK: RGBColor = RGBColor(0x22, 0x2a, 0x35);
// The colours are Okabe & Ito's palette ("Color Universal Design", 2008), which
// readers with any common colour-vision deficiency tell apart.

/// Wheel speed, raw spectrum.
pub const GREY: RGBColor = RGBColor(0x8a, 0x94, 0xa3);

/// Block velocity, analysed spectrum, first mode series (Okabe–Ito blue).
pub const BLUE: RGBColor = RGBColor(0x00, 0x72, 0xb2);

/// Relative velocity, μ (Okabe–Ito orange).
pub const ORANGE: RGBColor = RGBColor(0xe6, 0x9f, 0x00);

/// Modes, resonance, stick (Okabe–Ito vermillion).
pub const RED: RGBColor = RGBColor(0xd5, 0x5e, 0x00);

/// Composite, second series, normal force (Okabe–Ito bluish green).
pub const GREEN: RGBColor = RGBColor(0x00, 0x9e, 0x73);

/// Min/max decimation of (x, y) into `columns` buckets over [x0, x1].
pub fn decimate(x: &[f64], y: &[f64], x0: f64, x1: f64, columns: usize) -> Vec<(f64, f64)> {
    let n = x.len().min(y.len());
    let columns = columns.max(1);
    if n <= 2 * columns || x1 <= x0 {
        return x.iter().zip(y).map(|(&a, &b)| (a, b)).collect();
    }
    let mut out = Vec::with_capacity(2 * columns + 2);
    let width = (x1 - x0) / columns as f64;
    let mut i = 0;
    while i < n {
        let col = ((x[i] - x0) / width).floor();
        let mut j = i;
        let (mut lo, mut hi) = (i, i);
        while j < n && ((x[j] - x0) / width).floor() == col {
            if y[j] < y[lo] {
                lo = j;
            }
            if y[j] > y[hi] {
                hi = j;
            }
            j += 1;
        }
        let (a, b) = if lo <= hi { (lo, hi) } else { (hi, lo) };
        out.push((x[a], y[a]));
        if b != a {
            out.push((x[b], y[b]));
        }
        i = j.max(i + 1);
    }
    out
}

/// A caption's font: `size` [px at scale 1], made smaller — to half of it at most —
/// where the caption `text` would be wider than `area` within its margins (on a phone
/// the spectrum's caption ran past both edges of its canvas).
pub(crate) fn caption_font<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
    size: f64,
    st: &Style,
) -> TextStyle<'static> {
    let font = st.font(size);
    let room = f64::from(area.dim_in_pixel().0) - 2.0 * f64::from(st.px(8.0));
    let wide = area
        .estimate_text_size(text, &font)
        .map_or(0.0, |(w, _)| f64::from(w));
    if wide <= room || wide <= 0.0 {
        return font;
    }
    st.font(size * (room / wide).max(0.5))
}

/// Height [px] of an x axis's label area: the ticks, a row of tick labels and, in a
/// row of its own below them, the axis title.
pub(crate) fn x_area(st: &Style) -> u32 {
    10 + st.px(TICK_PT + AXIS_TITLE_PT + 10.0)
}

/// Width [px] of a y axis's label area over [`lo`, `hi`]: the ticks, the widest of the
/// tick labels plotters puts there (as [`ticks::Ticks`] writes them) and, in a column
/// of its own, the axis title.
pub(crate) fn y_area<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    (lo, hi): (f64, f64),
    st: &Style,
) -> Result<u32, PlotError> {
    use plotters::coord::types::RangedCoordf64;
    let t = ticks::Ticks::new(lo, hi);
    let font = st.font(TICK_PT);
    let mut widest = 0u32;
    for v in RangedCoordf64::from(lo..hi).key_points(11) {
        widest = widest.max(root.estimate_text_size(&t.label(v), &font).map_err(err)?.0);
    }
    Ok(10 + widest + st.px(AXIS_TITLE_PT + 8.0))
}

/// Axes, labels and tick styles shared by every plot (no minor grid); the tick labels
/// written by [`ticks::Ticks`] for each axis's span.
pub(crate) fn axes<DB, X, Y>(
    chart: &mut ChartContext<'_, DB, Cartesian2d<X, Y>>,
    x_desc: &str,
    y_desc: &str,
    st: &Style,
) -> Result<(), PlotError>
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let (xr, yr) = (chart.x_range(), chart.y_range());
    let (nx, ny) = label_counts(chart, st)?;
    let tx = ticks::Ticks::with_labels(xr.start, xr.end, nx);
    let ty = ticks::Ticks::with_labels(yr.start, yr.end, ny);
    chart
        .configure_mesh()
        .x_labels(nx)
        .y_labels(ny)
        .x_desc(x_desc)
        .y_desc(y_desc)
        .x_label_formatter(&|v| tx.label(*v))
        .y_label_formatter(&|v| ty.label(*v))
        .label_style(st.font(TICK_PT))
        .axis_desc_style(st.font(AXIS_TITLE_PT))
        .light_line_style(WHITE.mix(0.0))
        .draw()
        .map_err(err)
}

/// How many tick labels the plot of `chart` takes across and up: as many as fit its
/// width with one font size between the widest of them (as the default count would
/// write them), and its height at [`ticks::Y_LABEL_PITCH`] font sizes each.
pub(crate) fn label_counts<DB, X, Y>(
    chart: &ChartContext<'_, DB, Cartesian2d<X, Y>>,
    st: &Style,
) -> Result<(usize, usize), PlotError>
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    use plotters::coord::types::RangedCoordf64;
    let area = chart.plotting_area();
    let (w, h) = area.dim_in_pixel();
    let font = st.font(TICK_PT);
    let em = TICK_PT * st.scale;
    let xr = chart.x_range();
    let t = ticks::Ticks::new(xr.start, xr.end);
    let mut widest = 0u32;
    for v in RangedCoordf64::from(xr).key_points(ticks::MAX_TICKS - 1) {
        widest = widest.max(area.estimate_text_size(&t.label(v), &font).map_err(err)?.0);
    }
    // plotters may take a step just over span / (n + 1) for n labels, which sets them
    // w / (n + 1) apart: one label fewer than fit keeps each its room.
    Ok((
        ticks::label_count(w, f64::from(widest) + em)
            .saturating_sub(1)
            .max(2),
        ticks::label_count(h, ticks::Y_LABEL_PITCH * em),
    ))
}

/// The right-hand axis of a plot with two value axes, its labels as [`axes`] writes
/// them.
pub(crate) fn secondary_axis<DB, CT, X, Y>(
    chart: &mut DualCoordChartContext<'_, DB, CT, Cartesian2d<X, Y>>,
    y_desc: &str,
    st: &Style,
) -> Result<(), PlotError>
where
    DB: DrawingBackend,
    CT: CoordTranslate,
    X: Ranged + ValueFormatter<X::ValueType>,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let yr = chart.borrow_secondary().y_range();
    let h = chart.plotting_area().dim_in_pixel().1;
    let ny = ticks::label_count(h, ticks::Y_LABEL_PITCH * TICK_PT * st.scale);
    let ty = ticks::Ticks::with_labels(yr.start, yr.end, ny);
    chart
        .configure_secondary_axes()
        .y_labels(ny)
        .y_desc(y_desc)
        .y_label_formatter(&|v| ty.label(*v))
        .label_style(st.font(TICK_PT))
        .axis_desc_style(st.font(AXIS_TITLE_PT))
        .draw()
        .map_err(err)
}

/// The span of the finite `vals` with 5 % to spare at either end.
pub(crate) fn range(vals: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = vals
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    // Values that do not vary (an undamped σ of exactly 0, a constant force) get an
    // axis of ±5 % of their size, ±1 about zero: not one of ±10⁻¹² whose every tick
    // reads alike.
    let magnitude = lo.abs().max(hi.abs());
    let pad = if hi - lo > 1e-9 * magnitude {
        (hi - lo) * 0.05
    } else if magnitude > 0.0 {
        0.05 * magnitude
    } else {
        1.0
    };
    (lo - pad, hi + pad)
}

pub(crate) fn columns<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>) -> usize {
    root.dim_in_pixel().0 as usize
}

/// Shades every stick interval of the run over the plot's height.
pub(crate) fn shade_sticks<DB: DrawingBackend, Y: Ranged<ValueType = f64>>(
    chart: &mut ChartContext<'_, DB, Cartesian2d<plotters::coord::types::RangedCoordf64, Y>>,
    r: &Results,
    lo: f64,
    hi: f64,
) -> Result<(), PlotError> {
    let x = chart.x_range();
    chart
        .draw_series(
            r.phases
                .iter()
                .filter(|p| p.kind == study::results::PhaseKind::Stick)
                .filter_map(|p| {
                    let (a, b) = (p.start_s.max(x.start), p.end_s.min(x.end));
                    (a < b).then(|| Rectangle::new([(a, lo), (b, hi)], RED.mix(0.12).filled()))
                }),
        )
        .map_err(err)?;
    Ok(())
}

/// The note a plot draws when `n` labels found no room.
pub(crate) fn left_out_note(n: usize) -> String {
    if n == 1 {
        "1 label left out: see the table".to_owned()
    } else {
        format!("{n} labels left out: see the table")
    }
}

/// A plot that has nothing to show says why.
pub(crate) fn note<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    text: &str,
    st: &Style,
) -> Result<Drawn, PlotError> {
    // Word-wrapped to the canvas's width (on a phone one line ran past its edge), a
    // word wider than the canvas cut.
    let font = st.font(12.0);
    let (x0, room) = (
        st.px(12.0) as i32,
        root.dim_in_pixel().0 as i32 - 2 * st.px(12.0) as i32,
    );
    let fits = |line: &str| {
        root.estimate_text_size(line, &font)
            .map_or(true, |(w, _)| w as i32 <= room)
    };
    for (i, line) in labels::wrap(text, fits).into_iter().enumerate() {
        let y = st.px(20.0) as i32 + i as i32 * st.px(17.0) as i32;
        root.draw(&Text::new(line, (x0, y), font.clone()))
            .map_err(err)?;
    }
    done(root)
}

/// A dark-to-bright colour scale for amplitudes in dB (colour-blind safe: it varies
/// in lightness, from dark blue through teal to yellow).
pub(crate) fn heat(u: f64) -> RGBColor {
    const STOPS: [(f64, (f64, f64, f64)); 4] = [
        (0.0, (0.10, 0.08, 0.35)),
        (0.4, (0.13, 0.45, 0.56)),
        (0.75, (0.37, 0.79, 0.38)),
        (1.0, (0.99, 0.91, 0.15)),
    ];
    let u = u.clamp(0.0, 1.0);
    let i = STOPS
        .iter()
        .rposition(|s| s.0 <= u)
        .unwrap_or(0)
        .min(STOPS.len() - 2);
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    let w = (u - a.0) / (b.0 - a.0);
    let mix = |x: f64, y: f64| ((x + (y - x) * w) * 255.0).round() as u8;
    RGBColor(
        mix(a.1 .0, b.1 .0),
        mix(a.1 .1, b.1 .1),
        mix(a.1 .2, b.1 .2),
    )
}

/// A vertical line at the animation's time on a time plot.
pub(crate) fn draw_cursor<DB: DrawingBackend, Y: Ranged<ValueType = f64>>(
    chart: &mut ChartContext<'_, DB, Cartesian2d<plotters::coord::types::RangedCoordf64, Y>>,
    st: &Style,
    lo: f64,
    hi: f64,
) -> Result<(), PlotError> {
    if let Some(t) = st.cursor_s {
        let range = chart.x_range();
        if range.contains(&t) {
            chart
                .draw_series(std::iter::once(PathElement::new(
                    vec![(t, lo), (t, hi)],
                    st.line(INK, 1.0),
                )))
                .map_err(err)?;
        }
    }
    Ok(())
}

/// The solid's report, or the note that says why there is none.
pub(crate) fn solid_or_note<'a, DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    r: &'a Results,
    st: &Style,
) -> Result<Option<&'a physics::modal::SolidReport>, PlotError> {
    match &r.compensator.analysis.solid {
        Some(sr) => Ok(Some(sr)),
        None => {
            note(
                root,
                "The compensator model is the beam: set compensator_model = solid to see the solid model.",
                st,
            )?;
            Ok(None)
        }
    }
}

pub(crate) fn fmt_mm(v: f64) -> String {
    let t = format!("{v:.2}");
    t.trim_end_matches('0').trim_end_matches('.').to_owned()
}
