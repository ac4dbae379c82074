//! Closed forms of the belt's steady states: Popp & Stelter's stick–slip cycle, the
//! exponential Stribeck law's Hopf speed, the normal form computed here by averaging;
//! and the invariants of one period along an orbit ([`check_period`]).

use super::continuation::SpecialKind;
use super::*;
use crate::block::Block;
use crate::friction::FrictionCurve;
use crate::friction::FrictionSpeed;
use crate::wheel::WheelMotion;

/// Samples of [`check_period`]'s run over one period.
const PERIOD_SAMPLES: usize = 20_000;

/// One period of the model driver from an orbit's start on the section (y₀, ẏ = 0, the
/// bristles at z₀ with LuGre), checked on its record alone — its columns, not the
/// model's equations:
///
/// ```text
/// W_f = ∮ F ẏ dt,  E_c = ∮ c ẏ² dt        trapezoids, split where the phase changes
/// |W_f − E_c| < 10⁻⁴ ∮ |F ẏ| dt           the block's ½ m ẏ² + ½ k y² returns
/// y(T) = y₀,  ẏ(T) = 0                    to 10⁻⁶ of the reach u, to 10⁻⁵ u ω
/// |z| ≤ g_max/σ₀ in every sample           (LuGre: the bristles' bound)
/// ```
/// ẏ(T) errs by about ω² u δT where the period errs by δT: 10⁻⁵ u ω allows, on a
/// near-harmonic orbit (ωT ≈ 2π), the 1.6 · 10⁻⁶ of T to which the branch's periods
/// are held against time runs (`tests/cycles.rs` holds them to 10⁻⁶). A wrong period, start or bristle state leaves the block's energy
/// changed over the period by far more than the trapezoids' error: over the 170 orbits
/// the tests check, |W_f − E_c| is at most 6.7 · 10⁻⁷ of the throughput on orbits with
/// a stick (F jumps there) and 2.5 · 10⁻⁷ on the others.
pub(crate) fn check_period(b: &Belt, y0_m: f64, z0_m: f64, period_s: f64) {
    use crate::contact::BlockColumn;
    let mut osc = b.oscillator();
    osc.y0_m = y0_m;
    osc.z0_m = z0_m;
    let opts = numerics::ode::Options {
        rtol: 1e-10,
        atol: 1e-13,
        max_steps: 5_000_000,
        ..numerics::ode::Options::default()
    };
    let n = PERIOD_SAMPLES as f64;
    // n + 1 samples: the last at t = T.
    let run = numerics::events::simulate(&osc, period_s * (1.0 + 1.5 / n), n / period_s, &opts)
        .unwrap_or_else(|e| panic!("{e} for {b:?}"));
    let col = |c: BlockColumn| run.series.get(c).unwrap_or_else(|| panic!("no {c:?}"));
    let (t, y, v, f) = (
        col(BlockColumn::Time),
        col(BlockColumn::Y),
        col(BlockColumn::Ydot),
        col(BlockColumn::Friction),
    );
    let last = run.series.len() - 1;
    assert_eq!(last, PERIOD_SAMPLES, "{b:?}");
    let reach = (y0_m - b.equilibrium().displacement_m).abs();
    assert!(
        (y[last] - y0_m).abs() < 1e-6 * reach && v[last].abs() < 1e-5 * reach * b.omega_rad_s(),
        "after T = {period_s} s: ({}, {}) against ({y0_m}, 0) for {b:?}",
        y[last],
        v[last]
    );
    let c = b.block.damping_ns_m;
    let changes: Vec<f64> = run
        .phases
        .iter()
        .skip(1)
        .map(|p| p.start_s)
        .filter(|&te| te < t[last])
        .collect();
    let mut next_change = changes.iter().peekable();
    let (mut w_f, mut e_c, mut through) = (0.0, 0.0, 0.0);
    for k in 1..=last {
        let dt = t[k] - t[k - 1];
        let mut split = None;
        while let Some(&&te) = next_change.peek() {
            if te > t[k] {
                break;
            }
            if te > t[k - 1] {
                split = Some(te);
            }
            next_change.next();
        }
        // Across a phase change F jumps: each side of the interval takes its own F.
        w_f += match split {
            None => 0.5 * dt * (f[k - 1] * v[k - 1] + f[k] * v[k]),
            Some(te) => (f[k - 1] * (te - t[k - 1]) + f[k] * (t[k] - te)) * 0.5 * (v[k - 1] + v[k]),
        };
        e_c += 0.5 * dt * c * (v[k - 1] * v[k - 1] + v[k] * v[k]);
        through += 0.5 * dt * ((f[k - 1] * v[k - 1]).abs() + (f[k] * v[k]).abs());
    }
    assert!(
        (w_f - e_c).abs() < 1e-4 * through,
        "over a period W_f = {w_f:e} J against E_c = {e_c:e} J (throughput {through:e} J) for {b:?}"
    );
    if let Some(l) = b.block.friction.lugre() {
        let bound = l.g_max() / l.sigma0_1_m;
        let z = col(BlockColumn::Bristle);
        let worst = z.iter().fold(0.0f64, |a, z| a.max(z.abs()));
        assert!(
            worst <= bound * (1.0 + 1e-9),
            "|z| = {worst:e} m beyond g_max/σ₀ = {bound:e} m for {b:?}"
        );
    }
}

