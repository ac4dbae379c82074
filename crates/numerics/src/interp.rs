//! Monotone piecewise-cubic Hermite interpolation (Fritsch & Carlson).
//!
//! ```text
//! knots x₀ < x₁ < … < x_{n−1}, values y_k, secants Δ_k = (y_{k+1} − y_k)/h_k
//! tangents   m₀ = Δ₀, m_{n−1} = Δ_{n−2},
//!            m_k = (Δ_{k−1} + Δ_k)/2 where Δ_{k−1} Δ_k > 0, else 0   (interior)
//! limiter    Δ_k = 0 ⇒ m_k = m_{k+1} = 0;
//!            α = m_k/Δ_k, β = m_{k+1}/Δ_k, α² + β² > 9 ⇒ (m_k, m_{k+1}) ·= 3/√(α² + β²)
//! piece k    p(s) = y_k + m_k s + c₂ s² + c₃ s³,  s = x − x_k ∈ [0, h_k]
//!            c₂ = (3Δ_k − 2m_k − m_{k+1})/h_k,  c₃ = (m_k + m_{k+1} − 2Δ_k)/h_k²
//! ```
//! Every piece is the cubic Hermite interpolant of its end values and tangents, so the
//! curve passes through the knots and its first derivative is continuous. The limiter
//! keeps (α, β) inside the circle of radius 3, a subset of Fritsch and Carlson's
//! monotonicity region: on each interval where the data are monotone the interpolant
//! is monotone the same way, so no overshoot invents a slope of the other sign, and at
//! a local extremum of the data the tangent is zero. The error is O(h³) for smooth data
//! on a uniform grid away from the ends and from extrema (the tangents are second-order
//! there), O(h²) at worst.
//!
//! Outside [x₀, x_{n−1}] the interpolant holds its end value with zero slope: at an end
//! whose tangent is not zero the first derivative jumps there. Callers that need C¹
//! everywhere keep their arguments inside the knots.
//!
//! Reference: F. N. Fritsch and R. E. Carlson, "Monotone piecewise cubic
//! interpolation", SIAM J. Numer. Anal. 17(2), 238–246 (1980), Eqs. (3)–(5) and the
//! circle of radius 3 of its §4.

use crate::error::InterpError;

/// Fewest knots an interpolant takes.
pub const MIN_KNOTS: usize = 2;

/// A monotone piecewise-cubic interpolant through knots (x_k, y_k).
#[derive(Clone, Debug, PartialEq)]
pub struct MonotoneCubic {
    /// Knots x_k, strictly increasing.
    x: Vec<f64>,
    /// Per interval k the power-form coefficients [y_k, m_k, c₂, c₃] in s = x − x_k.
    pieces: Vec<[f64; 4]>,
    /// Last knot's value and tangent (the right end of the last piece).
    last: [f64; 2],
}

