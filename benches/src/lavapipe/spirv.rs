//! The Vulkan ports of the tutorial shaders: GLSL 450 sources assembled from a shared prelude
//! and the hand-ported bodies in `shaders/`, compiled to SPIR-V by running `glslangValidator`.
//!
//! The prelude declares the GL state as one std140 uniform block `gl` whose members mirror the
//! GLSL 1.10 built-ins (`gl.ModelViewMatrix` for `gl_ModelViewMatrix`, `gl.LightSource0` for
//! `gl_LightSource[0]`, `gl.FrontMaterial`, `gl.LightModel`), followed by the scenes' user uniforms
//! `lightDir` and `time`; [`pack_state`] fills it with the same values Mesa's GL exposes
//! ([`crate::scene::BuiltinState`]). Vertex inputs are `Vertex`, `Normal`, `MultiTexCoord0`,
//! `Color` at locations 0-3; `FrontColor` and `TexCoord0` are varyings 0 and 1, the shaders' own
//! varyings follow from 2. Two rules of the GL pipeline are written out because Vulkan does not
//! have them:
//! - `clamp_vertex_color`: a compatibility context clamps `gl_FrontColor` to `[0,1]` before
//!   interpolation (`GL_CLAMP_VERTEX_COLOR` is `TRUE` by default); the ports that write it call it.
//! - GL's clip-space depth `[-w, w]` becomes Vulkan's `[0, w]` with `z = (z + w) / 2` after the
//!   port's `tutorial_main`, so that the depth buffer holds the same values as GL's.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::{AtomicU64, Ordering};

use super::VkError;
use crate::scene::{BuiltinState, Uniforms};

/// The directory of the ported shader bodies (one per GL shader file, same file name).
pub fn ports_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src/lavapipe/shaders")
}

pub(super) const PRELUDE: &str = "#version 450
struct LightSourceParameters {
	vec4 ambient;
	vec4 diffuse;
	vec4 specular;
	vec4 position;
	vec4 halfVector;
	vec3 spotDirection;
	float spotExponent;
	float spotCutoff;
	float spotCosCutoff;
	float constantAttenuation;
	float linearAttenuation;
	float quadraticAttenuation;
};
struct MaterialParameters {
	vec4 emission;
	vec4 ambient;
	vec4 diffuse;
	vec4 specular;
	float shininess;
};
struct LightModelParameters {
	vec4 ambient;
};
layout(std140, set = 0, binding = 0) uniform GlState {
	mat4 ModelViewMatrix;
	mat4 ProjectionMatrix;
	mat4 ModelViewProjectionMatrix;
	mat3 NormalMatrix;
	LightSourceParameters LightSource0;
	MaterialParameters FrontMaterial;
	LightModelParameters LightModel;
	vec3 lightDir;
	float time;
} gl;
layout(set = 0, binding = 1) uniform sampler2D tex;
layout(set = 0, binding = 2) uniform sampler2D l3d;
";

const VERTEX_PRELUDE: &str = "layout(location = 0) in vec4 Vertex;
layout(location = 1) in vec3 Normal;
layout(location = 2) in vec4 MultiTexCoord0;
layout(location = 3) in vec4 Color;
vec4 ftransform_gl() { return gl.ModelViewProjectionMatrix * Vertex; }
vec4 clamp_vertex_color(vec4 c) { return clamp(c, 0.0, 1.0); }
";

const VERTEX_EPILOGUE: &str = "
void main()
{
	tutorial_main();
	gl_Position.z = (gl_Position.z + gl_Position.w) * 0.5;
}
";

pub(super) const FRAGMENT_PRELUDE: &str = "layout(location = 0) out vec4 FragColor;\n";

/// Size of the `GlState` block in bytes (std140).
pub(super) const STATE_SIZE: usize = 480;

/// Shader stage of a port.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Stage {
    Vertex,
    Fragment,
}

impl Stage {
    fn glslang_name(self) -> &'static str {
        match self {
            Stage::Vertex => "vert",
            Stage::Fragment => "frag",
        }
    }
}

