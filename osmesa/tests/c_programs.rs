//! The C programs of `tests/c/`, each compiled once against Mesa's headers and library and run
//! against Mesa's `libOSMesa.so.8` and ours; ours must give Mesa's images and values within
//! the tolerance each test states (`support` explains the set-up).

mod support;

use std::ffi::OsStr;
use std::path::Path;

use support::{assert_none, compare_images, compare_values, compile, run, Lib, Rule, Tolerance};

/// Both runs of `program` (`tests/c/<program>.c`) with `args` after the output directory;
/// `None` when a prerequisite is missing (already reported).
fn both(program: &str, args: &[&OsStr]) -> Option<(std::path::PathBuf, std::path::PathBuf)> {
    let bin = compile(program)?;
    let mesa = run(&bin, program, Lib::Mesa, args);
    let ours = run(&bin, program, Lib::Ours, args);
    Some((mesa, ours))
}

fn shader_dir() -> std::path::PathBuf {
    support::repo().join("shaders/tutorial")
}

/// Program 1: the tutorial's setup chapters. The toon frame is the tutorial scene at 128x128:
/// the scene tolerance of `docs/testing.md` (at most 4 pixels beyond 2/255 on a band
/// threshold or silhouette, 100 beyond 1/255), scaled down it is at most 2 and 25. The quads of
/// the uniform and attribute examples are flat colours and a linear gradient, so only
/// rounding (1/255) may differ. The shader logs' wording is the implementation's; their
/// presence, the statuses and every GL error are compared exactly.
#[test]
fn tutorial_setup_chapter() {
    let dir = shader_dir();
    let Some((mesa, ours)) = both("tutorial_setup", &[dir.as_os_str()]) else {
        return;
    };
    // 0.3 * 255 = 76.5: the uniform example's sums fall half-way between two steps.
    let mut failures = compare_values(&mesa, &ours, &[Rule::Within("uniform_pixel", 1.0)]);
    failures.extend(compare_images(
        &mesa,
        &ours,
        &["toon3"],
        Tolerance(&[(1, 25), (2, 2)]),
    ));
    failures.extend(compare_images(
        &mesa,
        &ours,
        &["uniforms", "attribute_immediate", "attribute_arrays"],
        Tolerance::ROUNDING,
    ));
    assert_none("tutorial_setup", &failures);
}

/// Program 2: fixed-function lighting. Per-vertex lighting is f32 arithmetic in both; a
/// different but correct evaluation order moves a Gouraud-interpolated channel by one step,
/// and a silhouette or depth tie (the cone on the floor) may go either way: one step anywhere,
/// more on at most 64 of the 25,600 pixels (0.25%), nothing beyond 8/255. Lines and points:
/// GL lets their rasterization vary (diamond exit or quads, GL 2.1 section 3.4), so 40 pixels
/// may differ by more than 2/255. Measured: no pixel beyond 1/255 in any of the four images.
/// The eye-space light queries are f32 matrix products: 1e-5.
#[test]
fn fixed_function_lit_scene() {
    let Some((mesa, ours)) = both("fixed_function", &[]) else {
        return;
    };
    let mut failures = compare_values(
        &mesa,
        &ours,
        &[
            Rule::Within("light1_eye_position", 1e-5),
            Rule::Within("light2_eye_spot_direction", 1e-5),
        ],
    );
    failures.extend(compare_images(
        &mesa,
        &ours,
        &["lit_smooth", "lit_flat", "lit_two_sided"],
        Tolerance(&[(1, 64), (8, 0)]),
    ));
    failures.extend(compare_images(
        &mesa,
        &ours,
        &["lines_points"],
        Tolerance(&[(2, 40)]),
    ));
    assert_none("fixed_function", &failures);
}

/// Program 3: VBOs with glDrawElements. Colours interpolated linearly over flat triangles:
/// one rounding step on at most 2% of the 9216 pixels, none beyond; the buffer queries and
/// every GL error exactly.
#[test]
fn vbos_with_draw_elements() {
    let Some((mesa, ours)) = both("vbo", &[]) else {
        return;
    };
    let mut failures = compare_values(&mesa, &ours, &[]);
    failures.extend(compare_images(
        &mesa,
        &ours,
        &[
            "uint",
            "ushort",
            "ubyte",
            "uint_offset",
            "range",
            "after_map",
            "two_buffers",
        ],
        Tolerance(&[(1, 184), (2, 0)]),
    ));
    assert_none("vbo", &failures);
}

