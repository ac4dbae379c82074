//! The two-degree-of-freedom block of the mode-coupling model on the model driver:
//! sliding, sticking and losing contact with the tread.
//!
//! ```text
//! state q = (x, y, ẋ, ẏ) from the unloaded springs   (x tangential, y normal, +y towards the tread)
//! N      = max(0, N0 + k_c y)                           normal force [N]
//! v_w(t) = the wheel's tread speed (braking or constant), v_rel = v_w − ẋ
//! m ẍ + c_x ẋ + k11 x + k12 y = F
//! m ÿ + c_y ẏ + k21 x + k22 y = N0 − N                 (k21 = k12)
//!
//! slip (Slip{d}, d = sgn v_rel):  F = d μ(v_s) N,  v_s = v_w (μ at the wheel) or v_rel
//! stick (Stick):   ẋ = v_w, ẍ = dv_w/dt,  F = R = m dv_w/dt + c_x v_w + k11 x + k12 y
//!                  holds while |R| ≤ μ_h N,  μ_h = max(μ_s, μ(v_s) at v_rel = 0), μ_s = ratio · μ(0)
//! separated (Separated):  N0 + k_c y < 0, N = 0, F = 0 (the block flies free on its springs)
//!
//! events  slip:      v_rel = 0 (against d) → stick if |R| ≤ μ_h N, else slip sgn R
//!                    N0 + k_c y = 0, falling → separated
//!         stick:     μ_h N ∓ R = 0, falling → slip ±1
//!         separated: N0 + k_c y = 0, rising → slip sgn v_rel (or stick as at v_rel = 0)
//! ```
//! Every event function is affine in the state with a time part affine between the
//! wheel's kinks, so the driver can bound it between probes ([`EventShape::Affine`]).
//! As in [`super::friction_oscillator`], the ẋ state is held during stick and the
//! outputs use ẋ = v_w, v_rel = 0 and the reaction R as the friction force.
//!
//! References: Hoffmann et al. (2002) for the model (see [`crate::mode_coupling`]);
//! Leine et al. (1998) for the switch model of stick and slip (see [`super`]).

use numerics::error::ModelError;
use numerics::events::{Action, Direction, Event, EventShape, Model, Start};

use crate::block::oscillator::validate_curve;
use crate::contact::{Contact, CoupledColumn, Phase};
use crate::friction::{FrictionCurve, FrictionSpeed};
use crate::wheel::WheelMotion;

const X: usize = 0;
const Y: usize = 1;
const XD: usize = 2;
const YD: usize = 3;

/// The mode-coupling block on the tread (module doc), SI units.
#[derive(Clone, Debug, PartialEq)]
pub struct CoupledBlock {
    /// m [kg], > 0.
    pub mass_kg: f64,
    /// k11 [N/m].
    pub k11_n_m: f64,
    /// k12 = k21 [N/m].
    pub k12_n_m: f64,
    /// k22 [N/m].
    pub k22_n_m: f64,
    /// Contact stiffness k_c [N/m], > 0.
    pub contact_stiffness_n_m: f64,
    /// Preload N0 [N], ≥ 0.
    pub preload_n: f64,
    /// c_x [N·s/m], ≥ 0.
    pub damping_x_ns_m: f64,
    /// c_y [N·s/m], ≥ 0.
    pub damping_y_ns_m: f64,
    /// μ(v).
    pub friction: FrictionCurve,
    /// The speed μ is evaluated at.
    pub speed: FrictionSpeed,
    /// The tread's motion.
    pub wheel: WheelMotion,
    /// Stick treatment (`StopAtStick` ends the run at the first v_rel = 0).
    pub contact: Contact,
    /// q(0) = (x [m], y [m], ẋ [m/s], ẏ [m/s]).
    pub initial: [f64; 4],
}

impl CoupledBlock {
    /// N [N] at normal displacement `y_m` [m].
    #[inline]
    pub fn normal_force_n(&self, y_m: f64) -> f64 {
        (self.preload_n + self.contact_stiffness_n_m * y_m).max(0.0)
    }

    /// Static coefficient μ_s [-].
    pub fn static_mu(&self) -> f64 {
        let ratio = match self.contact {
            Contact::StopAtStick => 1.0,
            Contact::StickSlip { static_ratio } => static_ratio,
        };
        ratio * self.friction.mu(0.0)
    }

