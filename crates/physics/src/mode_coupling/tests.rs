use super::run::fit_growth;
use super::*;

#[test]
fn validate_names_field_unit_and_range() {
    let mut p = ModeCouplingInput::preset();
    assert_eq!(p.validate(), Ok(()));
    p.mass_kg = -1.0;
    assert_eq!(
        p.validate().map_err(|e| e.to_string()),
        Err("mass_kg = -1 is out of range: block mass m [kg] must be in (0, ∞)".into())
    );
    let mut p = ModeCouplingInput::preset();
    p.alpha2_deg = 190.0;
    assert_eq!(
        p.validate().map_err(|e| e.to_string()),
        Err("alpha2_deg = 190 is out of range: spring angle α2 [deg] must be in [0, 180]".into())
    );
    let mut p = ModeCouplingInput::preset();
    p.damping_y_ns_m = f64::NAN;
    assert!(matches!(
        p.validate(),
        Err(ModeCouplingError::OutOfRange {
            field: "damping_y_ns_m",
            ..
        })
    ));
    // Invalid input: NaN eigenvalues and no μ_crit, no panic or endless Schur loop.
    assert!(p.eigenvalues(0.3).iter().all(|e| e.re_1_s.is_nan()));
    assert_eq!(p.mu_critical(1.0), None);
    assert!(ModeCouplingInput::preset().eigenvalues(f64::NAN)[0]
        .re_1_s
        .is_nan());
}

#[test]
fn preset_flutters_inside_the_unit_interval() {
    let p = ModeCouplingInput::preset();
    let (k11, k12, k22) = p.spring_stiffness_n_m();
    assert!((k11 - 1.125e6).abs() < 1e-6 && (k22 - 0.375e6).abs() < 1e-6);
    assert!((k12 - 3f64.sqrt() / 4.0 * 0.5e6).abs() < 1e-6);
    let u = p.mu_critical_undamped().unwrap();
    assert!((u - 0.288_675).abs() < 1e-6, "{u}");
    let d = p.mu_critical(1.0).unwrap();
    assert!(d > 0.0 && d < u, "{d}");
    assert!(
        (p.merge_frequency_hz().unwrap() - 1.25e6f64.sqrt() / std::f64::consts::TAU).abs() < 1e-9
    );
    // K(0) has eigenvalues 1.0 and 1.5 MN/m (tr = 2.5e6, det = 1.5e12).
    let k = p.stiffness_matrix(0.0);
    assert!((k[0][0] + k[1][1] - 2.5e6).abs() < 1e-6);
    assert!((k[0][0] * k[1][1] - k[0][1] * k[1][0] - 1.5e12).abs() < 1.0);
}

#[test]
fn eigenvalues_come_sorted_in_conjugate_pairs() {
    let p = ModeCouplingInput::preset();
    for mu in [0.0, 0.2, 0.4] {
        let e = p.eigenvalues(mu);
        for w in e.windows(2) {
            assert!(w[0].im_rad_s <= w[1].im_rad_s);
        }
        for i in 0..2 {
            let (a, b) = (e[i], e[3 - i]);
            assert!((a.im_rad_s + b.im_rad_s).abs() < 1e-9 * b.modulus_1_s());
            assert!((a.re_1_s - b.re_1_s).abs() < 1e-9 * b.modulus_1_s());
            assert!((a.frequency_hz - b.im_rad_s / std::f64::consts::TAU).abs() < 1e-9);
        }
    }
}

#[test]
fn equilibrium_is_a_rest_point_of_the_nonlinear_model() {
    use numerics::events::Model;
    let p = ModeCouplingInput::preset();
    let ([x, y], n) = p.equilibrium(0.3).unwrap();
    let run = CouplingRun::new(FrictionCurve::Constant { mu: 0.3 }, 5.0);
    let m = p.block(&run, [x, y, 0.0, 0.0]);
    let mut d = [0.0; 4];
    m.rhs(Phase::Slip { direction: 1 }, 0.0, &[x, y, 0.0, 0.0], &mut d);
    assert!(d.iter().all(|v| v.abs() < 1e-9), "{d:?}");
    let det0 = p.stiffness_determinant_n2_m2(0.0);
    let det = p.stiffness_determinant_n2_m2(0.3);
    assert!((n - p.preload_n * det0 / det).abs() < 1e-9 * n);
}

