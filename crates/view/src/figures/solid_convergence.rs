//! The axisymmetric solid model's frequencies against the mesh size, with the beam's beside them.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::kit::table::*;
use crate::kit::*;
use crate::kit::{BLUE, GREEN, RED};
use study::results::Results;

/// (16) The solid's first bending, torsion and axial frequencies against element size
/// (as the paper's Fig. 17), one panel each, with the beam's value as a line.
pub(super) fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    r: &Results,
    st: &Style,
) -> Result<Drawn, PlotError> {
    root.fill(&WHITE).map_err(err)?;
    let Some(sr) = solid_or_note(root, r, st)? else {
        return Ok(Drawn::default());
    };
    let (title, body) = root.split_vertically(st.px(22.0));
    let caption = format!(
        "Solid model: mesh convergence down to h = {} mm ({} DOF)",
        fmt_mm(sr.mesh_mm),
        sr.dof
    );
    title
        .draw(&Text::new(
            caption.clone(),
            (st.px(8.0) as i32, st.px(4.0) as i32),
            caption_font(root, &caption, 13.0, st),
        ))
        .map_err(err)?;
    let panels = body.split_evenly((1, 3));
    let h_max = sr
        .convergence
        .iter()
        .map(|p| p.mesh_mm)
        .fold(sr.mesh_mm, f64::max);
    let h_lo = sr.mesh_mm * 0.8;
    let h_hi = h_max * 1.25;
    type Pick = fn(&physics::modal::SolidConvergencePoint) -> Option<f64>;
    let rows: [(ModeKind, &str, Pick, RGBColor); 3] = [
        (ModeKind::Bending, "f bending [Hz]", |p| p.bending_hz, BLUE),
        (ModeKind::Torsion, "f torsion [Hz]", |p| p.torsion_hz, GREEN),
        (ModeKind::Axial, "f axial [Hz]", |p| p.axial_hz, MAGENTA),
    ];
    for (panel, (kind, y_desc, pick, colour)) in panels.iter().zip(rows) {
        let pts: Vec<(f64, f64)> = sr
            .convergence
            .iter()
            .filter_map(|p| Some((p.mesh_mm, pick(p)?)))
            .collect();
        let beam = sr.compare(kind).and_then(|c| c.beam_hz);
        if pts.is_empty() {
            note(
                panel,
                &format!("No {kind} mode below {:.0} Hz.", sr.max_frequency_hz),
                st,
            )?;
            continue;
        }
        let (mut lo, mut hi) = range(pts.iter().map(|p| p.1).chain(beam));
        let min_span = 2e-3 * hi.abs().max(1.0);
        if hi - lo < min_span {
            let mid = 0.5 * (hi + lo);
            (lo, hi) = (mid - 0.5 * min_span, mid + 0.5 * min_span);
        }
        let mut chart = ChartBuilder::on(panel)
            .margin(st.px(6.0))
            .x_label_area_size(x_area(st))
            .y_label_area_size(y_area(root, (lo, hi), st)?)
            .build_cartesian_2d((h_lo..h_hi).log_scale(), lo..hi)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc("h [mm]")
            .y_desc(y_desc)
            .x_labels(4)
            .y_labels(4)
            .y_label_formatter(&|v| ticks::Ticks::new(lo, hi).label(*v))
            .label_style(st.font(TICK_PT))
            .axis_desc_style(st.font(AXIS_TITLE_PT))
            .light_line_style(WHITE.mix(0.0))
            .draw()
            .map_err(err)?;
        if let Some(b) = beam {
            chart
                .draw_series(std::iter::once(PathElement::new(
                    vec![(h_lo, b), (h_hi, b)],
                    st.line(RED, 1.0),
                )))
                .map_err(err)?;
        }
        chart
            .draw_series(LineSeries::new(pts.clone(), st.line(colour, 1.5)))
            .map_err(err)?;
        chart
            .draw_series(
                pts.iter()
                    .map(|&p| Circle::new(p, st.px(3.0), colour.filled())),
            )
            .map_err(err)?;
        let mut entries = vec![("solid", colour)];
        if beam.is_some() {
            entries.push(("beam", RED));
        }
        // The plotting area's pixels are the root's (a panel's own origin is not 0).
        legend(
            root,
            chart.plotting_area().get_pixel_range(),
            &entries,
            Corner::UpperRight,
            st,
        )?;
    }
    done(root)
}

/// The figure's text alternative: one sentence with the numbers that matter.
pub(super) fn summary(r: &Results) -> String {
    match r.compensator.analysis.solid.as_ref() {
        Some(sol) => {
            let first = sol.comparison.first();
            format!(
                    "Solid model at a {:.1} mm mesh ({} degrees of freedom): first {} mode {} Hz against the beam's {} Hz ({}).",
                    sol.mesh_mm,
                    sol.dof,
                    first.map_or("–".into(), |c| c.kind.to_string()),
                    first.and_then(|c| c.solid_hz).map_or("–".into(), num),
                    first.and_then(|c| c.beam_hz).map_or("–".into(), num),
                    first
                        .and_then(|c| c.difference_percent)
                        .map_or("–".into(), |d| format!("{d:+.2} %"))
                )
        }
        None => "Set compensator_model = solid to see the axisymmetric solid model.".into(),
    }
}

/// The figure's data as a small table.
pub(super) fn table(r: &Results) -> DataTable {
    DataTable {
        headers: vec![
            "mode".into(),
            "beam [Hz]".into(),
            "solid [Hz]".into(),
            "solid − beam [%]".into(),
        ],
        rows: r
            .compensator
            .analysis
            .solid
            .iter()
            .flat_map(|sol| sol.comparison.iter())
            .map(|c| {
                vec![
                    c.kind.to_string(),
                    c.beam_hz.map_or("–".into(), num),
                    c.solid_hz.map_or("–".into(), num),
                    c.difference_percent.map_or("–".into(), num),
                ]
            })
            .collect(),
    }
}
