//! The lowest eigenpairs of a banded symmetric pencil A φ = λ B φ (B positive definite)
//! by Sturm-sequence bisection and Rayleigh-quotient iteration.
//!
//! **Counting.** For a shift σ, factor A − σB = L D Lᵀ in the band (no pivoting). By
//! Sylvester's law of inertia the number of negative pivots d_i is the number of
//! eigenvalues below σ (Wilkinson, *The Algebraic Eigenvalue Problem*, §5.43; Bathe,
//! *Finite Element Procedures*, §11.4.3, the "Sturm sequence check"). A pivot smaller
//! than ε·(|a_ii| + |σ b_ii|) is replaced by −that size, as LAPACK's `dstebz` does with
//! its `pivmin`: the count is then that of a shift a relative ε away.
//!
//! **Isolating.** Every factorisation is kept as a probe (σ, count). The j-th eigenvalue
//! lies between the largest probe counting ≤ j and the smallest counting ≥ j + 1; the
//! bracket is halved (geometrically where it does not touch zero, so that eigenvalues
//! decades apart cost a few probes each) until it holds that eigenvalue alone and is
//! 10⁻³ wide relative to it.
//!
//! **Converging.** Inverse iteration from the bracket's middle, then Rayleigh-quotient
//! shifts ρ = xᵀAx / xᵀBx while ρ stays inside the bracket (cubic convergence, Parlett,
//! *The Symmetric Eigenvalue Problem*, §4.6), B-orthogonal to the pairs already found,
//! until the backward error ‖Ax − ρBx‖ / ((‖A‖ + |ρ|‖B‖)‖x‖) is below 10⁻¹⁴ or stops
//! falling.
//!
//! The answer is checked, not trusted: a value outside its bracket, a cluster the
//! bisection cannot split at 10⁻¹³, a backward error above 10⁻¹², a non-finite number or
//! a B that is not positive definite return `None`, and the caller solves another way.
//! Cost: O(n b²) per probe, about twenty probes per eigenvalue for banded systems of a
//! few hundred rows — against O(n³) for the dense reduction.

use nalgebra::DMatrix;

use super::ldl::Ldl;
use super::{Band, Eigen};

/// A bracket must isolate its eigenvalue at this width relative to it before the
/// Rayleigh-quotient iteration starts.
const ISOLATE_WIDTH: f64 = 1e-3;
/// A bracket still holding two eigenvalues at this relative width is a cluster.
const CLUSTER_WIDTH: f64 = 1e-13;
/// Backward error ‖Ax − ρBx‖ / ((‖A‖ + |ρ|‖B‖)‖x‖) at which an eigenpair is converged.
const RES_TOL: f64 = 1e-14;
/// Backward error above which a result is refused.
const RES_REFUSE: f64 = 1e-12;
/// Most Rayleigh-quotient iterations per eigenvalue.
const MAX_RQI: usize = 30;
/// Most probes in all.
const MAX_PROBES: usize = 4000;

/// Probes of the eigenvalue count, and the factor they share.
struct Counter<'a> {
    a: &'a Band,
    bm: &'a Band,
    ldl: Ldl,
    /// (σ, eigenvalues below σ), in the order probed.
    probes: Vec<(f64, usize)>,
    /// ‖A‖∞ and ‖B‖∞, for the backward error.
    norms: (f64, f64),
}

impl Counter<'_> {
    fn count(&mut self, sigma: f64) -> usize {
        let c = self.ldl.factor(self.a, self.bm, sigma);
        self.probes.push((sigma, c));
        c
    }

    /// The tightest bracket of the j-th eigenvalue (0-based) the probes give.
    fn bracket(&self, j: usize) -> ((f64, usize), (f64, usize)) {
        let mut lo = (f64::NEG_INFINITY, 0);
        let mut hi = (f64::INFINITY, usize::MAX);
        for &(s, c) in &self.probes {
            if c <= j && s > lo.0 {
                lo = (s, c);
            }
            if c > j && s < hi.0 {
                hi = (s, c);
            }
        }
        (lo, hi)
    }
}

/// The next shift inside (a, b): geometric where both have one sign and are far apart,
/// a sixty-fourth of the way from zero where one end is zero, else the middle.
fn split(a: f64, b: f64) -> f64 {
    if a >= 0.0 {
        if a == 0.0 {
            b / 64.0
        } else if b > 4.0 * a {
            (a * b).sqrt()
        } else {
            0.5 * (a + b)
        }
    } else if b <= 0.0 {
        if b == 0.0 {
            a / 64.0
        } else if a < 4.0 * b {
            -(a * b).sqrt()
        } else {
            0.5 * (a + b)
        }
    } else {
        0.5 * (a + b)
    }
}

fn dot(x: &[f64], y: &[f64]) -> f64 {
    x.iter().zip(y).map(|(u, v)| u * v).sum()
}

