//! Modal analysis of the slack-adjuster compensator, paper §7 (Table 6, Figs. 17–19).
//!
//! The rod is a line of finite elements; the generalised symmetric eigenproblem
//!
//! ```text
//! K φ = λ M φ,   λ = ω² = (2π f)²,   φᵀ M φ = I
//! ```
//! is solved by Cholesky reduction (M = L Lᵀ, L⁻¹ K L⁻ᵀ z = λ z, φ = L⁻ᵀ z) with
//! nalgebra for small systems, and by subspace iteration (Bathe) on banded K and M for
//! large ones, whose Rayleigh–Ritz step uses the same reduction. Eigenvalues come out
//! ascending (nalgebra's `SymmetricEigen` leaves them unsorted; they are sorted here).
//!
//! Elements:
//! * bending, two nodes (w, θ): Timoshenko with the interdependent interpolation of
//!   Friedman & Kosmatka [1] (consistent mass including rotary inertia; shear parameter
//!   Φ = 12EI/(κGA ℓ²), κ after Cowper [2]: κ = 6(1+ν)/(7+6ν) for a solid circle);
//!   Euler–Bernoulli is Φ = 0 without rotary inertia.
//! * axial (u) and torsion (ψ): linear bars with consistent mass, EA/ρA and GJ/ρJ.
//!
//! Supports: clamped w = θ = 0, pinned w = 0; for the axial and torsional modes a
//! supported end (clamped or pinned) holds u and ψ. Each bending frequency of a round
//! rod is a pair (two planes).
//!
//! The rod is a [`Line`] of segments ([`profile`]; a node at every step, stiffness from
//! the root and mass from the mean diameter of a thread) with an optional translational
//! tip mass (the block with [`Mount::RodTip`]); the bending elements carry the
//! consistent geometric stiffness K_G of [`beam`] for the axial load:
//!
//! ```text
//! (K − P K_G) φ = ω² M φ      (frequencies under compression P > 0 or tension P < 0)
//! K φ = P_cr K_G φ            (buckling loads of the current supports)
//! ```
//! [`analyse`] runs the whole stage: modes under the load, buckling, stress, the block's
//! coupled mode and the comparison with the paper ([`Compensator`]). The model is a
//! beam; the report names it (`model: "beam"`) so that a solid model can stand beside it.
//!
//! References:
//! 1. Z. Friedman, J. B. Kosmatka, "An improved two-node Timoshenko beam finite
//!    element", Computers & Structures 47 (1993) 473–481.
//! 2. G. R. Cowper, "The shear coefficient in Timoshenko's beam theory", J. Appl.
//!    Mech. 33 (1966) 335–340.
//! 3. S. M. Han, H. Benaroya, T. Wei, "Dynamics of transversely vibrating beams using
//!    four engineering theories", J. Sound Vib. 225 (1999) 935–988 (closed forms used
//!    in the tests).
//! 4. J. S. Przemieniecki, *Theory of Matrix Structural Analysis*, McGraw-Hill 1968,
//!    ch. 15 (geometric stiffness with shear deformation).

mod beam;
mod compensator;
pub mod profile;
pub mod solid;
mod solid_report;

use serde::Serialize;

pub use beam::{
    bar_modes, bar_system, bending_element, bending_element_matrices, bending_modes,
    bending_system, line_bar_system, line_bending_system, Element4, Line, ModeShape, System,
};
pub use compensator::{
    analyse, buckling_load_n, coupled_mode, euler_buckling_load_n, loaded_bending, Analysis,
    Compensator, CoupledMode, LoadState, Variant, NEAR_BUCKLING_SAFETY, VARIANT_ELEMENTS,
};
pub use numerics::eigen::{
    buckling_loads, generalized_eigen, lowest_modes, Band, BandCholesky, Eigen, DENSE_MAX_DOF,
};
pub use profile::{Segment, Segments};
pub use solid::{
    solid_convergence, solid_modes, SolidConvergencePoint, SolidInput, SolidMode, SolidModeKind,
    SolidModes, SOLID_CONVERGENCE_MESH_MM,
};
pub use solid_report::{
    analyse_model, chain_kind, chain_modes, convergence_meshes_mm, estimated_entries, solid_report,
    SolidComparison, SolidReport, SOLID_BEAM_RANGE_MARGIN, SOLID_MAX_FREQUENCY_HZ,
    SOLID_MAX_HARMONIC, SOLID_MAX_PROFILE_ENTRIES,
};

mod error;
pub use error::ModalError;

