#pragma once
// Turns a case's wall spec into the simulation's wall: a built-in phantom
// (segmentation/phantom_mesh.h) or a mesh file (segmentation/mesh_io.h),
// then the physics WallModel (BVH, compliance). The edge where meshes from
// files meet the physics.
#include <string>

#include "server/case_file.h"

namespace coilsim::server {

// Fills c->wall_mesh and c->model.wall (null for free space); for a sidewall
// phantom without a neck in the case, sets c->neck from the phantom.
bool BuildWall(bool neck_given, Case* c, std::string* error);

}  // namespace coilsim::server
