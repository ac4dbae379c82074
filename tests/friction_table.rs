//! A measured μ(v) table (`material = table`): a table sampled from Karwatzki's law
//! reproduces the law's run within the bound its interpolation error sets, its slope
//! gives the stability reading, and the table travels through the URL and the CLI.

#![allow(clippy::unwrap_used)] // test code

mod common;

use common::block::{random_table, Rng};
use physics::contact::BlockColumn;
use physics::friction::{FrictionCurve, MuTable};
use study::results::PhaseKind;
use study::scenario::{Damping, FrictionSpeed, Material, Scenario};

/// μ of the scenario's law at speed v [m/s].
fn law(s: &Scenario, n_kn: f64) -> FrictionCurve {
    study::inputs::friction_curve(s, n_kn)
}

/// `s` with its law replaced by a table of `n` points sampled from it, evenly from 0 to
/// `hi_kmh`, unrounded.
fn tabled(s: &Scenario, n_kn: f64, n: usize, hi_kmh: f64) -> Scenario {
    let curve = law(s, n_kn);
    let mut t = s.clone();
    t.material = Material::Table;
    t.mu_table = MuTable::sampled(|v| curve.mu(v / 3.6), 0.0, hi_kmh, n).unwrap();
    t
}

/// Largest |μ_table − μ_law| and |μ'_table − μ'_law| [-, s/m] over 0 … `hi_kmh`.
fn interpolation_error(a: &FrictionCurve, b: &FrictionCurve, hi_kmh: f64) -> (f64, f64) {
    (0..=20_000)
        .map(|i| hi_kmh / 3.6 * f64::from(i) / 20_000.0)
        .map(|v| ((a.mu(v) - b.mu(v)).abs(), (a.dmu_dv(v) - b.dmu_dv(v)).abs()))
        .fold((0.0, 0.0), |(m, d), (x, y)| {
            (f64::max(m, x), f64::max(d, y))
        })
}

/// Time of the first stick of a run, or its end.
fn first_stick(r: &study::results::Results) -> f64 {
    r.phases
        .iter()
        .find(|p| p.kind == PhaseKind::Stick)
        .map_or(r.response.end_time_s, |p| p.start_s)
}

