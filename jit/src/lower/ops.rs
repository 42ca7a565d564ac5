//! Lowering of IR instructions. Each operation is written once over "a half": a scalar
//! (`f32`/`i32`) when all operands are uniform, otherwise each `f32x4` half of a V8 in turn.

use cranelift_codegen::ir::condcodes::{FloatCC, IntCC};
use cranelift_codegen::ir::{
    types, InstBuilder, MemFlagsData, StackSlotData, StackSlotKind, Value,
};
use tessera_glsl::ir::{BinOp, FragInput, Index, Op, ScalarType, Stage, TexLod, UnOp, ValueId};

use super::{le, sty, vty, FnKind, FnLower, Lowered, StageIo, Val};
use crate::error::JitError;
use crate::layout::{self, PerDraw};
use crate::math::{pmax, pmin, Emit};

impl FnLower<'_, '_> {
    /// Lowers the instruction defining `v` at the current position.
    pub fn lower_inst(&mut self, v: ValueId) -> Result<(), JitError> {
        let func = self.func;
        let inst = func
            .insts
            .get(v)
            .ok_or_else(|| self.err_invalid(format!("no instruction v{}", v.0)))?;
        if self.kind != FnKind::Prologue {
            match self.sc.derived.kind(self.fid, v, self.class(v), &inst.op) {
                PerDraw::Kernel => {}
                PerDraw::Skip => return Ok(()),
                PerDraw::Derived(slot) => {
                    let t = self.ty(v)?;
                    let x =
                        self.b
                            .ins()
                            .load(sty(t), self.mem.uniform, self.derived, slot as i32 * 4);
                    self.set_val(v, Lowered::One(Val::S(x)));
                    return Ok(());
                }
            }
        }
        let out = match &inst.op {
            Op::ConstF(x) => Lowered::One(Val::S(self.b.ins().f32const(*x))),
            Op::ConstI(x) => Lowered::One(Val::S(self.b.ins().iconst(types::I32, *x as i64))),
            Op::ConstB(x) => Lowered::One(Val::S(
                self.b.ins().iconst(types::I32, if *x { -1 } else { 0 }),
            )),
            Op::Param(i) => Lowered::One(
                *self
                    .params
                    .get(*i as usize)
                    .ok_or_else(|| self.err_invalid(format!("parameter {i} out of range")))?,
            ),
            Op::Input(s) => Lowered::One(self.input(*s, self.ty(v)?)?),
            Op::FragInput(f) => Lowered::One(self.frag_input(*f)?),
            Op::Uniform { entry, index } => Lowered::One(self.uniform(*entry, index)?),
            Op::Load { var, index } => Lowered::One(self.load_var(*var, index, self.ty(v)?)?),
            Op::Unary(op, a) => Lowered::One(self.unary(*op, *a)?),
            Op::Binary(op, a, b) => Lowered::One(self.binary(*op, *a, *b)?),
            Op::Select(c, a, b) => {
                let t = self.ty(v)?;
                let (c, a, b) = (self.val(*c)?, self.val(*a)?, self.val(*b)?);
                Lowered::One(match (c, a, b) {
                    (Val::S(c), Val::S(a), Val::S(b)) => Val::S(self.b.ins().select(c, a, b)),
                    _ => {
                        let m = self.vec(c, ScalarType::Bool);
                        let a = self.vec(a, t);
                        let b = self.vec(b, t);
                        let (lo, hi) = self.blend2(m, a, b);
                        Val::V(lo, hi)
                    }
                })
            }
            Op::Fma(a, b, c) => {
                let (a, b, c) = (self.val(*a)?, self.val(*b)?, self.val(*c)?);
                let fma = self.sc.math.fma;
                Lowered::One(self.map3(a, b, c, |me, a, b, c, _| {
                    if fma {
                        me.b.ins().fma(a, b, c)
                    } else {
                        let p = me.b.ins().fmul(a, b);
                        me.b.ins().fadd(p, c)
                    }
                }))
            }
            Op::Extract(t, i) => {
                let t4 = self.val4(*t)?;
                Lowered::One(
                    *t4.get(*i as usize)
                        .ok_or_else(|| self.err_invalid(format!("extract {i} of a vec4")))?,
                )
            }
            Op::Texture(t) => {
                let varying =
                    self.info.values.get(v) == Some(&tessera_glsl::analysis::Class::Varying);
                Lowered::Vec4(self.texture(t, varying)?)
            }
            // GLSL permits a constant noise; Mesa returns 0 too.
            Op::Noise { .. } => Lowered::One(Val::S(self.b.ins().f32const(0.0))),
        };
        self.set_val(v, out);
        Ok(())
    }

