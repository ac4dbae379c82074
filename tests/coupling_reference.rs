//! The mode-coupling block's nonlinear run against an independent reference solution.
//!
//! The reference shares no code with brakevib's models or solver: it reads the
//! scenario's keys, writes out Hoffmann et al.'s two springs at their angles, and
//! integrates the block with slip, stick and loss of contact by classical RK4 with a
//! fixed step of 0.5 µs (some 6 000 steps per period of the modes' 300 Hz), every phase
//! change located by bisecting the step length to 10⁻¹⁴ s, the wheel's stop a step
//! boundary:
//!
//! ```text
//! k11 = k1 cos²α1 + k2 cos²α2,  k22 = k1 sin²α1 + k2 sin²α2,  k12 = k1 sinα1 cosα1 + k2 sinα2 cosα2
//! g = N0 + k_c y  (the contact's compression force),  N = g in contact
//! m ẍ = F − c_x ẋ − k11 x − k12 y,   m ÿ = N0 − N − c_y ẏ − k12 x − k22 y
//! slip d:     F = d μ(v_s) N,  holds while d v_rel > 0 and g > 0
//! stick:      ẋ = v_w,  F = R = m dv_w/dt + c_x v_w + k11 x + k12 y,  holds while |R| ≤ H and g > 0
//! separated:  N = F = 0,  holds while g < 0;  contact again: slip sgn v_rel, or as at v_rel = 0
//! v_rel = 0 in slip: stick if |R| ≤ H, else slip sgn R;   H = max(μ_s, μ(v_s) at v_rel = 0) N
//! ```
//! The run starts where the chain's record starts (the steady sliding disturbed along
//! its least stable mode, which the chain's own tests check), and every sample of x, y,
//! ẋ, ẏ, N, F and the phase is compared: on the mode-coupling preset, which flutters
//! until it sticks and leaves the tread, and on random blocks, springs, preloads,
//! damping, laws and speeds, with μ at the wheel and at the relative speed.
#![cfg(not(target_arch = "wasm32"))]
#![allow(clippy::unwrap_used)] // test code

use physics::contact::CoupledColumn;
use study::scenario::{ContactMode, FrictionSpeed, Material, ModelKind, Scenario};

mod common;

use common::block::{random_braking, Law, Rng};

/// The reference integrator's step [s].
const H: f64 = 5e-7;

/// The phases: slip ±1, stick 0, separated 2 (the chain's codes are 0 slip, 1 stick,
/// 2 separated).
const STICK: i8 = 0;
const SEPARATED: i8 = 2;

/// The block, from the scenario's keys.
struct Coupled {
    m: f64,
    k11: f64,
    k12: f64,
    k22: f64,
    kc: f64,
    n0: f64,
    cx: f64,
    cy: f64,
    v0: f64,
    a: f64,
    law: Law,
    relative: bool,
    mu_static: f64,
}

impl Coupled {
    fn of(s: &Scenario) -> Self {
        let (a1, a2) = (s.mc_alpha1_deg.to_radians(), s.mc_alpha2_deg.to_radians());
        let (k1, k2) = (s.mc_k1_n_m, s.mc_k2_n_m);
        let law = Law::of(s, s.mc_preload_kn);
        Coupled {
            m: s.mc_mass_kg,
            k11: k1 * a1.cos().powi(2) + k2 * a2.cos().powi(2),
            k12: k1 * a1.sin() * a1.cos() + k2 * a2.sin() * a2.cos(),
            k22: k1 * a1.sin().powi(2) + k2 * a2.sin().powi(2),
            kc: s.mc_contact_stiffness_n_m,
            n0: s.mc_preload_kn * 1000.0,
            cx: s.mc_damping_x_ns_m,
            cy: s.mc_damping_y_ns_m,
            v0: s.initial_speed_kmh / 3.6,
            a: s.deceleration_m_s2.unwrap(),
            law,
            relative: s.friction_speed == FrictionSpeed::Relative,
            mu_static: s.mu_static_ratio * law.mu(0.0),
        }
    }

    fn t_stop(&self) -> f64 {
        self.v0 / self.a
    }

    fn v_w(&self, t: f64) -> f64 {
        (self.v0 - self.a * t).max(0.0)
    }

    fn a_w(&self, t: f64) -> f64 {
        if t < self.t_stop() {
            -self.a
        } else {
            0.0
        }
    }

    fn gap(&self, x: &[f64; 4]) -> f64 {
        self.n0 + self.kc * x[1]
    }

