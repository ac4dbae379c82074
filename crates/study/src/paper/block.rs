//! The notes on the block's record: the raw peak, the block's frequency, the start-up
//! vibration, negative damping and stability, stick and slip, the stopping, and what
//! is assumed.

use super::run::{nonlinear_because, reversals, sticks_while_moving, surface, with_unit};
use super::{kmh, Results};
use crate::results::Note;
use crate::scenario::{Choice, Damping, FrictionSpeed, SpectrumSignal, WheelMode};

pub(super) fn signal_name(s: SpectrumSignal) -> &'static str {
    s.label()
}

/// The spectrum's signal as recorded, and its unit.
fn signal_series(r: &Results) -> (&[f64], &'static str) {
    let signal = r.scenario.spectrum_signal;
    (r.series.col(signal.column()), signal.unit())
}

/// The analysed peak is the block's start-up ring-down: a peak within 2 % of the damped
/// frequency while the velocity record shows a decaying ring.
pub(super) fn peak_is_ring_down(r: &Results) -> bool {
    let rs = &r.response;
    // Only a vibration that dies away is a ring-down: no stick while the wheel turns
    // (a stick at the stop ends the record's ring, not its decay), and sliding stable.
    let decays = (rs.stick_count == 0 || !rs.sticks_while_turning)
        && r.stability
            .as_ref()
            .is_none_or(|st| st.max_growth_rate_1_s < 0.0);
    match (rs.peak_hz, rs.ring_down) {
        (Some(f), Some(rd)) => {
            decays
                && rs.damped_frequency_hz > 0.0
                && (f / rs.damped_frequency_hz - 1.0).abs() < 0.02
                && rd.decay_time_s.is_some()
        }
        _ => false,
    }
}

