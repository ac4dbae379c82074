//! The brake block as a stick–slip friction oscillator on a moving surface.
//!
//! ```text
//! m ÿ + c ẏ + k y = F,       y(0) = y₀, ẏ(0) = ẏ₀
//! v_w(t) = max(v₀ − a t, 0)   (WheelMotion::Braking; kink at t = v₀/a)   [1, Eq. 13]
//!        = v₀                 (WheelMotion::Constant: a belt)
//! v_rel  = v_w − ẏ                                                        [1, Eq. 12]
//! μ(v)   Karwatzki (v in km/h, converted from m/s)                        [1, Eq. 16]
//!        constant μ
//!        Stribeck: μ_C + (μ_S − μ_C) exp(−(|v|/v_S)^δ) + μ_v |v|   (v in m/s) [3]
//! v_s    = v_w (FrictionSpeed::Wheel, the paper's §5.1) or v_rel (Relative)
//! slip (phase Slip{d}, d = sgn v_rel):  F = d · μ(v_s) · N
//! stick (phase Stick):  ẏ = v_w, ÿ = dv_w/dt,  F = R = m dv_w/dt + c v_w + k y
//!   holds while |R| ≤ μ_h N,  μ_h = max(μ_s, μ(v_s)|_{v_rel = 0})           [2, §3; 5]
//!   μ_s = ratio · μ(0), ratio ≥ 1
//! events: slip → v_rel = 0 (crossing against d): stick if |R| ≤ μ_h N,
//!                                               else slip in direction sgn R
//!         stick → R = ±μ_h N: slip in direction ±1 (the net force's)
//! ```
//! μ_h is μ_s unless the law, read where slip reads it, gives more at v_rel = 0: with
//! μ at the wheel speed and a law that rises (μ(v_w) > μ_s), a block at v_rel = 0
//! with μ_s N < |R| < μ(v_w) N has no consistent slip — either direction's friction
//! turns v_rel back at once — and Filippov's convention [5] holds it: both slip fields
//! point at v_rel = 0, a sliding mode, which is a stick carried by the kinetic
//! friction. With μ at v_rel, μ(0) ≤ μ_s and μ_h = μ_s: Leine's switch model as is.
//! `Contact::StopAtStick` is the paper's model [1]: no stick phase, the run ends at
//! the first v_rel = 0. It takes the same steps and gives the same samples, bit for
//! bit, as `block::simulate` (the slip right-hand side is evaluated by the same
//! expressions). `Contact::StickSlip` carries on through stick and slip, also after the
//! wheel has stopped (the block settles, stuck or sliding, to the end of the record).
//!
//! During stick the state's ẏ component is held and the outputs use ẏ = v_w(t) and
//! v_rel = 0; the `mu` column is the mobilised coefficient R/N and `friction_n` is R.
//! With `track_energy`, two more states integrate the friction work on the block
//! W_f = ∫ F ẏ dt [J] and the energy the damper dissipates E_c = ∫ c ẏ² dt [J], so
//! that W_f = Δ(½ m ẏ² + ½ k y²) + E_c can be checked to the solver's tolerance.
//!
//! References:
//! 1. N. Kunla, A. Suebsomran, *Sound & Vibration* 60(1) 3813, 2026, §4–§6,
//!    Eqs. (8)–(17).
//! 2. R. I. Leine, D. H. van Campen, A. de Kraker, L. van den Steen, "Stick-slip
//!    vibrations induced by alternate friction models", Nonlinear Dynamics 16 (1998)
//!    41–54, §3 (switch model).
//! 3. B. Armstrong-Hélouvry, P. Dupont, C. Canudas de Wit, "A survey of models,
//!    analysis tools and compensation methods for the control of machines with
//!    friction", Automatica 30 (1994) 1083–1138, Eq. (5) (Stribeck curve).
//! 4. K. Popp, P. Stelter, "Stick-slip vibrations and chaos", Phil. Trans. R. Soc.
//!    Lond. A 332 (1990) 89–105 (the belt-driven oscillator).
//! 5. A. F. Filippov, *Differential Equations with Discontinuous Righthand Sides*,
//!    Kluwer 1988, §2.4 (sliding modes on a discontinuity surface).

