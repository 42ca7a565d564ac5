//! Rendering through the whole pipeline (engine, JIT, rasterizer) into the context's own
//! framebuffer, checked against values computed by hand from the GL 2.1 specification:
//! coverage from the pixel-centre rule, colours from barycentric interpolation, depth from
//! the viewport transform, blending and clipping from their equations.

mod common;

use common::program;
use tessera_engine::{gl, ClientArray, Context, ContextOptions, GlError, Pixels, Pointer, Threads};

const W: u32 = 64;
const BLACK: [u8; 4] = [0, 0, 0, 255];

/// A 64x64 context cleared to opaque black, depth 1, with identity matrices.
fn ctx() -> Context {
    let mut ctx = Context::with_framebuffer(W, W, true);
    ctx.clear_color(0.0, 0.0, 0.0, 1.0);
    ctx.clear(gl::COLOR_BUFFER_BIT | gl::DEPTH_BUFFER_BIT | gl::STENCIL_BUFFER_BIT);
    ctx
}

/// RGBA of window pixel (x, y).
fn px(ctx: &Context, x: u32, y: u32) -> [u8; 4] {
    let v = ctx.read_pixels_rgba8(x, y, 1, 1);
    [v[0], v[1], v[2], v[3]]
}

/// Window pixels whose colour is not `bg`.
fn covered(ctx: &Context, bg: [u8; 4]) -> Vec<(u32, u32)> {
    let all = ctx.read_pixels_rgba8(0, 0, W, W);
    (0..W * W)
        .filter(|&i| all[i as usize * 4..i as usize * 4 + 4] != bg)
        .map(|i| (i % W, i / W))
        .collect()
}

fn unorm8(v: f64) -> u8 {
    (v.clamp(0.0, 1.0) * 255.0).round() as u8
}

fn draw_ok(ctx: &mut Context) {
    assert_eq!(ctx.last_draw_failure(), None);
    assert_eq!(ctx.get_error(), None);
}

/// An axis-aligned quad in NDC at depth `z` in immediate mode.
fn quad(ctx: &mut Context, x0: f32, y0: f32, x1: f32, y1: f32, z: f32) {
    ctx.begin(gl::QUADS);
    ctx.vertex_3f(x0, y0, z);
    ctx.vertex_3f(x1, y0, z);
    ctx.vertex_3f(x1, y1, z);
    ctx.vertex_3f(x0, y1, z);
    ctx.end();
}

#[test]
fn clear_and_read_back_follow_gl_rounding_masks_and_scissor() {
    let mut ctx = ctx();
    ctx.clear_color(0.25, 0.5, 0.75, 1.0);
    ctx.clear(gl::COLOR_BUFFER_BIT);
    // round(63.75) = 64, round(127.5) = 128, round(191.25) = 191.
    assert_eq!(px(&ctx, 0, 0), [64, 128, 191, 255]);
    assert_eq!(px(&ctx, 63, 63), [64, 128, 191, 255]);
    ctx.color_mask(true, false, true, true);
    ctx.clear_color(1.0, 1.0, 0.0, 0.0);
    ctx.enable(gl::SCISSOR_TEST);
    ctx.scissor(8, 4, 16, 8);
    ctx.clear(gl::COLOR_BUFFER_BIT);
    assert_eq!(px(&ctx, 8, 4), [255, 128, 0, 0], "green masked off");
    assert_eq!(px(&ctx, 23, 11), [255, 128, 0, 0]);
    assert_eq!(px(&ctx, 24, 11), [64, 128, 191, 255], "right of the box");
    assert_eq!(px(&ctx, 8, 12), [64, 128, 191, 255], "above the box");
    // Depth and stencil clears honour the scissor box and the write masks too.
    ctx.clear_depth(0.5);
    ctx.clear_stencil(0xff);
    ctx.stencil_mask(0x0f);
    ctx.clear(gl::DEPTH_BUFFER_BIT | gl::STENCIL_BUFFER_BIT);
    assert!((ctx.read_depth(10, 5) - 0.5).abs() < 1e-7);
    assert_eq!(ctx.read_depth(0, 0), 1.0);
    assert_eq!(ctx.read_stencil(10, 5), Some(0x0f));
    assert_eq!(ctx.read_stencil(0, 0), Some(0));
    ctx.depth_mask(false);
    ctx.clear_depth(0.0);
    ctx.clear(gl::DEPTH_BUFFER_BIT);
    assert!((ctx.read_depth(10, 5) - 0.5).abs() < 1e-7, "depth mask off");
    // Bad bits, and clears inside glBegin/glEnd.
    ctx.clear(0x8000_0000);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidValue));
    ctx.begin(gl::POINTS);
    ctx.clear(gl::COLOR_BUFFER_BIT);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidOperation));
    ctx.end();
}

