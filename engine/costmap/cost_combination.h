#pragma once

#include <optional>
#include <string>

#include "costmap/costmap_2d.h"

namespace lidarmap::costmap {

// How a layer's own grid is combined into the master grid, cell by cell, inside a window
// [min_i, max_i) x [min_j, max_j). The layer grid must have the master's geometry. The names are
// costmap_2d's (CostmapLayer::updateWith*); nav2 adds the last two.
enum class CombinationMethod {
  // master = layer, wherever the layer knows something (layer != unknown).
  kOverwrite,
  // master = layer everywhere, unknown included (the static layer's default).
  kTrueOverwrite,
  // master = max(master, layer) where the layer knows something; an unknown master cell takes the
  // layer's value.
  kMaximum,
  // As kMaximum, but an unknown master cell stays unknown.
  kMaxWithoutUnknownOverwrite,
  // master = min(master + layer, 252) where the layer knows something; an unknown master cell
  // takes the layer's value.
  kAddition,
};

void updateWithOverwrite(Costmap2D& master, const Costmap2D& layer, int min_i, int min_j, int max_i,
                         int max_j);
void updateWithTrueOverwrite(Costmap2D& master, const Costmap2D& layer, int min_i, int min_j,
                             int max_i, int max_j);
void updateWithMax(Costmap2D& master, const Costmap2D& layer, int min_i, int min_j, int max_i,
                   int max_j);
void updateWithMaxWithoutUnknownOverwrite(Costmap2D& master, const Costmap2D& layer, int min_i,
                                          int min_j, int max_i, int max_j);
void updateWithAddition(Costmap2D& master, const Costmap2D& layer, int min_i, int min_j, int max_i,
                        int max_j);
// Dispatches to the function named by `method`.
void combine(CombinationMethod method, Costmap2D& master, const Costmap2D& layer, int min_i,
             int min_j, int max_i, int max_j);

// "overwrite", "true_overwrite", "maximum", "max_without_unknown_overwrite", "addition".
const char* formatCombinationMethod(CombinationMethod method);
// The names above, or costmap_2d's numbers for the obstacle layer's combination_method
// (0 overwrite, 1 maximum; nav2: 2 max without unknown overwrite); nullopt otherwise.
std::optional<CombinationMethod> parseCombinationMethod(const std::string& text);

}  // namespace lidarmap::costmap
