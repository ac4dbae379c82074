//! The compensator as a part against closed forms written out
//! here, independently of the library: the cantilever with a tip mass, Euler buckling
//! and the pinned–pinned beam under axial load, and a stepped, threaded rod by field
//! transfer matrices. Each closed form is solved by bracketing and bisection.
//!
//! The same bodies run natively and in wasm32 (under Node via wasm-bindgen-test).
#![allow(clippy::unwrap_used, clippy::excessive_precision)] // test code; published roots

use physics::modal::{
    self, analyse, buckling_loads, line_bending_system, loaded_bending, Line, LoadState, ModeKind,
    Segment, Segments,
};
use study::scenario::{BeamTheory, Boundary, Mount, Scenario};
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test;

const PI: f64 = std::f64::consts::PI;
const TAU: f64 = std::f64::consts::TAU;
const E_PA: f64 = 200e9;
const RHO: f64 = 7850.0;

fn line(segments: &[Segment], tip_mass_kg: f64) -> Line {
    Line {
        youngs_pa: E_PA,
        density_kg_m3: RHO,
        poisson: 0.29,
        segments: segments.to_vec(),
        tip_mass_kg,
    }
}

/// All roots of `f` on (lo, hi): a scan of `steps` intervals for sign changes, each
/// refined by bisection to the last bit. Independent of the library's solvers.
fn roots(f: impl Fn(f64) -> f64, lo: f64, hi: f64, steps: usize) -> Vec<f64> {
    let mut out = Vec::new();
    let h = (hi - lo) / steps as f64;
    let mut a = lo;
    let mut fa = f(a);
    for i in 1..=steps {
        let b = lo + h * i as f64;
        let fb = f(b);
        if fa == 0.0 {
            out.push(a);
        } else if fa.signum() != fb.signum() && fb != 0.0 {
            let (mut x0, mut x1, mut f0) = (a, b, fa);
            for _ in 0..200 {
                let m = 0.5 * (x0 + x1);
                if m <= x0 || m >= x1 {
                    break;
                }
                let fm = f(m);
                if fm.signum() == f0.signum() {
                    x0 = m;
                    f0 = fm;
                } else {
                    x1 = m;
                }
            }
            out.push(0.5 * (x0 + x1));
        }
        a = b;
        fa = fb;
    }
    out
}

fn area(d_m: f64) -> f64 {
    PI * d_m * d_m / 4.0
}
fn second_moment(d_m: f64) -> f64 {
    PI * d_m.powi(4) / 64.0
}

/// f = (βL)²/(2π L²) √(EI/ρA) of a uniform Euler–Bernoulli rod [Hz].
fn eb_hz(beta_l: f64, d_m: f64, l_m: f64) -> f64 {
    beta_l * beta_l / (TAU * l_m * l_m) * (E_PA * second_moment(d_m) / (RHO * area(d_m))).sqrt()
}

// ------------------------------------------------------------ 1. the block at the tip

