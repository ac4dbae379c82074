//! Every figure of the page, one file each, behind the [`Figure`] enum.
//!
//! A figure draws on any plotters `DrawingBackend`, says in one sentence what it shows
//! (its text alternative) and gives its data as a small table; it reads only
//! [`Results`]. Adding a figure is one file here and one variant of [`Figure`]: the
//! exhaustive matches below, and those of the page, name every other place to touch.

mod bifurcation;
mod convergence;
mod coupling_modes;
mod coupling_response;
mod coupling_schematic;
mod friction;
mod friction_law;
mod lugre_lab;
mod phase_portrait;
mod poincare;
mod resonance;
mod reuse;
mod root_locus;
mod schematic;
mod solid_convergence;
mod solid_mode;
mod spectrogram;
mod spectrum;
mod stability;
mod stability_map;
mod velocity;

#[cfg(test)]
mod drawn_tests;
#[cfg(test)]
mod tests;

use plotters::coord::Shift;
use plotters::prelude::{DrawingArea, DrawingBackend};

use crate::kit::table::DataTable;
use crate::kit::{Drawn, PlotError, Style};
use physics::contact::{BlockColumn, CoupledColumn};
use study::engine::Needs;
use study::results::Results;

pub use bifurcation::{braking_envelope, diagram_summary, diagram_view, DiagramFrame, Measure};
pub use spectrum::spectrum_fmax;
pub use stability_map::{
    map_caption, map_table, map_words, stability_map_view, MapFrame, MAP_CELLS,
};

/// A figure of the page.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Figure {
    /// Wheel, relative and block velocity against time.
    Velocity,
    /// Friction force and coefficient against time.
    Friction,
    /// The raw and the analysed spectrum.
    Spectrum,
    /// The compensator's modes against the measured excitations.
    Resonance,
    /// μ(v) of the law, the paper's laws, the run's operating points.
    FrictionLaw,
    /// The beam model's frequencies against the element count.
    Convergence,
    /// The frozen-speed growth rate σ(t) along the stop.
    Stability,
    /// The short-time spectrum and its ridge.
    Spectrogram,
    /// Friction against v_rel, displacement against velocity.
    PhasePortrait,
    /// A reading over two keys.
    StabilityMap,
    /// The mode-coupling eigenvalues as μ changes.
    RootLocus,
    /// The mode-coupling frequencies and damping against μ.
    CouplingModes,
    /// The mode-coupling block's x(t), y(t), N(t).
    CouplingResponse,
    /// The brake block on the moving tread.
    Schematic,
    /// The mode-coupling block on its springs.
    CouplingSchematic,
    /// The solid model's frequencies against the mesh.
    SolidConvergence,
    /// The solid model's first bending mode.
    SolidMode,
    /// The steady states over a key: sliding, the periodic branch, its birth.
    Bifurcation,
    /// The run's Poincaré section as a return map.
    PoincareSection,
    /// LuGre's laboratory experiments (`material = lugre`).
    LuGreLab,
}

impl Figure {
    /// Every figure, in the order the page lists them.
    pub const ALL: [Figure; 20] = [
        Figure::Velocity,
        Figure::Friction,
        Figure::Spectrum,
        Figure::Resonance,
        Figure::FrictionLaw,
        Figure::Convergence,
        Figure::Stability,
        Figure::Spectrogram,
        Figure::PhasePortrait,
        Figure::StabilityMap,
        Figure::RootLocus,
        Figure::CouplingModes,
        Figure::CouplingResponse,
        Figure::Schematic,
        Figure::CouplingSchematic,
        Figure::SolidConvergence,
        Figure::SolidMode,
        Figure::Bifurcation,
        Figure::PoincareSection,
        Figure::LuGreLab,
    ];

