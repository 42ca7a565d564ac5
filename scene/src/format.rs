//! The TOML schema of scene files (documented for users in `docs/scenes.md`).
//!
//! Every table rejects unknown keys (`deny_unknown_fields`) and every enumerated value is a
//! closed set, so a typo is an error naming the key rather than a silently different scene.
//! Range checks that serde cannot express are in [`super::validate`].

use std::collections::BTreeMap;

use serde::Deserialize;

/// A whole scene file.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SceneFile {
    /// One line shown in tables and the gallery.
    #[serde(default)]
    pub description: String,
    /// Default framebuffer size `[width, height]` (the CLI's `--size` overrides it).
    #[serde(default = "default_size")]
    pub size: [u32; 2],
    /// `glClearColor`.
    #[serde(default = "default_clear_color")]
    pub clear_color: [f32; 4],
    /// `glClearDepth`.
    #[serde(default = "default_clear_depth")]
    pub clear_depth: f64,
    /// The JIT precision tier of the scene's program (`None`: precise); `tessera render
    /// --precision` overrides it.
    #[serde(default)]
    pub precision: Option<PrecisionSpec>,
    /// Projection and view.
    pub camera: Camera,
    /// The model transform, multiplied on after the view.
    #[serde(default)]
    pub model: Model,
    /// The geometry drawn.
    pub mesh: MeshSpec,
    /// The GLSL program; absent means fixed function.
    pub program: Option<Program>,
    /// User uniform values by name.
    #[serde(default)]
    pub uniforms: BTreeMap<String, UniformValue>,
    /// Lights (`glLight`), each specified under a chosen matrix.
    #[serde(default)]
    pub light: Vec<Light>,
    /// `glLightModel`.
    #[serde(default)]
    pub light_model: LightModel,
    /// `glMaterial`, in order.
    #[serde(default)]
    pub material: Vec<Material>,
    /// Texture units.
    #[serde(default)]
    pub texture: Vec<Texture>,
    /// Capabilities and per-fragment state.
    #[serde(default)]
    pub state: State,
}

/// `precision`: a JIT precision tier, spelled as on the command line.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum PrecisionSpec {
    /// [`tessera_engine::Precision::Precise`].
    Precise,
    /// [`tessera_engine::Precision::Fast`].
    Fast,
    /// [`tessera_engine::Precision::Draft`].
    Draft,
}

impl From<PrecisionSpec> for tessera_engine::Precision {
    fn from(p: PrecisionSpec) -> Self {
        match p {
            PrecisionSpec::Precise => tessera_engine::Precision::Precise,
            PrecisionSpec::Fast => tessera_engine::Precision::Fast,
            PrecisionSpec::Draft => tessera_engine::Precision::Draft,
        }
    }
}

fn default_size() -> [u32; 2] {
    [512, 512]
}

fn default_clear_color() -> [f32; 4] {
    [0.0, 0.0, 0.0, 0.0]
}

fn default_clear_depth() -> f64 {
    1.0
}

/// `[camera]`: one projection and an optional `gluLookAt`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Camera {
    /// `gluPerspective(fovy, width/height, near, far)`.
    pub perspective: Option<Perspective>,
    /// `glOrtho`.
    pub ortho: Option<Ortho>,
    /// `gluLookAt`, multiplied onto the identity model-view.
    pub look_at: Option<LookAt>,
}

/// `gluPerspective` parameters; the aspect ratio is the framebuffer's.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Perspective {
    /// Vertical field of view in degrees.
    pub fovy: f64,
    /// Near plane distance.
    pub near: f64,
    /// Far plane distance.
    pub far: f64,
}

/// `glOrtho` parameters.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Ortho {
    /// Left plane.
    pub left: f64,
    /// Right plane.
    pub right: f64,
    /// Bottom plane.
    pub bottom: f64,
    /// Top plane.
    pub top: f64,
    /// Near plane.
    pub near: f64,
    /// Far plane.
    pub far: f64,
}

/// `gluLookAt` parameters.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct LookAt {
    /// Eye position.
    pub eye: [f64; 3],
    /// Point looked at.
    pub center: [f64; 3],
    /// Up direction.
    pub up: [f64; 3],
}

/// `[model]`: transforms in call order (the last one acts on the vertices first).
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Model {
    /// The `glRotate` / `glTranslate` / `glScale` / `glMultMatrix` calls.
    #[serde(default)]
    pub transforms: Vec<Transform>,
}

/// One model transform call.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
pub enum Transform {
    /// `glRotate(angle_degrees, x, y, z)`.
    Rotate([f64; 4]),
    /// `glTranslate(x, y, z)`.
    Translate([f64; 3]),
    /// `glScale(x, y, z)`.
    Scale([f64; 3]),
    /// `glMultMatrix(m)`, column-major.
    Matrix([f64; 16]),
}

