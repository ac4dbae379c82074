//! What a run produces: the stages' outputs ([`Computed`]) and, on top, the paper's
//! reproduction table and notes ([`Results`]). Types only; [`crate::engine`] fills
//! them and [`crate::paper`] reads the computed part.

use serde::Serialize;

use crate::scenario::Scenario;
use crate::scenario::SpectrumSignal;
use numerics::series::Series;
use numerics::spectrum::Reading;
use numerics::stft::{RidgePoint, Spectrogram};
use physics::block::stability::Stability;
use physics::block::RingDown;
use physics::brake::BrakeForces;
use physics::contact::{BlockColumn, Phase};
use std::sync::Arc;

use crate::error::Error;
use physics::friction::FrictionSummary;
use physics::modal::{Compensator, ConvergencePoint, Mode};
use physics::resonance::{Excitation, Row};
use physics::stopping::Stopping;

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
    /// The raw peak holds round-off only: the signal is constant to rounding
    /// ([`numerics::spectrum::ROUND_OFF_FRACTION`] of its level), so it has no frequency.
    pub raw_peak_round_off: bool,
    /// Largest analysed peak of the selected signal [Hz], if any.
    pub peak_hz: Option<f64>,
    /// That peak has fewer than five periods in the record (slow drift).
    pub peak_is_drift: bool,
    /// Smallest v_rel over the run [m/s].
    pub min_relative_velocity_m_s: f64,
    /// Largest |ẏ| over the run [m/s].
    pub max_block_velocity_m_s: f64,
    /// Largest |ẏ − ẏ_qs(t)| over the run [m/s]: the block's vibration about its
    /// quasi-static creep ẏ_qs = N a μ'(v_w)/k, the stability map's amplitude reading
    /// (`max_block_velocity_m_s` also holds the creep).
    pub vibration_amplitude_m_s: f64,
    /// When v_rel is least [s].
    pub min_relative_velocity_time_s: f64,
    /// v_rel reached zero at least once: with `contact = stick-slip` the block then
    /// sticks and the run carries on (see `stick_count`); with `stop-at-stick` (the
    /// paper's model, which has no stick phase) the run ends there.
    pub sticks: bool,
    /// The instant of the first stick [s] (a time, not a duration: the total time in
    /// stick is `stick_total_s`; the same as `first_stick_s`).
    pub stick_time_s: Option<f64>,
    /// When the wheel stops, v₀/a [s] (may lie beyond the record; `None` for a wheel at
    /// constant speed).
    pub wheel_stop_s: Option<f64>,
    /// The wheel's speed at the first stick [m/s].
    pub wheel_speed_at_first_stick_m_s: Option<f64>,
    /// v_rel reached zero while the wheel still turned faster than twice the block's
    /// quasi-static velocity and than the speed it loses in one sample interval, a/f_s:
    /// the vibration, not the end of the stop, brought the block to the wheel's speed.
    /// (At the end of every stop v_rel reaches zero when the wheel's speed falls to the
    /// block's quasi-static velocity: that is not a stick.)
    pub sticks_while_turning: bool,
    /// The block's quasi-static velocity ẏ_qs where v_rel is least or reaches zero [m/s].
    pub quasi_static_velocity_m_s: f64,
    /// The start-up ring-down of the block velocity, measured from the time series.
    pub ring_down: Option<RingDown>,
    /// DOPRI5's stability limit on h·|λ| along the direction of the block's eigenvalues [-].
    pub stability_h_lambda: f64,
    /// The largest step DOPRI5 is stable at for the block's eigenvalues [s].
    pub stable_step_s: Option<f64>,
    /// End of the record [s].
    pub end_time_s: f64,
    /// Accepted ODE steps.
    pub steps_accepted: u32,
    /// Rejected ODE steps.
    pub steps_rejected: u32,
    /// RHS evaluations.
    pub rhs_evaluations: u32,
    /// Exact steps of the phases the model declares linear (no RHS, no rejection).
    pub exact_steps: u32,
    /// Of the exact steps, those beyond one per output interval (the step budget
    /// counts them) [-].
    pub exact_substeps: u32,
    /// Where the exact step, taken by `integrator = auto`, had used the step budget in
    /// sub-steps and the run was redone with DOPRI5, if it was [s].
    pub exact_switch_s: Option<f64>,
    /// Phase changes the event search missed and the driver's invariant net caught
    /// (located on the dense output and fired late) [-]; 0 on a sound run.
    pub events_recovered: u32,
    /// Samples that break the contact's invariants (friction along the slide, a stick
    /// beyond μ_s N) [-]; 0 on a sound run, and no verdict rests on a record with any.
    pub invariant_violations: usize,
    /// Uniform samples.
    pub samples: usize,
    /// From when the step size was held by stability (stiff), if it was [s].
    pub stiff_since_s: Option<f64>,
    /// Where DOPRI5, held by its stability limit, had used the step budget, if it did
    /// and `integrator = auto` redid the run with RODAS4 [s].
    pub stiff_switch_s: Option<f64>,
    /// RODAS4 took the phases no exact step took (`integrator = stiff`, a switch, or a
    /// model that declares itself stiff, as LuGre at brake scale does).
    pub rodas4: bool,
    /// Stick intervals in the record [-].
    pub stick_count: usize,
    /// Time spent in stick [s].
    pub stick_total_s: f64,
    /// Start of the first stick [s], `None` if the block never sticks.
    pub first_stick_s: Option<f64>,
}

