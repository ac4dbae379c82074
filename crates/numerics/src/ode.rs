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

/// Nodes c_i of the Dormand–Prince 5(4) tableau [1, Table 2; 2, Table 5.2].
#[rustfmt::skip]
pub const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];

/// Coupling coefficients a_ij (row i, lower triangle) [1, Table 2; 2, Table 5.2].
#[rustfmt::skip]
pub const A: [[f64; 6]; 7] = [
    [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0, 0.0, 0.0],
    [9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0, 0.0],
    [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0],
];

/// 5th-order weights b_i (equal to the last row of A: first same as last) [2, Table 5.2].
#[rustfmt::skip]
pub const B: [f64; 7] = [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0, 0.0];

/// 4th-order embedded weights b̂_i [2, Table 5.2].
#[rustfmt::skip]
pub const B_HAT: [f64; 7] = [
    5179.0 / 57600.0, 0.0, 7571.0 / 16695.0, 393.0 / 640.0, -92097.0 / 339200.0, 187.0 / 2100.0, 1.0 / 40.0,
];

/// Error weights e_i = b_i − b̂_i, as `dopri5.f` writes them (E1 … E7).
#[rustfmt::skip]
pub const E: [f64; 7] = [
    71.0 / 57600.0, 0.0, -71.0 / 16695.0, 71.0 / 1920.0, -17253.0 / 339200.0, 22.0 / 525.0, -1.0 / 40.0,
];

/// Dense-output coefficients d_i of `dopri5.f` (D1 … D7) [2, §II.6, Eq. 6.12].
#[rustfmt::skip]
pub const D: [f64; 7] = [
    -12715105075.0 / 11282082432.0, 0.0, 87487479700.0 / 32700410799.0, -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0, -1453857185.0 / 822651844.0, 69997945.0 / 29380423.0,
];

/// Coefficients of the stability polynomial R(z) = 1 + Σ_k z^(k+1) bᵀA^k𝟙 of the
/// 5th-order solution, from the tableau (index = power of z): 1, 1, 1/2, 1/6, 1/24,
/// 1/120, 1/600, 0 — R is e^z's Taylor polynomial to z⁵ plus z⁶/600 [2, §IV.2].
pub fn stability_polynomial() -> [f64; 8] {
    let mut out = [0.0; 8];
    out[0] = 1.0;
    let mut v = [1.0; 7];
    for coef in out.iter_mut().skip(1) {
        *coef = (0..7).map(|i| B[i] * v[i]).sum();
        let mut next = [0.0; 7];
        for (i, n) in next.iter_mut().enumerate() {
            *n = (0..6).map(|j| A[i][j] * v[j]).sum();
        }
        v = next;
    }
    out
}

/// |R(z)|² of the 5th-order solution at z = r·e^{iθ}, with `dir` = (cos θ, sin θ).
/// Squared, so that the scan below needs no square root per point.
fn stability_modulus_sq(p: &[f64; 8], r: f64, dir: (f64, f64)) -> f64 {
    // Horner in complex arithmetic: acc ← acc·z + c, z = r e^{iθ}.
    let (zr, zi) = (r * dir.0, r * dir.1);
    let (mut re, mut im) = (0.0, 0.0);
    for c in p.iter().rev() {
        (re, im) = (re * zr - im * zi + c, re * zi + im * zr);
    }
    re * re + im * im
}

