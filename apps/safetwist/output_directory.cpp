#include "output_directory.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

// renameat2() with RENAME_EXCHANGE and RENAME_NOREPLACE: glibc's wrapper, declared in
// <stdio.h> under _GNU_SOURCE (which g++ defines) since glibc 2.28; Debian 12 has 2.36.
// Linux has the call since 3.15; a file system without the flag answers EINVAL.
#include <algorithm>
#include <cctype>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <stdexcept>
#include <system_error>

namespace fs = std::filesystem;

namespace safetwist::cli {
namespace {

/// Names in messages are cut to this many bytes (an over-long --out would fill the screen).
constexpr std::size_t kShownNameBytes = 60;
/// A manifest larger than this is not one of ours (a sweep's lists a handful of files).
constexpr std::uintmax_t kMaxManifestBytes = 16U << 20U;
/// At most this many foreign entries are named in a refusal.
constexpr std::size_t kShownEntries = 10;

/// One entry of a directory tree, relative to its root ('/'-separated).
struct Entry {
  enum class Kind { kFile, kDirectory, kOther };
  std::string path;
  Kind kind = Kind::kOther;
  std::uintmax_t size = 0;  ///< files only
};

fs::path normalised(const std::string& out_dir) {
  fs::path out = fs::path(out_dir).lexically_normal();
  // "results/" normalises to "results/" with an empty filename: drop the separator.
  if (!out.empty() && out.filename().empty()) out = out.parent_path();
  return out;
}

fs::path parentOf(const fs::path& out) {
  return out.has_parent_path() ? out.parent_path() : fs::path(".");
}

std::string pidText() { return std::to_string(getpid()); }

/// ".NAME.TAG-PID" beside `path`: a hidden name that says what it holds, never taken for a
/// finished output.
fs::path hiddenSibling(const fs::path& path, const std::string& tag) {
  return parentOf(path) / ("." + path.filename().string() + "." + tag + "-" + pidText());
}

/// Whether anything (a symbolic link included, dangling or not) is at `path`.
bool present(const fs::path& path) {
  std::error_code ec;
  return fs::symlink_status(path, ec).type() != fs::file_type::not_found && !ec;
}

/// A path as a manifest and a message write it: '\' and control bytes escaped, so that every
/// entry is one line whatever its name.
std::string escaped(const std::string& path) {
  std::string out;
  for (const char c : path) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '\\') {
      out += "\\\\";
    } else if (byte < 0x20 || byte == 0x7f) {
      char buffer[8];
      std::snprintf(buffer, sizeof(buffer), "\\x%02x", byte);
      out += buffer;
    } else {
      out += c;
    }
  }
  return out;
}

/// The inverse of escaped(); false if `text` is not such a string.
bool unescaped(const std::string& text, std::string& path) {
  path.clear();
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '\\') {
      path += text[i];
      continue;
    }
    if (i + 1 < text.size() && text[i + 1] == '\\') {
      path += '\\';
      ++i;
    } else if (i + 3 < text.size() && text[i + 1] == 'x' && std::isxdigit(text[i + 2]) != 0 &&
               std::isxdigit(text[i + 3]) != 0) {
      path += static_cast<char>(std::stoi(text.substr(i + 2, 2), nullptr, 16));
      i += 3;
    } else {
      return false;
    }
  }
  return true;
}

/// For messages: escaped and, if long, cut in the middle (the end of a derived name says
/// what it is).
std::string shown(const std::string& name) {
  std::string text = escaped(name);
  if (text.size() <= kShownNameBytes) return text;
  return text.substr(0, kShownNameBytes / 2) + "..." +
         text.substr(text.size() - kShownNameBytes / 2);
}

/// A relative path a manifest may list: no empty, "." or ".." component, not the manifest.
bool validRelative(const std::string& path) {
  if (path.empty() || path.front() == '/' || path == OutputDirectory::kManifestFile) return false;
  std::size_t start = 0;
  while (true) {
    const std::size_t slash = path.find('/', start);
    const std::string part = path.substr(start, slash - start);
    if (part.empty() || part == "." || part == "..") return false;
    if (slash == std::string::npos) return true;
    start = slash + 1;
  }
}

