use super::tableau::stability_modulus_sq;
use super::*;

/// y' = (y₂, −y₁): the harmonic oscillator, for the initial-step check.
struct Oscillator;
impl OdeSystem for Oscillator {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&self, _t: f64, y: &[f64], d: &mut [f64]) {
        d[0] = y[1];
        d[1] = -y[0];
    }
}

#[test]
fn initial_step_is_hinit_worked_by_hand() {
    // y₀ = (1, 0), rtol = atol = 1e-6: sk = (2e-6, 1e-6), f₀ = (0, −1).
    // HINIT: DNF = (1/1e-6)² = 1e12, DNY = (1/2e-6)² = 2.5e11,
    //   h₀ = 0.01·√(DNY/DNF) = 0.005; y₁ = (1, −0.005), f₁ = (−0.005, −1),
    //   DER2 = √((0.005/2e-6)²)/h₀ = 5e5, DER12 = max(5e5, √DNF = 1e6) = 1e6,
    //   h₁ = (0.01/1e6)^(1/5) = 10^(−1.6), h = min(100 h₀ = 0.5, h₁, h_max = 1) = h₁.
    // (RMS norms would give DER12 = 1e6/√2 and h = 0.026929.)
    let o = Options {
        rtol: 1e-6,
        atol: 1e-6,
        ..Options::default()
    };
    let (y, f0) = ([1.0, 0.0], [0.0, -1.0]);
    let (mut y1, mut f1) = ([0.0; 2], [0.0; 2]);
    let h = initial_step(&Oscillator, 0.0, &y, &f0, 1.0, &o, &mut y1, &mut f1);
    let by_hand = 10f64.powf(-1.6);
    assert!(
        (h - by_hand).abs() < 1e-15,
        "h = {h:e}, by hand {by_hand:e}"
    );
    // With h_max binding and the 100·h₀ cap binding.
    let h = initial_step(&Oscillator, 0.0, &y, &f0, 0.01, &o, &mut y1, &mut f1);
    assert!((h - 0.01).abs() < 1e-17, "{h}");
    // f₀ = 0: h₀ = 1e-6, DER2 = 0 ⇒ h₁ = max(1e-6, 1e-9) and h = min(1e-4, 1e-6).
    let h = initial_step(
        &Oscillator,
        0.0,
        &[0.0, 0.0],
        &[0.0, 0.0],
        1.0,
        &o,
        &mut y1,
        &mut f1,
    );
    assert!((h - 1e-6).abs() < 1e-20, "{h}");
}

#[test]
fn stability_polynomial_and_region() {
    let p = stability_polynomial();
    let expect = [
        1.0,
        1.0,
        0.5,
        1.0 / 6.0,
        1.0 / 24.0,
        1.0 / 120.0,
        1.0 / 600.0,
        0.0,
    ];
    for (k, (a, b)) in p.iter().zip(expect).enumerate() {
        assert!((a - b).abs() < 1e-15, "z^{k}: {a} vs {b}");
    }
    // Negative real axis: |1 − x + x²/2 − … + x⁶/600| = 1 at x ≈ 3.3066 (Hairer's 3.3).
    let r = stability_radius(std::f64::consts::PI);
    let poly = |x: f64| p.iter().rev().fold(0.0, |acc, c| acc * x + c);
    assert!(
        (poly(-r).abs() - 1.0).abs() < 1e-9,
        "R(−{r}) = {}",
        poly(-r)
    );
    assert!(poly(-r - 1e-6).abs() > 1.0 && poly(-0.5 * r).abs() < 1.0);
    assert!((r - 3.3066).abs() < 1e-3, "{r}");
    // Along the ray of ζ = 0.02 the boundary is at |hλ| ≈ 2.08, where |R| = 1.
    let theta = std::f64::consts::PI - 0.02f64.acos();
    let r = stability_radius(theta);
    assert!((r - 2.08).abs() < 0.01, "{r}");
    let dir = (theta.cos(), theta.sin());
    assert!((stability_modulus_sq(&p, r, dir) - 1.0).abs() < 2e-9);
    assert!(stability_modulus_sq(&p, 0.5 * r, dir) < 1.0);
    // Overdamped pair: the larger |λ| sets the step.
    let h = stable_step(&[(-10.0, 0.0), (-1000.0, 0.0)]).unwrap();
    assert!((h - stability_radius(std::f64::consts::PI) / 1000.0).abs() < 1e-15);
    assert_eq!(stable_step(&[(1.0, 2.0)]), None);
}

