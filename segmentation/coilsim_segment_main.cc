// coilsim-segment: angiography volume -> aneurysm wall meshes.
#include <cstdio>
#include <string>

#include "coilsim/version.h"
#include "segmentation/active_surface.h"
#include "segmentation/commands.h"
#include "segmentation/segmentation.h"

namespace {

void PrintUsage(FILE* out) {
  const coilsim::segmentation::ActiveSurfaceParams a;
  std::fprintf(out,
               "coilsim-segment %s - angiography volume to aneurysm wall meshes (paper section 2)\n\n"
               "Usage:\n"
               "  coilsim-segment run --input VOLUME --out DIR [options]\n"
               "  coilsim-segment phantom --out DIR [--kind KIND] [options]\n"
               "  coilsim-segment --help | --version\n\n"
               "Pipeline stages (run):\n",
               coilsim::kVersion);
  for (const auto& stage : coilsim::segmentation::PipelineStages()) {
    std::fprintf(out, "  %-15s %s\n", stage.name, stage.description);
  }
  std::fprintf(out,
               "\nrun options (coordinates in mm in the volume's physical LPS space, as ITK reports it):\n"
               "  --input VOLUME        .mha/.mhd, .nrrd/.nhdr, .nii/.nii.gz, .vti, or a DICOM series folder\n"
               "  --out DIR             writes DIR/wall.stl (refined vessel wall, mm), DIR/sac.stl (closed sac:\n"
               "                        wall + neck cap), DIR/sac_wall.stl (open sac wall, for CESR) and\n"
               "                        DIR/morphology.json (sac_volume_mm3, wall_area_mm2, neck_diameter_mm,\n"
               "                        dome_height_mm, max_width_mm, aspect_ratio, neck contour, wall checks,\n"
               "                        timings); without a neck plane only wall.stl and morphology.json\n"
               "  --format F            mesh files as stl (default), obj, ply or vtp (wall.F, sac.F, sac_wall.F)\n"
               "  --spacing-mm S        voxel size for volumes that do not record it (e.g. aneurism.vti)\n"
               "  --crop i0,j0,k0,i1,j1,k1  keep this voxel index box (corners included)\n"
               "  --threshold T         intensity threshold of the lumen (default: Otsu's threshold)\n"
               "  --seed x,y,z          a point in the lumen: keep the 6-connected region there (default: largest)\n"
               "  --refine on|off       run the active surface (default on)\n"
               "  --lambda L            weight of the image term (default %.3g)\n"
               "  --step S              descent step in (0, 1] (default %.3g)\n"
               "  --iterations N        sweeps over the vertices (default %d)\n"
               "  --smoothing-voxels G  Gaussian smoothing of the image for its gradient (default %.3g voxel)\n"
               "  --neck-point x,y,z --neck-normal x,y,z   neck plane, the normal pointing into the sac\n"
               "  --neck-p1 x,y,z --neck-p2 x,y,z --neck-p3 x,y,z   neck plane through three points,\n"
               "                        counter-clockwise seen from the sac\n"
               "  --sac-radius-mm R     the sac is also clipped to the ball of radius R around the neck point\n"
               "                        (default 10; 0: no ball): vessels leaving or touching the sac are cut\n"
               "                        on the sphere and capped; the plane must cross the ostium, not the vessel\n"
               "\nphantom options:\n"
               "  --out DIR             writes DIR/volume.mha (float, mm), DIR/wall_exact.stl, DIR/sac_exact.stl\n"
               "                        (the analytic surfaces) and DIR/phantom.json (neck plane, seed point,\n"
               "                        analytic sac volume)\n"
               "  --kind KIND           sidewall (default), lobulated, ellipsoidal, wide-neck\n"
               "  --voxel-mm H          voxel size (default 0.3)\n"
               "  --blur-voxels B       Gaussian PSF sigma (default 0.5 voxel)\n"
               "  --noise N             noise sigma in intensity units, lumen 200 on background 20 (default 4)\n"
               "  --seed K              noise seed (default 1)\n"
               "\nExit status: 0 done, 1 a stage failed (message on stderr), 2 bad command line.\n",
               a.lambda, a.step, a.iterations, a.smoothing_sigma_voxels);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    PrintUsage(stderr);
    return 2;
  }
  const std::string command = argv[1];
  if (command == "--help" || command == "-h") {
    PrintUsage(stdout);
    return 0;
  }
  if (command == "--version") {
    std::printf("coilsim-segment %s\n", coilsim::kVersion);
    return 0;
  }
  if (command == "run") return coilsim::segmentation::RunCommand(argc, argv);
  if (command == "phantom") return coilsim::segmentation::PhantomCommand(argc, argv);
  std::fprintf(stderr, "coilsim-segment: unknown command '%s' (see coilsim-segment --help)\n", command.c_str());
  return 2;
}
