use super::*;
use crate::block::Block;
use crate::friction::{FrictionCurve, FrictionLaw, FrictionSpeed, CAST_IRON_K};
use crate::wheel::WheelMotion;

/// The paper's block (m, k, N at T = 9.5147 kN) on cast iron, braking from 40 km/h,
/// with damping `c` [N·s/m].
fn paper(c: f64) -> StabilityInput {
    StabilityInput {
        block: Block {
            mass_kg: 1.3177,
            stiffness_n_m: 6.6040e5,
            damping_ns_m: c,
            normal_force_n: 9514.7,
            friction: FrictionCurve::Karwatzki(
                FrictionLaw::Karwatzki { k: CAST_IRON_K }.at_force(9.5147),
            ),
            speed: FrictionSpeed::Relative,
            wheel: WheelMotion::Braking {
                v0_m_s: 40.0 / 3.6,
                deceleration_m_s2: 3.92,
            },
        },
        duration_s: 3.0,
    }
}

/// `input` with its block changed by `f`.
fn with(mut input: StabilityInput, f: impl FnOnce(&mut Block)) -> StabilityInput {
    f(&mut input.block);
    input
}

/// μ' of cast iron in s/m by hand: scale (k5 − k4)/(3.6 v + k5)² · 3.6.
fn cast_iron_slope(v_m_s: f64) -> f64 {
    let l = FrictionLaw::Karwatzki { k: CAST_IRON_K }.at_force(9.5147);
    let d = 3.6 * v_m_s + l.k5;
    3.6 * l.scale * (l.k5 - l.k4) / (d * d)
}

/// Largest real part of the eigenvalues of [[0, 1], [−k/m, −c/m]] (nalgebra).
fn eigen_sigma(m: f64, c: f64, k: f64) -> f64 {
    let a = nalgebra::Matrix2::new(0.0, 1.0, -k / m, -c / m);
    a.complex_eigenvalues()
        .iter()
        .map(|l| l.re)
        .fold(f64::NEG_INFINITY, f64::max)
}

#[test]
fn growth_rate_is_the_closed_form_when_underdamped() {
    let s = paper(37.3);
    for v in [0.0, 1.0, 5.0, 11.11] {
        let want =
            (s.block.normal_force_n * cast_iron_slope(v).abs() - 37.3) / (2.0 * s.block.mass_kg);
        let got = s.growth_rate_at_speed_1_s(v);
        assert!(
            (got - want).abs() <= 1e-12 * want.abs().max(1.0),
            "{v}: {got} {want}"
        );
    }
    // A Stribeck curve with δ = 1 has the slope −(μ_S − μ_C)/v_S + μ_v at v = 0.
    let st = with(s.clone(), |b| {
        b.friction = FrictionCurve::Stribeck {
            mu_coulomb: 0.3,
            mu_static: 0.4,
            stribeck_speed_m_s: 0.5,
            exponent: 1.0,
            viscous_s_m: 0.01,
        }
    });
    let slope = -(0.4 - 0.3) / 0.5 + 0.01;
    let want = -(37.3 + 9514.7 * slope) / (2.0 * 1.3177);
    assert!((st.growth_rate_at_speed_1_s(0.0) - want).abs() <= 1e-12 * want.abs());
    assert_eq!(
        s.effective_damping_ns_m(0.0),
        37.3 + 9514.7 * cast_iron_slope(0.0)
    );
}

#[test]
fn growth_rate_is_the_larger_real_root_when_overdamped() {
    let (m, k): (f64, f64) = (1.3177, 6.6040e5);
    let crit = 2.0 * (m * k).sqrt();
    for c in [
        -3.0 * crit,
        -1.0001 * crit,
        -0.5 * crit,
        0.0,
        0.3 * crit,
        crit * 1.0001,
        5.0 * crit,
        1e4 * crit,
    ] {
        let s = growth_rate_1_s(m, c, k);
        let e = eigen_sigma(m, c, k);
        assert!(
            (s - e).abs() <= 1e-9 * e.abs().max(1.0),
            "c = {c}: {s} vs {e}"
        );
        if c * c >= 4.0 * m * k {
            // A real root: the residual of m λ² + c λ + k relative to its terms.
            let r = m * s * s + c * s + k;
            assert!(r.abs() <= 1e-12 * (m * s * s + (c * s).abs() + k), "{r}");
        }
    }
    // Heavily overdamped: −k/c to first order, which the cancelling form loses.
    let s = growth_rate_1_s(m, 1e7 * crit, k);
    let approx = -k / (1e7 * crit);
    assert!((s / approx - 1.0).abs() < 1e-12, "{s} vs {approx}");
    // No spring: roots 0 and −c/m.
    assert_eq!(growth_rate_1_s(m, 10.0, 0.0), 0.0);
    assert!((growth_rate_1_s(m, -10.0, 0.0) - 10.0 / m).abs() < 1e-12);
}

