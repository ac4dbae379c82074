use super::*;
use crate::error::ScenarioError;

#[test]
fn the_estimate_flags_the_runs_that_would_block_a_page() {
    let mut e = Engine::default();
    let paper = Scenario::paper_cast_iron();
    let est = e.estimate(&paper).unwrap();
    // 3756 steps measured; the estimate is within 10 % and the run well under 50 ms.
    assert!((est.ode_steps / 3756.0 - 1.0).abs() < 0.1, "{est:?}");
    assert!(est.native_ms < 20.0 && !est.modal_cached, "{est:?}");
    e.run(&paper).unwrap();
    let cached = e.estimate(&paper).unwrap();
    assert!(cached.modal_cached && cached.native_ms < est.native_ms);
    let heavy = |pairs: &[(&str, &str)]| {
        let mut s = paper.clone();
        s.apply_pairs(pairs.iter().copied()).unwrap();
        Engine::default().estimate(&s).unwrap().native_ms
    };
    assert!(heavy(&[("elements", "5000")]) > 50.0);
    assert!(heavy(&[("duration_s", "1"), ("sample_rate_hz", "1e6")]) > 50.0);
    // Stiffness bounds the step by stability: 46 400 steps measured at 1e10 N/m, 1 s.
    let mut s = paper.clone();
    s.apply_pairs([
        ("stiffness_n_m", "1e10"),
        ("duration_s", "1"),
        ("sample_rate_hz", "1000"),
    ])
    .unwrap();
    let est = Engine::default().estimate(&s).unwrap();
    assert!(
        est.ode_steps > 40_000.0 && est.ode_steps <= f64::from(s.max_steps),
        "{est:?}"
    );
    // An invalid scenario is an error, not an estimate.
    let mut bad = paper;
    bad.block_mass_kg = -1.0;
    assert!(Engine::default().estimate(&bad).is_err());
}

#[test]
fn the_estimate_counts_the_solid_and_its_mesh() {
    let paper = Scenario::paper_cast_iron();
    let with = |h: &str| {
        let mut s = paper.clone();
        s.apply_pairs([("compensator_model", "solid"), ("solid_mesh_mm", h)])
            .unwrap();
        s
    };
    let e = Engine::default();
    let beam = e.estimate(&paper).unwrap().native_ms;
    let (coarse, fine) = (
        e.estimate(&with("5")).unwrap().native_ms,
        e.estimate(&with("3")).unwrap().native_ms,
    );
    // About 8 ms at 5 mm and 30 ms at 3 mm natively, plus the convergence series.
    assert!(
        coarse - beam > 8.0 && coarse - beam < 30.0,
        "{beam} {coarse}"
    );
    assert!(fine - beam > 30.0 && fine - beam < 100.0, "{beam} {fine}");
    // The solid's modes are cached like the beam's, keyed by both inputs.
    let mut e = Engine::default();
    let s = with("5");
    let r = e.run(&s).unwrap();
    assert_eq!(r.compensator.analysis.model, "solid");
    assert!(e.estimate(&s).unwrap().modal_cached);
    assert!(!e.estimate(&with("4")).unwrap().modal_cached);
    assert!(!e.estimate(&paper).unwrap().modal_cached);
}

#[test]
fn a_slider_reruns_only_the_stages_its_key_feeds() {
    let mut e = Engine::default();
    let mut s = Scenario::paper_cast_iron();
    let first = e.run(&s).unwrap();
    let base = e.computed();
    assert_eq!(
        (base.block_run, base.modal, base.stability, base.spectrogram),
        (1, 1, 1, 1)
    );
    // The same scenario again: nothing is computed.
    e.run(&s).unwrap();
    assert_eq!(e.computed(), base);
    // A compensator key: the rod again, not the block's run, its spectrum or σ(t).
    s.set("compensator_diameter_mm", "32").unwrap();
    let rod = e.run(&s).unwrap();
    let c = e.computed();
    assert_eq!(
        (c.modal, c.block_run, c.spectrum, c.stability, c.spectrogram),
        (2, 1, 1, 1, 1)
    );
    assert_eq!(rod.series, first.series);
    assert_ne!(rod.modes, first.modes);
    // The block's stiffness: its run, spectrum, σ(t) and spectrogram, not the rod.
    s.set("stiffness_n_m", "7e5").unwrap();
    e.run(&s).unwrap();
    let c = e.computed();
    assert_eq!(
        (c.modal, c.block_run, c.spectrum, c.stability, c.spectrogram),
        (2, 2, 2, 2, 2)
    );
    // A view without the spectrogram does not compute it, and says so.
    s.set("stiffness_n_m", "7.5e5").unwrap();
    let r = e
        .run_for(
            &s,
            Needs {
                stability: true,
                ..Needs::CORE
            },
        )
        .unwrap();
    assert_eq!(e.computed().spectrogram, 2);
    assert_eq!(r.spectrogram, crate::results::Staged::NotNeeded);
    assert!(r.stability.is_done());
    // The reused results are the fresh ones, to the bit.
    let fresh = run(&s).unwrap();
    assert_eq!(r.series, fresh.series);
    assert_eq!(r.response, fresh.response);
}

