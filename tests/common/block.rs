//! The braking block's parameters and friction laws, read from a scenario's keys and
//! written out from the key table's formulas — no brakevib model code — and a fixed
//! sample of random braking stick–slip scenarios.

#![allow(clippy::unwrap_used)] // test code

use study::scenario::{Damping, FrictionSpeed, Material, Scenario, CAST_IRON_K, COMPOSITE_K};

/// μ(v) of the scenario, written out from the key table's formulas.
#[derive(Clone, Copy, Debug)]
pub enum Law {
    /// μ = k1 (T + k2)/(T + k3) · (v + k4)/(v + k5), T [kN], v [km/h].
    Karwatzki {
        k: [f64; 5],
        t_kn: f64,
    },
    Constant(f64),
    /// μ_C + (μ_S − μ_C) exp(−(|v|/v_S)^δ) + μ_v |v|, v [m/s].
    Stribeck {
        mu_c: f64,
        mu_s: f64,
        v_s: f64,
        delta: f64,
        mu_v: f64,
    },
    /// A measured table under Fritsch and Carlson's monotone cubic, v [km/h].
    Table(&'static Hermite),
}

/// Fritsch and Carlson's (1980) interpolant written out in the Hermite basis,
/// independently of brakevib's power form: secants, averaged tangents (zero at a data
/// extremum), the circle of radius 3, and the four basis cubics. Held at its ends.
#[derive(Debug)]
pub struct Hermite {
    x: Vec<f64>,
    y: Vec<f64>,
    m: Vec<f64>,
}

impl Hermite {
    pub fn new(x: &[f64], y: &[f64]) -> Self {
        let n = x.len();
        let d: Vec<f64> = (0..n - 1)
            .map(|i| (y[i + 1] - y[i]) / (x[i + 1] - x[i]))
            .collect();
        let mut m: Vec<f64> = (0..n)
            .map(|i| match i {
                0 => d[0],
                _ if i == n - 1 => d[n - 2],
                _ if d[i - 1].signum() != d[i].signum() || d[i - 1] == 0.0 || d[i] == 0.0 => 0.0,
                _ => (d[i - 1] + d[i]) / 2.0,
            })
            .collect();
        for i in 0..n - 1 {
            if d[i] == 0.0 {
                m[i] = 0.0;
                m[i + 1] = 0.0;
            } else {
                let (a, b) = (m[i] / d[i], m[i + 1] / d[i]);
                let r = a.hypot(b);
                if r > 3.0 {
                    m[i] = 3.0 / r * a * d[i];
                    m[i + 1] = 3.0 / r * b * d[i];
                }
            }
        }
        Hermite {
            x: x.to_vec(),
            y: y.to_vec(),
            m,
        }
    }

    pub fn at(&self, v: f64) -> f64 {
        let n = self.x.len();
        if v <= self.x[0] {
            return self.y[0];
        }
        if v >= self.x[n - 1] {
            return self.y[n - 1];
        }
        let i = (0..n - 1).find(|&i| v <= self.x[i + 1]).unwrap();
        let h = self.x[i + 1] - self.x[i];
        let t = (v - self.x[i]) / h;
        let (t2, t3) = (t * t, t * t * t);
        (2.0 * t3 - 3.0 * t2 + 1.0) * self.y[i]
            + (t3 - 2.0 * t2 + t) * h * self.m[i]
            + (-2.0 * t3 + 3.0 * t2) * self.y[i + 1]
            + (t3 - t2) * h * self.m[i + 1]
    }
}

impl Law {
    /// The scenario's law, the force-dependent ones at `t_kn` [kN].
    pub fn of(s: &Scenario, t_kn: f64) -> Self {
        match s.material {
            Material::CastIron => Law::Karwatzki {
                k: CAST_IRON_K,
                t_kn,
            },
            Material::Composite => Law::Karwatzki {
                k: COMPOSITE_K,
                t_kn,
            },
            Material::Custom => Law::Karwatzki {
                k: s.mu_coefficients,
                t_kn,
            },
            Material::Constant => Law::Constant(s.mu_constant),
            Material::Stribeck => Law::Stribeck {
                mu_c: s.stribeck_mu_coulomb,
                mu_s: s.stribeck_mu_static,
                v_s: s.stribeck_speed_m_s,
                delta: s.stribeck_exponent,
                mu_v: s.stribeck_viscous_s_m,
            },
            // Leaked: a few hundred bytes a table, for as long as the test process runs.
            Material::Table => Law::Table(Box::leak(Box::new(Hermite::new(
                s.mu_table.speeds_kmh(),
                s.mu_table.mus(),
            )))),
            Material::LuGre => unimplemented!("LuGre has a reference of its own (tests/lugre.rs)"),
        }
    }

    pub fn mu(&self, v_m_s: f64) -> f64 {
        let v = v_m_s.abs();
        match *self {
            Law::Karwatzki { k, t_kn } => {
                let v_kmh = 3.6 * v;
                k[0] * (t_kn + k[1]) / (t_kn + k[2]) * (v_kmh + k[3]) / (v_kmh + k[4])
            }
            Law::Constant(mu) => mu,
            Law::Stribeck {
                mu_c,
                mu_s,
                v_s,
                delta,
                mu_v,
            } => mu_c + (mu_s - mu_c) * (-(v / v_s).powf(delta)).exp() + mu_v * v,
            Law::Table(t) => t.at(3.6 * v),
        }
    }
}

/// The block on a braking wheel, from the scenario's keys.
#[derive(Clone, Copy, Debug)]
pub struct Block {
    pub m: f64,
    pub c: f64,
    pub k: f64,
    pub n: f64,
    pub v0: f64,
    pub a: f64,
    pub law: Law,
    pub relative: bool,
    pub mu_static: f64,
}

impl Block {
    pub fn of(s: &Scenario) -> Self {
        let m = s.block_mass_kg;
        let k = s.stiffness_n_m;
        let c = match s.damping {
            Damping::Ratio(z) => 2.0 * z * (k * m).sqrt(),
            Damping::Coefficient(c) => c,
        };
        let t_kn = s.normal_force_kn.unwrap();
        let law = Law::of(s, t_kn);
        Block {
            m,
            c,
            k,
            n: t_kn * 1000.0,
            v0: s.initial_speed_kmh / 3.6,
            a: s.deceleration_m_s2.unwrap(),
            law,
            relative: s.friction_speed == FrictionSpeed::Relative,
            mu_static: s.mu_static_ratio * law.mu(0.0),
        }
    }

