//! The chain: a scenario in, results out, computing what is asked for and reusing every
//! stage whose typed input did not change.
//!
//! ```text
//! setup      brake → stopping → friction → the block model          (always; cheap)
//! block run  the block on the event driver (ODE, events, samples)   key: the oscillator, T, f_s, tolerances
//! spectrum   both readings of the analysed signal                   key: block run, signal
//! modal      the compensator's modes, buckling, variants, solid      key: ModalInput, SolidInput
//! resonance  excitations against the modes they drive               (always; cheap)
//! stability  σ(t) of steady sliding along the stop                  key: StabilityInput         [needs]
//! spectrogram the STFT of the analysed signal and its ridge         key: block run, signal, window [needs]
//! mode coupling the 2-DOF model's analysis and run                  key: the scenario's mc inputs [needs]
//! notes      the paper's reproduction and the notes                 (always, from what is there)
//! ```
//! [`Engine::run`] computes every stage the scenario has (the CLI, the JSON); a view
//! asks [`Engine::run_for`] with the [`Needs`] of its figures, and a stage it does not
//! need is [`Staged::NotNeeded`] in the results. A stage that fails is
//! [`Staged::Failed`] with its error; the run goes on.

mod cache;
mod cost;
mod coupling;
mod response;
mod setup;

use std::sync::Arc;

use serde::Serialize;

use crate::error::Error;
use crate::inputs;
use crate::paper;
use crate::results::{
    BlockOneDof, CompensatorReport, Computed, Results, SpectrogramSummary, Staged,
};
use crate::scenario::{ModelKind, Scenario};
use numerics::spectrum::Analyser;
use numerics::stft::Stft;
use physics::contact::BlockColumn;
use physics::modal::{self, ModalInput, ModeKind};
use physics::resonance;

use cache::Cache;
pub use cache::StageCounts;
pub use cost::{
    CostEstimate, COST_MS_FIXED, COST_MS_LUGRE_LAB, COST_MS_LUGRE_LAB_PER_DECADE, COST_MS_MODAL,
    COST_MS_PER_ELEMENT, COST_MS_PER_LUGRE_DOPRI5_STEP, COST_MS_PER_RODAS4_STEP,
    COST_MS_PER_SAMPLE, COST_MS_PER_SOLID_ENTRY, COST_MS_PER_STEP, RODAS4_STEPS_PER_PERIOD,
    STEPS_PER_PERIOD,
};
pub use coupling::LOCUS_POINTS;
pub use setup::{setup, Setup};

/// Wall time of each stage [ms] (0 for a stage reused from the cache or not needed).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct StageTimes {
    /// brake + stopping + friction.
    pub brake_ms: f64,
    /// ODE solve with resampling.
    pub ode_ms: f64,
    /// Both spectra.
    pub spectrum_ms: f64,
    /// Modes and convergence.
    pub modal_ms: f64,
    /// The stages only some views need: σ(t), the spectrogram, mode coupling.
    pub views_ms: f64,
    /// The response's measures, the resonance table, reproduction and notes.
    pub resonance_ms: f64,
    /// Whole chain.
    pub total_ms: f64,
}

/// The stages a caller needs beyond those every result has (the block's run, its
/// spectrum, the modes and the resonance table, which every view shows).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Needs {
    /// σ(t) of steady sliding along the stop.
    pub stability: bool,
    /// The short-time spectrum.
    pub spectrogram: bool,
    /// The mode-coupling model (computed only where the scenario's model is it).
    pub mode_coupling: bool,
}

impl Needs {
    /// Every stage: what the CLI and the JSON report compute.
    pub const ALL: Needs = Needs {
        stability: true,
        spectrogram: true,
        mode_coupling: true,
    };
    /// Only the stages every result has.
    pub const CORE: Needs = Needs {
        stability: false,
        spectrogram: false,
        mode_coupling: false,
    };

