//! Multisample renderbuffers (`ARB_framebuffer_object` on GL 2.1): sample counts and
//! queries, completeness, per-sample coverage, depth and stencil seen through a resolving
//! `glBlitFramebuffer`, `GL_MULTISAMPLE`, `GL_SAMPLE_COVERAGE`, alpha to coverage and one,
//! occlusion counts, and the errors of reading from or blitting into a multisample
//! framebuffer.
//!
//! The references are analytic: a sample is covered when its position (the standard 4x
//! pattern, (0.375, 0.125), (0.875, 0.375), (0.125, 0.625), (0.625, 0.875) from the pixel's
//! lower left corner) is inside the primitive, computed here in f64 from the vertices; a
//! resolved 8-bit colour is the average of the samples converted by GL's
//! `round(c * 255)`. The arithmetic is exact (vertices on the sub-pixel grid, no sample on
//! an edge), so every comparison is exact. `osmesa/tests/c/msaa.c` checks the same
//! behaviour against Mesa's llvmpipe.

use tessera_engine::{gl, Context, GlError};

const W: i32 = 32;
const H: i32 = 32;
const POSITIONS: [[f64; 2]; 4] = [
    [0.375, 0.125],
    [0.875, 0.375],
    [0.125, 0.625],
    [0.625, 0.875],
];

/// GL's colour conversion to 8 bits: round(clamp(c) * 255).
fn unorm8(v: f64) -> u8 {
    (v.clamp(0.0, 1.0) * 255.0).round() as u8
}

fn renderbuffer(ctx: &mut Context, samples: i32, format: u32) -> u32 {
    let rb = ctx.gen_renderbuffers(1)[0];
    ctx.bind_renderbuffer(gl::RENDERBUFFER, rb);
    ctx.renderbuffer_storage_multisample(gl::RENDERBUFFER, samples, format, W, H);
    rb
}

fn framebuffer(ctx: &mut Context, attachments: &[(u32, u32)]) -> u32 {
    let fb = ctx.gen_framebuffers(1)[0];
    ctx.bind_framebuffer(gl::FRAMEBUFFER, fb);
    for &(point, rb) in attachments {
        ctx.framebuffer_renderbuffer(gl::FRAMEBUFFER, point, gl::RENDERBUFFER, rb);
    }
    fb
}

/// A 4x RGBA8 + DEPTH24_STENCIL8 framebuffer and a single-sample RGBA8 + DEPTH24_STENCIL8
/// one to resolve into; the 4x one is left bound, cleared to black, with a pixel-space
/// projection.
struct Targets {
    ms: u32,
    resolve: u32,
    ms_color: u32,
}

fn targets(ctx: &mut Context) -> Targets {
    let ms_color = renderbuffer(ctx, 4, gl::RGBA8);
    let ms_ds = renderbuffer(ctx, 4, gl::DEPTH24_STENCIL8);
    let resolve_color = renderbuffer(ctx, 0, gl::RGBA8);
    let resolve_ds = renderbuffer(ctx, 0, gl::DEPTH24_STENCIL8);
    let resolve = framebuffer(
        ctx,
        &[
            (gl::COLOR_ATTACHMENT0, resolve_color),
            (gl::DEPTH_STENCIL_ATTACHMENT, resolve_ds),
        ],
    );
    let ms = framebuffer(
        ctx,
        &[
            (gl::COLOR_ATTACHMENT0, ms_color),
            (gl::DEPTH_STENCIL_ATTACHMENT, ms_ds),
        ],
    );
    assert_eq!(
        ctx.check_framebuffer_status(gl::FRAMEBUFFER),
        gl::FRAMEBUFFER_COMPLETE
    );
    ctx.viewport(0, 0, W, H);
    ctx.matrix_mode(gl::PROJECTION);
    ctx.load_identity();
    ctx.ortho(0.0, f64::from(W), 0.0, f64::from(H), -1.0, 1.0);
    ctx.matrix_mode(gl::MODELVIEW);
    ctx.load_identity();
    ctx.clear_color(0.0, 0.0, 0.0, 1.0);
    ctx.clear(gl::COLOR_BUFFER_BIT | gl::DEPTH_BUFFER_BIT | gl::STENCIL_BUFFER_BIT);
    assert_eq!(ctx.get_error(), None);
    Targets {
        ms,
        resolve,
        ms_color,
    }
}

