//! Constant folding for GLSL constant expressions (array sizes, `const` initialisers,
//! constant indices), by running the shared operator and built-in code ([`super::ops`],
//! `builtins::lower`) on constants. Each scalar operation is the reference interpreter's
//! (`interp::eval`, binary32), so a `const` variable has the value the shader would have
//! computed at run time.
//!
//! A value that is not constant (a texture lookup, a derivative, noise, `ftransform`) is
//! `None`, which makes the whole expression non-constant.

use super::emit::{Emit, TexRequest};
use super::hir::Cv;
use crate::interp::eval::{self, Scalar};
use crate::ir::{BinOp, UnOp};

/// The constant-folding [`Emit`]: values are `Some(constant)` or `None` (not constant).
#[derive(Default)]
pub(crate) struct Folder;

fn to_scalar(c: Cv) -> Scalar<f32> {
    match c {
        Cv::F(x) => Scalar::Float(x),
        Cv::I(i) => Scalar::Int(i),
        Cv::B(b) => Scalar::Bool(b),
    }
}

fn from_scalar(s: Scalar<f32>) -> Cv {
    match s {
        Scalar::Float(x) => Cv::F(x),
        Scalar::Int(i) => Cv::I(i),
        Scalar::Bool(b) => Cv::B(b),
    }
}

/// Applies a unary IR operation to a constant, with the reference interpreter's binary32
/// semantics (`interp::eval`), so a folded constant equals the value the IR computes.
pub(crate) fn fold_unary(op: UnOp, a: Cv) -> Option<Cv> {
    if matches!(op, UnOp::DFdx | UnOp::DFdy) {
        return None;
    }
    eval::unary::<f32>(op, to_scalar(a)).map(from_scalar)
}

/// Applies a binary IR operation to constants (see [`fold_unary`]).
pub(crate) fn fold_binary(op: BinOp, a: Cv, b: Cv) -> Option<Cv> {
    eval::binary::<f32>(op, to_scalar(a), to_scalar(b)).map(from_scalar)
}

impl Emit for Folder {
    type V = Option<Cv>;
    type Sampler = ();

