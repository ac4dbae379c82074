//! The Poincaré section of the run: the block's displacement each time its velocity
//! falls through zero (its largest y in that swing, the section of the steady-state
//! diagram), drawn as a return map y_{n+1} against y_n beside the diagonal. A limit cycle
//! is one point on the diagonal, a transient a trail of points walking to it, a period
//! doubling two points either side of it, a torus a closed curve; during a stop the
//! point drifts as the wheel slows.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::kit::table::*;
use crate::kit::*;
use study::results::Results;

/// The section's crossings of `r`: (t [s], y [m]) where ẏ falls through 0, located by
/// linear interpolation between samples.
pub fn section_points(r: &Results) -> Vec<(f64, f64)> {
    let s = &r.series;
    let (t, y, v) = (
        s.col(BlockColumn::Time),
        s.col(BlockColumn::Y),
        s.col(BlockColumn::Ydot),
    );
    let n = t.len().min(y.len()).min(v.len());
    (1..n)
        .filter(|&i| v[i - 1] > 0.0 && v[i] <= 0.0)
        .map(|i| {
            let w = v[i - 1] / (v[i - 1] - v[i]);
            (
                t[i - 1] + w * (t[i] - t[i - 1]),
                y[i - 1] + w * (y[i] - y[i - 1]),
            )
        })
        .collect()
}

/// The plot's caption.
const CAPTION: &str = "Poincaré section: y at each ẏ = 0 ↓, against the one before";

/// (19) The return map of the section's points, coloured from the run's start (dark)
/// to its end (bright).
pub(super) fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    r: &Results,
    st: &Style,
) -> Result<Drawn, PlotError> {
    root.fill(&WHITE).map_err(err)?;
    let pts = section_points(r);
    if pts.len() < 2 {
        return note(
            root,
            "The block's velocity never falls through zero twice: the run has no section to draw.",
            st,
        );
    }
    let mm: Vec<(f64, f64, f64)> = pts
        .windows(2)
        .map(|w| (w[0].1 * 1e3, w[1].1 * 1e3, w[1].0))
        .collect();
    let (lo, hi) = range(mm.iter().flat_map(|p| [p.0, p.1]));
    let mut chart = ChartBuilder::on(root)
        .margin(st.px(8.0))
        .caption(CAPTION, caption_font(root, CAPTION, 13.0, st))
        .x_label_area_size(x_area(st))
        .y_label_area_size(y_area(root, (lo, hi), st)?)
        .build_cartesian_2d(lo..hi, lo..hi)
        .map_err(err)?;
    axes(&mut chart, "yₙ [mm]", "yₙ₊₁ [mm]", st)?;
    chart
        .draw_series(LineSeries::new([(lo, lo), (hi, hi)], GREY.stroke_width(1)))
        .map_err(err)?;
    let t_end = r
        .series
        .col(BlockColumn::Time)
        .last()
        .copied()
        .unwrap_or(1.0)
        .max(1e-12);
    let size = st.px(3.0) as i32;
    chart
        .draw_series(
            mm.iter()
                .map(|&(a, b, t)| Circle::new((a, b), size, heat(t / t_end).filled())),
        )
        .map_err(err)?;
    done(root)
}

/// The figure's text alternative.
pub(super) fn summary(r: &Results) -> String {
    let pts = section_points(r);
    match pts.len() {
        0 | 1 => "The block's velocity never falls through zero twice: no section.".to_owned(),
        n => {
            let tail: Vec<f64> = pts.iter().rev().take(5).map(|p| p.1).collect();
            let (a, b) = range(tail.iter().copied());
            let settled = b - a <= 1e-3 * a.abs().max(b.abs()).max(1e-12);
            format!(
                "{n} crossings of the section ẏ = 0 ↓; the last five at y = {:.4}–{:.4} mm{}.",
                a * 1e3,
                b * 1e3,
                if settled {
                    ", one point: the run has settled on a cycle"
                } else {
                    ", still moving: a transient, or a cycle that changes with the wheel's speed"
                }
            )
        }
    }
}

/// The first crossings as a table.
pub(super) fn table(r: &Results) -> DataTable {
    let pts = section_points(r);
    DataTable {
        headers: vec!["n".into(), "t [s]".into(), "yₙ [mm]".into()],
        rows: pts
            .iter()
            .take(TABLE_ROWS)
            .enumerate()
            .map(|(i, p)| vec![format!("{}", i + 1), num(p.0), num(p.1 * 1e3)])
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use study::scenario::Scenario;

    #[test]
    fn a_stick_slip_cycle_is_one_point_and_its_peak_is_popp_and_stelters() {
        // belt-stick-slip settles after its first stick: every later crossing is the
        // cycle's largest y, μ_K N/k + √(Δ² + (v_b/ω)²) = 45.03 mm.
        let r = study::run(&Scenario::preset("belt-stick-slip").unwrap()).unwrap();
        let pts = section_points(&r);
        assert!(pts.len() >= 5, "{}", pts.len());
        let (delta, vw) = (0.015f64, 0.1f64 / 100.0);
        let peak = 0.03 + (delta * delta + vw * vw).sqrt();
        for p in &pts[1..] {
            // Linear interpolation between 10 kHz samples misses the top of the swing
            // by up to ½ω²R·Δt²/y ≈ 4·10⁻⁶ of it.
            assert!((p.1 - peak).abs() < 1e-5 * peak, "{p:?} vs {peak}");
        }
        assert!(
            summary(&r).contains("settled on a cycle"),
            "{}",
            summary(&r)
        );
    }

    #[test]
    fn a_ring_down_walks_to_steady_sliding() {
        // The paper's block rings down about its slowly moving deflection: the points
        // are not one, and they shrink towards the diagonal.
        let r = study::run(&Scenario::preset("paper-cast-iron").unwrap()).unwrap();
        let pts = section_points(&r);
        assert!(pts.len() > 20);
        assert!(summary(&r).contains("still moving"), "{}", summary(&r));
    }
}
