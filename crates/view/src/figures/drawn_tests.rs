//! What every figure of every preset draws, read off the recording backend: legends
//! over no data, axis titles clear of the tick labels, x–y curves within a pixel of
//! every sample.

use plotters::coord::ranged1d::Ranged;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use super::*;
use crate::kit::labels::Rect;
use crate::kit::path::distance;
use crate::kit::record::{Line, Record, Recorder};
use crate::kit::{AXIS_TITLE_PT, BLUE, GREEN, GREY, ORANGE, RED, TICK_PT};

/// The colours a figure draws its data in (lines and markers; axes, ticks and the
/// cursor are ink and black).
const DATA: [RGBColor; 5] = [BLUE, ORANGE, RED, GREEN, GREY];

fn is_data(rgb: (u8, u8, u8)) -> bool {
    DATA.iter().any(|c| (c.0, c.1, c.2) == rgb)
}

/// Draws `f` of `r` on a recorder of `size` [px]: the record and what the plot said.
fn record(f: Figure, r: &Results, size: (u32, u32)) -> (Record, Drawn) {
    record_styled(f, r, size, &Style::default())
}

/// [`record`] with style `st`.
fn record_styled(f: Figure, r: &Results, size: (u32, u32), st: &Style) -> (Record, Drawn) {
    let log = std::rc::Rc::new(std::cell::RefCell::new(Record::default()));
    let drawn = {
        let root = Recorder {
            size,
            log: log.clone(),
        }
        .into_drawing_area();
        f.draw(&root, r, st).unwrap()
    };
    (
        std::rc::Rc::try_unwrap(log).ok().unwrap().into_inner(),
        drawn,
    )
}

/// Whether the segment `a`–`b` [px] passes through the box `r`.
fn segment_hits(a: (i32, i32), b: (i32, i32), r: &Rect) -> bool {
    let inside = |x: f64, y: f64| {
        x >= f64::from(r.x0) && x < f64::from(r.x1) && y >= f64::from(r.y0) && y < f64::from(r.y1)
    };
    let (ax, ay, bx, by) = (
        f64::from(a.0),
        f64::from(a.1),
        f64::from(b.0),
        f64::from(b.1),
    );
    let steps = ((bx - ax).abs().max((by - ay).abs()) * 2.0).ceil().max(1.0) as usize;
    (0..=steps).any(|k| {
        let u = k as f64 / steps as f64;
        inside(ax + u * (bx - ax), ay + u * (by - ay))
    })
}

/// The faults of one drawn figure: a legend over a data line or marker drawn before
/// it, an axis title over a tick label.
fn faults_of(at: &str, rec: &Record) -> Vec<String> {
    let mut faults = Vec::new();
    for (legend, _, seq) in rec.rects.iter().filter(|x| x.1) {
        // The legend's own swatches are drawn after its box.
        let under = |s: usize| s < *seq;
        for l in rec.lines.iter().filter(|l| under(l.seq) && is_data(l.rgb)) {
            if let Some(w) = l
                .points
                .windows(2)
                .find(|w| segment_hits(w[0], w[1], legend))
            {
                faults.push(format!(
                    "{at}: the legend {legend:?} covers a line of {:?} at {:?}",
                    l.rgb, w
                ));
                break;
            }
        }
        for (c, _) in rec.circles.iter().filter(|c| under(c.1)) {
            if c.overlaps(legend) {
                faults.push(format!("{at}: the legend {legend:?} covers a marker {c:?}"));
                break;
            }
        }
    }
    let titles = rec
        .texts
        .iter()
        .filter(|t| (t.size - AXIS_TITLE_PT).abs() < 1e-9);
    for t in titles {
        for o in rec.texts.iter().filter(|o| (o.size - TICK_PT).abs() < 1e-9) {
            if t.rect.overlaps(&o.rect) {
                faults.push(format!(
                    "{at}: the axis title {:?} {:?} touches the label {:?} {:?}",
                    t.text, t.rect, o.text, o.rect
                ));
            }
        }
    }
    faults
}

/// Every preset's results, by name.
fn presets() -> Vec<(&'static str, Results)> {
    study::scenario::PRESETS
        .iter()
        .map(|p| (p.name, study::run(&(p.build)()).unwrap()))
        .collect()
}

#[test]
fn no_legend_covers_data_and_no_axis_title_touches_a_tick_label() {
    let mut faults = Vec::new();
    for (name, r) in presets() {
        for f in Figure::ALL {
            for size in [(800, 400), (640, 360)] {
                let (rec, _) = record(f, &r, size);
                let at = format!("{name} {} at {}×{}", f.id(), size.0, size.1);
                faults.extend(faults_of(&at, &rec));
            }
        }
    }
    assert!(faults.is_empty(), "{}", faults.join("\n"));
}

