//! `modelDescription.xml` of both FMUs, generated from the variable table with quick-xml: FMI 2.0
//! ([`model_description`]) and FMI 3.0 ([`model_description_fmi3`]). The FMI 2.0 guid and the
//! FMI 3.0 instantiation token are 128-bit FNV-1a hashes of their description without them, so
//! they change whenever the description does; the shared library computes the same values and
//! refuses instantiation with others.

use std::io;

use quick_xml::Writer;
use quick_xml::events::{BytesDecl, Event};

use super::logging::CATEGORIES;
use super::variables::{Initial, Role, VARIABLES, Var, VarType, Variable, index, vr};

pub const MODEL_NAME: &str = "ReliefValve";
pub const MODEL_IDENTIFIER: &str = "ReliefValve";
pub const FMI_VERSION: &str = "2.0";
pub const FMI3_VERSION: &str = "3.0";
/// Whether the FMUs provide directional derivatives (the analytic Jacobian).
pub const PROVIDES_DIRECTIONAL_DERIVATIVES: bool = true;
pub const NUMBER_OF_EVENT_INDICATORS: usize = 2;

/// The default experiment (issue 3): 0 → 20 with a step of 1e-3.
pub const START_TIME: f64 = 0.0;
pub const STOP_TIME: f64 = 20.0;
pub const STEP_SIZE: f64 = 1e-3;
pub const TOLERANCE: f64 = 1e-10;

const GUID_PLACEHOLDER: &str = "{00000000-0000-0000-0000-000000000000}";

/// A number as the XML shows it: the shortest text that reads back as the same f64.
pub fn number(x: f64) -> String {
    let plain = format!("{x}");
    let sci = format!("{x:e}");
    if plain.len() <= sci.len() { plain } else { sci }
}

/// Numbers sorted and separated by spaces, as a `dependencies` attribute.
fn sorted_list<T: Ord + ToString>(mut items: Vec<T>) -> String {
    items.sort_unstable();
    items.iter().map(T::to_string).collect::<Vec<_>>().join(" ")
}

/// FMI 2.0 dependencies: 1-based indices into `ModelVariables`.
fn dependencies(deps: &[Var]) -> String {
    sorted_list(deps.iter().filter_map(|&k| index(k)).collect())
}

fn write_variable<W: io::Write>(w: &mut Writer<W>, v: &Variable) -> io::Result<()> {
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
        let mut attrs: Vec<(&str, String)> = Vec::new();
        if let Role::Derivative(of) = v.role {
            attrs.push((
                "derivative",
                index(of).map(|i| i.to_string()).unwrap_or_default(),
            ));
        }
        if v.initial.has_start()
            && let Some(start) = v.start
        {
            let text = match v.ty {
                VarType::Real => number(start),
                VarType::Integer => format!("{}", start as i64),
            };
            attrs.push(("start", text));
        }
        if let Some(nominal) = v.nominal {
            attrs.push(("nominal", number(nominal)));
        }
        w.create_element(v.ty.name())
            .with_attributes(attrs.iter().map(|(k, s)| (*k, s.as_str())))
            .write_empty()?;
        Ok(())
    })?;
    Ok(())
}

fn write_unknowns<W: io::Write>(
    w: &mut Writer<W>,
    tag: &str,
    rows: &[&Variable],
    with_deps: bool,
) -> io::Result<()> {
    w.create_element(tag).write_inner_content(|w| {
        for v in rows {
            let i = index(v.key).map(|i| i.to_string()).unwrap_or_default();
            let mut el = w
                .create_element("Unknown")
                .with_attribute(("index", i.as_str()));
            let deps = v.depends_on.filter(|_| with_deps).map(dependencies);
            if let Some(d) = &deps {
                el = el.with_attribute(("dependencies", d.as_str()));
            }
            el.write_empty()?;
        }
        Ok(())
    })?;
    Ok(())
}

/// `LogCategories` and `DefaultExperiment`, the same in both versions.
fn write_categories_and_experiment<W: io::Write>(w: &mut Writer<W>) -> io::Result<()> {
    w.create_element("LogCategories").write_inner_content(|w| {
        for (name, description) in CATEGORIES {
            w.create_element("Category")
                .with_attribute(("name", name))
                .with_attribute(("description", description))
                .write_empty()?;
        }
        Ok(())
    })?;
    let (start, stop) = (number(START_TIME), number(STOP_TIME));
    let (tol, step) = (number(TOLERANCE), number(STEP_SIZE));
    w.create_element("DefaultExperiment")
        .with_attribute(("startTime", start.as_str()))
        .with_attribute(("stopTime", stop.as_str()))
        .with_attribute(("tolerance", tol.as_str()))
        .with_attribute(("stepSize", step.as_str()))
        .write_empty()?;
    Ok(())
}

