use plotters::prelude::*;

use super::*;
use crate::kit::labels::Rect;
use crate::kit::record::{Record, Recorder};
use crate::kit::{decimate, in_span, Drawn, Style, TimeWindow};
use physics::resonance::Verdict;

#[test]
fn decimation_keeps_the_envelope_and_bounds_the_size() {
    let x: Vec<f64> = (0..28_320).map(|i| i as f64 / 10_000.0).collect();
    let y: Vec<f64> = x
        .iter()
        .map(|t| (std::f64::consts::TAU * 112.6 * t).sin() * (-t).exp())
        .collect();
    let d = decimate(&x, &y, 0.0, 2.832, 500);
    assert!(d.len() <= 2 * 500 + 2, "{}", d.len());
    let max_d = d.iter().map(|p| p.1).fold(f64::MIN, f64::max);
    let max_y = y.iter().copied().fold(f64::MIN, f64::max);
    assert_eq!(max_d, max_y);
    assert!(d.windows(2).all(|w| w[0].0 <= w[1].0), "x stays ordered");
}

/// Points of each `<polyline>` in an SVG that plotters wrote.
fn polylines(svg: &str) -> Vec<usize> {
    svg.split("<polyline")
        .skip(1)
        .filter_map(|p| {
            let pts = p.split("points=\"").nth(1)?.split('"').next()?;
            Some(pts.split_whitespace().count())
        })
        .collect()
}

/// Draws plot `id` of `r` into an SVG string.
pub(crate) fn svg_of(id: &str, r: &Results) -> String {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (800, 400)).into_drawing_area();
        Figure::from_id(id)
            .unwrap()
            .draw(&root, r, &Style::default())
            .unwrap();
    }
    svg
}

/// Draws plot `id` of `r` at 800 × 400 with `st`: the SVG and what the plot said.
fn drawn_of(id: &str, r: &Results, st: &Style) -> (String, Drawn) {
    let mut svg = String::new();
    let drawn = {
        let root = SVGBackend::with_string(&mut svg, (800, 400)).into_drawing_area();
        Figure::from_id(id).unwrap().draw(&root, r, st).unwrap()
    };
    (svg, drawn)
}

/// The x pixel coordinates of the points of every polyline of more than two points
/// (the data; axes and ticks are two-point lines) in an SVG.
fn polyline_xs(svg: &str) -> Vec<f64> {
    svg.split("<polyline")
        .skip(1)
        .filter_map(|p| p.split("points=\"").nth(1)?.split('"').next())
        .filter(|pts| pts.split_whitespace().count() > 2)
        .flat_map(|pts| pts.split_whitespace())
        .filter_map(|xy| xy.split(',').next()?.parse().ok())
        .collect()
}

