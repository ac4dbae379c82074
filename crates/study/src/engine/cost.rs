//! What a run will cost, estimated before it starts, so that the page can ask before a
//! run that would block it.

use serde::Serialize;

use super::{modal_key, setup, ModalKey};
use crate::error::Error;
use crate::scenario::Scenario;
use numerics::ode;
use physics::modal;

/// What a run will cost, estimated before it starts (so that the page can ask before a
/// run that would block it).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct CostEstimate {
    /// ODE steps (accepted and rejected) expected, at most the budget [-].
    pub ode_steps: f64,
    /// Uniform samples [-].
    pub samples: f64,
    /// Beam elements [-].
    pub elements: u32,
    /// The modal results of the last run can be reused.
    pub modal_cached: bool,
    /// Estimated wall time on the reference machine (native, 2 cores) [ms].
    pub native_ms: f64,
}

/// Cost coefficients of [`Engine::estimate`], from `brakevib bench` on this project's
/// 2-core machine (README, Performance): ODE time per step [ms] …
pub const COST_MS_PER_STEP: f64 = 1.4e-4;
/// … resampling and named columns, both spectra and the spectrogram per sample [ms] …
pub const COST_MS_PER_SAMPLE: f64 = 1.6e-4;
/// … the stability stage along the stop and the notes, per run [ms] …
pub const COST_MS_FIXED: f64 = 3.0;
/// … the modal stage's fixed part (8 modes, the convergence series, the buckling load,
/// the coupled block mode and the comparison variants; 2.4 ms min at 40 elements on a
/// loaded machine) [ms] …
pub const COST_MS_MODAL: f64 = 1.5;
/// … and its part per beam element (three banded eigenproblems of 2 DOF per node:
/// modes, buckling, coupled mode; 199 ms min at 5000 elements) [ms] …
pub const COST_MS_PER_ELEMENT: f64 = 0.04;
/// … and with `compensator_model = solid` the solid's per stored matrix entry, summed
/// over the run's mesh and the coarser meshes of its convergence series
/// ([`modal::estimated_entries`]). Measured with `brakevib bench` (opt-level 2, 2 shared
/// cores), 30 × 290 mm to 6 kHz, modal stage less the beam's 4.6 ms: 8.4 ms min / 12 ms
/// median at 5 mm (2.1·10⁵ entries with the series: 14.6 ms estimated), 30 ms min /
/// 46 ms median at 3 mm (5.8·10⁵: 40.5 ms estimated) [ms].
pub const COST_MS_PER_SOLID_ENTRY: f64 = 7.0e-5;
/// Steps per period of the block's vibration that DOPRI5 takes at rtol = 10⁻⁶ (3412
/// accepted + 344 rejected over 319 periods for the paper preset: 11.8) [-].
pub const STEPS_PER_PERIOD: f64 = 11.8;

/// Estimates what [`super::Engine::run`] of `s` will cost, without running it;
/// `modal_cached` says whether the engine holds the modal stage of a key.
///
/// ```text
/// steps = min(max_steps, max(T·f_n·11.8·(10⁻⁶/rtol)^(1/5),  T·|λ|max / r_stab))
/// ms    = 1.4e-4·steps + 1.6e-4·samples + 3
///         + [1.5 + 0.04·elements + 7e-5·solid entries unless cached]
/// ```
/// with T the simulated time up to the wheel's stop, the first term the accuracy-bound
/// step count (5th order: h ∝ rtol^(1/5)) and the second the stability-bound one
/// ([`numerics::ode::stability_radius`]). It errs high for a ring-down that dies early.
pub fn estimate(
    s: &Scenario,
    modal_cached: impl Fn(&ModalKey) -> bool,
) -> Result<CostEstimate, Error> {
    let st = setup(s)?;
    let m = &st.model;
    let t = st.duration_s.min(m.wheel_stop_s());
    let eig = m.eigenvalues();
    let lambda = eig.iter().map(|(re, im)| re.hypot(*im)).fold(0.0, f64::max);
    let r = ode::stability_radius(eig[0].1.abs().atan2(eig[0].0));
    let accuracy = t * m.natural_frequency_hz() * STEPS_PER_PERIOD * (1e-6 / s.rtol).powf(0.2);
    let stability = t * lambda / r.max(1e-3);
    let ode_steps = accuracy.max(stability).min(f64::from(s.max_steps));
    let samples = (st.duration_s * s.sample_rate_hz).floor().max(1.0);
    // The mode-coupling run: ≈ 30 steps per period of its stiffest mode at rtol 1e-8
    // over min(1 s, the record), within the step budget.
    let coupling_steps = if s.model == crate::scenario::ModelKind::ModeCoupling {
        let w = ((s.mc_k1_n_m + s.mc_k2_n_m + s.mc_contact_stiffness_n_m) / s.mc_mass_kg).sqrt();
        (30.0 * st.duration_s.min(1.0) * w / std::f64::consts::TAU).min(f64::from(s.max_steps))
    } else {
        0.0
    };
    let ode_steps = ode_steps + coupling_steps;
    let key = modal_key(s);
    let modal_cached = modal_cached(&key);
    let solid_ms = key.1.as_ref().map_or(0.0, |i| {
        COST_MS_PER_SOLID_ENTRY * modal::estimated_entries(i)
    });
    let modal_ms = if modal_cached {
        0.0
    } else {
        COST_MS_MODAL + COST_MS_PER_ELEMENT * f64::from(s.elements) + solid_ms
    };
    Ok(CostEstimate {
        ode_steps,
        samples,
        elements: s.elements,
        modal_cached,
        native_ms: COST_MS_PER_STEP * ode_steps
            + COST_MS_PER_SAMPLE * samples
            + COST_MS_FIXED
            + modal_ms,
    })
}