#[test]
fn wheel_speed_friction_gives_the_free_decay_everywhere() {
    for c in [0.0, 37.3, 5000.0] {
        let s = with(paper(c), |b| b.speed = FrictionSpeed::Wheel);
        let r = stability(&s).unwrap();
        let free = eigen_sigma(s.block.mass_kg, c, s.block.stiffness_n_m);
        assert!(r
            .sigma
            .iter()
            .all(|p| (p.sigma_1_s - free).abs() <= 1e-9 * free.abs().max(1.0)));
        if c < 2.0 * (s.block.mass_kg * s.block.stiffness_n_m).sqrt() {
            assert!(r
                .sigma
                .iter()
                .all(|p| p.sigma_1_s == -c / (2.0 * s.block.mass_kg)));
        }
        assert_eq!(r.effective_damping_start_ns_m, c);
        assert_eq!(r.effective_damping_standstill_ns_m, c);
        assert!(r.unstable_intervals.is_empty() || c == 0.0);
        assert_eq!(r.e_folds, 0.0);
    }
}

#[test]
fn constant_speed_e_folds_are_sigma_times_duration() {
    let s = StabilityInput {
        duration_s: 2.5,
        ..with(paper(37.3), |b| {
            b.wheel = WheelMotion::Constant { v_m_s: 2.0 }
        })
    };
    let r = stability(&s).unwrap();
    let sigma = s.growth_rate_at_speed_1_s(2.0);
    assert!(sigma > 0.0);
    assert_eq!(
        r.unstable_intervals,
        vec![Interval {
            start_s: 0.0,
            end_s: 2.5
        }]
    );
    assert!(
        (r.e_folds - sigma * 2.5).abs() <= 1e-12 * sigma * 2.5,
        "{}",
        r.e_folds
    );
    assert_eq!(r.max_growth_rate_1_s, sigma);
}

#[test]
fn braking_e_folds_equal_the_closed_form_integral() {
    // c = 300 N·s/m: stable at 40 km/h, unstable below ~6.8 km/h and at standstill.
    let s = paper(300.0);
    let r = stability(&s).unwrap();
    assert_eq!(r.unstable_intervals.len(), 1, "{:?}", r.unstable_intervals);
    let iv = r.unstable_intervals[0];
    let stop = s.stop_s().unwrap();
    assert!(iv.start_s > 1.0 && iv.start_s < stop && iv.end_s == 3.0);
    let sg = s.growth_rate_at_time_1_s(iv.start_s);
    assert!(sg.abs() < 1e-9, "σ({}) = {sg}", iv.start_s);
    assert!(s.growth_rate_at_time_1_s(iv.start_s - 1e-6) < 0.0);
    assert!(s.growth_rate_at_time_1_s(iv.start_s + 1e-6) > 0.0);
    // Underdamped throughout: σ = −(c + N μ'(v))/(2m), and with v = v₀ − a t,
    // ∫ −N μ'(v(t))/(2m) dt = N (μ(v(t₂)) − μ(v(t₁)))/(2 m a).
    let (m, n, a, c) = (
        s.block.mass_kg,
        s.block.normal_force_n,
        -s.block.wheel.accel_m_s2(0.0),
        300.0,
    );
    let mu = |v: f64| s.block.friction.mu(v);
    let moving = n * (mu(0.0) - mu(s.wheel_speed_m_s(iv.start_s))) / (2.0 * m * a)
        - c * (stop - iv.start_s) / (2.0 * m);
    let still = s.growth_rate_at_speed_1_s(0.0) * (3.0 - stop);
    let want = moving + still;
    let err = (r.e_folds - want).abs();
    eprintln!(
        "braking e-folds {} vs closed form {want}: error {err:.1e}",
        r.e_folds
    );
    assert!(err < 1e-9, "{} vs {want}", r.e_folds);
    // The largest σ is at standstill.
    assert!((r.max_growth_rate_1_s - r.growth_rate_standstill_1_s).abs() < 1e-9);
}

