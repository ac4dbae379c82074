use super::*;
use crate::modal::{bending_modes, generalized_eigen, BeamTheory, Boundary, Rod};

fn free_body() -> Supports {
    Supports {
        fixed_end: false,
        axis: AxisCondition::Regular,
    }
}

/// ‖K x‖ / (max |K_ii| · ‖x‖): zero for a strain-free field.
fn relative_force(sys: &SolidSystem, x: &[f64]) -> f64 {
    let mut kx = vec![0.0; x.len()];
    sys.k.mul(x, &mut kx);
    let kmax = (0..sys.dof()).map(|i| sys.k.get(i, i)).fold(0.0, f64::max);
    let nx = x.iter().map(|v| v * v).sum::<f64>().sqrt();
    kx.iter().map(|v| v * v).sum::<f64>().sqrt() / (kmax * nx)
}

fn stepped() -> SolidInput {
    let mut s = SolidInput::plain_rod(30.0, 60.0);
    s.segments = vec![
        Segment::plain(30.0, 25.0),
        Segment {
            diameter_mm: 24.0,
            length_mm: 35.0,
            thread_pitch_mm: Some(3.0),
        },
    ];
    s.mesh_mm = 5.0;
    s
}

#[test]
fn rigid_body_fields_have_no_strain_energy() {
    let input = stepped();
    let mesh = input.mesh().unwrap();
    let el = input.elastic();
    let field = |f: &dyn Fn(f64, f64) -> [f64; 3]| -> Vec<[f64; 3]> {
        mesh.nodes.iter().map(|p| f(p[0], p[1])).collect()
    };
    // n = 0: axial translation and rotation about the axis (u_θ = r).
    let ar = assemble(&mesh, &el, Problem::AxialRadial, free_body());
    let x = ar.restrict(&field(&|_, _| [0.0, 1.0, 0.0]));
    assert!(
        relative_force(&ar, &x) < 1e-12,
        "{}",
        relative_force(&ar, &x)
    );
    let t = assemble(&mesh, &el, Problem::Torsion, free_body());
    let x = t.restrict(&field(&|r, _| [0.0, 0.0, r]));
    assert!(relative_force(&t, &x) < 1e-12);
    // n = 1: lateral translation u_x = 1 (U_r = 1, U_θ = −1) and tilt about y
    // (u_x = z, u_z = −x: U_r = z, U_θ = −z, U_z = −r).
    let b = assemble(&mesh, &el, Problem::Harmonic(1), free_body());
    let x = b.restrict(&field(&|_, _| [1.0, 0.0, -1.0]));
    assert!(relative_force(&b, &x) < 1e-12, "{}", relative_force(&b, &x));
    let x = b.restrict(&field(&|r, z| [z, -r, -z]));
    assert!(relative_force(&b, &x) < 1e-12, "{}", relative_force(&b, &x));
    // A field that does strain the body is not zero (the check can fail).
    let x = b.restrict(&field(&|_, z| [z * z, 0.0, -z * z]));
    assert!(relative_force(&b, &x) > 1e-6);
    // The free body's lowest eigenvalues are these rigid modes: two zeros for n = 1.
    let d = generalized_eigen(&b.k.to_dense(), &b.m.to_dense()).unwrap();
    let scale = d.values[d.values.len() - 1];
    assert!(d.values[0].abs() < 1e-9 * scale && d.values[1].abs() < 1e-9 * scale);
    assert!(d.values[2] > 1e-6 * scale);
}

#[test]
fn consistent_mass_of_axial_translation_is_rho_v() {
    let input = stepped();
    let mesh = input.mesh().unwrap();
    let sys = assemble(&mesh, &input.elastic(), Problem::AxialRadial, free_body());
    let x = sys.restrict(&vec![[0.0, 1.0, 0.0]; mesh.nodes.len()]);
    let mass = sys.m.quadratic(&x);
    // The thread carries the mass of its mean diameter.
    let dm = input.segments[1].mass_diameter_mm() * 1e-3;
    let v = std::f64::consts::PI / 4.0 * (0.03f64.powi(2) * 0.025 + dm * dm * 0.035);
    assert!(
        (mass - 7850.0 * v).abs() < 1e-12 * mass,
        "{mass} {}",
        7850.0 * v
    );
}

