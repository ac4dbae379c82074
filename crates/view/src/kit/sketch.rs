//! Sketching primitives of the moving schematics: springs, arrows, the tread, labels,
//! the phase's colour, the sample at an instant.

use super::{err, PlotError, Style, BLUE, GREY, RED};
use physics::wheel::WheelMotion;
use plotters::coord::Shift;
use plotters::prelude::*;

/// Length of the paper's block that the schematic's block stands for [m] (a tread
/// brake block is about 320 mm long): the scale against which displacements are
/// exaggerated.
pub const SCHEMATIC_BLOCK_LENGTH_M: f64 = 0.32;

/// Side of the mode-coupling block that the schematic's block stands for [m].
pub const SCHEMATIC_COUPLING_BLOCK_M: f64 = 0.05;

/// The sample of a uniform record at time `t_s` [s] (nearest, clamped).
pub(crate) fn sample_at(t: &[f64], t_s: f64) -> Option<usize> {
    let n = t.len();
    if n == 0 {
        return None;
    }
    let dt = if n > 1 { t[1] - t[0] } else { 1.0 };
    let k = ((t_s - t[0]) / dt).round();
    Some(if k.is_finite() {
        (k.max(0.0) as usize).min(n - 1)
    } else {
        0
    })
}

/// The colour of a phase code (0 slip, 1 stick, 2 separated).
pub(crate) fn phase_colour(code: f64) -> (RGBColor, &'static str) {
    if code == 1.0 {
        (RED, "stick")
    } else if code == 2.0 {
        (GREY, "contact lost")
    } else {
        (BLUE, "slip")
    }
}

/// A zigzag spring from `a` to `b` (pixels) with `turns` zigzags of half-width `w`.
pub(crate) fn zigzag(a: (i32, i32), b: (i32, i32), turns: usize, w: f64) -> Vec<(i32, i32)> {
    let (dx, dy) = (f64::from(b.0 - a.0), f64::from(b.1 - a.1));
    let len = dx.hypot(dy).max(1.0);
    let (ux, uy) = (dx / len, dy / len);
    let (nx, ny) = (-uy, ux);
    let mut pts = vec![a];
    let lead = 0.15;
    let at = |f: f64, off: f64| {
        (
            (f64::from(a.0) + dx * f + nx * off).round() as i32,
            (f64::from(a.1) + dy * f + ny * off).round() as i32,
        )
    };
    pts.push(at(lead, 0.0));
    let k = 2 * turns;
    for i in 0..k {
        let f = lead + (1.0 - 2.0 * lead) * (i as f64 + 0.5) / k as f64;
        pts.push(at(f, if i % 2 == 0 { w } else { -w }));
    }
    pts.push(at(1.0 - lead, 0.0));
    pts.push(b);
    pts
}

/// An arrow from `a` to `b` (pixels).
pub(crate) fn arrow<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    a: (i32, i32),
    b: (i32, i32),
    style: ShapeStyle,
    head: f64,
) -> Result<(), PlotError> {
    root.draw(&PathElement::new(vec![a, b], style))
        .map_err(err)?;
    let (dx, dy) = (f64::from(b.0 - a.0), f64::from(b.1 - a.1));
    let len = dx.hypot(dy);
    if len < 1.0 {
        return Ok(());
    }
    let (ux, uy) = (dx / len, dy / len);
    let wing = |s: f64| {
        (
            (f64::from(b.0) - head * (ux * 0.9 - s * uy * 0.5)).round() as i32,
            (f64::from(b.1) - head * (uy * 0.9 + s * ux * 0.5)).round() as i32,
        )
    };
    root.draw(&Polygon::new(
        vec![b, wing(1.0), wing(-1.0)],
        style.color.filled(),
    ))
    .map_err(err)
}

/// The tread as a moving band at height `y_px`: ticks `spacing` px apart shifted by
/// the distance the tread has travelled.
pub(crate) fn tread<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    y_px: i32,
    shift_px: f64,
    st: &Style,
) -> Result<(), PlotError> {
    let (w, _) = root.dim_in_pixel();
    let w = w as i32;
    root.draw(&Rectangle::new(
        [(0, y_px), (w, y_px + st.px(14.0) as i32)],
        GREY.mix(0.25).filled(),
    ))
    .map_err(err)?;
    let spacing = f64::from(st.px(28.0));
    let off = shift_px.rem_euclid(spacing);
    let mut x = off - spacing;
    while x < f64::from(w) {
        let xi = x.round() as i32;
        root.draw(&PathElement::new(
            vec![
                (xi, y_px),
                (xi - st.px(6.0) as i32, y_px + st.px(14.0) as i32),
            ],
            st.line(GREY, 1.5),
        ))
        .map_err(err)?;
        x += spacing;
    }
    Ok(())
}

pub(crate) fn text_at<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    s: String,
    at: (i32, i32),
    size: f64,
    st: &Style,
) -> Result<(), PlotError> {
    // Nothing clipped at the canvas's right edge: a line too long for the room left of
    // it is set smaller (down to 70 %), and only then shortened with an ellipsis.
    let room = (i64::from(root.dim_in_pixel().0) - i64::from(at.0) - 4).max(1) as f64;
    let width = |t: &str, pt: f64| {
        root.estimate_text_size(t, &st.font(pt))
            .map_or(0.0, |(w, _)| f64::from(w))
    };
    let mut pt = size;
    let w = width(&s, pt);
    if w > room {
        pt = (size * room / w).max(0.7 * size);
    }
    let mut line = s;
    while width(&line, pt) > room && line.chars().count() > 2 {
        let keep = line.chars().count() - 2;
        line = line.chars().take(keep).collect::<String>() + "…";
    }
    root.draw(&Text::new(line, at, st.font(pt))).map_err(err)
}

/// Distance the tread has travelled by `t_s` [m] under `wheel`.
pub(crate) fn tread_travel_m(wheel: &WheelMotion, t_s: f64) -> f64 {
    match *wheel {
        WheelMotion::Constant { v_m_s } => v_m_s * t_s,
        WheelMotion::Braking {
            v0_m_s,
            deceleration_m_s2,
        } => {
            let stop = if deceleration_m_s2 > 0.0 {
                v0_m_s / deceleration_m_s2
            } else {
                f64::INFINITY
            };
            let t = t_s.min(stop);
            v0_m_s * t - 0.5 * deceleration_m_s2 * t * t
        }
    }
}
