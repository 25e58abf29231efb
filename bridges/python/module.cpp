// `import autorig`: the Python module over the libraries (pybind11). It calls the same functions
// the CLI calls (load_rig, read_input_mesh, rigid_skin, the JSON writers, the glTF writers), so a
// mesh skinned from Python gets the CLI's weights, report and skeleton, and a failure raises
// autorig.Error whose text is the one the CLI prints after "autorig: error: ".
//
// Rigs come from a template (+ guides) or a skeleton file (load_rig), a skeleton dict, or joints a
// DCC passes (names, parents, positions: chains come from the hierarchy, as for an imported glTF).
// Meshes come from a file (autorig.read_mesh, which is skinning's read_input_mesh: OBJ/PLY/OFF/STL
// or a skinned file's meshes) or from positions and faces (lists, n-gons, or any buffer such as a
// numpy array), always kept in the caller's vertex order and count.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "convert.h"
#include "framework/builder.h"
#include "framework/error.h"
#include "framework/file_io.h"
#include "framework/rig_from_joints.h"
#include "framework/rig_template.h"
#include "framework/skeleton_json.h"
#include "skinning/gltf_io.h"
#include "skinning/maya_weights.h"
#include "skinning/mesh_fit.h"
#include "skinning/mesh_io.h"
#include "skinning/overrides.h"
#include "skinning/pipeline.h"
#include "skinning/skin_report.h"

namespace autorig::python {
namespace {

// The names messages give to inputs that come from Python rather than a file.
const std::string mesh_input = "<mesh>";
const std::string joints_input = "<joints>";
const std::string skeleton_input = "<skeleton>";
const std::string overrides_input = "<overrides>";
const std::string options_input = "<options>";

struct PyMesh {
  std::shared_ptr<const Mesh> mesh;
  std::vector<std::string> warnings;  // what the reader repaired (glTF)
};

struct PyRig {
  std::shared_ptr<const Rig> rig;
};

struct PyShells {
  std::shared_ptr<const Mesh> mesh;
  std::shared_ptr<const Shells> shells;
};

struct PySkin {
  std::shared_ptr<const Mesh> mesh;
  std::shared_ptr<const Rig> rig;
  std::shared_ptr<const RigidSkinResult> result;
  RigidInput input() const { return RigidInput{*mesh, result->shells, rig->skeleton, rig->chains}; }
};

struct PyGltf {
  std::shared_ptr<const SkinnedFile> file;
  std::vector<std::string> warnings;
};

// The values returned as arrays are numpy arrays. Without numpy, pybind11 fails inside its own
// import of numpy.core.multiarray; this says which value needs numpy and how to get it. `what` is
// the value's name as a user writes it ("SkinResult.vertex_joints").
void require_numpy(const char* what) {
  static bool available = false;
  if (available) return;
  try {
    py::module_::import("numpy.core.multiarray");
    available = true;
  } catch (const py::error_already_set& e) {
    throw py::import_error(std::string(what) + " is a numpy array, and numpy cannot be imported (" +
                           e.what() +
                           "): install numpy (Debian: apt install python3-numpy) in this Python");
  }
}

template <class T>
py::array_t<T> array_1d(const std::vector<T>& values, const char* what) {
  require_numpy(what);
  py::array_t<T> out(static_cast<py::ssize_t>(values.size()));
  if (!values.empty()) std::memcpy(out.mutable_data(), values.data(), values.size() * sizeof(T));
  return out;
}

// ---- meshes

// `name` names the mesh in messages and in the report ("mesh"), as a file's path does.
Mesh mesh_from_python(py::handle positions, py::handle faces, py::handle face_sizes,
                      py::handle objects, const std::string& name) {
  Mesh mesh;
  mesh.file = name;
  const std::vector<double> xyz = read_table(positions, 3, name, "positions");
  const std::size_t n = xyz.size() / 3;
  mesh.positions.resize(n);
  for (std::size_t v = 0; v < n; ++v)
    mesh.positions[v] = Vec3f(static_cast<float>(xyz[3 * v]), static_cast<float>(xyz[3 * v + 1]),
                              static_cast<float>(xyz[3 * v + 2]));
  read_faces(faces, face_sizes, name, mesh.face_start, mesh.face_vertices);
  if (!objects.is_none()) {
    mesh.object = read_indices(objects, 0xFFFFFFFFull, name, "objects");
    if (mesh.object.size() != n)
      throw Error(name, "objects",
                  "expected one object number per vertex (" + std::to_string(n) + "), got " +
                      std::to_string(mesh.object.size()));
  }
  if (n == 0) throw Error(name, "positions", "the mesh has no vertices");
  check_mesh(mesh);
  return mesh;
}

PyMesh make_mesh(py::handle positions, py::handle faces, py::handle face_sizes, py::handle objects,
                 const std::string& name) {
  return PyMesh{
      std::make_shared<Mesh>(mesh_from_python(positions, faces, face_sizes, objects, name)), {}};
}

py::list faces_of(const Mesh& mesh) {
  py::list out(mesh.face_count());
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    py::list face(mesh.face_start[f + 1] - mesh.face_start[f]);
    std::size_t k = 0;
    for (std::uint32_t i = mesh.face_start[f]; i < mesh.face_start[f + 1]; ++i)
      face[k++] = mesh.face_vertices[i];
    out[f] = std::move(face);
  }
  return out;
}

py::array_t<float> positions_of(const Mesh& mesh) {
  require_numpy("Mesh.positions");
  py::array_t<float> out({static_cast<py::ssize_t>(mesh.vertex_count()), py::ssize_t{3}});
  auto w = out.mutable_unchecked<2>();
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v)
    for (py::ssize_t c = 0; c < 3; ++c) w(static_cast<py::ssize_t>(v), c) = mesh.positions[v][c];
  return out;
}

