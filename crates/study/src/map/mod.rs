//! Two-parameter studies: any two numeric scenario keys on a grid, each point read by a
//! metric — the frozen-speed growth rate of sliding, or the full nonlinear run's
//! vibration amplitude or share of time in stick (the stability map of the page and of
//! `brakevib map`).
//!
//! ```text
//! the paper's block (model = block):
//! growth_1_s     = max over the stop of σ(v) = max Re λ of m λ² + (c + N μ'(v)) λ + k = 0
//! amplitude_m_s  = max_t |ẏ(t) − ẏ_qs(t)|   of the full run (ẏ_qs: the quasi-static creep)
//! stick_fraction = (time in stick) / (record length)
//! the mode-coupling block (model = mode-coupling):
//! growth_1_s     = max Re λ of the 4×4 linearisation about steady sliding at t = 0
//! amplitude_m_s  = max_t |ẋ(t)|   of its nonlinear run (ẋ = 0 in steady sliding)
//! stick_fraction = (time in stick) / (run length)
//! ```

use serde::{Deserialize, Serialize};

use crate::engine::setup;
use crate::error::Error;
use crate::inputs;
use crate::scenario::{KeySpec, Kind, Material, Scenario};
use numerics::events as models;
use numerics::grid as map;

mod task;
pub use task::{MapTask, MapTaskError};

/// What a map point shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Metric {
    /// The largest frozen-speed growth rate σ over the speeds of the stop [1/s].
    Growth,
    /// The largest |ẏ − ẏ_qs| of the full nonlinear run [m/s].
    Amplitude,
    /// The share of the record spent in stick [-].
    Stick,
}

physics::choice_enum!(Metric, [Growth => "growth": "growth rate σ", Amplitude => "amplitude": "vibration amplitude", Stick => "stick": "stick fraction"]);

impl Metric {
    /// The CSV column name of the metric, with its unit.
    pub fn column(self) -> &'static str {
        match self {
            Metric::Growth => "growth_1_s",
            Metric::Amplitude => "amplitude_m_s",
            Metric::Stick => "stick_fraction",
        }
    }
}

/// One axis of a map: a numeric key and its values.
#[derive(Clone, Debug)]
pub struct Axis {
    /// The key.
    pub key: &'static KeySpec,
    /// The values, from `lo` to `hi` inclusive.
    pub values: Vec<f64>,
}

impl Axis {
    /// Parses `KEY=LO:HI:N` (N points from LO to HI inclusive, N ≥ 1); the key must be a
    /// numeric scenario key and LO, HI in its range.
    pub fn parse(text: &str) -> Result<Self, String> {
        let (k, range) = text
            .split_once('=')
            .ok_or_else(|| format!("`{text}` is not of the form KEY=LO:HI:N"))?;
        let key = KeySpec::find(k.trim()).map_err(|e| e.to_string())?;
        let what = match key.kind {
            Kind::Choice(_) => Some("a choice"),
            Kind::Text { .. } => Some("a text"),
            _ => None,
        };
        if let Some(what) = what {
            return Err(format!(
                "{} is {what}, not a number: a map axis needs a numeric key",
                key.key
            ));
        }
        let parts: Vec<&str> = range.split(':').collect();
        let [lo, hi, n] = parts.as_slice() else {
            return Err(format!("`{range}` is not of the form LO:HI:N"));
        };
        let (lo, hi) = (
            key.parse(lo).map_err(|e| e.to_string())?,
            key.parse(hi).map_err(|e| e.to_string())?,
        );
        let num = |v| match v {
            crate::scenario::Value::Real(x) => Ok(x),
            crate::scenario::Value::Count(c) => Ok(f64::from(c)),
            _ => Err(format!("{} needs numbers, not auto", key.key)),
        };
        let n: usize = n
            .trim()
            .parse()
            .ok()
            .filter(|n| (1..=1000).contains(n))
            .ok_or_else(|| format!("N = `{n}`: a whole number in 1..=1000"))?;
        Ok(Axis {
            key,
            values: map::linspace(num(lo)?, num(hi)?, n),
        })
    }
}