/// Everything the stages compute, before the paper's layer reads it.
#[derive(Clone, Debug, Serialize)]
pub struct Computed {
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
    /// Both spectrum readings of the selected signal (shared with the engine's cache).
    pub spectrum: Arc<Reading>,
    /// Compensator modes under its axial load, ascending (no bending modes when it
    /// buckles).
    pub modes: Vec<Mode>,
    /// Mesh convergence of the first two bending modes.
    pub convergence: Vec<ConvergencePoint>,
    /// The compensator as a part: mount, load, buckling, stress, profile, variants.
    pub compensator: CompensatorReport,
    /// Frequencies checked against the modes.
    pub excitations: Vec<Excitation>,
    /// Every excitation against every mode.
    pub resonance: Vec<Row>,
    /// The record's slip and stick intervals, in time order.
    pub phases: Vec<PhaseSpan>,
    /// Frozen-speed stability of sliding along the braking (`None` if it cannot be
    /// computed for this scenario).
    pub stability: Staged<Stability>,
    /// The short-time spectrum's parameters and ridge (`None` for a record shorter
    /// than two windows).
    pub spectrogram: Staged<SpectrogramSummary>,
    /// The mode-coupling model (`model = mode-coupling`), else `None`.
    pub mode_coupling: Staged<ModeCouplingReport>,
    /// LuGre's laboratory experiments at the block's N and m (`material = lugre`),
    /// else `None`.
    pub lugre: Staged<Arc<physics::friction::lugre_lab::Laboratory>>,
    /// The whole short-time spectrum (not in the JSON report).
    #[serde(skip)]
    pub spectrogram_grid: Option<Arc<Spectrogram>>,
    /// The uniform time series (not in the JSON report).
    #[serde(skip)]
    pub series: Arc<Series<BlockColumn>>,
    /// The tread's motion the block rubbed on (not in the JSON report: its speed and
    /// deceleration are in `response`).
    #[serde(skip)]
    pub wheel: physics::wheel::WheelMotion,
}

/// A block as a 1-DOF oscillator: mass, stiffness and √(k/m)/2π.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct BlockOneDof {
    /// Mass m [kg].
    pub mass_kg: f64,
    /// Stiffness k [N/m].
    pub stiffness_n_m: f64,
    /// Undamped natural frequency √(k/m)/2π [Hz].
    pub natural_frequency_hz: f64,
}

impl BlockOneDof {
    /// The oscillator of mass `mass_kg` [kg] on stiffness `stiffness_n_m` [N/m].
    pub fn of(mass_kg: f64, stiffness_n_m: f64) -> Self {
        BlockOneDof {
            mass_kg,
            stiffness_n_m,
            natural_frequency_hz: (stiffness_n_m / mass_kg).sqrt() / std::f64::consts::TAU,
        }
    }
}

