#pragma once
// Indexed-colour (palette) PNG label images, as Pascal VOC and most labelling tools write
// them: each pixel's byte is a class index, the palette gives its colour, so the file is both
// exact data and a picture. Through libpng (OpenCV expands palettes to colour on reading).
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "core/labels/class_table.h"

namespace tof::io {

struct IndexedImage {
  cv::Mat indices;           ///< CV_8UC1
  std::vector<labels::Rgb> palette;  ///< up to 256 entries
};

/// Writes CV_8UC1 or CV_16UC1 indices (all below 256) with a palette, atomically. Throws
/// InvalidArgumentError for a value of 256 or more, WriteError if the file cannot be written.
void writeIndexedPng(const std::string& path, const cv::Mat& indices, const std::vector<labels::Rgb>& palette);
/// Reads a palette PNG (or an 8-bit greyscale PNG, palette empty). BadInputError naming the file
/// for anything else or a damaged file.
IndexedImage readIndexedPng(const std::string& path);

/// The palette of a class table: entry id = the class's colour, unlabelled (0) black.
std::vector<labels::Rgb> paletteOf(const labels::ClassTable& classes);

}  // namespace tof::io
