#!/usr/bin/env python3
"""A city plan keeps its safety distance from the real buildings, not only from their voxels:

  check_facades.py PLAN.json CITY.city.json --safety SX,SY,SZ [--mission MISSION.plan]
                   [--sample M]

PLAN.json is a corridor-plan/1 plan of an EPSG:7415 city scenario (local frame: RD New's axes
translated by georeference.origin_crs, heights NAP). Every smoothed node, and every point of the
smoothed path at spacing M metres (default 1), must lie outside the safety ellipsoid
S = diag(SX^2, SY^2, SZ^2) of every real surface of every CityJSON Solid / MultiSolid /
CompositeSolid / MultiSurface of the city file: with coordinates divided by (SX, SY, SZ), the
Euclidean distance from the point to each polygon (outer ring, holes) is at least 1. With
--mission (a `corridor export --altitude amsl` QGroundControl plan of the same plan), every
waypoint's lat/lon converted back to RD New with PROJ's cs2cs (EPSG:4326 to EPSG:28992), at its
NAP altitude, is checked the same way.

Independent of corridor's voxelizer and safety test: the distance is computed here, from the
file's polygons (point-to-plane when the foot of the perpendicular falls inside the polygon,
else point-to-edge). Prints the closest approach; exits 1 on a violation.
"""
import argparse
import json
import math
import subprocess
import sys


def surfaces_of(geometry):
    """Every surface (list of rings of vertex indices) of a CityJSON geometry."""
    kind, b = geometry["type"], geometry["boundaries"]
    if kind in ("MultiSurface", "CompositeSurface"):
        return list(b)
    if kind == "Solid":
        return [s for shell in b for s in shell]
    if kind in ("MultiSolid", "CompositeSolid"):
        return [s for solid in b for shell in solid for s in shell]
    return []


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def segment_distance(p, a, b):
    ab, ap = sub(b, a), sub(p, a)
    den = dot(ab, ab)
    t = 0.0 if den == 0.0 else max(0.0, min(1.0, dot(ap, ab) / den))
    d = sub(ap, (ab[0] * t, ab[1] * t, ab[2] * t))
    return math.sqrt(dot(d, d))


class Polygon:
    """A planar polygon with holes, in scaled coordinates."""

    def __init__(self, oid, rings):
        self.oid = oid
        self.rings = rings
        outer = rings[0]
        n = [0.0, 0.0, 0.0]
        for a, b in zip(outer, outer[1:] + outer[:1]):  # Newell
            n[0] += (a[1] - b[1]) * (a[2] + b[2])
            n[1] += (a[2] - b[2]) * (a[0] + b[0])
            n[2] += (a[0] - b[0]) * (a[1] + b[1])
        length = math.sqrt(dot(n, n))
        self.normal = tuple(v / length for v in n) if length > 0 else None
        self.centre = tuple(sum(p[i] for p in outer) / len(outer) for i in range(3))
        # Drop the normal's largest axis for the point-in-polygon test.
        self.drop = max(range(3), key=lambda i: abs(self.normal[i])) if self.normal else 2
        pts = [p for r in rings for p in r]
        self.lo = tuple(min(p[i] for p in pts) for i in range(3))
        self.hi = tuple(max(p[i] for p in pts) for i in range(3))

    def box_distance(self, p):
        d = [max(self.lo[i] - p[i], 0.0, p[i] - self.hi[i]) for i in range(3)]
        return math.sqrt(dot(d, d))

    def inside_projected(self, p):
        u, v = [i for i in range(3) if i != self.drop]
        hit = False
        for ring in self.rings:
            for a, b in zip(ring, ring[1:] + ring[:1]):
                if (a[v] > p[v]) != (b[v] > p[v]):
                    x = a[u] + (p[v] - a[v]) * (b[u] - a[u]) / (b[v] - a[v])
                    if p[u] < x:
                        hit = not hit
        return hit

    def distance(self, p):
        if self.normal is not None:
            h = dot(sub(p, self.centre), self.normal)
            foot = (p[0] - h * self.normal[0], p[1] - h * self.normal[1], p[2] - h * self.normal[2])
            if self.inside_projected(foot):
                return abs(h)
        return min(segment_distance(p, a, b) for r in self.rings for a, b in zip(r, r[1:] + r[:1]))