#[test]
fn read_pixels_gl_style_and_the_image_are_bottom_up_and_top_down() {
    let mut ctx = ctx();
    ctx.enable(gl::DEPTH_TEST);
    ctx.color_3f(1.0, 0.0, 0.0);
    quad(&mut ctx, -1.0, -1.0, 1.0, 0.0, 0.0); // bottom half red
    draw_ok(&mut ctx);
    let rgb = ctx.read_pixels(0, 31, 2, 2, gl::RGB, gl::UNSIGNED_BYTE);
    assert_eq!(ctx.get_error(), None);
    // Rows padded to GL_PACK_ALIGNMENT 4: 6 bytes + 2 padding; row 31 red, row 32 black.
    assert_eq!(
        rgb,
        vec![255, 0, 0, 255, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]
    );
    let f = ctx.read_pixels(-1, 0, 2, 1, gl::RGBA, gl::FLOAT);
    let floats: Vec<f32> = f
        .chunks_exact(4)
        .map(|b| f32::from_ne_bytes([b[0], b[1], b[2], b[3]]))
        .collect();
    assert_eq!(
        floats,
        vec![0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0],
        "outside reads zero"
    );
    let d = ctx.read_pixels(5, 5, 1, 1, gl::DEPTH_COMPONENT, gl::FLOAT);
    // 0.5 stored in 24 bits is 8388608 / (2^24 - 1).
    assert_eq!(
        f32::from_ne_bytes([d[0], d[1], d[2], d[3]]),
        (8388608.0f64 / 16777215.0) as f32
    );
    assert!(ctx
        .read_pixels(0, 0, -1, 1, gl::RGBA, gl::UNSIGNED_BYTE)
        .is_empty());
    assert_eq!(ctx.get_error(), Some(GlError::InvalidValue));
    ctx.read_pixels(0, 0, 1, 1, 0x1234, gl::UNSIGNED_BYTE);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidEnum));
    let mut no_depth = Context::with_framebuffer(4, 4, false);
    no_depth.read_pixels(0, 0, 1, 1, gl::DEPTH_COMPONENT, gl::FLOAT);
    assert_eq!(no_depth.get_error(), Some(GlError::InvalidOperation));
    assert!(no_depth.read_depth(0, 0).is_nan());
    let img = ctx.image();
    assert_eq!(img.dimensions(), (W, W));
    assert_eq!(
        img.get_pixel(0, W - 1).0,
        [255, 0, 0, 255],
        "image row 0 is the top"
    );
    assert_eq!(img.get_pixel(0, 0).0, BLACK);
    let path = std::env::temp_dir().join(format!("tessera-engine-{}.png", std::process::id()));
    ctx.save_png(&path).expect("png written");
    let back = image::open(&path).expect("png read").to_rgba8();
    assert_eq!(back, img);
    let _ = std::fs::remove_file(&path);
}

#[test]
fn triangle_coverage_follows_pixel_centres_and_colours_interpolate() {
    let mut ctx = ctx();
    // Window vertices (0, 0), (64, 0), (0, 64): pixel (x, y) is inside when its centre
    // satisfies x + y + 1 < 64; the diagonal's own pixels go by the tie rule, not probed.
    ctx.begin(gl::TRIANGLES);
    ctx.color_3f(1.0, 0.0, 0.0);
    ctx.vertex_2f(-1.0, -1.0);
    ctx.color_3f(0.0, 1.0, 0.0);
    ctx.vertex_2f(1.0, -1.0);
    ctx.color_3f(0.0, 0.0, 1.0);
    ctx.vertex_2f(-1.0, 1.0);
    ctx.end();
    draw_ok(&mut ctx);
    let cov = covered(&ctx, BLACK);
    for y in 0..W {
        for x in 0..W {
            let s = x + y + 1;
            if s == 64 {
                continue;
            }
            assert_eq!(cov.contains(&(x, y)), s < 64, "pixel ({x}, {y})");
        }
    }
    // Screen-linear barycentrics (w = 1): green = x_c / 64, blue = y_c / 64.
    for (x, y) in [(0, 0), (10, 20), (40, 5), (3, 57), (30, 30)] {
        let (g, b) = ((x as f64 + 0.5) / 64.0, (y as f64 + 0.5) / 64.0);
        let want = [unorm8(1.0 - g - b), unorm8(g), unorm8(b), 255];
        let got = px(&ctx, x, y);
        for k in 0..4 {
            assert!(
                (got[k] as i32 - want[k] as i32).abs() <= 1,
                "({x}, {y}): {got:?} vs {want:?}"
            );
        }
    }
    // Flat shading takes the provoking (last) vertex's colour for GL_TRIANGLES.
    ctx.clear(gl::COLOR_BUFFER_BIT);
    ctx.shade_model(gl::FLAT);
    ctx.begin(gl::TRIANGLES);
    ctx.color_3f(1.0, 0.0, 0.0);
    ctx.vertex_2f(-1.0, -1.0);
    ctx.color_3f(0.0, 1.0, 0.0);
    ctx.vertex_2f(1.0, -1.0);
    ctx.color_3f(0.0, 0.0, 1.0);
    ctx.vertex_2f(-1.0, 1.0);
    ctx.end();
    draw_ok(&mut ctx);
    for (x, y) in [(0, 0), (40, 5), (3, 57)] {
        assert_eq!(px(&ctx, x, y), [0, 0, 255, 255]);
    }
}

#[test]
fn perspective_correct_interpolation_through_a_user_shader() {
    let mut ctx = ctx();
    let p = program(
        &mut ctx,
        Some(
            "varying float v; attribute float a;
              void main() { v = a; gl_Position = gl_Vertex; }",
        ),
        Some("varying float v; void main() { gl_FragColor = vec4(v, 0.0, 0.0, 1.0); }"),
    );
    ctx.use_program(p);
    let a = ctx.get_attrib_location(p, "a") as u32;
    // The left edge has w = 1, the right edge w = 3 (clip x = w keeps it at the screen's
    // right border); v is 0 on the left and 1 on the right.
    let pos = [
        -1.0f32, -1.0, 0.0, 1.0, 3.0, -3.0, 0.0, 3.0, 3.0, 3.0, 0.0, 3.0, -1.0, 1.0, 0.0, 1.0,
    ];
    ctx.vertex_pointer(4, gl::FLOAT, 0, Pointer::floats(&pos));
    ctx.enable_client_state(gl::VERTEX_ARRAY);
    ctx.vertex_attrib_pointer(
        a,
        1,
        gl::FLOAT,
        false,
        0,
        Pointer::floats(&[0.0, 1.0, 1.0, 0.0]),
    );
    ctx.enable_vertex_attrib_array(a);
    ctx.draw_arrays(gl::QUADS, 0, 4);
    draw_ok(&mut ctx);
    for x in [0u32, 16, 32, 48, 63] {
        // Screen position s in [0, 1]; v/w and 1/w are linear in s:
        // v = (s / 3) / ((1 - s) + s / 3).
        let s = (x as f64 + 0.5) / 64.0;
        let v = (s / 3.0) / ((1.0 - s) + s / 3.0);
        let got = px(&ctx, x, 20)[0] as i32;
        assert!((got - unorm8(v) as i32).abs() <= 1, "x {x}: {got} vs {v}");
    }
}

