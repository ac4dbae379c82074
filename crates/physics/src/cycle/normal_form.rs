//! The first Lyapunov coefficient of a Hopf point of a smooth flow ẋ = F(x) in any
//! dimension, by Kuznetsov's projection formula [1, §3.5, Eq. (3.20)] with the
//! multilinear forms of F taken by central differences:
//!
//! ```text
//! A = ∂F/∂x at x*,   A q = iω q,   Aᵀ p = −iω p,   ⟨p, q⟩ = Σ p̄ᵢ qᵢ = 1
//! B(u, v) = Σ ∂²F/∂xⱼ∂xₖ uⱼ vₖ,   C(u, v, w) likewise with the third derivatives
//! c₁ = ½ ⟨p, C(q, q, q̄)⟩ − ⟨p, B(q, A⁻¹ B(q, q̄))⟩ + ½ ⟨p, B(q̄, (2iω − A)⁻¹ B(q, q))⟩
//! x − x* = z q + z̄ q̄,   ż = (α + iω) z + c₁ z |z|²  ⇒  ṙ = α r + Re c₁ r³,  r = |z|
//! ```
//! q is scaled so that |q_k| = ½ for the component k named by the caller: then x_k − x*_k
//! = 2 Re(z q_k) swings by ±r, and Re c₁ is the coefficient `a` of the radial equation in
//! that component's amplitude (for the block: the velocity amplitude, `a` in s/m², the
//! convention of [`super::Belt::lyapunov_coefficient`]).
//!
//! **Differences.** With u = Re q, v = Im q (real directions) the forms are bilinear and
//! trilinear, so B(q, q̄) = B(u, u) + B(v, v), B(q, q) = B(u, u) − B(v, v) + 2i B(u, v),
//! C(q, q, q̄) = C(u, u, u) + C(u, v, v) + i (C(u, u, v) + C(v, v, v)); the mixed forms come
//! from the diagonal ones by polarisation, B(u, v) = [B(u+v, u+v) − B(u−v, u−v)]/4 and
//! C(u, u, v) = [C₃(u+v) − C₃(u−v) − 2 C₃(v)]/6, and the diagonal ones from the stencils
//! B(u, u) ≈ [F(x*+hu) − 2F(x*) + F(x*−hu)]/h² and
//! C₃(u) = C(u, u, u) ≈ [F(x*+2hu) − 2F(x*+hu) + 2F(x*−hu) − F(x*−2hu)]/(2h³),
//! both of error O(h²) against the scale h on which F bends.
//!
//! References:
//! 1. Yu. A. Kuznetsov, *Elements of Applied Bifurcation Theory*, 3rd ed., Springer
//!    2004, §3.5 (the projection formula), §10.2 (its use with difference formulas).

use nalgebra::Complex;

type C64 = Complex<f64>;

