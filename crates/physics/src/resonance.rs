//! Resonance verdict: every measured excitation against every compensator mode it can
//! drive.
//!
//! ```text
//! r = f_exc / f_mode,   margin = (f_exc − f_mode) / f_mode · 100 %
//! amplification = 1 / √((1 − r²)² + (2 ζ_c r)²)      (ζ_c = compensator_damping_ratio)
//! verdict = not driven   if the excitation's force cannot drive the mode's kind
//!         = resonant     if |margin| ≤ resonance_margin_percent
//!         = near the margin  if |margin| ≤ 2 × resonance_margin_percent
//!         = clear        otherwise
//! ```
//! **Excitations are measured, not assumed.** Each one carries its amplitude in the
//! spectrum it was read from, relative to that spectrum's strongest peak:
//! * every analysed peak that is not drift (≥ 5 periods in the record);
//! * a harmonic h·f (h = 2…4) of such a peak only where the analysed spectrum has a
//!   line there that stands clearly above the leakage floor
//!   ([`numerics::spectrum::Spectrum::line_near`]: a local maximum within ±(2/T + 0.5 % of
//!   h·f) at least [`numerics::spectrum::LINE_PROMINENCE`] = 10 × (20 dB) above the median
//!   of the sidelobes around it) and no more than 60 dB below the strongest peak
//!   ([`MIN_RELATIVE_AMPLITUDE`]: the dynamic range trusted of a detrended,
//!   Hann-windowed record whose lines are not stationary). A linear model (μ at the
//!   wheel speed) makes no harmonics: what the window leaks to 2 f_n is a smooth tail,
//!   no line, and is not listed. Nonlinear models (μ at v_rel, stick–slip) make real
//!   ones, and they pass;
//! * the block's natural frequency f_n under the same rule, unless an analysed peak
//!   already stands there, and only where the record holds at least five of its
//!   periods (a shorter one cannot resolve f_n: the line nearest it is the window's);
//! * the raw spectrum's largest bin, the paper's reading, with its raw amplitude.
//!
//! Drift peaks (fewer than five periods in the record: the braking's slow trend) and
//! their multiples are not excitations.
//!
//! **Which modes a force can drive.** The block of Eq. (8) moves along the tread: the
//! force it passes to the rigging through its mount (and the friction force) is
//! tangential, across the compensator's axis, so it drives **bending** modes. The
//! normal force N, which the compensator carries along its axis, is constant in the
//! block model: nothing drives the **axial** modes. No force has a moment about the
//! rod's axis: nothing drives **torsion**. Pairs with modes an excitation cannot drive
//! are kept in the table with the verdict `not-driven`, apart from the others.
//!
//! The amplification is that of a single-degree-of-freedom oscillator with the
//! compensator's own modal damping ratio ζ_c (`compensator_damping_ratio`, an
//! assumption: see [`crate::scenario`]), capped at [`AMPLIFICATION_CAP`] for ζ_c → 0,
//! r → 1.

use serde::Serialize;
use std::fmt;

use crate::modal::{Mode, ModeKind};
use numerics::spectrum::{Reading, DRIFT_PERIODS};

/// The assumed modal damping ratio of the compensator rod [-].
///
/// Steel's own material damping is a loss factor η of about 10⁻⁴–10⁻³ (ζ = η/2); a rod
/// in a brake rigging also loses energy at its threads, pins and clamped end, which
/// typically brings bolted or clamped steel members to ζ ≈ 0.002–0.02. 0.005 sits low
/// in that range on purpose: less damping means a higher peak amplification, so the
/// verdict errs on the safe side. It is an assumption, shown wherever it is used.
pub const COMPENSATOR_DAMPING_RATIO: f64 = 0.005;

/// Largest amplification reported [-].
pub const AMPLIFICATION_CAP: f64 = 1e6;

/// Smallest amplitude, relative to the strongest analysed peak, at which a harmonic or
/// f_n counts as an excitation [-] (60 dB down).
pub const MIN_RELATIVE_AMPLITUDE: f64 = 1e-3;

/// Highest harmonic of an analysed peak that is looked for [-].
pub const MAX_HARMONIC: u32 = 4;

/// Where an excitation was measured.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case", tag = "kind")]
pub enum Source {
    /// The block's natural frequency √(k/m)/2π, measured in the analysed spectrum.
    BlockNatural,
    /// An analysed spectral peak; rank 1 is the largest.
    AnalysedPeak {
        /// Rank among the analysed peaks (1 = largest).
        rank: usize,
    },
    /// The raw spectrum's largest bin above DC: the paper's reading.
    RawPeak,
}

/// The direction of the force an excitation stands for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Force {
    /// Along the tread (the block's motion, the friction force): across the rod's axis.
    Tangential,
    /// Along the normal force, which the compensator carries along its axis.
    Normal,
}

