//! Subspace iteration for the lowest eigenpairs of banded K φ = λ M φ (Bathe, *Finite
//! Element Procedures*, §11.6), with the reduced problems solved densely.

use nalgebra::DMatrix;

use super::{generalized_eigen, Band, Eigen};
use crate::error::EigenError;

/// Which end of the spectrum subspace iteration converges to.
#[derive(Clone, Copy, PartialEq)]
pub(super) enum Reduced {
    /// Lowest λ of K φ = λ M φ (the reduced problem in the same form).
    Lowest,
    /// Largest μ of M φ = μ K φ, returned as ν = −μ ascending.
    Inverse,
}

pub(super) fn subspace_iteration(
    k: &Band,
    m: &Band,
    p: usize,
    q: usize,
    mode: Reduced,
) -> Result<Eigen, EigenError> {
    const MAX_ITER: usize = 200;
    const TOL: f64 = 1e-12;
    const RES_TOL: f64 = 1e-10;
    let n = k.order();
    let kf = k.clone().cholesky("stiffness")?;
    // Start: diag(M) and deterministic pseudo-random vectors.
    let mut x = DMatrix::zeros(n, q);
    let mut seed: u64 = 0x9E37_79B9_7F4A_7C15;
    for i in 0..n {
        x[(i, 0)] = m.get(i, i);
    }
    for j in 1..q {
        for i in 0..n {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            x[(i, j)] = ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5;
        }
    }
    let mut old = vec![0.0; p];
    let mut y = DMatrix::zeros(n, q);
    let mut mx = DMatrix::zeros(n, q);
    let mut last_res = f64::INFINITY;
    for iter in 0..MAX_ITER {
        // Y = M X;  X̄ = K⁻¹ Y  (columns are contiguous in nalgebra's storage).
        for j in 0..q {
            let col = j * n..(j + 1) * n;
            m.mul(
                &x.as_slice()[col.clone()],
                &mut y.as_mut_slice()[col.clone()],
            );
            let xs = &mut x.as_mut_slice()[col.clone()];
            xs.copy_from_slice(&y.as_slice()[col]);
            kf.solve(xs);
        }
        // Rayleigh–Ritz: K_r = X̄ᵀ K X̄ = X̄ᵀ Y,  M_r = X̄ᵀ M X̄. K⁻¹ M pulls every
        // column towards the lowest mode and shrinks column j by about 1/λ_j: with a
        // wide spread of λ (a heavy tip mass on a light rod) the reduced matrix that
        // must be factorised (M_r for the lowest modes, K_r for buckling) can lose its
        // Cholesky factor. So the columns are scaled to unit norm in it (O(q n)), and on
        // the first iteration — where the random start collapses — or if the factor
        // fails, made orthonormal in it by modified Gram–Schmidt, twice (O(q² n)).
        // X̄ → X̄ R⁻¹ keeps the subspace; Y and M X̄ follow (K X̄ = Y).
        for j in 0..q {
            let col = j * n..(j + 1) * n;
            m.mul(&x.as_slice()[col.clone()], &mut mx.as_mut_slice()[col]);
        }
        let mut full = iter == 0;
        let small = loop {
            condition(&mut x, &mut y, &mut mx, mode, n, full);
            let kr = x.transpose() * &y;
            let mr = x.transpose() * &mx;
            let kr = (&kr + kr.transpose()) * 0.5;
            let mr = (&mr + mr.transpose()) * 0.5;
            let reduced = match mode {
                Reduced::Lowest => generalized_eigen(&kr, &mr),
                Reduced::Inverse => generalized_eigen(&(-mr), &kr),
            };
            match reduced {
                Err(EigenError::NotPositiveDefinite { .. }) if !full => full = true,
                // Orthonormal columns that still lose the reduced factor: K⁻¹ has blown
                // them up, so it is the stiffness that is (nearly) singular.
                Err(EigenError::NotPositiveDefinite { .. }) => {
                    return Err(EigenError::NotPositiveDefinite {
                        matrix: "stiffness",
                    })
                }
                other => break other?,
            }
        };
        x = &x * &small.vectors;
        let values_done = iter > 0
            && (0..p).all(|i| (small.values[i] - old[i]).abs() <= TOL * small.values[i].abs());
        old.copy_from_slice(&small.values[..p]);
        // Eigenvalues converge twice as fast as vectors: also wait for small residuals
        // ‖K x − λ M x‖ / ‖K x‖, or until round-off stops them falling (stagnation).
        if values_done {
            let lambdas: Vec<f64> = small.values[..p]
                .iter()
                .map(|&v| match mode {
                    Reduced::Lowest => v,
                    // K x = λ M x with λ = 1/μ = −1/ν.
                    Reduced::Inverse => -1.0 / v.min(-f64::MIN_POSITIVE),
                })
                .collect();
            let res = max_residual(k, m, &x, &lambdas);
            if res <= RES_TOL || res > 0.5 * last_res || iter + 1 == MAX_ITER {
                return Ok(Eigen {
                    values: small.values[..p].to_vec(),
                    vectors: x.columns(0, p).into_owned(),
                });
            }
            last_res = res;
        }
    }
    Err(EigenError::NotConverged {
        iterations: MAX_ITER,
    })
}

