//! The Dormand–Prince 5(4) tableau as Hairer's `dopri5.f` writes it, and the stability
//! region of its 5th-order solution.
//!
//! References:
//! 1. J. R. Dormand, P. J. Prince, J. Comput. Appl. Math. 6 (1980) 19–26, Table 2.
//! 2. E. Hairer, S. P. Nørsett, G. Wanner, *Solving Ordinary Differential Equations I*,
//!    2nd ed., Springer 1993, §II.5 Table 5.2, §II.6 Eq. 6.12, §IV.2.

/// Nodes c_i of the Dormand–Prince 5(4) tableau [1, Table 2; 2, Table 5.2].
#[rustfmt::skip]
pub const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];

/// Coupling coefficients a_ij (row i, lower triangle) [1, Table 2; 2, Table 5.2].
#[rustfmt::skip]
pub const A: [[f64; 6]; 7] = [
    [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0, 0.0, 0.0],
    [9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0, 0.0],
    [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0],
];

/// 5th-order weights b_i (equal to the last row of A: first same as last) [2, Table 5.2].
#[rustfmt::skip]
pub const B: [f64; 7] = [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0, 0.0];

/// 4th-order embedded weights b̂_i [2, Table 5.2].
#[rustfmt::skip]
pub const B_HAT: [f64; 7] = [
    5179.0 / 57600.0, 0.0, 7571.0 / 16695.0, 393.0 / 640.0, -92097.0 / 339200.0, 187.0 / 2100.0, 1.0 / 40.0,
];

/// Error weights e_i = b_i − b̂_i, as `dopri5.f` writes them (E1 … E7).
#[rustfmt::skip]
pub const E: [f64; 7] = [
    71.0 / 57600.0, 0.0, -71.0 / 16695.0, 71.0 / 1920.0, -17253.0 / 339200.0, 22.0 / 525.0, -1.0 / 40.0,
];

/// Dense-output coefficients d_i of `dopri5.f` (D1 … D7) [2, §II.6, Eq. 6.12].
#[rustfmt::skip]
pub const D: [f64; 7] = [
    -12715105075.0 / 11282082432.0, 0.0, 87487479700.0 / 32700410799.0, -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0, -1453857185.0 / 822651844.0, 69997945.0 / 29380423.0,
];

/// Coefficients of the stability polynomial R(z) = 1 + Σ_k z^(k+1) bᵀA^k𝟙 of the
/// 5th-order solution, from the tableau (index = power of z): 1, 1, 1/2, 1/6, 1/24,
/// 1/120, 1/600, 0 — R is e^z's Taylor polynomial to z⁵ plus z⁶/600 [2, §IV.2].
pub fn stability_polynomial() -> [f64; 8] {
    let mut out = [0.0; 8];
    out[0] = 1.0;
    let mut v = [1.0; 7];
    for coef in out.iter_mut().skip(1) {
        *coef = (0..7).map(|i| B[i] * v[i]).sum();
        let mut next = [0.0; 7];
        for (i, n) in next.iter_mut().enumerate() {
            *n = (0..6).map(|j| A[i][j] * v[j]).sum();
        }
        v = next;
    }
    out
}

/// |R(z)|² of the 5th-order solution at z = r·e^{iθ}, with `dir` = (cos θ, sin θ).
/// Squared, so that the scan below needs no square root per point.
pub(super) fn stability_modulus_sq(p: &[f64; 8], r: f64, dir: (f64, f64)) -> f64 {
    // Horner in complex arithmetic: acc ← acc·z + c, z = r e^{iθ}.
    let (zr, zi) = (r * dir.0, r * dir.1);
    let (mut re, mut im) = (0.0, 0.0);
    for c in p.iter().rev() {
        (re, im) = (re * zr - im * zi + c, re * zi + im * zr);
    }
    re * re + im * im
}

/// Largest r such that the method is stable, |R(s·e^{iθ})| ≤ 1, for every 0 < s ≤ r:
/// the limit of h·|λ| for an eigenvalue λ of direction θ = arg λ ∈ [π/2, π]
/// (3.307 on the negative real axis, 2.08 along the ray of damping ratio 0.02).
/// Found by scanning s in steps of 10⁻³ and bisecting the first crossing to 10⁻¹²
/// (some 3 300 evaluations of R, so the last sixteen directions asked are remembered).
pub fn stability_radius(theta: f64) -> f64 {
    thread_local!(static MEMO: std::cell::RefCell<Vec<(u64, f64)>> =
        const { std::cell::RefCell::new(Vec::new()) });
    let key = theta.to_bits();
    if let Some(r) = MEMO.with(|m| m.borrow().iter().find(|e| e.0 == key).map(|e| e.1)) {
        return r;
    }
    let r = scan_stability_radius(theta);
    MEMO.with(|m| {
        let mut m = m.borrow_mut();
        if m.len() >= 16 {
            m.remove(0);
        }
        m.push((key, r));
    });
    r
}

fn scan_stability_radius(theta: f64) -> f64 {
    let p = stability_polynomial();
    let dir = (theta.cos(), theta.sin());
    // |R| > 1 + 10⁻¹⁴, squared.
    const BOUND_SQ: f64 = (1.0 + 1e-14) * (1.0 + 1e-14);
    let unstable = |s: f64| stability_modulus_sq(&p, s, dir) > BOUND_SQ;
    const STEP: f64 = 1e-3;
    let mut s = STEP;
    while s < 10.0 {
        if unstable(s) {
            let (mut lo, mut hi) = (s - STEP, s);
            while hi - lo > 1e-12 {
                let mid = 0.5 * (lo + hi);
                if unstable(mid) {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            return lo;
        }
        s += STEP;
    }
    10.0
}

/// Largest step [time units] at which the method is stable for all of `eigenvalues`
/// (re, im) [1/time units] with re < 0: min over λ of stability_radius(arg λ)/|λ|.
/// `None` if no eigenvalue has a negative real part.
pub fn stable_step(eigenvalues: &[(f64, f64)]) -> Option<f64> {
    eigenvalues
        .iter()
        .filter(|(re, _)| *re < 0.0)
        .map(|&(re, im)| stability_radius(im.abs().atan2(re)) / re.hypot(im))
        .min_by(f64::total_cmp)
}
