//! The map's workers: the page's own wasm module started again in
//! `navigator.hardwareConcurrency − 1` dedicated workers (two on a two-core machine,
//! one on one core: [`numerics::grid::workers_for`]), so that the main thread runs no
//! map cell. A map is a [`study::map::MapTask`] (JSON) cut into
//! chunks of cells; each idle worker is sent the next chunk and sends back its values,
//! and is then sent the next; a newer map (a new generation) replaces the old one at
//! once: replies of an older generation are dropped, and no worker is left idle.
//!
//! ```text
//! page ──{glue URL, WebAssembly.Module}──▶ worker      once: import the glue, instantiate
//! page ──{gen, task, start, end}─────────▶ worker      map_cells(task, start, end)
//! page ◀─{gen, start, values: Float64Array}── worker   NaN where a cell has no value
//! ```
//! The worker script (`assets/map-worker.js`, copied beside index.html by trunk) is
//! same-origin, as the page's policy `worker-src 'self'` asks. The module's `main`
//! runs in each worker too and does nothing there (no window: [`super::mount`]).
//! Where a worker cannot start (no module workers, the script missing), [`submit`]'s
//! caller is told once and computes on the page itself, a slice at a time.

use std::cell::RefCell;
use std::ops::Range;
use std::rc::Rc;

use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

use numerics::grid::Handout;
use study::map::MapTask;

/// The worker script, relative to the page.
pub(super) const SCRIPT: &str = "map-worker.js";

/// Most workers, whatever the machine says.
const MAX_WORKERS: usize = 16;

#[wasm_bindgen]
extern "C" {
    /// The URL of this module's JS glue (`import.meta.url` inside it).
    #[wasm_bindgen(thread_local_v2, js_namespace = ["import", "meta"], js_name = url)]
    static GLUE_URL: String;
}

/// Cells `start..end` of the map `task` (JSON of [`MapTask`]): the workers' entry point
/// (`map_cells` of the module's exports). NaN where a cell has no value (its scenario
/// does not run; a value is never NaN, [`study::map::map_point`] keeps finite ones).
#[wasm_bindgen]
pub fn map_cells(task: &str, start: u32, end: u32) -> Result<Vec<f64>, JsError> {
    let task = MapTask::from_json(task)?;
    let cells = task.cells(start as usize..end as usize)?;
    Ok(cells.into_iter().map(|v| v.unwrap_or(f64::NAN)).collect())
}

/// What a map's caller hears.
pub(super) enum Update<'a> {
    /// Cells so far: the values of the first cells without a gap (NaN: no value), and
    /// how many of `total` are done in all.
    Cells {
        prefix: &'a [f64],
        done: usize,
        total: usize,
    },
    /// The workers could not start; compute on the page.
    Failed(String),
}

