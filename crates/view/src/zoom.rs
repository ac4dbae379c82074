//! The time window that every time plot shows: drag a range to zoom in, pan, zoom out,
//! reset. Pure logic, shared by the page (pointer and keyboard), its links
//! (`zoom_s=START,END`) and the guided tour; the plots read it through
//! [`crate::kit::Style::time_window`] and say where their time axis lies through
//! [`TimeFrame`], so that a drag in pixels becomes a window in seconds.
//!
//! A window is in the record's own time [s] and is the same on every time plot. Each
//! plot clips it to its own record (a mode-coupling run is shorter than a stop); a
//! window that misses a record entirely leaves that plot showing all of it.

/// Narrowest window [s]: 100 µs, a tenth of a period at 1 kHz and a couple of samples
/// at the paper's 10 kHz rate. A drag narrower than this is taken as a click.
pub const MIN_WIDTH_S: f64 = 1e-4;

/// A time window [s], `start_s < end_s`, both finite, at least [`MIN_WIDTH_S`] wide.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimeWindow {
    /// Start [s].
    pub start_s: f64,
    /// End [s].
    pub end_s: f64,
}

/// Why a window was not taken.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum WindowError {
    /// Not two numbers.
    #[error("zoom_s `{text}` is not START,END in seconds (e.g. zoom_s=0,0.15)")]
    Syntax {
        /// The text given.
        text: String,
    },
    /// Out of order, not finite, negative or too narrow.
    #[error("zoom_s {start_s},{end_s} is not a window: it needs 0 ≤ START < END, END − START ≥ {MIN_WIDTH_S} s")]
    Range {
        /// Start given [s].
        start_s: f64,
        /// End given [s].
        end_s: f64,
    },
}

impl TimeWindow {
    /// The window [start_s, end_s], if it is one (finite, 0 ≤ start, at least
    /// [`MIN_WIDTH_S`] wide).
    pub fn new(start_s: f64, end_s: f64) -> Result<Self, WindowError> {
        if start_s.is_finite()
            && end_s.is_finite()
            && start_s >= 0.0
            && end_s - start_s >= MIN_WIDTH_S * (1.0 - 1e-9)
        {
            Ok(TimeWindow { start_s, end_s })
        } else {
            Err(WindowError::Range { start_s, end_s })
        }
    }

    /// Width [s].
    pub fn width_s(&self) -> f64 {
        self.end_s - self.start_s
    }

    /// Parses `START,END` (the `zoom_s` page parameter).
    pub fn parse(text: &str) -> Result<Self, WindowError> {
        let syntax = || WindowError::Syntax {
            text: text.to_owned(),
        };
        let (a, b) = text.split_once(',').ok_or_else(syntax)?;
        let a: f64 = a.trim().parse().map_err(|_| syntax())?;
        let b: f64 = b.trim().parse().map_err(|_| syntax())?;
        TimeWindow::new(a, b)
    }

    /// The `zoom_s` text of the window: the shortest decimals that keep it to 1 µs.
    pub fn to_param(&self) -> String {
        let f = |v: f64| study::scenario::fmt_num((v * 1e6).round() / 1e6);
        format!("{},{}", f(self.start_s), f(self.end_s))
    }

    /// The window moved by `fraction` of its width (positive: later), kept within
    /// [0, `record_s`] without changing its width (when it fits).
    pub fn pan(&self, fraction: f64, record_s: f64) -> Self {
        let w = self.width_s();
        let mut a = self.start_s + fraction * w;
        if record_s.is_finite() && record_s > w {
            a = a.min(record_s - w);
        }
        a = a.max(0.0);
        TimeWindow {
            start_s: a,
            end_s: a + w,
        }
    }

    /// The window scaled by `factor` about its centre (below 1: zoom in), kept within
    /// [0, `record_s`] and at least [`MIN_WIDTH_S`] wide. `None` when it would cover the
    /// whole record (the same as no window).
    pub fn scaled(&self, factor: f64, record_s: f64) -> Option<Self> {
        let c = 0.5 * (self.start_s + self.end_s);
        let w = (self.width_s() * factor).max(MIN_WIDTH_S);
        if record_s.is_finite() && w >= record_s * (1.0 - 1e-9) {
            return None;
        }
        let a = (c - 0.5 * w).max(0.0);
        Some(
            TimeWindow {
                start_s: a,
                end_s: a + w,
            }
            .pan(0.0, record_s),
        )
    }

