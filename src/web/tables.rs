//! The reproduction table (the paper against brakevib), the compensator's tables (the
//! block's two mounts, the load, the frequencies, the geometries against the paper) and
//! the resonance tables. Formatting only: every number comes from the results.

use leptos::prelude::*;

use super::Ctx;
use physics::modal::LoadState;
use physics::resonance::{Row, Verdict};
use study::Results;
use view::views::View;

fn opt_hz(f: Option<f64>) -> String {
    f.map_or_else(|| "not real".to_owned(), |f| format!("{f:.1}"))
}

fn dev(f: Option<f64>, paper: f64) -> String {
    f.map_or_else(String::new, |f| {
        format!("{:+.1} %", (f / paper - 1.0) * 100.0)
    })
}

/// The compensator's tables.
#[component]
fn CompensatorTables() -> impl IntoView {
    let ctx = expect_context::<Ctx>();
    let with = move |f: fn(&Results) -> AnyView| {
        move || ctx.out.with(|o| o.as_ref().map(|o| f(&o.results)))
    };
    let mounts = with(|r| {
        let c = &r.compensator;
        let a = &c.analysis;
        let used = |rod_tip: bool| {
            if (a.mount == physics::modal::Mount::RodTip) == rod_tip {
                "used"
            } else {
                ""
            }
        };
        view! {
            <tr><td>"on its own spring (the paper's)"</td><td class="n">{format!("{:.4}", c.spring_mount.mass_kg)}</td>
                <td class="n">{format!("{:.4e}", c.spring_mount.stiffness_n_m)}</td><td class="n">{format!("{:.2}", c.spring_mount.natural_frequency_hz)}</td><td>{used(false)}</td></tr>
            <tr><td>"at the compensator's free end (coupled first mode)"</td>
                <td class="n">{a.coupled_mode.map_or("—".to_owned(), |m| format!("{:.4}", m.modal_mass_kg))}</td>
                <td class="n">{a.coupled_mode.map_or("—".to_owned(), |m| format!("{:.4e}", m.modal_stiffness_n_m))}</td>
                <td class="n">{a.coupled_mode.map_or("—".to_owned(), |m| format!("{:.2}", m.frequency_hz))}</td><td>{used(true)}</td></tr>
        }
        .into_any()
    });
    let load = with(|r| {
        let c = &r.compensator;
        let a = &c.analysis;
        let state = match a.load_state {
            LoadState::Unloaded => "unloaded",
            LoadState::Tension => "tension",
            LoadState::Compression => "compression",
            LoadState::NearBuckling => "near buckling (warning)",
            LoadState::Buckled => "buckled: no real bending frequency",
        };
        view! {
            <tr><td>"Profile"</td><td class="n">{format!("{} ({:.0} mm, {:.3} kg)", a.profile, a.length_mm, a.rod_mass_kg)}</td></tr>
            <tr><td>"Axial force P (compression +)"</td><td class="n">{format!("{:.2} kN", a.axial_force_kn)}</td></tr>
            <tr><td>"Rod line of one lever (brake chain)"</td><td class="n">{format!("{:.2} kN", c.rod_line_force_kn)}</td></tr>
            <tr><td>"Axial stress at the smallest section"</td><td class="n">{format!("{:.1} MPa ({:.1} % of {:.0} MPa)", a.axial_stress_mpa, a.stress_ratio * 100.0, a.yield_strength_mpa)}</td></tr>
            <tr><td>"Buckling load P_cr"</td><td class="n">{format!("{:.2} kN{}", a.buckling_load_kn, a.euler_buckling_load_kn.map_or(String::new(), |e| format!(" (Euler {e:.2} kN)")))}</td></tr>
            <tr><td>"Safety factor P_cr / P"</td><td class="n">{a.buckling_safety_factor.map_or("—".to_owned(), |n| format!("{n:.2}"))}</td></tr>
            <tr class:resonant=matches!(a.load_state, LoadState::NearBuckling | LoadState::Buckled)><td>"State"</td><td class="n">{state}</td></tr>
        }
        .into_any()
    });
    let freqs = with(|r| {
        let a = &r.compensator.analysis;
        (0..a.unloaded_bending_hz.len())
            .map(|i| view! {
                <tr><td class="n">{i + 1}</td><td class="n">{format!("{:.1}", a.unloaded_bending_hz[i])}</td>
                    <td class="n">{opt_hz(a.loaded_bending_hz.get(i).copied())}</td></tr>
            })
            .collect_view()
            .into_any()
    });
    let variants = with(|r| {
        r.compensator
            .analysis
            .variants
            .iter()
            .map(|v| view! {
                <tr><td>{format!("{} ({})", v.geometry, v.source)}</td><td>{physics::choice::Choice::label(v.theory)}</td>
                    <td>{if v.with_block { "with the block" } else { "free rod" }}</td><td>{if v.loaded { "loaded" } else { "unloaded" }}</td>
                    <td class="n">{opt_hz(v.f1_hz)}</td><td class="n">{dev(v.f1_hz, study::paper::PAPER_MODES_HZ[0])}</td>
                    <td class="n">{opt_hz(v.f2_hz)}</td><td class="n">{dev(v.f2_hz, study::paper::PAPER_MODES_HZ[1])}</td></tr>
            })
            .collect_view()
            .into_any()
    });
    view! {
        <h2>"The compensator: the block's mount, its load, its frequencies"</h2>
        <table data-testid="mount-table">
            <thead><tr><th>"Block"</th><th>"m [kg]"</th><th>"k [N/m]"</th><th>"f [Hz]"</th><th>"Block model"</th></tr></thead>
            <tbody>{mounts}</tbody>
        </table>
        <table data-testid="load-table">
            <thead><tr><th>"Load and strength"</th><th>"Value"</th></tr></thead>
            <tbody>{load}</tbody>
        </table>
        <table data-testid="bending-table">
            <thead><tr><th>"Bending mode"</th><th>"Unloaded [Hz]"</th><th>"Loaded [Hz]"</th></tr></thead>
            <tbody>{freqs}</tbody>
        </table>
        <p class="table-note">"Geometries and beam models against the paper's 216.5 / 1298.3 Hz (its 3-D geometry is not published)."</p>
        <table data-testid="variants-table">
            <thead><tr><th>"Rod"</th><th>"Theory"</th><th>"Block"</th><th>"Load"</th><th>"f₁ [Hz]"</th><th>"vs 216.5"</th><th>"f₂ [Hz]"</th><th>"vs 1298.3"</th></tr></thead>
            <tbody>{variants}</tbody>
        </table>
    }
}

