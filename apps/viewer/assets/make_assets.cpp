// atmolut-make-assets OUTDIR: the viewer's generated assets (nothing is downloaded), written at
// build time into the build tree: albedo.png (the ground's continents and oceans, 8-bit sRGB),
// mountain.gltf + mountain.bin (the default shaft-casting object) and sphere.gltf + sphere.bin.
#include <cstdio>
#include <filesystem>
#include <string>

#include <CLI/CLI.hpp>

#include <atmolut/error.h>

#include "assets/procedural.h"
#include "objects.h"

using namespace atmolut;

int main(int argc, char** argv) {
  CLI::App app{"atmolut-make-assets: the viewer's albedo map and glTF objects, generated"};
  std::string out_dir;
  int width = 2048, height = 1024;
  app.add_option("OUTDIR", out_dir, "folder to write into (made if missing)")->required();
  app.add_option("--albedo-width", width, "albedo map width in texels (default 2048; the height is half)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  height = width / 2;
  try {
    std::filesystem::create_directories(out_dir);
    const std::string dir = out_dir + "/";
    viewer::write_albedo_map(dir + "albedo.png", viewer::continents_albedo(width, height));
    // The mountain: 5 km base radius, 2.5 km high (a few km, so that its shadow crosses tens of
    // km of haze at sunset); 32 x 72 quads; a 60 m skirt below the foot.
    viewer::Model mountain;
    mountain.meshes.push_back(viewer::mountain_mesh(5000.0, 2500.0, 32, 72, 60.0));
    viewer::update_bounds(mountain);
    viewer::write_gltf(dir + "mountain.gltf", mountain);
    // A 1.5 km sphere resting on the plane y = 0.
    viewer::Model sphere;
    sphere.meshes.push_back(viewer::sphere_mesh(1500.0, 24, 48, glm::dvec3(0.0, 1500.0, 0.0)));
    viewer::update_bounds(sphere);
    viewer::write_gltf(dir + "sphere.gltf", sphere);
    std::printf("atmolut-make-assets: wrote %salbedo.png (%dx%d), mountain.gltf, sphere.gltf\n", dir.c_str(), width, height);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "atmolut-make-assets: %s\n", e.what());
    return 2;
  }
  return 0;
}
