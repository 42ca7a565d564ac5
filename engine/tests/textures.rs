//! Texture objects and images (OpenGL 2.1 section 3.8): specification errors, the stored
//! representation of each format, sub-images, pixel storage, parameters, completeness and
//! mipmap generation, texture units and environments.

mod common;

use common::no_error;
use tessera_engine::texture::object::TexTarget;
use tessera_engine::{gl, Context, GlError, Pixels};

fn bound_image(ctx: &Context, target: TexTarget, face: usize, level: usize) -> Vec<[f32; 4]> {
    ctx.bound_texture(0, target)
        .image(face, level)
        .expect("image")
        .texels
        .clone()
}

#[test]
fn specification_errors() {
    let mut ctx = Context::new();
    let px = [0u8; 64];
    let up = |ctx: &mut Context, target, level, internal, w, h, border, format, ty, data| {
        ctx.tex_image_2d(target, level, internal, w, h, border, format, ty, data);
        ctx.get_error()
    };
    let rgba = gl::RGBA as i32;
    let u8s = Pixels::U8(&px);
    assert_eq!(
        up(
            &mut ctx,
            gl::TEXTURE_3D,
            0,
            rgba,
            2,
            2,
            0,
            gl::RGBA,
            gl::UNSIGNED_BYTE,
            u8s
        ),
        Some(GlError::InvalidEnum)
    );
    assert_eq!(
        up(
            &mut ctx,
            gl::TEXTURE_CUBE_MAP,
            0,
            rgba,
            2,
            2,
            0,
            gl::RGBA,
            gl::UNSIGNED_BYTE,
            u8s
        ),
        Some(GlError::InvalidEnum)
    );
    assert_eq!(
        up(
            &mut ctx,
            gl::TEXTURE_2D,
            -1,
            rgba,
            2,
            2,
            0,
            gl::RGBA,
            gl::UNSIGNED_BYTE,
            u8s
        ),
        Some(GlError::InvalidValue)
    );
    assert_eq!(
        up(
            &mut ctx,
            gl::TEXTURE_2D,
            13,
            rgba,
            1,
            1,
            0,
            gl::RGBA,
            gl::UNSIGNED_BYTE,
            u8s
        ),
        Some(GlError::InvalidValue)
    );
    assert_eq!(
        up(
            &mut ctx,
            gl::TEXTURE_2D,
            0,
            5,
            2,
            2,
            0,
            gl::RGBA,
            gl::UNSIGNED_BYTE,
            u8s
        ),
        Some(GlError::InvalidValue),
        "internal format 5"
    );
    assert_eq!(
        up(
            &mut ctx,
            gl::TEXTURE_2D,
            0,
            rgba,
            -2,
            2,
            0,
            gl::RGBA,
            gl::UNSIGNED_BYTE,
            u8s
        ),
        Some(GlError::InvalidValue)
    );
    assert_eq!(
        up(
            &mut ctx,
            gl::TEXTURE_2D,
            0,
            rgba,
            8192,
            1,
            0,
            gl::RGBA,
            gl::UNSIGNED_BYTE,
            Pixels::None
        ),
        Some(GlError::InvalidValue),
        "wider than GL_MAX_TEXTURE_SIZE"
    );
    assert_eq!(
        up(
            &mut ctx,
            gl::TEXTURE_2D,
            0,
            rgba,
            2,
            2,
            2,
            gl::RGBA,
            gl::UNSIGNED_BYTE,
            u8s
        ),
        Some(GlError::InvalidValue),
        "border 2"
    );
    assert_eq!(
        up(
            &mut ctx,
            gl::TEXTURE_2D,
            0,
            rgba,
            2,
            2,
            0,
            gl::TEXTURE_2D,
            gl::UNSIGNED_BYTE,
            u8s
        ),
        Some(GlError::InvalidEnum),
        "format"
    );
    assert_eq!(
        up(
            &mut ctx,
            gl::TEXTURE_2D,
            0,
            rgba,
            2,
            2,
            0,
            gl::RGBA,
            gl::TEXTURE_2D,
            u8s
        ),
        Some(GlError::InvalidEnum),
        "type"
    );
    assert_eq!(
        up(
            &mut ctx,
            gl::TEXTURE_2D,
            0,
            rgba,
            2,
            2,
            0,
            gl::RGBA,
            gl::FLOAT,
            u8s
        ),
        None,
        "the raw bytes of GL_FLOAT data (64 bytes: 2x2 RGBA floats)"
    );
    assert_eq!(
        up(
            &mut ctx,
            gl::TEXTURE_2D,
            0,
            rgba,
            2,
            2,
            0,
            gl::DEPTH_COMPONENT,
            gl::UNSIGNED_BYTE,
            u8s
        ),
        Some(GlError::InvalidOperation),
        "depth data, colour format"
    );
    assert_eq!(
        up(
            &mut ctx,
            gl::TEXTURE_2D,
            0,
            gl::DEPTH_COMPONENT as i32,
            2,
            2,
            0,
            gl::RGBA,
            gl::UNSIGNED_BYTE,
            u8s
        ),
        Some(GlError::InvalidOperation)
    );
    assert_eq!(
        up(
            &mut ctx,
            gl::TEXTURE_2D,
            0,
            rgba,
            8,
            8,
            0,
            gl::RGBA,
            gl::UNSIGNED_BYTE,
            u8s
        ),
        Some(GlError::InvalidValue),
        "64 bytes for 256"
    );
    assert_eq!(
        up(
            &mut ctx,
            gl::TEXTURE_CUBE_MAP_POSITIVE_X,
            0,
            rgba,
            2,
            1,
            0,
            gl::RGBA,
            gl::UNSIGNED_BYTE,
            u8s
        ),
        Some(GlError::InvalidValue),
        "cube faces are square"
    );
    assert_eq!(
        up(
            &mut ctx,
            gl::TEXTURE_RECTANGLE,
            1,
            rgba,
            2,
            2,
            0,
            gl::RGBA,
            gl::UNSIGNED_BYTE,
            u8s
        ),
        Some(GlError::InvalidValue),
        "rectangles have one level"
    );
    ctx.tex_image_1d(
        gl::TEXTURE_2D,
        0,
        rgba,
        2,
        0,
        gl::RGBA,
        gl::UNSIGNED_BYTE,
        u8s,
    );
    assert_eq!(
        ctx.get_error(),
        Some(GlError::InvalidEnum),
        "2D target for glTexImage1D"
    );
    assert_eq!(
        up(
            &mut ctx,
            gl::TEXTURE_2D,
            0,
            rgba,
            2,
            2,
            0,
            gl::RGBA,
            gl::UNSIGNED_BYTE,
            u8s
        ),
        None
    );
    // A failed call changed nothing.
    assert_eq!(bound_image(&ctx, TexTarget::D2, 0, 0).len(), 4);
}

