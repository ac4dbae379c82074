//! The browser page (wasm32 only): a thin leptos shell over the core.
//!
//! Inputs become a [`Scenario`] through the same key table as the CLI; [`Results`]
//! become pixels through [`crate::plots`]. No physics here.

use std::cell::RefCell;
use std::collections::BTreeMap;
use std::rc::Rc;

use leptos::prelude::*;
use plotters::prelude::IntoDrawingArea;
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind,
};
use plotters_canvas::CanvasBackend;
use wasm_bindgen::{JsCast, JsValue};

use crate::plots::{self, Style, PLOTS};
use crate::resonance::{Row, Verdict};
use crate::scenario::{Damping, Group, KeySpec, Kind, Scenario, Value, KEYS, PRESETS};
use crate::{Engine, Results};

/// Mounts the app on `<body>` (the binary's `main` under wasm32).
pub fn mount() {
    console_error_panic_hook::set_once();
    leptos::mount::mount_to_body(App);
}

/// Times the chain in the page (`window.wasmBindings.bench_chain(query, repeat)`, used
/// by scripts/bench.sh): the JSON of `brakevib bench`, or `{"error": …}`.
#[wasm_bindgen::prelude::wasm_bindgen]
pub fn bench_chain(query: &str, repeat: u32) -> String {
    let report = Scenario::from_query(query)
        .map_err(crate::Error::from)
        .and_then(|s| crate::chain::bench(&s, repeat as usize, &now_ms));
    match report {
        Ok(r) => serde_json::to_string(&r).unwrap_or_default(),
        Err(e) => serde_json::json!({ "error": e.to_string() }).to_string(),
    }
}

fn now_ms() -> f64 {
    web_sys::window()
        .and_then(|w| w.performance())
        .map_or(0.0, |p| p.now())
}

/// Longest run the page starts on its own, in page time [ms]: the long-task threshold,
/// so that a slider drag never blocks the page for longer.
const LIVE_BUDGET_MS: f64 = 50.0;
/// Page milliseconds per estimated native millisecond before any run has been timed.
const INITIAL_SPEED: f64 = 1.5;

/// What makes a run expensive, in words.
fn cost_words(e: &crate::chain::CostEstimate) -> String {
    let mut parts = vec![
        format!("{:.0} solver steps", e.ode_steps),
        format!("{:.0} samples", e.samples),
    ];
    if !e.modal_cached {
        parts.push(format!("{} beam elements", e.elements));
    }
    parts.join(", ")
}

/// Slider range (lo, hi, logarithmic) for a key: a practical span inside the valid one.
fn slider_range(spec: &KeySpec) -> (f64, f64, bool) {
    match spec.key {
        "cylinder_diameter_mm" => (100.0, 400.0, false),
        "cylinder_pressure_mpa" => (0.1, 1.0, false),
        "leverage_ratio" => (1.0, 6.0, false),
        "levers_per_axle" => (1.0, 4.0, false),
        "axles" => (1.0, 12.0, false),
        "blocks" => (4.0, 48.0, false),
        "cylinder_efficiency" | "rigging_efficiency" => (0.5, 1.0, false),
        "mu_design" => (0.1, 0.6, false),
        "vehicle_mass_kg" => (1e4, 2e5, true),
        "braking_efficiency" => (0.05, 1.0, false),
        "initial_speed_kmh" => (0.0, 160.0, false),
        "adhesion_limit" => (0.05, 0.4, false),
        "deceleration_m_s2" => (0.2, 5.0, false),
        "duration_s" => (0.2, 20.0, true),
        "block_mass_kg" => (0.1, 20.0, true),
        "stiffness_n_m" => (1e4, 1e8, true),
        "damping_ratio" => (0.0, 0.5, false),
        "damping_ns_m" => (0.0, 2000.0, false),
        "normal_force_kn" => (1.0, 40.0, false),
        "mu_constant" => (0.05, 0.6, false),
        "mu_k1" => (0.001, 0.2, true),
        "mu_k2" | "mu_k3" | "mu_k4" | "mu_k5" => (1.0, 500.0, true),
        "rtol" => (1e-10, 1e-3, true),
        "atol" => (1e-14, 1e-6, true),
        "max_steps" => (1e3, 1e6, true),
        "sample_rate_hz" => (500.0, 50_000.0, true),
        "compensator_diameter_mm" => (10.0, 60.0, false),
        "compensator_length_mm" => (100.0, 600.0, false),
        "youngs_modulus_gpa" => (50.0, 400.0, false),
        "density_kg_m3" => (1000.0, 20_000.0, false),
        "poisson_ratio" => (0.0, 0.49, false),
        "elements" => (1.0, 400.0, true),
        "resonance_margin_percent" => (1.0, 50.0, false),
        "compensator_damping_ratio" => (0.0, 0.05, false),
        _ => match spec.kind {
            Kind::Real { min, max, .. } => (min, max, false),
            Kind::Count { min, max } => (f64::from(min), f64::from(max), false),
            Kind::Choice(_) => (0.0, 1.0, false),
        },
    }
}

