//! RODAS4: Hairer and Wanner's L-stable, stiffly accurate Rosenbrock method of order 4
//! with an embedded order-3 solution, for stiff systems.
//!
//! ```text
//! G = I/(γh) − J,  J = ∂f/∂y(t₀, y₀),  f_t = ∂f/∂t(t₀, y₀),  γ = ¼
//! G K_i = f(t₀ + α_i h, y₀ + Σ_{j<i} a_ij K_j) + Σ_{j<i} (c_ij/h) K_j + h γ_i f_t
//! y₁ = y₀ + Σ m_i K_i,   error estimate K₆ (the embedded solution is y₁ − K₆)
//! err = √(1/n Σ (K₆ᵢ / (atol + rtol max(|y₀ᵢ|, |y₁ᵢ|)))²) ≤ 1 accepts,
//! h_new = h · min(6, max(0.2, 0.9 err^(−¼)))  (no growth right after a rejection)
//! ```
//! The stage equations are linear: one LU factorisation of G per step (partial
//! pivoting), no Newton iteration, so the method is stable for any step on a stiff
//! linear problem (R(∞) = 0: L-stable) and exact for y₁ as h → ∞ on the stiff
//! components (stiffly accurate: y₁ is the last stage). J is the system's own
//! ([`OdeSystem::jacobian`]) or taken by forward differences (n right-hand sides, step
//! √(ε max(|y_j|, 10⁻⁵)) as `rodas.f`), f_t by a central difference (two, step
//! ε^⅓ max(|t|, 10⁻³)). The dense output is
//! the cubic Hermite interpolant of y₀, y₁, f(t₀, y₀), f(t₁, y₁) (error O(h⁴), the order
//! of the error estimate), written in DOPRI5's form so that the event driver reads it
//! unchanged; f(t₁, y₁) is the next step's first stage.
//!
//! Coefficients in the form above (Kaps–Rentrop's transformed variables), the table of
//! `rodas.f` [1] as tabulated by Sandu et al. [2]; the test below recovers the method's
//! (α, γ, b) from them and checks the order conditions of [1, Table IV.7.1] up to
//! order 4, the embedded formula's up to order 3, and R(z) → 0 as z → −∞.
//!
//! 1. E. Hairer, G. Wanner, *Solving Ordinary Differential Equations II*, 2nd ed.,
//!    Springer 1996, §IV.7 (Rosenbrock methods; RODAS, Table 7.1 and p. 125).
//! 2. A. Sandu, J. G. Verwer, J. G. Blom, E. J. Spee, G. R. Carmichael, F. A. Potra,
//!    "Benchmarking stiff ODE solvers for atmospheric chemistry problems II:
//!    Rosenbrock solvers", Atmospheric Environment 31 (1997) 3459–3472.

use super::{check_span, initial_step, Control, DenseStep, OdeSystem, Options, Outcome, Stats};
use crate::error::OdeError;

/// Stages.
pub const STAGES: usize = 6;
/// γ (the diagonal of the method's Γ).
pub const GAMMA: f64 = 0.25;

/// a_ij, strictly lower triangular, rows i = 2…6 ([2], RODAS4).
#[rustfmt::skip]
pub const A: [[f64; 5]; 6] = [
    [0.0; 5],
    [1.544, 0.0, 0.0, 0.0, 0.0],
    [0.946_678_528_081_582_6, 0.255_701_169_898_328_4, 0.0, 0.0, 0.0],
    [3.314_825_187_068_521, 2.896_124_015_972_201, 0.998_641_913_997_781_7, 0.0, 0.0],
    [1.221_224_509_226_641, 6.019_134_481_288_629, 12.537_083_329_320_87, -0.687_886_036_105_895, 0.0],
    [1.221_224_509_226_641, 6.019_134_481_288_629, 12.537_083_329_320_87, -0.687_886_036_105_895, 1.0],
];

/// c_ij, strictly lower triangular ([2], RODAS4).
#[rustfmt::skip]
pub const C: [[f64; 5]; 6] = [
    [0.0; 5],
    [-5.6688, 0.0, 0.0, 0.0, 0.0],
    [-2.430_093_356_833_875, -0.206_359_915_709_191_5, 0.0, 0.0, 0.0],
    [-0.107_352_905_815_137_5, -9.594_562_251_023_355, -20.470_286_148_096_16, 0.0, 0.0],
    [7.496_443_313_967_647, -10.246_804_314_643_52, -33.999_903_528_199_05, 11.708_908_932_061_6, 0.0],
    [8.083_246_795_921_522, -7.981_132_988_064_893, -31.521_594_328_743_71, 16.319_305_431_231_36, -6.058_818_238_834_054],
];