/// The complete GLSL 450 source of the port of `gl_shader` (looked up by file name in `ports`).
pub(super) fn port_source(
    ports: &Path,
    gl_shader: &Path,
    stage: Stage,
) -> Result<(PathBuf, String), VkError> {
    let name = gl_shader.file_name().ok_or_else(|| VkError::NoPort {
        path: gl_shader.to_owned(),
    })?;
    let path = ports.join(name);
    let body =
        std::fs::read_to_string(&path).map_err(|_| VkError::NoPort { path: path.clone() })?;
    let source = match stage {
        Stage::Vertex => format!("{PRELUDE}{VERTEX_PRELUDE}\n{body}{VERTEX_EPILOGUE}"),
        Stage::Fragment => format!("{PRELUDE}{FRAGMENT_PRELUDE}\n{body}"),
    };
    Ok((path, source))
}

/// Distinguishes the temporary files of concurrent compilations in this process.
static COMPILATION: AtomicU64 = AtomicU64::new(0);

/// Compiles GLSL 450 to SPIR-V (Vulkan 1.1 environment) with `glslangValidator`; `origin` names
/// the source in errors.
pub(super) fn compile(source: &str, stage: Stage, origin: &Path) -> Result<Vec<u32>, VkError> {
    let n = COMPILATION.fetch_add(1, Ordering::Relaxed);
    let dir = std::env::temp_dir();
    let base = format!("tessera-lvp-{}-{n}", std::process::id());
    let src_path = dir.join(format!("{base}.{}", stage.glslang_name()));
    let spv_path = dir.join(format!("{base}.spv"));
    let io = |path: &Path| {
        let path = path.to_owned();
        move |err| VkError::Io { path, err }
    };
    std::fs::write(&src_path, source).map_err(io(&src_path))?;
    let output = Command::new("glslangValidator")
        .args(["-V", "--target-env", "vulkan1.1", "-o"])
        .arg(&spv_path)
        .arg(&src_path)
        .output();
    // The source file has served its purpose whatever the outcome.
    let _ = std::fs::remove_file(&src_path);
    let output = output.map_err(|err| VkError::ToolMissing {
        tool: "glslangValidator",
        package: "glslang-tools",
        reason: err.to_string(),
    })?;
    if !output.status.success() {
        let _ = std::fs::remove_file(&spv_path);
        let log = String::from_utf8_lossy(&output.stdout).replace(&*src_path.to_string_lossy(), "");
        return Err(VkError::Compile {
            path: origin.to_owned(),
            log: format!("{}{}", log.trim(), String::from_utf8_lossy(&output.stderr)),
        });
    }
    let bytes = std::fs::read(&spv_path).map_err(io(&spv_path))?;
    let _ = std::fs::remove_file(&spv_path);
    ash::util::read_spv(&mut std::io::Cursor::new(bytes)).map_err(|err| VkError::Io {
        path: spv_path,
        err,
    })
}

/// The `GlState` block (std140 layout of the prelude) for `state`, the user uniforms and `time`.
pub(super) fn pack_state(state: &BuiltinState, uniforms: &Uniforms, time: f32) -> [u8; STATE_SIZE] {
    let mut out = [0u8; STATE_SIZE];
    let mut put = |offset: usize, values: &[f32]| {
        for (k, v) in values.iter().enumerate() {
            out[offset + 4 * k..offset + 4 * k + 4].copy_from_slice(&v.to_ne_bytes());
        }
    };
    put(0, &state.modelview);
    put(64, &state.projection);
    // `mvp` is always computed by `TutorialScene::builtin_state`; a probe without it is not
    // a state to draw with.
    put(128, &state.mvp.unwrap_or([f32::NAN; 16]));
    // mat3 columns sit at a 16-byte stride in std140.
    for c in 0..3 {
        put(192 + 16 * c, &state.normal_matrix[3 * c..3 * c + 3]);
    }
    let light = 240;
    put(light, &state.light_ambient);
    put(light + 16, &state.light_diffuse);
    put(light + 32, &state.light_specular);
    put(light + 48, &state.light_position);
    put(light + 64, &state.light_half_vector);
    put(light + 80, &state.light_spot_direction);
    put(
        light + 92,
        &[
            state.light_spot_exponent,
            state.light_spot_cutoff,
            state.light_spot_cos_cutoff,
        ],
    );
    put(light + 104, &state.light_attenuation);
    let material = 368;
    put(material, &state.material_emission);
    put(material + 16, &state.material_ambient);
    put(material + 32, &state.material_diffuse);
    put(material + 48, &state.material_specular);
    put(material + 64, &[state.material_shininess]);
    put(448, &state.light_model_ambient);
    put(464, &uniforms.light_dir);
    put(476, &[time]);
    out
}

/// Byte offset of `time` in the block, rewritten every frame.
pub(super) const TIME_OFFSET: usize = 476;
