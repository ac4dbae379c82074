//! Legends drawn in pixel space, sized with the backend's own text measurement, in the
//! corner of the plot where they cover no drawn data.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::labels::Rect;
use super::{err, PlotError, Style, GREY};
use super::{HPos, Pos, VPos};

/// Corner of the plotting area for a legend.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Corner {
    UpperLeft,
    UpperRight,
    LowerLeft,
    LowerRight,
}

impl Corner {
    /// The corners in the order a legend tries them after its preferred one.
    const ALL: [Corner; 4] = [
        Corner::UpperRight,
        Corner::UpperLeft,
        Corner::LowerRight,
        Corner::LowerLeft,
    ];
}

/// What a plot drew, in its root area's pixels [px]: the lines and markers a legend
/// keeps clear of.
#[derive(Debug, Default)]
pub(crate) struct Ink {
    lines: Vec<Vec<(i32, i32)>>,
    marks: Vec<Rect>,
}

impl Ink {
    /// A polyline [px, in the root area].
    pub(crate) fn line(&mut self, px: Vec<(i32, i32)>) {
        self.lines.push(px);
    }

    /// A marker's box [px, in the root area].
    pub(crate) fn mark(&mut self, r: Rect) {
        self.marks.push(r);
    }

    /// The polyline a chart draws through `pts`.
    pub(crate) fn add<DB, X, Y>(
        &mut self,
        root: &DrawingArea<DB, Shift>,
        chart: &ChartContext<'_, DB, Cartesian2d<X, Y>>,
        pts: &[(f64, f64)],
    ) where
        DB: DrawingBackend,
        X: Ranged<ValueType = f64>,
        Y: Ranged<ValueType = f64>,
    {
        self.line(super::path::pixels(root, chart, pts));
    }

    /// How many of the drawn lines and markers pass through `r`.
    pub(crate) fn hits(&self, r: &Rect) -> usize {
        let f = |p: (i32, i32)| (f64::from(p.0), f64::from(p.1));
        let lines = self
            .lines
            .iter()
            .filter(|l| match l.as_slice() {
                [p] => crosses(f(*p), f(*p), r),
                _ => l.windows(2).any(|w| crosses(f(w[0]), f(w[1]), r)),
            })
            .count();
        lines + self.marks.iter().filter(|m| m.overlaps(r)).count()
    }
}

/// Whether the segment `a`–`b` [px] meets the box `r` (Liang–Barsky clipping).
fn crosses(a: (f64, f64), b: (f64, f64), r: &Rect) -> bool {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    let edges = [
        (-dx, a.0 - f64::from(r.x0)),
        (dx, f64::from(r.x1) - a.0),
        (-dy, a.1 - f64::from(r.y0)),
        (dy, f64::from(r.y1) - a.1),
    ];
    for (p, q) in edges {
        if p == 0.0 {
            if q < 0.0 {
                return false;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
            if t0 > t1 {
                return false;
            }
        }
    }
    true
}

/// The corner of `plot` where the legend for `entries` (and `note`) covers the least
/// of what `ink` holds: `prefer` if it covers nothing, else the first corner that
/// covers nothing, else the one that covers least.
pub(crate) fn clear_corner<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    plot: &(std::ops::Range<i32>, std::ops::Range<i32>),
    entries: &[(&str, RGBColor)],
    note: Option<&str>,
    ink: &Ink,
    prefer: Corner,
    st: &Style,
) -> Result<Corner, PlotError> {
    Ok(corner_and_hits(root, plot, entries, note, ink, prefer, st)?.0)
}

/// [`clear_corner`]'s pick and how many lines and markers its box still covers (0: a
/// clear corner).
pub(crate) fn corner_and_hits<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    plot: &(std::ops::Range<i32>, std::ops::Range<i32>),
    entries: &[(&str, RGBColor)],
    note: Option<&str>,
    ink: &Ink,
    prefer: Corner,
    st: &Style,
) -> Result<(Corner, usize), PlotError> {
    let mut best = (prefer, usize::MAX);
    for c in std::iter::once(prefer).chain(Corner::ALL.into_iter().filter(|c| *c != prefer)) {
        let hits = ink.hits(&legend_rect(root, plot, entries, note, c, st)?.inflate(2));
        if hits == 0 {
            return Ok((c, 0));
        }
        if hits < best.1 {
            best = (c, hits);
        }
    }
    Ok(best)
}

