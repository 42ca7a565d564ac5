//! The translator: every instruction and binding gives GLSL the front-end accepts, errors
//! carry the byte position of the offending token, and the limits are enforced.

use super::{translate, Target};
use crate::ir::Stage;

/// Translates and compiles; panics with the GLSL and its log if the GLSL is rejected.
fn compiles(target: Target, src: &str) -> super::Translation {
    let t = translate(target, src).unwrap_or_else(|e| panic!("{src}\n{e}"));
    let stage = match target {
        Target::Vertex => Stage::Vertex,
        Target::Fragment => Stage::Fragment,
    };
    let shader = crate::compile(stage, &[&t.glsl]);
    assert!(shader.ok, "{}\n{}", t.glsl, shader.info_log);
    t
}

fn error(target: Target, src: &str) -> (usize, String) {
    match translate(target, src) {
        Ok(t) => panic!("accepted:\n{src}\n{}", t.glsl),
        Err(e) => (e.position, e.message),
    }
}

#[test]
fn every_vertex_instruction_compiles() {
    let src = "!!ARBvp1.0
ADDRESS A0;
TEMP R0, R1, R2;
PARAM c[4] = { program.local[0..1], {1, 2, 3, 4}, 0.5 };
ATTRIB p = vertex.position;
OUTPUT o = result.color;
ABS R0, p; ADD R0, R0, c[0]; ARL A0.x, R0.x; DP3 R1, R0, c[1]; DP4 R1.x, R0, p;
DPH R1.y, R0, c[2]; DST R2, R0, R1; EX2 R2.z, R0.w; EXP R2, R0.x; FLR R0, R2;
FRC R1, R2; LG2 R1.w, R1.x; LIT R2, R1; LOG R1, -R2.y; MAD R0, R1, R2, c[A0.x + 1];
MAX R0, R0, -R1.zwxy; MIN R0.xz, R0, R1; MOV R1, c[A0.x]; MUL R1, R1, vertex.attrib[3];
POW R2.x, R1.x, R0.y; RCP R2.y, R2.x; RSQ R2.z, -R2.y; SGE R0, R1, R2; SLT R1, R0, R2;
SUB R2, R2, R0; SWZ R0, R1, 0, -1, -x, w; XPD R1, R0, R2;
MOV result.position, R0; MOV o, R1; MOV result.texcoord[2], R2;
MOV result.color.back.secondary, R0; MOV result.fogcoord.x, R1; MOV result.pointsize.x, R2;
END";
    let t = compiles(Target::Vertex, src);
    assert_eq!(t.instructions, 33);
    assert_eq!(t.temporaries, 3);
    assert_eq!(t.address_registers, 1);
    assert_eq!(t.attrib_bindings, vec![(super::attrib_name(3), 3)]);
}

#[test]
fn every_fragment_instruction_compiles() {
    let src = "!!ARBfp1.0
OPTION ARB_fog_exp2;
OPTION ARB_precision_hint_nicest;
TEMP R0, R1, R2;
PARAM k = program.env[3];
ABS_SAT R0, fragment.color; CMP R1, R0, k, fragment.texcoord[1]; COS R2.x, R0.y;
SIN R2.y, R0.z; SCS R2.xy, R0.x; LRP_SAT R0, R1, R2, k; KIL -R0.xyzz;
TEX R0, fragment.texcoord[0], texture[0], 2D; TXP R1, R0, texture[1], 3D;
TXB R2, R1, texture[2], CUBE; TEX R2.rgb, R2, texture[3], RECT; TEX R1, R1, texture[4], 1D;
DP3 R0.a, R0, fragment.position; MOV R0.z, fragment.fogcoord.x;
MOV result.color, R0; MOV result.depth.z, R1;
END";
    let t = compiles(Target::Fragment, src);
    assert_eq!(t.tex_instructions, 6);
    assert_eq!(t.alu_instructions, 10);
    // KIL reads R0, written by LRP: a second indirection; TXP reads R0 from TEX, a third.
    assert!(t.tex_indirections >= 2, "{}", t.tex_indirections);
}

#[test]
fn shadow_targets_need_the_option() {
    let body = "TEX result.color, fragment.texcoord[0], texture[0], SHADOW2D;\nEND";
    let (_, msg) = error(Target::Fragment, &format!("!!ARBfp1.0\n{body}"));
    assert!(msg.contains("SHADOW2D"), "{msg}");
    for t in ["SHADOW1D", "SHADOW2D", "SHADOWRECT"] {
        for op in ["TEX", "TXP", "TXB"] {
            compiles(
                Target::Fragment,
                &format!(
                    "!!ARBfp1.0\nOPTION ARB_fragment_program_shadow;\n\
                     {op} result.color, fragment.texcoord[0], texture[0], {t};\nEND"
                ),
            );
        }
    }
}

