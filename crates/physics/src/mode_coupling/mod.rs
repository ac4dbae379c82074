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
//! speed-dependent μ — ẋ reaching the law's decay speed).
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

use nalgebra::{Complex, Matrix4, Schur};
use serde::Serialize;
use thiserror::Error;

pub mod model;

use numerics::error::{ModelError, OdeError};
use numerics::events::{self as models, Run};
use numerics::ode::Options;

use crate::contact::{Contact, CoupledColumn, Phase};
use crate::friction::{FrictionCurve, FrictionSpeed};
use crate::wheel::WheelMotion;
pub use model::CoupledBlock;

/// Max Re λ counts as positive (unstable) above this fraction of the largest |λ| [-]
/// where the system has a neutral mode: the eigenvalue solver's round-off on one is
/// ~10⁻¹³ |λ| (see [`ModeCouplingInput::mu_critical`]).
pub const GROWTH_TOLERANCE: f64 = 1e-9;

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

/// The linearised system with any (also negative) damping.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Linear {
    m: f64,
    k11: f64,
    k12: f64,
    k22: f64,
    kc: f64,
    cx: f64,
    cy: f64,
}

impl Linear {
    fn stiffness(&self, mu: f64) -> [[f64; 2]; 2] {
        [
            [self.k11, self.k12 - mu * self.kc],
            [self.k12, self.k22 + self.kc],
        ]
    }

    fn det_k(&self, mu: f64) -> f64 {
        self.k11 * (self.k22 + self.kc) - self.k12 * self.k12 + mu * self.kc * self.k12
    }

    /// Time scale of the balancing: √(S/2m), S = k11 + k22 + k_c, the merging
    /// frequency [rad/s].
    fn omega_ref(&self) -> f64 {
        ((self.k11 + self.k22 + self.kc) / (2.0 * self.m)).sqrt()
    }

    fn eigenvalues(&self, mu: f64) -> [Eigen; 4] {
        let fields = [
            self.m, self.k11, self.k12, self.k22, self.kc, self.cx, self.cy,
        ];
        let w = self.omega_ref();
        if !mu.is_finite() || !(w > 0.0) || !w.is_finite() || fields.iter().any(|v| !v.is_finite())
        {
            return [Eigen::nan(); 4];
        }
        // In the time τ = ω t the stiffness and damping blocks are of order one, so the
        // Schur iteration sees a balanced matrix; λ = ω λ̃. nalgebra's double-shift QR
        // has no exceptional shifts and can stall (about 1 in 40 000 random geometries
        // at ω² = max(k11, k22 + k_c)/m, none of 200 000 at S/2m); it is retried at
        // that second time scale, then on the matrix turned by a fixed rotation.
        let k = self.stiffness(mu);
        let state = |w: f64| {
            let sk = 1.0 / (self.m * w * w);
            let sc = 1.0 / (self.m * w);
            #[rustfmt::skip]
            let a = Matrix4::new(
                0.0, 0.0, 1.0, 0.0,
                0.0, 0.0, 0.0, 1.0,
                -k[0][0] * sk, -k[0][1] * sk, -self.cx * sc, 0.0,
                -k[1][0] * sk, -k[1][1] * sk, 0.0, -self.cy * sc,
            );
            a
        };
        let w2 = (self.k11.max(self.k22 + self.kc) / self.m).sqrt();
        #[rustfmt::skip]
        let turn = Matrix4::new(
            0.6, 0.0, 0.8, 0.0,
            0.0, 0.6, 0.0, 0.8,
            -0.8, 0.0, 0.6, 0.0,
            0.0, -0.8, 0.0, 0.6,
        );
        let attempts = [
            (w, state(w)),
            (w2, state(w2)),
            (w, turn * state(w) * turn.transpose()),
        ];
        let Some((scale, schur)) = attempts.into_iter().find_map(|(s, a)| {
            Schur::try_new(a, f64::EPSILON, SCHUR_MAX_ITERATIONS).map(|t| (s, t))
        }) else {
            return [Eigen::nan(); 4];
        };
        let ev = schur.complex_eigenvalues();
        let mut out: [Eigen; 4] =
            std::array::from_fn(|i| Eigen::new(scale * ev[i].re, scale * ev[i].im));
        out.sort_by(|a, b| {
            a.im_rad_s
                .total_cmp(&b.im_rad_s)
                .then(a.re_1_s.total_cmp(&b.re_1_s))
        });
        out
    }

