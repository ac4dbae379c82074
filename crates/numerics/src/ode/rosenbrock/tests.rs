//! RODAS4 against its order conditions, closed forms and published reference values.

// Matrix arithmetic over the tableau reads best with its indices.
#![allow(clippy::needless_range_loop)]

use super::*;

/// The method's (α_ij, Γ, b) from the transformed coefficients: Γ⁻¹ = diag(1/γ) − C,
/// α = A Γ, b = Γᵀ m ([1, (7.25)]), with Γ lower triangular.
fn untransformed(m: &[f64; 6]) -> ([[f64; 6]; 6], [[f64; 6]; 6], [f64; 6]) {
    let mut inv = [[0.0; 6]; 6];
    for i in 0..6 {
        for j in 0..i {
            inv[i][j] = -C[i][j];
        }
        inv[i][i] = 1.0 / GAMMA;
    }
    // Γ = inv⁻¹ by forward substitution, column by column.
    let mut gam = [[0.0; 6]; 6];
    for c in 0..6 {
        for i in 0..6 {
            let mut s = if i == c { 1.0 } else { 0.0 };
            for j in 0..i {
                s -= inv[i][j] * gam[j][c];
            }
            gam[i][c] = s / inv[i][i];
        }
    }
    let mut alpha = [[0.0; 6]; 6];
    for i in 0..6 {
        for j in 0..6 {
            for l in 0..i {
                alpha[i][j] += A[i][l] * gam[l][j];
            }
        }
    }
    let mut b = [0.0; 6];
    for (j, bj) in b.iter_mut().enumerate() {
        for i in 0..6 {
            *bj += m[i] * gam[i][j];
        }
    }
    (alpha, gam, b)
}

#[test]
fn order_conditions_to_order_4_and_the_embedded_formula_to_order_3() {
    let (alpha, gam, b) = untransformed(&M);
    let g = GAMMA;
    // β_ij = α_ij + γ_ij below the diagonal; β'_i = Σ_{j<i} β_ij; α_i = Σ_j α_ij.
    let beta = |i: usize, j: usize| if j < i { alpha[i][j] + gam[i][j] } else { 0.0 };
    let a: Vec<f64> = (0..6).map(|i| alpha[i].iter().sum()).collect();
    let bp: Vec<f64> = (0..6).map(|i| (0..i).map(|j| beta(i, j)).sum()).collect();
    for i in 0..6 {
        assert!((a[i] - ALPHA[i]).abs() < 1e-12, "α_{i}");
        assert!(
            (gam[i].iter().sum::<f64>() - GAMMA_I[i]).abs() < 1e-12,
            "γ_{i}"
        );
        assert!((gam[i][i] - g).abs() < 1e-15);
    }
    let dot = |w: &[f64], v: &dyn Fn(usize) -> f64| (0..6).map(|i| w[i] * v(i)).sum::<f64>();
    let bb = |v: &dyn Fn(usize) -> f64, i: usize| (0..i).map(|j| beta(i, j) * v(j)).sum::<f64>();
    let conditions = |w: &[f64]| {
        vec![
            (dot(w, &|_| 1.0), 1.0),
            (dot(w, &|i| bp[i]), 0.5 - g),
            (dot(w, &|i| a[i] * a[i]), 1.0 / 3.0),
            (dot(w, &|i| bb(&|j| bp[j], i)), 1.0 / 6.0 - g + g * g),
            (dot(w, &|i| a[i].powi(3)), 0.25),
            (
                dot(w, &|i| {
                    a[i] * (0..i).map(|j| alpha[i][j] * bp[j]).sum::<f64>()
                }),
                1.0 / 8.0 - g / 3.0,
            ),
            (dot(w, &|i| bb(&|j| a[j] * a[j], i)), 1.0 / 12.0 - g / 3.0),
            (
                dot(w, &|i| bb(&|j| bb(&|k| bp[k], j), i)),
                1.0 / 24.0 - g / 2.0 + 1.5 * g * g - g.powi(3),
            ),
        ]
    };
    for (k, (got, want)) in conditions(&b).into_iter().enumerate() {
        assert!((got - want).abs() < 1e-13, "condition {k}: {got} vs {want}");
    }
    // The embedded solution y₁ − K₆: weights m − e₆, order 3 (the first four).
    let mut mh = M;
    mh[5] -= 1.0;
    let (_, _, bh) = untransformed(&mh);
    let c = conditions(&bh);
    for (k, (got, want)) in c.iter().take(4).enumerate() {
        assert!((got - want).abs() < 1e-13, "embedded condition {k}");
    }
    assert!(
        c[4..].iter().any(|(g, w)| (g - w).abs() > 1e-6),
        "the embedded formula is not order 4"
    );
    // L-stability: R(z) = 1 + z bᵀ (I − zB)⁻¹ 1 with B = β + diag γ, → 0 as z → −∞.
    let r = |z: f64| {
        let mut u = [0.0; 6];
        for i in 0..6 {
            let s: f64 = (0..i).map(|j| beta(i, j) * u[j]).sum();
            u[i] = (1.0 + z * s) / (1.0 - z * g);
        }
        1.0 + z * dot(&b, &|i| u[i])
    };
    assert!(
        r(-1e8).abs() < 1e-6 && r(-1e12).abs() < 1e-10,
        "{} {}",
        r(-1e8),
        r(-1e12)
    );
    for z in [-0.5, -1.0, -10.0, -100.0] {
        assert!(r(z).abs() < 1.0, "A-stable on the real axis at {z}");
    }
}

