#include "render/image.h"

#include <png.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>

#include "core/io/output_file.h"

namespace camx::render {

namespace {

struct FileCloser {
  void operator()(FILE* f) const {
    if (f) std::fclose(f);
  }
};
using File = std::unique_ptr<FILE, FileCloser>;

}  // namespace

Status write_png(const Image& image, const std::string& path) {
  if (image.width <= 0 || image.height <= 0) return Error{"cannot write an empty image to " + path};
  const std::string tmp = path + ".tmp";
  File f(std::fopen(tmp.c_str(), "wb"));
  if (!f)
    return Error{"cannot write " + path + ": cannot create " + tmp + ": " + std::strerror(errno)};
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    return Error{"cannot write " + path + ": libpng could not start"};
  }
  std::vector<uint8_t> row(static_cast<size_t>(image.width) * 3);
  // libpng reports errors by longjmp; nothing with a destructor is created past this point
  if (setjmp(png_jmpbuf(png))) {
    const std::string why = errno ? std::strerror(errno) : "libpng failed";
    png_destroy_write_struct(&png, &info);
    f.reset();
    std::error_code rec;
    std::filesystem::remove(tmp, rec);
    return Error{"cannot write " + path + ": " + why};
  }
  errno = 0;
  png_init_io(png, f.get());
  png_set_IHDR(png, info, image.width, image.height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < image.height; ++y) {
    const uint8_t* p = image.at(0, y);
    for (int x = 0; x < image.width; ++x)
      for (int c = 0; c < 3; ++c) row[static_cast<size_t>(x) * 3 + c] = p[x * 4 + c];
    png_write_row(png, row.data());
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  const bool flushed = std::fflush(f.get()) == 0 && !std::ferror(f.get());
  const std::string why = errno ? std::strerror(errno) : "write failed";
  const bool closed = std::fclose(f.release()) == 0;
  if (!flushed || !closed) {
    std::error_code rec;
    std::filesystem::remove(tmp, rec);
    return Error{"cannot write " + path + ": " + (flushed ? std::strerror(errno) : why)};
  }
  return publish_file(tmp, path);
}

Result<Image> read_png(const std::string& path) {
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&img, path.c_str()))
    return Error{"cannot read PNG " + path + ": " + img.message};
  img.format = PNG_FORMAT_RGBA;
  Image out(static_cast<int>(img.width), static_cast<int>(img.height));
  if (!png_image_finish_read(&img, nullptr, out.rgba.data(), 0, nullptr)) {
    png_image_free(&img);
    return Error{"cannot read PNG " + path + ": " + img.message};
  }
  return out;
}

}  // namespace camx::render