/// The metric at scenario `s` (module doc), for the scenario's model.
pub fn metric(s: &Scenario, m: Metric) -> Result<f64, Error> {
    let st = setup(s)?;
    if s.model == crate::scenario::ModelKind::ModeCoupling {
        let input = inputs::mode_coupling(s);
        let run = inputs::coupling_run(s, st.model.wheel, st.duration_s);
        return match m {
            Metric::Growth => input
                .steady_sliding(&run)
                .map(|st| st.growth_rate_1_s())
                .map_err(Error::from),
            Metric::Amplitude | Metric::Stick => {
                let r = physics::mode_coupling::run_response(&input, &run)?;
                Ok(if m == Metric::Stick {
                    r.stick_fraction
                } else {
                    r.col(physics::contact::CoupledColumn::Xdot)
                        .iter()
                        .fold(0.0, |a, v| a.max(v.abs()))
                })
            }
        };
    }
    match m {
        Metric::Growth => {
            let input = inputs::stability(&st.model, st.duration_s);
            physics::block::stability::stability(&input)
                .map(|r| r.max_growth_rate_1_s)
                .map_err(Error::from)
        }
        Metric::Stick => {
            // The share in stick comes from the phases alone: one sample for the whole
            // record (the steps and the events do not depend on the sampling, which
            // reads the dense output), instead of ten thousand a second.
            let model = inputs::oscillator(s, &st.model);
            let run = models::simulate(&model, st.duration_s, 1.0 / st.duration_s, &st.options)?;
            let stick: f64 = run
                .phases
                .iter()
                .filter(|p| p.kind == physics::contact::Phase::Stick)
                .map(|p| p.duration_s())
                .fold(0.0, |a, d| a + d);
            Ok(stick / run.end_time_s.max(1e-300))
        }
        Metric::Amplitude => {
            // The amplitude is reduced as the samples come: no record is written.
            let model = inputs::oscillator(s, &st.model);
            let mut amplitude = physics::block::Departure::new(&model);
            models::simulate_into(
                &model,
                st.duration_s,
                s.sample_rate_hz,
                &st.options,
                &mut amplitude,
            )?;
            Ok(amplitude.largest_m_s())
        }
    }
}

/// The page's cheap reading of the growth rate: for the block, σ_max over `speeds`
/// frozen speeds from standstill to v₀ (no ODE, no e-fold integral); for the
/// mode-coupling block, max Re λ as [`metric`] gives it.
pub fn quick_growth(s: &Scenario, speeds: usize) -> Result<f64, Error> {
    if s.model == crate::scenario::ModelKind::ModeCoupling {
        return metric(s, Metric::Growth);
    }
    let st = setup(s)?;
    let input = inputs::stability(&st.model, st.duration_s);
    let v0 = input.wheel_speed_m_s(0.0);
    Ok(map::linspace(0.0, v0, speeds.max(2))
        .into_iter()
        .map(|v| input.growth_rate_at_speed_1_s(v))
        .fold(f64::NEG_INFINITY, f64::max))
}

/// One point of a map.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct MapPoint {
    /// Value of the x key.
    pub x: f64,
    /// Value of the y key.
    pub y: f64,
    /// The metric, or `None` where the scenario does not run (the error is in `error`).
    pub value: Option<f64>,
}

/// The scenario at one grid point: `base` with the two keys set.
pub fn point_scenario(
    base: &Scenario,
    x: &Axis,
    xv: f64,
    y: &Axis,
    yv: f64,
) -> Result<Scenario, Error> {
    let mut s = base.clone();
    for (axis, v) in [(x, xv), (y, yv)] {
        let text = match axis.key.kind {
            Kind::Count { .. } => format!("{}", v.round()),
            _ => crate::scenario::fmt_num(v),
        };
        s.set(axis.key.key, &text)?;
    }
    s.validate()?;
    Ok(s)
}

/// Frozen speeds of the page's growth reading ([`quick_growth`]).
pub const QUICK_SPEEDS: usize = 24;

/// What a map cell computes: the full metric, or the page's quick growth reading.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Reading {
    /// [`metric`] of the full stage (the CLI's map, the page's background map).
    Full(Metric),
    /// [`quick_growth`] (the page's instant map).
    QuickGrowth,
}

impl Reading {
    /// The metric the reading shows.
    pub fn metric(self) -> Metric {
        match self {
            Reading::Full(m) => m,
            Reading::QuickGrowth => Metric::Growth,
        }
    }
}

/// Cell (ix, iy) of the map of `reading` over axes `x`, `y` around `base`.
pub fn map_point(
    base: &Scenario,
    x: &Axis,
    y: &Axis,
    ix: usize,
    iy: usize,
    reading: Reading,
) -> MapPoint {
    let (xv, yv) = (x.values[ix], y.values[iy]);
    let value = point_scenario(base, x, xv, y, yv)
        .and_then(|s| match reading {
            Reading::Full(m) => metric(&s, m),
            Reading::QuickGrowth => quick_growth(&s, QUICK_SPEEDS),
        })
        .ok()
        .filter(|v| v.is_finite());
    MapPoint {
        x: xv,
        y: yv,
        value,
    }
}

