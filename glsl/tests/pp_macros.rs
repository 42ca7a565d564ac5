//! Preprocessor tests: macro expansion (including the C standard's rescanning examples,
//! adapted), conditionals, `#if` arithmetic, `#line`/`__LINE__`/`__FILE__`, multi-string
//! sources, `#version`, `#extension`, and the diagnostics with their exact locations.

use tessera_glsl::diag::{Diagnostics, Kind, Severity};
use tessera_glsl::pp::{preprocess, Preprocessed, MAX_EXPANDED_TOKENS};

fn pp(src: &str) -> (Preprocessed, Diagnostics) {
    let mut d = Diagnostics::default();
    let p = preprocess(&[src], &mut d);
    (p, d)
}

/// The output text of a shader that must preprocess without diagnostics.
fn text(src: &str) -> String {
    let (p, d) = pp(src);
    assert!(d.list.is_empty(), "unexpected diagnostics:\n{}", d.render());
    p.text()
}

/// The rendered log of a shader that must produce diagnostics.
fn log(src: &str) -> String {
    let (_, d) = pp(src);
    assert!(!d.list.is_empty(), "expected diagnostics for:\n{src}");
    d.render()
}

#[test]
fn object_like_macros_and_spacing() {
    assert_eq!(text("#define A 1 + 2\nint x = A;\n"), "int x = 1 + 2;");
    assert_eq!(text("#define EMPTY\nEMPTY int EMPTY y;\n"), "int y;");
    // A macro is expanded where it is used, after its definition only.
    assert_eq!(text("A\n#define A B\nA\n"), "A\nB");
}

#[test]
fn no_recursive_expansion() {
    // The macro's own name in its expansion is painted blue.
    assert_eq!(text("#define a a b\na\n"), "a b");
    // Mutual recursion stops after one round each.
    assert_eq!(text("#define x y\n#define y x\nx y\n"), "x y");
    // A painted token stays unexpandable even when rescanned in another context.
    assert_eq!(text("#define f(a) a\n#define g f(g)\ng\n"), "g");
}

/// C11 6.10.3.5 example 3, with the parts GLSL has (no `#`), checked against the
/// standard's stated result.
#[test]
fn c_standard_example_3() {
    let src = "\
#define x 3
#define f(a) f(x * (a))
#undef x
#define x 2
#define g f
#define z z[0]
#define h g(~
#define m(a) a(w)
#define w 0,1
#define t(a) a
#define p() int
#define q(x) x
#define r(x,y) x ## y
f(y+1) + f(f(z)) % t(t(g)(0) + t)(1);
g(x+(3,4)-w) | h 5) & m
(f)^m(m);
p() i[q()] = { q(1), r(2,3), r(4,), r(,5), r(,) };
";
    let out = text(src);
    let flat: String = out.split_whitespace().collect();
    let want = "f(2*(y+1))+f(2*(f(2*(z[0]))))%f(2*(0))+t(1);\
                f(2*(2+(3,4)-0,1))|f(2*(~5))&f(2*(0,1))^m(0,1);\
                inti[]={1,23,4,5,};";
    assert_eq!(flat, want);
}

/// C11 6.10.3.4 example: `f(2)(9)` with `f` expanding to a call of `g` that expands to
/// `f` again; the standard allows `2*9*g` (what GCC and our context-stack algorithm give).
#[test]
fn rescanning_across_the_end_of_an_expansion() {
    let src = "#define f(a) a*g\n#define g(a) f(a)\nf(2)(9)\n";
    assert_eq!(text(src).replace(' ', ""), "2*9*g");
}

#[test]
fn arguments_are_expanded_before_substitution() {
    assert_eq!(text("#define ONE 1\n#define ID(x) x\nID(ONE)\n"), "1");
    // ... but not when they are operands of `##`.
    assert_eq!(
        text("#define ONE 1\n#define CAT(a, b) a ## b\nCAT(ONE, 2)\n"),
        "ONE2"
    );
    // A function-like name at the end of an argument sees the `(` after the call.
    assert_eq!(text("#define f(x) x\n#define g(y) [y]\nf(g)(1)\n"), "[1]");
    // Nested calls in arguments.
    assert_eq!(
        text("#define ADD(a, b) (a + b)\nADD(ADD(1, 2), ADD(3, 4))\n").replace(' ', ""),
        "((1+2)+(3+4))"
    );
    // Parentheses protect commas; empty arguments are allowed.
    assert_eq!(
        text("#define F(a, b) <a|b>\nF((1, 2), )\n").replace(' ', ""),
        "<(1,2)|>"
    );
}

