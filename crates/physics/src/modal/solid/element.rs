//! The 8-node serendipity ring element for one Fourier harmonic: stiffness and
//! consistent mass by 3 × 3 Gauss quadrature (formulas in the module doc of `solid`).

/// Natural coordinates (ξ along r, η along z) of the element's nodes: corners
/// (−,−) (+,−) (+,+) (−,+), then the mid-sides η = −1, ξ = +1, η = +1, ξ = −1.
pub const NODE_XI_ETA: [[f64; 2]; 8] = [
    [-1.0, -1.0],
    [1.0, -1.0],
    [1.0, 1.0],
    [-1.0, 1.0],
    [0.0, -1.0],
    [1.0, 0.0],
    [0.0, 1.0],
    [-1.0, 0.0],
];

/// Gauss–Legendre, 3 points on [−1, 1]: ±√(3/5), 0 with weights 5/9, 8/9.
const GAUSS3: [(f64, f64); 3] = [
    (-0.774_596_669_241_483_4, 5.0 / 9.0),
    (0.0, 8.0 / 9.0),
    (0.774_596_669_241_483_4, 5.0 / 9.0),
];

/// Shape functions and their ξ, η derivatives at (ξ, η).
pub fn shape(xi: f64, eta: f64) -> ([f64; 8], [f64; 8], [f64; 8]) {
    let mut n = [0.0; 8];
    let mut dxi = [0.0; 8];
    let mut deta = [0.0; 8];
    for (a, &[xa, ea]) in NODE_XI_ETA.iter().enumerate() {
        if xa != 0.0 && ea != 0.0 {
            // Corner: ¼(1+ξξa)(1+ηηa)(ξξa+ηηa−1).
            let (p, q) = (1.0 + xi * xa, 1.0 + eta * ea);
            let s = xi * xa + eta * ea - 1.0;
            n[a] = 0.25 * p * q * s;
            dxi[a] = 0.25 * xa * q * (s + p);
            deta[a] = 0.25 * ea * p * (s + q);
        } else if xa == 0.0 {
            // Mid-side ξa = 0: ½(1−ξ²)(1+ηηa).
            n[a] = 0.5 * (1.0 - xi * xi) * (1.0 + eta * ea);
            dxi[a] = -xi * (1.0 + eta * ea);
            deta[a] = 0.5 * (1.0 - xi * xi) * ea;
        } else {
            // Mid-side ηa = 0: ½(1+ξξa)(1−η²).
            n[a] = 0.5 * (1.0 + xi * xa) * (1.0 - eta * eta);
            dxi[a] = 0.5 * xa * (1.0 - eta * eta);
            deta[a] = -eta * (1.0 + xi * xa);
        }
    }
    (n, dxi, deta)
}

/// A rectangular cell of the mesh: r ∈ [r0, r0 + dr], height dz [m].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cell {
    /// Inner radius [m].
    pub r0_m: f64,
    /// Radial size [m].
    pub dr_m: f64,
    /// Axial size [m].
    pub dz_m: f64,
    /// Density of the cell's material [kg/m³] (scaled for threads).
    pub density_kg_m3: f64,
}

/// Isotropic elasticity: Lamé λ and shear modulus G [Pa].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Elastic {
    /// Lamé's first parameter λ = Eν/((1+ν)(1−2ν)) [Pa].
    pub lambda_pa: f64,
    /// G = E/(2(1+ν)) [Pa].
    pub shear_pa: f64,
}

impl Elastic {
    /// From E [Pa] and ν [-].
    pub fn new(youngs_pa: f64, poisson: f64) -> Self {
        Elastic {
            lambda_pa: youngs_pa * poisson / ((1.0 + poisson) * (1.0 - 2.0 * poisson)),
            shear_pa: youngs_pa / (2.0 * (1.0 + poisson)),
        }
    }
}

/// Circumferential integral of cos² nθ (= of sin² nθ) over a turn: 2π for n = 0, π else.
pub fn theta_weight(n: u32) -> f64 {
    if n == 0 {
        std::f64::consts::TAU
    } else {
        std::f64::consts::PI
    }
}

