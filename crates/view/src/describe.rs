//! Text alternatives of the plots: a one-line summary of what each plot shows, with the
//! numbers that matter, and a small table of its data, for screen readers, for a reader
//! who wants the numbers, and for print. Pure: from [`Results`] only.

use numerics::series::{Columns, Series};
use physics::contact::{BlockColumn, CoupledColumn};
use study::results::Results;
use study::scenario::Choice;

/// A plot's data as a small table: column headers with units, and rows of numbers
/// already formatted.
#[derive(Clone, Debug, PartialEq)]
pub struct DataTable {
    /// Column headers (with units).
    pub headers: Vec<String>,
    /// Rows, one string per column.
    pub rows: Vec<Vec<String>>,
}

/// Rows of a time-series table.
pub const TABLE_ROWS: usize = 12;

fn num(v: f64) -> String {
    if !v.is_finite() {
        return "–".into();
    }
    study::scenario::fmt_num(format!("{v:.4e}").parse().unwrap_or(v))
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |a, x| a.max(x.abs()))
}

fn stick_words(r: &Results) -> String {
    let n = r.response.stick_count;
    if n == 0 {
        "no stick".into()
    } else {
        format!(
            "{n} stick interval(s), {:.3} s in all, first at {:.4} s",
            r.response.stick_total_s,
            r.response.first_stick_s.unwrap_or(0.0)
        )
    }
}

/// The one-line summary of plot `id` (an id of [`crate::plots::PLOTS`]).
pub fn summary(id: &str, r: &Results) -> String {
    let s = &r.series;
    let rs = &r.response;
    let t_end = s.col(BlockColumn::Time).last().copied().unwrap_or(0.0);
    match id {
        "velocity" => format!(
            "Over {t_end:.3} s the wheel slows from {:.2} to {:.2} m/s; the block's velocity ẏ reaches {:.3} m/s at most; {}.",
            s.col(BlockColumn::VWheel).first().copied().unwrap_or(0.0),
            s.col(BlockColumn::VWheel).last().copied().unwrap_or(0.0),
            max_abs(s.col(BlockColumn::Ydot)),
            stick_words(r)
        ),
        "friction" => format!(
            "The friction force stays within ±{:.0} N and μ between {:.3} and {:.3} over the {t_end:.3} s record.",
            max_abs(s.col(BlockColumn::Friction)),
            s.col(BlockColumn::Mu).iter().copied().fold(f64::INFINITY, f64::min),
            s.col(BlockColumn::Mu).iter().copied().fold(f64::NEG_INFINITY, f64::max),
        ),
        "spectrum" => format!(
            "The raw spectrum peaks at {:.4} Hz{}; the analysed one {}.",
            rs.raw_peak_hz,
            if rs.raw_peak_in_first_bin { " (bin 1: 1/T, the record length)" } else { "" },
            rs.peak_hz.map_or("shows no peak above 2/T".into(), |f| format!("peaks at {f:.2} Hz"))
        ),
        "resonance" => {
            let resonant = r
                .resonance
                .iter()
                .filter(|row| row.verdict == physics::resonance::Verdict::Resonant)
                .count();
            format!(
                "{} excitation(s) against {} mode(s) of the compensator (first at {}); {resonant} pair(s) within the resonance margin.",
                r.excitations.len(),
                r.modes.len(),
                r.modes.first().map_or("–".into(), |m| format!("{:.1} Hz, {}", m.frequency_hz, m.kind))
            )
        }
        "friction-law" => format!(
            "μ against speed for {}: {:.3} at standstill, {:.3} at {:.0} km/h.",
            r.scenario.material.label(),
            r.friction.mu_standstill,
            r.friction.mu_start,
            r.scenario.initial_speed_kmh
        ),
        "convergence" => {
            let last = r.convergence.last();
            format!(
                "The first bending frequency against the element count converges to {} with {} elements.",
                last.map_or("–".into(), |c| format!("{:.2} Hz", c.f1_hz)),
                last.map_or(0, |c| c.elements)
            )
        }
        "stability" => match &r.stability {
            Some(st) => format!(
                "The growth rate σ along the stop peaks at {:.2} 1/s; sliding is unstable for {:.3} s in all, {:.2} e-folds of growth.",
                st.max_growth_rate_1_s,
                // From +0: an empty f64 `sum()` is −0, which prints as "-0.000".
                st.unstable_intervals.iter().map(|i| i.end_s - i.start_s).fold(0.0, |a, d| a + d),
                st.e_folds
            ),
            None => "No stability reading for this scenario.".into(),
        },
        "spectrogram" => match &r.spectrogram {
            Some(g) => format!(
                "Short-time spectrum with a {:.0} ms window; its ridge runs from {} to {}.",
                g.window_s * 1e3,
                g.ridge.first().map_or("–".into(), |p| format!("{:.1} Hz", p.f_hz)),
                g.ridge.last().map_or("–".into(), |p| format!("{:.1} Hz", p.f_hz))
            ),
            None => "No spectrogram for this scenario.".into(),
        },
        "phase-portrait" => format!(
            "The friction force against v_rel (stick is the vertical line at v_rel = 0) and y against ẏ; y spans {:.3} mm.",
            (s.col(BlockColumn::Y).iter().copied().fold(f64::NEG_INFINITY, f64::max)
                - s.col(BlockColumn::Y).iter().copied().fold(f64::INFINITY, f64::min))
                * 1e3
        ),
        "stability-map" => {
            let [x, y] = study::map::axis_keys(&r.scenario);
            format!("Growth rate σ over {x} × {y}: red where sliding is unstable, blue where it is stable, the boundary σ = 0 drawn, the scenario marked.")
        }
        "root-locus" | "coupling-modes" | "coupling-response" | "coupling-schematic" => {
            match &r.mode_coupling {
                Some(mc) => format!(
                    "Mode coupling at μ = {:.3}: onset μ_crit = {}, max Re λ = {:.2} 1/s{}.",
                    mc.mu,
                    mc.mu_critical.map_or("none".into(), |m| format!("{m:.4}")),
                    mc.max_growth_rate_1_s,
                    mc.contact_lost_s.map_or(String::new(), |t| format!(", the block leaves the tread at {t:.4} s"))
                ),
                None => "Set model = mode-coupling to see this plot.".into(),
            }
        }
        "schematic" => format!(
            "The block on its spring and damper above the moving tread; {}.",
            stick_words(r)
        ),
        "solid-convergence" | "solid-mode" => match r.compensator.analysis.solid.as_ref() {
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
        },
        _ => format!("Plot {id}."),
    }
}

