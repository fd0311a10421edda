//! Every registered FMU's checked-in `modelDescription/<modelIdentifier>/fmi{2,3}/…` is the one
//! generated from its Rust variable table (regenerate with
//! `cargo run --release -p fmu-build -- --update-model-description`); tables, units and types
//! are consistent; guids and tokens are hashes of the descriptions, distinct across FMUs.

use relief_valve::components::ADAPTERS;
use relief_valve::components::relief_valve::variables::{Var, index, vr};
use relief_valve::fmi::model_interface::Version;
use relief_valve::fmi::registry::Adapter;

fn checked_in(adapter: &Adapter, version: Version) -> String {
    let folder = match version {
        Version::Fmi2 => "fmi2",
        Version::Fmi3 => "fmi3",
    };
    let path = format!(
        "{}/modelDescription/{}/{folder}/modelDescription.xml",
        env!("CARGO_MANIFEST_DIR"),
        adapter.model_identifier()
    );
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path} is checked in: {e}"))
}

#[test]
fn checked_in_model_descriptions_match_the_tables() {
    for adapter in ADAPTERS {
        for version in [Version::Fmi2, Version::Fmi3] {
            let generated = (adapter.model_description)(version).expect("generates");
            assert_eq!(
                checked_in(adapter, version),
                generated,
                "{} {version:?}: run fmu-build --update-model-description",
                adapter.model_identifier()
            );
        }
    }
}

#[test]
fn every_table_is_consistent_with_its_description() {
    for adapter in ADAPTERS {
        assert_eq!((adapter.check)(), Ok(()), "{}", adapter.model_identifier());
    }
}

#[test]
fn identifiers_guids_and_tokens_are_unique_hashes_that_appear_in_the_xml() {
    let mut seen = Vec::new();
    for adapter in ADAPTERS {
        for (version, attribute) in [
            (Version::Fmi2, "guid"),
            (Version::Fmi3, "instantiationToken"),
        ] {
            let t = (adapter.token)(version);
            assert_eq!(t.len(), 38);
            assert!(t.starts_with('{') && t.ends_with('}'));
            assert_ne!(t, "{00000000-0000-0000-0000-000000000000}");
            let xml = (adapter.model_description)(version).expect("generates");
            assert!(xml.contains(&format!("{attribute}=\"{t}\"")));
            assert!(!seen.contains(&t), "{t} is not unique");
            seen.push(t);
        }
    }
    let mut ids: Vec<&str> = ADAPTERS.iter().map(|a| a.model_identifier()).collect();
    ids.sort_unstable();
    ids.dedup();
    assert_eq!(ids.len(), ADAPTERS.len(), "model identifiers are unique");
}

#[test]
fn every_variable_is_in_both_xmls_with_its_value_reference() {
    for adapter in ADAPTERS {
        for version in [Version::Fmi2, Version::Fmi3] {
            let xml = (adapter.model_description)(version).expect("generates");
            for v in (adapter.rows)() {
                let needle = format!("name=\"{}\" valueReference=\"{}\"", v.name, v.vr);
                assert!(xml.contains(&needle), "{needle}");
            }
        }
    }
    assert_eq!(vr(Var::Q), Some(8));
    assert_eq!(index(Var::Time), Some(1));
    assert_eq!(index(Var::Kappa), Some(2));
    let fmi3 = (ADAPTERS[0].model_description)(Version::Fmi3).expect("generates");
    assert!(fmi3.contains("fmiVersion=\"3.0\""));
}

/// The real valve's rows (hydraulics.md §6) in both XMLs of every SI valve FMU, each with the
/// unit of its table row (the switches with the declared type `Switch`), and `mode` with the
/// item `at_stop`.
#[test]
fn the_valve_fmus_list_the_real_valve_rows_with_their_units() {
    use relief_valve::components::by_identifier;
    use relief_valve::components::si_variables as si;
    let rows = [
        si::LIFT_STOP,
        si::MAX_LIFT,
        si::STOP_RESTITUTION,
        si::AREA_COEFFICIENT_1,
        si::AREA_COEFFICIENT_2,
        si::AREA_COEFFICIENT_3,
        si::AREA_CAPPED,
        si::AREA_CAP,
        si::DISCHARGE_COEFFICIENT_1,
        si::DISCHARGE_COEFFICIENT_2,
        si::Y1_MAX,
        si::STOP_IMPACT_COUNT,
        si::STOP_BYPASS_COUNT,
        si::STOP_RELEASE_COUNT,
    ];
    assert_eq!(si::MAX_LIFT.unit, Some("m"));
    for id in ["ReliefValveSI", "ReliefValvePressure", "ReliefValveTLM"] {
        let adapter = by_identifier(id).unwrap();
        for version in [Version::Fmi2, Version::Fmi3] {
            let xml = (adapter.model_description)(version).expect("generates");
            for r in rows {
                let needle = format!("name=\"{}\" valueReference=\"{}\"", r.name, r.vr);
                let at = xml
                    .find(&needle)
                    .unwrap_or_else(|| panic!("{id}: {needle}"));
                let end = match version {
                    Version::Fmi2 => "</ScalarVariable>",
                    Version::Fmi3 => "/>",
                };
                let element = &xml[at..at + xml[at..].find(end).unwrap()];
                if let Some(unit) = r.unit {
                    assert!(element.contains(&format!("unit=\"{unit}\"")), "{element}");
                }
                if let Some(t) = r.declared_type {
                    assert!(
                        element.contains(&format!("declaredType=\"{t}\"")),
                        "{element}"
                    );
                }
            }
            assert!(xml.contains("name=\"at_stop\" value=\"2\""), "{id}");
        }
    }
}
