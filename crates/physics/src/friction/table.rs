//! A measured μ(v) curve: a table of speeds and friction coefficients, interpolated by a
//! monotone cubic ([`numerics::interp::MonotoneCubic`], Fritsch–Carlson).
//!
//! ```text
//! points (v_k, μ_k), k = 1…n, 3 ≤ n ≤ 1000, 0 ≤ v₁ < v₂ < … [km/h], 0 < μ_k ≤ 2
//! μ(v) = the interpolant at |v| (3.6 |v| km/h for v in m/s); beyond the table's ends
//!        the end value, with zero slope
//! ```
//! The interpolant passes through every point and its slope is continuous inside the
//! table; where the points rise or fall, so does the curve between them, so the slope
//! and with it the negative damping −N dμ/dv come from the data and not from an
//! interpolation's overshoot. A table is measured at one shoe force and does not
//! change with it. Two ways to write one: the key form `v1:mu1,v2:mu2,…` (URL, CLI) and
//! two-column CSV (comma, semicolon, tab or spaces; a first line that is not numbers
//! is a header; `#` starts a comment), as a dynamometer's export gives it.

use std::fmt;
use std::str::FromStr;

use numerics::interp::MonotoneCubic;
use thiserror::Error;

/// Fewest points of a table.
pub const MIN_POINTS: usize = 3;
/// Most points of a table.
pub const MAX_POINTS: usize = 1000;
/// Largest μ a table may hold [-].
pub const MAX_MU: f64 = 2.0;

/// Where in the text a bad entry is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Place {
    /// The n-th `v:mu` pair of the key form (from 1).
    Point(usize),
    /// Line n of a CSV text (from 1).
    Line(usize),
}

impl fmt::Display for Place {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Place::Point(n) => write!(f, "point {n}"),
            Place::Line(n) => write!(f, "line {n}"),
        }
    }
}

/// Why a μ table was refused.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum TableError {
    /// An entry is not two numbers.
    #[error("{place} `{text}`: expected a speed [km/h] and a μ, as {expected}")]
    Syntax {
        /// Where.
        place: Place,
        /// The entry as written.
        text: String,
        /// The form expected there.
        expected: &'static str,
    },
    /// A speed is negative or not finite.
    #[error("{place}: speed {v_kmh} km/h is out of range (≥ 0 km/h)")]
    Speed {
        /// Where.
        place: Place,
        /// The speed [km/h].
        v_kmh: f64,
    },
    /// The speeds do not increase.
    #[error("{place}: speed {v_kmh} km/h does not exceed the previous point's {previous_kmh} km/h (speeds must increase)")]
    NotIncreasing {
        /// Where.
        place: Place,
        /// This speed [km/h].
        v_kmh: f64,
        /// The previous speed [km/h].
        previous_kmh: f64,
    },
    /// A friction coefficient is out of range.
    #[error("{place}: μ = {mu} is out of range (0 < μ ≤ 2)")]
    Mu {
        /// Where.
        place: Place,
        /// The coefficient [-].
        mu: f64,
    },
    /// Too few or too many points.
    #[error("{count} points: a table takes 3 to 1000")]
    Count {
        /// Points given.
        count: usize,
    },
}

/// A measured friction curve: points (v [km/h], μ) and their monotone interpolant.
#[derive(Clone, Debug, PartialEq)]
pub struct MuTable {
    /// Speeds [km/h], strictly increasing from ≥ 0.
    v_kmh: Vec<f64>,
    /// μ at each speed [-], 0 < μ ≤ 2.
    mu: Vec<f64>,
    /// μ(v) over km/h.
    curve: MonotoneCubic,
}

impl MuTable {
    /// The table of points (`v_kmh[k]` [km/h], `mu[k]` [-]), checked; the place of a
    /// bad point is reported as key-form point numbers.
    pub fn new(v_kmh: &[f64], mu: &[f64]) -> Result<Self, TableError> {
        let places: Vec<Place> = (1..=v_kmh.len()).map(Place::Point).collect();
        Self::checked(v_kmh.to_vec(), mu.to_vec(), &places)
    }

