//! The page's views: which control groups and which figures each shows.

use crate::figures::Figure;
use study::engine::Needs;
use study::scenario::{CompensatorModel, Group, ModelKind, Scenario};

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
                Figure::LuGreLab,
                Figure::Velocity,
                Figure::Friction,
                Figure::PhasePortrait,
                Figure::PoincareSection,
                Figure::Stability,
                Figure::Bifurcation,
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

    /// The model the view shows: mode coupling in its own view, the paper's block in
    /// every other.
    pub fn model(self) -> ModelKind {
        match self {
            View::ModeCoupling => ModelKind::ModeCoupling,
            _ => ModelKind::Block,
        }
    }

    /// Scenario `s` as the view shows it: with the view's model (the mode-coupling view
    /// sets `model = mode-coupling`, keeping the scenario's `mc_*` values; every other
    /// view returns to the block). Nothing else changes.
    pub fn scenario(self, s: &Scenario) -> Scenario {
        let mut out = s.clone();
        out.model = self.model();
        out
    }

    /// The view that shows scenario `s`: `current` if it shows the scenario's model, else
    /// the model's first view (the paper's chain for the block).
    pub fn for_scenario(s: &Scenario, current: View) -> View {
        if current.model() == s.model {
            current
        } else {
            View::ALL
                .into_iter()
                .find(|v| v.model() == s.model)
                .unwrap_or(current)
        }
    }

    /// The figures the view shows for scenario `s`: the solid model's two only when
    /// the solid is selected (the page offers it with a button otherwise).
    pub fn shown_figures(self, s: &Scenario) -> Vec<Figure> {
        let solid = s.compensator_model == CompensatorModel::Solid;
        self.figures()
            .iter()
            .copied()
            .filter(|f| solid || !matches!(f, Figure::SolidConvergence | Figure::SolidMode))
            .filter(|f| *f != Figure::LuGreLab || s.material == study::scenario::Material::LuGre)
            .collect()
    }

    /// Whether the view offers the solid model (it has its figures, and the solid is
    /// not selected).
    pub fn offers_solid(self, s: &Scenario) -> bool {
        self.figures().contains(&Figure::SolidMode)
            && s.compensator_model != CompensatorModel::Solid
    }

    /// The view's three or four most important keys: on top of its controls, and beside
    /// its key plot in presentation mode.
    pub fn key_keys(self) -> &'static [&'static str] {
        match self {
            View::Paper => &[
                "stiffness_n_m",
                "damping_ratio",
                "normal_force_kn",
                "duration_s",
            ],
            View::Friction => &[
                "damping_ratio",
                "normal_force_kn",
                "mu_static_ratio",
                "friction_speed",
            ],
            View::Compensator => &[
                "compensator_length_mm",
                "compensator_diameter_mm",
                "compensator_axial_force_kn",
                "mount",
            ],
            View::ModeCoupling => &[
                "mu_constant",
                "mc_damping_y_ns_m",
                "mc_damping_x_ns_m",
                "mc_preload_kn",
            ],
        }
    }

    /// The notes the view shows (their ids), in the order of the chain: each view says
    /// what its own model and figures mean.
    pub fn notes(self) -> &'static [&'static str] {
        match self {
            View::Paper => &[
                "raw-peak",
                "block-frequency",
                "ring-down",
                "stick",
                "stopping",
                "damping-assumed",
                "nyquist",
                "stiff",
                "exact-gave-way",
                "solver",
                "mu-table",
                "lugre",
                "buckling-warning",
                "buckled",
                "paper-modes",
                "resonance",
            ],
            View::Friction => &[
                "negative-damping",
                "stability",
                "stick",
                "ring-down",
                "block-frequency",
                "damping-assumed",
                "nyquist",
                "stiff",
                "exact-gave-way",
                "solver",
                "mu-table",
                "lugre",
            ],
            View::Compensator => &[
                "block-mount",
                "compensator-load",
                "buckling-warning",
                "buckled",
                "paper-modes",
                "solid-vs-beam",
                "resonance",
                "damping-assumed",
            ],
            View::ModeCoupling => &["mode-coupling"],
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

#[cfg(test)]
mod tests {
    use super::*;
    use study::scenario::PRESETS;

    #[test]
    fn every_note_has_a_view_and_every_listed_note_exists() {
        use study::paper::NOTE_IDS;
        let listed: std::collections::BTreeSet<&str> = View::ALL
            .iter()
            .flat_map(|v| v.notes().iter().copied())
            .collect();
        let all: std::collections::BTreeSet<&str> = NOTE_IDS.iter().copied().collect();
        assert_eq!(listed, all, "every note in some view, and only notes");
        for p in PRESETS {
            let s = Scenario::preset(p.name).expect("a preset");
            for v in View::ALL {
                let r = study::run(&v.scenario(&s)).expect("it runs");
                for n in &r.notes {
                    assert!(NOTE_IDS.contains(&n.id), "{} is not a listed note", n.id);
                }
            }
        }
    }

    #[test]
    fn the_key_keys_are_keys_of_the_view_and_apply_to_its_presets() {
        for v in View::ALL {
            assert!((3..=4).contains(&v.key_keys().len()));
            for k in v.key_keys() {
                let spec = study::scenario::KeySpec::find(k).expect("a key");
                assert!(
                    v.groups().contains(&spec.group),
                    "{k} is not in {v:?}'s groups"
                );
            }
        }
        let mc = View::ModeCoupling.scenario(&Scenario::preset("mode-coupling").expect("a preset"));
        for k in View::ModeCoupling.key_keys() {
            assert!(
                study::scenario::KeySpec::find(k)
                    .expect("a key")
                    .applies(&mc),
                "{k}"
            );
        }
    }

    #[test]
    fn the_solid_figures_show_only_with_the_solid() {
        let mut s = Scenario::default();
        assert!(View::Compensator.offers_solid(&s));
        assert!(!View::Compensator
            .shown_figures(&s)
            .contains(&Figure::SolidMode));
        s.compensator_model = CompensatorModel::Solid;
        assert!(!View::Compensator.offers_solid(&s));
        assert!(View::Compensator
            .shown_figures(&s)
            .contains(&Figure::SolidMode));
        assert!(!View::Paper.offers_solid(&Scenario::default()));
    }
}
