//! The paper's printed numbers, brakevib's numbers beside them, and the explanations
//! that depend on both. This is where brakevib says where the paper is right, where it
//! is not, and why.

use crate::modal::{BeamTheory, Compensator, LoadState, ModeKind, Mount, Variant};
use crate::resonance::Verdict;
use crate::results::{Computed as Results, Note, ReproRow};
use crate::scenario::{Choice, Damping, FrictionSpeed, Material, SpectrumSignal};

fn row(
    source: &'static str,
    quantity: &'static str,
    unit: &'static str,
    paper: f64,
    computed: f64,
    reason: String,
) -> ReproRow {
    ReproRow {
        source,
        quantity,
        unit,
        paper,
        computed,
        deviation_percent: (computed - paper) / paper * 100.0,
        reason,
    }
}

/// The paper's layer over a run: the reproduction table and the notes. Pure: it reads
/// the computed results and returns text; nothing in the chain depends on it.
pub fn annotate(r: &Results) -> (Vec<ReproRow>, Vec<Note>) {
    (reproduction(r), notes(r))
}

/// Table 3, Table 4, the dominant frequency and the first two modes.
pub fn reproduction(r: &Results) -> Vec<ReproRow> {
    let b = &r.brake;
    let p = &r.brake_as_printed;
    let st = &r.stopping;
    let mut rows = vec![
        row("Table 3", "Area of the piston A", "mm²", 32349.0, b.piston_area_mm2,
            format!("the paper takes π = 3.14 ({:.0} mm² with it); brakevib uses exact π", p.piston_area_mm2)),
        row("Table 3", "Piston force F_p", "kN", 12.3, b.piston_force_kn, "printed rounded to 0.1 kN".into()),
        row("Table 3", "Mechanical advantage MA", "", 4.2, b.mechanical_advantage, "366/174 × 2 = 4.207, printed rounded to 4.2".into()),
        row("Table 3", "Theoretical force on an axle F_a", "kN", 51.66, b.axle_force_kn, "the paper multiplies the rounded 12.3 × 4.2".into()),
        row("Table 3", "Theoretical force on each block (F_b)theo", "kN", 12.92, b.block_force_theoretical_kn,
            format!("Table 3 is 51.66 / 4 (six axles, 24 blocks); Eq. (5) as printed (× 12) would give {:.2} kN", p.block_force_theoretical_kn)),
        row("Table 3", "Actual force on each block (F_b)actual", "kN", 10.46, b.block_force_actual_kn, "(F_b)theo × 0.9 × 0.9".into()),
        row("Table 4", "Deceleration", "m/s²", 3.924, st.deceleration_m_s2,
            format!("0.4 g, not derived from the brake force, which gives {:.3} m/s²; 0.4 g is above wheel–rail adhesion ({:.2} m/s² at the set limit)",
                st.deceleration_from_brake_force_m_s2, st.adhesion_limit_m_s2)),
        row("Table 4", "Stopping distance", "m", 15.73, st.stopping_distance_m,
            format!("v₀²/2a at 0.4 g; from the brake force: {:.1} m", st.brake_force.stopping_distance_m)),
        row("Table 4", "Braking time", "s", 2.832, st.braking_time_s,
            format!("v₀/a at 0.4 g; from the brake force: {:.2} s", st.brake_force.braking_time_s)),
    ];
    let (paper_hz, mat) = match r.scenario.material {
        Material::Composite => (0.3530, "composite"),
        _ => (0.3531, "cast iron"),
    };
    let sp = &r.spectrum;
    rows.push(row("§6, Figs. 13–14", if mat == "composite" { "Dominant frequency (composite)" } else { "Dominant frequency (cast iron)" }, "Hz", paper_hz, sp.raw_peak.freq_hz,
        if sp.raw_peak_in_first_bin {
            format!("bin 1 of the raw FFT = 1/T = 1/{:.4} s: the record length, not a vibration; the analysed spectrum peaks at {}{}",
                sp.record_s, r.response.peak_hz.map_or("no frequency".into(), |f| format!("{f:.2} Hz")),
                if peak_is_ring_down(r) { ", the block's start-up ring-down" } else { "" })
        } else {
            format!("raw peak in bin {} of the {}", sp.raw_peak.bin, signal_name(r.scenario.spectrum_signal))
        }));
    let bending: Vec<f64> = r
        .modes
        .iter()
        .filter(|m| m.kind == ModeKind::Bending)
        .map(|m| m.frequency_hz)
        .collect();
    let c = &r.compensator.analysis;
    let why_modes = format!(
        "{}, {} beam{}{}: the paper's 3-D geometry (threads, ends) is not published; {}",
        geometry_words(&c.profile, r.scenario.compensator_segments.is_empty()),
        r.scenario.beam_theory.label(),
        if c.tip_mass_kg > 0.0 {
            ", with the block at the tip"
        } else {
            ""
        },
        match c.load_state {
            LoadState::Unloaded => String::new(),
            _ => format!(", under {:+.3} kN", c.axial_force_kn),
        },
        closest_variant(c).map_or(
            "its figures fit a rod of about 28 × 300 mm".to_owned(),
            |(v, d1, d2)| format!(
                "closest: {} mm ({}), {}{}{} at {d1:+.2} % / {d2:+.2} %",
                v.geometry,
                v.source,
                v.theory.label(),
                if v.with_block {
                    ", with the block"
                } else {
                    ", free rod"
                },
                if v.loaded { ", loaded" } else { "" }
            )
        )
    );
    if let Some(&f1) = bending.first() {
        rows.push(row(
            "§7.3, Fig. 18",
            "Compensator mode 1",
            "Hz",
            216.5,
            f1,
            why_modes.clone(),
        ));
    }
    if let Some(&f2) = bending.get(1) {
        rows.push(row(
            "§7.3, Fig. 19",
            "Compensator mode 2",
            "Hz",
            1298.3,
            f2,
            why_modes,
        ));
    }
    rows
}

