#pragma once
// Options shared by every bake. The library prints nothing: progress goes to the callback.
#include <functional>
#include <string_view>

namespace atmolut {

// Called from the baking thread with the stage's name and its fraction done in [0, 1];
// returning false cancels the bake, which then throws atmolut::Cancelled.
using ProgressCallback = std::function<bool(std::string_view stage, double fraction)>;

struct BakeOptions {
  int threads = 0;  // 0 = all cores; results are bit-identical for any count
  ProgressCallback progress;
};

}  // namespace atmolut
