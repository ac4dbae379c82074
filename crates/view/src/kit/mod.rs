//! The drawing kit every figure uses: the style (scale, log axis, cursor, time window),
//! colours, axes, legends that shrink to fit, the label placer, decimation, notes in an
//! empty plot, and the schematics' sketching primitives.
//!
//! Long series are decimated per pixel column (the minimum and maximum of the samples
//! that fall into each column, in the order they occur), so that a 28 000-sample record
//! costs two points per pixel and its envelope is drawn exactly.

pub mod labels;
#[cfg(test)]
pub(crate) mod record;
pub mod sketch;
pub mod table;

use plotters::chart::DualCoordChartContext;
use plotters::coord::ranged1d::ValueFormatter;
use plotters::coord::{CoordTranslate, Shift};
use plotters::prelude::*;
pub(crate) use plotters::style::text_anchor::{HPos, Pos, VPos};

pub use crate::zoom::{TimeFrame, TimeWindow};
use labels::Rect;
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
/// one (so that a drag on it can be read back as a time window).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Drawn {
    /// The time axis of a time plot.
    pub time: Option<TimeFrame>,
}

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

/// Corner of the plotting area for a legend.
#[derive(Clone, Copy)]
pub(crate) enum Corner {
    UpperLeft,
    UpperRight,
}

/// The box [px, in `root`'s coordinates] that [`legend_noted`] draws for `entries` (and
/// a `note` under them) in `corner` of `plot`: measured with the backend's own text
/// measurement, so that a plot can keep its labels out of the legend before drawing it.
pub(crate) fn legend_rect<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    plot: &(std::ops::Range<i32>, std::ops::Range<i32>),
    entries: &[(&str, RGBColor)],
    note: Option<&str>,
    corner: Corner,
    st: &Style,
) -> Result<Rect, PlotError> {
    let fit = legend_fit(root, plot, entries, note, st)?;
    legend_box(root, plot, entries, note, corner, &fit)
}

/// Smallest share of its type a legend is shrunk to so that it fits its plot.
pub(crate) const LEGEND_MIN_SHRINK: f64 = 0.6;

/// The style a legend is drawn in: `st`, its type and spacing made smaller (to
/// [`LEGEND_MIN_SHRINK`] at most) where the legend would be wider than the plot — on a
/// phone, or in presentation mode.
pub(crate) fn legend_fit<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    plot: &(std::ops::Range<i32>, std::ops::Range<i32>),
    entries: &[(&str, RGBColor)],
    note: Option<&str>,
    st: &Style,
) -> Result<Style, PlotError> {
    let natural = legend_box(root, plot, entries, note, Corner::UpperLeft, st)?;
    let width = natural.x1 - natural.x0;
    let room = plot.0.end - plot.0.start - 2 * st.px(6.0) as i32;
    if width <= room || width <= 0 || room <= 0 {
        return Ok(*st);
    }
    let shrink = (f64::from(room) / f64::from(width)).max(LEGEND_MIN_SHRINK);
    Ok(Style {
        scale: st.scale * shrink,
        ..*st
    })
}

/// [`legend_rect`] in style `st` as given (no fitting).
pub(crate) fn legend_box<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    plot: &(std::ops::Range<i32>, std::ops::Range<i32>),
    entries: &[(&str, RGBColor)],
    note: Option<&str>,
    corner: Corner,
    st: &Style,
) -> Result<Rect, PlotError> {
    let font = st.font(11.0);
    let pad = st.px(6.0) as i32;
    let swatch = st.px(16.0) as i32;
    let line_h = st.px(15.0) as i32;
    let mut w = 0i32;
    for (name, _) in entries {
        w = w.max(root.estimate_text_size(name, &font).map_err(err)?.0 as i32);
    }
    let mut bw = w + swatch + 3 * pad;
    if let Some(note) = note {
        bw = bw.max(root.estimate_text_size(note, &font).map_err(err)?.0 as i32 + 2 * pad);
    }
    let lines = entries.len() + usize::from(note.is_some());
    let bh = line_h * lines as i32 + pad;
    let (x0, y0) = match corner {
        Corner::UpperLeft => (plot.0.start + pad, plot.1.start + pad),
        Corner::UpperRight => (plot.0.end - pad - bw, plot.1.start + pad),
    };
    Ok(Rect::at(x0, y0, bw, bh))
}

