//! The speed targets of the friction-vibration work, measured by one suite that runs
//! natively (`brakevib bench --suite`) and in the page (`bench_suite`, used by
//! `scripts/bench.sh` in headless Chromium). Each case is timed by the caller's clock
//! `now()` [ms] and reported as median and minimum over its repeats.
//!
//! ```text
//! event-overhead   paper cast-iron preset, ODE stage (solve + 10 kHz samples) on the
//!                  model driver, with its events (v_rel = 0) against the same model with
//!                  no events: overhead = with / without − 1            target ≤ 20 %
//! driver-step      the map's centre cell as one run (paper preset, μ at v_rel,
//!                  stick–slip): its time, and the right-hand sides it took timed
//!                  alone; overhead per step = (run − RHS) / steps
//!                                              target ≤ 1.17 ms (the map's per-cell budget)
//! map-32x32        32 × 32 full nonlinear runs, paper preset, μ at v_rel, stick–slip,
//!                  amplitude metric (natively in parallel; in the page one cell after
//!                  another, as the page's map does, reporting the longest cell)
//!                                              target ≤ 1 s native, ≤ 3 s Chromium
//! spectrogram      the paper record's STFT (default window)            target ≤ 2 ms
//! mc-eigen-locus   mode-coupling eigenvalues and a 200-point locus     target ≤ 1 ms
//! mc-run-1s        mode-coupling nonlinear run of 1 s                  target ≤ 10 ms
//! solid-3mm        axisymmetric solid FE of the 30 × 290 mm rod at a 3 mm mesh,
//!                  harmonics 0–2, modes to 5 kHz                       target ≤ 100 ms
//! continuation-100 the paper's block on a belt (negative-damping, the wheel held),
//!                  a 100-point branch over 2–200 km/h as the page's job steps it,
//!                  with its longest step        target ≤ 0.5 s native, ≤ 1.5 s Chromium,
//!                                                          no step over 50 ms
//! ```

use serde::Serialize;

use crate::engine::{setup, Engine, Needs, StageTimes};
use crate::error::Error;
use crate::scenario::keys::{fmt_num, KeySpec, Kind, Value, SLIDER_STEPS};
use crate::scenario::Scenario;
use crate::{inputs, map as study};
use numerics::error::ModelError;
use numerics::events::{self as models, Event, Model, Start};
use numerics::stft::Stft;
use physics::contact::{BlockColumn, Phase};

/// A model with another model's dynamics and none of its events.
struct NoEvents<'a, M>(&'a M);

impl<M: Model> Model for NoEvents<'_, M> {
    type Phase = M::Phase;
    type Column = M::Column;

    fn dim(&self) -> usize {
        self.0.dim()
    }
    fn validate(&self) -> Result<(), ModelError> {
        self.0.validate()
    }
    fn initial_state(&self) -> Vec<f64> {
        self.0.initial_state()
    }
    fn start(&self, y: &mut [f64]) -> Start<M::Phase> {
        self.0.start(y)
    }
    fn rhs(&self, phase: M::Phase, t: f64, y: &[f64], dydt: &mut [f64]) {
        self.0.rhs(phase, t, y, dydt)
    }
    fn events(&self, _phase: M::Phase) -> Vec<Event> {
        Vec::new()
    }
    fn event_value(&self, phase: M::Phase, index: usize, t: f64, y: &[f64]) -> f64 {
        self.0.event_value(phase, index, t, y)
    }
    fn on_event(
        &self,
        phase: M::Phase,
        index: usize,
        t: f64,
        y: &mut [f64],
    ) -> models::Action<M::Phase> {
        self.0.on_event(phase, index, t, y)
    }
    fn columns(&self) -> Vec<M::Column> {
        self.0.columns()
    }
    fn output(&self, phase: M::Phase, t: f64, y: &[f64], out: &mut [f64]) {
        self.0.output(phase, t, y, out)
    }
    fn kinks_s(&self) -> Vec<f64> {
        self.0.kinks_s()
    }
}

/// One case: its timing, its target, and what it did.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Case {
    /// Case name (module doc).
    pub name: &'static str,
    /// Timing [ms].
    pub time: Timing,
    /// The target [ms] (for `event-overhead`: the target ratio − 1, 0.2).
    pub target: f64,
    /// Extra figures: the overhead ratio, steps, cells, the longest cell [ms], ….
    pub detail: Vec<(&'static str, f64)>,
}

