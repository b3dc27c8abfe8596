#pragma once
// Internal to atmolut::gl and its tests: a framebuffer of RGBA32F colour attachments that the
// ray evaluator (and the tests' texel probes) draw into and read back as floats. Making one, or
// a data texture, changes GL_TEXTURE_2D's binding on the active unit: do it before binding.
#include <vector>

namespace atmolut::gl::detail {

class FloatTarget {
 public:
  // width x height texels in each of `attachments` (1 to 8) colour attachments. Throws Error
  // when GL does not take the size or the framebuffer is incomplete.
  FloatTarget(int width, int height, int attachments);
  ~FloatTarget();
  FloatTarget(const FloatTarget&) = delete;
  FloatTarget& operator=(const FloatTarget&) = delete;

  // Binds the framebuffer with every attachment as a draw buffer, and the viewport to it.
  void bind() const;
  // Attachment k's texels, RGBA, row by row from the bottom (glReadPixels' order).
  std::vector<float> read(int k) const;

  // Binds attachment k's texture to unit first_unit + k, for sampling in a later pass, with
  // linear filtering and clamp to edge (unit 0 active again after).
  void bind_textures(int first_unit) const;
  // Attachment k's texture (GL_TEXTURE_2D, RGBA32F, nearest filtering until the caller sets
  // other sampler state), e.g. to sample it in a later pass.
  unsigned texture(int k) const { return textures_[static_cast<std::size_t>(k)]; }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  int width_, height_;
  unsigned framebuffer_ = 0;
  std::vector<unsigned> textures_;
};

// A texture of RGBA32F texels (width x height, row by row from the bottom), nearest filtering:
// data for texelFetch. Returns the GL name; the caller deletes it.
unsigned upload_rgba32f(int width, int height, const std::vector<float>& texels);

}  // namespace atmolut::gl::detail
