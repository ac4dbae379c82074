//! Brake-block model, paper §4–§6, Eqs. (8)–(15).
//!
//! ```text
//! m ÿ + c ẏ + k y = F_u,     F_u = μ(v_s) · N · sgn(v_rel),    y(0) = ẏ(0) = 0
//! v_rel   = v_wheel − ẏ                                         (12)
//! v_wheel = max(v₀ − a t, 0)                                    (13)
//! v_s     = v_wheel   (friction_speed = wheel, the paper's §5.1, Eq. 11)
//!         = v_rel     (friction_speed = relative, Eq. 9)
//! ```
//! The paper's model has no stick phase. While the block slides, sgn(v_rel) = +1 and
//! the right-hand side is smooth; the run ends at the first time v_rel reaches zero,
//! located on the dense output (`sticks = true`, `stick_time_s`). Carrying on past that
//! point would reverse the friction force, which is not what a stuck block feels.
//!
//! With μ at the wheel speed the equation is a linear oscillator under a slowly rising
//! force (no self-excitation). With μ at v_rel, linearising F_u about steady sliding
//! adds −N dμ/dv to the damping: sliding is unstable where c < N |dμ/dv|.

mod departure;
pub mod lugre;
pub mod oscillator;
pub mod stability;
mod stiffness;

pub use departure::Departure;
pub use stiffness::STIFF_RATIO;

use numerics::error::{ModelError, OdeError};
use numerics::ode::{OdeSystem, Options};
use numerics::reference::ReferenceRun;

use crate::friction::{FrictionCurve, FrictionSpeed};
pub use crate::wheel::WheelMotion;

/// The brake block of Eq. (8) in SI units: the one parameter type of every model of it
/// — the stick–slip oscillator ([`oscillator::FrictionOscillator`]), the stability of
/// its sliding ([`stability::StabilityInput`]) and the reference solver.
#[derive(Clone, Debug, PartialEq)]
pub struct Block {
    /// m [kg], > 0.
    pub mass_kg: f64,
    /// c [N·s/m], ≥ 0.
    pub damping_ns_m: f64,
    /// k [N/m], ≥ 0.
    pub stiffness_n_m: f64,
    /// N [N], ≥ 0.
    pub normal_force_n: f64,
    /// μ(v) at this N (speed in m/s).
    pub friction: FrictionCurve,
    /// The wheel tread's motion.
    pub wheel: WheelMotion,
    /// Speed at which μ is evaluated.
    pub speed: FrictionSpeed,
}

impl Block {
    /// Checks each parameter against the range its doc gives; the error names the
    /// field, its unit and its range.
    pub fn validate(&self) -> Result<(), ModelError> {
        ModelError::require("mass_kg", self.mass_kg, self.mass_kg > 0.0, "> 0 kg")?;
        ModelError::require(
            "damping_ns_m",
            self.damping_ns_m,
            self.damping_ns_m >= 0.0,
            "≥ 0 N·s/m",
        )?;
        ModelError::require(
            "stiffness_n_m",
            self.stiffness_n_m,
            self.stiffness_n_m >= 0.0,
            "≥ 0 N/m",
        )?;
        ModelError::require(
            "normal_force_n",
            self.normal_force_n,
            self.normal_force_n >= 0.0,
            "≥ 0 N",
        )?;
        self.wheel.validate()?;
        oscillator::validate_curve(&self.friction)
    }

    /// Wheel tread speed [m/s] at `t_s` [s], Eq. (13).
    #[inline]
    pub fn wheel_speed(&self, t_s: f64) -> f64 {
        self.wheel.speed_m_s(t_s)
    }

    /// Time the wheel stops [s] (∞ for a constant speed).
    pub fn wheel_stop_s(&self) -> f64 {
        self.wheel.stop_s().unwrap_or(f64::INFINITY)
    }

    /// μ [-] and sliding friction force F_u [N] at `t_s` [s] with block velocity `ydot` [m/s].
    #[inline]
    pub fn friction(&self, t_s: f64, ydot: f64) -> (f64, f64) {
        let vw = self.wheel_speed(t_s);
        let vs = match self.speed {
            FrictionSpeed::Wheel => vw,
            FrictionSpeed::Relative => vw - ydot,
        };
        let mu = self.friction.mu(vs);
        (mu, mu * self.normal_force_n)
    }

    /// Undamped natural frequency √(k/m)/2π [Hz].
    pub fn natural_frequency_hz(&self) -> f64 {
        (self.stiffness_n_m / self.mass_kg).sqrt() / std::f64::consts::TAU
    }

