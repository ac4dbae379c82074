//! One revolution of the block on its belt from the section ẏ = 0, with its monodromy
//! matrix, and Newton's method on the return map (the module doc of [`super`] has the
//! equations).
//!
//! **Events.** Each accepted step is probed at [`PROBES`] points of its dense output,
//! where the phase's switching function g (v_rel = 0 against the slip direction), ẏ (the
//! section and the lowest y) and ÿ (the extremes of ẏ) are read. A sign change between
//! two probes is bisected on the dense output to adjacent floating-point times. A
//! switching function is armed only after it has been seen below −ε (it starts at 0 when
//! a phase begins at its own boundary), and a tangency — ẏ reaching its extreme between
//! probes with g ≥ 0 there, a grazing that two probes on the same side of zero cannot
//! see — is caught by bisecting ÿ first. The step size is held below 1/32 of the natural
//! period, so no phase fits between two probes unseen.

use numerics::ode::{integrate, Control, DenseStep, OdeSystem, Options};

use super::belt::{Belt, CycleError, CycleOptions};
use super::bristle::BristleRevolution;
pub use super::floquet::{eigenvalues_2x2, Multiplier};
use crate::friction::FrictionSpeed;

pub use super::probe::PROBES;
use super::probe::{self, bisect};

/// One revolution from (y₀, ẏ = 0) back to the section.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Revolution {
    /// Start on the section, y₀ [m].
    pub y0_m: f64,
    /// Where it comes back, P(y₀) [m].
    pub return_m: f64,
    /// Time to come back [s].
    pub period_s: f64,
    /// Φ(T): the state transition matrix over the revolution, saltations included
    /// (row-major, states y [m] and ẏ [m/s]).
    pub monodromy: [[f64; 2]; 2],
    /// dP/dy₀ [-].
    pub map_slope: f64,
    /// Largest ẏ [m/s].
    pub max_velocity_m_s: f64,
    /// Smallest ẏ [m/s].
    pub min_velocity_m_s: f64,
    /// Smallest y [m].
    pub min_displacement_m: f64,
    /// Time stuck [s].
    pub stick_time_s: f64,
    /// Stick phases.
    pub sticks: u32,
    /// Slip reversals without a stick.
    pub reversals: u32,
    /// Accepted steps of the integrator.
    pub steps: u32,
    /// With LuGre friction: the bristles' part (the return map is two-dimensional and
    /// P, `return_m` and `map_slope` are its reduction to y₀, [`super::bristle`]); `None`
    /// with a static law.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bristle: Option<BristleRevolution>,
}

/// The slip phase with its variational equations: state (y, ẏ, Φ₀₀, Φ₀₁, Φ₁₀, Φ₁₁).
pub(super) struct SlipFlow<'a> {
    pub(super) belt: &'a Belt,
    pub(super) direction: f64,
}

impl SlipFlow<'_> {
    /// ÿ [m/s²] and ∂ÿ/∂ẏ [1/s] at (y, ẏ).
    #[inline]
    pub(super) fn accel(&self, y: f64, v: f64) -> (f64, f64) {
        let b = &self.belt.block;
        let vb = self.belt.speed_m_s();
        let (vs, dvs) = match b.speed {
            FrictionSpeed::Relative => (vb - v, -1.0),
            FrictionSpeed::Wheel => (vb, 0.0),
        };
        let n = b.normal_force_n;
        let f = self.direction * b.friction.mu(vs) * n;
        // F = d μ(|v_s|) N with d = sgn v_s: ∂F/∂ẏ = μ'(|v_s|) N · dv_s/dẏ.
        let df = if dvs == 0.0 {
            0.0
        } else {
            b.friction.dmu_dv(vs) * n * dvs
        };
        let inv_m = 1.0 / b.mass_kg;
        (
            (f - b.damping_ns_m * v - b.stiffness_n_m * y) * inv_m,
            (df - b.damping_ns_m) * inv_m,
        )
    }
}

impl OdeSystem for SlipFlow<'_> {
    fn dim(&self) -> usize {
        6
    }

    #[inline]
    fn rhs(&self, _t: f64, s: &[f64], ds: &mut [f64]) {
        let (a, a_v) = self.accel(s[0], s[1]);
        let a_y = -self.belt.block.stiffness_n_m / self.belt.block.mass_kg;
        ds[0] = s[1];
        ds[1] = a;
        // Φ' = J Φ, J = [[0, 1], [a_y, a_v]].
        ds[2] = s[4];
        ds[3] = s[5];
        ds[4] = a_y * s[2] + a_v * s[4];
        ds[5] = a_y * s[3] + a_v * s[5];
    }
}

