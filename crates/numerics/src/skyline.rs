//! Symmetric profile (skyline) matrices, their LDLᵀ factorisation with the Sturm count,
//! and the shift-invert Lanczos method for the lowest eigenpairs of K φ = λ M φ.
//!
//! ```text
//! K − σ M = L D Lᵀ            (no pivoting; L unit lower, D diagonal)
//! #{λ < σ} = #{dᵢ < 0}        (Sylvester's law of inertia: the Sturm sequence count)
//! ```
//! Row i stores the columns first(i) … i; the mesh numbers its nodes layer by layer,
//! so every row is short and the fill-in of L stays inside the profile.

use nalgebra::DMatrix;

use crate::error::EigenError;

/// Σ aᵢ bᵢ over the shorter slice, in four interleaved partial sums: independent
/// chains the compiler can keep in SIMD lanes (one running sum cannot be reordered).
#[inline]
pub fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut acc = [0.0f64; 4];
    let (ac, bc) = (a.chunks_exact(4), b.chunks_exact(4));
    let tail: f64 = ac
        .remainder()
        .iter()
        .zip(bc.remainder())
        .map(|(x, y)| x * y)
        .sum();
    for (x, y) in ac.zip(bc) {
        for l in 0..4 {
            acc[l] += x[l] * y[l];
        }
    }
    (acc[0] + acc[2]) + (acc[1] + acc[3]) + tail
}

/// Symmetric matrix in profile (skyline) storage: row i holds columns `first[i]..=i`.
#[derive(Clone, Debug, PartialEq)]
pub struct Skyline {
    first: Vec<usize>,
    start: Vec<usize>,
    data: Vec<f64>,
}