/// The whole suite.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Suite {
    /// Repeats of each short case (the map runs once).
    pub repeat: usize,
    /// The cases.
    pub cases: Vec<Case>,
}

fn timed<T>(
    repeat: usize,
    now: &dyn Fn() -> f64,
    mut f: impl FnMut() -> Result<T, Error>,
) -> Result<(Timing, T), Error> {
    let mut last = f()?;
    let mut times = Vec::with_capacity(repeat);
    for _ in 0..repeat.max(1) {
        let t0 = now();
        last = f()?;
        times.push(now() - t0);
    }
    Ok((Timing::of(times), last))
}

/// The driver's cost per step beside the right-hand side, on the map's kind of run:
/// the centre cell of map-32x32 (the paper's stop, μ at v_rel, stick–slip), its
/// samples reduced to the amplitude as they come, as the amplitude reading runs it. The
/// same number of right-hand sides as the run took is timed alone, at states along its
/// record (ẏ alone, run once) in slip, and the rest of the run's time (steps, events,
/// the 10 kHz samples) is shared out over its steps.
fn driver_step(paper: &Scenario, repeat: usize, now: &dyn Fn() -> f64) -> Result<Case, Error> {
    let mut base = paper.clone();
    base.set("friction_speed", "relative")?;
    let (x, y) = study::default_axes(&base, 32).ok_or(Error::NoMapAxes)?;
    let cell = study::point_scenario(&base, &x, x.values[16], &y, y.values[16])?;
    let st = setup(&cell)?;
    let mut osc = inputs::oscillator(&cell, &st.model);
    let (t_run, _) = timed(repeat, now, || {
        let mut amplitude = physics::block::Departure::new(&osc);
        models::simulate_into(
            &osc,
            st.duration_s,
            cell.sample_rate_hz,
            &st.options,
            &mut amplitude,
        )?;
        Ok(std::hint::black_box(amplitude.largest_m_s()))
    })?;
    osc.velocity_only = true;
    let r = models::simulate(&osc, st.duration_s, cell.sample_rate_hz, &st.options)?;
    // States to evaluate the right-hand side at: the record's ẏ, y from its integral.
    let (ts, vs) = (
        r.series.col(BlockColumn::Time),
        r.series.col(BlockColumn::Ydot),
    );
    let dt = 1.0 / cell.sample_rate_hz;
    let ys: Vec<f64> = vs
        .iter()
        .scan(0.0, |y, v| {
            *y += v * dt;
            Some(*y)
        })
        .collect();
    let n_rhs = r.stats.rhs_evaluations as usize;
    let slip = Phase::Slip { direction: 1 };
    let (t_rhs, _) = timed(repeat, now, || {
        let mut state = osc.initial_state();
        let mut dydt = vec![0.0; osc.dim()];
        let mut sum = 0.0;
        for i in 0..n_rhs {
            let k = i % ts.len().max(1);
            state[0] = ys[k];
            state[1] = vs[k];
            osc.rhs(slip, ts[k], &state, &mut dydt);
            sum += dydt[1];
        }
        Ok(std::hint::black_box(sum))
    })?;
    let steps = f64::from(r.stats.accepted + r.stats.rejected).max(1.0);
    Ok(Case {
        name: "driver-step",
        time: t_run,
        // The map's budget per cell: 0.6 s on two cores over 1024 cells.
        target: 2.0 * 600.0 / 1024.0,
        detail: vec![
            ("steps", steps),
            ("samples", ts.len() as f64),
            ("rhs_evaluations", n_rhs as f64),
            ("rhs_ms", t_rhs.median_ms),
            (
                "overhead_ns_per_step",
                (t_run.median_ms - t_rhs.median_ms) * 1e6 / steps,
            ),
            ("rhs_ns_per_step", t_rhs.median_ms * 1e6 / steps),
        ],
    })
}