/// Largest r such that the method is stable, |R(s·e^{iθ})| ≤ 1, for every 0 < s ≤ r:
/// the limit of h·|λ| for an eigenvalue λ of direction θ = arg λ ∈ [π/2, π]
/// (3.307 on the negative real axis, 2.08 along the ray of damping ratio 0.02).
/// Found by scanning s in steps of 10⁻³ and bisecting the first crossing to 10⁻¹².
pub fn stability_radius(theta: f64) -> f64 {
    let p = stability_polynomial();
    let dir = (theta.cos(), theta.sin());
    // |R| > 1 + 10⁻¹⁴, squared.
    const BOUND_SQ: f64 = (1.0 + 1e-14) * (1.0 + 1e-14);
    let unstable = |s: f64| stability_modulus_sq(&p, s, dir) > BOUND_SQ;
    const STEP: f64 = 1e-3;
    let mut s = STEP;
    while s < 10.0 {
        if unstable(s) {
            let (mut lo, mut hi) = (s - STEP, s);
            while hi - lo > 1e-12 {
                let mid = 0.5 * (lo + hi);
                if unstable(mid) {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            return lo;
        }
        s += STEP;
    }
    10.0
}

/// Largest step [time units] at which the method is stable for all of `eigenvalues`
/// (re, im) [1/time units] with re < 0: min over λ of stability_radius(arg λ)/|λ|.
/// `None` if no eigenvalue has a negative real part.
pub fn stable_step(eigenvalues: &[(f64, f64)]) -> Option<f64> {
    eigenvalues
        .iter()
        .filter(|(re, _)| *re < 0.0)
        .map(|&(re, im)| stability_radius(im.abs().atan2(re)) / re.hypot(im))
        .min_by(f64::total_cmp)
}

/// A system of first-order ODEs.
pub trait OdeSystem {
    /// Dimension n of the state.
    fn dim(&self) -> usize;
    /// Writes f(t, y) into `dydt` (both of length n).
    fn rhs(&self, t: f64, y: &[f64], dydt: &mut [f64]);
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
        }
    }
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
}

impl Stats {
    /// Adds another solve's counters.
    pub fn add(&mut self, o: Stats) {
        self.stiff_since_s = self.stiff_since_s.or(o.stiff_since_s);
        self.accepted += o.accepted;
        self.rejected += o.rejected;
        self.rhs_evaluations += o.rhs_evaluations;
    }
}

/// The continuous solution over one accepted step [t0, t0 + h].
pub struct DenseStep<'a> {
    /// Start of the step.
    pub t0: f64,
    /// Step size.
    pub h: f64,
    n: usize,
    rcont: &'a [f64],
}