    /// Damping ratio ζ = c / (2√(km)) [-].
    pub fn damping_ratio(&self) -> f64 {
        self.damping_ns_m / (2.0 * (self.stiffness_n_m * self.mass_kg).sqrt())
    }

    /// The block's quasi-static velocity ẏ_qs [m/s] at `t_s` [s]: the rate at which the
    /// static deflection F/k follows the friction force as the wheel slows,
    /// ẏ_qs = (dF/dt)/k = −N a μ'(v_wheel)/k (0 once the wheel has stopped). The damping's
    /// lag and the vibration are left out: this is the velocity the block creeps at.
    pub fn quasi_static_velocity(&self, t_s: f64) -> f64 {
        self.quasi_static_with(t_s, |v| self.friction.dmu_dv(v))
    }

    /// [`Block::quasi_static_velocity`] with the law's dμ/d|v| [s/m] given.
    #[inline(always)]
    fn quasi_static_with(&self, t_s: f64, dmu_dv: impl Fn(f64) -> f64) -> f64 {
        let vw = self.wheel_speed(t_s);
        if vw <= 0.0 {
            return 0.0;
        }
        // + 0: a flat law gives +0, not the −0 of a deceleration times a zero slope.
        self.normal_force_n * self.wheel.accel_m_s2(t_s) * dmu_dv(vw) / self.stiffness_n_m + 0.0
    }

    /// The amplitude of the vibration over a record: max_k |ẏ_k − v_qs(t_k)| [m/s] over
    /// the samples (t_k [s], ẏ_k [m/s]) paired in order, 0 for none.
    /// [`Block::quasi_static_velocity`] bit for bit, with the friction law chosen once
    /// instead of at every sample.
    pub fn largest_departure_from_quasi_static(&self, t_s: &[f64], v_m_s: &[f64]) -> f64 {
        t_s.iter()
            .zip(v_m_s)
            .map(|(&t, &v)| self.departure_m_s(t, v))
            .fold(0.0, f64::max)
    }

    /// One sample's |ẏ − v_qs(t)| [m/s] at `t_s` [s], ẏ = `v_m_s` [m/s]
    /// ([`Block::quasi_static_velocity`] bit for bit, the common laws' slope inlined).
    #[inline(always)]
    pub fn departure_m_s(&self, t_s: f64, v_m_s: f64) -> f64 {
        let v_qs = match &self.friction {
            FrictionCurve::Karwatzki(l) => self.quasi_static_with(t_s, |v| l.dmu_dv_m_s(v)),
            FrictionCurve::Constant { .. } => self.quasi_static_with(t_s, |_| 0.0),
            other => self.quasi_static_with(t_s, |v| other.dmu_dv(v)),
        };
        (v_m_s - v_qs).abs()
    }

    /// The eigenvalues (re, im) [1/s] of the free block, m λ² + c λ + k = 0.
    pub fn eigenvalues(&self) -> [(f64, f64); 2] {
        let w = (self.stiffness_n_m / self.mass_kg).sqrt();
        let z = self.damping_ratio();
        if z < 1.0 {
            let wd = w * (1.0 - z * z).sqrt();
            [(-z * w, wd), (-z * w, -wd)]
        } else {
            let r = (z * z - 1.0).sqrt();
            [(-w * (z - r), 0.0), (-w * (z + r), 0.0)]
        }
    }
}

/// The block's free vibration as the velocity record shows it: the envelope of the
/// oscillation of ẏ, fitted from its extrema.
///
/// ```text
/// a_j = |ẏ(e_{j+1}) − ẏ(e_j)| / 2    half the swing between successive extrema
/// ln a_j ≈ ln a₀ + σ t_j               least squares over the swings above 10⁻³ of the largest
/// τ = −1/σ  (σ < 0),   f = 1 / (2 · mean spacing of the extrema)
/// ```
/// For the paper's block the brake force is applied as a step at t = 0, so this is the
/// start-up ring-down: a₀ is its real amplitude (≈ 1.9 m/s for the paper preset), while
/// the Hann-windowed spectrum, whose window is nearly zero in the first τ, sees almost
/// none of it.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct RingDown {
    /// Amplitude of ẏ's oscillation at t = 0 from the fitted envelope, a₀ [m/s].
    pub initial_amplitude_m_s: f64,
    /// Largest measured half swing of ẏ [m/s].
    pub largest_swing_m_s: f64,
    /// Fitted envelope rate σ [1/s]: negative decays, positive grows.
    pub envelope_rate_1_s: f64,
    /// Measured decay time τ = −1/σ [s]; `None` if the envelope does not decay.
    pub decay_time_s: Option<f64>,
    /// The model's rate σ₀ [1/s]: max Re λ of steady sliding at the start, the friction
    /// slope included (−(c + N dμ/dv)/(2m) when underdamped; −ζω with μ at the wheel
    /// speed).
    pub model_rate_1_s: f64,
    /// The model's decay time −1/σ₀ [s]; `None` where σ₀ ≥ 0 (sliding does not decay).
    pub decay_time_model_s: Option<f64>,
    /// Frequency of the swings [Hz].
    pub frequency_hz: f64,
    /// Half swings in the fit [-].
    pub swings: usize,
}