/// Program 4: uniforms and attributes. The image is interpolated colours, a nearest-filtered
/// texture and blending: one rounding step on at most 2% of the pixels; a texel boundary
/// that falls on a pixel centre may go either way, so 24 pixels may differ more. Names,
/// types, sizes, read-back values and errors exactly.
#[test]
fn shaders_with_uniforms_and_attributes() {
    let Some((mesa, ours)) = both("shaders", &[]) else {
        return;
    };
    let mut failures = compare_values(&mesa, &ours, &[]);
    failures.extend(compare_images(
        &mesa,
        &ours,
        &["uniforms_attributes", "inverted_unnormalized"],
        Tolerance(&[(1, 184), (2, 24)]),
    ));
    assert_none("shaders", &failures);
}

/// ARB assembly programs: a lit vertex program on state bindings and parameters, a textured
/// fragment program with `TXP` and `KIL`, each with fixed function for the other stage, and
/// both; load errors, queries and parameter read-back. Values exactly but for the two that
/// are the implementation's; images within rounding (one step: the program drawn as
/// triangles, so both implementations interpolate the same per-vertex values).
#[test]
fn arb_vertex_and_fragment_programs() {
    let Some((mesa, ours)) = both("arb_programs", &[]) else {
        return;
    };
    let mut failures = compare_values(
        &mesa,
        &ours,
        &[
            Rule::Ours(
                "vp_lit_instructions",
                "19",
                "Mesa counts its END opcode; the specification counts the program's 19",
            ),
            Rule::Any(
                "bad_error_position",
                "Mesa's position is past the start of the undeclared name; ours is its start \
                 (engine test `load_errors_set_position_and_string_and_keep_the_program`)",
            ),
        ],
    );
    failures.extend(compare_images(
        &mesa,
        &ours,
        &[
            "vp_lit_fixed_fragment",
            "vp_lit_fp_tex",
            "fixed_vertex_fp_tex",
            "vp_plain_fp_plain",
            "after_bad_load",
        ],
        Tolerance::ROUNDING,
    ));
    assert_none("arb_programs", &failures);
}

/// One buffer a `formats` run dumped: `buffer_NAME type bpp width height stride total`.
struct Layout {
    ty: u32,
    bpp: usize,
    width: usize,
    height: usize,
    stride: usize,
    total: usize,
}

fn layouts(dir: &Path) -> Vec<(String, Layout)> {
    support::values(dir)
        .into_iter()
        .filter_map(|(k, v)| {
            let name = k.strip_prefix("buffer_")?.to_string();
            let f: Vec<&str> = v.split_whitespace().collect();
            let num = |i: usize| f.get(i).and_then(|x| x.parse::<usize>().ok());
            let ty = u32::from_str_radix(f.first()?.trim_start_matches("0x"), 16).ok()?;
            Some((
                name,
                Layout {
                    ty,
                    bpp: num(1)?,
                    width: num(2)?,
                    height: num(3)?,
                    stride: num(4)?,
                    total: num(5)?,
                },
            ))
        })
        .collect()
}

/// The elements of one pixel as fractions of full scale, for the buffer type.
fn channels(ty: u32, px: &[u8]) -> Vec<f64> {
    const UNSIGNED_SHORT: u32 = 0x1403;
    const FLOAT: u32 = 0x1406;
    const UNSIGNED_SHORT_5_6_5: u32 = 0x8363;
    match ty {
        UNSIGNED_SHORT => px
            .chunks_exact(2)
            .map(|c| u16::from_le_bytes([c[0], c[1]]) as f64 / 65535.0)
            .collect(),
        FLOAT => px
            .chunks_exact(4)
            .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]) as f64)
            .collect(),
        UNSIGNED_SHORT_5_6_5 => {
            let v = u16::from_le_bytes([px[0], px[1]]);
            vec![
                (v >> 11) as f64 / 31.0,
                ((v >> 5) & 63) as f64 / 63.0,
                (v & 31) as f64 / 31.0,
            ]
        }
        _ => px.iter().map(|&b| b as f64 / 255.0).collect(),
    }
}

/// The pixels of a dumped buffer in memory order (rows as stored), as element fractions.
fn pixels(l: &Layout, bytes: &[u8]) -> Option<Vec<Vec<f64>>> {
    let mut out = Vec::with_capacity(l.width * l.height);
    for row in 0..l.height {
        for x in 0..l.width {
            let at = row * l.stride + x * l.bpp;
            out.push(channels(l.ty, bytes.get(at..at + l.bpp)?));
        }
    }
    Some(out)
}

