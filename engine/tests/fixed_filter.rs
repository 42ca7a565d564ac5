//! The `fixed_filter` knob reaches the sampler of a draw: a textured quad (fixed-function
//! texturing, one LINEAR RGBA8 texture stretched over the framebuffer) drawn with the knob
//! gives, pixel by pixel, the 8-bit fixed-point lerp worked out here by hand, and without it
//! GL's float lerp; the `fast` tier has the knob and `precise` does not.

use tessera_engine::{gl, Context, ContextOptions, Knobs, Pixels, Precision};

/// Framebuffer width: one row of pixels across the texture (not a multiple of 3 * 256 / 2^k,
/// so that the texel-space coordinates are not all halfway between multiples of 1/256).
const W: u32 = 250;
/// The texture: 3 texels, red 0, 255, 0 (green 10, 200, 90 for a second slope).
const TEXELS: [[u8; 4]; 3] = [[0, 10, 0, 255], [255, 200, 0, 255], [0, 90, 0, 255]];

/// Draws the quad on a fresh context set up by `setup` and returns row 0, RGBA8.
fn draw(setup: impl Fn(&mut Context)) -> Vec<u8> {
    let mut ctx = Context::with_options(ContextOptions::new(W, 1)).expect("context");
    setup(&mut ctx);
    let tex = ctx.gen_textures(1)[0];
    ctx.bind_texture(gl::TEXTURE_2D, tex);
    for (p, v) in [
        (gl::TEXTURE_MIN_FILTER, gl::LINEAR),
        (gl::TEXTURE_MAG_FILTER, gl::LINEAR),
        (gl::TEXTURE_WRAP_S, gl::CLAMP_TO_EDGE),
        (gl::TEXTURE_WRAP_T, gl::CLAMP_TO_EDGE),
    ] {
        ctx.tex_parameter_i(gl::TEXTURE_2D, p, v as i32);
    }
    let bytes: Vec<u8> = TEXELS.iter().flatten().copied().collect();
    ctx.tex_image_2d(
        gl::TEXTURE_2D,
        0,
        gl::RGBA as i32,
        3,
        1,
        0,
        gl::RGBA,
        gl::UNSIGNED_BYTE,
        Pixels::U8(&bytes),
    );
    ctx.tex_env_i(gl::TEXTURE_ENV, gl::TEXTURE_ENV_MODE, gl::REPLACE as i32);
    ctx.enable(gl::TEXTURE_2D);
    ctx.begin(gl::QUADS);
    for (x, y, s) in [
        (-1.0, -1.0, 0.0),
        (1.0, -1.0, 1.0),
        (1.0, 1.0, 1.0),
        (-1.0, 1.0, 0.0),
    ] {
        ctx.tex_coord_2f(s, 0.5);
        ctx.vertex_2f(x, y);
    }
    ctx.end();
    ctx.finish();
    assert_eq!(ctx.get_error(), None);
    ctx.read_pixels_rgba8(0, 0, W, 1)
}

/// The texel-space coordinate less 1/2 at pixel `x`, clamped as CLAMP_TO_EDGE does:
/// `s = (x + 1/2) / W` on 3 texels.
fn texel_coord(x: u32) -> f64 {
    ((x as f64 + 0.5) / W as f64 * 3.0).clamp(0.5, 2.5) - 0.5
}

/// Channel `k` at pixel `x` filtered in 8-bit fixed point (the coordinate rounded to 1/256
/// texel, then `(p (256 - w) + q w + 128) >> 8`), or `None` where the coordinate is within
/// 1/100 of a rounding tie (the interpolated coordinate may fall either side).
fn fixed(x: u32, k: usize) -> Option<u8> {
    let u = texel_coord(x) * 256.0;
    if (u - u.floor() - 0.5).abs() < 0.01 {
        return None;
    }
    let iu = u.round() as u32;
    let (i, w) = ((iu >> 8) as usize, iu & 255);
    let q = TEXELS[(i + 1).min(2)][k] as u32;
    Some(((TEXELS[i][k] as u32 * (256 - w) + q * w + 128) >> 8) as u8)
}

/// Channel `k` at pixel `x` filtered exactly, as a float in [0, 255].
fn exact(x: u32, k: usize) -> f64 {
    let u = texel_coord(x);
    let (i, a) = (u.floor() as usize, u - u.floor());
    let q = TEXELS[(i + 1).min(2)][k] as f64;
    TEXELS[i][k] as f64 * (1.0 - a) + q * a
}

#[test]
fn the_knob_filters_in_fixed_point_and_only_where_on() {
    let precise = draw(|_| {});
    let knob = draw(|c| c.set_knobs(Some(Knobs::only("fixed_filter").expect("a knob"))));
    let mut checked = 0;
    for x in 0..W {
        for k in 0..2 {
            let (p, f) = (precise[(x * 4) as usize + k], knob[(x * 4) as usize + k]);
            // The float filter, converted to 8 bits by the framebuffer.
            assert!(
                (p as f64 - exact(x, k)).abs() <= 0.5 + 1e-3,
                "precise, pixel {x} channel {k}: {p} vs {}",
                exact(x, k)
            );
            if let Some(want) = fixed(x, k) {
                assert_eq!(f, want, "fixed_filter, pixel {x} channel {k}");
                checked += 1;
            }
        }
    }
    assert!(checked > 400, "only {checked} channels away from ties");
    assert_ne!(precise, knob, "the knob changed nothing");

    // Knobs off is precise; the fast tier includes the knob, fast_math alone does not filter
    // differently (nothing in this program is a transcendental or a contractible a * b + c
    // that changes the texel weights).
    assert_eq!(draw(|c| c.set_knobs(Some(Knobs::default()))), precise);
    assert_eq!(
        draw(|c| c.set_precision(Precision::Fast)),
        draw(|c| { c.set_knobs(Some(Knobs::of(Precision::Fast))) })
    );
    assert!(Knobs::of(Precision::Fast).fixed_filter && Knobs::of(Precision::Draft).fixed_filter);
    assert!(!Knobs::of(Precision::Precise).fixed_filter);
}