impl Force {
    /// Whether a force in this direction can drive a mode of `kind`.
    pub fn drives(self, kind: ModeKind) -> bool {
        match self {
            Force::Tangential => kind == ModeKind::Bending,
            Force::Normal => kind == ModeKind::Axial,
        }
    }

    /// Why this force can or cannot drive a mode of `kind` (one sentence, for tables).
    pub fn reason(self, kind: ModeKind) -> &'static str {
        match (self, kind) {
            (Force::Tangential, ModeKind::Bending) => {
                "a tangential force acts across the rod's axis and bends it"
            }
            (Force::Tangential, ModeKind::Axial) => {
                "a tangential force has no component along the rod's axis"
            }
            (Force::Normal, ModeKind::Axial) => "the normal force acts along the rod's axis",
            (Force::Normal, ModeKind::Bending) => {
                "the normal force acts along the rod's axis, not across it"
            }
            (_, ModeKind::Torsion) => "no force of the model has a moment about the rod's axis",
            (_, ModeKind::Ovalling) => {
                "no force of the model deforms the rod's cross-section (ovalling)"
            }
        }
    }
}

impl fmt::Display for Force {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Force::Tangential => "tangential",
            Force::Normal => "normal",
        })
    }
}

/// A frequency that may excite the compensator, with its measured amplitude.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Excitation {
    /// Where it was measured.
    pub source: Source,
    /// Harmonic number h ≥ 1 of the source's frequency.
    pub harmonic: u32,
    /// Frequency [Hz].
    pub frequency_hz: f64,
    /// Amplitude in the spectrum it was read from [units of the spectrum's signal].
    pub amplitude: f64,
    /// Amplitude relative to that spectrum's strongest peak [-].
    pub relative_amplitude: f64,
    /// Direction of the force it stands for.
    pub force: Force,
    /// User-facing name (from [`Excitation`]'s `Display`).
    pub label: String,
}

impl Excitation {
    /// An excitation; its label is made from the source and harmonic.
    pub fn new(
        source: Source,
        harmonic: u32,
        frequency_hz: f64,
        amplitude: f64,
        relative_amplitude: f64,
        force: Force,
    ) -> Self {
        let mut e = Excitation {
            source,
            harmonic,
            frequency_hz,
            amplitude,
            relative_amplitude,
            force,
            label: String::new(),
        };
        e.label = e.to_string();
        e
    }

    /// The paper's own reading (the raw spectrum's largest bin).
    pub fn is_raw(&self) -> bool {
        self.source == Source::RawPeak
    }
}

impl fmt::Display for Excitation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.source {
            Source::BlockNatural => f.write_str("block natural frequency f_n")?,
            Source::AnalysedPeak { rank } => write!(f, "analysed peak {rank}")?,
            Source::RawPeak => f.write_str("raw peak (the paper's reading)")?,
        }
        if self.harmonic > 1 {
            write!(f, " ×{}", self.harmonic)?;
        }
        Ok(())
    }
}

/// The verdict of one excitation–mode pair.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Verdict {
    /// Within the margin of a mode the excitation can drive.
    Resonant,
    /// Outside the margin but within twice it: not resonant by the rule, yet close
    /// enough that the amplification, not the word, should decide.
    NearMargin,
    /// Beyond twice the margin.
    Clear,
    /// The excitation's force cannot drive this kind of mode.
    NotDriven,
}

impl fmt::Display for Verdict {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Verdict::Resonant => "resonant",
            Verdict::NearMargin => "near the margin",
            Verdict::Clear => "clear",
            Verdict::NotDriven => "not driven",
        })
    }
}

/// One excitation against one mode.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Row {
    /// Index of the excitation in `Results::excitations` (0-based).
    pub excitation_index: usize,
    /// The excitation's label.
    pub excitation: String,
    /// Its frequency [Hz].
    pub excitation_hz: f64,
    /// Its amplitude relative to the strongest peak of its spectrum [-].
    pub relative_amplitude: f64,
    /// Mode index (1-based, ascending over all kinds; `Results::modes[mode_index − 1]`).
    pub mode_index: usize,
    /// Mode kind.
    pub mode_kind: ModeKind,
    /// Mode frequency [Hz].
    pub mode_hz: f64,
    /// f_exc / f_mode [-].
    pub ratio: f64,
    /// (f_exc − f_mode) / f_mode [%].
    pub margin_percent: f64,
    /// SDOF dynamic amplification with the compensator's damping ratio [-].
    pub amplification: f64,
    /// Resonant (|margin| ≤ the margin), near the margin (≤ twice it), clear, or not
    /// driven.
    pub verdict: Verdict,
    /// Why the excitation's force can or cannot drive this mode.
    pub drive: &'static str,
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

