// The checks of a model file before MuJoCo reads it (loading.hpp): a regular file of bounded
// size, and the MJCF sizes that make MuJoCo allocate bounded.

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "safetwist/common/error.hpp"

#include "loading.hpp"

namespace safetwist::mujoco::detail {
namespace {

namespace fs = std::filesystem;

struct SizeLimit {
  std::string_view attribute;
  double limit;
  const char* why;
  bool byte_suffix = false;  ///< MuJoCo's <size memory="...">: a number of bytes, or K, M, G, ...
};

// MuJoCo allocates from these at load (mjModel) or in mj_makeData (mjData), whatever the
// model needs: nuser_* values per element of that kind, njmax rows (and njmax^2 entries of
// efc_AR), nconmax contacts, nstack numbers, nuserdata numbers, nkey keyframes, and (MuJoCo 3
// and later) `memory` bytes for mjData's arena and stack together.
constexpr SizeLimit kSizeLimits[] = {
    {"nuser_body", kMaxUserValues, "user values per body"},
    {"nuser_jnt", kMaxUserValues, "user values per joint"},
    {"nuser_geom", kMaxUserValues, "user values per geom"},
    {"nuser_site", kMaxUserValues, "user values per site"},
    {"nuser_cam", kMaxUserValues, "user values per camera"},
    {"nuser_tendon", kMaxUserValues, "user values per tendon"},
    {"nuser_actuator", kMaxUserValues, "user values per actuator"},
    {"nuser_sensor", kMaxUserValues, "user values per sensor"},
    {"njmax", kMaxConstraintRows, "constraint rows; MuJoCo allocates njmax^2 entries"},
    {"nconmax", kMaxContacts, "contacts"},
    {"nstack", kMaxStack, "numbers on MuJoCo's stack"},
    {"nuserdata", kMaxUserData, "user data numbers"},
    {"nkey", kMaxKeyframes, "keyframes"},
    {"memory", kMaxMemoryBytes, "bytes of MuJoCo's arena and stack", true},
};

// The factor of a `memory` suffix (MuJoCo: K, M, G, T, P, E; powers of 1024), 0 for none.
double byteSuffixFactor(char c) {
  const std::string_view suffixes = "KMGTPE";
  const std::size_t k = suffixes.find(c);
  if (k == std::string_view::npos) return 0.0;
  return std::pow(1024.0, static_cast<double>(k + 1));
}

std::string limitText(double v) {
  std::ostringstream out;
  out.precision(15);
  out << v;
  return out.str();
}

// "file:line:column" of text[offset].
std::string position(const std::string& file, const std::string& text, std::size_t offset) {
  long line = 1, column = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return file + ":" + std::to_string(line) + ":" + std::to_string(column);
}

bool isNameChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
         c == ':' || c == '-' || c == '.';
}

// The value of the attribute whose name starts at text[at] (name, optional blanks, '=',
// optional blanks, a quoted value), or false. value_at: the offset of the value.
bool attributeValue(const std::string& text, std::size_t at, std::size_t name_size,
                    std::string& value, std::size_t& value_at) {
  if (at > 0 && isNameChar(text[at - 1])) return false;
  std::size_t i = at + name_size;
  if (i < text.size() && isNameChar(text[i])) return false;
  while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
  if (i >= text.size() || text[i] != '=') return false;
  ++i;
  while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
  if (i >= text.size() || (text[i] != '"' && text[i] != '\'')) return false;
  const char quote = text[i++];
  const std::size_t end = text.find(quote, i);
  if (end == std::string::npos) return false;
  value = text.substr(i, end - i);
  value_at = i;
  return true;
}

// Reads a regular file of at most kMaxModelFileBytes, or throws ConfigError naming it.
std::string readBounded(const std::string& file) {
  std::error_code ec;
  const fs::file_status status = fs::status(file, ec);
  if (ec || !fs::exists(status)) {
    throw ConfigError(file + ": cannot load: the file does not exist or cannot be read");
  }
  if (!fs::is_regular_file(status)) {
    throw ConfigError(file + ": cannot load: not a regular file (expected an MJCF or URDF " +
                      "file, not a directory, FIFO or device)");
  }
  const auto bytes = fs::file_size(file, ec);
  if (ec) throw ConfigError(file + ": cannot load: cannot read the file size");
  if (bytes > kMaxModelFileBytes) {
    throw ConfigError(file + ": cannot load: the file has " + std::to_string(bytes) +
                      " bytes; expected at most " + std::to_string(kMaxModelFileBytes) +
                      " (16 MiB) for a model file");
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ConfigError(file + ": cannot load: cannot open the file");
  std::string text;
  text.reserve(static_cast<std::size_t>(bytes));
  // At most one byte more than the limit, in case the file grew after the size was read.
  std::istreambuf_iterator<char> it(in), end;
  for (; it != end && text.size() <= kMaxModelFileBytes; ++it) text.push_back(*it);
  if (text.size() > kMaxModelFileBytes) {
    throw ConfigError(file + ": cannot load: the file grew beyond " +
                      std::to_string(kMaxModelFileBytes) + " bytes while it was read");
  }
  return text;
}

// Checks one file's size attributes; appends the files it includes (not seen before) to
// `pending` with depth + 1.
void checkOne(const std::string& file, const fs::path& model_dir, int depth,
              std::set<std::string>& seen, std::vector<std::pair<std::string, int>>& pending) {
  const std::string text = readBounded(file);
  for (const SizeLimit& limit : kSizeLimits) {
    for (std::size_t at = text.find(limit.attribute); at != std::string::npos;
         at = text.find(limit.attribute, at + 1)) {
      std::string value;
      std::size_t value_at = 0;
      if (!attributeValue(text, at, limit.attribute.size(), value, value_at)) continue;
      char* end = nullptr;
      double v = std::strtod(value.c_str(), &end);
      if (end == value.c_str()) continue;  // not a number: MuJoCo's own message
      if (limit.byte_suffix && *end != '\0') {
        const double factor = byteSuffixFactor(*end);
        if (factor == 0.0) continue;  // MuJoCo's own message
        v *= factor;
      }
      if (!(v <= limit.limit)) {  // also catches inf, nan and ERANGE's HUGE_VAL
        throw ConfigError(position(file, text, value_at) + ": " + std::string(limit.attribute) +
                          "=\"" + value + "\": expected at most " + limitText(limit.limit) + " (" +
                          limit.why + "); safetwist bounds MuJoCo's sizes so that " +
                          "loading cannot allocate gigabytes");
      }
    }
  }
  // <include file="..."/>: MuJoCo resolves it against the main model's directory.
  for (std::size_t at = text.find("<include"); at != std::string::npos;
       at = text.find("<include", at + 1)) {
    const std::size_t close = text.find('>', at);
    if (close == std::string::npos) break;
    const std::size_t name = text.find("file", at);
    if (name == std::string::npos || name > close) continue;
    std::string value;
    std::size_t value_at = 0;
    if (!attributeValue(text, name, 4, value, value_at)) continue;
    if (depth >= kMaxIncludeDepth) {
      throw ConfigError(position(file, text, at) + ": includes nested deeper than " +
                        std::to_string(kMaxIncludeDepth) + " levels");
    }
    fs::path included(value);
    if (included.is_relative()) included = model_dir / included;
    if (!seen.insert(included.lexically_normal().string()).second) continue;
    pending.emplace_back(included.string(), depth + 1);
  }
}

}  // namespace

void checkModelFile(const std::string& file) {
  // A work list rather than recursion: the depth is bounded, and a file included twice is
  // read once (MuJoCo reports the repeated include itself).
  const fs::path model_dir = fs::path(file).parent_path();
  std::set<std::string> seen{fs::path(file).lexically_normal().string()};
  std::vector<std::pair<std::string, int>> pending{{file, 0}};
  while (!pending.empty()) {
    const auto [next, depth] = pending.back();
    pending.pop_back();
    checkOne(next, model_dir, depth, seen, pending);
  }
}

}  // namespace safetwist::mujoco::detail
