//! The six plots, drawn on any plotters `DrawingBackend`: an HTML canvas in the page,
//! SVG in native tests. Drawing only: every number comes from [`Results`].
//!
//! Long series are decimated per pixel column (the minimum and maximum of the samples
//! that fall into each column, in the order they occur), so that a 28 000-sample record
//! costs two points per pixel and its envelope is drawn exactly.

use plotters::chart::DualCoordChartContext;
use plotters::coord::ranged1d::ValueFormatter;
use plotters::coord::{CoordTranslate, Shift};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

mod labels;
use labels::{place_labels, LabelBox, Rect, Search};

pub use crate::zoom::{TimeFrame, TimeWindow};
use physics::contact::{BlockColumn, CoupledColumn};
use physics::friction::{FrictionCurve, FrictionLaw, FrictionSpeed};
use physics::modal::ModeKind;
use physics::resonance::{Source, Verdict};
use study::results::Results;
use study::scenario::{Choice, CAST_IRON_K, COMPOSITE_K};

/// Drawing failed (the backend's message).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("plot: {0}")]
pub struct PlotError(pub String);

fn err<E: std::fmt::Debug>(e: E) -> PlotError {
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
    fn px(&self, v: f64) -> u32 {
        (v * self.scale).round().max(1.0) as u32
    }
    fn font(&self, size: f64) -> TextStyle<'static> {
        ("sans-serif", size * self.scale).into_font().color(&INK)
    }
    fn line(&self, c: RGBColor, w: f64) -> ShapeStyle {
        c.stroke_width(self.px(w))
    }
    /// The span [s] a time plot of a record over [`t0`, `t1`] shows: the window clipped
    /// to the record, or the whole record.
    fn span(&self, t0: f64, t1: f64) -> (f64, f64) {
        self.time_window
            .and_then(|w| w.clip(t0, t1))
            .unwrap_or((t0, t1))
    }
}

/// The samples of an ascending time column `t` that lie in [`a`, `b`].
fn in_span(t: &[f64], (a, b): (f64, f64)) -> std::ops::Range<usize> {
    t.partition_point(|&x| x < a)..t.partition_point(|&x| x <= b)
}

/// Presents a time plot and says where its time axis lies.
fn done_time<DB: DrawingBackend>(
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

/// Presents a plot without a time axis.
fn done<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>) -> Result<Drawn, PlotError> {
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
enum Corner {
    UpperLeft,
    UpperRight,
}

/// The box [px, in `root`'s coordinates] that [`legend_noted`] draws for `entries` (and
/// a `note` under them) in `corner` of `plot`: measured with the backend's own text
/// measurement, so that a plot can keep its labels out of the legend before drawing it.
fn legend_rect<DB: DrawingBackend>(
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
const LEGEND_MIN_SHRINK: f64 = 0.6;

/// The style a legend is drawn in: `st`, its type and spacing made smaller (to
/// [`LEGEND_MIN_SHRINK`] at most) where the legend would be wider than the plot — on a
/// phone, or in presentation mode.
fn legend_fit<DB: DrawingBackend>(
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
fn legend_box<DB: DrawingBackend>(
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
fn legend<DB: DrawingBackend>(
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
fn legend_noted<DB: DrawingBackend>(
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
fn axes<DB, X, Y>(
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
fn secondary_axis<DB, CT, X, Y>(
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

fn range(vals: impl Iterator<Item = f64>) -> (f64, f64) {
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

fn columns<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>) -> usize {
    root.dim_in_pixel().0 as usize
}

/// Shades every stick interval of the run over the plot's height.
fn shade_sticks<DB: DrawingBackend, Y: Ranged<ValueType = f64>>(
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
                .filter(|p| p.kind == "stick")
                .filter_map(|p| {
                    let (a, b) = (p.start_s.max(x.start), p.end_s.min(x.end));
                    (a < b).then(|| Rectangle::new([(a, lo), (b, hi)], RED.mix(0.12).filled()))
                }),
        )
        .map_err(err)?;
    Ok(())
}

/// (1) Wheel speed and relative velocity against time (top), and the block's velocity
/// on its own scale (bottom): its vibration is three orders of magnitude below the
/// wheel's speed and would be a flat line on the same axis.
pub fn velocities<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    r: &Results,
    st: &Style,
) -> Result<Drawn, PlotError> {
    root.fill(&WHITE).map_err(err)?;
    let s = &r.series;
    let t = s.col(BlockColumn::Time);
    let span = st.span(0.0, t.last().copied().unwrap_or(1.0).max(1e-9));
    let k = in_span(t, span);
    let cols = columns(root);
    let halves = root.split_evenly((2, 1));
    let stick_mark = r
        .response
        .stick_time_s
        .filter(|t| (span.0..=span.1).contains(t));
    let mut px = 0..0;
    for (half, top) in halves.iter().zip([true, false]) {
        let series: Vec<(&[f64], RGBColor, &str)> = if top {
            vec![
                (s.col(BlockColumn::VWheel), GREY, "wheel v₁"),
                (s.col(BlockColumn::VRel), ORANGE, "relative v_rel"),
            ]
        } else {
            vec![(s.col(BlockColumn::Ydot), BLUE, "block ẏ (own scale)")]
        };
        let (lo, hi) = range(
            series
                .iter()
                .flat_map(|(v, _, _)| v.get(k.clone()).unwrap_or(&[]).iter().copied()),
        );
        let mut chart = ChartBuilder::on(half)
            .margin(st.px(6.0))
            .caption(
                if top {
                    "Wheel and relative velocity"
                } else {
                    "Block velocity ẏ"
                },
                st.font(12.0),
            )
            .x_label_area_size(st.px(30.0))
            .y_label_area_size(st.px(56.0))
            .build_cartesian_2d(span.0..span.1, lo..hi)
            .map_err(err)?;
        axes(&mut chart, "t [s]", "v [m/s]", st)?;
        shade_sticks(&mut chart, r, lo, hi)?;
        draw_cursor(&mut chart, st, lo, hi)?;
        for (ys, c, _) in &series {
            chart
                .draw_series(LineSeries::new(
                    decimate(
                        t.get(k.clone()).unwrap_or(&[]),
                        ys.get(k.clone()).unwrap_or(&[]),
                        span.0,
                        span.1,
                        cols,
                    ),
                    st.line(*c, 1.2),
                ))
                .map_err(err)?;
        }
        if let Some(ts) = stick_mark {
            chart
                .draw_series(std::iter::once(PathElement::new(
                    vec![(ts, lo), (ts, hi)],
                    st.line(RED, 1.5),
                )))
                .map_err(err)?;
        }
        let mut entries: Vec<(&str, RGBColor)> = series.iter().map(|(_, c, l)| (*l, *c)).collect();
        if top && stick_mark.is_some() {
            entries.push(("first v_rel = 0; stick shaded", RED));
        }
        let area = chart.plotting_area().get_pixel_range();
        px = area.0.clone();
        legend(root, area, &entries, Corner::UpperRight, st)?;
    }
    done_time(root, px, span)
}

/// (2) Friction force and μ against time (μ on the right axis).
pub fn friction<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    r: &Results,
    st: &Style,
) -> Result<Drawn, PlotError> {
    root.fill(&WHITE).map_err(err)?;
    let s = &r.series;
    let t = s.col(BlockColumn::Time);
    let span = st.span(0.0, t.last().copied().unwrap_or(1.0).max(1e-9));
    let k = in_span(t, span);
    let col = |c: BlockColumn| s.col(c).get(k.clone()).unwrap_or(&[]);
    let (flo, fhi) = range(col(BlockColumn::Friction).iter().copied());
    let (mlo, mhi) = range(col(BlockColumn::Mu).iter().copied());
    let mut chart = ChartBuilder::on(root)
        .margin(st.px(8.0))
        .caption("Friction force F_u and coefficient μ", st.font(14.0))
        .x_label_area_size(st.px(34.0))
        .y_label_area_size(st.px(52.0))
        .right_y_label_area_size(st.px(48.0))
        .build_cartesian_2d(span.0..span.1, flo..fhi)
        .map_err(err)?
        .set_secondary_coord(span.0..span.1, mlo..mhi);
    axes(&mut chart, "t [s]", "F_u [N]", st)?;
    secondary_axis(&mut chart, "μ [-]", st)?;
    shade_sticks(&mut chart, r, flo, fhi)?;
    draw_cursor(&mut chart, st, flo, fhi)?;
    let cols = columns(root);
    chart
        .draw_series(LineSeries::new(
            decimate(
                col(BlockColumn::Time),
                col(BlockColumn::Friction),
                span.0,
                span.1,
                cols,
            ),
            st.line(BLUE, 1.2),
        ))
        .map_err(err)?;
    chart
        .draw_secondary_series(LineSeries::new(
            decimate(
                col(BlockColumn::Time),
                col(BlockColumn::Mu),
                span.0,
                span.1,
                cols,
            ),
            st.line(ORANGE, 1.2),
        ))
        .map_err(err)?;
    let area = chart.plotting_area().get_pixel_range();
    legend(
        root,
        area.clone(),
        &[("F_u (left axis)", BLUE), ("μ (right axis)", ORANGE)],
        Corner::UpperLeft,
        st,
    )?;
    done_time(root, area.0, span)
}

/// Upper frequency of the spectrum plot [Hz]: the interesting band, below Nyquist.
pub fn spectrum_fmax(r: &Results) -> f64 {
    let nyq = r.spectrum.sample_rate_hz / 2.0;
    let peak = r
        .response
        .peak_hz
        .unwrap_or(r.response.natural_frequency_hz);
    let mode2 = r
        .modes
        .iter()
        .filter(|m| m.kind == ModeKind::Bending)
        .nth(1)
        .map_or(0.0, |m| m.frequency_hz);
    (1.15 * (4.5 * peak).max(mode2).max(5.0 * r.spectrum.resolution_hz)).min(nyq)
}

/// (3) Raw and analysed single-sided amplitude spectra with peaks, resolution and modes.
pub fn spectrum<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    r: &Results,
    st: &Style,
) -> Result<Drawn, PlotError> {
    root.fill(&WHITE).map_err(err)?;
    let sp = &r.spectrum;
    let fmax = spectrum_fmax(r);
    let cols = columns(root);
    let pts = |s: &numerics::spectrum::Spectrum| -> Vec<(f64, f64)> {
        let n = ((fmax / s.bin_hz).ceil() as usize + 1).min(s.amplitude.len());
        let f: Vec<f64> = (0..n).map(|k| s.freq_hz(k)).collect();
        decimate(&f, &s.amplitude[..n], 0.0, fmax, cols)
    };
    let raw = pts(&sp.raw);
    let ana = pts(&sp.analysed);
    let top = raw
        .iter()
        .chain(&ana)
        .map(|p| p.1)
        .fold(0.0f64, f64::max)
        .max(1e-300);
    let title = format!(
        "Amplitude spectrum of the {} — Δf = 1/T = {:.4} Hz",
        r.scenario.spectrum_signal.label(),
        sp.resolution_hz
    );
    let mut builder = ChartBuilder::on(root);
    builder
        .margin(st.px(8.0))
        .caption(title, st.font(13.0))
        .x_label_area_size(st.px(34.0))
        .y_label_area_size(st.px(56.0));
    let floor = top * 1e-7;
    let clamp = |v: Vec<(f64, f64)>| -> Vec<(f64, f64)> {
        v.into_iter().map(|(f, a)| (f, a.max(floor))).collect()
    };
    macro_rules! draw_body {
        ($chart:ident, $ylo:expr, $yhi:expr) => {{
            $chart
                .configure_mesh()
                .x_desc("f [Hz]")
                .y_desc(format!("amplitude [{}]", r.scenario.spectrum_signal.unit()))
                .y_label_formatter(&|v| {
                    if st.log_amplitude {
                        format!("{v:.0e}")
                    } else {
                        format!("{v:.3}")
                    }
                })
                .label_style(st.font(11.0))
                .axis_desc_style(st.font(12.0))
                .light_line_style(WHITE.mix(0.0))
                .draw()
                .map_err(err)?;
            let band = r.scenario.resonance_margin_percent / 100.0;
            for m in r.modes.iter().filter(|m| m.frequency_hz <= fmax) {
                let (a, b) = (
                    m.frequency_hz * (1.0 - band),
                    (m.frequency_hz * (1.0 + band)).min(fmax),
                );
                $chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(a, $ylo), (b, $yhi)],
                        RED.mix(0.08).filled(),
                    )))
                    .map_err(err)?;
                $chart
                    .draw_series(std::iter::once(PathElement::new(
                        vec![(m.frequency_hz, $ylo), (m.frequency_hz, $yhi)],
                        st.line(RED, 1.0),
                    )))
                    .map_err(err)?;
                $chart
                    .draw_series(std::iter::once(Text::new(
                        format!("mode {} {:.0} Hz", m.index, m.frequency_hz),
                        (m.frequency_hz, $yhi),
                        st.font(10.0).color(&RED),
                    )))
                    .map_err(err)?;
            }
            $chart
                .draw_series(LineSeries::new(clamp(raw), st.line(GREY, 1.0)))
                .map_err(err)?;
            $chart
                .draw_series(LineSeries::new(clamp(ana), st.line(BLUE, 1.3)))
                .map_err(err)?;
            if let Some(p) = sp.peaks.first() {
                $chart
                    .draw_series(std::iter::once(Circle::new(
                        (p.freq_hz, p.amplitude.max(floor)),
                        st.px(4.0),
                        BLUE.filled(),
                    )))
                    .map_err(err)?;
                $chart
                    .draw_series(std::iter::once(Text::new(
                        format!(" analysed peak {:.2} Hz", p.freq_hz),
                        (p.freq_hz, p.amplitude.max(floor)),
                        st.font(11.0).color(&BLUE),
                    )))
                    .map_err(err)?;
            }
            let rp = &sp.raw_peak;
            $chart
                .draw_series(std::iter::once(Circle::new(
                    (rp.freq_hz, rp.amplitude.max(floor)),
                    st.px(4.0),
                    INK.filled(),
                )))
                .map_err(err)?;
            let tag = if sp.raw_peak_in_first_bin {
                format!(" ← raw peak {:.4} Hz = 1/T (bin 1)", rp.freq_hz)
            } else {
                format!(" raw peak {:.2} Hz", rp.freq_hz)
            };
            $chart
                .draw_series(std::iter::once(Text::new(
                    tag,
                    (rp.freq_hz, rp.amplitude.max(floor)),
                    st.font(11.0),
                )))
                .map_err(err)?;
            legend(
                root,
                $chart.plotting_area().get_pixel_range(),
                &[
                    ("raw (paper: rectangular, no detrend)", GREY),
                    ("analysed (detrend, Hann, padded)", BLUE),
                    ("compensator modes ± margin", RED),
                ],
                Corner::UpperRight,
                st,
            )?;
        }};
    }
    if st.log_amplitude {
        let mut chart = builder
            .build_cartesian_2d(0.0..fmax, (floor..top * 3.0).log_scale())
            .map_err(err)?;
        draw_body!(chart, floor, top * 3.0);
    } else {
        let mut chart = builder
            .build_cartesian_2d(0.0..fmax, 0.0..top * 1.08)
            .map_err(err)?;
        draw_body!(chart, 0.0, top * 1.08);
    }
    done(root)
}