/// The integrator's options for the slip flow: the cycle's tolerances, steps held below
/// 1/32 of the natural period `period_s` [s] (see the module doc), no stiffness test.
pub(super) fn slip_options(o: &CycleOptions, period_s: f64, max_steps: u32) -> Options {
    Options {
        rtol: o.rtol,
        atol: o.atol,
        h_max: Some(period_s / 32.0),
        max_steps,
        stiffness_test: None,
        ..Options::default()
    }
}

/// What ended a slip phase.
#[derive(Clone, Copy, Debug, PartialEq)]
enum SlipEnd {
    /// v_rel reached zero.
    Contact,
    /// ẏ fell through zero: the section.
    Section,
}

/// Running extremes of a revolution.
#[derive(Clone, Copy, Debug)]
struct Extremes {
    v_max: f64,
    v_min: f64,
    y_min: f64,
}

/// Integrates one slip phase from `t0` with state `s0` until v_rel = 0 or, if
/// `section_armed` may arm, the section; returns the end, the time and the state.
#[allow(clippy::too_many_arguments)]
fn slip_phase(
    belt: &Belt,
    direction: f64,
    t0: f64,
    s0: &[f64; 6],
    t_max: f64,
    opts: &Options,
    ext: &mut Extremes,
    section_armed: &mut bool,
    steps: &mut u32,
) -> Result<Option<(SlipEnd, f64, [f64; 6])>, CycleError> {
    let flow = SlipFlow { belt, direction };
    let vb = belt.speed_m_s();
    let eps = 1e-10 * vb.abs().max(1e-6);
    // g < 0 while the slip lasts.
    let g_contact = |v: f64| direction * (v - vb);
    let mut contact_armed = g_contact(s0[1]) < -eps;
    let mut found: Option<(SlipEnd, f64, [f64; 6])> = None;
    let mut prev: Option<(f64, f64, f64, f64)> = None; // (t, y, v, a)
    let mut step_count = 0u32;
    integrate(&flow, t0, s0, t_max, opts, |d: &DenseStep<'_>| {
        step_count += 1;
        let at = |t: f64| {
            let (y, v) = (d.component(0, t), d.component(1, t));
            (y, v, flow.accel(y, v).0)
        };
        let mut last = probe::first(d, prev, at);
        for t in probe::times(d) {
            let (y, v, a) = at(t);
            let (tp, _, vp, ap) = last;
            let mut events: Vec<(f64, SlipEnd)> = Vec::new();
            // Extremes of ẏ where ÿ changes sign, and a grazing between probes.
            if (ap > 0.0) != (a > 0.0) {
                let te = bisect(|s| at(s).2, tp, t);
                let ve = d.component(1, te);
                ext.v_max = ext.v_max.max(ve);
                ext.v_min = ext.v_min.min(ve);
                if contact_armed && g_contact(ve) >= 0.0 && g_contact(vp) < 0.0 {
                    events.push((
                        bisect(|s| g_contact(d.component(1, s)), tp, te),
                        SlipEnd::Contact,
                    ));
                }
            }
            if contact_armed && g_contact(vp) < 0.0 && g_contact(v) >= 0.0 {
                events.push((
                    bisect(|s| g_contact(d.component(1, s)), tp, t),
                    SlipEnd::Contact,
                ));
            }
            // ẏ through zero: rising at the lowest y, falling at the section.
            if vp < 0.0 && v >= 0.0 {
                let tm = bisect(|s| d.component(1, s), tp, t);
                ext.y_min = ext.y_min.min(d.component(0, tm));
            }
            if *section_armed && vp > 0.0 && v <= 0.0 {
                events.push((bisect(|s| -d.component(1, s), tp, t), SlipEnd::Section));
            }
            if let Some(&(te, kind)) = events.iter().min_by(|a, b| a.0.total_cmp(&b.0)) {
                let mut s = [0.0; 6];
                d.eval(te, &mut s);
                found = Some((kind, te, s));
                return Control::Stop;
            }
            ext.v_max = ext.v_max.max(v);
            ext.v_min = ext.v_min.min(v);
            ext.y_min = ext.y_min.min(y);
            if g_contact(v) < -eps {
                contact_armed = true;
            }
            if v > eps {
                *section_armed = true;
            }
            last = (t, y, v, a);
        }
        prev = Some(last);
        Control::Continue
    })?;
    *steps += step_count;
    Ok(found)
}