/// The spectrogram's ridge reports lines only: on the paper's record it follows the
/// block's ring-down at f_n and ends with it, instead of sliding down the trend's
/// leakage to the band's edge (it read 117.9 → 24.4 Hz).
#[test]
fn the_ridge_is_the_ring_down_and_ends_with_it() {
    let r = run(&Scenario::paper_cast_iron()).unwrap();
    let g = r.spectrogram.as_ref().unwrap();
    assert!(g.ridge.len() >= 20, "{} points", g.ridge.len());
    let fnat = r.response.natural_frequency_hz;
    for p in &g.ridge {
        assert!((p.f_hz - fnat).abs() < 1.0, "{} Hz at {} s", p.f_hz, p.t_s);
    }
    // The ring decays with τ ≈ 0.07 s: no line stands out of the floor after 2 s.
    assert!(g.ridge.iter().all(|p| p.t_s < 2.0));
}

#[test]
fn the_estimate_knows_lugres_integrator_and_its_laboratory() {
    // Each preset with the solver auto picks and with the other one: the estimate names
    // the solver the run takes, counts no fewer steps than it takes (and not ten times
    // more), and charges the laboratory until the engine holds it.
    let cases = [
        (Scenario::lugre_brake(), "auto"),
        (Scenario::lugre_stick_slip(), "auto"),
        (Scenario::lugre_stick_slip(), "dopri5"),
    ];
    for (base, integrator) in cases {
        let mut s = base;
        s.apply_pairs([("integrator", integrator), ("max_steps", "10000000")])
            .unwrap();
        let mut e = Engine::default();
        let est = e.estimate(&s).unwrap();
        assert!(est.laboratory_ms >= COST_MS_LUGRE_LAB, "{est:?}");
        let r = e.run(&s).unwrap();
        assert_eq!(est.rodas4, r.response.rodas4, "{integrator}");
        let steps = f64::from(r.response.steps_accepted + r.response.steps_rejected);
        assert!(
            est.ode_steps >= steps && est.ode_steps < 10.0 * steps,
            "{integrator}: {} estimated, {steps} taken",
            est.ode_steps
        );
        let again = e.estimate(&s).unwrap();
        assert_eq!(again.laboratory_ms, 0.0);
        assert!(again.native_ms < est.native_ms);
    }
}

/// The error of μ beyond (0, 2] for `pairs` on the paper preset: its message, keys and
/// speed [km/h].
fn friction_refusal(pairs: &[(&str, &str)]) -> (String, Vec<&'static str>, f64) {
    let mut s = Scenario::paper_cast_iron();
    s.apply_pairs(pairs.iter().copied()).unwrap();
    match Engine::default().run(&s) {
        Err(e @ Error::Scenario(ScenarioError::FrictionOutOfRange { v_kmh, .. })) => {
            (e.to_string(), e.keys(), v_kmh)
        }
        other => panic!("{pairs:?}: {:?}", other.map(|_| ())),
    }
}

#[test]
fn a_friction_law_beyond_its_range_names_the_keys_of_its_own_material() {
    // LuGre's steady state g(v) + σ₂ |v|: σ₂ = 1 s/m adds 11 at 40 km/h.
    let (msg, keys, _) = friction_refusal(&[("material", "lugre"), ("lugre_sigma2_s_m", "1")]);
    assert!(
        keys.contains(&"lugre_sigma2_s_m") && !keys.contains(&"mu_k5"),
        "{keys:?}"
    );
    assert!(
        msg.contains("material = lugre") && !msg.contains("mu_k5"),
        "{msg}"
    );
    // Stribeck's viscous rise.
    let (msg, keys, _) =
        friction_refusal(&[("material", "stribeck"), ("stribeck_viscous_s_m", "0.5")]);
    assert!(keys.contains(&"stribeck_viscous_s_m"), "{keys:?}");
    assert!(
        msg.contains("stribeck_viscous_s_m") && !msg.contains("mu_k1"),
        "{msg}"
    );
    // A custom Karwatzki law keeps its coefficients' hint, now with all five.
    let (msg, keys, _) = friction_refusal(&[("material", "custom"), ("mu_k1", "10")]);
    assert_eq!(
        keys,
        ["material", "mu_k1", "mu_k2", "mu_k3", "mu_k4", "mu_k5"]
    );
    for k in keys {
        assert!(msg.contains(k), "{k}: {msg}");
    }
}

