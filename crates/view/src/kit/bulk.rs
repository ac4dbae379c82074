//! Axes that a transient of a few samples does not set, and lines cut where they leave
//! an axis.
//!
//! LuGre's bristles, started from rest on a moving tread, carry σ₁ ż N with ż = v_rel
//! for the first few samples: 31.7 N on `lugre-stick-slip`, whose friction force
//! otherwise stays within 1.6 N. An axis set by every sample squeezes the rest of the
//! record into a line at its foot; one set by the bulk of the samples shows the record,
//! the transient's line runs to the axis's end and stops there, and the figure's text
//! says how far it goes.

/// Share of the samples at either end that may lie beyond an axis [-].
pub(crate) const BULK_TAIL: f64 = 1e-3;

/// The bulk sets an axis only where the whole range is more than this many times the
/// bulk's [-]: a ring-down's or a sine's extremes stay on it.
pub(crate) const BULK_STRETCH: f64 = 3.0;

/// Fewest values of which any are set aside [-].
pub(crate) const BULK_MIN: usize = 1000;

// `bulk_span`'s one-pass test (a tail's share in the top and in the bottom third of the
// range) proves the bulk spans at least 1/3 of the range: it decides only for a stretch
// of 3 or more.
const _: () = assert!(BULK_STRETCH >= 3.0);

/// The axis [lo, hi] of `vals`: their [`bulk_span`] with 5 % to spare (see
/// [`super::range`]).
pub(crate) fn bulk_axis(vals: &[f64]) -> (f64, f64) {
    super::range(<[f64; 2]>::from(bulk_span(vals)).into_iter())
}

/// The least and the largest of the finite `vals` within [`lo`, `hi`] (`(∞, −∞)` for
/// none): what a record's text gives where a transient runs off the axis.
pub(crate) fn extremes_within(vals: &[f64], lo: f64, hi: f64) -> (f64, f64) {
    vals.iter()
        .copied()
        .filter(|v| (lo..=hi).contains(v))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        })
}

/// The span [lo, hi] of the finite `vals` an axis must show (unpadded; `(∞, −∞)` for
/// none): their whole range, or — where there are at least [`BULK_MIN`] and the whole
/// range is more than [`BULK_STRETCH`] times theirs — that of the values between the
/// [`BULK_TAIL`] and 1 − [`BULK_TAIL`] quantiles. One pass over `vals` decides (where
/// more than the tail's share lie in the top and in the bottom third of the range, the
/// bulk spans more than a third of it); only a record with a transient is copied and
/// its quantiles selected.
pub(crate) fn bulk_span(vals: &[f64]) -> (f64, f64) {
    let finite = || vals.iter().copied().filter(|v| v.is_finite());
    let (lo, hi, n) = finite().fold((f64::INFINITY, f64::NEG_INFINITY, 0usize), |a, v| {
        (a.0.min(v), a.1.max(v), a.2 + 1)
    });
    let tail = (n as f64 * BULK_TAIL) as usize;
    if n < BULK_MIN || tail == 0 || !(hi > lo) {
        return (lo, hi);
    }
    let third = (hi - lo) / BULK_STRETCH;
    let (top, bottom) = finite().fold((0usize, 0usize), |(t, b), v| {
        (
            t + usize::from(v >= hi - third),
            b + usize::from(v <= lo + third),
        )
    });
    if top > tail && bottom > tail {
        return (lo, hi);
    }
    let mut v: Vec<f64> = finite().collect();
    let upper = n - 1 - tail;
    let q_hi = *v.select_nth_unstable_by(upper, f64::total_cmp).1;
    let q_lo = *v[..upper].select_nth_unstable_by(tail, f64::total_cmp).1;
    if hi - lo > BULK_STRETCH * (q_hi - q_lo) {
        (q_lo, q_hi)
    } else {
        (lo, hi)
    }
}

/// The finite values of `vals` outside [`lo`, `hi`]: how many, and the index of the
/// farthest; `None` where every one is within.
pub(crate) fn beyond(vals: &[f64], lo: f64, hi: f64) -> Option<(usize, usize)> {
    let out = |v: f64| (v - hi).max(lo - v);
    let mut found: Option<(usize, usize)> = None;
    for (i, &v) in vals.iter().enumerate() {
        if v.is_finite() && out(v) > 0.0 {
            found = Some(match found {
                None => (1, i),
                Some((n, far)) if out(v) > out(vals[far]) => (n + 1, i),
                Some((n, far)) => (n + 1, far),
            });
        }
    }
    found
}

