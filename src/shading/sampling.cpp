#include "shading/sampling.h"

namespace facet {

TextureView texture_view(const Texture& texture) {
  TextureView view;
  view.level_count = std::min(int(texture.levels.size()), kMaxMipLevels);
  for (int i = 0; i < view.level_count; ++i)
    view.levels[i] = {texture.levels[i].texels.data(), texture.levels[i].width,
                      texture.levels[i].height};
  view.has_alpha = texture.has_alpha;
  return view;
}

void make_texture_views(const std::vector<Texture>& textures, std::vector<TextureView>& views) {
  views.resize(textures.size());
  for (size_t i = 0; i < views.size(); ++i) views[i] = texture_view(textures[i]);
}

}  // namespace facet
