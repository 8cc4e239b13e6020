#pragma once
// Line and column of a byte offset in a text, for error messages of parsers that report offsets.

#include <cstddef>
#include <string_view>

namespace plumbline::missions {

struct TextPosition {
  int line = 1;    ///< 1-based
  int column = 1;  ///< 1-based, in bytes
};

inline TextPosition position_of(std::string_view text, std::size_t offset) {
  TextPosition pos;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++pos.line;
      pos.column = 1;
    } else {
      ++pos.column;
    }
  }
  return pos;
}

}  // namespace plumbline::missions
