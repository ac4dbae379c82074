//! The exact step against nalgebra's exponential, closed forms and DOPRI5.

use super::exact::*;
use super::{Control, Options};

/// A small deterministic generator (xorshift), so the cases do not depend on a crate.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
}

#[test]
fn expm_agrees_with_nalgebras_pade_exponential() {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    for &(k, scale) in &[(2, 1e-3), (3, 0.3), (6, 2.0), (6, 20.0), (8, 60.0)] {
        let m: Vec<f64> = (0..k * k).map(|_| scale * rng.next()).collect();
        let ours = expm(&m, k);
        let theirs = nalgebra::DMatrix::from_row_slice(k, k, &m).exp();
        let norm = theirs.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        for i in 0..k {
            for j in 0..k {
                let d = (ours[i * k + j] - theirs[(i, j)]).abs();
                assert!(
                    d <= 1e-11 * norm,
                    "k = {k}, scale {scale}: ({i},{j}) differs by {d:e}"
                );
            }
        }
    }
}

/// m ÿ + c ẏ + k y = u(t) as x' = A x + b u.
fn oscillator(m: f64, c: f64, k: f64) -> LinearPhase {
    LinearPhase {
        a: vec![0.0, 1.0, -k / m, -c / m],
        b: vec![0.0, 1.0 / m],
    }
}

/// The closed form of m ÿ + c ẏ + k y = F₀ + F₁ t, y(0) = y₀, ẏ(0) = v₀ (ζ < 1):
/// y = (F₀ + F₁ t)/k − c F₁/k² + e^{−ζωt}(A cos ω_d t + B sin ω_d t).
#[allow(clippy::too_many_arguments)] // the closed form's parameters, in the formula's order
fn ramp_response(m: f64, c: f64, k: f64, f0: f64, f1: f64, y0: f64, v0: f64, t: f64) -> [f64; 2] {
    let w = (k / m).sqrt();
    let z = c / (2.0 * (k * m).sqrt());
    let wd = w * (1.0 - z * z).sqrt();
    let yp0 = f0 / k - c * f1 / (k * k);
    let a = y0 - yp0;
    let b = (v0 - f1 / k + z * w * a) / wd;
    let e = (-z * w * t).exp();
    let (s, co) = (wd * t).sin_cos();
    let y = (f0 + f1 * t) / k - c * f1 / (k * k) + e * (a * co + b * s);
    let v = f1 / k + e * ((-z * w) * (a * co + b * s) + wd * (-a * s + b * co));
    [y, v]
}

#[test]
fn propagator_is_the_closed_form_of_a_damped_oscillator_under_a_ramp() {
    let (m, c, k) = (1.3177, 40.0, 6.604e5);
    let lin = oscillator(m, c, k);
    let (f0, f1) = (2900.0, -35.0);
    for &tau in &[1e-6, 1e-4, 3.3e-3, 0.05] {
        let p = Propagator::new(&lin, tau);
        let mut x = [0.0; 2];
        p.apply(&[1e-3, -0.2], &[f0, f1, 0.0, 0.0], &mut x);
        let want = ramp_response(m, c, k, f0, f1, 1e-3, -0.2, tau);
        assert!(
            (x[0] - want[0]).abs() <= 1e-12 * 5e-3,
            "τ = {tau}: y {} vs {}",
            x[0],
            want[0]
        );
        assert!(
            (x[1] - want[1]).abs() <= 1e-12 * 5.0,
            "τ = {tau}: ẏ {} vs {}",
            x[1],
            want[1]
        );
    }
}

