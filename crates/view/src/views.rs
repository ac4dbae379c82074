//! The page's views: which control groups and which figures each shows.

use crate::figures::Figure;
use study::engine::Needs;
use study::scenario::Group;

/// A view of the page: a set of control groups and figures.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum View {
    /// The paper's chain, stage by stage (the default).
    Paper,
    /// Friction and the block's response: the μ–v law, the friction force, the motion.
    Friction,
    /// The compensator: its mount, load, buckling, profile, modes, their convergence
    /// and the resonance verdict.
    Compensator,
    /// Mode coupling: the 2-DOF model's root locus, modes against μ and time response.
    ModeCoupling,
}

impl View {
    /// Every view, in the order of the page's tabs.
    pub const ALL: [View; 4] = [
        View::Paper,
        View::Friction,
        View::Compensator,
        View::ModeCoupling,
    ];

    /// The name in the URL (`view=`).
    pub fn name(self) -> &'static str {
        match self {
            View::Paper => "paper",
            View::Friction => "friction",
            View::Compensator => "compensator",
            View::ModeCoupling => "mode-coupling",
        }
    }

    /// The tab's title.
    pub fn title(self) -> &'static str {
        match self {
            View::Paper => "The paper's chain",
            View::Friction => "Friction, stick–slip and stability",
            View::Compensator => "The compensator",
            View::ModeCoupling => "Mode coupling",
        }
    }

    /// The control groups the view shows.
    pub fn groups(self) -> &'static [Group] {
        match self {
            View::Paper => &Group::ALL,
            View::Friction => &[
                Group::Friction,
                Group::Block,
                Group::Braking,
                Group::Solver,
                Group::Spectrum,
            ],
            // The block's mass is the tip mass with mount = rod-tip.
            View::Compensator => &[
                Group::Compensator,
                Group::Block,
                Group::Resonance,
                Group::Spectrum,
            ],
            View::ModeCoupling => &[Group::ModeCoupling, Group::Friction, Group::Braking],
        }
    }

    /// The figures the view shows, in order.
    pub fn figures(self) -> &'static [Figure] {
        match self {
            View::Paper => &[
                Figure::Schematic,
                Figure::Velocity,
                Figure::Friction,
                Figure::Spectrum,
                Figure::Resonance,
                Figure::FrictionLaw,
                Figure::Convergence,
            ],
            View::Friction => &[
                Figure::Schematic,
                Figure::FrictionLaw,
                Figure::Velocity,
                Figure::Friction,
                Figure::PhasePortrait,
                Figure::Stability,
                Figure::StabilityMap,
                Figure::Spectrogram,
                Figure::Spectrum,
            ],
            View::Compensator => &[
                Figure::Resonance,
                Figure::Convergence,
                Figure::SolidConvergence,
                Figure::SolidMode,
                Figure::Spectrum,
            ],
            View::ModeCoupling => &[
                Figure::CouplingSchematic,
                Figure::RootLocus,
                Figure::CouplingModes,
                Figure::CouplingResponse,
                Figure::StabilityMap,
            ],
        }
    }

    /// The stages the view's figures read, and the stability of sliding, which its
    /// notes read in every view.
    pub fn needs(self) -> Needs {
        self.figures().iter().fold(
            Needs {
                stability: true,
                ..Needs::CORE
            },
            |n, f| n.and(f.needs()),
        )
    }

    /// The view named `name`.
    pub fn from_name(name: &str) -> Option<View> {
        View::ALL.into_iter().find(|v| v.name() == name)
    }
}
