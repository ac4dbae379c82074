//! The whole chain: scenario in, results out.

use serde::Serialize;

use crate::error::{Error, ScenarioError};
use crate::inputs;
use crate::paper;
use crate::results::{BlockOneDof, CompensatorReport, Computed, Response, Results};
use crate::results::{PhaseSpan, SpectrogramSummary};
use crate::scenario::{Scenario, MAX_SAMPLES};
use numerics::events::{self as models, Run};
use numerics::ode::{self, Options};
use numerics::spectrum::{Analyser, Reading};
use numerics::stft::{SpectrogramInput, Stft};
use physics::block::{self, BlockModel};
use physics::brake::{self, BrakeForces};
use physics::contact::{BlockColumn, Phase};
use physics::friction::FrictionSummary;
use physics::modal::{self, Analysis, ModalInput, ModeKind, Mount};
use physics::resonance::{self, Excitation, Force, Source, MAX_HARMONIC, MIN_RELATIVE_AMPLITUDE};
use physics::stopping::{self, Stopping};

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

/// Runs the chain, keeping FFT plans and the last modal results between runs.
#[derive(Debug, Default)]
pub struct Engine {
    analyser: Analyser,
    stft: Stft,
    /// The last modal results, keyed by the inputs that made them (the beam's and, with
    /// `compensator_model = solid`, the solid's).
    modal: Option<(ModalKey, Analysis)>,
}

/// What the modal stage's results depend on.
type ModalKey = (ModalInput, Option<modal::SolidInput>);

fn modal_key(s: &Scenario) -> ModalKey {
    (inputs::modal(s), inputs::solid_if_selected(s))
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
    /// The block on its own spring (the scenario's m and k) and, with `mount = rod-tip`,
    /// the coupled mode's m and k that the model uses instead.
    pub spring_mount: BlockOneDof,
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
    let rigging = inputs::brake(s);
    let brake = brake::compute(&rigging);
    let brake_as_printed = brake::paper_literal(&rigging);
    let stopping = stopping::compute(&inputs::stopping(s), &brake);
    let decel = s
        .deceleration_m_s2
        .unwrap_or(stopping.basis_deceleration_m_s2);
    let duration_s = s.duration_s.unwrap_or(s.initial_speed_kmh / 3.6 / decel);
    let n = duration_s * s.sample_rate_hz;
    if n > MAX_SAMPLES as f64 {
        return Err(ScenarioError::TooManySamples {
            samples: n,
            max: MAX_SAMPLES,
        }
        .into());
    }
    let normal_force_kn = s.normal_force_kn.unwrap_or(brake.block_force_actual_kn);
    let curve = inputs::friction_curve(s, normal_force_kn);
    // μ(v) is monotonic in v at a fixed force (Karwatzki; Stribeck without a viscous
    // term): its extremes over the braking are at standstill and at the initial speed.
    for v_kmh in [0.0, s.initial_speed_kmh] {
        let mu = curve.mu(v_kmh / 3.6);
        if !(mu > 0.0 && mu <= 2.0) {
            return Err(ScenarioError::FrictionOutOfRange {
                mu,
                v_kmh,
                normal_force_kn,
            }
            .into());
        }
    }
    let friction = FrictionSummary::of_curve(&curve, normal_force_kn, s.initial_speed_kmh);
    let spring_mount = BlockOneDof::of(s.block_mass_kg, s.stiffness_n_m);
    let mount = match s.mount {
        Mount::Spring => spring_mount,
        Mount::RodTip => {
            let key = inputs::modal(s);
            match modal::coupled_mode(&key)? {
                Some(c) => BlockOneDof::of(c.modal_mass_kg, c.modal_stiffness_n_m),
                None => {
                    return Err(Error::RodTipBuckled {
                        axial_force_kn: s.compensator_axial_force_kn,
                        buckling_load_kn: modal::buckling_load_n(&key)? / 1000.0,
                    })
                }
            }
        }
    };
    let model = inputs::block(
        s,
        normal_force_kn,
        decel,
        mount.mass_kg,
        mount.stiffness_n_m,
    );
    let options = inputs::solver(s);
    Ok(Setup {
        brake,
        brake_as_printed,
        stopping,
        friction,
        model,
        spring_mount,
        duration_s,
        normal_force_kn,
        options,
    })
}