/// The whole map, row by row (y outer), in parallel natively; `progress(done, total)`.
pub fn run_map(
    base: &Scenario,
    x: &Axis,
    y: &Axis,
    m: Metric,
    progress: impl FnMut(usize, usize),
) -> Vec<MapPoint> {
    map::grid(
        x.values.len(),
        y.values.len(),
        |i, j| map_point(base, x, y, i, j, Reading::Full(m)),
        progress,
    )
}

/// A map as the page draws it: its axes, the metric, and the cells computed so far
/// (row-major, y outer; fewer than nx·ny while a background job runs).
#[derive(Clone, Debug)]
pub struct MapView {
    /// Across.
    pub x: Axis,
    /// Up.
    pub y: Axis,
    /// What the cells show.
    pub metric: Metric,
    /// The cells so far.
    pub points: Vec<MapPoint>,
}

impl MapView {
    /// The instant growth map over `x` × `y` around `base` (all cells).
    pub fn quick_growth(base: &Scenario, x: Axis, y: Axis) -> Self {
        let points = map::grid(
            x.values.len(),
            y.values.len(),
            |i, j| map_point(base, &x, &y, i, j, Reading::QuickGrowth),
            |_, _| {},
        );
        MapView {
            x,
            y,
            metric: Metric::Growth,
            points,
        }
    }

    /// The cell at (ix, iy), if computed.
    pub fn at(&self, ix: usize, iy: usize) -> Option<&MapPoint> {
        if ix < self.x.values.len() {
            self.points.get(iy * self.x.values.len() + ix)
        } else {
            None
        }
    }

    /// Whether every cell is computed.
    pub fn is_complete(&self) -> bool {
        self.points.len() == self.x.values.len() * self.y.values.len()
    }

    /// The cell whose values lie nearest to (`x`, `y`) — on a log axis, nearest in
    /// log — or the middle cell when there is no point.
    pub fn nearest_cell(&self, here: Option<(f64, f64)>) -> (usize, usize) {
        let nearest = |axis: &Axis, v: Option<f64>| {
            let n = axis.values.len();
            let log = axis.key.slider.scale == crate::scenario::Scale::Log
                && axis.values.iter().all(|a| *a > 0.0);
            let to = |a: f64| {
                if log {
                    a.max(f64::MIN_POSITIVE).ln()
                } else {
                    a
                }
            };
            v.filter(|v| v.is_finite())
                .and_then(|v| {
                    (0..n).min_by(|&i, &j| {
                        let (di, dj) = (
                            (to(axis.values[i]) - to(v)).abs(),
                            (to(axis.values[j]) - to(v)).abs(),
                        );
                        di.total_cmp(&dj)
                    })
                })
                .unwrap_or(n / 2)
        };
        (
            nearest(&self.x, here.map(|h| h.0)),
            nearest(&self.y, here.map(|h| h.1)),
        )
    }

    /// Cell `cell` moved by key `key` (arrow keys one cell, with `fast` eight; Home
    /// and End to the ends of the row; up is towards larger y), or `None` for a key
    /// that does not move it.
    pub fn move_cell(&self, cell: (usize, usize), key: &str, fast: bool) -> Option<(usize, usize)> {
        let (nx, ny) = (self.x.values.len(), self.y.values.len());
        if nx == 0 || ny == 0 {
            return None;
        }
        let step = if fast { 8 } else { 1 };
        let (ix, iy) = (cell.0.min(nx - 1), cell.1.min(ny - 1));
        Some(match key {
            "ArrowLeft" => (ix.saturating_sub(step), iy),
            "ArrowRight" => ((ix + step).min(nx - 1), iy),
            "ArrowDown" => (ix, iy.saturating_sub(step)),
            "ArrowUp" => (ix, (iy + step).min(ny - 1)),
            "Home" => (0, iy),
            "End" => (nx - 1, iy),
            _ => return None,
        })
    }