/// The block's notes with the current numbers, in the order of the chain.
pub(super) fn notes(r: &Results) -> Vec<Note> {
    let s = &r.scenario;
    let rs = &r.response;
    let sp = &r.spectrum;
    let fr = &r.friction;
    let mut notes = Vec::new();
    let belt = s.wheel_motion == WheelMode::Constant;
    let ring = peak_is_ring_down(r);
    let ring_words = if ring {
        " — the block's start-up ring-down (see \"The start-up ring-down\")"
    } else {
        ""
    };

    let near = |a: f64, b: f64| (a - b).abs() <= 2.0 * sp.resolution_hz;
    let sticks_turning = if rs.sticks_while_turning {
        rs.stick_count
    } else {
        0
    };
    let analysed = match sp.peaks.first() {
        None => "finds no peak above 2/T".to_owned(),
        Some(p) if p.drift => {
            let times = |n: usize| format!("{n} time{}", if n == 1 { "" } else { "s" });
            let what = if near(p.freq_hz, rs.natural_frequency_hz) {
                format!(
                    "near the block's own frequency (f_n = {:.2} Hz), a record too short to resolve it as a line",
                    rs.natural_frequency_hz
                )
            } else if belt {
                format!(
                    "too few to read as a line; on a belt nothing drifts with a braking, so it is a slow motion of the block's own{}",
                    if sticks_turning > 0 {
                        format!(": it sticks {} in the record, and a stick–slip cycle this slow would have its fundamental here", times(sticks_turning))
                    } else {
                        String::new()
                    }
                )
            } else if sticks_turning > 0 {
                format!(
                    "the slow drift of the braking, or a stick–slip cycle that slow (the block sticks {} in the record)",
                    times(sticks_turning)
                )
            } else {
                "the slow drift of the braking, not a vibration".to_owned()
            };
            format!(
                "peaks at {:.2} Hz, only {:.1} periods in the record: {what}{}",
                p.freq_hz,
                p.periods_in_record,
                sp.peaks
                    .iter()
                    .find(|q| !q.drift)
                    .map_or(String::new(), |q| format!(
                        " (the largest peak with five periods or more is at {:.2} Hz)",
                        q.freq_hz
                    ))
            )
        }
        Some(p) => format!("peaks at {:.2} Hz{ring_words}", p.freq_hz),
    };
    let (sig, unit) = signal_series(r);
    let (first, last) = (
        sig.first().copied().unwrap_or(0.0),
        sig.last().copied().unwrap_or(0.0),
    );
    let name = signal_name(s.spectrum_signal);
    if sp.raw_peak_round_off {
        let (lo, hi) = sig
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        let level = lo.abs().max(hi.abs());
        notes.push(Note {
            id: "raw-peak",
            title: "The raw spectrum holds only round-off",
            text: format!(
                "The {name} is constant to rounding over the record: it stays at {} ({}), \
                 so its raw FFT has nothing above DC but round-off. Its largest bin there, at {:.4} Hz (bin {}), holds {} — \
                 {:.0e} of the level: the transform's own rounding. That bin is no frequency: the paper's reading \
                 has nothing to read here, and neither has the analysed spectrum, which {analysed}.",
                with_unit(first, unit),
                if hi == lo {
                    "every sample the same".to_owned()
                } else {
                    format!("its samples differ by at most {:.1e} {unit}", hi - lo)
                },
                sp.raw_peak.freq_hz,
                sp.raw_peak.bin,
                with_unit(sp.raw_peak.amplitude, unit),
                sp.raw_peak.amplitude / level.max(f64::MIN_POSITIVE),
            ),
        });
    } else {
        notes.push(Note {
            id: "raw-peak",
            // The paper's 0.353 Hz is its braking record's bin 1: on a belt, or where the raw
            // peak lies elsewhere, the title does not speak of it.
            title: match (sp.raw_peak_in_first_bin, s.wheel_motion) {
                (true, WheelMode::Braking) => "Why the paper's 0.353 Hz is 1/T",
                (true, _) => "Why the raw spectrum peaks at 1/T",
                (false, _) => "The raw spectrum's peak and the analysed one",
            },
            text: if sp.raw_peak_in_first_bin {
                format!(
                    "The raw FFT of the {name} (no detrend, no window) over T = {:.4} s has its largest bin at bin 1, f = 1/T = {:.4} Hz. \
                     Over the record the {name} goes from {} to {}; a trend of that size puts its energy into the lowest bins, \
                     so a peak in bin 1 says how long the record was, not how the block vibrates. \
                     Detrended and Hann-windowed, the same signal {analysed}.",
                    sp.record_s, sp.raw_peak.freq_hz, with_unit(first, unit), with_unit(last, unit)
                )
            } else {
                format!(
                    "The raw FFT of the {name} peaks at {:.4} Hz (bin {}); the resolution is 1/T = {:.4} Hz. The analysed spectrum {analysed}.",
                    sp.raw_peak.freq_hz, sp.raw_peak.bin, sp.resolution_hz
                )
            },
        });
    }
    let overdamped = rs.damping_ratio >= 1.0;
    let step = if belt {
        "the step of friction force when the block, at rest, meets the moving belt"
    } else {
        "the step of friction force at the start of braking"
    };
    notes.push(Note {
        id: "block-frequency",
        title: "The block's own frequency",
        text: format!(
            "√(k/m)/2π = √({:.4e} N/m / {:.4} kg)/2π = {:.2} Hz ({}){}. {}",
            r.compensator.block_model.stiffness_n_m, r.compensator.block_model.mass_kg, rs.natural_frequency_hz,
            if overdamped {
                format!("overdamped, ζ = {:.3} ≥ 1: no damped frequency", rs.damping_ratio)
            } else {
                format!("damped: {:.2} Hz", rs.damped_frequency_hz)
            },
            if s.mount == physics::modal::Mount::RodTip {
                ", the coupled mode's modal stiffness and mass with the block at the rod's tip"
            } else {
                ""
            },
            match nonlinear_because(r) {
                None if overdamped => format!(
                    "With μ at the wheel speed and one slip direction throughout, Eq. (8) is linear, and with ζ ≥ 1 the block does not vibrate: \
                     after {step} it creeps to its deflection without ringing, and makes no harmonics. A peak in its spectrum is the \
                     record's trend and its leakage, not a frequency of the block's{}.",
                    if belt { "" } else { " (the force here is a slow ramp)" }
                ),
                None => format!(
                    "With μ at the wheel speed and one slip direction throughout, Eq. (8) is linear: the block vibrates at this frequency alone, \
                     excited by {step}, and makes no harmonics — a linear oscillator responds only at its own frequency and at the frequencies \
                     of its force{}. Twice or three times f_n is not an excitation of this run.",
                    if belt { ", here constant" } else { ", here a slow ramp" }
                ),
                Some(why) => format!(
                    "This run is nonlinear — {why}: harmonics of the vibration are possible, and the resonance table lists those that stand \
                     clearly above the spectrum's leakage floor."
                ),
            }
        ),
    });
    if let Some(rd) = rs.ring_down {
        notes.push(super::ring_down::note(r, &rd, ring, unit));
    }
    let c = rs.damping_ns_m;
    notes.push(Note {
        id: "negative-damping",
        title: "When a falling μ–v curve acts as negative damping",
        text: match crate::inputs::friction_speed(s) {
            FrictionSpeed::Wheel => format!(
                "μ is evaluated at the wheel speed (the paper's §5.1): the block's motion does not change μ, so in slip the equation is a \
                 linear oscillator under a {} force and the friction law feeds no vibration{}. With μ at the relative speed, the slope would add \
                 N dμ/dv to the damping, that is, take away −N dμ/dv = {:.0} N·s/m at {} km/h and {:.0} N·s/m at standstill (positive where μ \
                 falls with speed), against c = {c:.1} N·s/m.",
                if belt { "constant" } else { "slowly rising" },
                nonlinear_because(r).map_or(String::new(), |why| format!(
                    " (the run is still nonlinear: {why}, switches the linear equation does not have)"
                )),
                fr.negative_damping_start_ns_m, kmh(s.initial_speed_kmh), fr.negative_damping_standstill_ns_m
            ),
            FrictionSpeed::Relative => format!(
                "μ is evaluated at v_rel: linearised, the friction adds N dμ/dv to the damping (a falling μ takes damping away). Effective damping \
                 c + N dμ/dv = {:.1} N·s/m at {} km/h and {:.1} N·s/m at standstill (c = {c:.1} N·s/m). Where it is negative, steady sliding is \
                 unstable and the vibration grows.{}",
                c - fr.negative_damping_start_ns_m, kmh(s.initial_speed_kmh), c - fr.negative_damping_standstill_ns_m,
                // Both ends positive can hide a negative middle (a Stribeck law with δ > 1
                // has dμ/dv = 0 at either end).
                match r.stability.as_ref() {
                    Some(st) if st.max_growth_rate_1_s > 0.0
                        && !super::run::negligible_rate(st.max_growth_rate_1_s, rs.end_time_s)
                        && c - fr.negative_damping_start_ns_m > 0.0
                        && c - fr.negative_damping_standstill_ns_m > 0.0 =>
                        format!(
                            " Both ends are positive, but in between {}: σ reaches {:.1} 1/s at t = {:.4} s (the stability note).",
                            // LuGre's σ is its bristles' cubic's, not this static reading's.
                            if s.material == crate::scenario::Material::LuGre {
                                "the linearisation with the bristles finds sliding unstable"
                            } else {
                                "it is negative"
                            },
                            st.max_growth_rate_1_s, st.max_growth_rate_t_s
                        ),
                    _ => String::new(),
                }
            ),
        },
    });
    if let Some(stab) = r.stability.as_ref() {
        notes.push(super::stability::stability_note(r, stab));
    }
    let ms = |dt: f64| format!("{:.2} ms", dt * 1e3);
    let qs = format!("{:.2} mm/s", rs.quasi_static_velocity_m_s * 1e3);
    let stop_words = |t: f64| match rs.wheel_stop_s {
        Some(stop) => format!("{} before the wheel stops (t = {stop:.5} s)", ms(stop - t)),
        None => "the belt moving at constant speed".to_owned(),
    };
    let stick_slip = s.contact == crate::scenario::ContactMode::StickSlip;
    notes.push(Note {
        id: "stick",
        title: if belt { "Sliding and sticking on the belt" } else { "Sliding, sticking, and the wheel's stop" },
        text: match rs.stick_time_s {
            Some(t) if rs.sticks_while_turning && stick_slip => format!(
                "Stick–slip: v_rel first reached zero at t = {t:.5} s while the {} moved at {:.3} m/s, and the contact could carry the force (static μ_s = {:.3} × μ(0)), so the block stuck. It sticks {}, {:.4} s in all ({:.1} % of the record). In stick the friction force is the contact's reaction, not μN.",
                surface(r), rs.wheel_speed_at_first_stick_m_s.unwrap_or(0.0), s.mu_static_ratio,
                match (sticks_while_moving(r), rs.stick_count) {
                    (m, n) if m == n => format!("{n} time{}", if n == 1 { "" } else { "s" }),
                    (m, n) => format!(
                        "{m} time{} while the wheel turns and {} on the stopped wheel",
                        if m == 1 { "" } else { "s" },
                        n - m.min(n)
                    ),
                },
                rs.stick_total_s,
                100.0 * rs.stick_total_s / rs.end_time_s.max(1e-12)
            ),
            Some(t) if rs.sticks_while_turning => format!(
                "v_rel reached zero at t = {t:.5} s while the {surf} still moved at {:.3} m/s (the block's quasi-static velocity there: {qs}): \
                 the vibration brought the block to the {surf}'s speed, and it would stick. With contact = stop-at-stick (the paper's model, no stick \
                 phase) brakevib ends the run there instead of carrying on with a reversed friction force.",
                rs.wheel_speed_at_first_stick_m_s.unwrap_or(0.0), surf = surface(r)
            ),
            Some(t) => format!(
                "v_rel reached zero at t = {t:.5} s, {}, when the wheel's speed fell to the block's quasi-static velocity of {qs}: that is \
                 the end of the stop, not a stick while the wheel turns.{}",
                stop_words(t),
                if stick_slip { " The block then rests on the stopped wheel." } else { " The run ends there." }
            ),
            None => match rs.wheel_stop_s {
                _ if rs.min_relative_velocity_m_s < 0.0 => format!(
                    "The block never sticks, but it does not slide one way: v_rel changes sign as the slip reverses ({} reverse slip{}), \
                     down to {:.2} mm/s at t = {:.5} s, and never rests at zero.",
                    reversals(r),
                    if reversals(r) == 1 { "" } else { "s" },
                    rs.min_relative_velocity_m_s * 1e3, rs.min_relative_velocity_time_s
                ),
                Some(stop) if stop > rs.end_time_s => format!(
                    "The block slides throughout the record: v_rel stays above {:.2} mm/s (its least, at t = {:.5} s), {} before the wheel stops at \
                     t = {stop:.5} s, after the record's end. Near the wheel's stop v_rel reaches zero when the wheel's speed falls to the block's \
                     quasi-static velocity ({qs} here): that would be the end of the stop, not a stick.",
                    rs.min_relative_velocity_m_s * 1e3, rs.min_relative_velocity_time_s, ms(stop - rs.min_relative_velocity_time_s)
                ),
                _ => format!(
                    "The block slides throughout the record: v_rel stays above {:.2} mm/s (its least, at t = {:.5} s).",
                    rs.min_relative_velocity_m_s * 1e3, rs.min_relative_velocity_time_s
                ),
            },
        },
    });
    let st = &r.stopping;
    // A belt does not stop: the train's stopping says nothing of its run.
    if !belt {
        notes.push(Note {
        id: "stopping",
        title: "Two readings of the stopping",
        text: format!(
            "Table 4 takes the deceleration as braking efficiency × g = {:.3} m/s² ({:.2} s, {:.2} m). The brake force of Table 3 gives \
             {} × {} × {:.2} kN / {:.0} kg = {:.3} m/s² ({:.2} s, {:.1} m). Adhesion limit {:.2} g = {:.2} m/s²: {}.",
            st.paper.deceleration_m_s2, st.paper.braking_time_s, st.paper.stopping_distance_m,
            s.blocks, s.mu_design, r.brake.block_force_actual_kn, s.vehicle_mass_kg,
            st.brake_force.deceleration_m_s2, st.brake_force.braking_time_s, st.brake_force.stopping_distance_m,
            s.adhesion_limit, st.adhesion_limit_m_s2,
            match (st.paper.exceeds_adhesion, st.brake_force.exceeds_adhesion) {
                (true, true) => "both readings exceed it",
                (true, false) => "the paper's reading exceeds it, the brake-force reading does not",
                (false, true) => "the brake-force reading exceeds it",
                (false, false) => "neither exceeds it",
            }
        ),
    });
    }
    if let Damping::Ratio(_) = s.damping {
        notes.push(Note {
            id: "damping-assumed",
            title: "Damping is an assumption",
            text: format!(
                "The paper gives no damping for the block. brakevib uses ζ = {:.3} (c = {c:.1} N·s/m); the default 0.02 is an assumption.",
                rs.damping_ratio
            ),
        });
    }
    if let Some(t) = rs.exact_switch_s {
        notes.push(Note {
            id: "exact-gave-way",
            title: "The exact step gave way to DOPRI5",
            text: format!(
                "integrator = auto takes the exact propagator where the block rings far above the sample rate (f_n = {:.0} Hz at f_s = {:.0} Hz), as it is then the cheaper. Here each slip restarts the ring, and an output interval needs many sub-steps to follow it: by t = {t:.4} s they had used the budget of {} steps, so the run was done again with DOPRI5 in every phase: {} steps ({} rejected). Set integrator = dopri5 to take it at once.",
                rs.natural_frequency_hz,
                s.sample_rate_hz,
                s.max_steps,
                rs.steps_accepted + rs.steps_rejected,
                rs.steps_rejected
            ),
        });
    }
    if let Some(t) = rs.stiff_switch_s {
        notes.push(Note {
            id: "stiff",
            title: "The solver was held by stability: RODAS4 took over",
            text: format!(
                "DOPRI5's step was held at its stability limit (the mount's ω·h ≤ about 3.3) and it had used the budget of {} steps by t = {t:.4} s, so integrator = auto did the run again with RODAS4, an L-stable Rosenbrock method whose step only the accuracy limits: {} steps ({} rejected). The record is RODAS4's; set integrator = stiff to take it at once, or dopri5 to see DOPRI5 fail.",
                s.max_steps,
                rs.steps_accepted + rs.steps_rejected,
                rs.steps_rejected
            ),
        });
    } else if let Some(t) = rs.stiff_since_s {
        let h = rs
            .stable_step_s
            .map_or("no limit".to_owned(), |h| format!("h ≤ {h:.3e} s"));
        notes.push(Note {
            id: "stiff",
            title: "The solver is held by stability",
            text: format!(
                "From t = {t:.4} s the vibration has died down but DOPRI5's step stays at its stability limit: the problem is stiff there. Along the direction of the block's eigenvalues the method is stable for h·|λ| ≤ {:.2} (with |λ| = ω = {:.0} 1/s: {h}). The result is still accurate; it costs {} steps. A very stiff mount over a long record can exhaust the step budget: integrator = stiff takes RODAS4 there, an L-stable method whose step only the accuracy limits.",
                rs.stability_h_lambda,
                rs.natural_frequency_hz * std::f64::consts::TAU,
                rs.steps_accepted + rs.steps_rejected
            ),
        });
    }
    if rs.exact_steps > 0 {
        let rest = if rs.steps_accepted > 0 {
            format!(
                ", and {} {} steps in the phases that are not linear",
                if s.integrator == crate::scenario::Integrator::Stiff {
                    "RODAS4"
                } else {
                    "DOPRI5"
                },
                rs.steps_accepted + rs.steps_rejected
            )
        } else {
            String::new()
        };
        notes.push(Note {
            id: "solver",
            title: "How the block's equation was solved",
            text: format!(
                "Where Eq. (8) is linear — sliding with μ at the wheel speed (or a μ that does not depend on speed), and sticking — the driver advanced it with the exact propagator of m ÿ + c ẏ + k y = F(t): {} steps{}{rest}. The record there is the exact solution of the equation with F(t) replaced by cubics that follow it to 1 % of a DOPRI5 step's error, so it does not carry DOPRI5's error of about rtol = {:.0e}. Set integrator = dopri5 to compare.",
                rs.exact_steps,
                if rs.exact_substeps > 0 {
                    format!(
                        " and {} sub-steps where an output interval needed more than one (the step budget max_steps = {} counts these)",
                        rs.exact_substeps, s.max_steps
                    )
                } else {
                    String::new()
                },
                s.rtol
            ),
        });
    } else if rs.rodas4 {
        let why = if s.integrator == crate::scenario::Integrator::Auto
            && rs.stiff_switch_s.is_none()
        {
            " The model declared itself stiff (LuGre's bristles are far faster than the block), so integrator = auto took it at once."
        } else {
            ""
        };
        notes.push(Note {
            id: "solver",
            title: "How the block's equation was solved",
            text: format!(
                "RODAS4, an L-stable Rosenbrock method of order 4 (Hairer and Wanner), took {} steps ({} rejected).{why} Its step is set by the accuracy alone, where DOPRI5's is held by its stability limit once {} times h passes about 3.3; {}. Set integrator = dopri5 to compare.",
                rs.steps_accepted + rs.steps_rejected,
                rs.steps_rejected,
                if s.material == crate::scenario::Material::LuGre {
                    "the bristles' fastest rate (σ₀ v/g, N σ₁/m or √(N σ₀/m))"
                } else {
                    "the mount's ω"
                },
                if s.material == crate::scenario::Material::LuGre {
                    "with soft bristles DOPRI5 is the cheaper"
                } else {
                    "on a mount that is not stiff DOPRI5 is the cheaper"
                }
            ),
        });
    }
    if let Some(n) = table_note(r) {
        notes.push(n);
    }
    if let Some(n) = super::lugre::note(r) {
        notes.push(n);
    }
    let nyquist = s.sample_rate_hz / 2.0;
    if rs.natural_frequency_hz > nyquist {
        notes.push(Note {
            id: "nyquist",
            title: "Sample rate too low",
            text: format!(
                "The block's {:.1} Hz is above the Nyquist frequency f_s/2 = {nyquist:.1} Hz: the spectrum cannot show it. Raise sample_rate_hz.",
                rs.natural_frequency_hz
            ),
        });
    }
    notes
}

