//! Checker rules of the GLSL 1.10/1.20 specifications that piglit's compiler tests do not
//! cover, one shader each: whether it compiles, and for errors a fragment of the message.
//! The section of the specification each case comes from is in its comment.

use tessera_glsl::{compile, Stage};

/// Compiles a fragment shader body: `Ok(())` or `Err(info log)`.
fn fs(src: &str) -> Result<(), String> {
    let s = compile(Stage::Fragment, &[src]);
    if s.ok {
        Ok(())
    } else {
        Err(s.info_log)
    }
}

fn ok(src: &str) {
    if let Err(log) = fs(src) {
        panic!("should compile:\n{src}\n{log}");
    }
}

fn err(src: &str, want: &str) {
    match fs(src) {
        Ok(()) => panic!("should fail:\n{src}"),
        Err(log) => assert!(
            log.contains(want),
            "expected `{want}' for:\n{src}\ngot:\n{log}"
        ),
    }
}

#[test]
fn scoping() {
    // 4.2.2: a name may be redeclared in a nested scope, not in the same one.
    ok("void main() { float x = 1.0; { int x = 2; } gl_FragColor = vec4(x); }");
    err("void main() { float x; int x; }", "`x' redeclared");
    // The scope of a declaration starts after its initialiser.
    ok("float x = 1.0; void main() { float x = x + 1.0; gl_FragColor = vec4(x); }");
    // for-init names end with the loop.
    err(
        "void main() { for (int i = 0; i < 2; i++) {} gl_FragColor = vec4(float(i)); }",
        "`i' undeclared",
    );
    // 1.20: a variable hides a function of the same name; in 1.10 they live apart.
    err("#version 120\nfloat f() { return 1.0; } void main() { float f = 2.0; gl_FragColor = vec4(f()); }", "is not a function");
    ok("float f() { return 1.0; } void main() { float f = 2.0; gl_FragColor = vec4(f); }");
    // A structure name is a constructor; a variable may shadow it in an inner scope.
    ok("struct S { float a; }; void main() { S s = S(1.0); { float S = 2.0; gl_FragColor = vec4(S, s.a, 0.0, 1.0); } }");
}

#[test]
fn implicit_conversions_only_in_120() {
    // 4.1.10 (1.20): int to float, and ivecN to vecN; 1.10 has none.
    err(
        "void main() { float f = 1; gl_FragColor = vec4(f); }",
        "cannot be assigned",
    );
    ok("#version 120\nvoid main() { float f = 1; vec2 v = ivec2(1, 2); gl_FragColor = vec4(f + 2, v, 1); }");
    err(
        "#version 120\nvoid main() { int i = 1.0; }",
        "cannot be assigned",
    );
    err(
        "#version 120\nvoid main() { bool b = 1; }",
        "cannot be assigned",
    );
}

#[test]
fn overload_resolution() {
    // 6.1 (1.20): an exact match wins; otherwise one match by conversions; several are
    // ambiguous.
    ok(
        "#version 120\nfloat f(float x) { return x; } float f(int x) { return 2.0; }\n\
        void main() { gl_FragColor = vec4(f(1)); }",
    );
    err(
        "#version 120\nfloat f(float x, int y) { return x; } float f(int x, float y) { return y; }\n\
         void main() { gl_FragColor = vec4(f(1, 1)); }",
        "ambiguous",
    );
    err(
        "void main() { gl_FragColor = vec4(sin(1)); }",
        "no matching function for call to `sin(int)'",
    );
    ok("#version 120\nvoid main() { gl_FragColor = vec4(sin(1)); }");
    // A user signature hides every built-in overload of the name (desktop GLSL).
    err(
        "float sin(float x, float y) { return x; } void main() { gl_FragColor = vec4(sin(1.0)); }",
        "no matching function",
    );
    // Functions cannot be overloaded on the return type alone.
    err(
        "float f(float x); int f(float x); void main() {}",
        "redeclared with return type",
    );
}

