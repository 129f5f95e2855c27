// A program that leaks on purpose, in our own code, while a GL context (OSMesa) is live, for the
// sanitized builds only: CTest test lsan_reports_our_leaks passes when LeakSanitizer, with the
// committed suppressions (tests/lsan.supp) in force, still reports this leak and names this file.
// It fails if the suppressions were ever widened enough to hide leaks of ours.
#include "renderer/gl/gl_context.hpp"

#include <cstdio>

namespace {
int* leak_canary_block = nullptr;
}

int main() {
  oqbench::GlContext context("osmesa");
  leak_canary_block = new int[16]{};
  std::printf("leak_canary: %d\n", leak_canary_block[0]);
  leak_canary_block = nullptr;  // the only pointer to it is gone: a leak
  return 0;
}
