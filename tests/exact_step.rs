//! The exact step of the linear phases (`integrator = exact`) against DOPRI5 at rtol
//! 10⁻¹², on the presets
//! whose block equation is linear and on random braking scenarios with μ at the wheel
//! speed (linear slip, and stick): every sample of y and ẏ to 10⁻⁹ of its range, the
//! end of the record and each stick to 10⁻⁹ s, and the run at the scenario's own
//! tolerance — where DOPRI5 errs by about rtol — as close as DOPRI5's tightest.
#![cfg(not(target_arch = "wasm32"))]
#![allow(clippy::unwrap_used)] // test code

use numerics::series::Series;
use physics::contact::BlockColumn;
use study::results::PhaseKind;
use study::scenario::{FrictionSpeed, Integrator, Scenario};

mod common;

use common::block::{random_braking, Rng};

/// The run's record and its stick times.
fn record(s: &Scenario) -> (std::sync::Arc<Series<BlockColumn>>, Vec<f64>, f64, u32, u32) {
    let r = study::run(s).unwrap();
    let sticks = r
        .phases
        .iter()
        .filter(|p| p.kind == PhaseKind::Stick)
        .map(|p| p.start_s)
        .collect();
    (
        r.series.clone(),
        sticks,
        r.response.end_time_s,
        r.response.exact_steps,
        r.response.steps_accepted,
    )
}

/// Largest difference of column `c` between two records, over the range of `a`'s.
fn worst(a: &Series<BlockColumn>, b: &Series<BlockColumn>, c: BlockColumn) -> f64 {
    let (x, y) = (a.col(c), b.col(c));
    assert_eq!(x.len(), y.len(), "both records have the same samples");
    let range = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    x.iter()
        .zip(y)
        .map(|(p, q)| (p - q).abs())
        .fold(0.0, f64::max)
        / range.max(1e-300)
}

/// The exact step (`auto`) against DOPRI5 at rtol 10⁻¹²; returns the exact run's
/// deviation of ẏ at the scenario's rtol and DOPRI5's own at that rtol.
fn agree(s: &Scenario) -> (f64, f64) {
    let tight = |i| Scenario {
        rtol: 1e-12,
        atol: 1e-15,
        max_steps: 10_000_000,
        integrator: i,
        ..s.clone()
    };
    let (exact, e_sticks, e_end, e_steps, e_dopri) = record(&tight(Integrator::Exact));
    let (refr, r_sticks, r_end, _, _) = record(&tight(Integrator::Dopri5));
    let q = s.to_query();
    assert!(e_steps > 0, "no exact step ({q})");
    if s.friction_speed == FrictionSpeed::Wheel {
        assert_eq!(e_dopri, 0, "a linear run took DOPRI5 steps ({q})");
    }
    for c in [BlockColumn::Y, BlockColumn::Ydot, BlockColumn::Friction] {
        let d = worst(&refr, &exact, c);
        assert!(d < 1e-9, "{c:?} differs by {d:e} of its range ({q})");
    }
    assert!((e_end - r_end).abs() < 1e-9, "end {e_end} vs {r_end} ({q})");
    assert_eq!(e_sticks.len(), r_sticks.len(), "sticks ({q})");
    for (a, b) in e_sticks.iter().zip(&r_sticks) {
        assert!((a - b).abs() < 1e-9, "stick at {a} vs {b} ({q})");
    }
    // At the scenario's own tolerance the exact step keeps its accuracy; DOPRI5's
    // error is about its rtol.
    let own = |i| Scenario {
        integrator: i,
        ..s.clone()
    };
    let (exact_own, ..) = record(&own(Integrator::Exact));
    let (dopri_own, ..) = record(&own(Integrator::Dopri5));
    (
        worst(&refr, &exact_own, BlockColumn::Ydot),
        worst(&refr, &dopri_own, BlockColumn::Ydot),
    )
}

#[test]
fn the_paper_presets_match_dopri5_at_its_tightest_and_beat_it_at_their_own_rtol() {
    for s in [Scenario::paper_cast_iron(), Scenario::paper_composite()] {
        let (exact, dopri) = agree(&s);
        eprintln!("{}: exact {exact:e}, DOPRI5 {dopri:e}", s.to_query());
        assert!(exact < 1e-9, "exact at rtol {}: {exact:e}", s.rtol);
        assert!(dopri > 100.0 * exact, "DOPRI5 {dopri:e} vs exact {exact:e}");
    }
}