#[test]
fn depth_test_keeps_the_nearest_and_writes_window_depth() {
    for near_first in [false, true] {
        let mut ctx = ctx();
        ctx.enable(gl::DEPTH_TEST);
        let (near, far) = ((0.0, 1.0, 0.0), (1.0, 0.0, 0.0));
        let draws = if near_first { [near, far] } else { [far, near] };
        for (i, c) in draws.iter().enumerate() {
            ctx.color_3f(c.0, c.1, c.2);
            let z = if *c == near { -0.5 } else { 0.5 };
            let x0 = if i == 0 { -1.0 } else { -0.5 };
            quad(&mut ctx, x0, -1.0, 1.0, 1.0, z);
        }
        draw_ok(&mut ctx);
        assert_eq!(
            px(&ctx, 40, 40),
            [0, 255, 0, 255],
            "near quad wins (near first {near_first})"
        );
        // Window z = z_ndc / 2 + 1 / 2 with the default depth range, stored in 24 bits.
        assert!((ctx.read_depth(40, 40) - 0.25).abs() < 1e-6);
        let only = if near_first {
            [0, 255, 0, 255]
        } else {
            [255, 0, 0, 255]
        };
        assert_eq!(px(&ctx, 5, 40), only, "only the first quad covers x < 16");
    }
    // glDepthRange maps the same z elsewhere, and GL_GREATER inverts the test.
    let mut ctx = ctx();
    ctx.enable(gl::DEPTH_TEST);
    ctx.depth_range(0.2, 0.6);
    ctx.clear_depth(0.0);
    ctx.clear(gl::DEPTH_BUFFER_BIT);
    ctx.depth_func(gl::GREATER);
    ctx.color_3f(1.0, 1.0, 1.0);
    quad(&mut ctx, -1.0, -1.0, 1.0, 1.0, 0.5);
    draw_ok(&mut ctx);
    assert!((ctx.read_depth(1, 1) - (0.5 * 0.2 + 0.4) as f32).abs() < 1e-6);
    ctx.color_3f(1.0, 0.0, 0.0);
    quad(&mut ctx, -1.0, -1.0, 1.0, 1.0, 0.0);
    assert_eq!(
        px(&ctx, 1, 1),
        [255, 255, 255, 255],
        "z 0.4 is not greater than 0.5"
    );
}

#[test]
fn blending_alpha_test_and_colour_mask() {
    let mut ctx = ctx();
    ctx.clear_color(0.0, 0.0, 1.0, 1.0);
    ctx.clear(gl::COLOR_BUFFER_BIT);
    ctx.enable(gl::BLEND);
    ctx.blend_func(gl::SRC_ALPHA, gl::ONE_MINUS_SRC_ALPHA);
    ctx.color_4f(1.0, 0.0, 0.0, 0.5);
    quad(&mut ctx, -1.0, -1.0, 1.0, 1.0, 0.0);
    draw_ok(&mut ctx);
    // RGB: 0.5 * src + 0.5 * dst; alpha: 0.5 * 0.5 + 0.5 * 1.
    assert_eq!(px(&ctx, 30, 30), [128, 0, 128, 191]);
    ctx.disable(gl::BLEND);
    ctx.enable(gl::ALPHA_TEST);
    ctx.alpha_func(gl::GREATER, 0.6);
    ctx.color_4f(0.0, 1.0, 0.0, 0.5);
    quad(&mut ctx, -1.0, -1.0, 1.0, 1.0, 0.0);
    assert_eq!(
        px(&ctx, 30, 30),
        [128, 0, 128, 191],
        "alpha 0.5 fails GREATER 0.6"
    );
    ctx.alpha_func(gl::LESS, 0.6);
    ctx.color_mask(false, true, false, false);
    quad(&mut ctx, -1.0, -1.0, 1.0, 1.0, 0.0);
    draw_ok(&mut ctx);
    assert_eq!(px(&ctx, 30, 30), [128, 255, 128, 191], "only green written");
}

#[test]
fn scissor_and_stencil_limit_what_a_draw_writes() {
    let mut ctx = ctx();
    ctx.enable(gl::SCISSOR_TEST);
    ctx.scissor(10, 20, 5, 3);
    ctx.color_3f(1.0, 1.0, 1.0);
    quad(&mut ctx, -1.0, -1.0, 1.0, 1.0, 0.0);
    draw_ok(&mut ctx);
    let cov = covered(&ctx, BLACK);
    let want: Vec<(u32, u32)> = (20..23)
        .flat_map(|y| (10..15).map(move |x| (x, y)))
        .collect();
    assert_eq!(cov, want);
    // Stencil: mark the left half, then draw where stencil == 1 only.
    let mut ctx = self::ctx();
    ctx.enable(gl::STENCIL_TEST);
    ctx.stencil_func(gl::ALWAYS, 1, 0xff);
    ctx.stencil_op(gl::KEEP, gl::KEEP, gl::REPLACE);
    ctx.color_mask(false, false, false, false);
    quad(&mut ctx, -1.0, -1.0, 0.0, 1.0, 0.0);
    ctx.color_mask(true, true, true, true);
    ctx.stencil_func(gl::EQUAL, 1, 0xff);
    ctx.stencil_op(gl::KEEP, gl::KEEP, gl::KEEP);
    ctx.color_3f(0.0, 1.0, 0.0);
    quad(&mut ctx, -1.0, -1.0, 1.0, 1.0, 0.0);
    draw_ok(&mut ctx);
    assert_eq!(ctx.read_stencil(5, 5), Some(1));
    assert_eq!(ctx.read_stencil(40, 5), Some(0));
    assert_eq!(px(&ctx, 31, 9), [0, 255, 0, 255]);
    assert_eq!(px(&ctx, 32, 9), BLACK);
}

