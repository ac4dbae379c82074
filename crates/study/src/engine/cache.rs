//! The engine's memory: the last result of each stage, keyed by the typed input that
//! made it. A stage is recomputed only when its key changes; a stage downstream of the
//! block's run is keyed by that run's generation (a counter bumped at every new run).

use std::sync::Arc;

use numerics::events::{self, Run};
use numerics::ode::Options;
use numerics::series::Series;
use numerics::spectrum::{Analyser, Reading};
use numerics::stft::{Spectrogram, SpectrogramInput, Stft};
use physics::block::oscillator::FrictionOscillator;
use physics::block::stability::{self, Stability, StabilityInput};
use physics::block::Block;
use physics::contact::{BlockColumn, Phase};
use physics::friction::lugre_lab::{laboratory, Laboratory};
use physics::friction::LuGre;
use physics::modal::{self, Analysis, CoupledMode, ModalError, ModalInput};
use physics::mode_coupling::{CouplingRun, ModeCouplingInput};
use physics::wheel::WheelMotion;

use super::ModalKey;
use crate::error::Error;
use crate::inputs;
use crate::results::{ModeCouplingReport, Response, Staged};
use crate::scenario::{Scenario, SpectrumSignal};

/// The block's run, its record shared with the results, and its invariant check.
#[derive(Debug)]
pub(super) struct BlockRun {
    /// The run (its `series` moved to [`BlockRun::series`]).
    pub(super) run: Run<Phase, BlockColumn>,
    /// The record.
    pub(super) series: Arc<Series<BlockColumn>>,
    /// Samples that break the contact's invariants.
    pub(super) violations: usize,
    /// Which run this is: a new one for every recomputation.
    pub(super) generation: u64,
}

/// What the block's run depends on.
type BlockKey = (FrictionOscillator, f64, f64, Options);

/// How many times each stage was computed (not reused) by an engine.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct StageCounts {
    /// The block's run.
    pub block_run: u32,
    /// The spectrum's two readings.
    pub spectrum: u32,
    /// The modal stage.
    pub modal: u32,
    /// The block at the rod's tip.
    pub coupled_mode: u32,
    /// σ(t) along the stop.
    pub stability: u32,
    /// The short-time spectrum.
    pub spectrogram: u32,
    /// The mode-coupling stage.
    pub mode_coupling: u32,
    /// LuGre's laboratory experiments.
    pub lugre_lab: u32,
}

impl StageCounts {
    /// The stages computed in every one of `moves` runs since `before`.
    pub fn since(&self, before: &StageCounts, moves: u32) -> Vec<&'static str> {
        [
            ("block_run", self.block_run, before.block_run),
            ("spectrum", self.spectrum, before.spectrum),
            ("modal", self.modal, before.modal),
            ("coupled_mode", self.coupled_mode, before.coupled_mode),
            ("stability", self.stability, before.stability),
            ("spectrogram", self.spectrogram, before.spectrogram),
            ("mode_coupling", self.mode_coupling, before.mode_coupling),
            ("lugre_lab", self.lugre_lab, before.lugre_lab),
        ]
        .into_iter()
        .filter(|&(_, now, then)| now.saturating_sub(then) >= moves)
        .map(|(name, _, _)| name)
        .collect()
    }
}

#[derive(Debug, Default)]
pub(super) struct Cache {
    pub(super) counts: StageCounts,
    generation: u64,
    block: Option<(BlockKey, Arc<BlockRun>)>,
    spectrum: Option<((u64, SpectrumSignal, f64), Arc<Reading>)>,
    pub(super) modal: Option<(ModalKey, Analysis)>,
    coupled: Option<(ModalInput, Option<CoupledMode>)>,
    stability: Option<(StabilityInput, Staged<Stability>)>,
    spectrogram: Option<((u64, SpectrumSignal, SpectrogramInput), Arc<Spectrogram>)>,
    mode_coupling: Option<((ModeCouplingInput, CouplingRun), ModeCouplingReport)>,
    response: Option<(ResponseKey, Response)>,
    lugre_lab: Option<(LabKey, Staged<Arc<Laboratory>>)>,
}

/// LuGre's parameters, the normal force [N] and the mass [kg].
type LabKey = (LuGre, f64, f64);

/// What the response's measures depend on: the run (by its generation), the signal its
/// spectrum reads, the block, the duration [s], the normal force [kN] and σ₀ [1/s].
pub(super) type ResponseKey = (u64, SpectrumSignal, Block, f64, f64, f64);

impl Cache {
    /// The block at the free end of the rod (`mount = rod-tip`), kept by its input.
    pub(super) fn coupled_mode(
        &mut self,
        key: &ModalInput,
    ) -> Result<Option<CoupledMode>, ModalError> {
        if let Some((k, c)) = &self.coupled {
            if k == key {
                return Ok(*c);
            }
        }
        self.counts.coupled_mode += 1;
        let c = modal::coupled_mode(key)?;
        self.coupled = Some((key.clone(), c));
        Ok(c)
    }

