//! A runner for piglit's `glslparsertest` files: a `.vert` or `.frag` shader whose leading
//! comment holds a `[config]` block (`expect_result: pass|fail`, `glsl_version: 1.10`,
//! optionally `check_link: true` and `require_extensions: ...`). The test passes when
//! compiling (and, with `check_link`, linking) agrees with `expect_result`.
//!
//! piglit's `glslparsertest.c` links a desktop-GL test shader on its own: the other stage is
//! fixed function. Tessera's linker needs both stages, so the runner supplies a trivial
//! shader for the other stage and marks it as generated ([`LinkOptions::generated_stage`]),
//! which is how the engine links a program with one missing stage, too.
//!
//! The second half handles piglit's `.shader_test` files as far as the front-end is
//! concerned: their shader sections ([`ShaderTest`]) must compile and link, unless the
//! `[test]` section expects `link error`.
//!
//! Used by the `sema_piglit_compiler` and `link_piglit_shader_tests` integration tests and by
//! the CLI.

use crate::link::{link, LinkOptions};
use crate::sema::compile;
use crate::Stage;
use std::path::{Path, PathBuf};

/// The `[config]` block of a glslparsertest file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Config {
    /// `expect_result: pass`.
    pub expect_pass: bool,
    /// `glsl_version`, as 110 or 120.
    pub glsl_version: u32,
    /// `check_link: true`.
    pub check_link: bool,
    /// `require_extensions`, as written.
    pub require_extensions: Vec<String>,
}

/// Reads the `[config]` block out of a test's text.
pub fn parse_config(text: &str) -> Result<Config, String> {
    let mut in_block = false;
    let mut expect = None;
    let mut version = None;
    let mut check_link = false;
    let mut exts = Vec::new();
    for line in text.lines() {
        let l = line
            .trim()
            .trim_start_matches("//")
            .trim_start_matches("/*")
            .trim_start_matches('*')
            .trim();
        if l.starts_with("[config]") {
            in_block = true;
            continue;
        }
        if l.starts_with("[end config]") {
            break;
        }
        if !in_block {
            continue;
        }
        let Some((k, v)) = l.split_once(':') else {
            continue;
        };
        let v = v.trim();
        match k.trim() {
            "expect_result" => {
                expect = Some(match v {
                    "pass" => true,
                    "fail" => false,
                    other => return Err(format!("bad expect_result `{other}'")),
                })
            }
            "glsl_version" => {
                let (maj, min) = v.split_once('.').unwrap_or((v, "0"));
                let maj: u32 = maj
                    .trim()
                    .parse()
                    .map_err(|_| format!("bad glsl_version `{v}'"))?;
                let min: u32 = min
                    .trim()
                    .parse()
                    .map_err(|_| format!("bad glsl_version `{v}'"))?;
                version = Some(maj * 100 + min);
            }
            "check_link" => check_link = v == "true",
            "require_extensions" => exts = v.split_whitespace().map(str::to_string).collect(),
            _ => {}
        }
    }
    Ok(Config {
        expect_pass: expect.ok_or("no expect_result in [config]")?,
        glsl_version: version.ok_or("no glsl_version in [config]")?,
        check_link,
        require_extensions: exts,
    })
}

/// The result of one test.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// The configuration.
    pub config: Config,
    /// Whether compile (+ link) succeeded.
    pub ok: bool,
    /// Compile and link logs.
    pub log: String,
}

impl Outcome {
    /// Whether the result agrees with the expectation.
    pub fn passed(&self) -> bool {
        self.ok == self.config.expect_pass
    }
}

/// A stand-in for fixed-function processing of the stage a test does not provide: what the
/// fixed-function pipeline computes with lighting and texturing disabled.
fn complementary(stage: Stage) -> &'static str {
    match stage {
        Stage::Vertex => {
            "void main() {\n  gl_Position = ftransform();\n  gl_FrontColor = gl_Color;\n  \
             gl_FrontSecondaryColor = gl_SecondaryColor;\n  gl_TexCoord[0] = gl_MultiTexCoord0;\n  \
             gl_TexCoord[1] = gl_MultiTexCoord1;\n  gl_FogFragCoord = gl_FogCoord;\n}\n"
        }
        Stage::Fragment => "void main() { gl_FragColor = gl_Color; }\n",
    }
}