/// Where each element of a format comes from in RGBA (`GL/osmesa.h`: OSMESA_BGRA is B, G, R,
/// A in memory; ARGB is A, R, G, B; RGB_565 packs R in the high bits).
fn order(format: &str) -> Option<&'static [usize]> {
    Some(match format {
        "rgba" => &[0, 1, 2, 3],
        "bgra" => &[2, 1, 0, 3],
        "argb" => &[3, 0, 1, 2],
        "rgb" | "rgb_565" => &[0, 1, 2],
        "bgr" => &[2, 1, 0],
        _ => return None,
    })
}

/// Splits `rgb_ushort_ydown` into ("rgb", "ushort", "_ydown") and `rgb_565` into
/// ("rgb_565", "ubyte", ""); `resized` (RGBA bytes, its own reference) into ("rgba",
/// "resized", "").
fn parse_buffer_name(name: &str) -> Option<(&str, &str, &str)> {
    if name == "resized" {
        return Some(("rgba", "resized", ""));
    }
    if let Some(variant) = name.strip_prefix("rgb_565") {
        return Some(("rgb_565", "ubyte", variant));
    }
    let (format, rest) = name.split_once('_')?;
    let (ty, variant) = match rest.find('_') {
        Some(i) => (&rest[..i], &rest[i..]),
        None => (rest, ""),
    };
    Some((format, ty, variant))
}

/// Checks a dumped buffer: its pixels against the expected RGBA pixels reordered for its
/// format, within `step` of full scale; every byte outside the image (row padding past the
/// width, the guard after the last row) untouched. Returns the largest difference in 1/255
/// steps.
fn check_buffer(
    name: &str,
    l: &Layout,
    bytes: &[u8],
    rgba: &[Vec<f64>],
    order: &[usize],
    step: f64,
) -> Result<f64, String> {
    if bytes.len() != l.total {
        return Err(format!(
            "{name}: {} bytes, expected {}",
            bytes.len(),
            l.total
        ));
    }
    let row_bytes = l.width * l.bpp;
    for (i, &b) in bytes.iter().enumerate() {
        let (row, col) = (i / l.stride, i % l.stride);
        if !(row < l.height && col < row_bytes) && b != 0xA5 {
            return Err(format!(
                "{name}: byte {i} (row {row}, offset {col}) outside the image was written: {b:#04x}"
            ));
        }
    }
    let got = pixels(l, bytes).ok_or_else(|| format!("{name}: short buffer"))?;
    let mut largest = 0.0f64;
    for (i, (g, want)) in got.iter().zip(rgba).enumerate() {
        for (e, &src) in order.iter().enumerate() {
            let (a, b) = (want.get(src).copied().unwrap_or(f64::NAN), g[e]);
            let d = (a - b).abs();
            largest = largest.max(d * 255.0);
            if d.is_nan() || d > step + 1e-6 {
                return Err(format!(
                    "{name}: pixel ({}, memory row {}) element {e}: {b:.4}, expected {a:.4}",
                    i % l.width,
                    i / l.width
                ));
            }
        }
    }
    Ok(largest)
}

