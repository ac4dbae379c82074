//! The compensator as the part it is: the block it may carry at its tip, the axial
//! load it carries, its profile — and what follows from them: frequencies under load,
//! buckling load and safety, axial stress, the coupled block-on-rod mode, and the
//! comparison of geometries and models with the paper's 216.5 / 1298.3 Hz.
//!
//! ```text
//! loaded:    (K − P K_G) φ = ω² M φ            P > 0 compression, P < 0 tension
//! buckling:  K φ = P_cr K_G φ                  (lowest P_cr > 0 of the current supports)
//! safety:    n = P_cr / P  (P > 0),            stress σ = P / A_min  (root section)
//! block at the tip (mount = rod-tip): the first bending mode φ₁ scaled to w(L) = 1,
//!            m₁ = φ₁ᵀ M φ₁ (rod and block),    k₁ = ω₁² m₁ = φ₁ᵀ (K − P K_G) φ₁
//! ```
//! At or beyond P_cr the straight rod has no stable equilibrium and the bending
//! "frequencies" are not real: the analysis says so ([`LoadState::Buckled`]) and lists
//! no bending modes, instead of returning NaN. The model is the beam of [`super::beam`];
//! `model` in the report names it, so that another model (a solid of revolution) can
//! stand beside it.

use serde::Serialize;

use super::beam::{line_bar_system, line_bending_system, solve, Line, ModeShape};
use super::profile::{Segment, Segments};
use super::ModalError;
use super::{BeamTheory, Boundary, ModalInput, Mode, ModeKind, Mount};
use numerics::eigen::{buckling_loads, lowest_modes};
use numerics::error::EigenError;

/// A compressive load with a buckling safety factor below this is a warning [-].
pub const NEAR_BUCKLING_SAFETY: f64 = 2.0;

/// Elements of each comparison variant ([`Variant`]) [-]: 16 Timoshenko elements give
/// the first two bending frequencies of the paper's rods, plain or stepped, free or with
/// the block, within 2·10⁻⁴ of a 400-element mesh (0.02 %, well below the percent
/// differences the variants are compared by), at a third of the cost of 24.
pub const VARIANT_ELEMENTS: u32 = 16;

/// Bending modes computed for the report [-].
const BENDING_COUNT: usize = 4;

/// How the rod carries its axial force.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum LoadState {
    /// No axial force.
    Unloaded,
    /// Tension: every bending frequency rises.
    Tension,
    /// Compression with a safety factor of at least [`NEAR_BUCKLING_SAFETY`].
    Compression,
    /// Compression with a safety factor below [`NEAR_BUCKLING_SAFETY`]: a warning.
    NearBuckling,
    /// At or beyond the buckling load: the bending frequencies are not real.
    Buckled,
}

/// The block at the rod's free end: the coupled first bending mode as a 1-DOF model.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct CoupledMode {
    /// Frequency of the first bending mode with the block at the tip [Hz].
    pub frequency_hz: f64,
    /// Modal mass with the mode scaled to unit tip displacement [kg].
    pub modal_mass_kg: f64,
    /// Modal stiffness ω² m₁ [N/m].
    pub modal_stiffness_n_m: f64,
}

/// One geometry and model against the paper's two bending frequencies.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Variant {
    /// Where the geometry comes from ("scenario", "§7 as stated", "Table 5's k").
    pub source: &'static str,
    /// Profile in the `compensator_segments` form.
    pub geometry: String,
    /// Beam theory.
    pub theory: BeamTheory,
    /// With the block (the scenario's mass) at the free end.
    pub with_block: bool,
    /// Under the scenario's axial force.
    pub loaded: bool,
    /// First bending frequency [Hz] (`None`: buckled).
    pub f1_hz: Option<f64>,
    /// Second bending frequency [Hz] (`None`: buckled).
    pub f2_hz: Option<f64>,
}

