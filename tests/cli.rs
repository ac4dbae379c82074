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
    assert!(v.pointer("/response/stick_time_s").is_some());
    let note = v["notes"]
        .as_array()
        .unwrap()
        .iter()
        .find(|n| n["id"] == "resonance")
        .unwrap()["text"]
        .as_str()
        .unwrap()
        .to_owned();
    assert!(
        note.contains("216.5 Hz") && note.contains("+4.1 %"),
        "{note}"
    );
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
        Some("t_s,y_m,ydot_m_s,v_wheel_m_s,v_rel_m_s,mu,friction_n")
    );
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 2832);
    let last: Vec<f64> = rows[2831].split(',').map(|x| x.parse().unwrap()).collect();
    assert_eq!(last.len(), 7);
    assert!((last[0] - 2.831).abs() < 1e-12);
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
    ] {
        assert!(out.lines().any(|l| l.starts_with(k)), "keys lacks {k}");
    }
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
