//! The steady states over one key — the bifurcation diagram: steady sliding at zero
//! amplitude (or at its deflection y*), the periodic branch at its amplitude, stable
//! solid and unstable dashed; the Hopf point, folds and grazings marked; the range where
//! stable sliding and a stable cycle coexist shaded; the brute-force sweeps as markers;
//! and, over a braking run, the run's own envelope against the wheel speed it had.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::kit::*;
use crate::kit::{BLUE, GREEN, GREY, INK, ORANGE, RED};
use physics::cycle::continuation::SpecialKind;
use study::cycles::Continuation;
use study::results::Results;

/// What the diagram's y axis shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Measure {
    /// The cycle's velocity amplitude max |ẏ| [m/s] (steady sliding: 0).
    #[default]
    Velocity,
    /// The cycle's largest displacement y_max [mm] (steady sliding: y*).
    Displacement,
}

impl Measure {
    /// Both, in the select's order.
    pub const ALL: [Measure; 2] = [Measure::Velocity, Measure::Displacement];

    /// The name in the page's select.
    pub fn name(self) -> &'static str {
        match self {
            Measure::Velocity => "velocity",
            Measure::Displacement => "displacement",
        }
    }

    /// The measure with that name.
    pub fn from_name(name: &str) -> Option<Measure> {
        Measure::ALL.into_iter().find(|m| m.name() == name)
    }

    /// The axis title.
    pub fn label(self) -> &'static str {
        match self {
            Measure::Velocity => "amplitude max |ẏ| [m/s]",
            Measure::Displacement => "peak displacement y_max [mm]",
        }
    }

    fn scale(self) -> f64 {
        match self {
            Measure::Velocity => 1.0,
            Measure::Displacement => 1e3,
        }
    }
}

/// Where the branch points lie on the backend, for a click ([`DiagramFrame::nearest`]).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct DiagramFrame {
    /// Each branch point's pixel (x, y), by its index in the branch.
    pub points: Vec<(f64, f64)>,
}

impl DiagramFrame {
    /// The branch point within `radius_px` of pixel (`x_px`, `y_px`), the nearest.
    pub fn nearest(&self, x_px: f64, y_px: f64, radius_px: f64) -> Option<usize> {
        self.points
            .iter()
            .enumerate()
            .map(|(i, p)| (i, (p.0 - x_px).hypot(p.1 - y_px)))
            .filter(|(_, d)| *d <= radius_px)
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(i, _)| i)
    }
}

/// The braking run's envelope against the wheel speed it had, in the continuation's
/// key (km/h) — for a braking scenario only: the largest |ẏ| (or y) over each window of
/// two natural periods, at the window's mean wheel speed.
pub fn braking_envelope(r: &Results, measure: Measure) -> Vec<(f64, f64)> {
    use physics::contact::BlockColumn as C;
    if r.scenario.wheel_motion != study::scenario::WheelMode::Braking {
        return Vec::new();
    }
    let s = &r.series;
    let (t, vw) = (s.col(C::Time), s.col(C::VWheel));
    let y = match measure {
        Measure::Velocity => s.col(C::Ydot),
        Measure::Displacement => s.col(C::Y),
    };
    let f_n = r.response.natural_frequency_hz.max(1e-6);
    let window = 2.0 / f_n;
    let mut out = Vec::new();
    let mut i = 0;
    while i < t.len().min(vw.len()).min(y.len()) {
        let t_end = t[i] + window;
        let (mut peak, mut v_sum, mut n) = (f64::NEG_INFINITY, 0.0, 0usize);
        while i < t.len() && t[i] < t_end {
            let v = match measure {
                Measure::Velocity => y[i].abs(),
                Measure::Displacement => y[i],
            };
            peak = peak.max(v);
            v_sum += vw[i];
            n += 1;
            i += 1;
        }
        if n > 0 && v_sum > 0.0 {
            out.push((3.6 * v_sum / n as f64, peak * measure.scale()));
        }
    }
    out
}

