//! ARB assembly programs through the whole engine: instruction semantics against values
//! worked out by hand from the pseudo-code of the ARB_vertex_program / ARB_fragment_program
//! specifications, parameters, state bindings, the precedence of GLSL over ARB programs and
//! of ARB programs over fixed function, and the API's errors and queries.
//!
//! Results go through an RGBA8 surface, so each expected value is chosen inside [0, 1] and
//! compared with a tolerance of 1.5/255 (the rounding to 8 bits).

use tessera_engine::error::GlError;
use tessera_engine::{gl, Context};

const W: u32 = 8;
const VP: u32 = gl::VERTEX_PROGRAM_ARB;
const FP: u32 = gl::FRAGMENT_PROGRAM_ARB;

fn ctx() -> Context {
    let mut ctx = Context::with_framebuffer(W, W, false);
    ctx.clear_color(0.0, 0.0, 0.0, 0.0);
    ctx.clear(gl::COLOR_BUFFER_BIT);
    ctx
}

/// Loads `src` into a new program bound to `target`, enabled; panics with the error.
fn load(ctx: &mut Context, target: u32, src: &str) -> u32 {
    let name = ctx.gen_programs_arb(1)[0];
    ctx.bind_program_arb(target, name);
    ctx.program_string_arb(target, gl::PROGRAM_FORMAT_ASCII_ARB, src.as_bytes());
    assert_eq!(
        ctx.get_error(),
        None,
        "{src}\n{}",
        ctx.program_error_string_arb()
    );
    ctx.enable(target);
    name
}

/// Draws the whole surface and returns the centre pixel as floats.
fn draw(ctx: &mut Context) -> [f32; 4] {
    ctx.rect_f(-1.0, -1.0, 1.0, 1.0);
    assert_eq!(ctx.get_error(), None);
    let v = ctx.read_pixels_rgba8(W / 2, W / 2, 1, 1);
    [0, 1, 2, 3].map(|i| f32::from(v[i]) / 255.0)
}

fn close(got: [f32; 4], want: [f64; 4], what: &str) {
    for i in 0..4 {
        assert!(
            (f64::from(got[i]) - want[i]).abs() <= 1.5 / 255.0,
            "{what}: got {got:?}, want {want:?}"
        );
    }
}

/// A position-invariant vertex program computing `body` into `R0` from the local
/// parameters, which `result.color` then receives.
fn vertex_result(body: &str, locals: &[[f32; 4]]) -> [f32; 4] {
    let mut ctx = ctx();
    let src = format!(
        "!!ARBvp1.0\nOPTION ARB_position_invariant;\nTEMP R0, R1;\n\
         PARAM a = program.local[0];\nPARAM b = program.local[1];\nPARAM c = program.local[2];\n\
         {body}\nMOV result.color, R0;\nEND\n"
    );
    load(&mut ctx, VP, &src);
    for (i, v) in locals.iter().enumerate() {
        ctx.program_local_parameter_4f_arb(VP, i as u32, *v);
    }
    draw(&mut ctx)
}

#[test]
fn lit_clamps_and_takes_zero_to_the_zero_as_one() {
    // (1, max(x, 0), x > 0 ? max(y, 0)^clamp(w, +-128) : 0, 1)
    close(
        vertex_result("LIT R0, a;", &[[0.5, 0.25, 0.0, 2.0]]),
        [1.0, 0.5, 0.0625, 1.0],
        "LIT",
    );
    close(
        vertex_result("LIT R0, a;", &[[-0.5, 0.25, 0.0, 2.0]]),
        [1.0, 0.0, 0.0, 1.0],
        "LIT x < 0",
    );
    close(
        vertex_result("LIT R0, a;", &[[0.5, 0.0, 0.0, 0.0]]),
        [1.0, 0.5, 1.0, 1.0],
        "LIT 0^0",
    );
    // An exponent above 128 is clamped: 0.99^128 = 0.2762, 0.99^200 would be 0.1340.
    close(
        vertex_result("LIT R0, a;", &[[0.5, 0.99, 0.0, 200.0]]),
        [1.0, 0.5, 0.99f64.powf(128.0), 1.0],
        "LIT clamp",
    );
}

