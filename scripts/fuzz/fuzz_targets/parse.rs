//! Arbitrary bytes through every text entry point of a scenario — the URL query, the
//! CLI's `KEY=VALUE` pairs and single-key parsing — and the URL query on through the
//! whole page state: the state the page loads, the cost estimate, the chain (when it is
//! cheap enough for a fuzzer's pace) and every plot drawn to SVG. None may panic.
#![no_main]

use brakevib::view::page::PageState;
use brakevib::view::figures::Figure;
use brakevib::view::kit::Style;
use brakevib::study::scenario::{Scenario, KEYS};
use brakevib::study::Engine;
use libfuzzer_sys::fuzz_target;
use plotters::prelude::{IntoDrawingArea, SVGBackend};

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let _ = Scenario::from_query(&text);
    let mut s = Scenario::default();
    let pairs: Vec<(&str, &str)> = text.lines().filter_map(|l| Scenario::split_pair(l).ok()).collect();
    let _ = s.apply_pairs(pairs);
    if let Some(first) = data.first() {
        let spec = &KEYS[*first as usize % KEYS.len()];
        let _ = Scenario::default().set(spec.key, text.get(1..).unwrap_or(""));
    }
    // The page at load.
    let page = PageState::from_query(&text);
    let mut engine = Engine::default();
    if let Ok(est) = engine.estimate(&page.scenario) {
        if est.native_ms < 20.0 {
            if let Ok(r) = engine.run(&page.scenario) {
                for figure in Figure::ALL {
                    let mut svg = String::new();
                    let root = SVGBackend::with_string(&mut svg, (320, 200)).into_drawing_area();
                    let _ = figure.draw(&root, &r, &Style::default());
                }
            }
        }
    }
});
