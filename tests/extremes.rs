//! The stability suite at numerical extremes (`tests/extremes/README.md` lists every case
//! with its promise, what the GLSL 1.20 / GL 2.1 specifications say and what llvmpipe does).
//!
//! - The `.shader_test` files of `tests/extremes/` through the `tessera` binary, as a user
//!   runs them: every file passes under the precise tier; under the fast tier the results
//!   are those `tests/extremes/expected-fast.txt` lists.
//! - What piglit's shader_runner cannot set up, through the engine API: GL lighting state
//!   at its extremes (fixed function and the tutorial's per-pixel shaders, against GL 2.1
//!   lighting computed in f64 here), depth ranges, every wrap mode at +-1e10 and mipmapped
//!   1x1 and non-power-of-two textures under huge LOD biases. Each runs under both
//!   precision tiers (`Precision::ALL`).

use tessera_engine::{gl, Context, Pixels, Precision};

mod common;
use common::*;

/// The number of `.shader_test` files in `tests/extremes/`.
fn shader_test_count() -> usize {
    std::fs::read_dir(repo().join("tests/extremes"))
        .expect("tests/extremes")
        .filter_map(Result::ok)
        .filter(|e| e.path().extension().is_some_and(|x| x == "shader_test"))
        .count()
}

/// Every `.shader_test` of `tests/extremes/` passes under the precise tier (the default):
/// the promises written in each file's header hold.
#[test]
fn shader_tests_pass_under_the_precise_tier() {
    let n = shader_test_count();
    assert!(n >= 16, "only {n} shader tests in tests/extremes");
    let o = tessera(&["run", "tests/extremes", "--quiet", "-v", "--timeout", "60"]);
    assert!(o.status.success(), "{}", text(&o));
    let want = format!("{n} passed, 0 failed, 0 skipped");
    assert!(
        String::from_utf8_lossy(&o.stdout).contains(&want),
        "expected `{want}`\n{}",
        text(&o)
    );
}