    /// The coefficient that holds the block at v_rel = 0 at `t_s` [s], μ_h [-]: the
    /// larger of μ_s and μ read where slip reads it, as for the 1-DOF block
    /// ([`super::FrictionOscillator::hold_mu`], Filippov's sliding mode).
    #[inline]
    pub fn hold_mu(&self, t_s: f64) -> f64 {
        match (self.contact, self.speed) {
            (Contact::StickSlip { .. }, FrictionSpeed::Wheel) => self
                .static_mu()
                .max(self.friction.mu(self.wheel.speed_m_s(t_s))),
            _ => self.static_mu(),
        }
    }

    /// The rate at which a law read at v_rel that rises with speed damps the slip at the
    /// preload, N₀ max μ'⁺/m [1/s] (0 with μ at the wheel speed), as the 1-DOF block's
    /// (`block/stiffness.rs`). N = N₀ + k_c y grows as the block flutters into the tread,
    /// so the rate in the run can be higher: this is a lower bound.
    pub fn sliding_rate_1_s(&self) -> f64 {
        if self.speed != FrictionSpeed::Relative {
            return 0.0;
        }
        let v_max = 2.0
            * self
                .wheel
                .speed_m_s(0.0)
                .abs()
                .max(self.initial[XD].abs())
                .max(1e-3);
        self.preload_n * self.friction.rise(v_max).slope_s_m / self.mass_kg
    }

    /// μ_h changes along a braking run (see [`super::FrictionOscillator::hold_varies`]).
    pub fn hold_varies(&self) -> bool {
        let v0 = self.wheel.speed_m_s(0.0);
        matches!(self.wheel, WheelMotion::Braking { .. })
            && self.speed == FrictionSpeed::Wheel
            && matches!(self.contact, Contact::StickSlip { .. })
            && (0..=256).any(|i| self.friction.mu(v0 * f64::from(i) / 256.0) > self.static_mu())
    }

    /// Sliding μ [-] at `t_s` [s] with tangential velocity `xdot_m_s` [m/s].
    #[inline]
    pub fn sliding_mu(&self, t_s: f64, xdot_m_s: f64) -> f64 {
        let vw = self.wheel.speed_m_s(t_s);
        self.friction.mu(match self.speed {
            FrictionSpeed::Wheel => vw,
            FrictionSpeed::Relative => vw - xdot_m_s,
        })
    }

    /// Reaction R [N] the contact carries while stuck: m dv_w/dt + c_x v_w + k11 x + k12 y.
    #[inline]
    pub fn reaction_n(&self, t_s: f64, x_m: f64, y_m: f64) -> f64 {
        self.mass_kg * self.wheel.accel_m_s2(t_s)
            + self.damping_x_ns_m * self.wheel.speed_m_s(t_s)
            + self.k11_n_m * x_m
            + self.k12_n_m * y_m
    }

    fn phase_at_zero_v_rel(&self, t_s: f64, q: &[f64]) -> Phase {
        let r = self.reaction_n(t_s, q[X], q[Y]);
        match self.contact {
            Contact::StickSlip { .. }
                if r.abs() <= self.hold_mu(t_s) * self.normal_force_n(q[Y]) =>
            {
                Phase::Stick
            }
            _ => Phase::Slip {
                direction: if r >= 0.0 { 1 } else { -1 },
            },
        }
    }

    /// The phase of a block that touches the tread at (t, q), moving or not.
    fn phase_in_contact(&self, t_s: f64, q: &mut [f64]) -> Phase {
        let v_rel = self.wheel.speed_m_s(t_s) - q[XD];
        if v_rel > 0.0 {
            Phase::Slip { direction: 1 }
        } else if v_rel < 0.0 {
            Phase::Slip { direction: -1 }
        } else {
            let p = self.phase_at_zero_v_rel(t_s, q);
            if p == Phase::Stick {
                q[XD] = self.wheel.speed_m_s(t_s);
            }
            p
        }
    }

    fn contact_gap_event(direction: Direction, name: &'static str, kc: f64) -> Event {
        Event {
            name,
            direction,
            boundary: true,
            shape: EventShape::Affine {
                weights: vec![(Y, kc)],
            },
        }
    }
}

impl Model for CoupledBlock {
    type Phase = Phase;
    type Column = CoupledColumn;

