//! Per-draw varyings (`opt::propagate_per_draw_varyings`): which varyings the linker moves into
//! the fragment stage, and that doing so does not change what a fragment computes. The check
//! runs both links of a program on the reference interpreter in f64: the vertex stage at the
//! three corners of a triangle, the fragment inputs interpolated from those outputs as the
//! rasterizer would, then a quad of fragments; the two programs' colours must agree (the
//! interpolated inputs are rounded to f32, hence the tolerance).

use std::path::PathBuf;
use tessera_glsl::interp::{run_quad, run_vertex, EchoSampler, Env, LaneResult, Limits, Quad};
use tessera_glsl::ir::ScalarType;
use tessera_glsl::{compile, link, LinkOptions, Program, Stage};

fn links(vs: &str, fs: &str) -> (Program, Program) {
    let v = compile(Stage::Vertex, &[vs]);
    let f = compile(Stage::Fragment, &[fs]);
    assert!(v.ok && f.ok, "{}\n{}", v.info_log, f.info_log);
    let kept = LinkOptions {
        keep_per_draw_varyings: true,
        ..LinkOptions::default()
    };
    let propagated = link(&[&v, &f], &LinkOptions::default()).unwrap_or_else(|e| panic!("{e}"));
    let kept = link(&[&v, &f], &kept).unwrap_or_else(|e| panic!("{e}"));
    (propagated, kept)
}

/// The varyings (by name, without the component) the fragment stage of `p` still reads.
fn varyings(p: &Program) -> Vec<String> {
    let mut names: Vec<String> = p
        .fragment
        .inputs
        .iter()
        .map(|i| i.name.split('.').next().unwrap_or(&i.name).to_string())
        .collect();
    names.dedup();
    names
}

/// A uniform block for `p` whose values depend only on each entry's name, element and `seed`
/// (so two links of one program agree whatever their layouts): floats in [0.1, 1.5)
/// (positive, so `pow` and `sqrt` stay defined), ints and bools 1, sampler units 0.
fn block(p: &Program, seed: u32) -> Vec<u32> {
    let mut words = vec![0u32; p.block_words as usize];
    for e in &p.uniforms {
        let name = e
            .name
            .bytes()
            .fold(seed, |h, b| h.wrapping_mul(31).wrapping_add(b as u32));
        for k in 0..e.components * e.array_len {
            let mut state = name.wrapping_add(k).wrapping_mul(2_654_435_761) | 1;
            for _ in 0..3 {
                state ^= state << 13;
                state ^= state >> 17;
                state ^= state << 5;
            }
            let value = match e.ty {
                ScalarType::Float => {
                    (0.1 + 1.4 * (state >> 8) as f32 / (1u32 << 24) as f32).to_bits()
                }
                ScalarType::Int | ScalarType::Bool => 1,
            };
            words[(e.offset + k) as usize] = value;
        }
    }
    for s in &p.fragment.samplers {
        let e = &p.uniforms[s.unit_entry as usize];
        words[(e.offset + s.element * e.components) as usize] = 0;
    }
    words
}

