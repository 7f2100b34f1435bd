#include "safetwist/model/model_entry.hpp"

#include <filesystem>

#include "safetwist/common/input_file.hpp"

namespace safetwist::model {

BuiltModel makeFileModel(
    const ParameterValues& values, const ModelContext& context, const std::string& type,
    const std::string& formats,
    const std::function<std::unique_ptr<DynamicsModel>(const std::string&)>& load) {
  std::filesystem::path file(values.word("file"));
  if (file.is_relative()) file = std::filesystem::path(context.directory) / file;
  // A FIFO or a device would block or never end in the model parser: refuse it unopened.
  if (pathKind(file.string()) == PathKind::kOther) {
    throw ParameterError("file", 0,
                         file.string() + " is " + describeNonRegular(file.string()) +
                             ", expected a regular file (" + formats + ")");
  }
  if (context.files_read) context.files_read->push_back(file.string());
  std::unique_ptr<DynamicsModel> model = load(file.string());
  if (context.expected_dof > 0 && model->dof() != context.expected_dof) {
    throw ParameterError("file", 0,
                         file.string() + " has " + std::to_string(model->dof()) +
                             " joints, the robot has " + std::to_string(context.expected_dof));
  }
  return {std::move(model), type + " " + file.filename().string(), file.string()};
}

}  // namespace safetwist::model
