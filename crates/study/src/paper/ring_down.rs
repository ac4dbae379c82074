//! The note on the block's start-up vibration: the ring the step of friction force
//! starts, its envelope measured from the record against the model's rate.

use super::run::with_unit;
use super::Results;
use crate::results::{Note, PhaseKind};
use crate::scenario::{FrictionSpeed, WheelMode};
use physics::block::RingDown;

/// The start-up ring-down (or growth) of `rd`, measured from the record; `ring` says
/// whether the analysed spectrum's peak is this ring, `unit` the spectrum signal's.
pub(super) fn note(r: &Results, rd: &RingDown, ring: bool, unit: &str) -> Note {
    let s = &r.scenario;
    let rs = &r.response;
    let sp = &r.spectrum;
    let belt = s.wheel_motion == WheelMode::Constant;
    let amp = sp.peaks.first().map(|p| with_unit(p.amplitude, unit));
    let at_rest = s.initial_velocity_m_s == 0.0 && s.initial_displacement_m == 0.0;
    let start = match (belt, at_rest) {
        (true, true) => {
            "The block starts at rest on the moving belt, so friction acts on it as a step at t = 0"
                .to_owned()
        }
        (false, true) => "The brake force is applied as a step at t = 0".to_owned(),
        (_, false) => format!(
            "The block starts displaced by {:.3e} m and moving at {:.3} m/s, and {} at t = 0",
            s.initial_displacement_m,
            s.initial_velocity_m_s,
            if belt {
                "friction acts on it as a step"
            } else {
                "the brake force is applied as a step"
            }
        ),
    };
    let window = rs.first_stick_s.map_or(String::new(), |t| {
        format!(", fitted before the first stick at t = {t:.4} s")
    });
    let slope = match crate::inputs::friction_speed(s) {
        FrictionSpeed::Relative => "−(c + N dμ/dv)/(2m) at the start, the friction slope included",
        FrictionSpeed::Wheel => "−ζω: with μ at the wheel speed the friction adds no damping",
    };
    let model = format!("the model's σ₀ = {:.3} 1/s ({slope})", rd.model_rate_1_s);
    let measured = format!(
        "Measured from the block-velocity record{window}: amplitude {:.3} m/s at t = 0 from the fitted envelope (largest swing {:.3} m/s), \
         envelope rate {:.3} 1/s over {} half swings",
        rd.initial_amplitude_m_s, rd.largest_swing_m_s, rd.envelope_rate_1_s, rd.swings
    );
    let fitted_s = rs.first_stick_s.unwrap_or(rs.end_time_s).min(rs.end_time_s);
    let (title, text) = match (rd.decay_time_s, rd.decay_time_model_s) {
        _ if (rd.envelope_rate_1_s * fitted_s).abs() < 0.05 => (
            "The start-up vibration holds",
            format!(
                "{start}, so the block starts vibrating at {:.2} Hz. {measured}, against {model}: over the {fitted_s:.4} s fitted the \
                 envelope changes by less than 5 % (e^{:.3}), so this record shows neither a ring-down nor a growth{}.",
                rd.frequency_hz,
                rd.envelope_rate_1_s * fitted_s,
                if rd.model_rate_1_s == 0.0 { " — as the model, with no damping, says" } else { "" }
            ),
        ),
        (Some(tau), model_tau) => (
            "The start-up ring-down",
            format!(
                "{start}, so the block starts ringing at {:.2} Hz, and the ring dies away. {measured}: decay time τ = −1/σ = {tau:.4} s, \
                 against {model}{}. {}",
                rd.frequency_hz,
                model_tau.map_or(" — it says sliding does not decay there, so the decay is the nonlinearity's".to_owned(), |t| {
                    // Reverse slips within the fit: the force flips with the slip and takes
                    // energy at every swing, as Coulomb friction does.
                    let flips = r.phases.iter().filter(|p| p.kind == PhaseKind::Slip && p.direction < 0 && p.start_s < fitted_s).count();
                    format!(
                        ", τ₀ = {t:.4} s{}",
                        if flips > 0 && tau < 0.5 * t {
                            format!(
                                "; the fit spans {flips} reverse slip{}, where the friction force flips with the slip and takes energy at every \
                                 swing as Coulomb friction does: the faster decay is theirs, not σ₀'s",
                                if flips == 1 { "" } else { "s" }
                            )
                        } else {
                            String::new()
                        }
                    )
                }),
                match (ring, amp) {
                    (true, Some(a)) => format!(
                        "The analysed spectrum's peak at {:.2} Hz is this ring-down. Its Hann window weighs the first τ by at most {:.2} (1 at \
                         mid-record), so the peak's tone-corrected amplitude ({a}) says where the block rings, not how strongly: the real swing is {:.3} m/s.",
                        rs.peak_hz.unwrap_or(0.0),
                        // The periodic Hann window at t = τ of the record T.
                        0.5 * (1.0 - (std::f64::consts::TAU * (tau / sp.record_s).min(0.5)).cos()),
                        rd.largest_swing_m_s
                    ),
                    _ => "The analysed spectrum's largest peak is not this ring-down.".to_owned(),
                }
            ),
        ),
        (None, _) => (
            "The start-up vibration grows",
            format!(
                "{start}, so the block starts vibrating at {:.2} Hz — and the vibration grows: it is no ring-down. {measured}, against {model}. {}",
                rd.frequency_hz,
                if rd.model_rate_1_s > 0.0 {
                    "Steady sliding is unstable: the falling μ–v curve takes more damping away than c gives, and feeds the vibration."
                } else {
                    "The model says steady sliding is stable at the start: the growth comes from where σ(t) turns positive later in the run, or from the nonlinearity."
                }
            ),
        ),
    };
    Note {
        id: "ring-down",
        title,
        text,
    }
}