/// The colour outputs of a quad of `p` inside a triangle whose vertex inputs are `corners`.
fn shade(p: &Program, uniforms: &[u32], corners: &[Vec<f32>; 3]) -> Vec<f64> {
    let env = Env {
        uniforms,
        sampler: &EchoSampler,
        limits: Limits::default(),
    };
    let outputs: Vec<Vec<f64>> = corners
        .iter()
        .map(|c| {
            let inputs: Vec<f32> = p
                .vertex
                .inputs
                .iter()
                .enumerate()
                .map(|(i, _)| c[i % c.len()])
                .collect();
            run_vertex::<f64>(&p.vertex, &env, &inputs)
                .expect("vertex stage")
                .iter()
                .map(|s| s.as_f64())
                .collect()
        })
        .collect();
    let weights = [
        [0.2, 0.3, 0.5],
        [0.25, 0.3, 0.45],
        [0.2, 0.35, 0.45],
        [0.25, 0.35, 0.4],
    ];
    let lane = |w: &[f64; 3]| -> Vec<f32> {
        p.varyings
            .iter()
            .map(|l| {
                let s = l.front as usize;
                (0..3).map(|v| w[v] * outputs[v][s]).sum::<f64>() as f32
            })
            .collect()
    };
    let quad = Quad::new(3.0, 5.0, weights.map(|w| lane(&w)));
    let mut colours = Vec::new();
    for result in run_quad::<f64>(&p.fragment, &env, &quad).expect("fragment stage") {
        match result {
            LaneResult::Shaded(o) => colours.extend(o.iter().map(|s| s.as_f64())),
            other => colours.push(if other == LaneResult::Discarded {
                -1.0
            } else {
                -2.0
            }),
        }
    }
    colours
}

/// Asserts that both links of the pair compute the same colours on a few triangles.
fn assert_same_colours(name: &str, propagated: &Program, kept: &Program) {
    for seed in 1..6 {
        let uniforms_p = block(propagated, seed);
        let uniforms_k = block(kept, seed);
        let corner = |k: u32| -> Vec<f32> {
            (0..16)
                .map(|i| ((i * 7 + k * 3 + seed) % 11) as f32 / 5.0 - 1.0)
                .collect()
        };
        let corners = [corner(0), corner(1), corner(2)];
        let a = shade(propagated, &uniforms_p, &corners);
        let b = shade(kept, &uniforms_k, &corners);
        assert_eq!(a.len(), b.len(), "{name}");
        for (x, y) in a.iter().zip(&b) {
            let same = (x.is_nan() && y.is_nan()) || (x - y).abs() <= 1e-4 * x.abs().max(1.0);
            assert!(same, "{name}, seed {seed}: {a:?} against {b:?}");
        }
    }
}

fn tutorial_dir() -> Option<PathBuf> {
    let d = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shaders/tutorial");
    d.is_dir().then_some(d)
}

#[test]
fn tutorial_programs_compute_the_same_colours_with_fewer_varyings() {
    let Some(dir) = tutorial_dir() else {
        eprintln!("tutorial shaders not found: skipping");
        return;
    };
    let mut moved = 0;
    for entry in std::fs::read_dir(&dir).expect("tutorial directory") {
        let path = entry.expect("entry").path();
        if path.extension().is_none_or(|e| e != "vert") {
            continue;
        }
        let name = path
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or("?")
            .to_string();
        let vs = std::fs::read_to_string(&path).expect("vertex shader");
        let fs = std::fs::read_to_string(path.with_extension("frag")).expect("fragment shader");
        let (propagated, kept) = links(&vs, &fs);
        assert!(
            propagated.fragment.inputs.len() <= kept.fragment.inputs.len(),
            "{name}"
        );
        moved += kept.fragment.inputs.len() - propagated.fragment.inputs.len();
        assert_same_colours(&name, &propagated, &kept);
        if name == "spotlight_pixel" {
            // diffuse, ambient and ambientGlobal are material times light colours, halfVector
            // is GL state: only the normal, the light direction and the distance vary.
            assert_eq!(varyings(&propagated), ["normal", "lightDir", "dist"]);
            assert_eq!(kept.fragment.inputs.len(), 22);
        }
    }
    assert!(moved >= 40, "only {moved} varying components moved");
}

const FS: &str = "varying vec4 v;\nvoid main()\n{\n\tgl_FragColor = v * 0.5 + 0.25;\n}\n";

