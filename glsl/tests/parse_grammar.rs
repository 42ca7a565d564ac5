//! Parser tests: operator precedence and associativity against the GLSL 1.20 table
//! (section 5.1), declarations and statements of the whole grammar, the struct-name
//! (typedef-name) problem, version gates, and error messages with exact locations.
//! Trees are compared through the fully parenthesised printer.

use tessera_glsl::ast::{
    ArraySpec, Ast, Callee, Declaration, Expr, ExternalDecl, ParamDir, StmtKind, Storage, TypeKind,
};
use tessera_glsl::diag::{Diagnostics, Kind};
use tessera_glsl::parse::print::{print, print_expr};
use tessera_glsl::parse::{parse, MAX_EXPR_DEPTH, MAX_NESTING};

fn parse_ok(src: &str) -> Ast {
    let mut d = Diagnostics::default();
    let ast = parse(&[src], &mut d);
    assert!(
        d.list.is_empty(),
        "unexpected diagnostics for\n{src}\n{}",
        d.render()
    );
    ast
}

fn errors(src: &str) -> String {
    let mut d = Diagnostics::default();
    parse(&[src], &mut d);
    assert!(d.has_errors(), "expected an error for\n{src}");
    d.render()
}

/// The printed initializer of `x` in `void f() { <decls> float x = <e>; }`.
fn expr(e: &str) -> String {
    expr_v(e, 110)
}

fn expr_v(e: &str, version: u32) -> String {
    let src = format!("#version {version}\nuniform float a, b, c, d;\nuniform bool p, q, r;\nvoid f() {{ float x = {e}; }}\n");
    let ast = parse_ok(&src);
    let ExternalDecl::Function(f) = &ast.decls[2] else {
        panic!("function")
    };
    let StmtKind::Decl(Declaration::Vars(v)) = &f.body[0].kind else {
        panic!("declaration")
    };
    print_expr(&ast, v.vars[0].init.expect("initializer"))
}

#[test]
fn precedence_follows_the_spec_table() {
    assert_eq!(expr("a + b * c"), "(a + (b * c))");
    assert_eq!(expr("a * b + c"), "((a * b) + c)");
    assert_eq!(expr("a - b - c"), "((a - b) - c)");
    assert_eq!(expr("a / b * c"), "((a / b) * c)");
    assert_eq!(expr("-a * b"), "((-a) * b)");
    assert_eq!(expr("- - a"), "(-(-a))");
    assert_eq!(expr("!p == q"), "((!p) == q)");
    assert_eq!(expr("a < b == c > d"), "((a < b) == (c > d))");
    assert_eq!(expr("p || q && r"), "(p || (q && r))");
    assert_eq!(expr("p ^^ q || r"), "((p ^^ q) || r)");
    assert_eq!(expr("p && q ^^ r"), "((p && q) ^^ r)");
    assert_eq!(expr("p ? a : q ? b : c"), "(p ? a : (q ? b : c))");
    assert_eq!(expr("p ? a = b : c"), "(p ? (a = b) : c)");
    assert_eq!(expr("a = b = c"), "(a = (b = c))");
    assert_eq!(expr("a += b *= c"), "(a += (b *= c))");
    assert_eq!(expr("(a, b)"), "(a, b)");
    assert_eq!(expr("(a = b, c)"), "((a = b), c)");
    assert_eq!(expr("a++ + ++b"), "((a++) + (++b))");
    assert_eq!(expr("-a++"), "(-(a++))");
    assert_eq!(expr("++a.x"), "(++a.x)");
    // Reserved operators are parsed at their C precedence; the checker rejects them.
    assert_eq!(expr("a | b ^ c & d"), "(a | (b ^ (c & d)))");
    assert_eq!(expr("a << b + c"), "(a << (b + c))");
    assert_eq!(expr("a < b << c"), "(a < (b << c))");
    assert_eq!(expr("a == b & c"), "((a == b) & c)");
    assert_eq!(expr("a % b * c"), "((a % b) * c)");
    assert_eq!(expr("~a"), "(~a)");
    assert_eq!(expr("a %= b"), "(a %= b)");
    assert_eq!(expr("a <<= b >>= c"), "(a <<= (b >>= c))");
    assert_eq!(expr("a &= b |= c ^= d"), "(a &= (b |= (c ^= d)))");
}