/// The paper's two compensator frequencies, §7.3 (Figs. 18 and 19) [Hz].
pub const PAPER_MODES_HZ: [f64; 2] = [216.5, 1298.3];

/// A profile in words: "a plain 30 × 290 mm rod" or "the profile 30x120,24x170t3".
fn geometry_words(profile: &str, plain: bool) -> String {
    if plain {
        format!("a plain {} mm rod", profile.replace('x', " × "))
    } else {
        format!("the profile {profile} (mm)")
    }
}

/// The variant closest to the paper's two frequencies (the larger of the two
/// deviations smallest), with its deviations [%].
fn closest_variant(c: &Compensator) -> Option<(&Variant, f64, f64)> {
    c.variants
        .iter()
        .filter_map(|v| {
            let d1 = (v.f1_hz? / PAPER_MODES_HZ[0] - 1.0) * 100.0;
            let d2 = (v.f2_hz? / PAPER_MODES_HZ[1] - 1.0) * 100.0;
            Some((v, d1, d2))
        })
        .min_by(|a, b| {
            a.1.abs()
                .max(a.2.abs())
                .total_cmp(&b.1.abs().max(b.2.abs()))
        })
}

fn variant_words(v: &Variant) -> String {
    format!(
        "{} mm ({}), {}, {}, {}",
        v.geometry,
        v.source,
        v.theory.label(),
        if v.with_block {
            "with the block"
        } else {
            "free rod"
        },
        if v.loaded { "loaded" } else { "unloaded" }
    )
}

/// A speed [km/h] as a note prints it: to 0.1 km/h, without a trailing ".0".
fn kmh(v_kmh: f64) -> String {
    crate::scenario::fmt_num((v_kmh * 10.0).round() / 10.0)
}

fn hz_dev(f: Option<f64>, paper: f64) -> String {
    f.map_or("not real (buckled)".to_owned(), |f| {
        format!("{f:.1} Hz ({:+.1} %)", (f / paper - 1.0) * 100.0)
    })
}

