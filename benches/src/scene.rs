//! The 17 tutorial scenes as the harness's renderers consume them: a thin view derived from
//! the scene files `scenes/tutorial/NAME.toml` that `tessera render` draws.
//!
//! [`TutorialSet::load`] reads the 17 files with [`tessera_scene::Scene::load`] (16 shaders on
//! the torus plus `fill_spotlight_quad`) and derives one [`TutorialScene`] from each. The
//! [`tessera_scene::Scene`] is the one model of a scene: Tessera's renderer sets it up with
//! [`tessera_scene::Scene::setup`] (the code `tessera render` uses), while the Mesa and Vulkan
//! renderers, which have their own drivers, read the derived values: GL *input* state the way a
//! GLUT program sets it (camera parameters for `gluPerspective` / `gluLookAt`, the model
//! transform, light 0 in world space, material, light model, the two textures, uniform values,
//! the mesh). [`TutorialScene::builtin_state`] derives the values the shaders see (eye-space
//! light, `gl_NormalMatrix`, ...) for renderers that have no GL state machine, such as the
//! Vulkan port.
//!
//! Deriving checks that the scene stays within what those drivers implement (one light under
//! the view matrix, the tutorial's raster state with either winding, a GLSL program, ...;
//! any mesh of the scene format), so an edited
//! scene file is an error naming the key rather than renderers drawing different scenes.
//!
//! [`Reference`] holds the reference data of `shaders/tutorial/scene.json` (the file the scene
//! files were generated from): llvmpipe's measured built-in uniforms (`probe_*`), its matrices
//! table and its scene list, which the tests hold the derived state to.
//!
//! Besides the 17 tutorial scenes, the harness draws the culling scenes of `scenes/bench`
//! ([`CULLING_SCENES`]). Non-goals: fixed-function scenes (the Mesa and Vulkan drivers
//! implement the tutorial's shader-only state).

use std::collections::BTreeMap;
use std::error::Error;
use std::fmt;
use std::path::{Path, PathBuf};

use serde::Deserialize;
use tessera_scene::format::{
    Capability, CompareFunc, EnvMode, Face, Filter, LightMatrix, ShadeModel, UniformValue, Winding,
    Wrap,
};
use tessera_scene::math::{self, Mat4};
use tessera_scene::mesh::{self, Mesh, MeshError, TorusGrid};
use tessera_scene::Scene;

/// The names of the 17 tutorial scenes (`scene.json`'s `"shaders"` table), sorted.
pub const TUTORIAL_SCENES: [&str; 17] = [
    "color",
    "dirlight1",
    "dirlight2",
    "dirlight_pixel",
    "fill_spotlight_quad",
    "flatten",
    "hello",
    "multitex_add",
    "multitex_glow",
    "pointlight_pixel",
    "spotlight_pixel",
    "texture_modulate",
    "texture_simple",
    "toon1",
    "toon2",
    "toon3",
    "wave",
];

/// One of the tutorial scenes: the scene file and the values derived from it.
///
/// The fields other than `source` are derived from `source` by [`TutorialScene::from_scene`];
/// to change a scene, edit `source` and derive again (as [`TutorialScene::with_torus_grid`]
/// does), so that every renderer draws the same scene.
#[derive(Clone, Debug, PartialEq)]
pub struct TutorialScene {
    /// The scene file, as `tessera render` loads it.
    pub source: Scene,
    /// Scene name, the file stem (`"hello"`, `"fill_spotlight_quad"`, ...).
    pub name: String,
    /// Vertex shader file (GLSL 1.10, used unchanged).
    pub vertex_shader: PathBuf,
    /// Fragment shader file (GLSL 1.10, used unchanged).
    pub fragment_shader: PathBuf,
    /// The mesh drawn.
    pub mesh: MeshChoice,
    /// `gluPerspective` / `gluLookAt` parameters.
    pub camera: Camera,
    /// The model transform, multiplied on after the view (the product of the scene's model
    /// transform calls, in `f64`, and a teapot's own transform).
    pub model: Mat4,
    /// Light 0, in world space.
    pub light: Light,
    /// `GL_LIGHT_MODEL_AMBIENT` (local viewer and two-side lighting stay off).
    pub light_model_ambient: [f32; 4],
    /// `glMaterial(GL_FRONT_AND_BACK, ...)`.
    pub material: Material,
    /// Texture units 0 and 1; both use `GL_LINEAR` min/mag without mipmaps and `GL_REPEAT`.
    /// A unit the scene does not use holds a 1x1 white placeholder (its shaders do not sample
    /// it; the drivers bind two textures regardless).
    pub textures: [TextureImage; 2],
    /// Values of the scene's user uniforms.
    pub uniforms: Uniforms,
    /// `glColor4f` current colour (the meshes also carry a colour array).
    pub current_color: [f32; 4],
    /// `glClearColor` (depth clears to 1).
    pub clear_color: [f32; 4],
    /// `glFrontFace`: counter-clockwise for the tutorial, clockwise for GLUT's teapot.
    pub front_face: Winding,
}

/// Which mesh a scene draws.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum MeshChoice {
    /// `tessera_scene::mesh::torus(major, minor, grid)`.
    Torus {
        /// Major radius `R`.
        major: f64,
        /// Minor radius `r`.
        minor: f64,
        /// Subdivision.
        grid: TorusGrid,
    },
    /// `tessera_scene::mesh::fill_quad(grid)`.
    FillQuad {
        /// Cells per side.
        grid: u32,
    },
    /// Another mesh of the scene file (the culling scenes' teapot instances and sphere),
    /// built by [`Scene::build_mesh`].
    Other {
        /// Number of triangles.
        triangles: u64,
    },
}

impl MeshChoice {
    /// Number of triangles the mesh has.
    pub fn triangle_count(&self) -> u64 {
        match *self {
            MeshChoice::Torus { grid, .. } => grid.triangle_count(),
            MeshChoice::FillQuad { grid } => 2 * u64::from(grid) * u64::from(grid),
            MeshChoice::Other { triangles } => triangles,
        }
    }
}