#[test]
fn a_law_that_falls_and_rises_is_held_to_its_range_between_the_ends_too() {
    // μ = 0.25 + 1.75 exp(−v²) + 0.5 v [v in m/s]: 2 at standstill, 1.81 at 2 km/h,
    // and 2.03 at 0.2 m/s in between.
    let (msg, _, v_kmh) = friction_refusal(&[
        ("material", "stribeck"),
        ("stribeck_mu_static", "2"),
        ("stribeck_mu_coulomb", "0.25"),
        ("stribeck_speed_m_s", "1"),
        ("stribeck_exponent", "2"),
        ("stribeck_viscous_s_m", "0.5"),
        ("initial_speed_kmh", "2"),
    ]);
    assert!(v_kmh > 0.0 && v_kmh < 2.0, "{v_kmh}: {msg}");
    // Without the viscous rise the same curve is monotone and runs.
    let mut s = Scenario::paper_cast_iron();
    s.apply_pairs([
        ("material", "stribeck"),
        ("stribeck_mu_static", "2"),
        ("initial_speed_kmh", "2"),
    ])
    .unwrap();
    Engine::default().run(&s).unwrap();
}

#[test]
fn a_rod_too_short_for_the_solid_model_is_told_so_in_its_own_keys() {
    // A 10 mm stub of 30 mm diameter: the beam's modes reach about 380 kHz, beyond the
    // solid's 200 kHz search. The refusal names the rod, not an internal field.
    let mut s = Scenario::paper_cast_iron();
    s.apply_pairs([
        ("compensator_model", "solid"),
        ("compensator_length_mm", "10"),
    ])
    .unwrap();
    let e = Engine::default().run(&s).map(|_| ()).unwrap_err();
    let msg = e.to_string();
    assert_eq!(
        e.keys(),
        ["compensator_length_mm", "compensator_model"],
        "{msg}"
    );
    assert!(
        !msg.contains("max_frequency_hz") && !msg.contains("solid_mesh_mm"),
        "{msg}"
    );
    for k in e.keys() {
        assert!(msg.contains(k), "{k}: {msg}");
    }
}

/// A law read at v_rel that rises within less than the solver resolves of the slip is
/// refused with the tolerances and the law's keys to change; at a tolerance that
/// resolves it, it runs (RODAS4: the block declares itself stiff) with its invariants.
#[test]
fn a_rise_the_solver_cannot_follow_is_refused_and_runs_at_a_tolerance_that_can() {
    let mut s = Scenario::default();
    s.apply_pairs([
        ("stiffness_n_m", "711"),
        ("material", "stribeck"),
        ("friction_speed", "relative"),
        ("stribeck_mu_static", "1e-9"),
        ("stribeck_speed_m_s", "0.001"),
        ("rtol", "1e-3"),
    ])
    .unwrap();
    let e = crate::run(&s).unwrap_err();
    assert!(
        matches!(e, Error::Scenario(ScenarioError::FrictionUnresolved { .. })),
        "{e}"
    );
    // The rtol it suggests resolves the rise, on a fast block and on a slow one.
    for v0 in ["40", "1"] {
        let mut t = s.clone();
        t.set("initial_speed_kmh", v0).unwrap();
        let Err(Error::Scenario(ScenarioError::FrictionUnresolved { rtol_needed, .. })) =
            crate::run(&t)
        else {
            panic!("{v0} km/h at rtol 1e-3 should be refused");
        };
        t.rtol = rtol_needed;
        assert!(
            crate::run(&t).is_ok(),
            "{v0} km/h at the suggested rtol {rtol_needed:e}"
        );
    }
    let keys = e.keys();
    for k in ["rtol", "atol", "stribeck_speed_m_s"] {
        assert!(keys.contains(&k) && e.to_string().contains(k), "{k}: {e}");
    }
    s.set("rtol", "1e-5").unwrap();
    let r = crate::run(&s).unwrap();
    assert_eq!(r.response.invariant_violations, 0);
    assert_eq!(r.response.events_recovered, 0);
    // A rise as fast at rtol 10⁻⁶, the default, runs; a falling law never is refused.
    s.set("rtol", "1e-6").unwrap();
    assert!(crate::run(&s).is_ok());
    s.apply_pairs([("stribeck_mu_static", "0.4"), ("rtol", "1e-3")])
        .unwrap();
    assert!(crate::run(&s).is_ok());
}

#[test]
fn a_record_too_long_from_an_auto_duration_says_what_auto_made_it() {
    // A heavy train braked on its brake force: duration_s = auto is its braking time,
    // 1473 s, which the error blamed on duration_s as if the user had typed it.
    let mut s = Scenario::paper_cast_iron();
    s.apply_pairs([
        ("stopping_basis", "brake-force"),
        ("deceleration_m_s2", "auto"),
        ("duration_s", "auto"),
        ("vehicle_mass_kg", "10000000"),
    ])
    .unwrap();
    let e = crate::run(&s).unwrap_err().to_string();
    assert!(e.contains("(auto: the braking time v₀/a, 1472.9 s)"), "{e}");
    // A typed duration is named as typed.
    s.set("duration_s", "100").unwrap();
    s.set("sample_rate_hz", "20000").unwrap();
    let e = crate::run(&s).unwrap_err().to_string();
    assert!(e.starts_with("duration_s × sample_rate_hz"), "{e}");
}