/// With μ at the wheel speed the block is linear, m ë + c ė + k e = N δμ(t) for the
/// difference e of two runs whose laws differ by δμ, from e = ė = 0. Its velocity
/// impulse response is bounded by e^(−αt) ω_n/(m ω_d) (α = c/2m), so until either run
/// sticks |ė(t)| ≤ N max|δμ| ω_n (1 − e^(−αT))/(α m ω_d) and |e| the same over ω_n.
#[test]
fn a_table_sampled_from_the_law_at_20_speeds_reproduces_the_law_s_run_within_its_bound() {
    let mut cases = vec![Scenario::paper_cast_iron(), Scenario::paper_composite()];
    // Parameter sets beside the presets: other shoes, masses, stiffnesses and forces.
    let mut rng = Rng(0x7ab1_e5ee_d000);
    for _ in 0..4 {
        let mut s = Scenario::paper_cast_iron();
        s.material = if rng.next() < 0.5 {
            Material::Composite
        } else {
            Material::CastIron
        };
        s.block_mass_kg = rng.between(0.5, 5.0);
        s.stiffness_n_m = 10f64.powf(rng.between(5.0, 6.5));
        s.damping = Damping::Ratio(rng.between(0.01, 0.08));
        s.normal_force_kn = Some(rng.between(4.0, 20.0));
        s.initial_speed_kmh = rng.between(20.0, 80.0);
        s.duration_s = Some(rng.between(0.5, 2.0));
        cases.push(s);
    }
    for s in cases {
        let s = Scenario {
            rtol: 1e-10,
            atol: 1e-13,
            ..s
        };
        let n_kn = s.normal_force_kn.unwrap();
        let t = tabled(&s, n_kn, 20, s.initial_speed_kmh);
        let (d_mu, _) = interpolation_error(&law(&s, n_kn), &law(&t, n_kn), s.initial_speed_kmh);
        let (a, b) = (study::run(&s).unwrap(), study::run(&t).unwrap());
        let m = s.block_mass_kg;
        let k = s.stiffness_n_m;
        let c = s.damping_ns_m();
        let wn = (k / m).sqrt();
        let alpha = c / (2.0 * m);
        let wd = (wn * wn - alpha * alpha).sqrt();
        let until = first_stick(&a).min(first_stick(&b));
        let gain = (1.0 - (-alpha * until).exp()) / (alpha * m * wd);
        let bound_v = n_kn * 1000.0 * d_mu * wn * gain;
        let bound_y = n_kn * 1000.0 * d_mu * gain;
        let q = t.to_query();
        let (time, ya, yb) = (
            a.series.col(BlockColumn::Time),
            a.series.col(BlockColumn::Y),
            b.series.col(BlockColumn::Y),
        );
        let (va, vb) = (
            a.series.col(BlockColumn::Ydot),
            b.series.col(BlockColumn::Ydot),
        );
        let mut worst = (0.0f64, 0.0f64);
        for i in 0..time.len().min(yb.len()) {
            if time[i] >= until {
                break;
            }
            worst.0 = worst.0.max((ya[i] - yb[i]).abs());
            worst.1 = worst.1.max((va[i] - vb[i]).abs());
        }
        // Solver noise at rtol 1e-10 on ẏ up to about 1 m/s: 1e-9.
        assert!(
            worst.1 <= bound_v + 1e-9,
            "ẏ {:e} > bound {bound_v:e} ({q})",
            worst.1
        );
        assert!(
            worst.0 <= bound_y + 1e-12,
            "y {:e} > bound {bound_y:e} ({q})",
            worst.0
        );
        // The bound is not vacuous: the interpolation is good to 10⁻⁴ in μ here.
        assert!(d_mu < 1e-3 && d_mu > 0.0, "{d_mu}");
        // and the runs do differ (a table is not the law).
        assert!(worst.1 > 0.0);
    }
}

/// With μ at the relative speed the table's slope is the negative damping: the growth
/// rate of sliding, σ = (N(−μ') − c)/2m for the underdamped block, differs from the law's
/// by N |δμ'(v)|/2m at each frozen speed v, and by no more than N max|δμ'|/2m anywhere.
#[test]
fn the_table_s_slope_gives_the_stability_reading_within_the_slope_error() {
    for s in [Scenario::negative_damping(), {
        let mut s = Scenario::negative_damping();
        s.material = Material::Composite;
        s.block_mass_kg = 2.5;
        s.normal_force_kn = Some(13.0);
        s
    }] {
        let n_kn = s.normal_force_kn.unwrap();
        let t = tabled(&s, n_kn, 20, 1.1 * s.initial_speed_kmh);
        let (_, d_slope) = interpolation_error(&law(&s, n_kn), &law(&t, n_kn), s.initial_speed_kmh);
        let (a, b) = (study::run(&s).unwrap(), study::run(&t).unwrap());
        let (sa, sb) = (a.stability.as_ref().unwrap(), b.stability.as_ref().unwrap());
        let bound = n_kn * 1000.0 * d_slope / (2.0 * s.block_mass_kg);
        assert_eq!(sa.sigma.len(), sb.sigma.len());
        for (p, q) in sa.sigma.iter().zip(&sb.sigma) {
            assert_eq!(p.t_s, q.t_s);
            let d = (p.sigma_1_s - q.sigma_1_s).abs();
            assert!(
                d <= bound * (1.0 + 1e-9) + 1e-9,
                "σ {d:e} > {bound:e} at t = {}",
                p.t_s
            );
            let (la, lb) = (law(&s, n_kn), law(&t, n_kn));
            let here = n_kn * 1000.0 * (la.dmu_dv(p.v_m_s) - lb.dmu_dv(p.v_m_s)).abs()
                / (2.0 * s.block_mass_kg);
            assert!(
                (d - here).abs() <= 1e-9 * (1.0 + p.sigma_1_s.abs()),
                "σ differs by {d:e}, the slopes by {here:e} at v = {} m/s",
                p.v_m_s
            );
        }
        // Both read the same verdict at the start.
        assert_eq!(
            sa.growth_rate_start_1_s > 0.0,
            sb.growth_rate_start_1_s > 0.0,
            "{} vs {}",
            sa.growth_rate_start_1_s,
            sb.growth_rate_start_1_s
        );
    }
}