/// The camera, as `gluPerspective(fovy, W/H, near, far)` then `gluLookAt(eye, center, up)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Vertical field of view, degrees.
    pub fovy_deg: f64,
    /// Near plane distance.
    pub near: f64,
    /// Far plane distance.
    pub far: f64,
    /// Eye position.
    pub eye: [f64; 3],
    /// Point looked at.
    pub center: [f64; 3],
    /// Up vector.
    pub up: [f64; 3],
}

impl Camera {
    /// The projection matrix for a `width x height` viewport (GLU's, in `f64`).
    pub fn projection(&self, width: u32, height: u32) -> Mat4 {
        let aspect = f64::from(width) / f64::from(height);
        math::perspective(self.fovy_deg, aspect, self.near, self.far)
    }

    /// The view matrix `gluLookAt` produces: its rotation, then `glTranslated(-eye)`.
    pub fn view(&self) -> Mat4 {
        let rotation = math::look_at_rotation(self.eye, self.center, self.up);
        math::mul(&rotation, &math::translation(self.eye.map(|x| -x)))
    }
}

/// Light 0 as the application specifies it (world space, before GL's eye-space transform).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Light {
    /// `GL_POSITION`; `w = 0` is a directional light.
    pub position: [f32; 4],
    /// The spot parameters, when the scene sets them; otherwise GL's defaults (direction
    /// `(0,0,-1)` in eye space, cutoff 180, exponent 0) stay.
    pub spot: Option<Spot>,
    /// `GL_CONSTANT_ATTENUATION`, `GL_LINEAR_ATTENUATION`, `GL_QUADRATIC_ATTENUATION`.
    pub attenuation: [f32; 3],
    /// `GL_AMBIENT`.
    pub ambient: [f32; 4],
    /// `GL_DIFFUSE`.
    pub diffuse: [f32; 4],
    /// `GL_SPECULAR`.
    pub specular: [f32; 4],
}

/// Spot light parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spot {
    /// `GL_SPOT_DIRECTION`, world space.
    pub direction: [f32; 3],
    /// `GL_SPOT_CUTOFF`, degrees.
    pub cutoff_deg: f32,
    /// `GL_SPOT_EXPONENT`.
    pub exponent: f32,
}

/// Front and back material.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// `GL_AMBIENT`.
    pub ambient: [f32; 4],
    /// `GL_DIFFUSE`.
    pub diffuse: [f32; 4],
    /// `GL_SPECULAR`.
    pub specular: [f32; 4],
    /// `GL_EMISSION`.
    pub emission: [f32; 4],
    /// `GL_SHININESS`.
    pub shininess: f32,
}

/// Values of the user uniforms; a renderer sets each one the program actually has. A uniform
/// the scene file does not set keeps GL's initial value, 0 (its shaders do not declare it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Uniforms {
    /// `sampler2D tex`: texture unit.
    pub tex: i32,
    /// `sampler2D l3d`: texture unit.
    pub l3d: i32,
    /// `uniform vec3 lightDir` (object space in toon I/II, as the tutorial has it).
    pub light_dir: [f32; 3],
    /// `uniform float time` for the reference image (the animated uniform's start value);
    /// benchmarks use 0 for the first frame and add 1 per timed frame.
    pub time: f32,
}

/// An RGBA8 texture image; row 0 is the first row uploaded (`t` near 0).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TextureImage {
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    /// `width * height * 4` bytes, RGBA.
    pub rgba: Vec<u8>,
}

impl TextureImage {
    /// The 1x1 opaque white image of a unit the scene does not use.
    pub fn placeholder() -> TextureImage {
        TextureImage {
            width: 1,
            height: 1,
            rgba: vec![255; 4],
        }
    }

    /// The texel at `(x, y)`, or `None` outside the image.
    pub fn texel(&self, x: u32, y: u32) -> Option<[u8; 4]> {
        if x >= self.width || y >= self.height {
            return None;
        }
        let at = (y as usize * self.width as usize + x as usize) * 4;
        self.rgba.get(at..at + 4)?.try_into().ok()
    }
}

impl From<tessera_scene::texture::Rgba8> for TextureImage {
    fn from(t: tessera_scene::texture::Rgba8) -> Self {
        TextureImage {
            width: t.width,
            height: t.height,
            rgba: t.data,
        }
    }
}

/// The built-in uniform values a shader sees (`gl_ModelViewMatrix`, `gl_LightSource[0]`, ...),
/// as `f32`, matrices column-major. `scene.json`'s `probe_*` entries are values of this type
/// measured on llvmpipe; [`TutorialScene::builtin_state`] computes them by hand.
#[derive(Clone, Debug, PartialEq)]
pub struct BuiltinState {
    /// `gl_ModelViewMatrix`.
    pub modelview: [f32; 16],
    /// `gl_ProjectionMatrix`.
    pub projection: [f32; 16],
    /// `gl_ModelViewProjectionMatrix` (`None` where a probe did not record it).
    pub mvp: Option<[f32; 16]>,
    /// `gl_NormalMatrix`, column-major 3x3.
    pub normal_matrix: [f32; 9],
    /// `gl_LightSource[0].position`, eye space.
    pub light_position: [f32; 4],
    /// `gl_LightSource[0].halfVector` (Mesa: `normalize(normalize(position.xyz) + (0,0,1))`,
    /// `w = 1`, for every light, as with an infinite viewer).
    pub light_half_vector: [f32; 4],
    /// `gl_LightSource[0].spotDirection`, eye space, not normalized.
    pub light_spot_direction: [f32; 3],
    /// `gl_LightSource[0].spotExponent`.
    pub light_spot_exponent: f32,
    /// `gl_LightSource[0].spotCutoff`, degrees.
    pub light_spot_cutoff: f32,
    /// `gl_LightSource[0].spotCosCutoff` (Mesa clamps `cos(cutoff)` to `>= 0`, so 0 for 180).
    pub light_spot_cos_cutoff: f32,
    /// Constant, linear and quadratic attenuation.
    pub light_attenuation: [f32; 3],
    /// `gl_LightSource[0].ambient`.
    pub light_ambient: [f32; 4],
    /// `gl_LightSource[0].diffuse`.
    pub light_diffuse: [f32; 4],
    /// `gl_LightSource[0].specular`.
    pub light_specular: [f32; 4],
    /// `gl_FrontMaterial.emission`.
    pub material_emission: [f32; 4],
    /// `gl_FrontMaterial.ambient`.
    pub material_ambient: [f32; 4],
    /// `gl_FrontMaterial.diffuse`.
    pub material_diffuse: [f32; 4],
    /// `gl_FrontMaterial.specular`.
    pub material_specular: [f32; 4],
    /// `gl_FrontMaterial.shininess`.
    pub material_shininess: f32,
    /// `gl_LightModel.ambient`.
    pub light_model_ambient: [f32; 4],
}

