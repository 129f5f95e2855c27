#include "renderer/oq/passes/batched_queries.hpp"

#include "renderer/gl/gpu_memory.hpp"

#include <stdexcept>

namespace oqbench::oq {

BatchedQueries::~BatchedQueries() {
  for (Batch& b : batches_)
    if (b.fence) glDeleteSync(b.fence);
}

const GlBuffer& BatchedQueries::begin(std::span<const std::int32_t> slots) {
  std::int32_t k = 0;
  while (std::size_t(k) < batches_.size() && batches_[std::size_t(k)].unread > 0) ++k;
  if (std::size_t(k) == batches_.size()) batches_.emplace_back();
  Batch& b = batches_[std::size_t(k)];
  retire(b);
  const GpuPoolScope pool(GpuPool::pairing);  // whoever casts: the frame path or a ray type's call
  const std::vector<std::uint32_t> zeros(slots.size(), 0u);
  b.counters.set_label("pair test batch counters");
  b.counters.allocate(zeros.size() * sizeof(std::uint32_t), zeros.data(), GL_DYNAMIC_READ);
  b.values.clear();
  b.read = false;
  b.unread = slots.size();
  for (std::size_t i = 0; i < slots.size(); ++i) {
    const std::size_t s = std::size_t(slots[i]);
    if (where_.size() <= s) where_.resize(s + 1, {-1, -1});
    where_[s] = {k, std::int32_t(i)};
  }
  open_ = k;
  return b.counters;
}

void BatchedQueries::end() {
  if (open_ < 0) throw std::logic_error("BatchedQueries::end without begin");
  Batch& b = batches_[std::size_t(open_)];
  glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
  b.fence = glFenceSync(GL_SYNC_GPU_COMMANDS_COMPLETE, 0);
  open_ = -1;
}

bool BatchedQueries::ready(std::int32_t slot) const {
  const Batch& b = batches_.at(std::size_t(where_.at(std::size_t(slot)).first));
  if (b.read) return true;
  if (!b.fence) return false;
  const GLenum r = glClientWaitSync(b.fence, 0, 0);
  return r == GL_ALREADY_SIGNALED || r == GL_CONDITION_SATISFIED;
}

std::uint64_t BatchedQueries::samples(std::int32_t slot) {
  const auto [k, i] = where_.at(std::size_t(slot));
  if (k < 0) throw std::logic_error("BatchedQueries: no test in that slot");
  Batch& b = batches_[std::size_t(k)];
  if (!b.read) {
    if (!b.fence) throw std::logic_error("BatchedQueries: result asked for before its batch ended");
    b.values = b.counters.download_as<std::uint32_t>();  // waits for the draw
    b.read = true;
  }
  where_[std::size_t(slot)] = {-1, -1};
  if (b.unread > 0 && --b.unread == 0) retire(b);
  return b.values.at(std::size_t(i));
}

void BatchedQueries::retire(Batch& b) {
  if (b.fence) glDeleteSync(b.fence);
  b.fence = nullptr;
}

}  // namespace oqbench::oq
