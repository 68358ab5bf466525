#include "segmentation/mesh_io.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <system_error>
#include <vector>

#include <vtkAlgorithm.h>
#include <vtkCallbackCommand.h>
#include <vtkCellArray.h>
#include <vtkCellArrayIterator.h>
#include <vtkCleanPolyData.h>
#include <vtkCommand.h>
#include <vtkExecutive.h>
#include <vtkNew.h>
#include <vtkOBJReader.h>
#include <vtkOBJWriter.h>
#include <vtkPLYReader.h>
#include <vtkPLYWriter.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSTLReader.h>
#include <vtkSTLWriter.h>
#include <vtkSmartPointer.h>
#include <vtkTriangleFilter.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLPolyDataWriter.h>

#include "segmentation/vtk_messages.h"

namespace coilsim::segmentation {
namespace {

enum class Format { kUnknown, kStl, kObj, kPly, kVtp };

Format FormatOf(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".stl") return Format::kStl;
  if (ext == ".obj") return Format::kObj;
  if (ext == ".ply") return Format::kPly;
  if (ext == ".vtp") return Format::kVtp;
  return Format::kUnknown;
}

void SetError(std::string* error, const std::string& message) {
  if (error) *error = message;
}

bool GoodUnit(double unit_m) { return std::isfinite(unit_m) && unit_m > 0.0; }

// Checks VTK 9.1 does not do itself, on the first bytes of the file.
bool CheckFileStart(const std::string& path, Format format, std::string* why) {
  // VTK 9.1's STL reader silently drops the facets missing from a
  // truncated binary STL (80-byte header, uint32 count n, then 50 bytes per
  // facet): check the size against the count unless the file is ASCII.
  if (format == Format::kStl) {
    std::ifstream file(path, std::ios::binary);
    char header[84] = {};
    file.read(header, sizeof(header));
    const auto got = static_cast<size_t>(file.gcount());
    const std::string start(header, std::min<size_t>(got, 80));
    const size_t first = start.find_first_not_of(" \t\r\n");
    const bool ascii = first != std::string::npos && start.compare(first, 5, "solid") == 0 &&
                       start.find('\0') == std::string::npos;
    if (!ascii) {
      std::error_code ec;
      const auto size = std::filesystem::file_size(path, ec);
      std::uint32_t count = 0;  // little endian
      for (int b = 3; b >= 0 && got == sizeof(header); --b) count = (count << 8) | static_cast<unsigned char>(header[80 + b]);
      const std::uintmax_t needed = 84 + 50 * static_cast<std::uintmax_t>(count);
      if (got < sizeof(header) || size < needed) {
        SetError(why, "truncated or malformed binary STL (" + std::to_string(size) + " bytes, but " +
                            (got < sizeof(header) ? std::string("the 84-byte header is incomplete")
                                                  : "its header announces " + std::to_string(count) +
                                                        " triangles, " + std::to_string(needed) + " bytes") +
                            ")");
        return false;
      }
    }
  }
  // VTK's PLY reader fails without a message on a file that is no PLY, and
  // its XML parser reports syntax errors through an internal object straight
  // to the log: recognise both formats by their first bytes first.
  if (format == Format::kPly || format == Format::kVtp) {
    std::ifstream file(path, std::ios::binary);
    std::string head(1024, '\0');
    file.read(&head[0], static_cast<std::streamsize>(head.size()));
    head.resize(static_cast<size_t>(file.gcount()));
    if (format == Format::kPly && head.compare(0, 4, "ply\n") != 0 && head.compare(0, 5, "ply\r\n") != 0) {
      SetError(why, "not a PLY file (it does not start with the line 'ply')");
      return false;
    }
    if (format == Format::kVtp && head.find("<VTKFile") == std::string::npos) {
      SetError(why, "not a VTK XML file (no <VTKFile element at the start)");
      return false;
    }
  }
  return true;
}

// vtkXMLWriter is no vtkWriter, hence the template.
template <class Writer>
bool RunWriter(Writer* writer, vtkPolyData* polys, const std::string& path, std::string* error) {
  writer->SetFileName(path.c_str());
  writer->SetInputData(polys);
  VtkMessages messages;
  messages.Watch(writer);
  const int ok = writer->Write();
  if (ok != 1 || messages.has_error() || writer->GetErrorCode() != 0) {
    SetError(error, "mesh file '" + path + "': cannot be written" +
                        (messages.has_error() ? " (" + messages.first_error() + ")" : std::string()));
    return false;
  }
  return true;
}

}  // namespace