struct Oscillator;
impl OdeSystem for Oscillator {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, y: &[f64], d: &mut [f64]) {
        d[0] = y[1];
        d[1] = -y[0] - 0.2 * y[1];
    }
}

/// y'' + 0.2 y' + y = 0, y(0) = 1, y'(0) = 0: e^(−0.1t)(cos ωt + 0.1/ω sin ωt).
fn damped(t: f64) -> f64 {
    let w = (1.0f64 - 0.01).sqrt();
    (-0.1 * t).exp() * ((w * t).cos() + 0.1 / w * (w * t).sin())
}

#[test]
fn a_non_stiff_oscillator_agrees_with_its_closed_form_and_with_dopri5() {
    let opts = Options {
        rtol: 1e-11,
        atol: 1e-13,
        ..Options::default()
    };
    let mut worst_dense = 0.0f64;
    let out = integrate(&Oscillator, 0.0, &[1.0, 0.0], 10.0, &opts, |s| {
        for q in 1..4 {
            let t = s.t0 + s.h * q as f64 / 4.0;
            worst_dense = worst_dense.max((s.component(0, t) - damped(t)).abs());
        }
        Control::Continue
    })
    .unwrap();
    let e = (out.y[0] - damped(10.0)).abs();
    assert!(e < 1e-9, "{e:e}");
    assert!(worst_dense < 1e-8, "dense output {worst_dense:e}");
    let d = super::super::integrate(&Oscillator, 0.0, &[1.0, 0.0], 10.0, &opts, |_| {
        Control::Continue
    })
    .unwrap();
    assert!((out.y[0] - d.y[0]).abs() < 1e-9 && (out.y[1] - d.y[1]).abs() < 1e-9);
    assert!(!out.stopped && out.t == 10.0);
}

/// Van der Pol in Lienard scaling with ε = 1/μ² (μ = 1000), the stiff test problem
/// VDPOL of Hairer and Wanner [1, §IV.10] and the Bari test set:
/// y₁' = y₂, y₂' = ((1 − y₁²) y₂ − y₁)/ε, y(0) = (2, 0), on [0, 2].
struct VanDerPol;
impl OdeSystem for VanDerPol {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, y: &[f64], d: &mut [f64]) {
        d[0] = y[1];
        d[1] = ((1.0 - y[0] * y[0]) * y[1] - y[0]) / 1e-6;
    }
    fn jacobian(&self, _t: f64, y: &[f64], j: &mut [f64]) -> bool {
        j.copy_from_slice(&[
            0.0,
            1.0,
            (-2.0 * y[0] * y[1] - 1.0) / 1e-6,
            (1.0 - y[0] * y[0]) / 1e-6,
        ]);
        true
    }
}

