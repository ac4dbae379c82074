//! The spectrogram's ridge in one frame: the largest bin if it is a line (the rule in
//! the module doc of [`super`]), refined under the Hann kernel.

use super::RIDGE_FLOOR_RATIO;

/// The Hann window's amplitude response at `d` natural bins from a line, normalised to 1
/// at d = 0: sinc(d) / (1 − d²) [1, Eq. (29)] (its removable singularities at d = 0, ±1
/// filled in).
pub(super) fn hann_kernel(d: f64) -> f64 {
    let d = d.abs();
    if d < 1e-9 {
        1.0
    } else if (d - 1.0).abs() < 1e-9 {
        0.5
    } else {
        let pd = std::f64::consts::PI * d;
        pd.sin() / pd / (1.0 - d * d)
    }
}

/// The largest bin at k ≥ `first` (and below the last), if it is a line (see the
/// module's rule), refined: returns the peak's position in bins and its amplitude. `pad` = N/n (padded bins per natural bin).
pub(super) fn ridge_peak(
    a: &[f64],
    first: usize,
    pad: f64,
    band: &mut Vec<f64>,
) -> Option<(f64, f64)> {
    let last = a.len().checked_sub(2)?;
    if first > last {
        return None;
    }
    let k = (first..=last).max_by(|&i, &j| a[i].total_cmp(&a[j]))?;
    let (l, c, r) = (a[k - 1], a[k], a[k + 1]);
    if !(c > 0.0) || k == first {
        return None;
    }
    // A line, not the band's floor: 20 dB above the median of the band.
    band.clear();
    band.extend_from_slice(&a[first..=last]);
    let mid = band.len() / 2;
    let (_, median, _) = band.select_nth_unstable_by(mid, f64::total_cmp);
    if c < RIDGE_FLOOR_RATIO * *median {
        return None;
    }
    if !(l > 0.0 && r > 0.0 && c >= l && c >= r) {
        return Some((k as f64, c));
    }
    // Gaussian interpolation: a parabola through ln A at k−1, k, k+1 [2].
    let (ll, lc, lr) = (l.ln(), c.ln(), r.ln());
    let den = ll - 2.0 * lc + lr;
    let mut delta = if den < 0.0 {
        (0.5 * (ll - lr) / den).clamp(-0.5, 0.5)
    } else {
        0.0
    };
    // Secant steps on ln(A_{k+1}/A_{k−1}) = ln W((1−δ)/p) − ln W((1+δ)/p): exact for an
    // isolated line under the Hann kernel. Kept only inside the bin.
    let target = (r / l).ln();
    let g = |dl: f64| (hann_kernel((1.0 - dl) / pad) / hann_kernel((1.0 + dl) / pad)).ln() - target;
    let (mut d0, mut g0) = (delta, g(delta));
    let mut d1 = delta + 1e-3;
    for _ in 0..3 {
        let g1 = g(d1);
        if !(g1.is_finite() && g0.is_finite()) || g1 == g0 {
            break;
        }
        let d2 = d1 - g1 * (d1 - d0) / (g1 - g0);
        (d0, g0, d1) = (d1, g1, d2);
    }
    if d1.is_finite() && d1.abs() <= 0.5 {
        delta = d1;
    }
    let w = hann_kernel(delta / pad);
    Some((k as f64 + delta, if w > 0.0 { c / w } else { c }))
}
