//! Label placement in pixel space, apart from any drawing backend.
//!
//! A plot measures each label's text with its backend, says where the label belongs
//! (its anchor) and how it may move, and [`place_labels`] returns boxes that
//!
//! * never overlap each other (nor come closer than the label's spacing),
//! * lie inside the bounds (the plotting area),
//! * never overlap a box to avoid (the legend, the data markers, a note).
//!
//! Labels are placed greedily in the order given (the first has the first choice of
//! room); a label with no room left is dropped, and the caller says how many were.
//! Coordinates are pixels [px], x to the right and y down, as plotters' backends use.

/// An axis-aligned box [px]: x in [`x0`, `x1`), y in [`y0`, `y1`) (y down).
///
/// [`x0`]: Rect::x0
/// [`x1`]: Rect::x1
/// [`y0`]: Rect::y0
/// [`y1`]: Rect::y1
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Rect {
    /// Left edge [px].
    pub x0: i32,
    /// Top edge [px].
    pub y0: i32,
    /// Right edge [px] (exclusive).
    pub x1: i32,
    /// Bottom edge [px] (exclusive).
    pub y1: i32,
}

impl Rect {
    /// The box with corners (`x0`, `y0`) and (`x1`, `y1`) [px], in either order.
    pub fn new(x0: i32, y0: i32, x1: i32, y1: i32) -> Self {
        Rect {
            x0: x0.min(x1),
            y0: y0.min(y1),
            x1: x0.max(x1),
            y1: y0.max(y1),
        }
    }

    /// The box of width `w` and height `h` [px] whose top-left corner is (`x`, `y`).
    pub fn at(x: i32, y: i32, w: i32, h: i32) -> Self {
        Rect::new(x, y, x.saturating_add(w), y.saturating_add(h))
    }

    /// The box of the pixels within `r` [px] of the pixel `c` [px] (a marker's).
    pub fn around(c: (i32, i32), r: i32) -> Self {
        Rect::new(
            c.0.saturating_sub(r),
            c.1.saturating_sub(r),
            c.0.saturating_add(r).saturating_add(1),
            c.1.saturating_add(r).saturating_add(1),
        )
    }

    /// The box of a drawing area's pixel ranges (as plotters' `get_pixel_range`).
    pub fn from_ranges(x: std::ops::Range<i32>, y: std::ops::Range<i32>) -> Self {
        Rect::new(x.start, y.start, x.end, y.end)
    }

    /// Height [px].
    pub fn height(&self) -> i32 {
        self.y1.saturating_sub(self.y0)
    }

    /// Whether the two boxes share any area (boxes that only touch do not).
    pub fn overlaps(&self, o: &Rect) -> bool {
        self.x0 < o.x1 && o.x0 < self.x1 && self.y0 < o.y1 && o.y0 < self.y1
    }

    /// Whether `o` lies wholly inside this box.
    pub fn contains(&self, o: &Rect) -> bool {
        self.x0 <= o.x0 && o.x1 <= self.x1 && self.y0 <= o.y0 && o.y1 <= self.y1
    }

    /// The box grown by `d` [px] on every side (shrunk for a negative `d`).
    pub fn inflate(&self, d: i32) -> Self {
        Rect::new(
            self.x0.saturating_sub(d),
            self.y0.saturating_sub(d),
            self.x1.saturating_add(d),
            self.y1.saturating_add(d),
        )
    }

    /// The box shifted by (`dx`, `dy`) [px].
    pub fn shift(&self, dx: i32, dy: i32) -> Self {
        Rect::new(
            self.x0.saturating_add(dx),
            self.y0.saturating_add(dy),
            self.x1.saturating_add(dx),
            self.y1.saturating_add(dy),
        )
    }

    /// The point of the box nearest to `p` [px] (`p` itself if it lies inside).
    pub fn nearest(&self, p: (i32, i32)) -> (i32, i32) {
        (
            p.0.clamp(self.x0, self.x1.max(self.x0)),
            p.1.clamp(self.y0, self.y1.max(self.y0)),
        )
    }
}

