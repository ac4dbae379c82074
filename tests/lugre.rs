//! `material = lugre` through the chain: the presets, random scenarios off the presets
//! against an independent fixed-step RK4 written on LuGre's equations here, the
//! invariants in every sample, the stiff method against DOPRI5, the map, the
//! stick–slip orbit's shooting against that RK4, and the continuation round LuGre's
//! Hopf point.

#![allow(clippy::unwrap_used)] // test code

mod common;

use common::block::Rng;
use physics::contact::BlockColumn;
use study::results::PhaseKind;
use study::scenario::{Damping, Integrator, Material, Scenario, WheelMode};

/// LuGre's equations, written out again: (ẏ, ÿ, ż) for the block on a tread moving at
/// v_w with acceleration a_w.
struct Eq {
    m: f64,
    c: f64,
    k: f64,
    n: f64,
    s0: f64,
    s1: f64,
    s2: f64,
    mu_c: f64,
    mu_s: f64,
    v_s: f64,
    delta: f64,
    v0: f64,
    a: f64,
}

impl Eq {
    fn of(s: &Scenario) -> Self {
        let k = s.stiffness_n_m;
        let m = s.block_mass_kg;
        Eq {
            m,
            c: match s.damping {
                Damping::Ratio(z) => 2.0 * z * (k * m).sqrt(),
                Damping::Coefficient(c) => c,
            },
            k,
            n: s.normal_force_kn.unwrap() * 1e3,
            s0: s.lugre_sigma0_1_m,
            s1: s.lugre_sigma1_s_m,
            s2: s.lugre_sigma2_s_m,
            mu_c: s.stribeck_mu_coulomb,
            mu_s: s.stribeck_mu_static,
            v_s: s.stribeck_speed_m_s,
            delta: s.stribeck_exponent,
            v0: s.initial_speed_kmh / 3.6,
            a: match s.wheel_motion {
                WheelMode::Braking => s.deceleration_m_s2.unwrap(),
                WheelMode::Constant => 0.0,
            },
        }
    }
    fn f(&self, t: f64, x: [f64; 3]) -> [f64; 3] {
        let vw = (self.v0 - self.a * t).max(0.0);
        let vr = vw - x[1];
        let g =
            self.mu_c + (self.mu_s - self.mu_c) * (-(vr.abs() / self.v_s).powf(self.delta)).exp();
        let zd = vr - self.s0 * vr.abs() * x[2] / g;
        let f = self.n * (self.s0 * x[2] + self.s1 * zd + self.s2 * vr);
        [x[1], (f - self.c * x[1] - self.k * x[0]) / self.m, zd]
    }
    fn step(&self, t: f64, x: [f64; 3], h: f64) -> [f64; 3] {
        let add =
            |x: [f64; 3], k: [f64; 3], s: f64| [x[0] + s * k[0], x[1] + s * k[1], x[2] + s * k[2]];
        let k1 = self.f(t, x);
        let k2 = self.f(t + h / 2.0, add(x, k1, h / 2.0));
        let k3 = self.f(t + h / 2.0, add(x, k2, h / 2.0));
        let k4 = self.f(t + h, add(x, k3, h));
        std::array::from_fn(|j| x[j] + h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]))
    }
    /// Classical RK4 on step `h` to `t_end` (a step that straddles the wheel's stop is
    /// taken in two), sampled every `every` steps: (y, ẏ, z).
    fn rk4(&self, t_end: f64, h: f64, every: usize) -> Vec<[f64; 3]> {
        let stop = if self.a > 0.0 {
            self.v0 / self.a
        } else {
            f64::INFINITY
        };
        let mut x = [0.0; 3];
        let mut out = vec![x];
        for i in 0..(t_end / h).round() as usize {
            let t = i as f64 * h;
            x = if t < stop && stop < t + h {
                let x1 = self.step(t, x, stop - t);
                self.step(stop, x1, t + h - stop)
            } else {
                self.step(t, x, h)
            };
            if (i + 1) % every == 0 {
                out.push(x);
            }
        }
        out
    }
}

