//! Event location on one accepted step's dense output: arming, zero-free proofs,
//! bracketing and bisection, and the phase-invariant net.
//!
//! ```text
//! h(t) = s · g(t, y_dense(t))      s = +1 (falling), −1 (rising), sgn g at arming
//! noise ν(t) = Σ |w_j| (atol + rtol |y_j(t)|)       (affine g; 0 for a general g)
//!
//! armed (h has exceeded ν since the last restart):
//!   1. zero-free if min(h(t₀), h(t₁)) > B, B = Σ |w_j| chord_deviation_bound(j)
//!   2. else probe the quarters; split a quarter [a, b] with no sign change while
//!      min(h(a), h(b)) ≤ 2 B L² (L = (b − a)/h, |d²h/dθ²| ≤ 16 B)
//!   3. close the first bracket h(lo) > 0 ≥ h(hi) to one ulp (Illinois)     [2, 3]
//! disarmed (right after a restart, where g is at zero):
//!   probe the step at 64 points; arm at the first probe with h > ν and continue
//!   as armed from there — but a probe with h < −ν before that means the state has
//!   been on the phase's side and left it between probes (or never left the noise
//!   band on that side): the event fired there; bisect h + ν on the last bracket.
//! the net (after the search found nothing): every boundary event of the phase must
//!   have h ≥ −ν at the end of the step and, for a general g, at every sample
//!   inside it. A failure is an event the search missed: it is located by the
//!   disarmed scan above on [t_from, t_fail], fires as any other, and is counted.
//! ```
//!
//! The disarmed scan is what was missing before: events were armed only at the
//! quarter probes, so a phase shorter than a quarter of the first step after a
//! restart (a reverse slip of 77 µs in a 315 µs step) left g on the fired side at the
//! first probe, the event never armed, and the run stayed in a phase the state had
//! left — friction pushing the block along the slide for the rest of the record.
//!
//! References:
//! 1. E. Hairer, S. P. Nørsett, G. Wanner, *Solving Ordinary Differential Equations I*,
//!    2nd ed., Springer 1993, §II.6 (dense output).
//! 2. L. F. Shampine, I. Gladwell, R. W. Brankin, "Reliable solution of special event
//!    location problems for ODEs", ACM TOMS 17 (1991) 11–25.
//! 3. M. Dowell, P. Jarratt, "A modified regula falsi method for computing the root
//!    of an equation", BIT 11 (1971) 168–174 (the Illinois method).

use super::{Direction, EventShape};
use crate::ode::{DenseStep, Options};

/// Probes of a step for an armed affine event.
pub(super) const QUARTERS: usize = 4;
/// Probes of a step for an event of [`EventShape::General`].
const GENERAL_PROBES: usize = 16;
/// Probes of a step for a disarmed event (the first step after a restart).
const ARMING_PROBES: usize = 64;
/// Evaluations of g the double-root guard may spend per event and step.
const GUARD_BUDGET: usize = 256;

/// One event's zero in a step: (time, bracket width).
pub(super) type Zero = (f64, f64);

/// One end of a bracket: (t, h(t)).
pub(super) type End = (f64, f64);

/// The zero of h on [lo, hi], h(lo) > 0 ≥ h(hi), bracketed to one ulp: the upper
/// end of the last bracket and its width. Illinois false position [3] — the secant
/// of the bracket's ends, the value kept at an end that stays twice halved — with a
/// bisection wherever two steps have not halved the bracket, so that it never takes
/// more than about three times bisection's evaluations, and on a smooth h about a
/// quarter of them (10 against 40 at a brake's events). Every point it keeps is
/// evaluated: h(lo) > 0 ≥ h(hi) holds throughout, as in bisection.
pub(super) fn bracket(h: &mut dyn FnMut(f64) -> f64, lo: End, hi: End) -> Zero {
    let ((mut lo, mut h_lo), (mut hi, mut h_hi)) = (lo, hi);
    // Which end the last point replaced (+1 lo, −1 hi) and the width to halve.
    let mut last = 0i8;
    let mut width = hi - lo;
    let mut unhalved = 0u8;
    for _ in 0..400 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        let x = if unhalved >= 2 {
            mid
        } else {
            // h_lo > 0 ≥ h_hi: the secant's root lies in [lo, hi]; at an end (a
            // fraction rounded to 0 or 1) the point next to it closes the bracket.
            let x = lo + h_lo / (h_lo - h_hi) * (hi - lo);
            if x.is_nan() {
                mid
            } else {
                // max/min, not clamp: no panic whatever the ends (a float lies
                // strictly between them here, so the bounds are in order).
                x.max(lo.next_up()).min(hi.next_down())
            }
        };
        let hx = h(x);
        if hx > 0.0 {
            lo = x;
            h_lo = hx;
            if last == 1 {
                h_hi *= 0.5;
            }
            last = 1;
        } else {
            hi = x;
            h_hi = hx;
            if last == -1 {
                h_lo *= 0.5;
            }
            last = -1;
        }
        if hi - lo <= 0.5 * width {
            width = hi - lo;
            unhalved = 0;
        } else {
            unhalved += 1;
        }
    }
    (hi, hi - lo)
}

