//! A reading over two keys (growth rate, amplitude or share in stick), the boundary σ = 0 and the scenario marked.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::kit::table::num;
use crate::kit::*;
use crate::kit::{BLUE, RED};
use study::results::Results;

/// Where a map's cells lie on the backend, so that a click can be turned back into the
/// two keys' values ([`MapFrame::value_at`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MapFrame {
    /// Plotting area in backend pixels: x from `px.0` to `px.1`, y from `py.0` (top) to
    /// `py.1` (bottom).
    pub px: (i32, i32),
    /// See `px`.
    pub py: (i32, i32),
    /// Axis-space range across (the value, or its natural log on a log axis).
    pub u: (f64, f64),
    /// Axis-space range up.
    pub w: (f64, f64),
    /// Whether each axis is logarithmic.
    pub log: (bool, bool),
}

impl MapFrame {
    /// The (x, y) values under backend pixel (`x_px`, `y_px`), or `None` outside the
    /// plotting area.
    pub fn value_at(&self, x_px: f64, y_px: f64) -> Option<(f64, f64)> {
        let fx = (x_px - f64::from(self.px.0)) / f64::from(self.px.1 - self.px.0).max(1.0);
        let fy = (f64::from(self.py.1) - y_px) / f64::from(self.py.1 - self.py.0).max(1.0);
        if !((0.0..=1.0).contains(&fx) && (0.0..=1.0).contains(&fy)) {
            return None;
        }
        let back = |f: f64, (a, b): (f64, f64), log: bool| {
            let u = a + f * (b - a);
            if log {
                u.exp()
            } else {
                u
            }
        };
        Some((back(fx, self.u, self.log.0), back(fy, self.w, self.log.1)))
    }
}

/// Axis-space coordinate of a key value (natural log on a log-scaled key).
pub(crate) fn axis_space(axis: &study::map::Axis) -> (bool, Vec<f64>) {
    let log = axis.key.slider.scale == study::scenario::Scale::Log
        && axis.values.iter().all(|v| *v > 0.0);
    let u = axis
        .values
        .iter()
        .map(|&v| if log { v.ln() } else { v })
        .collect();
    (log, u)
}

/// Cell edges in axis space: midpoints between values, half a step beyond the ends.
pub(crate) fn cell_edges(u: &[f64]) -> Vec<f64> {
    let n = u.len();
    if n == 0 {
        return Vec::new();
    }
    if n == 1 {
        let h = (u[0].abs() * 0.05).max(1e-9);
        return vec![u[0] - h, u[0] + h];
    }
    let mut e = Vec::with_capacity(n + 1);
    e.push(u[0] - 0.5 * (u[1] - u[0]));
    for k in 0..n - 1 {
        e.push(0.5 * (u[k] + u[k + 1]));
    }
    e.push(u[n - 1] + 0.5 * (u[n - 1] - u[n - 2]));
    e
}

pub(crate) fn axis_title(axis: &study::map::Axis, log: bool) -> String {
    format!(
        "{} [{}]{}",
        axis.key.label,
        unit_of(axis).unwrap_or("-"),
        if log { ", log scale" } else { "" }
    )
}

/// The unit of an axis's key, `None` for a pure number.
fn unit_of(axis: &study::map::Axis) -> Option<&'static str> {
    Some(axis.key.unit).filter(|u| !u.is_empty() && *u != "-")
}

