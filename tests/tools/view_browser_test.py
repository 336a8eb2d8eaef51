#!/usr/bin/python3
"""swarmctl view in a real browser: headless Chromium (Debian's chromium and
chromium-driver, driven by Debian's python3-selenium) against a live 8-robot
foraging run (`swarmctl run --view`), then against the replay of that run.

Checks: the page loads with no console error; every robot appears within a
few seconds; i / n rises to n for every robot; a proof-exchange line is
drawn; the replay of the finished run reaches the same final state (per
robot i / n and counters, F_t, AC); the projector mode loads with its
homography and no chrome; a rejected proof's line is red. Takes screenshots (into SCREENSHOT_DIR,
default the test's temporary directory). Exits 77, saying why, where
Chromium, its driver or selenium is missing.

usage: view_browser_test.py BIN_DIR MISSIONS_DIR DOMAIN
"""
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time

SKIP = 77


def skip(why):
    print(f"SKIP: {why} (bash tools/install-deps.sh installs chromium, chromium-driver and python3-selenium)")
    sys.exit(SKIP)


try:
    from selenium import webdriver
    from selenium.webdriver.chrome.options import Options
    from selenium.webdriver.chrome.service import Service
except ImportError:
    skip("python3-selenium is not installed (the test runs with /usr/bin/python3, Debian's)")

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
DRIVER = shutil.which("chromedriver") or ("/usr/bin/chromedriver" if os.path.exists("/usr/bin/chromedriver") else None)
if not CHROMIUM:
    skip("chromium is not installed")
if not DRIVER:
    skip("chromium-driver (chromedriver) is not installed")


def fail(msg):
    print(f"FAIL: {msg}")
    sys.exit(1)


def browser():
    opts = Options()
    opts.binary_location = CHROMIUM
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
              "--window-size=1400,900", "--no-first-run", "--disable-extensions",
              "--disable-background-networking", "--disable-component-update"):
        opts.add_argument(a)
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    return webdriver.Chrome(service=Service(DRIVER), options=opts)


def severe(logs):
    """The console's errors. Each entry is a dict; 'message' is text."""
    return [e for e in logs if e.get("level") == "SEVERE"]


def wait_for(what, predicate, timeout_s, interval_s=0.1):
    start = time.monotonic()
    while time.monotonic() - start < timeout_s:
        value = predicate()
        if value:
            return time.monotonic() - start, value
        time.sleep(interval_s)
    fail(f"{what}: not within {timeout_s} s")


def js(driver, expr):
    return driver.execute_script(f"return {expr};")


