//! An exact step for linear phases: the propagator of x' = A x + b u(t) instead of
//! DOPRI5's stages.
//!
//! ```text
//! x' = A x + b u(t),   A ∈ ℝⁿˣⁿ and b ∈ ℝⁿ constant over the phase, u smooth
//! x(t₀+τ) = Φ(τ) x(t₀) + Σ_{j=0}^{3} G_j(τ) u⁽ʲ⁾(t₀)           exact where u is a cubic
//! exp(M τ) = [Φ(τ) G(τ); 0 P(τ)],  M = [A  b e₀ᵀ; 0  S],  S w = (w₁, w₂, w₃, 0)      [1]
//! exp by Taylor's series of degree 18 after scaling M τ to ‖·‖₁ ≤ ½, then squaring [2]
//! forcing steps [t_a, t_b] of J output intervals: u replaced by its cubic Hermite
//!   interpolant H from u, u' at both ends; |u − H| ≤ (t_b − t_a)⁴ max|u⁗| / 384,
//!   largest at the midpoint, so e = |u(t_mid) − H(t_mid)| measures it, and
//!   ¼ (t_b − t_a) |u'(t_mid) − H'(t_mid)| (zero to leading order) guards e against
//!   a forcing that aliases onto the three points                               [3]
//!   accepted if ‖b‖∞ e (t_b − t_a) ≤ 10⁻² (atol + rtol ‖x‖∞) or e is within 16 ulps of
//!   |u| (rounding, below which no cubic through u's values can go); J doubles to 64 while
//!   e is 32× inside that, halves on a rejection; a rejection at J = 1 hands the rest
//!   of the segment back to DOPRI5 (`Outcome::t < t_end`, not stopped)
//! emitted steps: where ρ(A) h ≤ θ = min(0.3, (rtol / 3·10⁻⁴)^⅕), one per output
//!   interval h with DOPRI5's quartic dense output [4] through x₀, x₁, τ x₀', τ x₁',
//!   τ² x₀''/2, which errs by at most max θ³(1−θ)²/5! τ⁵ |x⁽⁵⁾| ≤ 3·10⁻⁴ (ρτ)⁵ |x| ≤
//!   rtol |x| (a priori). Elsewhere τ = h / 2^m, each with DOPRI5's quartic dense
//!   output [4] through x₀, x₁, τ x₀', τ x₁' (exact derivatives of the system under H)
//!   and the exact x(½); the exact x at a quarter of the step checks it:
//!   |p(¼) − x(¼)| ≤ ½ (atol + (rtol + 256 ε) |x|) in every component (the ulps: the
//!   interpolant's own rounding), else m + 1 (to m = 16;
//!   finer hands the segment to DOPRI5). m starts a level below the last interval's,
//!   so the steps are long where the vibration has died and short where it rings.
//!   A sample on an output time is a step's end, so samples carry the propagator's
//!   accuracy; events are located on the checked interpolant
//! budget: the steps beyond one per output interval count against `max_steps`
//! ```
//! So the computed record is the exact solution of the system under the piecewise
//! cubic H (to rounding, which adds about √(steps) ulps), and it is as close to the
//! true one as H is to u. For the paper's block (μ at the wheel speed, u = μ(v_w(t)) N)
//! the forcing steps grow to 64 output intervals with e below 10⁻¹⁴ N.
//!
//! References:
//! 1. C. F. Van Loan, "Computing integrals involving the matrix exponential", IEEE
//!    Trans. Automatic Control 23 (1978) 395–404, Theorem 1 (the block-triangular
//!    exponential).
//! 2. C. Moler, C. Van Loan, "Nineteen dubious ways to compute the exponential of a
//!    matrix, twenty-five years later", SIAM Review 45 (2003) 3–49, methods 1 and 3.
//! 3. C. de Boor, *A Practical Guide to Splines*, rev. ed., Springer 2001, ch. IV
//!    (cubic Hermite interpolation, its error).
//! 4. E. Hairer, S. P. Nørsett, G. Wanner, *Solving Ordinary Differential Equations I*,
//!    2nd ed., Springer 1993, §II.6 (the dense output's form).

use super::{Control, DenseStep, Options, Outcome, Stats};
use crate::error::OdeError;

mod propagator;

pub use propagator::{expm, Propagator};
use propagator::{Arrays, Cubic};