#[test]
fn stored_representation_of_each_format() {
    let mut ctx = Context::new();
    let cases: [(u32, u32, Vec<f32>, [f32; 4]); 7] = [
        (
            gl::RGBA8,
            gl::RGBA,
            vec![0.5, 0.25, 2.0, -1.0],
            [128.0 / 255.0, 64.0 / 255.0, 1.0, 0.0],
        ),
        // 0.3 * 255 is exactly 76.5 in f32 arithmetic: ties to even give 76, as Mesa's lrintf.
        (
            gl::RGB,
            gl::RGB,
            vec![0.1, 0.2, 0.3],
            [26.0 / 255.0, 51.0 / 255.0, 76.0 / 255.0, 1.0],
        ),
        (
            gl::LUMINANCE,
            gl::RGBA,
            vec![0.4, 0.9, 0.9, 0.1],
            [102.0 / 255.0, 102.0 / 255.0, 102.0 / 255.0, 1.0],
        ),
        (
            gl::LUMINANCE_ALPHA,
            gl::LUMINANCE_ALPHA,
            vec![1.0, 0.2],
            [1.0, 1.0, 1.0, 51.0 / 255.0],
        ),
        (gl::INTENSITY, gl::LUMINANCE, vec![0.6], [153.0 / 255.0; 4]),
        (
            gl::ALPHA,
            gl::BGRA,
            vec![0.1, 0.2, 0.3, 0.4],
            [0.0, 0.0, 0.0, 102.0 / 255.0],
        ),
        (
            gl::RGBA32F,
            gl::BGRA,
            vec![-2.0, 0.5, 3.0, 4.0],
            [3.0, 0.5, -2.0, 4.0],
        ),
    ];
    for (internal, format, data, want) in cases {
        ctx.tex_image_2d(
            gl::TEXTURE_2D,
            0,
            internal as i32,
            1,
            1,
            0,
            format,
            gl::FLOAT,
            Pixels::F32(&data),
        );
        no_error(&mut ctx);
        assert_eq!(
            bound_image(&ctx, TexTarget::D2, 0, 0),
            vec![want],
            "internal {internal:#x} from {format:#x}"
        );
    }
    ctx.tex_image_2d(
        gl::TEXTURE_2D,
        0,
        gl::RGBA16F as i32,
        1,
        1,
        0,
        gl::RGBA,
        gl::FLOAT,
        Pixels::F32(&[0.1, 70000.0, 1.0, -0.0]),
    );
    let t = bound_image(&ctx, TexTarget::D2, 0, 0)[0];
    assert_eq!(t[0], 0.099975586, "binary16 rounding");
    assert_eq!(t[1], f32::INFINITY);
    ctx.tex_image_2d(
        gl::TEXTURE_2D,
        0,
        gl::DEPTH_COMPONENT24 as i32,
        2,
        1,
        0,
        gl::DEPTH_COMPONENT,
        gl::FLOAT,
        Pixels::F32(&[0.25, 1.5]),
    );
    assert_eq!(
        bound_image(&ctx, TexTarget::D2, 0, 0),
        vec![[0.25, 0.25, 0.25, 1.0], [1.0, 1.0, 1.0, 1.0]]
    );
    assert_eq!(
        ctx.get_tex_level_parameter_iv(gl::TEXTURE_2D, 0, gl::TEXTURE_INTERNAL_FORMAT),
        Some(gl::DEPTH_COMPONENT24 as i32)
    );
    assert_eq!(
        ctx.get_tex_level_parameter_iv(gl::TEXTURE_2D, 0, gl::TEXTURE_WIDTH),
        Some(2)
    );
    assert_eq!(
        ctx.get_tex_level_parameter_iv(gl::TEXTURE_2D, 0, gl::TEXTURE_DEPTH_SIZE),
        Some(24)
    );
    assert_eq!(
        ctx.get_tex_level_parameter_iv(gl::TEXTURE_2D, 3, gl::TEXTURE_WIDTH),
        Some(0),
        "no image"
    );
    // Legacy component counts.
    ctx.tex_image_2d(
        gl::TEXTURE_2D,
        0,
        3,
        1,
        1,
        0,
        gl::RGB,
        gl::UNSIGNED_BYTE,
        Pixels::U8(&[255, 0, 255]),
    );
    assert_eq!(
        bound_image(&ctx, TexTarget::D2, 0, 0),
        vec![[1.0, 0.0, 1.0, 1.0]]
    );
}