/// One revolution from (y₀, ẏ = 0), y₀ beyond steady sliding.
pub fn revolution(belt: &Belt, y0_m: f64, o: &CycleOptions) -> Result<Revolution, CycleError> {
    belt.validate()?;
    let eq = belt.equilibrium();
    if !(y0_m > eq.displacement_m) {
        return Err(CycleError::OffSection {
            y0_m,
            equilibrium_m: eq.displacement_m,
        });
    }
    if let Some(l) = belt.block.friction.lugre() {
        let (p, bristle, return_m, map_slope) = super::bristle::reduced(belt, l, y0_m, o)?;
        let m = bristle.monodromy;
        return Ok(Revolution {
            y0_m,
            return_m,
            period_s: p.period_s,
            monodromy: [[m[0][0], m[0][1]], [m[1][0], m[1][1]]],
            map_slope,
            max_velocity_m_s: p.v_max,
            min_velocity_m_s: p.v_min,
            min_displacement_m: p.y_min,
            stick_time_s: 0.0,
            sticks: 0,
            reversals: 0,
            steps: p.steps,
            bristle: Some(bristle),
        });
    }
    let b = &belt.block;
    let vb = belt.speed_m_s();
    let period_n = std::f64::consts::TAU / belt.omega_rad_s();
    let t_max = f64::from(o.max_periods) * period_n;
    let opts = slip_options(o, period_n, 2_000_000);
    let hold = belt.hold_mu() * b.normal_force_n;
    let mut s = [y0_m, 0.0, 1.0, 0.0, 0.0, 1.0];
    let mut t = 0.0;
    let mut direction = if vb > 0.0 { 1.0 } else { -1.0 };
    let mut ext = Extremes {
        v_max: 0.0,
        v_min: 0.0,
        y_min: y0_m,
    };
    let (mut stick_time, mut sticks, mut reversals, mut steps) = (0.0, 0u32, 0u32, 0u32);
    let mut section_armed = false;
    loop {
        let Some((end, te, se)) = slip_phase(
            belt,
            direction,
            t,
            &s,
            t_max,
            &opts,
            &mut ext,
            &mut section_armed,
            &mut steps,
        )?
        else {
            return Err(CycleError::NoReturn {
                y0_m,
                time_s: t_max,
                periods: o.max_periods,
            });
        };
        t = te;
        s = se;
        if end == SlipEnd::Section {
            break;
        }
        // v_rel = 0: stick, or slip the other way.
        let a_before = SlipFlow { belt, direction }.accel(s[0], vb).0;
        s[1] = vb;
        let r = b.damping_ns_m * vb + b.stiffness_n_m * s[0];
        if r.abs() <= hold {
            // slip → stick: S = diag(1, 0).
            s[4] = 0.0;
            s[5] = 0.0;
            if !(vb > 0.0) {
                return Err(CycleError::StuckForGood { t_s: t });
            }
            // R = c v_b + k y grows with y until it reaches μ_h N.
            let y_end = (hold - b.damping_ns_m * vb) / b.stiffness_n_m;
            let dt = ((y_end - s[0]) / vb).max(0.0);
            t += dt;
            stick_time += dt;
            sticks += 1;
            s[0] = s[0].max(y_end);
            ext.v_max = ext.v_max.max(vb);
            ext.v_min = ext.v_min.min(vb);
            direction = 1.0;
            // stick → slip: S = [[1, 0], [a⁺/v_b, 1]].
            let a_after = SlipFlow { belt, direction }.accel(s[0], vb).0;
            s[4] += a_after / vb * s[2];
            s[5] += a_after / vb * s[3];
        } else {
            direction = if r > 0.0 { 1.0 } else { -1.0 };
            reversals += 1;
            // slip → slip: S = diag(1, a⁺/a⁻).
            let a_after = SlipFlow { belt, direction }.accel(s[0], vb).0;
            let q = if a_before != 0.0 {
                a_after / a_before
            } else {
                0.0
            };
            s[4] *= q;
            s[5] *= q;
        }
        if t >= t_max {
            return Err(CycleError::NoReturn {
                y0_m,
                time_s: t_max,
                periods: o.max_periods,
            });
        }
    }
    let m = [[s[2], s[3]], [s[4], s[5]]];
    let a_end = SlipFlow { belt, direction }.accel(s[0], s[1]).0;
    let map_slope = if a_end != 0.0 {
        m[0][0] - s[1] / a_end * m[1][0]
    } else {
        m[0][0]
    };
    Ok(Revolution {
        y0_m,
        return_m: s[0],
        period_s: t,
        monodromy: m,
        map_slope,
        max_velocity_m_s: ext.v_max,
        min_velocity_m_s: ext.v_min,
        min_displacement_m: ext.y_min,
        stick_time_s: stick_time,
        sticks,
        reversals,
        steps,
        bristle: None,
    })
}