use numerics::error::ModelError;
use numerics::events::{
    Action, Direction, Event, EventShape, LinearPhase, Model, PhaseCode, Start,
};
use numerics::series::Series;

use crate::block::Block;
pub use crate::contact::Contact;
use crate::contact::{BlockColumn, Phase};
pub use crate::friction::FrictionCurve;
use crate::friction::FrictionSpeed;
pub use crate::wheel::WheelMotion;

/// The friction curve's parameters in range, as a model error naming the field.
pub(crate) fn validate_curve(curve: &FrictionCurve) -> Result<(), ModelError> {
    match curve.out_of_range(0.0) {
        Some((field, value, range)) => Err(ModelError::OutOfRange {
            field,
            value,
            range,
        }),
        None => Ok(()),
    }
}

/// The block on the wheel (or a belt), Eq. (8) with stick–slip.
#[derive(Clone, Debug, PartialEq)]
pub struct FrictionOscillator {
    /// The block, its friction and the tread.
    pub block: Block,
    /// Stick treatment.
    pub contact: Contact,
    /// y(0) [m].
    pub y0_m: f64,
    /// ẏ(0) [m/s].
    pub ydot0_m_s: f64,
    /// LuGre's bristle deflection z(0) [m], |z(0)| ≤ g_max/σ₀ (unused by a static law).
    pub z0_m: f64,
    /// Record every maximum of y in slip (event `y_max`: ẏ falls through 0).
    pub mark_turning_points: bool,
    /// Integrate W_f [J] and E_c [J] as two more states (and columns).
    pub track_energy: bool,
    /// Record ẏ [m/s] alone (the map's amplitude reading): the one column `ydot_m_s`,
    /// each sample the value the full record has, without the other columns' work.
    pub velocity_only: bool,
}

const STATE_Y: usize = 0;
const STATE_V: usize = 1;

impl FrictionOscillator {
    /// Every column of the record ([`Model::output`] without `velocity_only`): kept
    /// out of line, so that the one-column record's samples inline their own.
    #[inline(never)]
    fn full_output(&self, phase: Phase, t: f64, y: &[f64], out: &mut [f64]) {
        if let FrictionCurve::LuGre(ref l) = self.block.friction {
            return self.lugre_output(l, t, y, out);
        }
        let vw = self.block.wheel.speed_m_s(t);
        out[0] = y[STATE_Y];
        out[2] = vw;
        match phase {
            Phase::Slip { direction } => {
                let v = y[STATE_V];
                // As `block::Series::derive`.
                let mu = self.sliding_mu(t, v);
                out[1] = v;
                out[3] = vw - v;
                out[4] = mu;
                out[5] = mu * self.block.normal_force_n * if direction < 0 { -1.0 } else { 1.0 };
            }
            Phase::Stick | Phase::Separated => {
                let r = self.reaction_n(t, y[STATE_Y]);
                out[1] = vw;
                out[3] = 0.0;
                out[4] = if self.block.normal_force_n > 0.0 {
                    r / self.block.normal_force_n
                } else {
                    0.0
                };
                out[5] = r;
            }
        }
        if self.track_energy {
            out[6] = y[2];
            out[7] = y[3];
        }
    }

    /// The block at rest, stopping at the first stick (the paper's model); set
    /// `contact` for stick–slip.
    pub fn from_block(b: &Block) -> Self {
        FrictionOscillator {
            block: b.clone(),
            contact: Contact::StopAtStick,
            y0_m: 0.0,
            ydot0_m_s: 0.0,
            z0_m: 0.0,
            mark_turning_points: false,
            track_energy: false,
            velocity_only: false,
        }
    }

    /// The block's velocity ẏ [m/s] at `t_s` [s] as the record's column writes it from
    /// the state `y` in `phase`: held at v_w in stick (where the state's ẏ is not
    /// integrated), the state's own in slip and for LuGre.
    #[inline(always)]
    pub fn recorded_velocity_m_s(&self, phase: Phase, t_s: f64, y: &[f64]) -> f64 {
        match (phase, &self.block.friction) {
            (_, FrictionCurve::LuGre(_)) | (Phase::Slip { .. }, _) => y[STATE_V],
            (Phase::Stick | Phase::Separated, _) => self.block.wheel.speed_m_s(t_s),
        }
    }

