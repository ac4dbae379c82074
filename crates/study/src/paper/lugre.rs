//! The notes of a LuGre run: the model and what brakevib calls stick, the laboratory
//! experiments' readings, and the stability of sliding linearised with the bristles.

use super::run::negligible_rate;
use super::Results;
use crate::results::Note;
use physics::block::stability::Stability;

/// The LuGre note: the model, its stick, the bristles' bound and the experiments.
pub(super) fn note(r: &Results) -> Option<Note> {
    let l = r.lugre.as_ref()?;
    let s = &r.scenario;
    let law = crate::inputs::lugre(s);
    let n = l.normal_force_n;
    let z = r.series.get(physics::contact::BlockColumn::Bristle);
    let z_max = z.map_or(0.0, |z| z.iter().fold(0.0f64, |a, x| a.max(x.abs())));
    let bound = law.g_max() / law.sigma0_1_m;
    let p = &l.presliding;
    let b = &l.break_away;
    let (slow, fast) = match (b.points.first(), b.points.last()) {
        (Some(a), Some(z)) => (*a, *z),
        _ => return None,
    };
    let trend = if fast.force_n < slow.force_n {
        "falls with the rate: the body reaches v_S before the bristles reach μ_S/σ₀, and g(v) has already dropped (Johannes, Green and Brockley measured the same in 1973)"
    } else if fast.force_n > b.slow_limit_n {
        "rises with the rate: here the body's inertia and the bristles' damping σ₁ carry the force past F_S before the body slides at 10 v_S"
    } else {
        "rises with the rate, staying below F_S"
    };
    let within = if z_max <= bound * (1.0 + 1e-6) {
        "stayed within"
    } else {
        "reached (the record is not sound: see the resonance note)"
    };
    let loops: Vec<String> = l
        .frictional_lag
        .loops
        .iter()
        .map(|x| format!("{:.3e} N·m/s at {} rad/s", x.area_n_m_s, x.omega_rad_s))
        .collect();
    Some(Note {
        id: "lugre",
        title: "LuGre: friction with a memory",
        text: format!(
            "F = N (σ₀ z + σ₁ ż + σ₂ v_rel), ż = v_rel − σ₀ |v_rel| z / g(v_rel), with σ₀ = {:.4e} 1/m, σ₁ = {:.4e} s/m and σ₂ = {:.4e} s/m per newton of N = {:.4e} N, and g the Stribeck curve μ_C = {}, μ_S = {}, v_S = {} m/s, δ = {} (Canudas de Wit, Olsson, Åström and Lischinsky 1995). \
             The bristles give a spring of N σ₀ = {:.4e} N/m before sliding; their deflection z {within} {:.3e} m against the model's bound g_max/σ₀ = {:.3e} m. \
             LuGre has no discrete stick: brakevib calls |v_rel| < 0.1 v_S = {:.2e} m/s stick, and friction_speed and mu_static_ratio do not apply (the model reads v_rel, and its break-away is its own). \
             In the laboratory experiments at this N and m = {:.4} kg: presliding under 0.95 F_S moves the body {:.3e} m (closed form {:.3e} m) and leaves {:.3e} m when the force is removed (closed form {:.3e} m); \
             the break-away force goes from {:.4e} N at {:.3e} N/s to {:.4e} N at {:.3e} N/s — it {trend}; \
             the frictional-lag loops enclose {}.",
            law.sigma0_1_m, law.sigma1_s_m, law.sigma2_s_m, n, law.mu_coulomb, law.mu_static, law.stribeck_speed_m_s, law.exponent,
            n * law.sigma0_1_m, z_max, bound,
            0.1 * law.stribeck_speed_m_s,
            l.mass_kg, p.peak_displacement_m, p.closed_form_peak_m, p.residual_displacement_m, p.closed_form_residual_m,
            slow.force_n, slow.rate_n_s, fast.force_n, fast.rate_n_s,
            loops.join(", ")
        ),
    })
}

/// Stability of steady sliding with the bristle state in the linearisation.
pub(super) fn stability_note(r: &Results, stab: &Stability) -> Note {
    let s = &r.scenario;
    let law = crate::inputs::lugre(s);
    let b = &r.response;
    let v0 = s.initial_speed_kmh / 3.6;
    let (a, bb) = law.linearised(v0.max(1e-300));
    let n = b.normal_force_kn * 1000.0;
    // The static curve's reading at the start, for comparison.
    let c_static = b.damping_ns_m + n * (law.dg_dv(v0) + law.sigma2_s_m);
    let bristle_damping = n * law.sigma1_s_m * bb;
    let neutral = negligible_rate(stab.max_growth_rate_1_s, b.end_time_s);
    let negative = stab.max_growth_rate_1_s > 0.0 && !neutral;
    Note {
        id: "stability",
        title: "Stability of steady sliding, with the bristles",
        text: format!(
            "Linearised about steady sliding with its bristle state, the block is a cubic m λ³ + (m a + c + N σ₂ + N σ₁ b) λ² + (a (c + N σ₂) + N σ₀ b + k) λ + k a = 0, a = σ₀ v/g the bristles' rate and b = v g'/g. \
             At the start (v = {v0:.3} m/s, a = {a:.3e} 1/s) σ = {:.3} 1/s, where the steady-state curve alone would give c + N μ_ss' = {c_static:.1} N·s/m. \
             {}Along the run σ reaches {:.3e} 1/s at t = {:.4} s{}.{}",
            stab.growth_rate_start_1_s,
            // Below 10⁻¹² of the critical damping it is round-off, no negative damping.
            if bristle_damping < -1e-12 * b.critical_damping_ns_m {
                format!("Where g falls, the bristle damping adds N σ₁ b = {bristle_damping:.3e} N·s/m at the start: a falling g turns σ₁ into a negative damping of the fast bristle mode as well as of the block (Olsson et al. 1998 let σ₁ fall with speed for this reason). ")
            } else {
                String::new()
            },
            stab.max_growth_rate_1_s,
            stab.max_growth_rate_t_s,
            if negative {
                ": steady sliding is unstable there, and the run shows what becomes of it"
            } else if neutral && stab.max_growth_rate_1_s > 0.0 {
                ": positive, but over the record a vibration would grow by less than 10⁻⁶ (round-off, or g's slope vanishing far from v_S): neutral in effect"
            } else {
                ": steady sliding is stable all along"
            },
            match b.stick_count {
                n if n > 0 && !negative => format!(
                    " Yet the run sticks {n} time{} (|v_rel| < 0.1 v_S): no small vibration grew, so the start-up's finite disturbance reached a \
                     coexisting stick–slip cycle that the linearisation cannot see.",
                    if n == 1 { "" } else { "s" }
                ),
                _ => String::new(),
            }
        ),
    }
}
