//! A drawing backend for tests that draws nothing and records what a figure drew:
//! its texts, rectangles, circles and paths, measuring text deterministically.

use super::labels::Rect;

/// A text a [`Recorder`] saw.
pub(crate) struct Txt {
    /// The text.
    pub(crate) text: String,
    /// The box it covers [px] (from the recorder's own estimate, the text's anchor and
    /// its rotation).
    pub(crate) rect: Rect,
    /// Its font size [px].
    pub(crate) size: f64,
}

/// A path (a polyline) a [`Recorder`] saw.
pub(crate) struct Line {
    /// Its points [px].
    pub(crate) points: Vec<(i32, i32)>,
    /// Its colour.
    pub(crate) rgb: (u8, u8, u8),
    /// Its place in the drawing order (shared by every kind of element).
    pub(crate) seq: usize,
}

/// What a [`Recorder`] saw, in the order drawn [px].
#[derive(Default)]
pub(crate) struct Record {
    /// Each text.
    pub(crate) texts: Vec<Txt>,
    /// Each rectangle, whether it was filled white at 85 % (the legend's box), and its
    /// place in the drawing order.
    pub(crate) rects: Vec<(Rect, bool, usize)>,
    /// The bounding box of each circle, and its place in the drawing order.
    pub(crate) circles: Vec<(Rect, usize)>,
    /// Each path.
    pub(crate) lines: Vec<Line>,
    /// How many elements were drawn.
    pub(crate) seq: usize,
}

impl Record {
    fn next(&mut self) -> usize {
        self.seq += 1;
        self.seq
    }
}

/// A `DrawingBackend` that draws nothing and records texts, rectangles and circles,
/// measuring text deterministically: 0.6 × the font size per character, one font
/// size high.
pub(crate) struct Recorder {
    pub(crate) size: (u32, u32),
    pub(crate) log: std::rc::Rc<std::cell::RefCell<Record>>,
}

type Fault = plotters_backend::DrawingErrorKind<std::io::Error>;

impl plotters_backend::DrawingBackend for Recorder {
    type ErrorType = std::io::Error;
    fn get_size(&self) -> (u32, u32) {
        self.size
    }
    fn ensure_prepared(&mut self) -> Result<(), Fault> {
        Ok(())
    }
    fn present(&mut self) -> Result<(), Fault> {
        Ok(())
    }
    fn draw_pixel(
        &mut self,
        _: plotters_backend::BackendCoord,
        _: plotters_backend::BackendColor,
    ) -> Result<(), Fault> {
        Ok(())
    }
    fn draw_line<S: plotters_backend::BackendStyle>(
        &mut self,
        _: plotters_backend::BackendCoord,
        _: plotters_backend::BackendCoord,
        _: &S,
    ) -> Result<(), Fault> {
        Ok(())
    }
    fn draw_rect<S: plotters_backend::BackendStyle>(
        &mut self,
        ul: plotters_backend::BackendCoord,
        br: plotters_backend::BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), Fault> {
        let c = style.color();
        let legend = fill && c.rgb == (255, 255, 255) && (c.alpha - 0.85).abs() < 1e-9;
        let mut log = self.log.borrow_mut();
        let seq = log.next();
        log.rects
            .push((Rect::new(ul.0, ul.1, br.0, br.1), legend, seq));
        Ok(())
    }
    fn draw_path<S: plotters_backend::BackendStyle, I: IntoIterator<Item = (i32, i32)>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), Fault> {
        let mut log = self.log.borrow_mut();
        let seq = log.next();
        log.lines.push(Line {
            points: path.into_iter().collect(),
            rgb: style.color().rgb,
            seq,
        });
        Ok(())
    }
    fn draw_circle<S: plotters_backend::BackendStyle>(
        &mut self,
        c: plotters_backend::BackendCoord,
        radius: u32,
        _: &S,
        _: bool,
    ) -> Result<(), Fault> {
        let r = radius as i32;
        let mut log = self.log.borrow_mut();
        let seq = log.next();
        log.circles
            .push((Rect::new(c.0 - r, c.1 - r, c.0 + r, c.1 + r), seq));
        Ok(())
    }
    fn fill_polygon<S: plotters_backend::BackendStyle, I: IntoIterator<Item = (i32, i32)>>(
        &mut self,
        _: I,
        _: &S,
    ) -> Result<(), Fault> {
        Ok(())
    }
    fn draw_text<T: plotters_backend::BackendTextStyle>(
        &mut self,
        text: &str,
        style: &T,
        pos: plotters_backend::BackendCoord,
    ) -> Result<(), Fault> {
        use plotters_backend::text_anchor::{HPos, VPos};
        use plotters_backend::FontTransform;
        let (w, h) = self.estimate_text_size(text, style)?;
        let (w, h) = (w as i32, h as i32);
        let a = style.anchor();
        // The unrotated box relative to the anchor, then turned about it as the SVG
        // and canvas backends turn it (clockwise on the screen, y down).
        let dx = match a.h_pos {
            HPos::Left => 0,
            HPos::Center => -w / 2,
            HPos::Right => -w,
        };
        let dy = match a.v_pos {
            VPos::Top => 0,
            VPos::Center => -h / 2,
            VPos::Bottom => -h,
        };
        let (x0, y0, x1, y1) = (dx, dy, dx + w, dy + h);
        let (x0, y0, x1, y1) = match style.transform() {
            FontTransform::None => (x0, y0, x1, y1),
            FontTransform::Rotate90 => (-y1, x0, -y0, x1),
            FontTransform::Rotate180 => (-x1, -y1, -x0, -y0),
            FontTransform::Rotate270 => (y0, -x1, y1, -x0),
        };
        let mut log = self.log.borrow_mut();
        log.next();
        log.texts.push(Txt {
            text: text.to_owned(),
            rect: Rect::new(pos.0 + x0, pos.1 + y0, pos.0 + x1, pos.1 + y1),
            size: style.size(),
        });
        Ok(())
    }
    fn estimate_text_size<T: plotters_backend::BackendTextStyle>(
        &self,
        text: &str,
        style: &T,
    ) -> Result<(u32, u32), Fault> {
        let size = style.size();
        Ok((
            (0.6 * size * text.chars().count() as f64).ceil() as u32,
            size.ceil() as u32,
        ))
    }
}