/// VDPOL without its Jacobian: the method takes it by differences.
struct VanDerPolFd;
impl OdeSystem for VanDerPolFd {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, t: f64, y: &[f64], d: &mut [f64]) {
        VanDerPol.rhs(t, y, d)
    }
}

#[test]
fn van_der_pol_at_mu_1000_reaches_the_published_reference() {
    // Reference at t = 2 (Test Set for IVP Solvers, Univ. Bari, problem VDPOL):
    // y₁ = 1.706167732170483, y₂ = −0.8928097010248125. Measured errors and steps
    // (analytic Jacobian): rtol = atol = 10⁻⁶: 2.3e-7, 1017 accepted; 10⁻⁸: 1.5e-9,
    // 4952; 10⁻¹⁰: 3e-12, 31 716. DOPRI5 is held at h ≲ 3.3 ε·|…| on the slow branch
    // and takes about 10⁶ steps.
    for (tol, err, steps) in [(1e-6, 1e-6, 1_100), (1e-8, 1e-8, 5_400)] {
        let opts = Options {
            rtol: tol,
            atol: tol,
            max_steps: 100_000,
            ..Options::default()
        };
        let out = integrate(&VanDerPol, 0.0, &[2.0, 0.0], 2.0, &opts, |_| {
            Control::Continue
        })
        .unwrap();
        assert!(
            (out.y[0] - 1.706_167_732_170_483).abs() < err,
            "{tol}: {}",
            out.y[0]
        );
        assert!(
            (out.y[1] + 0.892_809_701_024_812_5).abs() < err,
            "{tol}: {}",
            out.y[1]
        );
        assert!(out.stats.accepted < steps, "{tol}: {:?}", out.stats);
    }
    // By differences (√(ε max(|y|, 10⁻⁵)) steps, as rodas.f): the same answer.
    let opts = Options {
        rtol: 1e-8,
        atol: 1e-8,
        max_steps: 100_000,
        ..Options::default()
    };
    let out = integrate(&VanDerPolFd, 0.0, &[2.0, 0.0], 2.0, &opts, |_| {
        Control::Continue
    })
    .unwrap();
    assert!(
        (out.y[0] - 1.706_167_732_170_483).abs() < 1e-7,
        "{}",
        out.y[0]
    );
}

/// Robertson's chemical kinetics [1, §IV.10]: y₁' = −0.04 y₁ + 10⁴ y₂ y₃,
/// y₃' = 3·10⁷ y₂², y₂' = −y₁' − y₃' (y₁ + y₂ + y₃ = 1 is conserved).
struct Robertson;
impl OdeSystem for Robertson {
    fn dim(&self) -> usize {
        3
    }
    fn rhs(&self, _t: f64, y: &[f64], d: &mut [f64]) {
        let r1 = 0.04 * y[0];
        let r2 = 1e4 * y[1] * y[2];
        let r3 = 3e7 * y[1] * y[1];
        d[0] = -r1 + r2;
        d[1] = r1 - r2 - r3;
        d[2] = r3;
    }
    fn jacobian(&self, _t: f64, y: &[f64], j: &mut [f64]) -> bool {
        j.copy_from_slice(&[
            -0.04,
            1e4 * y[2],
            1e4 * y[1],
            0.04,
            -1e4 * y[2] - 6e7 * y[1],
            -1e4 * y[1],
            0.0,
            6e7 * y[1],
            0.0,
        ]);
        true
    }
}

