//! The block on its belt, steady sliding and its stability, the Hopf normal form's
//! coefficient, and what the steady states' computations refuse (the equations are in
//! the module doc of [`super`]).

use numerics::error::{ModelError, OdeError};
use thiserror::Error;

use crate::block::oscillator::{Contact, FrictionOscillator};
use crate::block::{stability, Block};
use crate::friction::FrictionSpeed;
use crate::wheel::WheelMotion;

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
    /// ([`super::normal_form`]), the pair's real part taken out of the Jacobian so that the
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
        super::normal_form::first_lyapunov(&f, &x, &jac, pair.1, 1, h)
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
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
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