/// Which geometry and model come closest to the paper's 216.5 / 1298.3 Hz.
fn paper_modes_note(r: &Results) -> Note {
    let c = &r.compensator.analysis;
    let mut text = String::new();
    if let Some((v, d1, d2)) = closest_variant(c) {
        text += &format!(
            "Closest to the paper's 216.5 / 1298.3 Hz: {} — {:.1} Hz ({d1:+.2} %) and {:.1} Hz ({d2:+.2} %). ",
            variant_words(v),
            v.f1_hz.unwrap_or(0.0),
            v.f2_hz.unwrap_or(0.0)
        );
        // The same geometry and theory, free and with the block, unloaded and loaded.
        let same: Vec<String> = c
            .variants
            .iter()
            .filter(|w| w.geometry == v.geometry && w.theory == v.theory)
            .map(|w| {
                format!(
                    "{}{}: {} / {}",
                    if w.with_block {
                        "with the block"
                    } else {
                        "free rod"
                    },
                    if w.loaded { ", loaded" } else { ", unloaded" },
                    hz_dev(w.f1_hz, PAPER_MODES_HZ[0]),
                    hz_dev(w.f2_hz, PAPER_MODES_HZ[1])
                )
            })
            .collect();
        text += &format!("For that rod: {}. ", same.join("; "));
    }
    let own: Vec<String> = c
        .variants
        .iter()
        .filter(|w| w.source.starts_with("scenario") && w.theory == r.scenario.beam_theory)
        .map(|w| {
            format!(
                "{}{}: {} / {}",
                if w.with_block {
                    "with the block"
                } else {
                    "free rod"
                },
                if w.loaded { ", loaded" } else { ", unloaded" },
                hz_dev(w.f1_hz, PAPER_MODES_HZ[0]),
                hz_dev(w.f2_hz, PAPER_MODES_HZ[1])
            )
        })
        .collect();
    text += &format!(
        "The scenario's rod ({}, {}): {}. ",
        geometry_words(&c.profile, r.scenario.compensator_segments.is_empty()),
        r.scenario.beam_theory.label(),
        own.join("; ")
    );
    let stated = c.variants.iter().find(|v| {
        v.geometry == "30x290" && v.theory == BeamTheory::Timoshenko && !v.with_block && !v.loaded
    });
    if let Some(v) = stated {
        text += &format!(
            "§7's stated 30 × 290 mm rod (Timoshenko, free, unloaded) gives {} / {}. ",
            hz_dev(v.f1_hz, PAPER_MODES_HZ[0]),
            hz_dev(v.f2_hz, PAPER_MODES_HZ[1])
        );
    }
    text += "A block at the tip takes the first frequency far from 216.5 Hz, so the paper's figures are those of the rod alone; \
             the paper's 3-D geometry (threads, ends) is not published, so the closest beam is a fit, not a reproduction.";
    Note {
        id: "paper-modes",
        title: "Which rod the paper's 216.5 / 1298.3 Hz belong to",
        text,
    }
}

