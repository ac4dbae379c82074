//! The stability map: two selectable keys on the axes, a metric, the cells computed a
//! time slice at a time so that the page stays responsive (with a progress bar), and a
//! click that sets the two keys. From the keyboard: focus the map, move a cell with the
//! arrow keys (Shift: eight cells; Home, End), hear or read what it holds, and set it
//! with Enter or Space ([`MapView::move_cell`], [`MapView::cell_text`]).
//!
//! The cells come from [`study::map::map_point`] through [`numerics::grid::GridJob`]; the
//! picture from [`view::figures::stability_map_view`], which also says where the cells
//! lie so that a click can be read back ([`view::figures::MapFrame::value_at`]).

use std::cell::{Cell, RefCell};
use std::rc::Rc;
use std::time::Duration;

use leptos::prelude::*;
use plotters::prelude::IntoDrawingArea;

use super::{now_ms, workers, Ctx};
use numerics::grid::GridJob;
use study::map::{self as studymap, MapPoint, MapTask, MapView, Metric, Reading};
use study::scenario::Choice;
use view::figures::{self as plots, Figure, MapFrame, MAP_CELLS};
use view::kit::Style;
use view::page::MapChoice;

/// Longest slice of map work between two chances for the page to respond [ms].
const SLICE_MS: f64 = 12.0;

type CellFn = Box<dyn FnMut(usize, usize) -> MapPoint>;

struct Job {
    generation: u64,
    grid: GridJob<MapPoint, CellFn>,
    x: studymap::Axis,
    y: studymap::Axis,
    metric: Metric,
}

/// Runs cells of `job` for one slice, publishes what is done, and schedules the next
/// slice unless the grid is complete or a newer job has replaced this one.
fn pump(
    job: Rc<RefCell<Option<Job>>>,
    current: Rc<Cell<u64>>,
    out: RwSignal<Option<Rc<MapView>>, LocalStorage>,
    progress: RwSignal<(usize, usize)>,
) {
    let t0 = now_ms();
    let done = {
        let mut slot = job.borrow_mut();
        let Some(j) = slot.as_mut() else { return };
        if j.generation != current.get() {
            return;
        }
        while !j.grid.is_done() && now_ms() - t0 < SLICE_MS {
            j.grid.step(1);
        }
        progress.set((j.grid.done(), j.grid.total()));
        out.set(Some(Rc::new(MapView {
            x: j.x.clone(),
            y: j.y.clone(),
            metric: j.metric,
            points: j.grid.results().to_vec(),
        })));
        j.grid.is_done()
    };
    if !done {
        set_timeout(
            move || pump(job, current, out, progress),
            Duration::from_millis(0),
        );
    }
}

/// One map as a panel asked for it.
#[derive(Clone)]
struct Map {
    s: study::scenario::Scenario,
    x: studymap::Axis,
    y: studymap::Axis,
    reading: Reading,
    generation: u64,
}

impl Map {
    /// The map's first cells from their values (NaN: no value).
    fn view(&self, prefix: &[f64]) -> MapView {
        let nx = self.x.values.len().max(1);
        MapView {
            x: self.x.clone(),
            y: self.y.clone(),
            metric: self.reading.metric(),
            points: prefix
                .iter()
                .enumerate()
                .map(|(i, &v)| MapPoint {
                    x: self.x.values[i % nx],
                    y: self.y.values[i / nx],
                    value: (!v.is_nan()).then_some(v),
                })
                .collect(),
        }
    }
}

fn publish(
    (shown, cells): (Rc<MapView>, (usize, usize)),
    out: RwSignal<Option<Rc<MapView>>, LocalStorage>,
    progress: RwSignal<(usize, usize)>,
) {
    progress.try_set(cells);
    out.try_set(Some(shown));
}

