//! The mode-coupling stage: the linear analysis at the scenario's μ and the nonlinear
//! run from a small disturbance.

use crate::results::ModeCouplingReport;
use physics::mode_coupling::{CouplingRun, ModeCouplingInput};

/// Points of the mode-coupling locus over the friction slider's range.
pub const LOCUS_POINTS: usize = 200;

/// The mode-coupling analysis at the scenario's μ (at the wheel speed) and the
/// nonlinear run from a small disturbance over min(1 s, the record).
pub(super) fn mode_coupling_report(
    input: &ModeCouplingInput,
    run: &CouplingRun,
) -> ModeCouplingReport {
    let mu = run.friction.mu(run.wheel.speed_m_s(0.0));
    let span = crate::scenario::keys::friction_coefficient_slider();
    // The onset is searched over the slider's span first (its finer grid), then over
    // every μ a scenario accepts: an onset above the slider is still an onset.
    let mu_max = crate::scenario::keys::friction_coefficient_max().max(span.hi);
    let mut paradox = input.damping_paradox(span.hi);
    if paradox.mu_critical_damped.is_none() {
        paradox = input.damping_paradox(mu_max);
    }
    let response = physics::mode_coupling::run_response(input, run);
    let ok = response.as_ref().ok();
    // With μ at v_rel the law's slope is part of the linearisation.
    let steady = input.steady_sliding(run).ok();
    ModeCouplingReport {
        mu,
        stiffness_matrix_n_m: input.stiffness_matrix(mu),
        mu_critical_undamped: input.mu_critical_undamped(),
        mu_critical: paradox.mu_critical_damped,
        damping_destabilises: paradox.damping_destabilises,
        eigenvalues: steady.map_or_else(|| input.eigenvalues(mu), |st| st.eigenvalues()),
        max_growth_rate_1_s: steady
            .map_or_else(|| input.max_growth_rate_1_s(mu), |st| st.growth_rate_1_s()),
        measured_growth_rate_1_s: ok.and_then(|r| r.measured_growth_rate_1_s),
        contact_lost_s: ok.and_then(|r| r.contact_lost_s),
        first_stick_s: ok.and_then(|r| r.first_stick_s),
        stick_count: ok.map(|r| r.stick_count),
        stick_fraction: ok.map(|r| r.stick_fraction),
        separated_fraction: ok.map(|r| r.separated_fraction),
        response_error: response.as_ref().err().map(|e| e.to_string()),
        locus: input.locus(span.lo, span.hi, LOCUS_POINTS),
        response: response.ok(),
    }
}