    fn checked(v_kmh: Vec<f64>, mu: Vec<f64>, places: &[Place]) -> Result<Self, TableError> {
        if !(MIN_POINTS..=MAX_POINTS).contains(&v_kmh.len()) || v_kmh.len() != mu.len() {
            return Err(TableError::Count { count: v_kmh.len() });
        }
        for k in 0..v_kmh.len() {
            let place = places[k];
            if !(v_kmh[k] >= 0.0 && v_kmh[k].is_finite()) {
                return Err(TableError::Speed {
                    place,
                    v_kmh: v_kmh[k],
                });
            }
            if k > 0 && v_kmh[k] <= v_kmh[k - 1] {
                return Err(TableError::NotIncreasing {
                    place,
                    v_kmh: v_kmh[k],
                    previous_kmh: v_kmh[k - 1],
                });
            }
            if !(mu[k] > 0.0 && mu[k] <= MAX_MU) {
                return Err(TableError::Mu { place, mu: mu[k] });
            }
        }
        // The checks above are the interpolant's own (finite, increasing, ≥ 2 knots).
        let curve = MonotoneCubic::new(&v_kmh, &mu)
            .map_err(|_| TableError::Count { count: v_kmh.len() })?;
        Ok(MuTable { v_kmh, mu, curve })
    }

    /// A table from two-column CSV text: speed [km/h] and μ per line, separated by a
    /// comma, semicolon, tab or spaces; blank lines and `#` comments are skipped, and a
    /// first entry that is not two numbers is taken as a header. A bad line is reported
    /// by its line number.
    pub fn from_csv(text: &str) -> Result<Self, TableError> {
        let (mut v, mut mu, mut places) = (Vec::new(), Vec::new(), Vec::new());
        let mut first = true;
        for (i, raw) in text.lines().enumerate() {
            let line = raw.split('#').next().unwrap_or("").trim();
            if line.is_empty() {
                continue;
            }
            let place = Place::Line(i + 1);
            let fields: Vec<&str> = line
                .split([',', ';', ':', '\t', ' '])
                .map(str::trim)
                .filter(|f| !f.is_empty())
                .collect();
            let pair = match fields.as_slice() {
                [a, b] => a.parse::<f64>().ok().zip(b.parse::<f64>().ok()),
                _ => None,
            };
            match pair {
                Some((a, b)) => {
                    v.push(a);
                    mu.push(b);
                    places.push(place);
                }
                None if first => {}
                None => {
                    return Err(TableError::Syntax {
                        place,
                        text: line.to_owned(),
                        expected: "two columns `speed_kmh, mu`",
                    })
                }
            }
            first = false;
        }
        Self::checked(v, mu, &places)
    }

    /// Speeds of the points [km/h].
    pub fn speeds_kmh(&self) -> &[f64] {
        &self.v_kmh
    }

    /// μ of the points [-].
    pub fn mus(&self) -> &[f64] {
        &self.mu
    }

    /// Highest speed of the table [km/h].
    pub fn max_speed_kmh(&self) -> f64 {
        self.v_kmh[self.v_kmh.len() - 1]
    }

    /// Lowest speed of the table [km/h].
    pub fn min_speed_kmh(&self) -> f64 {
        self.v_kmh[0]
    }

    /// μ [-] at speed `v_m_s` [m/s] (|v| used).
    #[inline]
    pub fn mu(&self, v_m_s: f64) -> f64 {
        self.curve.eval(3.6 * v_m_s.abs())
    }

    /// [μ, dμ/dv, d²μ/dv², d³μ/dv³] in [-, s/m, s²/m², s³/m³] at speed `v_m_s` [m/s]
    /// (|v| used; the piece's exact derivatives, zero beyond the table's ends).
    #[inline]
    pub fn derivatives(&self, v_m_s: f64) -> [f64; 4] {
        let d = self.curve.derivatives(3.6 * v_m_s.abs());
        [d[0], 3.6 * d[1], 3.6 * 3.6 * d[2], 3.6 * 3.6 * 3.6 * d[3]]
    }

    /// All points have the same μ.
    pub fn is_flat(&self) -> bool {
        self.mu.iter().all(|&m| m == self.mu[0])
    }

    /// A table of `n` points sampled from `mu(v_kmh)` at speeds evenly spaced over
    /// [`lo_kmh`, `hi_kmh`] [km/h] (for defaults and tests).
    pub fn sampled(
        mu: impl Fn(f64) -> f64,
        lo_kmh: f64,
        hi_kmh: f64,
        n: usize,
    ) -> Result<Self, TableError> {
        let v: Vec<f64> = (0..n)
            .map(|k| lo_kmh + (hi_kmh - lo_kmh) * k as f64 / (n.max(2) - 1) as f64)
            .collect();
        let m: Vec<f64> = v.iter().map(|&x| mu(x)).collect();
        Self::new(&v, &m)
    }
}

