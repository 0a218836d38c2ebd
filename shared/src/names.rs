//! Fieldless enums whose variants each have one name — in messages, on the
//! command line, in file names and in files — listed once with
//! [`named_enum!`](crate::named_enum).
//!
//! The enum is declared as usual; `named_enum! { Type: Variant = "name",
//! … }` then derives from that one list `ALL`, `name()`, `parse()`,
//! `index()` and `Display`. `name()` is an exhaustive `match` built from
//! the list, so a variant added to the enum and not to its list does not
//! compile, and one added to both is in `ALL` at once; every other
//! exhaustive `match` on the enum then asks what the new variant does.
//! Serde spells a variant through the enum's `rename_all = "kebab-case"`;
//! `shared/tests/names_match_serde.rs` checks every variant of every
//! named enum (through its own `ALL`) against `name()`.
//!
//! A `macro_rules!` rather than a crate such as `strum`: the names are
//! literals written once, next to the enum, instead of a second case
//! conversion of the identifiers beside serde's, and it adds no dependency.

/// Derive `ALL`, `name()`, `parse()`, `index()` and `Display` of a
/// fieldless enum from one list of its variants and their names, in
/// declaration order (see the [module](crate::names)).
#[macro_export]
macro_rules! named_enum {
    ($name:ident: $($variant:ident = $text:literal),+ $(,)?) => {
        impl $name {
            /// Every variant, in declaration order.
            pub const ALL: [$name; [$(stringify!($variant)),+].len()] = [$($name::$variant),+];

            /// Its one name: in messages, on the command line and in files.
            pub const fn name(self) -> &'static str {
                match self {
                    $($name::$variant => $text),+
                }
            }

            /// The variant named `s`, if one is.
            pub fn parse(s: &str) -> Option<$name> {
                Self::ALL.into_iter().find(|v| v.name() == s)
            }

            /// Its place in [`Self::ALL`].
            pub fn index(self) -> usize {
                Self::ALL
                    .iter()
                    .position(|v| *v == self)
                    .expect("every variant is in ALL")
            }
        }

        impl ::std::fmt::Display for $name {
            fn fmt(&self, f: &mut ::std::fmt::Formatter<'_>) -> ::std::fmt::Result {
                f.write_str(self.name())
            }
        }
    };
}

#[cfg(test)]
mod tests {
    /// A test enum.
    #[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
    #[serde(rename_all = "kebab-case")]
    enum Shade {
        /// Light.
        Light,
        /// Two words.
        DarkGrey,
    }

    crate::named_enum! { Shade: Light = "light", DarkGrey = "dark-grey" }

    #[test]
    fn one_name_per_variant_everywhere() {
        assert_eq!(Shade::ALL, [Shade::Light, Shade::DarkGrey]);
        for s in Shade::ALL {
            assert_eq!(Shade::parse(s.name()), Some(s));
            assert_eq!(s.to_string(), s.name());
            assert_eq!(
                serde_json::to_string(&s).unwrap(),
                format!("\"{}\"", s.name())
            );
            let back: Shade = serde_json::from_str(&format!("\"{s}\"")).unwrap();
            assert_eq!(back, s);
            assert_eq!(Shade::ALL[s.index()], s);
        }
        assert_eq!(Shade::parse("dark_grey"), None);
    }
}
