//! The resonance verdict's note and the mode-coupling model's.

use super::Results;
use crate::results::Note;
use physics::modal::ModeKind;
use physics::resonance::Verdict;

pub(super) fn resonance_note(r: &Results) -> Note {
    let s = &r.scenario;
    let rs = &r.response;
    let pct = |row: &physics::resonance::Row| format!("{:.3} %", row.relative_amplitude * 100.0);
    let m = s.resonance_margin_percent;
    let driven = |row: &&physics::resonance::Row| row.verdict != Verdict::NotDriven;
    let raw = r
        .resonance
        .iter()
        .filter(driven)
        .filter(|row| {
            r.excitations
                .get(row.excitation_index)
                .is_some_and(|e| e.is_raw())
        })
        .min_by(|a, b| a.margin_percent.abs().total_cmp(&b.margin_percent.abs()));
    // The table reads the one-mass block's record, whatever model the scenario shows.
    let whose = if s.model == crate::scenario::ModelKind::ModeCoupling {
        "These readings are the one-mass block's (its record and its spectrum), not the mode-coupling model's run, which has notes of its own. "
    } else {
        ""
    };
    let mut text = whose.to_owned()
        + &match raw {
        Some(w) => format!(
            "The paper's reading: its {:.4} Hz against mode {} ({}) at {:.1} Hz is {:+.1} % away — {}. ",
            w.excitation_hz, w.mode_index, w.mode_kind, w.mode_hz, w.margin_percent, w.verdict
        ),
        None if r.spectrum.raw_peak_round_off => "The paper's reading: the raw spectrum holds only round-off (the signal is constant to rounding), so it has no frequency to set against the modes. ".to_owned(),
        None => String::new(),
    };
    let closest = r
        .resonance
        .iter()
        .filter(driven)
        .filter(|row| {
            r.excitations
                .get(row.excitation_index)
                .is_some_and(|e| !e.is_raw())
        })
        .min_by(|a, b| a.margin_percent.abs().total_cmp(&b.margin_percent.abs()));
    match closest {
        Some(w) => text += &format!(
            "The measured reading: of the peaks in the analysed spectrum of the {}, the closest pair of a force and a mode it can drive is {} at {:.1} Hz ({} of the strongest peak) and mode {} ({}) at {:.1} Hz: {:+.1} % apart, {}; amplification {:.2} with the compensator's assumed damping ζ_c = {}. ",
            physics::choice::Choice::label(s.spectrum_signal),
            w.excitation, w.excitation_hz, pct(w), w.mode_index, w.mode_kind, w.mode_hz, w.margin_percent,
            match w.verdict {
                Verdict::Resonant => format!("resonant at the ±{m:.0} % margin"),
                Verdict::NearMargin => format!("outside the ±{m:.0} % margin but within twice it — near the margin, where the amplification decides rather than the rule"),
                _ => format!("clear: more than twice the ±{m:.0} % margin away"),
            },
            w.amplification, s.compensator_damping_ratio
        ),
        None => text += "The analysed spectrum shows no vibration to set against the modes. ",
    }
    let harmonics: Vec<String> = r
        .excitations
        .iter()
        .filter(|e| e.harmonic > 1)
        .map(|e| {
            format!(
                "{} at {:.1} Hz ({:.3} % of the strongest peak)",
                e.label,
                e.frequency_hz,
                e.relative_amplitude * 100.0
            )
        })
        .collect();
    let h2 = 2.0 * rs.natural_frequency_hz;
    // A measured force at 2 f_n, listed as a peak of its own (its fundamental, with fewer
    // than five periods in the record, is no excitation to be a harmonic of).
    let at_h2 = r.excitations.iter().find(|e| {
        (e.frequency_hz - h2).abs() <= physics::resonance::line_tolerance_hz(&r.spectrum, h2)
    });
    let linear = super::run::nonlinear_because(r).is_none();
    if let (true, Some(e)) = (harmonics.is_empty(), at_h2) {
        text += &format!(
            "No peak is listed as a harmonic, yet the spectrum has a force at 2 f_n = {h2:.1} Hz ({:+.1} % from the paper's own 216.5 Hz): \
             {} at {:.1} Hz, {:.3} % of the strongest peak, set against the modes above as any measured force.",
            (h2 / 216.5 - 1.0) * 100.0,
            e.label,
            e.frequency_hz,
            e.relative_amplitude * 100.0
        );
    } else if harmonics.is_empty() {
        text += &format!(
            "No harmonic stands above the spectrum's leakage floor{}: 2 f_n = {h2:.1} Hz lies {:+.1} % from the paper's own 216.5 Hz, but {} puts no force there, so that closeness is no resonance.",
            if linear { " (the run is linear and makes none)" } else { "" },
            (h2 / 216.5 - 1.0) * 100.0,
            if linear { "the model" } else { "the run" }
        );
    } else {
        text += &format!("Harmonics measured: {}.", harmonics.join("; "));
    }
    let periods = rs.natural_frequency_hz * r.spectrum.record_s;
    if periods < numerics::spectrum::DRIFT_PERIODS {
        text += &format!(
            " The record holds {periods:.1} periods of f_n = {:.1} Hz, fewer than {:.0}: too short to resolve it, so f_n is not read from the spectrum and no verdict sets it against the modes (a longer duration_s would).",
            rs.natural_frequency_hz,
            numerics::spectrum::DRIFT_PERIODS
        );
    }
    let undriven: Vec<String> = r
        .modes
        .iter()
        .filter(|m| !physics::resonance::Force::Tangential.drives(m.kind))
        .map(|m| format!("{} {} at {:.0} Hz", m.kind, m.order, m.frequency_hz))
        .collect();
    if !undriven.is_empty() {
        text += &format!(
            " Not driven, shown apart: {} — {}; {}.",
            undriven.join(", "),
            physics::resonance::Force::Tangential.reason(ModeKind::Axial),
            physics::resonance::Force::Tangential.reason(ModeKind::Torsion)
        );
    }
    if rs.invariant_violations > 0 || rs.events_recovered > 0 {
        text = format!(
            "The record is not sound — {} samples break the contact's invariants and the solver had to recover {} missed phase changes — \
             so no verdict rests on it; tighten rtol. {text}",
            rs.invariant_violations, rs.events_recovered
        );
    }
    Note {
        id: "resonance",
        title: "Resonance: two readings",
        text,
    }
}

