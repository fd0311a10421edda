//! The hydraulic circuits as SSP system files: each system is described once in the library
//! (`relief_valve::components::circuits`, checked against the FMUs' variable tables there) and
//! translated here into the writer's terms: each connector's kind and unit, and the
//! enumeration types the connectors name, read from the FMU's table (the one source of truth).

use std::path::{Path, PathBuf};

use relief_valve::components::circuits;
use relief_valve::components::system::{self, Part};
use relief_valve::fmi::variables::{Causality, VarType};

use crate::ssp::{Component, Connection, Connector, Enumeration, Kind, System, Type, Value};

/// The SSP component of a part, with kinds and units from the FMU's table.
pub fn component(part: &Part, fmu_dir: &Path) -> Result<Component, String> {
    let mut connectors = Vec::new();
    for name in &part.connectors {
        let (_, row) = part.connector(name).map_err(|e| e.0)?;
        let kind = match row.causality {
            Causality::Input => Kind::Input,
            Causality::Output => Kind::Output,
            _ => Kind::Parameter,
        };
        let ty = match (row.ty, row.declared_type) {
            (VarType::Real, _) => Type::Real(row.unit.map(str::to_string)),
            (VarType::Integer, _) => Type::Integer,
            (VarType::Enumeration, Some(e)) => Type::Enumeration(e.into()),
            (VarType::Enumeration, None) => {
                return Err(format!(
                    "{}.{name}: an enumeration without a type",
                    part.name
                ));
            }
        };
        connectors.push(Connector {
            name: (*name).into(),
            kind,
            ty,
        });
    }
    if let Some((name, _)) = part.starts.first() {
        return Err(format!(
            "{}.{name}: a system file cannot set the start of an output (a native run only)",
            part.name
        ));
    }
    part.settings().map_err(|e| e.0)?;
    let parameters = part
        .values
        .iter()
        .map(|(name, value)| {
            let value = match value {
                system::Value::Real(x) => Value::Real(*x),
                system::Value::Integer(n) => Value::Integer(i64::from(*n)),
                system::Value::Item(item) => Value::Enumeration((*item).into()),
            };
            ((*name).to_string(), value)
        })
        .collect();
    Ok(Component {
        name: part.name.into(),
        fmu: fmu_dir.join(format!("{}.fmu", part.model)),
        connectors,
        parameters,
    })
}

/// The enumeration types the parts' connectors name, from their FMUs' descriptions (each once).
fn enumerations(parts: &[Part]) -> Result<Vec<Enumeration>, String> {
    let mut out: Vec<Enumeration> = Vec::new();
    for part in parts {
        let adapter = part.adapter().map_err(|e| e.0)?;
        let rows = (adapter.rows)();
        for e in (adapter.description)().enumerations {
            let named = rows
                .iter()
                .any(|r| r.declared_type == Some(e.name) && part.connectors.contains(&r.name));
            if named && !out.iter().any(|o| o.name == e.name) {
                out.push(Enumeration {
                    name: e.name.into(),
                    items: e.items.iter().map(|i| (i.name.into(), i.value)).collect(),
                });
            }
        }
    }
    Ok(out)
}

/// The system file of a system description, its FMUs in `fmu_dir`.
pub fn ssp_system(system: &system::System, fmu_dir: &Path) -> Result<System, String> {
    system.check().map_err(|e| e.0)?;
    Ok(System {
        name: system.name.into(),
        description: system.description.into(),
        components: system
            .parts
            .iter()
            .map(|p| component(p, fmu_dir))
            .collect::<Result<_, _>>()?,
        connections: system
            .links
            .iter()
            .map(|l| {
                let c = Connection::new(l.from, l.to);
                match l.factor {
                    Some(f) => c.scaled(f),
                    None => c,
                }
            })
            .collect(),
        enumerations: enumerations(&system.parts)?,
        start: 0.0,
        stop: system.stop,
        step: system.step,
    })
}

/// Every system, as (file name, system file).
pub fn all(fmu_dir: &Path) -> Result<Vec<(String, System)>, String> {
    circuits::all()
        .map_err(|e| e.0)?
        .into_iter()
        .map(|(file, s)| Ok((file, ssp_system(&s, fmu_dir)?)))
        .collect()
}

/// Writes every system next to the FMUs; returns their paths.
pub fn write_all(fmu_dir: &Path) -> Result<Vec<PathBuf>, String> {
    let mut written = Vec::new();
    for (file, system) in all(fmu_dir)? {
        let path = fmu_dir.join(file);
        system.write(&path)?;
        written.push(path);
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_enumeration_is_bound_by_item_name() {
        let line = Part::new("line", "TlmLine", &[]).item("port2_sampling", "point");
        let c = component(&line, Path::new("f")).unwrap();
        assert_eq!(
            c.parameters,
            [("port2_sampling".into(), Value::Enumeration("point".into()))]
        );
        let bad = Part::new("line", "TlmLine", &[]).real("port2_sampling", 1.0);
        assert!(
            component(&bad, Path::new("f"))
                .unwrap_err()
                .contains("line.port2_sampling is not a Real")
        );
    }

    #[test]
    fn a_start_value_is_refused_in_a_system_file() {
        let valve = Part::new("valve", "ReliefValveTLM", &[]).start("lift", 1e-4);
        assert_eq!(
            component(&valve, Path::new("f")).unwrap_err(),
            "valve.lift: a system file cannot set the start of an output (a native run only)"
        );
    }

    #[test]
    fn a_mode_connector_is_an_enumeration_the_system_declares_once() {
        let valve = |name| {
            Part::new(
                name,
                "ReliefValveTLM",
                &["mode", "impact_count", "last_impact_time"],
            )
        };
        let parts = [valve("a"), valve("b")];
        let c = component(&parts[0], Path::new("fmus")).unwrap();
        let types: Vec<&Type> = c.connectors.iter().map(|k| &k.ty).collect();
        assert_eq!(
            types,
            [
                &Type::Enumeration("Mode".into()),
                &Type::Integer,
                &Type::Real(Some("s".into()))
            ]
        );
        let e = enumerations(&parts).unwrap();
        assert_eq!(e.len(), 1);
        assert_eq!(e[0].name, "Mode");
        // The FMU's own Mode type, item for item (the lift stop's `at_stop` included).
        let mode: Vec<(String, i64)> = relief_valve::components::units::MODE
            .items
            .iter()
            .map(|item| (item.name.to_string(), item.value))
            .collect();
        assert_eq!(mode.len(), 3);
        assert_eq!(e[0].items, mode);
        let without = [Part::new("a", "ReliefValveTLM", &["impact_count"])];
        assert!(enumerations(&without).unwrap().is_empty());
    }
}