/// Re c₁, the cubic coefficient of the radial normal form ṙ = α r + Re c₁ r³ of the Hopf
/// point x* of ẋ = F(x) (module doc), in the amplitude of component `k` of x.
///
/// `f` writes F(x) into its second argument; `jac` is ∂F/∂x at x* (row-major n × n);
/// `omega_rad_s` is the crossing pair's frequency ω; `h` is the difference step in the
/// units of x_k (a small fraction of the scale on which F bends). `None` where the pair
/// ±iω is not an eigenvalue of the Jacobian (the last pivot of A − iω, eliminated with
/// complete pivoting, above 10⁻⁸ of its largest entry plus 10⁻⁶ ω), or a solve is
/// singular. The small complex systems are solved here by Gaussian elimination: the
/// page's wasm does not carry nalgebra's complex SVD and LU for them (25 KiB raw).
pub fn first_lyapunov(
    f: &dyn Fn(&[f64], &mut [f64]),
    x_star: &[f64],
    jac: &[f64],
    omega_rad_s: f64,
    k: usize,
    h: f64,
) -> Option<f64> {
    let n = x_star.len();
    if jac.len() != n * n || k >= n || !(omega_rad_s > 0.0 && h > 0.0) {
        return None;
    }
    let a: Vec<C64> = jac.iter().map(|&x| C64::new(x, 0.0)).collect();
    let iw = C64::new(0.0, omega_rad_s);
    let shifted = |s: C64, transpose: bool| -> Vec<C64> {
        (0..n * n)
            .map(|ij| {
                let (i, j) = (ij / n, ij % n);
                let x = if transpose { a[j * n + i] } else { a[ij] };
                if i == j {
                    x - s
                } else {
                    x
                }
            })
            .collect()
    };
    let mut q = null_vector(&shifted(iw, false), n, omega_rad_s)?;
    let scale = q[k].norm();
    if scale == 0.0 {
        return None;
    }
    q.iter_mut().for_each(|c| *c /= 2.0 * scale);
    let mut p = null_vector(&shifted(-iw, true), n, omega_rad_s)?;
    let dotc = |x: &[C64], y: &[C64]| -> C64 { x.iter().zip(y).map(|(a, b)| a.conj() * b).sum() };
    let pq = dotc(&p, &q);
    if pq.norm() == 0.0 {
        return None;
    }
    p.iter_mut().for_each(|c| *c /= pq.conj());

    let u: Vec<f64> = q.iter().map(|c| c.re).collect();
    let v: Vec<f64> = q.iter().map(|c| c.im).collect();
    let forms = Forms { f, x: x_star, h };
    let buu = forms.b_diag(&u);
    let bvv = forms.b_diag(&v);
    let buv = forms.b(&u, &v);
    let b_q_qbar: Vec<C64> = (0..n).map(|i| C64::new(buu[i] + bvv[i], 0.0)).collect();
    let b_q_q: Vec<C64> = (0..n)
        .map(|i| C64::new(buu[i] - bvv[i], 2.0 * buv[i]))
        .collect();
    let c3u = forms.c3(&u);
    let c3v = forms.c3(&v);
    let cuuv = forms.c_uuv(&u, &v, &c3v);
    let cvvu = forms.c_uuv(&v, &u, &c3u);
    let c_q_q_qbar: Vec<C64> = (0..n)
        .map(|i| C64::new(c3u[i] + cvvu[i], cuuv[i] + c3v[i]))
        .collect();
    // A⁻¹ B(q, q̄) (real) and (2iω − A)⁻¹ B(q, q).
    let r1 = solve(a.clone(), n, b_q_qbar)?;
    let minus_a = shifted(iw * 2.0, false).into_iter().map(|x| -x).collect();
    let r2 = solve(minus_a, n, b_q_q)?;
    let term2 = forms.b_complex(&u, &v, &r1, 1.0);
    let term3 = forms.b_complex(&u, &v, &r2, -1.0);
    let c1 = dotc(&p, &c_q_q_qbar) * 0.5 - dotc(&p, &term2) + dotc(&p, &term3) * 0.5;
    c1.re.is_finite().then_some(c1.re)
}

/// Subtracts multiples of row k of the n × n matrix `a` (row-major) from the rows below
/// it so that column k vanishes under the pivot a_kk; returns each row's multiplier.
fn eliminate_below(a: &mut [C64], n: usize, k: usize) -> Vec<(usize, C64)> {
    (k + 1..n)
        .map(|i| {
            let l = a[i * n + k] / a[k * n + k];
            for j in k..n {
                let t = a[k * n + j];
                a[i * n + j] -= l * t;
            }
            (i, l)
        })
        .collect()
}

/// Solves M x = b for the n × n matrix `m` (row-major) by Gaussian elimination with
/// partial pivoting; `None` if a pivot vanishes.
fn solve(mut m: Vec<C64>, n: usize, mut b: Vec<C64>) -> Option<Vec<C64>> {
    for k in 0..n {
        let piv = (k..n).max_by(|&i, &j| m[i * n + k].norm().total_cmp(&m[j * n + k].norm()))?;
        if m[piv * n + k].norm() == 0.0 {
            return None;
        }
        for j in 0..n {
            m.swap(k * n + j, piv * n + j);
        }
        b.swap(k, piv);
        for (i, l) in eliminate_below(&mut m, n, k) {
            let t = b[k];
            b[i] -= l * t;
        }
    }
    for k in (0..n).rev() {
        let s: C64 = (k + 1..n).map(|j| m[k * n + j] * b[j]).sum();
        b[k] = (b[k] - s) / m[k * n + k];
    }
    Some(b)
}

