#pragma once
// A minimal reader of NumPy .npy files (C order, little-endian), enough for the example to read
// a frame saved with numpy.save: depth float32 (H, W), amplitude uint16 (H, W), colour uint8
// (H, W, 3).
#include <cstdint>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace npy {

struct Array {
  std::string dtype;                 // "<f4", "<u2", "|u1", ...
  std::vector<std::size_t> shape;
  std::vector<unsigned char> bytes;  // the data, C order

  template <class T>
  const T* as() const { return reinterpret_cast<const T*>(bytes.data()); }
};

inline Array read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open");
  char magic[8];
  if (!in.read(magic, 8) || std::memcmp(magic, "\x93NUMPY", 6) != 0) throw std::runtime_error(path + ": not a .npy file");
  std::uint32_t headerLength = 0;
  unsigned char len[4] = {0, 0, 0, 0};
  in.read(reinterpret_cast<char*>(len), magic[6] == 1 ? 2 : 4);
  headerLength = len[0] | (len[1] << 8) | (static_cast<std::uint32_t>(len[2]) << 16) | (static_cast<std::uint32_t>(len[3]) << 24);
  std::string header(headerLength, ' ');
  in.read(&header[0], static_cast<std::streamsize>(headerLength));
  auto after = [&](const std::string& key) {
    const auto at = header.find(key);
    if (at == std::string::npos) throw std::runtime_error(path + ": no " + key + " in the header");
    return at + key.size();
  };
  Array a;
  const auto d = header.find('\'', after("'descr':")) + 1;
  a.dtype = header.substr(d, header.find('\'', d) - d);
  if (header.compare(after("'fortran_order':"), 6, " False") != 0) throw std::runtime_error(path + ": Fortran order");
  std::size_t p = header.find('(', after("'shape':")) + 1, count = 1;
  while (header[p] != ')') {
    if (header[p] == ',' || header[p] == ' ') { ++p; continue; }
    std::size_t used = 0;
    a.shape.push_back(std::stoul(header.substr(p), &used));
    count *= a.shape.back();
    p += used;
  }
  const std::size_t itemSize = std::stoul(a.dtype.substr(2));
  a.bytes.resize(count * itemSize);
  if (!in.read(reinterpret_cast<char*>(a.bytes.data()), static_cast<std::streamsize>(a.bytes.size())))
    throw std::runtime_error(path + ": truncated");
  return a;
}

}  // namespace npy
