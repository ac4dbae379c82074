//! The notes say what the run did: a ring-down only where the record decays, a linear
//! claim only on a linear run, a growth only where something grew, a belt spoken of
//! as a belt, a verdict near the margin called so, and the mode-coupling
//! linearisation's normal force named.
#![allow(clippy::unwrap_used)] // test code

use physics::contact::BlockColumn;
use study::results::Note;
use study::scenario::Scenario;

fn run(s: &Scenario) -> study::Results {
    study::run(s).unwrap()
}

fn note<'a>(r: &'a study::Results, id: &str) -> &'a Note {
    r.notes
        .iter()
        .find(|n| n.id == id)
        .unwrap_or_else(|| panic!("no note {id}"))
}

fn all_text(r: &study::Results) -> String {
    r.notes
        .iter()
        .map(|n| format!("{}: {}", n.title, n.text))
        .collect::<Vec<_>>()
        .join("\n")
}

/// A block of 1 kg on 10⁴ N/m (f_n = 15.92 Hz) on a belt at `v_b` [m/s], damping
/// c = 2 N·s/m, an exponential Stribeck law (δ = 1, μ_C = 0.25, μ_S = 0.4, v_S
/// `v_s` [m/s]) at the relative speed, normal force `n_kn` [kN]. Its Hopf speed in
/// closed form: c + N μ'(v) = 0 with μ' = −(μ_S − μ_C)/v_S e^{−v/v_S}, so
/// v_H = v_S ln((μ_S − μ_C) N / (v_S c)).
fn stribeck_belt(v_b: f64, n_kn: f64, v_s: f64) -> Scenario {
    let mut s = Scenario::belt_stick_slip();
    for (k, v) in [
        ("material", "stribeck"),
        ("friction_speed", "relative"),
        ("stribeck_mu_coulomb", "0.25"),
        ("stribeck_mu_static", "0.4"),
        ("stribeck_exponent", "1"),
        ("mu_static_ratio", "1"),
        ("damping_ratio", "0.01"),
        ("duration_s", "4"),
    ] {
        s.set(k, v).unwrap();
    }
    s.initial_speed_kmh = v_b * 3.6;
    s.normal_force_kn = Some(n_kn);
    s.stribeck_speed_m_s = v_s;
    s
}

fn hopf_speed_m_s(n_kn: f64, v_s: f64) -> f64 {
    v_s * ((0.4 - 0.25) * n_kn * 1000.0 / (v_s * 2.0)).ln()
}

#[test]
fn a_growing_record_is_no_ring_down() {
    let r = run(&Scenario::negative_damping());
    let n = note(&r, "ring-down");
    assert_eq!(n.title, "The start-up vibration grows");
    assert!(!n.text.contains("decay time"), "{}", n.text);
    let rd = r.response.ring_down.unwrap();
    // Fitted before the first stick, the envelope grows near the model's σ₀.
    assert!(rd.envelope_rate_1_s > 0.0 && rd.model_rate_1_s > 0.0);
    assert!(
        (rd.envelope_rate_1_s / rd.model_rate_1_s - 1.0).abs() < 0.25,
        "{rd:?}"
    );
    assert!(n.text.contains(&format!("{:.3}", rd.model_rate_1_s)));
}

#[test]
fn a_decay_is_set_against_the_rate_with_the_friction_slope() {
    // Just above the Hopf speed: sliding is stable, but barely — the slope takes
    // most of c away, so the model's decay time is far longer than 1/(ζω). The
    // start-up swing (0.27 m/s) is small against v_S = 1 m/s, so the linear rate holds.
    let v_h = hopf_speed_m_s(0.1, 1.0);
    let r = run(&stribeck_belt(1.1 * v_h, 0.1, 1.0));
    let rd = r.response.ring_down.unwrap();
    let st = r.stability.as_ref().unwrap();
    assert!(st.growth_rate_start_1_s < 0.0);
    assert_eq!(rd.model_rate_1_s, st.growth_rate_start_1_s);
    let zeta_omega = 0.01 * 100.0;
    assert!(rd.decay_time_model_s.unwrap() > 2.0 / zeta_omega, "{rd:?}");
    // Measured: −0.1787 1/s against σ₀ = −0.1825 1/s.
    assert!(
        (rd.envelope_rate_1_s / rd.model_rate_1_s - 1.0).abs() < 0.05,
        "{rd:?}"
    );
    // The swings are the block's: within 1 % of its damped frequency.
    assert!(
        (rd.frequency_hz / r.response.damped_frequency_hz - 1.0).abs() < 0.01,
        "{rd:?}"
    );
    let n = note(&r, "ring-down");
    assert_eq!(n.title, "The start-up ring-down");
    assert!(n.text.contains("friction slope included"), "{}", n.text);
    assert!(n.text.contains("at rest on the moving belt"), "{}", n.text);
}

