//! Per-fragment operations, shading modes, points, lines and error reporting, each against
//! the GL 2.1 specification's formulas.

mod common;
use common::*;
use tessera_raster::framebuffer::{depth_to_d24, unorm8};
use tessera_raster::pipeline_state::*;
use tessera_raster::{ColorFormat, DepthFormat, DrawError, FragInput, Framebuffer, Renderer};
use tessera_testkit::Rng;

/// A strip covering the whole viewport at NDC depth `z`, with per-vertex attributes.
fn fullscreen(fs: FsFn, w: u32, h: u32, z: f32, attrs: &[f32]) -> Scene {
    let mut s = Scene::new(PrimitiveMode::TriangleStrip, attrs.len() as u32, w, h, fs);
    for (x, y) in [(-1.0, -1.0), (1.0, -1.0), (-1.0, 1.0), (1.0, 1.0)] {
        s.vertex_clip([x, y, z, 1.0], attrs);
    }
    s
}

fn uniform_scene(w: u32, h: u32, z: f32, color: [f32; 4]) -> Scene {
    let mut s = fullscreen(fs_uniform, w, h, z, &[]);
    s.uniforms[..4].copy_from_slice(&color);
    s
}

const FACTORS: [BlendFactor; 15] = [
    BlendFactor::Zero,
    BlendFactor::One,
    BlendFactor::SrcColor,
    BlendFactor::OneMinusSrcColor,
    BlendFactor::DstColor,
    BlendFactor::OneMinusDstColor,
    BlendFactor::SrcAlpha,
    BlendFactor::OneMinusSrcAlpha,
    BlendFactor::DstAlpha,
    BlendFactor::OneMinusDstAlpha,
    BlendFactor::ConstantColor,
    BlendFactor::OneMinusConstantColor,
    BlendFactor::ConstantAlpha,
    BlendFactor::OneMinusConstantAlpha,
    BlendFactor::SrcAlphaSaturate,
];

/// GL 2.1 table 4.2, in f64, for channel `k` (3 = alpha).
fn spec_factor(f: BlendFactor, k: usize, s: [f64; 4], d: [f64; 4], c: [f64; 4]) -> f64 {
    use BlendFactor::*;
    match f {
        Zero => 0.0,
        One => 1.0,
        SrcColor => s[k],
        OneMinusSrcColor => 1.0 - s[k],
        DstColor => d[k],
        OneMinusDstColor => 1.0 - d[k],
        SrcAlpha => s[3],
        OneMinusSrcAlpha => 1.0 - s[3],
        DstAlpha => d[3],
        OneMinusDstAlpha => 1.0 - d[3],
        ConstantColor => c[k],
        OneMinusConstantColor => 1.0 - c[k],
        ConstantAlpha => c[3],
        OneMinusConstantAlpha => 1.0 - c[3],
        SrcAlphaSaturate if k == 3 => 1.0,
        SrcAlphaSaturate => s[3].min(1.0 - d[3]),
    }
}

fn spec_equation(e: BlendEquation, s: f64, sf: f64, d: f64, df: f64) -> f64 {
    match e {
        BlendEquation::Add => s * sf + d * df,
        BlendEquation::Subtract => s * sf - d * df,
        BlendEquation::ReverseSubtract => d * df - s * sf,
        BlendEquation::Min => s.min(d),
        BlendEquation::Max => s.max(d),
    }
}

#[test]
fn blending_matches_the_spec_for_every_factor_and_equation() {
    blend_every_factor_pair(false, 1);
}

/// The `integer_color` knob: the same draws blended in unorm8, within its documented
/// 2/255 of the exact formula.
#[test]
fn integer_blending_is_within_its_bound_for_every_factor_and_equation() {
    blend_every_factor_pair(true, 2);
}

