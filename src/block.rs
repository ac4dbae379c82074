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

use crate::error::OdeError;
use crate::friction::FrictionCurve;
use crate::friction::FrictionSpeed;
use crate::ode::{self, Control, DenseStep, OdeSystem, Options, Stats};

/// Motion of the surface the block rubs on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum WheelMotion {
    /// v_w = max(v₀ − a t, 0): a braked wheel.
    Braking {
        /// v₀ [m/s], ≥ 0.
        v0_m_s: f64,
        /// a [m/s²], ≥ 0.
        deceleration_m_s2: f64,
    },
    /// v_w = v₀: a belt at constant speed.
    Constant {
        /// v₀ [m/s], ≥ 0.
        v_m_s: f64,
    },
}

impl WheelMotion {
    /// Surface speed v_w [m/s] at `t_s` [s].
    #[inline]
    pub fn speed_m_s(&self, t_s: f64) -> f64 {
        match *self {
            WheelMotion::Braking {
                v0_m_s,
                deceleration_m_s2,
            } => (v0_m_s - deceleration_m_s2 * t_s).max(0.0),
            WheelMotion::Constant { v_m_s } => v_m_s,
        }
    }

    /// dv_w/dt [m/s²] at `t_s` [s] (0 from the stop on).
    #[inline]
    pub fn accel_m_s2(&self, t_s: f64) -> f64 {
        match *self {
            WheelMotion::Braking {
                v0_m_s,
                deceleration_m_s2,
            } if v0_m_s - deceleration_m_s2 * t_s > 0.0 => -deceleration_m_s2,
            _ => 0.0,
        }
    }

    /// Checks the speeds and the deceleration (finite, ≥ 0), naming the field.
    pub fn validate(&self) -> Result<(), crate::error::ModelError> {
        use crate::error::ModelError;
        match *self {
            WheelMotion::Braking {
                v0_m_s,
                deceleration_m_s2,
            } => {
                ModelError::require("wheel.v0_m_s", v0_m_s, v0_m_s >= 0.0, "≥ 0 m/s")?;
                ModelError::require(
                    "wheel.deceleration_m_s2",
                    deceleration_m_s2,
                    deceleration_m_s2 >= 0.0,
                    "≥ 0 m/s²",
                )
            }
            WheelMotion::Constant { v_m_s } => {
                ModelError::require("wheel.v_m_s", v_m_s, v_m_s >= 0.0, "≥ 0 m/s")
            }
        }
    }

    /// Time the surface stops [s], if it does.
    pub fn stop_s(&self) -> Option<f64> {
        match *self {
            WheelMotion::Braking {
                v0_m_s,
                deceleration_m_s2,
            } if deceleration_m_s2 > 0.0 => Some(v0_m_s / deceleration_m_s2),
            _ => None,
        }
    }
}

/// Parameters of Eq. (8) in SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BlockModel {
    /// m [kg].
    pub mass_kg: f64,
    /// c [N·s/m].
    pub damping_ns_m: f64,
    /// k [N/m].
    pub stiffness_n_m: f64,
    /// N [N].
    pub normal_force_n: f64,
    /// μ(v) at this N (speed in m/s).
    pub law: FrictionCurve,
    /// The wheel tread's motion.
    pub wheel: WheelMotion,
    /// Speed at which μ is evaluated.
    pub speed: FrictionSpeed,
}

