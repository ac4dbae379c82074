//! The solid model in the chain (`compensator_model = solid`): its
//! modes replace the beam's in the resonance table and the notes, and the report
//! compares both models.
//!
//! ```text
//! solid mode            →  chain mode (resonance table)
//! n = 1 (bending)       →  bending (driven by the tangential force)
//! n = 0 torsion         →  torsion (not driven)
//! n = 0 axial / radial  →  axial (not driven)
//! n = 2 ovalling        →  ovalling (listed, not driven)
//! difference = (f_solid − f_beam) / f_beam · 100 %
//! ```
//! The beam is still solved (it is cheap) for the comparison. The solid's cost grows
//! with its profile (stored entries per matrix, [`SolidInput::estimated_profile_entries`]);
//! a run refuses more than [`SOLID_MAX_PROFILE_ENTRIES`] with a typed error that names
//! `solid_mesh_mm`, so that neither the page nor a random test case can hang on it.

use serde::Serialize;

use super::solid::ProblemReport;
use super::ModalError;
use super::{
    analyse, solid_convergence, solid_modes, Analysis, ModalInput, Mode, ModeKind,
    SolidConvergencePoint, SolidInput, SolidMode, SolidModeKind, SolidModes,
    SOLID_CONVERGENCE_MESH_MM,
};

/// Modes of the solid model are sought below this frequency [Hz], or above it up to
/// the beam's highest mode × [`SOLID_BEAM_RANGE_MARGIN`].
pub const SOLID_MAX_FREQUENCY_HZ: f64 = 6000.0;
/// The solid's range reaches this far past the beam's highest mode [-].
pub const SOLID_BEAM_RANGE_MARGIN: f64 = 1.05;
/// Harmonics 0 … this are solved [-] (axial and torsion, bending, ovalling).
pub const SOLID_MAX_HARMONIC: u32 = 2;
/// Most stored entries per matrix a run may take [-]: 1.5 × 10⁶, about 4 times
/// the 30 × 290 mm rod at 3 mm (≈ 0.15 s natively with its convergence series).
pub const SOLID_MAX_PROFILE_ENTRIES: f64 = 1.5e6;

/// One kind's first mode in both models.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SolidComparison {
    /// `bending`, `torsion` or `axial`.
    pub kind: ModeKind,
    /// The beam model's first mode of that kind [Hz] (`None`: not computed).
    pub beam_hz: Option<f64>,
    /// The solid's first mode of that kind below the limit [Hz] (`None`: above it).
    pub solid_hz: Option<f64>,
    /// (solid − beam) / beam [%].
    pub difference_percent: Option<f64>,
}

/// The solid model's part of the JSON's `compensator` (`compensator.solid`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SolidReport {
    /// Element size [mm].
    pub mesh_mm: f64,
    /// Modes were sought below this [Hz].
    pub max_frequency_hz: f64,
    /// Free DOFs summed over the problems [-].
    pub dof: usize,
    /// Per problem (harmonic): DOFs, Sturm count, modes found, Lanczos steps.
    pub problems: Vec<ProblemReport>,
    /// The solid's modes with harmonic n and kind, ascending.
    pub modes: Vec<SolidMode>,
    /// First bending, torsion and axial mode of beam and solid.
    pub comparison: Vec<SolidComparison>,
    /// First bending, torsion and axial frequency against element size (coarse to
    /// fine, down to `mesh_mm`), as the paper's Fig. 17.
    pub convergence: Vec<SolidConvergencePoint>,
    /// The whole solution (mesh and shapes, for the mode-shape picture).
    #[serde(skip)]
    pub solution: SolidModes,
}

impl SolidReport {
    /// The comparison row of `kind`.
    pub fn compare(&self, kind: ModeKind) -> Option<&SolidComparison> {
        self.comparison.iter().find(|c| c.kind == kind)
    }
}

/// The chain mode kind of a solid mode.
pub fn chain_kind(kind: SolidModeKind) -> ModeKind {
    match kind {
        SolidModeKind::Bending => ModeKind::Bending,
        SolidModeKind::Torsion => ModeKind::Torsion,
        SolidModeKind::Axial | SolidModeKind::Radial => ModeKind::Axial,
        SolidModeKind::Ovalling | SolidModeKind::Circumferential => ModeKind::Ovalling,
    }
}

/// The solid's modes as the chain lists them (ascending; no beam shape: `shape` is
/// empty, the solid's shapes are in [`SolidReport::solution`]).
pub fn chain_modes(r: &SolidModes) -> Vec<Mode> {
    let mut orders: Vec<(ModeKind, usize)> = Vec::new();
    r.modes
        .iter()
        .filter(|m| m.frequency_hz > 0.0)
        .enumerate()
        .map(|(i, m)| {
            let kind = chain_kind(m.kind);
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
            Mode {
                index: i + 1,
                frequency_hz: m.frequency_hz,
                kind,
                order,
                shape: Vec::new(),
            }
        })
        .collect()
}

