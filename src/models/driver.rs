//! The driver: integrates a [`Model`] across its events and resamples it uniformly.
//!
//! ```text
//! segments  [0, κ₁], [κ₁, κ₂], …, [κ_m, T)      κ = the model's kinks in (0, T)
//! in each, DOPRI5 [1] on y' = f_p(t, y); after every accepted step [t₀, t₀+h]:
//!   for each event i of phase p, h_i(t) = s_i · g_i(t, y_dense(t)):
//!     1. a step is free of zeros if min(h(t₀), h(t₀+h)) > B         (affine g)
//!        B = Σ |w_j| · chord_deviation_bound(j)                      (ode.rs)
//!     2. else probe the quarters; a quarter [a, b] with no sign change is
//!        split while min(h(a), h(b)) ≤ 2 B L²    (|d²h/dθ²| ≤ 16 B, L = (b−a)/h)
//!     3. bisect the first bracket h(lo) > 0 ≥ h(hi) to one ulp            [2]
//!   the earliest zero fires: Switch(q) → restart at t_e in phase q with a fresh
//!   initial step, Stop → end the run, Record → note it and go on
//! samples t_k = k / f_s, k = 0 … ⌊T f_s⌋ − 1, taken on the dense output of the
//! phase that holds at t_k (a sample at an event time belongs to the old phase)
//! ```
//! Chatter: an event is *armed* only once s·g exceeds the noise level
//! Σ |w_j| (atol + rtol |y_j|) of its g; after a switch every event of the new phase
//! starts disarmed, so one that is at zero at the restart time cannot fire there. The
//! model's `on_event` returns a phase consistent at the event (Leine's transition
//! conditions [3]). The step budget `Options::max_steps` is global over all restarts.
//!
//! With a model whose events never fire before a stop, the driver takes exactly the
//! steps of `block::simulate` and samples the same values (the friction oscillator's
//! `Contact::StopAtStick` relies on it): the zero-free test, the quarter probes and
//! the bisection are those of `block.rs`, the guard of step 2 only adds probes.
//!
//! References:
//! 1. E. Hairer, S. P. Nørsett, G. Wanner, *Solving Ordinary Differential Equations I*,
//!    2nd ed., Springer 1993, §II.4–II.6 (DOPRI5, dense output).
//! 2. L. F. Shampine, I. Gladwell, R. W. Brankin, "Reliable solution of special event
//!    location problems for ODEs", ACM TOMS 17 (1991) 11–25 (locate on the interpolant,
//!    guard against pairs of roots inside a step).
//! 3. R. I. Leine, D. H. van Campen, A. de Kraker, L. van den Steen, Nonlinear
//!    Dynamics 16 (1998) 41–54 (switch model).

use super::{Action, Direction, EventShape, Model, ModelError, Phase, Series};
use crate::error::OdeError;
use crate::models::Column;
use crate::ode::{self, Control, DenseStep, OdeSystem, Options, Stats};

/// A maximal time interval spent in one phase.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct PhaseInterval {
    /// The phase.
    pub kind: Phase,
    /// Start [s].
    pub start_s: f64,
    /// End [s].
    pub end_s: f64,
}

impl PhaseInterval {
    /// Length [s].
    pub fn duration_s(&self) -> f64 {
        self.end_s - self.start_s
    }
}

/// An event that fired.
#[derive(Clone, Debug, PartialEq)]
pub struct EventRecord {
    /// Located time [s] (the upper end of the final bracket, where s·g ≤ 0).
    pub t_s: f64,
    /// Width of the final bisection bracket [s].
    pub bracket_s: f64,
    /// Event name.
    pub name: &'static str,
    /// g at `t_s` on the dense output [units of g].
    pub g: f64,
    /// Phase before.
    pub from: Phase,
    /// Phase after (= `from` for a recorded or stopping event).
    pub to: Phase,
    /// State at `t_s` on the dense output, before the model's projection [state units].
    pub state: Vec<f64>,
}