/// Where a label looks for room, in order of preference.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Search {
    /// A value label beside a point (an excitation's marker): right of the point,
    /// centred on it; then left of it; then one row up, one row down, two up, …
    Beside,
    /// A label hanging from the top of a vertical line (a mode's): right of the line,
    /// its top `offset` below the anchor; then left of the line; then one row further
    /// down, and so on, stacking in rows under the top of the plot.
    Below,
}

/// One label to place.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct LabelBox {
    /// The point the label belongs to [px].
    pub anchor: (i32, i32),
    /// The measured size of its text, width and height [px].
    pub size: (u32, u32),
    /// Distance [px] between the anchor and the label's near edge.
    pub offset: i32,
    /// Clearance [px] the label keeps from every other label and from the boxes to avoid.
    pub spacing: i32,
    /// How it may move.
    pub search: Search,
    /// Most rows [px: rows of the label's height plus spacing] it may move from its
    /// preferred row (in either direction for [`Search::Beside`]).
    pub max_rows: u32,
}

/// Where a label went.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Placed {
    /// Its box [px]; the text's top-left corner is (`rect.x0`, `rect.y0`).
    pub rect: Rect,
    /// Whether it left its preferred row (the plot may draw a leader to the anchor).
    pub displaced: bool,
}

/// The outcome of [`place_labels`]: one entry per label, in the order given.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub(crate) struct Layout {
    /// `Some` box for a placed label, `None` for one that found no room.
    pub boxes: Vec<Option<Placed>>,
}

impl Layout {
    /// How many labels found no room.
    pub fn dropped(&self) -> usize {
        self.boxes.iter().filter(|b| b.is_none()).count()
    }
}

/// The candidate boxes of `item` in order of preference (a bounded list: at most
/// two per row, and no more rows than fit in `bounds` or `item.max_rows`).
fn candidates(item: &LabelBox, bounds: &Rect) -> Vec<(Rect, bool)> {
    // Empty or absurd sizes stay finite; a label wider than the bounds is dropped.
    let w = i32::try_from(item.size.0).unwrap_or(i32::MAX).max(1);
    let h = i32::try_from(item.size.1).unwrap_or(i32::MAX).max(1);
    let (ax, ay) = item.anchor;
    let step = h.saturating_add(item.spacing.max(0)).max(1);
    let fit = u32::try_from(bounds.height() / step)
        .unwrap_or(0)
        .saturating_add(1);
    let rows = item.max_rows.min(fit);
    let right = ax.saturating_add(item.offset);
    let left = ax.saturating_sub(item.offset).saturating_sub(w);
    let (top, shifts): (i32, Vec<i64>) = match item.search {
        Search::Beside => (
            ay.saturating_sub(h / 2),
            std::iter::once(0)
                .chain((1..=i64::from(rows)).flat_map(|k| [-k, k]))
                .collect(),
        ),
        Search::Below => (
            ay.saturating_add(item.offset),
            (0..=i64::from(rows)).collect(),
        ),
    };
    let mut out = Vec::with_capacity(2 * shifts.len());
    for k in shifts {
        let dy = i32::try_from(k.saturating_mul(i64::from(step))).unwrap_or(i32::MAX);
        let y = top.saturating_add(dy);
        for x in [right, left] {
            out.push((Rect::at(x, y, w, h), k != 0));
        }
    }
    out
}

/// Places `items` (greedily, in order) inside `bounds` [px], clear of each other and
/// of every box in `avoid` [px].
///
/// Each label tries its preferred position, then the mirror image on the other side of
/// its anchor, then rows further away (see [`Search`]); a label for which nothing fits
/// is left out (`None` in the returned [`Layout`]). Never panics, whatever the numbers.
pub(crate) fn place_labels(items: &[LabelBox], bounds: Rect, avoid: &[Rect]) -> Layout {
    let mut taken: Vec<Rect> = Vec::with_capacity(items.len());
    let boxes = items
        .iter()
        .map(|item| {
            let free = |r: &Rect| {
                let clear = r.inflate(item.spacing.max(0));
                bounds.contains(r)
                    && !avoid.iter().any(|a| a.overlaps(&clear))
                    && !taken.iter().any(|t| t.overlaps(&clear))
            };
            let found = candidates(item, &bounds)
                .into_iter()
                .find(|(r, _)| free(r))
                .map(|(rect, displaced)| Placed { rect, displaced });
            if let Some(p) = found {
                taken.push(p.rect);
            }
            found
        })
        .collect();
    Layout { boxes }
}

