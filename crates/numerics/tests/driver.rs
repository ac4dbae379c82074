//! The model driver's event search and its phase-invariant net, on toy models whose
//! answers are known in closed form.
#![allow(clippy::unwrap_used)] // test code

use brakevib_numerics::events::{
    simulate, Action, Direction, Event, EventShape, Model, PhaseCode, Start,
};
use brakevib_numerics::ode::Options;

/// The toy's two phases: before and after its event.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Phase {
    Before,
    After,
}

impl PhaseCode for Phase {
    fn code(self) -> f64 {
        match self {
            Phase::Before => 0.0,
            Phase::After => 1.0,
        }
    }
}

brakevib_numerics::columns! {
    /// The toy's record.
    enum Col {
        /// t [s].
        Time => ("t_s", "s", "time t"),
        /// y [m].
        Y => ("y_m", "m", "y"),
        /// Phase code.
        Phase => ("phase", "-", "phase"),
    }
    time: Time,
    phase: Phase
}

/// y' = 1 with one boundary event g(t) = 1 − 2 exp(−((t − t_c)/w)²), declared
/// `General`: g < 0 only within |t − t_c| < w √ln 2 (±1.67 ms for w = 2 ms), so the 16
/// probes of a 1 s step straddle the dip. Zero at t_c − w √ln 2.
struct NarrowDip {
    centre_s: f64,
    width_s: f64,
}

impl NarrowDip {
    fn zero_s(&self) -> f64 {
        self.centre_s - self.width_s * std::f64::consts::LN_2.sqrt()
    }
}

impl Model for NarrowDip {
    type Phase = Phase;
    type Column = Col;

    fn dim(&self) -> usize {
        1
    }
    fn initial_state(&self) -> Vec<f64> {
        vec![0.0]
    }
    fn start(&self, _y: &mut [f64]) -> Start<Phase> {
        Start {
            phase: Phase::Before,
            stop: false,
        }
    }
    fn rhs(&self, _phase: Phase, _t: f64, _y: &[f64], dydt: &mut [f64]) {
        dydt[0] = 1.0;
    }
    fn events(&self, phase: Phase) -> Vec<Event> {
        match phase {
            Phase::Before => vec![Event {
                name: "dip",
                direction: Direction::Falling,
                boundary: true,
                shape: EventShape::General,
            }],
            _ => Vec::new(),
        }
    }
    fn event_value(&self, _phase: Phase, _index: usize, t: f64, _y: &[f64]) -> f64 {
        let u = (t - self.centre_s) / self.width_s;
        1.0 - 2.0 * (-u * u).exp()
    }
    fn on_event(&self, _phase: Phase, _index: usize, _t: f64, _y: &mut [f64]) -> Action<Phase> {
        Action::Switch(Phase::After)
    }
    fn columns(&self) -> Vec<Col> {
        vec![Col::Y]
    }
    fn output(&self, _phase: Phase, _t: f64, y: &[f64], out: &mut [f64]) {
        out[0] = y[0];
    }
}

/// One step over the whole record, so the search sees only its 16 probes.
fn one_step() -> Options {
    Options {
        h_init: Some(1.0),
        ..Options::default()
    }
}

#[test]
fn the_net_catches_a_general_event_between_the_probes_and_counts_it() {
    let model = NarrowDip {
        centre_s: 0.4,
        width_s: 2e-3,
    };
    let run = simulate(&model, 1.0, 1000.0, &one_step()).unwrap();
    // One step over [0, 1] (the dip inside it), one after the switch.
    assert_eq!(run.stats.accepted, 2, "the test needs one step to the dip");
    let e = run.events.first().expect("the dip was missed");
    assert!(
        (e.t_s - model.zero_s()).abs() < 1e-12,
        "located at {} s, zero at {} s",
        e.t_s,
        model.zero_s()
    );
    assert_eq!(run.events_recovered, 1);
    assert_eq!(run.phases.len(), 2);
    assert_eq!(run.phases[1].kind, Phase::After);
    // Every sample after the zero is in the new phase.
    let t = run.series.get(Col::Time).unwrap();
    let phase = run.series.get(Col::Phase).unwrap();
    for (t, p) in t.iter().zip(phase) {
        assert_eq!(*p == 1.0, *t > e.t_s, "t = {t} s, phase {p}");
    }
}

#[test]
fn a_dip_the_probes_see_is_found_without_the_net() {
    // Wide enough that a probe lands in it: the search finds it, the net stays idle.
    let model = NarrowDip {
        centre_s: 0.4,
        width_s: 0.05,
    };
    let run = simulate(&model, 1.0, 1000.0, &one_step()).unwrap();
    let e = run.events.first().unwrap();
    assert!((e.t_s - model.zero_s()).abs() < 1e-12);
    assert_eq!(run.events_recovered, 0);
}

#[test]
fn a_dip_between_samples_and_probes_is_missed_and_says_so() {
    // Narrower than a sample interval and between probes: no invariant is seen broken
    // at any point the driver looks at, so the record stays in its phase. This is the
    // documented limit of a `General` event (probes and samples); affine events are
    // bounded between probes and cannot be missed so.
    let model = NarrowDip {
        centre_s: 0.4005,
        width_s: 1e-4,
    };
    let run = simulate(&model, 1.0, 1000.0, &one_step()).unwrap();
    assert!(run.events.is_empty());
    assert_eq!(run.events_recovered, 0);
}
