// coilsim-segment phantom: writes a phantom volume and its exact surfaces.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "segmentation/cli_args.h"
#include "segmentation/commands.h"
#include "segmentation/iso_surface.h"
#include "segmentation/mesh_io.h"
#include "segmentation/phantom_volume.h"
#include "segmentation/sac.h"
#include "segmentation/volume_io.h"

namespace coilsim::segmentation {

int PhantomCommand(int argc, char** argv) {
  cli::Args args;
  std::string error;
  if (!args.Parse(argc, argv, 2, {"out", "kind", "voxel-mm", "blur-voxels", "noise", "seed"}, &error)) {
    std::fprintf(stderr, "coilsim-segment phantom: %s\n", error.c_str());
    return 2;
  }
  if (!args.Has("out")) {
    std::fprintf(stderr, "coilsim-segment phantom: --out DIR is required\n");
    return 2;
  }
  PhantomKind kind = PhantomKind::kSidewall;
  if (args.Has("kind") && !ParsePhantomKind(args.String("kind"), &kind)) {
    std::fprintf(stderr, "coilsim-segment phantom: unknown --kind '%s' (sidewall, lobulated, ellipsoidal, wide-neck)\n",
                 args.String("kind").c_str());
    return 2;
  }
  PhantomVolumeParams params;
  double voxel_mm = 1e3 * params.voxel_m, seed = static_cast<double>(params.seed);
  if (!args.Number("voxel-mm", &voxel_mm, &error) || !args.Number("blur-voxels", &params.blur_sigma_voxels, &error) ||
      !args.Number("noise", &params.noise_sigma, &error) || !args.Number("seed", &seed, &error)) {
    std::fprintf(stderr, "coilsim-segment phantom: %s\n", error.c_str());
    return 2;
  }
  if (!(voxel_mm >= 0.05 && voxel_mm <= 2.0) || params.blur_sigma_voxels < 0.0 || params.noise_sigma < 0.0 ||
      seed < 0.0) {
    std::fprintf(stderr,
                 "coilsim-segment phantom: --voxel-mm must be in [0.05, 2], --blur-voxels, --noise and --seed >= 0\n");
    return 2;
  }
  params.voxel_m = 1e-3 * voxel_mm;
  params.seed = static_cast<std::uint64_t>(seed);

  const std::filesystem::path dir = args.String("out");
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  const PhantomShape shape = MakePhantomShape(kind);
  const NeckPlane neck = PhantomSacPlane(shape);
  const Volume volume = RenderPhantomVolume(shape, params);
  TriMesh wall;
  SacResult sac;
  if (!WriteVolumeMha((dir / "volume.mha").string(), volume, &error) ||
      !ExtractIsoSurface(SamplePhantomDistance(shape, 0.15e-3), {0.0, true, true}, &wall, &error) ||
      !WriteMesh((dir / "wall_exact.stl").string(), wall, 1e-3, &error) || !IsolateSac(wall, neck, 0.0, &sac, &error) ||
      !WriteMesh((dir / "sac_exact.stl").string(), sac.closed_sac, 1e-3, &error)) {
    std::fprintf(stderr, "coilsim-segment phantom: %s\n", error.c_str());
    return 1;
  }
  nlohmann::json j;
  j["kind"] = PhantomKindName(kind);
  j["voxel_mm"] = voxel_mm;
  j["blur_sigma_voxels"] = params.blur_sigma_voxels;
  j["noise_sigma"] = params.noise_sigma;
  j["seed"] = params.seed;
  j["background"] = params.background;
  j["lumen"] = params.lumen;
  j["threshold_midpoint"] = 0.5 * (params.background + params.lumen);
  j["neck_point_mm"] = {1e3 * neck.point_m.x(), 1e3 * neck.point_m.y(), 1e3 * neck.point_m.z()};
  j["neck_normal"] = {neck.normal.x(), neck.normal.y(), neck.normal.z()};
  j["seed_point_mm"] = {1e3 * shape.sac_center_m.x(), 1e3 * shape.sac_center_m.y(), 1e3 * shape.sac_center_m.z()};
  j["sac_volume_mm3_analytic"] = 1e9 * PhantomSacVolume(shape, neck, 0.04e-3);
  j["files"] = {{"volume", "volume.mha"}, {"wall", "wall_exact.stl"}, {"sac", "sac_exact.stl"}};
  std::ofstream(dir / "phantom.json") << j.dump(2) << "\n";
  std::printf("phantom %s: %d x %d x %d voxels of %.3g mm -> %s (volume.mha, wall_exact.stl, sac_exact.stl, "
              "phantom.json)\n",
              PhantomKindName(kind), volume.size[0], volume.size[1], volume.size[2], voxel_mm, dir.string().c_str());
  return 0;
}

}  // namespace coilsim::segmentation
