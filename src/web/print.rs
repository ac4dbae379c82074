//! The printed report's head — brakevib, the preset, the link, the date and the keys
//! moved from the preset — shown only in print, and the notes unfolded for print.

use leptos::prelude::*;
use wasm_bindgen::JsCast;

use super::Ctx;
use study::scenario::Scenario;

#[component]
pub(super) fn PrintHead() -> impl IntoView {
    let ctx = expect_context::<Ctx>();
    let link = move || {
        // Tracks the scenario: the link follows each run.
        ctx.out.track();
        web_sys::window()
            .and_then(|w| w.location().href().ok())
            .unwrap_or_default()
    };
    let date = move || {
        ctx.out.track();
        String::from(
            js_sys::Date::new_0().to_locale_string("en-GB", &wasm_bindgen::JsValue::UNDEFINED),
        )
    };
    let changed = move || {
        let preset = Scenario::preset(ctx.preset.get()).unwrap_or_default();
        ctx.scenario.with(|s| view::page::changed_keys(s, &preset))
    };
    view! {
        <section class="print-head" data-testid="print-head">
            <h1>"brakevib report"</h1>
            <p>"Preset "<strong data-testid="print-preset">{move || ctx.preset.get()}</strong>", view “"{move || ctx.view.get().title()}"”, computed "<span>{date}</span>"."</p>
            <p class="print-link">"Link: "<span data-testid="print-link">{link}</span></p>
            {move || {
                let rows = changed();
                if rows.is_empty() {
                    view! { <p>"Inputs: the preset's, unchanged."</p> }.into_any()
                } else {
                    view! {
                        <table class="print-inputs" data-testid="print-inputs">
                            <thead><tr><th>"Input moved from the preset"</th><th>"Value"</th><th>"Preset"</th></tr></thead>
                            <tbody>{rows.into_iter().map(|c| view! {
                                <tr><td>{c.label}" ("<code>{c.key}</code>")"</td><td class="n">{c.value}</td><td class="n">{c.preset}</td></tr>
                            }).collect_view()}</tbody>
                        </table>
                    }.into_any()
                }
            }}
        </section>
    }
}

/// Opens every note before the page prints (a folded note would print its first
/// sentence only).
pub(super) fn open_notes_before_print() {
    let handler = wasm_bindgen::closure::Closure::<dyn FnMut()>::new(|| {
        let Some(doc) = web_sys::window().and_then(|w| w.document()) else {
            return;
        };
        if let Ok(list) = doc.query_selector_all("details.note") {
            for i in 0..list.length() {
                if let Some(el) = list
                    .item(i)
                    .and_then(|n| n.dyn_into::<web_sys::Element>().ok())
                {
                    let _ = el.set_attribute("open", "");
                }
            }
        }
    });
    if let Some(w) = web_sys::window() {
        let _ = w.add_event_listener_with_callback("beforeprint", handler.as_ref().unchecked_ref());
    }
    handler.forget();
}