/// The block's two mounts, the axial load, buckling and stress.
fn compensator_notes(r: &Results, notes: &mut Vec<Note>) {
    let s = &r.scenario;
    let rep = &r.compensator;
    let c = &rep.analysis;
    let sp = &rep.spring_mount;
    notes.push(Note {
        id: "block-mount",
        title: "The block on its spring or on the compensator",
        text: {
            let mut t = format!(
                "On its own spring (the paper's Eq. 8, Table 5): m = {:.4} kg, k = {:.4e} N/m, f = {:.2} Hz. ",
                sp.mass_kg, sp.stiffness_n_m, sp.natural_frequency_hz
            );
            match c.coupled_mode {
                Some(cm) => t += &format!(
                    "At the free end of the compensator ({}) the block's mass is a tip mass on the rod (translational, no rotary inertia): the coupled first bending mode is at {:.2} Hz, \
                     with modal mass {:.4} kg (block and {:.4} kg of the rod's {:.3} kg) and modal stiffness {:.4e} N/m at the tip — neither the block on a massless spring nor the rod alone. ",
                    c.profile, cm.frequency_hz, cm.modal_mass_kg, cm.modal_mass_kg - s.block_mass_kg, c.rod_mass_kg, cm.modal_stiffness_n_m
                ),
                None if s.boundary == crate::modal::Boundary::ClampedFree => t += "At the rod's tip the block has no real frequency: the rod buckles under its load. ",
                None => t += "The supports leave the rod no free end to carry the block. ",
            }
            t += &match s.mount {
                Mount::Spring => "The block model uses the spring (mount = spring).".to_owned(),
                Mount::RodTip => format!(
                    "The block model uses the coupled mode (mount = rod-tip): m = {:.4} kg, k = {:.4e} N/m, f_n = {:.2} Hz. That mode is the block's own vibration, so the resonance table does not check it against itself.",
                    rep.block_model.mass_kg, rep.block_model.stiffness_n_m, rep.block_model.natural_frequency_hz
                ),
            };
            t
        },
    });
    let p = c.axial_force_kn;
    let first = |v: &[f64]| {
        v.first()
            .map_or("none".to_owned(), |f| format!("{f:.2} Hz"))
    };
    let load_words = match c.load_state {
        LoadState::Unloaded => "no axial force".to_owned(),
        LoadState::Tension => format!("{:.3} kN of tension", -p),
        _ => format!("{p:.3} kN of compression"),
    };
    let mut text = format!(
        "The compensator carries {load_words} (compensator_axial_force_kn; the brake chain's rod line of one lever carries {:.2} kN — tension in a pull rod, compression in a push rod). \
         Axial stress at the smallest section (d = {:.2} mm): {:.1} MPa, {:.1} % of the yield strength {:.0} MPa. \
         Buckling load of the {} rod: P_cr = {:.2} kN{}. ",
        rep.rod_line_force_kn, c.min_stiffness_diameter_mm, c.axial_stress_mpa, c.stress_ratio * 100.0, c.yield_strength_mpa,
        s.boundary.label(), c.buckling_load_kn,
        c.euler_buckling_load_kn.map_or(String::new(), |e| format!(" (Euler–Bernoulli closed form {e:.2} kN)"))
    );
    text += &match (c.load_state, c.buckling_safety_factor) {
        (LoadState::Buckled, _) => "At or beyond P_cr the straight rod is not a stable equilibrium: its bending \"frequencies\" are not real, and no bending mode is listed or checked for resonance.".to_owned(),
        (_, Some(n)) => format!(
            "Safety factor against buckling P_cr/P = {n:.2}. First bending frequency {} unloaded, {} under the load (compression lowers every bending frequency).",
            first(&c.unloaded_bending_hz), first(&c.loaded_bending_hz)
        ),
        (LoadState::Tension, _) => format!(
            "Tension cannot buckle the rod; it raises every bending frequency: the first from {} to {}.",
            first(&c.unloaded_bending_hz), first(&c.loaded_bending_hz)
        ),
        _ => "Without a load the loaded and unloaded frequencies are the same.".to_owned(),
    };
    if c.stress_ratio >= 1.0 {
        text += " The axial stress reaches the yield strength: the rod yields before the vibration matters.";
    }
    notes.push(Note {
        id: "compensator-load",
        title: "The load the compensator carries",
        text,
    });
    match c.load_state {
        LoadState::NearBuckling => notes.push(Note {
            id: "buckling-warning",
            title: "Warning: the compensator is near its buckling load",
            text: format!(
                "P = {p:.2} kN is {:.0} % of the buckling load P_cr = {:.2} kN (safety factor {:.2} < {}). Small imperfections or a little more load buckle it; its bending stiffness, and with it the first frequency ({}), falls towards zero as P → P_cr.",
                p / c.buckling_load_kn * 100.0, c.buckling_load_kn, c.buckling_safety_factor.unwrap_or(0.0),
                crate::modal::NEAR_BUCKLING_SAFETY, first(&c.loaded_bending_hz)
            ),
        }),
        LoadState::Buckled => notes.push(Note {
            id: "buckled",
            title: "Warning: the compensator buckles",
            text: format!(
                "P = {p:.2} kN is at or beyond the buckling load P_cr = {:.2} kN of the {} rod: the loaded stiffness K − P K_G is not positive definite, so ω² < 0 for the first bending mode and there is no real frequency. \
                 The report lists no bending modes and the resonance table checks only the axial and torsional ones. Lower compensator_axial_force_kn or stiffen the rod.",
                c.buckling_load_kn, s.boundary.label()
            ),
        }),
        _ => {}
    }
    notes.push(paper_modes_note(r));
    notes.push(solid_vs_beam_note(r));
}

