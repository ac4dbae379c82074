//! The page: header, view tabs, the run loop with its cost gate, readouts and notes.

use std::cell::RefCell;
use std::collections::BTreeMap;
use std::rc::Rc;

use leptos::prelude::*;
use wasm_bindgen::JsValue;

use super::animation::Animation;
use super::controls::ParamGroup;
use super::map::MapPanel;
use super::plots::Plot;
use super::tables::Tables;
use super::tour::TourPanel;
use super::{download_text, now_ms, Ctx, Out};
use study::scenario::{Scenario, PRESETS};
use study::{Engine, Results};
use view::figures::Figure;
use view::page::PageState;
use view::views::View;

/// Longest run the page starts on its own, in page time [ms]: the long-task threshold,
/// so that a slider drag never blocks the page for longer.
const LIVE_BUDGET_MS: f64 = 50.0;
/// Page milliseconds per estimated native millisecond before any run has been timed.
const INITIAL_SPEED: f64 = 1.5;

/// What makes a run expensive, in words.
fn cost_words(e: &study::engine::CostEstimate) -> String {
    let mut parts = vec![
        format!("{:.0} solver steps", e.ode_steps),
        format!("{:.0} samples", e.samples),
    ];
    if !e.modal_cached {
        parts.push(format!("{} beam elements", e.elements));
    }
    parts.join(", ")
}

fn initial_state() -> PageState {
    let search = web_sys::window()
        .and_then(|w| w.location().search().ok())
        .unwrap_or_default();
    PageState::from_query(&search)
}

fn set_url(ctx: &Ctx) {
    let s = ctx.scenario.get_untracked();
    let page = PageState {
        scenario: s.clone(),
        preset: PRESETS[0].name,
        view: ctx.view.get_untracked(),
        log_amplitude: ctx.log_amplitude.get_untracked(),
        map: ctx.map.get_untracked(),
        tour: ctx.tour.get_untracked(),
        zoom: ctx.zoom.get_untracked(),
        notice: None,
    };
    if let Some(w) = web_sys::window() {
        if let Ok(h) = w.history() {
            let url = format!("?{}{}", s.to_query(), page.page_query());
            let _ = h.replace_state_with_url(&JsValue::NULL, "", Some(&url));
        }
    }
}

