"""README's by-hand workflow, run exactly as written: the shell block between
the "by-hand workflow" markers, in a fresh directory holding the repository's
missions, with the built programs on PATH. It passes when the block exits 0
(its last `swarmctl status --wait-complete` exits 0 only once every robot
holds every operation), the world recorded both deliveries, and it left
nothing running.

Usage: readme_by_hand_test.py BIN_DIR SOURCE_DIR
"""
import json
import os
import re
import subprocess
import sys
import tempfile
import unittest

BIN_DIR, SOURCE_DIR = sys.argv[1], sys.argv[2]
del sys.argv[1:3]


def block():
    with open(os.path.join(SOURCE_DIR, "README.md")) as f:
        text = f.read()
    m = re.search(r"<!-- by-hand workflow: begin -->\n```sh\n(.*?)```\n<!-- by-hand workflow: end -->", text, re.S)
    if not m:
        raise AssertionError("README.md has no by-hand workflow block")
    return m.group(1)


class ReadmeByHandTest(unittest.TestCase):
    def test_the_by_hand_workflow_completes_the_mission(self):
        script = block()
        with tempfile.TemporaryDirectory(prefix="readme-by-hand-") as d:
            os.symlink(os.path.join(SOURCE_DIR, "missions"), os.path.join(d, "missions"))
            env = dict(os.environ, PATH=BIN_DIR + os.pathsep + os.environ["PATH"])
            # -e: a failing step fails the test; job control for `kill %1`.
            r = subprocess.run(["bash", "-e", "-m", "-c", script], cwd=d, env=env, capture_output=True, text=True,
                               timeout=400)
            self.assertEqual(r.returncode, 0, "the block failed:\n%s\n%s" % (r.stdout[-3000:], r.stderr[-3000:]))
            # The bridge writes its record as it stops.
            for _ in range(100):
                if os.path.exists(os.path.join(d, "world.json")):
                    break
                subprocess.run(["sleep", "0.1"])
            with open(os.path.join(d, "world.json")) as f:
                world = json.load(f)
            self.assertEqual(sorted(x["colour"] for x in world["deliveries"]), ["green", "magenta"])
            for name in ("creds/robot-1/credential", "creds/bridge/credential", "state-1", "foraging-2.tree"):
                self.assertTrue(os.path.exists(os.path.join(d, name)), name)
            # Nothing it started is left running (every process there has its
            # working directory in `d`).
            left = []
            for _ in range(100):
                left = [p for p in os.listdir("/proc") if p.isdigit() and self.cwd_of(p) == os.path.realpath(d)]
                if not left:
                    break
                subprocess.run(["sleep", "0.1"])
            self.assertEqual(left, [], "processes still running in the workflow's directory")

    @staticmethod
    def cwd_of(pid):
        try:
            return os.path.realpath(os.readlink("/proc/%s/cwd" % pid))
        except OSError:
            return None


if __name__ == "__main__":
    unittest.main(verbosity=2)
