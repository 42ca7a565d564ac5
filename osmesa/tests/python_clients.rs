//! Python clients of libOSMesa, run against Mesa's library and ours: PyOpenGL on its osmesa
//! platform (Debian's python3-opengl and python3-numpy for /usr/bin/python3), and MuJoCo's
//! osmesa backend (PyPI `mujoco`, in the venv `.ci/run` makes under target/).

mod support;

use std::path::{Path, PathBuf};
use std::process::Command;

use support::{assert_none, compare_images, compare_values, Lib, Rule, Tolerance};

/// Debian's interpreter, which python3-opengl and python3-numpy install into.
const SYSTEM_PYTHON: &str = "/usr/bin/python3";

fn script(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/py")
        .join(name)
}

/// Runs `python script OUT_DIR` against `lib` with `env`; returns the output directory and
/// the process output.
fn run_python(
    python: &Path,
    name: &str,
    test: &str,
    lib: Lib,
    env: &[(&str, &str)],
) -> (PathBuf, std::process::Output) {
    let dir = support::out_dir(test, lib);
    let mut cmd = Command::new(python);
    // In the output directory: MuJoCo writes its MUJOCO_LOG.TXT into the working directory.
    cmd.arg(script(name))
        .arg(&dir)
        .current_dir(&dir)
        .envs(env.iter().copied());
    let out = support::with_lib(&mut cmd, lib)
        .output()
        .expect("starting python");
    let _ = std::fs::write(dir.join("stdout.txt"), &out.stdout);
    let _ = std::fs::write(dir.join("stderr.txt"), &out.stderr);
    (dir, out)
}

fn python_has(python: &Path, modules: &str) -> bool {
    Command::new(python)
        .args(["-c", &format!("import {modules}")])
        .env("PYOPENGL_PLATFORM", "osmesa")
        .output()
        .is_ok_and(|o| o.status.success())
}

/// Program 10: PyOpenGL with shaders, a VBO, a texture and glReadPixels into numpy. The image
/// is interpolated colour times a nearest-filtered texture over two depth-tested triangles:
/// one rounding step anywhere, at most 48 of the 6144 pixels more (edges where a texel or
/// triangle boundary meets a pixel centre), nothing beyond 8/255. Window depths 1e-4 (24-bit
/// depth read back as floats). Ours reports GL 2.1, Mesa 4.5.
#[test]
fn pyopengl_shaders_vbo_texture_read_pixels() {
    if support::setup().is_none() {
        return;
    }
    let python = Path::new(SYSTEM_PYTHON);
    if !python_has(python, "numpy, OpenGL.GL, OpenGL.osmesa") {
        return support::missing::<()>(
            "python3 with numpy and PyOpenGL (apt-get install python3-opengl python3-numpy)",
        )
        .unwrap_or(());
    }
    let env = [("PYOPENGL_PLATFORM", "osmesa")];
    let mut dirs = Vec::new();
    for lib in [Lib::Mesa, Lib::Ours] {
        let (dir, out) = run_python(python, "pyopengl_scene.py", "pyopengl", lib, &env);
        assert!(
            out.status.success(),
            "pyopengl_scene.py against {} library: {}\n{}",
            lib.name(),
            support::describe_exit(&out),
            String::from_utf8_lossy(&out.stderr)
        );
        support::check_library(&dir, lib);
        dirs.push(dir);
    }
    let (mesa, ours) = (&dirs[0], &dirs[1]);
    let mut failures = compare_values(
        mesa,
        ours,
        &[
            Rule::Ours("gl_version_token", "2.1", "a GL 2.1 library"),
            Rule::Within("depth_", 1e-4),
        ],
    );
    failures.extend(compare_images(
        mesa,
        ours,
        &["scene"],
        Tolerance(&[(1, 48), (8, 0)]),
    ));
    assert_none("pyopengl", &failures);
}

/// The interpreter of the MuJoCo venv `.ci/run` makes, or `None` (after saying why) when it
/// was not made. `.ci/run` leaves `unavailable` beside the venv when pip could not install
/// `mujoco`, so that CI then skips instead of failing.
fn mujoco_python() -> Option<PathBuf> {
    let base = support::target_release()
        .parent()
        .map(|t| t.join("osmesa-mujoco"))?;
    let python = base.join("venv/bin/python");
    if python.exists() && python_has(&python, "mujoco, OpenGL.osmesa") {
        return Some(python);
    }
    if let Ok(why) = std::fs::read_to_string(base.join("unavailable")) {
        println!(
            "skipped: PyPI mujoco could not be installed here: {}",
            why.trim()
        );
        return None;
    }
    support::missing(&format!(
        "the MuJoCo venv {} (.ci/run makes it: python3 -m venv --system-site-packages {} && {}/bin/pip install mujoco)",
        base.join("venv").display(),
        base.join("venv").display(),
        base.join("venv").display()
    ))
}

/// Program 11: MuJoCo renders a small model (RGB and depth) through its osmesa backend,
/// against Mesa's images. MuJoCo renders into a multisample framebuffer object, resolves it
/// with `glBlitFramebuffer` and draws its shadow map into a depth texture. It asks for 4
/// samples and gets 4 from both libraries (`offscreen_samples`, compared exactly: its own
/// count and the renderbuffer's `GL_RENDERBUFFER_SAMPLES`), at the same positions, so the
/// silhouettes agree. Ours shades each sample where llvmpipe shades each pixel once (both
/// allowed by GL 2.1 section 3.2.1): the shadow-map lookup of a pixel on a shadow's edge is
/// made at four positions here and at the centre there, so those pixels are mixtures of lit
/// and shadowed floor here and one or the other there, and lit interiors may move by a step.
/// Measured 243 of the 6,912 pixels beyond 1/255 and 179 beyond 2/255 (largest 60/255, on
/// shadow edges), against 348 and 309 with the one sample before. Depth (MuJoCo reads the
/// resolved depth, sample 0 here): measured identical, allowed one grey step on 8 pixels.
#[test]
fn mujoco_renders_rgb_and_depth() {
    if support::setup().is_none() {
        return;
    }
    let Some(python) = mujoco_python() else {
        return;
    };
    let env = [("MUJOCO_GL", "osmesa"), ("PYOPENGL_PLATFORM", "osmesa")];
    let (mesa, out) = run_python(&python, "mujoco_render.py", "mujoco", Lib::Mesa, &env);
    assert!(
        out.status.success(),
        "MuJoCo with Mesa's library (the reference) failed: {}\n{}",
        support::describe_exit(&out),
        String::from_utf8_lossy(&out.stderr)
    );
    support::check_library(&mesa, Lib::Mesa);
    let (ours, out) = run_python(&python, "mujoco_render.py", "mujoco", Lib::Ours, &env);
    support::check_library(&ours, Lib::Ours);
    assert!(
        out.status.success(),
        "MuJoCo with ours failed: {}\n{}",
        support::describe_exit(&out),
        String::from_utf8_lossy(&out.stderr)
    );
    let mut failures = compare_values(&mesa, &ours, &[Rule::Within("depth_centre", 1e-3)]);
    failures.extend(compare_images(
        &mesa,
        &ours,
        &["rgb"],
        Tolerance(&[(1, 300), (2, 230)]),
    ));
    failures.extend(compare_images(
        &mesa,
        &ours,
        &["depth"],
        Tolerance(&[(1, 8)]),
    ));
    assert!(failures.is_empty(), "MuJoCo: {failures:?}");
}
