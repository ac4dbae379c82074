//! What the run did, in the words the notes share: the surface the block rubs on,
//! whether the run is linear, how it sticks and reverses, and a value with its unit.

use super::Results;
use crate::results::PhaseKind;
use crate::scenario::{FrictionSpeed, WheelMode};

/// The surface the block rubs on, as the notes name it.
pub(super) fn surface(r: &Results) -> &'static str {
    match r.scenario.wheel_motion {
        WheelMode::Braking => "wheel",
        WheelMode::Constant => "belt",
    }
}

/// What makes the run nonlinear, in words; `None` for the paper's linear model (μ at
/// the wheel speed, one slip direction, no stick while the surface moves). A stick at
/// the wheel's stop ends the stop; it does not make the stop nonlinear.
pub(super) fn nonlinear_because(r: &Results) -> Option<String> {
    let mut why = Vec::new();
    if crate::inputs::friction_speed(&r.scenario) == FrictionSpeed::Relative {
        why.push(
            "μ is taken at v_rel, so the block's own motion changes its friction force".to_owned(),
        );
    }
    // A stick that is the end of the stop (the wheel within twice the quasi-static
    // speed, as `sticks_while_turning` reads it) is no stick while the wheel moves.
    let sticks = if r.response.sticks_while_turning {
        sticks_while_moving(r)
    } else {
        0
    };
    match sticks {
        0 => {}
        n => why.push(format!(
            "the block sticks {n} time{} while the {} moves",
            if n == 1 { "" } else { "s" },
            surface(r)
        )),
    }
    match reversals(r) {
        0 => {}
        n => why.push(format!(
            "the slip reverses {n} time{}, flipping the friction force",
            if n == 1 { "" } else { "s" }
        )),
    }
    (!why.is_empty()).then(|| why.join("; "))
}

/// The stick phases that start while the surface moves.
pub(super) fn sticks_while_moving(r: &Results) -> usize {
    let moving = |t: f64| r.response.wheel_stop_s.is_none_or(|stop| t < stop);
    r.phases
        .iter()
        .filter(|p| p.kind == PhaseKind::Stick && moving(p.start_s))
        .count()
}

/// The slip phases in the reverse direction (v_rel < 0) that start while the surface
/// moves: how often the slip reverses.
pub(super) fn reversals(r: &Results) -> usize {
    let moving = |t: f64| r.response.wheel_stop_s.is_none_or(|stop| t < stop);
    r.phases
        .iter()
        .filter(|p| p.kind == PhaseKind::Slip && moving(p.start_s) && p.direction < 0)
        .count()
}

/// A growth rate σ [1/s] that grows or shrinks a vibration by less than 10⁻⁶ over a
/// record of `record_s` [s] is no verdict: round-off, or an exponentially small slope
/// (a Stribeck law far above its speed), neither of which a run can show.
pub(super) fn negligible_rate(sigma_1_s: f64, record_s: f64) -> bool {
    (sigma_1_s * record_s).abs() < 1e-6
}

/// A value with its unit, to 4 significant figures.
pub(super) fn with_unit(v: f64, unit: &str) -> String {
    let mag = if v == 0.0 {
        0.0
    } else {
        v.abs().log10().floor()
    };
    if !(-3.0..=5.0).contains(&mag) {
        format!("{v:.3e} {unit}")
    } else {
        let decimals = (3.0 - mag).max(0.0) as usize;
        format!("{v:.decimals$} {unit}")
    }
}
