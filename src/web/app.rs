//! The page: header, view tabs, the run loop with its cost gate, readouts and notes.

use std::cell::RefCell;
use std::collections::BTreeMap;
use std::rc::Rc;

use leptos::prelude::*;
use wasm_bindgen::{JsCast, JsValue};

use super::animation::Animation;
use super::bifurcation::DiagramPanel;
use super::controls::{KeyGroup, ParamGroup};
use super::map::MapPanel;
use super::plots::Plot;
use super::print::PrintHead;
use super::tables::Tables;
use super::tour::TourPanel;
use super::{download_text, now_ms, Ctx, Out};
use study::scenario::{Scenario, PRESETS};
use study::Engine;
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
        format!(
            "{:.0} solver steps{}",
            e.ode_steps,
            if e.rodas4 { " (RODAS4)" } else { "" }
        ),
        format!("{:.0} samples", e.samples),
    ];
    if !e.modal_cached {
        parts.push(format!("{} beam elements", e.elements));
    }
    if e.laboratory_ms > 0.0 {
        parts.push("LuGre's laboratory experiments".to_string());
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
    // Signals of a page already gone (a test's unmounted app, a timer after it): no URL.
    let (Some(s), Some(view), Some(log_amplitude), Some(map), Some(tour), Some(zoom)) = (
        ctx.scenario.try_get_untracked(),
        ctx.view.try_get_untracked(),
        ctx.log_amplitude.try_get_untracked(),
        ctx.map.try_get_untracked(),
        ctx.tour.try_get_untracked(),
        ctx.zoom.try_get_untracked(),
    ) else {
        return;
    };
    let page = PageState {
        scenario: s.clone(),
        preset: PRESETS[0].name,
        view,
        log_amplitude,
        map,
        tour,
        zoom,
        notice: None,
    };
    if let Some(w) = web_sys::window() {
        if let Ok(h) = w.history() {
            let url = format!("?{}{}", s.to_query(), page.page_query());
            let _ = h.replace_state_with_url(&JsValue::NULL, "", Some(&url));
        }
    }
}

