cmake_minimum_required(VERSION 3.25)
project(grancal VERSION 0.1.0 DESCRIPTION "DEM engine and friction calibration for granular materials" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GRANCAL_WERROR "Treat compiler warnings as errors" OFF)
option(GRANCAL_NATIVE "Optimise for the build machine's CPU (-march=native)" ON)
option(GRANCAL_BUILD_TESTS "Build the GoogleTest suite" ON)

# Every dependency is a Debian 12 package (see run.sh / test.sh for the list).
find_package(OpenMP REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(NLopt REQUIRED)
find_package(MPI REQUIRED COMPONENTS CXX)
find_package(SQLite3 REQUIRED)
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)
find_package(Threads REQUIRED)
# OpenCV for the photo module, from Debian's narrow per-module packages (libopencv-core-dev,
# -imgproc-dev, -imgcodecs-dev, -videoio-dev; docs/PHOTOS.md says why not libopencv-dev).
# Those ship headers and libraries but no OpenCVConfig.cmake, so the four libraries are
# found here and gathered into one imported target.
find_path(OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
add_library(grancal_opencv INTERFACE)
foreach(m core imgproc imgcodecs videoio)
  find_library(OPENCV_${m}_LIBRARY opencv_${m} REQUIRED)
  target_link_libraries(grancal_opencv INTERFACE ${OPENCV_${m}_LIBRARY})
endforeach()
target_include_directories(grancal_opencv SYSTEM INTERFACE ${OPENCV_INCLUDE_DIR})

# Compile options shared by every grancal target.
add_library(grancal_options INTERFACE)
target_compile_options(grancal_options INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual)
# sqrt and friends without errno: the contact loop inlines them (no library call, no branch)
target_compile_options(grancal_options INTERFACE -fno-math-errno)
if(GRANCAL_WERROR)
  target_compile_options(grancal_options INTERFACE -Werror)
endif()
if(GRANCAL_NATIVE)
  target_compile_options(grancal_options INTERFACE -march=native)
endif()
target_compile_definitions(grancal_options INTERFACE GRANCAL_VERSION="${PROJECT_VERSION}")
target_include_directories(grancal_options INTERFACE ${PROJECT_SOURCE_DIR}/src)

add_subdirectory(src/grancal)
add_subdirectory(apps/grancal)
add_subdirectory(bench)
if(GRANCAL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
