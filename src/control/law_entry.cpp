#include "safetwist/control/law_entry.hpp"

namespace safetwist::control {

std::string flowNumbers(const Vector& v) {
  if (v.size() > 0 && (v.array() == v[0]).all()) return formatNumber(v[0]);
  std::string out = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) out += (i ? ", " : "") + formatNumber(v[i]);
  return out + "]";
}

std::string controllerBlock(const std::string& type,
                            const std::vector<std::pair<std::string, Vector>>& gains) {
  std::string out = "controller={type: " + type;
  for (const auto& [key, value] : gains) out += ", " + key + ": " + flowNumbers(value);
  return out + "}";
}

}  // namespace safetwist::control
