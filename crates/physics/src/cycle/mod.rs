//! Steady states of the block on a belt: steady sliding, the periodic orbits around it
//! (limit cycles, with and without stick), their Floquet multipliers, the Hopf point
//! where they are born and its type, and their continuation in a parameter.
//!
//! ```text
//! m ÿ + c ẏ + k y = F,   v_rel = v_b − ẏ,   v_b constant (the belt, WheelMotion::Constant)
//! slip (d = sgn v_rel):  F = d μ(v_s) N,    v_s = v_rel or v_b (FrictionSpeed)
//! stick:                 ẏ = v_b, F = R = c v_b + k y, while |R| ≤ μ_h N
//! steady sliding         ẏ = 0,  y* = μ(v_b) N / k
//!   linearised           m δÿ + (c + s N μ'(v_b)) δẏ + k δy = 0,  s = 1 (v_s = v_rel), 0
//! section Σ              ẏ = 0 with ÿ < 0 (y > y*): every orbit round y* crosses it once
//!                        per period, at its largest y
//! return map             P: y₀ ↦ y at the next crossing of Σ;  orbit ⇔ P(y₀) = y₀
//! ```
//!
//! **Shooting.** An orbit is a fixed point of P, found by Newton's method on
//! G(y₀) = P(y₀) − y₀ with G' = P' − 1. One revolution is integrated phase by phase
//! (DOPRI5 with rtol 10⁻¹⁰ by default; the stick phase in closed form, y growing at v_b
//! until R reaches μ_h N) together with the variational equations Φ' = J Φ, Φ(0) = I, and
//! at every phase change Φ is multiplied by the saltation matrix [1, 2]
//! ```text
//! S = I + (f⁺ − f⁻) nᵀ / (nᵀ f⁻)        n: the switching surface's normal
//! slip → stick  (n = (0, 1)):  S = [[1, 0], [0, 0]]         the stick forgets ẏ
//! stick → slip  (n = (k, 0)):  S = [[1, 0], [a⁺/v_b, 1]]    a⁺ = ÿ just after
//! slip → slip   (reversal):    S = [[1, 0], [0, a⁺/a⁻]]
//! ```
//! so that Φ(T) is the monodromy matrix M of the orbit. One multiplier is 1 (the
//! direction along the flow); the other equals P'(y₀) = M₀₀ − (ẏ/ÿ) M₁₀ at the return
//! (ẏ = 0 there, so P' = M₀₀): an orbit with a stick has P' = 0 exactly, its states
//! collapsed onto one. The orbit is stable where |P'| < 1.
//!
//! **No period doubling, no torus.** The block has two states; its flow is planar and
//! orbits cannot cross, so P is monotone (P' ≥ 0) and the only ways a cycle of this
//! model changes are folds (P' = 1) and grazing, where a sliding orbit first touches
//! v_rel = 0 and acquires a stick. The continuation still checks for a multiplier through
//! −1 and a complex pair through the unit circle (a more-state model would show them);
//! here it reports none, as it must.
//!
//! **LuGre** ([`bristle`]). The bristle state w = σ₀ z is a third coordinate: the return
//! map P(y₀, w₀) is two-dimensional. It is reduced to y₀ by solving the bristles' own
//! return w*(y₀) first (Newton's method, one to three revolutions: the bristles forget
//! fast), so that P̃(y₀) = P_y(y₀, w*(y₀)) takes the shooting and the continuation
//! here unchanged; P̃' = 1 exactly where P has a multiplier 1, and the orbit's
//! stability is read from both of DP's multipliers (a 3-state flow can also double its
//! period or shed a torus: the continuation reports both). The flow is continuous
//! across v_rel = 0, so there is no saltation; the contact has no discrete stick, and an
//! orbit "sticks" where it creeps, |v_rel| < 0.1 v_S. Steady sliding's stability is the
//! cubic's ([`stability::lugre`]), the Hopf point where its complex pair crosses, and
//! the first Lyapunov coefficient comes from Kuznetsov's projection formula on
//! (y, ẏ, w) with differences for the multilinear forms ([`normal_form`]). Where a
//! growing cycle reaches the creep its multiplier grows without bound (a slightly
//! larger orbit creeps and forgets its start): the smooth counterpart of grazing, where
//! the continuation stops the sliding branch once the multiplier passes 10³.
//!
//! **The Hopf point.** Where c + N μ'(v_b) = 0 (μ at v_rel) steady sliding loses
//! stability in a pair λ = ±iω, ω = √(k/m). Written as ẋ = −ω y + f(x, y), ẏ = ω x with
//! x = δẏ, y = ω δy and f(x) = (−c x + N (μ(v_b − x) − μ(v_b)))/m, the first Lyapunov
//! coefficient [3, Eq. (3.4.11)] is
//! ```text
//! a = (1/16) [f_xxx + f_xyy + g_xxy + g_yyy]
//!   + (1/(16ω)) [f_xy (f_xx + f_yy) − g_xy (g_xx + g_yy) − f_xx g_xx + f_yy g_yy]
//!   = f_xxx / 16 = −N μ'''(v_b) / (16 m)     [s/m²]   (g = 0, f depends on x only)
//! ```
//! the radial equation of the normal form being ṙ = α r + a r³ in the velocity amplitude
//! r [m/s], α = −(c + N μ'(v_b))/(2m). a < 0: supercritical (a stable cycle of amplitude
//! √(−α/a) where sliding is unstable); a > 0: subcritical (an unstable cycle where
//! sliding is stable, which grows to meet the stick–slip cycle: hysteresis).
//!
//! References:
//! 1. R. I. Leine, D. H. van Campen, B. L. van de Vrande, "Bifurcations in nonlinear
//!    discontinuous systems", Nonlinear Dynamics 23 (2000) 105–164, §3–§5 (saltation
//!    matrices, the stick–slip orbit's multipliers, the belt with Stribeck friction).
//! 2. M. di Bernardo, C. J. Budd, A. R. Champneys, P. Kowalczyk, *Piecewise-smooth
//!    Dynamical Systems*, Springer 2008, §2.5 (the saltation matrix), §7 (grazing).
//! 3. J. Guckenheimer, P. Holmes, *Nonlinear Oscillations, Dynamical Systems, and
//!    Bifurcations of Vector Fields*, Springer 1983, §3.4 (Hopf), Eq. (3.4.11).
//! 4. K. Popp, P. Stelter, "Stick-slip vibrations and chaos", Phil. Trans. R. Soc.
//!    Lond. A 332 (1990) 89–105 (the belt-driven oscillator's stick–slip cycle).
//! 5. H. B. Keller, "Numerical solution of bifurcation and nonlinear eigenvalue
//!    problems", in *Applications of Bifurcation Theory*, Academic Press 1977
//!    (pseudo-arclength continuation).