#[test]
fn every_state_binding_compiles() {
    let bindings = [
        "state.material.ambient",
        "state.material.back.diffuse",
        "state.material.front.specular",
        "state.material.emission",
        "state.material.shininess",
        "state.light[1].ambient",
        "state.light[0].diffuse",
        "state.light[7].specular",
        "state.light[2].position",
        "state.light[2].attenuation",
        "state.light[2].spot.direction",
        "state.light[2].half",
        "state.lightmodel.ambient",
        "state.lightmodel.scenecolor",
        "state.lightmodel.back.scenecolor",
        "state.lightprod[0].ambient",
        "state.lightprod[1].back.diffuse",
        "state.lightprod[1].front.specular",
        "state.texgen.eye.s",
        "state.texgen[3].object.q",
        "state.fog.color",
        "state.fog.params",
        "state.clip[5].plane",
        "state.point.size",
        "state.point.attenuation",
        "state.texenv[2].color",
        "state.depth.range",
        "state.matrix.modelview.row[0]",
        "state.matrix.projection.inverse.row[1]",
        "state.matrix.mvp.transpose.row[2]",
        "state.matrix.texture[3].invtrans.row[3]",
        "state.matrix.modelview[0].row[3]",
        "state.matrix.program[7].row[1]",
        "state.matrix.program[0].invtrans.row[2]",
    ];
    for target in [Target::Vertex, Target::Fragment] {
        let mut src = format!("{}\nTEMP t;\n", target.header());
        for (i, b) in bindings.iter().enumerate() {
            src.push_str(&format!("PARAM p{i} = {b};\nADD t, t, p{i};\n"));
        }
        src.push_str(
            "PARAM m[] = { state.matrix.mvp, state.matrix.texture.row[1..2] };\n\
             ADD t, t, m[5];\nMOV result.color, t;\nEND\n",
        );
        let t = compiles(target, &src);
        assert_eq!(t.parameters, bindings.len() as u32 + 6);
    }
}

#[test]
fn options_and_inputs_compile() {
    compiles(
        Target::Vertex,
        "!!ARBvp1.0\nOPTION ARB_position_invariant;\nTEMP t;\n\
         ADD t, vertex.normal, vertex.color.secondary;\nADD t, t, vertex.fogcoord;\n\
         ADD t, t, vertex.texcoord[7];\nADD t, t, vertex.color.primary;\n\
         MOV result.color.front.primary, t;\nEND",
    );
    let t = compiles(
        Target::Fragment,
        "!!ARBfp1.0\nOPTION ARB_fragment_coord_pixel_center_integer;\n\
         MOV result.color, fragment.position;\nEND",
    );
    assert!(
        t.glsl.contains("gl_FragCoord - vec4(0.5, 0.5, 0.0, 0.0)"),
        "{}",
        t.glsl
    );
    for fog in ["ARB_fog_linear", "ARB_fog_exp"] {
        compiles(
            Target::Fragment,
            &format!("!!ARBfp1.0\nOPTION {fog};\nMOV result.color, fragment.color.secondary;\nEND"),
        );
    }
}