/// What a measured μ table does between and beyond its points, and whether the run's
/// speeds left it.
fn table_note(r: &Results) -> Option<Note> {
    let s = &r.scenario;
    if s.material != crate::scenario::Material::Table {
        return None;
    }
    let t = &s.mu_table;
    let column = match crate::inputs::friction_speed(s) {
        FrictionSpeed::Wheel => physics::contact::BlockColumn::VWheel,
        FrictionSpeed::Relative => physics::contact::BlockColumn::VRel,
    };
    let (lo, hi) = r
        .series
        .col(column)
        .iter()
        .map(|v| 3.6 * v.abs())
        .fold((f64::INFINITY, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
    let (t_lo, t_hi) = (t.min_speed_kmh(), t.max_speed_kmh());
    let outside = if lo.is_finite() && (lo < t_lo || hi > t_hi) {
        format!(
            " The run's speeds span {lo:.2}–{hi:.2} km/h, beyond the table's {t_lo}–{t_hi} km/h: there μ is held at the end point's value and its slope is zero, so no negative damping comes from that part. Add points to cover the run."
        )
    } else {
        String::new()
    };
    Some(Note {
        id: "mu-table",
        title: "Your μ(v) table",
        text: format!(
            "μ(v) is your table of {} points from {t_lo} to {t_hi} km/h under a monotone cubic (Fritsch–Carlson): the curve passes through every point, its slope is continuous, and it rises or falls between two points only as they do, so the slope — and the negative damping −N dμ/dv = {:.1} N·s/m at the start, {:.1} N·s/m at standstill — comes from your data, not from an interpolation's overshoot. A table is measured at one shoe force and does not change with N.{outside}",
            t.speeds_kmh().len(),
            r.friction.negative_damping_start_ns_m,
            r.friction.negative_damping_standstill_ns_m,
        ),
    })
}