    fn growth_rate(&self, mu: f64) -> f64 {
        self.eigenvalues(mu)
            .iter()
            .map(|e| e.re_1_s)
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// (max Re λ [1/s], max |λ| [1/s]).
    fn growth_and_scale(&self, mu: f64) -> (f64, f64) {
        let ev = self.eigenvalues(mu);
        let re = ev
            .iter()
            .map(|e| e.re_1_s)
            .fold(f64::NEG_INFINITY, f64::max);
        (re, ev.iter().map(Eigen::modulus_1_s).fold(0.0, f64::max))
    }

    /// Unstable at μ: max Re λ above `tolerance` |λ|.
    fn unstable(&self, mu: f64, tolerance: f64) -> bool {
        let (re, abs) = self.growth_and_scale(mu);
        re > tolerance * abs
    }

    /// The least stable eigenvalue with Im ≥ 0, and its eigenvector (x, y), the larger
    /// component scaled to 1.
    fn leading_mode(&self, mu: f64) -> (Complex<f64>, [Complex<f64>; 2]) {
        let ev = self.eigenvalues(mu);
        let mut lead = ev[3];
        for e in ev {
            if e.im_rad_s >= 0.0 && e.re_1_s > lead.re_1_s {
                lead = e;
            }
        }
        let l = Complex::new(lead.re_1_s, lead.im_rad_s);
        let k = self.stiffness(mu);
        // (λ² M + λ C + K) φ = 0, from whichever row is the larger.
        let d1 = l * l * self.m + l * self.cx + k[0][0];
        let d2 = l * l * self.m + l * self.cy + k[1][1];
        let from_row1 = [Complex::new(-k[0][1], 0.0), d1];
        let from_row2 = [d2, Complex::new(-k[1][0], 0.0)];
        let norm = |v: &[Complex<f64>; 2]| v[0].norm().max(v[1].norm());
        let mut phi = if norm(&from_row1) >= norm(&from_row2) {
            from_row1
        } else {
            from_row2
        };
        let pivot = if phi[0].norm() >= phi[1].norm() {
            phi[0]
        } else {
            phi[1]
        };
        if pivot.norm() > 0.0 {
            phi = [phi[0] / pivot, phi[1] / pivot];
        } else {
            phi = [Complex::new(1.0, 0.0), Complex::new(0.0, 0.0)];
        }
        (l, phi)
    }
}

impl ModeCouplingInput {
    /// The default geometry: a 1 kg block, k1 = 1 MN/m at α1 = 30°, k2 = 0.5 MN/m at
    /// α2 = 150°, k_c = 1 MN/m, N0 = 10 kN, c_x = 20 N·s/m, c_y = 5 N·s/m.
    ///
    /// These are this module's choice, not numbers printed in [1]: the mass, the
    /// 10⁵–10⁶ N/m springs and the angles below 45° and above 135° are the
    /// configuration [1] studies; k1 ≠ k2 makes k12 = (√3/4)(k1 − k2) > 0, the sign that
    /// lets the modes merge. With these values K(0) has eigenvalues exactly 1.0 and
    /// 1.5 MN/m (159.2 Hz and 194.9 Hz), they merge at S/2 = 1.25 MN/m (177.9 Hz) at
    /// μ* = 0.2887 undamped. c_x, c_y are about 1 % and 0.25 % of critical; being
    /// unequal they lower the onset to μ_crit = 0.2633 (the damping paradox; the
    /// vanishing-damping limit at c_x : c_y = 4 is 0.2627). N0 is of
    /// the order of the block force of the Kunla & Suebsomran scenario (10.46 kN).
    pub fn preset() -> Self {
        ModeCouplingInput {
            mass_kg: 1.0,
            k1_n_m: 1.0e6,
            k2_n_m: 0.5e6,
            alpha1_deg: 30.0,
            alpha2_deg: 150.0,
            contact_stiffness_n_m: 1.0e6,
            preload_n: 10.0e3,
            damping_x_ns_m: 20.0,
            damping_y_ns_m: 5.0,
        }
    }

    /// Checks every field against its range; the error names the field, unit and range.
    pub fn validate(&self) -> Result<(), ModeCouplingError> {
        let positive = |field, label, unit, v: f64| {
            if v > 0.0 && v.is_finite() {
                Ok(())
            } else {
                Err(out_of_range(field, label, unit, v, "(0, ∞)"))
            }
        };
        let non_negative = |field, label, unit, v: f64| {
            if v >= 0.0 && v.is_finite() {
                Ok(())
            } else {
                Err(out_of_range(field, label, unit, v, "[0, ∞)"))
            }
        };
        let angle = |field, label, v: f64| {
            if (0.0..=180.0).contains(&v) {
                Ok(())
            } else {
                Err(out_of_range(field, label, "deg", v, "[0, 180]"))
            }
        };
        positive("mass_kg", "block mass m", "kg", self.mass_kg)?;
        non_negative("k1_n_m", "spring stiffness k1", "N/m", self.k1_n_m)?;
        non_negative("k2_n_m", "spring stiffness k2", "N/m", self.k2_n_m)?;
        angle("alpha1_deg", "spring angle α1", self.alpha1_deg)?;
        angle("alpha2_deg", "spring angle α2", self.alpha2_deg)?;
        positive(
            "contact_stiffness_n_m",
            "contact stiffness k_c",
            "N/m",
            self.contact_stiffness_n_m,
        )?;
        positive("preload_n", "preload N0", "N", self.preload_n)?;
        non_negative(
            "damping_x_ns_m",
            "tangential damping c_x",
            "N·s/m",
            self.damping_x_ns_m,
        )?;
        non_negative(
            "damping_y_ns_m",
            "normal damping c_y",
            "N·s/m",
            self.damping_y_ns_m,
        )?;
        Ok(())
    }

