use super::*;
use std::f64::consts::TAU;

const FS: f64 = 10_000.0;
const L: usize = 28_320;

fn paper_input() -> SpectrogramInput {
    SpectrogramInput::default_for(L as f64 / FS, 112.6, FS)
}

#[test]
fn default_window_holds_ten_periods_of_the_paper_line() {
    let s = paper_input();
    assert!((s.window_s - 10.0 / 112.6).abs() < 1e-12, "{s:?}");
    assert_eq!(s.overlap, 0.75);
    assert_eq!(s.frame_samples().unwrap(), (888, 222));
    // Short records cap the window at a quarter of the record; a bad hint gives 0.1 s.
    assert!((SpectrogramInput::default_for(0.1, 112.6, FS).window_s - 0.025).abs() < 1e-15);
    assert_eq!(
        SpectrogramInput::default_for(3.0, f64::NAN, FS).window_s,
        0.1
    );
    assert_eq!(
        SpectrogramInput::default_for(3.0, 1000.0, FS).window_s,
        0.05
    );
}

#[test]
fn validate_names_field_unit_and_range() {
    let mut s = paper_input();
    s.overlap = 0.96;
    assert_eq!(
        s.validate().unwrap_err().to_string(),
        "overlap = 0.96 is out of range: it must be in [0, 0.95] (a fraction of the window)"
    );
    let mut s = paper_input();
    s.window_s = -1.0;
    assert_eq!(
        s.validate().unwrap_err().to_string(),
        "window_s = -1 is out of range: it must be > 0 s"
    );
    let mut s = paper_input();
    s.sample_rate_hz = f64::NAN;
    assert!(matches!(
        s.validate(),
        Err(SpectrogramError::OutOfRange {
            field: "sample_rate_hz",
            ..
        })
    ));
    let mut s = paper_input();
    s.window_s = 1e-3;
    assert!(matches!(
        s.frame_samples(),
        Err(SpectrogramError::WindowTooShort {
            window_samples: 10,
            ..
        })
    ));
    assert!(matches!(
        spectrogram(&[0.0; 100], &paper_input()),
        Err(SpectrogramError::RecordTooShort {
            samples: 100,
            window_samples: 888
        })
    ));
    let mut x = vec![0.0; 2000];
    x[7] = f64::INFINITY;
    assert!(matches!(
        spectrogram(&x, &paper_input()),
        Err(SpectrogramError::NonFinite { index: 7, .. })
    ));
}

#[test]
fn db_equals_20_log10_with_a_floor() {
    let mut worst = 0.0f64;
    let mut a = 1e-10;
    while a < 1e12 {
        for x in [
            a,
            a * 1.000_1,
            a * std::f64::consts::SQRT_2,
            a * 1.414_3,
            a * 1.999,
        ] {
            worst = worst.max((db_re_1(x) - 20.0 * x.log10()).abs());
        }
        a *= 1.37;
    }
    assert!(worst < 1e-12, "{worst}");
    assert_eq!(db_re_1(0.0), DB_FLOOR);
    assert_eq!(db_re_1(1e-300), DB_FLOOR);
    assert_eq!(db_re_1(1.0), 0.0);
    assert_eq!(db_re_1(f64::NAN), DB_FLOOR);
    assert!((db_re_1(f64::INFINITY) - 20.0 * f64::MAX.log10()).abs() < 1e-9);
}

#[test]
fn frames_cover_the_record_as_documented() {
    for (len, window_s, overlap) in [
        (L, 0.0888, 0.75),
        (1000, 0.01, 0.0),
        (1001, 0.01, 0.5),
        (100, 0.01, 0.95),
        (888, 0.0888, 0.75),
    ] {
        let inp = SpectrogramInput {
            window_s,
            overlap,
            sample_rate_hz: FS,
        };
        let (n, hop) = inp.frame_samples().unwrap();
        let s = spectrogram(&vec![1.0; len], &inp).unwrap();
        let count = (len - n) / hop + 1;
        assert_eq!(s.frames(), count, "{len} {n} {hop}");
        assert_eq!(s.amplitude.len(), count * s.bins());
        // The last frame ends inside the record; one more would not.
        assert!((count - 1) * hop + n <= len && count * hop + n > len);
        assert_eq!(s.times_s[0], n as f64 / 2.0 / FS);
        assert!((s.hop_s - hop as f64 / FS).abs() < 1e-15);
        assert_eq!(s.nfft, (2 * n).next_power_of_two());
        assert_eq!(s.bins(), s.nfft / 2 + 1);
        // A constant detrends to zero: amplitude 0, −200 dB, no ridge.
        assert!(s.amplitude.iter().all(|&a| a < 1e-12));
        let floor = |d: f64| (d - DB_FLOOR).abs() < 1e-12;
        assert!((0..s.frames()).all(|j| (0..s.bins()).all(|k| floor(s.db_at(j, k)))));
        assert!(floor(s.db_at(0, s.bins())));
        assert!(s.ridge.is_empty());
    }
    assert_eq!(paper_input_spectrogram_frames(), 124);
}

