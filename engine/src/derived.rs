//! Derived state: the value of every built-in uniform field (`glsl::uniform_state`'s table) computed
//! from GL state, with Mesa's arithmetic where it matters for bit-exact agreement:
//!
//! - `gl_NormalMatrix` is the transpose of the upper 3x3 of the *4x4* inverse modelview
//!   (Mesa reads it from the inverse matrix, so for non-affine modelviews it differs from
//!   the inverse of the 3x3, which the GLSL specification names; for affine ones they agree).
//! - Inverses come from [`crate::math::Matrix`]: identity for singular matrices.
//! - `gl_NormalScale` is `1 / |row 2 of the inverse|` unless the modelview is a pure
//!   rotation and translation (then 1), as Mesa's `_ModelViewInvScaleEyespace`.
//! - `gl_LightSource[i].halfVector` and `.spotCosCutoff` were computed at `glLight`.
//! - Light products: RGB products with the material's alpha (Mesa); `sceneColor` is
//!   `emission + ambient * light model ambient` with the diffuse alpha.
//! - `gl_Fog.scale` is [`crate::fixed_state::fog::Fog::scale`].

use tessera_glsl::uniform_state::{describe, StateField, StateVar};

use crate::fixed_state::fog::Fog;
use crate::fixed_state::lighting::{Lighting, Material};
use crate::fixed_state::raster::RasterState;
use crate::fixed_state::{Generations, Group, GroupMask};
use crate::math::transpose;
use crate::matrix::Transform;
use crate::texture::env::FixedUnit;

/// The [`StateView`] of context `$c`, borrowed field by field, so that the caller may hold
/// a borrow of another field (the executable it packs).
macro_rules! state_view {
    ($c:expr) => {
        $crate::derived::StateView {
            transform: &mut $c.transform,
            lighting: &$c.lighting,
            fog: &$c.fog,
            raster: &$c.raster,
            units: &$c.textures.fixed,
            gens: &$c.gens,
        }
    };
}
pub(crate) use state_view;

/// The state the derived values are computed from (borrowed apart from the program
/// objects, so the packer can write into a program's block while reading it).
pub(crate) struct StateView<'a> {
    pub transform: &'a mut Transform,
    pub lighting: &'a Lighting,
    pub fog: &'a Fog,
    pub raster: &'a RasterState,
    pub units: &'a [FixedUnit],
    pub gens: &'a Generations,
}

/// The state groups a variable's value depends on.
pub(crate) fn dependencies(var: StateVar) -> GroupMask {
    use StateVar::*;
    let mv = Group::ModelView.bit();
    let proj = Group::Projection.bit();
    match var {
        ModelViewMatrix
        | ModelViewMatrixInverse
        | ModelViewMatrixTranspose
        | ModelViewMatrixInverseTranspose
        | NormalMatrix
        | NormalScale => mv,
        ProjectionMatrix
        | ProjectionMatrixInverse
        | ProjectionMatrixTranspose
        | ProjectionMatrixInverseTranspose => proj,
        ModelViewProjectionMatrix
        | ModelViewProjectionMatrixInverse
        | ModelViewProjectionMatrixTranspose
        | ModelViewProjectionMatrixInverseTranspose => mv | proj,
        TextureMatrix
        | TextureMatrixInverse
        | TextureMatrixTranspose
        | TextureMatrixInverseTranspose => Group::TextureMatrix.bit(),
        DepthRange => Group::DepthRange.bit(),
        ClipPlane => Group::ClipPlanes.bit(),
        Point => Group::Point.bit(),
        FrontMaterial | BackMaterial => Group::Material.bit(),
        LightSource => Group::Lights.bit(),
        LightModel => Group::LightModel.bit(),
        FrontLightModelProduct | BackLightModelProduct => Group::LightModel.bit() | Group::Material,
        FrontLightProduct | BackLightProduct => Group::Lights.bit() | Group::Material,
        TextureEnvColor => Group::TexEnv.bit(),
        EyePlaneS | EyePlaneT | EyePlaneR | EyePlaneQ | ObjectPlaneS | ObjectPlaneT
        | ObjectPlaneR | ObjectPlaneQ => Group::TexGen.bit(),
        Fog => Group::Fog.bit(),
    }
}

