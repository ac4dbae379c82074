//! Stopping of the vehicle, paper Table 4, in two readings.
//!
//! ```text
//! paper:       a = η_brake · g                 (3.924 m/s² for η = 0.4)
//! brake force: a = N_b · μ_design · F_b,actual / m_vehicle
//! both:        s = v₀² / (2a),  t = v₀ / a
//! ```
//! Table 4 follows the first; the brake force of Table 3 gives 0.87 m/s². Either is
//! flagged when it exceeds the wheel–rail adhesion limit (`adhesion_limit` × g).

use serde::Serialize;

use crate::brake::BrakeForces;

/// Where the deceleration of the vehicle comes from when it is not given.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum StoppingBasis {
    /// The paper's Table 4: deceleration = braking efficiency × g.
    Efficiency,
    /// From the brake force: blocks × μ_design × F_b,actual / vehicle mass.
    BrakeForce,
}

crate::choice_enum!(StoppingBasis, [Efficiency => "efficiency": "braking efficiency × g", BrakeForce => "brake-force": "from the brake force"]);
/// Standard gravity g₀ [m/s²], the value behind the paper's 3.924 m/s² = 0.4 g.
pub const G_M_S2: f64 = 9.81;

/// Deceleration, distance and time of one reading.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Stop {
    /// Deceleration [m/s²].
    pub deceleration_m_s2: f64,
    /// Stopping distance [m].
    pub stopping_distance_m: f64,
    /// Braking time [s].
    pub braking_time_s: f64,
    /// Deceleration above the adhesion limit.
    pub exceeds_adhesion: bool,
}

/// Both readings of the stopping stage.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Stopping {
    /// Paper's reading: deceleration [m/s²] = efficiency × g.
    pub deceleration_m_s2: f64,
    /// Paper's reading: stopping distance [m].
    pub stopping_distance_m: f64,
    /// Paper's reading: braking time [s].
    pub braking_time_s: f64,
    /// Deceleration from the brake force [m/s²].
    pub deceleration_from_brake_force_m_s2: f64,
    /// The paper's reading in full.
    pub paper: Stop,
    /// The brake-force reading in full.
    pub brake_force: Stop,
    /// Adhesion limit [m/s²].
    pub adhesion_limit_m_s2: f64,
    /// Deceleration the vibration model uses when none is given [m/s²].
    pub basis_deceleration_m_s2: f64,
}

fn stop(v0_m_s: f64, a: f64, limit: f64) -> Stop {
    Stop {
        deceleration_m_s2: a,
        stopping_distance_m: v0_m_s * v0_m_s / (2.0 * a),
        braking_time_s: v0_m_s / a,
        exceeds_adhesion: a > limit,
    }
}

/// Computes both readings.
/// Input of the stopping stage (built by [`crate::inputs::stopping`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StoppingInput {
    /// Speed at the start of braking v₀ [km/h].
    pub initial_speed_kmh: f64,
    /// Wheel–rail adhesion limit as a fraction of g [-].
    pub adhesion_limit: f64,
    /// Braking efficiency η [-] (deceleration = η g).
    pub braking_efficiency: f64,
    /// Brake blocks N_b [-].
    pub blocks: u32,
    /// Design friction coefficient μ [-].
    pub mu_design: f64,
    /// Vehicle mass [kg].
    pub vehicle_mass_kg: f64,
    /// What sets the deceleration of the vibration model.
    pub stopping_basis: StoppingBasis,
}

impl StoppingInput {
    /// The paper's vehicle and braking, Tables 1, 2 and 4: 40 km/h, 86 500 kg, 24
    /// blocks at μ = 0.3, braking efficiency 0.4, adhesion limit 0.15 g, the
    /// deceleration from the efficiency.
    pub fn paper() -> Self {
        StoppingInput {
            initial_speed_kmh: 40.0,
            adhesion_limit: 0.15,
            braking_efficiency: 0.4,
            blocks: 24,
            mu_design: 0.3,
            vehicle_mass_kg: 86_500.0,
            stopping_basis: StoppingBasis::Efficiency,
        }
    }
}

/// Table 4 in both readings.
pub fn compute(s: &StoppingInput, brake: &BrakeForces) -> Stopping {
    let v0 = s.initial_speed_kmh / 3.6;
    let limit = s.adhesion_limit * G_M_S2;
    let paper = stop(v0, s.braking_efficiency * G_M_S2, limit);
    let a_bf = f64::from(s.blocks) * s.mu_design * brake.block_force_actual_kn * 1000.0
        / s.vehicle_mass_kg;
    let brake_force = stop(v0, a_bf, limit);
    let basis = match s.stopping_basis {
        StoppingBasis::Efficiency => paper.deceleration_m_s2,
        StoppingBasis::BrakeForce => a_bf,
    };
    Stopping {
        deceleration_m_s2: paper.deceleration_m_s2,
        stopping_distance_m: paper.stopping_distance_m,
        braking_time_s: paper.braking_time_s,
        deceleration_from_brake_force_m_s2: a_bf,
        paper,
        brake_force,
        adhesion_limit_m_s2: limit,
        basis_deceleration_m_s2: basis,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brake;

    #[test]
    fn table_4_and_the_brake_force_reading() {
        let st = compute(
            &StoppingInput::paper(),
            &brake::compute(&brake::BrakeInput::paper_table_2()),
        );
        assert!((st.deceleration_m_s2 - 3.924).abs() < 1e-12);
        assert!((st.stopping_distance_m - 15.73).abs() < 0.005);
        assert!((st.braking_time_s - 2.832).abs() < 0.0005);
        assert!((st.deceleration_from_brake_force_m_s2 - 0.872).abs() < 0.002);
        assert!((st.brake_force.braking_time_s - 12.74).abs() < 0.05);
        assert!((st.brake_force.stopping_distance_m - 70.8).abs() < 0.3);
        assert!(st.paper.exceeds_adhesion && !st.brake_force.exceeds_adhesion);
    }
}
