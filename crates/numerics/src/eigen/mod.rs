//! The generalised symmetric eigenproblem K φ = λ M φ, model-free. For banded K, M the
//! lowest pairs come from Sturm-sequence bisection and Rayleigh-quotient iteration
//! (`sturm`, O(n b²) per probe), which checks its own answer; where it cannot vouch for
//! one (a cluster it cannot split, a mass that is not positive definite) the dense
//! Cholesky reduction (nalgebra) solves small systems and subspace iteration large ones.

use nalgebra::DMatrix;

mod band;
mod ldl;
mod sturm;
mod subspace;

pub use band::{Band, BandCholesky};
use subspace::{subspace_iteration, Reduced};

use crate::error::EigenError;

/// Largest system the fallback solves densely [DOF]; larger ones use subspace iteration.
pub const DENSE_MAX_DOF: usize = 48;

/// Eigenpairs of K φ = λ M φ, λ ascending, φ M-orthonormal (columns).
#[derive(Clone, Debug)]
pub struct Eigen {
    /// λ = ω² [rad²/s²], ascending.
    pub values: Vec<f64>,
    /// φ, one column per value.
    pub vectors: DMatrix<f64>,
}

/// Dense generalised eigenproblem by Cholesky reduction; all pairs, ascending.
pub fn generalized_eigen(k: &DMatrix<f64>, m: &DMatrix<f64>) -> Result<Eigen, EigenError> {
    let chol = m
        .clone()
        .cholesky()
        .ok_or(EigenError::NotPositiveDefinite { matrix: "mass" })?;
    let l = chol.l();
    // A = L⁻¹ K L⁻ᵀ, symmetrised against round-off.
    let linv_k = l
        .solve_lower_triangular(k)
        .ok_or(EigenError::NotPositiveDefinite { matrix: "mass" })?;
    let a_t = l
        .solve_lower_triangular(&linv_k.transpose())
        .ok_or(EigenError::NotPositiveDefinite { matrix: "mass" })?;
    let a = (&a_t + a_t.transpose()) * 0.5;
    let eig = a.symmetric_eigen();
    let mut order: Vec<usize> = (0..eig.eigenvalues.len()).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let n = k.nrows();
    let mut vectors = DMatrix::zeros(n, order.len());
    let lt = l.transpose();
    for (c, &i) in order.iter().enumerate() {
        let z = eig.eigenvectors.column(i).into_owned();
        let phi = lt
            .solve_upper_triangular(&z)
            .ok_or(EigenError::NotPositiveDefinite { matrix: "mass" })?;
        vectors.set_column(c, &phi);
    }
    Ok(Eigen {
        values: order.iter().map(|&i| eig.eigenvalues[i]).collect(),
        vectors,
    })
}

/// The `count` lowest eigenpairs of banded K, M: Sturm bisection and Rayleigh-quotient
/// iteration, else dense or subspace iteration (module doc).
pub fn lowest_modes(k: &Band, m: &Band, count: usize) -> Result<Eigen, EigenError> {
    let n = k.order();
    let count = count.min(n);
    if let Some(e) = sturm::lowest_pairs(k, m, count) {
        return Ok(e);
    }
    let q = (2 * count).max(count + 8).min(n);
    if n <= DENSE_MAX_DOF || q == n {
        let mut e = generalized_eigen(&k.to_dense(), &m.to_dense())?;
        e.values.truncate(count);
        e.vectors = e.vectors.columns(0, count).into_owned();
        return Ok(e);
    }
    subspace_iteration(k, m, count, q, Reduced::Lowest)
}

/// The `count` lowest positive buckling loads P of K φ = P K_G φ [units of K / K_G],
/// ascending, for K positive definite and K_G (per unit load) positive semi-definite.
///
/// Solved as the largest μ = 1/P of K_G φ = μ K φ, which needs only K factorised: as
/// the lowest ν = −μ of −K_G φ = ν K φ by Sturm bisection, else densely for small
/// systems, else by subspace iteration X̄ = K⁻¹ K_G X with the
/// reduced problem −(X̄ᵀK_G X̄) z = ν (X̄ᵀK X̄) z (ν = −μ ascending). A mode with μ ≤ 0
/// (no buckling in it) is +∞.
pub fn buckling_loads(k: &Band, kg: &Band, count: usize) -> Result<Vec<f64>, EigenError> {
    let n = k.order();
    let count = count.min(n);
    let q = (2 * count).max(count + 8).min(n);
    let to_p = |nu: f64| if nu < 0.0 { -1.0 / nu } else { f64::INFINITY };
    if let Some(e) = sturm::lowest_pairs(&kg.scaled(-1.0), k, count) {
        return Ok(e.values.iter().map(|&nu| to_p(nu)).collect());
    }
    let e = if n <= DENSE_MAX_DOF || q == n {
        generalized_eigen(&(-kg.to_dense()), &k.to_dense())?
    } else {
        subspace_iteration(k, kg, count, q, Reduced::Inverse)?
    };
    Ok(e.values.iter().take(count).map(|&nu| to_p(nu)).collect())
}

#[cfg(test)]
mod tests;
