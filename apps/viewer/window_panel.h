#pragma once
// The window's Dear ImGui panel: the sun, the exposure, the frame, the camera and the
// atmosphere's parameters, and what the bake and the frame time report. Drawn between
// ImGui::NewFrame and ImGui::Render.
#include <cstdint>
#include <string>

#include <atmolut/params.h>

#include "atmosphere_edits.h"
#include "camera.h"
#include "scene.h"

namespace atmolut::viewer {

struct PanelState {
  AtmosphereParams base;  // the atmosphere the viewer started with; the edits are relative to it
  AtmosphereEdits edits;
  double exposure = 10.0;
  double render_scale = 1.0;  // of the window's framebuffer, for the scene's float target
  bool sky_view = false;      // the renderer takes the sky from a sky-view table of this size
  int sky_view_width = 192, sky_view_height = 108;
  SceneMethod method = SceneMethod::lut;  // what gives the light along each view
  // Reported by the window each frame.
  bool has_scene = false;
  bool baking = false;
  std::string bake_stage;
  double bake_fraction = 0.0;
  std::uint64_t bake_request = 0;
  int bake_threads = 1;
  double last_bake_seconds = -1.0;  // < 0: none finished yet
  std::string bake_error;
  double frame_ms = 0.0;            // wall time between frames (vsync and all)
  double scene_gpu_ms = -1.0;       // the scene pass, GL_TIME_ELAPSED (< 0: none yet)
};

struct PanelActions {
  bool rebake = false;        // an atmosphere parameter's edit finished
  bool reset_camera = false;
  bool auto_exposure = false; // set the exposure from this frame (display.h's automatic exposure)
};

// Draws the panel; the sun's sliders and the mode go to the camera directly, the exposure and
// the frame's settings to `state`.
PanelActions draw_panel(PanelState& state, Camera& camera);

}  // namespace atmolut::viewer