impl DenseStep<'_> {
    /// End of the step.
    pub fn t1(&self) -> f64 {
        self.t0 + self.h
    }

    /// Component `i` of the solution at `t` (4th-order interpolant, `contd5`).
    #[inline(always)]
    pub fn component(&self, i: usize, t: f64) -> f64 {
        let s = (t - self.t0) / self.h;
        let s1 = 1.0 - s;
        let n = self.n;
        let r = self.rcont;
        r[i] + s * (r[n + i] + s1 * (r[2 * n + i] + s * (r[3 * n + i] + s1 * r[4 * n + i])))
    }

    /// Bound on how far component `i` departs from the chord between its end values
    /// inside the step: the interpolant is chord + θ(1−θ)(r₃ + θ(r₄ + (1−θ) r₅)), and
    /// θ(1−θ) ≤ ¼ (used to rule out an event in a step without probing it).
    #[inline]
    pub fn chord_deviation_bound(&self, i: usize) -> f64 {
        let n = self.n;
        let r = self.rcont;
        0.25 * (r[2 * n + i].abs() + r[3 * n + i].abs() + r[4 * n + i].abs())
    }

    /// The whole state at `t`.
    #[inline(always)]
    pub fn eval(&self, t: f64, out: &mut [f64]) {
        for (i, o) in out.iter_mut().enumerate().take(self.n) {
            *o = self.component(i, t);
        }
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
    if y0.len() != n {
        return Err(OdeError::Options("y0 has the wrong length"));
    }
    if !(t_end > t0) || !t0.is_finite() || !t_end.is_finite() {
        return Err(OdeError::Options("t_end must be finite and after t0"));
    }
    if !(opts.rtol > 0.0 && opts.atol >= 0.0) {
        return Err(OdeError::Options("rtol must be > 0 and atol ≥ 0"));
    }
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
    let mut rcont = vec![0.0; 5 * n];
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
            let step = DenseStep {
                t0: t,
                h,
                n,
                rcont: &rcont,
            };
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
mod tests {
    use super::*;

    /// y' = (y₂, −y₁): the harmonic oscillator, for the initial-step check.
    struct Oscillator;
    impl OdeSystem for Oscillator {
        fn dim(&self) -> usize {
            2
        }
        fn rhs(&self, _t: f64, y: &[f64], d: &mut [f64]) {
            d[0] = y[1];
            d[1] = -y[0];
        }
    }

    #[test]
    fn initial_step_is_hinit_worked_by_hand() {
        // y₀ = (1, 0), rtol = atol = 1e-6: sk = (2e-6, 1e-6), f₀ = (0, −1).
        // HINIT: DNF = (1/1e-6)² = 1e12, DNY = (1/2e-6)² = 2.5e11,
        //   h₀ = 0.01·√(DNY/DNF) = 0.005; y₁ = (1, −0.005), f₁ = (−0.005, −1),
        //   DER2 = √((0.005/2e-6)²)/h₀ = 5e5, DER12 = max(5e5, √DNF = 1e6) = 1e6,
        //   h₁ = (0.01/1e6)^(1/5) = 10^(−1.6), h = min(100 h₀ = 0.5, h₁, h_max = 1) = h₁.
        // (RMS norms would give DER12 = 1e6/√2 and h = 0.026929.)
        let o = Options {
            rtol: 1e-6,
            atol: 1e-6,
            ..Options::default()
        };
        let (y, f0) = ([1.0, 0.0], [0.0, -1.0]);
        let (mut y1, mut f1) = ([0.0; 2], [0.0; 2]);
        let h = initial_step(&Oscillator, 0.0, &y, &f0, 1.0, &o, &mut y1, &mut f1);
        let by_hand = 10f64.powf(-1.6);
        assert!(
            (h - by_hand).abs() < 1e-15,
            "h = {h:e}, by hand {by_hand:e}"
        );
        // With h_max binding and the 100·h₀ cap binding.
        let h = initial_step(&Oscillator, 0.0, &y, &f0, 0.01, &o, &mut y1, &mut f1);
        assert!((h - 0.01).abs() < 1e-17, "{h}");
        // f₀ = 0: h₀ = 1e-6, DER2 = 0 ⇒ h₁ = max(1e-6, 1e-9) and h = min(1e-4, 1e-6).
        let h = initial_step(
            &Oscillator,
            0.0,
            &[0.0, 0.0],
            &[0.0, 0.0],
            1.0,
            &o,
            &mut y1,
            &mut f1,
        );
        assert!((h - 1e-6).abs() < 1e-20, "{h}");
    }

    #[test]
    fn stability_polynomial_and_region() {
        let p = stability_polynomial();
        let expect = [
            1.0,
            1.0,
            0.5,
            1.0 / 6.0,
            1.0 / 24.0,
            1.0 / 120.0,
            1.0 / 600.0,
            0.0,
        ];
        for (k, (a, b)) in p.iter().zip(expect).enumerate() {
            assert!((a - b).abs() < 1e-15, "z^{k}: {a} vs {b}");
        }
        // Negative real axis: |1 − x + x²/2 − … + x⁶/600| = 1 at x ≈ 3.3066 (Hairer's 3.3).
        let r = stability_radius(std::f64::consts::PI);
        let poly = |x: f64| p.iter().rev().fold(0.0, |acc, c| acc * x + c);
        assert!(
            (poly(-r).abs() - 1.0).abs() < 1e-9,
            "R(−{r}) = {}",
            poly(-r)
        );
        assert!(poly(-r - 1e-6).abs() > 1.0 && poly(-0.5 * r).abs() < 1.0);
        assert!((r - 3.3066).abs() < 1e-3, "{r}");
        // Along the ray of ζ = 0.02 the boundary is at |hλ| ≈ 2.08, where |R| = 1.
        let theta = std::f64::consts::PI - 0.02f64.acos();
        let r = stability_radius(theta);
        assert!((r - 2.08).abs() < 0.01, "{r}");
        let dir = (theta.cos(), theta.sin());
        assert!((stability_modulus_sq(&p, r, dir) - 1.0).abs() < 2e-9);
        assert!(stability_modulus_sq(&p, 0.5 * r, dir) < 1.0);
        // Overdamped pair: the larger |λ| sets the step.
        let h = stable_step(&[(-10.0, 0.0), (-1000.0, 0.0)]).unwrap();
        assert!((h - stability_radius(std::f64::consts::PI) / 1000.0).abs() < 1e-15);
        assert_eq!(stable_step(&[(1.0, 2.0)]), None);
    }

    #[test]
    fn order_conditions_of_the_tableau() {
        // Row sums of A equal c.
        for i in 0..7 {
            let s: f64 = A[i].iter().sum();
            assert!((s - C[i]).abs() < 1e-15, "row {i}");
        }
        // Order conditions up to 5 for b, up to 4 for b̂ (Hairer I, Table II.2.2).
        let cond = |w: &[f64; 7], p: usize| -> Vec<f64> {
            let mut r = vec![];
            let ac = |v: &[f64; 7]| -> [f64; 7] {
                let mut o = [0.0; 7];
                for i in 0..7 {
                    for j in 0..6 {
                        o[i] += A[i][j] * v[j];
                    }
                }
                o
            };
            let dot = |a: &[f64; 7], b: &[f64; 7]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
            let c2 = C.map(|c| c * c);
            let c3 = C.map(|c| c * c * c);
            let c4 = C.map(|c| c.powi(4));
            r.push(w.iter().sum::<f64>() - 1.0);
            r.push(dot(w, &C) - 0.5);
            if p >= 3 {
                r.push(dot(w, &c2) - 1.0 / 3.0);
                r.push(dot(w, &ac(&C)) - 1.0 / 6.0);
            }
            if p >= 4 {
                r.push(dot(w, &c3) - 0.25);
                let cac: [f64; 7] = std::array::from_fn(|i| C[i] * ac(&C)[i]);
                r.push(dot(w, &cac) - 1.0 / 8.0);
                r.push(dot(w, &ac(&c2)) - 1.0 / 12.0);
                r.push(dot(w, &ac(&ac(&C))) - 1.0 / 24.0);
            }
            if p >= 5 {
                r.push(dot(w, &c4) - 0.2);
                let c2ac: [f64; 7] = std::array::from_fn(|i| C[i] * C[i] * ac(&C)[i]);
                r.push(dot(w, &c2ac) - 1.0 / 10.0);
                let acac: [f64; 7] = std::array::from_fn(|i| ac(&C)[i] * ac(&C)[i]);
                r.push(dot(w, &acac) - 1.0 / 20.0);
                let cac2: [f64; 7] = std::array::from_fn(|i| C[i] * ac(&c2)[i]);
                r.push(dot(w, &cac2) - 1.0 / 15.0);
                r.push(dot(w, &ac(&c3)) - 1.0 / 20.0);
                let cacac: [f64; 7] = std::array::from_fn(|i| C[i] * ac(&ac(&C))[i]);
                r.push(dot(w, &cacac) - 1.0 / 30.0);
                let c_ac: [f64; 7] = std::array::from_fn(|i| C[i] * ac(&C)[i]);
                r.push(dot(w, &ac(&c_ac)) - 1.0 / 40.0);
                r.push(dot(w, &ac(&ac(&c2))) - 1.0 / 60.0);
                r.push(dot(w, &ac(&ac(&ac(&C)))) - 1.0 / 120.0);
            }
            r
        };
        for (i, r) in cond(&B, 5).iter().enumerate() {
            assert!(r.abs() < 1e-14, "b condition {i}: {r}");
        }
        for (i, r) in cond(&B_HAT, 4).iter().enumerate() {
            assert!(r.abs() < 1e-14, "b̂ condition {i}: {r}");
        }
        for i in 0..7 {
            assert!((E[i] - (B[i] - B_HAT[i])).abs() < 1e-15, "e{i}");
        }
        // FSAL: b equals the last row of A.
        for j in 0..6 {
            assert_eq!(B[j], A[6][j]);
        }
    }
}