    // ---- shape helpers ----

    /// Applies `f` to a scalar, or to both halves of a vector.
    fn map1(&mut self, a: Val, mut f: impl FnMut(&mut Self, Value, bool) -> Value) -> Val {
        match a {
            Val::S(x) => Val::S(f(self, x, true)),
            Val::V(l, h) => {
                let lo = f(self, l, false);
                let hi = f(self, h, false);
                Val::V(lo, hi)
            }
        }
    }

    /// Applies a vector-only `f` (math routines) to a scalar by splat + lane 0.
    fn map1_vec(&mut self, a: Val, mut f: impl FnMut(&mut Self, Value) -> Value) -> Val {
        match a {
            Val::S(x) => {
                let v = self.b.ins().splat(types::F32X4, x);
                let r = f(self, v);
                Val::S(self.b.ins().extractlane(r, 0))
            }
            Val::V(l, h) => {
                let lo = f(self, l);
                let hi = f(self, h);
                Val::V(lo, hi)
            }
        }
    }

    fn map2_vec(
        &mut self,
        a: Val,
        b: Val,
        mut f: impl FnMut(&mut Self, Value, Value) -> Value,
    ) -> Val {
        match (a, b) {
            (Val::S(x), Val::S(y)) => {
                let vx = self.b.ins().splat(types::F32X4, x);
                let vy = self.b.ins().splat(types::F32X4, y);
                let r = f(self, vx, vy);
                Val::S(self.b.ins().extractlane(r, 0))
            }
            _ => {
                let a = self.vec(a, ScalarType::Float);
                let b = self.vec(b, ScalarType::Float);
                let lo = f(self, a.0, b.0);
                let hi = f(self, a.1, b.1);
                Val::V(lo, hi)
            }
        }
    }

    /// Applies `f` to two scalars, or to the halves after splatting the scalar side.
    fn map2(
        &mut self,
        a: Val,
        b: Val,
        t: ScalarType,
        mut f: impl FnMut(&mut Self, Value, Value, bool) -> Value,
    ) -> Val {
        match (a, b) {
            (Val::S(x), Val::S(y)) => Val::S(f(self, x, y, true)),
            _ => {
                let a = self.vec(a, t);
                let b = self.vec(b, t);
                let lo = f(self, a.0, b.0, false);
                let hi = f(self, a.1, b.1, false);
                Val::V(lo, hi)
            }
        }
    }

    fn map3(
        &mut self,
        a: Val,
        b: Val,
        c: Val,
        mut f: impl FnMut(&mut Self, Value, Value, Value, bool) -> Value,
    ) -> Val {
        match (a, b, c) {
            (Val::S(x), Val::S(y), Val::S(z)) => Val::S(f(self, x, y, z, true)),
            _ => {
                let a = self.vec(a, ScalarType::Float);
                let b = self.vec(b, ScalarType::Float);
                let c = self.vec(c, ScalarType::Float);
                let lo = f(self, a.0, b.0, c.0, false);
                let hi = f(self, a.1, b.1, c.1, false);
                Val::V(lo, hi)
            }
        }
    }

    fn kf(&mut self, x: f32, scalar: bool) -> Value {
        if scalar {
            self.b.ins().f32const(x)
        } else {
            self.vf(x)
        }
    }

    fn ki(&mut self, x: i32, scalar: bool) -> Value {
        if scalar {
            self.b.ins().iconst(types::I32, x as i64)
        } else {
            self.vi(x)
        }
    }

    /// A comparison result as a bool (all-ones lanes; scalar 0/-1).
    fn fcmp(&mut self, cc: FloatCC, a: Value, b: Value, scalar: bool) -> Value {
        let c = self.b.ins().fcmp(cc, a, b);
        if scalar {
            self.b.ins().bmask(types::I32, c)
        } else {
            c
        }
    }

    fn icmp(&mut self, cc: IntCC, a: Value, b: Value, scalar: bool) -> Value {
        let c = self.b.ins().icmp(cc, a, b);
        if scalar {
            self.b.ins().bmask(types::I32, c)
        } else {
            c
        }
    }

    // ---- operations ----

