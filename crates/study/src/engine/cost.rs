//! What a run will cost, estimated before it starts, so that the page can ask before a
//! run that would block it.

use serde::Serialize;

use super::cache::Cache;
use super::{modal_key, setup};
use crate::error::Error;
use crate::inputs;
use crate::scenario::{Material, Scenario};
use numerics::events::Model;
use numerics::ode::{self, LinearStep, Method};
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
    /// With LuGre: the solver is RODAS4 (the model declares itself stiff, or
    /// `integrator = stiff`).
    pub rodas4: bool,
    /// With LuGre: the laboratory experiments' share [ms] (0 when the last run's can be
    /// reused, or without LuGre).
    pub laboratory_ms: f64,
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
/// With LuGre (`brakevib bench --repeat 20`, 2026-12-20, release): RODAS4 per step on
/// its three states with the closed-form Jacobian (lugre-brake: ODE stage 15.1 ms
/// median for 15 528 steps) [ms] …
pub const COST_MS_PER_RODAS4_STEP: f64 = 1.0e-3;
/// … DOPRI5 per step on the same states (lugre-brake with `integrator = dopri5`:
/// 864 ms for 2 053 150 steps) [ms] …
pub const COST_MS_PER_LUGRE_DOPRI5_STEP: f64 = 4.2e-4;
/// … DOPRI5's accuracy-bound count with LuGre against the static law's: each
/// break-away is a bristle transient of its own (twelve random LuGre runs of 0.25 s
/// took 1.4 to 5.4 times the static count where the stability bound did not rule) [-] …
pub const LUGRE_DOPRI5_ACCURACY: f64 = 6.0;
/// … RODAS4's steps per period of the block at rtol = 10⁻⁶, the larger of the two
/// presets' (lugre-stick-slip: 1336 over 6.75 periods, 198; lugre-brake: 15 528 over
/// 319, 48.7: the bristles' transients at each break-away, not the block's period, set
/// most of them, so this errs high on a long stop) [-] …
pub const RODAS4_STEPS_PER_PERIOD: f64 = 200.0;
/// … and the laboratory experiments, run once per (law, N, m): their RODAS4 steps
/// grow with the bristles' stiffness N σ₀/m, a line in its logarithm through the two
/// presets (the views stage less the paper preset's: 7.6 ms for Table I at
/// N σ₀/m = 10⁵ 1/s², 23.5 ms at brake scale, 7.3·10⁸): this much at 10⁵ 1/s² and
/// below [ms] …
pub const COST_MS_LUGRE_LAB: f64 = 8.0;
/// … and this much more per decade of N σ₀/m above it [ms].
pub const COST_MS_LUGRE_LAB_PER_DECADE: f64 = 4.1;

