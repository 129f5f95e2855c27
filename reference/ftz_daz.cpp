#include "reference/ftz_daz.hpp"

#include <pmmintrin.h>
#include <xmmintrin.h>

namespace oqbench {

namespace {
constexpr unsigned int kFtzDaz = _MM_FLUSH_ZERO_ON | _MM_DENORMALS_ZERO_ON;
}  // namespace

bool ftz_daz_enabled() { return (_mm_getcsr() & kFtzDaz) == kFtzDaz; }

FtzDazScope::FtzDazScope() : saved_(_mm_getcsr()) { _mm_setcsr(saved_ | kFtzDaz); }
FtzDazScope::~FtzDazScope() { _mm_setcsr(saved_); }

}  // namespace oqbench
