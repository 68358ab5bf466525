# Angiography volume -> wall mesh (issue 5), wall mesh files and analytic
# phantoms. No DDS. VTK (readers, writers, marching cubes) is linked PRIVATE:
# the public headers are Eigen-only, so users of the library (physics tests,
# server) never see VTK headers.
find_package(VTK 9 REQUIRED COMPONENTS
  CommonCore            # vtkCallbackCommand, vtkFloatArray, vtkPoints
  CommonDataModel       # vtkPolyData, vtkImageData, vtkCellArray
  CommonExecutionModel  # vtkAlgorithm, vtkExecutive
  FiltersCore           # vtkTriangleFilter, vtkCleanPolyData, vtkFlyingEdges3D, vtkQuadricDecimation
  IOGeometry            # vtkSTLReader/Writer, vtkOBJReader/Writer
  IOImage               # vtkPNGWriter, vtkMetaImageReader/Writer, vtkNrrdReader, vtkNIFTIImageReader, vtkDICOMImageReader
  IOPLY                 # vtkPLYReader/Writer
  IOXML)                # vtkXMLPolyDataReader/Writer, vtkXMLImageDataReader

add_library(coilsim_segmentation STATIC
  segmentation.cc
  mesh_check.cc
  mesh_io.cc
  phantom_mesh.cc
  image_io.cc
  volume_io.cc
  region.cc
  iso_surface.cc
  mesh_distance.cc
  image_filter.cc
  phantom_shape.cc
  phantom_volume.cc
  active_surface.cc
  sac.cc)
target_include_directories(coilsim_segmentation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(coilsim_segmentation
  PUBLIC Eigen3::Eigen
  PRIVATE coilsim_warnings
          VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel
          VTK::FiltersCore VTK::IOGeometry VTK::IOImage VTK::IOPLY VTK::IOXML)

add_executable(coilsim-segment coilsim_segment_main.cc run_command.cc phantom_command.cc)
target_link_libraries(coilsim-segment PRIVATE coilsim_segmentation coilsim_version coilsim_warnings
                      nlohmann_json::nlohmann_json)
