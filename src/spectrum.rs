//! Single-sided amplitude spectra of a uniformly sampled record, in two readings.
//!
//! ```text
//! X_k = Σ_{n=0}^{L−1} x_n e^{−2πi kn/L}          (forward DFT, unnormalised, as RustFFT)
//! A_k = |X_k| / L      for k = 0 and k = L/2 (L even)
//! A_k = 2 |X_k| / L    for 0 < k < L/2          (MATLAB's "P1", single-sided amplitude)
//! f_k = k f_s / L,     resolution Δf = f_s / L = 1/T
//! ```
//! * **raw** — the paper's reading: rectangular window, no detrend, no zero-padding,
//!   peak = the largest bin above DC, reported at its bin frequency. When that is bin 1
//!   the "dominant frequency" is 1/T, the length of the record, not a vibration.
//! * **analysed** — cubic least-squares detrend (the wheel's ramp and the slow
//!   quasi-static drift), periodic Hann window (amplitude corrected by its
//!   coherent gain Σw = L/2), zero-padded to a power of two ≥ 2L, peaks searched only at
//!   f ≥ 2/T, each refined by a parabola through the log-amplitudes of the three
//!   highest bins (exact for a Gaussian, within a small fraction of a bin for Hann).

use realfft::num_complex::Complex;
use realfft::RealFftPlanner;
use serde::Serialize;

use crate::error::SpectrumError;

/// Fewest samples the spectrum stage accepts.
pub const MIN_SAMPLES: usize = 16;
/// Most analysed peaks reported.
pub const MAX_PEAKS: usize = 3;
/// Analysed peaks smaller than this fraction of the largest are ignored.
pub const PEAK_FLOOR: f64 = 0.1;

/// A single-sided amplitude spectrum.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Spectrum {
    /// Bin spacing [Hz].
    pub bin_hz: f64,
    /// Amplitude of each bin [signal units], bin k at k · `bin_hz`.
    pub amplitude: Vec<f64>,
}

impl Spectrum {
    /// Frequency of bin `k` [Hz].
    pub fn freq_hz(&self, k: usize) -> f64 {
        k as f64 * self.bin_hz
    }
}

/// A spectral peak.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Peak {
    /// Frequency [Hz] (bin frequency for raw, interpolated for analysed).
    pub freq_hz: f64,
    /// Amplitude [signal units].
    pub amplitude: f64,
    /// Bin index in its spectrum.
    pub bin: usize,
    /// Periods of this frequency in the record, f · T [-].
    pub periods_in_record: f64,
    /// Fewer than [`DRIFT_PERIODS`] periods in the record: slow drift, not a vibration
    /// the record resolves.
    pub drift: bool,
}

/// Peaks with fewer periods than this in the record are flagged as drift.
pub const DRIFT_PERIODS: f64 = 5.0;

impl Peak {
    fn new(freq_hz: f64, amplitude: f64, bin: usize, record_s: f64) -> Self {
        let periods_in_record = freq_hz * record_s;
        Peak {
            freq_hz,
            amplitude,
            bin,
            periods_in_record,
            drift: periods_in_record < DRIFT_PERIODS,
        }
    }
}

/// Both readings of one record.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Reading {
    /// Samples L.
    pub samples: usize,
    /// Record length T = L / f_s [s].
    pub record_s: f64,
    /// Frequency resolution 1/T [Hz].
    pub resolution_hz: f64,
    /// Sample rate [Hz].
    pub sample_rate_hz: f64,
    /// The paper's spectrum (rectangular, no detrend, no padding).
    #[serde(skip)]
    pub raw: Spectrum,
    /// Largest raw bin above DC.
    pub raw_peak: Peak,
    /// The raw peak sits in bin 1: a record-length artifact.
    pub raw_peak_in_first_bin: bool,
    /// Detrended, Hann-windowed, zero-padded spectrum.
    #[serde(skip)]
    pub analysed: Spectrum,
    /// Lowest frequency searched for analysed peaks, 2/T [Hz].
    pub min_peak_hz: f64,
    /// Analysed peaks, largest first (empty if the detrended signal is flat).
    pub peaks: Vec<Peak>,
}

impl Reading {
    /// CSV of both spectra in long form: `reading,f_hz,amplitude`.
    pub fn to_csv(&self) -> String {
        use std::fmt::Write;
        let mut out = String::from("reading,f_hz,amplitude\n");
        for (name, s) in [("raw", &self.raw), ("analysed", &self.analysed)] {
            for (k, a) in s.amplitude.iter().enumerate() {
                let _ = writeln!(out, "{name},{},{a:e}", s.freq_hz(k));
            }
        }
        out
    }
}

