// write_skinned_glb (gltf_io.h): a new GLB for a Mesh and a Rig, written through a StagedFile
// (framework/file_io.h), so a failure leaves no file. The joints become nodes with their bind
// transforms relative to the parent, the mesh one node with one triangle primitive (faces as
// fans) skinned by one skin over every joint.
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "framework/error.h"
#include "framework/file_io.h"
#include "skinning/big_arrays.h"
#include "skinning/glb_container.h"
#include "skinning/gltf_append.h"
#include "skinning/gltf_document.h"
#include "skinning/gltf_io.h"
#include "skinning/gltf_weights_encode.h"

namespace autorig {

using gltf_detail::add_accessor;
using gltf_detail::add_view;
using gltf_detail::append_matrix;
using gltf_detail::json;
using gltf_detail::kArrayBuffer;
using gltf_detail::kElementArrayBuffer;
using gltf_detail::kFloat;
using gltf_detail::kUnsignedInt;
using gltf_detail::kUnsignedShort;
using gltf_detail::Mat4;
using gltf_detail::NewViews;

namespace {

Mat4 rigid_inverse(const Transform& t) {
  Mat4 m = Mat4::Identity();
  Eigen::Matrix3d r = t.rotation.normalized().toRotationMatrix().transpose();
  m.topLeftCorner<3, 3>() = r;
  m.block<3, 1>(0, 3) = -(r * t.translation);
  return m;
}

// Joints as nodes, with their bind transforms relative to the parent, then the mesh's node; the
// scene, and the skin with its inverse bind matrices.
void add_skeleton(const Skeleton& skeleton, const std::string& mesh_name, json& out,
                  NewViews& added) {
  const std::size_t joint_count = skeleton.size();
  json nodes = json::array();
  std::vector<std::vector<int>> children(joint_count);
  std::vector<int> roots;
  for (std::size_t j = 0; j < joint_count; ++j) {
    if (skeleton[j].parent >= 0)
      children[skeleton[j].parent].push_back(static_cast<int>(j));
    else
      roots.push_back(static_cast<int>(j));
  }
  std::vector<unsigned char> matrices;
  matrices.reserve(joint_count * 64);
  for (std::size_t j = 0; j < joint_count; ++j) {
    Transform local = skeleton.local(static_cast<int>(j));
    Quat q = local.rotation.normalized();
    json node = {
        {"name", skeleton[j].id},
        {"translation", {local.translation.x(), local.translation.y(), local.translation.z()}},
        {"rotation", {q.x(), q.y(), q.z(), q.w()}}};
    if (!children[j].empty()) node["children"] = children[j];
    nodes.push_back(std::move(node));
    append_matrix(matrices, rigid_inverse(skeleton.world(static_cast<int>(j))));
  }
  const int mesh_node = static_cast<int>(joint_count);
  nodes.push_back({{"name", mesh_name}, {"mesh", 0}, {"skin", 0}});
  out["nodes"] = std::move(nodes);
  std::vector<int> scene_nodes = roots;
  scene_nodes.push_back(mesh_node);
  out["scenes"] = json::array({{{"nodes", scene_nodes}}});
  out["scene"] = 0;

  const int ibm_view = add_view(out, added, std::move(matrices), 0);
  json skin = {{"joints", json::array()},
               {"inverseBindMatrices", add_accessor(out, ibm_view, kFloat, joint_count, "MAT4")}};
  for (std::size_t j = 0; j < joint_count; ++j) skin["joints"].push_back(j);
  if (roots.size() == 1) skin["skeleton"] = roots[0];
  out["skins"] = json::array({skin});
}

// Positions, with the min and max the spec requires; returns the accessor.
int add_positions(const Mesh& mesh, json& out, NewViews& added, const std::string& path) {
  const std::size_t vertex_count = mesh.vertex_count();
  std::vector<unsigned char> positions;
  reserve_big(positions, vertex_count * 12);
  positions.resize(vertex_count * 12);
  std::memcpy(positions.data(), mesh.positions.data()->data(), positions.size());
  Vec3f low = mesh.positions[0], high = mesh.positions[0];
  for (const Vec3f& p : mesh.positions) {
    if (!p.allFinite()) throw Error(path, "", "a vertex position is not finite");
    low = low.cwiseMin(p);
    high = high.cwiseMax(p);
  }
  const int position_view = add_view(out, added, std::move(positions), kArrayBuffer);
  const int position_accessor = add_accessor(out, position_view, kFloat, vertex_count, "VEC3");
  out["accessors"][position_accessor]["min"] = {low.x(), low.y(), low.z()};
  out["accessors"][position_accessor]["max"] = {high.x(), high.y(), high.z()};
  return position_accessor;
}

// Faces as triangle fans; 16-bit indices while they fit (65535 itself is reserved). Returns the
// accessor.
int add_triangle_indices(const Mesh& mesh, json& out, NewViews& added, const std::string& path) {
  const std::size_t vertex_count = mesh.vertex_count();
  std::size_t corners = 0;
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    std::size_t size = mesh.face_start[f + 1] - mesh.face_start[f];
    if (size >= 3) corners += 3 * (size - 2);
  }
  if (corners == 0) throw Error(path, "", "the mesh has no faces to write");
  const bool short_indices = vertex_count <= 65535;
  std::vector<unsigned char> indices;
  reserve_big(indices, corners * (short_indices ? 2 : 4));
  indices.resize(corners * (short_indices ? 2 : 4));
  std::size_t at = 0;
  auto put = [&](std::uint32_t v) {
    if (v >= vertex_count)
      throw Error(path, "", "a face uses vertex " + std::to_string(v) + ", out of range");
    if (short_indices) {
      auto s = static_cast<std::uint16_t>(v);
      std::memcpy(indices.data() + at, &s, 2);
      at += 2;
    } else {
      std::memcpy(indices.data() + at, &v, 4);
      at += 4;
    }
  };
  for (std::size_t f = 0; f < mesh.face_count(); ++f) {
    const std::uint32_t* face = mesh.face_vertices.data() + mesh.face_start[f];
    const std::size_t size = mesh.face_start[f + 1] - mesh.face_start[f];
    for (std::size_t i = 1; i + 1 < size; ++i) {
      put(face[0]);
      put(face[i]);
      put(face[i + 1]);
    }
  }
  const int index_view = add_view(out, added, std::move(indices), kElementArrayBuffer);
  return add_accessor(out, index_view, short_indices ? kUnsignedShort : kUnsignedInt, corners,
                      "SCALAR");
}

}  // namespace