#[test]
fn pixel_storage_and_sub_images() {
    let mut ctx = Context::new();
    // 3x2 RGB bytes: rows of 9 bytes, padded to 12 with the default alignment of 4.
    let mut padded = vec![0u8; 24];
    padded[12..15].copy_from_slice(&[255, 255, 255]);
    ctx.tex_image_2d(
        gl::TEXTURE_2D,
        0,
        gl::RGB8 as i32,
        3,
        2,
        0,
        gl::RGB,
        gl::UNSIGNED_BYTE,
        Pixels::U8(&padded),
    );
    assert_eq!(
        bound_image(&ctx, TexTarget::D2, 0, 0)[3],
        [1.0, 1.0, 1.0, 1.0],
        "row 1 starts at byte 12"
    );
    ctx.pixel_store_i(gl::UNPACK_ALIGNMENT, 1);
    ctx.tex_image_2d(
        gl::TEXTURE_2D,
        0,
        gl::RGB8 as i32,
        3,
        2,
        0,
        gl::RGB,
        gl::UNSIGNED_BYTE,
        Pixels::U8(&padded[..18]),
    );
    assert_eq!(
        bound_image(&ctx, TexTarget::D2, 0, 0)[4],
        [1.0, 1.0, 1.0, 1.0],
        "now at byte 9"
    );
    ctx.pixel_store_i(gl::UNPACK_ALIGNMENT, 3);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidValue));
    assert_eq!(ctx.get_integerv(gl::UNPACK_ALIGNMENT), vec![1]);
    // Sub-image with row length and skips: a 2x1 block out of a 4-wide client image.
    ctx.pixel_store_i(gl::UNPACK_ROW_LENGTH, 4);
    ctx.pixel_store_i(gl::UNPACK_SKIP_PIXELS, 1);
    ctx.pixel_store_i(gl::UNPACK_SKIP_ROWS, 1);
    let src: Vec<f32> = (0..8 * 3).map(|i| i as f32 / 32.0).collect();
    ctx.tex_sub_image_2d(
        gl::TEXTURE_2D,
        0,
        1,
        1,
        2,
        1,
        gl::RGB,
        gl::FLOAT,
        Pixels::F32(&src),
    );
    no_error(&mut ctx);
    let img = bound_image(&ctx, TexTarget::D2, 0, 0);
    // Client pixel (1, 1) = element 5 -> components 15, 16, 17.
    let q = |v: f32| (v * 255.0).round_ties_even() / 255.0;
    assert_eq!(
        img[4],
        [q(15.0 / 32.0), q(16.0 / 32.0), q(17.0 / 32.0), 1.0]
    );
    assert_eq!(img[0], [0.0, 0.0, 0.0, 1.0], "outside the sub-image");
    ctx.tex_sub_image_2d(
        gl::TEXTURE_2D,
        0,
        2,
        0,
        2,
        1,
        gl::RGB,
        gl::FLOAT,
        Pixels::F32(&src),
    );
    assert_eq!(
        ctx.get_error(),
        Some(GlError::InvalidValue),
        "past the right edge"
    );
    ctx.tex_sub_image_2d(
        gl::TEXTURE_2D,
        1,
        0,
        0,
        1,
        1,
        gl::RGB,
        gl::FLOAT,
        Pixels::F32(&src),
    );
    assert_eq!(
        ctx.get_error(),
        Some(GlError::InvalidOperation),
        "level 1 has no image"
    );
    ctx.tex_sub_image_2d(
        gl::TEXTURE_2D,
        0,
        0,
        0,
        1,
        1,
        gl::DEPTH_COMPONENT,
        gl::FLOAT,
        Pixels::F32(&src),
    );
    assert_eq!(ctx.get_error(), Some(GlError::InvalidOperation));
}

