//! Short-time Fourier transform of a braking record: how the block's line moves and
//! rings down through the stop.
//!
//! ```text
//! frame j     s_i = x[j·H + i],  i = 0 … n−1          n = round(window_s · f_s) samples
//! hop         H = max(1, round(n · (1 − overlap)))     samples
//! frames      J = ⌊(L − n)/H⌋ + 1                      (every frame lies inside the record)
//! centre      t_j = (j·H + n/2) / f_s                  (the periodic Hann window's centroid)
//! detrend     s'_i = s_i − (a + b·(i − (n−1)/2))       least-squares line of the frame
//! window      w_i = ½ (1 − cos(2π i / n))              periodic Hann, Σw = n/2
//! DFT         X_k = Σ_{i<n} s'_i w_i e^{−2πi k i / N}   N = next power of two ≥ 2n
//! amplitude   A_k = 2 |X_k| / Σw   (0 < k < N/2),   |X_k| / Σw   (k = 0, N/2)
//! dB          20 log₁₀ max(A_k, 10⁻¹⁰)                 re 1 signal unit, floor −200 dB
//! f_k         k f_s / N,   bin spacing Δf = f_s / N
//! ```
//! A stationary sine of amplitude A centred on a bin reads A (coherent-gain
//! normalisation [1, §IV]). Between bins the Hann window's scalloping (up to 1.4 dB at
//! half a natural bin, 0.36 dB at the quarter bin that 2× zero-padding leaves) is undone by
//! the ridge's interpolation, not in the grid.
//!
//! **Ridge.** In each frame the largest bin at f ≥ 2/window (two periods per window: the
//! frame's residual trend and the Hann window's own main lobe, ±2 natural bins around DC,
//! stay below it) is a ridge point only where it is a line: a local maximum inside the
//! band (not its lowest bin, where the leakage of a trend, falling with f, has its
//! largest value) standing at least 20 dB ([`RIDGE_FLOOR_RATIO`]) above the frame's
//! floor, the median of its amplitudes over the band — the rule the resonance table
//! applies to harmonics. A frame with no such line has no ridge point. It is refined by a parabola through the log-amplitudes of its two
//! neighbours (Gaussian interpolation [2]), then the frequency by two secant steps on the
//! ratio of the neighbours under the Hann kernel
//! W(d) = sinc(d)/(1 − d²) (d in natural bins 1/window [1, Eq. (29)]), and the amplitude
//! as A_k / W(d_k). A stationary sine reads its frequency to ~10⁻³ of a bin and its
//! amplitude to ~10⁻⁴ (the tests assert 0.5 % of a bin and 1 %).
//!
//! **Default window** ([`SpectrogramInput::default_for`]): n covers ten periods of the
//! expected line and at least 0.05 s, and at most a quarter of the record; 75 % overlap.
//! For the paper's 112.6 Hz line in a 2.832 s record at 10 kHz that is 0.0888 s
//! (888 samples, N = 2048, Δf = 4.88 Hz, the Hann main lobe ±22.5 Hz, well inside the
//! 112.6 Hz harmonic spacing) with a hop of 22.2 ms: 124 frames. The trade-off is the
//! ring-down: a decay of τ ≈ 0.07 s loses a factor e^{−n/(f_s τ)} ≈ 0.28 across one
//! window, but the Hann window's RMS duration is only 0.14 · window ≈ 12.5 ms ≪ τ, and an
//! exponential envelope reads e^{−t_j/τ} times a constant gain in every frame, so the
//! ridge's ln A falls with slope −1/τ exactly (to the negative-frequency image). A longer
//! window sharpens the line but smears a ring-down's start over more of its τ; a shorter
//! one holds fewer than ten periods and widens the main lobe past 50 Hz.
//!
//! References:
//! 1. F. J. Harris, "On the use of windows for harmonic analysis with the discrete
//!    Fourier transform", Proc. IEEE 66(1) (1978) 51–83, §IV (coherent gain, scalloping
//!    loss) and Eq. (29) (Hann kernel).
//! 2. M. Gasior, J. L. Gonzalez, "Improving FFT frequency measurement resolution by
//!    parabolic and Gaussian spectrum interpolation", AIP Conf. Proc. 732 (2004) 276–285.
//! 3. J. B. Allen, "Short term spectral analysis, synthesis, and modification by discrete
//!    Fourier transform", IEEE Trans. ASSP 25(3) (1977) 235–238 (the STFT by frames).