#[test]
fn dst_xpd_dph_and_swz() {
    close(
        vertex_result(
            "DST R0, a, b;",
            &[[9.0, 0.5, 0.7, 9.0], [9.0, 0.6, 9.0, 0.3]],
        ),
        [1.0, 0.3, 0.7, 0.3],
        "DST",
    );
    close(
        vertex_result(
            "MOV R0, {0, 0, 0, 1};\nXPD R0.xyz, a, b;\nADD R0.xy, R0, {0.5, 0.5, 0, 0};",
            &[[0.5, 0.25, 0.0, 9.0], [0.0, 0.5, 0.25, 9.0]],
        ),
        // (a.y b.z - a.z b.y, a.z b.x - a.x b.z, a.x b.y - a.y b.x) + (0.5, 0.5, 0)
        [0.0625 + 0.5, -0.125 + 0.5, 0.25, 1.0],
        "XPD",
    );
    close(
        vertex_result(
            "DPH R0, a, b;",
            &[[0.1, 0.2, 0.3, 9.0], [0.5, 0.5, 0.5, 0.2]],
        ),
        [0.5; 4],
        "DPH",
    );
    // -x, 1, w, 0 of (0.2, 0.4, 0.6, 0.8), then + (1, 0, 0, 0).
    close(
        vertex_result(
            "SWZ R0, a, -x, 1, w, 0;\nADD R0, R0, {1, 0, 0, 0};",
            &[[0.2, 0.4, 0.6, 0.8]],
        ),
        [0.8, 1.0, 0.8, 0.0],
        "SWZ",
    );
    close(
        vertex_result(
            "SWZ R0, a, -y, 0, +1, -w;\nADD R0, R0, {1, 0, 0, 1};",
            &[[0.2, 0.4, 0.6, 0.8]],
        ),
        [0.6, 0.0, 1.0, 0.2],
        "SWZ signs",
    );
}

#[test]
fn exp_log_and_scalar_instructions() {
    // EXP 1.25: (2^floor, fraction, 2^1.25, 1), scaled by 1/4.
    close(
        vertex_result("EXP R0, a.x;\nMUL R0, R0, 0.25;", &[[1.25, 0.0, 0.0, 0.0]]),
        [0.5, 0.0625, 2f64.powf(1.25) / 4.0, 0.25],
        "EXP",
    );
    // LOG -3: |x| = 3: (floor(log2 3), 3 / 2^1, log2 3, 1), scaled by 1/2.
    close(
        vertex_result("LOG R0, a.x;\nMUL R0, R0, 0.5;", &[[-3.0, 0.0, 0.0, 0.0]]),
        [0.5, 0.75, 3f64.log2() / 2.0, 0.5],
        "LOG",
    );
    // RSQ takes the absolute value; RCP, POW, EX2, LG2 replicate one scalar.
    close(
        vertex_result("RSQ R0, a.y;", &[[0.0, -4.0, 0.0, 0.0]]),
        [0.5; 4],
        "RSQ",
    );
    close(
        vertex_result("RCP R0, a.w;", &[[0.0, 0.0, 0.0, 4.0]]),
        [0.25; 4],
        "RCP",
    );
    close(
        vertex_result("POW R0, a.x, a.y;", &[[0.25, 1.5, 0.0, 0.0]]),
        [0.125; 4],
        "POW",
    );
    close(
        vertex_result("EX2 R0, a.z;", &[[0.0, 0.0, -1.5, 0.0]]),
        [2f64.powf(-1.5); 4],
        "EX2",
    );
    close(
        vertex_result("LG2 R0, a.x;\nMUL R0, R0, 0.25;", &[[3.0, 0.0, 0.0, 0.0]]),
        [3f64.log2() / 4.0; 4],
        "LG2",
    );
    close(
        vertex_result(
            "FLR R1, a;\nFRC R0, a;\nMAD R0, R1, 0.25, R0;",
            &[[1.25, -0.75, 2.5, 0.0]],
        ),
        // floor/4 + fract: (0.25 + 0.25, -0.25 + 0.25, 0.5 + 0.5, 0)
        [0.5, 0.0, 1.0, 0.0],
        "FLR FRC MAD",
    );
    close(
        vertex_result(
            "SGE R0.xy, a, b;\nSLT R0.zw, a, b;",
            &[[0.5, 0.2, 0.5, 0.2], [0.5, 0.3, 0.5, 0.3]],
        ),
        [1.0, 0.0, 0.0, 1.0],
        "SGE SLT",
    );
}