    fn unary(&mut self, op: UnOp, a: ValueId) -> Result<Val, JitError> {
        let x = self.val(a)?;
        let mctx = self.sc.math;
        macro_rules! m {
            ($f:ident) => {
                self.map1_vec(x, |me, v| {
                    Emit {
                        b: &mut me.b,
                        ctx: mctx,
                    }
                    .$f(v)
                })
            };
        }
        Ok(match op {
            UnOp::FNeg => self.map1(x, |me, v, _| me.b.ins().fneg(v)),
            UnOp::INeg => self.map1(x, |me, v, _| me.b.ins().ineg(v)),
            UnOp::Not => self.map1(x, |me, v, _| me.b.ins().bnot(v)),
            UnOp::FAbs => self.map1(x, |me, v, _| me.b.ins().fabs(v)),
            UnOp::IAbs => self.map1(x, |me, v, _| me.b.ins().iabs(v)),
            UnOp::FSign => self.map1(x, |me, v, s| {
                let zero = me.kf(0.0, s);
                let pos = me.fcmp(FloatCC::GreaterThan, v, zero, s);
                let neg = me.fcmp(FloatCC::LessThan, v, zero, s);
                let one = me.ki(1.0f32.to_bits() as i32, s);
                let p = me.b.ins().band(pos, one);
                let n = me.b.ins().band(neg, one);
                let ty = if s { types::F32 } else { types::F32X4 };
                let pf = me.b.ins().bitcast(ty, MemFlagsData::new(), p);
                let nf = me.b.ins().bitcast(ty, MemFlagsData::new(), n);
                me.b.ins().fsub(pf, nf)
            }),
            UnOp::ISign => self.map1(x, |me, v, s| {
                let m1 = me.ki(-1, s);
                let p1 = me.ki(1, s);
                let c = me.b.ins().smax(v, m1);
                me.b.ins().smin(c, p1)
            }),
            UnOp::Floor => self.map1(x, |me, v, _| me.b.ins().floor(v)),
            UnOp::Ceil => self.map1(x, |me, v, _| me.b.ins().ceil(v)),
            UnOp::Trunc => self.map1(x, |me, v, _| me.b.ins().trunc(v)),
            UnOp::Fract => self.map1(x, |me, v, _| {
                let f = me.b.ins().floor(v);
                me.b.ins().fsub(v, f)
            }),
            UnOp::Sqrt => self.map1(x, |me, v, _| me.b.ins().sqrt(v)),
            UnOp::InverseSqrt => m!(inversesqrt),
            UnOp::Exp => m!(exp),
            UnOp::Log => m!(ln),
            UnOp::Exp2 => m!(exp2),
            UnOp::Log2 => m!(log2),
            UnOp::Sin => m!(sin),
            UnOp::Cos => m!(cos),
            UnOp::Tan => m!(tan),
            UnOp::Asin => m!(asin),
            UnOp::Acos => m!(acos),
            UnOp::Atan => m!(atan),
            UnOp::DFdx | UnOp::DFdy => self.derivative(op == UnOp::DFdx, x),
            UnOp::IToF => self.map1(x, |me, v, s| {
                me.b.ins()
                    .fcvt_from_sint(if s { types::F32 } else { types::F32X4 }, v)
            }),
            // x86 truncation (NaN and overflow give INT_MIN), one instruction; the scalar path
            // uses the same instruction so uniform and varying values agree.
            UnOp::FToI => self.map1(x, |me, v, s| {
                if s {
                    let sv = me.b.ins().splat(types::F32X4, v);
                    let c = me.b.ins().x86_cvtt2dq(types::I32X4, sv);
                    me.b.ins().extractlane(c, 0)
                } else {
                    me.b.ins().x86_cvtt2dq(types::I32X4, v)
                }
            }),
            UnOp::BToF => self.map1(x, |me, v, s| {
                let one = me.ki(1.0f32.to_bits() as i32, s);
                let r = me.b.ins().band(v, one);
                me.b.ins().bitcast(
                    if s { types::F32 } else { types::F32X4 },
                    MemFlagsData::new(),
                    r,
                )
            }),
            UnOp::BToI => self.map1(x, |me, v, s| {
                let one = me.ki(1, s);
                me.b.ins().band(v, one)
            }),
            UnOp::FToB => self.map1(x, |me, v, s| {
                let zero = me.kf(0.0, s);
                me.fcmp(FloatCC::NotEqual, v, zero, s)
            }),
            UnOp::IToB => self.map1(x, |me, v, s| {
                let zero = me.ki(0, s);
                me.icmp(IntCC::NotEqual, v, zero, s)
            }),
        })
    }

