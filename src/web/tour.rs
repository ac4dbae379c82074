//! The guided tour's panel: the step's title, text and question (from
//! [`view::tour`]), Back / Next (also the arrow keys), a link to the step, and a way
//! out that keeps the current state.

use leptos::prelude::*;
use view::figures::Figure;
use wasm_bindgen::JsCast;

use super::Ctx;
use study::scenario::PRESETS;
use view::tour::{self, TOUR};

/// Opens step `n` (1-based): its scenario, preset and view.
pub(super) fn go(ctx: Ctx, n: usize) {
    let Some(step) = tour::step(n) else { return };
    let Ok(s) = step.scenario() else { return };
    if let Some(p) = PRESETS.iter().find(|p| p.name == step.preset) {
        ctx.preset.set(p.name);
    }
    ctx.view.set(step.view);
    ctx.zoom.set(step.zoom());
    ctx.tour.set(Some(n));
    ctx.scenario.set(s);
}

/// Scrolls the page so that `figure`'s panel is on screen, below the tour's panel.
fn scroll_to(figure: Figure) {
    let Some(doc) = web_sys::window().and_then(|w| w.document()) else {
        return;
    };
    let sel = format!("[data-testid='plot-{}']", figure.id());
    if let Ok(Some(el)) = doc.query_selector(&sel) {
        let opts = web_sys::ScrollIntoViewOptions::new();
        opts.set_block(web_sys::ScrollLogicalPosition::Center);
        el.scroll_into_view_with_scroll_into_view_options(&opts);
    }
}

/// Whether `figure` is dimmed by the open tour step (not one of its figures).
pub(super) fn dimmed(ctx: Ctx, figure: Figure) -> bool {
    ctx.tour
        .get()
        .and_then(tour::step)
        .is_some_and(|s| !s.highlights(figure))
}

/// Whether `figure` is one the open tour step names (and so is outlined).
pub(super) fn lit(ctx: Ctx, figure: Figure) -> bool {
    ctx.tour
        .get()
        .and_then(tour::step)
        .is_some_and(|s| !s.figures.is_empty() && s.figures.contains(&figure))
}

#[component]
pub(super) fn TourPanel() -> impl IntoView {
    let ctx = expect_context::<Ctx>();
    // Arrow keys page through the tour, unless a control has the focus (a focused time
    // plot pans with them, the map moves its cell).
    let handler = wasm_bindgen::closure::Closure::<dyn FnMut(web_sys::KeyboardEvent)>::new(
        move |ev: web_sys::KeyboardEvent| {
            let Some(n) = ctx.tour.get_untracked() else {
                return;
            };
            let in_control = ev
                .target()
                .and_then(|t| t.dyn_into::<web_sys::Element>().ok())
                .is_some_and(|e| {
                    matches!(
                        e.tag_name().as_str(),
                        "INPUT" | "SELECT" | "TEXTAREA" | "CANVAS"
                    )
                });
            if in_control {
                return;
            }
            match ev.key().as_str() {
                "ArrowRight" if n < TOUR.len() => go(ctx, n + 1),
                "ArrowLeft" if n > 1 => go(ctx, n - 1),
                _ => {}
            }
        },
    );
    if let Some(w) = web_sys::window() {
        let _ = w.add_event_listener_with_callback("keydown", handler.as_ref().unchecked_ref());
    }
    handler.forget();

    // Each step brings its first lit plot into view (after the view has rendered it).
    Effect::new(move |_| {
        let Some(first) = ctx
            .tour
            .get()
            .and_then(tour::step)
            .and_then(|st| st.figures.first().copied())
        else {
            return;
        };
        let scroll = wasm_bindgen::closure::Closure::once_into_js(move || scroll_to(first));
        if let Some(w) = web_sys::window() {
            let _ =
                w.set_timeout_with_callback_and_timeout_and_arguments_0(scroll.unchecked_ref(), 80);
        }
    });

    let step = move || ctx.tour.get().and_then(tour::step);
    let n = move || ctx.tour.get().unwrap_or(1);
    let at_start = move || n() <= 1;
    let at_end = move || n() >= TOUR.len();
    view! {
        <section class="tour" data-testid="tour" aria-label="Guided tour" aria-live="polite"
            class:hidden=move || step().is_none()>
            {move || step().map(|st| view! {
                <div class="tour-head">
                    <span class="tour-count" data-testid="tour-step">{format!("Step {} of {}", n(), TOUR.len())}</span>
                    <h2 data-testid="tour-title">{st.title}</h2>
                </div>
                <p>{st.text}</p>
                <details class="tour-question">
                    <summary data-testid="tour-question">{st.question}</summary>
                    <p data-testid="tour-answer">{st.answer}</p>
                </details>
            })}
            <div class="tour-nav">
                <button data-testid="tour-back" disabled=at_start on:click=move |_| go(ctx, n() - 1)>"← Back"</button>
                <button data-testid="tour-next" disabled=at_end on:click=move |_| go(ctx, n() + 1)>"Next →"</button>
                <a data-testid="tour-link" href=move || format!("?tour={}", n())>"Link to this step"</a>
                <button data-testid="tour-close" on:click=move |_| ctx.tour.set(None)>"Leave the tour (keep this state)"</button>
            </div>
        </section>
    }
}