    /// (k11, k12 = k21, k22) of the two springs [N/m]. A |k12| within
    /// [`COUPLING_ROUND_OFF`] (k1 + k2) is the round-off of sin α cos α (cos 90° is
    /// 6e-17 in floating point; k1 = k2 with α2 = 180° − α1 cancels only to ε) and is
    /// set to 0: otherwise the merging point would come out as ~10¹⁶ instead of none.
    pub fn spring_stiffness_n_m(&self) -> (f64, f64, f64) {
        let (s1, c1) = self.alpha1_deg.to_radians().sin_cos();
        let (s2, c2) = self.alpha2_deg.to_radians().sin_cos();
        let (k1, k2) = (self.k1_n_m, self.k2_n_m);
        let k12 = k1 * s1 * c1 + k2 * s2 * c2;
        let k12 = if k12.abs() <= COUPLING_ROUND_OFF * (k1 + k2) {
            0.0
        } else {
            k12
        };
        (
            k1 * c1 * c1 + k2 * c2 * c2,
            k12,
            k1 * s1 * s1 + k2 * s2 * s2,
        )
    }

    fn linear(&self) -> Linear {
        let (k11, k12, k22) = self.spring_stiffness_n_m();
        let valid = self.validate().is_ok();
        let m = if valid { self.mass_kg } else { f64::NAN };
        Linear {
            m,
            k11,
            k12,
            k22,
            kc: self.contact_stiffness_n_m,
            cx: self.damping_x_ns_m,
            cy: self.damping_y_ns_m,
        }
    }

    /// Steady sliding at constant μ (x [m], y [m]) and its normal force [N]: K(μ) q =
    /// (μ N0, 0). Error where det K(μ) ≤ 0 (no steady sliding; the equilibrium's
    /// N = N0 det K(0)/det K(μ) would be negative).
    pub fn equilibrium(&self, mu: f64) -> Result<([f64; 2], f64), ModeCouplingError> {
        let (k11, k12, k22) = self.spring_stiffness_n_m();
        let kc = self.contact_stiffness_n_m;
        let det = k11 * (k22 + kc) - k12 * (k12 - mu * kc);
        if !(det > 0.0) {
            return Err(ModeCouplingError::NoSteadySliding {
                mu,
                det_n2_m2: det,
                mu_divergence: self.mu_divergence(),
            });
        }
        let f = mu * self.preload_n;
        let x = f * (k22 + kc) / det;
        let y = -k12 * f / det;
        Ok(([x, y], (self.preload_n + kc * y).max(0.0)))
    }

    /// Steady sliding at the start of `run` and its linearisation: μ at v_w(0); for μ
    /// at v_rel, −N_eq dμ/dv_rel folds into c_x (a falling μ(v) is negative damping).
    pub fn steady_sliding(&self, run: &CouplingRun) -> Result<SteadySliding, ModeCouplingError> {
        self.validate()?;
        let v_w = run.wheel.speed_m_s(0.0);
        let (mu, slope) = (run.friction.mu(v_w), run.friction.dmu_dv(v_w));
        if !(0.0..=2.0).contains(&mu) {
            return Err(out_of_range(
                "mu",
                "friction coefficient μ at v_w",
                "-",
                mu,
                "[0, 2]",
            ));
        }
        let (equilibrium_m, normal_force_n) = self.equilibrium(mu)?;
        let mut lin = self.linear();
        if run.speed == FrictionSpeed::Relative {
            lin.cx += slope * normal_force_n;
        }
        Ok(SteadySliding {
            mu,
            equilibrium_m,
            normal_force_n,
            lin,
        })
    }

    /// The nonlinear model of this geometry with the friction, wheel and contact of
    /// `run`, starting from q(0) = `initial` (x [m], y [m], ẋ [m/s], ẏ [m/s]).
    pub fn block(&self, run: &CouplingRun, initial: [f64; 4]) -> CoupledBlock {
        let (k11, k12, k22) = self.spring_stiffness_n_m();
        CoupledBlock {
            mass_kg: self.mass_kg,
            k11_n_m: k11,
            k12_n_m: k12,
            k22_n_m: k22,
            contact_stiffness_n_m: self.contact_stiffness_n_m,
            preload_n: self.preload_n,
            damping_x_ns_m: self.damping_x_ns_m,
            damping_y_ns_m: self.damping_y_ns_m,
            friction: run.friction,
            speed: run.speed,
            wheel: run.wheel,
            contact: run.contact,
            initial,
        }
    }