#[test]
fn function_like_name_without_parenthesis_is_not_a_call() {
    assert_eq!(text("#define f(x) x\nint f;\n"), "int f;");
    // The `(` may be on a later line.
    assert_eq!(text("#define f(x) [x]\nf\n(2)\n"), "[2]");
    // A directive in between ends the search for `(`.
    assert_eq!(text("#define f(x) [x]\nf\n#define y 1\n(y)\n"), "f\n(1)");
}

#[test]
fn multi_line_invocation_and_line_continuation() {
    // piglit glsl-1.10/preprocessor/multi-line-define.
    assert_eq!(
        text("#define FOO(x) \\\n\t((x) + (x))\nvec4(FOO(0.25));\n").replace(' ', ""),
        "vec4(((0.25)+(0.25)));"
    );
    log("#define F(a,\n");
}

#[test]
fn token_pasting() {
    // piglit glsl-1.30/preprocessor/concat-01..03 (accepted in 1.10/1.20 too, as Mesa).
    assert_eq!(text("#define INT i##n##t\nINT x;\n"), "int x;");
    assert_eq!(text("#define INT i ## n ## t\nINT x;\n"), "int x;");
    assert_eq!(
        text("#define CONCAT(x, y, z) x ## y ## z\nCONCAT(i, n, t) x;\n"),
        "int x;"
    );
    // Expansion happens after pasting (concat-04).
    assert_eq!(
        text("#define I i\n#define INT bad\n#define P I ## NT\nP\n"),
        "bad"
    );
    // Operators can be pasted.
    assert_eq!(
        text("#define CAT(a, b) a ## b\nx CAT(+, =) 1;\n"),
        "x += 1;"
    );
    let l = log("#define CAT(a, b) a ## b\nCAT(+, -)\n");
    assert_eq!(
        l,
        "0:2(5): error: pasting `+` and `-` does not give a valid preprocessing token\n"
    );
    assert_eq!(
        log("#define BAD ## x\n"),
        "0:1(1): error: `##` cannot appear at either end of a macro replacement list\n"
    );
}

#[test]
fn stringification_is_an_error_but_not_in_skipped_groups() {
    // piglit glsl-1.10/compiler/preprocessor/stringification{,-in-unreachable-branch}.
    let l = log("#define V(a, b) vec4(#a, b)\n");
    assert_eq!(l, "0:1(22): error: `#` is not allowed in a macro replacement list (GLSL has no stringification)\n");
    assert_eq!(
        text("#ifdef undefined\n#define V(a, b) vec4(#a, b)\n#endif\nok\n"),
        "ok"
    );
}

#[test]
fn redefinition() {
    // piglit redefine-01..04: identical redefinitions (white space amounts aside) are fine.
    assert_eq!(text("#define A\n#define A\n#define B 1\n#define B  1 \n#define C(x) x+1\n#define C(x) x+1\nB\n"), "1");
    let l = log("#define A\n#define A 1\n");
    assert_eq!(
        l,
        "0:2(9): error: redefinition of macro `A`\n0:1(9): note: previous definition is here\n"
    );
    log("#define A 1\n#define A\n");
    // White space in different places is a different body.
    log("#define A 1+2\n#define A 1 + 2\n");
    log("#define F(x) x\n#define F(y) y\n");
    log("#define F(x) x\n#define F x\n");
}

#[test]
fn reserved_macro_names() {
    assert_eq!(
        log("#define GL_FOO 1\n"),
        "0:1(9): error: macro names starting with `GL_` are reserved and cannot be defined\n"
    );
    // piglit glsl-1.30/preprocessor/reserved/double-underscore-*: a warning only.
    let (_, d) = pp("#define __I_AM_RESERVED 1\n#define A__B 2\n");
    assert!(!d.has_errors());
    assert_eq!(d.list.len(), 2);
    assert!(d.list.iter().all(|x| x.severity == Severity::Warning));
    log("#define defined 1\n");
    log("#undef GL_ARB_draw_buffers\n");
    log("#define __LINE__ 3\n");
}

#[test]
fn predefined_macros() {
    assert_eq!(text("__VERSION__\n"), "110");
    assert_eq!(text("#version 120\n__VERSION__\n"), "120");
    assert_eq!(text("\n\n  __LINE__\n"), "3");
    assert_eq!(
        text("GL_ARB_draw_buffers GL_ARB_texture_rectangle\n"),
        "1 1"
    );
    // Not a GLSL ES compiler.
    assert_eq!(
        text("#ifdef GL_ES\nes\n#endif\n#ifdef GL_FRAGMENT_PRECISION_HIGH\nhigh\n#endif\nok\n"),
        "ok"
    );
    // piglit version-macro*.frag
    text("#if !defined __VERSION__\n#error __VERSION__ not defined.\n#endif\n#if __VERSION__ != 110\n#error bad\n#endif\n");
}