/// An excitation's marker on the mode plot.
struct Marker {
    /// Index in [`Results::excitations`].
    excitation: usize,
    /// Where it is drawn: (f [Hz], harmonic [-]).
    at: (f64, f64),
    /// Its centre [px, in the root area].
    px: (i32, i32),
    /// The box it covers [px].
    rect: Rect,
    /// Its fill.
    style: ShapeStyle,
}

/// A label of the mode plot before it is placed.
struct PlotLabel {
    /// Its text.
    text: String,
    /// Its font and colour.
    font: TextStyle<'static>,
    /// The point it belongs to [px, in the root area].
    anchor: (i32, i32),
    /// How it looks for room.
    search: Search,
}

/// (4) Compensator modes against the excitations and their harmonics, with the margin band.
pub fn resonance<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    r: &Results,
    st: &Style,
) -> Result<Drawn, PlotError> {
    root.fill(&WHITE).map_err(err)?;
    let fs: Vec<f64> = r
        .excitations
        .iter()
        .map(|e| e.frequency_hz)
        .chain(r.modes.iter().map(|m| m.frequency_hz))
        .filter(|f| *f > 0.0)
        .collect();
    let (lo, hi) = fs
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &f| (a.min(f), b.max(f)));
    let (lo, hi) = if lo.is_finite() {
        (lo / 2.0, hi * 2.0)
    } else {
        (0.1, 1e4)
    };
    let mut chart = ChartBuilder::on(root)
        .margin(st.px(8.0))
        .caption(
            format!(
                "Excitations against compensator modes (±{:.0} % band)",
                r.scenario.resonance_margin_percent
            ),
            st.font(13.0),
        )
        .x_label_area_size(st.px(34.0))
        .y_label_area_size(st.px(40.0))
        .build_cartesian_2d((lo..hi).log_scale(), 0.0..5.0)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("f [Hz] (log)")
        .y_desc("harmonic")
        .y_labels(6)
        .label_style(st.font(11.0))
        .axis_desc_style(st.font(12.0))
        .light_line_style(WHITE.mix(0.0))
        .draw()
        .map_err(err)?;
    let band = r.scenario.resonance_margin_percent / 100.0;
    let resonant = |i: usize| {
        r.resonance
            .iter()
            .any(|row| row.excitation_index == i && row.verdict == Verdict::Resonant)
    };
    // Everything is placed in `root`'s pixels: the plotting area, the legend, the
    // markers and the labels, so that no label covers another, the legend or a marker,
    // or leaves the plotting area.
    let base = root.get_base_pixel();
    let to_root = |(x, y): (i32, i32)| (x.saturating_sub(base.0), y.saturating_sub(base.1));
    let (px, py) = chart.plotting_area().get_pixel_range();
    let area = Rect::from_ranges(px, py).shift(-base.0, -base.1);
    let area_px = (area.x0..area.x1, area.y0..area.y1);
    let entries = [
        ("mode (B bending, A axial, T torsion)", RED),
        ("block natural frequency", GREEN),
        ("analysed peak, harmonic (measured lines only)", BLUE),
        ("raw peak (paper)", INK),
    ];
    let legend_box = legend_rect(root, &area_px, &entries, None, Corner::UpperLeft, st)?;
    let on_axis = |f: f64| f > 0.0 && f.is_finite();
    let radius = st.px(4.5);
    let r_px = radius as i32;
    let markers: Vec<Marker> = r
        .excitations
        .iter()
        .enumerate()
        .filter(|(_, e)| on_axis(e.frequency_hz))
        .map(|(i, e)| {
            let (y, c) = match e.source {
                Source::RawPeak => (0.5, INK),
                Source::BlockNatural => (1.0, GREEN),
                Source::AnalysedPeak { .. } => (f64::from(e.harmonic), BLUE),
            };
            let style = if resonant(i) {
                RED.filled()
            } else {
                c.filled()
            };
            let at = (e.frequency_hz, y);
            let px = to_root(chart.backend_coord(&at));
            Marker {
                excitation: i,
                at,
                px,
                rect: Rect::around(px, r_px),
                style,
            }
        })
        .collect();
    // The labels, in order of priority: the modes, the resonant excitations, the rest.
    let mode_font = st.font(10.0).color(&RED);
    let value_font = st.font(10.0);
    let mut labels: Vec<PlotLabel> = Vec::new();
    for m in r.modes.iter().filter(|m| on_axis(m.frequency_hz)) {
        let kind = match m.kind {
            ModeKind::Bending => "B",
            ModeKind::Axial => "A",
            ModeKind::Torsion => "T",
            ModeKind::Ovalling => "O",
        };
        let x = to_root(chart.backend_coord(&(m.frequency_hz, 5.0))).0;
        labels.push(PlotLabel {
            text: format!("{kind}{}", m.order),
            font: mode_font.clone(),
            anchor: (x, area.y0),
            search: Search::Below,
        });
    }
    let mut valued: Vec<&Marker> = markers
        .iter()
        .filter(|m| r.excitations[m.excitation].harmonic == 1 || resonant(m.excitation))
        .collect();
    valued.sort_by_key(|m| !resonant(m.excitation));
    for m in valued {
        let e = &r.excitations[m.excitation];
        labels.push(PlotLabel {
            text: format!("{} {:.3} Hz", e.label, e.frequency_hz),
            font: value_font.clone(),
            anchor: m.px,
            search: Search::Beside,
        });
    }
    let mut items = Vec::with_capacity(labels.len());
    for l in &labels {
        let (offset, max_rows) = match l.search {
            Search::Below => (st.px(3.0) as i32, u32::MAX),
            Search::Beside => (r_px + st.px(3.0) as i32, 3),
        };
        items.push(LabelBox {
            anchor: l.anchor,
            size: root.estimate_text_size(&l.text, &l.font).map_err(err)?,
            offset,
            spacing: st.px(2.0) as i32,
            search: l.search,
            max_rows,
        });
    }
    let mut avoid: Vec<Rect> = markers.iter().map(|m| m.rect).collect();
    avoid.push(legend_box);
    let mut layout = place_labels(&items, area, &avoid);
    // Labels left out are counted in a note on the legend's last line: the labels are
    // placed again around the legend with that line (sized for the longest count).
    let mut note = None;
    if layout.dropped() > 0 {
        let widest = left_out_note(items.len().max(2));
        let noted = legend_rect(
            root,
            &area_px,
            &entries,
            Some(&widest),
            Corner::UpperLeft,
            st,
        )?;
        if let Some(last) = avoid.last_mut() {
            *last = noted;
        }
        layout = place_labels(&items, area, &avoid);
        note = (layout.dropped() > 0).then(|| left_out_note(layout.dropped()));
    }
    for m in &r.modes {
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [
                    (m.frequency_hz * (1.0 - band), 0.0),
                    (m.frequency_hz * (1.0 + band), 5.0),
                ],
                RED.mix(0.1).filled(),
            )))
            .map_err(err)?;
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(m.frequency_hz, 0.0), (m.frequency_hz, 5.0)],
                st.line(RED, 1.0),
            )))
            .map_err(err)?;
    }
    // A label moved off its marker's row gets a leader, drawn under the markers.
    for (l, placed) in labels.iter().zip(&layout.boxes) {
        if let (Search::Beside, Some(p)) = (l.search, placed) {
            if p.displaced {
                root.draw(&PathElement::new(
                    vec![l.anchor, p.rect.nearest(l.anchor)],
                    GREY.stroke_width(1),
                ))
                .map_err(err)?;
            }
        }
    }
    for m in &markers {
        chart
            .draw_series(std::iter::once(Circle::new(m.at, radius, m.style)))
            .map_err(err)?;
    }
    // Without a note the legend is no larger than the box the labels kept clear of.
    legend_noted(
        root,
        area_px,
        &entries,
        note.as_deref(),
        Corner::UpperLeft,
        st,
    )?;
    let top_left = Pos::new(HPos::Left, VPos::Top);
    for (l, placed) in labels.iter().zip(&layout.boxes) {
        if let Some(p) = placed {
            root.draw(&Text::new(
                l.text.clone(),
                (p.rect.x0, p.rect.y0),
                l.font.clone().pos(top_left),
            ))
            .map_err(err)?;
        }
    }
    done(root)
}

/// The note a plot draws when `n` labels found no room.
fn left_out_note(n: usize) -> String {
    if n == 1 {
        "1 label left out: see the table".to_owned()
    } else {
        format!("{n} labels left out: see the table")
    }
}

/// (5) The friction law μ(v) at the block's normal force (the paper's Fig. 8).
pub fn friction_law<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    r: &Results,
    st: &Style,
) -> Result<Drawn, PlotError> {
    root.fill(&WHITE).map_err(err)?;
    let t = r.friction.normal_force_kn;
    // The operating point over the run: μ against the speed it is evaluated at.
    let speed = match r.scenario.friction_speed {
        FrictionSpeed::Wheel => r.series.col(BlockColumn::VWheel),
        FrictionSpeed::Relative => r.series.col(BlockColumn::VRel),
    };
    let v_run = speed.iter().fold(0.0f64, |a, v| a.max(v.abs())) * 3.6;
    let vmax = r.scenario.initial_speed_kmh.max(v_run).max(1.0) * 1.1;
    let karwatzki = |k| FrictionCurve::Karwatzki(FrictionLaw::Karwatzki { k }.at_force(t));
    let laws = [
        (karwatzki(CAST_IRON_K), GREY, "cast iron, Eq. 16"),
        (karwatzki(COMPOSITE_K), GREEN, "composite, Eq. 17"),
        (
            study::inputs::friction_curve(&r.scenario, t),
            BLUE,
            "selected",
        ),
    ];
    let curve = |l: &FrictionCurve| -> Vec<(f64, f64)> {
        (0..=200)
            .map(|i| vmax * i as f64 / 200.0)
            .map(|v| (v, l.mu(v / 3.6)))
            .collect()
    };
    let trace: Vec<(f64, f64)> = speed
        .iter()
        .zip(r.series.col(BlockColumn::Mu))
        .map(|(v, m)| (v * 3.6, *m))
        .collect();
    let (lo, hi) = range(
        laws.iter()
            .flat_map(|(l, _, _)| curve(l))
            .map(|p| p.1)
            .chain(trace.iter().map(|p| p.1)),
    );
    let mut chart = ChartBuilder::on(root)
        .margin(st.px(8.0))
        .caption(format!("Friction law μ(v) at N = {t:.4} kN"), st.font(13.0))
        .x_label_area_size(st.px(34.0))
        .y_label_area_size(st.px(48.0))
        .build_cartesian_2d(0.0..vmax, lo.min(0.0).max(lo - 0.05)..hi)
        .map_err(err)?;
    axes(&mut chart, "v [km/h]", "μ [-]", st)?;
    let v0 = r.scenario.initial_speed_kmh;
    chart
        .draw_series(std::iter::once(Rectangle::new(
            [(0.0, lo.min(0.0).max(lo - 0.05)), (v0, hi)],
            BLUE.mix(0.05).filled(),
        )))
        .map_err(err)?;
    for (l, c, name) in laws {
        let w = if name == "selected" { 2.2 } else { 1.2 };
        chart
            .draw_series(LineSeries::new(curve(&l), st.line(c, w)))
            .map_err(err)?;
    }
    // The operating point's path over the run (stick: the vertical stretch at v = 0).
    let step = (trace.len() / 2000).max(1);
    chart
        .draw_series(LineSeries::new(
            trace.iter().step_by(step).copied(),
            st.line(ORANGE, 1.0),
        ))
        .map_err(err)?;
    legend(
        root,
        chart.plotting_area().get_pixel_range(),
        &[
            ("cast iron, Eq. 16", GREY),
            ("composite, Eq. 17", GREEN),
            ("selected", BLUE),
            ("operating point over the run", ORANGE),
        ],
        Corner::UpperRight,
        st,
    )?;
    done(root)
}
/// (6) Mesh convergence of the first two bending modes (the paper's Fig. 17).
pub fn convergence<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    r: &Results,
    st: &Style,
) -> Result<Drawn, PlotError> {
    root.fill(&WHITE).map_err(err)?;
    let c = &r.convergence;
    let n_max = c.last().map_or(128.0, |p| f64::from(p.elements)).max(2.0);
    let (a_lo, a_hi) = range(c.iter().map(|p| p.f1_hz).chain([216.5]));
    let (b_lo, b_hi) = range(c.iter().filter_map(|p| p.f2_hz).chain([1298.3]));
    let mut chart = ChartBuilder::on(root)
        .margin(st.px(8.0))
        .caption("Mesh convergence of modes 1 and 2", st.font(13.0))
        .x_label_area_size(st.px(34.0))
        .y_label_area_size(st.px(52.0))
        .right_y_label_area_size(st.px(52.0))
        .build_cartesian_2d((1.0..n_max * 1.2).log_scale(), a_lo..a_hi)
        .map_err(err)?
        .set_secondary_coord((1.0..n_max * 1.2).log_scale(), b_lo..b_hi);
    // Label the meshes that were computed (powers of two), not every log tick.
    chart
        .configure_mesh()
        .x_desc("elements (log)")
        .y_desc("f₁ [Hz]")
        .x_label_formatter(&|v| {
            let n = v.round();
            if (v - n).abs() < 1e-6 && n >= 1.0 && (n as u64).is_power_of_two() {
                format!("{n:.0}")
            } else {
                String::new()
            }
        })
        .label_style(st.font(11.0))
        .axis_desc_style(st.font(12.0))
        .light_line_style(WHITE.mix(0.0))
        .draw()
        .map_err(err)?;
    secondary_axis(&mut chart, "f₂ [Hz]", st)?;
    let p1: Vec<(f64, f64)> = c.iter().map(|p| (f64::from(p.elements), p.f1_hz)).collect();
    let p2: Vec<(f64, f64)> = c
        .iter()
        .filter_map(|p| Some((f64::from(p.elements), p.f2_hz?)))
        .collect();
    chart
        .draw_series(LineSeries::new(p1.clone(), st.line(BLUE, 1.5)))
        .map_err(err)?;
    chart
        .draw_series(
            p1.iter()
                .map(|&p| Circle::new(p, st.px(3.0), BLUE.filled())),
        )
        .map_err(err)?;
    chart
        .draw_secondary_series(LineSeries::new(p2.clone(), st.line(GREEN, 1.5)))
        .map_err(err)?;
    chart
        .draw_secondary_series(
            p2.iter()
                .map(|&p| Circle::new(p, st.px(3.0), GREEN.filled())),
        )
        .map_err(err)?;
    chart
        .draw_series(std::iter::once(PathElement::new(
            vec![(1.0, 216.5), (n_max * 1.2, 216.5)],
            st.line(RED, 1.0),
        )))
        .map_err(err)?;
    chart
        .draw_secondary_series(std::iter::once(PathElement::new(
            vec![(1.0, 1298.3), (n_max * 1.2, 1298.3)],
            st.line(RED, 1.0),
        )))
        .map_err(err)?;
    legend(
        root,
        chart.plotting_area().get_pixel_range(),
        &[
            ("f₁ (left axis)", BLUE),
            ("f₂ (right axis)", GREEN),
            ("paper: 216.5 / 1298.3 Hz", RED),
        ],
        Corner::UpperRight,
        st,
    )?;
    done(root)
}