/// The table of every excitation against every mode; `compensator_zeta` is the
/// compensator's modal damping ratio [-].
pub fn table(
    excitations: &[Excitation],
    modes: &[Mode],
    compensator_zeta: f64,
    margin_percent: f64,
) -> Vec<Row> {
    let mut rows = Vec::with_capacity(excitations.len() * modes.len());
    for (i, e) in excitations.iter().enumerate() {
        for m in modes {
            let ratio = e.frequency_hz / m.frequency_hz;
            let margin = (ratio - 1.0) * 100.0;
            let verdict = if !e.force.drives(m.kind) {
                Verdict::NotDriven
            } else if margin.abs() <= margin_percent {
                Verdict::Resonant
            } else if margin.abs() <= 2.0 * margin_percent {
                Verdict::NearMargin
            } else {
                Verdict::Clear
            };
            rows.push(Row {
                excitation_index: i,
                excitation: e.label.clone(),
                excitation_hz: e.frequency_hz,
                relative_amplitude: e.relative_amplitude,
                mode_index: m.index,
                mode_kind: m.kind,
                mode_hz: m.frequency_hz,
                ratio,
                margin_percent: margin,
                amplification: amplification(ratio, compensator_zeta),
                verdict,
                drive: e.force.reason(m.kind),
            });
        }
    }
    rows
}

/// Half-width of the window in which a line is looked for at `f_hz` [Hz]: the Hann
/// main lobe's 2/T plus 0.5 % of f for the spread of the fundamental's estimate.
pub fn line_tolerance_hz(sp: &Reading, f_hz: f64) -> f64 {
    2.0 * sp.resolution_hz + 0.005 * f_hz
}

/// The harmonic number h ≥ 2 (up to 20) of `f0` that `f` is, if any.
fn harmonic_of(sp: &Reading, f: f64, f0: f64) -> Option<u32> {
    let h = (f / f0).round();
    ((2.0..=20.0).contains(&h) && (f - h * f0).abs() <= line_tolerance_hz(sp, f))
        .then_some(h as u32)
}

