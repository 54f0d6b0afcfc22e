#include "io/image_io.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfIntAttribute.h>
#include <ImfOutputFile.h>
#include <ImfStdIO.h>
#include <png.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csetjmp>
#include <cstdio>

#include "core/error.h"
#include "io/atomic_file.h"

namespace anisamp {

void writeExr(const std::string& path, const GrayImage& image) {
  // Encoded in memory, then written like every other output (AtomicFile: an exclusively created
  // temporary with an unpredictable name, fsynced, renamed into place), so a planted symlink or
  // a failed write never touches another file or leaves a partial image.
  Imf::StdOSStream stream;
  try {
    Imf::Header header(image.width, image.height);
    header.channels().insert("Y", Imf::Channel(Imf::FLOAT));
    if (image.sets > 0) header.insert("anisampSets", Imf::IntAttribute(image.sets));
    Imf::OutputFile file(stream, header);  // completes the file (its offset table) when it closes
    Imf::FrameBuffer fb;
    fb.insert("Y", Imf::Slice(Imf::FLOAT, (char*)image.pixels.data(), sizeof(float),
                              sizeof(float) * image.width));
    file.setFrameBuffer(fb);
    file.writePixels(image.height);
  } catch (const std::exception& e) {
    throw InputError(path + ": cannot encode EXR (" + e.what() + ")");
  }
  writeFileAtomically(path, stream.str());
}

GrayImage readExr(const std::string& path) {
  try {
    Imf::InputFile file(path.c_str());
    const Imath::Box2i dw = file.header().dataWindow();
    GrayImage img;
    img.width = dw.max.x - dw.min.x + 1;
    img.height = dw.max.y - dw.min.y + 1;
    img.pixels.assign(std::size_t(img.width) * img.height, 0.0f);
    if (const auto* a = file.header().findTypedAttribute<Imf::IntAttribute>("anisampSets")) img.sets = a->value();
    std::string channel = "Y";
    const Imf::ChannelList& channels = file.header().channels();
    if (!channels.findChannel("Y")) {
      auto it = channels.begin();
      if (it == channels.end()) throw InputError(path + ": EXR has no channels");
      channel = it.name();
      if (++it != channels.end())
        throw InputError(path + ": EXR has several channels and none is named Y");
    }
    Imf::FrameBuffer fb;
    char* base = (char*)img.pixels.data() -
                 (std::ptrdiff_t(dw.min.x) + std::ptrdiff_t(dw.min.y) * img.width) * sizeof(float);
    fb.insert(channel, Imf::Slice(Imf::FLOAT, base, sizeof(float), sizeof(float) * img.width));
    file.setFrameBuffer(fb);
    file.readPixels(dw.min.y, dw.max.y);
    return img;
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(path + ": cannot read EXR (" + e.what() + ")");
  }
}

namespace {
void writePngRows(const std::string& path, int width, int height, int colorType, int channels,
                  const std::vector<uint8_t>& data) {
  AtomicFile out(path);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_write_struct(&png, &info);
    throw InputError(path + ": cannot initialize PNG writer");
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw InputError(path + ": PNG write failed");
  }
  png_init_io(png, out.stream());
  png_set_IHDR(png, info, width, height, 8, colorType, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < height; ++y)
    png_write_row(png, const_cast<png_bytep>(data.data() + std::size_t(y) * width * channels));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  out.commit();
}
}  // namespace

void writePng(const std::string& path, int width, int height, const std::vector<uint8_t>& gray) {
  writePngRows(path, width, height, PNG_COLOR_TYPE_GRAY, 1, gray);
}

void writePngRgb(const std::string& path, int width, int height, const std::vector<uint8_t>& rgb) {
  writePngRows(path, width, height, PNG_COLOR_TYPE_RGB, 3, rgb);
}

}  // namespace anisamp

namespace anisamp {

void writeTonePng(const std::string& path, const GrayImage& image, double white, int scale) {
  if (scale < 1) throw InputError(path + ": a PNG scale must be at least 1 (got " + std::to_string(scale) + ")");
  const int W = image.width * scale, H = image.height * scale;
  std::vector<uint8_t> g(std::size_t(W) * std::size_t(H));
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const double v = white > 0 ? std::clamp(double(image.at(x / scale, y / scale)) / white, 0.0, 1.0) : 0.0;
      g[std::size_t(y) * W + x] = uint8_t(std::lround(255.0 * std::pow(v, 1.0 / 2.2)));
    }
  writePng(path, W, H, g);
}

double rmseBetween(const GrayImage& a, const GrayImage& b, const std::string& what) {
  if (a.width != b.width || a.height != b.height)
    throw InputError(what + ": the images are " + std::to_string(a.width) + " x " + std::to_string(a.height) + " and " +
                     std::to_string(b.width) + " x " + std::to_string(b.height));
  double ss = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    const double e = double(a.pixels[i]) - double(b.pixels[i]);
    ss += e * e;
  }
  return a.pixels.empty() ? 0.0 : std::sqrt(ss / double(a.pixels.size()));
}

}  // namespace anisamp
