//! `tessera-scene`: scenes as a user writes them, and everything needed to draw one on the
//! engine and time it.
//!
//! - [`Scene::load`] reads and checks a scene file: what a GLUT program of the tutorial sets up,
//!   as editable TOML (format in `docs/scenes.md`, schema in [`format`]).
//! - [`Scene::setup`] builds its mesh ([`mesh`]: torus, fill quad, teapot, sphere, cube, OBJ),
//!   textures ([`texture`]) and program, and sets its GL state on a
//!   [`tessera_engine::Context`] in the order a GLUT program does (projection, lights under
//!   their matrix, view, model, material, textures, raster state). It returns a [`Prepared`]
//!   scene whose per-frame uniforms ([`Prepared::set_frame`]) and draw data the renderer uses.
//! - [`render`] draws a scene with its own context and reports build and frame times;
//!   [`gallery`] renders a directory of scenes and compares them with reference images
//!   ([`compare`]).
//! - [`math`]: the `f64` matrix helpers (GL/GLU formulas) of the setup, shared with the
//!   benchmark harness.
//!
//! Errors are [`SceneError`]s that name the file and the offending key (`texture[1].unit`,
//! `camera.perspective.fovy`); nothing user input reaches panics. Loading the 44 bundled
//! scenes takes well under a millisecond each; setting one up is dominated by the program
//! build (`docs/benchmarks.md`).
//!
//! Non-goals: several meshes or programs per scene, animation other than per-frame float
//! uniforms, display lists, multi-pass rendering.

#![warn(missing_docs)]

pub mod compare;
pub mod format;
pub mod gallery;
pub mod math;
pub mod mesh;
pub mod render;
mod setup;
pub mod texture;

use std::fmt;
use std::path::{Path, PathBuf};

pub use format::SceneFile;
pub use setup::Prepared;

use crate::mesh::{Mesh, MeshError};

/// A scene file, loaded and checked.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// The file it was read from (relative paths in it are relative to its directory).
    pub path: PathBuf,
    /// The scene's name: the file stem.
    pub name: String,
    /// The parsed contents.
    pub file: SceneFile,
}

/// Why a scene could not be loaded or set up. The `Display` form starts with the file.
#[derive(Debug)]
pub struct SceneError {
    /// The scene file.
    pub path: PathBuf,
    /// What went wrong.
    pub kind: SceneErrorKind,
}

/// The kinds of [`SceneError`].
#[derive(Debug)]
pub enum SceneErrorKind {
    /// The file could not be read.
    Read(std::io::Error),
    /// TOML syntax, an unknown key or a value of the wrong type (the message has the line,
    /// column and key).
    Parse(String),
    /// A value out of range or an inconsistent combination.
    Invalid {
        /// Dotted path of the key (`camera.perspective.near`).
        key: String,
        /// Why.
        message: String,
    },
    /// A file the scene names (shader, texture image, OBJ) could not be used.
    Referenced {
        /// The key naming the file.
        key: String,
        /// The file.
        file: PathBuf,
        /// Why.
        message: String,
    },
    /// The mesh could not be built.
    Mesh(MeshError),
    /// A shader did not compile or the program did not link.
    Program {
        /// The shader file, or the program's files for link errors.
        what: String,
        /// The info log.
        log: String,
    },
    /// The engine rejected a GL call (a bug in the scene setup or an engine limit).
    Gl {
        /// The call.
        call: &'static str,
        /// The GL error.
        error: String,
    },
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let p = self.path.display();
        match &self.kind {
            SceneErrorKind::Read(e) => write!(f, "{p}: cannot read the scene file: {e}"),
            SceneErrorKind::Parse(m) => write!(f, "{p}: {}", m.trim_end()),
            SceneErrorKind::Invalid { key, message } => write!(f, "{p}: key `{key}`: {message}"),
            SceneErrorKind::Referenced { key, file, message } => {
                write!(f, "{p}: key `{key}`: {}: {message}", file.display())
            }
            SceneErrorKind::Mesh(e) => write!(f, "{p}: key `mesh`: {e}"),
            SceneErrorKind::Program { what, log } => {
                write!(f, "{p}: program: {what}:\n{}", log.trim_end())
            }
            SceneErrorKind::Gl { call, error } => write!(f, "{p}: {call} failed: {error}"),
        }
    }
}

impl std::error::Error for SceneError {}

