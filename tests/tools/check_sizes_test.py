"""tools/check-sizes.py: the real tree is within the shells' limits (500
lines a file, 120 a function, in daemon/, sim-bridge/ and tools/swarmctl/),
and a long function, a long file and a long data table planted in a copy
are told apart: the first two refused with a line naming them, the table
not.

Usage: check_sizes_test.py CHECKER SOURCE_ROOT
"""
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

CHECKER, ROOT = sys.argv[1:3]
FOLDERS = ["daemon", "sim-bridge", os.path.join("tools", "swarmctl")]


def run(root, *extra):
    r = subprocess.run([sys.executable, CHECKER, "--root", root] + list(extra), capture_output=True, text=True)
    return r.returncode, r.stdout + r.stderr


class SizesTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory(prefix="sizes-")
        for folder in FOLDERS:
            shutil.copytree(os.path.join(ROOT, folder), os.path.join(self.tmp.name, folder),
                            ignore=shutil.ignore_patterns("view_page"))

    def tearDown(self):
        self.tmp.cleanup()

    def write(self, path, text):
        with open(os.path.join(self.tmp.name, path), "w") as f:
            f.write(text)

    def test_the_real_tree_is_within_the_limits(self):
        rc, out = run(ROOT)
        self.assertEqual(rc, 0, out)
        self.assertIn("0 over the limits", out)

    def test_a_long_function_and_a_long_file_are_refused_and_a_table_is_not(self):
        body = "".join("  x += %d;  // a } in a comment, and \"{\" in a string\n" % i for i in range(130))
        self.write("daemon/swarmd/long_function.cc",
                   "namespace swarmproof {\nnamespace {\n\nint Long(int x) {\n" + body + "  return x;\n}\n\n"
                   "}  // namespace\n}  // namespace swarmproof\n")
        rows = "".join("    {%d, \"row\"},\n" % i for i in range(200))
        self.write("sim-bridge/table.cc", "struct Row { int a; const char* b; };\nconst Row kRows[] = {\n" + rows +
                   "};\nint Short(int x) { return x; }\n")
        self.write("tools/swarmctl/long_file.cc", "int F();\n" * 501)
        rc, out = run(self.tmp.name)
        self.assertEqual(rc, 1, out)
        self.assertIn("daemon/swarmd/long_function.cc:4: function int Long(int x) is 133 lines (limit 120)", out)
        self.assertIn("tools/swarmctl/long_file.cc:1: file is 501 lines (limit 500)", out)
        self.assertNotIn("table.cc", out)
        rc, out = run(self.tmp.name, "--max-function", "200", "--max-file", "1000")
        self.assertEqual(rc, 0, out)

    def test_a_root_without_the_shells_is_a_usage_error(self):
        rc, out = run(os.path.join(self.tmp.name, "daemon"))
        self.assertEqual(rc, 2, out)
        self.assertIn("no such folder", out)


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1])