def load_polygons(city_path, scale):
    city = json.load(open(city_path))
    s, t = city["transform"]["scale"], city["transform"]["translate"]
    vertices = [tuple((v[i] * s[i] + t[i]) / scale[i] for i in range(3)) for v in city["vertices"]]
    polygons = []
    for oid, obj in city["CityObjects"].items():
        for geometry in obj.get("geometry", []):
            for surface in surfaces_of(geometry):
                rings = [[vertices[i] for i in ring] for ring in surface if len(ring) >= 3]
                if rings:
                    polygons.append(Polygon(oid, rings))
    return polygons


class Index:
    """Polygons bucketed by their scaled x/y box, cells of `size`."""

    def __init__(self, polygons, size):
        self.size, self.buckets = size, {}
        for poly in polygons:
            for i in range(math.floor(poly.lo[0] / size), math.floor(poly.hi[0] / size) + 1):
                for j in range(math.floor(poly.lo[1] / size), math.floor(poly.hi[1] / size) + 1):
                    self.buckets.setdefault((i, j), []).append(poly)

    def near(self, p):
        i, j = math.floor(p[0] / self.size), math.floor(p[1] / self.size)
        seen = set()
        for di in (-1, 0, 1):
            for dj in (-1, 0, 1):
                for poly in self.buckets.get((i + di, j + dj), []):
                    if id(poly) not in seen:
                        seen.add(id(poly))
                        yield poly


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("plan")
    parser.add_argument("city")
    parser.add_argument("--safety", required=True)
    parser.add_argument("--mission")
    parser.add_argument("--sample", type=float, default=1.0)
    args = parser.parse_args()
    safety = [float(v) for v in args.safety.split(",")]
    plan = json.load(open(args.plan))
    geo = plan["georeference"]
    if geo.get("crs") != "EPSG:7415" or geo.get("local_frame") != "crs":
        print("FAIL: expected an EPSG:7415 plan in the CRS's own axes", file=sys.stderr)
        return 1
    origin = geo["origin_crs"]
    nodes = [[n["position"][i] + origin[i] for i in range(3)] for n in plan["smoothed"]["nodes"]]
    points = [(f"smoothed node {k}", p) for k, p in enumerate(nodes)]
    for k, (a, b) in enumerate(zip(nodes, nodes[1:])):
        pieces = max(1, math.ceil(math.dist(a, b) / args.sample))
        for s in range(1, pieces):
            t = s / pieces
            points.append((f"smoothed edge {k} at {t:.3f}",
                           [a[i] + t * (b[i] - a[i]) for i in range(3)]))
    if args.mission:
        doc = json.load(open(args.mission))
        items = [i for i in doc["mission"]["items"] if i["command"] == 16]
        if not items or any(i["frame"] != 0 for i in items):
            print("FAIL: expected waypoints with AMSL (NAP) altitudes, frame 0", file=sys.stderr)
            return 1
        text = "".join(f"{i['params'][4]:.10f} {i['params'][5]:.10f}\n" for i in items)
        out = subprocess.run(["cs2cs", "-f", "%.4f", "EPSG:4326", "EPSG:28992"], input=text,
                             capture_output=True, text=True, check=True).stdout.split("\n")
        rd = [[float(v) for v in line.split()[:2]] for line in out if line.strip()]
        points += [(f"waypoint {k}", [x, y, item["params"][6]])
                   for k, ((x, y), item) in enumerate(zip(rd, items))]
    index = Index(load_polygons(args.city, safety), 2.0)
    failures, closest = 0, (math.inf, "")
    for name, p in points:
        q = tuple(p[i] / safety[i] for i in range(3))
        best, best_oid = math.inf, None
        for poly in index.near(q):
            if poly.box_distance(q) >= best:
                continue
            d = poly.distance(q)
            if d < best:
                best, best_oid = d, poly.oid
        where = f"{name} at RD ({p[0]:.2f}, {p[1]:.2f}), NAP {p[2]:.2f} m, building {best_oid}"
        if best < closest[0]:
            closest = (best, where)
        if best < 1.0:
            failures += 1
            if failures <= 10:
                print(f"FAIL: {where}: inside the safety ellipsoid ({best:.3f} of its size)",
                      file=sys.stderr)
    print(f"{len(points)} points, {len(index.buckets)} buckets: closest approach {closest[0]:.3f} "
          f"safety ellipsoids ({closest[1]})")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
