//! Constant folding for GLSL constant expressions (array sizes, `const` initialisers,
//! constant indices), by running the shared operator and built-in code ([`super::ops`],
//! `builtins::lower`) on constants. Each scalar operation here computes exactly what the IR
//! operation of the same name computes (`docs/ir.md`), in binary32, so a `const` variable has
//! the value the shader would have computed at run time.
//!
//! A value that is not constant (a texture lookup, a derivative, noise, `ftransform`) is
//! `None`, which makes the whole expression non-constant.

use super::emit::{Emit, TexRequest};
use super::hir::Cv;
use crate::ir::{BinOp, UnOp};

/// The constant-folding [`Emit`]: values are `Some(constant)` or `None` (not constant).
#[derive(Default)]
pub(crate) struct Folder;

/// Applies a unary IR operation to a constant.
pub(crate) fn fold_unary(op: UnOp, a: Cv) -> Option<Cv> {
    use Cv::*;
    use UnOp::*;
    Some(match (op, a) {
        (FNeg, F(x)) => F(-x),
        (INeg, I(x)) => I(x.wrapping_neg()),
        (Not, B(x)) => B(!x),
        (FAbs, F(x)) => F(x.abs()),
        (IAbs, I(x)) => I(x.wrapping_abs()),
        (FSign, F(x)) => F(if x > 0.0 {
            1.0
        } else if x < 0.0 {
            -1.0
        } else {
            x
        }),
        (ISign, I(x)) => I(x.signum()),
        (Floor, F(x)) => F(x.floor()),
        (Ceil, F(x)) => F(x.ceil()),
        (Trunc, F(x)) => F(x.trunc()),
        (Fract, F(x)) => F(x - x.floor()),
        (Sqrt, F(x)) => F(x.sqrt()),
        (InverseSqrt, F(x)) => F(1.0 / x.sqrt()),
        (Exp, F(x)) => F(x.exp()),
        (Log, F(x)) => F(x.ln()),
        (Exp2, F(x)) => F(x.exp2()),
        (Log2, F(x)) => F(x.log2()),
        (Sin, F(x)) => F(x.sin()),
        (Cos, F(x)) => F(x.cos()),
        (Tan, F(x)) => F(x.tan()),
        (Asin, F(x)) => F(x.asin()),
        (Acos, F(x)) => F(x.acos()),
        (Atan, F(x)) => F(x.atan()),
        (IToF, I(x)) => F(x as f32),
        // `as` saturates and maps NaN to 0: a defined choice for what the IR leaves open.
        (FToI, F(x)) => I(x as i32),
        (BToF, B(x)) => F(if x { 1.0 } else { 0.0 }),
        (BToI, B(x)) => I(x as i32),
        (FToB, F(x)) => B(x != 0.0),
        (IToB, I(x)) => B(x != 0),
        _ => return None,
    })
}

/// Applies a binary IR operation to constants.
pub(crate) fn fold_binary(op: BinOp, a: Cv, b: Cv) -> Option<Cv> {
    use BinOp::*;
    use Cv::*;
    Some(match (op, a, b) {
        (FAdd, F(x), F(y)) => F(x + y),
        (FSub, F(x), F(y)) => F(x - y),
        (FMul, F(x), F(y)) => F(x * y),
        (FDiv, F(x), F(y)) => F(x / y),
        (FMod, F(x), F(y)) => F(x - y * (x / y).floor()),
        (FMin, F(x), F(y)) => F(x.min(y)),
        (FMax, F(x), F(y)) => F(x.max(y)),
        (Pow, F(x), F(y)) => F(x.powf(y)),
        (Atan2, F(y), F(x)) => F(y.atan2(x)),
        (IAdd, I(x), I(y)) => I(x.wrapping_add(y)),
        (ISub, I(x), I(y)) => I(x.wrapping_sub(y)),
        (IMul, I(x), I(y)) => I(x.wrapping_mul(y)),
        // Division by zero is unspecified in GLSL; 0 is our (trap-free) choice.
        (IDiv, I(x), I(y)) => I(x.checked_div(y).unwrap_or(0)),
        (IRem, I(x), I(y)) => I(x.checked_rem(y).unwrap_or(0)),
        (IMin, I(x), I(y)) => I(x.min(y)),
        (IMax, I(x), I(y)) => I(x.max(y)),
        (FEq, F(x), F(y)) => B(x == y),
        (FNe, F(x), F(y)) => B(x != y),
        (FLt, F(x), F(y)) => B(x < y),
        (FLe, F(x), F(y)) => B(x <= y),
        (FGt, F(x), F(y)) => B(x > y),
        (FGe, F(x), F(y)) => B(x >= y),
        (IEq, I(x), I(y)) => B(x == y),
        (INe, I(x), I(y)) => B(x != y),
        (ILt, I(x), I(y)) => B(x < y),
        (ILe, I(x), I(y)) => B(x <= y),
        (IGt, I(x), I(y)) => B(x > y),
        (IGe, I(x), I(y)) => B(x >= y),
        (BEq, B(x), B(y)) => B(x == y),
        (BNe, B(x), B(y)) => B(x != y),
        (And, B(x), B(y)) => B(x && y),
        (Or, B(x), B(y)) => B(x || y),
        _ => return None,
    })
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
        fold_unary(op, a?)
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
        let ovs = lookup("dFdx", Stage::Fragment, 110);
        let v = [Some(Cv::F(1.0))];
        let r = call(&mut Folder, ovs[0], &[(&Type::FLOAT, &v)], None);
        assert_eq!(r, vec![None]);
    }

    #[test]
    fn integer_edge_cases_do_not_trap() {
        assert_eq!(fold_binary(BinOp::IDiv, Cv::I(1), Cv::I(0)), Some(Cv::I(0)));
        assert_eq!(
            fold_binary(BinOp::IDiv, Cv::I(i32::MIN), Cv::I(-1)),
            Some(Cv::I(0))
        );
        assert_eq!(fold_unary(UnOp::FToI, Cv::F(f32::NAN)), Some(Cv::I(0)));
    }
}
