//! A drawing backend for tests that draws nothing and records what a figure drew:
//! its texts, rectangles, circles and paths, measuring text deterministically.

use super::labels::Rect;

/// What a [`Recorder`] saw, in the order drawn [px].
#[derive(Default)]
pub(crate) struct Record {
    /// Each text and the box it covers (from the recorder's own estimate and the
    /// text's anchor).
    pub(crate) texts: Vec<(String, Rect)>,
    /// Each rectangle, and whether it was filled white at 85 % (the legend's box).
    pub(crate) rects: Vec<(Rect, bool)>,
    /// The bounding box of each circle.
    pub(crate) circles: Vec<Rect>,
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
        self.log
            .borrow_mut()
            .rects
            .push((Rect::new(ul.0, ul.1, br.0, br.1), legend));
        Ok(())
    }
    fn draw_path<S: plotters_backend::BackendStyle, I: IntoIterator<Item = (i32, i32)>>(
        &mut self,
        _: I,
        _: &S,
    ) -> Result<(), Fault> {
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
        self.log
            .borrow_mut()
            .circles
            .push(Rect::new(c.0 - r, c.1 - r, c.0 + r, c.1 + r));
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
        let (w, h) = self.estimate_text_size(text, style)?;
        let (w, h) = (w as i32, h as i32);
        let a = style.anchor();
        let x = match a.h_pos {
            HPos::Left => pos.0,
            HPos::Center => pos.0 - w / 2,
            HPos::Right => pos.0 - w,
        };
        let y = match a.v_pos {
            VPos::Top => pos.1,
            VPos::Center => pos.1 - h / 2,
            VPos::Bottom => pos.1 - h,
        };
        self.log
            .borrow_mut()
            .texts
            .push((text.to_owned(), Rect::at(x, y, w, h)));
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
