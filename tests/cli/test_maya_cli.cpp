// `autorig skin ... -o OUT.xml` and `autorig rig ... -o OUT.xml`: Maya's deformerWeights file, with
// the same weights as the .json output, every vertex of the mesh in its order, the names given by
// --maya-shape / --maya-deformer, and no file at all when the output cannot be written or an option
// is wrong.
#include <algorithm>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../skinning/xml_tree.h"
#include "cli_runner.h"

namespace autorig::testing {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;
using xml_test::Element;

// Two boxes of 8 shared corners, around Brachur's lower spine and left shin, their corners listed
// in a scrambled order so that "the mesh's order" is not a sorted one.
std::string boxes_obj() {
  struct Box {
    float lo[3], hi[3];
  };
  const Box boxes[2] = {{{-3, 113, -7}, {3, 122, 1}}, {{10, 15, -3}, {16, 55, 3}}};
  const int order[8] = {5, 2, 7, 0, 3, 6, 1, 4};  // file slot -> corner bits
  std::string out = "o boxes\n";
  for (const Box& b : boxes)
    for (int bits : order)
      out += "v " + std::to_string(bits & 1 ? b.hi[0] : b.lo[0]) + " " +
             std::to_string(bits & 2 ? b.hi[1] : b.lo[1]) + " " +
             std::to_string(bits & 4 ? b.hi[2] : b.lo[2]) + "\n";
  int slot_of[8];
  for (int s = 0; s < 8; ++s) slot_of[order[s]] = s;
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (int box = 0; box < 2; ++box)
    for (const auto& q : quads) {
      out += "f";
      for (int c : q) out += " " + std::to_string(box * 8 + slot_of[c] + 1);
      out += "\n";
    }
  return out;
}

std::vector<std::vector<double>> obj_vertices(const std::string& obj) {
  std::vector<std::vector<double>> out;
  std::istringstream lines(obj);
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("v ", 0) == 0) {
      std::istringstream in(line.substr(2));
      double x, y, z;
      in >> x >> y >> z;
      out.push_back({x, y, z});
    }
  return out;
}

std::string brachur_template() {
  return source_path("configs/brachur.json").string();
}
std::string brachur_guides() {
  return source_path("configs/brachur.guides.json").string();
}

std::vector<std::string> files_in(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& entry : fs::recursive_directory_iterator(dir))
    if (entry.is_regular_file() && entry.path().filename() != "cli.stdout" &&
        entry.path().filename() != "cli.stderr")
      out.push_back(entry.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST(MayaXmlOutput, SkinWritesTheJsonWeightsAsDeformerWeights) {
  fs::path dir = fresh_test_dir();
  const std::string obj = boxes_obj();
  write_file(dir / "boxes.obj", obj);
  for (const char* output : {"boxes.xml", "boxes.json"}) {
    CliRun run = run_cli({"skin", "--rig", brachur_template(), "--guides", brachur_guides(),
                          "--mesh", (dir / "boxes.obj").string(), "-o", (dir / output).string()},
                         dir / "run");
    ASSERT_EQ(run.exit_code, 0) << run.err;
    EXPECT_NE(run.out.find((dir / output).string()), std::string::npos) << run.out;
  }
  const Element root = xml_test::parse(read_file(dir / "boxes.xml"));
  const json weights = json::parse(read_file(dir / "boxes.json"));
  ASSERT_EQ(root.name, "deformerWeight");

  // Every OBJ vertex, in the file's order.
  const auto vertices = obj_vertices(obj);
  const Element& shape = root.children.at(1);
  EXPECT_EQ(shape.at("name"), "boxesShape");
  EXPECT_EQ(shape.at("size"), std::to_string(vertices.size()));
  ASSERT_EQ(shape.children.size(), vertices.size());
  for (std::size_t v = 0; v < vertices.size(); ++v) {
    EXPECT_EQ(shape.children[v].at("index"), std::to_string(v));
    std::istringstream in(shape.children[v].at("value"));
    for (int c = 0; c < 3; ++c) {
      double value = 0;
      in >> value;
      EXPECT_NEAR(value, vertices[v][c], 1e-4) << "vertex " << v;
    }
  }

  // One <weights> per joint of the skeleton, in the JSON's order, with the JSON's weights.
  const json& joints = weights["joints"];
  ASSERT_EQ(root.children.size(), 2 + joints.size());
  std::size_t covered = 0;
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const Element& w = root.children[2 + j];
    EXPECT_EQ(w.at("source"),
              joints[j]["joint"].get<std::string>());  // Brachur's IDs are Maya-legal
    EXPECT_EQ(w.at("layer"), std::to_string(j));
    EXPECT_EQ(w.at("deformer"), "skinCluster1");
    ASSERT_EQ(w.children.size(), joints[j]["vertices"].size()) << joints[j]["joint"];
    for (std::size_t k = 0; k < w.children.size(); ++k) {
      EXPECT_EQ(std::stoul(w.children[k].at("index")), joints[j]["vertices"][k].get<std::size_t>());
      EXPECT_NEAR(std::stod(w.children[k].at("value")), joints[j]["weights"][k].get<double>(),
                  5e-7);
    }
    covered += w.children.size();
  }
  EXPECT_EQ(covered, vertices.size()) << "each vertex on exactly one joint";
}