    /// Coarse derivatives inside each 2x2 quad (docs/kernel-abi.md): dFdx = right column
    /// minus left column per row, dFdy = row y+1 minus row y; `x - x` for a uniform value.
    /// Zero outside the fragment stage.
    fn derivative(&mut self, dx: bool, x: Val) -> Val {
        match (x, self.sc.stage()) {
            (Val::V(lo, hi), Stage::Fragment) => {
                if dx {
                    let d = |me: &mut Self, v: Value| {
                        let right = me.shuffle32(v, [1, 1, 3, 3]);
                        let left = me.shuffle32(v, [0, 0, 2, 2]);
                        me.b.ins().fsub(right, left)
                    };
                    let l = d(self, lo);
                    let h = d(self, hi);
                    Val::V(l, h)
                } else {
                    let d = self.b.ins().fsub(hi, lo);
                    Val::V(d, d)
                }
            }
            // The same value in every lane: the difference of two lanes is `x - x`, 0 for a
            // finite x and NaN for an infinite or NaN one, as the interpreter's difference.
            (Val::S(v), Stage::Fragment) => Val::S(self.b.ins().fsub(v, v)),
            _ => Val::S(self.b.ins().f32const(0.0)),
        }
    }

    /// A permutation of the four 32-bit lanes of `v`.
    pub fn shuffle32(&mut self, v: Value, lanes: [u8; 4]) -> Value {
        let ty = self.b.func.dfg.value_type(v);
        let bytes: Vec<u8> = lanes
            .iter()
            .flat_map(|&l| (0..4).map(move |k| l * 4 + k))
            .collect();
        let imm = self.b.func.dfg.immediates.push(bytes.into());
        let vb = self.b.ins().bitcast(types::I8X16, le(), v);
        let s = self.b.ins().shuffle(vb, vb, imm);
        self.b.ins().bitcast(ty, le(), s)
    }

    fn binary(&mut self, op: BinOp, a: ValueId, b: ValueId) -> Result<Val, JitError> {
        let ta = self.ty(a)?;
        let (x, y) = (self.val(a)?, self.val(b)?);
        let mctx = self.sc.math;
        use BinOp::*;
        let fcc = |op| match op {
            FEq => FloatCC::Equal,
            FNe => FloatCC::NotEqual,
            FLt => FloatCC::LessThan,
            FLe => FloatCC::LessThanOrEqual,
            FGt => FloatCC::GreaterThan,
            _ => FloatCC::GreaterThanOrEqual,
        };
        let icc = |op| match op {
            IEq | BEq => IntCC::Equal,
            INe => IntCC::NotEqual,
            ILt => IntCC::SignedLessThan,
            ILe => IntCC::SignedLessThanOrEqual,
            IGt => IntCC::SignedGreaterThan,
            _ => IntCC::SignedGreaterThanOrEqual,
        };
        Ok(match op {
            FAdd => self.map2(x, y, ta, |me, a, b, _| me.b.ins().fadd(a, b)),
            FSub => self.map2(x, y, ta, |me, a, b, _| me.b.ins().fsub(a, b)),
            FMul => self.map2(x, y, ta, |me, a, b, _| me.b.ins().fmul(a, b)),
            FDiv => self.map2(x, y, ta, |me, a, b, _| me.b.ins().fdiv(a, b)),
            FMod => self.map2(x, y, ta, |me, a, b, _| {
                let q = me.b.ins().fdiv(a, b);
                let f = me.b.ins().floor(q);
                let p = me.b.ins().fmul(b, f);
                me.b.ins().fsub(a, p)
            }),
            // `a < b ? a : b` (one `minps`), then `a` where `b` is NaN, so that a NaN operand
            // gives the other one (`interp::eval`'s table). A second operand that is a number
            // constant, as in every `clamp` and `saturate`, needs no NaN check.
            FMin | FMax => {
                let b_is_number = matches!(
                    self.func.insts.get(b).map(|i| &i.op),
                    Some(Op::ConstF(k)) if !k.is_nan()
                );
                let less = op == FMin;
                self.map2(x, y, ta, |me, a, b, s| {
                    if s {
                        let (l, r) = if less { (a, b) } else { (b, a) };
                        let mut c = me.b.ins().fcmp(FloatCC::LessThan, l, r);
                        if !b_is_number {
                            let nan = me.b.ins().fcmp(FloatCC::Unordered, b, b);
                            c = me.b.ins().bor(c, nan);
                        }
                        me.b.ins().select(c, a, b)
                    } else {
                        let m = if less {
                            pmin(&mut me.b, a, b)
                        } else {
                            pmax(&mut me.b, a, b)
                        };
                        if b_is_number {
                            m
                        } else {
                            let nan = me.b.ins().fcmp(FloatCC::Unordered, b, b);
                            let nan = me.b.ins().bitcast(types::F32X4, MemFlagsData::new(), nan);
                            me.b.ins().bitselect(nan, a, m)
                        }
                    }
                })
            }
            Pow => self.map2_vec(x, y, |me, a, b| {
                Emit {
                    b: &mut me.b,
                    ctx: mctx,
                }
                .pow(a, b)
            }),
            Atan2 => self.map2_vec(x, y, |me, a, b| {
                // GLSL leaves atan(0, 0) undefined; the routine's min/max would be 0 / 0 =
                // NaN. Where both are zero, x becomes +-1 (its sign bit kept): C's atan2 on
                // signed zeros (+-0 or +-pi), the value the front-end folds the call to.
                let zero = me.kf(0.0, false);
                let yz = me.b.ins().fcmp(FloatCC::Equal, a, zero);
                let xz = me.b.ins().fcmp(FloatCC::Equal, b, zero);
                let both = me.b.ins().band(yz, xz);
                let one = me.ki(1.0f32.to_bits() as i32, false);
                let one_there = me.b.ins().band(both, one);
                let xb = me.b.ins().bitcast(types::I32X4, MemFlagsData::new(), b);
                let xb = me.b.ins().bor(xb, one_there);
                let b = me.b.ins().bitcast(types::F32X4, MemFlagsData::new(), xb);
                Emit {
                    b: &mut me.b,
                    ctx: mctx,
                }
                .atan2(a, b)
            }),
            IAdd => self.map2(x, y, ta, |me, a, b, _| me.b.ins().iadd(a, b)),
            ISub => self.map2(x, y, ta, |me, a, b, _| me.b.ins().isub(a, b)),
            IMul => self.map2(x, y, ta, |me, a, b, _| me.b.ins().imul(a, b)),
            IDiv | IRem => {
                let rem = op == IRem;
                self.map2(x, y, ta, |me, a, b, s| {
                    if s {
                        me.idiv_scalar(a, b, rem)
                    } else {
                        let mut r = me.vi(0);
                        for lane in 0..4u8 {
                            let al = me.b.ins().extractlane(a, lane);
                            let bl = me.b.ins().extractlane(b, lane);
                            let q = me.idiv_scalar(al, bl, rem);
                            r = me.b.ins().insertlane(r, q, lane);
                        }
                        r
                    }
                })
            }
            IMin => self.map2(x, y, ta, |me, a, b, _| me.b.ins().smin(a, b)),
            IMax => self.map2(x, y, ta, |me, a, b, _| me.b.ins().smax(a, b)),
            FEq | FNe | FLt | FLe | FGt | FGe => {
                let cc = fcc(op);
                self.map2(x, y, ta, |me, a, b, s| me.fcmp(cc, a, b, s))
            }
            IEq | INe | ILt | ILe | IGt | IGe | BEq => {
                let cc = icc(op);
                self.map2(x, y, ta, |me, a, b, s| me.icmp(cc, a, b, s))
            }
            BNe => self.map2(x, y, ta, |me, a, b, _| me.b.ins().bxor(a, b)),
            And => self.map2(x, y, ta, |me, a, b, _| me.b.ins().band(a, b)),
            Or => self.map2(x, y, ta, |me, a, b, _| me.b.ins().bor(a, b)),
        })
    }