    /// The part of [`t0`, `t1`] (a plot's record) inside the window, or `None` when they
    /// do not overlap by [`MIN_WIDTH_S`] (the plot then shows its whole record).
    pub fn clip(&self, t0: f64, t1: f64) -> Option<(f64, f64)> {
        let (a, b) = (self.start_s.max(t0), self.end_s.min(t1));
        (b - a >= MIN_WIDTH_S * (1.0 - 1e-9)).then_some((a, b))
    }
}

/// Where a time plot's time axis lies on its backend: pixel columns `px.0..px.1` show
/// `t_s.0..t_s.1`. Every time plot returns one ([`crate::kit::Drawn`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimeFrame {
    /// Plotting area's left and right edge in backend pixels.
    pub px: (i32, i32),
    /// Time at those edges [s].
    pub t_s: (f64, f64),
}

impl TimeFrame {
    /// The time [s] under backend pixel column `x_px`, clamped to the axis.
    pub fn time_at(&self, x_px: f64) -> f64 {
        let span = f64::from(self.px.1 - self.px.0).max(1.0);
        let f = ((x_px - f64::from(self.px.0)) / span).clamp(0.0, 1.0);
        self.t_s.0 + f * (self.t_s.1 - self.t_s.0)
    }

    /// Whether `x_px` lies on the plotting area.
    pub fn contains(&self, x_px: f64) -> bool {
        (f64::from(self.px.0)..=f64::from(self.px.1)).contains(&x_px)
    }

    /// The window of a drag from `x0_px` to `x1_px` (either way), or `None` for a drag
    /// narrower than [`MIN_WIDTH_S`] or than `min_px` pixels (a click).
    pub fn drag(&self, x0_px: f64, x1_px: f64, min_px: f64) -> Option<TimeWindow> {
        if (x1_px - x0_px).abs() < min_px {
            return None;
        }
        let (a, b) = (self.time_at(x0_px), self.time_at(x1_px));
        TimeWindow::new(a.min(b), a.max(b)).ok()
    }

    /// The window after a pan drag from `x0_px` to `x1_px` (the record follows the
    /// pointer: dragging right shows earlier times), within [0, `record_s`].
    pub fn pan_drag(&self, shown: TimeWindow, x0_px: f64, x1_px: f64, record_s: f64) -> TimeWindow {
        let dt = self.time_at(x0_px) - self.time_at(x1_px);
        shown.pan(dt / shown.width_s(), record_s)
    }
}

/// `window` trimmed to records up to `record_s` [s]: itself if it lies inside, its part
/// inside otherwise, `None` if it misses them (or would cover all of them).
pub fn trimmed(window: TimeWindow, record_s: f64) -> Option<TimeWindow> {
    let (a, b) = window.clip(0.0, record_s)?;
    if a <= 0.0 && b >= record_s * (1.0 - 1e-9) {
        return None;
    }
    if (a, b) == (window.start_s, window.end_s) {
        return Some(window);
    }
    TimeWindow::new(a, b).ok()
}