#[test]
fn the_hopf_speed_of_the_test_law_is_where_sigma_changes_sign() {
    // The closed form used by the tests above, against the chain's σ at the belt speed.
    let v_h = hopf_speed_m_s(0.1, 1.0);
    let sigma = |v: f64| {
        run(&stribeck_belt(v, 0.1, 1.0))
            .stability
            .as_ref()
            .unwrap()
            .growth_rate_start_1_s
    };
    assert!(sigma(0.999 * v_h) > 0.0 && sigma(1.001 * v_h) < 0.0);
}

#[test]
fn a_stick_with_stable_sliding_is_said_to_come_from_the_start_not_from_growth() {
    // At 1.6 × the Hopf speed steady sliding is stable, but the start-up swing
    // (ω μ N / k ≈ 2.6 m/s > v_b) reaches the belt's speed: a finite disturbance lands
    // on a coexisting stick–slip cycle.
    let v_h = hopf_speed_m_s(1.0, 0.1);
    let r = run(&stribeck_belt(1.6 * v_h, 1.0, 0.1));
    let st = r.stability.as_ref().unwrap();
    assert!(st.max_growth_rate_1_s < 0.0, "{}", st.max_growth_rate_1_s);
    assert!(r.response.stick_count > 0);
    let n = note(&r, "stability");
    assert!(!n.text.contains("grew until"), "{}", n.text);
    assert!(n.text.contains("coexisting stick–slip cycle"), "{}", n.text);
    assert!(n.text.contains("depends on the start"), "{}", n.text);
}

#[test]
fn a_growth_to_stick_says_so_with_the_frozen_coefficient_caveat() {
    let r = run(&Scenario::negative_damping());
    let n = note(&r, "stability");
    assert!(
        n.text.contains("grew until the block first stuck"),
        "{}",
        n.text
    );
    assert!(n.text.contains("frozen-coefficient"), "{}", n.text);
}

#[test]
fn stick_slip_on_a_belt_is_not_called_linear_nor_a_braking() {
    let r = run(&Scenario::belt_stick_slip());
    let f = note(&r, "block-frequency");
    assert!(f.text.contains("nonlinear"), "{}", f.text);
    assert!(!f.text.contains("is linear"), "{}", f.text);
    let text = all_text(&r);
    for phrase in [
        "brake force is applied",
        "the start of braking",
        "along the stop",
        "wheel turned",
        "Two readings of the stopping",
        "makes none",
    ] {
        assert!(!text.contains(phrase), "{phrase:?} in {text}");
    }
}

#[test]
fn the_paper_preset_stays_linear_in_its_notes() {
    let r = run(&Scenario::paper_cast_iron());
    assert!(note(&r, "block-frequency")
        .text
        .contains("Eq. (8) is linear"));
    assert!(note(&r, "resonance")
        .text
        .contains("the run is linear and makes none"));
    assert_eq!(note(&r, "ring-down").title, "The start-up ring-down");
}

#[test]
fn a_stick_at_the_end_of_the_stop_leaves_the_run_linear_in_every_note() {
    // A stiffer, lighter block (an independent reviewer's case) sticks once, 4 ms
    // before the wheel stops, at 0.016 m/s: the end of the stop, as the stick note
    // says. The block-frequency note called the run nonlinear for that stick.
    let mut s = Scenario::paper_cast_iron();
    s.set("stiffness_n_m", "132390.3").unwrap();
    s.set("block_mass_kg", "1.3422").unwrap();
    s.set("damping_ratio", "0.0456").unwrap();
    let r = run(&s);
    assert!(r.response.sticks && !r.response.sticks_while_turning);
    let text = &note(&r, "block-frequency").text;
    assert!(text.contains("Eq. (8) is linear"), "{text}");
    assert!(!text.contains("sticks 1 time"), "{text}");
    assert!(note(&r, "stick").text.contains("end of the stop"));
}