const STEPS: f64 = 1000.0;

fn to_slider(v: f64, (lo, hi, log): (f64, f64, bool)) -> f64 {
    let p = if log {
        (v.max(lo).ln() - lo.ln()) / (hi.ln() - lo.ln())
    } else {
        (v - lo) / (hi - lo)
    };
    (p.clamp(0.0, 1.0) * STEPS).round()
}

fn from_slider(pos: f64, (lo, hi, log): (f64, f64, bool), count: bool) -> f64 {
    let p = (pos / STEPS).clamp(0.0, 1.0);
    let v = if log {
        (lo.ln() + p * (hi.ln() - lo.ln())).exp()
    } else {
        lo + p * (hi - lo)
    };
    if count {
        v.round()
    } else {
        // Three significant digits keep slider values readable and in the URL short.
        let mag = 10f64.powf(v.abs().log10().floor() - 2.0);
        if v == 0.0 || !mag.is_finite() {
            v
        } else {
            (v / mag).round() * mag
        }
    }
}

/// The number a key shows: its own value, or the value derived from other stages.
fn shown_value(spec: &KeySpec, s: &Scenario, r: Option<&Results>) -> Option<f64> {
    match (spec.get)(s) {
        Value::Real(x) => Some(x),
        Value::Count(n) => Some(f64::from(n)),
        Value::Absent => Some(match spec.key {
            "damping_ratio" => s.damping_ratio(),
            _ => s.damping_ns_m(),
        }),
        Value::Auto => r.map(|r| match spec.key {
            "deceleration_m_s2" => r.response.deceleration_m_s2,
            "duration_s" => r.response.duration_s,
            _ => r.response.normal_force_kn,
        }),
        Value::Choice(_) => None,
    }
}

/// Six significant digits: derived values (c from ζ, say) stay readable.
fn fmt_shown(x: f64) -> String {
    crate::scenario::fmt_num(format!("{x:.5e}").parse().unwrap_or(x))
}

#[derive(Clone)]
struct Out {
    results: Rc<Results>,
    ms: f64,
}

#[derive(Clone, Copy)]
struct Ctx {
    scenario: RwSignal<Scenario>,
    preset: RwSignal<&'static str>,
    out: RwSignal<Option<Out>, LocalStorage>,
    field_errors: RwSignal<BTreeMap<&'static str, String>>,
}

fn initial_scenario() -> (Scenario, &'static str, Option<String>) {
    let search = web_sys::window()
        .and_then(|w| w.location().search().ok())
        .unwrap_or_default();
    let p = crate::page::PageState::from_query(&search);
    (p.scenario, p.preset, p.notice)
}

fn set_url(s: &Scenario) {
    if let Some(w) = web_sys::window() {
        if let Ok(h) = w.history() {
            let _ =
                h.replace_state_with_url(&JsValue::NULL, "", Some(&format!("?{}", s.to_query())));
        }
    }
}

