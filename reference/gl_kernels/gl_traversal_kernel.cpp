#include "reference/gl_kernels/gl_traversal_kernel.hpp"

#include "renderer/core/stopwatch.hpp"
#include "renderer/gl/gl_error.hpp"
#include "renderer/gl/gpu_memory.hpp"
#include "renderer/gl/shader_assembly.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

namespace oqbench::gl_kernels {

using namespace kernel_layout;

namespace {

// GL guarantees at least 65,535 work groups in x; more rays go on in y.
constexpr std::size_t kMaxGroupsX = 65535;

// The largest work group (at most `wanted`, halved from it) whose stacks of `stack` (node, entry)
// pairs fit the shared memory the context offers.
int fitting_local_size(int wanted, int stack) {
  GLint shared = 0;
  glGetIntegerv(GL_MAX_COMPUTE_SHARED_MEMORY_SIZE, &shared);
  int local = wanted;
  while (local > 1 && std::int64_t(local) * stack * 8 > shared) local /= 2;
  return local;
}

bool has_group_vote() {
  GLint n = 0;
  glGetIntegerv(GL_NUM_EXTENSIONS, &n);
  for (GLint i = 0; i < n; ++i)
    if (std::string_view(reinterpret_cast<const char*>(glGetStringi(GL_EXTENSIONS, GLuint(i)))) ==
        "GL_ARB_shader_group_vote")
      return true;
  return false;
}

}  // namespace

GlTraversalKernel::GlTraversalKernel(const GlKernelOptions& options)
    : options_(options), context_(std::make_unique<GlContext>(options.context)), clock_(context_->info()) {
  if (options_.local_size < 1 || options_.local_size > 1024)
    throw std::invalid_argument("GlTraversalKernel: local_size must be within 1 .. 1024");
}

GlTraversalKernel::~GlTraversalKernel() {
  context_->make_current();  // GL objects go while their context is current
  programs_.clear();
  nodes_ = GlBuffer();
  triangles_ = GlBuffer();
  rays_ = GlBuffer();
  results_ = GlBuffer();
  counters_ = GlBuffer();
}

std::string GlTraversalKernel::name() const {
  return options_.traversal == Traversal::while_while ? "gl-while-while" : "gl-speculative-while-while";
}

void GlTraversalKernel::build(const Scene& scene) {
  context_->make_current();
  const Stopwatch start;
  bvh_ = Bvh::build(scene, options_.bvh);
  layout_ = KernelBvh::from(bvh_, scene);
  programs_.clear();  // the stack size follows the tree's depth
  local_size_ = fitting_local_size(options_.local_size, stack_size());
  const GpuPoolScope pool(GpuPool::kernels);
  // Empty buffers still get storage, so binding them is valid.
  nodes_.set_label("kernel BVH nodes");
  nodes_.allocate(std::max<std::size_t>(layout_.nodes.size() * sizeof(KernelNode), 16), nullptr, GL_STATIC_DRAW);
  nodes_.upload(layout_.nodes);
  triangles_.set_label("kernel triangles");
  triangles_.allocate(std::max<std::size_t>(layout_.triangles.size() * sizeof(GpuTriangle), 16), nullptr,
                      GL_STATIC_DRAW);
  triangles_.upload(layout_.triangles);
  counters_.set_label("kernel counters");
  counters_.allocate(std::size_t(KERNEL_COUNTER_WORDS) * sizeof(std::uint32_t));
  rays_.set_label("kernel rays");
  rays_.allocate(sizeof(Ray));
  results_.set_label("kernel results");
  results_.allocate(sizeof(Hit));
  gl_check("uploading the kernel BVH");
  build_ms_ = start.ms();
  built_ = true;
}

std::map<std::string, double> GlTraversalKernel::build_info() const {
  auto info = bvh_.build_info();
  info["gl_kernel_nodes"] = double(layout_.nodes.size());
  info["gl_kernel_build_ms"] = build_ms_;
  info["gl_kernel_stack_size"] = double(stack_size());
  info["gl_kernel_local_size"] = double(local_size_);
  info["gl_kernel_count_work"] = options_.count_work ? 1.0 : 0.0;
  return info;
}

std::map<std::string, std::string> GlTraversalKernel::description() const {
  context_->make_current();
  auto d = gl_description(context_->info());
  d["gl_kernel_clock"] = clock_.clock_name();
  d["gl_kernel_group_vote"] = has_group_vote() ? "true" : "false";
  return d;
}

std::map<std::string, double> GlTraversalKernel::memory_info() const {
  const double scene = double(nodes_.size() + triangles_.size());
  const double rays = double(rays_.size() + results_.size() + counters_.size());
  return {{"gpu_scene_bytes", scene}, {"gpu_rays_bytes", rays}, {"gpu_total_bytes", scene + rays}};
}

const GlShaderProgram& GlTraversalKernel::program(bool any_hit, bool camera) {
  const int key = int(any_hit) * 2 + int(camera);
  if (auto it = programs_.find(key); it != programs_.end()) return it->second;
  ShaderDefines d;
  d.set("SPECULATIVE", options_.traversal == Traversal::speculative_while_while ? 1LL : 0LL);
  d.set("ANY_HIT", any_hit ? 1LL : 0LL);
  d.set("RAY_SOURCE_CAMERA", camera ? 1LL : 0LL);
  d.set("COUNT_WORK", options_.count_work ? 1LL : 0LL);
  d.set("STACK_SIZE", (long long)stack_size());
  d.set("LOCAL_SIZE", (long long)local_size_);
  d.set("ROBUST_NUMERICS", 1LL);
  const std::string source = assemble_shader(
      {"kernel_extensions.glsl", "bvh_node.glsl", "kernel_layout.glsl", "ray_tests.glsl", "camera_ray.glsl"},
      "while_while.comp.glsl");
  const std::string label = fmt::format("{}-{}-{}", name(), camera ? "camera" : "rays", any_hit ? "any" : "closest");
  return programs_
      .emplace(key, GlShaderProgram::compute(label, {GL_COMPUTE_SHADER, "while_while.comp.glsl", source}, d))
      .first->second;
}

void GlTraversalKernel::begin_call() {
  if (!built_) throw std::logic_error("GlTraversalKernel: trace before build");
  context_->make_current();
}

void GlTraversalKernel::upload(const RayImage* rays) {
  const auto scope = clock_.scope("upload");
  counters_.clear_to_zero();
  if (rays && !rays->rays.empty()) {
    rays_.reserve(rays->rays.size() * sizeof(Ray));
    rays_.upload(rays->rays);
  }
  gl_check("uploading the kernel's rays");
}

void GlTraversalKernel::cast(const GlShaderProgram& p, std::size_t count, void* out, std::size_t result_bytes,
                             FrameStats& stats) {
  results_.reserve(std::max<std::size_t>(result_bytes, 16));
  if (count > 0 && !layout_.empty) {
    p.set("u_ray_count", unsigned(count));
    p.set("u_root_lo", layout_.root_bounds.lo);
    p.set("u_root_hi", layout_.root_bounds.hi);
    p.set("u_root", int(layout_.root));
    nodes_.bind_base(GL_SHADER_STORAGE_BUFFER, KERNEL_NODE_BINDING);
    triangles_.bind_base(GL_SHADER_STORAGE_BUFFER, KERNEL_TRIANGLE_BINDING);
    rays_.bind_base(GL_SHADER_STORAGE_BUFFER, KERNEL_RAY_BINDING);
    results_.bind_base(GL_SHADER_STORAGE_BUFFER, KERNEL_RESULT_BINDING);
    counters_.bind_base(GL_SHADER_STORAGE_BUFFER, KERNEL_COUNTER_BINDING);
    const std::size_t local = std::size_t(local_size_);
    const std::size_t groups = (count + local - 1) / local;
    const std::size_t gx = std::min(groups, kMaxGroupsX), gy = (groups + gx - 1) / gx;
    {
      const auto scope = clock_.scope("traverse");
      p.use();
      glDispatchCompute(GLuint(gx), GLuint(gy), 1);
    }
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
  }
  {
    const auto scope = clock_.scope("readback");
    if (count > 0 && !layout_.empty) results_.download(out, result_bytes);
  }
  gl_check("casting with the kernel");
  clock_.report(stats);
  stats.cast_ms = stats.pass_ms.count("traverse") ? stats.pass_ms["traverse"] : 0.0;
  if (options_.count_work) {
    const auto words = counters_.download_as<std::uint32_t>();
    const auto wide = [&](int at) {
      return std::uint64_t(words[std::size_t(at)]) | std::uint64_t(words[std::size_t(at) + 1]) << 32;
    };
    stats.add("box_tests", wide(KERNEL_BOX_TESTS));
    stats.add("tri_tests", wide(KERNEL_TRI_TESTS));
  }
  stats.gpu_peak_bytes = std::int64_t(memory_info().at("gpu_total_bytes"));
}

void GlTraversalKernel::trace_primary(const PinholeCamera& camera, std::span<Hit> hits, FrameStats& stats) {
  require_image_span("GlTraversalKernel", hits.size(), camera.width(), camera.height(), "hits");
  begin_call();
  const GlShaderProgram& p = program(false, true);
  p.set("u_cam_org", camera.origin());
  p.set("u_cam_w", camera.forward());
  p.set("u_cam_du", camera.du());
  p.set("u_cam_dv", camera.dv());
  p.set("u_size", glm::ivec2(camera.width(), camera.height()));
  p.set("u_width", camera.width());
  upload(nullptr);
  std::fill(hits.begin(), hits.end(), Hit{});
  cast(p, hits.size(), hits.data(), hits.size_bytes(), stats);
}

void GlTraversalKernel::trace_closest(RaySet /*set: no state per set*/, const RayImage& rays, std::span<Hit> hits,
                                      FrameStats& stats) {
  require_image_span("GlTraversalKernel", rays.rays.size(), rays.width, rays.height, "rays");
  require_image_span("GlTraversalKernel", hits.size(), rays.width, rays.height, "hits");
  begin_call();
  const GlShaderProgram& p = program(false, false);
  upload(&rays);
  std::fill(hits.begin(), hits.end(), Hit{});
  cast(p, hits.size(), hits.data(), hits.size_bytes(), stats);
}

void GlTraversalKernel::trace_occluded(RaySet /*set: no state per set*/, const RayImage& rays,
                                       std::span<std::uint8_t> occluded, FrameStats& stats) {
  require_image_span("GlTraversalKernel", rays.rays.size(), rays.width, rays.height, "rays");
  require_image_span("GlTraversalKernel", occluded.size(), rays.width, rays.height, "occluded");
  begin_call();
  const GlShaderProgram& p = program(true, false);
  upload(&rays);
  std::vector<std::uint32_t> flags(occluded.size(), 0u);
  cast(p, flags.size(), flags.data(), flags.size() * sizeof(std::uint32_t), stats);
  for (std::size_t i = 0; i < flags.size(); ++i) occluded[i] = flags[i] != 0 ? 1 : 0;
}

}  // namespace oqbench::gl_kernels
