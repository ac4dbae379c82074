//! LuGre's periodic orbits on a belt: the laboratory stick–slip orbit against a time run,
//! the monodromy against differences of the return map, the Hopf point against the
//! cubic and its first orbits against the normal form, stiff bristles against the static
//! law's closed forms, and random belts with the invariants of every orbit (in every
//! sample of a period along it: the energy balance and the bristles' bound).

use numerics::events::simulate;
use numerics::ode::Options;

use super::bristle::pass;
use super::continuation::{settled_section, Hopf};
use super::*;
use crate::block::Block;
use crate::friction::FrictionSpeed;
use crate::friction::{FrictionCurve, LuGre};
use crate::wheel::WheelMotion;

/// Canudas de Wit et al.'s stick–slip example: 1 kg on 2 N/m, Table I at N = 1 N.
pub(crate) fn lab(v_b: f64) -> Belt {
    Belt {
        block: Block {
            mass_kg: 1.0,
            damping_ns_m: 0.0,
            stiffness_n_m: 2.0,
            normal_force_n: 1.0,
            friction: FrictionCurve::LuGre(LuGre::table_i()),
            wheel: WheelMotion::Constant { v_m_s: v_b },
            speed: FrictionSpeed::Relative,
        },
        static_ratio: 1.0,
    }
}

/// The maxima of y beyond steady sliding in a time run of the model driver from rest:
/// (t [s], y [m]).
fn time_run_maxima(b: &Belt, periods: f64) -> Vec<(f64, f64)> {
    let mut o = b.oscillator();
    o.mark_turning_points = true;
    let period = std::f64::consts::TAU / b.omega_rad_s();
    let opts = Options {
        rtol: 1e-10,
        atol: 1e-13,
        max_steps: 5_000_000,
        ..Options::default()
    };
    let run = simulate(&o, periods * period, 1.0 / period, &opts).unwrap();
    let y_eq = b.equilibrium().displacement_m;
    run.events
        .iter()
        .filter(|e| e.name == "y_max" && e.state[0] > y_eq)
        .map(|e| (e.t_s, e.state[0]))
        .collect()
}

/// The last two maxima of a time run from rest: (period [s], peak [m]).
fn time_run_period(b: &Belt, periods: f64) -> (f64, f64) {
    let m = time_run_maxima(b, periods);
    let n = m.len();
    assert!(n >= 3, "{n} maxima");
    (m[n - 1].0 - m[n - 2].0, m[n - 1].1)
}

/// Every orbit: it closes, its trivial multiplier is 1, its bristles keep their bound,
/// its stability is its multipliers', and one period of the driver from its start comes
/// back with the block's energy balanced and the bristles in bound in every sample
/// ([`super::tests::check_period`]).
fn check_orbit(b: &Belt, o: &Orbit) {
    let l = *b.block.friction.lugre().unwrap();
    let r = &o.revolution;
    let br = r.bristle.expect("a LuGre revolution");
    let u = r.y0_m - b.equilibrium().displacement_m;
    assert!(
        (r.return_m - r.y0_m).abs() <= 1e-8 * u.abs().max(1e-9),
        "{r:?}"
    );
    assert!(br.w_residual <= 1e-7, "{br:?}");
    assert!(br.w0.abs() <= l.g_max() * (1.0 + 1e-9), "{br:?}");
    assert!(
        (o.multipliers[0].re - 1.0).abs() < 1e-5,
        "trivial multiplier {:?}",
        o.multipliers[0]
    );
    let other = o.bristle_multiplier.unwrap();
    assert!(o.multipliers[1].abs() >= other.abs());
    assert_eq!(o.stable, o.multipliers[1].abs() < 1.0);
    assert!(r.period_s > 0.0 && r.max_velocity_m_s >= r.min_velocity_m_s);
    super::tests::check_period(b, r.y0_m, br.z0_m, r.period_s);
}

