//! The mode-coupling block on its two inclined springs and the contact spring, moving, with the normal and friction forces as arrows.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::kit::sketch::*;
use crate::kit::GREEN;
use crate::kit::*;
use study::results::Results;

/// (15) The mode-coupling block at time `st.cursor_s`: its two springs at their angles
/// and the contact spring, displaced by (x, y) of the nonlinear run (exaggerated, factor
/// stated), the normal and friction forces as arrows, the block coloured by phase.
pub(super) fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    r: &Results,
    st: &Style,
) -> Result<Drawn, PlotError> {
    root.fill(&WHITE).map_err(err)?;
    let Some(resp) = r.mode_coupling.as_ref().and_then(|m| m.response.as_ref()) else {
        return note(root, "Set model = mode-coupling to see its block move.", st);
    };
    let (t, x, y) = (
        resp.col(CoupledColumn::Time),
        resp.col(CoupledColumn::X),
        resp.col(CoupledColumn::Y),
    );
    let (n, f, ph) = (
        resp.col(CoupledColumn::Normal),
        resp.col(CoupledColumn::Friction),
        resp.col(CoupledColumn::Phase),
    );
    let Some(k) = sample_at(t, st.cursor_s.unwrap_or(0.0)) else {
        return note(root, "No record to animate.", st);
    };
    let (w, h) = root.dim_in_pixel();
    let (w, h) = (f64::from(w), f64::from(h));
    let (xe, ye) = (resp.equilibrium_x_m, resp.equilibrium_y_m);
    let swing = x
        .iter()
        .zip(y)
        .map(|(a, b)| (a - xe).abs().max((b - ye).abs()))
        .fold(0.0, f64::max);
    let block_px = 0.16 * h.min(w);
    let scale = block_px / SCHEMATIC_COUPLING_BLOCK_M;
    let kpx = if swing > 0.0 {
        0.12 * h.min(w) / swing
    } else {
        scale
    };
    let exaggeration = kpx / scale;
    let tread_y = (0.8 * h) as i32;
    let travel = tread_travel_m(&r.wheel, t[k]);
    tread(root, tread_y, travel * scale, st)?;
    // y points towards the tread (down in the picture).
    let (cx, cy) = (0.5 * w + (x[k] - xe) * kpx, 0.55 * h + (y[k] - ye) * kpx);
    let half = block_px / 2.0;
    let p = |a: f64, b: f64| (a.round() as i32, b.round() as i32);
    let p_in = r
        .mode_coupling
        .as_ref()
        .map(|_| (r.scenario.mc_alpha1_deg, r.scenario.mc_alpha2_deg));
    let (a1, a2) = p_in.unwrap_or((30.0, 150.0));
    let reach = 0.32 * h;
    for (alpha, label) in [(a1, "k₁"), (a2, "k₂")] {
        let (s, c) = alpha.to_radians().sin_cos();
        // The spring runs from the block against its direction (cos α, sin α).
        let anchor = (0.5 * w - reach * c, 0.55 * h - reach * s);
        root.draw(&PathElement::new(
            zigzag(p(anchor.0, anchor.1), p(cx, cy), 5, f64::from(st.px(6.0))),
            st.line(INK, 1.5),
        ))
        .map_err(err)?;
        root.draw(&Circle::new(
            p(anchor.0, anchor.1),
            st.px(4.0),
            INK.filled(),
        ))
        .map_err(err)?;
        text_at(
            root,
            label.to_owned(),
            p(anchor.0 + 6.0, anchor.1 - 4.0),
            12.0,
            st,
        )?;
    }
    let (colour, phase_name) = phase_colour(ph.get(k).copied().unwrap_or(0.0));
    root.draw(&Rectangle::new(
        [p(cx - half, cy - half), p(cx + half, cy + half)],
        colour.mix(0.75).filled(),
    ))
    .map_err(err)?;
    // The contact spring to the tread (drawn while in contact).
    let bottom = (cy + half).round() as i32;
    if ph.get(k).copied().unwrap_or(0.0) != 2.0 && bottom < tread_y {
        root.draw(&PathElement::new(
            zigzag(
                (cx.round() as i32, bottom),
                (cx.round() as i32, tread_y),
                3,
                f64::from(st.px(5.0)),
            ),
            st.line(GREEN, 1.5),
        ))
        .map_err(err)?;
    }
    let nmax = n.iter().copied().fold(1e-300, f64::max);
    let fmax = f.iter().map(|v| v.abs()).fold(1e-300, f64::max);
    let arrow_len = 0.2 * h.min(w);
    let nk = n.get(k).copied().unwrap_or(0.0);
    let fk = f.get(k).copied().unwrap_or(0.0);
    // Contact forces on the block: N pushes it away from the tread (up), F along x.
    arrow(
        root,
        p(cx - half * 0.5, cy + half),
        p(cx - half * 0.5, cy + half - arrow_len * nk / nmax),
        st.line(GREEN, 3.0),
        f64::from(st.px(8.0)),
    )?;
    arrow(
        root,
        p(cx, cy + half - 4.0),
        p(cx + arrow_len * fk / fmax, cy + half - 4.0),
        st.line(ORANGE, 3.0),
        f64::from(st.px(8.0)),
    )?;
    let x0 = st.px(8.0) as i32;
    let line_h = st.px(16.0) as i32;
    text_at(
        root,
        format!("t = {:.4} s   phase: {phase_name}", t[k]),
        (x0, st.px(6.0) as i32),
        13.0,
        st,
    )?;
    text_at(
        root,
        format!("N = {nk:.0} N (green), F = {fk:.0} N (orange)"),
        (x0, st.px(6.0) as i32 + line_h),
        11.0,
        st,
    )?;
    text_at(
        root,
        format!(
            "x − x_eq = {:.2} µm, y − y_eq = {:.2} µm, drawn ×{} (the block stands for {:.0} mm)",
            (x[k] - xe) * 1e6,
            (y[k] - ye) * 1e6,
            study::scenario::fmt_num(
                format!("{exaggeration:.2e}")
                    .parse()
                    .unwrap_or(exaggeration)
            ),
            SCHEMATIC_COUPLING_BLOCK_M * 1e3
        ),
        (x0, st.px(6.0) as i32 + 2 * line_h),
        11.0,
        st,
    )?;
    done(root)
}
