//! The moving picture's slow motion: the factors offered and the one a run opens with.

use study::results::Results;
use study::scenario::ModelKind;

/// Slow-motion factors offered: simulated seconds per wall-clock second, with their
/// names. Steps of about √10 apart, so that some factor puts any period into a 2–10 s
/// window on screen.
pub const SLOW: [(f64, &str); 9] = [
    (1.0, "real time"),
    (1.0 / 3.0, "1/3"),
    (1e-1, "1/10"),
    (1.0 / 30.0, "1/30"),
    (1e-2, "1/100"),
    (1.0 / 300.0, "1/300"),
    (1e-3, "1/1000"),
    (1.0 / 3000.0, "1/3000"),
    (1e-4, "1/10 000"),
];

/// The run's dominant vibration [Hz]: the mode-coupling flutter (its least stable
/// mode), else the analysed spectrum's first vibration peak, else the block's own
/// frequency.
pub fn dominant_hz(r: &Results) -> f64 {
    if r.scenario.model == ModelKind::ModeCoupling {
        if let Some(mc) = r.mode_coupling.as_ref() {
            if let Some(e) = mc
                .eigenvalues
                .iter()
                .filter(|e| e.im_rad_s > 0.0)
                .max_by(|a, b| a.re_1_s.total_cmp(&b.re_1_s))
            {
                return e.frequency_hz;
            }
        }
    }
    r.spectrum
        .peaks
        .iter()
        .find(|p| !p.drift)
        .map_or(r.response.natural_frequency_hz, |p| p.freq_hz)
}

/// The factor that makes one period of `f_hz` last closest to 5 s on screen (between 2
/// and 10 s wherever the factors allow).
pub fn slow_motion_for(f_hz: f64) -> f64 {
    let period_s = if f_hz.is_finite() && f_hz > 0.0 {
        1.0 / f_hz
    } else {
        1.0
    };
    SLOW.iter()
        .map(|&(f, _)| f)
        .min_by(|a, b| {
            let d = |k: f64| ((period_s / k) / 5.0).ln().abs();
            d(*a).total_cmp(&d(*b))
        })
        .unwrap_or(1e-3)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_period_lasts_two_to_ten_seconds() {
        for f in [0.2, 1.0, 3.0, 15.9, 50.0, 112.6, 500.0, 1200.0] {
            let on_screen_s = (1.0 / f) / slow_motion_for(f);
            assert!(
                (2.0..=10.0).contains(&on_screen_s),
                "{f} Hz: {on_screen_s} s"
            );
        }
    }

    #[test]
    fn the_presets_open_at_a_watchable_speed() {
        for p in study::scenario::PRESETS {
            let preset = study::scenario::Scenario::preset(p.name).expect("a preset");
            let view = crate::views::View::for_scenario(&preset, crate::views::View::Paper);
            let s = view.scenario(&preset);
            let r = study::run(&s).expect("it runs");
            let f = dominant_hz(&r);
            let on_screen_s = (1.0 / f) / slow_motion_for(f);
            assert!((2.0..=10.0).contains(&on_screen_s), "{}: {f} Hz", p.name);
        }
        // The belt's 3 Hz stick–slip at ×1/10, not ×1/1000 (5.5 minutes a cycle).
        let belt =
            study::run(&study::scenario::Scenario::preset("belt-stick-slip").expect("a preset"))
                .expect("it runs");
        assert!((dominant_hz(&belt) - 3.0).abs() < 0.1);
        assert_eq!(slow_motion_for(dominant_hz(&belt)), 1e-1);
    }
}