impl BlockModel {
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
        let mu = self.law.mu(vs);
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
        let vw = self.wheel_speed(t_s);
        if vw <= 0.0 {
            return 0.0;
        }
        // + 0: a flat law gives +0, not the −0 of a deceleration times a zero slope.
        self.normal_force_n * self.wheel.accel_m_s2(t_s) * self.law.dmu_dv(vw) / self.stiffness_n_m
            + 0.0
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

impl OdeSystem for BlockModel {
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

/// Uniformly resampled time series, one column per quantity (CSV column order).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Series {
    /// t [s], t_k = k / f_s.
    pub t_s: Vec<f64>,
    /// Block displacement y [m].
    pub y_m: Vec<f64>,
    /// Block velocity ẏ [m/s].
    pub ydot_m_s: Vec<f64>,
    /// Wheel speed [m/s].
    pub v_wheel_m_s: Vec<f64>,
    /// Relative velocity v_rel [m/s].
    pub v_rel_m_s: Vec<f64>,
    /// Friction coefficient μ [-].
    pub mu: Vec<f64>,
    /// Friction force F_u [N].
    pub friction_n: Vec<f64>,
}

impl Series {
    fn with_capacity(n: usize) -> Self {
        let v = || Vec::with_capacity(n);
        Series {
            t_s: v(),
            y_m: v(),
            ydot_m_s: v(),
            v_wheel_m_s: v(),
            v_rel_m_s: v(),
            mu: v(),
            friction_n: v(),
        }
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t_s.len()
    }

    /// No samples.
    pub fn is_empty(&self) -> bool {
        self.t_s.is_empty()
    }

    /// CSV with the header `t_s,y_m,ydot_m_s,v_wheel_m_s,v_rel_m_s,mu,friction_n`.
    pub fn to_csv(&self) -> String {
        use std::fmt::Write;
        let mut out = String::with_capacity(self.len() * 120 + 64);
        out.push_str("t_s,y_m,ydot_m_s,v_wheel_m_s,v_rel_m_s,mu,friction_n\n");
        for i in 0..self.len() {
            let _ = writeln!(
                out,
                "{},{:e},{:e},{:e},{:e},{:e},{:e}",
                self.t_s[i],
                self.y_m[i],
                self.ydot_m_s[i],
                self.v_wheel_m_s[i],
                self.v_rel_m_s[i],
                self.mu[i],
                self.friction_n[i]
            );
        }
        out
    }

    fn push_state(&mut self, t: f64, y: f64, ydot: f64) {
        self.t_s.push(t);
        self.y_m.push(y);
        self.ydot_m_s.push(ydot);
    }

