#pragma once
// The names of the enumerations' values as the configuration JSON, the manifest, the files'
// channels, the command line and the error messages spell them: one table per enumeration,
// read both ways.
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "atmolut/params.h"
#include "atmolut/scattering_lut.h"

namespace atmolut {

template <class E>
struct EnumNames;
template <>
struct EnumNames<DensityKind> {
  static constexpr std::pair<DensityKind, const char*> values[] = {
      {DensityKind::exponential, "exponential"}, {DensityKind::tent, "tent"}, {DensityKind::seed, "seed"}};
};
template <>
struct EnumNames<PhaseKind> {
  static constexpr std::pair<PhaseKind, const char*> values[] = {{PhaseKind::rayleigh, "rayleigh"},
                                                                 {PhaseKind::cornette_shanks, "cornette-shanks"},
                                                                 {PhaseKind::henyey_greenstein, "henyey-greenstein"},
                                                                 {PhaseKind::none, "none"}};
};
template <>
struct EnumNames<ComponentId> {
  static constexpr std::pair<ComponentId, const char*> values[] = {
      {ComponentId::rayleigh, "rayleigh"}, {ComponentId::mie, "mie"}, {ComponentId::ozone, "ozone"}};
};
template <>
struct EnumNames<MultipleScattering> {
  static constexpr std::pair<MultipleScattering, const char*> values[] = {
      {MultipleScattering::none, "none"}, {MultipleScattering::fast, "fast"}, {MultipleScattering::exact, "exact"}};
};
template <>
struct EnumNames<StorageFormat> {
  static constexpr std::pair<StorageFormat, const char*> values[] = {{StorageFormat::float32, "float32"},
                                                                     {StorageFormat::float16, "float16"}};
};
template <>
struct EnumNames<ScatteringQuantity> {
  static constexpr std::pair<ScatteringQuantity, const char*> values[] = {
      {ScatteringQuantity::rayleigh, "rayleigh"},
      {ScatteringQuantity::mie, "mie"},
      {ScatteringQuantity::multiple, "multiple"},
      {ScatteringQuantity::multiple_mie, "multiple_mie"}};
};
template <>
struct EnumNames<SunAngleTableKind> {
  static constexpr std::pair<SunAngleTableKind, const char*> values[] = {
      {SunAngleTableKind::sky_irradiance, "irradiance"}, {SunAngleTableKind::multiple_transfer, "multiple_transfer"}};
};

// The name of a value ("?" for a value outside the table).
template <class E>
constexpr const char* name_of(E value) {
  for (const auto& [e, name] : EnumNames<E>::values)
    if (e == value) return name;
  return "?";
}
// The value of a name, if it is one.
template <class E>
std::optional<E> from_name(std::string_view name) {
  for (const auto& [e, n] : EnumNames<E>::values)
    if (name == n) return e;
  return std::nullopt;
}
// "a, b, c": every name, for error messages.
template <class E>
std::string names_list() {
  std::string out;
  for (const auto& [e, name] : EnumNames<E>::values) out += (out.empty() ? "" : ", ") + std::string(name);
  return out;
}

}  // namespace atmolut
