//! The rod's finite elements: Timoshenko / Euler–Bernoulli bending (with its geometric
//! stiffness), axial and torsion bars, their assembly with the supports and the tip
//! mass, and the lowest modes of each.
//!
//! The rod is a [`Line`]: segments from the fixed end, each with its own cross-section
//! (stiffness from the segment's root diameter, mass from its mean diameter, see
//! [`super::profile`]). The mesh has a node at every step; each element takes the
//! properties of the segment it lies in.
//!
//! Geometric stiffness (compressive axial force P, consistent with the element's
//! interdependent interpolation of w; Przemieniecki [1], §15.4, with shear deformation):
//!
//! ```text
//! K_G = P ∫ N_w'ᵀ N_w' dx
//!     = P / (30 ℓ (1+Φ)²) · ⎡ 36+60Φ+30Φ²   3ℓ              −(36+60Φ+30Φ²)   3ℓ              ⎤
//!                           ⎢ 3ℓ            (4+5Φ+2.5Φ²)ℓ²   −3ℓ              −(1+5Φ+2.5Φ²)ℓ² ⎥
//!                           ⎢ −(36+60Φ+30Φ²) −3ℓ             36+60Φ+30Φ²      −3ℓ             ⎥
//!                           ⎣ 3ℓ            −(1+5Φ+2.5Φ²)ℓ²  −3ℓ              (4+5Φ+2.5Φ²)ℓ²  ⎦
//! ```
//! (Φ = 0: the classical Euler–Bernoulli K_G). The loaded stiffness is K − P K_G;
//! tension (P < 0) stiffens, compression softens, and K φ = P K_G φ gives the buckling
//! loads. A unit test checks the closed form against Gauss quadrature of N_w'ᵀ N_w'.
//!
//! 1. J. S. Przemieniecki, *Theory of Matrix Structural Analysis*, McGraw-Hill 1968
//!    (Dover 1985), ch. 15 "Stability analysis", geometric stiffness of a beam element
//!    including shear deformation.

use super::profile::Segment;
use super::ModalError;
use super::{BeamTheory, Boundary, Rod};
use crate::choice::Choice;
use numerics::eigen::{lowest_modes, Band};
use numerics::error::EigenError;

/// Which DOFs a support fixes: (bending w, bending θ, axial/torsion).
fn fixed(b: Boundary, end: usize) -> (bool, bool, bool) {
    let clamped = (true, true, true);
    let pinned = (true, false, true);
    let free = (false, false, false);
    match (b, end) {
        (Boundary::ClampedFree, 0) => clamped,
        (Boundary::ClampedFree, _) => free,
        (Boundary::PinnedPinned, _) => pinned,
        (Boundary::ClampedPinned, 0) => clamped,
        (Boundary::ClampedPinned, _) => pinned,
        (Boundary::ClampedClamped, _) => clamped,
    }
}

/// The rod as the finite elements see it: material, segments from the fixed end
/// (x = 0) and a point mass at x = L.
#[derive(Clone, Debug, PartialEq)]
pub struct Line {
    /// Young's modulus E [Pa].
    pub youngs_pa: f64,
    /// Density ρ [kg/m³].
    pub density_kg_m3: f64,
    /// Poisson's ratio ν [-].
    pub poisson: f64,
    /// Segments from x = 0 (diameters and lengths in mm); at least one.
    pub segments: Vec<Segment>,
    /// Point mass at x = L [kg], translational only (no rotary inertia): it adds to the
    /// bending w and the axial u of the last node.
    pub tip_mass_kg: f64,
}

impl Line {
    /// The plain rod, without a tip mass.
    pub fn uniform(rod: &Rod) -> Self {
        Line {
            youngs_pa: rod.youngs_pa,
            density_kg_m3: rod.density_kg_m3,
            poisson: rod.poisson,
            segments: vec![Segment::plain(
                rod.diameter_m * 1000.0,
                rod.length_m * 1000.0,
            )],
            tip_mass_kg: 0.0,
        }
    }

    /// Total length L [m].
    pub fn length_m(&self) -> f64 {
        self.segments.iter().map(|s| s.length_mm).sum::<f64>() / 1000.0
    }

    /// Mass of the rod (without the tip mass) [kg], from the mass diameters.
    pub fn rod_mass_kg(&self) -> f64 {
        self.segments
            .iter()
            .map(|s| self.mass_rod(s).area_m2() * s.length_mm / 1000.0)
            .sum::<f64>()
            * self.density_kg_m3
    }