/// The diagram of `c` (see the module doc) with the braking run's `envelope` (key
/// value, measure) over it; returns where the branch points lie, for clicks.
pub fn diagram_view<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    c: &Continuation,
    envelope: &[(f64, f64)],
    measure: Measure,
    caption: &str,
    st: &Style,
) -> Result<DiagramFrame, PlotError> {
    root.fill(&WHITE).map_err(err)?;
    let k = measure.scale();
    let eq_y: Vec<(f64, f64, bool)> = c
        .equilibrium
        .iter()
        .map(|e| {
            let y = match measure {
                Measure::Velocity => 0.0,
                Measure::Displacement => e.displacement_m * k,
            };
            (e.value, y, e.stable)
        })
        .collect();
    let br_y = |p: &physics::cycle::BranchPoint| match measure {
        Measure::Velocity => p.amplitude_m_s,
        Measure::Displacement => p.peak_displacement_m * k,
    };
    let (xlo, xhi) = range(c.equilibrium.iter().map(|e| e.value));
    let sweeps: Vec<&physics::cycle::sweep::SweepPoint> = c
        .sweep
        .iter()
        .flat_map(|s| s.up.iter().chain(s.down.iter()))
        .collect();
    let sw_y = |p: &physics::cycle::sweep::SweepPoint| match measure {
        Measure::Velocity => p.amplitude_m_s,
        Measure::Displacement => p.peak_displacement_m * k,
    };
    let env: Vec<(f64, f64)> = envelope
        .iter()
        .copied()
        .filter(|p| p.0 >= xlo && p.0 <= xhi)
        .collect();
    let ys = eq_y
        .iter()
        .map(|p| p.1)
        .chain(c.branch.iter().map(br_y))
        .chain(sweeps.iter().map(|p| sw_y(p)))
        .chain(env.iter().map(|p| p.1));
    let (ylo, yhi) = range(ys);
    let yhi = yhi + 0.08 * (yhi - ylo);
    let mut chart = ChartBuilder::on(root)
        .margin(st.px(8.0))
        .caption(caption, caption_font(root, caption, 13.0, st))
        .x_label_area_size(x_area(st))
        .y_label_area_size(y_area(root, (ylo, yhi), st)?)
        .build_cartesian_2d(xlo..xhi, ylo..yhi)
        .map_err(err)?;
    let unit = if c.unit.is_empty() { "-" } else { c.unit };
    let label = study::scenario::KeySpec::find(c.key).map_or(c.key, |k| k.label);
    let across = if c.frozen && c.key == "initial_speed_kmh" {
        format!("wheel speed, held [{unit}]")
    } else {
        format!("{label} [{unit}]")
    };
    axes(&mut chart, &across, measure.label(), st)?;
    let mut ink = Ink::default();
    // Coexistence of stable sliding and a stable cycle.
    if let Some(h) = c.hysteresis {
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [(h.from, ylo), (h.to, yhi)],
                GREY.mix(0.15).filled(),
            )))
            .map_err(err)?;
    }
    let width = st.px(2.0);
    let line = |chart: &mut ChartContext<'_, DB, _>,
                ink: &mut Ink,
                pts: Vec<(f64, f64)>,
                colour: RGBColor,
                stable: bool|
     -> Result<(), PlotError> {
        if pts.len() < 2 {
            return Ok(());
        }
        ink.add(root, chart, &pts);
        let style = colour.stroke_width(width);
        if stable {
            chart
                .draw_series(LineSeries::new(pts, style))
                .map_err(err)?;
        } else {
            let dash = st.px(6.0);
            chart
                .draw_series(DashedLineSeries::new(pts, dash, dash, style))
                .map_err(err)?;
        }
        Ok(())
    };
    // Steady sliding, in runs of one stability.
    for run in eq_y.chunk_by(|a, b| a.2 == b.2) {
        let pts: Vec<(f64, f64)> = run.iter().map(|p| (p.0, p.1)).collect();
        line(&mut chart, &mut ink, pts, BLUE, run[0].2)?;
    }
    // The branch, by segment and stability (a change of stability joins both runs).
    for seg in c.branch.chunk_by(|a, b| a.segment == b.segment) {
        let mut start = 0;
        while start < seg.len() {
            let stable = seg[start].stable;
            let mut end = start + 1;
            while end < seg.len() && seg[end].stable == stable {
                end += 1;
            }
            let stop = (end + 1).min(seg.len());
            let pts: Vec<(f64, f64)> = seg[start..stop]
                .iter()
                .map(|p| (p.value, br_y(p)))
                .collect();
            line(&mut chart, &mut ink, pts, ORANGE, stable)?;
            start = end;
        }
    }
    // The braking run's envelope.
    if env.len() >= 2 {
        ink.add(root, &chart, &env);
        chart
            .draw_series(LineSeries::new(env.iter().copied(), INK.stroke_width(1)))
            .map_err(err)?;
    }
    // Sweeps: up as filled triangles, down as open circles.
    if let Some(s) = &c.sweep {
        let r = st.px(4.0) as i32;
        chart
            .draw_series(
                s.up.iter()
                    .map(|p| TriangleMarker::new((p.value, sw_y(p)), r, GREEN.filled())),
            )
            .map_err(err)?;
        chart
            .draw_series(
                s.down
                    .iter()
                    .map(|p| Circle::new((p.value, sw_y(p)), r, RED.stroke_width(st.px(1.5)))),
            )
            .map_err(err)?;
    }
    // Special points, marked and named.
    let at = |v: f64| {
        c.branch
            .iter()
            .min_by(|a, b| (a.value - v).abs().total_cmp(&(b.value - v).abs()))
            .map_or(ylo, br_y)
    };
    for sp in &c.special {
        let (name, y) = match sp.kind {
            SpecialKind::Hopf => (
                "Hopf",
                eq_y.first().map_or(0.0, |_| match measure {
                    Measure::Velocity => 0.0,
                    Measure::Displacement => at(sp.value),
                }),
            ),
            SpecialKind::Fold => ("fold", at(sp.value)),
            SpecialKind::Grazing => ("grazing", at(sp.value)),
            SpecialKind::PeriodDoubling => ("period doubling", at(sp.value)),
            SpecialKind::Torus => ("torus", at(sp.value)),
        };
        if sp.kind == SpecialKind::Fold
            && c.special
                .iter()
                .any(|o| o.kind == SpecialKind::Grazing && o.value == sp.value)
        {
            continue; // named once, as "grazing fold" below
        }
        let label = if sp.kind == SpecialKind::Grazing
            && c.special
                .iter()
                .any(|o| o.kind == SpecialKind::Fold && o.value == sp.value)
        {
            "grazing fold"
        } else {
            name
        };
        chart
            .draw_series(std::iter::once(
                EmptyElement::at((sp.value, y))
                    + Circle::new((0, 0), st.px(5.0) as i32, INK.stroke_width(st.px(1.5)))
                    + Text::new(
                        label.to_owned(),
                        (st.px(7.0) as i32, -(st.px(14.0) as i32)),
                        st.font(11.0),
                    ),
            ))
            .map_err(err)?;
    }
    let plot = chart.plotting_area().get_pixel_range();
    let mut entries: Vec<(&str, RGBColor)> = vec![
        ("steady sliding (solid: stable, dashed: unstable)", BLUE),
        ("periodic orbits (solid: stable, dashed: unstable)", ORANGE),
    ];
    if env.len() >= 2 {
        entries.push(("the braking run's envelope", INK));
    }
    if c.sweep.is_some() {
        entries.push(("sweep up ▲ / down ○", GREEN));
    }
    legend_clear(root, plot, &entries, &ink, st)?;
    let points = c
        .branch
        .iter()
        .map(|p| {
            let (x, y) = chart.backend_coord(&(p.value, br_y(p)));
            (f64::from(x), f64::from(y))
        })
        .collect();
    Ok(DiagramFrame { points })
}