    /// The id in the page's markup, links and tests (`data-testid="plot-…"`).
    pub fn id(self) -> &'static str {
        match self {
            Figure::Velocity => "velocity",
            Figure::Friction => "friction",
            Figure::Spectrum => "spectrum",
            Figure::Resonance => "resonance",
            Figure::FrictionLaw => "friction-law",
            Figure::Convergence => "convergence",
            Figure::Stability => "stability",
            Figure::Spectrogram => "spectrogram",
            Figure::PhasePortrait => "phase-portrait",
            Figure::StabilityMap => "stability-map",
            Figure::RootLocus => "root-locus",
            Figure::CouplingModes => "coupling-modes",
            Figure::CouplingResponse => "coupling-response",
            Figure::Schematic => "schematic",
            Figure::CouplingSchematic => "coupling-schematic",
            Figure::SolidConvergence => "solid-convergence",
            Figure::SolidMode => "solid-mode",
            Figure::Bifurcation => "bifurcation",
            Figure::PoincareSection => "poincare",
            Figure::LuGreLab => "lugre-lab",
        }
    }

    /// The figure with that id.
    pub fn from_id(id: &str) -> Option<Figure> {
        Figure::ALL.into_iter().find(|f| f.id() == id)
    }

    /// The caption's title.
    pub fn title(self) -> &'static str {
        match self {
            Figure::Velocity => "Velocities",
            Figure::Friction => "Friction",
            Figure::Spectrum => "Spectrum",
            Figure::Resonance => "Modes and excitations",
            Figure::FrictionLaw => "Friction law",
            Figure::Convergence => "Mesh convergence",
            Figure::Stability => "Growth rate along the stop",
            Figure::Spectrogram => "Spectrogram",
            Figure::PhasePortrait => "Phase portraits",
            Figure::StabilityMap => "Stability map",
            Figure::RootLocus => "Root locus",
            Figure::CouplingModes => "Mode-coupling frequencies and damping",
            Figure::CouplingResponse => "Mode-coupling time response",
            Figure::Schematic => "The brake, moving",
            Figure::CouplingSchematic => "The mode-coupling block, moving",
            Figure::SolidConvergence => "Solid model: mesh convergence",
            Figure::SolidMode => "Solid model: first bending mode",
            Figure::Bifurcation => "Steady states: where stick–slip is born",
            Figure::PoincareSection => "Poincaré section",
            Figure::LuGreLab => "LuGre's laboratory experiments",
        }
    }

    /// Whether the figure has a time axis: it shows [`Style::time_window`] and returns
    /// a [`crate::zoom::TimeFrame`].
    pub fn has_time_axis(self) -> bool {
        matches!(
            self,
            Figure::Velocity
                | Figure::Friction
                | Figure::Stability
                | Figure::Spectrogram
                | Figure::CouplingResponse
        )
    }

    /// The stages the figure reads beyond those every result has (the block's run, its
    /// spectrum, the modes and the resonance table).
    pub fn needs(self) -> Needs {
        let only = |stability, spectrogram, mode_coupling| Needs {
            stability,
            spectrogram,
            mode_coupling,
        };
        match self {
            Figure::Stability => only(true, false, false),
            Figure::Spectrogram => only(false, true, false),
            Figure::RootLocus
            | Figure::CouplingModes
            | Figure::CouplingResponse
            | Figure::CouplingSchematic => only(false, false, true),
            Figure::Velocity
            | Figure::Friction
            | Figure::Spectrum
            | Figure::Resonance
            | Figure::FrictionLaw
            | Figure::Convergence
            | Figure::PhasePortrait
            | Figure::StabilityMap
            | Figure::Schematic
            | Figure::SolidConvergence
            | Figure::SolidMode
            | Figure::Bifurcation
            | Figure::PoincareSection
            | Figure::LuGreLab => Needs::CORE,
        }
    }

    /// Draws the figure of `r` on `root` with style `st`.
    pub fn draw<DB: DrawingBackend>(
        self,
        root: &DrawingArea<DB, Shift>,
        r: &Results,
        st: &Style,
    ) -> Result<Drawn, PlotError> {
        match self {
            Figure::Velocity => velocity::draw(root, r, st),
            Figure::Friction => friction::draw(root, r, st),
            Figure::Spectrum => spectrum::draw(root, r, st),
            Figure::Resonance => resonance::draw(root, r, st),
            Figure::FrictionLaw => friction_law::draw(root, r, st),
            Figure::Convergence => convergence::draw(root, r, st),
            Figure::Stability => stability::draw(root, r, st),
            Figure::Spectrogram => spectrogram::draw(root, r, st),
            Figure::PhasePortrait => phase_portrait::draw(root, r, st),
            Figure::StabilityMap => stability_map::draw(root, r, st),
            Figure::RootLocus => root_locus::draw(root, r, st),
            Figure::CouplingModes => coupling_modes::draw(root, r, st),
            Figure::CouplingResponse => coupling_response::draw(root, r, st),
            Figure::Schematic => schematic::draw(root, r, st),
            Figure::CouplingSchematic => coupling_schematic::draw(root, r, st),
            Figure::SolidConvergence => solid_convergence::draw(root, r, st),
            Figure::SolidMode => solid_mode::draw(root, r, st),
            Figure::Bifurcation => bifurcation::draw(root, r, st),
            Figure::PoincareSection => poincare::draw(root, r, st),
            Figure::LuGreLab => lugre_lab::draw(root, r, st),
        }
    }
}