/// Under the fast tier every file passes except those `expected-fast.txt` lists, which
/// must fail (the fast tier's looser promises, and one fast-tier bug; see the README).
#[test]
fn shader_tests_under_the_fast_tier_match_expected_fast() {
    let o = tessera(&[
        "run",
        "tests/extremes",
        "--quiet",
        "-v",
        "--timeout",
        "60",
        "--precision",
        "fast",
        "--expect",
        "tests/extremes/expected-fast.txt",
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("precision fast"), "{}", text(&o));
    assert!(out.contains(" 0 skipped"), "{}", text(&o));
}

// ---------------------------------------------------------------------------------------
// Drawing and probing through the engine.

/// Window side of the engine tests.
const W: u32 = 64;

fn ctx(p: Precision) -> Context {
    let mut ctx = Context::with_framebuffer(W, W, true);
    ctx.set_precision(p);
    ctx.clear_color(0.0, 0.0, 0.0, 1.0);
    ctx.clear(gl::COLOR_BUFFER_BIT | gl::DEPTH_BUFFER_BIT);
    ctx
}

fn px(ctx: &Context, x: u32, y: u32) -> [u8; 4] {
    let v = ctx.read_pixels_rgba8(x, y, 1, 1);
    [v[0], v[1], v[2], v[3]]
}

fn draw_ok(ctx: &mut Context, what: &str) {
    assert_eq!(ctx.last_draw_failure(), None, "{what}");
    assert_eq!(ctx.get_error(), None, "{what}");
}

/// NDC coordinate of the centre of pixel `i`.
fn centre(i: u32) -> f32 {
    ((i as f64 + 0.5) / W as f64 * 2.0 - 1.0) as f32
}

/// Compiles and links a program; panics with the logs on failure.
fn program(ctx: &mut Context, vs: &str, fs: &str) -> u32 {
    let p = ctx.create_program();
    for (ty, src) in [(gl::VERTEX_SHADER, vs), (gl::FRAGMENT_SHADER, fs)] {
        let s = ctx.create_shader(ty);
        ctx.shader_source(s, &[src]);
        ctx.compile_shader(s);
        assert_eq!(
            ctx.get_shader_iv(s, gl::COMPILE_STATUS),
            Some(1),
            "{}",
            ctx.get_shader_info_log(s)
        );
        ctx.attach_shader(p, s);
    }
    ctx.link_program(p);
    assert_eq!(
        ctx.get_program_iv(p, gl::LINK_STATUS),
        Some(1),
        "{}",
        ctx.get_program_info_log(p)
    );
    p
}

fn tutorial(name: &str) -> String {
    let path = repo().join("shaders/tutorial").join(name);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The 8-bit value GL stores for colour component `v` (clamped, rounded).
fn unorm8(v: f64) -> u8 {
    (v.clamp(0.0, 1.0) * 255.0).round() as u8
}

/// With `TESSERA_EXTREMES_DUMP` set, prints a probed pixel as
/// `DUMP tier|case|path|x,y|r g b a`, the lines `tests/extremes/llvmpipe_lighting.py`
/// compares with llvmpipe's.
fn dump(prec: Precision, case: &str, path: &str, (x, y): (u32, u32), c: [u8; 4]) {
    if std::env::var_os("TESSERA_EXTREMES_DUMP").is_some() {
        println!(
            "DUMP {prec}|{case}|{path}|{x},{y}|{} {} {} {}",
            c[0], c[1], c[2], c[3]
        );
    }
}

fn assert_rgba(what: &str, got: [u8; 4], want: [f64; 4], tol: u8) {
    let w = want.map(unorm8);
    let ok = got.iter().zip(&w).all(|(&g, &w)| g.abs_diff(w) <= tol);
    assert!(
        ok,
        "{what}: got {got:?}, want {w:?} (from {want:?}, tolerance {tol}/255)"
    );
}

/// Tolerance in 1/255 steps: the precise tier's results differ from the f64 reference by
/// f32 rounding only (one step where the reference falls near a rounding boundary); the
/// fast tier allows 2: its exp2 is off by up to 1.5e-4 relative and its log2 by up to 1.5e-5
/// absolute (docs/accuracy.md), which a pow(x, 128) multiplies by 128 ln 2 into 1.3e-3
/// relative, a third of a step at full intensity.
fn tolerance(p: Precision) -> u8 {
    match p {
        Precision::Precise => 1,
        Precision::Fast | Precision::Draft => 2,
    }
}

// ---------------------------------------------------------------------------------------
// Lighting: GL 2.1 equation 2.1 in f64.

type V3 = [f64; 3];

fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn add(a: V3, b: V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

fn len(a: V3) -> f64 {
    dot(a, a).sqrt()
}

fn unit(a: V3) -> V3 {
    let l = len(a);
    [a[0] / l, a[1] / l, a[2] / l]
}

/// One light's state, in eye coordinates.
#[derive(Clone, Copy, Debug)]
struct Light {
    ambient: V3,
    diffuse: V3,
    specular: V3,
    position: [f64; 4],
    spot_direction: V3,
    spot_exponent: f64,
    spot_cutoff: f64,
    attenuation: V3,
}

const LIGHT: Light = Light {
    ambient: [0.2, 0.15, 0.1],
    diffuse: [1.0, 0.9, 0.8],
    specular: [0.9, 0.9, 1.0],
    position: [0.2, 0.3, 0.8, 1.0],
    spot_direction: [0.0, 0.0, -1.0],
    spot_exponent: 0.0,
    spot_cutoff: 180.0,
    attenuation: [1.0, 0.0, 0.0],
};

/// Material (front), alpha 1.
#[derive(Clone, Copy, Debug)]
struct Material {
    ambient: V3,
    diffuse: V3,
    specular: V3,
    shininess: f64,
}

const MATERIAL: Material = Material {
    ambient: [0.3, 0.2, 0.1],
    diffuse: [0.8, 0.6, 0.4],
    specular: [0.5, 0.4, 0.3],
    shininess: 20.0,
};

/// GL's default light model ambient.
const MODEL_AMBIENT: V3 = [0.2, 0.2, 0.2];

/// Mesa's `gl_LightSource[i].spotCosCutoff`: cos(cutoff) rounded to f32, at least 0.
fn spot_cos_cutoff(l: &Light) -> f64 {
    (l.spot_cutoff.to_radians().cos() as f32).max(0.0) as f64
}

/// `gl_LightSource[i].halfVector`: Mesa's infinite-viewer half vector,
/// normalize(normalize(P.xyz) + (0, 0, 1)), also for positional lights.
fn half_vector(l: &Light) -> V3 {
    let p = unit([l.position[0], l.position[1], l.position[2]]);
    unit(add(p, [0.0, 0.0, 1.0]))
}

/// The fixed-function colour (GL 2.1 eq. 2.1, infinite viewer, one light) of a vertex at
/// eye position `v` with eye normal `n`, clamped. Where GL leaves it open, the values this
/// suite promises: a light at the vertex (VP undefined) keeps its ambient term and loses
/// its diffuse and specular terms (n . VP taken as 0), and a spot light there contributes
/// nothing; a zero normal gives n . VP = 0; with every attenuation coefficient 0 the
/// attenuation is the largest f32 (1/0 would make inf * 0 = NaN of the terms that are 0),
/// so every term that is not 0 saturates.
fn fixed_function(v: V3, n: V3, l: &Light, m: &Material) -> [f64; 4] {
    let mut c = [0.0; 3];
    for k in 0..3 {
        c[k] = m.ambient[k] * MODEL_AMBIENT[k];
    }
    let p = l.position;
    let to = sub([p[0] / p[3], p[1] / p[3], p[2] / p[3]], v);
    let d = len(to);
    let k = l.attenuation;
    let att = (1.0 / (k[0] + k[1] * d + k[2] * d * d)).min(f32::MAX as f64);
    let at_light = d == 0.0;
    let vp = if at_light { [0.0; 3] } else { unit(to) };
    let spot = if l.spot_cutoff == 180.0 {
        1.0
    } else if at_light {
        0.0
    } else {
        let s = -dot(vp, unit(l.spot_direction));
        if s >= spot_cos_cutoff(l) {
            if l.spot_exponent == 0.0 {
                1.0
            } else {
                s.powf(l.spot_exponent)
            }
        } else {
            0.0
        }
    };
    let ndotl = dot(n, vp).max(0.0);
    let h = unit(add(vp, [0.0, 0.0, 1.0]));
    let spec = if ndotl > 0.0 {
        if m.shininess == 0.0 {
            1.0
        } else {
            dot(n, h).max(0.0).powf(m.shininess)
        }
    } else {
        0.0
    };
    for (k, ck) in c.iter_mut().enumerate() {
        let a = m.ambient[k] * l.ambient[k];
        let dd = ndotl * m.diffuse[k] * l.diffuse[k];
        let s = spec * m.specular[k] * l.specular[k];
        // att * spot is at most FLT_MAX: the terms that are 0 stay 0.
        let f = att * spot;
        *ck += if a + dd == 0.0 { 0.0 } else { f * (a + dd) };
        *ck += if s == 0.0 { 0.0 } else { f * s };
    }
    [c[0], c[1], c[2], 1.0].map(|x| x.clamp(0.0, 1.0))
}

/// `pointlight_pixel` / `spotlight_pixel` of the tutorial at one point (points take their
/// vertex's varyings: no interpolation), in f64 as the shaders compute it: per vertex
/// normal = normalize(N), lightDir = normalize(L - V), dist = |L - V|; per fragment n =
/// normalize(normal), NdotL = max(n . normalize(lightDir), 0), and if NdotL > 0 (and, for
/// the spot shader, spotEffect > spotCosCutoff) the attenuated ambient, diffuse and
/// specular terms (pow(max(n . H, 0), shininess), H the built-in half vector).
/// The NaN of normalize(0) (promised by glsl-normalize-zero.shader_test) reaches
/// max(NaN, 0), which is 0 here (GLSL's max is `x < y ? y : x`; Tessera and llvmpipe
/// give 0): the lit terms drop and only the global ambient term remains. pow(0, 0) = 1
/// (glsl-pow-edges.shader_test). An infinite attenuation makes every lit term that is not 0
/// infinite: 1 after the clamp (all of them are positive here).
fn tutorial_pixel(v: V3, n: V3, l: &Light, m: &Material, spot_shader: bool) -> [f64; 4] {
    let mut c = [0.0; 4];
    for k in 0..3 {
        c[k] = MODEL_AMBIENT[k] * m.ambient[k];
    }
    c[3] = 1.0;
    let nn = unit(n);
    let p = l.position;
    let aux = sub([p[0], p[1], p[2]], v);
    let dist = len(aux);
    let ld = unit(aux);
    let ndotl = dot(nn, ld);
    // NaN > 0 is false: max(NaN, 0) = 0.
    let ndotl = if ndotl > 0.0 { ndotl } else { 0.0 };
    if ndotl > 0.0 {
        let mut spot = 1.0;
        if spot_shader {
            let se = dot(unit(l.spot_direction), unit([-ld[0], -ld[1], -ld[2]]));
            if se <= spot_cos_cutoff(l) {
                return c.map(|x| x.clamp(0.0, 1.0));
            }
            spot = if l.spot_exponent == 0.0 {
                1.0
            } else {
                se.powf(l.spot_exponent)
            };
        }
        let k = l.attenuation;
        let att = spot / (k[0] + k[1] * dist + k[2] * dist * dist);
        let ndoth = dot(nn, half_vector(l)).max(0.0);
        let specf = if m.shininess == 0.0 {
            1.0
        } else {
            ndoth.powf(m.shininess)
        };
        for (k, ck) in c.iter_mut().take(3).enumerate() {
            let d = m.diffuse[k] * l.diffuse[k];
            let a = m.ambient[k] * l.ambient[k];
            let s = m.specular[k] * l.specular[k] * specf;
            *ck += att * (d * ndotl + a) + att * s;
        }
        // diffuse.a * NdotL + ambient.a, and the specular alpha: 1 + ... only grows.
        c[3] += att * (ndotl + 1.0) + att * specf;
    }
    c.map(|x| if x.is_nan() { 0.0 } else { x.clamp(0.0, 1.0) })
}

/// Loads a light and the material into GL state. The light's position and spot
/// direction go through the current modelview, which is the identity here.
fn set_lighting(ctx: &mut Context, l: &Light, m: &Material) {
    let f4 = |v: V3| [v[0] as f32, v[1] as f32, v[2] as f32, 1.0];
    ctx.light_fv(gl::LIGHT0, gl::AMBIENT, &f4(l.ambient));
    ctx.light_fv(gl::LIGHT0, gl::DIFFUSE, &f4(l.diffuse));
    ctx.light_fv(gl::LIGHT0, gl::SPECULAR, &f4(l.specular));
    ctx.light_fv(gl::LIGHT0, gl::POSITION, &l.position.map(|x| x as f32));
    ctx.light_fv(
        gl::LIGHT0,
        gl::SPOT_DIRECTION,
        &l.spot_direction.map(|x| x as f32),
    );
    ctx.light_f(gl::LIGHT0, gl::SPOT_EXPONENT, l.spot_exponent as f32);
    ctx.light_f(gl::LIGHT0, gl::SPOT_CUTOFF, l.spot_cutoff as f32);
    ctx.light_f(
        gl::LIGHT0,
        gl::CONSTANT_ATTENUATION,
        l.attenuation[0] as f32,
    );
    ctx.light_f(gl::LIGHT0, gl::LINEAR_ATTENUATION, l.attenuation[1] as f32);
    ctx.light_f(
        gl::LIGHT0,
        gl::QUADRATIC_ATTENUATION,
        l.attenuation[2] as f32,
    );
    ctx.material_fv(gl::FRONT_AND_BACK, gl::AMBIENT, &f4(m.ambient));
    ctx.material_fv(gl::FRONT_AND_BACK, gl::DIFFUSE, &f4(m.diffuse));
    ctx.material_fv(gl::FRONT_AND_BACK, gl::SPECULAR, &f4(m.specular));
    ctx.material_f(gl::FRONT_AND_BACK, gl::SHININESS, m.shininess as f32);
    assert_eq!(ctx.get_error(), None, "lighting state {l:?} {m:?}");
}

/// The points the lighting tests draw: pixel (x, y), eye z (identity matrices: eye
/// coordinates are NDC) and object normal. The depths differ, so a light at one point
/// lights the others from above or below; the last normal faces away from the usual light.
const POINTS: [(u32, u32, f64, V3); 9] = [
    (5, 7, -0.3, [0.0, 0.0, 1.0]),
    (20, 40, 0.1, [0.0, 0.0, 1.0]),
    (33, 33, 0.0, [0.0, 0.0, 1.0]),
    (50, 12, 0.4, [0.0, 0.0, 1.0]),
    (60, 58, -0.6, [0.0, 0.0, 1.0]),
    (41, 22, -0.2, [0.3, -0.2, 0.93]),
    (12, 52, -0.1, [-0.5, 0.1, 0.86]),
    (28, 9, 0.3, [0.0, 0.6, 0.8]),
    (45, 45, -0.4, [0.0, 0.0, -1.0]),
];

/// Points for the spot light just above z = 0 looking along +x: near y = 0, so that the
/// spot factor (cos)^128 spans 0 to 0.9 for x > 0; x < 0 is outside a 90-degree cone.
const SPOT_POINTS: [(u32, u32, f64, V3); 9] = [
    (40, 32, 0.0, [0.0, 0.0, 1.0]),
    (50, 31, 0.0, [0.0, 0.0, 1.0]),
    (60, 32, -0.02, [0.0, 0.0, 1.0]),
    (63, 33, 0.01, [0.0, 0.0, 1.0]),
    (45, 36, 0.0, [0.2, 0.0, 0.98]),
    (34, 32, -0.1, [0.0, 0.0, 1.0]),
    (32, 32, 0.0, [0.0, 0.0, 1.0]),
    (10, 32, 0.0, [0.0, 0.0, 1.0]),
    (20, 30, -0.3, [0.0, 0.0, 1.0]),
];

/// Eye position of a point.
fn eye_of(x: u32, y: u32, z: f64) -> V3 {
    [centre(x) as f64, centre(y) as f64, z]
}

/// How the lighting is evaluated.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Shading {
    /// GL's fixed-function pipeline (the engine's generated shaders).
    Fixed,
    /// The tutorial's `pointlight_pixel` shaders.
    PointPixel,
    /// The tutorial's `spotlight_pixel` shaders.
    SpotPixel,
}

const PATHS: [Shading; 3] = [Shading::Fixed, Shading::PointPixel, Shading::SpotPixel];

/// Draws `points` (pixel, object normal) as GL_POINTS with light `l` and material `m` on
/// `path` under precision `prec`, after `setup` (matrices, GL_NORMALIZE), and checks each
/// pixel against `reference(eye position, eye normal)`. With `TESSERA_EXTREMES_DUMP` set
/// it prints every pixel, for `tests/extremes/llvmpipe_lighting.py`.
#[allow(clippy::too_many_arguments)]
fn check_lighting(
    what: &str,
    prec: Precision,
    path: Shading,
    l: &Light,
    m: &Material,
    points: &[(u32, u32, f64, V3)],
    setup: impl Fn(&mut Context),
    reference: impl Fn(V3, V3) -> [f64; 4],
) {
    let mut ctx = ctx(prec);
    set_lighting(&mut ctx, l, m);
    ctx.enable(gl::LIGHTING);
    ctx.enable(gl::LIGHT0);
    match path {
        Shading::Fixed => {}
        Shading::PointPixel | Shading::SpotPixel => {
            let base = if path == Shading::PointPixel {
                "pointlight_pixel"
            } else {
                "spotlight_pixel"
            };
            let p = program(
                &mut ctx,
                &tutorial(&format!("{base}.vert")),
                &tutorial(&format!("{base}.frag")),
            );
            ctx.use_program(p);
        }
    }
    setup(&mut ctx);
    ctx.begin(gl::POINTS);
    for &(x, y, z, n) in points {
        ctx.normal_3f(n[0] as f32, n[1] as f32, n[2] as f32);
        ctx.vertex_3f(centre(x), centre(y), z as f32);
    }
    ctx.end();
    draw_ok(&mut ctx, what);
    for &(x, y, z, n) in points {
        dump(prec, what, &format!("{path:?}"), (x, y), px(&ctx, x, y));
        let want = reference(eye_of(x, y, z), n);
        assert!(
            want.iter().all(|c| c.is_finite()),
            "{what}: reference {want:?}"
        );
        assert_rgba(
            &format!("{what}, {path:?}, {prec}, point at ({x}, {y}) normal {n:?}"),
            px(&ctx, x, y),
            want,
            tolerance(prec),
        );
    }
}

/// The reference of `path` for light `l` and material `m`.
fn reference_of(path: Shading, l: Light, m: Material) -> impl Fn(V3, V3) -> [f64; 4] {
    move |v, n| match path {
        Shading::Fixed => fixed_function(v, n, &l, &m),
        Shading::PointPixel => tutorial_pixel(v, n, &l, &m, false),
        Shading::SpotPixel => tutorial_pixel(v, n, &l, &m, true),
    }
}

/// Shininess 0 (every lit point gets the full specular term: x^0 = 1, also for
/// n . h = 0, as the fixed-function generator's `ff_pow` and GLSL's pow(x, 0) = 1 do) and
/// 128 (GL's largest, a narrow highlight), fixed function and per-pixel, both tiers,
/// within 1/255 (precise) or 2/255 (fast) of GL's equation in f64.
#[test]
fn shininess_0_and_128() {
    for prec in Precision::ALL {
        for shininess in [0.0, 128.0] {
            let m = Material {
                shininess,
                ..MATERIAL
            };
            for path in PATHS {
                check_lighting(
                    &format!("shininess {shininess}"),
                    prec,
                    path,
                    &LIGHT,
                    &m,
                    &POINTS,
                    |_| {},
                    reference_of(path, LIGHT, m),
                );
            }
        }
    }
}

/// Spot exponent 128 (GL's largest) with a cutoff of 90 degrees (the widest cone; Mesa's
/// spotCosCutoff = max(cos 90, 0) = 6e-17 in f32) and 180 (not a spot light: the exponent
/// is ignored). The light sits just above the plane looking along +x, so points with
/// x > 0 are inside the 90-degree cone (with (cos)^128 from 0 to 0.9) and points with
/// x < 0 outside. Both tiers, 1/255 (precise) or 2/255 (fast).
#[test]
fn spot_exponent_128_cutoff_90_and_180() {
    for prec in Precision::ALL {
        for cutoff in [90.0, 180.0] {
            let l = Light {
                position: [0.0, 0.0, 0.05, 1.0],
                spot_direction: [1.0, 0.0, 0.0],
                spot_exponent: 128.0,
                spot_cutoff: cutoff,
                ..LIGHT
            };
            for path in PATHS {
                check_lighting(
                    &format!("spot exponent 128, cutoff {cutoff}"),
                    prec,
                    path,
                    &l,
                    &MATERIAL,
                    &SPOT_POINTS,
                    |_| {},
                    reference_of(path, l, MATERIAL),
                );
            }
        }
    }
}

/// Every attenuation coefficient 0 (GL allows it; 1 / 0 is infinite): no NaN. Fixed
/// function: every term that is not 0 saturates, the others stay 0 (the attenuation is
/// the largest f32, see `fixed_function`), so a point facing the light is white where
/// all terms are positive. Per-pixel: the shader's own arithmetic, inf * (positive terms)
/// = inf, 1 after the clamp. Both tiers.
#[test]
fn attenuation_all_zero() {
    for prec in Precision::ALL {
        // A light ambient of 0 in green: inf * 0 where nothing else lights that channel.
        let l = Light {
            attenuation: [0.0, 0.0, 0.0],
            ambient: [0.2, 0.0, 0.1],
            ..LIGHT
        };
        for path in PATHS {
            check_lighting(
                "attenuation 0 0 0",
                prec,
                path,
                &l,
                &MATERIAL,
                &POINTS,
                |_| {},
                reference_of(path, l, MATERIAL),
            );
        }
    }
}

/// A positional light exactly at a vertex (distance 0, direction 0 / 0): no NaN. Fixed
/// function: the vertex keeps the global ambient and the light's attenuated ambient term
/// (1 / k0), the diffuse and specular terms drop; a spot light there contributes nothing.
/// Per-pixel: lightDir = normalize(0) = NaN, max(NaN, 0) = 0, only the global ambient
/// term. The other points are lit normally. Both tiers.
#[test]
fn light_at_the_vertex() {
    for prec in Precision::ALL {
        for spot in [false, true] {
            let (x, y, z, _) = POINTS[2];
            let v = eye_of(x, y, z);
            let l = Light {
                position: [v[0], v[1], v[2], 1.0],
                attenuation: [0.5, 0.2, 0.1],
                spot_cutoff: if spot { 60.0 } else { 180.0 },
                spot_exponent: if spot { 2.0 } else { 0.0 },
                ..LIGHT
            };
            for path in PATHS {
                check_lighting(
                    &format!("light at the vertex, spot {spot}"),
                    prec,
                    path,
                    &l,
                    &MATERIAL,
                    &POINTS,
                    |_| {},
                    reference_of(path, l, MATERIAL),
                );
            }
        }
    }
}

/// A zero normal, with and without GL_NORMALIZE: no NaN. Fixed function: n . VP = 0, so
/// only the ambient terms remain (GL's equation as written; with GL_NORMALIZE,
/// normalize(0) = NaN and max(NaN, 0) = 0 give the same). Per-pixel: normal = NaN, the
/// global ambient term only. Both tiers.
#[test]
fn zero_normal() {
    let zero: Vec<(u32, u32, f64, V3)> = POINTS
        .iter()
        .map(|&(x, y, z, _)| (x, y, z, [0.0; 3]))
        .collect();
    for prec in Precision::ALL {
        for normalize in [false, true] {
            for path in PATHS {
                check_lighting(
                    &format!("zero normal, GL_NORMALIZE {normalize}"),
                    prec,
                    path,
                    &LIGHT,
                    &MATERIAL,
                    &zero,
                    |ctx| {
                        if normalize {
                            ctx.enable(gl::NORMALIZE);
                        }
                    },
                    |v, n| match path {
                        Shading::Fixed => fixed_function(v, n, &LIGHT, &MATERIAL),
                        // Only the global ambient term.
                        _ => {
                            let a = MATERIAL.ambient;
                            [
                                a[0] * MODEL_AMBIENT[0],
                                a[1] * MODEL_AMBIENT[1],
                                a[2] * MODEL_AMBIENT[2],
                                1.0,
                            ]
                        }
                    },
                );
            }
        }
    }
}

/// A non-invertible modelview (glScale(1, 1, 0)): gl_NormalMatrix has no inverse to come
/// from. Promise: it is the identity (Mesa's rule: `_math_matrix_analyse` falls back to
/// the identity inverse), so normals pass unchanged; eye positions are flattened to
/// z = 0, and the light, set before the scale, is unchanged. No NaN,
/// no crash, the same colours as with an identity modelview. With GL_NORMALIZE too. Both
/// tiers.
#[test]
fn singular_modelview() {
    for prec in Precision::ALL {
        for normalize in [false, true] {
            for path in PATHS {
                check_lighting(
                    &format!("glScale(1, 1, 0), GL_NORMALIZE {normalize}"),
                    prec,
                    path,
                    &LIGHT,
                    &MATERIAL,
                    &POINTS,
                    |ctx| {
                        ctx.matrix_mode(gl::MODELVIEW);
                        ctx.scale_f(1.0, 1.0, 0.0);
                        if normalize {
                            ctx.enable(gl::NORMALIZE);
                        }
                    },
                    {
                        let r = reference_of(path, LIGHT, MATERIAL);
                        move |v: V3, n: V3| r([v[0], v[1], 0.0], n)
                    },
                );
            }
        }
    }
}

// ---------------------------------------------------------------------------------------
// Depth range.

/// Draws a quad over pixel columns [x0, x1) at NDC depth `z`.
fn column_quad(ctx: &mut Context, x0: u32, x1: u32, z: f32) {
    let (l, r) = (
        x0 as f32 / W as f32 * 2.0 - 1.0,
        x1 as f32 / W as f32 * 2.0 - 1.0,
    );
    ctx.begin(gl::QUADS);
    ctx.vertex_3f(l, -1.0, z);
    ctx.vertex_3f(r, -1.0, z);
    ctx.vertex_3f(r, 1.0, z);
    ctx.vertex_3f(l, 1.0, z);
    ctx.end();
}

/// The value a 24-bit depth buffer stores for window depth `d` (GL 2.1 2.12.1).
fn depth24(d: f64) -> f64 {
    let max = f64::from((1u32 << 24) - 1);
    (d.clamp(0.0, 1.0) * max).round() / max
}

/// glDepthRange(0, 0), (1, 1), (1, 0) (reversed) and (0, 1), with quads at NDC z = -1 and
/// 1 (on the near and far planes, which clipping keeps: -w <= z <= w is inclusive), -0.5
/// and 0.5. GL 2.1 (2.12.1) defines every case: window z = n + (f - n)(z + 1) / 2.
/// Promise (both tiers): the stored depth is that value rounded to the 24-bit buffer, read
/// back (in f32) within 1e-7, 1.7 steps of the buffer, `gl_FragCoord.z` is the same (red = its
/// 8-bit value, within 1/255), `gl_DepthRange.diff` is f - n (green = diff / 2 + 1/2, within
/// 1/255), and with the reversed range GL_LESS keeps the quad farther in NDC.
#[test]
fn depth_range_edges() {
    const VS: &str = "void main() { gl_Position = gl_Vertex; }";
    const FS: &str = "void main() {\n\
        gl_FragColor = vec4(gl_FragCoord.z, gl_DepthRange.diff * 0.5 + 0.5, 0.0, 1.0);\n\
        }";
    let zs = [-1.0f32, -0.5, 0.5, 1.0];
    for prec in Precision::ALL {
        for (n, f) in [(0.0, 0.0), (1.0, 1.0), (1.0, 0.0), (0.0, 1.0)] {
            let what = format!("glDepthRange({n}, {f}), {prec}");
            let mut ctx = ctx(prec);
            let p = program(&mut ctx, VS, FS);
            ctx.use_program(p);
            ctx.enable(gl::DEPTH_TEST);
            ctx.depth_func(gl::ALWAYS);
            ctx.depth_range(n, f);
            for (i, &z) in zs.iter().enumerate() {
                column_quad(&mut ctx, i as u32 * 16, i as u32 * 16 + 16, z);
            }
            draw_ok(&mut ctx, &what);
            for (i, &z) in zs.iter().enumerate() {
                let (x, y) = (i as u32 * 16 + 8, 30);
                let case = format!("glDepthRange({n}, {f}): z = {z}");
                dump(prec, &case, "Shader", (x, y), px(&ctx, x, y));
                let want = n + (f - n) * (f64::from(z) + 1.0) / 2.0;
                let got = f64::from(ctx.read_depth(x, y));
                assert!(
                    (got - depth24(want)).abs() <= 1e-7,
                    "{what}: z = {z}: depth {got}, want {want}"
                );
                assert_rgba(
                    &format!("{what}: z = {z}: gl_FragCoord.z, gl_DepthRange.diff"),
                    px(&ctx, x, y),
                    [want, (f - n) * 0.5 + 0.5, 0.0, 1.0],
                    1,
                );
            }
        }
        // Reversed: the quad at NDC 0.5 lands at depth 0.25, in front of the one at -0.5.
        let mut ctx = ctx(prec);
        ctx.enable(gl::DEPTH_TEST);
        ctx.depth_func(gl::LESS);
        ctx.depth_range(1.0, 0.0);
        ctx.color_3f(1.0, 0.0, 0.0);
        column_quad(&mut ctx, 0, W, -0.5);
        ctx.color_3f(0.0, 1.0, 0.0);
        column_quad(&mut ctx, 0, W, 0.5);
        draw_ok(&mut ctx, "reversed range");
        assert_eq!(px(&ctx, 20, 20), [0, 255, 0, 255], "reversed range, {prec}");
        // glDepthRange(0, 0) with GL_LESS: the second quad ties at 0 and fails.
        let mut ctx = ctx_with_range(prec, 0.0, 0.0);
        ctx.color_3f(1.0, 0.0, 0.0);
        column_quad(&mut ctx, 0, W, 0.5);
        ctx.color_3f(0.0, 1.0, 0.0);
        column_quad(&mut ctx, 0, W, -0.5);
        draw_ok(&mut ctx, "range (0, 0)");
        assert_eq!(px(&ctx, 20, 20), [255, 0, 0, 255], "range (0, 0), {prec}");
    }
}

fn ctx_with_range(prec: Precision, n: f64, f: f64) -> Context {
    let mut ctx = ctx(prec);
    ctx.enable(gl::DEPTH_TEST);
    ctx.depth_func(gl::LESS);
    ctx.depth_range(n, f);
    ctx
}

// ---------------------------------------------------------------------------------------
// Textures.

/// The wrap modes of GL 2.1 with their names.
const WRAPS: [(u32, &str); 5] = [
    (gl::REPEAT, "REPEAT"),
    (gl::CLAMP, "CLAMP"),
    (gl::CLAMP_TO_EDGE, "CLAMP_TO_EDGE"),
    (gl::CLAMP_TO_BORDER, "CLAMP_TO_BORDER"),
    (gl::MIRRORED_REPEAT, "MIRRORED_REPEAT"),
];

const BORDER: [f64; 4] = [0.2, 0.4, 0.6, 0.8];

/// Texels (index along s, or None for the border colour) and weights GL 2.1 (3.8.7, 3.8.8)
/// gives coordinate `s` on an axis of `n` texels, in f64: REPEAT and MIRRORED_REPEAT
/// act on the fractional part (the integer part is ignored), the clamps clamp s first;
/// LINEAR takes floor(u - 1/2) and the next texel, REPEAT wraps their indices, CLAMP and
/// CLAMP_TO_BORDER read the border outside [0, n), the others clamp the index.
fn gl_axis(s: f64, n: usize, wrap: u32, linear: bool) -> Vec<(Option<usize>, f64)> {
    let nf = n as f64;
    let s = match wrap {
        gl::REPEAT => s - s.floor(),
        gl::MIRRORED_REPEAT => {
            let f = s.floor();
            if f.rem_euclid(2.0) == 0.0 {
                s - f
            } else {
                1.0 - (s - f)
            }
        }
        gl::CLAMP => s.clamp(0.0, 1.0),
        gl::CLAMP_TO_EDGE => s.clamp(0.5 / nf, 1.0 - 0.5 / nf),
        _ => s.clamp(-0.5 / nf, 1.0 + 0.5 / nf),
    };
    let u = s * nf;
    let fix = |i: i64| -> Option<usize> {
        match wrap {
            gl::REPEAT => Some(i.rem_euclid(n as i64) as usize),
            gl::CLAMP | gl::CLAMP_TO_BORDER => (0..n as i64).contains(&i).then_some(i as usize),
            _ => Some(i.clamp(0, n as i64 - 1) as usize),
        }
    };
    if linear {
        let v = u - 0.5;
        let i0 = v.floor();
        let a = v - i0;
        vec![(fix(i0 as i64), 1.0 - a), (fix(i0 as i64 + 1), a)]
    } else {
        let mut i = u.floor() as i64;
        // CLAMP with NEAREST: s = 1 is the last texel, not the border.
        if wrap == gl::CLAMP && i == n as i64 {
            i -= 1;
        }
        vec![(fix(i), 1.0)]
    }
}

/// A fragment shader sampling unit 0 at the uniform coordinate `st` (zero derivatives:
/// lambda = -inf, the magnification filter).
const SAMPLE_AT_FS: &str = "uniform sampler2D tex;\n\
    uniform vec2 st;\n\
    void main() { gl_FragColor = texture2D(tex, st); }";

const PASS_VS: &str = "varying vec2 tc;\n\
    void main() { gl_Position = gl_Vertex; tc = gl_MultiTexCoord0.xy; }";

/// Draws the window-filling quad with texture coordinates [0, 1]^2.
fn textured_window(ctx: &mut Context) {
    ctx.begin(gl::QUADS);
    for (x, y) in [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)] {
        ctx.tex_coord_2f(x, y);
        ctx.vertex_2f(x * 2.0 - 1.0, y * 2.0 - 1.0);
    }
    ctx.end();
}

/// Every wrap mode (REPEAT, CLAMP, CLAMP_TO_EDGE, CLAMP_TO_BORDER, MIRRORED_REPEAT) with
/// NEAREST and LINEAR at s = +-1e10 and +-1e30 (integers in f32), on a 3x2 texture (a
/// non-power-of-two width: red, green, blue in row 0) at t = 1/4, the centre of row 0.
/// GL 2.1 defines every case (`gl_axis`). Promise (both tiers): GL's result within 1/255:
/// REPEAT and MIRRORED_REPEAT sample s = 0 (NEAREST red; LINEAR REPEAT half blue, half
/// red; LINEAR MIRRORED_REPEAT red), CLAMP blends with the border under LINEAR,
/// CLAMP_TO_EDGE gives the edge texel, CLAMP_TO_BORDER the border colour.
#[test]
fn wrap_modes_at_huge_coordinates() {
    let texels: [[u8; 4]; 6] = [
        [255, 0, 0, 255],
        [0, 255, 0, 255],
        [0, 0, 255, 255],
        [255, 255, 255, 255],
        [255, 255, 255, 255],
        [255, 255, 255, 255],
    ];
    let bytes: Vec<u8> = texels.concat();
    let colour = |i: Option<usize>| -> [f64; 4] {
        match i {
            Some(i) => texels[i].map(|c| f64::from(c) / 255.0),
            None => BORDER,
        }
    };
    for prec in Precision::ALL {
        let mut ctx = ctx(prec);
        let p = program(&mut ctx, PASS_VS, SAMPLE_AT_FS);
        ctx.use_program(p);
        let tex = ctx.gen_textures(1)[0];
        ctx.bind_texture(gl::TEXTURE_2D, tex);
        ctx.tex_image_2d(
            gl::TEXTURE_2D,
            0,
            gl::RGBA8 as i32,
            3,
            2,
            0,
            gl::RGBA,
            gl::UNSIGNED_BYTE,
            Pixels::U8(&bytes),
        );
        ctx.tex_parameter_fv(
            gl::TEXTURE_2D,
            gl::TEXTURE_BORDER_COLOR,
            &BORDER.map(|c| c as f32),
        );
        ctx.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_WRAP_T, gl::CLAMP_TO_EDGE as i32);
        let st = ctx.get_uniform_location(p, "st");
        for (wrap, wrap_name) in WRAPS {
            ctx.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_WRAP_S, wrap as i32);
            for (filter, linear) in [(gl::NEAREST, false), (gl::LINEAR, true)] {
                ctx.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_MIN_FILTER, filter as i32);
                ctx.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_MAG_FILTER, filter as i32);
                for s in [1e10f32, -1e10, 1e30, -1e30] {
                    ctx.uniform_2f(st, s, 0.25);
                    textured_window(&mut ctx);
                    let case = format!("{wrap_name}, linear {linear}, s = {s:e}");
                    let what = format!("{case}, {prec}");
                    draw_ok(&mut ctx, &what);
                    dump(prec, &case, "Shader", (32, 32), px(&ctx, 32, 32));
                    let mut want = [0.0; 4];
                    for (i, w) in gl_axis(f64::from(s), 3, wrap, linear) {
                        let c = colour(i);
                        for k in 0..4 {
                            want[k] += w * c[k];
                        }
                    }
                    assert_rgba(&what, px(&ctx, 32, 32), want, 1);
                    assert_rgba(&what, px(&ctx, 3, 60), want, 1);
                }
            }
        }
    }
}