    /// Truncating i32 division that never traps, with the interpreter's choices for the cases
    /// the IR leaves open (`tessera_glsl::interp::eval`): `x / 0 = 0`, `x % 0 = x`,
    /// `INT_MIN / -1 = INT_MIN` and `INT_MIN % -1 = 0` (wrapping).
    fn idiv_scalar(&mut self, a: Value, b: Value, rem: bool) -> Value {
        let zero = self.b.ins().iconst(types::I32, 0);
        let one = self.b.ins().iconst(types::I32, 1);
        let bz = self.b.ins().icmp_imm_s(IntCC::Equal, b, 0);
        let bm1 = self.b.ins().icmp_imm_s(IntCC::Equal, b, -1);
        let bad = self.b.ins().bor(bz, bm1);
        let safe = self.b.ins().select(bad, one, b);
        if rem {
            let r = self.b.ins().srem(a, safe);
            let r = self.b.ins().select(bm1, zero, r);
            self.b.ins().select(bz, a, r)
        } else {
            let q = self.b.ins().sdiv(a, safe);
            let n = self.b.ins().ineg(a);
            let q = self.b.ins().select(bm1, n, q);
            self.b.ins().select(bz, zero, q)
        }
    }

    // ---- inputs ----

    fn input(&mut self, s: u32, t: ScalarType) -> Result<Val, JitError> {
        if s as usize >= self.sc.module.inputs.len() {
            return Err(self.err_invalid(format!("input slot {s} out of range")));
        }
        let (lo, hi) = match self.io {
            StageIo::Vertex { inputs } => {
                let off = s as i32 * layout::V8_BYTES;
                let lo = self.b.ins().load(types::F32X4, self.mem.input, inputs, off);
                let hi = self
                    .b
                    .ins()
                    .load(types::F32X4, self.mem.input, inputs, off + 16);
                (lo, hi)
            }
            StageIo::Fragment {
                planes,
                fx,
                fy,
                inv_w,
                ..
            } => {
                let base = s as i32 * layout::PLANE_BYTES;
                let (lo, hi) = self.plane_at(planes, base, fx, fy);
                let lo = self.b.ins().fmul(lo, inv_w.0);
                let hi = self.b.ins().fmul(hi, inv_w.1);
                (lo, hi)
            }
            StageIo::None => {
                return Err(self.err_unsupported("a stage input in the per-draw prologue"))
            }
        };
        Ok(match t {
            ScalarType::Float => Val::V(lo, hi),
            ScalarType::Int => {
                let l = self.b.ins().x86_cvtt2dq(types::I32X4, lo);
                let h = self.b.ins().x86_cvtt2dq(types::I32X4, hi);
                Val::V(l, h)
            }
            ScalarType::Bool => {
                let z = self.vf(0.0);
                let l = self.b.ins().fcmp(FloatCC::NotEqual, lo, z);
                let h = self.b.ins().fcmp(FloatCC::NotEqual, hi, z);
                Val::V(l, h)
            }
        })
    }

