// The row walk (HorizonWalker::maxTangentsAlongRow): kRowLanes samples of a row in one azimuth as one
// walk, its lanes SIMD. One entry per instruction set: the baseline's in horizon_walk.cpp, each wider one
// in analysis/row_walk_<isa>.cpp, compiled for its set; the walker picks the widest this CPU runs, as the
// core's wide walk does (core/isa.h).
#pragma once

#include <hfembree/hfembree.h>

#include "core/hierarchy.h"
#include "core/isa.h"

#include <cstdint>

namespace hfe::analysis::detail {

// The lines a row walk takes at once.
constexpr int kRowLanes = 8;

struct RowWalk {
  const Heightfield& hf;
  const hfe::detail::TraversalGrid& grid;  // the walker's hierarchy over hf
  uint32_t i, j;                           // lane n's sample is (i + n, j), all of them in the grid
  const double* z0;                        // kRowLanes observers' heights
  double ux, uy;                           // the azimuth in cell units a metre
  double maxDistance, tanAccuracy;         // HorizonOptions::maxDistance, TangentSearch::tanAccuracy
  // Null, or each lane's distance to take first (the previous azimuth's maximum's; 0: none), replaced by
  // the distance of this walk's maximum (TangentSearch::lookFirst, a lane at a time).
  double* lookFirst;
};

// tangents[n]: lane n's largest tangent, as HorizonWalker::maxTangent's.
void rowTangentsSse2(const RowWalk& walk, double* tangents);
void rowTangentsAvx2(const RowWalk& walk, double* tangents);
void rowTangentsAvx512(const RowWalk& walk, double* tangents);

}  // namespace hfe::analysis::detail
