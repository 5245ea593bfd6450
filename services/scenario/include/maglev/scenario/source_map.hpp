#pragma once
// Where each field of a parsed scenario was written, keyed by its field path.

#include <map>
#include <string>
#include <string_view>

namespace maglev::scenario {

struct SourceLocation {
  int line = 1;    // 1-based
  int column = 1;  // 1-based
};

// Keys are canonical field paths: `base_step_s`, `lockstep.window_steps`,
// `participant[1].bogie_plant.disturbance[0].pulse.start_s` (repeated elements indexed).
class SourceMap {
 public:
  void add(std::string key, SourceLocation location);
  bool contains(std::string_view key) const;
  // The location of `key` or, for a field not written in the file (a missing required field),
  // of its nearest enclosing field that was: the line that opened the message. The file start
  // when nothing encloses it.
  SourceLocation find(std::string_view key) const;

 private:
  std::map<std::string, SourceLocation, std::less<>> locations_;
};

// The parent path of a field path (`a.b[2].c` -> `a.b[2]` -> `a.b` -> `a` -> ``).
std::string_view parent_path(std::string_view key);

}  // namespace maglev::scenario