#[test]
fn growth_fit_recovers_a_synthetic_envelope() {
    let (sigma, w) = (3.0, 2.0 * std::f64::consts::PI * 150.0);
    let t: Vec<f64> = (0..20_000).map(|k| k as f64 / 20_000.0).collect();
    let s: Vec<f64> = t
        .iter()
        .map(|&t| 1e-6 * (sigma * t).exp() * (w * t + 0.3).cos())
        .collect();
    let (g, n, _) = fit_growth(&t, &s, 1.0);
    assert!(n > 250);
    assert!((g.unwrap() - sigma).abs() < 1e-3 * sigma, "{g:?}");
    // The window ends at the limit.
    let (_, n2, end) = fit_growth(&t, &s, 1e-6 * (sigma * 0.5).exp());
    assert!(n2 < n && end.unwrap() <= 0.5);
}

#[test]
fn growth_fit_of_a_decaying_mode_stops_above_the_noise() {
    // 1 µm decaying at 100 1/s into a noise of 10⁻¹⁵ m: the peaks below 10⁻³ of the
    // first are left out, and the fit reads the decay, not the noise.
    let (sigma, w) = (-100.0, 2.0 * std::f64::consts::PI * 150.0);
    let t: Vec<f64> = (0..20_000).map(|k| k as f64 / 20_000.0).collect();
    let s: Vec<f64> = t
        .iter()
        .enumerate()
        .map(|(k, &t)| {
            1e-6 * (sigma * t).exp() * (w * t + 0.3).cos() + 1e-15 * (k as f64 * 1.7).sin()
        })
        .collect();
    let (g, n, end) = fit_growth(&t, &s, 1.0);
    assert!(n >= MIN_FIT_PEAKS, "{n} peaks");
    assert!((g.unwrap() - sigma).abs() < 1e-2 * sigma.abs(), "{g:?}");
    // 10⁻³ of the first peak is reached at ln(10³)/100 s = 69 ms.
    assert!(end.unwrap() < 0.075, "{end:?}");
}

#[test]
fn equal_damping_decays_every_mode_at_minus_c_over_2m_in_the_time_run() {
    // With c_x = c_y = c and M = m I, C = (c/m) M, so every mode of the linearisation
    // decays at exactly −c/2m; the time run's fit must read it over a 1 s record,
    // whose mode has long decayed into the solver's noise by its end.
    for c in [20.0, 60.0, 200.0, 500.0] {
        let p = ModeCouplingInput {
            damping_x_ns_m: c,
            damping_y_ns_m: c,
            ..ModeCouplingInput::preset()
        };
        let mut run = CouplingRun::new(FrictionCurve::Constant { mu: 0.2 }, 10.0);
        run.ode.rtol = 1e-6;
        run.ode.atol = 1e-9;
        let r = run_response(&p, &run).unwrap();
        let exact = -c / (2.0 * p.mass_kg);
        assert!((r.predicted_growth_rate_1_s - exact).abs() < 1e-9 * exact.abs());
        let got = r.measured_growth_rate_1_s.unwrap();
        assert!(
            (got - exact).abs() < 0.02 * exact.abs(),
            "c = {c} N·s/m: measured {got} 1/s, exact {exact} 1/s ({} peaks)",
            r.fit_peaks
        );
    }
}

