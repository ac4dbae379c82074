//! The steady-state diagram's worker: a continuation runs in a dedicated worker of its
//! own (beside the map's, [`super::workers`]), so that the page's main thread never
//! steps one: a LuGre branch point takes a hundred milliseconds and more.
//!
//! ```text
//! page ──{gen, diagram: task}──▶ worker    DiagramRun::new(task), then step … in 40 ms slices
//! page ◀─{gen, progress}──────── worker    after each slice
//! page ◀─{gen, snapshot, done}── worker    every 250 ms and at the end (JSON of the Continuation)
//! page ◀─{gen, error[, snapshot]}── worker the job refused or failed (its message; the
//!                                          diagram as it stood, if it had started)
//! page ◀─{failed}──────────────── worker   the module did not start, or trapped
//! ```
//! A newer task replaces the older one: the worker drops the older one at its next
//! slice, and the page drops its replies. A snapshot that does not read back (a number
//! without JSON) or a worker that cannot start hands the diagram back to the page.

use std::cell::RefCell;
use std::rc::Rc;

use wasm_bindgen::prelude::*;

use super::workers::{field, set, spawn, Spawned, SCRIPT};
use study::cycles::{Continuation, DiagramTask, Job};

/// A continuation stepped in a worker (the worker script's `DiagramRun`).
#[wasm_bindgen]
pub struct DiagramRun {
    job: Job,
}

#[wasm_bindgen]
impl DiagramRun {
    /// The job of `task` (JSON of [`DiagramTask`]); its error as the page words it.
    #[wasm_bindgen(constructor)]
    pub fn new(task: &str) -> Result<DiagramRun, JsError> {
        let task = DiagramTask::from_json(task)?;
        Ok(DiagramRun { job: task.job()? })
    }

    /// One piece of work; false once all is done.
    pub fn step(&mut self) -> Result<bool, JsError> {
        Ok(self.job.step()?)
    }

    /// Share done, 0–1.
    pub fn progress(&self) -> f64 {
        self.job.progress()
    }

    /// What is found so far, as JSON.
    pub fn snapshot(&self) -> String {
        DiagramTask::snapshot_json(&self.job)
    }
}

/// What the diagram's caller hears.
pub(super) enum Heard {
    /// Share done, 0–1.
    Progress(f64),
    /// The diagram so far, the share done (0–1), and whether it is complete.
    Snapshot(Continuation, f64, bool),
    /// The job refused or failed.
    Error(String),
    /// Compute this diagram on the page.
    OnPage(String),
}

type Listener = Rc<dyn Fn(Heard)>;

struct Worker {
    spawned: Spawned,
    generation: u64,
    current: Option<(u64, DiagramTask, Listener)>,
}

enum State {
    Untried,
    Running(Worker),
    Unavailable,
}

thread_local! {
    static DIAGRAM: RefCell<State> = const { RefCell::new(State::Untried) };
}

fn on_reply(data: &JsValue) {
    if let Some(reason) = field(data, "failed").as_string() {
        fail(reason);
        return;
    }
    let generation = field(data, "gen").as_f64().map(|g| g as u64);
    let progress = field(data, "progress").as_f64();
    let done = field(data, "done").is_truthy();
    // What the caller hears, in order; a diagram that ended (done, failed, handed to
    // the page) is forgotten, so nothing later can hand it to the page again.
    let heard = DIAGRAM.with(|d| {
        let mut state = d.borrow_mut();
        let State::Running(w) = &mut *state else {
            return None;
        };
        let (g, task, listener) = w.current.as_ref()?;
        if Some(*g) != generation {
            return None;
        }
        let listener = listener.clone();
        let mut heard = Vec::with_capacity(2);
        if let Some(text) = field(data, "snapshot").as_string() {
            match task.read(&text) {
                Ok(c) => heard.push(Heard::Snapshot(c, progress.unwrap_or(0.0), done)),
                Err(e) => heard.push(Heard::OnPage(e.to_string())),
            }
        } else if let Some(p) = progress {
            heard.push(Heard::Progress(p));
        }
        if let Some(e) = field(data, "error").as_string() {
            heard.push(Heard::Error(e));
        }
        let ended = done
            || heard
                .iter()
                .any(|h| matches!(h, Heard::Error(_) | Heard::OnPage(_)));
        if ended {
            w.current = None;
            if heard.iter().any(|h| matches!(h, Heard::OnPage(_))) {
                // The worker would go on sending snapshots that do not read.
                w.generation += 1;
                stop(w);
            }
        }
        Some((listener, heard))
    });
    if let Some((listener, heard)) = heard {
        for h in heard {
            listener(h);
        }
    }
}

/// Tells the worker to drop its diagram (the worker's current generation is `w`'s).
fn stop(w: &Worker) {
    let msg = js_sys::Object::new();
    set(&msg, "gen", &JsValue::from_f64(w.generation as f64));
    set(&msg, "stop", &JsValue::TRUE);
    // A worker that takes no message is as good as gone; the next submit finds out.
    let _ = w.spawned.worker.post_message(&msg);
}

/// Stops the worker and hands the current diagram back to the page.
fn fail(reason: String) {
    let listener =
        DIAGRAM.with(
            |d| match std::mem::replace(&mut *d.borrow_mut(), State::Unavailable) {
                State::Running(w) => {
                    w.spawned.worker.terminate();
                    w.current.map(|(_, _, l)| l)
                }
                _ => None,
            },
        );
    if let Some(l) = listener {
        l(Heard::OnPage(reason));
    }
}

/// Starts `task` on the worker, replacing the diagram it computes, and returns its
/// generation; `None`: no worker on this page, compute on the page.
pub(super) fn submit(task: DiagramTask, listener: Listener) -> Option<u64> {
    DIAGRAM.with(|d| {
        let mut state = d.borrow_mut();
        if matches!(*state, State::Untried) {
            *state = match spawn(
                |data| on_reply(&data),
                || fail(format!("the diagram's worker could not load {SCRIPT}")),
            ) {
                Ok(spawned) => State::Running(Worker {
                    spawned,
                    generation: 0,
                    current: None,
                }),
                Err(e) => {
                    web_sys::console::warn_1(
                        &format!("brakevib: the diagram runs on the page: {e}").into(),
                    );
                    State::Unavailable
                }
            };
        }
        let State::Running(w) = &mut *state else {
            return None;
        };
        w.generation += 1;
        let msg = js_sys::Object::new();
        set(&msg, "gen", &JsValue::from_f64(w.generation as f64));
        set(&msg, "diagram", &JsValue::from_str(&task.to_json()));
        if w.spawned.worker.post_message(&msg).is_err() {
            w.current = None;
            return None;
        }
        w.current = Some((w.generation, task, listener));
        Some(w.generation)
    })
}

/// Drops diagram `generation` if it is still the current one (its caller is gone); the
/// worker stops it at its next slice.
pub(super) fn cancel(generation: u64) {
    DIAGRAM.with(|d| {
        if let State::Running(w) = &mut *d.borrow_mut() {
            if w.current.as_ref().is_some_and(|c| c.0 == generation) {
                w.current = None;
                w.generation += 1;
                stop(w);
            }
        }
    });
}
