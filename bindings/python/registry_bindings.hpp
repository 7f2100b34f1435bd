#pragma once
// The registries (registry/builtin.hpp) in Python: every registered entry with its name,
// summary, documentation and parameter schema, and a factory that builds any registered
// entry from a dict of parameters through its schema (the scenario loader's validation and
// messages). Part of the `safetwist._safetwist` module; python/safetwist/__init__.py
// generates one documented callable per entry from what is bound here.
#include <pybind11/pybind11.h>

#include "safetwist/common/parameters.hpp"

namespace safetwist::python {

/// Binds the interfaces the registered entries are built as: ReferenceStage (shape()),
/// TorqueStage (filter()) and Trajectory (sample()). Before the classes that derive from them.
void bindInterfaces(pybind11::module_& m);

/// Binds ParameterSpec, ParameterSchema, the entry types and their registries on `m`, and
/// the translation of ParameterError into `config_error` with `key`, `index`, `message` and
/// `hint` attributes.
void bindRegistries(pybind11::module_& m, pybind11::handle config_error);

/// Complete values of `schema` as a dict: key -> float (one number), int (a whole number),
/// float64 array (a list), str (a word) or None (absent), in the schema's order; what
/// make_controller() and the other factories take back.
pybind11::dict toDict(const ParameterSchema& schema, const ParameterValues& values);

}  // namespace safetwist::python
