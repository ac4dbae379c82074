//! Dormand–Prince 5(4) with Hairer's step-size control and dense output.
//!
//! ```text
//! y' = f(t, y),  y(t0) = y0,  y ∈ ℝⁿ
//! ```
//! The method, its error estimate, the PI ("Lund-stabilised") step-size controller,
//! the initial-step heuristic, the stiffness test and the 4th-order dense output follow
//! `DOPRI5` by E. Hairer and G. Wanner [1, 2], so that step counts match the Fortran
//! code's on the same problem (`tests/numerics.rs`: the Arenstorf orbit's reference run).
//! Where this code departs from `dopri5.f` it says so: the stiffness test reports
//! instead of stopping, a non-finite error estimate rejects the step.
//!
//! The solver calls an observer after every accepted step with a [`DenseStep`], which
//! can evaluate the continuous solution anywhere in the step. Uniform resampling and
//! event location (the block's stick, where v_rel = 0) are done on it, so the step size
//! is chosen by accuracy alone.
//!
//! References:
//! 1. J. R. Dormand, P. J. Prince, "A family of embedded Runge–Kutta formulae",
//!    J. Comput. Appl. Math. 6 (1980) 19–26. Table 2 (coefficients).
//! 2. E. Hairer, S. P. Nørsett, G. Wanner, *Solving Ordinary Differential Equations I*,
//!    2nd ed., Springer 1993: §II.4 (step control, Eq. 4.11–4.13, initial step),
//!    §II.5 Table 5.2 (DOPRI5 tableau), §II.6 (dense output, Eq. 6.12), §IV.2 (stiffness
//!    detection), and the code `dopri5.f` (version of 2004) in its appendix.

use crate::error::OdeError;

mod dense;
pub mod exact;
pub mod rosenbrock;
mod tableau;

pub use dense::{DenseStep, Sampled};
pub use tableau::{stability_polynomial, stability_radius, stable_step, A, B, B_HAT, C, D, E};

/// A system of first-order ODEs.
pub trait OdeSystem {
    /// Dimension n of the state.
    fn dim(&self) -> usize;
    /// Writes f(t, y) into `dydt` (both of length n).
    fn rhs(&self, t: f64, y: &[f64], dydt: &mut [f64]);
    /// Writes ∂f/∂y(t, y) into `jac` (n × n, row-major) and returns true, where the
    /// system has it in closed form; false (the default) lets an implicit method take
    /// it by differences.
    fn jacobian(&self, _t: f64, _y: &[f64], _jac: &mut [f64]) -> bool {
        false
    }
    /// Writes ∂f/∂t(t, y) into `dfdt` and returns true, where the system has it in
    /// closed form; false (the default) lets an implicit method take it by a central
    /// difference (two right-hand sides).
    fn time_derivative(&self, _t: f64, _y: &[f64], _dfdt: &mut [f64]) -> bool {
        false
    }
}

/// Options of [`integrate`]. Defaults are those of `dopri5.f`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// Relative tolerance [-].
    pub rtol: f64,
    /// Absolute tolerance [state units].
    pub atol: f64,
    /// Initial step [time units]; `None` = Hairer's heuristic (costs one RHS call).
    pub h_init: Option<f64>,
    /// Largest step [time units]; `None` = the whole interval.
    pub h_max: Option<f64>,
    /// Budget of steps (accepted + rejected).
    pub max_steps: u32,
    /// Safety factor (0.9).
    pub safety: f64,
    /// Smallest step ratio h_new/h (0.2).
    pub fac_min: f64,
    /// Largest step ratio h_new/h (10).
    pub fac_max: f64,
    /// Lund stabilisation β (0.04).
    pub beta: f64,
    /// Run the stiffness test every this many accepted steps; `None` = off.
    pub stiffness_test: Option<u32>,
    /// Whether the event driver takes exact steps ([`exact`]) in the phases a model
    /// declares linear.
    pub linear: LinearStep,
    /// The event driver's integrator where it takes no exact step.
    pub method: Method,
}

