#include "costmap/cost_combination.h"

#include <algorithm>
#include <cassert>

namespace lidarmap::costmap {

namespace {

// Applies op(master_cell, layer_cell) to every cell of the clipped window.
template <typename Op>
void forWindow(Costmap2D& master, const Costmap2D& layer, int min_i, int min_j, int max_i,
               int max_j, Op op) {
  assert(master.sizeX() == layer.sizeX() && master.sizeY() == layer.sizeY());
  if (master.sizeX() != layer.sizeX() || master.sizeY() != layer.sizeY()) return;
  min_i = std::max(min_i, 0);
  min_j = std::max(min_j, 0);
  max_i = std::min(max_i, master.sizeX());
  max_j = std::min(max_j, master.sizeY());
  for (int j = min_j; j < max_j; ++j) {
    uint8_t* m = master.data() + master.index(0, j);
    const uint8_t* l = layer.data() + layer.index(0, j);
    for (int i = min_i; i < max_i; ++i) op(m[i], l[i]);
  }
}

}  // namespace

void updateWithOverwrite(Costmap2D& master, const Costmap2D& layer, int min_i, int min_j, int max_i,
                         int max_j) {
  forWindow(master, layer, min_i, min_j, max_i, max_j, [](uint8_t& m, uint8_t l) {
    if (l != kNoInformation) m = l;
  });
}

void updateWithTrueOverwrite(Costmap2D& master, const Costmap2D& layer, int min_i, int min_j,
                             int max_i, int max_j) {
  forWindow(master, layer, min_i, min_j, max_i, max_j, [](uint8_t& m, uint8_t l) { m = l; });
}

void updateWithMax(Costmap2D& master, const Costmap2D& layer, int min_i, int min_j, int max_i,
                   int max_j) {
  forWindow(master, layer, min_i, min_j, max_i, max_j, [](uint8_t& m, uint8_t l) {
    if (l == kNoInformation) return;
    if (m == kNoInformation || m < l) m = l;
  });
}

void updateWithMaxWithoutUnknownOverwrite(Costmap2D& master, const Costmap2D& layer, int min_i,
                                          int min_j, int max_i, int max_j) {
  forWindow(master, layer, min_i, min_j, max_i, max_j, [](uint8_t& m, uint8_t l) {
    if (l == kNoInformation || m == kNoInformation) return;
    if (m < l) m = l;
  });
}

void updateWithAddition(Costmap2D& master, const Costmap2D& layer, int min_i, int min_j, int max_i,
                        int max_j) {
  forWindow(master, layer, min_i, min_j, max_i, max_j, [](uint8_t& m, uint8_t l) {
    if (l == kNoInformation) return;
    if (m == kNoInformation) {
      m = l;
      return;
    }
    const int sum = int{m} + int{l};
    m = static_cast<uint8_t>(std::min(sum, kInscribedInflatedObstacle - 1));
  });
}

void combine(CombinationMethod method, Costmap2D& master, const Costmap2D& layer, int min_i,
             int min_j, int max_i, int max_j) {
  switch (method) {
    case CombinationMethod::kOverwrite:
      return updateWithOverwrite(master, layer, min_i, min_j, max_i, max_j);
    case CombinationMethod::kTrueOverwrite:
      return updateWithTrueOverwrite(master, layer, min_i, min_j, max_i, max_j);
    case CombinationMethod::kMaximum:
      return updateWithMax(master, layer, min_i, min_j, max_i, max_j);
    case CombinationMethod::kMaxWithoutUnknownOverwrite:
      return updateWithMaxWithoutUnknownOverwrite(master, layer, min_i, min_j, max_i, max_j);
    case CombinationMethod::kAddition:
      return updateWithAddition(master, layer, min_i, min_j, max_i, max_j);
  }
}

const char* formatCombinationMethod(CombinationMethod method) {
  switch (method) {
    case CombinationMethod::kOverwrite:
      return "overwrite";
    case CombinationMethod::kTrueOverwrite:
      return "true_overwrite";
    case CombinationMethod::kMaximum:
      return "maximum";
    case CombinationMethod::kMaxWithoutUnknownOverwrite:
      return "max_without_unknown_overwrite";
    case CombinationMethod::kAddition:
      return "addition";
  }
  return "maximum";
}

std::optional<CombinationMethod> parseCombinationMethod(const std::string& text) {
  if (text == "0" || text == "overwrite") return CombinationMethod::kOverwrite;
  if (text == "1" || text == "maximum" || text == "max") return CombinationMethod::kMaximum;
  if (text == "2" || text == "max_without_unknown_overwrite") {
    return CombinationMethod::kMaxWithoutUnknownOverwrite;
  }
  if (text == "true_overwrite") return CombinationMethod::kTrueOverwrite;
  if (text == "addition") return CombinationMethod::kAddition;
  return std::nullopt;
}

}  // namespace lidarmap::costmap