// ---- rigs

std::vector<int> parents_from_python(py::handle parents, const std::vector<std::string>& names) {
  if (is_text(parents) || !PySequence_Check(parents.ptr()))
    throw Error(joints_input, "parents",
                "expected a sequence: a parent per joint (an index, a name, or None / -1)");
  py::sequence seq = py::reinterpret_borrow<py::sequence>(parents);
  if (seq.size() != names.size())
    throw Error(joints_input, "parents",
                "expected one parent per joint (" + std::to_string(names.size()) + "), got " +
                    std::to_string(seq.size()));
  std::vector<int> out(names.size(), -1);
  for (std::size_t j = 0; j < names.size(); ++j) {
    py::object p = seq[j];
    const std::string where = "parents[" + std::to_string(j) + "]";
    if (p.is_none()) continue;
    if (PyUnicode_Check(p.ptr())) {
      const std::string name = p.cast<std::string>();
      if (name.empty()) continue;
      auto it = std::find(names.begin(), names.end(), name);
      if (it == names.end())
        throw Error(joints_input, where, "unknown parent joint '" + name + "'");
      out[j] = static_cast<int>(it - names.begin());
      continue;
    }
    if (PyFloat_Check(p.ptr()) || !PyIndex_Check(p.ptr()))
      throw Error(joints_input, where, "expected a joint index, a joint name or None");
    const long long k = p.cast<long long>();
    if (k == -1) continue;
    if (k < 0 || static_cast<std::size_t>(k) >= names.size())
      throw Error(joints_input, where,
                  "parent index " + std::to_string(k) + " is out of range (there are " +
                      std::to_string(names.size()) + " joints)");
    out[j] = static_cast<int>(k);
  }
  return out;
}

// A rig from joints a DCC passes, through framework/rig_from_joints.h: joints listed before their
// parent are moved after it (keeping the given order otherwise), names must be unique, and the
// chains come from the hierarchy.
Rig rig_from_python(const std::vector<std::string>& names, py::handle parents, py::handle positions,
                    py::handle orientations, py::handle deform, const std::string& name) {
  const std::size_t n = names.size();
  if (n == 0) throw Error(joints_input, "names", "a rig needs at least one joint");
  for (std::size_t j = 0; j < n; ++j)
    if (names[j].empty())
      throw Error(joints_input, "names[" + std::to_string(j) + "]", "a joint needs a name");
  const std::vector<int> parent = parents_from_python(parents, names);
  const std::vector<double> xyz = read_table(positions, 3, joints_input, "positions");
  if (xyz.size() != 3 * n)
    throw Error(joints_input, "positions",
                "expected one position per joint (" + std::to_string(n) + "), got " +
                    std::to_string(xyz.size() / 3));
  std::vector<double> q;
  if (!orientations.is_none()) {
    q = read_table(orientations, 4, joints_input, "orientations");
    if (q.size() != 4 * n)
      throw Error(joints_input, "orientations",
                  "expected one quaternion [x, y, z, w] per joint (" + std::to_string(n) +
                      "), got " + std::to_string(q.size() / 4));
  }
  std::vector<bool> deforms(n, true);
  if (!deform.is_none()) {
    if (is_text(deform) || !PySequence_Check(deform.ptr()))
      throw Error(joints_input, "deform", "expected a sequence of True/False, one per joint");
    py::sequence seq = py::reinterpret_borrow<py::sequence>(deform);
    if (seq.size() != n)
      throw Error(joints_input, "deform",
                  "expected one True/False per joint (" + std::to_string(n) + ")");
    for (std::size_t j = 0; j < n; ++j) deforms[j] = py::bool_(seq[j]);
  }

  std::vector<GivenJoint> joints(n);
  for (std::size_t j = 0; j < n; ++j) {
    joints[j].name = names[j];
    joints[j].parent = parent[j];
    joints[j].position = Vec3(xyz[3 * j], xyz[3 * j + 1], xyz[3 * j + 2]);
    joints[j].deform = deforms[j];
    if (q.empty()) continue;
    Quat& orientation = joints[j].orientation;
    orientation = Quat(q[4 * j + 3], q[4 * j], q[4 * j + 1], q[4 * j + 2]);
    if (!orientation.coeffs().allFinite() || orientation.norm() < 1e-9)
      throw Error(joints_input, "joint " + std::to_string(j) + " ('" + names[j] + "')",
                  "expected a finite, non-zero quaternion [x, y, z, w]");
    orientation.normalize();
  }
  return rig_from_joints(joints, name, joints_input, DuplicateNames::refuse).rig;
}

