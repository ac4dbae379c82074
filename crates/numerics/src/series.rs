//! Uniformly sampled records with typed columns.
//!
//! A record type names its columns once, as an enum implementing [`Columns`] (with
//! [`columns!`](crate::columns)): the CSV header, the unit and the reader's label of each
//! come from there, and code asks a [`Series`] for a column by its variant, so a
//! misspelt column does not compile. A series holds the columns its model wrote, in
//! CSV order; one the model did not write (an optional one) is `None` from
//! [`Series::get`].

/// The columns a record type can have: an enum whose variants name them.
pub trait Columns: Copy + Eq + std::fmt::Debug + 'static {
    /// Every column, in CSV order.
    const ALL: &'static [Self];
    /// The time column t [s], which the event driver fills first.
    const TIME: Self;
    /// The phase column, which the event driver fills last.
    const PHASE: Self;
    /// CSV header, with the unit as suffix (e.g. `ydot_m_s`).
    fn name(self) -> &'static str;
    /// Unit (e.g. `m/s`; `-` for none).
    fn unit(self) -> &'static str;
    /// Label for plots and tables (e.g. `block velocity ẏ`).
    fn label(self) -> &'static str;
    /// Position in [`Columns::ALL`].
    fn index(self) -> usize;
}

/// Declares an enum of record columns and its [`Columns`] impl:
///
/// ```
/// brakevib_numerics::columns! {
///     /// A falling body's record.
///     pub enum Fall {
///         /// Time.
///         Time => ("t_s", "s", "time t"),
///         /// Height.
///         Height => ("h_m", "m", "height h"),
///         /// Phase.
///         Phase => ("phase", "-", "phase"),
///     }
///     time: Time,
///     phase: Phase
/// }
/// use brakevib_numerics::series::Columns;
/// assert_eq!(Fall::Height.name(), "h_m");
/// assert_eq!(Fall::ALL.len(), 3);
/// ```
#[macro_export]
macro_rules! columns {
    (
        $(#[$meta:meta])*
        $vis:vis enum $name:ident {
            $($(#[$vmeta:meta])* $var:ident => ($col:literal, $unit:literal, $label:literal)),+ $(,)?
        }
        time: $time:ident,
        phase: $phase:ident
    ) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        $vis enum $name {
            $($(#[$vmeta])* $var),+
        }
        impl $crate::series::Columns for $name {
            const ALL: &'static [Self] = &[$($name::$var),+];
            const TIME: Self = $name::$time;
            const PHASE: Self = $name::$phase;
            fn name(self) -> &'static str {
                match self { $($name::$var => $col),+ }
            }
            fn unit(self) -> &'static str {
                match self { $($name::$var => $unit),+ }
            }
            fn label(self) -> &'static str {
                match self { $($name::$var => $label),+ }
            }
            fn index(self) -> usize {
                self as usize
            }
        }
    };
}

/// Uniformly sampled record: the columns a model wrote, of equal length.
#[derive(Clone, Debug, PartialEq)]
pub struct Series<C: Columns> {
    columns: Vec<C>,
    /// Position in `data` of each of `C::ALL`, by `C::index`.
    slot: Vec<Option<usize>>,
    /// `data[j][k]` = column `columns[j]` at sample k.
    data: Vec<Vec<f64>>,
}

impl<C: Columns> Default for Series<C> {
    fn default() -> Self {
        Series::with_columns(Vec::new(), 0)
    }
}

impl<C: Columns> Series<C> {
    /// An empty series with these columns (in CSV order) and room for `n` samples.
    pub fn with_columns(columns: Vec<C>, n: usize) -> Self {
        let mut slot = vec![None; C::ALL.len()];
        for (j, c) in columns.iter().enumerate() {
            slot[c.index()] = Some(j);
        }
        let data = columns.iter().map(|_| Vec::with_capacity(n)).collect();
        Series {
            columns,
            slot,
            data,
        }
    }

    /// The columns present, in CSV order.
    pub fn columns(&self) -> &[C] {
        &self.columns
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.data.first().map_or(0, Vec::len)
    }

    /// No samples.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Column `c`, if the record has it.
    pub fn get(&self, c: C) -> Option<&[f64]> {
        self.slot[c.index()].map(|j| self.data[j].as_slice())
    }

    /// Column `c`; empty for a column the model did not write (only optional ones).
    pub fn col(&self, c: C) -> &[f64] {
        self.get(c).unwrap_or(&[])
    }

    /// Column `c` to change in place, if the record has it.
    pub fn get_mut(&mut self, c: C) -> Option<&mut Vec<f64>> {
        self.slot[c.index()].map(|j| &mut self.data[j])
    }

    /// The column named `name` (a CSV header), if present.
    pub fn by_name(&self, name: &str) -> Option<&[f64]> {
        self.columns
            .iter()
            .position(|c| c.name() == name)
            .map(|j| self.data[j].as_slice())
    }

    /// Appends one sample (one value per column, in order).
    pub fn push_row(&mut self, row: &[f64]) {
        for (col, &v) in self.data.iter_mut().zip(row) {
            col.push(v);
        }
    }

    /// Appends the samples of `rows`, row-major with `width` values a row (one per
    /// column, in order), one column at a time.
    pub fn push_rows(&mut self, rows: &[f64], width: usize) {
        if width == 0 {
            return;
        }
        // Each column grown once, then filled row by row: the `extend` of a mapped
        // iterator took about 7 instructions a value (callgrind on the stability map),
        // this half as many.
        let n = rows.len() / width;
        if n == 0 {
            return;
        }
        for (j, col) in self.data.iter_mut().enumerate().take(width) {
            let start = col.len();
            col.resize(start + n, 0.0);
            for (dst, r) in col[start..].iter_mut().zip(rows.chunks_exact(width)) {
                *dst = r[j];
            }
        }
    }

    /// CSV with a header of the column names; the first column as `{}`, the others as
    /// `{:e}` (both shortest round-trip representations).
    pub fn to_csv(&self) -> String {
        use std::fmt::Write;
        let n = self.len();
        let mut out = String::with_capacity(n * 16 * self.columns.len().max(1) + 64);
        let header: Vec<&str> = self.columns.iter().map(|c| c.name()).collect();
        out.push_str(&header.join(","));
        out.push('\n');
        for k in 0..n {
            for (j, col) in self.data.iter().enumerate() {
                let _ = if j == 0 {
                    write!(out, "{}", col[k])
                } else {
                    write!(out, ",{:e}", col[k])
                };
            }
            out.push('\n');
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    crate::columns! {
        /// Test columns.
        enum Col {
            /// t.
            T => ("t_s", "s", "time t"),
            /// y.
            Y => ("y_m", "m", "displacement y"),
            /// v, not written.
            V => ("v_m_s", "m/s", "velocity v"),
            /// phase.
            P => ("phase", "-", "phase"),
        }
        time: T,
        phase: P
    }

    #[test]
    fn rows_appended_in_a_block_are_the_rows_appended_one_by_one() {
        let cols = || vec![Col::T, Col::Y, Col::P];
        let (mut block, mut single) = (
            Series::with_columns(cols(), 8),
            Series::with_columns(cols(), 8),
        );
        let rows: Vec<f64> = (0..21).map(|k| k as f64 * 0.5 - 3.0).collect();
        // Seven whole rows of three, twice, then nothing, then a short tail that is not
        // a row.
        for part in [&rows[..], &rows[..9], &rows[..0], &rows[..2]] {
            block.push_rows(part, 3);
            for r in part.chunks_exact(3) {
                single.push_row(r);
            }
        }
        assert_eq!(block, single);
        assert_eq!(block.len(), 10);
        block.push_rows(&rows, 0);
        assert_eq!(block.len(), 10);
    }

    #[test]
    fn columns_are_found_by_variant_and_written_as_a_csv() {
        let mut s = Series::with_columns(vec![Col::T, Col::Y], 2);
        s.push_row(&[0.0, 1.5e-3]);
        s.push_row(&[0.5, -2.0]);
        assert_eq!(s.len(), 2);
        assert_eq!(s.get(Col::Y), Some(&[1.5e-3, -2.0][..]));
        assert_eq!(s.get(Col::V), None);
        assert!(s.col(Col::V).is_empty());
        assert_eq!(s.by_name("y_m"), s.get(Col::Y));
        assert_eq!(s.to_csv(), "t_s,y_m\n0,1.5e-3\n0.5,-2e0\n");
        assert_eq!(Col::P.index(), 3);
        assert_eq!(Col::V.label(), "velocity v");
    }
}