impl BuiltinState {
    /// Every value with its GLSL name, in a fixed order.
    pub fn fields(&self) -> Vec<(&'static str, Vec<f32>)> {
        let mut out = vec![
            ("gl_ModelViewMatrix", self.modelview.to_vec()),
            ("gl_ProjectionMatrix", self.projection.to_vec()),
            ("gl_NormalMatrix", self.normal_matrix.to_vec()),
            ("gl_LightSource[0].position", self.light_position.to_vec()),
            (
                "gl_LightSource[0].halfVector",
                self.light_half_vector.to_vec(),
            ),
            (
                "gl_LightSource[0].spotDirection",
                self.light_spot_direction.to_vec(),
            ),
            (
                "gl_LightSource[0].spotExponent",
                vec![self.light_spot_exponent],
            ),
            ("gl_LightSource[0].spotCutoff", vec![self.light_spot_cutoff]),
            (
                "gl_LightSource[0].spotCosCutoff",
                vec![self.light_spot_cos_cutoff],
            ),
            (
                "gl_LightSource[0].attenuation",
                self.light_attenuation.to_vec(),
            ),
            ("gl_LightSource[0].ambient", self.light_ambient.to_vec()),
            ("gl_LightSource[0].diffuse", self.light_diffuse.to_vec()),
            ("gl_LightSource[0].specular", self.light_specular.to_vec()),
            ("gl_FrontMaterial.emission", self.material_emission.to_vec()),
            ("gl_FrontMaterial.ambient", self.material_ambient.to_vec()),
            ("gl_FrontMaterial.diffuse", self.material_diffuse.to_vec()),
            ("gl_FrontMaterial.specular", self.material_specular.to_vec()),
            ("gl_FrontMaterial.shininess", vec![self.material_shininess]),
            ("gl_LightModel.ambient", self.light_model_ambient.to_vec()),
        ];
        if let Some(mvp) = self.mvp {
            out.push(("gl_ModelViewProjectionMatrix", mvp.to_vec()));
        }
        out
    }

    /// The largest difference between two states, relative to the larger magnitude where that
    /// exceeds 1, and the name of the value where it occurs. Values one side lacks (`mvp`) are
    /// skipped.
    pub fn max_difference(&self, other: &BuiltinState) -> (f32, &'static str) {
        let theirs: BTreeMap<&str, Vec<f32>> = other.fields().into_iter().collect();
        let mut worst = (0.0f32, "");
        for (name, mine) in self.fields() {
            let Some(their) = theirs.get(name) else {
                continue;
            };
            for (a, b) in mine.iter().zip(their) {
                let d = (a - b).abs() / a.abs().max(b.abs()).max(1.0);
                if d > worst.0 || d.is_nan() {
                    worst = (d, name);
                }
            }
        }
        worst
    }
}