#[test]
fn culling_and_back_colours() {
    // A clockwise (back-facing) triangle.
    let cw = |ctx: &mut Context| {
        ctx.begin(gl::TRIANGLES);
        ctx.vertex_2f(-1.0, -1.0);
        ctx.vertex_2f(-1.0, 1.0);
        ctx.vertex_2f(1.0, -1.0);
        ctx.end();
    };
    let mut ctx = ctx();
    ctx.enable(gl::CULL_FACE);
    ctx.color_3f(1.0, 1.0, 1.0);
    cw(&mut ctx);
    draw_ok(&mut ctx);
    assert!(covered(&ctx, BLACK).is_empty(), "back face culled");
    ctx.cull_face(gl::FRONT);
    cw(&mut ctx);
    assert_eq!(px(&ctx, 5, 5), [255, 255, 255, 255]);

    let mut ctx = self::ctx();
    let p = program(
        &mut ctx,
        Some(
            "void main() { gl_FrontColor = vec4(1.0, 0.0, 0.0, 1.0);
                             gl_BackColor = vec4(0.0, 1.0, 0.0, 1.0);
                             gl_Position = gl_Vertex; }",
        ),
        Some("void main() { gl_FragColor = gl_Color; }"),
    );
    ctx.use_program(p);
    cw(&mut ctx);
    draw_ok(&mut ctx);
    assert_eq!(
        px(&ctx, 5, 5),
        [255, 0, 0, 255],
        "front colour without two-side"
    );
    ctx.enable(gl::VERTEX_PROGRAM_TWO_SIDE);
    cw(&mut ctx);
    draw_ok(&mut ctx);
    assert_eq!(
        px(&ctx, 5, 5),
        [0, 255, 0, 255],
        "back colour on a back face"
    );
    // gl_FrontFacing sees the same facing.
    let q = program(
        &mut ctx,
        None,
        Some(
            "void main() { gl_FragColor = gl_FrontFacing ? vec4(1.0) : vec4(0.0, 0.0, 1.0, 1.0); }",
        ),
    );
    ctx.use_program(q);
    cw(&mut ctx);
    assert_eq!(px(&ctx, 5, 5), [0, 0, 255, 255]);

    // Fixed function: two-sided lighting lights back faces with the back material.
    let mut ctx = self::ctx();
    ctx.enable(gl::LIGHTING);
    ctx.light_model_fv(gl::LIGHT_MODEL_AMBIENT, &[1.0, 1.0, 1.0, 1.0]);
    ctx.material_fv(gl::FRONT, gl::AMBIENT, &[1.0, 0.0, 0.0, 1.0]);
    ctx.material_fv(gl::BACK, gl::AMBIENT, &[0.0, 0.0, 1.0, 1.0]);
    ctx.material_fv(gl::FRONT_AND_BACK, gl::DIFFUSE, &[0.0, 0.0, 0.0, 1.0]);
    cw(&mut ctx);
    draw_ok(&mut ctx);
    assert_eq!(
        px(&ctx, 5, 5),
        [255, 0, 0, 255],
        "one-sided: front material"
    );
    ctx.light_model_i(gl::LIGHT_MODEL_TWO_SIDE, 1);
    cw(&mut ctx);
    draw_ok(&mut ctx);
    assert_eq!(px(&ctx, 5, 5), [0, 0, 255, 255], "two-sided: back material");
}

#[test]
fn user_clip_planes_for_fixed_function_and_shaders() {
    // Eye-space plane x >= 0.5 under glOrtho(-2, 2, ...): NDC x >= 0.25, so pixels whose
    // centre is at x >= 40 (0.625 * 64) are kept.
    let setup = |ctx: &mut Context| {
        ctx.matrix_mode(gl::PROJECTION);
        ctx.ortho(-2.0, 2.0, -2.0, 2.0, -1.0, 1.0);
        ctx.matrix_mode(gl::MODELVIEW);
        ctx.clip_plane(gl::CLIP_PLANE0, &[1.0, 0.0, 0.0, -0.5]);
        ctx.enable(gl::CLIP_PLANE0);
        ctx.color_3f(1.0, 1.0, 1.0);
    };
    let full = |ctx: &mut Context| quad(ctx, -2.0, -2.0, 2.0, 2.0, 0.0);
    let check = |ctx: &mut Context, what: &str| {
        draw_ok(ctx);
        let cov = covered(ctx, BLACK);
        assert_eq!(cov.len(), 24 * 64, "{what}");
        assert!(cov.iter().all(|&(x, _)| x >= 40), "{what}");
    };
    let mut ctx = ctx();
    setup(&mut ctx);
    full(&mut ctx);
    check(&mut ctx, "fixed function");

    let mut ctx = self::ctx();
    setup(&mut ctx);
    let p = program(
        &mut ctx,
        Some(
            "void main() { gl_ClipVertex = gl_ModelViewMatrix * gl_Vertex;
                             gl_Position = ftransform(); }",
        ),
        Some("void main() { gl_FragColor = vec4(1.0); }"),
    );
    ctx.use_program(p);
    full(&mut ctx);
    check(&mut ctx, "shader writing gl_ClipVertex");

    let mut ctx = self::ctx();
    setup(&mut ctx);
    let p = program(
        &mut ctx,
        Some("void main() { gl_Position = ftransform(); }"),
        Some("void main() { gl_FragColor = vec4(1.0); }"),
    );
    ctx.use_program(p);
    full(&mut ctx);
    check(
        &mut ctx,
        "shader without gl_ClipVertex (planes carried to clip space)",
    );
}

