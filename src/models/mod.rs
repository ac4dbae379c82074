//! Models with a discrete phase and events, and one driver that integrates them.
//!
//! A model is a piecewise-smooth ODE in the sense of Leine's switch model [3]: in each
//! discrete phase p it has a smooth vector field, and the transitions between phases
//! are the zeros of event functions, located on the solver's dense output:
//!
//! ```text
//! y' = f_p(t, y)                     (right-hand side of phase p, y ∈ ℝⁿ)
//! g_{p,i}(t, y) = 0                  (event i of phase p)
//!   fires when s·g goes from > 0 to ≤ 0, s = +1 (falling), −1 (rising),
//!   or s = sgn g at arming (either)                                  [1, 2]
//!   action: switch to phase q (restart the ODE at the event), stop, or record only
//! out(t, y, p) = named columns with units
//! ```
//! This is the shape of SciPy's `solve_ivp` events (`direction`, `terminal`) [1] and of
//! CVODE's root finding (`CVodeRootInit`, the caller restarts with a new right-hand
//! side) [2]. The model also names the times where f_p has a known kink (the wheel
//! stopping), so that no step straddles one.
//!
//! [`driver::simulate`] integrates a [`Model`] across its events;
//! [`friction_oscillator`] is the stick–slip oscillator of the brake block on it.
//!
//! References:
//! 1. SciPy, `scipy.integrate.solve_ivp`, parameter `events` (v1.15 documentation).
//! 2. A. C. Hindmarsh et al., "SUNDIALS: Suite of nonlinear and differential/algebraic
//!    equation solvers", ACM TOMS 31 (2005) 363–396; CVODE user guide, §"Rootfinding".
//! 3. R. I. Leine, D. H. van Campen, A. de Kraker, L. van den Steen, "Stick-slip
//!    vibrations induced by alternate friction models", Nonlinear Dynamics 16 (1998)
//!    41–54 (the switch model, §3).

pub mod coupled_block;
pub mod driver;
pub mod friction_oscillator;
mod locate;

pub use driver::{simulate, EventRecord, PhaseInterval, Run};

/// How the scenario's contact treats v_rel = 0 (the `contact` key).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ContactMode {
    /// Stick while the contact can carry the force, slip again when it cannot.
    StickSlip,
    /// The paper's model: the run ends at the first v_rel = 0.
    StopAtStick,
}

crate::choice_enum!(ContactMode, [StickSlip => "stick-slip": "stick and slip", StopAtStick => "stop-at-stick": "stop at the first stick"]);

/// Which model the scenario studies (the `model` key).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ModelKind {
    /// The paper's block, Eq. (8), with stick and slip.
    Block,
    /// Hoffmann et al.'s two-degree-of-freedom mode-coupling model (the block's run is
    /// kept for the chain; the mode-coupling analysis and its time response are added).
    ModeCoupling,
}

crate::choice_enum!(ModelKind, [Block => "block": "the paper's block", ModeCoupling => "mode-coupling": "mode coupling (2 DOF)"]);

/// How the wheel tread moves (the `wheel_motion` key).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum WheelMode {
    /// v_w = max(v₀ − a t, 0): the braking.
    Braking,
    /// v_w = v₀ for the whole record: the classic mass on a moving belt.
    Constant,
}

crate::choice_enum!(WheelMode, [Braking => "braking": "braking wheel", Constant => "constant": "constant speed (belt)"]);
pub use coupled_block::CoupledBlock;
pub use friction_oscillator::{Contact, FrictionCurve, FrictionOscillator, WheelMotion};

/// The discrete state of a contact.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "kebab-case", tag = "phase")]
pub enum Phase {
    /// Sliding; `direction` = sgn(v_rel) = ±1 (+1: the surface is faster than the body).
    Slip {
        /// +1 or −1.
        direction: i8,
    },
    /// Sticking: the body moves with the surface.
    Stick,
    /// Out of contact: no normal force, no friction.
    Separated,
}

