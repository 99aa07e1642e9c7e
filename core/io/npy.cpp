#include "core/io/npy.h"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <limits>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "core/error/errors.h"
#include "core/serial/atomic_file.h"

namespace tof::io {
namespace {

std::string header(const std::string& descr, const std::vector<long>& shape) {
  std::ostringstream s;
  s << "{'descr': '" << descr << "', 'fortran_order': False, 'shape': (";
  for (size_t i = 0; i < shape.size(); ++i) s << shape[i] << (shape.size() == 1 || i + 1 < shape.size() ? ", " : "");
  s << "), }";
  std::string h = s.str();
  // Magic (6) + version (2) + length (2) + header, padded with spaces to a multiple of 64, ending in \n.
  const size_t total = 10 + h.size() + 1;
  h.append((64 - total % 64) % 64, ' ');
  h.push_back('\n');
  std::string out("\x93NUMPY\x01\x00", 8);
  out.push_back(static_cast<char>(h.size() & 0xff));
  out.push_back(static_cast<char>(h.size() >> 8));
  return out + h;
}

struct Parsed {
  std::string descr;
  bool fortran = false;
  std::vector<long> shape;
  size_t dataOffset = 0;
};

Parsed parse(const std::string& bytes, const std::string& path) {
  if (bytes.size() < 10 || bytes.compare(0, 6, "\x93NUMPY") != 0) throw BadInputError(path, "not a NumPy .npy file");
  const int major = static_cast<unsigned char>(bytes[6]);
  size_t len = 0, start = 0;
  if (major == 1) {
    len = static_cast<unsigned char>(bytes[8]) | (static_cast<size_t>(static_cast<unsigned char>(bytes[9])) << 8);
    start = 10;
  } else if (major == 2 || major == 3) {
    if (bytes.size() < 12) throw BadInputError(path, "truncated .npy header");
    for (int i = 0; i < 4; ++i) len |= static_cast<size_t>(static_cast<unsigned char>(bytes[8 + static_cast<size_t>(i)])) << (8 * i);
    start = 12;
  } else {
    throw UnsupportedFormatError(path, ".npy format version " + std::to_string(major) + " is not supported");
  }
  if (bytes.size() < start + len) throw BadInputError(path, "truncated .npy header");
  const std::string h = bytes.substr(start, len);
  Parsed p;
  std::smatch m;
  if (!std::regex_search(h, m, std::regex(R"('descr':\s*'([^']+)')"))) throw BadInputError(path, ".npy header has no descr");
  p.descr = m[1];
  p.fortran = h.find("'fortran_order': True") != std::string::npos;
  if (!std::regex_search(h, m, std::regex(R"('shape':\s*\(([^)]*)\))"))) throw BadInputError(path, ".npy header has no shape");
  const std::string dims = m[1];
  const std::regex number(R"(-?\d+)");
  for (std::sregex_iterator it(dims.begin(), dims.end(), number), end; it != end; ++it) {
    long d = -1;
    try {
      d = std::stol(it->str());
    } catch (const std::out_of_range&) {
      throw BadInputError(path, ".npy header has a dimension out of range (shape (" + dims + "))");
    }
    if (d < 0) throw BadInputError(path, ".npy header has a negative dimension (shape (" + dims + "))");
    p.shape.push_back(d);
  }
  p.dataOffset = start + len;
  return p;
}

std::string shapeText(const std::vector<long>& shape) {
  std::string s = "(";
  for (size_t i = 0; i < shape.size(); ++i) s += std::to_string(shape[i]) + (i + 1 < shape.size() ? ", " : "");
  return s + (shape.size() == 1 ? ",)" : ")");
}

// What numpy calls a dtype ("<f4" -> float32), for messages.
std::string dtypeName(const std::string& descr) {
  static const std::pair<const char*, const char*> names[] = {
      {"f2", "float16"}, {"f4", "float32"}, {"f8", "float64"},   {"u1", "uint8"},      {"u2", "uint16"},
      {"u4", "uint32"},  {"u8", "uint64"},  {"i1", "int8"},      {"i2", "int16"},      {"i4", "int32"},
      {"i8", "int64"},   {"b1", "bool"},    {"c8", "complex64"}, {"c16", "complex128"}};
  const std::string code =
      descr.size() > 1 && std::string("<>|=").find(descr[0]) != std::string::npos ? descr.substr(1) : descr;
  for (const auto& [c, n] : names)
    if (code == c) return n;
  return "'" + descr + "'";
}

}  // namespace

void writeNpy(const std::string& path, const cv::Mat& m) {
  if (m.depth() != CV_32F || m.empty()) throw InvalidArgumentError("writeNpy writes non-empty float32 matrices");
  const std::vector<long> shape = m.channels() == 1 ? std::vector<long>{m.rows, m.cols} : std::vector<long>{m.rows, m.cols, m.channels()};
  std::string out = header("<f4", shape);
  const cv::Mat c = m.isContinuous() ? m : m.clone();
  out.append(reinterpret_cast<const char*>(c.data), c.total() * c.elemSize());
  serial::writeFileAtomic(path, out);
}

void writeNpy(const std::string& path, const std::vector<std::int32_t>& v) {
  std::string out = header("<i4", {static_cast<long>(v.size())});
  out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(std::int32_t));
  serial::writeFileAtomic(path, out);
}

