loftsman_layer(core SOURCES core/errors.cpp DEPS Eigen3::Eigen Threads::Threads)
loftsman_layer(tmesh SOURCES tmesh/tmesh.cpp DEPS loftsman_core)
loftsman_layer(basis SOURCES basis/bspline.cpp basis/bernstein.cpp DEPS loftsman_core)
loftsman_layer(knots
  SOURCES knots/knot_data.cpp knots/face_frames.cpp knots/parameterization.cpp knots/rule1.cpp knots/tspline.cpp
          knots/validate.cpp knots/builders.cpp knots/analysis_suitable.cpp
  DEPS loftsman_tmesh loftsman_basis)
# star: the surface around star points (D-patch), as dense extraction operators (algorithms.md 7).
loftsman_layer(star SOURCES star/d_patch.cpp star/face_rules.cpp star/star_region.cpp DEPS loftsman_knots)
loftsman_layer(extract SOURCES extract/support_walk.cpp extract/bezier_mesh.cpp extract/nurbs.cpp DEPS loftsman_knots loftsman_star)
loftsman_layer(eval SOURCES eval/evaluator.cpp eval/differential.cpp eval/surface_evaluator.cpp eval/element_grids.cpp eval/tessellate.cpp eval/closest_point.cpp DEPS loftsman_extract)
file(GLOB ops_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ops/*.cpp)
loftsman_layer(ops SOURCES ${ops_srcs} DEPS loftsman_eval)
loftsman_layer(io SOURCES io/model.cpp io/atomic_file.cpp io/isolated.cpp io/json_io.cpp io/mesh_io.cpp io/offsets.cpp io/tsm.cpp io/tsm_chart.cpp io/tsm_import.cpp io/tsm_export.cpp
  io/model_hull.cpp DEPS loftsman_eval loftsman_hull nlohmann_json::nlohmann_json)
find_package(OpenCASCADE REQUIRED)
loftsman_layer(io_occt SOURCES io_occt/occt_session.cpp io_occt/cad_format.cpp io_occt/cad_export.cpp io_occt/cad_import.cpp io_occt/mesh_read.cpp DEPS loftsman_io loftsman_extract TKernel TKMath TKG3d TKG2d TKBRep TKTopAlgo TKGeomBase TKGeomAlgo TKShHealing TKXSBase TKIGES TKSTEP TKSTEPBase TKSTEPAttr TKSTEP209 TKSTL TKRWMesh)
target_include_directories(loftsman_io_occt SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
# hull: sections, lines plan, hydrostatics, stability (issue 5) on the exact surface.
file(GLOB hull_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/hull/*.cpp)
if(hull_srcs)
  loftsman_layer(hull SOURCES ${hull_srcs} DEPS loftsman_eval)
endif()
loftsman_layer(examples SOURCES examples/demo_hull.cpp examples/catamaran.cpp examples/watercraft.cpp DEPS loftsman_io loftsman_ops)
