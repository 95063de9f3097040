//! The description of a model's variables: the one table from which both `modelDescription.xml` and
//! the get/set checks are made. A model hands a [`Table`] in (built when the FMU is packaged and again
//! when it is instantiated, by the same code); the layer serves exactly what it lists.

use std::collections::HashMap;

/// fmi2ValueReference.
pub type ValueRef = u32;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    Input,
    Output,
}

impl Causality {
    pub fn name(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    /// Set before the end of initialization only.
    Fixed,
    /// May also change between steps.
    Tunable,
    Discrete,
    Continuous,
}

impl Variability {
    pub fn name(self) -> &'static str {
        match self {
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

/// The type of a variable, with its start value (parameters and inputs) or none (outputs).
#[derive(Debug, Clone, PartialEq)]
pub enum Kind {
    Real {
        start: Option<f64>,
        unit: Option<&'static str>,
        display_unit: Option<&'static str>,
        min: Option<f64>,
        max: Option<f64>,
    },
    Integer {
        start: Option<i32>,
        min: Option<i32>,
        max: Option<i32>,
    },
    Boolean {
        start: Option<bool>,
    },
    String {
        start: Option<String>,
    },
}

impl Kind {
    pub fn type_name(&self) -> &'static str {
        match self {
            Kind::Real { .. } => "Real",
            Kind::Integer { .. } => "Integer",
            Kind::Boolean { .. } => "Boolean",
            Kind::String { .. } => "String",
        }
    }

    pub fn has_start(&self) -> bool {
        match self {
            Kind::Real { start, .. } => start.is_some(),
            Kind::Integer { start, .. } => start.is_some(),
            Kind::Boolean { start } => start.is_some(),
            Kind::String { start } => start.is_some(),
        }
    }
}

/// One variable of the model.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    pub name: String,
    pub value_reference: ValueRef,
    pub description: String,
    pub causality: Causality,
    pub variability: Variability,
    pub kind: Kind,
}

impl Variable {
    /// The `initial` attribute: exact for parameters, calculated for outputs, none for inputs.
    pub fn initial(&self) -> Option<&'static str> {
        match self.causality {
            Causality::Parameter => Some("exact"),
            Causality::Output => Some("calculated"),
            Causality::Input => None,
        }
    }

    /// May this variable be set when the instance is in initialization (or instantiated)?
    pub fn settable_before_start(&self) -> bool {
        matches!(self.causality, Causality::Parameter | Causality::Input)
    }

    /// May this variable be set between steps?
    pub fn settable_while_stepping(&self) -> bool {
        self.causality == Causality::Input
            || (self.causality == Causality::Parameter && self.variability == Variability::Tunable)
    }
}

/// A unit of the UnitDefinitions: exponents of the SI base units and display units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unit {
    pub name: &'static str,
    /// (base unit attribute name, exponent): kg, m, s, A, K, mol, cd, rad.
    pub base: &'static [(&'static str, i32)],
    /// (name, factor): display = factor · value.
    pub display: &'static [(&'static str, f64)],
}

/// The variables of a model, in the order of the model description, found by value reference.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    variables: Vec<Variable>,
    /// (value reference, index in `variables`), sorted by value reference: a lookup is a binary
    /// search, a few comparisons at every get and set.
    by_reference: Vec<(ValueRef, usize)>,
}

impl Table {
    /// The table of `variables`; refused when two share a name or a value reference (the model
    /// description would be invalid, and a get or set ambiguous).
    pub fn new(variables: Vec<Variable>) -> Result<Table, String> {
        let mut names = HashMap::with_capacity(variables.len());
        for (index, variable) in variables.iter().enumerate() {
            if names.insert(variable.name.as_str(), index).is_some() {
                return Err(format!("two variables are named {}", variable.name));
            }
        }
        let mut by_reference: Vec<(ValueRef, usize)> =
            variables.iter().enumerate().map(|(index, v)| (v.value_reference, index)).collect();
        by_reference.sort_unstable();
        if let Some(pair) = by_reference.windows(2).find(|pair| pair[0].0 == pair[1].0) {
            return Err(format!(
                "{} and {} have the same value reference {}",
                variables[pair[0].1].name, variables[pair[1].1].name, pair[0].0
            ));
        }
        Ok(Table { variables, by_reference })
    }

    /// The variables in the order of the model description.
    pub fn variables(&self) -> &[Variable] {
        &self.variables
    }

    /// The variable of value reference `vr`.
    pub fn find(&self, vr: ValueRef) -> Option<&Variable> {
        self.index_of(vr).map(|index| &self.variables[index])
    }

    /// The position of the variable of value reference `vr` in [`Table::variables`].
    pub fn index_of(&self, vr: ValueRef) -> Option<usize> {
        let position = self.by_reference.binary_search_by_key(&vr, |&(reference, _)| reference).ok()?;
        Some(self.by_reference[position].1)
    }

    /// The variable named `name`.
    pub fn named(&self, name: &str) -> Option<&Variable> {
        self.variables.iter().find(|v| v.name == name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn real(name: &str, value_reference: ValueRef) -> Variable {
        Variable {
            name: name.into(),
            value_reference,
            description: String::new(),
            causality: Causality::Output,
            variability: Variability::Continuous,
            kind: Kind::Real { start: None, unit: None, display_unit: None, min: None, max: None },
        }
    }

    #[test]
    fn finds_each_variable_by_its_reference_in_any_order() {
        let table = Table::new(vec![real("c", 7), real("a", 1), real("b", 4)]).unwrap();
        for (name, vr) in [("a", 1), ("b", 4), ("c", 7)] {
            assert_eq!(table.find(vr).map(|v| v.name.as_str()), Some(name));
        }
        for missing in [0, 2, 5, 8, ValueRef::MAX] {
            assert!(table.find(missing).is_none(), "{missing}");
        }
        assert_eq!(table.variables()[0].name, "c", "the model description's order is kept");
        assert_eq!([7, 1, 4].map(|vr| table.index_of(vr)), [Some(0), Some(1), Some(2)]);
    }

    #[test]
    fn refuses_a_shared_reference_or_name() {
        let shared = Table::new(vec![real("a", 3), real("b", 1), real("c", 3)]).unwrap_err();
        assert_eq!(shared, "a and c have the same value reference 3");
        let named = Table::new(vec![real("a", 1), real("a", 2)]).unwrap_err();
        assert_eq!(named, "two variables are named a");
    }
}
