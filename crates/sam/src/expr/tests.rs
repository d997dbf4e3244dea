//! Unit tests of expression parsing, folding and evaluation.

use super::*;
use num_dual::HyperDual64;
use ExprErrorKind as Kind;

fn parse(text: &str, params: &[(&str, f64)], vars: &[&str]) -> Result<Expr, ExprError> {
    let params: HashMap<String, f64> = params.iter().map(|(k, v)| (k.to_string(), *v)).collect();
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
    let kind = |t: &str| parse(t, &[], &["x"]).unwrap_err().kind;
    let err = parse("a*x + b", &[("a", 1.0)], &["x"]).unwrap_err();
    assert_eq!(err.kind, Kind::UndefinedName { name: "b".into() });
    assert_eq!(err.position, 6);
    assert_eq!(err.to_string(), "undefined name `b` (at character 7)");
    assert_eq!(kind("2*(x"), Kind::ExpectedClose { found: Found::End });
    assert_eq!(kind("foo(x)"), Kind::UnknownFunction { name: "foo".into() });
    assert_eq!(kind("x $ 2"), Kind::UnexpectedCharacter { found: '$' });
    assert_eq!(kind(""), Kind::EndsTooEarly);
    assert_eq!(
        kind("1.2.3"),
        Kind::NotANumber {
            text: "1.2.3".into()
        }
    );
    assert_eq!(
        kind("x x"),
        Kind::Unexpected {
            found: Found::Name("x".into())
        }
    );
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

/// Nesting far beyond any recursion limit (as deep as the length cap allows), in every
/// form the grammar allows: parses, folds, evaluates and drops without touching the call
/// stack.
#[test]
fn deep_nesting_is_safe() {
    let n = 19_000;
    let parens = format!("{}x{}", "(".repeat(n), ")".repeat(n));
    assert_eq!(parse(&parens, &[], &["x"]).unwrap().eval(&[2.0_f64]), 2.0);
    let minus = format!("{}x", "-".repeat(n + 1));
    assert_eq!(parse(&minus, &[], &["x"]).unwrap().eval(&[2.0_f64]), -2.0);
    let calls = format!("{}x{}", "abs(".repeat(n), ")".repeat(n));
    assert_eq!(parse(&calls, &[], &["x"]).unwrap().eval(&[-2.0_f64]), 2.0);
    let chain = format!("x{}", "+x".repeat(n));
    assert_eq!(
        parse(&chain, &[], &["x"]).unwrap().eval(&[1.0_f64]),
        (n + 1) as f64
    );
    // Right-nested: the operand stack grows with n (the heap fallback).
    let right = format!("{}x{}", "(x+".repeat(n), ")".repeat(n));
    assert_eq!(
        parse(&right, &[], &["x"]).unwrap().eval(&[1.0_f64]),
        (n + 1) as f64
    );
    let tower = format!("1{}", "^1".repeat(n));
    assert_eq!(parse(&tower, &[], &[]).unwrap().as_constant(), Some(1.0));
    // Unbalanced, deep: an error, not a crash.
    let open = "(".repeat(n);
    assert!(parse(&open, &[], &[]).is_err());
}

#[test]
fn constants_fold_inside_variable_expressions() {
    let e = parse("x*(2*3) + sin(0)*x + 2^(1+1)", &[], &["x"]).unwrap();
    assert_eq!(e.eval(&[1.0_f64]), 10.0);
    assert_eq!(e, parse("x*6 + 0*x + 4", &[], &["x"]).unwrap());
    // Constant exponents become powi/powf and keep their derivatives.
    let e = parse("x^3 + x^0.5", &[], &["x"]).unwrap();
    let v = e.eval(&[HyperDual64::new(4.0, 1.0, 1.0, 0.0)]);
    assert!((v.re - 66.0).abs() < 1e-12);
    assert!((v.eps1 - (48.0 + 0.25)).abs() < 1e-12);
    assert!((v.eps1eps2 - (24.0 - 0.25 / 8.0)).abs() < 1e-12);
}

#[test]
fn function_arguments_are_checked() {
    let err = |t: &str| parse(t, &[], &["x"]).unwrap_err();
    let symbol = |c| Found::Symbol(c);
    for (text, kind) in [
        ("atan2(x)", Kind::Atan2NeedsTwoArguments),
        ("sin(x, x)", Kind::ExpectedClose { found: symbol(',') }),
        ("atan2(x, x, x)", Kind::ExpectedClose { found: symbol(',') }),
        ("x, x", Kind::Unexpected { found: symbol(',') }),
        ("(x, x)", Kind::Unexpected { found: symbol(',') }),
        ("sin()", Kind::Unexpected { found: symbol(')') }),
        ("x)", Kind::Unexpected { found: symbol(')') }),
        ("(x", Kind::ExpectedClose { found: Found::End }),
        ("x +", Kind::EndsTooEarly),
        ("x * * x", Kind::Unexpected { found: symbol('*') }),
        (
            "2 x",
            Kind::Unexpected {
                found: Found::Name("x".into()),
            },
        ),
        (
            "x 2",
            Kind::Unexpected {
                found: Found::Number(2.0),
            },
        ),
    ] {
        assert_eq!(err(text).kind, kind, "{text}");
    }
    // The messages, as a user reads them.
    let msg = |t: &str| err(t).kind.to_string();
    assert_eq!(
        msg("atan2(x)"),
        "expected `,`, found `)` (atan2 takes two arguments)"
    );
    assert_eq!(msg("sin(x, x)"), "expected `)`, found `,`");
    assert_eq!(msg("(x"), "expected `)`, found the end of the expression");
    assert_eq!(msg("2 x"), "unexpected name `x`");
    assert_eq!(msg("x 2"), "unexpected number 2");
    let e = parse("atan2(x, 1) + atan2(1, x)", &[], &["x"]).unwrap();
    assert!((e.eval(&[1.0_f64]) - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
}

#[test]
fn messages_quote_at_most_a_short_name() {
    let long = "y".repeat(10_000);
    let err = parse(&format!("x + {long}"), &[], &["x"]).unwrap_err();
    let Kind::UndefinedName { name } = &err.kind else {
        panic!("{err}")
    };
    assert_eq!(name.chars().count(), 41, "cut to 40 characters and `…`");
    let message = err.kind.to_string();
    assert!(message.chars().count() < 80, "{message}");
    assert!(message.starts_with("undefined name `yyyy"));
    assert_eq!(one_line("abc\ndef", 80), "abc…");
    assert_eq!(one_line(&"é".repeat(100), 3), "ééé…");
    assert_eq!(one_line("short", 80), "short");
}

#[test]
fn excerpts_are_short_and_centred() {
    assert_eq!(excerpt("a*x + b", 6), "a*x + b");
    let long = format!("{}b{}", "x+".repeat(1000), "+x".repeat(1000));
    let at = long.find('b').unwrap();
    let e = excerpt(&long, at);
    assert!(
        e.starts_with('…') && e.ends_with('…') && e.contains('b'),
        "{e}"
    );
    assert!(e.chars().count() <= 62, "{e}");
    assert_eq!(excerpt("ab\ncd", 0), "ab cd");
    assert_eq!(names_in("a*sin(x_dot) + 1e5"), vec!["a", "sin", "x_dot"]);
    assert!(names_in("a $ b").is_empty());
}

/// The length cap: a text over MAX_EXPRESSION_CHARS characters is refused before it is
/// tokenized, as a whole (no position); one at the cap parses; names_in sees nothing.
#[test]
fn over_long_texts_are_refused_whole() {
    use super::{ExprErrorKind, MAX_EXPRESSION_CHARS};
    let at_cap = format!("x{}", "+x".repeat((MAX_EXPRESSION_CHARS - 1) / 2));
    assert!(at_cap.len() <= MAX_EXPRESSION_CHARS);
    assert!(parse(&at_cap, &[], &["x"]).is_ok());
    let over = format!("{at_cap}+x+x");
    let e = parse(&over, &[], &["x"]).unwrap_err();
    assert_eq!(
        e.kind,
        ExprErrorKind::TooLong {
            chars: over.chars().count()
        }
    );
    assert_eq!(
        e.to_string(),
        format!(
            "the expression is {} characters long; sam reads expressions of at most \
             {MAX_EXPRESSION_CHARS} characters",
            over.len()
        )
    );
    assert!(names_in(&over).is_empty());
    // Counted in characters, not bytes: 60,000 two-byte letters are under the cap.
    let wide = "é".repeat(60_000);
    assert!(!matches!(
        parse(&wide, &[], &[]).unwrap_err().kind,
        ExprErrorKind::TooLong { .. }
    ));
}

#[test]
fn kinks_are_found_where_one_side_differs_to_the_order_asked() {
    let names: Vec<String> = ["x", "y"].iter().map(|s| s.to_string()).collect();
    let kink = |t: &str, order: usize| {
        parse(t, &[("a", 1.0)], &["x", "y"])
            .unwrap()
            .kink(&[0.0, 0.0], &[0, 1], &names, order)
    };
    let k = kink("abs(x)", 1).expect("a kink");
    assert_eq!((k.call.as_str(), k.argument.as_str()), ("abs(x)", "x"));
    assert_eq!((k.order, k.direction.as_str()), (1, "-x"));
    assert_eq!((k.one_sided, k.predicted), (1.0, -1.0));
    // C¹, not C²: refused for order 2 only.
    assert!(kink("x*abs(x)", 1).is_none());
    assert_eq!(kink("x*abs(x)", 2).map(|k| k.order), Some(2));
    // As smooth as asked, or away from the point, or constant.
    for smooth in [
        "abs(x)^3",
        "abs(x^2)",
        "abs(x)^2",
        "abs(x) - abs(x)",
        "abs(x - a)",
        "abs(a - 2)*x",
        "abs(cos(x))",
    ] {
        assert!(kink(smooth, 2).is_none(), "{smooth}");
    }
    // Two coordinates: |x+y| - |x-y| is 0 along y, where the one branch gives 2.
    let k = kink("abs(x + y) - abs(x - y)", 1).expect("a kink");
    assert_eq!(
        (k.direction.as_str(), k.one_sided, k.predicted),
        ("y", 0.0, 2.0)
    );
    // The site to blame, among several with a zero argument.
    let k = kink("abs(y)^3 + abs(  x\n - y )", 1).expect("a kink");
    assert_eq!(
        (k.call.as_str(), k.argument.as_str()),
        ("abs( x - y )", "x - y")
    );
    // A variable outside the slots asked for is not a direction.
    let e = parse("abs(y)", &[], &["x", "y"]).unwrap();
    assert!(e.kink(&[0.0, 0.0], &[0], &names, 2).is_none());
    assert!(e.kink(&[0.0, 1.0], &[0, 1], &names, 2).is_none());
}
