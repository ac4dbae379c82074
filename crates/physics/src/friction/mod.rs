//! Friction laws of the brake shoe, paper Eqs. (16), (17) and Fig. 8.
//!
//! ```text
//! Karwatzki:  μ(T, v) = k1 · (T + k2)/(T + k3) · (v + k4)/(v + k5)
//!             T = shoe (normal) force [kN], v = speed [km/h] (|v| is used)
//! cast iron:  0.6 (1.6T+100)/(8T+100) · (v+100)/(5v+100)  = k (0.024, 62.5, 12.5, 100, 20)
//! composite:  0.44 (0.1T+20)/(0.4T+20) · (v+150)/(2v+150) = k (0.055, 200, 50, 150, 75)
//! ```
//! With μ at the relative speed, the slope dμ/dv < 0 acts as a negative damping
//! N |dμ/dv| [N·s/m]: steady sliding is unstable when the block's c is smaller.

use std::sync::Arc;

use serde::Serialize;

pub mod lugre;
pub mod lugre_lab;
pub mod table;
pub use lugre::LuGre;
pub use table::MuTable;

/// At which speed the friction coefficient is evaluated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum FrictionSpeed {
    /// μ at the wheel tread speed: the paper's §5.1 and Eq. (11).
    Wheel,
    /// μ at the relative sliding speed v_rel = v_wheel − ẏ, as Eq. (9) writes it.
    Relative,
}

crate::choice_enum!(FrictionSpeed, [Wheel => "wheel": "wheel speed", Relative => "relative": "relative speed"]);

/// Cast-iron Karwatzki coefficients (k1…k5) equivalent to the paper's Eq. (16).
pub const CAST_IRON_K: [f64; 5] = [0.024, 62.5, 12.5, 100.0, 20.0];
/// Composite Karwatzki coefficients (k1…k5) equivalent to the paper's Eq. (17).
pub const COMPOSITE_K: [f64; 5] = [0.055, 200.0, 50.0, 150.0, 75.0];

/// A friction law μ(T, v).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(rename_all = "kebab-case", tag = "law")]
pub enum FrictionLaw {
    /// Karwatzki form with coefficients k1…k5 (k2, k3 in kN; k4, k5 in km/h).
    Karwatzki {
        /// Coefficients k1…k5.
        k: [f64; 5],
    },
    /// Constant μ.
    Constant {
        /// Coefficient [-].
        mu: f64,
    },
}

/// A law at a fixed shoe force: μ(v) = scale · (v + k4)/(v + k5), v in km/h.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpeedLaw {
    /// Force-dependent factor k1 (T+k2)/(T+k3) [-].
    pub scale: f64,
    /// k4 [km/h].
    pub k4: f64,
    /// k5 [km/h].
    pub k5: f64,
}

impl SpeedLaw {
    /// μ at speed `v_kmh` [km/h] (|v| used).
    #[inline]
    pub fn mu(&self, v_kmh: f64) -> f64 {
        let v = v_kmh.abs();
        self.scale * (v + self.k4) / (v + self.k5)
    }

    /// dμ/d|v| [1/(km/h)].
    #[inline]
    pub fn dmu_dv_kmh(&self, v_kmh: f64) -> f64 {
        let d = v_kmh.abs() + self.k5;
        self.scale * (self.k5 - self.k4) / (d * d)
    }

    /// dμ/d|v| [1/(m/s)] at speed `v_m_s` [m/s].
    #[inline]
    pub fn dmu_dv_m_s(&self, v_m_s: f64) -> f64 {
        3.6 * self.dmu_dv_kmh(3.6 * v_m_s)
    }
}

impl FrictionLaw {
    /// The law at shoe force `t_kn` [kN].
    pub fn at_force(&self, t_kn: f64) -> SpeedLaw {
        match *self {
            FrictionLaw::Karwatzki { k } => SpeedLaw {
                scale: k[0] * (t_kn + k[1]) / (t_kn + k[2]),
                k4: k[3],
                k5: k[4],
            },
            FrictionLaw::Constant { mu } => SpeedLaw {
                scale: mu,
                k4: 1.0,
                k5: 1.0,
            },
        }
    }

    /// μ at shoe force `t_kn` [kN] and speed `v_kmh` [km/h].
    pub fn mu(&self, t_kn: f64, v_kmh: f64) -> f64 {
        self.at_force(t_kn).mu(v_kmh)
    }
}