#[test]
fn postfix_calls_and_constructors() {
    assert_eq!(expr("vec4(a, b, c, d).xyz[1]"), "vec4(a, b, c, d).xyz[1]");
    assert_eq!(expr("f(a)[0].y"), "f(a)[0].y");
    assert_eq!(expr("g()"), "g()");
    assert_eq!(expr("g(void)"), "g()");
    assert_eq!(expr("mat3(1.0)[2][1]"), "mat3(1.0)[2][1]");
    assert_eq!(expr_v("float[3](a, b, c)[1]", 120), "float[3](a, b, c)[1]");
    assert_eq!(expr_v("float[](a, b)", 120), "float[](a, b)");
    assert_eq!(expr_v("mat2x3(a)", 120), "mat2x3(a)");
    assert_eq!(
        expr("1.5e3 + .5 + 2. + 1e-2"),
        "(((1500.0 + 0.5) + 2.0) + 0.01)"
    );
    assert_eq!(expr("0x1F + 017 + 9"), "((31 + 15) + 9)");
    assert_eq!(expr("true ? 1.0 : 0.0"), "(true ? 1.0 : 0.0)");
}

#[test]
fn spans_cover_whole_expressions() {
    let src = "void f() { x = (a + b) * c[1]; }";
    let ast = parse_ok(src);
    let ExternalDecl::Function(f) = &ast.decls[0] else {
        panic!()
    };
    let StmtKind::Expr(e) = f.body[0].kind else {
        panic!()
    };
    let Expr::Assign(None, lhs, rhs) = ast.expr(e) else {
        panic!()
    };
    let span = |id| {
        let s = ast.span(id);
        (s.start.col, s.end.col)
    };
    assert_eq!(span(e), (12, 30));
    assert_eq!(span(*lhs), (12, 13));
    // `(a + b) * c[1]` starts at the parenthesis.
    assert_eq!(span(*rhs), (16, 30));
    assert_eq!((f.body[0].span.start.col, f.body[0].span.end.col), (12, 31));
    assert_eq!((f.end.start.col, f.end.end.col), (32, 33));
}

#[test]
fn declarations() {
    let ast = parse_ok(
        "#version 120
const float k = 1.0, m[2] = float[2](1.0, 2.0);
attribute vec4 pos;
uniform sampler2D tex;
uniform mat4 mvp[2];
varying vec3 n;
centroid varying vec2 uv;
invariant varying vec4 w;
invariant centroid varying vec4 w2;
invariant gl_Position, w;
uniform float u = 2.0;
float[3] arr;
struct S { float a, b[2]; vec3 c; } s1, s2;
struct T { S s; mat2x3 m; };
T t;
struct { int i; } anon;
vec4 f(const in vec4 a, out float b[2], inout S c);
void g(void);
void g(void) { }
float h(float) ;
vec4[2] ret(vec4 [6]);
",
    );
    let d = &ast.decls;
    assert_eq!(d.len(), 20);
    let vars = |i: usize| match &d[i] {
        ExternalDecl::Declaration(Declaration::Vars(v)) => v,
        other => panic!("decl {i}: {other:?}"),
    };
    assert_eq!(vars(0).ty.storage, Some(Storage::Const));
    assert_eq!(vars(0).vars.len(), 2);
    assert!(matches!(vars(0).vars[1].array, Some(ArraySpec::Sized(_))));
    assert_eq!(vars(5).ty.storage, Some(Storage::CentroidVarying));
    assert!(vars(6).ty.invariant && vars(6).ty.storage == Some(Storage::Varying));
    assert!(vars(7).ty.invariant && vars(7).ty.storage == Some(Storage::CentroidVarying));
    let ExternalDecl::Declaration(Declaration::Invariant(names, _)) = &d[8] else {
        panic!()
    };
    assert_eq!(
        names.iter().map(|n| n.name.as_str()).collect::<Vec<_>>(),
        ["gl_Position", "w"]
    );
    assert!(vars(9).vars[0].init.is_some());
    assert!(matches!(vars(10).ty.spec.array, Some(ArraySpec::Sized(_))));
    let TypeKind::Struct(s) = &vars(11).ty.spec.kind else {
        panic!()
    };
    assert_eq!(s.name.as_ref().unwrap().name, "S");
    assert_eq!(s.fields.len(), 2);
    assert_eq!(s.fields[0].names.len(), 2);
    assert_eq!(vars(11).vars.len(), 2);
    assert!(vars(12).vars.is_empty());
    assert!(matches!(&vars(13).ty.spec.kind, TypeKind::Named(n) if n.name == "T"));
    let TypeKind::Struct(s) = &vars(14).ty.spec.kind else {
        panic!()
    };
    assert!(s.name.is_none());
    let ExternalDecl::Prototype(p) = &d[15] else {
        panic!()
    };
    assert_eq!(p.params.len(), 3);
    assert!(p.params[0].is_const && p.params[0].dir == ParamDir::In);
    assert_eq!(p.params[1].dir, ParamDir::Out);
    assert!(p.params[1].array.is_some());
    assert_eq!(p.params[2].dir, ParamDir::InOut);
    let ExternalDecl::Prototype(g) = &d[16] else {
        panic!()
    };
    assert!(g.params.is_empty());
    assert!(matches!(&d[17], ExternalDecl::Function(f) if f.body.is_empty()));
    let ExternalDecl::Prototype(h) = &d[18] else {
        panic!()
    };
    assert!(h.params[0].name.is_none());
    let ExternalDecl::Prototype(r) = &d[19] else {
        panic!()
    };
    assert!(r.ret.spec.array.is_some() && r.params[0].ty.array.is_some());
}