#[test]
fn random_dynamometer_tables_solve_with_the_contact_s_invariants() {
    // Stick within μ_s N and friction against the slip, in every sample of runs whose
    // tables scatter (they rise and fall between points).
    let mut rng = Rng(0xd1a0_7ab1_e000);
    for case in 0..6 {
        let mut s = Scenario::negative_damping();
        s.material = Material::Table;
        s.mu_table = random_table(&mut rng, 1.2 * s.initial_speed_kmh);
        s.friction_speed = if case % 2 == 0 {
            FrictionSpeed::Relative
        } else {
            FrictionSpeed::Wheel
        };
        let r = study::run(&s).unwrap();
        let n = r.response.normal_force_kn * 1000.0;
        let curve = law(&s, r.response.normal_force_kn);
        let mu_s = s.mu_static_ratio * curve.mu(0.0);
        let (phase, f, vrel) = (
            r.series.col(BlockColumn::Phase),
            r.series.col(BlockColumn::Friction),
            r.series.col(BlockColumn::VRel),
        );
        for i in 0..phase.len() {
            if phase[i] == 1.0 {
                // Stick: the contact carries at most μ_s N, or with μ at the wheel speed
                // the kinetic law there where that is larger (Filippov's sliding mode).
                let hold = if s.friction_speed == FrictionSpeed::Wheel {
                    mu_s.max(curve.mu(r.series.col(BlockColumn::VWheel)[i]))
                } else {
                    mu_s
                };
                assert!(
                    f[i].abs() <= hold * n * (1.0 + 1e-9),
                    "case {case} sample {i}"
                );
            } else if vrel[i].abs() > 1e-6 {
                assert!(
                    f[i] * vrel[i] >= 0.0,
                    "case {case} sample {i}: F against the slip"
                );
            }
        }
    }
}

#[test]
fn the_table_travels_in_the_link_and_the_cli_and_bad_points_are_named() {
    let mut s = Scenario::negative_damping();
    s.set("material", "table").unwrap();
    s.set("mu_table", "0:0.4, 10:0.33,20:0.3,40:0.25").unwrap();
    let back = Scenario::from_query(&s.to_query()).unwrap();
    assert_eq!(back, s);
    assert_eq!(back.mu_table.to_string(), "0:0.4,10:0.33,20:0.3,40:0.25");
    // CSV, as pasted from a spreadsheet, is taken too and stored in the key form.
    s.set("mu_table", "v_kmh,mu\n0,0.4\n10,0.33\n20,0.3\n")
        .unwrap();
    assert_eq!(s.mu_table.to_string(), "0:0.4,10:0.33,20:0.3");
    let e = s
        .set("mu_table", "0:0.4,10:0.33,5:0.3")
        .unwrap_err()
        .to_string();
    assert!(e.contains("mu_table") && e.contains("point 3"), "{e}");
    let e = s
        .set("mu_table", "v,mu\n0,0.4\n10,3\n20,0.3\n")
        .unwrap_err()
        .to_string();
    assert!(e.contains("line 3") && e.contains("0 < μ ≤ 2"), "{e}");
    // The table's own points are in the results, beside the sampled curve.
    let r = study::run(&s).unwrap();
    assert_eq!(
        r.friction.points,
        vec![[0.0, 0.4], [10.0, 0.33], [20.0, 0.3]]
    );
    assert!(r
        .notes
        .iter()
        .any(|n| n.id == "mu-table" && n.text.contains("beyond the table")));
}
