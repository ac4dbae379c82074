//! When the block on the model driver declares itself stiff
//! ([`numerics::events::Model::stiff`]): where
//! its fastest rate is far above its own, DOPRI5 would be held by its stability limit,
//! and under the automatic choice the driver takes RODAS4 from the start.
//!
//! ```text
//! own rate    √(k/m) + c/m
//! LuGre       the bristles' fastest rate (block/lugre.rs)
//! a static law read at v_rel:   λ_f = N max_v μ'(v)⁺ / m
//!             (m ÿ = d μ(v_w − ẏ) N − …, so ∂ÿ/∂ẏ = −N μ'(v_rel)/m: a law that rises
//!             with speed pulls v_rel to its sliding equilibrium at that rate)
//! stiff if    the rate > STIFF_RATIO × the own rate
//! ```
//! A law that falls with speed gives a growth, not a decay: DOPRI5's steps follow it for
//! accuracy, and RODAS4 would not take longer ones. μ' is read by
//! [`crate::friction::FrictionCurve::rise`] up to 2 v_max (v_max the largest of the
//! wheel's speed at t = 0, |ẏ₀| and 1 mm/s), which sees a rise within a millimetre a
//! second.
//!
//! Found by the property test under a random seed: a Stribeck curve from μ_S = 10⁻⁹ up
//! to μ_C = 0.25 within v_S = 1 mm/s at the relative speed has λ_f = 1.6·10⁶ 1/s against
//! the block's own 24 1/s; DOPRI5 at rtol 10⁻³ and 10⁻⁴ overshot the sliding equilibrium at
//! v_rel ≈ 0⁺ and drove the block past the wheel with the friction still pushing it on
//! (1228 samples against the contact's invariants, which the chain counted).

use super::oscillator::FrictionOscillator;
use crate::friction::FrictionSpeed;

/// A block is declared stiff where its fastest rate exceeds its own by this factor [-]:
/// DOPRI5 would then take ≥ 30 steps per period of the block for its stability alone.
pub const STIFF_RATIO: f64 = 100.0;

impl FrictionOscillator {
    /// The block's own rate √(k/m) + c/m [1/s].
    pub(crate) fn own_rate_1_s(&self) -> f64 {
        let b = &self.block;
        (b.stiffness_n_m / b.mass_kg).sqrt() + b.damping_ns_m / b.mass_kg
    }

    /// The rate at which a static law read at v_rel damps the slip, N max μ'⁺/m [1/s]
    /// (0 with μ at the wheel speed, or with LuGre, whose rates are its own).
    pub fn sliding_rate_1_s(&self) -> f64 {
        let b = &self.block;
        if b.speed != FrictionSpeed::Relative || b.friction.lugre().is_some() {
            return 0.0;
        }
        let v_max = 2.0
            * b.wheel
                .speed_m_s(0.0)
                .abs()
                .max(self.ydot0_m_s.abs())
                .max(1e-3);
        let slope = b.friction.rise(v_max).slope_s_m;
        b.normal_force_n * slope / b.mass_kg
    }

    /// Whether the block declares itself stiff (module doc).
    pub(crate) fn declares_stiff(&self) -> bool {
        match self.block.friction.lugre() {
            Some(l) => self.lugre_stiff(l),
            None => self.sliding_rate_1_s() > STIFF_RATIO * self.own_rate_1_s(),
        }
    }
}