pub mod bristle;
pub mod continuation;
pub mod floquet;
pub mod graze;
pub mod normal_form;
pub mod probe;
pub mod shoot;
pub mod sweep;
#[cfg(test)]
mod tests;

use numerics::error::{ModelError, OdeError};
use thiserror::Error;

use crate::block::oscillator::{Contact, FrictionOscillator};
use crate::block::{stability, Block};
use crate::friction::FrictionSpeed;
use crate::wheel::WheelMotion;

pub use continuation::{
    continue_branch, Branch, BranchPoint, ContinuationOptions, Continuer, Special,
};
pub use shoot::{find_orbit, revolution, Orbit, Revolution};

/// Why a steady state could not be computed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum CycleError {
    /// The block's parameters are out of range.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// Steady states need a surface at a constant speed.
    #[error("periodic orbits need the surface at a constant speed (a belt); this one is braked")]
    NotABelt,
    /// The block has no spring to bring it back.
    #[error(
        "the block has no stiffness (k = {stiffness_n_m} N/m): it has no steady sliding to circle"
    )]
    NoSpring {
        /// k [N/m].
        stiffness_n_m: f64,
    },
    /// The start of a revolution is not on the section.
    #[error("y₀ = {y0_m:e} m is not beyond steady sliding's y* = {equilibrium_m:e} m, so ẏ does not fall through 0 there")]
    OffSection {
        /// Start [m].
        y0_m: f64,
        /// Steady sliding [m].
        equilibrium_m: f64,
    },
    /// The orbit did not come back to the section in time.
    #[error("the orbit from y₀ = {y0_m:e} m did not return to ẏ = 0 within {time_s:.4} s ({periods} natural periods)")]
    NoReturn {
        /// Start [m].
        y0_m: f64,
        /// Time searched [s].
        time_s: f64,
        /// Natural periods searched.
        periods: u32,
    },
    /// The block stuck and never broke away (its spring cannot reach μ_h N).
    #[error("the block stuck at t = {t_s:.4} s and never breaks away")]
    StuckForGood {
        /// Time of the stick [s].
        t_s: f64,
    },
    /// Newton's method on the return map did not converge.
    #[error("the shooting did not converge in {iterations} iterations (|P(y₀) − y₀| = {residual_m:e} m)")]
    NoConvergence {
        /// Iterations made.
        iterations: u32,
        /// Last residual [m].
        residual_m: f64,
    },
    /// The integrator failed.
    #[error(transparent)]
    Ode(#[from] OdeError),
    /// The continuation was asked for an empty or non-finite range.
    #[error("the continuation range {from} to {to} is empty or not finite")]
    Range {
        /// Start of the range.
        from: f64,
        /// End of the range.
        to: f64,
    },
    /// A point of the continuation's parameter has no valid block.
    #[error("at parameter {value}: {message}")]
    Parameter {
        /// The parameter's value.
        value: f64,
        /// Why its block is refused.
        message: String,
    },
}

