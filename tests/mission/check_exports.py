#!/usr/bin/env python3
"""Strict readers of corridor's exports, written from the formats' specifications, not from the
writer's code (issue 14):

  check_exports.py PLAN.json DIR (--origin LAT,LON,H | --georeferenced) [--home-z Z]

DIR holds out.plan, out.waypoints, out.geojson, out.kml and out.csv exported from PLAN.json with
relative altitudes. Every waypoint is compared with the plan's node: latitude and longitude to
1e-7 degrees, heights to 1 cm. For an --origin plan the expected WGS84 position of a local
(x, y, z) is computed here, independently of GeographicLib, through ECEF with the WGS84
ellipsoid; for a georeferenced plan it is the node's own `lat_lon`.
Exits 1 with one message per failure.
"""
import argparse
import csv
import json
import math
import os
import sys
import xml.etree.ElementTree as ET

import jsonschema

A = 6378137.0
F = 1 / 298.257223563
E2 = F * (2 - F)
DEG_TOL = 1e-7
M_TOL = 0.01

failures = []


def check(condition, message):
    if not condition:
        failures.append(message)
    return condition


def geodetic_to_ecef(lat, lon, h):
    phi, lam = math.radians(lat), math.radians(lon)
    n = A / math.sqrt(1 - E2 * math.sin(phi) ** 2)
    return ((n + h) * math.cos(phi) * math.cos(lam), (n + h) * math.cos(phi) * math.sin(lam),
            (n * (1 - E2) + h) * math.sin(phi))


def ecef_to_geodetic(x, y, z):
    lon = math.atan2(y, x)
    p = math.hypot(x, y)
    lat = math.atan2(z, p * (1 - E2))
    for _ in range(20):
        n = A / math.sqrt(1 - E2 * math.sin(lat) ** 2)
        h = p / math.cos(lat) - n
        lat = math.atan2(z, p * (1 - E2 * n / (n + h)))
    n = A / math.sqrt(1 - E2 * math.sin(lat) ** 2)
    h = p / math.cos(lat) - n
    return math.degrees(lat), math.degrees(lon), h


def enu_to_geodetic(origin, e, n, u):
    lat0, lon0, h0 = origin
    x0, y0, z0 = geodetic_to_ecef(lat0, lon0, h0)
    phi, lam = math.radians(lat0), math.radians(lon0)
    dx = -math.sin(lam) * e - math.sin(phi) * math.cos(lam) * n + math.cos(phi) * math.cos(lam) * u
    dy = math.cos(lam) * e - math.sin(phi) * math.sin(lam) * n + math.cos(phi) * math.sin(lam) * u
    dz = math.cos(phi) * n + math.sin(phi) * u
    return ecef_to_geodetic(x0 + dx, y0 + dy, z0 + dz)


def expected_nodes(plan, origin, home_z):
    """(lat, lon, height above home) of every smoothed node, computed here."""
    nodes = plan["smoothed"]["nodes"]
    out = []
    if origin is not None:
        start = nodes[0]["position"]
        home_h = enu_to_geodetic(origin, start[0], start[1], home_z)[2]
        for node in nodes:
            lat, lon, h = enu_to_geodetic(origin, *node["position"])
            out.append((lat, lon, h - home_h, h))
    else:
        for node in nodes:
            lat, lon = node["lat_lon"]
            out.append((lat, lon, node["position"][2] - home_z, None))
    return out


def close_deg(a, b):
    return abs(a - b) <= DEG_TOL