thread_local! {
    static URL_PENDING: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// [`set_url`] a quarter of a second after the last run of a drag, not on every frame
/// (`history.replaceState` costs about a millisecond).
fn set_url_soon(ctx: Ctx) {
    if URL_PENDING.with(|p| p.replace(true)) {
        return;
    }
    let later = wasm_bindgen::closure::Closure::once_into_js(move || {
        URL_PENDING.with(|p| p.set(false));
        set_url(&ctx);
    });
    let asked = web_sys::window().map(|w| {
        w.set_timeout_with_callback_and_timeout_and_arguments_0(later.unchecked_ref(), 250)
    });
    if !matches!(asked, Some(Ok(_))) {
        URL_PENDING.with(|p| p.set(false));
        set_url(&ctx);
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

    // One run per animation frame: the input events of a drag that arrive within a
    // frame set the scenario, and the frame computes the latest one (the latest value
    // wins).
    let run_now = move || {
        // A frame after the page is gone runs nothing.
        let Some(s) = ctx.scenario.try_get_untracked() else {
            return;
        };
        // The view's stages; the engine reuses every stage whose input is unchanged, so
        // a switch of view computes only what the new view adds.
        let needs = ctx.view.get_untracked().needs();
        let approval = approvals.get_untracked();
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
                set_url_soon(ctx);
            }
            Err(e) => run_error.set(Some(format!(
                "Not computed: {e}. The plots show the last good result."
            ))),
        }
    };
    let scheduled = Rc::new(std::cell::Cell::new(false));
    Effect::new(move |_| {
        ctx.scenario.track();
        ctx.view.track();
        approvals.track();
        if scheduled.replace(true) {
            return;
        }
        let in_frame = {
            let scheduled = Rc::clone(&scheduled);
            let run_now = run_now.clone();
            wasm_bindgen::closure::Closure::once_into_js(move || {
                scheduled.set(false);
                run_now();
            })
        };
        let asked = web_sys::window().map(|w| w.request_animation_frame(in_frame.unchecked_ref()));
        if !matches!(asked, Some(Ok(_))) {
            // No frames to wait for: run at once.
            scheduled.set(false);
            run_now();
        }
    });

    // The figures on screen change with the view and the compensator model only: a
    // memo, so that a slider move keeps every canvas.
    let shown = Memo::new(move |_| ctx.view.get().shown_figures(&ctx.scenario.read()));
    // The view follows the model: a preset or a `model` choice of the other model opens
    // its view.
    Effect::new(move |_| {
        let model = ctx.scenario.with(|s| s.model);
        let current = ctx.view.get_untracked();
        if current.model() != model {
            let next = ctx
                .scenario
                .with_untracked(|s| View::for_scenario(s, current));
            ctx.view.set(next);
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
    // On a phone: the header's secondary buttons and the controls' panel, each behind a
    // button.
    let menu_open = RwSignal::new(false);
    let params_open = RwSignal::new(false);
    // A printed report shows every note whole.
    super::print::open_notes_before_print();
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
        <PrintHead/>
        <header class="top">
            <div class="title">
                <h1>"brakevib"</h1>
                <p class="sub">"Friction-induced vibration of a railway tread brake — the whole chain of Kunla & Suebsomran (2026), computed in your browser."</p>
            </div>
            <div class="actions" class:open=move || menu_open.get()>
                <label for="preset">"Preset "</label>
                <select id="preset" data-testid="preset" on:change=on_preset prop:value=move || ctx.preset.get()>
                    {PRESETS.iter().map(|p| view! { <option value=p.name title=p.description>{p.name}</option> }).collect_view()}
                </select>
                <button class="menu-toggle" data-testid="menu-toggle" aria-expanded=move || menu_open.get().to_string()
                    on:click=move |_| menu_open.update(|m| *m = !*m)>"Menu"</button>
                <button data-testid="tour-start" on:click=move |_| super::tour::go(ctx, ctx.tour.get_untracked().unwrap_or(1))>"Guided tour"</button>
                <button class="secondary" data-testid="present" aria-pressed=move || ctx.present.get().to_string()
                    on:click=move |_| {
                        let on = !ctx.present.get_untracked();
                        ctx.present.set(on);
                        if let Some(b) = web_sys::window().and_then(|w| w.document()).and_then(|d| d.body()) {
                            let _ = b.class_list().toggle_with_force("present", on);
                        }
                    }>{move || if ctx.present.get() { "Normal size" } else { "Presentation mode" }}</button>
                <button class="secondary" data-testid="print" on:click=move |_| { if let Some(w) = web_sys::window() { let _ = w.print(); } }>"Print report"</button>
                <button class="secondary" data-testid="copy-link" on:click=copy_link>{move || if copied.get() { "Link copied" } else { "Copy link" }}</button>
                <button class="secondary" data-testid="download-series" on:click=download_series>"Time series CSV"</button>
                <button class="secondary" data-testid="download-spectrum" on:click=download_spectrum>"Spectrum CSV"</button>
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
                        let s = ctx.scenario.get_untracked();
                        let next = v.scenario(&s);
                        ctx.view.set(v);
                        if next != s {
                            ctx.scenario.set(next);
                        }
                        set_url(&ctx);
                    }>{v.title()}</button>
            }).collect_view()}
        </nav>
        <main class="layout">
            <aside class="params" id="params" aria-label="Parameters" class:open=move || params_open.get()>
                <button class="params-close" data-testid="params-close" on:click=move |_| params_open.set(false)>"Close"</button>
                {move || {
                    let v = ctx.view.get();
                    view! {
                        <KeyGroup view=v/>
                        {v.groups().iter().map(|&g| view! { <ParamGroup group=g view=v/> }).collect_view()}
                    }
                }}
            </aside>
            <section class="results">
                <Readouts/>
                <SolidOffer/>
                <div class="plots">
                    {move || shown.get().into_iter().map(|figure| match figure {
                        Figure::StabilityMap => view! { <MapPanel/> }.into_any(),
                        Figure::Bifurcation => view! { <DiagramPanel/> }.into_any(),
                        Figure::Schematic | Figure::CouplingSchematic => view! { <Animation figure=figure/> }.into_any(),
                        _ => view! { <Plot figure=figure/> }.into_any(),
                    }).collect_view()}
                </div>
                <Notes/>
                <Tables/>
            </section>
        </main>
        <button class="params-toggle" data-testid="params-toggle" aria-controls="params"
            aria-expanded=move || params_open.get().to_string()
            on:click=move |_| params_open.update(|o| *o = !*o)>
            {move || if params_open.get() { "Show the results" } else { "Parameters" }}
        </button>
        <footer class="foot">
            "brakevib computes everything client-side; nothing leaves the page. Source study: N. Kunla, A. Suebsomran, Sound & Vibration 60(1) 3813, 2026."
        </footer>
    }
}

