//! Solid model of the compensator rod: axisymmetric ring elements with Fourier
//! harmonics in θ. Pure computation, no web dependency.
//!
//! ```
//! use brakevib_physics::modal::{solid_modes, SolidInput, SolidModeKind};
//! // 30 × 290 mm AISI 1045, 3 mm mesh, harmonics 0–2, modes below 5 kHz:
//! let r = solid_modes(&SolidInput::plain_rod(30.0, 290.0))?;
//! let f1 = r.first(SolidModeKind::Bending).map_or(0.0, |m| m.frequency_hz);
//! assert!((f1 - 251.4).abs() < 0.3); // the 3-D solid's 251.4 Hz
//! // The Sturm count proves that no mode below 5 kHz is missing:
//! assert!(r.problems.iter().all(|p| p.sturm_count == p.found));
//! # Ok::<(), brakevib_physics::modal::ModalError>(())
//! ```
//!
//! # Model
//! The half-section (r, z), r from the axis to the segment radius and z from the fixed
//! end, is meshed with 8-node serendipity rectangles. Serendipity rather than 9-node
//! Lagrange: on the rectangular cells of this mesh both contain the complete quadratic
//! (and r²z, rz²), so they converge alike for the smooth modes asked for, while Q8 has
//! 23 % fewer nodes and a profile 1.5 instead of 2 node layers wide, which halves the
//! cost of the LDLᵀ factorisations that dominate the solve.
//!
//! The displacement of harmonic n is, [1] [2],
//!
//! ```text
//! u_r = U_r(r,z) cos nθ,   u_z = U_z(r,z) cos nθ,   u_θ = U_θ(r,z) sin nθ
//! ```
//! (the antisymmetric set, sin ↔ cos with u_θ → −u_θ, has the same frequencies for
//! n ≥ 1; for n = 0 it is the torsion problem u_θ = U_θ(r,z), solved on its own). The
//! strains, in engineering form,
//!
//! ```text
//! ε_r  = ∂U_r/∂r                          ┐
//! ε_z  = ∂U_z/∂z                          │ × cos nθ
//! ε_θ  = (U_r + n U_θ)/r                  │
//! γ_rz = ∂U_r/∂z + ∂U_z/∂r                ┘
//! γ_rθ = −n U_r/r + ∂U_θ/∂r − U_θ/r       ┐ × sin nθ
//! γ_zθ = ∂U_θ/∂z − n U_z/r                ┘
//! ```
//! with isotropic σ = D ε (λ = Eν/((1+ν)(1−2ν)), G = E/(2(1+ν))). The cos and the sin
//! groups are not coupled by D, so the θ integral is a factor c_n = ∫cos² nθ dθ = π
//! (n ≥ 1) or 2π (n = 0) and each harmonic is a 2-D problem:
//!
//! ```text
//! K = c_n ∫∫ Bᵀ D B r dr dz,   M = c_n ∫∫ ρ Nᵀ N r dr dz,   K φ = ω² M φ
//! ```
//! integrated with 3 × 3 Gauss points (exact for M and for the polynomial part of K on
//! rectangles). The 1/r terms are evaluated at the Gauss points, none of which lies on
//! r = 0.
//!
//! # Conditions on the axis and at the fixed end
//! On r = 0 the Cartesian displacement must not depend on θ. With
//! u_x = u_r cos θ − u_θ sin θ, u_y = u_r sin θ + u_θ cos θ this gives, per harmonic:
//!
//! ```text
//! n = 0:   U_r = 0, U_θ = 0            (U_z free: axial motion of the axis)
//! n = 1:   U_r + U_θ = 0, U_z = 0      (u_x = U_r: the axis translates sideways)
//! n ≥ 2:   U_r = U_θ = U_z = 0
//! ```
//! (for n = 1: u_x = U_r cos²θ − U_θ sin²θ and u_y = (U_r + U_θ) sin θ cos θ are
//! constant only if U_θ = −U_r; the same condition for the opposite sign convention of
//! u_θ reads U_r = U_θ). The n = 1 condition is imposed by giving each axis node one
//! DOF a with U_r = a, U_θ = −a. The end face z = 0 is fixed (all components zero),
//! as in the paper's 3-D model.
//!
//! # Threads
//! A threaded segment is meshed with its stiffness (root) diameter d₃ and its density is
//! scaled by (d_m/d₃)², so that its mass per length is that of the mass diameter d_m
//! ([`Segment::mass_diameter_mm`]). The thread's rotary and polar inertia then sit on
//! the smaller radius (a little low, by (d₃/d_m)² on the flank part): the same
//! idealisation as the beam model's stiffness, on the safe side for frequencies.
//!
//! # Eigensolver
//! K and M are stored in profile (skyline) form; the nodes are numbered layer by layer
//! along z, so each row is about 1.5 node layers long. For each harmonic:
//!
//! ```text
//! s = #{dᵢ < 0 in K − σM = L D Lᵀ},  σ = (2π f_max)²     (Sturm count [3])
//! shift-invert Lanczos on K⁻¹M, M-inner product, full reorthogonalisation [4]
//! ```
//! s = 0 needs no eigensolve. Otherwise the Lanczos run goes on until its Ritz values
//! below σ are converged and there are s of them. A converged Ritz value lies within
//! its bound of an eigenvalue, so s distinct converged values below σ are all the
//! eigenvalues there: that is the proof that no mode below `max_frequency_hz` is
//! missing. The count is returned with each problem ([`ProblemReport::sturm_count`]);
//! more converged values than s, or too few within the step budget, is
//! [`ModalError::SolidHarmonic`] (a Sturm mismatch).
//!
//! # Labels
//! n = 0 (U_r, U_z): axial if the kinetic energy of U_z exceeds that of U_r, else
//! radial; n = 0 (U_θ): torsion; n = 1: bending (each a degenerate pair in 3-D);
//! n = 2: ovalling; n ≥ 3: circumferential (n lobes).
//!
//! References:
//! 1. O. C. Zienkiewicz, R. L. Taylor, J. Z. Zhu, *The Finite Element Method: Its
//!    Basis and Fundamentals*, 7th ed., Butterworth-Heinemann 2013, chapter
//!    "Semi-analytical finite element processes", axisymmetric solids with
//!    non-symmetric loads (strains above); shape functions of the 8-node element in the
//!    chapter on element families.
//! 2. E. L. Wilson, "Structural analysis of axisymmetric solids", AIAA J. 3 (1965)
//!    2269–2274.
//! 3. K. J. Bathe, *Finite Element Procedures*, 2nd ed., 2014, chapter "Preliminaries
//!    to the solution of eigenproblems" (Sturm sequence property of LDLᵀ).
//! 4. T. Ericsson, A. Ruhe, "The spectral transformation Lánczos method for the
//!    numerical solution of large sparse generalized symmetric eigenvalue problems",
//!    Math. Comp. 35 (1980) 1251–1268.
//! 5. Lord Rayleigh, *The Theory of Sound*, vol. 1, 2nd ed., 1894, §157 (lateral
//!    inertia in longitudinal vibration; the tests' axial comparison).

