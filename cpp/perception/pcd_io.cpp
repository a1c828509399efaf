// PCD files through PCL's own reader (ascii, binary, binary_compressed/LZF), made safe on bad files: the file
// is read into memory and the header's sizes are checked against it before PCL parses the body.
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>

#include "perception/frame.hpp"

namespace knowbot {
namespace perception {

namespace {

/** The few header numbers needed to bound the body's size, parsed before PCL allocates anything. */
struct HeaderSizes {
  unsigned long long points = 0, width = 0, height = 1, point_step = 0;
  std::string data;
};

HeaderSizes preParse(const std::string& buf, const std::string& path) {
  HeaderSizes h;
  std::istringstream in(buf.substr(0, std::min<size_t>(buf.size(), 1 << 16)));
  std::string line;
  std::vector<unsigned long long> sizes, counts;
  bool saw_data = false;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key.empty() || key[0] == '#') continue;
    unsigned long long v = 0;
    if (key == "SIZE" || key == "COUNT") {
      auto& out = key == "SIZE" ? sizes : counts;
      std::string tok;
      while (ls >> tok) {
        try {
          out.push_back(std::stoull(tok));
        } catch (const std::exception&) {
          throw PerceptionError("the PCD header's " + key + " line is not a list of numbers", path, key);
        }
      }
    } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
      std::string tok;
      ls >> tok;
      try {
        v = std::stoull(tok);
      } catch (const std::exception&) {
        throw PerceptionError("the PCD header's " + key + " is not a number", path, key);
      }
      (key == "WIDTH" ? h.width : key == "HEIGHT" ? h.height : h.points) = v;
    } else if (key == "DATA") {
      ls >> h.data;
      saw_data = true;
      break;
    }
  }
  if (!saw_data) throw PerceptionError("not a PCD file (no DATA line in the header)", path);
  if (counts.empty()) counts.assign(sizes.size(), 1);
  if (sizes.empty() || sizes.size() != counts.size())
    throw PerceptionError("the PCD header's SIZE and COUNT lines disagree", path, "SIZE");
  for (size_t k = 0; k < sizes.size(); ++k) {
    if (sizes[k] > 8 || counts[k] > (1u << 20)) throw PerceptionError("the PCD header has an impossible field size", path, "SIZE");
    h.point_step += sizes[k] * counts[k];
  }
  if (h.points == 0) h.points = h.width * h.height;
  if (h.width > (1ull << 31) || h.height > (1ull << 31) || h.points != h.width * h.height)
    throw PerceptionError("the PCD header's WIDTH x HEIGHT (" + std::to_string(h.width) + " x " +
                              std::to_string(h.height) + ") is not its POINTS (" + std::to_string(h.points) + ")",
                          path, "POINTS");
  return h;
}

uint32_t readU32(const std::string& buf, size_t at) {
  uint32_t v;
  std::memcpy(&v, buf.data() + at, 4);
  return v;
}

double fieldValue(const uint8_t* p, uint8_t datatype) {
  switch (datatype) {
    case pcl::PCLPointField::INT8: { int8_t v; std::memcpy(&v, p, 1); return v; }
    case pcl::PCLPointField::UINT8: return *p;
    case pcl::PCLPointField::INT16: { int16_t v; std::memcpy(&v, p, 2); return v; }
    case pcl::PCLPointField::UINT16: { uint16_t v; std::memcpy(&v, p, 2); return v; }
    case pcl::PCLPointField::INT32: { int32_t v; std::memcpy(&v, p, 4); return v; }
    case pcl::PCLPointField::UINT32: { uint32_t v; std::memcpy(&v, p, 4); return v; }
    case pcl::PCLPointField::FLOAT32: { float v; std::memcpy(&v, p, 4); return v; }
    case pcl::PCLPointField::FLOAT64: { double v; std::memcpy(&v, p, 8); return v; }
    default: return std::numeric_limits<double>::quiet_NaN();
  }
}

const pcl::PCLPointField* findField(const pcl::PCLPointCloud2& c, const std::string& name) {
  for (const auto& f : c.fields)
    if (f.name == name) return &f;
  return nullptr;
}

}  // namespace