/// Uniform numbers in [0, 1) from `seed` (xorshift64*), for the random belts.
pub(crate) fn uniform(mut seed: u64) -> impl FnMut() -> f64 {
    move || {
        seed ^= seed >> 12;
        seed ^= seed << 25;
        seed ^= seed >> 27;
        (seed.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Popp & Stelter's oscillator: Coulomb μ_K = 0.3, μ_S = 0.45, no damping.
pub(crate) fn coulomb(v_b: f64) -> Belt {
    Belt {
        block: Block {
            mass_kg: 1.0,
            damping_ns_m: 0.0,
            stiffness_n_m: 1e4,
            normal_force_n: 1000.0,
            friction: FrictionCurve::Constant { mu: 0.3 },
            wheel: WheelMotion::Constant { v_m_s: v_b },
            speed: FrictionSpeed::Relative,
        },
        static_ratio: 1.5,
    }
}

/// Period and peak of the stick–slip cycle in closed form [4]:
/// T = 2Δ/v_b + (π + 2 atan(v_b/(ωΔ)))/ω, y_max = μ_K N/k + √(Δ² + (v_b/ω)²).
pub(crate) fn popp_stelter(b: &Belt) -> (f64, f64) {
    let (k, n) = (b.block.stiffness_n_m, b.block.normal_force_n);
    let mu_k = b.block.friction.mu(0.0);
    let delta = (b.static_ratio - 1.0) * mu_k * n / k;
    let w = b.omega_rad_s();
    let v = b.speed_m_s();
    (
        2.0 * delta / v + (std::f64::consts::PI + 2.0 * (v / (w * delta)).atan()) / w,
        mu_k * n / k + (delta * delta + (v / w) * (v / w)).sqrt(),
    )
}

/// An exponential Stribeck law (δ = 1) with a viscous part on a damped block.
pub(crate) fn stribeck(v_b: f64) -> Belt {
    Belt {
        block: Block {
            mass_kg: 1.0,
            damping_ns_m: 2.0,
            stiffness_n_m: 1e4,
            normal_force_n: 1000.0,
            friction: FrictionCurve::Stribeck {
                mu_coulomb: 0.3,
                mu_static: 0.45,
                stribeck_speed_m_s: 0.25,
                exponent: 1.0,
                viscous_s_m: 0.01,
            },
            wheel: WheelMotion::Constant { v_m_s: v_b },
            speed: FrictionSpeed::Relative,
        },
        static_ratio: 1.0,
    }
}

/// v_H = v_S ln((μ_S − μ_C) N / (v_S (c + N μ_v))).
fn stribeck_hopf_speed(b: &Belt) -> f64 {
    let FrictionCurve::Stribeck {
        mu_coulomb,
        mu_static,
        stribeck_speed_m_s: vs,
        viscous_s_m,
        ..
    } = b.block.friction
    else {
        unreachable!()
    };
    let n = b.block.normal_force_n;
    vs * ((mu_static - mu_coulomb) * n / (vs * (b.block.damping_ns_m + n * viscous_s_m))).ln()
}

#[test]
fn popp_stelter_orbit_period_peak_and_multiplier() {
    let o = CycleOptions::default();
    for v_b in [0.02, 0.1, 0.3] {
        let b = coulomb(v_b);
        let (t, peak) = popp_stelter(&b);
        // Undamped Coulomb sliding is a centre: every orbit of reach below v_b/ω is
        // periodic. The guess lies outside, where the stick–slip cycle is the only one.
        let guess = b.equilibrium().displacement_m + 3.0 * v_b / b.omega_rad_s();
        let orbit = find_orbit(&b, guess, &o).unwrap();
        assert!(
            (orbit.period_s() - t).abs() < 1e-8 * t,
            "{v_b}: {} vs {t}",
            orbit.period_s()
        );
        assert!(
            (orbit.peak_displacement_m() - peak).abs() < 1e-9 * peak,
            "{v_b}"
        );
        assert!(orbit.has_stick() && orbit.stable);
        check_period(&b, orbit.revolution.y0_m, 0.0, orbit.period_s());
        // Zero to round-off: the stick forgets where the orbit started.
        assert!(
            orbit.nontrivial_multiplier.abs() < 1e-12,
            "{}",
            orbit.nontrivial_multiplier
        );
        assert!(
            (orbit.multipliers[0].re - 1.0).abs() < 1e-6,
            "{:?}",
            orbit.multipliers
        );
        assert!(orbit.multipliers[1].abs() < 1e-6, "{:?}", orbit.multipliers);
        // The stick collapses the states: P(y₀) does not depend on y₀ (Newton in one step
        // and a second revolution to confirm).
        assert!(orbit.iterations <= 2, "{}", orbit.iterations);
    }
}

#[test]
fn map_slope_is_the_return_maps_derivative() {
    // P'(y₀) from the monodromy and its saltations against a central difference of P,
    // on sliding orbits (no saltation), an orbit with a slip reversal and stick–slip.
    let o = CycleOptions::default();
    let cases = [
        (stribeck(1.2), 0.3),
        (stribeck(0.6), 0.1),
        (coulomb(0.1), 0.5),
        (stribeck(0.5), 2.5),
    ];
    for (b, reach) in cases {
        let y_eq = b.equilibrium().displacement_m;
        let u = reach * b.speed_m_s() / b.omega_rad_s();
        let r = revolution(&b, y_eq + u, &o).unwrap();
        let h = 1e-5 * u;
        let p = revolution(&b, y_eq + u + h, &o).unwrap().return_m;
        let m = revolution(&b, y_eq + u - h, &o).unwrap().return_m;
        let fd = (p - m) / (2.0 * h);
        assert!(
            (r.map_slope - fd).abs() < 1e-5 * (1.0 + fd.abs()),
            "reach {reach}: P' {} vs {fd} ({} sticks, {} reversals)",
            r.map_slope,
            r.sticks,
            r.reversals
        );
    }
}

#[test]
fn stribeck_hopf_point_in_closed_form() {
    // c + N μ'(v) = 0 bisected on the equilibrium grid of a continuation.
    let v_h = stribeck_hopf_speed(&stribeck(1.0));
    let make = |v: f64| Ok(stribeck(v));
    let opts = ContinuationOptions {
        points: 40,
        ..ContinuationOptions::default()
    };
    let br = continue_branch(&make, 0.3, 2.0, &opts).unwrap();
    assert_eq!(br.hopf.len(), 1, "{:?}", br.hopf);
    assert!(
        (br.hopf[0].value - v_h).abs() < 1e-8 * v_h,
        "{} vs {v_h}",
        br.hopf[0].value
    );
}

/// ⟨ṙ⟩(r) of the normal form by averaging the velocity equation round a circle:
/// ṙ = f(r cos θ) cos θ with f(x) = (−c x + N (μ(v_b − x) − μ(v_b)))/m; trapezoidal
/// rule, exact to round-off for this periodic integrand.
fn averaged_radial_rate(b: &Belt, r: f64) -> f64 {
    let (m, c, n) = (
        b.block.mass_kg,
        b.block.damping_ns_m,
        b.block.normal_force_n,
    );
    let v = b.speed_m_s();
    let mu = |s: f64| b.block.friction.mu(s);
    let f = |x: f64| (-c * x + n * (mu(v - x) - mu(v))) / m;
    let k = 4096;
    (0..k)
        .map(|i| {
            let th = std::f64::consts::TAU * i as f64 / k as f64;
            f(r * th.cos()) * th.cos()
        })
        .sum::<f64>()
        / k as f64
}

#[test]
fn lyapunov_coefficient_against_averaging() {
    // At the Hopf speed α = 0 and ⟨ṙ⟩ = a r³ + O(r⁵): a from μ''' against a from μ alone.
    for (mu_v, c, expo) in [
        (0.01, 2.0, 1.0),
        (0.0, 5.0, 1.0),
        (0.02, 1.0, 1.5),
        (0.005, 3.0, 2.0),
    ] {
        let mut b = stribeck(1.0);
        b.block.damping_ns_m = c;
        if let FrictionCurve::Stribeck {
            ref mut viscous_s_m,
            ref mut exponent,
            ..
        } = b.block.friction
        {
            *viscous_s_m = mu_v;
            *exponent = expo;
        }
        let make = |v: f64| {
            let mut x = b.clone();
            x.block.wheel = WheelMotion::Constant { v_m_s: v };
            Ok(x)
        };
        let br = continue_branch(
            &make,
            0.05,
            3.0,
            &ContinuationOptions {
                points: 10,
                max_points: 4,
                ..ContinuationOptions::default()
            },
        )
        .unwrap();
        let h = br.hopf.first().copied().expect("a Hopf point");
        let at = make(h.value).unwrap();
        let r = 1e-3 * h.value;
        let a_avg = averaged_radial_rate(&at, r) / (r * r * r);
        assert!(
            (h.lyapunov_coefficient - a_avg).abs() < 1e-4 * a_avg.abs(),
            "μ_v {mu_v} c {c} δ {expo}: {} vs {a_avg}",
            h.lyapunov_coefficient
        );
        let kind = if a_avg > 0.0 {
            HopfKind::Subcritical
        } else {
            HopfKind::Supercritical
        };
        assert_eq!(h.kind, kind);
        assert_eq!(
            h.branch_kind,
            Some(kind),
            "the branch leaves on the other side"
        );
    }
}

#[test]
fn branch_leaves_the_hopf_point_on_the_square_root_law() {
    // r² = −α(p)/a with α = −c_eff/(2m): the first orbits' half swing of ẏ.
    let make = |v: f64| Ok(stribeck(v));
    let br = continue_branch(
        &make,
        0.3,
        2.0,
        &ContinuationOptions {
            max_points: 4,
            ..ContinuationOptions::default()
        },
    )
    .unwrap();
    let h = br.hopf[0];
    let o = CycleOptions::default();
    for pt in &br.branch[1..3] {
        let b = stribeck(pt.value);
        let alpha = b.equilibrium().growth_rate_1_s;
        let predicted = (-alpha / h.lyapunov_coefficient).sqrt();
        let orbit = find_orbit(&b, pt.section_displacement_m, &o).unwrap();
        let half_swing =
            0.5 * (orbit.revolution.max_velocity_m_s - orbit.revolution.min_velocity_m_s);
        assert!(
            (half_swing - predicted).abs() < 0.01 * predicted,
            "v_b {}: {half_swing} vs {predicted}",
            pt.value
        );
    }
}

#[test]
fn popp_stelter_along_a_continuation_in_the_belt_speed() {
    // No Hopf point (c + N μ' = 0 everywhere): the branch starts from a time run.
    let make = |v: f64| Ok(coulomb(v));
    let br = continue_branch(&make, 0.02, 0.5, &ContinuationOptions::default()).unwrap();
    assert!(br.hopf.is_empty());
    assert!(
        br.branch.len() >= 90,
        "{} points: {}",
        br.branch.len(),
        br.end
    );
    assert!(
        (br.branch.last().unwrap().value - 0.5).abs() < 1e-12,
        "{}",
        br.end
    );
    for p in &br.branch {
        let (t, peak) = popp_stelter(&coulomb(p.value));
        assert!(
            (p.period_s - t).abs() < 1e-6 * t,
            "{}: {} vs {t}",
            p.value,
            p.period_s
        );
        assert!(
            (p.peak_displacement_m - peak).abs() < 1e-6 * peak,
            "{}",
            p.value
        );
        assert!(p.has_stick && p.stable);
        assert!(p.multipliers[1].abs() < 1e-9, "{:?}", p.multipliers);
    }
    assert!(br.special.is_empty(), "{:?}", br.special);
}

#[test]
fn stribeck_branch_from_a_subcritical_hopf_to_the_grazing_fold() {
    // The exponential law's third derivative is negative: subcritical. The unstable
    // sliding cycle grows with v_b until it grazes v_rel = 0, where it meets the stable
    // stick–slip cycle (a fold with a corner), which continues back to the range's end.
    let make = |v: f64| Ok(stribeck(v));
    let br = continue_branch(&make, 0.2, 4.0, &ContinuationOptions::default()).unwrap();
    let h = br.hopf[0];
    assert_eq!(h.kind, HopfKind::Subcritical);
    let at = |k: SpecialKind| {
        br.special
            .iter()
            .filter(|s| s.kind == k)
            .map(|s| s.value)
            .collect::<Vec<_>>()
    };
    let (g, f) = (at(SpecialKind::Grazing), at(SpecialKind::Fold));
    assert!(g.len() == 1 && f == g, "{:?}", br.special);
    assert_eq!(br.hysteresis, Some((h.value, g[0])));
    for p in br.branch.iter().step_by(5) {
        if p.amplitude_m_s > 0.0 {
            check_period(
                &stribeck(p.value),
                p.section_displacement_m,
                0.0,
                p.period_s,
            );
        }
    }
    for p in &br.branch {
        if p.has_stick {
            assert!(
                p.stable && p.multipliers[1].abs() < 1e-9 && p.value <= g[0] + 1e-12,
                "{p:?}"
            );
        } else if p.amplitude_m_s > 0.0 {
            assert!(!p.stable && p.value >= h.value && p.value <= g[0], "{p:?}");
            assert!(p.max_velocity_m_s < p.value, "{p:?}");
        }
    }
    // The sliding cycle just before the grazing all but touches v_rel = 0.
    let last_slide = br.branch.iter().rfind(|p| !p.has_stick).unwrap();
    assert!(
        last_slide.value - last_slide.max_velocity_m_s < 0.05 * last_slide.value,
        "{last_slide:?}"
    );
    assert_eq!(br.branch.last().unwrap().value, 0.2, "{}", br.end);
    assert!(br.branch.iter().all(|p| p.segment == 0));
}

#[test]
fn a_degenerate_end_of_the_range_starts_the_branch_from_the_other() {
    // Undamped Coulomb friction with μ_s = μ_k is a centre: the time run at the range's
    // first end (ratio 1) settles on no isolated orbit, so the branch starts at ratio 2
    // and comes down; every point is Popp & Stelter's cycle for its ratio.
    let make = |ratio: f64| {
        let mut b = coulomb(0.1);
        b.static_ratio = ratio;
        Ok(b)
    };
    let opts = ContinuationOptions {
        points: 20,
        ..ContinuationOptions::default()
    };
    let br = continue_branch(&make, 1.0, 2.0, &opts).unwrap();
    assert!(br.branch.len() >= 19, "{}: {}", br.branch.len(), br.end);
    assert_eq!(br.branch[0].value, 2.0);
    for p in br.branch.iter().filter(|p| p.value > 1.0) {
        let (t, peak) = popp_stelter(&make(p.value).unwrap());
        assert!(
            (p.period_s - t).abs() < 1e-6 * t,
            "{}: {} vs {t}",
            p.value,
            p.period_s
        );
        assert!(
            (p.peak_displacement_m - peak).abs() < 1e-6 * peak,
            "{}",
            p.value
        );
    }
}

#[test]
fn random_stribeck_belts_balance_their_energy_along_every_orbit() {
    // Exponential Stribeck belts drawn at random (with c set so that the Hopf speed is
    // v_S ln(1/f)): along the branch from 0.3 to 3 times the Hopf speed, a period from
    // every fourth orbit's start closes with the friction's work equal to the damper's.
    let mut next = uniform(0x5851_f42d_4c95_7f2d);
    let mut checked = 0;
    for _ in 0..6 {
        let mut between = |lo: f64, hi: f64| lo + (hi - lo) * next();
        let (m, k, n) = (between(0.5, 5.0), between(2e3, 5e5), between(200.0, 5000.0));
        let (mu_c, drop, v_s) = (between(0.1, 0.4), between(0.05, 0.3), between(0.05, 1.0));
        let (mu_v, f) = (between(0.0, 0.03), between(0.02, 0.4));
        let c = (f * drop * n / v_s - n * mu_v).max(0.0);
        let v_h = v_s * ((drop * n) / (v_s * (c + n * mu_v))).ln();
        if !(v_h > 0.05) {
            continue;
        }
        let make = move |v_b: f64| {
            Ok::<_, CycleError>(Belt {
                block: Block {
                    mass_kg: m,
                    damping_ns_m: c,
                    stiffness_n_m: k,
                    normal_force_n: n,
                    friction: FrictionCurve::Stribeck {
                        mu_coulomb: mu_c,
                        mu_static: mu_c + drop,
                        stribeck_speed_m_s: v_s,
                        exponent: 1.0,
                        viscous_s_m: mu_v,
                    },
                    wheel: WheelMotion::Constant { v_m_s: v_b },
                    speed: FrictionSpeed::Relative,
                },
                static_ratio: 1.0,
            })
        };
        let opts = ContinuationOptions {
            points: 20,
            ..ContinuationOptions::default()
        };
        let br = continue_branch(&make, 0.3 * v_h, 3.0 * v_h, &opts).unwrap();
        for p in br
            .branch
            .iter()
            .filter(|p| p.amplitude_m_s > 0.0)
            .step_by(4)
        {
            let b = make(p.value).unwrap();
            check_period(&b, p.section_displacement_m, 0.0, p.period_s);
            checked += 1;
        }
    }
    eprintln!("{checked} orbits of random belts checked along their period");
    assert!(checked >= 10, "{checked} orbits checked");
}