/// Resolves the 4x framebuffer (`mask`) and returns the resolved RGBA8 pixels, bottom row
/// first; leaves the 4x framebuffer bound.
fn resolve(ctx: &mut Context, t: &Targets, mask: u32) -> Vec<[u8; 4]> {
    ctx.bind_framebuffer(gl::READ_FRAMEBUFFER, t.ms);
    ctx.bind_framebuffer(gl::DRAW_FRAMEBUFFER, t.resolve);
    ctx.blit_framebuffer(0, 0, W, H, 0, 0, W, H, mask, gl::NEAREST);
    assert_eq!(ctx.get_error(), None);
    ctx.bind_framebuffer(gl::FRAMEBUFFER, t.resolve);
    let px = ctx
        .read_pixels(0, 0, W, H, gl::RGBA, gl::UNSIGNED_BYTE)
        .chunks_exact(4)
        .map(|c| [c[0], c[1], c[2], c[3]])
        .collect();
    ctx.bind_framebuffer(gl::FRAMEBUFFER, t.ms);
    px
}

fn at(px: &[[u8; 4]], x: i32, y: i32) -> [u8; 4] {
    px[(y * W + x) as usize]
}

fn triangle(ctx: &mut Context, v: [[f32; 2]; 3]) {
    ctx.begin(gl::TRIANGLES);
    for p in v {
        ctx.vertex_2f(p[0], p[1]);
    }
    ctx.end();
}

fn rect(ctx: &mut Context, x0: f32, y0: f32, x1: f32, y1: f32) {
    ctx.rect_f(x0, y0, x1, y1);
}

/// Twice the signed area of (a, b, p): positive when p is left of a -> b.
fn edge(a: [f64; 2], b: [f64; 2], p: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])
}

/// How many of pixel (x, y)'s samples the counter-clockwise triangle `v` covers; panics if a
/// sample lies on an edge (the fill rule would decide, and the test avoids it).
fn covered_samples(v: [[f32; 2]; 3], x: i32, y: i32) -> u32 {
    let v = v.map(|p| p.map(f64::from));
    POSITIONS
        .iter()
        .filter(|s| {
            let p = [f64::from(x) + s[0], f64::from(y) + s[1]];
            let e = [
                edge(v[0], v[1], p),
                edge(v[1], v[2], p),
                edge(v[2], v[0], p),
            ];
            assert!(e.iter().all(|&e| e != 0.0), "sample on an edge at {x},{y}");
            e.iter().all(|&e| e > 0.0)
        })
        .count() as u32
}

#[test]
fn sample_counts_limits_and_queries() {
    let mut ctx = Context::with_framebuffer(W as u32, H as u32, true);
    assert_eq!(ctx.get_integerv(gl::MAX_SAMPLES), vec![4]);
    // 1 to 4 are rounded up to the one supported count (as Mesa's llvmpipe does); 0 stays
    // single-sample.
    for (asked, got) in [(0, 0), (1, 4), (2, 4), (3, 4), (4, 4)] {
        for format in [
            gl::RGBA8,
            gl::RGBA16F,
            gl::RGBA32F,
            gl::DEPTH_COMPONENT24,
            gl::STENCIL_INDEX8,
            gl::DEPTH24_STENCIL8,
        ] {
            let rb = renderbuffer(&mut ctx, asked, format);
            assert_eq!(
                ctx.get_renderbuffer_parameter_iv(gl::RENDERBUFFER, gl::RENDERBUFFER_SAMPLES),
                Some(got),
                "{asked} samples of {format:#x}"
            );
            ctx.delete_renderbuffers(&[rb]);
        }
    }
    assert_eq!(ctx.get_error(), None);
    renderbuffer(&mut ctx, 5, gl::RGBA8);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidValue));
    renderbuffer(&mut ctx, -1, gl::RGBA8);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidValue));

    // GL_SAMPLES / GL_SAMPLE_BUFFERS of the draw framebuffer.
    let t = targets(&mut ctx);
    assert_eq!(ctx.get_integerv(gl::SAMPLES), vec![4]);
    assert_eq!(ctx.get_integerv(gl::SAMPLE_BUFFERS), vec![1]);
    ctx.bind_framebuffer(gl::FRAMEBUFFER, t.resolve);
    assert_eq!(ctx.get_integerv(gl::SAMPLES), vec![0]);
    assert_eq!(ctx.get_integerv(gl::SAMPLE_BUFFERS), vec![0]);
    ctx.bind_framebuffer(gl::FRAMEBUFFER, 0);
    assert_eq!(ctx.get_integerv(gl::SAMPLES), vec![0]);
    assert_eq!(ctx.get_integerv(gl::SAMPLE_BUFFERS), vec![0]);
    assert_eq!(ctx.get_error(), None);
}

