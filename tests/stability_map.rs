//! A (c, N) map of the frozen-speed stability of the paper's block (src/stability.rs
//! evaluated by src/map.rs): its standstill boundary is the closed form c = N |μ'(0)|,
//! and the budgeted page job gives the same map as the parallel one.

use numerics::grid::{grid, linspace, GridJob};
use physics::block::stability::{stability_with_points, StabilityInput};
use physics::block::Block;
use physics::friction::{FrictionCurve, FrictionLaw, FrictionSpeed};
use physics::wheel::WheelMotion;
use study::scenario::CAST_IRON_K;

/// The paper's block on cast iron at T = 9.5147 kN, braking from 40 km/h.
fn block(damping_ns_m: f64, normal_force_n: f64) -> StabilityInput {
    StabilityInput {
        block: Block {
            mass_kg: 1.3177,
            stiffness_n_m: 6.6040e5,
            damping_ns_m,
            normal_force_n,
            friction: FrictionCurve::Karwatzki(
                FrictionLaw::Karwatzki { k: CAST_IRON_K }.at_force(9.5147),
            ),
            speed: FrictionSpeed::Relative,
            wheel: WheelMotion::Braking {
                v0_m_s: 40.0 / 3.6,
                deceleration_m_s2: 3.92,
            },
        },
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

/// The page's map of the mode-coupling model over (μ, c_y): each row's boundary is the
/// damped onset μ_crit(c_y) of the eigenvalue analysis, found independently of the map.
#[test]
fn mode_coupling_map_boundary_is_mu_critical_of_each_row() {
    use study::map::{axis_named, MapView};
    use study::Scenario;
    let base = Scenario::mode_coupling();
    let x = axis_named("mu_constant", 41).unwrap();
    let y = axis_named("mc_damping_y_ns_m", 7).unwrap();
    let view = MapView::quick_growth(&base, x.clone(), y.clone());
    assert!(view.is_complete());
    let mut crossings = 0;
    for (iy, &cy) in y.values.iter().enumerate() {
        let mut s = base.clone();
        s.set("mc_damping_y_ns_m", &cy.to_string()).unwrap();
        let p = study::inputs::mode_coupling(&s);
        let mu_c = p.mu_critical(x.values[x.values.len() - 1]);
        for (ix, &mu) in x.values.iter().enumerate() {
            let v = view.at(ix, iy).and_then(|q| q.value).unwrap();
            match mu_c {
                Some(c) if (mu - c).abs() > 1e-6 => {
                    assert_eq!(v > 0.0, mu > c, "c_y {cy}, μ {mu}: σ {v}, μ_crit {c}");
                    crossings += usize::from(mu > c && ix > 0 && x.values[ix - 1] < c);
                }
                None => assert!(v <= 0.0),
                _ => {}
            }
        }
    }
    assert!(crossings >= 3, "the boundary crosses the map");
}

/// A click on the drawn map gives back the values of the cell under it.
#[test]
fn a_click_on_the_map_reads_back_the_cell_values() {
    use plotters::prelude::*;
    use study::map::{axis_named, MapView};
    use view::figures::stability_map_view;
    use view::kit::Style;
    let base = study::Scenario::paper_cast_iron();
    // damping_ratio is on a linear slider, stiffness on a log one: both scales.
    for (kx, ky) in [
        ("damping_ratio", "normal_force_kn"),
        ("stiffness_n_m", "block_mass_kg"),
    ] {
        let view = MapView::quick_growth(
            &base,
            axis_named(kx, 9).unwrap(),
            axis_named(ky, 7).unwrap(),
        );
        let mut svg = String::new();
        let frame = {
            let root = SVGBackend::with_string(&mut svg, (640, 480)).into_drawing_area();
            stability_map_view(&root, &view, None, None, "map", &Style::default()).unwrap()
        };
        let (x0, x1) = frame.px;
        let (y0, y1) = frame.py;
        assert!(x1 - x0 > 300 && y1 - y0 > 200, "{frame:?}");
        for (ix, iy) in [(0, 0), (4, 3), (8, 6), (2, 5)] {
            let (nx, ny) = (9.0, 7.0);
            // Cell centres are at equal steps in axis space.
            let px = f64::from(x0) + (ix as f64 + 0.5) / nx * f64::from(x1 - x0);
            let py = f64::from(y1) - (iy as f64 + 0.5) / ny * f64::from(y1 - y0);
            let (vx, vy) = frame.value_at(px, py).unwrap();
            let (wx, wy) = (view.x.values[ix], view.y.values[iy]);
            assert!(
                (vx - wx).abs() < 1e-9 * wx.abs().max(1e-12),
                "{kx}: {vx} vs {wx}"
            );
            assert!(
                (vy - wy).abs() < 1e-9 * wy.abs().max(1e-12),
                "{ky}: {vy} vs {wy}"
            );
        }
        assert_eq!(
            frame.value_at(f64::from(x0) - 5.0, f64::from(y0) + 5.0),
            None
        );
        // The keyboard's cell is outlined (two rectangles), and only on the map.
        let rects = |focus| {
            let mut svg = String::new();
            {
                let root = SVGBackend::with_string(&mut svg, (640, 480)).into_drawing_area();
                stability_map_view(&root, &view, None, focus, "map", &Style::default()).unwrap();
            }
            svg.matches("<rect").count()
        };
        assert_eq!(rects(Some((4, 3))), rects(None) + 2);
        assert_eq!(rects(Some((40, 3))), rects(None));
    }
}

#[test]
fn the_amplitude_reading_records_the_full_records_velocity_bit_for_bit() {
    use physics::contact::BlockColumn;
    use study::map::{metric, point_scenario, Metric};
    use study::scenario::{ModelKind, PRESETS};
    // Every preset of the paper's block, and the corners of the speed suite's map
    // (the paper's stop with μ at v_rel, stick–slip).
    let mut cases: Vec<study::Scenario> = PRESETS
        .iter()
        .map(|p| (p.build)())
        .filter(|s| s.model == ModelKind::Block)
        .collect();
    let mut base = study::Scenario::paper_cast_iron();
    base.set("friction_speed", "relative").unwrap();
    let (x, y) = study::map::default_axes(&base, 32).unwrap();
    for (i, j) in [(0, 0), (31, 0), (0, 31), (31, 31), (16, 9)] {
        cases.push(point_scenario(&base, &x, x.values[i], &y, y.values[j]).unwrap());
    }
    let mut sticking = 0;
    for s in &cases {
        let st = study::setup(s).unwrap();
        let full = study::inputs::oscillator(s, &st.model);
        let mut lean = full.clone();
        lean.velocity_only = true;
        let run = |m: &physics::block::oscillator::FrictionOscillator| {
            numerics::events::simulate(m, st.duration_s, s.sample_rate_hz, &st.options).unwrap()
        };
        let (a, b) = (run(&full), run(&lean));
        assert_eq!(b.series.columns().len(), 3, "time, ẏ, phase");
        for c in [BlockColumn::Time, BlockColumn::Ydot, BlockColumn::Phase] {
            let (ca, cb) = (a.series.col(c), b.series.col(c));
            assert_eq!(ca.len(), cb.len());
            assert!(
                ca.iter().zip(cb).all(|(p, q)| p.to_bits() == q.to_bits()),
                "{c:?} differs: {}",
                s.to_query()
            );
        }
        sticking += usize::from(a.phases.len() > 2);
        // The metric itself, against the full record's reading.
        let t = a.series.col(BlockColumn::Time);
        let v = a.series.col(BlockColumn::Ydot);
        let want = t
            .iter()
            .zip(v)
            .map(|(&t, &v)| (v - st.model.quasi_static_velocity(t)).abs())
            .fold(0.0, f64::max);
        assert_eq!(
            metric(s, Metric::Amplitude).unwrap().to_bits(),
            want.to_bits()
        );
        // And the run's own reading of it: a cell reads back against a run.
        let r = study::run(s).unwrap();
        assert_eq!(r.response.vibration_amplitude_m_s.to_bits(), want.to_bits());
    }
    assert!(sticking >= 3, "stick–slip runs among the cases: {sticking}");
}