/// Program 5: every format and type of OSMesaMakeCurrent, with ROW_LENGTH and Y_UP, checked
/// in the caller's buffer. The reference for a buffer is Mesa's OSMESA_RGBA buffer of the
/// same type and layout, reordered as `GL/osmesa.h` defines the format: Mesa 22.3 itself
/// writes OSMESA_RGB with GL_UNSIGNED_BYTE and _SHORT wrongly, and BGRA and ARGB with
/// GL_UNSIGNED_SHORT and GL_FLOAT in RGBA order (printed below, not failed), and refuses
/// OSMESA_BGR, which Wine needs. Tolerance: one 8-bit step of full scale per element (ours may
/// keep 8 bits per channel and widen them for 16-bit and float buffers), one 5-bit step for
/// 565; bytes outside the image exactly untouched. The resize and release values exactly.
#[test]
fn every_buffer_format_and_type() {
    let Some((mesa, ours)) = both("formats", &[]) else {
        return;
    };
    let bgr_why = "Wine needs OSMESA_BGR; Mesa 22.3 refuses it";
    let mut failures = compare_values(
        &mesa,
        &ours,
        &[
            Rule::OursOnly("bgr_ubyte", bgr_why),
            Rule::OursOnly("error bgr_ubyte", bgr_why),
            Rule::OursOnly("buffer_bgr_ubyte", bgr_why),
            Rule::Ours(
                "refuse_too_wide",
                "0",
                "the engine's surfaces are at most 8192 wide; Mesa does not check",
            ),
            Rule::Any(
                "resize_back_pixel",
                "what a framebuffer holds when it is made current again is undefined",
            ),
        ],
    );
    let read =
        |dir: &Path, name: &str| std::fs::read(dir.join(format!("{name}.raw"))).unwrap_or_default();
    let mesa_layouts = layouts(&mesa);
    let reference = |ty: &str, variant: &str| -> Option<Vec<Vec<f64>>> {
        let name = match ty {
            "resized" => ty.to_string(),
            _ => format!("rgba_{ty}{variant}"),
        };
        let (_, l) = mesa_layouts.iter().find(|(n, _)| *n == name)?;
        pixels(l, &read(&mesa, &name))
    };
    let mut checked = 0;
    let mut largest = 0.0f64;
    for (dir, lib) in [(&mesa, Lib::Mesa), (&ours, Lib::Ours)] {
        for (name, l) in layouts(dir) {
            let Some((format, ty, variant)) = parse_buffer_name(&name) else {
                failures.push(format!("{name}: not a buffer name of formats.c"));
                continue;
            };
            let (Some(order), Some(rgba)) = (order(format), reference(ty, variant)) else {
                failures.push(format!("{name}: no Mesa RGBA reference"));
                continue;
            };
            let step = if format == "rgb_565" {
                1.0 / 31.0
            } else {
                1.0 / 255.0
            };
            match (
                check_buffer(&name, &l, &read(dir, &name), &rgba, order, step),
                lib,
            ) {
                (Ok(d), Lib::Ours) => {
                    checked += 1;
                    largest = largest.max(d);
                }
                (Ok(_), Lib::Mesa) => {}
                (Err(e), Lib::Ours) => failures.push(e),
                (Err(e), Lib::Mesa) => println!("Mesa's own buffer is wrong: {e}"),
            }
        }
    }
    for variant in ["", "_rowlength17", "_ydown"] {
        let name = format!("bgr_ubyte{variant}");
        if !layouts(&ours).iter().any(|(n, _)| *n == name) {
            failures.push(format!("{name}: ours did not take OSMESA_BGR ({bgr_why})"));
        }
    }
    println!("{checked} of our buffers checked; largest element difference {largest:.3}/255");
    assert_none("formats", &failures);
}

/// Program 6: OSMesaGetDepthBuffer, OSMesaGetColorBuffer, OSMesaGetIntegerv and context
/// creation. The depth values are 24-bit integers of window z (0.25, 0.6, 0.75 here): within
/// 2 units of 2^-24, for a depth computed in f32 and rounded once. Mesa gives core-profile and
/// 3.0 contexts; ours is a 2.1 compatibility context and must refuse them.
#[test]
fn depth_color_buffers_and_integers() {
    let Some((mesa, ours)) = both("buffers", &[]) else {
        return;
    };
    let failures = compare_values(
        &mesa,
        &ours,
        &[
            Rule::Within("depth_", 2.0),
            Rule::Ours(
                "attribs_core_profile",
                "0",
                "a GL 2.1 library refuses core profiles",
            ),
            Rule::Ours(
                "attribs_version_3_0",
                "0",
                "a GL 2.1 library refuses versions above 2.1",
            ),
            Rule::Ours(
                "color_clamp_1",
                "1 0 0.25 1",
                "OSMesaColorClamp(GL_TRUE) clamps, as osmesa.h says (Mesa 22.3 ignores it)",
            ),
        ],
    );
    assert_none("buffers", &failures);
}

/// Program 7: the GL strings and OSMesaGetProcAddress. Ours is a GL 2.1 library, so its
/// strings are checked against what 2.1 clients parse (PyOpenGL and GLFW read the first token
/// of GL_VERSION), not against Mesa's 4.5 ones; the lookups and the call through a looked-up
/// pointer against Mesa's.
#[test]
fn gl_strings_and_get_proc_address() {
    let symbols = Path::new(env!("CARGO_MANIFEST_DIR")).join("symbols");
    let Some((mesa, ours)) = both("strings", &[symbols.as_os_str()]) else {
        return;
    };
    let implementation = "the implementation's own string";
    let mut failures = compare_values(
        &mesa,
        &ours,
        &[
            Rule::Any("gl_version", "checked below"),
            Rule::Ours(
                "gl_shading_language_version",
                "1.20",
                "GLSL 1.20 is GL 2.1's",
            ),
            Rule::Any("gl_vendor", implementation),
            Rule::Any("gl_renderer", implementation),
            Rule::Any("gl_extensions", "ours lists what the engine does"),
            Rule::Any(
                "proc_address_of_glClear_is_glClear",
                "Mesa returns a dispatch stub, not the exported function",
            ),
        ],
    );
    let values = support::values(&ours);
    let get = |key: &str| {
        values
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    };
    match get("gl_version") {
        Some(v) if v.starts_with("2.1 ") => {}
        v => failures.push(format!("GL_VERSION {v:?} does not start with \"2.1 \"")),
    }
    match get("gl_extensions") {
        Some(e) => println!("our GL_EXTENSIONS: {e}"),
        None => failures.push("no GL_EXTENSIONS line".into()),
    }
    assert_none("strings", &failures);
}