/// `[mesh]`: exactly one kind.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MeshSpec {
    /// `tessera::mesh::torus`.
    pub torus: Option<TorusSpec>,
    /// `tessera::mesh::fill_quad`.
    pub fill_quad: Option<FillQuadSpec>,
    /// `tessera::mesh::teapot`, drawn as `glutSolidTeapot(size)`.
    pub teapot: Option<TeapotSpec>,
    /// `tessera::mesh::uv_sphere`.
    pub sphere: Option<SphereSpec>,
    /// `tessera::mesh::cube`.
    pub cube: Option<CubeSpec>,
    /// A Wavefront OBJ file, relative to the scene file.
    pub obj: Option<String>,
    /// Copies of the mesh on a grid, baked into one mesh (one draw, one buffer).
    pub instances: Option<InstancesSpec>,
}

/// `[mesh] instances`: `count[0] x count[1]` copies of the mesh, copy `(i, j)` translated by
/// `i * spacing[0]` along object x and `j * spacing[1]` along object `axis` (1: y, 2: z),
/// the grid centred on the origin.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct InstancesSpec {
    /// Copies along x and along `axis`.
    pub count: [u32; 2],
    /// Distance between copies along x and along `axis`.
    pub spacing: [f64; 2],
    /// The second grid axis of object space: 1 (y) or 2 (z).
    #[serde(default = "default_instance_axis")]
    pub axis: u32,
}

fn default_instance_axis() -> u32 {
    1
}

/// Torus parameters.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TorusSpec {
    /// Major radius `R`.
    pub major: f64,
    /// Minor radius `r`.
    pub minor: f64,
    /// Segments around the main ring.
    pub nu: u32,
    /// Segments around the tube.
    pub nv: u32,
}

/// Fill quad parameters.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct FillQuadSpec {
    /// Cells per side.
    pub grid: u32,
}

/// Teapot parameters.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TeapotSpec {
    /// `glutSolidTeapot(size)`.
    pub size: f64,
    /// Evaluator grid per patch (GLUT: 7).
    #[serde(default = "default_teapot_grid")]
    pub grid: u32,
}

fn default_teapot_grid() -> u32 {
    crate::mesh::TEAPOT_GRID
}

/// Sphere parameters.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SphereSpec {
    /// Radius.
    pub radius: f64,
    /// Segments around the axis.
    pub slices: u32,
    /// Segments from pole to pole.
    pub stacks: u32,
}

/// Cube parameters.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CubeSpec {
    /// Half the edge length.
    pub half: f64,
}

/// `[program]`: GLSL shader files relative to the scene file; a missing stage is GL's fixed
/// function for that stage.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Program {
    /// Vertex shader file.
    pub vertex: Option<String>,
    /// Fragment shader file.
    pub fragment: Option<String>,
}

/// A uniform value: a number, a list of numbers (vector, matrix or array, converted to the
/// uniform's declared type), or an animated float.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(untagged)]
pub enum UniformValue {
    /// A scalar (float, int, bool or sampler unit).
    Number(f64),
    /// A vector, matrix (column-major) or array, flattened.
    List(Vec<f64>),
    /// A float that changes per frame: `start + frame * per_frame`.
    Animated(Animated),
}

/// `{ start = 100.0, per_frame = 1.0 }`.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Animated {
    /// Value at frame 0.
    pub start: f64,
    /// Increment per frame.
    pub per_frame: f64,
}

/// Which model-view matrix is loaded when a light is specified (GL stores position and spot
/// direction transformed by it, i.e. in eye space).
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum LightMatrix {
    /// The identity: the values are eye coordinates.
    Identity,
    /// The camera's view matrix (after `gluLookAt`): world coordinates, as a GLUT program that
    /// sets its lights right after `gluLookAt`.
    View,
    /// View times model: object coordinates.
    Model,
}

/// `[[light]]`: every `glLight` parameter; the ones left out keep GL's defaults.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Light {
    /// `GL_LIGHTi`.
    pub index: u32,
    /// `glEnable(GL_LIGHTi)`.
    #[serde(default)]
    pub enabled: bool,
    /// The matrix loaded while the light is specified.
    #[serde(default = "default_light_matrix")]
    pub matrix: LightMatrix,
    /// `GL_AMBIENT`.
    pub ambient: Option<[f32; 4]>,
    /// `GL_DIFFUSE`.
    pub diffuse: Option<[f32; 4]>,
    /// `GL_SPECULAR`.
    pub specular: Option<[f32; 4]>,
    /// `GL_POSITION`.
    pub position: Option<[f32; 4]>,
    /// `GL_SPOT_DIRECTION`.
    pub spot_direction: Option<[f32; 3]>,
    /// `GL_SPOT_EXPONENT`.
    pub spot_exponent: Option<f32>,
    /// `GL_SPOT_CUTOFF`.
    pub spot_cutoff: Option<f32>,
    /// `GL_CONSTANT_ATTENUATION`.
    pub constant_attenuation: Option<f32>,
    /// `GL_LINEAR_ATTENUATION`.
    pub linear_attenuation: Option<f32>,
    /// `GL_QUADRATIC_ATTENUATION`.
    pub quadratic_attenuation: Option<f32>,
}

