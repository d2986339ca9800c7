#!/usr/bin/env python3
"""File-level dependency check of corridor's modules (issue 15, docs/architecture.md).

Every #include "..." of src/, include/ and apps/ is checked against the module order written once
in src/CMakeLists.txt (CORRIDOR_MODULE_ORDER, passed with --order):

  - a module's private headers (src/<module>/) are included only by that module's own sources, as
    "header.h" from the same folder: never through a path into another module's src/ folder, and
    never from a public header (include/corridor/), which an installed program could not compile;
  - a public header "corridor/<other>/..." is included only when <other> comes before the
    including module in the order (or is the module itself): no upward include;
  - apps/ (the command line) sits above every module: it may include any public header, no
    private one.

Navigation and guidance modes are plug-ins (docs/extending.md): src/modes/<mode>/<layer>.cc is
compiled into the library of its layer (cmake/CorridorModes.cmake: descriptor.cc into core,
measurement.cc into navigation, closed_loop.cc into guidance, availability.cc into availability,
sensor.cc and simulated_guidance.cc into simulation) and is checked as a
source of that module; a header in src/modes/<mode>/ is private to that folder and is checked as
the lowest layer (core), since every layer's file of the mode may include it.

A file outside every module (include/corridor/<name>/ or src/<name>/ with <name> not in the
order) is itself an error: the order must name every module. Prints one line per violation,
"<file>:<line>: <what>", and exits 1 when there is any.
"""
import argparse
import os
import re
import sys

INCLUDE = re.compile(r'^\s*#\s*include\s*"([^"]+)"')
SOURCE_SUFFIXES = ('.h', '.hpp', '.cc', '.cpp')
# The file of a navigation mode per layer, and the module it is compiled into
# (cmake/CorridorModes.cmake, corridor_add_mode_sources).
# Guidance modes add closed_loop.cc (guidance) and simulated_guidance.cc (simulation); their
# descriptor.cc and availability.cc are as above (corridor_add_guidance_mode_sources).
MODE_LAYERS = {'descriptor': 'core', 'measurement': 'navigation', 'availability': 'availability',
               'sensor': 'simulation', 'closed_loop': 'guidance',
               'simulated_guidance': 'simulation'}


def module_of(relative, order, mode_layers=None):
    """(module, is_public) of a repository-relative path, or (None, _) when outside modules."""
    parts = relative.split('/')
    layers = MODE_LAYERS if mode_layers is None else mode_layers
    if len(parts) == 4 and parts[:2] == ['src', 'modes']:
        stem, suffix = os.path.splitext(parts[3])
        if suffix in ('.h', '.hpp'):
            return min(layers.values(), key=order.index), False
        return layers.get(stem, f'modes/{parts[2]}/{stem}'), False
    if parts[0] == 'apps':
        return 'apps', False
    if parts[0] == 'include' and len(parts) >= 4 and parts[1] == 'corridor':
        return parts[2], True
    if parts[0] == 'src' and len(parts) >= 3:
        return parts[1], False
    return None, False


def check_file(root, relative, order, problems, mode_layers=None):
    module, public = module_of(relative, order, mode_layers)
    if module is None:
        return  # a file directly under src/ or include/corridor/ (CMake lists, umbrella headers)
    rank = {name: index for index, name in enumerate(order)}
    if module != 'apps' and module not in rank:
        problems.append(f'{relative}:1: module "{module}" is not in the module order '
                        f'(src/CMakeLists.txt CORRIDOR_MODULE_ORDER)')
        return
    here = os.path.dirname(relative)
    with open(os.path.join(root, relative), encoding='utf-8', errors='replace') as stream:
        for number, line in enumerate(stream, 1):
            match = INCLUDE.match(line)
            if not match:
                continue
            target = match.group(1)
            where = f'{relative}:{number}'
            if target.startswith('corridor/'):
                pieces = target.split('/')
                other = pieces[1] if len(pieces) >= 3 else None
                if other is None or other not in rank:
                    problems.append(f'{where}: includes "{target}", a header of no module in the '
                                    f'order')
                elif module != 'apps' and rank[other] > rank[module]:
                    problems.append(f'{where}: upward include: {module} includes "{target}" of '
                                    f'{other}, which comes after {module} in the module order')
                continue
            # A quoted include that is not a public header: a private header of a module.
            beside = os.path.normpath(os.path.join(here, target))
            first = target.split('/')[0]
            if public:
                problems.append(f'{where}: public header includes the private header "{target}"')
            elif '/' in target and os.path.isdir(os.path.join(root, 'src', first)):
                owner = first
                problems.append(f'{where}: includes "{target}", a private header of {owner} '
                                f'(src/{owner}/): only {owner} itself may, and only as a header '
                                f'beside it; make a public header in include/corridor/')
            elif not os.path.exists(os.path.join(root, beside)) and module != 'apps':
                problems.append(f'{where}: includes "{target}", which is not beside it in '
                                f'{here}/ (private headers are included from their own folder)')


def check_tree(root, order, mode_layers=None):
    problems = []
    for top in ('src', 'include', 'apps'):
        for folder, _, files in os.walk(os.path.join(root, top)):
            for name in sorted(files):
                if name.endswith(SOURCE_SUFFIXES):
                    path = os.path.relpath(os.path.join(folder, name), root)
                    check_file(root, path.replace(os.sep, '/'), order, problems, mode_layers)
    return sorted(problems)


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--root', required=True, help='the repository (holds src/, include/)')
    parser.add_argument('--order', required=True,
                        help='the module order, lowest first, separated by ; or spaces')
    args = parser.parse_args(argv)
    order = [m for m in re.split(r'[;\s]+', args.order) if m]
    problems = check_tree(args.root, order)
    for problem in problems:
        print(problem)
    if problems:
        print(f'{len(problems)} include(s) against the module order', file=sys.stderr)
        return 1
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
