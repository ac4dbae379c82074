//! The command line as users and scripts see it: exit codes, messages, JSON and CSV.
#![cfg(not(target_arch = "wasm32"))]

use std::process::Command;

fn brakevib(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_brakevib"))
        .args(args)
        .output()
        .expect("the binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn json_reproduces_tables_3_and_4_and_both_spectrum_readings() {
    let (code, out, err) = brakevib(&["run", "--preset", "paper-cast-iron", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let f = |p: &str| {
        v.pointer(p)
            .and_then(|x| x.as_f64())
            .unwrap_or_else(|| panic!("missing {p}"))
    };
    // Table 3 within the paper's rounding (its last printed digit).
    assert!((f("/brake/piston_area_mm2") - 32349.0).abs() / 32349.0 < 1e-3);
    assert!((f("/brake/piston_force_kn") - 12.3).abs() < 0.05);
    assert!((f("/brake/mechanical_advantage") - 4.2).abs() < 0.05);
    assert!((f("/brake/axle_force_kn") - 51.66).abs() < 0.1);
    assert!((f("/brake/block_force_theoretical_kn") - 12.92).abs() < 0.02);
    assert!((f("/brake/block_force_actual_kn") - 10.46).abs() < 0.02);
    // Table 4.
    assert!((f("/stopping/deceleration_m_s2") - 3.924).abs() < 5e-4);
    assert!((f("/stopping/stopping_distance_m") - 15.73).abs() < 0.005);
    assert!((f("/stopping/braking_time_s") - 2.832).abs() < 5e-4);
    assert!((f("/stopping/deceleration_from_brake_force_m_s2") - 0.872).abs() < 0.002);
    // The paper's 0.3531 Hz and the 112.6 Hz reading.
    assert!((f("/response/raw_peak_hz") - 0.3531).abs() < 5e-5);
    assert!((f("/response/resolution_hz") - 0.3531).abs() < 5e-5);
    assert!((f("/response/peak_hz") - 112.6).abs() < 0.1);
    assert!((f("/response/natural_frequency_hz") - 112.67).abs() < 0.01);
    assert!(f("/response/steps_accepted") > 100.0 && f("/response/rhs_evaluations") > 600.0);
    assert_eq!(
        v.pointer("/response/sticks"),
        Some(&serde_json::Value::Bool(false))
    );
    // The paper preset slides through its record: no stick time, and the wheel's stop
    // (v₀/a = 2.8345 s) lies 2.6 ms after the record's end.
    assert_eq!(
        v.pointer("/response/stick_time_s"),
        Some(&serde_json::Value::Null)
    );
    assert_eq!(
        v.pointer("/response/sticks_while_turning"),
        Some(&serde_json::Value::Bool(false))
    );
    assert!((f("/response/wheel_stop_s") - 40.0 / 3.6 / 3.92).abs() < 1e-12);
    assert!((f("/response/min_relative_velocity_m_s") - 6.88e-3).abs() < 0.05e-3);
    // The ring-down measured from the velocity record against 1/(ζω) and (F/k)ω.
    let tau = 1.0 / (0.02 * (6.604e5f64 / 1.3177).sqrt());
    assert!((f("/response/ring_down/decay_time_s") / tau - 1.0).abs() < 0.01);
    assert!((f("/response/ring_down/decay_time_model_s") - tau).abs() < 1e-9);
    let a0 = f("/response/ring_down/initial_amplitude_m_s");
    assert!((1.8..1.95).contains(&a0), "{a0}");
    // DOPRI5's stability limit along the ζ = 0.02 ray.
    assert!((f("/response/stability_h_lambda") - 2.08).abs() < 0.01);
    let notes = v["notes"].as_array().unwrap();
    let note = |id: &str| {
        notes
            .iter()
            .find(|n| n["id"] == id)
            .unwrap_or_else(|| panic!("no note {id}"))["text"]
            .as_str()
            .unwrap()
            .to_owned()
    };
    let stick = note("stick");
    assert!(
        stick.contains("6.88 mm/s") && stick.contains("2.57 ms before the wheel stops"),
        "{stick}"
    );
    assert!(note("ring-down").contains("0.0706 s"));
    assert!(note("raw-peak").contains("ring-down"));
    // No harmonic is an excitation of the linear model; only measured lines are listed.
    let ex = v["excitations"].as_array().unwrap();
    assert!(ex.iter().all(|e| e["harmonic"] == 1), "{ex:?}");
    assert_eq!(ex.len(), 2, "{ex:?}");
    assert!(ex
        .iter()
        .all(|e| e["relative_amplitude"].as_f64().is_some()));
    let note = note("resonance");
    assert!(
        note.contains("216.5 Hz") && note.contains("+4.1 %") && note.contains("no resonance"),
        "{note}"
    );
    // Amplification with the compensator's own damping (0.005), not the block's 0.02.
    for row in v["resonance"].as_array().unwrap() {
        let r = row["ratio"].as_f64().unwrap();
        let expect = 1.0 / ((1.0 - r * r).powi(2) + (2.0 * 0.005 * r).powi(2)).sqrt();
        let got = row["amplification"].as_f64().unwrap();
        assert!((got / expect - 1.0).abs() < 1e-12, "{row}");
    }
    // Torsion and axial modes are not driven by the tangential force.
    for row in v["resonance"].as_array().unwrap() {
        let driven = row["mode_kind"] == "bending";
        assert_eq!(row["verdict"] == "not-driven", !driven, "{row}");
    }
    let modes = v["modes"].as_array().unwrap();
    assert!(
        modes.iter().any(|m| m["kind"] == "bending")
            && modes.iter().any(|m| m["kind"] == "axial")
            && modes.iter().any(|m| m["kind"] == "torsion")
    );
    assert_eq!(modes[0]["index"], 1);
    let row = &v["resonance"][0];
    for k in [
        "excitation",
        "excitation_index",
        "relative_amplitude",
        "drive",
        "excitation_hz",
        "mode_index",
        "mode_hz",
        "ratio",
        "margin_percent",
        "amplification",
        "verdict",
    ] {
        assert!(row.get(k).is_some(), "resonance row lacks {k}");
    }
}

#[test]
fn csv_has_the_documented_header_and_one_row_per_sample() {
    let (code, out, _) = brakevib(&[
        "run",
        "--preset",
        "paper-composite",
        "--set",
        "sample_rate_hz=1000",
        "--csv",
    ]);
    assert_eq!(code, 0);
    let mut lines = out.lines();
    assert_eq!(
        lines.next(),
        Some("t_s,y_m,ydot_m_s,v_wheel_m_s,v_rel_m_s,mu,friction_n,phase")
    );
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 2832);
    let last: Vec<f64> = rows[2831].split(',').map(|x| x.parse().unwrap()).collect();
    assert_eq!(last.len(), 8);
    assert_eq!(last[7], 0.0, "the block slides: phase 0");
    assert!((last[0] - 2.831).abs() < 1e-12);
}

#[test]
fn json_and_csv_exclude_each_other_in_either_order() {
    for args in [["run", "--json", "--csv"], ["run", "--csv", "--json"]] {
        let (code, out, err) = brakevib(&args);
        assert_eq!(code, 2, "{args:?}");
        assert!(out.is_empty(), "{args:?} printed {out}");
        assert!(err.contains("exclude each other"), "{err}");
    }
}

#[test]
fn a_stiff_mount_lists_no_drift_harmonics_and_no_torsion_match() {
    // The case a new user tried: k = 1.84e7 N/m. The analysed spectrum's largest peak is
    // the braking's drift (≈ 1.2 Hz): neither it nor its multiples are excitations, and
    // the tangential excitation is never matched against a torsion mode.
    let (code, out, err) = brakevib(&[
        "run",
        "--preset",
        "paper-cast-iron",
        "--set",
        "stiffness_n_m=1.84e7",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    for e in v["excitations"].as_array().unwrap() {
        let f = e["frequency_hz"].as_f64().unwrap();
        assert!(f > 100.0 || e["source"]["kind"] == "raw-peak", "{e}");
        assert!(!e["label"].as_str().unwrap().contains("drift"), "{e}");
    }
    for row in v["resonance"].as_array().unwrap() {
        if row["mode_kind"] == "torsion" {
            assert_eq!(row["verdict"], "not-driven", "{row}");
        }
    }
    let text = serde_json::to_string(&v["notes"]).unwrap();
    assert!(
        !text.contains("RelativeVelocity") && !text.contains("Bending"),
        "{text}"
    );
    // Hairer's 3.3 is not quoted: the limit along the block's eigenvalues is.
    assert!(text.contains("h·|λ| ≤ 2.08"), "{text}");
    // With the exact step, the stiff mount holds no solver back: no note of stiffness,
    // one of the exact solve, and no DOPRI5 step.
    let (code, out, err) = brakevib(&[
        "run",
        "--preset",
        "paper-cast-iron",
        "--set",
        "stiffness_n_m=1.84e7",
        "--set",
        "integrator=exact",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let ids: Vec<&str> = v["notes"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|n| n["id"].as_str())
        .collect();
    assert!(
        ids.contains(&"solver") && !ids.contains(&"stiff"),
        "{ids:?}"
    );
    assert_eq!(v["response"]["steps_accepted"], 0);
    assert!(v["response"]["exact_steps"].as_u64().unwrap() >= 28_320);
}

#[test]
fn the_wheels_stop_is_not_a_stick_and_a_stick_while_turning_is() {
    let run = |sets: &[&str]| {
        let mut args = vec!["run", "--preset", "paper-cast-iron", "--json"];
        for s in sets {
            args.extend(["--set", s]);
        }
        let (code, out, err) = brakevib(&args);
        assert_eq!(code, 0, "{err}");
        serde_json::from_str::<serde_json::Value>(&out).unwrap()
    };
    // Record to the braking time: v_rel reaches 0 just before the wheel stops.
    let v = run(&["duration_s=auto"]);
    let t = v["response"]["stick_time_s"].as_f64().unwrap();
    let stop = v["response"]["wheel_stop_s"].as_f64().unwrap();
    assert_eq!(
        v["response"]["stick_count"], 1,
        "the block rests on the stopped wheel"
    );
    assert!(t < stop && stop - t < 0.01, "{t} {stop}");
    assert_eq!(v["response"]["sticks_while_turning"], false);
    // μ at v_rel: negative damping grows the vibration until v_rel = 0 at ≈ 0.15 s.
    let v = run(&["friction_speed=relative"]);
    let t = v["response"]["stick_time_s"].as_f64().unwrap();
    assert!(t < 0.5, "{t}");
    assert_eq!(v["response"]["sticks_while_turning"], true);
    // A changed damping ratio of the compensator changes only the amplification.
    let a = run(&["compensator_damping_ratio=0.05"]);
    let b = run(&[]);
    let amp = |v: &serde_json::Value| v["resonance"][0]["amplification"].as_f64().unwrap();
    assert!(amp(&a) != amp(&b));
    assert_eq!(a["response"], b["response"]);
}

#[test]
fn the_raw_peak_note_speaks_of_the_signal_it_analyses() {
    let (code, out, err) = brakevib(&[
        "run",
        "--preset",
        "paper-cast-iron",
        "--set",
        "spectrum_signal=friction-force",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let note = v["notes"]
        .as_array()
        .unwrap()
        .iter()
        .find(|n| n["id"] == "raw-peak")
        .unwrap()["text"]
        .as_str()
        .unwrap()
        .to_owned();
    assert!(note.contains("friction force goes from"), "{note}");
    assert!(note.contains(" N to ") && note.ends_with('.'), "{note}");
    assert!(
        !note.contains("m/s") && !note.contains("falls towards zero"),
        "{note}"
    );
}

#[test]
fn presets_and_keys_list_what_run_accepts() {
    let (code, out, _) = brakevib(&["presets"]);
    assert_eq!(code, 0);
    assert!(out.contains("paper-cast-iron") && out.contains("paper-composite"));
    let (code, out, _) = brakevib(&["keys"]);
    assert_eq!(code, 0);
    for k in [
        "cylinder_diameter_mm",
        "normal_force_kn",
        "damping_ns_m",
        "friction_speed",
        "beam_theory",
        "elements",
        "spectrum_signal",
        "mount",
        "compensator_axial_force_kn",
        "compensator_segments",
        "yield_strength_mpa",
    ] {
        assert!(out.lines().any(|l| l.starts_with(k)), "keys lacks {k}");
    }
}

#[test]
fn the_compensator_report_gives_the_block_on_the_rod_its_load_and_its_buckling() {
    let v = run_json(&[
        "--set",
        "mount=rod-tip",
        "--set",
        "compensator_diameter_mm=27.89",
        "--set",
        "compensator_length_mm=300",
        "--set",
        "compensator_axial_force_kn=20",
    ]);
    let f = |p: &str| {
        v.pointer(p)
            .and_then(|x| x.as_f64())
            .unwrap_or_else(|| panic!("missing {p}"))
    };
    // Euler for 27.89 × 300 mm clamped–free: π²EI/(4L²) = 162.9 kN; Timoshenko a
    // little lower.
    let p_cr = f("/compensator/buckling_load_kn");
    assert!((160.0..162.9).contains(&p_cr), "{p_cr}");
    assert!((f("/compensator/buckling_safety_factor") - p_cr / 20.0).abs() < 1e-9);
    let sigma = 20e3 / (std::f64::consts::PI * 0.02789f64.powi(2) / 4.0) / 1e6;
    assert!((f("/compensator/axial_stress_mpa") - sigma).abs() < 1e-9);
    assert_eq!(v["compensator"]["load_state"], "compression");
    assert_eq!(v["compensator"]["mount"], "rod-tip");
    // The block model is the coupled mode, below the unloaded 100.1 Hz under compression.
    let fc = f("/compensator/coupled_mode/frequency_hz");
    // f² ≈ f₀² (1 − P/P_cr): about 93.8 Hz.
    let estimate = 100.1 * (1.0 - 20.0 / p_cr).sqrt();
    assert!((fc / estimate - 1.0).abs() < 0.01, "{fc} vs {estimate}");
    assert!((f("/response/natural_frequency_hz") - fc).abs() < 1e-9);
    assert!(
        (f("/compensator/block_model/mass_kg") - f("/compensator/coupled_mode/modal_mass_kg"))
            .abs()
            < 1e-12
    );
    assert!((f("/compensator/spring_mount/natural_frequency_hz") - 112.67).abs() < 0.01);
    // The rigging's rod line as the hint: two actual block forces.
    assert!(
        (f("/compensator/rod_line_force_kn") - 2.0 * f("/brake/block_force_actual_kn")).abs()
            < 1e-9
    );
    let loaded = f("/compensator/loaded_bending_hz/0");
    assert!(loaded < f("/compensator/unloaded_bending_hz/0"));
    // The note on the paper's modes names the closest rod.
    let note = v["notes"]
        .as_array()
        .unwrap()
        .iter()
        .find(|n| n["id"] == "paper-modes")
        .unwrap()["text"]
        .as_str()
        .unwrap()
        .to_owned();
    assert!(
        note.contains("Closest") && note.contains("27.89x300"),
        "{note}"
    );
    // A stepped, threaded profile on the command line.
    let v = run_json(&["--set", "compensator_segments=30x120,24x170t3"]);
    assert_eq!(v["compensator"]["profile"], "30x120,24x170t3");
    assert_eq!(v["compensator"]["length_mm"], 290.0);
    // A wrong profile names the key, the segment and the range.
    let (code, _, err) = brakevib(&["run", "--set", "compensator_segments=30x120,24x0.1"]);
    assert_ne!(code, 0);
    assert!(
        err.contains("compensator_segments") && err.contains("segment 2") && err.contains("mm"),
        "{err}"
    );
}

#[test]
fn bad_input_exits_non_zero_with_one_message_naming_key_unit_and_range() {
    let cases: &[(&[&str], &[&str])] = &[
        (
            &["run", "--set", "stifness_n_m=5"],
            &["stifness_n_m", "stiffness_n_m"],
        ),
        (
            &["run", "--set", "stiffness_n_m=abc"],
            &["stiffness_n_m", "N/m", "(0, 10000000000]"],
        ),
        (
            &["run", "--set", "normal_force_kn=inf"],
            &["normal_force_kn", "kN"],
        ),
        (
            &["run", "--set", "normal_force_kn=NaN"],
            &["normal_force_kn", "kN"],
        ),
        (
            &["run", "--set", "normal_force_kn=-3"],
            &["normal_force_kn", "kN", "(0, 1000]"],
        ),
        (
            &["run", "--set", "block_mass_kg=0"],
            &["block_mass_kg", "kg", "(0, 1000]"],
        ),
        (
            &["run", "--set", "elements=2.5"],
            &["elements", "whole number"],
        ),
        (
            &["run", "--set", "material=wood"],
            &["material", "cast-iron|composite"],
        ),
        (
            &[
                "run",
                "--set",
                "damping_ratio=0.1",
                "--set",
                "damping_ns_m=3",
            ],
            &["damping_ratio", "damping_ns_m", "not both"],
        ),
        (&["run", "--preset", "nope"], &["nope", "paper-cast-iron"]),
        (&["run", "--set", "rtol"], &["KEY=VALUE"]),
        (&["run", "--bogus"], &["--bogus"]),
        (&["frobnicate"], &["frobnicate"]),
    ];
    for (args, words) in cases {
        let (code, out, err) = brakevib(args);
        assert_ne!(code, 0, "{args:?} must fail");
        assert!(out.is_empty(), "{args:?} printed to stdout");
        assert!(
            !err.contains("panicked") && !err.contains("RUST_BACKTRACE"),
            "{args:?}: {err}"
        );
        let first = err.lines().next().unwrap_or("");
        for w in *words {
            assert!(first.contains(w), "{args:?}: `{first}` lacks `{w}`");
        }
    }
}

#[test]
fn a_solve_over_its_step_budget_says_so_and_what_to_change() {
    let (code, _, err) = brakevib(&["run", "--set", "max_steps=100"]);
    assert_ne!(code, 0);
    assert!(
        err.contains("budget of 100 steps") && err.contains("max_steps"),
        "{err}"
    );
}

#[test]
fn bench_prints_the_stage_table() {
    let (code, out, err) = brakevib(&["bench", "--preset", "paper-cast-iron", "--repeat", "3"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    for p in [
        "/chain/median_ms",
        "/chain/min_ms",
        "/stages/brake/median_ms",
        "/stages/ode/min_ms",
        "/stages/spectrum/median_ms",
        "/stages/modal/median_ms",
        "/stages/resonance/median_ms",
        "/steps_accepted",
        "/rhs_evaluations",
    ] {
        assert!(
            v.pointer(p).and_then(|x| x.as_f64()).is_some(),
            "bench lacks {p}"
        );
    }
}

fn run_json(args: &[&str]) -> serde_json::Value {
    let mut all = vec!["run"];
    all.extend_from_slice(args);
    all.push("--json");
    let (code, out, err) = brakevib(&all);
    assert_eq!(code, 0, "{err}");
    serde_json::from_str(&out).expect("the report is JSON")
}

#[test]
fn belt_stick_slip_follows_popp_and_stelter_through_the_whole_chain() {
    // Δ = (μ_S − μ_K)N/k, stick 2Δ/v_b, slip (π + 2 atan(v_b/(ωΔ)))/ω.
    let (m, k, n, mu_k, mu_s, vb): (f64, f64, f64, f64, f64, f64) =
        (1.0, 1e4, 1000.0, 0.3, 0.45, 0.1);
    let (w, d) = ((k / m).sqrt(), (mu_s - mu_k) * n / k);
    let stick = 2.0 * d / vb;
    let slip = (std::f64::consts::PI + 2.0 * (vb / (w * d)).atan()) / w;
    let v = run_json(&["--preset", "belt-stick-slip"]);
    let phases = v["phases"].as_array().unwrap();
    let dur = |p: &serde_json::Value| p["end_s"].as_f64().unwrap() - p["start_s"].as_f64().unwrap();
    // The first stick starts from rest; the cycles after it are the limit cycle.
    let sticks: Vec<f64> = phases
        .iter()
        .filter(|p| p["kind"] == "stick")
        .map(dur)
        .collect();
    let slips: Vec<f64> = phases
        .iter()
        .filter(|p| p["kind"] == "slip")
        .map(dur)
        .collect();
    assert!(sticks.len() >= 5, "{phases:?}");
    for &t in &sticks[1..sticks.len() - 1] {
        assert!((t / stick - 1.0).abs() < 1e-6, "stick {t} vs {stick}");
    }
    for &t in &slips[1..slips.len() - 1] {
        assert!((t / slip - 1.0).abs() < 1e-6, "slip {t} vs {slip}");
    }
    assert_eq!(
        v["response"]["stick_count"].as_u64().unwrap() as usize,
        sticks.len()
    );
    // Real harmonics of the cycle are measured excitations.
    let ex = v["excitations"].as_array().unwrap();
    let f0 = 1.0 / (stick + slip);
    assert!(
        ex.iter().any(|e| e["harmonic"] == 2
            && (e["frequency_hz"].as_f64().unwrap() / (2.0 * f0) - 1.0).abs() < 0.01),
        "{ex:?}"
    );
}

#[test]
fn stability_along_the_stop_against_the_closed_form() {
    // μ at v_rel: c_eff = c − N|μ'(v)|; μ at the wheel: no effect, σ = −ζω throughout.
    let v = run_json(&["--preset", "negative-damping"]);
    let c = v["response"]["damping_ns_m"].as_f64().unwrap();
    let st = &v["stability"];
    let nd0 = v["friction"]["negative_damping_standstill_ns_m"]
        .as_f64()
        .unwrap();
    let nd1 = v["friction"]["negative_damping_start_ns_m"]
        .as_f64()
        .unwrap();
    let e0 = st["effective_damping_standstill_ns_m"].as_f64().unwrap();
    let e1 = st["effective_damping_start_ns_m"].as_f64().unwrap();
    assert!(
        (e0 - (c - nd0)).abs() < 1e-9 * nd0 && (e1 - (c - nd1)).abs() < 1e-9 * nd0,
        "{st}"
    );
    assert!(st["e_folds"].as_f64().unwrap() > 10.0);
    assert!(!st["unstable_intervals"].as_array().unwrap().is_empty());
    let p = run_json(&["--preset", "paper-cast-iron"]);
    let zw = 0.02 * (6.604e5f64 / 1.3177).sqrt();
    let g = p["stability"]["max_growth_rate_1_s"].as_f64().unwrap();
    assert!((g + zw).abs() < 1e-9 * zw, "{g} vs −ζω = {}", -zw);
    assert_eq!(p["stability"]["e_folds"], 0.0);
    // The spectrogram's ridge follows the ring at f_n while it lasts.
    let ridge = p["spectrogram"]["ridge"].as_array().unwrap();
    let f = ridge[1]["f_hz"].as_f64().unwrap();
    assert!((f - 112.65).abs() < 1.0, "{f}");
}

#[test]
fn map_prints_one_row_per_point_with_the_metric_and_its_unit() {
    let (code, out, err) = brakevib(&[
        "map",
        "--x",
        "damping_ns_m=0:600:7",
        "--y",
        "normal_force_kn=5:15:3",
        "--set",
        "friction_speed=relative",
        "--csv",
    ]);
    assert_eq!(code, 0, "{err}");
    let mut lines = out.lines();
    assert_eq!(
        lines.next(),
        Some("damping_ns_m,normal_force_kn,growth_1_s")
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 21);
    // More damping, less growth; at c = 0 sliding is unstable for any N.
    assert!(rows.iter().filter(|r| r[0] == 0.0).all(|r| r[2] > 0.0));
    assert!(rows
        .windows(2)
        .filter(|w| w[0][1] == w[1][1])
        .all(|w| w[1][2] < w[0][2]));
    let (code, _, err) = brakevib(&["map", "--x", "material=0:1:2", "--y", "elements=1:2:2"]);
    assert_eq!(code, 2);
    assert!(err.contains("choice"), "{err}");
}

#[test]
fn mode_coupling_reports_the_closed_form_critical_mu_and_the_measured_growth() {
    let v = run_json(&["--preset", "mode-coupling"]);
    let m = &v["mode_coupling"];
    // k11 = k1 cos²α1 + k2 cos²α2, k22 = k1 sin²α1 + k2 sin²α2, k12 = k1 sα1 cα1 + k2 sα2 cα2.
    let (k1, k2, a1, a2, kc): (f64, f64, f64, f64, f64) =
        (1e6, 0.5e6, 30f64.to_radians(), 150f64.to_radians(), 1e6);
    let k11 = k1 * a1.cos().powi(2) + k2 * a2.cos().powi(2);
    let k22 = k1 * a1.sin().powi(2) + k2 * a2.sin().powi(2);
    let k12 = k1 * a1.sin() * a1.cos() + k2 * a2.sin() * a2.cos();
    let closed = ((k11 - k22 - kc).powi(2) / (4.0 * k12) + k12) / kc;
    let got = m["mu_critical_undamped"].as_f64().unwrap();
    assert!((got - closed).abs() < 1e-10 * closed, "{got} vs {closed}");
    let mu = m["mu"].as_f64().unwrap();
    let k = m["stiffness_matrix_n_m"].as_array().unwrap();
    assert!((k[0][1].as_f64().unwrap() - (k12 - mu * kc)).abs() < 1e-6);
    assert!((k[1][1].as_f64().unwrap() - (k22 + kc)).abs() < 1e-6);
    // Damped μ_crit below the undamped one here (the damping paradox), μ above both.
    let crit = m["mu_critical"].as_f64().unwrap();
    assert!(crit < got && mu > crit && m["damping_destabilises"] == true);
    let (pred, meas) = (
        m["max_growth_rate_1_s"].as_f64().unwrap(),
        m["measured_growth_rate_1_s"].as_f64().unwrap(),
    );
    assert!(
        pred > 0.0 && (meas / pred - 1.0).abs() < 0.02,
        "{meas} vs {pred}"
    );
    assert_eq!(m["locus"].as_array().unwrap().len(), 200);
    // Symmetric springs (k1 = k2, α2 = 180° − α1): no flutter for any μ.
    let s = run_json(&[
        "--preset",
        "mode-coupling",
        "--set",
        "mc_k2_n_m=1e6",
        "--set",
        "mc_alpha2_deg=150",
    ]);
    assert!(
        s["mode_coupling"]["mu_critical_undamped"].is_null(),
        "{}",
        s["mode_coupling"]
    );
    // The block model has no mode-coupling section.
    assert!(run_json(&[])["mode_coupling"].is_null());
}

#[test]
fn suite_refuses_what_it_does_not_take() {
    let (code, _, err) = brakevib(&["suite", "--repeat", "0"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--repeat"), "{err}");
    let (code, _, err) = brakevib(&["suite", "--preset", "paper-cast-iron"]);
    assert_eq!(code, 2);
    assert!(err.contains("only --repeat"), "{err}");
}

#[test]
fn compensator_model_solid_gives_the_solids_modes_and_report() {
    let (code, out, err) = brakevib(&[
        "run",
        "--preset",
        "paper-cast-iron",
        "--set",
        "compensator_model=solid",
        "--set",
        "solid_mesh_mm=3",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let c = &v["compensator"];
    assert_eq!(c["model"], "solid");
    let solid = &c["solid"];
    assert!(solid["dof"].as_u64().unwrap() > 10_000, "{solid}");
    // One Sturm count per problem (n = 0 axial-radial, torsion, n = 1, n = 2), each
    // equal to the modes found: none below 6 kHz is missing.
    let problems = solid["problems"].as_array().unwrap();
    assert_eq!(problems.len(), 4);
    assert!(problems.iter().all(|p| p["sturm_count"] == p["found"]));
    // The 30 × 290 mm rod's first bending mode: the 3-D solid's 251.4 Hz within 0.5 %.
    let f1 = v["modes"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["kind"] == "bending")
        .unwrap()["frequency_hz"]
        .as_f64()
        .unwrap();
    assert!((f1 / 251.4 - 1.0).abs() < 0.005, "{f1}");
    // Beam vs solid for bending, torsion and axial; the solid's bending is stiffer
    // than nothing and within 1 % of Timoshenko for this slender rod.
    let cmp = solid["comparison"].as_array().unwrap();
    assert_eq!(cmp.len(), 3);
    let bend = cmp.iter().find(|k| k["kind"] == "bending").unwrap();
    assert!(bend["difference_percent"].as_f64().unwrap().abs() < 1.0);
    assert!(v["notes"]
        .as_array()
        .unwrap()
        .iter()
        .any(|n| n["id"] == "solid-vs-beam" && n["text"].as_str().unwrap().contains("Sturm")));
    // The beam (default) says model: "beam" and has no solid report.
    let (code, out, _) = brakevib(&["run", "--preset", "paper-cast-iron", "--json"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["compensator"]["model"], "beam");
    assert!(v["compensator"].get("solid").is_none());
}

#[test]
fn the_solid_refuses_what_it_cannot_model_naming_the_key() {
    for (set, key) in [
        ("mount=rod-tip", "mount"),
        ("boundary=pinned-pinned", "boundary"),
        (
            "compensator_axial_force_kn=10",
            "compensator_axial_force_kn",
        ),
    ] {
        let (code, _, err) = brakevib(&[
            "run",
            "--set",
            "compensator_model=solid",
            "--set",
            set,
            "--json",
        ]);
        assert_ne!(code, 0, "{set}");
        assert!(
            err.contains(key) && err.contains("compensator_model = beam"),
            "{set}: {err}"
        );
    }
    // Out of the key's range, and a mesh too fine for one run.
    let (code, _, err) = brakevib(&["run", "--set", "solid_mesh_mm=0.1"]);
    assert_ne!(code, 0);
    assert!(err.contains("solid_mesh_mm") && err.contains("mm"), "{err}");
    let (code, _, err) = brakevib(&[
        "run",
        "--set",
        "compensator_model=solid",
        "--set",
        "solid_mesh_mm=0.5",
    ]);
    assert_ne!(code, 0);
    assert!(err.contains("solid_mesh_mm"), "{err}");
}