/// A friction coefficient as a function of a sliding speed.
#[derive(Clone, Debug, PartialEq)]
pub enum FrictionCurve {
    /// Karwatzki's law at a fixed shoe force (speed in km/h inside; this takes m/s).
    Karwatzki(SpeedLaw),
    /// Constant μ [-].
    Constant {
        /// μ [-], ≥ 0.
        mu: f64,
    },
    /// μ_C + (μ_S − μ_C) exp(−(|v|/v_S)^δ) + μ_v |v| (Stribeck's curve with a viscous term).
    Stribeck {
        /// Coulomb level μ_C [-], ≥ 0.
        mu_coulomb: f64,
        /// Level at zero speed μ_S [-], ≥ 0.
        mu_static: f64,
        /// Stribeck speed v_S [m/s], > 0.
        stribeck_speed_m_s: f64,
        /// Exponent δ [-], > 0 (δ ≥ 1 keeps dμ/dv finite at v = 0).
        exponent: f64,
        /// Viscous slope μ_v [s/m], ≥ 0.
        viscous_s_m: f64,
    },
    /// A measured curve: a table of (v [km/h], μ) under its monotone cubic interpolant
    /// ([`table`]); shared, as it may hold a thousand points.
    Table(Arc<MuTable>),
    /// LuGre's dynamic model ([`lugre`]): the block's model integrates its bristle
    /// state; as a curve μ(v) it is its steady state g(|v|) + σ₂ |v|.
    LuGre(LuGre),
}

impl FrictionCurve {
    /// μ [-] at speed `v_m_s` [m/s] (|v| used). Karwatzki's law and a flat one inline
    /// where the right-hand side calls this (the call took 23 instructions, and inlining
    /// saved about 17 of them: 10.46 G → 10.07 G over the stability map's 22.8 M
    /// calls); the other laws are out of line.
    #[inline]
    pub fn mu(&self, v_m_s: f64) -> f64 {
        match *self {
            // 3.6 · v as `block.rs` writes it (same rounding).
            FrictionCurve::Karwatzki(l) => l.mu(3.6 * v_m_s),
            FrictionCurve::Constant { mu } => mu,
            _ => self.mu_out_of_line(v_m_s),
        }
    }

    /// [`FrictionCurve::mu`] of every law.
    #[inline(never)]
    fn mu_out_of_line(&self, v_m_s: f64) -> f64 {
        match *self {
            FrictionCurve::Karwatzki(l) => l.mu(3.6 * v_m_s),
            FrictionCurve::Constant { mu } => mu,
            FrictionCurve::Stribeck {
                mu_coulomb,
                mu_static,
                stribeck_speed_m_s,
                exponent,
                viscous_s_m,
            } => {
                let v = v_m_s.abs();
                mu_coulomb
                    + (mu_static - mu_coulomb) * (-(v / stribeck_speed_m_s).powf(exponent)).exp()
                    + viscous_s_m * v
            }
            FrictionCurve::Table(ref t) => t.mu(v_m_s),
            FrictionCurve::LuGre(ref l) => l.g(v_m_s) + l.sigma2_s_m * v_m_s.abs(),
        }
    }

    /// dμ/d|v| [s/m] at speed `v_m_s` [m/s] (closed form).
    pub fn dmu_dv(&self, v_m_s: f64) -> f64 {
        match *self {
            FrictionCurve::Karwatzki(l) => l.dmu_dv_m_s(v_m_s),
            FrictionCurve::Constant { .. } => 0.0,
            FrictionCurve::Stribeck {
                mu_coulomb,
                mu_static,
                stribeck_speed_m_s,
                exponent,
                viscous_s_m,
            } => {
                let x = v_m_s.abs() / stribeck_speed_m_s;
                -(mu_static - mu_coulomb) * exponent / stribeck_speed_m_s
                    * x.powf(exponent - 1.0)
                    * (-x.powf(exponent)).exp()
                    + viscous_s_m
            }
            FrictionCurve::Table(ref t) => t.derivatives(v_m_s)[1],
            FrictionCurve::LuGre(ref l) => l.dg_dv(v_m_s) + l.sigma2_s_m,
        }
    }
}

