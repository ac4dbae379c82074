//! The raw spectrum (the paper's reading) and the analysed one, the compensator's modes as bands.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::kit::table::*;
use crate::kit::*;
use crate::kit::{BLUE, RED};
use study::results::Results;

/// Upper frequency of the spectrum plot [Hz]: where the run's lines are. 2.5 times the
/// highest measured excitation (the analysed peaks, their harmonics standing above the
/// leakage floor, f_n where a line stands there; the paper's 1/T is not a line), so that
/// the next harmonic's place is in view; at least five resolutions; below Nyquist. The
/// compensator's modes above it are named at the right edge, not given the axis.
pub fn spectrum_fmax(r: &Results) -> f64 {
    let nyq = r.spectrum.sample_rate_hz / 2.0;
    let top_line = r
        .excitations
        .iter()
        .map(|e| e.frequency_hz)
        .chain(
            r.spectrum
                .peaks
                .iter()
                .filter(|p| !p.drift)
                .map(|p| p.freq_hz),
        )
        .filter(|f| f.is_finite() && *f > 2.0 * r.spectrum.resolution_hz)
        .fold(0.0f64, f64::max);
    let top = if top_line > 0.0 {
        top_line
    } else {
        r.response.natural_frequency_hz
    };
    (2.5 * top).max(5.0 * r.spectrum.resolution_hz).min(nyq)
}

/// The compensator's modes above the axis: how many, and the lowest [Hz].
fn modes_beyond(r: &Results, fmax: f64) -> Option<(usize, f64)> {
    let above: Vec<f64> = r
        .modes
        .iter()
        .map(|m| m.frequency_hz)
        .filter(|f| *f > fmax)
        .collect();
    let first = above.iter().copied().fold(f64::INFINITY, f64::min);
    (!above.is_empty()).then_some((above.len(), first))
}

/// Those modes in words for the axis's right edge ("3 modes from 250 Hz →").
fn beyond_words(n: usize, first_hz: f64) -> String {
    if n == 1 {
        format!("mode at {first_hz:.0} Hz →")
    } else {
        format!("{n} modes from {first_hz:.0} Hz →")
    }
}

