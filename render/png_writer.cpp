#include "render/png_writer.h"

#include <png.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>

#include <unistd.h>

namespace turnlab::render {

namespace {

struct File {
  std::FILE* f = nullptr;
  ~File() {
    if (f != nullptr) std::fclose(f);
  }
};

[[noreturn]] void PngError(png_structp png, png_const_charp message) {
  auto* what = static_cast<std::string*>(png_get_error_ptr(png));
  *what = message;
  png_longjmp(png, 1);
}
void PngWarning(png_structp, png_const_charp) {}

// writes to an open file; returns an empty string or libpng's error
std::string Encode(std::FILE* f, const Image& image, int level) {
  std::string error;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &error, PngError, PngWarning);
  if (png == nullptr) return "png_create_write_struct failed";
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_write_struct(&png, nullptr);
    return "png_create_info_struct failed";
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return error.empty() ? "libpng error" : error;
  }
  png_init_io(png, f);
  png_set_compression_level(png, level);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width),
               static_cast<png_uint_32>(image.height), 8, PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < image.height; ++y) {
    png_write_row(png, image.rgba.data() + static_cast<std::size_t>(y) * image.width * 4);
  }
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return {};
}

}  // namespace

void WritePng(const std::filesystem::path& path, const Image& image, int compression_level) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgba.size() != static_cast<std::size_t>(image.width) * image.height * 4) {
    throw std::invalid_argument("WritePng " + path.string() + ": image of " +
                                std::to_string(image.width) + "x" + std::to_string(image.height) +
                                " with " + std::to_string(image.rgba.size()) +
                                " bytes is empty or inconsistent");
  }
  if (compression_level < 0 || compression_level > 9) {
    throw std::invalid_argument(
        "WritePng: compression_level = " + std::to_string(compression_level) + ": expected 0..9");
  }
  std::error_code ec;
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
  std::string tmp_name = path.filename().string();  // ".NAME.tmpPID" beside the target
  tmp_name.insert(tmp_name.begin(), '.');
  tmp_name += ".tmp" + std::to_string(getpid());
  const std::filesystem::path tmp = path.parent_path() / tmp_name;
  std::string error;
  {
    File file;
    file.f = std::fopen(tmp.c_str(), "wb");
    if (file.f == nullptr) {
      throw std::runtime_error("cannot write " + path.string() + ": " + std::strerror(errno));
    }
    error = Encode(file.f, image, compression_level);
    if (error.empty() && std::fflush(file.f) != 0) error = std::strerror(errno);
    const int rc = std::fclose(file.f);
    file.f = nullptr;
    if (error.empty() && rc != 0) error = std::strerror(errno);
  }
  if (error.empty()) {
    std::filesystem::rename(tmp, path, ec);
    if (ec) error = ec.message();
  }
  if (!error.empty()) {
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error("cannot write " + path.string() + ": " + error);
  }
}

Image ReadPng(const std::filesystem::path& path) {
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str())) {
    throw std::runtime_error("cannot read PNG " + path.string() + ": " + png.message);
  }
  png.format = PNG_FORMAT_RGBA;
  Image image;
  image.width = static_cast<int>(png.width);
  image.height = static_cast<int>(png.height);
  image.rgba.resize(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, image.rgba.data(), 0, nullptr)) {
    const std::string message = png.message;
    png_image_free(&png);
    throw std::runtime_error("cannot decode PNG " + path.string() + ": " + message);
  }
  return image;
}

}  // namespace turnlab::render