py::list joint_names(const Rig& rig) {
  py::list out(rig.skeleton.size());
  for (std::size_t j = 0; j < rig.skeleton.size(); ++j) out[j] = rig.skeleton[j].id;
  return out;
}

// ---- skinning

std::optional<OverrideSet> overrides_from_python(py::handle overrides) {
  if (overrides.is_none()) return std::nullopt;
  if (PyUnicode_Check(overrides.ptr()) ||
      py::isinstance(overrides, py::module_::import("os").attr("PathLike")))
    return load_overrides(
        py::str(py::module_::import("os").attr("fspath")(overrides)).cast<std::string>());
  if (PyDict_Check(overrides.ptr()))
    return overrides_from_json(to_json(overrides, overrides_input), overrides_input);
  throw Error(overrides_input, "",
              "expected the path of an overrides file or a dict {\"overrides\": [...]} in the "
              "file's format");
}

// rigid_skin's deform_joints and no_deform keywords (lists of joint names, None for none),
// ball_joints ("parent" or "child") and mode ("auto", "rigid" or "smooth").
struct DeformKeywords {
  std::optional<std::vector<std::string>> only, never;
  std::string ball_joints = "child";
  std::string mode = "auto";
  // mesh_scale and mesh_up, as --mesh-scale and --mesh-up: None when not given.
  std::optional<double> mesh_scale;
  std::optional<std::string> mesh_up;
};

// mesh_scale and mesh_up as the CLI takes them: the mesh is skinned in the rig's space, and the
// check that it is in the rig's units and up axis is made for what was not given.
MeshPlacement placement_of(const DeformKeywords& k) {
  if (k.mesh_scale && !(std::isfinite(*k.mesh_scale) && *k.mesh_scale > 0.0))
    throw Error(options_input, "mesh_scale", "expected a number above 0");
  if (k.mesh_up && !is_mesh_up_axis(*k.mesh_up))
    throw Error(
        options_input, "mesh_up",
        "expected \"x\", \"y\", \"z\", \"-x\", \"-y\" or \"-z\", not \"" + *k.mesh_up + "\"");
  return MeshPlacement{k.mesh_scale.value_or(1.0), k.mesh_up.value_or("y")};
}

RigidSkinOptions skin_options(const std::optional<std::string>& strategy, double review_threshold,
                              const DeformKeywords& deform) {
  if (!(review_threshold >= 0.0 && review_threshold <= 1.0))
    throw Error(options_input, "review_threshold", "expected a number from 0 to 1");
  RigidSkinOptions options;
  if (strategy) {
    try {
      find_rigid_strategy(*strategy);  // an unknown name fails before any work
    } catch (const Error& e) {
      throw Error(options_input, "strategy", e.message());  // the keyword, not the CLI's option
    }
    options.strategy = *strategy;
  }
  options.review_threshold = review_threshold;
  if (deform.ball_joints != "parent" && deform.ball_joints != "child")
    throw Error(options_input, "ball_joints",
                "expected \"parent\" or \"child\", not \"" + deform.ball_joints + "\"");
  options.ball_side = deform.ball_joints == "child" ? BallSide::child : BallSide::parent;
  const auto named = std::find_if(kSkinModeNames.begin(), kSkinModeNames.end(),
                                  [&](const auto& entry) { return deform.mode == entry.first; });
  if (named == kSkinModeNames.end())
    throw Error(options_input, "mode",
                "expected \"auto\", \"rigid\" or \"smooth\", not \"" + deform.mode + "\"");
  options.mode = named->second;
  options.deform.only = deform.only.value_or(std::vector<std::string>{});
  options.deform.never = deform.never.value_or(std::vector<std::string>{});
  options.deform.only_option = "deform_joints";
  options.deform.never_option = "no_deform";
  return options;
}

PySkin skin(std::shared_ptr<const Mesh> mesh, std::shared_ptr<const Rig> rig,
            const std::optional<std::string>& strategy, double review_threshold,
            py::handle overrides, const DeformKeywords& deform) {
  // As in the CLI: the overrides are read (and checked) before any work.
  const std::optional<OverrideSet> set = overrides_from_python(overrides);
  const RigidSkinOptions options = skin_options(strategy, review_threshold, deform);
  const MeshPlacement placement = placement_of(deform);
  std::shared_ptr<RigidSkinResult> result;
  {
    py::gil_scoped_release release;
    // As the CLI's rig and skin --rig: a template's rig is in the templates' units and +Y up; an
    // imported one (rig_from_joints) is in its DCC's space, which the check cannot know.
    const bool template_rig = built_from_template(rig->skeleton);
    MeshFitCheck fit;
    fit.scale = template_rig && !deform.mesh_scale;
    fit.up = template_rig && !deform.mesh_up;
    fit.scale_option = "mesh_scale=";
    fit.up_option = "mesh_up=";
    std::optional<Mesh> moved = placed_and_checked(*mesh, rig->skeleton, placement, fit);
    const std::shared_ptr<const Mesh> placed =
        moved ? std::make_shared<const Mesh>(std::move(*moved)) : mesh;
    try {
      result = std::make_shared<RigidSkinResult>(
          rigid_skin(*placed, *rig, options, set ? &*set : nullptr));
    } catch (const Error& e) {
      // A joint name the rig lacks is a wrong keyword, named as the other options' errors are.
      if (e.pointer() != options.deform.only_option && e.pointer() != options.deform.never_option)
        throw;
      throw Error(options_input, e.pointer(), e.message());
    }
  }
  // The result is in the mesh's space, as given: the rig comes along, as the CLI's .glb has it.
  if (!placement.is_identity())
    rig = std::make_shared<const Rig>(rig_in_mesh_space(*rig, placement));
  return PySkin{std::move(mesh), std::move(rig), std::move(result)};
}