/// How a matrix variable derives from its stack's matrix.
#[derive(Clone, Copy)]
enum MatrixForm {
    Plain,
    Inverse,
    Transpose,
    InverseTranspose,
}

fn write_matrix(m: &mut crate::math::Matrix, form: MatrixForm, out: &mut [f32]) {
    let v = match form {
        MatrixForm::Plain => *m.cols(),
        MatrixForm::Inverse => *m.inverse(),
        MatrixForm::Transpose => transpose(m.cols()),
        MatrixForm::InverseTranspose => transpose(m.inverse()),
    };
    copy(out, &v);
}

fn copy(out: &mut [f32], v: &[f32]) {
    let n = out.len().min(v.len());
    out[..n].copy_from_slice(&v[..n]);
}

fn material_field(m: &Material, name: &str, out: &mut [f32]) -> bool {
    match name {
        "emission" => copy(out, &m.emission),
        "ambient" => copy(out, &m.ambient),
        "diffuse" => copy(out, &m.diffuse),
        "specular" => copy(out, &m.specular),
        "shininess" => copy(out, &[m.shininess]),
        _ => return false,
    }
    true
}

/// Writes element `element` of `field.var`, field `field.field`, into `out` (its
/// components). Returns false, leaving zeros, for a field this function does not know or an
/// element out of range; a test walks the whole table to prove there is none of the former.
pub(crate) fn write_field(
    v: &mut StateView,
    field: StateField,
    element: u32,
    out: &mut [f32],
) -> bool {
    use StateVar::*;
    out.fill(0.0);
    let d = describe(field.var);
    let name = match d.ty {
        Some(_) => "",
        None => match d.fields.get(field.field as usize) {
            Some(f) => f.0,
            None => return false,
        },
    };
    let e = element as usize;
    let form = |var: StateVar| match var {
        ModelViewMatrix | ProjectionMatrix | ModelViewProjectionMatrix | TextureMatrix => {
            MatrixForm::Plain
        }
        ModelViewMatrixInverse
        | ProjectionMatrixInverse
        | ModelViewProjectionMatrixInverse
        | TextureMatrixInverse => MatrixForm::Inverse,
        ModelViewMatrixTranspose
        | ProjectionMatrixTranspose
        | ModelViewProjectionMatrixTranspose
        | TextureMatrixTranspose => MatrixForm::Transpose,
        _ => MatrixForm::InverseTranspose,
    };
    let l = v.lighting;
    match field.var {
        ModelViewMatrix
        | ModelViewMatrixInverse
        | ModelViewMatrixTranspose
        | ModelViewMatrixInverseTranspose => {
            write_matrix(v.transform.modelview.top_mut(), form(field.var), out)
        }
        ProjectionMatrix
        | ProjectionMatrixInverse
        | ProjectionMatrixTranspose
        | ProjectionMatrixInverseTranspose => {
            write_matrix(v.transform.projection.top_mut(), form(field.var), out)
        }
        ModelViewProjectionMatrix
        | ModelViewProjectionMatrixInverse
        | ModelViewProjectionMatrixTranspose
        | ModelViewProjectionMatrixInverseTranspose => {
            let changed = v
                .gens
                .of(Group::ModelView)
                .max(v.gens.of(Group::Projection));
            let mvp = v.transform.mvp(changed, v.gens.now());
            write_matrix(mvp, form(field.var), out)
        }
        TextureMatrix
        | TextureMatrixInverse
        | TextureMatrixTranspose
        | TextureMatrixInverseTranspose => match v.transform.texture.get_mut(e) {
            Some(s) => write_matrix(s.top_mut(), form(field.var), out),
            None => return false,
        },
        NormalMatrix => {
            let inv = v.transform.modelview.top_mut().inverse();
            // Column c of (M^-1)^T is row c of M^-1.
            let mut n = [0.0f32; 9];
            for c in 0..3 {
                for r in 0..3 {
                    n[c * 3 + r] = inv[r * 4 + c];
                }
            }
            copy(out, &n);
        }
        NormalScale => {
            let mv = v.transform.modelview.top_mut();
            let s = if mv.is_length_preserving() {
                1.0
            } else {
                let inv = mv.inverse();
                let f = inv[2] * inv[2] + inv[6] * inv[6] + inv[10] * inv[10];
                let f = if f < 1e-12 { 1.0 } else { f };
                1.0 / f.sqrt()
            };
            copy(out, &[s]);
        }
        DepthRange => {
            let [n, f] = v.raster.depth_range;
            let val = match name {
                "near" => n,
                "far" => f,
                "diff" => f - n,
                _ => return false,
            };
            copy(out, &[val as f32]);
        }
        ClipPlane => match v.transform.clip_planes.get(e) {
            Some(p) => copy(out, p),
            None => return false,
        },
        Point => {
            let p = &v.raster.point;
            let val = match name {
                "size" => p.size,
                "sizeMin" => p.size_min,
                "sizeMax" => p.size_max,
                "fadeThresholdSize" => p.fade_threshold,
                "distanceConstantAttenuation" => p.attenuation[0],
                "distanceLinearAttenuation" => p.attenuation[1],
                "distanceQuadraticAttenuation" => p.attenuation[2],
                _ => return false,
            };
            copy(out, &[val]);
        }
        FrontMaterial => return material_field(&l.material[0], name, out),
        BackMaterial => return material_field(&l.material[1], name, out),
        LightSource => {
            let Some(s) = l.lights.get(e) else {
                return false;
            };
            match name {
                "ambient" => copy(out, &s.ambient),
                "diffuse" => copy(out, &s.diffuse),
                "specular" => copy(out, &s.specular),
                "position" => copy(out, &s.position),
                "halfVector" => copy(out, &s.half_vector),
                "spotDirection" => copy(out, &s.spot_direction),
                "spotExponent" => copy(out, &[s.spot_exponent]),
                "spotCutoff" => copy(out, &[s.spot_cutoff]),
                "spotCosCutoff" => copy(out, &[s.spot_cos_cutoff]),
                "constantAttenuation" => copy(out, &[s.attenuation[0]]),
                "linearAttenuation" => copy(out, &[s.attenuation[1]]),
                "quadraticAttenuation" => copy(out, &[s.attenuation[2]]),
                _ => return false,
            }
        }
        LightModel => match name {
            "ambient" => copy(out, &l.model_ambient),
            _ => return false,
        },
        FrontLightModelProduct | BackLightModelProduct => {
            let m = &l.material[(field.var == BackLightModelProduct) as usize];
            match name {
                "sceneColor" => {
                    let a = &l.model_ambient;
                    let c = [
                        a[0] * m.ambient[0] + m.emission[0],
                        a[1] * m.ambient[1] + m.emission[1],
                        a[2] * m.ambient[2] + m.emission[2],
                        m.diffuse[3],
                    ];
                    copy(out, &c);
                }
                _ => return false,
            }
        }
        FrontLightProduct | BackLightProduct => {
            let m = &l.material[(field.var == BackLightProduct) as usize];
            let Some(s) = l.lights.get(e) else {
                return false;
            };
            let (light, mat) = match name {
                "ambient" => (&s.ambient, &m.ambient),
                "diffuse" => (&s.diffuse, &m.diffuse),
                "specular" => (&s.specular, &m.specular),
                _ => return false,
            };
            copy(
                out,
                &[
                    light[0] * mat[0],
                    light[1] * mat[1],
                    light[2] * mat[2],
                    mat[3],
                ],
            );
        }
        TextureEnvColor => match v.units.get(e) {
            Some(u) => copy(out, &u.env_color),
            None => return false,
        },
        EyePlaneS | EyePlaneT | EyePlaneR | EyePlaneQ | ObjectPlaneS | ObjectPlaneT
        | ObjectPlaneR | ObjectPlaneQ => {
            let Some(u) = v.units.get(e) else {
                return false;
            };
            let (coord, eye) = match field.var {
                EyePlaneS => (0, true),
                EyePlaneT => (1, true),
                EyePlaneR => (2, true),
                EyePlaneQ => (3, true),
                ObjectPlaneS => (0, false),
                ObjectPlaneT => (1, false),
                ObjectPlaneR => (2, false),
                _ => (3, false),
            };
            let g = &u.texgen[coord];
            copy(out, if eye { &g.eye_plane } else { &g.object_plane });
        }
        Fog => {
            let f = v.fog;
            match name {
                "color" => copy(out, &f.color),
                "density" => copy(out, &[f.density]),
                "start" => copy(out, &[f.start]),
                "end" => copy(out, &[f.end]),
                "scale" => copy(out, &[f.scale()]),
                _ => return false,
            }
        }
    }
    true
}

