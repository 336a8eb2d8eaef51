"""tools/check-layering.py: the real tree passes, and each kind of wrong arrow
planted in a copy of it is refused with a line that names it.

Usage: check_layering_test.py CHECKER COMPONENTS_JSON SOURCE_ROOT
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

CHECKER, MANIFEST, ROOT = sys.argv[1:4]
FOLDERS = ["lib", "platform", "daemon", "sim-bridge", "tools", "tests"]


def run(manifest, root):
    r = subprocess.run([sys.executable, CHECKER, manifest, root], capture_output=True, text=True)
    return r.returncode, r.stdout + r.stderr


class LayeringTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        with open(MANIFEST) as f:
            cls.components = json.load(f)

    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory(prefix="layering-")
        for folder in FOLDERS:
            shutil.copytree(os.path.join(ROOT, folder), os.path.join(self.tmp.name, folder),
                            ignore=shutil.ignore_patterns("corpus", "data", "*.png"))
        self.components = json.loads(json.dumps(LayeringTest.components))

    def tearDown(self):
        self.tmp.cleanup()

    def check(self):
        manifest = os.path.join(self.tmp.name, "components.json")
        with open(manifest, "w") as f:
            json.dump(self.components, f)
        return run(manifest, self.tmp.name)

    def plant(self, path, line):
        full = os.path.join(self.tmp.name, path)
        with open(full) as f:
            text = f.read()
        with open(full, "w") as f:
            f.write(line + "\n" + text)

    def component(self, name):
        return next(c for c in self.components if c["name"] == name)

    def test_the_real_tree_passes(self):
        rc, out = run(MANIFEST, ROOT)
        self.assertEqual(rc, 0, out)
        rc, out = self.check()
        self.assertEqual(rc, 0, out)

    def test_an_include_against_the_declared_dependencies_is_refused(self):
        # The cycle this layering broke: sync's messages must not know robots.
        self.plant("lib/sync/messages.h", '#include "robot/robot.h"')
        rc, out = self.check()
        self.assertEqual(rc, 1, out)
        self.assertIn('lib/sync/messages.h includes "robot/robot.h" (component robot), but sync does not depend on robot',
                      out)

    def test_util_including_crypto_is_refused(self):
        self.plant("lib/util/result.h", '#include "crypto/hasher.h"')
        rc, out = self.check()
        self.assertEqual(rc, 1, out)
        self.assertIn("util does not depend on crypto", out)

    def test_a_declared_cycle_is_refused(self):
        self.component("util")["deps"].append("sync")
        rc, out = self.check()
        self.assertEqual(rc, 1, out)
        self.assertIn("dependency cycle:", out)
        self.assertIn("util", out.split("dependency cycle:")[1].splitlines()[0])

    def test_the_core_depending_on_a_shell_is_refused(self):
        self.component("robot")["deps"].append("dds")
        rc, out = self.check()
        self.assertEqual(rc, 1, out)
        self.assertIn("robot (lib/robot/) may not depend on dds (platform/dds/)", out)

    def test_shells_depending_on_each_other_is_refused(self):
        self.component("bridge")["deps"].append("swarmd")
        rc, out = self.check()
        self.assertEqual(rc, 1, out)
        self.assertIn("bridge (sim-bridge/) may not depend on swarmd (daemon/swarmd/)", out)

    def test_swarmd_linking_attack_code_is_refused(self):
        # Production may not depend on test-only code, and swarmd may not
        # include the tampering it does not declare.
        self.component("swarmd")["deps"].append("malformed_samples")
        rc, out = self.check()
        self.assertEqual(rc, 1, out)
        self.assertIn("swarmd is production code but depends on the test-only malformed_samples", out)
        self.component("swarmd")["deps"].remove("malformed_samples")
        self.plant("daemon/swarmd/daemon.cc", '#include "adversary/adversary.h"')
        rc, out = self.check()
        self.assertEqual(rc, 1, out)
        self.assertIn("swarmd does not depend on adversary", out)

    def test_the_core_including_a_clock_or_dds_is_refused(self):
        for header in ("chrono", "dds/dds.h", "fstream"):
            self.plant("lib/world/world.cc", "#include <%s>" % header)
            rc, out = self.check()
            self.assertEqual(rc, 1, out)
            self.assertIn("lib/world/world.cc includes <%s>: lib/ has no I/O, no clock and no DDS" % header, out)

    def test_another_part_including_a_private_header_is_refused(self):
        # The bridge's loops share its insides; its record writer may not.
        self.plant("sim-bridge/record.cc", '#include "sim-bridge/bridge_internal.h"')
        rc, out = self.check()
        self.assertEqual(rc, 1, out)
        self.assertIn('sim-bridge/record.cc includes "sim-bridge/bridge_internal.h", the private header of part bridge',
                      out)
        # A part of another folder neither.
        self.plant("daemon/swarmd/record_book.cc", '#include "sim-bridge/bridge_internal.h"')
        rc, out = self.check()
        self.assertIn('daemon/swarmd/record_book.cc includes "sim-bridge/bridge_internal.h", the private header of '
                      'part bridge', out)

    def test_an_include_of_a_missing_file_is_refused(self):
        self.plant("platform/file_io.cc", '#include "platform/no_such_header.h"')
        rc, out = self.check()
        self.assertEqual(rc, 1, out)
        self.assertIn('"platform/no_such_header.h", which is not a file of this project', out)


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1])
