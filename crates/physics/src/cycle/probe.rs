//! What the shootings read from an accepted step's dense output: [`PROBES`] points per
//! step, where a sign change of a switching function is bisected to adjacent
//! floating-point times, and the step's first probe carried over from the step before.

use numerics::ode::DenseStep;

/// Probes of the dense output per accepted step.
pub const PROBES: usize = 16;

/// The probe times of step `d` after its start: t₀ + h j/[`PROBES`], the last exactly
/// t₁.
pub fn times<'a>(d: &'a DenseStep<'_>) -> impl Iterator<Item = f64> + 'a {
    (1..=PROBES).map(move |j| {
        if j == PROBES {
            d.t1()
        } else {
            d.t0 + d.h * j as f64 / PROBES as f64
        }
    })
}

/// The reading (t, y, ẏ, ÿ) at the start of step `d`: the last probe of the step before
/// when it ended there, else `at(t₀)`.
pub fn first(
    d: &DenseStep<'_>,
    prev: Option<(f64, f64, f64, f64)>,
    at: impl Fn(f64) -> (f64, f64, f64),
) -> (f64, f64, f64, f64) {
    match prev {
        Some(p) if p.0 == d.t0 => p,
        _ => {
            let (y, v, a) = at(d.t0);
            (d.t0, y, v, a)
        }
    }
}

/// Bisects `g` on [a, b] (g(a) < 0 ≤ g(b), or the reverse) down to adjacent times;
/// returns the end on b's side.
pub fn bisect(g: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let ga = g(a);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if m <= a || m >= b {
            break;
        }
        if (g(m) < 0.0) == (ga < 0.0) {
            a = m;
        } else {
            b = m;
        }
    }
    b
}
