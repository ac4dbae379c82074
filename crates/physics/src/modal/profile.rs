//! The compensator's profile along its axis: cylindrical segments from the fixed end,
//! each plain or threaded. The beam and the solid model take the same profile.
//!
//! Text form (the `compensator_segments` key): comma-separated `DxL` pairs in mm, a
//! threaded segment with its pitch after `t`, for example `30x120,24x170t3` — a 30 mm
//! plain segment 120 mm long, then an M24 × 3 thread 170 mm long. An empty text is the
//! plain rod of `compensator_diameter_mm` × `compensator_length_mm`.
//!
//! A threaded segment of major diameter d and pitch P (ISO 68-1 basic profile, external
//! thread):
//!
//! ```text
//! root (minor) diameter  d₃ = d − 1.226869 P     → stiffness (A, I, J)
//! mass diameter          d_m = (d + d₃) / 2      → mass and rotary inertia
//! ```
//! The root diameter for the stiffness is the usual conservative choice for a threaded
//! shank (VDI 2230 uses the stress cross-section, a little larger); the mean for the
//! mass keeps the thread's material, half of the flank volume, on the rod.

use std::fmt;
use std::str::FromStr;

use serde::Serialize;

/// Factor of the pitch between the major and the root diameter of an ISO external
/// thread, d₃ = d − 1.226869·P (ISO 68-1: H = 0.866025 P, d₃ = d − 17/12·H).
pub const ROOT_DIAMETER_PER_PITCH: f64 = 17.0 / 12.0 * 0.866_025_403_784_438_6;

/// Allowed segment diameter [mm].
pub const DIAMETER_RANGE_MM: (f64, f64) = (1.0, 200.0);
/// Allowed segment length [mm].
pub const LENGTH_RANGE_MM: (f64, f64) = (1.0, 3000.0);
/// Most segments in a profile.
pub const MAX_SEGMENTS: usize = 16;

/// One cylindrical segment of the rod.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Segment {
    /// Outer (major) diameter d [mm], 1 ≤ d ≤ 200.
    pub diameter_mm: f64,
    /// Length along the axis [mm], 1 ≤ L ≤ 3000.
    pub length_mm: f64,
    /// Thread pitch P [mm] if the segment is threaded; 0 < P, root diameter ≥ 0.5 d.
    pub thread_pitch_mm: Option<f64>,
}

impl Segment {
    /// A plain segment.
    pub fn plain(diameter_mm: f64, length_mm: f64) -> Self {
        Segment {
            diameter_mm,
            length_mm,
            thread_pitch_mm: None,
        }
    }
    /// Diameter that carries the load [mm]: the root diameter d₃ of a thread, else d.
    pub fn stiffness_diameter_mm(&self) -> f64 {
        match self.thread_pitch_mm {
            Some(p) => self.diameter_mm - ROOT_DIAMETER_PER_PITCH * p,
            None => self.diameter_mm,
        }
    }
    /// Diameter whose cross-section carries the mass [mm]: (d + d₃)/2 of a thread, else d.
    pub fn mass_diameter_mm(&self) -> f64 {
        0.5 * (self.diameter_mm + self.stiffness_diameter_mm())
    }
}

/// Why a profile text was refused.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ProfileError {
    /// A segment is not `DxL` or `DxLtP`.
    #[error("segment {index} `{text}` is not DxL or DxLtP (diameter × length [mm], thread pitch [mm]), e.g. 30x120 or 24x170t3")]
    Syntax {
        /// 1-based segment index.
        index: usize,
        /// The segment's text.
        text: String,
    },
    /// A number is outside its range.
    #[error("segment {index}: {quantity} = {value} mm is out of range: it must be in {range}")]
    OutOfRange {
        /// 1-based segment index.
        index: usize,
        /// Which quantity ("diameter", "length", "thread pitch").
        quantity: &'static str,
        /// The value [mm].
        value: f64,
        /// The allowed range, with unit.
        range: String,
    },
    /// Too many segments.
    #[error("{count} segments: at most {MAX_SEGMENTS} are allowed")]
    TooMany {
        /// Segments given.
        count: usize,
    },
}

/// The rod's segments from the fixed end; empty = the plain rod of the scenario.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
#[serde(transparent)]
pub struct Segments(pub Vec<Segment>);

impl Segments {
    /// Whether no segments are given (the plain rod).
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
    /// The segments to model: these, or one plain segment of `diameter_mm` × `length_mm`.
    pub fn or_plain(&self, diameter_mm: f64, length_mm: f64) -> Vec<Segment> {
        if self.0.is_empty() {
            vec![Segment::plain(diameter_mm, length_mm)]
        } else {
            self.0.clone()
        }
    }
    /// Total length [mm].
    pub fn length_mm(&self) -> f64 {
        self.0.iter().map(|s| s.length_mm).sum()
    }
}

