//! Mode-coupling (flutter) instability of a block on the tread: the minimal model of
//! Hoffmann, Fischer, Baillet & Gaul [1], with the damping effects of Hoffmann & Gaul [2].
//!
//! A block of mass m is pressed onto the wheel tread; x is tangential (the direction
//! the tread moves), y normal (positive towards the wheel). Two springs k1, k2 tie it to
//! the brake head at angles α1, α2 from the x-axis, a contact spring k_c models the
//! tread, and a preload N0 presses the block in +y. Coordinates are measured from the
//! unloaded spring position, where the contact reaction −N balances the preload:
//!
//! ```text
//! N      = max(0, N0 + k_c y)                       normal force [N]
//! v_rel  = v_wheel − ẋ                              sliding speed [m/s]
//! m ẍ + c_x ẋ + k11 x + k12 y = μ(v_rel) N          (sliding, v_rel > 0)
//! m ÿ + c_y ẏ + k21 x + k22 y = N0 − N
//! k11 = k1 cos²α1 + k2 cos²α2,   k22 = k1 sin²α1 + k2 sin²α2
//! k12 = k21 = k1 sinα1 cosα1 + k2 sinα2 cosα2
//! ```
//! Steady sliding at constant μ is the equilibrium K(μ) q_eq = (μ N0, 0); about it the
//! motion is (exactly, while N > 0 and v_rel > 0) [1]
//!
//! ```text
//! M q̈ + C q̇ + K(μ) q = 0,   M = m I,   C = diag(c_x, c_y)
//! K(μ) = ⎡ k11   k12 − μ k_c ⎤     (not symmetric for μ ≠ 0: the friction force
//!        ⎣ k21   k22 + k_c   ⎦      μ k_c y couples y into x but not back)
//! ```
//! The eigenvalues λ of the first-order state matrix [[0, I], [−M⁻¹K, −M⁻¹C]] are the
//! roots of the quartic
//!
//! ```text
//! det(λ² M + λ C + K(μ)) = a4 λ⁴ + a3 λ³ + a2 λ² + a1 λ + a0 = 0
//! a4 = m²,  a3 = m (c_x + c_y),  a2 = m S + c_x c_y,  a1 = c_x (k22 + k_c) + c_y k11
//! a0 = det K(μ) = k11 (k22 + k_c) − k12 k21 + μ k_c k21,     S = k11 + k22 + k_c
//! ```
//! Only a0 depends on μ, linearly.
//!
//! # Undamped merging (flutter) point
//! With C = 0, λ = iω and det(K(μ) − ω² m I) = 0 is a quadratic in Λ = m ω²:
//!
//! ```text
//! Λ² − S Λ + a0(μ) = 0,    Λ = (S ± √D)/2
//! D(μ) = S² − 4 a0(μ) = (k11 − k22 − k_c)² + 4 k12 k21 − 4 μ k_c k21
//! D(μ*) = 0  ⇔  μ* = [(k11 − k22 − k_c)²/(4 k21) + k12] / k_c        (k21 > 0)
//! ```
//! For μ < μ* the two Λ are real and distinct (two neutral modes, λ = ±i√(Λ/m)); at μ*
//! they merge at Λ = S/2; beyond, Λ is a complex pair, one λ has Re λ > 0 and the block
//! flutters [1]. Since k12 = k21, D(0) = (k11 − k22 − k_c)² + 4 k21² ≥ 0 and
//! dD/dμ = −4 k_c k21: for k21 > 0, D falls through zero at μ* ≥ k12/k_c > 0; for
//! k21 ≤ 0, D(μ) ≥ D(0) ≥ 0 for every μ ≥ 0 and the frequencies never merge
//! ([`ModeCouplingInput::mu_critical_undamped`] returns `None`; equality only in the
//! fixed double root k21 = 0, k11 = k22 + k_c, a Jordan pair that grows like t, not
//! exponentially).
//!
//! *Merging at ω² ≤ 0 cannot happen here*: the merge is at m ω² = S/2, and
//! S = k11 + k22 + k_c > 0 because k1, k2 ≥ 0 and k_c > 0 (enforced by
//! [`ModeCouplingInput::validate`]). The other loss of stability, a real eigenvalue
//! through zero (static *divergence*, Λ = 0, not flutter), needs a0(μ) = det K(μ) = 0.
//! det K(0) = (k11 k22 − k12²) + k11 k_c ≥ 0 (Cauchy–Schwarz gives k11 k22 ≥ k12²;
//! positive unless k11 = 0), and a0 grows with μ when k21 > 0, so divergence needs
//! k21 < 0, at
//!
//! ```text
//! μ_div = [k11 (k22 + k_c) − k12²] / (k_c |k21|)                       (k21 < 0)
//! ```
//! which [`ModeCouplingInput::mu_divergence`] returns; a0 does not contain C, so μ_div is
//! the same with and without damping. Past μ_div no steady sliding exists (the normal
//! force at the equilibrium, N0 det K(0)/det K(μ), changes sign).
//!
//! # Damping
//! With damping, [`ModeCouplingInput::mu_critical`] finds the smallest μ at which
//! max Re λ crosses zero by a grid scan and bisection on the eigenvalues. (The
//! Routh–Hurwitz boundary a3 a2 a1 − a4 a1² − a3² a0 = 0 gives the same point in closed
//! form; the tests use it as an independent check.) In the limit of vanishing damping at
//! a fixed ratio c_x : c_y, that boundary becomes (derived here from it; [2] shows the
//! destabilisation)
//!
//! ```text
//! a0(μ) = p (S − p),   p = [c_x (k22 + k_c) + c_y k11] / (c_x + c_y)
//! ```
//! and p (S − p) ≤ S²/4 with equality only for p = S/2 (c_x = c_y, or k11 = k22 + k_c):
//! any *non-proportional* damping, however small, lowers the critical μ below the
//! undamped μ* — the damping paradox [2]. Proportional damping (c_x = c_y here, M = m I)
//! only raises it (boundary a0 = S²/4 + c² S/(2m)).
//!
//! # Growth rate of a time run
//! [`run_response`] integrates the nonlinear model (on the model driver, with stick and
//! loss of contact: [`crate::models::CoupledBlock`]) from the steady-sliding
//! equilibrium disturbed along the real part of the least stable mode, λ = σ + iω with
//! eigenvector φ: q(0) = q_eq + ε Re φ, q̇(0) = ε Re(λ φ). Only that mode is then
//! excited, so the coordinate with the larger |φ| component is s(t) = A e^{σt} cos(ωt −
//! ϑ). Its extrema |s| lie at ωt − ϑ = atan(σ/ω) + kπ, where |s| = A cos(atan(σ/ω))
//! e^{σt}: ln |s| at the peaks is exactly linear in t with slope σ. The peaks are found
//! on the uniform samples, refined by a parabola through ln |s| at the three samples
//! around each, and σ is the least-squares slope of ln |s_peak| against t_peak, over the
//! peaks whose amplitude is at most [`SMALL_AMPLITUDE_FRACTION`] of the amplitude at
//! which the model stops being linear (N reaching 0, v_rel reaching 0, or — for a
//! speed-dependent μ — ẋ reaching the law's decay speed), and at least
//! [`FIT_FLOOR_FRACTION`] of the largest peak before them: a decaying mode's peaks
//! end there, before the solver's noise (a record of 1 s at c_x = c_y = 200 N·s/m,
//! which decays at exactly −c/2m = −100 1/s, was read as −3.7 1/s from its noise).
//!
//! ```
//! use brakevib_physics::friction::FrictionCurve;
//! use brakevib_physics::mode_coupling::{run_response, CouplingRun, ModeCouplingInput};
//! let p = ModeCouplingInput::preset();
//! p.validate()?;
//! let undamped = p.mu_critical_undamped(); // closed form, 0.2887
//! let damped = p.mu_critical(1.0); // scan + bisection, 0.2633
//! assert!(damped < undamped && p.damping_paradox(1.0).damping_destabilises);
//! // Just above the damped onset a time run grows at max Re λ.
//! let mu = 1.05 * damped.unwrap_or(1.0);
//! let mut run = CouplingRun::new(FrictionCurve::Constant { mu }, 10.0);
//! run.duration_s = 0.5;
//! let r = run_response(&p, &run)?;
//! let sigma = p.max_growth_rate_1_s(mu);
//! assert!((r.measured_growth_rate_1_s.unwrap_or(0.0) - sigma).abs() < 0.02 * sigma);
//! # Ok::<(), brakevib_physics::mode_coupling::ModeCouplingError>(())
//! ```
//!
//! References:
//! 1. N. Hoffmann, M. Fischer, R. Allgaier, L. Gaul, "A minimal model for studying
//!    properties of the mode-coupling type instability in friction induced
//!    oscillations", Mech. Res. Commun. 29 (2002) 197–205 (the model, its linearisation
//!    and the merging of the two frequencies).
//! 2. N. Hoffmann, L. Gaul, "Effects of damping on mode-coupling instability in friction
//!    induced oscillations", Z. Angew. Math. Mech. 83 (2003) 524–534 (destabilisation by
//!    non-proportional damping, the vanishing-damping limit).
//! 3. E. J. Routh, *A Treatise on the Stability of a Given State of Motion*, 1877;
//!    A. Hurwitz, Math. Ann. 46 (1895) 273–284 (the quartic's stability conditions).

