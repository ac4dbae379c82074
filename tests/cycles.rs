//! Periodic orbits and their continuation against independent solutions: every branch
//! point against a time run of the model driver started on it and against one period of
//! the independent RK4 reference (`common::rk4`: no brakevib model or solver), every
//! stability verdict against a run started slightly off it, the hysteresis range against
//! up- and down-sweeps, on a Stribeck belt, the paper's block frozen on a belt and random
//! belts.
#![cfg(not(target_arch = "wasm32"))]
#![allow(clippy::unwrap_used)] // test code

use numerics::events::simulate;
use numerics::ode::Options;
use physics::block::Block;
use physics::cycle::sweep::sweep;
use physics::cycle::{continue_branch, Belt, BranchPoint, ContinuationOptions, CycleError};
use physics::friction::{FrictionCurve, FrictionSpeed};
use physics::wheel::WheelMotion;
use proptest::prelude::*;
use study::cycles::{continuation, Request};
use study::scenario::{KeySpec, Scenario};

mod common;

fn tight() -> Options {
    Options {
        rtol: 1e-11,
        atol: 1e-14,
        max_steps: 5_000_000,
        ..Options::default()
    }
}

#[allow(clippy::too_many_arguments)]
fn stribeck_belt(
    m: f64,
    k: f64,
    c: f64,
    n: f64,
    mu_c: f64,
    mu_s: f64,
    v_s: f64,
    mu_v: f64,
    v_b: f64,
) -> Belt {
    Belt {
        block: Block {
            mass_kg: m,
            damping_ns_m: c,
            stiffness_n_m: k,
            normal_force_n: n,
            friction: FrictionCurve::Stribeck {
                mu_coulomb: mu_c,
                mu_static: mu_s,
                stribeck_speed_m_s: v_s,
                exponent: 1.0,
                viscous_s_m: mu_v,
            },
            wheel: WheelMotion::Constant { v_m_s: v_b },
            speed: FrictionSpeed::Relative,
        },
        static_ratio: 1.0,
    }
}

/// The section crossings (ẏ falling through 0) of a driver run of `b` from (y₀, 0):
/// their times and displacements.
fn crossings(b: &Belt, y0: f64, periods: f64, period_s: f64) -> Vec<(f64, f64)> {
    let mut o = b.oscillator();
    o.y0_m = y0;
    o.mark_turning_points = true;
    let run = simulate(&o, periods * period_s, 4.0 / period_s, &tight()).unwrap();
    run.events
        .iter()
        .filter(|e| e.name == "y_max" && e.t_s > 1e-3 * period_s)
        .map(|e| (e.t_s, e.state[0]))
        .collect()
}

/// The point's orbit against one period of the driver started on it (and 30 periods
/// for a stable one), and its stability against a run started 10⁻⁴ of its reach off it.
fn check_point(b: &Belt, p: &BranchPoint) {
    if p.amplitude_m_s == 0.0 {
        return; // the Hopf point itself
    }
    let c = crossings(b, p.section_displacement_m, 1.5, p.period_s);
    let (t1, y1) = c[0];
    assert!(
        (t1 - p.period_s).abs() < 1e-6 * p.period_s,
        "{}: period {} vs the driver's {t1}",
        p.value,
        p.period_s
    );
    assert!(
        (y1 - p.peak_displacement_m).abs() < 1e-6 * p.peak_displacement_m.abs().max(1e-9),
        "{}: peak {} vs the driver's {y1}",
        p.value,
        p.peak_displacement_m
    );
    let rho = p.multipliers[1].re;
    if p.stable {
        // A stable orbit holds over a long run: 30 periods later the driver is still
        // on it, crossing the section at its peak and a period apart.
        let c = crossings(b, p.section_displacement_m, 30.5, p.period_s);
        let (t29, y29) = c[28];
        let (t30, y30) = c[29];
        assert!(
            ((t30 - t29) - p.period_s).abs() < 1e-6 * p.period_s
                && (y30 - p.peak_displacement_m).abs()
                    < 1e-6 * p.peak_displacement_m.abs().max(1e-9)
                && (y29 - y30).abs() < 1e-6 * p.peak_displacement_m.abs().max(1e-9),
            "{}: after 30 periods {t30} s, {y30} m against {} s, {} m",
            p.value,
            p.period_s,
            p.peak_displacement_m
        );
    }
    if (rho.abs() - 1.0).abs() < 0.05 {
        return; // too close to neutral to tell in a short run
    }
    let y_eq = b.equilibrium().displacement_m;
    let delta = 1e-4 * (p.section_displacement_m - y_eq);
    // Enough revolutions for |ρ|ⁿ to move the offset by a factor of 10.
    let n = if rho == 0.0 || rho.abs() < 0.1 {
        2
    } else {
        ((10f64.ln() / rho.abs().ln().abs()).ceil() as usize + 1).min(300)
    };
    let c = crossings(
        b,
        p.section_displacement_m + delta,
        n as f64 + 0.5,
        p.period_s,
    );
    let last = c.get(n - 1).map_or(f64::INFINITY, |x| x.1);
    let off = (last - p.section_displacement_m).abs();
    if p.stable {
        assert!(
            off < 0.5 * delta.abs(),
            "{}: stable ρ = {rho} yet the offset went {delta:e} → {off:e}",
            p.value
        );
    } else {
        assert!(
            off > 2.0 * delta.abs(),
            "{}: unstable ρ = {rho} yet the offset went {delta:e} → {off:e}",
            p.value
        );
    }
}