fn in_range(
    index: usize,
    quantity: &'static str,
    value: f64,
    (lo, hi): (f64, f64),
) -> Result<f64, ProfileError> {
    if value.is_finite() && (lo..=hi).contains(&value) {
        Ok(value)
    } else {
        Err(ProfileError::OutOfRange {
            index,
            quantity,
            value,
            range: format!("[{lo}, {hi}] mm"),
        })
    }
}

impl FromStr for Segments {
    type Err = ProfileError;
    fn from_str(text: &str) -> Result<Self, ProfileError> {
        let text = text.trim();
        if text.is_empty() {
            return Ok(Segments::default());
        }
        let parts: Vec<&str> = text.split(',').map(str::trim).collect();
        if parts.len() > MAX_SEGMENTS {
            return Err(ProfileError::TooMany { count: parts.len() });
        }
        let mut out = Vec::with_capacity(parts.len());
        for (i, part) in parts.iter().enumerate() {
            let index = i + 1;
            let syntax = || ProfileError::Syntax {
                index,
                text: part.to_string(),
            };
            let lower = part.to_ascii_lowercase();
            let (d, rest) = lower.split_once('x').ok_or_else(syntax)?;
            let (l, p) = match rest.split_once('t') {
                Some((l, p)) => (l, Some(p)),
                None => (rest, None),
            };
            let num = |s: &str| s.trim().parse::<f64>().map_err(|_| syntax());
            let diameter_mm = in_range(index, "diameter", num(d)?, DIAMETER_RANGE_MM)?;
            let length_mm = in_range(index, "length", num(l)?, LENGTH_RANGE_MM)?;
            let thread_pitch_mm = match p {
                Some(p) => {
                    // The root diameter must keep at least half the major diameter.
                    let max_pitch = 0.5 * diameter_mm / ROOT_DIAMETER_PER_PITCH;
                    Some(in_range(
                        index,
                        "thread pitch",
                        num(p)?,
                        (0.05, (max_pitch * 1000.0).floor() / 1000.0),
                    )?)
                }
                None => None,
            };
            out.push(Segment {
                diameter_mm,
                length_mm,
                thread_pitch_mm,
            });
        }
        Ok(Segments(out))
    }
}

impl fmt::Display for Segments {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, s) in self.0.iter().enumerate() {
            if i > 0 {
                f.write_str(",")?;
            }
            write!(f, "{}x{}", s.diameter_mm, s.length_mm)?;
            if let Some(p) = s.thread_pitch_mm {
                write!(f, "t{p}")?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_plain_and_threaded_segments_and_prints_them_back() {
        let s: Segments = "30x120, 24X170t3".parse().unwrap();
        assert_eq!(
            s.0,
            vec![
                Segment::plain(30.0, 120.0),
                Segment {
                    diameter_mm: 24.0,
                    length_mm: 170.0,
                    thread_pitch_mm: Some(3.0)
                }
            ]
        );
        assert_eq!(s.to_string(), "30x120,24x170t3");
        assert_eq!(s.to_string().parse::<Segments>().unwrap(), s);
        assert_eq!(s.length_mm(), 290.0);
    }

    #[test]
    fn thread_diameters_follow_iso_68_1() {
        // M24 × 3: d₃ = 20.319 mm (ISO 724 table), so d_m = 22.160 mm.
        let t = Segment {
            diameter_mm: 24.0,
            length_mm: 10.0,
            thread_pitch_mm: Some(3.0),
        };
        assert!((t.stiffness_diameter_mm() - 20.319).abs() < 1e-3);
        assert!((t.mass_diameter_mm() - 22.1595).abs() < 1e-3);
        let p = Segment::plain(24.0, 10.0);
        assert_eq!(p.stiffness_diameter_mm(), 24.0);
        assert_eq!(p.mass_diameter_mm(), 24.0);
    }

    #[test]
    fn empty_text_is_the_plain_rod() {
        let s: Segments = " ".parse().unwrap();
        assert!(s.is_empty());
        assert_eq!(s.or_plain(30.0, 290.0), vec![Segment::plain(30.0, 290.0)]);
    }

    #[test]
    fn refusals_name_the_segment_and_the_range() {
        let e = "30x120,24".parse::<Segments>().unwrap_err();
        assert_eq!(
            e,
            ProfileError::Syntax {
                index: 2,
                text: "24".into()
            }
        );
        let e = "30x0.5".parse::<Segments>().unwrap_err();
        assert!(e.to_string().contains("segment 1: length = 0.5 mm"), "{e}");
        let e = "10x50t5".parse::<Segments>().unwrap_err();
        assert!(e.to_string().contains("thread pitch"), "{e}");
        let many = ["10x10"; MAX_SEGMENTS + 1].join(",");
        assert_eq!(
            many.parse::<Segments>().unwrap_err(),
            ProfileError::TooMany {
                count: MAX_SEGMENTS + 1
            }
        );
        assert!("axb".parse::<Segments>().is_err());
        assert!("NaNx10".parse::<Segments>().is_err());
    }
}
