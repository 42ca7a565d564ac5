//! `glGetUniformLocation`, `glUniform*` and `glGetUniform*` (OpenGL 2.1 section 2.15.3):
//! locations of array elements and struct members, every call form, type checks, counts,
//! clamping, booleans and samplers; values checked in the packed block the kernels read.

mod common;

use common::{no_error, program};
use tessera_engine::{Context, GlError};

const VS: &str = "void main() { gl_Position = ftransform(); }";

/// A program reading every uniform of the tutorial's example and more.
fn setup() -> (Context, u32) {
    let mut ctx = Context::new();
    // Non-square matrices need GLSL 1.20.
    let fs = "#version 120
        uniform float specIntensity;
        uniform vec4 specColor;
        uniform float t[2];
        uniform vec4 colors[3];
        uniform ivec3 iv;
        uniform bool flag;
        uniform bvec2 flags;
        uniform mat2x3 m23;
        uniform mat3 m3;
        struct Light { vec3 pos; float k; };
        uniform Light lights[3];
        uniform sampler2D tex;
        void main() {
            vec4 c = specColor * specIntensity + colors[0] + colors[1] + colors[2];
            c.x += t[0] + t[1] + float(iv.x + iv.y + iv.z);
            if (flag || flags.y) c.y += 1.0;
            c.xyz += m23 * vec2(1.0, 2.0) + m3 * vec3(1.0);
            c.xyz += lights[2].pos * lights[1].k + lights[0].pos;
            gl_FragColor = c + texture2D(tex, vec2(0.5));
        }";
    let p = program(&mut ctx, Some(VS), Some(fs));
    ctx.use_program(p);
    no_error(&mut ctx);
    (ctx, p)
}

/// The block words of the uniform entry `name` as the kernels will see them.
fn block(ctx: &mut Context, name: &str) -> Vec<f32> {
    ctx.prepare_draw().expect("prepare");
    let exe = ctx.current_executable().expect("executable");
    let e = exe
        .program
        .uniforms
        .iter()
        .find(|e| e.name == name)
        .unwrap_or_else(|| {
            panic!(
                "no entry {name}: {:?}",
                exe.program
                    .uniforms
                    .iter()
                    .map(|e| &e.name)
                    .collect::<Vec<_>>()
            )
        });
    let n = (e.components * e.array_len) as usize;
    exe.uniform_block()[e.offset as usize..e.offset as usize + n].to_vec()
}

fn bits(v: &[f32]) -> Vec<i32> {
    v.iter().map(|x| x.to_bits() as i32).collect()
}

#[test]
fn the_tutorial_example() {
    let (mut ctx, p) = setup();
    let loc1 = ctx.get_uniform_location(p, "specIntensity");
    ctx.uniform_1f(loc1, 0.98);
    let loc2 = ctx.get_uniform_location(p, "specColor");
    ctx.uniform_4fv(loc2, 1, &[0.8, 0.8, 0.8, 1.0]);
    let loc3 = ctx.get_uniform_location(p, "t");
    ctx.uniform_1fv(loc3, 2, &[0.5, 0.25]);
    let loc4 = ctx.get_uniform_location(p, "colors");
    let colors = [0.4, 0.4, 0.8, 1.0, 0.2, 0.2, 0.4, 1.0, 0.1, 0.1, 0.1, 1.0];
    ctx.uniform_4fv(loc4, 3, &colors);
    no_error(&mut ctx);
    assert_eq!(block(&mut ctx, "specIntensity"), vec![0.98]);
    assert_eq!(block(&mut ctx, "specColor"), vec![0.8, 0.8, 0.8, 1.0]);
    assert_eq!(block(&mut ctx, "t[]"), vec![0.5, 0.25]);
    assert_eq!(block(&mut ctx, "colors[]"), colors.to_vec());
    // Element locations: "t[1]" is the location of t plus one, "t[0]" that of t.
    assert_eq!(ctx.get_uniform_location(p, "t[0]"), loc3);
    let t1 = ctx.get_uniform_location(p, "t[1]");
    assert_eq!(t1, loc3 + 1);
    ctx.uniform_1f(t1, 7.0);
    assert_eq!(block(&mut ctx, "t[]"), vec![0.5, 7.0]);
    assert_eq!(ctx.get_uniform_fv(p, t1), vec![7.0]);
    assert_eq!(ctx.get_uniform_fv(p, loc4 + 2), vec![0.1, 0.1, 0.1, 1.0]);
}