// The indices of the items `keep` accepts (shells flagged, shells smooth ...).
template <class T, class Keep>
std::vector<std::size_t> indices_where(const std::vector<T>& items, Keep keep) {
  std::vector<std::size_t> out;
  for (std::size_t k = 0; k < items.size(); ++k)
    if (keep(items[k])) out.push_back(k);
  return out;
}

// ---- errors

PyObject* error_type = nullptr;
PyObject* output_error_type = nullptr;

// Text that may hold a file name's stray bytes: decoded with replacement characters, never failing.
py::object text(const std::string& s) {
  return py::reinterpret_steal<py::object>(
      PyUnicode_DecodeUTF8(s.data(), static_cast<Py_ssize_t>(s.size()), "replace"));
}

void raise_error(PyObject* type, const Error& e) {
  py::object what = text(e.what());
  py::object instance = py::reinterpret_steal<py::object>(PyObject_CallOneArg(type, what.ptr()));
  if (!instance) return;  // the call set a Python error already
  instance.attr("file") = text(e.file());
  instance.attr("pointer") = text(e.pointer());
  instance.attr("message") = text(e.message());
  instance.attr("line") = e.line();
  instance.attr("column") = e.column();
  PyErr_SetObject(type, instance.ptr());
}

const char* module_doc = R"(autorig: rigid skinning from Python.

Build a rig (load_rig, rig_from_skeleton, rig_from_joints), give a mesh (read_mesh, or Mesh(positions,
faces)), then rigid_skin(mesh, rig) or rigid_skin(positions, faces, rig): every shell (connected
piece) goes whole to one joint. The result holds per-vertex weights, the weights JSON, the per-shell
report and the skeleton as dicts equal to what `autorig skin` writes, and can write a skinned .glb.
Failures raise autorig.Error with the text the CLI prints after "autorig: error: ".)";

}  // namespace
}  // namespace autorig::python

using namespace autorig;
using namespace autorig::python;