#[test]
fn a_time_window_zooms_every_time_plot_and_its_frame_reads_it_back() {
    let r = study::run(&study::Scenario::paper_cast_iron()).unwrap();
    let mc = study::run(&study::Scenario::mode_coupling()).unwrap();
    let window = TimeWindow::new(0.02, 0.12).unwrap();
    let zoom = Style {
        time_window: Some(window),
        ..Style::default()
    };
    for id in Figure::ALL
        .iter()
        .filter(|f| f.has_time_axis())
        .map(|f| f.id())
    {
        let res = if id == "coupling-response" { &mc } else { &r };
        let (whole_svg, whole) = drawn_of(id, res, &Style::default());
        let (svg, drawn) = drawn_of(id, res, &zoom);
        let f = drawn.time.unwrap_or_else(|| panic!("{id}: no time frame"));
        assert!(
            0 <= f.px.0 && f.px.0 < f.px.1 && f.px.1 <= 800,
            "{id}: {f:?}"
        );
        assert!(
            (f.t_s.0 - 0.02).abs() < 1e-12 && (f.t_s.1 - 0.12).abs() < 1e-12,
            "{id}: {f:?}"
        );
        assert_ne!(svg, whole_svg, "{id}: the window changes the picture");
        let w = whole.time.unwrap();
        assert_eq!(w.t_s.0, 0.0, "{id}");
        // Every data line stays on the time axis's columns: nothing is drawn into
        // the margins.
        let (lo, hi) = (f64::from(f.px.0) - 1.5, f64::from(f.px.1) + 1.5);
        let xs = polyline_xs(&svg);
        assert!(!xs.is_empty() || id == "spectrogram", "{id}");
        assert!(
            xs.iter().all(|x| (lo..=hi).contains(x)),
            "{id}: a line leaves the axis {lo} {hi} {:?}",
            xs.iter()
                .filter(|x| !(lo..=hi).contains(*x))
                .take(5)
                .collect::<Vec<_>>()
        );
        // A drag across the frame's middle half reads back the middle of the window.
        let mid = f.drag(
            f64::from(f.px.0) + 0.25 * f64::from(f.px.1 - f.px.0),
            f64::from(f.px.0) + 0.75 * f64::from(f.px.1 - f.px.0),
            5.0,
        );
        let mid = mid.unwrap();
        assert!((mid.start_s - 0.045).abs() < 1e-9 && (mid.end_s - 0.095).abs() < 1e-9);
    }
    // The block's velocity is scaled to the window: the ring-down's 1.8 m/s fills
    // the lower panel at the start, the last second's few mm/s at the end.
    let t = r.series.col(BlockColumn::Time);
    let ydot = r.series.col(BlockColumn::Ydot);
    let peak = |a: f64, b: f64| {
        let k = in_span(t, (a, b));
        ydot[k].iter().fold(0.0f64, |m, v| m.max(v.abs()))
    };
    assert!(peak(0.0, 0.1) > 1.0 && peak(2.0, 2.8) < 0.01 * peak(0.0, 0.1));
    // A window that misses a record leaves the whole record shown.
    let past = Style {
        time_window: Some(TimeWindow::new(5.0, 6.0).unwrap()),
        ..Style::default()
    };
    let (_, d) = drawn_of("velocity", &r, &past);
    assert_eq!(d.time.unwrap().t_s, (0.0, *t.last().unwrap()));
    // The other plots have no time axis.
    for id in Figure::ALL
        .iter()
        .filter(|f| !f.has_time_axis())
        .map(|f| f.id())
    {
        {
            assert_eq!(drawn_of(id, &r, &zoom).1.time, None, "{id}");
        }
    }
}