impl TutorialScene {
    /// Derives the view of `source`. Fails, naming the key, where the scene uses something
    /// the harness's Mesa and Vulkan drivers do not set up the way [`Scene::setup`] does.
    pub fn from_scene(source: Scene) -> Result<TutorialScene, SceneError> {
        let invalid = |key: &str, msg: &str| SceneError::Invalid {
            path: source.path.clone(),
            msg: format!(
                "key `{key}`: {msg} (the harness's renderers support the tutorial's scenes only)"
            ),
        };
        let f = &source.file;

        let program = f
            .program
            .as_ref()
            .ok_or_else(|| invalid("program", "a GLSL program is required"))?;
        let (Some(vs), Some(fs)) = (&program.vertex, &program.fragment) else {
            return Err(invalid(
                "program",
                "needs both a vertex and a fragment shader",
            ));
        };

        let mesh = if let (Some(t), None) = (f.mesh.torus, f.mesh.fill_quad) {
            MeshChoice::Torus {
                major: t.major,
                minor: t.minor,
                grid: TorusGrid { nu: t.nu, nv: t.nv },
            }
        } else if let (Some(q), None) = (f.mesh.fill_quad, f.mesh.torus) {
            MeshChoice::FillQuad { grid: q.grid }
        } else {
            let mesh = source.build_mesh().map_err(SceneError::Scene)?;
            MeshChoice::Other {
                triangles: mesh.triangle_count() as u64,
            }
        };

        let (Some(p), None, Some(l)) = (f.camera.perspective, f.camera.ortho, f.camera.look_at)
        else {
            return Err(invalid("camera", "needs `perspective` and `look_at`"));
        };
        let camera = Camera {
            fovy_deg: p.fovy,
            near: p.near,
            far: p.far,
            eye: l.eye,
            center: l.center,
            up: l.up,
        };

        // The drivers hard-code the tutorial's raster state; a scene asking for another one
        // would be drawn differently by Tessera (which follows the file) and by them.
        let st = &f.state;
        let tutorial_state = st.enable == [Capability::DepthTest, Capability::CullFace]
            && st.disable == [Capability::Dither, Capability::Blend]
            && st.depth_func == CompareFunc::Less
            && st.cull_face == Face::Back
            && st.shade_model == ShadeModel::Smooth
            && st.color_array;
        if !tutorial_state || f.clear_depth != 1.0 || f.precision.is_some() {
            return Err(invalid(
                "state",
                "expected the tutorial's raster state (depth test, back-face culling, \
                 smooth shading, the colour array, clear depth 1, no precision)",
            ));
        }

        let [light] = &f.light[..] else {
            return Err(invalid("light", "exactly one light (light 0) is supported"));
        };
        if light.index != 0 || light.enabled || light.matrix != LightMatrix::View {
            return Err(invalid(
                "light[0]",
                "must be light 0, not enabled, specified under the view matrix",
            ));
        }
        let spot = (light.spot_direction.is_some()
            || light.spot_cutoff.is_some()
            || light.spot_exponent.is_some())
        .then(|| Spot {
            // GL's initial values for what the scene leaves out.
            direction: light.spot_direction.unwrap_or([0.0, 0.0, -1.0]),
            cutoff_deg: light.spot_cutoff.unwrap_or(180.0),
            exponent: light.spot_exponent.unwrap_or(0.0),
        });
        // GL's initial values for light 0.
        let light = Light {
            position: light.position.unwrap_or([0.0, 0.0, 1.0, 0.0]),
            spot,
            attenuation: [
                light.constant_attenuation.unwrap_or(1.0),
                light.linear_attenuation.unwrap_or(0.0),
                light.quadratic_attenuation.unwrap_or(0.0),
            ],
            ambient: light.ambient.unwrap_or([0.0, 0.0, 0.0, 1.0]),
            diffuse: light.diffuse.unwrap_or([1.0; 4]),
            specular: light.specular.unwrap_or([1.0; 4]),
        };

        let lm = &f.light_model;
        if lm.local_viewer == Some(true) || lm.two_side == Some(true) || lm.color_control.is_some()
        {
            return Err(invalid(
                "light_model",
                "only `ambient` may differ from GL's defaults",
            ));
        }
        let light_model_ambient = lm.ambient.unwrap_or([0.2, 0.2, 0.2, 1.0]);

        // GL's initial material, overwritten in call order.
        let mut material = Material {
            ambient: [0.2, 0.2, 0.2, 1.0],
            diffuse: [0.8, 0.8, 0.8, 1.0],
            specular: [0.0, 0.0, 0.0, 1.0],
            emission: [0.0, 0.0, 0.0, 1.0],
            shininess: 0.0,
        };
        for (i, m) in f.material.iter().enumerate() {
            if m.face != Face::FrontAndBack {
                return Err(invalid(
                    &format!("material[{i}].face"),
                    "must be front_and_back",
                ));
            }
            material.ambient = m.ambient.unwrap_or(material.ambient);
            material.diffuse = m.diffuse.unwrap_or(material.diffuse);
            material.specular = m.specular.unwrap_or(material.specular);
            material.emission = m.emission.unwrap_or(material.emission);
            material.shininess = m.shininess.unwrap_or(material.shininess);
        }

        let mut textures = [TextureImage::placeholder(), TextureImage::placeholder()];
        for (i, t) in f.texture.iter().enumerate() {
            let key = format!("texture[{i}]");
            let slot = usize::try_from(t.unit)
                .ok()
                .and_then(|u| textures.get_mut(u))
                .ok_or_else(|| invalid(&format!("{key}.unit"), "must be 0 or 1"))?;
            if t.min_filter != Filter::Linear
                || t.mag_filter != Filter::Linear
                || t.wrap_s != Wrap::Repeat
                || t.wrap_t != Wrap::Repeat
                || t.env_mode != EnvMode::Modulate
                || t.enabled
            {
                return Err(invalid(
                    &key,
                    "must be linear, repeat, modulate and not enabled for fixed function",
                ));
            }
            *slot = if let Some(c) = &t.image.checkerboard {
                tessera_scene::texture::checkerboard(c).into()
            } else if let Some(r) = &t.image.rings {
                tessera_scene::texture::rings(r).into()
            } else {
                let file = source.resolve(t.image.png.as_deref().unwrap_or_default());
                tessera_scene::texture::load_png(&file)
                    .map_err(|msg| invalid(&format!("{key}.image.png"), &msg))?
                    .into()
            };
        }

        let mut uniforms = Uniforms {
            tex: 0,
            l3d: 0,
            light_dir: [0.0; 3],
            time: 0.0,
        };
        for (name, value) in &f.uniforms {
            let key = format!("uniforms.{name}");
            let unit = |v: &UniformValue| match v {
                UniformValue::Number(x) if x.fract() == 0.0 && (0.0..8.0).contains(x) => {
                    Ok(*x as i32)
                }
                _ => Err(invalid(&key, "must be a texture unit")),
            };
            match (name.as_str(), value) {
                ("tex", v) => uniforms.tex = unit(v)?,
                ("l3d", v) => uniforms.l3d = unit(v)?,
                ("lightDir", UniformValue::List(l)) if l.len() == 3 => {
                    uniforms.light_dir = [l[0] as f32, l[1] as f32, l[2] as f32];
                }
                ("time", UniformValue::Number(t)) => uniforms.time = *t as f32,
                ("time", UniformValue::Animated(a)) => uniforms.time = a.start as f32,
                _ => {
                    return Err(invalid(
                        &key,
                        "only tex, l3d (units), lightDir (vec3) and time (float) are supported",
                    ))
                }
            }
        }

        Ok(TutorialScene {
            name: source.name.clone(),
            vertex_shader: source.resolve(vs),
            fragment_shader: source.resolve(fs),
            mesh,
            camera,
            // A teapot is drawn under glutSolidTeapot's own transform, after the model's.
            model: match f.mesh.teapot {
                Some(t) => math::mul(
                    &math::model_matrix(&f.model.transforms),
                    &mesh::teapot_transform(t.size),
                ),
                None => math::model_matrix(&f.model.transforms),
            },
            light,
            light_model_ambient,
            material,
            textures,
            uniforms,
            current_color: f.state.color,
            clear_color: f.clear_color,
            front_face: st.front_face,
            source,
        })
    }

    /// Loads and derives the scene file at `path`.
    pub fn load(path: &Path) -> Result<TutorialScene, SceneError> {
        TutorialScene::from_scene(Scene::load(path)?)
    }

    /// This scene with its torus (if it draws one) subdivided as `grid`, for the vertex-bound
    /// workloads: the scene file's mesh is edited and the view derived again.
    pub fn with_torus_grid(&self, grid: TorusGrid) -> Result<TutorialScene, SceneError> {
        let mut source = self.source.clone();
        if let Some(t) = &mut source.file.mesh.torus {
            t.nu = grid.nu;
            t.nv = grid.nv;
        }
        TutorialScene::from_scene(source)
    }