/// Computes `map` on the page, a slice at a time (where the workers cannot start).
fn on_page(
    map: &Map,
    job: Rc<RefCell<Option<Job>>>,
    current: Rc<Cell<u64>>,
    out: RwSignal<Option<Rc<MapView>>, LocalStorage>,
    progress: RwSignal<(usize, usize)>,
) {
    let (s, cx, cy, reading) = (map.s.clone(), map.x.clone(), map.y.clone(), map.reading);
    let cell: CellFn = Box::new(move |i, j| studymap::map_point(&s, &cx, &cy, i, j, reading));
    *job.borrow_mut() = Some(Job {
        generation: map.generation,
        grid: GridJob::new(map.x.values.len(), map.y.values.len(), cell),
        x: map.x.clone(),
        y: map.y.clone(),
        metric: map.reading.metric(),
    });
    pump(job, current, out, progress);
}

#[component]
pub(super) fn MapPanel() -> impl IntoView {
    let ctx = expect_context::<Ctx>();
    let canvas = NodeRef::<leptos::html::Canvas>::new();
    let view = RwSignal::new_local(None::<Rc<MapView>>);
    let progress = RwSignal::new((0usize, 0usize));
    let map_error = RwSignal::new(None::<String>);
    let frame = StoredValue::new(None::<MapFrame>);
    // The keyboard's cell (ix, iy), while the map has the focus.
    let focus = RwSignal::new(None::<(usize, usize)>);
    let draws = RwSignal::new(0u32);
    let size_tick = RwSignal::new(0u32);
    let job: Rc<RefCell<Option<Job>>> = Rc::new(RefCell::new(None));
    let current = Rc::new(Cell::new(0u64));
    // The workers' generation of this panel's map, and where its cells are computed.
    let worker_job = StoredValue::new(None::<u64>);
    let place = RwSignal::new("workers");

    // A new map whenever the scenario, the axes or the metric change: on the workers,
    // or on the page a slice at a time where they cannot start.
    {
        let (job, current) = (job.clone(), current.clone());
        Effect::new(move |_| {
            let s = ctx.scenario.get();
            let choice = ctx.map.get();
            let (x, y) = match choice.axes(&s, MAP_CELLS) {
                Ok(a) => a,
                Err(e) => {
                    map_error.set(Some(e));
                    return;
                }
            };
            map_error.set(None);
            let reading = match choice.metric {
                Metric::Growth => Reading::QuickGrowth,
                m => Reading::Full(m),
            };
            let generation = current.get() + 1;
            current.set(generation);
            *job.borrow_mut() = None;
            let map = Map {
                s,
                x,
                y,
                reading,
                generation,
            };
            let task = MapTask::new(&map.s, &map.x, &map.y, reading);
            let listener = {
                let (job, current, map) = (job.clone(), current.clone(), map.clone());
                let latest = Rc::new(RefCell::new(None::<(Rc<MapView>, (usize, usize))>));
                Rc::new(move |u: workers::Update<'_>| {
                    if current.get() != map.generation {
                        return;
                    }
                    match u {
                        workers::Update::Cells {
                            prefix,
                            done,
                            total,
                        } => {
                            let shown = (Rc::new(map.view(prefix)), (done, total));
                            // The last chunk at once; others at most once a frame.
                            if done == total {
                                latest.borrow_mut().take();
                                publish(shown, view, progress);
                            } else if latest.borrow_mut().replace(shown).is_none() {
                                let (latest, current) = (latest.clone(), current.clone());
                                let generation = map.generation;
                                request_animation_frame(move || {
                                    let shown = latest.borrow_mut().take();
                                    if let (Some(shown), true) =
                                        (shown, current.get() == generation)
                                    {
                                        publish(shown, view, progress);
                                    }
                                });
                            }
                        }
                        workers::Update::Failed(reason) => {
                            web_sys::console::warn_1(
                                &format!("brakevib: the map runs on the page: {reason}").into(),
                            );
                            on_page(&map, job.clone(), current.clone(), view, progress);
                            place.try_set("page");
                        }
                    }
                })
            };
            match workers::submit(&task, listener) {
                Some(g) => {
                    worker_job.set_value(Some(g));
                    place.set("workers");
                    // The bar runs from the start; the old picture stays until the
                    // first chunk (a blank map at every slider move would flicker).
                    progress.set((0, task.total()));
                }
                None => {
                    on_page(&map, job.clone(), current.clone(), view, progress);
                    place.set("page");
                }
            }
        });
    }
    on_cleanup(move || {
        if let Some(Some(g)) = worker_job.try_get_value() {
            workers::cancel(g);
        }
    });

    // Redraw when the container changes size.
    Effect::new(move |_| {
        let Some(el) = canvas.get() else { return };
        let cb = wasm_bindgen::closure::Closure::<dyn FnMut(js_sys::Array)>::new(
            move |_entries: js_sys::Array| {
                size_tick.update(|t| *t = t.wrapping_add(1));
            },
        );
        if let Ok(obs) =
            web_sys::ResizeObserver::new(wasm_bindgen::JsCast::unchecked_ref(cb.as_ref()))
        {
            obs.observe(&el);
        }
        cb.forget();
    });

    Effect::new(move |_| {
        size_tick.track();
        let Some(v) = view.get() else { return };
        let Some(c) = canvas.get() else { return };
        let s = ctx.scenario.get_untracked();
        let here = ctx.out.with_untracked(|o| {
            studymap::position(&s, o.as_ref().map(|o| o.results.as_ref()), &v.x, &v.y)
        });
        let Some(backend) = super::sized_backend(&c, 200, None) else {
            return;
        };
        let root = backend.into_drawing_area();
        let style = Style {
            scale: super::plot_scale(ctx.present.get()),
            log_amplitude: false,
            cursor_s: None,
            time_window: None,
        };
        let cell = focus.get();
        match plots::stability_map_view(
            &root,
            &v,
            here,
            cell,
            &plots::map_caption(&s, v.metric),
            &style,
        ) {
            Ok(f) => {
                frame.set_value(Some(f));
                map_error.set(None);
            }
            Err(e) => map_error.set(Some(e.to_string())),
        }
        draws.update(|d| *d += 1);
    });

    let on_click = move |ev: leptos::ev::MouseEvent| {
        let (Some(f), Some(v)) = (frame.get_value(), view.get_untracked()) else {
            return;
        };
        let dpr = web_sys::window()
            .map_or(1.0, |w| w.device_pixel_ratio())
            .max(1.0);
        let (px, py) = (
            f64::from(ev.offset_x()) * dpr,
            f64::from(ev.offset_y()) * dpr,
        );
        let Some((vx, vy)) = f.value_at(px, py) else {
            return;
        };
        // Four significant digits: a click is not more precise than that.
        let round = |v: f64| format!("{v:.3e}").parse().unwrap_or(v);
        let base = ctx.scenario.get_untracked();
        match studymap::point_scenario(&base, &v.x, round(vx), &v.y, round(vy)) {
            Ok(s) => {
                if focus.get_untracked().is_some() {
                    focus.set(Some(v.nearest_cell(Some((vx, vy)))));
                }
                ctx.scenario.set(s);
            }
            Err(e) => map_error.set(Some(format!("Not set: {e}"))),
        }
    };
    let on_focus = move |_| {
        if focus.get_untracked().is_some() {
            return;
        }
        let Some(v) = view.get_untracked() else {
            return;
        };
        let s = ctx.scenario.get_untracked();
        let here = ctx.out.with_untracked(|o| {
            studymap::position(&s, o.as_ref().map(|o| o.results.as_ref()), &v.x, &v.y)
        });
        focus.set(Some(v.nearest_cell(here)));
    };
    let on_key = move |ev: leptos::ev::KeyboardEvent| {
        let (Some(v), Some(cell)) = (view.get_untracked(), focus.get_untracked()) else {
            return;
        };
        let key = ev.key();
        if key == "Enter" || key == " " {
            ev.prevent_default();
            let (Some(&xv), Some(&yv)) = (v.x.values.get(cell.0), v.y.values.get(cell.1)) else {
                return;
            };
            match studymap::point_scenario(&ctx.scenario.get_untracked(), &v.x, xv, &v.y, yv) {
                Ok(s) => ctx.scenario.set(s),
                Err(e) => map_error.set(Some(format!("Not set: {e}"))),
            }
        } else if let Some(next) = v.move_cell(cell, &key, ev.shift_key()) {
            ev.prevent_default();
            focus.set(Some(next));
        }
    };
    let cell_text = move || {
        let cell = focus.get()?;
        view.with(|v| v.as_ref().map(|v| v.cell_text(cell)))
    };

    let set_axis = move |which: usize, key: String| {
        ctx.map.update(|m| {
            let k = studymap::numeric_keys()
                .find(|k| k.key == key)
                .map(|k| k.key);
            if which == 0 {
                m.x = k;
            } else {
                m.y = k;
            }
        });
    };
    let axis_select = move |which: usize| {
        let selected = move || ctx.map.get().keys(&ctx.scenario.get())[which];
        view! {
            <select data-testid=if which == 0 { "map-x" } else { "map-y" }
                aria-label=if which == 0 { "Key across" } else { "Key up" }
                on:change=move |ev| set_axis(which, event_target_value(&ev))
                prop:value=selected>
                {studymap::numeric_keys().map(|k| view! {
                    <option value=k.key selected=move || selected() == k.key>{format!("{} ({})", k.label, k.key)}</option>
                }).collect_view()}
            </select>
        }
    };
    let running = move || {
        let (d, t) = progress.get();
        t > 0 && d < t
    };

    view! {
        <figure class="plot map" data-testid="plot-stability-map" class:dim=move || super::tour::dimmed(ctx, Figure::StabilityMap) class:lit=move || super::tour::lit(ctx, Figure::StabilityMap)>
            <figcaption>
                <span>"Stability map"</span>
                <button class="png" data-testid="map-reset"
                    on:click=move |_| ctx.map.set(MapChoice { metric: ctx.map.get_untracked().metric, ..MapChoice::default() })>"Default axes"</button>
            </figcaption>
            <div class="map-controls">
                <label>"across "{axis_select(0)}</label>
                <label>"up "{axis_select(1)}</label>
                <label>"reading "
                    <select data-testid="map-metric" prop:value=move || ctx.map.get().metric.name()
                        on:change=move |ev| {
                            let v = event_target_value(&ev);
                            if let Some(m) = Metric::from_name(&v) {
                                ctx.map.update(|c| c.metric = m);
                            }
                        }>
                        {Metric::ALL.iter().map(|m| view! {
                            <option value=m.name() selected=move || ctx.map.get().metric == *m>{match m {
                                Metric::Growth => "growth rate σ (instant, linear)",
                                Metric::Amplitude => "vibration amplitude (full runs)",
                                Metric::Stick => "share in stick (full runs)",
                            }}</option>
                        }).collect_view()}
                    </select>
                </label>
            </div>
            <div class="map-progress" class:hidden=move || !running()>
                <progress data-testid="map-progress" max=move || progress.get().1.to_string() value=move || progress.get().0.to_string()></progress>
                <span>{move || { let (d, t) = progress.get(); format!("{d} of {t} runs") }}</span>
            </div>
            <canvas node_ref=canvas data-testid="canvas-stability-map" data-draws=move || draws.get().to_string()
                data-cells=move || progress.get().0.to_string()
                data-computed-on=move || place.get()
                data-focus=move || focus.get().map(|(i, j)| format!("{i},{j}")).unwrap_or_default()
                tabindex="0" aria-keyshortcuts="ArrowLeft ArrowRight ArrowUp ArrowDown Enter"
                on:focus=on_focus on:blur=move |_| focus.set(None) on:keydown=on_key
                role="img" aria-label="Stability map; click, or focus it and use the arrow keys and Enter, to set the two keys"
                aria-describedby="map-cell alt-stability-map" on:click=on_click></canvas>
            <p class="map-cell" id="map-cell" data-testid="map-cell" aria-live="polite" class:hidden=move || focus.get().is_none()>
                {move || cell_text().unwrap_or_default()}
            </p>
            <p class="hint">"Click the map to set the two keys to the point under the pointer; or focus it (Tab), move a cell with the arrow keys (Shift: eight) and set it with Enter."</p>
            <div class="field-error">{move || map_error.get().unwrap_or_default()}</div>
            {super::plots::alt_and_table(
                Figure::StabilityMap.id(),
                move || view.with(|v| v.as_ref().map(|v| plots::map_words(v, &ctx.scenario.read()))).unwrap_or_default(),
                move || view.with(|v| v.as_ref().map(|v| plots::map_table(v))),
            )}
        </figure>
    }
}
