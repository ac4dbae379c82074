//! Property tests over the whole scenario space, extremes included: every run ends
//! with finite results or a typed error that names the cause, never a panic, and the
//! solver never takes more steps than its budget. About 14 500 cases in all (counts
//! per test below), inside the normal `cargo test`.
#![cfg(not(target_arch = "wasm32"))]

use physics::contact::BlockColumn;
use proptest::prelude::*;
use study::scenario::{KeySpec, Kind, Scale, Scenario, KEYS};

mod common;
use common::invariants;

/// A value for `spec`: either bound, the default, or anywhere in between (log-uniform
/// where the key table's slider is logarithmic), as text the CLI and URL parser accept.
fn value_for(spec: &'static KeySpec, pick: u8, u: f64) -> String {
    let d = Scenario::default();
    match spec.kind {
        Kind::Real {
            min,
            max,
            open_min,
            open_max,
            auto,
            ..
        } => {
            let lo = if open_min {
                if min == 0.0 {
                    1e-9_f64.max(max * 1e-12)
                } else {
                    min * (1.0 + 1e-12)
                }
            } else {
                min
            };
            let hi = if open_max { max * (1.0 - 1e-12) } else { max };
            match pick % 6 {
                0 => study::scenario::fmt_num(lo),
                1 => study::scenario::fmt_num(hi),
                2 => spec.get_text(&d),
                3 if auto => "auto".into(),
                _ => {
                    // Log-uniform where the key table gives the key a log scale.
                    let v = if spec.slider.scale == Scale::Log && lo > 0.0 {
                        (lo.ln() + u * (hi.ln() - lo.ln())).exp()
                    } else {
                        lo + u * (hi - lo)
                    };
                    study::scenario::fmt_num(v.clamp(lo, hi))
                }
            }
        }
        Kind::Count { min, max } => match pick % 4 {
            0 => min.to_string(),
            1 => max.to_string(),
            2 => spec.get_text(&d),
            _ => ((f64::from(min) + u * f64::from(max - min)).round() as u32).to_string(),
        },
        Kind::Choice(names) => names[pick as usize % names.len()].to_owned(),
        // A measured μ table: the default, three points, rising, scattered (rises and
        // falls), a thousand points, one far above the run's speeds.
        Kind::Text { .. } if spec.key == "mu_table" => match pick % 6 {
            0 => spec.get_text(&d),
            1 => "0:0.4,20:0.3,200:0.2".into(),
            2 => "0:0.1,5:0.2,30:0.35,120:0.5".into(),
            3 => "0:0.31,2:0.36,3:0.3,7:0.34,9:0.28,15:0.3,40:0.22,41:0.25".into(),
            4 => (0..1000)
                .map(|k| {
                    format!(
                        "{}:{}",
                        0.2 * k as f64,
                        0.2 + 0.2 * (-0.02 * k as f64).exp()
                    )
                })
                .collect::<Vec<_>>()
                .join(","),
            _ => "300:0.3,350:0.25,400:0.2".into(),
        },
        // Text keys (the compensator's profile): empty, stepped, threaded, extremes.
        Kind::Text { .. } => [
            "",
            "30x120,24x170t3",
            "40x50,20x200,40x50",
            "1x1",
            "200x3000",
            "24x290t3",
        ][pick as usize % 6]
            .to_owned(),
    }
}

/// Keys whose extremes make a single run long (sample count, step budget, mesh size)
/// are kept to sizes a test suite can afford; their own extremes are tested below.
fn affordable(s: &mut Scenario) {
    s.max_steps = s.max_steps.min(30_000);
    // Above rtol 10⁻³ (the slider's end; the key allows 0.1) the invariants' slack of
    // 10 (atol + rtol |ẏ|) no longer bounds DOPRI5's samples: at rtol 10⁻² with 644 kN
    // on the block, or at 0.05 on a 1 ng block ringing at 4 MHz, v_rel lies past zero by
    // more than that between events — found by this test's random cases, on the code
    // before the exact step too. The chain reports such a record unsound and rests no
    // verdict on it. Open: the driver should tighten or refuse such a tolerance.
    s.rtol = s.rtol.min(1e-3);
    s.elements = s.elements.min(120);
    // The solid's cost grows as h⁻³; its fine meshes are refused above a cap anyway
    // (a typed error), and the 2 mm end of the slider is tested in tests/cli.rs.
    s.solid_mesh_mm = s.solid_mesh_mm.max(5.0);
    if let Some(t) = s.duration_s {
        s.sample_rate_hz = s.sample_rate_hz.min(60_000.0 / t.max(1e-3));
    } else {
        s.sample_rate_hz = s.sample_rate_hz.min(2_000.0);
    }
}

