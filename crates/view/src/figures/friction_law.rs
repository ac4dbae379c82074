//! The friction law μ(v) of the scenario, the paper's two shoes beside it, and the run's operating points.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::kit::table::num;
use crate::kit::*;
use crate::kit::{BLUE, GREEN, RED};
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
    let speed = match study::inputs::friction_speed(&r.scenario) {
        FrictionSpeed::Wheel => r.series.col(BlockColumn::VWheel),
        FrictionSpeed::Relative => r.series.col(BlockColumn::VRel),
    };
    let laws = laws(r);
    let vmax = laws[2].0.last().map_or(1.0, |p| p.0);
    let trace: Vec<(f64, f64)> = speed
        .iter()
        .zip(r.series.col(BlockColumn::Mu))
        .map(|(v, m)| (v * 3.6, *m))
        .collect();
    let (bottom, hi) = mu_axis(&laws, r);
    let phase = r.series.col(BlockColumn::Phase);
    // A measured table's own points, where the axis shows them.
    let points: Vec<(f64, f64)> = r
        .friction
        .points
        .iter()
        .filter(|p| p[0] <= vmax)
        .map(|p| (p[0], p[1]))
        .collect();
    let mut entries = vec![
        ("cast iron, Eq. 16", GREY),
        ("composite, Eq. 17", GREEN),
        ("selected", BLUE),
        ("operating point, slip", ORANGE),
    ];
    if phase.contains(&1.0) {
        entries.push(("operating point, stick (R/N)", RED));
    }
    if !points.is_empty() {
        entries.push(("measured points (table)", BLUE));
    }
    // The operating point's path over the run, one line per phase run, so that no
    // line joins a slip sample to a stick one: stick (the mobilised R/N, anywhere in
    // ±μ_s) is the stretch at its speed, drawn apart in the stick colour. A line that
    // leaves the axis (see `mu_axis`) is cut at its end, and the summary says how far
    // it goes.
    let parts: Vec<(Vec<(f64, f64)>, RGBColor)> = path::runs(phase)
        .into_iter()
        .flat_map(|run| {
            let c = if phase.get(run.start) == Some(&1.0) {
                RED
            } else {
                ORANGE
            };
            clip_y(trace.get(run).unwrap_or(&[]), bottom, hi)
                .into_iter()
                .map(move |part| (part, c))
        })
        .collect();
    let caption = format!("Friction law μ(v) at N = {t:.4} kN");
    let build = |top: f64| {
        root.fill(&WHITE).map_err(err)?;
        ChartBuilder::on(root)
            .margin(st.px(8.0))
            .caption(&caption, caption_font(root, &caption, 13.0, st))
            .x_label_area_size(x_area(st))
            .y_label_area_size(y_area(root, (bottom, top), st)?)
            .build_cartesian_2d(0.0..vmax, bottom..top)
            .map_err(err)
    };
    let mut chart = build(hi)?;
    // Where the laws, the stick band and the paper's two shoes leave no corner of a
    // small plot free, the axis is raised so that the legend gets a band above them
    // (a line cut at the data's top stops under it, as in the force's time plot).
    let mut ink = Ink::default();
    for l in laws
        .iter()
        .map(|l| l.0.as_slice())
        .chain(parts.iter().map(|p| p.0.as_slice()))
    {
        ink.add(root, &chart, l);
    }
    ink.add(root, &chart, &points);
    let plot = chart.plotting_area().get_pixel_range();
    let (_, hits) = corner_and_hits(root, &plot, &entries, None, &ink, Corner::UpperRight, st)?;
    let mut top = hi;
    if hits > 0 {
        let plot_h = plot.1.end - plot.1.start;
        top = legend_room(root, &entries, (bottom, hi), plot_h, st)?;
        chart = build(top)?;
    }
    axes(&mut chart, "v [km/h]", "μ [-]", st)?;
    let v0 = r.scenario.initial_speed_kmh;
    chart
        .draw_series(std::iter::once(Rectangle::new(
            [(0.0, bottom), (v0, top)],
            BLUE.mix(0.05).filled(),
        )))
        .map_err(err)?;
    let mut ink = Ink::default();
    for (l, c, name) in laws {
        let w = if name == "selected" { 2.2 } else { 1.2 };
        ink.add(root, &chart, &l);
        chart
            .draw_series(LineSeries::new(l, st.line(c, w)))
            .map_err(err)?;
    }
    for (part, c) in parts {
        let drawn = path::thin(&chart, &part);
        ink.add(root, &chart, &drawn);
        chart
            .draw_series(LineSeries::new(drawn, st.line(c, 1.0)))
            .map_err(err)?;
    }
    // The table's points on top of the paths: a white ring around each, so that the
    // operating point's trace does not hide it.
    ink.add(root, &chart, &points);
    chart
        .draw_series(
            points
                .iter()
                .map(|&p| Circle::new(p, st.px(4.5), WHITE.filled())),
        )
        .map_err(err)?;
    chart
        .draw_series(
            points
                .iter()
                .map(|&p| Circle::new(p, st.px(3.0), BLUE.filled())),
        )
        .map_err(err)?;
    legend_clear(
        root,
        chart.plotting_area().get_pixel_range(),
        &entries,
        &ink,
        st,
    )?;
    done(root)
}

