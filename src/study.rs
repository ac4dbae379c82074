//! Two-parameter studies: any two numeric scenario keys on a grid, each point read by a
//! metric — the frozen-speed growth rate of sliding, or the full nonlinear run's
//! vibration amplitude or share of time in stick (the stability map of the page and of
//! `brakevib map`).
//!
//! ```text
//! growth_1_s     = max over the stop of σ(v) = max Re λ of m λ² + (c + N μ'(v)) λ + k = 0
//! amplitude_m_s  = max_t |ẏ(t) − ẏ_qs(t)|   of the full run (ẏ_qs: the quasi-static creep)
//! stick_fraction = (time in stick) / (record length)
//! ```

use serde::Serialize;

use crate::chain::setup;
use crate::error::Error;
use crate::models;
use crate::scenario::{KeySpec, Kind, Scenario};
use crate::{inputs, map};

/// What a map point shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Metric {
    /// The largest frozen-speed growth rate σ over the speeds of the stop [1/s].
    Growth,
    /// The largest |ẏ − ẏ_qs| of the full nonlinear run [m/s].
    Amplitude,
    /// The share of the record spent in stick [-].
    Stick,
}

crate::choice_enum!(Metric, [Growth => "growth": "growth rate σ", Amplitude => "amplitude": "vibration amplitude", Stick => "stick": "stick fraction"]);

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

/// The metric at scenario `s`.
pub fn metric(s: &Scenario, m: Metric) -> Result<f64, Error> {
    let st = setup(s)?;
    match m {
        Metric::Growth => {
            let input = inputs::stability(s, &st.model, st.duration_s);
            crate::stability::stability(&input)
                .map(|r| r.max_growth_rate_1_s)
                .map_err(|e| Error::Study(e.to_string()))
        }
        Metric::Amplitude | Metric::Stick => {
            let run = models::simulate(
                &inputs::oscillator(s, &st.model),
                st.duration_s,
                s.sample_rate_hz,
                &st.options,
            )?;
            if m == Metric::Stick {
                let stick: f64 = run
                    .phases
                    .iter()
                    .filter(|p| p.kind == models::Phase::Stick)
                    .map(|p| p.duration_s())
                    .sum();
                return Ok(stick / run.end_time_s.max(1e-300));
            }
            let t = run.series.col("t_s");
            let v = run.series.col("ydot_m_s");
            Ok(t.iter()
                .zip(v)
                .map(|(&t, &v)| (v - st.model.quasi_static_velocity(t)).abs())
                .fold(0.0, f64::max))
        }
    }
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
        |i, j| {
            let (xv, yv) = (x.values[i], y.values[j]);
            let value = point_scenario(base, x, xv, y, yv)
                .and_then(|s| metric(&s, m))
                .ok()
                .filter(|v| v.is_finite());
            MapPoint {
                x: xv,
                y: yv,
                value,
            }
        },
        progress,
    )
}

/// The frozen-speed growth map over two keys for the page's plot: σ_max of each grid
/// point over `speeds` speeds from standstill to v₀ (cheap: no ODE, no integral),
/// `None` where a point does not set up.
pub fn growth_map(base: &Scenario, x: &Axis, y: &Axis, speeds: usize) -> Vec<MapPoint> {
    let mut out = Vec::with_capacity(x.values.len() * y.values.len());
    for &yv in &y.values {
        for &xv in &x.values {
            let value = point_scenario(base, x, xv, y, yv)
                .and_then(|s| {
                    let st = setup(&s)?;
                    let input = inputs::stability(&s, &st.model, st.duration_s);
                    let v0 = input.wheel_speed_m_s(0.0);
                    Ok(map::linspace(0.0, v0, speeds.max(2))
                        .into_iter()
                        .map(|v| input.growth_rate_at_speed_1_s(v))
                        .fold(f64::NEG_INFINITY, f64::max))
                })
                .ok();
            out.push(MapPoint {
                x: xv,
                y: yv,
                value,
            });
        }
    }
    out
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

/// The default axes of the stability map: damping ratio across, normal force up.
pub fn default_axes(n: usize) -> Option<(Axis, Axis)> {
    let x = KeySpec::find(crate::scenario::keys::MAP_AXES[0]).ok()?;
    let y = KeySpec::find(crate::scenario::keys::MAP_AXES[1]).ok()?;
    Some((slider_axis(x, n), slider_axis(y, n)))
}

#[cfg(test)]
mod tests {
    use super::*;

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
            let boundary = st.model.normal_force_n * st.model.law.dmu_dv(0.0).abs();
            let sigma = p.value.unwrap();
            if (p.x - boundary).abs() > 1.0 {
                assert_eq!(sigma > 0.0, p.x < boundary, "{p:?} boundary {boundary}");
            }
        }
    }
}
