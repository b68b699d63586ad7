// PNG files through libpng: the wall's reflectance image and the frames `twin frame`
// writes. OpenCV's image codecs would bring some 140 libraries into every start.
#pragma once

#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

namespace twin::vision {

// The PNG `file` as 8-bit grey, converted as cv::imread(file, cv::IMREAD_GRAYSCALE)
// does: 16-bit samples cut to their high byte, a palette expanded, alpha dropped and
// colour weighted 0.299 R + 0.587 G + 0.114 B. An empty matrix, with `error` set, when
// the file is not a PNG that libpng can read or is not kMinPngSidePx to kMaxPngSidePx
// pixels on a side (checked before its pixels are read: a 8192² image is 64 MB).
inline constexpr unsigned kMinPngSidePx = 2, kMaxPngSidePx = 8192;
cv::Mat ReadPngGray(const std::string& file, std::string* error);

// `image` (8-bit grey, 8-bit BGR as OpenCV keeps colour, or 16-bit grey) encoded as a
// PNG file's bytes. Throws std::invalid_argument for another type.
std::vector<unsigned char> EncodePng(const cv::Mat& image);

}  // namespace twin::vision