#[test]
fn the_laboratory_stick_slip_orbit_is_the_time_runs_and_forgets_its_start() {
    let b = lab(0.1);
    let y = settled_section(&b, (0.0, 0.0)).unwrap();
    let o = find_orbit(&b, y, &CycleOptions::default()).unwrap();
    check_orbit(&b, &o);
    let (t_run, y_run) = time_run_period(&b, 20.0);
    assert!(
        (o.period_s() - t_run).abs() < 1e-6 * t_run,
        "{} vs {t_run}",
        o.period_s()
    );
    assert!((o.peak_displacement_m() - y_run).abs() < 1e-8 * y_run);
    // The creep forgets the start: both of the map's multipliers vanish.
    assert!(o.stable && o.has_stick());
    assert!(o.multipliers[1].abs() < 1e-6, "{:?}", o.multipliers);
    let br = o.revolution.bristle.unwrap();
    assert!(br.creep_time_s > 0.3 * o.period_s(), "{br:?}");
}

#[test]
fn the_map_slope_is_the_difference_of_the_return_map() {
    // A sliding orbit beside the Hopf point (the bristles relax, the block does not
    // creep) and the laboratory's stick–slip start.
    let l = LuGre::table_i();
    let o = CycleOptions::default();
    for (v, reach) in [(3.3e-3, 0.2), (0.1, 0.1)] {
        let b = lab(v);
        let y0 = b.equilibrium().displacement_m + reach * v / b.omega_rad_s();
        let w0 = 0.9 * l.g(v);
        let p = pass(&b, &l, y0, w0, &o).unwrap();
        let dp = {
            let phi = |i: usize, j: usize| p.end[3 + 3 * i + j] * 1e6;
            let at = |i: usize, j: usize| phi(i, j) - p.f_end[i] * phi(1, j) / p.f_end[1];
            [[at(0, 0), at(0, 2)], [at(2, 0), at(2, 2)]]
        };
        let (hy, hw) = (1e-6 * (y0 - b.equilibrium().displacement_m), 1e-6);
        let end = |y: f64, w: f64| {
            let q = pass(&b, &l, y, w, &o).unwrap();
            (q.end[0], q.end[2])
        };
        let (yp, ym) = (end(y0 + hy, w0), end(y0 - hy, w0));
        let (wp, wm) = (end(y0, w0 + hw), end(y0, w0 - hw));
        let fd = [
            [(yp.0 - ym.0) / (2.0 * hy), (wp.0 - wm.0) / (2.0 * hw)],
            [(yp.1 - ym.1) / (2.0 * hy), (wp.1 - wm.1) / (2.0 * hw)],
        ];
        let scale = dp.iter().flatten().fold(0.0f64, |a, x| a.max(x.abs()));
        for i in 0..2 {
            for j in 0..2 {
                assert!(
                    (dp[i][j] - fd[i][j]).abs() < 1e-4 * scale.max(1e-3),
                    "v_b {v}: DP[{i}][{j}] {} vs {} (scale {scale})",
                    dp[i][j],
                    fd[i][j]
                );
            }
        }
    }
}

/// The continuation of `make` over [lo, hi] to its first orbits, and the check that
/// they follow the normal form's r² = −α(p)/a (r the half swing of ẏ) to 3 %; returns
/// the Hopf point.
fn first_orbits_follow_the_normal_form(make: &dyn Fn(f64) -> Belt, lo: f64, hi: f64) -> Hopf {
    let br = continue_branch(
        &|v: f64| Ok(make(v)),
        lo,
        hi,
        &ContinuationOptions {
            points: 20,
            max_points: 4,
            ..ContinuationOptions::default()
        },
    )
    .unwrap();
    let h = br.hopf.first().copied().expect("a Hopf point");
    for pt in &br.branch[1..3] {
        let b = make(pt.value);
        let predicted = (-b.critical_rate_1_s() / h.lyapunov_coefficient).sqrt();
        let orbit = find_orbit(&b, pt.section_displacement_m, &CycleOptions::default()).unwrap();
        check_orbit(&b, &orbit);
        let half = 0.5 * (orbit.revolution.max_velocity_m_s - orbit.revolution.min_velocity_m_s);
        assert!(
            (half - predicted).abs() < 0.03 * predicted,
            "v_b {}: {half} vs {predicted}",
            pt.value
        );
        assert!(!orbit.stable || h.kind == HopfKind::Supercritical);
    }
    h
}