#[test]
fn line_directive_and_locations() {
    // GLSL 1.10/1.20 section 3.3: after `#line L S`, the next line is line L + 1 of source S.
    assert_eq!(text("#line 10\n__LINE__\n"), "11");
    assert_eq!(text("#line 10 3\n__FILE__ __LINE__\n"), "3 11");
    // Macro arguments may come from a macro.
    assert_eq!(text("#define L 20\n#line L\n__LINE__\n"), "21");
    let (_, d) = pp("#line 41 2\n#error here\n");
    assert_eq!(d.render(), "2:42(1): error: #error here\n");
    log("#line x\n");
    log("#line 1 2 3\n");
    // __LINE__ in a macro body is the line of the invocation.
    assert_eq!(text("#define HERE __LINE__\n\nHERE\n"), "3");
}

#[test]
fn multiple_source_strings() {
    let mut d = Diagnostics::default();
    let p = preprocess(
        &[
            "#define A 1\nint a = A;\n",
            "int b = __FILE__;\n#error second\n",
            "x __LINE__",
        ],
        &mut d,
    );
    assert_eq!(p.text(), "int a = 1;\nint b = 1;\nx 1");
    assert_eq!(d.render(), "1:2(1): error: #error second\n");
    let b = p
        .tokens
        .iter()
        .find(|t| t.text(&p.interner) == "b")
        .expect("b");
    assert_eq!(
        (b.span.start.source, b.span.start.line, b.span.start.col),
        (1, 1, 5)
    );
    // The strings are concatenated: a token may continue into the next string.
    let mut d = Diagnostics::default();
    let p = preprocess(&["vo", "id main"], &mut d);
    assert_eq!(p.text(), "void main");
}

#[test]
fn comments_and_continuations() {
    assert_eq!(text("a /* one\ntwo */ b // c\nd\n"), "a b\nd");
    // Line continuation happens before comments (glslparsertest comment-continuation).
    assert_eq!(text("// comment \\\ncontinued\nx\n"), "x");
    assert_eq!(text("#define A 1 /* multi\nline */ + 2\nA\n"), "1 + 2");
    assert_eq!(
        log("x /* never closed"),
        "0:1(3): error: unterminated comment\n"
    );
    // Columns after a continuation count from the start of the physical line.
    let (p, _) = pp("a \\\n  b\n");
    assert_eq!(p.tokens[1].span.start.line, 2);
    assert_eq!(p.tokens[1].span.start.col, 3);
}

#[test]
fn conditionals() {
    assert_eq!(text("#if 1\na\n#else\nb\n#endif\n"), "a");
    assert_eq!(
        text("#if 0\na\n#elif 1\nb\n#elif 1\nc\n#else\nd\n#endif\n"),
        "b"
    );
    assert_eq!(
        text("#ifdef X\na\n#else\nb\n#endif\n#define X\n#ifndef X\nc\n#else\nd\n#endif\n"),
        "b\nd"
    );
    // Skipped groups track nesting and ignore everything but conditionals.
    assert_eq!(text("#if 0\n#if 1\n#error no\n#else\n#garbage\n#endif\n#define A\n#endif\n#ifdef A\nbad\n#endif\nok\n"), "ok");
    // An #elif after a taken group is not evaluated (1/0 would be an error).
    assert_eq!(text("#if 1\na\n#elif 1/0\nb\n#endif\n"), "a");
    // glslparsertest preprocessor-01: undefined macros are 0.
    text("#ifdef FOO\n#if FOO == 4\n#elif SAMP == 5\n#endif\n#endif\n");
}

#[test]
fn conditional_errors() {
    assert_eq!(log("#if 1\n"), "0:1(1): error: unterminated #if\n");
    assert_eq!(log("#endif\n"), "0:1(1): error: #endif without #if\n");
    assert_eq!(log("#else\n"), "0:1(1): error: #else without #if\n");
    assert_eq!(
        log("#if 1\n#else\n#else\n#endif\n"),
        "0:3(1): error: #else after #else\n"
    );
    assert_eq!(
        log("#if 1\n#else\n#elif 1\n#endif\n"),
        "0:3(1): error: #elif after #else\n"
    );
    assert_eq!(
        log("#if\n#endif\n"),
        "0:1(1): error: #if with no expression\n"
    );
    // glslparsertest glsl-pp-elif-no-expression-2: the #elif is reached, so it is an error.
    assert_eq!(
        log("#if 0\n#elif\n#else\n#endif\n"),
        "0:2(1): error: #elif with no expression\n"
    );
    assert_eq!(
        log("#ifdef A B\n#endif\n"),
        "0:1(10): error: extra tokens at end of #ifdef directive\n"
    );
    assert_eq!(log("#endif x\n").lines().count(), 1);
}