/// Whole paths (array indices as `*`) whose value may be null by design: options that
/// are absent (no stick, no analysed peak, no ring-down, …) or scenario keys at `auto`.
/// Any other null is a NaN or ±∞ that serde_json wrote as null.
const NULLABLE: &[&str] = &[
    "/response/stick_time_s",
    "/response/peak_hz",
    "/response/stiff_since_s",
    "/response/stiff_switch_s",
    "/response/exact_switch_s",
    "/response/ring_down",
    "/response/ring_down/decay_time_s",
    "/response/ring_down/decay_time_model_s",
    "/response/stable_step_s",
    "/response/first_stick_s",
    "/response/wheel_stop_s",
    "/response/wheel_speed_at_first_stick_m_s",
    "/stability",
    "/spectrogram",
    "/lugre",
    "/mode_coupling",
    "/mode_coupling/mu_critical_undamped",
    "/mode_coupling/mu_critical",
    "/mode_coupling/measured_growth_rate_1_s",
    "/mode_coupling/contact_lost_s",
    "/mode_coupling/first_stick_s",
    // Null where the time run failed (its error is in response_error).
    "/mode_coupling/stick_count",
    "/mode_coupling/stick_fraction",
    "/mode_coupling/separated_fraction",
    "/mode_coupling/response_error",
    "/convergence/*/f2_hz",
    "/compensator/euler_buckling_load_kn",
    "/compensator/buckling_safety_factor",
    "/compensator/coupled_mode",
    "/compensator/variants/*/f1_hz",
    "/compensator/variants/*/f2_hz",
    "/compensator/solid/comparison/*/beam_hz",
    "/compensator/solid/comparison/*/solid_hz",
    "/compensator/solid/comparison/*/difference_percent",
    "/compensator/solid/convergence/*/bending_hz",
    "/compensator/solid/convergence/*/torsion_hz",
    "/compensator/solid/convergence/*/axial_hz",
    "/scenario/compensator_segments/*/thread_pitch_mm",
    "/scenario/deceleration_m_s2",
    "/scenario/duration_s",
    "/scenario/normal_force_kn",
    "/scenario/spectrogram_window_s",
];

fn all_finite(v: &serde_json::Value, path: &str, bad: &mut Vec<String>) {
    match v {
        serde_json::Value::Null => {
            let shape: Vec<&str> = path
                .split('/')
                .map(|p| if p.parse::<usize>().is_ok() { "*" } else { p })
                .collect();
            if !NULLABLE.contains(&shape.join("/").as_str()) {
                bad.push(path.to_owned());
            }
        }
        serde_json::Value::Array(a) => a
            .iter()
            .enumerate()
            .for_each(|(i, x)| all_finite(x, &format!("{path}/{i}"), bad)),
        serde_json::Value::Object(o) => o
            .iter()
            .for_each(|(k, x)| all_finite(x, &format!("{path}/{k}"), bad)),
        _ => {}
    }
}

/// Scalar readings (outside arrays) that are −0: serde writes them as `-0.0`, the
/// notes as "-0.00".
fn negative_zeros(v: &serde_json::Value, path: &str, out: &mut Vec<String>) {
    match v {
        serde_json::Value::Number(n)
            if n.as_f64().is_some_and(|x| x == 0.0 && x.is_sign_negative()) =>
        {
            out.push(path.to_owned());
        }
        serde_json::Value::Object(o) => o
            .iter()
            .for_each(|(k, x)| negative_zeros(x, &format!("{path}/{k}"), out)),
        _ => {}
    }
}

