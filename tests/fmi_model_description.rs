//! The checked-in `modelDescription/modelDescription.xml` and `modelDescription/fmi3/…` are the
//! ones generated from the Rust variable table (regenerate with
//! `cargo run --release -p fmu-build -- --update-model-description`).

use relief_valve::fmi::model_description::{
    guid, instantiation_token, model_description, model_description_fmi3,
};
use relief_valve::fmi::variables::{VARIABLES, Var, index, vr};

#[test]
fn checked_in_model_description_matches_the_table() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/modelDescription/modelDescription.xml"
    );
    let checked_in = std::fs::read_to_string(path).expect("modelDescription.xml is checked in");
    let generated = model_description().expect("generates");
    assert_eq!(
        checked_in, generated,
        "run fmu-build --update-model-description"
    );
}

#[test]
fn guid_is_a_hash_of_the_description_and_appears_in_it() {
    let g = guid();
    assert_eq!(g.len(), 38);
    assert!(g.starts_with('{') && g.ends_with('}'));
    assert_ne!(g, "{00000000-0000-0000-0000-000000000000}");
    assert!(
        model_description()
            .expect("generates")
            .contains(&format!("guid=\"{g}\""))
    );
}

#[test]
fn every_variable_is_in_the_xml_with_its_value_reference() {
    let xml = model_description().expect("generates");
    for v in VARIABLES {
        let needle = format!("name=\"{}\" valueReference=\"{}\"", v.name, v.vr);
        assert!(xml.contains(&needle), "{needle}");
    }
    assert_eq!(vr(Var::Q), Some(8));
    assert_eq!(index(Var::Time), Some(1));
    assert_eq!(index(Var::Kappa), Some(2));
}

#[test]
fn checked_in_fmi3_model_description_matches_the_table() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/modelDescription/fmi3/modelDescription.xml"
    );
    let checked_in =
        std::fs::read_to_string(path).expect("fmi3/modelDescription.xml is checked in");
    assert_eq!(
        checked_in,
        model_description_fmi3().expect("generates"),
        "run fmu-build --update-model-description"
    );
}

#[test]
fn the_instantiation_token_is_a_hash_of_the_fmi3_description_and_differs_from_the_guid() {
    let t = instantiation_token();
    assert_eq!(t.len(), 38);
    assert_ne!(t, guid());
    let xml = model_description_fmi3().expect("generates");
    assert!(xml.contains(&format!("instantiationToken=\"{t}\"")));
    assert!(xml.contains("fmiVersion=\"3.0\""));
    for v in VARIABLES {
        let needle = format!("name=\"{}\" valueReference=\"{}\"", v.name, v.vr);
        assert!(xml.contains(&needle), "{needle}");
    }
}
