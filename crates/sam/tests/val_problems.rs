//! Every shared test problem (`sam::problems`) meets the figures it must produce: the
//! paper's published figures, Euler's solution of the rigid body (analytic and
//! independently integrated), and the exact equations' conservation laws. Each problem
//! runs at its own integration settings, in every model its figures read.

use sam::engine::{Engine, Model};
use sam::exact::ExactModel;
use sam::integrate::{integrate, Trajectory};
use sam::linear::LinearModel;
use sam::problems::{all, Figure, Problem};

fn runs(p: &Problem) -> Vec<Trajectory> {
    let system = p.system().unwrap_or_else(|e| panic!("{}: {e}", p.name));
    p.models()
        .into_iter()
        .map(|m| {
            let engine: Box<dyn Engine> = match m {
                Model::Linear => Box::new(LinearModel::new(&system)),
                Model::Exact => Box::new(ExactModel::new(&system).expect("functions form")),
            };
            integrate(engine.as_ref(), system.integration(), &mut |_| {}).expect("integrates")
        })
        .collect()
}

#[test]
fn val_every_problem_produces_its_known_figures() {
    let mut misses = Vec::new();
    for p in all() {
        let runs = runs(&p);
        let refs: Vec<&Trajectory> = runs.iter().collect();
        misses.extend(p.check(&refs).iter().map(|m| format!("{}: {m}", p.name)));
    }
    assert!(misses.is_empty(), "{}", misses.join("\n"));
}

#[test]
fn val_the_checks_can_fail() {
    // A run of another problem, or a missing run, misses the figures: the check is no
    // formality.
    let axisymmetric = sam::problems::axisymmetric_rigid_body();
    let tumbling = sam::problems::tumbling_rigid_body();
    let other = runs(&tumbling);
    let misses = axisymmetric.check(&[&other[0]]);
    assert!(
        misses
            .iter()
            .any(|m| matches!(m.expected.figure, Figure::OmegaAt { .. })),
        "{misses:?}"
    );
    let paper = sam::problems::paper_example();
    assert!(paper.models().contains(&Model::Exact));
    let linear_only: Vec<Trajectory> = runs(&paper)
        .into_iter()
        .filter(|t| t.model == Model::Linear)
        .collect();
    let misses = paper.check(&[&linear_only[0]]);
    assert!(
        misses
            .iter()
            .any(|m| m.expected.figure == Figure::MaxDeltaAlphaDeg && m.value.is_none()),
        "{misses:?}"
    );
}
