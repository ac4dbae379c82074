//! The paper's printed numbers, brakevib's numbers beside them, and the explanations
//! that depend on both. This is where brakevib says where the paper is right, where it
//! is not, and why.
//!
//! [`reproduction`] is the table of the paper's numbers against the chain's; the notes
//! are written by concern: the block's record ([`block`]), the compensator
//! ([`compensator`]), the resonance verdict and the mode-coupling model ([`verdict`]).

mod block;
mod compensator;
mod lugre;
mod ring_down;
mod run;
mod stability;
mod verdict;

use crate::results::{Computed as Results, Note, ReproRow};
use crate::scenario::{Choice, Material};
use block::{peak_is_ring_down, signal_name};
use compensator::{closest_variant, geometry_words};
use physics::modal::{LoadState, ModeKind};

pub use compensator::PAPER_MODES_HZ;

/// Every note's id, as the notes set it: the page's views pick theirs from this list.
pub const NOTE_IDS: &[&str] = &[
    "raw-peak",
    "block-frequency",
    "ring-down",
    "negative-damping",
    "stability",
    "stick",
    "stopping",
    "damping-assumed",
    "nyquist",
    "stiff",
    "exact-gave-way",
    "solver",
    "mu-table",
    "lugre",
    "block-mount",
    "compensator-load",
    "buckling-warning",
    "buckled",
    "paper-modes",
    "solid-vs-beam",
    "resonance",
    "mode-coupling",
];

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

/// Explanations with the current numbers, in the order of the chain: the block's
/// record, the compensator, the resonance verdict, the mode-coupling model.
pub fn notes(r: &Results) -> Vec<Note> {
    let mut notes = block::notes(r);
    compensator::compensator_notes(r, &mut notes);
    notes.push(verdict::resonance_note(r));
    if let Some(mc) = r.mode_coupling.as_ref() {
        notes.push(verdict::mode_coupling_note(
            mc,
            r.scenario.mc_preload_kn * 1000.0,
        ));
    }
    notes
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
        if sp.raw_peak_round_off {
            format!("round-off: the {} is constant to rounding, so its raw FFT has no peak (see the note)", signal_name(r.scenario.spectrum_signal))
        } else if sp.raw_peak_in_first_bin {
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

/// A speed [km/h] as a note prints it: to 0.1 km/h, without a trailing ".0".
fn kmh(v_kmh: f64) -> String {
    crate::scenario::fmt_num((v_kmh * 10.0).round() / 10.0)
}

#[cfg(test)]
mod note_id_tests {
    /// Every `id: "…"` the notes' sources set is in [`super::NOTE_IDS`], and every
    /// listed id is set somewhere.
    #[test]
    fn every_note_id_is_listed() {
        let src = [
            include_str!("block.rs"),
            include_str!("compensator.rs"),
            include_str!("lugre.rs"),
            include_str!("verdict.rs"),
            include_str!("run.rs"),
            include_str!("stability.rs"),
            include_str!("ring_down.rs"),
        ]
        .concat();
        let set: Vec<&str> = src
            .split("id: \"")
            .skip(1)
            .filter_map(|rest| rest.split('"').next())
            .collect();
        for id in &set {
            assert!(
                super::NOTE_IDS.contains(id),
                "note id {id} is not in NOTE_IDS"
            );
        }
        for id in super::NOTE_IDS {
            assert!(set.contains(id), "NOTE_IDS lists {id}, which no note sets");
        }
    }
}
