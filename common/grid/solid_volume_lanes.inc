// blast::grid — the two passes of SolidVolumeMap that run in four SIMD lanes: each node's
// cell (locate), and the triangles inside one cell (add_in_cell). Included twice by
// solid_volume.cpp, inside `namespace avx2` under `#pragma GCC target("avx2")` and inside
// `namespace sse2` for the baseline x86-64; the lanes are GCC vector extensions, so the
// SSE2 copy does the same operations as pairs of SSE2 ones. No FMA, and the lanes' partial
// sums are reduced in a fixed order (flush), so both copies give the same result bit for
// bit. Expects v2d, v4d, v4i, v4si, NodeInCell, Sums, InCellPass, flush and add in scope.

/// The sign bits of the four lanes of a mask as bits 0..3.
[[gnu::always_inline]] inline int lane_bits(const v4i& m) {
#if defined(__AVX2__)
  return _mm256_movemask_pd(__builtin_bit_cast(__m256d, m));
#else
  const v2d lo = __builtin_bit_cast(v2d, __builtin_shufflevector(m, m, 0, 1));
  const v2d hi = __builtin_bit_cast(v2d, __builtin_shufflevector(m, m, 2, 3));
  return _mm_movemask_pd(lo) | _mm_movemask_pd(hi) << 2;
#endif
}

/// floor(c) lane by lane for c in [-1, 2^31).
[[gnu::always_inline]] inline v4d floor4(const v4d& c) {
#if defined(__AVX2__)
  return _mm256_floor_pd(c);
#else
  const v4d tr = __builtin_convertvector(__builtin_convertvector(c, v4si), v4d);  // truncate
  return tr - __builtin_bit_cast(v4d, (c < tr) & __builtin_bit_cast(v4i, v4d{} + 1.0));
#endif
}

/// Nodes [k, n) of (x, y), four at a time (the caller does the remaining n % 4): each one's
/// cell (i, j) = floor of its grid coordinates (s, t) clamped to [-1, n], its number
/// (i + 1) + stride (j + 1), and (u, v) = (s - i, t - j); `box` gets the min and max of i
/// and j. Returns where it stopped.
[[gnu::always_inline]] inline std::size_t locate(const double* px, const double* py,
                                                 std::size_t n, double x0, double y0,
                                                 double inv_a, double nx, double ny,
                                                 double stride, NodeInCell* r, double box[4]) {
  v4d i_lo = v4d{} + box[0], i_hi = v4d{} + box[1], j_lo = v4d{} + box[2], j_hi = v4d{} + box[3];
  std::size_t k = 0;
  for (; k + 4 <= n; k += 4) {
    v4d x, y;
    std::memcpy(&x, px + k, sizeof x);
    std::memcpy(&y, py + k, sizeof y);
    const v4d s = (x - x0) * inv_a, t = (y - y0) * inv_a;
    // Clamped (a NaN becomes -1, as max_pd does): the cells outside are one ring.
    const v4d sc = s > -1.0 ? s : v4d{} - 1.0, tc = t > -1.0 ? t : v4d{} - 1.0;
    const v4d i = floor4(sc < nx ? sc : v4d{} + nx), j = floor4(tc < ny ? tc : v4d{} + ny);
    const v4d u = s - i, v = t - j, cell = (i + 1.0) + stride * (j + 1.0);
    for (std::size_t l = 0; l < 4; ++l) r[k + l] = {u[l], v[l], cell[l]};
    i_lo = i < i_lo ? i : i_lo;
    i_hi = i > i_hi ? i : i_hi;
    j_lo = j < j_lo ? j : j_lo;
    j_hi = j > j_hi ? j : j_hi;
  }
  box[0] = std::min(std::min(i_lo[0], i_lo[1]), std::min(i_lo[2], i_lo[3]));
  box[1] = std::max(std::max(i_hi[0], i_hi[1]), std::max(i_hi[2], i_hi[3]));
  box[2] = std::min(std::min(j_lo[0], j_lo[1]), std::min(j_lo[2], j_lo[3]));
  box[3] = std::max(std::max(j_hi[0], j_hi[1]), std::max(j_hi[2], j_hi[3]));
  return k;
}

