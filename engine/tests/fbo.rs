//! Framebuffer objects (`ARB_framebuffer_object` on GL 2.1): rendering into renderbuffers
//! and textures and sampling the result, depth textures, blits, completeness, multiple
//! render targets, queries and the errors each call names. Expected values are computed by
//! hand from the GL specification (pixel-centre sampling, the viewport transform, the
//! blit's coordinate mapping and bilinear filter, GL's unorm8 conversion); each assertion
//! says its tolerance.

mod common;

use common::program;
use tessera_engine::texture::object::TexTarget;
use tessera_engine::{gl, ColorFormat, Context, ContextOptions, GlError, Pixels};

/// GL's colour conversion to 8 bits: round(clamp(c) * 255).
fn unorm8(v: f64) -> u8 {
    (v.clamp(0.0, 1.0) * 255.0).round() as u8
}

/// A 24-bit depth value as it reads back: round(z * (2^24 - 1)) / (2^24 - 1).
fn d24(z: f64) -> f32 {
    let max = f64::from((1u32 << 24) - 1);
    ((z * max).round() / max) as f32
}

fn rgba8(ctx: &mut Context, x: i32, y: i32, w: i32, h: i32) -> Vec<[u8; 4]> {
    ctx.read_pixels(x, y, w, h, gl::RGBA, gl::UNSIGNED_BYTE)
        .chunks_exact(4)
        .map(|c| [c[0], c[1], c[2], c[3]])
        .collect()
}

fn depth_at(ctx: &mut Context, x: i32, y: i32) -> f32 {
    let b = ctx.read_pixels(x, y, 1, 1, gl::DEPTH_COMPONENT, gl::FLOAT);
    f32::from_ne_bytes([b[0], b[1], b[2], b[3]])
}

fn stencil_at(ctx: &mut Context, x: i32, y: i32) -> u8 {
    ctx.read_pixels(x, y, 1, 1, gl::STENCIL_INDEX, gl::UNSIGNED_BYTE)[0]
}

fn no_error(ctx: &mut Context) {
    assert_eq!(ctx.get_error(), None);
}

fn renderbuffer(ctx: &mut Context, samples: i32, format: u32, w: i32, h: i32) -> u32 {
    let rb = ctx.gen_renderbuffers(1)[0];
    ctx.bind_renderbuffer(gl::RENDERBUFFER, rb);
    ctx.renderbuffer_storage_multisample(gl::RENDERBUFFER, samples, format, w, h);
    rb
}

/// A framebuffer object with these renderbuffers attached, left bound.
fn framebuffer(ctx: &mut Context, attachments: &[(u32, u32)]) -> u32 {
    let fb = ctx.gen_framebuffers(1)[0];
    ctx.bind_framebuffer(gl::FRAMEBUFFER, fb);
    for &(point, rb) in attachments {
        ctx.framebuffer_renderbuffer(gl::FRAMEBUFFER, point, gl::RENDERBUFFER, rb);
    }
    fb
}

fn quad(ctx: &mut Context, x0: f32, y0: f32, x1: f32, y1: f32, z: f32) {
    ctx.begin(gl::QUADS);
    for (x, y, s, t) in [
        (x0, y0, 0.0, 0.0),
        (x1, y0, 1.0, 0.0),
        (x1, y1, 1.0, 1.0),
        (x0, y1, 0.0, 1.0),
    ] {
        ctx.tex_coord_2f(s, t);
        ctx.vertex_3f(x, y, z);
    }
    ctx.end();
}

fn texture_2d(ctx: &mut Context, internal: u32, format: u32, w: i32, h: i32) -> u32 {
    let t = ctx.gen_textures(1)[0];
    ctx.bind_texture(gl::TEXTURE_2D, t);
    let ty = if format == gl::DEPTH_COMPONENT {
        gl::FLOAT
    } else {
        gl::UNSIGNED_BYTE
    };
    ctx.tex_image_2d(
        gl::TEXTURE_2D,
        0,
        internal as i32,
        w,
        h,
        0,
        format,
        ty,
        Pixels::None,
    );
    ctx.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_MIN_FILTER, gl::NEAREST as i32);
    ctx.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_MAG_FILTER, gl::NEAREST as i32);
    t
}

#[test]
fn render_to_texture_then_sample_it() {
    let mut ctx = Context::with_framebuffer(32, 32, true);
    let tex = texture_2d(&mut ctx, gl::RGBA8, gl::RGBA, 16, 16);
    let fb = ctx.gen_framebuffers(1)[0];
    ctx.bind_framebuffer(gl::FRAMEBUFFER, fb);
    ctx.framebuffer_texture_2d(
        gl::FRAMEBUFFER,
        gl::COLOR_ATTACHMENT0,
        gl::TEXTURE_2D,
        tex,
        0,
    );
    assert_eq!(
        ctx.check_framebuffer_status(gl::FRAMEBUFFER),
        gl::FRAMEBUFFER_COMPLETE
    );
    ctx.viewport(0, 0, 16, 16);
    ctx.clear_color(0.25, 0.5, 0.75, 1.0);
    ctx.clear(gl::COLOR_BUFFER_BIT);
    // A flat red quad over the left half (window x 0..8).
    ctx.color_3f(1.0, 0.0, 0.0);
    quad(&mut ctx, -1.0, -1.0, 0.0, 1.0, 0.0);
    no_error(&mut ctx);
    let clear = [unorm8(0.25), unorm8(0.5), unorm8(0.75), 255];
    assert_eq!(clear, [64, 128, 191, 255]);
    // glReadPixels reads the framebuffer object: exact bytes.
    let inside = rgba8(&mut ctx, 0, 0, 16, 16);
    for (i, p) in inside.iter().enumerate() {
        let want = if i % 16 < 8 { [255, 0, 0, 255] } else { clear };
        assert_eq!(*p, want, "texture texel {i}");
    }
    // The surface is untouched.
    ctx.bind_framebuffer(gl::FRAMEBUFFER, 0);
    assert_eq!(rgba8(&mut ctx, 0, 0, 1, 1)[0], [0, 0, 0, 0]);

    // Sample the texture over the whole 32x32 surface: window x samples texel x / 2.
    ctx.viewport(0, 0, 32, 32);
    ctx.clear_color(0.0, 0.0, 0.0, 1.0);
    ctx.clear(gl::COLOR_BUFFER_BIT);
    ctx.enable(gl::TEXTURE_2D);
    ctx.color_3f(1.0, 1.0, 1.0);
    quad(&mut ctx, -1.0, -1.0, 1.0, 1.0, 0.0);
    no_error(&mut ctx);
    let out = rgba8(&mut ctx, 0, 0, 32, 32);
    for (i, p) in out.iter().enumerate() {
        let want = if i % 32 < 16 { [255, 0, 0, 255] } else { clear };
        // Exact: MODULATE by white multiplies by 1.
        assert_eq!(*p, want, "surface pixel {i}");
    }

    // Rendering again into the texture after it was sampled: the next sampling sees it.
    ctx.bind_framebuffer(gl::FRAMEBUFFER, fb);
    ctx.viewport(0, 0, 16, 16);
    ctx.disable(gl::TEXTURE_2D);
    ctx.color_3f(0.0, 1.0, 0.0);
    quad(&mut ctx, 0.0, -1.0, 1.0, 1.0, 0.0);
    ctx.bind_framebuffer(gl::FRAMEBUFFER, 0);
    ctx.viewport(0, 0, 32, 32);
    ctx.enable(gl::TEXTURE_2D);
    ctx.color_3f(1.0, 1.0, 1.0);
    quad(&mut ctx, -1.0, -1.0, 1.0, 1.0, 0.0);
    assert_eq!(rgba8(&mut ctx, 31, 31, 1, 1)[0], [0, 255, 0, 255]);
    assert_eq!(rgba8(&mut ctx, 0, 31, 1, 1)[0], [255, 0, 0, 255]);
    no_error(&mut ctx);
}

#[test]
fn depth_texture_written_by_a_draw_reads_back_and_samples_its_depth() {
    let opts = ContextOptions {
        color: ColorFormat::Rgba32f,
        ..ContextOptions::new(16, 16)
    };
    let mut ctx = Context::with_options(opts).unwrap();
    let tex = texture_2d(&mut ctx, gl::DEPTH_COMPONENT24, gl::DEPTH_COMPONENT, 16, 16);
    let fb = ctx.gen_framebuffers(1)[0];
    ctx.bind_framebuffer(gl::FRAMEBUFFER, fb);
    ctx.framebuffer_texture_2d(
        gl::FRAMEBUFFER,
        gl::DEPTH_ATTACHMENT,
        gl::TEXTURE_2D,
        tex,
        0,
    );
    // Draw buffer 0 names the empty colour attachment 0 until it is set to GL_NONE.
    assert_eq!(
        ctx.check_framebuffer_status(gl::FRAMEBUFFER),
        gl::FRAMEBUFFER_INCOMPLETE_DRAW_BUFFER
    );
    ctx.draw_buffer(gl::NONE);
    assert_eq!(
        ctx.check_framebuffer_status(gl::FRAMEBUFFER),
        gl::FRAMEBUFFER_INCOMPLETE_READ_BUFFER
    );
    ctx.read_buffer(gl::NONE);
    assert_eq!(
        ctx.check_framebuffer_status(gl::FRAMEBUFFER),
        gl::FRAMEBUFFER_COMPLETE
    );
    ctx.clear_depth(1.0);
    ctx.clear(gl::DEPTH_BUFFER_BIT);
    ctx.enable(gl::DEPTH_TEST);
    // NDC z 0.5 -> window 0.75 (left half); z -0.5 -> 0.25 (right half).
    quad(&mut ctx, -1.0, -1.0, 0.0, 1.0, 0.5);
    quad(&mut ctx, 0.0, -1.0, 1.0, 1.0, -0.5);
    no_error(&mut ctx);
    // Exact: the 24-bit value divided by 2^24 - 1.
    assert_eq!(depth_at(&mut ctx, 3, 8), d24(0.75));
    assert_eq!(depth_at(&mut ctx, 12, 8), d24(0.25));
    // Colour reads with GL_NONE as the read buffer are an error.
    assert!(ctx.read_pixels(0, 0, 1, 1, gl::RGBA, gl::FLOAT).is_empty());
    assert_eq!(ctx.get_error(), Some(GlError::InvalidOperation));

    // Sample it (GL_LUMINANCE depth mode) into the float surface.
    ctx.bind_framebuffer(gl::FRAMEBUFFER, 0);
    ctx.disable(gl::DEPTH_TEST);
    let p = program(
        &mut ctx,
        Some("varying vec2 uv; void main() { uv = gl_MultiTexCoord0.xy; gl_Position = gl_Vertex; }"),
        Some("uniform sampler2D d; varying vec2 uv; void main() { gl_FragColor = texture2D(d, uv); }"),
    );
    ctx.use_program(p);
    quad(&mut ctx, -1.0, -1.0, 1.0, 1.0, 0.0);
    no_error(&mut ctx);
    let px = |ctx: &mut Context, x: i32| -> Vec<f32> {
        ctx.read_pixels(x, 8, 1, 1, gl::RGBA, gl::FLOAT)
            .chunks_exact(4)
            .map(|b| f32::from_ne_bytes([b[0], b[1], b[2], b[3]]))
            .collect()
    };
    // Exact: the texel is the stored f32 depth, and the float surface stores it unchanged.
    assert_eq!(px(&mut ctx, 3), vec![d24(0.75), d24(0.75), d24(0.75), 1.0]);
    assert_eq!(px(&mut ctx, 12), vec![d24(0.25), d24(0.25), d24(0.25), 1.0]);
}