/// The unit null vector of the n × n matrix `m` (row-major, rank n − 1 at a Hopf point)
/// by Gaussian elimination with complete pivoting: the last pivot must vanish, to
/// 10⁻⁸ of the largest entry plus 10⁻⁶ ω, and the free unknown is set to 1.
fn null_vector(m: &[C64], n: usize, omega: f64) -> Option<Vec<C64>> {
    let mut a = m.to_vec();
    let big = a.iter().map(|c| c.norm()).fold(0.0, f64::max);
    let mut col: Vec<usize> = (0..n).collect();
    for k in 0..n.saturating_sub(1) {
        let (pi, pj) = (k..n)
            .flat_map(|i| (k..n).map(move |j| (i, j)))
            .max_by(|&(i, j), &(r, c)| a[i * n + j].norm().total_cmp(&a[r * n + c].norm()))?;
        if a[pi * n + pj].norm() == 0.0 {
            return None;
        }
        for j in 0..n {
            a.swap(k * n + j, pi * n + j);
        }
        for i in 0..n {
            a.swap(i * n + k, i * n + pj);
        }
        col.swap(k, pj);
        eliminate_below(&mut a, n, k);
    }
    let last = a[n * n - 1].norm();
    if !(last <= 1e-8 * big + 1e-6 * omega) {
        return None;
    }
    let mut x = vec![C64::new(0.0, 0.0); n];
    x[n - 1] = C64::new(1.0, 0.0);
    for k in (0..n - 1).rev() {
        let s: C64 = (k + 1..n).map(|j| a[k * n + j] * x[j]).sum();
        x[k] = -s / a[k * n + k];
    }
    let norm = x.iter().map(|c| c.norm_sqr()).sum::<f64>().sqrt();
    let mut out = vec![C64::new(0.0, 0.0); n];
    for (k, &c) in col.iter().enumerate() {
        out[c] = x[k] / norm;
    }
    Some(out)
}

/// The factor k that gives k v the length of u (0 where either is zero).
fn scale_to(u: &[f64], v: &[f64]) -> f64 {
    let norm = |x: &[f64]| x.iter().map(|a| a * a).sum::<f64>().sqrt();
    let (nu, nv) = (norm(u), norm(v));
    if nu > 0.0 && nv > 0.0 {
        nu / nv
    } else {
        0.0
    }
}

/// F's multilinear forms at x by differences of step h (module doc).
struct Forms<'a> {
    f: &'a dyn Fn(&[f64], &mut [f64]),
    x: &'a [f64],
    h: f64,
}

