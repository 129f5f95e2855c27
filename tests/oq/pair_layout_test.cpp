// The pair passes' GPU layout (renderer/shaders/pair_layout.glsl, bvh_node.glsl): one definition
// for C++ and GLSL. At compile time, the C++ side's std430 offsets and the layout's own rules; on a
// GL context, what the compiled pair programs and the live-patch pass report for the same names
// (program interface queries), so a change on one side that the other does not follow fails here
// and not only as wrong hits.
#include "renderer/oq/passes/pair_layout.hpp"
#include "renderer/bvh/bvh.hpp"
#include "renderer/gl/gl.hpp"
#include "renderer/gl/gl_context.hpp"
#include "renderer/gl/gl_shader_program.hpp"
#include "renderer/gl/shader_assembly.hpp"
#include "renderer/oq/passes/pair_programs.hpp"

#include <gtest/gtest.h>

#include <cstddef>
#include <set>
#include <string>
#include <type_traits>

namespace oqbench::oq {
namespace {

using namespace pair_layout;

// std430 as the GLSL structs are declared: a vec3 starts a 16-byte row and the scalar after it
// fills the row.
static_assert(offsetof(BvhNode, first) == offsetof(BvhNode, lo) + sizeof(glm::vec3));
static_assert(offsetof(BvhNode, last) == offsetof(BvhNode, hi) + sizeof(glm::vec3));
static_assert(offsetof(GpuTriangle, id) == offsetof(GpuTriangle, a) + sizeof(glm::vec3));
static_assert(sizeof(BvhNode) % 16 == 0 && sizeof(GpuTriangle) % 16 == 0, "array strides of whole rows");
static_assert(std::is_standard_layout_v<BvhNode> && std::is_trivially_copyable_v<BvhNode>, "uploaded as bytes");
static_assert(std::is_standard_layout_v<GpuTriangle> && std::is_trivially_copyable_v<GpuTriangle>);
// The instanced attributes: a 32-byte record, the rectangle first.
static_assert(offsetof(PairItem, node) == 4 * sizeof(std::int32_t) && sizeof(PairItem) == 32);

TEST(PairLayout, BindingPointsUnitsAndLocationsAreDistinct) {
  // One program binds these together: no two may share a point.
  EXPECT_EQ((std::set<int>{NODE_BINDING, TRIANGLE_BINDING, COUNTER_BINDING, PAIR_SAMPLES_BINDING}).size(), 4u);
  EXPECT_EQ((std::set<int>{RAY_ORG_UNIT, RAY_DIR_UNIT, SNAPSHOT_UNIT}).size(), 3u);
  EXPECT_EQ((std::set<int>{PATCH_RECT_BINDING, PATCH_LEAF_BINDING, LIVE_PATCH_BINDING}).size(), 3u);
  EXPECT_EQ((std::set<int>{ITEM_RECT_LOCATION, ITEM_NODE_LOCATION, ITEM_NEAR_LOCATION}).size(), 3u);
}

GLint resource(GLuint program, GLenum interface, const char* name, GLenum property) {
  const GLuint index = glGetProgramResourceIndex(program, interface, name);
  if (index == GL_INVALID_INDEX) return -1;
  GLint value = -1;
  glGetProgramResourceiv(program, interface, index, 1, &property, 1, nullptr, &value);
  return value;
}

GLint sampler_unit(const GlShaderProgram& p, const char* name) {
  GLint unit = -1;
  glGetUniformiv(p.id(), p.uniform_location(name), &unit);
  return unit;
}

// Offsets of the members the shaders use (unused ones may be inactive and are checked if present).
void expect_offsets(GLuint program) {
  const struct {
    const char* name;
    std::size_t offset;
    bool used;
  } members[] = {
      {"nodes[0].lo", offsetof(BvhNode, lo), true},
      {"nodes[0].first", offsetof(BvhNode, first), true},
      {"nodes[0].hi", offsetof(BvhNode, hi), true},
      {"nodes[0].last", offsetof(BvhNode, last), true},
      {"nodes[0].left", offsetof(BvhNode, left), false},
      {"nodes[0].axis", offsetof(BvhNode, axis), false},
      {"triangles[0].a", offsetof(GpuTriangle, a), true},
      {"triangles[0].id", offsetof(GpuTriangle, id), true},
      {"triangles[0].b", offsetof(GpuTriangle, b), true},
      {"triangles[0].degenerate", offsetof(GpuTriangle, degenerate), true},
      {"triangles[0].c", offsetof(GpuTriangle, c), true},
  };
  for (const auto& m : members) {
    const GLint offset = resource(program, GL_BUFFER_VARIABLE, m.name, GL_OFFSET);
    if (offset < 0 && !m.used) continue;
    EXPECT_EQ(offset, GLint(m.offset)) << m.name;
  }
  EXPECT_EQ(resource(program, GL_BUFFER_VARIABLE, "nodes[0].lo", GL_TOP_LEVEL_ARRAY_STRIDE), GLint(sizeof(BvhNode)));
  EXPECT_EQ(resource(program, GL_BUFFER_VARIABLE, "triangles[0].a", GL_TOP_LEVEL_ARRAY_STRIDE),
            GLint(sizeof(GpuTriangle)));
}

TEST(PairLayout, ThePairProgramsSeeTheCppLayout) {
  GlContext context(GlContextOptions{"auto", 0, true});
  PairPrograms programs;
  for (const RaySource source : {RaySource::Camera, RaySource::Textures}) {
    const PairProgramPair& p = programs.get(source, false, true);
    for (const GlShaderProgram* program : {&p.query, &p.render}) {
      SCOPED_TRACE(program->name());
      const GLuint id = program->id();
      EXPECT_EQ(resource(id, GL_SHADER_STORAGE_BLOCK, "NodeBuffer", GL_BUFFER_BINDING), NODE_BINDING);
      EXPECT_EQ(resource(id, GL_SHADER_STORAGE_BLOCK, "TriangleBuffer", GL_BUFFER_BINDING), TRIANGLE_BINDING);
      EXPECT_EQ(resource(id, GL_SHADER_STORAGE_BLOCK, "CounterBuffer", GL_BUFFER_BINDING), COUNTER_BINDING);
      EXPECT_EQ(resource(id, GL_BUFFER_VARIABLE, "counters[0]", GL_ARRAY_SIZE), COUNTER_WORDS);
      expect_offsets(id);
      EXPECT_EQ(glGetAttribLocation(id, "a_rect"), ITEM_RECT_LOCATION);
      EXPECT_EQ(glGetAttribLocation(id, "a_node"), ITEM_NODE_LOCATION);
      EXPECT_EQ(glGetAttribLocation(id, "a_near"), ITEM_NEAR_LOCATION);
      EXPECT_EQ(sampler_unit(*program, "u_snapshot_depth"), SNAPSHOT_UNIT);
      if (source == RaySource::Textures) {
        EXPECT_EQ(sampler_unit(*program, "u_ray_org"), RAY_ORG_UNIT);
        EXPECT_EQ(sampler_unit(*program, "u_ray_dir"), RAY_DIR_UNIT);
      }
    }
    EXPECT_EQ(resource(p.query.id(), GL_SHADER_STORAGE_BLOCK, "PairSamples", GL_BUFFER_BINDING), PAIR_SAMPLES_BINDING);
  }
}

TEST(PairLayout, TheLivePatchPassSeesTheCppLayout) {
  GlContext context(GlContextOptions{"auto", 0, true});
  const std::string source = assemble_shader({"pair_layout.glsl"}, "live_patches.comp.glsl");
  const GlShaderProgram p =
      GlShaderProgram::compute("oq-live-patches", {GL_COMPUTE_SHADER, "live_patches.comp.glsl", source});
  EXPECT_EQ(resource(p.id(), GL_SHADER_STORAGE_BLOCK, "PatchBuffer", GL_BUFFER_BINDING), PATCH_RECT_BINDING);
  EXPECT_EQ(resource(p.id(), GL_SHADER_STORAGE_BLOCK, "LeafBuffer", GL_BUFFER_BINDING), PATCH_LEAF_BINDING);
  EXPECT_EQ(resource(p.id(), GL_SHADER_STORAGE_BLOCK, "LiveBuffer", GL_BUFFER_BINDING), LIVE_PATCH_BINDING);
  EXPECT_EQ(sampler_unit(p, "u_ray_org"), RAY_ORG_UNIT);
  EXPECT_EQ(sampler_unit(p, "u_ray_dir"), RAY_DIR_UNIT);
}

}  // namespace
}  // namespace oqbench::oq