/// (7) The frozen-speed growth rate σ(t) along the stop, unstable stretches shaded.
pub fn stability<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    r: &Results,
    st: &Style,
) -> Result<Drawn, PlotError> {
    root.fill(&WHITE).map_err(err)?;
    let Some(stab) = &r.stability else {
        return note(
            root,
            "The stability of sliding is not available for this scenario.",
            st,
        );
    };
    let t1 = stab.sigma.last().map_or(1.0, |p| p.t_s).max(1e-9);
    let span = st.span(0.0, t1);
    let pts: Vec<(f64, f64)> = stab
        .sigma
        .iter()
        .filter(|p| (span.0..=span.1).contains(&p.t_s))
        .map(|p| (p.t_s, p.sigma_1_s))
        .collect();
    let (lo, hi) = range(pts.iter().map(|p| p.1).chain([0.0]));
    let mut chart = ChartBuilder::on(root)
        .margin(st.px(8.0))
        .caption(
            format!(
                "Growth rate σ(t) of sliding — {:.1} e-folds in the stop",
                stab.e_folds
            ),
            st.font(13.0),
        )
        .x_label_area_size(st.px(34.0))
        .y_label_area_size(st.px(52.0))
        .build_cartesian_2d(span.0..span.1, lo..hi)
        .map_err(err)?;
    axes(&mut chart, "t [s]", "σ [1/s]", st)?;
    draw_cursor(&mut chart, st, lo, hi)?;
    chart
        .draw_series(stab.unstable_intervals.iter().filter_map(|i| {
            let (a, b) = (i.start_s.max(span.0), i.end_s.min(span.1));
            (a < b).then(|| Rectangle::new([(a, lo), (b, hi)], RED.mix(0.12).filled()))
        }))
        .map_err(err)?;
    chart
        .draw_series(std::iter::once(PathElement::new(
            vec![(span.0, 0.0), (span.1, 0.0)],
            st.line(GREY, 1.0),
        )))
        .map_err(err)?;
    chart
        .draw_series(LineSeries::new(pts, st.line(BLUE, 1.6)))
        .map_err(err)?;
    let area = chart.plotting_area().get_pixel_range();
    legend(
        root,
        area.clone(),
        &[
            ("σ = max Re λ at the speed of t", BLUE),
            ("σ > 0: sliding unstable", RED),
        ],
        Corner::UpperRight,
        st,
    )?;
    done_time(root, area.0, span)
}

/// A plot that has nothing to show says why.
fn note<DB: DrawingBackend>(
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
fn heat(u: f64) -> RGBColor {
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

/// (8) The spectrogram: amplitude in dB over time and frequency, with f_n and the modes.
pub fn spectrogram<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    r: &Results,
    st: &Style,
) -> Result<Drawn, PlotError> {
    root.fill(&WHITE).map_err(err)?;
    let Some(g) = &r.spectrogram_grid else {
        return note(
            root,
            "The record is shorter than two spectrogram windows.",
            st,
        );
    };
    let (frames, bins) = (g.times_s.len(), g.freqs_hz.len());
    if frames == 0 || bins < 2 {
        return note(root, "The spectrogram is empty.", st);
    }
    // Up to 4 f_n (or the Nyquist frequency), in at most 160 rows (max of the bins in a row).
    let f_top = (4.0 * r.response.natural_frequency_hz)
        .min(g.freqs_hz[bins - 1])
        .max(g.bin_hz * 4.0);
    let k_top = ((f_top / g.bin_hz).ceil() as usize).min(bins - 1).max(2);
    let per_row = k_top.div_ceil(160).max(1);
    let rows = k_top.div_ceil(per_row);
    // dB is monotonic in the amplitude: the largest level is that of the largest
    // amplitude, and a cell's level that of its largest bin (one logarithm per cell).
    let db_top = numerics::stft::db(
        g.amplitude
            .iter()
            .copied()
            .filter(|v| v.is_finite())
            .fold(0.0, f64::max),
    );
    let db_floor = db_top - 80.0;
    // The record's own time axis (as on the other time plots, so that they share a
    // window); the frames cover it less half a window at each end.
    let record_s = r
        .series
        .col(BlockColumn::Time)
        .last()
        .copied()
        .unwrap_or(0.0);
    let (t0, t1) = st.span(0.0, record_s.max(g.times_s[frames - 1] + 0.5 * g.hop_s));
    let mut chart = ChartBuilder::on(root)
        .margin(st.px(8.0))
        .caption(
            format!(
                "Spectrogram of the {} — window {:.0} ms, 80 dB scale",
                r.scenario.spectrum_signal.label(),
                g.window_s * 1e3
            ),
            st.font(13.0),
        )
        .x_label_area_size(st.px(34.0))
        .y_label_area_size(st.px(52.0))
        .build_cartesian_2d(t0..t1, 0.0..f_top)
        .map_err(err)?;
    axes(&mut chart, "t [s]", "f [Hz]", st)?;
    let mut cells = Vec::with_capacity(frames * rows);
    for (j, &t) in g.times_s.iter().enumerate() {
        let (a, b) = ((t - 0.5 * g.hop_s).max(t0), (t + 0.5 * g.hop_s).min(t1));
        if a >= b {
            continue;
        }
        for row in 0..rows {
            let (k0, k1) = (row * per_row, ((row + 1) * per_row).min(k_top));
            let db = numerics::stft::db(
                g.amplitude
                    .get(j * bins + k0..j * bins + k1)
                    .unwrap_or(&[])
                    .iter()
                    .copied()
                    .fold(0.0, f64::max),
            );
            let u = (db - db_floor) / 80.0;
            cells.push(Rectangle::new(
                [(a, k0 as f64 * g.bin_hz), (b, k1 as f64 * g.bin_hz)],
                heat(u).filled(),
            ));
        }
    }
    chart.draw_series(cells).map_err(err)?;
    let mut lines = vec![(r.response.natural_frequency_hz, WHITE)];
    lines.extend(
        r.modes
            .iter()
            .filter(|m| m.frequency_hz < f_top)
            .map(|m| (m.frequency_hz, RED)),
    );
    for (f, c) in lines {
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(t0, f), (t1, f)],
                st.line(c, 1.0),
            )))
            .map_err(err)?;
    }
    let area = chart.plotting_area().get_pixel_range();
    legend(
        root,
        area.clone(),
        &[("block f_n", WHITE), ("compensator modes", RED)],
        Corner::UpperRight,
        st,
    )?;
    if let Some(t) = st.cursor_s.filter(|t| (t0..=t1).contains(t)) {
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(t, 0.0), (t, f_top)],
                st.line(WHITE, 1.5),
            )))
            .map_err(err)?;
    }
    done_time(root, area.0, (t0, t1))
}

/// (9) Phase portraits: the friction force against v_rel (the characteristic the motion
/// traces; stick is the vertical stretch at v_rel = 0) and y against ẏ.
pub fn phase_portrait<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    r: &Results,
    st: &Style,
) -> Result<Drawn, PlotError> {
    root.fill(&WHITE).map_err(err)?;
    let s = &r.series;
    let step = (s.len() / 4000).max(1);
    let pick = |a: BlockColumn, b: BlockColumn| -> Vec<(f64, f64)> {
        s.col(a)
            .iter()
            .zip(s.col(b))
            .step_by(step)
            .map(|(x, y)| (*x, *y))
            .collect()
    };
    let halves = root.split_evenly((1, 2));
    for (area, (xs, ys, xd, yd, title, xscale, yscale)) in halves.iter().zip([
        (
            BlockColumn::VRel,
            BlockColumn::Friction,
            "v_rel [m/s]",
            "F_u [N]",
            "Friction force against v_rel",
            1.0,
            1.0,
        ),
        (
            BlockColumn::Ydot,
            BlockColumn::Y,
            "ẏ [m/s]",
            "y [mm]",
            "Displacement against velocity",
            1.0,
            1e3,
        ),
    ]) {
        let pts: Vec<(f64, f64)> = pick(xs, ys)
            .into_iter()
            .map(|(x, y)| (x * xscale, y * yscale))
            .collect();
        let (xlo, xhi) = range(pts.iter().map(|p| p.0));
        let (ylo, yhi) = range(pts.iter().map(|p| p.1));
        let mut chart = ChartBuilder::on(area)
            .margin(st.px(8.0))
            .caption(title, st.font(12.0))
            .x_label_area_size(st.px(34.0))
            .y_label_area_size(st.px(52.0))
            .build_cartesian_2d(xlo..xhi, ylo..yhi)
            .map_err(err)?;
        axes(&mut chart, xd, yd, st)?;
        chart
            .draw_series(LineSeries::new(pts, st.line(BLUE, 1.0)))
            .map_err(err)?;
    }
    done(root)
}

/// Where a map's cells lie on the backend, so that a click can be turned back into the
/// two keys' values ([`MapFrame::value_at`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MapFrame {
    /// Plotting area in backend pixels: x from `px.0` to `px.1`, y from `py.0` (top) to
    /// `py.1` (bottom).
    pub px: (i32, i32),
    /// See `px`.
    pub py: (i32, i32),
    /// Axis-space range across (the value, or its natural log on a log axis).
    pub u: (f64, f64),
    /// Axis-space range up.
    pub w: (f64, f64),
    /// Whether each axis is logarithmic.
    pub log: (bool, bool),
}

impl MapFrame {
    /// The (x, y) values under backend pixel (`x_px`, `y_px`), or `None` outside the
    /// plotting area.
    pub fn value_at(&self, x_px: f64, y_px: f64) -> Option<(f64, f64)> {
        let fx = (x_px - f64::from(self.px.0)) / f64::from(self.px.1 - self.px.0).max(1.0);
        let fy = (f64::from(self.py.1) - y_px) / f64::from(self.py.1 - self.py.0).max(1.0);
        if !((0.0..=1.0).contains(&fx) && (0.0..=1.0).contains(&fy)) {
            return None;
        }
        let back = |f: f64, (a, b): (f64, f64), log: bool| {
            let u = a + f * (b - a);
            if log {
                u.exp()
            } else {
                u
            }
        };
        Some((back(fx, self.u, self.log.0), back(fy, self.w, self.log.1)))
    }
}

/// Axis-space coordinate of a key value (natural log on a log-scaled key).
fn axis_space(axis: &study::map::Axis) -> (bool, Vec<f64>) {
    let log = axis.key.slider.scale == study::scenario::Scale::Log
        && axis.values.iter().all(|v| *v > 0.0);
    let u = axis
        .values
        .iter()
        .map(|&v| if log { v.ln() } else { v })
        .collect();
    (log, u)
}

/// Cell edges in axis space: midpoints between values, half a step beyond the ends.
fn cell_edges(u: &[f64]) -> Vec<f64> {
    let n = u.len();
    if n == 0 {
        return Vec::new();
    }
    if n == 1 {
        let h = (u[0].abs() * 0.05).max(1e-9);
        return vec![u[0] - h, u[0] + h];
    }
    let mut e = Vec::with_capacity(n + 1);
    e.push(u[0] - 0.5 * (u[1] - u[0]));
    for k in 0..n - 1 {
        e.push(0.5 * (u[k] + u[k + 1]));
    }
    e.push(u[n - 1] + 0.5 * (u[n - 1] - u[n - 2]));
    e
}

fn axis_title(axis: &study::map::Axis, log: bool) -> String {
    let unit = if axis.key.unit.is_empty() {
        "-"
    } else {
        axis.key.unit
    };
    format!(
        "{} [{unit}]{}",
        axis.key.label,
        if log { ", log scale" } else { "" }
    )
}