use serde::Serialize;
use thiserror::Error;

mod linear;
pub mod model;
mod run;

use numerics::error::{ModelError, OdeError};
use numerics::events::{self as models, Run};
use numerics::ode::Options;

use crate::contact::{Contact, CoupledColumn, Phase};
use crate::friction::{FrictionCurve, FrictionSpeed};
use crate::wheel::WheelMotion;
pub use linear::SteadySliding;
pub use model::CoupledBlock;
pub use run::{run_response, CouplingResponse, CouplingRun};

/// Max Re λ counts as positive (unstable) above this fraction of the largest |λ| [-]
/// where the system has a neutral mode: the eigenvalue solver's round-off on one is
/// ~10⁻¹³ |λ| (see [`ModeCouplingInput::mu_critical`]).
pub const GROWTH_TOLERANCE: f64 = 1e-9;

/// Max Re λ above this fraction of the largest |λ| is growth, not the eigenvalue
/// solver's round-off (~10⁻¹³ |λ| on a neutral mode) [-]: the level to which
/// [`ModeCouplingInput::mu_critical`] follows a growth that crossed zero below
/// [`GROWTH_TOLERANCE`].
pub const GROWTH_NOISE: f64 = 1e-12;

/// |k12| up to this fraction of k1 + k2 is round-off of the angles and counts as 0 [-].
pub const COUPLING_ROUND_OFF: f64 = 8.0 * f64::EPSILON;

