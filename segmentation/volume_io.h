#pragma once
// Reading angiography volumes with their physical geometry (origin, spacing,
// direction), through VTK 9.1's readers, chosen by the file name:
//   .mha / .mhd        MetaImage      vtkMetaImageReader
//   .nrrd / .nhdr      NRRD           vtkNrrdReader
//   .nii / .nii.gz     NIfTI-1        vtkNIFTIImageReader (qform, else sform)
//   .vti               VTK XML image  vtkXMLImageDataReader
//   a directory        DICOM series   vtkDICOMImageReader, one file at a time
// Samples become float (one component; multi-component data is rejected).
// Positions are in the world frame W of volume.h (LPS, m); the files are read as mm.
//
// Where VTK 9.1 drops the orientation, one header field is read here (see
// volume_io.cc): MetaImage TransformMatrix, NRRD "space" / "space directions".
// For DICOM, VTK's folder reader gets the geometry wrong (origin 0, the
// PixelSpacing pair swapped, rows bottom-up, slices not sorted along their
// normal): the slices are read one by one and assembled here.
//
// Users of this header do not see VTK: it is linked privately.
#include <string>

#include "segmentation/volume.h"

namespace coilsim::segmentation {

struct VolumeReadOptions {
  // m; > 0 replaces the spacing of all three axes (for files that do not
  // record it, e.g. aneurism.vti stores 1 1 1); 0 keeps the file's spacing.
  double spacing_override_m = 0.0;
};

// Reads `path` into `out`. Returns false, leaves `out` empty and sets `error`
// (naming the file and the problem) when the path is missing, of an unknown
// kind, the reader reports an error, the header is inconsistent (e.g. a
// non-orthogonal direction, a non-positive spacing), the data is shorter than
// the header says, or the image is empty or has several components.
bool ReadVolume(const std::string& path, const VolumeReadOptions& options, Volume* out, std::string* error);

// Writes `volume` as MetaImage (.mha, zlib-compressed, float32; origin and
// spacing in mm, TransformMatrix when the direction is not the identity).
bool WriteVolumeMha(const std::string& path, const Volume& volume, std::string* error);

}  // namespace coilsim::segmentation