/// The stability map of `view` (any two keys, any metric): cells coloured by the metric
/// (growth: red unstable, blue stable, the boundary σ = 0 drawn; amplitude and stick
/// fraction: from white to purple), cells not computed yet in grey, the scenario at
/// `here` marked, and the keyboard's cell `focus` (ix, iy) outlined. Returns where the
/// cells lie, for clicks.
pub fn stability_map_view<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    view: &study::map::MapView,
    here: Option<(f64, f64)>,
    focus: Option<(usize, usize)>,
    caption: &str,
    st: &Style,
) -> Result<MapFrame, PlotError> {
    use study::map::Metric;
    root.fill(&WHITE).map_err(err)?;
    let (nx, ny) = (view.x.values.len(), view.y.values.len());
    let (logx, u) = axis_space(&view.x);
    let (logy, w) = axis_space(&view.y);
    let (eu, ew) = (cell_edges(&u), cell_edges(&w));
    let (Some(&u0), Some(&u1), Some(&w0), Some(&w1)) =
        (eu.first(), eu.last(), ew.first(), ew.last())
    else {
        return Err(PlotError(
            "a map needs at least one value on each axis".into(),
        ));
    };
    let (ulo, uhi) = (u0.min(u1), u0.max(u1));
    let (wlo, whi) = (w0.min(w1), w0.max(w1));
    let fmt_axis = |log: bool| {
        move |v: &f64| {
            let x = if log { v.exp() } else { *v };
            study::scenario::fmt_num(format!("{x:.3e}").parse().unwrap_or(x))
        }
    };
    let (fx, fy) = (fmt_axis(logx), fmt_axis(logy));
    let mut chart = ChartBuilder::on(root)
        .margin(st.px(8.0))
        .caption(caption, st.font(13.0))
        .x_label_area_size(st.px(34.0))
        .y_label_area_size(st.px(56.0))
        .build_cartesian_2d(ulo..uhi, wlo..whi)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(axis_title(&view.x, logx))
        .y_desc(axis_title(&view.y, logy))
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .label_style(st.font(11.0))
        .axis_desc_style(st.font(12.0))
        .light_line_style(WHITE.mix(0.0))
        .draw()
        .map_err(err)?;
    let vmax = view
        .points
        .iter()
        .filter_map(|p| p.value)
        .map(f64::abs)
        .fold(1e-300, f64::max);
    const PURPLE: RGBColor = RGBColor(0x6a, 0x3d, 0x9a);
    let colour = |v: Option<f64>| -> RGBAColor {
        match (view.metric, v) {
            (_, None) => GREY.mix(0.25),
            (Metric::Growth, Some(v)) if v > 0.0 => {
                RED.mix(0.15 + 0.85 * (v / vmax).sqrt().min(1.0))
            }
            (Metric::Growth, Some(v)) => BLUE.mix(0.15 + 0.85 * (-v / vmax).sqrt().min(1.0)),
            (_, Some(v)) => PURPLE.mix(0.05 + 0.95 * (v.abs() / vmax).sqrt().min(1.0)),
        }
    };
    let mut cells = Vec::with_capacity(nx * ny);
    for iy in 0..ny {
        for ix in 0..nx {
            let v = view.at(ix, iy).and_then(|p| p.value);
            let pending = view.at(ix, iy).is_none();
            let c = if pending { GREY.mix(0.08) } else { colour(v) };
            cells.push(Rectangle::new(
                [(eu[ix], ew[iy]), (eu[ix + 1], ew[iy + 1])],
                c.filled(),
            ));
        }
    }
    chart.draw_series(cells).map_err(err)?;
    if view.metric == Metric::Growth {
        // The boundary σ = 0 between neighbouring cells of opposite sign.
        let val = |ix: usize, iy: usize| view.at(ix, iy).and_then(|p| p.value);
        let mut edges = Vec::new();
        for iy in 0..ny {
            for ix in 0..nx {
                let Some(a) = val(ix, iy) else { continue };
                if let Some(b) = val(ix + 1, iy) {
                    if (a > 0.0) != (b > 0.0) {
                        edges.push(vec![(eu[ix + 1], ew[iy]), (eu[ix + 1], ew[iy + 1])]);
                    }
                }
                if let Some(b) = (iy + 1 < ny).then(|| val(ix, iy + 1)).flatten() {
                    if (a > 0.0) != (b > 0.0) {
                        edges.push(vec![(eu[ix], ew[iy + 1]), (eu[ix + 1], ew[iy + 1])]);
                    }
                }
            }
        }
        chart
            .draw_series(
                edges
                    .into_iter()
                    .map(|e| PathElement::new(e, st.line(INK, 2.0))),
            )
            .map_err(err)?;
    }
    // The scenario, where it lies on the map (a point far outside would overflow the
    // backend's pixel coordinates).
    let mark = here.and_then(|(x, y)| {
        let to = |v: f64, log: bool| {
            if log {
                (v > 0.0).then(|| v.ln())
            } else {
                Some(v)
            }
        };
        let (a, b) = (to(x, logx)?, to(y, logy)?);
        ((ulo..=uhi).contains(&a) && (wlo..=whi).contains(&b)).then_some((a, b))
    });
    chart
        .draw_series(mark.map(|p| Circle::new(p, st.px(5.0), INK.filled())))
        .map_err(err)?;
    // The keyboard's cell: a dark outline on a white one, visible on any colour.
    if let Some((ix, iy)) = focus.filter(|&(ix, iy)| ix < nx && iy < ny) {
        for (c, w) in [(WHITE, 4.0), (INK, 2.0)] {
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(eu[ix], ew[iy]), (eu[ix + 1], ew[iy + 1])],
                    st.line(c, w),
                )))
                .map_err(err)?;
        }
    }
    let (rx, ry) = chart.plotting_area().get_pixel_range();
    let max_label = format!(
        "largest |{}| = {}",
        view.metric.column(),
        study::scenario::fmt_num(format!("{vmax:.3e}").parse().unwrap_or(vmax))
    );
    let entries: Vec<(&str, RGBColor)> = match view.metric {
        Metric::Growth => vec![
            ("σ > 0: unstable", RED),
            ("σ < 0: stable", BLUE),
            ("σ = 0", INK),
            ("this scenario", INK),
        ],
        _ => vec![(max_label.as_str(), PURPLE), ("this scenario", INK)],
    };
    legend(
        root,
        (rx.clone(), ry.clone()),
        &entries,
        Corner::UpperRight,
        st,
    )?;
    root.present().map_err(err)?;
    Ok(MapFrame {
        px: (rx.start, rx.end),
        py: (ry.start, ry.end),
        u: (ulo, uhi),
        w: (wlo, whi),
        log: (logx, logy),
    })
}

/// (10) The stability map of the scenario's model over its default axes (their slider
/// spans): the instant growth reading, as the page first shows it, at
/// [`STATIC_MAP_CELLS`] cells a side (the page's own map has [`MAP_CELLS`]).
pub fn stability_map<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    r: &Results,
    st: &Style,
) -> Result<Drawn, PlotError> {
    let Some((x, y)) = study::map::default_axes(&r.scenario, STATIC_MAP_CELLS) else {
        return note(root, "No map axes.", st);
    };
    let view = study::map::MapView::quick_growth(&r.scenario, x, y);
    let here = study::map::position(&r.scenario, Some(r), &view.x, &view.y);
    stability_map_view(
        root,
        &view,
        here,
        None,
        &map_caption(&r.scenario, view.metric),
        st,
    )
    .map(|_| Drawn::default())
}

/// Cells along each axis of the page's map.
pub const MAP_CELLS: usize = 32;

/// Cells along each axis of the map drawn from a [`Results`] alone (SVG, tests).
pub const STATIC_MAP_CELLS: usize = 16;

/// The caption of a map of `metric` for scenario `s`.
pub fn map_caption(s: &study::Scenario, metric: study::map::Metric) -> String {
    use study::map::Metric;
    let model = match s.model {
        study::scenario::ModelKind::Block => format!("μ at the {}", s.friction_speed.label()),
        study::scenario::ModelKind::ModeCoupling => "mode-coupling block".to_owned(),
    };
    match metric {
        Metric::Growth => format!("Stability map: largest growth rate σ [1/s], {model}"),
        Metric::Amplitude => format!("Vibration amplitude [m/s] of full runs, {model}"),
        Metric::Stick => format!("Share of the record in stick, {model}"),
    }
}

/// (11) Root locus of the mode-coupling model: Re λ against Im λ as μ sweeps the
/// friction slider's range, the scenario's μ marked, arrows towards rising μ.
pub fn root_locus<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    r: &Results,
    st: &Style,
) -> Result<Drawn, PlotError> {
    root.fill(&WHITE).map_err(err)?;
    let Some(mc) = &r.mode_coupling else {
        return note(root, "Set model = mode-coupling to see the root locus.", st);
    };
    let branch = |k: usize| -> Vec<(f64, f64)> {
        mc.locus
            .iter()
            .map(|p| (p.eigenvalues[k].re_1_s, p.eigenvalues[k].im_rad_s))
            .filter(|p| p.0.is_finite() && p.1.is_finite())
            .collect()
    };
    let all: Vec<(f64, f64)> = (0..4).flat_map(branch).collect();
    let (xlo, xhi) = range(all.iter().map(|p| p.0).chain([0.0]));
    let (ylo, yhi) = range(all.iter().map(|p| p.1));
    let mut chart = ChartBuilder::on(root)
        .margin(st.px(8.0))
        .caption(
            format!(
                "Root locus over μ — μ_crit = {} (undamped {})",
                mc.mu_critical.map_or("none".into(), |m| format!("{m:.4}")),
                mc.mu_critical_undamped
                    .map_or("none".into(), |m| format!("{m:.4}"))
            ),
            st.font(13.0),
        )
        .x_label_area_size(st.px(34.0))
        .y_label_area_size(st.px(60.0))
        .build_cartesian_2d(xlo..xhi, ylo..yhi)
        .map_err(err)?;
    axes(&mut chart, "Re λ [1/s]", "Im λ [rad/s]", st)?;
    chart
        .draw_series(std::iter::once(PathElement::new(
            vec![(0.0, ylo), (0.0, yhi)],
            st.line(GREY, 1.0),
        )))
        .map_err(err)?;
    for k in 0..4 {
        let b = branch(k);
        chart
            .draw_series(LineSeries::new(b.clone(), st.line(BLUE, 1.4)))
            .map_err(err)?;
        // An arrowhead every quarter of the branch, pointing towards rising μ.
        for w in b.windows(2).step_by((b.len() / 4).max(1)).skip(1) {
            chart
                .draw_series(std::iter::once(TriangleMarker::new(
                    w[1],
                    st.px(4.0),
                    BLUE.filled(),
                )))
                .map_err(err)?;
        }
    }
    // The scenario's eigenvalues, where they lie on the chart: with μ at v_rel the law's
    // slope adds to c_x, which the constant-μ locus does not have, and a point far
    // outside would overflow the backend's pixel coordinates.
    let (wx, wy) = (xhi - xlo, yhi - ylo);
    let inside = |e: &&physics::mode_coupling::Eigen| {
        (xlo - wx..=xhi + wx).contains(&e.re_1_s) && (ylo - wy..=yhi + wy).contains(&e.im_rad_s)
    };
    let shown: Vec<_> = mc.eigenvalues.iter().filter(inside).collect();
    chart
        .draw_series(
            shown
                .iter()
                .map(|e| Circle::new((e.re_1_s, e.im_rad_s), st.px(5.0), RED.filled())),
        )
        .map_err(err)?;
    let mark = if shown.len() == mc.eigenvalues.len() {
        "λ at this μ"
    } else {
        "λ at this μ (some off the chart: the law's slope damps or drives x)"
    };
    legend(
        root,
        chart.plotting_area().get_pixel_range(),
        &[("λ(μ), ▲ towards rising μ", BLUE), (mark, RED)],
        Corner::UpperLeft,
        st,
    )?;
    done(root)
}

/// (12) The two modes' frequencies and damping ratios against μ: the frequencies merge
/// where the damping ratios split.
pub fn coupling_modes<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    r: &Results,
    st: &Style,
) -> Result<Drawn, PlotError> {
    root.fill(&WHITE).map_err(err)?;
    let Some(mc) = &r.mode_coupling else {
        return note(
            root,
            "Set model = mode-coupling to see its modes against μ.",
            st,
        );
    };
    let halves = root.split_evenly((1, 2));
    let mu_lo = mc.locus.first().map_or(0.0, |p| p.mu);
    let mu_hi = mc.locus.last().map_or(1.0, |p| p.mu).max(mu_lo + 1e-9);
    for (area, (title, ydesc, pick)) in halves.iter().zip([
        (
            "Frequencies",
            "f [Hz]",
            (|e: &physics::mode_coupling::Eigen| e.frequency_hz)
                as fn(&physics::mode_coupling::Eigen) -> f64,
        ),
        (
            "Damping ratios",
            "ζ [-]",
            |e: &physics::mode_coupling::Eigen| e.damping_ratio,
        ),
    ]) {
        // The upper-half-plane eigenvalues (Im ≥ 0) are the two modes.
        let series: Vec<Vec<(f64, f64)>> = (0..4)
            .map(|k| {
                mc.locus
                    .iter()
                    .filter(|p| p.eigenvalues[k].im_rad_s >= 0.0)
                    .map(|p| (p.mu, pick(&p.eigenvalues[k])))
                    .filter(|p| p.1.is_finite())
                    .collect()
            })
            .collect();
        let (lo, hi) = range(series.iter().flatten().map(|p| p.1));
        let mut chart = ChartBuilder::on(area)
            .margin(st.px(8.0))
            .caption(title, st.font(12.0))
            .x_label_area_size(st.px(34.0))
            .y_label_area_size(st.px(52.0))
            .build_cartesian_2d(mu_lo..mu_hi, lo..hi)
            .map_err(err)?;
        axes(&mut chart, "μ [-]", ydesc, st)?;
        for line in series.into_iter().filter(|l| !l.is_empty()) {
            chart
                .draw_series(
                    line.into_iter()
                        .map(|p| Circle::new(p, st.px(1.5), BLUE.filled())),
                )
                .map_err(err)?;
        }
        for (m, c) in [(mc.mu_critical, RED), (Some(mc.mu), INK)] {
            if let Some(m) = m.filter(|m| (mu_lo..=mu_hi).contains(m)) {
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        vec![(m, lo), (m, hi)],
                        st.line(c, 1.2),
                    )))
                    .map_err(err)?;
            }
        }
    }
    done(root)
}

