//! Numerical checks of the core against closed forms and reference runs.
//!
//! The same bodies run natively (`cargo test`) and in wasm32 (`cargo test --target
//! wasm32-unknown-unknown`, under Node via wasm-bindgen-test), so the two builds are
//! held to the same numbers.
#![allow(
    clippy::excessive_precision,
    clippy::needless_range_loop,
    clippy::unwrap_used
)] // published constants; index loops read like the maths; test code

use numerics::ode::{self, Control, OdeSystem, Options};
use numerics::spectrum::Analyser;
use physics::block::{Block, WheelMotion};
use physics::contact::BlockColumn;
use physics::friction::FrictionCurve;
use physics::friction::FrictionLaw;
use physics::modal::{self, lowest_modes, Rod};
use realfft::num_complex::Complex;
use study::scenario::{BeamTheory, Boundary, FrictionSpeed, Scenario};
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test;

const TAU: f64 = std::f64::consts::TAU;

fn rod_30x290() -> Rod {
    Rod {
        diameter_m: 0.030,
        length_m: 0.290,
        youngs_pa: 200e9,
        density_kg_m3: 7850.0,
        poisson: 0.29,
    }
}

/// Deterministic uniform numbers in [−1, 1) (a small LCG: tests need no RNG crate).
fn seeded(n: usize, mut seed: u64) -> Vec<f64> {
    (0..n)
        .map(|_| {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        })
        .collect()
}

// ---------------------------------------------------------------- ODE

/// The restricted three-body problem of Hairer I, §II.0 (Arenstorf orbit).
struct Arenstorf;