mod element;
mod mesh;
mod modes;

use serde::Serialize;

pub use element::{Cell, Elastic, NODE_XI_ETA};
pub use mesh::SolidMesh;
pub use modes::{
    solid_convergence, solid_modes, ProblemReport, SolidConvergencePoint, SolidMode, SolidModeKind,
    SolidModes, SOLID_CONVERGENCE_MESH_MM,
};
pub use numerics::skyline::{eigen_below, Ldlt, LimitedEigen, Skyline};

use super::profile::{Segment, DIAMETER_RANGE_MM, LENGTH_RANGE_MM, MAX_SEGMENTS};
use super::ModalError;
use mesh::MeshSegment;

/// Allowed element size [mm].
pub const MESH_RANGE_MM: (f64, f64) = (0.5, 50.0);
/// Allowed Young's modulus [GPa].
pub const YOUNGS_RANGE_GPA: (f64, f64) = (1.0, 1000.0);
/// Allowed density [kg/m³].
pub const DENSITY_RANGE_KG_M3: (f64, f64) = (100.0, 30000.0);
/// Allowed Poisson's ratio [-] (below 0.5, where the displacement element locks).
pub const POISSON_RANGE: (f64, f64) = (0.0, 0.49);
/// Allowed frequency limit [Hz].
pub const MAX_FREQUENCY_RANGE_HZ: (f64, f64) = (1.0, 200_000.0);
/// Highest harmonic n that may be asked for.
pub const MAX_HARMONIC: u32 = 8;
/// Most modes per problem (harmonic) below the limit.
pub const MAX_MODES_PER_PROBLEM: usize = 60;
/// Largest estimated profile of one matrix [stored entries] (8 bytes each; K, M and a
/// factor are held at once).
pub const MAX_PROFILE_ENTRIES: usize = 8_000_000;