use std::sync::Arc;

use realfft::num_complex::Complex;
use realfft::{RealFftPlanner, RealToComplex};
use serde::Serialize;
use thiserror::Error;

use ridge::ridge_peak;

/// Fewest samples a frame may hold.
pub const MIN_WINDOW_SAMPLES: usize = 16;
/// Most samples a frame may hold (2²⁴: a 2²⁵-point FFT).
pub const MAX_WINDOW_SAMPLES: usize = 1 << 24;
/// Largest overlap fraction accepted [-].
pub const MAX_OVERLAP: f64 = 0.95;
/// Level that zero amplitude reads [dB re 1 signal unit].
pub const DB_FLOOR: f64 = -200.0;
/// Amplitude at [`DB_FLOOR`] [signal units].
const AMPLITUDE_FLOOR: f64 = 1e-10;
/// The ridge is searched at f ≥ this many periods per window, i.e. f ≥ 2/window_s.
pub const RIDGE_MIN_PERIODS: f64 = 2.0;
/// A ridge point stands at least this many times (20 dB) above its frame's floor, the
/// median amplitude over the ridge's band.
pub const RIDGE_FLOOR_RATIO: f64 = 10.0;
/// Periods of the expected line the default window holds [-].
pub const DEFAULT_PERIODS: f64 = 10.0;
/// Shortest default window [s].
pub const DEFAULT_MIN_WINDOW_S: f64 = 0.05;
/// Default window when no line is expected [s].
pub const DEFAULT_WINDOW_S: f64 = 0.1;
/// Default overlap of successive frames [-].
pub const DEFAULT_OVERLAP: f64 = 0.75;

/// The spectrogram's parameters or record are out of range.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SpectrogramError {
    /// A parameter is outside its range.
    #[error("{field} = {value} is out of range: it must be {range}")]
    OutOfRange {
        /// Field name with unit suffix.
        field: &'static str,
        /// The value given.
        value: f64,
        /// Allowed range with unit.
        range: &'static str,
    },
    /// The window holds too few samples at this sample rate.
    #[error("window_s = {window_s} s is {window_samples} samples at {sample_rate_hz} Hz; a frame needs at least {min} samples: lengthen window_s [s]")]
    WindowTooShort {
        /// Window asked for [s].
        window_s: f64,
        /// Samples it holds.
        window_samples: usize,
        /// Sample rate [Hz].
        sample_rate_hz: f64,
        /// Fewest samples accepted.
        min: usize,
    },
    /// The record is shorter than one window.
    #[error("the record has {samples} samples, fewer than one window of {window_samples}: shorten window_s [s] or give a longer record")]
    RecordTooShort {
        /// Samples in the record.
        samples: usize,
        /// Samples in one window.
        window_samples: usize,
    },
    /// A sample is NaN or infinite.
    #[error("sample {index} of the record is {value}: every sample must be finite")]
    NonFinite {
        /// Index of the first bad sample.
        index: usize,
        /// Its value.
        value: f64,
    },
}

/// Parameters of the short-time Fourier transform.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SpectrogramInput {
    /// Frame length [s], > 0 (rounded to whole samples, at least [`MIN_WINDOW_SAMPLES`]).
    pub window_s: f64,
    /// Overlap of successive frames as a fraction of the window [-], in [0, 0.95].
    pub overlap: f64,
    /// Sample rate of the record [Hz], > 0.
    pub sample_rate_hz: f64,
}

