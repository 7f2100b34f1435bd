#pragma once
/// \file
/// What a tracking law registers (registry/builtin.hpp): its `controller.type`, its
/// parameter schema, a factory, its comparison presets and its documentation. Adding a law is
/// its own header and source (the class, its gains struct with a StructSchema, an entry
/// function) plus one line in src/registry/builtin.cpp. Not real-time.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "safetwist/common/parameters.hpp"
#include "safetwist/common/types.hpp"
#include "safetwist/control/tracking_controller.hpp"
#include "safetwist/model/dynamics_model.hpp"

namespace safetwist::control {

/// What a comparison preset may take from the scenario it is compared on.
struct PresetContext {
  int dof = 0;
  /// The sliding-surface slope c of the scenario's law (n), so that every law compared
  /// shares one surface; 50 per joint when the law has no surface.
  Vector surface_slope;
  /// The scenario's super-twisting alpha (n), or 2 per joint when its law has none.
  Vector alpha;
  /// The scenario's controller.type.
  std::string base_type;
};

/// One named controller of `safetwist compare` (the CONTROLLER of CONTROLLER+SAFETY).
struct LawPreset {
  std::string name;
  /// One line for the documentation: the gains and why.
  std::string text;
  /// The --set assignments that turn the scenario's controller into this preset.
  std::function<std::vector<std::string>(const PresetContext&)> overrides;
};

struct TrackingLawEntry {
  std::string name;           ///< `controller.type`; the law's typeName()
  std::string summary;        ///< one line: what the law is
  std::string documentation;  ///< Markdown: the law's equations, before its key table
  ParameterSchema schema;     ///< its `controller.*` keys
  /// The law with complete, valid values (ParameterSchema::complete()) on a model; throws
  /// ParameterError for a check across parameters (e.g. gamma0 >= gamma_min).
  std::function<std::unique_ptr<TrackingController>(std::unique_ptr<model::DynamicsModel>,
                                                    const ParameterValues&)>
      make;
  std::vector<LawPreset> presets;  ///< at least one
};

/// "controller={type: TYPE, key: value, ...}": a preset's block. A list whose entries are all
/// equal is written as one number.
std::string controllerBlock(const std::string& type,
                            const std::vector<std::pair<std::string, Vector>>& gains);

/// One number when every entry of v is the same, else "[a, b, c]" (shortest round-trip).
std::string flowNumbers(const Vector& v);

}  // namespace safetwist::control