/// The JSON's `compensator`: the modal stage's report with the block's two mounts and
/// the rigging's force beside it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CompensatorReport {
    /// Buckling, stress, loaded and unloaded frequencies, coupled mode, variants.
    #[serde(flatten)]
    pub analysis: Compensator,
    /// The block on its own spring: the scenario's m and k (the paper's Table 5).
    pub spring_mount: BlockOneDof,
    /// What the block model (Eq. 8) uses: `spring_mount`, or with `mount = rod-tip` the
    /// coupled mode's modal mass and stiffness.
    pub block_model: BlockOneDof,
    /// Force in the rod line of one lever that the brake chain implies [kN], a hint for
    /// `compensator_axial_force_kn` (see [`physics::brake::BrakeForces::rod_line_force_kn`]).
    pub rod_line_force_kn: f64,
}

/// The contact's phase as the JSON names it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum PhaseKind {
    /// Sliding.
    Slip,
    /// Sticking.
    Stick,
    /// Out of contact (the mode-coupling block in flight).
    Separated,
}

/// A maximal interval of one contact phase.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PhaseSpan {
    /// Slip, stick or separated.
    pub kind: PhaseKind,
    /// For slip, the sign of v_rel (+1: the tread is faster than the block); 0 in stick.
    pub direction: i8,
    /// Start [s].
    pub start_s: f64,
    /// End [s].
    pub end_s: f64,
}

impl PhaseSpan {
    /// The span of a run's phase interval.
    pub fn of(p: &numerics::events::PhaseInterval<Phase>) -> PhaseSpan {
        let (kind, direction) = match p.kind {
            Phase::Slip { direction } => (PhaseKind::Slip, direction),
            Phase::Stick => (PhaseKind::Stick, 0),
            Phase::Separated => (PhaseKind::Separated, 0),
        };
        PhaseSpan {
            kind,
            direction,
            start_s: p.start_s,
            end_s: p.end_s,
        }
    }
}

/// A stage's output in the results, or why it is not there. In the JSON a stage that
/// is not there is `null`, as before; the page can say why.
#[derive(Clone, Debug, PartialEq)]
pub enum Staged<T> {
    /// Computed.
    Done(T),
    /// Not computed: the view these results are for does not show it (the CLI and the
    /// JSON compute every stage the scenario has).
    NotNeeded,
    /// The stage failed; the error says why and what to change.
    Failed(Error),
}

impl<T> Staged<T> {
    /// The output, if computed.
    pub fn as_ref(&self) -> Option<&T> {
        match self {
            Staged::Done(v) => Some(v),
            _ => None,
        }
    }

    /// The stage's error, if it failed.
    pub fn error(&self) -> Option<&Error> {
        match self {
            Staged::Failed(e) => Some(e),
            _ => None,
        }
    }

    /// The stage's result as an option, its error dropped (the caller has said why
    /// elsewhere).
    pub fn done(self) -> Option<T> {
        match self {
            Staged::Done(v) => Some(v),
            _ => None,
        }
    }

    /// Whether it was computed.
    pub fn is_done(&self) -> bool {
        matches!(self, Staged::Done(_))
    }
}

impl<T> From<Result<T, Error>> for Staged<T> {
    fn from(r: Result<T, Error>) -> Self {
        match r {
            Ok(v) => Staged::Done(v),
            Err(e) => Staged::Failed(e),
        }
    }
}

impl<T: Serialize> Serialize for Staged<T> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Staged::Done(v) => v.serialize(s),
            _ => s.serialize_none(),
        }
    }
}

/// The short-time spectrum in the JSON report: its parameters and its ridge.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SpectrogramSummary {
    /// Window length [s].
    pub window_s: f64,
    /// Hop between frames [s].
    pub hop_s: f64,
    /// Bin spacing [Hz].
    pub bin_hz: f64,
    /// The dominant frequency of each frame.
    pub ridge: Vec<RidgePoint>,
}

