// cpfg_sheet OUT.png IMAGE LABEL [IMAGE LABEL ...]: the PNG pictures, each under its label, in
// one contact sheet of as many columns as make it square; an IMAGE that does not exist is an
// empty grey panel. bench/cpfg/sheet.sh feeds it.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "lsys/render/render.hpp"

int main(int argc, char** argv) {
  if (argc < 4 || argc % 2 != 0) {
    std::fprintf(stderr, "usage: cpfg_sheet OUT.png IMAGE LABEL [IMAGE LABEL ...]\n");
    return 2;
  }
  try {
    std::vector<lsys::render::Image> images;
    std::vector<std::string> labels;
    std::vector<bool> missing;
    for (int i = 2; i + 1 < argc; i += 2) {
      missing.push_back(!std::filesystem::exists(argv[i]));
      images.push_back(missing.back() ? lsys::render::Image{} : lsys::render::read_png(argv[i]));
      labels.emplace_back(argv[i + 1]);
    }
    lsys::render::Image blank{240, 240, {}};
    for (std::size_t i = 0; i < images.size(); ++i)
      if (!missing[i]) blank = {images[i].width, images[i].height, {}};
    blank.rgb.assign(static_cast<std::size_t>(blank.width) * blank.height * 3, 160);
    for (std::size_t i = 0; i < images.size(); ++i)
      if (missing[i]) images[i] = blank;
    const int columns = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(images.size()))));
    lsys::render::write_png(lsys::render::contact_sheet(images, labels, columns), argv[1]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cpfg_sheet: %s\n", e.what());
    return 1;
  }
  return 0;
}