#[test]
fn per_draw_varyings_move_to_the_fragment_stage() {
    let cases = [
        ("constant", "v = vec4(0.1, 0.2, 0.3, 0.4);"),
        ("uniform", "v = u;"),
        (
            "arithmetic",
            "v = normalize(u) * pow(u.x, 3.0) + gl_LightSource[0].diffuse;",
        ),
        ("matrix", "v = gl_ModelViewMatrix * u;"),
        ("selected", "v = u.x > 0.5 ? u : u.wzyx;"),
        ("overwritten", "v = u; v = v * 2.0;"),
        ("uniform index", "v = w[int(u.x * 2.0)];"),
    ];
    for (name, body) in cases {
        let vs = format!(
            "uniform vec4 u;\nuniform vec4 w[3];\nvarying vec4 v;\nvoid main()\n{{\n\t{body}\n\tgl_Position = gl_Vertex;\n}}\n"
        );
        let (propagated, kept) = links(&vs, FS);
        assert!(
            varyings(&propagated).is_empty(),
            "{name}: {:?}",
            varyings(&propagated)
        );
        assert_eq!(varyings(&kept), ["v"], "{name}");
        assert!(
            propagated
                .vertex
                .outputs
                .iter()
                .all(|o| !o.name.starts_with("v.")),
            "{name}: the vertex stage still writes v"
        );
        assert_same_colours(name, &propagated, &kept);
    }
}

#[test]
fn varyings_that_may_differ_per_vertex_stay() {
    let cases = [
        ("attribute", "v = u + gl_Vertex;"),
        (
            "conditional",
            "v = u;\n\tif (gl_Vertex.x > 0.0)\n\t\tv = u * 2.0;",
        ),
        ("loop", "for (int i = 0; i < n; i++)\n\t\tv += u;"),
        (
            "early return",
            "gl_Position = gl_Vertex;\n\tif (gl_Vertex.y > 0.0)\n\t\treturn;\n\tv = u;",
        ),
        ("texture", "v = texture2DLod(s, u.xy, 0.0);"),
    ];
    for (name, body) in cases {
        let vs = format!(
            "uniform vec4 u;\nuniform int n;\nuniform sampler2D s;\nvarying vec4 v;\nvoid main()\n{{\n\tgl_Position = gl_Vertex;\n\t{body}\n}}\n"
        );
        let (propagated, kept) = links(&vs, FS);
        assert_eq!(varyings(&propagated), ["v"], "{name}");
        assert_eq!(propagated.fragment.inputs, kept.fragment.inputs, "{name}");
        assert_same_colours(name, &propagated, &kept);
    }
}

#[test]
fn built_in_varyings_stay() {
    // The colours are clamped and may be flat or two-sided; point sprites replace texture
    // coordinates: the rasterizer must see them.
    let vs = "uniform vec4 u;\nvoid main()\n{\n\tgl_FrontColor = u;\n\tgl_TexCoord[0] = u;\n\tgl_Position = gl_Vertex;\n}\n";
    let fs = "void main()\n{\n\tgl_FragColor = gl_Color + gl_TexCoord[0];\n}\n";
    let (propagated, kept) = links(vs, fs);
    assert_eq!(propagated.fragment.inputs, kept.fragment.inputs);
    assert_eq!(varyings(&propagated), ["gl_Color", "gl_TexCoord[0]"]);
}

#[test]
fn a_propagation_that_would_exceed_the_fragment_uniform_limit_is_not_made() {
    // 12,000 vertex uniform components and 6,000 fragment ones link in GL; copying `v`'s
    // computation into the fragment stage would make that stage read 18,000 (> 16,384).
    let vs = "uniform vec4 a[3000];\nvarying vec4 v;\nvoid main()\n{\n\tv = a[0] + a[2999];\n\tgl_Position = gl_Vertex;\n}\n";
    let fs = "uniform vec4 b[1500];\nvarying vec4 v;\nvoid main()\n{\n\tgl_FragColor = v + b[0] + b[1499];\n}\n";
    let (propagated, kept) = links(vs, fs);
    assert_eq!(varyings(&propagated), ["v"]);
    assert_eq!(propagated.fragment.inputs, kept.fragment.inputs);
}