/// The point's orbit under the independent RK4 reference: one period from (y₀, 0) on the
/// section comes back to it, y to 10⁻⁶ of the orbit's reach from `y_eq` and ẏ to 10⁻⁵
/// of the reach times ω (a period δT off leaves ẏ(T) ≈ ω² u δT; the branch holds its
/// periods to 10⁻⁶ T).
fn closes_under_rk4(b: &common::block::Block, p: &BranchPoint, y_eq: f64) {
    if p.amplitude_m_s == 0.0 {
        return;
    }
    let (y0, t) = (p.section_displacement_m, p.period_s);
    let (_, trace) = common::rk4::reference(b, [y0, 0.0], t, &[t]);
    let u = (y0 - y_eq).abs();
    let omega = (b.k / b.m).sqrt();
    let (dy, dv) = ((trace.y[0] - y0) / u, trace.ydot[0] / (u * omega));
    eprintln!("RK4 {}: y off by {dy:.1e} u, ẏ by {dv:.1e} u ω", p.value);
    assert!(
        dy.abs() < 1e-6 && dv.abs() < 1e-5,
        "{}: one period of the RK4 reference from y₀ = {y0} m ends {dy:e} u, {dv:e} u ω off",
        p.value
    );
}

/// The reference's block with the parameters of `b`, a belt at constant speed with an
/// exponential Stribeck law read at v_rel (as [`stribeck_belt`] makes them): its numbers
/// only, none of its code.
fn stribeck_reference(b: &Belt) -> common::block::Block {
    let blk = &b.block;
    let FrictionCurve::Stribeck {
        mu_coulomb,
        mu_static,
        stribeck_speed_m_s,
        exponent,
        viscous_s_m,
    } = blk.friction
    else {
        panic!("a Stribeck belt: {:?}", blk.friction);
    };
    let law = common::block::Law::Stribeck {
        mu_c: mu_coulomb,
        mu_s: mu_static,
        v_s: stribeck_speed_m_s,
        delta: exponent,
        mu_v: viscous_s_m,
    };
    common::block::Block {
        m: blk.mass_kg,
        c: blk.damping_ns_m,
        k: blk.stiffness_n_m,
        n: blk.normal_force_n,
        v0: blk.wheel.speed_m_s(0.0),
        a: 0.0,
        law,
        relative: true,
        mu_static: b.static_ratio * law.mu(0.0),
    }
}

fn every_tenth(points: &[BranchPoint]) -> impl Iterator<Item = &BranchPoint> {
    let step = (points.len() / 10).max(1);
    points.iter().step_by(step).chain(points.last())
}

#[test]
fn stribeck_branch_orbits_and_verdicts_against_time_runs() {
    let make = |v: f64| {
        Ok(stribeck_belt(
            1.0, 1e4, 2.0, 1000.0, 0.3, 0.45, 0.25, 0.01, v,
        ))
    };
    let br = continue_branch(&make, 0.2, 4.0, &ContinuationOptions::default()).unwrap();
    assert!(br.branch.iter().any(|p| p.has_stick) && br.branch.iter().any(|p| !p.has_stick));
    for p in every_tenth(&br.branch) {
        let b = make(p.value).unwrap();
        check_point(&b, p);
        closes_under_rk4(&stribeck_reference(&b), p, b.equilibrium().displacement_m);
    }
}

