//! A plot figure: a canvas drawn by [`crate::plots`] through [`super::canvas::Canvas`],
//! redrawn on new results and on resize, with a PNG download.

use leptos::prelude::*;
use plotters::prelude::IntoDrawingArea;
use wasm_bindgen::JsCast;

use super::canvas::Canvas;
use super::{download_url, Ctx};
use crate::plots::{self, Style};

#[component]
pub(super) fn Plot(id: &'static str, title: &'static str) -> impl IntoView {
    let ctx = expect_context::<Ctx>();
    let canvas = NodeRef::<leptos::html::Canvas>::new();
    let log = ctx.log_amplitude;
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
        let cursor_s = ctx.cursor.get();
        let Some(out) = ctx.out.get() else { return };
        let Some(el) = canvas.get() else { return };
        let c: web_sys::HtmlCanvasElement = el;
        let Some(backend) = super::sized_backend(&c, 200) else {
            return;
        };
        let root = backend.into_drawing_area();
        let style = Style {
            scale: super::plot_scale(ctx.present.get()),
            log_amplitude,
            cursor_s,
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
        <figure class="plot" data-testid=format!("plot-{id}") class:dim=move || super::tour::dimmed(ctx, id) class:lit=move || super::tour::lit(ctx, id)>
            <figcaption>
                <span>{title}</span>
                {(id == "spectrum").then(|| view! {
                    <label class="toggle"><input type="checkbox" data-testid="log-amplitude" prop:checked=move || log.get()
                        on:change=move |ev| log.set(event_target::<web_sys::HtmlInputElement>(&ev).checked())/>"log amplitude"</label>
                })}
                <button class="png" data-testid=format!("png-{id}") on:click=png>"PNG"</button>
            </figcaption>
            <canvas node_ref=canvas data-testid=format!("canvas-{id}") data-draws=move || draws.get().to_string()
                role="img" aria-label=title aria-describedby=format!("alt-{id}")></canvas>
            <div class="field-error">{move || plot_error.get().unwrap_or_default()}</div>
            <PlotText id=id/>
        </figure>
    }
}

/// The plot's text alternative: a one-line summary (also the canvas's description) and
/// its data as a table on request ([`crate::describe`]).
#[component]
pub(super) fn PlotText(id: &'static str) -> impl IntoView {
    let ctx = expect_context::<Ctx>();
    let line = move || {
        ctx.out
            .with(|o| o.as_ref().map(|o| crate::describe::summary(id, &o.results)))
            .unwrap_or_default()
    };
    let open = RwSignal::new(false);
    view! {
        <p class="alt" id=format!("alt-{id}") data-testid=format!("alt-{id}")>{line}</p>
        <details class="data" on:toggle=move |ev| open.set(event_target::<web_sys::HtmlDetailsElement>(&ev).open())>
            <summary data-testid=format!("data-{id}")>"Data as a table"</summary>
            {move || open.get().then(|| ctx.out.with(|o| o.as_ref().map(|o| {
                let t = crate::describe::table(id, &o.results);
                view! {
                    <table data-testid=format!("table-{id}")>
                        <thead><tr>{t.headers.iter().map(|h| view! { <th scope="col">{h.clone()}</th> }).collect_view()}</tr></thead>
                        <tbody>{t.rows.iter().map(|row| view! {
                            <tr>{row.iter().map(|c| view! { <td>{c.clone()}</td> }).collect_view()}</tr>
                        }).collect_view()}</tbody>
                    </table>
                }
            })))}
        </details>
    }
}
