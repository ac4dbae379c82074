//! The compensator's modes against the measured excitations, each labelled, none overlapping.

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::kit::labels::{place_labels, LabelBox, Rect, Search};
use crate::kit::table::*;
use crate::kit::*;
use crate::kit::{BLUE, GREEN, RED};
use physics::resonance::{Source, Verdict};
use study::results::Results;

/// An excitation's marker on the mode plot.
pub(crate) struct Marker {
    /// Index in [`Results::excitations`].
    excitation: usize,
    /// Where it is drawn: (f [Hz], harmonic [-]).
    at: (f64, f64),
    /// Its centre [px, in the root area].
    px: (i32, i32),
    /// The box it covers [px].
    rect: Rect,
    /// Its fill.
    style: ShapeStyle,
}

/// A label of the mode plot before it is placed.
pub(crate) struct PlotLabel {
    /// Its text.
    text: String,
    /// Its font and colour.
    font: TextStyle<'static>,
    /// The point it belongs to [px, in the root area].
    anchor: (i32, i32),
    /// How it looks for room.
    search: Search,
}

/// (4) Compensator modes against the excitations and their harmonics, with the margin band.
pub(super) fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    r: &Results,
    st: &Style,
) -> Result<Drawn, PlotError> {
    root.fill(&WHITE).map_err(err)?;
    let fs: Vec<f64> = r
        .excitations
        .iter()
        .map(|e| e.frequency_hz)
        .chain(r.modes.iter().map(|m| m.frequency_hz))
        .filter(|f| *f > 0.0)
        .collect();
    let (lo, hi) = fs
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &f| (a.min(f), b.max(f)));
    let (lo, hi) = if lo.is_finite() {
        (lo / 2.0, hi * 2.0)
    } else {
        (0.1, 1e4)
    };
    let entries = [
        ("mode (B bending, A axial, T torsion)", RED),
        ("block natural frequency", GREEN),
        ("analysed peak, harmonic (measured lines only)", BLUE),
        ("raw peak (paper)", INK),
    ];
    let caption = format!(
        "Excitations against compensator modes (±{:.0} % band)",
        r.scenario.resonance_margin_percent
    );
    // The mode lines span the plot's width, so the legend gets a band of its own above
    // the harmonics (and the mode labels hang from the lines' tops, beside it).
    let cap_font = caption_font(root, &caption, 13.0, st);
    let plot_h = plot_height(root, &caption, &cap_font, st.px(8.0), x_area(st))?;
    let top = legend_room(root, &entries, (0.0, 5.0), plot_h, st)?;
    let mut chart = ChartBuilder::on(root)
        .margin(st.px(8.0))
        .caption(&caption, cap_font.clone())
        .x_label_area_size(x_area(st))
        .y_label_area_size(y_area(root, (0.0, 5.0), st)?)
        .build_cartesian_2d((lo..hi).log_scale(), 0.0..top)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("f [Hz] (log)")
        .y_desc("harmonic")
        .y_labels(6)
        // No harmonic numbers in the legend's band.
        .y_label_formatter(&|v| {
            if *v <= 5.0 + 1e-9 {
                ticks::Ticks::new(0.0, 5.0).label(*v)
            } else {
                String::new()
            }
        })
        .label_style(st.font(TICK_PT))
        .axis_desc_style(st.font(AXIS_TITLE_PT))
        .light_line_style(WHITE.mix(0.0))
        .draw()
        .map_err(err)?;
    let band = r.scenario.resonance_margin_percent / 100.0;
    let resonant = |i: usize| {
        r.resonance
            .iter()
            .any(|row| row.excitation_index == i && row.verdict == Verdict::Resonant)
    };
    // Everything is placed in `root`'s pixels: the plotting area, the legend, the
    // markers and the labels, so that no label covers another, the legend or a marker,
    // or leaves the plotting area.
    let base = root.get_base_pixel();
    let to_root = |(x, y): (i32, i32)| (x.saturating_sub(base.0), y.saturating_sub(base.1));
    let (px, py) = chart.plotting_area().get_pixel_range();
    let area = Rect::from_ranges(px, py).shift(-base.0, -base.1);
    let area_px = (area.x0..area.x1, area.y0..area.y1);
    let legend_box = legend_rect(root, &area_px, &entries, None, Corner::UpperLeft, st)?;
    let on_axis = |f: f64| f > 0.0 && f.is_finite();
    let radius = st.px(4.5);
    let r_px = radius as i32;
    let markers: Vec<Marker> = r
        .excitations
        .iter()
        .enumerate()
        .filter(|(_, e)| on_axis(e.frequency_hz))
        .map(|(i, e)| {
            let (y, c) = match e.source {
                Source::RawPeak => (0.5, INK),
                Source::BlockNatural => (1.0, GREEN),
                Source::AnalysedPeak { .. } => (f64::from(e.harmonic), BLUE),
            };
            let style = if resonant(i) {
                RED.filled()
            } else {
                c.filled()
            };
            let at = (e.frequency_hz, y);
            let px = to_root(chart.backend_coord(&at));
            Marker {
                excitation: i,
                at,
                px,
                rect: Rect::around(px, r_px),
                style,
            }
        })
        .collect();
    // The labels, in order of priority: the modes, the resonant excitations, the rest.
    let mode_font = st.font(10.0).color(&RED);
    let value_font = st.font(10.0);
    let mut labels: Vec<PlotLabel> = Vec::new();
    for m in r.modes.iter().filter(|m| on_axis(m.frequency_hz)) {
        let kind = match m.kind {
            ModeKind::Bending => "B",
            ModeKind::Axial => "A",
            ModeKind::Torsion => "T",
            ModeKind::Ovalling => "O",
        };
        let x = to_root(chart.backend_coord(&(m.frequency_hz, 5.0))).0;
        labels.push(PlotLabel {
            text: format!("{kind}{}", m.order),
            font: mode_font.clone(),
            anchor: (x, area.y0),
            search: Search::Below,
        });
    }
    let mut valued: Vec<&Marker> = markers
        .iter()
        .filter(|m| r.excitations[m.excitation].harmonic == 1 || resonant(m.excitation))
        .collect();
    valued.sort_by_key(|m| !resonant(m.excitation));
    for m in valued {
        let e = &r.excitations[m.excitation];
        labels.push(PlotLabel {
            text: format!("{} {:.3} Hz", e.label, e.frequency_hz),
            font: value_font.clone(),
            anchor: m.px,
            search: Search::Beside,
        });
    }
    let mut items = Vec::with_capacity(labels.len());
    for l in &labels {
        let (offset, max_rows) = match l.search {
            Search::Below => (st.px(3.0) as i32, u32::MAX),
            Search::Beside => (r_px + st.px(3.0) as i32, 3),
        };
        items.push(LabelBox {
            anchor: l.anchor,
            size: root.estimate_text_size(&l.text, &l.font).map_err(err)?,
            offset,
            spacing: st.px(2.0) as i32,
            search: l.search,
            max_rows,
        });
    }
    let mut avoid: Vec<Rect> = markers.iter().map(|m| m.rect).collect();
    avoid.push(legend_box);
    let mut layout = place_labels(&items, area, &avoid);
    // Labels left out are counted in a note on the legend's last line: the labels are
    // placed again around the legend with that line (sized for the longest count).
    let mut note = None;
    if layout.dropped() > 0 {
        let widest = left_out_note(items.len().max(2));
        let noted = legend_rect(
            root,
            &area_px,
            &entries,
            Some(&widest),
            Corner::UpperLeft,
            st,
        )?;
        if let Some(last) = avoid.last_mut() {
            *last = noted;
        }
        layout = place_labels(&items, area, &avoid);
        note = (layout.dropped() > 0).then(|| left_out_note(layout.dropped()));
    }
    for m in &r.modes {
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [
                    (m.frequency_hz * (1.0 - band), 0.0),
                    (m.frequency_hz * (1.0 + band), 5.0),
                ],
                RED.mix(0.1).filled(),
            )))
            .map_err(err)?;
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(m.frequency_hz, 0.0), (m.frequency_hz, 5.0)],
                st.line(RED, 1.0),
            )))
            .map_err(err)?;
    }
    // A label moved off its marker's row gets a leader, drawn under the markers.
    for (l, placed) in labels.iter().zip(&layout.boxes) {
        if let (Search::Beside, Some(p)) = (l.search, placed) {
            if p.displaced {
                root.draw(&PathElement::new(
                    vec![l.anchor, p.rect.nearest(l.anchor)],
                    GREY.stroke_width(1),
                ))
                .map_err(err)?;
            }
        }
    }
    for m in &markers {
        chart
            .draw_series(std::iter::once(Circle::new(m.at, radius, m.style)))
            .map_err(err)?;
    }
    // Without a note the legend is no larger than the box the labels kept clear of.
    legend_noted(
        root,
        area_px,
        &entries,
        note.as_deref(),
        Corner::UpperLeft,
        st,
    )?;
    let top_left = Pos::new(HPos::Left, VPos::Top);
    for (l, placed) in labels.iter().zip(&layout.boxes) {
        if let Some(p) = placed {
            root.draw(&Text::new(
                l.text.clone(),
                (p.rect.x0, p.rect.y0),
                l.font.clone().pos(top_left),
            ))
            .map_err(err)?;
        }
    }
    done(root)
}

