#!/usr/bin/env bash
# End-to-end tests of `corridor export` (issue 14): a planned scenario exported to every format
# and read back by the strict readers of check_exports.py (QGroundControl's loader rules and a
# JSON Schema, QGC WPL 110, RFC 7946, KML, CSV) and by @mapbox/geojsonhint; hostile plans refused
# with one message and nothing written.
#
#   export_cli_test.sh CASE CORRIDOR SOURCE_DIR WORK_DIR
#
# Exit 77 is "skipped" (ctest SKIP_RETURN_CODE), used only when npm is absent.
set -u

case_name=$1
corridor=$2
source_dir=$3
work=$4
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
origin=52.0,4.36,45.0

# fail, run, stderr_is_one_line_with: the command-line test helpers.
. "$source_dir/tests/support/cli_helpers.sh"

# A plan of the canyon scenario with all modes (TEST4: GPS, then INS under wall following in the
# GPS-denied canyon, GPS and optical flow after it).
# Planned once by the ctest fixture ExportCli.Plan into ../ExportCli.Plan/plan.json.
shared_plan="$work/../ExportCli.Plan/plan.json"
ExportCli.Plan() {
  run 0 plan "$source_dir/scenarios/canyon.yaml" --modes TEST4 -o plan.json
}
planned() {
  if [ -f "$shared_plan" ]; then
    cp "$shared_plan" plan.json
  else
    ExportCli.Plan
  fi
}

export_all() {
  mkdir -p exports
  for ext in plan waypoints geojson kml csv; do
    run 0 export plan.json -o "exports/out.$ext" --origin "$origin"
  done
}

ExportCli.AllFormatsReadBackStrictly() {
  planned
  export_all
  python3 "$source_dir/tests/mission/check_exports.py" plan.json exports --origin "$origin" \
    >out.txt 2>err.txt || fail "check_exports.py refused the exports"
  cat out.txt
  # The readers can fail: a waypoint 3e-7 degrees off, an item with six params, a WPL line with
  # a space for a tab.
  cp -r exports bad
  python3 - bad <<'EOF'
import json, sys
d = sys.argv[1]
doc = json.load(open(d + "/out.plan"))
doc["mission"]["items"][0]["params"].pop()
json.dump(doc, open(d + "/out.plan", "w"))
lines = open(d + "/out.waypoints").read().split("\n")
f = lines[4].split("\t")
f[8] = "%.10f" % (float(f[8]) + 3e-7)
lines[4] = "\t".join(f)
lines[5] = lines[5].replace("\t", " ", 1)
open(d + "/out.waypoints", "w").write("\n".join(lines))
EOF
  if python3 "$source_dir/tests/mission/check_exports.py" plan.json bad --origin "$origin" \
    >out.txt 2>err.txt; then
    fail "check_exports.py accepted broken exports"
  fi
  grep -q "out.plan: schema: mission/items/0/params" err.txt || fail "six params not reported"
  grep -q "out.waypoints:6: 11 fields" err.txt || fail "a missing tab not reported"
  grep -q "out.waypoints: waypoint 0 at" err.txt || fail "a waypoint 3e-7 degrees off not reported"
  # Same input, same bytes.
  run 0 export plan.json -o again.plan --origin "$origin"
  cmp -s again.plan exports/out.plan || fail "a second export of the same plan differs"
  # --format overrides the extension; amsl altitudes are frame 0.
  run 0 export plan.json --format qgc-plan -o amsl.json --origin "$origin" --altitude amsl \
    --firmware px4 --end rtl
  python3 - amsl.json <<'EOF' || fail "amsl / px4 / rtl export is wrong"
import json, sys
m = json.load(open(sys.argv[1]))["mission"]
assert m["firmwareType"] == 12, m["firmwareType"]
frames = {i["frame"] for i in m["items"] if i["command"] in (16, 22)}
assert frames == {0}, frames
assert m["items"][-1]["command"] == 20
assert all(i["command"] not in (217, 218) for i in m["items"])
EOF
}

ExportCli.GeoJsonPassesGeojsonhint() {
  command -v npm >/dev/null && command -v node >/dev/null || {
    echo "SKIP: npm/node not installed (Debian packages nodejs npm); geojsonhint not run"
    exit 77
  }
  local tools="$source_dir/tools/geojsonhint"
  if [ ! -d "$tools/node_modules/@mapbox/geojsonhint" ]; then
    (cd "$tools" && npm ci --no-audit --no-fund --silent) >npm.txt 2>&1 ||
      fail "npm ci in tools/geojsonhint failed: $(tail -3 npm.txt)"
  fi
  planned
  run 0 export plan.json -o out.geojson --origin "$origin"
  node "$source_dir/tests/mission/geojsonhint.js" "$tools/node_modules" out.geojson \
    >out.txt 2>err.txt || fail "geojsonhint reports problems"
  cat out.txt
  # The reader can fail: a ring with the wrong winding and a position with one number.
  python3 - out.geojson bad.geojson <<'EOF'
import json, sys
doc = json.load(open(sys.argv[1]))
poly = next(f for f in doc["features"] if f["geometry"]["type"] == "Polygon")
poly["geometry"]["coordinates"][0].reverse()
doc["features"][0]["geometry"]["coordinates"][0] = [4.0]
json.dump(doc, open(sys.argv[2], "w"))
EOF
  if node "$source_dir/tests/mission/geojsonhint.js" "$tools/node_modules" bad.geojson \
    >out.txt 2>err.txt; then
    fail "geojsonhint accepted a broken file"
  fi
}