PYBIND11_MODULE(autorig, m) {
  m.doc() = module_doc;
  m.attr("__version__") = AUTORIG_VERSION;

  // autorig.Error(Exception) and autorig.OutputError(autorig.Error), with file, pointer, message,
  // line and column attributes.
  error_type = PyErr_NewExceptionWithDoc("autorig.Error",
                                         "An autorig failure: a broken template, guides, mesh or "
                                         "overrides input, or a bad argument. str(e) is\n"
                                         "the CLI's message; e.file, e.pointer (a JSON pointer or "
                                         "place such as 'face 3'), e.message, e.line\n"
                                         "and e.column give its parts.",
                                         PyExc_Exception, nullptr);
  output_error_type = PyErr_NewExceptionWithDoc(
      "autorig.OutputError", "An output file could not be written.", error_type, nullptr);
  m.attr("Error") = py::handle(error_type);
  m.attr("OutputError") = py::handle(output_error_type);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const autorig::OutputError& e) {
      raise_error(output_error_type, e);
    } catch (const autorig::Error& e) {
      raise_error(error_type, e);
    }
  });

  // ---- strategies
  m.def(
      "strategies",
      [] {
        py::list out;
        for (const RigidStrategyInfo& s : rigid_strategies()) {
          py::dict d;
          d["name"] = s.name;
          d["help"] = s.help;
          out.append(d);
        }
        return out;
      },
      "Every rigid strategy as {'name', 'help'}, the default first.");
  m.def(
      "default_strategy", [] { return default_rigid_strategy(); },
      "The name of the default strategy.");
  m.def(
      "maya_node_names", [](const std::vector<std::string>& ids) { return maya_node_names(ids); },
      py::arg("ids"),
      "Maya-legal, unique node names for joint IDs, in order: the names `autorig skin -o W.xml` "
      "writes (letters, digits and '_' from the UTF-8 bytes, '_' before a leading digit, _1, _2 "
      "... after a name already taken).");

  // ---- Mesh
  py::class_<PyMesh>(
      m, "Mesh", "A mesh: positions in the caller's (or the file's) vertex order, polygon faces.")
      .def(py::init(&make_mesh), py::arg("positions"), py::arg("faces"),
           py::arg("face_sizes") = py::none(), py::arg("objects") = py::none(),
           py::arg("name") = mesh_input,
           R"(Mesh(positions, faces, face_sizes=None, objects=None, name="<mesh>")

positions: (n, 3) numbers, as a list of rows, a flat list, or any buffer (numpy array ...).
faces: a list of faces, each a list of vertex indices (n-gons welcome), or an integer array of shape
  (faces, corners), or a flat list/array of indices with face_sizes (None: triangles).
objects: optionally one object number per vertex; welding never joins two objects.
name: how messages and the report name the mesh (a file's path, an object's name).
Vertices keep their order and count: weights come back one per vertex, in this order.)")
      .def_property_readonly("vertex_count",
                             [](const PyMesh& m_) { return m_.mesh->vertex_count(); })
      .def_property_readonly("face_count", [](const PyMesh& m_) { return m_.mesh->face_count(); })
      .def_property_readonly("file", [](const PyMesh& m_) { return m_.mesh->file; })
      .def_property_readonly(
          "positions", [](const PyMesh& m_) { return positions_of(*m_.mesh); },
          "(n, 3) float32 array, a copy")
      .def_property_readonly(
          "faces", [](const PyMesh& m_) { return faces_of(*m_.mesh); }, "list of lists of indices")
      .def_property_readonly(
          "face_sizes",
          [](const PyMesh& m_) {
            std::vector<std::uint32_t> sizes;
            for (std::size_t f = 0; f < m_.mesh->face_count(); ++f)
              sizes.push_back(m_.mesh->face_start[f + 1] - m_.mesh->face_start[f]);
            return array_1d(sizes, "Mesh.face_sizes");
          })
      .def_property_readonly(
          "face_vertices",
          [](const PyMesh& m_) { return array_1d(m_.mesh->face_vertices, "Mesh.face_vertices"); },
          "the faces' indices, flat (uint32 array); face_sizes splits them")
      .def_property_readonly(
          "objects",
          [](const PyMesh& m_) -> py::object {
            if (m_.mesh->object.empty()) return py::none();
            return array_1d(m_.mesh->object, "Mesh.objects");
          },
          "one object number per vertex (uint32 array), or None for one object")
      .def_property_readonly(
          "warnings", [](const PyMesh& m_) { return m_.warnings; },
          "what the reader repaired (glTF inputs)")
      .def("__len__", [](const PyMesh& m_) { return m_.mesh->vertex_count(); })
      .def("__repr__", [](const PyMesh& m_) {
        return "<autorig.Mesh " + std::to_string(m_.mesh->vertex_count()) + " vertices, " +
               std::to_string(m_.mesh->face_count()) + " faces>";
      });

  m.def(
      "read_mesh",
      [](const std::string& path) {
        PyMesh out;
        std::vector<std::string> warnings;
        out.mesh = std::make_shared<Mesh>(read_input_mesh(path, warnings));
        out.warnings = std::move(warnings);
        return out;
      },
      py::arg("path"),
      "A mesh from OBJ, PLY, OFF or STL, or the skinned meshes of a .gltf/.glb (as `autorig skin "
      "--mesh` reads it).");

  // ---- Rig
  py::class_<PyRig>(m, "Rig", "A skeleton (joints parents-first) and its chains.")
      .def_property_readonly("name", [](const PyRig& r) { return r.rig->name; })
      .def_property_readonly("joint_names", [](const PyRig& r) { return joint_names(*r.rig); })
      .def_property_readonly(
          "parents",
          [](const PyRig& r) {
            std::vector<int> out;
            for (const Joint& j : r.rig->skeleton.joints()) out.push_back(j.parent);
            return out;
          },
          "each joint's parent index, -1 for a root")
      .def_property_readonly(
          "positions",
          [](const PyRig& r) {
            const Skeleton& s = r.rig->skeleton;
            require_numpy("Rig.positions");
            py::array_t<double> out({static_cast<py::ssize_t>(s.size()), py::ssize_t{3}});
            auto w = out.mutable_unchecked<2>();
            for (std::size_t j = 0; j < s.size(); ++j)
              for (py::ssize_t c = 0; c < 3; ++c)
                w(static_cast<py::ssize_t>(j), c) = s[j].position[c];
            return out;
          },
          "(joints, 3) bind positions")
      .def_property_readonly(
          "chain_end_markers",
          [](const PyRig& r) {
            py::list out;
            for (const Joint& j : r.rig->skeleton.joints())
              if (j.chain_end_marker) out.append(j.id);
            return out;
          },
          "the ids of the template chains' end markers (finger_L_end, a leg's toe: where their "
          "parent's bone stops), in joint order; none in an imported skeleton")
      .def(
          "joint_index",
          [](const PyRig& r, const std::string& id) { return r.rig->skeleton.index(id); },
          py::arg("name"))
      .def(
          "skeleton", [](const PyRig& r) { return to_python(skeleton_to_json(*r.rig)); },
          "The skeleton file's content as a dict (what `autorig build` / `--skeleton` writes).")
      .def(
          "skeleton_text", [](const PyRig& r) { return skeleton_to_text(*r.rig); },
          "The skeleton file's exact text.")
      .def(
          "write_skeleton",
          [](const PyRig& r, const std::string& path) {
            write_file_atomically(path, skeleton_to_text(*r.rig));
          },
          py::arg("path"), "Writes the skeleton file (through a temporary and a rename).")
      .def("__len__", [](const PyRig& r) { return r.rig->skeleton.size(); })
      .def("__repr__", [](const PyRig& r) {
        return "<autorig.Rig '" + r.rig->name + "': " + std::to_string(r.rig->skeleton.size()) +
               " joints, " + std::to_string(r.rig->chains.size()) + " chains>";
      });

  m.def(
      "load_rig",
      [](const std::string& path, const std::string& guides) {
        return PyRig{std::make_shared<Rig>(load_rig(path, guides))};
      },
      py::arg("path"), py::arg("guides") = "",
      "A rig from a template (built with the guides file when given) or a skeleton file, as the "
      "CLI's --rig.");
  m.def(
      "rig_from_skeleton",
      [](py::handle skeleton) {
        return PyRig{std::make_shared<Rig>(
            rig_from_skeleton_json(to_json(skeleton, skeleton_input), skeleton_input))};
      },
      py::arg("skeleton"),
      "A rig from a dict in the skeleton file's format (what Rig.skeleton() returns).");
  m.def(
      "rig_from_joints",
      [](const std::vector<std::string>& names, py::handle parents, py::handle positions,
         py::handle orientations, py::handle deform, const std::string& name) {
        return PyRig{std::make_shared<Rig>(
            rig_from_python(names, parents, positions, orientations, deform, name))};
      },
      py::arg("names"), py::arg("parents"), py::arg("positions"),
      py::arg("orientations") = py::none(), py::arg("deform") = py::none(), py::arg("name") = "",
      R"(A rig from joints given one by one (a DCC's armature).

names: unique joint names. parents: per joint, the parent's index or name, or None / -1 for a root.
positions: (joints, 3) bind positions, in the mesh's space. orientations: optional (joints, 4)
quaternions [x, y, z, w] (the skeleton file's order); identity when omitted. deform: optional
True/False per joint (False: a control joint that gets no shell).
Joints listed before their parent are moved after it; Rig.joint_names gives the final order. The
chains come from the hierarchy, as for an imported glTF.)");

  // ---- Shells
  py::class_<PyShells>(m, "Shells", "The connected pieces of a mesh after welding seams.")
      .def_property_readonly("count", [](const PyShells& s) { return s.shells->count(); })
      .def("__len__", [](const PyShells& s) { return s.shells->count(); })
      .def_property_readonly(
          "shell_of",
          [](const PyShells& s) { return array_1d(s.shells->shell_of, "Shells.shell_of"); },
          "per vertex, its shell (int32 array; -1 for a vertex no face uses)")
      .def_property_readonly("sizes",
                             [](const PyShells& s) {
                               std::vector<std::uint32_t> sizes;
                               for (std::size_t k = 0; k < s.shells->count(); ++k)
                                 sizes.push_back(static_cast<std::uint32_t>(s.shells->size(k)));
                               return array_1d(sizes, "Shells.sizes");
                             })
      .def(
          "members",
          [](const PyShells& s, std::size_t shell) {
            if (shell >= s.shells->count())
              throw py::index_error("no shell " + std::to_string(shell));
            return array_1d(
                std::vector<std::uint32_t>(s.shells->members.begin() + s.shells->start[shell],
                                           s.shells->members.begin() + s.shells->start[shell + 1]),
                "Shells.members()");
          },
          py::arg("shell"), "the shell's vertex indices, ascending")
      .def(
          "key",
          [](const PyShells& s, std::size_t shell) {
            if (shell >= s.shells->count())
              throw py::index_error("no shell " + std::to_string(shell));
            const ShellKey key = shell_key(*s.mesh, *s.shells, shell);
            py::dict d;
            d["center"] = py::make_tuple(key.center.x(), key.center.y(), key.center.z());
            d["vertices"] = key.welded_vertices;
            return d;
          },
          py::arg("shell"),
          "the overrides file's key of a shell: {'center': (x, y, z), 'vertices': welded count}");

  m.def(
      "find_shells",
      [](const PyMesh& mesh) {
        return PyShells{mesh.mesh, std::make_shared<Shells>(find_shells(*mesh.mesh))};
      },
      py::arg("mesh"));
  m.def(
      "find_shells",
      [](py::handle positions, py::handle faces, py::handle face_sizes, py::handle objects,
         const std::string& name) {
        PyMesh mesh = make_mesh(positions, faces, face_sizes, objects, name);
        return PyShells{mesh.mesh, std::make_shared<Shells>(find_shells(*mesh.mesh))};
      },
      py::arg("positions"), py::arg("faces"), py::arg("face_sizes") = py::none(),
      py::arg("objects") = py::none(), py::arg("name") = mesh_input);

  // ---- Skin result
  py::class_<PySkin>(m, "SkinResult",
                     "What rigid_skin gives: per shell a joint (or, for a smooth shell, a blend), "
                     "weights per vertex.")
      .def_property_readonly("strategy", [](const PySkin& s) { return s.result->strategy; })
      .def_property_readonly("vertex_count",
                             [](const PySkin& s) { return s.result->weights.vertex_count(); })
      .def_property_readonly("mesh",
                             [](const PySkin& s) {
                               return PyMesh{s.mesh, {}};
                             })
      .def_property_readonly("rig", [](const PySkin& s) { return PyRig{s.rig}; })
      .def_property_readonly(
          "shells",
          [](const PySkin& s) {
            return PyShells{s.mesh, std::shared_ptr<const Shells>(s.result, &s.result->shells)};
          })
      .def_property_readonly(
          "vertex_joints",
          [](const PySkin& s) {
            const Weights& w = s.result->weights;
            std::vector<std::int32_t> out(w.vertex_count(), -1);
            for (std::size_t v = 0; v < w.vertex_count(); ++v) {
              float best = 0;
              for (std::uint32_t i = w.start[v]; i < w.start[v + 1]; ++i)
                if (w.influences[i].weight > best) {
                  best = w.influences[i].weight;
                  out[v] = w.influences[i].joint;
                }
            }
            return array_1d(out, "SkinResult.vertex_joints");
          },
          "per vertex, the index of its (heaviest) joint: int32 array in the mesh's vertex order")
      .def(
          "vertex_weights",
          [](const PySkin& s) {
            const Weights& w = s.result->weights;
            py::list out(w.vertex_count());
            for (std::size_t v = 0; v < w.vertex_count(); ++v) {
              py::list list(w.start[v + 1] - w.start[v]);
              std::size_t k = 0;
              for (std::uint32_t i = w.start[v]; i < w.start[v + 1]; ++i)
                list[k++] = py::make_tuple(w.influences[i].joint, w.influences[i].weight);
              out[v] = std::move(list);
            }
            return out;
          },
          "per vertex, a list of (joint index, weight)")
      .def(
          "weights",
          [](const PySkin& s) {
            return to_python(weights_to_json(s.rig->skeleton, s.result->weights));
          },
          "the weights as a dict equal to the weights JSON `autorig skin -o W.json` writes")
      .def(
          "report",
          [](const PySkin& s) {
            return to_python(shell_report_to_json(s.input(), s.result->assignments,
                                                  s.result->strategy, s.result->deform.left_out,
                                                  s.result->treatments));
          },
          "the per-shell report as a dict equal to what `--report` writes")
      .def(
          "skeleton", [](const PySkin& s) { return to_python(skeleton_to_json(*s.rig)); },
          "the skeleton as a dict equal to what `--skeleton` writes")
      .def(
          "summary",
          [](const PySkin& s) { return skin_summary(s.mesh->file, *s.mesh, *s.rig, *s.result); },
          "the summary `autorig skin` prints (the mesh named as Mesh.file): counts, strategy and "
          "the first shells flagged for review")
      .def_property_readonly("shell_joints",
                             [](const PySkin& s) {
                               std::vector<std::int32_t> out;
                               for (const ShellAssignment& a : s.result->assignments)
                                 out.push_back(a.joint);
                               return array_1d(out, "SkinResult.shell_joints");
                             })
      .def_property_readonly(
          "smooth_shells",
          [](const PySkin& s) {
            return indices_where(s.result->treatments,
                                 [](const ShellTreatment& t) { return t.smooth; });
          },
          "the shells that got smooth weights (the report's \"treatment\" says why)")
      .def_property_readonly(
          "flagged",
          [](const PySkin& s) {
            return indices_where(s.result->assignments,
                                 [](const ShellAssignment& a) { return a.flagged; });
          },
          "the shells flagged for review")
      .def_property_readonly(
          "left_out_joints",
          [](const PySkin& s) {
            return to_python(left_out_to_json(s.rig->skeleton, s.result->deform.left_out));
          },
          "the joints that took no shell because they do not deform, as the report lists them: "
          "[{'joint', 'index', 'rule', 'why'}]")
      .def_property_readonly(
          "unmatched_overrides", [](const PySkin& s) { return s.result->unmatched_overrides; },
          "one message per override that matched no shell (the CLI's warnings)")
      .def(
          "write_glb",
          [](const PySkin& s, const std::string& path) {
            write_skinned_glb(*s.mesh, *s.rig, s.result->weights, path);
          },
          py::arg("path"),
          "Writes a new skinned .glb: the mesh as one skinned node, the skeleton, the weights.");

  auto rigid_skin_doc =
      R"(rigid_skin(mesh, rig, strategy=None, review_threshold=0.5, overrides=None, deform_joints=None,
           no_deform=None, ball_joints="child", mode="auto", mesh_scale=None, mesh_up=None)
