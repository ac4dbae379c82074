//! LuGre's laboratory experiments at the scenario's N and m: the steady-state curve,
//! presliding, the break-away force against the rate, and frictional lag.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::kit::table::{num, DataTable};
use crate::kit::*;
use crate::kit::{BLUE, GREEN, ORANGE, RED};
use study::results::Results;

type Line = (Vec<(f64, f64)>, RGBColor);

/// One panel: its title, axis titles and lines.
fn panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    x: &str,
    y: &str,
    lines: &[Line],
    st: &Style,
) -> Result<(), PlotError> {
    let (xlo, xhi) = range(lines.iter().flat_map(|l| l.0.iter().map(|p| p.0)));
    let (ylo, yhi) = range(lines.iter().flat_map(|l| l.0.iter().map(|p| p.1)));
    let mut chart = ChartBuilder::on(area)
        .margin(st.px(8.0))
        .caption(title, caption_font(area, title, 12.0, st))
        .x_label_area_size(x_area(st))
        .y_label_area_size(y_area(area, (ylo, yhi), st)?)
        .build_cartesian_2d(xlo..xhi, ylo..yhi)
        .map_err(err)?;
    axes(&mut chart, x, y, st)?;
    for (pts, c) in lines {
        chart
            .draw_series(LineSeries::new(pts.iter().copied(), st.line(*c, 1.6)))
            .map_err(err)?;
        if pts.len() < 12 {
            chart
                .draw_series(pts.iter().map(|&p| Circle::new(p, st.px(3.0), c.filled())))
                .map_err(err)?;
        }
    }
    Ok(())
}

/// (LuGre) The four experiments in a 2 × 2 grid.
pub(super) fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    r: &Results,
    st: &Style,
) -> Result<Drawn, PlotError> {
    root.fill(&WHITE).map_err(err)?;
    let Some(l) = r.lugre.as_ref() else {
        return note(
            root,
            "LuGre's laboratory experiments are drawn with material = lugre.",
            st,
        );
    };
    let panels = root.split_evenly((2, 2));
    let mm = |v: f64| v * 1e3;
    let steady: Vec<(f64, f64)> = l.steady.iter().map(|p| (mm(p[0]), p[1])).collect();
    let pre: Vec<(f64, f64)> = l
        .presliding
        .force_n
        .iter()
        .zip(&l.presliding.displacement_m)
        .map(|(f, x)| (x * 1e6, *f))
        .collect();
    let brk: Vec<(f64, f64)> = l
        .break_away
        .points
        .iter()
        .map(|p| (p.rate_n_s.log10(), p.force_n))
        .collect();
    let fs = l.break_away.slow_limit_n;
    let fs_line = match (brk.first(), brk.last()) {
        (Some(a), Some(b)) => vec![(a.0, fs), (b.0, fs)],
        _ => Vec::new(),
    };
    let colours = [GREEN, BLUE, RED];
    let lag: Vec<Line> = l
        .frictional_lag
        .loops
        .iter()
        .zip(colours)
        .map(|(lp, c)| {
            (
                lp.v_m_s
                    .iter()
                    .zip(&lp.force_n)
                    .map(|(v, f)| (mm(*v), *f))
                    .collect(),
                c,
            )
        })
        .collect();
    panel(
        &panels[0],
        "Steady state F_ss(v)",
        "v [mm/s]",
        "F [N]",
        &[(steady, BLUE)],
        st,
    )?;
    panel(
        &panels[1],
        "Presliding: 0.95 F_S and back",
        "x [µm]",
        "F_ext [N]",
        &[(pre, BLUE)],
        st,
    )?;
    panel(
        &panels[2],
        "Break-away force (grey: F_S)",
        "log₁₀ rate [N/s]",
        "F [N]",
        &[(fs_line, GREY), (brk, ORANGE)],
        st,
    )?;
    panel(
        &panels[3],
        "Frictional lag: ω = 1, 10, 25 rad/s",
        "v [mm/s]",
        "F [N]",
        &lag,
        st,
    )?;
    done(root)?;
    Ok(Drawn::default())
}

/// The figure's text alternative.
pub(super) fn summary(r: &Results) -> String {
    match r.lugre.as_ref() {
        None => "LuGre's laboratory experiments are drawn with material = lugre.".to_owned(),
        Some(l) => {
            let b = &l.break_away.points;
            format!(
                "LuGre at N = {} N: presliding moves the body {} m under 0.95 F_S; the break-away force goes from {} N to {} N as the rate rises from {} to {} N/s; the frictional-lag loops open with the frequency.",
                num(l.normal_force_n),
                num(l.presliding.peak_displacement_m),
                num(b.first().map_or(0.0, |p| p.force_n)),
                num(b.last().map_or(0.0, |p| p.force_n)),
                num(b.first().map_or(0.0, |p| p.rate_n_s)),
                num(b.last().map_or(0.0, |p| p.rate_n_s)),
            )
        }
    }
}

/// The break-away readings as a table.
pub(super) fn table(r: &Results) -> DataTable {
    DataTable {
        headers: vec!["rate [N/s]".into(), "break-away force [N]".into()],
        rows: r.lugre.as_ref().map_or(Vec::new(), |l| {
            l.break_away
                .points
                .iter()
                .map(|p| vec![num(p.rate_n_s), num(p.force_n)])
                .collect()
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::svg_of;
    use study::scenario::Scenario;

    /// Drawn with LuGre: four panels with their titles; without: the note.
    #[test]
    fn the_four_experiments_are_drawn_with_lugre_only() {
        let r = study::run(&Scenario::lugre_stick_slip()).unwrap();
        let svg = svg_of("lugre-lab", &r);
        if let Ok(p) = std::env::var("BRAKEVIB_SVG") {
            let _ = std::fs::write(p, &svg);
        }
        for title in ["Steady state", "Presliding", "Break-away", "Frictional lag"] {
            assert!(svg.contains(title), "{title}");
        }
        assert!(svg.matches("<polyline").count() >= 6);
        let plain = study::run(&Scenario::paper_cast_iron()).unwrap();
        assert!(svg_of("lugre-lab", &plain).contains("material = lugre"));
    }
}