#[test]
fn different_sample_counts_are_incomplete() {
    let mut ctx = Context::with_framebuffer(W as u32, H as u32, true);
    let c = renderbuffer(&mut ctx, 4, gl::RGBA8);
    let d = renderbuffer(&mut ctx, 0, gl::DEPTH_COMPONENT24);
    framebuffer(
        &mut ctx,
        &[(gl::COLOR_ATTACHMENT0, c), (gl::DEPTH_ATTACHMENT, d)],
    );
    assert_eq!(
        ctx.check_framebuffer_status(gl::FRAMEBUFFER),
        gl::FRAMEBUFFER_INCOMPLETE_MULTISAMPLE
    );
    // A texture has no samples: with a 4x renderbuffer, incomplete too.
    let tex = ctx.gen_textures(1)[0];
    ctx.bind_texture(gl::TEXTURE_2D, tex);
    ctx.tex_image_2d(
        gl::TEXTURE_2D,
        0,
        gl::DEPTH_COMPONENT as i32,
        W,
        H,
        0,
        gl::DEPTH_COMPONENT,
        gl::FLOAT,
        tessera_engine::Pixels::None,
    );
    ctx.framebuffer_texture_2d(
        gl::FRAMEBUFFER,
        gl::DEPTH_ATTACHMENT,
        gl::TEXTURE_2D,
        tex,
        0,
    );
    assert_eq!(
        ctx.check_framebuffer_status(gl::FRAMEBUFFER),
        gl::FRAMEBUFFER_INCOMPLETE_MULTISAMPLE
    );
    // Drawing into it is GL_INVALID_FRAMEBUFFER_OPERATION.
    ctx.clear(gl::COLOR_BUFFER_BIT);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidFramebufferOperation));
}

/// Vertical and horizontal edges through a pixel at fractions chosen between the sample
/// coordinates: 0, 1, 2, 3 and 4 of the 4 samples are covered.
#[test]
fn straight_edges_resolve_to_the_covered_fraction() {
    let mut ctx = Context::with_framebuffer(W as u32, H as u32, true);
    let t = targets(&mut ctx);
    ctx.color_3f(1.0, 1.0, 1.0);
    // Sample x coordinates sorted: 0.125, 0.375, 0.625, 0.875; so are the y coordinates.
    let fractions = [(0.0625, 0), (0.25, 1), (0.5, 2), (0.75, 3), (0.9375, 4)];
    for (row, &(f, _)) in fractions.iter().enumerate() {
        // Band `row`: rows 2row..2row+1, filled from x = 0 to 4 + f.
        let y = 2.0 * row as f32;
        rect(&mut ctx, 0.0, y, 4.0 + f, y + 2.0);
        // Column band: columns 20+2row.., filled from y = 20 to 24 + f.
        let x = 20.0 + 2.0 * row as f32;
        rect(&mut ctx, x, 20.0, x + 2.0, 24.0 + f);
    }
    let px = resolve(&mut ctx, &t, gl::COLOR_BUFFER_BIT);
    for (row, &(_, k)) in fractions.iter().enumerate() {
        let v = unorm8(f64::from(k) / 4.0);
        let r = 2 * row as i32;
        assert_eq!(at(&px, 4, r), [v, v, v, 255], "vertical edge, {k} samples");
        assert_eq!(at(&px, 3, r), [255; 4], "inside");
        assert_eq!(at(&px, 5, r), [0, 0, 0, 255], "outside");
        let c = 20 + 2 * row as i32;
        assert_eq!(
            at(&px, c, 24),
            [v, v, v, 255],
            "horizontal edge, {k} samples"
        );
        assert_eq!(at(&px, c, 23), [255; 4]);
        assert_eq!(at(&px, c, 25), [0, 0, 0, 255]);
    }
}

