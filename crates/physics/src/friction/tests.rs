//! The friction laws against the paper's printed equations and figures.

use super::*;

const T: f64 = 9.5147;

#[test]
fn karwatzki_coefficients_equal_the_printed_equations() {
    for v in [0.0, 5.0, 17.3, 40.0, 120.0] {
        for t in [1.0, T, 10.46, 50.0] {
            let ci = FrictionLaw::Karwatzki { k: CAST_IRON_K }.mu(t, v);
            let co = FrictionLaw::Karwatzki { k: COMPOSITE_K }.mu(t, v);
            assert!((ci - paper_eq16(t, v)).abs() < 1e-14);
            assert!((co - paper_eq17(t, v)).abs() < 1e-14);
        }
    }
}

#[test]
fn fig_8_values_at_0_and_40_kmh() {
    let ci = FrictionLaw::Karwatzki { k: CAST_IRON_K };
    let co = FrictionLaw::Karwatzki { k: COMPOSITE_K };
    assert!((ci.mu(T, 40.0) - 0.1832).abs() < 5e-4, "{}", ci.mu(T, 40.0));
    assert!((ci.mu(T, 0.0) - 0.3925).abs() < 5e-4, "{}", ci.mu(T, 0.0));
    assert!((co.mu(T, 40.0) - 0.3199).abs() < 5e-4, "{}", co.mu(T, 40.0));
    assert!((co.mu(T, 0.0) - 0.3873).abs() < 5e-4, "{}", co.mu(T, 0.0));
}

#[test]
fn negative_damping_is_signed_a_rising_mu_adds_damping() {
    // μ = μ_C + (μ_S − μ_C) e^{−(v/v_S)^δ} + μ_v v: at 2 m/s the exponential is gone
    // (e^{−(2/0.25)^1.5} ≈ 10⁻¹⁰, 10⁻⁶ N·s/m here) and dμ/dv = μ_v; at standstill with
    // δ = 1 it is μ_v − (μ_S − μ_C)/v_S.
    let c = FrictionCurve::Stribeck {
        mu_coulomb: 0.3,
        mu_static: 0.45,
        stribeck_speed_m_s: 0.25,
        exponent: 1.5,
        viscous_s_m: 0.04,
    };
    let s = FrictionSummary::of_curve(&c, 3.0, 2.0 * 3.6);
    assert!(
        (s.negative_damping_start_ns_m + 3000.0 * 0.04).abs() < 1e-5,
        "{s:?}"
    );
    let c1 = FrictionCurve::Stribeck {
        mu_coulomb: 0.3,
        mu_static: 0.45,
        stribeck_speed_m_s: 0.25,
        exponent: 1.0,
        viscous_s_m: 0.04,
    };
    let s1 = FrictionSummary::of_curve(&c1, 3.0, 7.2);
    let still = -3000.0 * (0.04 - 0.15 / 0.25);
    assert!(
        (s1.negative_damping_standstill_ns_m - still).abs() < 1e-9,
        "{s1:?}"
    );
    assert!(s1.negative_damping_standstill_ns_m > 0.0 && s.negative_damping_start_ns_m < 0.0);
}

#[test]
fn slope_matches_a_finite_difference_and_the_negative_damping_figures() {
    let l = FrictionLaw::Karwatzki { k: CAST_IRON_K }.at_force(T);
    let h = 1e-5;
    for v in [0.5, 10.0, 40.0] {
        let fd = (l.mu(v + h) - l.mu(v - h)) / (2.0 * h);
        assert!((fd - l.dmu_dv_kmh(v)).abs() < 1e-9);
    }
    // −N dμ/dv [N·s/m] against finite differences of the printed Eqs. (16), (17) in
    // m/s: central at 40 km/h, one-sided 2nd order at standstill (μ uses |v|). Both
    // laws fall with speed: positive.
    let n = T * 1000.0;
    let h = 1e-4;
    for (law, eq) in [
        (CAST_IRON_K, paper_eq16 as fn(f64, f64) -> f64),
        (COMPOSITE_K, paper_eq17),
    ] {
        let mu = |v_m_s: f64| eq(T, 3.6 * v_m_s);
        let s = FrictionSummary::new(&FrictionLaw::Karwatzki { k: law }, T, 40.0);
        let v0 = 40.0 / 3.6;
        let start = -n * (mu(v0 + h) - mu(v0 - h)) / (2.0 * h);
        let still = -n * (-3.0 * mu(0.0) + 4.0 * mu(h) - mu(2.0 * h)) / (2.0 * h);
        assert!(start > 0.0 && still > 0.0);
        assert!(
            (s.negative_damping_start_ns_m / start - 1.0).abs() < 1e-6,
            "{} vs {start}",
            s.negative_damping_start_ns_m
        );
        assert!(
            (s.negative_damping_standstill_ns_m / still - 1.0).abs() < 1e-6,
            "{} vs {still}",
            s.negative_damping_standstill_ns_m
        );
    }
}

#[test]
fn derivatives_match_central_differences_of_the_law() {
    // Each derivative against a central difference of the one below it (step
    // 10⁻⁵ of the speed, error O(h²) ≈ 10⁻¹⁰ relative), on every law and several
    // exponents, so a slip in the closed forms' signs or factorials shows.
    let mut curves = vec![
        FrictionCurve::Karwatzki(FrictionLaw::Karwatzki { k: CAST_IRON_K }.at_force(T)),
        FrictionCurve::Karwatzki(FrictionLaw::Karwatzki { k: COMPOSITE_K }.at_force(T)),
        FrictionCurve::Constant { mu: 0.3 },
    ];
    for e in [0.5, 1.0, 1.5, 2.0, 3.0] {
        curves.push(FrictionCurve::Stribeck {
            mu_coulomb: 0.3,
            mu_static: 0.45,
            stribeck_speed_m_s: 0.25,
            exponent: e,
            viscous_s_m: 0.04,
        });
    }
    for c in curves {
        for v in [0.05, 0.2, 0.7, 3.0, 11.0] {
            let d = c.derivatives(v);
            assert_eq!(d[0], c.mu(v));
            assert!(
                (d[1] - c.dmu_dv(v)).abs() <= 1e-12 * (1.0 + d[1].abs()),
                "{c:?} {v}"
            );
            let h = 1e-5 * v;
            let (lo, hi) = (c.derivatives(v - h), c.derivatives(v + h));
            for n in 1..4 {
                let fd = (hi[n - 1] - lo[n - 1]) / (2.0 * h);
                let scale = d[n].abs().max(fd.abs()).max(1e-6);
                assert!(
                    (d[n] - fd).abs() < 1e-6 * scale,
                    "{c:?} v {v} n {n}: {} vs {fd}",
                    d[n]
                );
            }
        }
    }
}
