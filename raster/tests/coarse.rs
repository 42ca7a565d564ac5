//! Coarse shading (`FragmentKernel::coarse`): constant and linear programs against analytic
//! images, coverage and the depth test per pixel, and the states that keep full rate.

mod common;
use common::*;
use tessera_raster::limits::COARSE_PIXEL;
use tessera_raster::pipeline_state::*;
use tessera_raster::{DrawStats, Framebuffer, Renderer};

const W: u32 = 96;
const H: u32 = 64;

/// Draws `s` on a cleared RGBA8 + D24 target, with coarse shading on or off.
fn render(s: &mut Scene, coarse: bool, depth_first: Option<&Scene>) -> (Framebuffer, DrawStats) {
    let r = Renderer::new(1).unwrap();
    let mut fb = rgba8_fb(W, H);
    fb.clear_color(0, [0.0; 4], [true; 4], None);
    fb.clear_depth(1.0, None);
    if let Some(first) = depth_first {
        first.draw_on(&r, &mut fb).unwrap();
    }
    s.coarse = coarse;
    let stats = s.draw_on(&r, &mut fb).unwrap();
    (fb, stats)
}

fn pixels(fb: &Framebuffer) -> Vec<u8> {
    fb.read_rgba8(0, Rect::new(0, 0, W as i32, H as i32))
        .unwrap()
}

/// Two triangles covering the viewport, with attributes per corner (x, y in [-1, 1]).
fn quad(fs: FsFn, z: impl Fn(f32, f32) -> f32, attrs: impl Fn(f32, f32) -> Vec<f32>) -> Scene {
    let n = attrs(0.0, 0.0).len() as u32;
    let mut s = Scene::new(PrimitiveMode::TriangleStrip, n, W, H, fs);
    for (x, y) in [(-1.0, -1.0), (1.0, -1.0), (-1.0, 1.0), (1.0, 1.0)] {
        s.vertex_clip([x, y, z(x, y), 1.0], &attrs(x, y));
    }
    s
}

/// A triangle with edges at odd sub-pixel positions, in a constant colour.
fn odd_triangle(z: f64) -> Scene {
    let mut s = Scene::new(PrimitiveMode::Triangles, 0, W, H, fs_uniform);
    for (x, y) in [(3.3, 2.7), (91.1, 9.45), (40.6, 61.2)] {
        s.vertex_window(W, H, x, y, z, 1.0, &[]);
    }
    s.uniforms[..4].copy_from_slice(&[0.2, 0.6, 0.8, 1.0]);
    s.state.depth = Some(DepthState {
        func: CompareFunc::Less,
        write: true,
    });
    s
}

#[test]
fn constant_colour_keeps_exact_coverage_in_fewer_calls() {
    let mut s = odd_triangle(0.0);
    let (fine, fine_stats) = render(&mut s, false, None);
    let (coarse, coarse_stats) = render(&mut s, true, None);
    // Coverage is per pixel: every pixel, edges included, is the precise image's.
    assert_eq!(pixels(&coarse), pixels(&fine));
    assert_eq!(coarse_stats.fragments, fine_stats.fragments);
    // The analytic colour (unorm8 of 0.2, 0.6, 0.8, 1) wherever the triangle covers.
    let want = [51u8, 153, 204, 255];
    let covered = pixels(&coarse)
        .chunks_exact(4)
        .filter(|p| **p == want)
        .count();
    assert_eq!(covered as u64, coarse_stats.fragments);
    assert!(
        coarse_stats.fragment_calls * 3 < fine_stats.fragment_calls * 2,
        "coarse {} calls, fine {}",
        coarse_stats.fragment_calls,
        fine_stats.fragment_calls
    );
}