/// The four records' (u, v) as (u_a, v_a, u_c, v_c).
[[gnu::always_inline]] inline v4d two_pairs(const NodeInCell& a, const NodeInCell& c) {
  v2d p, q;
  std::memcpy(&p, &a.u, sizeof p);
  std::memcpy(&q, &c.u, sizeof q);
  return __builtin_shufflevector(p, q, 0, 1, 2, 3);
}

/// One vertex of four triangles (records a, b, c, d) as lanes of u, v and the cell.
struct Vertex4 {
  v4d u, v, cell;
};
[[gnu::always_inline]] inline Vertex4 vertex4(const NodeInCell& a, const NodeInCell& b,
                                             const NodeInCell& c, const NodeInCell& d) {
  const v4d ac = two_pairs(a, c), bd = two_pairs(b, d);
  return {__builtin_shufflevector(ac, bd, 0, 4, 2, 6), __builtin_shufflevector(ac, bd, 1, 5, 3, 7),
          v4d{a.cell, b.cell, c.cell, d.cell}};
}

/// Lane numbers of the set bits of a 4-bit mask, in order (to list lanes without branches).
inline constexpr std::int32_t kSetLanes[16][4] = {
    {0, 0, 0, 0}, {0, 0, 0, 0}, {1, 0, 0, 0}, {0, 1, 0, 0}, {2, 0, 0, 0}, {0, 2, 0, 0},
    {1, 2, 0, 0}, {0, 1, 2, 0}, {3, 0, 0, 0}, {0, 3, 0, 0}, {1, 3, 0, 0}, {0, 1, 3, 0},
    {2, 3, 0, 0}, {0, 2, 3, 0}, {1, 2, 3, 0}, {0, 1, 2, 3}};
inline constexpr std::size_t kSetCount[16] = {0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4};

