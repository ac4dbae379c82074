//! The braking block with stick and slip against an independent reference solution.
//!
//! The reference shares no code with brakevib's models or solver: it reads the
//! scenario's keys and integrates Eq. (8) with stick and slip by the simplest method
//! that is surely right — classical RK4 with a fixed step of 1 µs (about 9 000 steps
//! per period of the block's 112 Hz), every phase change located by bisecting the
//! step length to 10⁻¹⁴ s, the wheel's stop a step boundary.
//!
//! ```text
//! slip d:  m ÿ = d μ(v_s) N − c ẏ − k y,   v_s = v_rel or v_w,  holds while d·v_rel > 0
//! stick:   ẏ = v_w,  R = m dv_w/dt + c v_w + k y,             holds while |R| ≤ H
//! v_rel = 0 in slip:  stick if |R| ≤ H, else slip in direction sgn R
//! R = ±H in stick: slip in direction ±1
//! H = max(μ_s, μ(v_s) at v_rel = 0) N   (Filippov: a law read at the wheel speed that
//!                                        rises above μ_s holds the block up to μ(v_w) N)
//! ```
//! Checked on the negative-damping preset (the tour's step), the variants of it that
//! a missed event once corrupted, and random braking scenarios with μ at the relative
//! speed and at the wheel speed (the paper's model): the stick count, the time stuck
//! and the first stick, and every sample of the record — y, ẏ, the friction force
//! (the reaction in stick) and the phase — against the reference's state at the same
//! instant.
#![cfg(not(target_arch = "wasm32"))]
#![allow(clippy::unwrap_used)] // test code

use physics::contact::BlockColumn;
use study::scenario::{FrictionSpeed, Scenario};

mod common;

use common::block::{random_braking, Block, Rng};
use common::rk4::{reference, Sticks, Trace};

/// The chain's run of `s`: its stick figures and its record.
fn chain(s: &Scenario) -> (Sticks, study::results::Results) {
    let r = study::run(s).unwrap();
    assert_eq!(
        r.response.events_recovered, 0,
        "the net had to catch an event"
    );
    let sticks = Sticks {
        count: r.response.stick_count,
        total_s: r.response.stick_total_s,
        first_s: r.response.first_stick_s,
    };
    (sticks, r)
}

/// How closely the chain must follow the reference.
#[derive(Clone, Copy)]
struct Within {
    /// Sticks more or fewer.
    count: usize,
    /// Time stuck, relative to the reference's or to `floor_s`, whichever is longer.
    total: f64,
    /// See `total` [s].
    floor_s: f64,
    /// First stick [s].
    first_s: f64,
    /// Every sample's y, ẏ and friction force, relative to the largest magnitude of
    /// each over the reference's record.
    state: f64,
    /// Samples this close [s] to one of the reference's phase changes are left out of
    /// `state`: there the chain's event, located to its tolerance, may fall on the
    /// sample's other side.
    guard_s: f64,
}

/// At the scenario's rtol 10⁻⁶ (measured: time stuck within 5·10⁻⁴ relative or
/// 6 µs, first stick within 7 µs where it comes after 1.4 s of growth from the
/// start-up's ring, which amplifies the solver's error; 10⁻⁷ s on the preset; the
/// samples within 4·10⁻⁴ of their ranges, and 1.5·10⁻² on a case that grows for 0.7 s
/// before its first stick, for the same reason).
const AT_SCENARIO_RTOL: Within = Within {
    count: 0,
    total: 1e-3,
    floor_s: 0.02,
    first_s: 2e-5,
    state: 5e-2,
    guard_s: 5e-5,
};
/// At rtol 10⁻¹⁰ (measured: 2·10⁻⁸ and 2·10⁻¹¹ s: the reference's own error; the
/// samples within 3·10⁻⁸ of their ranges, 1.2·10⁻⁶ on the case that grows for 0.7 s).
const AT_TIGHT_RTOL: Within = Within {
    count: 0,
    total: 1e-6,
    floor_s: 1e-3,
    first_s: 1e-8,
    state: 1e-5,
    guard_s: 1e-7,
};

