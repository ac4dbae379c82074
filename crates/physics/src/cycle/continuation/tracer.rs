//! The continuation's numerical pieces: G(u, p) and its derivatives, the corrector,
//! the tangent, the Hopf points of the equilibrium grid and the time run that finds a
//! first orbit.

use numerics::events::simulate;
use numerics::ode::Options;

use super::{ContinuationOptions, Hopf};
use crate::cycle::belt::{Belt, CycleError, HopfKind};
use crate::cycle::shoot::{find_orbit, orbit_of, revolution, Orbit};

/// The parameter's blocks, the range, the scales and the work done.
pub(super) struct Tracer<'a> {
    pub make: Box<dyn Fn(f64) -> Result<Belt, CycleError> + 'a>,
    pub opts: ContinuationOptions,
    pub lo: f64,
    pub hi: f64,
    /// Reach scale u_s [m].
    pub u_s: f64,
    pub revolutions: u32,
}

/// An orbit at (u, p) with G and ∂G/∂u.
#[derive(Clone, Copy, Debug)]
pub(super) struct Eval {
    pub g: f64,
    pub g_u: f64,
    pub orbit: Orbit,
}

impl Tracer<'_> {
    pub fn span(&self) -> f64 {
        self.hi - self.lo
    }

    pub fn belt(&self, p: f64) -> Result<Belt, CycleError> {
        (self.make)(p)
    }

    /// G(u, p), ∂G/∂u and the revolution.
    pub fn eval(&mut self, u: f64, p: f64) -> Result<Eval, CycleError> {
        let b = self.belt(p)?;
        let y_eq = b.equilibrium().displacement_m;
        self.revolutions += 1;
        let r = revolution(&b, y_eq + u, &self.opts.cycle)?;
        Ok(Eval {
            g: r.return_m - r.y0_m,
            g_u: r.map_slope - 1.0,
            orbit: orbit_of(r, 0),
        })
    }

    /// ∂G/∂p by a central difference, h = 10⁻⁷ of the range.
    pub fn g_p(&mut self, u: f64, p: f64) -> Result<f64, CycleError> {
        let h = 1e-7 * self.span();
        let gp = self.eval(u, p + h)?.g;
        let gm = self.eval(u, p - h)?.g;
        Ok((gp - gm) / (2.0 * h))
    }

    /// Newton's tolerance on G at reach u [m].
    pub fn tol(&self, u: f64) -> f64 {
        self.opts.cycle.newton_rtol * u.abs().max(1e-6 * self.u_s)
    }

    /// Newton's method on (G = 0, t·(Z − Z₀) = 0) from z0 (scaled tangent t): the
    /// orbit's (u, p), its evaluation and the iterations, or `None`.
    pub fn correct(&mut self, z0: (f64, f64), t: (f64, f64)) -> Option<(f64, f64, Eval, u32)> {
        let (us, ps) = (self.u_s, self.span());
        let (mut u, mut p) = z0;
        for it in 1..=8 {
            if !(u > 0.0) || p < self.lo - 0.5 * ps || p > self.hi + 0.5 * ps {
                return None;
            }
            let e = self.eval(u, p).ok()?;
            let arc = t.0 * (u - z0.0) / us + t.1 * (p - z0.1) / ps;
            if e.g.abs() <= self.tol(u) && arc.abs() < 1e-9 {
                return Some((u, p, e, it));
            }
            let gp = self.g_p(u, p).ok()?;
            // [[G_u u_s, G_p p_s], [t_U, t_Q]] (dU, dQ) = −(G, arc)
            let (a, b, c, d) = (e.g_u * us, gp * ps, t.0, t.1);
            let det = a * d - b * c;
            if det == 0.0 || !det.is_finite() {
                return None;
            }
            let du = (-e.g * d + b * arc) / det;
            let dq = (-a * arc + c * e.g) / det;
            u += du * us;
            p += dq * ps;
        }
        None
    }

    /// The unit tangent (in U, Q) at a point, oriented along `prev`.
    pub fn tangent(&mut self, u: f64, p: f64, e: &Eval, prev: (f64, f64)) -> Option<(f64, f64)> {
        let gp = self.g_p(u, p).ok()?;
        let (a, b) = (e.g_u * self.u_s, gp * self.span());
        let n = a.hypot(b);
        if n == 0.0 || !n.is_finite() {
            return None;
        }
        let mut t = (-b / n, a / n);
        if t.0 * prev.0 + t.1 * prev.1 < 0.0 {
            t = (-t.0, -t.1);
        }
        Some(t)
    }

    /// The orbit at p next to reach `u_guess` by Newton's method in u alone, as (u, orbit).
    pub fn newton_orbit_at(&mut self, p: f64, u_guess: f64) -> Option<(f64, Orbit)> {
        let b = self.belt(p).ok()?;
        let y_eq = b.equilibrium().displacement_m;
        let o = find_orbit(&b, y_eq + u_guess, &self.opts.cycle).ok()?;
        self.revolutions += o.iterations;
        Some((o.revolution.y0_m - y_eq, o))
    }

    /// The stick–slip orbit at p, if there is one: from reach `u_guess`, widened until a
    /// revolution sticks (larger orbits reach v_rel = 0); the stick forgets where it
    /// started, so that revolution's return y* is the orbit's point, which one more
    /// revolution confirms (returning to y*). Where the orbit's own arrival at v_rel = 0
    /// lies on the stick's limit (R = −μ_h N, a knife edge between sticking and slipping
    /// on), the confirming revolution starts 10⁻⁹ to 10⁻⁴ of the reach scale to either
    /// side, the nearest that sticks. Newton's method in u alone could land on a sliding orbit beside it.
    /// With LuGre, whose creep does not forget the start exactly, the creeping orbit is
    /// the one Newton's method finds from `u_guess` (P̃' ≈ 0 there: two revolutions).
    pub fn stick_orbit_at(&mut self, p: f64, u_guess: f64) -> Option<(f64, Orbit)> {
        let b = self.belt(p).ok()?;
        if b.block.friction.lugre().is_some() {
            return self
                .newton_orbit_at(p, u_guess)
                .filter(|(_, o)| o.has_stick());
        }
        let y_eq = b.equilibrium().displacement_m;
        let mut u = u_guess.max(1e-6 * self.u_s);
        for _ in 0..16 {
            self.revolutions += 1;
            let r = revolution(&b, y_eq + u, &self.opts.cycle).ok()?;
            if r.sticks > 0 {
                let y = r.return_m;
                let tol = self.tol(y - y_eq);
                let starts = std::iter::once(0.0).chain((0..6).flat_map(|i| {
                    let h = 10f64.powi(-9 + i) * self.u_s;
                    [-h, h]
                }));
                for d in starts {
                    self.revolutions += 1;
                    let r2 = revolution(&b, y + d, &self.opts.cycle).ok()?;
                    if r2.sticks > 0 && (r2.return_m - y).abs() <= tol {
                        return Some((y + d - y_eq, orbit_of(r2, 2)));
                    }
                }
                return None;
            }
            u *= 1.25;
        }
        None
    }

    /// p with G(u, p) = 0 at fixed u by the secant method from p0 and p1.
    pub fn solve_p(&mut self, u: f64, p0: f64, p1: f64) -> Option<(f64, Eval)> {
        let (mut a, mut b) = (p0, p1);
        let mut ga = self.eval(u, a).ok()?.g;
        for _ in 0..40 {
            let e = self.eval(u, b).ok()?;
            if e.g.abs() <= self.tol(u) {
                return Some((b, e));
            }
            if e.g == ga {
                return None;
            }
            let next = b - e.g * (b - a) / (e.g - ga);
            a = b;
            ga = e.g;
            b = next;
            if !b.is_finite() {
                return None;
            }
        }
        None
    }

    /// Hopf points of steady sliding on the grid (p, [`Belt::hopf_indicator`]), bisected
    /// to adjacent floating-point values.
    pub fn hopf_points(&self, grid: &[(f64, f64)]) -> Vec<Hopf> {
        let c_eff = |p: f64| self.belt(p).map(|b| b.hopf_indicator());
        let mut out = Vec::new();
        for w in grid.windows(2) {
            let ((p0, c0), (p1, c1)) = (w[0], w[1]);
            if (c0 < 0.0) == (c1 < 0.0) {
                continue;
            }
            let (mut a, mut b) = (p0, p1);
            for _ in 0..200 {
                let m = 0.5 * (a + b);
                if m <= a || m >= b {
                    break;
                }
                match c_eff(m) {
                    Ok(cm) if (cm < 0.0) == (c0 < 0.0) => a = m,
                    Ok(_) => b = m,
                    Err(_) => break,
                }
            }
            let p = 0.5 * (a + b);
            let Ok(belt) = self.belt(p) else { continue };
            let Some(lc) = belt.lyapunov_coefficient() else {
                continue;
            };
            let v = belt.speed_m_s();
            let kind = match belt.block.friction.lugre() {
                // By differences: degenerate where a is within ten times the change
                // that doubling their step makes.
                Some(l) => {
                    let err = belt
                        .lugre_lyapunov(l, 2e-3)
                        .map_or(f64::INFINITY, |a2| (a2 - lc).abs());
                    if lc.abs() <= 10.0 * err {
                        HopfKind::Degenerate
                    } else {
                        HopfKind::of(lc, 0.0)
                    }
                }
                None => {
                    let d = belt.block.friction.derivatives(v);
                    let scale = belt.block.normal_force_n / (16.0 * belt.block.mass_kg)
                        * (d[1].abs() / (v * v) + d[2].abs() / v + d[3].abs());
                    HopfKind::of(lc, scale)
                }
            };
            out.push(Hopf {
                value: p,
                kind,
                lyapunov_coefficient: lc,
                branch_kind: None,
            });
        }
        out
    }
}

