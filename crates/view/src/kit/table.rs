//! Figures' data as small tables (their text alternative's numbers), and the words
//! several figures share.

use numerics::series::{Columns, Series};
use study::results::Results;

/// A plot's data as a small table: column headers with units, and rows of numbers
/// already formatted.
#[derive(Clone, Debug, PartialEq)]
pub struct DataTable {
    /// Column headers (with units).
    pub headers: Vec<String>,
    /// Rows, one string per column.
    pub rows: Vec<Vec<String>>,
}

/// Rows of a time-series table.
pub const TABLE_ROWS: usize = 12;

pub(crate) fn num(v: f64) -> String {
    if !v.is_finite() {
        return "–".into();
    }
    study::scenario::fmt_num(format!("{v:.4e}").parse().unwrap_or(v))
}

pub(crate) fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |a, x| a.max(x.abs()))
}

pub(crate) fn stick_words(r: &Results) -> String {
    let n = r.response.stick_count;
    if n == 0 {
        "no stick".into()
    } else {
        format!(
            "{n} stick interval(s), {:.3} s in all, first at {:.4} s",
            r.response.stick_total_s,
            r.response.first_stick_s.unwrap_or(0.0)
        )
    }
}

/// Evenly spaced rows of some columns of a uniform series.
pub(crate) fn sampled<C: Columns>(series: &Series<C>, cols: &[C]) -> DataTable {
    let n = series.len();
    let step = n.div_ceil(TABLE_ROWS).max(1);
    let headers = cols
        .iter()
        .map(|c| format!("{} [{}]", c.label(), c.unit()))
        .collect();
    let rows = (0..n)
        .step_by(step)
        .map(|k| {
            cols.iter()
                .map(|&c| num(series.col(c).get(k).copied().unwrap_or(f64::NAN)))
                .collect()
        })
        .collect();
    DataTable { headers, rows }
}

/// The table of a figure that has no data of its own to list: the block's frequency.
pub(crate) fn default_table(r: &Results) -> DataTable {
    DataTable {
        headers: vec!["reading".into(), "value".into()],
        rows: vec![vec![
            "block natural frequency [Hz]".into(),
            num(r.response.natural_frequency_hz),
        ]],
    }
}