/// `pts` as polylines within `lo` ≤ y ≤ `hi`: a segment that leaves the band is cut
/// where it crosses the band's edge, so that the line runs to the axis's end and stops;
/// a stretch wholly beyond it is left out. Points that are not finite break the line.
pub(crate) fn clip_y(pts: &[(f64, f64)], lo: f64, hi: f64) -> Vec<Vec<(f64, f64)>> {
    let inside = |p: (f64, f64)| p.0.is_finite() && (lo..=hi).contains(&p.1);
    // Where the segment a → b crosses the edge y = e.
    let cross = |a: (f64, f64), b: (f64, f64), e: f64| {
        let s = (e - a.1) / (b.1 - a.1);
        (a.0 + s * (b.0 - a.0), e)
    };
    let edge = |p: (f64, f64)| if p.1 > hi { hi } else { lo };
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut line: Vec<(f64, f64)> = Vec::new();
    for (i, &p) in pts.iter().enumerate() {
        let prev = i.checked_sub(1).map(|j| pts[j]);
        let finite = |q: (f64, f64)| q.0.is_finite() && q.1.is_finite();
        match (prev, inside(p)) {
            (_, true) => {
                if let Some(a) = prev.filter(|&a| finite(a) && !inside(a)) {
                    line.push(cross(a, p, edge(a)));
                }
                line.push(p);
            }
            (Some(a), false) if inside(a) && finite(p) => {
                line.push(cross(a, p, edge(p)));
                out.push(std::mem::take(&mut line));
            }
            (Some(a), false) if finite(a) && finite(p) && !inside(a) && edge(a) != edge(p) => {
                // From beyond one end to beyond the other: the band's whole height.
                out.push(vec![cross(a, p, edge(a)), cross(a, p, edge(p))]);
            }
            _ => {
                if !line.is_empty() {
                    out.push(std::mem::take(&mut line));
                }
            }
        }
    }
    if !line.is_empty() {
        out.push(line);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_transient_of_a_few_samples_does_not_set_the_span_and_a_sine_keeps_its_own() {
        let n = 30_000;
        let sine: Vec<f64> = (0..n).map(|k| (k as f64 * 0.01).sin()).collect();
        assert_eq!(bulk_span(&sine), (min_of(&sine), max_of(&sine)));
        // A ring-down: the largest swing at the start, the rest decaying.
        let ring: Vec<f64> = (0..n)
            .map(|k| (-(k as f64) / 3000.0).exp() * (k as f64 * 0.05).cos())
            .collect();
        assert_eq!(bulk_span(&ring), (min_of(&ring), max_of(&ring)));
        // Three samples of 31.6 on a record within 1.0–1.6.
        let mut spiky: Vec<f64> = (0..n)
            .map(|k| 1.3 + 0.3 * (k as f64 * 0.02).sin())
            .collect();
        spiky[0] = 31.6;
        spiky[1] = 12.0;
        spiky[2] = 4.0;
        let (lo, hi) = bulk_span(&spiky);
        assert!(
            lo >= 1.0 - 1e-9 && hi <= 1.6 + 1e-9 && hi > 1.59,
            "{lo}..{hi}"
        );
        let (a, b) = super::super::range([lo, hi].into_iter());
        assert_eq!(beyond(&spiky, a, b), Some((3, 0)));
        // Fewer than BULK_MIN values keep their whole range.
        assert_eq!(bulk_span(&spiky[..500]), (min_of(&spiky[..500]), 31.6));
        assert_eq!(bulk_span(&[]), (f64::INFINITY, f64::NEG_INFINITY));
    }

    fn min_of(v: &[f64]) -> f64 {
        v.iter().copied().fold(f64::INFINITY, f64::min)
    }

    fn max_of(v: &[f64]) -> f64 {
        v.iter().copied().fold(f64::NEG_INFINITY, f64::max)
    }

    #[test]
    fn a_line_is_cut_at_the_band_and_runs_to_its_edge() {
        let pts = [
            (0.0, 0.5),
            (1.0, 3.0),
            (2.0, 0.5),
            (3.0, -3.0),
            (4.0, 5.0),
            (5.0, 0.0),
        ];
        let lines = clip_y(&pts, 0.0, 1.0);
        assert_eq!(
            lines,
            vec![
                vec![(0.0, 0.5), (0.2, 1.0)],
                vec![(1.8, 1.0), (2.0, 0.5), (2.0 + 0.5 / 3.5, 0.0)],
                vec![(3.375, 0.0), (3.5, 1.0)],
                vec![(4.8, 1.0), (5.0, 0.0)],
            ]
        );
        // A line within the band is itself; a NaN breaks it.
        assert_eq!(clip_y(&pts[..1], 0.0, 1.0), vec![vec![(0.0, 0.5)]]);
        let gap = [(0.0, 0.5), (1.0, f64::NAN), (2.0, 0.5)];
        assert_eq!(
            clip_y(&gap, 0.0, 1.0),
            vec![vec![(0.0, 0.5)], vec![(2.0, 0.5)]]
        );
    }
}