/// Tolerances of a revolution and of the shooting.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CycleOptions {
    /// Relative tolerance of the integration [-].
    pub rtol: f64,
    /// Absolute tolerance of the integration [state units].
    pub atol: f64,
    /// Newton's tolerance on |P(y₀) − y₀|, relative to the orbit's size |y₀ − y*| [-].
    pub newton_rtol: f64,
    /// Newton iterations at most.
    pub max_iterations: u32,
    /// Natural periods 2π/ω a revolution may take before it is given up.
    pub max_periods: u32,
}

impl Default for CycleOptions {
    fn default() -> Self {
        CycleOptions {
            rtol: 1e-10,
            atol: 1e-13,
            newton_rtol: 1e-9,
            max_iterations: 30,
            max_periods: 200,
        }
    }
}

/// The block on a belt: its parameters and its static friction.
#[derive(Clone, Debug, PartialEq)]
pub struct Belt {
    /// The block; its wheel is `WheelMotion::Constant` (the belt speed v_b [m/s]).
    pub block: Block,
    /// μ_s / μ(0) [-], ≥ 1.
    pub static_ratio: f64,
}

impl Belt {
    /// The belt of a stick–slip oscillator; refused for a braked wheel. The paper's
    /// stop at the first stick has no stick phase to return from, so its block is taken
    /// with μ_s = μ(0).
    pub fn of(o: &FrictionOscillator) -> Result<Belt, CycleError> {
        if !matches!(o.block.wheel, WheelMotion::Constant { .. }) {
            return Err(CycleError::NotABelt);
        }
        let static_ratio = match o.contact {
            Contact::StopAtStick => 1.0,
            Contact::StickSlip { static_ratio } => static_ratio,
        };
        let b = Belt {
            block: o.block.clone(),
            static_ratio,
        };
        b.validate()?;
        Ok(b)
    }