#[test]
fn gradient_error_is_at_most_half_a_coarse_pixel_of_gradient() {
    // Red = x / W, green = y / H in window coordinates (w = 1, so screen-linear).
    let mut s = quad(
        fs_inputs,
        |_, _| 0.0,
        |x, y| vec![(x + 1.0) / 2.0, (y + 1.0) / 2.0, 0.0, 1.0],
    );
    let (coarse, stats) = render(&mut s, true, None);
    let (fine, _) = render(&mut s, false, None);
    let (gx, gy) = (1.0 / f64::from(W), 1.0 / f64::from(H));
    // Half a coarse pixel in each direction, plus the 8-bit rounding and f32 slack.
    let bound = |g: f64, c: i32| g * f64::from(c - 1) / 2.0 + 0.5 / 255.0 + 1e-5;
    let (bx, by) = (bound(gx, COARSE_PIXEL.0), bound(gy, COARSE_PIXEL.1));
    let (mut worst, mut differ) = (0.0f64, 0);
    for (i, (p, q)) in pixels(&coarse)
        .chunks_exact(4)
        .zip(pixels(&fine).chunks_exact(4))
        .enumerate()
    {
        let (px, py) = ((i as u32 % W) as f64, (i as u32 / W) as f64);
        let (r, g) = ((px + 0.5) * gx, (py + 0.5) * gy);
        let (er, eg) = (
            (f64::from(p[0]) / 255.0 - r).abs(),
            (f64::from(p[1]) / 255.0 - g).abs(),
        );
        assert!(
            er <= bx && eg <= by,
            "pixel ({px}, {py}): {p:?} vs ({r}, {g})"
        );
        worst = worst.max(er);
        differ += usize::from(p != q);
    }
    // The coarse path ran: its image is not the full-rate one, and the calls are fewer.
    assert!(differ > (W * H / 8) as usize, "{differ} pixels differ");
    assert!(worst > 0.5 / 255.0, "largest error {worst}");
    assert!(stats.fragment_calls < u64::from(W * H / 8) * 6 / 10);
}

#[test]
fn the_depth_test_stays_per_pixel() {
    // A slanted far surface, then a flat one at window depth 0.5 that cuts through it along
    // a line that crosses coarse pixels.
    let mut first = quad(
        fs_uniform,
        |x, y| 0.37 * x + 0.53 * y + 0.013,
        |_, _| vec![],
    );
    first.uniforms[..4].copy_from_slice(&[1.0, 0.0, 0.0, 1.0]);
    first.state.depth = Some(DepthState {
        func: CompareFunc::Always,
        write: true,
    });
    let mut s = odd_triangle(0.0);
    let (fine, fine_stats) = render(&mut s, false, Some(&first));
    let (coarse, coarse_stats) = render(&mut s, true, Some(&first));
    assert_eq!(pixels(&coarse), pixels(&fine));
    let depth = |fb: &Framebuffer| fb.read_depth_d24(Rect::new(0, 0, W as i32, H as i32));
    assert_eq!(depth(&coarse), depth(&fine));
    // Both surfaces are visible, so the test decides inside coarse regions.
    let red = pixels(&fine)
        .chunks_exact(4)
        .filter(|p| p[0] == 255)
        .count();
    assert!(red > 500 && fine_stats.fragments > 500, "{red} red pixels");
    assert!(coarse_stats.fragment_calls < fine_stats.fragment_calls);
}

#[test]
fn states_outside_the_block_path_keep_full_rate() {
    let gradient = || {
        quad(
            fs_inputs,
            |_, _| 0.0,
            |x, y| vec![(x + 1.0) / 2.0, (y + 1.0) / 2.0, 0.3, 1.0],
        )
    };
    let mut blended = gradient();
    blended.state.blend = Some(additive());
    let mut masked = gradient();
    masked.state.color_mask = [true, true, false, true];
    let mut stippled = gradient();
    stippled.state.polygon_stipple = Some(std::array::from_fn(|r| 0x5a5a_a5a5 ^ r as u32));
    for (name, mut s) in [
        ("blend", blended),
        ("colour mask", masked),
        ("stipple", stippled),
    ] {
        let (fine, fine_stats) = render(&mut s, false, None);
        let (coarse, coarse_stats) = render(&mut s, true, None);
        assert_eq!(pixels(&coarse), pixels(&fine), "{name}");
        assert_eq!(coarse_stats, fine_stats, "{name}");
    }
}