/// Input of the solid model.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SolidInput {
    /// Segments from the fixed end (at least 1, at most 16).
    pub segments: Vec<Segment>,
    /// Young's modulus E [GPa], 1 ≤ E ≤ 1000.
    pub youngs_modulus_gpa: f64,
    /// Density ρ [kg/m³], 100 ≤ ρ ≤ 30 000.
    pub density_kg_m3: f64,
    /// Poisson's ratio ν [-], 0 ≤ ν ≤ 0.49.
    pub poisson_ratio: f64,
    /// Element size h [mm], 0.5 ≤ h ≤ 50 (elements are at most h in r and z).
    pub mesh_mm: f64,
    /// Modes are sought below this frequency f_max [Hz], 1 ≤ f_max ≤ 200 000.
    pub max_frequency_hz: f64,
    /// Harmonics 0 … n_max are solved [-], 0 ≤ n_max ≤ 8.
    pub max_harmonic: u32,
}

impl SolidInput {
    /// A plain rod of AISI 1045 (E 200 GPa, ρ 7850 kg/m³, ν 0.29), 3 mm mesh, modes
    /// to 5 kHz, harmonics 0–2.
    pub fn plain_rod(diameter_mm: f64, length_mm: f64) -> Self {
        SolidInput {
            segments: vec![Segment::plain(diameter_mm, length_mm)],
            youngs_modulus_gpa: 200.0,
            density_kg_m3: 7850.0,
            poisson_ratio: 0.29,
            mesh_mm: 3.0,
            max_frequency_hz: 5000.0,
            max_harmonic: 2,
        }
    }

    /// Checks every field; the error names the field, its unit and its range.
    pub fn validate(&self) -> Result<(), ModalError> {
        fn check(
            field: String,
            value: f64,
            (lo, hi): (f64, f64),
            unit: &str,
        ) -> Result<(), ModalError> {
            if value.is_finite() && (lo..=hi).contains(&value) {
                Ok(())
            } else {
                Err(ModalError::SolidOutOfRange {
                    field,
                    value,
                    range: format!("in [{lo}, {hi}]{unit}"),
                })
            }
        }
        let count = self.segments.len();
        if count == 0 || count > MAX_SEGMENTS {
            return Err(ModalError::SolidOutOfRange {
                field: "segments".into(),
                value: count as f64,
                range: format!("1 to {MAX_SEGMENTS} segments"),
            });
        }
        for (i, s) in self.segments.iter().enumerate() {
            check(
                format!("segments[{i}].diameter_mm"),
                s.diameter_mm,
                DIAMETER_RANGE_MM,
                " mm",
            )?;
            check(
                format!("segments[{i}].length_mm"),
                s.length_mm,
                LENGTH_RANGE_MM,
                " mm",
            )?;
            if let Some(p) = s.thread_pitch_mm {
                let max_pitch = 0.5 * s.diameter_mm / super::profile::ROOT_DIAMETER_PER_PITCH;
                check(
                    format!("segments[{i}].thread_pitch_mm"),
                    p,
                    (0.05, max_pitch),
                    " mm (root diameter at least half the major diameter)",
                )?;
            }
        }
        check(
            "youngs_modulus_gpa".into(),
            self.youngs_modulus_gpa,
            YOUNGS_RANGE_GPA,
            " GPa",
        )?;
        check(
            "density_kg_m3".into(),
            self.density_kg_m3,
            DENSITY_RANGE_KG_M3,
            " kg/m³",
        )?;
        check(
            "poisson_ratio".into(),
            self.poisson_ratio,
            POISSON_RANGE,
            "",
        )?;
        check("mesh_mm".into(), self.mesh_mm, MESH_RANGE_MM, " mm")?;
        check(
            "max_frequency_hz".into(),
            self.max_frequency_hz,
            MAX_FREQUENCY_RANGE_HZ,
            " Hz",
        )?;
        if self.max_harmonic > MAX_HARMONIC {
            return Err(ModalError::SolidOutOfRange {
                field: "max_harmonic".into(),
                value: self.max_harmonic as f64,
                range: format!("in [0, {MAX_HARMONIC}]"),
            });
        }
        let entries = self.estimated_profile_entries();
        if entries > MAX_PROFILE_ENTRIES as f64 {
            return Err(ModalError::SolidTooLarge {
                entries: entries as usize,
                limit: MAX_PROFILE_ENTRIES,
                mesh_mm: self.mesh_mm,
            });
        }
        Ok(())
    }

