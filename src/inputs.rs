//! The one place where a [`Scenario`] becomes the typed input of each stage.
//!
//! Stages never see the scenario: each takes its own input type, defined in its module,
//! and this module fills it from the scenario's keys.

use crate::block::BlockModel;
use crate::brake::BrakeInput;
use crate::friction::{FrictionLaw, Material, CAST_IRON_K, COMPOSITE_K};
use crate::modal::ModalInput;
use crate::ode::Options;
use crate::scenario::Scenario;
use crate::stopping::StoppingInput;

/// The brake stage's rigging.
pub fn brake(s: &Scenario) -> BrakeInput {
    BrakeInput {
        cylinder_diameter_mm: s.cylinder_diameter_mm,
        cylinder_pressure_mpa: s.cylinder_pressure_mpa,
        leverage_ratio: s.leverage_ratio,
        levers_per_axle: s.levers_per_axle,
        axles: s.axles,
        blocks: s.blocks,
        cylinder_efficiency: s.cylinder_efficiency,
        rigging_efficiency: s.rigging_efficiency,
    }
}

/// The stopping stage's vehicle and braking.
pub fn stopping(s: &Scenario) -> StoppingInput {
    StoppingInput {
        initial_speed_kmh: s.initial_speed_kmh,
        adhesion_limit: s.adhesion_limit,
        braking_efficiency: s.braking_efficiency,
        blocks: s.blocks,
        mu_design: s.mu_design,
        vehicle_mass_kg: s.vehicle_mass_kg,
        stopping_basis: s.stopping_basis,
    }
}

/// The friction law the scenario's material selects.
pub fn friction_law(s: &Scenario) -> FrictionLaw {
    match s.material {
        Material::CastIron => FrictionLaw::Karwatzki { k: CAST_IRON_K },
        Material::Composite => FrictionLaw::Karwatzki { k: COMPOSITE_K },
        Material::Custom => FrictionLaw::Karwatzki {
            k: s.mu_coefficients,
        },
        Material::Constant => FrictionLaw::Constant { mu: s.mu_constant },
    }
}

/// The modal stage's rod and mesh.
pub fn modal(s: &Scenario) -> ModalInput {
    ModalInput {
        compensator_diameter_mm: s.compensator_diameter_mm,
        compensator_length_mm: s.compensator_length_mm,
        youngs_modulus_gpa: s.youngs_modulus_gpa,
        density_kg_m3: s.density_kg_m3,
        poisson_ratio: s.poisson_ratio,
        boundary: s.boundary,
        beam_theory: s.beam_theory,
        elements: s.elements,
    }
}

/// The ODE solver's options.
pub fn solver(s: &Scenario) -> Options {
    Options {
        rtol: s.rtol,
        atol: s.atol,
        max_steps: s.max_steps,
        ..Options::default()
    }
}

/// Eq. (8) in SI units, with the normal force N [kN] and deceleration a [m/s²] that
/// the earlier stages settled on.
pub fn block(s: &Scenario, normal_force_kn: f64, deceleration_m_s2: f64) -> BlockModel {
    BlockModel {
        mass_kg: s.block_mass_kg,
        damping_ns_m: s.damping_ns_m(),
        stiffness_n_m: s.stiffness_n_m,
        normal_force_n: normal_force_kn * 1000.0,
        law: friction_law(s).at_force(normal_force_kn),
        v0_m_s: s.initial_speed_kmh / 3.6,
        deceleration_m_s2,
        speed: s.friction_speed,
    }
}