#[test]
fn completeness_decides_fixed_function_texturing() {
    let mut ctx = Context::new();
    let tex = ctx.gen_textures(1)[0];
    ctx.bind_texture(gl::TEXTURE_2D, tex);
    ctx.enable(gl::TEXTURE_2D);
    ctx.tex_image_2d(
        gl::TEXTURE_2D,
        0,
        gl::RGBA as i32,
        4,
        4,
        0,
        gl::RGBA,
        gl::UNSIGNED_BYTE,
        Pixels::None,
    );
    assert_eq!(
        ctx.fixed_texture_target(0),
        None,
        "mipmaps missing for the default filter"
    );
    ctx.generate_mipmap(gl::TEXTURE_2D);
    assert_eq!(ctx.fixed_texture_target(0), Some(TexTarget::D2));
    assert_eq!(
        ctx.bound_texture(0, TexTarget::D2).complete_levels(),
        Some((0, 2))
    );
    // A cube map outranks the 2D texture, but only once it is complete.
    let cube = ctx.gen_textures(1)[0];
    ctx.bind_texture(gl::TEXTURE_CUBE_MAP, cube);
    ctx.enable(gl::TEXTURE_CUBE_MAP);
    ctx.tex_parameter_i(
        gl::TEXTURE_CUBE_MAP,
        gl::TEXTURE_MIN_FILTER,
        gl::LINEAR as i32,
    );
    for face in 0..5 {
        ctx.tex_image_2d(
            gl::TEXTURE_CUBE_MAP_POSITIVE_X + face,
            0,
            gl::RGB as i32,
            2,
            2,
            0,
            gl::RGB,
            gl::UNSIGNED_BYTE,
            Pixels::None,
        );
    }
    assert_eq!(ctx.fixed_texture_target(0), Some(TexTarget::D2));
    ctx.tex_image_2d(
        gl::TEXTURE_CUBE_MAP_NEGATIVE_Z,
        0,
        gl::RGB as i32,
        2,
        2,
        0,
        gl::RGB,
        gl::UNSIGNED_BYTE,
        Pixels::None,
    );
    assert_eq!(ctx.fixed_texture_target(0), Some(TexTarget::Cube));
    // GL_GENERATE_MIPMAP regenerates when the base level changes.
    ctx.tex_parameter_i(gl::TEXTURE_2D, gl::GENERATE_MIPMAP, 1);
    ctx.tex_image_2d(
        gl::TEXTURE_2D,
        0,
        gl::RGBA as i32,
        2,
        2,
        0,
        gl::RGBA,
        gl::FLOAT,
        Pixels::F32(&[1.0; 16]),
    );
    let l1 = bound_image(&ctx, TexTarget::D2, 0, 1);
    assert_eq!(l1, vec![[1.0; 4]]);
    assert_eq!(
        ctx.bound_texture(0, TexTarget::D2).complete_levels(),
        Some((0, 1))
    );
    ctx.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_BASE_LEVEL, 1);
    assert_eq!(
        ctx.bound_texture(0, TexTarget::D2).complete_levels(),
        Some((1, 1))
    );
    ctx.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_MAX_LEVEL, 0);
    assert_eq!(
        ctx.bound_texture(0, TexTarget::D2).complete_levels(),
        None,
        "base above max"
    );
    ctx.generate_mipmap(gl::TEXTURE_RECTANGLE);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidEnum));
    let empty = ctx.gen_textures(1)[0];
    ctx.bind_texture(gl::TEXTURE_3D, empty);
    ctx.generate_mipmap(gl::TEXTURE_3D);
    assert_eq!(
        ctx.get_error(),
        Some(GlError::InvalidOperation),
        "no base image"
    );
}

