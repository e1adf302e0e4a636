#pragma once
/// @file
/// Contour files (`"format": "laserseq/contours"`, version 1): the contours of a workpiece with their
/// process data, in the workpiece frame. See docs/file-formats.md.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "laserseq/core/input_file.hpp"
#include "laserseq/geometry/contour.hpp"
#include "laserseq/io/common.hpp"

namespace laserseq::io {

/// The contours of a contour file. Throws laserseq::Error naming the file and JSON path for malformed JSON,
/// a wrong format or version, a missing or mistyped field, an out-of-range value, a duplicate id or bad
/// geometry (see geometry::Contour), a value out of its range (docs/file-formats.md, "Value ranges"), a file
/// that is not a regular file or is larger than `limits.contours`; unknown fields as described in common.hpp.
std::vector<geometry::Contour> read_contours(const std::filesystem::path& file, Warnings* warnings = nullptr,
                                             const ReadLimits& limits = {});

/// read_contours from text; `source` names it in messages.
std::vector<geometry::Contour> parse_contours(std::string_view text, std::string_view source = "<contours>",
                                              Warnings* warnings = nullptr);

/// The text of a contour file for `contours`. Process data shared by every contour is written once at the
/// top; a single normal is written for a planar contour. Throws laserseq::Error for duplicate ids.
std::string format_contours(const std::vector<geometry::Contour>& contours, const WriteOptions& options = {});

/// Writes format_contours to `file`; throws laserseq::Error when it cannot be written.
void write_contours(const std::filesystem::path& file, const std::vector<geometry::Contour>& contours,
                    const WriteOptions& options = {});

/// Refuses contours whose points lie far closer together than the trajectory step (`resolution`, m): more
/// than 100× closer on average, for a contour of 100 segments or more. Such points only cost memory and time
/// (a 10⁶-point circle takes half a gigabyte before it is found unreachable). Throws laserseq::Error naming
/// `source`, the contour, its spacing and the resolution (and `option`, the setting that gives the resolution,
/// when not empty: "--resolution" for the tool), "resample it to fewer points". The tool, the C API and the
/// Python module call it on the contours they plan.
void check_point_spacing(const std::vector<geometry::Contour>& contours, double resolution, const std::string& source,
                         std::string_view option = {});

}  // namespace laserseq::io