    /// The light preset of `scene.json` the light is (`"directional"` for `w = 0`, `"spot"`
    /// with spot parameters, otherwise `"point"`).
    pub fn light_preset(&self) -> &'static str {
        if self.light.position[3] == 0.0 {
            "directional"
        } else if self.light.spot.is_some() {
            "spot"
        } else {
            "point"
        }
    }

    /// Builds the mesh the scene draws.
    pub fn build_mesh(&self) -> Result<Mesh, SceneError> {
        match self.mesh {
            MeshChoice::Torus { major, minor, grid } => {
                mesh::torus(major, minor, grid).map_err(|e| self.mesh_error(e))
            }
            MeshChoice::FillQuad { grid } => mesh::fill_quad(grid).map_err(|e| self.mesh_error(e)),
            MeshChoice::Other { .. } => self.source.build_mesh().map_err(SceneError::Scene),
        }
    }

    fn mesh_error(&self, e: MeshError) -> SceneError {
        SceneError::Invalid {
            path: self.source.path.clone(),
            msg: format!("mesh: {e}"),
        }
    }

    /// The model matrix: the product of the scene's model transform calls.
    pub fn model_matrix(&self) -> Mat4 {
        self.model
    }

    /// The built-in uniforms a `width x height` rendering of this scene exposes, computed in
    /// `f64` from the GL input state and rounded once, following Mesa's rules (eye-space light
    /// position and spot direction transformed by the view matrix, `halfVector` as for an
    /// infinite viewer and in Mesa's `f32` arithmetic, `spotCosCutoff` clamped to `>= 0`).
    pub fn builtin_state(&self, width: u32, height: u32) -> BuiltinState {
        let projection = self.camera.projection(width, height);
        let view = self.camera.view();
        let modelview = math::mul(&view, &self.model_matrix());
        let mvp = math::mul(&projection, &modelview);
        // The scene's model-views are rotations and translations: never singular.
        let normal = math::normal_matrix(&modelview).unwrap_or([f64::NAN; 9]);
        let eye_pos = math::transform(&view, self.light.position.map(f64::from)).map(|x| x as f32);
        let (spot_dir, cutoff, exponent) = match self.light.spot {
            Some(s) => (
                math::transform_dir(&view, s.direction.map(f64::from)),
                s.cutoff_deg,
                s.exponent,
            ),
            None => ([0.0, 0.0, -1.0], 180.0, 0.0),
        };
        let cos_cutoff = (f64::from(cutoff).to_radians().cos()).max(0.0);
        BuiltinState {
            modelview: modelview.map(|x| x as f32),
            projection: projection.map(|x| x as f32),
            mvp: Some(mvp.map(|x| x as f32)),
            normal_matrix: normal.map(|x| x as f32),
            light_position: eye_pos,
            light_half_vector: mesa_half_vector(eye_pos),
            light_spot_direction: spot_dir.map(|x| x as f32),
            light_spot_exponent: exponent,
            light_spot_cutoff: cutoff,
            light_spot_cos_cutoff: cos_cutoff as f32,
            light_attenuation: self.light.attenuation,
            light_ambient: self.light.ambient,
            light_diffuse: self.light.diffuse,
            light_specular: self.light.specular,
            material_emission: self.material.emission,
            material_ambient: self.material.ambient,
            material_diffuse: self.material.diffuse,
            material_specular: self.material.specular,
            material_shininess: self.material.shininess,
            light_model_ambient: self.light_model_ambient,
        }
    }

    /// Reads the scene's vertex and fragment shader sources.
    pub fn shader_sources(&self) -> Result<(String, String), SceneError> {
        let read = |path: &Path| {
            std::fs::read_to_string(path).map_err(|err| SceneError::Io {
                path: path.to_owned(),
                err,
            })
        };
        Ok((read(&self.vertex_shader)?, read(&self.fragment_shader)?))
    }
}

/// `gl_LightSource[n].halfVector` as Mesa computes it (`STATE_HALF_VECTOR` in
/// `src/mesa/program/prog_statevars.c`): `normalize(normalize(eye position.xyz) + (0,0,1))`, `w = 1`,
/// for every light, with `NORMALIZE_3FV`'s `f32` steps (squared length, `1/sqrtf`, multiply).
///
/// It is done in `f32` because the shaders raise it to `gl_FrontMaterial.shininess` (40): one ulp
/// of difference moves thousands of pixels by 1/255.
pub fn mesa_half_vector(eye_position: [f32; 4]) -> [f32; 4] {
    fn normalize(v: [f32; 3]) -> [f32; 3] {
        let len = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
        if len == 0.0 {
            return v;
        }
        let inv = 1.0 / len.sqrt();
        v.map(|x| x * inv)
    }
    let [x, y, z] = normalize([eye_position[0], eye_position[1], eye_position[2]]);
    let [x, y, z] = normalize([x, y, z + 1.0]);
    [x, y, z, 1.0]
}

/// A `probe_*` entry of `scene.json`: the built-ins llvmpipe exposed for one light and mesh.
#[derive(Clone, Debug, PartialEq)]
pub struct Probe {
    /// The key, e.g. `probe_spot_fillquad_512`.
    pub key: String,
    /// The light preset (`"directional"`, `"point"`, `"spot"`).
    pub light: String,
    /// Whether it was measured on the fill quad (otherwise on the torus).
    pub fill_quad: bool,
    /// The viewport side it was measured at (square).
    pub size: u32,
    /// The values (without `mvp`, which the probes do not record).
    pub state: BuiltinState,
}

/// The culling scenes of `scenes/bench` the harness draws: 1000 teapots in one buffer seen
/// from street level, and a 2M-triangle sphere seen from close to its surface.
pub const CULLING_SCENES: [&str; 2] = ["city", "closeup"];