#[test]
fn parameters_and_their_errors() {
    let mut ctx = Context::new();
    let q = |ctx: &mut Context, pname| ctx.get_tex_parameter_iv(gl::TEXTURE_2D, pname);
    assert_eq!(
        q(&mut ctx, gl::TEXTURE_MIN_FILTER),
        vec![gl::NEAREST_MIPMAP_LINEAR as i32]
    );
    assert_eq!(q(&mut ctx, gl::TEXTURE_WRAP_S), vec![gl::REPEAT as i32]);
    for wrap in [
        gl::CLAMP,
        gl::CLAMP_TO_EDGE,
        gl::CLAMP_TO_BORDER,
        gl::MIRRORED_REPEAT,
        gl::REPEAT,
    ] {
        ctx.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_WRAP_R, wrap as i32);
        assert_eq!(q(&mut ctx, gl::TEXTURE_WRAP_R), vec![wrap as i32]);
    }
    ctx.tex_parameter_i(
        gl::TEXTURE_2D,
        gl::TEXTURE_MAG_FILTER,
        gl::LINEAR_MIPMAP_LINEAR as i32,
    );
    assert_eq!(
        ctx.get_error(),
        Some(GlError::InvalidEnum),
        "mipmap filter for magnification"
    );
    ctx.tex_parameter_f(gl::TEXTURE_2D, gl::TEXTURE_MIN_FILTER, 9729.5);
    assert_eq!(
        ctx.get_error(),
        Some(GlError::InvalidEnum),
        "not an integer enumerant"
    );
    ctx.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_BASE_LEVEL, -1);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidValue));
    ctx.tex_parameter_fv(
        gl::TEXTURE_2D,
        gl::TEXTURE_BORDER_COLOR,
        &[2.0, -1.0, 0.5, 1.0],
    );
    assert_eq!(
        ctx.get_tex_parameter_fv(gl::TEXTURE_2D, gl::TEXTURE_BORDER_COLOR),
        vec![1.0, 0.0, 0.5, 1.0]
    );
    ctx.tex_parameter_fv(gl::TEXTURE_2D, gl::TEXTURE_BORDER_COLOR, &[1.0]);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidValue));
    ctx.tex_parameter_i(
        gl::TEXTURE_2D,
        gl::TEXTURE_COMPARE_MODE,
        gl::COMPARE_R_TO_TEXTURE as i32,
    );
    ctx.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_COMPARE_FUNC, gl::GEQUAL as i32);
    ctx.tex_parameter_i(gl::TEXTURE_2D, gl::DEPTH_TEXTURE_MODE, gl::INTENSITY as i32);
    ctx.tex_parameter_f(gl::TEXTURE_2D, gl::TEXTURE_MIN_LOD, -3.5);
    no_error(&mut ctx);
    let p = ctx.bound_texture(0, TexTarget::D2).params;
    assert!(p.compare);
    assert_eq!(p.min_lod, -3.5);
    ctx.tex_parameter_i(gl::TEXTURE_2D, 0x1234, 0);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidEnum));
    // Rectangle textures: no repeat, no mipmaps, base level 0.
    let r = ctx.gen_textures(1)[0];
    ctx.bind_texture(gl::TEXTURE_RECTANGLE, r);
    assert_eq!(
        ctx.get_tex_parameter_iv(gl::TEXTURE_RECTANGLE, gl::TEXTURE_WRAP_S),
        vec![gl::CLAMP_TO_EDGE as i32]
    );
    ctx.tex_parameter_i(gl::TEXTURE_RECTANGLE, gl::TEXTURE_WRAP_S, gl::REPEAT as i32);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidEnum));
    ctx.tex_parameter_i(
        gl::TEXTURE_RECTANGLE,
        gl::TEXTURE_MIN_FILTER,
        gl::LINEAR_MIPMAP_NEAREST as i32,
    );
    assert_eq!(ctx.get_error(), Some(GlError::InvalidEnum));
    ctx.tex_parameter_i(gl::TEXTURE_RECTANGLE, gl::TEXTURE_BASE_LEVEL, 1);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidOperation));
}