/// A legend drawn in pixel space, sized with the backend's own text measurement (so a
/// canvas backend never falls back to plotters' DOM-based font layout); returns its
/// box [px].
pub(crate) fn legend<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    plot: (std::ops::Range<i32>, std::ops::Range<i32>),
    entries: &[(&str, RGBColor)],
    corner: Corner,
    st: &Style,
) -> Result<Rect, PlotError> {
    legend_noted(root, plot, entries, None, corner, st)
}

/// A [`legend`] with a `note` on a line of its own under the entries, in the box
/// [`legend_rect`] gives; returns that box [px].
pub(crate) fn legend_noted<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    plot: (std::ops::Range<i32>, std::ops::Range<i32>),
    entries: &[(&str, RGBColor)],
    note: Option<&str>,
    corner: Corner,
    st: &Style,
) -> Result<Rect, PlotError> {
    let st = &legend_fit(root, &plot, entries, note, st)?;
    let rect = legend_box(root, &plot, entries, note, corner, st)?;
    let font = st.font(11.0);
    let pad = st.px(6.0) as i32;
    let swatch = st.px(16.0) as i32;
    let line_h = st.px(15.0) as i32;
    let (x0, y0, x1, y1) = (rect.x0, rect.y0, rect.x1, rect.y1);
    root.draw(&Rectangle::new(
        [(x0, y0), (x1, y1)],
        WHITE.mix(0.85).filled(),
    ))
    .map_err(err)?;
    root.draw(&Rectangle::new([(x0, y0), (x1, y1)], GREY.stroke_width(1)))
        .map_err(err)?;
    let middle = |i: usize| y0 + pad / 2 + line_h * i as i32 + line_h / 2;
    let left_centre = font.clone().pos(Pos::new(HPos::Left, VPos::Center));
    for (i, (name, c)) in entries.iter().enumerate() {
        let y = middle(i);
        root.draw(&PathElement::new(
            vec![(x0 + pad, y), (x0 + pad + swatch, y)],
            c.stroke_width(st.px(2.0)),
        ))
        .map_err(err)?;
        root.draw(&Text::new(
            name.to_string(),
            (x0 + 2 * pad + swatch, y),
            left_centre.clone(),
        ))
        .map_err(err)?;
    }
    if let Some(note) = note {
        root.draw(&Text::new(
            note.to_owned(),
            (x0 + pad, middle(entries.len())),
            left_centre,
        ))
        .map_err(err)?;
    }
    Ok(rect)
}

/// Axes, labels and tick styles shared by every plot (no minor grid).
pub(crate) fn axes<DB, X, Y>(
    chart: &mut ChartContext<'_, DB, Cartesian2d<X, Y>>,
    x_desc: &str,
    y_desc: &str,
    st: &Style,
) -> Result<(), PlotError>
where
    DB: DrawingBackend,
    X: Ranged + ValueFormatter<X::ValueType>,
    Y: Ranged + ValueFormatter<Y::ValueType>,
{
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .label_style(st.font(11.0))
        .axis_desc_style(st.font(12.0))
        .light_line_style(WHITE.mix(0.0))
        .draw()
        .map_err(err)
}

/// The right-hand axis of a plot with two value axes.
pub(crate) fn secondary_axis<DB, CT, X, Y>(
    chart: &mut DualCoordChartContext<'_, DB, CT, Cartesian2d<X, Y>>,
    y_desc: &str,
    st: &Style,
) -> Result<(), PlotError>
where
    DB: DrawingBackend,
    CT: CoordTranslate,
    X: Ranged + ValueFormatter<X::ValueType>,
    Y: Ranged + ValueFormatter<Y::ValueType>,
{
    chart
        .configure_secondary_axes()
        .y_desc(y_desc)
        .label_style(st.font(11.0))
        .axis_desc_style(st.font(12.0))
        .draw()
        .map_err(err)
}

pub(crate) fn range(vals: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = vals
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = ((hi - lo) * 0.05).max(1e-12 * hi.abs().max(1.0));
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
    root.draw(&Text::new(
        text.to_owned(),
        (st.px(12.0) as i32, st.px(20.0) as i32),
        st.font(12.0),
    ))
    .map_err(err)?;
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
