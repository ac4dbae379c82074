//! The mode-coupling model against code that shares nothing with it: stiffness terms and
//! the quartic's coefficients expanded by hand, its roots by Aberth–Ehrlich iteration
//! with Newton polish (no nalgebra), the damped onset by the Routh–Hurwitz condition,
//! and the growth rate of the nonlinear time run.
//!
//! Geometries are drawn from a fixed-seed generator over the whole range of angles
//! and stiffnesses, not only the preset.
#![allow(clippy::needless_range_loop, clippy::unwrap_used)] // index loops read like the maths; test code

use numerics::events::Model;
use physics::contact::{Contact, CoupledColumn, Phase};
use physics::friction::FrictionCurve;
use physics::mode_coupling::{
    run_response, CouplingResponse, CouplingRun, Eigen, ModeCouplingError, ModeCouplingInput,
};
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test;

// ------------------------------------------------------------- helpers

/// Deterministic numbers in [0, 1) (an LCG: the tests need no RNG crate).
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

#[allow(clippy::too_many_arguments)]
fn input(
    m: f64,
    k1: f64,
    k2: f64,
    a1: f64,
    a2: f64,
    kc: f64,
    cx: f64,
    cy: f64,
) -> ModeCouplingInput {
    ModeCouplingInput {
        mass_kg: m,
        k1_n_m: k1,
        k2_n_m: k2,
        alpha1_deg: a1,
        alpha2_deg: a2,
        contact_stiffness_n_m: kc,
        preload_n: 5e3,
        damping_x_ns_m: cx,
        damping_y_ns_m: cy,
    }
}

fn random_input(r: &mut Lcg, damped: bool) -> ModeCouplingInput {
    let m = r.range(0.2, 20.0);
    let (cx, cy) = if damped {
        (r.range(0.0, 200.0), r.range(0.0, 200.0))
    } else {
        (0.0, 0.0)
    };
    input(
        m,
        r.range(1e4, 2e6),
        r.range(1e4, 2e6),
        r.range(0.0, 180.0),
        r.range(0.0, 180.0),
        r.range(1e4, 3e6),
        cx,
        cy,
    )
}

/// (k11, k12, k22) from the spring geometry, written out again.
fn springs(p: &ModeCouplingInput) -> (f64, f64, f64) {
    let (a1, a2) = (p.alpha1_deg.to_radians(), p.alpha2_deg.to_radians());
    let (k1, k2) = (p.k1_n_m, p.k2_n_m);
    (
        k1 * a1.cos().powi(2) + k2 * a2.cos().powi(2),
        k1 * a1.sin() * a1.cos() + k2 * a2.sin() * a2.cos(),
        k1 * a1.sin().powi(2) + k2 * a2.sin().powi(2),
    )
}

/// Closed-form undamped merging point μ* = [(k11 − k22 − k_c)²/(4 k21) + k12]/k_c.
fn closed_form_mu_star(p: &ModeCouplingInput) -> Option<f64> {
    let (k11, k12, k22) = springs(p);
    let kc = p.contact_stiffness_n_m;
    // A k12 at the round-off of the angles' sin·cos (cos 90° = 6e-17) is zero.
    (k12 > 1e-14 * (p.k1_n_m + p.k2_n_m))
        .then(|| ((k11 - k22 - kc).powi(2) / (4.0 * k12) + k12) / kc)
}

/// Discriminant tr² − 4 det of K(μ)/m, from K as the crate returns it [1/s⁴].
fn discriminant(p: &ModeCouplingInput, mu: f64) -> f64 {
    let k = p.stiffness_matrix(mu);
    let m = p.mass_kg;
    let tr = (k[0][0] + k[1][1]) / m;
    let det = (k[0][0] * k[1][1] - k[0][1] * k[1][0]) / (m * m);
    tr * tr - 4.0 * det
}

/// Coefficients a0 … a4 of det(λ² m I + λ C + K(μ)), expanded by hand.
fn quartic(p: &ModeCouplingInput, mu: f64) -> [f64; 5] {
    let (k11, k12, k22) = springs(p);
    let (m, kc, cx, cy) = (
        p.mass_kg,
        p.contact_stiffness_n_m,
        p.damping_x_ns_m,
        p.damping_y_ns_m,
    );
    let kyy = k22 + kc;
    // (m λ² + c_x λ + k11)(m λ² + c_y λ + kyy) − k21 (k12 − μ k_c)
    [
        k11 * kyy - k12 * (k12 - mu * kc),
        cx * kyy + cy * k11,
        m * (k11 + kyy) + cx * cy,
        m * (cx + cy),
        m * m,
    ]
}

#[derive(Clone, Copy, Debug, PartialEq)]
struct C64 {
    re: f64,
    im: f64,
}

impl C64 {
    fn new(re: f64, im: f64) -> Self {
        C64 { re, im }
    }
    fn add(self, o: C64) -> C64 {
        C64::new(self.re + o.re, self.im + o.im)
    }
    fn sub(self, o: C64) -> C64 {
        C64::new(self.re - o.re, self.im - o.im)
    }
    fn mul(self, o: C64) -> C64 {
        C64::new(
            self.re * o.re - self.im * o.im,
            self.re * o.im + self.im * o.re,
        )
    }
    fn div(self, o: C64) -> C64 {
        let d = o.re * o.re + o.im * o.im;
        C64::new(
            (self.re * o.re + self.im * o.im) / d,
            (self.im * o.re - self.re * o.im) / d,
        )
    }
    fn abs(self) -> f64 {
        self.re.hypot(self.im)
    }
}