cv::Mat readNpyFloatMatrix(const std::string& path) {
  const std::string bytes = serial::readFileBytes(path);
  const Parsed p = parse(bytes, path);
  if (p.descr != "<f4") throw BadInputError(path, "holds " + p.descr + ", expected float32 ('<f4')");
  if (p.fortran) throw BadInputError(path, "is in Fortran order; save it in C order");
  if (p.shape.size() != 2) throw BadInputError(path, "is not a 2D array");
  const size_t need = static_cast<size_t>(p.shape[0]) * static_cast<size_t>(p.shape[1]) * 4;
  if (bytes.size() < p.dataOffset + need) throw BadInputError(path, "is truncated (" + std::to_string(bytes.size() - p.dataOffset) + " of " + std::to_string(need) + " data bytes)");
  cv::Mat m(static_cast<int>(p.shape[0]), static_cast<int>(p.shape[1]), CV_32FC1);
  std::memcpy(m.data, bytes.data() + p.dataOffset, need);
  return m;
}

std::vector<std::int32_t> readNpyIntVector(const std::string& path) {
  const std::string bytes = serial::readFileBytes(path);
  const Parsed p = parse(bytes, path);
  if (p.shape.size() != 1) throw BadInputError(path, "is not a 1D array");
  const size_t n = static_cast<size_t>(p.shape[0]);
  std::vector<std::int32_t> v(n);
  if (p.descr == "<i4") {
    if (bytes.size() < p.dataOffset + 4 * n) throw BadInputError(path, "is truncated");
    std::memcpy(v.data(), bytes.data() + p.dataOffset, 4 * n);
  } else if (p.descr == "<i8") {
    if (bytes.size() < p.dataOffset + 8 * n) throw BadInputError(path, "is truncated");
    for (size_t i = 0; i < n; ++i) {
      std::int64_t x;
      std::memcpy(&x, bytes.data() + p.dataOffset + 8 * i, 8);
      v[i] = static_cast<std::int32_t>(x);
    }
  } else {
    throw BadInputError(path, "holds " + p.descr + ", expected int32 or int64");
  }
  return v;
}

cv::Size readNpyImageSize(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileNotFoundError(path, "array not found");
  std::string bytes(65536 + 12, '\0');  // numpy pads headers to 64 bytes; 64 KiB is far more than any holds
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  bytes.resize(static_cast<size_t>(in.gcount()));
  const Parsed p = parse(bytes, path);
  const bool hxw = p.shape.size() == 2 || (p.shape.size() == 3 && p.shape[2] == 1);
  if (!hxw) throw BadInputError(path, "has shape " + shapeText(p.shape) + "; expected an image, H x W or H x W x 1");
  constexpr long kMaxSide = 1L << 20;
  if (p.shape[0] < 1 || p.shape[1] < 1 || p.shape[0] > kMaxSide || p.shape[1] > kMaxSide)
    throw BadInputError(path, "has shape " + shapeText(p.shape) + ": not an image size");
  return {static_cast<int>(p.shape[1]), static_cast<int>(p.shape[0])};
}

