//! The solid's modes: each harmonic's eigenproblem below the frequency limit, the
//! kinds of mode they are, and the convergence series over the mesh.

use serde::Serialize;

use super::*;

/// Kind of a solid mode.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum SolidModeKind {
    /// n = 0, mostly U_z.
    Axial,
    /// n = 0, mostly U_r (breathing).
    Radial,
    /// n = 0, U_θ.
    Torsion,
    /// n = 1.
    Bending,
    /// n = 2.
    Ovalling,
    /// n ≥ 3 (n lobes round the circumference).
    Circumferential,
}

impl std::fmt::Display for SolidModeKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            SolidModeKind::Axial => "axial",
            SolidModeKind::Radial => "radial",
            SolidModeKind::Torsion => "torsion",
            SolidModeKind::Bending => "bending",
            SolidModeKind::Ovalling => "ovalling",
            SolidModeKind::Circumferential => "circumferential",
        })
    }
}

/// A natural mode of the solid rod.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SolidMode {
    /// 1-based index in ascending frequency over all problems.
    pub index: usize,
    /// Harmonic n.
    pub harmonic: u32,
    /// The problem it came from.
    pub problem: Problem,
    /// Kind.
    pub kind: SolidModeKind,
    /// Order within its kind and harmonic (1 = first).
    pub order: usize,
    /// Natural frequency [Hz].
    pub frequency_hz: f64,
    /// Amplitudes (U_r, U_z, U_θ) at the mesh nodes, M-orthonormal (φᵀMφ = 1 with M in
    /// kg, so [m/√kg]); see [`SolidMode::displacement`] for the 3-D field.
    #[serde(skip)]
    pub shape: Vec<[f64; 3]>,
}

impl SolidMode {
    /// Displacement (u_r, u_z, u_θ) of `node` at angle θ [rad]: the harmonic expansion
    /// (cos nθ, cos nθ, sin nθ), or (0, 0, U_θ) for torsion; `None` for a node the mesh
    /// does not have.
    pub fn displacement(&self, node: usize, theta_rad: f64) -> Option<[f64; 3]> {
        let [ur, uz, ut] = *self.shape.get(node)?;
        if self.problem == Problem::Torsion {
            return Some([0.0, 0.0, ut]);
        }
        let nt = self.harmonic as f64 * theta_rad;
        Some([ur * nt.cos(), uz * nt.cos(), ut * nt.sin()])
    }
    /// Largest nodal amplitude (for scaling a picture).
    pub fn max_amplitude(&self) -> f64 {
        self.shape
            .iter()
            .flatten()
            .fold(0.0f64, |a, v| a.max(v.abs()))
    }
    /// Deformed position (x, y, z) [m] of `node` at angle θ, the shape scaled so that
    /// its largest amplitude is `scale_m` [m] (the 3-D outline: take the outline nodes
    /// at a few θ); `None` for a node the mesh does not have.
    pub fn deformed_point(
        &self,
        mesh: &SolidMesh,
        node: usize,
        theta_rad: f64,
        scale_m: f64,
    ) -> Option<[f64; 3]> {
        let s = scale_m / self.max_amplitude().max(f64::MIN_POSITIVE);
        let [r, z] = *mesh.nodes.get(node)?;
        let [ur, uz, ut] = self.displacement(node, theta_rad)?;
        let (c, sn) = (theta_rad.cos(), theta_rad.sin());
        let rr = r + s * ur;
        Some([rr * c - s * ut * sn, rr * sn + s * ut * c, z + s * uz])
    }
    /// The deformed half-section at θ = 0 (r + U_r, z + U_z) [m] along the mesh outline,
    /// scaled as [`SolidMode::deformed_point`] (torsion moves out of this plane).
    pub fn deformed_outline(&self, mesh: &SolidMesh, scale_m: f64) -> Vec<[f64; 2]> {
        mesh.outline
            .iter()
            .filter_map(|&i| self.deformed_point(mesh, i, 0.0, scale_m))
            .map(|p| [p[0], p[2]])
            .collect()
    }
}

/// What the solve of one problem found.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ProblemReport {
    /// The problem.
    pub problem: Problem,
    /// Free DOFs.
    pub dof: usize,
    /// Half-bandwidth of K and M.
    pub half_bandwidth: usize,
    /// Eigenvalues below (2π f_max)² by the Sturm count of K − σM.
    pub sturm_count: usize,
    /// Modes found below f_max.
    pub found: usize,
    /// Lanczos steps.
    pub lanczos_steps: usize,
}

/// The solid model's modes.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SolidModes {
    /// The mesh (node coordinates for the shapes).
    #[serde(skip)]
    pub mesh: SolidMesh,
    /// Modes below f_max, ascending.
    pub modes: Vec<SolidMode>,
    /// One report per problem solved.
    pub problems: Vec<ProblemReport>,
}

