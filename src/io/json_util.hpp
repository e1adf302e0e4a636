// Private helpers of the JSON file readers and writers: a cursor over a parsed document that knows its
// JSON path, so that every error names the file and the exact value; unit handling; a compact printer.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "laserseq/core/detail/input_guard.hpp"
#include "laserseq/core/error.hpp"
#include "laserseq/core/types.hpp"
#include "laserseq/io/common.hpp"

namespace laserseq::io::detail {

using Json = nlohmann::json;
using OJson = nlohmann::ordered_json;

// The sense checks of values in files (docs/file-formats.md, "Value ranges"): larger values are typing
// errors or wrong units, and would make the planner's loops run for ever or its arithmetic overflow.
inline constexpr double kMaxLength = 100.0;             // m: any length, position or size in a cell
inline constexpr double kMaxLinearSpeed = 1000.0;       // m/s
inline constexpr double kMaxLinearAcceleration = 1e6;   // m/s²
inline constexpr double kMaxJointTurns = 10.0;          // |joint limit| in turns (3600°)
inline constexpr double kMaxAngularSpeedDeg = 360000.0; // °/s (1000 turns/s; a galvo mirror: ~35,000 °/s)
inline constexpr double kMaxAngularAccelerationDeg = 1e9;  // °/s²

// What every node of one document shares.
struct Context {
  std::string source;            // file name for messages
  Warnings* warnings = nullptr;  // null: unknown fields are errors
  double metres_per_unit = 1.0;  // set from the document's "unit"
};

// A value in a parsed document, with its JSON path.
class Node {
 public:
  Node(const Json& j, std::string path, Context& ctx) : j_(&j), path_(std::move(path)), ctx_(&ctx) {}

  [[nodiscard]] const Json& json() const { return *j_; }
  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] Context& context() const { return *ctx_; }
  // Throws laserseq::Error "<source>: <path>: <what>".
  [[noreturn]] void fail(const std::string& what) const;

  // Object access. `at` requires the member, `find` does not; both require an object.
  [[nodiscard]] Node at(std::string_view key) const;
  [[nodiscard]] std::optional<Node> find(std::string_view key) const;
  [[nodiscard]] bool has(std::string_view key) const;
  // Reports members not in `known` (error or warning, see common.hpp).
  void expect_fields(std::initializer_list<std::string_view> known) const;

  // Array access.
  [[nodiscard]] std::size_t size() const;
  [[nodiscard]] Node operator[](std::size_t i) const;
  void expect_size(std::size_t n) const;

  // Scalars.
  [[nodiscard]] double number() const;  // finite
  [[nodiscard]] double length() const { return number() * ctx_->metres_per_unit; }
  // A length (unit applied) with |value| <= kMaxLength m.
  [[nodiscard]] double bounded_length() const;
  // Three lengths (unit applied), each with |value| <= kMaxLength m: a position or a size.
  [[nodiscard]] Vec3 position() const;
  // A direction: three numbers, rescaled when their length would overflow or underflow a double.
  [[nodiscard]] Vec3 direction() const;
  // number() with lo <= value <= hi; `what` names the quantity and the range in the message.
  [[nodiscard]] double within(double lo, double hi, const std::string& what) const;
  [[nodiscard]] double angle() const;  // degrees in the file, rad returned
  [[nodiscard]] std::string string() const;
  [[nodiscard]] bool boolean() const;
  [[nodiscard]] std::int64_t integer() const;
  // An array of numbers (n of them unless n is 0), each scaled by `scale`.
  [[nodiscard]] std::vector<double> numbers(std::size_t n, double scale = 1.0) const;
  [[nodiscard]] Vec3 vec3(double scale) const;

 private:
  void expect_object() const;
  void expect_array() const;
  const Json* j_;
  std::string path_;
  Context* ctx_;
};

// A short rendering of a value for messages.
std::string describe(const Json& j);
// Parses text; a syntax error names the line and column.
Json parse_document(std::string_view text, const Context& ctx);
// Checks "format" and "version" (1 … newest) of a document's root object; returns the version.
std::int64_t check_header(const Node& root, std::string_view format, std::int64_t newest = 1);
// Reads the root's "unit" into the context and returns it.
LengthUnit read_unit(const Node& root);

// A pose object {"position": [...], "rpy_deg": [...] | "quaternion_wxyz": [...]}.
Pose read_pose(const Node& n);
OJson pose_json(const Pose& p, const WriteOptions& o);
// The number to write for a length v (m) or an angle (rad), unit conversion and rounding applied.
double out_length(double v, const WriteOptions& o);
double out_angle(double rad, const WriteOptions& o);
double out_number(double v, int decimals);
OJson out_lengths(const std::vector<double>& v, const WriteOptions& o);
OJson out_angles(const std::vector<double>& v, const WriteOptions& o);

// Two-space-indented JSON in which arrays of numbers stay on one line.
std::string pretty(const OJson& j);

// The text of a file of `kind` ("contour", "cell", "plan"), a regular file of at most max_bytes bytes.
std::string read_text_file(const std::filesystem::path& file, std::uint64_t max_bytes, std::string_view kind);

// Runs `read()`, turning nlohmann::json exceptions and the standard library's input failures (see
// core/detail/input_guard.hpp) into laserseq::Error naming `source`.
template <class Read>
decltype(auto) guard_json(std::string_view source, Read&& read) {
  return laserseq::detail::guard_input(source, [&]() -> decltype(auto) {
    try {
      return std::forward<Read>(read)();
    } catch (const Json::exception& e) {
      throw Error(std::string(source) + ": invalid JSON value: " + e.what());
    }
  });
}
void write_text_file(const std::filesystem::path& file, const std::string& text);

}  // namespace laserseq::io::detail