/// A periodic orbit: the revolution that returns to its start.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Orbit {
    /// The converged revolution.
    pub revolution: Revolution,
    /// The eigenvalues of the monodromy matrix; the first is the one nearer 1 (the
    /// flow's own direction). With LuGre: the trivial one and the return map's larger
    /// in modulus.
    pub multipliers: [Multiplier; 2],
    /// With LuGre: the return map's other multiplier (the bristles' fast decay, or the
    /// conjugate of a complex pair); `None` with a static law.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bristle_multiplier: Option<Multiplier>,
    /// The multiplier that decides stability, P'(y₀) [-] (0 for an orbit with a stick);
    /// with LuGre the modulus of the return map's larger multiplier, signed as its real
    /// part.
    pub nontrivial_multiplier: f64,
    /// |P'| < 1 (with LuGre: both of the return map's multipliers inside the unit circle).
    pub stable: bool,
    /// Newton iterations taken.
    pub iterations: u32,
}

impl Orbit {
    /// Period [s].
    pub fn period_s(&self) -> f64 {
        self.revolution.period_s
    }

    /// Peak displacement, the largest y [m] (the orbit's point on the section).
    pub fn peak_displacement_m(&self) -> f64 {
        self.revolution.y0_m
    }

    /// Velocity amplitude about steady sliding, max |ẏ| [m/s].
    pub fn amplitude_m_s(&self) -> f64 {
        let r = &self.revolution;
        r.max_velocity_m_s.abs().max(r.min_velocity_m_s.abs())
    }

    /// Whether the orbit sticks (with LuGre: creeps, |v_rel| < 0.1 v_S, at some time).
    pub fn has_stick(&self) -> bool {
        self.revolution.sticks > 0 || self.revolution.bristle.is_some_and(|b| b.creeps > 0)
    }
}

/// The orbit through the section near `y_guess_m` [m], by Newton's method on
/// P(y₀) − y₀ (a stick–slip orbit, P' = 0, converges in one step).
pub fn find_orbit(belt: &Belt, y_guess_m: f64, o: &CycleOptions) -> Result<Orbit, CycleError> {
    let y_eq = belt.equilibrium().displacement_m;
    let mut y = y_guess_m;
    let mut residual = f64::INFINITY;
    for it in 0..o.max_iterations {
        let r = revolution(belt, y, o)?;
        let g = r.return_m - y;
        residual = g.abs();
        if residual <= o.newton_rtol * (y - y_eq) {
            return Ok(orbit_of(r, it + 1));
        }
        let slope = r.map_slope - 1.0;
        let step = if slope.abs() > 1e-12 { -g / slope } else { g };
        let next = y + step;
        // Stay on the section's side of steady sliding.
        y = if next > y_eq {
            next
        } else {
            y_eq + 0.5 * (y - y_eq)
        };
    }
    Err(CycleError::NoConvergence {
        iterations: o.max_iterations,
        residual_m: residual,
    })
}

/// The orbit that the revolution `r` (a converged one) describes.
pub fn orbit_of(r: Revolution, iterations: u32) -> Orbit {
    if let Some(b) = r.bristle {
        let [big, other] = b.map_multipliers;
        return Orbit {
            revolution: r,
            multipliers: [
                Multiplier {
                    re: b.trivial_multiplier,
                    im: 0.0,
                },
                big,
            ],
            bristle_multiplier: Some(other),
            nontrivial_multiplier: big.abs().copysign(big.re),
            stable: big.abs() < 1.0,
            iterations,
        };
    }
    let nontrivial = r.map_slope;
    Orbit {
        revolution: r,
        multipliers: eigenvalues_2x2(&r.monodromy),
        bristle_multiplier: None,
        nontrivial_multiplier: nontrivial,
        stable: nontrivial.abs() < 1.0,
        iterations,
    }
}
