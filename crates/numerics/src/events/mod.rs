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
//! [`simulate`] integrates a [`Model`] across its events. The model chooses its own
//! phase type (the brake block's is slip, stick or separated) and its own record
//! columns ([`crate::series::Columns`]); the driver knows neither.
//!
//! References:
//! 1. SciPy, `scipy.integrate.solve_ivp`, parameter `events` (v1.15 documentation).
//! 2. A. C. Hindmarsh et al., "SUNDIALS: Suite of nonlinear and differential/algebraic
//!    equation solvers", ACM TOMS 31 (2005) 363–396; CVODE user guide, §"Rootfinding".
//! 3. R. I. Leine, D. H. van Campen, A. de Kraker, L. van den Steen, "Stick-slip
//!    vibrations induced by alternate friction models", Nonlinear Dynamics 16 (1998)
//!    41–54 (the switch model, §3).

mod driver;
mod locate;
mod search;
mod sink;
mod system;

pub use driver::{EventRecord, PhaseInterval, Run};

use crate::error::{ModelError, OdeError};
pub use crate::ode::exact::LinearPhase;
use crate::ode::{LinearStep, Method, Options};
use crate::series::{Columns, Series};

/// A model's discrete state as its record's phase column writes it.
pub trait PhaseCode: Copy + Eq + std::fmt::Debug {
    /// The value of the phase column for this phase.
    fn code(self) -> f64;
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
pub enum Action<P> {
    /// Restart the ODE at the event in this phase (may equal the current one).
    Switch(P),
    /// End the run at the event.
    Stop,
    /// Record the event and go on (SciPy's non-terminal event).
    Record,
}

/// How a run starts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Start<P> {
    /// Initial phase.
    pub phase: P,
    /// End the run at the start (one sample at t = 0).
    pub stop: bool,
}

/// A piecewise-smooth model with phases and events (see the module doc).
///
/// The driver calls [`Model::on_event`] at each located zero; the phase it returns must
/// be consistent at (t, y): the driver disarms every event of the new phase whose g is
/// already at (or past) zero at the restart, so it cannot fire again at once, and arms
/// it only once g has left zero by more than the solver's noise.
pub trait Model {
    /// The model's discrete states (its phases).
    type Phase: PhaseCode;
    /// The columns of its record.
    type Column: Columns;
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
    fn start(&self, y: &mut [f64]) -> Start<Self::Phase>;
    /// Writes f_p(t, y) into `dydt`.
    fn rhs(&self, phase: Self::Phase, t_s: f64, y: &[f64], dydt: &mut [f64]);
    /// Event functions active in `phase`.
    fn events(&self, phase: Self::Phase) -> Vec<Event>;
    /// g_i(t, y) of event `index` of `phase`.
    fn event_value(&self, phase: Self::Phase, index: usize, t_s: f64, y: &[f64]) -> f64;
    /// What event `index` of `phase`, located at `t_s` with state `y`, does. May
    /// project `y` onto the new phase's constraint (ignored for [`Action::Record`]).
    fn on_event(
        &self,
        phase: Self::Phase,
        index: usize,
        t_s: f64,
        y: &mut [f64],
    ) -> Action<Self::Phase>;
    /// Output columns, in order (the driver adds [`Columns::TIME`] before and
    /// [`Columns::PHASE`] after them).
    fn columns(&self) -> Vec<Self::Column>;
    /// Writes the output columns at (t, y, phase) into `out`.
    fn output(&self, phase: Self::Phase, t_s: f64, y: &[f64], out: &mut [f64]);
    /// Times [s] where some f_p or g has a kink; the driver restarts the ODE there.
    fn kinks_s(&self) -> Vec<f64> {
        Vec::new()
    }
    /// The equations of `phase` where they are linear with constant coefficients,
    /// y' = A y + b u(t) with u smooth between kinks: the driver then takes exact steps
    /// ([`crate::ode::exact`]) as `Options::linear` says. `rhs` must
    /// equal A y + b u(t) ([`Model::forcing`]) for every state of the phase.
    fn linear(&self, _phase: Self::Phase) -> Option<LinearPhase> {
        None
    }
    /// Writes ∂f_p/∂y(t, y) into `jac` (n × n, row-major) and returns true where the
    /// model has it in closed form; false (the default) lets RODAS4 take it by
    /// differences.
    fn jacobian(&self, _phase: Self::Phase, _t_s: f64, _y: &[f64], _jac: &mut [f64]) -> bool {
        false
    }
    /// Writes ∂f_p/∂t(t, y) into `dfdt` and returns true where the model has it in
    /// closed form; false (the default) lets RODAS4 take it by a central difference.
    fn time_derivative(
        &self,
        _phase: Self::Phase,
        _t_s: f64,
        _y: &[f64],
        _dfdt: &mut [f64],
    ) -> bool {
        false
    }
    /// The model declares itself stiff: its fastest rate is far above the one its
    /// accuracy needs, so that DOPRI5 would be held by its stability limit throughout.
    /// Under the automatic choice the driver then takes RODAS4 from the start.
    fn stiff(&self) -> bool {
        false
    }
    /// (u(t), du/dt) of a phase that [`Model::linear`] declares linear.
    fn forcing(&self, _phase: Self::Phase, _t_s: f64) -> (f64, f64) {
        (0.0, 0.0)
    }
}

