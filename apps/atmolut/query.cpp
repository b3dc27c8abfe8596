#include "query.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <istream>
#include <iterator>
#include <memory>
#include <numbers>
#include <ostream>
#include <sstream>
#include <thread>
#include <vector>

#include <glm/geometric.hpp>

#include <atmolut/error.h>
#include <atmolut/exr.h>
#include <atmolut/geometry.h>
#include <atmolut/methods.h>
#include <atmolut/monte_carlo.h>

#ifdef ATMOLUT_HAVE_GL
#include "query_glsl.h"
#endif

namespace atmolut::cli {

Method parse_method(const std::string& name) {
  if (name == "lut") return Method::lut;
  if (name == "raymarch") return Method::raymarch;
  if (name == "seed") return Method::seed;
  if (name == "reference") return Method::reference;
  if (name == "glsl") return Method::glsl;
  throw Error("--method: unknown method \"" + name + "\" (lut, raymarch, seed, reference, glsl)");
}

CameraRay camera_ray(double bottom_radius, double altitude_m, double view_zenith_rad, double sun_zenith_rad,
                     double azimuth_rad, double max_distance_m) {
  const ViewRay ray =
      view_ray_from_angles(bottom_radius, altitude_m, view_zenith_rad, sun_zenith_rad, azimuth_rad, max_distance_m);
  const glm::dvec3 dir = glm::normalize(ray.direction), sun = glm::normalize(ray.sun_direction);
  glm::dvec3 p = ray.origin;
  double r = glm::length(p);
  stand_on_ground(p, r, bottom_radius);
  CameraRay out;
  out.altitude_m = r - bottom_radius;
  out.mu = clamp_cosine(glm::dot(p, dir) / r);
  out.mu_s = clamp_cosine(glm::dot(p, sun) / r);
  out.nu = clamp_cosine(glm::dot(dir, sun));
  out.max_distance_m = ray.max_distance;
  const glm::dvec3 across = glm::cross(dir, glm::cross(p, dir)) / r;  // |across| = sin_mu
  out.sin_mu = glm::length(across);
  out.sun_across = out.sin_mu > 0.0 ? glm::dot(across, sun) / out.sin_mu : 0.0;
  return out;
}

std::optional<std::uint64_t> parse_integer(const std::string& text, std::uint64_t lo, std::uint64_t hi) {
  if (text.empty() || text.size() > 19 || text.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
  const std::uint64_t n = std::stoull(text);  // at most 19 digits: no overflow
  if (n < lo || n > hi) return std::nullopt;
  return n;
}

std::optional<double> parse_finite(const std::string& text) {
  size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (used == 0 || used != text.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

SeedSamples parse_sample_counts(const std::string& text) {
  auto parse_count = [&](const std::string& s) {
    const auto n = parse_integer(s, 1, 1000000);
    if (!n) throw Error("--samples: expected N_in or N_in,N_od with counts from 1 to 1000000, got \"" + text + "\"");
    return static_cast<int>(*n);
  };
  SeedSamples samples;
  const size_t comma = text.find(',');
  samples.in_scatter = parse_count(text.substr(0, comma));
  if (comma != std::string::npos) samples.optical_depth = parse_count(text.substr(comma + 1));
  return samples;
}

std::uint64_t parse_path_count(const std::string& text) {
  const auto n = parse_integer(text, 1, 1000000000);
  if (!n) throw Error("--samples: expected a Monte Carlo path count from 1 to 1000000000, got \"" + text + "\"");
  return *n;
}

namespace {

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  const size_t b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

// A field in double quotes (as spreadsheets write headers) is read without them.
std::string unquote(std::string field) {
  if (field.size() >= 2 && field.front() == '"' && field.back() == '"') field = trim(field.substr(1, field.size() - 2));
  return field;
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream ss(line);
  while (std::getline(ss, field, ',')) fields.push_back(unquote(trim(field)));
  if (!line.empty() && line.back() == ',') fields.push_back("");
  return fields;
}

// The whole input with "\r\n" and a lone "\r" (old Mac files) read as "\n", and a UTF-8 byte
// order mark (spreadsheets write one) dropped.
std::string read_normalized(std::istream& in) {
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);
  std::string out;
  out.reserve(text.size());
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\r') {
      out.push_back('\n');
      if (i + 1 < text.size() && text[i + 1] == '\n') ++i;
    } else {
      out.push_back(text[i]);
    }
  }
  return out;
}

struct Row {
  std::vector<std::string> fields;
  double altitude_m, view_zenith_deg, sun_zenith_deg, azimuth_deg, distance_m;
};

[[noreturn]] void line_error(size_t line, const std::string& what) {
  throw Error("line " + std::to_string(line) + ": " + what);
}

double parse_number(const std::string& text, const std::string& column, size_t line) {
  size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (text.empty() || used != text.size()) line_error(line, column + ": not a number: " + quote_for_message(text));
  if (!std::isfinite(v)) line_error(line, column + ": must be finite, got " + quote_for_message(text));
  return v;
}

}  // namespace

void run_query(std::istream& in, std::ostream& out, std::ostream& err, const QueryOptions& options) {
  if (options.multiple_scattering && (options.method == Method::seed || options.method == Method::raymarch))
    throw Error("--scattering multiple: seed and raymarch are single scattering only; use lut or reference");

  // ---- parse everything first: a malformed row must leave stdout empty
  std::istringstream text_in(read_normalized(in));
  std::string header_line;
  if (!std::getline(text_in, header_line)) line_error(1, "empty input: expected a CSV header");
  const std::vector<std::string> header = split_csv(header_line);
  auto column = [&](const char* name, bool required) -> int {
    int found = -1;
    for (size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) {
        if (found >= 0) line_error(1, std::string("column ") + name + " appears twice");
        found = static_cast<int>(i);
      }
    if (required && found < 0)
      line_error(1, std::string("missing column ") + name + " (the header: " + quote_for_message(header_line) + ")");
    return found;
  };
  const int c_alt = column("altitude_m", true), c_view = column("view_zenith_deg", true),
            c_sun = column("sun_zenith_deg", true), c_az = column("azimuth_deg", true),
            c_dist = column("distance_m", false);
  std::vector<Row> rows;
  std::string line;
  for (size_t n = 2; std::getline(text_in, line); ++n) {
    if (trim(line).empty()) continue;
    Row row;
    row.fields = split_csv(line);
    if (row.fields.size() != header.size())
      line_error(n, "expected " + std::to_string(header.size()) + " fields, got " + std::to_string(row.fields.size()));
    row.altitude_m = parse_number(row.fields[c_alt], "altitude_m", n);
    row.view_zenith_deg = parse_number(row.fields[c_view], "view_zenith_deg", n);
    row.sun_zenith_deg = parse_number(row.fields[c_sun], "sun_zenith_deg", n);
    row.azimuth_deg = parse_number(row.fields[c_az], "azimuth_deg", n);
    if (row.view_zenith_deg < 0.0 || row.view_zenith_deg > 180.0)
      line_error(n, "view_zenith_deg: must be in [0, 180]");
    if (row.sun_zenith_deg < 0.0 || row.sun_zenith_deg > 180.0) line_error(n, "sun_zenith_deg: must be in [0, 180]");
    row.distance_m = -1.0;
    if (c_dist >= 0 && !row.fields[c_dist].empty()) {
      row.distance_m = parse_number(row.fields[c_dist], "distance_m", n);
      if (row.distance_m < 0.0) line_error(n, "distance_m: must be >= 0 (or empty: to the top or the ground)");
    }
    rows.push_back(std::move(row));
  }

  // ---- what the method needs
  std::unique_ptr<LutSet> luts;
  const bool needs_luts = options.method == Method::lut || options.method == Method::glsl;
#ifndef ATMOLUT_HAVE_GL
  if (options.method == Method::glsl)
    throw Error("--method glsl: this atmolut was built without GL (atmolut::gl: epoxy and EGL, and shader_data())");
#endif
  if (options.method == Method::raymarch || needs_luts) {
    if (options.luts_dir) {
      luts = std::make_unique<LutSet>(options.params_given ? load_lut_set(*options.luts_dir, options.params)
                                                           : load_lut_set(*options.luts_dir));
    } else if (options.method == Method::raymarch) {
      luts = std::make_unique<LutSet>(LutSet(options.params, bake_optical_depth_lut(options.params, {options.threads, {}})));
    } else {
      // Baked in memory for the configuration's scene; single scattering needs no multiple.
      AtmosphereParams p = options.params;
      if (!options.multiple_scattering) p.scene.multiple_scattering = MultipleScattering::none;
      luts = std::make_unique<LutSet>(bake(p, BakeOptions{options.threads, {}}));
    }
    if (needs_luts && options.multiple_scattering &&
        luts->record().multiple_scattering == MultipleScattering::none)
      throw Error("--scattering multiple: the LUTs in " + options.luts_dir.value_or("memory") +
                  " were baked with multiple_scattering \"none\"");
  }
  const AtmosphereParams& params = luts ? luts->params() : options.params;

  // ---- evaluate (rows are independent: split over threads)
  std::vector<RadianceTransmittance> results(rows.size());
  std::vector<char> clamped(rows.size(), 0);
  // reference + multiple: Monte Carlo, with its standard error as three more columns. Every row
  // uses the same seed, so a row's value does not depend on the rows around it.
  const bool monte_carlo = options.method == Method::reference && options.multiple_scattering;
  std::vector<Rgb> radiance_stderr(monte_carlo ? rows.size() : 0);
  const double deg = std::numbers::pi / 180.0;
  auto evaluate = [&](size_t i) {
    const Row& row = rows[i];
    const ViewRay ray = view_ray_from_angles(params.bottom_radius, row.altitude_m, row.view_zenith_deg * deg,
                                             row.sun_zenith_deg * deg, row.azimuth_deg * deg, row.distance_m);
    const AirSegment seg = clip_to_atmosphere(ray, glm::dvec3(0.0), params.bottom_radius, params.top_radius);
    switch (options.method) {
      case Method::reference:
        if (monte_carlo) {
          MonteCarloOptions mc;
          mc.paths = options.monte_carlo_paths;
          mc.seed = options.seed;
          mc.threads = rows.size() < 16 ? options.threads : 1;  // few rows run on one outer thread
          const MonteCarloEstimate e = monte_carlo_radiance(params, seg, mc);
          results[i] = {e.radiance, e.transmittance};
          radiance_stderr[i] = e.standard_error;
        } else {
          results[i] = reference_single_scattering(params, seg);
        }
        break;
      case Method::seed:
        results[i] = seed_single_scattering(params, seg, {options.in_scatter_samples, options.optical_depth_samples});
        break;
      case Method::raymarch: results[i] = raymarch_single_scattering(*luts, seg, options.in_scatter_samples); break;
      case Method::lut:
        results[i] = luts->radiance_along(seg, options.multiple_scattering);
        if (seg.in_air && !luts->in_scattering_domain(seg.r, seg.mu_s)) clamped[i] = 1;
        break;
      case Method::glsl: break;  // all rows at once on the GPU, below
    }
  };
  unsigned threads = options.threads > 0 ? static_cast<unsigned>(options.threads) : std::thread::hardware_concurrency();
  threads = std::max(1u, std::min<unsigned>(threads, static_cast<unsigned>(rows.size() / 16 + 1)));
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t)
    pool.emplace_back([&, t] {
      for (size_t i = t; i < rows.size(); i += threads) evaluate(i);
    });
  for (auto& t : pool) t.join();
#ifdef ATMOLUT_HAVE_GL
  if (options.method == Method::glsl) {
    std::vector<CameraRay> cameras;
    for (const Row& row : rows)
      cameras.push_back(camera_ray(params.bottom_radius, row.altitude_m, row.view_zenith_deg * deg,
                                   row.sun_zenith_deg * deg, row.azimuth_deg * deg, row.distance_m));
    results = evaluate_glsl(*luts, cameras, options.multiple_scattering, options.gl_format, err);
  }
#endif

