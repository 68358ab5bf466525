#pragma once
// Reading FCLIB problems (Acary et al., INRIA RT-0444) with Debian's libfclib
// into the contact solver's local form (physics/contact_solver.h).
//
// Local problems (/fclib_local: W, q, mu) are taken as they are. Global
// problems (/fclib_global: M v = H r + f, u = H^T v + w) are condensed once:
//   W = H^T M^-1 H,  q = H^T M^-1 f + w,
// with M factorised once (dense LLT); after the solve v = M^-1 (H r + f).
// W and M are symmetric in FCLIB; one stored as a single triangle (CubeH8's
// M) is mirrored (noted in `notes`), and M must then be symmetric.
// Problems with extra equality constraints (global G, b; local V, R, s) are
// rejected as unsupported.
//
// The file's /solution and /guesses groups are never read (in the shipped
// files they hold zeros or unconverged iterates: they are no reference).
//
// libfclib calls exit() on several read failures (e.g. fclib_read_global on
// a local file), so the file is first checked with HDF5 itself (groups,
// datasets and their sizes); every failure is a returned message.
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <string>

#include "physics/contact_solver.h"

namespace coilsim::fclib {

enum class ProblemKind { kLocal, kGlobal };

struct FclibProblem {
  ProblemKind kind = ProblemKind::kLocal;
  std::string title;        // /fclib_*/info/title when present
  std::string description;  // /fclib_*/info/description when present
  std::string notes;        // what the reader had to interpret (e.g. one-triangle storage), or empty
  physics::LocalContactProblem local;  // the problem the solver sees (condensed for a global one)

  // Global problems only (empty for a local one).
  Eigen::MatrixXd m;  // n x n, symmetric positive definite
  Eigen::MatrixXd h;  // n x 3m
  Eigen::VectorXd f;  // n
  Eigen::VectorXd w;  // 3m
  Eigen::LLT<Eigen::MatrixXd> m_factor;

  // v = M^-1 (H r + f) for a global problem; an empty vector for a local one.
  Eigen::VectorXd GlobalVelocity(const Eigen::VectorXd& r) const;
};

// Reads `path`. Returns false and sets `*error` (file not found, not HDF5,
// not FCLIB, unsupported matrix storage or constraints, inconsistent sizes,
// M not positive definite, ...) on failure; `*problem` is then unspecified.
bool ReadFclibProblem(const std::string& path, FclibProblem* problem, std::string* error);

}  // namespace coilsim::fclib