impl Figure {
    /// The figure's text alternative: one sentence of what it shows, with the numbers
    /// that matter (for screen readers, for print, for a reader who wants numbers).
    pub fn summary(self, r: &Results) -> String {
        match self {
            Figure::Velocity => velocity::summary(r),
            Figure::Friction => friction::summary(r),
            Figure::Spectrum => spectrum::summary(r),
            Figure::Resonance => resonance::summary(r),
            Figure::FrictionLaw => friction_law::summary(r),
            Figure::Convergence => convergence::summary(r),
            Figure::Stability => stability::summary(r),
            Figure::Spectrogram => spectrogram::summary(r),
            Figure::PhasePortrait => phase_portrait::summary(r),
            Figure::StabilityMap => stability_map::summary(r),
            Figure::RootLocus => root_locus::summary(r),
            Figure::CouplingModes => root_locus::summary(r),
            Figure::CouplingResponse => root_locus::summary(r),
            Figure::Schematic => schematic::summary(r),
            Figure::CouplingSchematic => root_locus::summary(r),
            Figure::SolidConvergence => solid_convergence::summary(r),
            Figure::SolidMode => solid_convergence::summary(r),
            Figure::Bifurcation => bifurcation::summary(r),
            Figure::PoincareSection => poincare::summary(r),
            Figure::LuGreLab => lugre_lab::summary(r),
        }
    }

    /// The figure's data as a small table (column headers with units, rows of
    /// formatted numbers).
    pub fn table(self, r: &Results) -> DataTable {
        match self {
            Figure::Velocity => velocity::table(r),
            Figure::Friction => friction::table(r),
            Figure::Spectrum => spectrum::table(r),
            Figure::Resonance => resonance::table(r),
            Figure::FrictionLaw => crate::kit::table::default_table(r),
            Figure::Convergence => convergence::table(r),
            Figure::Stability => stability::table(r),
            Figure::Spectrogram => spectrogram::table(r),
            Figure::PhasePortrait => friction::table(r),
            Figure::StabilityMap => crate::kit::table::default_table(r),
            Figure::RootLocus => root_locus::table(r),
            Figure::CouplingModes => root_locus::table(r),
            Figure::CouplingResponse => coupling_response::table(r),
            Figure::Schematic => friction::table(r),
            Figure::CouplingSchematic => coupling_response::table(r),
            Figure::SolidConvergence => solid_convergence::table(r),
            Figure::SolidMode => solid_convergence::table(r),
            Figure::Bifurcation => crate::kit::table::default_table(r),
            Figure::PoincareSection => poincare::table(r),
            Figure::LuGreLab => lugre_lab::table(r),
        }
    }
}

/// The longest record a time figure of `r` shows [s]: the window's bound for pan and
/// zoom.
pub fn time_extent_s(r: &Results) -> f64 {
    let last = |t: &[f64]| t.last().copied().unwrap_or(0.0);
    let mc = r
        .mode_coupling
        .as_ref()
        .and_then(|m| m.response.as_ref())
        .map_or(0.0, |resp| last(resp.col(CoupledColumn::Time)));
    last(r.series.col(BlockColumn::Time)).max(mc)
}