fn paper_input_spectrogram_frames() -> usize {
    let (n, hop) = paper_input().frame_samples().unwrap();
    frame_count(L, n, hop)
}

#[test]
fn stationary_sine_reads_its_amplitude_and_frequency_in_every_frame() {
    let inp = paper_input();
    let mut stft = Stft::default();
    let mut worst = (0.0f64, 0.0f64);
    // Frequencies across a bin (Δf = 4.88 Hz), with an offset and a ramp on top.
    for f in [112.6, 100.0, 101.2, 103.7, 250.05, 1234.5] {
        let amp = 0.7;
        let x: Vec<f64> = (0..L)
            .map(|i| {
                let t = i as f64 / FS;
                3.0 - 1.5 * t + amp * (TAU * f * t + 0.3).sin()
            })
            .collect();
        let s = stft.compute(&x, &inp).unwrap();
        assert_eq!(s.ridge.len(), s.frames());
        for p in &s.ridge {
            let (ea, ef) = (
                (p.amplitude / amp - 1.0).abs(),
                (p.f_hz - f).abs() / s.bin_hz,
            );
            worst = (worst.0.max(ea), worst.1.max(ef));
            assert!(ea < 0.01 && ef < 0.005, "f = {f}: {p:?}");
        }
    }
    eprintln!(
        "stationary sine: worst amplitude error {:.2e}, frequency error {:.2e} bin",
        worst.0, worst.1
    );
}

#[test]
fn grid_reads_a_bin_centred_sine_and_db_matches() {
    let inp = SpectrogramInput {
        window_s: 0.1024,
        overlap: 0.5,
        sample_rate_hz: FS,
    };
    // n = 1024, N = 2048: bin 40 is 195.3125 Hz.
    let f = 40.0 * FS / 2048.0;
    let x: Vec<f64> = (0..8192)
        .map(|i| 2.0 * (TAU * f * i as f64 / FS).sin())
        .collect();
    let s = spectrogram(&x, &inp).unwrap();
    for j in 0..s.frames() {
        let row = s.frame(j);
        assert!((row[40] / 2.0 - 1.0).abs() < 1e-5, "{}", row[40]);
        assert!((s.db_at(j, 40) - 20.0 * row[40].log10()).abs() < 1e-12);
    }
}

#[test]
fn chirp_ridge_follows_the_instantaneous_frequency() {
    // f(t) = 80 + 60 t Hz over the paper record: phase 2π (80 t + 30 t²).
    let x: Vec<f64> = (0..L)
        .map(|i| {
            let t = i as f64 / FS;
            (TAU * (80.0 * t + 30.0 * t * t)).sin()
        })
        .collect();
    let s = spectrogram(&x, &paper_input()).unwrap();
    assert_eq!(s.ridge.len(), s.frames());
    let mut worst = 0.0f64;
    for p in &s.ridge {
        let e = (p.f_hz - (80.0 + 60.0 * p.t_s)).abs() / s.bin_hz;
        worst = worst.max(e);
        assert!(e < 1.0, "{p:?}");
    }
    eprintln!("chirp: worst ridge error {worst:.2e} bin");
    // A ridge that lags by one window would be 60 · 0.0888 = 5.3 Hz > 1 bin off.
    assert!(60.0 * s.window_s > s.bin_hz);
}

#[test]
fn ring_down_ridge_falls_with_slope_minus_one_over_tau() {
    let (tau, f) = (0.07, 112.6);
    let x: Vec<f64> = (0..L)
        .map(|i| {
            let t = i as f64 / FS;
            (-t / tau).exp() * (TAU * f * t).sin()
        })
        .collect();
    let s = spectrogram(&x, &paper_input()).unwrap();
    // Least-squares slope of ln A over the frames of the first 1 s (A > 10⁻⁶).
    let pts: Vec<(f64, f64)> = s
        .ridge
        .iter()
        .filter(|p| p.t_s < 1.0)
        .map(|p| (p.t_s, p.amplitude.ln()))
        .collect();
    assert!(pts.len() > 30);
    let m = pts.len() as f64;
    let (mt, my) = pts
        .iter()
        .fold((0.0, 0.0), |a, p| (a.0 + p.0 / m, a.1 + p.1 / m));
    let (sty, stt) = pts.iter().fold((0.0, 0.0), |a, p| {
        (a.0 + (p.0 - mt) * (p.1 - my), a.1 + (p.0 - mt) * (p.0 - mt))
    });
    let slope = sty / stt;
    let err = (slope * tau + 1.0).abs();
    eprintln!(
        "ring-down: slope {slope:.5} 1/s vs {:.5}, relative error {err:.2e}",
        -1.0 / tau
    );
    assert!(err < 0.02, "slope {slope}");
    for p in s.ridge.iter().filter(|p| p.t_s < 1.0) {
        assert!((p.f_hz - f).abs() < s.bin_hz, "{p:?}");
    }
}