/// Plans and buffers reused across records (keep one per thread or page).
pub struct Analyser {
    planner: RealFftPlanner<f64>,
    input: Vec<f64>,
    output: Vec<Complex<f64>>,
    scratch: Vec<Complex<f64>>,
}

impl Default for Analyser {
    fn default() -> Self {
        Analyser {
            planner: RealFftPlanner::new(),
            input: Vec::new(),
            output: Vec::new(),
            scratch: Vec::new(),
        }
    }
}

impl std::fmt::Debug for Analyser {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Analyser")
    }
}

impl Analyser {
    /// Unnormalised forward DFT of `x` zero-padded to `nfft` ≥ len(x): bins 0…nfft/2.
    pub fn dft(&mut self, x: &[f64], nfft: usize) -> &[Complex<f64>] {
        let plan = self.planner.plan_fft_forward(nfft);
        self.input.clear();
        self.input.extend_from_slice(x);
        self.input.resize(nfft, 0.0);
        self.output
            .resize(plan.complex_len(), Complex::new(0.0, 0.0));
        self.scratch
            .resize(plan.get_scratch_len(), Complex::new(0.0, 0.0));
        // Lengths are set from the plan just above, so processing cannot fail.
        if plan
            .process_with_scratch(&mut self.input, &mut self.output, &mut self.scratch)
            .is_err()
        {
            self.output
                .iter_mut()
                .for_each(|c| *c = Complex::new(0.0, 0.0));
        }
        &self.output
    }

    /// MATLAB-style single-sided amplitude of `x` at `sample_rate_hz`, no window, no
    /// padding (bins 0…⌊L/2⌋).
    pub fn amplitude(&mut self, x: &[f64], sample_rate_hz: f64) -> Spectrum {
        let l = x.len();
        let spec = self.dft(x, l);
        let amplitude = single_sided(spec, l, l as f64);
        Spectrum {
            bin_hz: sample_rate_hz / l as f64,
            amplitude,
        }
    }

    /// Both readings of `x` sampled at `sample_rate_hz`.
    pub fn analyse(&mut self, x: &[f64], sample_rate_hz: f64) -> Result<Reading, SpectrumError> {
        let l = x.len();
        let record_s = l as f64 / sample_rate_hz;
        if l < MIN_SAMPLES {
            return Err(SpectrumError::TooShort {
                samples: l,
                duration_s: record_s,
                min: MIN_SAMPLES,
            });
        }
        if x.iter().any(|v| !v.is_finite()) {
            return Err(SpectrumError::NonFinite);
        }
        let resolution_hz = sample_rate_hz / l as f64;

        let raw = self.amplitude(x, sample_rate_hz);
        let (bin, amp) = raw.amplitude.iter().enumerate().skip(1).fold(
            (1, f64::NEG_INFINITY),
            |best, (k, &a)| if a > best.1 { (k, a) } else { best },
        );
        let raw_peak = Peak::new(raw.freq_hz(bin), amp, bin, record_s);

        let windowed = hann_detrended(x);
        let nfft = (2 * l).next_power_of_two();
        let spec = self.dft(&windowed, nfft);
        let analysed = Spectrum {
            bin_hz: sample_rate_hz / nfft as f64,
            amplitude: single_sided(spec, nfft, l as f64 / 2.0),
        };
        let min_peak_hz = 2.0 * resolution_hz;
        let peaks = find_peaks(&analysed, min_peak_hz, 3.0 * resolution_hz, record_s);

        Ok(Reading {
            samples: l,
            record_s,
            resolution_hz,
            sample_rate_hz,
            raw,
            raw_peak,
            raw_peak_in_first_bin: bin == 1,
            analysed,
            min_peak_hz,
            peaks,
        })
    }
}

/// Single-sided amplitudes of a DFT of length `nfft`, normalised by `gain` (L for a
/// rectangular window, Σw for a window).
fn single_sided(spec: &[Complex<f64>], nfft: usize, gain: f64) -> Vec<f64> {
    let half = nfft / 2;
    (0..=half)
        .map(|k| {
            let a = spec[k].norm() / gain;
            if k == 0 || (nfft.is_multiple_of(2) && k == half) {
                a
            } else {
                2.0 * a
            }
        })
        .collect()
}

/// Order of the least-squares polynomial removed before windowing.
pub const DETREND_ORDER: usize = 3;