TEST(MayaXmlOutput, RigTakesTheShapeAndDeformerNames) {
  fs::path dir = fresh_test_dir();
  write_file(dir / "boxes.obj", boxes_obj());
  CliRun run = run_cli({"rig", brachur_template(), "--guides", brachur_guides(), "--mesh",
                        (dir / "boxes.obj").string(), "-o", (dir / "boxes.xml").string(),
                        "--maya-shape", "bodyShape", "--maya-deformer", "char:skinCluster3"},
                       dir / "run");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const Element root = xml_test::parse(read_file(dir / "boxes.xml"));
  EXPECT_EQ(root.children.at(1).at("name"), "bodyShape");
  for (std::size_t i = 2; i < root.children.size(); ++i) {
    EXPECT_EQ(root.children[i].at("shape"), "bodyShape");
    EXPECT_EQ(root.children[i].at("deformer"), "char:skinCluster3");
  }
}

TEST(MayaXmlOutput, ReskinningAGlbWritesItToo) {
  fs::path dir = fresh_test_dir();
  write_file(dir / "boxes.obj", boxes_obj());
  ASSERT_EQ(run_cli({"rig", brachur_template(), "--guides", brachur_guides(), "--mesh",
                     (dir / "boxes.obj").string(), "-o", (dir / "boxes.glb").string()},
                    dir / "run")
                .exit_code,
            0);
  CliRun run =
      run_cli({"skin", (dir / "boxes.glb").string(), "-o", (dir / "re.xml").string()}, dir / "run");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const Element root = xml_test::parse(read_file(dir / "re.xml"));
  EXPECT_EQ(root.children.at(1).at("size"), "16");
  EXPECT_EQ(root.children.at(1).at("name"), "boxesShape");
}

TEST(MayaXmlOutput, AnUnwritableOutputLeavesNoFile) {
  fs::path dir = fresh_test_dir();
  write_file(dir / "boxes.obj", boxes_obj());
  write_file(dir / "a_file", "not a folder");
  CliRun run = run_cli({"skin", "--rig", brachur_template(), "--guides", brachur_guides(), "--mesh",
                        (dir / "boxes.obj").string(), "-o", (dir / "a_file" / "out.xml").string(),
                        "--report", (dir / "report.json").string()},
                       dir / "run");
  EXPECT_EQ(run.exit_code, 3) << run.err;
  EXPECT_FALSE(fs::exists(dir / "report.json"));
  EXPECT_EQ(files_in(dir), (std::vector<std::string>{"a_file", "boxes.obj"}));
}

TEST(MayaXmlOutput, ABadMayaNameIsAUsageErrorAndWritesNothing) {
  fs::path dir = fresh_test_dir();
  write_file(dir / "boxes.obj", boxes_obj());
  for (const char* option : {"--maya-shape", "--maya-deformer"}) {
    CliRun run =
        run_cli({"skin", "--rig", brachur_template(), "--guides", brachur_guides(), "--mesh",
                 (dir / "boxes.obj").string(), "-o", (dir / "out.xml").string(), option, "2 bad"},
                dir / "run");
    EXPECT_EQ(run.exit_code, 1) << option << ": " << run.err;
    EXPECT_NE(run.err.find("Maya node name"), std::string::npos) << run.err;
    EXPECT_FALSE(fs::exists(dir / "out.xml"));
  }
  CliRun wrong_extension = run_cli({"skin", "--rig", brachur_template(), "--mesh",
                                    (dir / "boxes.obj").string(), "-o", (dir / "out.mb").string()},
                                   dir / "run");
  EXPECT_EQ(wrong_extension.exit_code, 1);
  EXPECT_NE(wrong_extension.err.find(".xml"), std::string::npos) << wrong_extension.err;
}

}  // namespace autorig::testing