    fn mu_slip(&self, t: f64, xdot: f64) -> f64 {
        let v_w = self.v_w(t);
        self.law.mu(if self.relative { v_w - xdot } else { v_w })
    }

    fn reaction(&self, t: f64, x: &[f64; 4]) -> f64 {
        self.m * self.a_w(t) + self.cx * self.v_w(t) + self.k11 * x[0] + self.k12 * x[1]
    }

    fn hold(&self, t: f64, x: &[f64; 4]) -> f64 {
        let v_w = self.v_w(t);
        self.mu_static
            .max(self.law.mu(if self.relative { 0.0 } else { v_w }))
            * self.gap(x)
    }

    /// (N, F) in phase `p` at (t, x).
    fn forces(&self, p: i8, t: f64, x: &[f64; 4]) -> (f64, f64) {
        match p {
            SEPARATED => (0.0, 0.0),
            STICK => (self.gap(x), self.reaction(t, x)),
            d => {
                let n = self.gap(x);
                (n, f64::from(d) * self.mu_slip(t, x[2]) * n)
            }
        }
    }

    fn rhs(&self, p: i8, t: f64, x: &[f64; 4]) -> [f64; 4] {
        let (n, f) = self.forces(p, t, x);
        let ydd = (self.n0 - n - self.cy * x[3] - self.k12 * x[0] - self.k22 * x[1]) / self.m;
        if p == STICK {
            return [self.v_w(t), x[3], self.a_w(t), ydd];
        }
        let xdd = (f - self.cx * x[2] - self.k11 * x[0] - self.k12 * x[1]) / self.m;
        [x[2], x[3], xdd, ydd]
    }

