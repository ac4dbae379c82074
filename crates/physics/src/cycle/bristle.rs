//! One revolution of a LuGre block on its belt ([`crate::block::lugre`]), whose bristle
//! state makes the return map two-dimensional, and its reduction to the one-dimensional
//! map that the shooting and the continuation of [`super`] take.
//!
//! ```text
//! state        x = (y, ẏ, w),  w = σ₀ z;  section Σ: ẏ = 0 with ÿ < 0
//! return map   P(y₀, w₀) = (y₁, w₁) at the next crossing of Σ
//! monodromy    Φ' = J Φ, Φ(0) = I (3 × 3), J in closed form; no saltation: the vector
//!              field is continuous across v_rel = 0 (ż's |v_rel| has a kink, not a jump)
//! map slope    DP_ij = Φ_ij − f_i Φ_ẏj / f_ẏ,  i, j ∈ {y, w}  (the return time varies)
//! reduction    w*(y₀): P_w(y₀, w*) = w*, by Newton's method (DP_ww − 1);
//!              P̃(y₀) = P_y(y₀, w*(y₀)),  P̃' = DP_yy + DP_yw DP_wy / (1 − DP_ww)
//!              P̃(y₀) = y₀ ⇔ (y₀, w*) is a fixed point of P, and
//!              (1 − DP_ww)(P̃' − 1) = −det(DP − I): P̃' = 1 ⇔ a multiplier of P is 1
//! multipliers  the eigenvalues ρ₁, ρ₂ of DP; with the trivial one (the flow's direction,
//!              tr Φ − ρ₁ − ρ₂, 1 to the accuracy of Φ) they are Φ(T)'s
//! ```
//! The bristles forget their start within a few of their relaxation times σ₀|v|/g, so
//! DP_ww is small and w* is found in one to three revolutions from the steady bristle
//! state at the section, w = g(v_b). A 3-state flow can have what the 2-state static
//! block cannot: a real multiplier through −1 (period doubling) or a complex pair
//! through the unit circle (a torus); the continuation reports them.
//!
//! **Integration.** RODAS4 (L-stable: the bristles are stiff at most scales) on the
//! twelve states (x, Φ) with their Jacobian: ∂(JΦ)/∂Φ in closed form, ∂(JΦ)/∂x by central
//! differences of the closed-form J. The step is held below 1/32 of the natural period,
//! each accepted step probed at [`probe::PROBES`] points of its dense output as in
//! [`super::shoot`]; the section's crossing is bisected on the dense output, the state
//! there re-integrated from the step's start (the interpolant is only cubic) and
//! projected onto ẏ = 0 to first order. "Creep" is LuGre's stick: |v_rel| < 0.1 v_S
//! ([`STICK_FRACTION`]), timed by bisecting its band's edges.

use numerics::ode::{rosenbrock, Control, DenseStep, OdeSystem, Options};

use super::belt::{Belt, CycleError, CycleOptions};
use super::floquet::{eigenvalues_2x2, Multiplier};
use super::probe::{self, bisect};
use crate::block::oscillator::FrictionOscillator;
use crate::friction::lugre::{LuGre, STICK_FRACTION};

/// The bristles' part of a revolution of a LuGre block.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct BristleRevolution {
    /// The bristle state on the section at the start, w₀ = σ₀ z₀ [-] (the fixed point
    /// w*(y₀) of the bristles' return).
    pub w0: f64,
    /// The bristle deflection there, z₀ [m].
    pub z0_m: f64,
    /// |P_w(y₀, w₀) − w₀| after the last revolution [-].
    pub w_residual: f64,
    /// Revolutions integrated to find w₀.
    pub passes: u32,
    /// Φ(T) over (y [m], ẏ [m/s], w [-]), row-major.
    pub monodromy: [[f64; 3]; 3],
    /// DP over (y, w), row-major.
    pub map: [[f64; 2]; 2],
    /// The eigenvalues of DP, the larger in modulus first.
    pub map_multipliers: [Multiplier; 2],
    /// The trivial multiplier tr Φ − ρ₁ − ρ₂ [-] (1 to the accuracy of Φ).
    pub trivial_multiplier: f64,
    /// Time with |v_rel| < 0.1 v_S per revolution (LuGre's stick) [s].
    pub creep_time_s: f64,
    /// Entries into that band per revolution.
    pub creeps: u32,
}

