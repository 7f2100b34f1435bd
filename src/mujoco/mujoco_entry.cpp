// The registry entry of `robot.type: mujoco` (registry/builtin.hpp): an MJCF or URDF file
// read by MuJoCo, and the plant MuJoCo steps itself for `integrator: {method: mujoco}`.

#include <memory>
#include <string>

#include "safetwist/mujoco/mujoco_model.hpp"
#include "safetwist/mujoco/mujoco_plant.hpp"

#include "loading.hpp"

namespace safetwist::mujoco {

model::ModelEntry mujocoEntry() {
  model::ModelEntry e;
  e.name = "mujoco";
  e.summary = "any chain of hinge and slide joints from an MJCF or URDF file, computed by MuJoCo";
  e.documentation =
      "Any chain of hinge and slide joints described by an MJCF or URDF file, with its "
      "dynamics computed by MuJoCo 4.1 (include/safetwist/mujoco/mujoco_model.hpp): M = "
      "MuJoCo's mass matrix (with armature), bias = qfrc_bias - qfrc_passive (joint damping is "
      "the viscous friction), inverse dynamics M a + bias. Contacts, joint limits and friction "
      "loss are not part of the model, nor are the forces of the file's actuators (an "
      "actuator's armature and damping are the joint's, in M and the bias). As the robot, it "
      "is integrated by the simulator's integrator, or stepped by MuJoCo itself with "
      "`integrator: {method: mujoco}`, whose plant disables the file's actuators unless "
      "`integrator.file_actuators` is `keep`. n is the file's number of joints.";
  e.schema = ParameterSchema({
      {.key = "file",
       .shape = ParameterShape::kText,
       .text = "the model file (MJCF or URDF), relative to the scenario file; "
               "`models/planar3r_paper.xml` is the paper's arm, `models/panda.xml` and "
               "`models/panda.urdf` a 7-DoF Franka Panda (models/README.md)"},
  });
  e.dof_source = model::DofSource::kFile;
  e.example.setWord("file", "models/planar3r_paper.xml");
  e.make = [](const ParameterValues& v, const model::ModelContext& context) {
    return model::makeFileModel(v, context, "mujoco", "MJCF or URDF", [](const std::string& file) {
      return std::unique_ptr<model::DynamicsModel>(std::make_unique<MujocoModel>(file));
    });
  };
  e.plant_stepper = [](const model::DynamicsModel&, const std::string& file,
                       const model::PlantOptions& options) -> std::unique_ptr<model::PlantStepper> {
    return std::make_unique<MujocoPlant>(file, options);
  };
  // Joints with jnt_range / jnt_actfrcrange, and for a URDF the <limit velocity> MuJoCo drops
  // (mujoco_description.cpp).
  e.describe = [](const std::string& file) { return detail::describeFile(file); };
  return e;
}

}  // namespace safetwist::mujoco
