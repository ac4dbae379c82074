//! The driver: integrates a [`Model`] across its events and resamples it uniformly.
//!
//! ```text
//! segments  [0, κ₁], [κ₁, κ₂], …, [κ_m, T)      κ = the model's kinks in (0, T)
//! in each, DOPRI5 [1] on y' = f_p(t, y); after every accepted step [t₀, t₀+h]:
//!   for each event i of phase p, h_i(t) = s_i · g_i(t, y_dense(t)):
//!     armed:    prove the step free of zeros, or probe, guard and bracket  (locate.rs)
//!     disarmed: scan 64 probes; arm where h > ν, or fire where h < −ν first
//!   the earliest zero fires: Switch(q) → restart at t_e in phase q with a fresh
//!   initial step, Stop → end the run, Record → note it and go on
//!   none: the net — every boundary event must have h ≥ −ν at the step's end (and,
//!   for a general g, at every sample in it); a failure is located, fired and counted
//!   in `Run::events_recovered`
//! samples t_k = k / f_s, k = 0 … ⌊T f_s⌋ − 1, taken on the dense output of the
//! phase that holds at t_k (a sample at an event time belongs to the old phase)
//! ```
//! Chatter: an event is *armed* only once s·g exceeds the noise level
//! ν = Σ |w_j| (atol + rtol |y_j|) of its g; after a switch every event of the new
//! phase starts disarmed, so one that is at zero at the restart time cannot fire
//! there. A disarmed event is scanned at 64 points of its step: a state that visits
//! the phase's side and leaves it between two quarter probes (a reverse slip shorter
//! than a quarter of the first step) fires as it should. The model's `on_event`
//! returns a phase consistent at the event (Leine's transition conditions [3]). The
//! step budget `Options::max_steps` is global over all restarts.
//!
//! With a model whose events never fire before a stop, the driver takes exactly the
//! steps of `block::simulate` and samples the same values (the friction oscillator's
//! `Contact::StopAtStick` relies on it): the zero-free test, the quarter probes and
//! the bracketing are those of `block.rs`, the guard only adds probes.
//!
//! References:
//! 1. E. Hairer, S. P. Nørsett, G. Wanner, *Solving Ordinary Differential Equations I*,
//!    2nd ed., Springer 1993, §II.4–II.6 (DOPRI5, dense output).
//! 2. L. F. Shampine, I. Gladwell, R. W. Brankin, "Reliable solution of special event
//!    location problems for ODEs", ACM TOMS 17 (1991) 11–25 (locate on the interpolant,
//!    guard against pairs of roots inside a step).
//! 3. R. I. Leine, D. H. van Campen, A. de Kraker, L. van den Steen, Nonlinear
//!    Dynamics 16 (1998) 41–54 (switch model).

use super::search::{left_of_kink, Arm, StepContext};
use super::sink::{Cursor, Take};
use super::system::PhaseSystem;
use super::{Action, Model};
use crate::error::{ModelError, OdeError};
use crate::ode::exact::ExactStepper;
use crate::ode::{self, Control, DenseStep, LinearStep, Method, Options, Stats};
use crate::series::{Columns, Series};

/// A maximal time interval spent in one phase.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct PhaseInterval<P> {
    /// The phase.
    pub kind: P,
    /// Start [s].
    pub start_s: f64,
    /// End [s].
    pub end_s: f64,
}

impl<P> PhaseInterval<P> {
    /// Length [s].
    pub fn duration_s(&self) -> f64 {
        self.end_s - self.start_s
    }
}

/// An event that fired.
#[derive(Clone, Debug, PartialEq)]
pub struct EventRecord<P> {
    /// Located time [s] (the upper end of the final bracket, where s·g ≤ 0).
    pub t_s: f64,
    /// Width of the final bracket [s] (one ulp, or 0 where g was at zero).
    pub bracket_s: f64,
    /// Event name.
    pub name: &'static str,
    /// g at `t_s` on the dense output [units of g].
    pub g: f64,
    /// Phase before.
    pub from: P,
    /// Phase after (= `from` for a recorded or stopping event).
    pub to: P,
    /// State at `t_s` on the dense output, before the model's projection [state units].
    pub state: Vec<f64>,
}