    /// `a + dx * fx + dy * fy` for the plane at `ptr + off`, in `tessera_raster::abi::Plane::at`'s
    /// order of operations.
    pub fn plane_at(
        &mut self,
        ptr: Value,
        off: i32,
        fx: (Value, Value),
        fy: (Value, Value),
    ) -> (Value, Value) {
        let a = self
            .b
            .ins()
            .load(types::F32, self.mem.input, ptr, off + layout::PLANE_A);
        let dx = self
            .b
            .ins()
            .load(types::F32, self.mem.input, ptr, off + layout::PLANE_DX);
        let dy = self
            .b
            .ins()
            .load(types::F32, self.mem.input, ptr, off + layout::PLANE_DY);
        let a = self.b.ins().splat(types::F32X4, a);
        let dx = self.b.ins().splat(types::F32X4, dx);
        let dy = self.b.ins().splat(types::F32X4, dy);
        // Both rows share the x offsets, so `a + dx * fx` is computed once.
        let t = self.b.ins().fmul(dx, fx.0);
        let t_lo = self.b.ins().fadd(a, t);
        let t_hi = if fx.1 == fx.0 {
            t_lo
        } else {
            let t = self.b.ins().fmul(dx, fx.1);
            self.b.ins().fadd(a, t)
        };
        let u = self.b.ins().fmul(dy, fy.0);
        let lo = self.b.ins().fadd(t_lo, u);
        let u = self.b.ins().fmul(dy, fy.1);
        let hi = self.b.ins().fadd(t_hi, u);
        (lo, hi)
    }

    fn frag_input(&mut self, f: FragInput) -> Result<Val, JitError> {
        let StageIo::Fragment {
            prim,
            fx,
            fy,
            px,
            py,
            w,
            ..
        } = self.io
        else {
            return Err(self.err_invalid("fragment input outside the fragment stage"));
        };
        Ok(match f {
            FragInput::FragCoord(0) | FragInput::FragCoord(1) => {
                let p = if f == FragInput::FragCoord(0) { px } else { py };
                let h = self.vf(0.5);
                let lo = self.b.ins().fadd(p.0, h);
                let hi = self.b.ins().fadd(p.1, h);
                Val::V(lo, hi)
            }
            FragInput::FragCoord(2) => {
                let (lo, hi) = self.plane_at(prim, layout::FP_Z, fx, fy);
                Val::V(lo, hi)
            }
            FragInput::FragCoord(3) => Val::V(w.0, w.1),
            FragInput::FragCoord(c) => {
                return Err(self.err_invalid(format!("gl_FragCoord component {c}")))
            }
            FragInput::FrontFacing => {
                let ff = self
                    .b
                    .ins()
                    .load(types::I32, self.mem.input, prim, layout::FP_FRONT);
                let c = self.b.ins().icmp_imm_s(IntCC::NotEqual, ff, 0);
                Val::S(self.b.ins().bmask(types::I32, c))
            }
            FragInput::PointCoord(c) if c < 2 => {
                let (lo, hi) = self.plane_at(
                    prim,
                    layout::FP_POINT + c as i32 * layout::PLANE_BYTES,
                    fx,
                    fy,
                );
                Val::V(lo, hi)
            }
            FragInput::PointCoord(c) => {
                return Err(self.err_invalid(format!("gl_PointCoord component {c}")))
            }
        })
    }

