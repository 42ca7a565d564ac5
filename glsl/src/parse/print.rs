//! Prints an [`Ast`] back as GLSL source with every operator parenthesised, for snapshot
//! tests and debugging: precedence and associativity are visible, and the output parses to
//! the same tree.

use std::fmt::Write;

use crate::ast::{
    ArraySpec, Ast, BinaryOp, Callee, Condition, Declaration, Expr, ExprId, ExternalDecl, FullType,
    FunctionProto, ParamDir, SamplerKind, Stmt, StmtKind, Storage, StructDef, TypeKind, TypeSpec,
    UnaryOp, VarDeclList,
};

/// The whole shader, one declaration or statement per line.
pub fn print(ast: &Ast) -> String {
    let mut p = Printer {
        ast,
        out: String::new(),
        indent: 0,
    };
    for d in &ast.decls {
        p.external(d);
    }
    p.out
}

/// One expression, fully parenthesised.
pub fn print_expr(ast: &Ast, e: ExprId) -> String {
    let mut p = Printer {
        ast,
        out: String::new(),
        indent: 0,
    };
    p.expr(e);
    p.out
}

struct Printer<'a> {
    ast: &'a Ast,
    out: String,
    indent: usize,
}

fn binary(op: BinaryOp) -> &'static str {
    use BinaryOp::*;
    match op {
        Add => "+",
        Sub => "-",
        Mul => "*",
        Div => "/",
        Mod => "%",
        Lt => "<",
        Gt => ">",
        Le => "<=",
        Ge => ">=",
        Eq => "==",
        Ne => "!=",
        And => "&&",
        Or => "||",
        Xor => "^^",
        BitAnd => "&",
        BitOr => "|",
        BitXor => "^",
        Shl => "<<",
        Shr => ">>",
    }
}

