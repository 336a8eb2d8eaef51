"""The Debian package as a user gets it: cpack builds it from this build
tree; `dpkg-deb` shows its control data and contents (owners and modes as
dpkg will install them); `dpkg -x` unpacks it into a throwaway root, where
the files are checked, the programs run, the man pages render, the
completion script parses and `systemd-analyze verify --root` checks the
units (with the host's own targets copied in, since the throwaway root has
no systemd of its own). The units' ExecStart lines, with the shipped
settings, are run against the unpacked programs: every option they pass
must be one the program knows (a missing credential is then what fails).

Nothing is installed on this machine; no network.

usage: package_test.py BUILD_DIR SOURCE_DIR
"""
import glob
import gzip
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from unit_file import env_file, exec_start  # noqa: E402

BUILD, SOURCE = sys.argv[1], sys.argv[2]


def run(args, **kw):
    return subprocess.run(args, capture_output=True, text=True, timeout=kw.pop("timeout", 120), **kw)


class PackageTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory(prefix="package-test-")
        out = os.path.join(cls.tmp.name, "out")
        started = time.monotonic()
        r = run(["cpack", "-G", "DEB", "-B", out, "--config", os.path.join(BUILD, "CPackConfig.cmake")], cwd=BUILD)
        cls.cpack_s = time.monotonic() - started
        if r.returncode != 0:
            raise AssertionError("cpack failed (build swarmd, sim-bridge, swarmctl and package-files first):\n%s%s"
                                 % (r.stdout, r.stderr))
        debs = glob.glob(os.path.join(out, "*.deb"))
        assert len(debs) == 1, debs
        cls.deb = debs[0]
        cls.root = os.path.join(cls.tmp.name, "root")
        r = run(["dpkg", "-x", cls.deb, cls.root])
        assert r.returncode == 0, r.stderr

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def at(self, path):
        return os.path.join(self.root, path.lstrip("/"))

    def test_control_data(self):
        info = run(["dpkg-deb", "--info", self.deb]).stdout
        self.assertRegex(info, r"Package: swarmproof\n")
        self.assertRegex(info, r"Architecture: amd64\n")
        depends = re.search(r"Depends: (.*)\n", info).group(1)
        for lib in ("libddsc0debian", "libssl3", "libspdlog1.10"):  # from dpkg-shlibdeps
            self.assertIn(lib, depends)
        control = os.path.join(self.tmp.name, "control")
        run(["dpkg-deb", "--control", self.deb, control])
        with open(os.path.join(control, "conffiles")) as f:
            self.assertEqual(f.read().split(), ["/etc/swarmproof/swarmproof.env", "/etc/swarmproof/bridge.env"])
        for script in ("postinst", "postrm"):
            path = os.path.join(control, script)
            self.assertEqual(os.stat(path).st_mode & 0o777, 0o755, script)
            self.assertEqual(run(["sh", "-n", path]).returncode, 0, script)
        with open(os.path.join(control, "postinst")) as f:
            postinst = f.read()
        self.assertIn("chown swarmproof:swarmproof /var/lib/swarmproof", postinst)

    def test_contents_owners_and_modes(self):
        listing = {}
        for line in run(["dpkg-deb", "-c", self.deb]).stdout.splitlines():
            mode, owner, _, _, _, path = line.split(None, 5)
            listing[path.rstrip("/").lstrip(".")] = (mode, owner)
        expect = {
            "/usr/bin/swarmd": "-rwxr-xr-x",
            "/usr/bin/sim-bridge": "-rwxr-xr-x",
            "/usr/bin/swarmctl": "-rwxr-xr-x",
            "/lib/systemd/system/swarmd@.service": "-rw-r--r--",
            "/lib/systemd/system/swarmproof-bridge.service": "-rw-r--r--",
            "/usr/lib/sysusers.d/swarmproof.conf": "-rw-r--r--",
            "/etc/swarmproof": "drwxr-x---",
            "/etc/swarmproof/swarmproof.env": "-rw-r--r--",
            "/etc/swarmproof/bridge.env": "-rw-r--r--",
            "/var/lib/swarmproof": "drwxr-x---",
            "/usr/share/bash-completion/completions/swarmctl": "-rw-r--r--",
            "/usr/share/man/man1/swarmd.1.gz": "-rw-r--r--",
            "/usr/share/man/man1/sim-bridge.1.gz": "-rw-r--r--",
            "/usr/share/man/man1/swarmctl.1.gz": "-rw-r--r--",
            "/usr/share/doc/swarmproof/deploy.md": "-rw-r--r--",
            "/usr/share/doc/swarmproof/tracker-protocol.md": "-rw-r--r--",
            "/usr/share/doc/swarmproof/examples/robot.env.example": "-rw-r--r--",
            "/usr/share/swarmproof/missions/foraging-8.json": "-rw-r--r--",
            "/usr/share/swarmproof/tracker-example.py": "-rwxr-xr-x",
        }
        for path, mode in expect.items():
            self.assertIn(path, listing, path)
            self.assertEqual(listing[path], (mode, "root/root"), path)
        # Every paper mission, nothing of the build tree, no key material.
        top = os.path.join(SOURCE, "missions")
        missions = glob.glob(os.path.join(top, "**", "*.json"), recursive=True)
        self.assertGreater(len(missions), 1)
        for m in missions:
            self.assertIn("/usr/share/swarmproof/missions/" + os.path.relpath(m, top), listing)
        for path in listing:
            self.assertFalse(path.endswith((".key", ".o", ".a")), path)
            self.assertNotIn("CMakeFiles", path)
        # The unpacked tree has the same modes.
        self.assertEqual(os.stat(self.at("/var/lib/swarmproof")).st_mode & 0o777, 0o750)
        self.assertEqual(os.stat(self.at("/etc/swarmproof")).st_mode & 0o777, 0o750)

    def test_programs_man_pages_and_completion(self):
        for program in ("swarmd", "sim-bridge", "swarmctl"):
            r = run([self.at("/usr/bin/" + program), "--help"])
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("--", r.stdout)
            with gzip.open(self.at("/usr/share/man/man1/%s.1.gz" % program), "rt") as f:
                page = f.read()
            self.assertRegex(page, r'\.TH %s "1"' % program.upper().replace("-", r"\\?-"))
            self.assertIn("\\-\\-domain", page)
            if shutil.which("man"):
                r = run(["man", "-l", "-P", "cat", self.at("/usr/share/man/man1/%s.1.gz" % program)],
                        env=dict(os.environ, MANWIDTH="80"))
                self.assertEqual(r.returncode, 0, r.stderr)
                self.assertIn("OPTIONS", r.stdout)
        completion = self.at("/usr/share/bash-completion/completions/swarmctl")
        self.assertEqual(run(["bash", "-n", completion]).returncode, 0)
        r = run(["bash", "-c", 'source "$0"; complete -p swarmctl', completion])
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(completion) as f:
            self.assertIn("enroll", f.read())

    def test_units_verify(self):
        if not shutil.which("systemd-analyze"):
            self.skipTest("no systemd-analyze")
        units = self.at("/lib/systemd/system")
        # The targets the units order themselves after, from the host.
        for target in glob.glob("/lib/systemd/system/*.target"):
            dest = os.path.join(units, os.path.basename(target))
            if not os.path.exists(dest):
                shutil.copy(target, dest)
        r = run(["systemd-analyze", "verify", "--root", self.root, "--man=no", "swarmd@3.service",
                 "swarmproof-bridge.service"])
        # verify only warns on unknown keys: any word from it is a failure.
        self.assertEqual((r.returncode, r.stdout + r.stderr), (0, ""))
        with open(self.at("/usr/lib/sysusers.d/swarmproof.conf")) as f:
            self.assertRegex(f.read(), r"(?m)^u swarmproof ")
        for unit in ("swarmd@.service", "swarmproof-bridge.service"):
            with open(os.path.join(units, unit)) as f:
                text = f.read()
            for line in ("User=swarmproof", "StateDirectoryMode=0700", "UMask=0077", "NoNewPrivileges=yes"):
                self.assertIn(line + "\n", text, unit)

    def test_exec_start_options_are_the_programs_own(self):
        env = env_file(self.at("/etc/swarmproof/swarmproof.env"))
        env.update(env_file(self.at("/etc/swarmproof/bridge.env")))
        env.update(env_file(self.at("/usr/share/doc/swarmproof/examples/robot.env.example")))
        for unit, program in (("swarmd@.service", "swarmd"), ("swarmproof-bridge.service", "sim-bridge")):
            argv = exec_start(self.at("/lib/systemd/system/" + unit), env, instance="3")
            self.assertEqual(argv[0], "/usr/bin/" + program)
            # The paths into a throwaway place, the state directories made as
            # StateDirectory= makes them: the credential is missing there.
            state = os.path.join(self.tmp.name, "state")
            for d in ("robot-3", "bridge"):
                os.makedirs(os.path.join(state, d), mode=0o700, exist_ok=True)
            argv = [self.at(argv[0])] + [a.replace("/etc/swarmproof", self.at("/nonexistent")).replace(
                "/var/lib/swarmproof", state) for a in argv[1:]]
            r = run(argv, timeout=30)
            self.assertNotEqual(r.returncode, 0, unit)
            out = r.stdout + r.stderr
            self.assertNotIn("not expected", out, unit)  # CLI11: an unknown option
            self.assertNotIn("is required", out, unit)
            self.assertRegex(out, r"(?i)credential", unit)
        print("cpack took %.1f s" % self.cpack_s, file=sys.stderr)


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0]])