/// The triangles from `e` on, four at a time, until the batch of those across lines could
/// overflow `capacity` or fewer than four are left; returns where it stopped. A triangle
/// inside one cell adds its closed-form sums (triangle_sums) to its lane; one across lines
/// adds zero and is listed in p.cut. Branches: the end of a batch and the change of cell
/// (rare in mesh order).
[[gnu::always_inline]] inline std::size_t add_in_cell(InCellPass& p, std::size_t e,
                                                      std::size_t capacity) {
  const NodeInCell* const r = p.nodes;
  std::size_t n_cut = 0;
  v4d a1, au, av, auv;
  std::memcpy(&a1, p.acc[0], sizeof a1);
  std::memcpy(&au, p.acc[1], sizeof au);
  std::memcpy(&av, p.acc[2], sizeof av);
  std::memcpy(&auv, p.acc[3], sizeof auv);
  const v4i abs_mask = v4i{} + std::numeric_limits<std::int64_t>::max();
  for (; e + 4 <= p.nt && n_cut + 4 <= capacity; e += 4) {
    const std::int32_t* const t = p.tri + 3 * e;  // triangles e..e+3
    const Vertex4 q0 = vertex4(r[t[0]], r[t[3]], r[t[6]], r[t[9]]);
    const Vertex4 q1 = vertex4(r[t[1]], r[t[4]], r[t[7]], r[t[10]]);
    const Vertex4 q2 = vertex4(r[t[2]], r[t[5]], r[t[8]], r[t[11]]);
    const v4i inside = (q0.cell == q1.cell) & (q0.cell == q2.cell);
    const int across = ~lane_bits(inside) & 15;
    v4si listed;
    std::memcpy(&listed, kSetLanes[across], sizeof listed);
    listed += static_cast<std::int32_t>(e);
    std::memcpy(p.cut + n_cut, &listed, sizeof listed);  // the slots past the count: scratch
    n_cut += kSetCount[across];
    // Closed-form sums, zero for a triangle across lines.
    const v4d d = (q1.u - q0.u) * (q2.v - q0.v) - (q2.u - q0.u) * (q1.v - q0.v);
    const v4d area2 = __builtin_bit_cast(v4d, __builtin_bit_cast(v4i, d) & abs_mask & inside);
    const v4d su = q0.u + q1.u + q2.u, sv = q0.v + q1.v + q2.v;
    const v4d ru = area2 * su, rv = area2 * sv;
    const v4d ruv = area2 * (q0.u * q0.v + q1.u * q1.v + q2.u * q2.v + su * sv);
    const int moved = lane_bits(inside & (q0.cell != p.cur));
    if (moved != 0) [[unlikely]] {
      // Another cell: the current one's sums to it, these four triangles to their own
      // cells, and the last one inside a cell gives the new current cell.
      std::memcpy(p.acc[0], &a1, sizeof a1);
      std::memcpy(p.acc[1], &au, sizeof au);
      std::memcpy(p.acc[2], &av, sizeof av);
      std::memcpy(p.acc[3], &auv, sizeof auv);
      flush(p);
      a1 = au = av = auv = v4d{};
      for (std::size_t l = 0; l < 4; ++l) {
        if (inside[l] == 0) continue;
        add(p.cells[static_cast<std::size_t>(q0.cell[l])], {area2[l], ru[l], rv[l], ruv[l]});
        p.cur = q0.cell[l];
      }
      continue;
    }
    a1 += area2;
    au += ru;
    av += rv;
    auv += ruv;
  }
  std::memcpy(p.acc[0], &a1, sizeof a1);
  std::memcpy(p.acc[1], &au, sizeof au);
  std::memcpy(p.acc[2], &av, sizeof av);
  std::memcpy(p.acc[3], &auv, sizeof auv);
  p.n_cut = n_cut;
  return e;
}

/// Closed-form sums (triangle_sums) of four triangles (w_k, z_k), unsigned.
struct Sums4 {
  v4d r1, rw, rz, rwz;
};
[[gnu::always_inline]] inline Sums4 triangle_sums4(const v4d& w0, const v4d& z0, const v4d& w1,
                                                   const v4d& z1, const v4d& w2, const v4d& z2) {
  const v4i abs_mask = v4i{} + std::numeric_limits<std::int64_t>::max();
  const v4d d = (w1 - w0) * (z2 - z0) - (w2 - w0) * (z1 - z0);
  const v4d area2 = __builtin_bit_cast(v4d, __builtin_bit_cast(v4i, d) & abs_mask);
  const v4d sw = w0 + w1 + w2, sz = z0 + z1 + z2;
  return {area2, area2 * sw, area2 * sz, area2 * (w0 * z0 + w1 * z1 + w2 * z2 + sw * sz)};
}

/// a ? b : c lane by lane.
[[gnu::always_inline]] inline v4d pick(const v4i& a, const v4d& b, const v4d& c) {
  return a ? b : c;
}

/// Adds lane l of the four sums (r1, ru, rv, ruv) to cells[at[l]], l = 0..3 in order, one
/// row of four doubles each (a 4 x 4 transpose).
[[gnu::always_inline]] inline void add_rows(const v4d& r1, const v4d& ru, const v4d& rv,
                                            const v4d& ruv, const v4d& at, Sums* cells) {
  const v4d t0 = __builtin_shufflevector(r1, ru, 0, 4, 2, 6), t1 = __builtin_shufflevector(r1, ru, 1, 5, 3, 7);
  const v4d t2 = __builtin_shufflevector(rv, ruv, 0, 4, 2, 6), t3 = __builtin_shufflevector(rv, ruv, 1, 5, 3, 7);
  const v4d row[4] = {__builtin_shufflevector(t0, t2, 0, 1, 4, 5), __builtin_shufflevector(t1, t3, 0, 1, 4, 5),
                      __builtin_shufflevector(t0, t2, 2, 3, 6, 7), __builtin_shufflevector(t1, t3, 2, 3, 6, 7)};
  for (std::size_t l = 0; l < 4; ++l) {
    Sums& c = cells[static_cast<std::size_t>(at[l])];
    v4d sum;
    std::memcpy(&sum, &c, sizeof sum);
    sum += row[l];
    std::memcpy(static_cast<void*>(&c), &sum, sizeof sum);
  }
}

