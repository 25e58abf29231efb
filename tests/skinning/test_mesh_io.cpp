// Mesh readers: every format keeps the file's vertices in the file's order and count, keeps every
// face as written (any size, degenerate, non-manifold), and turns a broken file into one Error
// that names it. Fixtures: tests/data/meshes (pieces.* hold the same geometry in each format) and
// files the tests write under the build folder.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <unistd.h>

#include "framework/error.h"
#include "skinning/mesh.h"
#include "skinning/mesh_io.h"
#include "skinning/weights.h"

namespace fs = std::filesystem;
using autorig::Error;
using autorig::Mesh;
using autorig::read_mesh;
using autorig::Vec3f;

namespace {

const std::string meshes = std::string(AUTORIG_TEST_DATA) + "/meshes";

std::string output_path(const std::string& name) {
  fs::path dir = fs::path(AUTORIG_BINARY_DIR) / "test_output" / "mesh_io";
  fs::create_directories(dir);
  return (dir / name).string();
}

std::string write_file(const std::string& name, const std::string& bytes) {
  std::string path = output_path(name);
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The geometry of tests/data/meshes/pieces.*.
const std::vector<Vec3f> piece_positions = {
    {0, 0, 0},       {1, 0, 0},    {1, 1, 0},       {0, 1, 0},    {0.5f, 0.5f, 1}, {0.5f, -1, 0.5f},
    {0.5f, 2, 0.5f}, {5, 5, 5},    {2, 0, 0},       {3, 0, 0},    {4, 0, 0},       {0, 0, 3},
    {1, 0, 3},       {1.5f, 1, 3}, {0.5f, 1.5f, 3}, {-0.5f, 1, 3}};
const std::vector<std::vector<std::uint32_t>> piece_faces = {
    {0, 1, 2, 3}, {1, 2, 4}, {1, 2, 5}, {2, 1, 6}, {0, 0, 1}, {8, 9, 10}, {11, 12, 13, 14, 15}};

std::vector<std::vector<std::uint32_t>> faces_of(const Mesh& mesh) {
  std::vector<std::vector<std::uint32_t>> out;
  for (std::size_t f = 0; f < mesh.face_count(); ++f)
    out.emplace_back(mesh.face_vertices.begin() + mesh.face_start[f],
                     mesh.face_vertices.begin() + mesh.face_start[f + 1]);
  return out;
}

void expect_pieces(const Mesh& mesh) {
  ASSERT_EQ(mesh.vertex_count(), piece_positions.size());
  for (std::size_t v = 0; v < piece_positions.size(); ++v)
    EXPECT_EQ(mesh.positions[v], piece_positions[v]) << "vertex " << v;
  EXPECT_EQ(faces_of(mesh), piece_faces);
}

template <class T>
void append(std::string& bytes, T value, bool big_endian = false) {
  char raw[sizeof(T)];
  std::memcpy(raw, &value, sizeof(T));
  if (big_endian) std::reverse(raw, raw + sizeof(T));
  bytes.append(raw, sizeof(T));
}

std::string binary_stl(const std::vector<std::array<Vec3f, 3>>& facets,
                       const std::string& header = "binary") {
  std::string bytes = header;
  bytes.resize(80, ' ');
  append(bytes, static_cast<std::uint32_t>(facets.size()));
  for (const auto& facet : facets) {
    for (int i = 0; i < 3; ++i) append(bytes, 0.0f);
    for (const Vec3f& p : facet)
      for (int i = 0; i < 3; ++i) append(bytes, p[i]);
    append(bytes, std::uint16_t{0});
  }
  return bytes;
}

std::string binary_pieces_ply(bool big_endian) {
  std::string bytes =
      std::string("ply\nformat ") + (big_endian ? "binary_big_endian" : "binary_little_endian") +
      " 1.0\nelement vertex 16\nproperty double x\nproperty double y\nproperty double z\n"
      "property uchar red\nproperty float nx\nelement face 7\nproperty list uchar uint "
      "vertex_indices\n"
      "property uchar flags\nend_header\n";
  for (const Vec3f& p : piece_positions) {
    for (int i = 0; i < 3; ++i) append(bytes, static_cast<double>(p[i]), big_endian);
    append(bytes, std::uint8_t{200}, big_endian);
    append(bytes, 1.0f, big_endian);
  }
  for (const auto& face : piece_faces) {
    append(bytes, static_cast<std::uint8_t>(face.size()), big_endian);
    for (std::uint32_t v : face) append(bytes, v, big_endian);
    append(bytes, std::uint8_t{7}, big_endian);
  }
  return bytes;
}

// A PLY body written in one of the three formats: values are appended with their PLY type.
class PlyBody {
 public:
  explicit PlyBody(std::string format) : format_(std::move(format)) {}
  const std::string& format() const { return format_; }

  template <class T>
  PlyBody& value(T v) {
    if (format_ == "ascii") {
      if constexpr (sizeof(T) == 1)
        text_ += std::to_string(static_cast<int>(v));
      else
        text_ += std::to_string(v);
      text_ += ' ';
    } else {
      char raw[sizeof(T)];
      std::memcpy(raw, &v, sizeof(T));
      if (format_ == "binary_big_endian") std::reverse(raw, raw + sizeof(T));
      text_.append(raw, sizeof(T));
    }
    return *this;
  }
  PlyBody& end_line() {
    if (format_ == "ascii") text_ += '\n';
    return *this;
  }
  const std::string& bytes() const { return text_; }

 private:
  std::string format_, text_;
};

const char* const kFormats[] = {"ascii", "binary_little_endian", "binary_big_endian"};

const std::vector<Vec3f> square = {{0, 0, 0}, {1.5f, 0, 0}, {1.5f, 2.25f, 0}, {0, 2.25f, -0.125f}};

// Reading `bytes` as a file of extension `ext` gives a mesh or an autorig::Error, never anything
// else (and never a crash). Each try is a new file, removed after: rewriting one file over and
// over is slow on ext4 (it flushes a file truncated and written again).
void expect_mesh_or_error(const std::string& ext, const std::string& bytes) {
  static int serial = 0;  // and the process id: ctest runs tests side by side
  std::string path =
      output_path("try_" + std::to_string(::getpid()) + "_" + std::to_string(serial++) + "." + ext);
  std::ofstream(path, std::ios::binary)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  try {
    read_mesh(path);
  } catch (const Error&) {
  } catch (const std::exception& e) {
    ADD_FAILURE() << path << ": " << e.what();
  }
  fs::remove(path);
}

}  // namespace

TEST(Mesh, AddFaceAppendsPolygonsOfAnySize) {
  Mesh mesh;
  mesh.positions.resize(5, Vec3f::Zero());
  mesh.add_face({0, 1, 2});
  const std::uint32_t quad[] = {1, 2, 3, 4};
  mesh.add_face(quad, 4);
  EXPECT_EQ(mesh.face_count(), 2u);
  EXPECT_EQ(mesh.face_start, (std::vector<std::uint32_t>{0, 3, 7}));
  EXPECT_EQ(mesh.face_vertices, (std::vector<std::uint32_t>{0, 1, 2, 1, 2, 3, 4}));
}

TEST(Weights, RigidGivesEachVertexItsJointAtWeightOne) {
  autorig::Weights w = autorig::Weights::rigid({2, 0, -1, 5});
  ASSERT_EQ(w.vertex_count(), 4u);
  EXPECT_EQ(w.start, (std::vector<std::uint32_t>{0, 1, 2, 2, 3}));
  EXPECT_EQ(w.influences[0].joint, 2);
  EXPECT_EQ(w.influences[2].joint, 5);
  for (const auto& i : w.influences) EXPECT_EQ(i.weight, 1.0f);
}

TEST(MeshIo, ObjKeepsEveryVertexAndEveryFaceAsWritten) {
  Mesh mesh = read_mesh(meshes + "/pieces.obj");
  expect_pieces(mesh);
  EXPECT_EQ(mesh.file, meshes + "/pieces.obj");
}

TEST(MeshIo, ObjNumbersTheVerticesOfEachObject) {
  Mesh mesh = read_mesh(meshes + "/pieces.obj");
  ASSERT_EQ(mesh.object.size(), 16u);
  for (std::size_t v = 0; v < 16; ++v)
    EXPECT_EQ(mesh.object_of(v), v < 11 ? 0u : 1u) << "vertex " << v;
}

TEST(MeshIo, ObjWithoutObjectsIsOneObject) {
  Mesh mesh = read_mesh(write_file("plain.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"));
  EXPECT_TRUE(mesh.object.empty());
}

TEST(MeshIo, ObjReadsCrLfLinesContinuationsAndRelativeIndices) {
  Mesh mesh = read_mesh(write_file(
      "crlf.obj", "v 0 0 0\r\nv 1 0 \\\r\n 0\r\nv 0 1 0\r\nv 1 1 0\r\nf -4 -3 -2\r\nf 2 4 3\r\n"));
  ASSERT_EQ(mesh.vertex_count(), 4u);
  EXPECT_EQ(mesh.positions[1], Vec3f(1, 0, 0));
  EXPECT_EQ(faces_of(mesh), (std::vector<std::vector<std::uint32_t>>{{0, 1, 2}, {1, 3, 2}}));
}

TEST(MeshIo, OffKeepsEveryVertexAndEveryFaceAsWritten) {
  expect_pieces(read_mesh(meshes + "/pieces.off"));
}

TEST(MeshIo, OffAcceptsCountsOnTheKeywordLineAndColourPrefixes) {
  Mesh mesh = read_mesh(write_file(
      "colour.off",
      "COFF 3 1 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n0 1 0 0 0 255 255\n3 2 1 0 9 9 9\n"));
  ASSERT_EQ(mesh.vertex_count(), 3u);
  EXPECT_EQ(faces_of(mesh), (std::vector<std::vector<std::uint32_t>>{{2, 1, 0}}));
}

TEST(MeshIo, AsciiPlyKeepsEveryVertexAndEveryFaceAsWritten) {
  expect_pieces(read_mesh(meshes + "/pieces.ply"));
}

TEST(MeshIo, BinaryLittleEndianPlyKeepsEveryVertexAndEveryFace) {
  expect_pieces(read_mesh(write_file("pieces_le.ply", binary_pieces_ply(false))));
}

TEST(MeshIo, BinaryBigEndianPlyKeepsEveryVertexAndEveryFace) {
  expect_pieces(read_mesh(write_file("pieces_be.ply", binary_pieces_ply(true))));
}

// The PLY decoder: layouts a PLY may have, decoded alike in ASCII and both binary byte orders.
TEST(PlyReader, DecodesPositionsAfterOtherPropertiesAndListsInsideTheVertex) {
  // Extra properties before x and between the axes (one a list), positions of three types.
  const std::string header_tail =
      " 1.0\nelement vertex 4\nproperty short id\nproperty uchar red\nproperty double x\n"
      "property list uchar float uv\nproperty float y\nproperty int8 flag\nproperty float64 z\n"
      "element face 2\nproperty list uchar int vertex_indices\nend_header\n";
  for (const char* format : kFormats) {
    PlyBody body(format);
    for (std::size_t v = 0; v < square.size(); ++v) {
      body.value(static_cast<std::int16_t>(v)).value(std::uint8_t{200});
      body.value(static_cast<double>(square[v].x()));
      body.value(std::uint8_t{2}).value(0.25f).value(0.75f);
      body.value(square[v].y()).value(std::int8_t{-3});
      body.value(static_cast<double>(square[v].z())).end_line();
    }
    body.value(std::uint8_t{3}).value(0).value(1).value(2).end_line();
    body.value(std::uint8_t{3}).value(0).value(2).value(3).end_line();
    Mesh mesh =
        read_mesh(write_file(std::string("extras_") + format + ".ply",
                             std::string("ply\nformat ") + format + header_tail + body.bytes()));
    EXPECT_EQ(mesh.positions, square) << format;
    EXPECT_EQ(faces_of(mesh), (std::vector<std::vector<std::uint32_t>>{{0, 1, 2}, {0, 2, 3}}))
        << format;
  }
}

TEST(PlyReader, ReadsAVertexIndexListWithSixteenBitCountsAndSkipsWhatFollows) {
  // Faces as "vertex_index" with ushort counts and short indices, between other face properties,
  // then an element the reader does not know.
  const std::string header_tail =
      " 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 2\nproperty uchar flags\nproperty list uint16 int16 vertex_index\n"
      "property list uchar uint corners\nelement edge 1\nproperty int vertex1\n"
      "property int vertex2\nend_header\n";
  for (const char* format : kFormats) {
    PlyBody body(format);
    for (const Vec3f& p : square) body.value(p.x()).value(p.y()).value(p.z()).end_line();
    body.value(std::uint8_t{1}).value(std::uint16_t{4});
    for (int v : {3, 2, 1, 0}) body.value(static_cast<std::int16_t>(v));
    body.value(std::uint8_t{1}).value(7u).end_line();
    body.value(std::uint8_t{1}).value(std::uint16_t{3});
    for (int v : {0, 0, 1})
      body.value(static_cast<std::int16_t>(v));  // degenerate, kept as written
    body.value(std::uint8_t{0}).end_line();
    body.value(0).value(1).end_line();
    Mesh mesh =
        read_mesh(write_file(std::string("vertex_index_") + format + ".ply",
                             std::string("ply\nformat ") + format + header_tail + body.bytes()));
    EXPECT_EQ(mesh.positions, square) << format;
    EXPECT_EQ(faces_of(mesh), (std::vector<std::vector<std::uint32_t>>{{3, 2, 1, 0}, {0, 0, 1}}))
        << format;
  }
}

TEST(PlyReader, IntegerPositionsAreReadAsNumbers) {
  const std::string header_tail =
      " 1.0\nelement vertex 3\nproperty int x\nproperty ushort y\nproperty char z\n"
      "element face 1\nproperty list uchar uint vertex_indices\nend_header\n";
  for (const char* format : kFormats) {
    PlyBody body(format);
    body.value(-70000).value(std::uint16_t{0}).value(std::int8_t{-5}).end_line();
    body.value(3).value(std::uint16_t{60000}).value(std::int8_t{0}).end_line();
    body.value(0).value(std::uint16_t{1}).value(std::int8_t{127}).end_line();
    body.value(std::uint8_t{3}).value(0u).value(1u).value(2u).end_line();
    Mesh mesh =
        read_mesh(write_file(std::string("integers_") + format + ".ply",
                             std::string("ply\nformat ") + format + header_tail + body.bytes()));
    EXPECT_EQ(mesh.positions, (std::vector<Vec3f>{{-70000, 0, -5}, {3, 60000, 0}, {0, 1, 127}}))
        << format;
  }
}

TEST(PlyReader, ANegativeVertexIndexIsAnErrorNamingTheFace) {
  const std::string header_tail =
      " 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 2\nproperty list uchar int vertex_indices\nend_header\n";
  for (const char* format : kFormats) {
    PlyBody body(format);
    for (float x : {0.0f, 1.0f, 2.0f}) body.value(x).value(0.0f).value(0.0f).end_line();
    body.value(std::uint8_t{3}).value(0).value(1).value(2).end_line();
    body.value(std::uint8_t{3}).value(0).value(-1).value(2).end_line();
    std::string path =
        write_file(std::string("negative_") + format + ".ply",
                   std::string("ply\nformat ") + format + header_tail + body.bytes());
    try {
      read_mesh(path);
      ADD_FAILURE() << format << ": read without an error";
    } catch (const Error& e) {
      EXPECT_EQ(e.file(), path);
      EXPECT_EQ(e.pointer(), "face 1") << format;
      EXPECT_NE(std::string(e.what()).find("vertex index -1 is out of range"), std::string::npos)
          << e.what();
    }
  }
}

TEST(PlyReader, FloatVertexIndicesAreRefused) {
  std::string path = write_file(
      "float_indices.ply",
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar float vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_THROW(read_mesh(path), Error);
}

TEST(PlyReader, AsciiPositionsAreTheNearestFloatToTheText) {
  // 0.1 and 1e-3 are not floats; the nearest float to the text is what a float parser gives.
  std::string path = write_file(
      "nearest.ply",
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property double z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0.1 +2.5 1e-3\n1 0 0\n0 1 0\n3 0 1 2\n");
  Mesh mesh = read_mesh(path);
  EXPECT_EQ(mesh.positions[0], Vec3f(0.1f, 2.5f, 1e-3f));
}

TEST(MeshIo, AsciiStlHasThreeVerticesPerFacetInFileOrder) {
  Mesh mesh = read_mesh(meshes + "/soup.stl");
  ASSERT_EQ(mesh.vertex_count(), 9u);  // 3 facets, the third degenerate (a repeated corner)
  EXPECT_EQ(mesh.positions[3], Vec3f(0, 0, 0));
  EXPECT_EQ(mesh.positions[6], Vec3f(2, 0, 0));
  EXPECT_EQ(mesh.positions[7], Vec3f(2, 0, 0));
  EXPECT_EQ(faces_of(mesh),
            (std::vector<std::vector<std::uint32_t>>{{0, 1, 2}, {3, 4, 5}, {6, 7, 8}}));
}

TEST(MeshIo, BinaryStlHasThreeVerticesPerFacetEvenWithASolidHeader) {
  std::vector<std::array<Vec3f, 3>> facets = {{Vec3f(0, 0, 0), Vec3f(1, 0, 0), Vec3f(0, 1, 0)},
                                              {Vec3f(0, 0, 0), Vec3f(0, 0, 0), Vec3f(0, 0, 0)}};
  for (const std::string header : {"binary", "solid exported by a tool that writes binary"}) {
    Mesh mesh = read_mesh(write_file("soup_binary.stl", binary_stl(facets, header)));
    ASSERT_EQ(mesh.vertex_count(), 6u) << header;
    EXPECT_EQ(mesh.positions[1], Vec3f(1, 0, 0));
    EXPECT_EQ(faces_of(mesh), (std::vector<std::vector<std::uint32_t>>{{0, 1, 2}, {3, 4, 5}}));
  }
}

TEST(MeshIo, AsciiStlWithSeveralSolidsHasOneObjectPerSolid) {
  std::string solid =
      " facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex 0 1 0\n  "
      "endloop\n endfacet\n";
  Mesh mesh = read_mesh(write_file(
      "two_solids.stl", "solid a\n" + solid + "endsolid a\nsolid b\n" + solid + "endsolid b\n"));
  EXPECT_EQ(mesh.object, (std::vector<std::uint32_t>{0, 0, 0, 1, 1, 1}));
}

TEST(MeshIo, UpperCaseExtensionsAreRecognised) {
  std::string path = output_path("PIECES.OBJ");
  fs::copy_file(meshes + "/pieces.obj", path, fs::copy_options::overwrite_existing);
  expect_pieces(read_mesh(path));
}

TEST(MeshIo, EveryBrokenMeshGivesOneErrorNamingTheFile) {
  // What each file in tests/data/meshes/bad must also say.
  const std::map<std::string, std::string> expected = {
      {"bad_number.ply", "expected a number, found 'zz'"},
      {"binary_size_mismatch.stl", "says 3 facets"},
      {"face_of_two.obj", "at least 3 vertices"},
      {"index_out_of_range.obj", "vertex index 4 is out of range"},
      {"index_out_of_range.off", "vertex index 3 is out of range"},
      {"index_out_of_range.ply", "vertex index 7 is out of range"},
      {"index_zero.obj", "vertex index 0 is invalid"},
      {"inf_position.off", "not finite"},
      {"nan_position.obj", "not finite"},
      {"nan_position.ply", "not finite"},
      {"nan_position.stl", "not finite"},
      {"no_end_header.ply", "in the PLY header"},
      {"no_faces.obj", "no faces"},
      {"no_faces.off", "no faces"},
      {"no_faces.ply", "no faces"},
      {"no_faces.stl", "no faces"},
      {"truncated.off", "truncated"},
      {"truncated.ply", "truncated"},
      {"truncated.stl", "truncated"},
      {"truncated_binary.ply", "truncated"},
      {"two_coordinates.obj", "three coordinates"},
      {"wrong_magic.off", "not an OFF file"},
      {"wrong_magic.ply", "not a PLY file"},
      {"wrong_magic.stl", "not an STL file"},
  };
  std::size_t seen = 0;
  for (const auto& entry : fs::directory_iterator(meshes + "/bad")) {
    std::string name = entry.path().filename().string();
    if (name == "README.md") continue;
    ++seen;
    auto want = expected.find(name);
    ASSERT_NE(want, expected.end()) << name << " has no row in the table of expected messages";
    try {
      read_mesh(entry.path().string());
      ADD_FAILURE() << name << " was read without an error";
    } catch (const Error& e) {
      EXPECT_EQ(e.file(), entry.path().string());
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(want->second), std::string::npos)
          << name << ": " << e.what();
    }
  }
  EXPECT_EQ(seen, expected.size());
}

TEST(MeshIo, AMissingFileGivesAnErrorNamingIt) {
  try {
    read_mesh(meshes + "/no_such_file.obj");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_file.obj"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos);
  }
}

TEST(MeshIo, AFolderOrAnUnknownExtensionGivesAnError) {
  EXPECT_THROW(read_mesh(output_path("folder.obj/")), Error);
  fs::create_directories(output_path("a_folder.obj"));
  EXPECT_THROW(read_mesh(output_path("a_folder.obj")), Error);
  EXPECT_THROW(read_mesh(write_file("model.fbx", "x")), Error);
}

TEST(MeshIo, ObjErrorsGiveTheLineAndColumn) {
  try {
    read_mesh(write_file("line.obj", "v 0 0 0\nv 1 0 0\n# comment\nv 0 1 x\nf 1 2 3\n"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.line(), 4);
    EXPECT_EQ(e.column(), 7);
  }
}

TEST(MeshIo, TruncatingAnyFixtureAnywhereGivesAMeshOrAnErrorNeverACrash) {
  std::vector<std::pair<std::string, std::string>> fixtures = {
      {"obj", read_file(meshes + "/pieces.obj")},
      {"off", read_file(meshes + "/pieces.off")},
      {"ply", read_file(meshes + "/pieces.ply")},
      {"stl", read_file(meshes + "/soup.stl")},
      {"ply", binary_pieces_ply(false)},
      {"ply", binary_pieces_ply(true)},
      {"stl", binary_stl({{Vec3f(0, 0, 0), Vec3f(1, 0, 0), Vec3f(0, 1, 0)}})}};
  for (const auto& [ext, bytes] : fixtures)
    for (std::size_t size = 0; size < bytes.size(); ++size)
      expect_mesh_or_error(ext, bytes.substr(0, size));
}

TEST(MeshIo, CorruptingAnyByteOfAFixtureGivesAMeshOrAnErrorNeverACrash) {
  std::vector<std::pair<std::string, std::string>> fixtures = {
      {"obj", read_file(meshes + "/pieces.obj")},
      {"off", read_file(meshes + "/pieces.off")},
      {"ply", read_file(meshes + "/pieces.ply")},
      {"ply", binary_pieces_ply(false)},
      {"stl", read_file(meshes + "/soup.stl")}};
  for (const auto& [ext, bytes] : fixtures)
    for (std::size_t at = 0; at < bytes.size(); ++at)
      for (char c : {'\0', '9', '-', '\xff'}) {
        std::string changed = bytes;
        changed[at] = c;
        expect_mesh_or_error(ext, changed);
      }
}

TEST(CheckMesh, RefusesIndicesOutOfRangeNonFinitePositionsAndNoFaces) {
  Mesh mesh;
  mesh.file = "hand-made";
  mesh.positions = {Vec3f(0, 0, 0), Vec3f(1, 0, 0), Vec3f(0, 1, 0)};
  EXPECT_THROW(autorig::check_mesh(mesh), Error);  // no faces
  mesh.add_face({0, 1, 2});
  EXPECT_NO_THROW(autorig::check_mesh(mesh));
  mesh.add_face({0, 1, 3});
  EXPECT_THROW(autorig::check_mesh(mesh), Error);
  mesh.face_start.pop_back();
  mesh.face_vertices.resize(3);
  mesh.positions[1].y() = std::numeric_limits<float>::quiet_NaN();
  try {
    autorig::check_mesh(mesh);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.pointer(), "vertex 1");
    EXPECT_EQ(e.file(), "hand-made");
  }
}
