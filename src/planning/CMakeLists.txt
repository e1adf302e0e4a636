# laserseq::planning: the pipeline with the cell's checks (collision, line of sight, intertask moves, the
# plan checker), and the default pipeline for a cell description compiled once (CellPlanning). Links
# laserseq::collision (FCL) privately through it.
add_library(laserseq_planning
  cell_planning.cpp
)
add_library(laserseq::planning ALIAS laserseq_planning)
target_link_libraries(laserseq_planning PUBLIC laserseq::laserseq laserseq::collision)
set_target_properties(laserseq_planning PROPERTIES EXPORT_NAME planning POSITION_INDEPENDENT_CODE ON)
laserseq_set_warnings(laserseq_planning)
