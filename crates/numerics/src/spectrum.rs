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

/// Largest uniform record the spectrum stage accepts [samples] (duration × rate).
pub const MAX_SAMPLES: usize = 1 << 20;

/// Fewest samples the spectrum stage accepts.
pub const MIN_SAMPLES: usize = 16;
/// Most analysed peaks reported.
pub const MAX_PEAKS: usize = 3;
/// Analysed peaks smaller than this fraction of the largest are ignored.
pub const PEAK_FLOOR: f64 = 0.1;
/// Amplitudes at or below this fraction of the record's largest magnitude are round-off
/// [-]: a record that is constant to rounding (a friction force at a constant μ and N)
/// still has a largest bin above DC, some 10⁻¹⁶ of its level, at no frequency at all.
pub const ROUND_OFF_FRACTION: f64 = 1e-12;

/// A single-sided amplitude spectrum.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Spectrum {
    /// Bin spacing [Hz].
    pub bin_hz: f64,
    /// Amplitude of each bin [signal units], bin k at k · `bin_hz`.
    pub amplitude: Vec<f64>,
}

/// How far a line must stand above the leakage floor around it to count [-] (20 dB).
pub const LINE_PROMINENCE: f64 = 10.0;
/// Half-width of the band whose median is the leakage floor, as a fraction of f [-].
pub const FLOOR_BAND: f64 = 0.2;
/// Fewest bins on each side of the search window that the floor's band spans.
pub const FLOOR_MIN_BINS: usize = 8;

/// A spectral line found near a frequency, with the floor it stands on.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Line {
    /// Interpolated frequency [Hz].
    pub freq_hz: f64,
    /// Interpolated amplitude [signal units].
    pub amplitude: f64,
    /// Leakage floor: the median of the local maxima (the window's sidelobes) in the band
    /// around the line, the line's own window excluded [signal units].
    pub floor: f64,
}

impl Spectrum {
    /// Frequency of bin `k` [Hz].
    pub fn freq_hz(&self, k: usize) -> f64 {
        k as f64 * self.bin_hz
    }

