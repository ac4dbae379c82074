//! The frozen-speed growth rate σ(t) of steady sliding along the stop, unstable stretches shaded.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::kit::table::*;
use crate::kit::*;
use crate::kit::{BLUE, RED};
use study::results::Results;

/// (7) The frozen-speed growth rate σ(t) along the stop, unstable stretches shaded.
pub(super) fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    r: &Results,
    st: &Style,
) -> Result<Drawn, PlotError> {
    root.fill(&WHITE).map_err(err)?;
    let Some(stab) = r.stability.as_ref() else {
        return note(root, &why_not(&r.stability, "The stability of sliding"), st);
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
    let entries = [
        ("σ = max Re λ at the speed of t", BLUE),
        ("σ > 0: sliding unstable", RED),
    ];
    let caption = format!(
        "Growth rate σ(t) of sliding — {:.1} e-folds in the stop",
        stab.e_folds
    );
    let cap_font = caption_font(root, &caption, 13.0, st);
    let plot_h = plot_height(root, &caption, &cap_font, st.px(8.0), x_area(st))?;
    let hi = legend_room(root, &entries, (lo, hi), plot_h, st)?;
    let mut chart = ChartBuilder::on(root)
        .margin(st.px(8.0))
        .caption(&caption, cap_font.clone())
        .x_label_area_size(x_area(st))
        .y_label_area_size(y_area(root, (lo, hi), st)?)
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
    legend(root, area.clone(), &entries, Corner::UpperRight, st)?;
    done_time(root, area.0, span)
}

/// The figure's text alternative: one sentence with the numbers that matter.
pub(super) fn summary(r: &Results) -> String {
    match r.stability.as_ref() {
            Some(st) => format!(
                "The growth rate σ along the stop peaks at {:.2} 1/s; sliding is unstable for {:.3} s in all, {:.2} e-folds of growth.",
                st.max_growth_rate_1_s,
                // From +0: an empty f64 `sum()` is −0, which prints as "-0.000".
                st.unstable_intervals.iter().map(|i| i.end_s - i.start_s).fold(0.0, |a, d| a + d),
                st.e_folds
            ),
            None => why_not(&r.stability, "The stability of sliding"),
        }
}

/// The figure's data as a small table.
pub(super) fn table(r: &Results) -> DataTable {
    DataTable {
        headers: vec!["t [s]".into(), "σ [1/s]".into(), "unstable".into()],
        rows: r
            .stability
            .as_ref()
            .iter()
            .flat_map(|st| {
                let step = st.sigma.len().div_ceil(TABLE_ROWS).max(1);
                st.sigma.iter().step_by(step)
            })
            .map(|p| {
                vec![
                    num(p.t_s),
                    num(p.sigma_1_s),
                    if p.sigma_1_s > 0.0 { "yes" } else { "no" }.into(),
                ]
            })
            .collect(),
    }
}