    /// Both sets' stages.
    pub fn and(self, o: Needs) -> Needs {
        Needs {
            stability: self.stability || o.stability,
            spectrogram: self.spectrogram || o.spectrogram,
            mode_coupling: self.mode_coupling || o.mode_coupling,
        }
    }
}

/// Runs the chain, keeping FFT plans and the last result of every stage, keyed by its
/// typed input.
#[derive(Debug, Default)]
pub struct Engine {
    analyser: Analyser,
    stft: Stft,
    cache: Cache,
}

/// What the modal stage's results depend on.
type ModalKey = (ModalInput, Option<modal::SolidInput>);

fn modal_key(s: &Scenario) -> ModalKey {
    (inputs::modal(s), inputs::solid_if_selected(s))
}

/// Runs the chain once, every stage.
pub fn run(s: &Scenario) -> Result<Results, Error> {
    Engine::default().run(s)
}

impl Engine {
    /// Forgets every kept stage, so that the next run computes all of them.
    pub fn forget(&mut self) {
        let counts = self.cache.counts;
        self.cache = Cache::default();
        self.cache.counts = counts;
    }

    /// How many times this engine computed each stage (a reused stage does not count).
    pub fn computed(&self) -> StageCounts {
        self.cache.counts
    }

    /// Forgets the kept modal results only (the other stages stay).
    pub fn forget_modes(&mut self) {
        self.cache.modal = None;
    }

    /// Forgets every kept stage but the modal one: the next run costs what a slider
    /// outside the compensator costs.
    pub fn forget_all_but_modes(&mut self) {
        let (modal, counts) = (self.cache.modal.take(), self.cache.counts);
        self.cache = Cache::default();
        self.cache.modal = modal;
        self.cache.counts = counts;
    }

    /// Estimates what [`Engine::run`] of `s` will cost, without running it (see
    /// [`cost::estimate`]).
    pub fn estimate(&self, s: &Scenario) -> Result<CostEstimate, Error> {
        cost::estimate(s, &self.cache)
    }

    /// Runs the chain: every stage the scenario has.
    pub fn run(&mut self, s: &Scenario) -> Result<Results, Error> {
        self.run_for(s, Needs::ALL)
    }

    /// Runs the stages every result has and those of `needs`.
    pub fn run_for(&mut self, s: &Scenario, needs: Needs) -> Result<Results, Error> {
        self.run_timed(s, needs, &|| 0.0).map(|(r, _)| r)
    }

