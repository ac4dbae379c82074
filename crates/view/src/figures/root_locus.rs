//! The mode-coupling eigenvalues in the complex plane as μ runs over its slider, the scenario's marked.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::kit::table::*;
use crate::kit::*;
use crate::kit::{BLUE, RED};
use study::results::Results;

/// (11) Root locus of the mode-coupling model: Re λ against Im λ as μ sweeps the
/// friction slider's range, the scenario's μ marked, arrows towards rising μ.
pub(super) fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    r: &Results,
    st: &Style,
) -> Result<Drawn, PlotError> {
    root.fill(&WHITE).map_err(err)?;
    let Some(mc) = r.mode_coupling.as_ref() else {
        return note(root, "Set model = mode-coupling to see the root locus.", st);
    };
    let branch = |k: usize| -> Vec<(f64, f64)> {
        mc.locus
            .iter()
            .map(|p| (p.eigenvalues[k].re_1_s, p.eigenvalues[k].im_rad_s))
            .filter(|p| p.0.is_finite() && p.1.is_finite())
            .collect()
    };
    // The upper half-plane only: the eigenvalues come in conjugate pairs, so the lower
    // half is its mirror, and framing the two upper branches makes their merging at
    // μ_crit fill the plot instead of a kink between ±Im.
    let upper: Vec<usize> = (0..4)
        .filter(|&k| mc.locus.iter().any(|p| p.eigenvalues[k].im_rad_s > 0.0))
        .collect();
    let all: Vec<(f64, f64)> = upper
        .iter()
        .flat_map(|&k| branch(k))
        .filter(|p| p.1 >= 0.0)
        .collect();
    let (xlo, xhi) = range(all.iter().map(|p| p.0).chain([0.0]));
    let (ylo, yhi) = range(all.iter().map(|p| p.1));
    let caption = format!(
        "Root locus over μ — μ_crit = {} (undamped {})",
        mc.mu_critical.map_or("none".into(), |m| format!("{m:.4}")),
        mc.mu_critical_undamped
            .map_or("none".into(), |m| format!("{m:.4}"))
    );
    let mut chart = ChartBuilder::on(root)
        .margin(st.px(8.0))
        .caption(&caption, caption_font(root, &caption, 13.0, st))
        .x_label_area_size(x_area(st))
        .y_label_area_size(y_area(root, (ylo, yhi), st)?)
        .build_cartesian_2d(xlo..xhi, ylo..yhi)
        .map_err(err)?;
    axes(&mut chart, "Re λ [1/s]", "Im λ [rad/s]", st)?;
    chart
        .draw_series(std::iter::once(PathElement::new(
            vec![(0.0, ylo), (0.0, yhi)],
            st.line(GREY, 1.0),
        )))
        .map_err(err)?;
    let mut ink = Ink::default();
    ink.add(root, &chart, &[(0.0, ylo), (0.0, yhi)]);
    for &k in &upper {
        let b: Vec<(f64, f64)> = branch(k).into_iter().filter(|p| p.1 >= 0.0).collect();
        let drawn = path::thin(&chart, &b);
        ink.add(root, &chart, &drawn);
        chart
            .draw_series(LineSeries::new(drawn, st.line(BLUE, 1.4)))
            .map_err(err)?;
        // An arrowhead every quarter of the branch, pointing towards rising μ.
        for w in b.windows(2).step_by((b.len() / 4).max(1)).skip(1) {
            for p in path::pixels(root, &chart, &[w[1]]) {
                ink.mark(crate::kit::labels::Rect::around(p, st.px(4.0) as i32));
            }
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
    let shown: Vec<_> = mc
        .eigenvalues
        .iter()
        .filter(|e| e.im_rad_s >= 0.0)
        .filter(inside)
        .collect();
    let marks: Vec<(f64, f64)> = shown.iter().map(|e| (e.re_1_s, e.im_rad_s)).collect();
    for p in path::pixels(root, &chart, &marks) {
        ink.mark(crate::kit::labels::Rect::around(p, st.px(5.0) as i32));
    }
    chart
        .draw_series(
            shown
                .iter()
                .map(|e| Circle::new((e.re_1_s, e.im_rad_s), st.px(5.0), RED.filled())),
        )
        .map_err(err)?;
    let mark = if shown.len() == mc.eigenvalues.iter().filter(|e| e.im_rad_s >= 0.0).count() {
        "λ at this μ"
    } else {
        "λ at this μ (some off the chart: the law's slope damps or drives x)"
    };
    legend_clear(
        root,
        chart.plotting_area().get_pixel_range(),
        &[("λ(μ), ▲ towards rising μ", BLUE), (mark, RED)],
        &ink,
        st,
    )?;
    done(root)
}

/// The figure's text alternative: one sentence with the numbers that matter.
pub(super) fn summary(r: &Results) -> String {
    {
        match r.mode_coupling.as_ref() {
            Some(mc) => format!(
                "Mode coupling at μ = {:.3}: onset μ_crit = {}, max Re λ = {:.2} 1/s{}; the root locus frames the upper half-plane (Im λ ≥ 0, the lower is its mirror), where the two frequencies merge.",
                mc.mu,
                mc.mu_critical.map_or("none".into(), |m| format!("{m:.4}")),
                mc.max_growth_rate_1_s,
                mc.contact_lost_s.map_or(String::new(), |t| format!(
                    ", the block leaves the tread at {t:.4} s"
                ))
            ),
            None => "Set model = mode-coupling to see this plot.".into(),
        }
    }
}

/// The figure's data as a small table.
pub(super) fn table(r: &Results) -> DataTable {
    DataTable {
        headers: vec![
            "μ [-]".into(),
            "max Re λ [1/s]".into(),
            "f₁ [Hz]".into(),
            "f₂ [Hz]".into(),
        ],
        rows: r
            .mode_coupling
            .as_ref()
            .iter()
            .flat_map(|mc| {
                let step = mc.locus.len().div_ceil(TABLE_ROWS).max(1);
                mc.locus.iter().step_by(step)
            })
            .map(|p| {
                let re = p
                    .eigenvalues
                    .iter()
                    .map(|e| e.re_1_s)
                    .fold(f64::NEG_INFINITY, f64::max);
                vec![
                    num(p.mu),
                    num(re),
                    num(p.eigenvalues[2].frequency_hz),
                    num(p.eigenvalues[3].frequency_hz),
                ]
            })
            .collect(),
    }
}