/// The stability map of `view` (any two keys, any metric): cells coloured by the metric
/// (growth: red unstable, blue stable, the boundary σ = 0 drawn; amplitude and stick
/// fraction: from white to purple), cells not computed yet in grey, the scenario at
/// `here` marked, and the keyboard's cell `focus` (ix, iy) outlined. Returns where the
/// cells lie, for clicks.
pub fn stability_map_view<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    view: &study::map::MapView,
    here: Option<(f64, f64)>,
    focus: Option<(usize, usize)>,
    caption: &str,
    st: &Style,
) -> Result<MapFrame, PlotError> {
    use study::map::Metric;
    root.fill(&WHITE).map_err(err)?;
    let (nx, ny) = (view.x.values.len(), view.y.values.len());
    let (logx, u) = axis_space(&view.x);
    let (logy, w) = axis_space(&view.y);
    let (eu, ew) = (cell_edges(&u), cell_edges(&w));
    let (Some(&u0), Some(&u1), Some(&w0), Some(&w1)) =
        (eu.first(), eu.last(), ew.first(), ew.last())
    else {
        return Err(PlotError(
            "a map needs at least one value on each axis".into(),
        ));
    };
    let (ulo, uhi) = (u0.min(u1), u0.max(u1));
    let (wlo, whi) = (w0.min(w1), w0.max(w1));
    let fmt_axis = |log: bool| {
        move |v: &f64| {
            let x = if log { v.exp() } else { *v };
            study::scenario::fmt_num(format!("{x:.3e}").parse().unwrap_or(x))
        }
    };
    let (fx, fy) = (fmt_axis(logx), fmt_axis(logy));
    let mut chart = ChartBuilder::on(root)
        .margin(st.px(8.0))
        .caption(caption, caption_font(root, caption, 13.0, st))
        .x_label_area_size(x_area(st))
        .y_label_area_size(st.px(56.0))
        .build_cartesian_2d(ulo..uhi, wlo..whi)
        .map_err(err)?;
    let (lx, ly) = label_counts(&chart, st)?;
    chart
        .configure_mesh()
        .x_labels(lx)
        .y_labels(ly)
        .x_desc(axis_title(&view.x, logx))
        .y_desc(axis_title(&view.y, logy))
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .label_style(st.font(TICK_PT))
        .axis_desc_style(st.font(AXIS_TITLE_PT))
        .light_line_style(WHITE.mix(0.0))
        .draw()
        .map_err(err)?;
    let vmax = view
        .points
        .iter()
        .filter_map(|p| p.value)
        .map(f64::abs)
        .fold(1e-300, f64::max);
    const PURPLE: RGBColor = RGBColor(0x6a, 0x3d, 0x9a);
    let colour = |v: Option<f64>| -> RGBAColor {
        match (view.metric, v) {
            (_, None) => GREY.mix(0.25),
            (Metric::Growth, Some(v)) if v > 0.0 => {
                RED.mix(0.15 + 0.85 * (v / vmax).sqrt().min(1.0))
            }
            (Metric::Growth, Some(v)) => BLUE.mix(0.15 + 0.85 * (-v / vmax).sqrt().min(1.0)),
            (_, Some(v)) => PURPLE.mix(0.05 + 0.95 * (v.abs() / vmax).sqrt().min(1.0)),
        }
    };
    let mut cells = Vec::with_capacity(nx * ny);
    for iy in 0..ny {
        for ix in 0..nx {
            let v = view.at(ix, iy).and_then(|p| p.value);
            let pending = view.at(ix, iy).is_none();
            let c = if pending { GREY.mix(0.08) } else { colour(v) };
            cells.push(Rectangle::new(
                [(eu[ix], ew[iy]), (eu[ix + 1], ew[iy + 1])],
                c.filled(),
            ));
        }
    }
    chart.draw_series(cells).map_err(err)?;
    if view.metric == Metric::Growth {
        // The boundary σ = 0 between neighbouring cells of opposite sign.
        let val = |ix: usize, iy: usize| view.at(ix, iy).and_then(|p| p.value);
        let mut edges = Vec::new();
        for iy in 0..ny {
            for ix in 0..nx {
                let Some(a) = val(ix, iy) else { continue };
                if let Some(b) = val(ix + 1, iy) {
                    if (a > 0.0) != (b > 0.0) {
                        edges.push(vec![(eu[ix + 1], ew[iy]), (eu[ix + 1], ew[iy + 1])]);
                    }
                }
                if let Some(b) = (iy + 1 < ny).then(|| val(ix, iy + 1)).flatten() {
                    if (a > 0.0) != (b > 0.0) {
                        edges.push(vec![(eu[ix], ew[iy + 1]), (eu[ix + 1], ew[iy + 1])]);
                    }
                }
            }
        }
        chart
            .draw_series(
                edges
                    .into_iter()
                    .map(|e| PathElement::new(e, st.line(INK, 2.0))),
            )
            .map_err(err)?;
    }
    // The scenario, where it lies on the map (a point far outside would overflow the
    // backend's pixel coordinates).
    let mark = here.and_then(|(x, y)| {
        let to = |v: f64, log: bool| {
            if log {
                (v > 0.0).then(|| v.ln())
            } else {
                Some(v)
            }
        };
        let (a, b) = (to(x, logx)?, to(y, logy)?);
        ((ulo..=uhi).contains(&a) && (wlo..=whi).contains(&b)).then_some((a, b))
    });
    chart
        .draw_series(mark.map(|p| Circle::new(p, st.px(5.0), INK.filled())))
        .map_err(err)?;
    // The keyboard's cell: a dark outline on a white one, visible on any colour.
    if let Some((ix, iy)) = focus.filter(|&(ix, iy)| ix < nx && iy < ny) {
        for (c, w) in [(WHITE, 4.0), (INK, 2.0)] {
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(eu[ix], ew[iy]), (eu[ix + 1], ew[iy + 1])],
                    st.line(c, w),
                )))
                .map_err(err)?;
        }
    }
    let (rx, ry) = chart.plotting_area().get_pixel_range();
    let max_label = format!(
        "largest |{}| = {}",
        view.metric.column(),
        study::scenario::fmt_num(format!("{vmax:.3e}").parse().unwrap_or(vmax))
    );
    let entries: Vec<(&str, RGBColor)> = match view.metric {
        Metric::Growth => vec![
            ("σ > 0: unstable", RED),
            ("σ < 0: stable", BLUE),
            ("σ = 0", INK),
            ("this scenario", INK),
        ],
        _ => vec![(max_label.as_str(), PURPLE), ("this scenario", INK)],
    };
    legend(
        root,
        (rx.clone(), ry.clone()),
        &entries,
        Corner::UpperRight,
        st,
    )?;
    root.present().map_err(err)?;
    Ok(MapFrame {
        px: (rx.start, rx.end),
        py: (ry.start, ry.end),
        u: (ulo, uhi),
        w: (wlo, whi),
        log: (logx, logy),
    })
}

