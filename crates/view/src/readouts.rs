//! The readout cards above a view's figures: the few numbers that say what the view's
//! model did, each formatted from [`Results`] (no physics here).
//!
//! | view | cards |
//! |---|---|
//! | paper | block f_n, the paper's raw peak (= 1/T) and the analysed one, the resolution 1/T (a braked wheel only: on a belt the paper's reading means nothing), contact, solver |
//! | friction | block f_n, stick share, first stick, stick intervals, the largest σ of sliding and when |
//! | compensator | f₁ of the rod, the excitation nearest a mode and its margin, the buckling safety factor |
//! | mode coupling | μ against μ_crit (damped, undamped), max Re λ, the flutter frequency |

use study::scenario::WheelMode;
use study::Results;

use crate::views::View;

/// One readout card.
#[derive(Clone, Debug, PartialEq)]
pub struct Readout {
    /// Its test id in the page (`data-testid`), stable across releases.
    pub id: &'static str,
    /// What it is, as the card says.
    pub label: &'static str,
    /// The value with its unit.
    pub value: String,
}

fn card(id: &'static str, label: &'static str, value: String) -> Readout {
    Readout { id, label, value }
}

fn opt_s(t: Option<f64>) -> String {
    t.map_or_else(|| "never".to_owned(), |t| format!("{t:.4} s"))
}

fn block_fn(r: &Results) -> Readout {
    card(
        "readout-natural-hz",
        "Block natural frequency",
        format!("{:.2} Hz", r.response.natural_frequency_hz),
    )
}

fn contact(r: &Results) -> Readout {
    let text = match (r.response.first_stick_s, r.response.stick_count) {
        (Some(t), n) if n > 1 => format!("sticks at {t:.4} s, {n} times"),
        (Some(t), _) => format!("sticks at {t:.4} s"),
        (None, _) => "slides throughout".to_owned(),
    };
    card("status", "Contact", text)
}

fn paper(r: &Results) -> Vec<Readout> {
    let resp = &r.response;
    let mut v = vec![block_fn(r)];
    if r.scenario.wheel_motion == WheelMode::Braking {
        v.push(card(
            "readout-raw-peak",
            "Raw peak (paper's reading)",
            format!(
                "{:.4} Hz{}",
                resp.raw_peak_hz,
                if resp.raw_peak_round_off {
                    ": round-off"
                } else if resp.raw_peak_in_first_bin {
                    " = 1/T"
                } else {
                    ""
                }
            ),
        ));
    }
    v.push(card(
        "readout-peak",
        "Analysed peak",
        resp.peak_hz.map_or_else(
            || "none".to_owned(),
            |f| {
                format!(
                    "{f:.2} Hz{}",
                    if resp.peak_is_drift { " (drift)" } else { "" }
                )
            },
        ),
    ));
    if r.scenario.wheel_motion == WheelMode::Braking {
        v.push(card(
            "readout-resolution",
            "Resolution 1/T",
            format!("{:.4} Hz", resp.resolution_hz),
        ));
    }
    v.push(contact(r));
    v.push(card(
        "solver-stats",
        "Solver",
        format!(
            "{} exact + {} acc. / {} rej. steps, {} RHS",
            resp.exact_steps, resp.steps_accepted, resp.steps_rejected, resp.rhs_evaluations
        ),
    ));
    v
}

fn friction(r: &Results) -> Vec<Readout> {
    let resp = &r.response;
    let share = if resp.end_time_s > 0.0 {
        resp.stick_total_s / resp.end_time_s
    } else {
        0.0
    };
    let mut v = vec![
        block_fn(r),
        card(
            "readout-stick-share",
            "Stick share",
            format!("{:.1} % of {:.3} s", 100.0 * share, resp.end_time_s),
        ),
        card(
            "readout-first-stick",
            "First stick",
            opt_s(resp.first_stick_s),
        ),
        card(
            "readout-stick-count",
            "Stick intervals",
            resp.stick_count.to_string(),
        ),
    ];
    v.push(card(
        "readout-max-sigma",
        "Largest growth rate σ of sliding",
        r.stability.as_ref().map_or_else(
            || "not computed".to_owned(),
            |s| {
                format!(
                    "{:+.2} 1/s at {:.3} s",
                    s.max_growth_rate_1_s, s.max_growth_rate_t_s
                )
            },
        ),
    ));
    v
}

