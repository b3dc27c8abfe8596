#pragma once
// atmolut-viewer --benchmark: one view rendered by every method in one run, ms per frame and the
// ratios, printed as a table.
#include <ostream>

#include <atmolut/lut_set.h>
#include <atmolut/views.h>

namespace atmolut::viewer {

struct BenchmarkOptions {
  int width = 1280, height = 720;
  int frames = 5;                                 // timed frames per method, after one untimed
  int sky_view_width = 192, sky_view_height = 108;  // the lut method's sky-view table
};

// Renders `view` by lut (per pixel), lut with the sky-view table, seed and raymarch, each for
// options.frames frames (glFinish after each; GL_TIME_ELAPSED queries), and writes their median
// ms per frame, GPU and wall, and each one's speed-up over seed. Needs a current GL context.
void run_benchmark(const LutSet& luts, const ViewPreset& view, const BenchmarkOptions& options, std::ostream& out);

}  // namespace atmolut::viewer