#[test]
fn a_verdict_within_twice_the_margin_is_near_it() {
    // negative-damping's ×2 harmonic at 217 Hz is −13.2 % from the rod's 250 Hz.
    let r = run(&Scenario::negative_damping());
    let n = note(&r, "resonance");
    assert!(n.text.contains("near the margin"), "{}", n.text);
    assert!(!n.text.contains("apart, clear"), "{}", n.text);
    // A sound record: nothing to disown.
    assert_eq!(r.response.invariant_violations, 0);
    assert!(!n.text.contains("not sound"));
}

#[test]
fn the_mode_coupling_note_names_the_sliding_normal_force() {
    let r = run(&Scenario::mode_coupling());
    let mc = r.mode_coupling.as_ref().unwrap();
    let resp = mc.response.as_ref().unwrap();
    let n = note(&r, "mode-coupling");
    assert!(n.text.contains("N_s = N₀ + k_c y_s"), "{}", n.text);
    assert!(
        n.text
            .contains(&format!("{:.0} N", resp.equilibrium_normal_force_n)),
        "{}",
        n.text
    );
}

#[test]
fn no_verdict_rests_on_an_unsound_record() {
    let s = Scenario::negative_damping();
    let r = run(&s);
    // The record's own check finds friction turned along the slide.
    let setup = study::setup(&s).unwrap();
    let model = study::inputs::oscillator(&s, &setup.model);
    let mut series = (*r.series).clone();
    assert_eq!(model.violations(&series, s.rtol, s.atol), 0);
    let phase = series.col(BlockColumn::Phase).to_vec();
    let flipped: Vec<usize> = (0..series.len())
        .filter(|&k| phase[k] == 0.0)
        .step_by(100)
        .collect();
    let friction = series.get_mut(BlockColumn::Friction).unwrap();
    for &k in &flipped {
        friction[k] = -friction[k];
    }
    assert_eq!(model.violations(&series, s.rtol, s.atol), flipped.len());
    // A record with violations gets no verdict.
    let mut computed = r.computed.clone();
    computed.response.invariant_violations = flipped.len();
    let (_, notes) = study::paper::annotate(&computed);
    let n = notes.iter().find(|n| n.id == "resonance").unwrap();
    assert!(n.text.starts_with("The record is not sound"), "{}", n.text);
}

#[test]
fn a_constant_friction_force_has_no_spectral_peak_to_rate() {
    // μ constant at the wheel's constant speed: the friction force is the same in every
    // sample, and its raw spectrum's largest bin (10⁻¹⁶ of the level) is round-off — no
    // frequency for the paper's reading, none for a resonance against a 3.4 Hz mode.
    let mut s = Scenario::default();
    s.apply_pairs([
        ("material", "constant"),
        ("wheel_motion", "constant"),
        ("spectrum_signal", "friction-force"),
        ("compensator_length_mm", "6000"),
        ("compensator_diameter_mm", "10"),
    ])
    .unwrap();
    let r = run(&s);
    assert!(r.response.raw_peak_round_off && r.spectrum.peaks.is_empty());
    assert!(
        r.excitations.iter().all(|e| !e.is_raw()),
        "{:?}",
        r.excitations
    );
    assert!(r
        .resonance
        .iter()
        .all(|row| row.verdict != physics::resonance::Verdict::Resonant));
    assert!(
        note(&r, "raw-peak").text.contains("round-off"),
        "{}",
        note(&r, "raw-peak").text
    );
    assert!(note(&r, "resonance").text.contains("holds only round-off"));
    // The paper's own preset is no such case.
    assert!(
        !run(&Scenario::paper_cast_iron())
            .response
            .raw_peak_round_off
    );
}