/// A triangle with edges of several slopes: every pixel of the resolved image is the
/// fraction of its samples inside the triangle.
#[test]
fn sloped_edges_resolve_to_the_covered_fraction_everywhere() {
    let mut ctx = Context::with_framebuffer(W as u32, H as u32, true);
    let t = targets(&mut ctx);
    // On the 1/64 grid (exact after snapping to 1/256); no sample lies on an edge (checked
    // by `covered_samples`).
    let v = [
        [2.296875, 1.703125],
        [29.59375, 6.203125],
        [11.09375, 30.40625],
    ];
    ctx.color_3f(1.0, 1.0, 1.0);
    triangle(&mut ctx, v);
    let px = resolve(&mut ctx, &t, gl::COLOR_BUFFER_BIT);
    let mut partial = [0usize; 5];
    for y in 0..H {
        for x in 0..W {
            let k = covered_samples(v, x, y);
            partial[k as usize] += 1;
            let c = unorm8(f64::from(k) / 4.0);
            assert_eq!(at(&px, x, y), [c, c, c, 255], "pixel {x},{y}: {k} samples");
        }
    }
    // The edges do cross pixels at every partial coverage.
    assert!(partial[1..4].iter().all(|&n| n > 3), "{partial:?}");
}

/// Two intersecting quads: red's depth rises along x, green's is constant, so red is in
/// front left of x = c. The pixel the intersection crosses takes red at the samples left of
/// c and green at the others.
#[test]
fn depth_is_tested_per_sample() {
    let mut ctx = Context::with_framebuffer(W as u32, H as u32, true);
    let t = targets(&mut ctx);
    ctx.enable(gl::DEPTH_TEST);
    // glOrtho(-1, 1) maps eye z to window depth (1 - z) / 2; red's window depth is x / W.
    let z = |depth: f32| 1.0 - 2.0 * depth;
    let bands = [(10.5f32, 0i32), (20.8, 12)];
    for &(c, y) in &bands {
        let (y0, y1) = (y as f32, y as f32 + 8.0);
        ctx.begin(gl::QUADS);
        ctx.color_3f(1.0, 0.0, 0.0);
        for (x, yy) in [(0.0, y0), (W as f32, y0), (W as f32, y1), (0.0, y1)] {
            ctx.vertex_3f(x, yy, z(x / W as f32));
        }
        ctx.color_3f(0.0, 1.0, 0.0);
        for (x, yy) in [(0.0, y0), (W as f32, y0), (W as f32, y1), (0.0, y1)] {
            ctx.vertex_3f(x, yy, z(c / W as f32));
        }
        ctx.end();
    }
    ctx.disable(gl::DEPTH_TEST);
    let px = resolve(&mut ctx, &t, gl::COLOR_BUFFER_BIT);
    for &(c, y) in &bands {
        let p = c.floor() as i32;
        let red = POSITIONS
            .iter()
            .filter(|s| f64::from(p) + s[0] < f64::from(c))
            .count();
        assert!(red > 0 && red < 4);
        let r = unorm8(red as f64 / 4.0);
        let g = unorm8((4 - red) as f64 / 4.0);
        for row in y..y + 8 {
            assert_eq!(at(&px, p, row), [r, g, 0, 255], "intersection at x = {c}");
            assert_eq!(at(&px, p - 1, row), [255, 0, 0, 255]);
            assert_eq!(at(&px, p + 1, row), [0, 255, 0, 255]);
        }
    }
}