    /// Checks the block, the ratio and the spring.
    pub fn validate(&self) -> Result<(), CycleError> {
        self.oscillator().block.validate()?;
        ModelError::require(
            "contact.static_ratio",
            self.static_ratio,
            self.static_ratio >= 1.0,
            "≥ 1",
        )?;
        if !(self.block.stiffness_n_m > 0.0) {
            return Err(CycleError::NoSpring {
                stiffness_n_m: self.block.stiffness_n_m,
            });
        }
        Ok(())
    }

    /// The stick–slip oscillator on this belt.
    pub fn oscillator(&self) -> FrictionOscillator {
        let mut o = FrictionOscillator::from_block(&self.block);
        o.contact = Contact::StickSlip {
            static_ratio: self.static_ratio,
        };
        o
    }

    /// Belt speed v_b [m/s].
    pub fn speed_m_s(&self) -> f64 {
        self.block.wheel.speed_m_s(0.0)
    }

    /// Natural angular frequency ω = √(k/m) [rad/s].
    pub fn omega_rad_s(&self) -> f64 {
        (self.block.stiffness_n_m / self.block.mass_kg).sqrt()
    }

    /// The coefficient that holds the block at v_rel = 0, μ_h [-].
    pub fn hold_mu(&self) -> f64 {
        self.oscillator().hold_mu(0.0)
    }

    /// Whether μ is read at v_rel (LuGre always reads it there).
    fn relative(&self) -> bool {
        self.block.speed == FrictionSpeed::Relative || self.block.friction.lugre().is_some()
    }

    /// The slope the linearised friction adds to the damping, s N μ'(v_b) [N·s/m]
    /// (0 with μ at the belt speed; with LuGre the steady-state curve's slope, the
    /// static reading that the bristles' dynamics corrects).
    pub fn friction_damping_ns_m(&self) -> f64 {
        if self.relative() {
            self.block.normal_force_n * self.block.friction.dmu_dv(self.speed_m_s())
        } else {
            0.0
        }
    }

    /// Steady sliding and its stability (with LuGre: the roots of the cubic that the
    /// bristle state adds, [`stability::lugre`]).
    pub fn equilibrium(&self) -> Equilibrium {
        let v = self.speed_m_s();
        let b = &self.block;
        let c_eff = b.damping_ns_m + self.friction_damping_ns_m();
        let rate = match b.friction.lugre() {
            Some(l) => stability::lugre::growth_rate_1_s(b, l, v),
            None => stability::growth_rate_1_s(b.mass_kg, c_eff, b.stiffness_n_m),
        };
        Equilibrium {
            displacement_m: b.friction.mu(v) * b.normal_force_n / b.stiffness_n_m,
            effective_damping_ns_m: c_eff,
            growth_rate_1_s: rate,
            stable: rate < 0.0,
        }
    }

    /// A quantity whose sign change over a parameter is a Hopf point of steady sliding,
    /// positive where sliding is stable: c + s N μ'(v_b) [N·s/m] with a static law (0
    /// exactly where the pair ±iω crosses), −max Re λ [1/s] with LuGre.
    pub fn hopf_indicator(&self) -> f64 {
        match self.block.friction.lugre() {
            Some(_) => -self.equilibrium().growth_rate_1_s,
            None => self.equilibrium().effective_damping_ns_m,
        }
    }

    /// The real part α [1/s] of the pair that crosses at a Hopf point: −(c + s N
    /// μ'(v_b))/(2m) with a static law, max Re λ of the cubic with LuGre.
    pub fn critical_rate_1_s(&self) -> f64 {
        match self.block.friction.lugre() {
            Some(_) => self.equilibrium().growth_rate_1_s,
            None => -self.equilibrium().effective_damping_ns_m / (2.0 * self.block.mass_kg),
        }
    }