/// Fills the bound 8x8 framebuffer with a pattern of distinct bytes, by scissored clears.
fn pattern(x: usize, y: usize) -> [u8; 4] {
    [(x * 30) as u8, (y * 30) as u8, ((x + y) * 10) as u8, 255]
}

fn fill_pattern(ctx: &mut Context) {
    ctx.enable(gl::SCISSOR_TEST);
    for y in 0..8 {
        for x in 0..8 {
            let p = pattern(x, y).map(|c| f32::from(c) / 255.0);
            ctx.scissor(x as i32, y as i32, 1, 1);
            ctx.clear_color(p[0], p[1], p[2], p[3]);
            ctx.clear(gl::COLOR_BUFFER_BIT);
        }
    }
    ctx.disable(gl::SCISSOR_TEST);
}

/// A source framebuffer (8x8 pattern) and a cleared 16x16 destination, both RGBA8.
fn blit_pair(ctx: &mut Context) -> (u32, u32) {
    let src_rb = renderbuffer(ctx, 0, gl::RGBA8, 8, 8);
    let src = framebuffer(ctx, &[(gl::COLOR_ATTACHMENT0, src_rb)]);
    fill_pattern(ctx);
    let dst_rb = renderbuffer(ctx, 0, gl::RGBA8, 16, 16);
    let dst = framebuffer(ctx, &[(gl::COLOR_ATTACHMENT0, dst_rb)]);
    ctx.clear_color(0.0, 0.0, 0.0, 0.0);
    ctx.clear(gl::COLOR_BUFFER_BIT);
    ctx.bind_framebuffer(gl::READ_FRAMEBUFFER, src);
    ctx.bind_framebuffer(gl::DRAW_FRAMEBUFFER, dst);
    (src, dst)
}

fn read_dst(ctx: &mut Context, dst: u32) -> Vec<[u8; 4]> {
    let read = ctx.get_integerv(gl::READ_FRAMEBUFFER_BINDING)[0] as u32;
    ctx.bind_framebuffer(gl::READ_FRAMEBUFFER, dst);
    let v = rgba8(ctx, 0, 0, 16, 16);
    ctx.bind_framebuffer(gl::READ_FRAMEBUFFER, read);
    v
}

#[test]
fn blits_copy_flip_and_scale_pixel_by_pixel() {
    let mut ctx = Context::with_framebuffer(16, 16, true);
    let (_, dst) = blit_pair(&mut ctx);
    // 1:1 to an offset: exact copies.
    ctx.blit_framebuffer(0, 0, 8, 8, 4, 4, 12, 12, gl::COLOR_BUFFER_BIT, gl::NEAREST);
    no_error(&mut ctx);
    let out = read_dst(&mut ctx, dst);
    for y in 0..16 {
        for x in 0..16 {
            let inside = (4..12).contains(&x) && (4..12).contains(&y);
            let want = if inside {
                pattern(x - 4, y - 4)
            } else {
                [0; 4]
            };
            assert_eq!(out[y * 16 + x], want, "1:1 ({x}, {y})");
        }
    }
    // Both axes mirrored: destination (x, y) takes source (7 - x, 7 - y).
    ctx.blit_framebuffer(0, 0, 8, 8, 8, 8, 0, 0, gl::COLOR_BUFFER_BIT, gl::NEAREST);
    let out = read_dst(&mut ctx, dst);
    for y in 0..8 {
        for x in 0..8 {
            assert_eq!(out[y * 16 + x], pattern(7 - x, 7 - y), "flipped ({x}, {y})");
        }
    }
    // 2x NEAREST: the pixel centre x + 0.5 maps to (x + 0.5) / 2, in source pixel x / 2.
    ctx.blit_framebuffer(0, 0, 8, 8, 0, 0, 16, 16, gl::COLOR_BUFFER_BIT, gl::NEAREST);
    let out = read_dst(&mut ctx, dst);
    for y in 0..16 {
        for x in 0..16 {
            assert_eq!(out[y * 16 + x], pattern(x / 2, y / 2), "2x ({x}, {y})");
        }
    }
    // 2x LINEAR: source position s = (x + 0.5) / 2, filtered as GL 2.1 equation 3.26
    // (u = s - 0.5, weights from its fraction) with the indices clamped to the image.
    ctx.blit_framebuffer(0, 0, 8, 8, 0, 0, 16, 16, gl::COLOR_BUFFER_BIT, gl::LINEAR);
    let out = read_dst(&mut ctx, dst);
    let tap = |d: usize| {
        let u = (d as f64 + 0.5) / 2.0 - 0.5;
        let i = u.floor();
        let c = |k: f64| k.clamp(0.0, 7.0) as usize;
        (c(i), c(i + 1.0), u - i)
    };
    let mut worst = 0i32;
    for y in 0..16 {
        for x in 0..16 {
            let (x0, x1, a) = tap(x);
            let (y0, y1, b) = tap(y);
            for c in 0..4 {
                let p = |x, y| f64::from(pattern(x, y)[c]);
                let top = p(x0, y0) * (1.0 - a) + p(x1, y0) * a;
                let bottom = p(x0, y1) * (1.0 - a) + p(x1, y1) * a;
                let want = unorm8((top * (1.0 - b) + bottom * b) / 255.0);
                let d = (i32::from(out[y * 16 + x][c]) - i32::from(want)).abs();
                worst = worst.max(d);
                // One step: the weights 1/4 and 3/4 put results exactly on a half step,
                // where the f32 arithmetic of the blit may round either way.
                assert!(
                    d <= 1,
                    "linear ({x}, {y})[{c}]: {:?} vs {want}",
                    out[y * 16 + x]
                );
            }
        }
    }
    eprintln!("2x LINEAR blit: largest difference {worst} / 255");
    // A scissor limits the destination.
    ctx.clear(gl::COLOR_BUFFER_BIT);
    ctx.enable(gl::SCISSOR_TEST);
    ctx.scissor(0, 0, 2, 16);
    ctx.blit_framebuffer(0, 0, 8, 8, 0, 0, 8, 8, gl::COLOR_BUFFER_BIT, gl::NEAREST);
    ctx.disable(gl::SCISSOR_TEST);
    let out = read_dst(&mut ctx, dst);
    assert_eq!(out[16 + 1], pattern(1, 1));
    assert_eq!(out[16 + 2], [0; 4]);
    no_error(&mut ctx);
}

#[test]
fn blit_to_and_from_the_surface() {
    let mut ctx = Context::with_framebuffer(16, 16, true);
    let src_rb = renderbuffer(&mut ctx, 0, gl::RGBA8, 8, 8);
    framebuffer(&mut ctx, &[(gl::COLOR_ATTACHMENT0, src_rb)]);
    fill_pattern(&mut ctx);
    ctx.bind_framebuffer(gl::DRAW_FRAMEBUFFER, 0);
    ctx.blit_framebuffer(0, 0, 8, 8, 0, 8, 8, 16, gl::COLOR_BUFFER_BIT, gl::NEAREST);
    no_error(&mut ctx);
    let surface = ctx.read_pixels_rgba8(0, 8, 8, 8);
    assert_eq!(&surface[..4], &pattern(0, 0));
    assert_eq!(&surface[(7 * 8 + 5) * 4..][..4], &pattern(5, 7));
    // And back from the surface into the renderbuffer, shifted by one pixel.
    ctx.bind_framebuffer(gl::READ_FRAMEBUFFER, 0);
    let rb_fb = ctx.gen_framebuffers(1)[0];
    ctx.bind_framebuffer(gl::DRAW_FRAMEBUFFER, rb_fb);
    ctx.framebuffer_renderbuffer(
        gl::DRAW_FRAMEBUFFER,
        gl::COLOR_ATTACHMENT0,
        gl::RENDERBUFFER,
        src_rb,
    );
    ctx.blit_framebuffer(0, 8, 8, 16, 1, 0, 9, 8, gl::COLOR_BUFFER_BIT, gl::NEAREST);
    ctx.bind_framebuffer(gl::READ_FRAMEBUFFER, rb_fb);
    assert_eq!(rgba8(&mut ctx, 3, 2, 1, 1)[0], pattern(2, 2));
    no_error(&mut ctx);
}

#[test]
fn depth_and_stencil_blits_copy_values_and_check_formats() {
    let mut ctx = Context::with_framebuffer(8, 8, true);
    let ds = renderbuffer(&mut ctx, 0, gl::DEPTH24_STENCIL8, 8, 8);
    let src = framebuffer(&mut ctx, &[(gl::DEPTH_STENCIL_ATTACHMENT, ds)]);
    ctx.draw_buffer(gl::NONE);
    ctx.read_buffer(gl::NONE);
    assert_eq!(
        ctx.check_framebuffer_status(gl::FRAMEBUFFER),
        gl::FRAMEBUFFER_COMPLETE
    );
    ctx.clear_depth(1.0);
    ctx.clear_stencil(0);
    ctx.clear(gl::DEPTH_BUFFER_BIT | gl::STENCIL_BUFFER_BIT);
    ctx.enable(gl::SCISSOR_TEST);
    ctx.scissor(0, 0, 4, 8);
    ctx.clear_depth(0.25);
    ctx.clear_stencil(5);
    ctx.clear(gl::DEPTH_BUFFER_BIT | gl::STENCIL_BUFFER_BIT);
    ctx.disable(gl::SCISSOR_TEST);

    let ds2 = renderbuffer(&mut ctx, 0, gl::DEPTH24_STENCIL8, 8, 8);
    let dst = framebuffer(&mut ctx, &[(gl::DEPTH_STENCIL_ATTACHMENT, ds2)]);
    ctx.draw_buffer(gl::NONE);
    ctx.read_buffer(gl::NONE);
    ctx.clear_depth(0.5);
    ctx.clear_stencil(9);
    ctx.clear(gl::DEPTH_BUFFER_BIT | gl::STENCIL_BUFFER_BIT);
    ctx.bind_framebuffer(gl::READ_FRAMEBUFFER, src);
    // Mirrored in x: destination x takes source 7 - x, which is in the cleared quarter
    // (x < 4) for destination x >= 4.
    let mask = gl::DEPTH_BUFFER_BIT | gl::STENCIL_BUFFER_BIT;
    ctx.blit_framebuffer(0, 0, 8, 8, 8, 0, 0, 8, mask, gl::NEAREST);
    no_error(&mut ctx);
    ctx.bind_framebuffer(gl::READ_FRAMEBUFFER, dst);
    for x in 0..8 {
        let (z, s) = if x >= 4 { (0.25, 5) } else { (1.0, 0) };
        // Exact: the 24-bit values are copied.
        assert_eq!(depth_at(&mut ctx, x, 3), d24(z), "depth at x = {x}");
        assert_eq!(stencil_at(&mut ctx, x, 3), s, "stencil at x = {x}");
    }
    // LINEAR with depth or stencil.
    ctx.bind_framebuffer(gl::READ_FRAMEBUFFER, src);
    ctx.blit_framebuffer(0, 0, 8, 8, 0, 0, 8, 8, gl::DEPTH_BUFFER_BIT, gl::LINEAR);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidOperation));
    // Depth formats that differ (24-bit fixed point and f32).
    let f32_depth = renderbuffer(&mut ctx, 0, gl::DEPTH_COMPONENT32F, 8, 8);
    framebuffer(&mut ctx, &[(gl::DEPTH_ATTACHMENT, f32_depth)]);
    ctx.draw_buffer(gl::NONE);
    ctx.read_buffer(gl::NONE);
    ctx.bind_framebuffer(gl::READ_FRAMEBUFFER, src);
    ctx.blit_framebuffer(0, 0, 8, 8, 0, 0, 8, 8, gl::DEPTH_BUFFER_BIT, gl::NEAREST);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidOperation));
    // Bad mask and filter.
    ctx.blit_framebuffer(0, 0, 8, 8, 0, 0, 8, 8, 0x8000, gl::NEAREST);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidValue));
    ctx.blit_framebuffer(
        0,
        0,
        8,
        8,
        0,
        0,
        8,
        8,
        gl::COLOR_BUFFER_BIT,
        gl::LINEAR_MIPMAP_LINEAR,
    );
    assert_eq!(ctx.get_error(), Some(GlError::InvalidEnum));
}