impl Skyline {
    /// Zero matrix whose row i starts at column `first[i]` (≤ i).
    pub fn zeros(first: Vec<usize>) -> Self {
        let mut start = Vec::with_capacity(first.len() + 1);
        let mut s = 0;
        for (i, &f) in first.iter().enumerate() {
            start.push(s);
            s += i + 1 - f.min(i);
        }
        start.push(s);
        let first = first.iter().enumerate().map(|(i, &f)| f.min(i)).collect();
        Skyline {
            first,
            start,
            data: vec![0.0; s],
        }
    }
    /// Order n.
    pub fn order(&self) -> usize {
        self.first.len()
    }
    /// Stored entries (the profile), the memory measure of the solve.
    pub fn stored(&self) -> usize {
        self.data.len()
    }
    /// Largest i − first(i), the half-bandwidth.
    pub fn half_bandwidth(&self) -> usize {
        self.first
            .iter()
            .enumerate()
            .map(|(i, &f)| i - f)
            .max()
            .unwrap_or(0)
    }
    fn row(&self, i: usize) -> &[f64] {
        &self.data[self.start[i]..self.start[i + 1]]
    }
    /// Entry (i, j), zero outside the profile.
    pub fn get(&self, i: usize, j: usize) -> f64 {
        let (i, j) = if i >= j { (i, j) } else { (j, i) };
        if j < self.first[i] {
            0.0
        } else {
            self.data[self.start[i] + j - self.first[i]]
        }
    }
    /// Adds `v` to (i, j) and (j, i); (i, j) must lie in the profile.
    pub fn add(&mut self, i: usize, j: usize, v: f64) {
        let (i, j) = if i >= j { (i, j) } else { (j, i) };
        debug_assert!(j >= self.first[i]);
        let k = self.start[i] + j - self.first[i];
        self.data[k] += v;
    }
    /// Dense copy (tests, small systems).
    pub fn to_dense(&self) -> DMatrix<f64> {
        DMatrix::from_fn(self.order(), self.order(), |i, j| self.get(i, j))
    }
    /// y = A x.
    pub fn mul(&self, x: &[f64], y: &mut [f64]) {
        let n = self.order();
        y[..n].iter_mut().for_each(|v| *v = 0.0);
        for i in 0..n {
            let f = self.first[i];
            let row = self.row(i);
            let (off, diag) = row.split_at(row.len() - 1);
            let xi = x[i];
            let acc = diag[0] * xi + dot(off, &x[f..i]);
            for (a, yj) in off.iter().zip(&mut y[f..i]) {
                *yj += a * xi;
            }
            y[i] += acc;
        }
    }
    /// xᵀ A x.
    pub fn quadratic(&self, x: &[f64]) -> f64 {
        let mut y = vec![0.0; self.order()];
        self.mul(x, &mut y);
        dot(x, &y)
    }
    /// LDLᵀ factorisation of `self − sigma · m` (`m` with the same profile).
    ///
    /// Crout's row form: gᵢⱼ = aᵢⱼ − Σₖ gᵢₖ lⱼₖ, lᵢⱼ = gᵢⱼ / dⱼ, dᵢ = aᵢᵢ − Σₖ gᵢₖ lᵢₖ,
    /// with the sums over the common profile of rows i and j. Returns an error naming
    /// `matrix` if a pivot is zero or not finite.
    pub fn ldlt_shifted(
        &self,
        m: &Skyline,
        sigma: f64,
        matrix: &'static str,
    ) -> Result<Ldlt, EigenError> {
        debug_assert_eq!(self.first, m.first);
        let n = self.order();
        let mut data: Vec<f64> = if sigma == 0.0 {
            self.data.clone()
        } else {
            self.data
                .iter()
                .zip(&m.data)
                .map(|(k, m)| k - sigma * m)
                .collect()
        };
        let mut d = vec![0.0; n];
        let mut negative = 0;
        for i in 0..n {
            let fi = self.first[i];
            let (before, rest) = data.split_at_mut(self.start[i]);
            let row_i = &mut rest[..self.start[i + 1] - self.start[i]];
            for j in fi..i {
                let fj = self.first[j];
                let lo = fi.max(fj);
                let row_j = &before[self.start[j]..self.start[j + 1]];
                let s = dot(&row_i[lo - fi..j - fi], &row_j[lo - fj..j - fj]);
                row_i[j - fi] -= s;
            }
            let mut di = row_i[i - fi];
            for (g, dk) in row_i[..i - fi].iter_mut().zip(&d[fi..i]) {
                let l = *g / dk;
                di -= *g * l;
                *g = l;
            }
            if di == 0.0 || !di.is_finite() {
                return Err(EigenError::NotPositiveDefinite { matrix });
            }
            if di < 0.0 {
                negative += 1;
            }
            row_i[i - fi] = 1.0;
            d[i] = di;
        }
        Ok(Ldlt {
            l: Skyline {
                first: self.first.clone(),
                start: self.start.clone(),
                data,
            },
            d,
            negative,
        })
    }
}

/// L D Lᵀ factor of a profile matrix.
#[derive(Clone, Debug)]
pub struct Ldlt {
    l: Skyline,
    d: Vec<f64>,
    negative: usize,
}

impl Ldlt {
    /// Number of negative pivots: for K − σM, the eigenvalues below σ (Sturm count).
    pub fn negative_pivots(&self) -> usize {
        self.negative
    }
    /// Solves (L D Lᵀ) x = rhs in place.
    pub fn solve(&self, x: &mut [f64]) {
        let n = self.l.order();
        for i in 0..n {
            let f = self.l.first[i];
            let row = self.l.row(i);
            let s = dot(&row[..i - f], &x[f..i]);
            x[i] -= s;
        }
        for (xi, di) in x.iter_mut().zip(&self.d) {
            *xi /= di;
        }
        for i in (0..n).rev() {
            let f = self.l.first[i];
            let row = self.l.row(i);
            let xi = x[i];
            let (head, _) = x.split_at_mut(i);
            for (xk, a) in head[f..].iter_mut().zip(&row[..i - f]) {
                *xk -= a * xi;
            }
        }
    }
}

