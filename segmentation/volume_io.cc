#include "segmentation/volume_io.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>
#include <vector>

#include <Eigen/Geometry>
#include <vtkDICOMImageReader.h>
#include <vtkDataArray.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkMatrix3x3.h>
#include <vtkMatrix4x4.h>
#include <vtkMetaImageReader.h>
#include <vtkMetaImageWriter.h>
#include <vtkNIFTIImageHeader.h>
#include <vtkNIFTIImageReader.h>
#include <vtkNrrdReader.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLImageDataReader.h>

#include "segmentation/vtk_messages.h"

namespace coilsim::segmentation {
namespace {

namespace fs = std::filesystem;
using Eigen::Matrix3d;
using Eigen::Vector3d;

enum class Kind { kUnknown, kMeta, kNrrd, kNifti, kVti, kDicom };

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

Kind KindOf(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) return Kind::kDicom;
  const std::string name = Lower(fs::path(path).filename().string());
  if (EndsWith(name, ".mha") || EndsWith(name, ".mhd")) return Kind::kMeta;
  if (EndsWith(name, ".nrrd") || EndsWith(name, ".nhdr")) return Kind::kNrrd;
  if (EndsWith(name, ".nii") || EndsWith(name, ".nii.gz")) return Kind::kNifti;
  if (EndsWith(name, ".vti")) return Kind::kVti;
  return Kind::kUnknown;
}

// The text header of a MetaImage / NRRD file: the lines up to the MetaImage
// ElementDataFile line or the NRRD blank line, at most 64 KiB.
std::vector<std::string> HeaderLines(const std::string& path, Kind kind) {
  std::ifstream file(path, std::ios::binary);
  std::vector<std::string> lines;
  std::string line;
  std::size_t bytes = 0;
  while (bytes < 65536 && std::getline(file, line)) {
    bytes += line.size() + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (kind == Kind::kNrrd && line.empty()) break;
    lines.push_back(line);
    if (kind == Kind::kMeta && line.rfind("ElementDataFile", 0) == 0) break;
  }
  return lines;
}

std::string Trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return std::string();
  const size_t e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

// The value of `key` in "key = value" (MetaImage) or "key: value" (NRRD) lines; false if absent.
bool HeaderValue(const std::vector<std::string>& lines, const std::string& key, char separator, std::string* value) {
  for (const std::string& line : lines) {
    const size_t sep = line.find(separator);
    if (sep == std::string::npos) continue;
    if (Trim(line.substr(0, sep)) != key) continue;
    *value = Trim(line.substr(sep + 1));
    return true;
  }
  return false;
}

bool Orthonormal(const Matrix3d& d) {
  return d.allFinite() && (d.transpose() * d - Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-4;
}

// vtkMetaImageReader (VTK 9.1) reads Offset (as the origin) and ElementSpacing
// but ignores TransformMatrix: its output and its DataDirection stay the
// identity, so an oblique or flipped image (the vmtk aorta: -1 0 0 0 -1 0 0 0 1)
// would land far from its true place. This reads that one key (and its MetaIO
// synonyms Rotation / Orientation). As in ITK's MetaImageIO, the a-th triple is
// the direction of index axis a, i.e. the a-th column of the direction matrix.
bool MetaImageDirection(const std::string& path, Matrix3d* direction, std::string* why) {
  const std::vector<std::string> lines = HeaderLines(path, Kind::kMeta);
  std::string text;
  if (!HeaderValue(lines, "TransformMatrix", '=', &text) && !HeaderValue(lines, "Rotation", '=', &text) &&
      !HeaderValue(lines, "Orientation", '=', &text)) {
    *direction = Matrix3d::Identity();
    return true;
  }
  std::istringstream in(text);
  double v[9];
  for (double& x : v) {
    if (!(in >> x)) {
      *why = "TransformMatrix must hold 9 numbers for a 3D image, got '" + text + "'";
      return false;
    }
  }
  for (int a = 0; a < 3; ++a) direction->col(a) = Vector3d(v[3 * a], v[3 * a + 1], v[3 * a + 2]);
  if (!Orthonormal(*direction)) {
    *why = "TransformMatrix '" + text + "' is not orthonormal";
    return false;
  }
  return true;
}

// vtkNrrdReader (VTK 9.1) takes only the length of each "space directions"
// vector as the spacing ("we don't support orientation"); it also reads
// "space origin" as is, whatever the space. This reads the "space" and
// "space directions" keys and expresses the direction and origin in LPS.
bool NrrdGeometry(const std::string& path, Matrix3d* direction, bool* ras, std::string* why) {
  const std::vector<std::string> lines = HeaderLines(path, Kind::kNrrd);
  std::string space;
  *ras = false;
  if (HeaderValue(lines, "space", ':', &space)) {
    space = Lower(space);
    if (space == "right-anterior-superior" || space == "ras") {
      *ras = true;
    } else if (!(space == "left-posterior-superior" || space == "lps" || space == "scanner-xyz" ||
                 space == "3d-right-handed")) {
      *why = "NRRD space '" + space + "' is not supported (use LPS or RAS)";
      return false;
    }
  }
  *direction = Matrix3d::Identity();
  std::string text;
  if (!HeaderValue(lines, "space directions", ':', &text)) return true;
  std::vector<Vector3d> axes;
  size_t at = 0;
  while ((at = text.find('(', at)) != std::string::npos) {
    const size_t close = text.find(')', at);
    if (close == std::string::npos) break;
    std::string inner = text.substr(at + 1, close - at - 1);
    std::replace(inner.begin(), inner.end(), ',', ' ');
    std::istringstream in(inner);
    Vector3d axis;
    if (!(in >> axis[0] >> axis[1] >> axis[2])) {
      *why = "NRRD space directions '" + text + "' are not 3-vectors";
      return false;
    }
    axes.push_back(axis);
    at = close + 1;
  }
  if (axes.size() != 3) {
    *why = "NRRD space directions '" + text + "': need three 3-vectors (one per spatial axis)";
    return false;
  }
  for (int a = 0; a < 3; ++a) {
    if (!(axes[a].norm() > 0.0)) {
      *why = "NRRD space directions: axis " + std::to_string(a) + " has zero length";
      return false;
    }
    direction->col(a) = axes[a].normalized();
  }
  if (!Orthonormal(*direction)) {
    *why = "NRRD space directions '" + text + "' are not orthogonal";
    return false;
  }
  return true;
}

template <typename T>
void CopyToFloat(const T* in, std::size_t n, float* out) {
  for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<float>(in[i]);
}

bool CopySamples(vtkImageData* image, Volume* out, std::string* why) {
  int dims[3];
  image->GetDimensions(dims);
  if (dims[0] < 1 || dims[1] < 1 || dims[2] < 1 || image->GetPointData()->GetScalars() == nullptr) {
    *why = "the image is empty";
    return false;
  }
  if (image->GetNumberOfScalarComponents() != 1) {
    *why = "the image has " + std::to_string(image->GetNumberOfScalarComponents()) +
           " components per voxel (one scalar expected; VTK's NRRD reader takes a fastest axis of 9 or fewer "
           "samples as components)";
    return false;
  }
  out->size = Eigen::Vector3i(dims[0], dims[1], dims[2]);
  vtkDataArray* scalars = image->GetPointData()->GetScalars();
  const std::size_t n = out->VoxelCount();
  if (static_cast<std::size_t>(scalars->GetNumberOfTuples()) != n) {
    *why = "the image holds fewer samples than its dimensions say";
    return false;
  }
  out->values.resize(n);
  void* data = scalars->GetVoidPointer(0);
  switch (scalars->GetDataType()) {
    vtkTemplateMacro(CopyToFloat(static_cast<const VTK_TT*>(data), n, out->values.data()));
    default:
      *why = "unsupported scalar type " + std::string(scalars->GetDataTypeAsString());
      return false;
  }
  for (float v : out->values) {
    if (!std::isfinite(v)) {
      *why = "the image holds non-finite samples";
      return false;
    }
  }
  return true;
}

// Data size check for uncompressed MetaImage files with local data: VTK 9.1
// reads a short file without an error (the rest of the buffer stays garbage).
bool MetaImageSizeCheck(const std::string& path, std::size_t voxel_count, std::string* why) {
  const std::vector<std::string> lines = HeaderLines(path, Kind::kMeta);
  std::string compressed, data_file, type;
  if (HeaderValue(lines, "CompressedData", '=', &compressed) && Lower(compressed) == "true") return true;
  if (!HeaderValue(lines, "ElementDataFile", '=', &data_file) || data_file != "LOCAL") return true;
  HeaderValue(lines, "ElementType", '=', &type);
  const std::size_t bytes = type == "MET_UCHAR" || type == "MET_CHAR"     ? 1
                            : type == "MET_SHORT" || type == "MET_USHORT" ? 2
                            : type == "MET_DOUBLE"                        ? 8
                                                                          : 4;
  std::size_t header = 0;
  for (const std::string& line : lines) header += line.size() + 1;
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (!ec && size < header + bytes * voxel_count) {
    *why = "the data is truncated (" + std::to_string(size - std::min<std::uintmax_t>(size, header)) +
           " bytes after the header, " + std::to_string(bytes * voxel_count) + " needed)";
    return false;
  }
  return true;
}


// A DICOM series, slice by slice. vtkDICOMImageReader 9.1 on a folder
// reports a wrong geometry (checked on a hand-written series, see
// volume_io_test.cc): origin 0, the two PixelSpacing values swapped (the
// first is the spacing between rows, i.e. along j), rows stored bottom-up
// (FileLowerLeft off) and slices not ordered along the slice normal. So each
// file is read on its own with it (pixels, ImagePositionPatient,
// ImageOrientationPatient, PixelSpacing), the rows are put back in file
// order, and the slices are sorted along the normal row x column.
bool ReadDicomSeries(const std::string& dir, Volume* out, std::string* why) {
  struct Slice {
    double position;  // mm, IPP . normal
    Vector3d ipp;
    std::vector<float> pixels;  // file order: column fastest, first row first
  };
  std::vector<Slice> slices;
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (entry.is_regular_file(ec)) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  int cols = 0, rows = 0;
  Vector3d row_dir = Vector3d::Zero(), col_dir = Vector3d::Zero(), normal = Vector3d::Zero();
  double spacing_col = 0.0, spacing_row = 0.0;
  for (const fs::path& file : files) {
    vtkNew<vtkDICOMImageReader> reader;
    if (!reader->CanReadFile(file.string().c_str())) continue;
    reader->SetFileName(file.string().c_str());
    VtkMessages messages;
    messages.Watch(reader);
    reader->Update();
    if (messages.has_error()) {
      *why = file.filename().string() + ": " + messages.first_error();
      return false;
    }
    vtkImageData* image = reader->GetOutput();
    int dims[3];
    image->GetDimensions(dims);
    if (dims[2] != 1 || image->GetNumberOfScalarComponents() != 1 || image->GetNumberOfPoints() == 0) {
      *why = file.filename().string() + ": not a single-frame grey-level image";
      return false;
    }
    const float* iop = reader->GetImageOrientationPatient();
    const float* ipp = reader->GetImagePositionPatient();
    const Vector3d r(iop[0], iop[1], iop[2]), c(iop[3], iop[4], iop[5]);
    double sp[3];
    image->GetSpacing(sp);
    if (slices.empty()) {
      cols = dims[0];
      rows = dims[1];
      row_dir = r.normalized();
      col_dir = c.normalized();
      normal = row_dir.cross(col_dir);
      spacing_col = sp[1];  // VTK's x spacing is PixelSpacing[0], the row spacing: swap
      spacing_row = sp[0];
      if (!(r.norm() > 0.5 && c.norm() > 0.5) || !(normal.norm() > 0.5)) {
        *why = file.filename().string() + ": no usable ImageOrientationPatient";
        return false;
      }
      normal.normalize();
    } else if (dims[0] != cols || dims[1] != rows || (r.normalized() - row_dir).norm() > 1e-4 ||
               (c.normalized() - col_dir).norm() > 1e-4) {
      *why = file.filename().string() + ": its size or orientation differs from the other slices";
      return false;
    }
    Slice slice;
    slice.ipp = Vector3d(ipp[0], ipp[1], ipp[2]);
    slice.position = slice.ipp.dot(normal);
    slice.pixels.resize(static_cast<size_t>(cols) * rows);
    for (int j = 0; j < rows; ++j) {
      for (int i = 0; i < cols; ++i) {  // VTK row j holds file row rows - 1 - j
        slice.pixels[static_cast<size_t>(rows - 1 - j) * cols + i] =
            static_cast<float>(image->GetScalarComponentAsDouble(i, j, 0, 0));
      }
    }
    slices.push_back(std::move(slice));
  }
  if (slices.empty()) {
    *why = "no DICOM image in the folder";
    return false;
  }
  std::sort(slices.begin(), slices.end(), [](const Slice& a, const Slice& b) { return a.position < b.position; });
  double step = 1.0;
  if (slices.size() > 1) {
    step = (slices.back().position - slices.front().position) / static_cast<double>(slices.size() - 1);
    for (size_t k = 1; k < slices.size(); ++k) {
      const double gap = slices[k].position - slices[k - 1].position;
      if (!(step > 0.0) || std::abs(gap - step) > 1e-3 * step + 1e-4) {
        *why = "the slices are not evenly spaced along their normal (gap " + std::to_string(gap) + " mm, mean " +
               std::to_string(step) + " mm; duplicated or missing slices?)";
        return false;
      }
    }
  }
  out->size = Eigen::Vector3i(cols, rows, static_cast<int>(slices.size()));
  out->values.resize(out->VoxelCount());
  for (size_t k = 0; k < slices.size(); ++k) {
    std::copy(slices[k].pixels.begin(), slices[k].pixels.end(),
              out->values.begin() + static_cast<std::ptrdiff_t>(k * slices[k].pixels.size()));
  }
  out->origin_m = 1e-3 * slices.front().ipp;
  out->spacing_m = 1e-3 * Vector3d(spacing_col, spacing_row, step);
  out->direction.col(0) = row_dir;
  out->direction.col(1) = col_dir;
  out->direction.col(2) = normal;
  return true;
}

}  // namespace

bool ReadVolume(const std::string& path, const VolumeReadOptions& options, Volume* out, std::string* error) {
  *out = Volume();
  const auto fail = [&](const std::string& why) {
    *out = Volume();
    if (error) *error = "cannot read volume '" + path + "': " + why;
    return false;
  };
  std::error_code ec;
  if (!fs::exists(path, ec)) return fail("no such file or directory");
  if (!(options.spacing_override_m >= 0.0) || !std::isfinite(options.spacing_override_m)) {
    return fail("the spacing override must be a finite number >= 0");
  }
  const Kind kind = KindOf(path);
  if (kind == Kind::kUnknown) {
    return fail("unknown volume format (expected .mha, .mhd, .nrrd, .nhdr, .nii, .nii.gz, .vti or a DICOM folder)");
  }
  if (kind != Kind::kDicom && fs::file_size(path, ec) == 0) return fail("the file is empty");
  std::string why;
  if (kind == Kind::kDicom) {
    if (!ReadDicomSeries(path, out, &why)) return fail(why);
    if (!Orthonormal(out->direction)) return fail("ImageOrientationPatient is not orthonormal");
    if (options.spacing_override_m > 0.0) out->spacing_m.setConstant(options.spacing_override_m);
    if (!(out->spacing_m.minCoeff() > 0.0)) return fail("the pixel spacing must be positive");
    return true;
  }

  vtkSmartPointer<vtkImageReader2> reader2;
  vtkSmartPointer<vtkXMLImageDataReader> xml;
  vtkAlgorithm* algorithm = nullptr;
  switch (kind) {
    case Kind::kMeta: reader2 = vtkSmartPointer<vtkMetaImageReader>::New(); break;
    case Kind::kNrrd: reader2 = vtkSmartPointer<vtkNrrdReader>::New(); break;
    case Kind::kNifti: reader2 = vtkSmartPointer<vtkNIFTIImageReader>::New(); break;
    case Kind::kDicom: {
      auto dicom = vtkSmartPointer<vtkDICOMImageReader>::New();
      dicom->SetDirectoryName(path.c_str());
      reader2 = dicom;
      break;
    }
    case Kind::kVti: xml = vtkSmartPointer<vtkXMLImageDataReader>::New(); break;
    case Kind::kUnknown: break;
  }
  if (reader2) {
    if (kind != Kind::kDicom) {
      if (!reader2->CanReadFile(path.c_str())) return fail("the file is not in the format its name says");
      reader2->SetFileName(path.c_str());
    }
    algorithm = reader2;
  } else {
    if (!xml->CanReadFile(path.c_str())) return fail("not a VTK XML image data file");
    xml->SetFileName(path.c_str());
    algorithm = xml;
  }
  VtkMessages messages;
  messages.Watch(algorithm);
  algorithm->Update();
  if (messages.has_error()) return fail(messages.first_error());
  vtkImageData* image = vtkImageData::SafeDownCast(algorithm->GetOutputDataObject(0));
  if (image == nullptr) return fail("the reader gave no image");
  if (!CopySamples(image, out, &why)) return fail(why);

  // Geometry in mm as the reader reports it, then per format what it misses.
  double origin[3], spacing[3];
  image->GetOrigin(origin);
  image->GetSpacing(spacing);
  Vector3d origin_mm(origin[0], origin[1], origin[2]);
  Vector3d spacing_mm(spacing[0], spacing[1], spacing[2]);
  Matrix3d direction;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) direction(r, c) = image->GetDirectionMatrix()->GetElement(r, c);
  }
  double unit_m = 1e-3;
  switch (kind) {
    case Kind::kMeta:
      if (!MetaImageSizeCheck(path, out->VoxelCount(), &why)) return fail(why);
      if (!MetaImageDirection(path, &direction, &why)) return fail(why);
      break;
    case Kind::kNrrd: {
      bool ras = false;
      if (!NrrdGeometry(path, &direction, &ras, &why)) return fail(why);
      if (ras) {  // RAS -> LPS: negate x and y of every position
        const Matrix3d flip = Eigen::Vector3d(-1.0, -1.0, 1.0).asDiagonal();
        direction = flip * direction;
        origin_mm = flip * origin_mm;
      }
      break;
    }
    case Kind::kNifti: {
      // vtkNIFTIImageReader leaves the origin at 0 and hands the placement out
      // as the qform (or sform) matrix from VTK data coordinates
      // (spacing * ijk, slices already reordered when qfac = -1) to RAS.
      auto* nifti = static_cast<vtkNIFTIImageReader*>(reader2.Get());
      vtkMatrix4x4* m = nifti->GetQFormMatrix() ? nifti->GetQFormMatrix() : nifti->GetSFormMatrix();
      Matrix3d linear = Matrix3d::Identity();
      Vector3d offset = origin_mm;
      if (m) {
        for (int r = 0; r < 3; ++r) {
          for (int c = 0; c < 3; ++c) linear(r, c) = m->GetElement(r, c);
          offset[r] = m->GetElement(r, 3);
        }
      }
      for (int c = 0; c < 3; ++c) {  // an sform may carry scale: move it into the spacing
        const double norm = linear.col(c).norm();
        if (!(norm > 0.0)) return fail("the NIfTI orientation matrix is singular");
        spacing_mm[c] *= norm;
        linear.col(c) /= norm;
      }
      if (!Orthonormal(linear)) return fail("the NIfTI sform is not orthogonal (sheared images are not supported)");
      const Matrix3d flip = Eigen::Vector3d(-1.0, -1.0, 1.0).asDiagonal();
      direction = flip * linear;
      origin_mm = flip * offset;
      const int units = nifti->GetNIFTIHeader()->GetXYZTUnits() & 7;
      if (units == 1) unit_m = 1.0;
      if (units == 3) unit_m = 1e-6;
      break;
    }
    case Kind::kDicom:  // read by ReadDicomSeries above
    case Kind::kVti:  // VTK 9.1's XML image reader reads the Direction attribute itself
    case Kind::kUnknown: break;
  }
  if (!Orthonormal(direction)) return fail("the direction matrix is not orthonormal");
  if (options.spacing_override_m > 0.0) {
    spacing_mm.setConstant(options.spacing_override_m / unit_m);
  }
  if (!(spacing_mm.minCoeff() > 0.0) || !spacing_mm.allFinite() || !origin_mm.allFinite()) {
    return fail("the spacing must be positive and the origin finite");
  }
  out->origin_m = unit_m * origin_mm;
  out->spacing_m = unit_m * spacing_mm;
  out->direction = direction;
  return true;
}