#[test]
fn completeness_rules() {
    let mut ctx = Context::with_framebuffer(8, 8, true);
    assert_eq!(
        ctx.check_framebuffer_status(gl::FRAMEBUFFER),
        gl::FRAMEBUFFER_COMPLETE
    );
    assert_eq!(
        Context::new().check_framebuffer_status(gl::FRAMEBUFFER),
        gl::FRAMEBUFFER_UNDEFINED
    );
    assert_eq!(ctx.check_framebuffer_status(gl::TEXTURE_2D), 0);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidEnum));

    let fb = framebuffer(&mut ctx, &[]);
    let status = |ctx: &mut Context| ctx.check_framebuffer_status(gl::DRAW_FRAMEBUFFER);
    assert_eq!(
        status(&mut ctx),
        gl::FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT
    );
    // A renderbuffer without storage.
    let empty = ctx.gen_renderbuffers(1)[0];
    ctx.bind_renderbuffer(gl::RENDERBUFFER, empty);
    ctx.framebuffer_renderbuffer(
        gl::FRAMEBUFFER,
        gl::COLOR_ATTACHMENT0,
        gl::RENDERBUFFER,
        empty,
    );
    assert_eq!(status(&mut ctx), gl::FRAMEBUFFER_INCOMPLETE_ATTACHMENT);
    ctx.renderbuffer_storage(gl::RENDERBUFFER, gl::RGBA8, 8, 8);
    assert_eq!(status(&mut ctx), gl::FRAMEBUFFER_COMPLETE);
    // A colour format at the depth attachment, a depth format at a colour attachment.
    let color = renderbuffer(&mut ctx, 0, gl::RGB8, 4, 4);
    ctx.framebuffer_renderbuffer(
        gl::FRAMEBUFFER,
        gl::DEPTH_ATTACHMENT,
        gl::RENDERBUFFER,
        color,
    );
    assert_eq!(status(&mut ctx), gl::FRAMEBUFFER_INCOMPLETE_ATTACHMENT);
    let depth = renderbuffer(&mut ctx, 0, gl::DEPTH_COMPONENT24, 4, 4);
    ctx.framebuffer_renderbuffer(
        gl::FRAMEBUFFER,
        gl::DEPTH_ATTACHMENT,
        gl::RENDERBUFFER,
        depth,
    );
    // Images of different sizes are allowed (ARB_framebuffer_object).
    assert_eq!(status(&mut ctx), gl::FRAMEBUFFER_COMPLETE);
    ctx.framebuffer_renderbuffer(
        gl::FRAMEBUFFER,
        gl::COLOR_ATTACHMENT1,
        gl::RENDERBUFFER,
        depth,
    );
    assert_eq!(status(&mut ctx), gl::FRAMEBUFFER_INCOMPLETE_ATTACHMENT);
    ctx.framebuffer_renderbuffer(gl::FRAMEBUFFER, gl::COLOR_ATTACHMENT1, gl::RENDERBUFFER, 0);
    // A stencil attachment needs stencil.
    ctx.framebuffer_renderbuffer(
        gl::FRAMEBUFFER,
        gl::STENCIL_ATTACHMENT,
        gl::RENDERBUFFER,
        depth,
    );
    assert_eq!(status(&mut ctx), gl::FRAMEBUFFER_INCOMPLETE_ATTACHMENT);
    let stencil = renderbuffer(&mut ctx, 0, gl::STENCIL_INDEX8, 4, 4);
    ctx.framebuffer_renderbuffer(
        gl::FRAMEBUFFER,
        gl::STENCIL_ATTACHMENT,
        gl::RENDERBUFFER,
        stencil,
    );
    assert_eq!(status(&mut ctx), gl::FRAMEBUFFER_COMPLETE);
    // A texture level without an image, and a 3D slice beyond the depth.
    let tex = ctx.gen_textures(1)[0];
    ctx.bind_texture(gl::TEXTURE_2D, tex);
    ctx.framebuffer_texture_2d(
        gl::FRAMEBUFFER,
        gl::COLOR_ATTACHMENT2,
        gl::TEXTURE_2D,
        tex,
        0,
    );
    assert_eq!(status(&mut ctx), gl::FRAMEBUFFER_INCOMPLETE_ATTACHMENT);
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
    assert_eq!(status(&mut ctx), gl::FRAMEBUFFER_COMPLETE);
    ctx.framebuffer_texture_2d(
        gl::FRAMEBUFFER,
        gl::COLOR_ATTACHMENT2,
        gl::TEXTURE_2D,
        tex,
        1,
    );
    assert_eq!(status(&mut ctx), gl::FRAMEBUFFER_INCOMPLETE_ATTACHMENT);
    ctx.framebuffer_texture_2d(gl::FRAMEBUFFER, gl::COLOR_ATTACHMENT2, gl::TEXTURE_2D, 0, 0);
    let t3 = ctx.gen_textures(1)[0];
    ctx.bind_texture(gl::TEXTURE_3D, t3);
    ctx.tex_image_3d(
        gl::TEXTURE_3D,
        0,
        gl::RGBA8 as i32,
        4,
        4,
        2,
        0,
        gl::RGBA,
        gl::UNSIGNED_BYTE,
        Pixels::None,
    );
    ctx.framebuffer_texture_layer(gl::FRAMEBUFFER, gl::COLOR_ATTACHMENT3, t3, 0, 2);
    assert_eq!(status(&mut ctx), gl::FRAMEBUFFER_INCOMPLETE_ATTACHMENT);
    ctx.framebuffer_texture_layer(gl::FRAMEBUFFER, gl::COLOR_ATTACHMENT3, t3, 0, 1);
    assert_eq!(status(&mut ctx), gl::FRAMEBUFFER_COMPLETE);
    // Draw and read buffers naming empty attachments.
    ctx.draw_buffers(&[gl::COLOR_ATTACHMENT0, gl::COLOR_ATTACHMENT0 + 5]);
    assert_eq!(status(&mut ctx), gl::FRAMEBUFFER_INCOMPLETE_DRAW_BUFFER);
    ctx.draw_buffers(&[gl::COLOR_ATTACHMENT0]);
    ctx.read_buffer(gl::COLOR_ATTACHMENT0 + 6);
    assert_eq!(status(&mut ctx), gl::FRAMEBUFFER_INCOMPLETE_READ_BUFFER);
    no_error(&mut ctx);
    // Draws, clears and reads of an incomplete framebuffer.
    ctx.clear(gl::COLOR_BUFFER_BIT);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidFramebufferOperation));
    quad(&mut ctx, -1.0, -1.0, 1.0, 1.0, 0.0);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidFramebufferOperation));
    assert!(ctx
        .read_pixels(0, 0, 1, 1, gl::RGBA, gl::UNSIGNED_BYTE)
        .is_empty());
    assert_eq!(ctx.get_error(), Some(GlError::InvalidFramebufferOperation));
    ctx.bind_framebuffer(gl::READ_FRAMEBUFFER, 0);
    ctx.blit_framebuffer(0, 0, 1, 1, 0, 0, 1, 1, gl::COLOR_BUFFER_BIT, gl::NEAREST);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidFramebufferOperation));
    // Deleting the texture detaches it.
    ctx.delete_textures(&[t3]);
    assert_eq!(
        ctx.get_framebuffer_attachment_parameter_iv(
            gl::FRAMEBUFFER,
            gl::COLOR_ATTACHMENT3,
            gl::FRAMEBUFFER_ATTACHMENT_OBJECT_TYPE
        ),
        Some(gl::NONE as i32)
    );
    ctx.delete_framebuffers(&[fb]);
    assert!(!ctx.is_framebuffer(fb));
    assert_eq!(ctx.get_integerv(gl::FRAMEBUFFER_BINDING), vec![0]);
    no_error(&mut ctx);
}