/// Φ is integrated as κ Φ, κ = 10⁻⁶ (its equation is linear): the round-off of its
/// entries that are near zero beside large ones in their row (|Φ| reaches 10⁶ and more
/// while the block creeps) then stays below atol. At κ = 1 and 10⁻³, with atol = 10⁻¹³,
/// it held RODAS4 to steps of 10⁻¹⁶ s as the block entered its creep on the laboratory
/// belt; Φ's own accuracy is atol/κ + rtol |Φ| per step (10⁻⁷ absolute at the default
/// tolerances, which the trivial multiplier's distance from 1 shows).
const PHI_SCALE: f64 = 1e-6;

/// The flow (y, ẏ, w) with its variational equations Φ' = J Φ (Φ row-major in
/// states 3–11).
struct Flow {
    o: FrictionOscillator,
    l: LuGre,
    /// Difference steps of ∂J/∂x [state units].
    h: [f64; 3],
}

impl Flow {
    fn jac3(&self, x: &[f64]) -> [f64; 9] {
        let mut j = [0.0; 9];
        self.o.lugre_jacobian(&self.l, 0.0, x, &mut j);
        j
    }
}

impl OdeSystem for Flow {
    fn dim(&self) -> usize {
        12
    }

    fn rhs(&self, _t: f64, s: &[f64], ds: &mut [f64]) {
        self.o.lugre_rhs(&self.l, 0.0, &s[..3], &mut ds[..3]);
        let j = self.jac3(&s[..3]);
        for i in 0..3 {
            for c in 0..3 {
                ds[3 + 3 * i + c] = (0..3).map(|k| j[3 * i + k] * s[3 + 3 * k + c]).sum();
            }
        }
    }

    fn jacobian(&self, _t: f64, s: &[f64], jac: &mut [f64]) -> bool {
        let n = 12;
        jac.iter_mut().for_each(|x| *x = 0.0);
        let j = self.jac3(&s[..3]);
        for i in 0..3 {
            for k in 0..3 {
                jac[i * n + k] = j[3 * i + k];
                // ∂(JΦ)_ic/∂Φ_kc = J_ik.
                for c in 0..3 {
                    jac[(3 + 3 * i + c) * n + 3 + 3 * k + c] = j[3 * i + k];
                }
            }
        }
        // ∂(JΦ)_ic/∂x_m = Σ_k ∂J_ik/∂x_m Φ_kc.
        for m in 0..3 {
            let (mut xp, mut xm) = ([s[0], s[1], s[2]], [s[0], s[1], s[2]]);
            xp[m] += self.h[m];
            xm[m] -= self.h[m];
            let (jp, jm) = (self.jac3(&xp), self.jac3(&xm));
            for i in 0..3 {
                for c in 0..3 {
                    let d: f64 = (0..3)
                        .map(|k| (jp[3 * i + k] - jm[3 * i + k]) * s[3 + 3 * k + c])
                        .sum();
                    jac[(3 + 3 * i + c) * n + m] = d / (2.0 * self.h[m]);
                }
            }
        }
        true
    }

    fn time_derivative(&self, _t: f64, _s: &[f64], dfdt: &mut [f64]) -> bool {
        // The belt's speed is constant: the flow is autonomous.
        dfdt.iter_mut().for_each(|x| *x = 0.0);
        true
    }
}

/// One pass from (y₀, 0, w₀) back to the section.
#[derive(Clone, Copy, Debug)]
pub(super) struct Pass {
    /// (x, Φ) on the section.
    pub end: [f64; 12],
    /// ẋ there.
    pub f_end: [f64; 3],
    pub period_s: f64,
    pub v_max: f64,
    pub v_min: f64,
    pub y_min: f64,
    pub creep_time_s: f64,
    pub creeps: u32,
    pub steps: u32,
}

impl Pass {
    /// DP over (y, w) (module doc).
    fn map(&self) -> [[f64; 2]; 2] {
        let phi = |i: usize, j: usize| self.end[3 + 3 * i + j] / PHI_SCALE;
        let fv = self.f_end[1];
        let at = |i: usize, j: usize| {
            if fv != 0.0 {
                phi(i, j) - self.f_end[i] * phi(1, j) / fv
            } else {
                phi(i, j)
            }
        };
        [[at(0, 0), at(0, 2)], [at(2, 0), at(2, 2)]]
    }
}

