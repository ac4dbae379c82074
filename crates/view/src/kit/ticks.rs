//! Tick labels that differ from each other.
//!
//! plotters puts a linear axis's ticks on multiples of a step of 1, 2 or 5 × 10ᵏ, at
//! most [`MAX_TICKS`] of them over the axis, so the step is at least the span over
//! that count. A [`Ticks`] formatter made for the axis's span shows the digit of the
//! smallest such step, so that
//!
//! ```text
//! two ticks a step apart never print alike, and −0 prints as 0
//! ```
//!
//! (the belt's growth rate, all within 10⁻³ of zero, printed "0.0" and "−0.0" at
//! every tick with one decimal). Values of 10⁵ and more, or all below 10⁻³, are
//! written with one exponent for the axis ("1.25e5").

/// The most ticks plotters puts on an axis with its default label count (11), with
/// one to spare.
pub const MAX_TICKS: usize = 12;

/// A tick-label formatter for a linear axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ticks {
    /// Digits after the point (of the mantissa, in scientific notation).
    decimals: usize,
    /// The axis's exponent, for values too large or too small for plain digits.
    exponent: Option<i32>,
}

/// Pitch of a y axis's tick labels [font sizes]: a label is one font size high, and
/// half as much again keeps two apart.
pub const Y_LABEL_PITCH: f64 = 1.5;

/// How many tick labels an axis `room_px` long takes where each needs `each_px`: at
/// least 2, at most plotters' default of 11 (which a phone's short plot at twice the
/// type had piled on top of each other).
pub fn label_count(room_px: u32, each_px: f64) -> usize {
    let n = f64::from(room_px) / each_px.max(1.0);
    (n.floor() as usize).clamp(2, MAX_TICKS - 1)
}

impl Ticks {
    /// The formatter for an axis from `lo` to `hi` with plotters' default label count.
    pub fn new(lo: f64, hi: f64) -> Self {
        Self::with_labels(lo, hi, MAX_TICKS - 1)
    }

    /// The formatter for an axis from `lo` to `hi` with at most `labels` labels
    /// (plotters' `x_labels`, `y_labels`): its step is then at least span / (labels + 1).
    pub fn with_labels(lo: f64, hi: f64, labels: usize) -> Self {
        let span = (hi - lo).abs();
        let magnitude = lo.abs().max(hi.abs());
        if !(span > 0.0 && span.is_finite() && magnitude.is_finite()) {
            return Ticks {
                decimals: 1,
                exponent: None,
            };
        }
        // The smallest step plotters may choose: 1, 2 or 5 × 10ᵏ ≥ span / (labels + 1).
        let least = span / (labels.max(1) + 1) as f64;
        let k = least.log10().floor();
        let step_exp = [1.0, 2.0, 5.0, 10.0]
            .iter()
            .map(|m| m * 10f64.powf(k))
            .find(|s| *s >= least * (1.0 - 1e-12))
            .map_or(k as i32 + 1, |s| s.log10().floor() as i32);
        let mag_exp = magnitude.log10().floor() as i32;
        if !(-3..5).contains(&mag_exp) {
            Ticks {
                decimals: (mag_exp - step_exp).max(0) as usize,
                exponent: Some(mag_exp),
            }
        } else {
            Ticks {
                decimals: (-step_exp).max(0) as usize,
                exponent: None,
            }
        }
    }

    /// The label of the tick at `v`.
    pub fn label(&self, v: f64) -> String {
        let d = self.decimals;
        let text = match self.exponent {
            None => format!("{v:.d$}"),
            Some(e) => {
                let m = v / 10f64.powi(e);
                let mantissa = format!("{m:.d$}");
                if is_zero(&mantissa) {
                    return "0".to_owned();
                }
                format!("{mantissa}e{e}")
            }
        };
        if is_zero(&text) {
            // −0 and values that round to zero print as 0.
            format!("{:.d$}", 0.0)
        } else {
            text
        }
    }
}

/// Whether a formatted number reads zero ("-0.00", "0.0", "0").
fn is_zero(t: &str) -> bool {
    t.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
}

#[cfg(test)]
mod tests {
    use super::*;
    use plotters::coord::ranged1d::Ranged;
    use plotters::coord::types::RangedCoordf64;

    /// The labels plotters' own ticks get on an axis over [`lo`, `hi`].
    fn labels(lo: f64, hi: f64, n: usize) -> Vec<String> {
        let t = Ticks::with_labels(lo, hi, n);
        RangedCoordf64::from(lo..hi)
            .key_points(n)
            .into_iter()
            .map(|v| t.label(v))
            .collect()
    }

    #[test]
    fn consecutive_labels_differ_and_no_label_is_minus_zero() {
        let cases = [
            (-0.004, 0.003),
            (-1e-12, 1e-12),
            (0.0, 2.832),
            (0.02, 0.12),
            (-1300.0, 1300.0),
            (9.99e4, 1.001e5),
            (1.0e5, 3.0e6),
            (-2.5e-5, 2.5e-5),
            (235.0, 236.0),
            (0.2949, 0.2951),
            (-0.3, 0.3),
            (1e-3, 1.9e-3),
        ];
        for (lo, hi) in cases {
            for n in 2..=11 {
                let l = labels(lo, hi, n);
                // plotters may give two or three labels' room a single tick.
                assert!(l.len() >= 2 || n < 4, "{lo}..{hi} ({n}): {l:?}");
                assert!(
                    l.windows(2).all(|w| w[0] != w[1]),
                    "{lo}..{hi} ({n}): {l:?}"
                );
                assert!(
                    l.iter()
                        .all(|s| !s.starts_with("-0")
                            || s.contains(|c: char| ('1'..='9').contains(&c))),
                    "{l:?}"
                );
                assert!(
                    l.iter().all(|s| !is_zero(s) || !s.starts_with('-')),
                    "{l:?}"
                );
            }
        }
    }

    #[test]
    fn labels_read_as_people_write_them() {
        assert_eq!(
            labels(0.0, 2.832, 11),
            ["0.0", "0.5", "1.0", "1.5", "2.0", "2.5"]
        );
        let t = Ticks::new(-0.004, 0.003);
        assert_eq!(t.label(-0.0), "0.000");
        assert_eq!(t.label(-0.002), "-0.002");
        assert_eq!(Ticks::new(0.0, 3.0e6).label(1.5e6), "1.5e6");
        assert_eq!(Ticks::new(0.0, 3.0e6).label(0.0), "0");
        assert_eq!(Ticks::new(-1300.0, 1300.0).label(-1000.0), "-1000");
    }
}