/// (13) The mode-coupling model's time response: x, y and the normal force N.
pub fn coupling_response<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    r: &Results,
    st: &Style,
) -> Result<Drawn, PlotError> {
    root.fill(&WHITE).map_err(err)?;
    let Some(resp) = r.mode_coupling.as_ref().and_then(|m| m.response.as_ref()) else {
        let why = r
            .mode_coupling
            .as_ref()
            .and_then(|m| m.response_error.clone());
        return note(
            root,
            &why.unwrap_or_else(|| "Set model = mode-coupling to see its time response.".into()),
            st,
        );
    };
    let t_all = resp.col(CoupledColumn::Time);
    let span = st.span(0.0, t_all.last().copied().unwrap_or(1.0).max(1e-9));
    let k = in_span(t_all, span);
    let col = |c: CoupledColumn| resp.col(c).get(k.clone()).unwrap_or(&[]);
    let t_s = col(CoupledColumn::Time);
    let (t0, t1) = span;
    let cols = columns(root);
    let um = |v: &[f64]| v.iter().map(|x| x * 1e6).collect::<Vec<f64>>();
    let (x, y) = (um(col(CoupledColumn::X)), um(col(CoupledColumn::Y)));
    let halves = root.split_evenly((2, 1));
    let (lo, hi) = range(x.iter().chain(&y).copied());
    let mut chart = ChartBuilder::on(&halves[0])
        .margin(st.px(8.0))
        .caption("Displacements from the disturbance", st.font(12.0))
        .x_label_area_size(st.px(30.0))
        .y_label_area_size(st.px(56.0))
        .build_cartesian_2d(t0..t1, lo..hi)
        .map_err(err)?;
    axes(&mut chart, "t [s]", "x, y [µm]", st)?;
    draw_cursor(&mut chart, st, lo, hi)?;
    for (v, c) in [(&x, BLUE), (&y, ORANGE)] {
        chart
            .draw_series(LineSeries::new(
                decimate(t_s, v, t0, t1, cols),
                st.line(c, 1.0),
            ))
            .map_err(err)?;
    }
    let area = chart.plotting_area().get_pixel_range();
    legend(
        root,
        area.clone(),
        &[("x tangential", BLUE), ("y normal", ORANGE)],
        Corner::UpperLeft,
        st,
    )?;
    let (nlo, nhi) = range(col(CoupledColumn::Normal).iter().copied());
    let mut chart = ChartBuilder::on(&halves[1])
        .margin(st.px(8.0))
        .caption("Normal force N = max(0, N₀ + k_c y)", st.font(12.0))
        .x_label_area_size(st.px(30.0))
        .y_label_area_size(st.px(56.0))
        .build_cartesian_2d(t0..t1, nlo..nhi)
        .map_err(err)?;
    axes(&mut chart, "t [s]", "N [N]", st)?;
    draw_cursor(&mut chart, st, nlo, nhi)?;
    chart
        .draw_series(LineSeries::new(
            decimate(t_s, col(CoupledColumn::Normal), t0, t1, cols),
            st.line(GREEN, 1.0),
        ))
        .map_err(err)?;
    done_time(root, area.0, span)
}

/// Length of the paper's block that the schematic's block stands for [m] (a tread
/// brake block is about 320 mm long): the scale against which displacements are
/// exaggerated.
pub const SCHEMATIC_BLOCK_LENGTH_M: f64 = 0.32;

/// Side of the mode-coupling block that the schematic's block stands for [m].
pub const SCHEMATIC_COUPLING_BLOCK_M: f64 = 0.05;

/// The sample of a uniform record at time `t_s` [s] (nearest, clamped).
fn sample_at(t: &[f64], t_s: f64) -> Option<usize> {
    let n = t.len();
    if n == 0 {
        return None;
    }
    let dt = if n > 1 { t[1] - t[0] } else { 1.0 };
    let k = ((t_s - t[0]) / dt).round();
    Some(if k.is_finite() {
        (k.max(0.0) as usize).min(n - 1)
    } else {
        0
    })
}

/// The colour of a phase code (0 slip, 1 stick, 2 separated).
fn phase_colour(code: f64) -> (RGBColor, &'static str) {
    if code == 1.0 {
        (RED, "stick")
    } else if code == 2.0 {
        (GREY, "contact lost")
    } else {
        (BLUE, "slip")
    }
}

/// A zigzag spring from `a` to `b` (pixels) with `turns` zigzags of half-width `w`.
fn zigzag(a: (i32, i32), b: (i32, i32), turns: usize, w: f64) -> Vec<(i32, i32)> {
    let (dx, dy) = (f64::from(b.0 - a.0), f64::from(b.1 - a.1));
    let len = dx.hypot(dy).max(1.0);
    let (ux, uy) = (dx / len, dy / len);
    let (nx, ny) = (-uy, ux);
    let mut pts = vec![a];
    let lead = 0.15;
    let at = |f: f64, off: f64| {
        (
            (f64::from(a.0) + dx * f + nx * off).round() as i32,
            (f64::from(a.1) + dy * f + ny * off).round() as i32,
        )
    };
    pts.push(at(lead, 0.0));
    let k = 2 * turns;
    for i in 0..k {
        let f = lead + (1.0 - 2.0 * lead) * (i as f64 + 0.5) / k as f64;
        pts.push(at(f, if i % 2 == 0 { w } else { -w }));
    }
    pts.push(at(1.0 - lead, 0.0));
    pts.push(b);
    pts
}

/// An arrow from `a` to `b` (pixels).
fn arrow<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    a: (i32, i32),
    b: (i32, i32),
    style: ShapeStyle,
    head: f64,
) -> Result<(), PlotError> {
    root.draw(&PathElement::new(vec![a, b], style))
        .map_err(err)?;
    let (dx, dy) = (f64::from(b.0 - a.0), f64::from(b.1 - a.1));
    let len = dx.hypot(dy);
    if len < 1.0 {
        return Ok(());
    }
    let (ux, uy) = (dx / len, dy / len);
    let wing = |s: f64| {
        (
            (f64::from(b.0) - head * (ux * 0.9 - s * uy * 0.5)).round() as i32,
            (f64::from(b.1) - head * (uy * 0.9 + s * ux * 0.5)).round() as i32,
        )
    };
    root.draw(&Polygon::new(
        vec![b, wing(1.0), wing(-1.0)],
        style.color.filled(),
    ))
    .map_err(err)
}

/// The tread as a moving band at height `y_px`: ticks `spacing` px apart shifted by
/// the distance the tread has travelled.
fn tread<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    y_px: i32,
    shift_px: f64,
    st: &Style,
) -> Result<(), PlotError> {
    let (w, _) = root.dim_in_pixel();
    let w = w as i32;
    root.draw(&Rectangle::new(
        [(0, y_px), (w, y_px + st.px(14.0) as i32)],
        GREY.mix(0.25).filled(),
    ))
    .map_err(err)?;
    let spacing = f64::from(st.px(28.0));
    let off = shift_px.rem_euclid(spacing);
    let mut x = off - spacing;
    while x < f64::from(w) {
        let xi = x.round() as i32;
        root.draw(&PathElement::new(
            vec![
                (xi, y_px),
                (xi - st.px(6.0) as i32, y_px + st.px(14.0) as i32),
            ],
            st.line(GREY, 1.5),
        ))
        .map_err(err)?;
        x += spacing;
    }
    Ok(())
}

fn text_at<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    s: String,
    at: (i32, i32),
    size: f64,
    st: &Style,
) -> Result<(), PlotError> {
    root.draw(&Text::new(s, at, st.font(size))).map_err(err)
}

/// Distance the tread has travelled by `t_s` [m] under `wheel`.
fn tread_travel_m(wheel: &physics::block::WheelMotion, t_s: f64) -> f64 {
    match *wheel {
        physics::block::WheelMotion::Constant { v_m_s } => v_m_s * t_s,
        physics::block::WheelMotion::Braking {
            v0_m_s,
            deceleration_m_s2,
        } => {
            let stop = if deceleration_m_s2 > 0.0 {
                v0_m_s / deceleration_m_s2
            } else {
                f64::INFINITY
            };
            let t = t_s.min(stop);
            v0_m_s * t - 0.5 * deceleration_m_s2 * t * t
        }
    }
}

/// (14) The brake at time `st.cursor_s` (0 if none): the tread moving under the block,
/// the block on its spring and damper displaced by y (exaggerated, factor stated), the
/// friction force as an arrow scaled to its largest value, the block coloured by phase.
pub fn schematic<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    r: &Results,
    st: &Style,
) -> Result<Drawn, PlotError> {
    root.fill(&WHITE).map_err(err)?;
    let s = &r.series;
    let (t, y, f, ph) = (
        s.col(BlockColumn::Time),
        s.col(BlockColumn::Y),
        s.col(BlockColumn::Friction),
        s.col(BlockColumn::Phase),
    );
    let t_s = st.cursor_s.unwrap_or(0.0);
    let Some(k) = sample_at(t, t_s) else {
        return note(root, "No record to animate.", st);
    };
    let (w, h) = root.dim_in_pixel();
    let (w, h) = (f64::from(w), f64::from(h));
    // Displacement about the record's mean, scaled so that the largest swing is 12 % of
    // the width; the block's drawn length stands for SCHEMATIC_BLOCK_LENGTH_M.
    let mean = y.iter().sum::<f64>() / y.len().max(1) as f64;
    let swing = y.iter().map(|v| (v - mean).abs()).fold(0.0, f64::max);
    let block_px = 0.2 * w;
    let scale_px_per_m = block_px / SCHEMATIC_BLOCK_LENGTH_M;
    let k_px_per_m = if swing > 0.0 {
        0.12 * w / swing
    } else {
        scale_px_per_m
    };
    let exaggeration = k_px_per_m / scale_px_per_m;
    let tread_y = (0.72 * h) as i32;
    let travel = tread_travel_m(&inputs_wheel(r), t[k]);
    // The tread moves at the drawing's own scale (not exaggerated like the block).
    tread(root, tread_y, travel * scale_px_per_m, st)?;
    let wall_x = (0.06 * w) as i32;
    root.draw(&Rectangle::new(
        [
            (wall_x - st.px(8.0) as i32, (0.28 * h) as i32),
            (wall_x, tread_y - st.px(4.0) as i32),
        ],
        INK.mix(0.6).filled(),
    ))
    .map_err(err)?;
    let bx = 0.5 * w - 0.5 * block_px + (y[k] - mean) * k_px_per_m;
    let (bx0, bx1) = (bx.round() as i32, (bx + block_px).round() as i32);
    let (by0, by1) = ((0.42 * h) as i32, tread_y - 1);
    let (colour, phase_name) = phase_colour(ph.get(k).copied().unwrap_or(0.0));
    root.draw(&Rectangle::new(
        [(bx0, by0), (bx1, by1)],
        colour.mix(0.75).filled(),
    ))
    .map_err(err)?;
    root.draw(&Rectangle::new([(bx0, by0), (bx1, by1)], st.line(INK, 1.0)))
        .map_err(err)?;
    let ys = by0 + (by1 - by0) / 3;
    let yd = by0 + 2 * (by1 - by0) / 3;
    root.draw(&PathElement::new(
        zigzag((wall_x, ys), (bx0, ys), 6, f64::from(st.px(7.0))),
        st.line(INK, 1.5),
    ))
    .map_err(err)?;
    // Damper: a rod into a cup.
    let mid = (wall_x + bx0) / 2;
    let cup = st.px(9.0) as i32;
    root.draw(&PathElement::new(
        vec![(wall_x, yd), (mid - cup, yd)],
        st.line(INK, 1.5),
    ))
    .map_err(err)?;
    root.draw(&PathElement::new(
        vec![
            (mid + cup, yd - cup),
            (mid - cup, yd - cup),
            (mid - cup, yd + cup),
            (mid + cup, yd + cup),
        ],
        st.line(INK, 1.5),
    ))
    .map_err(err)?;
    root.draw(&PathElement::new(
        vec![(mid, yd - cup + 3), (mid, yd + cup - 3)],
        st.line(INK, 2.0),
    ))
    .map_err(err)?;
    root.draw(&PathElement::new(
        vec![(mid, yd), (bx0, yd)],
        st.line(INK, 1.5),
    ))
    .map_err(err)?;
    let fmax = f.iter().map(|v| v.abs()).fold(1e-300, f64::max);
    let fx = f.get(k).copied().unwrap_or(0.0);
    let len = 0.18 * w * fx / fmax;
    let cx = (bx0 + bx1) / 2;
    let ay = tread_y - st.px(8.0) as i32;
    arrow(
        root,
        (cx, ay),
        (cx + len.round() as i32, ay),
        st.line(ORANGE, 3.0),
        f64::from(st.px(9.0)),
    )?;
    let vw = s.col(BlockColumn::VWheel).get(k).copied().unwrap_or(0.0);
    let line_h = st.px(16.0) as i32;
    let x0 = st.px(8.0) as i32;
    text_at(
        root,
        format!("t = {:.4} s   phase: {phase_name}", t[k]),
        (x0, st.px(6.0) as i32),
        13.0,
        st,
    )?;
    text_at(
        root,
        format!("tread v_w = {vw:.3} m/s →   friction F = {fx:.0} N (arrow: F / {fmax:.0} N)"),
        (x0, st.px(6.0) as i32 + line_h),
        11.0,
        st,
    )?;
    text_at(
        root,
        format!(
            "block displacement y − ȳ = {:.3} mm, drawn ×{} (the block stands for {:.0} mm)",
            (y[k] - mean) * 1e3,
            study::scenario::fmt_num(
                format!("{exaggeration:.2e}")
                    .parse()
                    .unwrap_or(exaggeration)
            ),
            SCHEMATIC_BLOCK_LENGTH_M * 1e3
        ),
        (x0, st.px(6.0) as i32 + 2 * line_h),
        11.0,
        st,
    )?;
    done(root)
}

/// The wheel motion of the run in `r` (braking from the record's first wheel speed at
/// the chain's deceleration, or constant).
fn inputs_wheel(r: &Results) -> physics::block::WheelMotion {
    let v0 = r
        .series
        .col(BlockColumn::VWheel)
        .first()
        .copied()
        .unwrap_or(0.0);
    match r.scenario.wheel_motion {
        study::scenario::WheelMode::Constant => physics::block::WheelMotion::Constant { v_m_s: v0 },
        study::scenario::WheelMode::Braking => physics::block::WheelMotion::Braking {
            v0_m_s: v0,
            deceleration_m_s2: r.response.deceleration_m_s2,
        },
    }
}