    /// Fills wheel speed, v_rel, μ and F_u from t and ẏ (one pass the compiler can
    /// vectorise, kept out of the solver's step loop).
    pub fn derive(&mut self, m: &BlockModel) {
        let n = self.len();
        self.v_wheel_m_s = self.t_s.iter().map(|&t| m.wheel_speed(t)).collect();
        self.v_rel_m_s = self
            .v_wheel_m_s
            .iter()
            .zip(&self.ydot_m_s)
            .map(|(w, v)| w - v)
            .collect();
        let mut mu = Vec::with_capacity(n);
        let mut f = Vec::with_capacity(n);
        for i in 0..n {
            let (a, b) = m.friction(self.t_s[i], self.ydot_m_s[i]);
            mu.push(a);
            f.push(b);
        }
        self.mu = mu;
        self.friction_n = f;
    }
}

/// The motion of the block over the run.
#[derive(Clone, Debug, PartialEq)]
pub struct Motion {
    /// Uniform samples on [0, end).
    pub series: Series,
    /// v_rel reached zero: the block would stick.
    pub sticks: bool,
    /// When it did [s].
    pub stick_time_s: Option<f64>,
    /// End of the sliding record [s] (duration, or the stick time).
    pub end_time_s: f64,
    /// Solver work.
    pub stats: Stats,
}

/// Finds the first t in (t0, t1] where g changes sign from > 0 to ≤ 0, by bisection.
fn first_root(g: impl Fn(f64) -> f64, t0: f64, t1: f64) -> Option<f64> {
    const PROBES: usize = 4;
    let mut a = t0;
    for p in 1..=PROBES {
        let b = t0 + (t1 - t0) * p as f64 / PROBES as f64;
        if g(b) <= 0.0 {
            let mut lo = a;
            let mut hi = b;
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if mid <= lo || mid >= hi {
                    break;
                }
                if g(mid) > 0.0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            return Some(hi);
        }
        a = b;
    }
    None
}

/// Integrates the block over [0, `duration_s`), sampled at `sample_rate_hz`, stopping at
/// the first stick, with every column of the [`Series`].
pub fn simulate(
    m: &BlockModel,
    duration_s: f64,
    sample_rate_hz: f64,
    opts: &Options,
) -> Result<Motion, OdeError> {
    let mut motion = simulate_state(m, duration_s, sample_rate_hz, opts)?;
    motion.series.derive(m);
    Ok(motion)
}

/// The solve and its uniform resampling only: t, y and ẏ of the [`Series`] (the
/// other columns empty; [`Series::derive`] fills them). Splits the integration where
/// the wheel stops (a kink in v_wheel).
pub fn simulate_state(
    m: &BlockModel,
    duration_s: f64,
    sample_rate_hz: f64,
    opts: &Options,
) -> Result<Motion, OdeError> {
    let n_total = (duration_s * sample_rate_hz + 1e-9).floor().max(1.0) as usize;
    let mut series = Series::with_capacity(n_total);
    let mut stats = Stats::default();
    let mut stick: Option<f64> = None;
    let mut next = 0usize;
    let sample_t = |k: usize| k as f64 / sample_rate_hz;

    if m.wheel_speed(0.0) <= 0.0 {
        // v_rel(0) = 0: the block starts stuck.
        series.push_state(0.0, 0.0, 0.0);
        series.derive(m);
        return Ok(Motion {
            series,
            sticks: true,
            stick_time_s: Some(0.0),
            end_time_s: 0.0,
            stats,
        });
    }

    let t_stop = m.wheel_stop_s();
    let mut bounds = vec![0.0];
    if t_stop < duration_s {
        bounds.push(t_stop);
    }
    bounds.push(duration_s);
    let mut y = vec![0.0, 0.0];
    let mut budget = *opts;
    for w in bounds.windows(2) {
        let (t0, t1) = (w[0], w[1]);
        if t1 - t0 <= 1e-12 * t1.max(1.0) {
            continue;
        }
        let outcome = ode::integrate(m, t0, &y, t1, &budget, |step: &DenseStep<'_>| {
            let v_rel = |t: f64| m.wheel_speed(t) - step.component(1, t);
            // Within a segment v_wheel is linear, so v_rel leaves its chord by at most
            // the dense output's bound: no root is possible above it.
            let (a, b) = (v_rel(step.t0), v_rel(step.t1()));
            let clear = a.min(b) > step.chord_deviation_bound(1);
            let root = if clear {
                None
            } else {
                first_root(v_rel, step.t0, step.t1())
            };
            let end = match root {
                Some(ts) => {
                    stick = Some(ts);
                    ts
                }
                None => step.t1(),
            };
            while next < n_total && sample_t(next) <= end {
                let t = sample_t(next);
                series.push_state(t, step.component(0, t), step.component(1, t));
                next += 1;
            }
            if stick.is_some() {
                Control::Stop
            } else {
                Control::Continue
            }
        });
        let outcome = outcome
            .map_err(|e| e.for_whole_run(opts.max_steps, duration_s, stats.stiff_since_s))?;
        stats.add(outcome.stats);
        budget.max_steps = opts
            .max_steps
            .saturating_sub(stats.accepted + stats.rejected)
            .max(1);
        y = outcome.y;
        if stick.is_some() {
            break;
        }
    }
    // The end point of the last step may sit a rounding error below the last sample.
    while stick.is_none() && next < n_total && sample_t(next) < duration_s {
        let t = sample_t(next);
        series.push_state(t, y[0], y[1]);
        next += 1;
    }
    let end_time_s = stick.unwrap_or(duration_s);
    Ok(Motion {
        series,
        sticks: stick.is_some(),
        stick_time_s: stick,
        end_time_s,
        stats,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::friction::FrictionLaw;

    fn constant_force_model(c: f64) -> BlockModel {
        BlockModel {
            mass_kg: 1.3177,
            damping_ns_m: c,
            stiffness_n_m: 6.604e5,
            normal_force_n: 1000.0,
            law: FrictionCurve::Karwatzki(FrictionLaw::Constant { mu: 0.3 }.at_force(1.0)),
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
        let motion = simulate(&m, 0.5, 20_000.0, &opts).unwrap();
        let w = (m.stiffness_n_m / m.mass_kg).sqrt();
        let z = m.damping_ratio();
        let wd = w * (1.0 - z * z).sqrt();
        let f = 0.3 * 1000.0;
        let mut worst: f64 = 0.0;
        for (i, &t) in motion.series.t_s.iter().enumerate() {
            let e = (-z * w * t).exp();
            let y = f / m.stiffness_n_m
                * (1.0 - e * ((wd * t).cos() + z / (1.0 - z * z).sqrt() * (wd * t).sin()));
            let v = f / m.stiffness_n_m * e * (w / (1.0 - z * z).sqrt()) * (wd * t).sin();
            worst = worst.max((motion.series.y_m[i] - y).abs() / (f / m.stiffness_n_m));
            worst = worst.max((motion.series.ydot_m_s[i] - v).abs() / (f / m.stiffness_n_m * w));
        }
        assert!(worst < 1e-7, "worst relative deviation {worst:e}");
        assert!(!motion.sticks);
        assert_eq!(motion.series.len(), 10_000);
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
        let motion = simulate(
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
        assert!(motion.sticks);
        let ts = motion.stick_time_s.unwrap();
        // Closed form: ẏ = (F/k) ω sin ωt; solve (F/k) ω sin ωt = v_w(t) near the start.
        let w = (m.stiffness_n_m / m.mass_kg).sqrt();
        let amp = 0.3 * 1000.0 / m.stiffness_n_m * w;
        let g = |t: f64| m.wheel_speed(t) - amp * (w * t).sin();
        assert!(g(ts).abs() < 1e-7, "g(stick) = {}", g(ts));
        assert!(ts < std::f64::consts::PI / (2.0 * w));
        assert!(motion.series.t_s.last().copied().unwrap_or(0.0) <= ts);
    }

    #[test]
    fn ring_down_measures_the_closed_form_envelope() {
        // Constant μ, ζ = 0.02: ẏ = (F/k) ω/√(1−ζ²) e^{−ζωt} sin ω_d t exactly.
        let k = 6.604e5f64;
        let m = constant_force_model(2.0 * 0.02 * (k * 1.3177).sqrt());
        let motion = simulate(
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
        let rd = ring_down(&motion.series.t_s, &motion.series.ydot_m_s, -z * w).unwrap();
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
        let motion = simulate(&m0, 0.2, 10_000.0, &Options::default()).unwrap();
        let rd = ring_down(&motion.series.t_s, &motion.series.ydot_m_s, 0.0).unwrap();
        assert!(rd.envelope_rate_1_s.abs() < 0.5, "{rd:?}");
        assert!(rd.decay_time_model_s.is_none());
    }

    #[test]
    fn quasi_static_velocity_is_the_rate_of_the_static_deflection() {
        let mut m = constant_force_model(1.0);
        m.law = FrictionCurve::Karwatzki(
            FrictionLaw::Karwatzki {
                k: crate::friction::CAST_IRON_K,
            }
            .at_force(9.5147),
        );
        m.normal_force_n = 9514.7;
        // Central difference of F(v_wheel(t))/k.
        let t = 1.0;
        let f = |t: f64| m.law.mu(m.wheel_speed(t)) * m.normal_force_n / m.stiffness_n_m;
        let fd = (f(t + 1e-5) - f(t - 1e-5)) / 2e-5;
        assert!((m.quasi_static_velocity(t) / fd - 1.0).abs() < 1e-6);
        assert_eq!(m.quasi_static_velocity(10.0), 0.0);
    }

    #[test]
    fn starting_at_standstill_sticks_at_zero() {
        let mut m = constant_force_model(1.0);
        m.wheel = WheelMotion::Braking {
            v0_m_s: 0.0,
            deceleration_m_s2: 3.92,
        };
        let motion = simulate(&m, 1.0, 1000.0, &Options::default()).unwrap();
        assert!(motion.sticks);
        assert_eq!(motion.stick_time_s, Some(0.0));
    }
}