#[test]
fn no_preset_reports_a_negative_zero() {
    for p in study::scenario::PRESETS {
        let s = Scenario::preset(p.name).unwrap();
        let r = study::run(&s).unwrap();
        let v = serde_json::to_value(&r).unwrap();
        let mut bad = Vec::new();
        negative_zeros(&v, "", &mut bad);
        assert!(bad.is_empty(), "{}: {bad:?}", p.name);
        let notes = serde_json::to_string(&v["notes"]).unwrap();
        assert!(
            !notes.contains("-0.00 ") && !notes.contains("-0.000 "),
            "{}",
            p.name
        );
    }
}

#[test]
fn the_null_whitelist_matches_whole_paths_only() {
    let v = serde_json::json!({
        "response": {"peak_hz": null, "raw_peak_hz": null, "duration_s": null},
        "scenario": {"duration_s": null},
        "convergence": [{"f2_hz": null, "f1_hz": null}],
    });
    let mut bad = Vec::new();
    all_finite(&v, "", &mut bad);
    bad.sort();
    assert_eq!(
        bad,
        [
            "/convergence/0/f1_hz",
            "/response/duration_s",
            "/response/raw_peak_hz"
        ]
    );
}

/// The resonance table against its definition, written out here: one row for every
/// excitation and every mode (but, with the block at the rod's tip, the first bending
/// mode, which is the block's own vibration); r = f_exc/f_mode, margin = (r − 1)·100 %, amplification
/// 1/√((1 − r²)² + (2 ζ_c r)²) (capped at 10⁶); a tangential force drives bending modes
/// only, a normal one axial modes only; resonant within the margin, near it within twice
/// it, clear beyond; and no raw peak of round-off among the excitations.
fn resonance_table_holds(s: &Scenario, r: &study::Results) -> Result<(), String> {
    use physics::modal::ModeKind;
    use physics::resonance::{Force, Verdict};
    let ex = &r.excitations;
    let own = |m: &&physics::modal::Mode| {
        s.mount == study::scenario::Mount::RodTip && m.kind == ModeKind::Bending && m.order == 1
    };
    let checked = r.modes.iter().filter(|m| !own(m)).count();
    if r.resonance.len() != ex.len() * checked {
        return Err(format!(
            "{} rows for {} excitations × {} modes",
            r.resonance.len(),
            ex.len(),
            checked
        ));
    }
    if r.spectrum.raw_peak_round_off && ex.iter().any(|e| e.is_raw()) {
        return Err("a raw peak of round-off is an excitation".into());
    }
    let pairs: std::collections::BTreeSet<(usize, usize)> = r
        .resonance
        .iter()
        .map(|row| (row.excitation_index, row.mode_index))
        .collect();
    if pairs.len() != r.resonance.len() {
        return Err("a pair of an excitation and a mode appears twice".into());
    }
    let m = s.resonance_margin_percent;
    for row in &r.resonance {
        let (e, mode) = (&ex[row.excitation_index], &r.modes[row.mode_index - 1]);
        if own(&mode) {
            return Err(format!(
                "the block's own mode is checked against itself: {row:?}"
            ));
        }
        let ratio = e.frequency_hz / mode.frequency_hz;
        let d = ((1.0 - ratio * ratio).powi(2)
            + (2.0 * s.compensator_damping_ratio * ratio).powi(2))
        .sqrt();
        let amplification = (1.0 / d).min(1e6);
        let driven = match e.force {
            Force::Tangential => mode.kind == ModeKind::Bending,
            Force::Normal => mode.kind == ModeKind::Axial,
        };
        let margin = (ratio - 1.0) * 100.0;
        let verdict = if !driven {
            Verdict::NotDriven
        } else if margin.abs() <= m {
            Verdict::Resonant
        } else if margin.abs() <= 2.0 * m {
            Verdict::NearMargin
        } else {
            Verdict::Clear
        };
        let close = |a: f64, b: f64, tol: f64| (a - b).abs() <= tol * b.abs().max(1e-300);
        let edge = (margin.abs() - m).abs() < 1e-9 || (margin.abs() - 2.0 * m).abs() < 1e-9;
        if row.excitation_hz != e.frequency_hz
            || row.mode_hz != mode.frequency_hz
            || row.mode_kind != mode.kind
            || !close(row.ratio, ratio, 1e-12)
            || (row.margin_percent - margin).abs() > 1e-9
            || !close(row.amplification, amplification, 1e-9)
            || (row.verdict != verdict && !edge)
        {
            return Err(format!(
                "{row:?} against r = {ratio}, margin {margin} %, amplification {amplification}, {verdict:?}"
            ));
        }
    }
    Ok(())
}

