#include "dem/neighbour_list.hpp"

#include <algorithm>
#include <cmath>

namespace sandflow::dem {

void CellGrid::setup(const Domain& d, real cutoff) {
  const Vec3 L = d.length();
  for (int a = 0; a < 3; ++a) {
    n[a] = std::max(1, static_cast<int>(std::floor(L[a] / cutoff)));
    lo[a] = d.lo[a];
    inv_size[a] = n[a] / L[a];
  }
}

namespace {
// The distinct cells next to (and including) c along one axis.
int axis_neighbours(int c, int n, bool periodic, int out[3]) {
  int k = 0;
  for (int off = -1; off <= 1; ++off) {
    int cc = c + off;
    if (periodic) cc = (cc + n) % n;
    else if (cc < 0 || cc >= n) continue;
    bool seen = false;
    for (int m = 0; m < k; ++m) seen = seen || out[m] == cc;
    if (!seen) out[k++] = cc;
  }
  return k;
}

// Counting sort of grain indices by key (stable): start[c] .. start[c+1] index into items.
void bin(const std::vector<std::uint32_t>& key, std::size_t nkeys, std::vector<std::uint32_t>& start,
         std::vector<std::uint32_t>& items) {
  start.assign(nkeys + 1, 0);
  for (auto k : key) ++start[k + 1];
  for (std::size_t c = 0; c < nkeys; ++c) start[c + 1] += start[c];
  items.resize(key.size());
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < key.size(); ++i) items[fill[key[i]]++] = static_cast<std::uint32_t>(i);
}
}  // namespace

std::vector<std::uint32_t> cell_order(const Particles& p, const CellGrid& g) {
  std::vector<std::uint32_t> key(p.size()), start, items;
  for (std::size_t i = 0; i < p.size(); ++i) key[i] = g.cell(p.x[i], p.y[i], p.z[i]);
  bin(key, g.count(), start, items);
  return items;
}

void NeighbourList::build(std::size_t rows, std::size_t n, const std::uint8_t* kind,
                          const real* r, const real* x, const real* y, const real* z,
                          const Domain& d, real skin, std::size_t lanes, int threads) {
  lanes_ = lanes;
  real rmax = 0;
  for (std::size_t i = 0; i < n; ++i) rmax = std::max(rmax, r[i]);
  grid_.setup(d, 2 * rmax + skin);
  cell_of_.resize(n);
  for (std::size_t i = 0; i < n; ++i) cell_of_[i] = grid_.cell(x[i], y[i], z[i]);
  bin(cell_of_, grid_.count(), cell_start_, cell_items_);

  const Vec3 L = d.length();
  const real Lx = d.periodic_x ? L.x : 0, iLx = d.periodic_x ? 1 / L.x : 0;
  const real Lz = d.periodic_z ? L.z : 0, iLz = d.periodic_z ? 1 / L.z : 0;
  const CellGrid& g = grid_;
  const auto fixed = static_cast<std::uint8_t>(Kind::fixed);

  // Visits the candidates of row i in a fixed order (stencil, then cell order), with their
  // squared centre distance.
  auto scan = [&](std::size_t i, auto&& take) {
    if (kind[i] == fixed) return;
    const int cx = g.axis_index(0, x[i]), cy = g.axis_index(1, y[i]), cz = g.axis_index(2, z[i]);
    int nx[3], ny[3], nz[3];
    const int kx = axis_neighbours(cx, g.n[0], d.periodic_x, nx);
    const int ky = axis_neighbours(cy, g.n[1], false, ny);
    const int kz = axis_neighbours(cz, g.n[2], d.periodic_z, nz);
    for (int a = 0; a < kx; ++a)
      for (int b = 0; b < ky; ++b)
        for (int c = 0; c < kz; ++c) {
          const std::size_t cell = (static_cast<std::size_t>(nx[a]) * g.n[1] + ny[b]) * g.n[2] + nz[c];
          for (std::uint32_t q = cell_start_[cell]; q < cell_start_[cell + 1]; ++q) {
            const std::uint32_t j = cell_items_[q];
            if (j == i) continue;
            real dx = x[i] - x[j], dy = y[i] - y[j], dz = z[i] - z[j];
            dx -= Lx * std::nearbyint(dx * iLx);
            dz -= Lz * std::nearbyint(dz * iLz);
            const real rc = r[i] + r[j] + skin;
            const real d2 = dx * dx + dy * dy + dz * dz;
            if (d2 < rc * rc) take(j, d2);
          }
        }
  };

  const std::size_t ng = (rows + lanes - 1) / lanes;
  rows_ = rows;
  length.assign(ng * lanes, 0);
  group_length.assign(ng, 0);
  group_start.assign(ng + 1, 0);
  // One scan per row: each thread keeps its rows' neighbours until the group widths, which
  // fix every row's slots, are known, then writes them. Its rows are the same in both loops
  // (schedule static over the same count), so a cursor finds each row's neighbours again.
#pragma omp parallel num_threads(threads)
  {
    std::vector<std::pair<real, std::uint32_t>> row;  // (gap between the surfaces, j)
    std::vector<std::uint32_t> mine;                  // this thread's rows, one after another
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < rows; ++i) {
      // Each row nearest first (ties by index): the pairs in contact come first, so that past
      // the group's last contact whole vectors of slots are open and the kernel skips their law.
      row.clear();
      scan(i, [&](std::uint32_t j, real d2) { row.emplace_back(std::sqrt(d2) - r[i] - r[j], j); });
      std::sort(row.begin(), row.end());
      length[i] = static_cast<std::uint32_t>(row.size());
      for (const auto& e : row) mine.push_back(e.second);
    }
#pragma omp single
    {
      entries_ = 0;
      for (std::size_t i = 0; i < rows; ++i) {
        group_length[i / lanes] = std::max(group_length[i / lanes], length[i]);
        entries_ += length[i];
      }
      for (std::size_t q = 0; q < ng; ++q)
        group_start[q + 1] = group_start[q] + group_length[q] * static_cast<std::uint32_t>(lanes);
      nbr.assign(group_start[ng], 0);
    }
    std::size_t at = 0;
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < rows; ++i) {
      std::size_t m = 0;
      for (; m < length[i]; ++m) nbr[slot(i, m)] = mine[at++];
      for (; m < group_length[i / lanes]; ++m) nbr[slot(i, m)] = static_cast<std::uint32_t>(i);
    }
  }
  group_start.pop_back();
}

}  // namespace sandflow::dem