    /// Static coefficient μ_s [-] (μ(0) for `StopAtStick`).
    pub fn static_mu(&self) -> f64 {
        let ratio = match self.contact {
            Contact::StopAtStick => 1.0,
            Contact::StickSlip { static_ratio } => static_ratio,
        };
        ratio * self.block.friction.mu(0.0)
    }

    /// The coefficient that holds the block at v_rel = 0 at `t_s` [s], μ_h [-]: the
    /// larger of μ_s and the law read where slip reads it (module doc).
    #[inline]
    pub fn hold_mu(&self, t_s: f64) -> f64 {
        match (self.contact, self.block.speed) {
            (Contact::StickSlip { .. }, FrictionSpeed::Wheel) => self
                .static_mu()
                .max(self.block.friction.mu(self.block.wheel.speed_m_s(t_s))),
            _ => self.static_mu(),
        }
    }

    /// μ_h changes along the run: μ at a braking wheel's speed exceeds μ_s somewhere
    /// (checked at 257 speeds from v₀ to standstill). The stick events are then not
    /// affine in t, and are searched as general ones.
    pub fn hold_varies(&self) -> bool {
        let v0 = self.block.wheel.speed_m_s(0.0);
        matches!(self.block.wheel, WheelMotion::Braking { .. })
            && self.block.speed == FrictionSpeed::Wheel
            && matches!(self.contact, Contact::StickSlip { .. })
            && (0..=256)
                .any(|i| self.block.friction.mu(v0 * f64::from(i) / 256.0) > self.static_mu())
    }

    /// Sliding μ [-] at `t_s` [s] with block velocity `ydot_m_s` [m/s].
    #[inline]
    pub fn sliding_mu(&self, t_s: f64, ydot_m_s: f64) -> f64 {
        let vw = self.block.wheel.speed_m_s(t_s);
        let vs = match self.block.speed {
            FrictionSpeed::Wheel => vw,
            FrictionSpeed::Relative => vw - ydot_m_s,
        };
        self.block.friction.mu(vs)
    }

    /// Reaction R [N] the contact carries while stuck at `t_s` [s] with displacement
    /// `y_m` [m]: m dv_w/dt + c v_w + k y.
    #[inline]
    pub fn reaction_n(&self, t_s: f64, y_m: f64) -> f64 {
        self.block.mass_kg * self.block.wheel.accel_m_s2(t_s)
            + self.block.damping_ns_m * self.block.wheel.speed_m_s(t_s)
            + self.block.stiffness_n_m * y_m
    }

    /// Phase that holds at v_rel = 0 (Leine's transition conditions).
    fn phase_at_zero_v_rel(&self, t_s: f64, y_m: f64) -> Phase {
        let r = self.reaction_n(t_s, y_m);
        if r.abs() <= self.hold_mu(t_s) * self.block.normal_force_n {
            Phase::Stick
        } else {
            Phase::Slip {
                direction: if r > 0.0 { 1 } else { -1 },
            }
        }
    }

    /// Samples of this model's record `series` that break the contact's invariants —
    /// slip with F·v_rel < 0 where |v_rel| > 10 (atol + rtol |ẏ|), stick with
    /// |F| > μ_h N beyond 10 k (atol + rtol |y|) — for a verdict that must not rest on
    /// an unsound record. Ten times the event noise, as the dense output is only as
    /// accurate as the tolerances: a loose atol moves v_rel a few noise levels past zero
    /// after a restart at a tangency, a missed phase change by orders of magnitude.
    pub fn violations(&self, series: &Series<BlockColumn>, rtol: f64, atol: f64) -> usize {
        use BlockColumn::*;
        if let FrictionCurve::LuGre(ref l) = self.block.friction {
            return series
                .get(Bristle)
                .map_or(0, |z| self.lugre_violations(l, z, rtol, atol));
        }
        let cols = [Ydot, Y, VRel, Friction, Phase].map(|c| series.get(c));
        let [Some(v), Some(y), Some(v_rel), Some(f), Some(phase)] = cols else {
            return 0;
        };
        let t = series.col(Time);
        (0..series.len().min(t.len()))
            .filter(|&k| {
                if phase[k] == crate::contact::Phase::Stick.code() {
                    let limit = self.hold_mu(t[k]) * self.block.normal_force_n;
                    let tol =
                        10.0 * self.block.stiffness_n_m * (atol + rtol * y[k].abs()) + 1e-9 * limit;
                    f[k].abs() > limit + tol
                } else {
                    v_rel[k].abs() > 10.0 * (atol + rtol * v[k].abs()) && f[k] * v_rel[k] < 0.0
                }
            })
            .count()
    }

