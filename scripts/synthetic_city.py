#!/usr/bin/env python3
"""Writes a synthetic city scenario (corridor scenario YAML) of a given lattice size.

The city is a seeded grid of blocks, as scenarios/downtown.yaml: 50 m x 50 m blocks on an 80 m
pitch (30 m streets), heights drawn uniformly from 18 to 45 m in 3 m steps (capped two layers
below the map's top), at 2 x 2 x 3 m. The flight crosses the city corner to corner at 12 m
(k = 4). The same seed and size write the same bytes.

Used by scripts/scaling.sh (docs/performance.md, the scaling figure) to build lattices from
101 x 101 x 14 to 2000 x 2000 x 40 with the same structure.

usage: synthetic_city.py NI NJ NK [--seed S] [-o FILE]
"""
import argparse
import random
import sys

RESOLUTION = (2.0, 2.0, 3.0)
ORIGIN = (-20.0, -20.0, 0.0)
PITCH_M = 80.0
BLOCK_M = 50.0
FIRST_BLOCK_M = 10.0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("ni", type=int)
    parser.add_argument("nj", type=int)
    parser.add_argument("nk", type=int)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("-o", "--output", default="-")
    args = parser.parse_args()
    if min(args.ni, args.nj) < 40 or args.nk < 8:
        print("synthetic_city.py: the lattice must be at least 40 x 40 x 8", file=sys.stderr)
        return 1
    rng = random.Random(args.seed)
    x_max = ORIGIN[0] + (args.ni - 1) * RESOLUTION[0]
    y_max = ORIGIN[1] + (args.nj - 1) * RESOLUTION[1]
    top_m = (args.nk - 3) * RESOLUTION[2]
    heights = [h for h in range(18, 46, 3) if h <= top_m] or [int(top_m)]
    lines = [
        f"# Synthetic city (scripts/synthetic_city.py {args.ni} {args.nj} {args.nk} --seed {args.seed}):",
        "# a seeded grid of 50 m blocks on an 80 m pitch, 18 to 45 m tall, crossed corner to corner.",
        f"name: synthetic-{args.ni}x{args.nj}x{args.nk}",
        "description: >-",
        f"  Synthetic block city of {args.ni} x {args.nj} x {args.nk} nodes at 2 x 2 x 3 m (seed {args.seed}).",
        "",
        "map:",
        f"  origin: [{ORIGIN[0]:g}, {ORIGIN[1]:g}, {ORIGIN[2]:g}]",
        f"  resolution: [{RESOLUTION[0]:g}, {RESOLUTION[1]:g}, {RESOLUTION[2]:g}]",
        f"  size: [{args.ni}, {args.nj}, {args.nk}]",
        "terrain: {elevation: 0}",
        "obstacles:",
    ]
    y = FIRST_BLOCK_M
    while y + BLOCK_M <= y_max - 10.0:
        x = FIRST_BLOCK_M
        while x + BLOCK_M <= x_max - 10.0:
            h = rng.choice(heights)
            lines.append(f"  - {{box: {{min: [{x:g}, {y:g}, 0], max: [{x + BLOCK_M:g}, {y + BLOCK_M:g}, {h}]}}, label: building}}")
            x += PITCH_M
        y += PITCH_M
    # Start and goal in the streets at opposite corners (the 30 m street before the first block).
    lines.append("start: [0, 0, 12]")
    gx = FIRST_BLOCK_M + ((x_max - 10.0 - FIRST_BLOCK_M - BLOCK_M) // PITCH_M) * PITCH_M + BLOCK_M + 10.0
    gy = FIRST_BLOCK_M + ((y_max - 10.0 - FIRST_BLOCK_M - BLOCK_M) // PITCH_M) * PITCH_M + BLOCK_M + 10.0
    lines.append(f"goal: [{min(gx, x_max - 4.0):g}, {min(gy, y_max - 4.0):g}, 12]")
    text = "\n".join(lines) + "\n"
    if args.output == "-":
        sys.stdout.write(text)
    else:
        with open(args.output, "w", encoding="utf-8") as f:
            f.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
