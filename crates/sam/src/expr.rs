//! Math expressions written in input files: parsed once, evaluated generically.
//!
//! A system file gives positions g^R(q), rotation angles, the potential V(q) and the
//! dissipation D_r(q, q̇) as text such as `"m_P*a^2 + sigma*x^2/2"`. This module parses such
//! text into a tree whose leaves are constants (numbers and named parameters, folded at
//! parse time) and variables (internal coordinates and their rates, addressed by slot).
//! The tree is evaluated over any [`DualNum`] type, so the same expression yields a value
//! (`f64`) or a value with first and second derivatives (`HyperDual64`): sam never asks
//! the user to differentiate by hand.
//!
//! Grammar (usual precedence, `^` right-associative and binding tighter than unary minus,
//! so `-x^2` is `-(x^2)`):
//!
//! ```text
//! expr  := term (('+' | '-') term)*
//! term  := unary (('*' | '/') unary)*
//! unary := ('-' | '+') unary | power
//! power := atom ('^' unary)?
//! atom  := number | name | name '(' expr (',' expr)* ')' | '(' expr ')'
//! ```
//!
//! Functions: `sin cos tan asin acos atan atan2 sinh cosh tanh sqrt exp ln log10 abs`.
//! Constant: `pi`.
//!
//! ```
//! use sam::expr::{Expr, Scope};
//! let params = [("a".to_string(), 2.0)].into_iter().collect();
//! let vars = vec!["x".to_string()];
//! let e = Expr::parse("a*x^2 + sin(pi/2)", &Scope { params: &params, vars: &vars }).unwrap();
//! assert_eq!(e.eval(&[3.0_f64]), 19.0);
//! ```

use num_dual::DualNum;
use std::collections::{BTreeSet, HashMap};
use std::fmt;

/// Names an expression may use: parameters (folded to constants) and variables (slots).
pub struct Scope<'a> {
    /// Named parameters and their values.
    pub params: &'a HashMap<String, f64>,
    /// Variable names; the position of a name is its slot in [`Expr::eval`].
    pub vars: &'a [String],
}

/// Why a text is not a valid expression.
#[derive(Debug, Clone, PartialEq)]
pub struct ExprError {
    /// Byte offset in the text where the problem was found.
    pub position: usize,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for ExprError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} (at character {})", self.message, self.position + 1)
    }
}

impl std::error::Error for ExprError {}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Func {
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan,
    Sinh,
    Cosh,
    Tanh,
    Sqrt,
    Exp,
    Ln,
    Log10,
    Abs,
}

/// Whether `name` is reserved by the expression language (a function or the constant
/// `pi`), so that no parameter or coordinate may take it.
pub fn is_reserved(name: &str) -> bool {
    name == "pi" || name == "atan2" || Func::from_name(name).is_some()
}

impl Func {
    fn from_name(name: &str) -> Option<Self> {
        Some(match name {
            "sin" => Func::Sin,
            "cos" => Func::Cos,
            "tan" => Func::Tan,
            "asin" => Func::Asin,
            "acos" => Func::Acos,
            "atan" => Func::Atan,
            "sinh" => Func::Sinh,
            "cosh" => Func::Cosh,
            "tanh" => Func::Tanh,
            "sqrt" => Func::Sqrt,
            "exp" => Func::Exp,
            "ln" => Func::Ln,
            "log10" => Func::Log10,
            "abs" => Func::Abs,
            _ => return None,
        })
    }