void write_skinned_glb(const Mesh& mesh, const Rig& rig, const Weights& weights,
                       StagedFile& output) {
  const std::string& path = output.path();
  const Skeleton& skeleton = rig.skeleton;
  const std::size_t joint_count = skeleton.size(), vertex_count = mesh.vertex_count();
  if (joint_count == 0) throw Error(path, "", "the rig has no joints to write");
  if (joint_count > 65536) throw Error(path, "", "more than 65536 joints in one skin");
  if (vertex_count == 0) throw Error(path, "", "the mesh has no vertices to write");
  gltf_detail::check_weights(weights, vertex_count, joint_count, path);

  json out = json::object();
  out["asset"] = {{"version", "2.0"}, {"generator", "autorig"}};
  out["bufferViews"] = json::array();
  out["accessors"] = json::array();
  NewViews added;
  std::string mesh_name = std::filesystem::path(mesh.file).stem().string();
  if (mesh_name.empty()) mesh_name = "mesh";
  add_skeleton(skeleton, mesh_name, out, added);
  const int position_accessor = add_positions(mesh, out, added, path);
  const int index_accessor = add_triangle_indices(mesh, out, added, path);

  json attributes = {{"POSITION", position_accessor}};
  std::vector<int> identity(joint_count);
  for (std::size_t j = 0; j < joint_count; ++j) identity[j] = static_cast<int>(j);
  std::vector<std::size_t> replaced;  // none: the attributes are new
  set_skin_attributes(out, added, attributes,
                      gltf_detail::encode(weights, 0, vertex_count, identity, joint_count <= 256),
                      vertex_count, replaced);
  out["meshes"] = json::array(
      {{{"name", mesh_name},
        {"primitives",
         json::array({{{"attributes", attributes}, {"indices", index_accessor}, {"mode", 4}}})}}});
  gltf_detail::BinaryChunk bin;
  gltf_detail::place_new_views(out, added, bin);
  out["buffers"] = json::array({{{"byteLength", bin.padded_size()}}});
  gltf_detail::write_glb(output, out, bin);
}

void write_skinned_glb(const Mesh& mesh, const Rig& rig, const Weights& weights,
                       const std::string& path) {
  StagedFile output(path);
  write_skinned_glb(mesh, rig, weights, output);
  output.commit();
}

}  // namespace autorig