#[test]
fn lanczos_and_the_sturm_count_agree_with_the_dense_solver() {
    let mut input = stepped();
    input.mesh_mm = 8.0;
    let mesh = input.mesh().unwrap();
    for problem in Problem::up_to(2) {
        let sys = assemble(&mesh, &input.elastic(), problem, Supports::MODEL);
        let d = generalized_eigen(&sys.k.to_dense(), &sys.m.to_dense()).unwrap();
        let limit = 0.5 * (d.values[4] + d.values[5]);
        let e = eigen_below(&sys.k, &sys.m, limit, 60).unwrap();
        assert_eq!(e.sturm_count, 5, "{problem:?}");
        assert_eq!(e.values.len(), 5, "{problem:?}");
        for i in 0..5 {
            assert!(
                (e.values[i] - d.values[i]).abs() < 1e-8 * d.values[i],
                "{problem:?} {i}: {} {}",
                e.values[i],
                d.values[i]
            );
        }
    }
}

fn beam_f1(d_mm: f64, l_mm: f64) -> f64 {
    let rod = Rod {
        diameter_m: d_mm * 1e-3,
        length_m: l_mm * 1e-3,
        youngs_pa: 200e9,
        density_kg_m3: 7850.0,
        poisson: 0.29,
    };
    bending_modes(&rod, Boundary::ClampedFree, BeamTheory::Timoshenko, 200, 1).unwrap()[0].0
}

fn first_bending(input: &SolidInput, axis: AxisCondition) -> f64 {
    let mesh = input.mesh().unwrap();
    let sys = assemble(
        &mesh,
        &input.elastic(),
        Problem::Harmonic(1),
        Supports {
            fixed_end: true,
            axis,
        },
    );
    let limit = (std::f64::consts::TAU * 20000.0f64).powi(2);
    let e = eigen_below(&sys.k, &sys.m, limit, 60).unwrap();
    e.values
        .first()
        .map_or(f64::INFINITY, |v| v.sqrt() / std::f64::consts::TAU)
}

#[test]
fn wrong_axis_conditions_are_caught() {
    // A 10 × 120 mm rod, coarse enough for the dense solver.
    let mut input = SolidInput::plain_rod(10.0, 120.0);
    input.mesh_mm = 5.0;
    let beam = beam_f1(10.0, 120.0);
    let regular = first_bending(&input, AxisCondition::Regular);
    assert!((regular / beam - 1.0).abs() < 0.01, "{regular} {beam}");
    // Holding the axis (u = 0 on r = 0) stops the axis from moving sideways, and the
    // sign slip U_r = +U_θ makes the axis field ill-formed (u_y = 2U_r sin θ cos θ
    // with 1/r strains): both lock the rod, no bending mode below 20 kHz.
    for wrong in [AxisCondition::Clamped, AxisCondition::OppositeSign] {
        let f = first_bending(&input, wrong);
        assert!(f > 10.0 * beam, "{wrong:?}: {f}");
    }
    // Dropping the condition is nearly harmless: the 1/r terms at the Gauss points next
    // to the axis penalise U_r + U_θ ≠ 0, and the frequency converges to the regular
    // one from below. It is the right condition that makes the element exact there.
    input.mesh_mm = 2.5;
    let regular = first_bending(&input, AxisCondition::Regular);
    let free = first_bending(&input, AxisCondition::Free);
    assert!(
        free <= regular && (free / regular - 1.0).abs() < 1e-4,
        "{free} {regular}"
    );
}