/// A LuGre scenario off the presets: braked or on a belt, masses, springs, N and the
/// law's parameters in wide ranges; the bristles kept soft enough (N σ₀/m ≤ 10⁸ 1/s²,
/// σ₀ v/g ≤ 2·10⁵ 1/s) for a fixed-step RK4 to follow a short span.
fn random_lugre(rng: &mut Rng, belt: bool) -> Scenario {
    let mut s = Scenario::lugre_brake();
    s.block_mass_kg = rng.between(0.5, 4.0);
    s.stiffness_n_m = 10f64.powf(rng.between(3.0, 5.5));
    s.damping = Damping::Ratio(rng.between(0.0, 0.05));
    s.normal_force_kn = Some(rng.between(0.05, 2.0));
    s.stribeck_mu_coulomb = rng.between(0.2, 0.4);
    s.stribeck_mu_static = rng.between(0.3, 0.6);
    s.stribeck_speed_m_s = 10f64.powf(rng.between(-2.0, 0.0));
    s.stribeck_exponent = rng.between(1.0, 2.5);
    s.lugre_sigma0_1_m = 10f64.powf(rng.between(2.0, 4.0));
    s.lugre_sigma1_s_m = rng.between(0.0, 1.0) * s.lugre_sigma0_1_m.sqrt();
    s.lugre_sigma2_s_m = rng.between(0.0, 0.02);
    s.initial_speed_kmh = rng.between(1.0, 20.0);
    if belt {
        s.wheel_motion = WheelMode::Constant;
    } else {
        s.deceleration_m_s2 = Some(rng.between(5.0, 20.0));
    }
    s.duration_s = Some(0.25);
    s.sample_rate_hz = 2000.0;
    s.rtol = 1e-9;
    s.atol = 1e-12;
    s.max_steps = 2_000_000;
    s
}

#[test]
fn random_scenarios_match_an_independent_rk4_and_keep_every_invariant() {
    let mut rng = Rng(0x4c75_4772_6521_0001);
    for case in 0..6 {
        let s = random_lugre(&mut rng, case % 2 == 0);
        let r = study::run(&s).unwrap();
        assert_eq!(r.response.invariant_violations, 0, "case {case}");
        let eq = Eq::of(&s);
        // RK4 is stable for h |λ| ≤ 2.78; h |λ| = 0.028 on the fastest rate keeps its
        // error on the start's bristle transient below 10⁻⁷.
        let g_min = eq.mu_c.min(eq.mu_s);
        let fastest = (eq.s0 * eq.v0 / g_min)
            .max(eq.n * eq.s1 / eq.m)
            .max((eq.n * eq.s0 / eq.m + eq.k / eq.m).sqrt());
        let every = ((2.78 / fastest / 100.0) * s.sample_rate_hz).recip().ceil() as usize;
        let h = 1.0 / (s.sample_rate_hz * every as f64);
        let reference = eq.rk4(0.25, h, every);
        let cols = [BlockColumn::Y, BlockColumn::Ydot, BlockColumn::Bristle];
        for (c, col) in cols.iter().enumerate() {
            let x = r.series.col(*col);
            let range = reference.iter().fold(0.0f64, |a, p| a.max(p[c].abs()));
            let worst = x
                .iter()
                .zip(&reference)
                .map(|(a, b)| (a - b[c]).abs())
                .fold(0.0, f64::max);
            assert!(
                worst <= 1e-5 * range,
                "case {case} {col:?}: {worst:e} of {range:e}"
            );
        }
        // The energy balance in every sample: the friction's work on the block is its
        // kinetic and spring energy and what the damper took, W_f = ΔE + E_c.
        let block = study::inputs::block(
            &s,
            s.normal_force_kn.unwrap(),
            s.deceleration_m_s2.unwrap(),
            s.block_mass_kg,
            s.stiffness_n_m,
        );
        let mut o = study::inputs::oscillator(&s, &block);
        o.track_energy = true;
        let run =
            numerics::events::simulate(&o, 0.25, s.sample_rate_hz, &study::inputs::solver(&s))
                .unwrap();
        let col = |c| run.series.col(c);
        let (w, e_c) = (col(BlockColumn::WorkFriction), col(BlockColumn::Dissipated));
        let (y, v) = (col(BlockColumn::Y), col(BlockColumn::Ydot));
        let scale = w
            .iter()
            .chain(e_c)
            .fold(0.0f64, |a, x| a.max(x.abs()))
            .max(1e-300);
        for k in 0..w.len() {
            let stored = 0.5 * eq.m * v[k] * v[k] + 0.5 * eq.k * y[k] * y[k];
            assert!(
                (w[k] - stored - e_c[k]).abs() <= 1e-6 * scale,
                "case {case} sample {k}: W_f {} against ΔE + E_c {}",
                w[k],
                stored + e_c[k]
            );
        }
        // The bristles' bound in every sample, and the record's μ is LuGre's.
        let bound = eq.mu_c.max(eq.mu_s) / eq.s0;
        let z = r.series.col(BlockColumn::Bristle);
        assert!(
            z.iter().all(|z| z.abs() <= bound * (1.0 + 1e-9)),
            "case {case}"
        );
        let f = r.series.col(BlockColumn::Friction);
        let t = r.series.col(BlockColumn::Time);
        let v = r.series.col(BlockColumn::Ydot);
        for k in (0..t.len()).step_by(37) {
            let d = eq.f(t[k], [0.0, v[k], z[k]]);
            let want = eq.m * d[1] + eq.c * v[k];
            assert!((f[k] - want).abs() <= 1e-9 * eq.n, "case {case} sample {k}");
        }
    }
}