/// A [`legend`] in the corner [`clear_corner`] picks; returns its box [px].
pub(crate) fn legend_clear<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    plot: (std::ops::Range<i32>, std::ops::Range<i32>),
    entries: &[(&str, RGBColor)],
    ink: &Ink,
    st: &Style,
) -> Result<Rect, PlotError> {
    let corner = clear_corner(root, &plot, entries, None, ink, Corner::UpperRight, st)?;
    legend(root, plot, entries, corner, st)
}

/// The box [px, in `root`'s coordinates] that [`legend_noted`] draws for `entries` (and
/// a `note` under them) in `corner` of `plot`: measured with the backend's own text
/// measurement, so that a plot can keep its labels out of the legend before drawing it.
pub(crate) fn legend_rect<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    plot: &(std::ops::Range<i32>, std::ops::Range<i32>),
    entries: &[(&str, RGBColor)],
    note: Option<&str>,
    corner: Corner,
    st: &Style,
) -> Result<Rect, PlotError> {
    let fit = legend_fit(root, plot, entries, note, st)?;
    legend_box(root, plot, entries, note, corner, &fit)
}

/// Smallest share of its type a legend is shrunk to so that it fits its plot.
pub(crate) const LEGEND_MIN_SHRINK: f64 = 0.6;

/// The style a legend is drawn in: `st`, its type and spacing made smaller (to
/// [`LEGEND_MIN_SHRINK`] at most) where the legend would be wider than the plot — on a
/// phone, or in presentation mode.
pub(crate) fn legend_fit<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    plot: &(std::ops::Range<i32>, std::ops::Range<i32>),
    entries: &[(&str, RGBColor)],
    note: Option<&str>,
    st: &Style,
) -> Result<Style, PlotError> {
    let natural = legend_box(root, plot, entries, note, Corner::UpperLeft, st)?;
    let width = natural.x1 - natural.x0;
    let room = plot.0.end - plot.0.start - 2 * st.px(6.0) as i32;
    if width <= room || width <= 0 || room <= 0 {
        return Ok(*st);
    }
    let shrink = (f64::from(room) / f64::from(width)).max(LEGEND_MIN_SHRINK);
    Ok(Style {
        scale: st.scale * shrink,
        ..*st
    })
}

/// [`legend_rect`] in style `st` as given (no fitting).
pub(crate) fn legend_box<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    plot: &(std::ops::Range<i32>, std::ops::Range<i32>),
    entries: &[(&str, RGBColor)],
    note: Option<&str>,
    corner: Corner,
    st: &Style,
) -> Result<Rect, PlotError> {
    let font = st.font(11.0);
    let pad = st.px(6.0) as i32;
    let swatch = st.px(16.0) as i32;
    let line_h = st.px(15.0) as i32;
    let mut w = 0i32;
    for (name, _) in entries {
        w = w.max(root.estimate_text_size(name, &font).map_err(err)?.0 as i32);
    }
    let mut bw = w + swatch + 3 * pad;
    if let Some(note) = note {
        bw = bw.max(root.estimate_text_size(note, &font).map_err(err)?.0 as i32 + 2 * pad);
    }
    let lines = entries.len() + usize::from(note.is_some());
    let bh = line_h * lines as i32 + pad;
    let (left, right) = (plot.0.start + pad, plot.0.end - pad - bw);
    let (top, bottom) = (plot.1.start + pad, plot.1.end - pad - bh);
    let (x0, y0) = match corner {
        Corner::UpperLeft => (left, top),
        Corner::UpperRight => (right, top),
        Corner::LowerLeft => (left, bottom),
        Corner::LowerRight => (right, bottom),
    };
    Ok(Rect::at(x0, y0, bw, bh))
}

