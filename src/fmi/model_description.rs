//! `modelDescription.xml`, written with quick-xml from a model's [`Description`]: its facts, units and
//! variable table; the GUID is a hash of the rest of the document, so any change of the interface
//! changes it, and fmi2Instantiate recognises the interface a master asks for by it.

use super::variables::{Causality, Kind, Table, Unit};
use super::{LogCategory, ModelInfo};
use quick_xml::Writer;
use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};
use std::sync::Arc;

/// A model's interface as its model description states it.
#[derive(Debug, Clone)]
pub struct Description {
    pub info: ModelInfo,
    pub units: &'static [Unit],
    pub table: Arc<Table>,
    guid: String,
}

impl Description {
    pub fn new(info: ModelInfo, units: &'static [Unit], table: Table) -> Description {
        let guid = guid_of(&write_document(&info, units, &table, ""));
        Description { info, units, table: Arc::new(table), guid }
    }

    /// The GUID of the model description (what fmi2Instantiate is given).
    pub fn guid(&self) -> &str {
        &self.guid
    }

    /// `modelDescription.xml`.
    pub fn xml(&self) -> String {
        write_document(&self.info, self.units, &self.table, &self.guid)
    }
}

/// A GUID-shaped 128-bit FNV-1a hash of the text.
fn guid_of(text: &str) -> String {
    let fnv = |seed: u64| super::fmu_states::fnv1a_64(text.as_bytes(), seed);
    let (a, b) = (fnv(0xcbf2_9ce4_8422_2325), fnv(0x8422_2325_cbf2_9ce4));
    format!(
        "{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}",
        a >> 32,
        (a >> 16) & 0xffff,
        a & 0xffff,
        b >> 48,
        b & 0xffff_ffff_ffff
    )
}

/// Formats a real so that it reads back exactly.
fn real(value: f64) -> String {
    format!("{value:?}")
}