/// The tutorial scenes, derived from their scene files.
#[derive(Clone, Debug)]
pub struct TutorialSet {
    /// The scenes, sorted by name ([`TUTORIAL_SCENES`]).
    pub scenes: Vec<TutorialScene>,
    /// The torus grids the harness draws, by triangle count (20 000, the scene files' grid,
    /// and 200 000 for the vertex-bound workloads).
    pub torus_grids: BTreeMap<u64, TorusGrid>,
}

impl TutorialSet {
    /// The repository's tutorial scene directory (`scenes/tutorial`).
    pub fn default_dir() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/tutorial")
    }

    /// The repository's benchmark scene directory (`scenes/bench`, holding the
    /// [`CULLING_SCENES`]).
    pub fn bench_dir() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/bench")
    }

    /// Loads `dir/NAME.toml` for each of the [`TUTORIAL_SCENES`].
    pub fn load(dir: &Path) -> Result<TutorialSet, SceneError> {
        let scenes = TUTORIAL_SCENES
            .iter()
            .map(|name| TutorialScene::load(&dir.join(format!("{name}.toml"))))
            .collect::<Result<Vec<_>, _>>()?;
        let torus_grids = [TorusGrid::TRIS_20K, TorusGrid::TRIS_200K]
            .into_iter()
            .map(|g| (g.triangle_count(), g))
            .collect();
        Ok(TutorialSet {
            scenes,
            torus_grids,
        })
    }

    /// The scene called `name`.
    pub fn scene(&self, name: &str) -> Option<&TutorialScene> {
        self.scenes.iter().find(|s| s.name == name)
    }

    /// Every scene with its torus subdivided as `grid` (the fill quad unchanged).
    pub fn with_torus_grid(&self, grid: TorusGrid) -> Result<Vec<TutorialScene>, SceneError> {
        self.scenes
            .iter()
            .map(|s| s.with_torus_grid(grid))
            .collect()
    }
}

/// Reference data of `shaders/tutorial/scene.json`, the description the scene files were
/// generated from: what the tests hold the derived state to.
#[derive(Clone, Debug)]
pub struct Reference {
    /// The `probe_*` entries.
    pub probes: Vec<Probe>,
    /// `scene.json["matrices"]`: for each `"WxH"`, each matrix name (`projection`, `view`,
    /// `model_torus`, `modelview_torus`, `mvp_torus`, `mvp_quad`), column-major.
    pub matrices: BTreeMap<String, BTreeMap<String, [f32; 16]>>,
    /// Light preset (`"directional"`, `"point"`, `"spot"`) and mesh (`"torus"`, `"fill_quad"`)
    /// of each scene, by name.
    pub shaders: BTreeMap<String, (String, String)>,
    /// Torus grids by triangle count.
    pub torus_grids: BTreeMap<u64, TorusGrid>,
}

impl Reference {
    /// The repository's `shaders/tutorial/scene.json`.
    pub fn default_path() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../shaders/tutorial/scene.json")
    }

    /// Reads the reference data of the `scene.json` at `path`.
    pub fn load(path: &Path) -> Result<Reference, SceneError> {
        let text = std::fs::read_to_string(path).map_err(|err| SceneError::Io {
            path: path.to_owned(),
            err,
        })?;
        Reference::parse(&text).map_err(|msg| SceneError::Invalid {
            path: path.to_owned(),
            msg,
        })
    }

    fn parse(text: &str) -> Result<Reference, String> {
        let raw: RawFile = serde_json::from_str(text).map_err(|e| e.to_string())?;
        let mut torus_grids = BTreeMap::new();
        for (tris, [nu, nv]) in &raw.mesh.grids {
            let tris: u64 = tris
                .parse()
                .map_err(|_| format!("mesh.grids: key {tris:?} is not a triangle count"))?;
            torus_grids.insert(tris, TorusGrid { nu: *nu, nv: *nv });
        }
        let probes = raw
            .rest
            .iter()
            .filter_map(|(key, v)| key.strip_prefix("probe_").map(|rest| (key, rest, v)))
            .map(|(key, rest, v)| {
                let probe: RawProbe =
                    serde_json::from_value(v.clone()).map_err(|e| format!("{key}: {e}"))?;
                parse_probe(key, rest, &probe)
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Reference {
            probes,
            matrices: raw.matrices,
            shaders: raw
                .shaders
                .into_iter()
                .map(|(name, s)| (name, (s.light0, s.mesh)))
                .collect(),
            torus_grids,
        })
    }
}

fn parse_probe(key: &str, rest: &str, v: &RawProbe) -> Result<Probe, String> {
    let parts: Vec<&str> = rest.split('_').collect();
    let [light, mesh, size] = parts[..] else {
        return Err(format!("{key}: expected probe_<light>_<mesh>_<size>"));
    };
    let size: u32 = size
        .parse()
        .map_err(|_| format!("{key}: size {size:?} is not a number"))?;
    Ok(Probe {
        key: key.to_owned(),
        light: light.to_owned(),
        fill_quad: match mesh {
            "torus" => false,
            "fillquad" => true,
            other => return Err(format!("{key}: unknown mesh {other:?}")),
        },
        size,
        state: BuiltinState {
            modelview: v.modelview,
            projection: v.projection,
            mvp: None,
            normal_matrix: v.normal_matrix,
            light_position: v.position,
            light_half_vector: v.half_vector,
            light_spot_direction: v.spot_direction,
            light_spot_exponent: v.spot_exponent,
            light_spot_cutoff: v.spot_cutoff,
            light_spot_cos_cutoff: v.spot_cos_cutoff,
            light_attenuation: [
                v.constant_attenuation,
                v.linear_attenuation,
                v.quadratic_attenuation,
            ],
            light_ambient: v.ambient,
            light_diffuse: v.diffuse,
            light_specular: v.specular,
            material_emission: v.m_emission,
            material_ambient: v.m_ambient,
            material_diffuse: v.m_diffuse,
            material_specular: v.m_specular,
            material_shininess: v.shininess,
            light_model_ambient: v.light_model_ambient,
        },
    })
}

