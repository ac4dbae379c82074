//! The stages before the block's run: the brake forces, the stopping, the friction law
//! at the block's normal force, and the block model on its mount.

use crate::error::{Error, ScenarioError};
use crate::inputs;
use crate::results::BlockOneDof;
use crate::scenario::{Material, Scenario, MAX_SAMPLES};
use numerics::ode::Options;
use physics::block::Block;
use physics::brake::{self, BrakeForces};
use physics::friction::FrictionSummary;
use physics::modal::{self, Mount};
use physics::stopping::{self, Stopping};

/// Speeds between standstill and v₀ at which a law that is not monotone is held
/// to μ ∈ (0, 2] (its ends are checked too): 255 of them, 0.16 km/h apart at 40 km/h.
const INTERIOR_SPEEDS: usize = 255;

/// The stages before the ODE: forces, stopping, friction and the block model.
#[derive(Clone, Debug)]
pub struct Setup {
    /// Eqs. (1)–(7).
    pub brake: BrakeForces,
    /// Eqs. (1)–(7) as printed.
    pub brake_as_printed: BrakeForces,
    /// Table 4, two readings.
    pub stopping: Stopping,
    /// Friction summary.
    pub friction: FrictionSummary,
    /// Eq. (8) in SI units.
    pub model: Block,
    /// The block on its own spring (the scenario's m and k) and, with `mount = rod-tip`,
    /// the coupled mode's m and k that the model uses instead.
    pub spring_mount: BlockOneDof,
    /// Simulated time [s].
    pub duration_s: f64,
    /// Normal force [kN].
    pub normal_force_kn: f64,
    /// Solver options.
    pub options: Options,
}

/// Validates the scenario and builds everything the ODE stage needs.
pub fn setup(s: &Scenario) -> Result<Setup, Error> {
    setup_with(s, modal::coupled_mode)
}

/// [`setup`], with `coupled_mode` for the block at the rod's tip (the engine passes
/// its cached one).
pub(super) fn setup_with(
    s: &Scenario,
    mut coupled_mode: impl FnMut(
        &physics::modal::ModalInput,
    ) -> Result<
        Option<physics::modal::CoupledMode>,
        physics::modal::ModalError,
    >,
) -> Result<Setup, Error> {
    s.validate()?;
    let rigging = inputs::brake(s);
    let brake = brake::compute(&rigging);
    let brake_as_printed = brake::paper_literal(&rigging);
    let stopping = stopping::compute(&inputs::stopping(s), &brake);
    let decel = s
        .deceleration_m_s2
        .unwrap_or(stopping.basis_deceleration_m_s2);
    let duration_s = s.duration_s.unwrap_or(s.initial_speed_kmh / 3.6 / decel);
    let n = duration_s * s.sample_rate_hz;
    if n > MAX_SAMPLES as f64 {
        return Err(ScenarioError::TooManySamples {
            samples: n,
            max: MAX_SAMPLES,
            auto_duration_s: s.duration_s.is_none().then_some(duration_s),
        }
        .into());
    }
    let normal_force_kn = s.normal_force_kn.unwrap_or(brake.block_force_actual_kn);
    let curve = inputs::friction_curve(s, normal_force_kn);
    // μ(v) of a Karwatzki law at a fixed force is monotone in v, a flat μ flat, a
    // table's monotone cubic within its points: the extremes over the braking are at
    // standstill and at the initial speed. A Stribeck curve with a viscous rise and
    // LuGre's steady state g(v) + σ₂ |v| are not monotone (they can rise from
    // standstill to a maximum, fall, and rise again): they are checked on
    // INTERIOR_SPEEDS speeds in between as well.
    let rises = match s.material {
        Material::Stribeck => s.stribeck_viscous_s_m > 0.0,
        Material::LuGre => s.lugre_sigma2_s_m > 0.0,
        _ => false,
    };
    let interior = if rises { INTERIOR_SPEEDS } else { 0 };
    let speeds = (1..=interior).map(|j| s.initial_speed_kmh * j as f64 / (interior + 1) as f64);
    for v_kmh in [0.0, s.initial_speed_kmh].into_iter().chain(speeds) {
        let mu = curve.mu(v_kmh / 3.6);
        if !(mu > 0.0 && mu <= 2.0) {
            return Err(ScenarioError::FrictionOutOfRange {
                mu,
                v_kmh,
                normal_force_kn,
                remedy: friction_remedy(s.material),
                keys: friction_keys(s.material),
            }
            .into());
        }
    }
    unresolved_rise(s, &curve)?;
    let friction = FrictionSummary::of_curve(&curve, normal_force_kn, s.initial_speed_kmh);
    let spring_mount = BlockOneDof::of(s.block_mass_kg, s.stiffness_n_m);
    let mount = match s.mount {
        Mount::Spring => spring_mount,
        Mount::RodTip => {
            let key = inputs::modal(s);
            match coupled_mode(&key)? {
                Some(c) => BlockOneDof::of(c.modal_mass_kg, c.modal_stiffness_n_m),
                None => {
                    return Err(Error::RodTipBuckled {
                        axial_force_kn: s.compensator_axial_force_kn,
                        buckling_load_kn: modal::buckling_load_n(&key)? / 1000.0,
                    })
                }
            }
        }
    };
    let model = inputs::block(
        s,
        normal_force_kn,
        decel,
        mount.mass_kg,
        mount.stiffness_n_m,
    );
    let options = inputs::solver(s);
    Ok(Setup {
        brake,
        brake_as_printed,
        stopping,
        friction,
        model,
        spring_mount,
        duration_s,
        normal_force_kn,
        options,
    })
}

