//! `ARB_color_buffer_float` colour clamping (`glClampColorARB`) against the values the
//! extension's specification gives: vertex colours clamped before interpolation, fragment
//! colours before they are stored in a floating-point buffer, and the colours `glReadPixels`
//! returns, each `GL_TRUE`, `GL_FALSE` or `GL_FIXED_ONLY` (clamp unless a buffer involved is
//! floating-point). Every value drawn is exact in binary (2, -0.5, 0.25, 3...) and the
//! quads cover the whole 4x4 target, so each expected value is exact (tolerance 0).

mod common;

use common::program;
use tessera_engine::{gl, Context, ContextOptions, GlError};

const W: i32 = 4;

fn context() -> Context {
    Context::with_options(ContextOptions::new(W as u32, W as u32)).expect("context")
}

/// A `GL_RGBA32F` renderbuffer target, bound for drawing and reading.
fn float_target(ctx: &mut Context) {
    let rb = ctx.gen_renderbuffers(1)[0];
    ctx.bind_renderbuffer(gl::RENDERBUFFER, rb);
    ctx.renderbuffer_storage(gl::RENDERBUFFER, gl::RGBA32F, W, W);
    let fb = ctx.gen_framebuffers(1)[0];
    ctx.bind_framebuffer(gl::FRAMEBUFFER, fb);
    ctx.framebuffer_renderbuffer(gl::FRAMEBUFFER, gl::COLOR_ATTACHMENT0, gl::RENDERBUFFER, rb);
    assert_eq!(
        ctx.check_framebuffer_status(gl::FRAMEBUFFER),
        gl::FRAMEBUFFER_COMPLETE
    );
}

/// Pixel (1, 2) as floats.
fn read(ctx: &mut Context) -> [f32; 4] {
    let b = ctx.read_pixels(1, 2, 1, 1, gl::RGBA, gl::FLOAT);
    assert_eq!(ctx.get_error(), None);
    std::array::from_fn(|k| {
        f32::from_le_bytes([b[4 * k], b[4 * k + 1], b[4 * k + 2], b[4 * k + 3]])
    })
}

/// A quad over the whole target in the current colour, through the current program.
fn fill(ctx: &mut Context) {
    ctx.clear(gl::COLOR_BUFFER_BIT);
    ctx.begin(gl::QUADS);
    for (x, y) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
        ctx.vertex_2f(x, y);
    }
    ctx.end();
    assert_eq!(ctx.last_draw_failure(), None);
    assert_eq!(ctx.get_error(), None);
}

fn get(ctx: &mut Context, pname: u32) -> i32 {
    ctx.get_integerv(pname)[0]
}

const OVER: &str = "void main() { gl_FragColor = vec4(2.0, -0.5, 0.25, 3.0); }";

#[test]
fn state_defaults_errors_and_queries() {
    let mut ctx = context();
    assert_eq!(get(&mut ctx, gl::CLAMP_VERTEX_COLOR), gl::TRUE as i32);
    assert_eq!(
        get(&mut ctx, gl::CLAMP_FRAGMENT_COLOR),
        gl::FIXED_ONLY as i32
    );
    assert_eq!(get(&mut ctx, gl::CLAMP_READ_COLOR), gl::FIXED_ONLY as i32);
    assert_eq!(get(&mut ctx, gl::RGBA_FLOAT_MODE_ARB), 0);
    ctx.clamp_color(gl::CLAMP_READ_COLOR, gl::FALSE);
    assert_eq!(get(&mut ctx, gl::CLAMP_READ_COLOR), gl::FALSE as i32);
    ctx.clamp_color(gl::BLEND, gl::TRUE);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidEnum));
    ctx.clamp_color(gl::CLAMP_VERTEX_COLOR, 2);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidEnum));
    assert_eq!(get(&mut ctx, gl::CLAMP_VERTEX_COLOR), gl::TRUE as i32);
    ctx.begin(gl::POINTS);
    ctx.clamp_color(gl::CLAMP_VERTEX_COLOR, gl::FALSE);
    ctx.end();
    assert_eq!(ctx.get_error(), Some(GlError::InvalidOperation));
    assert_eq!(get(&mut ctx, gl::CLAMP_VERTEX_COLOR), gl::TRUE as i32);
    float_target(&mut ctx);
    assert_eq!(get(&mut ctx, gl::RGBA_FLOAT_MODE_ARB), 1);
}

#[test]
fn fragment_and_read_clamps_on_a_float_buffer() {
    let mut ctx = context();
    float_target(&mut ctx);
    let p = program(&mut ctx, None, Some(OVER));
    ctx.use_program(p);
    // FIXED_ONLY for both: a float buffer keeps and returns the values as written.
    fill(&mut ctx);
    assert_eq!(read(&mut ctx), [2.0, -0.5, 0.25, 3.0]);
    ctx.clamp_color(gl::CLAMP_READ_COLOR, gl::TRUE);
    assert_eq!(read(&mut ctx), [1.0, 0.0, 0.25, 1.0]);
    ctx.clamp_color(gl::CLAMP_READ_COLOR, gl::FIXED_ONLY);
    ctx.clamp_color(gl::CLAMP_FRAGMENT_COLOR, gl::TRUE);
    fill(&mut ctx);
    assert_eq!(read(&mut ctx), [1.0, 0.0, 0.25, 1.0]);
    // Blending into the float buffer takes the clamped source: 1 + 1 (ONE, ONE) is 2.
    ctx.enable(gl::BLEND);
    ctx.blend_func(gl::ONE, gl::ONE);
    ctx.begin(gl::QUADS);
    for (x, y) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
        ctx.vertex_2f(x, y);
    }
    ctx.end();
    assert_eq!(read(&mut ctx), [2.0, 0.0, 0.5, 2.0]);
}