/// The largest deviation of the chain's y, ẏ and friction force from the reference's
/// over the samples not within `guard_s` of a phase change, each relative to the
/// largest magnitude in the reference's record; and those samples' count. A sample in
/// a different phase there is a deviation of 1.
fn deviation(r: &study::results::Results, reference: &Trace, guard_s: f64) -> ([f64; 3], usize) {
    let col = |c| r.series.col(c);
    let t = col(BlockColumn::Time);
    let got = [
        col(BlockColumn::Y),
        col(BlockColumn::Ydot),
        col(BlockColumn::Friction),
    ];
    let want = [&reference.y, &reference.ydot, &reference.force];
    let scale = want.map(|w| w.iter().fold(0.0f64, |a, v| a.max(v.abs())).max(1e-300));
    let stick = col(BlockColumn::Phase);
    let mut worst = [0.0f64; 3];
    let mut compared = 0;
    for (k, &tk) in t.iter().enumerate() {
        let i = reference.changes.partition_point(|&c| c < tk - guard_s);
        if reference.changes.get(i).is_some_and(|&c| c <= tk + guard_s) {
            continue;
        }
        compared += 1;
        if (stick[k] == 1.0) != reference.stick[k] {
            worst = [1.0; 3];
            continue;
        }
        for j in 0..3 {
            worst[j] = worst[j].max((got[j][k] - want[j][k]).abs() / scale[j]);
        }
    }
    (worst, compared)
}

/// The chain, at the scenario's tolerance and at rtol 10⁻¹⁰, against the reference;
/// the reference's stick count.
fn agree(s: &Scenario) -> usize {
    let b = Block::of(s);
    let (got, r) = chain(s);
    let times = r.series.col(BlockColumn::Time).to_vec();
    let (reference, trace) = reference(&b, [0.0, 0.0], s.duration_s.unwrap(), &times);
    assert_eq!(
        trace.y.len(),
        times.len(),
        "the reference took every sample"
    );
    let tight = Scenario {
        rtol: 1e-10,
        atol: 1e-13,
        max_steps: 5_000_000,
        ..s.clone()
    };
    for (what, (got, r), within) in [
        ("scenario's rtol", (got, r), AT_SCENARIO_RTOL),
        ("rtol 1e-10", chain(&tight), AT_TIGHT_RTOL),
    ] {
        let query = s.to_query();
        assert_eq!(
            r.series.col(BlockColumn::Time),
            &times[..],
            "{what}: the same samples"
        );
        let (worst, compared) = deviation(&r, &trace, within.guard_s);
        eprintln!(
            "{what}: {got:?}, reference {reference:?}; y, ẏ, F within {:.1e} {:.1e} {:.1e} over {compared} of {} samples ({} changes)",
            worst[0],
            worst[1],
            worst[2],
            times.len(),
            trace.changes.len()
        );
        assert!(
            compared
                + trace.changes.len() * (2 + (2.0 * within.guard_s * s.sample_rate_hz) as usize)
                >= times.len(),
            "{what}: the guards left out too many samples ({query})"
        );
        for (j, name) in ["y", "ẏ", "F"].iter().enumerate() {
            assert!(
                worst[j] <= within.state,
                "{what}: {name} off the reference by {:.2e} of its range ({query})",
                worst[j]
            );
        }
        assert!(
            got.count.abs_diff(reference.count) <= within.count,
            "{what}: {} sticks, the reference {} ({query})",
            got.count,
            reference.count,
        );
        let scale = reference.total_s.max(within.floor_s);
        assert!(
            (got.total_s - reference.total_s).abs() <= within.total * scale,
            "{what}: stuck {} s, the reference {} s ({query})",
            got.total_s,
            reference.total_s,
        );
        match (got.first_s, reference.first_s) {
            (Some(a), Some(b)) => assert!(
                (a - b).abs() <= within.first_s,
                "{what}: first stick {a} s, the reference {b} s ({query})"
            ),
            (None, None) => {}
            (a, b) => panic!("{what}: first stick {a:?}, the reference {b:?} ({query})"),
        }
    }
    reference.count
}

