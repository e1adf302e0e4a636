// Private: the cell document as a JSON object, shared by cell files and plans that embed their cell.
#pragma once

#include <string>

#include "json_util.hpp"
#include "laserseq/io/cell_file.hpp"

namespace laserseq::io::detail {

// Reads a cell document (header, unit and all) at `root`; its unit goes into root's context.
CellDescription read_cell_node(const Node& root);
// The cell document for `c`.
OJson cell_json(const CellDescription& c, const WriteOptions& o);
// Throws laserseq::Error, prefixed with `where`, for a description read_cell would reject.
void validate_cell(const CellDescription& c, const std::string& where);

}  // namespace laserseq::io::detail