    /// The segment's load-carrying section as a rod (stiffness diameter).
    pub fn stiffness_rod(&self, s: &Segment) -> Rod {
        self.rod_of(s.stiffness_diameter_mm(), s.length_mm)
    }

    /// The segment's mass-carrying section as a rod (mass diameter).
    pub fn mass_rod(&self, s: &Segment) -> Rod {
        self.rod_of(s.mass_diameter_mm(), s.length_mm)
    }

    fn rod_of(&self, d_mm: f64, l_mm: f64) -> Rod {
        Rod {
            diameter_m: d_mm / 1000.0,
            length_m: l_mm / 1000.0,
            youngs_pa: self.youngs_pa,
            density_kg_m3: self.density_kg_m3,
            poisson: self.poisson,
        }
    }

    /// Elements per segment for about `elements` in all: at least one per segment, the
    /// rest shared by length (largest remainder), so that a node lies at every step.
    pub fn elements_per_segment(&self, elements: u32) -> Vec<usize> {
        let n_seg = self.segments.len();
        let n = (elements as usize).max(n_seg);
        let total: f64 = self.segments.iter().map(|s| s.length_mm).sum();
        let target: Vec<f64> = self
            .segments
            .iter()
            .map(|s| n as f64 * s.length_mm / total)
            .collect();
        let mut counts = vec![1usize; n_seg];
        for _ in n_seg..n {
            // The segment furthest below its share gets the next element.
            let (i, _) = target
                .iter()
                .zip(&counts)
                .map(|(t, &c)| t - c as f64)
                .enumerate()
                .fold((0, f64::NEG_INFINITY), |best, (i, d)| {
                    if d > best.1 {
                        (i, d)
                    } else {
                        best
                    }
                });
            counts[i] += 1;
        }
        counts
    }

    /// The mesh: (element length [m], segment index) from x = 0.
    pub fn mesh(&self, elements: u32) -> Vec<(f64, usize)> {
        let counts = self.elements_per_segment(elements);
        let mut out = Vec::with_capacity(counts.iter().sum());
        for (i, (s, &c)) in self.segments.iter().zip(&counts).enumerate() {
            let le = s.length_mm / 1000.0 / c as f64;
            out.extend(std::iter::repeat_n((le, i), c));
        }
        out
    }
}

/// Assembled, constrained matrices and the map from full DOFs to free ones.
#[derive(Clone, Debug)]
pub struct System {
    /// Stiffness over the free DOFs [N/m, N, N·m].
    pub k: Band,
    /// Mass over the free DOFs [kg, kg·m, kg·m²].
    pub m: Band,
    /// Geometric stiffness per unit compressive axial force over the free DOFs [1/m, …]
    /// (zero for the axial and torsion bars): the loaded stiffness is K − P·K_G.
    pub kg: Band,
    /// Full DOF index → free DOF index (`None` where a support fixes it).
    pub free: Vec<Option<usize>>,
}

fn assemble<const D: usize>(
    per_node: usize,
    free: &[Option<usize>],
    nfree: usize,
    mats: &[[[f64; D]; D]],
) -> Band {
    let mut k = Band::zeros(nfree, 2 * per_node - 1);
    for (e, ke) in mats.iter().enumerate() {
        for a in 0..D {
            let Some(ia) = free[e * per_node + a] else {
                continue;
            };
            for bb in 0..=a {
                let Some(ib) = free[e * per_node + bb] else {
                    continue;
                };
                k.add(ia, ib, ke[a][bb]);
            }
        }
    }
    k
}

fn free_map(fixed_dof: &[bool]) -> (Vec<Option<usize>>, usize) {
    let mut free = Vec::with_capacity(fixed_dof.len());
    let mut nfree = 0;
    for &f in fixed_dof {
        free.push(if f {
            None
        } else {
            nfree += 1;
            Some(nfree - 1)
        });
    }
    (free, nfree)
}

/// Shear parameter Φ = 12EI/(κGA ℓ²) of a Timoshenko element (0 for Euler–Bernoulli).
fn shear_parameter(stiff: &Rod, theory: BeamTheory, le: f64) -> f64 {
    match theory {
        BeamTheory::EulerBernoulli => 0.0,
        BeamTheory::Timoshenko => {
            12.0 * stiff.youngs_pa * stiff.second_moment_m4()
                / (stiff.cowper_kappa() * stiff.shear_modulus_pa() * stiff.area_m2() * le * le)
        }
    }
}

