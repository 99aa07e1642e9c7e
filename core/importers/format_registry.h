#pragma once
// Core-internal: the list of import formats, and the only place that looks a format up by name.
#include <string>
#include <vector>

#include "core/importers/format_importer.h"

namespace tof::importers {

/// Every format, in the order help texts list them.
const std::vector<const FormatImporter*>& formatImporters();

/// The format with this id; InvalidArgumentError listing the known ones otherwise.
const FormatImporter& formatNamed(const std::string& id);
/// The formats' ids, comma-separated, in the registry's order (for messages and help).
std::string formatIdList();

/// The format named `id`, or for "auto" the one detectFormat() finds.
const FormatImporter& formatFor(const std::string& source, const std::string& id);

/// The format of `source`: the formats are asked by evidence (format_importer.h), strongest
/// first, and within one kind in the list's order. UnsupportedFormatError for a single file no
/// format reads.
const FormatImporter& detectFormat(const std::string& source);

}  // namespace tof::importers