/// Removes the least-squares polynomial of degree [`DETREND_ORDER`] (the slow drift of
/// a braking record: the wheel's ramp and the quasi-static deflection), then applies a
/// periodic Hann window.
pub fn hann_detrended(x: &[f64]) -> Vec<f64> {
    const P: usize = DETREND_ORDER + 1;
    let n = x.len();
    if n < 2 * P {
        return x.to_vec();
    }
    // Normal equations of the fit in s ∈ [−1, 1] (well conditioned for degree 3):
    // G c = r with G_jk = Σ s^(j+k), r_j = Σ s^j x.
    let scale = 2.0 / (n - 1) as f64;
    let mut moments = [0.0; 2 * P - 1];
    let mut rhs = [0.0; P];
    for (i, &v) in x.iter().enumerate() {
        let s = i as f64 * scale - 1.0;
        let mut p = 1.0;
        for (k, m) in moments.iter_mut().enumerate() {
            *m += p;
            if k < P {
                rhs[k] += p * v;
            }
            p *= s;
        }
    }
    let g = nalgebra::SMatrix::<f64, P, P>::from_fn(|j, k| moments[j + k]);
    let coef: [f64; P] = g.cholesky().map_or([0.0; P], |ch| {
        let sol = ch.solve(&nalgebra::SVector::<f64, P>::from_column_slice(&rhs));
        std::array::from_fn(|k| sol[k])
    });
    // Hann window 0.5 (1 − cos(2π i / n)) with cos by rotation: no trig per sample.
    let (sin_w, cos_w) = (std::f64::consts::TAU / n as f64).sin_cos();
    let (mut c, mut sn) = (1.0f64, 0.0f64);
    x.iter()
        .enumerate()
        .map(|(i, &v)| {
            let s = i as f64 * scale - 1.0;
            let trend = horner(&coef, s);
            let out = (v - trend) * 0.5 * (1.0 - c);
            (c, sn) = (c * cos_w - sn * sin_w, sn * cos_w + c * sin_w);
            out
        })
        .collect()
}

#[inline]
fn horner(coef: &[f64], s: f64) -> f64 {
    coef.iter().rev().fold(0.0, |acc, ck| acc * s + ck)
}

/// Local maxima at f ≥ `min_hz`, largest first, at least `separation_hz` apart, refined
/// by log-parabolic interpolation.
fn find_peaks(s: &Spectrum, min_hz: f64, separation_hz: f64, record_s: f64) -> Vec<Peak> {
    let a = &s.amplitude;
    let first = ((min_hz / s.bin_hz).ceil() as usize).max(1);
    let mut cands: Vec<usize> = (first..a.len().saturating_sub(1))
        .filter(|&k| a[k] > a[k - 1] && a[k] >= a[k + 1])
        .collect();
    cands.sort_by(|&i, &j| a[j].total_cmp(&a[i]));
    let top = cands.first().map_or(0.0, |&k| a[k]);
    if !(top > 0.0) {
        return Vec::new();
    }
    let mut out: Vec<Peak> = Vec::new();
    for k in cands {
        if a[k] < PEAK_FLOOR * top || out.len() == MAX_PEAKS {
            break;
        }
        let p = interpolate(s, k, record_s);
        if out
            .iter()
            .all(|q| (q.freq_hz - p.freq_hz).abs() >= separation_hz)
        {
            out.push(p);
        }
    }
    out
}

/// Parabola through ln A at bins k−1, k, k+1 (Gaussian interpolation).
fn interpolate(s: &Spectrum, k: usize, record_s: f64) -> Peak {
    let a = &s.amplitude;
    let (l, c, r) = (a[k - 1], a[k], a[k + 1]);
    if l <= 0.0 || r <= 0.0 {
        return Peak::new(s.freq_hz(k), c, k, record_s);
    }
    let (ll, lc, lr) = (l.ln(), c.ln(), r.ln());
    let den = ll - 2.0 * lc + lr;
    let delta = if den < 0.0 {
        (0.5 * (ll - lr) / den).clamp(-0.5, 0.5)
    } else {
        0.0
    };
    let amp = (lc - 0.25 * (ll - lr) * delta).exp();
    Peak::new((k as f64 + delta) * s.bin_hz, amp, k, record_s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ramp_peaks_in_the_first_bin_and_detrending_removes_it() {
        // A falling ramp like the wheel speed: raw peak at 1/T, analysed finds nothing.
        let fs = 1000.0;
        let x: Vec<f64> = (0..2832).map(|i| 11.11 - 3.92 * i as f64 / fs).collect();
        let r = Analyser::default().analyse(&x, fs).unwrap();
        assert_eq!(r.raw_peak.bin, 1);
        assert!(r.raw_peak_in_first_bin);
        assert!((r.raw_peak.freq_hz - 1.0 / 2.832).abs() < 1e-9);
        let top = r.peaks.first().map_or(0.0, |p| p.amplitude);
        assert!(top < 1e-9 * 5.0, "detrended ramp leaves {top}");
    }

    #[test]
    fn too_short_is_an_error() {
        assert!(matches!(
            Analyser::default().analyse(&[1.0; 4], 10.0),
            Err(SpectrumError::TooShort { .. })
        ));
    }
}