# The canyon plan moved to Rotterdam in RD New + NAP (EPSG:7415, local_frame crs), its lat_lon
# computed by PROJ's command-line cs2cs from RD New (EPSG:28992) to WGS84.
ExportCli.RdNewPlanWithNapHeights() {
  command -v cs2cs >/dev/null || fail "cs2cs (Debian proj-bin) is not installed"
  planned
  python3 - plan.json rd.json <<'EOF' || fail "could not georeference the plan"
import json, subprocess, sys
plan = json.load(open(sys.argv[1]))
origin = [90409.0, 435440.0, -1.5]
nodes = plan["raw"]["nodes"] + plan["smoothed"]["nodes"]
points = [origin[:2]] + [[origin[0] + n["position"][0], origin[1] + n["position"][1]] for n in nodes]
text = "".join(f"{x:.4f} {y:.4f}\n" for x, y in points)
out = subprocess.run(["cs2cs", "-f", "%.12f", "EPSG:28992", "EPSG:4326"], input=text,
                     capture_output=True, text=True, check=True).stdout.split("\n")
lat_lon = [[float(v) for v in line.split()[:2]] for line in out if line.strip()]
plan["georeference"] = {"crs": "EPSG:7415", "origin_crs": origin,
                        "origin_lat_lon_h": lat_lon[0] + [origin[2]], "height_datum": "NAP",
                        "local_frame": "crs"}
for n, ll in zip(nodes, lat_lon[1:]):
    n["lat_lon"] = ll
json.dump(plan, open(sys.argv[2], "w"), indent=1)
EOF
  mkdir -p exports
  for ext in plan waypoints geojson kml csv; do
    run 0 export rd.json -o "exports/out.$ext"
  done
  python3 "$source_dir/tests/mission/check_exports.py" rd.json exports --georeferenced \
    >out.txt 2>err.txt || fail "check_exports.py refused the RD New exports"
  cat out.txt
  # Home's absolute altitude is its NAP height (origin z -1.5 m + --home-z 0), in the .plan and
  # in WPL item 0, also with relative waypoint altitudes: not a placeholder 0.
  python3 - exports/out.plan exports/out.waypoints <<'EOF' || fail "home's NAP altitude is wrong"
import json, sys
home = json.load(open(sys.argv[1]))["mission"]["plannedHomePosition"]
item0 = open(sys.argv[2]).read().split("\n")[1].split("\t")
assert abs(home[2] + 1.5) < 1e-9, home
assert item0[0] == "0" and abs(float(item0[10]) + 1.5) < 1e-3, item0
EOF
  # --origin is refused for a georeferenced plan.
  run 1 export rd.json -o x.plan --origin "$origin"
  stderr_is_one_line_with "rd.json" "georeferenced" "EPSG:7415"
  # AMSL altitudes of an NAP plan are the NAP heights themselves (origin z + z), and the GeoJSON
  # says how its ellipsoidal heights were made.
  run 0 export rd.json -o amsl.plan --altitude amsl
  python3 - rd.json amsl.plan exports/out.geojson <<'EOF' || fail "NAP heights are wrong"
import json, sys
plan, mission, geo = (json.load(open(p)) for p in sys.argv[1:])
z0 = plan["georeference"]["origin_crs"][2]
wps = [i for i in mission["mission"]["items"] if i["command"] == 16]
for item, node in zip(wps, plan["smoothed"]["nodes"][1:]):
    assert item["frame"] == 0, item
    assert abs(item["params"][6] - (z0 + node["position"][2])) <= 0.01, (item, node)
assert mission["corridor"]["home_msl_datum"] == "NAP"
line = next(f for f in geo["features"] if f["geometry"]["type"] == "LineString")
assert line["properties"]["plan_height_datum"] == "NAP"
assert "EGM96" in line["properties"]["ellipsoidal_height_from"]
# Ellipsoidal = NAP + N(EGM96), N about 43 m near Rotterdam.
start = next(f for f in geo["features"] if f["properties"]["kind"] == "start")
h = start["geometry"]["coordinates"][2] - (z0 + plan["smoothed"]["nodes"][0]["position"][2])
assert 41 < h < 46, h
EOF
  # A node whose lat_lon is elsewhere (swapped to lon, lat) is refused by name.
  python3 - rd.json swapped.json <<'EOF'
import json, sys
plan = json.load(open(sys.argv[1]))
n = plan["smoothed"]["nodes"][3]
n["lat_lon"] = n["lat_lon"][::-1]
json.dump(plan, open(sys.argv[2], "w"))
EOF
  run 1 export swapped.json -o swapped.plan
  stderr_is_one_line_with "swapped.json" "smoothed.nodes[3].lat_lon"
  [ ! -e swapped.plan ] || fail "a refused export wrote swapped.plan"
}

