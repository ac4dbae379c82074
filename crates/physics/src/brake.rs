//! Brake force chain, paper §3, Eqs. (1)–(7).
//!
//! ```text
//! A_P        = π (D_c/2)²                       (1)  piston area
//! F_P        = A_P · P                          (2)  piston force
//! MA         = r_L · n_L                        (3)  mechanical advantage per axle
//! F_a        = F_P · MA                         (4)  theoretical force per axle
//! F_c        = F_a · n_axles                    (5)  vehicle (the paper writes × 12)
//! F_b,theo   = F_c / N_b                        (6)  per block
//! F_b,actual = F_b,theo · η_c · η_r             (7)
//! ```
//! Table 3's 12.92 kN per block is 51.66 kN / 4, i.e. six axles and 24 blocks;
//! Eq. (5)'s factor 12 would give twice that. brakevib uses `axles` (default 6) and
//! exact π; [`paper_literal`] evaluates the equations exactly as printed.

use serde::Serialize;

/// Forces of the brake rigging.
/// Input of the brake stage: the rigging of Table 2 (built by [`crate::inputs::brake`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BrakeInput {
    /// Brake cylinder diameter D_c [mm].
    pub cylinder_diameter_mm: f64,
    /// Brake cylinder pressure P [MPa = N/mm²].
    pub cylinder_pressure_mpa: f64,
    /// Leverage ratio r_L [-].
    pub leverage_ratio: f64,
    /// Levers per axle n_L [-].
    pub levers_per_axle: u32,
    /// Braked axles [-].
    pub axles: u32,
    /// Brake blocks N_b [-].
    pub blocks: u32,
    /// Brake cylinder efficiency η_c [-].
    pub cylinder_efficiency: f64,
    /// Rigging efficiency η_r [-].
    pub rigging_efficiency: f64,
}

impl BrakeInput {
    /// The paper's rigging, Table 2: D_c = 203 mm, P = 0.38 MPa, r_L = 366/174, two
    /// levers per axle, six axles (what Table 3 implies), 24 blocks, η_c = η_r = 0.9.
    pub fn paper_table_2() -> Self {
        BrakeInput {
            cylinder_diameter_mm: 203.0,
            cylinder_pressure_mpa: 0.38,
            leverage_ratio: 366.0 / 174.0,
            levers_per_axle: 2,
            axles: 6,
            blocks: 24,
            cylinder_efficiency: 0.9,
            rigging_efficiency: 0.9,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct BrakeForces {
    /// Piston area A_P [mm²].
    pub piston_area_mm2: f64,
    /// Piston force F_P [kN].
    pub piston_force_kn: f64,
    /// Mechanical advantage per axle MA [-].
    pub mechanical_advantage: f64,
    /// Theoretical force per axle F_a [kN].
    pub axle_force_kn: f64,
    /// Theoretical force of the vehicle F_c [kN].
    pub vehicle_force_kn: f64,
    /// Theoretical force per block F_b,theo [kN].
    pub block_force_theoretical_kn: f64,
    /// Actual force per block F_b,actual [kN].
    pub block_force_actual_kn: f64,
    /// Force in the rod line of one lever, F_P · MA/n_L · η_c · η_r [kN]: the rod that
    /// carries the blocks of one lever, in which the slack adjuster's compensator sits
    /// (twice the actual block force with Table 2's rigging). Tension in a pull rod,
    /// compression in a push rod: a hint for `compensator_axial_force_kn`, not its value.
    pub rod_line_force_kn: f64,
}

/// Computes Eqs. (1)–(7) with exact π and `axles` in Eq. (5).
pub fn compute(s: &BrakeInput) -> BrakeForces {
    forces(
        s,
        std::f64::consts::PI,
        s.leverage_ratio * f64::from(s.levers_per_axle),
        f64::from(s.axles),
    )
}

/// Eqs. (1)–(7) exactly as printed: π = 3.14, MA rounded to 4.2, Eq. (5)'s × 12.
pub fn paper_literal(s: &BrakeInput) -> BrakeForces {
    /// The paper's value of π (32 349 mm² = 3.14 × 101.5²).
    #[allow(clippy::approx_constant)]
    const PAPER_PI: f64 = 3.14;
    let ma = (s.leverage_ratio * f64::from(s.levers_per_axle) * 10.0).round() / 10.0;
    forces(s, PAPER_PI, ma, 12.0)
}

fn forces(s: &BrakeInput, pi: f64, ma: f64, axle_factor: f64) -> BrakeForces {
    let r_mm = s.cylinder_diameter_mm / 2.0;
    let piston_area_mm2 = pi * r_mm * r_mm;
    let piston_force_kn = piston_area_mm2 * s.cylinder_pressure_mpa / 1000.0;
    let axle_force_kn = piston_force_kn * ma;
    let vehicle_force_kn = axle_force_kn * axle_factor;
    let block_force_theoretical_kn = vehicle_force_kn / f64::from(s.blocks);
    let efficiency = s.cylinder_efficiency * s.rigging_efficiency;
    BrakeForces {
        rod_line_force_kn: piston_force_kn * ma / f64::from(s.levers_per_axle) * efficiency,
        piston_area_mm2,
        piston_force_kn,
        mechanical_advantage: ma,
        axle_force_kn,
        vehicle_force_kn,
        block_force_theoretical_kn,
        block_force_actual_kn: block_force_theoretical_kn * efficiency,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_3_within_the_papers_rounding() {
        let b = compute(&BrakeInput::paper_table_2());
        assert!(
            (b.piston_area_mm2 - 32_365.47).abs() < 0.01,
            "{}",
            b.piston_area_mm2
        );
        assert!((b.piston_force_kn - 12.3).abs() < 0.05);
        assert!((b.mechanical_advantage - 4.2).abs() < 0.05);
        assert!((b.axle_force_kn - 51.66).abs() / 51.66 < 0.002);
        assert!((b.block_force_theoretical_kn - 12.92).abs() / 12.92 < 0.002);
        assert!((b.block_force_actual_kn - 10.46).abs() / 10.46 < 0.002);
        // One lever's rod carries two blocks' force: 4 blocks per axle, 2 levers.
        assert!((b.rod_line_force_kn - 2.0 * b.block_force_actual_kn).abs() < 1e-12);
    }

    #[test]
    fn literal_reading_reproduces_the_printed_area_and_eq5_doubles_the_block_force() {
        let b = paper_literal(&BrakeInput::paper_table_2());
        assert!(
            (b.piston_area_mm2 - 32_349.0).abs() < 0.5,
            "{}",
            b.piston_area_mm2
        );
        assert!((b.axle_force_kn - 51.66).abs() < 0.05);
        assert!(
            (b.block_force_theoretical_kn - 25.83).abs() < 0.02,
            "{}",
            b.block_force_theoretical_kn
        );
    }
}