/// The keys that set μ(v) of `material`, beside `material` itself: those
/// [`friction_remedy`] names.
fn friction_keys(material: Material) -> &'static [&'static str] {
    match material {
        Material::Custom => &["material", "mu_k1", "mu_k2", "mu_k3", "mu_k4", "mu_k5"],
        // μ_S and μ_C are in (0, 2] by their ranges: the viscous rise takes μ beyond.
        Material::Stribeck => &["material", "stribeck_viscous_s_m", "initial_speed_kmh"],
        // The steady state g(v) + σ₂ |v|, g within the stribeck_* keys' (0, 2].
        Material::LuGre => &["material", "lugre_sigma2_s_m", "initial_speed_kmh"],
        Material::CastIron | Material::Composite | Material::Constant | Material::Table => {
            &["material"]
        }
    }
}

/// A law read at the relative speed whose rise the solver does not resolve is refused.
///
/// The slip's events are located to the solver's error in ẏ, about atol + rtol v, and
/// the contact's invariants hold to ten times that. A law that rises within less (a
/// Stribeck curve from μ_S = 10⁻⁹ up to μ_C = 0.25 within v_S = 1 mm/s, at rtol 10⁻³ on a
/// block at 11 m/s) holds the block in a sliding equilibrium at v_rel ≈ 10⁻⁴ m/s, inside
/// the events' noise: the integrator's error then carried the block past the wheel with
/// the friction still pushing it on (found by the property test under a random seed;
/// 1228 samples against the invariants at rtol 10⁻³ and 10⁻⁴). At 10⁻⁵, which this
/// check lets pass, a steep rise makes the block declare itself stiff and `auto` takes
/// RODAS4, which keeps them; DOPRI5, forced by `integrator = dopri5`, still broke 1229.
fn unresolved_rise(
    s: &Scenario,
    curve: &physics::friction::FrictionCurve,
) -> Result<(), ScenarioError> {
    if s.friction_speed != physics::friction::FrictionSpeed::Relative
        || s.material == Material::LuGre
    {
        return Ok(());
    }
    let v_max = (s.initial_speed_kmh / 3.6)
        .max(s.initial_velocity_m_s.abs())
        .max(1e-3);
    let rise = curve.rise(2.0 * v_max);
    let resolution = 10.0 * (s.atol + s.rtol * v_max);
    // A rise of less than 10⁻³ in μ (a table's scatter) holds no block away from the wheel.
    if rise.height < 1e-3 || rise.speed_m_s() >= resolution {
        return Ok(());
    }
    Err(ScenarioError::FrictionUnresolved {
        height: rise.height,
        rise_speed_m_s: rise.speed_m_s(),
        resolution_m_s: resolution,
        v_max_m_s: v_max,
        rtol: s.rtol,
        atol: s.atol,
        rtol_needed: rtol_resolving(rise.speed_m_s(), s.atol, v_max),
        remedy: rise_remedy(s.material),
        keys: rise_keys(s.material),
    })
}

/// An rtol at which 10 (atol + rtol v_max) is half the rise's speed, rounded down to one
/// significant digit (at least 10⁻¹³, the key's lower end, where atol alone is too large).
fn rtol_resolving(rise_speed_m_s: f64, atol: f64, v_max_m_s: f64) -> f64 {
    let r = ((0.05 * rise_speed_m_s - atol) / v_max_m_s).max(1e-13);
    let p = 10f64.powf(r.log10().floor());
    (r / p).floor() * p
}

/// The keys that set how fast μ(v) of `material` rises.
fn rise_keys(material: Material) -> &'static [&'static str] {
    match material {
        Material::Stribeck => &[
            "stribeck_speed_m_s",
            "stribeck_mu_static",
            "stribeck_mu_coulomb",
        ],
        Material::Custom => &["mu_k4", "mu_k5"],
        Material::Table => &["mu_table"],
        _ => &["material"],
    }
}

/// What to change in `material` to make its rise slower.
fn rise_remedy(material: Material) -> &'static str {
    match material {
        Material::Stribeck => {
            "with material = stribeck, raise stribeck_speed_m_s [m/s] or bring stribeck_mu_static nearer stribeck_mu_coulomb"
        }
        Material::Custom => "with material = custom, raise mu_k5 and mu_k4 [km/h]",
        Material::Table => "with material = table, spread the mu_table points that rise",
        _ => "choose another material",
    }
}

/// What to change when μ(v) of `material` leaves (0, 2].
fn friction_remedy(material: Material) -> &'static str {
    match material {
        Material::Custom => {
            "with material = custom, raise mu_k5 [km/h] or mu_k3 [kN], or lower mu_k1 [-], mu_k2 [kN] or mu_k4 [km/h]"
        }
        Material::Stribeck => {
            "with material = stribeck, lower stribeck_viscous_s_m [s/m] (μ rises by μ_v |v|) or initial_speed_kmh [km/h]"
        }
        Material::LuGre => {
            "with material = lugre, lower lugre_sigma2_s_m [s/m] (the steady state rises by σ₂ |v|) or initial_speed_kmh [km/h]"
        }
        // Eqs. (16)–(17) stay within (0, 0.6], a flat μ and a table's points within
        // (0, 2] by their keys' ranges: unreachable, named for completeness.
        Material::CastIron | Material::Composite | Material::Constant | Material::Table => {
            "choose another material"
        }
    }
}