/// Splits [a, b] (h(a), h(b) > 0) while its chord bound 2 B L² does not clear it;
/// returns the first bracket found.
#[allow(clippy::too_many_arguments)]
fn guard(
    h: &mut dyn FnMut(f64) -> f64,
    a: f64,
    b: f64,
    ha: f64,
    hb: f64,
    step_h: f64,
    bound: f64,
    budget: &mut usize,
) -> Option<(End, End)> {
    let l = (b - a) / step_h;
    if ha.min(hb) > 2.0 * bound * l * l || *budget == 0 {
        return None;
    }
    let mid = 0.5 * (a + b);
    if mid <= a || mid >= b {
        return None;
    }
    *budget -= 1;
    let hm = h(mid);
    if hm <= 0.0 {
        return Some(((a, ha), (mid, hm)));
    }
    guard(h, a, mid, ha, hm, step_h, bound, budget)
        .or_else(|| guard(h, mid, b, hm, hb, step_h, bound, budget))
}

/// First zero of h (h > 0 → ≤ 0) on [a0, t1] of an armed event within `step`;
/// `bound` = the chord bound B of g (None for a general g).
pub(super) fn locate(
    h: &mut dyn FnMut(f64) -> f64,
    step: &DenseStep<'_>,
    a0: f64,
    bound: Option<f64>,
) -> Option<Zero> {
    let t1 = step.t1();
    let h0 = h(a0);
    if h0 <= 0.0 {
        return Some((a0, 0.0));
    }
    let probes = match bound {
        Some(b) => {
            if a0 == step.t0 && h0.min(h(t1)) > b {
                return None;
            }
            QUARTERS
        }
        None => GENERAL_PROBES,
    };
    let mut budget = GUARD_BUDGET;
    let (mut a, mut ha) = (a0, h0);
    for p in 1..=probes {
        let b = a0 + (t1 - a0) * p as f64 / probes as f64;
        let hb = h(b);
        if hb <= 0.0 {
            return Some(bracket(h, (a, ha), (b, hb)));
        }
        if let Some(bd) = bound {
            if let Some((lo, hi)) = guard(h, a, b, ha, hb, step.h, bd, &mut budget) {
                return Some(bracket(h, lo, hi));
            }
        }
        a = b;
        ha = hb;
    }
    None
}

/// What the scan of a disarmed event found.
pub(super) enum Arming {
    /// h left the noise band on the phase's side at this time: armed with sign s.
    Armed {
        /// The sign s of h = s·g.
        sign: f64,
        /// Where it armed [s].
        at_s: f64,
    },
    /// h left the noise band on the fired side first: the event fired.
    Fired(Zero),
    /// h stayed within the noise band over the interval.
    Quiet,
}

/// The sign s that makes h = s·g positive on the phase's side, if the direction
/// fixes it.
pub(super) fn phase_sign(direction: Direction) -> Option<f64> {
    match direction {
        Direction::Falling => Some(1.0),
        Direction::Rising => Some(-1.0),
        Direction::Either => None,
    }
}