/// Supports of the compensator rod.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Boundary {
    /// Clamped at x = 0, free at x = L (the paper's "one end fixed").
    ClampedFree,
    /// Pinned at both ends.
    PinnedPinned,
    /// Clamped at x = 0, pinned at x = L.
    ClampedPinned,
    /// Clamped at both ends.
    ClampedClamped,
}

crate::choice_enum!(Boundary, [ClampedFree => "clamped-free": "clamped–free", PinnedPinned => "pinned-pinned": "pinned–pinned", ClampedPinned => "clamped-pinned": "clamped–pinned", ClampedClamped => "clamped-clamped": "clamped–clamped"]);

/// Beam theory of the compensator's bending elements.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum BeamTheory {
    /// Shear deformation (Cowper coefficient) and rotary inertia.
    Timoshenko,
    /// Classical thin-beam theory.
    EulerBernoulli,
}

crate::choice_enum!(BeamTheory, [Timoshenko => "timoshenko": "Timoshenko", EulerBernoulli => "euler-bernoulli": "Euler–Bernoulli"]);

/// Where the brake block sits (the `mount` key).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Mount {
    /// On its own spring of stiffness `stiffness_n_m`, apart from the rod (the paper's
    /// Eq. 8 with Table 5's k).
    Spring,
    /// At the compensator's free end, as a translational tip mass (no rotary inertia):
    /// the block's 1-DOF model takes the modal mass and stiffness of the coupled first
    /// bending mode. Needs a free end (`boundary = clamped-free`).
    RodTip,
}

crate::choice_enum!(Mount, [Spring => "spring": "on its own spring (the paper's)", RodTip => "rod-tip": "at the compensator's free end"]);

/// Input of the modal stage: the compensator rod, its mesh, the block it may carry and
/// the load it carries (the study layer builds it from a scenario). The chain keeps the last
/// modes keyed by this value, so a change of any field recomputes them.
#[derive(Clone, Debug, PartialEq)]
pub struct ModalInput {
    /// Rod diameter d [mm] (the plain rod, when `segments` is empty).
    pub compensator_diameter_mm: f64,
    /// Rod length L [mm] (the plain rod, when `segments` is empty).
    pub compensator_length_mm: f64,
    /// Stepped or threaded profile from the fixed end; empty = the plain rod.
    pub segments: Segments,
    /// Young's modulus E [GPa].
    pub youngs_modulus_gpa: f64,
    /// Density ρ [kg/m³].
    pub density_kg_m3: f64,
    /// Poisson's ratio ν [-].
    pub poisson_ratio: f64,
    /// Supports.
    pub boundary: Boundary,
    /// Beam theory of the bending elements.
    pub beam_theory: BeamTheory,
    /// Elements along the rod [-] (at least one per segment).
    pub elements: u32,
    /// Where the block sits.
    pub mount: Mount,
    /// The block's mass [kg] (the tip mass with `mount = rod-tip`).
    pub block_mass_kg: f64,
    /// Axial force in the rod [kN], compression positive.
    pub axial_force_kn: f64,
    /// Yield strength of the rod's material [MPa].
    pub yield_strength_mpa: f64,
}

impl ModalInput {
    /// The segments modelled: the profile, or the plain rod.
    pub fn profile(&self) -> Vec<Segment> {
        self.segments
            .or_plain(self.compensator_diameter_mm, self.compensator_length_mm)
    }

    /// The rod as the elements see it, with the block at its tip or without.
    pub fn line(&self, with_block: bool) -> Line {
        self.line_of(self.profile(), with_block)
    }

    fn line_of(&self, segments: Vec<Segment>, with_block: bool) -> Line {
        Line {
            youngs_pa: self.youngs_modulus_gpa * 1e9,
            density_kg_m3: self.density_kg_m3,
            poisson: self.poisson_ratio,
            segments,
            tip_mass_kg: if with_block { self.block_mass_kg } else { 0.0 },
        }
    }

    /// Axial force P [N], compression positive.
    pub fn axial_force_n(&self) -> f64 {
        self.axial_force_kn * 1000.0
    }
}

/// A solid round rod.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Rod {
    /// Diameter [m].
    pub diameter_m: f64,
    /// Length [m].
    pub length_m: f64,
    /// Young's modulus [Pa].
    pub youngs_pa: f64,
    /// Density [kg/m³].
    pub density_kg_m3: f64,
    /// Poisson's ratio [-].
    pub poisson: f64,
}

