#include "renderer/camera/aila_laine_signature.hpp"

#include "renderer/core/errors.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

namespace oqbench {

namespace {

constexpr int kFaceAxisMask = 3;
constexpr int kFaceNegative = 4;
constexpr int kFaceAligned = 8;

class Reader {
 public:
  Reader(std::string_view text, std::size_t pos) : text_(text), pos_(pos) {}
  std::size_t pos() const { return pos_; }

  int digit(std::string_view field) {
    if (pos_ >= end_)
      fail(
          fmt::format("ends after {} characters, inside {} (a signature has 10 fields: position.x/y/z, "
                      "forward, up, speed, fov, near, far, keepAligned)",
                      pos_, field));
    const char c = text_[pos_];
    int v = -1;
    if (c >= '/' && c <= ':')
      v = c - '/';
    else if (c >= 'A' && c <= 'Z')
      v = c - 'A' + 12;
    else if (c >= 'a' && c <= 'z')
      v = c - 'a' + 38;
    if (v < 0)
      fail(fmt::format("invalid character {} at position {} (in {}); digits are / 0-9 : A-Z a-z", shown(c), pos_ + 1,
                       field));
    ++pos_;
    return v;
  }

  float scalar(std::string_view field) {
    std::uint32_t bits = 0;
    for (int i = 0; i < 6; ++i) {
      const int d = digit(field);
      if (i == 5 && d > 3)
        fail(
            fmt::format("character '{}' at position {} (in {}) is out of range: the last digit of a float holds 2 bits "
                        "('/', '0', '1' or '2')",
                        text_[pos_ - 1], pos_, field));
      bits |= std::uint32_t(d) << (6 * i);
    }
    const float f = std::bit_cast<float>(bits);
    if (!std::isfinite(f)) fail(fmt::format("{} (positions {}-{}) is not a finite number", field, pos_ - 5, pos_));
    return f;
  }

  glm::vec3 direction(std::string_view field) {
    const int face = digit(field);
    if ((face & kFaceAxisMask) == 3 || face >= 16)
      fail(fmt::format("character '{}' at position {} is not a valid face of {} (axis 0-2, +4 negative, +8 aligned)",
                       text_[pos_ - 1], pos_, field));
    glm::dvec3 tuv(face & kFaceNegative ? -1.0 : 1.0, 0.0, 0.0);
    if (!(face & kFaceAligned)) {
      tuv.y = scalar(field);
      tuv.z = scalar(field);
    }
    tuv = glm::normalize(tuv);
    switch (face & kFaceAxisMask) {
      case 0: return glm::vec3(tuv);
      case 1: return glm::vec3(float(tuv.z), float(tuv.x), float(tuv.y));
      default: return glm::vec3(float(tuv.y), float(tuv.z), float(tuv.x));
    }
  }

  [[noreturn]] void fail(const std::string& what) const { throw InputError("Aila-Laine signature: " + what); }

 private:
  static std::string shown(char c) {
    if (c >= 0x21 && c <= 0x7e) return fmt::format("'{}'", c);
    return fmt::format("0x{:02x}", static_cast<unsigned char>(c));
  }
  std::string_view text_;
  std::size_t pos_;
  std::size_t end_ = text_.size();
};

bool blank(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

void put_digit(std::string& out, unsigned v) {
  out += char(v < 12 ? '/' + v : v < 38 ? 'A' + (v - 12) : 'a' + (v - 38));
}

void put_float(std::string& out, float f) {
  const std::uint32_t bits = std::bit_cast<std::uint32_t>(f);
  for (int i = 0; i < 32; i += 6) put_digit(out, (bits >> i) & 0x3Fu);
}

void put_direction(std::string& out, const glm::vec3& v) {
  const glm::vec3 a = glm::abs(v);
  const int axis = a.x >= std::max(a.y, a.z) ? 0 : (a.y >= a.z ? 1 : 2);
  const glm::vec3 tuv = axis == 0 ? v : axis == 1 ? glm::vec3(v.y, v.z, v.x) : glm::vec3(v.z, v.x, v.y);
  const unsigned face = unsigned(axis) | (tuv.x >= 0.f ? 0u : unsigned(kFaceNegative));
  if (tuv.y == 0.f && tuv.z == 0.f) {
    put_digit(out, face | unsigned(kFaceAligned));
    return;
  }
  put_digit(out, face);
  put_float(out, tuv.y / std::abs(tuv.x));
  put_float(out, tuv.z / std::abs(tuv.x));
}

}  // namespace

AilaLaineView decode_aila_laine_signature(std::string_view s) {
  std::size_t begin = 0;
  while (begin < s.size() && blank(s[begin])) ++begin;
  if (begin < s.size() && s[begin] == '"') ++begin;
  std::size_t end = s.size();
  while (end > begin && blank(s[end - 1])) --end;
  if (end > begin && s[end - 1] == ',') --end;
  if (end > begin && s[end - 1] == '"') --end;
  if (begin == end) throw InputError("Aila-Laine signature: empty");

  Reader r(s.substr(0, end), begin);
  AilaLaineView v;
  v.position.x = r.scalar("position.x");
  v.position.y = r.scalar("position.y");
  v.position.z = r.scalar("position.z");
  v.forward = r.direction("forward");
  v.up = r.direction("up");
  v.speed = r.scalar("speed");
  v.fov = r.scalar("fov");
  v.near = r.scalar("near");
  v.far = r.scalar("far");
  v.keep_aligned = r.digit("keepAligned") != 0;
  if (r.pos() != end)
    r.fail(fmt::format("unexpected character '{}' at position {}: the signature ended at position {}", s[r.pos()],
                       r.pos() + 1, r.pos()));
  return v;
}

std::string encode_aila_laine_signature(const AilaLaineView& v) {
  std::string out;
  put_float(out, v.position.x);
  put_float(out, v.position.y);
  put_float(out, v.position.z);
  put_direction(out, v.forward);
  put_direction(out, v.up);
  put_float(out, v.speed);
  put_float(out, v.fov);
  put_float(out, v.near);
  put_float(out, v.far);
  put_digit(out, v.keep_aligned ? 1u : 0u);
  return out;
}

}  // namespace oqbench