fn check_run(s: &Scenario) -> Result<(), TestCaseError> {
    match study::run(s) {
        Ok(r) => {
            // serde_json writes NaN and ±∞ as null: a null in a number field is a bug.
            let v = serde_json::to_value(&r).map_err(|e| TestCaseError::fail(e.to_string()))?;
            let mut bad = Vec::new();
            all_finite(&v, "", &mut bad);
            prop_assert!(
                bad.is_empty(),
                "non-finite output at {bad:?} for {}",
                s.to_query()
            );
            let series = &r.series;
            for col in [
                series.col(BlockColumn::Time),
                series.col(BlockColumn::Y),
                series.col(BlockColumn::Ydot),
                series.col(BlockColumn::VWheel),
                series.col(BlockColumn::VRel),
                series.col(BlockColumn::Mu),
                series.col(BlockColumn::Friction),
            ] {
                prop_assert!(col.iter().all(|x| x.is_finite()));
                prop_assert_eq!(col.len(), series.len());
            }
            let rs = &r.response;
            prop_assert!(
                rs.steps_accepted + rs.steps_rejected <= s.max_steps,
                "budget exceeded"
            );
            // The contact's invariants in every sample: friction opposes the slide, a
            // stick carries at most μ_s N, no friction out of contact.
            let at_wheel = |n_kn: f64| {
                let curve = study::inputs::friction_curve(s, n_kn);
                move |v: f64| curve.mu(v)
            };
            let block_law = at_wheel(rs.normal_force_kn);
            let wheel_speed = s.friction_speed == study::scenario::FrictionSpeed::Wheel;
            let block = invariants::Contact {
                mu_static: s.mu_static_ratio * r.friction.mu_standstill,
                kinetic_at_wheel: wheel_speed.then_some(&block_law as &dyn Fn(f64) -> f64),
                normal_force_n: rs.normal_force_kn * 1000.0,
                stiffness_n_m: r.compensator.block_model.stiffness_n_m,
                rtol: s.rtol,
                atol: s.atol,
                velocity: "ydot_m_s",
                displacement: "y_m",
            };
            if s.material == study::scenario::Material::LuGre {
                // LuGre's force may oppose the slide while the bristles relax (frictional
                // lag), and it has no discrete stick: its invariant is the bristles'
                // bound |z| ≤ g_max/σ₀ in every sample.
                let l = study::inputs::lugre(s);
                let bound = l.g_max() / l.sigma0_1_m;
                let z = series.get(BlockColumn::Bristle).unwrap_or(&[]);
                prop_assert_eq!(z.len(), series.len());
                // The bound with the noise of the integrated w = σ₀ z. Where RODAS4's
                // steps are far longer than the bristles' time (an overdamped block over
                // 100 s), its cubic Hermite dense output can overshoot the bound between steps
                // (0.3 % in a case this test found): the chain must then count every
                // such sample itself, and it calls the record unsound.
                let slack = bound * (1e-9 + 10.0 * s.rtol) + 10.0 * s.atol / l.sigma0_1_m;
                let beyond = z.iter().filter(|z| z.abs() > bound + slack).count();
                prop_assert_eq!(
                    beyond,
                    rs.invariant_violations,
                    "bristles beyond g_max/σ₀, counted by the chain, for {}",
                    s.to_query()
                );
            } else {
                if let Err(e) = invariants::check(series, &block) {
                    prop_assert!(false, "block: {} for {}", e, s.to_query());
                }
                // The forces' sizes, from the law written out independently and the
                // block the chain reports (its m and k: the mount's; c; the wheel's a).
                let law = common::block::Law::of(s, rs.normal_force_kn);
                let mu = |v: f64| law.mu(v);
                let (m, k) = (
                    r.compensator.block_model.mass_kg,
                    r.compensator.block_model.stiffness_n_m,
                );
                let (c, a) = (rs.damping_ns_m, rs.deceleration_m_s2);
                let braking = s.wheel_motion == study::scenario::WheelMode::Braking;
                let reaction = |_t: f64, v_w: f64, y: f64| {
                    let a_w = if braking && v_w > 0.0 { -a } else { 0.0 };
                    let terms = [m * a_w, c * v_w, k * y];
                    (terms.iter().sum(), terms.iter().map(|x| x.abs()).sum())
                };
                let forces = invariants::Forces {
                    mu: &mu,
                    at_relative: !wheel_speed,
                    reaction: Some(&reaction),
                };
                if let Err(e) = invariants::check_forces(series, &block, &forces) {
                    prop_assert!(false, "block: {} for {}", e, s.to_query());
                }
            }
            if let Some(resp) = r.mode_coupling.as_ref().and_then(|m| m.response.as_ref()) {
                // The coupled run takes μ at the preload and its own tolerances (the
                // slack only needs to be no tighter than the run's).
                let coupled_law = at_wheel(s.mc_preload_kn);
                let coupled = invariants::Contact {
                    mu_static: s.mu_static_ratio * coupled_law(0.0),
                    kinetic_at_wheel: wheel_speed.then_some(&coupled_law as &dyn Fn(f64) -> f64),
                    rtol: s.rtol.max(1e-8),
                    atol: s.atol.max(1e-13),
                    stiffness_n_m: s.mc_k1_n_m + s.mc_k2_n_m + s.mc_contact_stiffness_n_m,
                    velocity: "xdot_m_s",
                    displacement: "x_m",
                    ..block
                };
                if let Err(e) = invariants::check(&resp.run.series, &coupled) {
                    prop_assert!(false, "mode coupling: {} for {}", e, s.to_query());
                }
                if s.material != study::scenario::Material::LuGre {
                    let law = common::block::Law::of(s, s.mc_preload_kn);
                    let mu = |v: f64| law.mu(v);
                    let forces = invariants::Forces {
                        mu: &mu,
                        at_relative: !wheel_speed,
                        reaction: None,
                    };
                    if let Err(e) = invariants::check_forces(&resp.run.series, &coupled, &forces) {
                        prop_assert!(false, "mode coupling: {} for {}", e, s.to_query());
                    }
                }
            }
            if let Err(e) = resonance_table_holds(s, &r) {
                prop_assert!(false, "resonance: {} for {}", e, s.to_query());
            }
            prop_assert!(r
                .modes
                .windows(2)
                .all(|w| w[0].frequency_hz <= w[1].frequency_hz));
            prop_assert!(r.modes.iter().all(|m| m.frequency_hz > 0.0));
            // The page's plot code on the same results (SVG backend): every plot draws,
            // and every time plot also on a narrow window (a few samples wide).
            let t_end = view::figures::time_extent_s(&r);
            let a = 0.37 * t_end;
            let narrow =
                view::zoom::TimeWindow::new(a, a + (0.002 * t_end).max(view::zoom::MIN_WIDTH_S))
                    .ok();
            let styles = [
                view::kit::Style::default(),
                view::kit::Style {
                    time_window: narrow,
                    ..Default::default()
                },
            ];
            for (figure, st) in view::figures::Figure::ALL.into_iter().flat_map(|f| {
                let n = if f.has_time_axis() { 2 } else { 1 };
                styles.iter().take(n).map(move |st| (f, st))
            }) {
                let id = figure.id();
                let mut svg = String::new();
                {
                    use plotters::prelude::IntoDrawingArea;
                    let root = plotters::prelude::SVGBackend::with_string(&mut svg, (480, 240))
                        .into_drawing_area();
                    let drawn = figure.draw(&root, &r, st);
                    prop_assert!(drawn.is_ok(), "plot {id}: {drawn:?} for {}", s.to_query());
                }
                prop_assert!(
                    svg.contains("<svg") && !svg.contains("NaN"),
                    "plot {id} for {}",
                    s.to_query()
                );
            }
            // The cost estimate exists for every scenario that runs.
            let est = study::Engine::default()
                .estimate(s)
                .map_err(|e| TestCaseError::fail(e.to_string()))?;
            prop_assert!(est.native_ms.is_finite() && est.native_ms > 0.0);
        }
        Err(e) => {
            let msg = e.to_string();
            prop_assert!(!msg.is_empty());
            // Every error carries the keys to change, as a field: real keys, named in
            // its message too.
            let keys = e.keys();
            prop_assert!(!keys.is_empty(), "error names no key: {msg}");
            for k in keys {
                prop_assert!(KEYS.iter().any(|s| s.key == k), "{k} is no key ({msg})");
                prop_assert!(msg.contains(k), "the message does not name {k}: {msg}");
            }
        }
    }
    Ok(())
}