/// QR sweeps allowed per Schur attempt (a 4×4 converges in a few dozen).
const SCHUR_MAX_ITERATIONS: usize = 1000;

/// Grid intervals of [`ModeCouplingInput::mu_critical`]'s scan over [0, μ_max].
pub const MU_SCAN_INTERVALS: usize = 1000;

/// Bisection tolerance of [`ModeCouplingInput::mu_critical`] in μ [-] (absolute).
pub const MU_TOLERANCE: f64 = 1e-8;

/// The growth-rate fit uses peaks up to this fraction of the amplitude at which the
/// model stops being linear [-].
pub const SMALL_AMPLITUDE_FRACTION: f64 = 0.1;

/// The growth-rate fit stops at the first peak below this fraction of the largest
/// peak before it [-] (the block's ring-down fit stops at the same fraction).
pub const FIT_FLOOR_FRACTION: f64 = 1e-3;

/// Fewest peaks the growth-rate fit accepts.
pub const MIN_FIT_PEAKS: usize = 6;

/// Fewest samples per period of the fastest mode a run accepts [-].
pub const MIN_SAMPLES_PER_PERIOD: f64 = 16.0;

/// Largest record a run produces [samples].
pub const MAX_RUN_SAMPLES: usize = 1 << 22;

/// A parameter or argument of the mode-coupling model is invalid.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ModeCouplingError {
    /// A value lies outside its range.
    #[error("{field} = {value} is out of range: {label} [{unit}] must be in {range}")]
    OutOfRange {
        /// Field name.
        field: &'static str,
        /// Label with symbol.
        label: &'static str,
        /// Unit.
        unit: &'static str,
        /// The value given.
        value: f64,
        /// Allowed range.
        range: String,
    },
    /// det K(μ) ≤ 0: past static divergence there is no steady sliding.
    #[error("no steady sliding at μ = {mu}: det K(μ) = {det_n2_m2:e} N²/m² ≤ 0 (static divergence from μ_div = {mu_divergence:?}); lower μ or change the spring angles so that k12 > 0")]
    NoSteadySliding {
        /// μ at the wheel speed [-].
        mu: f64,
        /// det K(μ) [N²/m²].
        det_n2_m2: f64,
        /// μ_div [-], if k21 < 0.
        mu_divergence: Option<f64>,
    },
    /// The ODE solver failed.
    #[error(transparent)]
    Ode(#[from] OdeError),
    /// The time run's model refused its parameters.
    #[error(transparent)]
    Model(ModelError),
}