/// What a run will cost, estimated before it starts (so that the page can ask before a
/// run that would block it).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct CostEstimate {
    /// ODE steps (accepted and rejected) expected, at most the budget [-].
    pub ode_steps: f64,
    /// Uniform samples [-].
    pub samples: f64,
    /// Beam elements [-].
    pub elements: u32,
    /// The modal results of the last run can be reused.
    pub modal_cached: bool,
    /// Estimated wall time on the reference machine (native, 2 cores) [ms].
    pub native_ms: f64,
}

/// Cost coefficients of [`Engine::estimate`], from `brakevib bench` on this project's
/// 2-core machine (README, Performance): ODE time per step [ms] …
pub const COST_MS_PER_STEP: f64 = 1.4e-4;
/// … resampling and named columns, both spectra and the spectrogram per sample [ms] …
pub const COST_MS_PER_SAMPLE: f64 = 1.6e-4;
/// … the stability stage along the stop and the notes, per run [ms] …
pub const COST_MS_FIXED: f64 = 3.0;
/// … the modal stage's fixed part (8 modes, the convergence series, the buckling load,
/// the coupled block mode and the comparison variants; 2.4 ms min at 40 elements on a
/// loaded machine) [ms] …
pub const COST_MS_MODAL: f64 = 1.5;
/// … and its part per beam element (three banded eigenproblems of 2 DOF per node:
/// modes, buckling, coupled mode; 199 ms min at 5000 elements) [ms] …
pub const COST_MS_PER_ELEMENT: f64 = 0.04;
/// … and with `compensator_model = solid` the solid's per stored matrix entry, summed
/// over the run's mesh and the coarser meshes of its convergence series
/// ([`modal::estimated_entries`]). Measured with `brakevib bench` (opt-level 2, 2 shared
/// cores), 30 × 290 mm to 6 kHz, modal stage less the beam's 4.6 ms: 8.4 ms min / 12 ms
/// median at 5 mm (2.1·10⁵ entries with the series: 14.6 ms estimated), 30 ms min /
/// 46 ms median at 3 mm (5.8·10⁵: 40.5 ms estimated) [ms].
pub const COST_MS_PER_SOLID_ENTRY: f64 = 7.0e-5;
/// Steps per period of the block's vibration that DOPRI5 takes at rtol = 10⁻⁶ (3412
/// accepted + 344 rejected over 319 periods for the paper preset: 11.8) [-].
pub const STEPS_PER_PERIOD: f64 = 11.8;

/// Runs the chain once.
pub fn run(s: &Scenario) -> Result<Results, Error> {
    Engine::default().run(s)
}

impl Engine {
    /// Forgets the kept modal results, so that the next run computes every stage.
    pub fn forget_modes(&mut self) {
        self.modal = None;
    }

