#include "window_panel.h"

#include <cstdio>

#include <imgui.h>

namespace atmolut::viewer {

namespace {

// "1.80 m", "10.0 km", "6.42e+06 km": a length for the panel.
std::string length_text(double m) {
  char text[32];
  if (m < 1e3)
    std::snprintf(text, sizeof text, "%.2f m", m);
  else if (m < 1e6)
    std::snprintf(text, sizeof text, "%.1f km", m * 1e-3);
  else
    std::snprintf(text, sizeof text, "%.3g km", m * 1e-3);
  return text;
}

bool slider(const char* label, double& value, double min, double max, const char* format, bool logarithmic = false) {
  return ImGui::SliderScalar(label, ImGuiDataType_Double, &value, &min, &max, format,
                             logarithmic ? ImGuiSliderFlags_Logarithmic : ImGuiSliderFlags_None);
}

void tooltip(const char* text) {
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", text);
}

void timing_section(const PanelState& s) {
  ImGui::Text("%.1f ms per frame (wall clock, vsync included)", s.frame_ms);
  if (s.scene_gpu_ms >= 0.0)
    ImGui::Text("scene %.1f ms on the GPU (GL_TIME_ELAPSED)", s.scene_gpu_ms);
  else
    ImGui::TextDisabled("scene: no GPU time yet");
}

// Returns whether "auto" (the exposure) was pressed.
bool sun_and_display_section(PanelState& s, Camera& camera) {
  if (!ImGui::CollapsingHeader("Sun and display", ImGuiTreeNodeFlags_DefaultOpen)) return false;
  double zenith = camera.view().sun_zenith_deg, azimuth = camera.view().sun_azimuth_deg;
  // Up to the set's baked range: below it the tables hold the deepest sun's light (a glow that
  // would not fade), so the slider stops there.
  const double max_zenith = s.base.scene.max_sun_zenith_deg;
  const bool moved_zenith = slider("sun zenith (deg)", zenith, 0.0, max_zenith, "%.2f");
  tooltip("The sun's angle from the camera's local zenith; 90 is the horizon.\n"
          "The sun stays fixed as the camera moves. The slider ends at the set's baked\n"
          "range (scene.max_sun_zenith_deg).");
  const bool moved_azimuth = slider("sun azimuth (deg)", azimuth, -180.0, 180.0, "%.1f");
  tooltip("From the view's forward azimuth towards its right: 0 ahead, 180 behind.");
  if (moved_zenith || moved_azimuth) camera.set_sun(zenith, azimuth);
  slider("exposure", s.exposure, 0.01, 1e6, "%.3g", true);  // twilight's automatic one is about 4e4
  tooltip("Display (apps/common/display.glsl): radiance / solar irradiance x exposure,\n"
          "1 - exp(-x), sRGB, dithered.");
  ImGui::SameLine();
  const bool auto_exposure = ImGui::SmallButton("auto");
  tooltip("0.5 over this frame's log-average luminance (the screenshots' --exposure auto).");
  static const char* const kScales[] = {"1 (the window's pixels)", "1/2", "1/4"};
  static const double kScaleValues[] = {1.0, 0.5, 0.25};
  int scale = s.render_scale >= 1.0 ? 0 : s.render_scale >= 0.5 ? 1 : 2;
  if (ImGui::Combo("resolution", &scale, kScales, 3)) s.render_scale = kScaleValues[scale];
  tooltip("The scene's frame as a fraction of the window, stretched bilinearly: a software\nrasteriser needs 1/4.");
  char label[64];
  std::snprintf(label, sizeof label, "sky-view table (%d x %d)", s.sky_view_width, s.sky_view_height);
  ImGui::Checkbox(label, &s.sky_view);
  tooltip("A camera in the atmosphere takes each frame's light along the views from a table\n"
          "drawn first (4 reads a pixel, about 1 % p99); a camera in space keeps the per-pixel frame.");
  static const char* const kMethods[] = {"lut (the tables, every order)", "seed (30 x 20 loops, single)",
                                         "raymarch (64 samples, single)"};
  int method = int(s.method);
  if (ImGui::Combo("method", &method, kMethods, 3)) s.method = SceneMethod(method);
  tooltip("What gives the light along each view (shaders/methods/ for seed and raymarch);\n"
          "the sky-view table serves lut only. Compare the ms per frame above.");
  return auto_exposure;
}

bool camera_section(Camera& camera) {
  if (!ImGui::CollapsingHeader("Camera", ImGuiTreeNodeFlags_DefaultOpen)) return false;
  if (ImGui::RadioButton("free flight", camera.mode() == CameraMode::free_flight))
    camera.set_mode(CameraMode::free_flight);
  ImGui::SameLine();
  if (ImGui::RadioButton("orbit", camera.mode() == CameraMode::orbit)) camera.set_mode(CameraMode::orbit);
  ImGui::SameLine();
  ImGui::TextDisabled("(Tab)");
  ImGui::Text("altitude %s, %s from the centre", length_text(camera.altitude_m()).c_str(),
              length_text(camera.distance_m()).c_str());
  if (camera.mode() == CameraMode::free_flight) {
    ImGui::Text("speed %s/s (wheel x %.3g)", length_text(camera.flight_speed_m_per_s()).c_str(), camera.speed_scale());
    ImGui::TextDisabled("WASD move, E/Q up/down, Shift x10, Ctrl x0.1,\nright drag look, wheel speed");
  } else {
    ImGui::TextDisabled("drag turns the planet, wheel zooms");
  }
  return ImGui::Button("reset camera");
}

// The atmosphere's sliders; true when an edit finished (the slider released, the value typed),
// so that dragging a slider starts one bake rather than one a frame.
bool atmosphere_section(PanelState& s) {
  if (!ImGui::CollapsingHeader("Atmosphere", ImGuiTreeNodeFlags_DefaultOpen)) return false;
  const AtmosphereParams& b = s.base;
  AtmosphereEdits& e = s.edits;
  bool done = false;
  const auto finished = [&] { done = ImGui::IsItemDeactivatedAfterEdit() || done; };
  if (b.rayleigh) {
    slider("Rayleigh scattering x", e.rayleigh_scattering_scale, 0.05, 20.0, "%.3g", true);
    finished();
  }
  if (has_scale_height(b, ComponentId::rayleigh)) {
    const double h = b.rayleigh->density.scale_height;
    slider("Rayleigh scale height (m)", e.rayleigh_scale_height_m, 0.1 * h, 10.0 * h, "%.0f", true);
    finished();
  }
  if (b.mie) {
    slider("Mie scattering x", e.mie_scattering_scale, 0.01, 100.0, "%.3g", true);
    tooltip("Scales Mie's scattering and absorption together: more or less of the same haze.");
    finished();
  }
  if (has_scale_height(b, ComponentId::mie)) {
    const double h = b.mie->density.scale_height;
    slider("Mie scale height (m)", e.mie_scale_height_m, 0.1 * h, 10.0 * h, "%.0f", true);
    finished();
  }
  if (has_mie_g(b)) {
    slider("Mie g", e.mie_g, -0.9, 0.99, "%.3f");
    finished();
  }
  const double zero = 0.0, one = 1.0;
  ImGui::SliderScalarN("ground albedo", ImGuiDataType_Double, &e.ground_albedo.x, 3, &zero, &one, "%.2f");
  finished();
  if (ImGui::Button("reset the atmosphere")) {
    e = edits_from(b);
    done = true;
  }
  tooltip("Ctrl+click a slider to type a value; a change re-bakes on a worker thread.");
  return done;
}

void bake_section(const PanelState& s) {
  if (s.baking) {
    char overlay[96];
    std::snprintf(overlay, sizeof overlay, "%s %.0f %%", s.bake_stage.empty() ? "starting" : s.bake_stage.c_str(),
                  s.bake_fraction * 100.0);
    ImGui::ProgressBar(float(s.bake_fraction), ImVec2(-1.0f, 0.0f), overlay);
    ImGui::TextDisabled("baking request %llu on %d thread(s)", static_cast<unsigned long long>(s.bake_request),
                        s.bake_threads);
  } else if (s.last_bake_seconds >= 0.0) {
    ImGui::Text("last bake %.2f s on %d thread(s)", s.last_bake_seconds, s.bake_threads);
  }
  if (!s.bake_error.empty())
    ImGui::TextColored(ImVec4(1.0f, 0.4f, 0.3f, 1.0f), "not baked: %s", s.bake_error.c_str());
  if (!s.has_scene && !s.baking && s.bake_error.empty()) ImGui::TextDisabled("no atmosphere yet");
}

}  // namespace

PanelActions draw_panel(PanelState& state, Camera& camera) {
  PanelActions actions;
  ImGui::SetNextWindowPos(ImVec2(8.0f, 8.0f), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(420.0f, 0.0f), ImGuiCond_FirstUseEver);
  // Folded in a window too small for it (the tests' 320 x 180): the scene stays visible.
  ImGui::SetNextWindowCollapsed(ImGui::GetIO().DisplaySize.x < 640.0f, ImGuiCond_FirstUseEver);
  ImGui::Begin("atmolut-viewer");
  ImGui::PushItemWidth(-190.0f);  // room for the labels
  timing_section(state);
  actions.auto_exposure = sun_and_display_section(state, camera);
  actions.reset_camera = camera_section(camera);
  actions.rebake = atmosphere_section(state);
  bake_section(state);
  ImGui::PopItemWidth();
  ImGui::End();
  return actions;
}

}  // namespace atmolut::viewer
