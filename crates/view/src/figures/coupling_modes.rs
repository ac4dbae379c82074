//! The mode-coupling model's two frequencies and their damping against μ: where they merge, flutter begins.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::kit::*;
use crate::kit::{BLUE, RED};
use study::results::Results;

/// (12) The two modes' frequencies and damping ratios against μ: the frequencies merge
/// where the damping ratios split.
pub(super) fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    r: &Results,
    st: &Style,
) -> Result<Drawn, PlotError> {
    root.fill(&WHITE).map_err(err)?;
    let Some(mc) = r.mode_coupling.as_ref() else {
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
            .caption(title, caption_font(area, title, 12.0, st))
            .x_label_area_size(x_area(st))
            .y_label_area_size(y_area(root, (lo, hi), st)?)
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
