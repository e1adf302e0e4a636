#pragma once
/// @file
/// Reading input files safely: regular files only, bounded in size, every failure a laserseq::Error that
/// names the file. Every reader of the library (contours, cell, plan, GTSPLIB, TOUR, STL) reads through
/// this, so that a directory, a FIFO nobody writes to, /dev/zero or a file of many gigabytes is refused
/// at once instead of hanging or exhausting memory.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace laserseq {

/// The largest input file of each kind, in bytes; a reader refuses a larger one with an error naming the
/// file, its size and the limit. Raise a field to read a larger file (the defaults are far above any file
/// of the reference cell, and bound the reader's memory to a few GB; see docs/file-formats.md).
struct ReadLimits {
  static constexpr std::uint64_t kMiB = std::uint64_t{1} << 20;  ///< bytes per MiB
  std::uint64_t contours = 64 * kMiB;   ///< contour files (laserseq/contours)
  std::uint64_t cell = 16 * kMiB;       ///< cell files (laserseq/cell)
  std::uint64_t plan = 256 * kMiB;      ///< plan files (laserseq/plan)
  std::uint64_t gtsplib = 1024 * kMiB;  ///< GTSPLIB instances
  std::uint64_t tour = 64 * kMiB;       ///< TSPLIB TOUR files
  std::uint64_t stl = 512 * kMiB;       ///< STL meshes
  /// The largest dense cost matrix a GTSPLIB instance may declare (DIMENSION² doubles), bytes: 4 GiB,
  /// about 23,000 nodes.
  std::uint64_t dense_matrix = 4096 * kMiB;
};

/// The bytes of `file`, a regular file of at most `max_bytes` bytes. `kind` names the kind of file in
/// messages ("contour", "STL", …). Throws laserseq::Error naming the file for a file that does not exist,
/// is not a regular file (a directory, FIFO, socket or device: it is not opened for reading, so nothing
/// blocks), cannot be opened or read, or is larger than `max_bytes`.
std::string read_input_file(const std::filesystem::path& file, std::uint64_t max_bytes, std::string_view kind);

}  // namespace laserseq
