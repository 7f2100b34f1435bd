#include "safetwist/trajectory/csv_trajectory.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "safetwist/common/error.hpp"
#include "safetwist/common/input_file.hpp"

namespace safetwist::trajectory {
namespace {

std::string_view trim(std::string_view text) {
  const auto is_blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!text.empty() && is_blank(text.front())) text.remove_prefix(1);
  while (!text.empty() && is_blank(text.back())) text.remove_suffix(1);
  return text;
}

std::vector<std::string_view> splitFields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t begin = 0;
  while (true) {
    const std::size_t comma = line.find(',', begin);
    if (comma == std::string_view::npos) {
      fields.push_back(trim(line.substr(begin)));
      return fields;
    }
    fields.push_back(trim(line.substr(begin, comma - begin)));
    begin = comma + 1;
  }
}

std::string lowercase(std::string_view text) {
  std::string result(text);
  for (char& c : result) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return result;
}

// Column 1..3n of the header: block 0 positions, 1 velocities, 2 accelerations.
const std::vector<std::string>& acceptedPrefixes(int block) {
  static const std::vector<std::string> positions = {"q"};
  static const std::vector<std::string> velocities = {"v", "qd", "qdot", "q_dot"};
  static const std::vector<std::string> accelerations = {"a", "qdd", "qddot"};
  if (block == 0) return positions;
  if (block == 1) return velocities;
  return accelerations;
}

std::string describeAccepted(const std::vector<std::string>& names) {
  std::string text = "'" + names.front() + "'";
  if (names.size() > 1) {
    text += " (or ";
    for (std::size_t i = 1; i < names.size(); ++i) {
      text += (i > 1 ? ", '" : "'") + names[i] + "'";
    }
    text += ")";
  }
  return text;
}

std::string expectedColumnsText(int dof) {
  const std::string n = std::to_string(dof);
  return "1 + n, 1 + 2n or 1 + 3n columns for n = " + n + " joints (t, q1..q" + n + " [, v1..v" +
         n + " [, a1..a" + n + "]]), i.e. " + std::to_string(1 + dof) + ", " +
         std::to_string(1 + 2 * dof) + " or " + std::to_string(1 + 3 * dof);
}

// Returns the number of column blocks (1, 2 or 3) the header declares.
int checkHeader(const std::vector<std::string_view>& fields, int dof, const std::string& at) {
  const long columns = static_cast<long>(fields.size());
  if ((columns - 1) % dof != 0 || (columns - 1) / dof < 1 || (columns - 1) / dof > 3) {
    throw ConfigError(at + "header: expected " + expectedColumnsText(dof) + ", found " +
                      std::to_string(columns) + " column" + (columns == 1 ? "" : "s"));
  }
  const int blocks = static_cast<int>((columns - 1) / dof);
  const std::string time_name = lowercase(fields[0]);
  if (time_name != "t" && time_name != "time") {
    throw ConfigError(at + "header column 1: expected 't' (or 'time'), found '" +
                      std::string(fields[0]) +
                      "' (the first line that is not blank or a '#' comment is the header)");
  }
  for (int block = 0; block < blocks; ++block) {
    for (int joint = 1; joint <= dof; ++joint) {
      const int column = 1 + block * dof + (joint - 1);  // 0-based
      std::vector<std::string> names;
      for (const std::string& prefix : acceptedPrefixes(block)) {
        names.push_back(prefix + std::to_string(joint));
      }
      const std::string found = lowercase(fields[column]);
      bool accepted = false;
      for (const std::string& name : names) accepted = accepted || found == name;
      if (!accepted) {
        throw ConfigError(at + "header column " + std::to_string(column + 1) + ": expected " +
                          describeAccepted(names) + ", found '" + std::string(fields[column]) +
                          "' (columns are t, q1..qn, then optionally v1..vn, then a1..an)");
      }
    }
  }
  return blocks;
}

double parseNumber(std::string_view field, std::string_view column_name, int column,
                   const std::string& at) {
  const std::string where =
      at + "column " + std::to_string(column) + " (" + std::string(column_name) + "): ";
  if (field.empty()) throw ConfigError(where + "expected a number, found an empty field");
  std::string_view digits = field;
  if (digits.size() > 1 && digits.front() == '+') digits.remove_prefix(1);
  double value = 0.0;
  const char* end = digits.data() + digits.size();
  const auto [last, error] = std::from_chars(digits.data(), end, value);
  if (error == std::errc::result_out_of_range) {
    throw ConfigError(where + "expected a number in the range of double, found '" +
                      std::string(field) + "'");
  }
  if (error != std::errc() || last != end) {
    throw ConfigError(where + "expected a number, found '" + std::string(field) + "'");
  }
  if (!std::isfinite(value)) {
    throw ConfigError(where + "expected a finite number, found '" + std::string(field) + "'");
  }
  return value;
}

}  // namespace