/// A rectangle writes stencil 1 at the samples left of x = 4.5 (colour masked off); a
/// full-window blue rectangle where stencil is 1 inherits that coverage. Blitting stencil
/// resolves to sample 0 (at x 0.375: inside).
#[test]
fn stencil_is_kept_per_sample() {
    let mut ctx = Context::with_framebuffer(W as u32, H as u32, true);
    let t = targets(&mut ctx);
    ctx.enable(gl::STENCIL_TEST);
    ctx.stencil_func(gl::ALWAYS, 1, 0xff);
    ctx.stencil_op(gl::KEEP, gl::KEEP, gl::REPLACE);
    ctx.color_mask(false, false, false, false);
    rect(&mut ctx, 0.0, 0.0, 4.5, H as f32);
    ctx.color_mask(true, true, true, true);
    ctx.stencil_func(gl::EQUAL, 1, 0xff);
    ctx.stencil_op(gl::KEEP, gl::KEEP, gl::KEEP);
    ctx.color_3f(0.0, 0.0, 1.0);
    rect(&mut ctx, 0.0, 0.0, W as f32, H as f32);
    ctx.disable(gl::STENCIL_TEST);
    let px = resolve(
        &mut ctx,
        &t,
        gl::COLOR_BUFFER_BIT | gl::STENCIL_BUFFER_BIT | gl::DEPTH_BUFFER_BIT,
    );
    for y in 0..H {
        assert_eq!(at(&px, 3, y), [0, 0, 255, 255]);
        assert_eq!(at(&px, 4, y), [0, 0, unorm8(0.5), 255], "2 of 4 samples");
        assert_eq!(at(&px, 5, y), [0, 0, 0, 255]);
    }
    ctx.bind_framebuffer(gl::FRAMEBUFFER, t.resolve);
    // One row of 3 bytes, padded to GL_PACK_ALIGNMENT 4.
    let s = ctx.read_pixels(3, 0, 3, 1, gl::STENCIL_INDEX, gl::UNSIGNED_BYTE);
    assert_eq!(s[..3], [1, 1, 0]);
    assert_eq!(ctx.get_error(), None);
}

/// glClear writes every sample: after a partial edge, a clear resolves to the clear colour
/// everywhere.
#[test]
fn clear_writes_every_sample() {
    let mut ctx = Context::with_framebuffer(W as u32, H as u32, true);
    let t = targets(&mut ctx);
    ctx.color_3f(1.0, 1.0, 1.0);
    rect(&mut ctx, 0.0, 0.0, 4.5, 4.5);
    ctx.clear_color(0.2, 0.4, 0.6, 0.8);
    ctx.clear(gl::COLOR_BUFFER_BIT);
    let px = resolve(&mut ctx, &t, gl::COLOR_BUFFER_BIT);
    let c = [unorm8(0.2), unorm8(0.4), unorm8(0.6), unorm8(0.8)];
    assert!(px.iter().all(|&p| p == c));
}

/// With GL_MULTISAMPLE off every sample takes the pixel centre's coverage.
#[test]
fn multisample_off_samples_at_the_pixel_centre() {
    let mut ctx = Context::with_framebuffer(W as u32, H as u32, true);
    let t = targets(&mut ctx);
    assert!(ctx.is_enabled(gl::MULTISAMPLE));
    ctx.disable(gl::MULTISAMPLE);
    ctx.color_3f(1.0, 1.0, 1.0);
    rect(&mut ctx, 0.0, 0.0, 4.75, 2.0);
    rect(&mut ctx, 0.0, 2.0, 4.25, 4.0);
    ctx.enable(gl::MULTISAMPLE);
    let px = resolve(&mut ctx, &t, gl::COLOR_BUFFER_BIT);
    assert_eq!(at(&px, 4, 0), [255; 4], "centre 4.5 < 4.75");
    assert_eq!(at(&px, 4, 2), [0, 0, 0, 255], "centre 4.5 > 4.25");
}

/// glSampleCoverage keeps round(value * 4) of the 4 samples (inverted: the others), so a
/// full-window rectangle resolves to that fraction; Mesa's llvmpipe gives the same values.
#[test]
fn sample_coverage_selects_a_fraction_of_the_samples() {
    let mut ctx = Context::with_framebuffer(W as u32, H as u32, true);
    let t = targets(&mut ctx);
    for invert in [false, true] {
        for (value, k) in [(0.0, 0), (0.25, 1), (0.5, 2), (0.75, 3), (1.0, 4)] {
            ctx.clear(gl::COLOR_BUFFER_BIT);
            ctx.enable(gl::SAMPLE_COVERAGE);
            ctx.sample_coverage(value, invert);
            ctx.color_3f(1.0, 1.0, 1.0);
            rect(&mut ctx, 0.0, 0.0, W as f32, H as f32);
            ctx.disable(gl::SAMPLE_COVERAGE);
            let px = resolve(&mut ctx, &t, gl::COLOR_BUFFER_BIT);
            let k = if invert { 4 - k } else { k };
            let c = unorm8(f64::from(k) / 4.0);
            assert!(
                px.iter().all(|&p| p == [c, c, c, 255]),
                "value {value} invert {invert}: {:?}",
                px[0]
            );
        }
    }
}

