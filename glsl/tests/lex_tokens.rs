//! Lexer tests: keywords by version, reserved words, literals (values and errors, against
//! the GLSL 1.10/1.20 rules and Mesa's behaviour that piglit checks), and token locations.

use tessera_glsl::diag::{Diagnostics, Severity};
use tessera_glsl::lex::{tokenize, Keyword, TokenKind};
use tessera_glsl::pp::{preprocess, Punct};

fn lex(src: &str) -> (Vec<TokenKind>, Diagnostics) {
    let mut d = Diagnostics::default();
    let pre = preprocess(&[src], &mut d);
    let toks = tokenize(&pre, &mut d);
    (
        toks.into_iter()
            .map(|t| t.kind)
            .filter(|k| *k != TokenKind::Eof)
            .collect(),
        d,
    )
}

fn one(src: &str) -> TokenKind {
    let (t, d) = lex(src);
    assert!(d.list.is_empty(), "{src}: {}", d.render());
    assert_eq!(t.len(), 1, "{src}: {t:?}");
    t[0]
}

fn err(src: &str) -> String {
    let (_, d) = lex(src);
    assert!(d.has_errors(), "expected an error for {src}");
    d.render()
}

#[test]
fn integer_literals() {
    // piglit literals/valid-hex, valid-octal
    for (s, v) in [
        ("0", 0u64),
        ("7", 7),
        ("07", 7),
        ("00", 0),
        ("010", 8),
        ("0xf", 15),
        ("0Xa", 10),
        ("0xB", 11),
        ("0XC", 12),
        ("4294967295", 4294967295),
        ("0xFFFFFFFF", 0xFFFF_FFFF),
    ] {
        assert_eq!(one(s), TokenKind::IntLit(v), "{s}");
    }
    // Values past 32 bits are kept for the checker to report with the right sign rules.
    assert_eq!(one("4294967296"), TokenKind::IntLit(1 << 32));
    // piglit literals/invalid-hex, invalid-octal
    assert_eq!(
        err("0xg"),
        "0:1(1): error: invalid hexadecimal integer literal `0xg`\n"
    );
    assert_eq!(
        err("08"),
        "0:1(1): error: invalid octal integer literal `08`\n"
    );
    assert_eq!(
        err("1u"),
        "0:1(1): error: unsigned integer literals (`1u`) require GLSL 1.30\n"
    );
    assert_eq!(
        err("99999999999999999999"),
        "0:1(1): error: integer literal `99999999999999999999` is too large\n"
    );
    err("12abc");
}

#[test]
fn float_literals() {
    for (s, v) in [
        ("1.", 1.0f32),
        (".5", 0.5),
        ("1.5", 1.5),
        ("1e5", 1e5),
        ("1E5", 1e5),
        ("1.5E-3", 1.5e-3),
        ("2.e+2", 200.0),
        (".5e1", 5.0),
        ("0.1", 0.1),
    ] {
        assert_eq!(one(s), TokenKind::FloatLit(v), "{s}");
    }
    // Rounded to nearest binary32: 16777217 is halfway between two floats and rounds to even.
    assert_eq!(one("16777217.0"), TokenKind::FloatLit(16_777_216.0));
    // 1.20 allows the f suffix (piglit glsl-1.20 literals/valid-float-suffix-*).
    let (t, d) = lex("#version 120\n1.0f 2.5F 1e3f");
    assert!(d.list.is_empty());
    assert_eq!(
        t,
        [
            TokenKind::FloatLit(1.0),
            TokenKind::FloatLit(2.5),
            TokenKind::FloatLit(1000.0)
        ]
    );
    // 1.10 does not; Mesa only warns, and so do we.
    let (t, d) = lex("1.0f");
    assert_eq!(t, [TokenKind::FloatLit(1.0)]);
    assert_eq!(d.list.len(), 1);
    assert_eq!(d.list[0].severity, Severity::Warning);
    assert_eq!(
        d.render(),
        "0:1(1): warning: float suffixes are not allowed in GLSL 1.10\n"
    );
    err("1.0ff");
    err("1e");
    err("1.5x");
    // `1.0.x` is two literals (and then the parser complains).
    assert_eq!(lex("1.0.5").0.len(), 2);
}

