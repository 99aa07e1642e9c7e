#include "core/importers/detail/mat_v5.h"

#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>

#include "core/error/errors.h"

namespace tof::importers {
namespace {

// Data types and array classes of the MAT-file Format (MathWorks, level 5).
enum : std::uint32_t {
  miINT8 = 1,
  miUINT8 = 2,
  miINT16 = 3,
  miUINT16 = 4,
  miINT32 = 5,
  miUINT32 = 6,
  miSINGLE = 7,
  miDOUBLE = 9,
  miINT64 = 12,
  miUINT64 = 13,
  miMATRIX = 14,
  miCOMPRESSED = 15,
};

constexpr size_t kHeaderBytes = 128;
// The part of a matrix element that holds its flags, dimensions and name: 16 + 8 + 4 x 32 dims
// + 8 + a 63-character name, rounded up.
constexpr size_t kMatrixHeadBytes = 512;
// The largest variable inflated or read (YCB-Video's biggest, vertmap, is 3.7 MB).
constexpr size_t kMaxVariableBytes = 256u << 20;
constexpr size_t kMaxElements = 100000;
constexpr std::uint32_t kOpaqueClass = 17;  // mxOPAQUE_CLASS: string, table, datetime, ...

size_t pad8(size_t n) { return (n + 7) & ~static_cast<size_t>(7); }

template <class T>
T load(const unsigned char* p, bool swap) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, p, sizeof(T));
  if (swap) std::reverse(b, b + sizeof(T));
  T v;
  std::memcpy(&v, b, sizeof(T));
  return v;
}

const char* className(std::uint32_t c) {
  switch (c) {
    case 1: return "cell array";
    case 2: return "struct";
    case 3: return "object";
    case 4: return "char array";
    case 5: return "sparse array";
    case 17: return "MATLAB object (string, table, datetime, ...)";
    default: return "array of unknown class";
  }
}

size_t typeSize(std::uint32_t type) {
  switch (type) {
    case miINT8:
    case miUINT8: return 1;
    case miINT16:
    case miUINT16: return 2;
    case miINT32:
    case miUINT32:
    case miSINGLE: return 4;
    case miDOUBLE:
    case miINT64:
    case miUINT64: return 8;
    default: return 0;
  }
}

double valueAt(const unsigned char* p, std::uint32_t type, bool swap) {
  switch (type) {
    case miINT8: return static_cast<std::int8_t>(*p);
    case miUINT8: return *p;
    case miINT16: return load<std::int16_t>(p, swap);
    case miUINT16: return load<std::uint16_t>(p, swap);
    case miINT32: return load<std::int32_t>(p, swap);
    case miUINT32: return load<std::uint32_t>(p, swap);
    case miSINGLE: return load<float>(p, swap);
    case miDOUBLE: return load<double>(p, swap);
    case miINT64: return static_cast<double>(load<std::int64_t>(p, swap));
    case miUINT64: return static_cast<double>(load<std::uint64_t>(p, swap));
    default: return 0;
  }
}

struct Element {
  std::uint32_t type = 0;
  size_t size = 0;
  const unsigned char* data = nullptr;
};

// One sub-element of a matrix at `pos` within [b, b + n); the small format (type and size in
// one 32-bit word, up to 4 bytes of data in the next) included. Advances `pos`.
Element nextElement(const unsigned char* b, size_t n, size_t& pos, bool swap, const std::string& where) {
  if (pos + 8 > n) throw BadInputError(where, "is truncated or corrupt (a matrix element ends early)");
  const std::uint32_t first = load<std::uint32_t>(b + pos, swap);
  Element e;
  if (first >> 16) {
    e.type = first & 0xffff;
    e.size = first >> 16;
    if (e.size > 4)
      throw BadInputError(where, "is corrupt (a small data element of " + std::to_string(e.size) + " bytes)");
    e.data = b + pos + 4;
    pos += 8;
    return e;
  }
  e.type = first;
  e.size = load<std::uint32_t>(b + pos + 4, swap);
  if (e.size > n - pos - 8) throw BadInputError(where, "is truncated or corrupt (a matrix element ends early)");
  e.data = b + pos + 8;
  pos = std::min(n, pos + 8 + pad8(e.size));
  return e;
}

