//! The moving picture: a schematic of the brake drawn at one instant of the run
//! ([`Figure::Schematic`] / [`Figure::CouplingSchematic`]), with play,
//! pause, a time scrubber and a slow-motion factor. The instant is also the cursor of
//! every time plot (`Ctx::cursor`), updated a few times a second while playing so that
//! the plots are not redrawn on every frame.

use std::cell::Cell;
use std::rc::Rc;

use leptos::prelude::*;
use plotters::prelude::IntoDrawingArea;

use super::canvas::Canvas;
use super::{now_ms, Ctx};
use view::figures::Figure;
use view::kit::Style;
use view::motion::SLOW;

/// How often the time plots follow the picture while it plays [ms].
const CURSOR_EVERY_MS: f64 = 150.0;

/// How long one simulated second takes to watch at `factor`, in words.
fn watch_time(factor: f64) -> String {
    let s = 1.0 / factor;
    if s < 120.0 {
        format!("1 s of motion takes {s:.0} s to watch")
    } else if s < 7200.0 {
        format!("1 s of motion takes {:.0} min to watch", s / 60.0)
    } else {
        format!("1 s of motion takes {:.1} h to watch", s / 3600.0)
    }
}

#[derive(Clone, Copy)]
struct Anim {
    t: RwSignal<f64>,
    playing: RwSignal<bool>,
    slow: RwSignal<f64>,
    end: RwSignal<f64>,
    cursor: RwSignal<Option<f64>>,
}

fn tick(a: Anim, last: Rc<Cell<f64>>, last_cursor: Rc<Cell<f64>>) {
    request_animation_frame(move || {
        if !a.playing.get_untracked() {
            a.cursor.set(Some(a.t.get_untracked()));
            return;
        }
        let now = now_ms();
        let dt = (now - last.get()).clamp(0.0, 100.0) / 1000.0;
        last.set(now);
        let end = a.end.get_untracked().max(1e-9);
        let mut t = a.t.get_untracked() + dt * a.slow.get_untracked();
        if t > end {
            t = 0.0;
        }
        a.t.set(t);
        if now - last_cursor.get() >= CURSOR_EVERY_MS {
            last_cursor.set(now);
            a.cursor.set(Some(t));
        }
        tick(a, last, last_cursor);
    });
}