    /// Upper estimate of the stored entries of one matrix of an n ≥ 1 harmonic: DOF ×
    /// row length, from the element counts (no mesh is built).
    pub fn estimated_profile_entries(&self) -> f64 {
        let h = self.mesh_mm;
        let r_max = self
            .segments
            .iter()
            .map(|s| 0.5 * s.stiffness_diameter_mm())
            .fold(0.0, f64::max);
        // Radial divisions: at most ⌈R/h⌉ plus one per distinct radius.
        let nr = (r_max / h).ceil() + self.segments.len() as f64;
        let nz: f64 = self
            .segments
            .iter()
            .map(|s| (s.length_mm / h).ceil().max(1.0))
            .sum();
        let dof = 3.0 * (nz + 1.0) * (3.0 * nr + 2.0);
        dof * 3.0 * (3.0 * nr + 3.0)
    }

    fn mesh_segments(&self) -> Vec<MeshSegment> {
        self.segments
            .iter()
            .map(|s| {
                let dk = s.stiffness_diameter_mm();
                let dm = s.mass_diameter_mm();
                MeshSegment {
                    radius_m: 0.5e-3 * dk,
                    length_m: 1e-3 * s.length_mm,
                    density_kg_m3: self.density_kg_m3 * (dm / dk).powi(2),
                }
            })
            .collect()
    }

    /// The mesh of the half-section (validates first).
    pub fn mesh(&self) -> Result<SolidMesh, ModalError> {
        self.validate()?;
        Ok(SolidMesh::new(&self.mesh_segments(), 1e-3 * self.mesh_mm))
    }

    /// Elastic constants [Pa].
    pub fn elastic(&self) -> Elastic {
        Elastic::new(self.youngs_modulus_gpa * 1e9, self.poisson_ratio)
    }
}

/// One 2-D eigenproblem of the harmonic expansion.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Problem {
    /// n = 0, (U_r, U_z): axial and radial modes.
    AxialRadial,
    /// n = 0, U_θ: torsion.
    Torsion,
    /// n ≥ 1, (U_r, U_z, U_θ).
    Harmonic(u32),
}

impl Problem {
    /// Harmonic n.
    pub fn harmonic(&self) -> u32 {
        match self {
            Problem::AxialRadial | Problem::Torsion => 0,
            Problem::Harmonic(n) => *n,
        }
    }
    /// Components of the problem (0 = U_r, 1 = U_z, 2 = U_θ).
    pub fn components(&self) -> &'static [usize] {
        match self {
            Problem::AxialRadial => &[0, 1],
            Problem::Torsion => &[2],
            Problem::Harmonic(_) => &[0, 1, 2],
        }
    }
    /// Problems of harmonics 0 … n_max.
    pub fn up_to(max_harmonic: u32) -> Vec<Problem> {
        let mut p = vec![Problem::AxialRadial, Problem::Torsion];
        p.extend((1..=max_harmonic).map(Problem::Harmonic));
        p
    }
}

/// Conditions on the axis r = 0. Only [`AxisCondition::Regular`] is right; the others
/// exist to show (in the tests) what wrong conditions do.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum AxisCondition {
    /// The regularity conditions of the module doc, per harmonic.
    Regular,
    /// No condition on the axis.
    Free,
    /// Every component zero on the axis.
    Clamped,
    /// n = 1 with the sign of the condition flipped (U_r = +U_θ), the likely slip.
    #[cfg(test)]
    OppositeSign,
}

/// Supports of an assembled problem.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Supports {
    /// Whether the end face z = 0 is fixed (false: the free body, for rigid modes).
    pub fixed_end: bool,
    /// Axis conditions.
    pub axis: AxisCondition,
}

impl Supports {
    /// The model's supports: fixed end face, regular axis.
    pub const MODEL: Supports = Supports {
        fixed_end: true,
        axis: AxisCondition::Regular,
    };
}

/// A free DOF of a node component: its index and the factor (U = factor · x[index]).
pub type DofRef = Option<(usize, f64)>;

/// The assembled, constrained K and M of one problem.
#[derive(Clone, Debug)]
pub struct SolidSystem {
    /// The problem.
    pub problem: Problem,
    /// Stiffness [N/m] over the free DOFs.
    pub k: Skyline,
    /// Mass [kg] over the free DOFs.
    pub m: Skyline,
    /// Per node, per component (U_r, U_z, U_θ): the free DOF, if any.
    pub dofs: Vec<[DofRef; 3]>,
}

