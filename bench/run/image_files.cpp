#include "bench/run/image_files.hpp"

#include "bench/image_output.hpp"
#include "bench/path_name.hpp"
#include "renderer/core/errors.hpp"

#include <fmt/format.h>

namespace oqbench {

namespace {
std::string_view infix(ImageKind kind) {
  switch (kind) {
    case ImageKind::whitted: return "";
    case ImageKind::vs_groundtruth: return "-vs-groundtruth";
    case ImageKind::errors: return "-errors";
    case ImageKind::frame: return "-frame";
    case ImageKind::frame_vs_groundtruth_direct: return "-frame-vs-groundtruth-direct";
    case ImageKind::direct: return "-direct";
    case ImageKind::ao: return "-ao";
    case ImageKind::diffuse: return "-diffuse";
  }
  return "";
}
}  // namespace

std::string image_stem(std::string_view scene, std::string_view subject, ImageKind kind, int frame) {
  return fmt::format("{}-{}{}-f{:04d}", scene, subject, infix(kind), frame);
}

ImageFiles::ImageFiles(std::filesystem::path out_dir, std::string scene)
    : dir_(std::move(out_dir) / "images"), scene_(std::move(scene)) {
  // The config reader rejects such a name (bench/config.cpp); this keeps every writer under --out.
  if (const std::string why = path_name_problem(scene_); !why.empty())
    throw InputError(
        fmt::format("scene name '{}' {}: it cannot begin an image's file name", printable_name(scene_), why));
}

void ImageFiles::write(const RgbImage& image, std::string_view subject, ImageKind kind, int frame) const {
  std::filesystem::create_directories(dir_);
  write_image(image, dir_ / image_stem(scene_, subject, kind, frame));
}

}  // namespace oqbench
