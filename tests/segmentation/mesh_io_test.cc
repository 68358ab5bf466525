#include "segmentation/mesh_io.h"

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

#include "segmentation/mesh_check.h"
#include "segmentation/phantom_mesh.h"

namespace coilsim::segmentation {
namespace {

namespace fs = std::filesystem;

class MeshIo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("coilsim_mesh_io_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  void WriteText(const std::string& path, const std::string& text) const {
    std::ofstream(path, std::ios::binary) << text;
  }

  fs::path dir_;
};

// A sphere of 6 mm off the origin: 320 triangles, 162 vertices.
TriMesh TestSphere() { return MakeSphereSac(6e-3, Eigen::Vector3d(1e-3, -2e-3, 3e-3), 2); }

// Same triangles in the same order with the same corners: vertex numbering may
// change on reading (points are merged and renumbered by first use), so the
// comparison goes through the triangles.
void ExpectSameMesh(const TriMesh& expected, const TriMesh& actual, double tolerance_m) {
  ASSERT_EQ(actual.triangles.rows(), expected.triangles.rows());
  ASSERT_EQ(actual.vertices_m.rows(), expected.vertices_m.rows());
  double worst = 0.0;
  for (Eigen::Index f = 0; f < expected.triangles.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const double d = (actual.vertices_m.row(actual.triangles(f, k)) - expected.vertices_m.row(expected.triangles(f, k))).norm();
      worst = std::max(worst, d);
    }
  }
  EXPECT_LE(worst, tolerance_m);
}

struct FormatCase {
  const char* extension;
  double unit_m;
};

TEST_F(MeshIo, RoundTripAllFormatsInMmAndM) {
  const TriMesh sphere = TestSphere();
  // Largest coordinate |x| <= 6 mm; STL stores float32 (relative 2^-24 ~ 6e-8),
  // so 1e-6 of it bounds every format's rounding with a wide margin.
  const double tolerance_m = 1e-6 * sphere.vertices_m.cwiseAbs().maxCoeff();
  for (const FormatCase& c : {FormatCase{"stl", 1e-3}, FormatCase{"stl", 1.0}, FormatCase{"obj", 1e-3},
                              FormatCase{"obj", 1.0}, FormatCase{"ply", 1e-3}, FormatCase{"ply", 1.0},
                              FormatCase{"vtp", 1e-3}, FormatCase{"vtp", 1.0}}) {
    SCOPED_TRACE(std::string(c.extension) + " unit " + std::to_string(c.unit_m));
    const std::string path = Path(std::string("sphere_") + (c.unit_m == 1.0 ? "m." : "mm.") + c.extension);
    std::string error;
    ASSERT_TRUE(WriteMesh(path, sphere, c.unit_m, &error)) << error;
    TriMesh back;
    ASSERT_TRUE(ReadMesh(path, c.unit_m, &back, &error)) << error;
    ExpectSameMesh(sphere, back, tolerance_m);
    EXPECT_TRUE(CheckMesh(back).IsClosedOutwardWall());
  }
}

TEST_F(MeshIo, UnitScalesPositions) {
  const TriMesh sphere = TestSphere();
  std::string error;
  ASSERT_TRUE(WriteMesh(Path("a.vtp"), sphere, 1e-3, &error)) << error;  // file in mm
  TriMesh as_m;
  ASSERT_TRUE(ReadMesh(Path("a.vtp"), 1.0, &as_m, &error)) << error;  // misread as m
  EXPECT_NEAR(as_m.vertices_m.cwiseAbs().maxCoeff(), 1e3 * sphere.vertices_m.cwiseAbs().maxCoeff(), 1e-9);
}

TEST_F(MeshIo, ExtensionIsCaseInsensitive) {
  std::string error;
  ASSERT_TRUE(WriteMesh(Path("upper.STL"), TestSphere(), 1e-3, &error)) << error;
  TriMesh back;
  EXPECT_TRUE(ReadMesh(Path("upper.STL"), 1e-3, &back, &error)) << error;
  EXPECT_EQ(back.triangles.rows(), 320);
}

TEST_F(MeshIo, QuadsAreTriangulatedAndAsciiStlIsMerged) {
  // A unit cube as six quads (OBJ, 1-based, outward).
  WriteText(Path("cube.obj"),
            "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
            "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n");
  TriMesh cube;
  std::string error;
  ASSERT_TRUE(ReadMesh(Path("cube.obj"), 1e-3, &cube, &error)) << error;
  EXPECT_EQ(cube.triangles.rows(), 12);
  EXPECT_EQ(cube.vertices_m.rows(), 8);
  MeshReport r = CheckMesh(cube);
  EXPECT_TRUE(r.IsClosedOutwardWall());
  EXPECT_NEAR(r.signed_volume_m3, 1e-9, 1e-21);

  // The same cube written as ASCII STL with per-facet vertices: merged back to 8.
  std::string stl = "solid cube\n";
  for (Eigen::Index f = 0; f < cube.triangles.rows(); ++f) {
    stl += "facet normal 0 0 0\nouter loop\n";
    for (int k = 0; k < 3; ++k) {
      const Eigen::RowVector3d p = 1e3 * cube.vertices_m.row(cube.triangles(f, k));
      stl += "vertex " + std::to_string(p.x()) + " " + std::to_string(p.y()) + " " + std::to_string(p.z()) + "\n";
    }
    stl += "endloop\nendfacet\n";
  }
  stl += "endsolid cube\n";
  WriteText(Path("cube.stl"), stl);
  TriMesh from_stl;
  ASSERT_TRUE(ReadMesh(Path("cube.stl"), 1e-3, &from_stl, &error)) << error;
  EXPECT_EQ(from_stl.vertices_m.rows(), 8);
  EXPECT_TRUE(CheckMesh(from_stl).IsClosedOutwardWall());
}