bool PolyDataToTriMesh(vtkPolyData* polys, double unit_m, TriMesh* out, std::string* error) {
  *out = TriMesh();
  vtkPoints* points = polys ? polys->GetPoints() : nullptr;
  vtkCellArray* cells = polys ? polys->GetPolys() : nullptr;
  if (points == nullptr || points->GetNumberOfPoints() == 0) {
    SetError(error, "no points");
    return false;
  }
  if (cells == nullptr || cells->GetNumberOfCells() == 0) {
    SetError(error, "no polygons");
    return false;
  }
  const vtkIdType point_count = points->GetNumberOfPoints();
  std::vector<int> new_index(point_count, -1);
  std::vector<Eigen::Vector3i> triangles;
  triangles.reserve(cells->GetNumberOfCells());
  int used = 0;
  auto it = vtk::TakeSmartPointer(cells->NewIterator());
  for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell()) {
    vtkIdType size = 0;
    const vtkIdType* ids = nullptr;
    it->GetCurrentCell(size, ids);
    if (size != 3 || ids[0] == ids[1] || ids[1] == ids[2] || ids[2] == ids[0]) continue;
    Eigen::Vector3i t;
    for (int k = 0; k < 3; ++k) {
      if (ids[k] < 0 || ids[k] >= point_count) {
        SetError(error, "a polygon refers to a point that does not exist");
        return false;
      }
      int& index = new_index[ids[k]];
      if (index < 0) index = used++;
      t[k] = index;
    }
    triangles.push_back(t);
  }
  if (triangles.empty()) {
    SetError(error, "no triangles");
    return false;
  }
  out->vertices_m.resize(used, 3);
  for (vtkIdType i = 0; i < point_count; ++i) {
    if (new_index[i] < 0) continue;
    double p[3];
    points->GetPoint(i, p);
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) {
      *out = TriMesh();
      SetError(error, "a vertex has a non-finite coordinate");
      return false;
    }
    out->vertices_m.row(new_index[i]) << unit_m * p[0], unit_m * p[1], unit_m * p[2];
  }
  out->triangles.resize(static_cast<Eigen::Index>(triangles.size()), 3);
  for (size_t f = 0; f < triangles.size(); ++f) out->triangles.row(static_cast<Eigen::Index>(f)) = triangles[f].transpose();
  return true;
}

