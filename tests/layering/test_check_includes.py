#!/usr/bin/env python3
"""The include check must fail on each kind of bad include: run on small fixture trees."""
import os
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import check_includes  # noqa: E402

ORDER = ['low', 'high']


class Fixture:
    """A tree with modules low < high, each with a public and a private header."""

    FILES = {
        'include/corridor/low/low.h': '#pragma once\n#include <vector>\n',
        'include/corridor/high/high.h': '#pragma once\n#include "corridor/low/low.h"\n',
        'src/low/low_detail.h': '#pragma once\n',
        'src/low/low.cc': '#include "corridor/low/low.h"\n#include "low_detail.h"\n',
        'src/high/high.cc': '#include "corridor/high/high.h"\n#include "corridor/low/low.h"\n',
        'apps/tool/main.cc': '#include "corridor/high/high.h"\n#include "flags.h"\n',
        'apps/tool/flags.h': '#pragma once\n',
    }

    def __init__(self, **changes):
        self.directory = tempfile.TemporaryDirectory()
        files = dict(self.FILES)
        files.update(changes)
        for relative, text in files.items():
            path = os.path.join(self.directory.name, relative)
            os.makedirs(os.path.dirname(path), exist_ok=True)
            with open(path, 'w', encoding='utf-8') as stream:
                stream.write(text)

    def problems(self):
        return check_includes.check_tree(self.directory.name, ORDER,
                                         {'model': 'low', 'sensor': 'high'})


class CheckIncludesTest(unittest.TestCase):
    def make(self, **changes):
        fixture = Fixture(**changes)
        self.addCleanup(fixture.directory.cleanup)
        return fixture

    def test_clean_tree_passes(self):
        self.assertEqual(self.make().problems(), [])

    def test_private_header_of_another_module(self):
        problems = self.make(**{'src/high/high.cc': '#include "low/low_detail.h"\n'}).problems()
        self.assertEqual(len(problems), 1)
        self.assertIn('src/high/high.cc:1: includes "low/low_detail.h", a private header of low',
                      problems[0])

    def test_mode_plugin_files_belong_to_their_layer(self):
        clean = self.make(**{
            'src/modes/m/m.h': '#pragma once\n#include "corridor/low/low.h"\n',
            'src/modes/m/model.cc': '#include "corridor/low/low.h"\n#include "m.h"\n',
            'src/modes/m/sensor.cc': '#include "corridor/high/high.h"\n#include "m.h"\n',
        }).problems()
        self.assertEqual(clean, [])
        problems = self.make(**{
            'src/modes/m/model.cc': '#include "corridor/high/high.h"\n',
            'src/modes/m/m.h': '#pragma once\n#include "corridor/high/high.h"\n',
            'src/modes/m/other.cc': '#include "corridor/low/low.h"\n',
        }).problems()
        self.assertEqual(len(problems), 3, problems)
        self.assertIn('src/modes/m/m.h:2: upward include: low includes "corridor/high/high.h"',
                      problems[0])
        self.assertIn('src/modes/m/model.cc:1: upward include: low', problems[1])
        self.assertIn('src/modes/m/other.cc:1: module "modes/m/other" is not in the module order',
                      problems[2])

    def test_upward_include(self):
        problems = self.make(**{
            'src/low/low.cc': '#include "corridor/low/low.h"\n#include "corridor/high/high.h"\n'
        }).problems()
        self.assertEqual(len(problems), 1)
        self.assertIn('src/low/low.cc:2: upward include: low includes "corridor/high/high.h"',
                      problems[0])

    def test_upward_include_from_a_public_header(self):
        problems = self.make(**{
            'include/corridor/low/low.h': '#pragma once\n#include "corridor/high/high.h"\n'
        }).problems()
        self.assertEqual(len(problems), 1)
        self.assertIn('include/corridor/low/low.h:2: upward include', problems[0])

    def test_public_header_including_a_private_one(self):
        problems = self.make(**{
            'include/corridor/low/low.h': '#pragma once\n#include "low_detail.h"\n'
        }).problems()
        self.assertEqual(problems, ['include/corridor/low/low.h:2: public header includes the '
                                    'private header "low_detail.h"'])

    def test_private_header_not_beside_the_source(self):
        problems = self.make(**{'src/high/high.cc': '#include "low_detail.h"\n'}).problems()
        self.assertEqual(len(problems), 1)
        self.assertIn('which is not beside it in src/high/', problems[0])

    def test_app_including_a_private_header(self):
        problems = self.make(**{'apps/tool/main.cc': '#include "low/low_detail.h"\n'}).problems()
        self.assertEqual(len(problems), 1)
        self.assertIn('a private header of low', problems[0])

    def test_module_missing_from_the_order(self):
        problems = self.make(**{'src/stray/stray.cc': '#include "corridor/low/low.h"\n'}).problems()
        self.assertEqual(problems, ['src/stray/stray.cc:1: module "stray" is not in the module '
                                    'order (src/CMakeLists.txt CORRIDOR_MODULE_ORDER)'])

    def test_header_of_no_module(self):
        problems = self.make(**{'src/high/high.cc': '#include "corridor/nowhere/x.h"\n'}).problems()
        self.assertEqual(len(problems), 1)
        self.assertIn('a header of no module in the order', problems[0])

    def test_exit_status(self):
        bad = self.make(**{'src/high/high.cc': '#include "low/low_detail.h"\n'})
        self.assertEqual(check_includes.main(['--root', bad.directory.name, '--order', 'low;high']),
                         1)
        good = self.make()
        self.assertEqual(check_includes.main(['--root', good.directory.name, '--order', 'low high']),
                         0)


if __name__ == '__main__':
    unittest.main()