/// Element sizes of the convergence series for a run at `mesh_mm` [mm]: the default
/// series' sizes coarser than it, then `mesh_mm` itself.
pub fn convergence_meshes_mm(mesh_mm: f64) -> Vec<f64> {
    let mut v: Vec<f64> = SOLID_CONVERGENCE_MESH_MM
        .iter()
        .copied()
        .filter(|&h| h > mesh_mm * (1.0 + 1e-9))
        .collect();
    v.push(mesh_mm);
    v
}

/// Estimated stored entries of the whole solid stage: the run's mesh and the coarser
/// meshes of its convergence series [-].
pub fn estimated_entries(input: &SolidInput) -> f64 {
    convergence_meshes_mm(input.mesh_mm)
        .into_iter()
        .map(|h| {
            let mut s = input.clone();
            s.mesh_mm = h;
            s.estimated_profile_entries()
        })
        .sum()
}

/// The solid model beside the beam's analysis `beam`: its report (modes, Sturm counts,
/// comparison, convergence).
pub fn solid_report(input: &SolidInput, beam: &[Mode]) -> Result<SolidReport, ModalError> {
    input.validate()?;
    let entries = input.estimated_profile_entries();
    if entries > SOLID_MAX_PROFILE_ENTRIES {
        return Err(ModalError::SolidTooCostly {
            entries: entries as usize,
            limit: SOLID_MAX_PROFILE_ENTRIES as usize,
            mesh_mm: input.mesh_mm,
        });
    }
    let solution = solid_modes(input)?;
    let first = |k: SolidModeKind| solution.first(k).map(|m| m.frequency_hz);
    let comparison = [
        (ModeKind::Bending, SolidModeKind::Bending),
        (ModeKind::Torsion, SolidModeKind::Torsion),
        (ModeKind::Axial, SolidModeKind::Axial),
    ]
    .into_iter()
    .map(|(bk, sk)| {
        let beam_hz = beam.iter().find(|m| m.kind == bk).map(|m| m.frequency_hz);
        let solid_hz = first(sk);
        SolidComparison {
            kind: bk,
            beam_hz,
            solid_hz,
            difference_percent: match (beam_hz, solid_hz) {
                (Some(b), Some(s)) if b > 0.0 => Some((s - b) / b * 100.0),
                _ => None,
            },
        }
    })
    .collect();
    // Coarser meshes (cheaper) first; a mesh that fails is left out of the series.
    let mut convergence: Vec<SolidConvergencePoint> = convergence_meshes_mm(input.mesh_mm)
        .iter()
        .filter(|&&h| h != input.mesh_mm)
        .filter_map(|&h| solid_convergence(input, &[h]).ok())
        .flatten()
        .collect();
    convergence.push(SolidConvergencePoint {
        mesh_mm: input.mesh_mm,
        dof: solution
            .problems
            .iter()
            .filter(|p| p.problem.harmonic() <= 1)
            .map(|p| p.dof)
            .sum(),
        bending_hz: first(SolidModeKind::Bending),
        torsion_hz: first(SolidModeKind::Torsion),
        axial_hz: first(SolidModeKind::Axial),
    });
    Ok(SolidReport {
        mesh_mm: input.mesh_mm,
        max_frequency_hz: input.max_frequency_hz,
        dof: solution.dof(),
        problems: solution.problems.clone(),
        modes: solution.modes.clone(),
        comparison,
        convergence,
        solution,
    })
}

/// The modal stage with the model the scenario selects: the beam's [`analyse`], and
/// with a solid input its modes in place of the beam's (`model: "solid"`, the report
/// in `compensator.solid`).
pub fn analyse_model(
    beam: &ModalInput,
    solid: Option<&SolidInput>,
) -> Result<Analysis, ModalError> {
    let mut a = analyse(beam)?;
    if let Some(input) = solid {
        // The solid covers at least the beam's range, so that it can say which of the
        // beam's modes it confirms (its Sturm count proves none is missed below it).
        let beam_top_hz = a.modes.iter().map(|m| m.frequency_hz).fold(0.0, f64::max);
        let max_hz = super::solid::MAX_FREQUENCY_RANGE_HZ.1;
        if SOLID_BEAM_RANGE_MARGIN * beam_top_hz > max_hz {
            return Err(ModalError::Solid {
                source: Box::new(ModalError::SolidBeyondBeam {
                    beam_top_hz,
                    max_hz,
                }),
            });
        }
        let input = SolidInput {
            max_frequency_hz: input
                .max_frequency_hz
                .max(SOLID_BEAM_RANGE_MARGIN * beam_top_hz),
            ..input.clone()
        };
        let report = solid_report(&input, &a.modes).map_err(|e| ModalError::Solid {
            source: Box::new(e),
        })?;
        a.modes = chain_modes(&report.solution);
        a.compensator.model = "solid";
        a.compensator.solid = Some(report);
    }
    Ok(a)
}