#[test]
fn relative_addressing_and_env_parameters() {
    let mut ctx = ctx();
    // ARL floors (0.99999 -> 0, -0.5 -> -1).
    load(
        &mut ctx,
        VP,
        "!!ARBvp1.0\nOPTION ARB_position_invariant;\nADDRESS A0;\n\
         PARAM p[4] = { program.local[0..1], program.env[5], {0.25, 0.5, 0.75, 1} };\n\
         ARL A0.x, program.local[2].x;\nMOV result.color, p[A0.x + 2];\nEND\n",
    );
    ctx.program_local_parameter_4f_arb(VP, 0, [1.0, 0.0, 0.0, 1.0]);
    ctx.program_local_parameter_4f_arb(VP, 1, [0.0, 1.0, 0.0, 1.0]);
    ctx.program_env_parameter_4f_arb(VP, 5, [0.0, 0.0, 1.0, 1.0]);
    ctx.program_local_parameter_4f_arb(VP, 2, [0.99999, 0.0, 0.0, 0.0]);
    close(draw(&mut ctx), [0.0, 0.0, 1.0, 1.0], "p[0 + 2]");
    ctx.program_local_parameter_4f_arb(VP, 2, [-0.5, 0.0, 0.0, 0.0]);
    close(draw(&mut ctx), [0.0, 1.0, 0.0, 1.0], "p[-1 + 2]");
    ctx.program_local_parameter_4f_arb(VP, 2, [1.0, 0.0, 0.0, 0.0]);
    close(draw(&mut ctx), [0.25, 0.5, 0.75, 1.0], "p[1 + 2]");
    assert_eq!(
        ctx.get_program_env_parameter_arb(VP, 5),
        Some([0.0, 0.0, 1.0, 1.0])
    );
    assert_eq!(
        ctx.get_program_local_parameter_arb(VP, 2),
        Some([1.0, 0.0, 0.0, 0.0])
    );
}

#[test]
fn state_matrix_rows_transform_like_fixed_function() {
    // The program transforms by the rows of state.matrix.mvp: the quad, scaled to the
    // left half by the projection, must cover the left half only.
    let mut ctx = ctx();
    ctx.matrix_mode(gl::PROJECTION);
    ctx.load_identity();
    ctx.translate_f(-0.5, 0.0, 0.0);
    ctx.scale_f(0.5, 1.0, 1.0);
    load(
        &mut ctx,
        VP,
        "!!ARBvp1.0\nPARAM m[4] = { state.matrix.mvp };\nPARAM r = state.matrix.projection.row[0];\n\
         DP4 result.position.x, m[0], vertex.position;\nDP4 result.position.y, m[1], vertex.position;\n\
         DP4 result.position.z, m[2], vertex.position;\nDP4 result.position.w, m[3], vertex.position;\n\
         MOV result.color, {1, 1, 1, 1};\nMUL result.color.x, r.x, 2;\nEND\n",
    );
    ctx.rect_f(-1.0, -1.0, 1.0, 1.0);
    assert_eq!(ctx.get_error(), None);
    let left = ctx.read_pixels_rgba8(1, W / 2, 1, 1);
    let right = ctx.read_pixels_rgba8(W - 2, W / 2, 1, 1);
    // Row 0 of the projection is (0.5, 0, 0, -0.5): x = 2 * 0.5.
    assert_eq!(left, vec![255, 255, 255, 255]);
    assert_eq!(right, vec![0, 0, 0, 0]);
}

#[test]
fn fragment_programs_kil_sat_cmp_lrp_and_mix_with_fixed_vertex_processing() {
    let mut ctx = ctx();
    // Fixed-function vertex processing feeds fragment.color.
    ctx.color_4f(0.25, 0.5, 0.75, 1.0);
    load(
        &mut ctx,
        FP,
        "!!ARBfp1.0\nTEMP t;\nPARAM k = program.local[0];\n\
         CMP t, k, fragment.color, {1, 1, 1, 1};\nLRP_SAT t, {0.5, 0.5, 0.5, 0.5}, t, {3, 3, 3, 3};\n\
         KIL k.w;\nMOV result.color, t;\nEND\n",
    );
    // CMP: k < 0 selects the colour, t = (1, 0.5, 0.75, 1); LRP: 0.5 t + 0.5 * 3 > 1 in every
    // component, saturated to 1.
    ctx.program_local_parameter_4f_arb(FP, 0, [1.0, -1.0, -1.0, 0.0]);
    close(draw(&mut ctx), [1.0, 1.0, 1.0, 1.0], "LRP_SAT clamps");
    // KIL of a negative w leaves the cleared pixel.
    ctx.clear(gl::COLOR_BUFFER_BIT);
    ctx.program_local_parameter_4f_arb(FP, 0, [1.0, -1.0, -1.0, -0.5]);
    close(draw(&mut ctx), [0.0; 4], "KIL");
}