/// A run of the driver.
#[derive(Clone, Debug, PartialEq)]
pub struct Run<P, C: Columns> {
    /// Uniform samples on [0, end): the time, the model's columns, the phase code.
    pub series: Series<C>,
    /// Phases in time order (consecutive intervals differ in phase).
    pub phases: Vec<PhaseInterval<P>>,
    /// Events in time order (switches, stops and records).
    pub events: Vec<EventRecord<P>>,
    /// Solver work summed over all restarts.
    pub stats: Stats,
    /// End of the record [s]: the duration, or the stop time.
    pub end_time_s: f64,
    /// A stop event (or the start) ended the run.
    pub stopped: bool,
    /// Events the search missed and the phase-invariant net caught: a boundary event
    /// whose g was found on the fired side at a step's end (or, for a general g, at a
    /// sample), then located on the dense output and fired. Zero on every model of
    /// this crate; anything else is a bug in a model's event shape.
    pub events_recovered: u32,
    /// Where DOPRI5, held by its stability limit, had used the step budget [s], if it
    /// did and the run was redone with RODAS4 ([`super::simulate`]).
    pub stiff_switch_s: Option<f64>,
    /// Where the exact step, taken by the automatic choice, had used the step budget
    /// in sub-steps [s], if it did and the run was redone with DOPRI5
    /// ([`super::simulate`]).
    pub exact_switch_s: Option<f64>,
    /// The integrator of the phases not taken by exact steps.
    pub method: Method,
}

/// What the driver keeps of a phase it has been in: the model's events of that phase,
/// and the index of its exact stepper where the model declares the phase linear.
struct PhaseSet<P> {
    phase: P,
    events: Vec<super::Event>,
    stepper: Option<usize>,
}

/// The index of `phase`'s set in `sets`, asked of the model the first time (its exact
/// stepper, where `exact` allows one, shared with any phase of the same linear
/// equations).
fn phase_set<M: Model + ?Sized>(
    model: &M,
    sets: &mut Vec<PhaseSet<M::Phase>>,
    steppers: &mut Vec<ExactStepper>,
    phase: M::Phase,
    exact: bool,
) -> usize {
    if let Some(i) = sets.iter().position(|s| s.phase == phase) {
        return i;
    }
    let stepper = exact
        .then(|| model.linear(phase))
        .flatten()
        .filter(|l| ExactStepper::takes(l.dim()))
        .map(
            |lin| match steppers.iter().position(|s| *s.phase() == lin) {
                Some(i) => i,
                None => {
                    steppers.push(ExactStepper::new(lin));
                    steppers.len() - 1
                }
            },
        );
    sets.push(PhaseSet {
        phase,
        events: model.events(phase),
        stepper,
    });
    sets.len() - 1
}

/// What the observer found in a step.
enum Found<P> {
    Switch { t: f64, y: Vec<f64>, to: P },
    Stop { t: f64 },
}

/// The record's columns (time, the model's, the phase code), its number of rows and
/// the model's number of columns, for a run of `duration_s` [s] sampled at
/// `sample_rate_hz` [Hz]; an error naming the field where either is out of range.
pub(super) fn shape<M: Model + ?Sized>(
    model: &M,
    duration_s: f64,
    sample_rate_hz: f64,
) -> Result<(Vec<M::Column>, usize, usize), ModelError> {
    if !(duration_s > 0.0 && duration_s.is_finite()) {
        return Err(ModelError::OutOfRange {
            field: "duration_s",
            value: duration_s,
            range: "finite and > 0 s",
        });
    }
    if !(sample_rate_hz > 0.0 && sample_rate_hz.is_finite()) {
        return Err(ModelError::OutOfRange {
            field: "sample_rate_hz",
            value: sample_rate_hz,
            range: "finite and > 0 Hz",
        });
    }
    let n_total = (duration_s * sample_rate_hz + 1e-9).floor().max(1.0) as usize;
    let mut columns = vec![M::Column::TIME];
    columns.extend(model.columns());
    let n_out = columns.len() - 1;
    columns.push(M::Column::PHASE);
    Ok((columns, n_total, n_out))
}

