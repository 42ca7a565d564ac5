//! The GLSL lexer: turns preprocessing tokens into GLSL tokens (GLSL 1.20 specification,
//! sections 3.5-3.6 and 4.1).
//!
//! Keywords depend on the version: `invariant`, `centroid` and the non-square matrix types
//! are keywords in 1.20 and plain identifiers in 1.10; `lowp`, `mediump`, `highp` and
//! `precision` are reserved in 1.20 only (as in Mesa; piglit checks that precision
//! qualifiers do not compile in desktop 1.10). Using a reserved word is reported here and
//! the token is passed on as [`TokenKind::Reserved`] so that the parser can recover without
//! a second message. Literals are converted here: integers as written (range checks need
//! the sign and belong to the checker), floats rounded to binary32. Characters outside the
//! GLSL character set are reported and dropped.

use crate::diag::{Diagnostic, Diagnostics, Span};
use crate::pp::{Interner, PpKind, PragmaKind, Preprocessed, Punct, Symbol};

/// A GLSL keyword.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[allow(missing_docs)]
pub enum Keyword {
    Attribute,
    Const,
    Uniform,
    Varying,
    Centroid,
    Invariant,
    In,
    Out,
    Inout,
    Break,
    Continue,
    Do,
    For,
    While,
    If,
    Else,
    Discard,
    Return,
    Struct,
    Void,
    Float,
    Int,
    Bool,
    Vec2,
    Vec3,
    Vec4,
    IVec2,
    IVec3,
    IVec4,
    BVec2,
    BVec3,
    BVec4,
    Mat2,
    Mat3,
    Mat4,
    Mat2x2,
    Mat2x3,
    Mat2x4,
    Mat3x2,
    Mat3x3,
    Mat3x4,
    Mat4x2,
    Mat4x3,
    Mat4x4,
    Sampler1D,
    Sampler2D,
    Sampler3D,
    SamplerCube,
    Sampler1DShadow,
    Sampler2DShadow,
    Sampler2DRect,
    Sampler2DRectShadow,
}

/// How a word is classified.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Word {
    /// A keyword in every version.
    Kw(Keyword),
    /// A keyword in 1.20, an identifier in 1.10.
    Kw120(Keyword),
    /// `true` / `false`.
    Bool(bool),
    /// Reserved for future use in every version: using it is an error.
    Reserved,
    /// Reserved in 1.20, an identifier in 1.10.
    Reserved120,
}

/// The keywords and reserved words of GLSL 1.10 and 1.20, in the order the interner
/// pre-interns them (see [`crate::pp::Interner::new`]).
pub(crate) const WORDS: &[(&str, Word)] = {
    use Keyword as K;
    use Word::*;
    &[
        ("attribute", Kw(K::Attribute)),
        ("const", Kw(K::Const)),
        ("uniform", Kw(K::Uniform)),
        ("varying", Kw(K::Varying)),
        ("centroid", Kw120(K::Centroid)),
        ("invariant", Kw120(K::Invariant)),
        ("in", Kw(K::In)),
        ("out", Kw(K::Out)),
        ("inout", Kw(K::Inout)),
        ("break", Kw(K::Break)),
        ("continue", Kw(K::Continue)),
        ("do", Kw(K::Do)),
        ("for", Kw(K::For)),
        ("while", Kw(K::While)),
        ("if", Kw(K::If)),
        ("else", Kw(K::Else)),
        ("discard", Kw(K::Discard)),
        ("return", Kw(K::Return)),
        ("struct", Kw(K::Struct)),
        ("void", Kw(K::Void)),
        ("float", Kw(K::Float)),
        ("int", Kw(K::Int)),
        ("bool", Kw(K::Bool)),
        ("true", Bool(true)),
        ("false", Bool(false)),
        ("vec2", Kw(K::Vec2)),
        ("vec3", Kw(K::Vec3)),
        ("vec4", Kw(K::Vec4)),
        ("ivec2", Kw(K::IVec2)),
        ("ivec3", Kw(K::IVec3)),
        ("ivec4", Kw(K::IVec4)),
        ("bvec2", Kw(K::BVec2)),
        ("bvec3", Kw(K::BVec3)),
        ("bvec4", Kw(K::BVec4)),
        ("mat2", Kw(K::Mat2)),
        ("mat3", Kw(K::Mat3)),
        ("mat4", Kw(K::Mat4)),
        ("mat2x2", Kw120(K::Mat2x2)),
        ("mat2x3", Kw120(K::Mat2x3)),
        ("mat2x4", Kw120(K::Mat2x4)),
        ("mat3x2", Kw120(K::Mat3x2)),
        ("mat3x3", Kw120(K::Mat3x3)),
        ("mat3x4", Kw120(K::Mat3x4)),
        ("mat4x2", Kw120(K::Mat4x2)),
        ("mat4x3", Kw120(K::Mat4x3)),
        ("mat4x4", Kw120(K::Mat4x4)),
        ("sampler1D", Kw(K::Sampler1D)),
        ("sampler2D", Kw(K::Sampler2D)),
        ("sampler3D", Kw(K::Sampler3D)),
        ("samplerCube", Kw(K::SamplerCube)),
        ("sampler1DShadow", Kw(K::Sampler1DShadow)),
        ("sampler2DShadow", Kw(K::Sampler2DShadow)),
        // ARB_texture_rectangle is always enabled in desktop GLSL (Mesa does the same).
        ("sampler2DRect", Kw(K::Sampler2DRect)),
        ("sampler2DRectShadow", Kw(K::Sampler2DRectShadow)),
        // GLSL 1.10 section 3.6 (and 1.20): reserved for future use.
        ("asm", Reserved),
        ("class", Reserved),
        ("union", Reserved),
        ("enum", Reserved),
        ("typedef", Reserved),
        ("template", Reserved),
        ("this", Reserved),
        ("packed", Reserved),
        ("goto", Reserved),
        ("switch", Reserved),
        ("default", Reserved),
        ("inline", Reserved),
        ("noinline", Reserved),
        ("volatile", Reserved),
        ("public", Reserved),
        ("static", Reserved),
        ("extern", Reserved),
        ("external", Reserved),
        ("interface", Reserved),
        ("long", Reserved),
        ("short", Reserved),
        ("double", Reserved),
        ("half", Reserved),
        ("fixed", Reserved),
        ("unsigned", Reserved),
        ("input", Reserved),
        ("output", Reserved),
        ("hvec2", Reserved),
        ("hvec3", Reserved),
        ("hvec4", Reserved),
        ("dvec2", Reserved),
        ("dvec3", Reserved),
        ("dvec4", Reserved),
        ("fvec2", Reserved),
        ("fvec3", Reserved),
        ("fvec4", Reserved),
        ("sampler3DRect", Reserved),
        ("sizeof", Reserved),
        ("cast", Reserved),
        ("namespace", Reserved),
        ("using", Reserved),
        // GLSL 1.20 section 3.6 adds these.
        ("lowp", Reserved120),
        ("mediump", Reserved120),
        ("highp", Reserved120),
        ("precision", Reserved120),
    ]
};