#[test]
fn a_record_too_short_for_the_natural_frequency_lists_none() {
    // The paper's block (f_n = 112.7 Hz) over 1–10 ms at 1 MHz: fewer than five of its
    // periods, and the line within 2/T of f_n was the window's, reported as "f_n" at
    // 173, 519 and 1551 Hz and set against the rod's modes. Over 0.1 s (11 periods) a
    // listed f_n must lie within the line tolerance of the model's own.
    use physics::resonance::Source;
    for duration_s in [0.001, 0.003, 0.01, 0.1] {
        let mut s = Scenario::preset("paper-cast-iron").unwrap();
        s.set("sample_rate_hz", "1000000").unwrap();
        s.set("duration_s", &duration_s.to_string()).unwrap();
        let r = run(&s);
        let f_n = r.response.natural_frequency_hz;
        for e in r
            .excitations
            .iter()
            .filter(|e| e.source == Source::BlockNatural)
        {
            assert!(f_n * duration_s >= 5.0, "T = {duration_s} s: {e}");
            let tol = 2.0 / duration_s + 0.005 * f_n;
            assert!(
                (e.frequency_hz - f_n).abs() <= tol,
                "T = {duration_s} s: {e}"
            );
        }
        let text = &note(&r, "resonance").text;
        let short = f_n * duration_s < 5.0;
        assert_eq!(short, text.contains("too short to resolve it"), "{text}");
        assert!(
            !short || !text.contains("block natural frequency f_n"),
            "{text}"
        );
    }
}

/// `base` with the settings `pairs` ("key=value" separated by spaces), as the CLI's
/// `--set` takes them.
fn with(base: Scenario, pairs: &str) -> Scenario {
    let mut s = base;
    for kv in pairs.split_whitespace() {
        let (k, v) = kv.split_once('=').unwrap();
        s.set(k, v).unwrap();
    }
    s
}

#[test]
fn a_slow_peak_on_a_belt_is_not_called_the_drift_of_a_braking() {
    // The LuGre block's stick–slip cycle on a belt: 6.4 s in a 30 s record, 4.7 periods.
    let r = run(&Scenario::lugre_stick_slip());
    let t = &note(&r, "raw-peak").text;
    assert!(r.spectrum.peaks[0].drift, "the test needs a slow peak");
    assert!(!t.contains("drift of the braking"), "{t}");
    assert!(
        t.contains("on a belt nothing drifts") && t.contains("stick–slip cycle"),
        "{t}"
    );
    // A slow peak at the block's own frequency, in a record of four of its periods.
    let short = with(
        Scenario::paper_cast_iron(),
        "block_mass_kg=0.8952 stiffness_n_m=10809.1 material=stribeck stribeck_speed_m_s=2.9329 \
         friction_speed=relative sample_rate_hz=1000 duration_s=0.238",
    );
    let r = run(&short);
    let t = &note(&r, "raw-peak").text;
    assert!(r.spectrum.peaks[0].drift, "the test needs a slow peak");
    assert!(t.contains("near the block's own frequency"), "{t}");
    assert!(!t.contains("not a vibration"), "{t}");
    // Its second harmonic is a peak of the spectrum: no note may say nothing forces 2 f_n.
    let h2 = 2.0 * r.response.natural_frequency_hz;
    let tol = 2.0 * r.spectrum.resolution_hz + 0.005 * h2;
    assert!(r
        .excitations
        .iter()
        .any(|e| (e.frequency_hz - h2).abs() <= tol));
    let res = &note(&r, "resonance").text;
    assert!(
        !res.contains("puts no force there") && res.contains("has a force at 2 f_n"),
        "{res}"
    );
}

#[test]
fn an_overdamped_block_is_not_said_to_vibrate_and_its_rate_is_its_slow_root() {
    let r = run(&with(Scenario::paper_cast_iron(), "damping_ratio=2"));
    let f = &note(&r, "block-frequency").text;
    assert!(
        f.contains("does not vibrate") && f.contains("no damped frequency"),
        "{f}"
    );
    assert!(!f.contains("vibrates at this frequency"), "{f}");
    let st = &note(&r, "stability").text;
    let (z, w) = (
        2.0f64,
        r.response.natural_frequency_hz * std::f64::consts::TAU,
    );
    let slow = -w * (z - (z * z - 1.0).sqrt());
    assert!(st.contains("ζ − √(ζ² − 1)"), "{st}");
    assert!(
        st.contains(&format!("= {slow:.2} 1/s")),
        "{slow:.2} in {st}"
    );
    assert!(!st.contains("−c/(2m)"), "{st}");
}

#[test]
fn an_undamped_ring_neither_dies_away_nor_grows() {
    let r = run(&with(Scenario::paper_cast_iron(), "damping_ratio=0"));
    let n = note(&r, "ring-down");
    assert_eq!(n.title, "The start-up vibration holds", "{}", n.text);
    for phrase in ["dies away", "grows:", "nonlinearity's"] {
        assert!(!n.text.contains(phrase), "{phrase:?} in {}", n.text);
    }
}