    /// The marker of a maximum of y in slip: ẏ falls through 0 (records only).
    pub(crate) fn turning_point() -> Event {
        Event {
            name: "y_max",
            direction: Direction::Falling,
            boundary: false,
            shape: EventShape::Affine {
                weights: vec![(STATE_V, 1.0)],
            },
        }
    }

    fn slip_direction(d: i8) -> Direction {
        if d > 0 {
            Direction::Falling
        } else {
            Direction::Rising
        }
    }
}

impl Model for FrictionOscillator {
    type Phase = Phase;
    type Column = BlockColumn;

    fn dim(&self) -> usize {
        if self.block.friction.lugre().is_some() {
            return self.lugre_dim();
        }
        if self.track_energy {
            4
        } else {
            2
        }
    }

    fn validate(&self) -> Result<(), ModelError> {
        self.block.validate()?;
        ModelError::require("y0_m", self.y0_m, true, "finite (m)")?;
        ModelError::require("ydot0_m_s", self.ydot0_m_s, true, "finite (m/s)")?;
        if let Some(l) = self.block.friction.lugre() {
            ModelError::require(
                "normal_force_n",
                self.block.normal_force_n,
                self.block.normal_force_n > 0.0,
                "> 0 N with LuGre (its bristles are scaled by N)",
            )?;
            let bound = l.g_max() / l.sigma0_1_m;
            ModelError::require(
                "z0_m",
                self.z0_m,
                self.z0_m.abs() <= bound,
                "|z0| ≤ g_max/σ₀ (m)",
            )?;
        }
        if let Contact::StickSlip { static_ratio } = self.contact {
            ModelError::require(
                "contact.static_ratio",
                static_ratio,
                static_ratio >= 1.0,
                "≥ 1",
            )?;
        }
        Ok(())
    }

    fn initial_state(&self) -> Vec<f64> {
        let mut y = vec![0.0; self.dim()];
        y[STATE_Y] = self.y0_m;
        y[STATE_V] = self.ydot0_m_s;
        if self.block.friction.lugre().is_some() {
            // LuGre's bristle state w = σ₀ z follows the block's two ([`super::lugre`]).
            y[2] = self.z0_m * self.block.friction.lugre().map_or(0.0, |l| l.sigma0_1_m);
        }
        y
    }

    fn start(&self, y: &mut [f64]) -> Start<Phase> {
        if let Some(l) = self.block.friction.lugre() {
            return self.lugre_start(l, y);
        }
        let vw = self.block.wheel.speed_m_s(0.0);
        let v_rel = vw - y[STATE_V];
        let slip = |direction| Start {
            phase: Phase::Slip { direction },
            stop: false,
        };
        if v_rel > 0.0 {
            return slip(1);
        }
        if v_rel < 0.0 {
            return slip(-1);
        }
        match self.contact {
            Contact::StopAtStick => Start {
                phase: Phase::Stick,
                stop: true,
            },
            Contact::StickSlip { .. } => {
                y[STATE_V] = vw;
                Start {
                    phase: self.phase_at_zero_v_rel(0.0, y[STATE_Y]),
                    stop: false,
                }
            }
        }
    }

