//! Evaluation of `#if` and `#elif` expressions: C integer constant expressions over 64-bit
//! signed integers (as Mesa's `intmax_t`), after macro expansion and `defined`.
//!
//! Identifiers left after expansion are 0 (C and Mesa). Division and remainder by zero are
//! errors when the operand is evaluated; as in C, the unevaluated side of `&&`, `||` and `?:`
//! may divide by zero. Overflow wraps.

use super::{Interner, PpKind, PpToken, Punct, MAX_EXPR_NESTING};
use crate::diag::{Diagnostic, Diagnostics, Span};

/// Evaluates `toks` (non-empty); `None` after reporting an error.
pub(super) fn evaluate(
    toks: &[PpToken],
    interner: &Interner,
    diags: &mut Diagnostics,
) -> Option<i64> {
    let mut e = Eval {
        toks,
        pos: 0,
        interner,
        diags,
        depth: 0,
        failed: false,
    };
    let v = e.ternary(true);
    if !e.failed {
        if let Some(t) = e.toks.get(e.pos) {
            let msg = format!(
                "unexpected `{}` in preprocessor expression",
                t.text(interner)
            );
            e.error(t.span, msg);
        }
    }
    if e.failed {
        None
    } else {
        Some(v)
    }
}

struct Eval<'a, 'd> {
    toks: &'a [PpToken],
    pos: usize,
    interner: &'a Interner,
    diags: &'d mut Diagnostics,
    depth: u32,
    failed: bool,
}

impl Eval<'_, '_> {
    fn error(&mut self, span: Span, msg: impl Into<String>) {
        if !self.failed {
            self.diags.push(Diagnostic::error(span, msg));
            self.failed = true;
        }
    }

    fn peek_punct(&self) -> Option<Punct> {
        match self.toks.get(self.pos)?.kind {
            PpKind::Punct(p) => Some(p),
            _ => None,
        }
    }

    fn last_span(&self) -> Span {
        self.toks
            .get(self.pos.min(self.toks.len().saturating_sub(1)))
            .map_or(Span::default(), |t| t.span)
    }

    /// `cond ? a : b` (right-associative); `live` says whether the value is used.
    fn ternary(&mut self, live: bool) -> i64 {
        if !self.enter() {
            return 0;
        }
        let c = self.binary(0, live);
        let v = if self.peek_punct() == Some(Punct::Question) {
            self.pos += 1;
            let a = self.ternary(live && c != 0);
            if self.peek_punct() == Some(Punct::Colon) {
                self.pos += 1;
            } else {
                let s = self.last_span();
                self.error(s, "expected `:` in preprocessor expression");
            }
            let b = self.ternary(live && c == 0);
            if c != 0 {
                a
            } else {
                b
            }
        } else {
            c
        };
        self.depth -= 1;
        v
    }

    fn enter(&mut self) -> bool {
        self.depth += 1;
        if self.depth > MAX_EXPR_NESTING {
            let s = self.last_span();
            if !self.failed {
                self.diags.push(Diagnostic::limit(
                    s,
                    format!("preprocessor expression nested more than {MAX_EXPR_NESTING} deep"),
                ));
                self.failed = true;
            }
            self.depth -= 1;
            return false;
        }
        true
    }

    /// Binary operators by precedence climbing; `min` is the lowest precedence accepted.
    fn binary(&mut self, min: u8, live: bool) -> i64 {
        let mut lhs = self.unary(live);
        while let Some(p) = self.peek_punct() {
            let Some(prec) = precedence(p) else { break };
            if prec < min || self.failed {
                break;
            }
            let op = self.toks[self.pos];
            self.pos += 1;
            let rhs_live = match p {
                Punct::AndAnd => live && lhs != 0,
                Punct::OrOr => live && lhs == 0,
                _ => live,
            };
            let rhs = self.binary(prec + 1, rhs_live);
            lhs = match p {
                Punct::OrOr => i64::from(lhs != 0 || rhs != 0),
                Punct::AndAnd => i64::from(lhs != 0 && rhs != 0),
                Punct::Pipe => lhs | rhs,
                Punct::Caret => lhs ^ rhs,
                Punct::Amp => lhs & rhs,
                Punct::EqEq => i64::from(lhs == rhs),
                Punct::Ne => i64::from(lhs != rhs),
                Punct::Lt => i64::from(lhs < rhs),
                Punct::Gt => i64::from(lhs > rhs),
                Punct::Le => i64::from(lhs <= rhs),
                Punct::Ge => i64::from(lhs >= rhs),
                Punct::Shl => shift_left(lhs, rhs),
                Punct::Shr => shift_right(lhs, rhs),
                Punct::Plus => lhs.wrapping_add(rhs),
                Punct::Minus => lhs.wrapping_sub(rhs),
                Punct::Star => lhs.wrapping_mul(rhs),
                Punct::Slash | Punct::Percent => {
                    if rhs == 0 {
                        if live {
                            let msg = if p == Punct::Slash {
                                "division by zero in preprocessor directive"
                            } else {
                                "zero modulus in preprocessor directive"
                            };
                            self.error(op.span, msg);
                        }
                        0
                    } else if p == Punct::Slash {
                        lhs.wrapping_div(rhs)
                    } else {
                        lhs.wrapping_rem(rhs)
                    }
                }
                _ => lhs,
            };
        }
        lhs
    }