    fn apply<T: DualNum<Primitive = f64> + Copy>(self, x: T) -> T {
        match self {
            Func::Sin => x.sin(),
            Func::Cos => x.cos(),
            Func::Tan => x.tan(),
            Func::Asin => x.asin(),
            Func::Acos => x.acos(),
            Func::Atan => x.atan(),
            Func::Sinh => x.sinh(),
            Func::Cosh => x.cosh(),
            Func::Tanh => x.tanh(),
            Func::Sqrt => x.sqrt(),
            Func::Exp => x.exp(),
            Func::Ln => x.ln(),
            Func::Log10 => x.log10(),
            Func::Abs => x.abs(),
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
enum Node {
    Const(f64),
    Var(usize),
    Neg(Box<Node>),
    Add(Box<Node>, Box<Node>),
    Sub(Box<Node>, Box<Node>),
    Mul(Box<Node>, Box<Node>),
    Div(Box<Node>, Box<Node>),
    PowI(Box<Node>, i32),
    PowF(Box<Node>, f64),
    Pow(Box<Node>, Box<Node>),
    Call(Func, Box<Node>),
    Atan2(Box<Node>, Box<Node>),
}

/// A parsed expression, ready to evaluate over `f64` or dual numbers.
#[derive(Debug, Clone, PartialEq)]
pub struct Expr {
    root: Node,
}

impl Expr {
    /// The expression that is the constant `value`.
    pub fn constant(value: f64) -> Self {
        Expr {
            root: Node::Const(value),
        }
    }

    /// Parses `text`, resolving names against `scope`.
    pub fn parse(text: &str, scope: &Scope<'_>) -> Result<Self, ExprError> {
        let tokens = tokenize(text)?;
        let mut parser = Parser {
            tokens,
            pos: 0,
            scope,
            end: text.len(),
        };
        let root = parser.expr()?;
        if let Some(tok) = parser.tokens.get(parser.pos) {
            return Err(ExprError {
                position: tok.pos,
                message: format!("unexpected {}", tok.kind.describe()),
            });
        }
        Ok(Expr { root: fold(root) })
    }

    /// The value at `vars` (indexed by slot), over any dual-number type.
    ///
    /// # Panics
    /// If `vars` is shorter than the scope the expression was parsed in; the checked model
    /// always passes full slices.
    pub fn eval<T: DualNum<Primitive = f64> + Copy>(&self, vars: &[T]) -> T {
        eval_node(&self.root, vars)
    }

    /// The value if the expression uses no variable.
    pub fn as_constant(&self) -> Option<f64> {
        match self.root {
            Node::Const(c) => Some(c),
            _ => None,
        }
    }

    /// The slots of the variables the expression uses.
    pub fn vars_used(&self) -> BTreeSet<usize> {
        let mut set = BTreeSet::new();
        collect_vars(&self.root, &mut set);
        set
    }
}

fn eval_node<T: DualNum<Primitive = f64> + Copy>(node: &Node, v: &[T]) -> T {
    match node {
        Node::Const(c) => T::from(*c),
        Node::Var(i) => v[*i],
        Node::Neg(a) => -eval_node(a, v),
        Node::Add(a, b) => eval_node(a, v) + eval_node(b, v),
        Node::Sub(a, b) => eval_node(a, v) - eval_node(b, v),
        Node::Mul(a, b) => eval_node(a, v) * eval_node(b, v),
        Node::Div(a, b) => eval_node(a, v) / eval_node(b, v),
        Node::PowI(a, n) => eval_node(a, v).powi(*n),
        Node::PowF(a, p) => eval_node(a, v).powf(*p),
        Node::Pow(a, b) => eval_node(a, v).powd(eval_node(b, v)),
        Node::Call(f, a) => f.apply(eval_node(a, v)),
        Node::Atan2(a, b) => eval_node(a, v).atan2(eval_node(b, v)),
    }
}

fn collect_vars(node: &Node, set: &mut BTreeSet<usize>) {
    match node {
        Node::Const(_) => {}
        Node::Var(i) => {
            set.insert(*i);
        }
        Node::Neg(a) | Node::PowI(a, _) | Node::PowF(a, _) | Node::Call(_, a) => {
            collect_vars(a, set)
        }
        Node::Add(a, b)
        | Node::Sub(a, b)
        | Node::Mul(a, b)
        | Node::Div(a, b)
        | Node::Pow(a, b)
        | Node::Atan2(a, b) => {
            collect_vars(a, set);
            collect_vars(b, set);
        }
    }
}

/// Folds constant sub-trees and turns constant exponents into `powi`/`powf`.
fn fold(node: Node) -> Node {
    use Node::*;
    let c = |n: &Node| match n {
        Const(x) => Some(*x),
        _ => None,
    };
    match node {
        Neg(a) => {
            let a = fold(*a);
            match c(&a) {
                Some(x) => Const(-x),
                None => Neg(Box::new(a)),
            }
        }
        Add(a, b) => bin(fold(*a), fold(*b), |x, y| x + y, Add),
        Sub(a, b) => bin(fold(*a), fold(*b), |x, y| x - y, Sub),
        Mul(a, b) => bin(fold(*a), fold(*b), |x, y| x * y, Mul),
        Div(a, b) => bin(fold(*a), fold(*b), |x, y| x / y, Div),
        Atan2(a, b) => bin(fold(*a), fold(*b), f64::atan2, Atan2),
        Pow(a, b) => {
            let (a, b) = (fold(*a), fold(*b));
            match (c(&a), c(&b)) {
                (Some(x), Some(y)) => Const(x.powf(y)),
                (None, Some(y)) if y.fract() == 0.0 && y.abs() < 1e6 => PowI(Box::new(a), y as i32),
                (None, Some(y)) => PowF(Box::new(a), y),
                _ => Pow(Box::new(a), Box::new(b)),
            }
        }
        Call(f, a) => {
            let a = fold(*a);
            match c(&a) {
                Some(x) => Const(f.apply(x)),
                None => Call(f, Box::new(a)),
            }
        }
        other => other,
    }
}

fn bin(a: Node, b: Node, f: fn(f64, f64) -> f64, make: fn(Box<Node>, Box<Node>) -> Node) -> Node {
    match (&a, &b) {
        (Node::Const(x), Node::Const(y)) => Node::Const(f(*x, *y)),
        _ => make(Box::new(a), Box::new(b)),
    }
}

#[derive(Debug, Clone, PartialEq)]
enum TokKind {
    Num(f64),
    Name(String),
    Op(char),
}

impl TokKind {
    fn describe(&self) -> String {
        match self {
            TokKind::Num(x) => format!("number {x}"),
            TokKind::Name(n) => format!("name `{n}`"),
            TokKind::Op(c) => format!("`{c}`"),
        }
    }
}

#[derive(Debug, Clone)]
struct Tok {
    kind: TokKind,
    pos: usize,
}

fn tokenize(text: &str) -> Result<Vec<Tok>, ExprError> {
    let bytes = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let ch = bytes[i] as char;
        if ch.is_ascii_whitespace() {
            i += 1;
        } else if ch.is_ascii_digit() || ch == '.' {
            let start = i;
            while i < bytes.len() && (bytes[i].is_ascii_digit() || bytes[i] == b'.') {
                i += 1;
            }
            if i < bytes.len() && (bytes[i] == b'e' || bytes[i] == b'E') {
                let mut j = i + 1;
                if j < bytes.len() && (bytes[j] == b'+' || bytes[j] == b'-') {
                    j += 1;
                }
                if j < bytes.len() && bytes[j].is_ascii_digit() {
                    i = j;
                    while i < bytes.len() && bytes[i].is_ascii_digit() {
                        i += 1;
                    }
                }
            }
            let s = &text[start..i];
            let value = s.parse::<f64>().map_err(|_| ExprError {
                position: start,
                message: format!("`{s}` is not a number"),
            })?;
            out.push(Tok {
                kind: TokKind::Num(value),
                pos: start,
            });
        } else if ch.is_ascii_alphabetic() || ch == '_' {
            let start = i;
            while i < bytes.len() && (bytes[i].is_ascii_alphanumeric() || bytes[i] == b'_') {
                i += 1;
            }
            out.push(Tok {
                kind: TokKind::Name(text[start..i].to_string()),
                pos: start,
            });
        } else if "+-*/^(),".contains(ch) {
            out.push(Tok {
                kind: TokKind::Op(ch),
                pos: i,
            });
            i += 1;
        } else {
            let c = text[i..].chars().next().unwrap_or('?');
            return Err(ExprError {
                position: i,
                message: format!("unexpected character `{c}`"),
            });
        }
    }
    Ok(out)
}

struct Parser<'s, 'a> {
    tokens: Vec<Tok>,
    pos: usize,
    scope: &'s Scope<'a>,
    end: usize,
}

impl Parser<'_, '_> {
    fn peek_op(&self) -> Option<char> {
        match self.tokens.get(self.pos) {
            Some(Tok {
                kind: TokKind::Op(c),
                ..
            }) => Some(*c),
            _ => None,
        }
    }

    fn here(&self) -> usize {
        self.tokens.get(self.pos).map_or(self.end, |t| t.pos)
    }

    fn expect(&mut self, op: char) -> Result<(), ExprError> {
        if self.peek_op() == Some(op) {
            self.pos += 1;
            Ok(())
        } else {
            let found = self
                .tokens
                .get(self.pos)
                .map_or("the end of the expression".to_string(), |t| {
                    t.kind.describe()
                });
            Err(ExprError {
                position: self.here(),
                message: format!("expected `{op}`, found {found}"),
            })
        }
    }

    fn expr(&mut self) -> Result<Node, ExprError> {
        let mut lhs = self.term()?;
        while let Some(op @ ('+' | '-')) = self.peek_op() {
            self.pos += 1;
            let rhs = self.term()?;
            lhs = if op == '+' {
                Node::Add(Box::new(lhs), Box::new(rhs))
            } else {
                Node::Sub(Box::new(lhs), Box::new(rhs))
            };
        }
        Ok(lhs)
    }

    fn term(&mut self) -> Result<Node, ExprError> {
        let mut lhs = self.unary()?;
        while let Some(op @ ('*' | '/')) = self.peek_op() {
            self.pos += 1;
            let rhs = self.unary()?;
            lhs = if op == '*' {
                Node::Mul(Box::new(lhs), Box::new(rhs))
            } else {
                Node::Div(Box::new(lhs), Box::new(rhs))
            };
        }
        Ok(lhs)
    }

    fn unary(&mut self) -> Result<Node, ExprError> {
        match self.peek_op() {
            Some('-') => {
                self.pos += 1;
                Ok(Node::Neg(Box::new(self.unary()?)))
            }
            Some('+') => {
                self.pos += 1;
                self.unary()
            }
            _ => self.power(),
        }
    }

    fn power(&mut self) -> Result<Node, ExprError> {
        let base = self.atom()?;
        if self.peek_op() == Some('^') {
            self.pos += 1;
            let exponent = self.unary()?;
            return Ok(Node::Pow(Box::new(base), Box::new(exponent)));
        }
        Ok(base)
    }

    fn atom(&mut self) -> Result<Node, ExprError> {
        let Some(tok) = self.tokens.get(self.pos).cloned() else {
            return Err(ExprError {
                position: self.end,
                message: "expression ends too early".to_string(),
            });
        };
        self.pos += 1;
        match tok.kind {
            TokKind::Num(x) => Ok(Node::Const(x)),
            TokKind::Op('(') => {
                let inner = self.expr()?;
                self.expect(')')?;
                Ok(inner)
            }
            TokKind::Op(c) => Err(ExprError {
                position: tok.pos,
                message: format!("unexpected `{c}`"),
            }),
            TokKind::Name(name) => {
                if self.peek_op() == Some('(') {
                    self.pos += 1;
                    let first = self.expr()?;
                    if name == "atan2" {
                        self.expect(',')?;
                        let second = self.expr()?;
                        self.expect(')')?;
                        return Ok(Node::Atan2(Box::new(first), Box::new(second)));
                    }
                    self.expect(')')?;
                    return match Func::from_name(&name) {
                        Some(f) => Ok(Node::Call(f, Box::new(first))),
                        None => Err(ExprError {
                            position: tok.pos,
                            message: format!("unknown function `{name}`"),
                        }),
                    };
                }
                if let Some(slot) = self.scope.vars.iter().position(|v| *v == name) {
                    Ok(Node::Var(slot))
                } else if let Some(value) = self.scope.params.get(&name) {
                    Ok(Node::Const(*value))
                } else if name == "pi" {
                    Ok(Node::Const(std::f64::consts::PI))
                } else {
                    Err(ExprError {
                        position: tok.pos,
                        message: format!("undefined name `{name}`"),
                    })
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_dual::HyperDual64;

    fn parse(text: &str, params: &[(&str, f64)], vars: &[&str]) -> Result<Expr, ExprError> {
        let params: HashMap<String, f64> =
            params.iter().map(|(k, v)| (k.to_string(), *v)).collect();
        let vars: Vec<String> = vars.iter().map(|v| v.to_string()).collect();
        Expr::parse(
            text,
            &Scope {
                params: &params,
                vars: &vars,
            },
        )
    }

    #[test]
    fn precedence_and_associativity() {
        let e = parse("-x^2 + 2*3 - 4/2/2 + 2^3^2", &[], &["x"]).unwrap();
        assert_eq!(e.eval(&[3.0_f64]), -9.0 + 6.0 - 1.0 + 512.0);
        let e = parse("(1+x)*(1-x)", &[], &["x"]).unwrap();
        assert_eq!(e.eval(&[0.5_f64]), 0.75);
        let e = parse("2^-1 + 1e-3*1E3 + .5", &[], &[]).unwrap();
        assert_eq!(e.as_constant(), Some(2.0));
    }

    #[test]
    fn parameters_fold_to_constants() {
        let e = parse(
            "m*(L2^2+L3^2)/12",
            &[("m", 12.0), ("L2", 1.0), ("L3", 2.0)],
            &[],
        )
        .unwrap();
        assert_eq!(e.as_constant(), Some(5.0));
        assert!(e.vars_used().is_empty());
    }

    #[test]
    fn derivatives_by_hyperdual() {
        // f = sin(x)*y^2: f_x = cos(x) y², f_y = 2 sin(x) y, f_xy = 2 cos(x) y
        let e = parse("sin(x)*y^2", &[], &["x", "y"]).unwrap();
        let (x, y) = (0.3_f64, 1.7_f64);
        let v = e.eval(&[
            HyperDual64::new(x, 1.0, 0.0, 0.0),
            HyperDual64::new(y, 0.0, 1.0, 0.0),
        ]);
        assert!((v.re - x.sin() * y * y).abs() < 1e-15);
        assert!((v.eps1 - x.cos() * y * y).abs() < 1e-14);
        assert!((v.eps2 - 2.0 * x.sin() * y).abs() < 1e-14);
        assert!((v.eps1eps2 - 2.0 * x.cos() * y).abs() < 1e-14);
        assert_eq!(e.vars_used().into_iter().collect::<Vec<_>>(), vec![0, 1]);
    }

    #[test]
    fn errors_say_what_and_where() {
        let err = parse("a*x + b", &[("a", 1.0)], &["x"]).unwrap_err();
        assert_eq!(err.message, "undefined name `b`");
        assert_eq!(err.position, 6);
        assert!(parse("2*(x", &[], &["x"])
            .unwrap_err()
            .message
            .contains("expected `)`"));
        assert!(parse("foo(x)", &[], &["x"])
            .unwrap_err()
            .message
            .contains("unknown function"));
        assert!(parse("x $ 2", &[], &["x"])
            .unwrap_err()
            .message
            .contains("unexpected character"));
        assert!(parse("", &[], &[])
            .unwrap_err()
            .message
            .contains("ends too early"));
        assert!(parse("x x", &[], &["x"])
            .unwrap_err()
            .message
            .contains("unexpected"));
    }

    #[test]
    fn functions_evaluate() {
        let e = parse(
            "sqrt(exp(ln(4))) + atan2(1, 1)*4/pi + abs(-2) + cos(0)",
            &[],
            &[],
        )
        .unwrap();
        assert!((e.as_constant().unwrap() - 6.0).abs() < 1e-14);
    }
}