/// Runs the suite (module doc) with clock `now` [ms]; the map once, the rest
/// `repeat` times after a warm-up.
pub fn suite(repeat: usize, now: &dyn Fn() -> f64) -> Result<Suite, Error> {
    let mut cases = Vec::new();
    let paper = Scenario::paper_cast_iron();
    let st = setup(&paper)?;
    let osc = inputs::oscillator(&paper, &st.model);
    let run = |m: &dyn Model<Phase = Phase, Column = BlockColumn>| {
        models::simulate(m, st.duration_s, paper.sample_rate_hz, &st.options).map_err(Error::from)
    };
    let (with, r) = timed(repeat, now, || run(&osc))?;
    let (without, _) = timed(repeat, now, || run(&NoEvents(&osc)))?;
    cases.push(Case {
        name: "event-overhead",
        time: with,
        target: 0.2,
        detail: vec![
            ("without_events_median_ms", without.median_ms),
            (
                "overhead",
                with.median_ms / without.median_ms.max(1e-9) - 1.0,
            ),
            ("steps", r.stats.accepted as f64),
        ],
    });

    cases.push(driver_step(&paper, repeat, now)?);

    let mut stft = Stft::default();
    let record = r.series.col(paper.spectrum_signal.column()).to_vec();
    let window = inputs::spectrogram(&paper, st.duration_s, st.model.natural_frequency_hz());
    let (t, g) = timed(repeat, now, || {
        stft.compute(&record, &window).map_err(Error::from)
    })?;
    cases.push(Case {
        name: "spectrogram",
        time: t,
        target: 2.0,
        detail: vec![("frames", g.frames() as f64), ("bins", g.bins() as f64)],
    });

    let mc = Scenario::mode_coupling();
    let input = inputs::mode_coupling(&mc);
    let span = crate::scenario::keys::friction_coefficient_slider();
    let (t, n) = timed(repeat, now, || {
        let e = input.eigenvalues(mc.mu_constant);
        let locus = input.locus(span.lo, span.hi, crate::engine::LOCUS_POINTS);
        Ok(e.len() + locus.len())
    })?;
    cases.push(Case {
        name: "mc-eigen-locus",
        time: t,
        target: 1.0,
        detail: vec![("locus_points", (n - 4) as f64)],
    });
    let mc_st = setup(&mc)?;
    let mut mc_run = inputs::coupling_run(&mc, mc_st.model.wheel, 1.0);
    mc_run.duration_s = 1.0;
    let (t, resp) = timed(repeat, now, || {
        physics::mode_coupling::run_response(&input, &mc_run).map_err(Error::from)
    })?;
    cases.push(Case {
        name: "mc-run-1s",
        time: t,
        target: 10.0,
        detail: vec![
            ("steps", resp.run.stats.accepted as f64),
            ("samples", resp.run.series.len() as f64),
        ],
    });

    let solid = physics::modal::SolidInput::plain_rod(30.0, 290.0);
    let (t, modes) = timed(repeat.min(10), now, || {
        physics::modal::solid_modes(&solid).map_err(Error::from)
    })?;
    cases.push(Case {
        name: "solid-3mm",
        time: t,
        target: 100.0,
        detail: vec![
            ("dof", modes.dof() as f64),
            ("modes", modes.modes.len() as f64),
        ],
    });

    // The paper's block on a belt (negative-damping, its wheel held at each speed): a
    // 100-point branch over 2–200 km/h, a job's steps as the page runs them, timed one
    // by one for the longest.
    let nd = Scenario::negative_damping();
    let key = crate::scenario::KeySpec::find("initial_speed_kmh")?;
    let req = crate::cycles::Request::default_for(&nd, key, 100);
    let mut longest_step = 0.0f64;
    let (t, c) = timed(repeat.min(10), now, || {
        let mut job = crate::cycles::Job::new(&nd, req)?;
        longest_step = 0.0;
        loop {
            let s0 = now();
            let more = job.step()?;
            longest_step = longest_step.max(now() - s0);
            if !more {
                break;
            }
        }
        Ok(job.snapshot())
    })?;
    cases.push(Case {
        name: "continuation-100",
        time: t,
        target: 500.0,
        detail: vec![
            ("orbits", c.branch.len() as f64),
            ("revolutions", f64::from(c.revolutions)),
            ("longest_step_ms", longest_step),
        ],
    });

    let mut base = paper.clone();
    base.set("friction_speed", "relative")?;
    let (x, y) = study::default_axes(&base, 32).ok_or(Error::NoMapAxes)?;
    let reading = study::Reading::Full(study::Metric::Amplitude);
    let t0 = now();
    #[allow(unused_mut)] // set by the page's cell loop only
    let mut longest = 0.0f64;
    let cells;
    #[cfg(not(target_arch = "wasm32"))]
    {
        let pts = study::run_map(&base, &x, &y, study::Metric::Amplitude, |_, _| {});
        cells = pts.len();
        let _ = reading;
    }
    #[cfg(target_arch = "wasm32")]
    {
        let mut job = numerics::grid::GridJob::new(x.values.len(), y.values.len(), |i, j| {
            study::map_point(&base, &x, &y, i, j, reading)
        });
        while !job.is_done() {
            let c0 = now();
            job.step(1);
            longest = longest.max(now() - c0);
        }
        cells = job.done();
    }
    let total = now() - t0;
    cases.push(Case {
        name: "map-32x32",
        time: Timing {
            median_ms: total,
            min_ms: total,
        },
        target: if cfg!(target_arch = "wasm32") {
            3000.0
        } else {
            1000.0
        },
        detail: vec![("cells", cells as f64), ("longest_cell_ms", longest)],
    });
    Ok(Suite { repeat, cases })
}