#[test]
fn integrate_follows_the_closed_form_at_every_sample_and_between() {
    // 50 Hz, ζ = 0.02, a ramp force from a non-rest start: samples exact to rounding,
    // the dense output within its stated bound 3·10⁻⁴ (ρτ)⁵ of the amplitude.
    let (m, k) = (2.0, 2.0 * (2.0 * std::f64::consts::PI * 50.0f64).powi(2));
    let c = 2.0 * 0.02 * (k * m).sqrt();
    let lin = oscillator(m, c, k);
    let (f0, f1) = (10.0, -4.0);
    let forcing = |t: f64| (f0 + f1 * t, f1);
    let opts = Options::default();
    let fs = 1000.0;
    let mut stepper = ExactStepper::new(lin);
    let (mut worst_sample, mut worst_mid, mut steps) = (0.0f64, 0.0f64, 0usize);
    let amp = 0.1;
    let mut buf = [0.0; 2];
    let out = stepper
        .integrate(forcing, 0.0, &[0.0, 0.1], 2.0, fs, &opts, |step| {
            steps += 1;
            step.eval(step.t1(), &mut buf);
            let want = ramp_response(m, c, k, f0, f1, 0.0, 0.1, step.t1());
            worst_sample = worst_sample.max((buf[1] - want[1]).abs() / amp);
            let tm = step.t0 + 0.5 * step.h;
            step.eval(tm, &mut buf);
            let want = ramp_response(m, c, k, f0, f1, 0.0, 0.1, tm);
            worst_mid = worst_mid.max((buf[1] - want[1]).abs() / amp);
            Control::Continue
        })
        .expect("the run finishes");
    assert!(!out.stopped && out.t == 2.0);
    let rho = (k / m).sqrt();
    let tau = 2.0 / steps as f64;
    assert!(
        worst_sample < 1e-11,
        "samples off by {worst_sample:e} of the amplitude"
    );
    let bound = 2.0 * 3e-4 * (rho * tau).powi(5);
    assert!(
        worst_mid < bound,
        "dense output off by {worst_mid:e} at ρτ = {} (bound {bound:e})",
        rho * tau
    );
    assert!(worst_mid < opts.rtol, "dense output off by {worst_mid:e}");
    assert_eq!(out.stats.exact_steps as usize, steps);
    assert_eq!(out.stats.rhs_evaluations, 0);
}

#[test]
fn a_coarse_output_is_split_into_steps_whose_dense_output_holds() {
    // One sample per period of a lightly damped oscillator: each output interval is cut
    // into 2^m steps until the interpolant passes its midpoint test, so the dense output
    // follows the closed form everywhere, and the end state is exact.
    let (m, k, c) = (1.0, 4.0 * std::f64::consts::PI.powi(2), 0.1);
    let mut stepper = ExactStepper::new(oscillator(m, c, k));
    let opts = Options::default();
    let (mut worst, mut steps, mut buf) = (0.0f64, 0u32, [0.0; 2]);
    let out = stepper
        .integrate(
            |_| (1.0, 0.0),
            0.0,
            &[0.0, 0.0],
            20.0,
            1.0,
            &opts,
            |s| {
                steps += 1;
                for q in 1..8 {
                    let t = s.t0 + s.h * f64::from(q) / 8.0;
                    s.eval(t, &mut buf);
                    let want = ramp_response(m, c, k, 1.0, 0.0, 0.0, 0.0, t);
                    worst = worst.max((buf[0] - want[0]).abs() / 0.05);
                }
                Control::Continue
            },
        )
        .expect("the run finishes");
    assert!(steps > 20 * 8, "{steps} steps for 20 output intervals");
    assert!(
        worst < 20.0 * opts.rtol,
        "dense output off by {worst:e} of the amplitude"
    );
    assert_eq!(out.stats.exact_steps, steps);
    assert!(out.stats.exact_substeps >= steps - 20);
    let want = ramp_response(m, c, k, 1.0, 0.0, 0.0, 0.0, 20.0);
    assert!(
        (out.y[0] - want[0]).abs() < 1e-12,
        "{} vs {}",
        out.y[0],
        want[0]
    );
}