fn scenario_strategy() -> impl Strategy<Value = Scenario> {
    let n = KEYS.len();
    (
        proptest::collection::vec(any::<u8>(), n),
        proptest::collection::vec(0.0..1.0f64, n),
        proptest::collection::vec(any::<bool>(), n),
    )
        .prop_map(|(picks, us, touch)| {
            let mut s = Scenario::default();
            for (i, spec) in KEYS.iter().enumerate() {
                // Each key is varied with probability ½, so defaults and extremes mix.
                if touch[i] {
                    let text = value_for(spec, picks[i], us[i]);
                    let _ = s.set(spec.key, &text);
                }
            }
            affordable(&mut s);
            s
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1500, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn any_scenario_solves_or_names_its_error(s in scenario_strategy()) {
        check_run(&s)?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 5000, failure_persistence: None, ..ProptestConfig::default() })]

    /// The URL query is a faithful image of the scenario.
    #[test]
    fn query_round_trips(s in scenario_strategy()) {
        match s.validate() {
            Ok(()) => {
                let back = Scenario::from_query(&s.to_query()).map_err(|e| TestCaseError::fail(e.to_string()))?;
                prop_assert_eq!(back, s);
            }
            // A combination of valid keys that does not go together (the block at the
            // tip of a rod without a free end): the link is refused with the same message.
            Err(e) => prop_assert_eq!(Scenario::from_query(&s.to_query()).unwrap_err(), e),
        }
    }

    /// Arbitrary text never panics the parser, and an accepted value reads back as given.
    #[test]
    fn parser_never_panics(key_i in 0usize..KEYS.len(), text in "\\PC{0,24}") {
        let mut s = Scenario::default();
        if s.set(KEYS[key_i].key, &text).is_ok() {
            prop_assert!(s.validate().is_ok());
        }
        let _ = Scenario::from_query(&text);
        let _ = Scenario::split_pair(&text);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 3000, failure_persistence: None, ..ProptestConfig::default() })]

    /// The brake and stopping stages against Eqs. (1)–(7) and the kinematics of a
    /// uniform stop, each written out here in one expression from the inputs.
    #[test]
    fn brake_and_stopping_follow_the_closed_forms(s in scenario_strategy()) {
        if s.validate().is_ok() {
            let b = physics::brake::compute(&study::inputs::brake(&s));
            let st = physics::stopping::compute(&study::inputs::stopping(&s), &b);
            let close = |a: f64, e: f64| (a - e).abs() <= 1e-12 * e.abs().max(1e-300);
            // F_b,actual = P·πD²/4 · r_L n_L · axles / N_b · η_c η_r  [N/mm²·mm² = N → kN].
            let fb = s.cylinder_pressure_mpa * std::f64::consts::PI * s.cylinder_diameter_mm.powi(2) / 4.0
                * s.leverage_ratio * f64::from(s.levers_per_axle) * f64::from(s.axles) / f64::from(s.blocks)
                * s.cylinder_efficiency * s.rigging_efficiency / 1000.0;
            prop_assert!(close(b.block_force_actual_kn, fb), "{} vs {fb}", b.block_force_actual_kn);
            // Table 4: a = η g, d = v₀²/(2a), t = v₀/a; brake force: a = N_b μ F_b / m.
            let v0 = s.initial_speed_kmh / 3.6;
            let a = s.braking_efficiency * 9.81;
            prop_assert!(close(st.deceleration_m_s2, a));
            prop_assert!(close(st.stopping_distance_m, v0 * v0 / (2.0 * a)));
            prop_assert!(close(st.braking_time_s, v0 / a));
            let a_bf = f64::from(s.blocks) * s.mu_design * fb * 1000.0 / s.vehicle_mass_kg;
            prop_assert!((st.deceleration_from_brake_force_m_s2 / a_bf - 1.0).abs() <= 1e-12);
            prop_assert!((st.brake_force.stopping_distance_m - v0 * v0 / (2.0 * a_bf)).abs() <= 1e-9 * (1.0 + v0 * v0 / a_bf));
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 40, failure_persistence: None, ..ProptestConfig::default() })]

    /// Meshes from one element to thousands, every support and theory.
    #[test]
    fn modal_from_one_to_thousands_of_elements(elements in prop_oneof![1u32..4, 4u32..200, 1000u32..5001], b in 0usize..4, eb in any::<bool>(), d in 1.0..500.0f64, l in 10.0..10_000.0f64) {
        use study::scenario::{BeamTheory, Boundary};
        let s = Scenario {
            elements,
            boundary: [Boundary::ClampedFree, Boundary::PinnedPinned, Boundary::ClampedPinned, Boundary::ClampedClamped][b],
            beam_theory: if eb { BeamTheory::EulerBernoulli } else { BeamTheory::Timoshenko },
            compensator_diameter_mm: d,
            compensator_length_mm: l,
            ..Scenario::default()
        };
        match physics::modal::modes(&study::inputs::modal(&s)) {
            Ok(m) => {
                prop_assert!(!m.is_empty());
                prop_assert!(m.iter().all(|x| x.frequency_hz.is_finite() && x.frequency_hz > 0.0));
                prop_assert!(m.windows(2).all(|w| w[0].frequency_hz <= w[1].frequency_hz));
            }
            Err(e) => prop_assert!(e.to_string().contains("element") || e.to_string().contains("converge"), "{e}"),
        }
    }
}