impl SpectrogramInput {
    /// Defaults that resolve a line near `f_hint_hz` [Hz] through a record of `record_s`
    /// [s] sampled at `sample_rate_hz` [Hz] (see the module doc): window =
    /// max(10/f_hint, 0.05 s), at most record/4; 75 % overlap. A hint that is not
    /// positive gives a 0.1 s window.
    pub fn default_for(record_s: f64, f_hint_hz: f64, sample_rate_hz: f64) -> Self {
        let mut window_s = if f_hint_hz > 0.0 && f_hint_hz.is_finite() {
            (DEFAULT_PERIODS / f_hint_hz).max(DEFAULT_MIN_WINDOW_S)
        } else {
            DEFAULT_WINDOW_S
        };
        if record_s > 0.0 && record_s.is_finite() {
            window_s = window_s.min(record_s / 4.0);
        }
        SpectrogramInput {
            window_s,
            overlap: DEFAULT_OVERLAP,
            sample_rate_hz,
        }
    }

    /// Checks each field's range; the error names the field, its unit and its range.
    pub fn validate(&self) -> Result<(), SpectrogramError> {
        check("window_s", self.window_s, self.window_s > 0.0, "> 0 s")?;
        check(
            "overlap",
            self.overlap,
            (0.0..=MAX_OVERLAP).contains(&self.overlap),
            "in [0, 0.95] (a fraction of the window)",
        )?;
        check(
            "sample_rate_hz",
            self.sample_rate_hz,
            self.sample_rate_hz > 0.0,
            "> 0 Hz",
        )
    }

    /// Samples per frame n and hop H, checked.
    pub fn frame_samples(&self) -> Result<(usize, usize), SpectrogramError> {
        self.validate()?;
        // A saturating cast: both factors are finite and positive.
        let n = (self.window_s * self.sample_rate_hz).round() as usize;
        if n < MIN_WINDOW_SAMPLES {
            return Err(SpectrogramError::WindowTooShort {
                window_s: self.window_s,
                window_samples: n,
                sample_rate_hz: self.sample_rate_hz,
                min: MIN_WINDOW_SAMPLES,
            });
        }
        if n > MAX_WINDOW_SAMPLES {
            return Err(SpectrogramError::OutOfRange {
                field: "window_s",
                value: self.window_s,
                range: "at most 2^24 samples at sample_rate_hz",
            });
        }
        let hop = ((n as f64 * (1.0 - self.overlap)).round() as usize).max(1);
        Ok((n, hop))
    }
}

fn check(
    field: &'static str,
    value: f64,
    ok: bool,
    range: &'static str,
) -> Result<(), SpectrogramError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(SpectrogramError::OutOfRange {
            field,
            value,
            range,
        })
    }
}

/// The dominant line of one frame.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct RidgePoint {
    /// Frame centre [s].
    pub t_s: f64,
    /// Interpolated frequency [Hz].
    pub f_hz: f64,
    /// Interpolated amplitude [signal units].
    pub amplitude: f64,
}

/// A spectrogram: frames × bins, row-major (frame j, bin k at `j * freqs_hz.len() + k`).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Spectrogram {
    /// Frame centres t_j [s].
    pub times_s: Vec<f64>,
    /// Bin frequencies f_k = k Δf [Hz], k = 0 … N/2.
    pub freqs_hz: Vec<f64>,
    /// Single-sided amplitude A_jk [signal units], frames × bins, row-major.
    pub amplitude: Vec<f64>,
    /// Frame length actually used, n / f_s [s].
    pub window_s: f64,
    /// Hop between frames, H / f_s [s].
    pub hop_s: f64,
    /// Bin spacing Δf = f_s / N [Hz].
    pub bin_hz: f64,
    /// Samples per frame n.
    pub window_samples: usize,
    /// FFT length N (zero-padded).
    pub nfft: usize,
    /// Lowest frequency the ridge is searched at, 2 / window_s [Hz].
    pub ridge_min_hz: f64,
    /// The dominant line of each frame (frames whose spectrum above `ridge_min_hz` is
    /// zero have none).
    pub ridge: Vec<RidgePoint>,
}

