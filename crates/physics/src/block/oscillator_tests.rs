//! The oscillator's declared linear form.

use super::*;
use crate::friction::FrictionLaw;

/// The linear form the oscillator declares, A y + b u(t), is its right-hand side
/// for every state and time of every phase it declares linear, on each law and
/// friction speed; the phases it does not declare are the nonlinear ones.
#[test]
fn the_declared_linear_form_is_the_right_hand_side() {
    let laws = [
        FrictionCurve::Karwatzki(
            FrictionLaw::Karwatzki {
                k: crate::friction::CAST_IRON_K,
            }
            .at_force(10.0),
        ),
        FrictionCurve::Constant { mu: 0.3 },
        FrictionCurve::Stribeck {
            mu_coulomb: 0.25,
            mu_static: 0.4,
            stribeck_speed_m_s: 1.0,
            exponent: 2.0,
            viscous_s_m: 0.0,
        },
    ];
    let mut seed = 0x1234_5678_9abc_def0u64;
    let mut next = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    for friction in laws {
        for speed in [FrictionSpeed::Wheel, FrictionSpeed::Relative] {
            let block = Block {
                mass_kg: 1.3177,
                damping_ns_m: 40.0,
                stiffness_n_m: 6.6e5,
                normal_force_n: 9500.0,
                friction: friction.clone(),
                wheel: WheelMotion::Braking {
                    v0_m_s: 11.11,
                    deceleration_m_s2: 3.92,
                },
                speed,
            };
            let mut o = FrictionOscillator::from_block(&block);
            o.contact = Contact::StickSlip { static_ratio: 1.2 };
            for phase in [
                Phase::Slip { direction: 1 },
                Phase::Slip { direction: -1 },
                Phase::Stick,
            ] {
                let Some(lin) = o.linear(phase) else {
                    assert!(
                        matches!(phase, Phase::Slip { .. })
                            && speed == FrictionSpeed::Relative
                            && !friction.is_flat(),
                        "{phase:?} {speed:?} {friction:?} should be linear"
                    );
                    continue;
                };
                for _ in 0..50 {
                    // Times before and after the wheel stops (2.83 s).
                    let t = 3.5 * next();
                    let y = [1e-3 * (next() - 0.5), 2.0 * (next() - 0.5)];
                    let mut f = [0.0; 2];
                    o.rhs(phase, t, &y, &mut f);
                    let (u, du) = o.forcing(phase, t);
                    for (i, &fi) in f.iter().enumerate() {
                        let lin_i = lin.a[2 * i] * y[0] + lin.a[2 * i + 1] * y[1] + lin.b[i] * u;
                        assert!(
                            (lin_i - fi).abs() <= 1e-12 * fi.abs().max(1.0),
                            "{phase:?} {speed:?}: component {i}: {lin_i} vs {fi}"
                        );
                    }
                    // du/dt by a central difference away from the wheel's stop.
                    if (t - 11.11 / 3.92).abs() > 1e-3 {
                        let d = 1e-6;
                        let fd =
                            (o.forcing(phase, t + d).0 - o.forcing(phase, t - d).0) / (2.0 * d);
                        assert!(
                            (fd - du).abs() <= 1e-5 * du.abs().max(1e-3 * u.abs().max(1.0)),
                            "{phase:?} {speed:?} t = {t}: du/dt {du} vs {fd}"
                        );
                    }
                }
            }
            // Tracking the energy adds quadratic states: never linear.
            o.track_energy = true;
            assert!(o.linear(Phase::Stick).is_none());
        }
    }
}

/// A law read at v_rel that rises steeply makes the block stiff (its slip decays toward
/// the sliding equilibrium at N μ'/m); the paper's falling laws, a flat one, a law read
/// at the wheel speed and a Stribeck curve that falls do not.
#[test]
fn a_steeply_rising_law_at_the_relative_speed_declares_the_block_stiff() {
    let stribeck = |mu_static: f64, v_s: f64| FrictionCurve::Stribeck {
        mu_coulomb: 0.25,
        mu_static,
        stribeck_speed_m_s: v_s,
        exponent: 2.0,
        viscous_s_m: 0.0,
    };
    let cast_iron = FrictionCurve::Karwatzki(
        FrictionLaw::Karwatzki {
            k: crate::friction::CAST_IRON_K,
        }
        .at_force(9.5147),
    );
    for (friction, speed, stiff) in [
        (stribeck(1e-9, 1e-3), FrictionSpeed::Relative, true),
        (stribeck(1e-9, 1e-3), FrictionSpeed::Wheel, false),
        (stribeck(1e-9, 10.0), FrictionSpeed::Relative, false),
        (stribeck(0.4, 1e-3), FrictionSpeed::Relative, false),
        (cast_iron, FrictionSpeed::Relative, false),
        (
            FrictionCurve::Constant { mu: 0.3 },
            FrictionSpeed::Relative,
            false,
        ),
    ] {
        let block = Block {
            mass_kg: 1.3177,
            damping_ns_m: 1.22,
            stiffness_n_m: 711.0,
            normal_force_n: 9514.7,
            friction: friction.clone(),
            wheel: WheelMotion::Braking {
                v0_m_s: 11.11,
                deceleration_m_s2: 3.92,
            },
            speed,
        };
        let o = FrictionOscillator::from_block(&block);
        assert_eq!(
            o.stiff(),
            stiff,
            "{friction:?} at {speed:?}: {} 1/s",
            o.sliding_rate_1_s()
        );
    }
}