/// (15) The mode-coupling block at time `st.cursor_s`: its two springs at their angles
/// and the contact spring, displaced by (x, y) of the nonlinear run (exaggerated, factor
/// stated), the normal and friction forces as arrows, the block coloured by phase.
pub fn coupling_schematic<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    r: &Results,
    st: &Style,
) -> Result<Drawn, PlotError> {
    root.fill(&WHITE).map_err(err)?;
    let Some(resp) = r.mode_coupling.as_ref().and_then(|m| m.response.as_ref()) else {
        return note(root, "Set model = mode-coupling to see its block move.", st);
    };
    let (t, x, y) = (
        resp.col(CoupledColumn::Time),
        resp.col(CoupledColumn::X),
        resp.col(CoupledColumn::Y),
    );
    let (n, f, ph) = (
        resp.col(CoupledColumn::Normal),
        resp.col(CoupledColumn::Friction),
        resp.col(CoupledColumn::Phase),
    );
    let Some(k) = sample_at(t, st.cursor_s.unwrap_or(0.0)) else {
        return note(root, "No record to animate.", st);
    };
    let (w, h) = root.dim_in_pixel();
    let (w, h) = (f64::from(w), f64::from(h));
    let (xe, ye) = (resp.equilibrium_x_m, resp.equilibrium_y_m);
    let swing = x
        .iter()
        .zip(y)
        .map(|(a, b)| (a - xe).abs().max((b - ye).abs()))
        .fold(0.0, f64::max);
    let block_px = 0.16 * h.min(w);
    let scale = block_px / SCHEMATIC_COUPLING_BLOCK_M;
    let kpx = if swing > 0.0 {
        0.12 * h.min(w) / swing
    } else {
        scale
    };
    let exaggeration = kpx / scale;
    let tread_y = (0.8 * h) as i32;
    let travel = tread_travel_m(&inputs_wheel(r), t[k]);
    tread(root, tread_y, travel * scale, st)?;
    // y points towards the tread (down in the picture).
    let (cx, cy) = (0.5 * w + (x[k] - xe) * kpx, 0.55 * h + (y[k] - ye) * kpx);
    let half = block_px / 2.0;
    let p = |a: f64, b: f64| (a.round() as i32, b.round() as i32);
    let p_in = r
        .mode_coupling
        .as_ref()
        .map(|_| (r.scenario.mc_alpha1_deg, r.scenario.mc_alpha2_deg));
    let (a1, a2) = p_in.unwrap_or((30.0, 150.0));
    let reach = 0.32 * h;
    for (alpha, label) in [(a1, "k₁"), (a2, "k₂")] {
        let (s, c) = alpha.to_radians().sin_cos();
        // The spring runs from the block against its direction (cos α, sin α).
        let anchor = (0.5 * w - reach * c, 0.55 * h - reach * s);
        root.draw(&PathElement::new(
            zigzag(p(anchor.0, anchor.1), p(cx, cy), 5, f64::from(st.px(6.0))),
            st.line(INK, 1.5),
        ))
        .map_err(err)?;
        root.draw(&Circle::new(
            p(anchor.0, anchor.1),
            st.px(4.0),
            INK.filled(),
        ))
        .map_err(err)?;
        text_at(
            root,
            label.to_owned(),
            p(anchor.0 + 6.0, anchor.1 - 4.0),
            12.0,
            st,
        )?;
    }
    let (colour, phase_name) = phase_colour(ph.get(k).copied().unwrap_or(0.0));
    root.draw(&Rectangle::new(
        [p(cx - half, cy - half), p(cx + half, cy + half)],
        colour.mix(0.75).filled(),
    ))
    .map_err(err)?;
    // The contact spring to the tread (drawn while in contact).
    let bottom = (cy + half).round() as i32;
    if ph.get(k).copied().unwrap_or(0.0) != 2.0 && bottom < tread_y {
        root.draw(&PathElement::new(
            zigzag(
                (cx.round() as i32, bottom),
                (cx.round() as i32, tread_y),
                3,
                f64::from(st.px(5.0)),
            ),
            st.line(GREEN, 1.5),
        ))
        .map_err(err)?;
    }
    let nmax = n.iter().copied().fold(1e-300, f64::max);
    let fmax = f.iter().map(|v| v.abs()).fold(1e-300, f64::max);
    let arrow_len = 0.2 * h.min(w);
    let nk = n.get(k).copied().unwrap_or(0.0);
    let fk = f.get(k).copied().unwrap_or(0.0);
    // Contact forces on the block: N pushes it away from the tread (up), F along x.
    arrow(
        root,
        p(cx - half * 0.5, cy + half),
        p(cx - half * 0.5, cy + half - arrow_len * nk / nmax),
        st.line(GREEN, 3.0),
        f64::from(st.px(8.0)),
    )?;
    arrow(
        root,
        p(cx, cy + half - 4.0),
        p(cx + arrow_len * fk / fmax, cy + half - 4.0),
        st.line(ORANGE, 3.0),
        f64::from(st.px(8.0)),
    )?;
    let x0 = st.px(8.0) as i32;
    let line_h = st.px(16.0) as i32;
    text_at(
        root,
        format!("t = {:.4} s   phase: {phase_name}", t[k]),
        (x0, st.px(6.0) as i32),
        13.0,
        st,
    )?;
    text_at(
        root,
        format!("N = {nk:.0} N (green), F = {fk:.0} N (orange)"),
        (x0, st.px(6.0) as i32 + line_h),
        11.0,
        st,
    )?;
    text_at(
        root,
        format!(
            "x − x_eq = {:.2} µm, y − y_eq = {:.2} µm, drawn ×{} (the block stands for {:.0} mm)",
            (x[k] - xe) * 1e6,
            (y[k] - ye) * 1e6,
            study::scenario::fmt_num(
                format!("{exaggeration:.2e}")
                    .parse()
                    .unwrap_or(exaggeration)
            ),
            SCHEMATIC_COUPLING_BLOCK_M * 1e3
        ),
        (x0, st.px(6.0) as i32 + 2 * line_h),
        11.0,
        st,
    )?;
    done(root)
}

/// A vertical line at the animation's time on a time plot.
fn draw_cursor<DB: DrawingBackend, Y: Ranged<ValueType = f64>>(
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
fn solid_or_note<'a, DB: DrawingBackend>(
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

/// (16) The solid's first bending, torsion and axial frequencies against element size
/// (as the paper's Fig. 17), one panel each, with the beam's value as a line.
pub fn solid_convergence<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    r: &Results,
    st: &Style,
) -> Result<Drawn, PlotError> {
    root.fill(&WHITE).map_err(err)?;
    let Some(sr) = solid_or_note(root, r, st)? else {
        return Ok(Drawn::default());
    };
    let (title, body) = root.split_vertically(st.px(22.0));
    title
        .draw(&Text::new(
            format!(
                "Solid model: mesh convergence down to h = {} mm ({} DOF)",
                fmt_mm(sr.mesh_mm),
                sr.dof
            ),
            (st.px(8.0) as i32, st.px(4.0) as i32),
            st.font(13.0),
        ))
        .map_err(err)?;
    let panels = body.split_evenly((1, 3));
    let h_max = sr
        .convergence
        .iter()
        .map(|p| p.mesh_mm)
        .fold(sr.mesh_mm, f64::max);
    let h_lo = sr.mesh_mm * 0.8;
    let h_hi = h_max * 1.25;
    type Pick = fn(&physics::modal::SolidConvergencePoint) -> Option<f64>;
    let rows: [(ModeKind, &str, Pick, RGBColor); 3] = [
        (ModeKind::Bending, "f bending [Hz]", |p| p.bending_hz, BLUE),
        (ModeKind::Torsion, "f torsion [Hz]", |p| p.torsion_hz, GREEN),
        (ModeKind::Axial, "f axial [Hz]", |p| p.axial_hz, MAGENTA),
    ];
    for (panel, (kind, y_desc, pick, colour)) in panels.iter().zip(rows) {
        let pts: Vec<(f64, f64)> = sr
            .convergence
            .iter()
            .filter_map(|p| Some((p.mesh_mm, pick(p)?)))
            .collect();
        let beam = sr.compare(kind).and_then(|c| c.beam_hz);
        if pts.is_empty() {
            note(
                panel,
                &format!("No {kind} mode below {:.0} Hz.", sr.max_frequency_hz),
                st,
            )?;
            continue;
        }
        let (mut lo, mut hi) = range(pts.iter().map(|p| p.1).chain(beam));
        let min_span = 2e-3 * hi.abs().max(1.0);
        if hi - lo < min_span {
            let mid = 0.5 * (hi + lo);
            (lo, hi) = (mid - 0.5 * min_span, mid + 0.5 * min_span);
        }
        let mut chart = ChartBuilder::on(panel)
            .margin(st.px(6.0))
            .x_label_area_size(st.px(34.0))
            .y_label_area_size(st.px(56.0))
            .build_cartesian_2d((h_lo..h_hi).log_scale(), lo..hi)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc("h [mm] (log)")
            .y_desc(y_desc)
            .x_labels(4)
            .y_labels(4)
            .label_style(st.font(10.0))
            .axis_desc_style(st.font(11.0))
            .light_line_style(WHITE.mix(0.0))
            .draw()
            .map_err(err)?;
        if let Some(b) = beam {
            chart
                .draw_series(std::iter::once(PathElement::new(
                    vec![(h_lo, b), (h_hi, b)],
                    st.line(RED, 1.0),
                )))
                .map_err(err)?;
        }
        chart
            .draw_series(LineSeries::new(pts.clone(), st.line(colour, 1.5)))
            .map_err(err)?;
        chart
            .draw_series(
                pts.iter()
                    .map(|&p| Circle::new(p, st.px(3.0), colour.filled())),
            )
            .map_err(err)?;
        let mut entries = vec![("solid", colour)];
        if beam.is_some() {
            entries.push(("beam", RED));
        }
        legend(
            panel,
            chart.plotting_area().get_pixel_range(),
            &entries,
            Corner::UpperRight,
            st,
        )?;
    }
    done(root)
}

fn fmt_mm(v: f64) -> String {
    let t = format!("{v:.2}");
    t.trim_end_matches('0').trim_end_matches('.').to_owned()
}

/// (17) The solid's first bending mode: the deformed half-section (r, z) over the
/// undeformed one, and a 3-D outline (oblique view of the deformed surface).
pub fn solid_mode<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    r: &Results,
    st: &Style,
) -> Result<Drawn, PlotError> {
    root.fill(&WHITE).map_err(err)?;
    let Some(sr) = solid_or_note(root, r, st)? else {
        return Ok(Drawn::default());
    };
    let sol = &sr.solution;
    let Some(mode) = sol
        .first(physics::modal::SolidModeKind::Bending)
        .or(sol.modes.first())
    else {
        return note(
            root,
            &format!(
                "The solid model has no mode below {:.0} Hz.",
                sr.max_frequency_hz
            ),
            st,
        );
    };
    let mesh = &sol.mesh;
    let mm = |v: f64| v * 1000.0;
    let length_m = mesh.nodes.iter().map(|n| n[1]).fold(0.0, f64::max);
    let radius_m = mesh.nodes.iter().map(|n| n[0]).fold(0.0, f64::max);
    let scale_m = 0.08 * length_m.max(radius_m);
    let caption = format!(
        "Solid mode {}: n = {}, {} {}, {:.1} Hz (largest displacement drawn as {:.1} mm)",
        mode.index,
        mode.harmonic,
        mode.kind,
        mode.order,
        mode.frequency_hz,
        mm(scale_m)
    );
    let (title, body) = root.split_vertically(st.px(22.0));
    title
        .draw(&Text::new(
            caption,
            (st.px(8.0) as i32, st.px(4.0) as i32),
            st.font(13.0),
        ))
        .map_err(err)?;
    let (left, right) = body.split_horizontally(body.dim_in_pixel().0 / 2);
    // Half-section: z along x, r up.
    let undeformed: Vec<(f64, f64)> = mesh
        .outline
        .iter()
        .filter_map(|&i| mesh.nodes.get(i).map(|n| (mm(n[1]), mm(n[0]))))
        .collect();
    let deformed: Vec<(f64, f64)> = mode
        .deformed_outline(mesh, scale_m)
        .iter()
        .map(|p| (mm(p[1]), mm(p[0])))
        .collect();
    let (x_lo, x_hi) = range(undeformed.iter().chain(&deformed).map(|p| p.0));
    let (y_lo, y_hi) = range(undeformed.iter().chain(&deformed).map(|p| p.1).chain([0.0]));
    let mut chart = ChartBuilder::on(&left)
        .margin(st.px(6.0))
        .x_label_area_size(st.px(34.0))
        .y_label_area_size(st.px(48.0))
        .build_cartesian_2d(x_lo..x_hi, y_lo..y_hi)
        .map_err(err)?;
    axes(&mut chart, "z [mm]", "r [mm]", st)?;
    let closed = |mut v: Vec<(f64, f64)>| {
        if let Some(&p) = v.first() {
            v.push(p);
        }
        v
    };
    chart
        .draw_series(std::iter::once(PathElement::new(
            closed(undeformed),
            st.line(GREY, 1.0),
        )))
        .map_err(err)?;
    chart
        .draw_series(LineSeries::new(closed(deformed), st.line(BLUE, 1.6)))
        .map_err(err)?;
    legend(
        &left,
        chart.plotting_area().get_pixel_range(),
        &[("undeformed", GREY), ("half-section at θ = 0", BLUE)],
        Corner::UpperRight,
        st,
    )?;
    // 3-D outline: the half-section at four angles and rings round the surface, in an
    // oblique view (screen x = z + 0.5 y, screen y = x + 0.35 y).
    let project = |p: [f64; 3]| (mm(p[2] + 0.5 * p[1]), mm(p[0] + 0.35 * p[1]));
    let mut lines: Vec<Vec<(f64, f64)>> = Vec::new();
    for q in 0..4 {
        let theta = f64::from(q) * std::f64::consts::FRAC_PI_2;
        lines.push(
            mesh.outline
                .iter()
                .filter_map(|&i| mode.deformed_point(mesh, i, theta, scale_m))
                .map(project)
                .collect(),
        );
    }
    let surface: Vec<usize> = mesh
        .outline
        .iter()
        .copied()
        .filter(|&i| mesh.nodes.get(i).is_some_and(|n| n[0] > 0.999 * radius_m))
        .collect();
    let step = (surface.len() / 10).max(1);
    for &i in surface.iter().step_by(step).chain(surface.last()) {
        let ring: Vec<(f64, f64)> = (0..=36)
            .filter_map(|k| {
                let theta = f64::from(k) * std::f64::consts::TAU / 36.0;
                mode.deformed_point(mesh, i, theta, scale_m)
            })
            .map(project)
            .collect();
        lines.push(ring);
    }
    let (x_lo, x_hi) = range(lines.iter().flatten().map(|p| p.0));
    let (y_lo, y_hi) = range(lines.iter().flatten().map(|p| p.1));
    let mut chart = ChartBuilder::on(&right)
        .margin(st.px(6.0))
        .x_label_area_size(st.px(34.0))
        .y_label_area_size(st.px(48.0))
        .build_cartesian_2d(x_lo..x_hi, y_lo..y_hi)
        .map_err(err)?;
    axes(&mut chart, "z + y/2 [mm] (oblique)", "x + 0.35 y [mm]", st)?;
    for l in lines {
        chart
            .draw_series(LineSeries::new(l, st.line(BLUE, 1.0)))
            .map_err(err)?;
    }
    done(root)
}