/// Every entry below `root`, but the top-level manifest, sorted by path. Symbolic links are
/// entries of kind kOther, never followed: what they point to is not looked at. With
/// `listed`, only the directories it lists are descended into (a foreign directory is one
/// entry, however large). False, with `problem`, if the tree cannot be read.
bool scanTree(const fs::path& root, std::vector<Entry>& entries, std::string& problem,
              const std::map<std::string, Entry>* listed = nullptr) {
  entries.clear();
  std::error_code ec;
  fs::recursive_directory_iterator it(root, fs::directory_options::none, ec);
  for (; !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    const fs::path& path = it->path();
    Entry entry;
    entry.path = path.lexically_relative(root).generic_string();
    if (entry.path == OutputDirectory::kManifestFile) continue;
    const fs::file_status status = fs::symlink_status(path, ec);
    if (ec) break;
    if (status.type() == fs::file_type::regular) {
      entry.kind = Entry::Kind::kFile;
      entry.size = fs::file_size(path, ec);
      if (ec) break;
    } else if (status.type() == fs::file_type::directory) {
      entry.kind = Entry::Kind::kDirectory;
      if (listed != nullptr) {
        const auto it_listed = listed->find(entry.path);
        if (it_listed == listed->end() || it_listed->second.kind != entry.kind) {
          it.disable_recursion_pending();
        }
      }
    }
    entries.push_back(std::move(entry));
  }
  if (ec) {
    problem = "cannot be read (" + ec.message() + ")";
    return false;
  }
  std::sort(entries.begin(), entries.end(),
            [](const Entry& a, const Entry& b) { return a.path < b.path; });
  return true;
}

/// Writes the manifest of `dir`: every file and directory in it, as it is now.
void writeManifest(const fs::path& dir) {
  std::vector<Entry> entries;
  std::string problem;
  if (!scanTree(dir, entries, problem)) throw std::runtime_error(dir.string() + " " + problem);
  std::string text = std::string(OutputDirectory::kManifestFormat) +
                     "\n# Written by safetwist: the entries it wrote here. safetwist --force "
                     "replaces this directory only if it holds nothing else.\n";
  for (const Entry& e : entries) {
    if (e.kind == Entry::Kind::kDirectory) text += "d " + escaped(e.path) + "\n";
    if (e.kind == Entry::Kind::kFile) {
      text += "f " + std::to_string(e.size) + " " + escaped(e.path) + "\n";
    }
  }
  const fs::path path = dir / OutputDirectory::kManifestFile;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.flush();
  if (!out) throw std::runtime_error("failed writing " + path.string());
}