    /// Stiff where a law rising with v_rel damps the slip over
    /// [`crate::block::STIFF_RATIO`] times the block's own rate √(S/m) + (c_x +
    /// c_y)/m, S = k11 + k22 + k_c: DOPRI5 then overshot the sliding equilibrium that
    /// follows every stick (found by the property test under a random seed: LuGre's
    /// steady curve rising from 0.4 to 0.59 within 1 mm/s carried the block past the
    /// tread with the friction still pushing it on, in 48 samples).
    fn stiff(&self) -> bool {
        let s = self.k11_n_m + self.k22_n_m + self.contact_stiffness_n_m;
        let own =
            (s / self.mass_kg).sqrt() + (self.damping_x_ns_m + self.damping_y_ns_m) / self.mass_kg;
        self.sliding_rate_1_s() > crate::block::STIFF_RATIO * own
    }

    fn dim(&self) -> usize {
        4
    }

    fn validate(&self) -> Result<(), ModelError> {
        ModelError::require("mass_kg", self.mass_kg, self.mass_kg > 0.0, "> 0 kg")?;
        for (field, v) in [
            ("k11_n_m", self.k11_n_m),
            ("k12_n_m", self.k12_n_m),
            ("k22_n_m", self.k22_n_m),
        ] {
            ModelError::require(field, v, true, "finite (N/m)")?;
        }
        ModelError::require(
            "contact_stiffness_n_m",
            self.contact_stiffness_n_m,
            self.contact_stiffness_n_m > 0.0,
            "> 0 N/m",
        )?;
        ModelError::require("preload_n", self.preload_n, self.preload_n >= 0.0, "≥ 0 N")?;
        ModelError::require(
            "damping_x_ns_m",
            self.damping_x_ns_m,
            self.damping_x_ns_m >= 0.0,
            "≥ 0 N·s/m",
        )?;
        ModelError::require(
            "damping_y_ns_m",
            self.damping_y_ns_m,
            self.damping_y_ns_m >= 0.0,
            "≥ 0 N·s/m",
        )?;
        for (field, v) in ["x_m", "y_m", "xdot_m_s", "ydot_m_s"]
            .into_iter()
            .zip(self.initial)
        {
            ModelError::require(field, v, true, "finite")?;
        }
        self.wheel.validate()?;
        if let Contact::StickSlip { static_ratio } = self.contact {
            ModelError::require(
                "contact.static_ratio",
                static_ratio,
                static_ratio >= 1.0,
                "≥ 1",
            )?;
        }
        validate_curve(&self.friction)
    }

    fn initial_state(&self) -> Vec<f64> {
        self.initial.to_vec()
    }

    fn start(&self, q: &mut [f64]) -> Start<Phase> {
        if self.preload_n + self.contact_stiffness_n_m * q[Y] < 0.0 {
            return Start {
                phase: Phase::Separated,
                stop: false,
            };
        }
        let v_rel = self.wheel.speed_m_s(0.0) - q[XD];
        let phase = self.phase_in_contact(0.0, q);
        Start {
            phase,
            stop: v_rel == 0.0 && self.contact == Contact::StopAtStick,
        }
    }

    #[inline]
    fn rhs(&self, phase: Phase, t: f64, q: &[f64], dq: &mut [f64]) {
        let inv_m = 1.0 / self.mass_kg;
        let n = match phase {
            Phase::Separated => 0.0,
            _ => self.normal_force_n(q[Y]),
        };
        dq[Y] = q[YD];
        dq[YD] = (self.preload_n
            - n
            - self.damping_y_ns_m * q[YD]
            - self.k12_n_m * q[X]
            - self.k22_n_m * q[Y])
            * inv_m;
        match phase {
            Phase::Slip { direction } => {
                let f = self.sliding_mu(t, q[XD]) * n * if direction < 0 { -1.0 } else { 1.0 };
                dq[X] = q[XD];
                dq[XD] =
                    (f - self.damping_x_ns_m * q[XD] - self.k11_n_m * q[X] - self.k12_n_m * q[Y])
                        * inv_m;
            }
            Phase::Stick => {
                dq[X] = self.wheel.speed_m_s(t);
                dq[XD] = 0.0;
            }
            Phase::Separated => {
                dq[X] = q[XD];
                dq[XD] = (-self.damping_x_ns_m * q[XD] - self.k11_n_m * q[X] - self.k12_n_m * q[Y])
                    * inv_m;
            }
        }
    }