/// Scans [a, b] at 64 probes for an event that is not armed: `g(t)` its value,
/// `noise(t)` its noise level ν. An event whose direction is `Either` arms with the
/// sign of g and cannot be found fired. A probe on the fired side (h < −ν) before any
/// on the phase's side is offered to `fires` at the bracketed crossing of h = −ν: it
/// fires if `fires` says so (a boundary whose crossing changes the phase); else the
/// scan goes on, as for a marker, or where the model keeps its phase (a grazing).
pub(super) fn scan_disarmed(
    g: &mut dyn FnMut(f64) -> (f64, f64),
    direction: Direction,
    a: f64,
    b: f64,
    fires: &mut dyn FnMut(Zero) -> bool,
) -> Arming {
    let s = phase_sign(direction);
    let mut prev = (a, g(a));
    let mut offered = false;
    for p in 0..=ARMING_PROBES {
        let tp = if p == 0 {
            a
        } else {
            a + (b - a) * p as f64 / ARMING_PROBES as f64
        };
        let (gp, nu) = if p == 0 { prev.1 } else { g(tp) };
        match s {
            None if gp.abs() > nu => {
                return Arming::Armed {
                    sign: gp.signum(),
                    at_s: tp,
                }
            }
            Some(s) if s * gp > nu => return Arming::Armed { sign: s, at_s: tp },
            Some(s) if s * gp < -nu && !offered => {
                // Crossed between the previous probe (within the band) and this one:
                // where h + ν reaches 0 (h = −ν), so the state has crossed by no
                // more than its noise.
                offered = true;
                let (lo, hi) = (prev.0, tp);
                let mut shifted = |t: f64| {
                    let (gt, nt) = g(t);
                    s * gt + nt
                };
                let h_lo = shifted(lo);
                let z = if h_lo <= 0.0 {
                    (lo, 0.0)
                } else {
                    bracket(&mut shifted, (lo, h_lo), (hi, s * gp + nu))
                };
                if fires(z) {
                    return Arming::Fired(z);
                }
            }
            _ => {}
        }
        prev = (tp, (gp, nu));
    }
    Arming::Quiet
}

/// Noise level ν of an affine g at state `y`: Σ |w_j| (atol + rtol |y_j|).
#[inline]
pub(super) fn noise(shape: &EventShape, y: &[f64], opts: &Options) -> f64 {
    match shape {
        EventShape::Affine { weights } => weights
            .iter()
            .map(|&(j, w)| w.abs() * (opts.atol + opts.rtol * y.get(j).map_or(0.0, |v| v.abs())))
            .sum(),
        EventShape::General => 0.0,
    }
}

