//! Determinism: the same scene gives bit-identical colour, depth and stencil buffers for 1, 2
//! and 8 threads and for every tile order.

mod common;
use common::*;
use tessera_raster::pipeline_state::*;
use tessera_raster::{draw, ColorFormat, DepthFormat, Elements, Framebuffer, Renderer, TileOrder};
use tessera_testkit::Rng;

const W: u32 = 300;
const H: u32 = 200;

/// 3000 overlapping triangles with depth testing, alpha blending and stencil counting, then
/// lines and points on top; the result depends on primitive order everywhere.
fn scenes() -> Vec<Scene> {
    let mut rng = Rng::new(99);
    let mut tris = Scene::new(PrimitiveMode::Triangles, 4, W, H, fs_inputs);
    for _ in 0..3000 {
        let (cx, cy) = (rng.range(-1.2, 1.2), rng.range(-1.2, 1.2));
        for _ in 0..3 {
            let w = rng.range(0.5, 3.0);
            let pos = [
                (cx + rng.range(-0.3, 0.3)) * w,
                (cy + rng.range(-0.3, 0.3)) * w,
                rng.range(-1.1, 1.1) * w,
                w,
            ];
            let attrs = [rng.f64(), rng.f64(), rng.f64(), rng.range(0.2, 0.9)];
            tris.vertex_clip(pos.map(|v| v as f32), &attrs.map(|v| v as f32));
        }
    }
    tris.state.depth = Some(DepthState {
        func: CompareFunc::Lequal,
        write: true,
    });
    tris.state.blend = Some(BlendState {
        src_rgb: BlendFactor::SrcAlpha,
        dst_rgb: BlendFactor::OneMinusSrcAlpha,
        ..BlendState::default()
    });
    let count = StencilFace {
        depth_pass: StencilOp::IncrWrap,
        depth_fail: StencilOp::DecrWrap,
        ..StencilFace::default()
    };
    tris.state.stencil = Some(StencilState {
        front: count,
        back: StencilFace {
            depth_pass: StencilOp::Invert,
            ..count
        },
    });

    let mut lines = Scene::new(PrimitiveMode::LineStrip, 4, W, H, fs_inputs);
    let mut points = Scene::new(PrimitiveMode::Points, 4, W, H, fs_inputs);
    for _ in 0..400 {
        let pos = [
            rng.range(-1.0, 1.0) as f32,
            rng.range(-1.0, 1.0) as f32,
            0.0,
            1.0,
        ];
        let attrs = [rng.f64() as f32, 0.5, rng.f64() as f32, 0.5];
        lines.vertex_clip(pos, &attrs);
        points.vertex_clip(pos, &attrs);
    }
    for s in [&mut lines, &mut points] {
        s.state.blend = Some(additive());
    }
    points.state.point.size = 6.0;
    vec![tris, lines, points]
}

/// Every buffer of the framebuffer as bytes.
fn render(r: &Renderer) -> Vec<Vec<u8>> {
    let mut fb = Framebuffer::new(
        W,
        H,
        &[ColorFormat::Rgba8, ColorFormat::Rgba32f],
        Some(DepthFormat::D24),
        true,
    )
    .unwrap();
    fb.clear_depth(1.0, None);
    for mut s in scenes() {
        s.broadcast = true;
        s.state.draw_buffers = 0b11;
        s.draw_on(r, &mut fb).unwrap();
    }
    let full = Rect::new(0, 0, W as i32, H as i32);
    let f32_bytes = fb
        .read_rgba_f32(1, full)
        .unwrap()
        .iter()
        .flat_map(|v| v.to_bits().to_le_bytes())
        .collect();
    let depth = fb
        .read_depth_d24(full)
        .unwrap()
        .iter()
        .flat_map(|v| v.to_le_bytes())
        .collect();
    vec![
        fb.read_rgba8(0, full).unwrap(),
        f32_bytes,
        depth,
        fb.read_stencil(full).unwrap(),
    ]
}

#[test]
fn buffers_are_identical_for_any_thread_count_and_tile_order() {
    let reference = render(&Renderer::new(1).unwrap());
    assert!(reference[3].iter().any(|&s| s > 1), "the scene overlaps");
    for threads in [1, 2, 8] {
        for order in [
            TileOrder::RowMajor,
            TileOrder::Reversed,
            TileOrder::Shuffled(1),
            TileOrder::Shuffled(2),
        ] {
            let mut r = Renderer::new(threads).unwrap();
            r.set_tile_order(order);
            let got = render(&r);
            for (k, name) in ["rgba8", "rgba32f", "depth", "stencil"].iter().enumerate() {
                assert!(
                    got[k] == reference[k],
                    "{name} differs with {threads} threads, {order:?}"
                );
            }
        }
    }
}

#[test]
fn the_free_draw_function_matches_the_renderer() {
    let s = &scenes()[0];
    let mut a =
        Framebuffer::new(W, H, &[ColorFormat::Rgba8], Some(DepthFormat::D24), true).unwrap();
    let mut b =
        Framebuffer::new(W, H, &[ColorFormat::Rgba8], Some(DepthFormat::D24), true).unwrap();
    s.draw_on(&Renderer::new(2).unwrap(), &mut a).unwrap();
    let env = tessera_raster::abi::KernelEnv {
        uniforms: s.uniforms.as_ptr(),
        derived: std::ptr::null(),
        samplers: std::ptr::null(),
    };
    // SAFETY: the test kernels honour the ABI for any slot counts; `uniforms` outlives the draw.
    let program = unsafe {
        tessera_raster::Program::new(
            tessera_raster::VertexKernel {
                func: s.vs,
                n_inputs: 8,
                n_outputs: 8,
            },
            tessera_raster::FragmentKernel {
                func: s.fs,
                n_inputs: 4,
                color_outputs: 1,
                writes_depth: false,
                discards: false,
                broadcast: true,
                coarse: false,
            },
            env,
        )
    };
    let d = tessera_raster::Draw {
        program: &program,
        vertices: &s.vertices,
        elements: Elements::Range {
            first: 0,
            count: s.vertex_count(),
        },
        mode: s.mode,
        edge_flags: None,
        outputs: tessera_raster::VertexOutputs::default(),
        inputs: &s.inputs,
        state: &s.state,
        loop_budget: 1 << 20,
    };
    draw(&mut b, &d, None).unwrap();
    let full = Rect::new(0, 0, W as i32, H as i32);
    assert!(a.read_rgba8(0, full) == b.read_rgba8(0, full));
}