/// Median and minimum of repeated timings [ms].
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Timing {
    /// Median [ms].
    pub median_ms: f64,
    /// Minimum [ms].
    pub min_ms: f64,
}

impl Timing {
    /// Median and minimum of `v` [ms].
    pub(crate) fn of(mut v: Vec<f64>) -> Self {
        v.sort_by(f64::total_cmp);
        Timing {
            median_ms: v.get(v.len() / 2).copied().unwrap_or(0.0),
            min_ms: v.first().copied().unwrap_or(0.0),
        }
    }
}

/// Per-stage timings of a stage.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct StageTimings {
    /// brake + stopping + friction.
    pub brake: Timing,
    /// ODE solve, resampling and the derived columns.
    pub ode: Timing,
    /// Both spectra.
    pub spectrum: Timing,
    /// Modes and mesh convergence.
    pub modal: Timing,
    /// The stages only some views need (σ(t), spectrogram, mode coupling).
    pub views: Timing,
    /// The response's measures, resonance table, reproduction and notes.
    pub resonance: Timing,
}

/// A slider move to time: the view it is moved in (whose figures decide what is
/// computed) and the key. The app builds these from its views.
#[derive(Clone, Copy, Debug)]
pub struct SliderCase {
    /// The view's name (`view=`).
    pub view: &'static str,
    /// What the view's figures need.
    pub needs: Needs,
    /// The key the slider sets.
    pub key: &'static str,
    /// The target [ms] of compute per move.
    pub target_ms: f64,
}

/// A slider move's timing and what it recomputed.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SliderTiming {
    /// The view's name.
    pub view: &'static str,
    /// The key moved.
    pub key: &'static str,
    /// The two values the slider alternates between (ten of its 1 000 steps apart).
    pub values: [f64; 2],
    /// Compute per move [ms].
    pub time: Timing,
    /// The target [ms].
    pub target_ms: f64,
    /// The stages each move computed anew (the rest were reused).
    pub recomputed: Vec<&'static str>,
}

/// Times slider moves: an engine warmed at the scenario, then the slider moved ten of
/// its steps and back, `repeat` times, each move computing what its view needs.
pub fn slider_moves(
    s: &Scenario,
    cases: &[SliderCase],
    repeat: usize,
    now: &dyn Fn() -> f64,
) -> Result<Vec<SliderTiming>, Error> {
    let mut out = Vec::with_capacity(cases.len());
    for case in cases {
        let spec = KeySpec::find(case.key)?;
        let v0 = match (spec.get)(s) {
            Value::Real(v) => v,
            Value::Count(n) => f64::from(n),
            _ => return Err(Error::NoSlider { key: spec.key }),
        };
        let count = matches!(spec.kind, Kind::Count { .. });
        let pos = spec.slider.position(v0);
        let step = if pos + 10.0 <= SLIDER_STEPS {
            10.0
        } else {
            -10.0
        };
        let v1 = spec.slider.value(pos + step, count);
        let mut moved = s.clone();
        moved.set(case.key, &fmt_num(v1))?;
        let mut engine = Engine::default();
        engine.run_for(s, case.needs)?;
        let before = engine.computed();
        let mut times = Vec::with_capacity(repeat);
        for i in 0..repeat.max(1) {
            let at = if i % 2 == 0 { &moved } else { s };
            let t0 = now();
            engine.run_for(at, case.needs)?;
            times.push(now() - t0);
        }
        let moves = repeat.max(1) as u32;
        out.push(SliderTiming {
            view: case.view,
            key: case.key,
            values: [v0, v1],
            time: Timing::of(times),
            target_ms: case.target_ms,
            recomputed: engine.computed().since(&before, moves),
        });
    }
    Ok(out)
}