#[test]
fn functions() {
    err("float f() { } void main() {}", "no return statement");
    err(
        "void f() { return 1.0; } void main() {}",
        "`return' with a value",
    );
    err(
        "float f() { return; } void main() {}",
        "`return' with no value",
    );
    err("int main() { return 0; }", "main() must return void");
    err(
        "void main(float x) {}",
        "main() must not take any parameters",
    );
    err("void f() {} void f() {} void main() {}", "redefined");
    err(
        "void f(out float x) {} void main() { f(1.0); }",
        "`out' argument",
    );
    // Prototype and definition must agree on parameter qualifiers.
    err(
        "void f(out float x); void f(float x) {} void main() {}",
        "qualifiers do not match",
    );
    err("void gl_f() {} void main() {}", "reserved `gl_' prefix");
}

#[test]
fn constructors() {
    // 5.4.1/5.4.2.
    ok("void main() { vec4 a = vec4(1.0); vec4 b = vec4(vec2(1.0), 1.0, 2.0); float c = float(b); gl_FragColor = a + b + c; }");
    err(
        "void main() { vec4 a = vec4(vec3(1.0)); }",
        "too few components",
    );
    err(
        "void main() { vec2 a = vec2(1.0, 2.0, 3.0); }",
        "too many parameters",
    );
    err(
        "void main() { vec2 a = vec2(vec4(1.0), 1.0); }",
        "too many parameters",
    );
    ok("void main() { mat2 m = mat2(1.0); mat3 n = mat3(vec3(1.0), vec3(2.0), vec3(3.0)); gl_FragColor = vec4(m[1], n[2].xy); }");
    // A matrix from a matrix is 1.20.
    err(
        "void main() { mat2 m = mat2(mat3(1.0)); }",
        "requires GLSL 1.20",
    );
    ok("#version 120\nvoid main() { mat2 m = mat2(mat3(1.0)); mat3x2 n = mat3x2(m); gl_FragColor = vec4(n[2], m[0]); }");
    err(
        "struct S { float a; vec2 b; }; void main() { S s = S(1.0); }",
        "takes 2 arguments",
    );
    err(
        "void main() { vec4 v = vec4(gl_FragColor, 1.0); }",
        "too many parameters",
    );
}

#[test]
fn operators() {
    // 5.9: matrix and vector shapes.
    ok("void main() { mat3 m; vec3 v; vec3 a = m * v; vec3 b = v * m; mat3 c = m * m; gl_FragColor = vec4(a + b + c[0], 1.0); }");
    err(
        "void main() { mat3 m; vec2 v; vec3 a = m * v; }",
        "size mismatch for matrix multiplication",
    );
    err(
        "void main() { vec3 a; vec2 b; vec3 c = a + b; }",
        "vector size mismatch",
    );
    err(
        "void main() { vec3 a; bool b = a < a; }",
        "relational operators must be scalar",
    );
    err("void main() { bool b = true + false; }", "must be numeric");
    err(
        "void main() { int a = 1 << 2; }",
        "operator '<<' is reserved",
    );
    err("void main() { int a = ~1; }", "operator '~' is reserved");
    err(
        "void main() { float a; a |= 1; }",
        "operator '|=' is reserved",
    );
    // == compares whole values of any type; structs too.
    ok("struct S { float a; vec2 b; }; void main() { S x = S(1.0, vec2(2.0)); S y = x; gl_FragColor = vec4(float(x == y)); }");
}

#[test]
fn lvalues() {
    // 5.8.
    err(
        "void main() { vec4 v; v.xx = vec2(1.0); }",
        "repeated components",
    );
    ok("void main() { vec4 v = vec4(0.0); v.zx = vec2(1.0); v[1] = 2.0; gl_FragColor = v; }");
    err("const float c = 1.0; void main() { c = 2.0; }", "read-only");
    err(
        "void f(const float x) { x = 1.0; } void main() {}",
        "read-only",
    );
    err("void main() { 1.0 = 2.0; }", "non-lvalue");
    err("void main() { gl_FragCoord.x = 1.0; }", "read-only");
    err("uniform float u; void main() { u++; }", "uniform");
}

