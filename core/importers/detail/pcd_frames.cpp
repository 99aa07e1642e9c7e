#include "core/importers/detail/pcd_frames.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "core/error/errors.h"
#include "core/memory/memory_bound.h"

namespace tof::importers {

PcdHeader checkPcd(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileNotFoundError(path, "cannot open the PCD file");
  PcdHeader h;
  std::vector<int> sizes, counts;
  std::vector<std::string> fields, types;
  std::string line;
  bool sawData = false;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    std::string key;
    s >> key;
    if (key == "FIELDS") {
      for (std::string f; s >> f;) fields.push_back(f);
    } else if (key == "TYPE") {
      for (std::string t; s >> t;) types.push_back(t);
    } else if (key == "SIZE") {
      for (int v; s >> v;) sizes.push_back(v);
    } else if (key == "COUNT") {
      for (int v; s >> v;) counts.push_back(v);
    } else if (key == "WIDTH") {
      s >> h.width;
    } else if (key == "HEIGHT") {
      s >> h.height;
    } else if (key == "POINTS") {
      s >> h.points;
    } else if (key == "DATA") {
      s >> h.data;
      sawData = true;
      break;
    } else if (key != "VERSION" && key != "VIEWPOINT") {
      throw BadInputError(path, "not a PCD file (unexpected header line \"" + line.substr(0, 40) + "\")");
    }
  }
  if (!sawData) throw BadInputError(path, "PCD header has no DATA line (truncated or not a PCD file)");
  if (fields.empty() || sizes.size() != fields.size())
    throw BadInputError(path, "PCD header: FIELDS and SIZE do not list the same number of entries");
  if (counts.empty()) counts.assign(fields.size(), 1);
  if (counts.size() != fields.size()) throw BadInputError(path, "PCD header: COUNT does not match FIELDS");
  if (types.empty()) types.assign(fields.size(), "F");
  if (types.size() != fields.size()) throw BadInputError(path, "PCD header: TYPE does not match FIELDS");
  if (h.width <= 0 || h.height <= 0) throw BadInputError(path, "PCD header: WIDTH and HEIGHT must be positive");
  if (h.points != static_cast<long>(h.width) * h.height)
    throw BadInputError(path, "PCD header says POINTS " + std::to_string(h.points) + " but WIDTH x HEIGHT is " +
                                  std::to_string(static_cast<long>(h.width) * h.height));
  // Bounds that keep every size below in range: no field repeats more than kMaxCount times and
  // no point is larger than kMaxPointBytes (PCL's clouds have a few dozen bytes a point).
  constexpr long kMaxCount = 65536, kMaxPointBytes = 64 * 1024;
  long pointBytes = 0, values = 0;
  for (size_t i = 0; i < fields.size(); ++i) {
    const char t = types[i].size() == 1 ? types[i][0] : '?';
    const int z = sizes[i];
    if (!((t == 'F' && (z == 4 || z == 8)) || ((t == 'U' || t == 'I') && (z == 1 || z == 2 || z == 4 || z == 8))))
      throw BadInputError(path, "PCD header: field " + fields[i] + " has TYPE " + types[i] + " and SIZE " + std::to_string(z) +
                                    " (F 4/8, U or I 1/2/4/8 are read)");
    if (counts[i] < 1 || counts[i] > kMaxCount)
      throw BadInputError(path, "PCD header: field " + fields[i] + " has COUNT " + std::to_string(counts[i]) + " (1 to " +
                                    std::to_string(kMaxCount) + " are read)");
    h.fields.push_back({fields[i], t, z, counts[i], pointBytes});
    pointBytes += static_cast<long>(sizes[i]) * counts[i];
    values += counts[i];
    if (pointBytes > kMaxPointBytes)
      throw BadInputError(path, "PCD header: a point of more than " + std::to_string(kMaxPointBytes) + " bytes");
    if (fields[i] == "rgb" || fields[i] == "rgba") h.hasRgb = true;
    if (fields[i] == "intensity") h.hasIntensity = true;
  }
  const long headerEnd = static_cast<long>(in.tellg());
  h.pointBytes = pointBytes;
  h.dataOffset = headerEnd;
  const long fileSize = static_cast<long>(std::filesystem::file_size(path));
  const long available = std::max(0L, fileSize - headerEnd);
  // points x pointBytes may not fit a long (WIDTH and HEIGHT up to 2^31 each): compare by division.
  const std::string promise = "the header promises " + std::to_string(h.points) + " points of " +
                              std::to_string(pointBytes) + " bytes";
  if (h.data == "binary") {
    if (h.points > available / pointBytes)
      throw BadInputError(path, "truncated: " + promise + ", the file holds " + std::to_string(available) + " bytes of data");
  } else if (h.data == "binary_compressed") {
    // The block's unpacked size is a 32-bit number.
    if (h.points > static_cast<long>(UINT32_MAX) / pointBytes)
      throw BadInputError(path, promise + ": more than the 4 GiB a compressed block unpacks to");
    const long expected = h.points * pointBytes;
    std::uint32_t sizesLzf[2] = {0, 0};
    in.read(reinterpret_cast<char*>(sizesLzf), sizeof sizesLzf);
    if (!in) throw BadInputError(path, "truncated: no compressed block after the header");
    if (sizesLzf[1] != static_cast<std::uint32_t>(expected))
      throw BadInputError(path, "the compressed block unpacks to " + std::to_string(sizesLzf[1]) + " bytes, the header's " +
                                    std::to_string(h.points) + " points need " + std::to_string(expected));
    // LZF writes at most 264 bytes for 3 it reads (a back reference of the longest length): a
    // block claiming more is refused before the claimed size is allocated.
    if (expected / 88 > static_cast<long>(sizesLzf[0]))
      throw BadInputError(path, "the compressed block of " + std::to_string(sizesLzf[0]) + " bytes cannot unpack to the " +
                                    std::to_string(expected) + " bytes the header's " + std::to_string(h.points) +
                                    " points need (LZF unpacks at most 88 times its size)");
    if (fileSize - headerEnd - 8 < static_cast<long>(sizesLzf[0]))
      throw BadInputError(path, "truncated: the compressed block has " + std::to_string(fileSize - headerEnd - 8) +
                                    " of its " + std::to_string(sizesLzf[0]) + " bytes");
  } else if (h.data == "ascii") {
    // Each value is at least one character and a separator (the file's last may lack its own).
    if (h.points > (available + 1) / (2 * values))
      throw BadInputError(path, "truncated: " + promise + " (" + std::to_string(values) +
                                    " values each), more than the file's " + std::to_string(available) +
                                    " bytes of ascii data can hold");
    long lines = 0;
    for (std::string l; std::getline(in, l);)
      if (!l.empty() && l != "\r") ++lines;
    if (lines < h.points)
      throw BadInputError(path, "truncated: " + std::to_string(lines) + " of " + std::to_string(h.points) + " points");
  } else {
    throw UnsupportedFormatError(path, "PCD DATA \"" + h.data + "\" (expected ascii, binary or binary_compressed)");
  }
  return h;
}

