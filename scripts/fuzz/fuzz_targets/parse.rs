//! Arbitrary bytes through every text entry point of a scenario: the URL query, the
//! CLI's `KEY=VALUE` pairs and single-key parsing. None may panic.
#![no_main]

use brakevib::scenario::{Scenario, KEYS};
use libfuzzer_sys::fuzz_target;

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
});
