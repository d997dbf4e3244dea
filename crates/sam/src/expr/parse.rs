//! Text to program: a tokenizer and an operator-precedence (shunting-yard) parser.
//!
//! The parser keeps its pending operators on a heap stack rather than the call stack, so
//! no input, however deeply nested (`((((…))))`, `-----x`, `sin(sin(sin(…)))`), can
//! exhaust the thread's stack. It emits the postfix program of [`super::Expr`] directly,
//! folding constant sub-expressions as it goes (a constant operand is always a single
//! [`Op::Const`] at the end of the program, so folding looks at the last one or two ops).

use super::{
    Expr, ExprError, ExprErrorKind as Kind, Found, Func, KinkSite, Op, Scope, MAX_EXPRESSION_CHARS,
};

/// Longest name or number quoted back in a message, in characters.
const QUOTE_MAX_CHARS: usize = 40;

#[derive(Debug, Clone, PartialEq)]
enum TokKind {
    Num(f64),
    Name(String),
    Op(char),
}

impl TokKind {
    fn found(&self) -> Found {
        match self {
            TokKind::Num(x) => Found::Number(*x),
            TokKind::Name(n) => Found::Name(quote(n)),
            TokKind::Op(c) => Found::Symbol(*c),
        }
    }
}

fn error(position: usize, kind: Kind) -> ExprError {
    ExprError { position, kind }
}

/// `text` cut to [`QUOTE_MAX_CHARS`] characters, with `…` if it was longer.
fn quote(text: &str) -> String {
    match text.char_indices().nth(QUOTE_MAX_CHARS) {
        Some((cut, _)) => format!("{}…", &text[..cut]),
        None => text.to_string(),
    }
}

#[derive(Debug, Clone)]
struct Tok {
    kind: TokKind,
    pos: usize,
}

fn tokenize(text: &str) -> Result<Vec<Tok>, ExprError> {
    // The cap comes first, before any token is made: a huge text costs one length check.
    if text.len() > MAX_EXPRESSION_CHARS {
        let chars = text.chars().count();
        if chars > MAX_EXPRESSION_CHARS {
            return Err(error(0, Kind::TooLong { chars }));
        }
    }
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
            let value = s
                .parse::<f64>()
                .map_err(|_| error(start, Kind::NotANumber { text: quote(s) }))?;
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
            return Err(error(i, Kind::UnexpectedCharacter { found: c }));
        }
    }
    Ok(out)
}

/// The names among the tokens of `text` (empty if it does not tokenize).
pub(super) fn names(text: &str) -> Vec<String> {
    tokenize(text)
        .map(|toks| {
            toks.into_iter()
                .filter_map(|t| match t.kind {
                    TokKind::Name(n) => Some(n),
                    _ => None,
                })
                .collect()
        })
        .unwrap_or_default()
}

/// An operator waiting on the parser's stack.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Pending {
    /// Binary `+ - * / ^`.
    Binary(char),
    /// Prefix minus.
    Neg,
    /// An opening parenthesis: grouping, or the argument list of a function (with the
    /// number of arguments seen so far and the position of the function's name).
    Open {
        call: Option<(Call, usize)>,
        args: usize,
    },
}

/// A function applied to an argument list.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Call {
    One(Func),
    Atan2,
}

impl Pending {
    /// Binding strength; prefix minus binds looser than `^` (so `-x^2` is `-(x^2)`).
    fn precedence(self) -> u8 {
        match self {
            Pending::Binary('+' | '-') => 1,
            Pending::Binary('*' | '/') => 2,
            Pending::Neg => 3,
            Pending::Binary(_) => 4,
            Pending::Open { .. } => 0,
        }
    }
}

/// The postfix program under construction, with folding on emission.
#[derive(Default)]
struct Program {
    ops: Vec<Op>,
    /// The `abs` calls left in the program (not folded to a constant).
    kinks: Vec<KinkSite>,
}

impl Program {
    fn last_const(&self, back: usize) -> Option<f64> {
        let k = self.ops.len().checked_sub(back + 1)?;
        match self.ops[k] {
            Op::Const(x) => Some(x),
            _ => None,
        }
    }

    fn push(&mut self, op: Op) {
        self.ops.push(op);
    }