/// A legend drawn in pixel space, sized with the backend's own text measurement (so a
/// canvas backend never falls back to plotters' DOM-based font layout); returns its
/// box [px].
pub(crate) fn legend<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    plot: (std::ops::Range<i32>, std::ops::Range<i32>),
    entries: &[(&str, RGBColor)],
    corner: Corner,
    st: &Style,
) -> Result<Rect, PlotError> {
    legend_noted(root, plot, entries, None, corner, st)
}

/// A [`legend`] with a `note` on a line of its own under the entries, in the box
/// [`legend_rect`] gives; returns that box [px].
pub(crate) fn legend_noted<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    plot: (std::ops::Range<i32>, std::ops::Range<i32>),
    entries: &[(&str, RGBColor)],
    note: Option<&str>,
    corner: Corner,
    st: &Style,
) -> Result<Rect, PlotError> {
    let st = &legend_fit(root, &plot, entries, note, st)?;
    let rect = legend_box(root, &plot, entries, note, corner, st)?;
    let font = st.font(11.0);
    let pad = st.px(6.0) as i32;
    let swatch = st.px(16.0) as i32;
    let line_h = st.px(15.0) as i32;
    let (x0, y0, x1, y1) = (rect.x0, rect.y0, rect.x1, rect.y1);
    root.draw(&Rectangle::new(
        [(x0, y0), (x1, y1)],
        WHITE.mix(0.85).filled(),
    ))
    .map_err(err)?;
    root.draw(&Rectangle::new([(x0, y0), (x1, y1)], GREY.stroke_width(1)))
        .map_err(err)?;
    let middle = |i: usize| y0 + pad / 2 + line_h * i as i32 + line_h / 2;
    let left_centre = font.clone().pos(Pos::new(HPos::Left, VPos::Center));
    for (i, (name, c)) in entries.iter().enumerate() {
        let y = middle(i);
        root.draw(&PathElement::new(
            vec![(x0 + pad, y), (x0 + pad + swatch, y)],
            c.stroke_width(st.px(2.0)),
        ))
        .map_err(err)?;
        root.draw(&Text::new(
            name.to_string(),
            (x0 + 2 * pad + swatch, y),
            left_centre.clone(),
        ))
        .map_err(err)?;
    }
    if let Some(note) = note {
        root.draw(&Text::new(
            note.to_owned(),
            (x0 + pad, middle(entries.len())),
            left_centre,
        ))
        .map_err(err)?;
    }
    Ok(rect)
}

/// The height [px] of the plotting area a `ChartBuilder` leaves on `area` with
/// `margin` on every side, a `caption` in `font` above and an x label area of
/// `x_area` below: plotters' own layout, in which a caption takes its text's height
/// and twice min(height / 2, 5) px of padding.
pub(crate) fn plot_height<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    caption: &str,
    font: &TextStyle<'_>,
    margin: u32,
    x_area: u32,
) -> Result<i32, PlotError> {
    let (_, text_h) = area.estimate_text_size(caption, font).map_err(err)?;
    let caption_h = text_h + 2 * (text_h / 2).min(5);
    let h = area.dim_in_pixel().1;
    Ok(h as i32 - 2 * margin as i32 - caption_h as i32 - x_area as i32)
}

/// The top of a y axis over [`lo`, `hi`] raised so that a legend `entries` tall (in
/// an upper corner of a plot `plot_h` px high) sits above every value up to `hi`:
/// for a time plot whose data fill its width, the legend gets a band of its own.
pub(crate) fn legend_room<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    entries: &[(&str, RGBColor)],
    (lo, hi): (f64, f64),
    plot_h: i32,
    st: &Style,
) -> Result<f64, PlotError> {
    let plot = (0..10_000, 0..plot_h.max(1));
    let r = legend_rect(root, &plot, entries, None, Corner::UpperRight, st)?;
    let need = f64::from(r.y1 + st.px(4.0) as i32);
    let f = (need / f64::from(plot_h.max(1))).min(0.6);
    Ok(hi + (hi - lo) * f / (1.0 - f))
}