/// Scales the columns of X̄ to unit norm in the reduced problem's positive definite
/// matrix (M: `mx` = M X̄ for the lowest modes; K: `y` = K X̄ for buckling), after making
/// them orthonormal in it (modified Gram–Schmidt, two passes) when `full`.
fn condition(
    x: &mut DMatrix<f64>,
    y: &mut DMatrix<f64>,
    mx: &mut DMatrix<f64>,
    mode: Reduced,
    n: usize,
    full: bool,
) {
    let q = x.ncols();
    let weighted = |y: &DMatrix<f64>, mx: &DMatrix<f64>, x: &DMatrix<f64>, i: usize, j: usize| {
        col_dot(x, if mode == Reduced::Lowest { mx } else { y }, i, j, n)
    };
    for j in 0..q {
        if full {
            for _pass in 0..2 {
                for i in 0..j {
                    let r = weighted(y, mx, x, i, j);
                    for buf in [&mut *x, &mut *y, &mut *mx] {
                        let s = buf.as_mut_slice();
                        let (lo, hi) = s.split_at_mut(j * n);
                        let ci = &lo[i * n..(i + 1) * n];
                        hi[..n].iter_mut().zip(ci).for_each(|(v, u)| *v -= r * u);
                    }
                }
            }
        }
        let norm2 = weighted(y, mx, x, j, j);
        if norm2 > 0.0 && norm2.is_finite() {
            let sc = 1.0 / norm2.sqrt();
            for buf in [&mut *x, &mut *y, &mut *mx] {
                buf.as_mut_slice()[j * n..(j + 1) * n]
                    .iter_mut()
                    .for_each(|v| *v *= sc);
            }
        }
    }
}

/// Column i of `a` dotted with column j of `b` (both n rows).
fn col_dot(a: &DMatrix<f64>, b: &DMatrix<f64>, i: usize, j: usize, n: usize) -> f64 {
    a.as_slice()[i * n..(i + 1) * n]
        .iter()
        .zip(&b.as_slice()[j * n..(j + 1) * n])
        .map(|(u, v)| u * v)
        .sum()
}

fn max_residual(k: &Band, m: &Band, x: &DMatrix<f64>, values: &[f64]) -> f64 {
    let n = k.order();
    let (mut kx, mut mx) = (vec![0.0; n], vec![0.0; n]);
    let mut worst = 0.0f64;
    for (j, &lam) in values.iter().enumerate() {
        let col = &x.as_slice()[j * n..(j + 1) * n];
        k.mul(col, &mut kx);
        m.mul(col, &mut mx);
        let (mut r, mut d) = (0.0, 0.0);
        for i in 0..n {
            r += (kx[i] - lam * mx[i]).powi(2);
            d += kx[i] * kx[i];
        }
        worst = worst.max((r / d.max(f64::MIN_POSITIVE)).sqrt());
    }
    worst
}
