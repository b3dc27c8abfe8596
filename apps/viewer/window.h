#pragma once
// atmolut-viewer's window mode: a GLFW window (OpenGL 4.1 core, vsync), the scene through the
// interactive camera, the display pass, and a Dear ImGui panel for the sun, the exposure, the
// camera and the atmosphere, whose changes re-bake on a worker thread (docs/viewer.md).
// Built only where GLFW and Dear ImGui are found (ATMOLUT_VIEWER_WINDOW).
#include <memory>
#include <optional>
#include <string>

#include <atmolut/lut_set.h>
#include <atmolut/views.h>

#include "scene.h"

namespace atmolut::viewer {

struct WindowOptions {
  int width = 1280, height = 720;  // the window's, in screen coordinates
  std::string title = "atmolut-viewer";
  // None: the automatic exposure (display.h's, of the first frame; the panel's "auto" again).
  std::optional<double> exposure = 10.0;
  // The scene's light along each view (SceneRenderer's: --method, --scattering).
  SceneMethod method = SceneMethod::lut;
  bool all_orders = true;
  // The sky-view table's size when its checkbox is on; on at the start where `sky_view` is.
  int sky_view_width = 192, sky_view_height = 108;
  bool sky_view = false;
  // > 0: exit 0 after this many frames with the scene drawn (frames while the first set bakes
  // do not count). For tests.
  int quit_after_frames = 0;
  // A test of the re-bake: once the scene is up, two parameter changes in a row (the second
  // while the first bakes, so that it cancels it); the frames to quit after count from the
  // second set's arrival, and the run exits 1 unless it is the one swapped in.
  bool rebake_test = false;
  // The objects and the ground's albedo map (docs/objects.md), which must outlive the window;
  // null: the bare ground sphere.
  const SceneContent* content = nullptr;
};

// Opens the window and runs until it closes (Esc, the close button, quit_after_frames). `params`
// is the atmosphere the panel edits; `luts` its set where one is already baked or loaded, else
// (null) the window bakes it on its worker and shows the progress. The camera starts at `start`.
// Returns the exit code; throws Error when no window or GL 4.1 context can be made.
int run_window(const AtmosphereParams& params, std::unique_ptr<LutSet> luts, const ViewPreset& start,
               const WindowOptions& options);

}  // namespace atmolut::viewer