#[test]
fn order_conditions_of_the_tableau() {
    // Row sums of A equal c.
    for i in 0..7 {
        let s: f64 = A[i].iter().sum();
        assert!((s - C[i]).abs() < 1e-15, "row {i}");
    }
    // Order conditions up to 5 for b, up to 4 for b̂ (Hairer I, Table II.2.2).
    let cond = |w: &[f64; 7], p: usize| -> Vec<f64> {
        let mut r = vec![];
        let ac = |v: &[f64; 7]| -> [f64; 7] {
            let mut o = [0.0; 7];
            for i in 0..7 {
                for j in 0..6 {
                    o[i] += A[i][j] * v[j];
                }
            }
            o
        };
        let dot = |a: &[f64; 7], b: &[f64; 7]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
        let c2 = C.map(|c| c * c);
        let c3 = C.map(|c| c * c * c);
        let c4 = C.map(|c| c.powi(4));
        r.push(w.iter().sum::<f64>() - 1.0);
        r.push(dot(w, &C) - 0.5);
        if p >= 3 {
            r.push(dot(w, &c2) - 1.0 / 3.0);
            r.push(dot(w, &ac(&C)) - 1.0 / 6.0);
        }
        if p >= 4 {
            r.push(dot(w, &c3) - 0.25);
            let cac: [f64; 7] = std::array::from_fn(|i| C[i] * ac(&C)[i]);
            r.push(dot(w, &cac) - 1.0 / 8.0);
            r.push(dot(w, &ac(&c2)) - 1.0 / 12.0);
            r.push(dot(w, &ac(&ac(&C))) - 1.0 / 24.0);
        }
        if p >= 5 {
            r.push(dot(w, &c4) - 0.2);
            let c2ac: [f64; 7] = std::array::from_fn(|i| C[i] * C[i] * ac(&C)[i]);
            r.push(dot(w, &c2ac) - 1.0 / 10.0);
            let acac: [f64; 7] = std::array::from_fn(|i| ac(&C)[i] * ac(&C)[i]);
            r.push(dot(w, &acac) - 1.0 / 20.0);
            let cac2: [f64; 7] = std::array::from_fn(|i| C[i] * ac(&c2)[i]);
            r.push(dot(w, &cac2) - 1.0 / 15.0);
            r.push(dot(w, &ac(&c3)) - 1.0 / 20.0);
            let cacac: [f64; 7] = std::array::from_fn(|i| C[i] * ac(&ac(&C))[i]);
            r.push(dot(w, &cacac) - 1.0 / 30.0);
            let c_ac: [f64; 7] = std::array::from_fn(|i| C[i] * ac(&C)[i]);
            r.push(dot(w, &ac(&c_ac)) - 1.0 / 40.0);
            r.push(dot(w, &ac(&ac(&c2))) - 1.0 / 60.0);
            r.push(dot(w, &ac(&ac(&ac(&C)))) - 1.0 / 120.0);
        }
        r
    };
    for (i, r) in cond(&B, 5).iter().enumerate() {
        assert!(r.abs() < 1e-14, "b condition {i}: {r}");
    }
    for (i, r) in cond(&B_HAT, 4).iter().enumerate() {
        assert!(r.abs() < 1e-14, "b̂ condition {i}: {r}");
    }
    for i in 0..7 {
        assert!((E[i] - (B[i] - B_HAT[i])).abs() < 1e-15, "e{i}");
    }
    // FSAL: b equals the last row of A.
    for j in 0..6 {
        assert_eq!(B[j], A[6][j]);
    }
}
