//! The propagator of x' = A x + b u(t) over one step, with u a cubic: the
//! block-triangular exponential [1] by Taylor's series with scaling and squaring [2],
//! and the cubic Hermite interpolant of the forcing [3] (references in the module
//! above).

use super::LinearPhase;

/// Taylor coefficients kept of the forcing: u, u', u'', u'''.
pub(super) const ORDER: usize = 4;
/// Degree of the exponential's Taylor series (after scaling ‖Mτ‖₁ ≤ ½: truncation
/// below ½¹⁹/19! ≈ 2·10⁻²³).
const TAYLOR_DEGREE: usize = 18;
/// exp(M) of a k × k row-major matrix by scaling, Taylor's series and squaring.
pub fn expm(m: &[f64], k: usize) -> Vec<f64> {
    let norm = (0..k)
        .map(|j| (0..k).map(|i| m[i * k + j].abs()).sum::<f64>())
        .fold(0.0, f64::max);
    let squarings = if norm > 0.5 {
        (norm / 0.5).log2().ceil() as u32
    } else {
        0
    };
    let scale = 0.5f64.powi(squarings as i32);
    let a: Vec<f64> = m.iter().map(|x| x * scale).collect();
    let mul = |x: &[f64], y: &[f64]| {
        let mut z = vec![0.0; k * k];
        for i in 0..k {
            for l in 0..k {
                let xil = x[i * k + l];
                if xil != 0.0 {
                    for j in 0..k {
                        z[i * k + j] += xil * y[l * k + j];
                    }
                }
            }
        }
        z
    };
    // Horner: I + a(I + a/2(I + a/3(… (I + a/d))))
    let mut e = identity(k);
    for d in (1..=TAYLOR_DEGREE).rev() {
        let mut t = mul(&a, &e);
        for x in &mut t {
            *x /= d as f64;
        }
        for i in 0..k {
            t[i * k + i] += 1.0;
        }
        e = t;
    }
    for _ in 0..squarings {
        e = mul(&e, &e);
    }
    e
}

fn identity(k: usize) -> Vec<f64> {
    let mut e = vec![0.0; k * k];
    for i in 0..k {
        e[i * k + i] = 1.0;
    }
    e
}

/// The propagator over τ: x(τ) = Φ x₀ + G c, c = (u, u', u'', u''') at the start.
#[derive(Clone, Debug)]
pub struct Propagator {
    /// τ [time units].
    pub tau: f64,
    /// Φ(τ) = exp(A τ), row-major n × n.
    pub phi: Vec<f64>,
    /// G(τ), row-major n × 4.
    pub g: Vec<f64>,
}

impl Propagator {
    /// Φ(τ) and G(τ) of `lin` from the block-triangular exponential [1].
    pub fn new(lin: &LinearPhase, tau: f64) -> Self {
        let n = lin.dim();
        let k = n + ORDER;
        let mut m = vec![0.0; k * k];
        for i in 0..n {
            for j in 0..n {
                m[i * k + j] = lin.a[i * n + j] * tau;
            }
            m[i * k + n] = lin.b[i] * tau;
        }
        for j in 0..ORDER - 1 {
            m[(n + j) * k + n + j + 1] = tau;
        }
        let e = expm(&m, k);
        let mut phi = vec![0.0; n * n];
        let mut g = vec![0.0; n * ORDER];
        for i in 0..n {
            phi[i * n..(i + 1) * n].copy_from_slice(&e[i * k..i * k + n]);
            g[i * ORDER..(i + 1) * ORDER].copy_from_slice(&e[i * k + n..i * k + k]);
        }
        Propagator { tau, phi, g }
    }

    /// x(τ) from x₀ and the forcing's derivatives `c` at the start.
    #[inline]
    pub fn apply(&self, x0: &[f64], c: &[f64; ORDER], out: &mut [f64]) {
        let n = x0.len();
        for (i, o) in out.iter_mut().enumerate().take(n) {
            let row = &self.phi[i * n..(i + 1) * n];
            let grow = &self.g[i * ORDER..(i + 1) * ORDER];
            *o = row.iter().zip(x0).map(|(p, x)| p * x).sum::<f64>()
                + grow.iter().zip(c).map(|(g, c)| g * c).sum::<f64>();
        }
    }
}

/// A propagator's Φ and G as fixed-size arrays (the inner loop's form).
#[derive(Clone, Copy)]
pub(super) struct Arrays<const N: usize> {
    phi: [[f64; N]; N],
    g: [[f64; ORDER]; N],
}

impl<const N: usize> Arrays<N> {
    pub(super) fn of(p: &Propagator) -> Self {
        Arrays {
            phi: std::array::from_fn(|i| std::array::from_fn(|j| p.phi[i * N + j])),
            g: std::array::from_fn(|i| std::array::from_fn(|j| p.g[i * ORDER + j])),
        }
    }

    /// Φ x + G c, the forcing's part first (it does not wait for x).
    #[inline(always)]
    pub(super) fn apply(&self, x: &[f64; N], c: &[f64; ORDER]) -> [f64; N] {
        std::array::from_fn(|i| {
            let g = &self.g[i];
            let mut s = g[0] * c[0] + g[1] * c[1] + (g[2] * c[2] + g[3] * c[3]);
            for (p, xj) in self.phi[i].iter().zip(x) {
                s += p * xj;
            }
            s
        })
    }
}

/// The cubic Hermite interpolant of u over [t_a, t_a + L], as s ↦ Σ cᵢ sⁱ.
#[derive(Clone, Copy, Debug)]
pub(super) struct Cubic([f64; 4]);

impl Cubic {
    pub(super) fn hermite(l: f64, (ua, da): (f64, f64), (ub, db): (f64, f64)) -> Self {
        let slope = (ub - ua) / l;
        Cubic([
            ua,
            da,
            (3.0 * slope - 2.0 * da - db) / l,
            (da + db - 2.0 * slope) / (l * l),
        ])
    }

    /// (H, H', H'', H''') at s.
    #[inline]
    pub(super) fn derivatives(&self, s: f64) -> [f64; ORDER] {
        let [c0, c1, c2, c3] = self.0;
        [
            c0 + s * (c1 + s * (c2 + s * c3)),
            c1 + s * (2.0 * c2 + s * 3.0 * c3),
            2.0 * c2 + 6.0 * c3 * s,
            6.0 * c3,
        ]
    }
}
