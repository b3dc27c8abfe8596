// A program outside the atmolut tree: bake, save, load and sample through the installed package.
#include <atmolut/atmolut.h>
#include <atmolut/exr.h>
#include <atmolut/references.h>

#include <cmath>
#include <cstdio>

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  atmolut::AtmosphereParams params = atmolut::preset("earth");
  params.luts.transmittance_mu = 64;
  params.luts.transmittance_r = 32;
  const atmolut::LutSet luts = atmolut::bake(params);
  atmolut::write_lut_set(luts, argv[1]);
  const atmolut::LutSet loaded = atmolut::load_lut_set(argv[1], params);
  const atmolut::Rgb t = loaded.transmittance_to_top(params.bottom_radius, 1.0);
  const atmolut::Rgb ref = atmolut::reference_transmittance(params, params.bottom_radius, 1.0, params.thickness());
  std::printf("vertical transmittance %.6f %.6f %.6f (reference %.6f %.6f %.6f)\n", t.r, t.g, t.b, ref.r, ref.g, ref.b);
  for (int c = 0; c < 3; ++c)
    if (!(std::abs(t[c] - ref[c]) < 1e-3 * ref[c])) return 1;
  return 0;
}
