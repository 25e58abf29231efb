// FBX files the tests write themselves, as ASCII FBX 7.4 text: a leg of two bones (hip at the
// origin, knee 2 up) skinning a body of two triangles (vertices 0-2 on the hip, 3-5 on the knee),
// and an unskinned cap of one triangle hung under the knee, 1 above it. Options drop the skin
// (a mesh without bones), every mesh (bones alone) or the cap, or break a skin cluster.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

namespace fbx_test {

struct LegOptions {
  bool meshes = true;      // the body (and the cap)
  bool skin = true;        // the body's skin deformer and its two clusters
  bool cap = true;         // the unskinned cap under the knee
  bool bad_index = false;  // the hip cluster names control point 8 of the body's 6
};

inline std::string leg_fbx(const LegOptions& o = {}) {
  std::string objects, connections;
  if (o.meshes) {
    objects += R"(	Geometry: 100, "Geometry::body", "Mesh" {
		Vertices: *18 {
			a: 0,0,0, 1,0,0, 0,1,0, 0,2,0, 1,2,0, 0,3,0
		}
		PolygonVertexIndex: *6 {
			a: 0,1,-3, 3,4,-6
		}
		GeometryVersion: 124
	}
	Model: 200, "Model::body", "Mesh" {
		Version: 232
	}
)";
    connections += "\tC: \"OO\",200,0\n\tC: \"OO\",100,200\n";
  }
  objects += R"(	Model: 300, "Model::hip", "LimbNode" {
		Version: 232
	}
	Model: 310, "Model::knee", "LimbNode" {
		Version: 232
		Properties70:  {
			P: "Lcl Translation", "Lcl Translation", "", "A",0,2,0
		}
	}
)";
  connections += "\tC: \"OO\",300,0\n\tC: \"OO\",310,300\n";
  if (o.meshes && o.cap) {
    objects += R"(	Geometry: 600, "Geometry::cap", "Mesh" {
		Vertices: *9 {
			a: 0,0,0, 0.5,0,0, 0,0.5,0
		}
		PolygonVertexIndex: *3 {
			a: 0,1,-3
		}
		GeometryVersion: 124
	}
	Model: 610, "Model::cap", "Mesh" {
		Version: 232
		Properties70:  {
			P: "Lcl Translation", "Lcl Translation", "", "A",0,1,0
		}
	}
)";
    connections += "\tC: \"OO\",610,310\n\tC: \"OO\",600,610\n";
  }
  if (o.meshes && o.skin) {
    objects += R"(	Deformer: 400, "Deformer::skin", "Skin" {
		Version: 101
	}
	Deformer: 500, "SubDeformer::hip", "Cluster" {
		Version: 100
		Indexes: *3 {
			a: 0,)" +
               std::string(o.bad_index ? "8" : "1") + R"(,2
		}
		Weights: *3 {
			a: 1,1,1
		}
		Transform: *16 {
			a: 1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1
		}
		TransformLink: *16 {
			a: 1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1
		}
	}
	Deformer: 510, "SubDeformer::knee", "Cluster" {
		Version: 100
		Indexes: *3 {
			a: 3,4,5
		}
		Weights: *3 {
			a: 1,1,1
		}
		Transform: *16 {
			a: 1,0,0,0,0,1,0,0,0,0,1,0,0,-2,0,1
		}
		TransformLink: *16 {
			a: 1,0,0,0,0,1,0,0,0,0,1,0,0,2,0,1
		}
	}
)";
    connections +=
        "\tC: \"OO\",400,100\n\tC: \"OO\",500,400\n\tC: \"OO\",510,400\n"
        "\tC: \"OO\",300,500\n\tC: \"OO\",310,510\n";
  }
  return "; FBX 7.4.0 project file\n"
         "FBXHeaderExtension:  {\n\tFBXHeaderVersion: 1003\n\tFBXVersion: 7400\n}\n"
         "GlobalSettings:  {\n\tVersion: 1000\n\tProperties70:  {\n"
         "\t\tP: \"UnitScaleFactor\", \"double\", \"Number\", \"\",1\n\t}\n}\n"
         "Objects:  {\n" +
         objects + "}\nConnections:  {\n" + connections + "}\n";
}

inline void write_file(const std::filesystem::path& path, const std::string& bytes) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  out << bytes;
}

// A fresh folder for a test's files under the build folder.
inline std::filesystem::path fbx_test_dir(const std::string& name) {
  std::filesystem::path dir =
      std::filesystem::path(AUTORIG_BINARY_DIR) / "test_output" / "fbx" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace fbx_test