    /// K(μ) of the linearised system [N/m]: [[k11, k12 − μ k_c], [k21, k22 + k_c]].
    pub fn stiffness_matrix(&self, mu: f64) -> [[f64; 2]; 2] {
        self.linear().stiffness(mu)
    }

    /// det K(μ) = a0 [N²/m²].
    pub fn stiffness_determinant_n2_m2(&self, mu: f64) -> f64 {
        self.linear().det_k(mu)
    }

    /// The undamped merging point μ* [-] (module doc): `Some` for k21 > 0, `None` where
    /// the two frequencies never merge for μ ≥ 0 (k21 ≤ 0). Ignores the damping fields.
    pub fn mu_critical_undamped(&self) -> Option<f64> {
        let l = self.linear();
        let k21 = l.k12;
        if !(k21 > 0.0) || !l.m.is_finite() {
            return None;
        }
        let d = l.k11 - l.k22 - l.kc;
        Some((d * d / (4.0 * k21) + l.k12) / l.kc)
    }

    /// Frequency at which the undamped modes merge, √(S/2m)/2π [Hz]; `None` where they
    /// never merge.
    pub fn merge_frequency_hz(&self) -> Option<f64> {
        self.mu_critical_undamped()?;
        let l = self.linear();
        Some(((l.k11 + l.k22 + l.kc) / (2.0 * l.m)).sqrt() / std::f64::consts::TAU)
    }

    /// μ_div [-] at which det K(μ) = 0 (static divergence, with or without damping);
    /// `Some` only for k21 < 0.
    pub fn mu_divergence(&self) -> Option<f64> {
        let l = self.linear();
        if !(l.k12 < 0.0) || !l.m.is_finite() {
            return None;
        }
        Some(l.det_k(0.0).max(0.0) / (l.kc * -l.k12))
    }

    /// The undamped onset of instability in the limit of vanishing damping at the given
    /// ratio c_x : c_y [-] (module doc, [2]); `None` for k21 ≤ 0 or no damping.
    pub fn mu_critical_vanishing_damping(&self) -> Option<f64> {
        let l = self.linear();
        let c = l.cx + l.cy;
        if !(l.k12 > 0.0) || !(c > 0.0) || !l.m.is_finite() {
            return None;
        }
        let p = (l.cx * (l.k22 + l.kc) + l.cy * l.k11) / c;
        let s = l.k11 + l.k22 + l.kc;
        Some((p * (s - p) - l.det_k(0.0)) / (l.kc * l.k12))
    }

    /// The four eigenvalues of [[0, I], [−M⁻¹K(μ), −M⁻¹C]], sorted by Im λ, then Re λ
    /// (ascending; conjugate pairs thus sit symmetrically about the middle). From
    /// nalgebra's real Schur form of the matrix in the time ω_ref t,
    /// ω_ref = √(S/2m) (retried at another scale if the QR iteration stalls). All NaN if μ is not finite or the input is
    /// invalid.
    pub fn eigenvalues(&self, mu: f64) -> [Eigen; 4] {
        self.linear().eigenvalues(mu)
    }

    /// max Re λ(μ) [1/s] (NaN as [`Self::eigenvalues`]).
    pub fn max_growth_rate_1_s(&self, mu: f64) -> f64 {
        self.linear().growth_rate(mu)
    }