impl Scene {
    /// Reads and checks the scene file at `path`.
    pub fn load(path: impl AsRef<Path>) -> Result<Scene, SceneError> {
        let path = path.as_ref().to_owned();
        let text = std::fs::read_to_string(&path).map_err(|e| SceneError {
            path: path.clone(),
            kind: SceneErrorKind::Read(e),
        })?;
        Scene::from_toml(&path, &text)
    }

    /// Parses and checks scene text as if read from `path` (which names the scene and anchors
    /// its relative paths).
    pub fn from_toml(path: &Path, text: &str) -> Result<Scene, SceneError> {
        let err = |kind| SceneError {
            path: path.to_owned(),
            kind,
        };
        let file: SceneFile =
            toml::from_str(text).map_err(|e| err(SceneErrorKind::Parse(e.to_string())))?;
        validate(&file).map_err(|(key, message)| err(SceneErrorKind::Invalid { key, message }))?;
        let name = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        Ok(Scene {
            path: path.to_owned(),
            name,
            file,
        })
    }

    /// A path named in the scene, resolved against the scene file's directory.
    pub fn resolve(&self, relative: &str) -> PathBuf {
        match self.path.parent() {
            Some(dir) => dir.join(relative),
            None => PathBuf::from(relative),
        }
    }

    /// The error for this scene.
    pub(crate) fn error(&self, kind: SceneErrorKind) -> SceneError {
        SceneError {
            path: self.path.clone(),
            kind,
        }
    }

    /// Builds the scene's mesh.
    pub fn build_mesh(&self) -> Result<Mesh, SceneError> {
        let m = &self.file.mesh;
        let built = if let Some(t) = m.torus {
            mesh::torus(t.major, t.minor, mesh::TorusGrid { nu: t.nu, nv: t.nv })
        } else if let Some(q) = m.fill_quad {
            mesh::fill_quad(q.grid)
        } else if let Some(t) = m.teapot {
            mesh::teapot(t.grid)
        } else if let Some(s) = m.sphere {
            mesh::uv_sphere(s.radius, s.slices, s.stacks)
        } else if let Some(c) = m.cube {
            Ok(mesh::cube(c.half))
        } else if let Some(obj) = &m.obj {
            let file = self.resolve(obj);
            return mesh::load_obj(&file).map_err(|e| {
                self.error(SceneErrorKind::Referenced {
                    key: "mesh.obj".into(),
                    file: file.clone(),
                    message: match e {
                        MeshError::Obj { message, .. } => message,
                        other => other.to_string(),
                    },
                })
            });
        } else {
            unreachable_mesh()
        };
        let built = match (built, m.instances) {
            (Ok(one), Some(i)) => mesh::instances(&one, i.count, i.spacing, i.axis as usize),
            (b, _) => b,
        };
        built.map_err(|e| self.error(SceneErrorKind::Mesh(e)))
    }

    /// The precision tier the scene asks for with its `precision` key, if any.
    pub fn precision(&self) -> Option<tessera_engine::Precision> {
        self.file.precision.map(Into::into)
    }

    /// The frame size: `size` from the file unless overridden.
    pub fn size(&self) -> (u32, u32) {
        (self.file.size[0], self.file.size[1])
    }
}

/// `validate` guarantees exactly one mesh kind; this keeps `build_mesh` total without a panic.
fn unreachable_mesh() -> Result<Mesh, MeshError> {
    Err(MeshError::TooFewSegments {
        what: "mesh kind",
        got: 0,
        min: 1,
    })
}

/// The largest framebuffer side `validate` and `--size` accept: the engine's surface limit
/// (8192), so a size the context would refuse is an error naming the `size` key.
pub const MAX_SIZE: u32 = tessera_engine::MAX_SURFACE_SIZE;

/// The number of texture units a scene may use (GL 2.1's fixed-function units in Tessera).
pub const MAX_TEXTURE_UNITS: u32 = 8;

/// The number of lights (`GL_MAX_LIGHTS`).
pub const MAX_LIGHTS: u32 = 8;

type Invalid = (String, String);

fn bad(key: impl Into<String>, message: impl Into<String>) -> Invalid {
    (key.into(), message.into())
}

fn finite(key: &str, values: &[f64]) -> Result<(), Invalid> {
    if values.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(bad(key, "values must be finite numbers"))
    }
}

fn finite32(key: &str, values: &[f32]) -> Result<(), Invalid> {
    finite(
        key,
        &values.iter().map(|&v| f64::from(v)).collect::<Vec<_>>(),
    )
}