#[test]
fn statements_round_trip() {
    let src = "void main() {
    int i = 0;
    for (int j = 0, k = 1; j < 4; j++) {
        if (j == 2) continue; else if (j == 3) break;
        i += j;
    }
    for (;;) { break; }
    while (bool b = i > 0) { i--; }
    while (i < 10) i++;
    do { i--; } while (i > 0);
    {
        float i = 1.0;
        ;
    }
    if (i > 2) discard;
    return;
}
";
    let printed = print(&parse_ok(src));
    let want = "void main() {
    int i = 0;
    for (int j = 0, k = 1; (j < 4); (j++)) {
        if ((j == 2)) continue; else if ((j == 3)) break;
        (i += j);
    }
    for (;;) {
        break;
    }
    while (bool b = (i > 0)) {
        (i--);
    }
    while ((i < 10)) (i++);
    do {
        (i--);
    } while ((i > 0));
    {
        float i = 1.0;
        ;
    }
    if ((i > 2)) discard;
    return;
}
";
    assert_eq!(printed, want);
    // And the printout means the same thing.
    assert_eq!(print(&parse_ok(&printed)), printed);
}

#[test]
fn struct_names_versus_expressions() {
    // piglit glsl-1.10 struct/structure-and-field-have-same-name-nested: type names are
    // usable as field and variable names.
    let ast = parse_ok(
        "struct S { vec4 S; };
struct S2 { S S; };
void main() {
    S2 s = S2(S(gl_Vertex));
    gl_Position = s.S.S;
}",
    );
    let ExternalDecl::Function(f) = &ast.decls[2] else {
        panic!()
    };
    let StmtKind::Decl(Declaration::Vars(v)) = &f.body[0].kind else {
        panic!("declaration")
    };
    let init = v.vars[0].init.unwrap();
    let Expr::Call(Callee::Name(n), args) = ast.expr(init) else {
        panic!()
    };
    assert_eq!(n.name, "S2");
    assert!(matches!(ast.expr(args[0]), Expr::Call(Callee::Name(m), _) if m.name == "S"));
    // piglit glsl-1.20 scoping-struct-vs-variable: a variable hides the struct in its scope.
    let ast = parse_ok(
        "struct Name { float a; };
void main() {
    vec4 Name = vec4(1.0);
    Name * Name;
    { Name; }
}
void g() { Name n; }",
    );
    let ExternalDecl::Function(f) = &ast.decls[1] else {
        panic!()
    };
    assert!(matches!(f.body[1].kind, StmtKind::Expr(_)));
    let ExternalDecl::Function(g) = &ast.decls[2] else {
        panic!()
    };
    assert!(matches!(g.body[0].kind, StmtKind::Decl(_)));
    // Struct scope ends with the block.
    let e = errors("void main() { { struct L { float a; }; L x; } L y; }");
    assert_eq!(e, "0:1(47): error: unknown type `L`\n");
    // A constructor statement is an expression, not a declaration.
    let ast = parse_ok("struct S { float a; }; void main() { S(1.0); vec4(1.0); }");
    let ExternalDecl::Function(f) = &ast.decls[1] else {
        panic!()
    };
    assert!(f.body.iter().all(|s| matches!(s.kind, StmtKind::Expr(_))));
    // Built-in uniform struct types are type names.
    parse_ok("void main() { gl_LightSourceParameters l = gl_LightSource[0]; }");
}