/// The forcing's interpolation error allowed per forcing step, as a fraction of a
/// DOPRI5 local error (atol + rtol ‖x‖∞).
const FORCING_TOLERANCE: f64 = 1e-2;
/// The state sizes the exact step takes: the block's slip and stick (2), and room for a
/// 4-state linear phase. Another size takes DOPRI5 ([`ExactStepper::takes`]).
pub const SIZES: [usize; 2] = [2, 4];
/// Largest state the exact step takes.
pub const MAX_DIM: usize = 4;
/// Finest level: 2^16 emitted steps per output interval (finer hands over to DOPRI5).
const MAX_LEVEL: usize = 16;
/// The dense output's error at a quarter of a step, in units of atol + rtol |x|.
const DENSE_TOLERANCE: f64 = 0.5;
/// Most output intervals in one forcing step.
const MAX_FORCING_INTERVALS: usize = 64;

/// The equations of a linear phase, x' = A x + b u(t) (A and b constant over it).
#[derive(Clone, Debug, PartialEq)]
pub struct LinearPhase {
    /// A, row-major, n × n [1/time units].
    pub a: Vec<f64>,
    /// b, n [state units per unit of u and time].
    pub b: Vec<f64>,
}

impl LinearPhase {
    /// Dimension n.
    pub fn dim(&self) -> usize {
        self.b.len()
    }

    /// Largest |λ| of A [1/time units] (nalgebra's Schur form).
    fn spectral_radius(&self) -> f64 {
        let n = self.dim();
        let m = nalgebra::DMatrix::from_row_slice(n, n, &self.a);
        m.complex_eigenvalues()
            .iter()
            .map(|z| z.norm())
            .fold(0.0, f64::max)
    }
}

/// The exact stepper of one linear phase, with its propagators kept across restarts.
#[derive(Clone, Debug)]
pub struct ExactStepper {
    lin: LinearPhase,
    /// ρ(A) [1/time units].
    rho: f64,
    /// The propagators of the regular output interval's levels (kept for the run).
    regular: Vec<Propagator>,
    /// Those of partial output intervals (the latest few).
    partial: Vec<Propagator>,
}

impl ExactStepper {
    /// The stepper of `lin`.
    pub fn new(lin: LinearPhase) -> Self {
        ExactStepper {
            rho: lin.spectral_radius(),
            lin,
            regular: Vec::new(),
            partial: Vec::new(),
        }
    }

    /// The phase it steps.
    pub fn phase(&self) -> &LinearPhase {
        &self.lin
    }

    /// Whether the exact step takes a phase of `n` states ([`SIZES`]).
    pub fn takes(n: usize) -> bool {
        SIZES.contains(&n)
    }

    /// Whether the exact step is the cheaper at `opts`' accuracy and this output rate
    /// ([`super::LinearStep::Auto`]): rtol ≤ 10⁻⁸ or ρ(A)/f_s > 3.3.
    pub fn pays(&self, opts: &Options, sample_rate_hz: f64) -> bool {
        opts.rtol <= 1e-8 || self.rho / sample_rate_hz > 3.3
    }

    fn propagator(&mut self, tau: f64, regular: bool) -> &Propagator {
        if regular {
            let i = match self.regular.iter().position(|p| p.tau == tau) {
                Some(i) => i,
                None => {
                    self.regular.push(Propagator::new(&self.lin, tau));
                    self.regular.len() - 1
                }
            };
            return &self.regular[i];
        }
        if let Some(i) = self.partial.iter().position(|p| p.tau == tau) {
            return &self.partial[i];
        }
        if self.partial.len() >= 4 {
            self.partial.remove(0);
        }
        self.partial.push(Propagator::new(&self.lin, tau));
        &self.partial[self.partial.len() - 1]
    }