void ExpectReadFails(const std::string& path, const std::string& why) {
  TriMesh mesh = TestSphere();
  std::string error;
  EXPECT_FALSE(ReadMesh(path, 1e-3, &mesh, &error)) << why << ": " << path;
  EXPECT_NE(error.find(path), std::string::npos) << why << ": the error does not name the file: " << error;
  EXPECT_EQ(mesh.vertices_m.rows(), 0) << why;
  EXPECT_EQ(mesh.triangles.rows(), 0) << why;
}

TEST_F(MeshIo, MissingFile) {
  for (const char* name : {"missing.stl", "missing.obj", "missing.ply", "missing.vtp"}) {
    ExpectReadFails(Path(name), "missing");
  }
}

TEST_F(MeshIo, UnknownExtension) {
  WriteText(Path("sphere.txt"), "v 0 0 0\n");
  ExpectReadFails(Path("sphere.txt"), "unknown extension");
  WriteText(Path("noextension"), "v 0 0 0\n");
  ExpectReadFails(Path("noextension"), "no extension");
  std::string error;
  EXPECT_FALSE(WriteMesh(Path("out.xyz"), TestSphere(), 1e-3, &error));
  EXPECT_NE(error.find("out.xyz"), std::string::npos) << error;
}

TEST_F(MeshIo, EmptyFile) {
  for (const char* name : {"empty.stl", "empty.obj", "empty.ply", "empty.vtp"}) {
    WriteText(Path(name), "");
    ExpectReadFails(Path(name), "empty");
  }
}

TEST_F(MeshIo, GarbageContent) {
  const std::string text = "this is not a mesh\n\x01\x02\x03 garbage \xff\xfe\n";
  for (const char* name : {"garbage.stl", "garbage.obj", "garbage.ply", "garbage.vtp"}) {
    WriteText(Path(name), text);
    ExpectReadFails(Path(name), "garbage");
  }
}

TEST_F(MeshIo, WrongFormatBehindTheExtension) {
  // A valid PLY named .stl / .vtp, a valid VTP named .ply.
  std::string error;
  ASSERT_TRUE(WriteMesh(Path("real.ply"), TestSphere(), 1e-3, &error)) << error;
  ASSERT_TRUE(WriteMesh(Path("real.vtp"), TestSphere(), 1e-3, &error)) << error;
  fs::copy_file(Path("real.ply"), Path("ply_as.vtp"));
  fs::copy_file(Path("real.vtp"), Path("vtp_as.ply"));
  ExpectReadFails(Path("ply_as.vtp"), "ply as vtp");
  ExpectReadFails(Path("vtp_as.ply"), "vtp as ply");
}

TEST_F(MeshIo, TruncatedBinaryStl) {
  // VTK 9.1 alone would return the complete facets without an error.
  std::string error;
  ASSERT_TRUE(WriteMesh(Path("full.stl"), TestSphere(), 1e-3, &error)) << error;
  const auto size = fs::file_size(Path("full.stl"));
  for (const auto cut : {size - 1, size / 2, decltype(size){83}}) {
    fs::copy_file(Path("full.stl"), Path("cut.stl"), fs::copy_options::overwrite_existing);
    fs::resize_file(Path("cut.stl"), cut);
    ExpectReadFails(Path("cut.stl"), "truncated to " + std::to_string(cut));
  }
}

TEST_F(MeshIo, OnlyPointsIsNoMesh) {
  WriteText(Path("points.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\n");
  ExpectReadFails(Path("points.obj"), "no faces");
}

TEST_F(MeshIo, BadUnit) {
  std::string error;
  ASSERT_TRUE(WriteMesh(Path("s.vtp"), TestSphere(), 1e-3, &error)) << error;
  TriMesh mesh;
  for (double unit : {0.0, -1e-3, std::nan("")}) {
    EXPECT_FALSE(ReadMesh(Path("s.vtp"), unit, &mesh, &error));
    EXPECT_FALSE(WriteMesh(Path("t.vtp"), TestSphere(), unit, &error));
  }
}

TEST_F(MeshIo, UnwritablePath) {
  std::string error;
  const std::string path = Path("no/such/dir/out.stl");
  EXPECT_FALSE(WriteMesh(path, TestSphere(), 1e-3, &error));
  EXPECT_NE(error.find(path), std::string::npos) << error;
}

TEST_F(MeshIo, InvalidIndicesAreNotWritten) {
  TriMesh mesh = TestSphere();
  mesh.triangles(0, 0) = 100000;
  std::string error;
  EXPECT_FALSE(WriteMesh(Path("bad.ply"), mesh, 1e-3, &error));
  EXPECT_FALSE(error.empty());
}

}  // namespace
}  // namespace coilsim::segmentation
