// atmolut-viewer's window display pass (apps/viewer/display_gl.h) against the screenshots' rule
// (apps/common/display.h, the same display.glsl compiled as C++): a grid of radiances through
// the GLSL into an 8-bit target, each code as cli::to_display gives it for that pixel numbered
// as in a PNG (row 0 at the top, which the dither's hash takes), within 1 where float rounding
// on the GPU and the CPU differ at a code's edge.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <vector>

#include <epoxy/gl.h>
#include <gtest/gtest.h>

#include <atmolut/gl.h>

#include "display.h"
#include "display_gl.h"
#include "gl_test_context.h"
#include "render_target.h"

namespace atmolut {
namespace {

TEST(ViewerDisplay, TheWindowShowsTheScreenshotsCodes) {
  test_context();
  constexpr int kWidth = 128, kHeight = 4, kCount = kWidth * kHeight;
  const Rgb solar(1.474, 1.8504, 1.91198);
  // Radiance over five decades per channel, each channel on its own phase of the sweep; texel
  // rows from the bottom, as GL stores them.
  std::vector<float> texels;
  for (int k = 0; k < kCount; ++k)
    for (int c = 0; c < 4; ++c)
      texels.push_back(c == 3 ? 1.0f : float(solar[c] * 1e-4 * std::pow(10.0, 5.0 * ((k + 171 * c) % kCount) / kCount)));
  const unsigned radiance = gl::detail::upload_rgba32f(kWidth, kHeight, texels);

  GLuint framebuffer = 0, colour = 0;
  glGenTextures(1, &colour);
  glBindTexture(GL_TEXTURE_2D, colour);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, kWidth, kHeight, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  glGenFramebuffers(1, &framebuffer);
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, colour, 0);
  ASSERT_EQ(glCheckFramebufferStatus(GL_FRAMEBUFFER), GLenum(GL_FRAMEBUFFER_COMPLETE));
  glViewport(0, 0, kWidth, kHeight);
  viewer::DisplayPass pass;
  for (const double exposure : {0.3, 10.0, 250.0}) {
    SCOPED_TRACE(exposure);
    pass.draw(radiance, solar, exposure);
    std::vector<unsigned char> bytes(size_t(kCount) * 4);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, kWidth, kHeight, GL_RGBA, GL_UNSIGNED_BYTE, bytes.data());
    gl::check_gl_error("reading the display pass");
    int worst = 0, off = 0;
    for (int row = 0; row < kHeight; ++row)
      for (int x = 0; x < kWidth; ++x) {
        const size_t k = size_t(row) * kWidth + size_t(x);
        const auto want = cli::to_display(texels[k * 4] / solar[0], texels[k * 4 + 1] / solar[1],
                                          texels[k * 4 + 2] / solar[2], exposure, x, kHeight - 1 - row);
        for (size_t c = 0; c < 3; ++c) {
          const int d = std::abs(int(bytes[k * 4 + c]) - int(want[c]));
          worst = std::max(worst, d);
          off += d > 0;
        }
      }
    EXPECT_LE(worst, 1);
    EXPECT_LE(off, kCount * 3 / 100) << "codes off by one";  // measured: 0 on llvmpipe
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glDeleteFramebuffers(1, &framebuffer);
  glDeleteTextures(1, &colour);
  glDeleteTextures(1, &radiance);
}

}  // namespace
}  // namespace atmolut