/// A law's curve (v [km/h], μ [-]), its colour and its legend entry.
type Law = (Vec<(f64, f64)>, RGBColor, &'static str);

/// The paper's two shoes at the block's normal force (Eqs. 16 and 17, closed forms) and
/// the selected law as the results sampled it over the run's speeds, in that order.
fn laws(r: &Results) -> [Law; 3] {
    let t = r.friction.normal_force_kn;
    let selected: Vec<(f64, f64)> = r.friction.curve.iter().map(|p| (p.v_kmh, p.mu)).collect();
    let paper = |k| -> Vec<(f64, f64)> {
        let law = FrictionCurve::Karwatzki(FrictionLaw::Karwatzki { k }.at_force(t));
        selected
            .iter()
            .map(|&(v, _)| (v, law.mu(v / 3.6)))
            .collect()
    };
    [
        (paper(CAST_IRON_K), GREY, "cast iron, Eq. 16"),
        (paper(COMPOSITE_K), GREEN, "composite, Eq. 17"),
        (selected, BLUE, "selected"),
    ]
}

/// The μ axis [lo, hi] [-] as drawn (below a legend's band): the laws' curves, every
/// stick sample (|R/N| ≤ μ_s), and the slip samples, with 5 % to spare, its foot at 0
/// where that is within 0.05 of the data. Where the slip samples reach beyond the laws,
/// their [`bulk_span`] counts: a transient of a few samples would otherwise squeeze the
/// laws into a line (LuGre's bristles, started from rest on a moving tread, carry
/// σ₁ ż N with ż = v_rel at first: μ = 31.7 in 3 samples on `lugre-stick-slip`, whose
/// law lies within 1–1.5).
fn mu_axis(laws: &[Law], r: &Results) -> (f64, f64) {
    let curves = || laws.iter().flat_map(|(l, _, _)| l.iter().map(|p| p.1));
    let (law_lo, law_hi) = curves()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    let mu = r.series.col(BlockColumn::Mu);
    let phase = r.series.col(BlockColumn::Phase);
    let stick = mu
        .iter()
        .zip(phase)
        .filter(|(_, &c)| c == 1.0)
        .map(|(m, _)| *m);
    let slip: Vec<f64> = mu
        .iter()
        .zip(phase)
        .filter(|(_, &c)| c != 1.0)
        .map(|(m, _)| *m)
        .collect();
    let beyond_laws = slip
        .iter()
        .any(|&m| m.is_finite() && (m < law_lo || m > law_hi));
    let (slip_lo, slip_hi) = if beyond_laws {
        bulk_span(&slip)
    } else {
        (law_lo, law_hi)
    };
    let slip = [slip_lo, slip_hi].into_iter().filter(|v| v.is_finite());
    let (lo, hi) = range(curves().chain(stick).chain(slip));
    (lo.min(0.0).max(lo - 0.05), hi)
}

/// The operating point's samples beyond the μ axis: (how many, the farthest μ [-], its
/// time [s]), or `None` where every sample is on it.
fn off_axis(r: &Results) -> Option<(usize, f64, f64)> {
    let (lo, hi) = mu_axis(&laws(r), r);
    let mu = r.series.col(BlockColumn::Mu);
    let (n, far) = beyond(mu, lo, hi)?;
    let t = r.series.col(BlockColumn::Time).get(far).copied();
    Some((n, mu[far], t.unwrap_or(f64::NAN)))
}

/// The figure's text alternative: one sentence with the numbers that matter, and one
/// more where the operating point leaves the axis.
pub(super) fn summary(r: &Results) -> String {
    let mut s = format!(
        "μ against speed for {}: {:.3} at standstill, {:.3} at {} km/h.",
        r.scenario.material.label(),
        r.friction.mu_standstill,
        r.friction.mu_start,
        num(r.scenario.initial_speed_kmh)
    );
    if let Some((n, mu, t)) = off_axis(r) {
        s.push_str(&format!(
            " {n} sample(s) of the operating point lie off the axis, up to μ = {} at t = {:.4} s.",
            num(mu),
            t
        ));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_transient_of_a_few_samples_leaves_the_axis_to_the_laws_and_is_told() {
        // LuGre started from rest on a moving tread: σ₁ ż N with ż = v_rel = 0.1 m/s
        // at first, μ = 31.6 against a law within 1–1.5 (and stick within ±μ_s).
        let r = study::run(&study::Scenario::preset("lugre-stick-slip").unwrap()).unwrap();
        let (lo, hi) = mu_axis(&laws(&r), &r);
        assert!(lo > -2.0 && hi < 2.0, "μ axis {lo}..{hi}");
        let (n, mu, t) = off_axis(&r).expect("the start's transient is off the axis");
        assert!(
            n < 20 && mu > 30.0 && t < 1e-3,
            "{n} samples, μ {mu} at {t} s"
        );
        let words = summary(&r);
        assert!(
            words.contains("off the axis, up to μ = 31.") && words.contains("at 0.36 km/h"),
            "{words}"
        );
        // The force's time plot and its phase portrait tell the transient apart too, and
        // give the rest of the record's numbers.
        let words = super::super::friction::summary(&r);
        assert!(
            words.starts_with("Apart from 3 sample(s) off the axis, up to F = 31.")
                && words.contains("stays within ±1.4"),
            "{words}"
        );
        let words = super::super::phase_portrait::summary(&r);
        assert!(
            words.contains("3 sample(s) of the force lie off its axis"),
            "{words}"
        );
        // The paper's run is on its law: every sample is drawn, the axis spans them.
        let p = study::run(&study::Scenario::paper_cast_iron()).unwrap();
        assert_eq!(off_axis(&p), None);
        assert!(summary(&p).ends_with("at 40 km/h."), "{}", summary(&p));
        let (lo, hi) = mu_axis(&laws(&p), &p);
        let mu = p.series.col(BlockColumn::Mu);
        assert!(mu.iter().all(|m| (lo..=hi).contains(m)));
        let words = super::super::friction::summary(&p);
        assert!(
            words.starts_with("The friction force stays within ±3729.5 N"),
            "{words}"
        );
        assert!(!super::super::phase_portrait::summary(&p).contains("off its axis"));
    }
}