    fn float(&mut self, x: f32) -> Self::V {
        Some(Cv::F(x))
    }
    fn int(&mut self, x: i32) -> Self::V {
        Some(Cv::I(x))
    }
    fn boolean(&mut self, x: bool) -> Self::V {
        Some(Cv::B(x))
    }
    fn unary(&mut self, op: UnOp, a: Self::V) -> Self::V {
        match op {
            // The derivative of a constant is 0 (Mesa folds `const float d = dFdx(0.0);`).
            UnOp::DFdx | UnOp::DFdy => a.map(|_| Cv::F(0.0)),
            _ => fold_unary(op, a?),
        }
    }
    fn binary(&mut self, op: BinOp, a: Self::V, b: Self::V) -> Self::V {
        fold_binary(op, a?, b?)
    }
    fn select(&mut self, c: Self::V, a: Self::V, b: Self::V) -> Self::V {
        match c? {
            Cv::B(true) => a,
            Cv::B(false) => b,
            _ => None,
        }
    }
    fn texture(&mut self, _: TexRequest<Self::V, ()>) -> [Self::V; 4] {
        [None; 4]
    }
    fn noise(&mut self, _: u8, _: &[Self::V]) -> Self::V {
        None
    }
    fn ftransform_operands(&mut self) -> (Vec<Self::V>, Vec<Self::V>) {
        (vec![None; 16], vec![None; 4])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::builtins::functions::lookup;
    use crate::builtins::lower::call;
    use crate::ir::Stage;
    use crate::types::Type;

    fn builtin(name: &str, args: &[(Type, Vec<f32>)]) -> Vec<f32> {
        let ovs = lookup(name, Stage::Fragment, 120);
        let ov = ovs
            .iter()
            .find(|o| {
                o.params.iter().zip(args).all(|(p, (t, _))| p == t) && o.params.len() == args.len()
            })
            .expect("overload");
        let vals: Vec<Vec<Option<Cv>>> = args
            .iter()
            .map(|(_, v)| v.iter().map(|&x| Some(Cv::F(x))).collect())
            .collect();
        let a: Vec<(&Type, &[Option<Cv>])> = args
            .iter()
            .zip(&vals)
            .map(|((t, _), v)| (t, v.as_slice()))
            .collect();
        call(&mut Folder, ov, &a, None)
            .into_iter()
            .map(|v| match v {
                Some(Cv::F(x)) => x,
                other => panic!("{other:?}"),
            })
            .collect()
    }

    #[test]
    fn builtins_follow_the_specification_formulas() {
        // Values computed by hand from the GLSL 1.20 chapter 8 definitions.
        assert_eq!(
            builtin(
                "mod",
                &[(Type::FLOAT, vec![-1.5]), (Type::FLOAT, vec![1.0])]
            ),
            [0.5]
        );
        assert_eq!(
            builtin(
                "clamp",
                &[
                    (Type::vec(2), vec![-2.0, 2.0]),
                    (Type::FLOAT, vec![0.0]),
                    (Type::FLOAT, vec![1.0])
                ]
            ),
            [0.0, 1.0]
        );
        assert_eq!(
            builtin(
                "step",
                &[(Type::FLOAT, vec![0.5]), (Type::vec(2), vec![0.4, 0.5])]
            ),
            [0.0, 1.0]
        );
        // smoothstep(0, 1, 0.5) = 0.5; with edge0 > edge1 the formula is applied as written.
        let s = |x| {
            builtin(
                "smoothstep",
                &[
                    (Type::FLOAT, vec![1.0]),
                    (Type::FLOAT, vec![0.2]),
                    (Type::FLOAT, vec![x]),
                ],
            )
        };
        assert_eq!(s(0.1), [1.0]);
        assert_eq!(s(1.5), [0.0]);
        assert_eq!(builtin("length", &[(Type::vec(2), vec![3.0, 4.0])]), [5.0]);
        assert_eq!(
            builtin(
                "cross",
                &[
                    (Type::vec(3), vec![1.0, 0.0, 0.0]),
                    (Type::vec(3), vec![0.0, 1.0, 0.0])
                ]
            ),
            [0.0, 0.0, 1.0]
        );
        assert_eq!(
            builtin(
                "reflect",
                &[
                    (Type::vec(2), vec![1.0, -1.0]),
                    (Type::vec(2), vec![0.0, 1.0])
                ]
            ),
            [1.0, 1.0]
        );
        // Total internal reflection gives the zero vector.
        assert_eq!(
            builtin(
                "refract",
                &[
                    (Type::vec(2), vec![0.8, -0.6]),
                    (Type::vec(2), vec![0.0, 1.0]),
                    (Type::FLOAT, vec![2.0])
                ]
            ),
            [0.0, 0.0]
        );
        assert_eq!(
            builtin(
                "faceforward",
                &[
                    (Type::FLOAT, vec![1.0]),
                    (Type::FLOAT, vec![1.0]),
                    (Type::FLOAT, vec![1.0])
                ]
            ),
            [-1.0]
        );
        assert_eq!(
            builtin(
                "mix",
                &[
                    (Type::FLOAT, vec![2.0]),
                    (Type::FLOAT, vec![4.0]),
                    (Type::FLOAT, vec![0.25])
                ]
            ),
            [2.5]
        );
        // transpose(mat2x3) is a mat3x2; column-major in and out.
        assert_eq!(
            builtin(
                "transpose",
                &[(Type::mat(2, 3), vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0])]
            ),
            [1.0, 4.0, 2.0, 5.0, 3.0, 6.0]
        );
        // outerProduct(vec2 c, vec3 r) = c * r^T: 3 columns of 2.
        assert_eq!(
            builtin(
                "outerProduct",
                &[
                    (Type::vec(2), vec![1.0, 2.0]),
                    (Type::vec(3), vec![3.0, 4.0, 5.0])
                ]
            ),
            [3.0, 6.0, 4.0, 8.0, 5.0, 10.0]
        );
    }

    #[test]
    fn non_constant_parts_poison_the_result() {
        let ovs = lookup("noise1", Stage::Fragment, 110);
        let v = [Some(Cv::F(1.0))];
        let r = call(&mut Folder, ovs[0], &[(&Type::FLOAT, &v)], None);
        assert_eq!(r, vec![None]);
        // ...but a constant's derivative is the constant 0.
        let ovs = lookup("fwidth", Stage::Fragment, 110);
        let r = call(&mut Folder, ovs[0], &[(&Type::FLOAT, &v)], None);
        assert_eq!(r, vec![Some(Cv::F(0.0))]);
    }

    #[test]
    fn folding_uses_the_interpreter_semantics() {
        // Division by zero and INT_MIN / -1 give defined values instead of trapping.
        assert!(fold_binary(BinOp::IDiv, Cv::I(1), Cv::I(0)).is_some());
        assert!(fold_binary(BinOp::IDiv, Cv::I(i32::MIN), Cv::I(-1)).is_some());
        assert_eq!(
            fold_binary(BinOp::FMod, Cv::F(-1.5), Cv::F(1.0)),
            Some(Cv::F(0.5))
        );
        // Operand types the operation does not take are not constants.
        assert_eq!(fold_binary(BinOp::FAdd, Cv::I(1), Cv::F(1.0)), None);
    }
}
