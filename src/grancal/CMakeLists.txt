# The grancal library. Each folder is a module (see docs/ARCHITECTURE.md); each module is
# compiled as its own archive so that a module and its tests build without the others,
# and `grancal::grancal` is the whole library.
#
#   grancal_module(NAME DEPS...)  globs NAME/*.cpp; a module without .cpp is header-only.
function(grancal_module name)
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  if(srcs)
    add_library(grancal_${name} STATIC ${srcs})
    target_link_libraries(grancal_${name} PUBLIC grancal_options ${ARGN})
  else()
    add_library(grancal_${name} INTERFACE)
    target_link_libraries(grancal_${name} INTERFACE grancal_options ${ARGN})
  endif()
  set_property(GLOBAL APPEND PROPERTY GRANCAL_MODULES ${name})
endfunction()

grancal_module(core        fmt::fmt)
# engine
grancal_module(model       grancal_core grancal_mesh)  # mesh walls: their query and motion
grancal_module(particles   grancal_core)
grancal_module(contact     grancal_model)
grancal_module(neighbor    grancal_particles grancal_contact OpenMP::OpenMP_CXX)
grancal_module(mesh        grancal_core)
grancal_module(integrate   grancal_particles grancal_model OpenMP::OpenMP_CXX)
grancal_module(sim         grancal_neighbor grancal_contact grancal_integrate grancal_mesh OpenMP::OpenMP_CXX)
grancal_module(probe       grancal_sim)
grancal_module(benchmark   grancal_sim)
# input, output and measurement
grancal_module(spec        grancal_core tomlplusplus::tomlplusplus)
grancal_module(io          grancal_core nlohmann_json::nlohmann_json PNG::PNG ZLIB::ZLIB)
grancal_module(analysis    grancal_io)
# photographs and videos of a real drum: circle, bed, surface, handed to analysis/'s angle
grancal_module(photo       grancal_analysis grancal_opencv nlohmann_json::nlohmann_json)
# the rotating-drum experiment: case -> model, fill, run control, outputs
grancal_module(drum        grancal_spec grancal_sim grancal_analysis grancal_io nlohmann_json::nlohmann_json)
# calibration: the mathematics, then the campaign machinery around it
grancal_module(calibration grancal_core Eigen3::Eigen NLopt::nlopt nlohmann_json::nlohmann_json)
grancal_module(campaign    grancal_calibration grancal_spec grancal_photo SQLite::SQLite3 MPI::MPI_CXX nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus)
# reports: one self-contained HTML page per run folder and per campaign folder, with the
# plotting library (Vega, Vega-Lite, vega-embed from node_modules/) inlined (docs/REPORTS.md)
grancal_module(report      grancal_campaign grancal_io nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus)
include(${PROJECT_SOURCE_DIR}/cmake/report_assets.cmake)
grancal_report_assets(grancal_report)

get_property(modules GLOBAL PROPERTY GRANCAL_MODULES)
add_library(grancal INTERFACE)
foreach(m IN LISTS modules)
  target_link_libraries(grancal INTERFACE grancal_${m})
endforeach()
add_library(grancal::grancal ALIAS grancal)