impl Phase {
    /// Value of the `phase` column [-]: 0 slip, 1 stick, 2 separated.
    pub fn code(self) -> f64 {
        match self {
            Phase::Slip { .. } => 0.0,
            Phase::Stick => 1.0,
            Phase::Separated => 2.0,
        }
    }

    /// The sign of a slip direction as a float (+1.0 or −1.0); 0.0 for stick or
    /// separation.
    pub fn sign(self) -> f64 {
        match self {
            Phase::Slip { direction } if direction < 0 => -1.0,
            Phase::Slip { .. } => 1.0,
            Phase::Stick | Phase::Separated => 0.0,
        }
    }
}

/// Which zero crossings of g fire an event.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Direction {
    /// g goes from > 0 to ≤ 0.
    Falling,
    /// g goes from < 0 to ≥ 0.
    Rising,
    /// Either way (the sign is taken when the event arms).
    Either,
}

/// What the driver may assume about g inside one smooth segment (between kinks).
#[derive(Clone, Debug, PartialEq)]
pub enum EventShape {
    /// g(t, y) = a(t) + Σ wᵢ yᵢ with a(t) affine in t between kinks. On a step the
    /// dense output of each yᵢ is a quartic in θ, so g's departure from its chord and
    /// its second derivative are bounded by the solver's chord-deviation bounds: the
    /// driver can prove a step free of zeros, and does not miss a double root.
    Affine {
        /// (component i, weight wᵢ [units of g per unit of yᵢ]).
        weights: Vec<(usize, f64)>,
    },
    /// Anything else: probed at 16 points per step, then bisected (a pair of zeros
    /// closer than h/16 can be missed).
    General,
}

/// An event function of a phase.
#[derive(Clone, Debug, PartialEq)]
pub struct Event {
    /// Name (reported in [`EventRecord`]).
    pub name: &'static str,
    /// Which crossings fire.
    pub direction: Direction,
    /// The event bounds its phase: the phase holds only where s·g ≥ 0 (s from the
    /// direction), so the driver's net checks that side on every step. False for a
    /// marker that only records (a turning point).
    pub boundary: bool,
    /// Structure of g used to bound it between probes.
    pub shape: EventShape,
}

/// What happens at an event. The model decides at the event, so it can check which
/// phase is consistent there (Leine's transition conditions [3]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Action {
    /// Restart the ODE at the event in this phase (may equal the current one).
    Switch(Phase),
    /// End the run at the event.
    Stop,
    /// Record the event and go on (SciPy's non-terminal event).
    Record,
}

/// How a run starts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Start {
    /// Initial phase.
    pub phase: Phase,
    /// End the run at the start (one sample at t = 0).
    pub stop: bool,
}

/// One output column.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct Column {
    /// CSV header, with the unit as suffix (e.g. `ydot_m_s`).
    pub name: String,
    /// Unit (e.g. `m/s`; `-` for none).
    pub unit: String,
    /// Label for plots (e.g. `block velocity ẏ`).
    pub label: String,
}

impl Column {
    /// A column from its name, unit and label.
    pub fn new(name: &str, unit: &str, label: &str) -> Self {
        Column {
            name: name.to_owned(),
            unit: unit.to_owned(),
            label: label.to_owned(),
        }
    }
}

/// Uniformly sampled series: named columns of equal length.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Series {
    /// Column descriptions, in CSV order.
    pub columns: Vec<Column>,
    /// `data[j][k]` = column j at sample k.
    pub data: Vec<Vec<f64>>,
}

impl Series {
    /// An empty series with these columns and room for `n` samples.
    pub fn with_columns(columns: Vec<Column>, n: usize) -> Self {
        let data = columns.iter().map(|_| Vec::with_capacity(n)).collect();
        Series { columns, data }
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.data.first().map_or(0, Vec::len)
    }