fn default_light_matrix() -> LightMatrix {
    LightMatrix::View
}

/// `[light_model]`.
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct LightModel {
    /// `GL_LIGHT_MODEL_AMBIENT`.
    pub ambient: Option<[f32; 4]>,
    /// `GL_LIGHT_MODEL_LOCAL_VIEWER`.
    pub local_viewer: Option<bool>,
    /// `GL_LIGHT_MODEL_TWO_SIDE`.
    pub two_side: Option<bool>,
    /// `GL_LIGHT_MODEL_COLOR_CONTROL`.
    pub color_control: Option<ColorControl>,
}

/// `GL_LIGHT_MODEL_COLOR_CONTROL` values.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum ColorControl {
    /// `GL_SINGLE_COLOR`.
    SingleColor,
    /// `GL_SEPARATE_SPECULAR_COLOR`.
    SeparateSpecularColor,
}

/// `[[material]]`: `glMaterial` for a face.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Material {
    /// Which faces.
    #[serde(default = "default_face")]
    pub face: Face,
    /// `GL_AMBIENT`.
    pub ambient: Option<[f32; 4]>,
    /// `GL_DIFFUSE`.
    pub diffuse: Option<[f32; 4]>,
    /// `GL_SPECULAR`.
    pub specular: Option<[f32; 4]>,
    /// `GL_EMISSION`.
    pub emission: Option<[f32; 4]>,
    /// `GL_SHININESS`.
    pub shininess: Option<f32>,
}

fn default_face() -> Face {
    Face::FrontAndBack
}

/// Polygon faces.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Face {
    /// `GL_FRONT`.
    Front,
    /// `GL_BACK`.
    Back,
    /// `GL_FRONT_AND_BACK`.
    FrontAndBack,
}

/// `[[texture]]`: a 2D texture bound to a unit.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Texture {
    /// Texture unit (`GL_TEXTUREi`).
    pub unit: u32,
    /// The image.
    pub image: TextureImage,
    /// `GL_TEXTURE_MIN_FILTER`.
    #[serde(default = "default_filter")]
    pub min_filter: Filter,
    /// `GL_TEXTURE_MAG_FILTER`.
    #[serde(default = "default_filter")]
    pub mag_filter: Filter,
    /// `GL_TEXTURE_WRAP_S`.
    #[serde(default = "default_wrap")]
    pub wrap_s: Wrap,
    /// `GL_TEXTURE_WRAP_T`.
    #[serde(default = "default_wrap")]
    pub wrap_t: Wrap,
    /// `GL_TEXTURE_ENV_MODE` of the unit.
    #[serde(default = "default_env")]
    pub env_mode: EnvMode,
    /// `glEnable(GL_TEXTURE_2D)` on the unit (fixed-function texturing; shaders sample
    /// regardless).
    #[serde(default)]
    pub enabled: bool,
}

fn default_filter() -> Filter {
    Filter::Linear
}

fn default_wrap() -> Wrap {
    Wrap::Repeat
}

fn default_env() -> EnvMode {
    EnvMode::Modulate
}

/// Where a texture's texels come from: exactly one key.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TextureImage {
    /// A PNG file relative to the scene file; row 0 of the file is uploaded first.
    pub png: Option<String>,
    /// A procedural checkerboard.
    pub checkerboard: Option<Checkerboard>,
    /// Procedural radial rings.
    pub rings: Option<Rings>,
}

/// `texel(x, y) = ((x / square) + (y / square)) odd ? odd : even`.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Checkerboard {
    /// `[width, height]` in texels.
    pub size: [u32; 2],
    /// Side of one square in texels.
    pub square: u32,
    /// RGBA8 of the squares whose index sum is even.
    pub even: [u8; 4],
    /// RGBA8 of the others.
    pub odd: [u8; 4],
}

/// `scene.json`'s radial rings: `d = hypot(x+0.5-W/2, y+0.5-H/2)`, `r = 0.5+0.5 cos(2 pi d /
/// period)`, `fall = 1 - d/falloff`, texel `[u8(r fall), u8(0.8 r fall + 0.1), u8(0.2 r), 255]`.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Rings {
    /// `[width, height]` in texels.
    pub size: [u32; 2],
    /// Ring period in texels.
    pub period: f64,
    /// Distance at which the brightness falls to 0.
    pub falloff: f64,
}