/// Distance [px] from `p` to the nearest of `lines`.
fn distance_to(p: (f64, f64), lines: &[&Line]) -> f64 {
    let f = |q: (i32, i32)| (f64::from(q.0), f64::from(q.1));
    lines
        .iter()
        .flat_map(|l| {
            let one = l.points.first().map(|&q| distance(p, f(q), f(q)));
            l.points
                .windows(2)
                .map(|w| distance(p, f(w[0]), f(w[1])))
                .chain(one)
        })
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn the_phase_portrait_draws_every_sample_within_a_pixel() {
    for (name, r) in presets() {
        let (rec, drawn) = record(Figure::PhasePortrait, &r, (800, 400));
        let s = &r.series;
        let panels = [
            (BlockColumn::VRel, BlockColumn::Friction, 1.0),
            (BlockColumn::Ydot, BlockColumn::Y, 1e3),
        ];
        for (frame, (xc, yc, yscale)) in drawn.xy.iter().zip(panels) {
            let frame = frame.unwrap_or_else(|| panic!("{name}: no x–y frame"));
            let box_ = Rect::new(frame.px.0, frame.px.2, frame.px.1, frame.px.3).inflate(1);
            // The data lines drawn inside this panel.
            let lines: Vec<&Line> = rec
                .lines
                .iter()
                .filter(|l| is_data(l.rgb) && l.points.len() > 1)
                .filter(|l| {
                    l.points
                        .iter()
                        .all(|&q| box_.contains(&Rect::new(q.0, q.1, q.0, q.1)))
                })
                .collect();
            let points: usize = lines.iter().map(|l| l.points.len()).sum();
            let x = RangedCoordf64::from(frame.x.0..frame.x.1);
            let y = RangedCoordf64::from(frame.y.0..frame.y.1);
            let mut worst = (0.0f64, 0usize);
            // A sample off the axis (a start's transient, `kit::bulk`) is not drawn, the
            // line cut at the axis's end; there are few.
            let mut off = 0usize;
            for (i, (&a, &b)) in s.col(xc).iter().zip(s.col(yc)).enumerate() {
                if !(frame.y.0..=frame.y.1).contains(&(b * yscale)) {
                    off += 1;
                    continue;
                }
                let p = (
                    f64::from(x.map(&a, (frame.px.0, frame.px.1 - 1))),
                    f64::from(y.map(&(b * yscale), (frame.px.3 - 1, frame.px.2))),
                );
                let d = distance_to(p, &lines);
                if d > worst.0 {
                    worst = (d, i);
                }
            }
            assert!(
                off as f64 <= crate::kit::BULK_TAIL * s.len() as f64,
                "{name} {xc:?}: {off} samples off the axis"
            );
            assert!(
                worst.0 <= 1.0,
                "{name} {xc:?}: sample {} lies {:.2} px off the drawn path ({points} points in {} lines)",
                worst.1,
                worst.0,
                lines.len()
            );
            eprintln!(
                "{name} {xc:?}: {points} points drawn in {} lines, worst {:.2} px",
                lines.len(),
                worst.0
            );
        }
    }
}

/// The moving pictures' lines of text stay inside the canvas, on a phone's width and in
/// presentation mode's larger type.
#[test]
fn the_schematics_clip_no_text() {
    for (preset, f) in [
        ("paper-cast-iron", Figure::Schematic),
        ("negative-damping", Figure::Schematic),
        ("mode-coupling", Figure::CouplingSchematic),
    ] {
        let s = study::scenario::Scenario::preset(preset).unwrap();
        let r = study::run(&s).unwrap();
        for (w, scale) in [(340u32, 1.0), (600, 1.5), (800, 1.5)] {
            let st = Style {
                scale,
                ..Style::default()
            };
            let (rec, _) = record_styled(f, &r, (w, 230), &st);
            for t in &rec.texts {
                assert!(
                    t.rect.x1 <= w as i32,
                    "{preset} {f:?} at {w} px ×{scale}: \"{}\" ends at {} px",
                    t.text,
                    t.rect.x1
                );
            }
        }
    }
}

/// A spectrum's axis runs to where the run's lines are: the belt's 3 Hz harmonics get
/// the width and the compensator's modes are named at the edge; the paper's record keeps
/// its first mode (the 30 × 290 mm rod's 251 Hz) beside 2 f_n in view.
#[test]
fn a_spectrum_axis_is_scaled_to_its_lines() {
    let belt = study::run(&study::scenario::Scenario::preset("belt-stick-slip").unwrap()).unwrap();
    let fmax = super::spectrum_fmax(&belt);
    assert!((6.0..100.0).contains(&fmax), "belt axis to {fmax} Hz");
    let (rec, _) = record(Figure::Spectrum, &belt, (800, 400));
    assert!(
        rec.texts.iter().any(|t| t.text.contains("modes from")),
        "the modes beyond the axis are named at its edge"
    );
    let paper = study::run(&study::scenario::Scenario::preset("paper-cast-iron").unwrap()).unwrap();
    let fmax = super::spectrum_fmax(&paper);
    let first_mode = paper.modes[0].frequency_hz;
    assert!(
        fmax > first_mode && fmax > 2.0 * paper.response.natural_frequency_hz,
        "{fmax}"
    );
}

#[test]
fn a_measured_table_s_points_are_drawn_over_the_operating_point_s_path() {
    let mut s = study::scenario::Scenario::negative_damping();
    s.set("material", "table").unwrap();
    s.set("mu_table", "0:0.42,5:0.38,10:0.35,20:0.31,40:0.27,60:0.26")
        .unwrap();
    let r = study::run(&s).unwrap();
    let (rec, _) = record(Figure::FrictionLaw, &r, (800, 400));
    // Six points, each a white ring and a dot, after every data line.
    assert_eq!(rec.circles.len(), 12, "{:?}", rec.circles);
    let last_line = rec
        .lines
        .iter()
        .filter(|l| is_data(l.rgb) && l.points.len() > 2)
        .map(|l| l.seq)
        .max()
        .unwrap();
    assert!(rec.circles.iter().all(|c| c.1 > last_line));
    assert!(
        faults_of("table", &rec).is_empty(),
        "{:?}",
        faults_of("table", &rec)
    );
}

/// Every preset's results, and the paper's block with the solid compensator model
/// (whose figures no preset draws).
fn layout_cases() -> Vec<(&'static str, Results)> {
    let mut solid = study::Scenario::paper_cast_iron();
    solid.compensator_model = study::scenario::CompensatorModel::Solid;
    let mut cases = presets();
    cases.push(("paper-solid", study::run(&solid).unwrap()));
    cases
}

/// The sizes [px] and styles the layout tests draw at: two desktop plots, with the
/// spectrum's amplitude on a log and on a linear axis, and a phone's 370 × 250 px
/// canvas at twice the type.
fn layout_styles() -> Vec<((u32, u32), Style)> {
    let st = |scale: f64, log_amplitude: bool| Style {
        scale,
        log_amplitude,
        ..Style::default()
    };
    vec![
        ((800, 400), st(1.0, true)),
        ((800, 400), st(1.0, false)),
        ((640, 360), st(1.0, true)),
        ((740, 500), st(2.0, false)),
    ]
}

/// The first fault `check` finds in each figure of every [`layout_cases`] drawn at
/// every [`layout_styles`] (given the record, the type's scale and the canvas's size
/// [px]), named by case,
/// figure and size.
fn layout_faults(check: impl Fn(&Record, f64, (u32, u32)) -> Option<String>) -> Vec<String> {
    let mut faults = Vec::new();
    for (name, r) in layout_cases() {
        for f in Figure::ALL {
            for (size, st) in layout_styles() {
                let (rec, _) = record_styled(f, &r, size, &st);
                if let Some(fault) = check(&rec, st.scale, size) {
                    faults.push(format!(
                        "{name} {} at {size:?} ×{}: {fault}",
                        f.id(),
                        st.scale
                    ));
                }
            }
        }
    }
    faults
}

/// No two texts of the tick labels' type overlap — the tick labels, and the labels of
/// the spectrum's peaks — on a desktop plot and on a phone's (a 370 × 250 px canvas at
/// twice the type): a fixed count of eleven labels piled up a phone's velocity axis,
/// and a belt's raw and analysed peaks, both at 3.00 Hz, wrote their labels over each
/// other.
#[test]
fn no_two_labels_of_the_tick_type_overlap() {
    let faults = layout_faults(|rec, scale, _| {
        let ticks: Vec<&crate::kit::record::Txt> = rec
            .texts
            .iter()
            .filter(|t| (t.size - TICK_PT * scale).abs() < 1e-9 && !t.text.trim().is_empty())
            .collect();
        ticks.iter().enumerate().find_map(|(i, a)| {
            let b = ticks[i + 1..].iter().find(|b| a.rect.overlaps(&b.rect))?;
            Some(format!(
                "tick labels {:?} {:?} and {:?} {:?} overlap",
                a.text, a.rect, b.text, b.rect
            ))
        })
    });
    assert!(faults.is_empty(), "{}", faults.join("\n"));
}

/// No text runs past a canvas's edges, on a desktop plot or on a phone's (the
/// spectrum's caption ran past both sides on a 370 px wide phone).
#[test]
fn no_text_runs_past_the_canvas() {
    let faults = layout_faults(|rec, _, (w, h)| {
        let (w, h) = (w as i32, h as i32);
        rec.texts
            .iter()
            // The recorder's 0.6 font sizes a character err wide: a label centred on
            // an axis's last tick may pass the edge by 0.1 of one.
            .find(|t| {
                let slack = (0.1 * t.size).ceil() as i32;
                t.rect.x0 < -slack || t.rect.x1 > w + slack || t.rect.y0 < 0 || t.rect.y1 > h
            })
            .map(|t| format!("{:?} at {:?}", t.text, t.rect))
    });
    assert!(faults.is_empty(), "{}", faults.join("\n"));
}
