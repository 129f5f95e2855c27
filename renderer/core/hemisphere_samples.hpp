#pragma once
// The sampled directions of Aila and Laine's ambient-occlusion and diffuse rays (their framework's
// ray generation, rayGenAOKernel): sample i of a pixel is point i + 1 of the Halton (2, 3)
// sequence, warped to the cosine-weighted hemisphere around the surface's geometric normal
// (flipped towards the viewer), in a tangent frame rotated about the normal by an angle that a
// hash of (seed, pixel) picks. The rotation decorrelates neighbouring pixels (without it a patch's
// rays on a plane are parallel, sample by sample, at the cost of structured noise).
//
// A pure function of (normal, sample, seed, pixel): computed in double precision with the C++
// library's cos/sin and integer arithmetic, rounded to float once, so the same arguments give the
// same rays on every machine. The hash is splitmix64's finalizer (Steele, Lea and Flood, 2014;
// public domain): the framework's Jenkins mix would do as well; any fixed 64-bit mix is the same
// idea, and this one is one expression.
#include <glm/glm.hpp>

#include <cstdint>

namespace oqbench {

// The radical inverse of i in `base` (van der Corput): digits of i mirrored about the point, in
// [0, 1). radical_inverse(1, 2) = 0.5, (2, 2) = 0.25, (1, 3) = 1/3.
double radical_inverse(std::uint64_t i, std::uint32_t base);

// Sample `sample` (0, 1, ...) of a pixel on the unit square: Halton (2, 3) point sample + 1, as in
// the framework (point 0 is the corner (0, 0)).
glm::dvec2 halton23(int sample);

// A 64-bit mix of (seed, pixel): the same on every machine.
std::uint64_t pixel_hash(std::uint64_t seed, std::uint64_t pixel);

// The pixel's rotation about the normal, in [0, 2 pi): 2 pi * (the hash's top 32 bits) / 2^32.
double pixel_rotation(std::uint64_t seed, std::uint64_t pixel);

// The cosine-weighted hemisphere around +z from a point u of the unit square (Malley's method: a
// point of the unit disc, r = sqrt(u.x) at angle 2 pi u.y, lifted to z = sqrt(1 - r^2)).
glm::dvec3 cosine_hemisphere(glm::dvec2 u);

// An orthonormal frame (t0, t1, n) about the unit normal n: t0 perpendicular to n from its two
// largest components (the framework's choice), then both tangents turned by `angle` about n.
struct TangentFrame {
  glm::dvec3 t0, t1, n;
};
TangentFrame tangent_frame(const glm::dvec3& n, double angle);

// How a pixel's samples are drawn.
struct SampleSpec {
  std::uint64_t seed = 1;
  bool rotate = true;  // [render] sample_rotation: the per-pixel rotation (false: angle 0 everywhere)
};

// The unit direction of sample `sample` of `pixel` about the unit normal `n` (already facing the
// side the rays leave): always in n's open hemisphere.
glm::vec3 sampled_direction(const glm::vec3& n, int sample, std::uint64_t pixel, const SampleSpec& spec);

}  // namespace oqbench