/// The mode-coupling model's analysis at the scenario's μ and its time response.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ModeCouplingReport {
    /// μ at the wheel speed [-].
    pub mu: f64,
    /// The linearised stiffness matrix K(μ), row-major [N/m].
    pub stiffness_matrix_n_m: [[f64; 2]; 2],
    /// Where the two undamped frequencies merge (closed form) [-].
    pub mu_critical_undamped: Option<f64>,
    /// Where max Re λ first crosses 0 with the damping (bisection to 10⁻⁸; where the
    /// growth crosses zero slowly, to 10⁻¹² |λ| over its slope:
    /// [`physics::mode_coupling::ModeCouplingInput::mu_critical`]) [-],
    /// searched over every μ a scenario accepts (0 to `mu_constant`'s maximum, 2);
    /// `None`: stable throughout.
    pub mu_critical: Option<f64>,
    /// The damping lowers μ_crit below the undamped value (Hoffmann & Gaul 2003).
    pub damping_destabilises: bool,
    /// The four eigenvalues of the state matrix at μ.
    pub eigenvalues: [physics::mode_coupling::Eigen; 4],
    /// max Re λ at μ [1/s].
    pub max_growth_rate_1_s: f64,
    /// The growth rate fitted to the nonlinear run's envelope while small [1/s].
    pub measured_growth_rate_1_s: Option<f64>,
    /// When the block first left the tread in the run [s].
    pub contact_lost_s: Option<f64>,
    /// When it first stuck [s].
    pub first_stick_s: Option<f64>,
    /// Stick intervals in the run (`None` without a run).
    pub stick_count: Option<usize>,
    /// Share of the run in stick [-].
    pub stick_fraction: Option<f64>,
    /// Share of the run out of contact [-].
    pub separated_fraction: Option<f64>,
    /// Why the time response is missing, if it is.
    pub response_error: Option<String>,
    /// The eigenvalues over μ on the friction slider's range.
    pub locus: Vec<physics::mode_coupling::LocusPoint>,
    /// The nonlinear run from a small disturbance (not in the JSON report).
    #[serde(skip)]
    pub response: Option<physics::mode_coupling::CouplingResponse>,
}

/// One printed number against the computed one.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ReproRow {
    /// Where in the paper.
    pub source: &'static str,
    /// What it is.
    pub quantity: &'static str,
    /// Unit.
    pub unit: &'static str,
    /// As printed.
    pub paper: f64,
    /// brakevib, current scenario.
    pub computed: f64,
    /// (computed − paper) / paper [%].
    pub deviation_percent: f64,
    /// Why they differ (empty when they agree within the paper's rounding).
    pub reason: String,
}

/// A short explanation shown beside the results.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Note {
    /// Stable id (also the `data-testid` suffix in the web page).
    pub id: &'static str,
    /// Heading.
    pub title: &'static str,
    /// Text with the current numbers.
    pub text: String,
}

/// A run's results: what the stages computed, the paper's printed numbers against
/// them, and the notes that explain the difference. Reads like [`Computed`] (it
/// dereferences to it); the JSON report is one flat object.
#[derive(Clone, Debug, Serialize)]
pub struct Results {
    /// The stages' outputs.
    #[serde(flatten)]
    pub computed: Computed,
    /// The paper's printed numbers against brakevib's.
    pub reproduction: Vec<ReproRow>,
    /// Explanations that depend on the numbers.
    pub notes: Vec<Note>,
}

impl std::ops::Deref for Results {
    type Target = Computed;
    fn deref(&self) -> &Computed {
        &self.computed
    }
}

/// The number key `spec` shows for scenario `s`: its own value, or the value derived
/// from other stages (`auto`, or the damping given the other way) where results are at
/// hand; `None` for a choice.
pub fn shown_value(
    spec: &crate::scenario::KeySpec,
    s: &crate::scenario::Scenario,
    r: Option<&Results>,
) -> Option<f64> {
    use crate::scenario::{Derived, Value};
    match (spec.get)(s) {
        Value::Real(x) => Some(x),
        Value::Count(n) => Some(f64::from(n)),
        Value::Choice(_) | Value::Text(_) => None,
        Value::Auto | Value::Absent => match spec.derived? {
            // With results at hand, the block model's own: with `mount = rod-tip` its
            // m and k are the coupled mode's, not the scenario's.
            Derived::DampingRatio => {
                Some(r.map_or_else(|| s.damping_ratio(), |r| r.response.damping_ratio))
            }
            Derived::DampingCoefficient => {
                Some(r.map_or_else(|| s.damping_ns_m(), |r| r.response.damping_ns_m))
            }
            Derived::Deceleration => r.map(|r| r.response.deceleration_m_s2),
            Derived::Duration => r.map(|r| r.response.duration_s),
            Derived::NormalForce => r.map(|r| r.response.normal_force_kn),
            Derived::SpectrogramWindow => {
                r.and_then(|r| r.spectrogram.as_ref()).map(|g| g.window_s)
            }
        },
    }
}