struct MatrixHead {
  std::string name;
  std::uint32_t cls = 0;
  bool complex = false;
  std::vector<long> dims;
  size_t dataPos = 0;  // where the real part starts
};

// Flags, dimensions and name of a matrix element's data (without its tag).
MatrixHead parseHead(const unsigned char* b, size_t n, bool swap, const std::string& where) {
  MatrixHead h;
  size_t pos = 0;
  const Element flags = nextElement(b, n, pos, swap, where);
  if (flags.type != miUINT32 || flags.size != 8)
    throw BadInputError(where, "is corrupt (a matrix without array flags)");
  const std::uint32_t word = load<std::uint32_t>(flags.data, swap);
  h.cls = word & 0xff;
  h.complex = (word & 0x800) != 0;
  if (h.cls == kOpaqueClass) {  // no dimensions: its name, then its class name and data
    const Element name = nextElement(b, n, pos, swap, where);
    h.name.assign(reinterpret_cast<const char*>(name.data), name.size);
    throw BadInputError(where + " (variable " + h.name + ")", std::string("is a ") + className(h.cls) +
                                                                  ", expected a numeric array");
  }
  const Element dims = nextElement(b, n, pos, swap, where);
  if (dims.type != miINT32 || dims.size % 4 != 0 || dims.size < 8 || dims.size > 4 * 32)
    throw BadInputError(where, "is corrupt (a matrix without valid dimensions)");
  for (size_t i = 0; i < dims.size / 4; ++i) {
    const std::int32_t d = load<std::int32_t>(dims.data + 4 * i, swap);
    if (d < 0) throw BadInputError(where, "is corrupt (a negative dimension)");
    h.dims.push_back(d);
  }
  const Element name = nextElement(b, n, pos, swap, where);
  if (name.type != miINT8 && name.type != miUINT8) throw BadInputError(where, "is corrupt (a matrix without a name)");
  h.name.assign(reinterpret_cast<const char*>(name.data), name.size);
  h.dataPos = pos;
  return h;
}

// A matrix element's name without parsing the rest (MATLAB objects have no dimensions element);
// empty when its head is not what a matrix's is.
std::string variableName(const unsigned char* b, size_t n, bool swap) {
  try {
    size_t pos = 0;
    const Element flags = nextElement(b, n, pos, swap, "");
    if (flags.type != miUINT32 || flags.size != 8) return {};
    if ((load<std::uint32_t>(flags.data, swap) & 0xff) != kOpaqueClass) nextElement(b, n, pos, swap, "");  // dimensions
    const Element name = nextElement(b, n, pos, swap, "");
    if (name.type != miINT8 && name.type != miUINT8) return {};
    return std::string(reinterpret_cast<const char*>(name.data), name.size);
  } catch (const BadInputError&) {
    return {};
  }
}

MatArray parseArray(const unsigned char* b, size_t n, bool swap, const std::string& where) {
  const MatrixHead h = parseHead(b, n, swap, where);
  const std::string what = where + " (variable " + h.name + ")";
  if (h.cls < 6 || h.cls > 15)
    throw BadInputError(what, std::string("is a ") + className(h.cls) + ", expected a numeric array");
  if (h.complex) throw BadInputError(what, "is complex, expected a real numeric array");
  double count = 1;
  for (long d : h.dims) count *= static_cast<double>(d);
  size_t pos = h.dataPos;
  const Element real = nextElement(b, n, pos, swap, what);
  const size_t size = typeSize(real.type);
  if (size == 0) throw BadInputError(what, "holds data of type " + std::to_string(real.type) + ", not a number type");
  // MATLAB may store a double array in a smaller integer type when its values fit.
  if (static_cast<double>(real.size / size) != count || real.size % size != 0)
    throw BadInputError(what, "holds " + std::to_string(real.size / size) + " values for " +
                                  std::to_string(static_cast<long>(count)) + " elements");
  MatArray a;
  a.dims = h.dims;
  a.values.resize(real.size / size);
  for (size_t i = 0; i < a.values.size(); ++i) a.values[i] = valueAt(real.data + i * size, real.type, swap);
  return a;
}

