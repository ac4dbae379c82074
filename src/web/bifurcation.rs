//! The steady-state diagram: a key and its range, the continuation computed a slice at
//! a time with a progress bar ([`study::cycles::Job`]), the picture from
//! [`view::figures::diagram_view`] with the braking run's envelope over it, optional
//! brute-force sweeps, and a click on a branch point that loads that orbit: the key set
//! to the point, the belt at constant speed, the block started on the orbit.

use std::cell::{Cell, RefCell};
use std::rc::Rc;
use std::time::Duration;

use leptos::prelude::*;
use plotters::prelude::IntoDrawingArea;

use super::diagram_worker::{self, Heard};
use super::{now_ms, Ctx};
use study::cycles::{Continuation, DiagramTask, Job, Request};
use study::scenario::{KeySpec, WheelMode};
use view::figures::{self as plots, DiagramFrame, Figure, Measure};
use view::kit::Style;

/// Longest slice of work between two chances for the page to respond [ms].
const SLICE_MS: f64 = 12.0;
/// Branch points aimed at.
const POINTS: usize = 100;
/// Quiet time after the last change before a new job starts [ms].
const START_DELAY_MS: u64 = 150;
/// Runs of each sweep, when asked for.
const SWEEP_RUNS: usize = 24;

struct Running {
    generation: u64,
    job: Job,
    /// When the diagram last showed the job's progress [ms].
    shown_ms: f64,
}

/// Shortest time between two redraws of a diagram still being computed [ms].
const REDRAW_MS: f64 = 250.0;

/// Runs `slot`'s job for one slice, and schedules the next slice unless it is done or a
/// newer job replaced it. What it found is published at most every [`REDRAW_MS`] (and
/// at the end) in a task of its own, so that a slice and the redraw it causes never add
/// up to one long task.
fn pump(
    slot: Rc<RefCell<Option<Running>>>,
    current: Rc<Cell<u64>>,
    out: RwSignal<Option<Rc<Continuation>>, LocalStorage>,
    progress: RwSignal<f64>,
    error: RwSignal<Option<String>>,
) {
    let t0 = now_ms();
    let (more, publish) = {
        let mut guard = slot.borrow_mut();
        let Some(r) = guard.as_mut() else { return };
        if r.generation != current.get() {
            return;
        }
        let mut more = true;
        while more && now_ms() - t0 < SLICE_MS {
            match r.job.step() {
                Ok(m) => more = m,
                Err(e) => {
                    error.set(Some(e.to_string()));
                    more = false;
                }
            }
        }
        if more {
            progress.set(r.job.progress());
        }
        let due = !more || now_ms() - r.shown_ms >= REDRAW_MS;
        if due {
            r.shown_ms = now_ms();
        }
        (more, due.then(|| Rc::new(r.job.snapshot())))
    };
    if let Some(snapshot) = publish {
        let generation = current.get();
        let current = current.clone();
        set_timeout(
            move || {
                if current.get() == generation {
                    out.set(Some(snapshot));
                    if !more {
                        // Done only once the last result is shown.
                        progress.set(1.0);
                    }
                }
            },
            Duration::from_millis(0),
        );
    }
    if more {
        set_timeout(
            move || pump(slot, current, out, progress, error),
            Duration::from_millis(0),
        );
    }
}

/// Computes the diagram of `req` around `s` on the page, a slice at a time (where the
/// worker cannot).
#[allow(clippy::too_many_arguments)]
fn on_page(
    s: &study::scenario::Scenario,
    req: Request,
    generation: u64,
    slot: Rc<RefCell<Option<Running>>>,
    current: Rc<Cell<u64>>,
    out: RwSignal<Option<Rc<Continuation>>, LocalStorage>,
    progress: RwSignal<f64>,
    error: RwSignal<Option<String>>,
) {
    match Job::new(s, req) {
        Ok(job) => {
            *slot.borrow_mut() = Some(Running {
                generation,
                job,
                shown_ms: f64::NEG_INFINITY,
            });
            pump(slot, current, out, progress, error);
        }
        Err(e) => {
            error.try_set(Some(e.to_string()));
        }
    }
}