/// m_i: the solution's weights (equal to the last row of a_ij and 1: stiffly accurate).
pub const M: [f64; 6] = [
    1.221_224_509_226_641,
    6.019_134_481_288_629,
    12.537_083_329_320_87,
    -0.687_886_036_105_895,
    1.0,
    1.0,
];

/// α_i: the stages' times, t₀ + α_i h.
pub const ALPHA: [f64; 6] = [0.0, 0.386, 0.21, 0.63, 1.0, 1.0];

/// γ_i = Σ_j γ_ij: the weights of f_t.
pub const GAMMA_I: [f64; 6] = [0.25, -0.1043, 0.1035, -0.036_200_000_000_000_23, 0.0, 0.0];

/// Largest system the stepper takes.
pub const MAX_DIM: usize = 16;

/// LU factors of an n × n matrix with partial pivoting, in place (row-major).
/// Returns the row permutation, or `None` where a pivot is zero or not finite.
fn lu(a: &mut [f64], n: usize, perm: &mut [usize]) -> Option<()> {
    for (i, p) in perm.iter_mut().enumerate().take(n) {
        *p = i;
    }
    for k in 0..n {
        let (mut piv, mut best) = (k, a[k * n + k].abs());
        for i in k + 1..n {
            if a[i * n + k].abs() > best {
                piv = i;
                best = a[i * n + k].abs();
            }
        }
        if !(best > 0.0 && best.is_finite()) {
            return None;
        }
        if piv != k {
            for j in 0..n {
                a.swap(k * n + j, piv * n + j);
            }
            perm.swap(k, piv);
        }
        let d = a[k * n + k];
        for i in k + 1..n {
            let l = a[i * n + k] / d;
            a[i * n + k] = l;
            for j in k + 1..n {
                a[i * n + j] -= l * a[k * n + j];
            }
        }
    }
    Some(())
}

/// Solves (LU) x = P b in place of `b` with the factors of [`lu`].
fn lu_solve(a: &[f64], n: usize, perm: &[usize], b: &mut [f64], work: &mut [f64]) {
    for i in 0..n {
        work[i] = b[perm[i]];
    }
    for i in 0..n {
        let mut s = work[i];
        for j in 0..i {
            s -= a[i * n + j] * work[j];
        }
        work[i] = s;
    }
    for i in (0..n).rev() {
        let mut s = work[i];
        for j in i + 1..n {
            s -= a[i * n + j] * work[j];
        }
        work[i] = s / a[i * n + i];
    }
    b[..n].copy_from_slice(&work[..n]);
}

