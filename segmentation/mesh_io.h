#pragma once
// Reading and writing wall meshes: STL (binary or ASCII), OBJ, PLY, VTP (VTK
// XML poly data), chosen by the file extension (case-insensitive).
//
// Files carry no units, so the caller states them: unit_m is the length of one
// file unit in metres (1e-3 for a file in mm, 1.0 for a file in m). Inside,
// everything is in m.
//
// Reading: polygons and strips are triangulated (vtkTriangleFilter); points at
// exactly the same position are merged (vtkCleanPolyData, tolerance 0), which
// welds the per-triangle vertices of STL files (and the per-corner copies some
// OBJ exporters make) into an indexed mesh; unused points and degenerate
// triangles are dropped; vertices, lines and non-finite coordinates are
// rejected / ignored as described at ReadMesh. The triangle order (and thus
// the orientation) is kept as in the file: check it with CheckMesh.
// Writing: binary STL and binary PLY store float32 (relative rounding 6e-8,
// 0.4 nm on a 6 mm coordinate); ASCII OBJ (17 significant digits) and binary
// VTP keep doubles.
//
// Users of this header do not see VTK: it is linked privately.
#include <string>

#include "segmentation/mesh.h"

class vtkPolyData;  // only for the two VTK-side helpers at the end

namespace coilsim::segmentation {

// Reads `path` into `out` (positions scaled by unit_m). Returns false, leaves
// `out` empty and sets `error` (which names the file) when the file is missing
// or empty, its extension is not one of the four, unit_m is not a positive
// finite number, VTK reports an error, or the content yields no triangle or a
// non-finite coordinate.
bool ReadMesh(const std::string& path, double unit_m, TriMesh* out, std::string* error);

// Writes `mesh` to `path` in file units (positions divided by unit_m). Returns
// false and sets `error` (naming the file) for an unknown extension, a bad
// unit, triangle indices out of range, or when the file cannot be written.
bool WriteMesh(const std::string& path, const TriMesh& mesh, double unit_m, std::string* error);

// --- For segmentation/ sources that already use VTK (declared with a forward
// declaration so that this header does not include VTK). ---

// The triangles of `polys` (cells with three distinct points; other cells are
// skipped) with positions scaled by unit_m, compacted to the referenced points.
// False (with a message) if there is no triangle or a non-finite coordinate.
bool PolyDataToTriMesh(vtkPolyData* polys, double unit_m, TriMesh* out, std::string* error);

}  // namespace coilsim::segmentation