/// The triangles list[0..n) (all across grid lines), four at a time. One across one line lies
/// in two cells, lo and the next one along x or y, hi: the vertex alone on its side cuts off
/// a small triangle at the line, whose sums are taken from the whole triangle's to give the
/// other part's (no clipping). Selections, no branches (the axis and the lone vertex are as
/// good as random from one triangle to the next): every lane works in the coordinates
/// (w, z) = (u, v) or (v, u) of cell lo, where the line is w = 1, and the sums of the part
/// in hi are shifted to hi's coordinates (w' = w - 1: 6∫w' = 6∫w - 3 (2∫1),
/// 24∫w'z = 24∫wz - 4 (6∫z)). The others (several lines, a corner) are moved to the front of
/// `list` for the clipping; returns how many those are.
[[gnu::always_inline]] inline std::size_t add_one_cut_lanes(const NodeInCell* r,
                                                            const std::int32_t* tri,
                                                            std::int32_t* list, std::size_t n,
                                                            double stride, Sums* cells) {
  std::size_t n_other = 0;
  for (std::size_t c = 0; c < n; c += 4) {
    const std::int32_t* t[4];  // past the end: the first one again, masked out
    for (std::size_t l = 0; l < 4; ++l) t[l] = tri + 3 * list[c + l < n ? c + l : c];
    const v4i valid = v4i{0, 1, 2, 3} < static_cast<std::int64_t>(n - c);
    const v4si listed_at = v4si{list[c], list[c + 1 < n ? c + 1 : c], list[c + 2 < n ? c + 2 : c],
                                list[c + 3 < n ? c + 3 : c]};
    const Vertex4 q0 = vertex4(r[t[0][0]], r[t[1][0]], r[t[2][0]], r[t[3][0]]);
    const Vertex4 q1 = vertex4(r[t[0][1]], r[t[1][1]], r[t[2][1]], r[t[3][1]]);
    const Vertex4 q2 = vertex4(r[t[0][2]], r[t[1][2]], r[t[2][2]], r[t[3][2]]);
    // The two cells: lo, and hi = lo + 1 (across x = const) or lo + stride (across y).
    const v4d lo = pick(q0.cell < q1.cell, q0.cell, q1.cell);
    const v4d hi = pick(q0.cell > q1.cell, q0.cell, q1.cell);
    const v4d lo3 = pick(q2.cell < lo, q2.cell, lo), hi3 = pick(q2.cell > hi, q2.cell, hi);
    const v4d mid = q0.cell + q1.cell + q2.cell - lo3 - hi3, d = hi3 - lo3;
    const v4i one = ((d == 1.0) | (d == stride)) & ((mid == lo3) | (mid == hi3)) & valid;
    const int other = lane_bits(~one & valid);
    v4si moved;
    std::memcpy(&moved, kSetLanes[other], sizeof moved);
    moved = __builtin_shuffle(listed_at, moved);
    std::memcpy(list + n_other, &moved, sizeof moved);  // slots already read
    n_other += kSetCount[other];
    // Local coordinates in cell lo; (w, z) with the line at w = 1.
    const v4i across_y = d != 1.0;
    const v4i up0 = q0.cell == hi3, up1 = q1.cell == hi3, up2 = q2.cell == hi3;
    const v4d ones = v4d{} + 1.0, zero = v4d{};
    const v4d w0 = pick(across_y, q0.v, q0.u) + pick(up0, ones, zero);
    const v4d w1 = pick(across_y, q1.v, q1.u) + pick(up1, ones, zero);
    const v4d w2 = pick(across_y, q2.v, q2.u) + pick(up2, ones, zero);
    const v4d z0 = pick(across_y, q0.u, q0.v), z1 = pick(across_y, q1.u, q1.v),
              z2 = pick(across_y, q2.u, q2.v);
    // The vertex alone on its side (i), the next (a) and the previous one (b).
    const v4i is0 = (up0 != up1) & (up0 != up2), is1 = (up1 != up0) & (up1 != up2);
    const v4i iso_above = pick(is0, __builtin_bit_cast(v4d, up0),
                               pick(is1, __builtin_bit_cast(v4d, up1), __builtin_bit_cast(v4d, up2))) !=
                          zero;
    const v4d wi = pick(is0, w0, pick(is1, w1, w2)), zi = pick(is0, z0, pick(is1, z1, z2));
    const v4d wa = pick(is0, w1, pick(is1, w2, w0)), za = pick(is0, z1, pick(is1, z2, z0));
    const v4d wb = pick(is0, w2, pick(is1, w0, w1)), zb = pick(is0, z2, pick(is1, z0, z1));
    const v4d ci = wi - 1.0, ca = wa - 1.0, cb = wb - 1.0;  // signed distances to the line
    const v4d la = ci / (ci - ca), lb = ci / (ci - cb);       // the crossings, on the line
    const Sums4 whole = triangle_sums4(w0, z0, w1, z1, w2, z2);
    const Sums4 lone = triangle_sums4(wi, zi, ones, zi + la * (za - zi), ones, zi + lb * (zb - zi));
    const Sums4 rest = {whole.r1 - lone.r1, whole.rw - lone.rw, whole.rz - lone.rz,
                        whole.rwz - lone.rwz};
    const auto masked = [&](const v4d& x) { return pick(one, x, zero); };
    Sums4 here = {masked(pick(iso_above, rest.r1, lone.r1)), masked(pick(iso_above, rest.rw, lone.rw)),
                  masked(pick(iso_above, rest.rz, lone.rz)), masked(pick(iso_above, rest.rwz, lone.rwz))};
    Sums4 there = {masked(pick(iso_above, lone.r1, rest.r1)), masked(pick(iso_above, lone.rw, rest.rw)),
                   masked(pick(iso_above, lone.rz, rest.rz)), masked(pick(iso_above, lone.rwz, rest.rwz))};
    there.rw -= 3.0 * there.r1;  // in hi's coordinates, w' = w - 1
    there.rwz -= 4.0 * there.rz;
    add_rows(here.r1, pick(across_y, here.rz, here.rw), pick(across_y, here.rw, here.rz), here.rwz,
             lo3, cells);
    add_rows(there.r1, pick(across_y, there.rz, there.rw), pick(across_y, there.rw, there.rz),
             there.rwz, hi3, cells);
  }
  return n_other;
}

std::size_t add_in_cell_here(InCellPass& p, std::size_t e, std::size_t capacity) {
  return add_in_cell(p, e, capacity);
}

std::size_t locate_here(const double* px, const double* py, std::size_t n, double x0,
                        double y0, double inv_a, double nx, double ny, double stride,
                        NodeInCell* r, double box[4]) {
  return locate(px, py, n, x0, y0, inv_a, nx, ny, stride, r, box);
}

std::size_t add_one_cut_here(const NodeInCell* r, const std::int32_t* tri, std::int32_t* list,
                             std::size_t n, double stride, Sums* cells) {
  return add_one_cut_lanes(r, tri, list, n, stride, cells);
}