#[test]
fn negative_damping_preset_against_the_reference() {
    assert!(agree(&Scenario::negative_damping()) > 100);
}

#[test]
fn the_paper_presets_against_the_reference() {
    // μ at the wheel speed: the block rings down and does not stick.
    for s in [Scenario::paper_cast_iron(), Scenario::paper_composite()] {
        agree(&s);
    }
}

#[test]
fn variants_of_the_negative_damping_preset_against_the_reference() {
    let base = Scenario::negative_damping();
    for set in [
        vec![("damping_ratio", "0.005")],
        vec![("normal_force_kn", "6")],
        vec![("mu_static_ratio", "1.2"), ("damping_ratio", "0.015")],
        vec![("material", "composite")],
    ] {
        let mut s = base.clone();
        for (k, v) in set {
            s.set(k, v).unwrap();
        }
        agree(&s);
    }
}

#[test]
fn a_law_rising_above_its_static_limit_at_the_wheel_speed_against_the_reference() {
    // μ_C = 0.5 above μ_S = 0.3, read at the wheel speed, on a soft mount (1 kN/m):
    // the kinetic friction exceeds the static limit, the block is dragged up to the
    // wheel's speed and held there by it in a sliding mode, and slips again as its
    // spring's pull reaches μ(v_w) N (8 sticks, 0.64 s in all).
    let mut s = Scenario::paper_cast_iron();
    for (k, v) in [
        ("material", "stribeck"),
        ("stribeck_mu_coulomb", "0.5"),
        ("stribeck_mu_static", "0.3"),
        ("stribeck_speed_m_s", "2"),
        ("damping_ratio", "0.01"),
        ("stiffness_n_m", "1000"),
    ] {
        s.set(k, v).unwrap();
    }
    assert!(agree(&s) > 2, "the case should stick and slip");
}

#[test]
fn a_heavy_block_that_slips_in_the_last_milliseconds_of_the_braking_against_the_reference() {
    // 1000 kg on 46 N/m, overdamped (ζ = 5.2), μ at the wheel speed: the block sticks
    // at 2.53 s, and its reaction m dv_w/dt + c v_w + k y passes −μ_s N 11 ms before the
    // wheel stops at 2.834 s, when m dv_w/dt drops out of it. The block must slip over
    // those 11 ms (the driver once read the reaction right of the stop at the last step's
    // end, and kept the stick).
    let mut s = Scenario::paper_cast_iron();
    for (k, v) in [
        ("duration_s", "3"),
        ("block_mass_kg", "1000"),
        ("stiffness_n_m", "45.78341077279263"),
        ("damping_ratio", "5.191001127240358"),
    ] {
        s.set(k, v).unwrap();
    }
    assert_eq!(
        agree(&s),
        2,
        "the stick, the slip before the stop, the stick after it"
    );
}

#[test]
fn random_braking_stick_slip_scenarios_against_the_reference() {
    let mut rng = Rng(0x5eed_b7a4_e001);
    let sticking = (0..10)
        .filter(|&case| agree(&random_braking(&mut rng, case)) > 1)
        .count();
    assert!(sticking >= 6, "{sticking} of 10 cases stick and slip");
}

#[test]
fn random_braking_scenarios_with_mu_at_the_wheel_speed_against_the_reference() {
    // The paper's own model: μ read at the wheel speed, every law.
    let mut rng = Rng(0x9a9e_7b10_c4d2);
    for case in 0..6 {
        let mut s = random_braking(&mut rng, case);
        s.friction_speed = FrictionSpeed::Wheel;
        agree(&s);
    }
}
