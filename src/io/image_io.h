// Images: OpenEXR for data (one float32 channel "Y", exact values), PNG for eyes (8-bit gray).
// Thin adapters over OpenEXR and libpng; writes are atomic like every other output.
//
// Convention for spectrum images (spectra, targets, integrand spectra): side 2R+1, the DC term
// at the centre pixel (R, R); the first axis of the pair is horizontal with nu increasing to the
// right (column c <-> nu_0 = c - R), the second vertical with nu increasing upwards (row r <->
// nu_1 = R - r; row 0 is the top of the image).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace anisamp {

struct GrayImage {
  int width = 0, height = 0;
  std::vector<float> pixels;  // row-major, row 0 at the top
  int sets = 0;  // realizations averaged into a spectrum image (EXR attribute "anisampSets"), 0 if unknown
  float& at(int x, int y) { return pixels[std::size_t(y) * width + x]; }
  float at(int x, int y) const { return pixels[std::size_t(y) * width + x]; }
};

void writeExr(const std::string& path, const GrayImage& image);
// Reads the "Y" channel (or the only channel); InputError naming the file otherwise.
GrayImage readExr(const std::string& path);
// 8-bit gray PNG; values are clamped to [0, 255].
void writePng(const std::string& path, int width, int height, const std::vector<uint8_t>& gray);
// 8-bit RGB PNG (rgb has 3 bytes per pixel).
void writePngRgb(const std::string& path, int width, int height, const std::vector<uint8_t>& rgb);
// A radiance image for eyes: gray = 255 min(v / white, 1)^(1/2.2) (gamma 2.2; white <= 0: all
// black), each image pixel drawn as a square of `scale` x `scale` PNG pixels (nearest, so a
// 48 x 32 render can be looked at without a viewer's blur).
void writeTonePng(const std::string& path, const GrayImage& image, double white, int scale = 1);
// Root-mean-square difference of two images of the same size (InputError naming `what` if not).
double rmseBetween(const GrayImage& a, const GrayImage& b, const std::string& what);

}  // namespace anisamp