/// Speeds a decade at which [`FrictionCurve::rise`] reads the law.
const RISE_SPEEDS_PER_DECADE: u32 = 64;

/// Decades below its top speed down to which [`FrictionCurve::rise`] reads the law.
const RISE_DECADES: u32 = 7;

/// How steeply and how far a law rises with speed over [0, v_max] ([`FrictionCurve::rise`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rise {
    /// The largest dμ/d|v| > 0 [s/m] (0 for a law that never rises).
    pub slope_s_m: f64,
    /// How far μ climbs above the lowest value it had at a lower speed,
    /// max over v of μ(v) − min μ on [0, v] [-].
    pub height: f64,
}

impl Rise {
    /// The speed over which the law makes its rise at its steepest, height / slope
    /// [m/s] (∞ for a law that never rises).
    pub fn speed_m_s(&self) -> f64 {
        if self.slope_s_m > 0.0 {
            self.height / self.slope_s_m
        } else {
            f64::INFINITY
        }
    }
}

impl FrictionCurve {
    /// How the law rises over [0, `v_max_m_s`]: read at standstill and at 64 log-spaced
    /// speeds a decade from 10⁻⁷ v_max up, so that a rise within a Stribeck speed of a
    /// millimetre a second is seen.
    pub fn rise(&self, v_max_m_s: f64) -> Rise {
        let n = RISE_DECADES * RISE_SPEEDS_PER_DECADE;
        let speeds = std::iter::once(0.0).chain((0..=n).map(|i| {
            let decades = f64::from(n - i) / f64::from(RISE_SPEEDS_PER_DECADE);
            v_max_m_s * 10f64.powf(-decades)
        }));
        let mut low = f64::INFINITY;
        speeds.fold(
            Rise {
                slope_s_m: 0.0,
                height: 0.0,
            },
            |r, v| {
                let mu = self.mu(v);
                low = low.min(mu);
                Rise {
                    slope_s_m: r.slope_s_m.max(self.dmu_dv(v)).max(0.0),
                    height: r.height.max(mu - low),
                }
            },
        )
    }
}

impl FrictionCurve {
    /// Speeds [m/s] where μ's second derivative may jump: a table's points (the closed
    /// forms are smooth for v > 0: none).
    pub fn knots_m_s(&self) -> Vec<f64> {
        match self {
            FrictionCurve::Table(t) => t.speeds_kmh().iter().map(|v| v / 3.6).collect(),
            _ => Vec::new(),
        }
    }

    /// LuGre's parameters, if this is its model.
    pub fn lugre(&self) -> Option<&LuGre> {
        match self {
            FrictionCurve::LuGre(l) => Some(l),
            _ => None,
        }
    }

    /// μ does not depend on the speed (a constant law, Karwatzki's with k₄ = k₅, or
    /// Stribeck's with μ_S = μ_C and no viscous term).
    pub fn is_flat(&self) -> bool {
        match *self {
            FrictionCurve::Karwatzki(l) => l.k4 == l.k5 || l.scale == 0.0,
            FrictionCurve::Constant { .. } => true,
            FrictionCurve::Stribeck {
                mu_coulomb,
                mu_static,
                viscous_s_m,
                ..
            } => mu_static == mu_coulomb && viscous_s_m == 0.0,
            FrictionCurve::Table(ref t) => t.is_flat(),
            // The bristles make the force depend on the motion, whatever g is.
            FrictionCurve::LuGre(_) => false,
        }
    }

