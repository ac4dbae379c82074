//! The axisymmetric-harmonic solid model of the compensator rod against closed forms,
//! the beam model and the 3-D solid figures of REFERENCE.md §6.
#![allow(clippy::unwrap_used)] // test code

use brakevib_physics::modal::solid::{assemble, eigen_below, Problem, Supports};
use brakevib_physics::modal::ModalError;
use brakevib_physics::modal::{
    bending_modes, solid_convergence, solid_modes, BeamTheory, Boundary, Rod, Segment, SolidInput,
    SolidModeKind,
};

const TAU: f64 = std::f64::consts::TAU;

fn rod(d_mm: f64, l_mm: f64) -> Rod {
    Rod {
        diameter_m: d_mm * 1e-3,
        length_m: l_mm * 1e-3,
        youngs_pa: 200e9,
        density_kg_m3: 7850.0,
        poisson: 0.29,
    }
}

fn rel(a: f64, b: f64) -> f64 {
    a / b - 1.0
}

#[test]
fn slender_rod_bends_like_the_timoshenko_beam() {
    let mut s = SolidInput::plain_rod(10.0, 400.0);
    s.mesh_mm = 2.5;
    s.max_frequency_hz = 1000.0;
    s.max_harmonic = 1;
    let r = solid_modes(&s).unwrap();
    let beam = bending_modes(
        &rod(10.0, 400.0),
        Boundary::ClampedFree,
        BeamTheory::Timoshenko,
        400,
        3,
    )
    .unwrap();
    let solid: Vec<f64> = r
        .of_kind(SolidModeKind::Bending)
        .map(|m| m.frequency_hz)
        .collect();
    assert_eq!(solid.len(), 3, "{solid:?}");
    for (k, (f, (fb, _))) in solid.iter().zip(&beam).enumerate() {
        assert!(
            rel(*f, *fb).abs() < 0.005,
            "mode {}: {f} vs beam {fb}",
            k + 1
        );
    }
}

#[test]
fn torsion_matches_the_closed_form() {
    let mut s = SolidInput::plain_rod(30.0, 290.0);
    s.max_frequency_hz = 15_000.0;
    s.max_harmonic = 0;
    let r = solid_modes(&s).unwrap();
    let g = 200e9 / (2.0 * 1.29);
    let c = (g / 7850.0f64).sqrt();
    let torsion: Vec<f64> = r
        .of_kind(SolidModeKind::Torsion)
        .map(|m| m.frequency_hz)
        .collect();
    assert_eq!(torsion.len(), 3, "{torsion:?}");
    for (k, f) in torsion.iter().enumerate() {
        let exact = (2 * k + 1) as f64 / (4.0 * 0.29) * c;
        assert!(rel(*f, exact).abs() < 1e-4, "k = {}: {f} vs {exact}", k + 1);
    }
}

/// Bar value with Rayleigh's lateral-inertia correction, clamped–free mode k:
/// f = f_bar · (1 − ν² β² r_g² / 2), β = (2k−1)π/(2L), r_g² = R²/2.
fn rayleigh_axial(d_mm: f64, l_mm: f64, k: usize) -> f64 {
    let (r, l) = (0.5e-3 * d_mm, 1e-3 * l_mm);
    let beta = (2 * k - 1) as f64 * std::f64::consts::PI / (2.0 * l);
    let bar = beta * (200e9 / 7850.0f64).sqrt() / TAU;
    bar * (1.0 - 0.29f64.powi(2) * beta * beta * r * r / 4.0)
}

#[test]
fn axial_mode_is_the_corrected_bar_stiffened_by_the_fixed_face() {
    // The fixed end face also holds the Poisson contraction, which a bar lets free; the
    // stiffening falls with the slenderness (about R/L). Slender: within 0.1 %.
    let mut s = SolidInput::plain_rod(10.0, 400.0);
    s.mesh_mm = 2.5;
    s.max_frequency_hz = 7000.0;
    s.max_harmonic = 0;
    let f = solid_modes(&s)
        .unwrap()
        .first(SolidModeKind::Axial)
        .unwrap()
        .frequency_hz;
    let want = rayleigh_axial(10.0, 400.0, 1);
    assert!(rel(f, want) > 0.0 && rel(f, want) < 0.001, "{f} vs {want}");
    // 30 × 290 mm: stiffer by a few tenths of a percent, not more than 0.5 %.
    let mut s = SolidInput::plain_rod(30.0, 290.0);
    s.max_harmonic = 0;
    let f = solid_modes(&s)
        .unwrap()
        .first(SolidModeKind::Axial)
        .unwrap()
        .frequency_hz;
    let want = rayleigh_axial(30.0, 290.0, 1);
    assert!(
        rel(f, want) > 0.0005 && rel(f, want) < 0.005,
        "{f} vs {want}"
    );
}