#[test]
fn the_steps_lengthen_once_the_vibration_has_died() {
    // A stiff, well-damped oscillator (1.6 kHz, ζ = 0.2) sampled at 100 Hz under a
    // steady force: the start-up ring needs fine steps, the quasi-static rest one
    // step per output interval.
    let (m, k) = (1.0, (2.0 * std::f64::consts::PI * 1600.0f64).powi(2));
    let c = 2.0 * 0.2 * (k * m).sqrt();
    let mut stepper = ExactStepper::new(oscillator(m, c, k));
    let mut per_interval = vec![0u32; 200];
    let out = stepper
        .integrate(
            |_| (k * 1e-3, 0.0),
            0.0,
            &[0.0, 0.0],
            2.0,
            100.0,
            &Options::default(),
            |s| {
                per_interval[(((s.t0 + 0.5 * s.h) * 100.0) as usize).min(199)] += 1;
                Control::Continue
            },
        )
        .expect("the run finishes");
    assert!(per_interval[0] > 16, "{:?}", &per_interval[..4]);
    assert!(
        per_interval[100..].iter().all(|&n| n == 1),
        "{:?}",
        &per_interval[100..]
    );
    assert!((out.y[0] - 1e-3).abs() < 1e-15);
}

#[test]
fn an_unresolved_forcing_hands_the_segment_back() {
    // u = sin(2π·37 t) sampled at 10 Hz: no cubic on one output interval holds it.
    let mut stepper = ExactStepper::new(oscillator(1.0, 0.1, 100.0));
    let w = 2.0 * std::f64::consts::PI * 37.0;
    let out = stepper
        .integrate(
            |t| ((w * t).sin(), w * (w * t).cos()),
            0.0,
            &[0.0, 0.0],
            1.0,
            10.0,
            &Options::default(),
            |_| Control::Continue,
        )
        .expect("no error");
    assert!(!out.stopped && out.t < 1.0, "handed back at {}", out.t);
}

#[test]
fn a_smooth_forcing_takes_long_forcing_steps_and_matches_its_closed_form() {
    // m ÿ + c ẏ + k y = e^{−t}, at rest at t = 0: y = e^{−t}/(m − c + k) + e^{−ζωt}(A cos ω_d t
    // + B sin ω_d t), A = −Y, B = (Y + ζωA)/ω_d, Y = 1/(m − c + k).
    let (m, c, k) = (1.0, 0.5, 400.0);
    let lin = oscillator(m, c, k);
    let forcing = |t: f64| ((-t).exp(), -(-t).exp());
    let opts = Options::default();
    let (w, z) = ((k / m).sqrt(), c / (2.0 * (k * m).sqrt()));
    let wd = w * (1.0 - z * z).sqrt();
    let yy = 1.0 / (m - c + k);
    let (a, b) = (-yy, (yy - z * w * yy) / wd);
    let exact =
        |t: f64| yy * (-t).exp() + (-z * w * t).exp() * (a * (wd * t).cos() + b * (wd * t).sin());
    let mut st = ExactStepper::new(lin);
    let (mut worst, mut buf) = (0.0f64, [0.0; 2]);
    let out = st
        .integrate(forcing, 0.0, &[0.0, 0.0], 3.0, 100.0, &opts, |s| {
            s.eval(s.t1(), &mut buf);
            worst = worst.max((buf[0] - exact(s.t1())).abs());
            Control::Continue
        })
        .expect("finishes");
    assert_eq!(out.t, 3.0, "not handed back");
    // Hermite's error is held to 10⁻² of a DOPRI5 local error (atol + rtol |x|) per
    // forcing step, and the damping keeps the sum of them from growing.
    let local = opts.atol + opts.rtol * yy;
    assert!(
        worst < 0.1 * local,
        "off by {worst:e}, a DOPRI5 local error is {local:e}"
    );
}

#[test]
fn only_the_compiled_sizes_are_taken_and_another_is_refused_by_name() {
    assert!(ExactStepper::takes(2) && ExactStepper::takes(4));
    assert!(!ExactStepper::takes(1) && !ExactStepper::takes(3) && !ExactStepper::takes(8));
    // A 3-state phase (x' = −x in each) is refused, not stepped wrongly; the driver asks
    // `takes` first and gives such a phase to DOPRI5.
    let lin = LinearPhase {
        a: vec![-1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, -1.0],
        b: vec![0.0; 3],
    };
    let mut stepper = ExactStepper::new(lin);
    let e = stepper
        .integrate(
            |_| (0.0, 0.0),
            0.0,
            &[1.0; 3],
            1.0,
            10.0,
            &Options::default(),
            |_| Control::Continue,
        )
        .unwrap_err();
    assert!(e.to_string().contains("2 or 4 states"), "{e}");
}
