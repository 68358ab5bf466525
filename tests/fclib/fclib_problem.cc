#include "tests/fclib/fclib_problem.h"

#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <sstream>
#include <system_error>

// fclib.h has no extern "C" guard of its own.
extern "C" {
#include <fclib.h>
}

namespace coilsim::fclib {
namespace {

// Silences HDF5's automatic error-stack printing for the scope (all failures
// are reported through the returned message instead).
class ScopedHdf5Silence {
 public:
  ScopedHdf5Silence() {
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~ScopedHdf5Silence() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }
  ScopedHdf5Silence(const ScopedHdf5Silence&) = delete;
  ScopedHdf5Silence& operator=(const ScopedHdf5Silence&) = delete;

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

class ScopedFile {
 public:
  explicit ScopedFile(hid_t id) : id_(id) {}
  ~ScopedFile() {
    if (id_ >= 0) H5Fclose(id_);
  }
  ScopedFile(const ScopedFile&) = delete;
  ScopedFile& operator=(const ScopedFile&) = delete;
  hid_t get() const { return id_; }

 private:
  hid_t id_;
};

// True when every component of the absolute `path` ("/a/b/c") exists.
bool Exists(hid_t file, const std::string& path) {
  std::string prefix;
  std::stringstream parts(path);
  std::string part;
  while (std::getline(parts, part, '/')) {
    if (part.empty()) continue;
    prefix += "/" + part;
    if (H5Lexists(file, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
  }
  return !prefix.empty();
}

// Element count of a rank <= 1 dataset of the given class, or -1 (missing,
// wrong class, higher rank).
long long DatasetCount(hid_t file, const std::string& path, H5T_class_t wanted) {
  if (!Exists(file, path)) return -1;
  H5O_info_t info;
  if (H5Oget_info_by_name(file, path.c_str(), &info, H5P_DEFAULT) < 0 || info.type != H5O_TYPE_DATASET) return -1;
  const hid_t dataset = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  if (dataset < 0) return -1;
  long long count = -1;
  const hid_t type = H5Dget_type(dataset);
  const hid_t space = H5Dget_space(dataset);
  if (type >= 0 && space >= 0 && H5Tget_class(type) == wanted) {
    const int rank = H5Sget_simple_extent_ndims(space);
    if (rank == 0) {
      count = 1;
    } else if (rank == 1) {
      hsize_t dim = 0;
      H5Sget_simple_extent_dims(space, &dim, nullptr);
      count = static_cast<long long>(dim);
    }
  }
  if (space >= 0) H5Sclose(space);
  if (type >= 0) H5Tclose(type);
  H5Dclose(dataset);
  return count;
}

bool ReadIntScalar(hid_t file, const std::string& path, int* value) {
  if (DatasetCount(file, path, H5T_INTEGER) != 1) return false;
  const hid_t dataset = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  if (dataset < 0) return false;
  const bool ok = H5Dread(dataset, H5T_NATIVE_INT, H5S_ALL, H5S_ALL, H5P_DEFAULT, value) >= 0;
  H5Dclose(dataset);
  return ok;
}

// What the HDF5 check learnt of one sparse matrix group.
struct MatrixLayout {
  int nzmax = 0, m = 0, n = 0, nz = 0;
  long long p_count = 0, i_count = 0, x_count = 0;
};

// Checks a matrix group against what fclib_read_* will read into its buffers
// (triplet: p, i of nz entries; compressed columns: p of n+1, i of nzmax;
// compressed rows: p of m+1, i of nzmax; x of at most nzmax).
bool CheckMatrix(hid_t file, const std::string& group, MatrixLayout* layout, std::string* error) {
  if (!Exists(file, group)) {
    *error = "missing matrix group " + group;
    return false;
  }
  for (const char* name : {"nzmax", "m", "n", "nz"}) {
    int* target = name == std::string("nzmax") ? &layout->nzmax
                  : name == std::string("m")   ? &layout->m
                  : name == std::string("n")   ? &layout->n
                                               : &layout->nz;
    if (!ReadIntScalar(file, group + "/" + name, target)) {
      *error = "missing or malformed integer " + group + "/" + name;
      return false;
    }
  }
  layout->p_count = DatasetCount(file, group + "/p", H5T_INTEGER);
  layout->i_count = DatasetCount(file, group + "/i", H5T_INTEGER);
  layout->x_count = DatasetCount(file, group + "/x", H5T_FLOAT);
  if (layout->p_count < 0 || layout->i_count < 0 || layout->x_count < 0) {
    *error = "missing or malformed p, i or x in " + group;
    return false;
  }
  std::ostringstream what;
  what << group << " (" << layout->m << " x " << layout->n << ", nz " << layout->nz << ", nzmax " << layout->nzmax
       << ", |p| " << layout->p_count << ", |i| " << layout->i_count << ", |x| " << layout->x_count << ")";
  if (layout->m <= 0 || layout->n <= 0 || layout->nzmax < 0) {
    *error = "bad dimensions in " + what.str();
    return false;
  }
  bool sizes_ok = false;
  if (layout->nz >= 0) {  // triplet
    sizes_ok = layout->p_count == layout->nz && layout->i_count == layout->nz && layout->nz <= layout->nzmax &&
               layout->x_count >= layout->nz && layout->x_count <= layout->nzmax;
  } else if (layout->nz == -1 || layout->nz == -2) {  // compressed columns / rows
    const long long major = layout->nz == -1 ? layout->n : layout->m;
    sizes_ok = layout->p_count == major + 1 && layout->i_count <= layout->nzmax && layout->x_count <= layout->nzmax;
  } else {
    *error = "unsupported matrix storage (nz = " + std::to_string(layout->nz) +
             "; supported: triplet nz >= 0, compressed columns -1, compressed rows -2) in " + what.str();
    return false;
  }
  if (!sizes_ok) {
    *error = "inconsistent array sizes in " + what.str();
    return false;
  }
  return true;
}

bool CheckVector(hid_t file, const std::string& path, long long expected, std::string* error) {
  const long long count = DatasetCount(file, path, H5T_FLOAT);
  if (count != expected) {
    *error = count < 0 ? "missing or malformed vector " + path
                       : path + " has " + std::to_string(count) + " entries, expected " + std::to_string(expected);
    return false;
  }
  return true;
}

// Dense copy of an fclib matrix whose arrays hold the counts in `layout`.
// Triplets: i is the row and p the column (the installed header's comment
// says the opposite; the data and the format report agree on this). Repeated
// entries are summed.
bool ToDense(const fclib_matrix& mat, const MatrixLayout& layout, const std::string& name, Eigen::MatrixXd* dense,
             std::string* error) {
  dense->setZero(mat.m, mat.n);
  auto bad = [&](const std::string& why) {
    *error = name + ": " + why;
    return false;
  };
  if (mat.nz >= 0) {
    for (int k = 0; k < mat.nz; ++k) {
      const int row = mat.i[k], col = mat.p[k];
      if (row < 0 || row >= mat.m || col < 0 || col >= mat.n) return bad("triplet index out of range");
      (*dense)(row, col) += mat.x[k];
    }
    return true;
  }
  const bool by_column = mat.nz == -1;
  const int major = by_column ? mat.n : mat.m;
  const int minor = by_column ? mat.m : mat.n;
  if (mat.p[0] != 0) return bad("compressed pointers do not start at 0");
  for (int j = 0; j < major; ++j) {
    if (mat.p[j + 1] < mat.p[j]) return bad("compressed pointers decrease");
  }
  if (mat.p[major] > std::min(layout.i_count, layout.x_count)) return bad("compressed pointers exceed the index arrays");
  for (int j = 0; j < major; ++j) {
    for (int k = mat.p[j]; k < mat.p[j + 1]; ++k) {
      const int other = mat.i[k];
      if (other < 0 || other >= minor) return bad("compressed index out of range");
      if (by_column) {
        (*dense)(other, j) += mat.x[k];
      } else {
        (*dense)(j, other) += mat.x[k];
      }
    }
  }
  return true;
}

bool AllFinite(const Eigen::MatrixXd& a) { return a.allFinite(); }

// W and M are symmetric (positive semi-definite / definite) in FCLIB, but a
// file may store just one triangle (CubeH8's M is its upper triangle). A
// symmetric positive semi-definite matrix with an empty strict triangle is
// diagonal, so a matrix whose one strict triangle is empty while the other is
// not can only be a one-triangle storage: mirror it. Returns what was done.
std::string CompleteSymmetricStorage(const std::string& name, Eigen::MatrixXd* a) {
  if (a->rows() != a->cols()) return {};
  const bool upper = (a->triangularView<Eigen::StrictlyUpper>().toDenseMatrix().array() != 0.0).any();
  const bool lower = (a->triangularView<Eigen::StrictlyLower>().toDenseMatrix().array() != 0.0).any();
  if (upper == lower) return {};
  const Eigen::MatrixXd full = a->transpose();
  if (upper) {
    a->triangularView<Eigen::StrictlyLower>() = full.triangularView<Eigen::StrictlyLower>();
  } else {
    a->triangularView<Eigen::StrictlyUpper>() = full.triangularView<Eigen::StrictlyUpper>();
  }
  return name + " stored as its " + (upper ? "upper" : "lower") + " triangle: mirrored to the full symmetric matrix";
}

void AddNote(const std::string& note, std::string* notes) {
  if (note.empty()) return;
  if (!notes->empty()) *notes += "; ";
  *notes += note;
}

std::string InfoString(const fclib_info* info, char* fclib_info::*field) {
  if (info == nullptr || info->*field == nullptr) return {};
  return info->*field;
}

struct LocalDeleter {
  void operator()(fclib_local* p) const { fclib_delete_local(p); }
};
struct GlobalDeleter {
  void operator()(fclib_global* p) const { fclib_delete_global(p); }
};

bool ReadLocal(const std::string& path, hid_t file, FclibProblem* problem, std::string* error) {
  for (const char* extra : {"/fclib_local/V", "/fclib_local/R", "/fclib_local/vectors/s"}) {
    if (Exists(file, extra)) {
      *error = std::string("unsupported: local problem with equality constraints (") + extra + " present)";
      return false;
    }
  }
  int spacedim = 0;
  if (!ReadIntScalar(file, "/fclib_local/spacedim", &spacedim)) {
    *error = "missing /fclib_local/spacedim";
    return false;
  }
  if (spacedim != 3) {
    *error = "unsupported spacedim " + std::to_string(spacedim) + " (only 3D contact is supported)";
    return false;
  }
  MatrixLayout w_layout;
  if (!CheckMatrix(file, "/fclib_local/W", &w_layout, error)) return false;
  if (w_layout.m != w_layout.n || w_layout.m % 3 != 0) {
    *error = "W is " + std::to_string(w_layout.m) + " x " + std::to_string(w_layout.n) + ", expected 3m x 3m";
    return false;
  }
  if (!CheckVector(file, "/fclib_local/vectors/q", w_layout.m, error)) return false;
  if (!CheckVector(file, "/fclib_local/vectors/mu", w_layout.m / 3, error)) return false;

  std::unique_ptr<fclib_local, LocalDeleter> data(fclib_read_local(path.c_str()));
  if (!data || data->W == nullptr || data->q == nullptr || data->mu == nullptr) {
    *error = "libfclib could not read the local problem";
    return false;
  }
  const int size = data->W->m;
  problem->kind = ProblemKind::kLocal;
  problem->title = InfoString(data->info, &fclib_info::title);
  problem->description = InfoString(data->info, &fclib_info::description);
  if (!ToDense(*data->W, w_layout, "W", &problem->local.w, error)) return false;
  AddNote(CompleteSymmetricStorage("W", &problem->local.w), &problem->notes);
  problem->local.contact_count = size / 3;
  problem->local.q = Eigen::Map<const Eigen::VectorXd>(data->q, size);
  problem->local.mu = Eigen::Map<const Eigen::VectorXd>(data->mu, size / 3);
  return true;
}

bool ReadGlobal(const std::string& path, hid_t file, FclibProblem* problem, std::string* error) {
  for (const char* extra : {"/fclib_global/G", "/fclib_global/vectors/b"}) {
    if (Exists(file, extra)) {
      *error = std::string("unsupported: global problem with equality constraints (") + extra + " present)";
      return false;
    }
  }
  int spacedim = 0;
  if (!ReadIntScalar(file, "/fclib_global/spacedim", &spacedim)) {
    *error = "missing /fclib_global/spacedim";
    return false;
  }
  if (spacedim != 3) {
    *error = "unsupported spacedim " + std::to_string(spacedim) + " (only 3D contact is supported)";
    return false;
  }
  MatrixLayout m_layout, h_layout;
  if (!CheckMatrix(file, "/fclib_global/M", &m_layout, error)) return false;
  if (!CheckMatrix(file, "/fclib_global/H", &h_layout, error)) return false;
  if (m_layout.m != m_layout.n || h_layout.m != m_layout.m || h_layout.n % 3 != 0) {
    *error = "M is " + std::to_string(m_layout.m) + " x " + std::to_string(m_layout.n) + " and H is " +
             std::to_string(h_layout.m) + " x " + std::to_string(h_layout.n) + ", expected n x n and n x 3m";
    return false;
  }
  if (!CheckVector(file, "/fclib_global/vectors/f", m_layout.m, error)) return false;
  if (!CheckVector(file, "/fclib_global/vectors/w", h_layout.n, error)) return false;
  if (!CheckVector(file, "/fclib_global/vectors/mu", h_layout.n / 3, error)) return false;

  std::unique_ptr<fclib_global, GlobalDeleter> data(fclib_read_global(path.c_str()));
  if (!data || data->M == nullptr || data->H == nullptr || data->f == nullptr || data->w == nullptr ||
      data->mu == nullptr) {
    *error = "libfclib could not read the global problem";
    return false;
  }
  const int dofs = data->M->m;
  const int size = data->H->n;
  problem->kind = ProblemKind::kGlobal;
  problem->title = InfoString(data->info, &fclib_info::title);
  problem->description = InfoString(data->info, &fclib_info::description);
  if (!ToDense(*data->M, m_layout, "M", &problem->m, error)) return false;
  if (!ToDense(*data->H, h_layout, "H", &problem->h, error)) return false;
  AddNote(CompleteSymmetricStorage("M", &problem->m), &problem->notes);
  problem->f = Eigen::Map<const Eigen::VectorXd>(data->f, dofs);
  problem->w = Eigen::Map<const Eigen::VectorXd>(data->w, size);
  problem->local.contact_count = size / 3;
  problem->local.mu = Eigen::Map<const Eigen::VectorXd>(data->mu, size / 3);
  if (!AllFinite(problem->m) || !AllFinite(problem->h) || !problem->f.allFinite() || !problem->w.allFinite()) {
    *error = "non-finite entries in M, H, f or w";
    return false;
  }

  // Both triangles are used from here on (LLT reads only the lower one).
  const double m_asymmetry = (problem->m - problem->m.transpose()).norm() / problem->m.norm();
  if (!(m_asymmetry <= 1e-10)) {
    *error = "M is not symmetric (||M - M^T|| / ||M|| = " + std::to_string(m_asymmetry) + ")";
    return false;
  }
  // Condensation onto the contacts: W = H^T M^-1 H, q = H^T M^-1 f + w.
  problem->m_factor.compute(problem->m);
  if (problem->m_factor.info() != Eigen::Success) {
    *error = "M is not symmetric positive definite (Cholesky failed)";
    return false;
  }
  const Eigen::MatrixXd minv_h = problem->m_factor.solve(problem->h);
  problem->local.w = problem->h.transpose() * minv_h;
  problem->local.q = problem->h.transpose() * problem->m_factor.solve(problem->f) + problem->w;
  return true;
}

}  // namespace

Eigen::VectorXd FclibProblem::GlobalVelocity(const Eigen::VectorXd& r) const {
  if (kind != ProblemKind::kGlobal) return {};
  return m_factor.solve(h * r + f);
}

bool ReadFclibProblem(const std::string& path, FclibProblem* problem, std::string* error) {
  *problem = FclibProblem();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    *error = "file not found: " + path;
    return false;
  }
  if (!std::filesystem::is_regular_file(path, ec)) {
    *error = "not a regular file: " + path;
    return false;
  }
  ScopedHdf5Silence silence;
  if (H5Fis_hdf5(path.c_str()) <= 0) {
    *error = "not an HDF5 file (so not FCLIB): " + path;
    return false;
  }
  const ScopedFile file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (file.get() < 0) {
    *error = "cannot open HDF5 file: " + path;
    return false;
  }
  // libfclib's readers exit() on a missing group, so detect the kind here.
  const bool local = Exists(file.get(), "/fclib_local");
  const bool global = Exists(file.get(), "/fclib_global");
  if (local && global) {
    *error = "ambiguous FCLIB file (both /fclib_local and /fclib_global): " + path;
    return false;
  }
  if (!local && !global) {
    *error = "not an FCLIB file (no /fclib_local or /fclib_global group): " + path;
    return false;
  }
  const bool ok = local ? ReadLocal(path, file.get(), problem, error) : ReadGlobal(path, file.get(), problem, error);
  if (!ok) {
    *error += " [" + path + "]";
    return false;
  }
  const auto& lp = problem->local;
  if (!lp.w.allFinite() || !lp.q.allFinite() || !lp.mu.allFinite()) {
    *error = "non-finite entries in W, q or mu [" + path + "]";
    return false;
  }
  if ((lp.mu.array() < 0.0).any()) {
    *error = "negative friction coefficient [" + path + "]";
    return false;
  }
  return true;
}

}  // namespace coilsim::fclib