fn compensator(r: &Results) -> Vec<Readout> {
    let c = &r.compensator.analysis;
    let f1 = c
        .loaded_bending_hz
        .first()
        .or(c.unloaded_bending_hz.first())
        .copied()
        .or_else(|| r.modes.first().map(|m| m.frequency_hz));
    let nearest = r
        .resonance
        .iter()
        .min_by(|a, b| a.margin_percent.abs().total_cmp(&b.margin_percent.abs()));
    vec![
        card(
            "readout-f1",
            "Rod's first bending mode f₁",
            f1.map_or_else(|| "none (buckled)".to_owned(), |f| format!("{f:.1} Hz")),
        ),
        card(
            "readout-nearest",
            "Nearest excitation to a mode",
            nearest.map_or_else(
                || "no excitation reaches a mode".to_owned(),
                |row| {
                    format!(
                        "{} {:.1} Hz vs {:.1} Hz: {:+.1} %",
                        row.excitation, row.excitation_hz, row.mode_hz, row.margin_percent
                    )
                },
            ),
        ),
        card(
            "readout-buckling",
            "Buckling safety factor",
            c.buckling_safety_factor.map_or_else(
                || "not compressed".to_owned(),
                |f| format!("{f:.2} ({:.1} kN)", c.buckling_load_kn),
            ),
        ),
    ]
}

fn mode_coupling(r: &Results) -> Vec<Readout> {
    let Some(mc) = r.mode_coupling.as_ref() else {
        return vec![card(
            "readout-mu-critical",
            "Mode coupling",
            match &r.mode_coupling {
                study::results::Staged::Failed(e) => format!("not computed: {e}"),
                _ => "not computed".to_owned(),
            },
        )];
    };
    let crit = |m: Option<f64>| m.map_or_else(|| "none".to_owned(), |m| format!("{m:.4}"));
    let flutter = mc
        .eigenvalues
        .iter()
        .filter(|e| e.im_rad_s > 0.0)
        .max_by(|a, b| a.re_1_s.total_cmp(&b.re_1_s));
    vec![
        card(
            "readout-mu-critical",
            "μ against μ_crit (damped)",
            format!("μ = {:.4}, μ_crit = {}", mc.mu, crit(mc.mu_critical)),
        ),
        card(
            "readout-mu-critical-undamped",
            "μ_crit without damping",
            crit(mc.mu_critical_undamped),
        ),
        card(
            "readout-max-re",
            "max Re λ",
            format!(
                "{:+.2} 1/s ({})",
                mc.max_growth_rate_1_s,
                if mc.max_growth_rate_1_s > 0.0 {
                    "flutter"
                } else {
                    "stable"
                }
            ),
        ),
        card(
            "readout-flutter-hz",
            "Frequency of the least stable mode",
            flutter.map_or_else(
                || "none".to_owned(),
                |e| format!("{:.1} Hz", e.frequency_hz),
            ),
        ),
    ]
}

/// The cards of `view` for results `r`.
pub fn readouts(view: View, r: &Results) -> Vec<Readout> {
    match view {
        View::Paper => paper(r),
        View::Friction => friction(r),
        View::Compensator => compensator(r),
        View::ModeCoupling => mode_coupling(r),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use study::scenario::Scenario;

    fn run(preset: &str, view: View) -> Vec<Readout> {
        let s = view.scenario(&Scenario::preset(preset).expect("a preset"));
        let r = study::run(&s).expect("the preset runs");
        readouts(view, &r)
    }

    fn value<'a>(cards: &'a [Readout], id: &str) -> Option<&'a str> {
        cards.iter().find(|c| c.id == id).map(|c| c.value.as_str())
    }

    #[test]
    fn each_view_reads_its_own_model() {
        let paper = run("paper-cast-iron", View::Paper);
        assert_eq!(value(&paper, "readout-raw-peak"), Some("0.3531 Hz = 1/T"));
        let mc = run("mode-coupling", View::ModeCoupling);
        assert!(value(&mc, "readout-mu-critical").is_some_and(|v| v.contains("μ_crit = 0.26")));
        assert!(value(&mc, "readout-max-re").is_some_and(|v| v.contains("flutter")));
        assert!(mc.iter().all(|c| !c.value.contains("1/T")));
        let comp = run("paper-cast-iron", View::Compensator);
        assert!(value(&comp, "readout-f1").is_some_and(|v| v.ends_with(" Hz")));
        let fr = run("negative-damping", View::Friction);
        assert!(value(&fr, "readout-stick-count").is_some_and(|v| v != "0"));
    }

    #[test]
    fn a_belt_shows_no_paper_reading() {
        let belt = run("belt-stick-slip", View::Paper);
        assert!(value(&belt, "readout-raw-peak").is_none());
        assert!(belt.iter().all(|c| !c.value.contains("1/T")));
    }
}
