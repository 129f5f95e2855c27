find_package(GTest REQUIRED)
include(GoogleTest)
# One test executable per area (tests/<area>/*.cpp -> test_<area>), so that a broken area
# does not hide the others.
set(OQ_TEST_AREAS core scene camera shading bvh reference gl oq bench)
foreach(area IN LISTS OQ_TEST_AREAS)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/*.cpp)
  if(NOT srcs)
    continue()
  endif()
  add_executable(test_${area} ${srcs})
  target_link_libraries(test_${area} PRIVATE oq_bench GTest::gtest_main)
  target_include_directories(test_${area} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(test_${area} PRIVATE ${OQ_WARNINGS})
  target_compile_definitions(test_${area} PRIVATE
    OQ_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    OQ_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    OQ_SHARED_SCENES_DIR="${CMAKE_SOURCE_DIR}/../shared/scenes")
  gtest_discover_tests(test_${area} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${area})
endforeach()