/// The event driver's integrator of the phases it does not take exactly.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Method {
    /// Dormand–Prince 5(4), explicit: the cheaper wherever the problem is not stiff.
    #[default]
    Dopri5,
    /// RODAS4 ([`rosenbrock`]), L-stable: for a stiff phase, where DOPRI5's stability
    /// limit, not its accuracy, sets the step.
    Rodas4,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            rtol: 1e-6,
            atol: 1e-9,
            h_init: None,
            h_max: None,
            max_steps: 100_000,
            safety: 0.9,
            fac_min: 0.2,
            fac_max: 10.0,
            beta: 0.04,
            stiffness_test: Some(1000),
            linear: LinearStep::Auto,
            method: Method::Dopri5,
        }
    }
}

/// The event driver's choice of integrator for a phase a model declares linear.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum LinearStep {
    /// The exact step where it is the cheaper at the asked accuracy: rtol ≤ 10⁻⁸ (where
    /// DOPRI5 takes about a step per sample or more, measured on the paper's block), or
    /// ρ(A)/f_s > 3.3 (DOPRI5 held by its stability limit between samples); DOPRI5
    /// otherwise, whose error at a looser rtol is small enough and whose steps are
    /// longer than an output interval.
    #[default]
    Auto,
    /// The exact step in every linear phase.
    Exact,
    /// DOPRI5 everywhere.
    Dopri5,
}

/// Work counters of a solve.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct Stats {
    /// Time from which Hairer's test found the problem stiff (step size held by
    /// stability, not accuracy), if it did.
    pub stiff_since_s: Option<f64>,
    /// Accepted steps.
    pub accepted: u32,
    /// Rejected steps.
    pub rejected: u32,
    /// Right-hand-side evaluations.
    pub rhs_evaluations: u32,
    /// Exact steps of linear phases ([`exact`]): no right-hand side, no rejection.
    pub exact_steps: u32,
    /// Of the exact steps' work, what the step budget counts: the steps beyond one per
    /// output interval, and those of a level the dense-output test refused.
    pub exact_substeps: u32,
}

impl Stats {
    /// Adds another solve's counters.
    pub fn add(&mut self, o: Stats) {
        self.stiff_since_s = self.stiff_since_s.or(o.stiff_since_s);
        self.accepted += o.accepted;
        self.rejected += o.rejected;
        self.rhs_evaluations += o.rhs_evaluations;
        self.exact_steps += o.exact_steps;
        self.exact_substeps += o.exact_substeps;
    }
}

/// What the observer asks of the solver.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Control {
    /// Go on.
    Continue,
    /// Stop after this step (an event was found).
    Stop,
}

/// End state of a solve.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// Time reached: t_end, or the end of the step the observer stopped in.
    pub t: f64,
    /// State at `t`.
    pub y: Vec<f64>,
    /// Work counters.
    pub stats: Stats,
    /// The observer stopped the solve.
    pub stopped: bool,
}

