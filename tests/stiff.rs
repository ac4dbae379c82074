//! `integrator = stiff`: RODAS4 in the phases the exact step does not take. On a
//! non-stiff scenario it agrees with DOPRI5; on a mount so stiff that DOPRI5 is held by
//! its stability limit it finishes where DOPRI5 runs out, with the same answer, and the
//! contact's invariants hold in every sample.

#![allow(clippy::unwrap_used)] // test code

use physics::contact::BlockColumn;
use study::results::PhaseKind;
use study::scenario::{Integrator, Scenario};

fn with(s: &Scenario, integrator: Integrator, rtol: f64) -> Scenario {
    Scenario {
        integrator,
        rtol,
        atol: rtol * 1e-3,
        max_steps: 10_000_000,
        ..s.clone()
    }
}

/// Largest difference of column `c` over the records, as a share of its range.
fn worst(a: &study::results::Results, b: &study::results::Results, c: BlockColumn) -> f64 {
    let (x, y) = (a.series.col(c), b.series.col(c));
    assert_eq!(x.len(), y.len());
    let range = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    x.iter()
        .zip(y)
        .map(|(p, q)| (p - q).abs())
        .fold(0.0, f64::max)
        / range
}

fn sticks(r: &study::results::Results) -> Vec<f64> {
    r.phases
        .iter()
        .filter(|p| p.kind == PhaseKind::Stick)
        .map(|p| p.start_s)
        .collect()
}

#[test]
fn on_a_non_stiff_stick_slip_run_rodas4_agrees_with_dopri5() {
    // The negative-damping preset (μ at the relative speed: no exact step) and a
    // variant off the presets: heavier block, softer mount, static excess.
    let mut other = Scenario::negative_damping();
    other.block_mass_kg = 3.1;
    other.stiffness_n_m = 2.7e5;
    other.mu_static_ratio = 1.2;
    other.duration_s = Some(1.2);
    for s in [Scenario::negative_damping(), other] {
        let a = study::run(&with(&s, Integrator::Dopri5, 1e-10)).unwrap();
        let b = study::run(&with(&s, Integrator::Stiff, 1e-10)).unwrap();
        assert!(b.response.steps_accepted > 0);
        let (sa, sb) = (sticks(&a), sticks(&b));
        assert_eq!(sa.len(), sb.len(), "the same sticks");
        for (x, y) in sa.iter().zip(&sb) {
            assert!((x - y).abs() < 1e-7, "stick at {x} vs {y}");
        }
        for c in [BlockColumn::Y, BlockColumn::Ydot, BlockColumn::Friction] {
            let d = worst(&a, &b, c);
            assert!(
                d < 1e-6,
                "{c:?} differs by {d:e} of its range ({})",
                s.to_query()
            );
        }
    }
}

#[test]
fn a_stiff_mount_finishes_where_dopri5_runs_out_with_the_same_answer() {
    let mut s = Scenario::negative_damping();
    s.stiffness_n_m = 1e10;
    s.sample_rate_hz = 1000.0;
    s.duration_s = Some(2.0);
    s.max_steps = 50_000;
    // DOPRI5: held at h·|λ| ≈ 3.3 by its stability limit, it uses the budget.
    let e = study::run(&Scenario {
        integrator: Integrator::Dopri5,
        ..s.clone()
    })
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("stiff") && e.contains("integrator = stiff"),
        "{e}"
    );
    let stiff = study::run(&Scenario {
        integrator: Integrator::Stiff,
        ..s.clone()
    })
    .unwrap();
    let rs = &stiff.response;
    // Measured: 4978 accepted and 498 rejected steps, 52 272 right-hand sides; DOPRI5
    // with the budget it needs: 96 857 and 20 458, 703 916 (13× the work).
    assert!(rs.steps_accepted + rs.steps_rejected < 10_000, "{rs:?}");
    // The same record as DOPRI5 given the budget it needs, at the same tolerance.
    let dopri = study::run(&Scenario {
        integrator: Integrator::Dopri5,
        max_steps: 10_000_000,
        ..s.clone()
    })
    .unwrap();
    assert!(dopri.response.steps_accepted > 5 * rs.steps_accepted);
    for c in [BlockColumn::Y, BlockColumn::Ydot] {
        let d = worst(&dopri, &stiff, c);
        assert!(d < 1e-3, "{c:?} differs by {d:e} of its range");
    }
    assert_eq!(sticks(&dopri).len(), sticks(&stiff).len());
    // The contact's invariants in every sample of the stiff run.
    let n = rs.normal_force_kn * 1000.0;
    let mu_s = s.mu_static_ratio * stiff.friction.mu_standstill;
    let (phase, f, vrel) = (
        stiff.series.col(BlockColumn::Phase),
        stiff.series.col(BlockColumn::Friction),
        stiff.series.col(BlockColumn::VRel),
    );
    for i in 0..phase.len() {
        if phase[i] == 1.0 {
            assert!(
                f[i].abs() <= mu_s * n * (1.0 + 1e-9),
                "sample {i}: stick beyond μ_s N"
            );
        } else if vrel[i].abs() > 1e-6 {
            assert!(f[i] * vrel[i] >= 0.0, "sample {i}: friction with the slip");
        }
    }
}

#[test]
fn auto_redoes_a_run_dopri5_cannot_finish_with_rodas4_and_says_so() {
    let mut s = Scenario::negative_damping();
    s.stiffness_n_m = 1e10;
    s.sample_rate_hz = 1000.0;
    s.duration_s = Some(2.0);
    s.max_steps = 50_000;
    assert_eq!(s.integrator, Integrator::Auto);
    let auto = study::run(&s).unwrap();
    let stiff = study::run(&Scenario {
        integrator: Integrator::Stiff,
        ..s.clone()
    })
    .unwrap();
    // DOPRI5 ran out at t = 0.826 s (measured); the record is then RODAS4's own.
    let at = auto.response.stiff_switch_s.unwrap();
    assert!(at > 0.5 && at < 1.2, "{at}");
    assert_eq!(
        auto.series.col(BlockColumn::Ydot),
        stiff.series.col(BlockColumn::Ydot)
    );
    assert_eq!(auto.response.steps_accepted, stiff.response.steps_accepted);
    let note = auto.notes.iter().find(|n| n.id == "stiff").unwrap();
    assert!(
        note.text.contains("RODAS4") && note.text.contains("50000"),
        "{}",
        note.text
    );
    // Where DOPRI5 copes, auto keeps it: the presets never switch.
    for p in study::scenario::PRESETS {
        let r = study::run(&Scenario::preset(p.name).unwrap()).unwrap();
        assert_eq!(r.response.stiff_switch_s, None, "{}", p.name);
    }
}