Cloud readPcd(const std::string& path) {
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);  // errors are reported as PerceptionError instead
  std::ifstream file(path, std::ios::binary);
  if (!file) throw PerceptionError("cannot open the file (missing or unreadable)", path);
  std::string buf((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  if (buf.empty()) throw PerceptionError("the file is empty", path);
  const HeaderSizes hs = preParse(buf, path);
  const unsigned long long body = hs.points * hs.point_step;

  pcl::PCLPointCloud2 cloud;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0, data_type = 0;
  unsigned int data_idx = 0;
  pcl::PCDReader reader;
  std::istringstream header(buf);
  // Bound what PCL will allocate: a body can never be larger than what the file can hold.
  const bool fits = hs.data == "ascii" ? 2 * hs.points <= buf.size()
                    : hs.data == "binary_compressed" ? body <= 256ull * buf.size() + (1u << 20)
                    : body <= buf.size();
  if (!fits)
    throw PerceptionError("the file is truncated or its header is wrong: the header announces " +
                              std::to_string(hs.points) + " points, more than its " + std::to_string(buf.size()) +
                              " bytes can hold",
                          path, "POINTS");
  try {
    if (reader.readHeader(header, cloud, origin, orientation, version, data_type, data_idx) < 0)
      throw PerceptionError("not a valid PCD header", path);
    if (data_idx > buf.size()) throw PerceptionError("the PCD header runs past the end of the file", path);
    const unsigned long long expected = static_cast<unsigned long long>(cloud.point_step) * cloud.width * cloud.height;
    int rc = 0;
    if (data_type == 0) {
      // PCL stops quietly at the end of a short ascii body: count the data lines first.
      size_t lines = 0;
      std::istringstream count(buf.substr(data_idx));
      std::string line;
      while (std::getline(count, line))
        if (line.find_first_not_of(" \t\r") != std::string::npos) ++lines;
      if (lines < static_cast<size_t>(cloud.width) * cloud.height)
        throw PerceptionError("truncated ascii body: " + std::to_string(lines) + " of " +
                                  std::to_string(static_cast<size_t>(cloud.width) * cloud.height) + " points",
                              path, "DATA");
      std::istringstream in(buf.substr(data_idx));
      rc = reader.readBodyASCII(in, cloud, version);
    } else if (data_type == 1) {
      if (data_idx + expected > buf.size())
        throw PerceptionError("truncated binary body: " + std::to_string(buf.size() - data_idx) + " of " +
                                  std::to_string(expected) + " bytes",
                              path, "DATA");
      rc = reader.readBodyBinary(reinterpret_cast<const unsigned char*>(buf.data()), cloud, version, false, data_idx);
    } else {
      if (data_idx + 8 > buf.size()) throw PerceptionError("truncated binary_compressed body (no sizes)", path, "DATA");
      const uint32_t csize = readU32(buf, data_idx), usize = readU32(buf, data_idx + 4);
      if (data_idx + 8ull + csize > buf.size())
        throw PerceptionError("truncated binary_compressed body: " + std::to_string(buf.size() - data_idx - 8) +
                                  " of " + std::to_string(csize) + " compressed bytes",
                              path, "DATA");
      if (usize != expected)
        throw PerceptionError("corrupted binary_compressed body: it holds " + std::to_string(usize) +
                                  " bytes, the header needs " + std::to_string(expected),
                              path, "DATA");
      rc = reader.readBodyBinary(reinterpret_cast<const unsigned char*>(buf.data()), cloud, version, true, data_idx);
    }
    if (rc < 0) throw PerceptionError("corrupted PCD body (PCL could not decode it)", path, "DATA");
    if (cloud.data.size() != expected) throw PerceptionError("the PCD body does not match its header", path, "DATA");
  } catch (const PerceptionError&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw PerceptionError("the PCD header announces more data than fits in memory", path, "POINTS");
  } catch (const std::exception& e) {
    throw PerceptionError(std::string("PCL could not read the file: ") + e.what(), path);
  }

  const auto* fx = findField(cloud, "x");
  const auto* fy = findField(cloud, "y");
  const auto* fz = findField(cloud, "z");
  if (!fx || !fy || !fz) throw PerceptionError("the cloud has no x y z fields", path, "FIELDS");
  const auto* frgb = findField(cloud, "rgba");
  if (!frgb) frgb = findField(cloud, "rgb");
  const auto* flabel = findField(cloud, "label");

  Cloud out;
  out.width = static_cast<int>(cloud.width);
  out.height = static_cast<int>(cloud.height);
  out.encoding = data_type == 0 ? "ascii" : data_type == 1 ? "binary" : "binary_compressed";
  for (const auto& f : cloud.fields) out.fields.push_back(f.name);
  const size_t n = static_cast<size_t>(cloud.width) * cloud.height;
  out.xyz.resize(3 * n);
  if (frgb) out.rgb.resize(3 * n);
  if (flabel) out.label.resize(n);
  for (size_t k = 0; k < n; ++k) {
    const uint8_t* p = cloud.data.data() + k * cloud.point_step;
    out.xyz[3 * k] = static_cast<float>(fieldValue(p + fx->offset, fx->datatype));
    out.xyz[3 * k + 1] = static_cast<float>(fieldValue(p + fy->offset, fy->datatype));
    out.xyz[3 * k + 2] = static_cast<float>(fieldValue(p + fz->offset, fz->datatype));
    if (frgb) {
      uint32_t v;  // packed 0xAARRGGBB, stored as float or uint32: the bytes are what matter
      std::memcpy(&v, p + frgb->offset, 4);
      out.rgb[3 * k] = (v >> 16) & 0xff;
      out.rgb[3 * k + 1] = (v >> 8) & 0xff;
      out.rgb[3 * k + 2] = v & 0xff;
    }
    if (flabel) {
      const double l = fieldValue(p + flabel->offset, flabel->datatype);
      out.label[k] = std::isfinite(l) && l >= 0 ? static_cast<uint32_t>(l) : 0u;
    }
  }
  return out;
}

void writePcd(const std::string& path, const Cloud& c, const std::string& encoding) {
  const size_t n = static_cast<size_t>(c.width) * c.height;
  if (c.width <= 0 || c.height <= 0 || c.xyz.size() != 3 * n)
    throw PerceptionError("the cloud's xyz does not match width x height", path);
  pcl::PCLPointCloud2 cloud;
  cloud.width = c.width;
  cloud.height = c.height;
  cloud.is_dense = false;
  uint32_t offset = 0;
  auto add = [&](const std::string& name, uint8_t type) {
    pcl::PCLPointField f;
    f.name = name;
    f.offset = offset;
    f.datatype = type;
    f.count = 1;
    cloud.fields.push_back(f);
    offset += 4;
  };
  add("x", pcl::PCLPointField::FLOAT32);
  add("y", pcl::PCLPointField::FLOAT32);
  add("z", pcl::PCLPointField::FLOAT32);
  const bool has_rgb = c.rgb.size() == 3 * n, has_label = c.label.size() == n;
  if (has_rgb) add("rgba", pcl::PCLPointField::UINT32);
  if (has_label) add("label", pcl::PCLPointField::UINT32);
  cloud.point_step = offset;
  cloud.row_step = offset * cloud.width;
  cloud.data.resize(n * offset);
  for (size_t k = 0; k < n; ++k) {
    uint8_t* p = cloud.data.data() + k * offset;
    std::memcpy(p, &c.xyz[3 * k], 12);
    uint32_t o = 12;
    if (has_rgb) {
      const uint32_t v = 0xff000000u | (uint32_t(c.rgb[3 * k]) << 16) | (uint32_t(c.rgb[3 * k + 1]) << 8) | c.rgb[3 * k + 2];
      std::memcpy(p + o, &v, 4);
      o += 4;
    }
    if (has_label) std::memcpy(p + o, &c.label[k], 4);
  }
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  pcl::PCDWriter w;
  int rc;
  if (encoding == "ascii") rc = w.writeASCII(path, cloud, Eigen::Vector4f::Zero(), Eigen::Quaternionf::Identity(), 8);
  else if (encoding == "binary") rc = w.writeBinary(path, cloud);
  else if (encoding == "binary_compressed") rc = w.writeBinaryCompressed(path, cloud);
  else throw PerceptionError("unknown PCD encoding '" + encoding + "' (ascii, binary, binary_compressed)", path);
  if (rc < 0) throw PerceptionError("could not write the PCD file", path);
}

}  // namespace perception
}  // namespace knowbot
