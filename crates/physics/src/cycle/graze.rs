//! The grazing orbit: the sliding orbit that just touches v_rel = 0.
//!
//! ```text
//! x_g = (y_g, v_b),  y_g = (μ(v_rel = 0⁺) N − c v_b) / k      where ÿ = 0 at ẏ = v_b
//! y⁺(p): x_g carried forward to the section (ẏ falling through 0)
//! y⁻(p): x_g carried backward to the section before it (the second ẏ = 0 back: the
//!        first is the orbit's lowest y)
//! Γ(p) = y⁺(p) − y⁻(p) = 0   ⇔   the orbit through x_g is periodic: the grazing orbit
//! ```
//! Only the sliding flow is integrated (x_g is a maximum of ẏ, d³y/dt³ = −k v_b/m < 0,
//! so the orbit slides on both sides of it), so Γ is smooth in p where the return map
//! has its corner, and the secant method on Γ finds the grazing to round-off.

use numerics::ode::{integrate, Control, DenseStep, OdeSystem};

use super::belt::{Belt, CycleOptions};
use super::shoot::{slip_options, SlipFlow};
use crate::friction::FrictionSpeed;

/// Forward slip (direction +1) of the block alone, or its time reversal.
struct Slip<'a> {
    flow: SlipFlow<'a>,
    sign: f64,
}

impl OdeSystem for Slip<'_> {
    fn dim(&self) -> usize {
        2
    }

    fn rhs(&self, _t: f64, s: &[f64], ds: &mut [f64]) {
        ds[0] = self.sign * s[1];
        ds[1] = self.sign * self.flow.accel(s[0], s[1]).0;
    }
}

/// The grazing point's displacement y_g [m].
pub fn grazing_displacement_m(belt: &Belt) -> f64 {
    let b = &belt.block;
    let vb = belt.speed_m_s();
    let mu0 = match b.speed {
        FrictionSpeed::Relative => b.friction.mu(0.0),
        FrictionSpeed::Wheel => b.friction.mu(vb),
    };
    (mu0 * b.normal_force_n - b.damping_ns_m * vb) / b.stiffness_n_m
}

/// y where ẏ passes 0 for the `nth` time (1, 2, …) from (y, ẏ) = `x0`, forward or
/// backward in time, within `periods` natural periods.
fn to_velocity_zero(
    belt: &Belt,
    x0: [f64; 2],
    backward: bool,
    nth: u32,
    o: &CycleOptions,
) -> Option<f64> {
    let sys = Slip {
        flow: SlipFlow {
            belt,
            direction: 1.0,
        },
        sign: if backward { -1.0 } else { 1.0 },
    };
    let period = std::f64::consts::TAU / belt.omega_rad_s();
    let opts = slip_options(o, period, 200_000);
    let mut seen = 0u32;
    let mut found = None;
    let mut last_v = x0[1];
    integrate(&sys, 0.0, &x0, 4.0 * period, &opts, |d: &DenseStep<'_>| {
        for j in 1..=16 {
            let t = d.t0 + d.h * f64::from(j) / 16.0;
            let v = d.component(1, t);
            if (last_v > 0.0) != (v > 0.0) && last_v != 0.0 {
                seen += 1;
                if seen == nth {
                    let (mut a, mut b) = (d.t0 + d.h * f64::from(j - 1) / 16.0, t);
                    let sa = last_v > 0.0;
                    for _ in 0..200 {
                        let m = 0.5 * (a + b);
                        if m <= a || m >= b {
                            break;
                        }
                        if (d.component(1, m) > 0.0) == sa {
                            a = m;
                        } else {
                            b = m;
                        }
                    }
                    found = Some(d.component(0, b));
                    return Control::Stop;
                }
            }
            last_v = v;
        }
        Control::Continue
    })
    .ok()?;
    found
}

/// Γ = y⁺ − y⁻ [m] and y⁺ [m] of the orbit through the grazing point (module doc).
pub fn grazing_mismatch(belt: &Belt, o: &CycleOptions) -> Option<(f64, f64)> {
    let x_g = [grazing_displacement_m(belt), belt.speed_m_s()];
    let fwd = to_velocity_zero(belt, x_g, false, 1, o)?;
    let back = to_velocity_zero(belt, x_g, true, 2, o)?;
    Some((fwd - back, fwd))
}