/// Why the scene file could not be used.
#[derive(Debug)]
pub enum SceneError {
    /// A file could not be read.
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        err: std::io::Error,
    },
    /// A scene file could not be loaded.
    Scene(tessera_scene::SceneError),
    /// A scene is outside what the harness supports, or `scene.json` is not what this crate
    /// understands.
    Invalid {
        /// The file.
        path: PathBuf,
        /// What is wrong, naming the field.
        msg: String,
    },
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SceneError::Io { path, err } => write!(f, "{}: {err}", path.display()),
            SceneError::Scene(e) => write!(f, "{e}"),
            SceneError::Invalid { path, msg } => write!(f, "{}: {msg}", path.display()),
        }
    }
}

impl Error for SceneError {
    fn source(&self) -> Option<&(dyn Error + 'static)> {
        match self {
            SceneError::Io { err, .. } => Some(err),
            SceneError::Scene(e) => Some(e),
            SceneError::Invalid { .. } => None,
        }
    }
}

impl From<tessera_scene::SceneError> for SceneError {
    fn from(e: tessera_scene::SceneError) -> Self {
        SceneError::Scene(e)
    }
}

#[derive(Deserialize)]
struct RawFile {
    matrices: BTreeMap<String, BTreeMap<String, [f32; 16]>>,
    mesh: RawMesh,
    shaders: BTreeMap<String, RawShader>,
    /// Every other top-level entry; the `probe_*` ones are parsed as [`RawProbe`].
    #[serde(flatten)]
    rest: BTreeMap<String, serde_json::Value>,
}

#[derive(Deserialize)]
struct RawMesh {
    grids: BTreeMap<String, [u32; 2]>,
}

#[derive(Deserialize)]
struct RawShader {
    mesh: String,
    light0: String,
}

#[derive(Deserialize)]
struct RawProbe {
    #[serde(rename = "gl_LightSource[0].position")]
    position: [f32; 4],
    #[serde(rename = "gl_LightSource[0].halfVector")]
    half_vector: [f32; 4],
    #[serde(rename = "gl_LightSource[0].spotDirection")]
    spot_direction: [f32; 3],
    #[serde(rename = "gl_LightSource[0].spotExponent")]
    spot_exponent: f32,
    #[serde(rename = "gl_LightSource[0].spotCutoff")]
    spot_cutoff: f32,
    #[serde(rename = "gl_LightSource[0].spotCosCutoff")]
    spot_cos_cutoff: f32,
    #[serde(rename = "gl_LightSource[0].constantAttenuation")]
    constant_attenuation: f32,
    #[serde(rename = "gl_LightSource[0].linearAttenuation")]
    linear_attenuation: f32,
    #[serde(rename = "gl_LightSource[0].quadraticAttenuation")]
    quadratic_attenuation: f32,
    #[serde(rename = "gl_FrontMaterial.shininess")]
    shininess: f32,
    #[serde(rename = "gl_LightSource[0].ambient")]
    ambient: [f32; 4],
    #[serde(rename = "gl_LightSource[0].diffuse")]
    diffuse: [f32; 4],
    #[serde(rename = "gl_LightSource[0].specular")]
    specular: [f32; 4],
    #[serde(rename = "gl_FrontMaterial.emission")]
    m_emission: [f32; 4],
    #[serde(rename = "gl_FrontMaterial.ambient")]
    m_ambient: [f32; 4],
    #[serde(rename = "gl_FrontMaterial.diffuse")]
    m_diffuse: [f32; 4],
    #[serde(rename = "gl_FrontMaterial.specular")]
    m_specular: [f32; 4],
    #[serde(rename = "gl_LightModel.ambient")]
    light_model_ambient: [f32; 4],
    #[serde(rename = "gl_ModelViewMatrix_colmajor")]
    modelview: [f32; 16],
    #[serde(rename = "gl_ProjectionMatrix_colmajor")]
    projection: [f32; 16],
    #[serde(rename = "gl_NormalMatrix_colmajor")]
    normal_matrix: [f32; 9],
}

#[cfg(test)]
mod tests {
    use super::*;

    fn set() -> TutorialSet {
        TutorialSet::load(&TutorialSet::default_dir()).unwrap()
    }

    fn reference() -> Reference {
        Reference::load(&Reference::default_path()).unwrap()
    }

