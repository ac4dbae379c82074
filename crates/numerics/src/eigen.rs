//! The generalised symmetric eigenproblem K φ = λ M φ, model-free: dense Cholesky
//! reduction (nalgebra) for small systems, subspace iteration on banded matrices for
//! large ones.

use nalgebra::DMatrix;

use crate::error::EigenError;

/// Largest system solved densely [DOF]; larger ones use subspace iteration.
pub const DENSE_MAX_DOF: usize = 48;

/// Symmetric banded matrix, lower band stored row by row.
#[derive(Clone, Debug, PartialEq)]
pub struct Band {
    n: usize,
    b: usize,
    data: Vec<f64>,
}

impl Band {
    /// Zero matrix of order `n` with half-bandwidth `b`.
    pub fn zeros(n: usize, b: usize) -> Self {
        Band {
            n,
            b,
            data: vec![0.0; n * (b + 1)],
        }
    }
    /// Order.
    pub fn order(&self) -> usize {
        self.n
    }
    #[inline]
    fn idx(&self, i: usize, j: usize) -> usize {
        i * (self.b + 1) + (j + self.b - i)
    }
    /// Entry (i, j), zero outside the band.
    pub fn get(&self, i: usize, j: usize) -> f64 {
        let (i, j) = if i >= j { (i, j) } else { (j, i) };
        if i - j > self.b {
            0.0
        } else {
            self.data[self.idx(i, j)]
        }
    }
    /// Adds `v` to (i, j) and (j, i); |i − j| must be within the band.
    pub fn add(&mut self, i: usize, j: usize, v: f64) {
        let (i, j) = if i >= j { (i, j) } else { (j, i) };
        debug_assert!(i - j <= self.b);
        let k = self.idx(i, j);
        self.data[k] += v;
    }
    /// self += a · other (same order and band).
    pub fn add_scaled(&mut self, other: &Band, a: f64) {
        debug_assert!(self.n == other.n && self.b == other.b);
        for (x, y) in self.data.iter_mut().zip(&other.data) {
            *x += a * y;
        }
    }
    /// Dense copy.
    pub fn to_dense(&self) -> DMatrix<f64> {
        DMatrix::from_fn(self.n, self.n, |i, j| self.get(i, j))
    }
    /// y = A x.
    pub fn mul(&self, x: &[f64], y: &mut [f64]) {
        let (n, b) = (self.n, self.b);
        y[..n].iter_mut().for_each(|v| *v = 0.0);
        for i in 0..n {
            let row = &self.data[i * (b + 1)..(i + 1) * (b + 1)];
            let lo = i.saturating_sub(b);
            // Row i holds a(i, j) for j = i − b … i at offset j + b − i.
            let mut acc = row[b] * x[i];
            for j in lo..i {
                let a = row[j + b - i];
                acc += a * x[j];
                y[j] += a * x[i];
            }
            y[i] += acc;
        }
    }
    /// In-place Cholesky A = L Lᵀ (L in the band); error if not positive definite.
    pub fn cholesky(mut self, matrix: &'static str) -> Result<BandCholesky, EigenError> {
        let (n, b) = (self.n, self.b);
        for i in 0..n {
            let lo = i.saturating_sub(b);
            for j in lo..=i {
                let mut s = self.data[self.idx(i, j)];
                for k in lo.max(j.saturating_sub(b))..j {
                    s -= self.data[self.idx(i, k)] * self.data[self.idx(j, k)];
                }
                if i == j {
                    if !(s > 0.0) || !s.is_finite() {
                        return Err(EigenError::NotPositiveDefinite { matrix });
                    }
                    let k = self.idx(i, i);
                    self.data[k] = s.sqrt();
                } else {
                    let k = self.idx(i, j);
                    self.data[k] = s / self.data[self.idx(j, j)];
                }
            }
        }
        Ok(BandCholesky { l: self })
    }
}

/// Banded Cholesky factor.
#[derive(Clone, Debug)]
pub struct BandCholesky {
    l: Band,
}

impl BandCholesky {
    /// Solves A x = rhs in place.
    pub fn solve(&self, x: &mut [f64]) {
        let (n, b) = (self.l.n, self.l.b);
        for i in 0..n {
            let mut s = x[i];
            for (k, xk) in x.iter().enumerate().take(i).skip(i.saturating_sub(b)) {
                s -= self.l.data[self.l.idx(i, k)] * xk;
            }
            x[i] = s / self.l.data[self.l.idx(i, i)];
        }
        for i in (0..n).rev() {
            let mut s = x[i];
            for (k, xk) in x
                .iter()
                .enumerate()
                .take((i + b).min(n - 1) + 1)
                .skip(i + 1)
            {
                s -= self.l.data[self.l.idx(k, i)] * xk;
            }
            x[i] = s / self.l.data[self.l.idx(i, i)];
        }
    }
}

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

/// The `count` lowest eigenpairs of banded K, M (dense or subspace iteration).
pub fn lowest_modes(k: &Band, m: &Band, count: usize) -> Result<Eigen, EigenError> {
    let n = k.order();
    let count = count.min(n);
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
/// Solved as the largest μ = 1/P of K_G φ = μ K φ, which needs only K factorised:
/// densely for small systems, else by subspace iteration X̄ = K⁻¹ K_G X with the
/// reduced problem −(X̄ᵀK_G X̄) z = ν (X̄ᵀK X̄) z (ν = −μ ascending). A mode with μ ≤ 0
/// (no buckling in it) is +∞.
pub fn buckling_loads(k: &Band, kg: &Band, count: usize) -> Result<Vec<f64>, EigenError> {
    let n = k.order();
    let count = count.min(n);
    let q = (2 * count).max(count + 8).min(n);
    let to_p = |nu: f64| if nu < 0.0 { -1.0 / nu } else { f64::INFINITY };
    let e = if n <= DENSE_MAX_DOF || q == n {
        generalized_eigen(&(-kg.to_dense()), &k.to_dense())?
    } else {
        subspace_iteration(k, kg, count, q, Reduced::Inverse)?
    };
    Ok(e.values.iter().take(count).map(|&nu| to_p(nu)).collect())
}

/// Which end of the spectrum subspace iteration converges to.
#[derive(Clone, Copy, PartialEq)]
enum Reduced {
    /// Lowest λ of K φ = λ M φ (the reduced problem in the same form).
    Lowest,
    /// Largest μ of M φ = μ K φ, returned as ν = −μ ascending.
    Inverse,
}

fn subspace_iteration(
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