namespace {

const PcdField* findField(const PcdHeader& h, const char* name) {
  for (const auto& f : h.fields)
    if (f.name == name) return &f;
  return nullptr;
}

float readFloat(const std::uint8_t* p, const PcdField& f) {
  p += f.offset;
  if (f.type == 'F' && f.size == 4) {
    float v;
    std::memcpy(&v, p, 4);
    return v;
  }
  if (f.type == 'F' && f.size == 8) {
    double v;
    std::memcpy(&v, p, 8);
    return static_cast<float>(v);
  }
  if (f.type == 'U' && f.size == 2) {
    std::uint16_t v;
    std::memcpy(&v, p, 2);
    return v;
  }
  if (f.type == 'U' && f.size == 1) return *p;
  return NAN;
}

/// liblzf's decompressor (what PCL's lzfDecompress is); false when the data is damaged.
bool lzfDecompress(const std::uint8_t* in, size_t inSize, std::uint8_t* out, size_t outSize) {
  const std::uint8_t* ip = in;
  const std::uint8_t* const inEnd = in + inSize;
  std::uint8_t* op = out;
  std::uint8_t* const outEnd = out + outSize;
  while (ip < inEnd) {
    unsigned ctrl = *ip++;
    if (ctrl < 32) {  // a literal run of ctrl + 1 bytes
      ++ctrl;
      if (static_cast<size_t>(outEnd - op) < ctrl || static_cast<size_t>(inEnd - ip) < ctrl) return false;
      std::memcpy(op, ip, ctrl);
      op += ctrl, ip += ctrl;
    } else {  // a back reference
      size_t len = ctrl >> 5;
      if (len == 7) {
        if (ip >= inEnd) return false;
        len += *ip++;
      }
      if (ip >= inEnd) return false;
      const size_t back = ((ctrl & 0x1f) << 8) + 1 + *ip++;
      len += 2;
      if (static_cast<size_t>(op - out) < back || static_cast<size_t>(outEnd - op) < len) return false;
      const std::uint8_t* ref = op - back;
      for (size_t k = 0; k < len; ++k) *op++ = *ref++;  // may overlap
    }
  }
  return op == outEnd;
}

/// One value of an ascii cloud into its binary slot, as PCL's reader converts it.
bool storeAscii(const std::string& token, const PcdField& f, std::uint8_t* slot) {
  const char* s = token.c_str();
  char* end = nullptr;
  if (f.type == 'F') {
    if (f.size == 4) {
      const float v = std::strtof(s, &end);
      std::memcpy(slot, &v, 4);
    } else {
      const double v = std::strtod(s, &end);
      std::memcpy(slot, &v, 8);
    }
  } else if (f.type == 'U') {
    const unsigned long long v = std::strtoull(s, &end, 10);
    std::memcpy(slot, &v, static_cast<size_t>(f.size));  // little-endian host: the low bytes
  } else {
    const long long v = std::strtoll(s, &end, 10);
    std::memcpy(slot, &v, static_cast<size_t>(f.size));
  }
  return end != s;
}

/// The cloud's points, point after point (the binary layout), whatever its DATA.
std::vector<std::uint8_t> readPoints(const std::string& path, const PcdHeader& h) {
  const size_t n = static_cast<size_t>(h.points), step = static_cast<size_t>(h.pointBytes);
  std::vector<std::uint8_t> points(n * step);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileNotFoundError(path, "cannot open the PCD file");
  in.seekg(h.dataOffset);
  if (h.data == "binary") {
    in.read(reinterpret_cast<char*>(points.data()), static_cast<std::streamsize>(points.size()));
    if (!in) throw BadInputError(path, "truncated: the point data ends early");
  } else if (h.data == "binary_compressed") {
    std::uint32_t sizes[2] = {0, 0};
    in.read(reinterpret_cast<char*>(sizes), sizeof sizes);
    std::vector<std::uint8_t> packed(sizes[0]);
    in.read(reinterpret_cast<char*>(packed.data()), static_cast<std::streamsize>(packed.size()));
    if (!in) throw BadInputError(path, "truncated: the compressed block ends early");
    std::vector<std::uint8_t> fieldMajor(points.size());
    if (!lzfDecompress(packed.data(), packed.size(), fieldMajor.data(), fieldMajor.size()))
      throw BadInputError(path, "the compressed point data is corrupt (LZF)");
    // binary_compressed stores each field's values for all points, field after field (PCL
    // leaves padding fields "_" out)
    size_t at = 0;
    for (const PcdField& f : h.fields) {
      if (f.name == "_") continue;
      const size_t bytes = static_cast<size_t>(f.size) * static_cast<size_t>(f.count);
      for (size_t i = 0; i < n; ++i, at += bytes)
        std::memcpy(points.data() + i * step + static_cast<size_t>(f.offset), fieldMajor.data() + at, bytes);
    }
  } else {
    std::string line;
    size_t i = 0;
    while (i < n && std::getline(in, line)) {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line.empty()) continue;
      std::istringstream s(line);
      std::string token;
      for (const PcdField& f : h.fields)
        for (int c = 0; c < f.count; ++c) {
          std::uint8_t* slot = points.data() + i * step + static_cast<size_t>(f.offset) + static_cast<size_t>(c * f.size);
          if (!(s >> token) || (f.name != "_" && !storeAscii(token, f, slot)))
            throw BadInputError(path, "point " + std::to_string(i) + " of the ascii data has no readable " + f.name + " value");
        }
      if (s >> token) throw BadInputError(path, "point " + std::to_string(i) + " of the ascii data has more values than FIELDS");
      ++i;
    }
    if (i < n) throw BadInputError(path, "truncated: " + std::to_string(i) + " of " + std::to_string(n) + " points");
  }
  return points;
}

}  // namespace