/// Checks what the TOML schema cannot: ranges, exactly-one choices, consistency.
fn validate(s: &SceneFile) -> Result<(), Invalid> {
    let [w, h] = s.size;
    if w == 0 || h == 0 || w > MAX_SIZE || h > MAX_SIZE {
        return Err(bad(
            "size",
            format!("{w}x{h}: each side must be 1..={MAX_SIZE}"),
        ));
    }
    finite32("clear_color", &s.clear_color)?;
    if !(0.0..=1.0).contains(&s.clear_depth) {
        return Err(bad("clear_depth", "must be in [0, 1]"));
    }

    let c = &s.camera;
    match (c.perspective, c.ortho) {
        (Some(p), None) => {
            // Finite from here on, so the comparisons below also hold for what NaN would fail.
            finite("camera.perspective", &[p.fovy, p.near, p.far])?;
            if p.fovy <= 0.0 || p.fovy >= 180.0 {
                return Err(bad(
                    "camera.perspective.fovy",
                    "must be in (0, 180) degrees",
                ));
            }
            if p.near <= 0.0 {
                return Err(bad("camera.perspective.near", "must be > 0"));
            }
            if p.far <= p.near {
                return Err(bad("camera.perspective.far", "must be > near"));
            }
        }
        (None, Some(o)) => {
            finite(
                "camera.ortho",
                &[o.left, o.right, o.bottom, o.top, o.near, o.far],
            )?;
            if o.left == o.right || o.bottom == o.top || o.near == o.far {
                return Err(bad(
                    "camera.ortho",
                    "left/right, bottom/top and near/far must differ",
                ));
            }
        }
        (None, None) => return Err(bad("camera", "needs `perspective` or `ortho`")),
        (Some(_), Some(_)) => {
            return Err(bad("camera", "has both `perspective` and `ortho`"));
        }
    }
    if let Some(l) = c.look_at {
        finite("camera.look_at", &[l.eye, l.center, l.up].concat())?;
        let f = [0, 1, 2].map(|k| l.center[k] - l.eye[k]);
        let side = [
            f[1] * l.up[2] - f[2] * l.up[1],
            f[2] * l.up[0] - f[0] * l.up[2],
            f[0] * l.up[1] - f[1] * l.up[0],
        ];
        if f == [0.0; 3] || side == [0.0; 3] {
            return Err(bad(
                "camera.look_at",
                "eye and center must differ and up must not be parallel to the view direction",
            ));
        }
    }

    for (i, t) in s.model.transforms.iter().enumerate() {
        let key = format!("model.transforms[{i}]");
        match t {
            format::Transform::Rotate(r) => {
                finite(&key, r)?;
                if r[1..] == [0.0; 3] {
                    return Err(bad(key, "the rotation axis is zero"));
                }
            }
            format::Transform::Translate(v) | format::Transform::Scale(v) => finite(&key, v)?,
            format::Transform::Matrix(m) => finite(&key, m)?,
        }
    }

    validate_mesh(&s.mesh)?;

    if let Some(p) = &s.program {
        if p.vertex.is_none() && p.fragment.is_none() {
            return Err(bad(
                "program",
                "names no shader; leave `[program]` out for fixed function",
            ));
        }
    }
    for (name, v) in &s.uniforms {
        let key = format!("uniforms.{name}");
        match v {
            format::UniformValue::Number(x) => finite(&key, &[*x])?,
            format::UniformValue::List(l) => {
                if l.is_empty() {
                    return Err(bad(key, "is an empty list"));
                }
                finite(&key, l)?
            }
            format::UniformValue::Animated(a) => finite(&key, &[a.start, a.per_frame])?,
        }
    }

    let mut seen_lights = [false; MAX_LIGHTS as usize];
    for (i, l) in s.light.iter().enumerate() {
        let key = |f: &str| format!("light[{i}].{f}");
        if l.index >= MAX_LIGHTS {
            return Err(bad(key("index"), format!("must be below {MAX_LIGHTS}")));
        }
        if std::mem::replace(&mut seen_lights[l.index as usize], true) {
            return Err(bad(
                key("index"),
                format!("light {} is given twice", l.index),
            ));
        }
        for (f, v) in [
            ("ambient", l.ambient),
            ("diffuse", l.diffuse),
            ("specular", l.specular),
            ("position", l.position),
        ] {
            if let Some(v) = v {
                finite32(&key(f), &v)?;
            }
        }
        if let Some(d) = l.spot_direction {
            finite32(&key("spot_direction"), &d)?;
        }
        if let Some(e) = l.spot_exponent {
            if !(0.0..=128.0).contains(&e) {
                return Err(bad(key("spot_exponent"), "must be in [0, 128]"));
            }
        }
        if let Some(c) = l.spot_cutoff {
            if !((0.0..=90.0).contains(&c) || c == 180.0) {
                return Err(bad(key("spot_cutoff"), "must be in [0, 90] or 180"));
            }
        }
        for (f, v) in [
            ("constant_attenuation", l.constant_attenuation),
            ("linear_attenuation", l.linear_attenuation),
            ("quadratic_attenuation", l.quadratic_attenuation),
        ] {
            if let Some(v) = v {
                if !(v >= 0.0 && v.is_finite()) {
                    return Err(bad(key(f), "must be a finite number >= 0"));
                }
            }
        }
    }
    if let Some(a) = s.light_model.ambient {
        finite32("light_model.ambient", &a)?;
    }
    for (i, m) in s.material.iter().enumerate() {
        let key = |f: &str| format!("material[{i}].{f}");
        for (f, v) in [
            ("ambient", m.ambient),
            ("diffuse", m.diffuse),
            ("specular", m.specular),
            ("emission", m.emission),
        ] {
            if let Some(v) = v {
                finite32(&key(f), &v)?;
            }
        }
        if let Some(sh) = m.shininess {
            if !(0.0..=128.0).contains(&sh) {
                return Err(bad(key("shininess"), "must be in [0, 128]"));
            }
        }
    }

    let mut seen_units = [false; MAX_TEXTURE_UNITS as usize];
    for (i, t) in s.texture.iter().enumerate() {
        let key = |f: &str| format!("texture[{i}].{f}");
        if t.unit >= MAX_TEXTURE_UNITS {
            return Err(bad(
                key("unit"),
                format!("must be below {MAX_TEXTURE_UNITS}"),
            ));
        }
        if std::mem::replace(&mut seen_units[t.unit as usize], true) {
            return Err(bad(key("unit"), format!("unit {} is given twice", t.unit)));
        }
        texture::validate(&t.image).map_err(|(f, m)| bad(key(&format!("image.{f}")), m))?;
        if t.mag_filter != format::Filter::Nearest && t.mag_filter != format::Filter::Linear {
            return Err(bad(key("mag_filter"), "must be `nearest` or `linear`"));
        }
    }

    let st = &s.state;
    finite32("state.color", &st.color)?;
    Ok(())
}

