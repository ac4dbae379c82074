//! Resonance verdict: every excitation against every compensator mode.
//!
//! ```text
//! r = f_exc / f_mode,   margin = (f_exc − f_mode) / f_mode · 100 %
//! amplification = 1 / √((1 − r²)² + (2 ζ r)²)          (ζ = the block's damping ratio)
//! verdict = resonant if |margin| ≤ resonance_margin_percent, else clear
//! ```
//! Excitations: the block's natural frequency, each analysed spectral peak with its
//! harmonics up to the 4th, and the paper's raw peak. The amplification is that of a
//! single-degree-of-freedom oscillator with the block's damping, as a measure of how
//! close the frequencies are; it is capped at [`AMPLIFICATION_CAP`] for ζ → 0, r → 1.

use serde::Serialize;

use crate::modal::{Mode, ModeKind};

/// Largest amplification reported [-].
pub const AMPLIFICATION_CAP: f64 = 1e6;

/// A frequency that may excite the compensator.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Excitation {
    /// What it is, e.g. "analysed peak 1 ×2".
    pub label: String,
    /// Frequency [Hz].
    pub hz: f64,
}

/// One excitation against one mode.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Row {
    /// The excitation's label.
    pub excitation: String,
    /// Its frequency [Hz].
    pub excitation_hz: f64,
    /// Mode index (1-based, ascending over all kinds).
    pub mode_index: usize,
    /// Mode kind.
    pub mode_kind: ModeKind,
    /// Mode frequency [Hz].
    pub mode_hz: f64,
    /// f_exc / f_mode [-].
    pub ratio: f64,
    /// (f_exc − f_mode) / f_mode [%].
    pub margin_percent: f64,
    /// SDOF dynamic amplification with the block's damping [-].
    pub amplification: f64,
    /// "resonant" or "clear".
    pub verdict: &'static str,
}

/// Dynamic amplification of an SDOF oscillator at frequency ratio `r`, damping `zeta`.
pub fn amplification(r: f64, zeta: f64) -> f64 {
    let d = ((1.0 - r * r).powi(2) + (2.0 * zeta * r).powi(2)).sqrt();
    if d > 1.0 / AMPLIFICATION_CAP {
        1.0 / d
    } else {
        AMPLIFICATION_CAP
    }
}

/// The table of every excitation against every mode.
pub fn table(
    excitations: &[Excitation],
    modes: &[Mode],
    zeta: f64,
    margin_percent: f64,
) -> Vec<Row> {
    let mut rows = Vec::with_capacity(excitations.len() * modes.len());
    for e in excitations {
        for m in modes {
            let ratio = e.hz / m.frequency_hz;
            let margin = (ratio - 1.0) * 100.0;
            rows.push(Row {
                excitation: e.label.clone(),
                excitation_hz: e.hz,
                mode_index: m.index,
                mode_kind: m.kind,
                mode_hz: m.frequency_hz,
                ratio,
                margin_percent: margin,
                amplification: amplification(ratio, zeta),
                verdict: if margin.abs() <= margin_percent {
                    "resonant"
                } else {
                    "clear"
                },
            });
        }
    }
    rows
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn amplification_limits() {
        assert!((amplification(0.0, 0.02) - 1.0).abs() < 1e-15);
        assert!((amplification(1.0, 0.02) - 25.0).abs() < 1e-12);
        assert_eq!(amplification(1.0, 0.0), AMPLIFICATION_CAP);
        assert!(amplification(10.0, 0.0) < 0.011);
    }

    #[test]
    fn second_harmonic_of_the_block_is_near_the_papers_first_mode() {
        let modes = [Mode {
            index: 1,
            frequency_hz: 216.5,
            kind: ModeKind::Bending,
            order: 1,
            shape: vec![],
        }];
        let ex = [Excitation {
            label: "block ×2".into(),
            hz: 2.0 * 112.66,
        }];
        let rows = table(&ex, &modes, 0.02, 10.0);
        assert_eq!(rows[0].verdict, "resonant");
        assert!(
            (rows[0].margin_percent - 4.07).abs() < 0.05,
            "{}",
            rows[0].margin_percent
        );
        let far = table(
            &[Excitation {
                label: "paper".into(),
                hz: 0.3531,
            }],
            &modes,
            0.02,
            10.0,
        );
        assert_eq!(far[0].verdict, "clear");
    }
}
