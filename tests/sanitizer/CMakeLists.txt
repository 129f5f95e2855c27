# Checks of the sanitized build itself (OQ_SANITIZE): that the LeakSanitizer suppressions of
# tests/lsan.supp still let a leak of our own through.
add_executable(leak_canary leak_canary.cpp)
target_link_libraries(leak_canary PRIVATE oq_gl)
target_compile_options(leak_canary PRIVATE ${OQ_WARNINGS})
add_test(NAME lsan_reports_our_leaks COMMAND leak_canary)
set_tests_properties(lsan_reports_our_leaks PROPERTIES
  ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_SOURCE_DIR}/tests/lsan.supp"
  PASS_REGULAR_EXPRESSION "Direct leak of 64 byte\\(s\\)[^\n]*\n[^\n]*\n[^\n]*main[^\n]*leak_canary.cpp"
  LABELS sanitizer)