fn out_of_range(
    field: &'static str,
    label: &'static str,
    unit: &'static str,
    value: f64,
    range: impl Into<String>,
) -> ModeCouplingError {
    ModeCouplingError::OutOfRange {
        field,
        label,
        unit,
        value,
        range: range.into(),
    }
}

/// Parameters of the minimal model, SI units.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ModeCouplingInput {
    /// Block mass m [kg], in (0, ∞).
    pub mass_kg: f64,
    /// Stiffness k1 of the first spring [N/m], in [0, ∞).
    pub k1_n_m: f64,
    /// Stiffness k2 of the second spring [N/m], in [0, ∞).
    pub k2_n_m: f64,
    /// Angle α1 of the first spring from the x-axis (tread direction) [deg], in [0, 180].
    pub alpha1_deg: f64,
    /// Angle α2 of the second spring from the x-axis [deg], in [0, 180].
    pub alpha2_deg: f64,
    /// Contact stiffness k_c of the tread [N/m], in (0, ∞).
    pub contact_stiffness_n_m: f64,
    /// Preload N0 pressing the block onto the tread [N], in (0, ∞) (only the time run
    /// uses it; the eigenvalues do not depend on it).
    pub preload_n: f64,
    /// Tangential damping c_x [N·s/m], in [0, ∞).
    pub damping_x_ns_m: f64,
    /// Normal damping c_y [N·s/m], in [0, ∞).
    pub damping_y_ns_m: f64,
}

/// One eigenvalue λ of the linearised state matrix.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Eigen {
    /// Re λ, the growth rate (> 0 unstable) [1/s].
    pub re_1_s: f64,
    /// Im λ [rad/s].
    pub im_rad_s: f64,
    /// |Im λ| / 2π [Hz].
    pub frequency_hz: f64,
    /// −Re λ / |λ| [-] (0 for λ = 0).
    pub damping_ratio: f64,
}

impl Eigen {
    fn new(re_1_s: f64, im_rad_s: f64) -> Self {
        let abs = re_1_s.hypot(im_rad_s);
        Eigen {
            re_1_s,
            im_rad_s,
            frequency_hz: im_rad_s.abs() / std::f64::consts::TAU,
            damping_ratio: if abs > 0.0 { -re_1_s / abs } else { 0.0 },
        }
    }

    fn nan() -> Self {
        Eigen {
            re_1_s: f64::NAN,
            im_rad_s: f64::NAN,
            frequency_hz: f64::NAN,
            damping_ratio: f64::NAN,
        }
    }

    /// |λ| [1/s].
    pub fn modulus_1_s(&self) -> f64 {
        self.re_1_s.hypot(self.im_rad_s)
    }
}

/// The eigenvalues at one μ of a root locus.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LocusPoint {
    /// Friction coefficient μ [-].
    pub mu: f64,
    /// The four eigenvalues, sorted as [`ModeCouplingInput::eigenvalues`] sorts them.
    pub eigenvalues: [Eigen; 4],
}

/// Whether damping lowers the onset of instability (Hoffmann & Gaul's paradox [2]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct DampingParadox {
    /// Onset without damping [-]: the merging point μ*, or μ_div if the frequencies
    /// never merge; `None` if neither exists.
    pub mu_critical_undamped: Option<f64>,
    /// Onset with the given damping, searched in [0, μ_max] [-].
    pub mu_critical_damped: Option<f64>,
    /// Onset in the limit of vanishing damping at the given c_x : c_y [-] (k21 > 0 and
    /// some damping only).
    pub mu_critical_vanishing_damping: Option<f64>,
    /// The damped onset lies below the undamped one by more than 10 [`MU_TOLERANCE`]:
    /// damping destabilises.
    pub damping_destabilises: bool,
}

#[cfg(test)]
mod tests;