/// Integrates `sys` from `t0` to `t_end > t0` with RODAS4, calling `observer` after
/// every accepted step with the step's dense output, as [`super::integrate`] does.
/// Options used: rtol, atol, h_init, h_max, max_steps, fac_min (0.2), safety (0.9).
pub fn integrate<S, F>(
    sys: &S,
    t0: f64,
    y0: &[f64],
    t_end: f64,
    opts: &Options,
    mut observer: F,
) -> Result<Outcome, OdeError>
where
    S: OdeSystem + ?Sized,
    F: FnMut(&DenseStep<'_>) -> Control,
{
    let n = sys.dim();
    check_span(n, y0, t0, t_end, opts)?;
    if n > MAX_DIM {
        return Err(OdeError::Options("RODAS4 takes at most 16 states"));
    }
    let mut stats = Stats::default();
    let h_max = opts.h_max.unwrap_or(t_end - t0).min(t_end - t0);
    let mut t = t0;
    let mut y = y0.to_vec();
    let mut f0 = vec![0.0; n];
    sys.rhs(t, &y, &mut f0);
    stats.rhs_evaluations += 1;
    let (mut ya, mut fa) = (vec![0.0; n], vec![0.0; n]);
    let mut h = match opts.h_init {
        Some(h) => h.min(h_max),
        None => {
            stats.rhs_evaluations += 1;
            initial_step(sys, t, &y, &f0, h_max, opts, &mut ya, &mut fa)
        }
    };
    let mut jac = vec![0.0; n * n];
    let mut g = vec![0.0; n * n];
    let mut perm = vec![0usize; n];
    let mut ft = vec![0.0; n];
    let mut k = vec![0.0; STAGES * n];
    let mut y1 = vec![0.0; n];
    let mut f1 = vec![0.0; n];
    let mut work = vec![0.0; n];
    let mut rcont = vec![0.0; 5 * n];
    let mut rejected_last = false;
    // J and f_t at (t, y): computed once per accepted point, reused after a rejection.
    let mut jac_at = f64::NAN;
    loop {
        if stats.accepted + stats.rejected >= opts.max_steps {
            return Err(OdeError::StepBudget {
                max_steps: opts.max_steps,
                exact_substeps: 0,
                t_s: t,
                t_end_s: t_end,
            });
        }
        let last = t + h >= t_end - 16.0 * f64::EPSILON * t_end.abs();
        if last {
            h = t_end - t;
        }
        if !(h > 0.0 && h.is_finite()) || t + h == t {
            return Err(OdeError::StepSizeUnderflow { t_s: t, h_s: h });
        }
        if jac_at != t {
            let analytic = sys.jacobian(t, &y, &mut jac);
            for j in (0..n).filter(|_| !analytic) {
                let d = (f64::EPSILON * y[j].abs().max(1e-5)).sqrt();
                ya.copy_from_slice(&y);
                ya[j] += d;
                let d = ya[j] - y[j];
                sys.rhs(t, &ya, &mut fa);
                for i in 0..n {
                    jac[i * n + j] = (fa[i] - f0[i]) / d;
                }
            }
            let closed = sys.time_derivative(t, &y, &mut ft);
            if !closed {
                let dt = f64::EPSILON.cbrt() * t.abs().max(1e-3);
                let dt = (t + dt) - t;
                sys.rhs(t + dt, &y, &mut fa);
                sys.rhs(t - dt, &y, &mut work);
                for i in 0..n {
                    ft[i] = (fa[i] - work[i]) / (2.0 * dt);
                }
            }
            stats.rhs_evaluations +=
                if analytic { 0 } else { n as u32 } + if closed { 0 } else { 2 };
            jac_at = t;
        }
        let inv = 1.0 / (GAMMA * h);
        for i in 0..n {
            for j in 0..n {
                g[i * n + j] = if i == j { inv } else { 0.0 } - jac[i * n + j];
            }
        }
        if lu(&mut g, n, &mut perm).is_none() {
            // G is singular at this h: a smaller step changes its diagonal.
            stats.rejected += 1;
            h *= 0.25;
            rejected_last = true;
            continue;
        }
        for s in 0..STAGES {
            if s == 0 {
                fa.copy_from_slice(&f0);
            } else {
                for i in 0..n {
                    let mut v = y[i];
                    for (j, a) in A[s].iter().enumerate().take(s) {
                        v += a * k[j * n + i];
                    }
                    ya[i] = v;
                }
                sys.rhs(t + ALPHA[s] * h, &ya, &mut fa);
                stats.rhs_evaluations += 1;
            }
            let (done, rest) = k.split_at_mut(s * n);
            let ks = &mut rest[..n];
            for i in 0..n {
                let mut v = fa[i] + h * GAMMA_I[s] * ft[i];
                for (j, c) in C[s].iter().enumerate().take(s) {
                    v += c / h * done[j * n + i];
                }
                ks[i] = v;
            }
            lu_solve(&g, n, &perm, ks, &mut work);
        }
        let mut err = 0.0;
        for i in 0..n {
            let mut v = y[i];
            for (s, m) in M.iter().enumerate() {
                v += m * k[s * n + i];
            }
            y1[i] = v;
            let sk = opts.atol + opts.rtol * y[i].abs().max(v.abs());
            let e = k[(STAGES - 1) * n + i] / sk;
            err += e * e;
        }
        let err = (err / n as f64).sqrt();
        if !err.is_finite() || y1.iter().any(|v| !v.is_finite()) {
            if h < 1e-300 {
                return Err(OdeError::NonFinite { t_s: t });
            }
            stats.rejected += 1;
            h *= 0.25;
            rejected_last = true;
            continue;
        }
        let fac = (opts.safety * err.powf(-0.25)).clamp(opts.fac_min, 6.0);
        if err > 1.0 {
            stats.rejected += 1;
            h *= fac.min(1.0);
            rejected_last = true;
            continue;
        }
        stats.accepted += 1;
        let t1 = if last { t_end } else { t + h };
        sys.rhs(t1, &y1, &mut f1);
        stats.rhs_evaluations += 1;
        // Cubic Hermite in DOPRI5's form r₀ + θ(r₁ + (1−θ)(r₂ + θ(r₃ + (1−θ) r₄))).
        for i in 0..n {
            let d = y1[i] - y[i];
            rcont[i] = y[i];
            rcont[n + i] = d;
            rcont[2 * n + i] = h * f0[i] - d;
            rcont[3 * n + i] = 2.0 * d - h * (f0[i] + f1[i]);
            rcont[4 * n + i] = 0.0;
        }
        let control = observer(&DenseStep {
            t0: t,
            h: t1 - t,
            n,
            rcont: &rcont,
        });
        t = t1;
        y.copy_from_slice(&y1);
        f0.copy_from_slice(&f1);
        if control == Control::Stop || last {
            return Ok(Outcome {
                t,
                y,
                stats,
                stopped: control == Control::Stop,
            });
        }
        let grow = if rejected_last { fac.min(1.0) } else { fac };
        h = (h * grow).min(h_max);
        rejected_last = false;
    }
}

#[cfg(test)]
mod tests;
