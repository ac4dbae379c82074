//! What the run did, in the words the notes share: the surface the block rubs on, and
//! whether the run is linear.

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
    let moving = |t: f64| r.response.wheel_stop_s.is_none_or(|stop| t < stop);
    let count = |kind: PhaseKind, reverse: bool| {
        r.phases
            .iter()
            .filter(|p| p.kind == kind && moving(p.start_s) && (!reverse || p.direction < 0))
            .count()
    };
    let mut why = Vec::new();
    if crate::inputs::friction_speed(&r.scenario) == FrictionSpeed::Relative {
        why.push(
            "μ is taken at v_rel, so the block's own motion changes its friction force".to_owned(),
        );
    }
    // A stick that is the end of the stop (the wheel within twice the quasi-static
    // speed, as `sticks_while_turning` reads it) is no stick while the wheel moves.
    let sticks = if r.response.sticks_while_turning {
        count(PhaseKind::Stick, false)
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
    match count(PhaseKind::Slip, true) {
        0 => {}
        n => why.push(format!(
            "the slip reverses {n} time{}, flipping the friction force",
            if n == 1 { "" } else { "s" }
        )),
    }
    (!why.is_empty()).then(|| why.join("; "))
}
