#pragma once
// Core-internal: numeric arrays by name from MATLAB level 5 .mat files (what MATLAB's save
// -v6 / -v7 and scipy.io.savemat write), as YCB-Video's *-meta.mat files hold the depth
// scale and the camera matrix. Bounded and defensive: a file is read element by element,
// variables not asked for are skipped without reading (or inflating) their data, and every
// size is checked against the file before it is used.
#include <map>
#include <set>
#include <string>
#include <vector>

namespace tof::importers {

/// A real numeric array of any class (double, single, integers, logical), values converted to
/// double, in MATLAB's column-major order.
struct MatArray {
  std::vector<long> dims;
  std::vector<double> values;
  long rows() const { return dims.empty() ? 0 : dims[0]; }
  long cols() const { return dims.size() < 2 ? 1 : dims[1]; }
  /// The value at (row, col); InvalidArgumentError outside the array.
  double at(long row, long col) const;
};

/// Reads the variables named in `names` from a level 5 .mat file: uncompressed (miMATRIX) or
/// zlib-compressed (miCOMPRESSED) elements, either byte order. Names not in the file are absent
/// from the result. Throws FileNotFoundError, UnsupportedFormatError (a v4 or v7.3 HDF5 file)
/// or BadInputError naming the file (truncated, corrupt, or a named variable that is a struct,
/// cell, char, sparse or complex array).
std::map<std::string, MatArray> readMatArrays(const std::string& path, const std::set<std::string>& names);

}  // namespace tof::importers
