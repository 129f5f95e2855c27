#pragma once
// A pool of GL query objects of one target: occlusion queries (GL_ANY_SAMPLES_PASSED,
// GL_ANY_SAMPLES_PASSED_CONSERVATIVE, GL_SAMPLES_PASSED) or timer queries (GL_TIME_ELAPSED).
// Query objects are created in blocks and recycled, so issuing thousands of queries per frame does
// not create and delete GL objects.
#include "renderer/gl/gl.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace oqbench {

class GlQueryPool {
 public:
  explicit GlQueryPool(GLenum target = GL_ANY_SAMPLES_PASSED);
  ~GlQueryPool();
  GlQueryPool(GlQueryPool&& other) noexcept;
  GlQueryPool& operator=(GlQueryPool&& other) noexcept;
  GlQueryPool(const GlQueryPool&) = delete;
  GlQueryPool& operator=(const GlQueryPool&) = delete;

  GLenum target() const { return target_; }

  // A query object not in use (the pool grows as needed) / hands it back for reuse. Releasing a
  // query whose result was never read is fine: GL discards the result when the object is reused.
  GLuint acquire();
  void release(GLuint query);

  // glBeginQuery(target, query) / glEndQuery(target). One query of a target is active at a time.
  void begin(GLuint query) const;
  void end() const;
  // acquire() + begin(); returns the query.
  GLuint begin_new() {
    const GLuint q = acquire();
    begin(q);
    return q;
  }

  // Non-blocking: whether the result of an ended query is there (GL_QUERY_RESULT_AVAILABLE).
  static bool available(GLuint query);
  // Blocking: the result (samples passed, 0/1 for ANY_SAMPLES, or nanoseconds for TIME_ELAPSED).
  static std::uint64_t result(GLuint query);
  // The result if available, else nullopt (never blocks).
  static std::optional<std::uint64_t> try_result(GLuint query);

  std::size_t created() const { return all_.size(); }
  std::size_t in_use() const { return all_.size() - free_.size(); }

 private:
  void release_all_objects();
  GLenum target_;
  std::vector<GLuint> all_;
  std::vector<GLuint> free_;
};

}  // namespace oqbench