#[test]
fn binding_names_and_units() {
    let mut ctx = Context::new();
    let [a, b] = ctx.gen_textures(2)[..] else {
        panic!("two names")
    };
    assert!(!ctx.is_texture(a), "generated but never bound");
    ctx.bind_texture(gl::TEXTURE_2D, a);
    assert!(ctx.is_texture(a));
    ctx.bind_texture(gl::TEXTURE_3D, a);
    assert_eq!(
        ctx.get_error(),
        Some(GlError::InvalidOperation),
        "a is a 2D texture"
    );
    ctx.active_texture(gl::TEXTURE0 + 5);
    ctx.bind_texture(gl::TEXTURE_2D, b);
    assert_eq!(ctx.get_integerv(gl::TEXTURE_BINDING_2D), vec![b as i32]);
    ctx.active_texture(gl::TEXTURE0);
    assert_eq!(ctx.get_integerv(gl::TEXTURE_BINDING_2D), vec![a as i32]);
    // Names need not come from glGenTextures.
    ctx.bind_texture(gl::TEXTURE_1D, 777);
    assert!(ctx.is_texture(777));
    ctx.delete_textures(&[a, b, 0, 12345]);
    assert_eq!(
        ctx.get_integerv(gl::TEXTURE_BINDING_2D),
        vec![0],
        "deleting unbinds"
    );
    ctx.active_texture(gl::TEXTURE0 + 5);
    assert_eq!(
        ctx.get_integerv(gl::TEXTURE_BINDING_2D),
        vec![0],
        "on every unit"
    );
    assert_eq!(
        ctx.get_integerv(gl::ACTIVE_TEXTURE),
        vec![(gl::TEXTURE0 + 5) as i32]
    );
    ctx.bind_texture(gl::TEXTURE_CUBE_MAP_POSITIVE_X, 1);
    assert_eq!(
        ctx.get_error(),
        Some(GlError::InvalidEnum),
        "a face is not a binding point"
    );
    assert!(ctx.gen_textures(-2).is_empty());
    assert_eq!(ctx.get_error(), Some(GlError::InvalidValue));
}

