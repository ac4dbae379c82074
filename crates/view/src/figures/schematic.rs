//! The brake block on its spring and damper against the moving tread, drawn at an instant: displacement exaggerated, forces as arrows, phase as colour.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::kit::sketch::*;
use crate::kit::table::*;
use crate::kit::*;
use study::results::Results;

/// (14) The brake at time `st.cursor_s` (0 if none): the tread moving under the block,
/// the block on its spring and damper displaced by y (exaggerated, factor stated), the
/// friction force as an arrow scaled to its largest value, the block coloured by phase.
pub(super) fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    r: &Results,
    st: &Style,
) -> Result<Drawn, PlotError> {
    root.fill(&WHITE).map_err(err)?;
    let s = &r.series;
    let (t, y, f, ph) = (
        s.col(BlockColumn::Time),
        s.col(BlockColumn::Y),
        s.col(BlockColumn::Friction),
        s.col(BlockColumn::Phase),
    );
    let t_s = st.cursor_s.unwrap_or(0.0);
    let Some(k) = sample_at(t, t_s) else {
        return note(root, "No record to animate.", st);
    };
    let (w, h) = root.dim_in_pixel();
    let (w, h) = (f64::from(w), f64::from(h));
    // Displacement about the record's mean, scaled so that the largest swing is 12 % of
    // the width; the block's drawn length stands for SCHEMATIC_BLOCK_LENGTH_M.
    let mean = y.iter().sum::<f64>() / y.len().max(1) as f64;
    let swing = y.iter().map(|v| (v - mean).abs()).fold(0.0, f64::max);
    let block_px = 0.2 * w;
    let scale_px_per_m = block_px / SCHEMATIC_BLOCK_LENGTH_M;
    let k_px_per_m = if swing > 0.0 {
        0.12 * w / swing
    } else {
        scale_px_per_m
    };
    let exaggeration = k_px_per_m / scale_px_per_m;
    let tread_y = (0.72 * h) as i32;
    let travel = tread_travel_m(&r.wheel, t[k]);
    // The tread moves at the drawing's own scale (not exaggerated like the block).
    tread(root, tread_y, travel * scale_px_per_m, st)?;
    let wall_x = (0.06 * w) as i32;
    root.draw(&Rectangle::new(
        [
            (wall_x - st.px(8.0) as i32, (0.28 * h) as i32),
            (wall_x, tread_y - st.px(4.0) as i32),
        ],
        INK.mix(0.6).filled(),
    ))
    .map_err(err)?;
    let bx = 0.5 * w - 0.5 * block_px + (y[k] - mean) * k_px_per_m;
    let (bx0, bx1) = (bx.round() as i32, (bx + block_px).round() as i32);
    let (by0, by1) = ((0.42 * h) as i32, tread_y - 1);
    let (colour, phase_name) = phase_colour(ph.get(k).copied().unwrap_or(0.0));
    root.draw(&Rectangle::new(
        [(bx0, by0), (bx1, by1)],
        colour.mix(0.75).filled(),
    ))
    .map_err(err)?;
    root.draw(&Rectangle::new([(bx0, by0), (bx1, by1)], st.line(INK, 1.0)))
        .map_err(err)?;
    let ys = by0 + (by1 - by0) / 3;
    let yd = by0 + 2 * (by1 - by0) / 3;
    root.draw(&PathElement::new(
        zigzag((wall_x, ys), (bx0, ys), 6, f64::from(st.px(7.0))),
        st.line(INK, 1.5),
    ))
    .map_err(err)?;
    // Damper: a rod into a cup.
    let mid = (wall_x + bx0) / 2;
    let cup = st.px(9.0) as i32;
    root.draw(&PathElement::new(
        vec![(wall_x, yd), (mid - cup, yd)],
        st.line(INK, 1.5),
    ))
    .map_err(err)?;
    root.draw(&PathElement::new(
        vec![
            (mid + cup, yd - cup),
            (mid - cup, yd - cup),
            (mid - cup, yd + cup),
            (mid + cup, yd + cup),
        ],
        st.line(INK, 1.5),
    ))
    .map_err(err)?;
    root.draw(&PathElement::new(
        vec![(mid, yd - cup + 3), (mid, yd + cup - 3)],
        st.line(INK, 2.0),
    ))
    .map_err(err)?;
    root.draw(&PathElement::new(
        vec![(mid, yd), (bx0, yd)],
        st.line(INK, 1.5),
    ))
    .map_err(err)?;
    let fmax = f.iter().map(|v| v.abs()).fold(1e-300, f64::max);
    let fx = f.get(k).copied().unwrap_or(0.0);
    let len = 0.18 * w * fx / fmax;
    let cx = (bx0 + bx1) / 2;
    let ay = tread_y - st.px(8.0) as i32;
    arrow(
        root,
        (cx, ay),
        (cx + len.round() as i32, ay),
        st.line(ORANGE, 3.0),
        f64::from(st.px(9.0)),
    )?;
    let vw = s.col(BlockColumn::VWheel).get(k).copied().unwrap_or(0.0);
    let line_h = st.px(16.0) as i32;
    let x0 = st.px(8.0) as i32;
    text_at(
        root,
        format!("t = {:.4} s   phase: {phase_name}", t[k]),
        (x0, st.px(6.0) as i32),
        13.0,
        st,
    )?;
    text_at(
        root,
        format!("tread v_w = {vw:.3} m/s →   friction F = {fx:.0} N (arrow: F / {fmax:.0} N)"),
        (x0, st.px(6.0) as i32 + line_h),
        11.0,
        st,
    )?;
    text_at(
        root,
        format!(
            "block displacement y − ȳ = {:.3} mm, drawn ×{} (the block stands for {:.0} mm)",
            (y[k] - mean) * 1e3,
            study::scenario::fmt_num(
                format!("{exaggeration:.2e}")
                    .parse()
                    .unwrap_or(exaggeration)
            ),
            SCHEMATIC_BLOCK_LENGTH_M * 1e3
        ),
        (x0, st.px(6.0) as i32 + 2 * line_h),
        11.0,
        st,
    )?;
    done(root)
}

/// The figure's text alternative: one sentence with the numbers that matter.
pub(super) fn summary(r: &Results) -> String {
    format!(
        "The block on its spring and damper above the moving tread; {}.",
        stick_words(r)
    )
}
