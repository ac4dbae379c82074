//! The branch's readings: multipliers through −1 or through the unit circle between
//! consecutive orbits, and the range where stable sliding and a stable cycle coexist.

use super::tracer::Tracer;
use super::{BranchPoint, Special, SpecialKind};
use crate::cycle::shoot::Orbit;

/// A multiplier through −1 or a complex pair through the unit circle between two
/// consecutive orbits.
pub(super) fn check_multipliers(a: &Orbit, b: &Orbit, value: f64, special: &mut Vec<Special>) {
    let (ma, mb) = (a.multipliers[1], b.multipliers[1]);
    if ma.im == 0.0 && mb.im == 0.0 && (ma.re + 1.0 > 0.0) != (mb.re + 1.0 > 0.0) {
        special.push(Special {
            value,
            kind: SpecialKind::PeriodDoubling,
        });
    }
    if (ma.im != 0.0 || mb.im != 0.0) && (ma.abs() < 1.0) != (mb.abs() < 1.0) {
        special.push(Special {
            value,
            kind: SpecialKind::Torus,
        });
    }
}

/// Where stable sliding and a stable cycle coexist: the stable branch points over
/// stable sliding, their range widened to the special points (Hopf, fold, grazing)
/// next to its ends.
pub(super) fn hysteresis(
    tr: &Tracer<'_>,
    branch: &[BranchPoint],
    special: &[Special],
) -> Option<(f64, f64)> {
    let both: Vec<f64> = branch
        .iter()
        .filter(|b| b.stable && b.amplitude_m_s > 0.0)
        .filter(|b| {
            tr.belt(b.value)
                .map(|s| s.equilibrium().stable)
                .unwrap_or(false)
        })
        .map(|b| b.value)
        .collect();
    let lo = both.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = both.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if !(lo <= hi) {
        return None;
    }
    let gap = 3.0 * tr.span() / tr.opts.points.max(2) as f64;
    let snap = |x: f64, below: bool| {
        special
            .iter()
            .map(|s| s.value)
            .filter(|&v| {
                if below {
                    v <= x && x - v <= gap
                } else {
                    v >= x && v - x <= gap
                }
            })
            .min_by(|a, b| (a - x).abs().total_cmp(&(b - x).abs()))
            .unwrap_or(x)
    };
    Some((snap(lo, true), snap(hi, false)))
}