#[test]
fn qualifiers() {
    err(
        "attribute vec4 a; void main() {}",
        "only be declared in vertex shaders",
    );
    err(
        "varying int v; void main() {}",
        "`varying' cannot be of type `int'",
    );
    err(
        "void main() { uniform float u; }",
        "must be declared at global scope",
    );
    err("const float c; void main() {}", "must be initialized");
    err(
        "uniform float u; const float c = u; void main() {}",
        "must be a constant expression",
    );
    // Constant expressions include built-in calls on constants.
    ok("const float c = sin(0.5) + max(1.0, 2.0); float a[int(c) + 1]; void main() { gl_FragColor = vec4(c, a[2], 0.0, 1.0); }");
    err(
        "uniform float u = 1.0; void main() {}",
        "uniform initializers require GLSL 1.20",
    );
    ok("#version 120\nuniform float u = 1.0; void main() { gl_FragColor = vec4(u); }");
    err(
        "#version 120\nuniform float v; uniform float u = v; void main() {}",
        "must be a constant expression",
    );
}

#[test]
fn constant_indices_are_bounds_checked() {
    // 4.1.9 / 5.7: a constant index out of range is an error; a dynamic one is clamped.
    err(
        "void main() { float a[3]; a[3] = 1.0; }",
        "array index must be < 3",
    );
    err(
        "void main() { vec3 v; v[3] = 1.0; }",
        "vector index must be < 3",
    );
    err(
        "void main() { mat2 m; vec2 c = m[2]; }",
        "matrix index must be < 2",
    );
    ok("uniform int i; void main() { float a[3]; a[i] = 1.0; gl_FragColor = vec4(a[0]); }");
    // gl_TexCoord without a size accepts constant indices below gl_MaxTextureCoords.
    ok("void main() { gl_FragColor = gl_TexCoord[7]; }");
    err(
        "uniform int i; void main() { gl_FragColor = gl_TexCoord[i]; }",
        "can only be indexed with a constant expression",
    );
    ok("varying vec4 gl_TexCoord[4]; uniform int i; void main() { gl_FragColor = gl_TexCoord[i]; }");
}

#[test]
fn statements() {
    err(
        "void main() { if (1.0) {} }",
        "if-statement condition must be scalar boolean",
    );
    err(
        "void main() { while (1) {} }",
        "loop condition must be scalar boolean",
    );
    ok("void main() { int i = 0; while (bool b = i < 3) { i++; } do { i--; } while (i > 0); gl_FragColor = vec4(float(i)); }");
    let vs = compile(Stage::Vertex, &["void main() { discard; }"]);
    assert!(
        vs.info_log
            .contains("`discard' may only appear in a fragment shader"),
        "{}",
        vs.info_log
    );
    err(
        "void main() { gl_FragColor = vec4(1.0); gl_FragData[1] = vec4(0.0); }",
        "both `gl_FragColor' and `gl_FragData'",
    );
}

#[test]
fn builtin_stage_and_version_gates() {
    err(
        "void main() { gl_FragColor = ftransform(); }",
        "no function with name 'ftransform' in this stage",
    );
    let vs = compile(
        Stage::Vertex,
        &["void main() { gl_Position = vec4(dFdx(1.0)); }"],
    );
    assert!(!vs.ok);
    err(
        "uniform sampler2D s; void main() { gl_FragColor = texture2DLod(s, vec2(0.0), 1.0); }",
        "texture2DLod",
    );
    let vs = compile(
        Stage::Vertex,
        &["uniform sampler2D s; void main() { gl_Position = texture2DLod(s, vec2(0.0), 1.0); }"],
    );
    assert!(vs.ok, "{}", vs.info_log);
    err(
        "void main() { gl_FragColor = vec4(gl_PointCoord, 0.0, 1.0); }",
        "`gl_PointCoord' undeclared",
    );
    ok("#version 120\nvoid main() { gl_FragColor = vec4(gl_PointCoord, 0.0, 1.0); }");
    err(
        "void main() { mat2 m = transpose(mat2(1.0)); }",
        "transpose",
    );
    // The built-in state structures are types.
    ok("void main() { gl_LightSourceParameters l = gl_LightSource[1]; gl_FragColor = l.diffuse; }");
    ok("uniform sampler2DRect r; void main() { gl_FragColor = texture2DRect(r, vec2(3.0)); }");
}