    /// Estimates what [`Engine::run`] of `s` will cost, without running it.
    ///
    /// ```text
    /// steps = min(max_steps, max(T·f_n·11.8·(10⁻⁶/rtol)^(1/5),  T·|λ|max / r_stab))
    /// ms    = 1.4e-4·steps + 1.6e-4·samples + 3
    ///         + [1.5 + 0.04·elements + 7e-5·solid entries unless cached]
    /// ```
    /// with T the simulated time up to the wheel's stop, the first term the accuracy-bound
    /// step count (5th order: h ∝ rtol^(1/5)) and the second the stability-bound one
    /// ([`numerics::ode::stability_radius`]). It errs high for a ring-down that dies early.
    pub fn estimate(&self, s: &Scenario) -> Result<CostEstimate, Error> {
        let st = setup(s)?;
        let m = &st.model;
        let t = st.duration_s.min(m.wheel_stop_s());
        let eig = m.eigenvalues();
        let lambda = eig.iter().map(|(re, im)| re.hypot(*im)).fold(0.0, f64::max);
        let r = ode::stability_radius(eig[0].1.abs().atan2(eig[0].0));
        let accuracy = t * m.natural_frequency_hz() * STEPS_PER_PERIOD * (1e-6 / s.rtol).powf(0.2);
        let stability = t * lambda / r.max(1e-3);
        let ode_steps = accuracy.max(stability).min(f64::from(s.max_steps));
        let samples = (st.duration_s * s.sample_rate_hz).floor().max(1.0);
        // The mode-coupling run: ≈ 30 steps per period of its stiffest mode at rtol 1e-8
        // over min(1 s, the record), within the step budget.
        let coupling_steps = if s.model == crate::scenario::ModelKind::ModeCoupling {
            let w =
                ((s.mc_k1_n_m + s.mc_k2_n_m + s.mc_contact_stiffness_n_m) / s.mc_mass_kg).sqrt();
            (30.0 * st.duration_s.min(1.0) * w / std::f64::consts::TAU).min(f64::from(s.max_steps))
        } else {
            0.0
        };
        let ode_steps = ode_steps + coupling_steps;
        let key = modal_key(s);
        let modal_cached = self.modal.as_ref().is_some_and(|(k, _)| *k == key);
        let solid_ms = key.1.as_ref().map_or(0.0, |i| {
            COST_MS_PER_SOLID_ENTRY * modal::estimated_entries(i)
        });
        let modal_ms = if modal_cached {
            0.0
        } else {
            COST_MS_MODAL + COST_MS_PER_ELEMENT * f64::from(s.elements) + solid_ms
        };
        Ok(CostEstimate {
            ode_steps,
            samples,
            elements: s.elements,
            modal_cached,
            native_ms: COST_MS_PER_STEP * ode_steps
                + COST_MS_PER_SAMPLE * samples
                + COST_MS_FIXED
                + modal_ms,
        })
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
            spring_mount,
            duration_s: duration,
            normal_force_kn: normal_kn,
            options: opts,
        } = setup(s)?;
        let t1 = now();
        let motion = models::simulate(
            &inputs::oscillator(s, &model),
            duration,
            s.sample_rate_hz,
            &opts,
        )?;
        let t2 = now();

        let spectrum = self
            .analyser
            .analyse(signal_of(&motion, s), s.sample_rate_hz)?;
        let t3 = now();

        let key = modal_key(s);
        let analysis = match &self.modal {
            Some((k, a)) if *k == key => a.clone(),
            _ => {
                let a = modal::analyse_model(&key.0, key.1.as_ref())?;
                self.modal = Some((key, a.clone()));
                a
            }
        };
        let Analysis {
            modes,
            convergence,
            compensator,
        } = analysis;
        let t4 = now();