#[test]
fn hysteresis_range_against_up_and_down_sweeps() {
    let make = |v: f64| {
        Ok(stribeck_belt(
            1.0, 1e4, 2.0, 1000.0, 0.3, 0.45, 0.25, 0.01, v,
        ))
    };
    let br = continue_branch(&make, 0.2, 4.0, &ContinuationOptions::default()).unwrap();
    let (from, to) = br.hysteresis.unwrap();
    let step = 0.05;
    let up: Vec<f64> = (0..=72).map(|i| 0.4 + step * f64::from(i)).collect();
    let down: Vec<f64> = up.iter().rev().copied().collect();
    let s_up = sweep(&make, &up, (0.0, 0.0), 60.0).unwrap();
    let s_down = sweep(&make, &down, (0.0, 0.0), 60.0).unwrap();
    // Up: stick–slip until near the fold at the grazing, then sliding. A run starts
    // where the last one ended, somewhere on the last cycle; the stick–slip cycle's
    // basin (outside the unstable sliding cycle) shrinks to nothing at the fold, so the
    // state falls inside it up to (slope ratio ≈ 2.4) steps before the fold.
    let leave = s_up.iter().position(|p| !p.has_stick).unwrap();
    assert!(
        to - 3.0 * step <= s_up[leave].value && s_up[leave - 1].value <= to,
        "up-sweep leaves stick–slip between {} and {}, the branch's fold is at {to}",
        s_up[leave - 1].value,
        s_up[leave].value
    );
    // Down: sliding until the Hopf point, then stick–slip.
    let enter = s_down.iter().position(|p| p.has_stick).unwrap();
    assert!(
        s_down[enter].value <= from && from <= s_down[enter - 1].value,
        "down-sweep enters stick–slip between {} and {}, the Hopf point is at {from}",
        s_down[enter - 1].value,
        s_down[enter].value
    );
    // Inside the range each sweep keeps what it came with.
    for (u, d) in s_up.iter().zip(s_down.iter().rev()) {
        if u.value > from + step && u.value < to - step {
            assert!(
                u.has_stick && !d.has_stick,
                "{}: up {:?} down {:?}",
                u.value,
                u,
                d
            );
        }
    }
}

#[test]
fn the_papers_block_frozen_on_a_belt_through_the_study_layer() {
    // negative-damping's block (μ at v_rel, ζ = 0.01) with its wheel frozen at each
    // speed: values in km/h, the Hopf point where c = N |μ'(v)|.
    let s = Scenario::preset("negative-damping").unwrap();
    let req = Request::parse("initial_speed_kmh=1:200", 60).unwrap();
    let c = continuation(&s, &req).unwrap();
    assert!(c.frozen);
    let h = c.hopf.unwrap();
    let b =
        study::cycles::belt_at(&s, KeySpec::find("initial_speed_kmh").unwrap(), h.value).unwrap();
    let slope = b.block.normal_force_n * b.block.friction.dmu_dv(h.value / 3.6);
    assert!(
        (b.block.damping_ns_m + slope).abs() < 1e-9 * b.block.damping_ns_m,
        "{h:?}"
    );
    let key = KeySpec::find("initial_speed_kmh").unwrap();
    for p in every_tenth(&c.branch) {
        let b = study::cycles::belt_at(&s, key, p.value).unwrap();
        check_point(&b, p);
        // The reference's block from the scenario's keys, its wheel frozen at the speed.
        let frozen = Scenario {
            initial_speed_kmh: p.value,
            deceleration_m_s2: Some(0.0),
            ..s.clone()
        };
        closes_under_rk4(
            &common::block::Block::of(&frozen),
            p,
            b.equilibrium().displacement_m,
        );
    }
    let (from, to) = c.hysteresis.map(|r| (r.from, r.to)).unwrap();
    assert!(
        (from - h.value).abs() < 1e-9 && to > from,
        "{:?}",
        c.hysteresis
    );
}

#[test]
fn the_tours_sweeps_on_the_papers_block_say_what_its_answer_says() {
    // The page's sweeps (24 runs each way over the default 2–200 km/h) on
    // negative-damping: down, sliding until the step past the Hopf point; up, stick–slip
    // until a few steps before the grazing fold (the tour's answer).
    let s = Scenario::preset("negative-damping").unwrap();
    let key = KeySpec::find("initial_speed_kmh").unwrap();
    let mut req = Request::default_for(&s, key, 60);
    req.sweep_runs = 24;
    let c = continuation(&s, &req).unwrap();
    let (h, fold) = (c.hopf.unwrap().value, c.hysteresis.unwrap().to);
    let sw = c.sweep.unwrap();
    let step = (req.to - req.from) / 23.0;
    let enter = sw.down.iter().position(|p| p.has_stick).unwrap();
    assert!(
        sw.down[enter].value <= h && h <= sw.down[enter - 1].value,
        "down-sweep enters stick–slip at {}, the Hopf point is at {h}",
        sw.down[enter].value
    );
    let leave = sw.up.iter().position(|p| !p.has_stick).unwrap();
    assert!(
        sw.up[leave].value <= fold && sw.up[leave].value >= fold - 4.0 * step,
        "up-sweep leaves stick–slip at {}, the fold is at {fold}",
        sw.up[leave].value
    );
    assert!(sw.up[..leave].iter().all(|p| p.has_stick) && sw.up[leave - 1].value > h + step);
}