#[test]
fn reproduces_the_3d_solid_figures_at_a_3_mm_mesh() {
    let r = solid_modes(&SolidInput::plain_rod(30.0, 290.0)).unwrap();
    let bending: Vec<f64> = r
        .of_kind(SolidModeKind::Bending)
        .map(|m| m.frequency_hz)
        .collect();
    for (f, want) in bending.iter().zip([251.4, 1522.0, 4056.8]) {
        assert!(rel(*f, want).abs() < 0.003, "bending {f} vs {want}");
    }
    assert_eq!(bending.len(), 3);
    let t = r.first(SolidModeKind::Torsion).unwrap().frequency_hz;
    assert!(rel(t, 2709.0).abs() < 0.003, "torsion {t}");
    let a = r.first(SolidModeKind::Axial).unwrap().frequency_hz;
    assert!(rel(a, 4362.0).abs() < 0.003, "axial {a}");
    // Nothing else below 5 kHz: no radial or ovalling mode of a 30 mm rod is that low.
    assert_eq!(r.modes.len(), 5);
    for p in &r.problems {
        assert_eq!(p.sturm_count, p.found, "{p:?}");
    }
}

#[test]
fn modes_are_eigenpairs_m_orthonormal_ascending_and_complete() {
    let input = SolidInput::plain_rod(30.0, 290.0);
    let mesh = input.mesh().unwrap();
    let limit = (TAU * 9000.0f64).powi(2);
    for problem in Problem::up_to(1) {
        let sys = assemble(&mesh, &input.elastic(), problem, Supports::MODEL);
        let e = eigen_below(&sys.k, &sys.m, limit, 60).unwrap();
        assert_eq!(e.values.len(), e.sturm_count, "{problem:?}");
        assert!(!e.values.is_empty());
        assert!(e.values.windows(2).all(|w| w[0] < w[1]), "{problem:?}");
        let n = sys.dof();
        let (mut kx, mut mx) = (vec![0.0; n], vec![0.0; n]);
        for (i, (lam, x)) in e.values.iter().zip(&e.vectors).enumerate() {
            sys.k.mul(x, &mut kx);
            sys.m.mul(x, &mut mx);
            let res: f64 = kx.iter().zip(&mx).map(|(k, m)| (k - lam * m).powi(2)).sum();
            let norm: f64 = kx.iter().map(|k| k * k).sum();
            assert!(
                (res / norm).sqrt() < 1e-6,
                "{problem:?} {i}: {}",
                (res / norm).sqrt()
            );
            for (j, y) in e.vectors.iter().enumerate() {
                let dot: f64 = y.iter().zip(&mx).map(|(a, b)| a * b).sum();
                let want = if i == j { 1.0 } else { 0.0 };
                assert!((dot - want).abs() < 1e-9, "{problem:?} {i} {j}: {dot}");
            }
        }
        // The Sturm count at each found eigenvalue ± 0.1 % brackets it exactly.
        for (i, lam) in e.values.iter().enumerate() {
            let below = sys.k.ldlt_shifted(&sys.m, lam * 0.999, "k").unwrap();
            let above = sys.k.ldlt_shifted(&sys.m, lam * 1.001, "k").unwrap();
            assert_eq!(below.negative_pivots(), i, "{problem:?}");
            assert_eq!(above.negative_pivots(), i + 1, "{problem:?}");
        }
    }
    // The public result: ascending, indexed, shapes expand back to eigenvectors.
    let r = solid_modes(&input).unwrap();
    assert!(r
        .modes
        .windows(2)
        .all(|w| w[0].frequency_hz <= w[1].frequency_hz));
    for (i, m) in r.modes.iter().enumerate() {
        assert_eq!(m.index, i + 1);
        assert_eq!(m.shape.len(), r.mesh.nodes.len());
    }
    let orders: Vec<usize> = r.of_kind(SolidModeKind::Bending).map(|m| m.order).collect();
    assert_eq!(orders, vec![1, 2, 3]);
}

#[test]
fn a_stepped_rod_converges_with_the_mesh() {
    let mut s = SolidInput::plain_rod(30.0, 290.0);
    s.segments = vec![Segment::plain(30.0, 120.0), Segment::plain(24.0, 170.0)];
    let pts = solid_convergence(&s, &[12.0, 6.0, 3.0, 1.5]).unwrap();
    for key in 0..3 {
        let f: Vec<f64> = pts
            .iter()
            .map(|p| [p.bending_hz, p.torsion_hz, p.axial_hz][key].unwrap())
            .collect();
        let d: Vec<f64> = f.windows(2).map(|w| (w[1] - w[0]).abs() / w[1]).collect();
        // Each halving of h changes less; the re-entrant corner of the step (a stress
        // singularity) keeps the rate below the smooth h⁴, so the last change is a few
        // 1e-4, not less.
        assert!(d.windows(2).all(|w| w[1] < w[0]), "{key}: {f:?}");
        assert!(d[d.len() - 1] < 1e-3, "{key}: {f:?}");
    }
    assert!(pts.windows(2).all(|w| w[1].dof > w[0].dof));
    // Frequencies fall as the mesh is refined (a displacement model is too stiff).
    for p in pts.windows(2) {
        assert!(p[1].bending_hz < p[0].bending_hz && p[1].axial_hz < p[0].axial_hz);
    }
}