impl SolidSystem {
    /// Free DOFs.
    pub fn dof(&self) -> usize {
        self.k.order()
    }
    /// Nodal amplitudes (U_r, U_z, U_θ) of a free vector.
    pub fn expand(&self, x: &[f64]) -> Vec<[f64; 3]> {
        self.dofs
            .iter()
            .map(|d| d.map(|c| c.map_or(0.0, |(g, s)| s * x[g])))
            .collect()
    }
    /// The free vector of a nodal field (U_r, U_z, U_θ) given at the nodes; components
    /// that supports remove are dropped (the field should satisfy them).
    pub fn restrict(&self, field: &[[f64; 3]]) -> Vec<f64> {
        let mut x = vec![0.0; self.dof()];
        for (d, f) in self.dofs.iter().zip(field) {
            for c in 0..3 {
                if let Some((g, s)) = d[c] {
                    x[g] = f[c] / s;
                }
            }
        }
        x
    }
}

/// Assembles K and M of `problem` on `mesh`.
pub fn assemble(
    mesh: &SolidMesh,
    elastic: &Elastic,
    problem: Problem,
    supports: Supports,
) -> SolidSystem {
    let n = problem.harmonic();
    let comps = problem.components();
    let mut dofs: Vec<[DofRef; 3]> = Vec::with_capacity(mesh.nodes.len());
    let mut next = 0usize;
    let mut new = || {
        next += 1;
        next - 1
    };
    for node in 0..mesh.nodes.len() {
        let mut d: [DofRef; 3] = [None; 3];
        let fixed = supports.fixed_end && mesh.on_fixed_face(node);
        if !fixed {
            let axis = mesh.on_axis(node);
            match (axis, supports.axis, n) {
                (false, _, _) | (true, AxisCondition::Free, _) => {
                    for &c in comps {
                        d[c] = Some((new(), 1.0));
                    }
                }
                (true, AxisCondition::Clamped, _) => {}
                (true, AxisCondition::Regular, 0) => {
                    if comps.contains(&1) {
                        d[1] = Some((new(), 1.0));
                    }
                }
                (true, AxisCondition::Regular, 1) => {
                    let g = new();
                    d[0] = Some((g, 1.0));
                    d[2] = Some((g, -1.0));
                }
                (true, AxisCondition::Regular, _) => {}
                #[cfg(test)]
                (true, AxisCondition::OppositeSign, _) => {
                    let g = new();
                    d[0] = Some((g, 1.0));
                    d[2] = Some((g, 1.0));
                }
            }
        }
        dofs.push(d);
    }
    let ndof = next;
    // Profile: each row starts at the smallest DOF of the elements that touch it.
    let mut first: Vec<usize> = (0..ndof).collect();
    let element_dofs = |el: &[usize; 8]| {
        let mut out: Vec<(usize, usize, usize, f64)> = Vec::with_capacity(24); // (local a, comp, dof, factor)
        for (a, &node) in el.iter().enumerate() {
            for &c in comps {
                if let Some((g, s)) = dofs[node][c] {
                    out.push((a, c, g, s));
                }
            }
        }
        out
    };
    for el in &mesh.elements {
        let ed = element_dofs(el);
        if let Some(lo) = ed.iter().map(|x| x.2).min() {
            for &(_, _, g, _) in &ed {
                first[g] = first[g].min(lo);
            }
        }
    }
    let mut k = Skyline::zeros(first.clone());
    let mut m = Skyline::zeros(first);
    let cell_matrices: Vec<_> = mesh
        .cells
        .iter()
        .map(|c| element::matrices(c, elastic, n))
        .collect();
    for (e, el) in mesh.elements.iter().enumerate() {
        let (ke, me) = &cell_matrices[mesh.element_cell[e]];
        let ed = element_dofs(el);
        for &(a, ca, ga, sa) in &ed {
            for &(b, cb, gb, sb) in &ed {
                if ga < gb {
                    continue;
                }
                let f = sa * sb;
                k.add(ga, gb, f * ke[3 * a + ca][3 * b + cb]);
                if ca == cb {
                    m.add(ga, gb, f * me[a][b]);
                }
            }
        }
    }
    SolidSystem {
        problem,
        k,
        m,
        dofs,
    }
}

#[cfg(test)]
mod tests;
