//! The mode-coupling block's nonlinear run from a small disturbance: x(t), y(t) and the normal force N(t).

use plotters::coord::Shift;
use plotters::prelude::*;

/// The lower panel's caption.
const NORMAL: &str = "Normal force N = max(0, N₀ + k_c y)";

use crate::kit::table::*;
use crate::kit::*;
use crate::kit::{BLUE, GREEN};
use study::results::Results;

/// (13) The mode-coupling model's time response: x, y and the normal force N.
pub(super) fn draw<DB: DrawingBackend>(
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
    let entries = [("x tangential", BLUE), ("y normal", ORANGE)];
    let caption = "Displacements from the disturbance";
    let cap_font = caption_font(&halves[0], caption, 12.0, st);
    let plot_h = plot_height(&halves[0], caption, &cap_font, st.px(8.0), x_area(st))?;
    let hi = legend_room(root, &entries, (lo, hi), plot_h, st)?;
    let mut chart = ChartBuilder::on(&halves[0])
        .margin(st.px(8.0))
        .caption(caption, cap_font.clone())
        .x_label_area_size(x_area(st))
        .y_label_area_size(y_area(root, (lo, hi), st)?)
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
    legend(root, area.clone(), &entries, Corner::UpperLeft, st)?;
    let (nlo, nhi) = range(col(CoupledColumn::Normal).iter().copied());
    let mut chart = ChartBuilder::on(&halves[1])
        .margin(st.px(8.0))
        .caption(NORMAL, caption_font(&halves[1], NORMAL, 12.0, st))
        .x_label_area_size(x_area(st))
        .y_label_area_size(y_area(root, (nlo, nhi), st)?)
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

/// The figure's data as a small table.
pub(super) fn table(r: &Results) -> DataTable {
    {
        match r.mode_coupling.as_ref().and_then(|m| m.response.as_ref()) {
            Some(resp) => sampled(
                &resp.run.series,
                &[
                    CoupledColumn::Time,
                    CoupledColumn::X,
                    CoupledColumn::Y,
                    CoupledColumn::Normal,
                    CoupledColumn::Friction,
                    CoupledColumn::Phase,
                ],
            ),
            None => DataTable {
                headers: vec![],
                rows: vec![],
            },
        }
    }
}