    /// No samples.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Index of the column named `name`.
    pub fn index(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c.name == name)
    }

    /// Column `name`, or an empty slice if the series has no such column.
    pub fn col(&self, name: &str) -> &[f64] {
        self.get(name).unwrap_or(&[])
    }

    /// The column named `name`.
    pub fn get(&self, name: &str) -> Option<&[f64]> {
        self.index(name).map(|j| self.data[j].as_slice())
    }

    /// Appends one sample (one value per column, in order).
    pub fn push_row(&mut self, row: &[f64]) {
        for (col, &v) in self.data.iter_mut().zip(row) {
            col.push(v);
        }
    }

    /// CSV with a header of the column names; the first column as `{}`, the others as
    /// `{:e}` (both shortest round-trip representations).
    pub fn to_csv(&self) -> String {
        use std::fmt::Write;
        let n = self.len();
        let mut out = String::with_capacity(n * 16 * self.columns.len().max(1) + 64);
        let header: Vec<&str> = self.columns.iter().map(|c| c.name.as_str()).collect();
        out.push_str(&header.join(","));
        out.push('\n');
        for k in 0..n {
            for (j, col) in self.data.iter().enumerate() {
                let _ = if j == 0 {
                    write!(out, "{}", col[k])
                } else {
                    write!(out, ",{:e}", col[k])
                };
            }
            out.push('\n');
        }
        out
    }
}

pub use crate::error::ModelError;

/// A piecewise-smooth model with phases and events (see the module doc).
///
/// The driver calls [`Model::on_event`] at each located zero; the phase it returns must
/// be consistent at (t, y): the driver disarms every event of the new phase whose g is
/// already at (or past) zero at the restart, so it cannot fire again at once, and arms
/// it only once g has left zero by more than the solver's noise.
pub trait Model {
    /// Dimension n of the state.
    fn dim(&self) -> usize;
    /// Checks the parameters.
    fn validate(&self) -> Result<(), ModelError> {
        Ok(())
    }
    /// State at t = 0.
    fn initial_state(&self) -> Vec<f64>;
    /// Phase at t = 0, from the initial state (which it may project onto the phase's
    /// constraint, e.g. ẏ = v_w when sticking).
    fn start(&self, y: &mut [f64]) -> Start;
    /// Writes f_p(t, y) into `dydt`.
    fn rhs(&self, phase: Phase, t_s: f64, y: &[f64], dydt: &mut [f64]);
    /// Event functions active in `phase`.
    fn events(&self, phase: Phase) -> Vec<Event>;
    /// g_i(t, y) of event `index` of `phase`.
    fn event_value(&self, phase: Phase, index: usize, t_s: f64, y: &[f64]) -> f64;
    /// What event `index` of `phase`, located at `t_s` with state `y`, does. May
    /// project `y` onto the new phase's constraint (ignored for [`Action::Record`]).
    fn on_event(&self, phase: Phase, index: usize, t_s: f64, y: &mut [f64]) -> Action;
    /// Output columns (the driver adds `t_s` before and `phase` after them).
    fn columns(&self) -> Vec<Column>;
    /// Writes the output columns at (t, y, phase) into `out`.
    fn output(&self, phase: Phase, t_s: f64, y: &[f64], out: &mut [f64]);
    /// Times [s] where some f_p or g has a kink; the driver restarts the ODE there.
    fn kinks_s(&self) -> Vec<f64> {
        Vec::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn series_looks_columns_up_by_name_and_writes_a_csv_header() {
        let mut s = Series::with_columns(
            vec![
                Column::new("t_s", "s", "time t"),
                Column::new("y_m", "m", "displacement y"),
            ],
            2,
        );
        s.push_row(&[0.0, 1.5e-3]);
        s.push_row(&[0.5, -2.0]);
        assert_eq!(s.len(), 2);
        assert_eq!(s.get("y_m"), Some(&[1.5e-3, -2.0][..]));
        assert_eq!(s.get("v_m_s"), None);
        assert_eq!(s.to_csv(), "t_s,y_m\n0,1.5e-3\n0.5,-2e0\n");
    }

    #[test]
    fn phase_codes_and_signs() {
        assert_eq!(Phase::Stick.code(), 1.0);
        assert_eq!(Phase::Slip { direction: -1 }.code(), 0.0);
        assert_eq!(Phase::Slip { direction: -1 }.sign(), -1.0);
        assert_eq!(Phase::Slip { direction: 1 }.sign(), 1.0);
    }
}