fn validate_mesh(m: &format::MeshSpec) -> Result<(), Invalid> {
    let kinds = [
        m.torus.is_some(),
        m.fill_quad.is_some(),
        m.teapot.is_some(),
        m.sphere.is_some(),
        m.cube.is_some(),
        m.obj.is_some(),
    ];
    let n = kinds.iter().filter(|&&k| k).count();
    if n != 1 {
        return Err(bad(
            "mesh",
            format!(
                "needs exactly one of `torus`, `fill_quad`, `teapot`, `sphere`, `cube`, `obj` \
                 (has {n})"
            ),
        ));
    }
    let positive = |key: &str, v: f64| {
        if v > 0.0 && v.is_finite() {
            Ok(())
        } else {
            Err(bad(key, "must be a finite number > 0"))
        }
    };
    if let Some(t) = m.torus {
        positive("mesh.torus.major", t.major)?;
        positive("mesh.torus.minor", t.minor)?;
    }
    if let Some(t) = m.teapot {
        positive("mesh.teapot.size", t.size)?;
    }
    if let Some(s) = m.sphere {
        positive("mesh.sphere.radius", s.radius)?;
    }
    if let Some(c) = m.cube {
        positive("mesh.cube.half", c.half)?;
    }
    if let Some(i) = m.instances {
        if i.count[0] == 0 || i.count[1] == 0 {
            return Err(bad("mesh.instances.count", "must be at least 1 each"));
        }
        if !i.spacing.iter().all(|v| v.is_finite()) {
            return Err(bad("mesh.instances.spacing", "must be finite"));
        }
        if !matches!(i.axis, 1 | 2) {
            return Err(bad("mesh.instances.axis", "must be 1 (y) or 2 (z)"));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const MINIMAL: &str = r#"
        [camera]
        perspective = { fovy = 45.0, near = 1.0, far = 100.0 }
        [mesh]
        cube = { half = 0.5 }
    "#;

    fn load(text: &str) -> Result<Scene, SceneError> {
        Scene::from_toml(Path::new("dir/example.toml"), text)
    }

    #[test]
    fn minimal_scene_takes_the_documented_defaults() {
        let s = load(MINIMAL).unwrap();
        assert_eq!(s.name, "example");
        assert_eq!(s.size(), (512, 512));
        assert_eq!(s.file.clear_color, [0.0; 4]);
        assert_eq!(s.file.state.enable, vec![format::Capability::DepthTest]);
        assert_eq!(s.file.state.front_face, format::Winding::Ccw);
        assert!(s.file.program.is_none());
        assert_eq!(s.resolve("a.vert"), Path::new("dir/a.vert"));
    }

    fn message(text: &str) -> String {
        load(text).unwrap_err().to_string()
    }

    #[test]
    fn unknown_keys_name_the_key_and_file() {
        let m = message(&format!("{MINIMAL}\n[state]\nenabel = [\"cull_face\"]\n"));
        assert!(m.starts_with("dir/example.toml:"), "{m}");
        assert!(m.contains("enabel"), "{m}");
        let m = message(&MINIMAL.replace("far = 100.0", "far = 100.0, aspect = 1.0"));
        assert!(m.contains("aspect") && m.contains("example.toml"), "{m}");
    }

    #[test]
    fn bad_values_name_the_key_and_file() {
        let m = message(&MINIMAL.replace("near = 1.0", "near = -1.0"));
        assert!(
            m.contains("camera.perspective.near") && m.contains("example.toml"),
            "{m}"
        );
        let m = message(&MINIMAL.replace("fovy = 45.0", "fovy = \"wide\""));
        assert!(m.contains("fovy") && m.contains("example.toml"), "{m}");
        let m = message(&format!("{MINIMAL}\n[state]\ndepth_func = \"lesser\"\n"));
        assert!(m.contains("lesser") && m.contains("depth_func"), "{m}");
        let m = message(&format!("{MINIMAL}\n[[light]]\nindex = 9\n"));
        assert!(m.contains("light[0].index"), "{m}");
        let m = message(&MINIMAL.replace(
            "cube = { half = 0.5 }",
            "cube = { half = 0.5 }\nteapot = { size = 1.0 }",
        ));
        assert!(m.contains("key `mesh`") && m.contains("has 2"), "{m}");
        let m = message(&format!(
            "{MINIMAL}\n[[texture]]\nunit = 0\nimage = {{ checkerboard = {{ size = [0, 8], square = 4, even = [0,0,0,255], odd = [255,255,255,255] }} }}\n"
        ));
        assert!(m.contains("texture[0].image.checkerboard.size"), "{m}");
        let m = message(&format!("size = [512, 0]\n{MINIMAL}"));
        assert!(m.contains("`size`"), "{m}");
    }

    #[test]
    fn sizes_the_engine_refuses_are_refused_at_load() {
        // The engine's limits, one past them: the error names the key instead of failing
        // later in the context or in glTexImage2D.
        let big = tessera_engine::MAX_SURFACE_SIZE + 1;
        let m = message(&format!("size = [{big}, 8]\n{MINIMAL}"));
        assert!(m.contains("`size`"), "{m}");
        assert!(load(&format!("size = [{}, 8]\n{MINIMAL}", big - 1)).is_ok());
        let side = tessera_engine::texture::MAX_TEXTURE_SIZE + 1;
        let m = message(&format!(
            "{MINIMAL}\n[[texture]]\nunit = 0\nimage = {{ checkerboard = {{ size = [{side}, 8], square = 4, even = [0,0,0,255], odd = [255,255,255,255] }} }}\n"
        ));
        assert!(m.contains("texture[0].image.checkerboard.size"), "{m}");
    }

    #[test]
    fn precision_key_takes_the_cli_spellings() {
        use tessera_engine::Precision;
        assert_eq!(load(MINIMAL).unwrap().precision(), None);
        let s = load(&format!("precision = \"fast\"\n{MINIMAL}")).unwrap();
        assert_eq!(s.precision(), Some(Precision::Fast));
        let s = load(&format!("precision = \"precise\"\n{MINIMAL}")).unwrap();
        assert_eq!(s.precision(), Some(Precision::Precise));
        let s = load(&format!("precision = \"draft\"\n{MINIMAL}")).unwrap();
        assert_eq!(s.precision(), Some(Precision::Draft));
        let m = message(&format!("precision = \"fastest\"\n{MINIMAL}"));
        assert!(
            m.starts_with("dir/example.toml:")
                && m.contains("line 1")
                && m.contains("fastest")
                && m.contains("expected one of `precise`, `fast`, `draft`"),
            "{m}"
        );
    }

    #[test]
    fn missing_file_is_an_error_naming_it() {
        let m = Scene::load("no/such/scene.toml").unwrap_err().to_string();
        assert!(m.contains("no/such/scene.toml"), "{m}");
    }
}