impl OdeSystem for Arenstorf {
    fn dim(&self) -> usize {
        4
    }
    fn rhs(&self, _t: f64, y: &[f64], f: &mut [f64]) {
        let mu = 0.012277471;
        let mp = 1.0 - mu;
        let d1 = ((y[0] + mu).powi(2) + y[1].powi(2)).powf(1.5);
        let d2 = ((y[0] - mp).powi(2) + y[1].powi(2)).powf(1.5);
        f[0] = y[2];
        f[1] = y[3];
        f[2] = y[0] + 2.0 * y[3] - mp * (y[0] + mu) / d1 - mu * (y[0] - mp) / d2;
        f[3] = y[1] - 2.0 * y[2] - mp * y[1] / d1 - mu * y[1] / d2;
    }
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn dopri5_matches_the_reference_run_on_the_arenstorf_orbit() {
    // Reference: DOPRI5 with h0 = 1e-4, rtol = atol = 1e-7 over one period, as run by
    // russell_ode's test of its port of dopri5.f: 217 accepted, 21 rejected, 1429 calls.
    let y0 = [0.994, 0.0, 0.0, -2.00158510637908252240537862224];
    let t_end = 17.0652165601579625588917206249;
    let opts = Options {
        rtol: 1e-7,
        atol: 1e-7,
        h_init: Some(1e-4),
        ..Options::default()
    };
    let out = ode::integrate(&Arenstorf, 0.0, &y0, t_end, &opts, |_| Control::Continue).unwrap();
    let want = [
        0.9940021704037415,
        9.040893396741956e-06,
        0.0014597586885445324,
        -2.0012455157289244,
    ];
    for i in 0..4 {
        assert!(
            (out.y[i] - want[i]).abs() < 1e-9,
            "y[{i}] = {} vs {}",
            out.y[i],
            want[i]
        );
    }
    assert_eq!(
        (
            out.stats.accepted,
            out.stats.rejected,
            out.stats.rhs_evaluations
        ),
        (217, 21, 1429)
    );
}

struct Oscillator {
    w: f64,
    z: f64,
}

impl OdeSystem for Oscillator {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, y: &[f64], f: &mut [f64]) {
        f[0] = y[1];
        f[1] = -2.0 * self.z * self.w * y[1] - self.w * self.w * y[0];
    }
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn dense_output_follows_the_free_damped_oscillator_and_error_falls_with_tolerance() {
    let (w, z) = (TAU * 112.66, 0.02f64);
    let wd = w * (1.0 - z * z).sqrt();
    let exact = |t: f64| (-z * w * t).exp() * ((wd * t).cos() + z * w / wd * (wd * t).sin());
    let mut last_err = f64::INFINITY;
    for rtol in [1e-4, 1e-6, 1e-8, 1e-10] {
        let mut worst: f64 = 0.0;
        let opts = Options {
            rtol,
            atol: rtol * 1e-3,
            ..Options::default()
        };
        ode::integrate(&Oscillator { w, z }, 0.0, &[1.0, 0.0], 0.2, &opts, |step| {
            for j in 0..=8 {
                let t = step.t0 + step.h * j as f64 / 8.0;
                worst = worst.max((step.component(0, t) - exact(t)).abs());
            }
            Control::Continue
        })
        .unwrap();
        assert!(worst < 200.0 * rtol, "rtol {rtol:e}: dense error {worst:e}");
        assert!(worst < last_err, "error must fall with rtol");
        last_err = worst;
    }
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn step_budget_and_stiffness_stop_with_typed_errors() {
    // Heavily damped and stiff: after the transient the step is held by stability.
    let stiff = Oscillator { w: 1e7, z: 5.0 };
    let opts = Options {
        max_steps: 500,
        stiffness_test: None,
        ..Options::default()
    };
    let e =
        ode::integrate(&stiff, 0.0, &[1.0, 0.0], 10.0, &opts, |_| Control::Continue).unwrap_err();
    assert!(
        matches!(
            e,
            numerics::error::OdeError::StepBudget { max_steps: 500, .. }
        ),
        "{e}"
    );
    let opts = Options {
        max_steps: 20_000,
        stiffness_test: Some(100),
        ..Options::default()
    };
    let e =
        ode::integrate(&stiff, 0.0, &[1.0, 0.0], 10.0, &opts, |_| Control::Continue).unwrap_err();
    let numerics::error::OdeError::Stiff {
        since_s, h_lambda, ..
    } = e
    else {
        panic!("{e}")
    };
    assert!(since_s < 1e-3 && h_lambda > 3.25);
    // The solver names no scenario key; the chain's error adds what to change.
    assert!(!e.to_string().contains("stiffness_n_m"));
    let shown = study::Error::from(e.clone()).to_string();
    assert!(
        shown.contains("stiffness_n_m") && shown.contains("max_steps"),
        "{shown}"
    );
    // Within budget a stiff stretch is reported, not fatal.
    let opts = Options {
        max_steps: 1_000_000,
        stiffness_test: Some(100),
        ..Options::default()
    };
    let ok = ode::integrate(&stiff, 0.0, &[1.0, 0.0], 1e-3, &opts, |_| Control::Continue).unwrap();
    assert!(ok.stats.stiff_since_s.is_some());
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn block_model_with_constant_mu_and_linear_ramp_matches_superposition() {
    // Constant μ and wheel-speed friction: the force is a constant step, so ẏ is the
    // closed-form step response whatever the wheel does (until v_rel = 0).
    let m = Block {
        mass_kg: 1.3177,
        damping_ns_m: 37.32,
        stiffness_n_m: 6.604e5,
        normal_force_n: 9514.7,
        friction: FrictionCurve::Karwatzki(FrictionLaw::Constant { mu: 0.3 }.at_force(9.5147)),
        wheel: WheelMotion::Braking {
            v0_m_s: 11.11,
            deceleration_m_s2: 3.92,
        },
        speed: FrictionSpeed::Wheel,
    };
    // The chain's own path: the block on the model driver.
    let motion = numerics::events::simulate(
        &physics::block::oscillator::FrictionOscillator::from_block(&m),
        1.0,
        5000.0,
        &Options {
            rtol: 1e-9,
            atol: 1e-12,
            ..Options::default()
        },
    )
    .unwrap();
    let (w, z) = ((m.stiffness_n_m / m.mass_kg).sqrt(), m.damping_ratio());
    let wd = w * (1.0 - z * z).sqrt();
    let ys = 0.3 * 9514.7 / m.stiffness_n_m;
    let mut worst: f64 = 0.0;
    for (i, &t) in motion.series.col(BlockColumn::Time).iter().enumerate() {
        let v = ys * w * w / wd * (-z * w * t).exp() * (wd * t).sin();
        worst = worst.max((motion.series.col(BlockColumn::Ydot)[i] - v).abs());
        assert!((motion.series.col(BlockColumn::VWheel)[i] - (11.11 - 3.92 * t)).abs() < 1e-12);
    }
    assert!(worst < 1e-6 * ys * w, "ẏ deviation {worst:e}");
}

// ---------------------------------------------------------------- modal

fn eb_hz(rod: &Rod, beta_l: f64) -> f64 {
    let l = rod.length_m;
    beta_l * beta_l / (TAU * l * l)
        * (rod.youngs_pa * rod.second_moment_m4() / (rod.density_kg_m3 * rod.area_m2())).sqrt()
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn euler_bernoulli_roots_for_every_boundary() {
    let rod = rod_30x290();
    let pi = std::f64::consts::PI;
    let cases: [(Boundary, [f64; 3]); 4] = [
        (
            Boundary::ClampedFree,
            [1.875104069, 4.694091133, 7.854757438],
        ),
        (Boundary::PinnedPinned, [pi, 2.0 * pi, 3.0 * pi]),
        (
            Boundary::ClampedPinned,
            [3.926602312, 7.068582745, 10.21017612],
        ),
        (
            Boundary::ClampedClamped,
            [4.730040745, 7.853204624, 10.99560784],
        ),
    ];
    for (bc, roots) in cases {
        let modes = modal::bending_modes(&rod, bc, BeamTheory::EulerBernoulli, 100, 3).unwrap();
        for (i, &r) in roots.iter().enumerate() {
            let want = eb_hz(&rod, r);
            let dev = (modes[i].0 - want).abs() / want;
            assert!(
                dev < 1e-4,
                "{bc:?} mode {}: {} vs {want} ({dev:e})",
                i + 1,
                modes[i].0
            );
        }
    }
    // 251.9 and 1578.6 Hz for the paper's rod (REFERENCE.md §6).
    let cf = modal::bending_modes(
        &rod,
        Boundary::ClampedFree,
        BeamTheory::EulerBernoulli,
        100,
        2,
    )
    .unwrap();
    assert!(
        (cf[0].0 - 251.9).abs() < 0.05 && (cf[1].0 - 1578.6).abs() < 0.1,
        "{cf:?}"
    );
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn timoshenko_matches_the_closed_form_for_a_hinged_beam() {
    // Han, Benaroya & Wei (1999), hinged–hinged Timoshenko beam, mode n with k = nπ/L:
    // (ρ²I/κG) ω⁴ − (ρA + ρI k² + ρ E I k²/(κG)) ω² + E I k⁴ = 0 (lower root).
    let rod = Rod {
        diameter_m: 0.05,
        length_m: 0.25,
        ..rod_30x290()
    }; // stocky: shear matters
    let (e, rho, a, i) = (
        rod.youngs_pa,
        rod.density_kg_m3,
        rod.area_m2(),
        rod.second_moment_m4(),
    );
    let kg = rod.cowper_kappa() * rod.shear_modulus_pa();
    let modes =
        modal::bending_modes(&rod, Boundary::PinnedPinned, BeamTheory::Timoshenko, 200, 3).unwrap();
    let eb = modal::bending_modes(
        &rod,
        Boundary::PinnedPinned,
        BeamTheory::EulerBernoulli,
        200,
        3,
    )
    .unwrap();
    for n in 1..=3 {
        let k = n as f64 * std::f64::consts::PI / rod.length_m;
        let qa = rho * rho * i / kg;
        let qb = -(rho * a + rho * i * k * k + rho * e * i * k * k / kg);
        let qc = e * i * k.powi(4);
        let w2 = (-qb - (qb * qb - 4.0 * qa * qc).sqrt()) / (2.0 * qa);
        let want = w2.sqrt() / TAU;
        let got = modes[n - 1].0;
        assert!(
            (got - want).abs() / want < 2e-4,
            "mode {n}: {got} vs {want}"
        );
        assert!(
            got < eb[n - 1].0,
            "shear and rotary inertia lower the frequency"
        );
    }
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn paper_rod_timoshenko_axial_and_torsion_against_independent_checks() {
    // REFERENCE.md §6: Timoshenko (Cowper) 250.4 / 1515.8 / 4038 Hz, axial 4351 Hz,
    // torsion 2709 Hz; 27.89 × 300 mm rod: 217.8 / 1327 Hz.
    let rod = rod_30x290();
    let t =
        modal::bending_modes(&rod, Boundary::ClampedFree, BeamTheory::Timoshenko, 200, 3).unwrap();
    for (got, want) in t.iter().map(|m| m.0).zip([250.4, 1515.8, 4038.0]) {
        assert!((got - want).abs() / want < 5e-4, "{got} vs {want}");
    }
    let ax = modal::bar_modes(&rod, Boundary::ClampedFree, false, 200, 1).unwrap();
    let want_ax = (rod.youngs_pa / rod.density_kg_m3).sqrt() / (4.0 * rod.length_m);
    assert!((ax[0].0 - want_ax).abs() / want_ax < 1e-4 && (ax[0].0 - 4351.0).abs() < 1.0);
    let to = modal::bar_modes(&rod, Boundary::ClampedFree, true, 200, 1).unwrap();
    let want_to = (rod.shear_modulus_pa() / rod.density_kg_m3).sqrt() / (4.0 * rod.length_m);
    assert!((to[0].0 - want_to).abs() / want_to < 1e-4 && (to[0].0 - 2709.0).abs() < 1.0);
    let alt = Rod {
        diameter_m: 0.02789,
        length_m: 0.300,
        ..rod
    };
    let t2 =
        modal::bending_modes(&alt, Boundary::ClampedFree, BeamTheory::Timoshenko, 200, 2).unwrap();
    assert!(
        (t2[0].0 - 217.8).abs() < 0.2 && (t2[1].0 - 1327.0).abs() < 1.5,
        "{:?}",
        (t2[0].0, t2[1].0)
    );
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn modes_are_m_orthonormal_ascending_and_satisfy_the_eigen_equation() {
    let rod = rod_30x290();
    for (elements, bc) in [
        (10u32, Boundary::ClampedFree),
        (150, Boundary::ClampedPinned),
    ] {
        let sys = modal::bending_system(&rod, bc, BeamTheory::Timoshenko, elements);
        let eig = lowest_modes(&sys.k, &sys.m, 6).unwrap();
        let (k, m) = (sys.k.to_dense(), sys.m.to_dense());
        let phi = &eig.vectors;
        let gram = phi.transpose() * &m * phi;
        for r in 0..6 {
            for c in 0..6 {
                let want = if r == c { 1.0 } else { 0.0 };
                assert!(
                    (gram[(r, c)] - want).abs() < 1e-8,
                    "φᵀMφ[{r},{c}] = {}",
                    gram[(r, c)]
                );
            }
            let kphi = &k * phi.column(r);
            let res = (&kphi - (&m * phi.column(r)) * eig.values[r]).norm() / kphi.norm();
            assert!(res < 1e-8, "residual of mode {r}: {res:e}");
        }
        assert!(eig.values.windows(2).all(|w| w[0] <= w[1]), "ascending");
    }
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn mesh_convergence_is_monotone_from_above() {
    let s = Scenario::paper_cast_iron();
    let conv = modal::convergence(&study::inputs::modal(&s));
    assert!(conv.len() >= 7);
    for w in conv.windows(2) {
        assert!(
            w[1].f1_hz <= w[0].f1_hz + 1e-9,
            "f1 falls as the mesh refines: {w:?}"
        );
    }
    let last = conv.last().unwrap();
    assert!((last.f1_hz - 250.4).abs() < 0.15);
}

// ---------------------------------------------------------------- spectrum

fn naive_dft(x: &[f64]) -> Vec<Complex<f64>> {
    let n = x.len();
    (0..=n / 2)
        .map(|k| {
            x.iter()
                .enumerate()
                .fold(Complex::new(0.0, 0.0), |acc, (j, &v)| {
                    let ang = -TAU * (k * j % n) as f64 / n as f64;
                    acc + Complex::new(v * ang.cos(), v * ang.sin())
                })
        })
        .collect()
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn fft_agrees_with_a_naive_dft_and_parseval_holds() {
    let mut an = Analyser::default();
    for (n, seed) in [(16usize, 1u64), (97, 2), (360, 3), (1000, 4), (2832, 5)] {
        let x = seeded(n, seed);
        let want = naive_dft(&x);
        let got = an.dft(&x, n).to_vec();
        let scale = (n as f64).sqrt();
        for k in 0..want.len() {
            assert!((got[k] - want[k]).norm() < 1e-10 * scale, "n={n} k={k}");
        }
        // Parseval: Σ x² = (1/N) Σ_k |X_k|², folding the half spectrum of a real signal.
        let energy: f64 = x.iter().map(|v| v * v).sum();
        let mut spec = 0.0;
        for (k, c) in got.iter().enumerate() {
            let w = if k == 0 || (n % 2 == 0 && k == n / 2) {
                1.0
            } else {
                2.0
            };
            spec += w * c.norm_sqr();
        }
        assert!(
            (spec / n as f64 - energy).abs() < 1e-10 * energy,
            "Parseval n={n}"
        );
    }
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn single_sided_amplitude_is_matlabs_p1() {
    // On-bin cosine of amplitude 1.7 plus offset 0.4: P1 has 0.4 at DC and 1.7 at the tone.
    let (fs, n) = (1000.0, 1000usize);
    let x: Vec<f64> = (0..n)
        .map(|i| 0.4 + 1.7 * (TAU * 50.0 * i as f64 / fs + 0.3).cos())
        .collect();
    let s = Analyser::default().amplitude(&x, fs);
    assert_eq!(s.amplitude.len(), n / 2 + 1);
    assert!((s.amplitude[0] - 0.4).abs() < 1e-12);
    assert!((s.amplitude[50] - 1.7).abs() < 1e-12);
    assert!((s.freq_hz(50) - 50.0).abs() < 1e-12);
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn pure_tone_frequency_to_better_than_one_percent_of_a_bin() {
    let fs = 10_000.0;
    let n = 28_320usize; // T = 2.832 s, the paper's record
    let bin = fs / n as f64;
    let mut an = Analyser::default();
    for (f, phase, amp) in [
        (112.66, 0.0, 1.8),
        (37.123, 1.1, 0.2),
        (216.5, 2.0, 5.0),
        (1000.0 + 0.37 * bin, 0.5, 1.0),
    ] {
        let x: Vec<f64> = (0..n)
            .map(|i| amp * (TAU * f * i as f64 / fs + phase).sin() + 3.0 - 0.5 * i as f64 / fs)
            .collect();
        let r = an.analyse(&x, fs).unwrap();
        let p = r.peaks[0];
        assert!(
            (p.freq_hz - f).abs() < 0.01 * bin,
            "{f} Hz: got {} ({:.4} bins off)",
            p.freq_hz,
            (p.freq_hz - f) / bin
        );
        assert!(
            (p.amplitude - amp).abs() < 0.02 * amp,
            "{f} Hz amplitude {} vs {amp}",
            p.amplitude
        );
    }
}

// ---------------------------------------------------------------- the chain

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn paper_presets_give_the_raw_0_3531_hz_and_the_block_frequency() {
    for (s, paper_hz) in [
        (Scenario::paper_cast_iron(), 0.3531),
        (Scenario::paper_composite(), 0.3530),
    ] {
        let r = study::run(&s).unwrap();
        let rs = &r.response;
        assert!(
            (rs.raw_peak_hz - 1.0 / 2.832).abs() < 1e-9,
            "raw {}",
            rs.raw_peak_hz
        );
        assert!((rs.raw_peak_hz - paper_hz).abs() < 1.5e-4);
        assert!(rs.raw_peak_in_first_bin);
        let peak = rs.peak_hz.unwrap();
        assert!((peak - 112.6).abs() < 0.1, "analysed {peak}");
        assert!(!rs.sticks, "the paper's reading slides throughout");
        // The block-velocity reading: raw and analysed both at the block's frequency.
        let bv = study::run(&Scenario {
            spectrum_signal: study::scenario::SpectrumSignal::BlockVelocity,
            ..s.clone()
        })
        .unwrap();
        assert!(
            (bv.response.raw_peak_hz - 112.6).abs() < 0.4,
            "raw block velocity {}",
            bv.response.raw_peak_hz
        );
        assert!(bv.response.max_block_velocity_m_s > 1.0);
    }
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn relative_friction_speed_with_little_damping_sticks() {
    let mut s = Scenario::paper_cast_iron();
    s.friction_speed = FrictionSpeed::Relative;
    // The paper's model: the run ends where v_rel first reaches zero.
    s.contact = study::scenario::ContactMode::StopAtStick;
    let r = study::run(&s).unwrap();
    assert!(
        r.response.sticks,
        "c = 37 N·s/m < N|dμ/dv| = 60 N·s/m: the vibration grows until v_rel = 0"
    );
    let ts = r.response.stick_time_s.unwrap();
    assert!(ts > 0.0 && ts < 2.832);
    assert!(r.series.col(BlockColumn::Time).last().copied().unwrap() <= ts);
    // Well damped, it slides to the end of the record.
    s.damping = study::scenario::Damping::Ratio(0.5);
    assert!(!study::run(&s).unwrap().response.sticks);
}