#[test]
fn keywords_depend_on_the_version() {
    assert_eq!(one("attribute"), TokenKind::Keyword(Keyword::Attribute));
    assert_eq!(
        one("sampler2DRect"),
        TokenKind::Keyword(Keyword::Sampler2DRect)
    );
    assert_eq!(one("true"), TokenKind::BoolLit(true));
    for w in [
        "invariant",
        "centroid",
        "mat2x3",
        "mat4x4",
        "precision",
        "highp",
        "case",
        "flat",
        "uint",
        "layout",
        "row_major",
    ] {
        assert!(
            matches!(one(w), TokenKind::Ident(_)),
            "{w} is an identifier in 1.10"
        );
    }
    let (t, d) = lex("#version 120\ninvariant centroid mat2x3 mat4x4 mat2x2");
    assert!(d.list.is_empty());
    assert_eq!(
        t,
        [
            Keyword::Invariant,
            Keyword::Centroid,
            Keyword::Mat2x3,
            Keyword::Mat4x4,
            Keyword::Mat2x2
        ]
        .map(TokenKind::Keyword)
    );
    // `case` and `layout` stay identifiers in 1.20 (reserved only from 1.30, as in Mesa).
    let (t, _) = lex("#version 120\ncase layout");
    assert!(t.iter().all(|k| matches!(k, TokenKind::Ident(_))));
}

#[test]
fn reserved_words() {
    // GLSL 1.10 section 3.6.
    for w in [
        "asm",
        "class",
        "union",
        "enum",
        "typedef",
        "template",
        "this",
        "packed",
        "goto",
        "switch",
        "default",
        "inline",
        "noinline",
        "volatile",
        "public",
        "static",
        "extern",
        "external",
        "interface",
        "long",
        "short",
        "double",
        "half",
        "fixed",
        "unsigned",
        "input",
        "output",
        "hvec2",
        "hvec3",
        "hvec4",
        "dvec2",
        "dvec3",
        "dvec4",
        "fvec2",
        "fvec3",
        "fvec4",
        "sampler3DRect",
        "sizeof",
        "cast",
        "namespace",
        "using",
    ] {
        assert_eq!(
            err(w),
            format!("0:1(1): error: illegal use of reserved word `{w}`\n")
        );
    }
    // GLSL 1.20 adds the precision words.
    for w in ["lowp", "mediump", "highp", "precision"] {
        assert_eq!(
            err(&format!("#version 120\n{w}")),
            format!("0:2(1): error: illegal use of reserved word `{w}`\n")
        );
    }
    // Names with `__` are legal (piglit glsl-1.10 reserved/double-underscore-*).
    assert!(matches!(one("__i_am_reserved"), TokenKind::Ident(_)));
}

#[test]
fn operators_are_maximal_munch() {
    let (t, d) = lex("a<<=b>>=c^^d||e&&f!=g++ --h %= ~i");
    assert!(d.list.is_empty());
    let puncts: Vec<Punct> = t
        .iter()
        .filter_map(|k| {
            if let TokenKind::Punct(p) = k {
                Some(*p)
            } else {
                None
            }
        })
        .collect();
    use Punct::*;
    assert_eq!(
        puncts,
        [ShlAssign, ShrAssign, XorXor, OrOr, AndAnd, Ne, Inc, Dec, ModAssign, Tilde]
    );
    // `a+++b` is `a ++ + b`, as in C.
    let (t, _) = lex("a+++b");
    assert_eq!(t[1], TokenKind::Punct(Inc));
    assert_eq!(t[2], TokenKind::Punct(Plus));
}

#[test]
fn invalid_characters_and_locations() {
    assert_eq!(err("int $x;"), "0:1(5): error: invalid character `$`\n");
    assert_eq!(err("a @@@ b"), "0:1(3): error: invalid characters `@@@`\n");
    assert_eq!(
        err("x\n  \u{e9}"),
        "0:2(3): error: invalid character `\u{e9}`\n"
    );
    assert_eq!(err("a\u{1}"), "0:1(2): error: invalid character `\\u{1}`\n");
    assert_eq!(
        err("a # b"),
        "0:1(3): error: unexpected `#` outside a preprocessor directive\n"
    );
    // Columns count characters, including after multi-byte ones in comments.
    let mut d = Diagnostics::default();
    let pre = preprocess(&["/* \u{e9}\u{e9} */ x\n\ty"], &mut d);
    let toks = tokenize(&pre, &mut d);
    assert_eq!(
        (
            toks[0].span.start.line,
            toks[0].span.start.col,
            toks[0].span.end.col
        ),
        (1, 10, 11)
    );
    assert_eq!((toks[1].span.start.line, toks[1].span.start.col), (2, 2));
    assert_eq!(toks[2].kind, TokenKind::Eof);
}