/// `#if` arithmetic checked against the values C gives.
#[test]
fn if_arithmetic() {
    let cases: &[(&str, bool)] = &[
        ("1 + 2 * 3 == 7", true),
        ("(1 + 2) * 3 == 9", true),
        ("10 / 3 == 3 && 10 % 3 == 1", true),
        ("-7 / 2 == -3 && -7 % 2 == -1", true),
        ("1 << 4 == 16 && 256 >> 4 == 16", true),
        ("(5 & 3) == 1 && (5 | 3) == 7 && (5 ^ 3) == 6", true),
        ("~0 == -1 && !0 == 1 && !5 == 0", true),
        ("-(-3) == 3 && +4 == 4", true),
        ("1 ? 2 : 3", true),
        ("0 ? 2 : 0", false),
        ("1 ? 0 : 1/0", false),
        ("0 && 1/0", false),
        ("1 || 1/0", true),
        ("0x10 == 16 && 010 == 8 && 0XfF == 255", true),
        ("3 > 2 && 2 >= 2 && 1 < 2 && 2 <= 2 && 1 != 2", true),
        ("defined(X) || defined Y", false),
        ("UNDEFINED_NAME == 0", true),
        ("1 - 1 - 1 == -1", true),
        ("2 * 3 % 4 == 2", true),
        ("1 ? 0 ? 5 : 6 : 7 == 6", true),
    ];
    for (e, want) in cases {
        let src = format!("#if {e}\nyes\n#else\nno\n#endif\n");
        assert_eq!(text(&src), if *want { "yes" } else { "no" }, "#if {e}");
    }
    // Macros expand in conditions, but not operands of `defined`.
    assert_eq!(
        text("#define X 2\n#define D defined\n#if X * X == 4 && defined X\nyes\n#endif\n"),
        "yes"
    );
}

#[test]
fn if_errors() {
    // piglit glsl-1.10/preprocessor/divide-by-zero, modulus-by-zero
    assert_eq!(
        log("#if 1 / 0\n#endif\n"),
        "0:1(7): error: division by zero in preprocessor directive\n"
    );
    assert_eq!(
        log("#if 1 % 0\n#endif\n"),
        "0:1(7): error: zero modulus in preprocessor directive\n"
    );
    log("#if 1 +\n#endif\n");
    log("#if (1\n#endif\n");
    log("#if 1 2\n#endif\n");
    log("#if 1.0\n#endif\n");
    log("#if defined\n#endif\n");
    // Overflow wraps instead of panicking.
    text("#if 0x7fffffffffffffff + 1 < 0 && (-9223372036854775807 - 1) / -1 < 0\n#endif\n");
    text("#if (1 << 200) == 0\n#endif\n");
}

#[test]
fn version_directive() {
    assert_eq!(pp("#version 120\n").0.version, 120);
    assert_eq!(pp("// comment\n/* c */ #version 120\n").0.version, 120);
    assert_eq!(pp("").0.version, 110);
    // Must come first (glslparsertest version2/version3).
    assert_eq!(
        log("int i;\n#version 110\n"),
        "0:2(1): error: #version must occur before anything else in the shader, except comments and white space\n"
    );
    log("#pragma debug(on)\n#version 110\n");
    // piglit version-0, version-4294967295, version-18446744073709551615, invalid-version(-es).
    for bad in [
        "0",
        "999",
        "4294967295",
        "18446744073709551615",
        "110 es",
        "100",
        "300 es",
        "0x6E",
        "120 core",
    ] {
        let (p, d) = pp(&format!("#version {bad}\n"));
        assert!(d.has_errors(), "#version {bad}");
        assert_eq!(p.version, 110);
    }
    let (_, d) = pp("#version 130\n");
    assert_eq!(d.list[0].kind, Kind::Unsupported);
    assert_eq!(d.render(), "0:1(10): error: unsupported: GLSL 1.30 is not supported (Tessera implements GLSL 1.10 and 1.20)\n");
    // No macro expansion on #version lines.
    log("#define V 120\n#version V\n");
}