    /// The block's run on the event driver.
    pub(super) fn block_run(
        &mut self,
        oscillator: &FrictionOscillator,
        duration_s: f64,
        sample_rate_hz: f64,
        options: &Options,
    ) -> Result<Arc<BlockRun>, Error> {
        let key = (oscillator.clone(), duration_s, sample_rate_hz, *options);
        if let Some((k, b)) = &self.block {
            if *k == key {
                return Ok(Arc::clone(b));
            }
        }
        self.counts.block_run += 1;
        let mut run = events::simulate(oscillator, duration_s, sample_rate_hz, options)?;
        let series = Arc::new(std::mem::take(&mut run.series));
        self.generation += 1;
        let block = Arc::new(BlockRun {
            violations: oscillator.violations(&series, options.rtol, options.atol),
            run,
            series,
            generation: self.generation,
        });
        self.block = Some((key, Arc::clone(&block)));
        Ok(block)
    }

    /// Both spectrum readings of the block's record.
    pub(super) fn spectrum(
        &mut self,
        analyser: &mut Analyser,
        block: &BlockRun,
        signal: SpectrumSignal,
        sample_rate_hz: f64,
    ) -> Result<Arc<Reading>, Error> {
        let key = (block.generation, signal, sample_rate_hz);
        if let Some((k, r)) = &self.spectrum {
            if *k == key {
                return Ok(Arc::clone(r));
            }
        }
        self.counts.spectrum += 1;
        let r = Arc::new(analyser.analyse(block.series.col(signal.column()), sample_rate_hz)?);
        self.spectrum = Some((key, Arc::clone(&r)));
        Ok(r)
    }

    /// The response's measures, kept while their inputs stay (a compensator slider).
    pub(super) fn response(&mut self, key: ResponseKey, f: impl FnOnce() -> Response) -> Response {
        if let Some((k, r)) = &self.response {
            if *k == key {
                return r.clone();
            }
        }
        let r = f();
        self.response = Some((key, r.clone()));
        r
    }

    /// The modal stage (beam, and the solid where it is selected).
    pub(super) fn modal(&mut self, key: ModalKey) -> Result<Analysis, Error> {
        if let Some((k, a)) = &self.modal {
            if *k == key {
                return Ok(a.clone());
            }
        }
        self.counts.modal += 1;
        let a = modal::analyse_model(&key.0, key.1.as_ref())?;
        self.modal = Some((key, a.clone()));
        Ok(a)
    }

    /// Whether the laboratory of `law` at `normal_force_n` [N] and `mass_kg` [kg] is held.
    pub(super) fn lab_cached(&self, law: &LuGre, normal_force_n: f64, mass_kg: f64) -> bool {
        self.lugre_lab
            .as_ref()
            .is_some_and(|(k, _)| *k == (*law, normal_force_n, mass_kg))
    }

    /// LuGre's laboratory experiments at normal force `normal_force_n` [N] and mass
    /// `mass_kg` [kg].
    pub(super) fn lugre_lab(
        &mut self,
        law: &LuGre,
        normal_force_n: f64,
        mass_kg: f64,
    ) -> Staged<Arc<Laboratory>> {
        let key = (*law, normal_force_n, mass_kg);
        if let Some((k, r)) = &self.lugre_lab {
            if *k == key {
                return r.clone();
            }
        }
        self.counts.lugre_lab += 1;
        let r: Staged<Arc<Laboratory>> = laboratory(law, normal_force_n, mass_kg)
            .map(Arc::new)
            .map_err(|source| Error::Laboratory { source })
            .into();
        self.lugre_lab = Some((key, r.clone()));
        r
    }

    /// σ(t) of steady sliding along the stop.
    pub(super) fn stability(&mut self, input: &StabilityInput) -> Staged<Stability> {
        if let Some((k, st)) = &self.stability {
            if k == input {
                return st.clone();
            }
        }
        self.counts.stability += 1;
        let st: Staged<Stability> = stability::stability(input).map_err(Error::from).into();
        self.stability = Some((input.clone(), st.clone()));
        st
    }

    /// The short-time spectrum of the block's record.
    pub(super) fn spectrogram(
        &mut self,
        stft: &mut Stft,
        block: &BlockRun,
        signal: SpectrumSignal,
        window: &SpectrogramInput,
    ) -> Result<Arc<Spectrogram>, Error> {
        let key = (block.generation, signal, *window);
        if let Some((k, g)) = &self.spectrogram {
            if *k == key {
                return Ok(Arc::clone(g));
            }
        }
        self.counts.spectrogram += 1;
        let g = Arc::new(stft.compute(block.series.col(signal.column()), window)?);
        self.spectrogram = Some((key, Arc::clone(&g)));
        Ok(g)
    }

    /// The mode-coupling stage.
    pub(super) fn mode_coupling(
        &mut self,
        s: &Scenario,
        wheel: WheelMotion,
        duration_s: f64,
    ) -> ModeCouplingReport {
        let key = (
            inputs::mode_coupling(s),
            inputs::coupling_run(s, wheel, duration_s),
        );
        if let Some((k, r)) = &self.mode_coupling {
            if *k == key {
                return r.clone();
            }
        }
        self.counts.mode_coupling += 1;
        let r = super::coupling::mode_coupling_report(&key.0, &key.1);
        self.mode_coupling = Some((key, r.clone()));
        r
    }
}