#[test]
fn fixed_point_buffers_clamp_whatever_the_state() {
    let mut ctx = context();
    let p = program(&mut ctx, None, Some(OVER));
    ctx.use_program(p);
    ctx.clamp_color(gl::CLAMP_FRAGMENT_COLOR, gl::FALSE);
    ctx.clamp_color(gl::CLAMP_READ_COLOR, gl::FALSE);
    fill(&mut ctx);
    assert_eq!(
        ctx.read_pixels(1, 2, 1, 1, gl::RGBA, gl::UNSIGNED_BYTE),
        vec![255, 0, 64, 255]
    );
    assert_eq!(read(&mut ctx), [1.0, 0.0, 64.0 / 255.0, 1.0]);
}

#[test]
fn vertex_clamp_applies_before_interpolation() {
    let mut ctx = context();
    float_target(&mut ctx);
    // Fixed function without lighting: the current colour is the vertex colour.
    ctx.color_4f(2.0, 0.5, -1.0, 1.0);
    fill(&mut ctx);
    assert_eq!(read(&mut ctx), [1.0, 0.5, 0.0, 1.0]);
    ctx.clamp_color(gl::CLAMP_VERTEX_COLOR, gl::FALSE);
    fill(&mut ctx);
    assert_eq!(read(&mut ctx), [2.0, 0.5, -1.0, 1.0]);
    // FIXED_ONLY with a float draw buffer: not clamped either.
    ctx.clamp_color(gl::CLAMP_VERTEX_COLOR, gl::FIXED_ONLY);
    fill(&mut ctx);
    assert_eq!(read(&mut ctx), [2.0, 0.5, -1.0, 1.0]);
}

#[test]
fn attribute_groups_and_display_lists() {
    let mut ctx = context();
    ctx.push_attrib(gl::COLOR_BUFFER_BIT | gl::LIGHTING_BIT);
    ctx.clamp_color(gl::CLAMP_VERTEX_COLOR, gl::FALSE);
    ctx.clamp_color(gl::CLAMP_FRAGMENT_COLOR, gl::TRUE);
    ctx.clamp_color(gl::CLAMP_READ_COLOR, gl::FALSE);
    ctx.pop_attrib();
    assert_eq!(get(&mut ctx, gl::CLAMP_VERTEX_COLOR), gl::TRUE as i32);
    assert_eq!(
        get(&mut ctx, gl::CLAMP_FRAGMENT_COLOR),
        gl::FIXED_ONLY as i32
    );
    assert_eq!(get(&mut ctx, gl::CLAMP_READ_COLOR), gl::FIXED_ONLY as i32);
    // GL_ENABLE_BIT holds the vertex and fragment clamps, not the read clamp.
    ctx.push_attrib(gl::ENABLE_BIT);
    ctx.clamp_color(gl::CLAMP_FRAGMENT_COLOR, gl::TRUE);
    ctx.clamp_color(gl::CLAMP_READ_COLOR, gl::TRUE);
    ctx.pop_attrib();
    assert_eq!(
        get(&mut ctx, gl::CLAMP_FRAGMENT_COLOR),
        gl::FIXED_ONLY as i32
    );
    assert_eq!(get(&mut ctx, gl::CLAMP_READ_COLOR), gl::TRUE as i32);
    let list = ctx.gen_lists(1);
    ctx.new_list(list, gl::COMPILE);
    ctx.clamp_color(gl::CLAMP_VERTEX_COLOR, gl::FALSE);
    ctx.end_list();
    assert_eq!(get(&mut ctx, gl::CLAMP_VERTEX_COLOR), gl::TRUE as i32);
    ctx.call_list(list);
    assert_eq!(get(&mut ctx, gl::CLAMP_VERTEX_COLOR), gl::FALSE as i32);
    assert_eq!(ctx.get_error(), None);
}

/// A floating-point surface (an OSMesa `GL_FLOAT` buffer) follows the same rules as a float
/// framebuffer object: unclamped under the defaults, clamped with the fragment clamp on.
#[test]
fn a_float_surface_is_a_float_buffer() {
    let mut ctx = Context::with_options(ContextOptions {
        color: tessera_raster::ColorFormat::Rgba32f,
        ..ContextOptions::new(W as u32, W as u32)
    })
    .expect("context");
    assert_eq!(get(&mut ctx, gl::RGBA_FLOAT_MODE_ARB), 1);
    let p = program(&mut ctx, None, Some(OVER));
    ctx.use_program(p);
    fill(&mut ctx);
    assert_eq!(read(&mut ctx), [2.0, -0.5, 0.25, 3.0]);
    ctx.clamp_color(gl::CLAMP_FRAGMENT_COLOR, gl::TRUE);
    fill(&mut ctx);
    assert_eq!(read(&mut ctx), [1.0, 0.0, 0.25, 1.0]);
    ctx.use_program(0);
    ctx.clamp_color(gl::CLAMP_FRAGMENT_COLOR, gl::FIXED_ONLY);
    ctx.color_4f(2.0, 0.5, -1.0, 1.0);
    ctx.clamp_color(gl::CLAMP_VERTEX_COLOR, gl::FALSE);
    fill(&mut ctx);
    assert_eq!(read(&mut ctx), [2.0, 0.5, -1.0, 1.0]);
}