/// Eigenpairs below a limit, with the proof that none is missing.
#[derive(Clone, Debug)]
pub struct LimitedEigen {
    /// λ = ω² [rad²/s²], ascending.
    pub values: Vec<f64>,
    /// φ, M-orthonormal, one per value.
    pub vectors: Vec<Vec<f64>>,
    /// Eigenvalues below the limit by the Sturm count of K − λ_max M.
    pub sturm_count: usize,
    /// Lanczos steps taken.
    pub steps: usize,
}

/// Relative accuracy of a converged Ritz value θ = 1/λ of K⁻¹M: β|s| ≤ tol·|θ|.
const RITZ_TOL: f64 = 1e-10;

/// All eigenpairs of K φ = λ M φ with λ < `limit`, K positive definite.
///
/// First the Sturm count s of K − limit·M (one LDLᵀ): s = 0 ends it. Then
/// shift-invert Lanczos (Ericsson & Ruhe) on K⁻¹M in the M-inner product, with full
/// reorthogonalisation (classical Gram–Schmidt applied twice), until the Ritz values
/// below `limit` are converged (Ritz bound β|sⱼ| ≤ 1e-10 θ) and as many as s. Each
/// converged Ritz value lies within its bound of an eigenvalue, and they are distinct,
/// so s of them are all there are: none is missing. More converged values than s
/// (a ghost) or fewer within the step budget are [`EigenError::SturmMismatch`]; more
/// than `max_modes` is [`EigenError::TooManyModes`].
pub fn eigen_below(
    k: &Skyline,
    m: &Skyline,
    limit: f64,
    max_modes: usize,
) -> Result<LimitedEigen, EigenError> {
    let n = k.order();
    // A shift exactly on an eigenvalue gives a zero pivot: move it by a hair.
    let sturm = match k.ldlt_shifted(m, limit, "shifted stiffness K − σM") {
        Ok(f) => f,
        Err(_) => k.ldlt_shifted(m, limit * (1.0 - 1e-9), "shifted stiffness K − σM")?,
    }
    .negative_pivots();
    if sturm > max_modes {
        return Err(EigenError::TooManyModes {
            count: sturm,
            limit: max_modes,
        });
    }
    if sturm == 0 {
        return Ok(LimitedEigen {
            values: vec![],
            vectors: vec![],
            sturm_count: 0,
            steps: 0,
        });
    }
    let kf = k.ldlt_shifted(m, 0.0, "stiffness")?;
    if kf.negative_pivots() > 0 {
        return Err(EigenError::NotPositiveDefinite {
            matrix: "stiffness",
        });
    }
    let max_steps = n.min(4 * sturm + 80);
    let mut q: Vec<Vec<f64>> = Vec::new(); // Lanczos vectors, M-orthonormal
    let mut p: Vec<Vec<f64>> = Vec::new(); // M q
    let mut alpha: Vec<f64> = Vec::new(); // T's diagonal
    let mut beta: Vec<f64> = Vec::new(); // beta[j] couples q_j and q_{j+1}
    let mut seed: u64 = 0x2545_F491_4F6C_DD1D;
    let mut random = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
    };
    // A start vector K⁻¹ M r for a deterministic pseudo-random r (damps high modes).
    let mut start = |kf: &Ldlt| {
        let r: Vec<f64> = (0..n).map(|_| random()).collect();
        let mut w = vec![0.0; n];
        m.mul(&r, &mut w);
        kf.solve(&mut w);
        w
    };
    let mut w = start(&kf);
    let mut mw = vec![0.0; n];
    let theta_limit = 1.0 / limit;
    let converged = |r: &(f64, f64, usize)| r.1 <= RITZ_TOL * r.0.abs();
    let mut restarts = 0;
    let mut decoupled = false; // the next vector starts a new Krylov block
    while q.len() < max_steps {
        // Orthogonalise the new direction against the basis (twice); its M-norm is
        // the β that couples it to the last Lanczos vector.
        for _ in 0..2 {
            for (qi, pi) in q.iter().zip(&p) {
                let c = dot(pi, &w);
                w.iter_mut().zip(qi).for_each(|(wv, qv)| *wv -= c * qv);
            }
        }
        m.mul(&w, &mut mw);
        let norm = dot(&w, &mw).max(0.0).sqrt();
        let dim = q.len();
        let scale = alpha.first().map_or(0.0, |a| a.abs());
        let invariant = dim > 0 && !(norm > 1e-12 * scale);
        if dim >= sturm {
            let ritz = ritz(&alpha, &beta, if invariant { 0.0 } else { norm });
            let below = ritz.iter().filter(|r| r.0 > theta_limit).count();
            let all_below = ritz.iter().filter(|r| r.0 > theta_limit).all(converged);
            if all_below && below >= sturm {
                if below > sturm {
                    return Err(EigenError::SturmMismatch {
                        found: below,
                        sturm_count: sturm,
                    });
                }
                return Ok(finish(&q, &alpha, &beta, theta_limit, sturm));
            }
        }
        if invariant {
            // The Krylov space is invariant: continue from a fresh direction.
            restarts += 1;
            if restarts > 8 {
                break;
            }
            decoupled = true;
            w = start(&kf);
            continue;
        }
        if dim > 0 {
            beta.push(if decoupled { 0.0 } else { norm });
        }
        decoupled = false;
        w.iter_mut().for_each(|v| *v /= norm);
        mw.iter_mut().for_each(|v| *v /= norm);
        // Next direction: K⁻¹ M q_j − α_j q_j − β_{j−1} q_{j−1}, α_j = (M q_j)ᵀ K⁻¹ M q_j.
        let mut next = mw.clone();
        kf.solve(&mut next);
        let a = dot(&mw, &next);
        next.iter_mut().zip(&w).for_each(|(v, qv)| *v -= a * qv);
        if let (Some(b), Some(qp)) = (beta.last(), q.last()) {
            next.iter_mut().zip(qp).for_each(|(v, qv)| *v -= b * qv);
        }
        alpha.push(a);
        q.push(std::mem::replace(&mut w, next));
        p.push(mw.clone());
    }
    let found = if alpha.is_empty() {
        0
    } else {
        ritz(&alpha, &beta, f64::INFINITY)
            .iter()
            .filter(|r| r.0 > theta_limit)
            .count()
    };
    Err(EigenError::SturmMismatch {
        found,
        sturm_count: sturm,
    })
}