/// `nm -D --defined-only` of our library lists exactly the 615 names of `symbols/exports.txt`
/// as functions: every name a client may bind, and nothing of Rust's (no `rust_*`, no
/// mangled names) that could clash with another library in the same process.
#[test]
fn exported_symbols_are_exactly_the_list() {
    let Some(setup) = support::setup() else {
        return;
    };
    let out = match std::process::Command::new("nm")
        .args(["-D", "--defined-only"])
        .arg(&setup.ours_lib)
        .output()
    {
        Ok(o) if o.status.success() => o,
        _ => return support::missing::<()>("nm (binutils) is missing").unwrap_or(()),
    };
    // The GL 2.1 names and the framebuffer/buffer-object ones (exports.txt), and the entry
    // points of the extensions GL_EXTENSIONS lists (extensions.txt, `#` lines are comments).
    let read = |f: &str| {
        std::fs::read_to_string(
            Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("symbols")
                .join(f),
        )
        .expect("symbols list")
    };
    let listed = format!("{}\n{}", read("exports.txt"), read("extensions.txt"));
    let want: std::collections::BTreeSet<&str> = listed
        .lines()
        .filter(|l| !l.starts_with('#'))
        .flat_map(str::split_whitespace)
        .collect();
    let text = String::from_utf8_lossy(&out.stdout);
    let mut got = std::collections::BTreeSet::new();
    let mut not_functions = Vec::new();
    for line in text.lines() {
        let f: Vec<&str> = line.split_whitespace().collect();
        let (Some(kind), Some(name)) = (f.get(f.len().wrapping_sub(2)), f.last()) else {
            continue;
        };
        if *kind != "T" && *kind != "W" && want.contains(name) {
            not_functions.push(line.to_string());
        }
        got.insert(name.to_string());
    }
    let missing: Vec<_> = want.iter().filter(|n| !got.contains(**n)).collect();
    let extra: Vec<_> = got.iter().filter(|n| !want.contains(n.as_str())).collect();
    assert!(
        missing.is_empty() && extra.is_empty() && not_functions.is_empty(),
        "{} exported, {} listed\nmissing: {missing:?}\nextra: {extra:?}\nnot functions: {not_functions:?}",
        got.len(),
        want.len()
    );
    println!("{} names exported, exactly symbols/exports.txt", got.len());
}

/// Program 8: eight threads with a context each, drawing eight scenes at once, then one by
/// one: each thread's image must equal its sequential one exactly (the library keeps no state
/// between contexts, and the engine is deterministic for any thread interleaving), and each
/// thread sees its own current context. Against Mesa: the scene tolerance of
/// `docs/testing.md` (a toon band threshold, a silhouette or a checker edge may go either way)
/// on these 64x64 frames: 24 pixels beyond 1/255, 6 beyond 2/255. Measured: at most 8 and 3
/// (the checker edges of texture_modulate and multitex_glow).
#[test]
fn eight_threads_at_once_match_one_by_one() {
    let dir = shader_dir();
    let Some((mesa, ours)) = both("threads", &[dir.as_os_str()]) else {
        return;
    };
    let mut failures = compare_values(&mesa, &ours, &[]);
    let names: Vec<String> = support::values(&mesa)
        .into_iter()
        .filter(|(k, _)| k.starts_with("thread_"))
        .filter_map(|(_, v)| v.split_whitespace().next().map(|n| format!("thread_{n}")))
        .collect();
    let names: Vec<&str> = names.iter().map(String::as_str).collect();
    failures.extend(compare_images(
        &mesa,
        &ours,
        &names,
        Tolerance(&[(1, 24), (2, 6)]),
    ));
    assert_none("threads", &failures);
}