    pub fn t_stop(&self) -> f64 {
        self.v0 / self.a
    }

    pub fn v_w(&self, t: f64) -> f64 {
        (self.v0 - self.a * t).max(0.0)
    }

    /// dv_w/dt, taken on the right of the stop.
    pub fn a_w(&self, t: f64) -> f64 {
        if t < self.t_stop() {
            -self.a
        } else {
            0.0
        }
    }

    pub fn reaction(&self, t: f64, y: f64) -> f64 {
        self.m * self.a_w(t) + self.c * self.v_w(t) + self.k * y
    }

    /// The largest force a stick carries at t [N]: μ_s N, or the kinetic μ N read
    /// at v_rel = 0 where that is larger (Filippov's sliding mode: a law that rises
    /// above μ_s, read at the wheel speed, holds the block from both sides).
    pub fn hold_n(&self, t: f64) -> f64 {
        let v_w = self.v_w(t);
        self.mu_static
            .max(self.law.mu(self.friction_speed(v_w, v_w)))
            * self.n
    }

    /// The speed μ is taken at [m/s], at wheel speed `v_w` and block velocity `ydot`.
    pub fn friction_speed(&self, v_w: f64, ydot: f64) -> f64 {
        if self.relative {
            v_w - ydot
        } else {
            v_w
        }
    }
}

/// A small deterministic generator (xorshift64*), so the sample is fixed.
pub struct Rng(pub u64);

impl Rng {
    pub fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn between(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

/// Random braking scenarios with μ at the relative speed, in realistic ranges (masses,
/// stiffnesses, damping, normal forces, speeds and decelerations of tread brakes; every
/// law but LuGre, Stribeck's with its exponent and its viscous rise drawn too), most of
/// which stick and slip; `case` picks the law.
pub fn random_braking(rng: &mut Rng, case: usize) -> Scenario {
    let mut s = Scenario::negative_damping();
    s.block_mass_kg = rng.between(0.5, 5.0);
    s.stiffness_n_m = 10f64.powf(rng.between(5.3, 6.3));
    s.damping = Damping::Ratio(rng.between(0.002, 0.02));
    s.normal_force_kn = Some(rng.between(4.0, 14.0));
    s.initial_speed_kmh = rng.between(15.0, 60.0);
    s.deceleration_m_s2 = Some(rng.between(1.0, 5.0));
    s.mu_static_ratio = if rng.next() < 0.5 {
        1.0
    } else {
        rng.between(1.0, 1.4)
    };
    s.material = match case % 6 {
        0 => Material::CastIron,
        1 => Material::Composite,
        2 => Material::Stribeck,
        3 => Material::Custom,
        4 => Material::Table,
        _ => Material::Constant,
    };
    s.stribeck_mu_coulomb = rng.between(0.2, 0.3);
    s.stribeck_mu_static = rng.between(0.35, 0.45);
    s.stribeck_speed_m_s = rng.between(0.5, 5.0);
    s.mu_coefficients = [
        rng.between(0.02, 0.03),
        CAST_IRON_K[1],
        CAST_IRON_K[2],
        rng.between(50.0, 150.0),
        rng.between(10.0, 30.0),
    ];
    s.mu_table = random_table(rng, 1.2 * s.initial_speed_kmh);
    s.stribeck_exponent = rng.between(1.0, 2.5);
    s.stribeck_viscous_s_m = if rng.next() < 0.5 {
        0.0
    } else {
        rng.between(0.0, 0.03)
    };
    s.mu_constant = rng.between(0.2, 0.45);
    let stop = s.initial_speed_kmh / 3.6 / s.deceleration_m_s2.unwrap();
    s.duration_s = Some((stop + 0.2).min(1.5));
    s
}

/// A dynamometer-like table from 0 to `v_max_kmh`: 5 to 40 points at uneven speeds, a
/// falling curve μ∞ + (μ₀ − μ∞) e^(−v/v_c), and measurement scatter of ±0.004 that
/// makes it rise here and there.
pub fn random_table(rng: &mut Rng, v_max_kmh: f64) -> study::scenario::MuTable {
    let n = 5 + (rng.next() * 36.0) as usize;
    let mut v: Vec<f64> = (0..n - 1).map(|_| rng.between(0.0, v_max_kmh)).collect();
    v.push(0.0);
    v.sort_by(f64::total_cmp);
    v.dedup_by(|a, b| *a - *b < 0.01);
    let (mu_inf, mu_0, v_c) = (
        rng.between(0.12, 0.3),
        rng.between(0.3, 0.45),
        rng.between(5.0, 40.0),
    );
    let mu: Vec<f64> = v
        .iter()
        .map(|&x| mu_inf + (mu_0 - mu_inf) * (-x / v_c).exp() + rng.between(-0.004, 0.004))
        .collect();
    study::scenario::MuTable::new(&v, &mu).unwrap()
}