/// The classification of an interned symbol, if it is one of [`WORDS`].
pub(crate) fn word(sym: Symbol) -> Option<Word> {
    let i = (sym.0 as usize).checked_sub(1)?;
    WORDS.get(i).map(|w| w.1)
}

/// A GLSL token.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TokenKind {
    /// An identifier (possibly naming a struct type: the parser tracks that).
    Ident(Symbol),
    /// An integer literal, as written.
    IntLit(u64),
    /// A float literal, rounded to binary32.
    FloatLit(f32),
    /// `true` / `false`.
    BoolLit(bool),
    /// A keyword.
    Keyword(Keyword),
    /// An operator or punctuator.
    Punct(Punct),
    /// A reserved word (already reported).
    Reserved(Symbol),
    /// A `#pragma` whose position the parser checks.
    Pragma(PragmaKind),
    /// The end of the input.
    Eof,
}

/// A token with its location.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Token {
    /// What it is.
    pub kind: TokenKind,
    /// Where it is.
    pub span: Span,
}

/// Converts the preprocessor output into GLSL tokens, ending with [`TokenKind::Eof`].
pub fn tokenize(pp: &Preprocessed, diags: &mut Diagnostics) -> Vec<Token> {
    let v120 = pp.version >= 120;
    let mut out = Vec::with_capacity(pp.tokens.len() + 1);
    for t in &pp.tokens {
        let kind = match t.kind {
            PpKind::Ident => match word(t.sym) {
                None => TokenKind::Ident(t.sym),
                Some(Word::Kw(k)) => TokenKind::Keyword(k),
                Some(Word::Kw120(k)) if v120 => TokenKind::Keyword(k),
                Some(Word::Bool(b)) => TokenKind::BoolLit(b),
                Some(Word::Reserved) => reserved(t.sym, t.span, &pp.interner, diags),
                Some(Word::Reserved120) if v120 => reserved(t.sym, t.span, &pp.interner, diags),
                Some(Word::Kw120(_) | Word::Reserved120) => TokenKind::Ident(t.sym),
            },
            PpKind::Number => number(pp.interner.get(t.sym), t.span, v120, diags),
            PpKind::Punct(Punct::Hash | Punct::HashHash) => {
                let msg = format!(
                    "unexpected `{}` outside a preprocessor directive",
                    t.text(&pp.interner)
                );
                diags.push(Diagnostic::error(t.span, msg));
                continue;
            }
            PpKind::Punct(p) => TokenKind::Punct(p),
            PpKind::Pragma(k) => TokenKind::Pragma(k),
            PpKind::Other => {
                let text = pp.interner.get(t.sym);
                // Control characters are shown escaped, the rest as they are.
                let shown: String = text
                    .chars()
                    .take(40)
                    .map(|c| {
                        if c.is_control() {
                            c.escape_default().to_string()
                        } else {
                            c.to_string()
                        }
                    })
                    .collect();
                let msg = if text.chars().count() == 1 {
                    format!("invalid character `{shown}`")
                } else {
                    format!("invalid characters `{shown}`")
                };
                diags.push(Diagnostic::error(t.span, msg));
                continue;
            }
            PpKind::Placemarker => continue,
        };
        out.push(Token { kind, span: t.span });
    }
    let end = pp.tokens.last().map_or(Span::default(), |t| Span {
        start: t.span.end,
        end: t.span.end,
    });
    out.push(Token {
        kind: TokenKind::Eof,
        span: end,
    });
    out
}