/// Ritz values of the tridiagonal T (θ, error bound β_last·|s_last|, column), descending θ.
fn ritz(alpha: &[f64], beta: &[f64], last_beta: f64) -> Vec<(f64, f64, usize)> {
    let (vals, vecs) = tridiagonal_eigen(alpha, beta);
    let dim = alpha.len();
    let mut out: Vec<(f64, f64, usize)> = (0..dim)
        .map(|c| (vals[c], (last_beta * vecs[(dim - 1, c)]).abs(), c))
        .collect();
    out.sort_by(|a, b| b.0.total_cmp(&a.0));
    out
}

fn tridiagonal_eigen(alpha: &[f64], beta: &[f64]) -> (Vec<f64>, DMatrix<f64>) {
    let dim = alpha.len();
    let t = DMatrix::from_fn(dim, dim, |i, j| {
        if i == j {
            alpha[i]
        } else if i == j + 1 {
            beta[j]
        } else if j == i + 1 {
            beta[i]
        } else {
            0.0
        }
    });
    let e = t.symmetric_eigen();
    (e.eigenvalues.iter().copied().collect(), e.eigenvectors)
}

fn finish(
    q: &[Vec<f64>],
    alpha: &[f64],
    beta: &[f64],
    theta_limit: f64,
    sturm: usize,
) -> LimitedEigen {
    let (_, vecs) = tridiagonal_eigen(alpha, beta);
    let ritz = ritz(alpha, beta, 0.0);
    let n = q.first().map_or(0, Vec::len);
    let mut values = Vec::new();
    let mut vectors = Vec::new();
    for &(theta, _, c) in ritz.iter().filter(|r| r.0 > theta_limit) {
        let mut phi = vec![0.0; n];
        for (j, qj) in q.iter().enumerate() {
            let s = vecs[(j, c)];
            phi.iter_mut().zip(qj).for_each(|(v, x)| *v += s * x);
        }
        values.push(1.0 / theta);
        vectors.push(phi);
    }
    LimitedEigen {
        values,
        vectors,
        sturm_count: sturm,
        steps: q.len(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tridiag(n: usize, first_off: usize) -> (Skyline, Skyline) {
        // A 1-D chain with a wider profile than needed (zeros inside the profile).
        let first: Vec<usize> = (0..n).map(|i| i.saturating_sub(first_off)).collect();
        let mut k = Skyline::zeros(first.clone());
        let mut m = Skyline::zeros(first);
        for i in 0..n {
            k.add(i, i, 2.0 + 0.01 * i as f64);
            m.add(i, i, 1.0 + 0.1 * (i as f64).sin().abs());
            if i > 0 {
                k.add(i, i - 1, -1.0);
                m.add(i, i - 1, 0.05);
            }
        }
        (k, m)
    }

    #[test]
    fn four_lane_dot_product_is_the_dot_product() {
        for n in 0..11 {
            let a: Vec<f64> = (0..n).map(|i| 1.0 + i as f64).collect();
            let b: Vec<f64> = (0..n + 2).map(|i| 0.5 - i as f64).collect();
            let want: f64 = (0..n).map(|i| a[i] * b[i]).sum();
            assert_eq!(dot(&a, &b), want, "{n}");
        }
    }

    #[test]
    fn ldlt_solves_like_dense_and_counts_negative_pivots() {
        let (k, m) = tridiag(30, 3);
        let f = k.ldlt_shifted(&m, 0.0, "k").unwrap();
        let rhs: Vec<f64> = (0..30).map(|i| (i as f64 * 0.7).cos()).collect();
        let mut x = rhs.clone();
        f.solve(&mut x);
        let mut back = vec![0.0; 30];
        k.mul(&x, &mut back);
        for i in 0..30 {
            assert!((back[i] - rhs[i]).abs() < 1e-12, "{i}");
        }
        let dense = crate::eigen::generalized_eigen(&k.to_dense(), &m.to_dense()).unwrap();
        for (c, sigma) in [
            (0usize, 0.5 * dense.values[0]),
            (7, 0.5 * (dense.values[6] + dense.values[7])),
        ] {
            let s = k.ldlt_shifted(&m, sigma, "k − σm").unwrap();
            assert_eq!(s.negative_pivots(), c);
        }
    }

    #[test]
    fn lanczos_finds_every_pair_below_the_limit() {
        let (k, m) = tridiag(80, 2);
        let dense = crate::eigen::generalized_eigen(&k.to_dense(), &m.to_dense()).unwrap();
        let limit = 0.5 * (dense.values[9] + dense.values[10]);
        let e = eigen_below(&k, &m, limit, 50).unwrap();
        assert_eq!(e.sturm_count, 10);
        assert_eq!(e.values.len(), 10);
        for (i, v) in e.values.iter().enumerate() {
            assert!((v - dense.values[i]).abs() < 1e-9 * dense.values[i], "{i}");
        }
        for a in 0..10 {
            for b in 0..10 {
                let mut mb = vec![0.0; 80];
                m.mul(&e.vectors[b], &mut mb);
                let dot: f64 = e.vectors[a].iter().zip(&mb).map(|(x, y)| x * y).sum();
                let want = if a == b { 1.0 } else { 0.0 };
                assert!((dot - want).abs() < 1e-9, "{a} {b} {dot}");
            }
        }
    }
}