// Inflates a zlib stream from `in`, `compressed` bytes long, into at most `limit` bytes. The output
// grows with what actually inflates (doubling from 64 KiB): a small file whose header claims a
// 256 MiB variable is refused without 256 MiB being allocated first (docs/reliability.md).
std::vector<unsigned char> inflateFrom(std::istream& in, size_t compressed, size_t limit, const std::string& where,
                                       bool& complete) {
  std::vector<unsigned char> out(std::min<size_t>(limit, 1u << 16)), chunk;
  z_stream z{};
  if (inflateInit(&z) != Z_OK) throw BadInputError(where, "cannot start zlib");
  z.next_out = out.data();
  z.avail_out = static_cast<uInt>(out.size());
  size_t left = compressed;
  int rc = Z_OK;
  while (rc != Z_STREAM_END) {
    if (z.avail_out == 0) {
      if (out.size() >= limit) break;
      const size_t done = out.size();
      out.resize(std::min(limit, 2 * done));
      z.next_out = out.data() + done;
      z.avail_out = static_cast<uInt>(out.size() - done);
    }
    if (z.avail_in == 0) {
      if (left == 0) break;
      chunk.resize(std::min<size_t>(left, 1u << 16));
      in.read(reinterpret_cast<char*>(chunk.data()), static_cast<std::streamsize>(chunk.size()));
      if (!in) {
        inflateEnd(&z);
        throw BadInputError(where, "is truncated (a compressed variable ends early)");
      }
      left -= chunk.size();
      z.next_in = chunk.data();
      z.avail_in = static_cast<uInt>(chunk.size());
    }
    rc = inflate(&z, Z_NO_FLUSH);
    if (rc != Z_OK && rc != Z_STREAM_END && rc != Z_BUF_ERROR) {
      inflateEnd(&z);
      throw BadInputError(where, std::string("is corrupt (a compressed variable does not inflate: ") +
                                     (z.msg ? z.msg : "zlib error") + ")");
    }
    if (rc == Z_BUF_ERROR && z.avail_in == 0 && left == 0) break;
  }
  complete = rc == Z_STREAM_END;
  out.resize(out.size() - z.avail_out);
  inflateEnd(&z);
  return out;
}

}  // namespace

namespace {

using VariableSink = std::function<void(const std::string& name, const unsigned char* data, size_t size, bool swap)>;

// The top-level scan: each variable named in `names` is read (inflated) whole and handed to `sink`
// as its matrix data without the tag; the others are passed over unparsed.
void readVariables(const std::string& path, const std::set<std::string>& names, const VariableSink& sink) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw FileNotFoundError(path, ".mat file not found");
  const size_t fileSize = static_cast<size_t>(std::filesystem::file_size(path, ec));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileNotFoundError(path, "cannot open the .mat file");
  unsigned char head[kHeaderBytes] = {};
  in.read(reinterpret_cast<char*>(head), kHeaderBytes);
  const std::string text(reinterpret_cast<const char*>(head), in ? 116 : 0);
  if (text.rfind("MATLAB 7.3", 0) == 0)
    throw UnsupportedFormatError(path, "is a MATLAB v7.3 (HDF5) .mat file; save it with -v7 (or scipy.io.savemat)");
  if (!in || text.rfind("MATLAB 5.0 MAT-file", 0) != 0)
    throw UnsupportedFormatError(path, "is not a MATLAB level 5 .mat file (MATLAB -v6/-v7, scipy.io.savemat)");
  bool swap = false;
  if (head[126] == 'I' && head[127] == 'M')
    swap = false;
  else if (head[126] == 'M' && head[127] == 'I')
    swap = true;
  else
    throw BadInputError(path, "is corrupt (no byte order mark in the .mat header)");
  const std::uint16_t version = load<std::uint16_t>(head + 124, swap);
  if (version != 0x0100)
    throw UnsupportedFormatError(path, "is a .mat file of version " + std::to_string(version) + ", not 5");