#[test]
fn random_braking_scenarios_with_mu_at_the_wheel_speed_match_dopri5() {
    let mut rng = Rng(0xe7ac_7000_5eed);
    for case in 0..6 {
        let mut s = random_braking(&mut rng, case);
        s.friction_speed = FrictionSpeed::Wheel;
        let (exact, _) = agree(&s);
        assert!(
            exact < 1e-8,
            "exact at rtol {}: {exact:e} ({})",
            s.rtol,
            s.to_query()
        );
    }
}

#[test]
fn a_nonlinear_slip_with_linear_sticks_mixes_both_steps_and_matches_dopri5() {
    // μ at v_rel (nonlinear slip, DOPRI5) with sticks (exact): the negative-damping
    // preset, 287 sticks.
    let s = Scenario::negative_damping();
    let (_, _, _, exact, dopri) = record(&Scenario {
        integrator: Integrator::Exact,
        ..s.clone()
    });
    assert!(exact > 0 && dopri > 0, "exact {exact}, DOPRI5 {dopri}");
    agree(&s);
}

#[test]
fn auto_takes_the_exact_step_where_it_is_the_cheaper() {
    // The paper's rtol 10⁻⁶: DOPRI5's steps are longer than a sample, so auto keeps it;
    // at 10⁻¹⁰ the exact step; and for a mount 10× stiffer than the sample rate allows
    // DOPRI5 (ρ/f_s > 3.3) the exact step at any rtol.
    let paper = Scenario::paper_cast_iron();
    let steps = |s: &Scenario| {
        let (_, _, _, exact, dopri) = record(s);
        (exact, dopri)
    };
    let (e, d) = steps(&paper);
    assert!(e == 0 && d > 0, "rtol 1e-6: {e} exact, {d} DOPRI5");
    let tight = Scenario {
        rtol: 1e-10,
        atol: 1e-13,
        max_steps: 1_000_000,
        ..paper.clone()
    };
    let (e, d) = steps(&tight);
    assert!(e > 0 && d == 0, "rtol 1e-10: {e} exact, {d} DOPRI5");
    let mut stiff = paper.clone();
    stiff.stiffness_n_m = 4e9;
    stiff.duration_s = Some(0.5);
    let (e, d) = steps(&stiff);
    assert!(e > 0 && d == 0, "stiff: {e} exact, {d} DOPRI5");
}

#[test]
fn auto_gives_a_run_to_dopri5_where_the_exact_steps_sub_steps_use_the_budget() {
    // A block of a milligram rings at 129 kHz, far above the 10 kHz samples, so auto
    // takes the exact step; its 3567 short slips each restart the ring, which needs
    // many sub-steps of every output interval: 1.9 M where DOPRI5 takes 74 000 steps.
    // The run failed on the default budget of 200 000, reporting 6282 steps.
    let mut s = Scenario::preset("paper-cast-iron").unwrap();
    s.set("block_mass_kg", "1e-6").unwrap();
    let r = study::run(&s).unwrap();
    let rs = &r.response;
    let t = rs.exact_switch_s.expect("the run was redone with DOPRI5");
    assert!(t > 0.0 && t < rs.end_time_s, "{t}");
    assert_eq!((rs.exact_steps, rs.exact_substeps), (0, 0));
    assert!(rs.steps_accepted + rs.steps_rejected < s.max_steps);
    assert!(rs.invariant_violations == 0 && rs.events_recovered == 0);
    assert!(r.notes.iter().any(|n| n.id == "exact-gave-way"));
    // The same record as DOPRI5's own run, bit for bit.
    let mut d = s.clone();
    d.integrator = Integrator::Dopri5;
    let rd = study::run(&d).unwrap();
    assert_eq!(worst(&r.series, &rd.series, BlockColumn::Ydot), 0.0);
    // The exact step forced fails, and its error says what spent the budget and
    // which key to change.
    s.integrator = Integrator::Exact;
    let e = study::run(&s).unwrap_err().to_string();
    assert!(e.contains("of them the exact step's sub-steps"), "{e}");
    assert!(e.contains("set integrator = dopri5"), "{e}");
}