# A Delfshaven plan (RD New + NAP city scenario) keeps the scenario's safety distance (the
# ellipsoid of semi-axes 8, 8, 6 m) from the real buildings: every smoothed node, the smoothed
# path every metre, and every exported waypoint converted back to RD New by cs2cs lie outside the
# safety ellipsoid of every polygon of the CityJSON (check_facades.py, distances computed from
# the file's surfaces, independent of the voxelizer). No tolerance: the voxelization is
# conservative by cells and the safety test keeps the vehicle off the cells (docs/cities.md).
ExportCli.DelfshavenWaypointsOnStreets() {
  command -v cs2cs >/dev/null || fail "cs2cs (Debian proj-bin) is not installed"
  run 0 plan "$source_dir/scenarios/delfshaven.yaml" --modes TEST1 -o plan.json
  run 0 export plan.json -o mission.plan --altitude amsl
  python3 "$source_dir/tests/mission/check_facades.py" plan.json \
    "$source_dir/data/cities/delfshaven.city.json" --safety 8,8,6 --mission mission.plan \
    >out.txt 2>err.txt || fail "the Delfshaven plan comes inside the safety distance of a building"
  cat out.txt
  # The relative export of the same plan reads back strictly, positions from its own lat_lon.
  mkdir -p exports
  for ext in plan waypoints geojson kml csv; do
    run 0 export plan.json -o "exports/out.$ext"
  done
  python3 "$source_dir/tests/mission/check_exports.py" plan.json exports --georeferenced \
    >out.txt 2>err.txt || fail "check_exports.py refused the Delfshaven exports"
  cat out.txt
}

# A valid plan file with its smoothed path replaced by $1 (a JSON list of nodes).
plan_with_nodes() {
  python3 - plan.json "$1" "$2" <<'EOF'
import json, sys
plan = json.load(open(sys.argv[1]))
nodes = plan["smoothed"]["nodes"]
keep = {"empty": [], "one": nodes[:1]}[sys.argv[2]]
plan["smoothed"]["nodes"] = keep
json.dump(plan, open(sys.argv[3], "w"), indent=1)
EOF
}

ExportCli.HostilePlansWriteNothing() {
  planned
  echo "keep me" >existing.plan
  # NaN in a position: refused by the plan reader, naming the file.
  sed '0,/"position": \[/s/"position": \[[^,]*/"position": [NaN/' plan.json >nan.json
  run 1 export nan.json -o existing.plan --origin "$origin"
  stderr_is_one_line_with "nan.json"
  plan_with_nodes empty empty.json
  run 1 export empty.json -o out.plan --origin "$origin"
  stderr_is_one_line_with "empty.json" "the path is empty"
  plan_with_nodes one one.json
  run 1 export one.json -o existing.plan --origin "$origin"
  stderr_is_one_line_with "one.json" "one node"
  # No CRS and no --origin.
  run 1 export plan.json -o out.plan
  stderr_is_one_line_with "plan.json" "no georeference" "--origin"
  run 1 export plan.json -o out.plan --origin 52.0,4.36
  stderr_is_one_line_with "--origin" "LAT,LON,ALT"
  run 1 export plan.json -o out.plan --origin 95,4.36,0
  stderr_is_one_line_with "--origin" "[-90, 90]"
  run 1 export plan.json -o out.unknown --origin "$origin"
  stderr_is_one_line_with "cannot tell the format" "--format"
  run 1 export plan.json -o out.plan --origin "$origin" --ekf-source-sets gps=7
  stderr_is_one_line_with "--ekf-source-sets"
  run 1 export missing.json -o out.plan --origin "$origin"
  stderr_is_one_line_with "missing.json"
  [ ! -e out.plan ] || fail "a refused export wrote out.plan"
  [ "$(cat existing.plan)" = "keep me" ] || fail "a refused export changed existing.plan"
  # Cannot write: exit 4, nothing left behind.
  run 4 export plan.json -o no/such/folder/out.plan --origin "$origin"
  stderr_is_one_line_with "no/such/folder/out.plan"
  mkdir -p ro && chmod a-w ro
  if [ "$(id -u)" -ne 0 ]; then
    run 4 export plan.json -o ro/out.plan --origin "$origin"
    stderr_is_one_line_with "ro/out.plan"
  fi
  chmod u+w ro
  [ -z "$(ls -A ro)" ] || fail "a failed export left files in ro/"
  [ -z "$(ls -A . | grep -v -e '\.json$' -e '\.txt$' -e '^existing.plan$' -e '^ro$')" ] ||
    fail "stray files: $(ls -A)"
}

"$case_name"