/// A run of the driver.
#[derive(Clone, Debug, PartialEq)]
pub struct Run {
    /// Uniform samples on [0, end): `t_s`, the model's columns, `phase` (0 slip, 1 stick).
    pub series: Series,
    /// Phases in time order (consecutive intervals differ in phase).
    pub phases: Vec<PhaseInterval>,
    /// Events in time order (switches, stops and records).
    pub events: Vec<EventRecord>,
    /// Solver work summed over all restarts.
    pub stats: Stats,
    /// End of the record [s]: the duration, or the stop time.
    pub end_time_s: f64,
    /// A stop event (or the start) ended the run.
    pub stopped: bool,
}

struct PhaseSystem<'a, M: ?Sized> {
    model: &'a M,
    phase: Phase,
}

impl<M: Model + ?Sized> OdeSystem for PhaseSystem<'_, M> {
    fn dim(&self) -> usize {
        self.model.dim()
    }
    #[inline]
    fn rhs(&self, t: f64, y: &[f64], dydt: &mut [f64]) {
        self.model.rhs(self.phase, t, y, dydt);
    }
}

/// Probes of a step (as `block.rs`).
const QUARTERS: usize = 4;
/// Probes of a step for an event of [`EventShape::General`].
const GENERAL_PROBES: usize = 16;
/// Evaluations of g the double-root guard may spend per event and step.
const GUARD_BUDGET: usize = 256;

/// One event's zero in a step: (time, bracket width).
type Zero = (f64, f64);