impl Printer<'_> {
    fn line(&mut self) {
        self.out.push('\n');
        for _ in 0..self.indent {
            self.out.push_str("    ");
        }
    }

    fn external(&mut self, d: &ExternalDecl) {
        match d {
            ExternalDecl::Function(f) => {
                self.proto(&f.proto);
                self.out.push(' ');
                self.block(&f.body);
            }
            ExternalDecl::Prototype(p) => {
                self.proto(p);
                self.out.push(';');
            }
            ExternalDecl::Declaration(d) => self.declaration(d),
        }
        self.out.push('\n');
    }

    fn proto(&mut self, p: &FunctionProto) {
        self.full_type(&p.ret);
        let _ = write!(self.out, " {}(", p.name.name);
        for (i, param) in p.params.iter().enumerate() {
            if i > 0 {
                self.out.push_str(", ");
            }
            if param.is_const {
                self.out.push_str("const ");
            }
            match param.dir {
                ParamDir::In => {}
                ParamDir::Out => self.out.push_str("out "),
                ParamDir::InOut => self.out.push_str("inout "),
            }
            self.type_spec(&param.ty);
            if let Some(n) = &param.name {
                let _ = write!(self.out, " {}", n.name);
            }
            if let Some(a) = &param.array {
                self.array(a);
            }
        }
        self.out.push(')');
    }

    fn declaration(&mut self, d: &Declaration) {
        match d {
            Declaration::Vars(v) => self.vars(v),
            Declaration::Invariant(names, _) => {
                let list: Vec<&str> = names.iter().map(|n| n.name.as_str()).collect();
                let _ = write!(self.out, "invariant {};", list.join(", "));
            }
            Declaration::Precision(_) => self.out.push_str("precision;"),
        }
    }

    fn vars(&mut self, v: &VarDeclList) {
        self.full_type(&v.ty);
        for (i, d) in v.vars.iter().enumerate() {
            self.out.push_str(if i == 0 { " " } else { ", " });
            self.out.push_str(&d.name.name);
            if let Some(a) = &d.array {
                self.array(a);
            }
            if let Some(init) = d.init {
                self.out.push_str(" = ");
                self.expr(init);
            }
        }
        self.out.push(';');
    }

    fn full_type(&mut self, t: &FullType) {
        if t.invariant {
            self.out.push_str("invariant ");
        }
        if let Some(s) = t.storage {
            self.out.push_str(match s {
                Storage::Const => "const ",
                Storage::Attribute => "attribute ",
                Storage::Uniform => "uniform ",
                Storage::Varying => "varying ",
                Storage::CentroidVarying => "centroid varying ",
            });
        }
        self.type_spec(&t.spec);
    }

    fn type_spec(&mut self, t: &TypeSpec) {
        match &t.kind {
            TypeKind::Void => self.out.push_str("void"),
            TypeKind::Float => self.out.push_str("float"),
            TypeKind::Int => self.out.push_str("int"),
            TypeKind::Bool => self.out.push_str("bool"),
            TypeKind::Vec(n) => {
                let _ = write!(self.out, "vec{n}");
            }
            TypeKind::IVec(n) => {
                let _ = write!(self.out, "ivec{n}");
            }
            TypeKind::BVec(n) => {
                let _ = write!(self.out, "bvec{n}");
            }
            TypeKind::Mat(c, r) if c == r => {
                let _ = write!(self.out, "mat{c}");
            }
            TypeKind::Mat(c, r) => {
                let _ = write!(self.out, "mat{c}x{r}");
            }
            TypeKind::Sampler(s) => self.out.push_str(match s {
                SamplerKind::S1D => "sampler1D",
                SamplerKind::S2D => "sampler2D",
                SamplerKind::S3D => "sampler3D",
                SamplerKind::Cube => "samplerCube",
                SamplerKind::S1DShadow => "sampler1DShadow",
                SamplerKind::S2DShadow => "sampler2DShadow",
                SamplerKind::S2DRect => "sampler2DRect",
                SamplerKind::S2DRectShadow => "sampler2DRectShadow",
            }),
            TypeKind::Struct(s) => self.struct_def(s),
            TypeKind::Named(n) => self.out.push_str(&n.name),
        }
        if let Some(a) = &t.array {
            self.array(a);
        }
    }

    fn struct_def(&mut self, s: &StructDef) {
        self.out.push_str("struct ");
        if let Some(n) = &s.name {
            let _ = write!(self.out, "{} ", n.name);
        }
        self.out.push('{');
        self.indent += 1;
        for f in &s.fields {
            self.line();
            self.type_spec(&f.ty);
            for (i, (n, a)) in f.names.iter().enumerate() {
                self.out.push_str(if i == 0 { " " } else { ", " });
                self.out.push_str(&n.name);
                if let Some(a) = a {
                    self.array(a);
                }
            }
            self.out.push(';');
        }
        self.indent -= 1;
        self.line();
        self.out.push('}');
    }

    fn array(&mut self, a: &ArraySpec) {
        match a {
            ArraySpec::Unsized(_) => self.out.push_str("[]"),
            ArraySpec::Sized(e) => {
                self.out.push('[');
                self.expr(*e);
                self.out.push(']');
            }
        }
    }

    fn block(&mut self, stmts: &[Stmt]) {
        self.out.push('{');
        self.indent += 1;
        for s in stmts {
            self.line();
            self.stmt(s);
        }
        self.indent -= 1;
        self.line();
        self.out.push('}');
    }

    fn stmt(&mut self, s: &Stmt) {
        match &s.kind {
            StmtKind::Decl(d) => self.declaration(d),
            StmtKind::Expr(e) => {
                self.expr(*e);
                self.out.push(';');
            }
            StmtKind::Empty => self.out.push(';'),
            StmtKind::Compound(b) => self.block(b),
            StmtKind::If { cond, then_, else_ } => {
                self.out.push_str("if (");
                self.expr(*cond);
                self.out.push_str(") ");
                self.stmt(then_);
                if let Some(e) = else_ {
                    self.out.push_str(" else ");
                    self.stmt(e);
                }
            }
            StmtKind::While { cond, body } => {
                self.out.push_str("while (");
                self.condition(cond);
                self.out.push_str(") ");
                self.stmt(body);
            }
            StmtKind::DoWhile { body, cond } => {
                self.out.push_str("do ");
                self.stmt(body);
                self.out.push_str(" while (");
                self.expr(*cond);
                self.out.push_str(");");
            }
            StmtKind::For {
                init,
                cond,
                step,
                body,
            } => {
                self.out.push_str("for (");
                self.stmt(init);
                if let Some(c) = cond {
                    self.out.push(' ');
                    self.condition(c);
                }
                self.out.push(';');
                if let Some(s) = step {
                    self.out.push(' ');
                    self.expr(*s);
                }
                self.out.push_str(") ");
                self.stmt(body);
            }
            StmtKind::Break => self.out.push_str("break;"),
            StmtKind::Continue => self.out.push_str("continue;"),
            StmtKind::Return(None) => self.out.push_str("return;"),
            StmtKind::Return(Some(e)) => {
                self.out.push_str("return ");
                self.expr(*e);
                self.out.push(';');
            }
            StmtKind::Discard => self.out.push_str("discard;"),
        }
    }

    fn condition(&mut self, c: &Condition) {
        match c {
            Condition::Expr(e) => self.expr(*e),
            Condition::Decl { ty, name, init } => {
                self.full_type(ty);
                let _ = write!(self.out, " {} = ", name.name);
                self.expr(*init);
            }
        }
    }

    fn args(&mut self, args: &[ExprId]) {
        self.out.push('(');
        for (i, a) in args.iter().enumerate() {
            if i > 0 {
                self.out.push_str(", ");
            }
            self.expr(*a);
        }
        self.out.push(')');
    }

    fn expr(&mut self, id: ExprId) {
        let Some(e) = self.ast.exprs.get(id.0 as usize) else {
            self.out.push_str("<?>");
            return;
        };
        match e {
            Expr::Ident(n) => self.out.push_str(n),
            Expr::IntLit(v) => {
                let _ = write!(self.out, "{v}");
            }
            Expr::FloatLit(v) => {
                let _ = write!(self.out, "{v:?}");
            }
            Expr::BoolLit(b) => {
                let _ = write!(self.out, "{b}");
            }
            Expr::Unary(op, a) => {
                self.out.push('(');
                let (pre, post) = match op {
                    UnaryOp::Plus => ("+", ""),
                    UnaryOp::Minus => ("-", ""),
                    UnaryOp::Not => ("!", ""),
                    UnaryOp::BitNot => ("~", ""),
                    UnaryOp::PreInc => ("++", ""),
                    UnaryOp::PreDec => ("--", ""),
                    UnaryOp::PostInc => ("", "++"),
                    UnaryOp::PostDec => ("", "--"),
                };
                self.out.push_str(pre);
                self.expr(*a);
                self.out.push_str(post);
                self.out.push(')');
            }
            Expr::Binary(op, a, b) => {
                self.out.push('(');
                self.expr(*a);
                let _ = write!(self.out, " {} ", binary(*op));
                self.expr(*b);
                self.out.push(')');
            }
            Expr::Assign(op, a, b) => {
                self.out.push('(');
                self.expr(*a);
                match op {
                    None => self.out.push_str(" = "),
                    Some(op) => {
                        let _ = write!(self.out, " {}= ", binary(*op));
                    }
                }
                self.expr(*b);
                self.out.push(')');
            }
            Expr::Ternary(c, a, b) => {
                self.out.push('(');
                self.expr(*c);
                self.out.push_str(" ? ");
                self.expr(*a);
                self.out.push_str(" : ");
                self.expr(*b);
                self.out.push(')');
            }
            Expr::Comma(a, b) => {
                self.out.push('(');
                self.expr(*a);
                self.out.push_str(", ");
                self.expr(*b);
                self.out.push(')');
            }
            Expr::Call(callee, args) => {
                match callee {
                    Callee::Name(n) => self.out.push_str(&n.name),
                    Callee::Type(t) => self.type_spec(t),
                }
                self.args(args);
            }
            Expr::Index(a, i) => {
                self.expr(*a);
                self.out.push('[');
                self.expr(*i);
                self.out.push(']');
            }
            Expr::Field(a, f) => {
                self.expr(*a);
                let _ = write!(self.out, ".{}", f.name);
            }
            Expr::Method(a, m, args) => {
                self.expr(*a);
                let _ = write!(self.out, ".{}", m.name);
                self.args(args);
            }
        }
    }
}
