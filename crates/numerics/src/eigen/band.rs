//! Symmetric banded matrices: storage, products and the Cholesky factor.

use nalgebra::DMatrix;

use crate::error::EigenError;

/// Symmetric banded matrix, lower band stored row by row.
#[derive(Clone, Debug, PartialEq)]
pub struct Band {
    pub(super) n: usize,
    pub(super) b: usize,
    pub(super) data: Vec<f64>,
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
    pub(super) fn idx(&self, i: usize, j: usize) -> usize {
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
    /// a · self.
    pub fn scaled(&self, a: f64) -> Band {
        Band {
            n: self.n,
            b: self.b,
            data: self.data.iter().map(|x| a * x).collect(),
        }
    }
    /// ‖A‖∞, the largest absolute row sum (≥ ‖A‖₂ for a symmetric A).
    pub fn norm_inf(&self) -> f64 {
        let (n, w) = (self.n, self.b + 1);
        let mut sums = vec![0.0; n];
        for i in 0..n {
            let row = &self.data[i * w..(i + 1) * w];
            sums[i] += row[self.b].abs();
            for j in i.saturating_sub(self.b)..i {
                let a = row[j + self.b - i].abs();
                sums[i] += a;
                sums[j] += a;
            }
        }
        sums.into_iter().fold(0.0, f64::max)
    }
    /// Dense copy.
    pub fn to_dense(&self) -> DMatrix<f64> {
        DMatrix::from_fn(self.n, self.n, |i, j| self.get(i, j))
    }
    /// y = A x.
    pub fn mul(&self, x: &[f64], y: &mut [f64]) {
        match self.b {
            1 => self.mul_w(2, x, y),
            2 => self.mul_w(3, x, y),
            3 => self.mul_w(4, x, y),
            4 => self.mul_w(5, x, y),
            5 => self.mul_w(6, x, y),
            b => self.mul_w(b + 1, x, y),
        }
    }

    /// y = A x with w = b + 1 (a constant where inlined, so the row loops unroll).
    #[inline(always)]
    fn mul_w(&self, w: usize, x: &[f64], y: &mut [f64]) {
        let (n, b) = (self.n, w - 1);
        y[..n].iter_mut().for_each(|v| *v = 0.0);
        for i in 0..n {
            // Row i holds a(i, j) for j = i − b … i at offset j + b − i.
            let row = &self.data[i * w..i * w + w];
            let xi = x[i];
            let mut acc = row[b] * xi;
            if i >= b {
                let (xs, ys) = (&x[i - b..i], &mut y[i - b..i]);
                for m in 0..b {
                    acc += row[m] * xs[m];
                    ys[m] += row[m] * xi;
                }
            } else {
                for j in 0..i {
                    let a = row[j + b - i];
                    acc += a * x[j];
                    y[j] += a * xi;
                }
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