#[test]
fn multiple_render_targets_take_gl_frag_data_by_draw_buffer() {
    let mut ctx = Context::with_framebuffer(8, 8, true);
    assert!(ctx.get_integerv(gl::MAX_DRAW_BUFFERS)[0] >= 4);
    assert!(ctx.get_integerv(gl::MAX_COLOR_ATTACHMENTS)[0] >= 4);
    let rbs: Vec<u32> = (0..4)
        .map(|_| renderbuffer(&mut ctx, 0, gl::RGBA8, 8, 8))
        .collect();
    let atts: Vec<(u32, u32)> = (0..4)
        .map(|i| (gl::COLOR_ATTACHMENT0 + i, rbs[i as usize]))
        .collect();
    framebuffer(&mut ctx, &atts);
    let all = [
        gl::COLOR_ATTACHMENT0,
        gl::COLOR_ATTACHMENT1,
        gl::COLOR_ATTACHMENT2,
        gl::COLOR_ATTACHMENT3,
    ];
    ctx.draw_buffers(&all);
    assert_eq!(
        ctx.check_framebuffer_status(gl::FRAMEBUFFER),
        gl::FRAMEBUFFER_COMPLETE
    );
    // glClear clears every draw buffer.
    ctx.clear_color(0.2, 0.2, 0.2, 0.2);
    ctx.clear(gl::COLOR_BUFFER_BIT);
    let p = program(
        &mut ctx,
        Some("void main() { gl_Position = gl_Vertex; }"),
        Some(
            "void main() {
                gl_FragData[0] = vec4(1.0, 0.0, 0.0, 1.0);
                gl_FragData[1] = vec4(0.0, 1.0, 0.0, 1.0);
                gl_FragData[2] = vec4(0.0, 0.0, 1.0, 1.0);
                gl_FragData[3] = vec4(1.0, 1.0, 0.0, 0.5);
            }",
        ),
    );
    ctx.use_program(p);
    quad(&mut ctx, -1.0, -1.0, 0.0, 1.0, 0.0);
    no_error(&mut ctx);
    let read = |ctx: &mut Context, buffer: u32, x: i32| {
        ctx.read_buffer(buffer);
        rgba8(ctx, x, 4, 1, 1)[0]
    };
    // 0.5 * 255 = 127.5 rounds to 128; 0.2 * 255 = 51.
    let want = [
        [255, 0, 0, 255],
        [0, 255, 0, 255],
        [0, 0, 255, 255],
        [255, 255, 0, 128],
    ];
    for (i, &b) in all.iter().enumerate() {
        assert_eq!(read(&mut ctx, b, 1), want[i], "attachment {i}");
        assert_eq!(
            read(&mut ctx, b, 6),
            [51; 4],
            "attachment {i} outside the quad"
        );
    }
    // Permuted: gl_FragData[0] to attachment 2, [2] to attachment 0; 1 and 3 keep theirs.
    ctx.draw_buffers(&[gl::COLOR_ATTACHMENT2, gl::NONE, gl::COLOR_ATTACHMENT0]);
    assert_eq!(
        ctx.get_integerv(gl::DRAW_BUFFER0 + 2),
        vec![gl::COLOR_ATTACHMENT0 as i32]
    );
    assert_eq!(
        ctx.get_integerv(gl::DRAW_BUFFER0 + 1),
        vec![gl::NONE as i32]
    );
    ctx.clear(gl::COLOR_BUFFER_BIT);
    quad(&mut ctx, -1.0, -1.0, 0.0, 1.0, 0.0);
    no_error(&mut ctx);
    assert_eq!(read(&mut ctx, gl::COLOR_ATTACHMENT0, 1), [0, 0, 255, 255]);
    assert_eq!(read(&mut ctx, gl::COLOR_ATTACHMENT1, 1), want[1]);
    assert_eq!(read(&mut ctx, gl::COLOR_ATTACHMENT2, 1), [255, 0, 0, 255]);
    assert_eq!(read(&mut ctx, gl::COLOR_ATTACHMENT3, 1), want[3]);
    // The clear went to the two draw buffers only.
    assert_eq!(read(&mut ctx, gl::COLOR_ATTACHMENT0, 6), [51; 4]);
    assert_eq!(read(&mut ctx, gl::COLOR_ATTACHMENT3, 6), [51; 4]);
    no_error(&mut ctx);
}

#[test]
fn rgb_renderbuffers_keep_alpha_one() {
    let mut ctx = Context::with_framebuffer(4, 4, false);
    let rb = renderbuffer(&mut ctx, 0, gl::RGB8, 4, 4);
    framebuffer(&mut ctx, &[(gl::COLOR_ATTACHMENT0, rb)]);
    assert_eq!(
        ctx.get_renderbuffer_parameter_iv(gl::RENDERBUFFER, gl::RENDERBUFFER_ALPHA_SIZE),
        Some(0)
    );
    ctx.clear_color(0.0, 1.0, 0.0, 0.0);
    ctx.clear(gl::COLOR_BUFFER_BIT);
    assert_eq!(rgba8(&mut ctx, 1, 1, 1, 1)[0], [0, 255, 0, 255]);
    ctx.color_4f(1.0, 0.0, 0.0, 0.25);
    quad(&mut ctx, -1.0, -1.0, 1.0, 1.0, 0.0);
    assert_eq!(rgba8(&mut ctx, 1, 1, 1, 1)[0], [255, 0, 0, 255]);
    no_error(&mut ctx);
}

#[test]
fn mipmaps_generated_from_a_rendered_level() {
    let mut ctx = Context::with_framebuffer(4, 4, false);
    let tex = texture_2d(&mut ctx, gl::RGBA8, gl::RGBA, 4, 4);
    let fb = ctx.gen_framebuffers(1)[0];
    ctx.bind_framebuffer(gl::FRAMEBUFFER, fb);
    ctx.framebuffer_texture_2d(
        gl::FRAMEBUFFER,
        gl::COLOR_ATTACHMENT0,
        gl::TEXTURE_2D,
        tex,
        0,
    );
    // Left half white, right half black: the 2x2 level averages to a column each, the
    // 1x1 level to 127.5, which the 8-bit box filter rounds to 128.
    ctx.clear_color(0.0, 0.0, 0.0, 1.0);
    ctx.clear(gl::COLOR_BUFFER_BIT);
    ctx.viewport(0, 0, 4, 4);
    ctx.color_3f(1.0, 1.0, 1.0);
    quad(&mut ctx, -1.0, -1.0, 0.0, 1.0, 0.0);
    ctx.generate_mipmap(gl::TEXTURE_2D);
    no_error(&mut ctx);
    let t = ctx.bound_texture(0, TexTarget::D2);
    let l1 = t.image(0, 1).unwrap();
    assert_eq!((l1.width, l1.height), (2, 2));
    assert_eq!(l1.texel(0, 0, 0), [1.0, 1.0, 1.0, 1.0]);
    assert_eq!(l1.texel(1, 1, 0), [0.0, 0.0, 0.0, 1.0]);
    let l2 = t.image(0, 2).unwrap();
    assert_eq!(
        l2.texel(0, 0, 0),
        [128.0 / 255.0, 128.0 / 255.0, 128.0 / 255.0, 1.0]
    );
}

#[test]
fn cube_faces_and_3d_slices_are_render_targets() {
    let mut ctx = Context::with_framebuffer(4, 4, false);
    let cube = ctx.gen_textures(1)[0];
    ctx.bind_texture(gl::TEXTURE_CUBE_MAP, cube);
    for f in 0..6 {
        let face = gl::TEXTURE_CUBE_MAP_POSITIVE_X + f;
        ctx.tex_image_2d(
            face,
            0,
            gl::RGBA8 as i32,
            4,
            4,
            0,
            gl::RGBA,
            gl::UNSIGNED_BYTE,
            Pixels::None,
        );
    }
    let t3 = ctx.gen_textures(1)[0];
    ctx.bind_texture(gl::TEXTURE_3D, t3);
    ctx.tex_image_3d(
        gl::TEXTURE_3D,
        0,
        gl::RGBA16F as i32,
        4,
        4,
        4,
        0,
        gl::RGBA,
        gl::FLOAT,
        Pixels::None,
    );
    let fb = ctx.gen_framebuffers(1)[0];
    ctx.bind_framebuffer(gl::FRAMEBUFFER, fb);
    let pos_z = gl::TEXTURE_CUBE_MAP_POSITIVE_X + 4;
    ctx.framebuffer_texture_2d(gl::FRAMEBUFFER, gl::COLOR_ATTACHMENT0, pos_z, cube, 0);
    ctx.framebuffer_texture_3d(
        gl::FRAMEBUFFER,
        gl::COLOR_ATTACHMENT1,
        gl::TEXTURE_3D,
        t3,
        0,
        2,
    );
    ctx.draw_buffers(&[gl::COLOR_ATTACHMENT0, gl::COLOR_ATTACHMENT1]);
    assert_eq!(
        ctx.check_framebuffer_status(gl::FRAMEBUFFER),
        gl::FRAMEBUFFER_COMPLETE
    );
    let q = |ctx: &mut Context, p| {
        ctx.get_framebuffer_attachment_parameter_iv(gl::FRAMEBUFFER, gl::COLOR_ATTACHMENT1, p)
    };
    assert_eq!(
        q(&mut ctx, gl::FRAMEBUFFER_ATTACHMENT_TEXTURE_LAYER),
        Some(2)
    );
    assert_eq!(
        q(&mut ctx, gl::FRAMEBUFFER_ATTACHMENT_OBJECT_NAME),
        Some(t3 as i32)
    );
    assert_eq!(
        q(&mut ctx, gl::FRAMEBUFFER_ATTACHMENT_COMPONENT_TYPE),
        Some(gl::FLOAT as i32)
    );
    assert_eq!(
        ctx.get_framebuffer_attachment_parameter_iv(
            gl::FRAMEBUFFER,
            gl::COLOR_ATTACHMENT0,
            gl::FRAMEBUFFER_ATTACHMENT_TEXTURE_CUBE_MAP_FACE
        ),
        Some(pos_z as i32)
    );
    // 0.1 is stored in the half-float slice as binary16's nearest value, 1638 / 16384.
    ctx.clear_color(0.1, 1.0, 0.0, 1.0);
    ctx.clear(gl::COLOR_BUFFER_BIT);
    // Deleting the framebuffer gives the textures what was rendered.
    ctx.delete_framebuffers(&[fb]);
    let face = ctx
        .bound_texture(0, TexTarget::Cube)
        .image(4, 0)
        .unwrap()
        .texel(3, 3, 0);
    assert_eq!(face, [26.0 / 255.0, 1.0, 0.0, 1.0]);
    let other = ctx
        .bound_texture(0, TexTarget::Cube)
        .image(3, 0)
        .unwrap()
        .texel(3, 3, 0);
    assert_eq!(other, [0.0; 4]);
    let slices = ctx.bound_texture(0, TexTarget::D3).image(0, 0).unwrap();
    assert_eq!(slices.texel(1, 1, 2), [1638.0 / 16384.0, 1.0, 0.0, 1.0]);
    assert_eq!(slices.texel(1, 1, 1), [0.0; 4]);
    no_error(&mut ctx);
}

#[test]
fn shared_renderbuffer_between_framebuffers() {
    let mut ctx = Context::with_framebuffer(4, 4, false);
    let depth = renderbuffer(&mut ctx, 0, gl::DEPTH_COMPONENT24, 4, 4);
    let c1 = renderbuffer(&mut ctx, 0, gl::RGBA8, 4, 4);
    let c2 = renderbuffer(&mut ctx, 0, gl::RGBA8, 4, 4);
    let a = framebuffer(
        &mut ctx,
        &[(gl::COLOR_ATTACHMENT0, c1), (gl::DEPTH_ATTACHMENT, depth)],
    );
    ctx.clear_depth(1.0);
    ctx.clear(gl::DEPTH_BUFFER_BIT);
    ctx.enable(gl::DEPTH_TEST);
    quad(&mut ctx, -1.0, -1.0, 1.0, 1.0, 0.0);
    framebuffer(
        &mut ctx,
        &[(gl::COLOR_ATTACHMENT0, c2), (gl::DEPTH_ATTACHMENT, depth)],
    );
    // Exact: z = 0 is window depth 0.5, drawn through the other framebuffer.
    assert_eq!(depth_at(&mut ctx, 2, 2), d24(0.5));
    // A draw behind it fails the depth test in the second framebuffer.
    ctx.color_3f(1.0, 0.0, 0.0);
    ctx.clear(gl::COLOR_BUFFER_BIT);
    quad(&mut ctx, -1.0, -1.0, 1.0, 1.0, 0.5);
    assert_eq!(rgba8(&mut ctx, 2, 2, 1, 1)[0], [0, 0, 0, 0]);
    quad(&mut ctx, -1.0, -1.0, 1.0, 1.0, -0.5);
    assert_eq!(rgba8(&mut ctx, 2, 2, 1, 1)[0], [255, 0, 0, 255]);
    // And back in the first, the depth written by the second is there.
    ctx.bind_framebuffer(gl::FRAMEBUFFER, a);
    assert_eq!(depth_at(&mut ctx, 2, 2), d24(0.25));
    no_error(&mut ctx);
}

