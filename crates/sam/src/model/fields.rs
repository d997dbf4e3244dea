//! Reading one field of the raw input: numbers, expressions, vectors and matrices, each
//! checked for its shape and named by its path in the file when it is wrong.

use crate::error::{Reason, Result, SamError};
use crate::expr::{Expr, Scope};
use crate::input::RawExpr;
use crate::jet::{Mat3, Vec3};
use std::collections::HashMap;

/// The file being checked and the parameters resolved so far.
pub(crate) struct Ctx<'a> {
    /// The file, for messages.
    pub file: &'a str,
    /// Parameter values by name.
    pub params: HashMap<String, f64>,
}

impl Ctx<'_> {
    /// An input error at `field`.
    pub fn err(&self, field: impl Into<String>, reason: Reason) -> SamError {
        SamError::Input {
            file: self.file.to_string(),
            field: field.into(),
            reason,
        }
    }

    fn expression_error(&self, field: &str, text: &str, error: crate::expr::ExprError) -> SamError {
        self.err(
            field,
            Reason::Expression {
                text: text.to_string(),
                error: Box::new(error),
            },
        )
    }

    /// A number from a number or a parameter expression (no coordinates allowed).
    pub fn number(&self, raw: &RawExpr, field: &str) -> Result<f64> {
        let v = match raw {
            RawExpr::Number(x) => *x,
            RawExpr::Text(t) => {
                let scope = Scope {
                    params: &self.params,
                    vars: &[],
                };
                let e = Expr::parse(t, &scope).map_err(|e| self.expression_error(field, t, e))?;
                e.as_constant()
                    .ok_or_else(|| self.err(field, Reason::DependsOnCoordinates))?
            }
        };
        if !v.is_finite() {
            return Err(self.err(field, Reason::NotFinite { value: v }));
        }
        Ok(v)
    }

    /// An expression over `vars` (and the parameters).
    pub fn expr(&self, raw: &RawExpr, vars: &[String], field: &str) -> Result<Expr> {
        match raw {
            RawExpr::Number(x) => Ok(Expr::constant(*x)),
            RawExpr::Text(t) => {
                let scope = Scope {
                    params: &self.params,
                    vars,
                };
                Expr::parse(t, &scope).map_err(|e| self.expression_error(field, t, e))
            }
        }
    }

    /// Three numbers.
    pub fn vec3(&self, raw: &[RawExpr], field: &str) -> Result<Vec3> {
        if raw.len() != 3 {
            return Err(self.err(
                field,
                Reason::WrongLength {
                    expected: 3,
                    found: raw.len(),
                },
            ));
        }
        let mut v = Vec3::zeros();
        for i in 0..3 {
            v[i] = self.number(&raw[i], &index(field, i))?;
        }
        Ok(v)
    }

    /// Three rows of three numbers.
    pub fn mat3(&self, raw: &[Vec<RawExpr>], field: &str) -> Result<Mat3> {
        if raw.len() != 3 {
            return Err(self.err(field, Reason::NotThreeRows { found: raw.len() }));
        }
        let mut m = Mat3::zeros();
        for i in 0..3 {
            let row = self.vec3(&raw[i], &index(field, i))?;
            for j in 0..3 {
                m[(i, j)] = row[j];
            }
        }
        Ok(m)
    }

    /// Checks that `raw` has one `what` per internal coordinate (n of them).
    pub fn rows<T>(&self, raw: &[T], n: usize, field: &str, what: &'static str) -> Result<()> {
        if raw.len() != n {
            return Err(self.err(
                field,
                Reason::NotOnePerCoordinate {
                    what,
                    n,
                    found: raw.len(),
                },
            ));
        }
        Ok(())
    }
}

/// The path of entry `i` (0-based) of the list at `field`, numbered from 1 as in the
/// paper (q_1…q_n, b_1…b_3): `index("forces.v_r", 0)` is `forces.v_r[1]`.
pub(crate) fn index(field: &str, i: usize) -> String {
    format!("{field}[{}]", i + 1)
}

/// The path of item `i` (0-based) of the list `list`, numbered from 1 and named:
/// `item("bodies", 1, "P")` is `bodies[2] (P)`.
pub(crate) fn item(list: &str, i: usize, name: &str) -> String {
    // The name as a message may show it: one short line, control characters escaped.
    let name = crate::error::escape_controls(&crate::expr::one_line(name, 40));
    format!("{list}[{}] ({name})", i + 1)
}

/// Configurations at which properties that must hold for every q are spot-checked: q = 0
/// first (labelled `None`), then two others.
pub(crate) fn sample_configurations(n: usize) -> Vec<(Option<Vec<f64>>, Vec<f64>)> {
    let a: Vec<f64> = (0..n)
        .map(|r| 0.1 * if r % 2 == 0 { 1.0 } else { -0.7 })
        .collect();
    let b: Vec<f64> = (0..n)
        .map(|r| -0.05 * (1.0 + r as f64 * 0.37).sin())
        .collect();
    let mut out = vec![(None, vec![0.0; n])];
    if n > 0 {
        out.push((Some(a.clone()), a));
        out.push((Some(b.clone()), b));
    }
    out
}
