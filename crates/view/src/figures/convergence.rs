//! The beam model's frequencies of the compensator's first modes against the number of elements, with the paper's Fig. 17 beside them.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::kit::table::*;
use crate::kit::*;
use crate::kit::{BLUE, GREEN, RED};
use study::results::Results;

/// (6) Mesh convergence of the first two bending modes (the paper's Fig. 17).
pub(super) fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    r: &Results,
    st: &Style,
) -> Result<Drawn, PlotError> {
    root.fill(&WHITE).map_err(err)?;
    let c = &r.convergence;
    let n_max = c.last().map_or(128.0, |p| f64::from(p.elements)).max(2.0);
    let (a_lo, a_hi) = range(c.iter().map(|p| p.f1_hz).chain([216.5]));
    let (b_lo, b_hi) = range(c.iter().filter_map(|p| p.f2_hz).chain([1298.3]));
    // Both curves rise to the paper's lines across the whole width: the legend gets a
    // band of its own above them.
    let entries = [
        ("f₁ (left axis)", BLUE),
        ("f₂ (right axis)", GREEN),
        ("paper: 216.5 / 1298.3 Hz", RED),
    ];
    let meshes: Vec<f64> = c.iter().map(|p| f64::from(p.elements)).collect();
    let x_axis = || {
        (1.0..n_max * 1.2)
            .log_scale()
            .with_key_points(meshes.clone())
    };
    let caption = "Mesh convergence of modes 1 and 2";
    let cap_font = caption_font(root, caption, 13.0, st);
    let plot_h = plot_height(root, caption, &cap_font, st.px(8.0), x_area(st))?;
    let a_hi = legend_room(root, &entries, (a_lo, a_hi), plot_h, st)?;
    let b_hi = legend_room(root, &entries, (b_lo, b_hi), plot_h, st)?;
    let mut chart = ChartBuilder::on(root)
        .margin(st.px(8.0))
        .caption(caption, cap_font.clone())
        .x_label_area_size(x_area(st))
        .y_label_area_size(y_area(root, (a_lo, a_hi), st)?)
        .right_y_label_area_size(y_area(root, (b_lo, b_hi), st)?)
        .build_cartesian_2d(x_axis(), a_lo..a_hi)
        .map_err(err)?
        .set_secondary_coord(x_axis(), b_lo..b_hi);
    // Label the meshes that were computed, not every log tick: they are the axis's key
    // points (plotters' own log ticks, 1–9, 10–90, …, left 16, 32 and 64 without a
    // label; a stepped rod's first mesh is its segment count, 3 or 5).
    let ny = label_counts(&chart, st)?.1;
    let ty = ticks::Ticks::with_labels(a_lo, a_hi, ny);
    chart
        .configure_mesh()
        .y_labels(ny)
        .x_desc("elements (log)")
        .y_desc("f₁ [Hz]")
        .y_label_formatter(&|v| ty.label(*v))
        .x_label_formatter(&|v| {
            if meshes.iter().any(|m| (m - v).abs() < 1e-6) {
                format!("{v:.0}")
            } else {
                String::new()
            }
        })
        .label_style(st.font(TICK_PT))
        .axis_desc_style(st.font(AXIS_TITLE_PT))
        .light_line_style(WHITE.mix(0.0))
        .draw()
        .map_err(err)?;
    secondary_axis(&mut chart, "f₂ [Hz]", st)?;
    let p1: Vec<(f64, f64)> = c.iter().map(|p| (f64::from(p.elements), p.f1_hz)).collect();
    let p2: Vec<(f64, f64)> = c
        .iter()
        .filter_map(|p| Some((f64::from(p.elements), p.f2_hz?)))
        .collect();
    let mut ink = Ink::default();
    ink.add(root, &chart, &p1);
    ink.add(root, &chart, &[(1.0, 216.5), (n_max * 1.2, 216.5)]);
    {
        let sec = chart.borrow_secondary();
        ink.add(root, sec, &p2);
        ink.add(root, sec, &[(1.0, 1298.3), (n_max * 1.2, 1298.3)]);
    }
    chart
        .draw_series(LineSeries::new(p1.clone(), st.line(BLUE, 1.5)))
        .map_err(err)?;
    chart
        .draw_series(
            p1.iter()
                .map(|&p| Circle::new(p, st.px(3.0), BLUE.filled())),
        )
        .map_err(err)?;
    chart
        .draw_secondary_series(LineSeries::new(p2.clone(), st.line(GREEN, 1.5)))
        .map_err(err)?;
    chart
        .draw_secondary_series(
            p2.iter()
                .map(|&p| Circle::new(p, st.px(3.0), GREEN.filled())),
        )
        .map_err(err)?;
    chart
        .draw_series(std::iter::once(PathElement::new(
            vec![(1.0, 216.5), (n_max * 1.2, 216.5)],
            st.line(RED, 1.0),
        )))
        .map_err(err)?;
    chart
        .draw_secondary_series(std::iter::once(PathElement::new(
            vec![(1.0, 1298.3), (n_max * 1.2, 1298.3)],
            st.line(RED, 1.0),
        )))
        .map_err(err)?;
    legend_clear(
        root,
        chart.plotting_area().get_pixel_range(),
        &entries,
        &ink,
        st,
    )?;
    done(root)
}

/// The figure's text alternative: one sentence with the numbers that matter.
pub(super) fn summary(r: &Results) -> String {
    {
        let last = r.convergence.last();
        format!(
                "The first bending frequency against the element count converges to {} with {} elements.",
                last.map_or("–".into(), |c| format!("{:.2} Hz", c.f1_hz)),
                last.map_or(0, |c| c.elements)
            )
    }
}

/// The figure's data as a small table.
pub(super) fn table(r: &Results) -> DataTable {
    DataTable {
        headers: vec!["elements".into(), "f₁ [Hz]".into(), "f₂ [Hz]".into()],
        rows: r
            .convergence
            .iter()
            .map(|c| {
                vec![
                    c.elements.to_string(),
                    num(c.f1_hz),
                    c.f2_hz.map_or("–".into(), num),
                ]
            })
            .collect(),
    }
}
