#pragma once
// Image files: 8-bit RGB pictures written as PNG (VTK's vtkPNGWriter, kept
// out of this header). Used for the simulated fluoroscopic view
// (server/metrics_report.h).
#include <cstdint>
#include <string>
#include <vector>

namespace coilsim::segmentation {

// Writes a width x height RGB image, rows from the top, 3 bytes per pixel
// (rgb.size() == 3 width height), as a PNG file; false with a message on failure.
bool WritePngRgb(const std::string& path, int width, int height, const std::vector<uint8_t>& rgb, std::string* error);

}  // namespace coilsim::segmentation