#[test]
fn version_gates() {
    // Identifiers in 1.10, keywords in 1.20 (piglit qualifiers/centroid-01, invariant-01).
    parse_ok("uniform vec4 centroid; uniform vec4 invariant; float mat2x3;");
    assert!(errors("#version 120\nuniform vec4 invariant;").contains("0:2(14)"));
    assert_eq!(
        errors("void main() { float a[2]; a.length(); }"),
        "0:1(29): error: method calls such as `.length()` require GLSL 1.20\n"
    );
    parse_ok("#version 120\nvoid main() { float a[2]; a.length(); }");
    assert_eq!(
        errors("float[2] a;"),
        "0:1(6): error: array types such as `float[3]` require GLSL 1.20\n"
    );
    assert_eq!(
        errors("float a[2] = float[2](1.0, 2.0);"),
        "0:1(12): error: array initializers require GLSL 1.20\n0:1(19): error: array constructors require GLSL 1.20\n"
    );
    // piglit post-increment-in-array-size.vert (1.10).
    assert!(errors("void main() { float[a+++4 ? 1:1] f; }").contains("require GLSL 1.20"));
    // precision is reserved in 1.20 and an identifier in 1.10 (glslparsertest precision-01).
    assert_eq!(
        errors("highp vec4 light;"),
        "0:1(1): error: syntax error: expected a declaration, found identifier `highp`\n"
    );
    assert_eq!(
        errors("#version 120\nprecision mediump float;"),
        "0:2(1): error: illegal use of reserved word `precision`\n0:2(11): error: illegal use of reserved word `mediump`\n"
    );
    assert_eq!(
        errors("#version 120\nmediump vec4 x;"),
        "0:2(1): error: illegal use of reserved word `mediump`\n"
    );
    // Embedded struct definitions: 1.10 yes, 1.20 no (embedded-struct-01).
    parse_ok("struct T { struct U { float f; } u; }; U x;");
    assert!(
        errors("#version 120\nstruct T { struct { float f; } s; };").contains("embedded struct")
    );
    // Local prototypes: hoisted in 1.10, an error in 1.20.
    let ast =
        parse_ok("void main() { float foo(float x); foo(1.0); }\nfloat foo(float x) { return x; }");
    assert!(matches!(&ast.decls[0], ExternalDecl::Prototype(p) if p.name.name == "foo"));
    assert_eq!(ast.decls.len(), 3);
    assert!(errors("#version 120\nvoid main() { float foo(float x); }")
        .contains("not allowed inside functions"));
    assert!(errors("void main() { float foo(float x) { return x; } }")
        .contains("not allowed inside functions"));
}

#[test]
fn grammar_errors_with_locations() {
    let cases: &[(&str, &str)] = &[
        // piglit assignment-without-rhs
        ("void main() {\n  float x = ;\n}", "0:2(13): error: syntax error: expected an expression, found `;`\n"),
        // piglit two-immediate-float-constants-without-operator
        ("void main() { float x = 1.0 2.0; }", "0:1(29): error: syntax error: expected `,`, `=` or `;` in the declaration, found floating-point constant `2.0`\n"),
        // piglit main-without-return-type
        ("main() { }", "0:1(1): error: syntax error: expected a declaration, found identifier `main`\n"),
        // piglit declarations/bad-array-type-*
        ("B x[1];", "0:1(1): error: unknown type `B`\n"),
        ("void b(B x[1]);", "0:1(8): error: unknown type `B`\n"),
        ("struct A { B x[1]; };", "0:1(12): error: unknown type `B`\n"),
        // piglit qualifiers/in-01, out-02
        ("in vec4 foo;", "0:1(1): error: `in`, `out` and `inout` are only allowed on function parameters in GLSL 1.10/1.20\n"),
        ("void main() { out vec4 foo; }", "0:1(15): error: `in`, `out` and `inout` are only allowed on function parameters in GLSL 1.10/1.20\n"),
        // piglit qualifiers/invariant-08
        ("#version 120\nstruct x { invariant vec4 y; };", "0:2(12): error: struct members cannot have qualifiers\n"),
        // piglit structure-and-array-operations/anonymous-struct, array-multidimensional*
        ("struct S { float f; };\nstruct T { S; };", "0:2(13): error: syntax error: a struct member needs a name (anonymous members are not allowed)\n"),
        ("uniform vec4 a[1][1];", "0:1(18): error: arrays of arrays are not allowed in GLSL 1.10/1.20\n"),
        ("struct S { };", "0:1(1): error: a struct must have at least one member\n"),
        // piglit special-characters/digraph-open-bracket and literals/invalid-string
        ("void main()\n<%\n}", "0:2(1): error: syntax error: expected `;` or `{` after the function header, found `<`\n"),
        ("void main() { int i = \"1\"; }", "0:1(23): error: invalid character `\"`\n0:1(25): error: invalid character `\"`\n"),
        ("void main() { a + b = c; }", "0:1(15): error: syntax error: the left-hand side of an assignment must be a unary expression\n"),
        ("void main() { if (a) }", "0:1(22): error: syntax error: expected an expression, found `}`\n"),
        ("void main() {", "0:1(14): error: syntax error: expected `}` to close the block, found end of input\n"),
        ("#version 120\ncentroid vec4 x;", "0:2(10): error: syntax error: `centroid` must be followed by `varying`\n"),
        ("void f(uniform float x);", "0:1(8): error: storage qualifiers other than `const` are not allowed on parameters\n"),
        ("void f(struct S { float a; } s);", "0:1(8): error: struct definitions are not allowed in parameter lists\n"),
        ("void main() { while (float x) {} }", "0:1(29): error: syntax error: expected `=` after the variable declared in a condition (it must be initialized), found `)`\n"),
    ];
    for (src, want) in cases {
        assert_eq!(&errors(src), want, "for {src}");
    }
}

