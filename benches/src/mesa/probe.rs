//! Reading back the built-in uniforms llvmpipe exposes (`gl_ModelViewMatrix`,
//! `gl_LightSource[0]`, ...), the way `scene.json`'s `probe_*` values were measured: a fragment
//! shader writes value `k` to pixel `k` of a one-row `RGBA32F` target.

use std::path::Path;

use super::{apply_scene_state, build_program, gl, MesaError, MesaGl};
use crate::scene::{BuiltinState, TutorialScene};

const PROBE_VERTEX: &str = "void main() { gl_Position = gl_Vertex; }\n";

/// The values written, one `vec4` per pixel, in pixel order.
const PROBE_VALUES: [&str; 28] = [
    "gl_ModelViewMatrix[0]",
    "gl_ModelViewMatrix[1]",
    "gl_ModelViewMatrix[2]",
    "gl_ModelViewMatrix[3]",
    "gl_ProjectionMatrix[0]",
    "gl_ProjectionMatrix[1]",
    "gl_ProjectionMatrix[2]",
    "gl_ProjectionMatrix[3]",
    "gl_ModelViewProjectionMatrix[0]",
    "gl_ModelViewProjectionMatrix[1]",
    "gl_ModelViewProjectionMatrix[2]",
    "gl_ModelViewProjectionMatrix[3]",
    "vec4(gl_NormalMatrix[0], 0.0)",
    "vec4(gl_NormalMatrix[1], 0.0)",
    "vec4(gl_NormalMatrix[2], 0.0)",
    "gl_LightSource[0].position",
    "gl_LightSource[0].halfVector",
    "vec4(gl_LightSource[0].spotDirection, 0.0)",
    "vec4(gl_LightSource[0].spotExponent, gl_LightSource[0].spotCutoff, \
     gl_LightSource[0].spotCosCutoff, gl_FrontMaterial.shininess)",
    "vec4(gl_LightSource[0].constantAttenuation, gl_LightSource[0].linearAttenuation, \
     gl_LightSource[0].quadraticAttenuation, 0.0)",
    "gl_LightSource[0].ambient",
    "gl_LightSource[0].diffuse",
    "gl_LightSource[0].specular",
    "gl_FrontMaterial.emission",
    "gl_FrontMaterial.ambient",
    "gl_FrontMaterial.diffuse",
    "gl_FrontMaterial.specular",
    "gl_LightModel.ambient",
];

fn probe_fragment_shader() -> String {
    let mut src =
        String::from("void main()\n{\n\tint k = int(gl_FragCoord.x);\n\tvec4 v = vec4(0.0);\n");
    for (k, value) in PROBE_VALUES.iter().enumerate() {
        let keyword = if k == 0 { "if" } else { "else if" };
        src.push_str(&format!("\t{keyword} (k == {k}) v = {value};\n"));
    }
    src.push_str("\tgl_FragColor = v;\n}\n");
    src
}

impl MesaGl {
    /// The built-in uniform values llvmpipe gives the shaders of `scene` drawn at
    /// `width x height` (the size matters only through the projection's aspect ratio).
    pub fn builtin_state(
        &self,
        scene: &TutorialScene,
        width: u32,
        height: u32,
    ) -> Result<BuiltinState, MesaError> {
        let size = self.check_size(width, height)?;
        let gl = self.gl()?;
        self.bound.set(None);
        let program = build_program(
            gl,
            (PROBE_VERTEX, Path::new("<probe vertex shader>")),
            (
                &probe_fragment_shader(),
                Path::new("<probe fragment shader>"),
            ),
        )?;
        let mut names = (0, 0);
        let result = (|| {
            names.0 = gl.gen_framebuffer()?;
            gl.bind_framebuffer(names.0)?;
            let n = PROBE_VALUES.len() as i32;
            names.1 = gl.attach_renderbuffer(gl::COLOR_ATTACHMENT0, gl::RGBA32F, (n, 1))?;
            let status = gl.framebuffer_status()?;
            if status != gl::FRAMEBUFFER_COMPLETE {
                return Err(MesaError::FramebufferIncomplete { status });
            }
            apply_scene_state(gl, scene, size)?;
            gl.disable(gl::DEPTH_TEST)?;
            gl.disable(gl::CULL_FACE)?;
            gl.viewport(n, 1)?;
            gl.use_program(program)?;
            gl.rectf(-1.0, -1.0, 1.0, 1.0)?;
            let mut texels = vec![0f32; PROBE_VALUES.len() * 4];
            gl.pixel_store(gl::PACK_ALIGNMENT, 1)?;
            gl.read_pixels((n, 1), (gl::RGBA, gl::FLOAT, 16), &mut texels)?;
            Ok(decode(&texels))
        })();
        // Cleanup errors would only mask the probe's own result.
        let _ = gl.bind_framebuffer(0);
        if names.0 != 0 {
            let _ = gl.delete_framebuffer(names.0);
        }
        if names.1 != 0 {
            let _ = gl.delete_renderbuffer(names.1);
        }
        let _ = gl.delete_program(program);
        result
    }
}

/// Unpacks the probe row (`PROBE_VALUES` order) into a [`BuiltinState`].
fn decode(texels: &[f32]) -> BuiltinState {
    let v4 = |k: usize| -> [f32; 4] { [0, 1, 2, 3].map(|c| texels[k * 4 + c]) };
    let mat4 = |k: usize| -> [f32; 16] { std::array::from_fn(|i| texels[k * 4 + i]) };
    let normal: [f32; 9] = std::array::from_fn(|i| v4(12 + i / 3)[i % 3]);
    let spot = v4(18);
    let att = v4(19);
    let dir = v4(17);
    BuiltinState {
        modelview: mat4(0),
        projection: mat4(4),
        mvp: Some(mat4(8)),
        normal_matrix: normal,
        light_position: v4(15),
        light_half_vector: v4(16),
        light_spot_direction: [dir[0], dir[1], dir[2]],
        light_spot_exponent: spot[0],
        light_spot_cutoff: spot[1],
        light_spot_cos_cutoff: spot[2],
        light_attenuation: [att[0], att[1], att[2]],
        light_ambient: v4(20),
        light_diffuse: v4(21),
        light_specular: v4(22),
        material_emission: v4(23),
        material_ambient: v4(24),
        material_diffuse: v4(25),
        material_specular: v4(26),
        material_shininess: spot[3],
        light_model_ambient: v4(27),
    }
}
