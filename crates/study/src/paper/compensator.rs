//! The compensator's notes: which geometry fits the paper's two frequencies, the
//! block's mount, the axial load and buckling, the solid model against the beam.

use super::Results;
use crate::results::Note;
use crate::scenario::Choice;
use physics::modal::{BeamTheory, Compensator, LoadState, Mount, Variant};

/// The paper's two compensator frequencies, §7.3 (Figs. 18 and 19) [Hz].
pub const PAPER_MODES_HZ: [f64; 2] = [216.5, 1298.3];

/// A profile in words: "a plain 30 × 290 mm rod" or "the profile 30x120,24x170t3".
pub(super) fn geometry_words(profile: &str, plain: bool) -> String {
    if plain {
        format!("a plain {} mm rod", profile.replace('x', " × "))
    } else {
        format!("the profile {profile} (mm)")
    }
}

/// The variant closest to the paper's two frequencies (the larger of the two
/// deviations smallest), with its deviations [%].
pub(super) fn closest_variant(c: &Compensator) -> Option<(&Variant, f64, f64)> {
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

fn hz_dev(f: Option<f64>, paper: f64) -> String {
    f.map_or("not real (buckled)".to_owned(), |f| {
        format!("{f:.1} Hz ({:+.1} %)", (f / paper - 1.0) * 100.0)
    })
}

/// Which geometry and model come closest to the paper's 216.5 / 1298.3 Hz.
pub(super) fn paper_modes_note(r: &Results) -> Note {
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
pub(super) fn compensator_notes(r: &Results, notes: &mut Vec<Note>) {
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
                None if s.boundary == physics::modal::Boundary::ClampedFree => t += "At the rod's tip the block has no real frequency: the rod buckles under its load. ",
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
                physics::modal::NEAR_BUCKLING_SAFETY, first(&c.loaded_bending_hz)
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
        .filter(|m| m.kind == physics::modal::SolidModeKind::Bending)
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