    #[inline]
    fn rhs(&self, phase: Phase, t: f64, y: &[f64], dydt: &mut [f64]) {
        if let FrictionCurve::LuGre(ref l) = self.block.friction {
            return self.lugre_rhs(l, t, y, dydt);
        }
        match phase {
            Phase::Slip { direction } => {
                // The expressions of `BlockModel::rhs` (StopAtStick is bit-for-bit it).
                let mu = self.sliding_mu(t, y[STATE_V]);
                let f = mu * self.block.normal_force_n * if direction < 0 { -1.0 } else { 1.0 };
                dydt[STATE_Y] = y[STATE_V];
                let inv_m = 1.0 / self.block.mass_kg;
                dydt[STATE_V] = (f
                    - self.block.damping_ns_m * y[STATE_V]
                    - self.block.stiffness_n_m * y[STATE_Y])
                    * inv_m;
                if self.track_energy {
                    dydt[2] = f * y[STATE_V];
                    dydt[3] = self.block.damping_ns_m * y[STATE_V] * y[STATE_V];
                }
            }
            // The block is always pressed on: it never separates.
            Phase::Stick | Phase::Separated => {
                let vw = self.block.wheel.speed_m_s(t);
                dydt[STATE_Y] = vw;
                dydt[STATE_V] = 0.0;
                if self.track_energy {
                    dydt[2] = self.reaction_n(t, y[STATE_Y]) * vw;
                    dydt[3] = self.block.damping_ns_m * vw * vw;
                }
            }
        }
    }

    fn events(&self, phase: Phase) -> Vec<Event> {
        if self.block.friction.lugre().is_some() {
            return self.lugre_events(phase);
        }
        let mut ev = Vec::with_capacity(2);
        match phase {
            Phase::Slip { direction } => {
                ev.push(Event {
                    name: "v_rel_zero",
                    direction: Self::slip_direction(direction),
                    boundary: true,
                    shape: EventShape::Affine {
                        weights: vec![(STATE_V, -1.0)],
                    },
                });
                if self.mark_turning_points {
                    ev.push(Self::turning_point());
                }
            }
            Phase::Stick | Phase::Separated => {
                let k = self.block.stiffness_n_m;
                // μ_h(t) N ∓ R: affine in y, and in t between kinks unless μ_h varies.
                let shape = |w: f64| {
                    if self.hold_varies() {
                        EventShape::General
                    } else {
                        EventShape::Affine {
                            weights: vec![(STATE_Y, w)],
                        }
                    }
                };
                ev.push(Event {
                    name: "stick_limit_positive",
                    direction: Direction::Falling,
                    boundary: true,
                    shape: shape(-k),
                });
                ev.push(Event {
                    name: "stick_limit_negative",
                    direction: Direction::Falling,
                    boundary: true,
                    shape: shape(k),
                });
            }
        }
        ev
    }

    #[inline]
    fn event_value(&self, phase: Phase, index: usize, t: f64, y: &[f64]) -> f64 {
        if let FrictionCurve::LuGre(ref l) = self.block.friction {
            return self.lugre_event_value(l, phase, index, t, y);
        }
        match (phase, index) {
            (Phase::Slip { .. }, 0) => self.block.wheel.speed_m_s(t) - y[STATE_V],
            (Phase::Slip { .. }, _) => y[STATE_V],
            (Phase::Stick | Phase::Separated, 0) => {
                self.hold_mu(t) * self.block.normal_force_n - self.reaction_n(t, y[STATE_Y])
            }
            (Phase::Stick | Phase::Separated, _) => {
                self.hold_mu(t) * self.block.normal_force_n + self.reaction_n(t, y[STATE_Y])
            }
        }
    }

    fn on_event(&self, phase: Phase, index: usize, t: f64, y: &mut [f64]) -> Action<Phase> {
        if self.block.friction.lugre().is_some() {
            return self.lugre_on_event(phase, index);
        }
        match (phase, index, self.contact) {
            (Phase::Slip { .. }, 0, Contact::StopAtStick) => Action::Stop,
            (Phase::Slip { .. }, 0, Contact::StickSlip { .. }) => {
                y[STATE_V] = self.block.wheel.speed_m_s(t);
                Action::Switch(self.phase_at_zero_v_rel(t, y[STATE_Y]))
            }
            (Phase::Slip { .. }, _, _) => Action::Record,
            (Phase::Stick | Phase::Separated, i, _) => {
                y[STATE_V] = self.block.wheel.speed_m_s(t);
                Action::Switch(Phase::Slip {
                    direction: if i == 0 { 1 } else { -1 },
                })
            }
        }
    }