/// `text` in lines that each `fits`: broken between words, and inside a word only where
/// the word alone is too wide for a line (cut where the next character would not fit;
/// a line keeps at least one character).
pub(crate) fn wrap(text: &str, fits: impl Fn(&str) -> bool) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    for word in text.split_whitespace() {
        if let Some(line) = lines.last_mut() {
            let joined = format!("{line} {word}");
            if fits(&joined) {
                *line = joined;
                continue;
            }
        }
        let mut piece = String::new();
        for c in word.chars() {
            piece.push(c);
            if piece.chars().count() > 1 && !fits(&piece) {
                piece.pop();
                lines.push(std::mem::take(&mut piece));
                piece.push(c);
            }
        }
        lines.push(piece);
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::*;

    fn label(anchor: (i32, i32), w: u32, search: Search) -> LabelBox {
        LabelBox {
            anchor,
            size: (w, 10),
            offset: 4,
            spacing: 2,
            search,
            max_rows: 100,
        }
    }

    /// The placed boxes, after checking what every layout must satisfy: one entry per
    /// label, no two boxes overlapping, each inside the bounds and clear of `avoid`.
    fn checked(items: &[LabelBox], bounds: Rect, avoid: &[Rect]) -> (Vec<Rect>, usize) {
        let layout = place_labels(items, bounds, avoid);
        assert_eq!(layout.boxes.len(), items.len());
        let placed: Vec<Rect> = layout.boxes.iter().flatten().map(|p| p.rect).collect();
        for (i, a) in placed.iter().enumerate() {
            assert!(bounds.contains(a), "{a:?} leaves {bounds:?}");
            for b in avoid {
                assert!(!a.overlaps(b), "{a:?} covers {b:?}");
            }
            for b in &placed[i + 1..] {
                assert!(!a.overlaps(b), "{a:?} overlaps {b:?}");
            }
        }
        for (item, p) in items.iter().zip(&layout.boxes) {
            if let Some(p) = p {
                assert_eq!(
                    (p.rect.x1 - p.rect.x0, p.rect.height()),
                    (item.size.0.max(1) as i32, item.size.1.max(1) as i32),
                    "a placed box keeps its text's size"
                );
            }
        }
        assert_eq!(placed.len() + layout.dropped(), items.len());
        (placed, layout.dropped())
    }

    #[test]
    fn a_label_with_room_takes_its_preferred_place() {
        let bounds = Rect::new(0, 0, 400, 200);
        let layout = place_labels(&[label((100, 50), 40, Search::Beside)], bounds, &[]);
        let p = layout.boxes[0].unwrap();
        assert_eq!(p.rect, Rect::at(104, 45, 40, 10));
        assert!(!p.displaced);
        let layout = place_labels(&[label((100, 0), 20, Search::Below)], bounds, &[]);
        assert_eq!(layout.boxes[0].unwrap().rect, Rect::at(104, 4, 20, 10));
    }

    #[test]
    fn many_labels_at_one_anchor_stack_without_overlap_and_the_rest_are_counted() {
        let bounds = Rect::new(0, 0, 300, 100);
        for search in [Search::Beside, Search::Below] {
            let items = vec![label((150, 50), 60, search); 40];
            let (placed, dropped) = checked(&items, bounds, &[]);
            // Rows of 12 px: at most 8 in 100 px, two per row (right and left).
            assert!(placed.len() >= 6, "{search:?}: {}", placed.len());
            assert!(placed.len() <= 16, "{search:?}: {}", placed.len());
            assert_eq!(dropped, 40 - placed.len());
        }
        // The second label at an anchor flips to the left, the third moves a row.
        let layout = place_labels(&[label((150, 50), 60, Search::Beside); 3], bounds, &[]);
        let b: Vec<Placed> = layout.boxes.iter().flatten().copied().collect();
        assert!(b[1].rect.x1 <= 150 && !b[1].displaced);
        assert!(b[2].rect.y1 <= b[0].rect.y0 && b[2].displaced);
    }

    #[test]
    fn labels_at_the_right_edge_flip_left_and_stay_in_bounds() {
        let bounds = Rect::new(40, 10, 400, 210);
        let items: Vec<LabelBox> = (0..6)
            .map(|i| label((395 - 3 * i, 100 + 5 * i), 120, Search::Beside))
            .chain((0..6).map(|i| label((398 - 4 * i, 10), 18, Search::Below)))
            .collect();
        let (placed, dropped) = checked(&items, bounds, &[]);
        assert_eq!(dropped, 0);
        // Every label went left of its anchor: there is no room on the right.
        for (r, item) in placed.iter().zip(&items) {
            assert!(r.x1 <= item.anchor.0, "{r:?} {:?}", item.anchor);
        }
        // A label wider than the bounds has no place at all.
        let (_, dropped) = checked(&[label((200, 100), 500, Search::Beside)], bounds, &[]);
        assert_eq!(dropped, 1);
    }

    #[test]
    fn labels_under_the_legend_move_out_of_it() {
        let bounds = Rect::new(0, 0, 600, 300);
        let legend = Rect::new(6, 6, 260, 70);
        let items: Vec<LabelBox> = (0..12)
            .map(|i| label((20 + 20 * i, 0), 16, Search::Below))
            .chain((0..8).map(|i| label((30 + 25 * i, 30 + 5 * i), 90, Search::Beside)))
            .collect();
        let (placed, dropped) = checked(&items, bounds, &[legend]);
        assert!(placed.iter().all(|r| !r.overlaps(&legend)));
        // The mode labels find rows under the legend (there are enough of them).
        assert_eq!(dropped, 0);
        // Boxes to avoid that cover everything drop every label, and say so.
        let (placed, dropped) = checked(&items, bounds, &[bounds]);
        assert!(placed.is_empty() && dropped == items.len());
    }

    #[test]
    fn rows_are_limited_and_wild_numbers_do_not_panic() {
        let bounds = Rect::new(0, 0, 300, 300);
        let mut items = vec![label((100, 150), 40, Search::Beside); 9];
        for it in &mut items {
            it.max_rows = 1;
        }
        // Three rows (preferred, one up, one down), two sides: six fit, three are left out.
        let (placed, dropped) = checked(&items, bounds, &[]);
        assert_eq!((placed.len(), dropped), (6, 3));
        let wild = [
            label((i32::MAX, i32::MIN), u32::MAX, Search::Beside),
            label((i32::MIN, i32::MAX), 0, Search::Below),
            LabelBox {
                size: (0, 0),
                offset: i32::MIN,
                spacing: i32::MAX,
                max_rows: u32::MAX,
                ..label((0, 0), 1, Search::Beside)
            },
        ];
        checked(&wild, bounds, &[]);
        checked(&wild, Rect::new(0, 0, 0, 0), &[]);
    }

    #[test]
    fn text_wraps_between_words_and_cuts_only_a_word_too_wide_for_a_line() {
        let fits = |s: &str| s.chars().count() <= 10;
        assert_eq!(
            wrap("no data in this range", fits),
            ["no data in", "this range"]
        );
        let lines = wrap("a verylongwordthatdoesnotfit b", fits);
        assert_eq!(lines, ["a", "verylongwo", "rdthatdoes", "notfit b"]);
        assert!(lines.iter().all(|l| fits(l)));
        // Nothing fits: one character a line, nothing lost.
        assert_eq!(wrap("ab c", |_: &str| false), ["a", "b", "c"]);
        assert!(wrap("  ", fits).is_empty());
    }
}