/// Uploads a solid RGBA8 image of `w` x `h` as `level` of the bound 2D texture.
fn solid_level(ctx: &mut Context, level: i32, w: i32, h: i32, c: [u8; 4]) {
    let bytes: Vec<u8> = std::iter::repeat_n(c, (w * h) as usize).flatten().collect();
    ctx.tex_image_2d(
        gl::TEXTURE_2D,
        level,
        gl::RGBA8 as i32,
        w,
        h,
        0,
        gl::RGBA,
        gl::UNSIGNED_BYTE,
        Pixels::U8(&bytes),
    );
}

const BIAS_FS: &str = "uniform sampler2D tex;\n\
    uniform float bias;\n\
    varying vec2 tc;\n\
    void main() { gl_FragColor = texture2D(tex, tc, bias); }";

/// The level GL 2.1 (3.8.8) selects with NEAREST_MIPMAP_NEAREST for lambda, with the
/// minification/magnification switch at c = 0 (GL_NEAREST magnification) and q levels.
fn gl_level(lambda: f64, last: usize) -> usize {
    let lambda = lambda.clamp(-1000.0, 1000.0);
    if lambda <= 0.0 {
        0
    } else {
        ((lambda + 0.5).ceil() - 1.0).clamp(0.0, last as f64) as usize
    }
}