#[test]
fn stribeck_hump_is_unstable_on_a_band_whose_boundaries_are_zeros() {
    // δ = 2: |μ'| rises from 0 at v = 0 to a maximum near v_S/√2 and falls again,
    // so sliding is unstable on a band of speeds: two crossings along the stop.
    let s = with(paper(100.0), |b| {
        b.friction = FrictionCurve::Stribeck {
            mu_coulomb: 0.3,
            mu_static: 0.4,
            stribeck_speed_m_s: 3.0,
            exponent: 2.0,
            viscous_s_m: 0.0,
        }
    });
    let r = stability(&s).unwrap();
    assert_eq!(r.unstable_intervals.len(), 1, "{:?}", r.unstable_intervals);
    let iv = r.unstable_intervals[0];
    let stop = s.stop_s().unwrap();
    assert!(iv.start_s > 0.0 && iv.end_s < stop, "{iv:?}");
    let mut worst = 0.0f64;
    for t in [iv.start_s, iv.end_s] {
        let sg = s.growth_rate_at_time_1_s(t);
        worst = worst.max(sg.abs());
        assert!(sg.abs() < 1e-9, "σ({t}) = {sg}");
    }
    eprintln!("Stribeck boundaries: |σ| ≤ {worst:.1e} 1/s");
    // E against a 10⁶-interval trapezoid of σ⁺ over [0, T].
    let nstep = 1_000_000;
    let h = s.duration_s / nstep as f64;
    let sp = |i: usize| s.growth_rate_at_time_1_s(i as f64 * h).max(0.0);
    let trap = h * ((1..nstep).map(sp).sum::<f64>() + 0.5 * (sp(0) + sp(nstep)));
    let err = (r.e_folds - trap).abs() / trap;
    eprintln!(
        "Stribeck e-folds {} vs trapezoid {trap}: relative {err:.1e}",
        r.e_folds
    );
    assert!(err < 1e-9, "{} vs {trap}", r.e_folds);
    // The largest σ lies inside the interval, above every sample.
    assert!(r.max_growth_rate_t_s > iv.start_s && r.max_growth_rate_t_s < iv.end_s);
    assert!(r.sigma.iter().all(|p| p.sigma_1_s <= r.max_growth_rate_1_s));
}

#[test]
fn paper_block_is_unstable_all_along_and_sigma_grid_is_as_documented() {
    let r = stability(&paper(37.3)).unwrap();
    assert_eq!(r.sigma.len(), SIGMA_POINTS);
    assert_eq!(r.sigma[0].t_s, 0.0);
    assert_eq!(r.sigma[SIGMA_POINTS - 1].t_s, 3.0);
    assert_eq!(r.sigma[0].v_m_s, 40.0 / 3.6);
    assert_eq!(r.sigma[SIGMA_POINTS - 1].v_m_s, 0.0);
    assert_eq!(
        r.unstable_intervals,
        vec![Interval {
            start_s: 0.0,
            end_s: 3.0
        }]
    );
    assert!(r.growth_rate_start_1_s > 0.0);
    assert!(r.growth_rate_standstill_1_s > r.growth_rate_start_1_s);
    assert!(r.e_folds > 100.0, "{}", r.e_folds);
    eprintln!(
        "paper block, c = 37.3 N·s/m: σ {:.2} → {:.2} 1/s, E = {:.1}",
        r.growth_rate_start_1_s, r.growth_rate_standstill_1_s, r.e_folds
    );
}

#[test]
fn validate_names_field_unit_and_range() {
    let s = with(paper(1.0), |b| b.mass_kg = 0.0);
    assert_eq!(
        s.validate().unwrap_err().to_string(),
        "mass_kg = 0 is out of range: it must be > 0 kg"
    );
    let s = with(paper(1.0), |b| {
        b.wheel = WheelMotion::Braking {
            v0_m_s: 1.0,
            deceleration_m_s2: f64::NAN,
        }
    });
    assert!(matches!(
        stability(&s),
        Err(StabilityError::OutOfRange {
            field: "deceleration_m_s2",
            ..
        })
    ));
    let s = with(paper(1.0), |b| {
        b.friction = FrictionCurve::Stribeck {
            mu_coulomb: 0.3,
            mu_static: 0.4,
            stribeck_speed_m_s: 3.0,
            exponent: 0.5,
            viscous_s_m: 0.0,
        }
    });
    assert_eq!(
        s.validate().unwrap_err().to_string(),
        "friction.exponent = 0.5 is out of range: it must be ≥ 1 (below, dμ/dv is infinite at v = 0)"
    );
    assert_eq!(
        stability_with_points(&paper(1.0), 1),
        Err(StabilityError::TooFewPoints { points: 1 })
    );
}