/// The flow of the belt's LuGre block.
fn flow(belt: &Belt, l: &LuGre) -> Flow {
    let mut o = belt.oscillator();
    o.track_energy = false;
    let vb = belt.speed_m_s().abs();
    let u_s = vb / belt.omega_rad_s();
    Flow {
        o,
        l: *l,
        h: [
            1e-7 * u_s.max(1e-9),
            1e-7 * vb.min(l.stribeck_speed_m_s).max(1e-12),
            1e-7 * l.g_max(),
        ],
    }
}

/// Integrates one pass from (y₀, 0, w₀) to the section.
pub(super) fn pass(
    belt: &Belt,
    l: &LuGre,
    y0_m: f64,
    w0: f64,
    o: &CycleOptions,
) -> Result<Pass, CycleError> {
    let sys = flow(belt, l);
    let vb = belt.speed_m_s();
    let period_n = std::f64::consts::TAU / belt.omega_rad_s();
    let t_max = f64::from(o.max_periods) * period_n;
    let opts = Options {
        rtol: o.rtol,
        atol: o.atol,
        h_max: Some(period_n / 32.0),
        max_steps: 400_000,
        ..Options::default()
    };
    let band = STICK_FRACTION * l.stribeck_speed_m_s;
    let eps = 1e-10 * vb.abs().max(1e-6);
    let mut s0 = [0.0; 12];
    s0[0] = y0_m;
    s0[2] = w0;
    for i in 0..3 {
        s0[3 + 4 * i] = PHI_SCALE;
    }
    let accel = |s: &[f64; 3]| {
        let mut d = [0.0; 3];
        sys.o.lugre_rhs(&sys.l, 0.0, s, &mut d);
        d[1]
    };
    let creeping = |v: f64| (vb - v).abs() < band;
    let (mut v_max, mut v_min, mut y_min) = (0.0f64, 0.0f64, y0_m);
    let (mut creep_time, mut creeps) = (0.0, 0u32);
    let mut creep_since: Option<f64> = creeping(0.0).then_some(0.0);
    let mut armed = false;
    let mut hit: Option<(f64, f64, [f64; 12])> = None; // (step start, section time, state at start)
    let mut steps = 0u32;
    let mut last: Option<(f64, f64, f64, f64)> = None; // (t, y, v, a)
    let out = rosenbrock::integrate(&sys, 0.0, &s0, t_max, &opts, |d: &DenseStep<'_>| {
        steps += 1;
        let at = |t: f64| {
            let x = [d.component(0, t), d.component(1, t), d.component(2, t)];
            (x[0], x[1], accel(&x))
        };
        let mut prev = probe::first(d, last, at);
        for t in probe::times(d) {
            let (y, v, a) = at(t);
            let (tp, _, vp, ap) = prev;
            if (ap > 0.0) != (a > 0.0) {
                let te = bisect(|s| at(s).2, tp, t);
                let ve = d.component(1, te);
                v_max = v_max.max(ve);
                v_min = v_min.min(ve);
            }
            if vp < 0.0 && v >= 0.0 {
                let tm = bisect(|s| d.component(1, s), tp, t);
                y_min = y_min.min(d.component(0, tm));
            }
            if armed && vp > 0.0 && v <= 0.0 {
                let te = bisect(|s| -d.component(1, s), tp, t);
                let mut start = [0.0; 12];
                d.eval(d.t0, &mut start);
                if let Some(t0) = creep_since.take() {
                    creep_time += te - t0;
                }
                hit = Some((d.t0, te, start));
                return Control::Stop;
            }
            // The creep band's edges.
            let (cp, c) = (creeping(vp), creeping(v));
            if cp != c {
                let g = |s: f64| (vb - d.component(1, s)).abs() - band;
                let te = bisect(g, tp, t);
                if c {
                    creep_since = Some(te);
                    creeps += 1;
                } else if let Some(t0) = creep_since.take() {
                    creep_time += te - t0;
                }
            }
            v_max = v_max.max(v);
            v_min = v_min.min(v);
            y_min = y_min.min(y);
            if v > eps {
                armed = true;
            }
            prev = (t, y, v, a);
        }
        last = Some(prev);
        Control::Continue
    })
    .map_err(CycleError::Ode)?;
    let Some((t0, te, start)) = hit else {
        return Err(CycleError::NoReturn {
            y0_m,
            time_s: out.t.max(t_max),
            periods: o.max_periods,
        });
    };
    // The state on the section: integrated from the step's start (the dense output is
    // only cubic), then moved along the flow onto ẏ = 0.
    let mut end = start;
    if te > t0 {
        let o2 = Options {
            h_max: None,
            ..opts
        };
        let r = rosenbrock::integrate(&sys, t0, &start, te, &o2, |_| Control::Continue)
            .map_err(CycleError::Ode)?;
        steps += r.stats.accepted;
        end.copy_from_slice(&r.y);
    }
    let mut f = [0.0; 3];
    sys.o.lugre_rhs(&sys.l, 0.0, &end[..3], &mut f);
    let mut t_end = te;
    if f[1] != 0.0 {
        let dt = -end[1] / f[1];
        for (e, fi) in end[..3].iter_mut().zip(f) {
            *e += fi * dt;
        }
        t_end += dt;
        sys.o.lugre_rhs(&sys.l, 0.0, &end[..3], &mut f);
    }
    Ok(Pass {
        end,
        f_end: f,
        period_s: t_end,
        v_max,
        v_min,
        y_min,
        creep_time_s: creep_time,
        creeps,
        steps,
    })
}