#[test]
fn several_errors_are_reported() {
    let log = errors(
        "void main() {
    float a = ;
    a = 1.0 +;
    float b = 2.0;
    b = );
}
float ok;
int = 3;
void g() { }",
    );
    let lines: Vec<&str> = log.lines().collect();
    assert_eq!(lines.len(), 4, "{log}");
    assert!(lines[0].starts_with("0:2(15)"));
    assert!(lines[1].starts_with("0:3(14)"));
    assert!(lines[2].starts_with("0:5(9)"));
    assert!(lines[3].starts_with("0:8(5)"));
    // Recovery keeps the good declarations.
    let mut d = Diagnostics::default();
    let ast = parse(&["void main() { x = ; }\nfloat ok;\nvoid g() { }"], &mut d);
    assert_eq!(ast.decls.len(), 3);
}

#[test]
fn pragmas_outside_functions_only() {
    // glslparsertest pragma-01 (pass) and pragma-03..06 (fail).
    parse_ok("#pragma optimize(on)\n#pragma debug(off)\nvoid main() {\n}\n#pragma debug(on)\n#pragma optimize(off)\n");
    assert_eq!(
        errors("void main()\n{\n#pragma debug(off)\n}\n"),
        "0:3(1): error: `#pragma debug` is only allowed outside function definitions\n"
    );
    // Unknown pragmas are fine anywhere (pragma-07).
    parse_ok("void main() {\n#pragma unlikely_to_be_recognized\n}\n");
}

#[test]
fn nesting_is_limited_not_a_stack_overflow() {
    for depth in [MAX_NESTING as usize - 10, 100_000] {
        let src = format!(
            "void main() {{ float x = {}1.0{}; }}",
            "(".repeat(depth),
            ")".repeat(depth)
        );
        let mut d = Diagnostics::default();
        parse(&[&src], &mut d);
        if depth < MAX_NESTING as usize {
            assert!(d.list.is_empty(), "{}", d.render());
        } else {
            assert_eq!(d.list.len(), 1, "{}", d.render());
            assert_eq!(d.list[0].kind, Kind::Limit);
        }
    }
    let src = format!("void main() {{ {} }}", "{".repeat(100_000));
    let mut d = Diagnostics::default();
    parse(&[&src], &mut d);
    assert_eq!(d.list[0].kind, Kind::Limit);
    let src = format!("void main() {{ {} x = 1; }}", "if (true) ".repeat(100_000));
    let mut d = Diagnostics::default();
    parse(&[&src], &mut d);
    assert_eq!(d.list[0].kind, Kind::Limit);
    // Long flat chains are not nesting, but they make deep trees, which are bounded too.
    let ok = MAX_EXPR_DEPTH as usize - 2;
    let src = format!(
        "void main() {{ float x = 1.0{}; bool b = {}true; }}",
        " + 1.0".repeat(ok),
        "!".repeat(ok)
    );
    parse_ok(&src);
    for chain in [" + 1.0", " , 1.0", "[0]", ".x"] {
        let src = format!("void main() {{ float x = (a{}); }}", chain.repeat(50_000));
        let mut d = Diagnostics::default();
        let ast = parse(&[&src], &mut d);
        assert_eq!(d.list.len(), 1, "{chain}: {}", d.render());
        assert_eq!(d.list[0].kind, Kind::Limit);
        assert!(ast.decls.is_empty());
    }
}
