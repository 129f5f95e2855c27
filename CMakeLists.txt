cmake_minimum_required(VERSION 3.25)
project(oqbench VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(OQ_BUILD_TESTS "Build the test suite" ON)
option(OQ_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(OQ_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only; see docs/reliability.md)" OFF)

# Warnings for our own code only (third-party headers come in as SYSTEM includes).
set(OQ_WARNINGS -Wall -Wextra -Wpedantic -Wno-missing-field-initializers)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  list(APPEND OQ_WARNINGS -Wshadow=local)
else()
  list(APPEND OQ_WARNINGS -Wshadow)
endif()
if(OQ_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(OQ_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "OQ_FUZZ needs clang (libFuzzer): configure with the asan preset")
  endif()
  # Coverage feedback for libFuzzer in all our code; only tests/fuzz links the fuzzer's main().
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# ---- dependencies: Debian's packages only --------------------------------------------
find_package(PkgConfig REQUIRED)
find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(glm REQUIRED)
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(LibLZMA REQUIRED)
find_package(Threads REQUIRED)
# OpenImageIO through pkg-config: Debian 12's CMake config of it names /usr/include/opencv4,
# which only exists with libopencv-dev installed.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_program(GLAD_EXECUTABLE glad REQUIRED DOC "glad 2 generator (Debian: python3-glad)")

include(cmake/OqLibrary.cmake)
include(cmake/Glad.cmake)
include(cmake/EmbedShaders.cmake)

# ---- libraries, one per folder ---------------------------------------------------------
# renderer/core: shared value types (scene model, rays, camera, the RayCaster interface)
oq_library(oq_core renderer/core
  PUBLIC glm::glm fmt::fmt)
# renderer/scene: OBJ/MTL loading and the procedural scenes
# Sanitized builds compile tinyobjloader from Debian's own header (the same version as its
# libtinyobjloader.so) so that ASan, UBSan and the fuzzer's coverage see inside the OBJ parser.
if(OQ_SANITIZE)
  set(OQ_TINYOBJ_IMPL ${CMAKE_BINARY_DIR}/generated/tinyobjloader_impl.cpp)
  file(CONFIGURE OUTPUT ${OQ_TINYOBJ_IMPL}
       CONTENT "#define TINYOBJLOADER_IMPLEMENTATION\n#include <tiny_obj_loader.h>\n")
  set(OQ_TINYOBJ_LIB)
else()
  set(OQ_TINYOBJ_LIB tinyobjloader::tinyobjloader)
endif()
oq_library(oq_scene renderer/scene
  PUBLIC oq_core
  PRIVATE ${OQ_TINYOBJ_LIB} LibLZMA::LibLZMA)
if(OQ_SANITIZE)
  target_sources(oq_scene PRIVATE ${OQ_TINYOBJ_IMPL})
endif()
# renderer/camera: camera paths and the Aila-Laine signature decoder
oq_library(oq_camera renderer/camera
  PUBLIC oq_core)
# renderer/shading: materials for ray tracing (mirror, transparency, IOR), Fresnel, Snell, Phong
oq_library(oq_shading renderer/shading
  PUBLIC oq_core)
# renderer/plan: the ray plan, which ray types, G-buffer channels and passes a scene needs
oq_library(oq_plan renderer/plan
  PUBLIC oq_core oq_shading)
# renderer/bvh: the SAH BVH shared by the ground truth and the OQ method
oq_library(oq_bvh renderer/bvh
  PUBLIC oq_core)
# renderer/whitted: the CPU Whitted ray tree (reflection, refraction, shadow rays) and its shading,
# on top of any RayCaster
oq_library(oq_whitted renderer/whitted
  PUBLIC oq_core oq_shading
  PRIVATE TBB::tbb)
# renderer/gl: headless contexts (EGL surfaceless / EGL device / OSMesa), loader, shader programs
oq_library(oq_gl renderer/gl
  PUBLIC oq_core oq_glad oq_shaders
  PRIVATE PkgConfig::OSMESA ${CMAKE_DL_LIBS})
# renderer/oq: the OQ method (OqMethod, its ray sets) and its subfolders: pairing/ (ScreenPatchHierarchy,
# QueryPairHierarchy, the four steps), passes/ (the GL pair passes), frame/ (the frame path)
oq_library(oq_method renderer/oq RECURSE
  PUBLIC oq_core oq_bvh oq_shading oq_gl oq_shaders)
# reference/gl_kernels: Aila and Laine's while-while traversal kernels in GLSL compute, on the GL
# device the OQ method runs on
oq_library(oq_gl_kernels reference/gl_kernels
  PUBLIC oq_core oq_bvh oq_gl)
# reference: Embree tracers, the bare Embree loop's kernel and the ground truth
oq_library(oq_reference reference
  PUBLIC oq_core oq_bvh
  PRIVATE embree TBB::tbb)
# evaluation: accuracy against the ground truth (hit, shadow and lit agreement, hit and shadow
# errors, RMSE/PSNR), the frame path's shadow accuracy, error images: functions of hits, rays and
# images, with no GL, Embree or OpenImageIO (bench/image_output writes the files)
oq_library(oq_evaluation evaluation
  PUBLIC oq_core oq_whitted)
# bench: configuration, run plan, frame loop, CSV/JSON output (everything but main())
oq_library(oq_bench bench
  EXCLUDE bench/main.cpp
  PUBLIC oq_core oq_scene oq_camera oq_shading oq_plan oq_whitted oq_reference oq_gl_kernels oq_method oq_evaluation
         tomlplusplus::tomlplusplus
  PRIVATE PkgConfig::OIIO nlohmann_json::nlohmann_json)
# bench/run: the run's parts (set-up, frame loop, ground truth, scoring, output), in oq_bench too
file(GLOB OQ_BENCH_RUN_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/bench/run/*.cpp)
target_sources(oq_bench PRIVATE ${OQ_BENCH_RUN_SOURCES})

# git revision and build facts, for run.json
add_custom_target(oq_build_info
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${CMAKE_BINARY_DIR}/generated/oq_build_info.hpp
          -DCOMPILER=${CMAKE_CXX_COMPILER_ID}-${CMAKE_CXX_COMPILER_VERSION} -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
          -P ${CMAKE_SOURCE_DIR}/cmake/BuildInfo.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/oq_build_info.hpp)
add_dependencies(oq_bench oq_build_info)
target_include_directories(oq_bench PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_compile_definitions(oq_bench PRIVATE OQ_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

add_executable(oqbench bench/main.cpp)
target_link_libraries(oqbench PRIVATE oq_bench CLI11::CLI11)
target_compile_options(oqbench PRIVATE ${OQ_WARNINGS})

if(OQ_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
