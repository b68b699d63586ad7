#include "vision/render/png_file.h"

#include <png.h>

#include <cstdio>
#include <memory>
#include <stdexcept>

namespace twin::vision {
namespace {

struct File {
  std::FILE* f = nullptr;
  ~File() {
    if (f) std::fclose(f);
  }
};

// libpng reports errors by longjmp; its message is kept here
void OnError(png_structp png, png_const_charp message) {
  auto* error = static_cast<std::string*>(png_get_error_ptr(png));
  if (error) *error = std::string("not a PNG image libpng can read (") + message + ")";
  png_longjmp(png, 1);
}
void OnWarning(png_structp, png_const_charp) {}

}  // namespace

cv::Mat ReadPngGray(const std::string& file, std::string* error) {
  File in{std::fopen(file.c_str(), "rb")};
  if (!in.f) {
    *error = "cannot open the file";
    return {};
  }
  unsigned char signature[8] = {0};
  if (std::fread(signature, 1, 8, in.f) != 8 || png_sig_cmp(signature, 0, 8) != 0) {
    *error = "not a PNG image (no PNG signature)";
    return {};
  }
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, error, OnError, OnWarning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    *error = "out of memory";
    return {};
  }
  cv::Mat image;
  std::vector<png_bytep> rows;
  // no object with a destructor may be made between setjmp and a longjmp to it
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return {};
  }
  // a chunk's length is the file's word, and libpng holds an ancillary chunk (text, a
  // colour profile) whole, warning only when it is too large: the ancillary chunks,
  // which the grey image does not use, are skipped unread (unknown ones are by default)
  static const png_byte kSkipped[] = "tEXt\0zTXt\0iTXt\0iCCP\0sPLT\0eXIf\0tIME\0pHYs\0gAMA\0cHRM\0sRGB\0bKGD\0"
                                     "hIST\0sBIT\0sCAL\0oFFs\0pCAL\0tRNS";
  png_set_keep_unknown_chunks(png, PNG_HANDLE_CHUNK_NEVER, kSkipped, static_cast<int>(sizeof kSkipped / 5));
  png_init_io(png, in.f);
  png_set_sig_bytes(png, 8);
  png_read_info(png, info);
  const png_uint_32 width = png_get_image_width(png, info), height = png_get_image_height(png, info);
  const int color = png_get_color_type(png, info), depth = png_get_bit_depth(png, info);
  if (width < kMinPngSidePx || height < kMinPngSidePx || width > kMaxPngSidePx || height > kMaxPngSidePx) {
    png_destroy_read_struct(&png, &info, nullptr);
    *error = "the image must be " + std::to_string(kMinPngSidePx) + " to " + std::to_string(kMaxPngSidePx) +
             " pixels on a side, got " + std::to_string(width) + " × " + std::to_string(height);
    return {};
  }
  // the transformations of OpenCV's PNG decoder for a grey 8-bit result
  if (depth == 16) png_set_strip_16(png);
  if (color == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if ((color & PNG_COLOR_MASK_COLOR) == 0 && depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (color & PNG_COLOR_MASK_COLOR) png_set_rgb_to_gray(png, 1, 0.299, 0.587);
  png_set_strip_alpha(png);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  if (png_get_rowbytes(png, info) != width) png_error(png, "unexpected row size after conversion to grey");
  image.create(static_cast<int>(height), static_cast<int>(width), CV_8UC1);
  rows.resize(height);
  for (png_uint_32 r = 0; r < height; ++r) rows[r] = image.ptr(static_cast<int>(r));
  png_read_image(png, rows.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return image;
}

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "EncodePng swaps 16-bit samples from little-endian");

std::vector<unsigned char> EncodePng(const cv::Mat& image) {
  if (!(image.depth() == CV_16U && image.channels() == 1) &&
      (image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3)))
    throw std::invalid_argument("EncodePng: an 8-bit grey or BGR image, or a 16-bit grey one, is needed");
  std::vector<unsigned char> bytes;
  std::string error;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &error, OnError, OnWarning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    throw std::runtime_error("EncodePng: out of memory");
  }
  std::vector<png_bytep> rows(static_cast<size_t>(image.rows));
  for (int r = 0; r < image.rows; ++r) rows[static_cast<size_t>(r)] = const_cast<png_bytep>(image.ptr(r));
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error("EncodePng: " + error);
  }
  png_set_write_fn(
      png, &bytes,
      [](png_structp p, png_bytep data, png_size_t n) {
        auto* out = static_cast<std::vector<unsigned char>*>(png_get_io_ptr(p));
        out->insert(out->end(), data, data + n);
      },
      nullptr);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.cols), static_cast<png_uint_32>(image.rows),
               image.depth() == CV_16U ? 16 : 8,
               image.channels() == 1 ? PNG_COLOR_TYPE_GRAY : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  if (image.channels() == 3) png_set_bgr(png);
  if (image.depth() == CV_16U) png_set_swap(png);  // PNG's 16-bit samples are big-endian
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return bytes;
}

}  // namespace twin::vision