/// GL_SAMPLE_ALPHA_TO_COVERAGE covers k of the 4 samples for alpha k / 4 (the covered ones
/// keep the fragment's alpha, the others the clear value 1); GL_SAMPLE_ALPHA_TO_ONE then
/// stores alpha 1. Mesa's llvmpipe gives the same values (osmesa/tests/c/msaa.c).
#[test]
fn alpha_to_coverage_and_to_one() {
    let mut ctx = Context::with_framebuffer(W as u32, H as u32, true);
    let t = targets(&mut ctx);
    for one in [false, true] {
        for k in 0..=4 {
            let alpha = k as f32 / 4.0;
            ctx.clear(gl::COLOR_BUFFER_BIT);
            ctx.enable(gl::SAMPLE_ALPHA_TO_COVERAGE);
            if one {
                ctx.enable(gl::SAMPLE_ALPHA_TO_ONE);
            }
            ctx.color_4f(1.0, 1.0, 1.0, alpha);
            rect(&mut ctx, 0.0, 0.0, W as f32, H as f32);
            ctx.disable(gl::SAMPLE_ALPHA_TO_COVERAGE);
            ctx.disable(gl::SAMPLE_ALPHA_TO_ONE);
            let px = resolve(&mut ctx, &t, gl::COLOR_BUFFER_BIT);
            let c = unorm8(f64::from(k) / 4.0);
            let stored_alpha = if one { 1.0 } else { f64::from(alpha) };
            // The samples hold 8-bit values; the resolve averages those.
            let sample_alpha = f64::from(unorm8(stored_alpha)) / 255.0;
            let a = unorm8((f64::from(k) * sample_alpha + f64::from(4 - k)) / 4.0);
            assert!(
                px.iter().all(|&p| p == [c, c, c, a]),
                "alpha {alpha} to one {one}: {:?}",
                px[0]
            );
        }
    }
    // On a single-sample framebuffer the multisample operations do nothing.
    ctx.bind_framebuffer(gl::FRAMEBUFFER, t.resolve);
    ctx.clear(gl::COLOR_BUFFER_BIT);
    ctx.enable(gl::SAMPLE_ALPHA_TO_COVERAGE);
    ctx.color_4f(1.0, 1.0, 1.0, 0.0);
    rect(&mut ctx, 0.0, 0.0, W as f32, H as f32);
    ctx.disable(gl::SAMPLE_ALPHA_TO_COVERAGE);
    let p = ctx.read_pixels(0, 0, 1, 1, gl::RGBA, gl::UNSIGNED_BYTE);
    assert_eq!(p, vec![255, 255, 255, 0]);
}

/// GL 2.1 section 4.1.7: with sample buffers, an occlusion query counts covered samples.
#[test]
fn occlusion_queries_count_samples() {
    let mut ctx = Context::with_framebuffer(W as u32, H as u32, true);
    let _t = targets(&mut ctx);
    let q = ctx.gen_queries(1)[0];
    ctx.begin_query(gl::SAMPLES_PASSED, q);
    // 4 x 2 whole pixels and a column of 2 pixels with 2 samples each.
    rect(&mut ctx, 0.0, 0.0, 4.5, 2.0);
    ctx.end_query(gl::SAMPLES_PASSED);
    assert_eq!(
        ctx.get_query_object_uiv(q, gl::QUERY_RESULT),
        Some(8 * 4 + 2 * 2)
    );
}

/// The planes survive a flush into the renderbuffer and a reload by another framebuffer
/// object that shares the image.
#[test]
fn samples_survive_a_flush_and_a_second_framebuffer() {
    let mut ctx = Context::with_framebuffer(W as u32, H as u32, true);
    let t = targets(&mut ctx);
    ctx.color_3f(1.0, 1.0, 1.0);
    rect(&mut ctx, 0.0, 0.0, 4.25, 4.0);
    // A second object holding the same colour image: the first one's rendering is flushed
    // into the renderbuffer's planes and loaded into the second one's shadow.
    let other = framebuffer(&mut ctx, &[(gl::COLOR_ATTACHMENT0, t.ms_color)]);
    ctx.bind_framebuffer(gl::READ_FRAMEBUFFER, other);
    ctx.bind_framebuffer(gl::DRAW_FRAMEBUFFER, t.resolve);
    ctx.blit_framebuffer(0, 0, W, H, 0, 0, W, H, gl::COLOR_BUFFER_BIT, gl::NEAREST);
    assert_eq!(ctx.get_error(), None);
    ctx.bind_framebuffer(gl::FRAMEBUFFER, t.resolve);
    let p = ctx.read_pixels(3, 0, 3, 1, gl::RGBA, gl::UNSIGNED_BYTE);
    let q = unorm8(0.25);
    assert_eq!(p, vec![255, 255, 255, 255, q, q, q, 255, 0, 0, 0, 255]);
}

