//! Hysteresis by brute force: a sweep of time runs over a parameter, each run starting
//! from the state the previous one ended in, as a slow change of the belt speed would
//! carry the block. An up-sweep and a down-sweep part where stable sliding and a stable
//! cycle coexist: each keeps the state it came with.
//!
//! Each run is the model driver's (the stick–slip oscillator, not the shooting), over
//! at least `periods` natural periods and long enough for 30 e-folds of steady sliding's
//! growth or decay (30/|σ|), at most 2 000 periods; what it settled on is read from its
//! last quarter.

use numerics::events::simulate;
use numerics::ode::Options;

use super::belt::{Belt, CycleError};
use crate::contact::{BlockColumn, Phase};

/// What one run of a sweep settled on.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SweepPoint {
    /// The parameter.
    pub value: f64,
    /// max |ẏ| over the run's last quarter [m/s].
    pub amplitude_m_s: f64,
    /// max y over the run's last quarter [m].
    pub peak_displacement_m: f64,
    /// The block stuck in the run's last quarter.
    pub has_stick: bool,
    /// Simulated time [s].
    pub duration_s: f64,
    /// The state the run ended in, y [m] (the next run's start).
    pub end_displacement_m: f64,
    /// The state the run ended in, ẏ [m/s].
    pub end_velocity_m_s: f64,
}

/// Longest run, in natural periods.
const MAX_PERIODS: f64 = 2000.0;

/// Runs `make(v)` for each v of `values` in order, the first from `start` (y [m], ẏ
/// [m/s]) and each next one from the previous one's last sample.
pub fn sweep(
    make: &dyn Fn(f64) -> Result<Belt, CycleError>,
    values: &[f64],
    start: (f64, f64),
    periods: f64,
) -> Result<Vec<SweepPoint>, CycleError> {
    let mut state = start;
    let mut out = Vec::with_capacity(values.len());
    for &v in values {
        let p = run_one(&make(v)?, v, state, periods)?;
        state = (p.end_displacement_m, p.end_velocity_m_s);
        out.push(p);
    }
    Ok(out)
}

/// One run of a sweep: `b` at parameter `value` from `start` (y [m], ẏ [m/s]).
pub fn run_one(
    b: &Belt,
    value: f64,
    start: (f64, f64),
    periods: f64,
) -> Result<SweepPoint, CycleError> {
    let opts = Options {
        rtol: 1e-9,
        atol: 1e-12,
        max_steps: 20_000_000,
        ..Options::default()
    };
    let period = std::f64::consts::TAU / b.omega_rad_s();
    let sigma = b.equilibrium().growth_rate_1_s.abs();
    let duration = (periods * period)
        .max(if sigma > 0.0 { 30.0 / sigma } else { 0.0 })
        .min(MAX_PERIODS * period);
    let mut o = b.oscillator();
    (o.y0_m, o.ydot0_m_s) = start;
    let run = simulate(&o, duration, 40.0 / period, &opts)?;
    let s = &run.series;
    let (t, y, yd) = (
        s.col(BlockColumn::Time),
        s.col(BlockColumn::Y),
        s.col(BlockColumn::Ydot),
    );
    let from = 0.75 * duration;
    let tail = t.iter().position(|&x| x >= from).unwrap_or(t.len());
    let amplitude = yd[tail..].iter().fold(0.0f64, |a, x| a.max(x.abs()));
    let peak = y[tail..].iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let has_stick = run
        .phases
        .iter()
        .any(|p| p.kind == Phase::Stick && p.end_s > from);
    let (end_y, end_v) = (
        y.last().copied().unwrap_or(start.0),
        yd.last().copied().unwrap_or(start.1),
    );
    Ok(SweepPoint {
        value,
        amplitude_m_s: amplitude,
        peak_displacement_m: peak,
        has_stick,
        duration_s: duration,
        end_displacement_m: end_y,
        end_velocity_m_s: end_v,
    })
}