/// The whole page.
#[component]
pub fn App() -> impl IntoView {
    let initial = initial_state();
    let url_error = initial.notice.clone();
    let ctx = Ctx {
        scenario: RwSignal::new(initial.scenario),
        preset: RwSignal::new(initial.preset),
        out: RwSignal::new_local(None),
        field_errors: RwSignal::new(BTreeMap::new()),
        view: RwSignal::new(initial.view),
        log_amplitude: RwSignal::new(initial.log_amplitude),
        map: RwSignal::new(initial.map),
        cursor: RwSignal::new(None),
        present: RwSignal::new(false),
        tour: RwSignal::new(initial.tour),
        zoom: RwSignal::new(initial.zoom),
    };
    let run_error = RwSignal::new(None::<String>);
    let notice = RwSignal::new(url_error);
    let engine = Rc::new(RefCell::new(Engine::default()));
    // A run estimated above the budget waits for a click: (estimate [ms], what it costs).
    let pending = RwSignal::new(None::<(f64, String)>);
    let approvals = RwSignal::new(0u64);
    let approved_seen = Rc::new(std::cell::Cell::new(0u64));
    // Page time per estimated native millisecond, learnt from the runs so far.
    let speed = Rc::new(std::cell::Cell::new(INITIAL_SPEED));
    let runs = Rc::new(std::cell::Cell::new(0u32));
    provide_context(ctx);
    // A time window is trimmed to the records of new results (the record got shorter),
    // or dropped if it misses them, so that the link never names a window no plot shows.
    Effect::new(move |_| {
        let extent = ctx
            .out
            .with(|o| o.as_ref().map(|o| view::figures::time_extent_s(&o.results)));
        if let (Some(t), Some(w)) = (extent, ctx.zoom.get_untracked()) {
            let trimmed = view::zoom::trimmed(w, t);
            if trimmed != Some(w) {
                ctx.zoom.set(trimmed);
            }
        }
    });
    // The map's axes and metric are part of the link.
    Effect::new(move |_| {
        ctx.map.track();
        ctx.tour.track();
        ctx.zoom.track();
        set_url(&ctx);
    });

    Effect::new(move |_| {
        let s = ctx.scenario.get();
        // The view's stages; the engine reuses every stage whose input is unchanged, so
        // a switch of view computes only what the new view adds.
        let needs = ctx.view.get().needs();
        let approval = approvals.get();
        let approved = approval != approved_seen.get();
        approved_seen.set(approval);
        let estimate = engine.borrow().estimate(&s);
        let est = match estimate {
            Ok(e) => e,
            Err(e) => {
                pending.set(None);
                run_error.set(Some(format!(
                    "Not computed: {e}. The plots show the last good result."
                )));
                return;
            }
        };
        let page_ms = est.native_ms * speed.get();
        if page_ms > LIVE_BUDGET_MS && !approved {
            pending.set(Some((page_ms, cost_words(&est))));
            return;
        }
        pending.set(None);
        let t0 = now_ms();
        let res = engine.borrow_mut().run_for(&s, needs);
        let ms = now_ms() - t0;
        let first = runs.get() == 0;
        runs.set(runs.get() + 1);
        // The first run also compiles the module's hot code and grows its memory: it
        // says little about the next ones and is left out of the calibration.
        if est.native_ms > 1.0 && !first {
            // A running mean of the ratio, kept within sane bounds.
            let ratio = (ms / est.native_ms).clamp(0.3, 30.0);
            speed.set(0.7 * speed.get() + 0.3 * ratio);
        }
        match res {
            Ok(r) => {
                ctx.out.set(Some(Out {
                    results: Rc::new(r),
                    ms,
                }));
                run_error.set(None);
                set_url(&ctx);
            }
            Err(e) => run_error.set(Some(format!(
                "Not computed: {e}. The plots show the last good result."
            ))),
        }
    });

    let on_preset = move |ev: leptos::ev::Event| {
        let name = event_target_value(&ev);
        if let Ok(s) = Scenario::preset(&name) {
            if let Some(p) = PRESETS.iter().find(|p| p.name == name) {
                ctx.preset.set(p.name);
            }
            ctx.field_errors.set(BTreeMap::new());
            ctx.scenario.set(s);
        }
    };
    let copied = RwSignal::new(false);
    let copy_link = move |_| {
        if let Some(w) = web_sys::window() {
            let href = w.location().href().unwrap_or_default();
            let _ = w.navigator().clipboard().write_text(&href);
            copied.set(true);
        }
    };
    let download_series = move |_| {
        if let Some(o) = ctx.out.get_untracked() {
            download_text("brakevib-series.csv", &o.results.series.to_csv());
        }
    };
    let download_spectrum = move |_| {
        if let Some(o) = ctx.out.get_untracked() {
            download_text("brakevib-spectrum.csv", &o.results.spectrum.to_csv());
        }
    };

    view! {
        <header class="top">
            <div class="title">
                <h1>"brakevib"</h1>
                <p class="sub">"Friction-induced vibration of a railway tread brake — the whole chain of Kunla & Suebsomran (2026), computed in your browser."</p>
            </div>
            <div class="actions">
                <label for="preset">"Preset "</label>
                <select id="preset" data-testid="preset" on:change=on_preset prop:value=move || ctx.preset.get()>
                    {PRESETS.iter().map(|p| view! { <option value=p.name title=p.description>{p.name}</option> }).collect_view()}
                </select>
                <button data-testid="tour-start" on:click=move |_| super::tour::go(ctx, ctx.tour.get_untracked().unwrap_or(1))>"Guided tour"</button>
                <button data-testid="present" aria-pressed=move || ctx.present.get().to_string()
                    on:click=move |_| {
                        let on = !ctx.present.get_untracked();
                        ctx.present.set(on);
                        if let Some(b) = web_sys::window().and_then(|w| w.document()).and_then(|d| d.body()) {
                            let _ = b.class_list().toggle_with_force("present", on);
                        }
                    }>{move || if ctx.present.get() { "Normal size" } else { "Presentation mode" }}</button>
                <button data-testid="print" on:click=move |_| { if let Some(w) = web_sys::window() { let _ = w.print(); } }>"Print report"</button>
                <button data-testid="copy-link" on:click=copy_link>{move || if copied.get() { "Link copied" } else { "Copy link" }}</button>
                <button data-testid="download-series" on:click=download_series>"Time series CSV"</button>
                <button data-testid="download-spectrum" on:click=download_spectrum>"Spectrum CSV"</button>
            </div>
        </header>
        <div class="error-banner" data-testid="run-error" role="alert" class:hidden=move || run_error.get().is_none() && notice.get().is_none()>
            {move || [notice.get(), run_error.get()].into_iter().flatten().collect::<Vec<_>>().join(" ")}
        </div>
        <div class="confirm-banner" data-testid="confirm-run" role="status" class:hidden=move || pending.get().is_none()>
            {move || pending.get().map(|(ms, what)| format!(
                "This run would take about {} ({what}), longer than the page computes while you drag. The plots show the last result. ",
                if ms >= 1000.0 { format!("{:.1} s", ms / 1000.0) } else { format!("{ms:.0} ms") }
            )).unwrap_or_default()}
            <button data-testid="run-now" on:click=move |_| approvals.update(|n| *n += 1)>"Run it"</button>
        </div>
        <TourPanel/>
        <nav class="views" aria-label="Views" data-testid="views">
            {View::ALL.iter().map(|&v| view! {
                <button class="view-tab" data-testid=format!("view-{}", v.name())
                    class:active=move || ctx.view.get() == v
                    aria-pressed=move || (ctx.view.get() == v).to_string()
                    on:click=move |_| {
                        ctx.view.set(v);
                        set_url(&ctx);
                    }>{v.title()}</button>
            }).collect_view()}
        </nav>
        <main class="layout">
            <aside class="params" aria-label="Parameters">
                {move || ctx.view.get().groups().iter().map(|&g| view! { <ParamGroup group=g/> }).collect_view()}
            </aside>
            <section class="results">
                <Readouts/>
                <div class="plots">
                    {move || ctx.view.get().figures().iter().map(|&figure| match figure {
                        Figure::StabilityMap => view! { <MapPanel/> }.into_any(),
                        Figure::Schematic | Figure::CouplingSchematic => view! { <Animation figure=figure/> }.into_any(),
                        _ => view! { <Plot figure=figure/> }.into_any(),
                    }).collect_view()}
                </div>
                <Notes/>
                <Tables/>
            </section>
        </main>
        <footer class="foot">
            "brakevib computes everything client-side; nothing leaves the page. Source study: N. Kunla, A. Suebsomran, Sound & Vibration 60(1) 3813, 2026."
        </footer>
    }
}

