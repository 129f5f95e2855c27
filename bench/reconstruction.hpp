#pragma once
// How an image cast at a fraction of the resolution (render.resolution_scale) is brought to the
// full resolution ([render] reconstruction), and its config and run.json spelling.
namespace oqbench {

enum class Reconstruction { Nearest, Bilinear };
// "nearest" | "bilinear".
inline const char* reconstruction_name(Reconstruction r) {
  return r == Reconstruction::Nearest ? "nearest" : "bilinear";
}

}  // namespace oqbench
