//! The block on the wheel (or a belt) with LuGre friction ([`crate::friction::lugre`]):
//! the bristle deflection z joins the block's states.
//!
//! ```text
//! state   (y, ẏ, z)  [+ W_f, E_c with energy tracking]
//! v_r   = v_w(t) − ẏ
//! ż     = v_r − σ₀ |v_r| z / g(v_r)
//! m ÿ   = N (σ₀ z + σ₁ ż + σ₂ v_r) − c ẏ − k y
//! phases  slip +1: v_r > ε v_S,  stick: |v_r| ≤ ε v_S,  slip −1: v_r < −ε v_S
//!         ε = STICK_FRACTION; the right-hand side is the same in all three
//! ```
//! The phases are a reading, not a switch of the model: the contact has no discrete
//! stick, so crossing ±ε v_S restarts the integrator and changes the phase column only.
//! `Contact::StopAtStick` (the paper's model) ends the run at the first entry into
//! stick; `Contact::StickSlip` carries on (its static ratio has no meaning here: the
//! break-away force is LuGre's own). μ is always read at v_r, whatever `speed` says.
//!
//! The Jacobian is given in closed form, so RODAS4 needs no differences; the model
//! declares itself stiff ([`Model::stiff`]) when its fastest rate (the bristles' σ₀ |v|/g,
//! N σ₁/m or √(N σ₀/m)) is over [`STIFF_RATIO`] times the block's own √(k/m) + c/m.

use numerics::events::{Action, Direction, Event, EventShape, Start};

use super::oscillator::FrictionOscillator;
use crate::contact::{Contact, Phase};
use crate::friction::lugre::{LuGre, STICK_FRACTION};

pub(crate) const STATE_Y: usize = 0;
pub(crate) const STATE_V: usize = 1;
/// The bristle state is integrated as w = σ₀ z [-], the bristles' share of μ
/// (|w| ≤ g_max), so that one atol suits it whatever σ₀: z itself is micrometres.
pub(crate) const STATE_Z: usize = 2;

pub use super::stiffness::STIFF_RATIO;

/// ∂ż/∂v_r and ∂ż/∂z at relative speed `v_r` [m/s] and deflection `z` [m], with
/// g' = dg/d|v| and s = sgn v_r: 1 − σ₀ z s (g − |v_r| g')/g² and −σ₀ |v_r|/g (|v_r| g'
/// taken as one finite product, [`LuGre::v_dg_dv`]).
#[inline]
fn z_rate_partials(l: &LuGre, v_r: f64, z: f64) -> (f64, f64) {
    let g = l.g(v_r);
    let s = if v_r < 0.0 { -1.0 } else { 1.0 };
    (
        1.0 - l.sigma0_1_m * z * s * (g - l.v_dg_dv(v_r)) / (g * g),
        -l.sigma0_1_m * v_r.abs() / g,
    )
}

/// The friction terms at relative speed `v_r` [m/s] and deflection `z` [m]:
/// (ż [m/s], μ [-]).
#[inline]
fn terms(l: &LuGre, v_r: f64, z: f64) -> (f64, f64) {
    let zd = l.z_rate(v_r, z);
    (zd, l.mu(v_r, z, zd))
}

impl FrictionOscillator {
    fn lugre_band_m_s(l: &LuGre) -> f64 {
        STICK_FRACTION * l.stribeck_speed_m_s
    }

    /// The reading of v_r: slip either way or stick (module doc).
    fn lugre_phase(l: &LuGre, v_r: f64) -> Phase {
        let band = Self::lugre_band_m_s(l);
        if v_r > band {
            Phase::Slip { direction: 1 }
        } else if v_r < -band {
            Phase::Slip { direction: -1 }
        } else {
            Phase::Stick
        }
    }

    pub(crate) fn lugre_dim(&self) -> usize {
        if self.track_energy {
            5
        } else {
            3
        }
    }

    pub(crate) fn lugre_start(&self, l: &LuGre, y: &[f64]) -> Start<Phase> {
        let v_r = self.block.wheel.speed_m_s(0.0) - y[STATE_V];
        let phase = Self::lugre_phase(l, v_r);
        Start {
            phase,
            stop: phase == Phase::Stick && self.contact == Contact::StopAtStick,
        }
    }