/// Integrates `sys` from `t0` to `t_end > t0`, calling `observer` after every accepted
/// step. Returns the end state, or an error that names the time and the cause.
pub fn integrate<S, F>(
    sys: &S,
    t0: f64,
    y0: &[f64],
    t_end: f64,
    opts: &Options,
    observer: F,
) -> Result<Outcome, OdeError>
where
    S: OdeSystem + ?Sized,
    F: FnMut(&DenseStep<'_>) -> Control,
{
    let n = sys.dim();
    check_span(n, y0, t0, t_end, opts)?;
    // Small systems run on fixed-size arrays: the compiler then knows every length,
    // drops the bounds checks and unrolls the stage loops (about twice as fast for the
    // block's n = 2). Any other size runs the same code on vectors.
    match n {
        1 => run::<[f64; 1], S, F>(sys, t0, y0, t_end, opts, observer),
        2 => run::<[f64; 2], S, F>(sys, t0, y0, t_end, opts, observer),
        3 => run::<[f64; 3], S, F>(sys, t0, y0, t_end, opts, observer),
        4 => run::<[f64; 4], S, F>(sys, t0, y0, t_end, opts, observer),
        _ => run::<Vec<f64>, S, F>(sys, t0, y0, t_end, opts, observer),
    }
}

/// The checks every integrator makes of its arguments: `y0` of the system's length `n`,
/// a finite span with `t_end` after `t0`, rtol > 0 and atol ≥ 0.
pub(crate) fn check_span(
    n: usize,
    y0: &[f64],
    t0: f64,
    t_end: f64,
    opts: &Options,
) -> Result<(), OdeError> {
    if y0.len() != n {
        return Err(OdeError::Options("y0 has the wrong length"));
    }
    if !(t_end > t0) || !t0.is_finite() || !t_end.is_finite() {
        return Err(OdeError::Options("t_end must be finite and after t0"));
    }
    if !(opts.rtol > 0.0 && opts.atol >= 0.0) {
        return Err(OdeError::Options("rtol must be > 0 and atol ≥ 0"));
    }
    Ok(())
}

/// State storage of the stepper: a fixed-size array or a vector.
trait Buf: Clone {
    fn zeros(n: usize) -> Self;
    fn s(&self) -> &[f64];
    fn m(&mut self) -> &mut [f64];
}

impl<const N: usize> Buf for [f64; N] {
    #[inline(always)]
    fn zeros(_: usize) -> Self {
        [0.0; N]
    }
    #[inline(always)]
    fn s(&self) -> &[f64] {
        self
    }
    #[inline(always)]
    fn m(&mut self) -> &mut [f64] {
        self
    }
}

impl Buf for Vec<f64> {
    fn zeros(n: usize) -> Self {
        vec![0.0; n]
    }
    #[inline(always)]
    fn s(&self) -> &[f64] {
        self
    }
    #[inline(always)]
    fn m(&mut self) -> &mut [f64] {
        self
    }
}

fn run<B, S, F>(
    sys: &S,
    t0: f64,
    y0: &[f64],
    t_end: f64,
    opts: &Options,
    mut observer: F,
) -> Result<Outcome, OdeError>
where
    B: Buf,
    S: OdeSystem + ?Sized,
    F: FnMut(&DenseStep<'_>) -> Control,
{
    let n = y0.len();
    let h_max = opts.h_max.unwrap_or(t_end - t0).abs();
    let expo1 = 0.2 - opts.beta * 0.75;
    let facc1 = 1.0 / opts.fac_min;
    let facc2 = 1.0 / opts.fac_max;

    // Work arrays: y, y1, k1..k7 (k[0] … k[6]), ysti, rcont (5n).
    let mut y = B::zeros(n);
    y.m().copy_from_slice(y0);
    let mut y1_buf = B::zeros(n);
    let mut ysti = B::zeros(n);
    // k[0] … k[6] are the stage derivatives k1 … k7 of dopri5.f.
    let mut k: [B; 7] = std::array::from_fn(|_| B::zeros(n));
    // The dense output's coefficients: on the stack for up to four states.
    let (mut rcont_small, mut rcont_large) = ([0.0; 20], Vec::new());
    let rcont: &mut [f64] = if 5 * n <= rcont_small.len() {
        &mut rcont_small[..5 * n]
    } else {
        rcont_large.resize(5 * n, 0.0);
        &mut rcont_large
    };
    let mut stats = Stats::default();

    let mut t = t0;
    sys.rhs(t, y.s(), k[0].m());
    stats.rhs_evaluations += 1;

    let mut h = match opts.h_init {
        Some(h) if h > 0.0 => h.min(h_max),
        _ => {
            let [k1, k2, k3, ..] = &mut k;
            let h = initial_step(sys, t, y.s(), k1.s(), h_max, opts, k2.m(), k3.m());
            stats.rhs_evaluations += 1;
            h
        }
    };

    // Hairer's controller: fac = err^expo1 / facold^β, with the power of facold kept
    // from the step that set it (one ln and two exp per step instead of two powf).
    let mut facold_pow = (1e-4f64).powf(opts.beta);
    let mut last = false;
    let mut reject = false;
    let mut nonsti = 0u32;
    let mut iasti = 0u32;
    let mut stiff_h_lambda = 0.0;
    let mut steps = 0u32;
    loop {
        if steps >= opts.max_steps {
            return Err(match stats.stiff_since_s {
                Some(since) => OdeError::Stiff {
                    since_s: since,
                    h_lambda: stiff_h_lambda,
                    max_steps: opts.max_steps,
                    t_s: t,
                    t_end_s: t_end,
                },
                None => OdeError::StepBudget {
                    max_steps: opts.max_steps,
                    exact_substeps: 0,
                    t_s: t,
                    t_end_s: t_end,
                },
            });
        }
        if 0.1 * h.abs() <= t.abs() * f64::EPSILON {
            return Err(OdeError::StepSizeUnderflow { t_s: t, h_s: h });
        }
        if (t + 1.01 * h - t_end) > 0.0 {
            h = t_end - t;
            last = true;
        }
        steps += 1;

        // The six stages and the 5th-order solution, written out as in dopri5.f
        // (zero coefficients skipped) so the loops run without indirection.
        let [k1, k2, k3, k4, k5, k6, k7] = &mut k;
        let (k1, y0s) = (k1.s(), y.s());
        let y1 = y1_buf.m();
        let ysti = ysti.m();
        for i in 0..n {
            y1[i] = y0s[i] + h * A[1][0] * k1[i];
        }
        sys.rhs(t + C[1] * h, y1, k2.m());
        for i in 0..n {
            y1[i] = y0s[i] + h * (A[2][0] * k1[i] + A[2][1] * k2.s()[i]);
        }
        sys.rhs(t + C[2] * h, y1, k3.m());
        for i in 0..n {
            y1[i] = y0s[i] + h * (A[3][0] * k1[i] + A[3][1] * k2.s()[i] + A[3][2] * k3.s()[i]);
        }
        sys.rhs(t + C[3] * h, y1, k4.m());
        for i in 0..n {
            y1[i] = y0s[i]
                + h * (A[4][0] * k1[i]
                    + A[4][1] * k2.s()[i]
                    + A[4][2] * k3.s()[i]
                    + A[4][3] * k4.s()[i]);
        }
        sys.rhs(t + C[4] * h, y1, k5.m());
        for i in 0..n {
            ysti[i] = y0s[i]
                + h * (A[5][0] * k1[i]
                    + A[5][1] * k2.s()[i]
                    + A[5][2] * k3.s()[i]
                    + A[5][3] * k4.s()[i]
                    + A[5][4] * k5.s()[i]);
        }
        let t_new = t + h;
        sys.rhs(t_new, ysti, k6.m());
        for i in 0..n {
            y1[i] = y0s[i]
                + h * (B[0] * k1[i]
                    + B[2] * k3.s()[i]
                    + B[3] * k4.s()[i]
                    + B[4] * k5.s()[i]
                    + B[5] * k6.s()[i]);
        }
        sys.rhs(t_new, y1, k7.m());
        stats.rhs_evaluations += 6;

        // Error estimate (sk = atol + rtol·max(|y|, |y1|)).
        let mut err = 0.0;
        for i in 0..n {
            let e = h
                * (E[0] * k1[i]
                    + E[2] * k3.s()[i]
                    + E[3] * k4.s()[i]
                    + E[4] * k5.s()[i]
                    + E[5] * k6.s()[i]
                    + E[6] * k7.s()[i]);
            let sk = opts.atol + opts.rtol * y0s[i].abs().max(y1[i].abs());
            err += (e / sk) * (e / sk);
        }
        let err = (err / n as f64).sqrt();
        if !err.is_finite() {
            // A non-finite stage: reject and shrink; the budget and the underflow test
            // above end a solve that never recovers.
            stats.rejected += 1;
            h *= opts.fac_min;
            reject = true;
            last = false;
            continue;
        }

        let ln_err = err.ln();
        let fac11 = (expo1 * ln_err).exp();
        let fac = (fac11 / facold_pow / opts.safety).clamp(facc2, facc1);
        let mut h_new = h / fac;

        if err <= 1.0 {
            facold_pow = (opts.beta * ln_err.max(1e-4f64.ln())).exp();
            stats.accepted += 1;

            // Stiffness detection (Hairer's §IV.2 test).
            if let Some(every) = opts.stiffness_test {
                if stats.accepted % every == 0 || iasti > 0 {
                    let (mut num, mut den) = (0.0, 0.0);
                    for i in 0..n {
                        let a = k7.s()[i] - k6.s()[i];
                        let b = y1[i] - ysti[i];
                        num += a * a;
                        den += b * b;
                    }
                    if den > 0.0 {
                        let h_lambda = h.abs() * (num / den).sqrt();
                        if h_lambda > 3.25 {
                            nonsti = 0;
                            iasti += 1;
                            if iasti == 15 && stats.stiff_since_s.is_none() {
                                // Hairer's code stops here; brakevib goes on (the
                                // explicit method stays stable at this step size) and
                                // names the stiffness if the budget runs out.
                                stats.stiff_since_s = Some(t);
                                stiff_h_lambda = h_lambda;
                            }
                        } else {
                            nonsti += 1;
                            if nonsti == 6 {
                                iasti = 0;
                            }
                        }
                    }
                }
            }

            // Dense output coefficients (rcont1 … rcont5 of dopri5.f).
            for i in 0..n {
                let ydiff = y1[i] - y0s[i];
                let bspl = h * k1[i] - ydiff;
                rcont[i] = y0s[i];
                rcont[n + i] = ydiff;
                rcont[2 * n + i] = bspl;
                rcont[3 * n + i] = ydiff - h * k7.s()[i] - bspl;
                rcont[4 * n + i] = h
                    * (D[0] * k1[i]
                        + D[2] * k3.s()[i]
                        + D[3] * k4.s()[i]
                        + D[4] * k5.s()[i]
                        + D[5] * k6.s()[i]
                        + D[6] * k7.s()[i]);
            }

            // FSAL: k7 becomes k1.
            k.swap(0, 6);
            std::mem::swap(&mut y, &mut y1_buf);
            let step = DenseStep { t0: t, h, n, rcont };
            let control = observer(&step);
            t = t_new;
            if y.s().iter().any(|v| !v.is_finite()) {
                return Err(OdeError::NonFinite { t_s: t });
            }
            if control == Control::Stop {
                return Ok(Outcome {
                    t,
                    y: y.s().to_vec(),
                    stats,
                    stopped: true,
                });
            }
            if last {
                return Ok(Outcome {
                    t,
                    y: y.s().to_vec(),
                    stats,
                    stopped: false,
                });
            }
            if h_new.abs() > h_max {
                h_new = h_max;
            }
            if reject {
                h_new = h_new.abs().min(h.abs());
            }
            reject = false;
        } else {
            h_new = h / facc1.min(fac11 / opts.safety);
            reject = true;
            if stats.accepted >= 1 {
                stats.rejected += 1;
            }
            last = false;
        }
        h = h_new;
    }
}

/// Hairer's initial step, `hinit` of dopri5.f with IORD = 5, ITOL = 0: uses one extra
/// RHS call. As in the Fortran code, the norms are plain root sums of squares
/// (‖v‖ = √Σ (v_i/sk_i)², sk_i = atol + rtol·|y_i|), not the RMS norms of the error
/// estimate; for n > 1 the two differ by √n, which changes the guess.
///
/// ```text
/// h₀ = 0.01 ‖y₀‖/‖f₀‖            (1e-6 if ‖f₀‖² or ‖y₀‖² ≤ 1e-10), h₀ ≤ h_max
/// d₂ = ‖f(t+h₀, y₀+h₀f₀) − f₀‖ / h₀
/// h₁ = (0.01 / max(d₂, ‖f₀‖))^(1/5)   (max(1e-6, 1e-3 h₀) if that max ≤ 1e-15)
/// h  = min(100 h₀, h₁, h_max)
/// ```
#[allow(clippy::too_many_arguments)]
pub(crate) fn initial_step<S: OdeSystem + ?Sized>(
    sys: &S,
    t: f64,
    y: &[f64],
    f0: &[f64],
    h_max: f64,
    o: &Options,
    y1: &mut [f64],
    f1: &mut [f64],
) -> f64 {
    let n = y.len();
    let sk = |i: usize| o.atol + o.rtol * y[i].abs();
    let sum_sq = |f: &dyn Fn(usize) -> f64| (0..n).map(|i| f(i) * f(i)).sum::<f64>();
    let dnf = sum_sq(&|i| f0[i] / sk(i));
    let dny = sum_sq(&|i| y[i] / sk(i));
    let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
        1e-6
    } else {
        (dny / dnf).sqrt() * 0.01
    };
    h = h.min(h_max);
    for i in 0..n {
        y1[i] = y[i] + h * f0[i];
    }
    sys.rhs(t + h, y1, f1);
    let der2 = sum_sq(&|i| (f1[i] - f0[i]) / sk(i)).sqrt() / h;
    let der12 = der2.abs().max(dnf.sqrt());
    let h1 = if der12 <= 1e-15 {
        (h * 1e-3).max(1e-6)
    } else {
        (0.01 / der12).powf(1.0 / 5.0)
    };
    (100.0 * h).min(h1).min(h_max)
}

#[cfg(test)]
mod exact_tests;
#[cfg(test)]
mod tests;