/// Integrates `model` over [0, `duration_s`), sampled at `sample_rate_hz` [Hz], across
/// its events, with `opts.method` where it takes no exact step. `opts.max_steps` bounds
/// the steps of the whole run. The `n_total` samples go to `sink`, both made from the
/// record's [`shape`] (called first: it checks the duration and the rate).
pub(super) fn simulate_with<M: Model + ?Sized>(
    model: &M,
    duration_s: f64,
    sample_rate_hz: f64,
    opts: &Options,
    n_total: usize,
    sink: &mut dyn Take<M>,
) -> Result<Run<M::Phase, M::Column>, ModelError> {
    model.validate()?;
    let n = model.dim();
    let mut y = model.initial_state();
    if y.len() != n {
        return Err(ModelError::StateLength {
            dim: n,
            got: y.len(),
        });
    }

    let mut cursor = Cursor {
        next: 0,
        next_t: 0.0,
        n_total,
        sample_rate_hz,
    };

    let start = model.start(&mut y);
    let mut phase = start.phase;
    let mut phases = Vec::new();
    let mut events_out: Vec<EventRecord<M::Phase>> = Vec::new();
    let mut stats = Stats::default();
    if start.stop {
        sink.push(phase, 0.0, &y);
        phases.push(PhaseInterval {
            kind: phase,
            start_s: 0.0,
            end_s: 0.0,
        });
        return Ok(Run {
            series: sink.finish(),
            phases,
            events: events_out,
            stats,
            end_time_s: 0.0,
            stopped: true,
            events_recovered: 0,
            stiff_switch_s: None,
            exact_switch_s: None,
            method: opts.method,
        });
    }

    let mut bounds = vec![0.0];
    let mut kinks: Vec<f64> = model
        .kinks_s()
        .into_iter()
        .filter(|&k| k > 0.0 && k < duration_s)
        .collect();
    kinks.sort_by(f64::total_cmp);
    kinks.dedup();
    bounds.extend(kinks);
    bounds.push(duration_s);

    let mut phase_start = 0.0;
    // Each phase's events, and its exact stepper, are asked of the model once a run:
    // a stick–slip record changes phase hundreds of times.
    let mut phase_sets: Vec<PhaseSet<M::Phase>> = Vec::new();
    let mut steppers: Vec<ExactStepper> = Vec::new();
    let exact = opts.linear != LinearStep::Dopri5;
    let mut cur = phase_set(model, &mut phase_sets, &mut steppers, phase, exact);
    let mut arms: Vec<Arm> = vec![None; phase_sets[cur].events.len()];
    let mut ends: Vec<(f64, f64)> = vec![(f64::NAN, 0.0); arms.len()];
    let mut buf = vec![0.0; n];
    let scratch = std::cell::RefCell::new(vec![0.0; n]);
    let mut t = 0.0;
    let mut seg = 0usize;
    let mut stopped_at: Option<f64> = None;
    let mut recovered = 0u32;
    let mut handed_off = false;

    while seg + 1 < bounds.len() {
        let t1 = bounds[seg + 1];
        if t1 - t <= 1e-12 * t1.max(1.0) {
            seg += 1;
            t = t1;
            continue;
        }
        let used = stats.accepted + stats.rejected + stats.exact_substeps;
        if used >= opts.max_steps {
            return Err(OdeError::StepBudget {
                max_steps: opts.max_steps,
                exact_substeps: stats.exact_substeps,
                t_s: t,
                t_end_s: duration_s,
            }
            .into());
        }
        let budget = Options {
            max_steps: opts.max_steps - used,
            ..*opts
        };
        let sys = PhaseSystem { model, phase };
        let t_part_until = if seg + 2 < bounds.len() {
            left_of_kink(t1)
        } else {
            f64::INFINITY
        };
        let events = &phase_sets[cur].events;
        let mut found: Option<Found<M::Phase>> = None;
        let mut observe = |step: &DenseStep<'_>| {
            let mut t_from = step.t0;
            let end = loop {
                let ctx = StepContext {
                    model,
                    phase,
                    events,
                    step,
                    opts,
                    scratch: &scratch,
                    t_part_until,
                };
                // The earliest zero over the events of this phase; else the net (which
                // a step the fast test cleared for every event passes).
                let (zero, clear) = ctx.earliest_zero(&mut arms, &mut ends, t_from, &mut buf);
                let zero = zero.or_else(|| {
                    if clear {
                        return None;
                    }
                    let missed = ctx.missed_boundary(&arms, t_from, &mut buf, sample_rate_hz);
                    if missed.is_some() {
                        recovered += 1;
                    }
                    missed
                });
                let Some((i, (te, bracket))) = zero else {
                    break step.t1();
                };
                step.eval(te, &mut buf);
                let g_at = model.event_value(phase, i, ctx.t_part(te), &buf);
                let state = buf.clone();
                let mut y_new = buf.clone();
                let action = model.on_event(phase, i, ctx.t_part(te), &mut y_new);
                let to = match action {
                    Action::Switch(q) => q,
                    _ => phase,
                };
                events_out.push(EventRecord {
                    t_s: te,
                    bracket_s: bracket,
                    name: events[i].name,
                    g: g_at,
                    from: phase,
                    to,
                    state,
                });
                match action {
                    Action::Record => {
                        arms[i] = None;
                        ends[i] = (f64::NAN, 0.0);
                        t_from = te;
                    }
                    Action::Switch(q) => {
                        found = Some(Found::Switch {
                            t: te,
                            y: y_new,
                            to: q,
                        });
                        break te;
                    }
                    Action::Stop => {
                        found = Some(Found::Stop { t: te });
                        break te;
                    }
                }
            };
            sink.step(step, phase, &mut cursor, end, &mut buf);
            if found.is_some() {
                Control::Stop
            } else {
                Control::Continue
            }
        };
        // The phase's exact step where the model declares it linear (and DOPRI5 has
        // not been handed the rest of this segment); DOPRI5 otherwise.
        let linear = match opts.linear {
            LinearStep::Dopri5 => None,
            _ if handed_off => None,
            _ => phase_sets[cur].stepper,
        };
        let stepper = linear.filter(|&i| {
            opts.linear == LinearStep::Exact || steppers[i].pays(opts, sample_rate_hz)
        });
        let outcome = match stepper {
            Some(i) => {
                let forcing = |tt: f64| model.forcing(phase, tt);
                steppers[i].integrate(forcing, t, &y, t1, sample_rate_hz, &budget, &mut observe)
            }
            None if opts.method == Method::Rodas4 => {
                ode::rosenbrock::integrate(&sys, t, &y, t1, &budget, &mut observe)
            }
            None => ode::integrate(&sys, t, &y, t1, &budget, &mut observe),
        };
        let outcome = outcome.map_err(|e| {
            e.for_whole_run(
                opts.max_steps,
                duration_s,
                stats.stiff_since_s,
                stats.exact_substeps,
            )
        })?;
        stats.add(outcome.stats);
        match found {
            None if outcome.t < t1 => {
                // The exact step could not resolve the forcing: DOPRI5 goes on.
                y = outcome.y;
                t = outcome.t;
                handed_off = true;
            }
            None => {
                y = outcome.y;
                t = t1;
                seg += 1;
                handed_off = false;
                // The kept h at the step's end was read left of the kink; the next
                // segment's first step reads its own.
                ends.fill((f64::NAN, 0.0));
            }
            Some(Found::Stop { t: te }) => {
                stopped_at = Some(te);
                break;
            }
            Some(Found::Switch { t: te, y: ye, to }) => {
                if to != phase {
                    phases.push(PhaseInterval {
                        kind: phase,
                        start_s: phase_start,
                        end_s: te,
                    });
                    phase_start = te;
                }
                phase = to;
                handed_off = false;
                cur = phase_set(model, &mut phase_sets, &mut steppers, phase, exact);
                let count = phase_sets[cur].events.len();
                arms.clear();
                arms.resize(count, None);
                ends.clear();
                ends.resize(count, (f64::NAN, 0.0));
                y = ye;
                t = te;
            }
        }
    }
    // The end point of the last step may sit a rounding error below the last sample.
    while stopped_at.is_none() && cursor.next < n_total && cursor.time(cursor.next) < duration_s {
        let ts = cursor.time(cursor.next);
        sink.push(phase, ts, &y);
        cursor.next += 1;
    }
    let end_time_s = stopped_at.unwrap_or(duration_s);
    phases.push(PhaseInterval {
        kind: phase,
        start_s: phase_start,
        end_s: end_time_s,
    });
    Ok(Run {
        series: sink.finish(),
        phases,
        events: events_out,
        stats,
        end_time_s,
        stopped: stopped_at.is_some(),
        events_recovered: recovered,
        stiff_switch_s: None,
        exact_switch_s: None,
        method: opts.method,
    })
}