/// A mipmapped non-power-of-two texture (5x3, 2x1, 1x1: red, green, blue) under
/// NEAREST_MIPMAP_NEAREST over the 64x64 window (rho = 5/64: lambda = log2(5/64) + bias),
/// with biases -1e30, 0, 4.7, 5, 6.5 and 1e30 (lambda -1e30, -3.7, 1.02, 1.32, 2.82, 1e30:
/// away from the level boundaries, so that an approximated rho, which GL allows, selects
/// the same level); then GL_LINEAR_MIPMAP_LINEAR at +-1e30, and glGenerateMipmap's levels
/// of a solid 5x3 image at bias 1e30. GL 2.1 / GL 2.0 NPOT
/// defines all of it (level sizes floor(w / 2^i)). Promise (both tiers): the level GL
/// selects (`gl_level`), exact colours; a bias of 1e30 clamps to the last level, -1e30
/// magnifies level 0, no NaN.
#[test]
fn npot_mipmaps_under_huge_lod_bias() {
    let colours = [[255, 0, 0, 255], [0, 255, 0, 255], [0, 0, 255, 255]];
    for prec in Precision::ALL {
        let mut ctx = ctx(prec);
        let p = program(&mut ctx, PASS_VS, BIAS_FS);
        ctx.use_program(p);
        let bias = ctx.get_uniform_location(p, "bias");
        let tex = ctx.gen_textures(1)[0];
        ctx.bind_texture(gl::TEXTURE_2D, tex);
        for (level, (w, h)) in [(5, 3), (2, 1), (1, 1)].into_iter().enumerate() {
            solid_level(&mut ctx, level as i32, w, h, colours[level]);
        }
        ctx.tex_parameter_i(
            gl::TEXTURE_2D,
            gl::TEXTURE_MIN_FILTER,
            gl::NEAREST_MIPMAP_NEAREST as i32,
        );
        ctx.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_MAG_FILTER, gl::NEAREST as i32);
        for b in [-1e30f32, 0.0, 4.7, 5.0, 6.5, 1e30] {
            ctx.uniform_1f(bias, b);
            textured_window(&mut ctx);
            let case = format!("5x3 mipmaps, bias {b:e}");
            let what = format!("{case}, {prec}");
            draw_ok(&mut ctx, &what);
            dump(prec, &case, "Shader", (31, 40), px(&ctx, 31, 40));
            let level = gl_level((5.0f64 / 64.0).log2() + f64::from(b), 2);
            for (x, y) in [(1, 1), (31, 40), (62, 20)] {
                assert_eq!(px(&ctx, x, y), colours[level], "{what}: level {level}");
            }
        }
        ctx.tex_parameter_i(
            gl::TEXTURE_2D,
            gl::TEXTURE_MIN_FILTER,
            gl::LINEAR_MIPMAP_LINEAR as i32,
        );
        ctx.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_MAG_FILTER, gl::LINEAR as i32);
        for (b, want) in [(1e30f32, colours[2]), (-1e30, colours[0])] {
            ctx.uniform_1f(bias, b);
            textured_window(&mut ctx);
            let case = format!("5x3 mipmaps, LINEAR_MIPMAP_LINEAR, bias {b:e}");
            let what = format!("{case}, {prec}");
            draw_ok(&mut ctx, &what);
            dump(prec, &case, "Shader", (31, 40), px(&ctx, 31, 40));
            assert_eq!(px(&ctx, 31, 40), want, "{what}");
        }
        solid_level(&mut ctx, 0, 5, 3, [10, 200, 30, 255]);
        ctx.generate_mipmap(gl::TEXTURE_2D);
        assert_eq!(ctx.get_error(), None, "glGenerateMipmap on 5x3");
        ctx.uniform_1f(bias, 1e30);
        textured_window(&mut ctx);
        draw_ok(&mut ctx, "generated levels");
        dump(
            prec,
            "generated levels",
            "Shader",
            (31, 40),
            px(&ctx, 31, 40),
        );
        assert_eq!(
            px(&ctx, 31, 40),
            [10, 200, 30, 255],
            "generated levels, {prec}"
        );
    }
}