/// The whole page.
#[component]
pub fn App() -> impl IntoView {
    let (initial, preset0, url_error) = initial_scenario();
    let ctx = Ctx {
        scenario: RwSignal::new(initial),
        preset: RwSignal::new(preset0),
        out: RwSignal::new_local(None),
        field_errors: RwSignal::new(BTreeMap::new()),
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
    provide_context(ctx);

    Effect::new(move |_| {
        let s = ctx.scenario.get();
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
        let res = engine.borrow_mut().run(&s);
        let ms = now_ms() - t0;
        if est.native_ms > 1.0 {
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
                set_url(&s);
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
        <main class="layout">
            <aside class="params" aria-label="Parameters">
                {Group::ALL.iter().map(|&g| view! { <ParamGroup group=g/> }).collect_view()}
            </aside>
            <section class="results">
                <Readouts/>
                <div class="plots">
                    {PLOTS.iter().map(|&(id, title)| view! { <Plot id=id title=title/> }).collect_view()}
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
fn ParamGroup(group: Group) -> impl IntoView {
    let keys: Vec<&'static KeySpec> = KEYS.iter().filter(|k| k.group == group).collect();
    view! {
        <details class="group" open=true>
            <summary>{group.title()}</summary>
            {keys.into_iter().map(|spec| view! { <Control spec=spec/> }).collect_view()}
        </details>
    }
}

fn apply(ctx: Ctx, spec: &'static KeySpec, text: &str) {
    let mut next = ctx.scenario.get_untracked();
    let res = next.set(spec.key, text).and_then(|_| next.validate());
    ctx.field_errors.update(|m| {
        match &res {
            Ok(()) => m.remove(spec.key),
            Err(e) => m.insert(spec.key, e.to_string()),
        };
    });
    if res.is_ok() {
        ctx.scenario.set(next);
    }
}

#[component]
fn Control(spec: &'static KeySpec) -> impl IntoView {
    let ctx = expect_context::<Ctx>();
    let id = format!("key-{}", spec.key);
    let unit = if spec.unit.is_empty() {
        String::new()
    } else {
        format!(" [{}]", spec.unit)
    };
    let error = move || ctx.field_errors.with(|m| m.get(spec.key).cloned());
    let reset = move |_| {
        if let Ok(p) = Scenario::preset(ctx.preset.get_untracked()) {
            let text = spec.get_text(&p);
            let text = if matches!((spec.get)(&p), Value::Absent) {
                // The preset gives the damping the other way: switch back to it.
                match p.damping {
                    Damping::Ratio(z) => {
                        return apply(
                            ctx,
                            KeySpec::find("damping_ratio").unwrap_or(spec),
                            &z.to_string(),
                        )
                    }
                    Damping::Coefficient(c) => {
                        return apply(
                            ctx,
                            KeySpec::find("damping_ns_m").unwrap_or(spec),
                            &c.to_string(),
                        )
                    }
                }
            } else {
                text
            };
            apply(ctx, spec, &text);
        }
    };
    let range_title = format!("{}: {}. {}", spec.key, spec.range_text(), spec.note);
    let input = match spec.kind {
        Kind::Choice(names) => view! {
            <select id=id.clone() data-testid=format!("input-{}", spec.key) title=range_title.clone()
                prop:value=move || spec.get_text(&ctx.scenario.get())
                on:change=move |ev| apply(ctx, spec, &event_target_value(&ev))>
                {names.iter().map(|n| view! { <option value=*n>{*n}</option> }).collect_view()}
            </select>
        }
        .into_any(),
        _ => {
            let range = slider_range(spec);
            let count = matches!(spec.kind, Kind::Count { .. });
            let auto_ok = matches!(spec.kind, Kind::Real { auto: true, .. });
            let is_auto = move || matches!((spec.get)(&ctx.scenario.get()), Value::Auto);
            let shown = move || {
                let s = ctx.scenario.get();
                let r = ctx.out.with(|o| o.as_ref().map(|o| o.results.clone()));
                shown_value(spec, &s, r.as_deref())
            };
            view! {
                <input type="range" min="0" max=STEPS.to_string() step="1" class="slider"
                    aria-label=format!("{}{}", spec.label, unit) data-testid=format!("slider-{}", spec.key)
                    prop:value=move || shown().map_or(0.0, |v| to_slider(v, range)).to_string()
                    on:input=move |ev| {
                        let pos: f64 = event_target_value(&ev).parse().unwrap_or(0.0);
                        apply(ctx, spec, &crate::scenario::fmt_num(from_slider(pos, range, count)));
                    }/>
                <input type="text" inputmode="decimal" id=id.clone() class="num" title=range_title.clone()
                    data-testid=format!("input-{}", spec.key)
                    class:derived=move || matches!((spec.get)(&ctx.scenario.get()), Value::Auto | Value::Absent)
                    prop:value=move || shown().map_or_else(|| "auto".to_owned(), fmt_shown)
                    on:change=move |ev| apply(ctx, spec, &event_target_value(&ev))/>
                {auto_ok.then(|| view! {
                    <label class="auto"><input type="checkbox" data-testid=format!("auto-{}", spec.key)
                        prop:checked=is_auto
                        on:change=move |ev| {
                            let on = event_target::<web_sys::HtmlInputElement>(&ev).checked();
                            let text = if on { "auto".to_owned() } else { shown().map_or_else(|| "1".to_owned(), fmt_shown) };
                            apply(ctx, spec, &text);
                        }/>"auto"</label>
                })}
            }
            .into_any()
        }
    };
    view! {
        <div class="control" class:invalid=move || error().is_some()>
            <div class="label-row">
                <label for=id class="label" title=spec.note>{spec.label}<span class="unit">{unit.clone()}</span></label>
                <span class="range" data-testid=format!("range-{}", spec.key)>{spec.range_text()}</span>
            </div>
            <div class="inputs">
                {input}
                <button class="reset" title="Reset to the preset's value" aria-label=format!("Reset {}", spec.label) on:click=reset>"↺"</button>
            </div>
            <div class="field-error" data-testid=format!("error-{}", spec.key) role="alert">{move || error().unwrap_or_default()}</div>
        </div>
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
fn Plot(id: &'static str, title: &'static str) -> impl IntoView {
    let ctx = expect_context::<Ctx>();
    let canvas = NodeRef::<leptos::html::Canvas>::new();
    let log = RwSignal::new(true);
    let size_tick = RwSignal::new(0u32);
    let draws = RwSignal::new(0u32);
    let plot_error = RwSignal::new(None::<String>);

    // Redraw when the container changes size.
    Effect::new(move |_| {
        let Some(el) = canvas.get() else { return };
        let cb = wasm_bindgen::closure::Closure::<dyn FnMut(js_sys::Array)>::new(
            move |_entries: js_sys::Array| {
                size_tick.update(|t| *t = t.wrapping_add(1));
            },
        );
        if let Ok(obs) = web_sys::ResizeObserver::new(cb.as_ref().unchecked_ref()) {
            obs.observe(&el);
        }
        cb.forget();
    });

    Effect::new(move |_| {
        size_tick.track();
        let log_amplitude = log.get();
        let Some(out) = ctx.out.get() else { return };
        let Some(el) = canvas.get() else { return };
        let c: web_sys::HtmlCanvasElement = el;
        let dpr = web_sys::window()
            .map_or(1.0, |w| w.device_pixel_ratio())
            .max(1.0);
        let (w, h) = (
            c.client_width().max(300) as f64,
            c.client_height().max(200) as f64,
        );
        c.set_width((w * dpr) as u32);
        c.set_height((h * dpr) as u32);
        let Some(backend) = Canvas::new(c.clone()) else {
            return;
        };
        let root = backend.into_drawing_area();
        let style = Style {
            scale: dpr,
            log_amplitude,
        };
        let res = plots::by_id::<Canvas>(id).map_or(Ok(()), |f| f(&root, &out.results, &style));
        plot_error.set(res.err().map(|e| e.to_string()));
        draws.update(|d| *d += 1);
    });

    let png = move |_| {
        if let Some(c) = canvas.get_untracked() {
            if let Ok(url) = c.to_data_url_with_type("image/png") {
                download_url(&format!("brakevib-{id}.png"), &url);
            }
        }
    };
    view! {
        <figure class="plot" data-testid=format!("plot-{id}")>
            <figcaption>
                <span>{title}</span>
                {(id == "spectrum").then(|| view! {
                    <label class="toggle"><input type="checkbox" data-testid="log-amplitude" prop:checked=move || log.get()
                        on:change=move |ev| log.set(event_target::<web_sys::HtmlInputElement>(&ev).checked())/>"log amplitude"</label>
                })}
                <button class="png" data-testid=format!("png-{id}") on:click=png>"PNG"</button>
            </figcaption>
            <canvas node_ref=canvas data-testid=format!("canvas-{id}") data-draws=move || draws.get().to_string()
                role="img" aria-label=title></canvas>
            <div class="field-error">{move || plot_error.get().unwrap_or_default()}</div>
        </figure>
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

#[component]
fn Tables() -> impl IntoView {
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

fn download_url(name: &str, url: &str) {
    let Some(doc) = web_sys::window().and_then(|w| w.document()) else {
        return;
    };
    let Ok(el) = doc.create_element("a") else {
        return;
    };
    let Ok(a) = el.dyn_into::<web_sys::HtmlAnchorElement>() else {
        return;
    };
    a.set_href(url);
    a.set_download(name);
    a.click();
}

fn download_text(name: &str, text: &str) {
    let parts = js_sys::Array::of1(&JsValue::from_str(text));
    let opts = web_sys::BlobPropertyBag::new();
    opts.set_type("text/csv");
    let Ok(blob) = web_sys::Blob::new_with_str_sequence_and_options(&parts, &opts) else {
        return;
    };
    let Ok(url) = web_sys::Url::create_object_url_with_blob(&blob) else {
        return;
    };
    download_url(name, &url);
    let _ = web_sys::Url::revoke_object_url(&url);
}

/// plotters' canvas backend, measuring text with the canvas (`measureText`) instead of
/// plotters' default web font layout, which inserts a styled `<span>` into the page and
/// so breaks a strict Content-Security-Policy (`style-src 'self'`).
struct Canvas {
    inner: CanvasBackend,
    ctx: web_sys::CanvasRenderingContext2d,
}

impl Canvas {
    fn new(canvas: web_sys::HtmlCanvasElement) -> Option<Self> {
        let ctx = canvas
            .get_context("2d")
            .ok()??
            .dyn_into::<web_sys::CanvasRenderingContext2d>()
            .ok()?;
        Some(Canvas {
            inner: CanvasBackend::with_canvas_object(canvas)?,
            ctx,
        })
    }
}

type CanvasError = DrawingErrorKind<<CanvasBackend as DrawingBackend>::ErrorType>;

impl DrawingBackend for Canvas {
    type ErrorType = <CanvasBackend as DrawingBackend>::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.inner.get_size()
    }
    fn ensure_prepared(&mut self) -> Result<(), CanvasError> {
        self.inner.ensure_prepared()
    }
    fn present(&mut self) -> Result<(), CanvasError> {
        self.inner.present()
    }
    fn draw_pixel(&mut self, point: BackendCoord, color: BackendColor) -> Result<(), CanvasError> {
        self.inner.draw_pixel(point, color)
    }
    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), CanvasError> {
        self.inner.draw_line(from, to, style)
    }
    fn draw_rect<S: BackendStyle>(
        &mut self,
        ul: BackendCoord,
        br: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), CanvasError> {
        self.inner.draw_rect(ul, br, style, fill)
    }
    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), CanvasError> {
        self.inner.draw_path(path, style)
    }
    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), CanvasError> {
        self.inner.draw_circle(center, radius, style, fill)
    }
    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), CanvasError> {
        self.inner.fill_polygon(vert, style)
    }
    fn draw_text<S: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &S,
        pos: BackendCoord,
    ) -> Result<(), CanvasError> {
        self.inner.draw_text(text, style, pos)
    }
    fn estimate_text_size<S: BackendTextStyle>(
        &self,
        text: &str,
        style: &S,
    ) -> Result<(u32, u32), CanvasError> {
        let size = style.size();
        self.ctx.set_font(&format!(
            "{} {}px {}",
            style.style().as_str(),
            size,
            style.family().as_str()
        ));
        let width = self
            .ctx
            .measure_text(text)
            .map_or(size * 0.6 * text.chars().count() as f64, |m| m.width());
        Ok((width.ceil().max(0.0) as u32, size.ceil().max(0.0) as u32))
    }
}
