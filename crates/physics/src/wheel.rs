//! The surface the block rubs on: a braked wheel's tread or a belt.
//!
//! ```text
//! v_w(t) = max(v₀ − a t, 0)   (braking; a kink at the stop t = v₀/a)   [1, Eq. 13]
//!        = v₀                 (a belt at constant speed)
//! ```
//!
//! References:
//! 1. N. Kunla, A. Suebsomran, *Sound & Vibration* 60(1) 3813, 2026, Eq. (13).

use numerics::error::ModelError;

/// Motion of the surface the block rubs on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum WheelMotion {
    /// v_w = max(v₀ − a t, 0): a braked wheel.
    Braking {
        /// v₀ [m/s], ≥ 0.
        v0_m_s: f64,
        /// a [m/s²], ≥ 0.
        deceleration_m_s2: f64,
    },
    /// v_w = v₀: a belt at constant speed.
    Constant {
        /// v₀ [m/s], ≥ 0.
        v_m_s: f64,
    },
}

impl WheelMotion {
    /// Surface speed v_w [m/s] at `t_s` [s].
    #[inline]
    pub fn speed_m_s(&self, t_s: f64) -> f64 {
        match *self {
            WheelMotion::Braking {
                v0_m_s,
                deceleration_m_s2,
            } => (v0_m_s - deceleration_m_s2 * t_s).max(0.0),
            WheelMotion::Constant { v_m_s } => v_m_s,
        }
    }

    /// dv_w/dt [m/s²] at `t_s` [s] (0 from the stop on).
    #[inline]
    pub fn accel_m_s2(&self, t_s: f64) -> f64 {
        match *self {
            WheelMotion::Braking {
                v0_m_s,
                deceleration_m_s2,
            } if v0_m_s - deceleration_m_s2 * t_s > 0.0 => -deceleration_m_s2,
            _ => 0.0,
        }
    }

    /// Checks the speeds and the deceleration (finite, ≥ 0), naming the field.
    pub fn validate(&self) -> Result<(), ModelError> {
        match *self {
            WheelMotion::Braking {
                v0_m_s,
                deceleration_m_s2,
            } => {
                ModelError::require("wheel.v0_m_s", v0_m_s, v0_m_s >= 0.0, "≥ 0 m/s")?;
                ModelError::require(
                    "wheel.deceleration_m_s2",
                    deceleration_m_s2,
                    deceleration_m_s2 >= 0.0,
                    "≥ 0 m/s²",
                )
            }
            WheelMotion::Constant { v_m_s } => {
                ModelError::require("wheel.v_m_s", v_m_s, v_m_s >= 0.0, "≥ 0 m/s")
            }
        }
    }

    /// Times [s] at which the braking surface passes the speeds `v_m_s` [m/s] strictly
    /// between its start and standstill (none for a constant speed).
    pub fn passing_s(&self, v_m_s: &[f64]) -> Vec<f64> {
        match *self {
            WheelMotion::Braking {
                v0_m_s,
                deceleration_m_s2,
            } if deceleration_m_s2 > 0.0 => v_m_s
                .iter()
                .filter(|&&v| v > 0.0 && v < v0_m_s)
                .map(|&v| (v0_m_s - v) / deceleration_m_s2)
                .collect(),
            _ => Vec::new(),
        }
    }

    /// Time the surface stops [s], if it does.
    pub fn stop_s(&self) -> Option<f64> {
        match *self {
            WheelMotion::Braking {
                v0_m_s,
                deceleration_m_s2,
            } if deceleration_m_s2 > 0.0 => Some(v0_m_s / deceleration_m_s2),
            _ => None,
        }
    }
}