#[test]
fn points_lines_and_every_primitive_mode() {
    let mut ctx = ctx();
    ctx.point_size(5.0);
    ctx.color_3f(1.0, 1.0, 1.0);
    ctx.begin(gl::POINTS);
    ctx.vertex_2f(0.0, 0.0); // window (32, 32)
    ctx.end();
    draw_ok(&mut ctx);
    // GL 2.1 3.3.1: an odd size puts the centre at (floor(32) + 1/2, ...), so the square
    // covers centres in [30, 35): pixels 30..=34.
    let want: Vec<(u32, u32)> = (30..35)
        .flat_map(|y| (30..35).map(move |x| (x, y)))
        .collect();
    assert_eq!(covered(&ctx, BLACK), want);

    // The left half of the window as six vertices, v0..v5 = rows of the 2x3 grid
    // (x in {-1, 0}, y in {-1, 0, 1}), drawn through index lists in each mode's order.
    let pos = [
        -1.0f32, -1.0, 0.0, -1.0, -1.0, 0.0, 0.0, 0.0, -1.0, 1.0, 0.0, 1.0,
    ];
    let area = |mode: u32, order: &[u8]| -> Vec<(u32, u32)> {
        let mut ctx = self::ctx();
        ctx.vertex_pointer(2, gl::FLOAT, 0, Pointer::floats(&pos));
        ctx.enable_client_state(gl::VERTEX_ARRAY);
        ctx.color_3f(1.0, 1.0, 1.0);
        let ix = Pointer::Client(ClientArray::from_slice(order));
        ctx.draw_elements(mode, order.len() as i32, gl::UNSIGNED_BYTE, &ix);
        draw_ok(&mut ctx);
        covered(&ctx, BLACK)
    };
    let left_half = 32 * 64;
    assert_eq!(
        area(gl::TRIANGLE_STRIP, &[0, 1, 2, 3, 4, 5]).len(),
        left_half
    );
    assert_eq!(area(gl::QUAD_STRIP, &[0, 1, 2, 3, 4, 5]).len(), left_half);
    assert_eq!(area(gl::QUADS, &[0, 1, 3, 2, 2, 3, 5, 4]).len(), left_half);
    assert_eq!(area(gl::POLYGON, &[0, 1, 3, 5, 4]).len(), left_half);
    assert_eq!(area(gl::TRIANGLE_FAN, &[0, 1, 3, 5, 4]).len(), left_half);
    assert_eq!(
        area(gl::TRIANGLES, &[0, 1, 3, 0, 3, 2, 2, 3, 5, 2, 5, 4]).len(),
        left_half
    );
    // Incomplete trailing primitives are dropped: the fourth vertex of GL_TRIANGLES and
    // the seventh of GL_QUADS draw nothing more.
    assert_eq!(
        area(gl::TRIANGLES, &[0, 1, 3, 5]).len(),
        area(gl::TRIANGLES, &[0, 1, 3]).len()
    );
    assert_eq!(area(gl::QUADS, &[0, 1, 3, 2, 4, 5]).len(), 32 * 32);
    // Points: the vertices at window y = 64 are outside; the other four cover one pixel.
    assert_eq!(
        area(gl::POINTS, &[0, 1, 2, 3, 4, 5]),
        vec![(0, 0), (32, 0), (0, 32), (32, 32)]
    );

    // A line from window (4, 10.5) to (60, 10.5): GL 2.1 3.4.1 applies the diamond-exit
    // rule to the segment perturbed by (-e, -e^2), which starts inside pixel 3's diamond and
    // ends inside pixel 59's, so row 10 is covered from x = 3 to 58.
    let (y, x0, x1) = (10.5 / 32.0 - 1.0, 4.0 / 32.0 - 1.0, 60.0 / 32.0 - 1.0);
    let mut ctx = self::ctx();
    ctx.color_3f(1.0, 1.0, 1.0);
    ctx.begin(gl::LINES);
    ctx.vertex_2f(x0, y);
    ctx.vertex_2f(x1, y);
    ctx.end();
    draw_ok(&mut ctx);
    assert_eq!(
        covered(&ctx, BLACK),
        (3..59).map(|x| (x, 10)).collect::<Vec<_>>()
    );
    // A strip, a loop and separate lines over a closed square differ only in which edges they
    // draw.
    let square = [(8.5f32, 8.5f32), (40.5, 8.5), (40.5, 40.5), (8.5, 40.5)];
    let lines = |mode: u32| -> usize {
        let mut ctx = self::ctx();
        ctx.color_3f(1.0, 1.0, 1.0);
        ctx.begin(mode);
        for (x, y) in square {
            ctx.vertex_2f(x / 32.0 - 1.0, y / 32.0 - 1.0);
        }
        ctx.end();
        draw_ok(&mut ctx);
        covered(&ctx, BLACK).len()
    };
    // Each edge runs 32 pixels, from one pixel centre to another. The counts allow for joined
    // edges sharing a corner pixel and for an end pixel more or less at a free end: the strip's 3 edges 94 to 97
    // pixels, the loop's 4 edges 124 to 128, the 2 separate edges 64 to 66.
    let strip = lines(gl::LINE_STRIP);
    let lp = lines(gl::LINE_LOOP);
    let sep = lines(gl::LINES);
    assert!((3 * 32 - 2..=3 * 32 + 1).contains(&strip), "{strip}");
    assert!((4 * 32 - 4..=4 * 32).contains(&lp), "{lp}");
    assert!((2 * 32..=2 * 32 + 2).contains(&sep), "{sep}");
}