/// Fewest half swings [`ring_down`] fits.
pub const RING_DOWN_MIN_SWINGS: usize = 4;

/// Measures the oscillation envelope of `ydot_m_s` sampled at `t_s` (see [`RingDown`]),
/// beside the model's rate `model_rate_1_s` [1/s]; `None` if it has fewer than
/// [`RING_DOWN_MIN_SWINGS`] clear swings.
pub fn ring_down(t_s: &[f64], ydot_m_s: &[f64], model_rate_1_s: f64) -> Option<RingDown> {
    let v = ydot_m_s;
    let n = v.len().min(t_s.len());
    if n < 3 {
        return None;
    }
    let scale = v.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    let noise = 1e-9 * scale + 1e-15;
    let mut ext: Vec<usize> = Vec::new();
    for i in 1..n - 1 {
        let (d0, d1) = (v[i] - v[i - 1], v[i + 1] - v[i]);
        if d0 != 0.0 && d0 * d1 <= 0.0 {
            ext.push(i);
        }
    }
    let swings: Vec<(f64, f64)> = ext
        .windows(2)
        .map(|w| {
            (
                0.5 * (t_s[w[0]] + t_s[w[1]]),
                0.5 * (v[w[1]] - v[w[0]]).abs(),
            )
        })
        .collect();
    let largest = swings.iter().fold(0.0f64, |a, s| a.max(s.1));
    if !(largest > noise) {
        return None;
    }
    // The swings from the start while they stay above 10⁻³ of the largest.
    let fit: Vec<(f64, f64)> = swings
        .iter()
        .copied()
        .take_while(|s| s.1 >= 1e-3 * largest && s.1 > noise)
        .collect();
    if fit.len() < RING_DOWN_MIN_SWINGS {
        return None;
    }
    let k = fit.len() as f64;
    let (st, sy) = fit
        .iter()
        .fold((0.0, 0.0), |(a, b), (t, y)| (a + t, b + y.ln()));
    let (mt, my) = (st / k, sy / k);
    let (sxy, sxx) = fit.iter().fold((0.0, 0.0), |(a, b), (t, y)| {
        (a + (t - mt) * (y.ln() - my), b + (t - mt) * (t - mt))
    });
    if !(sxx > 0.0) {
        return None;
    }
    let sigma = sxy / sxx;
    let ln_a0 = my - sigma * mt;
    let span = fit[fit.len() - 1].0 - fit[0].0;
    Some(RingDown {
        initial_amplitude_m_s: ln_a0.exp(),
        largest_swing_m_s: largest,
        envelope_rate_1_s: sigma,
        decay_time_s: (sigma < 0.0).then(|| -1.0 / sigma),
        model_rate_1_s,
        decay_time_model_s: (model_rate_1_s < 0.0).then(|| -1.0 / model_rate_1_s),
        frequency_hz: (fit.len() - 1) as f64 / (2.0 * span),
        swings: fit.len(),
    })
}

impl OdeSystem for Block {
    fn dim(&self) -> usize {
        2
    }

    #[inline]
    fn rhs(&self, t: f64, y: &[f64], dydt: &mut [f64]) {
        let (_, f) = self.friction(t, y[1]);
        dydt[0] = y[1];
        // 1/m does not depend on the state, so the division leaves the stages'
        // dependency chain (it is what bounds the speed of a 2-state RK step).
        let inv_m = 1.0 / self.mass_kg;
        dydt[1] = (f - self.damping_ns_m * y[1] - self.stiffness_n_m * y[0]) * inv_m;
    }
}