    /// μ and its first three derivatives with respect to the speed, [μ, dμ/dv, d²μ/dv²,
    /// d³μ/dv³] in [-, s/m, s²/m², s³/m³], at speed `v_m_s` > 0 [m/s] (closed forms; the
    /// Hopf point's type needs the third). For Stribeck's curve with x = v/v_S and
    /// g = exp(−x^δ):
    /// ```text
    /// g'   = −δ x^(δ−1) g
    /// g''  = (δ² x^(2δ−2) − δ(δ−1) x^(δ−2)) g
    /// g''' = (−δ³ x^(3δ−3) + 3δ²(δ−1) x^(2δ−3) − δ(δ−1)(δ−2) x^(δ−3)) g
    /// μ⁽ⁿ⁾ = (μ_S − μ_C) g⁽ⁿ⁾ / v_Sⁿ  (+ μ_v for n = 1)
    /// ```
    /// and for Karwatzki's s (v + k₄)/(v + k₅) (v in km/h, 3.6 per m/s):
    /// μ⁽ⁿ⁾ = s (k₄ − k₅) (−1)ⁿ n! 3.6ⁿ / (3.6 v + k₅)ⁿ⁺¹.
    pub fn derivatives(&self, v_m_s: f64) -> [f64; 4] {
        let v = v_m_s.abs();
        match *self {
            FrictionCurve::Karwatzki(l) => {
                let d = 3.6 * v + l.k5;
                let a = l.scale * (l.k4 - l.k5);
                [
                    self.mu(v),
                    -a * 3.6 / (d * d),
                    2.0 * a * 3.6 * 3.6 / (d * d * d),
                    -6.0 * a * 3.6 * 3.6 * 3.6 / (d * d * d * d),
                ]
            }
            FrictionCurve::Constant { mu } => [mu, 0.0, 0.0, 0.0],
            FrictionCurve::Stribeck {
                mu_coulomb,
                mu_static,
                stribeck_speed_m_s: vs,
                exponent: e,
                viscous_s_m,
            } => {
                let x = v / vs;
                let g = (-x.powf(e)).exp();
                let amp = mu_static - mu_coulomb;
                let g1 = -e * x.powf(e - 1.0) * g;
                let g2 = (e * e * x.powf(2.0 * e - 2.0) - e * (e - 1.0) * x.powf(e - 2.0)) * g;
                let g3 = (-e * e * e * x.powf(3.0 * e - 3.0)
                    + 3.0 * e * e * (e - 1.0) * x.powf(2.0 * e - 3.0)
                    - e * (e - 1.0) * (e - 2.0) * x.powf(e - 3.0))
                    * g;
                [
                    self.mu(v),
                    amp * g1 / vs + viscous_s_m,
                    amp * g2 / (vs * vs),
                    amp * g3 / (vs * vs * vs),
                ]
            }
            FrictionCurve::Table(ref t) => t.derivatives(v),
            FrictionCurve::LuGre(ref l) => l.steady_curve().derivatives(v),
        }
    }
}

impl FrictionCurve {
    /// The first parameter out of its range, as (field, value, range), or `None`.
    /// `min_exponent` is the smallest Stribeck δ the caller accepts (1 where dμ/dv must
    /// stay finite at standstill).
    pub fn out_of_range(&self, min_exponent: f64) -> Option<(&'static str, f64, &'static str)> {
        let checks: Vec<(&'static str, f64, bool, &'static str)> = match *self {
            FrictionCurve::Karwatzki(l) => vec![
                ("friction.scale", l.scale, true, "finite"),
                ("friction.k4_kmh", l.k4, l.k4 > 0.0, "> 0 km/h"),
                ("friction.k5_kmh", l.k5, l.k5 > 0.0, "> 0 km/h"),
            ],
            FrictionCurve::Constant { mu } => vec![("friction.mu", mu, mu >= 0.0, "≥ 0")],
            FrictionCurve::Stribeck {
                mu_coulomb,
                mu_static,
                stribeck_speed_m_s,
                exponent,
                viscous_s_m,
            } => vec![
                ("friction.mu_coulomb", mu_coulomb, mu_coulomb >= 0.0, "≥ 0"),
                ("friction.mu_static", mu_static, mu_static >= 0.0, "≥ 0"),
                (
                    "friction.stribeck_speed_m_s",
                    stribeck_speed_m_s,
                    stribeck_speed_m_s > 0.0,
                    "> 0 m/s",
                ),
                (
                    "friction.exponent",
                    exponent,
                    exponent > 0.0 && exponent >= min_exponent,
                    if min_exponent >= 1.0 {
                        "≥ 1 (below, dμ/dv is infinite at v = 0)"
                    } else {
                        "> 0"
                    },
                ),
                (
                    "friction.viscous_s_m",
                    viscous_s_m,
                    viscous_s_m >= 0.0,
                    "≥ 0 s/m",
                ),
            ],
            // Checked point by point when the table was built.
            FrictionCurve::Table(_) => vec![],
            FrictionCurve::LuGre(ref l) => return l.out_of_range(),
        };
        checks
            .into_iter()
            .find(|(_, v, ok, _)| !(*ok && v.is_finite()))
            .map(|(f, v, _, r)| (f, v, r))
    }
}