/// Runs the robustness program once in a child process (so that a crash is a reported
/// failure, not the end of the test run) with a time limit; `Err` describes a crash, a hang,
/// a failed exit or a panic our library caught.
fn robustness_run(
    bin: &Path,
    lib: Lib,
    seed: u64,
    calls: u32,
) -> Result<std::path::PathBuf, String> {
    use std::process::{Command, Stdio};
    use std::time::{Duration, Instant};
    let dir = support::out_dir(&format!("robustness/seed{seed}"), lib);
    let log = |name: &str| std::fs::File::create(dir.join(name)).map(Stdio::from);
    let mut child = support::with_lib(&mut Command::new(bin), lib)
        .arg(&dir)
        .arg(seed.to_string())
        .arg(calls.to_string())
        .stdout(log("stdout.txt").map_err(|e| e.to_string())?)
        .stderr(log("stderr.txt").map_err(|e| e.to_string())?)
        .spawn()
        .map_err(|e| format!("starting {}: {e}", bin.display()))?;
    // Mesa runs a sequence in under half a second; a minute is a hang.
    let deadline = Instant::now() + Duration::from_secs(60);
    let status = loop {
        match child.try_wait() {
            Ok(Some(status)) => break status,
            Ok(None) if Instant::now() < deadline => std::thread::sleep(Duration::from_millis(20)),
            Ok(None) => {
                let _ = child.kill();
                let _ = child.wait();
                return Err(format!(
                    "seed {seed}: still running after 60 s (a hang); killed"
                ));
            }
            Err(e) => return Err(format!("seed {seed}: waiting: {e}")),
        }
    };
    if status.success() {
        support::check_library(&dir, lib);
        // Our library catches a panic at the C boundary and says so on stderr ("internal
        // error in glName"): input must never reach one, so it fails the test too.
        let stderr = std::fs::read_to_string(dir.join("stderr.txt")).unwrap_or_default();
        if let Some(line) = stderr.lines().find(|l| l.contains("internal error")) {
            return Err(format!(
                "seed {seed} against {} library: {line} (reproduce: {} DIR {seed} {calls})",
                lib.name(),
                bin.display()
            ));
        }
        return Ok(dir);
    }
    let last = std::fs::read_to_string(dir.join("errors.txt"))
        .ok()
        .and_then(|t| t.lines().last().map(str::to_string))
        .unwrap_or_default();
    let out = std::process::Output {
        status,
        stdout: Vec::new(),
        stderr: Vec::new(),
    };
    Err(format!(
        "seed {seed} against {} library: {} after call `{last}` (reproduce: {} DIR {seed} {calls})",
        lib.name(),
        support::describe_exit(&out),
        bin.display()
    ))
}