    /// The smallest μ in [0, `mu_max`] at which max Re λ becomes positive: a scan of
    /// [`MU_SCAN_INTERVALS`] equal intervals for the first grid point with max Re λ >
    /// [`GROWTH_TOLERANCE`] |λ|, then bisection of that interval to [`MU_TOLERANCE`].
    /// The bisection tests max Re λ > 0 where the stable end of the interval is damped
    /// (max Re λ < −[`GROWTH_TOLERANCE`] |λ|: a transversal crossing, found to round-off)
    /// and keeps the tolerance where it is neutral (no damping, or a mode without a
    /// damper: there the growth rises as √(μ − μ*), so the tolerance moves the result by
    /// ~10⁻¹⁸; the round-off of Re λ next to the double root does, by up to a few 10⁻⁹ μ*).
    /// `None` if every grid point is stable (an instability window narrower than the
    /// grid step can be missed), if `mu_max` is not finite and positive, or if the input
    /// is invalid. Flutter and divergence are both found.
    pub fn mu_critical(&self, mu_max: f64) -> Option<f64> {
        let l = self.linear();
        if !(mu_max > 0.0) || !mu_max.is_finite() || !l.m.is_finite() {
            return None;
        }
        let grid = |i: usize| mu_max * i as f64 / MU_SCAN_INTERVALS as f64;
        if l.unstable(0.0, GROWTH_TOLERANCE) {
            return Some(0.0);
        }
        let i = (1..=MU_SCAN_INTERVALS).find(|&i| l.unstable(grid(i), GROWTH_TOLERANCE))?;
        let (mut lo, mut hi) = (grid(i - 1), grid(i));
        let (re_lo, abs_lo) = l.growth_and_scale(lo);
        let tolerance = if re_lo < -GROWTH_TOLERANCE * abs_lo {
            0.0
        } else {
            GROWTH_TOLERANCE
        };
        while hi - lo > MU_TOLERANCE {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            if l.unstable(mid, tolerance) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        Some(0.5 * (lo + hi))
    }

    /// The eigenvalues at `n` equally spaced μ from `mu_min` to `mu_max` (both included;
    /// `n` = 1 gives `mu_min` alone, `n` = 0 nothing).
    pub fn locus(&self, mu_min: f64, mu_max: f64, n: usize) -> Vec<LocusPoint> {
        let l = self.linear();
        (0..n)
            .map(|i| {
                let mu = if n == 1 {
                    mu_min
                } else {
                    mu_min + (mu_max - mu_min) * i as f64 / (n - 1) as f64
                };
                LocusPoint {
                    mu,
                    eigenvalues: l.eigenvalues(mu),
                }
            })
            .collect()
    }

    /// Compares the onset with this damping (searched in [0, `mu_max`]) with the
    /// undamped one ([2]; see [`DampingParadox`]).
    pub fn damping_paradox(&self, mu_max: f64) -> DampingParadox {
        let undamped = self.mu_critical_undamped().or_else(|| self.mu_divergence());
        let damped = self.mu_critical(mu_max);
        let destabilises = match (damped, undamped) {
            (Some(d), Some(u)) => d < u - 10.0 * MU_TOLERANCE,
            (Some(_), None) => true,
            _ => false,
        };
        DampingParadox {
            mu_critical_undamped: undamped,
            mu_critical_damped: damped,
            mu_critical_vanishing_damping: self.mu_critical_vanishing_damping(),
            damping_destabilises: destabilises,
        }
    }
}

/// Settings of a time run of the nonlinear model on the model driver
/// ([`crate::models::CoupledBlock`]: slip, stick and loss of contact).
#[derive(Clone, Debug, PartialEq)]
pub struct CouplingRun {
    /// μ(v).
    pub friction: FrictionCurve,
    /// The speed μ is evaluated at (the tread's, or the relative speed).
    pub speed: FrictionSpeed,
    /// The tread's motion.
    pub wheel: WheelMotion,
    /// Stick and slip, or the run ends at the first v_rel = 0.
    pub contact: Contact,
    /// Length of the run [s], in (0, ∞).
    pub duration_s: f64,
    /// Output sample rate [Hz], at least [`MIN_SAMPLES_PER_PERIOD`] per period of the
    /// fastest mode and at most [`MAX_RUN_SAMPLES`] samples in all.
    pub sample_rate_hz: f64,
    /// Initial disturbance: amplitude of the least stable mode in its larger coordinate
    /// [m], in (0, ∞).
    pub disturbance_m: f64,
    /// Solver options (defaults: rtol 1e-10, atol 1e-15).
    pub ode: Options,
}

impl CouplingRun {
    /// A 1 s run at 20 kHz from a 1 µm disturbance on a tread at constant
    /// `wheel_speed_m_s` [m/s], μ at the relative speed, stick with μ_s = μ(0), tight
    /// tolerances.
    pub fn new(friction: FrictionCurve, wheel_speed_m_s: f64) -> Self {
        CouplingRun {
            friction,
            speed: FrictionSpeed::Relative,
            wheel: WheelMotion::Constant {
                v_m_s: wheel_speed_m_s,
            },
            contact: Contact::StickSlip { static_ratio: 1.0 },
            duration_s: 1.0,
            sample_rate_hz: 20_000.0,
            disturbance_m: 1e-6,
            ode: Options {
                rtol: 1e-10,
                atol: 1e-15,
                max_steps: 2_000_000,
                ..Options::default()
            },
        }
    }
}

/// A time run of the nonlinear model, uniformly sampled at t_k = k / f_s.
#[derive(Clone, Debug, PartialEq)]
pub struct CouplingResponse {
    /// The run: the [`CoupledColumn`]s, phases and events.
    pub run: Run<Phase, CoupledColumn>,
    /// Steady-sliding x at t = 0 [m].
    pub equilibrium_x_m: f64,
    /// Steady-sliding y at t = 0 [m].
    pub equilibrium_y_m: f64,
    /// Steady-sliding N at t = 0 [N].
    pub equilibrium_normal_force_n: f64,
    /// μ of steady sliding at t = 0 [-].
    pub mu_steady: f64,
    /// Re λ of the least stable mode of the linearisation at t = 0 [1/s] (the
    /// disturbed mode).
    pub predicted_growth_rate_1_s: f64,
    /// |Im λ|/2π of that mode [Hz].
    pub predicted_frequency_hz: f64,
    /// Growth rate fitted to the envelope while the amplitude is small [1/s] (module
    /// doc); `None` with fewer than [`MIN_FIT_PEAKS`] peaks in the window.
    pub measured_growth_rate_1_s: Option<f64>,
    /// Peaks used by the fit.
    pub fit_peaks: usize,
    /// Time of the last peak used by the fit [s].
    pub fit_end_s: Option<f64>,
    /// When the block first left the tread [s].
    pub contact_lost_s: Option<f64>,
    /// When it first stuck [s] (with `Contact::StopAtStick`, where the run ended).
    pub first_stick_s: Option<f64>,
    /// Stick intervals.
    pub stick_count: usize,
    /// Share of the record spent in stick [-].
    pub stick_fraction: f64,
    /// Share of the record spent out of contact [-].
    pub separated_fraction: f64,
}

impl CouplingResponse {
    /// Column `c` of the run.
    pub fn col(&self, c: CoupledColumn) -> &[f64] {
        self.run.series.col(c)
    }
}

/// Least-squares growth rate from the peaks of |s| (module doc): (σ [1/s], peaks used,
/// time of the last peak [s]).
fn fit_growth(t: &[f64], s: &[f64], limit: f64) -> (Option<f64>, usize, Option<f64>) {
    let mut pts: Vec<(f64, f64)> = Vec::new();
    for k in 1..s.len().saturating_sub(1) {
        let (a, b, c) = (s[k - 1].abs(), s[k].abs(), s[k + 1].abs());
        if !(b >= a && b > c && a > 0.0 && c > 0.0) {
            continue;
        }
        if b > limit {
            break;
        }
        let (la, lb, lc) = (a.ln(), b.ln(), c.ln());
        let den = la - 2.0 * lb + lc;
        let (off, peak) = if den < 0.0 {
            let off = 0.5 * (la - lc) / den;
            (off, lb - 0.25 * (la - lc) * off)
        } else {
            (0.0, lb)
        };
        let dt = t[k + 1] - t[k];
        pts.push((t[k] + off * dt, peak));
    }
    if pts.len() < MIN_FIT_PEAKS {
        return (None, pts.len(), pts.last().map(|p| p.0));
    }
    let n = pts.len() as f64;
    let tm = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let lm = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for &(ti, li) in &pts {
        sxy += (ti - tm) * (li - lm);
        sxx += (ti - tm) * (ti - tm);
    }
    (Some(sxy / sxx), pts.len(), pts.last().map(|p| p.0))
}

/// Steady sliding at t = 0 of a run and its linearisation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SteadySliding {
    /// μ at v_w(0) [-].
    pub mu: f64,
    /// (x, y) of the equilibrium [m].
    pub equilibrium_m: [f64; 2],
    /// Its normal force [N].
    pub normal_force_n: f64,
    lin: Linear,
}

impl SteadySliding {
    /// The four eigenvalues of the linearisation (with the law's slope folded into c_x
    /// for μ at the relative speed).
    pub fn eigenvalues(&self) -> [Eigen; 4] {
        self.lin.eigenvalues(self.mu)
    }

