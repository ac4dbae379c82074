//! x–y curves drawn as the data are: thinned by distance in pixels, never by a stride,
//! and cut where the contact changes phase.
//!
//! A time series is thinned per pixel column ([`super::decimate`]); a curve of one
//! column against another (a phase portrait, a root locus, a mode shape) has no
//! column to thin by, so it is thinned in the plot's own pixels with a guarantee:
//!
//! ```text
//! every sample lies within ε = 0.5 px of the polyline drawn through the kept samples
//! ```
//!
//! (a sample is measured at the pixel plotters maps it to, against the segment joining
//! the two kept samples either side of it). A spiral keeps as many corners as it
//! needs to look round, a straight stretch keeps its ends.

use std::ops::Range;

use plotters::coord::Shift;
use plotters::prelude::*;

/// The largest distance [px] a dropped sample may lie from the drawn polyline.
pub const EPS_PX: f64 = 0.5;

/// Longest run of samples one drawn segment may stand for: bounds the cost of a check
/// to `WINDOW` distances per sample.
const WINDOW: usize = 256;

/// Distance [px] from `p` to the segment `a`–`b` (to `a` if the two coincide): the
/// tests' measure of the guarantee.
#[cfg(test)]
pub(crate) fn distance(p: (f64, f64), a: (f64, f64), b: (f64, f64)) -> f64 {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let l2 = dx * dx + dy * dy;
    let u = if l2 > 0.0 {
        (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p.0 - a.0 - u * dx).hypot(p.1 - a.1 - u * dy)
}

/// Squared distance [px²] from `p` to the segment `a`–`b` (to `a` if they coincide).
fn distance2(p: (f64, f64), a: (f64, f64), b: (f64, f64)) -> f64 {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let l2 = dx * dx + dy * dy;
    let u = if l2 > 0.0 {
        (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (ex, ey) = (p.0 - a.0 - u * dx, p.1 - a.1 - u * dy);
    ex * ex + ey * ey
}

/// The indices of the points of `px` [px] a polyline keeps so that every point of
/// `px` lies within `eps` [px] of the segment joining the kept points either side of
/// it; the first and the last point are kept.
///
/// From the last kept point a segment's far end is searched by doubling its length
/// (2, 4, 8, … samples, at most 256) while every sample it passes lies within `eps` of
/// it, then by bisection between the last end that passed and the first that failed;
/// the end found is kept and the next segment starts there. The guarantee holds by
/// construction: no segment is drawn without that check. The cost is O(log L) checks
/// of O(L) distances per segment of L samples.
pub fn simplify(px: &[(f64, f64)], eps: f64) -> Vec<usize> {
    let n = px.len();
    if n <= 2 {
        return (0..n).collect();
    }
    let eps2 = eps * eps;
    let fits = |a: usize, b: usize| (a + 1..b).all(|i| distance2(px[i], px[a], px[b]) <= eps2);
    let last = n - 1;
    let mut keep = vec![0];
    let mut a = 0;
    while a < last {
        // A segment to the next sample passes no sample: it always fits.
        let mut good = a + 1;
        let mut bad = None;
        let mut len = 2;
        while good < last && good < a + WINDOW {
            let b = (a + len).min(last).min(a + WINDOW);
            if fits(a, b) {
                good = b;
                len *= 2;
            } else {
                bad = Some(b);
                break;
            }
        }
        if let Some(mut hi) = bad {
            while hi - good > 1 {
                let mid = good + (hi - good) / 2;
                if fits(a, mid) {
                    good = mid;
                } else {
                    hi = mid;
                }
            }
        }
        keep.push(good);
        a = good;
    }
    keep
}

/// The runs of `codes` that hold one value each (a record's phase column): a curve is
/// drawn as one polyline per run, so that no line joins two samples across a phase
/// change.
pub fn runs(codes: &[f64]) -> Vec<Range<usize>> {
    let mut out = Vec::new();
    let mut start = 0;
    for i in 1..=codes.len() {
        if i == codes.len() || codes[i] != codes[start] {
            out.push(start..i);
            start = i;
        }
    }
    out
}

/// The samples of `pts` a chart draws within [`EPS_PX`] of the whole curve: `pts`
/// mapped to the chart's pixels as plotters maps them, then [`simplify`]d. Samples
/// that are not finite are left out.
pub(crate) fn thin<DB, X, Y>(
    chart: &ChartContext<'_, DB, Cartesian2d<X, Y>>,
    pts: &[(f64, f64)],
) -> Vec<(f64, f64)>
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let pts: Vec<(f64, f64)> = pts
        .iter()
        .copied()
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .collect();
    let px: Vec<(f64, f64)> = pts
        .iter()
        .map(|p| {
            let (x, y) = chart.backend_coord(p);
            (f64::from(x), f64::from(y))
        })
        .collect();
    simplify(&px, EPS_PX).into_iter().map(|i| pts[i]).collect()
}

/// The pixels [in `root`'s coordinates] a chart draws `pts` at: what a legend must
/// keep clear of.
pub(crate) fn pixels<DB, X, Y>(
    root: &DrawingArea<DB, Shift>,
    chart: &ChartContext<'_, DB, Cartesian2d<X, Y>>,
    pts: &[(f64, f64)],
) -> Vec<(i32, i32)>
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let base = root.get_base_pixel();
    pts.iter()
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .map(|p| {
            let (x, y) = chart.backend_coord(p);
            (x.saturating_sub(base.0), y.saturating_sub(base.1))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A decaying spiral of `n` samples, in pixels: `turns` turns from radius 150 px.
    fn spiral(n: usize, turns: f64) -> Vec<(f64, f64)> {
        (0..n)
            .map(|i| {
                let u = i as f64 / n as f64;
                let r = 150.0 * (-3.0 * u).exp();
                let a = std::f64::consts::TAU * turns * u;
                (400.0 + r * a.cos(), 200.0 + r * a.sin())
            })
            .collect()
    }

    /// The largest distance [px] of a point of `px` from the polyline through `keep`.
    fn worst(px: &[(f64, f64)], keep: &[usize]) -> f64 {
        keep.windows(2)
            .flat_map(|w| (w[0]..=w[1]).map(move |i| distance(px[i], px[w[0]], px[w[1]])))
            .fold(0.0, f64::max)
    }

    #[test]
    fn every_dropped_sample_lies_within_eps_of_the_drawn_polyline() {
        // 28 000 samples of a 118 Hz ring-down over 2.8 s: 330 turns.
        for (n, turns) in [(28_000, 330.0), (5_000, 3.0), (100, 1.0), (3, 1.0)] {
            let px = spiral(n, turns);
            let keep = simplify(&px, EPS_PX);
            assert_eq!(keep.first(), Some(&0));
            assert_eq!(keep.last(), Some(&(n - 1)));
            assert!(keep.windows(2).all(|w| w[0] < w[1]));
            let d = worst(&px, &keep);
            assert!(d <= EPS_PX, "{n}: {d} px");
        }
        // Round pixels, as plotters maps them, and many samples on one pixel.
        let px: Vec<(f64, f64)> = spiral(28_000, 330.0)
            .into_iter()
            .map(|p| (p.0.floor(), p.1.floor()))
            .collect();
        let keep = simplify(&px, EPS_PX);
        assert!(worst(&px, &keep) <= EPS_PX);
        assert!(keep.len() < px.len() / 2, "{}", keep.len());
    }

    #[test]
    fn a_straight_line_keeps_its_ends_and_a_corner_is_kept() {
        let line: Vec<(f64, f64)> = (0..200)
            .map(|i| (f64::from(i), 0.5 * f64::from(i)))
            .collect();
        assert_eq!(simplify(&line, EPS_PX), vec![0, 199]);
        let corner: Vec<(f64, f64)> = (0..100)
            .map(|i| (f64::from(i), 0.0))
            .chain((1..100).map(|i| (99.0, f64::from(i))))
            .collect();
        assert_eq!(simplify(&corner, EPS_PX), vec![0, 99, 198]);
        // A stride would cut a corner: one sample in seven misses the tip of a spike.
        let spike: Vec<(f64, f64)> = (0..50)
            .map(|i| (f64::from(i), if i == 24 { 40.0 } else { 0.0 }))
            .collect();
        assert!(simplify(&spike, EPS_PX).contains(&24));
    }

    #[test]
    fn runs_cut_at_every_change_of_phase() {
        assert_eq!(runs(&[]), Vec::<Range<usize>>::new());
        assert_eq!(runs(&[0.0]), vec![0..1]);
        assert_eq!(
            runs(&[0.0, 0.0, 1.0, 1.0, 1.0, 0.0]),
            vec![0..2, 2..5, 5..6]
        );
    }
}
