//! A continuation as a self-contained task for another thread (the page's diagram
//! worker): the scenario as its URL query and the request with its key by name, as
//! JSON; the worker steps the [`Job`] it makes and sends back [`Job::snapshot`]s as
//! JSON, which [`DiagramTask::read`] turns back into a [`Continuation`].
//!
//! ```text
//! task     = { scenario's URL query, key, from, to, points, sweep_runs }
//! worker:    Job::new(scenario, request) → step … → snapshot → JSON
//! page:      DiagramTask::read(JSON) = the snapshot, its key and unit set from the task's key
//! ```
//! The JSON carries every number exactly (shortest round-trip decimal), so the page
//! draws the numbers the worker computed; a number that is not finite has no JSON, and
//! its snapshot does not read (the page then computes the diagram itself).

use serde::{Deserialize, Serialize};
use thiserror::Error;

use super::{Continuation, Job, Request};
use crate::error::ScenarioError;
use crate::scenario::{KeySpec, Scenario};

/// Why a task or a snapshot could not be read.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum DiagramTaskError {
    /// The text is not the JSON expected.
    #[error("the diagram's {what} is not valid JSON: {reason}")]
    Json {
        /// `task` or `snapshot`.
        what: &'static str,
        /// serde_json's message.
        reason: String,
    },
    /// The task's scenario or key does not read.
    #[error("the diagram task's scenario: {0}")]
    Scenario(#[from] ScenarioError),
}

/// A continuation to compute elsewhere (module doc).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DiagramTask {
    /// The base scenario as its URL query ([`Scenario::to_query`]).
    pub query: String,
    /// The key continued in.
    pub key: String,
    /// Start of the range [the key's unit].
    pub from: f64,
    /// End of the range [the key's unit].
    pub to: f64,
    /// Branch points aimed at.
    pub points: usize,
    /// Runs of each brute-force sweep, none if 0.
    pub sweep_runs: usize,
}

impl DiagramTask {
    /// The task of `req` around `s`.
    pub fn new(s: &Scenario, req: &Request) -> Self {
        DiagramTask {
            query: s.to_query(),
            key: req.key.key.to_string(),
            from: req.from,
            to: req.to,
            points: req.points,
            sweep_runs: req.sweep_runs,
        }
    }

    /// The task as JSON (what the worker is sent).
    pub fn to_json(&self) -> String {
        // Strings, counts and finite numbers: serialising cannot fail.
        serde_json::to_string(self).unwrap_or_default()
    }

    /// Reads a task from [`DiagramTask::to_json`]'s text.
    pub fn from_json(text: &str) -> Result<Self, DiagramTaskError> {
        serde_json::from_str(text).map_err(|e| DiagramTaskError::Json {
            what: "task",
            reason: e.to_string(),
        })
    }

    /// The job the task asks for, as [`Job::new`] makes it on the page.
    pub fn job(&self) -> Result<Job, crate::Error> {
        let s = Scenario::from_query(&self.query)?;
        let key = KeySpec::find(&self.key)?;
        Job::new(
            &s,
            Request {
                key,
                from: self.from,
                to: self.to,
                points: self.points,
                sweep_runs: self.sweep_runs,
            },
        )
    }

    /// A snapshot as JSON (what the worker sends back).
    pub fn snapshot_json(job: &Job) -> String {
        // A NaN or infinity has no JSON and is written as null, which `read` refuses.
        serde_json::to_string(&job.snapshot()).unwrap_or_default()
    }

    /// The snapshot `text` ([`DiagramTask::snapshot_json`]) of this task's job.
    pub fn read(&self, text: &str) -> Result<Continuation, DiagramTaskError> {
        let key = KeySpec::find(&self.key)?;
        let mut c: Continuation =
            serde_json::from_str(text).map_err(|e| DiagramTaskError::Json {
                what: "snapshot",
                reason: e.to_string(),
            })?;
        c.key = key.key;
        c.unit = key.unit;
        Ok(c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Steps a job made from the task's JSON to its end, reading every snapshot back.
    fn through_json(s: &Scenario, req: Request) -> (Continuation, Continuation) {
        let task = DiagramTask::from_json(&DiagramTask::new(s, &req).to_json()).unwrap();
        let mut here = Job::new(s, req).unwrap();
        let mut there = task.job().unwrap();
        loop {
            let (a, b) = (here.step().unwrap(), there.step().unwrap());
            assert_eq!(a, b);
            assert_eq!(
                task.read(&DiagramTask::snapshot_json(&there)).unwrap(),
                there.snapshot()
            );
            if !a {
                break;
            }
        }
        (
            here.snapshot(),
            task.read(&DiagramTask::snapshot_json(&there)).unwrap(),
        )
    }

    #[test]
    fn a_diagram_through_json_is_the_page_own_to_the_last_bit() {
        // A stick–slip branch with its Hopf point, folds and sweeps.
        let s = Scenario::preset("negative-damping").unwrap();
        let key = KeySpec::find("initial_speed_kmh").unwrap();
        let mut req = Request::default_for(&s, key, 24);
        req.sweep_runs = 3;
        let (here, there) = through_json(&s, req);
        assert_eq!(here, there);
        assert!(!there.branch.is_empty() && there.sweep.is_some());
        assert_eq!((there.key, there.unit), (key.key, key.unit));
        // A number without JSON (NaN is written as null) does not read back: the page
        // then computes the diagram itself rather than draw a changed number.
        let mut odd = there.clone();
        odd.branch[0].period_s = f64::NAN;
        let text = serde_json::to_string(&odd).unwrap();
        let task = DiagramTask::new(&s, &Request::default_for(&s, key, 24));
        assert!(matches!(
            task.read(&text),
            Err(DiagramTaskError::Json {
                what: "snapshot",
                ..
            })
        ));
        // LuGre's points carry the bristles' multiplier, the static laws' do not.
        let mut p = there.branch[0];
        for m in [
            None,
            Some(physics::cycle::floquet::Multiplier { re: 0.1, im: -0.2 }),
        ] {
            p.bristle_multiplier = m;
            let text = serde_json::to_string(&p).unwrap();
            assert_eq!(text.contains("bristle"), m.is_some());
            assert_eq!(
                serde_json::from_str::<physics::cycle::BranchPoint>(&text).unwrap(),
                p
            );
        }
    }

    #[test]
    fn a_task_refuses_what_does_not_read() {
        assert!(matches!(
            DiagramTask::from_json("[]"),
            Err(DiagramTaskError::Json { what: "task", .. })
        ));
        let s = Scenario::paper_cast_iron();
        let req = Request::parse("initial_speed_kmh=10:20", 4).unwrap();
        let mut task = DiagramTask::new(&s, &req);
        assert!(matches!(
            task.read("{\"frozen\": true}"),
            Err(DiagramTaskError::Json {
                what: "snapshot",
                ..
            })
        ));
        task.key = "no_such_key".into();
        assert!(task.job().is_err());
        assert!(matches!(
            task.read("{}"),
            Err(DiagramTaskError::Scenario(_))
        ));
    }
}
