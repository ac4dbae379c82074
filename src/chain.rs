//! The whole chain: scenario in, results out.

use serde::Serialize;

use crate::block::{self, BlockModel, Motion, Series};
use crate::brake::{self, BrakeForces};
use crate::error::{Error, ScenarioError};
use crate::friction::{FrictionLaw, FrictionSummary};
use crate::modal::{self, ConvergencePoint, Mode};
use crate::ode::Options;
use crate::paper::{self, Note, ReproRow};
use crate::resonance::{self, Excitation, Row};
use crate::scenario::{Scenario, SpectrumSignal, MAX_SAMPLES};
use crate::spectrum::{Analyser, Reading};
use crate::stopping::{self, Stopping};

/// The block's response and the spectrum's headline numbers.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Response {
    /// Undamped natural frequency √(k/m)/2π [Hz].
    pub natural_frequency_hz: f64,
    /// Damped natural frequency [Hz] (0 when ζ ≥ 1).
    pub damped_frequency_hz: f64,
    /// Damping ratio ζ [-].
    pub damping_ratio: f64,
    /// Damping coefficient c [N·s/m].
    pub damping_ns_m: f64,
    /// Critical damping 2√(km) [N·s/m].
    pub critical_damping_ns_m: f64,
    /// Normal force used [kN].
    pub normal_force_kn: f64,
    /// Wheel deceleration used [m/s²].
    pub deceleration_m_s2: f64,
    /// Simulated time asked for [s].
    pub duration_s: f64,
    /// Signal of the spectrum.
    pub spectrum_signal: SpectrumSignal,
    /// Frequency resolution 1/T of the record [Hz].
    pub resolution_hz: f64,
    /// Raw (paper's) peak of the selected signal [Hz].
    pub raw_peak_hz: f64,
    /// The raw peak is bin 1 (= 1/T): a record-length artifact.
    pub raw_peak_in_first_bin: bool,
    /// Largest analysed peak of the selected signal [Hz], if any.
    pub peak_hz: Option<f64>,
    /// That peak has fewer than five periods in the record (slow drift).
    pub peak_is_drift: bool,
    /// Smallest v_rel over the run [m/s].
    pub min_relative_velocity_m_s: f64,
    /// Largest |ẏ| over the run [m/s].
    pub max_block_velocity_m_s: f64,
    /// v_rel reached zero.
    pub sticks: bool,
    /// When [s].
    pub stick_time_s: Option<f64>,
    /// End of the record [s].
    pub end_time_s: f64,
    /// Accepted ODE steps.
    pub steps_accepted: u32,
    /// Rejected ODE steps.
    pub steps_rejected: u32,
    /// RHS evaluations.
    pub rhs_evaluations: u32,
    /// Uniform samples.
    pub samples: usize,
    /// From when the step size was held by stability (stiff), if it was [s].
    pub stiff_since_s: Option<f64>,
}

/// Everything the chain computes.
#[derive(Clone, Debug, Serialize)]
pub struct Results {
    /// The inputs.
    pub scenario: Scenario,
    /// Eqs. (1)–(7), exact π and `axles`.
    pub brake: BrakeForces,
    /// Eqs. (1)–(7) as printed (π = 3.14, MA 4.2, × 12).
    pub brake_as_printed: BrakeForces,
    /// Table 4 in two readings.
    pub stopping: Stopping,
    /// Friction law summary.
    pub friction: FrictionSummary,
    /// Block response.
    pub response: Response,
    /// Both spectrum readings of the selected signal.
    pub spectrum: Reading,
    /// Compensator modes, ascending.
    pub modes: Vec<Mode>,
    /// Mesh convergence of the first two bending modes.
    pub convergence: Vec<ConvergencePoint>,
    /// Frequencies checked against the modes.
    pub excitations: Vec<Excitation>,
    /// Every excitation against every mode.
    pub resonance: Vec<Row>,
    /// The paper's printed numbers against brakevib's.
    pub reproduction: Vec<ReproRow>,
    /// Explanations that depend on the numbers.
    pub notes: Vec<Note>,
    /// The uniform time series (not in the JSON report).
    #[serde(skip)]
    pub series: Series,
}

