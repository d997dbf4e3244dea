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
//! Constant: `pi`. `abs` has a kink at 0, where dual numbers see one side only; [`kink`]
//! finds the points where that makes the derivatives sam needs fail to exist.
//!
//! There is no limit on nesting depth: the parser ([`parse`](self) module, an
//! operator-precedence parser with its own heap stack) emits a flat postfix program, and
//! folding, evaluation and drop are loops over it, so no input can overflow the stack.
//! An expression is at most [`MAX_EXPRESSION_CHARS`] characters long, checked before it
//! is tokenized, so an absurd value is refused at once and in little memory
//! (docs/input.md, "Limits").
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

pub mod kink;
mod parse;
pub use kink::Kink;
use std::fmt;

/// Longest expression text sam parses, in characters (docs/input.md, "Limits"). Longer
/// texts are refused before tokenizing: parsing costs about 60 bytes of memory per
/// character, so a 50 MB text would need gigabytes before its first error.
pub const MAX_EXPRESSION_CHARS: usize = 100_000;

/// Names an expression may use: parameters (folded to constants) and variables (slots).
pub struct Scope<'a> {
    /// Named parameters and their values.
    pub params: &'a HashMap<String, f64>,
    /// Variable names; the position of a name is its slot in [`Expr::eval`].
    pub vars: &'a [String],
}

/// Why a text is not a valid expression: what ([`ExprErrorKind`]) and where.
#[derive(Debug, Clone, PartialEq)]
pub struct ExprError {
    /// Byte offset in the text where the problem was found.
    pub position: usize,
    /// What is wrong.
    pub kind: ExprErrorKind,
}

impl fmt::Display for ExprError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.kind {
            // The whole text is at fault, not a character of it.
            ExprErrorKind::TooLong { .. } => write!(f, "{}", self.kind),
            _ => write!(f, "{} (at character {})", self.kind, self.position + 1),
        }
    }
}

impl std::error::Error for ExprError {}

/// What is wrong with an expression. Names and numbers quoted back are cut to 40
/// characters (with `…`), so a huge value never floods a message.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ExprErrorKind {
    /// Digits and dots that do not make a number (`1.2.3`).
    #[error("`{text}` is not a number")]
    NotANumber {
        /// The text as written (cut).
        text: String,
    },
    /// A character no expression uses (`$`).
    #[error("unexpected character `{found}`")]
    UnexpectedCharacter {
        /// The character.
        found: char,
    },
    /// The text ends where an operand is needed (`x +`, or an empty text).
    #[error("expression ends too early")]
    EndsTooEarly,
    /// A call of a function sam does not know.
    #[error("unknown function `{name}`")]
    UnknownFunction {
        /// The name (cut).
        name: String,
    },
    /// A token where it cannot stand (`x * * x`, `2 x`, `x)`).
    #[error("unexpected {found}")]
    Unexpected {
        /// What was found.
        found: Found,
    },
    /// A `(` or a function call not closed where it must be.
    #[error("expected `)`, found {found}")]
    ExpectedClose {
        /// What was found instead: a `,` or the end.
        found: Found,
    },
    /// `atan2` called with one argument.
    #[error("expected `,`, found `)` (atan2 takes two arguments)")]
    Atan2NeedsTwoArguments,
    /// A text longer than [`MAX_EXPRESSION_CHARS`].
    #[error(
        "the expression is {chars} characters long; sam reads expressions of at most \
         {MAX_EXPRESSION_CHARS} characters"
    )]
    TooLong {
        /// Its length, characters.
        chars: usize,
    },
    /// A name that is no variable, parameter or constant of the file.
    #[error("undefined name `{name}`")]
    UndefinedName {
        /// The name (cut).
        name: String,
    },
}

/// What a parse error found at its position.
#[derive(Debug, Clone, PartialEq)]
pub enum Found {
    /// A number.
    Number(f64),
    /// A name (cut to 40 characters).
    Name(String),
    /// An operator or punctuation: `+ - * / ^ ( ) ,`.
    Symbol(char),
    /// The end of the text.
    End,
}

