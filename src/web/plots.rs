//! A plot figure: a canvas drawn by [`view::figures`] through [`super::canvas::Canvas`],
//! redrawn on new results and on resize, with a PNG download.
//!
//! The time plots ([`Figure::has_time_axis`]) share one time window ([`view::zoom`]): drag
//! across one to zoom all of them, Shift+drag to pan, double-click (or "Whole record")
//! to reset; with the plot focused, + − ← → and 0 do the same from the keyboard.

use leptos::prelude::*;
use plotters::prelude::IntoDrawingArea;

use super::canvas::Canvas;
use super::{download_url, Ctx};
use view::figures::{self, Figure};
use view::kit::table::DataTable;
use view::kit::{Style, TimeFrame};
use view::zoom::TimeWindow;

/// A drag on a time plot: where it started and where the pointer is [CSS px from the
/// canvas's left edge], and whether it pans (Shift) or zooms.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Drag {
    x0: f64,
    x1: f64,
    pan: bool,
}

/// Narrowest drag that zooms [CSS px]; anything less is a click.
const MIN_DRAG_PX: f64 = 5.0;

/// Backend pixels per CSS pixel of canvas `c` (its buffer is its box × the device-pixel
/// ratio).
fn px_per_css(c: &web_sys::HtmlCanvasElement) -> f64 {
    f64::from(c.width()) / f64::from(c.client_width().max(1))
}

