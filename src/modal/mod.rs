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
//! References:
//! 1. Z. Friedman, J. B. Kosmatka, "An improved two-node Timoshenko beam finite
//!    element", Computers & Structures 47 (1993) 473–481.
//! 2. G. R. Cowper, "The shear coefficient in Timoshenko's beam theory", J. Appl.
//!    Mech. 33 (1966) 335–340.
//! 3. S. M. Han, H. Benaroya, T. Wei, "Dynamics of transversely vibrating beams using
//!    four engineering theories", J. Sound Vib. 225 (1999) 935–988 (closed forms used
//!    in the tests).

mod beam;
mod eigen;
pub mod profile;
pub mod solid;

use serde::Serialize;

pub use beam::{bar_modes, bar_system, bending_element, bending_modes, bending_system, System};
pub use eigen::{generalized_eigen, lowest_modes, Band, BandCholesky, Eigen, DENSE_MAX_DOF};
pub use profile::{Segment, Segments};
pub use solid::{
    solid_convergence, solid_modes, SolidConvergencePoint, SolidInput, SolidMode, SolidModeKind,
    SolidModes, SOLID_CONVERGENCE_MESH_MM,
};

use crate::error::ModalError;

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

/// Input of the modal stage: the compensator rod and its mesh (built by
/// [`crate::inputs::modal`]). The chain keeps the last modes keyed by this value, so a
/// change of any field recomputes them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModalInput {
    /// Rod diameter d [mm].
    pub compensator_diameter_mm: f64,
    /// Rod length L [mm].
    pub compensator_length_mm: f64,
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
    /// Elements along the rod [-].
    pub elements: u32,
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
    /// The scenario's compensator.
    pub fn from_input(s: &ModalInput) -> Self {
        Rod {
            diameter_m: s.compensator_diameter_mm / 1000.0,
            length_m: s.compensator_length_mm / 1000.0,
            youngs_pa: s.youngs_modulus_gpa * 1e9,
            density_kg_m3: s.density_kg_m3,
            poisson: s.poisson_ratio,
        }
    }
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
}

impl std::fmt::Display for ModeKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            ModeKind::Bending => "bending",
            ModeKind::Axial => "axial",
            ModeKind::Torsion => "torsion",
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
    /// Nodal shape (w, u or ψ at x_i = i L/n), largest magnitude +1.
    #[serde(skip)]
    pub shape: Vec<f64>,
}

/// Bending, axial and torsion modes of the scenario's rod, merged in ascending order.
pub fn modes(s: &ModalInput) -> Result<Vec<Mode>, ModalError> {
    let rod = Rod::from_input(s);
    let mut all = Vec::new();
    let mut push = |kind, list: Vec<(f64, Vec<f64>)>| {
        for (o, (f, shape)) in list.into_iter().enumerate() {
            all.push(Mode {
                index: 0,
                frequency_hz: f,
                kind,
                order: o + 1,
                shape,
            });
        }
    };
    push(
        ModeKind::Bending,
        bending_modes(&rod, s.boundary, s.beam_theory, s.elements, 4)?,
    );
    push(
        ModeKind::Axial,
        bar_modes(&rod, s.boundary, false, s.elements, 2)?,
    );
    push(
        ModeKind::Torsion,
        bar_modes(&rod, s.boundary, true, s.elements, 2)?,
    );
    all.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    for (i, m) in all.iter_mut().enumerate() {
        m.index = i + 1;
    }
    Ok(all)
}

/// One point of the mesh-convergence series (the paper's Fig. 17).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ConvergencePoint {
    /// Elements.
    pub elements: u32,
    /// First bending frequency [Hz].
    pub f1_hz: f64,
    /// Second bending frequency [Hz], if the mesh has one.
    pub f2_hz: Option<f64>,
}

/// Element counts of the convergence series.
pub const CONVERGENCE_ELEMENTS: [u32; 7] = [1, 2, 4, 8, 16, 32, 64];

/// First two bending frequencies against the element count.
pub fn convergence(s: &ModalInput) -> Vec<ConvergencePoint> {
    let rod = Rod::from_input(s);
    CONVERGENCE_ELEMENTS
        .iter()
        .filter_map(|&ne| {
            let m = bending_modes(&rod, s.boundary, s.beam_theory, ne, 2).ok()?;
            Some(ConvergencePoint {
                elements: ne,
                f1_hz: m.first()?.0,
                f2_hz: m.get(1).map(|x| x.0),
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DVector;

    #[test]
    fn band_cholesky_solves_like_dense() {
        let mut a = Band::zeros(6, 2);
        for i in 0..6 {
            a.add(i, i, 4.0 + i as f64);
            if i >= 1 {
                a.add(i, i - 1, -1.0);
            }
            if i >= 2 {
                a.add(i, i - 2, 0.5);
            }
        }
        let dense = a.to_dense();
        let rhs = DVector::from_fn(6, |i, _| (i as f64).sin() + 1.0);
        let want = dense.clone().cholesky().unwrap().solve(&rhs);
        let mut x: Vec<f64> = rhs.iter().copied().collect();
        a.cholesky("test").unwrap().solve(&mut x);
        for i in 0..6 {
            assert!((x[i] - want[i]).abs() < 1e-13);
        }
    }

    #[test]
    fn subspace_iteration_agrees_with_the_dense_solver() {
        let rod = Rod {
            diameter_m: 0.03,
            length_m: 0.29,
            youngs_pa: 200e9,
            density_kg_m3: 7850.0,
            poisson: 0.29,
        };
        let ne = 60usize; // 120 DOF > DENSE_MAX_DOF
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