    /// The line near `f_hz`, if the spectrum has one that stands clearly above its
    /// leakage floor.
    ///
    /// ```text
    /// window  W = [f − tol, f + tol]
    /// line    the largest bin in W, which must be a local maximum inside W (not its edge)
    /// floor   median of the local maxima (the sidelobes) in [f − b, f + b] outside W,
    ///         b = max(0.2 f, tol + 8 bins)
    /// listed  if  A_line ≥ LINE_PROMINENCE · floor   (20 dB above the floor)
    /// ```
    /// A smooth tail (window leakage of a line elsewhere, or a broadband decay) has its
    /// largest value at an edge of W, or no more than a few times its neighbours: it is
    /// no line. `record_s` gives the peak its periods in the record.
    pub fn line_near(&self, f_hz: f64, tol_hz: f64, record_s: f64) -> Option<Line> {
        let a = &self.amplitude;
        if !(f_hz > 0.0 && tol_hz > 0.0 && self.bin_hz > 0.0) || a.len() < 3 {
            return None;
        }
        let bin = |f: f64| (f / self.bin_hz).round().max(0.0) as usize;
        let (lo, hi) = (bin(f_hz - tol_hz).max(1), bin(f_hz + tol_hz));
        if hi + 1 >= a.len() || hi <= lo {
            return None;
        }
        let k = (lo..=hi).max_by(|&i, &j| a[i].total_cmp(&a[j]))?;
        if k == lo || k == hi || !(a[k] > a[k - 1] && a[k] >= a[k + 1]) {
            return None;
        }
        let half = (FLOOR_BAND * f_hz).max(tol_hz + FLOOR_MIN_BINS as f64 * self.bin_hz);
        let (b_lo, b_hi) = (bin(f_hz - half).max(1), bin(f_hz + half).min(a.len() - 1));
        // The leakage floor is the level of the band's sidelobes: its local maxima.
        let mut band: Vec<f64> = (b_lo.max(1)..=b_hi.min(a.len() - 2))
            .filter(|&i| (i < lo || i > hi) && a[i] > a[i - 1] && a[i] >= a[i + 1])
            .map(|i| a[i])
            .collect();
        if band.is_empty() {
            return None;
        }
        band.sort_by(f64::total_cmp);
        let floor = band[band.len() / 2];
        let p = interpolate(self, k, record_s);
        (p.amplitude >= LINE_PROMINENCE * floor && p.amplitude > 0.0).then_some(Line {
            freq_hz: p.freq_hz,
            amplitude: p.amplitude,
            floor,
        })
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
    /// The raw peak holds round-off only (at most [`ROUND_OFF_FRACTION`] of the
    /// record's largest magnitude): the signal is constant to rounding, and the peak's
    /// frequency means nothing.
    pub raw_peak_round_off: bool,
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
    /// The Hann window of the last record's length.
    hann: Vec<f64>,
    /// The detrended, windowed record.
    windowed: Vec<f64>,
}

impl Default for Analyser {
    fn default() -> Self {
        Analyser {
            planner: RealFftPlanner::new(),
            input: Vec::new(),
            output: Vec::new(),
            scratch: Vec::new(),
            hann: Vec::new(),
            windowed: Vec::new(),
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
        // The output and the scratch keep the largest length asked for: the transform
        // writes every bin it returns, so a switch between the two readings' lengths
        // fills nothing (growing the output filled 18 600 complex zeros at each switch
        // on the paper preset: 0.3 M of a stiffness move's 22.5 M instructions).
        let bins = plan.complex_len();
        if self.output.len() < bins {
            self.output.resize(bins, Complex::new(0.0, 0.0));
        }
        if self.scratch.len() < plan.get_scratch_len() {
            self.scratch
                .resize(plan.get_scratch_len(), Complex::new(0.0, 0.0));
        }
        let output = &mut self.output[..bins];
        // Lengths are set from the plan just above, so processing cannot fail.
        if plan
            .process_with_scratch(&mut self.input, output, &mut self.scratch)
            .is_err()
        {
            output.iter_mut().for_each(|c| *c = Complex::new(0.0, 0.0));
        }
        &self.output[..bins]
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
                sample_rate_hz,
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
        let round_off = ROUND_OFF_FRACTION * x.iter().fold(0.0f64, |a, v| a.max(v.abs()));

        if self.hann.len() != l {
            self.hann = hann_window(l);
        }
        let mut windowed = std::mem::take(&mut self.windowed);
        hann_detrended_into(x, &self.hann, &mut windowed);
        let nfft = (2 * l).next_power_of_two();
        let amplitude = single_sided(self.dft(&windowed, nfft), nfft, l as f64 / 2.0);
        self.windowed = windowed;
        let analysed = Spectrum {
            bin_hz: sample_rate_hz / nfft as f64,
            amplitude,
        };
        let min_peak_hz = 2.0 * resolution_hz;
        let peaks = find_peaks(
            &analysed,
            min_peak_hz,
            3.0 * resolution_hz,
            record_s,
            round_off,
        );

        Ok(Reading {
            samples: l,
            record_s,
            resolution_hz,
            sample_rate_hz,
            raw,
            raw_peak,
            raw_peak_in_first_bin: bin == 1,
            raw_peak_round_off: !(amp > round_off),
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
    // √(re² + im²): `norm` is `hypot`, several times slower, and a spectrum of finite
    // samples cannot overflow here. Every bin doubled but DC and (even nfft) Nyquist,
    // which the fix-up below halves back exactly.
    let mut out: Vec<f64> = spec[..=half]
        .iter()
        .map(|c| 2.0 * ((c.re * c.re + c.im * c.im).sqrt() / gain))
        .collect();
    out[0] *= 0.5;
    if nfft.is_multiple_of(2) && half > 0 {
        out[half] *= 0.5;
    }
    out
}

/// Order of the least-squares polynomial removed before windowing.
pub const DETREND_ORDER: usize = 3;

/// Removes the least-squares polynomial of degree [`DETREND_ORDER`] (the slow drift of
/// a braking record: the wheel's ramp and the quasi-static deflection), then applies a
/// periodic Hann window.
pub fn hann_detrended(x: &[f64]) -> Vec<f64> {
    let mut out = Vec::new();
    hann_detrended_into(x, &hann_window(x.len()), &mut out);
    out
}

/// The periodic Hann window 0.5 (1 − cos(2π i / n)), cos by rotation (no trig per
/// sample).
fn hann_window(n: usize) -> Vec<f64> {
    let (sin_w, cos_w) = (std::f64::consts::TAU / n as f64).sin_cos();
    let (mut c, mut sn) = (1.0f64, 0.0f64);
    (0..n)
        .map(|_| {
            let w = 0.5 * (1.0 - c);
            (c, sn) = (c * cos_w - sn * sin_w, sn * cos_w + c * sin_w);
            w
        })
        .collect()
}

/// [`hann_detrended`] of `x` with its window `hann` (of the same length) into `out`.
fn hann_detrended_into(x: &[f64], hann: &[f64], out: &mut Vec<f64>) {
    const P: usize = DETREND_ORDER + 1;
    let n = x.len();
    out.clear();
    if n < 2 * P {
        out.extend_from_slice(x);
        return;
    }
    // Normal equations of the fit in s ∈ [−1, 1] (well conditioned for degree 3):
    // G c = r with G_jk = Σ s^(j+k), r_j = Σ s^j x. The powers by a shallow tree, so
    // that the sums are not one long chain of dependent products.
    let scale = 2.0 / (n - 1) as f64;
    let mut moments = [0.0; 2 * P - 1];
    let mut rhs = [0.0; P];
    for (i, &v) in x.iter().enumerate() {
        let s = i as f64 * scale - 1.0;
        let s2 = s * s;
        let s3 = s2 * s;
        let s4 = s2 * s2;
        let p = [1.0, s, s2, s3, s4, s4 * s, s3 * s3];
        for (m, pk) in moments.iter_mut().zip(p) {
            *m += pk;
        }
        for (r, pk) in rhs.iter_mut().zip(p) {
            *r += pk * v;
        }
    }
    let g = nalgebra::SMatrix::<f64, P, P>::from_fn(|j, k| moments[j + k]);
    let coef: [f64; P] = g.cholesky().map_or([0.0; P], |ch| {
        let sol = ch.solve(&nalgebra::SVector::<f64, P>::from_column_slice(&rhs));
        std::array::from_fn(|k| sol[k])
    });
    out.extend(x.iter().zip(hann).enumerate().map(|(i, (&v, &w))| {
        let s = i as f64 * scale - 1.0;
        (v - horner(&coef, s)) * w
    }));
}

#[inline]
fn horner(coef: &[f64], s: f64) -> f64 {
    coef.iter().rev().fold(0.0, |acc, ck| acc * s + ck)
}

/// Local maxima at f ≥ `min_hz` and above `round_off`, largest first, at least
/// `separation_hz` apart, refined by log-parabolic interpolation.
fn find_peaks(
    s: &Spectrum,
    min_hz: f64,
    separation_hz: f64,
    record_s: f64,
    round_off: f64,
) -> Vec<Peak> {
    let a = &s.amplitude;
    let first = ((min_hz / s.bin_hz).ceil() as usize).max(1);
    let maxima =
        || (first..a.len().saturating_sub(1)).filter(|&k| a[k] > a[k - 1] && a[k] >= a[k + 1]);
    let top = maxima().fold(0.0f64, |t, k| t.max(a[k]));
    if !(top > 0.0 && top > round_off) {
        return Vec::new();
    }
    // Only maxima above the floor can be reported: sorting just those (stably, largest
    // first) gives the same order as sorting all, for a fraction of the work.
    let mut cands: Vec<usize> = maxima()
        .filter(|&k| a[k] >= PEAK_FLOOR * top && a[k] > round_off)
        .collect();
    cands.sort_by(|&i, &j| a[j].total_cmp(&a[i]));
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
    fn a_record_constant_to_rounding_has_a_raw_peak_of_round_off_and_no_analysed_one() {
        // A constant force (with a last-bit wobble) and a constant 0: their largest bins
        // above DC are the transform's rounding; a 10⁻⁹ tone on the same level is not.
        let fs = 10_000.0;
        let level = 2854.3;
        let flat: Vec<f64> = (0..28_320)
            .map(|i| {
                if i % 7 == 0 {
                    level * (1.0 + f64::EPSILON)
                } else {
                    level
                }
            })
            .collect();
        let tone: Vec<f64> = (0..28_320)
            .map(|i| level + 1e-9 * level * (std::f64::consts::TAU * 50.0 * i as f64 / fs).sin())
            .collect();
        for (x, round_off) in [(flat, true), (vec![0.0; 4096], true), (tone, false)] {
            let r = Analyser::default().analyse(&x, fs).unwrap();
            assert_eq!(r.raw_peak_round_off, round_off, "{:?}", r.raw_peak);
            assert_eq!(r.peaks.is_empty(), round_off, "{:?}", r.peaks);
        }
    }

    #[test]
    fn lines_are_found_where_there_are_tones_and_not_on_a_decaying_tail() {
        // Tones at 50 Hz (1.0) and 100 Hz (0.01, 40 dB down) and none at 150 Hz.
        let fs = 2000.0;
        let x: Vec<f64> = (0..4000)
            .map(|i| {
                let t = i as f64 / fs;
                (std::f64::consts::TAU * 50.0 * t).sin()
                    + 0.01 * (std::f64::consts::TAU * 100.0 * t).sin()
            })
            .collect();
        let r = Analyser::default().analyse(&x, fs).unwrap();
        let tol = 2.0 * r.resolution_hz;
        let l2 = r.analysed.line_near(100.0, tol, r.record_s).unwrap();
        assert!(
            (l2.freq_hz - 100.0).abs() < 0.05 && (l2.amplitude - 0.01).abs() < 2e-4,
            "{l2:?}"
        );
        assert!(r.analysed.line_near(150.0, tol, r.record_s).is_none());
        // A decaying ring-down under the Hann window: a line at f only, no harmonics.
        let ring: Vec<f64> = (0..28_320)
            .map(|i| {
                let t = i as f64 / 10_000.0;
                (-t / 0.07).exp() * (std::f64::consts::TAU * 112.6 * t).sin()
            })
            .collect();
        let r = Analyser::default().analyse(&ring, 10_000.0).unwrap();
        let tol = 2.0 * r.resolution_hz;
        assert!(
            (r.peaks[0].freq_hz - 112.6).abs() < 0.05,
            "{:?}",
            r.peaks[0]
        );
        for h in 2..=4 {
            let f = 112.6 * h as f64;
            assert!(
                r.analysed
                    .line_near(f, tol + 0.005 * f, r.record_s)
                    .is_none(),
                "h = {h}"
            );
        }
    }

    #[test]
    fn too_short_is_an_error() {
        assert!(matches!(
            Analyser::default().analyse(&[1.0; 4], 10.0),
            Err(SpectrumError::TooShort { .. })
        ));
    }
}