impl FromStr for MuTable {
    type Err = TableError;
    /// The key form `v1:mu1,v2:mu2,…` (speeds in km/h); text with line breaks is read
    /// as CSV ([`MuTable::from_csv`]).
    fn from_str(text: &str) -> Result<Self, TableError> {
        let text = text.trim();
        if text.contains('\n') {
            return Self::from_csv(text);
        }
        let (mut v, mut mu) = (Vec::new(), Vec::new());
        for (i, part) in text.split(',').map(str::trim).enumerate() {
            let syntax = || TableError::Syntax {
                place: Place::Point(i + 1),
                text: part.to_owned(),
                expected: "`v_kmh:mu`",
            };
            let (a, b) = part.split_once(':').ok_or_else(syntax)?;
            v.push(a.trim().parse::<f64>().map_err(|_| syntax())?);
            mu.push(b.trim().parse::<f64>().map_err(|_| syntax())?);
        }
        Self::new(&v, &mu)
    }
}

impl serde::Serialize for MuTable {
    /// As its key form, the text that the URL and the CLI take back.
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

impl fmt::Display for MuTable {
    /// The key form, each number in its shortest round-trip representation.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (k, (v, m)) in self.v_kmh.iter().zip(&self.mu).enumerate() {
            if k > 0 {
                f.write_str(",")?;
            }
            write!(f, "{v}:{m}")?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn key_form_round_trips_and_reads_like_csv() {
        let t: MuTable = "0:0.39, 10:0.3,20:0.25,40:0.18".parse().unwrap();
        assert_eq!(t.to_string(), "0:0.39,10:0.3,20:0.25,40:0.18");
        assert_eq!(t.to_string().parse::<MuTable>().unwrap(), t);
        let csv = "speed_kmh;mu\n0;0.39\n\n10;0.3   # measured twice\n20\t0.25\n40 0.18\n";
        assert_eq!(MuTable::from_csv(csv).unwrap(), t);
        assert_eq!(csv.parse::<MuTable>().unwrap(), t);
        assert_eq!(t.mu(10.0 / 3.6), 0.3);
        assert_eq!(t.mu(-10.0 / 3.6), 0.3);
        assert_eq!(t.mu(100.0), 0.18);
        assert_eq!(t.derivatives(100.0)[1], 0.0);
    }

    #[test]
    fn errors_name_the_bad_point_or_line() {
        let e = |s: &str| s.parse::<MuTable>().unwrap_err().to_string();
        assert_eq!(
            e("0:0.3,10:x,20:0.2"),
            "point 2 `10:x`: expected a speed [km/h] and a μ, as `v_kmh:mu`"
        );
        assert_eq!(
            e("0:0.3,10:0.2,10:0.1"),
            "point 3: speed 10 km/h does not exceed the previous point's 10 km/h (speeds must increase)"
        );
        assert_eq!(
            e("0:0.3,10:2.5,20:0.2"),
            "point 2: μ = 2.5 is out of range (0 < μ ≤ 2)"
        );
        assert_eq!(
            e("0:0.3,10:0,20:0.2"),
            "point 2: μ = 0 is out of range (0 < μ ≤ 2)"
        );
        assert_eq!(
            e("-1:0.3,10:0.2,20:0.2"),
            "point 1: speed -1 km/h is out of range (≥ 0 km/h)"
        );
        assert_eq!(e("0:0.3,10:0.2"), "2 points: a table takes 3 to 1000");
        assert_eq!(
            MuTable::from_csv("v,mu\n0,0.3\n5,0.28\nfive,0.2\n")
                .unwrap_err()
                .to_string(),
            "line 4 `five,0.2`: expected a speed [km/h] and a μ, as two columns `speed_kmh, mu`"
        );
        assert_eq!(
            MuTable::from_csv("0,0.3\n5,0.28,1\n")
                .unwrap_err()
                .to_string(),
            "line 2 `5,0.28,1`: expected a speed [km/h] and a μ, as two columns `speed_kmh, mu`"
        );
        assert_eq!(
            MuTable::from_csv("0,0.3\n5,0.28\n4,0.2\n").unwrap_err().to_string(),
            "line 3: speed 4 km/h does not exceed the previous point's 5 km/h (speeds must increase)"
        );
        let many: String = (0..1001).map(|k| format!("{k},0.3\n")).collect();
        assert_eq!(
            MuTable::from_csv(&many).unwrap_err().to_string(),
            "1001 points: a table takes 3 to 1000"
        );
    }

    #[test]
    fn slope_in_m_s_is_the_interpolant_s_in_km_h_times_3_6() {
        let t: MuTable = "0:0.4,20:0.3,40:0.2,80:0.15".parse().unwrap();
        for v in [0.5, 3.0, 8.0, 15.0] {
            let h = 1e-6;
            let fd = (t.mu(v + h) - t.mu(v - h)) / (2.0 * h);
            assert!((fd - t.derivatives(v)[1]).abs() < 1e-7, "{v}");
            assert!(t.derivatives(v)[1] < 0.0);
        }
    }
}