def check_qgc_plan(path, expected, schema_path):
    with open(path) as f:
        doc = json.load(f)
    with open(schema_path) as f:
        schema = json.load(f)
    errors = sorted(jsonschema.Draft7Validator(schema).iter_errors(doc), key=lambda e: e.path)
    for e in errors:
        check(False, f"{path}: schema: {'/'.join(map(str, e.path))}: {e.message}")
    if errors:
        return
    items = doc["mission"]["items"]
    ids = [item["doJumpId"] for item in items]
    check(len(set(ids)) == len(ids), f"{path}: doJumpId not unique")
    check(items[0]["command"] == 22, f"{path}: first item is {items[0]['command']}, not takeoff 22")
    check(items[-1]["command"] in (20, 21), f"{path}: last item is not land 21 or RTL 20")
    waypoints = [item for item in items if item["command"] == 16]
    check(len(waypoints) == len(expected) - 1,
          f"{path}: {len(waypoints)} waypoints for {len(expected) - 1} nodes after the start")
    for k, (item, exp) in enumerate(zip(waypoints, expected[1:])):
        lat, lon, alt = item["params"][4:7]
        check(item["frame"] == 3, f"{path}: waypoint {k} frame {item['frame']}, expected 3")
        check(close_deg(lat, exp[0]) and close_deg(lon, exp[1]),
              f"{path}: waypoint {k} at {lat}, {lon}, expected {exp[0]}, {exp[1]}")
        check(abs(alt - exp[2]) <= M_TOL, f"{path}: waypoint {k} altitude {alt}, expected {exp[2]}")
        check(item["params"][1] > 0, f"{path}: waypoint {k} has no acceptance radius")
    take = items[0]["params"]
    check(close_deg(take[4], expected[0][0]) and abs(take[6] - expected[0][2]) <= M_TOL,
          f"{path}: takeoff not at the start")
    speeds = [item["params"][1] for item in items if item["command"] == 178]
    check(speeds and all(s > 0 for s in speeds), f"{path}: no positive DO_CHANGE_SPEED")
    home = doc["mission"]["plannedHomePosition"]
    check(close_deg(home[0], expected[0][0]) and close_deg(home[1], expected[0][1]),
          f"{path}: home is not under the start")
    for seg in doc["corridor"]["segments"]:
        for key in ("first_seq", "last_seq"):
            seq = seg[key]
            check(1 <= seq <= len(items) and items[seq - 1]["command"] == 16,
                  f"{path}: segment {seg['name']} {key} {seq} is not a waypoint")


def check_wpl(path, expected):
    with open(path, newline="") as f:
        lines = f.read().split("\n")
    check(lines[0] == "QGC WPL 110", f"{path}: first line {lines[0]!r}")
    check(lines[-1] == "", f"{path}: no final newline")
    rows = [line.split("\t") for line in lines[1:-1]]
    waypoints = []
    for i, row in enumerate(rows):
        if not check(len(row) == 12, f"{path}:{i + 2}: {len(row)} fields, expected 12"):
            continue
        try:
            index, current, frame, command = (int(v) for v in row[:4])
            params = [float(v) for v in row[4:11]]
            auto = int(row[11])
        except ValueError as e:
            check(False, f"{path}:{i + 2}: {e}")
            continue
        check(index == i, f"{path}:{i + 2}: index {index}, expected {i}")
        check(current == (1 if i == 0 else 0), f"{path}:{i + 2}: current {current}")
        check(frame in (0, 2, 3), f"{path}:{i + 2}: frame {frame}")
        check(auto in (0, 1), f"{path}:{i + 2}: autocontinue {auto}")
        check(all(math.isfinite(p) for p in params), f"{path}:{i + 2}: non-finite param")
        if i == 0:
            check(command == 16 and frame == 0, f"{path}: item 0 is not an absolute home")
            check(close_deg(params[4], expected[0][0]), f"{path}: home latitude")
        elif command == 16:
            waypoints.append(params)
    check(len(waypoints) == len(expected) - 1, f"{path}: {len(waypoints)} waypoints")
    for k, (p, exp) in enumerate(zip(waypoints, expected[1:])):
        check(close_deg(p[4], exp[0]) and close_deg(p[5], exp[1]) and abs(p[6] - exp[2]) <= M_TOL,
              f"{path}: waypoint {k} at {p[4:7]}, expected {exp[:3]}")


def ring_area(ring):
    return sum(ring[i][0] * ring[i + 1][1] - ring[i + 1][0] * ring[i][1]
               for i in range(len(ring) - 1)) / 2


def check_position(where, pos):
    check(isinstance(pos, list) and len(pos) in (2, 3) and all(
        isinstance(v, (int, float)) and math.isfinite(v) for v in pos), f"{where}: position {pos}")
    check(-180 <= pos[0] <= 180 and -90 <= pos[1] <= 90, f"{where}: [lon, lat] out of range")