#[test]
fn draw_elements_with_every_index_type_and_source() {
    let pos = [-1.0f32, -1.0, 1.0, -1.0, 1.0, 1.0, -1.0, 1.0, 9.0, 9.0];
    let idx = [0u32, 1, 2, 0, 2, 3];
    let bytes = |ty: u32| -> Vec<u8> {
        match ty {
            gl::UNSIGNED_BYTE => idx.iter().map(|&i| i as u8).collect(),
            gl::UNSIGNED_SHORT => idx.iter().flat_map(|&i| (i as u16).to_ne_bytes()).collect(),
            _ => idx.iter().flat_map(|&i| i.to_ne_bytes()).collect(),
        }
    };
    for ty in [gl::UNSIGNED_BYTE, gl::UNSIGNED_SHORT, gl::UNSIGNED_INT] {
        for buffer in [false, true] {
            let mut ctx = ctx();
            ctx.vertex_pointer(2, gl::FLOAT, 0, Pointer::floats(&pos));
            ctx.enable_client_state(gl::VERTEX_ARRAY);
            ctx.color_3f(0.0, 0.0, 1.0);
            let ptr = if buffer {
                let b = ctx.gen_buffers(1)[0];
                ctx.bind_buffer(gl::ELEMENT_ARRAY_BUFFER, b);
                let mut data = vec![0u8; 4];
                data.extend(bytes(ty));
                ctx.buffer_data(
                    gl::ELEMENT_ARRAY_BUFFER,
                    data.len() as isize,
                    Some(&data),
                    gl::STATIC_DRAW,
                );
                Pointer::Offset(4)
            } else {
                Pointer::Client(ClientArray::from_bytes(bytes(ty)))
            };
            ctx.draw_elements(gl::TRIANGLES, 6, ty, &ptr);
            draw_ok(&mut ctx);
            assert_eq!(
                covered(&ctx, BLACK).len(),
                (W * W) as usize,
                "{ty:#x} buffer {buffer}"
            );
            // The first triangle alone is the lower-right half.
            ctx.clear(gl::COLOR_BUFFER_BIT);
            ctx.draw_range_elements(gl::TRIANGLES, 0, 2, 3, ty, &ptr);
            draw_ok(&mut ctx);
            assert_eq!(px(&ctx, 60, 3), [0, 0, 255, 255]);
            assert_eq!(px(&ctx, 3, 60), BLACK);
        }
    }
    // Sparse indices (vertex 1000 and 0..3) take the deduplicating path.
    let mut many = vec![0.0f32; 2 * 1001];
    many[..8].copy_from_slice(&pos[..8]);
    many[2000] = 1.0;
    many[2001] = 1.0;
    let mut ctx = ctx();
    ctx.vertex_pointer(2, gl::FLOAT, 0, Pointer::floats(&many));
    ctx.enable_client_state(gl::VERTEX_ARRAY);
    ctx.color_3f(1.0, 1.0, 0.0);
    let sparse = [0u32, 1, 1000, 0, 1000, 3];
    let ptr = Pointer::Client(ClientArray::from_slice(&sparse));
    ctx.draw_elements(gl::TRIANGLES, 6, gl::UNSIGNED_INT, &ptr);
    draw_ok(&mut ctx);
    assert_eq!(covered(&ctx, BLACK).len(), (W * W) as usize);
}

#[test]
fn draw_time_errors_are_recorded_and_never_panic() {
    let mut ctx = ctx();
    let pos = [0.0f32; 8];
    ctx.vertex_pointer(2, gl::FLOAT, 0, Pointer::floats(&pos));
    ctx.enable_client_state(gl::VERTEX_ARRAY);
    type Case = (Box<dyn Fn(&mut Context)>, GlError);
    let cases: Vec<Case> = vec![
        (
            Box::new(|c| c.draw_arrays(0x7777, 0, 3)),
            GlError::InvalidEnum,
        ),
        (
            Box::new(|c| c.draw_arrays(gl::TRIANGLES, 0, -1)),
            GlError::InvalidValue,
        ),
        (
            Box::new(|c| c.draw_arrays(gl::TRIANGLES, 0, 5)),
            GlError::InvalidOperation,
        ),
        (
            Box::new(|c| c.draw_elements(gl::TRIANGLES, 3, gl::FLOAT, &Pointer::floats(&[0.0; 3]))),
            GlError::InvalidEnum,
        ),
        (
            Box::new(|c| c.draw_elements(gl::TRIANGLES, 3, gl::UNSIGNED_INT, &Pointer::Offset(0))),
            GlError::InvalidOperation,
        ),
        (
            Box::new(|c| {
                let p = Pointer::Client(ClientArray::from_slice(&[0u8, 1, 9]));
                c.draw_elements(gl::TRIANGLES, 3, gl::UNSIGNED_BYTE, &p)
            }),
            GlError::InvalidOperation,
        ),
        (
            Box::new(|c| {
                let p = Pointer::Client(ClientArray::from_slice(&[0u8, 1, 2]));
                c.draw_range_elements(gl::TRIANGLES, 3, 2, 3, gl::UNSIGNED_BYTE, &p)
            }),
            GlError::InvalidValue,
        ),
    ];
    for (i, (call, want)) in cases.iter().enumerate() {
        call(&mut ctx);
        assert_eq!(ctx.get_error(), Some(*want), "case {i}");
        assert!(ctx.last_draw_failure().is_some(), "case {i}");
    }
    ctx.begin(gl::TRIANGLES);
    let r = ctx.draw_arrays_checked(gl::TRIANGLES, 0, 3);
    assert!(r.unwrap_err().contains("GL_INVALID_OPERATION"));
    ctx.end();
    assert_eq!(ctx.get_error(), Some(GlError::InvalidOperation));
    // GL 2.1 2.15.3: a program in use whose relink failed keeps its executable in use, but
    // cannot be made current again.
    let p = program(
        &mut ctx,
        None,
        Some("void main() { gl_FragColor = vec4(1.0); }"),
    );
    ctx.use_program(p);
    ctx.draw_arrays(gl::TRIANGLES, 0, 3);
    draw_ok(&mut ctx);
    let bad = ctx.create_shader(gl::FRAGMENT_SHADER);
    ctx.shader_source(bad, &["void main() { gl_FragColor = undefined; }"]);
    ctx.compile_shader(bad);
    ctx.attach_shader(p, bad);
    ctx.link_program(p);
    assert_eq!(ctx.get_program_iv(p, gl::LINK_STATUS), Some(0));
    ctx.draw_arrays(gl::TRIANGLES, 0, 3);
    draw_ok(&mut ctx);
    ctx.use_program(0);
    ctx.use_program(p);
    assert_eq!(ctx.get_error(), Some(GlError::InvalidOperation));
    // Zero counts draw nothing and raise nothing.
    ctx.use_program(0);
    ctx.draw_arrays(gl::TRIANGLES, 0, 0);
    draw_ok(&mut ctx);
}