#[test]
fn a_continuation_refuses_what_it_cannot_follow() {
    let s = Scenario::preset("paper-cast-iron").unwrap();
    let e = Request::parse("material=0:1", 10).unwrap_err();
    assert!(e.contains("not a number"), "{e}");
    let e = Request::parse("initial_speed_kmh=5:5", 10).unwrap_err();
    assert!(e.contains("empty"), "{e}");
    let e = Request::parse("initial_speed_kmh=-5:5", 10).unwrap_err();
    assert!(e.contains("initial_speed_kmh"), "{e}");
    // The study's refusal of a range end names the key to change.
    let mut s2 = s.clone();
    s2.set("material", "custom").unwrap();
    s2.set("mu_k5", "0.5").unwrap();
    let err =
        continuation(&s2, &Request::parse("initial_speed_kmh=5:50", 10).unwrap()).unwrap_err();
    assert!(err.keys().contains(&"mu_k5"), "{err}: {:?}", err.keys());
}

#[test]
fn a_range_of_stable_sliding_says_so_rather_than_blame_the_shooting() {
    // An independent reviewer's belt: a falling table law, but damping enough that
    // sliding is stable from 0.5 to 122.6 km/h, and time runs decay to it. The end
    // said "the time run's orbit does not close under shooting".
    let mut s = Scenario::preset("paper-cast-iron").unwrap();
    for (k, v) in [
        ("material", "table"),
        ("friction_speed", "relative"),
        ("wheel_motion", "constant"),
        ("block_mass_kg", "3.59559"),
        ("stiffness_n_m", "37518.59891"),
        ("damping_ratio", "0.01811"),
        ("normal_force_kn", "0.4456"),
        (
            "mu_table",
            "0:0.4478,5:0.4195,15:0.3843,30:0.3428,60:0.2872,100:0.2643,160:0.2484",
        ),
    ] {
        s.set(k, v).unwrap();
    }
    let c = continuation(
        &s,
        &Request::parse("initial_speed_kmh=0.5:122.64", 10).unwrap(),
    )
    .unwrap();
    let end = &c.end;
    assert!(c.branch.is_empty() && c.hopf.is_none(), "{end}");
    assert!(end.contains("steady sliding is stable"), "{end}");
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 8, failure_persistence: None, ..ProptestConfig::default() })]

    /// Random exponential Stribeck belts: the Hopf speed in closed form, every tenth
    /// orbit against the driver, every verdict against a perturbed run.
    #[test]
    fn random_stribeck_belts(
        m in 0.5f64..5.0,
        k in 2e3f64..5e5,
        n in 200.0f64..5000.0,
        mu_c in 0.1f64..0.4,
        drop in 0.05f64..0.3,
        v_s in 0.05f64..1.0,
        mu_v in 0.0f64..0.03,
        f in 0.02f64..0.4,
    ) {
        // c so that (c + N μ_v) v_S = f (μ_S − μ_C) N: v_H = v_S ln(1/f).
        let c = (f * drop * n / v_s - n * mu_v).max(0.0);
        let v_h = v_s * ((drop * n) / (v_s * (c + n * mu_v))).ln();
        prop_assume!(v_h > 0.05);
        let make = move |v: f64| Ok::<_, CycleError>(stribeck_belt(m, k, c, n, mu_c, mu_c + drop, v_s, mu_v, v));
        let opts = ContinuationOptions { points: 40, ..ContinuationOptions::default() };
        let br = continue_branch(&make, 0.3 * v_h, 3.0 * v_h, &opts).unwrap();
        prop_assert_eq!(br.hopf.len(), 1);
        prop_assert!((br.hopf[0].value - v_h).abs() < 1e-8 * v_h, "{} vs {v_h}", br.hopf[0].value);
        prop_assert_eq!(Some(br.hopf[0].kind), br.hopf[0].branch_kind);
        for p in every_tenth(&br.branch) {
            let b = make(p.value).unwrap();
            check_point(&b, p);
            closes_under_rk4(&stribeck_reference(&b), p, b.equilibrium().displacement_m);
        }
    }
}