/// Cases the random seeds found, kept whatever seed runs: a Stribeck law read at v_rel
/// that rises from μ_S ≈ 0 to μ_C within 1 mm/s (refused at rtol 10⁻³, which cannot
/// resolve it; run at 10⁻⁵ on RODAS4), and the mode-coupling block with LuGre's steady
/// curve rising from 0.4 to 0.59 within 1 mm/s (DOPRI5 carried it past the tread).
#[test]
fn steep_rises_of_mu_found_by_random_seeds_keep_their_invariants() {
    let cases: [&[(&str, &str)]; 3] = [
        &[
            ("stiffness_n_m", "710.848099865355"),
            ("material", "stribeck"),
            ("friction_speed", "relative"),
            ("stribeck_mu_static", "1e-9"),
            ("stribeck_speed_m_s", "0.001"),
            ("rtol", "0.001"),
            ("max_steps", "30000"),
        ],
        &[
            ("stiffness_n_m", "710.848099865355"),
            ("material", "stribeck"),
            ("friction_speed", "relative"),
            ("stribeck_mu_static", "1e-9"),
            ("stribeck_speed_m_s", "0.001"),
            ("rtol", "1e-5"),
            ("max_steps", "30000"),
        ],
        &[
            ("model", "mode-coupling"),
            ("material", "lugre"),
            ("stribeck_mu_coulomb", "0.5909729095729261"),
            ("stribeck_mu_static", "0.4"),
            ("stribeck_speed_m_s", "0.001"),
            ("stribeck_exponent", "1"),
            ("max_steps", "30000"),
        ],
    ];
    for pairs in cases {
        let mut s = Scenario::default();
        s.apply_pairs(pairs.iter().copied()).unwrap();
        check_run(&s).unwrap();
    }
}