fn reserved(sym: Symbol, span: Span, interner: &Interner, diags: &mut Diagnostics) -> TokenKind {
    diags.push(Diagnostic::error(
        span,
        format!("illegal use of reserved word `{}`", interner.get(sym)),
    ));
    TokenKind::Reserved(sym)
}

/// Converts a numeric literal; an invalid one is reported and becomes `0`.
fn number(text: &str, span: Span, v120: bool, diags: &mut Diagnostics) -> TokenKind {
    match classify_number(text, v120) {
        Ok((kind, warning)) => {
            if let Some(w) = warning {
                diags.push(Diagnostic::warning(span, w));
            }
            kind
        }
        Err(msg) => {
            diags.push(Diagnostic::error(span, msg));
            TokenKind::IntLit(0)
        }
    }
}

/// Parses a GLSL 1.10/1.20 literal: decimal, octal and hexadecimal integers without
/// suffix, floats with an optional `f`/`F` suffix (1.20; in 1.10 only a warning, as Mesa).
fn classify_number(text: &str, v120: bool) -> Result<(TokenKind, Option<String>), String> {
    let bytes = text.as_bytes();
    let is_float = !(text.starts_with("0x") || text.starts_with("0X"))
        && (text.contains('.') || text.contains(['e', 'E']));
    if is_float {
        let (body, suffix) = match text.strip_suffix(['f', 'F']) {
            Some(b) => (b, true),
            None => (text, false),
        };
        if !is_float_syntax(body) {
            return Err(format!("invalid floating-point literal `{text}`"));
        }
        let v: f32 = body
            .parse()
            .map_err(|_| format!("invalid floating-point literal `{text}`"))?;
        let warn =
            (suffix && !v120).then(|| "float suffixes are not allowed in GLSL 1.10".to_owned());
        return Ok((TokenKind::FloatLit(v), warn));
    }
    if let Some(last) = bytes.last() {
        if matches!(last, b'u' | b'U')
            && text[..text.len() - 1]
                .bytes()
                .all(|b| b.is_ascii_hexdigit() || b == b'x' || b == b'X')
        {
            return Err(format!(
                "unsigned integer literals (`{text}`) require GLSL 1.30"
            ));
        }
    }
    let (digits, radix, what) =
        if let Some(h) = text.strip_prefix("0x").or_else(|| text.strip_prefix("0X")) {
            (h, 16, "hexadecimal")
        } else if text.len() > 1 && text.starts_with('0') {
            (&text[1..], 8, "octal")
        } else {
            (text, 10, "decimal")
        };
    if digits.is_empty() || !digits.bytes().all(|b| (b as char).is_digit(radix)) {
        return Err(format!("invalid {what} integer literal `{text}`"));
    }
    match u64::from_str_radix(digits, radix) {
        Ok(v) => Ok((TokenKind::IntLit(v), None)),
        Err(_) => Err(format!("integer literal `{text}` is too large")),
    }
}

/// `digits . digits? exp?`, `. digits exp?` or `digits exp`.
fn is_float_syntax(s: &str) -> bool {
    let b = s.as_bytes();
    let mut i = 0;
    let int_digits = b.iter().take_while(|c| c.is_ascii_digit()).count();
    i += int_digits;
    let mut frac_digits = 0;
    let mut dot = false;
    if b.get(i) == Some(&b'.') {
        dot = true;
        i += 1;
        frac_digits = b[i..].iter().take_while(|c| c.is_ascii_digit()).count();
        i += frac_digits;
    }
    if int_digits + frac_digits == 0 {
        return false;
    }
    let mut exp = false;
    if matches!(b.get(i), Some(b'e' | b'E')) {
        i += 1;
        if matches!(b.get(i), Some(b'+' | b'-')) {
            i += 1;
        }
        let n = b[i..].iter().take_while(|c| c.is_ascii_digit()).count();
        if n == 0 {
            return false;
        }
        i += n;
        exp = true;
    }
    i == b.len() && (dot || exp)
}

impl Keyword {
    /// The spelling.
    pub fn as_str(self) -> &'static str {
        WORDS
            .iter()
            .find(|(_, w)| matches!(w, Word::Kw(k) | Word::Kw120(k) if *k == self))
            .map_or("?", |(s, _)| s)
    }
}