    fn unary(&mut self, live: bool) -> i64 {
        // Prefix operators are applied iteratively so that `!!!!...x` cannot overflow the
        // stack.
        let mut ops = Vec::new();
        while let Some(p @ (Punct::Plus | Punct::Minus | Punct::Bang | Punct::Tilde)) =
            self.peek_punct()
        {
            ops.push(p);
            self.pos += 1;
        }
        let mut v = self.primary(live);
        for p in ops.into_iter().rev() {
            v = match p {
                Punct::Minus => v.wrapping_neg(),
                Punct::Bang => i64::from(v == 0),
                Punct::Tilde => !v,
                _ => v,
            };
        }
        v
    }

    fn primary(&mut self, live: bool) -> i64 {
        let Some(&t) = self.toks.get(self.pos) else {
            let s = self.last_span();
            self.error(s, "missing operand in preprocessor expression");
            return 0;
        };
        self.pos += 1;
        match t.kind {
            PpKind::Number => match parse_int(self.interner.get(t.sym)) {
                Some(v) => v,
                None => {
                    let msg = format!(
                        "invalid integer constant `{}` in preprocessor expression",
                        self.interner.get(t.sym)
                    );
                    self.error(t.span, msg);
                    0
                }
            },
            PpKind::Ident => 0,
            PpKind::Punct(Punct::LParen) => {
                if !self.enter() {
                    return 0;
                }
                let v = self.ternary(live);
                self.depth -= 1;
                if self.peek_punct() == Some(Punct::RParen) {
                    self.pos += 1;
                } else {
                    let s = self.last_span();
                    self.error(s, "expected `)` in preprocessor expression");
                }
                v
            }
            _ => {
                let msg = format!(
                    "unexpected `{}` in preprocessor expression",
                    t.text(self.interner)
                );
                self.error(t.span, msg);
                0
            }
        }
    }
}

/// C precedence of the binary operators allowed in `#if` (higher binds tighter).
fn precedence(p: Punct) -> Option<u8> {
    Some(match p {
        Punct::OrOr => 1,
        Punct::AndAnd => 2,
        Punct::Pipe => 3,
        Punct::Caret => 4,
        Punct::Amp => 5,
        Punct::EqEq | Punct::Ne => 6,
        Punct::Lt | Punct::Gt | Punct::Le | Punct::Ge => 7,
        Punct::Shl | Punct::Shr => 8,
        Punct::Plus | Punct::Minus => 9,
        Punct::Star | Punct::Slash | Punct::Percent => 10,
        _ => return None,
    })
}

fn shift_left(a: i64, b: i64) -> i64 {
    match u32::try_from(b) {
        Ok(b) if b < 64 => a.wrapping_shl(b),
        _ => 0,
    }
}

fn shift_right(a: i64, b: i64) -> i64 {
    match u32::try_from(b) {
        Ok(b) if b < 64 => a >> b,
        _ => {
            if a < 0 {
                -1
            } else {
                0
            }
        }
    }
}

/// A C integer literal (decimal, octal, hexadecimal), optionally with a `u`/`U` suffix as
/// glcpp accepts. Values beyond `u64` are rejected; the bits are reinterpreted as `i64`.
pub(super) fn parse_int(s: &str) -> Option<i64> {
    let s = s.strip_suffix(['u', 'U']).unwrap_or(s);
    let (digits, radix) = if let Some(h) = s.strip_prefix("0x").or_else(|| s.strip_prefix("0X")) {
        (h, 16)
    } else if s.len() > 1 && s.starts_with('0') {
        (&s[1..], 8)
    } else {
        (s, 10)
    };
    if digits.is_empty() {
        return None;
    }
    u64::from_str_radix(digits, radix).ok().map(|v| v as i64)
}