/// Program 9: random call sequences with edge arguments. Seeds 1-6 run against both
/// libraries; seeds 100-115 against ours only (Mesa 22.3 itself crashes on some sequences, see
/// `robustness.c`, so the shared seeds are ones it survives). After each, a plain draw in the
/// abused context (its state reset) and in a fresh one must give the hand-computed pixels
/// exactly: red (255, 0, 0, 255) in the centre, the blue clear (0, 0, 255, 255) in the corner,
/// no error. The per-call errors are compared with Mesa's and the disagreements printed (they
/// are reported for the error model, not failed here: Mesa is a 4.5 context, where some of
/// these enums are valid).
#[test]
fn random_call_sequences_do_not_break_the_library() {
    let Some(bin) = compile("robustness") else {
        return;
    };
    const CALLS: u32 = 3000;
    let want = [
        ("calls", CALLS.to_string()),
        ("abused_context_centre", "255 0 0 255".to_string()),
        ("abused_context_corner", "0 0 255 255".to_string()),
        ("abused_context_error", "0x0000".to_string()),
        ("fresh_context_centre", "255 0 0 255".to_string()),
        ("fresh_context_corner", "0 0 255 255".to_string()),
        ("fresh_context_error", "0x0000".to_string()),
    ];
    let check = |dir: &Path, seed: u64, lib: Lib| -> Vec<String> {
        let got = support::values(dir);
        want.iter()
            .filter(|(k, v)| !got.iter().any(|(gk, gv)| gk == k && gv == v))
            .map(|(k, v)| {
                let found = got
                    .iter()
                    .find(|(gk, _)| gk == k)
                    .map(|(_, gv)| gv.as_str());
                format!(
                    "seed {seed} ({}): {k} is {found:?}, expected {v}",
                    lib.name()
                )
            })
            .collect()
    };
    let mut failures = Vec::new();
    let mut disagreements = std::collections::BTreeMap::new();
    for seed in 1..=6 {
        let mesa = match robustness_run(&bin, Lib::Mesa, seed, CALLS) {
            Ok(d) => d,
            Err(e) => panic!("the generator made a sequence Mesa does not survive: {e}"),
        };
        failures.extend(check(&mesa, seed, Lib::Mesa));
        match robustness_run(&bin, Lib::Ours, seed, CALLS) {
            Ok(ours) => {
                failures.extend(check(&ours, seed, Lib::Ours));
                let read =
                    |d: &Path| std::fs::read_to_string(d.join("errors.txt")).unwrap_or_default();
                let (m, o) = (read(&mesa), read(&ours));
                for (a, b) in m.lines().zip(o.lines()).filter(|(a, b)| a != b) {
                    // "index function error": grouped by function and the two errors.
                    let (fa, fb): (Vec<&str>, Vec<&str>) =
                        (a.split(' ').collect(), b.split(' ').collect());
                    let key = format!(
                        "{}: Mesa {}, ours {}",
                        fa.get(1).unwrap_or(&"?"),
                        fa.get(2).unwrap_or(&"?"),
                        fb.get(2).unwrap_or(&"?")
                    );
                    *disagreements.entry(key).or_insert(0usize) += 1;
                }
            }
            Err(e) => failures.push(e),
        }
    }
    for seed in 100..=115 {
        match robustness_run(&bin, Lib::Ours, seed, CALLS) {
            Ok(ours) => failures.extend(check(&ours, seed, Lib::Ours)),
            Err(e) => failures.push(e),
        }
    }
    let mut groups: Vec<(usize, String)> = disagreements.into_iter().map(|(k, n)| (n, k)).collect();
    groups.sort_by(|a, b| b.cmp(a));
    println!(
        "{} of {} calls got another GL error than Mesa's; the largest groups:",
        groups.iter().map(|g| g.0).sum::<usize>(),
        6 * CALLS
    );
    for (n, k) in groups.iter().take(25) {
        println!("  {n:5}  {k}");
    }
    assert_none("robustness", &failures);
}

/// Program 12: the legacy GL of batch renderers linked against libOSMesa (gfsview-batch,
/// wb_command; gl2ps's EPS export uses feedback mode): display lists, feedback, polygon modes
/// and offset, line stipple, the attribute stack, glDrawPixels/glBitmap/glCopyPixels, 1D and 3D
/// textures, fog, clip planes, stencil. Rectangles, pixel rectangles and nearest texels on
/// pixel edges are exact in both; fog and colours interpolate (one rounding step). Lines and
/// points (GL_LINE/GL_POINT polygon modes, the stipple) may rasterize differently within GL's
/// rules: 64 pixels beyond 2/255 in that image. Feedback values, raster positions, list
/// queries and errors exactly.
#[test]
fn legacy_gl_of_batch_renderers() {
    let Some((mesa, ours)) = both("legacy", &[]) else {
        return;
    };
    let mut failures = compare_values(
        &mesa,
        &ours,
        &[Rule::Ours(
            "feedback_tokens",
            "1795 3 10 10 30 10 10 30 1792 7 1799 40 40 50 45 ",
            "a GL_LINES segment resets the stipple counter, so GL 2.1 section 5.3 gives it \
             GL_LINE_RESET_TOKEN (0x707); Mesa writes GL_LINE_TOKEN (0x702)",
        )],
    );
    failures.extend(compare_images(
        &mesa,
        &ours,
        &[
            "list_compile_and_execute",
            "list_call",
            "draw_pixels_bitmap_copy",
            "textures_1d_3d",
            "fog_clip_stencil",
        ],
        Tolerance(&[(1, 0)]),
    ));
    failures.extend(compare_images(
        &mesa,
        &ours,
        &["polygon_mode_offset_stipple"],
        Tolerance(&[(2, 64)]),
    ));
    assert_none("legacy", &failures);
}