bool WriteVolumeMha(const std::string& path, const Volume& volume, std::string* error) {
  const auto fail = [&](const std::string& why) {
    if (error) *error = "cannot write volume '" + path + "': " + why;
    return false;
  };
  if (volume.values.size() != volume.VoxelCount() || volume.VoxelCount() == 0) return fail("the volume is empty");
  if (!volume.direction.isIdentity(1e-12)) {
    return fail("only axis-aligned volumes are written (vtkMetaImageWriter 9.1 writes no TransformMatrix)");
  }
  vtkNew<vtkImageData> image;
  image->SetDimensions(volume.size[0], volume.size[1], volume.size[2]);
  image->SetOrigin(1e3 * volume.origin_m[0], 1e3 * volume.origin_m[1], 1e3 * volume.origin_m[2]);
  image->SetSpacing(1e3 * volume.spacing_m[0], 1e3 * volume.spacing_m[1], 1e3 * volume.spacing_m[2]);
  vtkNew<vtkFloatArray> scalars;
  scalars->SetNumberOfTuples(static_cast<vtkIdType>(volume.values.size()));
  std::copy(volume.values.begin(), volume.values.end(), scalars->GetPointer(0));
  image->GetPointData()->SetScalars(scalars);
  vtkNew<vtkMetaImageWriter> writer;
  writer->SetInputData(image);
  writer->SetFileName(path.c_str());
  writer->SetCompression(true);
  VtkMessages messages;
  messages.Watch(writer);
  writer->Write();
  if (messages.has_error() || writer->GetErrorCode() != 0) {
    return fail(messages.has_error() ? messages.first_error() : std::string("VTK could not write it"));
  }
  return true;
}

}  // namespace coilsim::segmentation