/// (As a figure of one run) the diagram is many orbits: the page computes it in its
/// panel, the command line with `brakevib continue`.
pub(super) fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    _r: &Results,
    st: &Style,
) -> Result<Drawn, PlotError> {
    note(
        root,
        "The steady states over a key are computed in the page's diagram panel, or by `brakevib continue`.",
        st,
    )
}

pub(super) fn summary(r: &Results) -> String {
    format!(
        "Steady states of the block on a belt over the belt speed around {:.3} km/h: steady sliding and the periodic orbits, stable solid and unstable dashed, with the Hopf point, folds and grazings marked.",
        r.scenario.initial_speed_kmh
    )
}

/// The diagram's words: what it found, for the caption and a screen reader.
pub fn diagram_summary(c: &Continuation) -> String {
    let unit = if c.unit.is_empty() {
        String::new()
    } else {
        format!(" {}", c.unit)
    };
    let label = study::scenario::KeySpec::find(c.key).map_or(c.key, |k| k.label);
    let mut o = format!("Steady states over {label} ({} orbits", c.branch.len());
    if c.frozen {
        o += ", the braked wheel held at each speed";
    }
    o += ").";
    let kind = |k: physics::cycle::HopfKind| match k {
        physics::cycle::HopfKind::Supercritical => "supercritical: a stable cycle is born",
        physics::cycle::HopfKind::Subcritical => "subcritical: an unstable cycle is born",
        physics::cycle::HopfKind::Degenerate => "degenerate to round-off",
    };
    if let Some(h) = c.hopf {
        o += &format!(
            " Steady sliding loses stability at the Hopf point {:.4}{unit} ({}; first Lyapunov coefficient {:.3e} s/m²{}).",
            h.value,
            kind(h.kind),
            h.lyapunov_coefficient,
            if c.branch.iter().any(|p| p.bristle_multiplier.is_some()) {
                ", by Kuznetsov's projection formula on (y, ẏ, z)"
            } else {
                ""
            }
        );
    } else {
        o += " No Hopf point in the range.";
    }
    let at = |k: SpecialKind| {
        c.special
            .iter()
            .filter(move |s| s.kind == k)
            .map(|s| s.value)
    };
    // LuGre's orbits carry their bristles' multiplier; their grazing is the edge of the
    // creep (physics::cycle::continuation).
    let lugre = c.branch.iter().any(|p| p.bristle_multiplier.is_some());
    for g in at(SpecialKind::Grazing).filter(|_| lugre) {
        o += &format!(
            " At {g:.4}{unit} the branch meets the edge of the bristles' creep (|v_rel| < 0.1 v_S), LuGre's smooth counterpart of a grazing: a sliding cycle whose multiplier passes 10³ there, or a creeping one that ceases."
        );
    }
    for g in at(SpecialKind::Grazing).filter(|_| !lugre) {
        let fold = at(SpecialKind::Fold).any(|f| f == g);
        o += &format!(
            " {} at {g:.4}{unit}: the orbit touches v_rel = 0{}.",
            if fold { "Grazing fold" } else { "Grazing" },
            if fold {
                " and turns back as the stick–slip orbit"
            } else {
                " and sticks beyond"
            }
        );
    }
    for f in at(SpecialKind::Fold) {
        if !at(SpecialKind::Grazing).any(|g| g == f) {
            o += &format!(" Fold of cycles at {f:.4}{unit}.");
        }
    }
    if let Some(h) = c.hysteresis {
        o += &format!(
            " Stable sliding and a stable cycle coexist from {:.4} to {:.4}{unit}: which one the block is on depends on where it comes from.",
            h.from, h.to
        );
    }
    o
}

