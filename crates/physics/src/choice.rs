//! Names of an enum's variants as the CLI, the URL and readers spell them: one
//! [`Choice`] impl (and `Display`) per enum, declared beside the enum by
//! [`choice_enum!`](crate::choice_enum).

/// Names of an enum's variants as the CLI spells them.
pub trait Choice: Sized + Copy + 'static {
    /// All names, in declaration order.
    const NAMES: &'static [&'static str];
    /// All variants, in the order of `NAMES`.
    const ALL: &'static [Self];
    /// The variant's name.
    fn name(self) -> &'static str;
    /// The variant as a reader sees it ("relative velocity").
    fn label(self) -> &'static str;
    /// The variant with that name.
    fn from_name(name: &str) -> Option<Self> {
        Self::NAMES
            .iter()
            .position(|n| *n == name)
            .map(|i| Self::ALL[i])
    }
}

/// Implements [`Choice`] and `Display` (the CLI name) for an enum:
/// `choice_enum!(T, [Variant => "cli-name": "reader's label", …]);`
#[macro_export]
macro_rules! choice_enum {
    ($t:ty, [$($v:ident => $n:literal : $l:literal),+ $(,)?]) => {
        impl $crate::choice::Choice for $t {
            const NAMES: &'static [&'static str] = &[$($n),+];
            const ALL: &'static [Self] = &[$(<$t>::$v),+];
            fn name(self) -> &'static str {
                match self { $(<$t>::$v => $n),+ }
            }
            fn label(self) -> &'static str {
                match self { $(<$t>::$v => $l),+ }
            }
        }
        impl ::std::fmt::Display for $t {
            fn fmt(&self, f: &mut ::std::fmt::Formatter<'_>) -> ::std::fmt::Result {
                f.write_str($crate::choice::Choice::name(*self))
            }
        }
    };
}