#[test]
fn errors_carry_the_byte_position() {
    let cases: &[(Target, &str, &str, &str)] = &[
        // (target, program, the text the error must point at, part of the message)
        (Target::Vertex, "!!ARBvp1.0\nMOV R0, R1;\nEND", "R0", "not declared"),
        (Target::Vertex, "!!ARBvp1.0\nTEMP a;\nMOV a, b;\nEND", "b;", "not declared"),
        (Target::Vertex, "!!ARBvp1.0\nTEMP a;\nTEMP a;\nEND", "a;\nEND", "already"),
        (Target::Vertex, "!!ARBvp1.0\nTEMP a;\nFOO a, a;\nEND", "FOO", "unknown instruction"),
        (Target::Vertex, "!!ARBvp1.0\nTEMP a;\nMOV a.xyx, a;\nEND", "xyx", "write mask"),
        (Target::Vertex, "!!ARBvp1.0\nTEMP a;\nMOV a, a.xy;\nEND", "xy;", "swizzle"),
        (Target::Vertex, "!!ARBvp1.0\nTEMP a;\nRCP a, a;\nEND", ";\nEND", "expected `.'"),
        (Target::Vertex, "!!ARBvp1.0\nTEMP a;\nMOV a, a\nEND", "END", "expected `;'"),
        (Target::Vertex, "!!ARBvp1.0\nTEMP a;\n", "", "missing `END'"),
        (Target::Fragment, "!!ARBfp1.0\nTEMP a;\nARL a.x, a.x;\nEND", "ARL", "unknown"),
        (Target::Vertex, "!!ARBvp1.0\nTEMP a;\nMOV_SAT a, a;\nEND", "MOV_SAT", "unknown"),
        (Target::Vertex, "!!ARBvp1.0\nPARAM p = state.light[8].ambient;\nEND", "[8]", "out of range"),
        (Target::Vertex, "!!ARBvp1.0\nPARAM p = program.env[256];\nEND", "256", "out of range"),
        (Target::Vertex, "!!ARBvp1.0\nPARAM p = program.local[4096];\nEND", "4096", "out of range"),
        (Target::Vertex, "!!ARBvp1.0\nPARAM p = state.matrix.mvp;\nEND", "state", "array"),
        (Target::Vertex, "!!ARBvp1.0\nPARAM p[3] = { 1, 2 };\nEND", "3]", "3 elements"),
        (Target::Vertex, "!!ARBvp1.0\nOPTION ARB_position_invariant;\nMOV result.position, vertex.color;\nEND", "position,", "position-invariant"),
        (Target::Fragment, "!!ARBfp1.0\nOPTION ARB_fog_exp;\nOPTION ARB_fog_linear;\nEND", "ARB_fog_linear", "two fog"),
        (Target::Fragment, "!!ARBfp1.0\nTEX result.color, fragment.texcoord[0], texture[0], 2D;\nTEX result.color, fragment.texcoord[0], texture[0], 3D;\nEND", "3D", "two targets"),
        (Target::Vertex, "!!ARBvp1.0\nPARAM p = state.matrix.palette[0].row[0];\nEND", "palette", "ARB_matrix_palette"),
        (Target::Vertex, "!!ARBvp1.0\nPARAM p = state.matrix.program[8].row[0];\nEND", "[8]", "out of range"),
        (Target::Vertex, "!!ARBvp1.0\nMOV result.color, vertex.weight;\nEND", "vertex.weight", "ARB_vertex_blend"),
        (Target::Vertex, "!!ARBvp1.0\nADDRESS A;\nPARAM p[2] = {1, 2};\nMOV result.color, p[A.x + 4096];\nEND", "4096]", "-4095 to 4095"),
        (Target::Vertex, "!!ARBvp1.0\nTEMP a;\nMOV a, a;\n@\nEND", "@", "unexpected character"),
        (Target::Vertex, "!!ARBvp1.0\nTEMP a;\nSWZ a, -a, x, y, z, w;\nEND", "-a", "no sign"),
        (Target::Vertex, "!!ARBvp1.0\nTEMP a;\nADD a, vertex.position, vertex.attrib[0];\nEND", "vertex.attrib", "alias"),
        (Target::Vertex, "!!ARBvp1.0\nTEMP a;\nSWZ a, a, x, y, 2, w;\nEND", "2,", "0, 1, x"),
        (Target::Vertex, "!!ARBvp1.0\nTEMP a;\nSWZ a, a, x, y, r, w;\nEND", "r,", "extended swizzle"),
    ];
    for &(target, src, at, what) in cases {
        let (pos, msg) = error(target, src);
        let want = src
            .rfind(at)
            .filter(|_| !at.is_empty())
            .unwrap_or(src.len());
        assert_eq!(pos, want, "{src}\n{msg}");
        assert!(msg.contains(what), "{src}\n{msg}");
    }
    assert_eq!(error(Target::Vertex, "!!ARBfp1.0\nEND").0, 0);
    assert_eq!(error(Target::Fragment, " !!ARBfp1.0\nEND").0, 0);
}