/// Every source and destination RGB factor pair (random alpha factors and equations) on a
/// 4x2 target (one whole block), blended with `integer_color` as given: each channel
/// within `tolerance` of GL's formula in f64.
fn blend_every_factor_pair(integer_color: bool, tolerance: i32) {
    let r = Renderer::new(1).unwrap();
    let equations = [
        BlendEquation::Add,
        BlendEquation::Subtract,
        BlendEquation::ReverseSubtract,
        BlendEquation::Min,
        BlendEquation::Max,
    ];
    // The source exceeds [0, 1] to check that RGBA8 targets clamp it before blending.
    let src = [0.8f32, 1.4, -0.2, 0.35];
    let dst = [0.2f32, 0.6, 0.9, 0.7];
    let constant = [0.3f32, 0.5, 1.7, 0.6];
    let mut rng = Rng::new(9);
    let mut n = 0;
    let mut differ = 0;
    for &src_rgb in &FACTORS {
        for &dst_rgb in &FACTORS {
            let src_alpha = FACTORS[rng.below(15)];
            let dst_alpha = FACTORS[rng.below(15)];
            let (eq_rgb, eq_alpha) = (equations[rng.below(5)], equations[rng.below(5)]);
            let b = BlendState {
                src_rgb,
                dst_rgb,
                src_alpha,
                dst_alpha,
                eq_rgb,
                eq_alpha,
                color: constant,
            };
            let mut s = uniform_scene(4, 2, 0.0, src);
            s.state.blend = Some(b);
            s.state.integer_color = integer_color;
            let mut fb = Framebuffer::new(4, 2, &[ColorFormat::Rgba8], None, false).unwrap();
            fb.clear_color(0, dst, [true; 4], None);
            s.draw_on(&r, &mut fb).unwrap();
            let got = fb.read_rgba8(0, Rect::new(1, 1, 1, 1)).unwrap();
            if integer_color {
                // The knob must reach the draw: some states round differently from f32.
                s.state.integer_color = false;
                let mut precise =
                    Framebuffer::new(4, 2, &[ColorFormat::Rgba8], None, false).unwrap();
                precise.clear_color(0, dst, [true; 4], None);
                s.draw_on(&r, &mut precise).unwrap();
                let p = precise.read_rgba8(0, Rect::new(1, 1, 1, 1)).unwrap();
                differ += got.iter().zip(&p).filter(|(a, b)| a != b).count();
            }
            let s64 = src.map(|v| f64::from(v).clamp(0.0, 1.0));
            let d64 = dst.map(|v| f64::from(unorm8(v)) / 255.0);
            let c64 = constant.map(|v| f64::from(v).clamp(0.0, 1.0));
            for k in 0..4 {
                let (sf, df, eq) = if k < 3 {
                    (src_rgb, dst_rgb, eq_rgb)
                } else {
                    (src_alpha, dst_alpha, eq_alpha)
                };
                let v = spec_equation(
                    eq,
                    s64[k],
                    spec_factor(sf, k, s64, d64, c64),
                    d64[k],
                    spec_factor(df, k, s64, d64, c64),
                );
                let want = (v.clamp(0.0, 1.0) * 255.0).round() as i32;
                assert!(
                    (i32::from(got[k]) - want).abs() <= tolerance,
                    "{b:?} channel {k}: {} vs {want}",
                    got[k]
                );
                n += 1;
            }
        }
    }
    assert_eq!(n, 15 * 15 * 4);
    assert_eq!(
        differ > 0,
        integer_color,
        "{differ} channels differ from f32 blending"
    );
}

#[test]
fn float_targets_store_and_blend_unclamped() {
    let r = Renderer::new(1).unwrap();
    let mut s = uniform_scene(4, 2, 0.0, [2.5, -1.0, 0.25, 3.0]);
    let mut fb = Framebuffer::new(4, 2, &[ColorFormat::Rgba32f], None, false).unwrap();
    s.draw_on(&r, &mut fb).unwrap();
    assert_eq!(fb.pixel(0, 3, 1), Some([2.5, -1.0, 0.25, 3.0]));
    s.state.blend = Some(additive());
    s.draw_on(&r, &mut fb).unwrap();
    assert_eq!(fb.pixel(0, 0, 0), Some([5.0, -2.0, 0.5, 6.0]));
}

#[test]
fn alpha_test_all_functions() {
    let r = Renderer::new(1).unwrap();
    let funcs = [
        CompareFunc::Never,
        CompareFunc::Less,
        CompareFunc::Equal,
        CompareFunc::Lequal,
        CompareFunc::Greater,
        CompareFunc::Notequal,
        CompareFunc::Gequal,
        CompareFunc::Always,
    ];
    for func in funcs {
        for alpha in [0.25f32, 0.5, 0.75, 1.5] {
            let mut s = uniform_scene(4, 2, 0.0, [1.0, 1.0, 1.0, alpha]);
            s.state.alpha_test = Some(AlphaTest {
                func,
                reference: 0.5,
            });
            let mut fb = Framebuffer::new(4, 2, &[ColorFormat::Rgba8], None, false).unwrap();
            s.draw_on(&r, &mut fb).unwrap();
            let drawn = fb.pixel(0, 0, 0).unwrap()[0] == 1.0;
            // GL compares the clamped fragment alpha with the clamped reference.
            let a = alpha.clamp(0.0, 1.0);
            let want = match func {
                CompareFunc::Never => false,
                CompareFunc::Less => a < 0.5,
                CompareFunc::Equal => a == 0.5,
                CompareFunc::Lequal => a <= 0.5,
                CompareFunc::Greater => a > 0.5,
                CompareFunc::Notequal => a != 0.5,
                CompareFunc::Gequal => a >= 0.5,
                CompareFunc::Always => true,
            };
            assert_eq!(drawn, want, "{func:?} alpha {alpha}");
        }
    }
}