/// The unknowns of the model structure, by role, in table order.
fn outputs() -> Vec<&'static Variable> {
    VARIABLES
        .iter()
        .filter(|v| v.role == Role::Output)
        .collect()
}

fn derivatives() -> Vec<&'static Variable> {
    VARIABLES
        .iter()
        .filter(|v| matches!(v.role, Role::Derivative(_)))
        .collect()
}

fn initial_unknowns() -> Vec<&'static Variable> {
    VARIABLES
        .iter()
        .filter(|v| {
            matches!(v.role, Role::Output | Role::Derivative(_)) && v.initial == Initial::Calculated
        })
        .collect()
}

fn generate(guid: &str) -> io::Result<String> {
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
    let version = env!("CARGO_PKG_VERSION");
    let nz = NUMBER_OF_EVENT_INDICATORS.to_string();
    w.create_element("fmiModelDescription")
        .with_attribute(("fmiVersion", FMI_VERSION))
        .with_attribute(("modelName", MODEL_NAME))
        .with_attribute(("guid", guid))
        .with_attribute((
            "description",
            "Hybrid pressure relief valve (impacting, chattering) with the Nordmark-Piiroinen chatter bypass",
        ))
        .with_attribute(("version", version))
        .with_attribute(("generationTool", concat!("relief_valve ", env!("CARGO_PKG_VERSION"))))
        .with_attribute(("variableNamingConvention", "flat"))
        .with_attribute(("numberOfEventIndicators", nz.as_str()))
        .write_inner_content(|w| {
            let common = [
                ("modelIdentifier", MODEL_IDENTIFIER),
                ("canNotUseMemoryManagementFunctions", "true"),
                ("canGetAndSetFMUstate", "true"),
                ("canSerializeFMUstate", "true"),
                ("providesDirectionalDerivative", flag(PROVIDES_DIRECTIONAL_DERIVATIVES)),
            ];
            w.create_element("ModelExchange")
                .with_attributes(common)
                .with_attribute(("completedIntegratorStepNotNeeded", "true"))
                .write_empty()?;
            w.create_element("CoSimulation")
                .with_attributes(common)
                .with_attribute(("canHandleVariableCommunicationStepSize", "true"))
                .write_empty()?;
            write_categories_and_experiment(w)?;
            w.create_element("ModelVariables").write_inner_content(|w| {
                for v in VARIABLES {
                    write_variable(w, v)?;
                }
                Ok(())
            })?;
            let (outputs, ders, initial) = (outputs(), derivatives(), initial_unknowns());
            w.create_element("ModelStructure").write_inner_content(|w| {
                write_unknowns(w, "Outputs", &outputs, true)?;
                write_unknowns(w, "Derivatives", &ders, true)?;
                // Initial unknowns depend also on the parameters: no dependencies attribute.
                write_unknowns(w, "InitialUnknowns", &initial, false)?;
                Ok(())
            })?;
            Ok(())
        })?;
    let mut text = String::from_utf8(w.into_inner()).map_err(io::Error::other)?;
    text.push('\n');
    Ok(text)
}

/// FMI 3.0 dependencies: value references.
fn dependencies3(deps: &[Var]) -> String {
    sorted_list(deps.iter().filter_map(|&k| vr(k)).collect())
}

fn write_variable3<W: io::Write>(w: &mut Writer<W>, v: &Variable) -> io::Result<()> {
    let vr_text = v.vr.to_string();
    let mut attrs: Vec<(&str, String)> = vec![
        ("name", v.name.to_string()),
        ("valueReference", vr_text),
        ("description", v.description.to_string()),
        ("causality", v.causality.name().to_string()),
        ("variability", v.variability.name().to_string()),
    ];
    if let Some(initial) = v.initial.name() {
        attrs.push(("initial", initial.to_string()));
    }
    if v.initial.has_start()
        && let Some(start) = v.start
    {
        let text = match v.ty {
            VarType::Real => number(start),
            VarType::Integer => format!("{}", start as i64),
        };
        attrs.push(("start", text));
    }
    if let Some(nominal) = v.nominal {
        attrs.push(("nominal", number(nominal)));
    }
    if let Role::Derivative(of) = v.role {
        attrs.push((
            "derivative",
            vr(of).map(|i| i.to_string()).unwrap_or_default(),
        ));
    }
    w.create_element(v.ty.fmi3_name())
        .with_attributes(attrs.iter().map(|(k, s)| (*k, s.as_str())))
        .write_empty()?;
    Ok(())
}

