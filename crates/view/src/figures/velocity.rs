//! The wheel's, the relative and the block's velocity against time, stick shaded.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::kit::table::*;
use crate::kit::*;
use crate::kit::{BLUE, RED};
use study::results::Results;

/// (1) Wheel speed and relative velocity against time (top), and the block's velocity
/// on its own scale (bottom): its vibration is three orders of magnitude below the
/// wheel's speed and would be a flat line on the same axis.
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
        let mut entries: Vec<(&str, RGBColor)> = series.iter().map(|(_, c, l)| (*l, *c)).collect();
        if top && stick_mark.is_some() {
            entries.push(("first v_rel = 0; stick shaded", RED));
        }
        let caption = if top {
            "Wheel and relative velocity"
        } else {
            "Block velocity ẏ"
        };
        let cap_font = caption_font(half, caption, 12.0, st);
        let plot_h = plot_height(half, caption, &cap_font, st.px(6.0), x_area(st))?;
        // The first stick's marker stops at the data's top: the room above is the
        // legend's, and a late stick would otherwise run through it.
        let data_hi = hi;
        let hi = legend_room(root, &entries, (lo, hi), plot_h, st)?;
        let mut chart = ChartBuilder::on(half)
            .margin(st.px(6.0))
            .caption(caption, cap_font.clone())
            .x_label_area_size(x_area(st))
            .y_label_area_size(y_area(root, (lo, hi), st)?)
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
                    vec![(ts, lo), (ts, data_hi)],
                    st.line(RED, 1.5),
                )))
                .map_err(err)?;
        }
        let area = chart.plotting_area().get_pixel_range();
        px = area.0.clone();
        legend(root, area, &entries, Corner::UpperRight, st)?;
    }
    done_time(root, px, span)
}

/// The figure's text alternative: one sentence with the numbers that matter.
pub(super) fn summary(r: &Results) -> String {
    let s = &r.series;
    let t_end = s.col(BlockColumn::Time).last().copied().unwrap_or(0.0);
    let vw = s.col(BlockColumn::VWheel);
    let (v0, v1) = (
        vw.first().copied().unwrap_or(0.0),
        vw.last().copied().unwrap_or(0.0),
    );
    // A belt (or a wheel held at its speed) does not slow: say so, not "from 0.10 to
    // 0.10 m/s".
    let wheel = if vw.iter().all(|&v| v == v0) {
        format!("the tread runs at {} m/s", num(v0))
    } else {
        format!("the wheel slows from {v0:.2} to {v1:.2} m/s")
    };
    format!(
        "Over {t_end:.3} s {wheel}; the block's velocity ẏ reaches {:.3} m/s at most; {}.",
        max_abs(s.col(BlockColumn::Ydot)),
        stick_words(r)
    )
}

/// The figure's data as a small table.
pub(super) fn table(r: &Results) -> DataTable {
    let s = &r.series;
    {
        use BlockColumn::*;
        sampled(s, &[Time, VWheel, Ydot, VRel])
    }
}