  size_t pos = kHeaderBytes, found = 0;
  for (size_t count = 0; pos + 8 <= fileSize && found < names.size(); ++count) {
    if (count >= kMaxElements)
      throw BadInputError(path, "has more than " + std::to_string(kMaxElements) + " variables");
    unsigned char tag[8];
    in.seekg(static_cast<std::streamoff>(pos));
    in.read(reinterpret_cast<char*>(tag), 8);
    if (!in) throw BadInputError(path, "is truncated (at byte " + std::to_string(pos) + ")");
    const std::uint32_t type = load<std::uint32_t>(tag, swap);
    const size_t size = load<std::uint32_t>(tag + 4, swap);
    const std::string where = path + " (byte " + std::to_string(pos) + ")";
    if (type >> 16) throw BadInputError(where, "is corrupt (a small data element at the top level)");
    if (size > fileSize - pos - 8)
      throw BadInputError(path, "is truncated (a variable of " + std::to_string(size) + " bytes at byte " +
                                    std::to_string(pos) + ", the file has " + std::to_string(fileSize - pos - 8) +
                                    " more)");
    if (type == miMATRIX) {
      std::vector<unsigned char> b(std::min(size, kMatrixHeadBytes));
      in.read(reinterpret_cast<char*>(b.data()), static_cast<std::streamsize>(b.size()));
      if (!in) throw BadInputError(where, "is truncated");
      // variables not asked for are passed over unparsed (whatever their class)
      const std::string name = variableName(b.data(), b.size(), swap);
      if (!name.empty() && names.count(name)) {
        if (size > kMaxVariableBytes) throw BadInputError(path, "variable " + name + " is larger than 256 MiB");
        b.resize(size);
        in.seekg(static_cast<std::streamoff>(pos + 8));
        in.read(reinterpret_cast<char*>(b.data()), static_cast<std::streamsize>(size));
        if (!in) throw BadInputError(where, "is truncated");
        sink(name, b.data(), b.size(), swap);
        ++found;
      }
      pos += 8 + pad8(size);
    } else if (type == miCOMPRESSED) {
      // The first bytes inflated hold the matrix's tag and name; inflate the rest only if asked for.
      bool complete = false;
      std::vector<unsigned char> b = inflateFrom(in, size, 8 + kMatrixHeadBytes, where, complete);
      if (b.size() >= 8 && load<std::uint32_t>(b.data(), swap) == miMATRIX) {
        const size_t inner = load<std::uint32_t>(b.data() + 4, swap);
        const std::string name = variableName(b.data() + 8, std::min(inner, b.size() - 8), swap);
        if (!name.empty() && names.count(name)) {
          if (inner > kMaxVariableBytes) throw BadInputError(path, "variable " + name + " is larger than 256 MiB");
          in.seekg(static_cast<std::streamoff>(pos + 8));
          b = inflateFrom(in, size, 8 + inner, where, complete);
          if (b.size() != 8 + inner) throw BadInputError(where, "is corrupt (variable " + name + " inflates short)");
          sink(name, b.data() + 8, inner, swap);
          ++found;
        }
      } else if (b.size() < 8) {
        throw BadInputError(where, "is corrupt (an empty compressed variable)");
      }
      pos += 8 + size;  // compressed elements are not padded
    } else {
      pos += 8 + pad8(size);
    }
  }
}

constexpr int kMaxNesting = 16;