#[test]
fn the_hopf_point_is_the_cubics_and_its_orbits_follow_the_normal_form() {
    let h = first_orbits_follow_the_normal_form(&lab, 2.8e-3, 3.2e-3);
    // The cubic's growth rate changes sign there.
    let g = |v: f64| lab(v).equilibrium().growth_rate_1_s;
    assert!(g(h.value * (1.0 - 1e-9)) > 0.0 && g(h.value * (1.0 + 1e-9)) < 0.0);
    assert_eq!(h.kind, HopfKind::Subcritical);
    assert_eq!(h.branch_kind, Some(HopfKind::Subcritical));
}

#[test]
fn stiff_bristles_recover_the_static_laws_hopf_point_and_coefficient() {
    // σ₁ = 0 and bristles 10⁴ times faster than the block: the steady-state curve
    // g + σ₂ v read as a static law.
    let l = LuGre {
        sigma0_1_m: 1e8,
        sigma1_s_m: 0.0,
        ..LuGre::table_i()
    };
    let belt = |v: f64, friction: FrictionCurve| Belt {
        block: Block {
            mass_kg: 1.0,
            damping_ns_m: 100.0,
            stiffness_n_m: 2.0,
            normal_force_n: 1.0,
            friction,
            wheel: WheelMotion::Constant { v_m_s: v },
            speed: FrictionSpeed::Relative,
        },
        static_ratio: 1.0,
    };
    let bisect = |f: &dyn Fn(f64) -> f64, mut a: f64, mut b: f64| {
        for _ in 0..100 {
            let m = 0.5 * (a + b);
            if (f(m) > 0.0) == (f(a) > 0.0) {
                a = m;
            } else {
                b = m;
            }
        }
        0.5 * (a + b)
    };
    let stat = |v: f64| belt(v, l.steady_curve());
    let dynamic = |v: f64| belt(v, FrictionCurve::LuGre(l));
    // The crossing above the steepest fall of g (x = v/v_S ≈ 1.9).
    let v_static = bisect(&|v| stat(v).hopf_indicator(), 1.2e-3, 4e-3);
    let v_lugre = bisect(&|v| dynamic(v).hopf_indicator(), 1.2e-3, 4e-3);
    assert!(
        (v_lugre - v_static).abs() < 1e-4 * v_static,
        "{v_lugre} vs {v_static}"
    );
    let a_static = stat(v_static).lyapunov_coefficient().unwrap();
    let a_lugre = dynamic(v_lugre).lyapunov_coefficient().unwrap();
    assert!(
        (a_lugre - a_static).abs() < 1e-2 * a_static.abs(),
        "{a_lugre} vs {a_static}"
    );
}