        // σ of steady sliding at the start (the friction slope included), the model's
        // rate for the start-up vibration's envelope.
        let sigma0 = inputs::stability(s, &model, duration).growth_rate_at_time_1_s(0.0);
        let response = response(&model, &motion, &spectrum, s, duration, normal_kn, sigma0);
        let excitations = excitations(&response, &spectrum);
        // With the block at the rod's tip, the first bending mode is the block's own
        // vibration (its model is that mode): it is not checked against itself.
        let checked: Vec<modal::Mode> = modes
            .iter()
            .filter(|m| !(s.mount == Mount::RodTip && m.kind == ModeKind::Bending && m.order == 1))
            .cloned()
            .collect();
        let resonance = resonance::table(
            &excitations,
            &checked,
            s.compensator_damping_ratio,
            s.resonance_margin_percent,
        );
        let compensator = CompensatorReport {
            block_model: BlockOneDof::of(model.mass_kg, model.stiffness_n_m),
            spring_mount,
            rod_line_force_kn: brake.rod_line_force_kn,
            analysis: compensator,
        };
        let phases: Vec<PhaseSpan> = motion
            .phases
            .iter()
            .map(|p| match p.kind {
                Phase::Slip { direction } => PhaseSpan {
                    kind: "slip",
                    direction,
                    start_s: p.start_s,
                    end_s: p.end_s,
                },
                Phase::Stick | Phase::Separated => PhaseSpan {
                    kind: if p.kind == Phase::Stick {
                        "stick"
                    } else {
                        "separated"
                    },
                    direction: 0,
                    start_s: p.start_s,
                    end_s: p.end_s,
                },
            })
            .collect();
        let stability =
            physics::block::stability::stability(&inputs::stability(s, &model, duration)).ok();
        let mut window =
            SpectrogramInput::default_for(duration, model.natural_frequency_hz(), s.sample_rate_hz);
        if let Some(w) = s.spectrogram_window_s {
            window.window_s = w;
        }
        window.overlap = s.spectrogram_overlap;
        let grid = self.stft.compute(signal_of(&motion, s), &window).ok();
        let spectrogram = grid.as_ref().map(|g| SpectrogramSummary {
            window_s: g.window_s,
            hop_s: g.hop_s,
            bin_hz: g.bin_hz,
            ridge: g.ridge.clone(),
        });
        let mode_coupling = (s.model == crate::scenario::ModelKind::ModeCoupling)
            .then(|| mode_coupling_report(s, model.wheel, duration));
        let computed = Computed {
            scenario: s.clone(),
            brake,
            brake_as_printed,
            stopping,
            friction,
            response,
            spectrum,
            modes,
            convergence,
            compensator,
            excitations,
            resonance,
            phases,
            stability,
            spectrogram,
            spectrogram_grid: grid,
            mode_coupling,
            series: motion.series,
            wheel: model.wheel,
        };
        let (reproduction, notes) = paper::annotate(&computed);
        let results = Results {
            computed,
            reproduction,
            notes,
        };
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
    motion: &Run<Phase, BlockColumn>,
    sp: &Reading,
    s: &Scenario,
    duration: f64,
    normal_kn: f64,
    sigma0_1_s: f64,
) -> Response {
    let z = m.damping_ratio();
    let fold = |v: &[f64], f: fn(f64, f64) -> f64, init: f64| v.iter().copied().fold(init, f);
    let series = &motion.series;
    let (t_s, v_rel, ydot) = (
        series.col(BlockColumn::Time),
        series.col(BlockColumn::VRel),
        series.col(BlockColumn::Ydot),
    );
    let sticks: Vec<&models::PhaseInterval<Phase>> = motion
        .phases
        .iter()
        .filter(|p| p.kind == Phase::Stick)
        .collect();
    // From +0: an empty f64 `sum()` is −0 (and `max(0.0)` may keep it).
    let stick_total_s = sticks
        .iter()
        .map(|p| p.duration_s())
        .fold(0.0, |a, d| a + d)
        .max(0.0);
    // The first time v_rel reached zero and the block held: the first stick phase, or
    // (stop-at-stick) where the run stopped.
    let stick_time_s = sticks
        .first()
        .map(|p| p.start_s)
        .or(motion.stopped.then_some(motion.end_time_s));
    let mut min_vrel = fold(v_rel, f64::min, f64::INFINITY);
    if stick_time_s.is_some() {
        min_vrel = min_vrel.min(0.0);
    }
    let max_v = ydot.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let min_at = v_rel
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(b.1))
        .map_or(0.0, |(i, _)| t_s.get(i).copied().unwrap_or(0.0));
    let at = stick_time_s.unwrap_or(min_at);
    let qs = m.quasi_static_velocity(at);
    let sticks_while_turning = stick_time_s.is_some_and(|t| m.wheel_speed(t) > 2.0 * qs.abs());
    let eig = m.eigenvalues();
    let stability_h_lambda = ode::stability_radius(eig[0].1.abs().atan2(eig[0].0));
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
        // + 0: a wheel at constant speed decelerates at +0, not −0.
        deceleration_m_s2: -m.wheel.accel_m_s2(0.0) + 0.0,
        duration_s: duration,
        spectrum_signal: s.spectrum_signal,
        resolution_hz: sp.resolution_hz,
        raw_peak_hz: sp.raw_peak.freq_hz,
        raw_peak_in_first_bin: sp.raw_peak_in_first_bin,
        peak_hz: sp.peaks.first().map(|p| p.freq_hz),
        peak_is_drift: sp.peaks.first().is_some_and(|p| p.drift),
        min_relative_velocity_m_s: if min_vrel.is_finite() { min_vrel } else { 0.0 },
        max_block_velocity_m_s: max_v,
        min_relative_velocity_time_s: min_at,
        sticks: stick_time_s.is_some(),
        stick_time_s,
        wheel_stop_s: m.wheel.stop_s(),
        wheel_speed_at_first_stick_m_s: stick_time_s.map(|t| m.wheel_speed(t)),
        sticks_while_turning,
        quasi_static_velocity_m_s: qs,
        // The start-up vibration while the block slides: a stick ends what the
        // envelope of free sliding can say.
        ring_down: {
            let n = stick_time_s.map_or(t_s.len(), |t| t_s.partition_point(|&x| x < t));
            block::ring_down(&t_s[..n], &ydot[..n.min(ydot.len())], sigma0_1_s)
        },
        stability_h_lambda,
        stable_step_s: ode::stable_step(&eig),
        end_time_s: motion.end_time_s,
        steps_accepted: motion.stats.accepted,
        steps_rejected: motion.stats.rejected,
        rhs_evaluations: motion.stats.rhs_evaluations,
        events_recovered: motion.events_recovered,
        invariant_violations: inputs::oscillator(s, m).violations(series, s.rtol, s.atol),
        samples: motion.series.len(),
        stiff_since_s: motion.stats.stiff_since_s,
        stick_count: sticks.len(),
        stick_total_s,
        first_stick_s: stick_time_s,
    }
}

