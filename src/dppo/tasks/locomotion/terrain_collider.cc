#include "dppo/tasks/locomotion/terrain_collider.h"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <optional>
#include <stdexcept>

namespace dppo {
namespace {

constexpr mjtNum kDppoMark = 1;  // geom_user[0] of a terrain geom that asked for dppo's test

// MuJoCo's own functions, saved before the table entries are replaced
mjfCollision mujoco_function[mjNGEOMTYPES];

// 3-vectors of the field's frame, inline (MuJoCo's mju_ functions are calls into its library)
struct V3 {
  mjtNum x, y, z;
};
inline V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline V3 operator*(mjtNum s, V3 a) { return {s * a.x, s * a.y, s * a.z}; }
inline mjtNum dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline V3 cross(V3 a, V3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

// Cells [c0, c1] x [r0, r1] of a height field (cell (c, r) has corners c..c + 1, r..r + 1).
struct Cells {
  int c0, c1, r0, r1;
};

// The height field's grid, and the other geom's centre in the field's frame.
struct FieldView {
  const float* data;
  const mjtNum* size;  // half x, half y, elevation, base
  int nrow, ncol;
  mjtNum dx, dy;
  V3 centre;

  mjtNum height(int r, int c) const { return data[r * ncol + c] * size[2]; }
  V3 vertex(int r, int c) const { return {dx * c - size[0], dy * r - size[1], height(r, c)}; }
  // The cells under the square of half width `reach` around the centre; none where the square
  // misses the field.
  std::optional<Cells> cells(mjtNum reach) const {
    const Cells k{
        std::max(0, static_cast<int>(std::floor((centre.x - reach + size[0]) / dx))),
        std::min(ncol - 2, static_cast<int>(std::floor((centre.x + reach + size[0]) / dx))),
        std::max(0, static_cast<int>(std::floor((centre.y - reach + size[1]) / dy))),
        std::min(nrow - 2, static_cast<int>(std::floor((centre.y + reach + size[1]) / dy)))};
    if (k.c0 > k.c1 || k.r0 > k.r1) return std::nullopt;
    return k;
  }
  // Whether every corner height of `k` lies below `bottom`: a geom above it touches no prism.
  bool below(const Cells& k, mjtNum bottom) const {
    for (int r = k.r0; r <= k.r1 + 1; ++r) {
      for (int c = k.c0; c <= k.c1 + 1; ++c) {
        if (height(r, c) >= bottom) return false;
      }
    }
    return true;
  }
};

FieldView view(const mjModel* m, const mjData* d, int field_geom, int other_geom) {
  const int id = m->geom_dataid[field_geom];
  FieldView f;
  f.data = m->hfield_data + m->hfield_adr[id];
  f.size = m->hfield_size + 4 * id;
  f.nrow = m->hfield_nrow[id], f.ncol = m->hfield_ncol[id];
  f.dx = 2 * f.size[0] / (f.ncol - 1), f.dy = 2 * f.size[1] / (f.nrow - 1);
  mjtNum offset[3], local[3];
  mju_sub3(offset, d->geom_xpos + 3 * other_geom, d->geom_xpos + 3 * field_geom);
  mju_mulMatTVec(local, d->geom_xmat + 9 * field_geom, offset, 3, 3);
  f.centre = {local[0], local[1], local[2]};
  return f;
}

// The point of triangle (a, b, c) closest to p (Ericson, Real-Time Collision Detection 5.1.5),
// and whether it lies inside the face rather than on an edge or a corner.
struct Closest {
  V3 point;
  bool face;
};
Closest closest_on_triangle(V3 p, V3 a, V3 b, V3 c) {
  const V3 ab = b - a, ac = c - a, ap = p - a;
  const mjtNum d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return {a, false};
  const V3 bp = p - b;
  const mjtNum d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return {b, false};
  const mjtNum vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return {a + (d1 / (d1 - d3)) * ab, false};
  const V3 cp = p - c;
  const mjtNum d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return {c, false};
  const mjtNum vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return {a + (d2 / (d2 - d6)) * ac, false};
  const mjtNum va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
    return {b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b), false};
  }
  const mjtNum scale = 1 / (va + vb + vc);
  return {a + (vb * scale) * ab + (vc * scale) * ac, true};
}

// The contact of a sphere (centre p) with triangle (a, b, c) of the field, in the field's
// frame: false where they are farther apart than `margin`; the normal points from the terrain to
// the sphere. Inside the face the triangle's plane decides, so a centre already below the
// surface is pushed up; off the face a centre below the plane belongs to a neighbour's face.
bool sphere_triangle(V3 p, mjtNum radius, mjtNum margin, V3 a, V3 b, V3 c, mjtNum& dist,
                     V3& normal) {
  const Closest q = closest_on_triangle(p, a, b, c);
  V3 plane = cross(b - a, c - a);
  plane = (plane.z < 0 ? -1 : 1) / std::sqrt(dot(plane, plane)) * plane;
  const mjtNum above = dot(plane, p - a);
  if (q.face) {
    dist = above - radius, normal = plane;
  } else {
    if (above < 0) return false;
    const V3 out = p - q.point;
    const mjtNum length = std::sqrt(dot(out, out));
    dist = length - radius, normal = (1 / length) * out;
  }
  return dist < margin;
}

// A foot sphere against the field: one contact per triangle within the margin, like MuJoCo's
// one contact per touched prism.
int sphere_field(const mjModel* m, const mjData* d, mjContact* con, int g1, int g2, mjtNum margin) {
  const FieldView f = view(m, d, g1, g2);
  const mjtNum radius = m->geom_size[3 * g2];
  const mjtNum reach = radius + margin;
  const auto k = f.cells(reach);
  if (!k || f.below(*k, f.centre.z - reach)) return 0;
  const mjtNum* mat = d->geom_xmat + 9 * g1;
  int count = 0;
  for (int r = k->r0; r <= k->r1; ++r) {
    for (int c = k->c0; c <= k->c1; ++c) {
      // the cell's two triangles, split along its (c, r)-(c + 1, r + 1) diagonal as MuJoCo's
      const V3 v00 = f.vertex(r, c), v01 = f.vertex(r, c + 1), v10 = f.vertex(r + 1, c),
               v11 = f.vertex(r + 1, c + 1);  // v<row offset><column offset>
      const V3 triangles[2][3] = {{v10, v00, v11}, {v00, v11, v01}};
      for (const auto& t : triangles) {
        mjtNum dist;
        V3 normal;
        if (!sphere_triangle(f.centre, radius, margin, t[0], t[1], t[2], dist, normal)) continue;
        const V3 pos = f.centre - (radius + 0.5 * dist) * normal;
        const mjtNum n[3] = {normal.x, normal.y, normal.z}, p[3] = {pos.x, pos.y, pos.z};
        mjContact& contact = con[count];
        contact.dist = dist;
        mju_rotVecMat(contact.frame, n, mat);
        mju_zero3(contact.frame + 3);
        mju_rotVecMat(contact.pos, p, mat);
        mju_addTo3(contact.pos, d->geom_xpos + 3 * g1);
        if (++count == mjMAXCONPAIR) return count;
      }
    }
  }
  return count;
}

bool marked(const mjModel* m, int terrain_geom) {
  return m->nuser_geom > 0 && m->geom_user[terrain_geom * m->nuser_geom] == kDppoMark;
}

template <int kType>
int field_pair(const mjModel* m, const mjData* d, mjContact* con, int g1, int g2, mjtNum margin) {
  if (marked(m, g1)) {
    if (kType == mjGEOM_SPHERE) return sphere_field(m, d, con, g1, g2, margin);
    // a geom whose bounding sphere is above every height under it: MuJoCo's test finds nothing
    // (outside the field MuJoCo's own bounds tests decide)
    const FieldView f = view(m, d, g1, g2);
    const mjtNum reach = m->geom_rbound[g2] + margin;
    const auto k = f.cells(reach);
    if (k && f.below(*k, f.centre.z - reach)) return 0;
  }
  return mujoco_function[kType](m, d, con, g1, g2, margin);
}

void install() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (int type = 0; type < mjNGEOMTYPES; ++type) {
      mujoco_function[type] = mjCOLLISIONFUNC[mjGEOM_HFIELD][type];
    }
    mjCOLLISIONFUNC[mjGEOM_HFIELD][mjGEOM_SPHERE] = field_pair<mjGEOM_SPHERE>;
    mjCOLLISIONFUNC[mjGEOM_HFIELD][mjGEOM_CAPSULE] = field_pair<mjGEOM_CAPSULE>;
    mjCOLLISIONFUNC[mjGEOM_HFIELD][mjGEOM_BOX] = field_pair<mjGEOM_BOX>;
  });
}

}  // namespace

void use_terrain_collider(mjModel* model, int terrain_geom, bool dppo) {
  if (model->nuser_geom < 1) {
    throw std::logic_error("terrain collider: the model has no geom user field to mark");
  }
  install();
  model->geom_user[terrain_geom * model->nuser_geom] = dppo ? kDppoMark : 0;
}

bool uses_dppo_collider(const mjModel* model, int terrain_geom) {
  return marked(model, terrain_geom);
}

mjfCollision mujoco_terrain_function(int geom_type) {
  install();
  return mujoco_function[geom_type];
}

}  // namespace dppo