#[test]
fn depth_functions_on_early_and_late_paths_match_the_spec() {
    let r = Renderer::new(2).unwrap();
    let funcs = [
        CompareFunc::Never,
        CompareFunc::Less,
        CompareFunc::Equal,
        CompareFunc::Lequal,
        CompareFunc::Greater,
        CompareFunc::Notequal,
        CompareFunc::Gequal,
        CompareFunc::Always,
    ];
    for format in [DepthFormat::D24, DepthFormat::F32] {
        for func in funcs {
            for late in [false, true] {
                for write in [false, true] {
                    // NDC z = 0 is window depth 0.5; the buffer holds 0.25 | 0.5 | 0.75 in
                    // three column bands.
                    let mut s = fullscreen(
                        if late { fs_discard } else { fs_inputs },
                        12,
                        2,
                        0.0,
                        &[1.0, 0.0, 0.0, 1.0],
                    );
                    s.fs_flags.1 = late;
                    s.state.depth = Some(DepthState { func, write });
                    let mut fb =
                        Framebuffer::new(12, 2, &[ColorFormat::Rgba8], Some(format), false)
                            .unwrap();
                    for (band, d) in [0.25, 0.5, 0.75].into_iter().enumerate() {
                        fb.clear_depth(d, Some(Rect::new(band as i32 * 4, 0, 4, 2)));
                    }
                    s.draw_on(&r, &mut fb).unwrap();
                    for (band, stored) in [0.25f32, 0.5, 0.75].into_iter().enumerate() {
                        let x = band as i32 * 4 + 1;
                        let pass = func.test(0.5f32, stored);
                        assert_eq!(
                            fb.pixel(0, x, 1).unwrap()[0] == 1.0,
                            pass,
                            "{format:?} {func:?} late={late} vs {stored}"
                        );
                        let depth = fb.read_depth(Rect::new(x, 1, 1, 1)).unwrap()[0];
                        let want = if pass && write { 0.5 } else { stored };
                        assert!(
                            (depth - want).abs() < 1e-7,
                            "{format:?} {func:?} depth {depth} vs {want}"
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn fragment_depth_output_is_tested_and_stored_with_gl_conversion() {
    let r = Renderer::new(1).unwrap();
    // gl_FragDepth = input 0 = 0.3 everywhere although the primitive is at depth 0.5.
    let mut s = fullscreen(fs_write_depth, 8, 2, 0.0, &[0.3, 0.0, 0.0, 1.0]);
    s.fs_flags.0 = true;
    s.state.depth = Some(DepthState {
        func: CompareFunc::Less,
        write: true,
    });
    let mut fb =
        Framebuffer::new(8, 2, &[ColorFormat::Rgba8], Some(DepthFormat::D24), false).unwrap();
    fb.clear_depth(0.4, None);
    s.draw_on(&r, &mut fb).unwrap();
    assert_eq!(
        fb.read_depth_d24(Rect::new(0, 0, 1, 1)),
        Some(vec![depth_to_d24(0.3)])
    );
    assert_eq!(
        fb.pixel(0, 7, 1).unwrap()[0],
        0.3f32.mul_add(255.0, 0.0).round() / 255.0
    );
}

#[test]
fn two_sided_stencil_uses_each_faces_state() {
    let r = Renderer::new(1).unwrap();
    let front = StencilFace {
        func: CompareFunc::Equal,
        reference: 5,
        value_mask: 0xff,
        write_mask: 0xff,
        fail: StencilOp::Zero,
        depth_fail: StencilOp::Invert,
        depth_pass: StencilOp::IncrWrap,
    };
    let back = StencilFace {
        func: CompareFunc::Gequal,
        reference: 3,
        value_mask: 0x0f,
        write_mask: 0xf0,
        fail: StencilOp::Replace,
        depth_fail: StencilOp::DecrWrap,
        depth_pass: StencilOp::Replace,
    };
    // Four columns of pixels; stored stencil 5 | 5 | 0x13 | 0x14; depth 0.25 in column pairs
    // {1, 3} makes the depth test (LESS, fragment at 0.5) fail there.
    for facing_back in [false, true] {
        let mut s = Scene::new(PrimitiveMode::Triangles, 0, 4, 1, fs_uniform);
        s.uniforms[..4].copy_from_slice(&[1.0; 4]);
        let mut tri = vec![
            (-1.0f32, -1.0f32),
            (1.0, -1.0),
            (1.0, 1.0),
            (-1.0, -1.0),
            (1.0, 1.0),
            (-1.0, 1.0),
        ];
        if facing_back {
            tri.swap(1, 2);
            tri.swap(4, 5);
        }
        for (x, y) in tri {
            s.vertex_clip([x, y, 0.0, 1.0], &[]);
        }
        s.state.stencil = Some(StencilState { front, back });
        s.state.depth = Some(DepthState {
            func: CompareFunc::Less,
            write: false,
        });
        let mut fb =
            Framebuffer::new(4, 1, &[ColorFormat::Rgba8], Some(DepthFormat::D24), true).unwrap();
        fb.clear_depth(1.0, None);
        for (x, st) in [5, 5, 0x13, 0x14].into_iter().enumerate() {
            fb.clear_stencil(st, 0xff, Some(Rect::new(x as i32, 0, 1, 1)));
        }
        fb.clear_depth(0.25, Some(Rect::new(1, 0, 1, 1)));
        fb.clear_depth(0.25, Some(Rect::new(3, 0, 1, 1)));
        s.draw_on(&r, &mut fb).unwrap();
        let got = fb.read_stencil(Rect::new(0, 0, 4, 1)).unwrap();
        let face = if facing_back { &back } else { &front };
        let want: Vec<u8> = [5u8, 5, 0x13, 0x14]
            .into_iter()
            .enumerate()
            .map(|(x, stored)| {
                let depth_pass = x % 2 == 0;
                let vm = face.value_mask as u8;
                let pass = face.func.test(face.reference as u8 & vm, stored & vm);
                let op = if !pass {
                    face.fail
                } else if depth_pass {
                    face.depth_pass
                } else {
                    face.depth_fail
                };
                let new = match op {
                    StencilOp::Keep => stored,
                    StencilOp::Zero => 0,
                    StencilOp::Replace => face.reference as u8,
                    StencilOp::Incr => stored.saturating_add(1),
                    StencilOp::Decr => stored.saturating_sub(1),
                    StencilOp::Invert => !stored,
                    StencilOp::IncrWrap => stored.wrapping_add(1),
                    StencilOp::DecrWrap => stored.wrapping_sub(1),
                };
                let wm = face.write_mask as u8;
                (stored & !wm) | (new & wm)
            })
            .collect();
        assert_eq!(got, want, "back = {facing_back}");
    }
}

#[test]
fn draw_buffers_broadcast_colour_mask_and_scissor() {
    let r = Renderer::new(1).unwrap();
    let formats = [ColorFormat::Rgba32f, ColorFormat::Rgba32f];
    let attrs = [0.25, 0.5, 0.75, 1.0];
    for (broadcast, mask, want1) in [
        (false, 0b11, Some([0.75, 0.5, 0.25, 0.0])),
        (true, 0b11, Some(attrs)),
        (false, 0b01, None),
    ] {
        let mut s = fullscreen(fs_two_outputs, 8, 8, 0.0, &attrs);
        s.color_outputs = 2;
        s.broadcast = broadcast;
        s.state.draw_buffers = mask;
        s.state.color_mask = [true, false, true, true];
        s.state.scissor = Some(Rect::new(2, 2, 3, 3));
        let mut fb = Framebuffer::new(8, 8, &formats, None, false).unwrap();
        fb.clear_color(0, [9.0; 4], [true; 4], None);
        fb.clear_color(1, [9.0; 4], [true; 4], None);
        s.draw_on(&r, &mut fb).unwrap();
        let masked = |c: [f32; 4]| [c[0], 9.0, c[2], c[3]];
        assert_eq!(fb.pixel(0, 2, 4), Some(masked(attrs)));
        assert_eq!(fb.pixel(1, 4, 2), Some(want1.map_or([9.0; 4], masked)));
        for (x, y) in [(1, 3), (5, 3), (3, 1), (3, 5)] {
            assert_eq!(fb.pixel(0, x, y), Some([9.0; 4]), "scissored ({x}, {y})");
        }
    }
}

/// Distinct colour per vertex `i`: (i / 8, 0, 0, 1).
fn vertex_color(i: usize) -> [f32; 4] {
    [i as f32 / 8.0, 0.0, 0.0, 1.0]
}

#[test]
fn flat_shading_uses_the_provoking_vertex_of_table_2_12() {
    let r = Renderer::new(1).unwrap();
    // (mode, window positions, (probe pixel, provoking vertex) per primitive)
    let strip = [
        (4.0, 4.0),
        (4.0, 60.0),
        (30.0, 4.0),
        (30.0, 60.0),
        (60.0, 4.0),
    ];
    let quad = [(4.0, 4.0), (60.0, 4.0), (60.0, 60.0), (4.0, 60.0)];
    type Case = (PrimitiveMode, Vec<(f64, f64)>, Vec<((i32, i32), usize)>);
    let cases: Vec<Case> = vec![
        (
            PrimitiveMode::TriangleStrip,
            strip.to_vec(),
            vec![((8, 20), 2), ((22, 50), 3), ((40, 10), 4)],
        ),
        (
            PrimitiveMode::TriangleFan,
            vec![(4.0, 4.0), (60.0, 4.0), (60.0, 60.0), (4.0, 60.0)],
            vec![((50, 20), 2), ((20, 50), 3)],
        ),
        (
            PrimitiveMode::Triangles,
            quad[..3].to_vec(),
            vec![((50, 20), 2)],
        ),
        (
            PrimitiveMode::Quads,
            quad.to_vec(),
            vec![((50, 20), 3), ((20, 50), 3)],
        ),
        (
            PrimitiveMode::QuadStrip,
            vec![(4.0, 4.0), (4.0, 60.0), (60.0, 4.0), (60.0, 60.0)],
            vec![((50, 20), 3), ((20, 50), 3)],
        ),
        (
            PrimitiveMode::Polygon,
            quad.to_vec(),
            vec![((50, 20), 0), ((20, 50), 0)],
        ),
    ];
    for (mode, pos, probes) in cases {
        for flat in [false, true] {
            let mut s = Scene::new(mode, 4, 64, 64, fs_inputs);
            for (i, &(x, y)) in pos.iter().enumerate() {
                s.vertex_window(64, 64, x, y, 0.0, 1.0, &vertex_color(i));
            }
            for inp in &mut s.inputs {
                inp.color = true;
            }
            s.state.shade_model = if flat {
                ShadeModel::Flat
            } else {
                ShadeModel::Smooth
            };
            let mut fb = f32_fb(64, 64);
            s.draw_on(&r, &mut fb).unwrap();
            for &((x, y), v) in &probes {
                let got = fb.pixel(0, x, y).unwrap()[0];
                let want = vertex_color(v)[0];
                if flat {
                    assert_eq!(got, want, "{mode:?} at ({x}, {y})");
                } else {
                    assert!(
                        got != want || v == 0,
                        "{mode:?} smooth shading must interpolate"
                    );
                }
            }
        }
    }
    // Lines: the second vertex of each segment; the closing segment of a loop: vertex 0.
    let mut s = Scene::new(PrimitiveMode::LineLoop, 4, 64, 64, fs_inputs);
    for (i, &(x, y)) in [(4.5, 10.5), (60.5, 10.5), (60.5, 50.5)].iter().enumerate() {
        s.vertex_window(64, 64, x, y, 0.0, 1.0, &vertex_color(i));
    }
    s.inputs.iter_mut().for_each(|i| i.color = true);
    s.state.shade_model = ShadeModel::Flat;
    let mut fb = f32_fb(64, 64);
    s.draw_on(&r, &mut fb).unwrap();
    assert_eq!(fb.pixel(0, 30, 10).unwrap()[0], vertex_color(1)[0]);
    assert_eq!(fb.pixel(0, 60, 30).unwrap()[0], vertex_color(2)[0]);
    let diag = (10..50).find_map(|x| {
        fb.pixel(0, x, 10 + (x - 4) * 40 / 56)
            .filter(|p| p[3] == 1.0)
    });
    assert_eq!(
        diag.map(|p| p[0]),
        Some(vertex_color(0)[0]),
        "closing segment is flat with vertex 0"
    );
}

#[test]
fn two_sided_colour_culling_and_front_face() {
    let r = Renderer::new(1).unwrap();
    for (ccw_geometry, front_face, two_side, cull, want) in [
        (true, FrontFace::Ccw, true, None, Some(0.25)),
        (false, FrontFace::Ccw, true, None, Some(0.75)),
        (false, FrontFace::Ccw, false, None, Some(0.25)),
        (false, FrontFace::Cw, true, None, Some(0.25)),
        (true, FrontFace::Cw, true, None, Some(0.75)),
        (true, FrontFace::Ccw, true, Some(CullFace::Back), Some(0.25)),
        (true, FrontFace::Ccw, true, Some(CullFace::Front), None),
        (false, FrontFace::Ccw, true, Some(CullFace::Back), None),
        (
            true,
            FrontFace::Ccw,
            false,
            Some(CullFace::FrontAndBack),
            None,
        ),
    ] {
        // Slot 4 is the front colour (0.25), slot 5 the back colour (0.75).
        let mut s = Scene::new(PrimitiveMode::Triangles, 2, 16, 16, fs_inputs);
        s.inputs = vec![FragInput {
            front: 4,
            back: Some(5),
            color: true,
            clamp: true,
            sprite_coord: None,
        }];
        let mut v = vec![(1.0, 1.0), (15.0, 1.0), (1.0, 15.0)];
        if !ccw_geometry {
            v.swap(1, 2);
        }
        for (x, y) in v {
            s.vertex_window(16, 16, x, y, 0.0, 1.0, &[0.25, 0.75]);
        }
        s.state.front_face = front_face;
        s.state.two_side = two_side;
        s.state.cull = cull;
        let mut fb = f32_fb(16, 16);
        fb.clear_color(0, [-1.0; 4], [true; 4], None);
        s.draw_on(&r, &mut fb).unwrap();
        let got = fb.pixel(0, 3, 3).unwrap()[0];
        assert_eq!(
            if got == -1.0 { None } else { Some(got) },
            want,
            "ccw={ccw_geometry} {front_face:?} two_side={two_side} {cull:?}"
        );
    }
}

#[test]
fn colour_clamping_is_per_input() {
    let r = Renderer::new(1).unwrap();
    let mut s = Scene::new(PrimitiveMode::Triangles, 2, 8, 8, fs_inputs);
    s.inputs = vec![
        FragInput {
            front: 4,
            clamp: true,
            ..FragInput::default()
        },
        FragInput {
            front: 5,
            ..FragInput::default()
        },
    ];
    for (x, y) in [(0.0, 0.0), (16.0, 0.0), (0.0, 16.0)] {
        s.vertex_window(8, 8, x, y, 0.0, 1.0, &[2.0, 2.0]);
    }
    let mut fb = f32_fb(8, 8);
    s.draw_on(&r, &mut fb).unwrap();
    let p = fb.pixel(0, 1, 1).unwrap();
    assert_eq!((p[0], p[1]), (1.0, 2.0));
}

#[test]
fn points_follow_gl_2_1_rasterization() {
    let r = Renderer::new(1).unwrap();
    // Non-sprite points: size rounds; odd sizes centre on the pixel holding the point, even
    // sizes on the nearest corner.
    for (size, (x, y), want) in [
        (1.0, (10.7, 5.2), (10, 5, 1)),
        (2.6, (10.7, 5.2), (9, 4, 3)),
        (2.0, (10.7, 5.2), (10, 4, 2)),
        (3.0, (10.2, 5.9), (9, 4, 3)),
        (4.4, (10.2, 5.9), (8, 4, 4)),
    ] {
        let mut s = Scene::new(PrimitiveMode::Points, 0, 32, 16, fs_uniform);
        s.uniforms[..4].copy_from_slice(&[1.0; 4]);
        s.vertex_window(32, 16, x, y, 0.0, 1.0, &[]);
        s.state.point.size = size;
        let mut fb = rgba8_fb(32, 16);
        s.draw_on(&r, &mut fb).unwrap();
        let c = red_counts(&fb);
        let (x0, y0, n) = want;
        for py in 0..16 {
            for px in 0..32 {
                let inside = (x0..x0 + n).contains(&px) && (y0..y0 + n).contains(&py);
                assert_eq!(
                    c[(py * 32 + px) as usize] == 255,
                    inside,
                    "size {size} at ({px}, {py})"
                );
            }
        }
    }
}

#[test]
fn point_sprites_have_point_coord_planes_and_program_size() {
    let r = Renderer::new(1).unwrap();
    for origin in [PointOrigin::UpperLeft, PointOrigin::LowerLeft] {
        // Size comes from the vertex's point-size output (slot 4) under program_size.
        let mut s = Scene::new(PrimitiveMode::Points, 1, 32, 32, fs_pointcoord);
        s.inputs.clear();
        s.point_size_slot = Some(4);
        let (xw, yw, size) = (12.25, 17.5, 7.5);
        s.vertex_window(32, 32, xw, yw, 0.0, 1.0, &[size as f32]);
        s.state.point = PointState {
            size: 1.0,
            program_size: true,
            sprite: true,
            origin,
            smooth: false,
        };
        let mut fb = f32_fb(32, 32);
        fb.clear_color(0, [-1.0; 4], [true; 4], None);
        s.draw_on(&r, &mut fb).unwrap();
        let mut n = 0;
        for py in 0..32 {
            for px in 0..32 {
                let (cx, cy) = (px as f64 + 0.5, py as f64 + 0.5);
                let inside = cx >= xw - size / 2.0
                    && cx < xw + size / 2.0
                    && cy >= yw - size / 2.0
                    && cy < yw + size / 2.0;
                let p = fb.pixel(0, px, py).unwrap();
                assert_eq!(p[3] == 1.0, inside, "{origin:?} ({px}, {py})");
                if inside {
                    let s_want = 0.5 + (cx - xw) / size;
                    let t_want = match origin {
                        PointOrigin::UpperLeft => 0.5 - (cy - yw) / size,
                        PointOrigin::LowerLeft => 0.5 + (cy - yw) / size,
                    };
                    assert!(
                        (f64::from(p[0]) - s_want).abs() < 1e-5
                            && (f64::from(p[1]) - t_want).abs() < 1e-5
                    );
                    n += 1;
                }
            }
        }
        assert_eq!(n, 8 * 7, "centres x in [8.5, 16), y in [13.75, 21.25)");
    }
}

#[test]
fn points_outside_the_view_volume_are_dropped_but_wide_points_may_leave_the_viewport() {
    let r = Renderer::new(1).unwrap();
    let mut s = Scene::new(PrimitiveMode::Points, 0, 32, 32, fs_uniform);
    s.uniforms[..4].copy_from_slice(&[1.0; 4]);
    s.state.viewport = Rect::new(8, 8, 16, 16);
    s.state.point.size = 5.0;
    // Centre just inside the viewport's left edge: the point spills left of it.
    s.vertex_clip([-0.99, 0.0, 0.0, 1.0], &[]);
    // Centre outside x = -w: dropped although it would touch the viewport.
    s.vertex_clip([-1.05, 0.5, 0.0, 1.0], &[]);
    let mut fb = rgba8_fb(32, 32);
    let stats = s.draw_on(&r, &mut fb).unwrap();
    assert_eq!((stats.primitives, stats.primitives_dropped), (2, 1));
    let c = red_counts(&fb);
    assert_eq!(
        c[16 * 32 + 6],
        255,
        "pixel (6, 16) left of the viewport is drawn"
    );
    assert_eq!(c.iter().filter(|&&v| v == 255).count(), 25);
}

#[test]
fn x_major_line_strips_produce_one_fragment_per_column_and_interpolate() {
    let r = Renderer::new(1).unwrap();
    let mut rng = Rng::new(17);
    for _ in 0..20 {
        let mut s = Scene::new(PrimitiveMode::LineStrip, 4, 128, 64, fs_inputs);
        s.state.blend = Some(additive());
        let mut x = 2.0 + rng.range(0.0, 1.0);
        let mut pts = Vec::new();
        while x < 120.0 {
            let y = grid(rng.range(10.0, 50.0));
            pts.push((grid(x), y));
            x += rng.range(45.0, 60.0) * 0.3;
        }
        // Keep every segment x-major.
        for k in 1..pts.len() {
            let dx = pts[k].0 - pts[k - 1].0;
            pts[k].1 = pts[k - 1].1 + (pts[k].1 - pts[k - 1].1).clamp(-dx * 0.9, dx * 0.9);
        }
        for &(px, py) in &pts {
            s.vertex_window(
                128,
                64,
                px,
                py,
                0.0,
                1.0,
                &[(px / 128.0) as f32, 0.0, 0.0, 0.0],
            );
        }
        let mut fb = f32_fb(128, 64);
        s.draw_on(&r, &mut fb).unwrap();
        let (first, last) = (pts[0].0, pts[pts.len() - 1].0);
        for col in 0..128 {
            let hits: Vec<(i32, [f32; 4])> = (0..64)
                .filter_map(|y| fb.pixel(0, col, y).map(|p| (y, p)))
                .filter(|(_, p)| p[0] != 0.0)
                .collect();
            let c = col as f64 + 0.5;
            if c > first + 1.0 && c < last - 1.0 {
                assert_eq!(hits.len(), 1, "column {col} of {pts:?}");
                // GL 2.1 eq. 3.5: t is the projection of the fragment centre on its segment;
                // the attribute is x / 128, affine along the segment.
                let (row, got) = hits[0];
                // Diamond exit gives a fragment whose diamond holds a joint to the segment
                // that starts there (on the diamond's boundary: when right of the centre).
                let mut k = pts
                    .windows(2)
                    .position(|w| w[0].0 <= c && c < w[1].0)
                    .unwrap();
                let end = pts[k + 1];
                let d = (end.0 - c).abs() + (end.1 - f64::from(row) - 0.5).abs();
                if k + 2 < pts.len() && (d < 0.5 || (d == 0.5 && end.0 > c)) {
                    k += 1;
                }
                let (a, b) = (pts[k], pts[k + 1]);
                let (dx, dy) = (b.0 - a.0, b.1 - a.1);
                let t = ((c - a.0) * dx + (f64::from(row) + 0.5 - a.1) * dy) / (dx * dx + dy * dy);
                let want = (a.0 + t * dx) / 128.0;
                assert!(
                    (f64::from(got[0]) - want).abs() < 1e-5,
                    "column {col} row {row}: {} vs {want}, {a:?} {b:?}",
                    got[0]
                );
            } else {
                assert!(hits.len() <= 1);
            }
        }
    }
}

#[test]
fn bad_input_is_reported_not_undefined() {
    let r = Renderer::new(1).unwrap();
    let mut fb = rgba8_fb(8, 8);
    let mut s = Scene::new(PrimitiveMode::Triangles, 0, 8, 8, fs_uniform);
    for _ in 0..3 {
        s.vertex_clip([0.0, 0.0, 0.0, 1.0], &[]);
    }
    s.indices = Some(vec![0, 1, 7]);
    assert_eq!(
        s.draw_on(&r, &mut fb),
        Err(DrawError::IndexOutOfRange {
            position: 2,
            index: 7,
            vertex_count: 3
        })
    );
    s.indices = None;
    s.vertices.pop();
    assert!(matches!(
        s.draw_on(&r, &mut fb),
        Err(DrawError::RaggedVertexData { .. })
    ));
    s.vertices.push(1.0);
    s.inputs = vec![FragInput {
        front: 99,
        ..FragInput::default()
    }];
    let e = s.draw_on(&r, &mut fb).unwrap_err();
    assert!(
        e.to_string().contains("fragment input 0 front slot 99"),
        "{e}"
    );
    s.inputs.clear();
    s.state.clip_planes = vec![[0.0; 4]; 9];
    assert!(matches!(
        s.draw_on(&r, &mut fb),
        Err(DrawError::BadState(_))
    ));
    s.state.clip_planes.clear();
    s.vs = vs_loop_forever;
    assert_eq!(s.draw_on(&r, &mut fb), Err(DrawError::LoopLimit));
    s.vs = vs_passthrough;
    s.fs = fs_loop_forever;
    s.vertices = vec![
        -1.0, -1.0, 0.0, 1.0, 1.0, -1.0, 0.0, 1.0, 0.0, 1.0, 0.0, 1.0,
    ];
    assert_eq!(s.draw_on(&r, &mut fb), Err(DrawError::LoopLimit));
}

#[test]
fn each_referenced_vertex_is_shaded_once() {
    let r = Renderer::new(2).unwrap();
    // A strip of 1000 vertices: 998 triangles, 1000 vertices shaded.
    let mut s = Scene::new(PrimitiveMode::TriangleStrip, 0, 64, 64, fs_uniform);
    for i in 0..1000 {
        s.vertex_clip([i as f32 / 500.0 - 1.0, (i % 2) as f32, 0.0, 1.0], &[]);
    }
    let mut fb = rgba8_fb(64, 64);
    let st = s.draw_on(&r, &mut fb).unwrap();
    assert_eq!((st.vertices_shaded, st.primitives), (1000, 998));
    // Sparse indices far apart take the unique-index path; the picture must equal the
    // non-indexed draw of the same triangles.
    let mut dense = Scene::new(PrimitiveMode::Triangles, 4, 64, 64, fs_inputs);
    let mut sparse = Scene::new(PrimitiveMode::Triangles, 4, 64, 64, fs_inputs);
    let mut rng = Rng::new(4);
    let mut pool = Vec::new();
    for i in 0..30 {
        let v = (
            [
                rng.range(-1.0, 1.0) as f32,
                rng.range(-1.0, 1.0) as f32,
                0.0,
                1.0,
            ],
            [i as f32 / 30.0, 0.5, 0.25, 1.0],
        );
        pool.push(v);
    }
    let mut indices = Vec::new();
    for _ in 0..60 {
        let i = rng.below(30);
        dense.vertex_clip(pool[i].0, &pool[i].1);
        indices.push(i as u32 * 1000);
    }
    for k in 0..30 * 1000 {
        let (p, a) = pool[k / 1000];
        sparse.vertex_clip(p, &a);
    }
    sparse.indices = Some(indices);
    let (mut fa, mut fb2) = (f32_fb(64, 64), f32_fb(64, 64));
    dense.draw_on(&r, &mut fa).unwrap();
    let st = sparse.draw_on(&r, &mut fb2).unwrap();
    assert!(st.vertices_shaded <= 30, "{}", st.vertices_shaded);
    let full = Rect::new(0, 0, 64, 64);
    assert_eq!(fa.read_rgba_f32(0, full), fb2.read_rgba_f32(0, full));
}

/// `RasterState::window_offset` (the engine's per-sample passes) gives exactly the image of
/// the primitive moved by the offset in window space: coverage, interpolated colour and
/// depth. Offsets and vertices on the 1/256 grid, so both snap to the same positions.
#[test]
fn window_offset_is_a_window_space_translation() {
    let r = Renderer::new(1).unwrap();
    let (w, h) = (24u32, 20u32);
    let tri = [
        (2.296875, 1.703125, -0.5, [1.0, 0.0, 0.0, 1.0]),
        (21.59375, 6.203125, 0.25, [0.0, 1.0, 0.0, 1.0]),
        (9.09375, 18.40625, 0.75, [0.0, 0.0, 1.0, 1.0]),
    ];
    for offset in [
        [0.125f32, -0.375],
        [-0.375, 0.125],
        [0.375, 0.375],
        [-0.125, -0.125],
    ] {
        let scene = |dx: f64, dy: f64, window_offset: [f32; 2]| {
            let mut s = Scene::new(PrimitiveMode::Triangles, 4, w, h, fs_inputs);
            s.state.window_offset = window_offset;
            s.state.depth = Some(DepthState {
                func: CompareFunc::Always,
                write: true,
            });
            for &(x, y, z, c) in &tri {
                s.vertex_window(w, h, x + dx, y + dy, z, 1.0, &c);
            }
            s
        };
        let mut shifted = rgba8_fb(w, h);
        scene(0.0, 0.0, offset).draw_on(&r, &mut shifted).unwrap();
        let mut moved = rgba8_fb(w, h);
        scene(f64::from(offset[0]), f64::from(offset[1]), [0.0; 2])
            .draw_on(&r, &mut moved)
            .unwrap();
        let all = Rect::new(0, 0, w as i32, h as i32);
        assert_eq!(
            shifted.read_rgba8(0, all),
            moved.read_rgba8(0, all),
            "{offset:?}"
        );
        assert_eq!(
            shifted.read_depth_d24(all),
            moved.read_depth_d24(all),
            "{offset:?}"
        );
        // The offset moved the coverage: the image differs from the unshifted one.
        let mut plain = rgba8_fb(w, h);
        scene(0.0, 0.0, [0.0; 2]).draw_on(&r, &mut plain).unwrap();
        assert_ne!(shifted.read_rgba8(0, all), plain.read_rgba8(0, all));
    }
}

/// GL 2.1 section 4.1.3 before 4.1.4: alpha to coverage drops the fragments whose alpha is
/// below the pass's threshold, then alpha to one sets alpha to 1, and only then does the
/// alpha test see the fragment.
#[test]
fn alpha_to_coverage_and_to_one_come_before_the_alpha_test() {
    let r = Renderer::new(1).unwrap();
    for alpha in [0.25f32, 0.5, 0.625, 1.0] {
        for one in [false, true] {
            let mut s = uniform_scene(4, 2, 0.0, [1.0, 1.0, 1.0, alpha]);
            s.state.alpha_to_coverage = Some(0.5);
            s.state.alpha_to_one = one;
            // Passes only an alpha of 1: after alpha to one, every covered fragment.
            s.state.alpha_test = Some(AlphaTest {
                func: CompareFunc::Gequal,
                reference: 1.0,
            });
            let mut fb = Framebuffer::new(4, 2, &[ColorFormat::Rgba8], None, false).unwrap();
            s.draw_on(&r, &mut fb).unwrap();
            let px = fb.pixel(0, 0, 0).unwrap();
            let want = alpha >= 0.5 && (one || alpha >= 1.0);
            assert_eq!(px[0] == 1.0, want, "alpha {alpha} to one {one}");
            if want {
                assert_eq!(px[3], if one { 1.0 } else { alpha });
            }
        }
    }
}