/// What the mode-coupling model says at the scenario's μ, and what its run did.
pub(super) fn mode_coupling_note(mc: &crate::results::ModeCouplingReport, preload_n: f64) -> Note {
    let onset = match (mc.mu_critical, mc.mu_critical_undamped) {
        (Some(d), Some(u)) => format!(
            "Sliding turns unstable at μ_crit = {d:.4} with this damping; without damping the two frequencies would merge at μ* = {u:.4}{}.",
            if mc.damping_destabilises {
                " — the damping lowers the onset: unequal damping in x and y destabilises (Hoffmann & Gaul's paradox)"
            } else {
                ""
            }
        ),
        (Some(d), None) => format!(
            "Sliding turns unstable at μ_crit = {d:.4}; the undamped frequencies never merge (k₂₁ ≤ 0), so this is static divergence or damping-driven, not flutter."
        ),
        (None, Some(u)) => format!(
            "Without damping the frequencies merge at μ* = {u:.4}; with this damping sliding stays stable over the whole μ slider."
        ),
        (None, None) => "For no μ on the slider does sliding turn unstable: with this geometry (k₂₁ ≤ 0 or symmetric springs) the friction cannot couple the modes into flutter.".to_owned(),
    };
    let sliding = mc.response.as_ref().map_or(String::new(), |resp| {
        format!(
            " The eigenvalues linearise about steady sliding, where the block sits at y_s = {:.3} mm on the contact spring: there the \
             normal force is N_s = N₀ + k_c y_s = {:.0} N, not the preload N₀ = {:.0} N.",
            resp.equilibrium_y_m * 1e3,
            resp.equilibrium_normal_force_n,
            preload_n
        )
    });
    let state = if mc.max_growth_rate_1_s > 0.0 {
        format!(
            "At μ = {:.4} one mode grows at max Re λ = {:.2} 1/s",
            mc.mu, mc.max_growth_rate_1_s
        )
    } else {
        format!(
            "At μ = {:.4} every mode decays (max Re λ = {:.2} 1/s)",
            mc.mu, mc.max_growth_rate_1_s
        )
    };
    let measured = match mc.measured_growth_rate_1_s {
        Some(g) => format!("; the nonlinear run, started from a 1 µm disturbance, measures {g:.2} 1/s while the vibration is small"),
        None => String::new(),
    };
    let run = match &mc.response_error {
        Some(e) => format!(" The time run did not go: {e}."),
        None => {
            let mut parts = Vec::new();
            if let Some(t) = mc.contact_lost_s {
                parts.push(format!(
                    "the block first leaves the tread at {t:.4} s ({:.1} % of the run in flight)",
                    100.0 * mc.separated_fraction.unwrap_or(0.0)
                ));
            }
            if let (Some(t), Some(n)) = (mc.first_stick_s, mc.stick_count) {
                parts.push(format!(
                    "it first sticks at {t:.4} s ({n} stick interval(s), {:.1} % of the run)",
                    100.0 * mc.stick_fraction.unwrap_or(0.0)
                ));
            }
            if parts.is_empty() {
                " In the run the block stays in sliding contact: the linear picture holds."
                    .to_owned()
            } else {
                format!(
                    " Growth cannot go on for ever: {}. That is the limit cycle the linear analysis cannot show.",
                    parts.join("; ")
                )
            }
        }
    };
    Note {
        id: "mode-coupling",
        title: "Mode coupling: friction couples the normal and tangential modes",
        text: format!("{onset}{sliding} {state}{measured}.{run}"),
    }
}