impl Forms<'_> {
    /// F(x + s u).
    fn at(&self, u: &[f64], s: f64) -> Vec<f64> {
        let y: Vec<f64> = self.x.iter().zip(u).map(|(x, d)| x + s * d).collect();
        let mut out = vec![0.0; y.len()];
        (self.f)(&y, &mut out);
        out
    }

    /// B(u, u).
    fn b_diag(&self, u: &[f64]) -> Vec<f64> {
        let h = self.h;
        let (p, z, m) = (self.at(u, h), self.at(u, 0.0), self.at(u, -h));
        (0..u.len())
            .map(|i| (p[i] - 2.0 * z[i] + m[i]) / (h * h))
            .collect()
    }

    /// B(u, v) by polarisation, v first scaled to u's length (B is linear in v): the
    /// stencils then probe F at the scale h|u| whatever v is. Unscaled, a v of 10⁶
    /// times u's length (the solve (2iω − A)⁻¹ B(q, q) gives such) put the probes a
    /// metre per second off the equilibrium and the coefficient off by half.
    fn b(&self, u: &[f64], v: &[f64]) -> Vec<f64> {
        let k = scale_to(u, v);
        if k == 0.0 {
            return vec![0.0; u.len()];
        }
        let s: Vec<f64> = u.iter().zip(v).map(|(a, b)| a + k * b).collect();
        let d: Vec<f64> = u.iter().zip(v).map(|(a, b)| a - k * b).collect();
        let (bs, bd) = (self.b_diag(&s), self.b_diag(&d));
        (0..u.len()).map(|i| 0.25 * (bs[i] - bd[i]) / k).collect()
    }

    /// B(u + i·sign·v, w) for complex w = re + i im: with sign = +1 that is B(q, w),
    /// with −1 B(q̄, w).
    fn b_complex(&self, u: &[f64], v: &[f64], w: &[C64], sign: f64) -> Vec<C64> {
        let wr: Vec<f64> = w.iter().map(|c| c.re).collect();
        let wi: Vec<f64> = w.iter().map(|c| c.im).collect();
        let (b_u_wr, b_v_wi) = (self.b(u, &wr), self.b(v, &wi));
        let (b_u_wi, b_v_wr) = (self.b(u, &wi), self.b(v, &wr));
        (0..u.len())
            .map(|i| C64::new(b_u_wr[i] - sign * b_v_wi[i], b_u_wi[i] + sign * b_v_wr[i]))
            .collect()
    }

    /// C(u, u, u).
    fn c3(&self, u: &[f64]) -> Vec<f64> {
        let h = self.h;
        let (p2, p1) = (self.at(u, 2.0 * h), self.at(u, h));
        let (m1, m2) = (self.at(u, -h), self.at(u, -2.0 * h));
        (0..u.len())
            .map(|i| (p2[i] - 2.0 * p1[i] + 2.0 * m1[i] - m2[i]) / (2.0 * h * h * h))
            .collect()
    }

    /// C(u, u, v) by polarisation, given C(v, v, v), v scaled to u's length as in
    /// [`Forms::b`] (C(u, u, kv) = k C(u, u, v), C(kv, kv, kv) = k³ C(v, v, v)).
    fn c_uuv(&self, u: &[f64], v: &[f64], c3v: &[f64]) -> Vec<f64> {
        let k = scale_to(u, v);
        if k == 0.0 {
            return vec![0.0; u.len()];
        }
        let s: Vec<f64> = u.iter().zip(v).map(|(a, b)| a + k * b).collect();
        let d: Vec<f64> = u.iter().zip(v).map(|(a, b)| a - k * b).collect();
        let (cs, cd) = (self.c3(&s), self.c3(&d));
        (0..u.len())
            .map(|i| (cs[i] - cd[i] - 2.0 * k * k * k * c3v[i]) / (6.0 * k))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Hopf normal form itself in real coordinates, ẋ = −ω y + (α + a(x² + y²)) x −
    /// b(x² + y²) y, ẏ = ω x + (α + a(x² + y²)) y + b(x² + y²) x, at α = 0: Re c₁ = a in
    /// the amplitude of x.
    #[test]
    fn the_normal_form_returns_its_own_coefficient() {
        for (a, b, w) in [(-0.7, 0.3, 2.0), (1.3, -2.0, 0.5), (0.0, 1.0, 3.0)] {
            let f = move |s: &[f64], o: &mut [f64]| {
                let r2 = s[0] * s[0] + s[1] * s[1];
                o[0] = -w * s[1] + a * r2 * s[0] - b * r2 * s[1];
                o[1] = w * s[0] + a * r2 * s[1] + b * r2 * s[0];
            };
            let jac = [0.0, -w, w, 0.0];
            let got = first_lyapunov(&f, &[0.0, 0.0], &jac, w, 0, 1e-3).unwrap();
            assert!((got - a).abs() < 1e-6, "a = {a}: got {got}");
        }
    }

    /// A quadratic term alone contributes through the B-terms: ẍ + x = ε ẋ² ... for the
    /// van der Pol-like ẍ + x − (α − x²) ẋ = 0 at α = 0, ṙ = −r³/8 in the amplitude of x.
    #[test]
    fn van_der_pol_is_supercritical_with_a_eighth() {
        let f = |s: &[f64], o: &mut [f64]| {
            o[0] = s[1];
            o[1] = -s[0] - s[0] * s[0] * s[1];
        };
        let jac = [0.0, 1.0, -1.0, 0.0];
        let got = first_lyapunov(&f, &[0.0, 0.0], &jac, 1.0, 0, 1e-3).unwrap();
        assert!((got + 0.125).abs() < 1e-6, "got {got}");
    }

    /// Quadratic terms alone, through the B-terms: ẋ = −y + x² + xy, ẏ = x + y² has, by
    /// Guckenheimer & Holmes' planar formula (3.4.11), a = [f_xy (f_xx + f_yy) − g_xy
    /// (g_xx + g_yy) − f_xx g_xx + f_yy g_yy]/(16ω) = 1·2/16 = 1/8.
    #[test]
    fn quadratic_terms_give_the_planar_formula() {
        let f = |s: &[f64], o: &mut [f64]| {
            o[0] = -s[1] + s[0] * s[0] + s[0] * s[1];
            o[1] = s[0] + s[1] * s[1];
        };
        let jac = [0.0, -1.0, 1.0, 0.0];
        let got = first_lyapunov(&f, &[0.0, 0.0], &jac, 1.0, 0, 1e-3).unwrap();
        assert!((got - 0.125).abs() < 1e-6, "got {got}");
    }

    /// A matrix without the pair ±iω is refused.
    #[test]
    fn not_an_eigenvalue_is_refused() {
        let f = |s: &[f64], o: &mut [f64]| {
            o[0] = -s[0] + s[1];
            o[1] = -s[1];
        };
        let jac = [-1.0, 1.0, 0.0, -1.0];
        assert!(first_lyapunov(&f, &[0.0, 0.0], &jac, 1.0, 0, 1e-3).is_none());
    }
}
