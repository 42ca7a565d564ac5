//! Reference shading (`Context::set_reference_shading`: the program on the f64 interpreter)
//! against values computed in f64 here from the shader's formula, and the JIT's tiers against
//! it: the precise tier within one 8-bit step everywhere, the fast tier within two.

mod common;

use common::program;
use tessera_engine::{gl, Context, Precision};

const W: u32 = 32;

fn unorm8(v: f64) -> u8 {
    (v.clamp(0.0, 1.0) * 255.0).round() as u8
}

/// Links the pass-through vertex stage (`uv` = the vertex's xy) with `fs` and uses it.
fn uv_program(ctx: &mut Context, fs: &str) -> u32 {
    let p = program(
        ctx,
        Some("varying vec2 uv; void main() { uv = gl_Vertex.xy; gl_Position = gl_Vertex; }"),
        Some(fs),
    );
    ctx.use_program(p);
    p
}

/// A quad covering the window, in immediate mode.
fn full_window_quad(ctx: &mut Context) {
    ctx.begin(gl::QUADS);
    for (x, y) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
        ctx.vertex_2f(x, y);
    }
    ctx.end();
}

/// Draws a full-window quad with `fs`, with the given shading, and reads the window back.
fn render(fs: &str, reference: bool, precision: Precision) -> Vec<u8> {
    let mut ctx = Context::with_framebuffer(W, W, true);
    ctx.clear(gl::COLOR_BUFFER_BIT | gl::DEPTH_BUFFER_BIT);
    uv_program(&mut ctx, fs);
    ctx.set_precision(precision);
    ctx.set_reference_shading(reference);
    assert!(ctx.reference_shading() == reference);
    full_window_quad(&mut ctx);
    assert_eq!(ctx.last_draw_failure(), None);
    assert_eq!(ctx.get_error(), None);
    ctx.read_pixels_rgba8(0, 0, W, W)
}

/// Binds an 8x8 RGBA8 texture of bytes `i * step mod 256`, LINEAR filtered, on unit 0.
fn bind_texture(ctx: &mut Context, step: usize) {
    let tex = ctx.gen_textures(1)[0];
    ctx.bind_texture(gl::TEXTURE_2D, tex);
    let texels: Vec<u8> = (0..8 * 8 * 4).map(|i| (i * step % 256) as u8).collect();
    ctx.tex_image_2d(
        gl::TEXTURE_2D,
        0,
        gl::RGBA as i32,
        8,
        8,
        0,
        gl::RGBA,
        gl::UNSIGNED_BYTE,
        tessera_engine::Pixels::U8(&texels),
    );
    ctx.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_MIN_FILTER, gl::LINEAR as i32);
}

fn max_diff(a: &[u8], b: &[u8]) -> u8 {
    a.iter()
        .zip(b)
        .map(|(x, y)| x.abs_diff(*y))
        .max()
        .unwrap_or(0)
}

const LIGHTING: &str = "varying vec2 uv;
    void main() {
        vec3 n = normalize(vec3(uv, 1.0));
        vec3 l = normalize(vec3(0.3, 0.5, 1.0));
        float d = max(dot(n, l), 0.0);
        float s = pow(d, 24.0);
        float e = exp2(-4.0 * dot(uv, uv)) * 0.5 + 0.25 * sin(6.0 * uv.x) + 0.25;
        if (uv.y > 0.9 && uv.x > 0.9) discard;
        gl_FragColor = vec4(d, s, e, log2(2.0 + uv.x));
    }";