#[test]
fn random_lugre_belts_close_on_their_time_runs_orbit() {
    // Belts off the laboratory's scale: masses, springs, loads, bristles and speeds
    // drawn at random; wherever a time run from rest settles on an orbit, the shooting
    // closes it with the time run's period, and every orbit keeps the invariants.
    let mut next = super::tests::uniform(0x9e37_79b9_7f4a_7c15);
    let mut closed = 0;
    for case in 0..8 {
        let mut between = |lo: f64, hi: f64| lo + (hi - lo) * next();
        let v_s = 10f64.powf(between(-3.0, -1.5));
        let mu_c = between(0.2, 0.5);
        let l = LuGre {
            sigma0_1_m: 10f64.powf(between(4.0, 5.5)) / v_s.sqrt() * 0.03,
            sigma1_s_m: between(0.0, 1.0) * 10f64.powf(between(0.5, 2.0)),
            sigma2_s_m: between(0.0, 0.02),
            mu_coulomb: mu_c,
            mu_static: mu_c * between(1.1, 1.6),
            stribeck_speed_m_s: v_s,
            exponent: if case % 2 == 0 {
                2.0
            } else {
                between(0.8, 2.5)
            },
        };
        let b = Belt {
            block: Block {
                mass_kg: between(0.5, 5.0),
                damping_ns_m: between(0.0, 0.5),
                stiffness_n_m: 10f64.powf(between(0.5, 3.0)),
                normal_force_n: between(1.0, 20.0),
                friction: FrictionCurve::LuGre(l),
                wheel: WheelMotion::Constant {
                    v_m_s: v_s * between(0.5, 20.0),
                },
                speed: FrictionSpeed::Relative,
            },
            static_ratio: 1.0,
        };
        // Settled where the last two maxima agree to 10⁻⁷ of the reach.
        let y_eq = b.equilibrium().displacement_m;
        let m = time_run_maxima(&b, 60.0);
        let settled = m.len() >= 3 && {
            let (a, z) = (m[m.len() - 2].1, m[m.len() - 1].1);
            (z - a).abs() <= 1e-7 * (z - y_eq)
        };
        if !settled {
            // A ring-down: steady sliding attracts the run.
            assert!(b.equilibrium().stable, "case {case}: {b:?}");
            continue;
        }
        let y = m[m.len() - 1].1;
        let o = find_orbit(&b, y, &CycleOptions::default())
            .unwrap_or_else(|e| panic!("case {case}: {e} for {b:?}"));
        check_orbit(&b, &o);
        let (t_run, _) = time_run_period(&b, 60.0);
        assert!(
            (o.period_s() - t_run).abs() < 1e-5 * t_run,
            "case {case}: {} vs {t_run}",
            o.period_s()
        );
        assert!(o.stable, "case {case}: a time run's orbit is stable");
        closed += 1;
    }
    eprintln!("{closed} of 8 random belts settled on an orbit");
    assert!(closed >= 3, "{closed} of 8 cases settled on an orbit");
}

#[test]
fn the_hopf_coefficient_does_not_depend_on_its_difference_step() {
    // Softer bristles (σ₀ = 3·10⁴ per newton) on a damped block: the solve
    // (2iω − A)⁻¹ B(q, q) returns a direction 10⁶ times q's length, whose forms the
    // differences must take at q's scale (before they did not, and the coefficient
    // moved between 3.05·10⁶ and 4.89·10⁶ s/m² with the step). Then the first orbits
    // follow r² = −α/a.
    let l = LuGre {
        sigma0_1_m: 3e4,
        ..LuGre::table_i()
    };
    let make = |v: f64| {
        let mut b = lab(v);
        b.block.damping_ns_m = 2.0;
        b.block.friction = FrictionCurve::LuGre(l);
        b
    };
    let (mut a, mut b) = (2.0e-3, 3.5e-3);
    for _ in 0..100 {
        let m = 0.5 * (a + b);
        if (make(m).hopf_indicator() > 0.0) == (make(a).hopf_indicator() > 0.0) {
            a = m;
        } else {
            b = m;
        }
    }
    let at = make(a);
    let coeffs: Vec<f64> = [3e-4, 1e-3, 3e-3, 1e-2]
        .iter()
        .map(|&frac| at.lugre_lyapunov(&l, frac).unwrap())
        .collect();
    for c in &coeffs {
        assert!((c / coeffs[1] - 1.0).abs() < 1e-3, "{coeffs:?}");
    }
    let h = first_orbits_follow_the_normal_form(&make, 2.0e-3, 3.5e-3);
    assert_ne!(h.kind, HopfKind::Degenerate);
    assert_eq!(h.branch_kind, Some(h.kind));
}