#[test]
fn a_lightly_damped_onset_is_the_routh_hurwitz_boundary() {
    // One damper at almost nothing or nothing: past the Routh–Hurwitz boundary the growth
    // rises so slowly that it stays below GROWTH_TOLERANCE |λ| for a stretch of μ (the
    // first case's onset was reported at 0.0210, the second's at 0.0281). The boundary
    // a3 a2 a1 − a4 a1² − a3² a0(μ) = 0, a0 linear in μ, in closed form (module doc).
    for (m, k1, k2, a1_deg, a2_deg, kc, cx, cy, tol) in [
        (
            15.7284,
            7.357_990_32e5,
            1.238_417_644e5,
            51.568,
            170.488,
            7.029_865_123_61e7,
            0.0,
            0.8557,
            5e-3,
        ),
        (
            2.8982,
            4.023_246_523e5,
            2.535_685_87e5,
            175.344,
            30.637,
            2.851_768_291_3e6,
            0.248,
            0.0,
            1e-4,
        ),
    ] {
        let p = ModeCouplingInput {
            mass_kg: m,
            k1_n_m: k1,
            k2_n_m: k2,
            alpha1_deg: a1_deg,
            alpha2_deg: a2_deg,
            contact_stiffness_n_m: kc,
            preload_n: 5e3,
            damping_x_ns_m: cx,
            damping_y_ns_m: cy,
        };
        let (s1, c1) = a1_deg.to_radians().sin_cos();
        let (s2, c2) = a2_deg.to_radians().sin_cos();
        let (k11, k12, k22) = (
            k1 * c1 * c1 + k2 * c2 * c2,
            k1 * s1 * c1 + k2 * s2 * c2,
            k1 * s1 * s1 + k2 * s2 * s2,
        );
        let (q4, q3) = (m * m, m * (cx + cy));
        let q2 = m * (k11 + k22 + kc) + cx * cy;
        let q1 = cx * (k22 + kc) + cy * k11;
        let a0_at_zero = k11 * (k22 + kc) - k12 * k12;
        let boundary = ((q3 * q2 * q1 - q4 * q1 * q1) / (q3 * q3) - a0_at_zero) / (kc * k12);
        // Searched over the slider's span and over every μ a scenario accepts. Measured:
        // within 1.3·10⁻⁷ of the boundary, and 3.4·10⁻³ where a grid point of the
        // slider's span falls within 10⁻¹² |λ| of the crossing and the growth, rising at
        // 1.3·10⁻⁴ 1/s per unit μ, is followed to that level; the second block, with
        // the boundary on a grid point, within 2.1·10⁻⁵ (held to `tol`).
        for mu_max in [0.6, 2.0] {
            let found = p.mu_critical(mu_max).unwrap();
            assert!(
                (found - boundary).abs() < tol * boundary,
                "onset {found} searched to {mu_max}, Routh–Hurwitz {boundary}"
            );
        }
        // The span set so that the boundary falls on a grid point: there the growth is
        // neutral to round-off, as at a merge, but the crossing is transversal.
        for j in [3, 7, 40] {
            let mu_max = boundary * MU_SCAN_INTERVALS as f64 / j as f64;
            let found = p.mu_critical(mu_max).unwrap();
            assert!(
                (found - boundary).abs() < tol * boundary,
                "onset {found} searched to {mu_max} (grid point {j}), Routh–Hurwitz {boundary}"
            );
        }
    }
}

#[test]
fn run_rejects_bad_settings() {
    let p = ModeCouplingInput::preset();
    let mut r = CouplingRun::new(FrictionCurve::Constant { mu: 0.3 }, 5.0);
    r.sample_rate_hz = 100.0;
    assert!(matches!(
        run_response(&p, &r),
        Err(ModeCouplingError::OutOfRange {
            field: "sample_rate_hz",
            ..
        })
    ));
    let r = CouplingRun::new(FrictionCurve::Constant { mu: 2.5 }, 5.0);
    assert!(matches!(
        run_response(&p, &r),
        Err(ModeCouplingError::OutOfRange { field: "mu", .. })
    ));
}

#[test]
fn the_growth_fit_ends_where_the_block_first_sticks() {
    // A braked wheel: the amplitude limit is set from v_w(0), but the wheel slows and
    // the block sticks at 0.271 s at a smaller amplitude. With μ constant the slip is
    // linear until then, so the fit must read Re λ; taking in the peaks of the stick
    // near standstill it read 2.76 1/s for 6.47.
    let p = ModeCouplingInput {
        mass_kg: 1.2144,
        k1_n_m: 2_746_952.6,
        k2_n_m: 1_533_036.0,
        alpha1_deg: 40.34,
        alpha2_deg: 130.934,
        contact_stiffness_n_m: 1_622_427.6,
        preload_n: 3559.0,
        damping_x_ns_m: 56.201,
        damping_y_ns_m: 8.71,
    };
    let mut run = CouplingRun::new(FrictionCurve::Constant { mu: 0.7527 }, 0.0);
    run.wheel = WheelMotion::Braking {
        v0_m_s: 3.995 / 3.6,
        deceleration_m_s2: 4.084,
    };
    run.duration_s = 0.445;
    run.ode.rtol = 1e-11;
    let r = run_response(&p, &run).unwrap();
    let stick = r.first_stick_s.unwrap();
    assert!((stick - 0.2711).abs() < 1e-3, "first stick at {stick} s");
    assert!(r.fit_end_s.unwrap() < stick);
    let (want, got) = (
        r.predicted_growth_rate_1_s,
        r.measured_growth_rate_1_s.unwrap(),
    );
    assert!((want - 6.4744).abs() < 1e-3, "{want}");
    assert!(
        (got - want).abs() < 0.01 * want,
        "measured {got} 1/s, Re λ {want} 1/s"
    );
}
