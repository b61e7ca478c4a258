//! `Rotor`: the one decision of a model's form, and what it answers for every form.

use rotordyn::assembly::{Dof, Rotor};
use rotordyn::model::{examples, Model};

#[test]
fn each_example_assembles_in_its_own_form() {
    let fe = Rotor::assemble(&examples::friswell_5_9_1(6)).unwrap();
    assert!(matches!(fe, Rotor::Fe { .. }) && !fe.is_bladed());
    let lumped = Rotor::assemble(&examples::brsb()).unwrap();
    assert!(matches!(lumped, Rotor::Lumped { .. }) && lumped.is_bladed());
    assert!(lumped.fe().is_none());
    let e = lumped.fe_for("unbalance").unwrap_err().to_string();
    assert!(e.contains("unbalance: needs a finite-element rotor"), "{e}");
}

#[test]
fn lumped_stations_and_fe_nodes_answer_alike() {
    let lumped = Rotor::assemble(&examples::brsb()).unwrap();
    // D = {x1, y1, x2, y2, φ, x3, y3} (docs/theory/brsb-lumped-model.md, eq. 25).
    assert_eq!(lumped.coordinate(1, Dof::X).unwrap(), 0);
    assert_eq!(lumped.coordinate(2, Dof::Rz).unwrap(), 4);
    assert_eq!(lumped.coordinate(3, Dof::Y).unwrap(), 6);
    assert!(lumped.coordinate(3, Dof::Rz).is_err());
    assert!(lumped.coordinate(4, Dof::X).is_err());
    assert_eq!(lumped.default_nodes(), vec![1, 2, 3]);
    assert_eq!(lumped.channel(2, 0).unwrap().label, "station 2 (disk)");
    let fe = Rotor::assemble(&examples::friswell_5_9_1(6)).unwrap();
    let sys = fe.fe().unwrap();
    assert_eq!(
        fe.coordinate(3, Dof::Y).unwrap(),
        sys.dofs.get(3, Dof::Y).unwrap()
    );
    let e = fe.coordinate(99, Dof::X).unwrap_err().to_string();
    assert!(e.contains("node 99"), "{e}");
    assert_eq!(
        fe.default_nodes(),
        (0..sys.dofs.n_shaft_nodes()).collect::<Vec<_>>()
    );
    assert_eq!(fe.channel(2, 4).unwrap().x, 4);
}

#[test]
fn the_nonlinear_elements_come_from_one_call() {
    let lumped = Rotor::assemble(&examples::brsb()).unwrap();
    let model = lumped.model();
    let nl = lumped.nonlinear_elements(None).unwrap();
    // SFDs and rubs on stations, plus one casing contact per blade.
    let blades: usize = lumped
        .bladed_at(0.0)
        .unwrap()
        .unwrap()
        .stages
        .iter()
        .map(|s| s.blades.len())
        .sum();
    assert_eq!(
        nl.len(),
        model.nonlinear.sfd.len() + model.nonlinear.rub.len() + blades
    );
}

#[test]
fn mixing_the_lumped_model_with_a_shaft_is_refused_naming_both_tables() {
    let text = format!(
        "{}\n{}",
        examples::FRISWELL_TOML,
        &examples::BRSB_TOML[examples::BRSB_TOML.find("[lumped]").unwrap()..]
    );
    let e = Model::from_toml_str(&text, "mixed.toml")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("mixed.toml") && e.contains("[lumped]") && e.contains("[[shaft]]"),
        "{e}"
    );
}
