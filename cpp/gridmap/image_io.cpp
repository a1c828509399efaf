#include "gridmap/image_io.hpp"

#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "gridmap/types.hpp"

namespace knowbot {
namespace gridmap {

GrayImage readGrayImage(const std::string& path) {
  std::ifstream probe(path, std::ios::binary);
  if (!probe) throw GridMapError(path + ": cannot open the image file (missing or unreadable)");
  probe.close();
  cv::Mat img;
  try {
    img = cv::imread(path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw GridMapError(path + ": not a readable image (" + e.what() + ")");
  }
  if (img.empty()) throw GridMapError(path + ": not an image OpenCV can decode (PGM, PPM, PNG, ...)");
  GrayImage out;
  out.source_channels = img.channels();
  out.source_depth = img.depth() == CV_16U ? 16 : 8;
  if (img.depth() == CV_16U) img.convertTo(img, CV_8U, 1.0 / 257.0);
  else if (img.depth() != CV_8U) throw GridMapError(path + ": unsupported pixel depth (need 8 or 16 bit)");
  cv::Mat gray;
  if (img.channels() == 1) gray = img;
  else if (img.channels() == 3) cv::cvtColor(img, gray, cv::COLOR_BGR2GRAY);
  else if (img.channels() == 4) cv::cvtColor(img, gray, cv::COLOR_BGRA2GRAY);
  else throw GridMapError(path + ": unsupported number of channels " + std::to_string(img.channels()));
  out.width = gray.cols;
  out.height = gray.rows;
  out.pixels.resize(static_cast<size_t>(gray.cols) * gray.rows);
  for (int r = 0; r < gray.rows; ++r)
    std::copy(gray.ptr<uint8_t>(r), gray.ptr<uint8_t>(r) + gray.cols, out.pixels.begin() + static_cast<size_t>(r) * gray.cols);
  return out;
}

void writePng16(const std::string& path, int width, int height, const std::vector<uint16_t>& pixels) {
  if (width <= 0 || height <= 0 || pixels.size() != static_cast<size_t>(width) * height)
    throw GridMapError(path + ": label image size does not match its pixels");
  cv::Mat m(height, width, CV_16UC1, const_cast<uint16_t*>(pixels.data()));
  bool ok = false;
  try {
    ok = cv::imwrite(path, m);
  } catch (const cv::Exception& e) {
    throw GridMapError(path + ": cannot write (" + e.what() + ")");
  }
  if (!ok) throw GridMapError(path + ": cannot write the PNG");
}

std::vector<uint16_t> readPng16(const std::string& path, int& width, int& height) {
  cv::Mat m = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (m.empty()) throw GridMapError(path + ": missing or not an image");
  if (m.type() != CV_16UC1) throw GridMapError(path + ": not a single-channel 16-bit image");
  width = m.cols;
  height = m.rows;
  std::vector<uint16_t> out(static_cast<size_t>(width) * height);
  for (int r = 0; r < height; ++r) std::copy(m.ptr<uint16_t>(r), m.ptr<uint16_t>(r) + width, out.begin() + static_cast<size_t>(r) * width);
  return out;
}

}  // namespace gridmap
}  // namespace knowbot