#[test]
fn every_plot_draws_its_series_and_its_axes_with_units() {
    let r = study::run(&study::Scenario::paper_cast_iron()).unwrap();
    // (plot, texts it must carry, fewest points of its longest line; `None` for a
    // figure that draws no long line: its markers are checked elsewhere)
    let expect: [(&str, &[&str], Option<usize>); 10] = [
        ("velocity", &["t [s]", "v [m/s]"], Some(400)),
        ("friction", &["t [s]", "F_u [N]", "μ [-]"], Some(400)),
        ("spectrum", &["f [Hz]", "amplitude [m/s]"], Some(400)),
        ("resonance", &["f [Hz] (log)", "harmonic"], None),
        ("friction-law", &["v [km/h]", "μ [-]"], Some(50)),
        ("convergence", &["elements (log)", "f₁ [Hz]"], Some(5)),
        ("stability", &["t [s]", "σ [1/s]"], Some(100)),
        ("spectrogram", &["t [s]", "f [Hz]"], Some(2)),
        (
            "phase-portrait",
            &["v_rel [m/s]", "F_u [N]", "ẏ [m/s]", "y [mm]"],
            Some(1000),
        ),
        ("stability-map", &["damping_ratio × normal_force_kn"], None),
    ];
    for (id, labels, points) in expect {
        let svg = svg_of(id, &r);
        for l in labels {
            assert!(svg.contains(l), "{id}: no text {l}");
        }
        if let Some(points) = points {
            let longest = polylines(&svg).into_iter().max().unwrap_or(0);
            assert!(
                longest >= points,
                "{id}: longest line has {longest} points, want ≥ {points}"
            );
        }
    }
    // The mode-coupling plots on the model's preset.
    let mc = study::run(&study::Scenario::mode_coupling()).unwrap();
    for (id, labels, points) in [
        // Thinned in pixels (every sample within half a pixel of the line drawn):
        // a smooth locus needs few points.
        ("root-locus", &["Re λ [1/s]", "Im λ [rad/s]"][..], 20),
        ("coupling-modes", &["μ [-]", "f [Hz]", "ζ [-]"][..], 0),
        ("coupling-response", &["x, y [µm]", "N [N]"][..], 400),
    ] {
        let svg = svg_of(id, &mc);
        for l in labels {
            assert!(svg.contains(l), "{id}: no axis label {l}");
        }
        let longest = polylines(&svg).into_iter().max().unwrap_or(0);
        assert!(longest >= points, "{id}: longest line {longest} < {points}");
    }
    assert!(svg_of("coupling-modes", &mc).matches("<circle").count() > 300);
    // A falling law at v_rel on a near-zero contact stiffness puts the scenario's
    // eigenvalues far off the constant-μ locus: drawn without overflow, said so.
    let mut far = study::Scenario::mode_coupling();
    far.apply_pairs([
        ("material", "cast-iron"),
        ("friction_speed", "relative"),
        ("mc_contact_stiffness_n_m", "0.01"),
        ("mc_damping_x_ns_m", "0"),
        ("mc_damping_y_ns_m", "0"),
    ])
    .unwrap();
    let far = study::run(&far).unwrap();
    assert!(svg_of("root-locus", &far).contains("off the chart"));
    // The spectrogram is an image of cells. The map needs many runs: from one run's
    // results its figure says where it is computed, and draws no map of its own.
    assert!(svg_of("spectrogram", &r).matches("<rect").count() > 1000);
    let map = svg_of("stability-map", &r);
    assert!(map.contains("brakevib map") && map.matches("<rect").count() < 10);
    // The schematics show the instant, the phase and the exaggeration they use.
    let at = Style {
        cursor_s: Some(0.05),
        ..Style::default()
    };
    let draw = |id: &str, res: &Results, st: &Style| {
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (640, 360)).into_drawing_area();
            Figure::from_id(id).unwrap().draw(&root, res, st).unwrap();
        }
        svg
    };
    let svg = draw("schematic", &r, &at);
    assert!(
        svg.contains("t = 0.0500 s") && svg.contains("phase: slip"),
        "schematic"
    );
    assert!(svg.contains("drawn ×") && svg.contains("320 mm"));
    let moved = draw(
        "schematic",
        &r,
        &Style {
            cursor_s: Some(0.06),
            ..at
        },
    );
    assert_ne!(svg, moved, "the block moves with the solution");
    let svg = draw("coupling-schematic", &mc, &at);
    assert!(svg.contains("k₁") && svg.contains("k₂") && svg.contains("N = "));
    // The time plots draw the cursor: one more line than without it.
    let lines = |svg: &str| svg.matches("<polyline").count();
    for id in ["friction", "stability"] {
        assert_eq!(
            lines(&draw(id, &r, &at)),
            lines(&draw(id, &r, &Style::default())) + 1,
            "{id}"
        );
    }
    // The resonance plot marks each excitation with a circle.
    let svg = svg_of("resonance", &r);
    assert!(svg.matches("<circle").count() >= r.excitations.len());
    for id in Figure::ALL.map(|f| f.id()) {
        let svg = svg_of(id, &r);
        if id == "spectrum" {
            assert!(
                svg.contains("1/T (bin 1)") && svg.contains("analysed peak 112.6"),
                "spectrum labels"
            );
        }
    }
}

#[test]
fn the_solid_plots_draw_the_solid_or_say_why_not() {
    let mut s = study::Scenario::paper_cast_iron();
    s.apply_pairs([("compensator_model", "solid"), ("solid_mesh_mm", "5")])
        .unwrap();
    let r = study::run(&s).unwrap();
    let svg = svg_of("solid-convergence", &r);
    for l in [
        "h [mm]",
        "f bending [Hz]",
        "f torsion [Hz]",
        "f axial [Hz]",
        "beam",
    ] {
        assert!(svg.contains(l), "solid-convergence: no {l}");
    }
    // 15, 10, 7.5 and 5 mm: four points per kind (lines and circles).
    assert!(polylines(&svg).into_iter().max().unwrap_or(0) >= 4);
    assert!(svg.matches("<circle").count() >= 12);
    let svg = svg_of("solid-mode", &r);
    for l in ["z [mm]", "r [mm]", "n = 1, bending 1", "251.4 Hz"] {
        assert!(svg.contains(l), "solid-mode: no {l}");
    }
    // The deformed outline goes round the half-section; the 3-D view has rings.
    assert!(polylines(&svg).into_iter().max().unwrap_or(0) >= 30);
    assert!(polylines(&svg).len() >= 10);
    // With the beam both say how to get the solid.
    let beam = study::run(&study::Scenario::paper_cast_iron()).unwrap();
    for id in ["solid-convergence", "solid-mode"] {
        assert!(
            svg_of(id, &beam).contains("compensator_model = solid"),
            "{id}"
        );
    }
}