#[test]
fn cmp_and_lrp_values() {
    let mut ctx = ctx();
    ctx.color_4f(0.25, 0.5, 0.75, 1.0);
    load(
        &mut ctx,
        FP,
        "!!ARBfp1.0\nTEMP t;\nPARAM k = program.local[0];\n\
         CMP t, k, fragment.color, {0.125, 0.125, 0.125, 0.125};\n\
         LRP result.color, {0.5, 0.5, 0.5, 1}, t, {1, 0, 1, 0};\nEND\n",
    );
    ctx.program_local_parameter_4f_arb(FP, 0, [-1.0, 1.0, -1.0, 1.0]);
    // t = (0.25, 0.125, 0.75, 0.125); 0.5 t + 0.5 (1, 0, 1, 0), w = 1 * 0.125 + 0.
    close(draw(&mut ctx), [0.625, 0.0625, 0.875, 0.125], "CMP LRP");
}

#[test]
fn vertex_program_with_fixed_fragment_and_glsl_precedence() {
    let mut ctx = ctx();
    load(
        &mut ctx,
        VP,
        "!!ARBvp1.0\nOPTION ARB_position_invariant;\nMOV result.color, {0, 1, 0, 1};\nEND\n",
    );
    close(draw(&mut ctx), [0.0, 1.0, 0.0, 1.0], "ARB vertex program");
    // A GLSL program in use wins over the enabled ARB program.
    let vs = ctx.create_shader(gl::VERTEX_SHADER);
    ctx.shader_source(
        vs,
        &["void main() { gl_Position = ftransform(); gl_FrontColor = vec4(1.0, 0.0, 0.0, 1.0); }"],
    );
    ctx.compile_shader(vs);
    let prog = ctx.create_program();
    ctx.attach_shader(prog, vs);
    ctx.link_program(prog);
    ctx.use_program(prog);
    close(draw(&mut ctx), [1.0, 0.0, 0.0, 1.0], "GLSL wins");
    ctx.use_program(0);
    close(draw(&mut ctx), [0.0, 1.0, 0.0, 1.0], "ARB again");
    // Disabled: fixed function with the current colour.
    ctx.disable(VP);
    ctx.color_4f(0.0, 0.0, 1.0, 1.0);
    close(draw(&mut ctx), [0.0, 0.0, 1.0, 1.0], "fixed function");
}

#[test]
fn generic_attributes_reach_vertex_attrib() {
    let mut ctx = ctx();
    load(
        &mut ctx,
        VP,
        "!!ARBvp1.0\nOPTION ARB_position_invariant;\nMOV result.color, vertex.attrib[6];\nEND\n",
    );
    ctx.vertex_attrib_4f(6, 0.5, 0.25, 1.0, 1.0);
    close(draw(&mut ctx), [0.5, 0.25, 1.0, 1.0], "vertex.attrib[6]");
}

#[test]
fn load_errors_set_position_and_string_and_keep_the_program() {
    let mut ctx = ctx();
    let good = "!!ARBvp1.0\nOPTION ARB_position_invariant;\nMOV result.color, {1, 0, 0, 1};\nEND\n";
    load(&mut ctx, VP, good);
    let bad = "!!ARBvp1.0\nMOV result.color, nothing;\nEND\n";
    ctx.program_string_arb(VP, gl::PROGRAM_FORMAT_ASCII_ARB, bad.as_bytes());
    assert_eq!(ctx.get_error(), Some(GlError::InvalidOperation));
    assert_eq!(
        ctx.get_integerv(gl::PROGRAM_ERROR_POSITION_ARB),
        vec![bad.find("nothing").unwrap_or(0) as i32]
    );
    assert!(ctx.program_error_string_arb().contains("nothing"));
    // The previous string stays loaded.
    close(draw(&mut ctx), [1.0, 0.0, 0.0, 1.0], "old program");
    assert_eq!(
        ctx.get_program_string_arb(VP, gl::PROGRAM_STRING_ARB)
            .as_deref(),
        Some(good)
    );
    // A successful load resets the position to -1.
    ctx.program_string_arb(VP, gl::PROGRAM_FORMAT_ASCII_ARB, good.as_bytes());
    assert_eq!(ctx.get_integerv(gl::PROGRAM_ERROR_POSITION_ARB), vec![-1]);
    assert_eq!(ctx.program_error_string_arb(), "");
    // Wrong format and target.
    ctx.program_string_arb(VP, gl::RGBA, good.as_bytes());
    assert_eq!(ctx.get_error(), Some(GlError::InvalidEnum));
    ctx.program_string_arb(
        gl::TEXTURE_2D,
        gl::PROGRAM_FORMAT_ASCII_ARB,
        good.as_bytes(),
    );
    assert_eq!(ctx.get_error(), Some(GlError::InvalidEnum));
}

