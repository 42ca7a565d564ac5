//! The `coarse_shading` knob through the whole pipeline: an eligible textured program against
//! its analytic coarse image, and every kind of ineligible program (and texture) drawing
//! bit-identically to the precise pipeline.

mod common;

use common::program;
use tessera_engine::{gl, Context, Knobs, Pixels, Precision};
use tessera_raster::limits::COARSE_PIXEL;

const W: u32 = 64;

const VS: &str = "void main() { gl_TexCoord[0] = gl_MultiTexCoord0; gl_Position = gl_Vertex; }";

/// A 64x64 texture whose texel (i, j) is (4i, 4j, 0, 255), on unit 0, with `min`/`mag`
/// filters (mipmaps generated when `min` needs them), clamped to the edge.
fn ramp(ctx: &mut Context, min: u32, mag: u32) {
    let texels: Vec<u8> = (0..W * W)
        .flat_map(|k| [(k % W * 4) as u8, (k / W * 4) as u8, 0, 255])
        .collect();
    let tex = ctx.gen_textures(1)[0];
    ctx.bind_texture(gl::TEXTURE_2D, tex);
    ctx.tex_image_2d(
        gl::TEXTURE_2D,
        0,
        gl::RGBA as i32,
        W as i32,
        W as i32,
        0,
        gl::RGBA,
        gl::UNSIGNED_BYTE,
        Pixels::U8(&texels),
    );
    ctx.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_MIN_FILTER, min as i32);
    ctx.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_MAG_FILTER, mag as i32);
    for wrap in [gl::TEXTURE_WRAP_S, gl::TEXTURE_WRAP_T] {
        ctx.tex_parameter_i(gl::TEXTURE_2D, wrap, gl::CLAMP_TO_EDGE as i32);
    }
    if min != gl::NEAREST && min != gl::LINEAR {
        ctx.generate_mipmap(gl::TEXTURE_2D);
    }
}

/// The image of `fs` over the whole viewport (texture coordinates 0..1 across it, depth
/// test on) with the knobs `knobs`.
fn image(fs: &str, knobs: Knobs, min: u32, mag: u32) -> Vec<u8> {
    let mut ctx = Context::with_framebuffer(W, W, true);
    ctx.set_knobs(Some(knobs));
    ctx.enable(gl::DEPTH_TEST);
    ctx.clear(gl::COLOR_BUFFER_BIT | gl::DEPTH_BUFFER_BIT);
    let p = program(&mut ctx, Some(VS), Some(fs));
    ctx.use_program(p);
    ramp(&mut ctx, min, mag);
    ctx.begin(gl::QUADS);
    for (s, t) in [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)] {
        ctx.tex_coord_2f(s, t);
        ctx.vertex_3f(2.0 * s - 1.0, 2.0 * t - 1.0, 0.3 * s - 0.2 * t);
    }
    ctx.end();
    assert_eq!(ctx.last_draw_failure(), None);
    assert_eq!(ctx.get_error(), None);
    ctx.read_pixels_rgba8(0, 0, W, W)
}

const TEXTURED: &str = "uniform sampler2D tex;
    void main() { gl_FragColor = texture2D(tex, gl_TexCoord[0].st); }";

fn coarse() -> Knobs {
    Knobs::only("coarse_shading").expect("a knob")
}

#[test]
fn the_draft_tier_shades_coarsely_and_the_others_do_not() {
    assert!(Knobs::of(Precision::Draft).coarse_shading);
    assert!(!Knobs::of(Precision::Fast).coarse_shading);
    assert!(!Knobs::of(Precision::Precise).coarse_shading);
}

/// Pixel (x, y)'s texture coordinate is texel (x, y)'s centre, so the precise image is
/// (4x, 4y); a 2x2 coarse pixel covering pixels 2i, 2i + 1 samples between texels 2i and
/// 2i + 1, (8i + 2): every pixel is 2 steps off, which is half a coarse pixel of the gradient.
#[test]
fn a_textured_ramp_is_shaded_at_the_coarse_pixel_centres() {
    let fine = image(TEXTURED, Knobs::default(), gl::LINEAR, gl::LINEAR);
    let got = image(TEXTURED, coarse(), gl::LINEAR, gl::LINEAR);
    for (i, (p, q)) in got.chunks_exact(4).zip(fine.chunks_exact(4)).enumerate() {
        let (x, y) = (i as u32 % W, i as u32 / W);
        assert_eq!(q[..2], [4 * x as u8, 4 * y as u8], "precise ({x}, {y})");
        let at = |v: u32, c: i32| {
            let c = c as u32;
            4 * c * (v / c) + 2 * (c - 1)
        };
        let want = [at(x, COARSE_PIXEL.0), at(y, COARSE_PIXEL.1)];
        for k in 0..2 {
            assert!(
                (i32::from(p[k]) - want[k] as i32).abs() <= 1,
                "coarse ({x}, {y}) channel {k}: {} vs {}",
                p[k],
                want[k]
            );
        }
        assert_eq!(p[2..], [0, 255]);
    }
}

#[test]
fn ineligible_programs_and_textures_draw_as_the_precise_pipeline() {
    let cases = [
        (
            "derivatives",
            "uniform sampler2D tex; void main() {
               vec4 c = texture2D(tex, gl_TexCoord[0].st);
               gl_FragColor = c + vec4(dFdx(c.r), fwidth(c.g), 0.0, 0.0); }",
            gl::LINEAR,
        ),
        (
            "gl_FragCoord",
            "uniform sampler2D tex; void main() {
               gl_FragColor = texture2D(tex, gl_TexCoord[0].st) * (gl_FragCoord.x / 64.0); }",
            gl::LINEAR,
        ),
        (
            "discard",
            "uniform sampler2D tex; void main() {
               vec4 c = texture2D(tex, gl_TexCoord[0].st);
               if (c.r > 0.9) discard;
               gl_FragColor = c; }",
            gl::LINEAR,
        ),
        (
            "gl_FragDepth",
            "uniform sampler2D tex; void main() {
               gl_FragColor = texture2D(tex, gl_TexCoord[0].st);
               gl_FragDepth = gl_FragCoord.z * 0.5; }",
            gl::LINEAR,
        ),
        // Eligible, but the texture's mipmaps make the implicit LOD matter.
        ("mipmapped texture", TEXTURED, gl::LINEAR_MIPMAP_LINEAR),
        // Eligible, but too cheap a kernel for coarse shading to pay.
        (
            "cheap kernel",
            "void main() { gl_FragColor = gl_TexCoord[0]; }",
            gl::LINEAR,
        ),
    ];
    for (name, fs, min) in cases {
        let fine = image(fs, Knobs::default(), min, gl::LINEAR);
        let got = image(fs, coarse(), min, gl::LINEAR);
        assert!(
            got == fine,
            "{name}: the coarse_shading knob changed the image"
        );
    }
    // Eligible program, but minification and magnification filters differ, so the LOD
    // chooses between them.
    let fine = image(TEXTURED, Knobs::default(), gl::NEAREST, gl::LINEAR);
    assert!(image(TEXTURED, coarse(), gl::NEAREST, gl::LINEAR) == fine);
}
