// display.glsl: the apps' display rule (atmolut render, atmolut-viewer), one source for GLSL and
// C++ (display.h compiles it as C++ with GLM, as the tests do the shared shaders). The subset of
// docs/shaders.md section 5 applies.
//
// Colour: each of the three wavelengths (680, 550, 440 nm by default) is one of sRGB's red,
// green and blue, white-balanced to the sun: the radiance is divided by the solar irradiance per
// channel before this file sees it, so the sun's own colour, outside the atmosphere, is sRGB's
// white (D65). Tone map: 1 - exp(-exposure x) per channel (Bruneton 2017's demo). Encoding: the
// sRGB transfer function (IEC 61966-2-1). Dither: triangular noise of +-1 step of 8 bits from a
// hash of the pixel, added before rounding, so a slow gradient shows no bands.
#ifndef DISPLAY_CPP
#define IN(x) const in x
#endif

// Linear sRGB luminance (Rec. 709 weights), for the automatic exposure.
float display_luminance(vec3 rgb) { return dot(rgb, vec3(0.2126f, 0.7152f, 0.0722f)); }

vec3 display_tone_map(vec3 radiance_over_sun, float exposure) {
  return vec3(1.0f) - exp(-max(radiance_over_sun, vec3(0.0f)) * exposure);
}

float display_srgb_channel(float x) {
  return x <= 0.0031308f ? 12.92f * x : 1.055f * pow(x, 1.0f / 2.4f) - 0.055f;
}

vec3 display_srgb_encode(vec3 linear) {
  return vec3(display_srgb_channel(linear.x), display_srgb_channel(linear.y), display_srgb_channel(linear.z));
}

// A hash of a pixel to [0, 1) (an integer mix of both coordinates and a salt).
float display_hash(int x, int y, uint salt) {
  uint h = uint(x) * 1664525u + uint(y) * 22695477u + salt * 2654435769u;
  h = (h ^ (h >> 16u)) * 2246822519u;
  h = (h ^ (h >> 13u)) * 3266489917u;
  h = h ^ (h >> 16u);
  return float(h >> 8u) * (1.0f / 16777216.0f);
}

// Triangular noise in (-1, 1): the sum of two uniforms less one; mean 0, no banding left at a
// gradient of any slope (Lipshitz, Wannamaker and Vanderkooy 1992).
float display_dither(int x, int y, uint channel) {
  return display_hash(x, y, 2u * channel) + display_hash(x, y, 2u * channel + 1u) - 1.0f;
}

// The 8-bit code of each channel (0 to 255, as floats) at pixel (x, y): tone-mapped, encoded,
// dithered, rounded.
vec3 display_code(vec3 radiance_over_sun, float exposure, int x, int y) {
  vec3 s = display_srgb_encode(display_tone_map(radiance_over_sun, exposure)) * 255.0f;
  vec3 noise = vec3(display_dither(x, y, 0u), display_dither(x, y, 1u), display_dither(x, y, 2u));
  return clamp(floor(s + noise + vec3(0.5f)), vec3(0.0f), vec3(255.0f));
}