/// Draws the mode plot of `r` on a recorder of `size` [px] with `st`.
fn record_resonance(r: &Results, size: (u32, u32), st: &Style) -> Record {
    let log = std::rc::Rc::new(std::cell::RefCell::new(Record::default()));
    {
        let root = Recorder {
            size,
            log: log.clone(),
        }
        .into_drawing_area();
        Figure::Resonance.draw(&root, r, st).unwrap();
    }
    std::rc::Rc::try_unwrap(log).ok().unwrap().into_inner()
}

/// A scenario of the label tests: its name, its preset and the keys set on it.
type LabelCase = (
    &'static str,
    &'static str,
    &'static [(&'static str, &'static str)],
);

/// The mode plot's scenarios for the label tests.
/// The paper's presets and ones that crowd modes and excitations together or push
/// them to the ends of the axis.
#[rustfmt::skip]
const LABEL_CASES: [LabelCase; 12] = [
    // B3, A1 (4039, 4352 Hz) and B4, T2 (7431, 8132 Hz): 5 px apart at 800 px.
    ("paper-cast-iron", "paper-cast-iron", &[]),
    ("paper-composite", "paper-composite", &[]),
    // A 2 m × 10 mm rod: bending modes 1.8–61 Hz, B1 under the legend.
    ("long-thin", "paper-cast-iron", &[("compensator_length_mm", "2000"), ("compensator_diameter_mm", "10")]),
    // Two analysed peaks at 759 and 765 Hz on one row.
    ("stiff-block", "paper-cast-iron", &[("stiffness_n_m", "3e7")]),
    // Harmonics ×2–×4; the raw peak 0.2 Hz from the analysed one.
    ("negative-damping", "negative-damping", &[]),
    ("belt", "belt-stick-slip", &[]),
    // f_n on B1: a resonant excitation.
    ("fn-on-b1", "paper-cast-iron", &[("stiffness_n_m", "3.25e6")]),
    // f_n and a peak at 3105 and 3123 Hz above every mode: the right end of the axis.
    ("fn-at-top", "paper-cast-iron", &[("compensator_length_mm", "2000"), ("compensator_diameter_mm", "10"), ("stiffness_n_m", "5e8")]),
    ("solid", "paper-cast-iron", &[("compensator_model", "solid"), ("solid_mesh_mm", "10")]),
    // A1 and T1 at 2558 and 2709 Hz.
    ("rod-tip", "paper-cast-iron", &[("mount", "rod-tip")]),
    // The second harmonic resonant with B1: a label on row 2.
    ("neg-2fn-on-b1", "negative-damping", &[("stiffness_n_m", "8.1e5")]),
    // The analysed and the raw peak both resonant with B1, 0.2 Hz apart.
    ("neg-fn-on-b1", "negative-damping", &[("stiffness_n_m", "3.25e6")]),
];

/// The results of every [`LABEL_CASES`] scenario, by name.
fn label_scenarios() -> Vec<(&'static str, Results)> {
    LABEL_CASES
        .iter()
        .map(|&(name, preset, pairs)| {
            let mut s = study::Scenario::preset(preset).unwrap();
            s.apply_pairs(pairs.iter().copied()).unwrap();
            (name, study::run(&s).unwrap())
        })
        .collect()
}