#[test]
fn names_that_have_no_location() {
    let (mut ctx, p) = setup();
    for name in [
        "t[2]",
        "t[01]",
        "t[-1]",
        "t[]",
        "specColor[0]",
        "gl_ModelViewMatrix",
        "nothing",
        "lights[3].pos",
        "lights.pos",
    ] {
        assert_eq!(ctx.get_uniform_location(p, name), -1, "{name}");
    }
    no_error(&mut ctx);
    assert_eq!(ctx.get_uniform_location(12345, "t"), -1);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidValue));
}

#[test]
fn struct_array_members() {
    let (mut ctx, p) = setup();
    let pos2 = ctx.get_uniform_location(p, "lights[2].pos");
    let k1 = ctx.get_uniform_location(p, "lights[1].k");
    assert!(pos2 >= 0 && k1 >= 0);
    ctx.uniform_3f(pos2, 1.0, 2.0, 3.0);
    ctx.uniform_1f(k1, 0.5);
    no_error(&mut ctx);
    assert_eq!(ctx.get_uniform_fv(p, pos2), vec![1.0, 2.0, 3.0]);
    // Structure of arrays: `lights[].pos` holds the three positions consecutively.
    let pos = block(&mut ctx, "lights[].pos");
    assert_eq!(&pos[6..9], &[1.0, 2.0, 3.0]);
    assert_eq!(block(&mut ctx, "lights[].k")[1], 0.5);
}

#[test]
fn matrices_column_major_and_transposed() {
    let (mut ctx, p) = setup();
    let m23 = ctx.get_uniform_location(p, "m23");
    // mat2x3: 2 columns of 3 rows.
    ctx.uniform_matrix_2x3fv(m23, 1, false, &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
    assert_eq!(block(&mut ctx, "m23"), vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
    // Transposed input is row-major: rows (1, 4), (2, 5), (3, 6) give the same matrix.
    ctx.uniform_matrix_2x3fv(m23, 1, true, &[1.0, 4.0, 2.0, 5.0, 3.0, 6.0]);
    assert_eq!(block(&mut ctx, "m23"), vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
    let m3 = ctx.get_uniform_location(p, "m3");
    ctx.uniform_matrix_3fv(m3, 1, true, &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]);
    assert_eq!(
        ctx.get_uniform_fv(p, m3),
        vec![1.0, 4.0, 7.0, 2.0, 5.0, 8.0, 3.0, 6.0, 9.0]
    );
    // The wrong matrix shape is a type mismatch.
    ctx.uniform_matrix_3x2fv(m23, 1, false, &[0.0; 6]);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidOperation));
    ctx.uniform_matrix_3fv(m3, 1, false, &[0.0; 8]);
    assert_eq!(
        ctx.get_error(),
        Some(GlError::InvalidValue),
        "slice shorter than count * 9"
    );
}

#[test]
fn ints_bools_and_their_conversions() {
    let (mut ctx, p) = setup();
    let iv = ctx.get_uniform_location(p, "iv");
    ctx.uniform_3i(iv, -1, 2, 1 << 30);
    assert_eq!(bits(&block(&mut ctx, "iv")), vec![-1, 2, 1 << 30]);
    assert_eq!(ctx.get_uniform_iv(p, iv), vec![-1, 2, 1 << 30]);
    assert_eq!(ctx.get_uniform_fv(p, iv), vec![-1.0, 2.0, (1 << 30) as f32]);
    ctx.uniform_3f(iv, 1.0, 2.0, 3.0);
    assert_eq!(
        ctx.get_error(),
        Some(GlError::InvalidOperation),
        "ivec3 set with floats"
    );
    // Booleans accept both forms and store 0/1.
    let flag = ctx.get_uniform_location(p, "flag");
    ctx.uniform_1f(flag, -0.5);
    assert_eq!(bits(&block(&mut ctx, "flag")), vec![1]);
    ctx.uniform_1i(flag, 0);
    assert_eq!(bits(&block(&mut ctx, "flag")), vec![0]);
    let flags = ctx.get_uniform_location(p, "flags");
    ctx.uniform_2i(flags, 0, 42);
    assert_eq!(bits(&block(&mut ctx, "flags")), vec![0, 1]);
    ctx.uniform_2fv(flags, 1, &[3.0, 0.0]);
    assert_eq!(ctx.get_uniform_iv(p, flags), vec![1, 0]);
    ctx.uniform_1i(flags, 1);
    assert_eq!(
        ctx.get_error(),
        Some(GlError::InvalidOperation),
        "bvec2 set with one value"
    );
}