impl Spectrogram {
    /// Number of frames.
    pub fn frames(&self) -> usize {
        self.times_s.len()
    }

    /// Number of bins per frame.
    pub fn bins(&self) -> usize {
        self.freqs_hz.len()
    }

    /// Amplitudes of frame `j` [signal units] (empty past the last frame).
    pub fn frame(&self, j: usize) -> &[f64] {
        let b = self.bins();
        self.amplitude.get(j * b..(j + 1) * b).unwrap_or(&[])
    }

    /// 20 log₁₀ A_jk [dB re 1 signal unit], floored at [`DB_FLOOR`] ([`db`] of the
    /// amplitude; [`DB_FLOOR`] outside the grid). Computed on request, not stored: a
    /// plot needs it for the few hundred cells it draws, not for every bin.
    pub fn db_at(&self, j: usize, k: usize) -> f64 {
        let b = self.bins();
        if k >= b {
            return DB_FLOOR;
        }
        db(self.amplitude.get(j * b + k).copied().unwrap_or(0.0))
    }
}

/// 20 log₁₀ max(`a`, 10⁻¹⁰) [dB re 1 signal unit], floored at [`DB_FLOOR`]: the level
/// of an amplitude `a` [signal units] (within 10⁻¹² dB of `f64::log10`).
pub fn db(a: f64) -> f64 {
    db_re_1(a)
}

/// Number of frames of n samples at hop H in L samples: ⌊(L − n)/H⌋ + 1 (0 if L < n).
pub fn frame_count(samples: usize, window_samples: usize, hop: usize) -> usize {
    if samples < window_samples || hop == 0 {
        0
    } else {
        (samples - window_samples) / hop + 1
    }
}

/// Plans, window and buffers reused across records (keep one per thread or page).
pub struct Stft {
    planner: RealFftPlanner<f64>,
    plan: Option<Arc<dyn RealToComplex<f64>>>,
    window: Vec<f64>,
    frame: Vec<f64>,
    spectrum: Vec<Complex<f64>>,
    scratch: Vec<Complex<f64>>,
}

impl Default for Stft {
    fn default() -> Self {
        Stft {
            planner: RealFftPlanner::new(),
            plan: None,
            window: Vec::new(),
            frame: Vec::new(),
            spectrum: Vec::new(),
            scratch: Vec::new(),
        }
    }
}

impl std::fmt::Debug for Stft {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Stft")
    }
}

/// Spectrogram of `x` with a fresh [`Stft`] (see the module doc).
///
/// ```
/// use brakevib_numerics::stft::{spectrogram, SpectrogramInput};
/// let fs = 10_000.0;
/// let x: Vec<f64> = (0..28_320)
///     .map(|i| 0.5 * (std::f64::consts::TAU * 112.6 * i as f64 / fs).sin())
///     .collect();
/// let s = spectrogram(&x, &SpectrogramInput::default_for(2.832, 112.6, fs))?;
/// assert_eq!(s.frames(), 124);
/// for p in &s.ridge {
///     assert!((p.f_hz - 112.6).abs() < 0.01 && (p.amplitude - 0.5).abs() < 1e-3);
/// }
/// # Ok::<(), brakevib_numerics::stft::SpectrogramError>(())
/// ```
pub fn spectrogram(x: &[f64], input: &SpectrogramInput) -> Result<Spectrogram, SpectrogramError> {
    Stft::default().compute(x, input)
}