/// What `brakevib bench` prints (and the page's `bench_chain` returns).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BenchReport {
    /// Runs timed.
    pub repeat: usize,
    /// Whole chain, every stage recomputed.
    pub chain: Timing,
    /// Whole chain with the modal stage reused (a slider outside the compensator moved).
    pub chain_modal_cached: Timing,
    /// Each stage.
    pub stages: StageTimings,
    /// Accepted ODE steps.
    pub steps_accepted: u32,
    /// Rejected ODE steps.
    pub steps_rejected: u32,
    /// RHS evaluations.
    pub rhs_evaluations: u32,
    /// Exact steps.
    pub exact_steps: u32,
    /// Uniform samples.
    pub samples: usize,
    /// Slider moves in their views (the caller's cases).
    pub slider_moves: Vec<SliderTiming>,
}

/// Runs the chain `repeat` times (after one warm-up run) and times it with `now` [ms].
/// Then times the slider moves `sliders` on the scenario.
pub fn bench(
    s: &Scenario,
    repeat: usize,
    sliders: &[SliderCase],
    now: &dyn Fn() -> f64,
) -> Result<BenchReport, Error> {
    let repeat = repeat.max(1);
    let mut cold = Engine::default();
    let (first, _) = cold.run_timed(s, Needs::ALL, now)?;
    let mut times = Vec::with_capacity(repeat);
    for _ in 0..repeat {
        cold.forget();
        times.push(cold.run_timed(s, Needs::ALL, now)?.1);
    }
    // A slider outside the compensator: every stage but the modal one recomputed.
    let mut warm = Engine::default();
    warm.run(s)?;
    let mut cached = Vec::with_capacity(repeat);
    for _ in 0..repeat {
        warm.forget_all_but_modes();
        cached.push(warm.run_timed(s, Needs::ALL, now)?.1.total_ms);
    }
    let pick = |f: fn(&StageTimes) -> f64| Timing::of(times.iter().map(f).collect());
    Ok(BenchReport {
        repeat,
        chain: pick(|t| t.total_ms),
        chain_modal_cached: Timing::of(cached),
        stages: StageTimings {
            brake: pick(|t| t.brake_ms),
            ode: pick(|t| t.ode_ms),
            spectrum: pick(|t| t.spectrum_ms),
            modal: pick(|t| t.modal_ms),
            views: pick(|t| t.views_ms),
            resonance: pick(|t| t.resonance_ms),
        },
        steps_accepted: first.response.steps_accepted,
        steps_rejected: first.response.steps_rejected,
        rhs_evaluations: first.response.rhs_evaluations,
        exact_steps: first.response.exact_steps,
        samples: first.response.samples,
        slider_moves: slider_moves(s, sliders, repeat, now)?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_timed_slider_move_recomputes_only_what_its_key_feeds() {
        let paper = Needs {
            stability: true,
            ..Needs::CORE
        };
        let cases = [
            SliderCase {
                view: "paper",
                needs: paper,
                key: "stiffness_n_m",
                target_ms: 3.0,
            },
            SliderCase {
                view: "compensator",
                needs: paper,
                key: "compensator_length_mm",
                target_ms: 1.5,
            },
        ];
        let s = Scenario::paper_cast_iron();
        let moves = slider_moves(&s, &cases, 2, &|| 0.0).unwrap();
        assert_eq!(moves[0].recomputed, ["block_run", "spectrum", "stability"]);
        assert_eq!(moves[1].recomputed, ["modal"]);
        // Ten slider steps apart, both valid.
        for m in &moves {
            assert!(m.values[0] != m.values[1], "{m:?}");
        }
        let e = slider_moves(
            &s,
            &[SliderCase {
                key: "material",
                ..cases[0]
            }],
            1,
            &|| 0.0,
        )
        .unwrap_err();
        assert_eq!(e.keys(), ["material"]);
    }
}