/// The `count` lowest eigenpairs of A φ = λ B φ (module doc), λ ascending, φ
/// B-orthonormal; `None` when the method cannot vouch for its answer.
pub fn lowest_pairs(a: &Band, bm: &Band, count: usize) -> Option<Eigen> {
    let n = a.order();
    if n == 0 || bm.order() != n || a.b != bm.b {
        return None;
    }
    let count = count.min(n);
    let mut counter = Counter {
        a,
        bm,
        ldl: Ldl::new(n, a.b),
        probes: Vec::new(),
        norms: (a.norm_inf(), bm.norm_inf()),
    };
    // B positive definite: no pivot of B − 0·B below its floor (which counts negative).
    if counter.ldl.factor(bm, bm, 0.0) > 0 {
        return None;
    }
    if counter.count(0.0) == 0 {
        if let Some(e) = estimated(&mut counter, count) {
            return Some(e);
        }
    }
    bisected(&mut counter, count)
}

/// A deterministic start vector.
fn start(n: usize, seed: &mut u64) -> Vec<f64> {
    (0..n)
        .map(|_| {
            *seed ^= *seed << 13;
            *seed ^= *seed >> 7;
            *seed ^= *seed << 17;
            (*seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        })
        .collect()
}

/// The fast path for a positive definite A (the factor at σ = 0 is the counter's last):
/// a few steps of block inverse iteration with Rayleigh–Ritz give estimates, Rayleigh-
/// quotient iteration converges each, and two Sturm probes beside each value prove it is
/// the j-th (a count of j just below it and j + 1 just above).
fn estimated(counter: &mut Counter, count: usize) -> Option<Eigen> {
    const BLOCK_STEPS: usize = 2;
    /// Relative distance of the proving probes from a converged value.
    const PROOF: f64 = 1e-9;
    let (a, bm) = (counter.a, counter.bm);
    let n = a.order();
    let p = (count + 2).min(n);
    let mut seed: u64 = 0x9E37_79B9_7F4A_7C15;
    // The block X and B X, column-major n × p.
    let mut x: Vec<f64> = (0..p).flat_map(|_| start(n, &mut seed)).collect();
    let mut bx = vec![0.0; n * p];
    for _ in 0..BLOCK_STEPS {
        for c in 0..p {
            let col = c * n..(c + 1) * n;
            bm.mul(&x[col.clone()], &mut bx[col.clone()]);
            x[col.clone()].copy_from_slice(&bx[col.clone()]);
            counter.ldl.solve(&mut x[col]);
        }
        for c in 0..p {
            let col = c * n..(c + 1) * n;
            bm.mul(&x[col.clone()], &mut bx[col]);
        }
        orthonormalise(&mut x, &mut bx, n, p)?;
    }
    // Rayleigh–Ritz on the block: A_r = Xᵀ A X, B_r = Xᵀ B X (= I but for round-off).
    let mut ax = vec![0.0; n * p];
    for c in 0..p {
        let col = c * n..(c + 1) * n;
        a.mul(&x[col.clone()], &mut ax[col]);
    }
    let reduced = |m: &[f64]| {
        DMatrix::from_fn(p, p, |r, c| {
            0.5 * (dot(&x[r * n..(r + 1) * n], &m[c * n..(c + 1) * n])
                + dot(&x[c * n..(c + 1) * n], &m[r * n..(r + 1) * n]))
        })
    };
    let small = super::generalized_eigen(&reduced(&ax), &reduced(&bx)).ok()?;

    let mut values: Vec<f64> = Vec::with_capacity(count);
    let mut vectors = DMatrix::zeros(n, count);
    for j in 0..count {
        let mut guess = vec![0.0; n];
        for (c, z) in small.vectors.column(j).iter().enumerate() {
            guess
                .iter_mut()
                .zip(&x[c * n..(c + 1) * n])
                .for_each(|(g, v)| *g += z * v);
        }
        let (rho, v) = refine(
            counter,
            &vectors,
            j,
            guess,
            small.values[j],
            (f64::NEG_INFINITY, f64::INFINITY),
        )?;
        values.push(rho);
        vectors.set_column(j, &nalgebra::DVector::from_vec(v));
    }
    // Proof by counting: exactly j eigenvalues below the j-th value, j + 1 below just
    // above it (so none was skipped and none found twice).
    for (j, &v) in values.iter().enumerate() {
        let d = PROOF * v.abs();
        if counter.count(v - d) != j || counter.count(v + d) != j + 1 {
            return None;
        }
    }
    Some(Eigen { values, vectors })
}

/// B-orthonormalises the columns of X given B X (modified Gram–Schmidt, twice; both
/// column-major n × p, B X kept equal to B times the new X).
fn orthonormalise(x: &mut [f64], bx: &mut [f64], n: usize, p: usize) -> Option<()> {
    for c in 0..p {
        let (xs, xc) = x.split_at_mut(c * n);
        let (bs, bc) = bx.split_at_mut(c * n);
        let (xc, bc) = (&mut xc[..n], &mut bc[..n]);
        for _pass in 0..2 {
            for prev in 0..c {
                let (xp, bp) = (&xs[prev * n..(prev + 1) * n], &bs[prev * n..(prev + 1) * n]);
                let r = dot(xc, bp);
                xc.iter_mut().zip(xp).for_each(|(v, u)| *v -= r * u);
                bc.iter_mut().zip(bp).for_each(|(v, u)| *v -= r * u);
            }
        }
        let norm = dot(xc, bc);
        if !(norm > 0.0 && norm.is_finite()) {
            return None;
        }
        let s = 1.0 / norm.sqrt();
        xc.iter_mut().for_each(|v| *v *= s);
        bc.iter_mut().for_each(|v| *v *= s);
    }
    Some(())
}

/// The path for any pencil: bisection isolates each eigenvalue (module doc), then
/// Rayleigh-quotient iteration inside its bracket converges it.
fn bisected(counter: &mut Counter, count: usize) -> Option<Eigen> {
    let (a, bm) = (counter.a, counter.bm);
    let n = a.order();
    let w = a.b + 1;
    let scale = (0..n)
        .map(|i| a.data[i * w + a.b].abs() / bm.data[i * w + a.b])
        .fold(0.0f64, f64::max)
        .max(f64::MIN_POSITIVE);
    // Outer bounds: a probe counting none and one counting `count` (σ = 0 is probed).
    let at_zero = counter.probes.iter().find(|p| p.0 == 0.0).map(|p| p.1);
    if at_zero != Some(0) {
        let mut lo = -scale;
        while counter.count(lo) > 0 {
            lo *= 2.0;
            if !lo.is_finite() {
                return None;
            }
        }
    }
    let mut hi = scale;
    while counter.count(hi) < count {
        hi *= 2.0;
        if !hi.is_finite() {
            return None;
        }
    }
    let mut values: Vec<f64> = Vec::with_capacity(count);
    let mut vectors = DMatrix::zeros(n, count);
    let mut seed: u64 = 0x2545_F491_4F6C_DD1D;
    for j in 0..count {
        let (lo, hi) = loop {
            let (lo, hi) = counter.bracket(j);
            let size = lo.0.abs().max(hi.0.abs());
            let width = hi.0 - lo.0;
            if hi.1 - lo.1 == 1 && width <= ISOLATE_WIDTH * size {
                break (lo.0, hi.0);
            }
            if width <= CLUSTER_WIDTH * size || counter.probes.len() > MAX_PROBES {
                return None;
            }
            counter.count(split(lo.0, hi.0));
        };
        let x = start(n, &mut seed);
        let (rho, v) = refine(counter, &vectors, j, x, 0.5 * (lo + hi), (lo, hi))?;
        values.push(rho);
        vectors.set_column(j, &nalgebra::DVector::from_column_slice(&v));
    }
    Some(Eigen { values, vectors })
}

/// Rayleigh-quotient iteration from `x` at shift `sigma`, B-orthogonal to the first `j`
/// columns of `found`, its shifts kept inside `bracket`: the converged (ρ, x), or `None`
/// if it does not converge or converges outside the bracket.
fn refine(
    counter: &mut Counter,
    found: &DMatrix<f64>,
    j: usize,
    mut x: Vec<f64>,
    mut sigma: f64,
    (lo, hi): (f64, f64),
) -> Option<(f64, Vec<f64>)> {
    let (a, bm) = (counter.a, counter.bm);
    let n = a.order();
    let (mut ax, mut bx) = (vec![0.0; n], vec![0.0; n]);
    // B times each pair found.
    let b_found: Vec<Vec<f64>> = (0..j)
        .map(|c| {
            let mut v = vec![0.0; n];
            bm.mul(found.column(c).as_slice(), &mut v);
            v
        })
        .collect();
    let (norm_a, norm_b) = counter.norms;
    let mut last_res = f64::INFINITY;
    for _ in 0..MAX_RQI {
        counter.ldl.factor(a, bm, sigma);
        bm.mul(&x, &mut bx);
        x.copy_from_slice(&bx);
        counter.ldl.solve(&mut x);
        // B-orthogonal to the pairs found (each column is B-normalised).
        for (c, bf) in b_found.iter().enumerate() {
            let r = dot(&x, bf);
            let col = found.column(c);
            x.iter_mut().zip(col.iter()).for_each(|(v, u)| *v -= r * u);
        }
        bm.mul(&x, &mut bx);
        let norm = dot(&x, &bx);
        if !(norm > 0.0 && norm.is_finite()) {
            return None;
        }
        let s = 1.0 / norm.sqrt();
        x.iter_mut().for_each(|v| *v *= s);
        bx.iter_mut().for_each(|v| *v *= s);
        a.mul(&x, &mut ax);
        let rho = dot(&x, &ax);
        let (mut r, mut xx) = (0.0, 0.0);
        for i in 0..n {
            r += (ax[i] - rho * bx[i]).powi(2);
            xx += x[i] * x[i];
        }
        let res = (r / xx).sqrt() / (norm_a + rho.abs() * norm_b).max(f64::MIN_POSITIVE);
        if !res.is_finite() {
            return None;
        }
        if res <= RES_TOL || (res > 0.5 * last_res && res <= RES_REFUSE) {
            let slack = 4.0 * f64::EPSILON * rho.abs();
            return (rho >= lo - slack && rho <= hi + slack).then_some((rho, x));
        }
        last_res = res;
        if rho > lo && rho < hi {
            sigma = rho;
        }
    }
    None
}
