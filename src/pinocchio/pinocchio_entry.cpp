// The registry entry of `robot.type: pinocchio` (registry/builtin.hpp): a URDF file read by
// Pinocchio. No Pinocchio header here (they are all in pinocchio_model.cpp).

#include <memory>
#include <string>

#include "safetwist/pinocchio/pinocchio_model.hpp"

namespace safetwist::pinocchio {

model::ModelEntry pinocchioEntry() {
  model::ModelEntry e;
  e.name = "pinocchio";
  e.summary =
      "any fixed-base tree of revolute, continuous and prismatic joints from a URDF file, "
      "computed by Pinocchio";
  e.documentation =
      "Any fixed-base tree of revolute, continuous and prismatic joints described by a URDF "
      "file, with its dynamics computed by Pinocchio 4.1.0 "
      "(include/safetwist/pinocchio/pinocchio_model.hpp): inverse dynamics by RNEA, M by CRBA, "
      "bias = nonlinear effects (Coriolis, centrifugal, gravity (0, 0, -9.81)) + damping v "
      "(the URDF's `<dynamics damping>`), forward dynamics by ABA. The same equations as the "
      "`mujoco` type on the same URDF (MuJoCo turns `<dynamics damping>` into joint damping); "
      "`<dynamics friction>` is not part of either. Fixed joints are merged; a continuous "
      "joint is one angle; floating and planar joints are refused. The file's meshes are not "
      "read. n is the file's number of moving joints.";
  e.schema = ParameterSchema({
      {.key = "file",
       .shape = ParameterShape::kText,
       .text = "the URDF file, relative to the scenario file; `models/panda.urdf` is a "
               "7-DoF Franka Panda (models/README.md)"},
  });
  e.dof_source = model::DofSource::kFile;
  e.example.setWord("file", "models/panda.urdf");
  e.make = [](const ParameterValues& v, const model::ModelContext& context) {
    return model::makeFileModel(v, context, "pinocchio", "URDF", [](const std::string& file) {
      return std::unique_ptr<model::DynamicsModel>(std::make_unique<PinocchioModel>(file));
    });
  };
  e.describe = [](const std::string& file) { return describeUrdf(file); };
  return e;
}

}  // namespace safetwist::pinocchio
