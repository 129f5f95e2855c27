// Fuzz target "signature": the Aila-Laine camera signature decoder
// (renderer/camera/aila_laine_signature). Input: the signature text.
// What must hold: either an oqbench::InputError, or a view with finite values and unit directions
// that the encoder writes back into a signature decoding to the same view (positions and scalars
// bit for bit, directions within 1e-6: the decoder normalises them).
#include "fuzz/fuzz_support.hpp"
#include "renderer/camera/aila_laine_signature.hpp"
#include "renderer/core/errors.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string_view>

namespace {

void require(bool ok, const char* what) { oqbench::fuzz::require(ok, "signature", what); }

using oqbench::fuzz::finite;
bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same_bits(const glm::vec3& a, const glm::vec3& b) {
  return same_bits(a.x, b.x) && same_bits(a.y, b.y) && same_bits(a.z, b.z);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  oqbench::AilaLaineView v;
  try {
    v = oqbench::decode_aila_laine_signature(input);
  } catch (const oqbench::InputError&) {
    return 0;
  }
  require(finite(v.position) && finite(v.forward) && finite(v.up), "finite vectors");
  require(std::isfinite(v.speed) && std::isfinite(v.fov) && std::isfinite(v.near) && std::isfinite(v.far),
          "finite scalars");
  require(std::abs(glm::length(v.forward) - 1.f) < 1e-5f && std::abs(glm::length(v.up) - 1.f) < 1e-5f,
          "unit directions");
  const oqbench::AilaLaineView w = oqbench::decode_aila_laine_signature(oqbench::encode_aila_laine_signature(v));
  require(same_bits(w.position, v.position), "the position round-trips bit for bit");
  require(same_bits(w.speed, v.speed) && same_bits(w.fov, v.fov) && same_bits(w.near, v.near) &&
              same_bits(w.far, v.far) && w.keep_aligned == v.keep_aligned,
          "the scalars round-trip bit for bit");
  require(glm::length(w.forward - v.forward) < 1e-6f && glm::length(w.up - v.up) < 1e-6f,
          "the directions round-trip within 1e-6");
  return 0;
}