/// Estimates what [`super::Engine::run`] of `s` will cost, without running it; `cache`
/// says which of the modal stage and LuGre's laboratory the engine can reuse.
///
/// ```text
/// steps = min(max_steps, max(T·f_n·11.8·(10⁻⁶/rtol)^(1/5),  T·|λ|max / r_stab))
/// ms    = 1.4e-4·steps + 1.6e-4·samples + 3
///         + [1.5 + 0.04·elements + 7e-5·solid entries unless cached]
/// LuGre, RODAS4:  steps = T·f_n·200·(10⁻⁶/rtol)^(1/4),  1.0e-3 ms a step
/// LuGre, DOPRI5:  steps = max(6 × the accuracy term, T·λ_b / 3.3),  4.2e-4 ms a step,
///                 λ_b = max(1.5 σ₀ v̄/g_min, N σ₁/m, √(N σ₀/m)), v̄ the tread's mean speed
///                 (|v_rel| swings past it while the block slips back)
///         + 8 + 4.1·log10(N σ₀/(m·10⁵ 1/s²))⁺ ms for the laboratory unless cached
/// ```
/// with T the simulated time up to the wheel's stop, the first term the accuracy-bound
/// step count (5th order: h ∝ rtol^(1/5); RODAS4's 4th: rtol^(1/4)) and the second the
/// stability-bound one ([`numerics::ode::stability_radius`]; 3.3 on the negative real
/// axis, where the bristles' relaxation lies). It errs high for a ring-down that dies
/// early.
pub(super) fn estimate(s: &Scenario, cache: &Cache) -> Result<CostEstimate, Error> {
    let st = setup(s)?;
    let m = &st.model;
    let t = st.duration_s.min(m.wheel_stop_s());
    let eig = m.eigenvalues();
    let lambda = eig.iter().map(|(re, im)| re.hypot(*im)).fold(0.0, f64::max);
    let r = ode::stability_radius(eig[0].1.abs().atan2(eig[0].0));
    let accuracy = t * m.natural_frequency_hz() * STEPS_PER_PERIOD * (1e-6 / s.rtol).powf(0.2);
    let stability = t * lambda / r.max(1e-3);
    let budget = f64::from(s.max_steps);
    let (ode_steps, ode_ms, rodas4, laboratory_ms) = if s.material == Material::LuGre {
        lugre_ode(s, m, t, accuracy, cache)
    } else {
        let steps = accuracy.max(stability).min(budget);
        (steps, COST_MS_PER_STEP * steps, false, 0.0)
    };
    let samples = (st.duration_s * s.sample_rate_hz).floor().max(1.0);
    // The mode-coupling run: ≈ 30 steps per period of its stiffest mode at rtol 1e-8
    // over min(1 s, the record), within the step budget.
    let coupling_steps = if s.model == crate::scenario::ModelKind::ModeCoupling {
        let w = ((s.mc_k1_n_m + s.mc_k2_n_m + s.mc_contact_stiffness_n_m) / s.mc_mass_kg).sqrt();
        (30.0 * st.duration_s.min(1.0) * w / std::f64::consts::TAU).min(budget)
    } else {
        0.0
    };
    let ode_steps = ode_steps + coupling_steps;
    let ode_ms = ode_ms + COST_MS_PER_STEP * coupling_steps;
    let key = modal_key(s);
    let modal_cached = cache.modal.as_ref().is_some_and(|(c, _)| *c == key);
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
        rodas4,
        laboratory_ms,
        native_ms: ode_ms + COST_MS_PER_SAMPLE * samples + COST_MS_FIXED + modal_ms + laboratory_ms,
    })
}

/// LuGre's ODE stage and laboratory (module doc of [`estimate`]): (steps, ms, RODAS4,
/// laboratory ms) for the block `m` over `t` [s], DOPRI5's accuracy-bound `accuracy`.
fn lugre_ode(
    s: &Scenario,
    m: &physics::block::Block,
    t: f64,
    accuracy: f64,
    cache: &Cache,
) -> (f64, f64, bool, f64) {
    let budget = f64::from(s.max_steps);
    let l = inputs::lugre(s);
    let opts = inputs::solver(s);
    let rodas4 = opts.method == Method::Rodas4
        || (opts.method == Method::Dopri5
            && opts.linear == LinearStep::Auto
            && inputs::oscillator(s, m).stiff());
    let (steps, ms) = if rodas4 {
        let periods = t * m.natural_frequency_hz();
        let steps = (periods * RODAS4_STEPS_PER_PERIOD * (1e-6 / s.rtol).powf(0.25)).min(budget);
        (steps, COST_MS_PER_RODAS4_STEP * steps)
    } else {
        // |v_rel| swings past the tread's speed while the block slips back: 1.5 v̄.
        let v_ref = 0.75 * (m.wheel.speed_m_s(0.0).abs() + m.wheel.speed_m_s(t).abs());
        let n = m.normal_force_n;
        let fast = (l.sigma0_1_m * v_ref.max(l.stribeck_speed_m_s) / l.mu_coulomb.min(l.mu_static))
            .max(n * l.sigma1_s_m / m.mass_kg)
            .max((n * l.sigma0_1_m / m.mass_kg).sqrt());
        let steps = (LUGRE_DOPRI5_ACCURACY * accuracy)
            .max(t * fast / 3.3)
            .min(budget);
        (steps, COST_MS_PER_LUGRE_DOPRI5_STEP * steps)
    };
    let lab = if cache.lab_cached(&l, m.normal_force_n, m.mass_kg) {
        0.0
    } else {
        let decades = (m.normal_force_n * l.sigma0_1_m / m.mass_kg / 1e5)
            .log10()
            .max(0.0);
        COST_MS_LUGRE_LAB + COST_MS_LUGRE_LAB_PER_DECADE * decades
    };
    (steps, ms, rodas4, lab)
}