/// Whether a text the mode plot drew is one of its placed labels: a mode's ("B1")
/// or an excitation's ("… 112.649 Hz").
fn is_placed_label(t: &str) -> bool {
    let mode = t.len() >= 2
        && t.starts_with(['B', 'A', 'T', 'O'])
        && t[1..].chars().all(|c| c.is_ascii_digit());
    mode || t.ends_with(" Hz")
}

/// Sizes [px] and scales the label test draws the mode plot at: the page's usual
/// canvases, its smallest (300 × 200 CSS px), presentation mode (×1.5) and
/// crowded ones that leave labels out.
/// The last two are a phone in presentation mode (×1.5 of a 360 CSS px canvas, and
/// the same at two device pixels per CSS pixel), where the legend is shrunk to fit.
const LABEL_CANVASES: [((u32, u32), f64); 11] = [
    ((800, 400), 1.0),
    ((1600, 800), 2.0),
    ((360, 220), 1.0),
    ((800, 400), 2.0),
    ((1200, 300), 1.0),
    ((500, 600), 1.0),
    ((300, 200), 1.0),
    ((480, 300), 1.5),
    ((300, 180), 1.0),
    ((360, 220), 1.5),
    ((720, 440), 3.0),
];

#[test]
fn the_mode_plots_labels_never_overlap_leave_the_canvas_or_hide_under_the_legend() {
    let mut faults = Vec::new();
    let mut dropped_somewhere = false;
    for (name, r) in label_scenarios() {
        let resonant = |i: usize| {
            r.resonance
                .iter()
                .any(|x| x.excitation_index == i && x.verdict == Verdict::Resonant)
        };
        let wanted = r.modes.iter().filter(|m| m.frequency_hz > 0.0).count()
            + (0..r.excitations.len())
                .filter(|&i| r.excitations[i].harmonic == 1 || resonant(i))
                .count();
        for (size, scale) in LABEL_CANVASES {
            let at = format!("{name} at {}×{} ×{scale}", size.0, size.1);
            let st = Style {
                scale,
                ..Style::default()
            };
            let rec = record_resonance(&r, size, &st);
            let canvas = Rect::new(0, 0, size.0 as i32, size.1 as i32);
            let legend: Vec<Rect> = rec.rects.iter().filter(|x| x.1).map(|x| x.0).collect();
            if legend.len() != 1 {
                faults.push(format!("{at}: {} legend boxes", legend.len()));
                continue;
            }
            if !canvas.contains(&legend[0]) {
                faults.push(format!(
                    "{at}: the legend {:?} leaves the canvas",
                    legend[0]
                ));
            }
            let labels: Vec<(&String, &Rect)> = rec
                .texts
                .iter()
                .filter(|t| is_placed_label(&t.text))
                .map(|t| (&t.text, &t.rect))
                .collect();
            for (i, (t, b)) in labels.iter().enumerate() {
                if !canvas.contains(b) {
                    faults.push(format!("{at}: {t:?} {b:?} leaves the canvas"));
                }
                if b.overlaps(&legend[0]) {
                    faults.push(format!("{at}: {t:?} {b:?} is under the legend"));
                }
                if rec.circles.iter().any(|c| c.0.overlaps(b)) {
                    faults.push(format!("{at}: {t:?} {b:?} covers a marker"));
                }
                for (u, c) in &labels[i + 1..] {
                    if b.overlaps(c) {
                        faults.push(format!("{at}: {t:?} {b:?} overlaps {u:?} {c:?}"));
                    }
                }
            }
            // Every mode and labelled excitation is either labelled or counted, in a
            // note on the legend.
            let note = rec
                .texts
                .iter()
                .find(|t| t.text.contains("left out"))
                .map(|t| (&t.text, &t.rect));
            let left_out: usize = note
                .and_then(|(t, _)| t.split(' ').next()?.parse().ok())
                .unwrap_or(0);
            if let Some((t, b)) = note {
                if !legend[0].contains(b) || !canvas.contains(b) {
                    faults.push(format!("{at}: {t:?} {b:?} not on the legend {legend:?}"));
                }
            }
            if labels.len() + left_out != wanted {
                faults.push(format!(
                    "{at}: {} labels and {left_out} left out, of {wanted}",
                    labels.len()
                ));
            }
            // On the page's usual canvases every label finds room.
            if matches!((size, scale), ((800, 400), 1.0) | ((1600, 800), 2.0)) && left_out > 0 {
                faults.push(format!("{at}: {left_out} labels left out"));
            }
            dropped_somewhere |= left_out > 0;
        }
    }
    assert!(faults.is_empty(), "{}", faults.join("\n"));
    assert!(
        dropped_somewhere,
        "some canvas is crowded enough to leave labels out"
    );
}

