//! One-dimensional quadrature and maximisation.
//!
//! ```text
//! S[a, b] = (b − a)/6 · (f(a) + 4 f(m) + f(b)),   m = (a + b)/2
//! split while |S[a, m] + S[m, b] − S[a, b]| > 15 tol, then add the Richardson term
//! golden section: shrink [a, b] by (√5 − 1)/2 keeping the larger of two interior values
//! ```
//!
//! References:
//! 1. W. H. Press et al., *Numerical Recipes*, 3rd ed., CUP 2007, §4.7 (adaptive
//!    quadrature), §10.2 (golden section).

/// Deepest halving of the adaptive Simpson quadrature.
const SIMPSON_MAX_DEPTH: u32 = 40;
/// Most evaluations of f one integral may spend; past it the remaining sub-intervals
/// take their Richardson-corrected Simpson value (a guard against recursion that
/// round-off keeps from converging).
pub const SIMPSON_MAX_EVALUATIONS: usize = 20_000;

/// ∫ f over [a, b] by adaptive Simpson with Richardson's correction [1, §4.7], to the
/// tolerance max(`abs_tol`, `rel_tol` · |first estimate|), halving at most 40 times
/// and spending at most 20 000 evaluations (past that, the remaining pieces take
/// their corrected Simpson value: round-off cannot make it recurse for ever).
pub fn adaptive_simpson(
    f: &impl Fn(f64) -> f64,
    a: f64,
    b: f64,
    abs_tol: f64,
    rel_tol: f64,
) -> f64 {
    let (fa, fm, fb) = (f(a), f(0.5 * (a + b)), f(b));
    let whole = (b - a) / 6.0 * (fa + 4.0 * fm + fb);
    let mut budget = SIMPSON_MAX_EVALUATIONS;
    simpson_step(
        f,
        a,
        b,
        fa,
        fm,
        fb,
        whole,
        abs_tol.max(rel_tol * whole.abs()),
        SIMPSON_MAX_DEPTH,
        &mut budget,
    )
}

#[allow(clippy::too_many_arguments)]
fn simpson_step(
    f: &impl Fn(f64) -> f64,
    a: f64,
    b: f64,
    fa: f64,
    fm: f64,
    fb: f64,
    whole: f64,
    tol: f64,
    depth: u32,
    budget: &mut usize,
) -> f64 {
    let m = 0.5 * (a + b);
    let (lm, rm) = (0.5 * (a + m), 0.5 * (m + b));
    let (flm, frm) = (f(lm), f(rm));
    *budget = budget.saturating_sub(2);
    let left = (m - a) / 6.0 * (fa + 4.0 * flm + fm);
    let right = (b - m) / 6.0 * (fm + 4.0 * frm + fb);
    let delta = left + right - whole;
    if depth == 0 || *budget == 0 || delta.abs() <= 15.0 * tol {
        left + right + delta / 15.0
    } else {
        simpson_step(f, a, m, fa, flm, fm, left, 0.5 * tol, depth - 1, budget)
            + simpson_step(f, m, b, fm, frm, fb, right, 0.5 * tol, depth - 1, budget)
    }
}

/// The maximum of `f` on [a, b] by golden-section search [1, §10.2]: (t, f(t)).
pub fn golden_max(f: &impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> (f64, f64) {
    const R: f64 = 0.618_033_988_749_894_9; // (√5 − 1)/2
    let mut c = b - R * (b - a);
    let mut d = a + R * (b - a);
    let (mut fc, mut fd) = (f(c), f(d));
    for _ in 0..80 {
        if fc > fd {
            (b, d, fd) = (d, c, fc);
            c = b - R * (b - a);
            fc = f(c);
        } else {
            (a, c, fc) = (c, d, fd);
            d = a + R * (b - a);
            fd = f(d);
        }
        if (b - a).abs() <= 1e-12 * (1.0 + a.abs()) {
            break;
        }
    }
    let t = 0.5 * (a + b);
    (t, f(t))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_e_fold_quadrature_is_bounded_and_relative_on_large_integrands() {
        // A large integrand with a square-root kink: an absolute 1e-11 is unreachable in
        // double precision, so the tolerance is relative and the work bounded.
        let calls = std::cell::Cell::new(0usize);
        let f = |t: f64| {
            calls.set(calls.get() + 1);
            1e6 * (t - 0.3).abs().sqrt()
        };
        let got = adaptive_simpson(&f, 0.0, 1.0, 1e-11, 1e-12);
        let want = 1e6 * (2.0 / 3.0) * (0.3f64.powf(1.5) + 0.7f64.powf(1.5));
        assert!((got - want).abs() < 1e-9 * want, "{got} vs {want}");
        assert!(
            calls.get() <= SIMPSON_MAX_EVALUATIONS + 3,
            "{}",
            calls.get()
        );
    }

    #[test]
    fn golden_section_finds_the_peak_of_a_smooth_hump() {
        let (t, v) = golden_max(&|t: f64| -(t - 0.37) * (t - 0.37) + 2.0, 0.0, 1.0);
        assert!((t - 0.37).abs() < 1e-6 && (v - 2.0).abs() < 1e-12);
    }
}