/// Wall time of each stage [ms].
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct StageTimes {
    /// brake + stopping + friction.
    pub brake_ms: f64,
    /// ODE solve with resampling.
    pub ode_ms: f64,
    /// Both spectra.
    pub spectrum_ms: f64,
    /// Modes and convergence (0 when reused).
    pub modal_ms: f64,
    /// Resonance table, reproduction and notes.
    pub resonance_ms: f64,
    /// Whole chain.
    pub total_ms: f64,
}

#[derive(Clone, Debug, PartialEq)]
struct ModalKey(
    [f64; 5],
    crate::scenario::Boundary,
    crate::scenario::BeamTheory,
    u32,
);

impl ModalKey {
    fn of(s: &Scenario) -> Self {
        ModalKey(
            [
                s.compensator_diameter_mm,
                s.compensator_length_mm,
                s.youngs_modulus_gpa,
                s.density_kg_m3,
                s.poisson_ratio,
            ],
            s.boundary,
            s.beam_theory,
            s.elements,
        )
    }
}

/// Runs the chain, keeping FFT plans and the last modal results between runs.
#[derive(Debug, Default)]
pub struct Engine {
    analyser: Analyser,
    modal: Option<(ModalKey, Vec<Mode>, Vec<ConvergencePoint>)>,
    /// Recompute the modal stage every run (for benchmarks).
    pub no_cache: bool,
}

/// The stages before the ODE: forces, stopping, friction and the block model.
#[derive(Clone, Debug)]
pub struct Setup {
    /// Eqs. (1)–(7).
    pub brake: BrakeForces,
    /// Eqs. (1)–(7) as printed.
    pub brake_as_printed: BrakeForces,
    /// Table 4, two readings.
    pub stopping: Stopping,
    /// Friction summary.
    pub friction: FrictionSummary,
    /// Eq. (8) in SI units.
    pub model: BlockModel,
    /// Simulated time [s].
    pub duration_s: f64,
    /// Normal force [kN].
    pub normal_force_kn: f64,
    /// Solver options.
    pub options: Options,
}

/// Validates the scenario and builds everything the ODE stage needs.
pub fn setup(s: &Scenario) -> Result<Setup, Error> {
    s.validate()?;
    let brake = brake::compute(s);
    let brake_as_printed = brake::paper_literal(s);
    let stopping = stopping::compute(s, &brake);
    let decel = s
        .deceleration_m_s2
        .unwrap_or(stopping.basis_deceleration_m_s2);
    let v0 = s.initial_speed_kmh / 3.6;
    let duration_s = s.duration_s.unwrap_or(v0 / decel);
    let n = duration_s * s.sample_rate_hz;
    if n > MAX_SAMPLES as f64 {
        return Err(ScenarioError::TooManySamples {
            samples: n,
            max: MAX_SAMPLES,
        }
        .into());
    }
    let normal_force_kn = s.normal_force_kn.unwrap_or(brake.block_force_actual_kn);
    let law = FrictionLaw::from_scenario(s);
    // μ(v) is monotonic in v at a fixed force: its extremes over the braking are at
    // standstill and at the initial speed.
    for v_kmh in [0.0, s.initial_speed_kmh] {
        let mu = law.mu(normal_force_kn, v_kmh);
        if !(mu > 0.0 && mu <= 2.0) {
            return Err(ScenarioError::FrictionOutOfRange {
                mu,
                v_kmh,
                normal_force_kn,
            }
            .into());
        }
    }
    let friction = FrictionSummary::new(&law, normal_force_kn, s.initial_speed_kmh);
    let model = BlockModel {
        mass_kg: s.block_mass_kg,
        damping_ns_m: s.damping_ns_m(),
        stiffness_n_m: s.stiffness_n_m,
        normal_force_n: normal_force_kn * 1000.0,
        law: law.at_force(normal_force_kn),
        v0_m_s: v0,
        decel_m_s2: decel,
        speed: s.friction_speed,
    };
    let options = Options {
        rtol: s.rtol,
        atol: s.atol,
        max_steps: s.max_steps,
        ..Options::default()
    };
    Ok(Setup {
        brake,
        brake_as_printed,
        stopping,
        friction,
        model,
        duration_s,
        normal_force_kn,
        options,
    })
}