/// p(z) and p'(z) by Horner, coefficients ascending.
fn horner(c: &[f64; 5], z: C64) -> (C64, C64) {
    let mut p = C64::new(c[4], 0.0);
    let mut dp = C64::new(0.0, 0.0);
    for i in (0..4).rev() {
        dp = dp.mul(z).add(p);
        p = p.mul(z).add(C64::new(c[i], 0.0));
    }
    (p, dp)
}

/// Roots of the quartic by Aberth–Ehrlich on the polynomial in z = λ/ω0 (monic, O(1)
/// coefficients), then Newton polish; returned in λ [1/s].
fn quartic_roots(a: &[f64; 5], omega0: f64) -> [C64; 4] {
    let b: [f64; 5] = std::array::from_fn(|i| a[i] / (a[4] * omega0.powi(4 - i as i32)));
    let radius = 1.0 + b[..4].iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let mut z: [C64; 4] = std::array::from_fn(|i| {
        let th = 0.4 + std::f64::consts::TAU * i as f64 / 4.0;
        C64::new(0.5 * radius * th.cos(), 0.5 * radius * th.sin())
    });
    for _ in 0..500 {
        let mut moved = 0.0f64;
        for i in 0..4 {
            let (p, dp) = horner(&b, z[i]);
            if p.abs() == 0.0 {
                continue;
            }
            let w = p.div(dp);
            let mut s = C64::new(0.0, 0.0);
            for j in 0..4 {
                if j != i {
                    s = s.add(C64::new(1.0, 0.0).div(z[i].sub(z[j])));
                }
            }
            let step = w.div(C64::new(1.0, 0.0).sub(w.mul(s)));
            z[i] = z[i].sub(step);
            moved = moved.max(step.abs() / z[i].abs().max(1e-300));
        }
        if moved < 1e-15 {
            break;
        }
    }
    for zi in z.iter_mut() {
        for _ in 0..3 {
            let (p, dp) = horner(&b, *zi);
            if dp.abs() > 0.0 {
                *zi = zi.sub(p.div(dp));
            }
        }
    }
    z.map(|v| C64::new(v.re * omega0, v.im * omega0))
}

/// Largest relative distance from each crate eigenvalue to a distinct quartic root.
fn match_error(ev: &[Eigen; 4], roots: &[C64; 4]) -> f64 {
    let mut used = [false; 4];
    let mut worst = 0.0f64;
    for e in ev {
        assert!(e.re_1_s.is_finite() && e.im_rad_s.is_finite(), "{ev:?}");
        let l = C64::new(e.re_1_s, e.im_rad_s);
        let (j, d) = (0..4)
            .filter(|&j| !used[j])
            .map(|j| (j, l.sub(roots[j]).abs()))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap();
        used[j] = true;
        worst = worst.max(d / roots[j].abs());
    }
    worst
}

fn max_re(ev: &[Eigen; 4]) -> f64 {
    ev.iter()
        .map(|e| e.re_1_s)
        .fold(f64::NEG_INFINITY, f64::max)
}

fn max_abs(ev: &[Eigen; 4]) -> f64 {
    ev.iter().map(|e| e.modulus_1_s()).fold(0.0, f64::max)
}

/// Damped onset from the Routh–Hurwitz boundary a3 a2 a1 − a4 a1² − a3² a0 = 0, which
/// only a0 (linear in μ, slope k_c k21) depends on. `None` unless k21 > 0, c_x + c_y > 0.
fn hurwitz_mu(p: &ModeCouplingInput) -> Option<f64> {
    let (_, k12, _) = springs(p);
    let a = quartic(p, 0.0);
    if !(k12 > 0.0) || !(a[3] > 0.0) {
        return None;
    }
    let a0_star = (a[3] * a[2] * a[1] - a[4] * a[1] * a[1]) / (a[3] * a[3]);
    Some((a0_star - a[0]) / (p.contact_stiffness_n_m * k12))
}