/// The measured excitations (see [`physics::resonance`] for the rule). Analysed peaks
/// that are harmonics of a lower analysed peak are listed as that peak's harmonics, but for
/// one at the block's own frequency f_n: that is its ring.
pub fn excitations(sp: &Reading, natural_frequency_hz: f64) -> Vec<Excitation> {
    let top = sp.peaks.first().map_or(0.0, |p| p.amplitude);
    let rel = |a: f64| if top > 0.0 { a / top } else { 0.0 };
    let taken = |out: &[Excitation], f: f64| {
        out.iter()
            .any(|e| (e.frequency_hz - f).abs() <= line_tolerance_hz(sp, f))
    };
    // Non-drift peaks from the lowest frequency up, each with its rank.
    let mut peaks: Vec<(usize, &numerics::spectrum::Peak)> = sp
        .peaks
        .iter()
        .enumerate()
        .filter(|(_, p)| !p.drift)
        .map(|(i, p)| (i + 1, p))
        .collect();
    peaks.sort_by(|a, b| a.1.freq_hz.total_cmp(&b.1.freq_hz));
    let mut out: Vec<Excitation> = Vec::new();
    let mut fundamentals: Vec<(Source, f64)> = Vec::new();
    for (rank, p) in peaks {
        if taken(&out, p.freq_hz) {
            continue;
        }
        // A peak at the block's own frequency is its ring, not a harmonic of a lower
        // peak (a short record's trend leakage at f_n/5 made f_n "×5" of it).
        let own = (p.freq_hz - natural_frequency_hz).abs() <= line_tolerance_hz(sp, p.freq_hz);
        let base = fundamentals
            .iter()
            .filter(|_| !own)
            .find_map(|&(src, f0)| harmonic_of(sp, p.freq_hz, f0).map(|h| (src, h)));
        let (source, h) = base.unwrap_or((Source::AnalysedPeak { rank }, 1));
        if h == 1 {
            fundamentals.push((source, p.freq_hz));
        }
        out.push(Excitation::new(
            source,
            h,
            p.freq_hz,
            p.amplitude,
            rel(p.amplitude),
            Force::Tangential,
        ));
    }
    for (source, f) in fundamentals.clone() {
        for h in 2..=MAX_HARMONIC {
            let fh = f * f64::from(h);
            if taken(&out, fh) {
                continue;
            }
            let line = sp
                .analysed
                .line_near(fh, line_tolerance_hz(sp, fh), sp.record_s);
            if let Some(l) = line.filter(|l| rel(l.amplitude) >= MIN_RELATIVE_AMPLITUDE) {
                out.push(Excitation::new(
                    source,
                    h,
                    l.freq_hz,
                    l.amplitude,
                    rel(l.amplitude),
                    Force::Tangential,
                ));
            }
        }
    }
    let fn_hz = natural_frequency_hz;
    let is_harmonic = fundamentals
        .iter()
        .any(|&(_, f0)| harmonic_of(sp, fn_hz, f0).is_some());
    // A record of fewer than DRIFT_PERIODS periods of f_n cannot resolve it: the
    // tolerance 2/T then spans f_n several times over, and the line within it is the
    // window's or the transient's own (a 10 ms record put "f_n" at 173 Hz for 113).
    let resolved = |f: f64| f * sp.record_s >= DRIFT_PERIODS;
    if !taken(&out, fn_hz) && !is_harmonic && resolved(fn_hz) {
        let line = sp
            .analysed
            .line_near(fn_hz, line_tolerance_hz(sp, fn_hz), sp.record_s);
        if let Some(l) =
            line.filter(|l| rel(l.amplitude) >= MIN_RELATIVE_AMPLITUDE && resolved(l.freq_hz))
        {
            out.push(Excitation::new(
                Source::BlockNatural,
                1,
                l.freq_hz,
                l.amplitude,
                rel(l.amplitude),
                Force::Tangential,
            ));
        }
    }
    out.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    // A raw peak of round-off (the signal constant to rounding) is no frequency to set
    // against a mode.
    if !sp.raw_peak_round_off {
        out.push(Excitation::new(
            Source::RawPeak,
            1,
            sp.raw_peak.freq_hz,
            sp.raw_peak.amplitude,
            1.0,
            Force::Tangential,
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mode(index: usize, f: f64, kind: ModeKind) -> Mode {
        Mode {
            index,
            frequency_hz: f,
            kind,
            order: 1,
            shape: vec![],
        }
    }

    #[test]
    fn amplification_limits() {
        assert!((amplification(0.0, 0.02) - 1.0).abs() < 1e-15);
        assert!((amplification(1.0, 0.02) - 25.0).abs() < 1e-12);
        assert!((amplification(1.0, 0.005) - 100.0).abs() < 1e-10);
        assert_eq!(amplification(1.0, 0.0), AMPLIFICATION_CAP);
        assert!(amplification(10.0, 0.0) < 0.011);
    }

    #[test]
    fn tangential_excitations_drive_bending_only() {
        let modes = [
            mode(1, 216.5, ModeKind::Bending),
            mode(2, 230.0, ModeKind::Torsion),
            mode(3, 240.0, ModeKind::Axial),
        ];
        let e = Excitation::new(
            Source::AnalysedPeak { rank: 1 },
            2,
            225.3,
            1e-3,
            0.5,
            Force::Tangential,
        );
        assert_eq!(e.label, "analysed peak 1 ×2");
        let rows = table(&[e], &modes, 0.005, 10.0);
        assert_eq!(rows[0].verdict, Verdict::Resonant);
        assert!((rows[0].margin_percent - 4.065).abs() < 0.01);
        assert!((rows[0].amplification - amplification(225.3 / 216.5, 0.005)).abs() < 1e-12);
        assert_eq!(rows[1].verdict, Verdict::NotDriven);
        assert_eq!(rows[2].verdict, Verdict::NotDriven);
        assert_eq!(rows[1].excitation_index, 0);
        let n = Excitation::new(Source::BlockNatural, 1, 240.0, 1.0, 1.0, Force::Normal);
        let rows = table(&[n], &modes, 0.005, 10.0);
        assert_eq!(
            rows.iter().map(|r| r.verdict).collect::<Vec<_>>(),
            [Verdict::NotDriven, Verdict::NotDriven, Verdict::Resonant]
        );
    }

    #[test]
    fn the_paper_reading_is_far_from_every_mode() {
        let modes = [mode(1, 216.5, ModeKind::Bending)];
        let far = table(
            &[Excitation::new(
                Source::RawPeak,
                1,
                0.3531,
                5.0,
                1.0,
                Force::Tangential,
            )],
            &modes,
            0.005,
            10.0,
        );
        assert_eq!(far[0].verdict, Verdict::Clear);
        assert_eq!(far[0].excitation, "raw peak (the paper's reading)");
    }

    #[test]
    fn within_twice_the_margin_is_near_it_not_clear() {
        let modes = [mode(1, 100.0, ModeKind::Bending)];
        let verdict = |f: f64| {
            let e = Excitation::new(Source::BlockNatural, 1, f, 1.0, 1.0, Force::Tangential);
            table(&[e], &modes, 0.005, 10.0)[0].verdict
        };
        assert_eq!(verdict(109.9), Verdict::Resonant);
        assert_eq!(verdict(88.3), Verdict::NearMargin); // −11.7 %
        assert_eq!(verdict(120.0), Verdict::NearMargin);
        assert_eq!(verdict(120.1), Verdict::Clear);
        assert_eq!(verdict(79.0), Verdict::Clear);
    }
}