/// Every plot, by id, in page order.
pub type PlotFn<DB> = fn(&DrawingArea<DB, Shift>, &Results, &Style) -> Result<Drawn, PlotError>;

/// Ids and titles of the plots, in page order.
pub const PLOTS: [(&str, &str); 17] = [
    ("velocity", "Velocities"),
    ("friction", "Friction"),
    ("spectrum", "Spectrum"),
    ("resonance", "Modes and excitations"),
    ("friction-law", "Friction law"),
    ("convergence", "Mesh convergence"),
    ("stability", "Growth rate along the stop"),
    ("spectrogram", "Spectrogram"),
    ("phase-portrait", "Phase portraits"),
    ("stability-map", "Stability map"),
    ("root-locus", "Root locus"),
    ("coupling-modes", "Mode-coupling frequencies and damping"),
    ("coupling-response", "Mode-coupling time response"),
    ("schematic", "The brake, moving"),
    ("coupling-schematic", "The mode-coupling block, moving"),
    ("solid-convergence", "Solid model: mesh convergence"),
    ("solid-mode", "Solid model: first bending mode"),
];

/// The plots with a time axis: they show [`Style::time_window`] and return a
/// [`TimeFrame`].
pub const TIME_PLOTS: [&str; 5] = [
    "velocity",
    "friction",
    "stability",
    "spectrogram",
    "coupling-response",
];

/// The longest record a time plot of `r` shows [s]: the window's bound for pan and
/// zoom.
pub fn time_extent_s(r: &Results) -> f64 {
    let last = |t: &[f64]| t.last().copied().unwrap_or(0.0);
    let mc = r
        .mode_coupling
        .as_ref()
        .and_then(|m| m.response.as_ref())
        .map_or(0.0, |resp| last(resp.col(CoupledColumn::Time)));
    last(r.series.col(BlockColumn::Time)).max(mc)
}

