//! L D Lᵀ of a shifted banded pencil A − σB without pivoting: the Sturm count (the
//! negative pivots) and solves with the factor.
//!
//! The factor is stored with `b` zero rows in front (and pivots 1 there), so that every
//! row runs the same fixed-length loops; the loops are instantiated for the common
//! half-bandwidths 1 … 5 (each constant folded in by inlining), which removes the index
//! checks and lets them unroll.

use super::Band;

/// The factor and its buffers.
pub(super) struct Ldl {
    n: usize,
    b: usize,
    /// Unit lower factor, (b + n) rows of b + 1 (the diagonal slot unused).
    l: Vec<f64>,
    /// Pivots, b ones then the n pivots.
    d: Vec<f64>,
    /// A work vector of b + n.
    x: Vec<f64>,
}

impl Ldl {
    pub(super) fn new(n: usize, b: usize) -> Self {
        let mut d = vec![1.0; n + b];
        d[b..].iter_mut().for_each(|v| *v = 0.0);
        Ldl {
            n,
            b,
            l: vec![0.0; (n + b) * (b + 1)],
            d,
            x: vec![0.0; n + b],
        }
    }

    /// Factors A − σB and returns the number of negative pivots. A pivot smaller than
    /// ε(|a_ii| + |σ b_ii|) is replaced by minus that size (LAPACK's `pivmin`).
    pub(super) fn factor(&mut self, a: &Band, bm: &Band, sigma: f64) -> usize {
        match self.b {
            1 => self.factor_w(2, a, bm, sigma),
            2 => self.factor_w(3, a, bm, sigma),
            3 => self.factor_w(4, a, bm, sigma),
            4 => self.factor_w(5, a, bm, sigma),
            5 => self.factor_w(6, a, bm, sigma),
            b => self.factor_w(b + 1, a, bm, sigma),
        }
    }

    #[inline(always)]
    fn factor_w(&mut self, w: usize, a: &Band, bm: &Band, sigma: f64) -> usize {
        let b = w - 1;
        let mut negative = 0;
        let mut t = [0.0f64; 8];
        let mut t_any = vec![0.0; if w > t.len() { w } else { 0 }];
        let t: &mut [f64] = if w > t.len() { &mut t_any } else { &mut t[..w] };
        for i in 0..self.n {
            let p = i + b;
            let arow = &a.data[i * w..i * w + w];
            let brow = &bm.data[i * w..i * w + w];
            let (done, rest) = self.l.split_at_mut(p * w);
            let lrow = &mut rest[..w];
            for off in 0..b {
                // Column j = i + off − b, in padded row p + off − b.
                let jp = p + off - b;
                let ljrow = &done[jp * w..jp * w + w];
                let mut s = arow[off] - sigma * brow[off];
                for m in 0..off {
                    s -= t[m] * ljrow[b - off + m];
                }
                t[off] = s;
                lrow[off] = s / self.d[jp];
            }
            let mut di = arow[b] - sigma * brow[b];
            for m in 0..b {
                di -= t[m] * lrow[m];
            }
            let pivmin = f64::EPSILON * (arow[b].abs() + (sigma * brow[b]).abs());
            if di.abs() <= pivmin {
                di = -pivmin.max(f64::MIN_POSITIVE);
            }
            if di < 0.0 {
                negative += 1;
            }
            self.d[p] = di;
        }
        negative
    }

    /// Solves (A − σB) x = rhs in place with the last factorisation.
    pub(super) fn solve(&mut self, x: &mut [f64]) {
        match self.b {
            1 => self.solve_w(2, x),
            2 => self.solve_w(3, x),
            3 => self.solve_w(4, x),
            4 => self.solve_w(5, x),
            5 => self.solve_w(6, x),
            b => self.solve_w(b + 1, x),
        }
    }

    #[inline(always)]
    fn solve_w(&mut self, w: usize, rhs: &mut [f64]) {
        let (n, b) = (self.n, w - 1);
        let x = &mut self.x;
        x[..b].iter_mut().for_each(|v| *v = 0.0);
        x[b..b + n].copy_from_slice(&rhs[..n]);
        for p in b..b + n {
            let lrow = &self.l[p * w..p * w + w];
            let mut s = x[p];
            for m in 0..b {
                s -= lrow[m] * x[p - b + m];
            }
            x[p] = s;
        }
        x[b..b + n]
            .iter_mut()
            .zip(&self.d[b..b + n])
            .for_each(|(v, d)| *v /= d);
        for p in (b..b + n).rev() {
            let lrow = &self.l[p * w..p * w + w];
            let xp = x[p];
            for m in 0..b {
                x[p - b + m] -= lrow[m] * xp;
            }
        }
        rhs[..n].copy_from_slice(&x[b..b + n]);
    }
}