/// Program 13: a client that calls every GL function through OSMesaGetProcAddress (GLFW's
/// OSMesa backend and glad-style loaders do), drawing four tutorial scenes at 128x128. The
/// binary must import no `gl*` symbol (checked with `nm -u`), so the pointers are what is
/// tested. Images: the scene tolerance of `docs/testing.md` scaled to 128x128 (25 pixels
/// beyond 1/255, 2 beyond 2/255 for a toon band threshold or a silhouette).
#[test]
fn a_client_that_loads_every_function_by_proc_address() {
    let dir = shader_dir();
    let Some(bin) = compile("proc_loader") else {
        return;
    };
    let imports: Vec<String> = match std::process::Command::new("nm")
        .arg("-u")
        .arg(&bin)
        .output()
    {
        Ok(out) if out.status.success() => String::from_utf8_lossy(&out.stdout)
            .lines()
            .filter_map(|l| l.split_whitespace().last().map(str::to_string))
            .filter(|n| n.starts_with("gl"))
            .collect(),
        _ => return support::missing::<()>("nm (binutils) is missing").unwrap_or(()),
    };
    assert!(
        imports.is_empty(),
        "proc_loader imports {imports:?} directly: the test would not go through the pointers"
    );
    let mesa = run(&bin, "proc_loader", Lib::Mesa, &[dir.as_os_str()]);
    let ours = run(&bin, "proc_loader", Lib::Ours, &[dir.as_os_str()]);
    let mut failures = compare_values(&mesa, &ours, &[]);
    failures.extend(compare_images(
        &mesa,
        &ours,
        &[
            "toon3",
            "dirlight_pixel",
            "texture_modulate",
            "multitex_add",
        ],
        Tolerance(&[(1, 25), (2, 2)]),
    ));
    assert_none("proc_loader", &failures);
}

/// Program 14: pixel buffer objects. Every pointer argument is an offset while a buffer is
/// bound, so a library that dereferenced one would crash the run. The values (bindings,
/// errors, the buffer contents of the exact paths by checksum, the pack bytes written and
/// kept, the raster position, the maps) are compared exactly. Images: the texture, the
/// rectangles, the bitmaps and the stipple have every pixel edge between pixel centres, so
/// they are exact; `pack_rgb` reads back a smooth-shaded triangle, whose interpolation may
/// round one step differently on at most 2% of its 4096 pixels, and whose edges may go
/// either way on 16.
#[test]
fn pixel_buffer_objects() {
    let Some((mesa, ours)) = both("pbo", &[]) else {
        return;
    };
    let mut failures = compare_values(&mesa, &ours, &[]);
    failures.extend(compare_images(
        &mesa,
        &ours,
        &["tex_from_pbo", "draw_pixels_bitmap_stipple"],
        Tolerance::EXACT,
    ));
    failures.extend(compare_images(
        &mesa,
        &ours,
        &["pack_rgb"],
        Tolerance(&[(1, 82), (255, 16)]),
    ));
    assert_none("pbo", &failures);
}

/// Program 15: multisample renderbuffers (`tests/c/msaa.c`). Sample counts, completeness and
/// the `GL_SAMPLES`/`GL_SAMPLE_BUFFERS` queries, `glSampleCoverage` and alpha-to-coverage
/// values, the depth and stencil rows a resolving blit gives (sample 0's in both), and every
/// error are compared exactly. The resolved images (a sloped triangle, two
/// intersecting quads under per-sample depth, a per-sample stencil mask, `GL_MULTISAMPLE` off)
/// use the same standard 4x positions and top-left fill rule as llvmpipe, so they are
/// compared exactly too (measured: identical). Two departures, both where Mesa 22.3 follows
/// the GL 4.5 it implements rather than `ARB_framebuffer_object`, the extension offered here:
/// a blit into a multisample framebuffer is `GL_INVALID_OPERATION` (Mesa allows it), and more
/// samples than `GL_MAX_SAMPLES` are `GL_INVALID_VALUE` (Mesa: `GL_INVALID_OPERATION`).
#[test]
fn msaa_resolves_like_mesa() {
    let Some((mesa, ours)) = both("msaa", &[]) else {
        return;
    };
    let mut failures = compare_values(
        &mesa,
        &ours,
        &[
            Rule::Ours(
                "error blit_into_ms",
                "blit_into_ms 0x0502",
                "ARB_framebuffer_object forbids blits into a multisample framebuffer",
            ),
            Rule::Ours(
                "error samples_beyond_max",
                "samples_beyond_max 0x0501",
                "ARB_framebuffer_object: more than GL_MAX_SAMPLES is GL_INVALID_VALUE",
            ),
        ],
    );
    failures.extend(compare_images(
        &mesa,
        &ours,
        &[
            "edges",
            "intersection",
            "stencil",
            "multisample_off",
            "surface",
        ],
        Tolerance::EXACT,
    ));
    assert_none("msaa", &failures);
}