/// Reads the manifest of `dir` into `listed` (path -> entry). False, with `problem`, if there
/// is none or it is not one safetwist wrote.
bool readManifest(const fs::path& dir, std::map<std::string, Entry>& listed, std::string& problem) {
  const fs::path path = dir / OutputDirectory::kManifestFile;
  std::error_code ec;
  const fs::file_status status = fs::symlink_status(path, ec);
  if (status.type() == fs::file_type::not_found) {
    problem = std::string("it has no ") + OutputDirectory::kManifestFile;
    return false;
  }
  if (status.type() != fs::file_type::regular || fs::file_size(path, ec) > kMaxManifestBytes) {
    problem = std::string("its ") + OutputDirectory::kManifestFile + " is not a manifest";
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  std::string line;
  int number = 0;
  const auto bad = [&](const std::string& what) {
    problem = std::string("its ") + OutputDirectory::kManifestFile + " is not valid (line " +
              std::to_string(number) + ": " + what + ")";
    return false;
  };
  listed.clear();
  while (std::getline(in, line)) {
    ++number;
    if (number == 1) {
      if (line != OutputDirectory::kManifestFormat) return bad("not a safetwist manifest");
      continue;
    }
    if (!line.empty() && line.front() == '#') continue;
    Entry entry;
    std::string name;
    if (line.rfind("d ", 0) == 0) {
      entry.kind = Entry::Kind::kDirectory;
      name = line.substr(2);
    } else if (line.rfind("f ", 0) == 0) {
      entry.kind = Entry::Kind::kFile;
      const std::size_t space = line.find(' ', 2);
      const std::string size = line.substr(2, space == std::string::npos ? 0 : space - 2);
      if (size.empty() || size.size() > 19 ||
          size.find_first_not_of("0123456789") != std::string::npos) {
        return bad("expected 'f SIZE PATH'");
      }
      entry.size = std::stoull(size);
      name = line.substr(space + 1);
    } else {
      return bad("expected 'd PATH' or 'f SIZE PATH'");
    }
    if (!unescaped(name, entry.path) || !validRelative(entry.path)) return bad("bad path");
    if (!listed.emplace(entry.path, entry).second) return bad("listed twice");
  }
  if (number == 0) return bad("empty");
  return true;
}

/// "" if `dir` (which exists) may be replaced: a directory (not a symbolic link) whose
/// manifest lists every entry in it (a listed file of the listed size), or, with
/// `allow_empty`, an empty directory. Else why not, for a message ("is not a safetwist
/// output directory (...)", "holds ... that safetwist did not write: ...").
std::string whyNotReplaceable(const fs::path& dir, bool allow_empty) {
  std::error_code ec;
  const fs::file_status status = fs::symlink_status(dir, ec);
  if (status.type() == fs::file_type::symlink) return "is a symbolic link";
  if (status.type() != fs::file_type::directory) return "exists and is not a directory";
  std::map<std::string, Entry> listed;
  std::string problem;
  const bool has_manifest = readManifest(dir, listed, problem);
  std::vector<Entry> entries;
  if (std::string unread; !scanTree(dir, entries, unread, &listed)) return unread;
  if (!has_manifest && entries.empty() && !present(dir / OutputDirectory::kManifestFile)) {
    return allow_empty ? "" : "is empty (" + problem + ")";
  }
  std::vector<std::string> foreign, changed;
  for (const Entry& e : entries) {
    const auto it = listed.find(e.path);
    const std::string name = shown(e.path) + (e.kind == Entry::Kind::kDirectory ? "/" : "");
    if (it == listed.end() || it->second.kind != e.kind) {
      foreign.push_back(name);  // a foreign directory once: scanTree did not descend into it
    } else if (e.kind == Entry::Kind::kFile && it->second.size != e.size) {
      changed.push_back(name + " (" + std::to_string(e.size) + " bytes; safetwist wrote " +
                        std::to_string(it->second.size) + ")");
    }
  }
  const auto list = [](const std::vector<std::string>& names) {
    std::string text;
    for (std::size_t i = 0; i < names.size() && i < kShownEntries; ++i) {
      text += (i ? ", " : "") + names[i];
    }
    if (names.size() > kShownEntries) {
      text += " and " + std::to_string(names.size() - kShownEntries) + " more";
    }
    return text;
  };
  if (!has_manifest) {
    return "is not a safetwist output directory (" + problem +
           (foreign.empty() ? "" : "; it holds " + list(foreign)) + ")";
  }
  if (!foreign.empty()) return "holds entries that safetwist did not write: " + list(foreign);
  if (!changed.empty()) return "holds files changed since safetwist wrote them: " + list(changed);
  return "";
}

/// Removes from `dir` (an earlier output, already out of DIR's place) what its manifest
/// lists and nothing else: files and the manifest with unlink, directories with rmdir once
/// empty, then `dir` itself. `after_each` runs after each removal. Returns "" or what was
/// left.
std::string removeListed(const fs::path& dir, const std::function<void()>& after_each) {
  std::map<std::string, Entry> listed;
  std::vector<Entry> entries;
  std::string problem;
  std::error_code ec;
  const bool has_manifest = readManifest(dir, listed, problem);
  if (!scanTree(dir, entries, problem, &listed)) return problem;
  if (!has_manifest) {
    // The empty directory that --force may replace has no manifest.
    if (entries.empty() && !present(dir / OutputDirectory::kManifestFile) && fs::remove(dir, ec)) {
      return "";
    }
    return problem;
  }
  for (const Entry& e : entries) {
    const auto it = listed.find(e.path);
    if (e.kind != Entry::Kind::kFile || it == listed.end() || it->second.kind != e.kind ||
        it->second.size != e.size) {
      continue;
    }
    fs::remove(dir / e.path, ec);
    after_each();
  }
  fs::remove(dir / OutputDirectory::kManifestFile, ec);
  after_each();
  // Deepest first: in reverse order of the sorted paths, "a/b" comes before "a".
  for (auto e = entries.rbegin(); e != entries.rend(); ++e) {
    const auto it = listed.find(e->path);
    if (e->kind != Entry::Kind::kDirectory || it == listed.end() || it->second.kind != e->kind) {
      continue;
    }
    fs::remove(dir / e->path, ec);  // rmdir: fails, and keeps it, if anything is left inside
    after_each();
  }
  if (!fs::remove(dir, ec)) return "entries it does not list are left in it";
  return "";
}

/// rename(2) that never replaces anything at `to`: renameat2 RENAME_NOREPLACE, or where the
/// file system lacks it, rename(2) after a check (rename(2) would replace only an empty
/// directory that appeared in between). False with errno set on failure.
bool renameNoReplace(const fs::path& from, const fs::path& to) {
  if (::renameat2(AT_FDCWD, from.c_str(), AT_FDCWD, to.c_str(), RENAME_NOREPLACE) == 0) {
    return true;
  }
  if (errno != EINVAL && errno != ENOSYS) return false;
  if (present(to)) {
    errno = EEXIST;
    return false;
  }
  return ::rename(from.c_str(), to.c_str()) == 0;
}

/// `path` absolute, with every symbolic link of its existing part resolved (weakly_canonical),
/// for comparing paths by what they name rather than how.
fs::path resolvedPath(const fs::path& path) {
  std::error_code ec;
  fs::path resolved = fs::weakly_canonical(path, ec);
  if (ec) resolved = fs::absolute(path, ec).lexically_normal();
  if (!resolved.empty() && resolved.filename().empty()) resolved = resolved.parent_path();
  return resolved;
}

/// Whether `dir` is `path` or one of its ancestors (both canonical).
bool holds(const fs::path& dir, const fs::path& path) {
  auto p = path.begin();
  for (auto d = dir.begin(); d != dir.end(); ++d, ++p) {
    if (p == path.end() || *d != *p) return false;
  }
  return true;
}

/// "" if `out` may be an output, else why not ("is the working directory", ...).
std::string protectedReason(const fs::path& out, const std::vector<std::string>& inputs) {
  const fs::path target = resolvedPath(out);
  if (target == target.root_path()) return "is the root directory";
  const auto reason = [&](const fs::path& what, const std::string& name) -> std::string {
    if (what.empty() || !holds(target, what)) return "";
    if (target == what) return "is " + name;
    return "holds " + name + " (" + shown(what.string()) + ")";
  };
  std::error_code ec;
  const fs::path cwd = fs::current_path(ec);
  std::string why = reason(ec ? fs::path() : resolvedPath(cwd), "the working directory");
  if (!why.empty()) return why;
  if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0') {
    why = reason(resolvedPath(home), "$HOME");
    if (!why.empty()) return why;
  }
  for (const std::string& input : inputs) {
    why = reason(resolvedPath(input), "'" + shown(input) + "', which this command reads");
    if (!why.empty()) return why;
  }
  return "";
}