#[test]
fn limits_are_enforced() {
    let l = Target::Vertex.limits();
    let mut src = String::from("!!ARBvp1.0\n");
    for i in 0..=l.temporaries {
        src.push_str(&format!("TEMP t{i};\n"));
    }
    src.push_str("END\n");
    let (pos, msg) = error(Target::Vertex, &src);
    assert!(msg.contains("temporaries"), "{msg}");
    assert_eq!(pos, src.find(&format!("t{}", l.temporaries)).unwrap_or(0));

    let mut src = String::from("!!ARBvp1.0\nTEMP a;\n");
    for _ in 0..=l.instructions {
        src.push_str("MOV a, a;\n");
    }
    src.push_str("END\n");
    let (pos, msg) = error(Target::Vertex, &src);
    assert!(msg.contains("instructions"), "{msg}");
    assert_eq!(pos, src.rfind("MOV").unwrap_or(0));

    let src = format!(
        "!!ARBvp1.0\nPARAM p[{n}] = {{ program.local[0..{last}] }};\nPARAM q = 1;\nEND",
        n = l.parameters,
        last = l.parameters - 1
    );
    let (_, msg) = error(Target::Vertex, &src);
    assert!(msg.contains("parameters"), "{msg}");
}

#[test]
fn huge_constants_compile() {
    let t = compiles(
        Target::Vertex,
        "!!ARBvp1.0\nMOV result.color, {1e50, -1e50, 1e-50, 3};\nEND",
    );
    assert!(t.glsl.contains("3.4028235e38"), "{}", t.glsl);
}

#[test]
fn text_after_end_is_ignored_and_comments_skipped() {
    compiles(
        Target::Vertex,
        "!!ARBvp1.0 # header comment\nMOV result.color, vertex.color; # MOV\nEND\ngarbage @@",
    );
}

/// A seeded byte mutation test (a bounded stand-in for a fuzz target): no mutant of the
/// programs above makes the translator panic, every error points inside the text, and every
/// mutant it accepts translates to GLSL the front-end compiles (a rejected translation is
/// always Tessera's bug, never the application's).
#[test]
fn mutants_never_panic_and_accepted_ones_compile() {
    let seeds: [(Target, &str); 3] = [
        (
            Target::Vertex,
            "!!ARBvp1.0\nADDRESS A0;\nTEMP R0, R1;\nPARAM c[3] = { program.local[0..1], {1, 2, 3, 4} };\n\
             ARL A0.x, vertex.attrib[2].y;\nMAD R0, c[A0.x + 1], vertex.position, -c[0].xyzw;\n\
             LIT R1, R0;\nSWZ R1, R1, x, -y, 0, 1;\nDP4 result.position.x, state.matrix.mvp.row[0], R0;\n\
             MOV result.color, R1;\nEXP result.texcoord[1], R0.z;\nEND\n",
        ),
        (
            Target::Fragment,
            "!!ARBfp1.0\nOPTION ARB_fog_linear;\nTEMP t;\nPARAM k = {0.5, 1.5e1, -2, 1};\n\
             TEX t, fragment.texcoord[0], texture[1], 2D;\nTXP t.xy, t, texture[2], CUBE;\n\
             CMP_SAT t, -t, k, state.light[0].half;\nKIL t;\nLRP result.color, t, k, fragment.color;\nEND\n",
        ),
        (
            Target::Fragment,
            "!!ARBfp1.0\nOPTION ARB_fragment_program_shadow;\nTEMP a;\n\
             TXB a, fragment.position, texture[0], SHADOW2D;\nSCS a.xy, a.w;\nMOV result.depth.z, a;\nEND\n",
        ),
    ];
    let alphabet: &[u8] = b" ,;.[]{}=+-0123456789xyzw#ARLMOVSWZTEXstateprogramvertexresult\n";
    let mut rng: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut next = |n: usize| {
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        (rng % n as u64) as usize
    };
    let mut accepted = 0;
    for round in 0..3000 {
        let (target, seed) = seeds[round % seeds.len()];
        let mut bytes = seed.as_bytes().to_vec();
        for _ in 0..1 + next(3) {
            let at = next(bytes.len());
            match next(3) {
                0 => {
                    bytes.remove(at);
                }
                1 => bytes.insert(at, alphabet[next(alphabet.len())]),
                _ => bytes[at] = alphabet[next(alphabet.len())],
            }
        }
        let Ok(src) = String::from_utf8(bytes) else {
            continue;
        };
        match translate(target, &src) {
            Ok(_) => {
                compiles(target, &src);
                accepted += 1;
            }
            Err(e) => assert!(e.position <= src.len(), "{src}\n{e}"),
        }
    }
    // Some mutants (in comments, in numbers, after END) stay valid: the compile check ran.
    assert!(accepted > 40, "{accepted}");
}