/// Bisection of h on [lo, hi] with h(lo) > 0 ≥ h(hi), to one ulp (`block.rs`).
fn bisect(h: &mut dyn FnMut(f64) -> f64, mut lo: f64, mut hi: f64) -> Zero {
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if h(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    (hi, hi - lo)
}

/// Splits [a, b] (h(a), h(b) > 0) while its chord bound 2 B L² does not clear it;
/// returns the first bracket found.
#[allow(clippy::too_many_arguments)]
fn guard(
    h: &mut dyn FnMut(f64) -> f64,
    a: f64,
    b: f64,
    ha: f64,
    hb: f64,
    step_h: f64,
    bound: f64,
    budget: &mut usize,
) -> Option<(f64, f64)> {
    let l = (b - a) / step_h;
    if ha.min(hb) > 2.0 * bound * l * l || *budget == 0 {
        return None;
    }
    let mid = 0.5 * (a + b);
    if mid <= a || mid >= b {
        return None;
    }
    *budget -= 1;
    let hm = h(mid);
    if hm <= 0.0 {
        return Some((a, mid));
    }
    guard(h, a, mid, ha, hm, step_h, bound, budget)
        .or_else(|| guard(h, mid, b, hm, hb, step_h, bound, budget))
}

/// First zero of h (h > 0 → ≤ 0) on [a0, t1] within `step`; `bound` = the chord
/// bound B of g (None for a general g).
fn locate(
    h: &mut dyn FnMut(f64) -> f64,
    step: &DenseStep<'_>,
    a0: f64,
    bound: Option<f64>,
) -> Option<Zero> {
    let t1 = step.t1();
    let h0 = h(a0);
    if h0 <= 0.0 {
        return Some((a0, 0.0));
    }
    let probes = match bound {
        Some(b) => {
            if a0 == step.t0 && h0.min(h(t1)) > b {
                return None;
            }
            QUARTERS
        }
        None => GENERAL_PROBES,
    };
    let mut budget = GUARD_BUDGET;
    let (mut a, mut ha) = (a0, h0);
    for p in 1..=probes {
        let b = a0 + (t1 - a0) * p as f64 / probes as f64;
        let hb = h(b);
        if hb <= 0.0 {
            return Some(bisect(h, a, b));
        }
        if let Some(bd) = bound {
            if let Some((lo, hi)) = guard(h, a, b, ha, hb, step.h, bd, &mut budget) {
                return Some(bisect(h, lo, hi));
            }
        }
        a = b;
        ha = hb;
    }
    None
}

/// Arming state of one event: `Some(s)` once s·g has exceeded the noise level.
type Arm = Option<f64>;

fn sign_for(direction: Direction, g: f64, thr: f64) -> Option<f64> {
    match direction {
        Direction::Falling if g > thr => Some(1.0),
        Direction::Rising if -g > thr => Some(-1.0),
        Direction::Either if g.abs() > thr => Some(g.signum()),
        _ => None,
    }
}

fn noise(shape: &EventShape, y: &[f64], opts: &Options) -> f64 {
    match shape {
        EventShape::Affine { weights } => weights
            .iter()
            .map(|&(j, w)| w.abs() * (opts.atol + opts.rtol * y.get(j).map_or(0.0, |v| v.abs())))
            .sum(),
        EventShape::General => 0.0,
    }
}

fn chord_bound(shape: &EventShape, step: &DenseStep<'_>) -> Option<f64> {
    match shape {
        EventShape::Affine { weights } => Some(
            weights
                .iter()
                .map(|&(j, w)| w.abs() * step.chord_deviation_bound(j))
                .sum(),
        ),
        EventShape::General => None,
    }
}

/// What the observer found in a step.
enum Found {
    Switch { t: f64, y: Vec<f64>, to: Phase },
    Stop { t: f64 },
}

/// Integrates `model` over [0, `duration_s`), sampled at `sample_rate_hz` [Hz], across
/// its events. `opts.max_steps` bounds the steps of the whole run.
pub fn simulate<M: Model + ?Sized>(
    model: &M,
    duration_s: f64,
    sample_rate_hz: f64,
    opts: &Options,
) -> Result<Run, ModelError> {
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
    model.validate()?;
    let n = model.dim();
    let mut y = model.initial_state();
    if y.len() != n {
        return Err(ModelError::StateLength {
            dim: n,
            got: y.len(),
        });
    }

    let n_total = (duration_s * sample_rate_hz + 1e-9).floor().max(1.0) as usize;
    let sample_t = |k: usize| k as f64 / sample_rate_hz;
    let mut columns = vec![Column::new("t_s", "s", "time t")];
    columns.extend(model.columns());
    let n_out = columns.len() - 1;
    columns.push(Column::new("phase", "-", "phase (0 slip, 1 stick)"));
    let mut series = Series::with_columns(columns, n_total);
    let mut row = vec![0.0; n_out + 2];
    let mut push = |series: &mut Series, phase: Phase, t: f64, y: &[f64]| {
        row[0] = t;
        model.output(phase, t, y, &mut row[1..=n_out]);
        row[n_out + 1] = phase.code();
        series.push_row(&row);
    };

    let start = model.start(&mut y);
    let mut phase = start.phase;
    let mut phases = Vec::new();
    let mut events_out: Vec<EventRecord> = Vec::new();
    let mut stats = Stats::default();
    if start.stop {
        push(&mut series, phase, 0.0, &y);
        phases.push(PhaseInterval {
            kind: phase,
            start_s: 0.0,
            end_s: 0.0,
        });
        return Ok(Run {
            series,
            phases,
            events: events_out,
            stats,
            end_time_s: 0.0,
            stopped: true,
        });
    }

    let mut bounds = vec![0.0];
    let mut kinks: Vec<f64> = model
        .kinks_s()
        .into_iter()
        .filter(|&k| k > 0.0 && k < duration_s)
        .collect();
    kinks.sort_by(f64::total_cmp);
    bounds.extend(kinks);
    bounds.push(duration_s);

    let mut next = 0usize;
    let mut phase_start = 0.0;
    let mut events = model.events(phase);
    let mut arms: Vec<Arm> = vec![None; events.len()];
    let mut buf = vec![0.0; n];
    let mut t = 0.0;
    let mut seg = 0usize;
    let mut stopped_at: Option<f64> = None;

    while seg + 1 < bounds.len() {
        let t1 = bounds[seg + 1];
        if t1 - t <= 1e-12 * t1.max(1.0) {
            seg += 1;
            t = t1;
            continue;
        }
        let used = stats.accepted + stats.rejected;
        if used >= opts.max_steps {
            return Err(OdeError::StepBudget {
                max_steps: opts.max_steps,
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
        let mut found: Option<Found> = None;
        let outcome = ode::integrate(&sys, t, &y, t1, &budget, |step: &DenseStep<'_>| {
            let mut t_from = step.t0;
            let end = loop {
                // The earliest zero over the events of this phase.
                let mut best: Option<(usize, Zero)> = None;
                for (i, ev) in events.iter().enumerate() {
                    let (s, a0) = match arms[i] {
                        Some(s) => (s, t_from),
                        None => {
                            // Arm at the first probe where g has left zero.
                            let mut armed = None;
                            for p in 0..=QUARTERS {
                                let tp = t_from + (step.t1() - t_from) * p as f64 / QUARTERS as f64;
                                step.eval(tp, &mut buf);
                                let gp = model.event_value(phase, i, tp, &buf);
                                let thr = noise(&ev.shape, &buf, opts);
                                if let Some(s) = sign_for(ev.direction, gp, thr) {
                                    armed = Some((s, tp));
                                    break;
                                }
                            }
                            match armed {
                                Some((s, tp)) => {
                                    arms[i] = Some(s);
                                    (s, tp)
                                }
                                None => continue,
                            }
                        }
                    };
                    let bound = chord_bound(&ev.shape, step);
                    // Fast path of the zero-free test (most steps end here).
                    if let (Some(b), true) = (bound, a0 == step.t0) {
                        step.eval(a0, &mut buf);
                        let h0 = s * model.event_value(phase, i, a0, &buf);
                        let t1 = step.t1();
                        step.eval(t1, &mut buf);
                        let h1 = s * model.event_value(phase, i, t1, &buf);
                        if h0 > 0.0 && h0.min(h1) > b {
                            continue;
                        }
                    }
                    let mut hfn = |tt: f64| {
                        step.eval(tt, &mut buf);
                        s * model.event_value(phase, i, tt, &buf)
                    };
                    if let Some(z) = locate(&mut hfn, step, a0, bound) {
                        if best.is_none_or(|(_, b)| z.0 < b.0) {
                            best = Some((i, z));
                        }
                    }
                }
                let Some((i, (te, bracket))) = best else {
                    break step.t1();
                };
                step.eval(te, &mut buf);
                let g_at = model.event_value(phase, i, te, &buf);
                let state = buf.clone();
                let mut y_new = buf.clone();
                let action = model.on_event(phase, i, te, &mut y_new);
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
            while next < n_total && sample_t(next) <= end {
                let ts = sample_t(next);
                step.eval(ts, &mut buf);
                push(&mut series, phase, ts, &buf);
                next += 1;
            }
            if found.is_some() {
                Control::Stop
            } else {
                Control::Continue
            }
        });
        let outcome = outcome
            .map_err(|e| e.for_whole_run(opts.max_steps, duration_s, stats.stiff_since_s))?;
        stats.add(outcome.stats);
        match found {
            None => {
                y = outcome.y;
                t = t1;
                seg += 1;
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
                events = model.events(phase);
                arms = vec![None; events.len()];
                y = ye;
                t = te;
            }
        }
    }
    // The end point of the last step may sit a rounding error below the last sample.
    while stopped_at.is_none() && next < n_total && sample_t(next) < duration_s {
        let ts = sample_t(next);
        push(&mut series, phase, ts, &y);
        next += 1;
    }
    let end_time_s = stopped_at.unwrap_or(duration_s);
    phases.push(PhaseInterval {
        kind: phase,
        start_s: phase_start,
        end_s: end_time_s,
    });
    Ok(Run {
        series,
        phases,
        events: events_out,
        stats,
        end_time_s,
        stopped: stopped_at.is_some(),
    })
}