def check_geojson(path, expected):
    with open(path) as f:
        doc = json.load(f)
    check(doc.get("type") == "FeatureCollection", f"{path}: not a FeatureCollection")
    check("crs" not in doc, f"{path}: RFC 7946 has no crs member")
    kinds = {}
    for i, feature in enumerate(doc["features"]):
        where = f"{path}: features[{i}]"
        check(feature.get("type") == "Feature", f"{where}: type")
        geometry, props = feature["geometry"], feature["properties"]
        kinds[props["kind"]] = kinds.get(props["kind"], 0) + 1
        gtype, coords = geometry["type"], geometry["coordinates"]
        if gtype == "LineString":
            check(len(coords) >= 2, f"{where}: LineString with {len(coords)} positions")
            for pos in coords:
                check_position(where, pos)
            for key in ("navigation", "guidance", "start_time_s", "length_m",
                        "max_two_sigma_semi_axes_m", "height_reference", "plan_height_datum"):
                check(key in props, f"{where}: property {key} missing")
            check(props.get("height_reference") == "WGS84 ellipsoid", f"{where}: height reference")
        elif gtype == "Polygon":
            for ring in coords:
                check(len(ring) >= 4 and ring[0] == ring[-1], f"{where}: ring not closed")
                for pos in ring:
                    check_position(where, pos)
            check(ring_area(coords[0]) > 0, f"{where}: exterior ring is not counter-clockwise")
        elif gtype == "Point":
            check_position(where, coords)
            node = expected[0] if props["kind"] == "start" else expected[-1]
            check(close_deg(coords[0], node[1]) and close_deg(coords[1], node[0]),
                  f"{where}: {props['kind']} at {coords}, expected lon {node[1]} lat {node[0]}")
            if node[3] is not None:
                check(abs(coords[2] - node[3]) <= M_TOL,
                      f"{where}: ellipsoidal height {coords[2]}, expected {node[3]}")
        else:
            check(False, f"{where}: unexpected geometry {gtype}")
    for kind in ("stretch", "corridor_footprint", "start", "goal"):
        check(kinds.get(kind, 0) > 0, f"{path}: no {kind} feature")


def check_kml(path, expected):
    ns = {"k": "http://www.opengis.net/kml/2.2"}
    root = ET.parse(path).getroot()
    check(root.tag == "{http://www.opengis.net/kml/2.2}kml", f"{path}: root {root.tag}")
    lines = root.findall(".//k:LineString", ns)
    check(lines, f"{path}: no LineString")
    count = 0
    for line in lines:
        check(line.findtext("k:altitudeMode", namespaces=ns) == "absolute",
              f"{path}: LineString altitudeMode is not absolute")
        tuples = line.findtext("k:coordinates", namespaces=ns).split()
        for t in tuples:
            lon, lat, alt = (float(v) for v in t.split(","))
            check(-180 <= lon <= 180 and -90 <= lat <= 90, f"{path}: {t}")
        count += len(tuples)
    check(count == len(expected) - 1 + len(lines), f"{path}: {count} coordinates in the lines")
    styles = {s.get("id") for s in root.findall(".//k:Style", ns)}
    for url in root.findall(".//k:styleUrl", ns):
        check(url.text[1:] in styles, f"{path}: styleUrl {url.text} has no Style")


def check_csv(path, expected):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    check(len(rows) == len(expected), f"{path}: {len(rows)} rows for {len(expected)} nodes")
    for i, (row, exp) in enumerate(zip(rows, expected)):
        check(abs(float(row["lat_deg"]) - exp[0]) <= DEG_TOL and
              abs(float(row["lon_deg"]) - exp[1]) <= DEG_TOL, f"{path}: row {i} position")
        check(abs(float(row["height_above_home_m"]) - exp[2]) <= M_TOL, f"{path}: row {i} height")
        check(row["msl_datum"] in ("EGM96", "NAP"), f"{path}: row {i} msl_datum")
        check(float(row["e_2sigma_major_m"]) >= float(row["e_2sigma_minor_m"]) >= 0,
              f"{path}: row {i} semi-axes not sorted")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("plan")
    parser.add_argument("dir")
    parser.add_argument("--origin")
    parser.add_argument("--georeferenced", action="store_true")
    parser.add_argument("--home-z", type=float, default=0.0)
    args = parser.parse_args()
    with open(args.plan) as f:
        plan = json.load(f)
    origin = tuple(float(v) for v in args.origin.split(",")) if args.origin else None
    expected = expected_nodes(plan, origin, args.home_z)
    schema = os.path.join(os.path.dirname(os.path.abspath(__file__)), "qgc_plan.schema.json")
    check_qgc_plan(os.path.join(args.dir, "out.plan"), expected, schema)
    check_wpl(os.path.join(args.dir, "out.waypoints"), expected)
    check_geojson(os.path.join(args.dir, "out.geojson"), expected)
    check_kml(os.path.join(args.dir, "out.kml"), expected)
    check_csv(os.path.join(args.dir, "out.csv"), expected)
    for message in failures:
        print("FAIL:", message, file=sys.stderr)
    print(f"checked {len(expected)} nodes in 5 files: {len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