#[test]
fn enabled_target_without_a_valid_program_fails_draws() {
    let mut ctx = ctx();
    ctx.enable(FP);
    assert!(ctx.is_enabled(FP));
    ctx.rect_f(-1.0, -1.0, 1.0, 1.0);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidOperation));
    ctx.disable(FP);
    ctx.rect_f(-1.0, -1.0, 1.0, 1.0);
    assert_eq!(ctx.get_error(), None);
}

#[test]
fn binding_and_queries() {
    let mut ctx = ctx();
    let names = ctx.gen_programs_arb(2);
    assert_eq!(names.len(), 2);
    assert!(!ctx.is_program_arb(names[0]), "generated, not yet bound");
    ctx.bind_program_arb(VP, names[0]);
    assert!(ctx.is_program_arb(names[0]));
    // A vertex program cannot be bound as a fragment program.
    ctx.bind_program_arb(FP, names[0]);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidOperation));
    let src = "!!ARBvp1.0\nTEMP a, b;\nADDRESS A0;\nPARAM p[3] = { {1}, program.local[0..1] };\n\
               ARL A0.x, vertex.position.x;\nMOV a, p[A0.x];\nMOV result.color, a;\nEND\n";
    ctx.program_string_arb(VP, gl::PROGRAM_FORMAT_ASCII_ARB, src.as_bytes());
    assert_eq!(ctx.get_error(), None);
    let iv = |ctx: &mut Context, p| ctx.get_program_iv_arb(VP, p);
    assert_eq!(iv(&mut ctx, gl::PROGRAM_INSTRUCTIONS_ARB), Some(3));
    assert_eq!(iv(&mut ctx, gl::PROGRAM_TEMPORARIES_ARB), Some(2));
    assert_eq!(iv(&mut ctx, gl::PROGRAM_PARAMETERS_ARB), Some(3));
    assert_eq!(iv(&mut ctx, gl::PROGRAM_ATTRIBS_ARB), Some(1));
    assert_eq!(iv(&mut ctx, gl::PROGRAM_ADDRESS_REGISTERS_ARB), Some(1));
    assert_eq!(iv(&mut ctx, gl::PROGRAM_LENGTH_ARB), Some(src.len() as i32));
    assert_eq!(iv(&mut ctx, gl::PROGRAM_BINDING_ARB), Some(names[0] as i32));
    assert_eq!(iv(&mut ctx, gl::PROGRAM_UNDER_NATIVE_LIMITS_ARB), Some(1));
    assert_eq!(
        iv(&mut ctx, gl::MAX_PROGRAM_LOCAL_PARAMETERS_ARB),
        Some(tessera_glsl::arb::Target::Vertex.limits().local_parameters as i32)
    );
    // Fragment-only queries are enum errors for vertex programs; fragment programs have no
    // address registers.
    assert_eq!(iv(&mut ctx, gl::PROGRAM_TEX_INSTRUCTIONS_ARB), None);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidEnum));
    assert_eq!(
        ctx.get_program_iv_arb(FP, gl::MAX_PROGRAM_ADDRESS_REGISTERS_ARB),
        Some(0)
    );
    // Deleting the bound program falls back to the default (name 0).
    ctx.delete_programs_arb(&names);
    assert!(!ctx.is_program_arb(names[0]));
    assert_eq!(iv(&mut ctx, gl::PROGRAM_BINDING_ARB), Some(0));
    // Out-of-range parameters.
    ctx.program_env_parameter_4f_arb(VP, 100_000, [0.0; 4]);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidValue));
}