impl MonotoneCubic {
    /// The interpolant through (`x[k]`, `y[k]`); `x` strictly increasing, all finite,
    /// at least [`MIN_KNOTS`] knots.
    pub fn new(x: &[f64], y: &[f64]) -> Result<Self, InterpError> {
        if x.len() != y.len() {
            return Err(InterpError::Lengths {
                knots: x.len(),
                values: y.len(),
            });
        }
        let n = x.len();
        if n < MIN_KNOTS {
            return Err(InterpError::TooFew {
                count: n,
                min: MIN_KNOTS,
            });
        }
        for k in 0..n {
            if !(x[k].is_finite() && y[k].is_finite()) {
                return Err(InterpError::NotFinite { index: k });
            }
            if k > 0 && x[k] <= x[k - 1] {
                return Err(InterpError::NotIncreasing {
                    index: k,
                    previous: x[k - 1],
                    value: x[k],
                });
            }
        }
        let h: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
        let delta: Vec<f64> = (0..n - 1).map(|k| (y[k + 1] - y[k]) / h[k]).collect();
        let mut m = vec![0.0; n];
        m[0] = delta[0];
        m[n - 1] = delta[n - 2];
        for k in 1..n - 1 {
            m[k] = if delta[k - 1] * delta[k] > 0.0 {
                0.5 * (delta[k - 1] + delta[k])
            } else {
                0.0
            };
        }
        for k in 0..n - 1 {
            if delta[k] == 0.0 {
                m[k] = 0.0;
                m[k + 1] = 0.0;
                continue;
            }
            let a = m[k] / delta[k];
            let b = m[k + 1] / delta[k];
            let r2 = a * a + b * b;
            if r2 > 9.0 {
                let tau = 3.0 / r2.sqrt();
                m[k] = tau * a * delta[k];
                m[k + 1] = tau * b * delta[k];
            }
        }
        let pieces = (0..n - 1)
            .map(|k| {
                let c2 = (3.0 * delta[k] - 2.0 * m[k] - m[k + 1]) / h[k];
                let c3 = (m[k] + m[k + 1] - 2.0 * delta[k]) / (h[k] * h[k]);
                [y[k], m[k], c2, c3]
            })
            .collect();
        Ok(MonotoneCubic {
            x: x.to_vec(),
            pieces,
            last: [y[n - 1], m[n - 1]],
        })
    }

    /// The knots x_k.
    pub fn knots(&self) -> &[f64] {
        &self.x
    }

