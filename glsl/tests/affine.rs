//! The affine-position proof (`tessera_glsl::affine`) on the tutorial shaders: fifteen of the
//! sixteen vertex stages compute `gl_Position` as `M * gl_Vertex`, `wave` displaces `z` by
//! `sin()` of the vertex and is refuted with that reason. The evaluated matrix is compared
//! with the matrix written into the uniform block (exact: the proof keeps the shader's
//! products, and the block holds small integers, so every f64 operation is exact).

use tessera_glsl::affine::vertex_affinity;
use tessera_glsl::ir::UniformSource;
use tessera_glsl::{compile, link, LinkOptions, Program, Stage};

fn program(vs: &str, fs: &str) -> Program {
    let v = compile(Stage::Vertex, &[vs]);
    assert!(v.ok, "{}", v.info_log);
    let f = compile(Stage::Fragment, &[fs]);
    assert!(f.ok, "{}", f.info_log);
    link(&[&v, &f], &LinkOptions::default()).expect("links")
}

const FS: &str = "void main() { gl_FragColor = vec4(1.0); }";

/// A block whose every matrix entry named `name` (or every user uniform) holds distinct
/// small integers: entry `k` of the entry's slots is `k + 2`.
fn block_with(p: &Program, name: &str) -> Vec<f32> {
    let mut block = vec![0.0f32; p.block_words as usize];
    for e in &p.uniforms {
        if e.name == name {
            for k in 0..e.components * e.array_len {
                block[(e.offset + k) as usize] = k as f32 + 2.0;
            }
        }
    }
    block
}

#[test]
fn tutorial_vertex_stages() {
    let pairs = tessera_testkit::tutorial_pairs();
    assert_eq!(pairs.len(), 16);
    for (name, vs, fs) in &pairs {
        let p = program(vs, fs);
        let a = vertex_affinity(&p);
        if name == "wave" {
            let why = a.position.expect_err("wave displaces z");
            assert!(
                why.contains("gl_Position") && why.contains("gl_Vertex.x") && why.contains("sin"),
                "{why}"
            );
            continue;
        }
        let map = a.position.unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(p.attributes[map.attribute].name, "gl_Vertex", "{name}");
        assert!(a.clip_vertex.is_none(), "{name} writes no gl_ClipVertex");
        // ftransform() and gl_ModelViewProjectionMatrix * v both read the MVP entry.
        let uses_mvp = p.uniforms.iter().any(|e| {
            matches!(&e.source, UniformSource::State(_)) && e.name == "gl_ModelViewProjectionMatrix"
        });
        assert!(
            uses_mvp,
            "{name}: gl_Position from gl_ModelViewProjectionMatrix"
        );
        let m = map.evaluate(&block_with(&p, "gl_ModelViewProjectionMatrix"));
        for (r, row) in m.iter().enumerate() {
            for (c, &got) in row.iter().take(4).enumerate() {
                // Column-major: entry (row r, column c) is word c * 4 + r, holding c*4+r+2;
                // flatten writes z = 0, so its column 2 multiplies an exact zero.
                let want = if *name == "flatten" && c == 2 {
                    0.0
                } else {
                    (c * 4 + r) as f64 + 2.0
                };
                assert_eq!(got, want, "{name} row {r} column {c}");
            }
            // flatten's z term (M[2][r] * 0.0) lands in the constant column as an exact 0.
            assert_eq!(row[4], 0.0, "{name}: constant");
        }
    }
}

#[test]
fn products_of_user_matrices() {
    let vs = "uniform mat4 proj; uniform mat4 view; attribute vec3 pos;
              void main() { gl_Position = proj * (view * vec4(pos, 1.0)) + vec4(0.5); }";
    let p = program(vs, FS);
    let map = vertex_affinity(&p).position.expect("affine");
    assert_eq!(p.attributes[map.attribute].name, "pos");
    let mut block = vec![0.0f32; p.block_words as usize];
    let word = |n: &str| p.uniforms.iter().find(|e| e.name == n).expect(n).offset as usize;
    // proj = 2 * identity, view = translation by (1, 2, 3): M = 2 * view, c = 0.5.
    let (pr, vi) = (word("proj"), word("view"));
    for k in 0..4 {
        block[pr + k * 5] = 2.0;
        block[vi + k * 5] = 1.0;
    }
    block[vi + 12] = 1.0;
    block[vi + 13] = 2.0;
    block[vi + 14] = 3.0;
    let m = map.evaluate(&block);
    let want = [
        [2.0, 0.0, 0.0, 0.0, 2.5],
        [0.0, 2.0, 0.0, 0.0, 4.5],
        [0.0, 0.0, 2.0, 0.0, 6.5],
        [0.0, 0.0, 0.0, 0.0, 2.5],
    ];
    // pos is a vec3: its w column is never used (the shader's 1.0 is a constant term).
    for r in 0..4 {
        for c in [0, 1, 2, 4] {
            assert_eq!(m[r][c], want[r][c], "row {r} column {c}: {m:?}");
        }
    }
}

#[test]
fn refutations_name_their_reason() {
    let cases = [
        (
            "attribute vec4 p; attribute vec4 q; void main() { gl_Position = p + q; }",
            "two attributes",
        ),
        (
            "attribute vec4 p; void main() { gl_Position = p * p.x; }",
            "multiplies",
        ),
        (
            "uniform bool b; attribute vec4 p; void main() { gl_Position = p; if (b) gl_Position = -p; }",
            "condition",
        ),
        (
            "uniform float t; attribute vec4 p; void main() { gl_Position = p * sin(t); }",
            "sin",
        ),
        (
            "attribute vec4 p; void main() { gl_Position = p; gl_ClipVertex = p * p.y; }",
            "gl_ClipVertex",
        ),
    ];
    for (vs, why) in cases {
        let p = program(vs, FS);
        let a = vertex_affinity(&p);
        let e = match (&a.position, &a.clip_vertex) {
            (Err(e), _) => e.clone(),
            (Ok(_), Some(Err(e))) => e.clone(),
            _ => panic!("{vs}: proved affine"),
        };
        assert!(e.contains(why), "{vs}: {e}");
    }
}

#[test]
fn clip_vertex_from_the_same_attribute() {
    let vs = "void main() { gl_Position = ftransform(); gl_ClipVertex = gl_ModelViewMatrix * gl_Vertex; }";
    let p = program(vs, FS);
    let a = vertex_affinity(&p);
    let pos = a.position.expect("position");
    let clip = a.clip_vertex.expect("written").expect("affine");
    assert_eq!(pos.attribute, clip.attribute);
}