#[test]
fn queries_and_attachment_parameters() {
    let mut ctx = Context::with_framebuffer(4, 4, true);
    assert_eq!(ctx.get_integerv(gl::MAX_RENDERBUFFER_SIZE), vec![8192]);
    assert_eq!(ctx.get_integerv(gl::DRAW_BUFFER), vec![gl::FRONT as i32]);
    assert_eq!(ctx.get_integerv(gl::READ_BUFFER), vec![gl::FRONT as i32]);
    assert_eq!(ctx.get_booleanv(gl::DOUBLEBUFFER), vec![false]);
    let bits = |ctx: &mut Context| -> Vec<i32> {
        (gl::RED_BITS..=gl::STENCIL_BITS)
            .map(|p| ctx.get_integerv(p)[0])
            .collect()
    };
    assert_eq!(bits(&mut ctx), vec![8, 8, 8, 8, 24, 8], "the surface");
    let rb = renderbuffer(&mut ctx, 0, gl::DEPTH24_STENCIL8, 3, 2);
    assert_eq!(ctx.get_integerv(gl::RENDERBUFFER_BINDING), vec![rb as i32]);
    let q = |ctx: &mut Context, p| ctx.get_renderbuffer_parameter_iv(gl::RENDERBUFFER, p);
    assert_eq!(q(&mut ctx, gl::RENDERBUFFER_WIDTH), Some(3));
    assert_eq!(q(&mut ctx, gl::RENDERBUFFER_HEIGHT), Some(2));
    assert_eq!(
        q(&mut ctx, gl::RENDERBUFFER_INTERNAL_FORMAT),
        Some(gl::DEPTH24_STENCIL8 as i32)
    );
    assert_eq!(q(&mut ctx, gl::RENDERBUFFER_DEPTH_SIZE), Some(24));
    assert_eq!(q(&mut ctx, gl::RENDERBUFFER_STENCIL_SIZE), Some(8));
    assert_eq!(q(&mut ctx, gl::RENDERBUFFER_RED_SIZE), Some(0));
    assert_eq!(q(&mut ctx, gl::RENDERBUFFER_SAMPLES), Some(0));
    let fb = framebuffer(&mut ctx, &[(gl::DEPTH_STENCIL_ATTACHMENT, rb)]);
    assert_eq!(ctx.get_integerv(gl::FRAMEBUFFER_BINDING), vec![fb as i32]);
    assert_eq!(
        bits(&mut ctx),
        vec![0, 0, 0, 0, 24, 8],
        "a depth-stencil renderbuffer"
    );
    assert_eq!(
        ctx.get_integerv(gl::READ_FRAMEBUFFER_BINDING),
        vec![fb as i32]
    );
    assert_eq!(
        ctx.get_integerv(gl::DRAW_BUFFER),
        vec![gl::COLOR_ATTACHMENT0 as i32]
    );
    assert_eq!(
        ctx.get_integerv(gl::READ_BUFFER),
        vec![gl::COLOR_ATTACHMENT0 as i32]
    );
    let a = |ctx: &mut Context, att, p| {
        ctx.get_framebuffer_attachment_parameter_iv(gl::FRAMEBUFFER, att, p)
    };
    let ds = gl::DEPTH_STENCIL_ATTACHMENT;
    assert_eq!(
        a(&mut ctx, ds, gl::FRAMEBUFFER_ATTACHMENT_OBJECT_TYPE),
        Some(gl::RENDERBUFFER as i32)
    );
    assert_eq!(
        a(&mut ctx, ds, gl::FRAMEBUFFER_ATTACHMENT_OBJECT_NAME),
        Some(rb as i32)
    );
    assert_eq!(
        a(
            &mut ctx,
            gl::STENCIL_ATTACHMENT,
            gl::FRAMEBUFFER_ATTACHMENT_STENCIL_SIZE
        ),
        Some(8)
    );
    assert_eq!(
        a(
            &mut ctx,
            gl::DEPTH_ATTACHMENT,
            gl::FRAMEBUFFER_ATTACHMENT_COMPONENT_TYPE
        ),
        Some(gl::UNSIGNED_NORMALIZED as i32)
    );
    assert_eq!(
        a(
            &mut ctx,
            gl::COLOR_ATTACHMENT0,
            gl::FRAMEBUFFER_ATTACHMENT_OBJECT_TYPE
        ),
        Some(gl::NONE as i32)
    );
    assert_eq!(
        a(
            &mut ctx,
            gl::COLOR_ATTACHMENT0,
            gl::FRAMEBUFFER_ATTACHMENT_RED_SIZE
        ),
        None
    );
    assert_eq!(ctx.get_error(), Some(GlError::InvalidEnum));
    assert_eq!(
        a(&mut ctx, ds, gl::FRAMEBUFFER_ATTACHMENT_TEXTURE_LEVEL),
        None
    );
    assert_eq!(ctx.get_error(), Some(GlError::InvalidEnum));
    // Depth and stencil of different images cannot be queried as one.
    let s = renderbuffer(&mut ctx, 0, gl::STENCIL_INDEX8, 3, 2);
    ctx.framebuffer_renderbuffer(gl::FRAMEBUFFER, gl::STENCIL_ATTACHMENT, gl::RENDERBUFFER, s);
    assert_eq!(
        a(&mut ctx, ds, gl::FRAMEBUFFER_ATTACHMENT_OBJECT_NAME),
        None
    );
    assert_eq!(ctx.get_error(), Some(GlError::InvalidOperation));
    // The default framebuffer.
    ctx.bind_framebuffer(gl::FRAMEBUFFER, 0);
    assert_eq!(
        a(
            &mut ctx,
            gl::FRONT_LEFT,
            gl::FRAMEBUFFER_ATTACHMENT_OBJECT_TYPE
        ),
        Some(gl::FRAMEBUFFER_DEFAULT as i32)
    );
    assert_eq!(
        a(
            &mut ctx,
            gl::FRONT_LEFT,
            gl::FRAMEBUFFER_ATTACHMENT_RED_SIZE
        ),
        Some(8)
    );
    assert_eq!(
        a(&mut ctx, gl::DEPTH, gl::FRAMEBUFFER_ATTACHMENT_DEPTH_SIZE),
        Some(24)
    );
    assert_eq!(
        a(
            &mut ctx,
            gl::BACK_LEFT,
            gl::FRAMEBUFFER_ATTACHMENT_OBJECT_TYPE
        ),
        Some(gl::NONE as i32)
    );
    no_error(&mut ctx);
}

#[test]
fn errors_each_call_names() {
    let mut ctx = Context::with_framebuffer(4, 4, true);
    let expect = |ctx: &mut Context, e: GlError, what: &str| {
        assert_eq!(ctx.get_error(), Some(e), "{what}");
    };
    assert!(ctx.gen_framebuffers(-1).is_empty());
    expect(&mut ctx, GlError::InvalidValue, "glGenFramebuffers(-1)");
    ctx.bind_framebuffer(gl::TEXTURE_2D, 0);
    expect(&mut ctx, GlError::InvalidEnum, "glBindFramebuffer target");
    ctx.bind_renderbuffer(gl::FRAMEBUFFER, 0);
    expect(&mut ctx, GlError::InvalidEnum, "glBindRenderbuffer target");
    // Storage with renderbuffer 0 bound, bad format, size, target.
    ctx.renderbuffer_storage(gl::RENDERBUFFER, gl::RGBA8, 4, 4);
    expect(
        &mut ctx,
        GlError::InvalidOperation,
        "storage of renderbuffer 0",
    );
    let rb = ctx.gen_renderbuffers(1)[0];
    assert!(
        !ctx.is_renderbuffer(rb),
        "a generated name is no object before its bind"
    );
    ctx.bind_renderbuffer(gl::RENDERBUFFER, rb);
    assert!(ctx.is_renderbuffer(rb));
    ctx.renderbuffer_storage(gl::RENDERBUFFER, gl::LUMINANCE8, 4, 4);
    expect(
        &mut ctx,
        GlError::InvalidEnum,
        "LUMINANCE8 is no renderbuffer format",
    );
    ctx.renderbuffer_storage(gl::RENDERBUFFER, gl::RGBA8, 8193, 4);
    expect(
        &mut ctx,
        GlError::InvalidValue,
        "width beyond GL_MAX_RENDERBUFFER_SIZE",
    );
    ctx.renderbuffer_storage(gl::RENDERBUFFER, gl::RGBA8, -1, 4);
    expect(&mut ctx, GlError::InvalidValue, "negative width");
    ctx.renderbuffer_storage(gl::TEXTURE_2D, gl::RGBA8, 4, 4);
    expect(&mut ctx, GlError::InvalidEnum, "storage target");
    ctx.renderbuffer_storage(gl::RENDERBUFFER, gl::RGBA8, 4, 4);
    assert_eq!(
        ctx.get_renderbuffer_parameter_iv(gl::RENDERBUFFER, gl::TEXTURE_WIDTH),
        None
    );
    expect(&mut ctx, GlError::InvalidEnum, "renderbuffer parameter");
    // Attaching to framebuffer 0.
    ctx.framebuffer_renderbuffer(gl::FRAMEBUFFER, gl::COLOR_ATTACHMENT0, gl::RENDERBUFFER, rb);
    expect(
        &mut ctx,
        GlError::InvalidOperation,
        "attach to the default framebuffer",
    );
    let fb = ctx.gen_framebuffers(1)[0];
    ctx.bind_framebuffer(gl::FRAMEBUFFER, fb);
    ctx.framebuffer_renderbuffer(
        gl::FRAMEBUFFER,
        gl::COLOR_ATTACHMENT0,
        gl::RENDERBUFFER,
        999,
    );
    expect(
        &mut ctx,
        GlError::InvalidOperation,
        "attach a name that is no renderbuffer",
    );
    ctx.framebuffer_renderbuffer(gl::FRAMEBUFFER, gl::TEXTURE_2D, gl::RENDERBUFFER, rb);
    expect(&mut ctx, GlError::InvalidEnum, "attachment point");
    ctx.framebuffer_renderbuffer(
        gl::FRAMEBUFFER,
        gl::COLOR_ATTACHMENT0 + 8,
        gl::RENDERBUFFER,
        rb,
    );
    expect(
        &mut ctx,
        GlError::InvalidOperation,
        "colour attachment beyond the limit",
    );
    ctx.framebuffer_renderbuffer(gl::FRAMEBUFFER, gl::COLOR_ATTACHMENT0, gl::TEXTURE_2D, rb);
    expect(&mut ctx, GlError::InvalidEnum, "renderbuffer target");
    // Texture attachments.
    let tex = texture_2d(&mut ctx, gl::RGBA8, gl::RGBA, 4, 4);
    ctx.framebuffer_texture_2d(
        gl::FRAMEBUFFER,
        gl::COLOR_ATTACHMENT0,
        gl::TEXTURE_3D,
        tex,
        0,
    );
    expect(
        &mut ctx,
        GlError::InvalidEnum,
        "3D target for glFramebufferTexture2D",
    );
    ctx.framebuffer_texture_2d(
        gl::FRAMEBUFFER,
        gl::COLOR_ATTACHMENT0,
        gl::TEXTURE_RECTANGLE,
        tex,
        0,
    );
    expect(
        &mut ctx,
        GlError::InvalidOperation,
        "a 2D texture as a rectangle",
    );
    ctx.framebuffer_texture_2d(
        gl::FRAMEBUFFER,
        gl::COLOR_ATTACHMENT0,
        gl::TEXTURE_2D,
        tex,
        13,
    );
    expect(
        &mut ctx,
        GlError::InvalidValue,
        "level beyond log2(max size)",
    );
    ctx.framebuffer_texture_2d(
        gl::FRAMEBUFFER,
        gl::COLOR_ATTACHMENT0,
        gl::TEXTURE_2D,
        777,
        0,
    );
    expect(
        &mut ctx,
        GlError::InvalidOperation,
        "a name that is no texture",
    );
    ctx.framebuffer_texture_layer(gl::FRAMEBUFFER, gl::COLOR_ATTACHMENT0, tex, 0, 0);
    expect(
        &mut ctx,
        GlError::InvalidOperation,
        "glFramebufferTextureLayer of a 2D texture",
    );
    ctx.framebuffer_texture_1d(
        gl::FRAMEBUFFER,
        gl::COLOR_ATTACHMENT0,
        gl::TEXTURE_2D,
        tex,
        0,
    );
    expect(
        &mut ctx,
        GlError::InvalidEnum,
        "2D target for glFramebufferTexture1D",
    );
    // Draw and read buffers.
    ctx.draw_buffer(gl::BACK);
    expect(
        &mut ctx,
        GlError::InvalidOperation,
        "GL_BACK in a framebuffer object",
    );
    ctx.draw_buffers(&[gl::COLOR_ATTACHMENT0, gl::COLOR_ATTACHMENT0]);
    expect(
        &mut ctx,
        GlError::InvalidOperation,
        "a draw buffer named twice",
    );
    ctx.draw_buffers(&[gl::NONE; 9]);
    expect(
        &mut ctx,
        GlError::InvalidValue,
        "more than GL_MAX_DRAW_BUFFERS",
    );
    ctx.draw_buffers(&[gl::TEXTURE_2D]);
    expect(&mut ctx, GlError::InvalidEnum, "no buffer name");
    ctx.read_buffer(gl::FRONT);
    expect(
        &mut ctx,
        GlError::InvalidOperation,
        "GL_FRONT in a framebuffer object",
    );
    ctx.bind_framebuffer(gl::FRAMEBUFFER, 0);
    ctx.draw_buffer(gl::BACK);
    expect(
        &mut ctx,
        GlError::InvalidOperation,
        "GL_BACK of the single-buffered surface",
    );
    ctx.draw_buffer(gl::COLOR_ATTACHMENT0);
    expect(
        &mut ctx,
        GlError::InvalidOperation,
        "an attachment of the surface",
    );
    ctx.draw_buffers(&[gl::FRONT]);
    expect(
        &mut ctx,
        GlError::InvalidOperation,
        "GL_FRONT names two buffers in glDrawBuffers",
    );
    ctx.draw_buffers(&[gl::FRONT_LEFT]);
    ctx.draw_buffer(gl::FRONT);
    no_error(&mut ctx);
    // Drawing with GL_NONE on the surface draws nothing.
    ctx.draw_buffer(gl::NONE);
    ctx.clear_color(1.0, 1.0, 1.0, 1.0);
    ctx.clear(gl::COLOR_BUFFER_BIT);
    assert_eq!(rgba8(&mut ctx, 0, 0, 1, 1)[0], [0, 0, 0, 0]);
    no_error(&mut ctx);
}