impl fmt::Display for Found {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Found::Number(x) => write!(f, "number {x}"),
            Found::Name(n) => write!(f, "name `{n}`"),
            Found::Symbol(c) => write!(f, "`{c}`"),
            Found::End => write!(f, "the end of the expression"),
        }
    }
}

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

/// One instruction of the postfix program an expression compiles to.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Op {
    /// Push a number.
    Const(f64),
    /// Push the variable in this slot.
    Var(usize),
    /// Negate the top.
    Neg,
    /// Replace the top two (a, b) by a + b.
    Add,
    /// a − b.
    Sub,
    /// a·b.
    Mul,
    /// a / b.
    Div,
    /// Top to a constant integer power.
    PowI(i32),
    /// Top to a constant real power.
    PowF(f64),
    /// a^b.
    Pow,
    /// A one-argument function of the top.
    Call(Func),
    /// atan2(a, b).
    Atan2,
}

/// Operand-stack depth up to which evaluation needs no allocation.
const SMALL_STACK: usize = 16;

/// A parsed expression, ready to evaluate over `f64` or dual numbers.
///
/// It is stored as a flat postfix program, not a tree: parsing, folding, evaluation and
/// dropping are all loops, so an expression of any nesting depth is safe (sam sets no
/// depth limit; the only cost of a deep expression is its length, which is capped at
/// [`MAX_EXPRESSION_CHARS`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Expr {
    ops: Vec<Op>,
    /// Largest number of operands on the stack while evaluating.
    max_stack: usize,
    /// The calls of functions with a kink (`abs`), for [`Expr::kink`]; empty for most
    /// expressions.
    kinks: Vec<KinkSite>,
}

/// A call of a function with a kink in the program: the op that applies it and the text
/// it was written as (for messages).
#[derive(Debug, Clone, PartialEq)]
struct KinkSite {
    /// Index of its [`Op::Call`] in the program.
    op: usize,
    /// The call as written, e.g. `abs(x - y)` (compacted to one short line).
    call: String,
    /// Its argument as written, e.g. `x - y`.
    argument: String,
}

impl Expr {
    /// The expression that is the constant `value`.
    pub fn constant(value: f64) -> Self {
        Expr::from_ops(vec![Op::Const(value)], Vec::new())
    }

    /// Parses `text`, resolving names against `scope`.
    pub fn parse(text: &str, scope: &Scope<'_>) -> Result<Self, ExprError> {
        parse::parse(text, scope)
    }

    /// A program known to be well formed (each op finds its operands; one value remains).
    fn from_ops(ops: Vec<Op>, kinks: Vec<KinkSite>) -> Self {
        let mut depth = 0usize;
        let mut max_stack = 0usize;
        for op in &ops {
            match op {
                Op::Const(_) | Op::Var(_) => depth += 1,
                Op::Add | Op::Sub | Op::Mul | Op::Div | Op::Pow | Op::Atan2 => {
                    depth = depth.saturating_sub(1)
                }
                Op::Neg | Op::PowI(_) | Op::PowF(_) | Op::Call(_) => {}
            }
            max_stack = max_stack.max(depth);
        }
        Expr {
            ops,
            max_stack,
            kinks,
        }
    }

    /// The value at `vars` (indexed by slot), over any dual-number type.
    ///
    /// # Panics
    /// If `vars` is shorter than the scope the expression was parsed in; the checked model
    /// always passes full slices.
    pub fn eval<T: DualNum<Primitive = f64> + Copy>(&self, vars: &[T]) -> T {
        self.eval_with(vars, |_, x: T| x.abs())
    }

    /// [`Expr::eval`] with `abs(x)` computed as `abs(k, x)`, `k` the index of its op (the
    /// kink analysis evaluates one-sided derivatives this way).
    fn eval_with<T, A>(&self, vars: &[T], abs: A) -> T
    where
        T: DualNum<Primitive = f64> + Copy,
        A: FnMut(usize, T) -> T,
    {
        // Most expressions need a few slots: a short stack costs less to set up.
        if self.max_stack <= 4 {
            let mut stack = [T::from(0.0); 4];
            run(&self.ops, vars, &mut stack, abs)
        } else if self.max_stack <= SMALL_STACK {
            let mut stack = [T::from(0.0); SMALL_STACK];
            run(&self.ops, vars, &mut stack, abs)
        } else {
            let mut stack = vec![T::from(0.0); self.max_stack];
            run(&self.ops, vars, &mut stack, abs)
        }
    }

