#pragma once
// The run's entry point moved to bench/run/run_benchmark.hpp; this name stays for the headers that
// include it (bench/run_resume.hpp).
#include "bench/run/run_benchmark.hpp"