/// The blit cases of `tests/fbo/blit_cases.h`: source and destination rectangles, linear.
fn blit_cases() -> Vec<([i32; 4], [i32; 4], bool)> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fbo/blit_cases.h");
    let text = std::fs::read_to_string(path).expect("blit_cases.h");
    text.lines()
        .filter(|l| l.starts_with('{'))
        .map(|l| {
            let v: Vec<i32> = l
                .trim_matches(|c| "{},".contains(c))
                .split(',')
                .map(|n| n.trim().parse().expect("a number"))
                .collect();
            (
                [v[0], v[1], v[2], v[3]],
                [v[4], v[5], v[6], v[7]],
                v[8] != 0,
            )
        })
        .collect()
}

/// llvmpipe's results of the cases (`tests/fbo/llvmpipe_blit.c` built with `cc` against
/// the system's libOSMesa), or `None` where the compiler or the library is missing.
fn llvmpipe_blits() -> Option<Vec<Vec<u8>>> {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fbo");
    let exe = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("llvmpipe_blit");
    let built = std::process::Command::new("cc")
        .args(["-O1", "-I", dir, &format!("{dir}/llvmpipe_blit.c"), "-o"])
        .arg(&exe)
        .arg("-lOSMesa")
        .status()
        .is_ok_and(|s| s.success());
    if !built {
        eprintln!("skipped: cannot build tests/fbo/llvmpipe_blit.c against libOSMesa");
        return None;
    }
    let out = std::process::Command::new(&exe).output().ok()?;
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).ok()?;
    Some(
        text.lines()
            .map(|l| {
                (0..l.len() / 2)
                    .map(|i| u8::from_str_radix(&l[2 * i..2 * i + 2], 16).expect("hex"))
                    .collect()
            })
            .collect(),
    )
}

#[test]
fn scaled_mirrored_and_linear_blits_match_llvmpipe() {
    let Some(reference) = llvmpipe_blits() else {
        return;
    };
    let cases = blit_cases();
    assert_eq!(reference.len(), cases.len());
    let mut ctx = Context::with_framebuffer(16, 16, true);
    let (_, dst) = blit_pair(&mut ctx);
    for ((src, d, linear), want) in cases.iter().zip(&reference) {
        ctx.clear(gl::COLOR_BUFFER_BIT);
        let filter = if *linear { gl::LINEAR } else { gl::NEAREST };
        ctx.blit_framebuffer(
            src[0],
            src[1],
            src[2],
            src[3],
            d[0],
            d[1],
            d[2],
            d[3],
            gl::COLOR_BUFFER_BIT,
            filter,
        );
        no_error(&mut ctx);
        let got: Vec<u8> = read_dst(&mut ctx, dst).concat();
        let diffs: Vec<i32> = got
            .iter()
            .zip(want)
            .map(|(&a, &b)| (i32::from(a) - i32::from(b)).abs())
            .collect();
        let worst = diffs.iter().copied().max().unwrap_or(0);
        let off = diffs.iter().filter(|&&d| d > 0).count();
        eprintln!(
            "blit {src:?} -> {d:?} linear {linear}: largest difference {worst}, {off} bytes differ"
        );
        // NEAREST copies bytes: exact, except where a pixel centre maps exactly onto a
        // source pixel edge (s = src0 + (x + 0.5 - dst0) * scale is an integer): there
        // llvmpipe's interpolated float coordinate falls just below the edge and it takes
        // the pixel before, where GL's rule (pixel i covers [i, i + 1)) takes the one after.
        // LINEAR: llvmpipe filters 8-bit texels with 8-bit fixed-point weights where we use
        // f64, so interpolated bytes may differ by 1.
        let tolerance = i32::from(*linear);
        let on_edge = |a0: i32, a1: i32, b0: i32, b1: i32, p: usize| {
            let s = f64::from(a0)
                + (p as f64 + 0.5 - f64::from(b0)) * f64::from(a1 - a0) / f64::from(b1 - b0);
            s.fract() == 0.0
        };
        let mut ties = 0;
        for (i, &dv) in diffs.iter().enumerate() {
            let (x, y) = (i / 4 % 16, i / 64);
            if !linear
                && dv > 0
                && (on_edge(src[0], src[2], d[0], d[2], x)
                    || on_edge(src[1], src[3], d[1], d[3], y))
            {
                ties += 1;
                continue;
            }
            assert!(
                dv <= tolerance,
                "blit {src:?} -> {d:?}: pixel ({x}, {y}) channel {}: {} vs llvmpipe {}",
                i % 4,
                got[i],
                want[i]
            );
        }
        if ties > 0 {
            eprintln!("  {ties} bytes differ at pixel-edge ties");
        }
    }
}

#[test]
fn packed_depth_stencil_texture_as_a_shadow_map() {
    // As MuJoCo makes its shadow map: a GL_DEPTH24_STENCIL8 texture allocated without data,
    // the depth attachment of a framebuffer with no colour buffers, then sampled with
    // depth comparison.
    let opts = ContextOptions {
        color: ColorFormat::Rgba32f,
        ..ContextOptions::new(16, 16)
    };
    let mut ctx = Context::with_options(opts).unwrap();
    let tex = ctx.gen_textures(1)[0];
    ctx.bind_texture(gl::TEXTURE_2D, tex);
    let (internal, format) = (gl::DEPTH24_STENCIL8 as i32, gl::DEPTH_STENCIL);
    ctx.tex_image_2d(
        gl::TEXTURE_2D,
        0,
        internal,
        16,
        16,
        0,
        format,
        gl::UNSIGNED_INT_24_8,
        Pixels::None,
    );
    no_error(&mut ctx);
    ctx.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_MIN_FILTER, gl::NEAREST as i32);
    ctx.tex_parameter_i(
        gl::TEXTURE_2D,
        gl::TEXTURE_COMPARE_MODE,
        gl::COMPARE_R_TO_TEXTURE as i32,
    );
    ctx.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_COMPARE_FUNC, gl::LEQUAL as i32);
    let fb = ctx.gen_framebuffers(1)[0];
    ctx.bind_framebuffer(gl::FRAMEBUFFER, fb);
    ctx.framebuffer_texture_2d(
        gl::FRAMEBUFFER,
        gl::DEPTH_ATTACHMENT,
        gl::TEXTURE_2D,
        tex,
        0,
    );
    ctx.draw_buffer(gl::NONE);
    ctx.read_buffer(gl::NONE);
    assert_eq!(
        ctx.check_framebuffer_status(gl::FRAMEBUFFER),
        gl::FRAMEBUFFER_COMPLETE
    );
    ctx.clear(gl::DEPTH_BUFFER_BIT);
    ctx.enable(gl::DEPTH_TEST);
    quad(&mut ctx, -1.0, -1.0, 0.0, 1.0, 0.5); // window depth 0.75
    quad(&mut ctx, 0.0, -1.0, 1.0, 1.0, -0.5); // 0.25
    ctx.disable(gl::DEPTH_TEST);
    ctx.bind_framebuffer(gl::FRAMEBUFFER, 0);
    let p = program(
        &mut ctx,
        Some(
            "varying vec2 uv; void main() { uv = gl_MultiTexCoord0.xy; gl_Position = gl_Vertex; }",
        ),
        Some(
            "uniform sampler2DShadow d; varying vec2 uv;
             void main() { gl_FragColor = shadow2D(d, vec3(uv, 0.5)); }",
        ),
    );
    ctx.use_program(p);
    quad(&mut ctx, -1.0, -1.0, 1.0, 1.0, 0.0);
    no_error(&mut ctx);
    let r = |ctx: &mut Context, x: i32| {
        let b = ctx.read_pixels(x, 8, 1, 1, gl::RGBA, gl::FLOAT);
        f32::from_ne_bytes([b[0], b[1], b[2], b[3]])
    };
    // Exact: 0.5 <= 0.75 passes (1), 0.5 <= 0.25 fails (0), with NEAREST filtering.
    assert_eq!(r(&mut ctx, 3), 1.0);
    assert_eq!(r(&mut ctx, 12), 0.0);
    // The stencil half: rendered through the texture's framebuffer, kept in the texture
    // when the framebuffer is deleted, and found again by a new one.
    assert_eq!(
        ctx.get_tex_level_parameter_iv(gl::TEXTURE_2D, 0, gl::TEXTURE_STENCIL_SIZE),
        Some(8)
    );
    ctx.bind_framebuffer(gl::FRAMEBUFFER, fb);
    ctx.framebuffer_texture_2d(
        gl::FRAMEBUFFER,
        gl::DEPTH_STENCIL_ATTACHMENT,
        gl::TEXTURE_2D,
        tex,
        0,
    );
    assert_eq!(
        ctx.check_framebuffer_status(gl::FRAMEBUFFER),
        gl::FRAMEBUFFER_COMPLETE
    );
    ctx.enable(gl::SCISSOR_TEST);
    ctx.scissor(0, 0, 2, 2);
    ctx.clear_stencil(3);
    ctx.clear(gl::STENCIL_BUFFER_BIT);
    ctx.disable(gl::SCISSOR_TEST);
    ctx.delete_framebuffers(&[fb]);
    let fb2 = ctx.gen_framebuffers(1)[0];
    ctx.bind_framebuffer(gl::FRAMEBUFFER, fb2);
    ctx.framebuffer_texture_2d(
        gl::FRAMEBUFFER,
        gl::DEPTH_STENCIL_ATTACHMENT,
        gl::TEXTURE_2D,
        tex,
        0,
    );
    ctx.draw_buffer(gl::NONE);
    ctx.read_buffer(gl::NONE);
    assert_eq!(stencil_at(&mut ctx, 1, 1), 3);
    assert_eq!(depth_at(&mut ctx, 1, 1), d24(0.75));
    assert_eq!(depth_at(&mut ctx, 12, 1), d24(0.25));
    no_error(&mut ctx);
    // Data in the packed type is accepted (tests/pixel_uploads.rs checks its values).
    ctx.tex_image_2d(
        gl::TEXTURE_2D,
        0,
        internal,
        1,
        1,
        0,
        format,
        gl::UNSIGNED_INT_24_8,
        Pixels::U8(&[0; 4]),
    );
    assert_eq!(ctx.get_error(), None);
}

