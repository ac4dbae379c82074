//! Phase portraits: the friction force against v_rel, and the displacement against the velocity.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::kit::table::num;
use crate::kit::*;
use crate::kit::{BLUE, RED};
use study::results::Results;

/// (9) Phase portraits: the friction force against v_rel (the characteristic the motion
/// traces; stick is the vertical stretch at v_rel = 0, drawn in the stick colour) and
/// y against ẏ.
pub(super) fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    r: &Results,
    st: &Style,
) -> Result<Drawn, PlotError> {
    root.fill(&WHITE).map_err(err)?;
    let s = &r.series;
    let pick = |a: BlockColumn, b: BlockColumn| -> Vec<(f64, f64)> {
        s.col(a)
            .iter()
            .zip(s.col(b))
            .map(|(x, y)| (*x, *y))
            .collect()
    };
    let phase = s.col(BlockColumn::Phase);
    let halves = root.split_evenly((1, 2));
    let mut drawn = Drawn::default();
    for (k, (area, (xs, ys, xd, yd, title, xscale, yscale))) in halves
        .iter()
        .zip([
            (
                BlockColumn::VRel,
                BlockColumn::Friction,
                "v_rel [m/s]",
                "F_u [N]",
                "Friction force against v_rel",
                1.0,
                1.0,
            ),
            (
                BlockColumn::Ydot,
                BlockColumn::Y,
                "ẏ [m/s]",
                "y [mm]",
                "Displacement against velocity",
                1.0,
                1e3,
            ),
        ])
        .enumerate()
    {
        let pts: Vec<(f64, f64)> = pick(xs, ys)
            .into_iter()
            .map(|(x, y)| (x * xscale, y * yscale))
            .collect();
        let (xlo, xhi) = range(pts.iter().map(|p| p.0));
        // The force's axis spans its bulk: a start's transient runs off it, cut at its
        // end (the figure's text says how far it goes).
        let (ylo, yhi) = if k == 0 {
            bulk_axis(&pts.iter().map(|p| p.1).collect::<Vec<_>>())
        } else {
            range(pts.iter().map(|p| p.1))
        };
        let mut chart = ChartBuilder::on(area)
            .margin(st.px(8.0))
            .caption(title, caption_font(area, title, 12.0, st))
            .x_label_area_size(x_area(st))
            .y_label_area_size(y_area(area, (ylo, yhi), st)?)
            .build_cartesian_2d(xlo..xhi, ylo..yhi)
            .map_err(err)?;
        axes(&mut chart, xd, yd, st)?;
        let (px, py) = chart.plotting_area().get_pixel_range();
        drawn.xy[k] = Some(XyFrame {
            px: (px.start, px.end, py.start, py.end),
            x: (xlo, xhi),
            y: (ylo, yhi),
        });
        // Every sample within half a pixel of the drawn line (thinned in pixels, not
        // by a stride), one line per phase run: no line joins slip to stick.
        for run in path::runs(phase) {
            let stick = phase.get(run.start) == Some(&1.0);
            let c = if stick { RED } else { BLUE };
            for part in clip_y(pts.get(run).unwrap_or(&[]), ylo, yhi) {
                let drawn = path::thin(&chart, &part);
                chart
                    .draw_series(LineSeries::new(drawn, st.line(c, 1.0)))
                    .map_err(err)?;
            }
        }
    }
    done(root)?;
    Ok(drawn)
}

/// The figure's text alternative: one sentence with the numbers that matter.
pub(super) fn summary(r: &Results) -> String {
    let s = &r.series;
    let f = s.col(BlockColumn::Friction);
    let (lo, hi) = bulk_axis(f);
    let off = beyond(f, lo, hi).map_or(String::new(), |(n, far)| {
        format!(
            " {n} sample(s) of the force lie off its axis, up to F = {} N at v_rel = {} m/s.",
            num(f[far]),
            num(s
                .col(BlockColumn::VRel)
                .get(far)
                .copied()
                .unwrap_or(f64::NAN))
        )
    });
    format!(
            "The friction force against v_rel (stick is the vertical line at v_rel = 0) and y against ẏ; y spans {:.3} mm.{off}",
            (s.col(BlockColumn::Y).iter().copied().fold(f64::NEG_INFINITY, f64::max)
                - s.col(BlockColumn::Y).iter().copied().fold(f64::INFINITY, f64::min))
                * 1e3
        )
}