cv::Mat readNpyImage(const std::string& path) {
  const std::string bytes = serial::readFileBytes(path);
  const Parsed p = parse(bytes, path);
  const std::string name = dtypeName(p.descr);
  // The stored type, its OpenCV depth and whether its bytes need swapping on this machine.
  const char order = p.descr.empty() ? '?' : p.descr[0];
  const std::string code = std::string("<>|=").find(order) != std::string::npos ? p.descr.substr(1) : p.descr;
  struct Kind {
    const char* code;
    int depth;
    size_t size;
  };
  static const Kind kinds[] = {{"f4", CV_32F, 4}, {"f8", CV_64F, 8}, {"u2", CV_16U, 2}, {"u1", CV_8U, 1},
                               {"b1", CV_8U, 1},  {"i2", CV_16S, 2}, {"i4", CV_32S, 4}, {"i8", CV_32S, 8}};
  const Kind* kind = nullptr;
  for (const auto& k : kinds)
    if (code == k.code) kind = &k;
  if (!kind)
    throw BadInputError(path,
                        "holds " + name + "; expected float32, float64, uint16, uint8, bool, int16, int32 or int64");
  const bool swap = order == '>' && kind->size > 1;
  const bool hxw = p.shape.size() == 2 || (p.shape.size() == 3 && p.shape[2] == 1);
  if (!hxw) throw BadInputError(path, "has shape " + shapeText(p.shape) + "; expected an image, H x W or H x W x 1");
  const long rows = p.shape[0], cols = p.shape[1];
  constexpr long kMaxSide = 1L << 20;
  if (rows < 1 || cols < 1 || rows > kMaxSide || cols > kMaxSide)
    throw BadInputError(path, "has shape " + shapeText(p.shape) + ": not an image size");
  const size_t n = static_cast<size_t>(rows) * static_cast<size_t>(cols), need = n * kind->size;
  if (bytes.size() < p.dataOffset + need)
    throw BadInputError(path, "is truncated (" + std::to_string(bytes.size() - p.dataOffset) + " of " +
                                  std::to_string(need) + " data bytes)");
  // Fortran order stores the transposed image: read it as W x H, then transpose.
  const int r = static_cast<int>(p.fortran ? cols : rows), c = static_cast<int>(p.fortran ? rows : cols);
  const char* data = bytes.data() + p.dataOffset;
  std::string swapped;
  if (swap) {
    swapped.assign(data, need);
    for (size_t i = 0; i < n; ++i) std::reverse(&swapped[i * kind->size], &swapped[i * kind->size] + kind->size);
    data = swapped.data();
  }
  cv::Mat m;
  if (std::string(kind->code) == "i8") {
    m.create(r, c, CV_32SC1);
    auto* out = m.ptr<std::int32_t>();
    for (size_t i = 0; i < n; ++i) {
      std::int64_t v;
      std::memcpy(&v, data + 8 * i, 8);
      if (v < std::numeric_limits<std::int32_t>::min() || v > std::numeric_limits<std::int32_t>::max())
        throw BadInputError(path, "holds int64 value " + std::to_string(v) + ", outside int32");
      out[i] = static_cast<std::int32_t>(v);
    }
  } else {
    m.create(r, c, CV_MAKETYPE(kind->depth, 1));
    std::memcpy(m.data, data, need);
    if (std::string(kind->code) == "b1")  // any non-zero byte is True: 0 and 1, as numpy's astype(uint8)
      for (size_t i = 0; i < n; ++i) m.data[i] = m.data[i] ? 1 : 0;
  }
  if (p.fortran) m = m.t();
  return m;
}

}  // namespace tof::io
