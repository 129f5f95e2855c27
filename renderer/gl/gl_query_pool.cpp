#include "renderer/gl/gl_query_pool.hpp"

#include <utility>

namespace oqbench {
namespace {
constexpr std::size_t kBlock = 256;  // query objects created per growth step
}

GlQueryPool::GlQueryPool(GLenum target) : target_(target) {}

GlQueryPool::~GlQueryPool() { release_all_objects(); }

GlQueryPool::GlQueryPool(GlQueryPool&& other) noexcept
    : target_(other.target_), all_(std::move(other.all_)), free_(std::move(other.free_)) {
  other.all_.clear();
  other.free_.clear();
}

GlQueryPool& GlQueryPool::operator=(GlQueryPool&& other) noexcept {
  if (this != &other) {
    release_all_objects();
    target_ = other.target_;
    all_ = std::move(other.all_);
    free_ = std::move(other.free_);
    other.all_.clear();
    other.free_.clear();
  }
  return *this;
}

void GlQueryPool::release_all_objects() {
  if (!all_.empty()) glDeleteQueries(static_cast<GLsizei>(all_.size()), all_.data());
  all_.clear();
  free_.clear();
}

GLuint GlQueryPool::acquire() {
  if (free_.empty()) {
    std::vector<GLuint> block(kBlock);
    glCreateQueries(target_, static_cast<GLsizei>(block.size()), block.data());
    all_.insert(all_.end(), block.begin(), block.end());
    // Reversed so that acquire() hands them out in creation order.
    free_.insert(free_.end(), block.rbegin(), block.rend());
  }
  const GLuint q = free_.back();
  free_.pop_back();
  return q;
}

void GlQueryPool::release(GLuint query) { free_.push_back(query); }

void GlQueryPool::begin(GLuint query) const { glBeginQuery(target_, query); }

void GlQueryPool::end() const { glEndQuery(target_); }

bool GlQueryPool::available(GLuint query) {
  GLuint ready = GL_FALSE;
  glGetQueryObjectuiv(query, GL_QUERY_RESULT_AVAILABLE, &ready);
  return ready == GL_TRUE;
}

std::uint64_t GlQueryPool::result(GLuint query) {
  GLuint64 value = 0;
  glGetQueryObjectui64v(query, GL_QUERY_RESULT, &value);
  return value;
}

std::optional<std::uint64_t> GlQueryPool::try_result(GLuint query) {
  if (!available(query)) return std::nullopt;
  return result(query);
}

}  // namespace oqbench