/// The chord bound B of an affine g over `step` (None for a general g).
#[inline]
pub(super) fn chord_bound(shape: &EventShape, step: &DenseStep<'_>) -> Option<f64> {
    match shape {
        EventShape::Affine { weights } => Some(
            weights
                .iter()
                .map(|&(j, w)| w.abs() * step.chord_deviation_bound(j))
                .sum(),
        ),
        EventShape::General => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A disarmed event whose h dips onto the phase's side and back between two
    /// quarter probes is found fired at the end of the dip, not left disarmed.
    #[test]
    fn a_short_excursion_between_quarter_probes_fires() {
        // Rising event: the phase holds while g < 0; g = (t − 0.3)² − 0.01 on
        // [0.2, 1]: g < 0 on (0.2, 0.4) only, zero again at t = 0.4, then > 0.
        // The quarter probes of [0.2, 1] are 0.4, 0.6, …: the first already sees
        // g ≥ 0, so arming at quarter probes never arms.
        let mut g = |t: f64| ((t - 0.3) * (t - 0.3) - 0.01, 1e-9);
        match scan_disarmed(&mut g, Direction::Rising, 0.2, 1.0, &mut |_| true) {
            Arming::Armed { sign, at_s } => {
                assert_eq!(sign, -1.0);
                assert!(at_s > 0.2 && at_s < 0.4);
            }
            _ => panic!("the dip should arm the event"),
        }
    }

    #[test]
    fn a_dip_within_the_noise_fires_where_the_state_leaves_the_band() {
        // Falling event (phase holds while g > 0): g = −(t − 0.5), noise 10⁻³: no
        // probe sees g > ν, the state leaves the band at t = 0.501.
        let mut g = |t: f64| (-(t - 0.5), 1e-3);
        match scan_disarmed(&mut g, Direction::Falling, 0.5, 1.0, &mut |_| true) {
            Arming::Fired((t, _)) => assert!((t - 0.501).abs() < 1e-12, "{t}"),
            _ => panic!("expected the event to fire"),
        }
        // Where the model keeps its phase there (a grazing), it does not fire.
        assert!(matches!(
            scan_disarmed(&mut g, Direction::Falling, 0.5, 1.0, &mut |_| false),
            Arming::Quiet
        ));
    }

    /// Closes [lo, hi] with `h` and checks the result's contract: h > 0 one ulp below
    /// the returned time and h ≤ 0 at it. Returns the time and the evaluations.
    fn closed(h: &dyn Fn(f64) -> f64, lo: f64, hi: f64) -> (f64, usize) {
        let mut count = 0;
        let mut counted = |t: f64| {
            count += 1;
            h(t)
        };
        let (t, width) = bracket(&mut counted, (lo, h(lo)), (hi, h(hi)));
        assert!(t > lo && t <= hi, "{t} outside ({lo}, {hi}]");
        assert_eq!(width, t - t.next_down(), "not closed to one ulp at {t}");
        assert!(
            h(t.next_down()) > 0.0 && h(t) <= 0.0,
            "no sign change at {t}"
        );
        (t, count)
    }

    /// Evaluations plain bisection takes to close [lo, hi] to one ulp about `root`.
    fn bisection_count(lo: f64, hi: f64, root: f64) -> usize {
        let (mut lo, mut hi, mut n) = (lo, hi, 0);
        loop {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                return n;
            }
            if mid < root {
                lo = mid;
            } else {
                hi = mid;
            }
            n += 1;
        }
    }

    #[test]
    fn a_smooth_zero_is_closed_to_one_ulp_in_a_fraction_of_bisections_evaluations() {
        // A brake's event on a step: ẏ − v_w on a quartic, here cos t − t on a step
        // of 3·10⁻⁴ s around its zero 0.739085133215161.
        let root = 0.739_085_133_215_160_6;
        let h = |t: f64| t.cos() - t;
        for (lo, hi) in [(0.7389, 0.7392), (0.5, 1.0), (root - 1e-9, root + 3e-4)] {
            let (t, n) = closed(&h, lo, hi);
            assert!((t - root).abs() <= 4.0 * f64::EPSILON, "{t}");
            assert!(n <= 16, "{n} evaluations on [{lo}, {hi}]");
            assert!(3 * n <= bisection_count(lo, hi, root), "{n}");
        }
    }

    #[test]
    fn hard_zeros_are_closed_within_three_times_bisections_evaluations() {
        let r = 0.3;
        let jump = |t: f64| if t < r { 1.0 } else { -1.0 };
        let flat = |t: f64| (r - t).powi(9);
        let plateau = |t: f64| (r - t).max(0.0);
        let lopsided = |t: f64| if t < r { 1e-300 } else { r - t - 1.0 };
        // Rounding noise about the zero of a line: several sign changes an ulp apart.
        let noisy = |t: f64| (r - t) + 1e-15 * ((t * 1e17).sin());
        let cases: [(&str, &dyn Fn(f64) -> f64); 5] = [
            ("jump", &jump),
            ("flat", &flat),
            ("plateau", &plateau),
            ("lopsided", &lopsided),
            ("noisy", &noisy),
        ];
        for (name, h) in cases {
            let (t, n) = closed(h, 0.0, 1.0);
            assert!((t - r).abs() < 1e-13, "{name}: {t}");
            let bisection = bisection_count(0.0, 1.0, r);
            assert!(
                n <= 3 * bisection,
                "{name}: {n} evaluations, bisection {bisection}"
            );
        }
        // A zero at the upper end, h(hi) = 0 exactly: the end itself, if h > 0 below.
        let (t, n) = closed(&|t: f64| 1.0 - t, 0.0, 1.0);
        assert_eq!(t, 1.0);
        assert!(n <= 3, "{n}");
    }

    #[test]
    fn a_quiet_interval_stays_disarmed() {
        let mut g = |_t: f64| (1e-12, 1e-9);
        assert!(matches!(
            scan_disarmed(&mut g, Direction::Falling, 0.0, 1.0, &mut |_| true),
            Arming::Quiet
        ));
    }
}