#[test]
fn samplers_take_units_from_uniform_1i_only() {
    let (mut ctx, p) = setup();
    let tex = ctx.get_uniform_location(p, "tex");
    ctx.uniform_1i(tex, 5);
    assert_eq!(bits(&block(&mut ctx, "tex")), vec![5]);
    ctx.uniform_1iv(tex, 1, &[31]);
    assert_eq!(bits(&block(&mut ctx, "tex")), vec![31]);
    ctx.uniform_1i(tex, 32);
    assert_eq!(
        ctx.get_error(),
        Some(GlError::InvalidValue),
        "unit out of range"
    );
    ctx.uniform_1i(tex, -1);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidValue));
    assert_eq!(
        bits(&block(&mut ctx, "tex")),
        vec![31],
        "rejected calls change nothing"
    );
    ctx.uniform_1f(tex, 1.0);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidOperation));
    ctx.uniform_2i(tex, 1, 1);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidOperation));
}

#[test]
fn counts_locations_and_programs() {
    let (mut ctx, p) = setup();
    let spec = ctx.get_uniform_location(p, "specColor");
    ctx.uniform_4fv(spec, 2, &[0.0; 8]);
    assert_eq!(
        ctx.get_error(),
        Some(GlError::InvalidOperation),
        "count > 1 on a non-array"
    );
    ctx.uniform_4fv(spec, -1, &[]);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidValue));
    ctx.uniform_4f(-1, 1.0, 2.0, 3.0, 4.0);
    no_error(&mut ctx);
    ctx.uniform_4f(9999, 1.0, 2.0, 3.0, 4.0);
    assert_eq!(
        ctx.get_error(),
        Some(GlError::InvalidOperation),
        "not a location of the program"
    );
    ctx.uniform_4f(-7, 1.0, 2.0, 3.0, 4.0);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidOperation));
    ctx.uniform_3f(spec, 1.0, 2.0, 3.0);
    assert_eq!(
        ctx.get_error(),
        Some(GlError::InvalidOperation),
        "vec4 set with 3 values"
    );
    // Past the end of an array: only the elements that exist are written.
    let t1 = ctx.get_uniform_location(p, "t[1]");
    ctx.uniform_1fv(t1, 5, &[9.0, 8.0, 7.0, 6.0, 5.0]);
    no_error(&mut ctx);
    assert_eq!(block(&mut ctx, "t[]"), vec![0.0, 9.0]);
    // Without a current program every uniform call is an invalid operation.
    ctx.use_program(0);
    ctx.uniform_1f(-1, 1.0);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidOperation));
    assert_eq!(ctx.get_uniform_fv(p, 9999), Vec::<f32>::new());
    assert_eq!(ctx.get_error(), Some(GlError::InvalidOperation));
}

#[test]
fn uniforms_are_per_program() {
    let mut ctx = Context::new();
    let fs = "uniform float x; void main() { gl_FragColor = vec4(x); }";
    let a = program(&mut ctx, Some(VS), Some(fs));
    let b = program(&mut ctx, Some(VS), Some(fs));
    ctx.use_program(a);
    let la = ctx.get_uniform_location(a, "x");
    ctx.uniform_1f(la, 1.0);
    ctx.use_program(b);
    let lb = ctx.get_uniform_location(b, "x");
    ctx.uniform_1f(lb, 2.0);
    assert_eq!(ctx.get_uniform_fv(a, la), vec![1.0]);
    assert_eq!(ctx.get_uniform_fv(b, lb), vec![2.0]);
}