#[cfg(test)]
mod tests {
    use super::*;
    use plotters::prelude::SVGBackend;
    use study::cycles::{continuation, Request};
    use study::scenario::{KeySpec, Scenario};

    fn diagram(measure: Measure, sweeps: usize) -> (String, DiagramFrame, Continuation) {
        let s = Scenario::preset("negative-damping").unwrap();
        let key = KeySpec::find("initial_speed_kmh").unwrap();
        let mut req = Request::default_for(&s, key, 40);
        req.sweep_runs = sweeps;
        let c = continuation(&s, &req).unwrap();
        let r = study::run(&s).unwrap();
        let env = braking_envelope(&r, measure);
        let mut svg = String::new();
        let frame = {
            let root = SVGBackend::with_string(&mut svg, (800, 400)).into_drawing_area();
            diagram_view(&root, &c, &env, measure, "test", &Style::default()).unwrap()
        };
        (svg, frame, c)
    }

    #[test]
    fn the_diagram_draws_both_branches_the_marks_and_the_stops_envelope() {
        let (svg, frame, c) = diagram(Measure::Velocity, 0);
        // The default range of the negative-damping preset holds its Hopf point and the
        // grazing fold; stable and unstable stretches are drawn solid and dashed.
        assert!(
            c.hopf.is_some() && c.hysteresis.is_some(),
            "{}",
            diagram_summary(&c)
        );
        for word in ["Hopf", "grazing fold", "the braking run", "periodic orbits"] {
            assert!(svg.contains(word), "{word} missing");
        }
        // Dashes are short polylines of their own: the unstable stretches of both
        // branches (orange #E69F00, blue #0072B2) come in many pieces, the stable ones
        // in few.
        let pieces = |colour: &str| svg.matches(&format!("stroke=\"{colour}\"")).count();
        assert!(
            pieces("#E69F00") > 20 && pieces("#0072B2") > 20,
            "{} {}",
            pieces("#E69F00"),
            pieces("#0072B2")
        );
        // Every branch point has a pixel inside the canvas, and a click on one finds it.
        assert_eq!(frame.points.len(), c.branch.len());
        for (i, p) in frame.points.iter().enumerate().step_by(7) {
            assert!(p.0 >= 0.0 && p.0 <= 800.0 && p.1 >= 0.0 && p.1 <= 400.0);
            let hit = frame.nearest(p.0 + 1.0, p.1, 4.0).unwrap();
            assert!(
                (frame.points[hit].0 - p.0).hypot(frame.points[hit].1 - p.1) <= 1.5,
                "{i}"
            );
        }
        assert_eq!(frame.nearest(-100.0, -100.0, 10.0), None);
        let words = diagram_summary(&c);
        assert!(
            words.contains("Hopf point 87.") && words.contains("coexist"),
            "{words}"
        );
    }

    #[test]
    fn the_envelope_follows_the_stop_from_its_initial_speed_down() {
        let r = study::run(&Scenario::preset("negative-damping").unwrap()).unwrap();
        let env = braking_envelope(&r, Measure::Velocity);
        assert!(env.len() > 50);
        assert!(
            env.first().unwrap().0 > 39.0 && env.last().unwrap().0 < 2.0,
            "{:?}",
            (env.first(), env.last())
        );
        assert!(env.windows(2).all(|w| w[1].0 <= w[0].0 + 1e-9));
        // A belt has no stop to draw.
        let belt = study::run(&Scenario::preset("belt-stick-slip").unwrap()).unwrap();
        assert!(braking_envelope(&belt, Measure::Velocity).is_empty());
    }
}