    fn rk4(&self, p: i8, t: f64, x: &[f64; 4], h: f64) -> [f64; 4] {
        let add = |d: &[f64; 4], s: f64| std::array::from_fn(|i| x[i] + s * d[i]);
        let k1 = self.rhs(p, t, x);
        let k2 = self.rhs(p, t + 0.5 * h, &add(&k1, 0.5 * h));
        let k3 = self.rhs(p, t + 0.5 * h, &add(&k2, 0.5 * h));
        let k4 = self.rhs(p, t + h, &add(&k3, h));
        let mut out: [f64; 4] =
            std::array::from_fn(|i| x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
        if p == STICK {
            out[2] = self.v_w(t + h);
        }
        out
    }

    /// The smallest margin of phase `p`'s conditions at (t, x): > 0 while it holds.
    fn margin(&self, p: i8, t: f64, x: &[f64; 4]) -> f64 {
        match p {
            SEPARATED => -self.gap(x),
            STICK => {
                let (h, r) = (self.hold(t, x), self.reaction(t, x));
                (h - r.abs()).min(self.gap(x))
            }
            d => (f64::from(d) * (self.v_w(t) - x[2])).min(self.gap(x)),
        }
    }

    /// The phase at v_rel = 0 in contact.
    fn at_zero(&self, t: f64, x: &[f64; 4]) -> i8 {
        let r = self.reaction(t, x);
        if r.abs() <= self.hold(t, x) {
            STICK
        } else if r > 0.0 {
            1
        } else {
            -1
        }
    }

    /// The phase of a block in contact at (t, x), moving or not.
    fn in_contact(&self, t: f64, x: &[f64; 4]) -> i8 {
        let v_rel = self.v_w(t) - x[2];
        if v_rel > 0.0 {
            1
        } else if v_rel < 0.0 {
            -1
        } else {
            self.at_zero(t, x)
        }
    }

    /// The phase that follows `p` when its margin runs out at (t, x).
    fn next(&self, p: i8, t: f64, x: &[f64; 4]) -> i8 {
        match p {
            SEPARATED => self.in_contact(t, x),
            _ if self.gap(x) <= 0.0 => SEPARATED,
            STICK => {
                if self.reaction(t, x) > 0.0 {
                    1
                } else {
                    -1
                }
            }
            _ => self.at_zero(t, x),
        }
    }
}

/// The reference's samples: x, y, ẋ, ẏ, N, F and the phase at the chain's sample
/// times, and the instants of its phase changes.
#[derive(Default)]
struct Trace {
    cols: [Vec<f64>; 6],
    phase: Vec<i8>,
    changes: Vec<f64>,
}

impl Trace {
    #[allow(clippy::too_many_arguments)]
    fn sample(
        &mut self,
        b: &Coupled,
        times: &[f64],
        next: &mut usize,
        until: f64,
        p: i8,
        t: f64,
        x: &[f64; 4],
    ) {
        while *next < times.len() && times[*next] <= until {
            let ts = times[*next];
            let xs = if ts > t { b.rk4(p, t, x, ts - t) } else { *x };
            let (n, f) = b.forces(p, ts, &xs);
            for (col, v) in self.cols.iter_mut().zip([xs[0], xs[1], xs[2], xs[3], n, f]) {
                col.push(v);
            }
            self.phase.push(p);
            *next += 1;
        }
    }
}

/// The reference run from `x0` over the chain's sample times `times`.
fn reference(b: &Coupled, x0: [f64; 4], times: &[f64]) -> Trace {
    let end = *times.last().unwrap();
    let (mut t, mut x) = (0.0, x0);
    let mut p = if b.gap(&x) < 0.0 {
        SEPARATED
    } else {
        b.in_contact(0.0, &x)
    };
    if p == STICK {
        x[2] = b.v_w(0.0);
    }
    let mut trace = Trace::default();
    let mut next = 0;
    let mut fresh = true;
    let mut at_once = 0;
    while t < end {
        let mut t_next = (t + H).min(end);
        if t < b.t_stop() && t_next > b.t_stop() {
            t_next = b.t_stop();
        }
        let dt = t_next - t;
        let x_next = b.rk4(p, t, &x, dt);
        if b.margin(p, t_next, &x_next) > 0.0 {
            trace.sample(b, times, &mut next, t_next, p, t, &x);
            (t, x, fresh) = (t_next, x_next, false);
            continue;
        }
        // The phase ends in this step: from a point where it holds, bisect.
        let mut lo = 0.0;
        if fresh {
            lo = (1..100)
                .map(|j| dt * f64::from(j) / 100.0)
                .find(|&tau| b.margin(p, t + tau, &b.rk4(p, t, &x, tau)) > 0.0)
                .unwrap_or(0.0);
        }
        let mut hi = dt;
        while hi - lo > 1e-14 {
            let mid = 0.5 * (lo + hi);
            if b.margin(p, t + mid, &b.rk4(p, t, &x, mid)) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let te = t + hi;
        trace.sample(b, times, &mut next, te, p, t, &x);
        at_once = if lo == 0.0 { at_once + 1 } else { 0 };
        assert!(at_once < 1000, "the reference chatters at t = {te} s");
        let mut xe = b.rk4(p, t, &x, hi);
        let q = b.next(p, te, &xe);
        // v_rel = 0 where a phase in contact ends in another in contact.
        if p != SEPARATED && q != SEPARATED {
            xe[2] = b.v_w(te);
        }
        if q != p {
            trace.changes.push(te);
        }
        (t, x, p, fresh) = (te, xe, q, true);
    }
    trace.sample(b, times, &mut next, f64::INFINITY, p, t, &x);
    trace
}

/// The chain's record of `s`'s nonlinear run.
fn record(s: &Scenario) -> physics::mode_coupling::CouplingResponse {
    let r = study::run(s).unwrap();
    let mc = r.mode_coupling.as_ref().unwrap();
    mc.response.clone().unwrap()
}

/// Every sample of the chain's run, with rtol set to 10⁻¹⁰, against the reference
/// (samples within 10⁻⁷ s of one of the reference's phase changes left out); the
/// reference's count of phase changes.
fn agree(s: &Scenario) -> usize {
    let s = Scenario {
        rtol: 1e-10,
        atol: 1e-15,
        max_steps: 5_000_000,
        ..s.clone()
    };
    let b = Coupled::of(&s);
    let resp = record(&s);
    let col = |c| resp.run.series.col(c);
    let times = col(CoupledColumn::Time).to_vec();
    let x0 = [
        CoupledColumn::X,
        CoupledColumn::Y,
        CoupledColumn::Xdot,
        CoupledColumn::Ydot,
    ]
    .map(|c| col(c)[0]);
    let trace = reference(&b, x0, &times);
    assert_eq!(
        trace.phase.len(),
        times.len(),
        "the reference took every sample"
    );
    let names = ["x", "y", "ẋ", "ẏ", "N", "F"];
    let got = [
        CoupledColumn::X,
        CoupledColumn::Y,
        CoupledColumn::Xdot,
        CoupledColumn::Ydot,
        CoupledColumn::Normal,
        CoupledColumn::Friction,
    ]
    .map(col);
    let wheel = col(CoupledColumn::VWheel);
    let phase = col(CoupledColumn::Phase);
    let guard_s = 1e-7;
    let scale = trace
        .cols
        .each_ref()
        .map(|c| c.iter().fold(1e-300f64, |a, v| a.max(v.abs())));
    let mut worst = [0.0f64; 6];
    let mut compared = 0;
    for (k, &tk) in times.iter().enumerate() {
        assert!(
            (wheel[k] - b.v_w(tk)).abs() <= 1e-12 * b.v0,
            "the tread's speed at {tk} s"
        );
        let i = trace.changes.partition_point(|&c| c < tk - guard_s);
        if trace.changes.get(i).is_some_and(|&c| c <= tk + guard_s) {
            continue;
        }
        compared += 1;
        let code = match trace.phase[k] {
            STICK => 1.0,
            SEPARATED => 2.0,
            _ => 0.0,
        };
        assert_eq!(phase[k], code, "the phase at {tk} s ({})", s.to_query());
        for j in 0..6 {
            worst[j] = worst[j].max((got[j][k] - trace.cols[j][k]).abs() / scale[j]);
        }
    }
    eprintln!(
        "{} changes; x, y, ẋ, ẏ, N, F within {worst:?} of their ranges over {compared} of {} samples",
        trace.changes.len(),
        times.len()
    );
    assert!(
        compared + 3 * trace.changes.len() >= times.len(),
        "the guards left out too many samples"
    );
    for (w, name) in worst.iter().zip(names) {
        assert!(
            *w <= TOLERANCE,
            "{name} off the reference by {w:.2e} of its range ({})",
            s.to_query()
        );
    }
    trace.changes.len()
}

/// Every sample within this fraction of each column's largest magnitude (measured at
/// rtol 10⁻¹⁰: 1.4·10⁻⁷ on the preset, which sticks and leaves the tread 163 times; at
/// most 6·10⁻⁶ on the random blocks, up to 465 phase changes in 0.4 s).
const TOLERANCE: f64 = 1e-4;

/// Random mode-coupling blocks: springs, angles, contact, preload, damping, μ and its
/// law and speed, on a braking tread, with stick and slip.
fn random_coupled(rng: &mut Rng, case: usize) -> Scenario {
    let mut s = random_braking(rng, case);
    s.model = ModelKind::ModeCoupling;
    s.contact = ContactMode::StickSlip;
    s.mc_mass_kg = rng.between(0.5, 3.0);
    s.mc_k1_n_m = 10f64.powf(rng.between(5.5, 6.5));
    s.mc_k2_n_m = s.mc_k1_n_m * rng.between(0.2, 1.0);
    s.mc_alpha1_deg = rng.between(15.0, 60.0);
    s.mc_alpha2_deg = rng.between(120.0, 165.0);
    s.mc_contact_stiffness_n_m = s.mc_k1_n_m * 10f64.powf(rng.between(-0.3, 0.3));
    s.mc_preload_kn = rng.between(1.0, 20.0);
    s.mc_damping_x_ns_m = rng.between(0.0, 40.0);
    s.mc_damping_y_ns_m = rng.between(0.0, 40.0);
    s.mu_constant = rng.between(0.15, 0.6);
    if rng.next() < 0.5 {
        s.friction_speed = FrictionSpeed::Wheel;
    }
    // Every other case flutters: a constant μ above the undamped merging point
    // μ* = [(k11 − k22 − k_c)²/(4 k12) + k12]/k_c (k21 = k12), where the springs have one.
    let b = Coupled::of(&s);
    let mu_star = ((b.k11 - b.k22 - b.kc).powi(2) / (4.0 * b.k12) + b.k12) / b.kc;
    if case % 2 == 1 && b.k12 > 0.0 && mu_star < 1.2 {
        s.material = Material::Constant;
        s.mu_constant = mu_star * rng.between(1.1, 1.6);
    }
    s.duration_s = Some(0.4);
    s.sample_rate_hz = 20_000.0;
    s
}

#[test]
fn the_mode_coupling_preset_against_the_reference() {
    // It flutters, sticks and leaves the tread: 163 phase changes in its 1 s.
    assert!(agree(&Scenario::mode_coupling()) > 100);
}

#[test]
fn random_coupled_blocks_against_the_reference() {
    let mut rng = Rng(0xc0_91ed_b10c);
    let nonlinear = (0..12)
        .filter(|&case| {
            let s = random_coupled(&mut rng, case);
            eprintln!("case {case}: {:?} at {:?}", s.material, s.friction_speed);
            agree(&s) > 2
        })
        .count();
    assert!(
        nonlinear >= 4,
        "{nonlinear} of 12 cases stick or leave the tread"
    );
}