    /// The values y_k at the knots.
    pub fn values(&self) -> impl Iterator<Item = f64> + '_ {
        self.pieces
            .iter()
            .map(|p| p[0])
            .chain(std::iter::once(self.last[0]))
    }

    /// The tangents m_k at the knots, after the limiter.
    pub fn tangents(&self) -> impl Iterator<Item = f64> + '_ {
        self.pieces
            .iter()
            .map(|p| p[1])
            .chain(std::iter::once(self.last[1]))
    }

    /// The piece holding `x` and the offset s = x − x_k, or `None` outside the knots.
    #[inline]
    fn piece(&self, x: f64) -> Option<(&[f64; 4], f64)> {
        let n = self.x.len();
        if !(x >= self.x[0] && x <= self.x[n - 1]) {
            return None;
        }
        // The first knot above x, less one: the interval [x_k, x_{k+1}] with x inside;
        // x = x_{n−1} falls in the last piece.
        let k = self.x.partition_point(|&xk| xk <= x).clamp(1, n - 1) - 1;
        Some((&self.pieces[k], x - self.x[k]))
    }

    /// The interpolant at `x` (the end value outside the knots; NaN for NaN).
    #[inline]
    pub fn eval(&self, x: f64) -> f64 {
        match self.piece(x) {
            Some((c, s)) => c[0] + s * (c[1] + s * (c[2] + s * c[3])),
            None if x.is_nan() => f64::NAN,
            None if x < self.x[0] => self.pieces[0][0],
            None => self.last[0],
        }
    }

    /// The value and its first three derivatives at `x`, [p, p′, p″, p‴] (the third is
    /// the piece's constant; inside a piece all are exact, at a knot the right-hand
    /// piece's; outside the knots [end value, 0, 0, 0]).
    pub fn derivatives(&self, x: f64) -> [f64; 4] {
        match self.piece(x) {
            Some((c, s)) => [
                c[0] + s * (c[1] + s * (c[2] + s * c[3])),
                c[1] + s * (2.0 * c[2] + 3.0 * s * c[3]),
                2.0 * c[2] + 6.0 * s * c[3],
                6.0 * c[3],
            ],
            None => [self.eval(x), 0.0, 0.0, 0.0],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn assert_close(a: f64, b: f64, tol: f64, what: &str) {
        assert!((a - b).abs() <= tol * (1.0 + b.abs()), "{what}: {a} vs {b}");
    }

    #[test]
    fn rejects_bad_knots_naming_the_index() {
        assert_eq!(
            MonotoneCubic::new(&[1.0], &[2.0]),
            Err(InterpError::TooFew { count: 1, min: 2 })
        );
        assert_eq!(
            MonotoneCubic::new(&[0.0, 1.0, 1.0], &[0.0, 1.0, 2.0]),
            Err(InterpError::NotIncreasing {
                index: 2,
                previous: 1.0,
                value: 1.0
            })
        );
        assert_eq!(
            MonotoneCubic::new(&[0.0, 1.0], &[0.0, f64::NAN]),
            Err(InterpError::NotFinite { index: 1 })
        );
        assert_eq!(
            MonotoneCubic::new(&[0.0, 1.0], &[0.0]),
            Err(InterpError::Lengths {
                knots: 2,
                values: 1
            })
        );
    }

    #[test]
    fn reproduces_a_line_exactly_and_holds_the_ends_outside() {
        let x = [0.0, 0.5, 2.0, 2.1, 7.0];
        let y: Vec<f64> = x.iter().map(|v| 3.0 - 0.4 * v).collect();
        let p = MonotoneCubic::new(&x, &y).unwrap();
        for i in 0..=700 {
            let v = i as f64 * 0.01;
            let d = p.derivatives(v);
            assert_close(d[0], 3.0 - 0.4 * v, 1e-14, "value");
            assert_close(d[1], -0.4, 1e-13, "slope");
            assert!(d[2].abs() < 1e-12 && d[3].abs() < 1e-11, "{d:?}");
        }
        assert_eq!(p.eval(-1.0), 3.0);
        assert_close(p.eval(9.0), 3.0 - 0.4 * 7.0, 1e-15, "right end");
        assert_eq!(p.derivatives(9.0)[1], 0.0);
        assert!(p.eval(f64::NAN).is_nan());
    }

    #[test]
    fn reproduces_a_monotone_quadratic_on_the_inner_intervals_of_a_uniform_grid() {
        // On a uniform grid the mean of the two secants is the exact slope of a
        // quadratic at an interior knot; with exact end tangents the Hermite piece is the
        // quadratic itself (α² + β² ≤ 9 here, so the limiter leaves them). The end
        // tangents are the end secants, so only the inner pieces are exact.
        let f = |v: f64| 1.0 + 0.5 * v + 0.1 * v * v;
        let x: Vec<f64> = (0..8).map(|k| k as f64 * 0.75).collect();
        let y: Vec<f64> = x.iter().map(|&v| f(v)).collect();
        let p = MonotoneCubic::new(&x, &y).unwrap();
        for i in 0..=100 {
            let v = x[1] + (x[6] - x[1]) * i as f64 / 100.0;
            assert_close(p.eval(v), f(v), 1e-14, "quadratic");
            assert_close(p.derivatives(v)[1], 0.5 + 0.2 * v, 1e-13, "its slope");
        }
    }

    #[test]
    fn a_step_in_the_data_does_not_overshoot_and_an_extremum_is_flat() {
        // Akima's classic test shape: flat, a jump, flat. A plain spline rings here.
        let x = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0];
        let y = [1.0, 1.0, 1.0, 2.0, 2.0, 2.0];
        let p = MonotoneCubic::new(&x, &y).unwrap();
        for i in 0..=500 {
            let v = i as f64 * 0.01;
            let d = p.derivatives(v);
            assert!((1.0..=2.0).contains(&d[0]) && d[1] >= 0.0, "{v}: {d:?}");
        }
        let hump = MonotoneCubic::new(&[0.0, 1.0, 2.0], &[0.0, 1.0, 0.0]).unwrap();
        assert_eq!(hump.derivatives(1.0)[1], 0.0);
        assert!((0..=200).all(|i| hump.eval(i as f64 * 0.01) <= 1.0));
    }

    #[test]
    fn error_falls_as_the_cube_of_the_spacing_for_a_smooth_law() {
        // A Karwatzki-shaped μ(v) = 0.4 (v + 100)/(5 v + 100) on [10, 120] km/h: halving
        // h divides the error in the interior by about 8 (third order).
        let f = |v: f64| 0.4 * (v + 100.0) / (5.0 * v + 100.0);
        let err = |n: usize| {
            let x: Vec<f64> = (0..=n)
                .map(|k| 10.0 + 110.0 * k as f64 / n as f64)
                .collect();
            let y: Vec<f64> = x.iter().map(|&v| f(v)).collect();
            let p = MonotoneCubic::new(&x, &y).unwrap();
            (0..=1000)
                .map(|i| 30.0 + 70.0 * i as f64 / 1000.0)
                .map(|v| (p.eval(v) - f(v)).abs())
                .fold(0.0, f64::max)
        };
        let (e1, e2, e4) = (err(20), err(40), err(80));
        assert!(e1 < 1e-4, "{e1}");
        let (r1, r2) = (e1 / e2, e2 / e4);
        // Measured 7.1 and 9.2; second order would give 4, fourth 16.
        assert!(
            (5.5..12.0).contains(&r1) && (5.5..12.0).contains(&r2),
            "{r1} {r2}"
        );
    }

    #[test]
    fn first_derivative_is_continuous_at_the_knots() {
        let x = [0.0, 0.3, 1.0, 1.2, 3.0, 4.5];
        let y = [0.5, 0.45, 0.3, 0.29, 0.31, 0.2];
        let p = MonotoneCubic::new(&x, &y).unwrap();
        for &xk in &x[1..x.len() - 1] {
            let e = 1e-9;
            let (l, r) = (p.derivatives(xk - e)[1], p.derivatives(xk + e)[1]);
            assert!((l - r).abs() < 1e-6, "{xk}: {l} vs {r}");
            let fd = (p.eval(xk + e) - p.eval(xk - e)) / (2.0 * e);
            assert!((fd - p.derivatives(xk)[1]).abs() < 1e-5, "{xk}");
        }
    }

    /// Native only: proptest's random source does not build for wasm32.
    #[cfg(not(target_arch = "wasm32"))]
    mod properties {
        use super::*;
        use proptest::prelude::*;

        proptest! {
            #![proptest_config(ProptestConfig::with_cases(256))]

            /// Monotone data never make a non-monotone interpolant, whatever the spacing and
            /// the steps (flat runs included), and every knot is matched.
            #[test]
            fn monotone_data_make_a_monotone_interpolant(
                gaps in prop::collection::vec(1e-3f64..50.0, 2..40),
                steps in prop::collection::vec(prop_oneof![Just(0.0), 0.0f64..1.0, 1e-6f64..1e-3], 40),
                falling in any::<bool>(),
                start in -1.0f64..1.0,
            ) {
                let mut x = vec![0.0];
                for g in &gaps {
                    x.push(x[x.len() - 1] + g);
                }
                let sign = if falling { -1.0 } else { 1.0 };
                let mut y = vec![start];
                for k in 1..x.len() {
                    y.push(y[k - 1] + sign * steps[k - 1]);
                }
                let p = MonotoneCubic::new(&x, &y).unwrap();
                for (k, (&xk, &yk)) in x.iter().zip(&y).enumerate() {
                    prop_assert!((p.eval(xk) - yk).abs() <= 1e-12 * (1.0 + yk.abs()), "knot {k}");
                }
                let (lo, hi) = (x[0], x[x.len() - 1]);
                let mut prev = p.eval(lo);
                for i in 1..=2000 {
                    let v = lo + (hi - lo) * i as f64 / 2000.0;
                    let d = p.derivatives(v);
                    let tol = 1e-12 * (1.0 + d[0].abs());
                    prop_assert!(sign * (d[0] - prev) >= -tol, "value turns at {v}: {prev} then {}", d[0]);
                    prop_assert!(sign * d[1] >= -1e-9 * (1.0 + d[1].abs()), "slope {} at {v}", d[1]);
                    prev = d[0];
                }
            }
        }
    }
}