#[component]
pub(super) fn Plot(figure: Figure) -> impl IntoView {
    let (id, title) = (figure.id(), figure.title());
    let ctx = expect_context::<Ctx>();
    let canvas = NodeRef::<leptos::html::Canvas>::new();
    let log = ctx.log_amplitude;
    let size_tick = RwSignal::new(0u32);
    let draws = RwSignal::new(0u32);
    let plot_error = RwSignal::new(None::<String>);
    let timed = figure.has_time_axis();
    // Where the last drawing put its time axis, and the longest record it shows [s].
    let frame = StoredValue::new(None::<TimeFrame>);
    let record_s = StoredValue::new(0.0f64);
    let shown = RwSignal::new(None::<(f64, f64)>);
    let drag = RwSignal::new(None::<Drag>);

    // Only a canvas on screen (or within a screen of it) draws; one off screen draws
    // when it comes into view.
    let visible = RwSignal::new(false);
    // The canvas's CSS box [px], from its ResizeObserver.
    let css_px = StoredValue::new(None::<(f64, f64)>);
    // What the canvas shows now: the results, the style and the size it was drawn with.
    let last = StoredValue::new_local(None::<(std::rc::Rc<study::Results>, Style, u32)>);

    // Redraw when the container changes size, and learn when it is on screen.
    Effect::new(move |_| {
        let Some(el) = canvas.get() else { return };
        super::observe_size(&el, css_px, Some(size_tick));
        super::observe_visibility(&el, visible);
    });

    Effect::new(move |_| {
        let tick = size_tick.get();
        let log_amplitude = log.get();
        let cursor_s = ctx.cursor.get();
        let Some(out) = ctx.out.get() else { return };
        let style = Style {
            scale: super::plot_scale(ctx.present.get()),
            log_amplitude,
            cursor_s,
            // Only the time plots follow the window (the others need not redraw).
            time_window: if timed { ctx.zoom.get() } else { None },
        };
        if !visible.get() {
            return;
        }
        // The same drawing as the one on the canvas: keep it.
        let unchanged = last.with_value(|l| {
            l.as_ref().is_some_and(|(r, st, t)| {
                *st == style && *t == tick && figure.same_drawing(r, &out.results)
            })
        });
        last.set_value(Some((out.results.clone(), style, tick)));
        if unchanged {
            return;
        }
        let Some(el) = canvas.get() else { return };
        let c: web_sys::HtmlCanvasElement = el;
        let Some(backend) = super::sized_backend(&c, 200, css_px.get_value()) else {
            return;
        };
        let root = backend.into_drawing_area();
        let res = figure.draw::<Canvas>(&root, &out.results, &style);
        match res {
            Ok(d) => {
                frame.set_value(d.time);
                shown.set(d.time.map(|f| f.t_s));
                plot_error.set(None);
            }
            Err(e) => plot_error.set(Some(e.to_string())),
        }
        record_s.set_value(figures::time_extent_s(&out.results));
        draws.update(|d| *d += 1);
    });

    let on_down = move |ev: leptos::ev::PointerEvent| {
        // A plot with a time axis, anywhere on its canvas: a drag from the tick labels
        // clamps to the axis's start.
        let (Some(c), Some(_)) = (canvas.get_untracked(), frame.get_value()) else {
            return;
        };
        let x = f64::from(ev.offset_x());
        if ev.button() != 0 {
            return;
        }
        let _ = c.set_pointer_capture(ev.pointer_id());
        ev.prevent_default();
        drag.set(Some(Drag {
            x0: x,
            x1: x,
            pan: ev.shift_key(),
        }));
    };
    let on_move = move |ev: leptos::ev::PointerEvent| {
        if drag.with_untracked(Option::is_some) {
            let x = f64::from(ev.offset_x());
            drag.update(|d| {
                if let Some(d) = d {
                    d.x1 = x;
                }
            });
        }
    };
    let on_up = move |_ev: leptos::ev::PointerEvent| {
        let Some(d) = drag.get_untracked() else {
            return;
        };
        drag.set(None);
        let (Some(c), Some(f)) = (canvas.get_untracked(), frame.get_value()) else {
            return;
        };
        let k = px_per_css(&c);
        let (a, b) = (d.x0 * k, d.x1 * k);
        if d.pan {
            if let Some(w) = ctx.zoom.get_untracked() {
                ctx.zoom
                    .set(Some(f.pan_drag(w, a, b, record_s.get_value())));
            }
        } else if let Some(w) = f.drag(a, b, MIN_DRAG_PX * k) {
            ctx.zoom.set(Some(w));
        }
    };
    let on_key = move |ev: leptos::ev::KeyboardEvent| {
        let Some(f) = frame.get_value() else { return };
        if let Some(w) = view::zoom::after_key(
            &ev.key(),
            ctx.zoom.get_untracked(),
            f.t_s,
            record_s.get_value(),
        ) {
            ev.prevent_default();
            ctx.zoom.set(w);
        }
    };
    // The zoom controls show while zoomed, on a plot that drew a time axis.
    let zoom_hidden = move || ctx.zoom.get().is_none() || shown.get().is_none();
    // The band a zoom drag selects [CSS px].
    let band = move || {
        drag.get()
            .filter(|d| !d.pan)
            .map(|d| (d.x0.min(d.x1), (d.x1 - d.x0).abs()))
    };
    let window_text = move || {
        shown
            .get()
            .and_then(|(a, b)| TimeWindow::new(a, b).ok())
            .map(|w| w.to_param())
            .unwrap_or_default()
    };

    let png = move |_| {
        if let Some(c) = canvas.get_untracked() {
            if let Ok(url) = c.to_data_url_with_type("image/png") {
                download_url(&format!("brakevib-{id}.png"), &url);
            }
        }
    };
    view! {
        <figure class="plot" data-testid=format!("plot-{id}") class:dim=move || super::tour::dimmed(ctx, figure) class:lit=move || super::tour::lit(ctx, figure)>
            <figcaption>
                <span>{title}</span>
                {(id == "spectrum").then(|| view! {
                    <label class="toggle"><input type="checkbox" data-testid="log-amplitude" prop:checked=move || log.get()
                        on:change=move |ev| log.set(event_target::<web_sys::HtmlInputElement>(&ev).checked())/>"log amplitude"</label>
                })}
                {timed.then(|| view! {
                    // This plot's own span (the window clipped to its record).
                    <span class="zoom-state" class:hidden=move || zoom_hidden()
                        data-testid=format!("zoom-state-{id}")>
                        {move || shown.get().map(|(a, b)| format!("t {a:.4}–{b:.4} s")).unwrap_or_default()}
                    </span>
                    // Pan by half a window: what Shift+drag does, for touch screens.
                    <button class="png" data-testid=format!("zoom-earlier-{id}") class:hidden=move || zoom_hidden()
                        aria-label="Earlier: pan the time window back by half its width"
                        prop:disabled=move || ctx.zoom.get().is_some_and(|w| w.start_s <= 0.0)
                        on:click=move |_| ctx.zoom.update(|z| *z = z.map(|w| w.pan(-0.5, record_s.get_value())))>"◀"</button>
                    <button class="png" data-testid=format!("zoom-later-{id}") class:hidden=move || zoom_hidden()
                        aria-label="Later: pan the time window on by half its width"
                        prop:disabled=move || {
                            shown.track();
                            ctx.zoom.get().is_some_and(|w| w.end_s >= record_s.get_value() * (1.0 - 1e-9))
                        }
                        on:click=move |_| ctx.zoom.update(|z| *z = z.map(|w| w.pan(0.5, record_s.get_value())))>"▶"</button>
                    <button class="png" data-testid=format!("zoom-reset-{id}") class:hidden=move || zoom_hidden()
                        on:click=move |_| ctx.zoom.set(None)>"Whole record"</button>
                })}
                <button class="png" data-testid=format!("png-{id}") on:click=png>"PNG"</button>
            </figcaption>
            <div class="plot-canvas">
                <canvas node_ref=canvas data-testid=format!("canvas-{id}") data-draws=move || draws.get().to_string()
                    data-time-s=window_text class:zoomable=timed tabindex=timed.then_some("0")
                    aria-keyshortcuts=timed.then_some("+ - ArrowLeft ArrowRight 0")
                    on:pointerdown=on_down on:pointermove=on_move on:pointerup=on_up
                    on:pointercancel=move |_| drag.set(None)
                    on:dblclick=move |_| if timed { ctx.zoom.set(None) }
                    on:keydown=on_key
                    role="img" aria-label=title aria-describedby=format!("alt-{id}")></canvas>
                <div class="zoom-band" class:hidden=move || band().is_none()
                    style:left=move || band().map(|b| format!("{}px", b.0)).unwrap_or_default()
                    style:width=move || band().map(|b| format!("{}px", b.1)).unwrap_or_default()></div>
            </div>
            {timed.then(|| view! {
                <p class="hint" class:hidden=move || shown.get().is_none()>"Drag across to zoom every time plot; Shift+drag or ◀ ▶ pans, double-click shows the whole record. Focused: + − ← → 0."</p>
            })}
            <div class="field-error">{move || plot_error.get().unwrap_or_default()}</div>
            <PlotText figure=figure/>
        </figure>
    }
}

