#include "renderer/core/gbuffer_channel.hpp"

namespace oqbench {

std::string_view gbuffer_channel_name(GBufferChannel channel) {
  switch (channel) {
    case GBufferChannel::depth: return "depth";
    case GBufferChannel::normal: return "normal";
    case GBufferChannel::diffuse: return "diffuse";
    case GBufferChannel::specular: return "specular";
    case GBufferChannel::shininess: return "shininess";
    case GBufferChannel::mirror: return "mirror";
    case GBufferChannel::transparency: return "transparency";
    case GBufferChannel::ior: return "ior";
  }
  return "?";
}

}  // namespace oqbench