/// Integrates `model` over [0, `duration_s`), sampled at `sample_rate_hz` [Hz], across
/// its events (the driver: [`driver`]'s module doc). `opts.max_steps` bounds the steps
/// of the whole run.
///
/// Where the choice is automatic (`opts.linear` = [`LinearStep::Auto`] and
/// `opts.method` = [`Method::Dopri5`]) and DOPRI5 uses its budget while Hairer's test
/// finds it held by its stability limit ([`OdeError::Stiff`]), the run is done again
/// with RODAS4, whose step only the accuracy limits, with a budget of its own; the
/// record says where DOPRI5 stopped ([`Run::stiff_switch_s`]) and its counters are
/// RODAS4's. Every run DOPRI5 finishes is DOPRI5's, so nothing changes where it copes.
/// A model that declares itself stiff ([`Model::stiff`]) is given to RODAS4 at once
/// under the automatic choice ([`Run::method`] says which integrator ran).
///
/// Likewise, where the automatic choice took exact steps and they used the budget in
/// sub-steps ([`OdeError::StepBudget`] with `exact_substeps` > 0: a block whose own
/// frequency is far above the sample rate, restarted by many short slips, each output
/// interval of which needs many sub-steps to follow its ring), the run is done again
/// with DOPRI5 in every phase, the exact step's premise (that it is the cheaper) having
/// failed; the record says where ([`Run::exact_switch_s`]).
pub fn simulate<M: Model + ?Sized>(
    model: &M,
    duration_s: f64,
    sample_rate_hz: f64,
    opts: &Options,
) -> Result<Run<M::Phase, M::Column>, ModelError> {
    auto_choice(model, opts, &mut |o: &Options| {
        let (columns, rows, n_out) = driver::shape(model, duration_s, sample_rate_hz)?;
        let mut sink = sink::Sink::new(model, Series::with_columns(columns, rows), n_out);
        driver::simulate_with(model, duration_s, sample_rate_hz, o, rows, &mut sink)
    })
}

/// A reduction of a run's samples, taken as the driver makes them instead of being
/// written into the run's record ([`simulate_into`]): a reading that needs one number
/// of a record skips writing the record and reading it back.
pub trait Record<M: Model + ?Sized> {
    /// Forgets every sample taken: called before each attempt of the run, as the
    /// automatic choice may do a run again with another integrator.
    fn restart(&mut self);
    /// The sample at `t_s` [s] (the times and the states of [`simulate`]'s record, bit
    /// for bit) of the state `y` [state units] in `phase`.
    fn sample(&mut self, phase: M::Phase, t_s: f64, y: &[f64]);
}

/// [`simulate`] with the samples handed to `record` in time order rather than written:
/// the run's `series` has the model's columns and no rows.
pub fn simulate_into<M: Model + ?Sized, R: Record<M>>(
    model: &M,
    duration_s: f64,
    sample_rate_hz: f64,
    opts: &Options,
    record: &mut R,
) -> Result<Run<M::Phase, M::Column>, ModelError> {
    auto_choice(model, opts, &mut |o: &Options| {
        record.restart();
        let (columns, rows, _) = driver::shape(model, duration_s, sample_rate_hz)?;
        let mut sink = sink::Forward {
            record: &mut *record,
            columns,
        };
        driver::simulate_with(model, duration_s, sample_rate_hz, o, rows, &mut sink)
    })
}

/// One run of the driver at the options given.
type Attempt<'a, P, C> = dyn FnMut(&Options) -> Result<Run<P, C>, ModelError> + 'a;

/// The driver's `attempt` at `opts` under [`simulate`]'s automatic choice.
fn auto_choice<M: Model + ?Sized>(
    model: &M,
    opts: &Options,
    attempt: &mut Attempt<'_, M::Phase, M::Column>,
) -> Result<Run<M::Phase, M::Column>, ModelError> {
    let auto = opts.linear == LinearStep::Auto && opts.method == Method::Dopri5;
    if auto && model.stiff() {
        let stiff = Options {
            method: Method::Rodas4,
            ..*opts
        };
        return attempt(&stiff);
    }
    match or_rodas4(opts, auto, attempt) {
        Err(ModelError::Ode(OdeError::StepBudget {
            exact_substeps,
            t_s,
            ..
        })) if auto && exact_substeps > 0 => {
            let dopri5 = Options {
                linear: LinearStep::Dopri5,
                ..*opts
            };
            let mut run = or_rodas4(&dopri5, true, attempt)?;
            run.exact_switch_s = Some(t_s);
            Ok(run)
        }
        r => r,
    }
}

/// The driver's `attempt` at `opts`, done again with RODAS4 where `stiff_redo` allows
/// it and DOPRI5 used its budget held by its stability limit.
fn or_rodas4<P, C: Columns>(
    opts: &Options,
    stiff_redo: bool,
    attempt: &mut Attempt<'_, P, C>,
) -> Result<Run<P, C>, ModelError> {
    match attempt(opts) {
        Err(ModelError::Ode(OdeError::Stiff { t_s, .. })) if stiff_redo => {
            let stiff = Options {
                method: Method::Rodas4,
                ..*opts
            };
            let mut run = attempt(&stiff)?;
            run.stiff_switch_s = Some(t_s);
            Ok(run)
        }
        r => r,
    }
}