rigid_skin(positions, faces, rig, strategy=None, review_threshold=0.5, overrides=None, face_sizes=None, objects=None,
           name="<mesh>", deform_joints=None, no_deform=None, ball_joints="child", mode="auto",
           mesh_scale=None, mesh_up=None)

Finds the shells, runs the strategy (None: the default; see strategies()), applies the overrides
(a file path, or a dict in the overrides file's format) and gives one joint per shell and per vertex,
as `autorig skin` does. deform_joints: a list of the only joints that may take shells; no_deform: a
list of joints that take none (besides the joints of an imported rig that the name and outside rules
leave out); the report's "left_out_joints" says which were left out and why. ball_joints: the rig's
convention for a ball centred on a joint, which the joint and its parent move the same ("parent" or
"child"). mode: "auto" (the default) gives smooth weights, blended over several joints, to each
shell whose skin bends at a joint inside it and keeps the rest rigid; "rigid" puts every shell whole
on one joint; "smooth" blends every shell. The result's smooth_shells and the report's "treatment"
say which shells were blended and why. A mesh in other units than the rig, or with another up axis,
is refused with an error that gives the mesh_scale or mesh_up that fits it, as `autorig rig` does:
mesh_scale multiplies the positions, mesh_up ("z" from a Z-up tool) names the mesh's up axis, each
is then not checked, and the result (its skeleton, write_glb) is in the mesh's space as given.)";
  m.def(
      "rigid_skin",
      [](const PyMesh& mesh, const PyRig& rig, const std::optional<std::string>& strategy,
         double review_threshold, py::handle overrides,
         std::optional<std::vector<std::string>> deform_joints,
         std::optional<std::vector<std::string>> no_deform, const std::string& ball_joints,
         const std::string& mode, std::optional<double> mesh_scale,
         std::optional<std::string> mesh_up) {
        return skin(mesh.mesh, rig.rig, strategy, review_threshold, overrides,
                    {std::move(deform_joints), std::move(no_deform), ball_joints, mode, mesh_scale,
                     std::move(mesh_up)});
      },
      py::arg("mesh"), py::arg("rig"), py::arg("strategy") = py::none(),
      py::arg("review_threshold") = RigidOptions{}.review_threshold,
      py::arg("overrides") = py::none(), py::arg("deform_joints") = py::none(),
      py::arg("no_deform") = py::none(), py::arg("ball_joints") = "child", py::arg("mode") = "auto",
      py::arg("mesh_scale") = py::none(), py::arg("mesh_up") = py::none(), rigid_skin_doc);
  m.def(
      "rigid_skin",
      [](py::handle positions, py::handle faces, const PyRig& rig,
         const std::optional<std::string>& strategy, double review_threshold, py::handle overrides,
         py::handle face_sizes, py::handle objects, const std::string& name,
         std::optional<std::vector<std::string>> deform_joints,
         std::optional<std::vector<std::string>> no_deform, const std::string& ball_joints,
         const std::string& mode, std::optional<double> mesh_scale,
         std::optional<std::string> mesh_up) {
        PyMesh mesh = make_mesh(positions, faces, face_sizes, objects, name);
        return skin(mesh.mesh, rig.rig, strategy, review_threshold, overrides,
                    {std::move(deform_joints), std::move(no_deform), ball_joints, mode, mesh_scale,
                     std::move(mesh_up)});
      },
      py::arg("positions"), py::arg("faces"), py::arg("rig"), py::arg("strategy") = py::none(),
      py::arg("review_threshold") = RigidOptions{}.review_threshold,
      py::arg("overrides") = py::none(), py::arg("face_sizes") = py::none(),
      py::arg("objects") = py::none(), py::arg("name") = mesh_input,
      py::arg("deform_joints") = py::none(), py::arg("no_deform") = py::none(),
      py::arg("ball_joints") = "child", py::arg("mode") = "auto",
      py::arg("mesh_scale") = py::none(), py::arg("mesh_up") = py::none(), rigid_skin_doc);

  // ---- skinned glTF, re-skinned against its own skeleton
  py::class_<PyGltf>(
      m, "SkinnedGltf",
      "A skinned .gltf/.glb/.fbx: its mesh and its own skeleton (chains from the hierarchy).")
      .def_property_readonly(
          "mesh",
          [](const PyGltf& g) {
            return PyMesh{std::shared_ptr<const Mesh>(g.file, &g.file->mesh), g.warnings};
          })
      .def_property_readonly(
          "rig",
          [](const PyGltf& g) { return PyRig{std::shared_ptr<const Rig>(g.file, &g.file->rig)}; })
      .def_property_readonly("warnings", [](const PyGltf& g) { return g.warnings; })
      .def(
          "write_reskinned",
          [](const PyGltf& g, const PySkin& s, const std::string& path) {
            if (!g.file->document)
              throw Error(path, "",
                          "only a glTF is re-written with new weights; this file is not one: write "
                          "the result "
                          "as a new .glb with write_glb");
            if (s.mesh.get() != &g.file->mesh || s.rig.get() != &g.file->rig)
              throw Error(path, "", "the skin result was not made from this file's mesh and rig");
            write_reskinned_glb(*g.file, s.result->weights, path);
          },
          py::arg("result"), py::arg("path"),
          "Writes the file back as .glb with the result's weights and everything else as it was.");
  m.def(
      "read_skinned_file",
      [](const std::string& path) {
        auto file = std::make_shared<SkinnedFile>(read_skinned_file(path));
        std::vector<std::string> warnings = file->warnings;
        return PyGltf{std::move(file), std::move(warnings)};
      },
      py::arg("path"),
      "A skinned .gltf, .glb or .fbx to re-skin against its own skeleton (as `autorig skin IN`). A "
      "glTF "
      "can be written back with write_reskinned; an FBX is never re-written: write the result with "
      "write_glb, as `autorig skin IN.fbx -o OUT.glb` does.");
  m.def(
      "read_skinned_gltf",
      [](const std::string& path) {
        auto file = std::make_shared<SkinnedFile>(read_skinned_gltf(path));
        std::vector<std::string> warnings = file->warnings;
        return PyGltf{std::move(file), std::move(warnings)};
      },
      py::arg("path"),
      "A skinned glTF to re-skin against its own skeleton (as `autorig skin IN.glb`).");
}
