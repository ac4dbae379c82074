//! The friction law μ(v) of the scenario, the paper's two shoes beside it, and the run's operating points.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::kit::*;
use crate::kit::{BLUE, GREEN};
use physics::friction::{FrictionCurve, FrictionLaw, FrictionSpeed};
use study::results::Results;
use study::scenario::{CAST_IRON_K, COMPOSITE_K};

/// (5) The friction law μ(v) at the block's normal force (the paper's Fig. 8).
pub(super) fn draw<DB: DrawingBackend>(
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
    // The selected law as the results sampled it over the run's speeds; the paper's
    // two shoes at the same force beside it (Eqs. 16 and 17, closed forms).
    let selected: Vec<(f64, f64)> = r.friction.curve.iter().map(|p| (p.v_kmh, p.mu)).collect();
    let vmax = selected.last().map_or(1.0, |p| p.0);
    let paper = |k| -> Vec<(f64, f64)> {
        let law = FrictionCurve::Karwatzki(FrictionLaw::Karwatzki { k }.at_force(t));
        selected
            .iter()
            .map(|&(v, _)| (v, law.mu(v / 3.6)))
            .collect()
    };
    let laws = [
        (paper(CAST_IRON_K), GREY, "cast iron, Eq. 16"),
        (paper(COMPOSITE_K), GREEN, "composite, Eq. 17"),
        (selected.clone(), BLUE, "selected"),
    ];
    let trace: Vec<(f64, f64)> = speed
        .iter()
        .zip(r.series.col(BlockColumn::Mu))
        .map(|(v, m)| (v * 3.6, *m))
        .collect();
    let (lo, hi) = range(
        laws.iter()
            .flat_map(|(l, _, _)| l.iter().copied())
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
            .draw_series(LineSeries::new(l, st.line(c, w)))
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

/// The figure's text alternative: one sentence with the numbers that matter.
pub(super) fn summary(r: &Results) -> String {
    format!(
        "μ against speed for {}: {:.3} at standstill, {:.3} at {:.0} km/h.",
        r.scenario.material.label(),
        r.friction.mu_standstill,
        r.friction.mu_start,
        r.scenario.initial_speed_kmh
    )
}