    fn columns(&self) -> Vec<BlockColumn> {
        use BlockColumn::*;
        if self.velocity_only {
            return vec![Ydot];
        }
        let mut c = vec![Y, Ydot, VWheel, VRel, Mu, Friction];
        if self.block.friction.lugre().is_some() {
            c.push(Bristle);
        }
        if self.track_energy {
            c.extend([WorkFriction, Dissipated]);
        }
        c
    }

    #[inline]
    fn output(&self, phase: Phase, t: f64, y: &[f64], out: &mut [f64]) {
        if self.velocity_only {
            out[0] = self.recorded_velocity_m_s(phase, t, y);
            return;
        }
        self.full_output(phase, t, y, out);
    }

    /// The wheel's stop, and with μ at the wheel speed the times it passes a measured
    /// table's speeds, where μ(v_w(t))'s second derivative jumps: restarting there keeps
    /// the forcing smooth within each segment for either integrator.
    fn kinks_s(&self) -> Vec<f64> {
        let b = &self.block;
        let mut k: Vec<f64> = b.wheel.stop_s().into_iter().collect();
        if b.speed == FrictionSpeed::Wheel {
            k.extend(b.wheel.passing_s(&b.friction.knots_m_s()));
        }
        k
    }

    /// Slip is linear where F does not depend on ẏ (μ at the wheel speed, or a flat
    /// law): m ÿ + c ẏ + k y = F(t). Stick is y' = v_w(t), ẏ held. The energy states
    /// are quadratic, so a run that tracks them is not.
    fn linear(&self, phase: Phase) -> Option<LinearPhase> {
        if self.track_energy || self.block.friction.lugre().is_some() {
            return None;
        }
        let b = &self.block;
        match phase {
            Phase::Slip { .. } if b.speed == FrictionSpeed::Wheel || b.friction.is_flat() => {
                let inv_m = 1.0 / b.mass_kg;
                Some(LinearPhase {
                    a: vec![0.0, 1.0, -b.stiffness_n_m * inv_m, -b.damping_ns_m * inv_m],
                    b: vec![0.0, inv_m],
                })
            }
            Phase::Slip { .. } => None,
            Phase::Stick | Phase::Separated => Some(LinearPhase {
                a: vec![0.0; 4],
                b: vec![1.0, 0.0],
            }),
        }
    }

    fn jacobian(&self, _phase: Phase, t: f64, y: &[f64], jac: &mut [f64]) -> bool {
        match self.block.friction {
            FrictionCurve::LuGre(ref l) => {
                self.lugre_jacobian(l, t, y, jac);
                true
            }
            _ => false,
        }
    }

    fn time_derivative(&self, _phase: Phase, t: f64, y: &[f64], dfdt: &mut [f64]) -> bool {
        match self.block.friction {
            FrictionCurve::LuGre(ref l) => {
                self.lugre_time_derivative(l, t, y, dfdt);
                true
            }
            _ => false,
        }
    }

    fn stiff(&self) -> bool {
        self.declares_stiff()
    }

    /// Slip: u = F = d μ(v_w) N, du/dt = d N μ'(v_w) dv_w/dt. Stick: u = v_w.
    fn forcing(&self, phase: Phase, t_s: f64) -> (f64, f64) {
        let w = &self.block.wheel;
        match phase {
            Phase::Slip { direction } => {
                let d = if direction < 0 { -1.0 } else { 1.0 };
                let n = self.block.normal_force_n;
                if self.block.friction.is_flat() {
                    return (d * n * self.block.friction.mu(0.0), 0.0);
                }
                let vw = w.speed_m_s(t_s);
                let f = &self.block.friction;
                (d * n * f.mu(vw), d * n * f.dmu_dv(vw) * w.accel_m_s2(t_s))
            }
            Phase::Stick | Phase::Separated => (w.speed_m_s(t_s), w.accel_m_s2(t_s)),
        }
    }
}

#[cfg(test)]
#[path = "oscillator_tests.rs"]
mod tests;