#[test]
fn texture_uploads_reach_the_framebuffer_that_renders_into_the_texture() {
    let mut ctx = Context::with_framebuffer(8, 8, false);
    let tex = texture_2d(&mut ctx, gl::RGBA8, gl::RGBA, 8, 8);
    let fb = ctx.gen_framebuffers(1)[0];
    ctx.bind_framebuffer(gl::FRAMEBUFFER, fb);
    ctx.framebuffer_texture_2d(
        gl::FRAMEBUFFER,
        gl::COLOR_ATTACHMENT0,
        gl::TEXTURE_2D,
        tex,
        0,
    );
    ctx.clear_color(1.0, 0.0, 0.0, 1.0);
    ctx.clear(gl::COLOR_BUFFER_BIT);
    // A sub-image over what was rendered: both are in the texture, and the framebuffer
    // reads them.
    let blue = [0u8, 0, 255, 255].repeat(4);
    ctx.tex_sub_image_2d(
        gl::TEXTURE_2D,
        0,
        2,
        2,
        2,
        2,
        gl::RGBA,
        gl::UNSIGNED_BYTE,
        Pixels::U8(&blue),
    );
    no_error(&mut ctx);
    let px = rgba8(&mut ctx, 0, 0, 8, 8);
    assert_eq!(px[2 * 8 + 3], [0, 0, 255, 255]);
    assert_eq!(px[2 * 8 + 4], [255, 0, 0, 255]);
    assert_eq!(px[7 * 8 + 7], [255, 0, 0, 255]);
    // A new image of another size replaces the contents (zeros) and the size.
    ctx.tex_image_2d(
        gl::TEXTURE_2D,
        0,
        gl::RGBA8 as i32,
        4,
        4,
        0,
        gl::RGBA,
        gl::UNSIGNED_BYTE,
        Pixels::None,
    );
    assert_eq!(rgba8(&mut ctx, 3, 3, 1, 1)[0], [0, 0, 0, 0]);
    ctx.clear(gl::COLOR_BUFFER_BIT);
    assert_eq!(rgba8(&mut ctx, 3, 3, 1, 1)[0], [255, 0, 0, 255]);
    // Outside the 4x4 image: GL leaves reads outside the framebuffer undefined; zeros here.
    assert_eq!(rgba8(&mut ctx, 5, 5, 1, 1)[0], [0, 0, 0, 0]);
    no_error(&mut ctx);
}

#[test]
fn levels_1d_and_rectangle_textures_are_render_targets() {
    let mut ctx = Context::with_framebuffer(8, 8, false);
    // Level 1 (4x4) of an 8x8 texture.
    let tex = texture_2d(&mut ctx, gl::RGBA8, gl::RGBA, 8, 8);
    ctx.tex_image_2d(
        gl::TEXTURE_2D,
        1,
        gl::RGBA8 as i32,
        4,
        4,
        0,
        gl::RGBA,
        gl::UNSIGNED_BYTE,
        Pixels::None,
    );
    let t1 = ctx.gen_textures(1)[0];
    ctx.bind_texture(gl::TEXTURE_1D, t1);
    ctx.tex_image_1d(
        gl::TEXTURE_1D,
        0,
        gl::RGB8 as i32,
        8,
        0,
        gl::RGB,
        gl::UNSIGNED_BYTE,
        Pixels::None,
    );
    let rect = ctx.gen_textures(1)[0];
    ctx.bind_texture(gl::TEXTURE_RECTANGLE, rect);
    ctx.tex_image_2d(
        gl::TEXTURE_RECTANGLE,
        0,
        gl::RGBA32F as i32,
        5,
        3,
        0,
        gl::RGBA,
        gl::FLOAT,
        Pixels::None,
    );
    let fb = ctx.gen_framebuffers(1)[0];
    ctx.bind_framebuffer(gl::FRAMEBUFFER, fb);
    ctx.framebuffer_texture_2d(
        gl::FRAMEBUFFER,
        gl::COLOR_ATTACHMENT0,
        gl::TEXTURE_2D,
        tex,
        1,
    );
    ctx.framebuffer_texture_1d(
        gl::FRAMEBUFFER,
        gl::COLOR_ATTACHMENT1,
        gl::TEXTURE_1D,
        t1,
        0,
    );
    ctx.framebuffer_texture_2d(
        gl::FRAMEBUFFER,
        gl::COLOR_ATTACHMENT2,
        gl::TEXTURE_RECTANGLE,
        rect,
        0,
    );
    ctx.framebuffer_texture_2d(
        gl::FRAMEBUFFER,
        gl::COLOR_ATTACHMENT3,
        gl::TEXTURE_RECTANGLE,
        rect,
        1,
    );
    assert_eq!(
        ctx.get_error(),
        Some(GlError::InvalidValue),
        "rectangle level 1"
    );
    ctx.draw_buffers(&[
        gl::COLOR_ATTACHMENT0,
        gl::COLOR_ATTACHMENT1,
        gl::COLOR_ATTACHMENT2,
    ]);
    assert_eq!(
        ctx.check_framebuffer_status(gl::FRAMEBUFFER),
        gl::FRAMEBUFFER_COMPLETE
    );
    // The render area is the intersection of the images, 4x1. GL 2.1 clamps the clear
    // colour to [0, 1], so red is 1 in every buffer, float or not.
    ctx.clear_color(2.0, 0.5, 0.0, 0.25);
    ctx.clear(gl::COLOR_BUFFER_BIT);
    ctx.delete_framebuffers(&[fb]);
    let level1 = ctx.bound_texture(0, TexTarget::D2).image(0, 1).unwrap();
    assert_eq!(
        level1.texel(3, 0, 0),
        [1.0, 128.0 / 255.0, 0.0, 64.0 / 255.0]
    );
    assert_eq!(level1.texel(0, 1, 0), [0.0; 4], "outside the render area");
    let one_d = ctx.bound_texture(0, TexTarget::D1).image(0, 0).unwrap();
    // RGB: alpha reads 1.
    assert_eq!(one_d.texel(2, 0, 0), [1.0, 128.0 / 255.0, 0.0, 1.0]);
    assert_eq!(
        one_d.texel(5, 0, 0),
        [0.0, 0.0, 0.0, 1.0],
        "outside the render area"
    );
    let r = ctx.bound_texture(0, TexTarget::Rect).image(0, 0).unwrap();
    assert_eq!(r.texel(3, 0, 0), [1.0, 0.5, 0.0, 0.25]);
    assert_eq!(r.texel(4, 0, 0), [0.0; 4], "outside the render area");
    no_error(&mut ctx);
}