#[component]
pub(super) fn DiagramPanel() -> impl IntoView {
    let ctx = expect_context::<Ctx>();
    let canvas = NodeRef::<leptos::html::Canvas>::new();
    let key = RwSignal::new("initial_speed_kmh".to_owned());
    let from = RwSignal::new(String::new());
    let to = RwSignal::new(String::new());
    let measure = RwSignal::new(Measure::Velocity);
    let sweeps = RwSignal::new(false);
    let result = RwSignal::new_local(None::<Rc<Continuation>>);
    let progress = RwSignal::new(0.0f64);
    let error = RwSignal::new(None::<String>);
    let frame = StoredValue::new(DiagramFrame::default());
    let draws = RwSignal::new(0u32);
    // A stable stick–slip point's CSS pixel, for a test's click ("x,y"; empty: none).
    let pick = RwSignal::new(String::new());
    let slot: Rc<RefCell<Option<Running>>> = Rc::new(RefCell::new(None));
    let current = Rc::new(Cell::new(0u64));
    // The worker's generation of this panel's diagram, and where it is computed.
    let worker_job = StoredValue::new(None::<u64>);
    let place = RwSignal::new("workers");

    // A new job whenever the scenario, the key, its range or the sweeps change.
    {
        let (slot, current) = (slot.clone(), current.clone());
        Effect::new(move |_| {
            let s = ctx.scenario.get();
            let k = key.get();
            let (f, t, sw) = (from.get(), to.get(), sweeps.get());
            let Ok(spec) = KeySpec::find(&k) else {
                error.set(Some(format!("unknown key {k}")));
                return;
            };
            let mut req = Request::default_for(&s, spec, POINTS);
            let parse = |text: &str, default: f64| {
                let text = text.trim();
                if text.is_empty() {
                    Ok(default)
                } else {
                    text.parse::<f64>()
                        .map_err(|_| format!("`{text}` is not a number"))
                }
            };
            match (parse(&f, req.from), parse(&t, req.to)) {
                (Ok(a), Ok(b)) if a != b => {
                    req.from = a;
                    req.to = b;
                }
                (Err(e), _) | (_, Err(e)) => {
                    error.set(Some(e));
                    return;
                }
                _ => {
                    error.set(Some("the range is empty".into()));
                    return;
                }
            }
            req.sweep_runs = if sw { SWEEP_RUNS } else { 0 };
            let generation = current.get() + 1;
            current.set(generation);
            *slot.borrow_mut() = None;
            error.set(None);
            progress.set(0.0);
            // After a pause: a drag restarts the job at every move.
            let (slot, current) = (slot.clone(), current.clone());
            set_timeout(
                move || {
                    // A newer job, or the panel gone in the pause.
                    if current.get() != generation || place.try_get_untracked().is_none() {
                        return;
                    }
                    let listener = {
                        let (slot, current, s) = (slot.clone(), current.clone(), s.clone());
                        Rc::new(move |heard: diagram_worker::Heard| {
                            if current.get() != generation {
                                return;
                            }
                            match heard {
                                Heard::Progress(p) => {
                                    progress.try_set(p);
                                }
                                Heard::Snapshot(c, p, done) => {
                                    result.try_set(Some(Rc::new(c)));
                                    progress.try_set(if done { 1.0 } else { p });
                                }
                                Heard::Error(e) => {
                                    // As on the page: the error, and the job ends.
                                    error.try_set(Some(e));
                                    progress.try_set(1.0);
                                }
                                Heard::OnPage(reason) => {
                                    web_sys::console::warn_1(
                                        &format!(
                                            "brakevib: the diagram runs on the page: {reason}"
                                        )
                                        .into(),
                                    );
                                    place.try_set("page");
                                    on_page(
                                        &s,
                                        req,
                                        generation,
                                        slot.clone(),
                                        current.clone(),
                                        result,
                                        progress,
                                        error,
                                    );
                                }
                            }
                        })
                    };
                    match diagram_worker::submit(DiagramTask::new(&s, &req), listener) {
                        Some(g) => {
                            worker_job.set_value(Some(g));
                            place.set("workers");
                        }
                        None => {
                            place.set("page");
                            on_page(&s, req, generation, slot, current, result, progress, error);
                        }
                    }
                },
                Duration::from_millis(START_DELAY_MS),
            );
        });
    }
    on_cleanup(move || {
        if let Some(Some(g)) = worker_job.try_get_value() {
            diagram_worker::cancel(g);
        }
    });

    Effect::new(move |_| {
        let Some(c) = result.get() else { return };
        let Some(el) = canvas.get() else { return };
        let m = measure.get();
        // The run's envelope as it stands when the diagram is drawn: a new run restarts
        // the job, whose result redraws this, so a slider move need not redraw it too.
        let envelope = if c.frozen && c.key == "initial_speed_kmh" {
            ctx.out
                .with_untracked(|o| o.as_ref().map(|o| plots::braking_envelope(&o.results, m)))
                .unwrap_or_default()
        } else {
            Vec::new()
        };
        let Some(backend) = super::sized_backend(&el, 260, None) else {
            return;
        };
        let root = backend.into_drawing_area();
        let style = Style {
            scale: super::plot_scale(ctx.present.get()),
            log_amplitude: false,
            cursor_s: None,
            time_window: None,
        };
        let caption = if c.frozen {
            "Steady states, the wheel frozen at each speed; the stop's envelope over them"
        } else {
            "Steady states of the block on the belt"
        };
        match plots::diagram_view(&root, &c, &envelope, m, caption, &style) {
            Ok(f) => {
                let dpr = web_sys::window()
                    .map_or(1.0, |w| w.device_pixel_ratio())
                    .max(1.0);
                let at = c
                    .branch
                    .iter()
                    .position(|p| p.has_stick && p.stable)
                    .and_then(|i| f.points.get(i + (c.branch.len() - i) / 2))
                    .map(|p| format!("{:.1},{:.1}", p.0 / dpr, p.1 / dpr))
                    .unwrap_or_default();
                pick.set(at);
                frame.set_value(f);
            }
            Err(e) => error.set(Some(e.to_string())),
        }
        draws.update(|d| *d += 1);
    });

    let on_click = move |ev: leptos::ev::MouseEvent| {
        let Some(c) = result.get_untracked() else {
            return;
        };
        let dpr = web_sys::window()
            .map_or(1.0, |w| w.device_pixel_ratio())
            .max(1.0);
        let (px, py) = (
            f64::from(ev.offset_x()) * dpr,
            f64::from(ev.offset_y()) * dpr,
        );
        let Some(i) = frame.with_value(|f| f.nearest(px, py, 12.0 * dpr)) else {
            return;
        };
        let Some(p) = c.branch.get(i) else { return };
        if p.amplitude_m_s == 0.0 {
            return; // the Hopf point: steady sliding itself
        }
        let Ok(spec) = KeySpec::find(c.key) else {
            return;
        };
        let base = ctx.scenario.get_untracked();
        match study::cycles::point_scenario(&base, spec, p.value) {
            Ok(mut s) => {
                s.wheel_motion = WheelMode::Constant;
                s.initial_displacement_m = p.section_displacement_m;
                s.initial_velocity_m_s = 0.0;
                ctx.scenario.set(s);
            }
            Err(e) => error.set(Some(format!("Not loaded: {e}"))),
        }
    };

    let running = move || progress.get() < 1.0 && result.with(|r| r.is_some());
    let words = move || result.with(|r| r.as_ref().map(|c| plots::diagram_summary(c)));
    let keys = study::map::numeric_keys();

    view! {
        <figure class="plot diagram" data-testid="plot-bifurcation" class:dim=move || super::tour::dimmed(ctx, Figure::Bifurcation) class:lit=move || super::tour::lit(ctx, Figure::Bifurcation)>
            <figcaption><span>{Figure::Bifurcation.title()}</span></figcaption>
            <div class="map-controls">
                <label>"over "
                    <select data-testid="diagram-key" aria-label="Key continued in"
                        on:change=move |ev| { key.set(event_target_value(&ev)); from.set(String::new()); to.set(String::new()); }
                        prop:value=move || key.get()>
                        {keys.map(|k| view! {
                            <option value=k.key selected=move || key.get() == k.key>{format!("{} ({})", k.label, k.key)}</option>
                        }).collect_view()}
                    </select>
                </label>
                <label>"from "<input class="num" data-testid="diagram-from" placeholder="auto" prop:value=move || from.get() on:change=move |ev| from.set(event_target_value(&ev))/></label>
                <label>"to "<input class="num" data-testid="diagram-to" placeholder="auto" prop:value=move || to.get() on:change=move |ev| to.set(event_target_value(&ev))/></label>
                <label>"show "
                    <select data-testid="diagram-measure" on:change=move |ev| if let Some(m) = Measure::from_name(&event_target_value(&ev)) { measure.set(m) }>
                        {Measure::ALL.iter().map(|m| view! {
                            <option value=m.name() selected=move || measure.get() == *m>{m.label()}</option>
                        }).collect_view()}
                    </select>
                </label>
                <label><input type="checkbox" data-testid="diagram-sweeps" prop:checked=move || sweeps.get() on:change=move |ev| sweeps.set(event_target_checked(&ev))/>" sweeps up and down ("{SWEEP_RUNS}" time runs each)"</label>
            </div>
            <div class="map-progress" class:hidden=move || !running()>
                <progress data-testid="diagram-progress" max="1" value=move || progress.get().to_string()></progress>
                <span>{move || format!("{:.0} %", 100.0 * progress.get())}</span>
            </div>
            <canvas node_ref=canvas data-testid="canvas-bifurcation" data-draws=move || draws.get().to_string()
                data-points=move || result.with(|r| r.as_ref().map_or(0, |c| c.branch.len())).to_string()
                data-done=move || (progress.get() >= 1.0).to_string()
                data-pick=move || pick.get()
                data-computed-on=move || place.get()
                role="img" aria-label="Steady states over the key; click a branch point to load that orbit" aria-describedby="diagram-words"
                on:click=on_click></canvas>
            <p class="diagram-words" id="diagram-words" data-testid="diagram-words" aria-live="polite">{move || words().unwrap_or_default()}</p>
            <p class="hint">"Click an orbit on the branch to run the block on it (the belt at that speed, the block started on the orbit). The shaded range is where steady sliding and a stable cycle coexist: a squeal that started persists there."</p>
            <div class="field-error" data-testid="diagram-error">{move || error.get().unwrap_or_default()}</div>
        </figure>
    }
}
