// The smallest program on facet's public API: render the built-in demo scene, or the scene or
// model given as the first argument, and write it as a PNG.
//   example_minimal [INPUT] [OUT.png]
#include <cstdio>

#include "facet/facet.h"
#include "facet/image_file.h"

int main(int argc, char** argv) {
  try {
    facet::Scene scene = argc > 1 ? facet::Scene::load(argv[1]) : facet::Scene::demo();
    scene.options().width = 640;
    scene.options().height = 360;
    facet::Renderer renderer;
    facet::Framebuffer frame;
    facet::FrameStats stats = renderer.render(scene, frame);
    const char* output = argc > 2 ? argv[2] : "minimal.png";
    facet::write_png_rgba(output, frame.width, frame.height, frame.rgba8.data());
    std::printf("%s: %dx%d, %llu triangles, %.1f ms\n", output, frame.width, frame.height,
                static_cast<unsigned long long>(stats.triangles_in), stats.total_ms);
    return 0;
  } catch (const facet::InputError& error) {
    std::fprintf(stderr, "error: %s\n", error.what());
    return 2;
  }
}
