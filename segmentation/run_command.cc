// coilsim-segment run: volume -> wall.stl, sac.stl, sac_wall.stl, morphology.json.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "segmentation/cli_args.h"
#include "segmentation/commands.h"
#include "segmentation/mesh_io.h"
#include "segmentation/segmentation.h"
#include "segmentation/volume_io.h"

namespace coilsim::segmentation {
namespace {

nlohmann::json Mm(const Eigen::Vector3d& p_m) { return {1e3 * p_m.x(), 1e3 * p_m.y(), 1e3 * p_m.z()}; }

int Usage(const std::string& message) {
  std::fprintf(stderr, "coilsim-segment run: %s (see coilsim-segment --help)\n", message.c_str());
  return 2;
}

}  // namespace

int RunCommand(int argc, char** argv) {
  cli::Args args;
  std::string error;
  if (!args.Parse(argc, argv, 2,
                  {"input", "out", "threshold", "seed", "neck-point", "neck-normal", "neck-p1", "neck-p2", "neck-p3",
                   "sac-radius-mm", "spacing-mm", "crop", "lambda", "step", "iterations", "smoothing-voxels",
                   "refine", "format"},
                  &error)) {
    return Usage(error);
  }
  if (!args.Has("input") || !args.Has("out")) return Usage("--input VOLUME and --out DIR are required");
  const std::string format = args.String("format", "stl");
  if (format != "stl" && format != "obj" && format != "ply" && format != "vtp") {
    return Usage("--format takes stl, obj, ply or vtp");
  }
  PipelineParams params;
  VolumeReadOptions read;
  double spacing_mm = 0.0, threshold = 0.0, sac_radius_mm = 1e3 * params.sac_radius_m;
  double iterations = params.active.iterations;
  std::optional<Eigen::Vector3d> seed, neck_point, neck_normal, p1, p2, p3, crop_lo, crop_hi;
  if (!args.Number("spacing-mm", &spacing_mm, &error) || !args.Number("threshold", &threshold, &error) ||
      !args.Number("sac-radius-mm", &sac_radius_mm, &error) || !args.Number("lambda", &params.active.lambda, &error) ||
      !args.Number("step", &params.active.step, &error) || !args.Number("iterations", &iterations, &error) ||
      !args.Number("smoothing-voxels", &params.active.smoothing_sigma_voxels, &error) ||
      !args.Vector("seed", &seed, &error) || !args.Vector("neck-point", &neck_point, &error) ||
      !args.Vector("neck-normal", &neck_normal, &error) || !args.Vector("neck-p1", &p1, &error) ||
      !args.Vector("neck-p2", &p2, &error) || !args.Vector("neck-p3", &p3, &error)) {
    return Usage(error);
  }
  if (args.Has("crop")) {
    std::string text = args.String("crop");
    for (char& c : text) c = c == ',' ? ' ' : c;
    std::istringstream in(text);
    CropBox box;
    if (!(in >> box.lo[0] >> box.lo[1] >> box.lo[2] >> box.hi[0] >> box.hi[1] >> box.hi[2])) {
      return Usage("--crop needs i0,j0,k0,i1,j1,k1 (voxel indices, corners included)");
    }
    params.crop = box;
  }
  if (spacing_mm < 0.0) return Usage("--spacing-mm must be positive");
  read.spacing_override_m = 1e-3 * spacing_mm;
  if (args.Has("threshold")) params.threshold = threshold;
  if (seed) params.seed_m = 1e-3 * *seed;
  if (iterations < 0 || iterations != static_cast<int>(iterations)) return Usage("--iterations must be an integer >= 0");
  params.active.iterations = static_cast<int>(iterations);
  if (args.Has("refine")) {
    if (args.String("refine") != "on" && args.String("refine") != "off") return Usage("--refine takes on or off");
    params.refine = args.String("refine") == "on";
  }
  params.sac_radius_m = 1e-3 * sac_radius_mm;
  const bool by_normal = neck_point || neck_normal, by_points = p1 || p2 || p3;
  if (by_normal && by_points) return Usage("give the neck as --neck-point/--neck-normal or as --neck-p1/p2/p3, not both");
  if (by_normal) {
    if (!neck_point || !neck_normal) return Usage("--neck-point and --neck-normal go together");
    if (!(neck_normal->norm() > 0.0)) return Usage("--neck-normal must not be zero");
    NeckPlane plane;
    plane.point_m = 1e-3 * *neck_point;
    plane.normal = neck_normal->normalized();
    params.neck = plane;
  }
  if (by_points) {
    if (!p1 || !p2 || !p3) return Usage("--neck-p1, --neck-p2 and --neck-p3 go together");
    // Counter-clockwise seen from the sac: the normal (p2 - p1) x (p3 - p1) points into it.
    const Eigen::Vector3d inside = (*p1 + *p2 + *p3) / 3.0 + (*p2 - *p1).cross(*p3 - *p1);
    NeckPlane plane;
    if (!NeckPlaneFromPoints(1e-3 * *p1, 1e-3 * *p2, 1e-3 * *p3, 1e-3 * inside, &plane, &error)) return Usage(error);
    params.neck = plane;
  }

  using Clock = std::chrono::steady_clock;
  nlohmann::json timings = nlohmann::json::object();
  auto last = Clock::now();
  const auto lap = [&](const char* stage) {
    const auto now = Clock::now();
    timings[stage] = std::chrono::duration<double>(now - last).count();
    last = now;
  };
  Volume volume;
  if (!ReadVolume(args.String("input"), read, &volume, &error)) {
    std::fprintf(stderr, "coilsim-segment run: %s\n", error.c_str());
    return 1;
  }
  lap("read");
  PipelineResult result;
  const bool ok = RunPipeline(volume, params, &result, &error, lap);
  if (!ok) {
    std::fprintf(stderr, "coilsim-segment run: %s\n", error.c_str());
    return 1;
  }
  const std::filesystem::path dir = args.String("out");
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  const std::string ext = "." + format;
  if (!WriteMesh((dir / ("wall" + ext)).string(), result.wall, 1e-3, &error) ||
      (result.has_sac && (!WriteMesh((dir / ("sac" + ext)).string(), result.sac.closed_sac, 1e-3, &error) ||
                          !WriteMesh((dir / ("sac_wall" + ext)).string(), result.sac.wall, 1e-3, &error)))) {
    std::fprintf(stderr, "coilsim-segment run: %s\n", error.c_str());
    return 1;
  }
  lap("write");

  nlohmann::json j;
  j["input"] = args.String("input");
  j["volume"] = {{"size", {volume.size[0], volume.size[1], volume.size[2]}},
                 {"spacing_mm", Mm(volume.spacing_m)},
                 {"origin_mm", Mm(volume.origin_m)}};
  j["threshold"] = result.region.threshold;
  j["threshold_from_otsu"] = result.region.threshold_from_otsu;
  j["region_voxels"] = result.region.region_count;
  j["initial_triangles"] = result.initial_wall.triangles.rows();
  const MeshReport& w = result.wall_report;
  j["wall"] = {{"triangles", w.triangle_count},       {"vertices", w.vertex_count},
               {"closed", w.closed},                  {"edge_manifold", w.edge_manifold},
               {"consistently_oriented", w.consistently_oriented},
               {"euler_characteristic", w.euler_characteristic},
               {"volume_mm3", 1e9 * w.signed_volume_m3}, {"area_mm2", 1e6 * w.area_m2}};
  if (params.refine) {
    j["active_surface"] = {{"lambda", params.active.lambda},
                           {"step", params.active.step},
                           {"iterations", result.active.iterations},
                           {"smoothing_voxels", params.active.smoothing_sigma_voxels},
                           {"moves", result.active.moves},
                           {"clamped_moves", result.active.clamped_moves},
                           {"rejected_moves", result.active.rejected_moves},
                           {"energy_initial", result.active.energy_initial},
                           {"energy_final", result.active.energy_final}};
  }
  if (result.has_sac) {
    const SacMorphology& m = result.sac.morphology;
    j["neck_plane"] = {{"point_mm", Mm(params.neck->point_m)},
                       {"normal", {params.neck->normal.x(), params.neck->normal.y(), params.neck->normal.z()}}};
    j["sac_volume_mm3"] = 1e9 * m.sac_volume_m3;
    j["wall_area_mm2"] = 1e6 * m.wall_area_m2;
    j["neck_area_mm2"] = 1e6 * m.neck_area_m2;
    j["neck_diameter_mm"] = 1e3 * m.neck_diameter_m;
    j["neck_max_width_mm"] = 1e3 * m.neck_max_width_m;
    j["dome_height_mm"] = 1e3 * m.dome_height_m;
    j["max_width_mm"] = 1e3 * m.max_width_m;
    j["aspect_ratio"] = m.aspect_ratio;
    nlohmann::json contour = nlohmann::json::array();
    for (Eigen::Index i = 0; i < result.sac.neck_contour_m.rows(); ++i) {
      contour.push_back(Mm(result.sac.neck_contour_m.row(i).transpose()));
    }
    j["neck_contour_mm"] = contour;
  }
  // A fragment to paste into a case file (docs/case-format.md): the wall mesh and the neck plane.
  j["case"]["wall"] = {{"kind", "mesh"}, {"file", "wall" + ext}, {"units", "mm"}};
  if (params.neck) {
    j["case"]["neck"] = {{"point_mm", Mm(params.neck->point_m)},
                         {"normal", {params.neck->normal.x(), params.neck->normal.y(), params.neck->normal.z()}}};
  }
  j["timings_s"] = timings;
  std::ofstream(dir / "morphology.json") << j.dump(2) << "\n";
  std::printf("wall: %d triangles (%s), threshold %.4g%s", w.triangle_count,
              w.IsClosedOutwardWall() ? "closed, manifold, outward" : "NOT a closed outward wall",
              result.region.threshold, result.region.threshold_from_otsu ? " (Otsu)" : "");
  if (result.has_sac) std::printf("; sac volume %.2f mm3", 1e9 * result.sac.morphology.sac_volume_m3);
  std::printf(" -> %s\n", dir.string().c_str());
  return 0;
}

}  // namespace coilsim::segmentation