/// The view's readout cards ([`view::readouts`]); a card is re-rendered only when its
/// text changes.
#[component]
fn Readouts() -> impl IntoView {
    let ctx = expect_context::<Ctx>();
    let cards = move || {
        let v = ctx.view.get();
        ctx.out
            .with(|o| o.as_ref().map(|o| view::readouts::readouts(v, &o.results)))
            .unwrap_or_default()
    };
    view! {
        <div class="readouts" data-testid="readouts">
            <For each=cards key=|c| (c.id, c.value.clone()) children=|c| view! {
                <div class="card"><span class="k">{c.label}</span><span class="v" data-testid=c.id>{c.value}</span></div>
            }/>
            <div class="card"><span class="k">"Chain computed in"</span><span class="v" data-testid="compute-ms">{move || ctx.out.with(|o| o.as_ref().map(|o| format!("{:.1} ms", o.ms))).unwrap_or_default()}</span></div>
        </div>
    }
}

/// The compensator view's offer of the solid model, where the beam is selected.
#[component]
fn SolidOffer() -> impl IntoView {
    let ctx = expect_context::<Ctx>();
    let offered = Memo::new(move |_| ctx.view.get().offers_solid(&ctx.scenario.read()));
    let choose = move |_| {
        let mut next = ctx.scenario.get_untracked();
        if next.set("compensator_model", "solid").is_ok() {
            ctx.scenario.set(next);
        }
    };
    view! {
        <div class="offer" data-testid="solid-offer" class:hidden=move || !offered.get()>
            <p>"The modes come from the beam model. The axisymmetric solid (harmonics 0–2, the same profile) tells how far a short, thick rod departs from it."</p>
            <button data-testid="use-solid" on:click=choose>"Compute the solid model too"</button>
        </div>
    }
}

/// The notes the view shows, in the chain's order, each collapsed to its first
/// sentence; a note's DOM stays while its text does not change.
#[component]
fn Notes() -> impl IntoView {
    let ctx = expect_context::<Ctx>();
    let notes = move || {
        let ids = ctx.view.get().notes();
        ctx.out
            .with(|o| {
                o.as_ref().map(|o| {
                    ids.iter()
                        .filter_map(|id| o.results.notes.iter().find(|n| n.id == *id).cloned())
                        .collect::<Vec<_>>()
                })
            })
            .unwrap_or_default()
    };
    view! {
        <section class="notes" aria-label="Teaching notes">
            <h2>"What the numbers say"</h2>
            <For each=notes key=|n| (n.id, n.text.clone()) children=|n| {
                let (first, rest) = view::words::first_sentence(&n.text);
                let (first, rest) = (first.to_owned(), rest.to_owned());
                let more = !rest.is_empty();
                view! {
                    <details class="note" data-testid=format!("note-{}", n.id)>
                        <summary><strong>{n.title}</strong>" "<span class="lead">{first}</span>{more.then(|| view! { <span class="more">" more"</span> })}</summary>
                        <p>{rest}</p>
                    </details>
                }
            }/>
        </section>
    }
}
