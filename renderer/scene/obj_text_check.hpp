#pragma once
// One pass over an OBJ file's text that finds what tinyobjloader would accept silently or report
// without a line number: index out of range or zero (absolute and relative), an unparsable,
// NaN/inf or out-of-float-range number, a face with fewer than 3 vertices. Throws
// oqbench::InputError "<file>:<line>: <what>". It also records what the loader needs to know about
// the text (counts, mtllib and usemtl lines) for its warnings.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace oqbench {

struct ObjTextFacts {
  std::size_t positions = 0;  // "v" lines
  std::size_t normals = 0;    // "vn" lines
  std::size_t texcoords = 0;  // "vt" lines
  std::size_t faces = 0;      // "f" lines
  std::size_t triangles = 0;  // after fan triangulation: sum of (corners - 2)
  struct NamedLine {
    std::string name;
    std::size_t line;
  };
  std::vector<NamedLine> mtllibs;  // every file named by an mtllib line
  std::vector<NamedLine> usemtls;  // the first usemtl line of each material name
};

// Lines end at "\n", "\r\n" or a lone "\r" (as tinyobjloader reads them); `file` names the file
// in messages. Positive indices may refer to vertices defined further down (tinyobjloader
// resolves them at the end); relative (negative) ones count back from the current line.
ObjTextFacts check_obj_text(std::string_view text, const std::string& file);

// Splits text into lines the same way (line numbers from 1); used for MTL files too.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {}
  // The next line without its ending; false at the end of the text.
  bool next(std::string_view& line);
  std::size_t number() const { return number_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t number_ = 0;
};

// Whitespace (space, tab) separated tokens of a line.
std::vector<std::string_view> split_tokens(std::string_view line);

// Parses a whole token as a finite number within float range (leading '+' allowed); false if it
// is not one. `why` says what is wrong ("not a number", "not finite", "out of float range").
bool parse_float_token(std::string_view token, float& value, const char*& why);

}  // namespace oqbench