/// Texture filters.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Filter {
    /// `GL_NEAREST`.
    Nearest,
    /// `GL_LINEAR`.
    Linear,
    /// `GL_NEAREST_MIPMAP_NEAREST`.
    NearestMipmapNearest,
    /// `GL_LINEAR_MIPMAP_NEAREST`.
    LinearMipmapNearest,
    /// `GL_NEAREST_MIPMAP_LINEAR`.
    NearestMipmapLinear,
    /// `GL_LINEAR_MIPMAP_LINEAR`.
    LinearMipmapLinear,
}

/// Texture wrap modes.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Wrap {
    /// `GL_REPEAT`.
    Repeat,
    /// `GL_CLAMP`.
    Clamp,
    /// `GL_CLAMP_TO_EDGE`.
    ClampToEdge,
    /// `GL_CLAMP_TO_BORDER`.
    ClampToBorder,
    /// `GL_MIRRORED_REPEAT`.
    MirroredRepeat,
}

/// Texture environment modes.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum EnvMode {
    /// `GL_MODULATE`.
    Modulate,
    /// `GL_REPLACE`.
    Replace,
    /// `GL_DECAL`.
    Decal,
    /// `GL_BLEND`.
    Blend,
    /// `GL_ADD`.
    Add,
}

/// `[state]`: capabilities and per-fragment state. GL's defaults apply to what is left out,
/// except that depth testing is on by default here (every bundled scene uses it).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct State {
    /// Capabilities to `glEnable`.
    #[serde(default = "default_enable")]
    pub enable: Vec<Capability>,
    /// Capabilities to `glDisable` (after the enables).
    #[serde(default)]
    pub disable: Vec<Capability>,
    /// `glDepthFunc`.
    #[serde(default = "default_depth_func")]
    pub depth_func: CompareFunc,
    /// `glCullFace`.
    #[serde(default = "default_cull")]
    pub cull_face: Face,
    /// `glFrontFace`.
    #[serde(default = "default_front_face")]
    pub front_face: Winding,
    /// `glShadeModel`.
    #[serde(default = "default_shade_model")]
    pub shade_model: ShadeModel,
    /// `glColor4f`: the current colour (used where the mesh's colour array is off).
    #[serde(default = "default_color")]
    pub color: [f32; 4],
    /// Whether the mesh's colour array is enabled (`GL_COLOR_ARRAY`).
    #[serde(default = "default_true")]
    pub color_array: bool,
}

impl Default for State {
    fn default() -> Self {
        State {
            enable: default_enable(),
            disable: Vec::new(),
            depth_func: default_depth_func(),
            cull_face: default_cull(),
            front_face: default_front_face(),
            shade_model: default_shade_model(),
            color: default_color(),
            color_array: true,
        }
    }
}

fn default_enable() -> Vec<Capability> {
    vec![Capability::DepthTest]
}

fn default_depth_func() -> CompareFunc {
    CompareFunc::Less
}

fn default_cull() -> Face {
    Face::Back
}

fn default_front_face() -> Winding {
    Winding::Ccw
}

fn default_shade_model() -> ShadeModel {
    ShadeModel::Smooth
}

fn default_color() -> [f32; 4] {
    [1.0; 4]
}

fn default_true() -> bool {
    true
}

/// `glEnable` capabilities a scene may set.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Capability {
    /// `GL_DEPTH_TEST`.
    DepthTest,
    /// `GL_CULL_FACE`.
    CullFace,
    /// `GL_LIGHTING`.
    Lighting,
    /// `GL_NORMALIZE`.
    Normalize,
    /// `GL_RESCALE_NORMAL`.
    RescaleNormal,
    /// `GL_COLOR_MATERIAL`.
    ColorMaterial,
    /// `GL_BLEND`.
    Blend,
    /// `GL_DITHER`.
    Dither,
    /// `GL_COLOR_SUM`.
    ColorSum,
    /// `GL_FOG`.
    Fog,
    /// `GL_VERTEX_PROGRAM_TWO_SIDE`.
    VertexProgramTwoSide,
}

/// Depth comparison functions.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum CompareFunc {
    /// `GL_NEVER`.
    Never,
    /// `GL_LESS`.
    Less,
    /// `GL_EQUAL`.
    Equal,
    /// `GL_LEQUAL`.
    Lequal,
    /// `GL_GREATER`.
    Greater,
    /// `GL_NOTEQUAL`.
    Notequal,
    /// `GL_GEQUAL`.
    Gequal,
    /// `GL_ALWAYS`.
    Always,
}

/// Front-face winding.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Winding {
    /// `GL_CCW`.
    Ccw,
    /// `GL_CW`.
    Cw,
}

/// `glShadeModel`.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum ShadeModel {
    /// `GL_SMOOTH`.
    Smooth,
    /// `GL_FLAT`.
    Flat,
}
