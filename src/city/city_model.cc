#include "corridor/city/city_model.h"

namespace corridor::city {

std::string_view to_string(SurfaceSemantic semantic) {
  switch (semantic) {
    case SurfaceSemantic::kGround:
      return "ground";
    case SurfaceSemantic::kWall:
      return "wall";
    case SurfaceSemantic::kRoof:
      return "roof";
    case SurfaceSemantic::kOther:
      return "other";
    case SurfaceSemantic::kUnknown:
      break;
  }
  return "unknown";
}

std::string_view to_string(GroundSource source) {
  switch (source) {
    case GroundSource::kGroundSurface:
      return "ground_surface";
    case GroundSource::kAttribute:
      return "attribute";
    case GroundSource::kLowestVertex:
      return "lowest_vertex";
    case GroundSource::kFlatSurface:
      return "flat_surface";
    case GroundSource::kNone:
      break;
  }
  return "none";
}

void CityBox::add(const Vec3& p) {
  if (empty) {
    min = p;
    max = p;
    empty = false;
    return;
  }
  min = min.cwiseMin(p);
  max = max.cwiseMax(p);
}

std::size_t CityModel::building_count() const {
  std::size_t n = 0;
  for (const CityObject& o : objects)
    n += (o.label == Label::kBuilding && !o.solids.empty()) ? 1 : 0;
  return n;
}

namespace {

template <class F>
void for_each_surface(CityObject& object, F&& f) {
  for (CitySolid& solid : object.solids) {
    for (CitySurface& s : solid.surfaces) f(s);
  }
  for (CitySurface& s : object.flat_surfaces) f(s);
}

template <class F>
void for_each_vertex(CitySurface& surface, F&& f) {
  for (Vec3& p : surface.outer) f(p);
  for (std::vector<Vec3>& ring : surface.inner) {
    for (Vec3& p : ring) f(p);
  }
}

}  // namespace

CityBox object_box(const CityObject& object) {
  CityBox box;
  for (const CitySolid& solid : object.solids) {
    for (const CitySurface& s : solid.surfaces) {
      for (const Vec3& p : s.outer) box.add(p);
    }
  }
  for (const CitySurface& s : object.flat_surfaces) {
    for (const Vec3& p : s.outer) box.add(p);
  }
  return box;
}

void update_box(CityModel& model) {
  model.box = CityBox{};
  for (const CityObject& o : model.objects) {
    const CityBox b = object_box(o);
    if (b.empty) continue;
    model.box.add(b.min);
    model.box.add(b.max);
  }
}

void transform(CityModel& model, const std::function<Vec3(const Vec3&)>& map) {
  for (CityObject& o : model.objects) {
    // A ground height is a height: map it as the height of a point of the object's foot (taken
    // in the source frame, before the vertices move).
    if (o.ground_z) {
      const CityBox b = object_box(o);
      const Vec3 foot =
          b.empty ? Vec3(0.0, 0.0, *o.ground_z)
                  : Vec3(0.5 * (b.min.x() + b.max.x()), 0.5 * (b.min.y() + b.max.y()), *o.ground_z);
      o.ground_z = map(foot).z();
    }
    for_each_surface(o, [&](CitySurface& s) { for_each_vertex(s, [&](Vec3& p) { p = map(p); }); });
  }
  update_box(model);
}

void translate(CityModel& model, const Vec3& offset) {
  for (CityObject& o : model.objects) {
    for_each_surface(o, [&](CitySurface& s) { for_each_vertex(s, [&](Vec3& p) { p += offset; }); });
    if (o.ground_z) *o.ground_z += offset.z();
  }
  update_box(model);
}

}  // namespace corridor::city
