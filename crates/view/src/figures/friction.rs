//! The friction force F and the coefficient μ against time, stick shaded.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::kit::table::*;
use crate::kit::BLUE;
use crate::kit::*;
use study::results::Results;

/// (2) Friction force and μ against time (μ on the right axis).
pub(super) fn draw<DB: DrawingBackend>(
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
    // Each axis spans its column's bulk (a start's transient runs off it, cut at the
    // data's top or foot, under the legend's band).
    let (flo, fhi) = bulk_axis(col(BlockColumn::Friction));
    let (mlo, mhi) = bulk_axis(col(BlockColumn::Mu));
    let (f_top, m_top) = (fhi, mhi);
    let entries = [("F_u (left axis)", BLUE), ("μ (right axis)", ORANGE)];
    let caption = "Friction force F_u and coefficient μ";
    let cap_font = caption_font(root, caption, 14.0, st);
    let plot_h = plot_height(root, caption, &cap_font, st.px(8.0), x_area(st))?;
    let fhi = legend_room(root, &entries, (flo, fhi), plot_h, st)?;
    let mhi = legend_room(root, &entries, (mlo, mhi), plot_h, st)?;
    let mut chart = ChartBuilder::on(root)
        .margin(st.px(8.0))
        .caption(caption, cap_font.clone())
        .x_label_area_size(x_area(st))
        .y_label_area_size(y_area(root, (flo, fhi), st)?)
        .right_y_label_area_size(y_area(root, (mlo, mhi), st)?)
        .build_cartesian_2d(span.0..span.1, flo..fhi)
        .map_err(err)?
        .set_secondary_coord(span.0..span.1, mlo..mhi);
    axes(&mut chart, "t [s]", "F_u [N]", st)?;
    secondary_axis(&mut chart, "μ [-]", st)?;
    shade_sticks(&mut chart, r, flo, fhi)?;
    draw_cursor(&mut chart, st, flo, fhi)?;
    let cols = columns(root);
    let lines = |c: BlockColumn, lo: f64, hi: f64| {
        let pts = decimate(col(BlockColumn::Time), col(c), span.0, span.1, cols);
        clip_y(&pts, lo, hi)
    };
    for part in lines(BlockColumn::Friction, flo, f_top) {
        chart
            .draw_series(LineSeries::new(part, st.line(BLUE, 1.2)))
            .map_err(err)?;
    }
    for part in lines(BlockColumn::Mu, mlo, m_top) {
        chart
            .draw_secondary_series(LineSeries::new(part, st.line(ORANGE, 1.2)))
            .map_err(err)?;
    }
    let area = chart.plotting_area().get_pixel_range();
    legend(root, area.clone(), &entries, Corner::UpperLeft, st)?;
    done_time(root, area.0, span)
}

/// The figure's text alternative: one sentence with the numbers that matter. Where a
/// transient runs off the axis, the numbers are those of the rest of the record, and
/// the transient is told apart.
pub(super) fn summary(r: &Results) -> String {
    let s = &r.series;
    let t = s.col(BlockColumn::Time);
    let (f, mu) = (s.col(BlockColumn::Friction), s.col(BlockColumn::Mu));
    let t_end = t.last().copied().unwrap_or(0.0);
    let (a, b) = bulk_axis(f);
    let (c, d) = bulk_axis(mu);
    let (f_lo, f_hi) = extremes_within(f, a, b);
    let (m_lo, m_hi) = extremes_within(mu, c, d);
    let lead = match beyond(f, a, b) {
        Some((n, far)) => format!(
            "Apart from {n} sample(s) off the axis, up to F = {} N at t = {:.4} s, the",
            num(f[far]),
            t.get(far).copied().unwrap_or(f64::NAN)
        ),
        None => "The".into(),
    };
    format!(
        "{lead} friction force stays within ±{} N and μ between {:.3} and {:.3} over the {t_end:.3} s record.",
        num(f_lo.abs().max(f_hi.abs())),
        m_lo,
        m_hi,
    )
}

/// The figure's data as a small table.
pub(super) fn table(r: &Results) -> DataTable {
    let s = &r.series;
    {
        use BlockColumn::*;
        sampled(s, &[Time, Y, Ydot, Friction, Mu, Phase])
    }
}