#[test]
fn the_presets_run_with_rodas4_and_report_the_laboratory() {
    for (s, sticks) in [
        (Scenario::lugre_stick_slip(), true),
        (Scenario::lugre_brake(), true),
    ] {
        let r = study::run(&s).unwrap();
        assert!(r.response.rodas4, "declared stiff: auto takes RODAS4");
        assert_eq!(r.response.invariant_violations, 0);
        assert_eq!(r.phases.iter().any(|p| p.kind == PhaseKind::Stick), sticks);
        let lab = r.lugre.as_ref().unwrap();
        assert_eq!(lab.normal_force_n, s.normal_force_kn.unwrap() * 1e3);
        // The friction summary's curve is the steady state g(v) + σ₂ v.
        let l = study::inputs::lugre(&s);
        for p in &r.friction.curve {
            let v = p.v_kmh / 3.6;
            assert!((p.mu - (l.g(v) + l.sigma2_s_m * v)).abs() < 1e-12);
        }
        let ids: Vec<&str> = r.notes.iter().map(|n| n.id).collect();
        assert!(ids.contains(&"lugre") && ids.contains(&"solver"), "{ids:?}");
        // LuGre reads v_rel whatever the friction_speed key says (the brake preset keeps
        // the paper's `wheel`): no note speaks of μ at the wheel speed.
        let nd = r.notes.iter().find(|n| n.id == "negative-damping").unwrap();
        assert!(
            nd.text.starts_with("μ is evaluated at v_rel"),
            "{}",
            nd.text
        );
    }
    // Off LuGre there is no laboratory.
    assert!(study::run(&Scenario::paper_cast_iron())
        .unwrap()
        .lugre
        .as_ref()
        .is_none());
}

#[test]
fn rodas4_and_dopri5_agree_on_the_laboratory_stick_slip() {
    let base = Scenario {
        duration_s: Some(12.0),
        rtol: 1e-10,
        atol: 1e-13,
        max_steps: 10_000_000,
        ..Scenario::lugre_stick_slip()
    };
    let a = study::run(&Scenario {
        integrator: Integrator::Dopri5,
        ..base.clone()
    })
    .unwrap();
    let b = study::run(&Scenario {
        integrator: Integrator::Stiff,
        ..base
    })
    .unwrap();
    assert!(!a.response.rodas4 && b.response.rodas4);
    for c in [BlockColumn::Y, BlockColumn::Ydot, BlockColumn::Bristle] {
        let (x, y) = (a.series.col(c), b.series.col(c));
        let range = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let worst = x
            .iter()
            .zip(y)
            .map(|(p, q)| (p - q).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-6 * range, "{c:?}: {worst:e} of {range:e}");
    }
    // At the preset's rtol 10⁻⁶ DOPRI5 is held by the bristles' 10⁴ 1/s, RODAS4 only
    // by the accuracy (measured: 472 718 against 7 716 right-hand sides).
    let [d, r] = [Integrator::Dopri5, Integrator::Stiff].map(|integrator| {
        study::run(&Scenario {
            integrator,
            max_steps: 10_000_000,
            ..Scenario::lugre_stick_slip()
        })
        .unwrap()
        .response
        .rhs_evaluations
    });
    assert!(d > 20 * r, "DOPRI5 {d} against RODAS4 {r} right-hand sides");
}

#[test]
fn the_map_takes_lugre() {
    let s = Scenario::lugre_stick_slip();
    let g = study::map::metric(&s, study::map::Metric::Growth).unwrap();
    // Belt at 0.1 m/s = 100 v_S: g is flat, σ₂ damps: −N σ₂/(2m) = −0.2 1/s.
    assert!((g + 0.2).abs() < 1e-3, "{g}");
    let stick = study::map::metric(&s, study::map::Metric::Stick).unwrap();
    assert!(stick > 0.3 && stick < 1.0, "{stick}");
    assert_eq!(s.material, Material::LuGre);
}