/// The longest name the file system takes in `dir`'s nearest existing ancestor.
std::size_t nameMax(const fs::path& out) {
  fs::path dir = parentOf(out);
  while (!dir.empty() && !present(dir) && dir != dir.parent_path()) dir = dir.parent_path();
  if (dir.empty()) dir = ".";
  const long limit = ::pathconf(dir.c_str(), _PC_NAME_MAX);
  return limit > 0 ? static_cast<std::size_t>(limit) : NAME_MAX;
}

}  // namespace

std::string OutputDirectory::check(const std::string& out_dir, bool force,
                                   const std::vector<std::string>& inputs) {
  const fs::path out = normalised(out_dir);
  if (out.empty() || out == "." || out == ".." || out == "/" || out.filename() == "..") {
    return "--out: refusing to write into '" + out_dir + "' (name a directory of its own)";
  }
  // Every name this command may create must fit: checked before anything runs or is looked
  // up (the lookups themselves would fail with ENAMETOOLONG).
  const OutputDirectory names(out_dir, force);
  const std::size_t name_max = nameMax(out);
  const auto bytes = [](const fs::path& p) { return std::to_string(p.string().size()); };
  for (const fs::path& part : out) {
    if (part.string().size() > name_max) {
      return "--out: the name '" + shown(part.string()) + "' (" + bytes(part) +
             " bytes) is too long for the file system (at most " + std::to_string(name_max) +
             " bytes a name)";
    }
  }
  for (const fs::path& derived : {names.temporary(), names.asidePath(), names.failedPath(),
                                  names.failedAsidePath(), names.failedReplacedPath()}) {
    if (derived.filename().string().size() > name_max) {
      return "--out: the name '" + shown(out.filename().string()) + "' (" + bytes(out.filename()) +
             " bytes) is too long for the file system: safetwist also "
             "writes '" +
             shown(derived.filename().string()) + "' (" + bytes(derived.filename()) +
             " bytes; at most " + std::to_string(name_max) + " a name)";
    }
    if (derived.string().size() >= PATH_MAX) {
      return "--out: '" + shown(out.string()) + "' (" + bytes(out) +
             " bytes) is too long for the file system: safetwist also writes '" +
             shown(derived.string()) + "' (" + bytes(derived) + " bytes; at most " +
             std::to_string(PATH_MAX - 1) + " a path)";
    }
  }
  if (std::string why = protectedReason(out, inputs); !why.empty()) {
    return "--out: refusing to write into '" + shown(out.string()) + "': it " + why;
  }
  std::error_code ec;
  const fs::file_status status = fs::symlink_status(out, ec);
  if (status.type() == fs::file_type::not_found) {
    // DIR will be created below its nearest existing ancestor, which must be a directory.
    for (fs::path above = out.parent_path(); !above.empty(); above = above.parent_path()) {
      if (fs::exists(above, ec)) {
        if (!fs::is_directory(above, ec)) {
          return "--out: '" + out.string() + "' cannot be created: '" + above.string() +
                 "' is not a directory";
        }
        break;
      }
      if (above == above.parent_path()) break;
    }
  } else if (status.type() == fs::file_type::symlink) {
    return "--out: '" + out.string() + "' is a symbolic link (name the directory itself)";
  } else if (status.type() != fs::file_type::directory) {
    return "--out: '" + out.string() + "' exists and is not a directory";
  } else if (!force) {
    return "--out: '" + out.string() + "' exists (hint: pass --force to replace it)";
  } else if (std::string why = whyNotReplaceable(out, true); !why.empty()) {
    std::string message =
        "--out: '" + out.string() + "' " + why + "; not replacing it, even with --force";
    if (!present(out / kManifestFile)) {
      message +=
          " (if it is the output of an older safetwist, which wrote no manifest, remove it "
          "by hand)";
    }
    return message;
  }
  if (present(names.temporary())) {
    return "--out: '" + names.temporary().string() +
           "' exists (left by a safetwist that was stopped?); remove it first";
  }
  return "";
}

