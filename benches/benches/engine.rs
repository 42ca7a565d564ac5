//! Criterion benchmarks of the engine's per-draw CPU work: draw preparation (executable
//! selection and state packing, clean and after a matrix change), the vertex fetch of the
//! tutorial torus (20 000 triangles, 10 206 vertices) into the rasterizer's vertex layout,
//! uniform updates, and the whole overhead of a tiny draw (preparation to rasterizer).

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use tessera_engine::{gl, Context, ContextOptions, Pointer, Threads, VertexInputs, VertexRange};

const TOON3_VS: &str = "varying vec3 normal;
void main() { normal = gl_NormalMatrix * gl_Normal; gl_Position = ftransform(); }";
const TOON3_FS: &str = "varying vec3 normal;
void main() {
    float intensity = dot(vec3(gl_LightSource[0].position), normalize(normal));
    gl_FragColor = intensity > 0.5 ? vec4(1.0, 0.5, 0.5, 1.0) : vec4(0.2, 0.1, 0.1, 1.0);
}";

/// The tutorial torus (R = 1, r = 0.5, 125 x 80 quads): positions and normals.
fn torus() -> (Vec<f32>, Vec<f32>) {
    let (nu, nv) = (125usize, 80usize);
    let (mut p, mut n) = (Vec::new(), Vec::new());
    for i in 0..=nu {
        for j in 0..=nv {
            let th = 2.0 * std::f64::consts::PI * i as f64 / nu as f64;
            let ph = 2.0 * std::f64::consts::PI * j as f64 / nv as f64;
            let r = 1.0 + 0.5 * ph.cos();
            p.extend([
                (r * th.cos()) as f32,
                (r * th.sin()) as f32,
                (0.5 * ph.sin()) as f32,
            ]);
            n.extend([
                (ph.cos() * th.cos()) as f32,
                (ph.cos() * th.sin()) as f32,
                ph.sin() as f32,
            ]);
        }
    }
    (p, n)
}

/// A context with the toon III program current and the torus in client arrays.
fn scene() -> (Context, u32) {
    let mut ctx = Context::new();
    let p = ctx.create_program();
    for (ty, src) in [
        (gl::VERTEX_SHADER, TOON3_VS),
        (gl::FRAGMENT_SHADER, TOON3_FS),
    ] {
        let s = ctx.create_shader(ty);
        ctx.shader_source(s, &[src]);
        ctx.compile_shader(s);
        ctx.attach_shader(p, s);
    }
    ctx.link_program(p);
    ctx.use_program(p);
    ctx.matrix_mode(gl::PROJECTION);
    ctx.glu_perspective(45.0, 1.0, 1.0, 100.0);
    ctx.matrix_mode(gl::MODELVIEW);
    ctx.glu_look_at(0.0, 0.0, 4.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0);
    let (pos, nrm) = torus();
    ctx.vertex_pointer(3, gl::FLOAT, 0, Pointer::floats(&pos));
    ctx.normal_pointer(gl::FLOAT, 0, Pointer::floats(&nrm));
    ctx.enable_client_state(gl::VERTEX_ARRAY);
    ctx.enable_client_state(gl::NORMAL_ARRAY);
    assert_eq!(ctx.get_error(), None, "{}", ctx.get_program_info_log(p));
    (ctx, (pos.len() / 3) as u32)
}

fn prepare(c: &mut Criterion) {
    let (mut ctx, _) = scene();
    ctx.prepare_draw().expect("prepare");
    c.bench_function("engine/prepare_draw clean", |b| {
        b.iter(|| ctx.prepare_draw().expect("prepare"))
    });
    c.bench_function("engine/prepare_draw after glRotatef", |b| {
        b.iter(|| {
            ctx.rotate_f(1.0, 0.0, 1.0, 0.0);
            ctx.prepare_draw().expect("prepare")
        })
    });
    let mut ff = Context::new();
    ff.enable(gl::LIGHTING);
    ff.enable(gl::LIGHT0);
    ff.prepare_draw().expect("fixed function");
    c.bench_function("engine/prepare_draw fixed-function, lit", |b| {
        b.iter(|| {
            ff.rotate_f(1.0, 0.0, 1.0, 0.0);
            ff.prepare_draw().expect("prepare")
        })
    });
}