    fn events(&self, phase: Phase) -> Vec<Event> {
        let kc = self.contact_stiffness_n_m;
        match phase {
            Phase::Slip { direction } => vec![
                Event {
                    name: "v_rel_zero",
                    boundary: true,
                    direction: if direction > 0 {
                        Direction::Falling
                    } else {
                        Direction::Rising
                    },
                    shape: EventShape::Affine {
                        weights: vec![(XD, -1.0)],
                    },
                },
                Self::contact_gap_event(Direction::Falling, "contact_lost", kc),
            ],
            Phase::Stick => {
                // μ_h N(y) ∓ R: affine while μ_h is constant.
                let (mh, k11, k12) = (self.hold_mu(0.0), self.k11_n_m, self.k12_n_m);
                let shape = |weights| {
                    if self.hold_varies() {
                        EventShape::General
                    } else {
                        EventShape::Affine { weights }
                    }
                };
                vec![
                    Event {
                        name: "stick_limit_positive",
                        direction: Direction::Falling,
                        boundary: true,
                        shape: shape(vec![(X, -k11), (Y, mh * kc - k12)]),
                    },
                    Event {
                        name: "stick_limit_negative",
                        direction: Direction::Falling,
                        boundary: true,
                        shape: shape(vec![(X, k11), (Y, mh * kc + k12)]),
                    },
                ]
            }
            Phase::Separated => vec![Self::contact_gap_event(
                Direction::Rising,
                "contact_regained",
                kc,
            )],
        }
    }

    #[inline]
    fn event_value(&self, phase: Phase, index: usize, t: f64, q: &[f64]) -> f64 {
        let gap = self.preload_n + self.contact_stiffness_n_m * q[Y];
        match (phase, index) {
            (Phase::Slip { .. }, 0) => self.wheel.speed_m_s(t) - q[XD],
            (Phase::Slip { .. }, _) | (Phase::Separated, _) => gap,
            (Phase::Stick, i) => {
                let r = self.reaction_n(t, q[X], q[Y]);
                let limit = self.hold_mu(t) * gap;
                if i == 0 {
                    limit - r
                } else {
                    limit + r
                }
            }
        }
    }

    fn on_event(&self, phase: Phase, index: usize, t: f64, q: &mut [f64]) -> Action<Phase> {
        match (phase, index) {
            (Phase::Slip { .. }, 0) => match self.contact {
                Contact::StopAtStick => Action::Stop,
                Contact::StickSlip { .. } => {
                    q[XD] = self.wheel.speed_m_s(t);
                    let p = self.phase_at_zero_v_rel(t, q);
                    Action::Switch(p)
                }
            },
            (Phase::Slip { .. }, _) => Action::Switch(Phase::Separated),
            (Phase::Stick, i) => {
                q[XD] = self.wheel.speed_m_s(t);
                Action::Switch(Phase::Slip {
                    direction: if i == 0 { 1 } else { -1 },
                })
            }
            (Phase::Separated, _) => {
                let v_rel = self.wheel.speed_m_s(t) - q[XD];
                if v_rel == 0.0 && self.contact == Contact::StopAtStick {
                    return Action::Stop;
                }
                Action::Switch(self.phase_in_contact(t, q))
            }
        }
    }

    fn columns(&self) -> Vec<CoupledColumn> {
        use CoupledColumn::*;
        vec![X, Y, Xdot, Ydot, VWheel, VRel, Normal, Mu, Friction]
    }

    #[inline]
    fn output(&self, phase: Phase, t: f64, q: &[f64], out: &mut [f64]) {
        let vw = self.wheel.speed_m_s(t);
        out[0] = q[X];
        out[1] = q[Y];
        out[3] = q[YD];
        out[4] = vw;
        match phase {
            Phase::Slip { direction } => {
                let n = self.normal_force_n(q[Y]);
                let mu = self.sliding_mu(t, q[XD]);
                out[2] = q[XD];
                out[5] = vw - q[XD];
                out[6] = n;
                out[7] = mu;
                out[8] = mu * n * if direction < 0 { -1.0 } else { 1.0 };
            }
            Phase::Stick => {
                let n = self.normal_force_n(q[Y]);
                let r = self.reaction_n(t, q[X], q[Y]);
                out[2] = vw;
                out[5] = 0.0;
                out[6] = n;
                out[7] = if n > 0.0 { r / n } else { 0.0 };
                out[8] = r;
            }
            Phase::Separated => {
                out[2] = q[XD];
                out[5] = vw - q[XD];
                out[6] = 0.0;
                out[7] = 0.0;
                out[8] = 0.0;
            }
        }
    }

    fn kinks_s(&self) -> Vec<f64> {
        self.wheel.stop_s().into_iter().collect()
    }
}