    #[inline]
    pub(crate) fn lugre_rhs(&self, l: &LuGre, t: f64, y: &[f64], dydt: &mut [f64]) {
        let b = &self.block;
        let v = y[STATE_V];
        let v_r = b.wheel.speed_m_s(t) - v;
        let (zd, mu) = terms(l, v_r, y[STATE_Z] / l.sigma0_1_m);
        let f = b.normal_force_n * mu;
        dydt[STATE_Y] = v;
        dydt[STATE_V] = (f - b.damping_ns_m * v - b.stiffness_n_m * y[STATE_Y]) / b.mass_kg;
        dydt[STATE_Z] = l.sigma0_1_m * zd;
        if self.track_energy {
            dydt[3] = f * v;
            dydt[4] = b.damping_ns_m * v * v;
        }
    }

    /// ∂f/∂y in closed form (module doc; ż's partials: [`z_rate_partials`]).
    pub(crate) fn lugre_jacobian(&self, l: &LuGre, t: f64, y: &[f64], jac: &mut [f64]) {
        let b = &self.block;
        let n = self.lugre_dim();
        let v = y[STATE_V];
        let z = y[STATE_Z] / l.sigma0_1_m;
        let v_r = b.wheel.speed_m_s(t) - v;
        let (dzd_dvr, dzd_dz) = z_rate_partials(l, v_r, z);
        let dzd_dv = -dzd_dvr;
        let dmu_dv = l.sigma1_s_m * dzd_dv - l.sigma2_s_m;
        let dmu_dz = l.sigma0_1_m + l.sigma1_s_m * dzd_dz;
        let nf = b.normal_force_n;
        jac.iter_mut().for_each(|x| *x = 0.0);
        let inv_m = 1.0 / b.mass_kg;
        jac[STATE_Y * n + STATE_V] = 1.0;
        jac[STATE_V * n + STATE_Y] = -b.stiffness_n_m * inv_m;
        jac[STATE_V * n + STATE_V] = (nf * dmu_dv - b.damping_ns_m) * inv_m;
        // In w = σ₀ z: ∂ẇ/∂ẏ = σ₀ ∂ż/∂ẏ, ∂ẇ/∂w = ∂ż/∂z, ∂(·)/∂w = ∂(·)/∂z / σ₀.
        let s0 = l.sigma0_1_m;
        jac[STATE_V * n + STATE_Z] = nf * dmu_dz * inv_m / s0;
        jac[STATE_Z * n + STATE_V] = s0 * dzd_dv;
        jac[STATE_Z * n + STATE_Z] = dzd_dz;
        if self.track_energy {
            let (_, mu) = terms(l, v_r, z);
            jac[3 * n + STATE_V] = nf * (dmu_dv * v + mu);
            jac[3 * n + STATE_Z] = nf * dmu_dz * v / s0;
            jac[4 * n + STATE_V] = 2.0 * b.damping_ns_m * v;
        }
    }

    /// ∂f/∂t in closed form: t enters through v_w(t) alone, so ∂f/∂t = (∂f/∂v_r) dv_w/dt.
    pub(crate) fn lugre_time_derivative(&self, l: &LuGre, t: f64, y: &[f64], dfdt: &mut [f64]) {
        let b = &self.block;
        let v = y[STATE_V];
        let z = y[STATE_Z] / l.sigma0_1_m;
        let v_r = b.wheel.speed_m_s(t) - v;
        let a_w = b.wheel.accel_m_s2(t);
        let (dzd_dvr, _) = z_rate_partials(l, v_r, z);
        let dmu_dvr = l.sigma1_s_m * dzd_dvr + l.sigma2_s_m;
        dfdt.iter_mut().for_each(|x| *x = 0.0);
        dfdt[STATE_V] = b.normal_force_n * dmu_dvr * a_w / b.mass_kg;
        dfdt[STATE_Z] = l.sigma0_1_m * dzd_dvr * a_w;
        if self.track_energy {
            dfdt[3] = b.normal_force_n * dmu_dvr * a_w * v;
        }
    }