/// Points of the mode-coupling locus over the friction slider's range.
pub const LOCUS_POINTS: usize = 200;

/// The mode-coupling analysis at the scenario's μ (at the wheel speed) and the
/// nonlinear run from a small disturbance over min(1 s, the record).
fn mode_coupling_report(
    s: &Scenario,
    wheel: physics::block::WheelMotion,
    duration_s: f64,
) -> crate::results::ModeCouplingReport {
    let input = inputs::mode_coupling(s);
    let run = inputs::coupling_run(s, wheel, duration_s);
    let mu = run.friction.mu(run.wheel.speed_m_s(0.0));
    let span = crate::scenario::keys::friction_coefficient_slider();
    // The onset is searched over the slider's span first (its finer grid), then over
    // every μ a scenario accepts: an onset above the slider is still an onset.
    let mu_max = crate::scenario::keys::friction_coefficient_max().max(span.hi);
    let mut paradox = input.damping_paradox(span.hi);
    if paradox.mu_critical_damped.is_none() {
        paradox = input.damping_paradox(mu_max);
    }
    let response = physics::mode_coupling::run_response(&input, &run);
    let ok = response.as_ref().ok();
    // With μ at v_rel the law's slope is part of the linearisation.
    let steady = input.steady_sliding(&run).ok();
    crate::results::ModeCouplingReport {
        mu,
        stiffness_matrix_n_m: input.stiffness_matrix(mu),
        mu_critical_undamped: input.mu_critical_undamped(),
        mu_critical: paradox.mu_critical_damped,
        damping_destabilises: paradox.damping_destabilises,
        eigenvalues: steady.map_or_else(|| input.eigenvalues(mu), |st| st.eigenvalues()),
        max_growth_rate_1_s: steady
            .map_or_else(|| input.max_growth_rate_1_s(mu), |st| st.growth_rate_1_s()),
        measured_growth_rate_1_s: ok.and_then(|r| r.measured_growth_rate_1_s),
        contact_lost_s: ok.and_then(|r| r.contact_lost_s),
        first_stick_s: ok.and_then(|r| r.first_stick_s),
        stick_count: ok.map(|r| r.stick_count),
        stick_fraction: ok.map(|r| r.stick_fraction),
        separated_fraction: ok.map(|r| r.separated_fraction),
        response_error: response.as_ref().err().map(|e| e.to_string()),
        locus: input.locus(span.lo, span.hi, LOCUS_POINTS),
        response: response.ok(),
    }
}

