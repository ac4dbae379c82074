//! The note on the stability of steady sliding: the frozen-coefficient growth rate
//! along the run, and what the run did with it.

use super::run::negligible_rate;
use super::Results;
use crate::results::{Note, PhaseKind};
use crate::scenario::{FrictionSpeed, WheelMode};

/// ∫₀ᵗ max(σ, 0) dτ [-], the frozen-coefficient growth by `t_s` [s]: the trapezoid rule
/// over the report's σ samples (evenly spaced over the record), the last piece cut at t.
fn growth_until(stab: &physics::block::stability::Stability, t_s: f64) -> f64 {
    if stab.sigma.len() < 2 {
        return stab.max_growth_rate_1_s.max(0.0) * t_s;
    }
    stab.sigma
        .windows(2)
        .filter(|w| w[0].t_s < t_s)
        .map(|w| {
            let (a, b) = (&w[0], &w[1]);
            let end = b.t_s.min(t_s);
            let at_end = if b.t_s > a.t_s {
                a.sigma_1_s + (b.sigma_1_s - a.sigma_1_s) * (end - a.t_s) / (b.t_s - a.t_s)
            } else {
                b.sigma_1_s
            };
            0.5 * (a.sigma_1_s.max(0.0) + at_end.max(0.0)) * (end - a.t_s)
        })
        .fold(0.0, |acc, x| acc + x)
}

/// Stability of steady sliding, frozen at each speed of the run, and what the run did.
pub(super) fn stability_note(r: &Results, stab: &physics::block::stability::Stability) -> Note {
    let s = &r.scenario;
    if s.material == crate::scenario::Material::LuGre {
        return super::lugre::stability_note(r, stab);
    }
    let rs = &r.response;
    let belt = s.wheel_motion == WheelMode::Constant;
    let unstable: f64 = stab
        .unstable_intervals
        .iter()
        .map(|i| i.end_s - i.start_s)
        // From +0: an empty f64 `sum()` is −0, which prints as "-0.000".
        .fold(0.0, |a, d| a + d);
    let record_s = rs.end_time_s;
    let moving = |t: f64| rs.wheel_stop_s.is_none_or(|stop| t < stop);
    let sticks: Vec<f64> = r
        .phases
        .iter()
        .filter(|p| p.kind == PhaseKind::Stick && moving(p.start_s) && rs.sticks_while_turning)
        .map(|p| p.start_s)
        .collect();
    let (title, text) = match crate::inputs::friction_speed(s) {
        FrictionSpeed::Wheel => (
            if belt { "Stability of steady sliding on the belt" } else { "Stability of sliding along the stop" },
            format!(
                "With μ at the wheel speed the block's motion does not change μ, so the friction adds no damping: the growth rate is \
                 {} = {:.2} 1/s {}, and sliding is {} whatever the slope of μ(v). Set friction_speed = relative to let the slope act.",
                if rs.damping_ratio > 1.0 {
                    format!("σ = −ω_n (ζ − √(ζ² − 1)), the slower of the overdamped block's two real roots (ζ = {:.3})", rs.damping_ratio)
                } else {
                    "σ = −c/(2m)".to_owned()
                },
                stab.max_growth_rate_1_s,
                if belt { "at the belt speed" } else { "all along the stop" },
                if stab.max_growth_rate_1_s < 0.0 { "stable" } else { "neutral (no damping)" }
            ),
        ),
        FrictionSpeed::Relative => {
            let linear = if belt {
                format!(
                    "At the belt speed {:.3} m/s the block is m ÿ + (c + N dμ/dv) ẏ + k y = 0 about steady sliding: c + N dμ/dv = {:.1} N·s/m, \
                     σ = {:.3} 1/s, so steady sliding is {}.",
                    s.initial_speed_kmh / 3.6,
                    stab.effective_damping_start_ns_m,
                    stab.growth_rate_start_1_s,
                    if negligible_rate(stab.growth_rate_start_1_s, record_s) {
                        "neutral: over the record a vibration would grow or shrink by less than 10⁻⁶, which no run can show"
                    } else if stab.growth_rate_start_1_s > 0.0 {
                        "unstable"
                    } else {
                        "stable"
                    }
                )
            } else {
                format!(
                    "Frozen at each speed of the stop, the block is m ÿ + (c + N dμ/dv) ẏ + k y = 0: σ = {:.2} 1/s at the start, {:.2} 1/s at \
                     standstill (c + N dμ/dv = {:.1} and {:.1} N·s/m).{}",
                    stab.growth_rate_start_1_s,
                    stab.growth_rate_standstill_1_s,
                    stab.effective_damping_start_ns_m,
                    stab.effective_damping_standstill_ns_m,
                    if unstable > 0.0 && stab.e_folds < 1e-6 {
                        format!(
                            " σ is positive for {unstable:.3} s of the record, but a small vibration would grow there by e^{:.1e} in all: \
                             neutral in effect, no growth a run can show.",
                            stab.e_folds
                        )
                    } else if unstable > 0.0 {
                        format!(
                            " Sliding is unstable for {unstable:.3} s of the record, where a small vibration grows by e^{:.1} by the \
                             frozen-coefficient count — a linear figure that holds while the vibration is small and says nothing once the motion \
                             saturates in stick or reversal.",
                            stab.e_folds
                        )
                    } else if stab.max_growth_rate_1_s > 0.0 && stab.max_growth_rate_t_s > record_s {
                        format!(
                            " Sliding is stable over the record; σ's largest value, {:.1} 1/s at t = {:.4} s, lies beyond its end.",
                            stab.max_growth_rate_1_s, stab.max_growth_rate_t_s
                        )
                    } else {
                        " Sliding is stable all along the stop.".to_owned()
                    }
                )
            };
            // Growth that the record can show, read as the text above reads it: σ at the
            // belt speed, or the unstable stretches of the stop within the record.
            let grows = if belt {
                stab.growth_rate_start_1_s > 0.0 && !negligible_rate(stab.growth_rate_start_1_s, record_s)
            } else {
                unstable > 0.0 && stab.e_folds >= 1e-6
            };
            let outcome = match (sticks.first(), grows) {
                (Some(&t), false) => format!(
                    " Yet the block sticks {} times, first at t = {t:.4} s: steady sliding is {} all along, so no small vibration grew — the \
                     start-up's finite disturbance reached a coexisting stick–slip cycle that the linearisation cannot see. That verdict depends on \
                     the start: a gentler one may slide on.",
                    sticks.len(),
                    if stab.max_growth_rate_1_s > 0.0 { "neutral or stable" } else { "stable" }
                ),
                // The frozen-coefficient growth by the first stick: below one e-fold the
                // start-up, not the growth, took the block to stick.
                (Some(&t), true) if growth_until(stab, t) < 1.0 => format!(
                    " The block first stuck at t = {t:.4} s, before the growth could matter (about e^{:.2} by then by the frozen-coefficient \
                     count): the start-up took it to stick, and stick–slip goes on from there ({} stick phases).",
                    growth_until(stab, t),
                    sticks.len()
                ),
                (Some(&t), true) => format!(
                    " In the run the vibration grew until the block first stuck at t = {t:.4} s; from there stick–slip bounds it ({} stick phases).",
                    sticks.len()
                ),
                (None, true) => " In the run it did not grow to a stick.".to_owned(),
                (None, false) => String::new(),
            };
            (
                if belt { "Stability of steady sliding on the belt" } else { "Stability of sliding along the stop" },
                linear + &outcome,
            )
        }
    };
    Note {
        id: "stability",
        title,
        text,
    }
}