#[test]
fn a_shader_exceeding_the_loop_budget_fails_the_checked_draw() {
    let mut ctx = ctx();
    let p = program(
        &mut ctx,
        None,
        Some(
            "uniform int n;
              void main() {
                  float c = 0.0;
                  for (int i = 0; i < n; i++) c += 0.001;
                  gl_FragColor = vec4(c);
              }",
        ),
    );
    ctx.use_program(p);
    let n = ctx.get_uniform_location(p, "n");
    ctx.uniform_1i(n, 1 << 30);
    // A tile task runs 512 blocks: 100 iterations each fit in 100 000, 2^30 do not.
    ctx.set_loop_budget(100_000);
    ctx.begin(gl::QUADS);
    ctx.end();
    let pos = [-1.0f32, -1.0, 1.0, -1.0, 1.0, 1.0, -1.0, 1.0];
    ctx.vertex_pointer(2, gl::FLOAT, 0, Pointer::floats(&pos));
    ctx.enable_client_state(gl::VERTEX_ARRAY);
    let r = ctx.draw_arrays_checked(gl::QUADS, 0, 4);
    assert_eq!(r, Err("loop iteration limit exceeded".to_string()));
    assert_eq!(ctx.get_error(), None, "GL has no error for it");
    // A short loop within the budget draws: c = 100 * 0.001.
    ctx.uniform_1i(n, 100);
    assert_eq!(ctx.draw_arrays_checked(gl::QUADS, 0, 4), Ok(()));
    assert_eq!(px(&ctx, 3, 3)[0], unorm8(0.1));
}

#[test]
fn textures_sample_and_incomplete_ones_read_black() {
    let mut ctx = ctx();
    let p = program(
        &mut ctx,
        Some("void main() { gl_TexCoord[0] = gl_MultiTexCoord0; gl_Position = gl_Vertex; }"),
        Some(
            "uniform sampler2D tex;
              void main() { gl_FragColor = texture2D(tex, gl_TexCoord[0].st); }",
        ),
    );
    ctx.use_program(p);
    let tex = ctx.gen_textures(1)[0];
    ctx.bind_texture(gl::TEXTURE_2D, tex);
    // 2x2 texels: red, green / blue, white; NEAREST.
    let texels: [u8; 16] = [
        255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 255,
    ];
    ctx.tex_image_2d(
        gl::TEXTURE_2D,
        0,
        gl::RGBA as i32,
        2,
        2,
        0,
        gl::RGBA,
        gl::UNSIGNED_BYTE,
        Pixels::U8(&texels),
    );
    let draw = |ctx: &mut Context| {
        ctx.begin(gl::QUADS);
        for (s, t) in [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)] {
            ctx.tex_coord_2f(s, t);
            ctx.vertex_2f(2.0 * s - 1.0, 2.0 * t - 1.0);
        }
        ctx.end();
    };
    draw(&mut ctx);
    draw_ok(&mut ctx);
    assert_eq!(
        px(&ctx, 5, 5),
        [0, 0, 0, 255],
        "default min filter needs mipmaps"
    );
    ctx.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_MIN_FILTER, gl::NEAREST as i32);
    ctx.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_MAG_FILTER, gl::NEAREST as i32);
    draw(&mut ctx);
    draw_ok(&mut ctx);
    assert_eq!(px(&ctx, 5, 5), [255, 0, 0, 255]);
    assert_eq!(px(&ctx, 60, 5), [0, 255, 0, 255]);
    assert_eq!(px(&ctx, 5, 60), [0, 0, 255, 255]);
    assert_eq!(px(&ctx, 60, 60), [255, 255, 255, 255]);
    // A new image replaces the sampled copy.
    let yellow = [255u8, 255, 0, 255].repeat(4);
    ctx.tex_image_2d(
        gl::TEXTURE_2D,
        0,
        gl::RGBA as i32,
        2,
        2,
        0,
        gl::RGBA,
        gl::UNSIGNED_BYTE,
        Pixels::U8(&yellow),
    );
    draw(&mut ctx);
    assert_eq!(px(&ctx, 5, 5), [255, 255, 0, 255]);
    // The sampler names unit 1, where nothing is bound.
    let loc = ctx.get_uniform_location(p, "tex");
    ctx.uniform_1i(loc, 1);
    draw(&mut ctx);
    draw_ok(&mut ctx);
    assert_eq!(px(&ctx, 5, 5), [0, 0, 0, 255]);
}

#[test]
fn switching_between_programs_and_fixed_function_in_one_frame() {
    let mut ctx = ctx();
    let p = program(
        &mut ctx,
        Some("void main() { gl_Position = ftransform(); }"),
        Some("void main() { gl_FragColor = vec4(0.0, 1.0, 0.0, 1.0); }"),
    );
    for round in 0..3 {
        ctx.use_program(0);
        ctx.color_3f(1.0, 0.0, 0.0);
        quad(&mut ctx, -1.0, -1.0, 0.0, 1.0, 0.0);
        ctx.use_program(p);
        quad(&mut ctx, 0.0, -1.0, 1.0, 1.0, 0.0);
        draw_ok(&mut ctx);
        assert_eq!(px(&ctx, 10, 10), [255, 0, 0, 255], "round {round}");
        assert_eq!(px(&ctx, 50, 10), [0, 255, 0, 255], "round {round}");
    }
}

#[test]
fn a_context_can_move_to_another_thread() {
    fn send<T: Send>(t: T) -> T {
        t
    }
    let mut ctx = send(ctx());
    let handle = std::thread::spawn(move || {
        ctx.color_3f(0.0, 1.0, 0.0);
        quad(&mut ctx, -1.0, -1.0, 1.0, 1.0, 0.0);
        ctx
    });
    let ctx = handle.join().expect("the thread drew");
    assert_eq!(px(&ctx, 1, 1), [0, 255, 0, 255]);
}