/// (10) The stability map of the scenario's model over its default axes (their slider
/// spans): from one run's results, the note of where a map is computed.
pub(super) fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    r: &Results,
    st: &Style,
) -> Result<Drawn, PlotError> {
    // A map is many runs: the page computes it in its map panel, the command line with
    // `brakevib map`, and both draw it with `stability_map_view`. From one run's
    // results there is only the scenario's own point.
    note(root, &summary(r), st)
}

/// Cells along each axis of the page's map.
pub const MAP_CELLS: usize = 32;

/// The caption of a map of `metric` for scenario `s`.
pub fn map_caption(s: &study::Scenario, metric: study::map::Metric) -> String {
    use study::map::Metric;
    let model = match s.model {
        study::scenario::ModelKind::Block => {
            format!("μ at the {}", study::inputs::friction_speed(s).label())
        }
        study::scenario::ModelKind::ModeCoupling => "mode-coupling block".to_owned(),
    };
    match metric {
        Metric::Growth => format!("Stability map: largest growth rate σ [1/s], {model}"),
        Metric::Amplitude => format!("Vibration amplitude [m/s] of full runs, {model}"),
        Metric::Stick => format!("Share of the record in stick, {model}"),
    }
}

/// The figure's text alternative from one run's results: what [`draw`] says (the page's
/// map panel has its own, [`map_words`]).
pub(super) fn summary(r: &Results) -> String {
    let [x, y] = study::map::axis_keys(&r.scenario);
    format!("The stability map over {x} × {y} is computed in the page's map panel, or by `brakevib map`.")
}

/// The page's map in words (its text alternative): the reading over which keys, the
/// cells computed so far, the reading's range, for the growth rate how many cells are
/// unstable and stable, and any axis the scenario `s` does not use, along which nothing
/// changes.
pub fn map_words(view: &study::map::MapView, s: &study::Scenario) -> String {
    use study::map::Metric;
    let key = |a: &study::map::Axis| {
        let unit = unit_of(a).map_or(String::new(), |u| format!(" [{u}]"));
        format!("{} ({}){unit}", a.key.label, a.key.key)
    };
    let (nx, ny) = (view.x.values.len(), view.y.values.len());
    let values: Vec<f64> = view.points.iter().filter_map(|p| p.value).collect();
    let runs_not = view.points.len() - values.len();
    let what = match view.metric {
        Metric::Growth => "Growth rate σ",
        Metric::Amplitude => "Vibration amplitude",
        Metric::Stick => "Share of the record in stick",
    };
    let mut out = format!("{what} over {} × {}", key(&view.x), key(&view.y));
    if view.is_complete() {
        out.push_str(&format!(", {nx} × {ny} cells"));
    } else {
        out.push_str(&format!(
            ", {} of {} cells so far",
            view.points.len(),
            nx * ny
        ));
    }
    let (lo, hi) = values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    if lo.is_finite() {
        let n = |v: f64| num(v).replace('-', "−");
        out.push_str(&match view.metric {
            Metric::Growth => {
                let unstable = values.iter().filter(|&&v| v > 0.0).count();
                let stable = values.iter().filter(|&&v| v < 0.0).count();
                let neutral = values.len() - unstable - stable;
                format!(
                    ": σ from {} to {} 1/s; sliding is unstable (red) in {unstable} cells and stable (blue) in {stable}{}",
                    n(lo),
                    n(hi),
                    if neutral > 0 {
                        format!(", neutral (σ = 0, blue) in {neutral}")
                    } else {
                        String::new()
                    }
                )
            }
            Metric::Amplitude => format!(
                ": {}, from {} to {} m/s",
                if s.model == study::scenario::ModelKind::ModeCoupling {
                    "the largest |ẋ| of each run"
                } else {
                    "the largest departure of ẏ from its quasi-static creep in each run"
                },
                n(lo),
                n(hi)
            ),
            Metric::Stick => format!(": from {:.1} % to {:.1} %", lo * 100.0, hi * 100.0),
        });
    }
    if runs_not > 0 {
        out.push_str(&format!("; {runs_not} cells do not run"));
    }
    out.push('.');
    for a in [&view.x, &view.y].into_iter().filter(|a| !a.key.applies(s)) {
        out.push_str(&format!(
            " {} is not used by this scenario: nothing changes along it.",
            a.key.key
        ));
    }
    out
}