    /// Applies a one-argument operation `op` (which computes `f`) to the last operand.
    fn unary(&mut self, op: Op, f: impl Fn(f64) -> f64) {
        if let Some(x) = self.last_const(0) {
            self.ops.pop();
            self.ops.push(Op::Const(f(x)));
        } else {
            self.ops.push(op);
        }
    }

    /// Applies a two-argument operation `op` (which computes `f`) to the last two operands.
    fn binary(&mut self, op: Op, f: impl Fn(f64, f64) -> f64) {
        let (a, b) = (self.last_const(1), self.last_const(0));
        // A constant right operand is exactly the last op; a constant left operand is then
        // exactly the op before it (every constant sub-tree was folded to one op).
        if let (Some(x), Some(y)) = (a, b) {
            self.ops.truncate(self.ops.len() - 2);
            self.ops.push(Op::Const(f(x, y)));
            return;
        }
        if let (Op::Pow, Some(y)) = (op, b) {
            // A constant exponent: integer powers by repeated multiplication.
            self.ops.pop();
            if y.fract() == 0.0 && y.abs() < 1e6 {
                self.ops.push(Op::PowI(y as i32));
            } else {
                self.ops.push(Op::PowF(y));
            }
            return;
        }
        self.ops.push(op);
    }

    fn emit(&mut self, p: Pending) {
        match p {
            Pending::Binary('+') => self.binary(Op::Add, |x, y| x + y),
            Pending::Binary('-') => self.binary(Op::Sub, |x, y| x - y),
            Pending::Binary('*') => self.binary(Op::Mul, |x, y| x * y),
            Pending::Binary('/') => self.binary(Op::Div, |x, y| x / y),
            Pending::Binary(_) => self.binary(Op::Pow, f64::powf),
            Pending::Neg => self.unary(Op::Neg, |x| -x),
            Pending::Open { .. } => {}
        }
    }
}

fn end_error(end: usize) -> ExprError {
    error(end, Kind::EndsTooEarly)
}

/// Parses `text` against `scope` into a folded postfix program.
pub(super) fn parse(text: &str, scope: &Scope<'_>) -> Result<Expr, ExprError> {
    let tokens = tokenize(text)?;
    let end = text.len();
    let mut out = Program::default();
    let mut stack: Vec<Pending> = Vec::new();
    // true: an operand (number, name, `(`, prefix sign) is expected next.
    let mut want_operand = true;
    let mut k = 0;
    while k < tokens.len() {
        let tok = &tokens[k];
        k += 1;
        if want_operand {
            match &tok.kind {
                TokKind::Num(x) => {
                    out.push(Op::Const(*x));
                    want_operand = false;
                }
                TokKind::Name(name) => {
                    let is_call = matches!(
                        tokens.get(k),
                        Some(Tok {
                            kind: TokKind::Op('('),
                            ..
                        })
                    );
                    if is_call {
                        k += 1;
                        let call = if name == "atan2" {
                            Call::Atan2
                        } else {
                            match Func::from_name(name) {
                                Some(f) => Call::One(f),
                                None => {
                                    return Err(error(
                                        tok.pos,
                                        Kind::UnknownFunction { name: quote(name) },
                                    ))
                                }
                            }
                        };
                        stack.push(Pending::Open {
                            call: Some((call, tok.pos)),
                            args: 1,
                        });
                    } else {
                        out.push(resolve(name, tok.pos, scope)?);
                        want_operand = false;
                    }
                }
                TokKind::Op('(') => stack.push(Pending::Open {
                    call: None,
                    args: 1,
                }),
                TokKind::Op('-') => stack.push(Pending::Neg),
                TokKind::Op('+') => {}
                TokKind::Op(c) => {
                    return Err(error(
                        tok.pos,
                        Kind::Unexpected {
                            found: Found::Symbol(*c),
                        },
                    ))
                }
            }
            continue;
        }
        match &tok.kind {
            TokKind::Op(c @ ('+' | '-' | '*' | '/' | '^')) => {
                let op = Pending::Binary(*c);
                let right_assoc = *c == '^';
                while let Some(&top) = stack.last() {
                    let pops = if right_assoc {
                        top.precedence() > op.precedence()
                    } else {
                        top.precedence() >= op.precedence()
                    };
                    if !pops || matches!(top, Pending::Open { .. }) {
                        break;
                    }
                    stack.pop();
                    out.emit(top);
                }
                stack.push(op);
                want_operand = true;
            }
            TokKind::Op(',') => {
                pop_to_open(&mut stack, &mut out);
                match stack.last_mut() {
                    Some(Pending::Open {
                        call: Some((Call::Atan2, _)),
                        args,
                    }) if *args == 1 => {
                        *args = 2;
                        want_operand = true;
                    }
                    Some(Pending::Open { call: None, .. }) | None => {
                        return Err(error(
                            tok.pos,
                            Kind::Unexpected {
                                found: Found::Symbol(','),
                            },
                        ))
                    }
                    Some(_) => {
                        return Err(error(
                            tok.pos,
                            Kind::ExpectedClose {
                                found: Found::Symbol(','),
                            },
                        ))
                    }
                }
            }
            TokKind::Op(')') => {
                pop_to_open(&mut stack, &mut out);
                match stack.pop() {
                    Some(Pending::Open { call: None, .. }) => {}
                    Some(Pending::Open {
                        call: Some((Call::One(f), name_pos)),
                        ..
                    }) => {
                        out.unary(Op::Call(f), |x| f.apply(x));
                        if f == Func::Abs && out.ops.last() == Some(&Op::Call(f)) {
                            out.kinks
                                .push(kink_site(text, out.ops.len() - 1, name_pos, tok.pos));
                        }
                    }
                    Some(Pending::Open {
                        call: Some((Call::Atan2, _)),
                        args,
                    }) => {
                        if args != 2 {
                            return Err(error(tok.pos, Kind::Atan2NeedsTwoArguments));
                        }
                        out.binary(Op::Atan2, f64::atan2);
                    }
                    _ => {
                        return Err(error(
                            tok.pos,
                            Kind::Unexpected {
                                found: Found::Symbol(')'),
                            },
                        ))
                    }
                }
            }
            other => {
                return Err(error(
                    tok.pos,
                    Kind::Unexpected {
                        found: other.found(),
                    },
                ))
            }
        }
    }
    if want_operand {
        return Err(end_error(end));
    }
    while let Some(top) = stack.pop() {
        if let Pending::Open { .. } = top {
            return Err(error(end, Kind::ExpectedClose { found: Found::End }));
        }
        out.emit(top);
    }
    Ok(Expr::from_ops(out.ops, out.kinks))
}

