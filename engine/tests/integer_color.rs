//! The `integer_color` knob reaches the rasterizer: `GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA`
//! blending of 64 source colours (fixed function, so the fragment colour is the `glColor`
//! value exactly) over a cleared 8x8 RGBA8 target, against GL's formula in f64: within 1/255
//! with no knob (the precise f32 path), within the knob's 2/255 with it, and the two differ
//! somewhere (so the knob changed the path). The precise tier without an override is the
//! no-knob image, byte for byte.

use tessera_engine::{gl, Context, ContextOptions, Knobs};

const W: i32 = 8;
const DST: [f32; 4] = [0.3, 0.6, 0.9, 0.5];

/// Pixel (3, 5) after blending `src` over the cleared target.
fn blend_one(ctx: &mut Context, src: [f32; 4]) -> [u8; 4] {
    ctx.clear_color(DST[0], DST[1], DST[2], DST[3]);
    ctx.clear(gl::COLOR_BUFFER_BIT);
    ctx.enable(gl::BLEND);
    ctx.blend_func(gl::SRC_ALPHA, gl::ONE_MINUS_SRC_ALPHA);
    ctx.color_4f(src[0], src[1], src[2], src[3]);
    ctx.begin(gl::QUADS);
    for (x, y) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
        ctx.vertex_2f(x, y);
    }
    ctx.end();
    assert_eq!(ctx.last_draw_failure(), None);
    assert_eq!(ctx.get_error(), None);
    let b = ctx.read_pixels(3, 5, 1, 1, gl::RGBA, gl::UNSIGNED_BYTE);
    [b[0], b[1], b[2], b[3]]
}

/// `round(255 * (s * a + d * (1 - a)))` in f64, `d` the stored (unorm8) clear colour.
fn reference(src: [f32; 4]) -> [i32; 4] {
    let a = f64::from(src[3]);
    std::array::from_fn(|k| {
        let d = (f64::from(DST[k]) * 255.0).round() / 255.0;
        let v = f64::from(src[k]) * a + d * (1.0 - a);
        (v.clamp(0.0, 1.0) * 255.0).round() as i32
    })
}

fn colours() -> Vec<[f32; 4]> {
    (0..64)
        .map(|i| {
            let f = |m: u32| ((i * m + 7) % 97) as f32 / 96.37;
            [f(13), f(29), f(41), f(53).min(1.0)]
        })
        .collect()
}

fn render(knobs: Option<Knobs>) -> Vec<[u8; 4]> {
    let mut ctx = Context::with_options(ContextOptions::new(W as u32, W as u32)).expect("context");
    ctx.set_knobs(knobs);
    colours()
        .into_iter()
        .map(|c| blend_one(&mut ctx, c))
        .collect()
}

#[test]
fn integer_color_blends_within_its_bound_and_precise_is_unchanged() {
    let default = render(None);
    let precise = render(Some(Knobs::default()));
    let integer = render(Knobs::only("integer_color"));
    assert_eq!(default, precise);
    let mut differ = 0;
    for (i, c) in colours().into_iter().enumerate() {
        let want = reference(c);
        for k in 0..4 {
            let (p, q) = (i32::from(precise[i][k]), i32::from(integer[i][k]));
            assert!(
                (p - want[k]).abs() <= 1,
                "precise {c:?} channel {k}: {p} vs {}",
                want[k]
            );
            assert!(
                (q - want[k]).abs() <= 2,
                "integer {c:?} channel {k}: {q} vs {}",
                want[k]
            );
            differ += usize::from(p != q);
        }
    }
    assert!(differ > 0, "the knob changed nothing");
}