    /// The value if the expression uses no variable.
    pub fn as_constant(&self) -> Option<f64> {
        match self.ops.as_slice() {
            [Op::Const(c)] => Some(*c),
            _ => None,
        }
    }

    /// The slots of the variables the expression uses.
    pub fn vars_used(&self) -> BTreeSet<usize> {
        self.ops
            .iter()
            .filter_map(|op| match op {
                Op::Var(i) => Some(*i),
                _ => None,
            })
            .collect()
    }
}

/// Runs a postfix program on an operand stack at least `max_stack` long; `abs(k, x)`
/// computes |x| for the op at index k.
fn run<T, A>(ops: &[Op], v: &[T], stack: &mut [T], mut abs: A) -> T
where
    T: DualNum<Primitive = f64> + Copy,
    A: FnMut(usize, T) -> T,
{
    let mut sp = 0;
    for (k, op) in ops.iter().enumerate() {
        match *op {
            Op::Const(c) => {
                stack[sp] = T::from(c);
                sp += 1;
            }
            Op::Var(i) => {
                stack[sp] = v[i];
                sp += 1;
            }
            Op::Neg => stack[sp - 1] = -stack[sp - 1],
            Op::PowI(n) => stack[sp - 1] = stack[sp - 1].powi(n),
            Op::PowF(p) => stack[sp - 1] = stack[sp - 1].powf(p),
            Op::Call(Func::Abs) => stack[sp - 1] = abs(k, stack[sp - 1]),
            Op::Call(f) => stack[sp - 1] = f.apply(stack[sp - 1]),
            Op::Add | Op::Sub | Op::Mul | Op::Div | Op::Pow | Op::Atan2 => {
                sp -= 1;
                let (a, b) = (stack[sp - 1], stack[sp]);
                stack[sp - 1] = match *op {
                    Op::Add => a + b,
                    Op::Sub => a - b,
                    Op::Mul => a * b,
                    Op::Div => a / b,
                    Op::Pow => a.powd(b),
                    _ => a.atan2(b),
                };
            }
        }
    }
    stack[0]
}

/// `text` as one short line for a message: its first line, cut to `max_chars` characters,
/// with `…` where anything was left out. Error messages quote user input through this, so
/// a huge or multi-line value never floods the terminal.
pub fn one_line(text: &str, max_chars: usize) -> String {
    let first = text.lines().next().unwrap_or("");
    let cut = first.char_indices().nth(max_chars).map(|(i, _)| i);
    match cut {
        Some(i) => format!("{}…", &first[..i]),
        None if first.len() < text.trim_end().len() => format!("{first}…"),
        None => first.to_string(),
    }
}

/// The part of `text` around byte `position`, as one short line for a message: the whole
/// text if it is short and on one line, else about 30 characters either side of the
/// position, marked with `…` where cut.
pub fn excerpt(text: &str, position: usize) -> String {
    const SIDE: usize = 30;
    if text.len() <= 2 * SIDE && !text.contains('\n') {
        return text.to_string();
    }
    let mut at = position.min(text.len());
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    let before: Vec<(usize, char)> = text[..at].char_indices().rev().take(SIDE).collect();
    let start = before.last().map_or(at, |(i, _)| *i);
    let end = text[at..]
        .char_indices()
        .nth(SIDE)
        .map_or(text.len(), |(i, _)| at + i);
    let mut out = String::new();
    if start > 0 {
        out.push('…');
    }
    out.extend(
        text[start..end]
            .chars()
            .map(|c| if c.is_control() { ' ' } else { c }),
    );
    if end < text.len() {
        out.push('…');
    }
    out
}

/// The names an expression text refers to (parameters, variables and functions), in
/// order of appearance; empty if the text is not made of valid tokens.
pub fn names_in(text: &str) -> Vec<String> {
    parse::names(text)
}

#[cfg(test)]
mod tests;