#[test]
fn the_mode_plot_draws_its_labels_on_svg_and_says_what_it_leaves_out() {
    let r = study::run(&study::Scenario::paper_cast_iron()).unwrap();
    let svg_at = |size: (u32, u32)| {
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
            Figure::Resonance
                .draw(&root, &r, &Style::default())
                .unwrap();
        }
        svg
    };
    let svg = svg_at((800, 400));
    for l in ["B1", "T1", "B3", "A1", "A2", "analysed peak 1 112.649 Hz"] {
        assert!(svg.contains(&format!(">\n{l}\n</text>")), "no label {l}");
    }
    assert!(!svg.contains("left out"));
    let svg = svg_at((240, 150));
    assert!(svg.contains("labels left out: see the table"));
}

#[test]
fn every_figure_has_a_summary_with_numbers_and_a_table() {
    let paper = study::run(&study::Scenario::paper_cast_iron()).unwrap();
    let mc = study::run(&study::Scenario::mode_coupling()).unwrap();
    let mut solid_scenario = study::Scenario::paper_cast_iron();
    solid_scenario.set("compensator_model", "solid").unwrap();
    let solid = study::run(&solid_scenario).unwrap();
    let lugre = study::run(&study::Scenario::lugre_stick_slip()).unwrap();
    for f in Figure::ALL {
        let id = f.id();
        let r = if id.starts_with("coupling") || id == "root-locus" {
            &mc
        } else if id.starts_with("lugre") {
            &lugre
        } else if id.starts_with("solid") {
            &solid
        } else {
            &paper
        };
        let line = f.summary(r);
        assert!(line.len() > 40 && !line.contains("NaN"), "{id}: {line}");
        // No negative zeros ("-0.000 s" of an empty sum).
        assert!(
            !line.contains("-0.0") && !line.contains("-0 "),
            "{id}: {line}"
        );
        let t = f.table(r);
        assert!(!t.rows.is_empty(), "{id}: empty table");
        assert!(
            t.rows.iter().all(|row| row.len() == t.headers.len()),
            "{id}"
        );
    }
    // The numbers are the results' own.
    assert!(Figure::Spectrum
        .summary(&paper)
        .contains("0.3531 Hz (bin 1"));
    assert!(Figure::Spectrum.summary(&paper).contains("112.6"));
    let v = Figure::Velocity.table(&paper);
    assert_eq!(v.headers[0], "time t [s]");
    use crate::kit::table::TABLE_ROWS;
    assert!(v.rows.len() <= TABLE_ROWS + 1 && v.rows.len() >= TABLE_ROWS - 1);
}

#[test]
fn the_velocity_text_says_whether_the_tread_slows() {
    let belt = study::run(&study::Scenario::preset("belt-stick-slip").unwrap()).unwrap();
    let words = Figure::Velocity.summary(&belt);
    assert!(
        words.starts_with("Over 2.000 s the tread runs at 0.1 m/s;"),
        "{words}"
    );
    let paper = study::run(&study::Scenario::paper_cast_iron()).unwrap();
    let words = Figure::Velocity.summary(&paper);
    assert!(
        words.starts_with("Over 2.832 s the wheel slows from 11.11 to 0.01 m/s;"),
        "{words}"
    );
}

#[test]
fn the_lugre_laboratory_text_writes_plain_numbers() {
    let r = study::run(&study::Scenario::preset("lugre-stick-slip").unwrap()).unwrap();
    let words = Figure::LuGreLab.summary(&r);
    // It wrote "N = 1.0000e0 N" and "from 1.4967e0 N".
    assert!(
        words.starts_with("LuGre at N = 1 N: presliding moves the body 0.0000448"),
        "{words}"
    );
    assert!(!words.contains("e0 "), "{words}");
}