// A matrix element's data (flags onwards) of any class, cells and structs recursively.
MatValue parseValue(const unsigned char* b, size_t n, bool swap, const std::string& where, int depth) {
  if (depth > kMaxNesting) throw BadInputError(where, "nests cells or structs more than " + std::to_string(kMaxNesting) + " deep");
  MatValue v;
  if (n == 0) return v;  // an empty matrix element: []
  const MatrixHead h = parseHead(b, n, swap, where);
  v.dims = h.dims;
  double count = 1;
  for (long d : h.dims) count *= static_cast<double>(d);
  if (count > static_cast<double>(n)) throw BadInputError(where, "is corrupt (more elements than bytes)");
  size_t pos = h.dataPos;
  auto child = [&](const std::string& what) {
    const Element e = nextElement(b, n, pos, swap, where);
    if (e.type != miMATRIX) throw BadInputError(where, "is corrupt (" + what + " is not a matrix element)");
    return parseValue(e.data, e.size, swap, where, depth + 1);
  };
  switch (h.cls) {
    case 1: {  // cell array
      v.kind = MatValue::Kind::Cell;
      for (long i = 0; i < static_cast<long>(count); ++i) v.items.push_back(child("a cell"));
      return v;
    }
    case 2: {  // struct array: field name length, the names, then every element's fields
      v.kind = MatValue::Kind::Struct;
      const Element len = nextElement(b, n, pos, swap, where);
      const Element names = nextElement(b, n, pos, swap, where);
      if (len.type != miINT32 || len.size != 4) throw BadInputError(where, "is corrupt (a struct without its field name length)");
      const auto width = static_cast<size_t>(load<std::int32_t>(len.data, swap));
      if (width == 0 || width > 64 || names.size % width != 0) throw BadInputError(where, "is corrupt (struct field names)");
      for (size_t f = 0; f < names.size / width; ++f) {
        const char* p = reinterpret_cast<const char*>(names.data) + f * width;
        v.fieldNames.emplace_back(p, strnlen(p, width));
      }
      for (long i = 0; i < static_cast<long>(count); ++i)
        for (const auto& f : v.fieldNames) v.items.push_back(child("field " + f));
      return v;
    }
    case 4: {  // char array (UTF-16 code units or UTF-8 bytes; kept as bytes below 256)
      v.kind = MatValue::Kind::Char;
      const Element data = nextElement(b, n, pos, swap, where);
      const size_t size = data.type == miUINT16 || data.type == miINT16 ? 2 : 1;
      for (size_t i = 0; i + size <= data.size; i += size) {
        const double c = valueAt(data.data + i, size == 2 ? miUINT16 : miUINT8, swap);
        v.text.push_back(c < 256 ? static_cast<char>(static_cast<unsigned char>(c)) : '?');
      }
      return v;
    }
    default: {
      v.kind = MatValue::Kind::Numeric;
      v.numbers = parseArray(b, n, swap, where).values;
      return v;
    }
  }
}

}  // namespace

std::map<std::string, MatArray> readMatArrays(const std::string& path, const std::set<std::string>& names) {
  std::map<std::string, MatArray> out;
  readVariables(path, names, [&](const std::string& name, const unsigned char* data, size_t size, bool swap) {
    out[name] = parseArray(data, size, swap, path);
  });
  return out;
}

std::optional<MatValue> readMatValue(const std::string& path, const std::string& name) {
  std::optional<MatValue> out;
  readVariables(path, {name}, [&](const std::string&, const unsigned char* data, size_t size, bool swap) {
    out = parseValue(data, size, swap, path + " (variable " + name + ")", 0);
  });
  return out;
}

const MatValue* MatValue::field(size_t element, const std::string& name) const {
  if (kind != Kind::Struct) return nullptr;
  for (size_t f = 0; f < fieldNames.size(); ++f)
    if (fieldNames[f] == name) {
      const size_t i = element * fieldNames.size() + f;
      return i < items.size() ? &items[i] : nullptr;
    }
  return nullptr;
}

size_t MatValue::elements() const {
  if (kind == Kind::Struct) return fieldNames.empty() ? 0 : items.size() / fieldNames.size();
  if (kind == Kind::Cell) return items.size();
  if (kind == Kind::Char) return text.size();
  return numbers.size();
}


double MatArray::at(long row, long col) const {
  if (row < 0 || col < 0 || row >= rows() || col >= cols() || static_cast<size_t>(row + col * rows()) >= values.size())
    throw InvalidArgumentError("MatArray::at(" + std::to_string(row) + ", " + std::to_string(col) + ") outside its " +
                               std::to_string(rows()) + "x" + std::to_string(cols()) + " values");
  return values[static_cast<size_t>(row + col * rows())];
}

}  // namespace tof::importers
