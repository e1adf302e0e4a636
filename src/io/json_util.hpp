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

#include "laserseq/core/types.hpp"
#include "laserseq/io/common.hpp"

namespace laserseq::io::detail {

using Json = nlohmann::json;
using OJson = nlohmann::ordered_json;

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

std::string read_text_file(const std::filesystem::path& file);
void write_text_file(const std::filesystem::path& file, const std::string& text);

}  // namespace laserseq::io::detail