fn write_document(info: &ModelInfo, units: &[Unit], table: &Table, guid: &str) -> String {
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    let emit = |w: &mut Writer<Vec<u8>>, event: Event| w.write_event(event).expect("writing to memory");
    emit(&mut w, Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)));

    let mut root = BytesStart::new("fmiModelDescription");
    root.push_attribute(("fmiVersion", "2.0"));
    root.push_attribute(("modelName", info.model_name.as_str()));
    if !guid.is_empty() {
        root.push_attribute(("guid", guid));
    }
    root.push_attribute(("description", info.description.as_str()));
    root.push_attribute(("author", info.author.as_str()));
    root.push_attribute(("version", info.version.as_str()));
    root.push_attribute(("generationTool", info.generation_tool.as_str()));
    root.push_attribute(("variableNamingConvention", "flat"));
    root.push_attribute(("numberOfEventIndicators", "0"));
    emit(&mut w, Event::Start(root));

    let mut cs = BytesStart::new("CoSimulation");
    for (name, value) in [
        ("modelIdentifier", info.model_identifier.as_str()),
        ("needsExecutionTool", "false"),
        ("canHandleVariableCommunicationStepSize", "true"),
        ("canInterpolateInputs", "true"),
        ("maxOutputDerivativeOrder", "0"),
        ("canRunAsynchronuously", "false"),
        ("canBeInstantiatedOnlyOncePerProcess", "false"),
        ("canNotUseMemoryManagementFunctions", "true"),
        ("canGetAndSetFMUstate", "true"),
        ("canSerializeFMUstate", "true"),
        ("providesDirectionalDerivative", "false"),
    ] {
        cs.push_attribute((name, value));
    }
    emit(&mut w, Event::Empty(cs));

    emit(&mut w, Event::Start(BytesStart::new("UnitDefinitions")));
    for unit in units {
        let mut element = BytesStart::new("Unit");
        element.push_attribute(("name", unit.name));
        emit(&mut w, Event::Start(element));
        let mut base = BytesStart::new("BaseUnit");
        for (name, exponent) in unit.base {
            base.push_attribute((*name, exponent.to_string().as_str()));
        }
        emit(&mut w, Event::Empty(base));
        for (name, factor) in unit.display {
            let mut display = BytesStart::new("DisplayUnit");
            display.push_attribute(("name", *name));
            display.push_attribute(("factor", real(*factor).as_str()));
            emit(&mut w, Event::Empty(display));
        }
        emit(&mut w, Event::End(BytesEnd::new("Unit")));
    }
    emit(&mut w, Event::End(BytesEnd::new("UnitDefinitions")));

    emit(&mut w, Event::Start(BytesStart::new("LogCategories")));
    for category in LogCategory::ALL {
        let mut element = BytesStart::new("Category");
        element.push_attribute(("name", category.name()));
        element.push_attribute(("description", category.description()));
        emit(&mut w, Event::Empty(element));
    }
    emit(&mut w, Event::End(BytesEnd::new("LogCategories")));

    let mut experiment = BytesStart::new("DefaultExperiment");
    experiment.push_attribute(("startTime", real(info.start_time).as_str()));
    experiment.push_attribute(("stopTime", real(info.stop_time).as_str()));
    experiment.push_attribute(("stepSize", real(info.step_size).as_str()));
    emit(&mut w, Event::Empty(experiment));

    emit(&mut w, Event::Start(BytesStart::new("ModelVariables")));
    for variable in table.variables() {
        let mut element = BytesStart::new("ScalarVariable");
        element.push_attribute(("name", variable.name.as_str()));
        element.push_attribute(("valueReference", variable.value_reference.to_string().as_str()));
        element.push_attribute(("description", variable.description.as_str()));
        element.push_attribute(("causality", variable.causality.name()));
        element.push_attribute(("variability", variable.variability.name()));
        if let Some(initial) = variable.initial() {
            element.push_attribute(("initial", initial));
        }
        emit(&mut w, Event::Start(element));
        let mut kind = BytesStart::new(variable.kind.type_name());
        match &variable.kind {
            Kind::Real { start, unit, display_unit, min, max } => {
                if let Some(start) = start {
                    kind.push_attribute(("start", real(*start).as_str()));
                }
                if let Some(unit) = unit {
                    kind.push_attribute(("unit", *unit));
                }
                if let Some(display) = display_unit {
                    kind.push_attribute(("displayUnit", *display));
                }
                if let Some(min) = min {
                    kind.push_attribute(("min", real(*min).as_str()));
                }
                if let Some(max) = max {
                    kind.push_attribute(("max", real(*max).as_str()));
                }
            }
            Kind::Integer { start, min, max } => {
                if let Some(start) = start {
                    kind.push_attribute(("start", start.to_string().as_str()));
                }
                if let Some(min) = min {
                    kind.push_attribute(("min", min.to_string().as_str()));
                }
                if let Some(max) = max {
                    kind.push_attribute(("max", max.to_string().as_str()));
                }
            }
            Kind::Boolean { start } => {
                if let Some(start) = start {
                    kind.push_attribute(("start", if *start { "true" } else { "false" }));
                }
            }
            Kind::String { start } => {
                if let Some(start) = start {
                    kind.push_attribute(("start", start.as_str()));
                }
            }
        }
        emit(&mut w, Event::Empty(kind));
        emit(&mut w, Event::End(BytesEnd::new("ScalarVariable")));
    }
    emit(&mut w, Event::End(BytesEnd::new("ModelVariables")));

    // Outputs have no direct feedthrough from the inputs (they follow the state), so no dependencies.
    let outputs: Vec<usize> = table
        .variables()
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, _)| i + 1)
        .collect();
    emit(&mut w, Event::Start(BytesStart::new("ModelStructure")));
    for section in ["Outputs", "InitialUnknowns"] {
        emit(&mut w, Event::Start(BytesStart::new(section)));
        for index in &outputs {
            let mut unknown = BytesStart::new("Unknown");
            unknown.push_attribute(("index", index.to_string().as_str()));
            if section == "Outputs" {
                unknown.push_attribute(("dependencies", ""));
            }
            emit(&mut w, Event::Empty(unknown));
        }
        emit(&mut w, Event::End(BytesEnd::new(section)));
    }
    emit(&mut w, Event::End(BytesEnd::new("ModelStructure")));
    emit(&mut w, Event::End(BytesEnd::new("fmiModelDescription")));
    let mut text = String::from_utf8(w.into_inner()).expect("UTF-8");
    text.push('\n');
    text
}