  // ---- write
  std::ostringstream text;
  text << header_line.substr(0, header_line.find_last_not_of("\r") + 1)
       << ",radiance_r,radiance_g,radiance_b,transmittance_r,transmittance_g,transmittance_b"
       << (monte_carlo ? ",radiance_stderr_r,radiance_stderr_g,radiance_stderr_b\n" : "\n");
  char buffer[64];
  for (size_t i = 0; i < rows.size(); ++i) {
    for (size_t k = 0; k < rows[i].fields.size(); ++k) text << (k ? "," : "") << rows[i].fields[k];
    for (int c = 0; c < 3; ++c) {
      std::snprintf(buffer, sizeof buffer, ",%.10g", results[i].radiance[c]);
      text << buffer;
    }
    for (int c = 0; c < 3; ++c) {
      std::snprintf(buffer, sizeof buffer, ",%.10g", results[i].transmittance[c]);
      text << buffer;
    }
    for (int c = 0; c < (monte_carlo ? 3 : 0); ++c) {
      std::snprintf(buffer, sizeof buffer, ",%.10g", radiance_stderr[i][c]);
      text << buffer;
    }
    text << '\n';
  }
  out << text.str();
  const size_t n_clamped = static_cast<size_t>(std::count(clamped.begin(), clamped.end(), 1));
  if (n_clamped > 0)
    err << "atmolut query: " << n_clamped << " of " << rows.size()
        << " rows lie outside what the LUTs were baked for (camera altitude or sun below the scene's range) and "
           "were clamped to the table's edge\n";
}

}  // namespace atmolut::cli