/// Renders a 32x32 window with the programs loaded, on the JIT or the reference
/// interpreter.
fn render_both(vp: Option<&str>, fp: Option<&str>) -> [Vec<u8>; 2] {
    [false, true].map(|reference| {
        let mut ctx = Context::with_framebuffer(32, 32, false);
        ctx.clear(gl::COLOR_BUFFER_BIT);
        for (target, src) in [(VP, vp), (FP, fp)] {
            if let Some(src) = src {
                load(&mut ctx, target, src);
            }
        }
        ctx.program_local_parameter_4f_arb(VP, 0, [0.3, -0.7, 1.9, 0.25]);
        ctx.program_local_parameter_4f_arb(FP, 0, [0.6, -0.2, 1.3, 0.5]);
        ctx.set_reference_shading(reference);
        ctx.begin(gl::QUADS);
        for (i, (x, y)) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
            .into_iter()
            .enumerate()
        {
            ctx.tex_coord_4f(
                x * 1.5,
                y * 0.75 + 0.2,
                0.5 + i as f32,
                1.0 + 0.25 * i as f32,
            );
            ctx.color_4f(0.2 * i as f32, 0.9, 0.4, 1.0);
            ctx.vertex_2f(x, y);
        }
        ctx.end();
        assert_eq!(ctx.last_draw_failure(), None);
        assert_eq!(ctx.get_error(), None);
        ctx.read_pixels_rgba8(0, 0, 32, 32)
    })
}

/// The JIT against the reference interpreter (f64) on programs using every instruction with
/// inputs that vary per vertex and per fragment: within one 8-bit step, as for GLSL
/// (`reference.rs`).
#[test]
fn jit_matches_the_reference_interpreter_on_every_instruction() {
    let vp = "!!ARBvp1.0\nOPTION ARB_position_invariant;\nADDRESS A0;\nTEMP a, b, c, r;\n\
        PARAM k = program.local[0];\nPARAM t[3] = { {0.1, 0.2, 0.3, 0.4}, program.local[0], {0.9, 0.8, 0.7, 0.6} };\n\
        MUL a, vertex.texcoord[0], k;\nABS b, a;\nADD c, a, b;\nARL A0.x, vertex.texcoord[0].z;\n\
        DP3 r.x, a, t[A0.x];\nDP4 r.y, b, c;\nDPH r.z, a, k;\nDST c, a, b;\nEX2 r.w, a.x;\n\
        EXP b, a.y;\nFLR c, a;\nFRC a, c;\nLG2 a.x, b.z;\nLIT b, a;\nLOG c, a.w;\nMAD a, b, c, k;\n\
        MAX b, a, c;\nMIN c, a, -b;\nPOW a.y, b.x, k.w;\nRCP a.z, c.y;\nRSQ a.w, b.x;\n\
        SGE b, a, c;\nSLT c, a, b;\nSUB a, a, c;\nSWZ b, a, -w, 1, z, 0;\nXPD c.xyz, a, b;\n\
        ADD r, r, a;\nADD r, r, b;\nADD r, r, c;\nMUL r, r, 0.05;\nFRC result.color, r;\nEND\n";
    let fp = "!!ARBfp1.0\nTEMP a, b, c, r;\nPARAM k = program.local[0];\n\
        MUL a, fragment.texcoord[0], k;\nADD a, a, fragment.color;\nABS b, a;\nCMP c, a, b, k;\n\
        COS r.x, a.x;\nSIN r.y, b.y;\nSCS c.xy, a.z;\nDP3 r.z, a, b;\nDP4 r.w, c, k;\n\
        DPH b.x, a, c;\nDST b, a, c;\nEX2 c.x, a.y;\nFLR a, b;\nFRC b, c;\nLG2 c.y, b.z;\n\
        LIT a, c;\nLRP b, a, b, c;\nMAD c, a, b, k;\nMAX a, a, c;\nMIN b, b, -c;\nPOW c.z, a.x, k.w;\n\
        RCP c.w, b.y;\nRSQ a.y, c.x;\nSGE b, a, c;\nSLT c, a, b;\nSUB a, a, c;\nSWZ b, a, -y, 0, x, 1;\n\
        XPD c.xyz, a, b;\nADD r, r, a;\nADD r, r, b;\nADD r, r, c;\nMUL r, r, 0.125;\n\
        FRC_SAT result.color, r;\nEND\n";
    for (what, vp, fp) in [("vertex", Some(vp), None), ("fragment", None, Some(fp))] {
        let [jit, reference] = render_both(vp, fp);
        let worst = jit
            .iter()
            .zip(&reference)
            .map(|(a, b)| a.abs_diff(*b))
            .max()
            .unwrap_or(0);
        assert!(
            worst <= 1,
            "{what} program: the JIT differs by {worst} steps"
        );
        assert!(
            reference.chunks(4).any(|p| p != &reference[0..4]),
            "{what} program: the image is uniform, the test would not see a difference"
        );
    }
}