/// The last crossing of the section, y [m], in a time run of `b` from `start` (y [m],
/// ẏ [m/s]) over 60 natural periods (with LuGre at least five times the creep's
/// loading time 2 N g_max/(k v_b), at most 2000 periods): the model driver,
/// independent of the shooting.
pub fn settled_section(b: &Belt, start: (f64, f64)) -> Option<f64> {
    let mut o = b.oscillator();
    o.y0_m = start.0;
    o.ydot0_m_s = start.1;
    o.mark_turning_points = true;
    let period = std::f64::consts::TAU / b.omega_rad_s();
    let opts = Options {
        rtol: 1e-9,
        atol: 1e-12,
        max_steps: 2_000_000,
        ..Options::default()
    };
    let duration = match b.block.friction.lugre() {
        Some(l) => {
            let load = 2.0 * b.block.normal_force_n * l.g_max()
                / (b.block.stiffness_n_m * b.speed_m_s().abs());
            (5.0 * load).clamp(60.0 * period, 2000.0 * period)
        }
        None => 60.0 * period,
    };
    let run = simulate(&o, duration, 1.0 / period, &opts).ok()?;
    let y_eq = b.equilibrium().displacement_m;
    run.events
        .iter()
        .rev()
        .find(|e| e.name == "y_max")
        .map(|e| e.state[0])
        .filter(|&y| y > y_eq)
}