/// The window after key `key` on a focused time plot that shows `shown_s` [s] (the
/// current window `zoom`, records up to `record_s`): `+` zooms in twice, `−` out twice,
/// ← and → pan by a quarter, `0`, Home and Escape show the whole record. `None` for a
/// key that does nothing (the page lets it through).
pub fn after_key(
    key: &str,
    zoom: Option<TimeWindow>,
    shown_s: (f64, f64),
    record_s: f64,
) -> Option<Option<TimeWindow>> {
    let shown = zoom.or_else(|| TimeWindow::new(shown_s.0, shown_s.1).ok())?;
    Some(match key {
        "+" | "=" => shown.scaled(0.5, record_s),
        "-" | "_" => zoom.and_then(|w| w.scaled(2.0, record_s)),
        "ArrowLeft" => zoom.map(|w| w.pan(-0.25, record_s)),
        "ArrowRight" => zoom.map(|w| w.pan(0.25, record_s)),
        "0" | "Home" | "Escape" => None,
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const FRAME: TimeFrame = TimeFrame {
        px: (100, 600),
        t_s: (0.0, 2.5),
    };

    #[test]
    fn a_drag_is_read_back_in_seconds_either_way() {
        let w = FRAME.drag(150.0, 350.0, 5.0).unwrap();
        assert!((w.start_s - 0.25).abs() < 1e-12 && (w.end_s - 1.25).abs() < 1e-12);
        assert_eq!(FRAME.drag(350.0, 150.0, 5.0), Some(w));
        // Beyond the plotting area it is clamped to the axis.
        let all = FRAME.drag(0.0, 900.0, 5.0).unwrap();
        assert_eq!((all.start_s, all.end_s), (0.0, 2.5));
        // A click is not a zoom.
        assert_eq!(FRAME.drag(200.0, 203.0, 5.0), None);
        assert!(FRAME.contains(100.0) && !FRAME.contains(99.0));
    }

    #[test]
    fn pan_and_zoom_keep_the_window_inside_the_record() {
        let w = TimeWindow::new(1.0, 1.5).unwrap();
        let p = w.pan(0.25, 2.832);
        assert!((p.start_s - 1.125).abs() < 1e-12 && (p.width_s() - 0.5).abs() < 1e-12);
        let end = w.pan(10.0, 2.832);
        assert!((end.end_s - 2.832).abs() < 1e-12 && (end.width_s() - 0.5).abs() < 1e-12);
        let start = w.pan(-10.0, 2.832);
        assert_eq!(start.start_s, 0.0);
        let z = w.scaled(0.5, 2.832).unwrap();
        assert!((z.start_s - 1.125).abs() < 1e-12 && (z.end_s - 1.375).abs() < 1e-12);
        assert_eq!(
            w.scaled(10.0, 2.832),
            None,
            "wider than the record: no window"
        );
        let tiny = w.scaled(1e-9, 2.832).unwrap();
        assert!((tiny.width_s() - MIN_WIDTH_S).abs() < 1e-15);
        // A drag that pans: right shows earlier times.
        let shown = TimeWindow::new(1.0, 1.5).unwrap();
        let q = FRAME.pan_drag(shown, 300.0, 400.0, 2.832);
        assert!((q.start_s - 0.5).abs() < 1e-12, "{q:?}");
    }

    #[test]
    fn a_window_travels_as_text_and_bad_text_says_why() {
        let w = TimeWindow::parse("0,0.15").unwrap();
        assert_eq!((w.start_s, w.end_s), (0.0, 0.15));
        assert_eq!(TimeWindow::parse(&w.to_param()), Ok(w));
        assert_eq!(
            TimeWindow::new(0.012_345_678, 0.5).unwrap().to_param(),
            "0.012346,0.5"
        );
        for bad in ["0.2", "a,b", "0.3,0.1", "-1,2", "0,1e-6", "0,inf"] {
            let e = TimeWindow::parse(bad).unwrap_err().to_string();
            assert!(e.contains("zoom_s"), "{bad}: {e}");
        }
        // Clipping to a plot's record.
        assert_eq!(w.clip(0.0, 1.0), Some((0.0, 0.15)));
        assert_eq!(TimeWindow::new(2.0, 2.5).unwrap().clip(0.0, 1.0), None);
    }

    #[test]
    fn a_window_is_trimmed_to_a_shorter_record() {
        let w = TimeWindow::new(0.5, 1.5).unwrap();
        assert_eq!(trimmed(w, 2.832), Some(w));
        assert_eq!(trimmed(w, 1.0), TimeWindow::new(0.5, 1.0).ok());
        assert_eq!(trimmed(w, 0.4), None, "misses the record");
        assert_eq!(
            trimmed(TimeWindow::new(0.0, 1.5).unwrap(), 1.2),
            None,
            "covers it all"
        );
    }

    #[test]
    fn the_keys_zoom_pan_and_reset() {
        let whole = (0.0, 2.832);
        let zin = after_key("+", None, whole, 2.832).unwrap().unwrap();
        assert!((zin.start_s - 0.708).abs() < 1e-12 && (zin.end_s - 2.124).abs() < 1e-12);
        let right = after_key("ArrowRight", Some(zin), whole, 2.832)
            .unwrap()
            .unwrap();
        assert!((right.start_s - 1.062).abs() < 1e-12);
        assert_eq!(after_key("-", Some(zin), whole, 2.832), Some(None));
        assert_eq!(after_key("0", Some(zin), whole, 2.832), Some(None));
        // Without a window, panning does nothing (but is taken), and other keys pass.
        assert_eq!(after_key("ArrowLeft", None, whole, 2.832), Some(None));
        assert_eq!(after_key("a", Some(zin), whole, 2.832), None);
        assert_eq!(after_key("Tab", None, whole, 2.832), None);
    }
}