#[test]
fn a_thread_meshes_the_root_and_carries_the_mean_mass() {
    let mut s = SolidInput::plain_rod(30.0, 290.0);
    let thread = Segment {
        diameter_mm: 24.0,
        length_mm: 170.0,
        thread_pitch_mm: Some(3.0),
    };
    s.segments = vec![Segment::plain(30.0, 120.0), thread];
    s.max_harmonic = 1;
    let threaded = solid_modes(&s).unwrap();
    let r_max = threaded
        .mesh
        .nodes
        .iter()
        .filter(|p| p[1] > 0.1201)
        .map(|p| p[0])
        .fold(0.0, f64::max);
    assert!((r_max - 0.5e-3 * thread.stiffness_diameter_mm()).abs() < 1e-12);
    // Lighter than a plain 24 mm shank? No: softer (root section) and heavier than a
    // plain root-diameter shank, so its frequency lies below that shank's.
    s.segments[1] = Segment::plain(thread.stiffness_diameter_mm(), 170.0);
    let root = solid_modes(&s).unwrap();
    let (ft, fr) = (
        threaded.first(SolidModeKind::Bending).unwrap().frequency_hz,
        root.first(SolidModeKind::Bending).unwrap().frequency_hz,
    );
    assert!(ft < fr, "{ft} {fr}");
}

#[test]
fn validation_names_the_field_its_unit_and_range() {
    let mut s = SolidInput::plain_rod(30.0, 290.0);
    s.mesh_mm = 0.1;
    let e = s.validate().unwrap_err();
    assert_eq!(
        e.to_string(),
        "mesh_mm = 0.1 is out of range: it must be in [0.5, 50] mm"
    );
    s.mesh_mm = f64::NAN;
    assert!(solid_modes(&s).is_err());
    let mut s = SolidInput::plain_rod(30.0, 290.0);
    s.segments.push(Segment::plain(0.2, 10.0));
    assert!(s
        .validate()
        .unwrap_err()
        .to_string()
        .starts_with("segments[1].diameter_mm = 0.2 is out of range"));
    let mut s = SolidInput::plain_rod(30.0, 290.0);
    s.segments.clear();
    assert!(matches!(
        s.validate(),
        Err(ModalError::SolidOutOfRange { .. })
    ));
    let mut s = SolidInput::plain_rod(200.0, 3000.0);
    s.mesh_mm = 0.5;
    assert!(matches!(
        s.validate(),
        Err(ModalError::SolidTooLarge { .. })
    ));
    let mut s = SolidInput::plain_rod(30.0, 290.0);
    s.max_frequency_hz = 200_000.0;
    assert!(matches!(
        solid_modes(&s),
        Err(ModalError::SolidHarmonic {
            source: brakevib_physics::numerics::error::EigenError::TooManyModes { .. },
            ..
        })
    ));
}

#[test]
fn higher_harmonics_are_labelled_and_shapes_give_pictures() {
    // A short 30 × 60 mm rod: the first ovalling mode (n = 2) near 71 kHz, n = 3 above.
    let mut s = SolidInput::plain_rod(30.0, 60.0);
    s.mesh_mm = 3.0;
    s.max_frequency_hz = 80_000.0;
    s.max_harmonic = 3;
    let r = solid_modes(&s).unwrap();
    let o = r.first(SolidModeKind::Ovalling).unwrap();
    assert_eq!((o.harmonic, o.order), (2, 1));
    assert!(r.first(SolidModeKind::Circumferential).is_none());
    for p in &r.problems {
        assert_eq!(p.sturm_count, p.found, "{p:?}");
    }
    let b = r.first(SolidModeKind::Bending).unwrap();
    let section = b.deformed_outline(&r.mesh, 0.001);
    assert_eq!(section.len(), r.mesh.outline.len());
    // The fixed face stays put; the free end moves by up to the scale.
    let tip = r
        .mesh
        .outline
        .iter()
        .zip(&section)
        .filter(|(i, _)| (r.mesh.nodes[**i][1] - 0.06).abs() < 1e-12)
        .map(|(i, p)| (p[0] - r.mesh.nodes[*i][0]).abs())
        .fold(0.0, f64::max);
    assert!(tip > 0.5e-3 && tip <= 1.0e-3 + 1e-12, "{tip}");
    // At θ = 90° a bending mode's section moves sideways (u_θ), not radially.
    let node = r.mesh.outline[r.mesh.outline.len() / 2];
    let p = b
        .deformed_point(&r.mesh, node, std::f64::consts::FRAC_PI_2, 0.001)
        .unwrap();
    assert!(p[0].abs() > 0.0);
    assert!(b.deformed_point(&r.mesh, usize::MAX, 0.0, 0.001).is_none());
}
