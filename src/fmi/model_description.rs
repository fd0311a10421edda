//! `modelDescription.xml` of every FMU, generated with quick-xml from the model's variable table
//! and its [`Description`]: FMI 2.0 ([`model_description`]) and FMI 3.0
//! ([`model_description_fmi3`]). The FMI 2.0 guid and the FMI 3.0 instantiation token are 128-bit
//! FNV-1a hashes of their description without them, so they change whenever the description
//! does, and differ between models; the shared library computes the same values and chooses
//! the model by them at instantiation.

use std::io;

use quick_xml::Writer;
use quick_xml::events::{BytesDecl, Event};

use super::description::{Description, Unit};
use super::logging::CATEGORIES;
use super::model_interface::{FmiModel, Version};
use super::variables::{Causality, Initial, Key, Role, VarType, Variable, index, vr};

pub const FMI_VERSION: &str = "2.0";
pub const FMI3_VERSION: &str = "3.0";

const GUID_PLACEHOLDER: &str = "{00000000-0000-0000-0000-000000000000}";

/// A number as the XML shows it: the shortest text that reads back as the same f64.
pub fn number(x: f64) -> String {
    let plain = format!("{x}");
    let sci = format!("{x:e}");
    if plain.len() <= sci.len() { plain } else { sci }
}

fn flag(b: bool) -> &'static str {
    if b { "true" } else { "false" }
}

/// Numbers sorted and separated by spaces, as a `dependencies` attribute.
fn sorted_list<T: Ord + ToString>(mut items: Vec<T>) -> String {
    items.sort_unstable();
    items.iter().map(T::to_string).collect::<Vec<_>>().join(" ")
}

/// The start value as the XML writes it for the variable's type.
fn start_text<K: Key>(v: &Variable<K>) -> Option<String> {
    if !v.initial.has_start() {
        return None;
    }
    v.start.map(|s| match v.ty {
        VarType::Real => number(s),
        VarType::Integer | VarType::Enumeration => format!("{}", s as i64),
    })
}

/// The attributes of a variable's type element that both versions share (start, nominal,
/// unit, display unit, declared type), after the version's own `derivative`.
fn type_attributes<K: Key>(
    v: &Variable<K>,
    derivative: Option<String>,
) -> Vec<(&'static str, String)> {
    let mut attrs: Vec<(&str, String)> = Vec::new();
    if let Some(t) = v.declared_type {
        attrs.push(("declaredType", t.to_string()));
    }
    if let Some(u) = v.unit {
        attrs.push(("unit", u.to_string()));
    }
    if let Some(u) = v.display_unit {
        attrs.push(("displayUnit", u.to_string()));
    }
    if let Some(d) = derivative {
        attrs.push(("derivative", d));
    }
    if let Some(s) = start_text(v) {
        attrs.push(("start", s));
    }
    if let Some(nominal) = v.nominal {
        attrs.push(("nominal", number(nominal)));
    }
    attrs
}

/// The variables of a role, in table order.
fn with_role<K: Key>(
    vars: &'static [Variable<K>],
    pick: impl Fn(&Variable<K>) -> bool,
) -> Vec<&'static Variable<K>> {
    vars.iter().filter(|v| pick(v)).collect()
}