/// Runs the chain once.
pub fn run(s: &Scenario) -> Result<Results, Error> {
    Engine::default().run(s)
}

impl Engine {
    /// An engine that recomputes every stage on every run (for benchmarks).
    pub fn uncached() -> Self {
        Engine {
            no_cache: true,
            ..Engine::default()
        }
    }

    /// Runs the chain.
    pub fn run(&mut self, s: &Scenario) -> Result<Results, Error> {
        self.run_timed(s, &|| 0.0).map(|(r, _)| r)
    }

    /// Runs the chain, timing each stage with `now` (milliseconds from any origin).
    pub fn run_timed(
        &mut self,
        s: &Scenario,
        now: &dyn Fn() -> f64,
    ) -> Result<(Results, StageTimes), Error> {
        let t0 = now();
        let Setup {
            brake,
            brake_as_printed,
            stopping,
            friction,
            model,
            duration_s: duration,
            normal_force_kn: normal_kn,
            options: opts,
        } = setup(s)?;
        let t1 = now();
        let motion = block::simulate(&model, duration, s.sample_rate_hz, &opts)?;
        let t2 = now();

        let signal = match s.spectrum_signal {
            SpectrumSignal::BlockVelocity => &motion.series.ydot_m_s,
            SpectrumSignal::RelativeVelocity => &motion.series.v_rel_m_s,
            SpectrumSignal::FrictionForce => &motion.series.friction_n,
        };
        let spectrum = self.analyser.analyse(signal, s.sample_rate_hz)?;
        let t3 = now();

        let key = ModalKey::of(s);
        let (modes, convergence) = match &self.modal {
            Some((k, m, c)) if *k == key && !self.no_cache => (m.clone(), c.clone()),
            _ => {
                let m = modal::modes(s)?;
                let c = modal::convergence(s);
                self.modal = Some((key, m.clone(), c.clone()));
                (m, c)
            }
        };
        let t4 = now();

        let response = response(&model, &motion, &spectrum, s, duration, normal_kn);
        let excitations = excitations(&response, &spectrum);
        let resonance = resonance::table(
            &excitations,
            &modes,
            response.damping_ratio,
            s.resonance_margin_percent,
        );
        let mut results = Results {
            scenario: s.clone(),
            brake,
            brake_as_printed,
            stopping,
            friction,
            response,
            spectrum,
            modes,
            convergence,
            excitations,
            resonance,
            reproduction: Vec::new(),
            notes: Vec::new(),
            series: motion.series,
        };
        results.reproduction = paper::reproduction(&results);
        results.notes = paper::notes(&results);
        let t5 = now();
        let times = StageTimes {
            brake_ms: t1 - t0,
            ode_ms: t2 - t1,
            spectrum_ms: t3 - t2,
            modal_ms: t4 - t3,
            resonance_ms: t5 - t4,
            total_ms: t5 - t0,
        };
        Ok((results, times))
    }
}

