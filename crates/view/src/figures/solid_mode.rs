//! The solid model's first bending mode: its deformed outline and an oblique view.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::kit::BLUE;
use crate::kit::*;
use study::results::Results;

/// (17) The solid's first bending mode: the deformed half-section (r, z) over the
/// undeformed one, and a 3-D outline (oblique view of the deformed surface).
pub(super) fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    r: &Results,
    st: &Style,
) -> Result<Drawn, PlotError> {
    root.fill(&WHITE).map_err(err)?;
    let Some(sr) = solid_or_note(root, r, st)? else {
        return Ok(Drawn::default());
    };
    let sol = &sr.solution;
    let Some(mode) = sol
        .first(physics::modal::SolidModeKind::Bending)
        .or(sol.modes.first())
    else {
        return note(
            root,
            &format!(
                "The solid model has no mode below {:.0} Hz.",
                sr.max_frequency_hz
            ),
            st,
        );
    };
    let mesh = &sol.mesh;
    let mm = |v: f64| v * 1000.0;
    let length_m = mesh.nodes.iter().map(|n| n[1]).fold(0.0, f64::max);
    let radius_m = mesh.nodes.iter().map(|n| n[0]).fold(0.0, f64::max);
    let scale_m = 0.08 * length_m.max(radius_m);
    let caption = format!(
        "Solid mode {}: n = {}, {} {}, {:.1} Hz (largest displacement drawn as {:.1} mm)",
        mode.index,
        mode.harmonic,
        mode.kind,
        mode.order,
        mode.frequency_hz,
        mm(scale_m)
    );
    let (title, body) = root.split_vertically(st.px(22.0));
    let font = caption_font(root, &caption, 13.0, st);
    title
        .draw(&Text::new(
            caption,
            (st.px(8.0) as i32, st.px(4.0) as i32),
            font,
        ))
        .map_err(err)?;
    let (left, right) = body.split_horizontally(body.dim_in_pixel().0 / 2);
    // Half-section: z along x, r up.
    let undeformed: Vec<(f64, f64)> = mesh
        .outline
        .iter()
        .filter_map(|&i| mesh.nodes.get(i).map(|n| (mm(n[1]), mm(n[0]))))
        .collect();
    let deformed: Vec<(f64, f64)> = mode
        .deformed_outline(mesh, scale_m)
        .iter()
        .map(|p| (mm(p[1]), mm(p[0])))
        .collect();
    let (x_lo, x_hi) = range(undeformed.iter().chain(&deformed).map(|p| p.0));
    let (y_lo, y_hi) = range(undeformed.iter().chain(&deformed).map(|p| p.1).chain([0.0]));
    let mut chart = ChartBuilder::on(&left)
        .margin(st.px(6.0))
        .x_label_area_size(x_area(st))
        .y_label_area_size(y_area(root, (y_lo, y_hi), st)?)
        .build_cartesian_2d(x_lo..x_hi, y_lo..y_hi)
        .map_err(err)?;
    axes(&mut chart, "z [mm]", "r [mm]", st)?;
    let closed = |mut v: Vec<(f64, f64)>| {
        if let Some(&p) = v.first() {
            v.push(p);
        }
        v
    };
    chart
        .draw_series(std::iter::once(PathElement::new(
            closed(undeformed),
            st.line(GREY, 1.0),
        )))
        .map_err(err)?;
    chart
        .draw_series(LineSeries::new(closed(deformed), st.line(BLUE, 1.6)))
        .map_err(err)?;
    legend(
        &left,
        chart.plotting_area().get_pixel_range(),
        &[("undeformed", GREY), ("half-section at θ = 0", BLUE)],
        Corner::UpperRight,
        st,
    )?;
    // 3-D outline: the half-section at four angles and rings round the surface, in an
    // oblique view (screen x = z + 0.5 y, screen y = x + 0.35 y).
    let project = |p: [f64; 3]| (mm(p[2] + 0.5 * p[1]), mm(p[0] + 0.35 * p[1]));
    let mut lines: Vec<Vec<(f64, f64)>> = Vec::new();
    for q in 0..4 {
        let theta = f64::from(q) * std::f64::consts::FRAC_PI_2;
        lines.push(
            mesh.outline
                .iter()
                .filter_map(|&i| mode.deformed_point(mesh, i, theta, scale_m))
                .map(project)
                .collect(),
        );
    }
    let surface: Vec<usize> = mesh
        .outline
        .iter()
        .copied()
        .filter(|&i| mesh.nodes.get(i).is_some_and(|n| n[0] > 0.999 * radius_m))
        .collect();
    let step = (surface.len() / 10).max(1);
    for &i in surface.iter().step_by(step).chain(surface.last()) {
        let ring: Vec<(f64, f64)> = (0..=36)
            .filter_map(|k| {
                let theta = f64::from(k) * std::f64::consts::TAU / 36.0;
                mode.deformed_point(mesh, i, theta, scale_m)
            })
            .map(project)
            .collect();
        lines.push(ring);
    }
    let (x_lo, x_hi) = range(lines.iter().flatten().map(|p| p.0));
    let (y_lo, y_hi) = range(lines.iter().flatten().map(|p| p.1));
    let mut chart = ChartBuilder::on(&right)
        .margin(st.px(6.0))
        .x_label_area_size(x_area(st))
        .y_label_area_size(y_area(root, (y_lo, y_hi), st)?)
        .build_cartesian_2d(x_lo..x_hi, y_lo..y_hi)
        .map_err(err)?;
    axes(&mut chart, "z + y/2 [mm]", "x + 0.35 y [mm]", st)?;
    for l in lines {
        chart
            .draw_series(LineSeries::new(l, st.line(BLUE, 1.0)))
            .map_err(err)?;
    }
    done(root)
}