fn fetch(c: &mut Criterion) {
    let (mut ctx, vertices) = scene();
    ctx.prepare_draw().expect("prepare");
    let program = ctx
        .current_executable()
        .expect("executable")
        .program
        .clone();
    let mut inputs = VertexInputs::default();
    c.bench_function("engine/fetch torus 10206 vertices", |b| {
        b.iter(|| {
            ctx.fetch_vertices(
                &program,
                VertexRange::Range {
                    first: 0,
                    count: vertices,
                },
                &mut inputs,
            )
            .expect("fetch");
            black_box(inputs.vertices)
        })
    });
}

fn uniforms(c: &mut Criterion) {
    let mut ctx = Context::new();
    let p = ctx.create_program();
    let fs =
        "uniform vec4 colors[8]; uniform mat4 m; void main() { gl_FragColor = m * colors[3]; }";
    for (ty, src) in [
        (
            gl::VERTEX_SHADER,
            "void main() { gl_Position = ftransform(); }",
        ),
        (gl::FRAGMENT_SHADER, fs),
    ] {
        let s = ctx.create_shader(ty);
        ctx.shader_source(s, &[src]);
        ctx.compile_shader(s);
        ctx.attach_shader(p, s);
    }
    ctx.link_program(p);
    ctx.use_program(p);
    let colors = ctx.get_uniform_location(p, "colors");
    let m = ctx.get_uniform_location(p, "m");
    let v = [0.5f32; 32];
    c.bench_function("engine/glUniform4fv count 8", |b| {
        b.iter(|| ctx.uniform_4fv(colors, 8, black_box(&v)))
    });
    c.bench_function("engine/glUniformMatrix4fv transposed", |b| {
        b.iter(|| ctx.uniform_matrix_4fv(m, 1, true, black_box(&v[..16])))
    });
}

/// A whole tiny draw: `glDrawArrays` of one triangle covering 8 pixels of a 64x64 surface,
/// through preparation, packing, the JIT's prologue, fetch and the rasterizer (kernels
/// already compiled), on the calling thread's pool and on an owned one-thread pool; and the
/// same triangle in immediate mode with fixed-function lighting after a matrix change.
fn tiny_draw(c: &mut Criterion) {
    let tri = [-1.0f32, -1.0, -0.875, -1.0, -1.0, -0.875];
    for (label, threads) in [
        ("caller's pool", Threads::Caller),
        ("own 1-thread pool", Threads::Own(1)),
    ] {
        let mut ctx = Context::with_options(ContextOptions {
            threads,
            ..ContextOptions::new(64, 64)
        })
        .expect("context");
        let (vs, fs) = (
            "void main() { gl_Position = gl_Vertex; }",
            "uniform vec4 c; void main() { gl_FragColor = c; }",
        );
        let p = ctx.create_program();
        for (ty, src) in [(gl::VERTEX_SHADER, vs), (gl::FRAGMENT_SHADER, fs)] {
            let s = ctx.create_shader(ty);
            ctx.shader_source(s, &[src]);
            ctx.compile_shader(s);
            ctx.attach_shader(p, s);
        }
        ctx.link_program(p);
        ctx.use_program(p);
        let loc = ctx.get_uniform_location(p, "c");
        ctx.vertex_pointer(2, gl::FLOAT, 0, Pointer::floats(&tri));
        ctx.enable_client_state(gl::VERTEX_ARRAY);
        ctx.draw_arrays_checked(gl::TRIANGLES, 0, 3).expect("draw");
        let mut k = 0.0f32;
        c.bench_function(
            &format!("engine/tiny draw_arrays, uniform change ({label})"),
            |b| {
                b.iter(|| {
                    k = (k + 0.01) % 1.0;
                    ctx.uniform_4f(loc, k, 0.0, 0.0, 1.0);
                    ctx.draw_arrays_checked(gl::TRIANGLES, 0, 3).expect("draw")
                })
            },
        );
    }
    let mut ff = Context::with_framebuffer(64, 64, true);
    ff.enable(gl::LIGHTING);
    ff.enable(gl::LIGHT0);
    let immediate = |ctx: &mut Context| {
        ctx.begin(gl::TRIANGLES);
        ctx.normal_3f(0.0, 0.0, 1.0);
        for v in tri.chunks_exact(2) {
            ctx.vertex_2f(v[0], v[1]);
        }
        ctx.end();
    };
    immediate(&mut ff);
    c.bench_function(
        "engine/tiny immediate-mode triangle, fixed function lit, after glRotatef",
        |b| {
            b.iter(|| {
                ff.rotate_f(0.001, 0.0, 0.0, 1.0);
                immediate(&mut ff);
            })
        },
    );
}

criterion_group!(benches, prepare, fetch, uniforms, tiny_draw);
criterion_main!(benches);