    /// A uniform slot: one scalar load, or a per-lane gather for a varying index. Bool
    /// uniforms are stored 0/1 and become masks.
    fn uniform(&mut self, entry: u32, index: &Index) -> Result<Val, JitError> {
        let e = self
            .sc
            .module
            .uniforms
            .get(entry as usize)
            .ok_or_else(|| self.err_invalid(format!("uniform entry {entry} out of range")))?;
        let len = e.components.saturating_mul(e.array_len);
        let base_off = e.offset as i32 * 4;
        let st = e.ty;
        let (ty, load_ty) = (
            st,
            if st == ScalarType::Float {
                types::F32
            } else {
                types::I32
            },
        );
        let flags = self.mem.uniform;
        let u = self.uniforms;
        // A dynamic index among one element reads that element (`Index::single_slot`).
        let single = index.single_slot().map(Index::Const);
        let raw = match *single.as_ref().unwrap_or(index) {
            Index::Const(k) => {
                if k >= len {
                    return Err(
                        self.err_invalid(format!("uniform slot {k} of {} out of range", e.name))
                    );
                }
                Val::S(
                    self.b
                        .ins()
                        .load(load_ty, flags, u, base_off + k as i32 * 4),
                )
            }
            Index::Dynamic {
                index,
                count,
                stride,
                offset,
            } => {
                let last = offset as u64 + (count.max(1) as u64 - 1) * stride as u64;
                if count == 0 || last >= len as u64 {
                    return Err(
                        self.err_invalid(format!("dynamic uniform index exceeds {}", e.name))
                    );
                }
                let iv = self.val(index)?;
                let addr_of = |me: &mut Self, i: Value| {
                    let lo = me.b.ins().iconst(types::I32, 0);
                    let hi = me.b.ins().iconst(types::I32, count as i64 - 1);
                    let c = me.b.ins().smax(i, lo);
                    let c = me.b.ins().smin(c, hi);
                    let c = me.b.ins().imul_imm_s(c, stride as i64);
                    let c = me.b.ins().iadd_imm_s(c, offset as i64);
                    let c = me.b.ins().uextend(types::I64, c);
                    let c = me.b.ins().ishl_imm_u(c, 2);
                    me.b.ins().iadd(u, c)
                };
                match iv {
                    Val::S(i) => {
                        let a = addr_of(self, i);
                        Val::S(self.b.ins().load(load_ty, flags, a, base_off))
                    }
                    Val::V(il, ih) => {
                        let vt = vty(if st == ScalarType::Float {
                            ScalarType::Float
                        } else {
                            ScalarType::Int
                        });
                        let mut halves = [self.vconst_bits(vt, 0), self.vconst_bits(vt, 0)];
                        for lane in 0..8u8 {
                            let h = (lane / 4) as usize;
                            let i = self
                                .b
                                .ins()
                                .extractlane(if h == 0 { il } else { ih }, lane % 4);
                            let a = addr_of(self, i);
                            let x = self.b.ins().load(load_ty, flags, a, base_off);
                            halves[h] = self.b.ins().insertlane(halves[h], x, lane % 4);
                        }
                        Val::V(halves[0], halves[1])
                    }
                }
            }
        };
        Ok(if ty == ScalarType::Bool {
            self.map1(raw, |me, v, s| {
                let z = me.ki(0, s);
                me.icmp(IntCC::NotEqual, v, z, s)
            })
        } else {
            raw
        })
    }

    // ---- textures ----