/// The plot's text alternative: a one-line summary (also the canvas's description) and
/// its data as a table on request ([`Figure::summary`], [`Figure::table`]).
#[component]
pub(super) fn PlotText(figure: Figure) -> impl IntoView {
    let ctx = expect_context::<Ctx>();
    let line = move || {
        ctx.out
            .with(|o| o.as_ref().map(|o| figure.summary(&o.results)))
            .unwrap_or_default()
    };
    let table = move || {
        ctx.out
            .with(|o| o.as_ref().map(|o| figure.table(&o.results)))
    };
    alt_and_table(figure.id(), line, table)
}

/// A text alternative `line` and, on request, the data `table` (drawn only while open),
/// under the test ids `alt-ID`, `data-ID` and `table-ID`.
pub(super) fn alt_and_table<L, T>(id: &'static str, line: L, table: T) -> impl IntoView
where
    L: Fn() -> String + Send + Sync + 'static,
    T: Fn() -> Option<DataTable> + Send + Sync + 'static,
{
    let open = RwSignal::new(false);
    view! {
        <p class="alt" id=format!("alt-{id}") data-testid=format!("alt-{id}")>{line}</p>
        <details class="data" on:toggle=move |ev| open.set(event_target::<web_sys::HtmlDetailsElement>(&ev).open())>
            <summary data-testid=format!("data-{id}")>"Data as a table"</summary>
            {move || open.get().then(|| table().map(|t| view! {
                <table data-testid=format!("table-{id}")>
                    <thead><tr>{t.headers.iter().map(|h| view! { <th scope="col">{h.clone()}</th> }).collect_view()}</tr></thead>
                    <tbody>{t.rows.iter().map(|row| view! {
                        <tr>{row.iter().map(|c| view! { <td>{c.clone()}</td> }).collect_view()}</tr>
                    }).collect_view()}</tbody>
                </table>
            }))}
        </details>
    }
}
