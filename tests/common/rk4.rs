//! The braking block's independent reference solution: classical RK4 with a fixed step
//! of 1 µs, every phase change located by bisecting the step length to 10⁻¹⁴ s, the
//! wheel's stop a step boundary — written from the equations in `tests/reference.rs`'s
//! doc with no brakevib model or solver code (the block's parameters and laws come from
//! `common::block`).

use super::block::Block;

/// The reference integrator's step [s].
pub const H: f64 = 1e-6;

/// RK4 and the phase conditions of the block.
pub trait Reference {
    fn rhs(&self, p: i8, t: f64, x: [f64; 2]) -> [f64; 2];
    fn rk4(&self, p: i8, t: f64, x: [f64; 2], h: f64) -> [f64; 2];
    fn margin(&self, p: i8, t: f64, x: [f64; 2]) -> f64;
    fn at_zero(&self, t: f64, y: f64) -> i8;
}

impl Reference for Block {
    /// (y', ẏ') in phase `p` (0 stick, ±1 slip) at t.
    fn rhs(&self, p: i8, t: f64, x: [f64; 2]) -> [f64; 2] {
        let vw = self.v_w(t);
        if p == 0 {
            return [vw, 0.0];
        }
        let vs = if self.relative { vw - x[1] } else { vw };
        let f = f64::from(p) * self.law.mu(vs) * self.n;
        [x[1], (f - self.c * x[1] - self.k * x[0]) / self.m]
    }