PcdFrame loadPcdFrame(const std::string& path) {
  const PcdHeader h = checkPcd(path);
  if (h.height <= 1)
    throw BadInputError(path, "the cloud is not organized (HEIGHT 1): it has no image grid to make a depth image from");
  const auto *fx = findField(h, "x"), *fy = findField(h, "y"), *fz = findField(h, "z");
  if (!fx || !fy || !fz) throw BadInputError(path, "the cloud has no x, y, z fields");
  const PcdField* rgb = findField(h, "rgb");
  if (!rgb) rgb = findField(h, "rgba");
  if (rgb && rgb->size != 4) throw BadInputError(path, "the cloud's " + rgb->name + " field is not 4 bytes");
  const PcdField* intensity = findField(h, "intensity");
  {
    // What the frame will hold at once: the points as read (and unpacked, for a compressed
    // block), the point grid, depth, colour and intensity: refused from the header when that is
    // more than the machine has (a binary file is bounded by its size, which can be as large).
    const double n = static_cast<double>(h.points), read = n * h.pointBytes * (h.data == "binary_compressed" ? 2 : 1);
    const double grid = n * (12 + 4 + (rgb ? 3 : 0) + (intensity ? 4 : 0));
    const double total = std::min(read + grid, 1.8e19);
    memory::checkFitsInMemory(path, static_cast<std::uint64_t>(total),
                              "a cloud of " + std::to_string(h.width) + " x " + std::to_string(h.height) + " points of " +
                          std::to_string(h.pointBytes) + " bytes");
  }
  const std::vector<std::uint8_t> data = readPoints(path, h);
  const int W = h.width, H = h.height;
  const size_t step = static_cast<size_t>(h.pointBytes);
  PcdFrame out;
  out.points.create(H, W, CV_32FC3);
  out.depth.create(H, W, CV_32FC1);
  if (rgb) out.colour.create(H, W, CV_8UC3);
  std::vector<float> inten;
  if (intensity) inten.resize(static_cast<size_t>(W) * H);
  float maxIntensity = 0;
  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) {
      const std::uint8_t* p = data.data() + (static_cast<size_t>(v) * static_cast<size_t>(W) + static_cast<size_t>(u)) * step;
      const float x = readFloat(p, *fx), y = readFloat(p, *fy), z = readFloat(p, *fz);
      const bool ok = std::isfinite(x) && std::isfinite(y) && std::isfinite(z) && z > 0;
      out.points.at<cv::Vec3f>(v, u) = ok ? cv::Vec3f(x, y, z) : cv::Vec3f(NAN, NAN, NAN);
      out.depth.at<float>(v, u) = ok ? z : NAN;
      if (rgb) {
        std::uint32_t packed;  // PCL packs 0x00RRGGBB into the bits of a float or uint32
        std::memcpy(&packed, p + rgb->offset, 4);
        out.colour.at<cv::Vec3b>(v, u) = cv::Vec3b(packed & 0xff, (packed >> 8) & 0xff, (packed >> 16) & 0xff);
      }
      if (intensity) {
        const float a = readFloat(p, *intensity);
        inten[static_cast<size_t>(v) * W + u] = a;
        if (std::isfinite(a)) maxIntensity = std::max(maxIntensity, a);
      }
    }
  }
  if (intensity) {
    // Intensity in [0, 1] (most drivers) is stretched to 16 bits; larger values are kept as they are.
    const float scale = maxIntensity <= 1.0f ? 65535.0f : 1.0f;
    out.amplitude.create(H, W, CV_16UC1);
    for (int i = 0; i < W * H; ++i) {
      const float a = inten[static_cast<size_t>(i)] * scale;
      out.amplitude.at<std::uint16_t>(i / W, i % W) =
          std::isfinite(a) ? static_cast<std::uint16_t>(std::clamp(a, 0.0f, 65535.0f) + 0.5f) : 0;
    }
  }
  return out;
}

