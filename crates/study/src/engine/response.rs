//! The block's run read as the JSON's `response` and `phases`: frequencies, the
//! relative velocity's least value, the stick, the ring-down, the solver's work, and
//! the contact's invariants on every sample.

use numerics::events::{PhaseInterval, Run};

use super::cache::BlockRun;
use numerics::ode;
use numerics::spectrum::Reading;
use physics::block::{self, Block};
use physics::contact::{BlockColumn, Phase};

use crate::results::{PhaseSpan, Response};
use crate::scenario::Scenario;

pub(super) fn response(
    m: &Block,
    block: &BlockRun,
    sp: &Reading,
    s: &Scenario,
    duration: f64,
    normal_kn: f64,
    sigma0_1_s: f64,
) -> Response {
    let z = m.damping_ratio();
    let fold = |v: &[f64], f: fn(f64, f64) -> f64, init: f64| v.iter().copied().fold(init, f);
    let series = &block.series;
    let motion = &block.run;
    let (t_s, v_rel, ydot) = (
        series.col(BlockColumn::Time),
        series.col(BlockColumn::VRel),
        series.col(BlockColumn::Ydot),
    );
    let sticks: Vec<&PhaseInterval<Phase>> = motion
        .phases
        .iter()
        .filter(|p| p.kind == Phase::Stick)
        .collect();
    // From +0: an empty f64 `sum()` is −0 (and `max(0.0)` may keep it).
    let stick_total_s = sticks
        .iter()
        .map(|p| p.duration_s())
        .fold(0.0, |a, d| a + d)
        .max(0.0);
    // The first time v_rel reached zero and the block held: the first stick phase, or
    // (stop-at-stick) where the run stopped.
    let stick_time_s = sticks
        .first()
        .map(|p| p.start_s)
        .or(motion.stopped.then_some(motion.end_time_s));
    let mut min_vrel = fold(v_rel, f64::min, f64::INFINITY);
    if stick_time_s.is_some() {
        min_vrel = min_vrel.min(0.0);
    }
    let max_v = ydot.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let min_at = v_rel
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(b.1))
        .map_or(0.0, |(i, _)| t_s.get(i).copied().unwrap_or(0.0));
    let at = stick_time_s.unwrap_or(min_at);
    let qs = m.quasi_static_velocity(at);
    // The wheel's speed lost in one sample interval [m/s]: a stick that close to the stop
    // is the stop as the record sees it (with a flat law ẏ_qs = 0, and a stick 0.3 ns
    // before the stop would otherwise count as one while the wheel turns).
    let one_sample_m_s = -m.wheel.accel_m_s2(0.0) / s.sample_rate_hz;
    let sticks_while_turning =
        stick_time_s.is_some_and(|t| m.wheel_speed(t) > (2.0 * qs.abs()).max(one_sample_m_s));
    let eig = m.eigenvalues();
    let stability_h_lambda = ode::stability_radius(eig[0].1.abs().atan2(eig[0].0));
    Response {
        natural_frequency_hz: m.natural_frequency_hz(),
        damped_frequency_hz: if z < 1.0 {
            m.natural_frequency_hz() * (1.0 - z * z).sqrt()
        } else {
            0.0
        },
        damping_ratio: z,
        damping_ns_m: m.damping_ns_m,
        critical_damping_ns_m: 2.0 * (m.stiffness_n_m * m.mass_kg).sqrt(),
        normal_force_kn: normal_kn,
        // + 0: a wheel at constant speed decelerates at +0, not −0.
        deceleration_m_s2: -m.wheel.accel_m_s2(0.0) + 0.0,
        duration_s: duration,
        spectrum_signal: s.spectrum_signal,
        resolution_hz: sp.resolution_hz,
        raw_peak_hz: sp.raw_peak.freq_hz,
        raw_peak_in_first_bin: sp.raw_peak_in_first_bin,
        raw_peak_round_off: sp.raw_peak_round_off,
        peak_hz: sp.peaks.first().map(|p| p.freq_hz),
        peak_is_drift: sp.peaks.first().is_some_and(|p| p.drift),
        min_relative_velocity_m_s: if min_vrel.is_finite() { min_vrel } else { 0.0 },
        max_block_velocity_m_s: max_v,
        vibration_amplitude_m_s: m.largest_departure_from_quasi_static(t_s, ydot),
        min_relative_velocity_time_s: min_at,
        sticks: stick_time_s.is_some(),
        stick_time_s,
        wheel_stop_s: m.wheel.stop_s(),
        wheel_speed_at_first_stick_m_s: stick_time_s.map(|t| m.wheel_speed(t)),
        sticks_while_turning,
        quasi_static_velocity_m_s: qs,
        // The start-up vibration while the block slides: a stick ends what the
        // envelope of free sliding can say.
        ring_down: {
            let n = stick_time_s.map_or(t_s.len(), |t| t_s.partition_point(|&x| x < t));
            block::ring_down(&t_s[..n], &ydot[..n.min(ydot.len())], sigma0_1_s)
        },
        stability_h_lambda,
        stable_step_s: ode::stable_step(&eig),
        end_time_s: motion.end_time_s,
        steps_accepted: motion.stats.accepted,
        steps_rejected: motion.stats.rejected,
        rhs_evaluations: motion.stats.rhs_evaluations,
        exact_steps: motion.stats.exact_steps,
        exact_substeps: motion.stats.exact_substeps,
        exact_switch_s: motion.exact_switch_s,
        events_recovered: motion.events_recovered,
        invariant_violations: block.violations,
        samples: series.len(),
        stiff_since_s: motion.stats.stiff_since_s,
        stiff_switch_s: motion.stiff_switch_s,
        rodas4: motion.method == numerics::ode::Method::Rodas4,
        stick_count: sticks.len(),
        stick_total_s,
        first_stick_s: stick_time_s,
    }
}

/// The run's phases as the JSON's `phases`.
pub(super) fn phases(run: &Run<Phase, BlockColumn>) -> Vec<PhaseSpan> {
    run.phases.iter().map(PhaseSpan::of).collect()
}