/// Runs one test given its file name (for the stage) and text. `None` for files that are
/// not glslparsertests (no `.vert`/`.frag` suffix).
pub fn run(path: &Path, text: &str) -> Option<Result<Outcome, String>> {
    let stage = match path.extension().and_then(|e| e.to_str()) {
        Some("vert") => Stage::Vertex,
        Some("frag") => Stage::Fragment,
        _ => return None,
    };
    let config = match parse_config(text) {
        Ok(c) => c,
        Err(e) => return Some(Err(e)),
    };
    let shader = compile(stage, &[text]);
    let mut log = shader.info_log.clone();
    let mut ok = shader.ok;
    if ok && config.check_link {
        let other_stage = match stage {
            Stage::Vertex => Stage::Fragment,
            Stage::Fragment => Stage::Vertex,
        };
        let other = compile(other_stage, &[complementary(other_stage)]);
        let options = LinkOptions {
            generated_stage: Some(other_stage),
            ..LinkOptions::default()
        };
        if let Err(l) = link(&[&shader, &other], &options) {
            ok = false;
            log.push_str(&l);
        }
    }
    Some(Ok(Outcome { config, ok, log }))
}

/// Every `.vert` and `.frag` file under `dir`, recursively, sorted.
pub fn collect(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(rd) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in rd.flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if matches!(
                p.extension().and_then(|e| e.to_str()),
                Some("vert" | "frag")
            ) {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

/// The stages of a `.shader_test` file.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct ShaderTest {
    /// `GLSL >= x.yz` from `[require]`, as 110, 120, ... (110 when absent).
    pub glsl_version: u32,
    /// The `[vertex shader]` sections, in order (each is one shader object).
    pub vertex: Vec<String>,
    /// The `[fragment shader]` sections.
    pub fragment: Vec<String>,
    /// `[vertex shader passthrough]`: shader_runner's pass-through vertex shader.
    pub vertex_passthrough: bool,
    /// Other shader stages (geometry, tessellation...), which GLSL 1.10/1.20 do not have.
    pub other_stages: bool,
    /// `link error` in `[test]`: the program must fail to link.
    pub expect_link_error: bool,
}

/// shader_runner's pass-through vertex shader.
pub const PASSTHROUGH_VERTEX_SHADER: &str =
    "#if __VERSION__ >= 130\nin vec4 piglit_vertex;\n#else\n\
attribute vec4 piglit_vertex;\n#endif\nvoid main() { gl_Position = piglit_vertex; }\n";

/// Splits a `.shader_test` file into its shaders and expectations.
pub fn parse_shader_test(text: &str) -> ShaderTest {
    let mut t = ShaderTest {
        glsl_version: 110,
        ..ShaderTest::default()
    };
    let mut section = String::new();
    let mut body: Option<(bool, String)> = None;
    let flush = |t: &mut ShaderTest, body: &mut Option<(bool, String)>| {
        if let Some((vertex, src)) = body.take() {
            if vertex {
                t.vertex.push(src);
            } else {
                t.fragment.push(src);
            }
        }
    };
    for line in text.lines() {
        let trimmed = line.trim();
        if trimmed.starts_with('[') && trimmed.ends_with(']') {
            flush(&mut t, &mut body);
            section = trimmed[1..trimmed.len() - 1].trim().to_string();
            match section.as_str() {
                "vertex shader" => body = Some((true, String::new())),
                "fragment shader" => body = Some((false, String::new())),
                "vertex shader passthrough" => t.vertex_passthrough = true,
                s if s.ends_with("shader") || s.contains("shader ") => t.other_stages = true,
                _ => {}
            }
            continue;
        }
        if let Some((_, src)) = &mut body {
            src.push_str(line);
            src.push('\n');
            continue;
        }
        match section.as_str() {
            "require" => {
                if let Some(v) = trimmed
                    .strip_prefix("GLSL >=")
                    .or_else(|| trimmed.strip_prefix("GLSL ES >="))
                {
                    let v = v.trim();
                    let (maj, min) = v.split_once('.').unwrap_or((v, "0"));
                    if let (Ok(a), Ok(b)) = (maj.parse::<u32>(), min.trim().parse::<u32>()) {
                        t.glsl_version = a * 100 + b;
                    }
                }
            }
            "test" if trimmed.split_whitespace().take(2).eq(["link", "error"]) => {
                t.expect_link_error = true;
            }
            _ => {}
        }
    }
    flush(&mut t, &mut body);
    t
}

/// Compiles and links the shaders of a `.shader_test` file the way shader_runner does: a
/// shader without `#version` gets `#version <required>` as a first source string, and a
/// missing stage is fixed function. `Err` holds the compile or link log.
pub fn build_shader_test(t: &ShaderTest) -> Result<crate::Program, String> {
    let version = format!("#version {}\n", t.glsl_version);
    let mut shaders = Vec::new();
    let mut log = String::new();
    let mut sources: Vec<(Stage, &str)> = t
        .vertex
        .iter()
        .map(|s| (Stage::Vertex, s.as_str()))
        .collect();
    if t.vertex_passthrough && t.vertex.is_empty() {
        sources.push((Stage::Vertex, PASSTHROUGH_VERTEX_SHADER));
    }
    sources.extend(t.fragment.iter().map(|s| (Stage::Fragment, s.as_str())));
    for (stage, src) in sources {
        let s = if src.contains("#version ") {
            compile(stage, &[src])
        } else {
            compile(stage, &[&version, src])
        };
        if !s.ok {
            log.push_str(&format!(
                "{stage} shader failed to compile:\n{}",
                s.info_log
            ));
        }
        shaders.push(s);
    }
    if !log.is_empty() {
        return Err(log);
    }
    let mut generated = None;
    for stage in [Stage::Vertex, Stage::Fragment] {
        if !shaders.iter().any(|s| s.stage == stage) {
            shaders.push(compile(stage, &[complementary(stage)]));
            generated = Some(stage);
        }
    }
    let refs: Vec<&crate::Shader> = shaders.iter().collect();
    link(
        &refs,
        &LinkOptions {
            generated_stage: generated,
            ..LinkOptions::default()
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn config_blocks_in_both_comment_styles() {
        let a = "// [config]\n// expect_result: fail\n// glsl_version: 1.20\n// check_link: true\n// [end config]\n";
        assert_eq!(
            parse_config(a),
            Ok(Config {
                expect_pass: false,
                glsl_version: 120,
                check_link: true,
                require_extensions: vec![]
            })
        );
        let b = "/* [config]\n * expect_result: pass\n * glsl_version: 1.10\n * require_extensions: GL_ARB_foo\n * [end config]\n */";
        let c = parse_config(b).expect("config");
        assert!(c.expect_pass && !c.check_link);
        assert_eq!(c.require_extensions, vec!["GL_ARB_foo".to_string()]);
        assert!(parse_config("void main() {}").is_err());
    }

    #[test]
    fn shader_test_sections() {
        let t = parse_shader_test(
            "[require]\nGLSL >= 1.20\n\n[vertex shader]\nvoid f();\n[vertex shader]\nvoid main() {}\n\
             [fragment shader]\nvoid main() {}\n[test]\nlink error\n",
        );
        assert_eq!(t.glsl_version, 120);
        assert_eq!(
            t.vertex,
            vec!["void f();\n".to_string(), "void main() {}\n".to_string()]
        );
        assert_eq!(t.fragment.len(), 1);
        assert!(t.expect_link_error && !t.vertex_passthrough && !t.other_stages);
    }
}