#[test]
fn reversals_without_a_stick_are_not_one_way_sliding_and_a_set_start_is_named() {
    let s = with(
        Scenario::paper_cast_iron(),
        "block_mass_kg=0.2388 stiffness_n_m=2555533.9 normal_force_kn=0.1037 material=constant \
         mu_constant=0.49 friction_speed=wheel mu_static_ratio=1.071 contact=stick-slip \
         sample_rate_hz=2000 initial_displacement_m=-0.00913 initial_velocity_m_s=1.932 \
         wheel_motion=constant initial_speed_kmh=3.581 duration_s=1.69",
    );
    let r = run(&s);
    assert!(r.response.min_relative_velocity_m_s < 0.0 && r.response.stick_count == 0);
    let t = &note(&r, "stick").text;
    assert!(
        t.contains("never rests at zero") && t.contains("reverse slip"),
        "{t}"
    );
    assert!(!t.contains("stays above"), "{t}");
    let ring = &note(&r, "ring-down").text;
    assert!(
        ring.contains("moving at 1.932 m/s") && !ring.contains("at rest"),
        "{ring}"
    );
}

#[test]
fn a_stick_before_one_e_fold_of_growth_is_laid_to_the_start_up() {
    let s = with(
        Scenario::paper_cast_iron(),
        "block_mass_kg=0.4564 stiffness_n_m=18612.1 normal_force_kn=1.1773 friction_speed=relative \
         mu_static_ratio=1.045 contact=stick-slip sample_rate_hz=2000 initial_speed_kmh=16.8 \
         braking_efficiency=0.65 adhesion_limit=0.09",
    );
    let r = run(&s);
    let stab = r.stability.as_ref().unwrap();
    let first = r.response.first_stick_s.unwrap();
    assert!(stab.max_growth_rate_1_s > 0.0 && stab.max_growth_rate_1_s * first < 1.0);
    let t = &note(&r, "stability").text;
    assert!(t.contains("before the growth could matter"), "{t}");
    assert!(!t.contains("grew until"), "{t}");
}

#[test]
fn a_growth_rate_of_round_off_is_no_verdict() {
    // A Stribeck law far below its speed at the record's speeds: dμ/dv ≈ e^(−(v/v_S)^δ)
    // underflows, and σ is positive by a hair.
    let s = with(
        Scenario::paper_cast_iron(),
        "block_mass_kg=0.0684 stiffness_n_m=52893.1 damping_ratio=0 material=stribeck \
         stribeck_mu_coulomb=0.433 stribeck_mu_static=0.661 stribeck_speed_m_s=2.4998 \
         stribeck_exponent=2.82 friction_speed=relative mu_static_ratio=2.041 contact=stick-slip \
         sample_rate_hz=5000 initial_speed_kmh=55.3 deceleration_m_s2=0.338 duration_s=0.191",
    );
    let r = run(&s);
    let stab = r.stability.as_ref().unwrap();
    assert!(
        stab.max_growth_rate_1_s > 0.0 && stab.e_folds < 1e-6,
        "{stab:?}"
    );
    let t = &note(&r, "stability").text;
    assert!(t.contains("neutral in effect"), "{t}");
    assert!(
        !t.contains("Sliding is unstable") && !t.contains("grew until"),
        "{t}"
    );
}

#[test]
fn the_wheel_speed_reading_on_a_belt_speaks_of_a_constant_force_and_the_switches() {
    let r = run(&Scenario::belt_stick_slip());
    let t = &note(&r, "negative-damping").text;
    assert!(
        t.contains("constant force") && !t.contains("slowly rising"),
        "{t}"
    );
    assert!(t.contains("still nonlinear"), "{t}");
}

#[test]
fn a_stick_within_a_sample_of_the_wheels_stop_is_the_stop() {
    // A table law flat near standstill (ẏ_qs = 0 there): v_rel reaches zero 0.3 ns before
    // the wheel stops, at a wheel speed far below what it loses in one sample interval.
    let s = with(
        Scenario::paper_cast_iron(),
        "block_mass_kg=1.6815 stiffness_n_m=416907.9 damping_ratio=0.2 normal_force_kn=0.1726 \
         material=table mu_table=60:0.499,62:0.456,94:0.369,123:0.182,128:0.16 \
         friction_speed=relative mu_static_ratio=1 contact=stick-slip sample_rate_hz=2000 \
         initial_speed_kmh=87.9 deceleration_m_s2=9.57 duration_s=5.211",
    );
    let r = run(&s);
    let (stick, stop) = (
        r.response.first_stick_s.unwrap(),
        r.response.wheel_stop_s.unwrap(),
    );
    assert!(
        stop - stick < 1.0 / s.sample_rate_hz,
        "the test needs a stick at the stop"
    );
    assert!(!r.response.sticks_while_turning);
    assert!(note(&r, "stick").text.contains("the end of the stop"));
    let st = &note(&r, "stability").text;
    assert!(!st.contains("sticks"), "{st}");
    assert!(!note(&r, "block-frequency").text.contains("sticks"));
}