#[test]
fn extension_directive() {
    let (p, d) = pp(
        "#extension GL_ARB_draw_buffers : enable\n#extension GL_ARB_texture_rectangle : require\n",
    );
    assert!(d.list.is_empty());
    assert_eq!(
        p.extensions,
        ["GL_ARB_draw_buffers", "GL_ARB_texture_rectangle"]
    );
    let (p, _) =
        pp("#extension GL_ARB_draw_buffers : enable\n#extension GL_ARB_draw_buffers : disable\n");
    assert!(p.extensions.is_empty());
    // piglit bogus-extension-test: unknown + require is an error; enable/warn only warn.
    assert_eq!(
        log("#extension GL_FOO_bar: require\n"),
        "0:1(12): error: extension `GL_FOO_bar` is not supported\n"
    );
    let (_, d) = pp("#extension GL_FOO_bar : enable\n#extension GL_FOO_bar : warn\n");
    assert!(!d.has_errors() && d.list.len() == 2);
    // glslparsertest CorrectExtension1 / extension2.
    text("#extension all : disable\n#extension all : warn\n");
    assert_eq!(
        log("#extension all : require\n"),
        "0:1(18): error: cannot require all extensions\n"
    );
    log("#extension all : enable\n");
    // piglit extension-semicolon: no tokens after the behavior.
    log("#extension GL_ARB_draw_buffers : enable;\n");
    // piglit extension-macro-expansion: no expansion on #extension lines.
    log("#define FOO disable\n#extension all : FOO\n");
    // Mesa rejects #extension after declarations.
    log("int x;\n#extension GL_ARB_draw_buffers : enable\n");
}

#[test]
fn error_and_pragma() {
    assert_eq!(
        log("#error  my message  here\n"),
        "0:1(1): error: #error my message here\n"
    );
    // Unknown pragmas are ignored; the restricted ones reach the parser.
    let (p, d) = pp("#pragma whatever you like\n#pragma debug(on)\n#pragma\n");
    assert!(d.list.is_empty());
    assert_eq!(p.tokens.len(), 1);
    assert_eq!(
        log("#foo\n"),
        "0:1(1): error: invalid preprocessing directive `#foo`\n"
    );
    // A `#` that does not start a line is not a directive.
    assert_eq!(pp("a # define\n").0.tokens.len(), 3);
}

#[test]
fn argument_errors() {
    assert_eq!(
        log("#define F(a, b) a\nF(1)\n"),
        "0:2(1): error: macro `F` takes 2 arguments but 1 was given\n"
    );
    assert_eq!(
        log("#define F(a) a\nF(1\n"),
        "0:2(1): error: unterminated argument list invoking macro `F`\n"
    );
    log("#define F(a, a) a\n");
    log("#define F(a b) a\n");
    log("#define F(a\n");
    log("#define 3 x\n");
    log("#define\n");
    // A directive cannot appear inside macro arguments.
    log("#define F(a) a\nF(1,\n#define X\n2)\n");
}

#[test]
fn expansion_bombs_hit_the_limit() {
    // 2^40 tokens if expanded naively.
    let mut src = String::from("#define a0 x\n");
    for i in 1..=40 {
        src.push_str(&format!("#define a{i} a{} a{}\n", i - 1, i - 1));
    }
    src.push_str("a40\n");
    let (p, d) = pp(&src);
    assert!(p.truncated);
    assert_eq!(d.list.len(), 1);
    assert_eq!(d.list[0].kind, Kind::Limit);
    assert!(p.tokens.len() <= MAX_EXPANDED_TOKENS + 1);
    // Exponential growth through arguments is bounded too.
    let mut src = String::from("#define f(x) x x x x x x x x\n");
    src.push_str(&"f(".repeat(30));
    src.push('1');
    src.push_str(&")".repeat(30));
    let (p, d) = pp(&src);
    assert!(p.truncated);
    assert_eq!(d.list[0].kind, Kind::Limit);
    // Deep nesting of calls in arguments.
    let src = format!(
        "#define f(x) x\n{}1{}",
        "f(".repeat(10_000),
        ")".repeat(10_000)
    );
    let (p, d) = pp(&src);
    assert!(p.truncated && d.list[0].kind == Kind::Limit);
    // Deep #if expressions.
    let src = format!(
        "#if {}1{}\n#endif\n",
        "(".repeat(100_000),
        ")".repeat(100_000)
    );
    assert_eq!(pp(&src).1.list[0].kind, Kind::Limit);
    text(&format!("#if {}1\n#endif\n", "!-~".repeat(100_000)));
}
