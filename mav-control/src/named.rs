//! Fieldless enumerations declared once with, per value, the integer code an FMU parameter uses,
//! the snake_case name files and command lines use, and a label for tables.

/// Declares a fieldless enum with, per variant, its integer code, its name (snake_case, as in
/// files and on the command line) and a label for tables, plus the lookups between them.
macro_rules! named_enum {
    (
        $(#[$meta:meta])*
        $vis:vis enum $name:ident : $what:literal {
            $($(#[$vmeta:meta])* $variant:ident = $code:literal, $slug:literal, $label:literal;)+
        }
    ) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize)]
        #[serde(rename_all = "snake_case")]
        $vis enum $name {
            $($(#[$vmeta])* $variant = $code,)+
        }

        impl $name {
            /// Every value, in code order.
            pub const ALL: &'static [$name] = &[$($name::$variant),+];

            pub fn code(self) -> i32 {
                self as i32
            }

            pub fn from_code(code: i32) -> Result<Self, $crate::error::ConfigError> {
                match code {
                    $($code => Ok($name::$variant),)+
                    _ => Err($crate::error::ConfigError::UnknownCode {
                        what: $what,
                        code,
                        allowed: Self::allowed(),
                    }),
                }
            }

            /// The snake_case name (`"adaptive_fuzzy"`).
            pub fn slug(self) -> &'static str {
                match self {
                    $($name::$variant => $slug,)+
                }
            }

            pub fn from_slug(name: &str) -> Result<Self, $crate::error::ConfigError> {
                match name {
                    $($slug => Ok($name::$variant),)+
                    _ => Err($crate::error::ConfigError::UnknownName {
                        what: $what,
                        name: name.to_owned(),
                        allowed: Self::allowed(),
                    }),
                }
            }

            /// For tables and plots (`"adaptive fuzzy"`).
            pub fn label(self) -> &'static str {
                match self {
                    $($name::$variant => $label,)+
                }
            }

            /// "0 = adaptive_fuzzy, 1 = pid, ...": the allowed values, for messages and the
            /// FMU's parameter description.
            pub fn allowed() -> String {
                Self::ALL
                    .iter()
                    .map(|v| format!("{} = {}", v.code(), v.slug()))
                    .collect::<Vec<_>>()
                    .join(", ")
            }
        }

        impl std::fmt::Display for $name {
            fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str(self.slug())
            }
        }

        impl std::str::FromStr for $name {
            type Err = $crate::error::ConfigError;
            fn from_str(s: &str) -> Result<Self, $crate::error::ConfigError> {
                Self::from_slug(s)
            }
        }
    };
}
pub(crate) use named_enum;