    /// The fastest rate of the model [1/s]: the bristles' σ₀ v/g_min at the largest
    /// speed of the start, N σ₁/m and √(N σ₀/m).
    pub fn lugre_fastest_rate_1_s(&self, l: &LuGre) -> f64 {
        let b = &self.block;
        let v = b
            .wheel
            .speed_m_s(0.0)
            .abs()
            .max(self.ydot0_m_s.abs())
            .max(l.stribeck_speed_m_s);
        let g_min = l.mu_coulomb.min(l.mu_static);
        let n = b.normal_force_n;
        (l.sigma0_1_m * v / g_min)
            .max(n * l.sigma1_s_m / b.mass_kg)
            .max((n * l.sigma0_1_m / b.mass_kg).sqrt())
    }

    pub(crate) fn lugre_stiff(&self, l: &LuGre) -> bool {
        self.lugre_fastest_rate_1_s(l) > STIFF_RATIO * self.own_rate_1_s()
    }

    pub(crate) fn lugre_events(&self, phase: Phase) -> Vec<Event> {
        // v_r ∓ ε v_S = v_w(t) − ẏ ∓ ε v_S: affine in ẏ, and in t between kinks.
        let edge = |name, direction| Event {
            name,
            direction,
            boundary: true,
            shape: EventShape::Affine {
                weights: vec![(STATE_V, -1.0)],
            },
        };
        let mut ev = Vec::with_capacity(2);
        match phase {
            Phase::Slip { direction } if direction > 0 => {
                ev.push(edge("stick_entry", Direction::Falling));
            }
            Phase::Slip { .. } => ev.push(edge("stick_entry", Direction::Rising)),
            Phase::Stick | Phase::Separated => {
                ev.push(edge("slip_positive", Direction::Rising));
                ev.push(edge("slip_negative", Direction::Falling));
            }
        }
        if self.mark_turning_points && phase.is_slip() {
            ev.push(Self::turning_point());
        }
        ev
    }

    #[inline]
    pub(crate) fn lugre_event_value(
        &self,
        l: &LuGre,
        phase: Phase,
        index: usize,
        t: f64,
        y: &[f64],
    ) -> f64 {
        let v_r = self.block.wheel.speed_m_s(t) - y[STATE_V];
        let band = Self::lugre_band_m_s(l);
        match (phase, index) {
            (Phase::Slip { direction }, 0) if direction > 0 => v_r - band,
            (Phase::Slip { .. }, 0) => v_r + band,
            (Phase::Slip { .. }, _) => y[STATE_V],
            (_, 0) => v_r - band,
            (_, _) => v_r + band,
        }
    }

    pub(crate) fn lugre_on_event(&self, phase: Phase, index: usize) -> Action<Phase> {
        match (phase, index) {
            (Phase::Slip { .. }, 0) if self.contact == Contact::StopAtStick => Action::Stop,
            (Phase::Slip { .. }, 0) => Action::Switch(Phase::Stick),
            (Phase::Slip { .. }, _) => Action::Record,
            (_, 0) => Action::Switch(Phase::Slip { direction: 1 }),
            (_, _) => Action::Switch(Phase::Slip { direction: -1 }),
        }
    }

    #[inline]
    pub(crate) fn lugre_output(&self, l: &LuGre, t: f64, y: &[f64], out: &mut [f64]) {
        let b = &self.block;
        let vw = b.wheel.speed_m_s(t);
        let v = y[STATE_V];
        let (_, mu) = terms(l, vw - v, y[STATE_Z] / l.sigma0_1_m);
        out[0] = y[STATE_Y];
        out[1] = v;
        out[2] = vw;
        out[3] = vw - v;
        out[4] = mu;
        out[5] = mu * b.normal_force_n;
        out[6] = y[STATE_Z] / l.sigma0_1_m;
        if self.track_energy {
            out[7] = y[3];
            out[8] = y[4];
        }
    }

    /// Samples of a LuGre record that break its invariant: |z| ≤ g_max/σ₀ (Canudas de
    /// Wit et al.'s Property 1, the run starting from |z| within it), beyond the noise
    /// 10 (atol + rtol |w|)/σ₀ of the integrated w = σ₀ z.
    pub(crate) fn lugre_violations(&self, l: &LuGre, z: &[f64], rtol: f64, atol: f64) -> usize {
        let bound = l.g_max() / l.sigma0_1_m;
        z.iter()
            .filter(|z| z.abs() > bound * (1.0 + 1e-9 + 10.0 * rtol) + 10.0 * atol / l.sigma0_1_m)
            .count()
    }
}

#[cfg(test)]
#[path = "lugre_tests.rs"]
mod tests;