#[test]
fn environments_and_coordinate_generation() {
    let mut ctx = Context::new();
    ctx.tex_env_i(gl::TEXTURE_ENV, gl::TEXTURE_ENV_MODE, gl::DECAL as i32);
    ctx.tex_env_fv(
        gl::TEXTURE_ENV,
        gl::TEXTURE_ENV_COLOR,
        &[0.5, 2.0, -1.0, 1.0],
    );
    assert_eq!(
        ctx.get_tex_env_fv(gl::TEXTURE_ENV, gl::TEXTURE_ENV_COLOR),
        vec![0.5, 1.0, 0.0, 1.0],
        "clamped"
    );
    assert_eq!(
        ctx.builtin_state(common::state_field("gl_TextureEnvColor[0]")),
        vec![0.5, 1.0, 0.0, 1.0]
    );
    ctx.tex_env_i(gl::TEXTURE_ENV, gl::TEXTURE_ENV_MODE, gl::COMBINE as i32);
    ctx.tex_env_i(gl::TEXTURE_ENV, gl::COMBINE_RGB, gl::DOT3_RGB as i32);
    ctx.tex_env_i(gl::TEXTURE_ENV, gl::SRC1_RGB, (gl::TEXTURE0 + 3) as i32);
    ctx.tex_env_f(gl::TEXTURE_ENV, gl::RGB_SCALE, 4.0);
    no_error(&mut ctx);
    assert_eq!(
        ctx.get_tex_env_fv(gl::TEXTURE_ENV, gl::SRC1_RGB),
        vec![(gl::TEXTURE0 + 3) as f32]
    );
    ctx.tex_env_i(gl::TEXTURE_ENV, gl::COMBINE_ALPHA, gl::DOT3_RGBA as i32);
    assert_eq!(
        ctx.get_error(),
        Some(GlError::InvalidEnum),
        "no DOT3 for alpha"
    );
    ctx.tex_env_i(gl::TEXTURE_ENV, gl::OPERAND0_ALPHA, gl::SRC_COLOR as i32);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidEnum));
    ctx.tex_env_f(gl::TEXTURE_ENV, gl::ALPHA_SCALE, 3.0);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidValue));
    ctx.tex_env_i(gl::TEXTURE_ENV, gl::TEXTURE_ENV_MODE, gl::LINEAR as i32);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidEnum));
    ctx.tex_env_f(gl::TEXTURE_FILTER_CONTROL, gl::TEXTURE_LOD_BIAS, 1.5);
    assert_eq!(
        ctx.get_tex_env_fv(gl::TEXTURE_FILTER_CONTROL, gl::TEXTURE_LOD_BIAS),
        vec![1.5]
    );
    ctx.tex_env_i(gl::POINT_SPRITE, gl::COORD_REPLACE, 1);
    assert_eq!(
        ctx.fixed_texture_unit(0).map(|u| u.coord_replace),
        Some(true)
    );

    ctx.tex_gen_i(gl::R, gl::TEXTURE_GEN_MODE, gl::SPHERE_MAP as i32);
    assert_eq!(
        ctx.get_error(),
        Some(GlError::InvalidEnum),
        "sphere map is for s and t"
    );
    ctx.tex_gen_i(gl::Q, gl::TEXTURE_GEN_MODE, gl::REFLECTION_MAP as i32);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidEnum));
    ctx.tex_gen_i(gl::Q, gl::TEXTURE_GEN_MODE, gl::EYE_LINEAR as i32);
    ctx.translate_f(0.0, 0.0, -2.0);
    ctx.tex_gen_fv(gl::S, gl::EYE_PLANE, &[0.0, 0.0, 1.0, 0.0]);
    assert_eq!(
        ctx.get_tex_gen_fv(gl::S, gl::EYE_PLANE),
        vec![0.0, 0.0, 1.0, 2.0],
        "p M^-1"
    );
    ctx.tex_gen_fv(gl::S, gl::OBJECT_PLANE, &[1.0, 2.0, 3.0, 4.0]);
    assert_eq!(
        ctx.builtin_state(common::state_field("gl_ObjectPlaneS[0]")),
        vec![1.0, 2.0, 3.0, 4.0]
    );
    ctx.enable(gl::TEXTURE_GEN_S);
    assert!(ctx.is_enabled(gl::TEXTURE_GEN_S));
    ctx.active_texture(gl::TEXTURE1);
    assert!(!ctx.is_enabled(gl::TEXTURE_GEN_S), "per unit");
    // Units above GL_MAX_TEXTURE_UNITS have no fixed-function state.
    ctx.active_texture(gl::TEXTURE0 + 9);
    ctx.tex_env_i(gl::TEXTURE_ENV, gl::TEXTURE_ENV_MODE, gl::REPLACE as i32);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidOperation));
    ctx.enable(gl::TEXTURE_2D);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidOperation));
    ctx.tex_gen_i(gl::S, gl::TEXTURE_GEN_MODE, gl::OBJECT_LINEAR as i32);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidOperation));
}
