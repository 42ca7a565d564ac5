//! Timing figures without criterion (the criterion versions are in `benches/benches/jit.rs`):
//! `cargo test --release -p tessera-jit --test measure -- --ignored --nocapture`.
//! Ignored by default: timings are not pass/fail material on a shared machine.

use std::time::{Duration, Instant};

use glsl::interp::{self, EchoSampler, Env, Limits, Quad};
use glsl::{LinkOptions, Stage};
use raster::abi::{FragPrim, FragQuad, KernelEnv, Plane, ThreadCtx};
use tessera_jit::{Jit, JitOptions};

fn median(mut v: Vec<Duration>) -> Duration {
    v.sort();
    v[v.len() / 2]
}

fn link(vs: &str, fs: &str) -> glsl::Program {
    let v = glsl::compile(Stage::Vertex, &[vs]);
    let f = glsl::compile(Stage::Fragment, &[fs]);
    glsl::link(&[&v, &f], &LinkOptions::default()).expect("link")
}

fn sources() -> Vec<(String, String, String)> {
    let dir = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shaders/tutorial");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .expect("dir")
        .filter_map(|e| {
            e.ok()?
                .file_name()
                .to_str()?
                .strip_suffix(".vert")
                .map(String::from)
        })
        .collect();
    names.sort();
    names
        .into_iter()
        .map(|n| {
            let v = std::fs::read_to_string(dir.join(format!("{n}.vert"))).expect("vert");
            let f = std::fs::read_to_string(dir.join(format!("{n}.frag"))).expect("frag");
            (n, v, f)
        })
        .collect()
}

#[test]
#[ignore]
fn compile_times() {
    let jit = Jit::new(JitOptions {
        cache_capacity: 0,
        ..JitOptions::default()
    })
    .expect("jit");
    let single = Jit::new(JitOptions {
        cache_capacity: 0,
        regalloc: tessera_jit::RegAlloc::SinglePass,
        ..JitOptions::default()
    })
    .expect("jit");
    println!("| program | CLIF insts (vs/fs/prologue) | GLSL -> kernels | IR -> kernels | IR -> kernels, single_pass |\n|---|---|---|---|---|");
    let mut all = Vec::new();
    for (name, vs, fs) in sources() {
        let prog = link(&vs, &fs);
        let p = jit.compile(&prog).expect("compile");
        let s = p.stats();
        let full = median(
            (0..21)
                .map(|_| {
                    let t = Instant::now();
                    jit.compile(&link(&vs, &fs)).expect("c");
                    t.elapsed()
                })
                .collect(),
        );
        let ir = median(
            (0..21)
                .map(|_| {
                    let t = Instant::now();
                    jit.compile(&prog).expect("c");
                    t.elapsed()
                })
                .collect(),
        );
        let sp = median(
            (0..21)
                .map(|_| {
                    let t = Instant::now();
                    single.compile(&prog).expect("c");
                    t.elapsed()
                })
                .collect(),
        );
        all.push(full);
        println!(
            "| {name} | {}/{}/{} | {:.2} ms | {:.2} ms | {:.2} ms |",
            s.vertex_insts,
            s.fragment_insts,
            s.prologue_insts,
            full.as_secs_f64() * 1e3,
            ir.as_secs_f64() * 1e3,
            sp.as_secs_f64() * 1e3
        );
    }
    println!(
        "median over programs, GLSL -> kernels: {:.2} ms",
        median(all).as_secs_f64() * 1e3
    );
}

#[test]
#[ignore]
fn spotlight_fill_rate() {
    let (_, vs, fs) = sources()
        .into_iter()
        .find(|s| s.0 == "spotlight_pixel")
        .expect("spotlight");
    let prog = link(&vs, &fs);
    let jit = Jit::new(JitOptions::default()).expect("jit");
    let p = jit.compile(&prog).expect("compile");
    let mut block = vec![0.0f32; prog.block_words as usize];
    for u in &prog.uniforms {
        for k in 0..(u.components * u.array_len) as usize {
            block[u.offset as usize + k] = if u.name.contains("spotCosCutoff") {
                0.5
            } else if u.name.contains("spotExponent") || u.name.contains("shininess") {
                16.0
            } else {
                0.6
            };
        }
    }
    let mut derived = Vec::new();
    p.prepare(&block, &mut derived).expect("prepare");
    let n_in = prog.fragment.inputs.len();
    let planes: Vec<Plane> = (0..n_in)
        .map(|s| Plane {
            a: 0.3 + 0.05 * s as f32,
            dx: 0.001 * (s % 3) as f32,
            dy: -0.0007 * (s % 5) as f32,
        })
        .collect();
    let prim = FragPrim {
        ref_x: 0,
        ref_y: 0,
        w_plane: Plane::constant(1.0),
        z_plane: Plane::constant(0.5),
        point_coord: [Plane::constant(0.0); 2],
        inputs: planes.as_ptr(),
        n_inputs: n_in as u32,
        front_facing: 1,
    };
    let env = KernelEnv {
        uniforms: block.as_ptr(),
        derived: derived.as_ptr(),
        samplers: std::ptr::null(),
    };
    let blocks = 8192;
    let mut best = f64::MAX;
    let _ftz = raster::fpenv::FtzGuard::new();
    let mut tc = ThreadCtx {
        loop_budget: i64::MAX,
        status: 0,
        reserved: 0,
    };
    let mut quad = FragQuad::default();
    for _ in 0..15 {
        let t = Instant::now();
        for i in 0..blocks {
            quad.x = (i % 64) * 4;
            quad.y = (i / 64) * 2;
            quad.mask = 0xff;
            // SAFETY: all pointers are live; `planes` holds one plane per fragment input.
            unsafe { (p.fragment)(&env, &mut tc, &prim, &mut quad) };
        }
        best = best.min(t.elapsed().as_secs_f64());
    }
    std::hint::black_box(quad.color[0][0]);
    let jit_rate = blocks as f64 * 8.0 / best;
    let words: Vec<u32> = block.iter().map(|f| f.to_bits()).collect();
    let ienv = Env {
        uniforms: &words,
        sampler: &EchoSampler,
        limits: Limits::default(),
    };
    let iblocks = 256;
    let mut ibest = f64::MAX;
    for _ in 0..5 {
        let t = Instant::now();
        for i in 0..iblocks {
            let (x, y) = ((i % 64) * 4, (i / 64) * 2);
            for q in 0..2 {
                let lanes = [0, 1, 4, 5].map(|l: i32| {
                    let (fx, fy) = ((x + (l & 3) + 2 * q) as f32, (y + (l >> 2)) as f32);
                    planes.iter().map(|p| p.at(fx, fy)).collect::<Vec<f32>>()
                });
                let quad = Quad::new((x + 2 * q) as f32, y as f32, lanes);
                std::hint::black_box(
                    interp::run_quad::<f32>(&prog.fragment, &ienv, &quad).expect("interp"),
                );
            }
        }
        ibest = ibest.min(t.elapsed().as_secs_f64());
    }
    let interp_rate = iblocks as f64 * 8.0 / ibest;
    let s = p.stats();
    println!(
        "spotlight_pixel fragment kernel: {} CLIF instructions per 8-fragment call ({:.1} per fragment)",
        s.fragment_insts,
        s.fragment_insts as f64 / 8.0
    );
    println!(
        "JIT: {:.1} M fragments/s ({:.1} ns per 8-fragment block); interpreter: {:.3} M fragments/s; ratio {:.0}x",
        jit_rate / 1e6,
        best / blocks as f64 * 1e9,
        interp_rate / 1e6,
        jit_rate / interp_rate
    );
}
