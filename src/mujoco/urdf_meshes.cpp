// A URDF's mesh geometry that MuJoCo cannot read (loading.hpp): dropped before compiling,
// since MujocoModel's dynamics need no geometry.
//
// URDFs written for ROS name their meshes as package://PACKAGE/... URIs, which MuJoCo
// cannot resolve, and often as COLLADA (.dae) files, a format MuJoCo does not read; as
// published, such a file does not load at all ("Error opening file 'package:/...'"). A
// URDF's link masses and inertias are its <inertial> elements, never its geometry, so
// dropping a mesh changes no dynamics; it only takes the mesh out of contacts and rendering.
// An MJCF file is left as it is: there a body without <inertial> takes its inertia from its
// geoms, so a dropped mesh would change the dynamics.

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "loading.hpp"

namespace safetwist::mujoco::detail {
namespace {

namespace fs = std::filesystem;

std::string text(const mjString* s) {
  const char* c = mjs_getString(s);
  return c ? c : "";
}

std::string lowercase(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// Whether MuJoCo can read the mesh file `name` of a model in `model_dir` (meshdir `mesh_dir`):
// a plain path to an existing file in one of MuJoCo's mesh formats (STL, OBJ, MSH).
bool readableMesh(const std::string& name, const fs::path& model_dir, const std::string& mesh_dir) {
  if (name.empty()) return true;  // a mesh given by its vertices
  if (name.find("://") != std::string::npos || name.rfind("package:", 0) == 0) return false;
  const std::string extension = lowercase(fs::path(name).extension().string());
  if (extension != ".stl" && extension != ".obj" && extension != ".msh") return false;
  fs::path path(name);
  if (path.is_relative()) path = model_dir / mesh_dir / path;
  std::ifstream in(path, std::ios::binary);
  return static_cast<bool>(in);
}

}  // namespace

bool isUrdfFile(const std::string& file) {
  // The first element after the XML declaration, processing instructions and comments.
  std::ifstream in(file, std::ios::binary);
  std::string head(65536, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  std::size_t i = 0;
  while (i < head.size()) {
    if (std::isspace(static_cast<unsigned char>(head[i]))) {
      ++i;
    } else if (head.compare(i, 2, "<?") == 0) {
      const std::size_t end = head.find("?>", i);
      if (end == std::string::npos) return false;
      i = end + 2;
    } else if (head.compare(i, 4, "<!--") == 0) {
      const std::size_t end = head.find("-->", i);
      if (end == std::string::npos) return false;
      i = end + 3;
    } else {
      return head.compare(i, 6, "<robot") == 0 &&
             (i + 6 >= head.size() || !std::isalnum(static_cast<unsigned char>(head[i + 6])));
    }
  }
  return false;
}

int dropUnreadableMeshes(mjSpec* spec, const std::string& file) {
  const fs::path model_dir = fs::path(file).parent_path();
  const std::string mesh_dir = text(spec->compiler.meshdir);
  std::set<std::string> dropped_names;
  std::vector<mjsElement*> dropped;
  for (mjsElement* e = mjs_firstElement(spec, mjOBJ_MESH); e; e = mjs_nextElement(spec, e)) {
    const mjsMesh* mesh = mjs_asMesh(e);
    if (!readableMesh(text(mesh->file), model_dir, mesh_dir)) {
      dropped_names.insert(text(mjs_getName(e)));
      dropped.push_back(e);
    }
  }
  if (dropped.empty()) return 0;
  std::vector<mjsElement*> geoms;
  for (mjsElement* e = mjs_firstElement(spec, mjOBJ_GEOM); e; e = mjs_nextElement(spec, e)) {
    const mjsGeom* geom = mjs_asGeom(e);
    if (geom->type == mjGEOM_MESH && dropped_names.count(text(geom->meshname))) geoms.push_back(e);
  }
  for (mjsElement* e : geoms) mjs_delete(spec, e);
  for (mjsElement* e : dropped) mjs_delete(spec, e);
  return static_cast<int>(dropped.size());
}

}  // namespace safetwist::mujoco::detail
