//! Rendering through the whole pipeline (engine, JIT, rasterizer) into the context's own
//! framebuffer, checked against values computed by hand from the GL 2.1 specification:
//! coverage from the pixel-centre rule, colours from barycentric interpolation, depth from
//! the viewport transform, blending and clipping from their equations.

mod common;

use common::program;
use tessera_engine::{gl, ClientArray, Context, GlError, Pointer};

const W: u32 = 64;

fn ctx() -> Context {
    Context::with_framebuffer(W, W, true)
}

/// RGBA of window pixel (x, y).
fn px(ctx: &Context, x: u32, y: u32) -> [u8; 4] {
    let v = ctx.read_pixels_rgba8(x, y, 1, 1);
    [v[0], v[1], v[2], v[3]]
}

/// Window pixels whose colour is not `bg`.
fn covered(ctx: &Context, bg: [u8; 4]) -> Vec<(u32, u32)> {
    let all = ctx.read_pixels_rgba8(0, 0, W, W);
    let mut out = Vec::new();
    for y in 0..W {
        for x in 0..W {
            let i = ((y * W + x) * 4) as usize;
            if all[i..i + 4] != bg {
                out.push((x, y));
            }
        }
    }
    out
}

fn unorm8(v: f64) -> u8 {
    (v.clamp(0.0, 1.0) * 255.0).round() as u8
}

#[test]
fn smoke_triangle() {
    let mut ctx = ctx();
    ctx.clear_color(0.0, 0.0, 0.0, 1.0);
    ctx.clear(gl::COLOR_BUFFER_BIT | gl::DEPTH_BUFFER_BIT);
    ctx.color_3f(1.0, 0.0, 0.0);
    ctx.begin(gl::TRIANGLES);
    ctx.vertex_2f(-1.0, -1.0);
    ctx.vertex_2f(1.0, -1.0);
    ctx.vertex_2f(-1.0, 1.0);
    ctx.end();
    assert_eq!(ctx.get_error(), None, "{:?}", ctx.last_draw_failure());
    assert_eq!(ctx.last_draw_failure(), None);
    assert_eq!(px(&ctx, 10, 10), [255, 0, 0, 255]);
    assert_eq!(px(&ctx, 50, 50), [0, 0, 0, 255]);
}