/// Longest call or argument text a [`KinkSite`] keeps, in characters.
const SITE_MAX_CHARS: usize = 60;

/// The call of a kinked function at op `op`, written from byte `name_pos` (its name) to
/// byte `close_pos` (its `)`).
fn kink_site(text: &str, op: usize, name_pos: usize, close_pos: usize) -> KinkSite {
    let call = &text[name_pos..=close_pos];
    let open = call.find('(').map_or(close_pos, |i| name_pos + i);
    KinkSite {
        op,
        call: compact(call),
        argument: compact(&text[(open + 1).min(close_pos)..close_pos]),
    }
}

/// `text` on one line, its runs of white space made single spaces, cut to
/// [`SITE_MAX_CHARS`] characters with `…`.
fn compact(text: &str) -> String {
    let one: String = text.split_whitespace().collect::<Vec<_>>().join(" ");
    match one.char_indices().nth(SITE_MAX_CHARS) {
        Some((cut, _)) => format!("{}…", &one[..cut]),
        None => one,
    }
}

/// Emits every operator above the innermost `(`, leaving the `(` on the stack.
fn pop_to_open(stack: &mut Vec<Pending>, out: &mut Program) {
    while let Some(&top) = stack.last() {
        if matches!(top, Pending::Open { .. }) {
            break;
        }
        stack.pop();
        out.emit(top);
    }
}

/// A name used as a value: a variable's slot, a parameter's value, or `pi`.
fn resolve(name: &str, pos: usize, scope: &Scope<'_>) -> Result<Op, ExprError> {
    if let Some(slot) = scope.vars.iter().position(|v| v == name) {
        Ok(Op::Var(slot))
    } else if let Some(value) = scope.params.get(name) {
        Ok(Op::Const(*value))
    } else if name == "pi" {
        Ok(Op::Const(std::f64::consts::PI))
    } else {
        Err(error(pos, Kind::UndefinedName { name: quote(name) }))
    }
}
