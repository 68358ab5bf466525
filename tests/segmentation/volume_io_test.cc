#include "segmentation/volume_io.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <unistd.h>

namespace coilsim::segmentation {
namespace {

namespace fs = std::filesystem;
using Eigen::Matrix3d;
using Eigen::Vector3d;

class VolumeIo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("coilsim_volume_io_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  static void WriteBytes(const std::string& path, const std::string& header, const std::vector<float>& data) {
    std::ofstream out(path, std::ios::binary);
    out << header;
    out.write(reinterpret_cast<const char*>(data.data()), static_cast<std::streamsize>(data.size() * sizeof(float)));
  }
  fs::path dir_;
};

// 12 x 3 x 2 samples 0, 1, 2, ... (the fastest axis above 9 samples: VTK's
// NRRD reader would take a shorter one as vector components).
std::vector<float> Ramp() {
  std::vector<float> v(12 * 3 * 2);
  for (size_t i = 0; i < v.size(); ++i) v[i] = static_cast<float>(i);
  return v;
}

void ExpectGeometry(const Volume& v, const Vector3d& origin_mm, const Vector3d& spacing_mm, const Matrix3d& direction) {
  EXPECT_EQ(v.size, Eigen::Vector3i(12, 3, 2));
  EXPECT_LT((v.origin_m - 1e-3 * origin_mm).norm(), 1e-12) << v.origin_m.transpose();
  // 1e-10 m: vtkMetaImageWriter stores the spacing as float (relative 6e-8).
  EXPECT_LT((v.spacing_m - 1e-3 * spacing_mm).norm(), 1e-10) << v.spacing_m.transpose();
  EXPECT_LT((v.direction - direction).norm(), 1e-6) << v.direction;
  ASSERT_EQ(v.values.size(), 72u);
  for (size_t i = 0; i < v.values.size(); ++i) ASSERT_EQ(v.values[i], static_cast<float>(i));
}

// A rotation of 90 degrees about z: index axis i runs along +y, j along -x.
Matrix3d RotZ90() {
  Matrix3d d;
  d << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  return d;
}

TEST_F(VolumeIo, MetaImageRoundTripAndTransformMatrix) {
  Volume v;
  v.size = Eigen::Vector3i(12, 3, 2);
  v.origin_m = Vector3d(1e-3, -2e-3, 3e-3);
  v.spacing_m = Vector3d(0.3e-3, 0.4e-3, 0.5e-3);
  v.values = Ramp();
  std::string error;
  ASSERT_TRUE(WriteVolumeMha(Path("a.mha"), v, &error)) << error;
  Volume back;
  ASSERT_TRUE(ReadVolume(Path("a.mha"), {}, &back, &error)) << error;
  ExpectGeometry(back, Vector3d(1, -2, 3), Vector3d(0.3, 0.4, 0.5), Matrix3d::Identity());

  // A hand-written header with a TransformMatrix (column a = axis a, as ITK).
  const std::string header =
      "ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = False\n"
      "TransformMatrix = 0 1 0 -1 0 0 0 0 1\nOffset = 10 20 30\nElementSpacing = 0.5 2 3\n"
      "DimSize = 12 3 2\nElementType = MET_FLOAT\nElementDataFile = LOCAL\n";
  WriteBytes(Path("b.mha"), header, Ramp());
  ASSERT_TRUE(ReadVolume(Path("b.mha"), {}, &back, &error)) << error;
  ExpectGeometry(back, Vector3d(10, 20, 30), Vector3d(0.5, 2, 3), RotZ90());
  // Physical position of voxel (1, 1, 1): origin + 0.5 y - 2 x + 3 z (mm).
  EXPECT_LT((back.IndexToWorld(Vector3d(1, 1, 1)) - 1e-3 * Vector3d(8, 20.5, 33)).norm(), 1e-12);

  // The spacing override replaces all three axes.
  VolumeReadOptions options;
  options.spacing_override_m = 0.25e-3;
  ASSERT_TRUE(ReadVolume(Path("b.mha"), options, &back, &error)) << error;
  EXPECT_LT((back.spacing_m - Vector3d::Constant(0.25e-3)).norm(), 1e-15);
}

TEST_F(VolumeIo, NrrdSpaceDirectionsLpsAndRas) {
  const std::string start = "NRRD0004\ntype: float\ndimension: 3\nsizes: 12 3 2\nendian: little\nencoding: raw\n";
  WriteBytes(Path("lps.nrrd"),
             start + "space: left-posterior-superior\nspace directions: (0,0.5,0) (-2,0,0) (0,0,3)\n"
                     "space origin: (10,20,30)\n\n",
             Ramp());
  Volume v;
  std::string error;
  ASSERT_TRUE(ReadVolume(Path("lps.nrrd"), {}, &v, &error)) << error;
  ExpectGeometry(v, Vector3d(10, 20, 30), Vector3d(0.5, 2, 3), RotZ90());
  // The same grid stated in RAS: positions and directions get x, y negated.
  WriteBytes(Path("ras.nrrd"),
             start + "space: right-anterior-superior\nspace directions: (0,-0.5,0) (2,0,0) (0,0,3)\n"
                     "space origin: (-10,-20,30)\n\n",
             Ramp());
  ASSERT_TRUE(ReadVolume(Path("ras.nrrd"), {}, &v, &error)) << error;
  ExpectGeometry(v, Vector3d(10, 20, 30), Vector3d(0.5, 2, 3), RotZ90());
}

// A NIfTI-1 single file (.nii) with a qform: rotation of 90 degrees about z
// (quaternion b = c = 0, d = sin 45 deg) and offset (10, 20, 30) mm in RAS.
TEST_F(VolumeIo, NiftiQform) {
  std::vector<char> h(352, 0);
  const auto put_i32 = [&](int at, int32_t x) { std::memcpy(&h[at], &x, 4); };
  const auto put_i16 = [&](int at, int16_t x) { std::memcpy(&h[at], &x, 2); };
  const auto put_f32 = [&](int at, float x) { std::memcpy(&h[at], &x, 4); };
  put_i32(0, 348);
  const int16_t dims[8] = {3, 12, 3, 2, 1, 1, 1, 1};
  for (int i = 0; i < 8; ++i) put_i16(40 + 2 * i, dims[i]);
  put_i16(70, 16);  // float32
  put_i16(72, 32);
  const float pixdim[8] = {1.0f, 0.5f, 2.0f, 3.0f, 1, 1, 1, 1};
  for (int i = 0; i < 8; ++i) put_f32(76 + 4 * i, pixdim[i]);
  put_f32(108, 352.0f);  // vox_offset
  put_f32(112, 1.0f);    // scl_slope
  h[123] = 2;            // xyzt_units: mm
  put_i16(252, 1);       // qform_code
  put_f32(264, static_cast<float>(std::sin(M_PI / 4)));
  put_f32(268, 10.0f);
  put_f32(272, 20.0f);
  put_f32(276, 30.0f);
  std::memcpy(&h[344], "n+1\0", 4);
  WriteBytes(Path("q.nii"), std::string(h.begin(), h.end()), Ramp());
  Volume v;
  std::string error;
  ASSERT_TRUE(ReadVolume(Path("q.nii"), {}, &v, &error)) << error;
  // RAS (10, 20, 30) is LPS (-10, -20, 30); RAS axes (+y, -x, z) are LPS (-y, +x, z).
  Matrix3d lps;
  lps << 0, 1, 0, -1, 0, 0, 0, 0, 1;
  ExpectGeometry(v, Vector3d(-10, -20, 30), Vector3d(0.5, 2, 3), lps);
}

TEST_F(VolumeIo, VtiWithDirection) {
  std::string text =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
      "<ImageData WholeExtent=\"0 11 0 2 0 1\" Origin=\"10 20 30\" Spacing=\"0.5 2 3\" "
      "Direction=\"0 -1 0 1 0 0 0 0 1\">\n<Piece Extent=\"0 11 0 2 0 1\">\n<PointData Scalars=\"s\">\n"
      "<DataArray type=\"Float32\" Name=\"s\" format=\"ascii\">\n";
  for (int i = 0; i < 72; ++i) text += std::to_string(i) + " ";
  text += "\n</DataArray>\n</PointData>\n</Piece>\n</ImageData>\n</VTKFile>\n";
  std::ofstream(Path("d.vti")) << text;
  Volume v;
  std::string error;
  ASSERT_TRUE(ReadVolume(Path("d.vti"), {}, &v, &error)) << error;
  ExpectGeometry(v, Vector3d(10, 20, 30), Vector3d(0.5, 2, 3), RotZ90());
}

TEST_F(VolumeIo, BadFilesGiveAnErrorNamingTheFile) {
  const auto expect_error = [&](const std::string& path, const std::string& part) {
    Volume v;
    std::string error;
    EXPECT_FALSE(ReadVolume(path, {}, &v, &error)) << path;
    EXPECT_NE(error.find(path), std::string::npos) << error;
    EXPECT_NE(error.find(part), std::string::npos) << error;
    EXPECT_TRUE(v.values.empty());
  };
  expect_error(Path("missing.mha"), "no such file");
  std::ofstream(Path("x.png")) << "png";
  expect_error(Path("x.png"), "unknown volume format");
  std::ofstream(Path("empty.nii")).flush();
  expect_error(Path("empty.nii"), "empty");
  std::ofstream(Path("junk.mha")) << "this is not a MetaImage\n\x01\x02";
  expect_error(Path("junk.mha"), "");
  std::ofstream(Path("junk.nii")) << std::string(400, 'x');
  expect_error(Path("junk.nii"), "");
  std::ofstream(Path("junk.nrrd")) << "NRRD0004\ntype: quaternion\n\n";
  expect_error(Path("junk.nrrd"), "");
  std::ofstream(Path("junk.vti")) << "<VTKFile type=\"ImageData\"><ImageData";
  expect_error(Path("junk.vti"), "");
  fs::create_directories(Path("dicom"));
  expect_error(Path("dicom"), "");
  // A MetaImage whose data stops early.
  const std::string header =
      "ObjectType = Image\nNDims = 3\nBinaryData = True\nDimSize = 12 3 2\nElementType = MET_FLOAT\n"
      "ElementDataFile = LOCAL\n";
  std::vector<float> few(10, 1.0f);
  WriteBytes(Path("short.mha"), header, few);
  expect_error(Path("short.mha"), "truncated");
  // A TransformMatrix that is not a rotation.
  WriteBytes(Path("skew.mha"), "ObjectType = Image\nNDims = 3\nTransformMatrix = 1 1 0 0 1 0 0 0 1\n" + header.substr(29), Ramp());
  expect_error(Path("skew.mha"), "orthonormal");
  // NRRD with a 3-sample fastest axis: VTK reads it as vector components.
  WriteBytes(Path("vec.nrrd"), "NRRD0004\ntype: float\ndimension: 3\nsizes: 3 12 2\nendian: little\nencoding: raw\n\n",
             Ramp());
  expect_error(Path("vec.nrrd"), "components");
}

// A hand-written DICOM series (explicit VR little endian, CT image storage):
// 3 slices of 10 rows x 12 columns, uint16 value 100 r + c + 1000 s for file
// slice s, written in reverse order of position; rows along +y, columns along
// -x (ImageOrientationPatient 0\1\0\-1\0\0), PixelSpacing 0.5 (between
// rows) \ 0.7 (between columns), slices 2 mm apart from (10, 20, 30) mm.
std::string DicomElement(uint16_t group, uint16_t element, const char* vr, std::string value) {
  const bool long_form = std::string(vr) == "OW" || std::string(vr) == "OB";
  if (value.size() % 2) value += (std::string(vr) == "UI" ? '\0' : ' ');
  std::string out;
  const auto put16 = [&](uint16_t x) { out.append(reinterpret_cast<const char*>(&x), 2); };
  const auto put32 = [&](uint32_t x) { out.append(reinterpret_cast<const char*>(&x), 4); };
  put16(group);
  put16(element);
  out += vr;
  if (long_form) {
    put16(0);
    put32(static_cast<uint32_t>(value.size()));
  } else {
    put16(static_cast<uint16_t>(value.size()));
  }
  return out + value;
}

std::string U16(uint16_t x) { return std::string(reinterpret_cast<const char*>(&x), 2); }

void WriteDicomSlice(const std::string& path, int s) {
  const int rows = 10, cols = 12;
  std::string pixels;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) pixels += U16(static_cast<uint16_t>(100 * r + c + 1000 * s));
  const std::string uid = "1.2.3." + std::to_string(s);
  std::string meta = DicomElement(0x0002, 0x0002, "UI", "1.2.840.10008.5.1.4.1.1.2") +
                     DicomElement(0x0002, 0x0003, "UI", uid) + DicomElement(0x0002, 0x0010, "UI", "1.2.840.10008.1.2.1");
  const uint32_t meta_length = static_cast<uint32_t>(meta.size());
  meta = DicomElement(0x0002, 0x0000, "UL", std::string(reinterpret_cast<const char*>(&meta_length), 4)) + meta;
  const std::string data =
      DicomElement(0x0008, 0x0016, "UI", "1.2.840.10008.5.1.4.1.1.2") + DicomElement(0x0008, 0x0018, "UI", uid) +
      DicomElement(0x0008, 0x0060, "CS", "CT") + DicomElement(0x0018, 0x0050, "DS", "2") +
      DicomElement(0x0020, 0x000d, "UI", "1.2.3") + DicomElement(0x0020, 0x000e, "UI", "1.2.3.4") +
      DicomElement(0x0020, 0x0013, "IS", std::to_string(3 - s)) +
      DicomElement(0x0020, 0x0032, "DS", "10\\20\\" + std::to_string(30 + 2 * s)) +
      DicomElement(0x0020, 0x0037, "DS", "0\\1\\0\\-1\\0\\0") + DicomElement(0x0028, 0x0002, "US", U16(1)) +
      DicomElement(0x0028, 0x0004, "CS", "MONOCHROME2") + DicomElement(0x0028, 0x0010, "US", U16(rows)) +
      DicomElement(0x0028, 0x0011, "US", U16(cols)) + DicomElement(0x0028, 0x0030, "DS", "0.5\\0.7") +
      DicomElement(0x0028, 0x0100, "US", U16(16)) + DicomElement(0x0028, 0x0101, "US", U16(16)) +
      DicomElement(0x0028, 0x0102, "US", U16(15)) + DicomElement(0x0028, 0x0103, "US", U16(0)) +
      DicomElement(0x7fe0, 0x0010, "OW", pixels);
  std::ofstream(path, std::ios::binary) << std::string(128, '\0') << "DICM" << meta << data;
}

