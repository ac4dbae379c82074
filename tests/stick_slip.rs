//! The stick–slip friction oscillator on the model driver, against closed forms.
#![allow(clippy::unwrap_used)] // test code

use numerics::events::simulate;
use numerics::events::PhaseCode;
use physics::block::oscillator::{Contact, FrictionCurve, FrictionOscillator, WheelMotion};
use physics::block::{self, Block};
use physics::contact::{BlockColumn, Phase};
use physics::friction::{FrictionLaw, SpeedLaw};

type Run = numerics::events::Run<Phase, BlockColumn>;
use numerics::ode::Options;
use study::scenario::{FrictionSpeed, Scenario, CAST_IRON_K};

const SLIP_POS: Phase = Phase::Slip { direction: 1 };
const SLIP_NEG: Phase = Phase::Slip { direction: -1 };

fn tight() -> Options {
    Options {
        rtol: 1e-12,
        atol: 1e-15,
        max_steps: 2_000_000,
        ..Options::default()
    }
}

/// Block of mass `m` [kg], stiffness `k` [N/m], damping `c` [N·s/m], normal force `n`
/// [N] on a belt at `v_b` [m/s].
#[allow(clippy::too_many_arguments)]
fn belt(
    m: f64,
    k: f64,
    c: f64,
    n: f64,
    friction: FrictionCurve,
    speed: FrictionSpeed,
    v_b: f64,
    static_ratio: f64,
) -> FrictionOscillator {
    FrictionOscillator {
        block: Block {
            mass_kg: m,
            damping_ns_m: c,
            stiffness_n_m: k,
            normal_force_n: n,
            friction,
            speed,
            wheel: WheelMotion::Constant { v_m_s: v_b },
        },
        contact: Contact::StickSlip { static_ratio },
        y0_m: 0.0,
        z0_m: 0.0,
        ydot0_m_s: 0.0,
        mark_turning_points: false,
        track_energy: false,
        velocity_only: false,
    }
}

fn kinds(run: &Run) -> Vec<Phase> {
    run.phases.iter().map(|p| p.kind).collect()
}

// ------------------------------------------------------------ Popp & Stelter limit cycle