fn response(
    m: &BlockModel,
    motion: &Motion,
    sp: &Reading,
    s: &Scenario,
    duration: f64,
    normal_kn: f64,
) -> Response {
    let z = m.damping_ratio();
    let fold = |v: &[f64], f: fn(f64, f64) -> f64, init: f64| v.iter().copied().fold(init, f);
    let mut min_vrel = fold(&motion.series.v_rel_m_s, f64::min, f64::INFINITY);
    if motion.sticks {
        min_vrel = min_vrel.min(0.0);
    }
    let max_v = motion
        .series
        .ydot_m_s
        .iter()
        .fold(0.0f64, |a, v| a.max(v.abs()));
    Response {
        natural_frequency_hz: m.natural_frequency_hz(),
        damped_frequency_hz: if z < 1.0 {
            m.natural_frequency_hz() * (1.0 - z * z).sqrt()
        } else {
            0.0
        },
        damping_ratio: z,
        damping_ns_m: m.damping_ns_m,
        critical_damping_ns_m: 2.0 * (m.stiffness_n_m * m.mass_kg).sqrt(),
        normal_force_kn: normal_kn,
        deceleration_m_s2: m.decel_m_s2,
        duration_s: duration,
        spectrum_signal: s.spectrum_signal,
        resolution_hz: sp.resolution_hz,
        raw_peak_hz: sp.raw_peak.freq_hz,
        raw_peak_in_first_bin: sp.raw_peak_in_first_bin,
        peak_hz: sp.peaks.first().map(|p| p.freq_hz),
        peak_is_drift: sp.peaks.first().is_some_and(|p| p.drift),
        min_relative_velocity_m_s: if min_vrel.is_finite() { min_vrel } else { 0.0 },
        max_block_velocity_m_s: max_v,
        sticks: motion.sticks,
        stick_time_s: motion.stick_time_s,
        end_time_s: motion.end_time_s,
        steps_accepted: motion.stats.accepted,
        steps_rejected: motion.stats.rejected,
        rhs_evaluations: motion.stats.rhs_evaluations,
        samples: motion.series.len(),
        stiff_since_s: motion.stats.stiff_since_s,
    }
}

fn excitations(r: &Response, sp: &Reading) -> Vec<Excitation> {
    let mut out = vec![Excitation {
        label: "block natural frequency".into(),
        hz: r.natural_frequency_hz,
    }];
    for (i, p) in sp.peaks.iter().enumerate() {
        for h in 1..=4u32 {
            let drift = if p.drift { " (drift)" } else { "" };
            let label = if h == 1 {
                format!("analysed peak {}{drift}", i + 1)
            } else {
                format!("analysed peak {}{drift} ×{h}", i + 1)
            };
            out.push(Excitation {
                label,
                hz: p.freq_hz * f64::from(h),
            });
        }
    }
    out.push(Excitation {
        label: "raw peak (paper's reading)".into(),
        hz: sp.raw_peak.freq_hz,
    });
    out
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
    fn of(mut v: Vec<f64>) -> Self {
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
    /// Resonance table, reproduction and notes.
    pub resonance: Timing,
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
    /// Uniform samples.
    pub samples: usize,
}

/// Runs the chain `repeat` times (after one warm-up run) and times it with `now` [ms].
pub fn bench(s: &Scenario, repeat: usize, now: &dyn Fn() -> f64) -> Result<BenchReport, Error> {
    let repeat = repeat.max(1);
    let mut cold = Engine::uncached();
    let (first, _) = cold.run_timed(s, now)?;
    let mut times = Vec::with_capacity(repeat);
    for _ in 0..repeat {
        times.push(cold.run_timed(s, now)?.1);
    }
    let mut warm = Engine::default();
    warm.run(s)?;
    let mut cached = Vec::with_capacity(repeat);
    for _ in 0..repeat {
        cached.push(warm.run_timed(s, now)?.1.total_ms);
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
            resonance: pick(|t| t.resonance_ms),
        },
        steps_accepted: first.response.steps_accepted,
        steps_rejected: first.response.steps_rejected,
        rhs_evaluations: first.response.rhs_evaluations,
        samples: first.response.samples,
    })
}