/// A 4 × 4 element matrix (DOFs w1 θ1 w2 θ2).
pub type Element4 = [[f64; 4]; 4];

/// A mode: frequency [Hz] and its nodal shape (largest magnitude +1).
pub type ModeShape = (f64, Vec<f64>);

/// Element matrices of a two-node bending element of length `le` [m] (DOFs w1 θ1 w2 θ2).
pub fn bending_element(rod: &Rod, theory: BeamTheory, le: f64) -> ([[f64; 4]; 4], [[f64; 4]; 4]) {
    let (k, m, _) = bending_element_matrices(rod, rod, theory, le);
    (k, m)
}

/// Stiffness, mass and geometric stiffness (per unit compressive force [1/m]) of a
/// bending element of length `le` [m]: stiffness and Φ from `stiff`'s section, mass
/// and rotary inertia from `mass`'s.
pub fn bending_element_matrices(
    stiff: &Rod,
    mass: &Rod,
    theory: BeamTheory,
    le: f64,
) -> (Element4, Element4, Element4) {
    let (e, i) = (stiff.youngs_pa, stiff.second_moment_m4());
    let (rho, a_m, i_m) = (mass.density_kg_m3, mass.area_m2(), mass.second_moment_m4());
    let phi = shear_parameter(stiff, theory, le);
    let rotary = theory == BeamTheory::Timoshenko;
    let l = le;
    let kc = e * i / (l.powi(3) * (1.0 + phi));
    let k = [
        [12.0, 6.0 * l, -12.0, 6.0 * l],
        [6.0 * l, (4.0 + phi) * l * l, -6.0 * l, (2.0 - phi) * l * l],
        [-12.0, -6.0 * l, 12.0, -6.0 * l],
        [6.0 * l, (2.0 - phi) * l * l, -6.0 * l, (4.0 + phi) * l * l],
    ]
    .map(|r| r.map(|v| v * kc));
    let p2 = phi * phi;
    let mt = rho * a_m * l / (210.0 * (1.0 + phi).powi(2));
    let m11 = 70.0 * p2 + 147.0 * phi + 78.0;
    let m12 = (35.0 * p2 + 77.0 * phi + 44.0) * l / 4.0;
    let m13 = 35.0 * p2 + 63.0 * phi + 27.0;
    let m14 = -(35.0 * p2 + 63.0 * phi + 26.0) * l / 4.0;
    let m22 = (7.0 * p2 + 14.0 * phi + 8.0) * l * l / 4.0;
    let m24 = -(7.0 * p2 + 14.0 * phi + 6.0) * l * l / 4.0;
    let mut m = [
        [m11, m12, m13, m14],
        [m12, m22, -m14, m24],
        [m13, -m14, m11, -m12],
        [m14, m24, -m12, m22],
    ]
    .map(|r| r.map(|v| v * mt));
    if rotary {
        let mr = rho * i_m / (30.0 * (1.0 + phi).powi(2) * l);
        let r12 = (3.0 - 15.0 * phi) * l;
        let r22 = (10.0 * p2 + 5.0 * phi + 4.0) * l * l;
        let r24 = (5.0 * p2 - 5.0 * phi - 1.0) * l * l;
        let r = [
            [36.0, r12, -36.0, r12],
            [r12, r22, -r12, r24],
            [-36.0, -r12, 36.0, -r12],
            [r12, r24, -r12, r22],
        ];
        for (row, rrow) in m.iter_mut().zip(r) {
            for (v, rv) in row.iter_mut().zip(rrow) {
                *v += mr * rv;
            }
        }
    }
    let g = 1.0 / (30.0 * l * (1.0 + phi).powi(2));
    let g11 = 36.0 + 60.0 * phi + 30.0 * p2;
    let g22 = (4.0 + 5.0 * phi + 2.5 * p2) * l * l;
    let g24 = -(1.0 + 5.0 * phi + 2.5 * p2) * l * l;
    let g12 = 3.0 * l;
    let kg = [
        [g11, g12, -g11, g12],
        [g12, g22, -g12, g24],
        [-g11, -g12, g11, -g12],
        [g12, g24, -g12, g22],
    ]
    .map(|r| r.map(|v| v * g));
    (k, m, kg)
}

/// The constrained bending system (DOFs w_i, θ_i per node) of `elements` equal elements.
pub fn bending_system(rod: &Rod, boundary: Boundary, theory: BeamTheory, elements: u32) -> System {
    line_bending_system(&Line::uniform(rod), boundary, theory, elements)
}

