#pragma once
// The Embree devices of the process, one per ISA asked for. A device carries Embree's
// configuration, ISA selection and memory accounting; creating one per caster would repeat that
// set-up for nothing, and scenes built on one device can be traced from any thread. Each is
// created on first use (thread-safe) and lives until the process exits (never released, so no
// caster or static destructor can outlive it).
//
// The ISA ([reference] embree_isa) is passed to rtcNewDevice as "isa=NAME": "auto" lets Embree
// pick the best kernels this CPU runs (AVX-512 where there is, else AVX2, ...); a name forces that
// ISA's kernels, so that any machine can run the narrower paths (the packet emulation and the tie
// choices of each ISA). Embree accepts an unknown name silently (and falls back to SSE2), so the
// names are checked here; an ISA the CPU lacks is refused (RTC_ERROR_UNSUPPORTED_CPU).
#include <embree3/rtcore.h>

#include <string>
#include <string_view>
#include <vector>

namespace oqbench {

// "auto", then Embree 3's ISA names from the narrowest: "sse2", "sse4.2", "avx", "avx2", "avx512".
const std::vector<std::string>& embree_isa_names();
bool is_embree_isa_name(std::string_view isa);

// The widest ISA of embree_isa_names() this CPU supports (cpuid), e.g. "avx2": what "auto" picks.
std::string cpu_embree_isa();
// isa, or cpu_embree_isa() for "auto".
std::string resolved_embree_isa(std::string_view isa);
// Whether this CPU runs isa's kernels ("auto": always).
bool cpu_supports_embree_isa(std::string_view isa);

// The device of `isa`. Throws InputError for an unknown name or an ISA this CPU does not support
// (naming the CPU's best), std::runtime_error if Embree cannot create it.
RTCDevice embree_device(std::string_view isa = "auto");

// Whether `device` has native kernels for packets of `width` rays
// (RTC_DEVICE_PROPERTY_NATIVE_RAY4/8/16_SUPPORTED; width 1 is always native). A packet of a
// width without them is cast by Embree as several packets of the widest native width below it.
bool embree_native_width(RTCDevice device, int width);
// The packet width Embree's kernels really run for `width` on `device`: width itself where
// native, else the widest native width below it (16 on AVX2: 8; on SSE: 4).
int embree_kernel_width(RTCDevice device, int width);

// Throws std::runtime_error("Embree: <what>: <error>") when `device` has a pending error
// (reported by Embree's error callback since the last check).
void check_embree(RTCDevice device, const char* what);

}  // namespace oqbench