    /// The angular frequency of steady sliding's oscillating pair at a Hopf point
    /// [rad/s]: √(k/m) with a static law; with LuGre Im λ of the cubic's complex pair
    /// (√(k/m) if it has none).
    pub fn pair_frequency_rad_s(&self) -> f64 {
        let Some(l) = self.block.friction.lugre() else {
            return self.omega_rad_s();
        };
        let im = stability::lugre::eigenvalues(&self.block, l, self.speed_m_s())
            .iter()
            .map(|e| e.1)
            .fold(0.0, f64::max);
        if im > 0.0 {
            im
        } else {
            self.omega_rad_s()
        }
    }

    /// The first Lyapunov coefficient a [s/m²] of the Hopf normal form at this belt
    /// speed (module doc): −N μ‴(v_b)/(16 m) with μ at v_rel, `None` with μ at the belt
    /// speed (the friction then does not depend on the motion and there is no Hopf
    /// point). With LuGre, Kuznetsov's projection formula on (y, ẏ, w)
    /// ([`normal_form`]), the pair's real part taken out of the Jacobian so that the
    /// coefficient is that of the pair at this speed; `None` if it has no complex pair.
    pub fn lyapunov_coefficient(&self) -> Option<f64> {
        if let Some(l) = self.block.friction.lugre() {
            return self.lugre_lyapunov(l, 1e-3);
        }
        match self.block.speed {
            FrictionSpeed::Relative => {
                let d3 = self.block.friction.derivatives(self.speed_m_s())[3];
                Some(-self.block.normal_force_n * d3 / (16.0 * self.block.mass_kg))
            }
            FrictionSpeed::Wheel => None,
        }
    }

    /// LuGre's a [s/m²], its differences taken with the step `frac` · min(|v_b|, v_S)
    /// in ẏ.
    pub(crate) fn lugre_lyapunov(&self, l: &crate::friction::LuGre, frac: f64) -> Option<f64> {
        let v = self.speed_m_s();
        let b = &self.block;
        let ev = stability::lugre::eigenvalues(b, l, v);
        let pair = ev
            .iter()
            .filter(|e| e.1 > 0.0)
            .max_by(|a, b| a.0.total_cmp(&b.0))?;
        let mut o = self.oscillator();
        o.track_energy = false;
        let x = [self.equilibrium().displacement_m, 0.0, v.signum() * l.g(v)];
        let mut jac = [0.0; 9];
        o.lugre_jacobian(l, 0.0, &x, &mut jac);
        for i in 0..3 {
            jac[4 * i] -= pair.0;
        }
        let f = |s: &[f64], out: &mut [f64]| o.lugre_rhs(l, 0.0, s, out);
        let h = frac * v.abs().min(l.stribeck_speed_m_s);
        normal_form::first_lyapunov(&f, &x, &jac, pair.1, 1, h)
    }
}

/// Steady sliding: ẏ = 0 at y* = μ(v_b) N / k.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Equilibrium {
    /// y* [m].
    pub displacement_m: f64,
    /// c + s N μ'(v_b) [N·s/m].
    pub effective_damping_ns_m: f64,
    /// max Re λ [1/s].
    pub growth_rate_1_s: f64,
    /// max Re λ < 0.
    pub stable: bool,
}

/// Which way a Hopf bifurcation goes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum HopfKind {
    /// a < 0: a stable cycle is born where sliding turns unstable.
    Supercritical,
    /// a > 0: an unstable cycle surrounds stable sliding (hysteresis).
    Subcritical,
    /// a = 0 to round-off: the cubic term decides nothing.
    Degenerate,
}

impl HopfKind {
    /// The kind that the sign of `a` [s/m²] gives, against the scale `scale` of its terms.
    pub fn of(a: f64, scale: f64) -> HopfKind {
        if a.abs() <= 1e-12 * scale {
            HopfKind::Degenerate
        } else if a < 0.0 {
            HopfKind::Supercritical
        } else {
            HopfKind::Subcritical
        }
    }
}
#[cfg(test)]
mod bristle_tests;