/// The constrained bending system of a stepped rod with its tip mass.
pub fn line_bending_system(
    line: &Line,
    boundary: Boundary,
    theory: BeamTheory,
    elements: u32,
) -> System {
    let mesh = line.mesh(elements);
    let ne = mesh.len();
    let nodes = ne + 1;
    let mut fixed_dof = vec![false; 2 * nodes];
    for (end, node) in [(0, 0), (1, ne)] {
        let (w, th, _) = fixed(boundary, end);
        fixed_dof[2 * node] |= w;
        fixed_dof[2 * node + 1] |= th;
    }
    let (free, nfree) = free_map(&fixed_dof);
    let rods: Vec<(Rod, Rod)> = line
        .segments
        .iter()
        .map(|s| (line.stiffness_rod(s), line.mass_rod(s)))
        .collect();
    let mats: Vec<_> = mesh
        .iter()
        .map(|&(le, seg)| bending_element_matrices(&rods[seg].0, &rods[seg].1, theory, le))
        .collect();
    let k = assemble(
        2,
        &free,
        nfree,
        &mats.iter().map(|m| m.0).collect::<Vec<_>>(),
    );
    let mut m = assemble(
        2,
        &free,
        nfree,
        &mats.iter().map(|m| m.1).collect::<Vec<_>>(),
    );
    let kg = assemble(
        2,
        &free,
        nfree,
        &mats.iter().map(|m| m.2).collect::<Vec<_>>(),
    );
    if let Some(tip) = free[2 * ne] {
        m.add(tip, tip, line.tip_mass_kg);
    }
    System { k, m, kg, free }
}

/// The `count` lowest bending modes: (frequency [Hz], nodal w normalised), ascending.
pub fn bending_modes(
    rod: &Rod,
    boundary: Boundary,
    theory: BeamTheory,
    elements: u32,
    count: usize,
) -> Result<Vec<(f64, Vec<f64>)>, ModalError> {
    solve(
        bending_system(rod, boundary, theory, elements),
        count,
        2,
        boundary,
        elements,
    )
}

/// The constrained axial (`torsion = false`) or torsional system, one DOF per node.
pub fn bar_system(rod: &Rod, boundary: Boundary, torsion: bool, elements: u32) -> System {
    line_bar_system(&Line::uniform(rod), boundary, torsion, elements)
}

/// The constrained axial or torsional system of a stepped rod; the tip mass adds to the
/// axial u of the last node (it has no rotary inertia about the axis).
pub fn line_bar_system(line: &Line, boundary: Boundary, torsion: bool, elements: u32) -> System {
    let mesh = line.mesh(elements);
    let ne = mesh.len();
    let nodes = ne + 1;
    let mut fixed_dof = vec![false; nodes];
    fixed_dof[0] = fixed(boundary, 0).2;
    fixed_dof[ne] |= fixed(boundary, 1).2;
    let (free, nfree) = free_map(&fixed_dof);
    let (mut ks, mut ms) = (Vec::with_capacity(ne), Vec::with_capacity(ne));
    for &(le, seg) in &mesh {
        let s = &line.segments[seg];
        let (rk, rm) = (line.stiffness_rod(s), line.mass_rod(s));
        let (stiff, inertia) = if torsion {
            (
                rk.shear_modulus_pa() * rk.polar_moment_m4(),
                rm.density_kg_m3 * rm.polar_moment_m4(),
            )
        } else {
            (rk.youngs_pa * rk.area_m2(), rm.density_kg_m3 * rm.area_m2())
        };
        let k = stiff / le;
        let m = inertia * le / 6.0;
        ks.push([[k, -k], [-k, k]]);
        ms.push([[2.0 * m, m], [m, 2.0 * m]]);
    }
    let k = assemble(1, &free, nfree, &ks);
    let mut m = assemble(1, &free, nfree, &ms);
    if !torsion {
        if let Some(tip) = free[ne] {
            m.add(tip, tip, line.tip_mass_kg);
        }
    }
    let kg = Band::zeros(nfree, 1);
    System { k, m, kg, free }
}

/// The `count` lowest axial (`torsion = false`) or torsional modes.
pub fn bar_modes(
    rod: &Rod,
    boundary: Boundary,
    torsion: bool,
    elements: u32,
    count: usize,
) -> Result<Vec<(f64, Vec<f64>)>, ModalError> {
    solve(
        bar_system(rod, boundary, torsion, elements),
        count,
        1,
        boundary,
        elements,
    )
}