/// A resolve into the surface, moved and mirrored resolves (same size: accepted, as Mesa
/// accepts them).
#[test]
fn resolves_into_the_surface_moved_and_mirrored() {
    let mut ctx = Context::with_framebuffer(W as u32, H as u32, true);
    let t = targets(&mut ctx);
    ctx.color_3f(1.0, 1.0, 1.0);
    rect(&mut ctx, 0.0, 0.0, 4.25, 8.0);
    ctx.bind_framebuffer(gl::READ_FRAMEBUFFER, t.ms);
    ctx.bind_framebuffer(gl::DRAW_FRAMEBUFFER, 0);
    ctx.blit_framebuffer(0, 0, W, H, 0, 0, W, H, gl::COLOR_BUFFER_BIT, gl::NEAREST);
    // Rows 0..8 mirrored in x into x 8..16 at y 16..24: source column c lands at 15 - c.
    ctx.blit_framebuffer(0, 0, 8, 8, 16, 16, 8, 24, gl::COLOR_BUFFER_BIT, gl::NEAREST);
    assert_eq!(ctx.get_error(), None);
    let q = unorm8(0.25);
    let surface = ctx.read_pixels_rgba8(0, 0, W as u32, H as u32);
    let px = |x: usize, y: usize| &surface[(y * W as usize + x) * 4..][..4];
    assert_eq!(px(4, 0), [q, q, q, 255]);
    assert_eq!(px(3, 0), [255; 4]);
    assert_eq!(px(5, 0), [0, 0, 0, 255]);
    assert_eq!(px(11, 16), [q, q, q, 255], "source column 4");
    assert_eq!(px(12, 16), [255; 4], "source column 3");
    assert_eq!(px(10, 16), [0, 0, 0, 255], "source column 5");
}

#[test]
fn errors_of_reading_and_blitting() {
    let mut ctx = Context::with_framebuffer(W as u32, H as u32, true);
    let t = targets(&mut ctx);
    // Reading a multisample framebuffer: INVALID_OPERATION (ARB_framebuffer_object 4.3).
    assert!(ctx
        .read_pixels(0, 0, 1, 1, gl::RGBA, gl::UNSIGNED_BYTE)
        .is_empty());
    assert_eq!(ctx.get_error(), Some(GlError::InvalidOperation));
    let tex = ctx.gen_textures(1)[0];
    ctx.bind_texture(gl::TEXTURE_2D, tex);
    ctx.copy_tex_image_2d(gl::TEXTURE_2D, 0, gl::RGBA8, 0, 0, 4, 4, 0);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidOperation));
    ctx.copy_pixels(0, 0, 4, 4, gl::COLOR);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidOperation));

    ctx.bind_framebuffer(gl::READ_FRAMEBUFFER, t.ms);
    ctx.bind_framebuffer(gl::DRAW_FRAMEBUFFER, t.resolve);
    // A scaled resolve.
    ctx.blit_framebuffer(
        0,
        0,
        W,
        H,
        0,
        0,
        W / 2,
        H / 2,
        gl::COLOR_BUFFER_BIT,
        gl::NEAREST,
    );
    assert_eq!(ctx.get_error(), Some(GlError::InvalidOperation));
    // LINEAR on an unscaled resolve is fine.
    ctx.blit_framebuffer(0, 0, W, H, 0, 0, W, H, gl::COLOR_BUFFER_BIT, gl::LINEAR);
    assert_eq!(ctx.get_error(), None);
    // Into a multisample framebuffer: ARB_framebuffer_object's INVALID_OPERATION.
    ctx.bind_framebuffer(gl::READ_FRAMEBUFFER, t.resolve);
    ctx.bind_framebuffer(gl::DRAW_FRAMEBUFFER, t.ms);
    ctx.blit_framebuffer(0, 0, W, H, 0, 0, W, H, gl::COLOR_BUFFER_BIT, gl::NEAREST);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidOperation));
}