/// The record of the spectrum's signal.
fn signal_of<'a>(motion: &'a Run<Phase, BlockColumn>, s: &Scenario) -> &'a [f64] {
    motion.series.col(s.spectrum_signal.column())
}

/// Half-width of the window in which a line is looked for at `f_hz` [Hz]: the Hann
/// main lobe's 2/T plus 0.5 % of f for the spread of the fundamental's estimate.
fn line_tolerance_hz(sp: &Reading, f_hz: f64) -> f64 {
    2.0 * sp.resolution_hz + 0.005 * f_hz
}

/// The harmonic number h ≥ 2 (up to 20) of `f0` that `f` is, if any.
fn harmonic_of(sp: &Reading, f: f64, f0: f64) -> Option<u32> {
    let h = (f / f0).round();
    ((2.0..=20.0).contains(&h) && (f - h * f0).abs() <= line_tolerance_hz(sp, f))
        .then_some(h as u32)
}

/// The measured excitations (see [`physics::resonance`] for the rule). Analysed peaks
/// that are harmonics of a lower analysed peak are listed as that peak's harmonics.
fn excitations(r: &Response, sp: &Reading) -> Vec<Excitation> {
    let top = sp.peaks.first().map_or(0.0, |p| p.amplitude);
    let rel = |a: f64| if top > 0.0 { a / top } else { 0.0 };
    let taken = |out: &[Excitation], f: f64| {
        out.iter()
            .any(|e| (e.frequency_hz - f).abs() <= line_tolerance_hz(sp, f))
    };
    // Non-drift peaks from the lowest frequency up, each with its rank.
    let mut peaks: Vec<(usize, &numerics::spectrum::Peak)> = sp
        .peaks
        .iter()
        .enumerate()
        .filter(|(_, p)| !p.drift)
        .map(|(i, p)| (i + 1, p))
        .collect();
    peaks.sort_by(|a, b| a.1.freq_hz.total_cmp(&b.1.freq_hz));
    let mut out: Vec<Excitation> = Vec::new();
    let mut fundamentals: Vec<(Source, f64)> = Vec::new();
    for (rank, p) in peaks {
        if taken(&out, p.freq_hz) {
            continue;
        }
        let base = fundamentals
            .iter()
            .find_map(|&(src, f0)| harmonic_of(sp, p.freq_hz, f0).map(|h| (src, h)));
        let (source, h) = base.unwrap_or((Source::AnalysedPeak { rank }, 1));
        if h == 1 {
            fundamentals.push((source, p.freq_hz));
        }
        out.push(Excitation::new(
            source,
            h,
            p.freq_hz,
            p.amplitude,
            rel(p.amplitude),
            Force::Tangential,
        ));
    }
    for (source, f) in fundamentals.clone() {
        for h in 2..=MAX_HARMONIC {
            let fh = f * f64::from(h);
            if taken(&out, fh) {
                continue;
            }
            let line = sp
                .analysed
                .line_near(fh, line_tolerance_hz(sp, fh), sp.record_s);
            if let Some(l) = line.filter(|l| rel(l.amplitude) >= MIN_RELATIVE_AMPLITUDE) {
                out.push(Excitation::new(
                    source,
                    h,
                    l.freq_hz,
                    l.amplitude,
                    rel(l.amplitude),
                    Force::Tangential,
                ));
            }
        }
    }
    let fn_hz = r.natural_frequency_hz;
    let is_harmonic = fundamentals
        .iter()
        .any(|&(_, f0)| harmonic_of(sp, fn_hz, f0).is_some());
    if !taken(&out, fn_hz) && !is_harmonic {
        let line = sp
            .analysed
            .line_near(fn_hz, line_tolerance_hz(sp, fn_hz), sp.record_s);
        if let Some(l) = line.filter(|l| rel(l.amplitude) >= MIN_RELATIVE_AMPLITUDE) {
            out.push(Excitation::new(
                Source::BlockNatural,
                1,
                l.freq_hz,
                l.amplitude,
                rel(l.amplitude),
                Force::Tangential,
            ));
        }
    }
    out.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    out.push(Excitation::new(
        Source::RawPeak,
        1,
        sp.raw_peak.freq_hz,
        sp.raw_peak.amplitude,
        1.0,
        Force::Tangential,
    ));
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
    let mut cold = Engine::default();
    let (first, _) = cold.run_timed(s, now)?;
    let mut times = Vec::with_capacity(repeat);
    for _ in 0..repeat {
        cold.forget_modes();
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_estimate_flags_the_runs_that_would_block_a_page() {
        let mut e = Engine::default();
        let paper = Scenario::paper_cast_iron();
        let est = e.estimate(&paper).unwrap();
        // 3756 steps measured; the estimate is within 10 % and the run well under 50 ms.
        assert!((est.ode_steps / 3756.0 - 1.0).abs() < 0.1, "{est:?}");
        assert!(est.native_ms < 20.0 && !est.modal_cached, "{est:?}");
        e.run(&paper).unwrap();
        let cached = e.estimate(&paper).unwrap();
        assert!(cached.modal_cached && cached.native_ms < est.native_ms);
        let heavy = |pairs: &[(&str, &str)]| {
            let mut s = paper.clone();
            s.apply_pairs(pairs.iter().copied()).unwrap();
            Engine::default().estimate(&s).unwrap().native_ms
        };
        assert!(heavy(&[("elements", "5000")]) > 50.0);
        assert!(heavy(&[("duration_s", "1"), ("sample_rate_hz", "1e6")]) > 50.0);
        // Stiffness bounds the step by stability: 46 400 steps measured at 1e10 N/m, 1 s.
        let mut s = paper.clone();
        s.apply_pairs([
            ("stiffness_n_m", "1e10"),
            ("duration_s", "1"),
            ("sample_rate_hz", "1000"),
        ])
        .unwrap();
        let est = Engine::default().estimate(&s).unwrap();
        assert!(
            est.ode_steps > 40_000.0 && est.ode_steps <= f64::from(s.max_steps),
            "{est:?}"
        );
        // An invalid scenario is an error, not an estimate.
        let mut bad = paper;
        bad.block_mass_kg = -1.0;
        assert!(Engine::default().estimate(&bad).is_err());
    }

    #[test]
    fn the_estimate_counts_the_solid_and_its_mesh() {
        let paper = Scenario::paper_cast_iron();
        let with = |h: &str| {
            let mut s = paper.clone();
            s.apply_pairs([("compensator_model", "solid"), ("solid_mesh_mm", h)])
                .unwrap();
            s
        };
        let e = Engine::default();
        let beam = e.estimate(&paper).unwrap().native_ms;
        let (coarse, fine) = (
            e.estimate(&with("5")).unwrap().native_ms,
            e.estimate(&with("3")).unwrap().native_ms,
        );
        // About 8 ms at 5 mm and 30 ms at 3 mm natively, plus the convergence series.
        assert!(
            coarse - beam > 8.0 && coarse - beam < 30.0,
            "{beam} {coarse}"
        );
        assert!(fine - beam > 30.0 && fine - beam < 100.0, "{beam} {fine}");
        // The solid's modes are cached like the beam's, keyed by both inputs.
        let mut e = Engine::default();
        let s = with("5");
        let r = e.run(&s).unwrap();
        assert_eq!(r.compensator.analysis.model, "solid");
        assert!(e.estimate(&s).unwrap().modal_cached);
        assert!(!e.estimate(&with("4")).unwrap().modal_cached);
        assert!(!e.estimate(&paper).unwrap().modal_cached);
    }
}
