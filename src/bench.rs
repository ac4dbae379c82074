//! The slider moves whose compute the README's speed targets bound, built from the
//! views that show them (what a view's figures need decides what a move recomputes).

use study::bench::SliderCase;
use view::views::View;

/// The stiffness slider in the paper view (≤ 3 ms in Chromium) and the compensator's
/// length slider in the compensator view with the beam model (≤ 1.5 ms).
pub fn slider_cases() -> [SliderCase; 2] {
    [
        SliderCase {
            view: View::Paper.name(),
            needs: View::Paper.needs(),
            key: "stiffness_n_m",
            target_ms: 3.0,
        },
        SliderCase {
            view: View::Compensator.name(),
            needs: View::Compensator.needs(),
            key: "compensator_length_mm",
            target_ms: 1.5,
        },
    ]
}