/// The drawing function of plot `id`.
pub fn by_id<DB: DrawingBackend>(id: &str) -> Option<PlotFn<DB>> {
    Some(match id {
        "velocity" => velocities::<DB>,
        "friction" => friction::<DB>,
        "spectrum" => spectrum::<DB>,
        "resonance" => resonance::<DB>,
        "friction-law" => friction_law::<DB>,
        "convergence" => convergence::<DB>,
        "stability" => stability::<DB>,
        "spectrogram" => spectrogram::<DB>,
        "phase-portrait" => phase_portrait::<DB>,
        "stability-map" => stability_map::<DB>,
        "root-locus" => root_locus::<DB>,
        "coupling-modes" => coupling_modes::<DB>,
        "coupling-response" => coupling_response::<DB>,
        "schematic" => schematic::<DB>,
        "coupling-schematic" => coupling_schematic::<DB>,
        "solid-convergence" => solid_convergence::<DB>,
        "solid-mode" => solid_mode::<DB>,
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimation_keeps_the_envelope_and_bounds_the_size() {
        let x: Vec<f64> = (0..28_320).map(|i| i as f64 / 10_000.0).collect();
        let y: Vec<f64> = x
            .iter()
            .map(|t| (std::f64::consts::TAU * 112.6 * t).sin() * (-t).exp())
            .collect();
        let d = decimate(&x, &y, 0.0, 2.832, 500);
        assert!(d.len() <= 2 * 500 + 2, "{}", d.len());
        let max_d = d.iter().map(|p| p.1).fold(f64::MIN, f64::max);
        let max_y = y.iter().copied().fold(f64::MIN, f64::max);
        assert_eq!(max_d, max_y);
        assert!(d.windows(2).all(|w| w[0].0 <= w[1].0), "x stays ordered");
    }

    /// Points of each `<polyline>` in an SVG that plotters wrote.
    fn polylines(svg: &str) -> Vec<usize> {
        svg.split("<polyline")
            .skip(1)
            .filter_map(|p| {
                let pts = p.split("points=\"").nth(1)?.split('"').next()?;
                Some(pts.split_whitespace().count())
            })
            .collect()
    }

    /// Draws plot `id` of `r` into an SVG string.
    pub(crate) fn svg_of(id: &str, r: &Results) -> String {
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (800, 400)).into_drawing_area();
            by_id(id).unwrap()(&root, r, &Style::default()).unwrap();
        }
        svg
    }

    /// Draws plot `id` of `r` at 800 × 400 with `st`: the SVG and what the plot said.
    fn drawn_of(id: &str, r: &Results, st: &Style) -> (String, Drawn) {
        let mut svg = String::new();
        let drawn = {
            let root = SVGBackend::with_string(&mut svg, (800, 400)).into_drawing_area();
            by_id(id).unwrap()(&root, r, st).unwrap()
        };
        (svg, drawn)
    }

    /// The x pixel coordinates of the points of every polyline of more than two points
    /// (the data; axes and ticks are two-point lines) in an SVG.
    fn polyline_xs(svg: &str) -> Vec<f64> {
        svg.split("<polyline")
            .skip(1)
            .filter_map(|p| p.split("points=\"").nth(1)?.split('"').next())
            .filter(|pts| pts.split_whitespace().count() > 2)
            .flat_map(|pts| pts.split_whitespace())
            .filter_map(|xy| xy.split(',').next()?.parse().ok())
            .collect()
    }

    #[test]
    fn a_time_window_zooms_every_time_plot_and_its_frame_reads_it_back() {
        let r = study::run(&study::Scenario::paper_cast_iron()).unwrap();
        let mc = study::run(&study::Scenario::mode_coupling()).unwrap();
        let window = TimeWindow::new(0.02, 0.12).unwrap();
        let zoom = Style {
            time_window: Some(window),
            ..Style::default()
        };
        for id in TIME_PLOTS {
            let res = if id == "coupling-response" { &mc } else { &r };
            let (whole_svg, whole) = drawn_of(id, res, &Style::default());
            let (svg, drawn) = drawn_of(id, res, &zoom);
            let f = drawn.time.unwrap_or_else(|| panic!("{id}: no time frame"));
            assert!(
                0 <= f.px.0 && f.px.0 < f.px.1 && f.px.1 <= 800,
                "{id}: {f:?}"
            );
            assert!(
                (f.t_s.0 - 0.02).abs() < 1e-12 && (f.t_s.1 - 0.12).abs() < 1e-12,
                "{id}: {f:?}"
            );
            assert_ne!(svg, whole_svg, "{id}: the window changes the picture");
            let w = whole.time.unwrap();
            assert_eq!(w.t_s.0, 0.0, "{id}");
            // Every data line stays on the time axis's columns: nothing is drawn into
            // the margins.
            let (lo, hi) = (f64::from(f.px.0) - 1.5, f64::from(f.px.1) + 1.5);
            let xs = polyline_xs(&svg);
            assert!(!xs.is_empty() || id == "spectrogram", "{id}");
            assert!(
                xs.iter().all(|x| (lo..=hi).contains(x)),
                "{id}: a line leaves the axis {lo} {hi} {:?}",
                xs.iter()
                    .filter(|x| !(lo..=hi).contains(*x))
                    .take(5)
                    .collect::<Vec<_>>()
            );
            // A drag across the frame's middle half reads back the middle of the window.
            let mid = f.drag(
                f64::from(f.px.0) + 0.25 * f64::from(f.px.1 - f.px.0),
                f64::from(f.px.0) + 0.75 * f64::from(f.px.1 - f.px.0),
                5.0,
            );
            let mid = mid.unwrap();
            assert!((mid.start_s - 0.045).abs() < 1e-9 && (mid.end_s - 0.095).abs() < 1e-9);
        }
        // The block's velocity is scaled to the window: the ring-down's 1.8 m/s fills
        // the lower panel at the start, the last second's few mm/s at the end.
        let t = r.series.col(BlockColumn::Time);
        let ydot = r.series.col(BlockColumn::Ydot);
        let peak = |a: f64, b: f64| {
            let k = in_span(t, (a, b));
            ydot[k].iter().fold(0.0f64, |m, v| m.max(v.abs()))
        };
        assert!(peak(0.0, 0.1) > 1.0 && peak(2.0, 2.8) < 0.01 * peak(0.0, 0.1));
        // A window that misses a record leaves the whole record shown.
        let past = Style {
            time_window: Some(TimeWindow::new(5.0, 6.0).unwrap()),
            ..Style::default()
        };
        let (_, d) = drawn_of("velocity", &r, &past);
        assert_eq!(d.time.unwrap().t_s, (0.0, *t.last().unwrap()));
        // The other plots have no time axis.
        for (id, _) in PLOTS {
            if !TIME_PLOTS.contains(&id) {
                assert_eq!(drawn_of(id, &r, &zoom).1.time, None, "{id}");
            }
        }
    }

    #[test]
    fn every_plot_draws_its_series_and_its_axes_with_units() {
        let r = study::run(&study::Scenario::paper_cast_iron()).unwrap();
        // (plot, axis labels it must carry, fewest points of its longest line)
        let expect: [(&str, &[&str], usize); 10] = [
            ("velocity", &["t [s]", "v [m/s]"], 400),
            ("friction", &["t [s]", "F_u [N]", "μ [-]"], 400),
            ("spectrum", &["f [Hz]", "amplitude [m/s]"], 400),
            ("resonance", &["f [Hz] (log)", "harmonic"], 0),
            ("friction-law", &["v [km/h]", "μ [-]"], 50),
            ("convergence", &["elements (log)", "f₁ [Hz]"], 5),
            ("stability", &["t [s]", "σ [1/s]"], 100),
            ("spectrogram", &["t [s]", "f [Hz]"], 2),
            (
                "phase-portrait",
                &["v_rel [m/s]", "F_u [N]", "ẏ [m/s]", "y [mm]"],
                1000,
            ),
            (
                "stability-map",
                &["Damping ratio ζ [-]", "Normal force N [kN]"],
                0,
            ),
        ];
        for (id, labels, points) in expect {
            let svg = svg_of(id, &r);
            for l in labels {
                assert!(svg.contains(l), "{id}: no axis label {l}");
            }
            let longest = polylines(&svg).into_iter().max().unwrap_or(0);
            assert!(
                longest >= points,
                "{id}: longest line has {longest} points, want ≥ {points}"
            );
        }
        // The mode-coupling plots on the model's preset.
        let mc = study::run(&study::Scenario::mode_coupling()).unwrap();
        for (id, labels, points) in [
            ("root-locus", &["Re λ [1/s]", "Im λ [rad/s]"][..], 150),
            ("coupling-modes", &["μ [-]", "f [Hz]", "ζ [-]"][..], 0),
            ("coupling-response", &["x, y [µm]", "N [N]"][..], 400),
        ] {
            let svg = svg_of(id, &mc);
            for l in labels {
                assert!(svg.contains(l), "{id}: no axis label {l}");
            }
            let longest = polylines(&svg).into_iter().max().unwrap_or(0);
            assert!(longest >= points, "{id}: longest line {longest} < {points}");
        }
        assert!(svg_of("coupling-modes", &mc).matches("<circle").count() > 300);
        // A falling law at v_rel on a near-zero contact stiffness puts the scenario's
        // eigenvalues far off the constant-μ locus: drawn without overflow, said so.
        let mut far = study::Scenario::mode_coupling();
        far.apply_pairs([
            ("material", "cast-iron"),
            ("friction_speed", "relative"),
            ("mc_contact_stiffness_n_m", "0.01"),
            ("mc_damping_x_ns_m", "0"),
            ("mc_damping_y_ns_m", "0"),
        ])
        .unwrap();
        let far = study::run(&far).unwrap();
        assert!(svg_of("root-locus", &far).contains("off the chart"));
        // The spectrogram is an image of cells; the map one cell per grid point.
        assert!(svg_of("spectrogram", &r).matches("<rect").count() > 1000);
        assert!(
            svg_of("stability-map", &r).matches("<rect").count()
                >= STATIC_MAP_CELLS * STATIC_MAP_CELLS
        );
        // The schematics show the instant, the phase and the exaggeration they use.
        let at = Style {
            cursor_s: Some(0.05),
            ..Style::default()
        };
        let draw = |id: &str, res: &Results, st: &Style| {
            let mut svg = String::new();
            {
                let root = SVGBackend::with_string(&mut svg, (640, 360)).into_drawing_area();
                by_id::<SVGBackend>(id).unwrap()(&root, res, st).unwrap();
            }
            svg
        };
        let svg = draw("schematic", &r, &at);
        assert!(
            svg.contains("t = 0.0500 s") && svg.contains("phase: slip"),
            "schematic"
        );
        assert!(svg.contains("drawn ×") && svg.contains("320 mm"));
        let moved = draw(
            "schematic",
            &r,
            &Style {
                cursor_s: Some(0.06),
                ..at
            },
        );
        assert_ne!(svg, moved, "the block moves with the solution");
        let svg = draw("coupling-schematic", &mc, &at);
        assert!(svg.contains("k₁") && svg.contains("k₂") && svg.contains("N = "));
        // The time plots draw the cursor: one more line than without it.
        let lines = |svg: &str| svg.matches("<polyline").count();
        for id in ["friction", "stability"] {
            assert_eq!(
                lines(&draw(id, &r, &at)),
                lines(&draw(id, &r, &Style::default())) + 1,
                "{id}"
            );
        }
        // The resonance plot marks each excitation with a circle.
        let svg = svg_of("resonance", &r);
        assert!(svg.matches("<circle").count() >= r.excitations.len());
        for (id, _) in PLOTS {
            let svg = svg_of(id, &r);
            if id == "spectrum" {
                assert!(
                    svg.contains("1/T (bin 1)") && svg.contains("analysed peak 112.6"),
                    "spectrum labels"
                );
            }
        }
    }

    #[test]
    fn the_solid_plots_draw_the_solid_or_say_why_not() {
        let mut s = study::Scenario::paper_cast_iron();
        s.apply_pairs([("compensator_model", "solid"), ("solid_mesh_mm", "5")])
            .unwrap();
        let r = study::run(&s).unwrap();
        let svg = svg_of("solid-convergence", &r);
        for l in [
            "h [mm] (log)",
            "f bending [Hz]",
            "f torsion [Hz]",
            "f axial [Hz]",
            "beam",
        ] {
            assert!(svg.contains(l), "solid-convergence: no {l}");
        }
        // 15, 10, 7.5 and 5 mm: four points per kind (lines and circles).
        assert!(polylines(&svg).into_iter().max().unwrap_or(0) >= 4);
        assert!(svg.matches("<circle").count() >= 12);
        let svg = svg_of("solid-mode", &r);
        for l in ["z [mm]", "r [mm]", "n = 1, bending 1", "251.4 Hz"] {
            assert!(svg.contains(l), "solid-mode: no {l}");
        }
        // The deformed outline goes round the half-section; the 3-D view has rings.
        assert!(polylines(&svg).into_iter().max().unwrap_or(0) >= 30);
        assert!(polylines(&svg).len() >= 10);
        // With the beam both say how to get the solid.
        let beam = study::run(&study::Scenario::paper_cast_iron()).unwrap();
        for id in ["solid-convergence", "solid-mode"] {
            assert!(
                svg_of(id, &beam).contains("compensator_model = solid"),
                "{id}"
            );
        }
    }

    /// What a [`Recorder`] saw, in the order drawn [px].
    #[derive(Default)]
    struct Record {
        /// Each text and the box it covers (from the recorder's own estimate and the
        /// text's anchor).
        texts: Vec<(String, Rect)>,
        /// Each rectangle, and whether it was filled white at 85 % (the legend's box).
        rects: Vec<(Rect, bool)>,
        /// The bounding box of each circle.
        circles: Vec<Rect>,
    }

    /// A `DrawingBackend` that draws nothing and records texts, rectangles and circles,
    /// measuring text deterministically: 0.6 × the font size per character, one font
    /// size high.
    struct Recorder {
        size: (u32, u32),
        log: std::rc::Rc<std::cell::RefCell<Record>>,
    }

    type Fault = plotters_backend::DrawingErrorKind<std::io::Error>;

    impl plotters_backend::DrawingBackend for Recorder {
        type ErrorType = std::io::Error;
        fn get_size(&self) -> (u32, u32) {
            self.size
        }
        fn ensure_prepared(&mut self) -> Result<(), Fault> {
            Ok(())
        }
        fn present(&mut self) -> Result<(), Fault> {
            Ok(())
        }
        fn draw_pixel(
            &mut self,
            _: plotters_backend::BackendCoord,
            _: plotters_backend::BackendColor,
        ) -> Result<(), Fault> {
            Ok(())
        }
        fn draw_line<S: plotters_backend::BackendStyle>(
            &mut self,
            _: plotters_backend::BackendCoord,
            _: plotters_backend::BackendCoord,
            _: &S,
        ) -> Result<(), Fault> {
            Ok(())
        }
        fn draw_rect<S: plotters_backend::BackendStyle>(
            &mut self,
            ul: plotters_backend::BackendCoord,
            br: plotters_backend::BackendCoord,
            style: &S,
            fill: bool,
        ) -> Result<(), Fault> {
            let c = style.color();
            let legend = fill && c.rgb == (255, 255, 255) && (c.alpha - 0.85).abs() < 1e-9;
            self.log
                .borrow_mut()
                .rects
                .push((Rect::new(ul.0, ul.1, br.0, br.1), legend));
            Ok(())
        }
        fn draw_path<S: plotters_backend::BackendStyle, I: IntoIterator<Item = (i32, i32)>>(
            &mut self,
            _: I,
            _: &S,
        ) -> Result<(), Fault> {
            Ok(())
        }
        fn draw_circle<S: plotters_backend::BackendStyle>(
            &mut self,
            c: plotters_backend::BackendCoord,
            radius: u32,
            _: &S,
            _: bool,
        ) -> Result<(), Fault> {
            let r = radius as i32;
            self.log
                .borrow_mut()
                .circles
                .push(Rect::new(c.0 - r, c.1 - r, c.0 + r, c.1 + r));
            Ok(())
        }
        fn fill_polygon<S: plotters_backend::BackendStyle, I: IntoIterator<Item = (i32, i32)>>(
            &mut self,
            _: I,
            _: &S,
        ) -> Result<(), Fault> {
            Ok(())
        }
        fn draw_text<T: plotters_backend::BackendTextStyle>(
            &mut self,
            text: &str,
            style: &T,
            pos: plotters_backend::BackendCoord,
        ) -> Result<(), Fault> {
            use plotters_backend::text_anchor::{HPos, VPos};
            let (w, h) = self.estimate_text_size(text, style)?;
            let (w, h) = (w as i32, h as i32);
            let a = style.anchor();
            let x = match a.h_pos {
                HPos::Left => pos.0,
                HPos::Center => pos.0 - w / 2,
                HPos::Right => pos.0 - w,
            };
            let y = match a.v_pos {
                VPos::Top => pos.1,
                VPos::Center => pos.1 - h / 2,
                VPos::Bottom => pos.1 - h,
            };
            self.log
                .borrow_mut()
                .texts
                .push((text.to_owned(), Rect::at(x, y, w, h)));
            Ok(())
        }
        fn estimate_text_size<T: plotters_backend::BackendTextStyle>(
            &self,
            text: &str,
            style: &T,
        ) -> Result<(u32, u32), Fault> {
            let size = style.size();
            Ok((
                (0.6 * size * text.chars().count() as f64).ceil() as u32,
                size.ceil() as u32,
            ))
        }
    }

    /// Draws the mode plot of `r` on a recorder of `size` [px] with `st`.
    fn record_resonance(r: &Results, size: (u32, u32), st: &Style) -> Record {
        let log = std::rc::Rc::new(std::cell::RefCell::new(Record::default()));
        {
            let root = Recorder {
                size,
                log: log.clone(),
            }
            .into_drawing_area();
            resonance(&root, r, st).unwrap();
        }
        std::rc::Rc::try_unwrap(log).ok().unwrap().into_inner()
    }

    /// A scenario of the label tests: its name, its preset and the keys set on it.
    type LabelCase = (
        &'static str,
        &'static str,
        &'static [(&'static str, &'static str)],
    );

    /// The mode plot's scenarios for the label tests.
    /// The paper's presets and ones that crowd modes and excitations together or push
    /// them to the ends of the axis.
    #[rustfmt::skip]
    const LABEL_CASES: [LabelCase; 12] = [
        // B3, A1 (4039, 4352 Hz) and B4, T2 (7431, 8132 Hz): 5 px apart at 800 px.
        ("paper-cast-iron", "paper-cast-iron", &[]),
        ("paper-composite", "paper-composite", &[]),
        // A 2 m × 10 mm rod: bending modes 1.8–61 Hz, B1 under the legend.
        ("long-thin", "paper-cast-iron", &[("compensator_length_mm", "2000"), ("compensator_diameter_mm", "10")]),
        // Two analysed peaks at 759 and 765 Hz on one row.
        ("stiff-block", "paper-cast-iron", &[("stiffness_n_m", "3e7")]),
        // Harmonics ×2–×4; the raw peak 0.2 Hz from the analysed one.
        ("negative-damping", "negative-damping", &[]),
        ("belt", "belt-stick-slip", &[]),
        // f_n on B1: a resonant excitation.
        ("fn-on-b1", "paper-cast-iron", &[("stiffness_n_m", "3.25e6")]),
        // f_n and a peak at 3105 and 3123 Hz above every mode: the right end of the axis.
        ("fn-at-top", "paper-cast-iron", &[("compensator_length_mm", "2000"), ("compensator_diameter_mm", "10"), ("stiffness_n_m", "5e8")]),
        ("solid", "paper-cast-iron", &[("compensator_model", "solid"), ("solid_mesh_mm", "10")]),
        // A1 and T1 at 2558 and 2709 Hz.
        ("rod-tip", "paper-cast-iron", &[("mount", "rod-tip")]),
        // The second harmonic resonant with B1: a label on row 2.
        ("neg-2fn-on-b1", "negative-damping", &[("stiffness_n_m", "8.1e5")]),
        // The analysed and the raw peak both resonant with B1, 0.2 Hz apart.
        ("neg-fn-on-b1", "negative-damping", &[("stiffness_n_m", "3.25e6")]),
    ];

    /// The results of every [`LABEL_CASES`] scenario, by name.
    fn label_scenarios() -> Vec<(&'static str, Results)> {
        LABEL_CASES
            .iter()
            .map(|&(name, preset, pairs)| {
                let mut s = study::Scenario::preset(preset).unwrap();
                s.apply_pairs(pairs.iter().copied()).unwrap();
                (name, study::run(&s).unwrap())
            })
            .collect()
    }

    /// Whether a text the mode plot drew is one of its placed labels: a mode's ("B1")
    /// or an excitation's ("… 112.649 Hz").
    fn is_placed_label(t: &str) -> bool {
        let mode = t.len() >= 2
            && t.starts_with(['B', 'A', 'T', 'O'])
            && t[1..].chars().all(|c| c.is_ascii_digit());
        mode || t.ends_with(" Hz")
    }

    /// Sizes [px] and scales the label test draws the mode plot at: the page's usual
    /// canvases, its smallest (300 × 200 CSS px), presentation mode (×1.5) and
    /// crowded ones that leave labels out.
    /// The last two are a phone in presentation mode (×1.5 of a 360 CSS px canvas, and
    /// the same at two device pixels per CSS pixel), where the legend is shrunk to fit.
    const LABEL_CANVASES: [((u32, u32), f64); 11] = [
        ((800, 400), 1.0),
        ((1600, 800), 2.0),
        ((360, 220), 1.0),
        ((800, 400), 2.0),
        ((1200, 300), 1.0),
        ((500, 600), 1.0),
        ((300, 200), 1.0),
        ((480, 300), 1.5),
        ((300, 180), 1.0),
        ((360, 220), 1.5),
        ((720, 440), 3.0),
    ];

    #[test]
    fn the_mode_plots_labels_never_overlap_leave_the_canvas_or_hide_under_the_legend() {
        let mut faults = Vec::new();
        let mut dropped_somewhere = false;
        for (name, r) in label_scenarios() {
            let resonant = |i: usize| {
                r.resonance
                    .iter()
                    .any(|x| x.excitation_index == i && x.verdict == Verdict::Resonant)
            };
            let wanted = r.modes.iter().filter(|m| m.frequency_hz > 0.0).count()
                + (0..r.excitations.len())
                    .filter(|&i| r.excitations[i].harmonic == 1 || resonant(i))
                    .count();
            for (size, scale) in LABEL_CANVASES {
                let at = format!("{name} at {}×{} ×{scale}", size.0, size.1);
                let st = Style {
                    scale,
                    ..Style::default()
                };
                let rec = record_resonance(&r, size, &st);
                let canvas = Rect::new(0, 0, size.0 as i32, size.1 as i32);
                let legend: Vec<Rect> = rec.rects.iter().filter(|x| x.1).map(|x| x.0).collect();
                if legend.len() != 1 {
                    faults.push(format!("{at}: {} legend boxes", legend.len()));
                    continue;
                }
                if !canvas.contains(&legend[0]) {
                    faults.push(format!(
                        "{at}: the legend {:?} leaves the canvas",
                        legend[0]
                    ));
                }
                let labels: Vec<&(String, Rect)> = rec
                    .texts
                    .iter()
                    .filter(|(t, _)| is_placed_label(t))
                    .collect();
                for (i, (t, b)) in labels.iter().enumerate() {
                    if !canvas.contains(b) {
                        faults.push(format!("{at}: {t:?} {b:?} leaves the canvas"));
                    }
                    if b.overlaps(&legend[0]) {
                        faults.push(format!("{at}: {t:?} {b:?} is under the legend"));
                    }
                    if rec.circles.iter().any(|c| c.overlaps(b)) {
                        faults.push(format!("{at}: {t:?} {b:?} covers a marker"));
                    }
                    for (u, c) in &labels[i + 1..] {
                        if b.overlaps(c) {
                            faults.push(format!("{at}: {t:?} {b:?} overlaps {u:?} {c:?}"));
                        }
                    }
                }
                // Every mode and labelled excitation is either labelled or counted, in a
                // note on the legend.
                let note = rec.texts.iter().find(|(t, _)| t.contains("left out"));
                let left_out: usize = note
                    .and_then(|(t, _)| t.split(' ').next()?.parse().ok())
                    .unwrap_or(0);
                if let Some((t, b)) = note {
                    if !legend[0].contains(b) || !canvas.contains(b) {
                        faults.push(format!("{at}: {t:?} {b:?} not on the legend {legend:?}"));
                    }
                }
                if labels.len() + left_out != wanted {
                    faults.push(format!(
                        "{at}: {} labels and {left_out} left out, of {wanted}",
                        labels.len()
                    ));
                }
                // On the page's usual canvases every label finds room.
                if matches!((size, scale), ((800, 400), 1.0) | ((1600, 800), 2.0)) && left_out > 0 {
                    faults.push(format!("{at}: {left_out} labels left out"));
                }
                dropped_somewhere |= left_out > 0;
            }
        }
        assert!(faults.is_empty(), "{}", faults.join("\n"));
        assert!(
            dropped_somewhere,
            "some canvas is crowded enough to leave labels out"
        );
    }

    #[test]
    fn the_mode_plot_draws_its_labels_on_svg_and_says_what_it_leaves_out() {
        let r = study::run(&study::Scenario::paper_cast_iron()).unwrap();
        let svg_at = |size: (u32, u32)| {
            let mut svg = String::new();
            {
                let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
                resonance(&root, &r, &Style::default()).unwrap();
            }
            svg
        };
        let svg = svg_at((800, 400));
        for l in ["B1", "T1", "B3", "A1", "A2", "analysed peak 1 112.649 Hz"] {
            assert!(svg.contains(&format!(">\n{l}\n</text>")), "no label {l}");
        }
        assert!(!svg.contains("left out"));
        let svg = svg_at((300, 180));
        assert!(svg.contains("labels left out: see the table"));
    }
}