#[test]
fn threads_and_a_shared_jit_give_identical_images() {
    let render = |threads: Threads, jit: Option<std::sync::Arc<tessera_jit::Jit>>| {
        let mut ctx = Context::with_options(ContextOptions {
            threads,
            jit,
            ..ContextOptions::new(200, 150)
        })
        .expect("context");
        ctx.matrix_mode(gl::PROJECTION);
        ctx.glu_perspective(45.0, 200.0 / 150.0, 1.0, 10.0);
        ctx.matrix_mode(gl::MODELVIEW);
        ctx.translate_f(0.0, 0.0, -3.0);
        ctx.rotate_f(30.0, 1.0, 1.0, 0.0);
        ctx.enable(gl::DEPTH_TEST);
        ctx.enable(gl::LIGHTING);
        ctx.enable(gl::LIGHT0);
        ctx.clear(gl::COLOR_BUFFER_BIT | gl::DEPTH_BUFFER_BIT);
        for (n, z) in [([0.0, 0.0, 1.0], 0.5), ([0.0, 0.0, -1.0], -0.5)] {
            ctx.begin(gl::QUADS);
            ctx.normal_3f(n[0], n[1], n[2]);
            for (x, y) in [(-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)] {
                ctx.vertex_3f(x, y, z);
            }
            ctx.end();
        }
        assert_eq!(ctx.last_draw_failure(), None);
        ctx.image()
    };
    let jit = std::sync::Arc::new(tessera_jit::Jit::new(Default::default()).expect("jit"));
    let a = render(Threads::Caller, None);
    let b = render(Threads::Own(3), Some(jit.clone()));
    let c = render(Threads::Own(1), Some(jit.clone()));
    assert!(a == b && b == c);
    assert!(
        a.pixels().any(|p| p.0 != [0, 0, 0, 0]),
        "something was drawn"
    );
    // The first compile of each context goes through the JIT's single-pass twin (tier-up).
    let twin = jit.single_pass().expect("the single-pass twin");
    assert!(
        jit.cache_stats().hits + twin.cache_stats().hits >= 1,
        "the second context reused the first's kernels"
    );
}

/// Tier-up: a program's first kernels come from the JIT's single-pass twin; once it has
/// shaded 20,000 blocks the next draw recompiles it with the backtracking JIT. Both give the
/// same image (the kernels compute the same values; only the register allocation differs).
#[test]
fn programs_tier_up_to_the_full_allocator_with_the_same_image() {
    let jit = std::sync::Arc::new(tessera_jit::Jit::new(Default::default()).expect("jit"));
    let mut ctx = Context::with_options(ContextOptions {
        jit: Some(jit.clone()),
        ..ContextOptions::new(512, 512)
    })
    .expect("context");
    let p = program(
        &mut ctx,
        Some("varying vec2 v; void main() { v = gl_Vertex.xy; gl_Position = gl_Vertex; }"),
        Some(
            "varying vec2 v; void main() {
               gl_FragColor = vec4(fract(v * 7.3), pow(abs(v.x * v.y), 0.3), 1.0); }",
        ),
    );
    ctx.use_program(p);
    let twin = jit.single_pass().expect("the single-pass twin");
    let frame = |ctx: &mut Context| {
        ctx.clear(gl::COLOR_BUFFER_BIT);
        // 512x512 pixels are 32,768 blocks: one draw crosses the threshold.
        quad(ctx, -1.0, -1.0, 1.0, 1.0, 0.0);
        draw_ok(ctx);
        ctx.image()
    };
    let quick = frame(&mut ctx);
    assert_eq!(
        (twin.cache_stats().misses, jit.cache_stats().misses),
        (1, 0)
    );
    let full = frame(&mut ctx);
    assert_eq!(
        (twin.cache_stats().misses, jit.cache_stats().misses),
        (1, 1)
    );
    let again = frame(&mut ctx);
    assert_eq!(jit.cache_stats().misses, 1, "no compile after the tier-up");
    assert!(
        quick == full && full == again,
        "the tiers drew different images"
    );
    assert!(quick.pixels().any(|p| p.0[0] != 0), "something was drawn");
}

/// Compiling ahead: `glLinkProgram` starts what the first draw would compile (the single-pass
/// twin's kernels) on a background thread, so that draw takes them from the JIT's cache, which
/// counts one compile and one hit; without the option the draw compiles and nothing hits.
/// Both draw the same image.
#[test]
fn linking_compiles_ahead_for_the_first_draw() {
    let render = |ahead: bool| {
        let jit = std::sync::Arc::new(tessera_jit::Jit::new(Default::default()).expect("jit"));
        let twin = jit.single_pass().expect("the single-pass twin");
        let mut ctx = Context::with_options(ContextOptions {
            jit: Some(jit.clone()),
            compile_ahead: ahead,
            ..ContextOptions::new(64, 64)
        })
        .expect("context");
        let p = program(
            &mut ctx,
            Some("varying vec2 v; void main() { v = gl_Vertex.xy; gl_Position = gl_Vertex; }"),
            Some("varying vec2 v; void main() { gl_FragColor = vec4(fract(v * 3.7), 0.25, 1.0); }"),
        );
        if ahead {
            // The compile counts as a miss when it starts; waiting for that (not for its
            // end) makes the draw below meet it in flight or finished, a hit either way.
            let deadline = std::time::Instant::now() + std::time::Duration::from_secs(60);
            while twin.cache_stats().misses == 0 {
                assert!(
                    std::time::Instant::now() < deadline,
                    "no compile started at link"
                );
                std::thread::sleep(std::time::Duration::from_millis(1));
            }
        }
        ctx.use_program(p);
        ctx.clear(gl::COLOR_BUFFER_BIT);
        quad(&mut ctx, -1.0, -1.0, 1.0, 1.0, 0.0);
        draw_ok(&mut ctx);
        let s = twin.cache_stats();
        (ctx.image(), s.misses, s.hits)
    };
    let (ahead, misses, hits) = render(true);
    assert_eq!((misses, hits), (1, 1), "the draw found the link's compile");
    let (at_draw, misses, hits) = render(false);
    assert_eq!((misses, hits), (1, 0), "the draw compiled");
    assert!(ahead == at_draw, "compiling ahead changed the image");
    assert!(ahead.pixels().any(|p| p.0[0] != 0), "something was drawn");
}