    /// max Re λ of the linearisation [1/s].
    pub fn growth_rate_1_s(&self) -> f64 {
        self.lin.growth_rate(self.mu)
    }
}

/// The speed over which μ(v) bends near `v_m_s` [m/s]: |μ'| / |μ''| (for the
/// exponential fall μ_k + (μ_s − μ_k) e^{−v/v_s} it is v_s), μ'' by a central
/// difference of the closed-form μ'; infinite for a straight law.
fn bend_speed_m_s(curve: &FrictionCurve, v_m_s: f64) -> f64 {
    let h = 1e-4 * v_m_s.abs().max(1e-3);
    let d2 = (curve.dmu_dv(v_m_s + h) - curve.dmu_dv((v_m_s - h).max(0.0)))
        / (v_m_s + h - (v_m_s - h).max(0.0));
    let d1 = curve.dmu_dv(v_m_s).abs();
    if d2 == 0.0 || !d2.is_finite() {
        f64::INFINITY
    } else {
        d1 / d2.abs()
    }
}

/// Runs the nonlinear model (module doc; slip, stick and contact loss on the model
/// driver) from steady sliding at t = 0 disturbed along its least stable mode.
pub fn run_response(
    input: &ModeCouplingInput,
    run: &CouplingRun,
) -> Result<CouplingResponse, ModeCouplingError> {
    input.validate()?;
    let positive = |field, label, unit, v: f64| {
        if v > 0.0 && v.is_finite() {
            Ok(())
        } else {
            Err(out_of_range(field, label, unit, v, "(0, ∞)"))
        }
    };
    positive("duration_s", "run length", "s", run.duration_s)?;
    positive(
        "disturbance_m",
        "initial disturbance",
        "m",
        run.disturbance_m,
    )?;
    let v_w = run.wheel.speed_m_s(0.0);
    positive("wheel_speed_m_s", "tread speed v_w at t = 0", "m/s", v_w)?;
    let SteadySliding {
        mu: mu0,
        equilibrium_m: [x_eq, y_eq],
        normal_force_n: n_eq,
        lin,
    } = input.steady_sliding(run)?;
    let f_max_hz = lin
        .eigenvalues(mu0)
        .iter()
        .map(|e| e.modulus_1_s())
        .fold(0.0, f64::max)
        / std::f64::consts::TAU;
    let min_rate = MIN_SAMPLES_PER_PERIOD * f_max_hz;
    let max_rate = MAX_RUN_SAMPLES as f64 / run.duration_s;
    if !(run.sample_rate_hz >= min_rate && run.sample_rate_hz <= max_rate) {
        return Err(out_of_range(
            "sample_rate_hz",
            "output sample rate",
            "Hz",
            run.sample_rate_hz,
            format!("[{min_rate:.1}, {max_rate:.1}] (at least {MIN_SAMPLES_PER_PERIOD} samples per period of the fastest mode, {f_max_hz:.2} Hz, and at most {MAX_RUN_SAMPLES} samples)"),
        ));
    }

    let (lambda, phi) = lin.leading_mode(mu0);
    let eps = run.disturbance_m;
    let model = input.block(
        run,
        [
            x_eq + eps * phi[0].re,
            y_eq + eps * phi[1].re,
            eps * (lambda * phi[0]).re,
            eps * (lambda * phi[1]).re,
        ],
    );
    let out = models::simulate(&model, run.duration_s, run.sample_rate_hz, &run.ode).map_err(
        |e| match e {
            ModelError::Ode(o) => ModeCouplingError::Ode(o),
            other => ModeCouplingError::Model(other),
        },
    )?;

    let share = |kind: Phase| {
        out.phases
            .iter()
            .filter(|p| p.kind == kind)
            .map(|p| p.duration_s())
            .fold(0.0, |a, d| a + d)
            / run.duration_s
    };
    let first = |kind: Phase| {
        out.phases
            .iter()
            .find(|p| p.kind == kind)
            .map(|p| p.start_s)
    };
    let stick_count = out.phases.iter().filter(|p| p.kind == Phase::Stick).count();
    let first_stick_s = first(Phase::Stick).or_else(|| {
        out.events
            .iter()
            .find(|e| e.name == "v_rel_zero")
            .map(|e| e.t_s)
    });

    // Amplitude (in the mode's larger coordinate) at which the model stops being
    // linear: N = 0, v_rel = 0, or ẋ of the order of the speed over which μ(v) bends.
    let mut a_lin = f64::INFINITY;
    if phi[1].norm() > 0.0 {
        a_lin = a_lin.min(n_eq / (lin.kc * phi[1].norm()));
    }
    let xdot_per_amp = (lambda * phi[0]).norm();
    if xdot_per_amp > 0.0 {
        a_lin = a_lin.min(v_w / xdot_per_amp);
        let curvature = bend_speed_m_s(&run.friction, v_w);
        if run.speed == FrictionSpeed::Relative && curvature.is_finite() {
            a_lin = a_lin.min(curvature / xdot_per_amp);
        }
    }
    let series = &out.series;
    let (signal, eq) = if phi[0].norm() >= phi[1].norm() {
        (series.col(CoupledColumn::X), x_eq)
    } else {
        (series.col(CoupledColumn::Y), y_eq)
    };
    let dev: Vec<f64> = signal.iter().map(|v| v - eq).collect();
    let (measured, fit_peaks, fit_end_s) = fit_growth(
        series.col(CoupledColumn::Time),
        &dev,
        SMALL_AMPLITUDE_FRACTION * a_lin,
    );

    Ok(CouplingResponse {
        equilibrium_x_m: x_eq,
        equilibrium_y_m: y_eq,
        equilibrium_normal_force_n: n_eq,
        mu_steady: mu0,
        predicted_growth_rate_1_s: lambda.re,
        predicted_frequency_hz: lambda.im.abs() / std::f64::consts::TAU,
        measured_growth_rate_1_s: measured,
        fit_peaks,
        fit_end_s,
        contact_lost_s: first(Phase::Separated),
        first_stick_s,
        stick_count,
        stick_fraction: share(Phase::Stick),
        separated_fraction: share(Phase::Separated),
        run: out,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn validate_names_field_unit_and_range() {
        let mut p = ModeCouplingInput::preset();
        assert_eq!(p.validate(), Ok(()));
        p.mass_kg = -1.0;
        assert_eq!(
            p.validate().map_err(|e| e.to_string()),
            Err("mass_kg = -1 is out of range: block mass m [kg] must be in (0, ∞)".into())
        );
        let mut p = ModeCouplingInput::preset();
        p.alpha2_deg = 190.0;
        assert_eq!(
            p.validate().map_err(|e| e.to_string()),
            Err(
                "alpha2_deg = 190 is out of range: spring angle α2 [deg] must be in [0, 180]"
                    .into()
            )
        );
        let mut p = ModeCouplingInput::preset();
        p.damping_y_ns_m = f64::NAN;
        assert!(matches!(
            p.validate(),
            Err(ModeCouplingError::OutOfRange {
                field: "damping_y_ns_m",
                ..
            })
        ));
        // Invalid input: NaN eigenvalues and no μ_crit, no panic or endless Schur loop.
        assert!(p.eigenvalues(0.3).iter().all(|e| e.re_1_s.is_nan()));
        assert_eq!(p.mu_critical(1.0), None);
        assert!(ModeCouplingInput::preset().eigenvalues(f64::NAN)[0]
            .re_1_s
            .is_nan());
    }

    #[test]
    fn preset_flutters_inside_the_unit_interval() {
        let p = ModeCouplingInput::preset();
        let (k11, k12, k22) = p.spring_stiffness_n_m();
        assert!((k11 - 1.125e6).abs() < 1e-6 && (k22 - 0.375e6).abs() < 1e-6);
        assert!((k12 - 3f64.sqrt() / 4.0 * 0.5e6).abs() < 1e-6);
        let u = p.mu_critical_undamped().unwrap();
        assert!((u - 0.288_675).abs() < 1e-6, "{u}");
        let d = p.mu_critical(1.0).unwrap();
        assert!(d > 0.0 && d < u, "{d}");
        assert!(
            (p.merge_frequency_hz().unwrap() - 1.25e6f64.sqrt() / std::f64::consts::TAU).abs()
                < 1e-9
        );
        // K(0) has eigenvalues 1.0 and 1.5 MN/m (tr = 2.5e6, det = 1.5e12).
        let k = p.stiffness_matrix(0.0);
        assert!((k[0][0] + k[1][1] - 2.5e6).abs() < 1e-6);
        assert!((k[0][0] * k[1][1] - k[0][1] * k[1][0] - 1.5e12).abs() < 1.0);
    }

    #[test]
    fn eigenvalues_come_sorted_in_conjugate_pairs() {
        let p = ModeCouplingInput::preset();
        for mu in [0.0, 0.2, 0.4] {
            let e = p.eigenvalues(mu);
            for w in e.windows(2) {
                assert!(w[0].im_rad_s <= w[1].im_rad_s);
            }
            for i in 0..2 {
                let (a, b) = (e[i], e[3 - i]);
                assert!((a.im_rad_s + b.im_rad_s).abs() < 1e-9 * b.modulus_1_s());
                assert!((a.re_1_s - b.re_1_s).abs() < 1e-9 * b.modulus_1_s());
                assert!((a.frequency_hz - b.im_rad_s / std::f64::consts::TAU).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn equilibrium_is_a_rest_point_of_the_nonlinear_model() {
        use numerics::events::Model;
        let p = ModeCouplingInput::preset();
        let ([x, y], n) = p.equilibrium(0.3).unwrap();
        let run = CouplingRun::new(FrictionCurve::Constant { mu: 0.3 }, 5.0);
        let m = p.block(&run, [x, y, 0.0, 0.0]);
        let mut d = [0.0; 4];
        m.rhs(Phase::Slip { direction: 1 }, 0.0, &[x, y, 0.0, 0.0], &mut d);
        assert!(d.iter().all(|v| v.abs() < 1e-9), "{d:?}");
        let det0 = p.stiffness_determinant_n2_m2(0.0);
        let det = p.stiffness_determinant_n2_m2(0.3);
        assert!((n - p.preload_n * det0 / det).abs() < 1e-9 * n);
    }

    #[test]
    fn growth_fit_recovers_a_synthetic_envelope() {
        let (sigma, w) = (3.0, 2.0 * std::f64::consts::PI * 150.0);
        let t: Vec<f64> = (0..20_000).map(|k| k as f64 / 20_000.0).collect();
        let s: Vec<f64> = t
            .iter()
            .map(|&t| 1e-6 * (sigma * t).exp() * (w * t + 0.3).cos())
            .collect();
        let (g, n, _) = fit_growth(&t, &s, 1.0);
        assert!(n > 250);
        assert!((g.unwrap() - sigma).abs() < 1e-3 * sigma, "{g:?}");
        // The window ends at the limit.
        let (_, n2, end) = fit_growth(&t, &s, 1e-6 * (sigma * 0.5).exp());
        assert!(n2 < n && end.unwrap() <= 0.5);
    }

    #[test]
    fn run_rejects_bad_settings() {
        let p = ModeCouplingInput::preset();
        let mut r = CouplingRun::new(FrictionCurve::Constant { mu: 0.3 }, 5.0);
        r.sample_rate_hz = 100.0;
        assert!(matches!(
            run_response(&p, &r),
            Err(ModeCouplingError::OutOfRange {
                field: "sample_rate_hz",
                ..
            })
        ));
        let r = CouplingRun::new(FrictionCurve::Constant { mu: 2.5 }, 5.0);
        assert!(matches!(
            run_response(&p, &r),
            Err(ModeCouplingError::OutOfRange { field: "mu", .. })
        ));
    }
}