/// How far the solid departs from the beam for the scenario's rod, and how close each
/// model comes to the paper's 216.5 / 1298.3 Hz.
fn solid_vs_beam_note(r: &Results) -> Note {
    let c = &r.compensator.analysis;
    let title = "The solid model against the beam";
    let Some(sr) = &c.solid else {
        return Note {
            id: "solid-vs-beam",
            title,
            text: "The modes come from the beam (compensator_model = beam). The axisymmetric solid (compensator_model = solid, harmonics 0–2) tells how far a short, thick or stepped rod departs from beam theory: \
                   for §7's 30 × 290 mm rod it gives 251.4, 1522.0 and 4056.8 Hz in bending, 2709.0 Hz in torsion and 4362 Hz axially (the 3-D solid's figures), \
                   a beam's first bending mode about 0.4 % lower. Neither is the paper's 216.5 / 1298.3 Hz: that rod is not the one §7 states."
                .to_owned(),
        };
    };
    let theory = r.scenario.beam_theory.label();
    let words: Vec<String> = sr
        .comparison
        .iter()
        .map(|k| match (k.solid_hz, k.beam_hz, k.difference_percent) {
            (Some(f), Some(b), Some(d)) => {
                format!("{}: solid {f:.1} Hz, beam {b:.1} Hz ({d:+.2} %)", k.kind)
            }
            (None, _, _) => format!(
                "{}: none below {:.0} Hz in the solid",
                k.kind, sr.max_frequency_hz
            ),
            _ => format!("{}: not in the beam", k.kind),
        })
        .collect();
    let mut text = format!(
        "The modes come from the axisymmetric solid ({} mm mesh, {} DOF over {} problems; the Sturm counts {} prove no mode below {:.0} Hz is missing). Against the {theory} beam: {}. ",
        sr.mesh_mm,
        sr.dof,
        sr.problems.len(),
        sr.problems
            .iter()
            .map(|p| p.sturm_count.to_string())
            .collect::<Vec<_>>()
            .join("/"),
        sr.max_frequency_hz,
        words.join("; ")
    );
    let bending: Vec<f64> = sr
        .modes
        .iter()
        .filter(|m| m.kind == crate::modal::SolidModeKind::Bending)
        .map(|m| m.frequency_hz)
        .collect();
    let dev = |f: Option<&f64>, p: f64| f.map(|f| (f / p - 1.0) * 100.0);
    let solid_devs = (
        dev(bending.first(), PAPER_MODES_HZ[0]),
        dev(bending.get(1), PAPER_MODES_HZ[1]),
    );
    text += &format!(
        "The solid's first two bending modes against the paper's 216.5 / 1298.3 Hz: {} / {}. ",
        hz_dev(bending.first().copied(), PAPER_MODES_HZ[0]),
        hz_dev(bending.get(1).copied(), PAPER_MODES_HZ[1])
    );
    let solid_score = match solid_devs {
        (Some(a), Some(b)) => Some(a.abs() + b.abs()),
        (Some(a), None) => Some(a.abs()),
        _ => None,
    };
    match (closest_variant(c), solid_score) {
        (Some((v, d1, d2)), Some(sc)) if d1.abs() + d2.abs() < sc => {
            text += &format!(
                "Closer still is a beam: {} ({d1:+.2} % / {d2:+.2} %); the solid of the scenario's rod is {} from the paper by the sum of both deviations, so the paper's figures belong to a rod of other geometry, not to a better model.",
                variant_words(v),
                format_args!("{sc:.1} %")
            );
        }
        (_, Some(sc)) => {
            text += &format!(
                "Of the models and geometries compared, the solid of the scenario's rod comes closest ({sc:.1} % summed over both)."
            );
        }
        _ => {}
    }
    Note {
        id: "solid-vs-beam",
        title,
        text,
    }
}

fn signal_name(s: SpectrumSignal) -> &'static str {
    s.label()
}

/// The spectrum's signal as recorded, and its unit.
fn signal_series(r: &Results) -> (&[f64], &'static str) {
    let signal = r.scenario.spectrum_signal;
    (r.series.col(signal.column()), signal.unit())
}

/// A value with its unit, to 4 significant figures.
fn with_unit(v: f64, unit: &str) -> String {
    let mag = if v == 0.0 {
        0.0
    } else {
        v.abs().log10().floor()
    };
    if !(-3.0..=5.0).contains(&mag) {
        format!("{v:.3e} {unit}")
    } else {
        let decimals = (3.0 - mag).max(0.0) as usize;
        format!("{v:.decimals$} {unit}")
    }
}