    /// Integrates from `t0` (state `y0`) to `t_end`, emitting steps that end on every
    /// output time k / `sample_rate_hz` in (t0, t_end] and at t_end, with `forcing`
    /// giving (u, du/dt) at a time. Returns early, not stopped, where the forcing is
    /// not resolved on one output interval: DOPRI5 takes the rest (module doc). For
    /// n in [`SIZES`] (an error otherwise; the driver asks [`ExactStepper::takes`] first
    /// and takes DOPRI5 for another size).
    #[allow(clippy::too_many_arguments)]
    pub fn integrate<U, F>(
        &mut self,
        forcing: U,
        t0: f64,
        y0: &[f64],
        t_end: f64,
        sample_rate_hz: f64,
        opts: &Options,
        observer: F,
    ) -> Result<Outcome, OdeError>
    where
        U: Fn(f64) -> (f64, f64),
        F: FnMut(&DenseStep<'_>) -> Control,
    {
        if y0.len() != self.lin.dim() {
            return Err(OdeError::Options("y0 has the wrong length"));
        }
        if !(t_end > t0) || !t0.is_finite() || !t_end.is_finite() {
            return Err(OdeError::Options("t_end must be finite and after t0"));
        }
        if !(sample_rate_hz > 0.0 && sample_rate_hz.is_finite()) {
            return Err(OdeError::Options("the sample rate must be finite and > 0"));
        }
        let a = (forcing, t0, y0, t_end, sample_rate_hz, opts, observer);
        // Fixed sizes let the compiler unroll the small products (as for DOPRI5).
        // Only the sizes of SIZES are compiled: each size is a copy of `run` for every
        // model and observer (26 copies, 246 KiB of the page's code, when all of 1–8 were).
        match y0.len() {
            2 => self.run::<2, U, F>(a),
            4 => self.run::<4, U, F>(a),
            _ => Err(OdeError::Options("the exact step takes 2 or 4 states")),
        }
    }

    #[allow(clippy::type_complexity)]
    fn run<const N: usize, U, F>(
        &mut self,
        (forcing, t0, y0, t_end, sample_rate_hz, opts, mut observer): (
            U,
            f64,
            &[f64],
            f64,
            f64,
            &Options,
            F,
        ),
    ) -> Result<Outcome, OdeError>
    where
        U: Fn(f64) -> (f64, f64),
        F: FnMut(&DenseStep<'_>) -> Control,
    {
        let grid = |k: f64| k / sample_rate_hz;
        let h = 1.0 / sample_rate_hz;
        let b_norm = self.lin.b.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        let a: [[f64; N]; N] =
            std::array::from_fn(|i| std::array::from_fn(|j| self.lin.a[i * N + j]));
        let b: [f64; N] = std::array::from_fn(|i| self.lin.b[i]);
        let apply = |x: &[f64; N], u: f64| -> [f64; N] {
            std::array::from_fn(|i| {
                let mut s = b[i] * u;
                for j in 0..N {
                    s += a[i][j] * x[j];
                }
                s
            })
        };
        let mut stats = Stats::default();
        let mut x: [f64; N] = std::array::from_fn(|i| y0[i]);
        let mut t = t0;
        // The segment's ends are read from inside (a kink of u, such as the wheel
        // stopping, sits on one); max/min, as clamp would panic on a span of under
        // two ulps (the driver gives none).
        let inside = |t: f64| forcing(t.max(t0.next_up()).min(t_end.next_down()));
        let mut ua = inside(t0);
        // Output intervals per forcing step, and the level m (2^m emitted steps per
        // output interval) the last interval needed.
        let mut j_force = 16usize;
        let mut level = 0usize;
        let mut k_next = (t0 * sample_rate_hz).floor() + 1.0;
        while grid(k_next) <= t0 {
            k_next += 1.0;
        }
        while grid(k_next - 1.0) > t0 {
            k_next -= 1.0;
        }
        let mut f0 = apply(&x, ua.0);
        // Where ρ h ≤ θ the a-priori bound holds the one-step quartic (module doc).
        let theta = (opts.rtol / 3e-4).powf(0.2).min(0.3);
        let fast = Arrays::<N>::of(self.propagator(h, true));
        // Φ and G of the regular interval's steps at each level, as arrays.
        let mut regular: Vec<Option<Arrays<N>>> = Vec::new();
        // The emitted steps of one output interval: (t₀, t₁, rcont).
        let mut pending: Vec<(f64, f64, [[f64; N]; 5])> = Vec::new();
        while t < t_end {
            // The forcing step: to the J-th output time ahead, or t_end.
            let mut tb_k = k_next + (j_force - 1) as f64;
            let mut tb = grid(tb_k).min(t_end);
            let (cubic, ub) = loop {
                let l = tb - t;
                let ub = inside(tb);
                let cubic = Cubic::hermite(l, ua, ub);
                // u and u' at the midpoint: H's derivative error vanishes there to
                // leading order, so a slope that disagrees is a forcing the cubic
                // missed (one that aliases onto the three points' values).
                let mid = inside(t + 0.5 * l);
                let hm = cubic.derivatives(0.5 * l);
                let e = (mid.0 - hm[0]).abs().max(0.25 * l * (mid.1 - hm[1]).abs());
                let scale = x.iter().fold(0.0f64, |a, v| a.max(v.abs()));
                let tol = FORCING_TOLERANCE * (opts.atol + opts.rtol * scale);
                // Resolved to the tolerance, or to the rounding of u itself (H is
                // built from u's values, so e cannot fall below their last bits).
                let noise = 16.0 * f64::EPSILON * ua.0.abs().max(ub.0.abs()).max(mid.0.abs());
                if b_norm * e * l <= tol || e <= noise {
                    if b_norm * e * l * 32.0 <= tol && tb < t_end {
                        j_force = (2 * j_force).min(MAX_FORCING_INTERVALS);
                    }
                    break (cubic, ub);
                }
                if j_force == 1 || tb_k <= k_next {
                    // Not resolved on one output interval: DOPRI5 goes on from here.
                    return Ok(Outcome {
                        t,
                        y: x.to_vec(),
                        stats,
                        stopped: false,
                    });
                }
                j_force = (j_force / 2).max(1);
                tb_k = k_next + (j_force - 1) as f64;
                tb = grid(tb_k).min(t_end);
            };
            let ta = t;
            while t < tb {
                let g_next = grid(k_next);
                let t_out = g_next.min(tb);
                let len = t_out - t;
                if !(len > 0.0) {
                    k_next += 1.0;
                    continue;
                }
                // The regular interval's nominal length (it differs from 1/f_s by
                // rounding only), so that its propagators are computed once a level.
                let regular_len = (len - h).abs() <= 1e-9 * h;
                let nominal = if regular_len { h } else { len };
                if regular_len && self.rho * h <= theta {
                    // One step, and a quartic whose error the a-priori bound holds:
                    // through x₀, x₁, τ x₀', τ x₁', τ² x₀''/2 it errs by at most
                    // max θ³(1−θ)²/5! τ⁵ |x⁽⁵⁾| ≤ 3·10⁻⁴ (ρτ)⁵ |x| ≤ rtol |x|.
                    let c = cubic.derivatives(t - ta);
                    let x1 = fast.apply(&x, &c);
                    let f1 = apply(&x1, cubic.derivatives(t_out - ta)[0]);
                    let s0 = apply(&f0, c[1]);
                    let hs = h;
                    let mut rcont = [0.0; 5 * MAX_DIM];
                    for i in 0..N {
                        let r1 = x1[i] - x[i];
                        let r2 = hs * f0[i] - r1;
                        let r3 = r1 - r2 - hs * f1[i];
                        rcont[i] = x[i];
                        rcont[N + i] = r1;
                        rcont[2 * N + i] = r2;
                        rcont[3 * N + i] = r3;
                        rcont[4 * N + i] = 0.5 * hs * hs * s0[i] + r2 - r3;
                    }
                    stats.exact_steps += 1;
                    let control = observer(&DenseStep {
                        t0: t,
                        h: t_out - t,
                        n: N,
                        rcont: &rcont[..5 * N],
                    });
                    x = x1;
                    f0 = f1;
                    t = t_out;
                    if control == Control::Stop {
                        return Ok(Outcome {
                            t,
                            y: x.to_vec(),
                            stats,
                            stopped: true,
                        });
                    }
                    if t_out >= g_next {
                        k_next += 1.0;
                    }
                    continue;
                }
                // The interval at the coarsest level whose dense output passes the
                // quarter-step test; a level finer while it does not.
                let mut m = level.saturating_sub(1);
                let worst = loop {
                    if m > MAX_LEVEL {
                        return Ok(Outcome {
                            t,
                            y: x.to_vec(),
                            stats,
                            stopped: false,
                        });
                    }
                    let parts = 1usize << m;
                    if parts > 1 {
                        // The level is refused before it would pass the budget, so
                        // the error's count stays within it.
                        let more = (parts - 1) as u32;
                        if stats.exact_substeps.saturating_add(more) > opts.max_steps {
                            return Err(OdeError::StepBudget {
                                max_steps: opts.max_steps,
                                exact_substeps: stats.exact_substeps,
                                t_s: t,
                                t_end_s: t_end,
                            });
                        }
                        stats.exact_substeps += more;
                    }
                    let tau = nominal / parts as f64;
                    // Φ, G over τ, τ/2 and τ/4: levels m, m + 1 and m + 2.
                    let [full, half, quarter] = if regular_len {
                        while regular.len() < m + 3 {
                            regular.push(None);
                        }
                        for (l, slot) in regular.iter_mut().enumerate().skip(m).take(3) {
                            if slot.is_none() {
                                let p = self.propagator(h / (1usize << l) as f64, true);
                                *slot = Some(Arrays::of(p));
                            }
                        }
                        match (regular[m], regular[m + 1], regular[m + 2]) {
                            (Some(f), Some(hh), Some(q)) => [f, hh, q],
                            _ => unreachable!("the three levels were just filled"),
                        }
                    } else {
                        [1.0, 0.5, 0.25].map(|f| Arrays::of(self.propagator(f * tau, false)))
                    };
                    pending.clear();
                    let (mut xp, mut fp, mut tp) = (x, f0, t);
                    let mut worst = 0.0f64;
                    let piece = len / parts as f64;
                    for p in 0..parts {
                        let t_p1 = if p + 1 == parts {
                            t_out
                        } else {
                            t_out - (parts - p - 1) as f64 * piece
                        };
                        let c = cubic.derivatives(tp - ta);
                        let x1 = full.apply(&xp, &c);
                        let xm = half.apply(&xp, &c);
                        let xq = quarter.apply(&xp, &c);
                        let u1 = cubic.derivatives(t_p1 - ta)[0];
                        let f1 = apply(&x1, u1);
                        // The derivatives scale by the propagation's own step, not by
                        // t₁ − t₀: at t ≈ 0.15 s the times' last bits are 3·10⁻¹⁷ s, a
                        // part in 10⁸ of a 1.5 ns step.
                        let hs = tau;
                        let mut r = [[0.0; N]; 5];
                        for i in 0..N {
                            // p(θ) = r₀ + θ r₁ + θ(1−θ) r₂ + θ²(1−θ) r₃ + θ²(1−θ)² r₄ through
                            // x₀, x₁, τ x₀', τ x₁' and the exact x(½).
                            let r1 = x1[i] - xp[i];
                            let r2 = hs * fp[i] - r1;
                            let r3 = r1 - r2 - hs * f1[i];
                            let r4 = 16.0 * (xm[i] - xp[i] - 0.5 * r1 - 0.25 * r2 - 0.125 * r3);
                            r[0][i] = xp[i];
                            r[1][i] = r1;
                            r[2][i] = r2;
                            r[3][i] = r3;
                            r[4][i] = r4;
                            // p(¼) against the exact x(¼).
                            let pq =
                                xp[i] + 0.25 * r1 + 0.1875 * r2 + 0.046875 * r3 + 0.03515625 * r4;
                            // The tolerance, with a floor at the rounding of the
                            // interpolant's own construction (256 ulps).
                            let big = xp[i].abs().max(x1[i].abs());
                            let sc = opts.atol + (opts.rtol + 256.0 * f64::EPSILON) * big;
                            worst = worst.max((pq - xq[i]).abs() / sc);
                        }
                        pending.push((tp, t_p1, r));
                        xp = x1;
                        fp = f1;
                        tp = t_p1;
                    }
                    if worst <= DENSE_TOLERANCE {
                        break worst;
                    }
                    m += 1;
                };
                // Next interval: try a level coarser where this one passed with room
                // (the interpolant's error grows as τ⁵: 32× a level).
                level = if worst * 32.0 <= DENSE_TOLERANCE {
                    m
                } else {
                    m + 1
                };
                for &(tp0, tp1, r) in &pending {
                    let mut rcont = [0.0; 5 * MAX_DIM];
                    for (row, v) in r.iter().enumerate() {
                        rcont[row * N..(row + 1) * N].copy_from_slice(v);
                    }
                    stats.exact_steps += 1;
                    let step = DenseStep {
                        t0: tp0,
                        h: tp1 - tp0,
                        n: N,
                        rcont: &rcont[..5 * N],
                    };
                    let control = observer(&step);
                    x = std::array::from_fn(|i| r[0][i] + r[1][i]);
                    t = tp1;
                    if control == Control::Stop {
                        return Ok(Outcome {
                            t,
                            y: x.to_vec(),
                            stats,
                            stopped: true,
                        });
                    }
                }
                if let Some(&(_, _, r)) = pending.last() {
                    x = std::array::from_fn(|i| r[0][i] + r[1][i]);
                }
                f0 = apply(&x, cubic.derivatives(t - ta)[0]);
                if t_out >= g_next {
                    k_next += 1.0;
                }
            }
            ua = ub;
            if !x.iter().all(|v| v.is_finite()) {
                return Err(OdeError::NonFinite { t_s: t });
            }
        }
        Ok(Outcome {
            t: t_end,
            y: x.to_vec(),
            stats,
            stopped: false,
        })
    }
}