type Listener = Rc<dyn Fn(Update<'_>)>;

struct Job {
    generation: u64,
    task: String,
    cells: Handout<f64>,
    listener: Listener,
}

struct Pool {
    workers: Vec<Spawned>,
    busy: Vec<bool>,
    job: Option<Job>,
    generation: u64,
    /// A message could not be posted: the pool is to fail.
    lost: bool,
}

enum State {
    Untried,
    Running(Pool),
    Unavailable,
}

thread_local! {
    static POOL: RefCell<State> = const { RefCell::new(State::Untried) };
}

/// How many workers this page starts ([`numerics::grid::workers_for`] of the cores).
pub(super) fn worker_count() -> usize {
    let cores = web_sys::window().map_or(2.0, |w| w.navigator().hardware_concurrency());
    let cores = if cores.is_finite() { cores as usize } else { 2 };
    numerics::grid::workers_for(cores, MAX_WORKERS)
}

pub(super) fn set(obj: &js_sys::Object, key: &str, value: &JsValue) {
    // Setting a property of a fresh plain object cannot fail.
    let _ = js_sys::Reflect::set(obj, &JsValue::from_str(key), value);
}

/// A started worker and the handlers that live as long as it.
pub(super) struct Spawned {
    pub(super) worker: web_sys::Worker,
    _message: Closure<dyn FnMut(web_sys::MessageEvent)>,
    _error: Closure<dyn FnMut(web_sys::Event)>,
}

/// Starts a worker on the page's own module: `on_message` hears its replies,
/// `on_error` that its script did not load.
pub(super) fn spawn(
    mut on_message: impl FnMut(JsValue) + 'static,
    mut on_error: impl FnMut() + 'static,
) -> Result<Spawned, String> {
    let options = web_sys::WorkerOptions::new();
    options.set_type(web_sys::WorkerType::Module);
    let worker = web_sys::Worker::new_with_options(SCRIPT, &options)
        .map_err(|e| format!("no worker: {e:?}"))?;
    let message =
        Closure::<dyn FnMut(web_sys::MessageEvent)>::new(move |ev: web_sys::MessageEvent| {
            on_message(ev.data())
        });
    worker.set_onmessage(Some(message.as_ref().unchecked_ref()));
    let error = Closure::<dyn FnMut(web_sys::Event)>::new(move |_ev: web_sys::Event| on_error());
    worker.set_onerror(Some(error.as_ref().unchecked_ref()));
    let init = js_sys::Object::new();
    set(
        &init,
        "glue",
        &JsValue::from_str(&GLUE_URL.with(String::clone)),
    );
    set(&init, "module", &wasm_bindgen::module());
    worker
        .post_message(&init)
        .map_err(|e| format!("the module could not be sent: {e:?}"))?;
    Ok(Spawned {
        worker,
        _message: message,
        _error: error,
    })
}

fn start(n: usize) -> Result<Pool, String> {
    let mut pool = Pool {
        workers: Vec::with_capacity(n),
        busy: vec![false; n],
        job: None,
        generation: 0,
        lost: false,
    };
    for index in 0..n {
        match spawn(
            move |data| on_reply(index, &data),
            move || fail(format!("worker {index} could not load {SCRIPT}")),
        ) {
            Ok(w) => pool.workers.push(w),
            Err(e) => {
                // No half a pool: the ones started would idle for the page's life.
                for w in &pool.workers {
                    w.worker.terminate();
                }
                return Err(e);
            }
        }
    }
    Ok(pool)
}

/// Stops every worker and tells the current map's caller.
fn fail(reason: String) {
    if let Some(l) = stop_all() {
        l(Update::Failed(reason));
    }
}

/// Stops every worker (the page computes from now on) and gives back the current
/// map's listener.
fn stop_all() -> Option<Listener> {
    POOL.with(|p| {
        let old = std::mem::replace(&mut *p.borrow_mut(), State::Unavailable);
        match old {
            State::Running(pool) => {
                for w in &pool.workers {
                    w.worker.terminate();
                }
                pool.job.map(|j| j.listener)
            }
            _ => None,
        }
    })
}

/// Sends worker `index` the current map's next chunk, if any is left.
fn dispatch(pool: &mut Pool, index: usize) {
    let Some(job) = pool.job.as_mut() else {
        pool.busy[index] = false;
        return;
    };
    let Some(Range { start, end }) = job.cells.next_chunk() else {
        pool.busy[index] = false;
        return;
    };
    let msg = js_sys::Object::new();
    set(&msg, "gen", &JsValue::from_f64(job.generation as f64));
    set(&msg, "task", &JsValue::from_str(&job.task));
    set(&msg, "start", &JsValue::from_f64(start as f64));
    set(&msg, "end", &JsValue::from_f64(end as f64));
    pool.busy[index] = true;
    if pool.workers[index].worker.post_message(&msg).is_err() {
        // The chunk is handed out and would never come back: no map could complete.
        pool.busy[index] = false;
        pool.lost = true;
    }
}

pub(super) fn field(data: &JsValue, key: &str) -> JsValue {
    js_sys::Reflect::get(data, &JsValue::from_str(key)).unwrap_or(JsValue::UNDEFINED)
}

fn on_reply(index: usize, data: &JsValue) {
    if let Some(reason) = field(data, "failed").as_string() {
        fail(reason);
        return;
    }
    let generation = field(data, "gen").as_f64().map(|g| g as u64);
    let start = field(data, "start").as_f64().map(|s| s as usize);
    let end = field(data, "end").as_f64().map(|e| e as usize);
    let values = field(data, "values")
        .dyn_into::<js_sys::Float64Array>()
        .ok();
    let error = field(data, "error").as_string();
    // Fill the current map's cells, hand this worker the next chunk, and take what the
    // caller is to hear (told after the pool is released: the caller may start a map).
    // A map that ends (complete, or refused by the worker) is forgotten, so that a
    // later failure cannot hand it to the page again.
    let (heard, lost) = POOL.with(|p| {
        let mut state = p.borrow_mut();
        let State::Running(pool) = &mut *state else {
            return (None, false);
        };
        let mut heard = None;
        let current = pool.job.as_ref().map(|j| j.generation);
        if let (Some(g), Some(s)) = (generation, start) {
            if current == Some(g) {
                if let Some(e) = error {
                    // The task itself did not read there: the page computes this map.
                    heard = pool.job.take().map(|j| (j.listener, Err(e)));
                } else if let Some(job) = pool.job.as_mut() {
                    let got = values.map(|v| v.to_vec()).unwrap_or_default();
                    let n = got.len();
                    job.cells.fill(s, got);
                    // Cells the reply left out (a short answer): without values.
                    let short = end.unwrap_or(s + n).saturating_sub(s + n);
                    job.cells.fill(s + n, std::iter::repeat_n(f64::NAN, short));
                    let prefix: Vec<f64> = job.cells.prefix().copied().collect();
                    let (done, total) = (job.cells.done(), job.cells.total());
                    heard = Some((job.listener.clone(), Ok((prefix, done, total))));
                    if done == total {
                        pool.job = None;
                    }
                }
            }
        }
        dispatch(pool, index);
        (heard, pool.lost)
    });
    if lost {
        fail("a map worker took no message".to_string());
        return;
    }
    match heard {
        Some((listener, Ok((prefix, done, total)))) => listener(Update::Cells {
            prefix: &prefix,
            done,
            total,
        }),
        Some((listener, Err(e))) => listener(Update::Failed(e)),
        None => {}
    }
}

/// Starts `task` on the workers (replacing any map they run) and returns its
/// generation; `listener` hears every chunk, or once that the workers failed. `None`:
/// no workers on this page; compute on the page.
pub(super) fn submit(task: &MapTask, listener: Listener) -> Option<u64> {
    let started = POOL.with(|p| {
        let mut state = p.borrow_mut();
        if matches!(*state, State::Untried) {
            *state = match start(worker_count()) {
                Ok(pool) => State::Running(pool),
                Err(e) => {
                    web_sys::console::warn_1(
                        &format!("brakevib: the map runs on the page: {e}").into(),
                    );
                    State::Unavailable
                }
            };
        }
        let State::Running(pool) = &mut *state else {
            return None;
        };
        pool.generation += 1;
        let total = task.total();
        let n = pool.workers.len();
        pool.job = Some(Job {
            generation: pool.generation,
            task: task.to_json(),
            // total / (16 n) cells a chunk, 1 to 32: on the 32 × 32 map sixteen chunks or
            // more a worker, for an even share and a smooth progress bar.
            cells: Handout::new(total, (total / (16 * n)).clamp(1, 32)),
            listener,
        });
        for index in 0..n {
            if !pool.busy[index] {
                dispatch(pool, index);
            }
        }
        Some((pool.generation, pool.lost))
    });
    match started {
        Some((_, true)) => {
            // The caller computes this map on the page, told by the `None`.
            web_sys::console::warn_1(&"brakevib: a map worker took no message".into());
            let _ = stop_all();
            None
        }
        Some((g, false)) => Some(g),
        None => None,
    }
}

/// Drops map `generation` if it is still the current one (its caller is gone).
pub(super) fn cancel(generation: u64) {
    POOL.with(|p| {
        if let State::Running(pool) = &mut *p.borrow_mut() {
            if pool
                .job
                .as_ref()
                .is_some_and(|j| j.generation == generation)
            {
                pool.job = None;
            }
        }
    });
}