#[test]
fn positive_ends_do_not_hide_an_unstable_middle_and_lugre_sticks_are_reconciled() {
    // The LuGre brake: a Stribeck curve with δ = 2 has dμ/dv = 0 at 40 km/h and at rest.
    let r = run(&Scenario::preset("lugre-brake").unwrap());
    let stab = r.stability.as_ref().unwrap();
    assert!(stab.max_growth_rate_1_s > 0.0);
    let t = &note(&r, "negative-damping").text;
    assert!(t.contains("Both ends are positive, but in between"), "{t}");
    // Stable sliding on the belt, and yet stick–slip: the LuGre note says why.
    let r = run(&Scenario::lugre_stick_slip());
    assert!(r.stability.as_ref().unwrap().max_growth_rate_1_s < 0.0 && r.response.stick_count > 0);
    let t = &note(&r, "stability").text;
    assert!(
        t.contains("Yet the run sticks") && t.contains("coexisting stick–slip cycle"),
        "{t}"
    );
}

#[test]
fn a_decay_faster_than_the_models_over_reverse_slips_is_laid_to_them() {
    let s = with(
        Scenario::belt_stick_slip(),
        "block_mass_kg=38.815 stiffness_n_m=36342155.7 damping_ratio=0.001 material=constant \
         mu_constant=0.148 mu_table=95:0.427,117:0.421,119:0.353,168:0.326,175:0.293,195:0.189,199:0.115 \
         friction_speed=wheel mu_static_ratio=1.457 contact=stick-slip spectrum_signal=friction-force \
         sample_rate_hz=5000 initial_displacement_m=0.00429 initial_speed_kmh=0.324 duration_s=1.888",
    );
    let r = run(&s);
    let rd = r.response.ring_down.unwrap();
    let (tau, tau0) = (rd.decay_time_s.unwrap(), rd.decay_time_model_s.unwrap());
    assert!(tau < 0.5 * tau0, "{tau} against {tau0}");
    let t = &note(&r, "ring-down").text;
    assert!(
        t.contains("reverse slips") && t.contains("Coulomb friction"),
        "{t}"
    );
}

#[test]
fn the_resonance_note_of_the_mode_coupling_preset_says_whose_spectrum_it_reads() {
    let r = run(&Scenario::preset("mode-coupling").unwrap());
    let t = &note(&r, "resonance").text;
    assert!(
        t.starts_with("These readings are the one-mass block's"),
        "{t}"
    );
    let r = run(&Scenario::paper_cast_iron());
    assert!(!note(&r, "resonance").text.contains("one-mass block's"));
}

#[test]
fn the_blocks_own_ring_is_not_a_harmonic_of_a_lower_peak() {
    // A linear run of 0.138 s: the trend's leakage peaks near f_n/5, and the ring at
    // f_d = 231.5 Hz was listed as its fifth harmonic beside a note saying a linear
    // oscillator makes none.
    let s = with(
        Scenario::paper_cast_iron(),
        "block_mass_kg=0.3982 stiffness_n_m=877529.6 damping_ratio=0.2 material=constant \
         mu_constant=0.484 friction_speed=wheel contact=stop-at-stick sample_rate_hz=2000 \
         initial_speed_kmh=100.5 deceleration_m_s2=0.833 duration_s=0.138",
    );
    let r = run(&s);
    let f_d = r.response.damped_frequency_hz;
    let ring = r
        .excitations
        .iter()
        .find(|e| (e.frequency_hz - f_d).abs() < 0.02 * f_d)
        .expect("the ring is an excitation");
    assert_eq!(ring.harmonic, 1, "{}", ring.label);
    assert!(note(&r, "block-frequency").text.contains("is linear"));
    let t = &note(&r, "resonance").text;
    assert!(!t.contains("Harmonics measured"), "{t}");
}
