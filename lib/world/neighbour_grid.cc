#include "world/neighbour_grid.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace swarmproof::world {

void NeighbourGrid::Reset(double side_m, double cell_m, size_t points) {
  assert(side_m > 0 && cell_m > 0 && std::isfinite(side_m) && std::isfinite(cell_m));
  cell_m_ = cell_m;
  cells_ = std::max(1, static_cast<int>(std::ceil(side_m / cell_m)));
  head_.assign(static_cast<size_t>(cells_) * static_cast<size_t>(cells_), kNone);
  next_.assign(points, kNone);
  prev_.assign(points, kNone);
  cell_of_.assign(points, kNone);
}

int NeighbourGrid::Column(double v) const {
  // Written so that NaN lands in column 0 and no cast sees an out-of-range
  // double.
  if (!(v > 0)) return 0;
  const double c = v / cell_m_;
  if (c >= static_cast<double>(cells_ - 1)) return cells_ - 1;
  return static_cast<int>(c);
}

uint32_t NeighbourGrid::CellIndex(double x, double y) const {
  return static_cast<uint32_t>(Column(y) * cells_ + Column(x));
}

void NeighbourGrid::Move(size_t i, double x, double y) {
  assert(i < cell_of_.size());
  const uint32_t cell = CellIndex(x, y);
  const uint32_t old = cell_of_[i];
  if (cell == old) return;
  const auto me = static_cast<uint32_t>(i);
  if (old != kNone) {
    if (prev_[i] == kNone) {
      head_[old] = next_[i];
    } else {
      next_[prev_[i]] = next_[i];
    }
    if (next_[i] != kNone) prev_[next_[i]] = prev_[i];
  }
  prev_[i] = kNone;
  next_[i] = head_[cell];
  if (next_[i] != kNone) prev_[next_[i]] = me;
  head_[cell] = me;
  cell_of_[i] = cell;
}

template <typename Emit>
void NeighbourGrid::ForEachNear(double x, double y, double reach, Emit emit) const {
  // Widened by a nanometre: the caller's own rounding (x + dx, or a squared
  // distance against a squared bound) must never put a point it would accept
  // just outside the box.
  reach += 1e-9 + reach * 1e-12;
  const int x0 = Column(x - reach), x1 = Column(x + reach);
  const int y0 = Column(y - reach), y1 = Column(y + reach);
  for (int cy = y0; cy <= y1; ++cy) {
    for (int cx = x0; cx <= x1; ++cx) {
      for (uint32_t p = head_[static_cast<size_t>(cy * cells_ + cx)]; p != kNone; p = next_[p]) emit(p);
    }
  }
}

size_t NeighbourGrid::Near(double x, double y, double reach, std::span<uint32_t> out) const {
  assert(reach >= 0);
  size_t count = 0;
  ForEachNear(x, y, reach, [&](uint32_t p) {
    if (count < out.size()) out[count] = p;
    ++count;
  });
  if (count <= out.size()) std::sort(out.begin(), out.begin() + static_cast<std::ptrdiff_t>(count));
  return count;
}

void NeighbourGrid::Near(double x, double y, double reach, std::vector<uint32_t>* out) const {
  assert(reach >= 0 && out != nullptr);
  out->clear();
  ForEachNear(x, y, reach, [&](uint32_t p) { out->push_back(p); });
  std::sort(out->begin(), out->end());
}

}  // namespace swarmproof::world
