//! The energy balance of the braking block with stick and slip, on the chain's record,
//! with the friction force taken from the law (written out in `common::block`), not
//! from the record's own `friction_n` column:
//!
//! ```text
//! slip:   F = sgn(v_rel) μ(v_s) N          stick: F = R = m dv_w/dt + c v_w + k y
//! W_f(t) = ∫ F ẏ dt        (friction work on the block)
//! E_c(t) = ∫ c ẏ² dt       (dissipated by the damper)
//! W_f − E_c = Δ(½ m ẏ² + ½ k y²)                         at every sample
//! D(t) = ∫ F_rec v_rel dt nondecreasing, F_rec = the record's `friction_n`
//!                                                         (the contact dissipates)
//! ```
//! The integrals are trapezoids over a 100 kHz record; the residual is required
//! below 10⁻⁴ of the energy throughput ∫ |F ẏ| dt. A record whose phase is wrong
//! (friction along the slide) breaks both by orders of magnitude.
#![cfg(not(target_arch = "wasm32"))]
#![allow(clippy::unwrap_used)] // test code

use physics::contact::BlockColumn;
use study::scenario::{FrictionSpeed, Scenario};

mod common;

use common::block::{random_braking, Block, Rng};

/// Residual of the balance relative to the throughput, and the contact's largest
/// energy gain over one sample interval [J].
fn balance(s: &Scenario) -> (f64, f64) {
    let s = Scenario {
        sample_rate_hz: 100_000.0,
        ..s.clone()
    };
    let b = Block::of(&s);
    let r = study::run(&s).unwrap();
    let series = &r.series;
    let col = |c: BlockColumn| series.get(c).unwrap();
    let (t, y, v, vw, v_rel, phase, f_rec) = (
        col(BlockColumn::Time),
        col(BlockColumn::Y),
        col(BlockColumn::Ydot),
        col(BlockColumn::VWheel),
        col(BlockColumn::VRel),
        col(BlockColumn::Phase),
        col(BlockColumn::Friction),
    );
    let force = |k: usize| {
        if phase[k] == 1.0 {
            b.reaction(t[k], y[k])
        } else {
            v_rel[k].signum() * b.law.mu(b.friction_speed(vw[k], v[k])) * b.n
        }
    };
    let energy = |k: usize| 0.5 * b.m * v[k] * v[k] + 0.5 * b.k * y[k] * y[k];
    let (mut w_f, mut e_c, mut through, mut worst, mut gain) = (0.0, 0.0, 0.0, 0.0f64, 0.0f64);
    // Where F jumps (the phase changes), each side of the interval takes its own F.
    let changes: Vec<f64> = r.phases.iter().skip(1).map(|p| p.start_s).collect();
    let mut next_change = changes.iter().peekable();
    let mut f_prev = force(0);
    for k in 1..series.len() {
        let dt = t[k] - t[k - 1];
        let f = force(k);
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
        let (fr0, fr1) = (f_rec[k - 1], f_rec[k]);
        let (w, d) = match split {
            None => (
                0.5 * dt * (f_prev * v[k - 1] + f * v[k]),
                0.5 * dt * (fr0 * v_rel[k - 1] + fr1 * v_rel[k]),
            ),
            Some(te) => {
                let (a, c) = (te - t[k - 1], t[k] - te);
                let (vm, rm) = (0.5 * (v[k - 1] + v[k]), 0.5 * (v_rel[k - 1] + v_rel[k]));
                (
                    (f_prev * a + f * c) * vm,
                    fr0 * a * 0.5 * (v_rel[k - 1] + rm) + fr1 * c * 0.5 * (rm + v_rel[k]),
                )
            }
        };
        w_f += w;
        e_c += 0.5 * dt * b.c * (v[k - 1] * v[k - 1] + v[k] * v[k]);
        through += 0.5 * dt * ((f_prev * v[k - 1]).abs() + (f * v[k]).abs());
        gain = gain.max(-d);
        worst = worst.max((w_f - e_c - (energy(k) - energy(0))).abs());
        f_prev = f;
    }
    (worst / through, gain)
}

fn assert_balanced(s: &Scenario) {
    let (residual, gain) = balance(s);
    eprintln!("residual {residual:.2e} of the throughput, contact gain {gain:.2e} J");
    assert!(
        residual < 1e-4,
        "energy residual {residual:.3e} of the throughput ({})",
        s.to_query()
    );
    // A trapezoid over an interval with a phase change can dip below zero by the
    // jump of F times the tiny v_rel there; anything real is kilojoules.
    assert!(
        gain < 1e-3,
        "the contact gains {gain:.3e} J in one interval ({})",
        s.to_query()
    );
}

#[test]
fn the_negative_damping_preset_balances_its_energy() {
    assert_balanced(&Scenario::negative_damping());
}

#[test]
fn rodas4_s_runs_balance_their_energy_too() {
    // integrator = stiff: the same balance with RODAS4's steps, on the preset and a
    // table-law variant with a static excess.
    let mut s = Scenario::negative_damping();
    s.integrator = study::scenario::Integrator::Stiff;
    assert_balanced(&s);
    s.set("material", "table").unwrap();
    s.set("mu_table", "0:0.42,5:0.38,10:0.35,20:0.31,40:0.27,80:0.25")
        .unwrap();
    s.mu_static_ratio = 1.2;
    assert_balanced(&s);
}

#[test]
fn random_braking_stick_slip_scenarios_balance_their_energy() {
    let mut rng = Rng(0xe4e7_91a5_0c11);
    for case in 0..8 {
        assert_balanced(&random_braking(&mut rng, case));
    }
}

#[test]
fn random_braking_scenarios_with_mu_at_the_wheel_speed_balance_their_energy() {
    // The paper's model, every law: the same balance with μ read at the wheel speed.
    let mut rng = Rng(0x3b1d_e0c4_77a9);
    for case in 0..6 {
        let mut s = random_braking(&mut rng, case);
        s.friction_speed = FrictionSpeed::Wheel;
        assert_balanced(&s);
    }
}