impl crate::context::Context {
    /// The current value of one built-in uniform field (`field.element` for arrays), exactly
    /// as the packer would write it into a program's block: `gl_NormalMatrix` as 9 floats
    /// (column-major), `gl_LightSource[0].halfVector` as 4, ...
    pub fn builtin_state(&mut self, field: StateField) -> Vec<f32> {
        let mut out = vec![0.0; field.ty().components() as usize];
        write_field(&mut state_view!(self), field, field.element, &mut out);
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::context::Context;
    use tessera_glsl::uniform_state::STATE_VARS;

    #[test]
    fn every_field_of_the_table_has_a_value() {
        let mut ctx = Context::new();
        for d in STATE_VARS {
            let fields = d.fields.len().max(1) as u32;
            let elements = d.array_len.unwrap_or(1);
            for field in 0..fields {
                for element in [0, elements - 1] {
                    let f = StateField {
                        var: d.var,
                        element,
                        field,
                    };
                    let mut out = vec![0.0; f.ty().components() as usize];
                    let mut view = state_view!(ctx);
                    assert!(write_field(&mut view, f, element, &mut out), "{}", f.name());
                }
            }
        }
    }

    #[test]
    fn defaults_of_the_initial_state() {
        // GL 2.1 table 6.x initial values, as a shader sees them.
        let mut ctx = Context::new();
        let by = |var, element, field| StateField {
            var,
            element,
            field,
        };
        let ls = |f| by(StateVar::LightSource, 0, f);
        assert_eq!(
            ctx.builtin_state(ls(1)),
            vec![1.0; 4],
            "light 0 diffuse is white"
        );
        let l1 = by(StateVar::LightSource, 1, 1);
        assert_eq!(
            ctx.builtin_state(l1),
            vec![0.0, 0.0, 0.0, 1.0],
            "other lights are black"
        );
        assert_eq!(
            ctx.builtin_state(ls(3)),
            vec![0.0, 0.0, 1.0, 0.0],
            "position (0,0,1,0)"
        );
        assert_eq!(
            ctx.builtin_state(ls(4)),
            vec![0.0, 0.0, 1.0, 1.0],
            "half vector"
        );
        assert_eq!(ctx.builtin_state(ls(7)), vec![180.0], "cutoff");
        assert_eq!(ctx.builtin_state(ls(8)), vec![0.0], "cos(180) clamped to 0");
        let m = |f| by(StateVar::FrontMaterial, 0, f);
        assert_eq!(ctx.builtin_state(m(1)), vec![0.2, 0.2, 0.2, 1.0]);
        assert_eq!(ctx.builtin_state(m(2)), vec![0.8, 0.8, 0.8, 1.0]);
        let scene = by(StateVar::FrontLightModelProduct, 0, 0);
        let expect = 0.2f32 * 0.2f32;
        assert_eq!(ctx.builtin_state(scene), vec![expect, expect, expect, 1.0]);
        let mut dr = |f| ctx.builtin_state(by(StateVar::DepthRange, 0, f));
        assert_eq!([dr(0), dr(1), dr(2)], [vec![0.0], vec![1.0], vec![1.0]]);
        let fog_scale = ctx.builtin_state(by(StateVar::Fog, 0, 4));
        assert_eq!(
            fog_scale,
            vec![1.0],
            "1 / (end - start) with start 0, end 1"
        );
        let eye_s = ctx.builtin_state(by(StateVar::EyePlaneS, 3, 0));
        assert_eq!(eye_s, vec![1.0, 0.0, 0.0, 0.0]);
        let nm = ctx.builtin_state(by(StateVar::NormalMatrix, 0, 0));
        assert_eq!(nm, vec![1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]);
        assert_eq!(
            ctx.builtin_state(by(StateVar::NormalScale, 0, 0)),
            vec![1.0]
        );
    }
}