impl SolidModes {
    /// Free DOFs summed over the problems.
    pub fn dof(&self) -> usize {
        self.problems.iter().map(|p| p.dof).sum()
    }
    /// The first mode of a kind, if one is below f_max.
    pub fn first(&self, kind: SolidModeKind) -> Option<&SolidMode> {
        self.modes.iter().find(|m| m.kind == kind)
    }
    /// Modes of a kind, ascending.
    pub fn of_kind(&self, kind: SolidModeKind) -> impl Iterator<Item = &SolidMode> {
        self.modes.iter().filter(move |m| m.kind == kind)
    }
}

/// Modes of harmonics 0 … `max_harmonic` below `max_frequency_hz`.
pub fn solid_modes(input: &SolidInput) -> Result<SolidModes, ModalError> {
    let mesh = input.mesh()?;
    let elastic = input.elastic();
    let limit = (std::f64::consts::TAU * input.max_frequency_hz).powi(2);
    let mut modes = Vec::new();
    let mut problems = Vec::new();
    for problem in Problem::up_to(input.max_harmonic) {
        let sys = assemble(&mesh, &elastic, problem, Supports::MODEL);
        let n = problem.harmonic();
        let eig = eigen_below(&sys.k, &sys.m, limit, MAX_MODES_PER_PROBLEM).map_err(|source| {
            ModalError::SolidHarmonic {
                harmonic: n,
                source,
            }
        })?;
        problems.push(ProblemReport {
            problem,
            dof: sys.dof(),
            half_bandwidth: sys.k.half_bandwidth(),
            sturm_count: eig.sturm_count,
            found: eig.values.len(),
            lanczos_steps: eig.steps,
        });
        let mut orders: Vec<(SolidModeKind, usize)> = Vec::new();
        for (lam, phi) in eig.values.iter().zip(&eig.vectors) {
            let shape = sys.expand(phi);
            let kind = match problem {
                Problem::Torsion => SolidModeKind::Torsion,
                Problem::AxialRadial => {
                    let mut mphi = vec![0.0; phi.len()];
                    sys.m.mul(phi, &mut mphi);
                    let mut energy = [0.0; 3];
                    for d in &sys.dofs {
                        for (c, e) in energy.iter_mut().enumerate() {
                            if let Some((g, _)) = d[c] {
                                *e += phi[g] * mphi[g];
                            }
                        }
                    }
                    if energy[1] >= energy[0] {
                        SolidModeKind::Axial
                    } else {
                        SolidModeKind::Radial
                    }
                }
                Problem::Harmonic(1) => SolidModeKind::Bending,
                Problem::Harmonic(2) => SolidModeKind::Ovalling,
                Problem::Harmonic(_) => SolidModeKind::Circumferential,
            };
            let order = match orders.iter_mut().find(|o| o.0 == kind) {
                Some(o) => {
                    o.1 += 1;
                    o.1
                }
                None => {
                    orders.push((kind, 1));
                    1
                }
            };
            modes.push(SolidMode {
                index: 0,
                harmonic: n,
                problem,
                kind,
                order,
                frequency_hz: lam.max(0.0).sqrt() / std::f64::consts::TAU,
                shape,
            });
        }
    }
    modes.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    for (i, m) in modes.iter_mut().enumerate() {
        m.index = i + 1;
    }
    Ok(SolidModes {
        mesh,
        modes,
        problems,
    })
}

/// One point of the solid model's mesh-convergence series (as the paper's Fig. 17).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SolidConvergencePoint {
    /// Element size [mm].
    pub mesh_mm: f64,
    /// Free DOFs of harmonics 0 and 1.
    pub dof: usize,
    /// First bending frequency [Hz], if below f_max.
    pub bending_hz: Option<f64>,
    /// First torsion frequency [Hz], if below f_max.
    pub torsion_hz: Option<f64>,
    /// First axial frequency [Hz], if below f_max.
    pub axial_hz: Option<f64>,
}

/// Element sizes of the default convergence series [mm].
pub const SOLID_CONVERGENCE_MESH_MM: [f64; 6] = [15.0, 10.0, 7.5, 5.0, 3.0, 2.0];

/// First bending, torsion and axial frequency for each element size in `meshes_mm`
/// (harmonics 0 and 1, the input's f_max).
pub fn solid_convergence(
    input: &SolidInput,
    meshes_mm: &[f64],
) -> Result<Vec<SolidConvergencePoint>, ModalError> {
    meshes_mm
        .iter()
        .map(|&h| {
            let mut s = input.clone();
            s.mesh_mm = h;
            s.max_harmonic = 1;
            let r = solid_modes(&s)?;
            let f = |k| r.first(k).map(|m| m.frequency_hz);
            Ok(SolidConvergencePoint {
                mesh_mm: h,
                dof: r.dof(),
                bending_hz: f(SolidModeKind::Bending),
                torsion_hz: f(SolidModeKind::Torsion),
                axial_hz: f(SolidModeKind::Axial),
            })
        })
        .collect()
}
