//! The rod's finite elements: Timoshenko / Euler–Bernoulli bending, axial and torsion
//! bars, their assembly with the supports, and the lowest modes of each.

use super::eigen::{lowest_modes, Band};
use super::{BeamTheory, Boundary, Rod};
use crate::choice::Choice;
use crate::error::ModalError;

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

/// Assembled, constrained matrices and the map from full DOFs to free ones.
#[derive(Clone, Debug)]
pub struct System {
    /// Stiffness over the free DOFs.
    pub k: Band,
    /// Mass over the free DOFs.
    pub m: Band,
    /// Full DOF index → free DOF index (`None` where a support fixes it).
    pub free: Vec<Option<usize>>,
}

fn assemble<const D: usize>(
    nodes: usize,
    per_node: usize,
    fixed_dof: &[bool],
    elem: impl Fn() -> ([[f64; D]; D], [[f64; D]; D]),
) -> System {
    let mut free = Vec::with_capacity(nodes * per_node);
    let mut nfree = 0;
    for &f in fixed_dof {
        free.push(if f {
            None
        } else {
            nfree += 1;
            Some(nfree - 1)
        });
    }
    let (ke, me) = elem();
    let mut k = Band::zeros(nfree, 2 * per_node - 1);
    let mut m = Band::zeros(nfree, 2 * per_node - 1);
    for e in 0..nodes - 1 {
        for a in 0..D {
            let Some(ia) = free[e * per_node + a] else {
                continue;
            };
            for bb in 0..=a {
                let Some(ib) = free[e * per_node + bb] else {
                    continue;
                };
                k.add(ia, ib, ke[a][bb]);
                m.add(ia, ib, me[a][bb]);
            }
        }
    }
    System { k, m, free }
}

/// Element matrices of a two-node bending element of length `le` [m] (DOFs w1 θ1 w2 θ2).
pub fn bending_element(rod: &Rod, theory: BeamTheory, le: f64) -> ([[f64; 4]; 4], [[f64; 4]; 4]) {
    let (e, rho, a, i) = (
        rod.youngs_pa,
        rod.density_kg_m3,
        rod.area_m2(),
        rod.second_moment_m4(),
    );
    let (phi, rotary) = match theory {
        BeamTheory::EulerBernoulli => (0.0, false),
        BeamTheory::Timoshenko => (
            12.0 * e * i / (rod.cowper_kappa() * rod.shear_modulus_pa() * a * le * le),
            true,
        ),
    };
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
    let mt = rho * a * l / (210.0 * (1.0 + phi).powi(2));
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
        let mr = rho * i / (30.0 * (1.0 + phi).powi(2) * l);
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
    (k, m)
}

/// The constrained bending system (DOFs w_i, θ_i per node) of `elements` equal elements.
pub fn bending_system(rod: &Rod, boundary: Boundary, theory: BeamTheory, elements: u32) -> System {
    let ne = elements as usize;
    let nodes = ne + 1;
    let le = rod.length_m / ne as f64;
    let mut fixed_dof = vec![false; 2 * nodes];
    for (end, node) in [(0, 0), (1, ne)] {
        let (w, th, _) = fixed(boundary, end);
        fixed_dof[2 * node] |= w;
        fixed_dof[2 * node + 1] |= th;
    }
    assemble::<4>(nodes, 2, &fixed_dof, || bending_element(rod, theory, le))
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
    let ne = elements as usize;
    let nodes = ne + 1;
    let le = rod.length_m / ne as f64;
    let (stiff, inertia) = if torsion {
        (
            rod.shear_modulus_pa() * rod.polar_moment_m4(),
            rod.density_kg_m3 * rod.polar_moment_m4(),
        )
    } else {
        (
            rod.youngs_pa * rod.area_m2(),
            rod.density_kg_m3 * rod.area_m2(),
        )
    };
    let mut fixed_dof = vec![false; nodes];
    fixed_dof[0] = fixed(boundary, 0).2;
    fixed_dof[ne] |= fixed(boundary, 1).2;
    let k = stiff / le;
    let m = inertia * le / 6.0;
    assemble::<2>(nodes, 1, &fixed_dof, || {
        ([[k, -k], [-k, k]], [[2.0 * m, m], [m, 2.0 * m]])
    })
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

fn solve(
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
