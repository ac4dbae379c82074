//! The reproduction table (the paper against brakevib) and the resonance tables.

use leptos::prelude::*;

use super::Ctx;
use crate::resonance::{Row, Verdict};

#[component]
pub(super) fn Tables() -> impl IntoView {
    let ctx = expect_context::<Ctx>();
    let repro = move || {
        ctx.out.with(|o| {
            o.as_ref().map(|o| {
                o.results
                    .reproduction
                    .iter()
                    .map(|r| {
                        let off = r.deviation_percent.abs() > 0.5;
                        view! {
                            <tr class:off=off>
                                <td>{r.source}</td><td>{r.quantity}</td><td class="n">{format!("{}", r.paper)}</td>
                                <td class="n">{format!("{:.4}", r.computed)}</td><td>{r.unit}</td>
                                <td class="n">{format!("{:+.2} %", r.deviation_percent)}</td><td class="why">{r.reason.clone()}</td>
                            </tr>
                        }
                    })
                    .collect_view()
            })
        })
    };
    let resonance = move || {
        ctx.out.with(|o| {
            o.as_ref().map(|o| {
                let r = &o.results;
                // For every excitation, the closest mode its force can drive.
                let rows: Vec<&Row> = (0..r.excitations.len())
                    .filter_map(|i| {
                        r.resonance
                            .iter()
                            .filter(|x| x.excitation_index == i && x.verdict != Verdict::NotDriven)
                            .min_by(|a, b| a.margin_percent.abs().total_cmp(&b.margin_percent.abs()))
                    })
                    .collect();
                rows.into_iter()
                    .map(|x| {
                        view! {
                            <tr class:resonant=x.verdict == Verdict::Resonant>
                                <td>{x.excitation.clone()}</td><td class="n">{format!("{:.3}", x.excitation_hz)}</td>
                                <td class="n">{format!("{:.3} %", x.relative_amplitude * 100.0)}</td>
                                <td class="n">{format!("{} ({})", x.mode_index, x.mode_kind)}</td><td class="n">{format!("{:.1}", x.mode_hz)}</td>
                                <td class="n">{format!("{:.4}", x.ratio)}</td><td class="n">{format!("{:+.1} %", x.margin_percent)}</td>
                                <td class="n">{format!("{:.2}", x.amplification)}</td><td class="verdict">{x.verdict.to_string()}</td>
                            </tr>
                        }
                    })
                    .collect_view()
            })
        })
    };
    let undriven = move || {
        ctx.out.with(|o| {
            o.as_ref().map(|o| {
                let r = &o.results;
                r.modes
                    .iter()
                    .filter_map(|m| {
                        let row = r.resonance.iter().find(|x| x.mode_index == m.index && x.verdict == Verdict::NotDriven)?;
                        Some(view! {
                            <tr><td class="n">{m.index}</td><td>{m.kind.to_string()}</td><td class="n">{format!("{:.1}", m.frequency_hz)}</td><td class="why">{row.drive}</td></tr>
                        })
                    })
                    .collect_view()
            })
        })
    };
    let damping = move || ctx.scenario.with(|s| s.compensator_damping_ratio);
    view! {
        <section class="tables">
            <h2>"The paper against brakevib"</h2>
            <table data-testid="repro-table">
                <thead><tr><th>"Source"</th><th>"Quantity"</th><th>"Paper"</th><th>"brakevib"</th><th>"Unit"</th><th>"Deviation"</th><th>"Why"</th></tr></thead>
                <tbody>{repro}</tbody>
            </table>
            <h2>"Resonance (for each measured excitation, the closest mode its force can drive)"</h2>
            <p class="table-note">"Excitations are lines measured in the analysed spectrum (amplitude relative to its strongest peak); a harmonic is listed only where it stands 20 dB above the leakage floor. Amplification with the compensator's assumed damping ζ_c = "{damping}"."</p>
            <table data-testid="resonance-table">
                <thead><tr><th>"Excitation"</th><th>"f [Hz]"</th><th>"Amplitude"</th><th>"Mode"</th><th>"f_mode [Hz]"</th><th>"Ratio"</th><th>"Margin"</th><th>"Amplification"</th><th>"Verdict"</th></tr></thead>
                <tbody>{resonance}</tbody>
            </table>
            <h2>"Modes the block's force cannot drive"</h2>
            <table data-testid="undriven-table">
                <thead><tr><th>"Mode"</th><th>"Kind"</th><th>"f [Hz]"</th><th>"Why not"</th></tr></thead>
                <tbody>{undriven}</tbody>
            </table>
        </section>
    }
}