/// The compensator's report (the JSON's `compensator`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Compensator {
    /// The model whose modes the chain uses ("beam" or "solid").
    pub model: &'static str,
    /// Where the block sits.
    pub mount: Mount,
    /// The modelled profile in the `compensator_segments` form.
    pub profile: String,
    /// Total length [mm].
    pub length_mm: f64,
    /// Smallest load-carrying (root) diameter [mm].
    pub min_stiffness_diameter_mm: f64,
    /// Mass of the rod [kg].
    pub rod_mass_kg: f64,
    /// Point mass at the free end in the model [kg] (the block with `mount = rod-tip`).
    pub tip_mass_kg: f64,
    /// Elements of the mesh [-].
    pub elements: u32,
    /// Axial force [kN], compression positive.
    pub axial_force_kn: f64,
    /// Axial stress at the smallest section [MPa], compression positive.
    pub axial_stress_mpa: f64,
    /// Yield strength [MPa].
    pub yield_strength_mpa: f64,
    /// |σ| / yield strength [-].
    pub stress_ratio: f64,
    /// Lowest buckling load of the current supports, from K φ = P K_G φ [kN].
    pub buckling_load_kn: f64,
    /// Euler's P_cr = π²EI/(K L)² of a plain rod (single segment) for comparison [kN].
    pub euler_buckling_load_kn: Option<f64>,
    /// P_cr / P for compression [-]; `None` in tension or without load.
    pub buckling_safety_factor: Option<f64>,
    /// How the rod carries the load.
    pub load_state: LoadState,
    /// Bending frequencies without the axial force (with the tip mass, if any) [Hz].
    pub unloaded_bending_hz: Vec<f64>,
    /// Bending frequencies under the axial force [Hz]; empty when buckled.
    pub loaded_bending_hz: Vec<f64>,
    /// The block at the free end under the load (`None` without a free end, or buckled).
    pub coupled_mode: Option<CoupledMode>,
    /// Geometries and models against the paper's 216.5 / 1298.3 Hz.
    pub variants: Vec<Variant>,
    /// The solid model's report (`compensator_model = solid`), else absent.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub solid: Option<super::SolidReport>,
}

/// The modal stage's output.
#[derive(Clone, Debug, PartialEq)]
pub struct Analysis {
    /// Modes under the load, ascending: bending (none when buckled), axial, torsion.
    pub modes: Vec<Mode>,
    /// Mesh convergence of the loaded first two bending modes.
    pub convergence: Vec<super::ConvergencePoint>,
    /// The report.
    pub compensator: Compensator,
}

/// The `count` lowest bending modes of `line` under compressive force `p_n` [N]
/// (negative: tension); `Ok(None)` when the loaded stiffness is not positive definite
/// (at or beyond buckling: no real frequency).
pub fn loaded_bending(
    line: &Line,
    boundary: Boundary,
    theory: BeamTheory,
    elements: u32,
    p_n: f64,
    count: usize,
) -> Result<Option<Vec<ModeShape>>, ModalError> {
    let mut sys = line_bending_system(line, boundary, theory, elements);
    if p_n != 0.0 {
        let kg = sys.kg.clone();
        sys.k.add_scaled(&kg, -p_n);
    }
    match solve(sys, count, 2, boundary, elements) {
        Ok(m) => Ok(Some(m)),
        Err(ModalError::Eigen(EigenError::NotPositiveDefinite { matrix }))
            if p_n > 0.0 && matrix != "mass" =>
        {
            Ok(None)
        }
        Err(e) => Err(e),
    }
}

/// The block at the free end of the scenario's rod (whatever the mount), under the
/// load: `Ok(None)` if the supports leave no free end or the rod buckles.
pub fn coupled_mode(s: &ModalInput) -> Result<Option<CoupledMode>, ModalError> {
    if s.boundary != Boundary::ClampedFree {
        return Ok(None);
    }
    let p = s.axial_force_n();
    // At or beyond the buckling load the loaded stiffness is singular or indefinite:
    // no real frequency (as `analyse` reports the rod buckled).
    if p > 0.0 && p >= buckling_load_n(s)? {
        return Ok(None);
    }
    let line = s.line(true);
    let mut sys = line_bending_system(&line, s.boundary, s.beam_theory, s.elements);
    if p != 0.0 {
        let kg = sys.kg.clone();
        sys.k.add_scaled(&kg, -p);
    }
    let eig = match lowest_modes(&sys.k, &sys.m, 1) {
        Ok(e) => e,
        Err(EigenError::NotPositiveDefinite {
            matrix: "stiffness",
        }) if p > 0.0 => return Ok(None),
        Err(e) => return Err(e.into()),
    };
    let lam = eig.values.first().copied().unwrap_or(0.0);
    // The tip's w is the free DOF of the last node (φᵀMφ = 1).
    let tip = sys.free.len() - 2;
    let Some(row) = sys.free[tip] else {
        return Ok(None);
    };
    let phi_tip = eig.vectors[(row, 0)];
    if !(lam > 0.0) || phi_tip == 0.0 || !phi_tip.is_finite() {
        return Ok(None);
    }
    let modal_mass_kg = 1.0 / (phi_tip * phi_tip);
    Ok(Some(CoupledMode {
        frequency_hz: lam.sqrt() / std::f64::consts::TAU,
        modal_mass_kg,
        modal_stiffness_n_m: lam * modal_mass_kg,
    }))
}

