//! The browser page (wasm32 only): a thin leptos shell over the core.
//!
//! Inputs become a [`Scenario`] through the same key table as the CLI; [`Results`]
//! become pixels through [`view::plots`]. No physics here. The page is a set of views
//! ([`view::views::View`], `view=` in the URL), each a set of control groups and figures.
//!
//! * [`app`] — the page, its views, the run loop (with the cost gate) and the URL;
//! * [`controls`] — one slider and text field per key, from the key table;
//! * [`plots`] — the plot figures on canvases;
//! * [`animation`] — the moving schematic, its scrubber and the time plots' cursor;
//! * [`map`] — the stability map: axes, metric, background cells, click to set;
//! * [`workers`] — the map's workers, which run its cells off the main thread;
//! * [`diagram_worker`] — the steady-state diagram's worker;
//! * [`tour`] — the guided tour's panel, its keys and the dimming of other plots;
//! * [`tables`] — the reproduction and resonance tables;
//! * [`print`] — the printed report's head and unfolded notes;
//! * [`canvas`] — plotters' canvas backend with text measured by the canvas.

mod animation;
mod app;
mod bifurcation;
mod canvas;
mod controls;
mod diagram_worker;
mod map;
mod plots;
mod print;
mod tables;
mod tour;
mod workers;

use std::collections::BTreeMap;
use std::rc::Rc;

use leptos::prelude::*;
use wasm_bindgen::{JsCast, JsValue};

use study::scenario::Scenario;
use study::Results;
use view::page::MapChoice;
use view::views::View;

pub use app::App;

/// Mounts the app on `<body>` (the binary's `main` under wasm32). In a map worker,
/// which starts the same module without a window, it does nothing.
pub fn mount() {
    console_error_panic_hook::set_once();
    if web_sys::window().is_none() {
        return;
    }
    leptos::mount::mount_to_body(App);
}

/// Times the chain in the page (`window.wasmBindings.bench_chain(query, repeat)`, used
/// by scripts/bench.sh): the JSON of `brakevib bench`, or `{"error": …}`.
#[wasm_bindgen::prelude::wasm_bindgen]
pub fn bench_chain(query: &str, repeat: u32) -> String {
    let report = Scenario::from_query(query)
        .map_err(study::Error::from)
        .and_then(|s| {
            study::bench::bench(&s, repeat as usize, &crate::bench::slider_cases(), &now_ms)
        });
    match report {
        Ok(r) => serde_json::to_string(&r).unwrap_or_default(),
        Err(e) => serde_json::json!({ "error": e.to_string() }).to_string(),
    }
}

/// Runs the speed suite in the page (`window.wasmBindings.bench_suite(repeat)`, used by
/// scripts/bench.sh): the JSON of `brakevib suite`, or `{"error": …}`.
#[wasm_bindgen::prelude::wasm_bindgen]
pub fn bench_suite(repeat: u32) -> String {
    match study::bench::suite(repeat as usize, &now_ms) {
        Ok(r) => serde_json::to_string(&r).unwrap_or_default(),
        Err(e) => serde_json::json!({ "error": e.to_string() }).to_string(),
    }
}

pub(crate) fn now_ms() -> f64 {
    web_sys::window()
        .and_then(|w| w.performance())
        .map_or(0.0, |p| p.now())
}

#[derive(Clone)]
pub(crate) struct Out {
    results: Rc<Results>,
    ms: f64,
}

#[derive(Clone, Copy)]
pub(crate) struct Ctx {
    scenario: RwSignal<Scenario>,
    preset: RwSignal<&'static str>,
    out: RwSignal<Option<Out>, LocalStorage>,
    field_errors: RwSignal<BTreeMap<&'static str, String>>,
    view: RwSignal<View>,
    log_amplitude: RwSignal<bool>,
    map: RwSignal<MapChoice>,
    /// The animation's time [s]: the cursor on every time plot (None: no cursor).
    cursor: RwSignal<Option<f64>>,
    /// Presentation mode: larger type, thicker lines (for a projector).
    present: RwSignal<bool>,
    /// The open step of the guided tour (1-based).
    tour: RwSignal<Option<usize>>,
    /// The time window of every time plot (None: the whole record).
    zoom: RwSignal<Option<view::zoom::TimeWindow>>,
}