OutputDirectory::OutputDirectory(const std::string& out_dir, bool force,
                                 std::vector<std::string> inputs)
    : out_(normalised(out_dir)), inputs_(std::move(inputs)), force_(force) {
  temporary_ = hiddenSibling(out_, "partial");
}

fs::path OutputDirectory::failedPath() const { return out_.string() + ".failed"; }

fs::path OutputDirectory::failedAsidePath() const { return out_.string() + ".failed-" + pidText(); }

fs::path OutputDirectory::asidePath() const { return hiddenSibling(out_, "replaced"); }

fs::path OutputDirectory::failedReplacedPath() const {
  return hiddenSibling(failedPath(), "replaced");
}

void OutputDirectory::step(const char* name) const {
  if (hooks_.step) hooks_.step(name);
}

const fs::path& OutputDirectory::begin() {
  if (out_.has_parent_path()) fs::create_directories(out_.parent_path());
  // Never reuse what is there: it is not this process's (a leftover of a killed one whose
  // PID was the same, or someone else's).
  if (::mkdir(temporary_.c_str(), 0777) != 0) {
    throw std::runtime_error("cannot create " + temporary_.string() + ": " + std::strerror(errno));
  }
  created_ = true;
  return temporary_;
}

void OutputDirectory::replace(const fs::path& from, const fs::path& to, const fs::path& aside) {
  step("exchange");
  const auto after_each = [this] { step("remove"); };
  const auto report = [](const fs::path& old, const std::string& left) {
    if (left.empty()) return;
    std::cerr << "safetwist: warning: the earlier output, moved to " << old.string()
              << ", was not removed entirely: " << left << "\n";
  };
  if (!hooks_.exchange_unsupported &&
      ::renameat2(AT_FDCWD, from.c_str(), AT_FDCWD, to.c_str(), RENAME_EXCHANGE) == 0) {
    step("exchanged");
    report(from, removeListed(from, after_each));
    step("removed");
    return;
  }
  if (!hooks_.exchange_unsupported && errno != EINVAL && errno != ENOSYS) {
    throw std::runtime_error("cannot replace " + to.string() + ": " + std::strerror(errno));
  }
  // No RENAME_EXCHANGE here: the old one aside, then the new one in place. For the moment
  // between the two renames `to` does not exist; both outputs are complete under their names.
  if (!renameNoReplace(to, aside)) {
    throw std::runtime_error("cannot move " + to.string() + " aside to " + aside.string() + ": " +
                             std::strerror(errno));
  }
  step("set aside");
  if (!renameNoReplace(from, to)) {
    const int error = errno;
    renameNoReplace(aside, to);  // put the old one back
    throw std::runtime_error("cannot rename " + from.string() + " to " + to.string() + ": " +
                             std::strerror(error));
  }
  step("renamed");
  report(aside, removeListed(aside, after_each));
  step("removed");
}