    /// What cell `cell` holds, in words: both keys with their units and the reading
    /// (or that it is not computed yet, or does not run).
    pub fn cell_text(&self, cell: (usize, usize)) -> String {
        let value = |axis: &Axis, i: usize| {
            let v = axis.values.get(i).copied().unwrap_or(f64::NAN);
            let v = crate::scenario::fmt_num(format!("{v:.4e}").parse().unwrap_or(v));
            let unit = if axis.key.unit.is_empty() {
                String::new()
            } else {
                format!(" {}", axis.key.unit)
            };
            format!("{} = {v}{unit}", axis.key.label)
        };
        let reading = match self.at(cell.0, cell.1) {
            None => "not computed yet".to_owned(),
            Some(MapPoint { value: None, .. }) => "does not run".to_owned(),
            Some(MapPoint { value: Some(v), .. }) => {
                let v3 = format!("{v:.3e}").parse().unwrap_or(*v);
                match self.metric {
                    Metric::Growth => format!(
                        "σ = {} 1/s, {}",
                        crate::scenario::fmt_num(v3).replace('-', "−"),
                        if *v > 0.0 {
                            "unstable"
                        } else if *v < 0.0 {
                            "stable"
                        } else {
                            "neutral (the boundary)"
                        }
                    ),
                    Metric::Amplitude => format!("amplitude {} m/s", crate::scenario::fmt_num(v3)),
                    Metric::Stick => format!("{:.1} % of the record in stick", v * 100.0),
                }
            }
        };
        format!(
            "{}, {}: {reading}",
            value(&self.x, cell.0),
            value(&self.y, cell.1)
        )
    }
}

/// The two keys of the default map of `s`'s model: keys that `s` uses, so that the
/// map changes along both (the mode-coupling map's μ where `material = constant`, its
/// two dampers where μ comes from a law).
pub fn axis_keys(s: &Scenario) -> [&'static str; 2] {
    use crate::scenario::keys::{MAP_AXES, MODE_COUPLING_LAW_MAP_AXES, MODE_COUPLING_MAP_AXES};
    match s.model {
        crate::scenario::ModelKind::ModeCoupling if s.material == Material::Constant => {
            MODE_COUPLING_MAP_AXES
        }
        crate::scenario::ModelKind::ModeCoupling => MODE_COUPLING_LAW_MAP_AXES,
        crate::scenario::ModelKind::Block => MAP_AXES,
    }
}

/// A map axis for key `name` over its slider span, `n` points; an error naming the
/// key if it is unknown or not numeric.
pub fn axis_named(name: &str, n: usize) -> Result<Axis, String> {
    let key = KeySpec::find(name).map_err(|e| e.to_string())?;
    if !is_numeric(key) {
        return Err(format!(
            "{} is a {}, not a number: a map axis needs a numeric key",
            key.key,
            if matches!(key.kind, Kind::Choice(_)) {
                "choice"
            } else {
                "text"
            }
        ));
    }
    Ok(slider_axis(key, n))
}

/// Whether `key` takes a number (a real or a count).
pub fn is_numeric(key: &KeySpec) -> bool {
    matches!(key.kind, Kind::Real { .. } | Kind::Count { .. })
}

/// The keys a map axis can take: every numeric key.
pub fn numeric_keys() -> impl Iterator<Item = &'static KeySpec> {
    crate::scenario::KEYS.iter().filter(|k| is_numeric(k))
}

/// Where scenario `s` lies on axes `x`, `y` (the two keys' values, derived ones from
/// `r` where the key is `auto`).
pub fn position(
    s: &Scenario,
    r: Option<&crate::Results>,
    x: &Axis,
    y: &Axis,
) -> Option<(f64, f64)> {
    Some((
        crate::results::shown_value(x.key, s, r)?,
        crate::results::shown_value(y.key, s, r)?,
    ))
}

/// An axis over a key's slider span (its practical range), `n` points on its scale.
pub fn slider_axis(key: &'static KeySpec, n: usize) -> Axis {
    let sl = key.slider;
    let values = match sl.scale {
        crate::scenario::Scale::Log if sl.lo > 0.0 => map::linspace(sl.lo.ln(), sl.hi.ln(), n)
            .into_iter()
            .map(f64::exp)
            .collect(),
        _ => map::linspace(sl.lo, sl.hi, n),
    };
    Axis { key, values }
}