#[component]
pub(super) fn Tables() -> impl IntoView {
    let ctx = expect_context::<Ctx>();
    // The rows as text: a row's DOM stays while its text does not change (most moves
    // change no number of the brake and the stop).
    let repro = move || {
        ctx.out
            .with(|o| {
                o.as_ref().map(|o| {
                    o.results
                        .reproduction
                        .iter()
                        .map(|r| {
                            (
                                r.deviation_percent.abs() > 0.5,
                                [
                                    r.source.to_owned(),
                                    r.quantity.to_owned(),
                                    format!("{}", r.paper),
                                    format!("{:.4}", r.computed),
                                    r.unit.to_owned(),
                                    format!("{:+.2} %", r.deviation_percent),
                                    r.reason.clone(),
                                ],
                            )
                        })
                        .collect::<Vec<_>>()
                })
            })
            .unwrap_or_default()
    };
    // The paper's comparison belongs to the paper's view of a braked wheel, not a belt.
    let paper_table = move || {
        ctx.view.get() == View::Paper
            && ctx
                .scenario
                .with(|s| s.wheel_motion == study::scenario::WheelMode::Braking)
    };
    let resonance_tables = move || matches!(ctx.view.get(), View::Paper | View::Compensator);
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
                            <tr class:resonant=x.verdict == Verdict::Resonant class:near=x.verdict == Verdict::NearMargin>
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
            <div class:hidden=move || !paper_table()>
            <h2>"The paper against brakevib"</h2>
            <table data-testid="repro-table">
                <thead><tr><th>"Source"</th><th>"Quantity"</th><th>"Paper"</th><th>"brakevib"</th><th>"Unit"</th><th>"Deviation"</th><th>"Why"</th></tr></thead>
                <tbody><For each=repro key=|row| row.clone() children=|(off, [src, q, paper, computed, unit, dev, why])| view! {
                    <tr class:off=off>
                        <td>{src}</td><td>{q}</td><td class="n">{paper}</td>
                        <td class="n">{computed}</td><td>{unit}</td>
                        <td class="n">{dev}</td><td class="why">{why}</td>
                    </tr>
                }/></tbody>
            </table>
            </div>
            <div class:hidden=move || !resonance_tables()>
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
            </div>
            {move || matches!(ctx.view.get(), View::Paper | View::Compensator).then(|| view! { <CompensatorTables/> })}
        </section>
    }
}