#[test]
fn the_stick_slip_orbit_is_the_independent_rk4s() {
    // The shooting on (y, w) against RK4 on (y, ẏ, z) from rest, h = 10⁻⁵ s: the
    // laboratory orbit's period and peak, the last maxima of y interpolated by parabolas.
    let s = Scenario::lugre_stick_slip();
    let belt = study::cycles::belt_at(
        &s,
        study::scenario::KeySpec::find("initial_speed_kmh").unwrap(),
        0.36,
    )
    .unwrap();
    let y_guess = physics::cycle::continuation::settled_section(&belt, (0.0, 0.0)).unwrap();
    let o = physics::cycle::find_orbit(&belt, y_guess, &physics::cycle::CycleOptions::default())
        .unwrap();
    let eq = Eq::of(&s);
    let (h, every) = (1e-5, 10);
    let xs = eq.rk4(40.0, h, every);
    let dt = h * every as f64;
    let mut maxima = Vec::new();
    for i in 1..xs.len() - 1 {
        let (a, b, c) = (xs[i - 1][0], xs[i][0], xs[i + 1][0]);
        if b > a && b >= c {
            // The parabola through the three samples.
            let d = a - 2.0 * b + c;
            let off = if d != 0.0 { 0.5 * (a - c) / d } else { 0.0 };
            maxima.push((dt * (i as f64 + off), b - 0.25 * (a - c) * off));
        }
    }
    let big: Vec<_> = maxima.iter().filter(|m| m.1 > 0.6).collect();
    let n = big.len();
    assert!(n >= 4, "{n} maxima of the stick–slip orbit");
    let period = big[n - 1].0 - big[n - 2].0;
    assert!(
        (o.period_s() - period).abs() < 1e-5 * period,
        "{} vs {period}",
        o.period_s()
    );
    let peak = big[n - 1].1;
    assert!(
        (o.peak_displacement_m() - peak).abs() < 1e-6 * peak,
        "{} vs {peak}",
        o.peak_displacement_m()
    );
    // The bristles on the section: z₀ = w₀/σ₀ against the RK4's z at that maximum.
    let z_rk4 = xs[((big[n - 1].0 / dt).round() as usize).min(xs.len() - 1)][2];
    let z0 = o.revolution.bristle.unwrap().z0_m;
    assert!((z0 - z_rk4).abs() < 1e-3 * z0.abs(), "{z0} vs {z_rk4}");
}

#[test]
fn the_continuation_takes_lugre_round_its_hopf_point() {
    // The laboratory belt between 2.9 and 3.1 mm/s: a subcritical Hopf point where the
    // cubic's σ changes sign, its unstable orbits, and the stick–slip orbits that a time
    // run finds below it.
    let s = Scenario::lugre_stick_slip();
    let (lo, hi) = (2.9e-3 * 3.6, 3.1e-3 * 3.6);
    let req = study::cycles::Request::parse(&format!("initial_speed_kmh={lo}:{hi}"), 8).unwrap();
    let c = study::cycles::continuation(&s, &req).unwrap();
    let h = c.hopf.expect("a Hopf point");
    assert_eq!(h.kind, physics::cycle::HopfKind::Subcritical);
    assert_eq!(h.branch_kind, Some(physics::cycle::HopfKind::Subcritical));
    let sigma = |kmh: f64| {
        let mut x = s.clone();
        x.initial_speed_kmh = kmh;
        study::map::metric(&x, study::map::Metric::Growth).unwrap()
    };
    assert!(sigma(h.value * (1.0 - 1e-7)) > 0.0 && sigma(h.value * (1.0 + 1e-7)) < 0.0);
    assert!((h.value / 3.6 - 2.986e-3).abs() < 1e-6, "{}", h.value / 3.6);
    let orbits: Vec<_> = c.branch.iter().filter(|p| p.amplitude_m_s > 0.0).collect();
    assert!(
        orbits.iter().any(|p| !p.stable && !p.has_stick),
        "the unstable cycle"
    );
    assert!(
        orbits.iter().any(|p| p.stable && p.has_stick),
        "the stick–slip cycle"
    );
    for p in &orbits {
        assert!(p.bristle_multiplier.is_some());
        assert!((p.multipliers[0].re - 1.0).abs() < 1e-5, "{p:?}");
    }
    let (from, to) = c.hysteresis.map(|r| (r.from, r.to)).expect("hysteresis");
    assert!(
        from <= h.value * (1.0 + 1e-9) && to > h.value,
        "{from}..{to}"
    );
}

#[test]
fn the_cost_estimate_follows_random_lugre_runs() {
    // Off the presets, with either solver: the estimate's step count within a factor
    // 0.5 to 10 of the steps taken (the page asks before a run it thinks would block it,
    // and learns its own speed from the ratio).
    let mut rng = Rng(0x5eed_1234_abcd_ef01);
    for case in 0..12 {
        let mut s = random_lugre(&mut rng, case % 2 == 0);
        if case % 3 == 0 {
            s.integrator = Integrator::Dopri5;
        }
        let mut e = study::Engine::default();
        let est = e.estimate(&s).unwrap();
        let r = e.run(&s).unwrap();
        assert_eq!(est.rodas4, r.response.rodas4, "case {case}");
        let steps = f64::from(r.response.steps_accepted + r.response.steps_rejected);
        let ratio = est.ode_steps / steps;
        assert!(
            (0.5..10.0).contains(&ratio),
            "case {case}: {} estimated, {steps} taken, for {}",
            est.ode_steps,
            s.to_query()
        );
    }
}