#[test]
fn extremes_that_the_random_cases_keep_small_still_end_cleanly() {
    // Extreme stiffness over a long record: the explicit method runs out of budget and
    // says what to change.
    let mut s = Scenario::default();
    s.set("stiffness_n_m", "1e10").unwrap();
    s.set("duration_s", "100").unwrap();
    s.set("sample_rate_hz", "1000").unwrap();
    s.set("max_steps", "20000").unwrap();
    s.set("integrator", "dopri5").unwrap();
    let e = study::run(&s).unwrap_err().to_string();
    assert!(
        e.contains("max_steps") && e.contains("stiffness_n_m"),
        "{e}"
    );
    // The exact step (auto's choice for a mount this stiff beside the sample rate)
    // takes fine steps only while the start-up rings, and solves it in the budget.
    s.set("integrator", "auto").unwrap();
    let r = study::run(&s).unwrap();
    // (DOPRI5 takes the stick after the wheel stops: y' = v_w = 0, a few long steps.)
    assert!(
        r.response.steps_accepted < 100,
        "{}",
        r.response.steps_accepted
    );
    assert!(
        r.response.exact_steps < 200_000,
        "{}",
        r.response.exact_steps
    );
    // A custom law that is singular at standstill (k5 → 0) is refused with what to change.
    let mut c = Scenario::default();
    c.apply_pairs([
        ("material", "custom"),
        ("mu_k5", "1e-9"),
        ("friction_speed", "relative"),
    ])
    .unwrap();
    let e = study::run(&c).unwrap_err().to_string();
    assert!(e.contains("mu_k5") && e.contains("(0, 2]"), "{e}");
    // The solid at the far ends of its keys: a fine mesh on the largest rod is refused
    // before it is built, a long thin rod has more modes below 6 kHz than a problem may
    // return; both name the keys to change.
    for pairs in [
        [
            ("compensator_diameter_mm", "500"),
            ("compensator_length_mm", "10000"),
            ("solid_mesh_mm", "0.5"),
        ],
        [
            ("compensator_diameter_mm", "1"),
            ("compensator_length_mm", "10000"),
            ("solid_mesh_mm", "5"),
        ],
    ] {
        let mut t = Scenario::default();
        t.apply_pairs(pairs).unwrap();
        t.set("compensator_model", "solid").unwrap();
        let e = study::run(&t).unwrap_err().to_string();
        assert!(
            e.contains("solid_mesh_mm") && e.contains("compensator_model"),
            "{e}"
        );
    }
    // Too many samples.
    s.set("sample_rate_hz", "1e6").unwrap();
    assert!(s
        .validate()
        .unwrap_err()
        .to_string()
        .contains("sample_rate_hz"));
    // Zero damping, zero initial speed, duration far beyond the stop.
    let mut z = Scenario::default();
    z.set("damping_ratio", "0").unwrap();
    assert!(study::run(&z).is_ok());
    z.set("initial_speed_kmh", "0").unwrap();
    // Stick–slip: a wheel at rest holds the block at rest for the whole record.
    let r = study::run(&z).unwrap();
    assert_eq!(r.response.stick_count, 1);
    assert!((r.response.stick_total_s - r.response.end_time_s).abs() < 1e-12);
    // The paper's stop-at-stick model has no record to analyse.
    z.set("contact", "stop-at-stick").unwrap();
    let e = study::run(&z).unwrap_err().to_string();
    assert!(e.contains("record") || e.contains("samples"), "{e}");
    let mut far = Scenario::default();
    far.set("duration_s", "30").unwrap();
    let r = study::run(&far).unwrap();
    assert!(r.response.sticks && r.response.stick_time_s.unwrap() <= 11.11 / 3.92 + 1e-9);
}