/// The eigenvalues of the 2 × 2 map, the larger in modulus first.
fn map_eigenvalues(m: &[[f64; 2]; 2]) -> [Multiplier; 2] {
    let mut e = eigenvalues_2x2(m);
    if e[1].abs() > e[0].abs() {
        e.swap(0, 1);
    }
    e
}

/// The reduced revolution from y₀ (module doc): the bristles' fixed point w*(y₀), then
/// P̃(y₀), P̃' and the multipliers. Returns the last pass, its bristle part and P̃(y₀),
/// P̃'.
pub(super) fn reduced(
    belt: &Belt,
    l: &LuGre,
    y0_m: f64,
    o: &CycleOptions,
) -> Result<(Pass, BristleRevolution, f64, f64), CycleError> {
    let vb = belt.speed_m_s();
    let mut w = vb.signum() * l.g(vb);
    let tol = 10.0 * (o.rtol * l.g_max() + o.atol);
    let mut passes = 0u32;
    loop {
        let p = pass(belt, l, y0_m, w, o)?;
        passes += 1;
        let dp = p.map();
        let res = p.end[2] - w;
        let slope = dp[1][1] - 1.0;
        // Newton's step for w, and P_y moved by it to first order.
        let dw = if slope != 0.0 { -res / slope } else { res };
        if res.abs() <= tol || passes >= 8 {
            if res.abs() > 1e3 * tol {
                return Err(CycleError::NoConvergence {
                    iterations: passes,
                    residual_m: res.abs() / l.sigma0_1_m,
                });
            }
            let ret = p.end[0] + dp[0][1] * dw;
            let red = if slope != 0.0 {
                dp[0][0] - dp[0][1] * dp[1][0] / slope
            } else {
                dp[0][0]
            };
            let ev = map_eigenvalues(&dp);
            let phi = |k: usize| p.end[3 + k] / PHI_SCALE;
            let tr = phi(0) + phi(4) + phi(8);
            let mono = [
                [phi(0), phi(1), phi(2)],
                [phi(3), phi(4), phi(5)],
                [phi(6), phi(7), phi(8)],
            ];
            let b = BristleRevolution {
                w0: w,
                z0_m: w / l.sigma0_1_m,
                w_residual: res.abs(),
                passes,
                monodromy: mono,
                map: dp,
                map_multipliers: ev,
                trivial_multiplier: tr - ev[0].re - ev[1].re,
                creep_time_s: p.creep_time_s,
                creeps: p.creeps,
            };
            return Ok((p, b, ret, red));
        }
        w += dw;
        // The bristles' bound |w| ≤ g_max.
        w = w.clamp(-l.g_max(), l.g_max());
    }
}