/// GL 2.1 sections 3.3.3 and 3.4.4: with GL_MULTISAMPLE on and sample buffers, points and
/// lines are antialiased by the samples and GL_POINT_SMOOTH/GL_LINE_SMOOTH are ignored: the
/// smooth and aliased renderings resolve to the same image (and differ from the
/// single-sample smooth one, whose coverage goes into alpha).
#[test]
fn smooth_points_and_lines_are_ignored_under_multisampling() {
    let mut ctx = Context::with_framebuffer(W as u32, H as u32, true);
    let t = targets(&mut ctx);
    let draw = |ctx: &mut Context, smooth: bool| {
        for cap in [gl::POINT_SMOOTH, gl::LINE_SMOOTH] {
            if smooth {
                ctx.enable(cap);
            } else {
                ctx.disable(cap);
            }
        }
        ctx.clear(gl::COLOR_BUFFER_BIT);
        ctx.color_3f(1.0, 1.0, 1.0);
        ctx.point_size(5.0);
        ctx.begin(gl::POINTS);
        ctx.vertex_2f(8.3, 8.6);
        ctx.end();
        ctx.begin(gl::LINES);
        ctx.vertex_2f(2.2, 20.1);
        ctx.vertex_2f(29.7, 27.4);
        ctx.end();
    };
    draw(&mut ctx, true);
    let smooth = resolve(&mut ctx, &t, gl::COLOR_BUFFER_BIT);
    draw(&mut ctx, false);
    let aliased = resolve(&mut ctx, &t, gl::COLOR_BUFFER_BIT);
    assert_eq!(smooth, aliased);
    // Partial coverage at the edges: some resolved pixel is neither black nor white.
    assert!(aliased.iter().any(|p| p[0] != 0 && p[0] != 255));
}

/// glDrawPixels writes every sample of its pixels (resolving to the pixel's colour), less
/// those glSampleCoverage or alpha to coverage masks.
#[test]
fn pixel_rectangles_cover_every_sample() {
    let mut ctx = Context::with_framebuffer(W as u32, H as u32, true);
    let t = targets(&mut ctx);
    let white = vec![255u8; 4 * 4 * 4];
    ctx.raster_pos_2f(2.0, 2.0);
    ctx.draw_pixels(4, 4, gl::RGBA, gl::UNSIGNED_BYTE, &white);
    ctx.enable(gl::SAMPLE_COVERAGE);
    ctx.sample_coverage(0.5, false);
    ctx.raster_pos_2f(10.0, 2.0);
    ctx.draw_pixels(4, 4, gl::RGBA, gl::UNSIGNED_BYTE, &white);
    ctx.disable(gl::SAMPLE_COVERAGE);
    // Alpha 0.75 under alpha to coverage and to one: 3 of 4 samples, alpha 1.
    ctx.enable(gl::SAMPLE_ALPHA_TO_COVERAGE);
    ctx.enable(gl::SAMPLE_ALPHA_TO_ONE);
    let translucent: Vec<u8> = [255, 255, 255, 191].repeat(16);
    ctx.raster_pos_2f(18.0, 2.0);
    ctx.draw_pixels(4, 4, gl::RGBA, gl::UNSIGNED_BYTE, &translucent);
    ctx.disable(gl::SAMPLE_ALPHA_TO_COVERAGE);
    ctx.disable(gl::SAMPLE_ALPHA_TO_ONE);
    assert_eq!(ctx.get_error(), None);
    let px = resolve(&mut ctx, &t, gl::COLOR_BUFFER_BIT);
    assert_eq!(at(&px, 3, 3), [255; 4]);
    let h = unorm8(0.5);
    assert_eq!(at(&px, 11, 3), [h, h, h, 255], "2 of 4 samples");
    assert_eq!(at(&px, 7, 3), [0, 0, 0, 255]);
    let q = unorm8(0.75);
    assert_eq!(at(&px, 19, 3), [q, q, q, 255], "3 of 4 samples");
}