/// Evenly spaced rows of some columns of a uniform series.
fn sampled<C: Columns>(series: &Series<C>, cols: &[C]) -> DataTable {
    let n = series.len();
    let step = n.div_ceil(TABLE_ROWS).max(1);
    let headers = cols
        .iter()
        .map(|c| format!("{} [{}]", c.label(), c.unit()))
        .collect();
    let rows = (0..n)
        .step_by(step)
        .map(|k| {
            cols.iter()
                .map(|&c| num(series.col(c).get(k).copied().unwrap_or(f64::NAN)))
                .collect()
        })
        .collect();
    DataTable { headers, rows }
}

/// The data of plot `id` as a small table (module doc).
pub fn table(id: &str, r: &Results) -> DataTable {
    let s = &r.series;
    match id {
        "velocity" => {
            use BlockColumn::*;
            sampled(s, &[Time, VWheel, Ydot, VRel])
        }
        "friction" | "phase-portrait" | "schematic" => {
            use BlockColumn::*;
            sampled(s, &[Time, Y, Ydot, Friction, Mu, Phase])
        }
        "spectrum" => DataTable {
            headers: vec![
                "peak".into(),
                "frequency [Hz]".into(),
                "amplitude".into(),
                "periods in record [-]".into(),
            ],
            rows: std::iter::once(("raw", &r.spectrum.raw_peak))
                .chain(r.spectrum.peaks.iter().map(|p| ("analysed", p)))
                .map(|(k, p)| {
                    vec![
                        k.into(),
                        num(p.freq_hz),
                        num(p.amplitude),
                        num(p.periods_in_record),
                    ]
                })
                .collect(),
        },
        "resonance" => DataTable {
            headers: vec![
                "excitation".into(),
                "f [Hz]".into(),
                "mode".into(),
                "mode f [Hz]".into(),
                "margin [%]".into(),
                "verdict".into(),
            ],
            rows: r
                .resonance
                .iter()
                .map(|row| {
                    vec![
                        row.excitation.clone(),
                        num(row.excitation_hz),
                        format!("{} {}", row.mode_kind, row.mode_index),
                        num(row.mode_hz),
                        num(row.margin_percent),
                        format!("{:?}", row.verdict).to_lowercase(),
                    ]
                })
                .collect(),
        },
        "convergence" => DataTable {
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
        },
        "stability" => DataTable {
            headers: vec!["t [s]".into(), "σ [1/s]".into(), "unstable".into()],
            rows: r
                .stability
                .iter()
                .flat_map(|st| {
                    let step = st.sigma.len().div_ceil(TABLE_ROWS).max(1);
                    st.sigma.iter().step_by(step)
                })
                .map(|p| {
                    vec![
                        num(p.t_s),
                        num(p.sigma_1_s),
                        if p.sigma_1_s > 0.0 { "yes" } else { "no" }.into(),
                    ]
                })
                .collect(),
        },
        "spectrogram" => DataTable {
            headers: vec!["t [s]".into(), "ridge f [Hz]".into(), "amplitude".into()],
            rows: r
                .spectrogram
                .iter()
                .flat_map(|g| {
                    let step = g.ridge.len().div_ceil(TABLE_ROWS).max(1);
                    g.ridge.iter().step_by(step)
                })
                .map(|p| vec![num(p.t_s), num(p.f_hz), num(p.amplitude)])
                .collect(),
        },
        "root-locus" | "coupling-modes" => DataTable {
            headers: vec![
                "μ [-]".into(),
                "max Re λ [1/s]".into(),
                "f₁ [Hz]".into(),
                "f₂ [Hz]".into(),
            ],
            rows: r
                .mode_coupling
                .iter()
                .flat_map(|mc| {
                    let step = mc.locus.len().div_ceil(TABLE_ROWS).max(1);
                    mc.locus.iter().step_by(step)
                })
                .map(|p| {
                    let re = p
                        .eigenvalues
                        .iter()
                        .map(|e| e.re_1_s)
                        .fold(f64::NEG_INFINITY, f64::max);
                    vec![
                        num(p.mu),
                        num(re),
                        num(p.eigenvalues[2].frequency_hz),
                        num(p.eigenvalues[3].frequency_hz),
                    ]
                })
                .collect(),
        },
        "coupling-response" | "coupling-schematic" => {
            match r.mode_coupling.as_ref().and_then(|m| m.response.as_ref()) {
                Some(resp) => sampled(
                    &resp.run.series,
                    &[
                        CoupledColumn::Time,
                        CoupledColumn::X,
                        CoupledColumn::Y,
                        CoupledColumn::Normal,
                        CoupledColumn::Friction,
                        CoupledColumn::Phase,
                    ],
                ),
                None => DataTable {
                    headers: vec![],
                    rows: vec![],
                },
            }
        }
        "solid-convergence" | "solid-mode" => DataTable {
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
        },
        _ => DataTable {
            headers: vec!["reading".into(), "value".into()],
            rows: vec![vec![
                "block natural frequency [Hz]".into(),
                num(r.response.natural_frequency_hz),
            ]],
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_plot_has_a_summary_with_numbers_and_a_table() {
        let paper = study::run(&study::Scenario::paper_cast_iron()).unwrap();
        let mc = study::run(&study::Scenario::mode_coupling()).unwrap();
        let mut solid_scenario = study::Scenario::paper_cast_iron();
        solid_scenario.set("compensator_model", "solid").unwrap();
        let solid = study::run(&solid_scenario).unwrap();
        for (id, _) in crate::plots::PLOTS {
            let r = if id.starts_with("coupling") || id == "root-locus" {
                &mc
            } else if id.starts_with("solid") {
                &solid
            } else {
                &paper
            };
            let line = summary(id, r);
            assert!(!line.starts_with("Plot "), "{id} has no summary of its own");
            assert!(line.len() > 40 && !line.contains("NaN"), "{id}: {line}");
            // No negative zeros ("-0.000 s" of an empty sum).
            assert!(
                !line.contains("-0.0") && !line.contains("-0 "),
                "{id}: {line}"
            );
            let t = table(id, r);
            assert!(!t.rows.is_empty(), "{id}: empty table");
            assert!(
                t.rows.iter().all(|row| row.len() == t.headers.len()),
                "{id}"
            );
        }
        // The numbers are the results' own.
        assert!(summary("spectrum", &paper).contains("0.3531 Hz (bin 1"));
        assert!(summary("spectrum", &paper).contains("112.6"));
        let v = table("velocity", &paper);
        assert_eq!(v.headers[0], "time t [s]");
        assert!(v.rows.len() <= TABLE_ROWS + 1 && v.rows.len() >= TABLE_ROWS - 1);
    }
}