/// (3) Raw and analysed single-sided amplitude spectra with peaks, resolution and modes.
pub(super) fn draw<DB: DrawingBackend>(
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
    // The mode lines span the plot's height, the lines its width: the legend gets a
    // band of its own above the data's top, which the mode lines stop at.
    let entries = [
        ("raw (paper: rectangular, no detrend)", GREY),
        ("analysed (detrend, Hann, padded)", BLUE),
        ("compensator modes ± margin", RED),
    ];
    let cap_font = caption_font(root, &title, 13.0, st);
    let plot_h = plot_height(root, &title, &cap_font, st.px(8.0), x_area(st))?;
    let mut builder = ChartBuilder::on(root);
    builder
        .margin(st.px(8.0))
        .caption(&title, cap_font.clone())
        .x_label_area_size(x_area(st))
        .y_label_area_size(st.px(56.0));
    let floor = top * 1e-7;
    let clamp = |v: Vec<(f64, f64)>| -> Vec<(f64, f64)> {
        v.into_iter().map(|(f, a)| (f, a.max(floor))).collect()
    };
    macro_rules! draw_body {
        ($chart:ident, $ylo:expr, $yhi:expr) => {{
            let (nx, ny) = label_counts(&$chart, st)?;
            let (xr, yr) = ($chart.x_range(), $chart.y_range());
            let (tx, ty) = (
                ticks::Ticks::with_labels(xr.start, xr.end, nx),
                ticks::Ticks::with_labels(yr.start, yr.end, ny),
            );
            $chart
                .configure_mesh()
                .x_labels(nx)
                .y_labels(ny)
                .x_desc("f [Hz]")
                .y_desc(format!("amplitude [{}]", r.scenario.spectrum_signal.unit()))
                .x_label_formatter(&|v| tx.label(*v))
                .y_label_formatter(&|v| {
                    if st.log_amplitude {
                        format!("{v:.0e}")
                    } else {
                        ty.label(*v)
                    }
                })
                .label_style(st.font(TICK_PT))
                .axis_desc_style(st.font(AXIS_TITLE_PT))
                .light_line_style(WHITE.mix(0.0))
                .draw()
                .map_err(err)?;
            let band = r.scenario.resonance_margin_percent / 100.0;
            let mut ink = Ink::default();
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
                let line = vec![(m.frequency_hz, $ylo), (m.frequency_hz, $yhi)];
                ink.add(root, &$chart, &line);
                $chart
                    .draw_series(std::iter::once(PathElement::new(line, st.line(RED, 1.0))))
                    .map_err(err)?;
                // Right of its line, or left of it where it would run past the plot.
                let words = format!("mode {} {:.0} Hz", m.index, m.frequency_hz);
                let font = st.font(10.0).color(&RED);
                let (x, y) = $chart.backend_coord(&(m.frequency_hz, $yhi));
                let w = root
                    .estimate_text_size(&words, &font)
                    .map_or(0, |(w, _)| w as i32);
                let right = $chart.plotting_area().get_pixel_range().0.end;
                let x = if x + w > right {
                    x - w - st.px(2.0) as i32
                } else {
                    x
                };
                let base = root.get_base_pixel();
                root.draw(&Text::new(words, (x - base.0, y - base.1), font))
                    .map_err(err)?;
            }
            let (raw, ana) = (clamp(raw), clamp(ana));
            ink.add(root, &$chart, &raw);
            ink.add(root, &$chart, &ana);
            let peaks: Vec<(f64, f64)> = sp
                .peaks
                .first()
                .iter()
                .map(|p| (p.freq_hz, p.amplitude.max(floor)))
                .chain([(sp.raw_peak.freq_hz, sp.raw_peak.amplitude.max(floor))])
                .collect();
            for p in path::pixels(root, &$chart, &peaks) {
                ink.mark(crate::kit::labels::Rect::around(p, st.px(4.0) as i32));
            }
            $chart
                .draw_series(LineSeries::new(raw, st.line(GREY, 1.0)))
                .map_err(err)?;
            $chart
                .draw_series(LineSeries::new(ana, st.line(BLUE, 1.3)))
                .map_err(err)?;
            if let Some(p) = sp.peaks.first() {
                $chart
                    .draw_series(std::iter::once(Circle::new(
                        (p.freq_hz, p.amplitude.max(floor)),
                        st.px(4.0),
                        BLUE.filled(),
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
            let tag = if sp.raw_peak_round_off {
                format!(
                    " raw peak {:.2} Hz: round-off, the signal is constant",
                    rp.freq_hz
                )
            } else if sp.raw_peak_in_first_bin {
                format!(" ← raw peak {:.4} Hz = 1/T (bin 1)", rp.freq_hz)
            } else {
                format!(" raw peak {:.2} Hz", rp.freq_hz)
            };
            // The peaks' labels, right of their markers, kept inside the plot (above the
            // marker where a peak lies at the axis's foot, as a linear amplitude's does);
            // where both peaks lie together (a belt's stick–slip: both at its 3.00 Hz),
            // the raw peak's label goes a line below the analysed one's, or above it.
            let font = st.font(11.0);
            let plot = $chart.plotting_area().get_pixel_range();
            let gap = st.px(2.0) as i32;
            let at = |f: f64, a: f64, text: &str| {
                let (x, y) = $chart.backend_coord(&(f, a.max(floor)));
                let (w, h) = root.estimate_text_size(text, &font).unwrap_or((0, 0));
                let mut b = crate::kit::labels::Rect::at(x, y, w as i32, h as i32);
                if b.y1 > plot.1.end {
                    b = b.shift(0, -(b.height() + 3 * gap));
                }
                if b.x1 > plot.0.end {
                    b = b.shift(plot.0.end - b.x1, 0);
                }
                b
            };
            let base = root.get_base_pixel();
            let analysed = sp.peaks.first().map(|p| {
                let text = format!(" analysed peak {:.2} Hz", p.freq_hz);
                (at(p.freq_hz, p.amplitude, &text), text)
            });
            let mut raw_box = at(rp.freq_hz, rp.amplitude, &tag);
            if let Some((a, text)) = &analysed {
                if a.overlaps(&raw_box) {
                    let h = raw_box.height();
                    let dy = if a.y1 + gap + h <= plot.1.end {
                        a.y1 + gap - raw_box.y0
                    } else {
                        a.y0 - gap - h - raw_box.y0
                    };
                    raw_box = raw_box.shift(0, dy);
                }
                root.draw(&Text::new(
                    text.clone(),
                    (a.x0 - base.0, a.y0 - base.1),
                    font.clone().color(&BLUE),
                ))
                .map_err(err)?;
            }
            root.draw(&Text::new(
                tag,
                (raw_box.x0 - base.0, raw_box.y0 - base.1),
                font.clone(),
            ))
            .map_err(err)?;
            if let Some(words) = modes_beyond(r, fmax).map(|(n, f)| beyond_words(n, f)) {
                let area = $chart.plotting_area().get_pixel_range();
                let font = st.font(10.0).color(&RED);
                let w = root
                    .estimate_text_size(&words, &font)
                    .map_or(0, |(w, _)| w as i32);
                let base = root.get_base_pixel();
                root.draw(&Text::new(
                    words,
                    (
                        area.0.end - base.0 - w - st.px(4.0) as i32,
                        area.1.end - base.1 - st.px(16.0) as i32,
                    ),
                    font,
                ))
                .map_err(err)?;
            }
            legend_clear(
                root,
                $chart.plotting_area().get_pixel_range(),
                &entries,
                &ink,
                st,
            )?;
        }};
    }
    if st.log_amplitude {
        let (l0, l1) = (floor.log10(), (top * 3.0).log10());
        let ytop = 10f64.powf(legend_room(root, &entries, (l0, l1), plot_h, st)?);
        let mut chart = builder
            .build_cartesian_2d(0.0..fmax, (floor..ytop).log_scale())
            .map_err(err)?;
        draw_body!(chart, floor, top * 3.0);
    } else {
        let ytop = legend_room(root, &entries, (0.0, top * 1.08), plot_h, st)?;
        let mut chart = builder
            .build_cartesian_2d(0.0..fmax, 0.0..ytop)
            .map_err(err)?;
        draw_body!(chart, 0.0, top * 1.08);
    }
    done(root)
}

/// The figure's text alternative: one sentence with the numbers that matter.
pub(super) fn summary(r: &Results) -> String {
    let rs = &r.response;
    let fmax = spectrum_fmax(r);
    let beyond = modes_beyond(r, fmax).map_or(String::new(), |(_, first)| {
        format!(" The axis runs to {fmax:.0} Hz, where the lines are; the compensator's modes start above it, at {first:.0} Hz.")
    });
    format!(
        "The raw spectrum peaks at {:.4} Hz{}; the analysed one {}.{beyond}",
        rs.raw_peak_hz,
        if rs.raw_peak_in_first_bin {
            " (bin 1: 1/T, the record length)"
        } else {
            ""
        },
        rs.peak_hz
            .map_or("shows no peak above 2/T".into(), |f| format!(
                "peaks at {f:.2} Hz"
            ))
    )
}

/// The figure's data as a small table.
pub(super) fn table(r: &Results) -> DataTable {
    DataTable {
        headers: vec![
            "peak".into(),
            "frequency [Hz]".into(),
            "amplitude".into(),
            "periods in record [-]".into(),
        ],
        rows: std::iter::once(("raw", &r.spectrum.raw_peak))
            .chain(r.spectrum.peaks.iter().map(|p| ("analysed", p)))
            .map(|(k, p)| {
                vec![
                    k.into(),
                    num(p.freq_hz),
                    num(p.amplitude),
                    num(p.periods_in_record),
                ]
            })
            .collect(),
    }
}
