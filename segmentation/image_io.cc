#include "segmentation/image_io.h"

#include <cstring>
#include <fstream>

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>

namespace coilsim::segmentation {

bool WritePngRgb(const std::string& path, int width, int height, const std::vector<uint8_t>& rgb, std::string* error) {
  if (width <= 0 || height <= 0 || rgb.size() != 3u * static_cast<size_t>(width) * static_cast<size_t>(height)) {
    *error = "PNG " + path + ": the image must be non-empty with 3 bytes per pixel";
    return false;
  }
  if (!std::ofstream(path, std::ios::binary)) {
    *error = "cannot write " + path;
    return false;
  }
  vtkNew<vtkImageData> image;
  image->SetDimensions(width, height, 1);
  image->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  auto* out = static_cast<uint8_t*>(image->GetScalarPointer());
  // VTK's row 0 is the bottom row.
  for (int j = 0; j < height; ++j) {
    std::memcpy(out + 3u * static_cast<size_t>(height - 1 - j) * width, rgb.data() + 3u * static_cast<size_t>(j) * width,
                3u * static_cast<size_t>(width));
  }
  vtkNew<vtkPNGWriter> writer;
  writer->SetFileName(path.c_str());
  writer->SetInputData(image);
  writer->Write();
  if (writer->GetErrorCode() != 0) {
    *error = "writing " + path + " failed";
    return false;
  }
  return true;
}

}  // namespace coilsim::segmentation