impl Stft {
    /// Sets up plan, window and buffers for n samples padded to N.
    fn prepare(&mut self, n: usize, nfft: usize) -> Arc<dyn RealToComplex<f64>> {
        let plan = match &self.plan {
            Some(p) if p.len() == nfft => Arc::clone(p),
            _ => {
                let p = self.planner.plan_fft_forward(nfft);
                self.plan = Some(Arc::clone(&p));
                p
            }
        };
        if self.window.len() != n {
            let step = std::f64::consts::TAU / n as f64;
            self.window = (0..n)
                .map(|i| 0.5 * (1.0 - (step * i as f64).cos()))
                .collect();
        }
        self.frame.resize(nfft, 0.0);
        self.spectrum
            .resize(plan.complex_len(), Complex::new(0.0, 0.0));
        self.scratch
            .resize(plan.get_scratch_len(), Complex::new(0.0, 0.0));
        plan
    }

    /// Spectrogram of `x` (see the module doc).
    pub fn compute(
        &mut self,
        x: &[f64],
        input: &SpectrogramInput,
    ) -> Result<Spectrogram, SpectrogramError> {
        let mut out = Spectrogram::default();
        self.compute_into(x, input, &mut out)?;
        Ok(out)
    }

    /// As [`Stft::compute`], into `out`, reusing its buffers (the page recomputes into
    /// one `Spectrogram` and so allocates, and page-faults, only when the size grows).
    /// On error `out` is left unchanged.
    pub fn compute_into(
        &mut self,
        x: &[f64],
        input: &SpectrogramInput,
        out: &mut Spectrogram,
    ) -> Result<(), SpectrogramError> {
        let (n, hop) = input.frame_samples()?;
        if let Some((index, &value)) = x.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(SpectrogramError::NonFinite { index, value });
        }
        let frames = frame_count(x.len(), n, hop);
        if frames == 0 {
            return Err(SpectrogramError::RecordTooShort {
                samples: x.len(),
                window_samples: n,
            });
        }
        let fs = input.sample_rate_hz;
        let nfft = (2 * n).next_power_of_two();
        let half = nfft / 2;
        let bins = half + 1;
        let plan = self.prepare(n, nfft);
        let gain: f64 = self.window.iter().sum();
        let bin_hz = fs / nfft as f64;
        let window_s = n as f64 / fs;
        let ridge_min_hz = RIDGE_MIN_PERIODS / window_s;
        let first_ridge_bin = ((ridge_min_hz / bin_hz).ceil() as usize).max(1);
        let pad = nfft as f64 / n as f64;

        out.times_s.clear();
        out.times_s
            .extend((0..frames).map(|j| (j * hop) as f64 / fs + window_s / 2.0));
        out.freqs_hz.clear();
        out.freqs_hz.extend((0..bins).map(|k| k as f64 * bin_hz));
        out.amplitude.resize(frames * bins, 0.0);
        out.ridge.clear();
        let mut band = Vec::with_capacity(bins);
        // Centred index u_i = i − (n−1)/2 and Σu² = n(n² − 1)/12 for the frame's line.
        let centre = (n as f64 - 1.0) / 2.0;
        let suu = n as f64 * (n as f64 * n as f64 - 1.0) / 12.0;
        let inner = 2.0 / gain;
        for (j, row) in out.amplitude.chunks_exact_mut(bins).enumerate() {
            let s = &x[j * hop..j * hop + n];
            let (sum, sum_i) = moments(s);
            let mean = sum / n as f64;
            let slope = (sum_i - centre * sum) / suu;
            // a + b·i with a = −mean + slope·centre, b = −slope.
            let (a0, b0) = (slope * centre - mean, -slope);
            for (i, ((f, &v), &w)) in self.frame[..n]
                .iter_mut()
                .zip(s)
                .zip(&self.window)
                .enumerate()
            {
                *f = (v + a0 + b0 * i as f64) * w;
            }
            // The FFT overwrites its input: pad again in every frame.
            self.frame[n..].iter_mut().for_each(|f| *f = 0.0);
            // Lengths are set from the plan in `prepare`, so processing cannot fail.
            if plan
                .process_with_scratch(&mut self.frame, &mut self.spectrum, &mut self.scratch)
                .is_err()
            {
                self.spectrum
                    .iter_mut()
                    .for_each(|c| *c = Complex::new(0.0, 0.0));
            }
            // √(re² + im²): `norm` is `hypot`, several times slower, and these
            // magnitudes cannot overflow.
            for (a, c) in row.iter_mut().zip(&self.spectrum) {
                *a = (c.re * c.re + c.im * c.im).sqrt() * inner;
            }
            row[0] *= 0.5;
            row[half] *= 0.5;
            if let Some((k, amplitude)) = ridge_peak(row, first_ridge_bin, pad, &mut band) {
                out.ridge.push(RidgePoint {
                    t_s: out.times_s[j],
                    f_hz: k * bin_hz,
                    amplitude,
                });
            }
        }
        out.window_s = window_s;
        out.hop_s = hop as f64 / fs;
        out.bin_hz = bin_hz;
        out.window_samples = n;
        out.nfft = nfft;
        out.ridge_min_hz = ridge_min_hz;
        Ok(())
    }
}

