//! The short-time spectrum of the record (dB) and its ridge.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::kit::table::*;
use crate::kit::RED;
use crate::kit::*;
use study::results::Results;

/// (8) The spectrogram: amplitude in dB over time and frequency, with f_n and the modes.
pub(super) fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    r: &Results,
    st: &Style,
) -> Result<Drawn, PlotError> {
    root.fill(&WHITE).map_err(err)?;
    let Some(g) = &r.spectrogram_grid else {
        return note(root, &why_not(&r.spectrogram, "The spectrogram"), st);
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
    let caption = format!(
        "Spectrogram of the {} — window {:.0} ms, 80 dB scale",
        r.scenario.spectrum_signal.label(),
        g.window_s * 1e3
    );
    let mut chart = ChartBuilder::on(root)
        .margin(st.px(8.0))
        .caption(&caption, caption_font(root, &caption, 13.0, st))
        .x_label_area_size(x_area(st))
        .y_label_area_size(y_area(root, (0.0, f_top), st)?)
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

/// The figure's text alternative: one sentence with the numbers that matter.
pub(super) fn summary(r: &Results) -> String {
    match r.spectrogram.as_ref() {
        Some(g) => format!(
            "Short-time spectrum with a {:.0} ms window; its ridge runs from {} to {}.",
            g.window_s * 1e3,
            g.ridge
                .first()
                .map_or("–".into(), |p| format!("{:.1} Hz", p.f_hz)),
            g.ridge
                .last()
                .map_or("–".into(), |p| format!("{:.1} Hz", p.f_hz))
        ),
        None => why_not(&r.spectrogram, "The spectrogram"),
    }
}

/// The figure's data as a small table.
pub(super) fn table(r: &Results) -> DataTable {
    DataTable {
        headers: vec!["t [s]".into(), "ridge f [Hz]".into(), "amplitude".into()],
        rows: r
            .spectrogram
            .as_ref()
            .iter()
            .flat_map(|g| {
                let step = g.ridge.len().div_ceil(TABLE_ROWS).max(1);
                g.ridge.iter().step_by(step)
            })
            .map(|p| vec![num(p.t_s), num(p.f_hz), num(p.amplitude)])
            .collect(),
    }
}