    /// One call into the sampler per 8 lanes; coordinates travel in xmm registers and the
    /// four channels come back through a 128-byte stack cell read with 16-byte loads.
    /// A lookup; `varying`: its result may differ per lane (else the kernel reads lane 0 of
    /// it as the value of every lane, so every lane must be computed).
    fn texture(
        &mut self,
        t: &tessera_glsl::ir::Texture,
        varying: bool,
    ) -> Result<[Val; 4], JitError> {
        let slot = self
            .sc
            .module
            .samplers
            .get(t.sampler as usize)
            .ok_or_else(|| self.err_invalid(format!("sampler {} out of range", t.sampler)))?;
        if slot.dim != t.dim
            || t.coords.len() != t.dim.coords()
            || t.shadow_ref.is_some() != slot.shadow
        {
            return Err(self.err_invalid(format!(
                "texture lookup does not match sampler {}",
                slot.name
            )));
        }
        let Some(callee) = self.sample_fn else {
            return Err(self.err_unsupported("texture lookup in the per-draw prologue"));
        };
        let fragment = self.sc.stage() == Stage::Fragment;
        let (mode, lod) = match t.lod {
            TexLod::Implicit if fragment => (crate::sample::LOD_IMPLICIT, None),
            TexLod::Implicit => (crate::sample::LOD_EXPLICIT, None),
            TexLod::Bias(v) if fragment => (crate::sample::LOD_BIAS, Some(v)),
            // The vertex stage has no derivatives: level 0 plus the bias.
            TexLod::Bias(v) => (crate::sample::LOD_EXPLICIT, Some(v)),
            TexLod::Explicit(v) => (crate::sample::LOD_EXPLICIT, Some(v)),
            TexLod::Grad(..) => (crate::sample::LOD_GRAD, None),
        };
        let mut comps: Vec<ValueId> = t.coords.clone();
        comps.extend(t.shadow_ref);
        comps.extend(lod);
        if let TexLod::Grad(..) = t.lod {
            comps.extend(t.lod.operands(t.dim));
        }
        let mut args = Vec::with_capacity(11);
        let samplers =
            self.b
                .ins()
                .load(types::I64, self.mem.uniform, self.env, layout::ENV_SAMPLERS);
        args.push(samplers);
        let desc = crate::sample::descriptor(self.sc.sampler_base + t.sampler, mode);
        let mut desc = self.b.ins().iconst(types::I32, desc as i64);
        if fragment && varying {
            // Tell the sampler which lanes' lookups nothing can observe (FragQuad::mask still
            // holds the coverage the kernel was given): the uncovered ones, or, when helper
            // lanes' texture results feed derivatives, the 2x2 quads that cover no pixel
            // (derivatives never cross quads).
            let quad = self.stage_ptrs.1;
            let cov = self
                .b
                .ins()
                .load(types::I32, self.mem.output, quad, layout::FQ_MASK);
            let skip = if self.sc.helpers_observe_textures {
                let none = self.b.ins().iconst(types::I32, 0);
                let mut skip = none;
                for lanes in [0x33, 0xcc] {
                    let m = self.b.ins().band_imm_u(cov, lanes);
                    let empty = self.b.ins().icmp_imm_u(IntCC::Equal, m, 0);
                    let all = self.b.ins().iconst(types::I32, lanes);
                    let s = self.b.ins().select(empty, all, none);
                    skip = self.b.ins().bor(skip, s);
                }
                skip
            } else {
                let not = self.b.ins().bnot(cov);
                self.b.ins().band_imm_u(not, 0xff)
            };
            let skip = self
                .b
                .ins()
                .ishl_imm_u(skip, i64::from(crate::sample::SKIP_LANES_SHIFT));
            desc = self.b.ins().bor(desc, skip);
        }
        args.push(desc);
        let ss =
            self.b
                .create_sized_stack_slot(StackSlotData::new(StackSlotKind::ExplicitSlot, 128, 4));
        let out = self.b.ins().stack_addr(types::I64, ss, 0);
        args.push(out);
        let zero = self.vf(0.0);
        if matches!(t.lod, TexLod::Grad(..)) || comps.len() > 4 {
            // Gradients make more operands than the register convention carries (up to 10):
            // 8 lanes of each in a stack block, component after component.
            let Some(block_fn) = self.sample_block_fn else {
                return Err(self.err_unsupported("texture lookup in the per-draw prologue"));
            };
            let bytes = comps.len() as u32 * 32;
            let bs = self.b.create_sized_stack_slot(StackSlotData::new(
                StackSlotKind::ExplicitSlot,
                bytes,
                4,
            ));
            let block = self.b.ins().stack_addr(types::I64, bs, 0);
            for (k, &c) in comps.iter().enumerate() {
                let v = self.val(c)?;
                let (lo, hi) = self.vec(v, ScalarType::Float);
                let at = k as i32 * 32;
                self.b.ins().store(self.mem.ctx, lo, block, at);
                self.b.ins().store(self.mem.ctx, hi, block, at + 16);
            }
            args.push(block);
            let count = self.b.ins().iconst(types::I32, comps.len() as i64);
            args.push(count);
            self.b.ins().call(block_fn, &args);
        } else {
            for i in 0..4 {
                match comps.get(i) {
                    Some(&c) => {
                        let v = self.val(c)?;
                        let (lo, hi) = self.vec(v, ScalarType::Float);
                        args.push(lo);
                        args.push(hi);
                    }
                    None => {
                        args.push(zero);
                        args.push(zero);
                    }
                }
            }
            self.b.ins().call(callee, &args);
        }
        let mut r = [Val::S(zero); 4];
        for (c, item) in r.iter_mut().enumerate() {
            let lo = self
                .b
                .ins()
                .load(types::F32X4, self.mem.ctx, out, c as i32 * 32);
            let hi = self
                .b
                .ins()
                .load(types::F32X4, self.mem.ctx, out, c as i32 * 32 + 16);
            *item = Val::V(lo, hi);
        }
        Ok(r)
    }
}