    /// A scene whose light preset and mesh are the probe's.
    fn scene_for<'a>(set: &'a TutorialSet, probe: &Probe) -> &'a TutorialScene {
        set.scenes
            .iter()
            .find(|s| {
                s.light_preset() == probe.light
                    && matches!(s.mesh, MeshChoice::FillQuad { .. }) == probe.fill_quad
            })
            .unwrap()
    }

    #[test]
    fn loads_the_seventeen_scenes_with_their_shaders() {
        let set = set();
        assert_eq!(set.scenes.len(), 17);
        for s in &set.scenes {
            let (vs, fs) = s.shader_sources().unwrap();
            assert!(
                vs.contains("void main") && fs.contains("gl_FragColor"),
                "{}",
                s.name
            );
        }
        let quad = set.scene("fill_spotlight_quad").unwrap();
        assert_eq!(quad.mesh, MeshChoice::FillQuad { grid: 24 });
        assert!(quad.vertex_shader.ends_with("spotlight_pixel.vert"));
        assert_eq!(quad.light.spot.unwrap().cutoff_deg, 30.0);
        assert_eq!(quad.model_matrix(), math::IDENTITY);
        let hello = set.scene("hello").unwrap();
        assert_eq!(
            hello.model_matrix(),
            math::mul(
                &math::rotation(-55.0, [1.0, 0.0, 0.0]),
                &math::rotation(20.0, [0.0, 0.0, 1.0])
            )
        );
        assert_eq!(hello.light.position[3], 0.0);
        assert_eq!(
            set.scene("pointlight_pixel").unwrap().light.position,
            [2.0, 2.0, 3.0, 1.0]
        );
        assert_eq!(set.scene("wave").unwrap().uniforms.time, 100.0);
        assert_eq!(hello.clear_color, [1.0; 4]);
        assert_eq!(hello.textures[0], TextureImage::placeholder());
    }

    #[test]
    fn the_scene_files_are_the_scenes_of_scene_json() {
        let set = set();
        let reference = reference();
        let names: Vec<&str> = reference.shaders.keys().map(String::as_str).collect();
        assert_eq!(names, TUTORIAL_SCENES);
        for s in &set.scenes {
            let (light, mesh) = &reference.shaders[&s.name];
            assert_eq!(s.light_preset(), light, "{}", s.name);
            let quad = matches!(s.mesh, MeshChoice::FillQuad { .. });
            assert_eq!(quad, mesh == "fill_quad", "{}", s.name);
        }
    }

    #[test]
    fn torus_grids_agree_with_tessera_mesh_and_scene_json() {
        let set = set();
        assert_eq!(set.torus_grids[&20_000], TorusGrid::TRIS_20K);
        assert_eq!(set.torus_grids[&200_000], TorusGrid::TRIS_200K);
        assert_eq!(reference().torus_grids, set.torus_grids);
        let MeshChoice::Torus { major, minor, grid } = set.scene("toon1").unwrap().mesh else {
            panic!("toon1 draws the torus");
        };
        assert_eq!(
            (major, minor, grid),
            (
                mesh::TUTORIAL_TORUS_MAJOR,
                mesh::TUTORIAL_TORUS_MINOR,
                TorusGrid::TRIS_20K
            )
        );
    }

    #[test]
    fn a_torus_variant_edits_the_scene_file() {
        let set = set();
        let big = set.with_torus_grid(TorusGrid::TRIS_200K).unwrap();
        let toon = big.iter().find(|s| s.name == "toon1").unwrap();
        assert_eq!(toon.mesh.triangle_count(), 200_000);
        assert_eq!(toon.source.build_mesh().unwrap().triangle_count(), 200_000);
        let quad = big
            .iter()
            .find(|s| s.name == "fill_spotlight_quad")
            .unwrap();
        assert_eq!(quad, set.scene("fill_spotlight_quad").unwrap());
    }

    #[test]
    fn hand_computed_builtins_match_the_llvmpipe_probes() {
        let set = set();
        let reference = reference();
        assert_eq!(reference.probes.len(), 4);
        for probe in &reference.probes {
            let scene = scene_for(&set, probe);
            let mine = scene.builtin_state(probe.size, probe.size);
            let (d, at) = mine.max_difference(&probe.state);
            assert!(d <= 2e-7, "{}: {at} differs by {d}", probe.key);
            // Mesa's f32 half-vector rule is reproduced to the bit.
            assert_eq!(
                mine.light_half_vector, probe.state.light_half_vector,
                "{}",
                probe.key
            );
            assert_eq!(
                mine.light_position, probe.state.light_position,
                "{}",
                probe.key
            );
        }
    }

    #[test]
    fn hand_computed_matrices_match_scene_json() {
        let set = set();
        let torus = set.scene("hello").unwrap();
        let quad = set.scene("fill_spotlight_quad").unwrap();
        for (size, mats) in &reference().matrices {
            let (w, h) = size.split_once('x').unwrap();
            let (w, h) = (w.parse().unwrap(), h.parse().unwrap());
            let t = torus.builtin_state(w, h);
            let q = quad.builtin_state(w, h);
            let view = torus.camera.view().map(|x| x as f32);
            let model = torus.model_matrix().map(|x| x as f32);
            for (name, mine) in [
                ("projection", t.projection),
                ("view", view),
                ("model_torus", model),
                ("modelview_torus", t.modelview),
                ("mvp_torus", t.mvp.unwrap()),
                ("mvp_quad", q.mvp.unwrap()),
            ] {
                for (a, b) in mine.iter().zip(&mats[name]) {
                    assert!(
                        (a - b).abs() <= 3e-7 * b.abs().max(1.0),
                        "{size} {name}: {mine:?}"
                    );
                }
            }
        }
    }

    #[test]
    fn textures_follow_the_scene_json_formulas() {
        let set = set();
        let [checker, rings] = &set.scene("multitex_add").unwrap().textures;
        let (light, dark) = ([235, 225, 200, 255], [40, 80, 160, 255]);
        assert_eq!(checker.texel(0, 0), Some(light));
        assert_eq!(checker.texel(31, 31), Some(light));
        assert_eq!(checker.texel(32, 0), Some(dark));
        assert_eq!(checker.texel(0, 63), Some(dark));
        assert_eq!(checker.texel(32, 32), Some(light));
        assert_eq!(checker.texel(255, 0), Some(dark));
        assert_eq!(checker.texel(256, 0), None);
        // Values computed independently with Python's math module from the scene.json formula.
        assert_eq!(rings.texel(127, 127), Some([253, 228, 51, 255]));
        assert_eq!(rings.texel(144, 128), Some([1, 26, 0, 255]));
        assert_eq!(rings.texel(0, 0), Some([0, 26, 9, 255]));
        assert_eq!(rings.texel(255, 17), Some([7, 31, 22, 255]));
        assert_eq!(rings.texel(128, 136), Some([109, 113, 23, 255]));
        assert_eq!(rings.rgba.len(), 256 * 256 * 4);
    }

    #[test]
    fn a_scene_the_drivers_cannot_draw_is_rejected_with_the_key_named() {
        let dir = TutorialSet::default_dir();
        let err = TutorialScene::load(&dir.join("ff_dirlight.toml"))
            .unwrap_err()
            .to_string();
        assert!(err.contains("key `program`"), "ff_dirlight: {err}");
        // Any mesh of the scene format is drawn (the drivers upload what it builds), with
        // GLUT's clockwise teapot winding.
        let teapot = TutorialScene::load(&dir.join("hello_teapot.toml")).unwrap();
        assert!(matches!(teapot.mesh, MeshChoice::Other { triangles } if triangles > 0));
        let text = std::fs::read_to_string(dir.join("hello.toml")).unwrap();
        let edited = text.replace("matrix = \"view\"", "matrix = \"identity\"");
        let scene = Scene::from_toml(&dir.join("hello.toml"), &edited).unwrap();
        let err = TutorialScene::from_scene(scene).unwrap_err().to_string();
        assert!(err.contains("key `light[0]`"), "{err}");
        assert!(matches!(
            TutorialSet::load(Path::new("/nonexistent")),
            Err(SceneError::Scene(_))
        ));
    }
}
