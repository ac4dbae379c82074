//! A reference solver, kept to check the event driver against — as RustFFT keeps its
//! naive `Dft` to check the fast algorithms — not to be used for results.
//!
//! ```text
//! y' = f(t, y) on [0, T), DOPRI5 over the segments between the kinks κ
//! stop at the first t where g(t) = a(t) + s·y_i(t) falls to ≤ 0   (s = ±1, a affine
//!   between kinks): a step is free of zeros if min(g(t₀), g(t₁)) > its chord bound,
//!   else its quarters are probed and the first bracket bisected to one ulp
//! samples t_k = k / f_s of the state on the dense output, up to the root
//! ```
//! This is the brake block's first integrator (the paper's model stops at the first
//! v_rel = v_w − ẏ = 0). The event driver ([`crate::events::simulate`]) takes exactly
//! its steps and samples on a model whose only event is that stop: the tests hold the
//! two to each other bit for bit.

use crate::error::OdeError;
use crate::ode::{self, Control, DenseStep, OdeSystem, Options, Stats};

/// The reference run: samples of the state and the root.
#[derive(Clone, Debug, PartialEq)]
pub struct ReferenceRun {
    /// t_k [s].
    pub t_s: Vec<f64>,
    /// `states[i][k]` = component i at t_k.
    pub states: Vec<Vec<f64>>,
    /// Where g first reached zero [s], if it did.
    pub root_s: Option<f64>,
    /// End of the record [s]: the duration, or the root.
    pub end_time_s: f64,
    /// Solver work.
    pub stats: Stats,
}

/// The first t in (t0, t1] where g changes sign from > 0 to ≤ 0, by bisection of the
/// first quarter that ends at or below zero.
fn first_root(g: impl Fn(f64) -> f64, t0: f64, t1: f64) -> Option<f64> {
    const PROBES: usize = 4;
    let mut a = t0;
    for p in 1..=PROBES {
        let b = t0 + (t1 - t0) * p as f64 / PROBES as f64;
        if g(b) <= 0.0 {
            let (mut lo, mut hi) = (a, b);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if mid <= lo || mid >= hi {
                    break;
                }
                if g(mid) > 0.0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            return Some(hi);
        }
        a = b;
    }
    None
}

/// Integrates `sys` from `y0` over [0, `duration_s`), sampled at `sample_rate_hz`
/// [Hz], restarting at each of `kinks_s`, until g(t) = `offset(t)` + `sign` · y_i(t)
/// (i = `component`) first reaches zero. The caller checks g at t = 0.
#[allow(clippy::too_many_arguments)]
pub fn simulate_to_root<S: OdeSystem + ?Sized>(
    sys: &S,
    y0: &[f64],
    kinks_s: &[f64],
    duration_s: f64,
    sample_rate_hz: f64,
    opts: &Options,
    component: usize,
    sign: f64,
    offset: impl Fn(f64) -> f64,
) -> Result<ReferenceRun, OdeError> {
    let n_total = (duration_s * sample_rate_hz + 1e-9).floor().max(1.0) as usize;
    let dim = sys.dim();
    let mut t_out = Vec::with_capacity(n_total);
    let mut states = vec![Vec::with_capacity(n_total); dim];
    let mut stats = Stats::default();
    let mut root: Option<f64> = None;
    let mut next = 0usize;
    let sample_t = |k: usize| k as f64 / sample_rate_hz;
    let mut bounds = vec![0.0];
    bounds.extend(
        kinks_s
            .iter()
            .copied()
            .filter(|&k| k > 0.0 && k < duration_s),
    );
    bounds.push(duration_s);
    let mut y = y0.to_vec();
    let mut budget = *opts;
    let push = |t: f64, y: &[f64], t_out: &mut Vec<f64>, states: &mut Vec<Vec<f64>>| {
        t_out.push(t);
        for (col, v) in states.iter_mut().zip(y) {
            col.push(*v);
        }
    };
    let mut buf = vec![0.0; dim];
    for w in bounds.windows(2) {
        let (t0, t1) = (w[0], w[1]);
        if t1 - t0 <= 1e-12 * t1.max(1.0) {
            continue;
        }
        let outcome = ode::integrate(sys, t0, &y, t1, &budget, |step: &DenseStep<'_>| {
            let g = |t: f64| offset(t) + sign * step.component(component, t);
            // Within a segment the offset is linear, so g leaves its chord by at most
            // the dense output's bound: no root is possible above it.
            let (a, b) = (g(step.t0), g(step.t1()));
            let clear = a.min(b) > step.chord_deviation_bound(component);
            let found = if clear {
                None
            } else {
                first_root(g, step.t0, step.t1())
            };
            let end = match found {
                Some(ts) => {
                    root = Some(ts);
                    ts
                }
                None => step.t1(),
            };
            while next < n_total && sample_t(next) <= end {
                let t = sample_t(next);
                step.eval(t, &mut buf);
                push(t, &buf, &mut t_out, &mut states);
                next += 1;
            }
            if root.is_some() {
                Control::Stop
            } else {
                Control::Continue
            }
        });
        let outcome = outcome
            .map_err(|e| e.for_whole_run(opts.max_steps, duration_s, stats.stiff_since_s, 0))?;
        stats.add(outcome.stats);
        budget.max_steps = opts
            .max_steps
            .saturating_sub(stats.accepted + stats.rejected)
            .max(1);
        y = outcome.y;
        if root.is_some() {
            break;
        }
    }
    // The end point of the last step may sit a rounding error below the last sample.
    while root.is_none() && next < n_total && sample_t(next) < duration_s {
        push(sample_t(next), &y, &mut t_out, &mut states);
        next += 1;
    }
    Ok(ReferenceRun {
        t_s: t_out,
        states,
        root_s: root,
        end_time_s: root.unwrap_or(duration_s),
        stats,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// y'' = −y, y(0) = 0, y'(0) = 1: y = sin t, y' = cos t.
    struct Harmonic;
    impl OdeSystem for Harmonic {
        fn dim(&self) -> usize {
            2
        }
        fn rhs(&self, _t: f64, y: &[f64], d: &mut [f64]) {
            d[0] = y[1];
            d[1] = -y[0];
        }
    }

    #[test]
    fn stops_where_the_velocity_first_falls_to_a_level() {
        // g = y' − 0.5 = cos t − 0.5: first zero at t = π/3.
        let opts = Options {
            rtol: 1e-10,
            atol: 1e-12,
            ..Options::default()
        };
        let run = simulate_to_root(
            &Harmonic,
            &[0.0, 1.0],
            &[],
            5.0,
            100.0,
            &opts,
            1,
            1.0,
            |_| -0.5,
        )
        .unwrap();
        let root = run.root_s.unwrap();
        assert!((root - std::f64::consts::FRAC_PI_3).abs() < 1e-9, "{root}");
        assert_eq!(run.end_time_s, root);
        let last = *run.t_s.last().unwrap();
        assert!(last <= root && root - last < 0.01);
        for (t, y) in run.t_s.iter().zip(&run.states[0]) {
            assert!((y - t.sin()).abs() < 1e-8);
        }
    }
}