Intrinsics fitPinhole(const cv::Mat& points, double& rmsPx) {
  // Two independent 2-parameter fits: u = fx a + cx with a = x/z, v = fy b + cy with b = y/z.
  Eigen::Matrix2d Au = Eigen::Matrix2d::Zero(), Av = Eigen::Matrix2d::Zero();
  Eigen::Vector2d bu = Eigen::Vector2d::Zero(), bv = Eigen::Vector2d::Zero();
  long n = 0;
  for (int v = 0; v < points.rows; ++v)
    for (int u = 0; u < points.cols; ++u) {
      const cv::Vec3f p = points.at<cv::Vec3f>(v, u);
      if (!std::isfinite(p[2]) || p[2] <= 0) continue;
      const double a = p[0] / p[2], b = p[1] / p[2];
      Au += Eigen::Vector2d(a, 1) * Eigen::RowVector2d(a, 1);
      bu += Eigen::Vector2d(a, 1) * u;
      Av += Eigen::Vector2d(b, 1) * Eigen::RowVector2d(b, 1);
      bv += Eigen::Vector2d(b, 1) * v;
      ++n;
    }
  if (n < 100) throw InvalidArgumentError("fewer than 100 valid points: cannot recover the camera from the cloud");
  const Eigen::Vector2d su = Au.ldlt().solve(bu), sv = Av.ldlt().solve(bv);
  double sq = 0;
  for (int v = 0; v < points.rows; ++v)
    for (int u = 0; u < points.cols; ++u) {
      const cv::Vec3f p = points.at<cv::Vec3f>(v, u);
      if (!std::isfinite(p[2]) || p[2] <= 0) continue;
      const double du = su[0] * p[0] / p[2] + su[1] - u, dv = sv[0] * p[1] / p[2] + sv[1] - v;
      sq += du * du + dv * dv;
    }
  rmsPx = std::sqrt(sq / static_cast<double>(n));
  return {su[0], sv[0], su[1], sv[1]};
}

}  // namespace tof::importers
