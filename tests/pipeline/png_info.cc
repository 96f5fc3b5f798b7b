// png_info FILE: prints "WIDTH HEIGHT DISTINCT_COLOURS" of an image (the
// distinct count stops at 1000), for the GUI screenshot test. Exit 1 when
// the file cannot be read.
#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <set>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: png_info FILE\n");
    return 2;
  }
  const cv::Mat image = cv::imread(argv[1], cv::IMREAD_COLOR);
  if (image.empty()) {
    std::fprintf(stderr, "png_info: cannot read %s\n", argv[1]);
    return 1;
  }
  std::set<unsigned> colours;
  for (int y = 0; y < image.rows && colours.size() < 1000; ++y)
    for (int x = 0; x < image.cols && colours.size() < 1000; ++x) {
      const cv::Vec3b p = image.at<cv::Vec3b>(y, x);
      colours.insert(p[0] | (p[1] << 8) | (p[2] << 16));
    }
  std::printf("%d %d %zu\n", image.cols, image.rows, colours.size());
  return 0;
}