/// One random framebuffer-related call with valid, invalid and extreme arguments.
fn random_call(ctx: &mut Context, r: &mut tessera_testkit::Rng) {
    let name = |r: &mut tessera_testkit::Rng| r.pick(&[0u32, 1, 2, 3, 4, 999]);
    let int = |r: &mut tessera_testkit::Rng| {
        r.pick(&[-1, 0, 1, 2, 3, 7, 16, 13, 9000, i32::MIN, i32::MAX])
    };
    let coord =
        |r: &mut tessera_testkit::Rng| r.pick(&[-5, 0, 1, 3, 8, 16, 17, i32::MIN, i32::MAX]);
    let target = |r: &mut tessera_testkit::Rng| {
        r.pick(&[
            gl::FRAMEBUFFER,
            gl::READ_FRAMEBUFFER,
            gl::DRAW_FRAMEBUFFER,
            gl::TEXTURE_2D,
        ])
    };
    let attachment = |r: &mut tessera_testkit::Rng| {
        r.pick(&[
            gl::COLOR_ATTACHMENT0,
            gl::COLOR_ATTACHMENT1,
            gl::COLOR_ATTACHMENT3,
            gl::COLOR_ATTACHMENT0 + 9,
            gl::DEPTH_ATTACHMENT,
            gl::STENCIL_ATTACHMENT,
            gl::DEPTH_STENCIL_ATTACHMENT,
            gl::FRONT,
            gl::NONE,
        ])
    };
    let format = |r: &mut tessera_testkit::Rng| {
        r.pick(&[
            gl::RGBA8,
            gl::RGB8,
            gl::RGBA16F,
            gl::RGBA32F,
            gl::RGB16,
            gl::DEPTH_COMPONENT16,
            gl::DEPTH_COMPONENT32F,
            gl::DEPTH24_STENCIL8,
            gl::DEPTH32F_STENCIL8,
            gl::STENCIL_INDEX8,
            gl::LUMINANCE8,
            0,
        ])
    };
    let textarget = |r: &mut tessera_testkit::Rng| {
        r.pick(&[
            gl::TEXTURE_1D,
            gl::TEXTURE_2D,
            gl::TEXTURE_3D,
            gl::TEXTURE_RECTANGLE,
            gl::TEXTURE_CUBE_MAP_POSITIVE_X + 3,
            gl::TEXTURE_CUBE_MAP,
        ])
    };
    match r.next_u64() % 22 {
        0 => {
            ctx.gen_framebuffers(int(r).clamp(-1, 3));
        }
        1 => ctx.bind_framebuffer(target(r), name(r)),
        2 => ctx.delete_framebuffers(&[name(r)]),
        3 => {
            ctx.gen_renderbuffers(int(r).clamp(-1, 3));
        }
        4 => ctx.bind_renderbuffer(r.pick(&[gl::RENDERBUFFER, gl::FRAMEBUFFER]), name(r)),
        5 => ctx.delete_renderbuffers(&[name(r)]),
        6 => {
            let t = r.pick(&[gl::RENDERBUFFER, 0]);
            let samples = r.pick(&[-1, 0, 1, 2, 4, 5]);
            let size = |r: &mut tessera_testkit::Rng| r.pick(&[-1, 0, 1, 3, 16, 9000]);
            let (f, w, h) = (format(r), size(r), size(r));
            ctx.renderbuffer_storage_multisample(t, samples, f, w, h);
        }
        7 => ctx.framebuffer_renderbuffer(target(r), attachment(r), gl::RENDERBUFFER, name(r)),
        8 => match r.next_u64() % 4 {
            0 => {
                ctx.framebuffer_texture_1d(target(r), attachment(r), textarget(r), name(r), int(r))
            }
            1 => {
                ctx.framebuffer_texture_2d(target(r), attachment(r), textarget(r), name(r), int(r))
            }
            2 => ctx.framebuffer_texture_3d(
                target(r),
                attachment(r),
                textarget(r),
                name(r),
                int(r),
                int(r),
            ),
            _ => ctx.framebuffer_texture_layer(target(r), attachment(r), name(r), int(r), int(r)),
        },
        9 => {
            let t = textarget(r);
            let size = r.pick(&[0, 1, 4, 5]);
            let (f, ext, ty) = r.pick(&[
                (gl::RGBA8, gl::RGBA, gl::UNSIGNED_BYTE),
                (gl::RGB16F, gl::RGB, gl::FLOAT),
                (gl::DEPTH_COMPONENT24, gl::DEPTH_COMPONENT, gl::FLOAT),
                (
                    gl::DEPTH24_STENCIL8,
                    gl::DEPTH_STENCIL,
                    gl::UNSIGNED_INT_24_8,
                ),
                (gl::LUMINANCE_ALPHA, gl::LUMINANCE_ALPHA, gl::UNSIGNED_BYTE),
            ]);
            let level = r.pick(&[0, 1]);
            if t == gl::TEXTURE_3D {
                ctx.tex_image_3d(
                    t,
                    level,
                    f as i32,
                    size,
                    size,
                    size,
                    0,
                    ext,
                    ty,
                    Pixels::None,
                );
            } else if t == gl::TEXTURE_1D {
                ctx.tex_image_1d(t, level, f as i32, size, 0, ext, ty, Pixels::None);
            } else {
                ctx.tex_image_2d(t, level, f as i32, size, size, 0, ext, ty, Pixels::None);
            }
        }
        10 => {
            let t = r.pick(&[
                gl::TEXTURE_1D,
                gl::TEXTURE_2D,
                gl::TEXTURE_3D,
                gl::TEXTURE_RECTANGLE,
                gl::TEXTURE_CUBE_MAP,
            ]);
            ctx.bind_texture(t, name(r));
        }
        11 => ctx.delete_textures(&[name(r)]),
        12 => ctx.draw_buffer(attachment(r)),
        13 => {
            let n = (r.next_u64() % 10) as usize;
            let bufs: Vec<u32> = (0..n).map(|_| attachment(r)).collect();
            ctx.draw_buffers(&bufs);
        }
        14 => ctx.read_buffer(attachment(r)),
        15 => ctx.clear(r.pick(&[
            gl::COLOR_BUFFER_BIT,
            gl::DEPTH_BUFFER_BIT | gl::STENCIL_BUFFER_BIT,
            0x4700,
        ])),
        16 => {
            ctx.enable(gl::DEPTH_TEST);
            quad(ctx, -1.0, -1.0, 1.0, 1.0, 0.25);
        }
        17 => {
            let (f, ty) = r.pick(&[
                (gl::RGBA, gl::UNSIGNED_BYTE),
                (gl::RGB, gl::FLOAT),
                (gl::DEPTH_COMPONENT, gl::FLOAT),
                (gl::STENCIL_INDEX, gl::UNSIGNED_BYTE),
            ]);
            let (x, y) = (coord(r), coord(r));
            let (w, h) = (r.pick(&[-1, 0, 1, 5, 17]), r.pick(&[-1, 0, 1, 5, 17]));
            ctx.read_pixels(x, y, w, h, f, ty);
        }
        18 => {
            let src = [coord(r), coord(r), coord(r), coord(r)];
            let dst = [coord(r), coord(r), coord(r), coord(r)];
            let mask = r.pick(&[
                gl::COLOR_BUFFER_BIT,
                gl::DEPTH_BUFFER_BIT,
                gl::STENCIL_BUFFER_BIT,
                gl::COLOR_BUFFER_BIT | gl::DEPTH_BUFFER_BIT | gl::STENCIL_BUFFER_BIT,
                0x10,
            ]);
            let filter = r.pick(&[gl::NEAREST, gl::LINEAR, gl::TEXTURE_2D]);
            ctx.blit_framebuffer(
                src[0], src[1], src[2], src[3], dst[0], dst[1], dst[2], dst[3], mask, filter,
            );
        }
        19 => {
            ctx.check_framebuffer_status(target(r));
        }
        20 => {
            let p = r.pick(&[
                gl::FRAMEBUFFER_ATTACHMENT_OBJECT_TYPE,
                gl::FRAMEBUFFER_ATTACHMENT_OBJECT_NAME,
                gl::FRAMEBUFFER_ATTACHMENT_TEXTURE_LAYER,
                gl::FRAMEBUFFER_ATTACHMENT_STENCIL_SIZE,
                gl::FRAMEBUFFER_ATTACHMENT_COMPONENT_TYPE,
            ]);
            let any = attachment(r);
            let a = r.pick(&[any, gl::DEPTH, gl::BACK_LEFT, gl::FRONT_LEFT]);
            ctx.get_framebuffer_attachment_parameter_iv(target(r), a, p);
            ctx.get_renderbuffer_parameter_iv(
                gl::RENDERBUFFER,
                r.pick(&[gl::RENDERBUFFER_WIDTH, gl::RENDERBUFFER_SAMPLES, 0]),
            );
        }
        _ => {
            for p in [
                gl::SAMPLES,
                gl::DRAW_BUFFER0 + 3,
                gl::READ_BUFFER,
                gl::RED_BITS,
                gl::STENCIL_BITS,
            ] {
                ctx.get_integerv(p);
            }
            if r.one_in(4) {
                ctx.generate_mipmap(gl::TEXTURE_2D);
            }
        }
    }
}

#[test]
fn random_framebuffer_calls_never_panic_and_leave_a_working_context() {
    // Deterministic walks; `SEED=n` runs another (seeds 0-15 ran clean when it was written).
    let seeds: Vec<u64> = match std::env::var("SEED") {
        Ok(s) => vec![s.parse().expect("SEED is a number")],
        Err(_) => (0..4).collect(),
    };
    for seed in seeds {
        let mut ctx = Context::with_framebuffer(16, 16, true);
        let mut r = tessera_testkit::Rng::new(seed);
        for _ in 0..10_000 {
            random_call(&mut ctx, &mut r);
        }
        while ctx.get_error().is_some() {}
        // Afterwards the surface still renders.
        ctx.bind_framebuffer(gl::FRAMEBUFFER, 0);
        ctx.draw_buffer(gl::FRONT);
        ctx.read_buffer(gl::FRONT);
        ctx.disable(gl::DEPTH_TEST);
        ctx.disable(gl::SCISSOR_TEST);
        ctx.use_program(0);
        ctx.disable(gl::TEXTURE_2D);
        ctx.color_mask(true, true, true, true);
        ctx.viewport(0, 0, 16, 16);
        ctx.color_3f(0.0, 1.0, 0.0);
        quad(&mut ctx, -1.0, -1.0, 1.0, 1.0, 0.0);
        assert_eq!(ctx.get_error(), None, "seed {seed}");
        assert_eq!(
            rgba8(&mut ctx, 8, 8, 1, 1)[0],
            [0, 255, 0, 255],
            "seed {seed}"
        );
    }
}

#[test]
fn draw_and_read_buffers_and_blits_compile_into_display_lists() {
    let mut ctx = Context::with_framebuffer(8, 8, false);
    let rbs: Vec<u32> = (0..2)
        .map(|_| renderbuffer(&mut ctx, 0, gl::RGBA8, 8, 8))
        .collect();
    framebuffer(
        &mut ctx,
        &[
            (gl::COLOR_ATTACHMENT0, rbs[0]),
            (gl::COLOR_ATTACHMENT1, rbs[1]),
        ],
    );
    ctx.new_list(1, gl::COMPILE);
    ctx.read_buffer(gl::COLOR_ATTACHMENT1);
    ctx.draw_buffers(&[gl::COLOR_ATTACHMENT1]);
    ctx.blit_framebuffer(0, 0, 1, 1, 1, 1, 2, 2, gl::COLOR_BUFFER_BIT, gl::NEAREST);
    ctx.end_list();
    // Compiling changed nothing.
    assert_eq!(
        ctx.get_integerv(gl::READ_BUFFER),
        vec![gl::COLOR_ATTACHMENT0 as i32]
    );
    assert_eq!(
        ctx.get_integerv(gl::DRAW_BUFFER0),
        vec![gl::COLOR_ATTACHMENT0 as i32]
    );
    // Attachment 1: black with one red pixel at (0, 0).
    ctx.draw_buffers(&[gl::COLOR_ATTACHMENT1]);
    ctx.clear(gl::COLOR_BUFFER_BIT);
    ctx.enable(gl::SCISSOR_TEST);
    ctx.scissor(0, 0, 1, 1);
    ctx.clear_color(1.0, 0.0, 0.0, 1.0);
    ctx.clear(gl::COLOR_BUFFER_BIT);
    ctx.disable(gl::SCISSOR_TEST);
    ctx.draw_buffers(&[gl::COLOR_ATTACHMENT0]);
    ctx.call_list(1);
    no_error(&mut ctx);
    assert_eq!(
        ctx.get_integerv(gl::READ_BUFFER),
        vec![gl::COLOR_ATTACHMENT1 as i32]
    );
    assert_eq!(
        ctx.get_integerv(gl::DRAW_BUFFER0),
        vec![gl::COLOR_ATTACHMENT1 as i32]
    );
    // The blit copied attachment 1's red at (0, 0) to (1, 1) of attachment 1.
    assert_eq!(rgba8(&mut ctx, 1, 1, 1, 1)[0], [255, 0, 0, 255]);
    assert_eq!(rgba8(&mut ctx, 2, 2, 1, 1)[0], [0, 0, 0, 0]);
}
