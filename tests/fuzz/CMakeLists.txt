# Fuzz targets (see docs/reliability.md): each <target>_fuzzer.cpp defines LLVMFuzzerTestOneInput.
# - Every build makes replay_<target>, which runs the committed corpus (corpus/<target>, crash
#   inputs included once fixed) through the target: CTest test fuzz_corpus_<target>.
# - With OQ_FUZZ (clang only), fuzz_<target> is the libFuzzer binary that scripts/fuzz.sh runs.
set(OQ_FUZZ_TARGETS obj config signature)
set(OQ_FUZZ_LIBS_obj oq_scene oq_bvh)
set(OQ_FUZZ_LIBS_config oq_bench)
set(OQ_FUZZ_LIBS_signature oq_camera)

add_library(oq_fuzz_support STATIC fuzz_support.cpp)
target_include_directories(oq_fuzz_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(oq_fuzz_support PUBLIC glm::glm)
target_compile_options(oq_fuzz_support PRIVATE ${OQ_WARNINGS})

foreach(t IN LISTS OQ_FUZZ_TARGETS)
  add_executable(replay_${t} replay_main.cpp ${t}_fuzzer.cpp)
  target_link_libraries(replay_${t} PRIVATE oq_fuzz_support ${OQ_FUZZ_LIBS_${t}})
  target_compile_options(replay_${t} PRIVATE ${OQ_WARNINGS})
  add_test(NAME fuzz_corpus_${t} COMMAND replay_${t} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
  set_tests_properties(fuzz_corpus_${t} PROPERTIES LABELS fuzz)
  if(OQ_FUZZ)
    add_executable(fuzz_${t} ${t}_fuzzer.cpp)
    target_link_libraries(fuzz_${t} PRIVATE oq_fuzz_support ${OQ_FUZZ_LIBS_${t}})
    target_compile_options(fuzz_${t} PRIVATE ${OQ_WARNINGS})
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  endif()
endforeach()