TEST_F(VolumeIo, DicomSeriesGeometry) {
  fs::create_directories(Path("series"));
  for (int s = 0; s < 3; ++s) WriteDicomSlice(Path("series/im" + std::to_string(s)), s);
  std::ofstream(Path("series/README.txt")) << "not an image";
  Volume v;
  std::string error;
  ASSERT_TRUE(ReadVolume(Path("series"), {}, &v, &error)) << error;
  EXPECT_EQ(v.size, Eigen::Vector3i(12, 10, 3));
  EXPECT_LT((v.spacing_m - 1e-3 * Vector3d(0.7, 0.5, 2.0)).norm(), 1e-9) << v.spacing_m.transpose();
  Matrix3d d;
  d << 0, -1, 0, 1, 0, 0, 0, 0, 1;  // columns: row direction +y, column direction -x, normal +z
  EXPECT_LT((v.direction - d).norm(), 1e-6) << v.direction;
  EXPECT_LT((v.origin_m - 1e-3 * Vector3d(10, 20, 30)).norm(), 1e-9);
  // Index (c, r, s) holds file slice s's pixel at row r, column c.
  for (int s = 0; s < 3; ++s)
    for (int r : {0, 9})
      for (int c : {0, 11}) EXPECT_EQ(v.At(c, r, s), 100 * r + c + 1000 * s) << c << " " << r << " " << s;
  // ... at p = IPP_s + 0.7 c (row direction) + 0.5 r (column direction).
  EXPECT_LT((v.IndexToWorld(Vector3d(11, 9, 2)) - 1e-3 * Vector3d(10 - 4.5, 20 + 7.7, 34)).norm(), 1e-9);
}

// The vmtk CT level set: TransformMatrix -1 0 0 0 -1 0 0 0 1, Offset -156.445 -24.6094 0.
TEST(VolumeIoData, VmtkAortaGeometry) {
  const std::string path = std::string(COILSIM_SHARED_DIR) + "/data/vmtk-aorta/aorta-final-levelset.mha";
  if (!fs::exists(path)) GTEST_SKIP() << "reference data absent: " << path;
  Volume v;
  std::string error;
  ASSERT_TRUE(ReadVolume(path, {}, &v, &error)) << error;
  EXPECT_EQ(v.size, Eigen::Vector3i(157, 393, 34));
  EXPECT_LT((v.origin_m - 1e-3 * Vector3d(-156.445, -24.6094, 0)).norm(), 1e-9);
  EXPECT_LT((v.spacing_m - 1e-3 * Vector3d(0.878906, 0.878906, 1.50009)).norm(), 1e-9);
  EXPECT_LT((v.direction - Vector3d(-1, -1, 1).asDiagonal().toDenseMatrix()).norm(), 1e-12);
}

}  // namespace
}  // namespace coilsim::segmentation