/// A plotters backend on canvas `c`, its pixel buffer sized to its CSS box (at least
/// 300 × `min_height` CSS px) times the device-pixel ratio. The buffer is resized only
/// when that size changed: a resize clears the canvas and invalidates the page's
/// layout, which the next canvas's size query would then recompute.
///
/// `css_px`: the box's size as the last ResizeObserver entry gave it, so that a redraw
/// does not query (and so force) the layout; without one, the box is measured.
fn sized_backend(
    c: &web_sys::HtmlCanvasElement,
    min_height: i32,
    css_px: Option<(f64, f64)>,
) -> Option<canvas::Canvas> {
    let dpr = web_sys::window()
        .map_or(1.0, |w| w.device_pixel_ratio())
        .max(1.0);
    let (w, h) =
        css_px.unwrap_or_else(|| (f64::from(c.client_width()), f64::from(c.client_height())));
    let (w, h) = (w.max(300.0), h.max(f64::from(min_height)));
    let (bw, bh) = ((w * dpr) as u32, (h * dpr) as u32);
    let kept = c.width() == bw && c.height() == bh;
    if !kept {
        c.set_width(bw);
        c.set_height(bh);
    }
    let backend = canvas::Canvas::new(c.clone())?;
    if kept {
        backend.clear(bw, bh);
    }
    Some(backend)
}

/// Scale of a plot's fonts and strokes: the device-pixel ratio, ×1.5 in presentation
/// mode.
pub(crate) fn plot_scale(present: bool) -> f64 {
    let dpr = web_sys::window()
        .map_or(1.0, |w| w.device_pixel_ratio())
        .max(1.0);
    if present {
        1.5 * dpr
    } else {
        dpr
    }
}

/// Keeps `css_px` at `el`'s CSS box size [px] (ResizeObserver), and ticks `tick` on
/// every change, so that redraws need not query the layout.
pub(crate) fn observe_size(
    el: &web_sys::Element,
    css_px: StoredValue<Option<(f64, f64)>>,
    tick: Option<RwSignal<u32>>,
) {
    let cb = wasm_bindgen::closure::Closure::<dyn FnMut(js_sys::Array)>::new(
        move |entries: js_sys::Array| {
            if let Some(e) = entries
                .iter()
                .last()
                .and_then(|e| e.dyn_into::<web_sys::ResizeObserverEntry>().ok())
            {
                let r = e.content_rect();
                css_px.set_value(Some((r.width(), r.height())));
            }
            if let Some(t) = tick {
                t.update(|t| *t = t.wrapping_add(1));
            }
        },
    );
    if let Ok(obs) = web_sys::ResizeObserver::new(cb.as_ref().unchecked_ref()) {
        obs.observe(el);
    }
    cb.forget();
}

/// Sets `visible` while `el` is on screen or within a tenth of a screen of it
/// (IntersectionObserver; without one, always).
pub(crate) fn observe_visibility(el: &web_sys::Element, visible: RwSignal<bool>) {
    let cb = wasm_bindgen::closure::Closure::<dyn FnMut(js_sys::Array)>::new(
        move |entries: js_sys::Array| {
            for e in entries.iter() {
                if let Ok(e) = e.dyn_into::<web_sys::IntersectionObserverEntry>() {
                    visible.set(e.is_intersecting());
                }
            }
        },
    );
    let init = web_sys::IntersectionObserverInit::new();
    init.set_root_margin("10% 0px");
    match web_sys::IntersectionObserver::new_with_options(cb.as_ref().unchecked_ref(), &init) {
        Ok(obs) => obs.observe(el),
        Err(_) => visible.set(true),
    }
    cb.forget();
}

pub(crate) fn download_url(name: &str, url: &str) {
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

pub(crate) fn download_text(name: &str, text: &str) {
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