// ------------------------------------------------------------- undamped onset

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn undamped_onset_is_the_closed_form_and_the_frequencies_merge_there() {
    let mut preset = ModeCouplingInput::preset();
    preset.damping_x_ns_m = 0.0;
    preset.damping_y_ns_m = 0.0;
    let mut geometries = vec![
        preset,
        input(1.0, 1e6, 0.5e6, 45.0, 135.0, 0.3e6, 0.0, 0.0),
        input(2.5, 3e5, 8e5, 150.0, 20.0, 6e5, 0.0, 0.0),
        input(0.7, 1.2e6, 2e5, 10.0, 100.0, 2e6, 0.0, 0.0),
        // k21 < 0: no merging for μ ≥ 0.
        input(1.0, 0.5e6, 1e6, 30.0, 150.0, 1e6, 0.0, 0.0),
        input(3.0, 2e5, 8e5, 40.0, 160.0, 4e5, 0.0, 0.0),
        // k21 = 0 (one spring along x, one along y).
        input(1.0, 1e6, 1e6, 0.0, 90.0, 1e6, 0.0, 0.0),
    ];
    let mut r = Lcg(0x5eed_0001);
    for _ in 0..40 {
        geometries.push(random_input(&mut r, false));
    }
    let (mut flutter, mut none, mut worst_closed, mut worst_disc) = (0, 0, 0.0f64, 0.0f64);
    let mut worst_scan = 0.0f64;
    for p in &geometries {
        let (_, k12, _) = springs(p);
        match (p.mu_critical_undamped(), closed_form_mu_star(p)) {
            (Some(mu), Some(cf)) => {
                flutter += 1;
                let e = (mu - cf).abs() / cf.max(1.0);
                worst_closed = worst_closed.max(e);
                assert!(e < 1e-10, "{p:?}: {mu} vs {cf}");
                // At μ* the eigenvalues of K/m coincide; just below they are real and
                // distinct, just above a complex pair.
                let k = p.stiffness_matrix(0.0);
                let scale = ((k[0][0] + k[1][1]) / p.mass_kg).powi(2);
                let d0 = discriminant(p, mu) / scale;
                worst_disc = worst_disc.max(d0.abs());
                assert!(d0.abs() < 1e-12, "{p:?}: D(μ*)/tr² = {d0:e}");
                assert!(discriminant(p, mu * (1.0 - 1e-6)) > 0.0, "{p:?}");
                assert!(discriminant(p, mu * (1.0 + 1e-6)) < 0.0, "{p:?}");
                // The merged frequency is √(tr/2)/2π.
                let tr = (k[0][0] + k[1][1]) / p.mass_kg;
                let f = p.merge_frequency_hz().unwrap();
                assert!((f - (tr / 2.0).sqrt() / std::f64::consts::TAU).abs() < 1e-9 * f);
                // The damping-free scan finds the same point: to its 1e-8 bisection, plus
                // the round-off of Re λ next to the double root (~ε/√(μ* − μ), which
                // passes the growth tolerance a few 1e-9 μ* before the merge).
                let scan = p.mu_critical(2.0 * mu + 0.5).unwrap();
                let e = (scan - mu).abs();
                worst_scan = worst_scan.max(e / mu.max(1.0));
                assert!(e < 1e-8 + 5e-9 * mu, "{p:?}: scan {scan} vs {mu}");
            }
            (None, None) => {
                none += 1;
                assert!(k12 <= 1e-14 * (p.k1_n_m + p.k2_n_m));
                // D(μ) never falls to zero for μ ≥ 0.
                let top = p.mu_divergence().unwrap_or(5.0).min(5.0);
                for i in 0..=200 {
                    let mu = top * i as f64 / 200.0 * 0.999;
                    assert!(discriminant(p, mu) >= 0.0, "{p:?} at μ = {mu}");
                }
            }
            (a, b) => panic!("{p:?}: crate {a:?}, closed form {b:?}"),
        }
    }
    eprintln!(
        "{flutter} flutter and {none} non-flutter geometries; worst |μ − closed form| {worst_closed:.1e}, worst |D(μ*)|/tr² {worst_disc:.1e}, worst |scan − μ*|/max(1, μ*) {worst_scan:.1e}"
    );
    assert!(flutter >= 10 && none >= 10);
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn reference_case_of_hoffmann_2002_merges_at_friction_coupling_one() {
    // Hoffmann et al. (2002) normalise their reference case to ẍ = −2x − (1 − D) y,
    // ÿ = −x − 2y with D = μ k_c (as retold by secondary accounts of the paper): the
    // frequencies merge at D = 1, at ω² = 2, with s² = −2 ± √(1 − D). Here in units of
    // k = 10⁵ N/m and m = 1 kg: k11 = 2k, k12 = k21 = k, k22 + k_c = 2k, from one spring
    // k1 = 2.5k at α1 = atan(1/2) (k22 = 0.5k) and k_c = 1.5k.
    let k = 1e5;
    let p = input(
        1.0,
        2.5 * k,
        0.0,
        0.5f64.atan().to_degrees(),
        90.0,
        1.5 * k,
        0.0,
        0.0,
    );
    let kc = p.contact_stiffness_n_m;
    let mu_star = p.mu_critical_undamped().unwrap();
    assert!(
        (mu_star * kc / k - 1.0).abs() < 1e-12,
        "D* = {}",
        mu_star * kc / k
    );
    let f = p.merge_frequency_hz().unwrap();
    assert!((f - (2.0 * k).sqrt() / std::f64::consts::TAU).abs() < 1e-9 * f);
    for d in [0.0, 0.5, 0.9, 1.5, 3.0] {
        let ev = p.eigenvalues(d * k / kc);
        // s² = −2 ± √(1 − D) (complex for D > 1), in units of k/m.
        let root = if d <= 1.0 {
            (C64::new((1.0 - d).sqrt(), 0.0), true)
        } else {
            (C64::new(0.0, (d - 1.0).sqrt()), false)
        };
        for sign in [1.0, -1.0] {
            let s2 = C64::new(-2.0 + sign * root.0.re, sign * root.0.im);
            // Both square roots of s² are eigenvalues (λ/√(k/m)).
            let r = s2.abs().sqrt();
            let th = 0.5 * s2.im.atan2(s2.re);
            for z in [
                C64::new(r * th.cos(), r * th.sin()),
                C64::new(-r * th.cos(), -r * th.sin()),
            ] {
                let w = (k / p.mass_kg).sqrt();
                let l = C64::new(z.re * w, z.im * w);
                let near = ev
                    .iter()
                    .map(|e| C64::new(e.re_1_s, e.im_rad_s).sub(l).abs())
                    .fold(f64::INFINITY, f64::min);
                assert!(near < 1e-9 * l.abs(), "D = {d}: {l:?} not in {ev:?}");
            }
        }
        assert_eq!(max_re(&ev) > 1e-6 * max_abs(&ev), !root.1, "D = {d}");
    }
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn undamped_eigenvalues_are_neutral_below_onset_and_one_pair_grows_above() {
    let mut r = Lcg(0x5eed_0002);
    let mut checked = 0;
    let mut worst_neutral = 0.0f64;
    while checked < 30 {
        let p = random_input(&mut r, false);
        let Some(mu_star) = p.mu_critical_undamped() else {
            continue;
        };
        checked += 1;
        for i in 0..=50 {
            let mu = mu_star * (1.0 - 1e-3) * i as f64 / 50.0;
            let ev = p.eigenvalues(mu);
            let scale = max_abs(&ev);
            for e in &ev {
                worst_neutral = worst_neutral.max(e.re_1_s.abs() / scale);
                assert!(e.re_1_s.abs() <= 1e-9 * scale, "{p:?} at μ = {mu}: {ev:?}");
            }
        }
        for f in [1.0 + 1e-3, 1.1, 1.5, 3.0] {
            let mu = mu_star * f;
            let ev = p.eigenvalues(mu);
            let scale = max_abs(&ev);
            let growing: Vec<&Eigen> = ev.iter().filter(|e| e.re_1_s > 1e-6 * scale).collect();
            assert_eq!(growing.len(), 2, "{p:?} at μ = {mu}: {ev:?}");
            // …a conjugate pair, mirrored by a decaying one (undamped: λ, −λ̄).
            assert!((growing[0].im_rad_s + growing[1].im_rad_s).abs() < 1e-9 * scale);
            assert!(growing[0].im_rad_s.abs() > 0.0);
            assert!(
                (max_re(&ev) + ev.iter().map(|e| e.re_1_s).fold(f64::INFINITY, f64::min)).abs()
                    < 1e-9 * scale
            );
        }
    }
    eprintln!("worst |Re λ|/|λ| below onset, undamped: {worst_neutral:.1e}");
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn negative_coupling_diverges_statically_instead_of_fluttering() {
    // k1 < k2 at 30°/150°: k21 < 0.
    let p = input(1.0, 0.5e6, 1e6, 30.0, 150.0, 1e6, 0.0, 0.0);
    let (k11, k12, k22) = springs(&p);
    assert!(k12 < 0.0);
    assert_eq!(p.mu_critical_undamped(), None);
    let kc = p.contact_stiffness_n_m;
    let expect = (k11 * (k22 + kc) - k12 * k12) / (kc * -k12);
    let mu_div = p.mu_divergence().unwrap();
    assert!(
        (mu_div - expect).abs() < 1e-12 * expect,
        "{mu_div} vs {expect}"
    );
    // Below: neutral; above: one real eigenvalue > 0 (Im = 0).
    let ev = p.eigenvalues(0.99 * mu_div);
    assert!(ev.iter().all(|e| e.re_1_s.abs() <= 1e-9 * max_abs(&ev)));
    let ev = p.eigenvalues(1.01 * mu_div);
    let g = ev.iter().find(|e| e.re_1_s > 0.0).unwrap();
    assert_eq!(g.im_rad_s, 0.0, "{ev:?}");
    // Damping does not move it (a0 holds no damping) and the scan finds it.
    let mut d = p.clone();
    d.damping_x_ns_m = 30.0;
    d.damping_y_ns_m = 7.0;
    let scan = d.mu_critical(3.0 * mu_div).unwrap();
    assert!((scan - mu_div).abs() < 2e-8, "{scan} vs {mu_div}");
    assert!(!d.damping_paradox(3.0 * mu_div).damping_destabilises);
    // No steady sliding beyond it.
    assert!(matches!(
        p.equilibrium(1.01 * mu_div),
        Err(ModeCouplingError::NoSteadySliding { .. })
    ));
}

// ------------------------------------------------------------- eigenvalues

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn eigenvalues_are_the_roots_of_the_hand_expanded_quartic() {
    let mut r = Lcg(0x5eed_0003);
    let mut worst = 0.0f64;
    let mut worst_case = String::new();
    for n in 0..400 {
        let p = random_input(&mut r, n % 2 == 0);
        let mu = r.range(0.0, 1.5);
        let (k11, _, k22) = springs(&p);
        let omega0 = ((k11 + k22 + p.contact_stiffness_n_m) / p.mass_kg).sqrt();
        let roots = quartic_roots(&quartic(&p, mu), omega0);
        // The roots are roots: the scaled polynomial vanishes at each.
        let ev = p.eigenvalues(mu);
        let e = match_error(&ev, &roots);
        if e > worst {
            worst = e;
            worst_case = format!("{p:?} μ = {mu}");
        }
        assert!(e < 1e-9, "{p:?} at μ = {mu}: {e:e}\n{ev:?}\n{roots:?}");
        // The derived fields.
        for v in &ev {
            let f = v.im_rad_s.abs() / std::f64::consts::TAU;
            assert!(
                (v.frequency_hz - f).abs() <= 1e-12 * f.max(1.0),
                "{p:?} μ = {mu}: {v:?}"
            );
            assert!((v.damping_ratio + v.re_1_s / v.modulus_1_s()).abs() < 1e-12);
        }
        assert_eq!(p.max_growth_rate_1_s(mu), max_re(&ev));
    }
    eprintln!("worst relative distance to the quartic's roots: {worst:.1e} ({worst_case})");
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn stiffness_matrix_is_the_linearisation() {
    let mut r = Lcg(0x5eed_0004);
    for _ in 0..50 {
        let p = random_input(&mut r, true);
        let mu = r.range(0.0, 2.0);
        let (k11, k12, k22) = springs(&p);
        let kc = p.contact_stiffness_n_m;
        let k = p.stiffness_matrix(mu);
        let want = [[k11, k12 - mu * kc], [k12, k22 + kc]];
        for i in 0..2 {
            for j in 0..2 {
                assert!((k[i][j] - want[i][j]).abs() < 1e-9 * (k11 + k22 + kc));
            }
        }
        // The Jacobian of the nonlinear right-hand side at the equilibrium is the
        // linear state matrix (central differences).
        let Ok(([x, y], _)) = p.equilibrium(mu) else {
            continue;
        };
        let s0 = [x, y, 0.0, 0.0];
        let m = p.block(&CouplingRun::new(FrictionCurve::Constant { mu }, 5.0), s0);
        let slip = Phase::Slip { direction: 1 };
        for j in 0..4 {
            let h = if j < 2 { 1e-9 } else { 1e-6 };
            let (mut a, mut b) = (s0, s0);
            a[j] += h;
            b[j] -= h;
            let (mut fa, mut fb) = ([0.0; 4], [0.0; 4]);
            m.rhs(slip, 0.0, &a, &mut fa);
            m.rhs(slip, 0.0, &b, &mut fb);
            let col: Vec<f64> = (0..4).map(|i| (fa[i] - fb[i]) / (2.0 * h)).collect();
            let want_col = match j {
                0 | 1 => [0.0, 0.0, -k[0][j] / p.mass_kg, -k[1][j] / p.mass_kg],
                2 => [1.0, 0.0, -p.damping_x_ns_m / p.mass_kg, 0.0],
                _ => [0.0, 1.0, 0.0, -p.damping_y_ns_m / p.mass_kg],
            };
            for i in 0..4 {
                let scale = want_col.iter().fold(1.0f64, |s, v| s.max(v.abs()));
                assert!(
                    (col[i] - want_col[i]).abs() < 1e-5 * scale,
                    "{j}: {col:?} vs {want_col:?}"
                );
            }
        }
    }
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn locus_spans_the_range_with_the_eigenvalues_of_each_mu() {
    let p = input(1.7, 7e5, 2e5, 25.0, 140.0, 9e5, 12.0, 30.0);
    let l = p.locus(0.1, 0.9, 9);
    assert_eq!(l.len(), 9);
    assert_eq!(l[0].mu, 0.1);
    assert!((l[8].mu - 0.9).abs() < 1e-15);
    for pt in &l {
        assert_eq!(pt.eigenvalues, p.eigenvalues(pt.mu));
    }
    assert_eq!(p.locus(0.3, 0.5, 1)[0].mu, 0.3);
    assert!(p.locus(0.3, 0.5, 0).is_empty());
}

// ------------------------------------------------------------- symmetric springs

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn symmetric_springs_never_flutter() {
    // k1 = k2, α2 = 180° − α1: k12 = k21 = 0; K(μ) is upper triangular and its
    // eigenvalues do not depend on μ. (α1 = 30° with k_c = k would make k11 = k22 + k_c,
    // a double root with a Jordan block, and is avoided.)
    for (a1, k, kc, m) in [
        (30.0, 1e6, 0.4e6, 1.0),
        (45.0, 5e5, 2e6, 2.0),
        (60.0, 2e6, 1e5, 0.5),
        (15.0, 3e5, 7e5, 4.0),
        (80.0, 1e6, 1e6, 1.0),
    ] {
        for (cx, cy) in [(0.0, 0.0), (20.0, 5.0), (0.0, 40.0), (15.0, 15.0)] {
            let p = input(m, k, k, a1, 180.0 - a1, kc, cx, cy);
            let (_, k12, _) = springs(&p);
            assert!(k12.abs() < 1e-9 * k);
            assert_eq!(p.mu_critical_undamped(), None, "{p:?}");
            assert_eq!(p.mu_critical(5.0), None, "{p:?}");
            for i in 0..=100 {
                let mu = 5.0 * i as f64 / 100.0;
                let ev = p.eigenvalues(mu);
                let g = max_re(&ev);
                // A mode without its own damper stays neutral.
                if cx == 0.0 || cy == 0.0 {
                    assert!(g.abs() <= 1e-9 * max_abs(&ev), "{p:?} μ = {mu}: {ev:?}");
                } else {
                    assert!(g <= 0.0, "{p:?} μ = {mu}: {ev:?}");
                }
            }
        }
    }
}

// ------------------------------------------------------------- damping

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn damped_onset_is_the_routh_hurwitz_boundary() {
    let mut r = Lcg(0x5eed_0005);
    let (mut n, mut worst) = (0, 0.0f64);
    while n < 40 {
        let p = random_input(&mut r, true);
        let Some(h) = hurwitz_mu(&p) else {
            continue;
        };
        n += 1;
        let mu_max = 2.0 * h + 0.5;
        let scan = p.mu_critical(mu_max).unwrap();
        let e = (scan - h).abs();
        worst = worst.max(e);
        assert!(e < 1e-8, "{p:?}: scan {scan} vs Hurwitz {h}");
        // Stable just below, unstable just above.
        assert!(p.max_growth_rate_1_s(h * (1.0 - 1e-4)) < 0.0);
        assert!(p.max_growth_rate_1_s(h * (1.0 + 1e-4)) > 0.0);
        // And none below h: a stricter limit shows nothing.
        assert_eq!(p.mu_critical(0.999 * h), None);
    }
    eprintln!("worst |μ_scan − μ_Hurwitz|: {worst:.1e}");
}

/// The chain's report searches the onset over every μ a scenario accepts, not only the
/// slider's span (0.05–0.6): an onset above the slider is reported, and is Hurwitz's.
#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn the_reported_onset_above_the_slider_is_the_routh_hurwitz_boundary() {
    let mut r = Lcg(0x5eed_00a1);
    let mut n = 0;
    while n < 6 {
        let p = random_input(&mut r, true);
        let Some(h) = hurwitz_mu(&p).filter(|h| (0.7..1.9).contains(h)) else {
            continue;
        };
        let mut s = study::Scenario::mode_coupling();
        let text = |v: f64| format!("{v}");
        s.apply_pairs([
            ("mc_mass_kg", text(p.mass_kg).as_str()),
            ("mc_k1_n_m", &text(p.k1_n_m)),
            ("mc_k2_n_m", &text(p.k2_n_m)),
            ("mc_alpha1_deg", &text(p.alpha1_deg)),
            ("mc_alpha2_deg", &text(p.alpha2_deg)),
            ("mc_contact_stiffness_n_m", &text(p.contact_stiffness_n_m)),
            ("mc_damping_x_ns_m", &text(p.damping_x_ns_m)),
            ("mc_damping_y_ns_m", &text(p.damping_y_ns_m)),
            ("material", "constant"),
            ("mu_constant", "0.3"),
            ("duration_s", "0.05"),
        ])
        .unwrap();
        let Ok(res) = study::run(&s) else {
            continue;
        };
        n += 1;
        let mc = res.mode_coupling.as_ref().unwrap();
        let found = mc
            .mu_critical
            .unwrap_or_else(|| panic!("{p:?}: no onset, Hurwitz {h}"));
        assert!((found - h).abs() < 1e-7, "{p:?}: {found} vs Hurwitz {h}");
        // Damping destabilises exactly when the damped onset lies below the undamped.
        if let Some(u) = mc.mu_critical_undamped {
            assert_eq!(mc.damping_destabilises, h < u - 1e-6, "{h} vs {u}");
        }
    }
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn unequal_damping_lowers_the_onset_and_proportional_damping_does_not() {
    // Unequal c_x, c_y: the damping paradox.
    for p in [
        ModeCouplingInput::preset(),
        input(2.0, 8e5, 3e5, 35.0, 140.0, 5e5, 40.0, 4.0),
        input(0.8, 6e5, 2e5, 20.0, 130.0, 1.5e6, 2.0, 25.0),
    ] {
        let d = p.damping_paradox(2.0);
        let (u, c) = (
            d.mu_critical_undamped.unwrap(),
            d.mu_critical_damped.unwrap(),
        );
        assert!(d.damping_destabilises && c < u, "{p:?}: {d:?}");
        // The vanishing-damping limit (same ratio) lies below μ* too, and the scan
        // approaches it as the damping shrinks.
        let lim = d.mu_critical_vanishing_damping.unwrap();
        assert!(lim < u);
        let mut small = p.clone();
        small.damping_x_ns_m *= 1e-3;
        small.damping_y_ns_m *= 1e-3;
        let s = small.mu_critical(2.0).unwrap();
        assert!((s - lim).abs() < 1e-5 * u, "{s} vs limit {lim}");
        eprintln!("{p:?}: μ* = {u:.6}, damped {c:.6}, vanishing-damping limit {lim:.6}");
    }
    // Proportional damping C = β M (c_x = c_y, M = m I): the onset is not lowered.
    for p in [
        input(1.0, 1e6, 0.5e6, 30.0, 150.0, 1e6, 20.0, 20.0),
        input(2.0, 8e5, 3e5, 35.0, 140.0, 5e5, 60.0, 60.0),
        input(0.8, 6e5, 2e5, 20.0, 130.0, 1.5e6, 1.0, 1.0),
    ] {
        let d = p.damping_paradox(5.0);
        let (u, c) = (
            d.mu_critical_undamped.unwrap(),
            d.mu_critical_damped.unwrap(),
        );
        assert!(!d.damping_destabilises && c >= u - 2e-8, "{p:?}: {d:?}");
        assert!((d.mu_critical_vanishing_damping.unwrap() - u).abs() < 1e-12 * u);
    }
}

// ------------------------------------------------------------- time runs

fn run_at(p: &ModeCouplingInput, mu: f64, duration_s: f64) -> CouplingResponse {
    let mut run = CouplingRun::new(FrictionCurve::Constant { mu }, 10.0);
    run.duration_s = duration_s;
    run.disturbance_m = 1e-7;
    run_response(p, &run).unwrap()
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn growth_of_the_time_run_just_above_onset_is_max_re_lambda() {
    for p in [
        ModeCouplingInput::preset(),
        input(2.0, 8e5, 3e5, 35.0, 140.0, 5e5, 40.0, 4.0),
        input(0.6, 4e5, 1e5, 40.0, 165.0, 3e5, 10.0, 10.0),
    ] {
        let mu_c = p.mu_critical(2.0).unwrap();
        // Just above onset: about 1 % of μ_crit.
        let mu = mu_c * 1.01;
        let sigma = p.max_growth_rate_1_s(mu);
        assert!(sigma > 0.0);
        // Long enough for e^4 of growth.
        let r = run_at(&p, mu, (4.0 / sigma).min(20.0));
        let g = r.measured_growth_rate_1_s.unwrap();
        let e = (g - sigma).abs() / sigma;
        eprintln!(
            "μ_crit {mu_c:.6}, μ {mu:.6}: max Re λ {sigma:.5} 1/s, fitted {g:.5} 1/s ({e:.1e}), {} peaks",
            r.fit_peaks
        );
        assert!(e < 0.02, "{p:?}: {g} vs {sigma}");
        assert_eq!(r.predicted_growth_rate_1_s, sigma);
        assert!(r.first_stick_s.is_none() && r.contact_lost_s.is_none());
        assert_eq!(r.run.phases.len(), 1);
        // Just below onset the run decays at the rate of the least stable mode.
        let mu = mu_c * 0.99;
        let sigma = p.max_growth_rate_1_s(mu);
        let r = run_at(&p, mu, (4.0 / -sigma).min(20.0));
        let g = r.measured_growth_rate_1_s.unwrap();
        assert!(
            g < 0.0 && (g - sigma).abs() < 0.02 * -sigma,
            "{g} vs {sigma}"
        );
    }
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn time_run_records_forces_and_stops_where_v_rel_reaches_zero() {
    let p = input(1.3, 9e5, 2e5, 30.0, 155.0, 8e5, 5.0, 15.0);
    let mu = 1.5 * p.mu_critical(2.0).unwrap();
    let mut run = CouplingRun::new(FrictionCurve::Constant { mu }, 0.05);
    run.duration_s = 2.0;
    run.contact = Contact::StopAtStick;
    let r = run_response(&p, &run).unwrap();
    let ts = r
        .first_stick_s
        .expect("a slow tread sticks as the flutter grows");
    assert!(ts < 2.0 && r.run.end_time_s == ts && r.run.stopped);
    let t = r.col(CoupledColumn::Time);
    assert!(t[t.len() - 1] <= ts);
    assert!(r.col(CoupledColumn::Xdot).iter().all(|&v| v < 0.05));
    // Forces as defined: N = max(0, N0 + k_c y), F = μ N.
    let (y, n, f) = (
        r.col(CoupledColumn::Y),
        r.col(CoupledColumn::Normal),
        r.col(CoupledColumn::Friction),
    );
    for k in 0..t.len() {
        let want = (p.preload_n + p.contact_stiffness_n_m * y[k]).max(0.0);
        assert!((n[k] - want).abs() <= 1e-9 * p.preload_n);
        assert!((f[k] - mu * want).abs() <= 1e-9 * p.preload_n);
    }
    // The equilibrium's normal force N0 det K(0)/det K(μ).
    let n_eq = p.preload_n * p.stiffness_determinant_n2_m2(0.0) / p.stiffness_determinant_n2_m2(mu);
    assert!((r.equilibrium_normal_force_n - n_eq).abs() < 1e-9 * n_eq);
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn a_falling_friction_law_acts_as_negative_tangential_damping_in_the_run() {
    // μ(v) = μ_k + (μ_s − μ_k) e^{−v/v_s}: about steady sliding the friction force
    // μ(v_w − ẋ) N adds −N_eq μ'(v_w) ẋ, i.e. c_x → c_x + N_eq μ'(v_w) (μ' < 0).
    let mut p = input(1.0, 1e6, 0.5e6, 30.0, 150.0, 1e6, 150.0, 5.0);
    p.preload_n = 1000.0;
    let (mu_s, mu_k, v_s, v_w) = (0.45, 0.2, 1.0, 1.5);
    // Stribeck's curve with δ = 1 and no viscous term is the exponential fall.
    let law = FrictionCurve::Stribeck {
        mu_coulomb: mu_k,
        mu_static: mu_s,
        stribeck_speed_m_s: v_s,
        exponent: 1.0,
        viscous_s_m: 0.0,
    };
    let mu = mu_k + (mu_s - mu_k) * (-v_w / v_s).exp();
    let slope = -(mu_s - mu_k) / v_s * (-v_w / v_s).exp();
    let (k11, k12, k22) = springs(&p);
    let kc = p.contact_stiffness_n_m;
    let det = |mu: f64| k11 * (k22 + kc) - k12 * (k12 - mu * kc);
    let n_eq = p.preload_n * det(0.0) / det(mu);
    let mut eff = p.clone();
    eff.damping_x_ns_m += n_eq * slope;
    assert!(eff.damping_x_ns_m > 0.0 && eff.damping_x_ns_m < p.damping_x_ns_m - 10.0);
    let sigma = eff.max_growth_rate_1_s(mu);
    let mut run = CouplingRun::new(law, v_w);
    run.duration_s = (4.0 / sigma.abs()).min(10.0);
    let r = run_response(&p, &run).unwrap();
    assert!((r.mu_steady - mu).abs() < 1e-15);
    assert!((r.equilibrium_normal_force_n - n_eq).abs() < 1e-9 * n_eq);
    assert!((r.predicted_growth_rate_1_s - sigma).abs() < 1e-9 * sigma.abs());
    let g = r.measured_growth_rate_1_s.unwrap();
    eprintln!("falling μ(v): predicted {sigma:.5} 1/s, fitted {g:.5} 1/s");
    assert!((g - sigma).abs() < 0.02 * sigma.abs(), "{g} vs {sigma}");
    // Friction force column uses μ(v_rel).
    let (xd, n, fr) = (
        r.col(CoupledColumn::Xdot),
        r.col(CoupledColumn::Normal),
        r.col(CoupledColumn::Friction),
    );
    for k in (0..xd.len()).step_by(97) {
        let v = v_w - xd[k];
        let f = (mu_k + (mu_s - mu_k) * (-v / v_s).exp()) * n[k];
        assert!((fr[k] - f).abs() <= 1e-12 * p.preload_n);
    }
}

// ------------------------------------------------------------- stick and contact loss

/// Decoupled springs (k1 = k2, α2 = 180° − α1, so k12 = 0) with the block at y = 0:
/// the normal motion stays at rest, N = N0, and the tangential motion is the classic
/// mass on a belt (Popp & Stelter 1990) with k = k11 — whose limit cycle is known in
/// closed form: stick 2Δ/v_b, slip (π + 2 atan(v_b/(ωΔ)))/ω, Δ = (μ_S − μ_K)N/k.
#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn decoupled_block_on_a_belt_has_the_closed_form_stick_slip_cycle() {
    for (alpha, mu_k, ratio, v_b, n0) in [
        (30.0, 0.3, 1.5, 0.1, 1000.0),
        (55.0, 0.2, 1.25, 0.05, 3000.0),
    ] {
        let mut p = input(1.2, 5e5, 5e5, alpha, 180.0 - alpha, 1e6, 0.0, 10.0);
        p.preload_n = n0;
        let (k11, k12, _) = springs(&p);
        assert!(k12.abs() < 1e-6 * k11);
        let mut run = CouplingRun::new(FrictionCurve::Constant { mu: mu_k }, v_b);
        run.contact = Contact::StickSlip {
            static_ratio: ratio,
        };
        run.ode.rtol = 1e-11;
        run.ode.atol = 1e-16;
        let model = p.block(&run, [0.0; 4]);
        let out = numerics::events::simulate(&model, 0.2, 20_000.0, &run.ode).unwrap();
        // The normal motion never starts.
        assert!(out.series.col(CoupledColumn::Y).iter().all(|&y| y == 0.0));
        let w = (k11 / p.mass_kg).sqrt();
        let delta = (ratio - 1.0) * mu_k * n0 / k11;
        let stick = 2.0 * delta / v_b;
        let slip = (std::f64::consts::PI + 2.0 * (v_b / (w * delta)).atan()) / w;
        let sticks: Vec<_> = out
            .phases
            .iter()
            .filter(|q| q.kind == Phase::Stick && q.end_s < 0.2)
            .collect();
        assert!(sticks.len() >= 4, "{:?}", out.phases);
        // From the end of the first stick on, the motion is the limit cycle.
        for pair in sticks.windows(2) {
            let (a, b) = (pair[0], pair[1]);
            let slip_got = b.start_s - a.end_s;
            assert!(
                (slip_got - slip).abs() < 1e-6 * slip,
                "slip {slip_got} vs {slip}"
            );
            let period = b.end_s - a.end_s;
            assert!(
                (period - slip - stick).abs() < 1e-6 * (slip + stick),
                "period {period} vs {}",
                slip + stick
            );
        }
        for q in &sticks[1..] {
            assert!(
                (q.duration_s() - stick).abs() < 1e-6 * stick,
                "stick {} vs {stick}",
                q.duration_s()
            );
        }
        // Peak displacement μ_K N/k + √(Δ² + (v_b/ω)²), to the sampling's resolution
        // (a sampled maximum is low by at most A (ω/f_s)²/8).
        let amp = (delta * delta + (v_b / w).powi(2)).sqrt();
        let peak = mu_k * n0 / k11 + amp;
        let t = out.series.col(CoupledColumn::Time);
        let x = out.series.col(CoupledColumn::X);
        let got = t
            .iter()
            .zip(x)
            .filter(|(&t, _)| t > sticks[0].end_s)
            .map(|(_, &x)| x)
            .fold(f64::MIN, f64::max);
        let res = amp * (w / 20_000.0).powi(2) / 8.0;
        assert!(
            got <= peak + 1e-9 * peak && got >= peak - res - 1e-9 * peak,
            "{got} vs {peak}"
        );
        // During stick the block moves with the belt and the contact carries R ≤ μ_S N.
        let (ph, xd, f) = (
            out.series.col(CoupledColumn::Phase),
            out.series.col(CoupledColumn::Xdot),
            out.series.col(CoupledColumn::Friction),
        );
        for k in 0..t.len() {
            if ph[k] == 1.0 {
                assert_eq!(xd[k], v_b);
                assert!(f[k].abs() <= ratio * mu_k * n0 * (1.0 + 1e-9));
                assert!((f[k] - k11 * x[k]).abs() <= 1e-9 * n0);
            }
        }
    }
}

/// Flutter on a fast tread grows until the block leaves it: the run goes on through
/// flights (no normal force, no friction) and landings.
#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn flutter_grows_into_loss_of_contact_and_the_run_carries_on() {
    let p = ModeCouplingInput::preset();
    let mu = 0.5;
    assert!(p.max_growth_rate_1_s(mu) > 50.0);
    let mut run = CouplingRun::new(FrictionCurve::Constant { mu }, 30.0);
    run.duration_s = 0.5;
    let r = run_response(&p, &run).unwrap();
    let lost = r.contact_lost_s.expect("the block leaves the tread");
    assert!(lost > 0.0 && lost < 0.5);
    assert!(r.separated_fraction > 0.0 && r.separated_fraction < 1.0);
    assert_eq!(r.run.end_time_s, 0.5);
    let names: Vec<&str> = r.run.events.iter().map(|e| e.name).collect();
    assert_eq!(names[0], "contact_lost");
    for w in names.windows(2) {
        if w[0] == "contact_lost" {
            assert_eq!(w[1], "contact_regained", "{names:?}");
        }
    }
    let (y, ph, n, f) = (
        r.col(CoupledColumn::Y),
        r.col(CoupledColumn::Phase),
        r.col(CoupledColumn::Normal),
        r.col(CoupledColumn::Friction),
    );
    let scale = p.preload_n;
    for k in 0..y.len() {
        let gap = p.preload_n + p.contact_stiffness_n_m * y[k];
        if ph[k] == 2.0 {
            assert!(
                gap <= 1e-6 * scale && n[k] == 0.0 && f[k] == 0.0,
                "{k}: {gap}"
            );
        } else {
            assert!(gap >= -1e-6 * scale, "{k}: {gap}");
            assert!((f[k] - mu * n[k]).abs() <= 1e-9 * scale);
        }
    }
    // Every landing is consistent: the gap closes from below.
    for e in r.run.events.iter().filter(|e| e.name == "contact_regained") {
        assert!(e.g.abs() <= 1e-6 * scale, "{e:?}");
        assert_eq!(e.from, Phase::Separated);
    }
}