/// The outputs: every variable of causality output (states may be outputs too).
fn outputs<K: Key>(vars: &'static [Variable<K>]) -> Vec<&'static Variable<K>> {
    with_role(vars, |v| v.causality == Causality::Output)
}

fn derivatives<K: Key>(vars: &'static [Variable<K>]) -> Vec<&'static Variable<K>> {
    with_role(vars, |v| matches!(v.role, Role::Derivative(_)))
}

/// Outputs, derivatives and calculated parameters computed at initialization.
fn initial_unknowns<K: Key>(vars: &'static [Variable<K>]) -> Vec<&'static Variable<K>> {
    with_role(vars, |v| {
        let computed = matches!(v.role, Role::Output | Role::Derivative(_))
            || v.causality == Causality::CalculatedParameter;
        computed && v.initial == Initial::Calculated
    })
}

fn base_unit_attributes(u: &Unit) -> Vec<(&'static str, String)> {
    [("kg", u.kg), ("m", u.m), ("s", u.s)]
        .into_iter()
        .filter(|(_, e)| *e != 0)
        .map(|(k, e)| (k, e.to_string()))
        .collect()
}

/// `UnitDefinitions` (the same element in both versions) and the type definitions, when the
/// model has any.
fn write_units_and_types<W: io::Write>(
    w: &mut Writer<W>,
    d: &Description,
    version: Version,
) -> io::Result<()> {
    if !d.units.is_empty() {
        w.create_element("UnitDefinitions")
            .write_inner_content(|w| {
                for u in d.units {
                    w.create_element("Unit")
                        .with_attribute(("name", u.name))
                        .write_inner_content(|w| {
                            let base = base_unit_attributes(u);
                            w.create_element("BaseUnit")
                                .with_attributes(base.iter().map(|(k, s)| (*k, s.as_str())))
                                .write_empty()?;
                            for du in u.display {
                                let (f, o) = (number(du.factor), number(du.offset));
                                w.create_element("DisplayUnit")
                                    .with_attribute(("name", du.name))
                                    .with_attribute(("factor", f.as_str()))
                                    .with_attribute(("offset", o.as_str()))
                                    .write_empty()?;
                            }
                            Ok(())
                        })?;
                }
                Ok(())
            })?;
    }
    if d.enumerations.is_empty() {
        return Ok(());
    }
    let items = |w: &mut Writer<W>, e: &super::description::EnumerationType| -> io::Result<()> {
        for item in e.items {
            let value = item.value.to_string();
            w.create_element("Item")
                .with_attribute(("name", item.name))
                .with_attribute(("value", value.as_str()))
                .with_attribute(("description", item.description))
                .write_empty()?;
        }
        Ok(())
    };
    w.create_element("TypeDefinitions")
        .write_inner_content(|w| {
            for e in d.enumerations {
                match version {
                    Version::Fmi2 => {
                        w.create_element("SimpleType")
                            .with_attribute(("name", e.name))
                            .with_attribute(("description", e.description))
                            .write_inner_content(|w| {
                                w.create_element("Enumeration")
                                    .write_inner_content(|w| items(w, e))?;
                                Ok(())
                            })?;
                    }
                    Version::Fmi3 => {
                        w.create_element("EnumerationType")
                            .with_attribute(("name", e.name))
                            .with_attribute(("description", e.description))
                            .write_inner_content(|w| items(w, e))?;
                    }
                }
            }
            Ok(())
        })?;
    Ok(())
}

/// `LogCategories` and `DefaultExperiment`, the same in both versions.
fn write_categories_and_experiment<W: io::Write>(
    w: &mut Writer<W>,
    d: &Description,
) -> io::Result<()> {
    w.create_element("LogCategories").write_inner_content(|w| {
        for (name, description) in CATEGORIES {
            w.create_element("Category")
                .with_attribute(("name", name))
                .with_attribute(("description", description))
                .write_empty()?;
        }
        Ok(())
    })?;
    let e = &d.default_experiment;
    let (start, stop) = (number(e.start_time), number(e.stop_time));
    let (tol, step) = (number(e.tolerance), number(e.step_size));
    w.create_element("DefaultExperiment")
        .with_attribute(("startTime", start.as_str()))
        .with_attribute(("stopTime", stop.as_str()))
        .with_attribute(("tolerance", tol.as_str()))
        .with_attribute(("stepSize", step.as_str()))
        .write_empty()?;
    Ok(())
}

/// The document as text, with a final newline.
fn finish(w: Writer<Vec<u8>>) -> io::Result<String> {
    let mut text = String::from_utf8(w.into_inner()).map_err(io::Error::other)?;
    text.push('\n');
    Ok(text)
}

// FMI 2.0.

/// FMI 2.0 dependencies: 1-based indices into `ModelVariables`.
fn dependencies<K: Key>(vars: &'static [Variable<K>], deps: &[K]) -> String {
    sorted_list(deps.iter().filter_map(|&k| index(vars, k)).collect())
}

fn write_variable<K: Key, W: io::Write>(
    w: &mut Writer<W>,
    vars: &'static [Variable<K>],
    v: &Variable<K>,
) -> io::Result<()> {
    let vr = v.vr.to_string();
    let mut el = w
        .create_element("ScalarVariable")
        .with_attribute(("name", v.name))
        .with_attribute(("valueReference", vr.as_str()))
        .with_attribute(("description", v.description))
        .with_attribute(("causality", v.causality.name()))
        .with_attribute(("variability", v.variability.name()));
    if let Some(initial) = v.initial.name() {
        el = el.with_attribute(("initial", initial));
    }
    el.write_inner_content(|w| {
        let derivative = match v.role {
            Role::Derivative(of) => {
                Some(index(vars, of).map(|i| i.to_string()).unwrap_or_default())
            }
            _ => None,
        };
        let attrs = type_attributes(v, derivative);
        w.create_element(v.ty.name())
            .with_attributes(attrs.iter().map(|(k, s)| (*k, s.as_str())))
            .write_empty()?;
        Ok(())
    })?;
    Ok(())
}

fn write_unknowns<K: Key, W: io::Write>(
    w: &mut Writer<W>,
    vars: &'static [Variable<K>],
    tag: &str,
    rows: &[&Variable<K>],
    with_deps: bool,
) -> io::Result<()> {
    w.create_element(tag).write_inner_content(|w| {
        for v in rows {
            let i = index(vars, v.key)
                .map(|i| i.to_string())
                .unwrap_or_default();
            let mut el = w
                .create_element("Unknown")
                .with_attribute(("index", i.as_str()));
            let deps = v
                .depends_on
                .filter(|_| with_deps)
                .map(|d| dependencies(vars, d));
            if let Some(d) = &deps {
                el = el.with_attribute(("dependencies", d.as_str()));
            }
            el.write_empty()?;
        }
        Ok(())
    })?;
    Ok(())
}

fn generate<M: FmiModel>(guid: &str) -> io::Result<String> {
    let (d, vars) = (M::description(), M::variables());
    let caps = d.capabilities;
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
    let nz = M::NUMBER_OF_EVENT_INDICATORS.to_string();
    w.create_element("fmiModelDescription")
        .with_attribute(("fmiVersion", FMI_VERSION))
        .with_attribute(("modelName", d.model_name))
        .with_attribute(("guid", guid))
        .with_attribute(("description", d.description))
        .with_attribute(("version", M::MODEL_VERSION))
        .with_attribute((
            "generationTool",
            concat!("relief_valve ", env!("CARGO_PKG_VERSION")),
        ))
        .with_attribute(("variableNamingConvention", "flat"))
        .with_attribute(("numberOfEventIndicators", nz.as_str()))
        .write_inner_content(|w| {
            let common = [
                ("modelIdentifier", d.model_identifier),
                ("canNotUseMemoryManagementFunctions", "true"),
                ("canGetAndSetFMUstate", "true"),
                ("canSerializeFMUstate", "true"),
                (
                    "providesDirectionalDerivative",
                    flag(caps.directional_derivatives),
                ),
            ];
            if caps.model_exchange {
                w.create_element("ModelExchange")
                    .with_attributes(common)
                    .with_attribute(("completedIntegratorStepNotNeeded", "true"))
                    .write_empty()?;
            }
            if caps.co_simulation {
                w.create_element("CoSimulation")
                    .with_attributes(common)
                    .with_attribute((
                        "canHandleVariableCommunicationStepSize",
                        flag(caps.variable_step_size),
                    ))
                    .write_empty()?;
            }
            write_units_and_types(w, d, Version::Fmi2)?;
            write_categories_and_experiment(w, d)?;
            w.create_element("ModelVariables")
                .write_inner_content(|w| {
                    for v in vars {
                        write_variable(w, vars, v)?;
                    }
                    Ok(())
                })?;
            let (outputs, ders, initial) =
                (outputs(vars), derivatives(vars), initial_unknowns(vars));
            w.create_element("ModelStructure")
                .write_inner_content(|w| {
                    if !outputs.is_empty() {
                        write_unknowns(w, vars, "Outputs", &outputs, true)?;
                    }
                    if !ders.is_empty() {
                        write_unknowns(w, vars, "Derivatives", &ders, true)?;
                    }
                    // Initial unknowns depend also on the parameters: no dependencies attribute.
                    if !initial.is_empty() {
                        write_unknowns(w, vars, "InitialUnknowns", &initial, false)?;
                    }
                    Ok(())
                })?;
            Ok(())
        })?;
    finish(w)
}

// FMI 3.0.

/// FMI 3.0 dependencies: value references.
fn dependencies3<K: Key>(vars: &'static [Variable<K>], deps: &[K]) -> String {
    sorted_list(deps.iter().filter_map(|&k| vr(vars, k)).collect())
}

fn write_variable3<K: Key, W: io::Write>(
    w: &mut Writer<W>,
    vars: &'static [Variable<K>],
    v: &Variable<K>,
) -> io::Result<()> {
    let mut attrs: Vec<(&str, String)> = vec![
        ("name", v.name.to_string()),
        ("valueReference", v.vr.to_string()),
        ("description", v.description.to_string()),
        ("causality", v.causality.name().to_string()),
        ("variability", v.variability.name().to_string()),
    ];
    if let Some(initial) = v.initial.name() {
        attrs.push(("initial", initial.to_string()));
    }
    let derivative = match v.role {
        Role::Derivative(of) => Some(vr(vars, of).map(|i| i.to_string()).unwrap_or_default()),
        _ => None,
    };
    attrs.extend(type_attributes(v, derivative));
    w.create_element(v.ty.fmi3_name())
        .with_attributes(attrs.iter().map(|(k, s)| (*k, s.as_str())))
        .write_empty()?;
    Ok(())
}

fn write_unknowns3<K: Key, W: io::Write>(
    w: &mut Writer<W>,
    vars: &'static [Variable<K>],
    tag: &str,
    rows: &[&Variable<K>],
    with_deps: bool,
) -> io::Result<()> {
    for v in rows {
        let vr_text = v.vr.to_string();
        let mut el = w
            .create_element(tag)
            .with_attribute(("valueReference", vr_text.as_str()));
        let deps = v
            .depends_on
            .filter(|_| with_deps)
            .map(|d| dependencies3(vars, d));
        if let Some(d) = &deps {
            el = el.with_attribute(("dependencies", d.as_str()));
        }
        el.write_empty()?;
    }
    Ok(())
}

fn generate3<M: FmiModel>(token: &str) -> io::Result<String> {
    let (d, vars) = (M::description(), M::variables());
    let caps = d.capabilities;
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
    let dd = flag(caps.directional_derivatives);
    w.create_element("fmiModelDescription")
        .with_attribute(("fmiVersion", FMI3_VERSION))
        .with_attribute(("modelName", d.model_name))
        .with_attribute(("instantiationToken", token))
        .with_attribute(("description", d.description))
        .with_attribute(("version", M::MODEL_VERSION))
        .with_attribute((
            "generationTool",
            concat!("relief_valve ", env!("CARGO_PKG_VERSION")),
        ))
        .with_attribute(("variableNamingConvention", "flat"))
        .write_inner_content(|w| {
            let common = [
                ("modelIdentifier", d.model_identifier),
                ("canGetAndSetFMUState", "true"),
                ("canSerializeFMUState", "true"),
                ("providesDirectionalDerivatives", dd),
            ];
            if caps.model_exchange {
                w.create_element("ModelExchange")
                    .with_attributes(common)
                    .with_attribute(("needsCompletedIntegratorStep", "false"))
                    .write_empty()?;
            }
            if caps.co_simulation {
                let events = flag(caps.event_mode);
                w.create_element("CoSimulation")
                    .with_attributes(common)
                    .with_attribute((
                        "canHandleVariableCommunicationStepSize",
                        flag(caps.variable_step_size),
                    ))
                    .with_attribute(("hasEventMode", events))
                    .with_attribute(("mightReturnEarlyFromDoStep", events))
                    .write_empty()?;
            }
            write_units_and_types(w, d, Version::Fmi3)?;
            write_categories_and_experiment(w, d)?;
            w.create_element("ModelVariables")
                .write_inner_content(|w| {
                    for v in vars {
                        write_variable3(w, vars, v)?;
                    }
                    Ok(())
                })?;
            let (outputs, ders, initial) =
                (outputs(vars), derivatives(vars), initial_unknowns(vars));
            let indicators = with_role(vars, |v| v.role == Role::EventIndicator);
            w.create_element("ModelStructure")
                .write_inner_content(|w| {
                    write_unknowns3(w, vars, "Output", &outputs, true)?;
                    write_unknowns3(w, vars, "ContinuousStateDerivative", &ders, true)?;
                    write_unknowns3(w, vars, "InitialUnknown", &initial, false)?;
                    write_unknowns3(w, vars, "EventIndicator", &indicators, true)?;
                    Ok(())
                })?;
            Ok(())
        })?;
    finish(w)
}

/// 128-bit FNV-1a.
fn fnv1a_128(bytes: &[u8]) -> u128 {
    const OFFSET: u128 = 0x6c62_272e_07bb_0142_62b8_2175_6295_c58d;
    const PRIME: u128 = 0x0000_0000_0100_0000_0000_0000_0000_013b;
    bytes
        .iter()
        .fold(OFFSET, |h, &b| (h ^ u128::from(b)).wrapping_mul(PRIME))
}

fn guid_of(hash: u128) -> String {
    let h = format!("{hash:032x}");
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &h[0..8],
        &h[8..12],
        &h[12..16],
        &h[16..20],
        &h[20..32]
    )
}

fn hash_of(text: io::Result<String>) -> String {
    match text {
        Ok(text) => guid_of(fnv1a_128(text.as_bytes())),
        // Writing to a Vec cannot fail; should it, no importer's guid can match this one.
        Err(_) => GUID_PLACEHOLDER.to_string(),
    }
}

/// The guid: the hash of the description generated with a placeholder guid.
pub fn guid<M: FmiModel>() -> String {
    hash_of(generate::<M>(GUID_PLACEHOLDER))
}

/// The FMI 3.0 instantiation token: the hash of the FMI 3.0 description generated with a
/// placeholder token.
pub fn instantiation_token<M: FmiModel>() -> String {
    hash_of(generate3::<M>(GUID_PLACEHOLDER))
}

/// The guid (FMI 2.0) or instantiation token (FMI 3.0).
pub fn token<M: FmiModel>(version: Version) -> String {
    match version {
        Version::Fmi2 => guid::<M>(),
        Version::Fmi3 => instantiation_token::<M>(),
    }
}

/// The complete `modelDescription.xml`.
pub fn model_description<M: FmiModel>() -> io::Result<String> {
    generate::<M>(&guid::<M>())
}

/// The complete FMI 3.0 `modelDescription.xml`.
pub fn model_description_fmi3<M: FmiModel>() -> io::Result<String> {
    generate3::<M>(&instantiation_token::<M>())
}

/// The description of a version.
pub fn of_version<M: FmiModel>(version: Version) -> io::Result<String> {
    match version {
        Version::Fmi2 => model_description::<M>(),
        Version::Fmi3 => model_description_fmi3::<M>(),
    }
}

/// The model's table and description agree: the table's invariants hold, every unit and
/// display unit a variable names is defined, and every declared type exists.
pub fn check<M: FmiModel>() -> Result<(), String> {
    let (d, vars) = (M::description(), M::variables());
    super::variables::check_table(vars)?;
    for v in vars {
        if let Some(u) = v.unit {
            let unit = d
                .unit(u)
                .ok_or_else(|| format!("{}: unit {u} is not defined", v.name))?;
            if let Some(du) = v.display_unit
                && !unit.display.iter().any(|x| x.name == du)
            {
                return Err(format!("{}: {du} is not a display unit of {u}", v.name));
            }
        }
        if let Some(t) = v.declared_type
            && d.enumeration(t).is_none()
        {
            return Err(format!("{}: type {t} is not defined", v.name));
        }
    }
    let states = super::variables::states(vars).count();
    let indicators = super::variables::event_indicators(vars).count();
    if states != M::NUMBER_OF_STATES || indicators != M::NUMBER_OF_EVENT_INDICATORS {
        return Err(format!(
            "the table has {states} states and {indicators} event indicators, the model says {} and {}",
            M::NUMBER_OF_STATES,
            M::NUMBER_OF_EVENT_INDICATORS
        ));
    }
    Ok(())
}

/// The variables that have a start value in the XML (for documentation and tests).
pub fn variables_with_start<M: FmiModel>() -> impl Iterator<Item = &'static Variable<M::Key>> {
    M::variables()
        .iter()
        .filter(|v| v.initial != Initial::Calculated && v.start.is_some())
}