TabulatedTrajectory parseCsvTrajectory(std::istream& input, int dof,
                                       const std::string& source_name) {
  if (dof < 1) {
    throw ConfigError(source_name + ": dof: expected at least 1 joint, got " + std::to_string(dof));
  }
  std::vector<std::string> header_names;
  int header_line = 0;
  int blocks = 0;
  std::vector<double> times;
  std::vector<double> values;  // row-major, (3 blocks max) x dof per row
  std::vector<int> row_lines;

  std::string line;
  int line_number = 0;
  while (std::getline(input, line)) {
    ++line_number;
    std::string_view text = line;
    if (line_number == 1 && text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);
    text = trim(text);
    if (text.empty() || text.front() == '#') continue;
    const std::string at = source_name + ":" + std::to_string(line_number) + ": ";
    const std::vector<std::string_view> fields = splitFields(text);

    if (header_line == 0) {
      blocks = checkHeader(fields, dof, at);
      header_line = line_number;
      for (std::string_view field : fields) header_names.emplace_back(field);
      continue;
    }
    if (fields.size() != header_names.size()) {
      throw ConfigError(at + "expected " + std::to_string(header_names.size()) +
                        " columns (as in the header on line " + std::to_string(header_line) +
                        "), found " + std::to_string(fields.size()));
    }
    const double time = parseNumber(fields[0], header_names[0], 1, at);
    if (!times.empty() && !(time > times.back())) {
      throw ConfigError(at + "time " + formatNumber(time) + " is not greater than the time " +
                        formatNumber(times.back()) + " on line " +
                        std::to_string(row_lines.back()) + "; times must be strictly increasing");
    }
    if (times.size() >= kMaxCsvTrajectoryRows) {
      throw ConfigError(at + "more than " + std::to_string(kMaxCsvTrajectoryRows) +
                        " data rows (the limit: a run has at most that many ticks)");
    }
    times.push_back(time);
    row_lines.push_back(line_number);
    for (std::size_t column = 1; column < fields.size(); ++column) {
      values.push_back(
          parseNumber(fields[column], header_names[column], static_cast<int>(column + 1), at));
    }
  }
  if (input.bad()) throw ConfigError(source_name + ": read error");
  if (header_line == 0) {
    throw ConfigError(source_name + ": expected a header row (t, q1..q" + std::to_string(dof) +
                      " ...) and at least 2 data rows, found no header (the file is empty or "
                      "holds only blank and comment lines)");
  }
  if (times.size() < 2) {
    throw ConfigError(source_name +
                      ": expected at least 2 data rows (a cubic spline needs two "
                      "knots), found " +
                      std::to_string(times.size()) + " after the header on line " +
                      std::to_string(header_line));
  }

  const Eigen::Index sample_count = static_cast<Eigen::Index>(times.size());
  const Eigen::Index row_width = static_cast<Eigen::Index>(blocks) * dof;
  Vector time_vector = Eigen::Map<const Vector>(times.data(), sample_count);
  const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>
      table(values.data(), sample_count, row_width);
  Matrix positions = table.leftCols(dof);
  std::optional<Matrix> velocities;
  std::optional<Matrix> accelerations;
  if (blocks >= 2) velocities = table.middleCols(dof, dof);
  if (blocks >= 3) accelerations = table.middleCols(Eigen::Index{2} * dof, dof);
  try {
    return TabulatedTrajectory(std::move(time_vector), std::move(positions), std::move(velocities),
                               std::move(accelerations));
  } catch (const ConfigError& error) {
    throw ConfigError(source_name + ": " + error.what());
  }
}

TabulatedTrajectory loadCsvTrajectory(const std::string& path, int dof) {
  switch (pathKind(path)) {
    case PathKind::kMissing:
      throw ConfigError(path + ": trajectory file not found");
    case PathKind::kDirectory:
      throw ConfigError(path + ": expected a CSV trajectory file, found a directory");
    case PathKind::kOther:
      // A FIFO would block the reader and /dev/zero never ends: refuse them unopened.
      throw ConfigError(path + ": expected a CSV trajectory file, found " +
                        describeNonRegular(path) + " (a regular file is needed)");
    case PathKind::kRegular:
      break;
  }
  std::istringstream input(readBoundedFile(path, "CSV trajectory file", kMaxCsvTrajectoryBytes));
  return parseCsvTrajectory(input, dof, path);
}

TrajectoryEntry csvTrajectoryEntry() {
  TrajectoryEntry e;
  e.name = "csv";
  e.summary = "a table of q (and q', q'') against t, interpolated";
  e.documentation =
      "A table in a CSV file: columns `t, q1..qn`, optionally followed by `v1..vn`, then "
      "optionally by `a1..an` (`time`, `qd`/`qdot`/`q_dot` and `qdd`/`qddot` are also "
      "accepted); time strictly increasing, at least 2 rows. Positions only: a natural cubic "
      "spline (C2); with velocities: cubic Hermite; all three: quintic Hermite. Outside the "
      "table's time span, the first or last sample is held with zero velocity and zero "
      "acceleration. Errors name the file and line. The file must be a regular file of at most "
      "256 MiB with at most 2e7 data rows (include/safetwist/trajectory/csv_trajectory.hpp).";
  e.schema = ParameterSchema({
      {.key = "file",
       .shape = ParameterShape::kText,
       .text = "the CSV file, relative to the scenario file"},
  });
  e.example.setWord("file", "scenarios/data/panda_trajectory.csv");
  e.example_dof = 7;
  e.make = [](const ParameterValues& v, const TrajectoryContext& context) -> BuiltTrajectory {
    const std::string& file = v.word("file");
    std::filesystem::path path(file);
    if (path.is_relative()) path = std::filesystem::path(context.directory) / path;
    if (context.files_read) context.files_read->push_back(path.string());
    return {std::make_unique<TabulatedTrajectory>(loadCsvTrajectory(path.string(), context.dof)),
            "csv " + file};
  };
  return e;
}

}  // namespace safetwist::trajectory
