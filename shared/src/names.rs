//! Fieldless enums whose variants each have one name — in messages, on the
//! command line, in file names and (through serde) in files — declared
//! once with [`named_enum!`](crate::named_enum).
//!
//! The macro takes the enum as it would be written, each variant followed
//! by `= "its-name"`, and derives from that one list `ALL`, `name()`,
//! `parse()`, `index()` and `Display`. Written with `serde:` first, every
//! variant also gets `#[serde(rename = "its-name")]`, so a file spells a
//! variant as `name()` does by construction: there is no second spelling
//! to drift (serde's `rename_all` and a hand-written `name()` were two).
//! A variant added to the list is in `ALL` at once, and every exhaustive
//! `match` on the enum elsewhere fails to compile until it is handled.
//!
//! A `macro_rules!` rather than a crate such as `strum`: the name is one
//! literal that serde and `name()` both read, where a derive crate would
//! convert the variant's identifier with its own case rules beside serde's
//! (two converters to agree), and it adds no dependency.

/// Declare a fieldless enum with one name per variant (see the
/// [module](crate::names)). Variants are `Variant = "name"`, each with its
/// doc comment and attributes; the enum's own attributes (derives, doc)
/// come first, then, for serde's renames, `serde:` before them.
#[macro_export]
macro_rules! named_enum {
    (
        serde:
        $(#[$meta:meta])*
        $vis:vis enum $name:ident {
            $( $(#[$vmeta:meta])* $variant:ident = $text:literal ),+ $(,)?
        }
    ) => {
        $(#[$meta])*
        $vis enum $name {
            $( $(#[$vmeta])* #[serde(rename = $text)] $variant ),+
        }
        $crate::named_enum!(@impl $name { $($variant = $text),+ });
    };
    (
        $(#[$meta:meta])*
        $vis:vis enum $name:ident {
            $( $(#[$vmeta:meta])* $variant:ident = $text:literal ),+ $(,)?
        }
    ) => {
        $(#[$meta])*
        $vis enum $name {
            $( $(#[$vmeta])* $variant ),+
        }
        $crate::named_enum!(@impl $name { $($variant = $text),+ });
    };
    (@impl $name:ident { $($variant:ident = $text:literal),+ }) => {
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
    crate::named_enum! {
        serde:
        /// A test enum.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
        enum Shade {
            /// Light.
            Light = "light",
            /// Two words.
            DarkGrey = "dark-grey",
        }
    }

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