/// The figure's text alternative: one sentence with the numbers that matter.
pub(super) fn summary(r: &Results) -> String {
    {
        let resonant = r
            .resonance
            .iter()
            .filter(|row| row.verdict == physics::resonance::Verdict::Resonant)
            .count();
        format!(
                "{} excitation(s) against {} mode(s) of the compensator (first at {}); {resonant} pair(s) within the resonance margin.",
                r.excitations.len(),
                r.modes.len(),
                r.modes.first().map_or("–".into(), |m| format!("{:.1} Hz, {}", m.frequency_hz, m.kind))
            )
    }
}

/// The figure's data as a small table.
pub(super) fn table(r: &Results) -> DataTable {
    DataTable {
        headers: vec![
            "excitation".into(),
            "f [Hz]".into(),
            "mode".into(),
            "mode f [Hz]".into(),
            "margin [%]".into(),
            "verdict".into(),
        ],
        rows: r
            .resonance
            .iter()
            .map(|row| {
                vec![
                    row.excitation.clone(),
                    num(row.excitation_hz),
                    format!("{} {}", row.mode_kind, row.mode_index),
                    num(row.mode_hz),
                    num(row.margin_percent),
                    format!("{:?}", row.verdict).to_lowercase(),
                ]
            })
            .collect(),
    }
}