    fn rk4(&self, p: i8, t: f64, x: [f64; 2], h: f64) -> [f64; 2] {
        let add = |x: [f64; 2], d: [f64; 2], s: f64| [x[0] + s * d[0], x[1] + s * d[1]];
        let k1 = self.rhs(p, t, x);
        let k2 = self.rhs(p, t + 0.5 * h, add(x, k1, 0.5 * h));
        let k3 = self.rhs(p, t + 0.5 * h, add(x, k2, 0.5 * h));
        let k4 = self.rhs(p, t + h, add(x, k3, h));
        let mut out = [0.0; 2];
        for i in 0..2 {
            out[i] = x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        if p == 0 {
            out[1] = self.v_w(t + h);
        }
        out
    }

    /// The smallest margin of phase `p`'s conditions at (t, x): > 0 while it holds.
    fn margin(&self, p: i8, t: f64, x: [f64; 2]) -> f64 {
        if p == 0 {
            let r = self.reaction(t, x[0]);
            let hold = self.hold_n(t);
            (hold - r).min(hold + r)
        } else {
            f64::from(p) * (self.v_w(t) - x[1])
        }
    }

    /// The phase that holds at v_rel = 0 (the reference's transition rule).
    fn at_zero(&self, t: f64, y: f64) -> i8 {
        let r = self.reaction(t, y);
        if r.abs() <= self.hold_n(t) {
            0
        } else if r > 0.0 {
            1
        } else {
            -1
        }
    }
}

/// What the reference found: the stick intervals.
#[derive(Debug)]
pub struct Sticks {
    pub count: usize,
    pub total_s: f64,
    pub first_s: Option<f64>,
}

/// The reference's state at the chain's sample times, and its phase changes.
#[derive(Debug, Default)]
pub struct Trace {
    pub y: Vec<f64>,
    pub ydot: Vec<f64>,
    /// The friction force [N]: d μ(v_s) N in slip, the reaction R in stick.
    pub force: Vec<f64>,
    pub stick: Vec<bool>,
    /// The instants [s] at which the phase changed.
    pub changes: Vec<f64>,
}

impl Trace {
    /// Records the samples at `times[*next..]` up to `until` of the phase `p` that holds
    /// from (t, x): each one RK4 step of its own from t.
    #[allow(clippy::too_many_arguments)]
    fn sample(
        &mut self,
        b: &Block,
        times: &[f64],
        next: &mut usize,
        until: f64,
        p: i8,
        t: f64,
        x: [f64; 2],
    ) {
        while *next < times.len() && times[*next] <= until {
            let ts = times[*next];
            let xs = if ts > t { b.rk4(p, t, x, ts - t) } else { x };
            let force = if p == 0 {
                b.reaction(ts, xs[0])
            } else {
                let v_w = b.v_w(ts);
                f64::from(p) * b.law.mu(b.friction_speed(v_w, xs[1])) * b.n
            };
            self.y.push(xs[0]);
            self.ydot.push(xs[1]);
            self.force.push(force);
            self.stick.push(p == 0);
            *next += 1;
        }
    }
}

/// The reference run from (y, ẏ) = `x0` over `duration_s`: its sticks, and its state at
/// `times` (ascending, within the run: the chain's sample times).
pub fn reference(b: &Block, x0: [f64; 2], duration_s: f64, times: &[f64]) -> (Sticks, Trace) {
    let mut t = 0.0;
    let mut x = x0;
    let v_rel = b.v_w(0.0) - x[1];
    let mut p: i8 = if v_rel > 0.0 {
        1
    } else if v_rel < 0.0 {
        -1
    } else {
        b.at_zero(0.0, x[0])
    };
    if p == 0 {
        x[1] = b.v_w(0.0);
    }
    let mut sticks = Sticks {
        count: usize::from(p == 0),
        total_s: 0.0,
        first_s: (p == 0).then_some(0.0),
    };
    let mut trace = Trace::default();
    let mut next = 0;
    let mut stick_start = 0.0;
    // Right after a phase change the margin starts at zero.
    let mut fresh = true;
    let mut at_once = 0;
    while t < duration_s {
        let mut t_next = (t + H).min(duration_s);
        if t < b.t_stop() && t_next > b.t_stop() {
            t_next = b.t_stop();
        }
        let dt = t_next - t;
        let x_next = b.rk4(p, t, x, dt);
        if b.margin(p, t_next, x_next) > 0.0 {
            trace.sample(b, times, &mut next, t_next, p, t, x);
            t = t_next;
            x = x_next;
            fresh = false;
            continue;
        }
        // The phase ends in this step: from a point where it holds, bisect.
        let mut lo = 0.0;
        if fresh {
            // Find a sub-step where the margin is positive (the excursion after the
            // change); if there is none, the change happens at once.
            lo = (1..100)
                .map(|j| dt * f64::from(j) / 100.0)
                .find(|&tau| b.margin(p, t + tau, b.rk4(p, t, x, tau)) > 0.0)
                .unwrap_or(0.0);
        }
        let mut hi = dt;
        while hi - lo > 1e-14 {
            let mid = 0.5 * (lo + hi);
            if b.margin(p, t + mid, b.rk4(p, t, x, mid)) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let te = t + hi;
        trace.sample(b, times, &mut next, te, p, t, x);
        at_once = if lo == 0.0 { at_once + 1 } else { 0 };
        assert!(at_once < 1000, "the reference chatters at t = {te} s");
        let mut xe = b.rk4(p, t, x, hi);
        let q = if p == 0 {
            let r = b.reaction(te, xe[0]);
            if r > 0.0 {
                1
            } else {
                -1
            }
        } else {
            xe[1] = b.v_w(te);
            b.at_zero(te, xe[0])
        };
        if p == 0 && q != 0 {
            sticks.total_s += te - stick_start;
        }
        if p != 0 && q == 0 {
            sticks.count += 1;
            sticks.first_s.get_or_insert(te);
            stick_start = te;
        }
        if q != 0 {
            xe[1] = b.v_w(te);
        }
        if q != p {
            trace.changes.push(te);
        }
        t = te;
        x = xe;
        p = q;
        fresh = true;
    }
    if p == 0 {
        sticks.total_s += duration_s - stick_start;
    }
    // A last sample that rounding put beyond the run's end.
    trace.sample(b, times, &mut next, f64::INFINITY, p, t, x);
    (sticks, trace)
}