bool ReadMesh(const std::string& path, double unit_m, TriMesh* out, std::string* error) {
  *out = TriMesh();
  const std::string where = "mesh file '" + path + "'";
  if (!GoodUnit(unit_m)) {
    SetError(error, where + ": the unit must be a positive length in m (e.g. 1e-3 for mm), got " + std::to_string(unit_m));
    return false;
  }
  const Format format = FormatOf(path);
  if (format == Format::kUnknown) {
    SetError(error, where + ": unknown extension (expected .stl, .obj, .ply or .vtp)");
    return false;
  }
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    SetError(error, where + ": no such file");
    return false;
  }
  if (!std::filesystem::is_regular_file(path, ec)) {
    SetError(error, where + ": not a regular file");
    return false;
  }
  if (std::filesystem::file_size(path, ec) == 0 || ec) {
    SetError(error, where + ": the file is empty");
    return false;
  }

  std::string why;
  if (!CheckFileStart(path, format, &why)) {
    SetError(error, where + ": " + why);
    return false;
  }

  vtkSmartPointer<vtkAlgorithm> reader;  // vtkXMLPolyDataReader is no vtkPolyDataAlgorithm
  switch (format) {
    case Format::kStl: {
      auto stl = vtkSmartPointer<vtkSTLReader>::New();
      stl->SetFileName(path.c_str());
      reader = stl;
      break;
    }
    case Format::kObj: {
      auto obj = vtkSmartPointer<vtkOBJReader>::New();
      obj->SetFileName(path.c_str());
      reader = obj;
      break;
    }
    case Format::kPly: {
      auto ply = vtkSmartPointer<vtkPLYReader>::New();
      ply->SetFileName(path.c_str());
      reader = ply;
      break;
    }
    case Format::kVtp: {
      auto vtp = vtkSmartPointer<vtkXMLPolyDataReader>::New();
      vtp->SetFileName(path.c_str());
      reader = vtp;
      break;
    }
    case Format::kUnknown:
      return false;
  }

  vtkNew<vtkTriangleFilter> triangulate;
  triangulate->SetInputConnection(reader->GetOutputPort());
  triangulate->PassVertsOff();
  triangulate->PassLinesOff();
  vtkNew<vtkCleanPolyData> clean;
  clean->SetInputConnection(triangulate->GetOutputPort());
  clean->PointMergingOn();
  clean->ToleranceIsAbsoluteOn();
  clean->SetAbsoluteTolerance(0.0);  // merge exact duplicates only

  VtkMessages messages;
  messages.Watch(reader);
  messages.Watch(triangulate);
  messages.Watch(clean);
  clean->Update();
  if (messages.has_error() || reader->GetErrorCode() != 0) {
    SetError(error, where + ": cannot be read as " + std::filesystem::path(path).extension().string() +
                        (messages.has_error() ? " (" + messages.first_error() + ")" : std::string()));
    return false;
  }
  if (!PolyDataToTriMesh(clean->GetOutput(), unit_m, out, &why)) {
    SetError(error, where + ": malformed or empty content: " + why);
    return false;
  }
  return true;
}

bool WriteMesh(const std::string& path, const TriMesh& mesh, double unit_m, std::string* error) {
  const std::string where = "mesh file '" + path + "'";
  if (!GoodUnit(unit_m)) {
    SetError(error, where + ": the unit must be a positive length in m, got " + std::to_string(unit_m));
    return false;
  }
  const Format format = FormatOf(path);
  if (format == Format::kUnknown) {
    SetError(error, where + ": unknown extension (expected .stl, .obj, .ply or .vtp)");
    return false;
  }
  const Eigen::Index nv = mesh.vertices_m.rows();
  if (mesh.triangles.rows() == 0) {
    SetError(error, where + ": the mesh has no triangles");
    return false;
  }
  if (mesh.triangles.minCoeff() < 0 || mesh.triangles.maxCoeff() >= nv) {
    SetError(error, where + ": a triangle index is outside [0, #V)");
    return false;
  }

  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(nv);
  for (Eigen::Index i = 0; i < nv; ++i) {
    points->SetPoint(i, mesh.vertices_m(i, 0) / unit_m, mesh.vertices_m(i, 1) / unit_m, mesh.vertices_m(i, 2) / unit_m);
  }
  vtkNew<vtkCellArray> cells;
  cells->AllocateExact(mesh.triangles.rows(), 3 * mesh.triangles.rows());
  for (Eigen::Index f = 0; f < mesh.triangles.rows(); ++f) {
    const vtkIdType ids[3] = {mesh.triangles(f, 0), mesh.triangles(f, 1), mesh.triangles(f, 2)};
    cells->InsertNextCell(3, ids);
  }
  vtkNew<vtkPolyData> polys;
  polys->SetPoints(points);
  polys->SetPolys(cells);

  switch (format) {
    case Format::kStl: {
      vtkNew<vtkSTLWriter> stl;
      stl->SetFileTypeToBinary();
      return RunWriter(stl.Get(), polys, path, error);
    }
    case Format::kObj: {
      vtkNew<vtkOBJWriter> obj;
      return RunWriter(obj.Get(), polys, path, error);
    }
    case Format::kPly: {
      vtkNew<vtkPLYWriter> ply;
      ply->SetFileTypeToBinary();
      return RunWriter(ply.Get(), polys, path, error);
    }
    case Format::kVtp: {
      vtkNew<vtkXMLPolyDataWriter> vtp;
      vtp->SetDataModeToBinary();
      return RunWriter(vtp.Get(), polys, path, error);
    }
    case Format::kUnknown:
      break;
  }
  return false;
}

}  // namespace coilsim::segmentation
