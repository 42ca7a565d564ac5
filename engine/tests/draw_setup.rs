//! What the draw path takes from the context: the executable, its samplers' textures and the
//! program-dependent pipeline choices.

mod common;

use common::program;
use tessera_engine::{gl, Context, Pixels};
use tessera_glsl::Stage;

const VS: &str = "void main() { gl_Position = ftransform(); gl_FrontColor = gl_Color; gl_BackColor = gl_Color.bgra; }";

#[test]
fn back_colours_and_point_size_follow_the_vertex_stage() {
    let mut ctx = Context::new();
    assert!(ctx.vertex_stage_is_fixed_function());
    ctx.enable(gl::LIGHTING);
    ctx.light_model_i(gl::LIGHT_MODEL_TWO_SIDE, 1);
    assert!(
        ctx.draw_config().back_colors,
        "two-sided fixed-function lighting"
    );
    ctx.disable(gl::LIGHTING);
    assert!(
        !ctx.draw_config().back_colors,
        "unlit: one colour for both faces"
    );
    ctx.point_parameter_fv(gl::POINT_DISTANCE_ATTENUATION, &[1.0, 0.0, 0.5]);
    assert!(ctx.draw_config().shader_point_size);

    let p = program(
        &mut ctx,
        Some(VS),
        Some("void main() { gl_FragColor = gl_Color; }"),
    );
    ctx.use_program(p);
    assert!(!ctx.vertex_stage_is_fixed_function());
    let c = ctx.draw_config();
    assert!(
        !c.back_colors && !c.shader_point_size,
        "an application shader needs the enables"
    );
    ctx.enable(gl::VERTEX_PROGRAM_TWO_SIDE);
    ctx.enable(gl::VERTEX_PROGRAM_POINT_SIZE);
    let c = ctx.draw_config();
    assert!(c.back_colors && c.shader_point_size);

    // A fragment-only program keeps fixed-function vertex processing.
    let f = program(
        &mut ctx,
        None,
        Some("void main() { gl_FragColor = gl_Color; }"),
    );
    ctx.use_program(f);
    assert!(ctx.vertex_stage_is_fixed_function());
}

#[test]
fn clip_planes_in_eye_space() {
    let mut ctx = Context::new();
    ctx.translate_f(0.0, 1.0, 0.0);
    ctx.clip_plane(gl::CLIP_PLANE0 + 1, &[0.0, 1.0, 0.0, 0.0]);
    ctx.enable(gl::CLIP_PLANE0 + 1);
    let planes = ctx.draw_config().clip_planes;
    assert_eq!(planes[1], Some([0.0, 1.0, 0.0, -1.0]));
    assert!(planes
        .iter()
        .enumerate()
        .all(|(i, p)| (i == 1) == p.is_some()));
}

#[test]
fn samplers_find_their_textures() {
    let mut ctx = Context::new();
    let fs = "uniform sampler2D a; uniform samplerCube b;
        void main() { gl_FragColor = texture2D(a, gl_TexCoord[0].st) + textureCube(b, gl_TexCoord[0].stp); }";
    let p = program(&mut ctx, Some(VS), Some(fs));
    ctx.use_program(p);
    let [t2d, cube] = ctx.gen_textures(2)[..] else {
        panic!("names")
    };
    ctx.active_texture(gl::TEXTURE3);
    ctx.bind_texture(gl::TEXTURE_2D, t2d);
    ctx.tex_image_2d(
        gl::TEXTURE_2D,
        0,
        gl::RGBA as i32,
        3,
        5,
        0,
        gl::RGBA,
        gl::FLOAT,
        Pixels::None,
    );
    ctx.active_texture(gl::TEXTURE4);
    ctx.bind_texture(gl::TEXTURE_CUBE_MAP, cube);
    let loc_a = ctx.get_uniform_location(p, "a");
    let loc_b = ctx.get_uniform_location(p, "b");
    ctx.uniform_1i(loc_a, 3);
    ctx.uniform_1i(loc_b, 3);
    assert!(
        ctx.prepare_draw().is_err(),
        "GL 2.1 section 2.15.4: samplers of different types on one unit fail at the draw"
    );
    ctx.uniform_1i(loc_b, 4);
    ctx.prepare_draw().expect("one sampler type per unit");
    let exe = ctx.current_executable().expect("executable");
    let samplers = &exe.program.fragment.samplers;
    assert_eq!(samplers.len(), 2);
    for (i, s) in samplers.iter().enumerate() {
        let tex = ctx
            .sampler_texture(exe, Stage::Fragment, i as u32)
            .expect("texture");
        if s.name == "a" {
            let img = tex.image(0, 0).expect("image");
            assert_eq!((img.width, img.height), (3, 5));
            assert!(
                !tex.is_complete(),
                "mipmaps missing: samples as (0, 0, 0, 1)"
            );
        } else {
            assert!(
                tex.image(0, 0).is_none(),
                "the cube map of unit 4 has no image"
            );
        }
    }
    assert!(ctx.sampler_texture(exe, Stage::Vertex, 0).is_none());
}