fn profile_text(segments: &[Segment]) -> String {
    Segments(segments.to_vec()).to_string()
}

/// Euler's buckling load of a plain Euler–Bernoulli column [N]: π²EI/L² times
/// ¼ (clamped–free), 1 (pinned–pinned), 2.046 (clamped–pinned), 4 (clamped–clamped).
pub fn euler_buckling_load_n(
    youngs_pa: f64,
    second_moment_m4: f64,
    length_m: f64,
    b: Boundary,
) -> f64 {
    let factor = match b {
        Boundary::ClampedFree => 0.25,
        Boundary::PinnedPinned => 1.0,
        // (π / 4.4934)⁻²: the lowest root of tan(kL) = kL.
        Boundary::ClampedPinned => (4.493_409_457_909_064 / std::f64::consts::PI).powi(2),
        Boundary::ClampedClamped => 4.0,
    };
    factor * std::f64::consts::PI.powi(2) * youngs_pa * second_moment_m4 / (length_m * length_m)
}

/// The lowest buckling load of the scenario's rod on its supports [N] (K φ = P K_G φ).
pub fn buckling_load_n(s: &ModalInput) -> Result<f64, ModalError> {
    let sys = line_bending_system(&s.line(false), s.boundary, s.beam_theory, s.elements);
    if sys.k.order() == 0 {
        return Err(ModalError::NoFreeDof {
            boundary: crate::choice::Choice::name(s.boundary),
            elements: s.elements,
        });
    }
    Ok(buckling_loads(&sys.k, &sys.kg, 1)?
        .first()
        .copied()
        .unwrap_or(f64::INFINITY))
}

