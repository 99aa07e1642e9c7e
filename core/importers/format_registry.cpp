#include "core/importers/format_registry.h"

#include <filesystem>

#include "core/error/errors.h"

namespace fs = std::filesystem;

namespace tof::importers {

// The formats, one line each: X(factory), where formats/<format>.cpp defines
// `const FormatImporter& factory()`. Adding a format is its file and its line here.
#define TOF_EACH_IMPORT_FORMAT(X) \
  X(tumFormat)                    \
  X(imageFolderFormat)            \
  X(azureKinectFormat)            \
  X(azureMkvFormat)               \
  X(pcdFormat)                    \
  X(nyuFormat)                    \
  X(sunFormat)                    \
  X(washingtonFormat)             \
  X(clearGraspFormat)

#define TOF_DECLARE_FORMAT(factory) const FormatImporter& factory();
TOF_EACH_IMPORT_FORMAT(TOF_DECLARE_FORMAT)
#undef TOF_DECLARE_FORMAT

const std::vector<const FormatImporter*>& formatImporters() {
#define TOF_LIST_FORMAT(factory) &factory(),
  static const std::vector<const FormatImporter*> all = {TOF_EACH_IMPORT_FORMAT(TOF_LIST_FORMAT)};
#undef TOF_LIST_FORMAT
  return all;
}

std::string formatIdList() {
  std::string ids;
  for (const FormatImporter* f : formatImporters()) ids += (ids.empty() ? "" : ", ") + f->id();
  return ids;
}

const FormatImporter& formatNamed(const std::string& id) {
  for (const FormatImporter* f : formatImporters())
    if (f->id() == id) return *f;
  throw InvalidArgumentError("unknown import format '" + id + "' (known: auto, " + formatIdList() + ")");
}

const FormatImporter& formatFor(const std::string& source, const std::string& id) {
  return id == "auto" ? detectFormat(source) : formatNamed(id);
}

const FormatImporter& detectFormat(const std::string& source) {
  const bool file = fs::is_regular_file(source);
  for (const Evidence evidence : {Evidence::OwnFileType, Evidence::FolderLayout, Evidence::AnyDepthImages}) {
    if (file && evidence != Evidence::OwnFileType) break;  // only a format's own file type stands alone
    for (const FormatImporter* f : formatImporters())
      if (f->evidence() == evidence && f->detect(source)) return *f;
  }
  if (file)
    throw UnsupportedFormatError(source, "a single file can only be imported if it is a PCD cloud or an Azure Kinect .mkv "
                                         "recording; give the folder that holds the recording's images");
  throw UnsupportedFormatError(source, "no import format reads this folder");
}

}  // namespace tof::importers

// ---------------------------------------------------------------------------- public list

const std::vector<tof::importers::ImportFormatInfo>& tof::importers::importFormats() {
  static const std::vector<ImportFormatInfo> formats = [] {
    std::vector<ImportFormatInfo> v;
    for (const importers::FormatImporter* f : importers::formatImporters()) v.push_back({f->id(), f->description()});
    return v;
  }();
  return formats;
}
