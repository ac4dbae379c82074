//! A run's samples reduced as they come (`simulate_into`) are the record's samples, bit
//! for bit, also where the automatic choice does the run again with RODAS4.
#![allow(clippy::unwrap_used)] // test code

use brakevib_numerics::events::{
    simulate, simulate_into, Action, Direction, Event, EventShape, Model, PhaseCode, Record, Start,
};
use brakevib_numerics::ode::{Method, Options};

/// The model's one phase.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Only;

impl PhaseCode for Only {
    fn code(self) -> f64 {
        7.0
    }
}

brakevib_numerics::columns! {
    /// The relaxation's record.
    enum Col {
        /// t [s].
        Time => ("t_s", "s", "time t"),
        /// y [-].
        Y => ("y", "-", "y"),
        /// Phase code.
        Phase => ("phase", "-", "phase"),
    }
    time: Time,
    phase: Phase
}

/// y' = −λ (y − cos ωt), y(0) = 0, with an event recorded where y crosses ½ either way:
/// stiff for λ ≫ ω (DOPRI5's step held by λ, not by the accuracy).
struct Relaxation {
    rate_1_s: f64,
    omega_rad_s: f64,
}

impl Model for Relaxation {
    type Phase = Only;
    type Column = Col;

    fn dim(&self) -> usize {
        1
    }
    fn initial_state(&self) -> Vec<f64> {
        vec![0.0]
    }
    fn start(&self, _y: &mut [f64]) -> Start<Only> {
        Start {
            phase: Only,
            stop: false,
        }
    }
    fn rhs(&self, _phase: Only, t: f64, y: &[f64], dydt: &mut [f64]) {
        dydt[0] = -self.rate_1_s * (y[0] - (self.omega_rad_s * t).cos());
    }
    fn events(&self, _phase: Only) -> Vec<Event> {
        vec![Event {
            name: "half",
            direction: Direction::Either,
            boundary: false,
            shape: EventShape::General,
        }]
    }
    fn event_value(&self, _phase: Only, _index: usize, _t: f64, y: &[f64]) -> f64 {
        y[0] - 0.5
    }
    fn on_event(&self, _phase: Only, _index: usize, _t: f64, _y: &mut [f64]) -> Action<Only> {
        Action::Record
    }
    fn columns(&self) -> Vec<Col> {
        vec![Col::Y]
    }
    fn output(&self, _phase: Only, _t: f64, y: &[f64], out: &mut [f64]) {
        out[0] = y[0];
    }
}

/// Every sample's (t, y, phase code), and how often the run was started.
#[derive(Default)]
struct Collect {
    starts: u32,
    rows: Vec<[f64; 3]>,
}

impl Record<Relaxation> for Collect {
    fn restart(&mut self) {
        self.starts += 1;
        self.rows.clear();
    }
    fn sample(&mut self, phase: Only, t_s: f64, y: &[f64]) {
        self.rows.push([t_s, y[0], phase.code()]);
    }
}

/// Runs `model` both ways and checks that the samples agree bit for bit; returns the
/// written run and the number of starts of the reduced one.
fn both(model: &Relaxation, opts: &Options) -> (brakevib_numerics::events::Run<Only, Col>, u32) {
    let (duration_s, rate_hz) = (0.5, 2000.0);
    let written = simulate(model, duration_s, rate_hz, opts).unwrap();
    let mut rec = Collect::default();
    let reduced = simulate_into(model, duration_s, rate_hz, opts, &mut rec).unwrap();
    assert_eq!(reduced.series.len(), 0, "the reduced run writes no rows");
    assert_eq!(reduced.series.columns(), written.series.columns());
    assert_eq!(reduced.stats, written.stats);
    assert_eq!(reduced.events, written.events);
    assert_eq!(reduced.method, written.method);
    assert_eq!(rec.rows.len(), written.series.len());
    for (c, col) in [Col::Time, Col::Y, Col::Phase].into_iter().enumerate() {
        let want = written.series.get(col).unwrap();
        for (k, (row, w)) in rec.rows.iter().zip(want).enumerate() {
            assert_eq!(row[c].to_bits(), w.to_bits(), "{col:?} at sample {k}");
        }
    }
    (written, rec.starts)
}

#[test]
fn reduced_samples_are_the_records_bit_for_bit() {
    let model = Relaxation {
        rate_1_s: 40.0,
        omega_rad_s: 60.0,
    };
    let (run, starts) = both(&model, &Options::default());
    assert_eq!(starts, 1);
    assert_eq!(run.method, Method::Dopri5);
    assert!(run.events.len() >= 4, "the crossings: {}", run.events.len());
    assert_eq!(run.series.len(), 1000);
}

#[test]
fn a_run_done_again_with_rodas4_hands_on_only_the_second_attempts_samples() {
    let model = Relaxation {
        rate_1_s: 1e6,
        omega_rad_s: 60.0,
    };
    let opts = Options {
        max_steps: 3000,
        stiffness_test: Some(100),
        ..Options::default()
    };
    let (run, starts) = both(&model, &opts);
    assert!(run.stiff_switch_s.is_some(), "DOPRI5 should have given way");
    assert_eq!(run.method, Method::Rodas4);
    assert_eq!(starts, 2, "one start for each attempt");
}
