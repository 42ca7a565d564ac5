//! The one macro of the crate: a Rust enum whose variants are a closed set of GL enumerants,
//! with the conversions both ways. State is kept in these enums (the draw path matches on
//! them); the API converts at the boundary and reports `GL_INVALID_ENUM` for the rest.

macro_rules! gl_enum {
    (
        $(#[$meta:meta])*
        pub enum $name:ident {
            $( $(#[$vmeta:meta])* $variant:ident = $value:path ),+ $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        pub enum $name {
            $( $(#[$vmeta])* $variant ),+
        }

        impl $name {
            /// The variant for a GL enumerant, if it is one of this set.
            pub fn from_gl(value: $crate::gl::GLenum) -> Option<Self> {
                match value {
                    $( $value => Some(Self::$variant), )+
                    _ => None,
                }
            }

            /// The GL enumerant.
            pub fn to_gl(self) -> $crate::gl::GLenum {
                match self {
                    $( Self::$variant => $value, )+
                }
            }
        }
    };
}

pub(crate) use gl_enum;