fn write_unknowns3<W: io::Write>(
    w: &mut Writer<W>,
    tag: &str,
    rows: &[&Variable],
    with_deps: bool,
) -> io::Result<()> {
    for v in rows {
        let vr_text = v.vr.to_string();
        let mut el = w
            .create_element(tag)
            .with_attribute(("valueReference", vr_text.as_str()));
        let deps = v.depends_on.filter(|_| with_deps).map(dependencies3);
        if let Some(d) = &deps {
            el = el.with_attribute(("dependencies", d.as_str()));
        }
        el.write_empty()?;
    }
    Ok(())
}

fn flag(b: bool) -> &'static str {
    if b { "true" } else { "false" }
}

fn generate3(token: &str) -> io::Result<String> {
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
    let version = env!("CARGO_PKG_VERSION");
    let dd = flag(PROVIDES_DIRECTIONAL_DERIVATIVES);
    w.create_element("fmiModelDescription")
        .with_attribute(("fmiVersion", FMI3_VERSION))
        .with_attribute(("modelName", MODEL_NAME))
        .with_attribute(("instantiationToken", token))
        .with_attribute((
            "description",
            "Hybrid pressure relief valve (impacting, chattering) with the Nordmark-Piiroinen chatter bypass",
        ))
        .with_attribute(("version", version))
        .with_attribute(("generationTool", concat!("relief_valve ", env!("CARGO_PKG_VERSION"))))
        .with_attribute(("variableNamingConvention", "flat"))
        .write_inner_content(|w| {
            let common = [
                ("modelIdentifier", MODEL_IDENTIFIER),
                ("canGetAndSetFMUState", "true"),
                ("canSerializeFMUState", "true"),
                ("providesDirectionalDerivatives", dd),
            ];
            w.create_element("ModelExchange")
                .with_attributes(common)
                .with_attribute(("needsCompletedIntegratorStep", "false"))
                .write_empty()?;
            w.create_element("CoSimulation")
                .with_attributes(common)
                .with_attribute(("canHandleVariableCommunicationStepSize", "true"))
                .with_attribute(("hasEventMode", "true"))
                .with_attribute(("mightReturnEarlyFromDoStep", "true"))
                .write_empty()?;
            write_categories_and_experiment(w)?;
            w.create_element("ModelVariables").write_inner_content(|w| {
                for v in VARIABLES {
                    write_variable3(w, v)?;
                }
                Ok(())
            })?;
            let (outputs, ders, initial) = (outputs(), derivatives(), initial_unknowns());
            let indicators: Vec<&Variable> = VARIABLES.iter().filter(|v| v.role == Role::EventIndicator).collect();
            w.create_element("ModelStructure").write_inner_content(|w| {
                write_unknowns3(w, "Output", &outputs, true)?;
                write_unknowns3(w, "ContinuousStateDerivative", &ders, true)?;
                write_unknowns3(w, "InitialUnknown", &initial, false)?;
                write_unknowns3(w, "EventIndicator", &indicators, true)?;
                Ok(())
            })?;
            Ok(())
        })?;
    let mut text = String::from_utf8(w.into_inner()).map_err(io::Error::other)?;
    text.push('\n');
    Ok(text)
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

/// The guid: the hash of the description generated with a placeholder guid.
pub fn guid() -> String {
    match generate(GUID_PLACEHOLDER) {
        Ok(text) => guid_of(fnv1a_128(text.as_bytes())),
        // Writing to a Vec cannot fail; should it, no importer's guid can match this one.
        Err(_) => GUID_PLACEHOLDER.to_string(),
    }
}

/// The FMI 3.0 instantiation token: the hash of the FMI 3.0 description generated with a
/// placeholder token.
pub fn instantiation_token() -> String {
    match generate3(GUID_PLACEHOLDER) {
        Ok(text) => guid_of(fnv1a_128(text.as_bytes())),
        Err(_) => GUID_PLACEHOLDER.to_string(),
    }
}

/// The complete FMI 3.0 `modelDescription.xml`.
pub fn model_description_fmi3() -> io::Result<String> {
    generate3(&instantiation_token())
}

/// The complete `modelDescription.xml`.
pub fn model_description() -> io::Result<String> {
    generate(&guid())
}

/// The variables that have a start value in the XML (for documentation and tests).
pub fn variables_with_start() -> impl Iterator<Item = &'static Variable> {
    VARIABLES
        .iter()
        .filter(|v| v.initial != Initial::Calculated && v.start.is_some())
}