/// The whole modal stage: modes under the load, the convergence series and the report.
pub fn analyse(s: &ModalInput) -> Result<Analysis, ModalError> {
    let with_block = s.mount == Mount::RodTip;
    let line = s.line(with_block);
    let p = s.axial_force_n();
    let mesh_elements = line.mesh(s.elements).len() as u32;

    // Buckling of the current supports (the tip mass does not enter).
    let buckling_n = buckling_load_n(s)?;
    let unloaded = loaded_bending(
        &line,
        s.boundary,
        s.beam_theory,
        s.elements,
        0.0,
        BENDING_COUNT,
    )?
    .unwrap_or_default();
    let loaded = if p == 0.0 {
        Some(unloaded.clone())
    } else if p >= buckling_n {
        None
    } else {
        loaded_bending(
            &line,
            s.boundary,
            s.beam_theory,
            s.elements,
            p,
            BENDING_COUNT,
        )?
    };
    let safety = (p > 0.0).then(|| buckling_n / p);
    let load_state = match (loaded.is_some(), safety) {
        (false, _) => LoadState::Buckled,
        (true, Some(n)) if n < NEAR_BUCKLING_SAFETY => LoadState::NearBuckling,
        (true, Some(_)) => LoadState::Compression,
        (true, None) if p < 0.0 => LoadState::Tension,
        (true, None) => LoadState::Unloaded,
    };

    let mut modes = Vec::new();
    let mut push = |kind, list: Vec<(f64, Vec<f64>)>| {
        for (o, (f, shape)) in list.into_iter().enumerate() {
            modes.push(Mode {
                index: 0,
                frequency_hz: f,
                kind,
                order: o + 1,
                shape,
            });
        }
    };
    if let Some(b) = &loaded {
        push(ModeKind::Bending, b.clone());
    }
    let bar = |torsion| {
        solve(
            line_bar_system(&line, s.boundary, torsion, s.elements),
            2,
            1,
            s.boundary,
            s.elements,
        )
    };
    push(ModeKind::Axial, bar(false)?);
    push(ModeKind::Torsion, bar(true)?);
    modes.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    for (i, m) in modes.iter_mut().enumerate() {
        m.index = i + 1;
    }

    let profile = line.segments.clone();
    let min_d_mm = profile
        .iter()
        .map(Segment::stiffness_diameter_mm)
        .fold(f64::INFINITY, f64::min);
    let area_min_m2 = std::f64::consts::PI * (min_d_mm / 1000.0).powi(2) / 4.0;
    let stress_mpa = p / area_min_m2 / 1e6;
    let euler = (profile.len() == 1).then(|| {
        let r = line.stiffness_rod(&profile[0]);
        euler_buckling_load_n(r.youngs_pa, r.second_moment_m4(), r.length_m, s.boundary) / 1000.0
    });

    let compensator = Compensator {
        model: "beam",
        mount: s.mount,
        profile: profile_text(&profile),
        length_mm: line.length_m() * 1000.0,
        min_stiffness_diameter_mm: min_d_mm,
        rod_mass_kg: line.rod_mass_kg(),
        tip_mass_kg: line.tip_mass_kg,
        elements: mesh_elements,
        axial_force_kn: s.axial_force_kn,
        axial_stress_mpa: stress_mpa,
        yield_strength_mpa: s.yield_strength_mpa,
        stress_ratio: stress_mpa.abs() / s.yield_strength_mpa,
        buckling_load_kn: buckling_n / 1000.0,
        euler_buckling_load_kn: euler,
        buckling_safety_factor: safety,
        load_state,
        unloaded_bending_hz: unloaded.iter().map(|m| m.0).collect(),
        loaded_bending_hz: loaded
            .as_ref()
            .map(|b| b.iter().map(|m| m.0).collect())
            .unwrap_or_default(),
        coupled_mode: coupled_mode(s)?,
        variants: variants(s)?,
        solid: None,
    };
    Ok(Analysis {
        modes,
        convergence: super::convergence(s),
        compensator,
    })
}

/// The geometries (the scenario's, §7's stated 30 × 290 mm, and Table 5's 27.89 ×
/// 300 mm whose 3EI/L³ is the paper's k), each with both beam theories, free and with
/// the block (a free end only), unloaded and (if there is a load) loaded.
fn variants(s: &ModalInput) -> Result<Vec<Variant>, ModalError> {
    let named = [
        (
            "§7 as stated",
            "scenario = §7 as stated",
            Segment::plain(30.0, 290.0),
        ),
        (
            "Table 5's k",
            "scenario = Table 5's k",
            Segment::plain(27.89, 300.0),
        ),
    ];
    let own = s.profile();
    let own_source = named
        .iter()
        .find(|n| own == vec![n.2])
        .map_or("scenario", |n| n.1);
    let mut geometries: Vec<(&'static str, Vec<Segment>)> = vec![(own_source, own)];
    for (source, _, seg) in named {
        if geometries.iter().all(|(_, g)| g != &vec![seg]) {
            geometries.push((source, vec![seg]));
        }
    }
    let blocks: &[bool] = if s.boundary == Boundary::ClampedFree {
        &[false, true]
    } else {
        &[false]
    };
    let loads: &[bool] = if s.axial_force_kn == 0.0 {
        &[false]
    } else {
        &[false, true]
    };
    let mut out = Vec::new();
    for (source, geometry) in &geometries {
        for theory in [BeamTheory::Timoshenko, BeamTheory::EulerBernoulli] {
            for &with_block in blocks {
                let line = s.line_of(geometry.clone(), with_block);
                for &loaded in loads {
                    let p = if loaded { s.axial_force_n() } else { 0.0 };
                    let m = loaded_bending(&line, s.boundary, theory, VARIANT_ELEMENTS, p, 2)?;
                    out.push(Variant {
                        source,
                        geometry: profile_text(geometry),
                        theory,
                        with_block,
                        loaded,
                        f1_hz: m.as_ref().and_then(|m| m.first()).map(|x| x.0),
                        f2_hz: m.as_ref().and_then(|m| m.get(1)).map(|x| x.0),
                    });
                }
            }
        }
    }
    Ok(out)
}