#[test]
fn robertson_to_t_1e11_reaches_the_published_reference_and_keeps_its_mass() {
    // Reference at t = 10¹¹ (Test Set for IVP Solvers, problem ROBER):
    // y = (0.2083340149701255e-7, 0.8333360770334713e-13, 0.9999999791665050).
    // Measured with the analytic Jacobian: rtol 10⁻⁶ (atol 10⁻¹⁴): 459 accepted steps,
    // relative error 1.3e-7; rtol 10⁻⁸: 1566 steps, 1.2e-9. By differences the tiny
    // entries 10⁴ y₂ of ∂f/∂y₃ drown in rounding and it takes 1794 steps for 5e-5.
    let opts = Options {
        rtol: 1e-6,
        atol: 1e-14,
        max_steps: 100_000,
        ..Options::default()
    };
    let mut mass = 0.0f64;
    let out = integrate(&Robertson, 0.0, &[1.0, 0.0, 0.0], 1e11, &opts, |s| {
        let y: Vec<f64> = (0..3).map(|i| s.component(i, s.t1())).collect();
        mass = mass.max((y.iter().sum::<f64>() - 1.0).abs());
        Control::Continue
    })
    .unwrap();
    let want = [
        0.208_334_014_970_125_5e-7,
        0.833_336_077_033_471_3e-13,
        0.999_999_979_166_505,
    ];
    for i in 0..3 {
        assert!(
            (out.y[i] - want[i]).abs() <= 1e-6 * want[i],
            "y{} = {:e} vs {:e}",
            i + 1,
            out.y[i],
            want[i]
        );
    }
    // A linear invariant is kept by any Rosenbrock method, to rounding.
    assert!(mass < 1e-12, "{mass:e}");
    assert!(out.stats.accepted < 500, "{:?}", out.stats);
}

/// Prothero–Robinson: y' = λ (y − cos t) − sin t, y(0) = 1, solution cos t for any λ.
struct Prothero(f64);
impl OdeSystem for Prothero {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, t: f64, y: &[f64], d: &mut [f64]) {
        d[0] = self.0 * (y[0] - t.cos()) - t.sin();
    }
}

#[test]
fn a_very_stiff_linear_problem_is_followed_with_few_steps() {
    let opts = Options {
        rtol: 1e-8,
        atol: 1e-10,
        ..Options::default()
    };
    for lambda in [-1e3, -1e6, -1e10] {
        let mut worst = 0.0f64;
        let out = integrate(&Prothero(lambda), 0.0, &[1.0], 10.0, &opts, |s| {
            worst = worst.max((s.component(0, s.t1()) - s.t1().cos()).abs());
            Control::Continue
        })
        .unwrap();
        assert!(worst < 1e-6, "λ = {lambda}: {worst:e}");
        // Measured: 98 steps at λ = −10⁶ and −10¹⁰ (the stiff limit, where an explicit
        // method needs |λ|·10/3.3 steps), but 5801 at −10³, where λh ≈ −2: RODAS4's
        // order falls there to its stage order (B-convergence, [1, §IV.15]).
        let bound = if lambda == -1e3 { 6_500 } else { 150 };
        assert!(out.stats.accepted < bound, "λ = {lambda}: {:?}", out.stats);
    }
}

#[test]
fn the_observer_can_stop_and_the_budget_is_kept() {
    let opts = Options {
        max_steps: 5,
        ..Options::default()
    };
    let e = integrate(&VanDerPol, 0.0, &[2.0, 0.0], 2.0, &opts, |_| {
        Control::Continue
    })
    .unwrap_err();
    assert!(
        matches!(e, OdeError::StepBudget { max_steps: 5, .. }),
        "{e:?}"
    );
    let out = integrate(
        &Oscillator,
        0.0,
        &[1.0, 0.0],
        10.0,
        &Options::default(),
        |s| {
            if s.t1() > 1.0 {
                Control::Stop
            } else {
                Control::Continue
            }
        },
    )
    .unwrap();
    assert!(out.stopped && out.t > 1.0 && out.t < 10.0);
}

#[test]
fn fixed_steps_converge_at_order_4() {
    // h fixed by h_init = h_max and a tolerance no step fails: halving h divides the
    // error at t = 10 by about 2⁴ (measured 17, 23, 22 for 50 → 400 steps).
    let err = |steps: u32| {
        let h = 10.0 / f64::from(steps);
        let opts = Options {
            rtol: 1e3,
            atol: 1e3,
            h_init: Some(h),
            h_max: Some(h),
            ..Options::default()
        };
        let out = integrate(&Oscillator, 0.0, &[1.0, 0.0], 10.0, &opts, |_| {
            Control::Continue
        })
        .unwrap();
        assert_eq!(out.stats.accepted, steps);
        (out.y[0] - damped(10.0)).abs()
    };
    let e: Vec<f64> = [50, 100, 200, 400].into_iter().map(err).collect();
    for w in e.windows(2) {
        let ratio = w[0] / w[1];
        assert!((12.0..40.0).contains(&ratio), "{e:?}: {ratio}");
    }
}
