#pragma once
// The images a run writes with run.images = true (docs/configuration.md), all named here:
// DIR/images/<scene>-<subject><kind>-f<frame, 4 digits>.{png,exr}, the subject a method's name,
// "groundtruth" or "reference".
#include "renderer/core/rgb_image.hpp"

#include <filesystem>
#include <string>
#include <string_view>

namespace oqbench {

enum class ImageKind {
  whitted,                      // "": the subject's Whitted image
  vs_groundtruth,               // "-vs-groundtruth": a method's image left, truth's right
  errors,                       // "-errors": the rays a method got wrong, over truth's image
  frame,                        // "-frame": the OQ method's own frame (run.frame_path)
  frame_vs_groundtruth_direct,  // "-frame-vs-groundtruth-direct": its frame left, truth's direct light right
  direct,                       // "-direct": direct light with shadows (what the frame is compared with)
  ao,                           // "-ao": the AO image (unoccluded fraction; ray type ao)
  diffuse,                      // "-diffuse": the diffuse-hit image (fraction of diffuse rays that hit)
};

inline constexpr std::string_view kGroundTruthImages = "groundtruth";
inline constexpr std::string_view kReferenceImages = "reference";

// "<scene>-<subject><kind>-f<frame>", e.g. "sibenik-oq-vs-groundtruth-f0002".
std::string image_stem(std::string_view scene, std::string_view subject, ImageKind kind, int frame);

class ImageFiles {
 public:
  ImageFiles(std::filesystem::path out_dir, std::string scene);
  // Writes the image's PNG and EXR (bench/image_output.hpp) into out_dir/images.
  void write(const RgbImage& image, std::string_view subject, ImageKind kind, int frame) const;

 private:
  std::filesystem::path dir_;
  std::string scene_;
};

}  // namespace oqbench
