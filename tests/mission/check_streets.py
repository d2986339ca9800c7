#!/usr/bin/env python3
"""A city plan's exported waypoints fall on the streets (issue 14):

  check_streets.py MISSION.plan CITY.city.json --safety XY,Z --resolution RXY,RZ

MISSION.plan is `corridor export --altitude amsl` of a plan of an EPSG:7415 city (heights NAP).
Every waypoint's lat/lon is converted back to RD New with PROJ's command-line cs2cs (EPSG:4326
to EPSG:28992), and must lie outside every building footprint (the CityJSON's GroundSurface
polygons, read here from the city file) by the horizontal safety distance XY, unless it flies
above that building's highest point by the vertical safety distance Z. The planner kept these
distances from the voxelized city, where a node is building when its centre is inside a solid:
a wall may then be up to half a voxel diagonal (RXY / sqrt 2) nearer than the nearest building
node, and a roof up to RZ higher than the highest one, so both distances are checked less
those tolerances. Prints the closest approach; exits 1 on a violation.
"""
import argparse
import json
import math
import subprocess
import sys


def footprints(city_path):
    city = json.load(open(city_path))
    scale, translate = city["transform"]["scale"], city["transform"]["translate"]
    vertices = [[v[i] * scale[i] + translate[i] for i in range(3)] for v in city["vertices"]]
    buildings = []
    for oid, obj in city["CityObjects"].items():
        if obj["type"] not in ("Building", "BuildingPart"):
            continue
        for geometry in obj.get("geometry", []):
            if geometry["type"] != "Solid":
                continue
            surfaces = geometry["semantics"]["surfaces"]
            values = geometry["semantics"]["values"]
            top = -math.inf
            rings = []
            for shell, shell_values in zip(geometry["boundaries"], values):
                for surface, value in zip(shell, shell_values):
                    for ring in surface:
                        top = max(top, max(vertices[i][2] for i in ring))
                    if value is not None and surfaces[value]["type"] == "GroundSurface":
                        rings.append([vertices[i][:2] for i in surface[0]])
            if rings:
                buildings.append((oid, top, rings))
    return buildings


def inside(x, y, ring):
    hit = False
    for (x1, y1), (x2, y2) in zip(ring, ring[1:] + ring[:1]):
        if (y1 > y) != (y2 > y) and x < x1 + (y - y1) * (x2 - x1) / (y2 - y1):
            hit = not hit
    return hit


def distance_to_ring(x, y, ring):
    best = math.inf
    for (x1, y1), (x2, y2) in zip(ring, ring[1:] + ring[:1]):
        dx, dy = x2 - x1, y2 - y1
        t = 0.0 if dx == dy == 0 else max(0.0, min(1.0, ((x - x1) * dx + (y - y1) * dy) /
                                                   (dx * dx + dy * dy)))
        best = min(best, math.hypot(x - x1 - t * dx, y - y1 - t * dy))
    return best


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("mission")
    parser.add_argument("city")
    parser.add_argument("--safety", required=True)
    parser.add_argument("--resolution", required=True)
    args = parser.parse_args()
    safety_xy, safety_z = (float(v) for v in args.safety.split(","))
    res_xy, res_z = (float(v) for v in args.resolution.split(","))
    min_xy = safety_xy - res_xy / math.sqrt(2)
    min_z = safety_z - res_z
    doc = json.load(open(args.mission))
    items = [i for i in doc["mission"]["items"] if i["command"] == 16]
    if not items or any(i["frame"] != 0 for i in items):
        print("FAIL: expected waypoints with AMSL (NAP) altitudes, frame 0", file=sys.stderr)
        return 1
    text = "".join(f"{i['params'][4]:.10f} {i['params'][5]:.10f}\n" for i in items)
    out = subprocess.run(["cs2cs", "-f", "%.4f", "EPSG:4326", "EPSG:28992"], input=text,
                         capture_output=True, text=True, check=True).stdout.split("\n")
    rd = [[float(v) for v in line.split()[:2]] for line in out if line.strip()]
    buildings = footprints(args.city)
    failures, closest = [], (math.inf, None)
    for k, ((x, y), item) in enumerate(zip(rd, items)):
        h = item["params"][6]
        for oid, top, rings in buildings:
            if h - top >= min_z:
                continue  # above this building by the vertical safety distance
            d = 0.0 if any(inside(x, y, r) for r in rings) else min(
                distance_to_ring(x, y, r) for r in rings)
            if d < closest[0]:
                closest = (d, f"waypoint {k} at RD ({x:.1f}, {y:.1f}), NAP {h:.1f} m, building "
                              f"{oid} (top {top:.1f} m)")
            if d < min_xy:
                failures.append(f"waypoint {k} at RD ({x:.1f}, {y:.1f}), NAP {h:.1f} m is {d:.2f} m "
                                f"from building {oid} (top {top:.1f} m); expected at least "
                                f"{min_xy:.2f} m")
    for f in failures:
        print("FAIL:", f, file=sys.stderr)
    print(f"{len(items)} waypoints, {len(buildings)} buildings: closest {closest[0]:.2f} m "
          f"({closest[1]})")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