/// The same formula in f64 at the centre of pixel (x, y); `None` where it discards.
fn lighting_f64(x: u32, y: u32) -> Option<[f64; 4]> {
    // gl_Vertex.xy interpolated to the pixel centre: exact in the window's linear mapping.
    let u = (x as f64 + 0.5) / W as f64 * 2.0 - 1.0;
    let v = (y as f64 + 0.5) / W as f64 * 2.0 - 1.0;
    if v > 0.9 && u > 0.9 {
        return None;
    }
    let norm = |a: [f64; 3]| {
        let l = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
        [a[0] / l, a[1] / l, a[2] / l]
    };
    let n = norm([u, v, 1.0]);
    let l = norm([0.3, 0.5, 1.0]);
    let d = (n[0] * l[0] + n[1] * l[1] + n[2] * l[2]).max(0.0);
    let e = (-4.0 * (u * u + v * v)).exp2() * 0.5 + 0.25 * (6.0 * u).sin() + 0.25;
    Some([d, d.powf(24.0), e, (2.0 + u).log2()])
}

#[test]
fn reference_shading_matches_the_formula_in_f64() {
    let img = render(LIGHTING, true, Precision::Precise);
    let mut worst = 0u8;
    for y in 0..W {
        for x in 0..W {
            let i = ((y * W + x) * 4) as usize;
            let got = &img[i..i + 4];
            match lighting_f64(x, y) {
                // Discarded: the clear colour.
                None => assert_eq!(got, [0, 0, 0, 0], "pixel {x},{y} should be discarded"),
                Some(want) => {
                    for (k, &w) in want.iter().enumerate() {
                        // Rounding to 8 bits can land on either side when the f32
                        // interpolated input differs from the exact centre in its last bit.
                        worst = worst.max(got[k].abs_diff(unorm8(w)));
                    }
                }
            }
        }
    }
    assert!(
        worst <= 1,
        "reference image differs from f64 by {worst}/255"
    );
}

#[test]
fn jit_tiers_stay_within_their_bounds_of_the_reference() {
    let reference = render(LIGHTING, true, Precision::Precise);
    let precise = render(LIGHTING, false, Precision::Precise);
    let fast = render(LIGHTING, false, Precision::Fast);
    assert!(max_diff(&precise, &reference) <= 1);
    assert!(max_diff(&fast, &reference) <= 2);
}

#[test]
fn reference_shading_samples_textures_like_the_jit() {
    let fs = "uniform sampler2D tex; varying vec2 uv;
        void main() { gl_FragColor = texture2D(tex, uv * 0.7 + 0.5) * 0.9 + 0.05; }";
    let image = |reference: bool| {
        let mut ctx = Context::with_framebuffer(W, W, true);
        uv_program(&mut ctx, fs);
        bind_texture(&mut ctx, 37);
        ctx.set_reference_shading(reference);
        full_window_quad(&mut ctx);
        assert_eq!(ctx.last_draw_failure(), None);
        ctx.read_pixels_rgba8(0, 0, W, W)
    };
    let (r, j) = (image(true), image(false));
    assert!(r.iter().any(|&v| v != 0), "the texture reached the image");
    assert!(max_diff(&r, &j) <= 1);
}

/// The reference evaluates in f64: `(1e4 + t) - 1e4` keeps `t` there, while f32 arithmetic
/// (the JIT, either tier) rounds it to a multiple of 2^-10.
#[test]
fn reference_shading_evaluates_in_double_precision() {
    let fs = "varying vec2 uv;
        void main() { float t = 0.25 + 0.2 * uv.x;
                      gl_FragColor = vec4(((1e4 + t * 0.001) - 1e4) * 1000.0); }";
    let reference = render(fs, true, Precision::Precise);
    let jit = render(fs, false, Precision::Precise);
    for x in 0..W {
        let u = (x as f64 + 0.5) / W as f64 * 2.0 - 1.0;
        let want = unorm8(0.25 + 0.2 * u);
        assert!(reference[(x * 4) as usize].abs_diff(want) <= 1, "x = {x}");
    }
    assert!(max_diff(&reference, &jit) > 10, "f32 loses t's low bits");
}