/// The default axes of `s`'s model's stability map, `n` points each.
pub fn default_axes(s: &Scenario, n: usize) -> Option<(Axis, Axis)> {
    let [a, b] = axis_keys(s);
    Some((axis_named(a, n).ok()?, axis_named(b, n).ok()?))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_keyboard_cell_starts_at_the_scenario_moves_within_the_map_and_sets_both_keys() {
        let s = Scenario::paper_cast_iron();
        let (x, y) = default_axes(&s, 16).unwrap();
        let view = MapView::quick_growth(&s, x, y);
        let here = position(&s, None, &view.x, &view.y);
        let (ix, iy) = view.nearest_cell(here);
        // Nearest on the axis's own scale: no other value is closer to the scenario's.
        let (hx, hy) = here.unwrap();
        let gap = |a: &Axis, i: usize, v: f64| {
            let log = a.key.slider.scale == crate::scenario::Scale::Log;
            let f = |t: f64| if log { t.ln() } else { t };
            (f(a.values[i]) - f(v)).abs()
        };
        assert!((0..16).all(|i| gap(&view.x, ix, hx) <= gap(&view.x, i, hx)));
        assert!((0..16).all(|j| gap(&view.y, iy, hy) <= gap(&view.y, j, hy)));
        assert_eq!(view.nearest_cell(None), (8, 8));
        // Arrows move and stop at the edges; Shift moves eight; other keys do not move.
        assert_eq!(view.move_cell((0, 0), "ArrowLeft", false), Some((0, 0)));
        assert_eq!(view.move_cell((0, 0), "ArrowUp", false), Some((0, 1)));
        assert_eq!(view.move_cell((3, 15), "ArrowUp", true), Some((3, 15)));
        assert_eq!(view.move_cell((3, 2), "ArrowRight", true), Some((11, 2)));
        assert_eq!(view.move_cell((3, 2), "End", false), Some((15, 2)));
        assert_eq!(view.move_cell((3, 2), "Enter", false), None);
        // The cell in words: both keys with their units and the reading.
        let text = view.cell_text((ix, iy));
        assert!(
            text.contains(view.x.key.label) && text.contains(view.y.key.label),
            "{text}"
        );
        let sigma = view.at(ix, iy).unwrap().value.unwrap();
        assert!(
            text.contains(if sigma > 0.0 { "unstable" } else { "stable" }),
            "{text}"
        );
        // Setting the cell gives the scenario whose growth the cell shows.
        let set =
            point_scenario(&s, &view.x, view.x.values[3], &view.y, view.y.values[12]).unwrap();
        let again = map_point(&set, &view.x, &view.y, 3, 12, Reading::QuickGrowth);
        assert_eq!(again.value, view.at(3, 12).unwrap().value);
    }

    #[test]
    fn the_stick_reading_without_samples_is_the_chains_share_in_stick() {
        let s = Scenario::preset("negative-damping").unwrap();
        let r = crate::run(&s).unwrap();
        let share = r.response.stick_total_s / r.response.end_time_s;
        assert!(share > 0.01, "the preset sticks: {share}");
        let m = metric(&s, Metric::Stick).unwrap();
        assert!((m - share).abs() < 1e-12, "{m} vs {share}");
    }

    #[test]
    fn axes_parse_and_refuse_what_is_not_a_numeric_range() {
        let a = Axis::parse("damping_ratio=0:0.1:11").unwrap();
        assert_eq!(a.values.len(), 11);
        assert!((a.values[10] - 0.1).abs() < 1e-15);
        assert!(Axis::parse("material=0:1:2")
            .unwrap_err()
            .contains("choice"));
        assert!(Axis::parse("compensator_segments=0:1:2")
            .unwrap_err()
            .contains("a text"));
        assert!(Axis::parse("damping_ratio=0:0.1").is_err());
        assert!(Axis::parse("stifness_n_m=1:2:3")
            .unwrap_err()
            .contains("stiffness_n_m"));
        assert!(
            Axis::parse("block_mass_kg=0:1:3").is_err(),
            "0 is outside (0, 1000]"
        );
    }

    #[test]
    fn the_growth_map_changes_sign_on_c_equal_n_dmu_dv() {
        // μ at v_rel: σ > 0 exactly where c < N|μ'(0)| (the standstill slope is the
        // steepest of the Karwatzki law, so the stop's largest σ is there).
        let mut base = Scenario::paper_cast_iron();
        base.set("friction_speed", "relative").unwrap();
        let x = Axis::parse("damping_ns_m=0:1000:11").unwrap();
        let y = Axis::parse("normal_force_kn=2:18:5").unwrap();
        let pts = run_map(&base, &x, &y, Metric::Growth, |_, _| {});
        assert_eq!(pts.len(), 55);
        for p in &pts {
            let s = point_scenario(&base, &x, p.x, &y, p.y).unwrap();
            let st = setup(&s).unwrap();
            let boundary = st.model.normal_force_n * st.model.friction.dmu_dv(0.0).abs();
            let sigma = p.value.unwrap();
            if (p.x - boundary).abs() > 1.0 {
                assert_eq!(sigma > 0.0, p.x < boundary, "{p:?} boundary {boundary}");
            }
        }
    }
}
