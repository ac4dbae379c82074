//! Text shaping for the page: a note's first sentence, shown while the note is folded.

/// `text` split after its first sentence: (the sentence with its full stop, the rest
/// without leading space). A sentence ends at ". " followed by a capital letter, so that
/// "Eq. (8)", "e.g. the" and "112.65 Hz" do not end one; text with no such end is one
/// sentence.
pub fn first_sentence(text: &str) -> (&str, &str) {
    let mut from = 0;
    while let Some(i) = text[from..].find(". ") {
        let end = from + i + 1;
        let next = text[end..].trim_start().chars().next();
        if next.is_some_and(char::is_uppercase) {
            return (&text[..end], text[end..].trim_start());
        }
        from = end;
    }
    (text, "")
}

#[cfg(test)]
mod tests {
    use super::first_sentence;

    #[test]
    fn a_sentence_ends_at_a_full_stop_before_a_capital() {
        assert_eq!(
            first_sentence("The block rings at 112.65 Hz. Its decay is slow."),
            ("The block rings at 112.65 Hz.", "Its decay is slow.")
        );
        assert_eq!(
            first_sentence("Eq. (8) is linear, e.g. the wheel. So it is."),
            ("Eq. (8) is linear, e.g. the wheel.", "So it is.")
        );
        assert_eq!(
            first_sentence("One sentence only."),
            ("One sentence only.", "")
        );
        assert_eq!(first_sentence(""), ("", ""));
    }

    #[test]
    fn every_note_of_every_preset_folds_to_a_short_first_sentence() {
        for p in study::scenario::PRESETS {
            let s = study::scenario::Scenario::preset(p.name).expect("a preset");
            let r = study::run(&s).expect("it runs");
            for n in &r.notes {
                let (first, rest) = first_sentence(&n.text);
                assert_eq!(format!("{first} {rest}").trim(), n.text.trim());
                assert!(
                    first.chars().count() <= 400,
                    "{} of {}: {} characters before the first full stop",
                    n.id,
                    p.name,
                    first.chars().count()
                );
            }
        }
    }
}