/// Mass on a belt, Coulomb friction μ_S > μ_K, c = 0 (Popp & Stelter 1990).
///
/// Derivation (x positive in the belt's direction, v_rel = v_b − ẏ, F = +μ_K N in slip
/// with v_rel > 0): let y_K = μ_K N/k, Δ = (μ_S − μ_K) N/k, ω = √(k/m).
/// * Stick: ẏ = v_b, the contact carries R = k y (no damping, ÿ = 0); it breaks when
///   R = μ_S N, i.e. at y = y_K + Δ.
/// * Slip from (y, ẏ) = (y_K + Δ, v_b), τ = t − t_break:
///   y − y_K = Δ cos ωτ + (v_b/ω) sin ωτ, ẏ = v_b cos ωτ − Δω sin ωτ.
///   Right after the break ÿ = −kΔ/m < 0, so v_rel grows: slip with v_rel > 0 holds.
///   Peak: y_max = y_K + √(Δ² + (v_b/ω)²) (reached in slip, where ẏ = 0).
///   Slip ends when ẏ = v_b again: with V = √(v_b² + Δ²ω²), cos φ = v_b/V,
///   ẏ = V cos(ωτ + φ) = V cos φ ⇒ ωτ = 2π − 2φ, φ = atan(ωΔ/v_b); since
///   atan x + atan(1/x) = π/2: ωτ = π + 2 atan(v_b/(ωΔ)).
///   There y − y_K = −Δ (the circle about y_K meets ẏ = v_b at ±Δ), R = k y =
///   (2μ_K − μ_S) N, and |R| ≤ μ_S N ⇔ μ_K ≥ 0: the block sticks.
/// * Stick again from y_K − Δ to y_K + Δ at speed v_b: t_stick = 2Δ/v_b.
///   Period T = t_stick + t_slip.
fn popp_stelter(m: f64, k: f64, n: f64, mu_k: f64, mu_s: f64, v_b: f64) {
    let mut model = belt(
        m,
        k,
        0.0,
        n,
        FrictionCurve::Constant { mu: mu_k },
        FrictionSpeed::Relative,
        v_b,
        mu_s / mu_k,
    );
    // Start stuck at y = 0 (R = 0): the limit cycle from the first break on.
    model.ydot0_m_s = v_b;
    model.mark_turning_points = true;
    let w = (k / m).sqrt();
    let delta = (mu_s - mu_k) * n / k;
    let t_stick = 2.0 * delta / v_b;
    let t_slip = (std::f64::consts::PI + 2.0 * (v_b / (w * delta)).atan()) / w;
    let period = t_stick + t_slip;
    let peak = mu_k * n / k + (delta * delta + (v_b / w).powi(2)).sqrt();
    let opts = Options {
        rtol: 1e-11,
        atol: 1e-14 * peak.max(v_b),
        max_steps: 1_000_000,
        ..Options::default()
    };
    let run = simulate(&model, 6.5 * period, 10.0 / period, &opts).unwrap();
    assert_eq!(run.phases[0].kind, Phase::Stick);
    // Alternating stick and slip, one stick per cycle.
    for (i, p) in run.phases.iter().enumerate() {
        let want = if i % 2 == 0 { Phase::Stick } else { SLIP_POS };
        assert_eq!(p.kind, want, "phase {i}: {:?}", run.phases);
    }
    assert!(run.phases.len() >= 12, "{} phases", run.phases.len());
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    let (mut worst_stick, mut worst_slip, mut worst_period, mut worst_peak) =
        (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    // Complete intervals only: skip the first stick (it starts at y = 0) and the last.
    for i in 1..run.phases.len() - 1 {
        let p = run.phases[i];
        match p.kind {
            Phase::Stick => worst_stick = worst_stick.max(rel(p.duration_s(), t_stick)),
            _ => worst_slip = worst_slip.max(rel(p.duration_s(), t_slip)),
        }
        if i >= 4 && p.kind == Phase::Stick {
            let per = p.start_s - run.phases[i - 2].start_s;
            worst_period = worst_period.max(rel(per, period));
        }
    }
    let peaks: Vec<f64> = run
        .events
        .iter()
        .filter(|e| e.name == "y_max")
        .map(|e| e.state[0])
        .collect();
    assert!(peaks.len() >= 5, "{} peaks", peaks.len());
    for &p in &peaks {
        worst_peak = worst_peak.max(rel(p, peak));
    }
    eprintln!(
        "Popp–Stelter m={m} k={k} N={n} μK={mu_k} μS={mu_s} v_b={v_b}: rel. errors stick {worst_stick:.2e}, slip {worst_slip:.2e}, period {worst_period:.2e}, peak {worst_peak:.2e}; {} steps",
        run.stats.accepted
    );
    for (what, e) in [
        ("stick time", worst_stick),
        ("slip time", worst_slip),
        ("period", worst_period),
        ("peak", worst_peak),
    ] {
        assert!(e < 1e-6, "{what}: relative error {e:e}");
    }
    // The sampled phase column agrees with the intervals.
    let t = run.series.get(BlockColumn::Time).unwrap();
    let ph = run.series.get(BlockColumn::Phase).unwrap();
    for (ti, pi) in t.iter().zip(ph) {
        let p = run
            .phases
            .iter()
            .find(|p| p.start_s < *ti && *ti < p.end_s)
            .map(|p| p.kind.code());
        if let Some(code) = p {
            assert_eq!(code, *pi, "phase column at t = {ti}");
        }
    }
}

#[test]
fn popp_stelter_limit_cycle_unit_oscillator() {
    popp_stelter(1.0, 100.0, 10.0, 0.3, 0.5, 0.1);
}

#[test]
fn popp_stelter_limit_cycle_brake_like_block() {
    popp_stelter(2.5, 4.0e4, 500.0, 0.25, 0.4, 0.7);
}

#[test]
fn popp_stelter_limit_cycle_slow_belt_large_ratio() {
    popp_stelter(0.3, 2.0e3, 40.0, 0.1, 0.45, 0.02);
}

// ------------------------------------------------------------ negative-slope growth

/// Steady sliding at y* = μ(v_b) N / k on a constant belt, μ at v_rel. Linearised,
/// F ≈ μ(v_b) N − N μ'(v_b) ẏ, so m ÿ + (c + N μ') ẏ + k (y − y*) = 0 and the
/// envelope grows as e^{σt}, σ = (N |μ'| − c)/(2m) when μ' < 0.
fn growth(model: FrictionOscillator, v_b: f64, duration_s: f64) -> (f64, f64) {
    let n = model.block.normal_force_n;
    let slope = model.block.friction.dmu_dv(v_b);
    assert!(slope < 0.0);
    let sigma = (n * slope.abs() - model.block.damping_ns_m) / (2.0 * model.block.mass_kg);
    let y_star = model.block.friction.mu(v_b) * n / model.block.stiffness_n_m;
    let mut m = model;
    m.y0_m = y_star;
    m.ydot0_m_s = 1e-5 * v_b;
    m.mark_turning_points = true;
    let run = simulate(&m, duration_s, 1000.0, &tight()).unwrap();
    assert_eq!(kinds(&run), vec![SLIP_POS], "stays in slip");
    let pts: Vec<(f64, f64)> = run
        .events
        .iter()
        .filter(|e| e.name == "y_max")
        .map(|e| (e.t_s, (e.state[0] - y_star).ln()))
        .collect();
    assert!(pts.len() >= 10, "{} peaks", pts.len());
    // Least-squares slope of ln(peak amplitude) against the peak times.
    let k = pts.len() as f64;
    let (st, sl) = pts.iter().fold((0.0, 0.0), |a, p| (a.0 + p.0, a.1 + p.1));
    let (mt, ml) = (st / k, sl / k);
    let (num, den) = pts.iter().fold((0.0, 0.0), |a, p| {
        (a.0 + (p.0 - mt) * (p.1 - ml), a.1 + (p.0 - mt).powi(2))
    });
    let measured = num / den;
    // Still small at the end: below 2 % of the belt speed.
    let ydot = run.series.get(BlockColumn::Ydot).unwrap();
    let amp = ydot.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    assert!(amp < 0.02 * v_b, "amplitude {amp} m/s is not small");
    (measured, sigma)
}

#[test]
fn negative_slope_stribeck_grows_at_the_linear_rate() {
    let f = FrictionCurve::Stribeck {
        mu_coulomb: 0.3,
        mu_static: 0.4,
        stribeck_speed_m_s: 0.5,
        exponent: 1.0,
        viscous_s_m: 0.0,
    };
    let model = belt(
        1.0,
        1.0e4,
        60.0,
        1000.0,
        f,
        FrictionSpeed::Relative,
        0.5,
        1.0,
    );
    let (measured, sigma) = growth(model, 0.5, 1.0);
    let err = (measured - sigma).abs() / sigma;
    eprintln!(
        "Stribeck growth: σ = {sigma:.6} /s, measured {measured:.6} /s, rel. error {err:.2e}"
    );
    assert!(err < 0.01, "σ = {sigma}, measured {measured}");
}

#[test]
fn negative_slope_karwatzki_grows_at_the_linear_rate() {
    // Cast iron at 9.5147 kN, μ at v_rel, belt at 5 m/s (18 km/h).
    let law = FrictionLaw::Karwatzki { k: CAST_IRON_K }.at_force(9.5147);
    let f = FrictionCurve::Karwatzki(law);
    let (n, m) = (9514.7, 1.3177);
    let negative = n * f.dmu_dv(5.0).abs();
    let c = negative - 2.0 * m * 12.0; // σ = 12 /s
    let model = belt(m, 6.604e5, c, n, f, FrictionSpeed::Relative, 5.0, 1.0);
    let (measured, sigma) = growth(model, 5.0, 0.4);
    let err = (measured - sigma).abs() / sigma;
    eprintln!(
        "Karwatzki growth: σ = {sigma:.6} /s, measured {measured:.6} /s, rel. error {err:.2e}"
    );
    assert!(err < 0.01, "σ = {sigma}, measured {measured}");
}

#[test]
fn stribeck_slope_is_the_derivative_of_mu() {
    let f = FrictionCurve::Stribeck {
        mu_coulomb: 0.3,
        mu_static: 0.45,
        stribeck_speed_m_s: 0.2,
        exponent: 2.0,
        viscous_s_m: 0.01,
    };
    for v in [0.05, 0.2, 0.7, 3.0] {
        let h = 1e-6;
        let fd = (f.mu(v + h) - f.mu(v - h)) / (2.0 * h);
        assert!(
            (fd - f.dmu_dv(v)).abs() < 1e-8,
            "v = {v}: {fd} vs {}",
            f.dmu_dv(v)
        );
    }
    assert!((f.mu(0.0) - 0.45).abs() < 1e-15);
}

// ------------------------------------------------------------ energy balance

/// W_f(t) = Δ(½ m ẏ² + ½ k y²) + E_c(t) at every sample, with W_f and E_c integrated by
/// the solver as extra states (so the balance holds to its tolerance: with rtol 1e-11
/// the residual is required below 1e-8 of the largest energy term).
fn energy_balance(model: FrictionOscillator, duration_s: f64) {
    let mut m = model;
    m.track_energy = true;
    let opts = Options {
        rtol: 1e-11,
        atol: 1e-14,
        max_steps: 2_000_000,
        ..Options::default()
    };
    let run = simulate(&m, duration_s, 2000.0, &opts).unwrap();
    let ks = kinds(&run);
    assert!(
        ks.contains(&Phase::Stick) && ks.contains(&SLIP_POS),
        "{ks:?}"
    );
    let col = |c: BlockColumn| run.series.get(c).unwrap();
    let (y, v, w, e) = (
        col(BlockColumn::Y),
        col(BlockColumn::Ydot),
        col(BlockColumn::WorkFriction),
        col(BlockColumn::Dissipated),
    );
    let energy =
        |i: usize| 0.5 * m.block.mass_kg * v[i] * v[i] + 0.5 * m.block.stiffness_n_m * y[i] * y[i];
    let e0 = energy(0);
    let mut scale = 0.0f64;
    let mut worst = 0.0f64;
    for i in 0..y.len() {
        let r = w[i] - (energy(i) - e0) - e[i];
        scale = scale.max(w[i].abs()).max(e[i]).max(energy(i));
        worst = worst.max(r.abs());
    }
    eprintln!(
        "energy: residual {worst:.2e} J of scale {scale:.3e} J ({:.2e}); {} phases",
        worst / scale,
        run.phases.len()
    );
    assert!(
        worst < 1e-8 * scale,
        "residual {worst:e} J, scale {scale:e} J"
    );
}

#[test]
fn energy_balance_braking_wheel_with_damping() {
    // Stick while the wheel decelerates (R = m dv_w/dt + c v_w + k y), the wheel stop
    // at 3 s, then settling.
    let mut m = belt(
        1.0,
        100.0,
        0.5,
        10.0,
        FrictionCurve::Constant { mu: 0.3 },
        FrictionSpeed::Relative,
        0.3,
        1.6,
    );
    m.block.wheel = WheelMotion::Braking {
        v0_m_s: 0.3,
        deceleration_m_s2: 0.1,
    };
    energy_balance(m, 5.0);
}

#[test]
fn energy_balance_stribeck_at_the_relative_speed() {
    let f = FrictionCurve::Stribeck {
        mu_coulomb: 0.3,
        mu_static: 0.5,
        stribeck_speed_m_s: 0.05,
        exponent: 1.0,
        viscous_s_m: 0.02,
    };
    let m = belt(1.0, 400.0, 1.0, 20.0, f, FrictionSpeed::Relative, 0.1, 1.0);
    energy_balance(m, 3.0);
}

// ------------------------------------------------------------ no chatter

#[test]
fn crossing_past_the_static_bound_reverses_slip_without_chatter() {
    // m = k = N = 1, μ = 0.5, μ_s = 0.6, belt 0.1 m/s, released from y = −3 m at rest.
    // Slip +: harmonic about y_K = 0.5 with amplitude A = 3.5; ẏ reaches v_b at
    // t₁ = asin(v_b/A)/ω with y ≈ −3 m, R = k y < −μ_s N: no stick, slip −.
    let mut m = belt(
        1.0,
        1.0,
        0.0,
        1.0,
        FrictionCurve::Constant { mu: 0.5 },
        FrictionSpeed::Relative,
        0.1,
        1.2,
    );
    m.y0_m = -3.0;
    let run = simulate(&m, 40.0, 100.0, &tight()).unwrap();
    let t1 = (0.1f64 / 3.5).asin();
    let first = &run.events[0];
    assert_eq!((first.from, first.to), (SLIP_POS, SLIP_NEG));
    assert!((first.t_s - t1).abs() < 1e-10, "{} vs {t1}", first.t_s);
    // Phase-plane circles: slip − about −0.5 (radius ≈ 2.5) → y ≈ 2 (R > μ_s N: slip +)
    // → y ≈ −1 (slip −) → y ≈ 0 (|R| ≤ μ_s N: stick), then the stick–slip cycle.
    let ks = kinds(&run);
    assert_eq!(
        &ks[..5],
        &[SLIP_POS, SLIP_NEG, SLIP_POS, SLIP_NEG, Phase::Stick]
    );
    for w in ks[4..].chunks(2) {
        assert_eq!(w[0], Phase::Stick, "{ks:?}");
        if w.len() == 2 {
            assert_eq!(w[1], SLIP_POS, "{ks:?}");
        }
    }
    // Every event switched phase; no interval is a sliver.
    assert_eq!(run.events.len(), run.phases.len() - 1);
    for p in &run.phases[..run.phases.len() - 1] {
        assert!(p.duration_s() > 0.02, "{p:?}");
    }
}

/// Stribeck law read at the wheel speed with a viscous rise: μ(v_b) = 0.5 > μ_s = μ(0)
/// = 0.35. m = k = N = 1: slip about y_K = 0.5, ω = 1, released at rest from
/// y_K − a v_b: ẏ = a v_b sin t touches v_b at t = π/2 + 2πj when a = 1.
fn grazing(a: f64) -> Run {
    let f = FrictionCurve::Stribeck {
        mu_coulomb: 0.3,
        mu_static: 0.35,
        stribeck_speed_m_s: 0.1,
        exponent: 2.0,
        viscous_s_m: 0.2,
    };
    let mut m = belt(1.0, 1.0, 0.0, 1.0, f, FrictionSpeed::Wheel, 1.0, 1.0);
    m.y0_m = 0.5 - a;
    simulate(&m, 4.0 * std::f64::consts::TAU, 50.0, &tight()).unwrap()
}

#[test]
fn grazing_above_the_static_bound_does_not_switch() {
    // Exact touch: at most one event per touch, each keeping slip + (R = 0.5 N > μ_s N).
    let run = grazing(1.0);
    assert_eq!(kinds(&run), vec![SLIP_POS], "{:?}", run.phases);
    assert!(run.events.len() <= 4, "{} events", run.events.len());
    for e in &run.events {
        assert_eq!((e.from, e.to), (SLIP_POS, SLIP_POS));
        let j = ((e.t_s - std::f64::consts::FRAC_PI_2) / std::f64::consts::TAU).round();
        let touch = std::f64::consts::FRAC_PI_2 + std::f64::consts::TAU * j;
        assert!(
            (e.t_s - touch).abs() < 1e-3,
            "event at {} off the touch {touch}",
            e.t_s
        );
    }
    // A near miss (v_rel stays ≥ 1e-6 v_b): no event at all.
    let miss = grazing(1.0 - 1e-6);
    assert!(miss.events.is_empty(), "{:?}", miss.events);
    assert_eq!(kinds(&miss), vec![SLIP_POS]);
    // A brief crossing (ε = 1e-6 past): the block reaches v_b at sin t = 1/(1 + ε),
    // where R = k y = 0.5 − √(2ε + ε²) lies between μ_s N = 0.35 and the kinetic
    // μ(v_b) N = 0.5. Neither slip direction is consistent there (each one's friction
    // turns v_rel back), so Filippov's sliding mode holds the block: it sticks until
    // R = k y, growing at k v_b, reaches 0.5, i.e. for √(2ε + ε²)/v_b, then slips on
    // in the same direction — never reversed, never with friction along the slide.
    let eps = 1e-6;
    let cross = grazing(1.0 + eps);
    let hold_s = (2.0 * eps + eps * eps).sqrt();
    let kinds = kinds(&cross);
    assert!(kinds.len() >= 3, "{kinds:?}");
    for (i, p) in cross.phases.iter().enumerate() {
        match i % 2 {
            0 => assert_eq!(p.kind, SLIP_POS, "{:?}", cross.phases),
            _ => {
                assert_eq!(p.kind, Phase::Stick, "{:?}", cross.phases);
                assert!(
                    (p.duration_s() / hold_s - 1.0).abs() < 1e-6,
                    "stuck {} s, closed form {hold_s} s",
                    p.duration_s()
                );
            }
        }
    }
}

#[test]
fn a_crossing_shorter_than_a_probe_interval_is_found() {
    // Constant μ = 0.5, μ_s = 0.6, m = k = N = 1, belt 1 m/s, released at rest from
    // y_K − (1 + ε) v_b: ẏ = (1 + ε) sin t exceeds v_b only for Δt ≈ 2√(2ε) ≈ 2.8e-3 s
    // around π/2, a small part of one step; the chord guard must see it. At the
    // crossing R = k y ≈ 0.5 N ≤ μ_s N: the block sticks at t = asin(1/(1 + ε)).
    let eps = 1e-6;
    let mut m = belt(
        1.0,
        1.0,
        0.0,
        1.0,
        FrictionCurve::Constant { mu: 0.5 },
        FrictionSpeed::Relative,
        1.0,
        1.2,
    );
    m.y0_m = 0.5 - (1.0 + eps);
    let opts = Options {
        rtol: 1e-8,
        atol: 1e-12,
        ..Options::default()
    };
    let run = simulate(&m, 3.0, 100.0, &opts).unwrap();
    let t_star = (1.0 / (1.0 + eps)).asin();
    let e = run.events.first().expect("the crossing was missed");
    assert_eq!((e.from, e.to), (SLIP_POS, Phase::Stick));
    let steps_per_s = f64::from(run.stats.accepted) / 3.0;
    eprintln!(
        "near-double root: event at {:.12} s, closed form {t_star:.12} s, {steps_per_s:.0} steps/s",
        e.t_s
    );
    assert!((e.t_s - t_star).abs() < 1e-4, "{} vs {t_star}", e.t_s);
    assert_eq!(kinds(&run)[..2], [SLIP_POS, Phase::Stick]);
}

// ------------------------------------------------------------ event times

#[test]
fn event_time_matches_the_closed_form_first_stick() {
    // Undamped, constant μ, belt v_b, from rest at y = 0: y = y_K (1 − cos ωt),
    // ẏ = y_K ω sin ωt, first v_rel = 0 at t* = asin(v_b/(y_K ω))/ω.
    let (m, k, n, mu, v_b) = (1.0, 1.0e4, 100.0, 0.3, 0.2);
    let model = belt(
        m,
        k,
        0.0,
        n,
        FrictionCurve::Constant { mu },
        FrictionSpeed::Relative,
        v_b,
        1.5,
    );
    let run = simulate(&model, 0.05, 1.0e4, &tight()).unwrap();
    let w = (k / m).sqrt();
    let yk = mu * n / k;
    let t_star = (v_b / (yk * w)).asin() / w;
    let e = &run.events[0];
    assert_eq!(e.name, "v_rel_zero");
    assert_eq!(e.to, Phase::Stick);
    // |dv_rel/dt| ≈ y_K ω² cos ωt* ≈ 22 m/s²: 1e-10 s is 2e-9 m/s of v_rel.
    let slope = yk * w * w * (w * t_star).cos();
    eprintln!(
        "event: t = {:.15} s, closed form {t_star:.15} s, Δ = {:.2e} s, bracket {:.1e} s, g = {:.1e} m/s",
        e.t_s,
        e.t_s - t_star,
        e.bracket_s,
        e.g
    );
    assert!((e.t_s - t_star).abs() < 1e-10, "{} vs {t_star}", e.t_s);
    assert!(e.bracket_s < 1e-10);
    assert!(e.g.abs() < 1e-10 * slope, "g = {}", e.g);
    // Stick ends at R = k y = μ_s N: a closed form too (the block moves at v_b).
    let y_star = yk * (1.0 - (w * t_star).cos());
    let t_break = t_star + (1.5 * mu * n / k - y_star) / v_b;
    let e2 = &run.events[1];
    assert_eq!((e2.from, e2.to), (Phase::Stick, SLIP_POS));
    assert!((e2.t_s - t_break).abs() < 1e-10, "{} vs {t_break}", e2.t_s);
    // Every located event sits on a zero of its g (dense output at the event time).
    for e in &run.events {
        assert!(e.bracket_s < 1e-10, "{e:?}");
        let scale = if e.from == Phase::Stick {
            1.5 * mu * n
        } else {
            v_b
        };
        assert!(e.g.abs() < 1e-9 * scale, "{e:?}");
    }
}

// ------------------------------------------------------------ the paper's block

fn same_as_block(s: &Scenario) -> (numerics::reference::ReferenceRun, Run) {
    let st = study::setup(s).unwrap();
    // Bit for bit is a claim about DOPRI5's steps: the exact step is held off.
    let opts = numerics::ode::Options {
        linear: numerics::ode::LinearStep::Dopri5,
        ..st.options
    };
    let old = block::reference_run(&st.model, st.duration_s, s.sample_rate_hz, &opts).unwrap();
    let model = FrictionOscillator::from_block(&st.model);
    let new = simulate(&model, st.duration_s, s.sample_rate_hz, &opts).unwrap();
    assert_eq!(new.stats, old.stats);
    assert_eq!(new.series.len(), old.t_s.len());
    let cols: [(BlockColumn, &Vec<f64>); 3] = [
        (BlockColumn::Time, &old.t_s),
        (BlockColumn::Y, &old.states[0]),
        (BlockColumn::Ydot, &old.states[1]),
    ];
    for (c, want) in cols {
        let got = new.series.get(c).unwrap();
        for (i, (a, b)) in got.iter().zip(want.iter()).enumerate() {
            assert_eq!(a.to_bits(), b.to_bits(), "{c:?}[{i}]: {a} vs {b}");
        }
    }
    assert_eq!(new.stopped, old.root_s.is_some());
    assert_eq!(new.end_time_s, old.end_time_s);
    if let Some(ts) = old.root_s {
        assert_eq!(new.events.last().map(|e| e.t_s), Some(ts));
    }
    assert!(new
        .series
        .get(BlockColumn::Phase)
        .unwrap()
        .iter()
        .all(|&p| p == 0.0));
    (old, new)
}

#[test]
fn stop_at_stick_is_block_simulate_bit_for_bit_on_the_paper_preset() {
    let s = Scenario::paper_cast_iron();
    let (old, new) = same_as_block(&s);
    assert_eq!((new.stats.accepted, new.stats.rejected), (3412, 344));
    // Wall time of the ODE stage, both ways (informative; test profile, shared cores).
    let st = study::setup(&s).unwrap();
    let model = FrictionOscillator::from_block(&st.model);
    let time = |f: &dyn Fn()| {
        let mut best = f64::INFINITY;
        for _ in 0..20 {
            let t0 = std::time::Instant::now();
            f();
            best = best.min(t0.elapsed().as_secs_f64() * 1e3);
        }
        best
    };
    let t_old = time(&|| {
        block::reference_run(&st.model, st.duration_s, s.sample_rate_hz, &st.options).unwrap();
    });
    let t_new = time(&|| {
        simulate(&model, st.duration_s, s.sample_rate_hz, &st.options).unwrap();
    });
    eprintln!(
        "paper preset: {} samples, sticks {:?}; ODE stage on the reference {t_old:.3} ms, on the event driver {t_new:.3} ms (best of 20)",
        old.t_s.len(),
        old.root_s
    );
}

#[test]
fn stop_at_stick_is_block_simulate_on_other_scenarios() {
    let mut rel = Scenario::paper_cast_iron();
    rel.friction_speed = FrictionSpeed::Relative;
    let mut long = Scenario::paper_composite();
    long.duration_s = Some(4.0); // past the wheel stop: a kink restart, then the stick
    let mut slow = Scenario::paper_cast_iron();
    slow.initial_speed_kmh = 3.0;
    slow.rtol = 1e-9;
    for s in [rel, long, slow, Scenario::paper_composite()] {
        same_as_block(&s);
    }
}

#[test]
fn stick_slip_after_the_wheel_stops_runs_to_the_end_of_the_record() {
    let st = study::setup(&Scenario::paper_cast_iron()).unwrap();
    let mut model = FrictionOscillator::from_block(&st.model);
    model.contact = Contact::StickSlip { static_ratio: 1.0 };
    let duration = st.duration_s + 0.5;
    let run = simulate(&model, duration, 10_000.0, &st.options).unwrap();
    assert!(!run.stopped);
    assert_eq!(run.end_time_s, duration);
    assert_eq!(
        run.series.len(),
        (duration * 10_000.0 + 1e-9).floor() as usize
    );
    // The block ends stuck to the stopped wheel (or sliding) with ẏ = v_w = 0 if stuck.
    let last = run.phases.last().unwrap();
    assert!(last.end_s == duration);
    if last.kind == Phase::Stick {
        let v = run.series.get(BlockColumn::Ydot).unwrap();
        assert_eq!(*v.last().unwrap(), 0.0);
    }
    // Stick force within the static bound at every stuck sample.
    let (f, ph) = (
        run.series.get(BlockColumn::Friction).unwrap(),
        run.series.get(BlockColumn::Phase).unwrap(),
    );
    let bound = model.static_mu() * model.block.normal_force_n;
    for (fi, pi) in f.iter().zip(ph) {
        if *pi == 1.0 {
            assert!(fi.abs() <= bound * (1.0 + 1e-9), "R = {fi} > {bound}");
        }
    }
    let csv = run.series.to_csv();
    assert!(csv.starts_with("t_s,y_m,ydot_m_s,v_wheel_m_s,v_rel_m_s,mu,friction_n,phase\n"));
}

#[test]
fn out_of_range_parameters_are_refused_with_the_field() {
    let law = SpeedLaw {
        scale: 0.3,
        k4: 1.0,
        k5: 1.0,
    };
    let mut m = belt(
        1.0,
        1.0,
        0.0,
        1.0,
        FrictionCurve::Karwatzki(law),
        FrictionSpeed::Wheel,
        1.0,
        0.5,
    );
    let e = simulate(&m, 1.0, 10.0, &Options::default()).unwrap_err();
    assert_eq!(
        e.to_string(),
        "contact.static_ratio = 0.5 is out of range: it must be ≥ 1"
    );
    m.contact = Contact::StickSlip { static_ratio: 1.0 };
    m.block.mass_kg = f64::NAN;
    assert!(simulate(&m, 1.0, 10.0, &Options::default()).is_err());
    m.block.mass_kg = 1.0;
    assert!(simulate(&m, -1.0, 10.0, &Options::default()).is_err());
}