def main():
    if len(sys.argv) != 4:
        print(__doc__)
        return 2
    bin_dir, missions, domain = sys.argv[1], sys.argv[2], sys.argv[3]
    swarmctl = os.path.join(bin_dir, "swarmctl")
    work = tempfile.mkdtemp(prefix="view-browser-")
    shots = os.environ.get("SCREENSHOT_DIR", work)
    os.makedirs(shots, exist_ok=True)
    run_dir = os.path.join(work, "run")
    robots = 8
    # Real time x 10: the mission takes some seconds of wall time, so the page
    # sees it happen; --view-linger-s keeps the final state up afterwards.
    run = subprocess.Popen(
        [swarmctl, "run", "--mission", os.path.join(missions, "foraging-4.json"), "--robots", str(robots),
         "--seed", "3", "--domain", domain, "--out", run_dir, "--speed", "10", "--view",
         "--view-listen", "127.0.0.1:0", "--view-linger-s", "20", "--quiet"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    driver = None
    replay = None
    try:
        url = None
        start = time.monotonic()
        while time.monotonic() - start < 30:
            line = run.stderr.readline()
            if not line:
                break
            m = re.search(r"run: view at (http://\S+)", line)
            if m:
                url = m.group(1)
                break
        if not url:
            fail("swarmctl run --view printed no URL")
        print(f"live view at {url}")
        driver = browser()
        t0 = time.monotonic()
        driver.get(url)
        appeared, _ = wait_for(f"all {robots} robots on the page",
                               lambda: js(driver, "window.swarmView && window.swarmView.robots.length") == robots
                               and len(driver.find_elements("css selector", "#robots g.robot")) == robots, 10)
        print(f"every robot on the page {time.monotonic() - t0:.2f} s after loading it")
        driver.save_screenshot(os.path.join(shots, "view-live-start.png"))
        lowest = min(r["i"] for r in js(driver, "window.swarmView.robots"))
        # i / n rises to n for every robot, and proof lines get drawn meanwhile.
        line_seen = [False]

        def complete():
            if driver.find_elements("css selector", "#lines line.exchange"):
                line_seen[0] = True
            rs = js(driver, "window.swarmView.robots")
            return len(rs) == robots and all(r["n"] > 0 and r["i"] == r["n"] for r in rs)

        took, _ = wait_for("every robot at i = n", complete, 240)
        print(f"every robot at i = n {took:.1f} s later (lowest i seen at the start: {lowest})")
        if lowest >= js(driver, "window.swarmView.robots[0].n"):
            fail("the mission was already complete when the page loaded: nothing was seen rising")
        exchanges = js(driver, "window.swarmView.exchangesSeen")
        if exchanges == 0 or not line_seen[0]:
            fail(f"no proof-exchange line was drawn ({exchanges} exchanges in the frames)")
        print(f"{exchanges} proof exchanges seen as lines")
        # The run writes its record, then serves the final state until it exits.
        wait_for("the run's record", lambda: os.path.exists(os.path.join(run_dir, "run.json")), 60)
        time.sleep(1.0)
        live = js(driver, "window.swarmView.summary()")
        driver.save_screenshot(os.path.join(shots, "view-live-end.png"))
        errors = severe(driver.get_log("browser"))
        if errors:
            fail(f"console errors on the live page: {errors}")
        run.send_signal(signal.SIGINT)  # end the linger
        out, err = run.communicate(timeout=60)
        if run.returncode != 0:
            fail(f"swarmctl run exited {run.returncode}: {err}")
        driver.quit()
        driver = None

        # The replay of the finished run, as fast as it goes.
        replay = subprocess.Popen([swarmctl, "view", run_dir, "--listen", "127.0.0.1:0", "--json"],
                                  stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        announced = json.loads(replay.stdout.readline())
        if announced.get("mode") != "replay":
            fail(f"swarmctl view said {announced}")
        driver = browser()
        driver.get(announced["url"])
        wait_for("the replay's first frame", lambda: js(driver, "window.swarmView && window.swarmView.replay"), 10)
        if driver.find_element("id", "replay").get_attribute("hidden") is not None:
            fail("the replay's controls are hidden")
        driver.find_element("css selector", "#speed option[value='64']").click()
        took, _ = wait_for("the replay's end", lambda: js(
            driver, "window.swarmView.replay && window.swarmView.replay.position_ms === window.swarmView.replay.end_ms"), 60)
        time.sleep(0.5)
        print(f"replay reached its end in {took:.1f} s at 64x")
        replayed = js(driver, "window.swarmView.summary()")
        driver.save_screenshot(os.path.join(shots, "view-replay-end.png"))
        if replayed != live:
            fail(f"the replay ends elsewhere than the live view:\nlive   {live}\nreplay {replayed}")
        # Back in time: the slider seeks, and the page starts over from a snapshot.
        js(driver, "window.swarmView.control('pause')")
        js(driver, f"window.swarmView.control('seek', 1000)")
        wait_for("a seek back", lambda: js(driver, "window.swarmView.replay.position_ms") <= 1000, 10)
        errors = severe(driver.get_log("browser"))
        if errors:
            fail(f"console errors on the replay page: {errors}")
        # Projector mode: no chrome, the arena through the calibration's homography.
        driver.get(announced["url"] + "?projector=1")
        wait_for("the projector page", lambda: js(driver, "window.swarmView && window.swarmView.robots.length") == robots, 10)
        wait_for("the projector's homography", lambda: "matrix3d" in js(
            driver, "document.getElementById('arena-box').style.transform"), 10)
        if driver.find_element("id", "panel").is_displayed() or driver.find_element("id", "chrome-top").is_displayed():
            fail("projector mode shows the page's chrome")
        driver.save_screenshot(os.path.join(shots, "view-projector.png"))
        errors = severe(driver.get_log("browser"))
        if errors:
            fail(f"console errors on the projector page: {errors}")
        # A rejected proof is drawn red, an accepted one green: a record made
        # by hand, with one of each between two robots.
        replay.send_signal(signal.SIGINT)
        replay.wait(timeout=20)
        made = os.path.join(work, "made-up-run.json")
        robot = lambda t, r, x: [t, r, x, 500, 0, 0, 2, 1, 0, 0, 0, 0, 0, 0, 0, 32]
        with open(made, "w") as f:
            json.dump({"view": {
                "format": "swarmproof-view-record/1",
                "arena": {"side_m": 2.5, "cells": 5, "target": [2, 2], "maze": False, "tasks": [], "walls": []},
                "robots": [robot(100, 1, 500), robot(100, 2, 1500), robot(2000, 1, 500), robot(2000, 2, 1500)],
                "exchanges": [[1000, 1, 2, 0, 1], [1200, 2, 1, 0, 0]],
                "world": [[0, 0, 2, 0, 0], [2000, 20, 2, 0, 0]]}}, f)
        replay = subprocess.Popen([swarmctl, "view", made, "--listen", "127.0.0.1:0", "--json"],
                                  stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        driver.get(json.loads(replay.stdout.readline())["url"])
        wait_for("the made-up replay's end", lambda: js(
            driver, "window.swarmView.replay && window.swarmView.replay.position_ms === 2000"), 20)
        colours = js(driver, "Array.from(document.querySelectorAll('#lines line.exchange'))"
                             ".map(l => [l.classList.contains('ok'), getComputedStyle(l).stroke])")
        if sorted(c[0] for c in colours) != [False, True]:
            fail(f"expected one accepted and one rejected line, got {colours}")
        red = next(c[1] for c in colours if not c[0])
        if red != "rgb(215, 48, 39)":
            fail(f"the rejected proof's line is {red}, not red")
        driver.save_screenshot(os.path.join(shots, "view-rejected.png"))
        print(f"a rejected proof's line is red ({red}), an accepted one green")
        print(f"the replay's final state is the live one: {live['robots_complete']} robots complete, "
              f"F_t {live['F_t_ms']} ms, AC {live['AC_bytes']} B; screenshots in {shots}")
        print("PASS")
        return 0
    finally:
        if driver is not None:
            driver.quit()
        for p in (run, replay):
            if p is not None and p.poll() is None:
                p.send_signal(signal.SIGINT)
                try:
                    p.wait(timeout=20)
                except subprocess.TimeoutExpired:
                    p.kill()
        if "SCREENSHOT_DIR" not in os.environ and os.environ.get("KEEP") is None:
            shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