/// The paper's Eq. (16), as printed, for checks.
pub fn paper_eq16(t_kn: f64, v_kmh: f64) -> f64 {
    0.6 * (1.6 * t_kn + 100.0) / (8.0 * t_kn + 100.0) * (v_kmh + 100.0) / (5.0 * v_kmh + 100.0)
}

/// The paper's Eq. (17), as printed, for checks.
pub fn paper_eq17(t_kn: f64, v_kmh: f64) -> f64 {
    0.44 * (0.1 * t_kn + 20.0) / (0.4 * t_kn + 20.0) * (v_kmh + 150.0) / (2.0 * v_kmh + 150.0)
}

/// μ and the negative damping along the braking, for the summary and the stability view.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FrictionSummary {
    /// Shoe force used [kN].
    pub normal_force_kn: f64,
    /// μ at the initial speed [-].
    pub mu_start: f64,
    /// μ at standstill [-].
    pub mu_standstill: f64,
    /// The negative damping −N dμ/dv at the initial speed [N·s/m]: positive where μ
    /// falls with speed (with μ at v_rel it takes that much damping away), negative
    /// where it rises (it adds damping). Effective damping: c − this.
    pub negative_damping_start_ns_m: f64,
    /// The negative damping −N dμ/dv at standstill [N·s/m] (signed as above).
    pub negative_damping_standstill_ns_m: f64,
    /// The law over the run's speeds, from standstill up: μ and its slope at each.
    pub curve: Vec<CurvePoint>,
    /// A measured table's own points, (v [km/h], μ [-]) (empty for a closed-form law).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub points: Vec<[f64; 2]>,
}

/// The friction law at one speed.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct CurvePoint {
    /// Speed [km/h].
    pub v_kmh: f64,
    /// μ [-].
    pub mu: f64,
    /// dμ/dv [s/m].
    pub dmu_dv_s_m: f64,
}

/// Points of [`FrictionSummary::curve`].
pub const CURVE_POINTS: usize = 101;

/// The curve `c` at [`CURVE_POINTS`] speeds from standstill to `v_max_kmh` [km/h].
pub fn sampled_curve(c: &FrictionCurve, v_max_kmh: f64) -> Vec<CurvePoint> {
    (0..CURVE_POINTS)
        .map(|i| {
            let v_kmh = v_max_kmh * i as f64 / (CURVE_POINTS - 1) as f64;
            CurvePoint {
                v_kmh,
                mu: c.mu(v_kmh / 3.6),
                // + 0: a flat law gives +0, not −0.
                dmu_dv_s_m: c.dmu_dv(v_kmh / 3.6) + 0.0,
            }
        })
        .collect()
}

impl FrictionSummary {
    /// Summary at shoe force `t_kn` [kN] between `v0_kmh` [km/h] and standstill.
    pub fn new(law: &FrictionLaw, t_kn: f64, v0_kmh: f64) -> Self {
        Self::of_curve(&FrictionCurve::Karwatzki(law.at_force(t_kn)), t_kn, v0_kmh)
    }

    /// Summary of curve `c` under shoe force `t_kn` [kN] between `v0_kmh` [km/h] and
    /// standstill.
    pub fn of_curve(c: &FrictionCurve, t_kn: f64, v0_kmh: f64) -> Self {
        let n = t_kn * 1000.0;
        let v0 = v0_kmh / 3.6;
        FrictionSummary {
            normal_force_kn: t_kn,
            mu_start: c.mu(v0),
            mu_standstill: c.mu(0.0),
            // + 0: a flat law gives +0, not −0.
            negative_damping_start_ns_m: -n * c.dmu_dv(v0) + 0.0,
            negative_damping_standstill_ns_m: -n * c.dmu_dv(0.0) + 0.0,
            curve: sampled_curve(c, 1.1 * v0_kmh.max(1.0)),
            points: match c {
                FrictionCurve::Table(t) => t
                    .speeds_kmh()
                    .iter()
                    .zip(t.mus())
                    .map(|(&v, &m)| [v, m])
                    .collect(),
                _ => Vec::new(),
            },
        }
    }
}

#[cfg(test)]
mod tests;