#[test]
fn enable_bit_saves_the_program_enables() {
    let mut ctx = ctx();
    ctx.enable(VP);
    ctx.push_attrib(gl::ENABLE_BIT);
    ctx.disable(VP);
    ctx.enable(FP);
    ctx.pop_attrib();
    assert!(ctx.is_enabled(VP));
    assert!(!ctx.is_enabled(FP));
    assert_eq!(ctx.get_error(), None);
}

#[test]
fn program_matrices_are_matrix_stacks_the_programs_read() {
    let mut ctx = ctx();
    assert_eq!(ctx.get_integerv(gl::MAX_PROGRAM_MATRICES_ARB), vec![8]);
    ctx.matrix_mode(gl::MATRIX0_ARB + 3);
    assert_eq!(
        ctx.get_integerv(gl::MATRIX_MODE),
        vec![(gl::MATRIX0_ARB + 3) as i32]
    );
    ctx.load_identity();
    ctx.translate_f(0.25, 0.5, 0.0);
    ctx.scale_f(2.0, 4.0, 1.0);
    ctx.push_matrix();
    assert_eq!(
        ctx.get_integerv(gl::CURRENT_MATRIX_STACK_DEPTH_ARB),
        vec![2]
    );
    ctx.load_identity();
    ctx.pop_matrix();
    let m = ctx.get_floatv(gl::CURRENT_MATRIX_ARB);
    assert_eq!(m[0], 2.0);
    assert_eq!(m[12], 0.25);
    ctx.matrix_mode(gl::MATRIX0_ARB + 8);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidEnum));
    ctx.matrix_mode(gl::MODELVIEW);
    // M = T(0.25, 0.5) S(2, 4): row 0 = (2, 0, 0, 0.25); the inverse's row 1 =
    // (0, 0.25, 0, -0.125); the transpose's row 3 = column 3 = (0.25, 0.5, 0, 1).
    load(
        &mut ctx,
        VP,
        "!!ARBvp1.0\nOPTION ARB_position_invariant;\nTEMP t;\n\
         PARAM r = state.matrix.program[3].row[0];\n\
         PARAM i = state.matrix.program[3].inverse.row[1];\n\
         PARAM c = state.matrix.program[3].transpose.row[3];\n\
         MUL t.x, r.x, 0.25;\nADD t.y, i.w, 0.5;\nMOV t.z, c.y;\nMOV t.w, r.w;\n\
         MOV result.color, t;\nEND\n",
    );
    close(
        draw(&mut ctx),
        [0.5, 0.375, 0.5, 0.25],
        "program matrix rows",
    );
}

#[test]
fn raster_position_is_transformed_by_the_vertex_program() {
    // The program moves the point by local[0] and colours it: the raster position follows
    // the program, not the fixed-function transform (ARB_vertex_program section 2.13).
    let mut ctx = ctx();
    load(
        &mut ctx,
        VP,
        "!!ARBvp1.0\nADD result.position, vertex.position, program.local[0];\n\
         MOV result.color, {0.25, 0.5, 0.75, 1};\nEND\n",
    );
    ctx.program_local_parameter_4f_arb(VP, 0, [0.5, -0.5, 0.0, 0.0]);
    ctx.raster_pos_4f(0.0, 0.0, 0.0, 1.0);
    assert_eq!(ctx.get_error(), None);
    // NDC (0.5, -0.5) on an 8x8 window: window (6, 2).
    let p = ctx.get_floatv(gl::CURRENT_RASTER_POSITION);
    assert_eq!(&p[..2], &[6.0, 2.0]);
    let c = ctx.get_floatv(gl::CURRENT_RASTER_COLOR);
    assert_eq!(c, vec![0.25, 0.5, 0.75, 1.0]);
    ctx.disable(VP);
    ctx.raster_pos_4f(0.0, 0.0, 0.0, 1.0);
    assert_eq!(
        &ctx.get_floatv(gl::CURRENT_RASTER_POSITION)[..2],
        &[4.0, 4.0]
    );
}