/// The `count` lowest modes of an assembled system: (frequency [Hz], nodal shape of the
/// first DOF per node, largest magnitude +1).
pub fn solve(
    sys: System,
    count: usize,
    per_node: usize,
    boundary: Boundary,
    elements: u32,
) -> Result<Vec<(f64, Vec<f64>)>, ModalError> {
    if sys.k.order() == 0 {
        return Err(ModalError::NoFreeDof {
            boundary: boundary.name(),
            elements,
        });
    }
    let eig = lowest_modes(&sys.k, &sys.m, count)?;
    // A loaded stiffness beyond buckling has λ ≤ 0: no real frequency.
    if eig.values.first().is_some_and(|&l| !(l > 0.0)) {
        return Err(EigenError::NotPositiveDefinite {
            matrix: "loaded stiffness",
        }
        .into());
    }
    let nodes = sys.free.len() / per_node;
    Ok(eig
        .values
        .iter()
        .enumerate()
        .map(|(c, &lam)| {
            let mut shape: Vec<f64> = (0..nodes)
                .map(|i| sys.free[i * per_node].map_or(0.0, |r| eig.vectors[(r, c)]))
                .collect();
            let big = shape
                .iter()
                .copied()
                .fold(0.0f64, |a, v| if v.abs() > a.abs() { v } else { a });
            if big != 0.0 {
                shape.iter_mut().for_each(|v| *v /= big);
            }
            (lam.max(0.0).sqrt() / std::f64::consts::TAU, shape)
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The interdependent shape functions of w (Friedman & Kosmatka), ξ = x/ℓ, and
    /// their x-derivatives.
    fn dn(phi: f64, l: f64, xi: f64) -> [f64; 4] {
        let c = 1.0 / (1.0 + phi);
        [
            c * (6.0 * xi * xi - 6.0 * xi - phi) / l,
            c * (3.0 * xi * xi - (4.0 + phi) * xi + 1.0 + phi / 2.0),
            c * (-6.0 * xi * xi + 6.0 * xi + phi) / l,
            c * (3.0 * xi * xi - (2.0 - phi) * xi - phi / 2.0),
        ]
    }

    #[test]
    fn geometric_stiffness_is_the_integral_of_the_slope_shape_functions() {
        let rod = Rod {
            diameter_m: 0.05,
            length_m: 0.1,
            youngs_pa: 200e9,
            density_kg_m3: 7850.0,
            poisson: 0.29,
        };
        // 3-point Gauss–Legendre is exact for the quartic N'ᵀN'.
        let gauss = [
            (0.5 - 0.5 * (0.6f64).sqrt(), 5.0 / 18.0),
            (0.5, 8.0 / 18.0),
            (0.5 + 0.5 * (0.6f64).sqrt(), 5.0 / 18.0),
        ];
        for (theory, le) in [
            (BeamTheory::EulerBernoulli, 0.02),
            (BeamTheory::Timoshenko, 0.02),
            (BeamTheory::Timoshenko, 0.002),
        ] {
            let phi = shear_parameter(&rod, theory, le);
            let (_, _, kg) = bending_element_matrices(&rod, &rod, theory, le);
            for a in 0..4 {
                for b in 0..4 {
                    let want: f64 = gauss
                        .iter()
                        .map(|&(xi, w)| {
                            let d = dn(phi, le, xi);
                            w * le * d[a] * d[b]
                        })
                        .sum();
                    assert!(
                        (kg[a][b] - want).abs() <= 1e-12 * want.abs().max(1.0 / le),
                        "{theory:?} Φ = {phi}: K_G[{a}][{b}] = {} vs {want}",
                        kg[a][b]
                    );
                }
            }
        }
    }

    #[test]
    fn every_step_is_a_node_and_the_elements_follow_the_lengths() {
        let line = Line {
            segments: vec![Segment::plain(30.0, 120.0), Segment::plain(24.0, 170.0)],
            ..Line::uniform(&Rod {
                diameter_m: 0.03,
                length_m: 0.29,
                youngs_pa: 200e9,
                density_kg_m3: 7850.0,
                poisson: 0.29,
            })
        };
        assert_eq!(line.elements_per_segment(29), vec![12, 17]);
        assert_eq!(line.elements_per_segment(1), vec![1, 1]);
        let mesh = line.mesh(40);
        assert_eq!(mesh.len(), 40);
        let first: f64 = mesh.iter().filter(|e| e.1 == 0).map(|e| e.0).sum();
        assert!((first - 0.12).abs() < 1e-12);
    }
}