/// The page's map as a table: a row per value of the y key, a column per value of the
/// x key, each cell the reading ("–" where it is not computed or does not run).
pub fn map_table(view: &study::map::MapView) -> crate::kit::table::DataTable {
    let head = |a: &study::map::Axis| {
        unit_of(a).map_or(a.key.key.to_owned(), |u| format!("{} [{u}]", a.key.key))
    };
    let mut headers = vec![format!("{} \\ {}", head(&view.y), head(&view.x))];
    headers.extend(view.x.values.iter().map(|&v| num(v)));
    let rows = (0..view.y.values.len())
        .rev()
        .map(|iy| {
            let mut row = vec![num(view.y.values[iy])];
            row.extend((0..view.x.values.len()).map(|ix| {
                view.at(ix, iy)
                    .and_then(|p| p.value)
                    .map_or("–".to_owned(), num)
            }));
            row
        })
        .collect();
    crate::kit::table::DataTable { headers, rows }
}

#[cfg(test)]
mod tests {
    use super::*;
    use study::map::{axis_keys, axis_named, MapView};

    #[test]
    fn the_map_in_words_and_as_a_table_is_the_map_shown() {
        let s = study::Scenario::preset("negative-damping").unwrap();
        let (x, y) = (
            axis_named("stiffness_n_m", 4).unwrap(),
            axis_named("mu_static_ratio", 3).unwrap(),
        );
        let full = MapView::quick_growth(&s, x, y);
        let words = map_words(&full, &s);
        assert!(
            words.starts_with("Growth rate σ over Stiffness k (stiffness_n_m) [N/m] × Static friction ratio μ_s/μ(0) (mu_static_ratio), 4 × 3 cells: σ from "),
            "{words}"
        );
        let values: Vec<f64> = full.points.iter().filter_map(|p| p.value).collect();
        let unstable = values.iter().filter(|&&v| v > 0.0).count();
        let stable = values.iter().filter(|&&v| v < 0.0).count();
        assert_eq!(unstable + stable, 12);
        assert!(
            words.contains(&format!(
                "unstable (red) in {unstable} cells and stable (blue) in {stable}."
            )),
            "{words}"
        );
        // The table: a header row of the x values, a row per y value from the top.
        let t = map_table(&full);
        assert_eq!(t.headers.len(), 5);
        assert_eq!(t.headers[0], "mu_static_ratio \\ stiffness_n_m [N/m]");
        assert_eq!(t.rows.len(), 3);
        assert_eq!(t.rows[0][0], num(*full.y.values.last().unwrap()));
        assert_eq!(t.rows[2][1], num(full.at(0, 0).unwrap().value.unwrap()));
        // Half computed: the cells so far, and "–" for the rest.
        let half = MapView {
            points: full.points[..5].to_vec(),
            ..full.clone()
        };
        assert!(map_words(&half, &s).contains(", 5 of 12 cells so far: σ from "));
        assert_eq!(map_table(&half).rows[0][4], "–");
        // A key the scenario does not use is named: nothing changes along it.
        let mu = axis_named("mu_constant", 3).unwrap();
        let flat = MapView::quick_growth(&s, mu, full.y.clone());
        assert!(
            map_words(&flat, &s)
                .ends_with(" mu_constant is not used by this scenario: nothing changes along it."),
            "{}",
            map_words(&flat, &s)
        );
    }

    #[test]
    fn the_default_mode_coupling_map_moves_keys_the_scenario_uses() {
        // From the paper's block, the mode-coupling view keeps the cast-iron law: μ comes
        // from it, and mu_constant does nothing, so the map takes the two dampers.
        let mut s = study::Scenario::paper_cast_iron();
        s.model = study::scenario::ModelKind::ModeCoupling;
        assert_eq!(axis_keys(&s), ["mc_damping_x_ns_m", "mc_damping_y_ns_m"]);
        let mc = study::Scenario::mode_coupling();
        assert_eq!(axis_keys(&mc), ["mu_constant", "mc_damping_y_ns_m"]);
        for s in [s, mc] {
            for k in axis_keys(&s) {
                assert!(
                    study::scenario::KeySpec::find(k).unwrap().applies(&s),
                    "{k}"
                );
            }
        }
    }
}
