//! A published design of an absorber: values for some of its parameters,
//! declared on the model beside the variables they set. build-fmu writes
//! each as a parameter set of the model's SSP packages.

use model_description::Value;

/// One design: a named set of parameter values, for one car.
#[derive(Clone, Copy, Debug)]
pub struct Design {
    /// The parameter set's name (`DesignFocus`).
    pub name: &'static str,
    /// The car it was designed for: an id of `crate::vehicle::presets::CARS`.
    pub car: &'static str,
    pub source: &'static str,
    /// Values by variable name, in groups (a generator's, the drive's).
    pub values: &'static [&'static [(&'static str, Value)]],
}

impl Design {
    /// Every value, in group order.
    pub fn values(&self) -> impl Iterator<Item = (&'static str, Value)> + '_ {
        self.values.iter().flat_map(|group| group.iter().copied())
    }
}
