#pragma once
/** \file image_io.hpp \brief Reading map images (PGM/PPM/PNG, 8 or 16 bit, grey or colour) and writing 16-bit label PNGs. */
#include <cstdint>
#include <string>
#include <vector>

namespace knowbot {
namespace gridmap {

/** \brief An 8-bit grey image, row-major. */
struct GrayImage {
  int width = 0, height = 0;
  std::vector<uint8_t> pixels;
  int source_channels = 1;  ///< channels of the file (3 or 4: converted to grey by luminance)
  int source_depth = 8;     ///< bits per channel of the file (16: scaled to 8)
};

/** \brief Reads an image file as 8-bit grey. \throws GridMapError naming the file when it is missing or not an image. */
GrayImage readGrayImage(const std::string& path);

/** \brief Writes a 16-bit single-channel PNG. \throws GridMapError when it cannot be written. */
void writePng16(const std::string& path, int width, int height, const std::vector<uint16_t>& pixels);

/** \brief Reads a 16-bit single-channel PNG (e.g. areas.png). \throws GridMapError when it is not one. */
std::vector<uint16_t> readPng16(const std::string& path, int& width, int& height);

}  // namespace gridmap
}  // namespace knowbot