/// The analysed peak is the block's start-up ring-down: a peak within 2 % of the damped
/// frequency while the velocity record shows a decaying ring.
fn peak_is_ring_down(r: &Results) -> bool {
    let rs = &r.response;
    // Only a vibration that dies away is a ring-down: no stick, and sliding stable.
    let decays = rs.stick_count == 0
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

/// Explanations with the current numbers.
pub fn notes(r: &Results) -> Vec<Note> {
    let s = &r.scenario;
    let rs = &r.response;
    let sp = &r.spectrum;
    let fr = &r.friction;
    let mut notes = Vec::new();
    let ring = peak_is_ring_down(r);
    let ring_words = if ring {
        " — the block's start-up ring-down (see \"The start-up ring-down\")"
    } else {
        ""
    };

    let analysed = match sp.peaks.first() {
        None => "finds no peak above 2/T".to_owned(),
        Some(p) if p.drift => format!(
            "peaks at {:.2} Hz, only {:.1} periods in the record: the slow drift of the braking, not a vibration{}",
            p.freq_hz,
            p.periods_in_record,
            sp.peaks.iter().find(|q| !q.drift).map_or(String::new(), |q| format!(" (the largest vibration peak is at {:.2} Hz)", q.freq_hz))
        ),
        Some(p) => format!("peaks at {:.2} Hz{ring_words}", p.freq_hz),
    };
    let (sig, unit) = signal_series(r);
    let (first, last) = (
        sig.first().copied().unwrap_or(0.0),
        sig.last().copied().unwrap_or(0.0),
    );
    let name = signal_name(s.spectrum_signal);
    notes.push(Note {
        id: "raw-peak",
        title: "Why the paper's 0.353 Hz is 1/T",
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
    notes.push(Note {
        id: "block-frequency",
        title: "The block's own frequency",
        text: format!(
            "√(k/m)/2π = √({:.4e} N/m / {:.4} kg)/2π = {:.2} Hz (damped: {:.2} Hz). {}",
            s.stiffness_n_m, s.block_mass_kg, rs.natural_frequency_hz, rs.damped_frequency_hz,
            match s.friction_speed {
                FrictionSpeed::Wheel => "With μ at the wheel speed Eq. (8) is linear: the block vibrates at this frequency alone, excited by the step of \
                    friction force at the start of braking, and makes no harmonics — a linear oscillator responds only at its own frequency and at the \
                    frequencies of its force, here a slow ramp. Twice or three times f_n is not an excitation of this model.",
                FrictionSpeed::Relative => "With μ at the relative speed Eq. (8) is nonlinear: harmonics of the vibration are possible, and the resonance \
                    table lists those that stand clearly above the spectrum's leakage floor.",
            }
        ),
    });
    if let Some(rd) = rs.ring_down {
        let tau = |t: Option<f64>| {
            t.map_or("none (it does not decay)".to_owned(), |t| {
                format!("{t:.4} s")
            })
        };
        let amp = sp.peaks.first().map(|p| with_unit(p.amplitude, unit));
        notes.push(Note {
            id: "ring-down",
            title: "The start-up ring-down",
            text: format!(
                "The brake force is applied as a step at t = 0, so the block starts ringing at {:.2} Hz. Measured from the block-velocity record: \
                 amplitude {:.3} m/s at t = 0 (largest swing {:.3} m/s), envelope rate {:.2} 1/s, decay time τ = {} (the model's 1/(ζω): {}), over {} half swings. {}",
                rd.frequency_hz, rd.initial_amplitude_m_s, rd.largest_swing_m_s, rd.envelope_rate_1_s, tau(rd.decay_time_s), tau(rd.decay_time_model_s), rd.swings,
                match (ring, amp) {
                    (true, Some(a)) => format!(
                        "The analysed spectrum's peak at {:.2} Hz is this ring-down. Its Hann window is nearly zero over the first τ, so the peak's \
                         tone-corrected amplitude ({a}) says where the block rings, not how strongly: the real swing is {:.3} m/s.",
                        rs.peak_hz.unwrap_or(0.0), rd.largest_swing_m_s
                    ),
                    _ => "The analysed spectrum's largest peak is not this ring-down.".to_owned(),
                }
            ),
        });
    }
    let c = rs.damping_ns_m;
    notes.push(Note {
        id: "negative-damping",
        title: "When a falling μ–v curve acts as negative damping",
        text: match s.friction_speed {
            FrictionSpeed::Wheel => format!(
                "μ is evaluated at the wheel speed (the paper's §5.1): the block's motion does not change μ, so the equation is a linear \
                 oscillator under a slowly rising force and nothing feeds the vibration. With μ at the relative speed, the slope would add \
                 N dμ/dv to the damping, that is, take away −N dμ/dv = {:.0} N·s/m at {} km/h and {:.0} N·s/m at standstill (positive where μ \
                 falls with speed), against c = {c:.1} N·s/m.",
                fr.negative_damping_start_ns_m, kmh(s.initial_speed_kmh), fr.negative_damping_standstill_ns_m
            ),
            FrictionSpeed::Relative => format!(
                "μ is evaluated at v_rel: linearised, the friction adds N dμ/dv to the damping (a falling μ takes damping away). Effective damping \
                 c + N dμ/dv = {:.1} N·s/m at {} km/h and {:.1} N·s/m at standstill (c = {c:.1} N·s/m). Where it is negative, steady sliding is \
                 unstable and the vibration grows.",
                c - fr.negative_damping_start_ns_m, kmh(s.initial_speed_kmh), c - fr.negative_damping_standstill_ns_m
            ),
        },
    });
    if let Some(stab) = &r.stability {
        let unstable: f64 = stab
            .unstable_intervals
            .iter()
            .map(|i| i.end_s - i.start_s)
            // From +0: an empty f64 `sum()` is −0, which prints as "-0.000".
            .fold(0.0, |a, d| a + d);
        notes.push(Note {
            id: "stability",
            title: "Stability of sliding along the stop",
            text: match s.friction_speed {
                FrictionSpeed::Wheel => format!(
                    "With μ at the wheel speed the block's motion does not change μ, so the friction adds no damping: the frozen-speed growth rate \
                     is σ = −c/(2m) = {:.2} 1/s all along the stop, and sliding is stable whatever the slope of μ(v). Set friction_speed = relative \
                     to let the slope act.",
                    stab.max_growth_rate_1_s
                ),
                FrictionSpeed::Relative => format!(
                    "Frozen at each speed of the stop, the block is m ÿ + (c + N dμ/dv) ẏ + k y = 0: σ = {:.2} 1/s at the start, {:.2} 1/s at \
                     standstill (c + N dμ/dv = {:.1} and {:.1} N·s/m). Sliding is unstable for {:.3} s of the record; there the vibration can \
                     grow by e^{:.1}. {}",
                    stab.growth_rate_start_1_s, stab.growth_rate_standstill_1_s,
                    stab.effective_damping_start_ns_m, stab.effective_damping_standstill_ns_m,
                    unstable, stab.e_folds,
                    if rs.stick_count > 0 {
                        format!("In the run it grew until the block stuck: {} stick phases.", rs.stick_count)
                    } else if stab.e_folds > 0.0 {
                        "In the run it did not grow to a stick.".to_owned()
                    } else {
                        "Sliding is stable throughout.".to_owned()
                    }
                ),
            },
        });
    }
    let ms = |dt: f64| format!("{:.2} ms", dt * 1e3);
    let qs = format!("{:.2} mm/s", rs.quasi_static_velocity_m_s * 1e3);
    let stop_words = |t: f64| match rs.wheel_stop_s {
        Some(stop) => format!("{} before the wheel stops (t = {stop:.5} s)", ms(stop - t)),
        None => "the wheel turning at constant speed".to_owned(),
    };
    let stick_slip = s.contact == crate::models::ContactMode::StickSlip;
    notes.push(Note {
        id: "stick",
        title: "Sliding, sticking, and the wheel's stop",
        text: match rs.stick_time_s {
            Some(t) if rs.sticks_while_turning && stick_slip => format!(
                "Stick–slip: v_rel first reached zero at t = {t:.5} s while the wheel turned at {:.3} m/s, and the contact could carry the force (static μ_s = {:.3} × μ(0)), so the block stuck. It sticks {} times, {:.4} s in all ({:.1} % of the record). In stick the friction force is the contact's reaction, not μN.",
                rs.wheel_speed_at_first_stick_m_s.unwrap_or(0.0), s.mu_static_ratio, rs.stick_count, rs.stick_total_s,
                100.0 * rs.stick_total_s / rs.end_time_s.max(1e-12)
            ),
            Some(t) if rs.sticks_while_turning => format!(
                "v_rel reached zero at t = {t:.5} s while the wheel still turned at {:.3} m/s (the block's quasi-static velocity there: {qs}): \
                 the vibration brought the block to the wheel's speed, and it would stick. With contact = stop-at-stick (the paper's model, no stick \
                 phase) brakevib ends the run there instead of carrying on with a reversed friction force.",
                rs.wheel_speed_at_first_stick_m_s.unwrap_or(0.0)
            ),
            Some(t) => format!(
                "v_rel reached zero at t = {t:.5} s, {}, when the wheel's speed fell to the block's quasi-static velocity of {qs}: that is \
                 the end of the stop, not a stick while the wheel turns.{}",
                stop_words(t),
                if stick_slip { " The block then rests on the stopped wheel." } else { " The run ends there." }
            ),
            None => match rs.wheel_stop_s {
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
    if let Some(t) = rs.stiff_since_s {
        let h = rs
            .stable_step_s
            .map_or("no limit".to_owned(), |h| format!("h ≤ {h:.3e} s"));
        notes.push(Note {
            id: "stiff",
            title: "The solver is held by stability",
            text: format!(
                "From t = {t:.4} s the vibration has died down but DOPRI5's step stays at its stability limit: the problem is stiff there. Along the direction of the block's eigenvalues the method is stable for h·|λ| ≤ {:.2} (with |λ| = ω = {:.0} 1/s: {h}). The result is still accurate; it costs {} steps. A very stiff mount over a long record can exhaust the step budget.",
                rs.stability_h_lambda,
                rs.natural_frequency_hz * std::f64::consts::TAU,
                rs.steps_accepted + rs.steps_rejected
            ),
        });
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
    compensator_notes(r, &mut notes);
    notes.push(resonance_note(r));
    if let Some(mc) = &r.mode_coupling {
        notes.push(mode_coupling_note(mc));
    }
    notes
}

fn resonance_note(r: &Results) -> Note {
    let s = &r.scenario;
    let rs = &r.response;
    let pct = |row: &crate::resonance::Row| format!("{:.3} %", row.relative_amplitude * 100.0);
    let driven = |row: &&crate::resonance::Row| row.verdict != Verdict::NotDriven;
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
    let mut text = match raw {
        Some(w) => format!(
            "The paper's reading: its {:.4} Hz against mode {} ({}) at {:.1} Hz is {:+.1} % away — {}. ",
            w.excitation_hz, w.mode_index, w.mode_kind, w.mode_hz, w.margin_percent, w.verdict
        ),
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
            "The measured reading: of the block's own vibration the closest pair of a force and a mode it can drive is {} at {:.1} Hz ({} of the strongest peak) and mode {} ({}) at {:.1} Hz: {:+.1} % apart, {} at the ±{:.0} % margin; amplification {:.2} with the compensator's assumed damping ζ_c = {}. ",
            w.excitation, w.excitation_hz, pct(w), w.mode_index, w.mode_kind, w.mode_hz, w.margin_percent, w.verdict,
            s.resonance_margin_percent, w.amplification, s.compensator_damping_ratio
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
    if harmonics.is_empty() {
        text += &format!(
            "No harmonic stands above the spectrum's leakage floor{}: 2 f_n = {h2:.1} Hz lies {:+.1} % from the paper's own 216.5 Hz, but the model puts no force there, so that closeness is no resonance.",
            if s.friction_speed == FrictionSpeed::Wheel { " (the model is linear and makes none)" } else { "" },
            (h2 / 216.5 - 1.0) * 100.0
        );
    } else {
        text += &format!("Harmonics measured: {}.", harmonics.join("; "));
    }
    let undriven: Vec<String> = r
        .modes
        .iter()
        .filter(|m| !crate::resonance::Force::Tangential.drives(m.kind))
        .map(|m| format!("{} {} at {:.0} Hz", m.kind, m.order, m.frequency_hz))
        .collect();
    if !undriven.is_empty() {
        text += &format!(
            " Not driven, shown apart: {} — {}; {}.",
            undriven.join(", "),
            crate::resonance::Force::Tangential.reason(ModeKind::Axial),
            crate::resonance::Force::Tangential.reason(ModeKind::Torsion)
        );
    }
    Note {
        id: "resonance",
        title: "Resonance: two readings",
        text,
    }
}

/// What the mode-coupling model says at the scenario's μ, and what its run did.
fn mode_coupling_note(mc: &crate::results::ModeCouplingReport) -> Note {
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
        text: format!("{onset} {state}{measured}.{run}"),
    }
}