#[component]
fn Readouts() -> impl IntoView {
    let ctx = expect_context::<Ctx>();
    let r = move || ctx.out.with(|o| o.as_ref().map(|o| o.results.clone()));
    let field = move |f: fn(&Results) -> String| move || r().map(|r| f(&r)).unwrap_or_default();
    view! {
        <div class="readouts">
            <div class="card"><span class="k">"Block natural frequency"</span><span class="v" data-testid="readout-natural-hz">{field(|r| format!("{:.2} Hz", r.response.natural_frequency_hz))}</span></div>
            <div class="card"><span class="k">"Raw peak (paper's reading)"</span><span class="v" data-testid="readout-raw-peak">{field(|r| format!("{:.4} Hz{}", r.response.raw_peak_hz, if r.response.raw_peak_in_first_bin { " = 1/T" } else { "" }))}</span></div>
            <div class="card"><span class="k">"Analysed peak"</span><span class="v" data-testid="readout-peak">{field(|r| r.response.peak_hz.map_or("none".into(), |f| format!("{f:.2} Hz{}", if r.response.peak_is_drift { " (drift)" } else { "" })))}</span></div>
            <div class="card"><span class="k">"Resolution 1/T"</span><span class="v" data-testid="readout-resolution">{field(|r| format!("{:.4} Hz", r.response.resolution_hz))}</span></div>
            <div class="card"><span class="k">"Contact"</span><span class="v" data-testid="status">{field(|r| match r.response.stick_time_s { Some(t) => format!("sticks at {t:.4} s"), None => "slides throughout".into() })}</span></div>
            <div class="card"><span class="k">"Solver"</span><span class="v small" data-testid="solver-stats">{field(|r| format!("{} acc. / {} rej. steps, {} RHS", r.response.steps_accepted, r.response.steps_rejected, r.response.rhs_evaluations))}</span></div>
            <div class="card"><span class="k">"Chain computed in"</span><span class="v" data-testid="compute-ms">{move || ctx.out.with(|o| o.as_ref().map(|o| format!("{:.1} ms", o.ms))).unwrap_or_default()}</span></div>
        </div>
    }
}

#[component]
fn Notes() -> impl IntoView {
    let ctx = expect_context::<Ctx>();
    view! {
        <section class="notes" aria-label="Teaching notes">
            <h2>"What the numbers say"</h2>
            {move || ctx.out.with(|o| o.as_ref().map(|o| o.results.notes.iter().map(|n| view! {
                <article class="note" data-testid=format!("note-{}", n.id)>
                    <h3>{n.title}</h3>
                    <p>{n.text.clone()}</p>
                </article>
            }).collect_view()))}
        </section>
    }
}