/// Small triangles leave one 2x2 quad of most 4x2 blocks empty, and the JIT then skips that
/// quad's lookups; the image must still be the reference's, for a lookup at per-pixel
/// coordinates and for one at uniform coordinates (whose result the kernel reads from lane 0).
#[test]
fn skipped_quads_do_not_change_the_image() {
    let fs = "uniform sampler2D tex; uniform vec2 at; varying vec2 uv;
        void main() {
            vec4 a = texture2D(tex, uv * 0.6 + 0.5);
            // A uniform variable assigned under a uniform condition: kept as one scalar.
            vec4 b = vec4(0.0);
            if (at.x > 0.0) b = texture2D(tex, at);
            gl_FragColor = a * 0.5 + b * 0.5;
        }";
    let image = |reference: bool| {
        let mut ctx = Context::with_framebuffer(W, W, true);
        let p = uv_program(&mut ctx, fs);
        let at = ctx.get_uniform_location(p, "at");
        ctx.uniform_2f(at, 0.3, 0.7);
        bind_texture(&mut ctx, 53);
        ctx.set_reference_shading(reference);
        ctx.begin(gl::TRIANGLES);
        // Triangles of about one pixel on a jittered grid.
        let step = 2.0 / W as f32;
        for j in 0..W {
            for i in 0..W {
                let (x, y) = (-1.0 + i as f32 * step, -1.0 + j as f32 * step);
                let d = step * (0.3 + 0.5 * (((i * 7 + j * 3) % 5) as f32 / 5.0));
                ctx.vertex_2f(x, y);
                ctx.vertex_2f(x + d * 1.7, y + d * 0.4);
                ctx.vertex_2f(x + d * 0.2, y + d * 1.6);
            }
        }
        ctx.end();
        assert_eq!(ctx.last_draw_failure(), None);
        ctx.read_pixels_rgba8(0, 0, W, W)
    };
    let (r, j) = (image(true), image(false));
    assert!(
        r.chunks(4).filter(|p| p[3] != 0).count() > 100,
        "the triangles drew"
    );
    assert!(max_diff(&r, &j) <= 1);
}

/// `GL_ARB_shader_texture_lod`'s explicit gradients, on a mipmapped texture: the JIT (whose
/// lookups pass the derivatives through the sampler's operand block) and the reference
/// interpreter pick the same levels, within one 8-bit step; and the gradients matter (the
/// image differs from sampling the base level).
#[test]
fn explicit_gradients_sample_like_the_reference() {
    let grad = "#extension GL_ARB_shader_texture_lod : require
        uniform sampler2D tex; varying vec2 uv;
        void main() {
            vec2 p = uv * 0.5 + 0.5;
            gl_FragColor = texture2DGradARB(tex, p, vec2(abs(uv.x) * 0.4, 0.0), vec2(0.0, 0.05));
        }";
    let base = "#extension GL_ARB_shader_texture_lod : require
        uniform sampler2D tex; varying vec2 uv;
        void main() { gl_FragColor = texture2DLod(tex, uv * 0.5 + 0.5, 0.0); }";
    let image = |fs: &str, reference: bool| {
        let mut ctx = Context::with_framebuffer(W, W, true);
        uv_program(&mut ctx, fs);
        bind_texture(&mut ctx, 37);
        ctx.generate_mipmap(gl::TEXTURE_2D);
        ctx.tex_parameter_i(
            gl::TEXTURE_2D,
            gl::TEXTURE_MIN_FILTER,
            gl::LINEAR_MIPMAP_LINEAR as i32,
        );
        ctx.set_reference_shading(reference);
        full_window_quad(&mut ctx);
        assert_eq!(ctx.last_draw_failure(), None);
        assert_eq!(ctx.get_error(), None);
        ctx.read_pixels_rgba8(0, 0, W, W)
    };
    let (r, j) = (image(grad, true), image(grad, false));
    assert!(max_diff(&r, &j) <= 1, "JIT and reference differ");
    assert!(
        max_diff(&j, &image(base, false)) > 16,
        "the gradients chose no other level than the base"
    );
}
