#pragma once
// Atmosphere parameters: the planet, its air components, what a scene needs, and LUT sizes.
// Lengths in metres, coefficients per metre, angles in radians unless a name says _deg.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

namespace atmolut {

// One value per colour channel (the three wavelengths of `wavelengths_nm`).
using Rgb = glm::dvec3;

enum class DensityKind { exponential, tent, seed };

// Number density relative to its peak, as a function of altitude above the ground sphere.
struct DensityProfile {
  DensityKind kind = DensityKind::exponential;
  double scale_height = 8000.0;  // exponential: exp(-h / scale_height)
  double center = 25000.0;       // tent: 1 at center, 0 at center ± width/2
  double width = 30000.0;
  double falloff = 4.0;          // seed: exp(-falloff x) (1 - x), x = h / shell thickness
};

enum class PhaseKind { rayleigh, cornette_shanks, henyey_greenstein, none };

enum class ComponentId : int { rayleigh = 0, mie = 1, ozone = 2 };
inline constexpr int kComponentCount = 3;
// JSON key of a component ("rayleigh", "mie", "ozone").
const char* component_name(ComponentId id);

struct Component {
  Rgb scattering{0.0};  // per metre at peak density
  Rgb absorption{0.0};  // per metre at peak density; extinction = scattering + absorption
  DensityProfile density;
  PhaseKind phase = PhaseKind::none;
  double g = 0.0;       // asymmetry, for Cornette-Shanks and Henyey-Greenstein
  Rgb extinction() const { return scattering + absorption; }
};

enum class MultipleScattering { none, fast, exact };

// What a scene uses: atmolut bakes only this.
struct SceneNeeds {
  double camera_altitude_min_m = 0.0;
  double camera_altitude_max_m = 1.0e12;  // default: from the ground to space
  double max_sun_zenith_deg = 102.0;      // the lowest sun the scene shows
  MultipleScattering multiple_scattering = MultipleScattering::fast;
  int orders = 0;                         // exact mode: 0 = auto (until an order adds < 0.1 %)
  // 0: bake the sizes in `luts`. Else the budget, a fraction in (0, 1), on the single-scattering
  // radiance p99 that `atmolut bake` sizes the tables to (bake_to_error_budget, size_search.h).
  double max_error = 0.0;
};

enum class StorageFormat { float32, float16 };

struct LutSizes {
  int transmittance_mu = 384;
  int transmittance_r = 256;
  // As many texels as Bruneton 2017's 8 x 32 x 128 x 32, spent differently: twilight is
  // integrated directly (LutSet::radiance_along), so the table needs few sun angles and azimuths
  // and more view angles and radii (docs/parametrizations.md section 5).
  int scattering_nu = 4, scattering_mu_s = 16, scattering_mu = 256, scattering_r = 64;
  int irradiance_mu_s = 64, irradiance_r = 16;
  StorageFormat format = StorageFormat::float32;  // in-scatter tables only: optical depth is always float32
};

struct AtmosphereParams {
  double bottom_radius = 6360e3;
  double top_radius = 6420e3;
  Rgb solar_irradiance{1.474, 1.8504, 1.91198};
  Rgb wavelengths_nm{680.0, 550.0, 440.0};
  double sun_angular_radius = 0.004675;
  Rgb ground_albedo{0.1};
  std::optional<Component> rayleigh, mie, ozone;
  SceneNeeds scene;
  LutSizes luts;

  const std::optional<Component>& component(ComponentId id) const;
  std::optional<Component>& component(ComponentId id);
  // The components this atmosphere models, in ComponentId order.
  std::vector<ComponentId> modelled_components() const;
  double thickness() const { return top_radius - bottom_radius; }
};

// Built-in presets: "earth" (the default), "seed", "mars" (docs/physics.md, section 9).
AtmosphereParams preset(std::string_view name);
std::vector<std::string> preset_names();

// Parses a configuration (docs/configuration.md): a whole atmosphere, or {"preset": NAME, ...} overriding
// only the listed fields. Validates; throws Error naming the field.
AtmosphereParams params_from_json(std::string_view json_text);
AtmosphereParams load_params_file(const std::string& path);

// The valid ranges validate() holds every atmosphere to (docs/configuration.md section 6): inside
// them every method stays finite.
inline constexpr double kMinBottomRadius = 1e-3, kMaxBottomRadius = 1e10;  // metres
inline constexpr double kMinRelativeThickness = 1e-7;  // (top - bottom) / bottom
inline constexpr double kMaxTopOverBottom = 10.0;
inline constexpr double kMaxOpticalDepth = 1e5;        // coefficient x thickness, per component and channel
inline constexpr double kMaxPhaseG = 0.999;            // |g| of a Mie phase function
inline constexpr int kMaxLutAxis = 16384;              // texels per LUT axis

// Throws Error naming the first invalid field.
void validate(const AtmosphereParams& params);

// Canonical JSON (keys sorted, every field written) and its 64-bit FNV-1a hash, so a baked file
// can be checked against the parameters it was made from.
std::string canonical_json(const AtmosphereParams& params);
std::uint64_t params_hash(const AtmosphereParams& params);
std::uint64_t fnv1a_64(std::string_view bytes);

// A relative error budget written "0.5%" or "0.005"; throws Error naming `field` and the range,
// (0, 1) or (0 %, 100 %), when the text is not a finite number inside it.
double parse_error_budget(std::string_view text, const std::string& field);

// Bytes the LUT set of these sizes takes in memory (validation caps it at 1 GiB); saturates at
// 2^64 - 1 instead of wrapping around.
std::uint64_t lut_set_bytes(const LutSizes& sizes, int optical_depth_channels);

}  // namespace atmolut