/// Cantilever with tip mass M, mass ratio r = M/(ρAL):
/// 1 + cos βL cosh βL + r βL (cos βL sinh βL − sin βL cosh βL) = 0.
fn tip_mass_roots(ratio: f64) -> Vec<f64> {
    let f =
        |x: f64| 1.0 + x.cos() * x.cosh() + ratio * x * (x.cos() * x.sinh() - x.sin() * x.cosh());
    // Divided by cosh so that the scan sees a bounded function with the same roots.
    roots(|x| f(x) / x.cosh(), 0.05, 12.0, 4000)
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn a_tip_mass_on_a_slender_cantilever_follows_the_frequency_equation() {
    // Without a mass the equation gives the textbook roots.
    let r0 = tip_mass_roots(0.0);
    for (got, want) in r0.iter().zip([1.875104069, 4.694091133, 7.854757438]) {
        assert!((got - want).abs() < 1e-8, "{got} vs {want}");
    }
    // A slender rod (L/d = 30): Euler–Bernoulli FE to 0.1 %, Timoshenko within 0.1 %
    // of it once the mesh is fine, approached from above as the mesh refines.
    let (d, l) = (0.010, 0.300);
    let rod_mass = RHO * area(d) * l;
    for ratio in [0.0, 0.25, 1.0, 5.0, 20.0] {
        let want: Vec<f64> = tip_mass_roots(ratio)
            .iter()
            .take(3)
            .map(|&bl| eb_hz(bl, d, l))
            .collect();
        let ln = line(&[Segment::plain(d * 1e3, l * 1e3)], ratio * rod_mass);
        let eb = loaded_bending(
            &ln,
            Boundary::ClampedFree,
            BeamTheory::EulerBernoulli,
            60,
            0.0,
            3,
        )
        .unwrap()
        .unwrap();
        for (i, w) in want.iter().enumerate() {
            let dev = (eb[i].0 / w - 1.0).abs();
            assert!(
                dev < 1e-3,
                "M/ρAL = {ratio}, mode {}: {} vs {w} Hz",
                i + 1,
                eb[i].0
            );
        }
        let mut last = f64::INFINITY;
        for ne in [2u32, 4, 8, 16, 32, 64] {
            let t = loaded_bending(
                &ln,
                Boundary::ClampedFree,
                BeamTheory::Timoshenko,
                ne,
                0.0,
                1,
            )
            .unwrap()
            .unwrap()[0]
                .0;
            assert!(
                t <= last + 1e-9,
                "M/ρAL = {ratio}: {ne} elements {t} Hz after {last}"
            );
            last = t;
        }
        assert!(
            (last / want[0] - 1.0).abs() < 1e-3,
            "Timoshenko {last} vs {}",
            want[0]
        );
    }
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn the_papers_block_on_table_5s_rod_vibrates_at_about_100_hz() {
    let s = Scenario {
        compensator_diameter_mm: 27.89,
        compensator_length_mm: 300.0,
        mount: Mount::RodTip,
        ..Scenario::paper_cast_iron()
    };
    let key = study::inputs::modal(&s);
    let c = modal::coupled_mode(&key).unwrap().unwrap();
    // The frequency equation at M/ρAL = 1.3177 / 1.4381 (Euler–Bernoulli): 100.39 Hz;
    // Timoshenko is a little lower.
    let (d, l) = (0.02789, 0.300);
    let ratio = 1.3177 / (RHO * area(d) * l);
    let eb = eb_hz(tip_mass_roots(ratio)[0], d, l);
    assert!((eb - 100.39).abs() < 0.01, "{eb}");
    assert!(
        c.frequency_hz < eb && (c.frequency_hz / eb - 1.0).abs() < 0.005,
        "{c:?}"
    );
    assert!((c.frequency_hz - 100.1).abs() < 0.1, "{c:?}");
    // The 1-DOF model: √(k₁/m₁) is the mode's frequency; k₁ is close to 3EI/L³ (the
    // paper's k) and m₁ is the block and about a quarter of the rod (33/140 for a
    // massless-spring estimate).
    let f1 = (c.modal_stiffness_n_m / c.modal_mass_kg).sqrt() / TAU;
    assert!((f1 / c.frequency_hz - 1.0).abs() < 1e-12);
    assert!(
        (c.modal_stiffness_n_m / 6.604e5 - 1.0).abs() < 0.01,
        "{c:?}"
    );
    let rod_share = (c.modal_mass_kg - 1.3177) / (RHO * area(d) * l);
    assert!((0.2..0.26).contains(&rod_share), "{rod_share}");
    // Through the chain: the block model takes that mode, and both are reported.
    let r = study::run(&s).unwrap();
    assert!((r.response.natural_frequency_hz / c.frequency_hz - 1.0).abs() < 1e-12);
    let rep = &r.compensator;
    assert_eq!(rep.block_model.mass_kg, c.modal_mass_kg);
    assert_eq!(rep.spring_mount.stiffness_n_m, 6.604e5);
    assert!((rep.spring_mount.natural_frequency_hz - 112.67).abs() < 0.01);
    // Mode 1 is the block's own vibration: not checked against itself.
    assert!(r
        .resonance
        .iter()
        .all(|row| !(row.mode_kind == ModeKind::Bending && row.mode_index == 1)));
}

// ---------------------------------------------------------------- 2. the axial load

/// Euler's P_cr = c π²EI/L² with c = ¼, 1, 2.046 (lowest root of tan x = x: (4.4934/π)²), 4.
fn euler_factor(b: Boundary) -> f64 {
    match b {
        Boundary::ClampedFree => 0.25,
        Boundary::PinnedPinned => 1.0,
        Boundary::ClampedPinned => {
            // The root of tan x = x in (π, 3π/2), by bisection.
            let x = roots(|x| x.sin() - x * x.cos(), PI + 0.01, 1.5 * PI - 0.01, 100)[0];
            (x / PI).powi(2)
        }
        Boundary::ClampedClamped => 4.0,
    }
}

const BOUNDARIES: [Boundary; 4] = [
    Boundary::ClampedFree,
    Boundary::PinnedPinned,
    Boundary::ClampedPinned,
    Boundary::ClampedClamped,
];

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn buckling_loads_of_every_support_converge_to_euler() {
    assert!((euler_factor(Boundary::ClampedPinned) - 2.046).abs() < 1e-3);
    let (d, l) = (0.030, 0.290);
    let ln = line(&[Segment::plain(30.0, 290.0)], 0.0);
    for b in BOUNDARIES {
        let want = euler_factor(b) * PI * PI * E_PA * second_moment(d) / (l * l);
        let mut last = f64::INFINITY;
        for ne in [2u32, 4, 8, 16, 32, 64, 128] {
            let sys = line_bending_system(&ln, b, BeamTheory::EulerBernoulli, ne);
            let p = buckling_loads(&sys.k, &sys.kg, 1).unwrap()[0];
            let dev = (p / want - 1.0).abs();
            // Monotone down to the round-off floor.
            assert!(
                dev <= last * 1.0001 + 1e-8,
                "{b:?}: {ne} elements, {dev:e} after {last:e}"
            );
            last = dev;
            if ne >= 16 {
                assert!(
                    dev < 1e-3,
                    "{b:?}: {ne} elements give {p} N against {want} N"
                );
            }
        }
        assert!(last < 1e-6, "{b:?}: {last:e}");
        // The library's closed form agrees with this one.
        let lib = modal::euler_buckling_load_n(E_PA, second_moment(d), l, b);
        assert!((lib / want - 1.0).abs() < 1e-6, "{b:?}");
    }
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn pinned_pinned_frequencies_follow_one_minus_p_over_p_cr() {
    // Euler–Bernoulli, pinned–pinned: f² = f₀² (1 − P/P_cr) for every mode n with
    // P_cr,n = n² π²EI/L², exactly; the FE approaches it as the mesh refines.
    let (d, l) = (0.030, 0.290);
    let ln = line(&[Segment::plain(30.0, 290.0)], 0.0);
    let p_cr = PI * PI * E_PA * second_moment(d) / (l * l);
    for frac in [0.5, 0.9, -1.0, -3.0] {
        let p = frac * p_cr;
        let mut last = f64::INFINITY;
        for ne in [4u32, 8, 16, 32, 64] {
            let f0 = loaded_bending(
                &ln,
                Boundary::PinnedPinned,
                BeamTheory::EulerBernoulli,
                ne,
                0.0,
                3,
            )
            .unwrap()
            .unwrap();
            let fp = loaded_bending(
                &ln,
                Boundary::PinnedPinned,
                BeamTheory::EulerBernoulli,
                ne,
                p,
                3,
            )
            .unwrap()
            .unwrap();
            let mut worst = 0.0f64;
            for n in 1..=3 {
                let want = 1.0 - p / (p_cr * (n * n) as f64);
                let got = (fp[n - 1].0 / f0[n - 1].0).powi(2);
                worst = worst.max((got - want).abs() / want);
            }
            assert!(
                worst <= last + 1e-12,
                "P/P_cr = {frac}, {ne} elements: {worst:e} after {last:e}"
            );
            last = worst;
        }
        assert!(last < 1e-5, "P/P_cr = {frac}: {last:e}");
    }
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn tension_raises_and_compression_lowers_every_frequency() {
    let stepped: Segments = "30x120,24x170t3".parse().unwrap();
    for segs in [vec![Segment::plain(30.0, 290.0)], stepped.0] {
        for tip in [0.0, 1.3177] {
            let ln = line(&segs, tip);
            for b in BOUNDARIES {
                for theory in [BeamTheory::Timoshenko, BeamTheory::EulerBernoulli] {
                    let at = |p: f64| {
                        loaded_bending(&ln, b, theory, 40, p, 4)
                            .unwrap()
                            .unwrap()
                            .into_iter()
                            .map(|m| m.0)
                            .collect::<Vec<_>>()
                    };
                    let (f0, ft, fc) = (at(0.0), at(-20e3), at(20e3));
                    for i in 0..4 {
                        assert!(
                            ft[i] > f0[i] && fc[i] < f0[i],
                            "{b:?} {theory:?} mode {}",
                            i + 1
                        );
                    }
                }
            }
        }
    }
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn at_and_beyond_buckling_the_report_is_typed_and_finite() {
    let mut s = Scenario::paper_cast_iron();
    let key = study::inputs::modal(&s);
    let p_cr_kn = modal::buckling_load_n(&key).unwrap() / 1000.0;
    // 30 × 290 mm clamped–free, Timoshenko: a little under Euler's 233.3 kN.
    assert!((225.0..233.3).contains(&p_cr_kn), "{p_cr_kn}");
    let state = |s: &Scenario| analyse(&study::inputs::modal(s)).unwrap();
    s.compensator_axial_force_kn = 0.6 * p_cr_kn;
    let near = state(&s);
    assert_eq!(near.compensator.load_state, LoadState::NearBuckling);
    assert!((near.compensator.buckling_safety_factor.unwrap() - 1.0 / 0.6).abs() < 1e-9);
    s.compensator_axial_force_kn = 0.3 * p_cr_kn;
    assert_eq!(state(&s).compensator.load_state, LoadState::Compression);
    for over in [1.0, 1.5, 40.0] {
        s.compensator_axial_force_kn = over * p_cr_kn;
        let a = state(&s);
        assert_eq!(a.compensator.load_state, LoadState::Buckled, "{over}");
        assert!(a.compensator.loaded_bending_hz.is_empty());
        assert!(a
            .modes
            .iter()
            .all(|m| m.kind != ModeKind::Bending && m.frequency_hz > 0.0));
        // The whole chain runs, and the page says so.
        let r = study::run(&s).unwrap();
        assert!(r.notes.iter().any(|n| n.id == "buckled"));
        let json = serde_json::to_value(&r).unwrap();
        assert_eq!(json["compensator"]["load_state"], "buckled");
    }
    // The block on a buckled rod has no stiffness: a typed error naming the key.
    s.mount = Mount::RodTip;
    let e = study::run(&s).unwrap_err().to_string();
    assert!(
        e.contains("compensator_axial_force_kn") && e.contains("mount"),
        "{e}"
    );
    // Axial stress at the root of a thread against yield.
    let t = Scenario {
        compensator_segments: "30x120,24x170t3".parse().unwrap(),
        compensator_axial_force_kn: -50.0,
        ..Scenario::paper_cast_iron()
    };
    let c = state(&t).compensator;
    let root = 24.0 - 1.226869 * 3.0;
    let sigma = -50e3 / area(root / 1000.0) / 1e6;
    assert!(
        (c.axial_stress_mpa / sigma - 1.0).abs() < 1e-5,
        "{}",
        c.axial_stress_mpa
    );
    assert!((c.stress_ratio - c.axial_stress_mpa.abs() / 589.0).abs() < 1e-12);
    assert_eq!(c.load_state, LoadState::Tension);
    assert!(c.buckling_safety_factor.is_none());
}

// ------------------------------------------------------------ 3. steps and threads

/// The Euler–Bernoulli field transfer matrix of a uniform segment for the state
/// (w, w', M = EI w'', Q = EI w''') at circular frequency ω, with the Krylov–Duncan
/// functions S, T, U, V of βl, β⁴ = ρA ω² / EI.
fn field(ei: f64, rhoa: f64, len: f64, omega: f64) -> [[f64; 4]; 4] {
    let b = (rhoa * omega * omega / ei).powf(0.25);
    let x = b * len;
    let (ch, sh, c, s) = (x.cosh(), x.sinh(), x.cos(), x.sin());
    let (ks, kt, ku, kv) = (
        (ch + c) / 2.0,
        (sh + s) / 2.0,
        (ch - c) / 2.0,
        (sh - s) / 2.0,
    );
    [
        [ks, kt / b, ku / (b * b * ei), kv / (b.powi(3) * ei)],
        [b * kv, ks, kt / (b * ei), ku / (b * b * ei)],
        [ei * b * b * ku, ei * b * kv, ks, kt / b],
        [ei * b.powi(3) * kt, ei * b * b * ku, b * kv, ks],
    ]
}

fn mat_mul(a: &[[f64; 4]; 4], b: &[[f64; 4]; 4]) -> [[f64; 4]; 4] {
    let mut c = [[0.0; 4]; 4];
    for i in 0..4 {
        for j in 0..4 {
            c[i][j] = (0..4).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    c
}

/// Clamped at x = 0 (w = w' = 0), free at L (M = Q = 0): the determinant of the
/// (M, Q) × (M₀, Q₀) block of the product of the segments' field matrices (the point
/// matrix at each step is the identity: w, w', M, Q are continuous).
fn stepped_det(segs: &[Segment], omega: f64) -> f64 {
    let mut t = [
        [1.0, 0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ];
    for s in segs {
        let ei = E_PA * second_moment(s.stiffness_diameter_mm() / 1000.0);
        let rhoa = RHO * area(s.mass_diameter_mm() / 1000.0);
        t = mat_mul(&field(ei, rhoa, s.length_mm / 1000.0, omega), &t);
    }
    t[2][2] * t[3][3] - t[2][3] * t[3][2]
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn a_stepped_threaded_rod_matches_transfer_matrices_and_a_fine_mesh() {
    let segs: Segments = "30x120,24x170t3".parse().unwrap();
    // The transfer-matrix roots, scaled so that the scan sees moderate numbers.
    let scale = |w: f64| {
        let b = (RHO * area(0.02) * w * w / (E_PA * second_moment(0.02))).powf(0.25);
        (b * 0.29).cosh().powi(2)
    };
    let want: Vec<f64> = roots(
        |w| stepped_det(&segs.0, w) / scale(w),
        TAU * 20.0,
        TAU * 6000.0,
        6000,
    )
    .into_iter()
    .map(|w| w / TAU)
    .take(3)
    .collect();
    assert_eq!(want.len(), 3, "{want:?}");
    // A uniform rod through the same code gives the textbook clamped–free roots.
    let plain = [Segment::plain(30.0, 290.0)];
    let w1 = roots(
        |w| stepped_det(&plain, w) / scale(w),
        TAU * 20.0,
        TAU * 400.0,
        400,
    )[0] / TAU;
    assert!(
        (w1 / eb_hz(1.875104069, 0.03, 0.29) - 1.0).abs() < 1e-9,
        "{w1}"
    );

    let ln = line(&segs.0, 0.0);
    let fe = |theory, ne| {
        loaded_bending(&ln, Boundary::ClampedFree, theory, ne, 0.0, 3)
            .unwrap()
            .unwrap()
            .into_iter()
            .map(|m| m.0)
            .collect::<Vec<_>>()
    };
    // Euler–Bernoulli FE against the transfer matrices, converging with the mesh.
    let mut last = f64::INFINITY;
    for ne in [4u32, 8, 16, 32, 64, 128] {
        let f = fe(BeamTheory::EulerBernoulli, ne);
        let worst = (0..3)
            .map(|i| (f[i] / want[i] - 1.0).abs())
            .fold(0.0, f64::max);
        assert!(
            worst <= last + 1e-12,
            "{ne} elements: {worst:e} after {last:e}"
        );
        last = worst;
    }
    assert!(last < 1e-6, "{last:e} ({want:?})");
    // Timoshenko: a coarse mesh against a fine mesh of the same model.
    let fine = fe(BeamTheory::Timoshenko, 1000);
    let mut last = f64::INFINITY;
    for ne in [4u32, 8, 16, 32, 64] {
        let f = fe(BeamTheory::Timoshenko, ne);
        let worst = (0..3)
            .map(|i| (f[i] / fine[i] - 1.0).abs())
            .fold(0.0, f64::max);
        assert!(worst <= last + 1e-12, "{ne} elements: {worst:e}");
        last = worst;
    }
    assert!(last < 1e-4, "{last:e}");
    // Shear lowers the frequencies; the step sits on a node.
    assert!((0..3).all(|i| fine[i] < want[i]));
    assert_eq!(ln.elements_per_segment(40), vec![17, 23]);
    // The rod's mass uses the thread's mean diameter.
    let m = RHO * (area(0.030) * 0.12 + area(segs.0[1].mass_diameter_mm() / 1000.0) * 0.17);
    assert!((ln.rod_mass_kg() / m - 1.0).abs() < 1e-12);
}

// ------------------------------------------------------------ keys and round trip

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn the_new_keys_parse_round_trip_and_refuse_with_their_names() {
    let mut s = Scenario::default();
    s.apply_pairs([
        ("compensator_segments", "30X120, 24x170t3"),
        ("mount", "rod-tip"),
        ("compensator_axial_force_kn", "-12.5"),
        ("yield_strength_mpa", "450"),
    ])
    .unwrap();
    assert_eq!(s.get("compensator_segments").unwrap(), "30x120,24x170t3");
    assert_eq!(s.mount, Mount::RodTip);
    let q = s.to_query();
    assert!(q.contains("compensator_segments=30x120%2C24x170t3"), "{q}");
    assert_eq!(Scenario::from_query(&q).unwrap(), s);
    // Back to the plain rod.
    s.set("compensator_segments", "").unwrap();
    assert!(s.compensator_segments.is_empty());
    assert_eq!(Scenario::from_query(&s.to_query()).unwrap(), s);

    let e = s
        .set("compensator_segments", "30x120,24")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("compensator_segments") && e.contains("segment 2"),
        "{e}"
    );
    let e = s
        .set("compensator_segments", "30x0.5")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("compensator_segments") && e.contains("mm") && e.contains("[1, 3000]"),
        "{e}"
    );
    let e = s
        .set("compensator_axial_force_kn", "2e4")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("compensator_axial_force_kn") && e.contains("[-10000, 10000] kN"),
        "{e}"
    );
    let e = s.set("yield_strength_mpa", "0").unwrap_err().to_string();
    assert!(e.contains("yield_strength_mpa") && e.contains("MPa"), "{e}");
    // The block at a free end the supports do not have.
    let e = s
        .apply_pairs([("mount", "rod-tip"), ("boundary", "pinned-pinned")])
        .unwrap_err()
        .to_string();
    assert!(e.contains("mount") && e.contains("boundary"), "{e}");
}

/// The solid model covers at least the beam's range: on a short, thick rod (40 × 120
/// mm) whose beam modes run to 33 kHz it finds the torsion and second bending modes
/// (6.5 and 9.1 kHz) that a fixed 6 kHz limit left out, and its Sturm count proves the
/// list complete up to its limit.
#[test]
fn the_solid_covers_the_beams_range() {
    let mut s = study::scenario::Scenario::default();
    for (k, v) in [
        ("compensator_diameter_mm", "40"),
        ("compensator_length_mm", "120"),
        ("compensator_model", "solid"),
    ] {
        s.set(k, v).unwrap();
    }
    let beam_top = {
        let mut b = s.clone();
        b.set("compensator_model", "beam").unwrap();
        let r = study::run(&b).unwrap();
        r.modes.iter().map(|m| m.frequency_hz).fold(0.0, f64::max)
    };
    let r = study::run(&s).unwrap();
    let solid = r.compensator.analysis.solid.as_ref().unwrap();
    assert!(
        solid.max_frequency_hz >= beam_top,
        "{} < {beam_top}",
        solid.max_frequency_hz
    );
    for p in &solid.problems {
        assert_eq!(
            p.sturm_count, p.found,
            "{:?}: the count proves the list",
            p.problem
        );
    }
    let kinds: Vec<_> = r.modes.iter().map(|m| (m.kind, m.frequency_hz)).collect();
    use physics::modal::ModeKind;
    assert!(
        kinds
            .iter()
            .filter(|(k, _)| *k == ModeKind::Bending)
            .count()
            >= 2,
        "{kinds:?}"
    );
    assert!(
        kinds
            .iter()
            .any(|(k, f)| *k == ModeKind::Torsion && (6000.0..7000.0).contains(f)),
        "{kinds:?}"
    );
}

// ------------------------------------------------------- 5. random rods, every support

/// βL of the first `n` bending modes of a uniform Euler–Bernoulli rod on support `b`:
/// 1 + cos x cosh x = 0 (clamped–free), sin x = 0 (pinned–pinned),
/// tan x = tanh x (clamped–pinned), 1 − cos x cosh x = 0 (clamped–clamped).
fn eb_roots(b: Boundary, n: usize) -> Vec<f64> {
    let hi = (n as f64 + 1.5) * PI;
    let r = match b {
        Boundary::ClampedFree => roots(|x| (1.0 + x.cos() * x.cosh()) / x.cosh(), 0.5, hi, 4000),
        Boundary::PinnedPinned => (1..=n).map(|k| k as f64 * PI).collect(),
        Boundary::ClampedPinned => roots(|x| x.sin() - x.cos() * x.tanh(), 0.5, hi, 4000),
        Boundary::ClampedClamped => roots(|x| (1.0 - x.cos() * x.cosh()) / x.cosh(), 0.5, hi, 4000),
    };
    r.into_iter().take(n).collect()
}

/// The n-th bending frequency [Hz] of a pinned–pinned Timoshenko rod: with w = W sin kx,
/// φ = Φ cos kx, k = nπ/L, the two equations give
/// (κGA k² − ρAω²)(ρIω² − EI k² − κGA) + (κGA k)² = 0, a quadratic in ω² whose lower
/// root is the bending branch (κ = 6(1+ν)/(7+6ν), Cowper's for a solid circle).
fn timoshenko_pinned_hz(n: usize, d: f64, l: f64, e: f64, rho: f64, nu: f64) -> f64 {
    let (a, i) = (area(d), second_moment(d));
    let kga = 6.0 * (1.0 + nu) / (7.0 + 6.0 * nu) * e / (2.0 * (1.0 + nu)) * a;
    let k = n as f64 * PI / l;
    // (ρA)(ρI) ω⁴ − [ρA (EI k² + κGA) + ρI κGA k²] ω² + κGA k² EI k² = 0
    let qa = rho * a * rho * i;
    let qb = rho * a * (e * i * k * k + kga) + rho * i * kga * k * k;
    let qc = kga * k * k * e * i * k * k;
    // The smaller root as the product of the roots over the larger, which keeps its
    // digits where the two differ by orders of magnitude.
    let larger = (qb + (qb * qb - 4.0 * qa * qc).sqrt()) / (2.0 * qa);
    (qc / qa / larger).sqrt() / TAU
}

/// A small deterministic generator (xorshift64*) for the random rods.
struct Draw(u64);

impl Draw {
    fn between(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let u = (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * u
    }
}

#[cfg_attr(not(target_arch = "wasm32"), test)]
#[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
fn random_rods_on_every_support_follow_the_closed_forms() {
    // Through the whole chain: random diameters, lengths, moduli, densities and Poisson
    // ratios on the four supports, stubby rods to slender ones. Euler–Bernoulli bending
    // against its frequency equations; Timoshenko on pinned–pinned against its
    // quadratic; axial and torsion of the clamped–free and clamped–clamped rods against
    // (2n − 1) c/4L and n c/2L.
    let mut draw = Draw(0x0d15_c0de_5eed);
    for case in 0..16 {
        let b = BOUNDARIES[case % 4];
        let (d_mm, l_mm) = (draw.between(10.0, 60.0), draw.between(200.0, 2000.0));
        let (e_gpa, rho, nu) = (
            draw.between(70.0, 210.0),
            draw.between(2700.0, 8000.0),
            draw.between(0.25, 0.35),
        );
        let mut s = Scenario::default();
        for (k, v) in [
            ("compensator_diameter_mm", d_mm),
            ("compensator_length_mm", l_mm),
            ("youngs_modulus_gpa", e_gpa),
            ("density_kg_m3", rho),
            ("poisson_ratio", nu),
            ("elements", 80.0),
        ] {
            s.set(k, &study::scenario::fmt_num(v)).unwrap();
        }
        s.boundary = b;
        // The values as the scenario holds them (the text rounds to 12 digits).
        let (d, l) = (
            s.compensator_diameter_mm / 1000.0,
            s.compensator_length_mm / 1000.0,
        );
        let (e, rho, nu) = (s.youngs_modulus_gpa * 1e9, s.density_kg_m3, s.poisson_ratio);
        let g = e / (2.0 * (1.0 + nu));
        for theory in [BeamTheory::EulerBernoulli, BeamTheory::Timoshenko] {
            if theory == BeamTheory::Timoshenko && b != Boundary::PinnedPinned {
                continue;
            }
            s.beam_theory = theory;
            let r = study::run(&s).unwrap();
            let of = |kind: ModeKind| -> Vec<f64> {
                r.modes
                    .iter()
                    .filter(|m| m.kind == kind)
                    .map(|m| m.frequency_hz)
                    .collect()
            };
            let bending = of(ModeKind::Bending);
            assert!(
                !bending.is_empty(),
                "case {case}: no bending mode ({})",
                s.to_query()
            );
            let want: Vec<f64> = match theory {
                BeamTheory::EulerBernoulli => eb_roots(b, bending.len())
                    .into_iter()
                    .map(|x| x * x / (TAU * l * l) * d / 4.0 * (e / rho).sqrt())
                    .collect(),
                BeamTheory::Timoshenko => (1..=bending.len())
                    .map(|n| timoshenko_pinned_hz(n, d, l, e, rho, nu))
                    .collect(),
            };
            // Measured over these rods at 80 elements: Euler–Bernoulli's cubics within
            // 7·10⁻⁷, Timoshenko's elements within 5.2·10⁻⁴ (second order in the
            // element length: checked below at twice the elements).
            let tol = match theory {
                BeamTheory::EulerBernoulli => 1e-5,
                BeamTheory::Timoshenko => 1e-3,
            };
            if theory == BeamTheory::Timoshenko {
                let mut fine = s.clone();
                fine.elements = 2 * s.elements;
                let rf = study::run(&fine).unwrap();
                let fine_bending = rf.modes.iter().filter(|m| m.kind == ModeKind::Bending);
                for (n, (coarse, f)) in bending.iter().zip(fine_bending).enumerate() {
                    let (dc, df) = (
                        (coarse / want[n] - 1.0).abs(),
                        (f.frequency_hz / want[n] - 1.0).abs(),
                    );
                    assert!(
                        df < dc / 3.0 || df < 1e-7,
                        "case {case}: Timoshenko bending {} off by {dc:e} at {} elements, {df:e} at {}",
                        n + 1,
                        s.elements,
                        fine.elements
                    );
                }
            }
            assert_eq!(want.len(), bending.len(), "case {case}: closed-form roots");
            for (n, (got, want)) in bending.iter().zip(&want).enumerate() {
                assert!(
                    (got / want - 1.0).abs() < tol,
                    "case {case}, {b:?}, {theory:?}: bending {} at {got} Hz, closed form {want} Hz ({})",
                    n + 1,
                    s.to_query()
                );
            }
            // Mode n's frequency [Hz] at wave speed c [m/s] where both ends' conditions
            // are those of a clamp: fixed–free (2n − 1) c/4L, fixed–fixed n c/2L.
            let ends: Option<fn(usize, f64, f64) -> f64> = match b {
                Boundary::ClampedFree => Some(|n, c, l| (2 * n - 1) as f64 * c / (4.0 * l)),
                Boundary::ClampedClamped => Some(|n, c, l| n as f64 * c / (2.0 * l)),
                _ => None,
            };
            if let Some(f) = ends {
                for (kind, c) in [
                    (ModeKind::Axial, (e / rho).sqrt()),
                    (ModeKind::Torsion, (g / rho).sqrt()),
                ] {
                    assert!(!of(kind).is_empty(), "case {case}, {b:?}: no {kind:?} mode");
                    for (n, got) in of(kind).iter().enumerate() {
                        let want = f(n + 1, c, l);
                        // Linear elements: within 2.6·10⁻⁴ at 80 (measured).
                        assert!(
                            (got / want - 1.0).abs() < 1e-3,
                            "case {case}, {b:?}: {kind:?} {} at {got} Hz, closed form {want} Hz ({})",
                            n + 1,
                            s.to_query()
                        );
                    }
                }
            }
        }
    }
}