    /// Runs the chain for `needs`, timing each stage with `now` (milliseconds from any
    /// origin).
    pub fn run_timed(
        &mut self,
        s: &Scenario,
        needs: Needs,
        now: &dyn Fn() -> f64,
    ) -> Result<(Results, StageTimes), Error> {
        let t0 = now();
        let Setup {
            brake,
            brake_as_printed,
            stopping,
            mut friction,
            model,
            spring_mount,
            duration_s: duration,
            normal_force_kn: normal_kn,
            options: opts,
        } = setup::setup_with(s, |key| self.cache.coupled_mode(key))?;
        let t1 = now();
        let oscillator = inputs::oscillator(s, &model);
        let block = self
            .cache
            .block_run(&oscillator, duration, s.sample_rate_hz, &opts)?;
        // The law over the speeds the run read it at (its operating points).
        let speed = match model.speed {
            physics::friction::FrictionSpeed::Wheel => BlockColumn::VWheel,
            physics::friction::FrictionSpeed::Relative => BlockColumn::VRel,
        };
        let v_run_kmh = 3.6
            * block
                .series
                .col(speed)
                .iter()
                .fold(0.0f64, |a, v| a.max(v.abs()));
        friction.curve = physics::friction::sampled_curve(
            &model.friction,
            1.1 * s.initial_speed_kmh.max(v_run_kmh).max(1.0),
        );
        let t2 = now();
        let spectrum = self.cache.spectrum(
            &mut self.analyser,
            &block,
            s.spectrum_signal,
            s.sample_rate_hz,
        )?;
        let t3 = now();
        let key = modal_key(s);
        let analysis = self.cache.modal(key)?;
        let t4 = now();

        // σ of steady sliding at the start (the friction slope included), the model's
        // rate for the start-up vibration's envelope.
        let stability_input = inputs::stability(&model, duration);
        let stability = if needs.stability {
            self.cache.stability(&stability_input)
        } else {
            Staged::NotNeeded
        };
        let (spectrogram, spectrogram_grid) = if needs.spectrogram {
            let window = inputs::spectrogram(s, duration, model.natural_frequency_hz());
            match self
                .cache
                .spectrogram(&mut self.stft, &block, s.spectrum_signal, &window)
            {
                Ok(g) => (
                    Staged::Done(SpectrogramSummary {
                        window_s: g.window_s,
                        hop_s: g.hop_s,
                        bin_hz: g.bin_hz,
                        ridge: g.ridge.clone(),
                    }),
                    Some(g),
                ),
                Err(e) => (Staged::Failed(e), None),
            }
        } else {
            (Staged::NotNeeded, None)
        };
        let mode_coupling = if needs.mode_coupling && s.model == ModelKind::ModeCoupling {
            Staged::Done(self.cache.mode_coupling(s, model.wheel, duration))
        } else {
            Staged::NotNeeded
        };
        let lugre = match model.friction.lugre() {
            Some(l) => self.cache.lugre_lab(l, model.normal_force_n, model.mass_kg),
            None => Staged::NotNeeded,
        };
        let t5 = now();
        let sigma0 = stability_input.growth_rate_at_time_1_s(0.0);
        let response = self.cache.response(
            (
                block.generation,
                s.spectrum_signal,
                model.clone(),
                duration,
                normal_kn,
                sigma0,
            ),
            || response::response(&model, &block, &spectrum, s, duration, normal_kn, sigma0),
        );
        let excitations = resonance::excitations(&spectrum, response.natural_frequency_hz);
        // With the block at the rod's tip, the first bending mode is the block's own
        // vibration (its model is that mode): it is not checked against itself.
        let check = inputs::resonance(s);
        let checked: Vec<modal::Mode> = analysis
            .modes
            .iter()
            .filter(|m| {
                !(check.block_is_first_bending && m.kind == ModeKind::Bending && m.order == 1)
            })
            .cloned()
            .collect();
        let resonance = resonance::table(
            &excitations,
            &checked,
            check.damping_ratio,
            check.margin_percent,
        );
        let compensator = CompensatorReport {
            block_model: BlockOneDof::of(model.mass_kg, model.stiffness_n_m),
            spring_mount,
            rod_line_force_kn: brake.rod_line_force_kn,
            analysis: analysis.compensator.clone(),
        };
        let computed = Computed {
            scenario: s.clone(),
            brake,
            brake_as_printed,
            stopping,
            friction,
            response,
            spectrum,
            modes: analysis.modes.clone(),
            convergence: analysis.convergence.clone(),
            compensator,
            excitations,
            resonance,
            phases: response::phases(&block.run),
            stability,
            spectrogram,
            spectrogram_grid,
            mode_coupling,
            lugre,
            series: Arc::clone(&block.series),
            wheel: model.wheel,
        };
        let (reproduction, notes) = paper::annotate(&computed);
        let results = Results {
            computed,
            reproduction,
            notes,
        };
        let t6 = now();
        let times = StageTimes {
            brake_ms: t1 - t0,
            ode_ms: t2 - t1,
            spectrum_ms: t3 - t2,
            modal_ms: t4 - t3,
            views_ms: t5 - t4,
            resonance_ms: t6 - t5,
            total_ms: t6 - t0,
        };
        Ok((results, times))
    }
}

#[cfg(test)]
mod tests;