/// A 1x1 texture, complete under every minification filter (its one level is the whole
/// pyramid), with LINEAR_MIPMAP_LINEAR, biases +-1e30 and coordinates +-1e10 under every
/// wrap mode. GL 2.1 defines it: the texel itself, except that CLAMP (LINEAR) and
/// CLAMP_TO_BORDER blend in or return the border (`gl_axis` on both axes). Promise (both
/// tiers): those values within 1/255; glGenerateMipmap on it changes nothing.
#[test]
fn one_by_one_texture_with_mipmaps() {
    let texel = [64u8, 128, 192, 255];
    let texel_f = texel.map(|c| f64::from(c) / 255.0);
    for prec in Precision::ALL {
        let mut ctx = ctx(prec);
        let p = program(&mut ctx, PASS_VS, SAMPLE_AT_FS);
        ctx.use_program(p);
        let st = ctx.get_uniform_location(p, "st");
        let tex = ctx.gen_textures(1)[0];
        ctx.bind_texture(gl::TEXTURE_2D, tex);
        solid_level(&mut ctx, 0, 1, 1, texel);
        ctx.generate_mipmap(gl::TEXTURE_2D);
        assert_eq!(ctx.get_error(), None, "glGenerateMipmap on 1x1");
        ctx.tex_parameter_fv(
            gl::TEXTURE_2D,
            gl::TEXTURE_BORDER_COLOR,
            &BORDER.map(|c| c as f32),
        );
        for (filter, linear) in [
            (gl::NEAREST_MIPMAP_NEAREST, false),
            (gl::LINEAR_MIPMAP_LINEAR, true),
        ] {
            ctx.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_MIN_FILTER, filter as i32);
            let mag = if linear { gl::LINEAR } else { gl::NEAREST };
            ctx.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_MAG_FILTER, mag as i32);
            for (wrap, wrap_name) in WRAPS {
                ctx.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_WRAP_S, wrap as i32);
                ctx.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_WRAP_T, wrap as i32);
                for (s, t) in [(0.5f32, 0.5f32), (1e10, -1e10), (-1e10, 0.5), (1e30, 1e30)] {
                    ctx.uniform_2f(st, s, t);
                    textured_window(&mut ctx);
                    let case = format!("1x1, {wrap_name}, linear {linear}, ({s:e}, {t:e})");
                    let what = format!("{case}, {prec}");
                    draw_ok(&mut ctx, &what);
                    dump(prec, &case, "Shader", (20, 44), px(&ctx, 20, 44));
                    let mut want = [0.0; 4];
                    for (i, wi) in gl_axis(f64::from(s), 1, wrap, linear) {
                        for (j, wj) in gl_axis(f64::from(t), 1, wrap, linear) {
                            let c = match (i, j) {
                                (Some(_), Some(_)) => texel_f,
                                _ => BORDER,
                            };
                            for k in 0..4 {
                                want[k] += wi * wj * c[k];
                            }
                        }
                    }
                    assert_rgba(&what, px(&ctx, 20, 44), want, 1);
                }
            }
        }
        // Huge biases through texture2D(s, c, bias) on the one-level pyramid.
        let p = program(&mut ctx, PASS_VS, BIAS_FS);
        ctx.use_program(p);
        let bias = ctx.get_uniform_location(p, "bias");
        ctx.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_WRAP_S, gl::REPEAT as i32);
        ctx.tex_parameter_i(gl::TEXTURE_2D, gl::TEXTURE_WRAP_T, gl::REPEAT as i32);
        for b in [1e30f32, -1e30] {
            ctx.uniform_1f(bias, b);
            textured_window(&mut ctx);
            draw_ok(&mut ctx, "1x1 bias");
            assert_eq!(px(&ctx, 50, 10), texel, "1x1, bias {b:e}, {prec}");
        }
    }
}
