//! A (c, N) map of the frozen-speed stability of the paper's block (src/stability.rs
//! evaluated by src/map.rs): its standstill boundary is the closed form c = N |μ'(0)|,
//! and the budgeted page job gives the same map as the parallel one.

use brakevib::friction::FrictionLaw;
use brakevib::map::{grid, linspace, GridJob};
use brakevib::models::FrictionCurve;
use brakevib::scenario::CAST_IRON_K;
use brakevib::stability::{stability_with_points, StabilityInput};

/// The paper's block on cast iron at T = 9.5147 kN, braking from 40 km/h.
fn block(damping_ns_m: f64, normal_force_n: f64) -> StabilityInput {
    StabilityInput {
        mass_kg: 1.3177,
        stiffness_n_m: 6.6040e5,
        damping_ns_m,
        normal_force_n,
        friction: FrictionCurve::Karwatzki(
            FrictionLaw::Karwatzki { k: CAST_IRON_K }.at_force(9.5147),
        ),
        friction_at_relative_speed: true,
        v0_m_s: 40.0 / 3.6,
        deceleration_m_s2: 3.92,
        duration_s: 3.0,
    }
}

#[test]
fn standstill_boundary_is_c_equals_n_times_the_slope() {
    let cs = linspace(0.0, 1000.0, 21); // c [N·s/m]
    let ns = linspace(1000.0, 20_000.0, 17); // N [N]
    let cell = |ix: usize, iy: usize| {
        stability_with_points(&block(cs[ix], ns[iy]), 64).map(|r| {
            (
                r.growth_rate_standstill_1_s,
                r.e_folds,
                r.unstable_intervals.len(),
            )
        })
    };
    let map = grid(cs.len(), ns.len(), cell, |_, _| {});
    let slope =
        FrictionCurve::Karwatzki(FrictionLaw::Karwatzki { k: CAST_IRON_K }.at_force(9.5147))
            .dmu_dv(0.0);
    assert!(slope < 0.0);
    let mut unstable = 0;
    for (iy, &n) in ns.iter().enumerate() {
        for (ix, &c) in cs.iter().enumerate() {
            let (sigma0, e_folds, intervals) = map[iy * cs.len() + ix].clone().unwrap();
            let margin = n * slope.abs() - c; // > 0: unstable at standstill
            assert_eq!(sigma0 > 0.0, margin > 0.0, "c = {c}, N = {n}");
            assert_eq!(e_folds > 0.0, intervals > 0, "c = {c}, N = {n}");
            if margin > 0.0 {
                unstable += 1;
                assert!(intervals == 1 && e_folds > 0.0);
            }
        }
    }
    // The boundary crosses the map: both sides are populated.
    assert!(
        unstable > 20 && unstable < cs.len() * ns.len() - 20,
        "{unstable}"
    );

    // The page's budgeted job gives the same map.
    let mut job = GridJob::new(cs.len(), ns.len(), cell);
    while !job.step(13) {}
    assert_eq!(job.into_results(), map);
}