/// Σ s_i and Σ i·s_i [signal units], in four lanes (a serial f64 sum does not vectorise).
fn moments(s: &[f64]) -> (f64, f64) {
    let mut acc = [0.0f64; 4];
    let mut acc_i = [0.0f64; 4];
    let chunks = s.chunks_exact(4);
    let rest = chunks.remainder();
    for (c, chunk) in chunks.enumerate() {
        let base = (4 * c) as f64;
        for lane in 0..4 {
            acc[lane] += chunk[lane];
            acc_i[lane] += (base + lane as f64) * chunk[lane];
        }
    }
    let start = s.len() - rest.len();
    let (mut sum, mut sum_i) = (acc.iter().sum::<f64>(), acc_i.iter().sum::<f64>());
    for (i, &v) in rest.iter().enumerate() {
        sum += v;
        sum_i += (start + i) as f64 * v;
    }
    (sum, sum_i)
}

/// 20 log₁₀ max(a, 10⁻¹⁰) [dB re 1], floored at [`DB_FLOOR`]; within 10⁻¹² dB of
/// `f64::log10` and several times faster (a frame has a thousand bins).
///
/// ```text
/// a = m · 2^e,  m ∈ [√½, √2),   s = (m − 1)/(m + 1),  |s| ≤ 0.1716
/// ln m = 2 (s + s³/3 + s⁵/5 + … + s¹⁵/15)      (atanh series, remainder < 10⁻¹⁴)
/// ```
#[inline]
fn db_re_1(a: f64) -> f64 {
    const DB_PER_NEPER: f64 = 20.0 / std::f64::consts::LN_10;
    // Clamped into the normal numbers: exponent and mantissa straight from the bits, no
    // branch, so the loop over a frame vectorises. NaN (which a finite record cannot
    // give) passes the clamp and reads the floor below.
    let a = a.clamp(AMPLITUDE_FLOOR, f64::MAX);
    let bits = a.to_bits();
    let e = ((bits >> 52) & 0x7ff) as f64 - 1023.0;
    let m = f64::from_bits((bits & ((1u64 << 52) - 1)) | (1023u64 << 52));
    let big = m > std::f64::consts::SQRT_2;
    let (m, e) = if big { (0.5 * m, e + 1.0) } else { (m, e) };
    let s = (m - 1.0) / (m + 1.0);
    let s2 = s * s;
    let series = 1.0
        + s2 * (1.0 / 3.0
            + s2 * (1.0 / 5.0
                + s2 * (1.0 / 7.0
                    + s2 * (1.0 / 9.0 + s2 * (1.0 / 11.0 + s2 * (1.0 / 13.0 + s2 / 15.0))))));
    let db = DB_PER_NEPER * (e * std::f64::consts::LN_2 + 2.0 * s * series);
    if a > AMPLITUDE_FLOOR {
        db
    } else {
        DB_FLOOR
    }
}

mod ridge;
#[cfg(test)]
mod tests;
