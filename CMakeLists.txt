cmake_minimum_required(VERSION 3.22)
# C is needed: PCL's config pulls VTK, whose VTK::mpi target needs MPI::MPI_C (Debian 12).
project(texgrid VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(TEXGRID_BUILD_TESTS "Build the GoogleTest suite" ON)
option(TEXGRID_BUILD_BENCH "Build the benchmarks (bench/) and the accuracy experiments (experiments/)" ON)
option(TEXGRID_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(TEXGRID_FUZZ "Build the libFuzzer targets (clang; implies ASan + UBSan) instead of tests and benchmarks" OFF)
set(TEXGRID_SHARED_DATA "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder of real sensor data recorded by others; tests that need it skip when it is absent")

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake"
     "/usr/lib/x86_64-linux-gnu/cmake/OpenVDB")
include(TexgridWarnings)

# --- dependencies (all Debian 12 packages, installed by scripts/install_deps.sh) ---
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# PCL first: VTK's FindTBB (pulled in by PCL) breaks if TBB's targets already exist.
find_package(MPI REQUIRED COMPONENTS C)
find_package(PCL 1.12 REQUIRED COMPONENTS common io filters registration kdtree search features)
find_package(TBB REQUIRED)
find_package(OpenVDB REQUIRED)
find_package(octomap REQUIRED)
find_package(embree 3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs photo features2d)
find_package(assimp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(pugixml REQUIRED)  # the E57 XML section

if(TEXGRID_SANITIZE OR TEXGRID_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(TEXGRID_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "TEXGRID_FUZZ needs clang (CXX=clang++; Debian's clang + libclang-rt-14-dev)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link -g)
  set(TEXGRID_BUILD_TESTS OFF)
  set(TEXGRID_BUILD_BENCH OFF)
endif()

# three.js for the report's 3D view: installed from the npm registry by scripts/install_deps.sh and
# vendored into the build, never fetched at run time.
set(TEXGRID_VENDOR_DIR "${CMAKE_BINARY_DIR}/vendor/three")
set(_three "${CMAKE_CURRENT_SOURCE_DIR}/third_party/npm/node_modules/three")
if(EXISTS "${_three}/build/three.min.js")
  configure_file("${_three}/build/three.min.js" "${TEXGRID_VENDOR_DIR}/three.min.js" COPYONLY)
  configure_file("${_three}/examples/js/loaders/GLTFLoader.js" "${TEXGRID_VENDOR_DIR}/GLTFLoader.js" COPYONLY)
  configure_file("${_three}/examples/js/controls/OrbitControls.js" "${TEXGRID_VENDOR_DIR}/OrbitControls.js" COPYONLY)
else()
  message(WARNING "three.js not found in third_party/npm (run scripts/install_deps.sh): report.html will have no 3D view")
endif()

# Dependencies point one way: cli -> pipeline/localize/sim -> render -> formats.
add_subdirectory(formats)
add_subdirectory(render)
add_subdirectory(pipeline)
if((TEXGRID_SANITIZE OR TEXGRID_FUZZ) AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  # OpenVDB's trees reach into oneTBB headers that clang's UBSan flags (cmake/sanitizer_ignorelist.txt).
  target_compile_options(texgrid_grid PRIVATE "-fsanitize-ignorelist=${CMAKE_CURRENT_SOURCE_DIR}/cmake/sanitizer_ignorelist.txt")
endif()
add_subdirectory(localize)
add_subdirectory(sim)
add_subdirectory(cli)

if(TEXGRID_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(TEXGRID_BUILD_TESTS OR TEXGRID_BUILD_BENCH)
  add_subdirectory(tests/testing)  # texgrid_testing: fixtures shared by tests, benchmarks and experiments
endif()
if(TEXGRID_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TEXGRID_BUILD_BENCH)
  add_subdirectory(bench)        # throughput, side by side with the peers
  add_subdirectory(experiments)  # accuracy: the papers' figures and the targets (experiments/README.md)
endif()