/// The block on the numerics' reference solver ([`numerics::reference`]): the paper's
/// model, stopping at the first v_rel = 0, kept to check the event driver's
/// [`oscillator::FrictionOscillator`] with `Contact::StopAtStick` against, bit for bit.
/// A block that starts at v_rel = 0 (the wheel at rest) stops at t = 0.
pub fn reference_run(
    m: &Block,
    duration_s: f64,
    sample_rate_hz: f64,
    opts: &Options,
) -> Result<ReferenceRun, OdeError> {
    if m.wheel_speed(0.0) <= 0.0 {
        return Ok(ReferenceRun {
            t_s: vec![0.0],
            states: vec![vec![0.0], vec![0.0]],
            root_s: Some(0.0),
            end_time_s: 0.0,
            stats: Default::default(),
        });
    }
    let kinks: Vec<f64> = m.wheel.stop_s().into_iter().collect();
    numerics::reference::simulate_to_root(
        m,
        &[0.0, 0.0],
        &kinks,
        duration_s,
        sample_rate_hz,
        opts,
        1,
        -1.0,
        |t| m.wheel_speed(t),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::friction::FrictionLaw;

    fn constant_force_model(c: f64) -> Block {
        Block {
            mass_kg: 1.3177,
            damping_ns_m: c,
            stiffness_n_m: 6.604e5,
            normal_force_n: 1000.0,
            friction: FrictionCurve::Karwatzki(FrictionLaw::Constant { mu: 0.3 }.at_force(1.0)),
            wheel: WheelMotion::Braking {
                v0_m_s: 11.11,
                deceleration_m_s2: 3.92,
            },
            speed: FrictionSpeed::Wheel,
        }
    }

    #[test]
    fn step_response_matches_the_closed_form_damped_oscillator() {
        // Constant μ: m ÿ + c ẏ + k y = F, y(0) = ẏ(0) = 0 ⇒ y = F/k (1 − e^{−ζωt}(cos ω_d t + ζ/√(1−ζ²) sin ω_d t)).
        let m = constant_force_model(2.0 * 0.05 * (6.604e5f64 * 1.3177).sqrt());
        let opts = Options {
            rtol: 1e-10,
            atol: 1e-13,
            ..Options::default()
        };
        let motion = reference_run(&m, 0.5, 20_000.0, &opts).unwrap();
        let w = (m.stiffness_n_m / m.mass_kg).sqrt();
        let z = m.damping_ratio();
        let wd = w * (1.0 - z * z).sqrt();
        let f = 0.3 * 1000.0;
        let mut worst: f64 = 0.0;
        for (i, &t) in motion.t_s.iter().enumerate() {
            let e = (-z * w * t).exp();
            let y = f / m.stiffness_n_m
                * (1.0 - e * ((wd * t).cos() + z / (1.0 - z * z).sqrt() * (wd * t).sin()));
            let v = f / m.stiffness_n_m * e * (w / (1.0 - z * z).sqrt()) * (wd * t).sin();
            worst = worst.max((motion.states[0][i] - y).abs() / (f / m.stiffness_n_m));
            worst = worst.max((motion.states[1][i] - v).abs() / (f / m.stiffness_n_m * w));
        }
        assert!(worst < 1e-7, "worst relative deviation {worst:e}");
        assert!(motion.root_s.is_none());
        assert_eq!(motion.t_s.len(), 10_000);
    }

    #[test]
    fn undamped_oscillator_sticks_when_block_velocity_reaches_the_wheel_speed() {
        // Wheel slowed to 0.2 m/s; the step response's peak velocity F/(k)·ω ≈ 0.32 m/s
        // exceeds it, so v_rel = 0 at the first t with ẏ(t) = v_wheel(t).
        let mut m = constant_force_model(0.0);
        m.wheel = WheelMotion::Braking {
            v0_m_s: 0.2,
            deceleration_m_s2: 0.0001,
        };
        let motion = reference_run(
            &m,
            0.1,
            10_000.0,
            &Options {
                rtol: 1e-10,
                atol: 1e-13,
                ..Options::default()
            },
        )
        .unwrap();
        let ts = motion.root_s.unwrap();
        // Closed form: ẏ = (F/k) ω sin ωt; solve (F/k) ω sin ωt = v_w(t) near the start.
        let w = (m.stiffness_n_m / m.mass_kg).sqrt();
        let amp = 0.3 * 1000.0 / m.stiffness_n_m * w;
        let g = |t: f64| m.wheel_speed(t) - amp * (w * t).sin();
        assert!(g(ts).abs() < 1e-7, "g(stick) = {}", g(ts));
        assert!(ts < std::f64::consts::PI / (2.0 * w));
        assert!(motion.t_s.last().copied().unwrap_or(0.0) <= ts);
    }

    #[test]
    fn ring_down_measures_the_closed_form_envelope() {
        // Constant μ, ζ = 0.02: ẏ = (F/k) ω/√(1−ζ²) e^{−ζωt} sin ω_d t exactly.
        let k = 6.604e5f64;
        let m = constant_force_model(2.0 * 0.02 * (k * 1.3177).sqrt());
        let motion = reference_run(
            &m,
            0.5,
            10_000.0,
            &Options {
                rtol: 1e-9,
                atol: 1e-12,
                ..Options::default()
            },
        )
        .unwrap();
        let w = (k / m.mass_kg).sqrt();
        let z = m.damping_ratio();
        let rd = ring_down(&motion.t_s, &motion.states[1], -z * w).unwrap();
        let a0 = 300.0 / k * w / (1.0 - z * z).sqrt();
        let tau = 1.0 / (z * w);
        assert!(
            (rd.decay_time_s.unwrap() / tau - 1.0).abs() < 0.01,
            "{rd:?} τ = {tau}"
        );
        assert!((rd.decay_time_model_s.unwrap() - tau).abs() < 1e-12);
        assert!(
            (rd.initial_amplitude_m_s / a0 - 1.0).abs() < 0.01,
            "{rd:?} a0 = {a0}"
        );
        let fd = w * (1.0 - z * z).sqrt() / std::f64::consts::TAU;
        assert!(
            (rd.frequency_hz / fd - 1.0).abs() < 0.002,
            "{} vs {fd}",
            rd.frequency_hz
        );
        // No damping: no decay time.
        let m0 = constant_force_model(0.0);
        let motion = reference_run(&m0, 0.2, 10_000.0, &Options::default()).unwrap();
        let rd = ring_down(&motion.t_s, &motion.states[1], 0.0).unwrap();
        assert!(rd.envelope_rate_1_s.abs() < 0.5, "{rd:?}");
        assert!(rd.decay_time_model_s.is_none());
    }

    #[test]
    fn quasi_static_velocity_is_the_rate_of_the_static_deflection() {
        let mut m = constant_force_model(1.0);
        m.friction = FrictionCurve::Karwatzki(
            FrictionLaw::Karwatzki {
                k: crate::friction::CAST_IRON_K,
            }
            .at_force(9.5147),
        );
        m.normal_force_n = 9514.7;
        // Central difference of F(v_wheel(t))/k.
        let t = 1.0;
        let f = |t: f64| m.friction.mu(m.wheel_speed(t)) * m.normal_force_n / m.stiffness_n_m;
        let fd = (f(t + 1e-5) - f(t - 1e-5)) / 2e-5;
        assert!((m.quasi_static_velocity(t) / fd - 1.0).abs() < 1e-6);
        assert_eq!(m.quasi_static_velocity(10.0), 0.0);
    }

    #[test]
    fn the_record_s_departure_is_the_per_sample_quasi_static_fold_bit_for_bit() {
        // Karwatzki's law, a flat one and Stribeck's curve (the general branch), over
        // a record that runs past the wheel's stop.
        let laws = [
            FrictionCurve::Karwatzki(
                FrictionLaw::Karwatzki {
                    k: crate::friction::CAST_IRON_K,
                }
                .at_force(9.5147),
            ),
            FrictionCurve::Constant { mu: 0.35 },
            FrictionCurve::Stribeck {
                mu_coulomb: 0.3,
                mu_static: 0.45,
                stribeck_speed_m_s: 0.8,
                exponent: 1.5,
                viscous_s_m: 0.002,
            },
        ];
        let t: Vec<f64> = (0..40_000).map(|k| k as f64 * 1e-4).collect();
        let v: Vec<f64> = t
            .iter()
            .map(|&t| 1e-3 * (900.0 * t).sin() * (-t).exp())
            .collect();
        for friction in laws {
            let m = Block {
                friction,
                normal_force_n: 9514.7,
                ..constant_force_model(2.0)
            };
            let per_sample = t
                .iter()
                .zip(&v)
                .map(|(&t, &v)| (v - m.quasi_static_velocity(t)).abs())
                .fold(0.0, f64::max);
            let got = m.largest_departure_from_quasi_static(&t, &v);
            assert_eq!(got.to_bits(), per_sample.to_bits(), "{:?}", m.friction);
            assert!(got > 0.0);
        }
        assert_eq!(
            constant_force_model(1.0).largest_departure_from_quasi_static(&[], &[]),
            0.0
        );
    }

    #[test]
    fn starting_at_standstill_sticks_at_zero() {
        let mut m = constant_force_model(1.0);
        m.wheel = WheelMotion::Braking {
            v0_m_s: 0.0,
            deceleration_m_s2: 3.92,
        };
        let motion = reference_run(&m, 1.0, 1000.0, &Options::default()).unwrap();
        assert_eq!(motion.root_s, Some(0.0));
    }
}
