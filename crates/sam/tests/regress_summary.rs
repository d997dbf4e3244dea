//! The run summary keeps a space between a long label and its value (a coordinate name of
//! 11 characters or more made `max |NAME|` run into the figure).

mod common;

use sam::summary::Summary;

#[test]
fn regress_long_coordinate_name_keeps_its_space() {
    let text =
        include_str!("../../../examples/hinged_panel.toml").replace("theta", "panel_hinge_angle");
    let system = common::system(&text);
    let traj = common::run_linear(&system, 1.0, 0.5, 1e-9, 1e-11);
    let units = sam::units::coordinate_units(&system);
    let s = Summary::of(&traj).render(system.coordinates(), &units);
    let line = s
        .lines()
        .find(|l| l.starts_with("max |panel_hinge_angle|"))
        .unwrap_or_else(|| panic!("{s}"));
    assert!(line.starts_with("max |panel_hinge_angle| "), "{line}");
    // Short labels keep their column: values start at column 18.
    let model = s
        .lines()
        .find(|l| l.starts_with("model"))
        .expect("model line");
    assert_eq!(model.find("linear"), Some(17), "{model}");
}
