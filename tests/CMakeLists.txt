find_package(GTest REQUIRED)
include(GoogleTest)
# One test executable per area (tests/<area>/*.cpp -> test_<area>), so that a broken area
# does not hide the others.
set(OQ_TEST_AREAS core scene camera shading bvh reference gl gl_kernels whitted oq evaluation bench)
# Each area links its own library and what its tests use beside it (a BVH test needs no GL, Embree
# or OIIO); only the bench's own tests link the bench. The Whitted and OQ tests compare with truth
# (oq_reference) through the evaluation's metrics; the Whitted tests also cast with the OQ method.
set(OQ_TEST_LIBS_core oq_core)
set(OQ_TEST_LIBS_scene oq_scene)
set(OQ_TEST_LIBS_camera oq_camera)
set(OQ_TEST_LIBS_shading oq_shading oq_scene)
set(OQ_TEST_LIBS_bvh oq_bvh oq_scene)
set(OQ_TEST_LIBS_reference oq_reference oq_scene)
set(OQ_TEST_LIBS_gl oq_gl)
set(OQ_TEST_LIBS_whitted oq_whitted oq_reference oq_evaluation oq_method oq_scene)
set(OQ_TEST_LIBS_oq oq_method oq_reference oq_evaluation oq_whitted oq_scene)
set(OQ_TEST_LIBS_evaluation oq_evaluation)
# The GL kernels' tests share the OQ tests' helpers (tests/oq/oq_test_support.hpp) against truth.
set(OQ_TEST_LIBS_gl_kernels oq_gl_kernels oq_method oq_reference oq_evaluation oq_whitted oq_scene)
set(OQ_TEST_LIBS_bench oq_bench)
foreach(area IN LISTS OQ_TEST_AREAS)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/*.cpp)
  if(NOT srcs)
    continue()
  endif()
  add_executable(test_${area} ${srcs})
  target_link_libraries(test_${area} PRIVATE ${OQ_TEST_LIBS_${area}} GTest::gtest_main)
  target_include_directories(test_${area} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(test_${area} PRIVATE ${OQ_WARNINGS})
  target_compile_definitions(test_${area} PRIVATE
    OQ_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    OQ_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    OQ_SHARED_SCENES_DIR="${CMAKE_SOURCE_DIR}/../shared/scenes")
  gtest_discover_tests(test_${area} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${area})
endforeach()
add_subdirectory(fuzz)
if(OQ_SANITIZE)
  add_subdirectory(sanitizer)
endif()