void OutputDirectory::commit() {
  step("commit");
  writeManifest(temporary_);
  step("manifest");
  if (!present(out_)) {
    if (renameNoReplace(temporary_, out_)) {
      step("renamed");
      return;
    }
    if (errno != EEXIST && errno != ENOTEMPTY) {
      throw std::runtime_error("cannot rename " + temporary_.string() + " to " + out_.string() +
                               ": " + std::strerror(errno));
    }
  }
  // check() let it through; it may also have appeared, or changed, while the command ran.
  if (!force_) {
    throw std::runtime_error(out_.string() + " appeared while the command ran; not replacing it");
  }
  if (const std::string why = whyNotReplaceable(out_, true); !why.empty()) {
    throw std::runtime_error(out_.string() + " " + why + "; not replacing it");
  }
  replace(temporary_, out_, asidePath());
}

fs::path OutputDirectory::fail(const std::string& reason) noexcept {
  try {
    std::error_code ec;
    if (!created_) {
      if (present(temporary_)) return {};  // not ours: nowhere to keep anything
      if (out_.has_parent_path()) fs::create_directories(out_.parent_path(), ec);
      if (::mkdir(temporary_.c_str(), 0777) != 0) return {};
      created_ = true;
    }
    if (!fs::is_directory(fs::symlink_status(temporary_, ec))) return {};
    {
      std::ofstream file(temporary_ / kReasonFile, std::ios::binary);
      file << "safetwist did not finish writing " << out_.string() << "/\nreason: " << reason
           << "\nThe files here are what was written before the failure; they are incomplete.\n";
    }
    writeManifest(temporary_);
    step("fail");
    fs::path failed = failedPath();
    if (!present(failed)) {
      if (renameNoReplace(temporary_, failed)) {
        step("renamed");
        return failed;
      }
    } else if (protectedReason(failed, inputs_).empty() &&
               whyNotReplaceable(failed, false).empty()) {
      // An earlier failure of safetwist's own: replaced as commit() replaces DIR.
      try {
        replace(temporary_, failed, failedReplacedPath());
        return failed;
      } catch (const std::exception&) {
        // fall through: keep it under another name
      }
    }
    // DIR.failed is someone else's (or appeared): left as it is.
    fs::path aside = failedAsidePath();
    if (renameNoReplace(temporary_, aside)) return aside;
    return temporary_;
  } catch (...) {
    return {};
  }
}

void OutputDirectory::discard() noexcept {
  if (!created_) return;
  std::error_code ec;
  fs::remove_all(temporary_, ec);  // begin() made it; everything in it is this command's
  created_ = false;
}

}  // namespace safetwist::cli