#[test]
fn one_frame_equals_a_naive_dft() {
    // Seeded pseudo-random record (xorshift64*), frame 3 of a 0.02 s window.
    let mut state = 0x9E37_79B9_7F4A_7C15u64;
    let x: Vec<f64> = (0..1000)
        .map(|_| {
            state ^= state >> 12;
            state ^= state << 25;
            state ^= state >> 27;
            (state.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        })
        .collect();
    let inp = SpectrogramInput {
        window_s: 0.02,
        overlap: 0.6,
        sample_rate_hz: FS,
    };
    let s = spectrogram(&x, &inp).unwrap();
    let (n, hop) = inp.frame_samples().unwrap();
    let j = 3;
    let seg = &x[j * hop..j * hop + n];
    // Detrend by the textbook least-squares line, Hann, and a direct DFT.
    let nf = n as f64;
    let ti: Vec<f64> = (0..n).map(|i| i as f64).collect();
    let (st, sx) = (ti.iter().sum::<f64>(), seg.iter().sum::<f64>());
    let stt: f64 = ti.iter().map(|t| t * t).sum();
    let stx: f64 = ti.iter().zip(seg).map(|(t, v)| t * v).sum();
    let b = (nf * stx - st * sx) / (nf * stt - st * st);
    let a = (sx - b * st) / nf;
    let w: Vec<f64> = (0..n)
        .map(|i| 0.5 - 0.5 * (TAU * i as f64 / nf).cos())
        .collect();
    let y: Vec<f64> = (0..n).map(|i| (seg[i] - a - b * ti[i]) * w[i]).collect();
    let gain: f64 = w.iter().sum();
    assert!((gain - nf / 2.0).abs() < 1e-9);
    let nfft = s.nfft;
    let row = s.frame(j);
    let mut worst = 0.0f64;
    for (k, &got) in row.iter().enumerate() {
        let (mut re, mut im) = (0.0, 0.0);
        for (i, &v) in y.iter().enumerate() {
            let ph = -TAU * ((k * i) % nfft) as f64 / nfft as f64;
            re += v * ph.cos();
            im += v * ph.sin();
        }
        let scale = if k == 0 || k == nfft / 2 { 1.0 } else { 2.0 };
        let want = scale * re.hypot(im) / gain;
        worst = worst.max((got - want).abs());
    }
    assert!(worst < 1e-13, "{worst}");
}

#[cfg(not(target_arch = "wasm32"))] // std::time::Instant panics on wasm32-unknown-unknown
#[test]
#[ignore = "timing: cargo test --release --lib spectrogram -- --ignored --nocapture"]
fn paper_record_cost() {
    let x: Vec<f64> = (0..L)
        .map(|i| {
            let t = i as f64 / FS;
            (-t / 0.07).exp() * (TAU * 112.6 * t).sin() + 1e-3 * t
        })
        .collect();
    let inp = paper_input();
    let mut stft = Stft::default();
    let _ = stft.compute(&x, &inp).unwrap();
    // Wall time and, where Linux tells it, this thread's CPU time (the machine may be
    // shared: CPU time leaves out the time the thread waited for a core).
    let cpu_ns = || -> Option<f64> {
        let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
        s.split_whitespace().next()?.parse().ok()
    };
    let reps = 300;
    let mut out = Spectrogram::default();
    for reuse in [false, true] {
        let (t0, c0) = (std::time::Instant::now(), cpu_ns());
        for _ in 0..reps {
            if reuse {
                stft.compute_into(std::hint::black_box(&x), &inp, &mut out)
                    .unwrap();
                std::hint::black_box(&out);
            } else {
                std::hint::black_box(stft.compute(std::hint::black_box(&x), &inp).unwrap());
            }
        }
        let wall = t0.elapsed().as_secs_f64() / reps as f64;
        let cpu = c0.zip(cpu_ns()).map(|(a, b)| (b - a) * 1e-9 / reps as f64);
        eprintln!(
            "spectrogram of {L} samples ({} frames × {} bins, {}): {:.3} ms wall, {} CPU",
            out.frames().max(124),
            out.bins().max(1025),
            if reuse { "output reused" } else { "new output" },
            wall * 1e3,
            cpu.map_or("?".into(), |c| format!("{:.3} ms", c * 1e3)),
        );
    }
}
