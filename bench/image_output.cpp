#include "bench/image_output.hpp"

#include "bench/failpoint.hpp"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace oqbench {

namespace {
// Written to a temporary file of the same type and renamed over `file`, so a killed run leaves a
// whole image or none.
void write_one(const std::filesystem::path& file, const OIIO::ImageSpec& spec, const void* data) {
  const std::filesystem::path tmp = file.parent_path() / (file.stem().string() + ".tmp" + file.extension().string());
  auto out = OIIO::ImageOutput::create(tmp.string());
  if (!out || !out->open(tmp.string(), spec) || !out->write_image(spec.format, data) || !out->close())
    throw std::runtime_error("cannot write image " + file.string() + ": " + OIIO::geterror());
  failpoint("image");
  std::filesystem::rename(tmp, file);
}
float to_srgb(float c) {
  c = std::clamp(c, 0.f, 1.f);
  return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.f / 2.4f) - 0.055f;
}
}  // namespace

void write_image(const RgbImage& image, const std::filesystem::path& base) {
  std::vector<std::uint8_t> srgb(image.pixels.size() * 3);
  for (std::size_t i = 0; i < image.pixels.size(); ++i)
    for (int c = 0; c < 3; ++c)
      srgb[3 * i + std::size_t(c)] = std::uint8_t(std::lround(255.f * to_srgb(image.pixels[i][c])));
  write_one(std::filesystem::path(base.string() + ".png"),
            OIIO::ImageSpec(image.width, image.height, 3, OIIO::TypeDesc::UINT8), srgb.data());
  write_one(std::filesystem::path(base.string() + ".exr"),
            OIIO::ImageSpec(image.width, image.height, 3, OIIO::TypeDesc::FLOAT), image.pixels.data());
}

RgbImage resample_image(const RgbImage& image, int width, int height, Reconstruction how) {
  if (image.width == width && image.height == height) return image;
  const OIIO::ImageSpec in_spec(image.width, image.height, 3, OIIO::TypeDesc::FLOAT);
  OIIO::ImageBuf src(in_spec, const_cast<glm::vec3*>(image.pixels.data()));  // wraps, read only here
  OIIO::ImageBuf dst(OIIO::ImageSpec(width, height, 3, OIIO::TypeDesc::FLOAT));
  if (!OIIO::ImageBufAlgo::resample(dst, src, how == Reconstruction::Bilinear))
    throw std::runtime_error("resampling an image failed: " + dst.geterror());
  RgbImage out;
  out.width = width;
  out.height = height;
  out.pixels.resize(std::size_t(width) * std::size_t(height));
  dst.get_pixels(OIIO::ROI(0, width, 0, height, 0, 1, 0, 3), OIIO::TypeDesc::FLOAT, out.pixels.data());
  return out;
}

}  // namespace oqbench
