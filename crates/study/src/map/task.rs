//! A map's cells as a self-contained task for another thread: the page's map workers
//! (each runs the page's own wasm module) receive a [`MapTask`] as JSON with a range of
//! cell indices and send back the cells' values.
//!
//! ```text
//! task  = { scenario's URL query, x key + values, y key + values, reading }
//! cells(range)[k] = map_point(scenario, x, y, i % nx, i / nx, reading).value,  i = range.start + k
//! ```
//! The JSON carries every number exactly (shortest round-trip decimal), and the scenario
//! travels as the same query the page's URL holds, so a worker computes bit for bit the
//! cells [`super::map_point`] computes on the page's own scenario (a test checks it).

use std::ops::Range;

use serde::{Deserialize, Serialize};
use thiserror::Error;

use super::{map_point, Axis, Reading};
use crate::error::ScenarioError;
use crate::scenario::{KeySpec, Scenario};

/// Why a task could not be read.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum MapTaskError {
    /// The text is not a task's JSON.
    #[error("the map task is not valid JSON: {reason}")]
    Json {
        /// serde_json's message.
        reason: String,
    },
    /// The task's scenario does not read.
    #[error("the map task's scenario: {0}")]
    Scenario(#[from] ScenarioError),
    /// An axis names no numeric key or has no values.
    #[error("the map task's {axis} axis: {reason}")]
    Axis {
        /// `x` or `y`.
        axis: &'static str,
        /// What is wrong with it.
        reason: String,
    },
    /// The cell range is not within the grid.
    #[error("cells {start}..{end} are not within the map's {total} cells")]
    Range {
        /// First cell asked for.
        start: usize,
        /// One past the last.
        end: usize,
        /// nx · ny.
        total: usize,
    },
}

/// A map to compute elsewhere (module doc).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MapTask {
    /// The base scenario as its URL query ([`Scenario::to_query`]).
    pub query: String,
    /// Key across.
    pub x_key: String,
    /// Its values, in the key's unit.
    pub x_values: Vec<f64>,
    /// Key up.
    pub y_key: String,
    /// Its values, in the key's unit.
    pub y_values: Vec<f64>,
    /// What each cell computes.
    pub reading: Reading,
}

impl MapTask {
    /// The task of the map of `reading` over `x`, `y` around `base`.
    pub fn new(base: &Scenario, x: &Axis, y: &Axis, reading: Reading) -> Self {
        MapTask {
            query: base.to_query(),
            x_key: x.key.key.to_string(),
            x_values: x.values.clone(),
            y_key: y.key.key.to_string(),
            y_values: y.values.clone(),
            reading,
        }
    }

    /// The task as JSON (what a worker is sent).
    pub fn to_json(&self) -> String {
        // A struct of strings, finite numbers and an enum: serialising cannot fail.
        serde_json::to_string(self).unwrap_or_default()
    }

    /// Reads a task from [`MapTask::to_json`]'s text.
    pub fn from_json(text: &str) -> Result<Self, MapTaskError> {
        serde_json::from_str(text).map_err(|e| MapTaskError::Json {
            reason: e.to_string(),
        })
    }

    /// nx · ny.
    pub fn total(&self) -> usize {
        self.x_values.len().saturating_mul(self.y_values.len())
    }

    /// The values of cells `range` (row-major, y outer; `None` where the scenario does
    /// not run), as [`super::map_point`] gives them.
    pub fn cells(&self, range: Range<usize>) -> Result<Vec<Option<f64>>, MapTaskError> {
        let total = self.total();
        if range.start > range.end || range.end > total {
            return Err(MapTaskError::Range {
                start: range.start,
                end: range.end,
                total,
            });
        }
        let base = Scenario::from_query(&self.query)?;
        let axis = |name: &'static str, key: &str, values: &[f64]| {
            let spec = KeySpec::find(key).map_err(|e| MapTaskError::Axis {
                axis: name,
                reason: e.to_string(),
            })?;
            if !super::is_numeric(spec) {
                return Err(MapTaskError::Axis {
                    axis: name,
                    reason: format!("{key} is not a numeric key"),
                });
            }
            Ok(Axis {
                key: spec,
                values: values.to_vec(),
            })
        };
        let x = axis("x", &self.x_key, &self.x_values)?;
        let y = axis("y", &self.y_key, &self.y_values)?;
        let nx = x.values.len();
        Ok(range
            .map(|i| map_point(&base, &x, &y, i % nx, i / nx, self.reading).value)
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::{axis_named, Metric};

    #[test]
    fn a_task_through_json_computes_the_cells_of_the_page_bit_for_bit() {
        let mut s = Scenario::preset("negative-damping").unwrap();
        // A value with a long decimal, to see it travel exactly.
        s.set("stiffness_n_m", "123456.78901234567").unwrap();
        let (x, y) = (
            axis_named("damping_ns_m", 5).unwrap(),
            axis_named("normal_force_kn", 4).unwrap(),
        );
        for reading in [Reading::QuickGrowth, Reading::Full(Metric::Stick)] {
            let task = MapTask::from_json(&MapTask::new(&s, &x, &y, reading).to_json()).unwrap();
            assert_eq!(task.total(), 20);
            let got = task.cells(3..11).unwrap();
            for (k, v) in got.iter().enumerate() {
                let i = 3 + k;
                let want = map_point(&s, &x, &y, i % 5, i / 5, reading).value;
                assert_eq!(v.map(f64::to_bits), want.map(f64::to_bits), "cell {i}");
            }
            assert!(got.iter().any(Option::is_some));
        }
    }

    #[test]
    fn a_task_refuses_cells_off_the_grid_and_axes_that_are_not_numbers() {
        let s = Scenario::paper_cast_iron();
        let (x, y) = (
            axis_named("damping_ns_m", 3).unwrap(),
            axis_named("normal_force_kn", 3).unwrap(),
        );
        let task = MapTask::new(&s, &x, &y, Reading::QuickGrowth);
        assert!(matches!(
            task.cells(8..10),
            Err(MapTaskError::Range { total: 9, .. })
        ));
        assert_eq!(task.cells(9..9).unwrap(), Vec::<Option<f64>>::new());
        let mut bad = task.clone();
        bad.y_key = "material".into();
        assert!(matches!(
            bad.cells(0..1),
            Err(MapTaskError::Axis { axis: "y", .. })
        ));
        bad.y_key = "no_such_key".into();
        assert!(bad.cells(0..1).is_err());
        assert!(matches!(
            MapTask::from_json("{"),
            Err(MapTaskError::Json { .. })
        ));
        let mut q = task;
        q.query = "preset=nothing".into();
        assert!(matches!(q.cells(0..1), Err(MapTaskError::Scenario(_))));
    }
}