impl Rod {
    /// Area A [m²].
    pub fn area_m2(&self) -> f64 {
        std::f64::consts::PI * self.diameter_m.powi(2) / 4.0
    }
    /// Second moment I [m⁴].
    pub fn second_moment_m4(&self) -> f64 {
        std::f64::consts::PI * self.diameter_m.powi(4) / 64.0
    }
    /// Polar moment J [m⁴].
    pub fn polar_moment_m4(&self) -> f64 {
        2.0 * self.second_moment_m4()
    }
    /// Shear modulus G = E / (2(1+ν)) [Pa].
    pub fn shear_modulus_pa(&self) -> f64 {
        self.youngs_pa / (2.0 * (1.0 + self.poisson))
    }
    /// Cowper's shear coefficient for a solid circle, κ = 6(1+ν)/(7+6ν) [-].
    pub fn cowper_kappa(&self) -> f64 {
        6.0 * (1.0 + self.poisson) / (7.0 + 6.0 * self.poisson)
    }
}

/// Kind of a mode.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ModeKind {
    /// Transverse bending (a degenerate pair for a round rod).
    Bending,
    /// Axial (longitudinal).
    Axial,
    /// Torsion about the axis.
    Torsion,
    /// Ovalling of the cross-section (harmonic n ≥ 2; solid model only): listed, not
    /// driven by any force of the model.
    Ovalling,
}

impl std::fmt::Display for ModeKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            ModeKind::Bending => "bending",
            ModeKind::Axial => "axial",
            ModeKind::Torsion => "torsion",
            ModeKind::Ovalling => "ovalling",
        })
    }
}

/// A natural mode of the rod.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Mode {
    /// 1-based index in ascending frequency over all kinds.
    pub index: usize,
    /// Natural frequency [Hz].
    pub frequency_hz: f64,
    /// Kind.
    pub kind: ModeKind,
    /// Order within its kind (1 = first bending, …).
    pub order: usize,
    /// Nodal shape (w, u or ψ at the mesh's nodes from x = 0; equally spaced within each
    /// segment), largest magnitude +1; empty for a mode of the solid model (its shapes
    /// are in [`SolidReport::solution`]).
    #[serde(skip)]
    pub shape: Vec<f64>,
}

/// Bending (under the axial load), axial and torsion modes of the scenario's rod,
/// merged in ascending order (see [`analyse`]).
pub fn modes(s: &ModalInput) -> Result<Vec<Mode>, ModalError> {
    analyse(s).map(|a| a.modes)
}

/// One point of the mesh-convergence series (the paper's Fig. 17).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ConvergencePoint {
    /// Elements (the mesh's, at least one per segment).
    pub elements: u32,
    /// First bending frequency [Hz].
    pub f1_hz: f64,
    /// Second bending frequency [Hz], if the mesh has one.
    pub f2_hz: Option<f64>,
}

/// Element counts of the convergence series.
pub const CONVERGENCE_ELEMENTS: [u32; 7] = [1, 2, 4, 8, 16, 32, 64];

/// First two bending frequencies of the scenario's model (profile, tip mass, axial
/// load) against the element count; meshes on which the rod buckles are left out.
pub fn convergence(s: &ModalInput) -> Vec<ConvergencePoint> {
    let line = s.line(s.mount == Mount::RodTip);
    let mut out: Vec<ConvergencePoint> = Vec::new();
    for &ne in &CONVERGENCE_ELEMENTS {
        let actual = line.mesh(ne).len() as u32;
        if out.last().is_some_and(|p| p.elements >= actual) {
            continue;
        }
        let Ok(Some(m)) =
            loaded_bending(&line, s.boundary, s.beam_theory, ne, s.axial_force_n(), 2)
        else {
            continue;
        };
        if let Some(f1) = m.first() {
            out.push(ConvergencePoint {
                elements: actual,
                f1_hz: f1.0,
                f2_hz: m.get(1).map(|x| x.0),
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_banded_solver_agrees_with_the_dense_solver_on_a_rod() {
        let rod = Rod {
            diameter_m: 0.03,
            length_m: 0.29,
            youngs_pa: 200e9,
            density_kg_m3: 7850.0,
            poisson: 0.29,
        };
        let ne = 60usize; // 120 DOF
        let sys = bending_system(
            &rod,
            Boundary::ClampedFree,
            BeamTheory::Timoshenko,
            ne as u32,
        );
        let sub = lowest_modes(&sys.k, &sys.m, 5).unwrap();
        let dense = generalized_eigen(&sys.k.to_dense(), &sys.m.to_dense()).unwrap();
        for i in 0..5 {
            assert!(
                (sub.values[i] - dense.values[i]).abs() < 1e-9 * dense.values[i],
                "mode {i}"
            );
        }
    }
}