/// Element stiffness (24 × 24, DOFs 3a + c with c = U_r, U_z, U_θ) and the scalar
/// consistent mass (8 × 8, the same for each component) of `cell` for harmonic `n`.
pub fn matrices(cell: &Cell, mat: &Elastic, n: u32) -> (Box<[[f64; 24]; 24]>, [[f64; 8]; 8]) {
    let mut k = Box::new([[0.0; 24]; 24]);
    let mut m = [[0.0; 8]; 8];
    let nf = n as f64;
    let wt = theta_weight(n);
    let (jr, jz) = (0.5 * cell.dr_m, 0.5 * cell.dz_m);
    let (lam, g) = (mat.lambda_pa, mat.shear_pa);
    for &(xi, wx) in &GAUSS3 {
        for &(eta, we) in &GAUSS3 {
            let (sn, dxi, deta) = shape(xi, eta);
            let r = cell.r0_m + (1.0 + xi) * jr;
            let w = wx * we * jr * jz * r * wt;
            // Strain columns B (ε_r, ε_z, ε_θ, γ_rz, γ_rθ, γ_zθ) of every DOF.
            let mut b = [[0.0; 6]; 24];
            for a in 0..8 {
                let (nn, nr, nz) = (sn[a], dxi[a] / jr, deta[a] / jz);
                let nr_over = nn / r;
                b[3 * a] = [nr, 0.0, nr_over, nz, -nf * nr_over, 0.0];
                b[3 * a + 1] = [0.0, nz, 0.0, nr, 0.0, -nf * nr_over];
                b[3 * a + 2] = [0.0, 0.0, nf * nr_over, 0.0, nr - nr_over, nz];
            }
            // Stress of each column, σ = D ε (isotropic).
            let mut s = [[0.0; 6]; 24];
            for (sc, bc) in s.iter_mut().zip(&b) {
                let tr = lam * (bc[0] + bc[1] + bc[2]);
                *sc = [
                    tr + 2.0 * g * bc[0],
                    tr + 2.0 * g * bc[1],
                    tr + 2.0 * g * bc[2],
                    g * bc[3],
                    g * bc[4],
                    g * bc[5],
                ];
            }
            for i in 0..24 {
                for j in 0..=i {
                    let mut acc = 0.0;
                    for q in 0..6 {
                        acc += b[i][q] * s[j][q];
                    }
                    k[i][j] += w * acc;
                }
            }
            let wm = w * cell.density_kg_m3;
            for (row, na) in m.iter_mut().zip(&sn) {
                for (v, nc) in row.iter_mut().zip(&sn) {
                    *v += wm * na * nc;
                }
            }
        }
    }
    for i in 0..24 {
        for j in 0..i {
            k[j][i] = k[i][j];
        }
    }
    (k, m)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shape_functions_interpolate_and_sum_to_one() {
        for (a, &[xa, ea]) in NODE_XI_ETA.iter().enumerate() {
            let (n, _, _) = shape(xa, ea);
            for (b, v) in n.iter().enumerate() {
                assert!((v - if a == b { 1.0 } else { 0.0 }).abs() < 1e-15);
            }
        }
        let (n, dx, de) = shape(0.31, -0.57);
        assert!((n.iter().sum::<f64>() - 1.0).abs() < 1e-14);
        assert!(dx.iter().sum::<f64>().abs() < 1e-14);
        assert!(de.iter().sum::<f64>().abs() < 1e-14);
        // Derivatives against central differences.
        let hh = 1e-6;
        let (np, _, _) = shape(0.31 + hh, -0.57);
        let (nm, _, _) = shape(0.31 - hh, -0.57);
        let (nu, _, _) = shape(0.31, -0.57 + hh);
        let (nd, _, _) = shape(0.31, -0.57 - hh);
        for a in 0..8 {
            assert!(((np[a] - nm[a]) / (2.0 * hh) - dx[a]).abs() < 1e-8);
            assert!(((nu[a] - nd[a]) / (2.0 * hh) - de[a]).abs() < 1e-8);
        }
    }

    #[test]
    fn element_mass_sums_to_the_ring_mass() {
        let cell = Cell {
            r0_m: 0.004,
            dr_m: 0.003,
            dz_m: 0.002,
            density_kg_m3: 7850.0,
        };
        let (_, m) = matrices(&cell, &Elastic::new(200e9, 0.29), 0);
        let total: f64 = m.iter().flatten().sum();
        let ring = 7850.0 * std::f64::consts::PI * (0.007f64.powi(2) - 0.004f64.powi(2)) * 0.002;
        assert!((total - ring).abs() < 1e-12 * ring, "{total} {ring}");
    }
}