#[component]
pub(super) fn Animation(figure: Figure) -> impl IntoView {
    let (id, title) = (figure.id(), figure.title());
    let ctx = expect_context::<Ctx>();
    let canvas = NodeRef::<leptos::html::Canvas>::new();
    let a = Anim {
        t: RwSignal::new(ctx.cursor.get_untracked().unwrap_or(0.0)),
        playing: RwSignal::new(false),
        slow: RwSignal::new(1e-3),
        end: RwSignal::new(1.0),
        cursor: ctx.cursor,
    };
    let chosen = StoredValue::new(false);
    let draws = RwSignal::new(0u32);
    let plot_error = RwSignal::new(None::<String>);

    // The record's length: the block's record, or the mode-coupling run.
    Effect::new(move |_| {
        let end = ctx.out.with(|o| {
            o.as_ref().map(|o| {
                let r = &o.results;
                let t = if figure == Figure::CouplingSchematic {
                    r.mode_coupling
                        .as_ref()
                        .and_then(|m| m.response.as_ref())
                        .and_then(|x| x.col(physics::contact::CoupledColumn::Time).last().copied())
                } else {
                    r.series
                        .col(physics::contact::BlockColumn::Time)
                        .last()
                        .copied()
                };
                t.unwrap_or(1.0)
            })
        });
        // Until the user picks a speed, one period of the run's dominant vibration
        // lasts about 5 s on screen.
        if !chosen.get_value() {
            if let Some(f) = ctx
                .out
                .with(|o| o.as_ref().map(|o| view::motion::dominant_hz(&o.results)))
            {
                a.slow.set(view::motion::slow_motion_for(f));
            }
        }
        if let Some(e) = end {
            a.end.set(e);
            if a.t.get_untracked() > e {
                a.t.set(0.0);
            }
        }
    });
    // A cursor set elsewhere (another picture, a link) moves this one too.
    Effect::new(move |_| {
        if let Some(t) = ctx.cursor.get() {
            if !a.playing.get_untracked() {
                a.t.set(t);
            }
        }
    });

    // Drawn only while on screen (it comes up to date when scrolled into view).
    let visible = RwSignal::new(false);
    let css_px = StoredValue::new(None::<(f64, f64)>);
    let size_tick = RwSignal::new(0u32);
    Effect::new(move |_| {
        if let Some(el) = canvas.get() {
            super::observe_size(&el, css_px, Some(size_tick));
            super::observe_visibility(&el, visible);
        }
    });
    Effect::new(move |_| {
        let t = a.t.get();
        size_tick.track();
        let Some(out) = ctx.out.get() else { return };
        if !visible.get() {
            return;
        }
        let Some(c) = canvas.get() else { return };
        let Some(backend) = super::sized_backend(&c, 160, css_px.get_value()) else {
            return;
        };
        let root = backend.into_drawing_area();
        let style = Style {
            scale: super::plot_scale(ctx.present.get()),
            log_amplitude: false,
            cursor_s: Some(t),
            time_window: None,
        };
        let res = figure
            .draw::<Canvas>(&root, &out.results, &style)
            .map(|_| ());
        plot_error.set(res.err().map(|e| e.to_string()));
        draws.update(|d| *d += 1);
    });

    let play = move |_| {
        let now_playing = !a.playing.get_untracked();
        a.playing.set(now_playing);
        if now_playing {
            tick(a, Rc::new(Cell::new(now_ms())), Rc::new(Cell::new(0.0)));
        }
    };
    view! {
        <figure class="plot animation" data-testid=format!("plot-{id}") class:dim=move || super::tour::dimmed(ctx, figure) class:lit=move || super::tour::lit(ctx, figure)>
            <figcaption>
                <span>{title}</span>
                <button data-testid=format!("play-{id}") aria-pressed=move || a.playing.get().to_string() on:click=play>
                    {move || if a.playing.get() { "Pause" } else { "Play" }}
                </button>
            </figcaption>
            <canvas node_ref=canvas data-testid=format!("canvas-{id}") data-draws=move || draws.get().to_string()
                role="img" aria-label=move || format!("{title} at t = {:.4} s", a.t.get())></canvas>
            <div class="anim-controls">
                <label>"t "
                    <input type="range" data-testid=format!("scrub-{id}") min="0" step="any"
                        aria-label="Time in the record [s]"
                        prop:max=move || a.end.get().to_string()
                        prop:value=move || a.t.get().to_string()
                        on:input=move |ev| {
                            if let Ok(v) = event_target_value(&ev).parse::<f64>() {
                                a.t.set(v);
                                ctx.cursor.set(Some(v));
                            }
                        }/>
                    <span class="mono">{move || format!("{:.4} s of {:.3} s", a.t.get(), a.end.get())}</span>
                </label>
                <label>"slow motion "
                    <select data-testid=format!("slow-{id}") on:change=move |ev| {
                        if let Ok(v) = event_target_value(&ev).parse::<f64>() { chosen.set_value(true); a.slow.set(v); }
                    }>
                        {SLOW.iter().map(|&(f, name)| view! {
                            <option value=f.to_string() selected=move || a.slow.get() == f>{format!("×{name}")}</option>
                        }).collect_view()}
                    </select>
                </label>
                <span class="hint">{move || watch_time(a.slow.get())}</span>
                <button data-testid=format!("cursor-off-{id}") on:click=move |_| { a.playing.set(false); ctx.cursor.set(None); }>"Hide cursor"</button>
            </div>
            <div class="field-error">{move || plot_error.get().unwrap_or_default()}</div>
            <super::plots::PlotText figure=figure/>
        </figure>
    }
}
